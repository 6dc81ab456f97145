"""The committed notebooks show their figures when opened (CI executes them with nbmake), and
each is paired with a jupytext percent script holding the same cells."""

import json
import pathlib
import re

import jupytext
import nbformat
import pytest

NOTEBOOKS = sorted((pathlib.Path(__file__).parents[1] / "notebooks").glob("0*.ipynb"))
SCRIPTS = sorted((pathlib.Path(__file__).parents[1] / "notebooks").glob("0*.py"))


def test_there_are_eight_notebooks():
    assert [p.stem[:2] for p in NOTEBOOKS] == ["01", "02", "03", "04", "05", "06", "07", "08"]


def test_every_notebook_and_script_has_its_pair():
    assert [p.stem for p in SCRIPTS] == [p.stem for p in NOTEBOOKS]


def _cells(nb):
    return [(cell.cell_type, cell.source) for cell in nb.cells]


def pair_differences(notebook_path):
    """The cells where a notebook and its percent script differ (empty: in sync)."""
    notebook = nbformat.read(notebook_path, as_version=4)
    script = jupytext.read(notebook_path.with_suffix(".py"))
    ours, theirs = _cells(notebook), _cells(script)
    differ = [i for i, (a, b) in enumerate(zip(ours, theirs, strict=False)) if a != b]
    if len(ours) != len(theirs):
        differ.append(f"{len(ours)} cells in the .ipynb, {len(theirs)} in the .py")
    return differ


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_pair_is_in_sync(path):
    """The .ipynb holds the cells of its .py: edit one, then ``jupytext --sync`` the other."""
    differ = pair_differences(path)
    assert not differ, f"cells {differ} differ: run jupytext --sync {path.with_suffix('.py')}"
    paired = nbformat.read(path, as_version=4).metadata.get("jupytext", {}).get("formats")
    assert paired == "ipynb,py:percent"
    assert jupytext.read(path.with_suffix(".py")).metadata["jupytext"]["formats"] == paired


@pytest.mark.parametrize("side", ["py", "ipynb"])
def test_sync_check_fails_when_one_side_is_edited(tmp_path, side):
    for source in NOTEBOOKS[0].with_suffix(".py"), NOTEBOOKS[0]:
        (tmp_path / source.name).write_text(source.read_text())
    notebook_path = tmp_path / NOTEBOOKS[0].name
    assert pair_differences(notebook_path) == []
    if side == "py":
        script = notebook_path.with_suffix(".py")
        text = script.read_text()
        script.write_text(text.replace("STEPS = 3000", "STEPS = 300", 1))
        assert script.read_text() != text
    else:
        notebook = nbformat.read(notebook_path, as_version=4)
        notebook.cells[0].source += "\nOne more line."
        nbformat.write(notebook, notebook_path)
    assert pair_differences(notebook_path) != []


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_is_saved_with_its_figures_and_no_error(path):
    cells = [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]
    outputs = [o for c in cells for o in c.get("outputs", [])]
    assert all(c.get("execution_count") for c in cells), "saved without running every cell"
    assert any("image/png" in o.get("data", {}) for o in outputs), "no figure saved"
    assert not any(o.get("output_type") == "error" for o in outputs)


#: What a machine's path looks like in an output: a home, a virtualenv, site-packages, /tmp.
MACHINE_PATH = re.compile(
    r"(/(?:root|home|Users|tmp|work|private|var/folders)/|site-packages|\\Users\\)"
)


def _texts(path):
    for cell in json.loads(path.read_text())["cells"]:
        for output in cell.get("outputs", []):
            texts = [output.get("text", "")] + [
                v for k, v in output.get("data", {}).items() if k.startswith("text/")
            ]
            yield output, "".join("".join(t) if isinstance(t, list) else t for t in texts)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_outputs_hold_no_warning_and_no_machine_path(path):
    """A committed notebook showed TqdmWarning (no ipywidgets) with a developer's path."""
    for output, text in _texts(path):
        assert output.get("name") != "stderr", text[:200]
        assert "Warning" not in text, text[:200]
        assert not MACHINE_PATH.search(text), MACHINE_PATH.search(text).group(0)
