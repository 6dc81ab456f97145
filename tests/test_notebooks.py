"""The committed notebooks show their figures when opened (CI executes them with nbmake)."""

import json
import pathlib
import re

import pytest

NOTEBOOKS = sorted((pathlib.Path(__file__).parents[1] / "notebooks").glob("0*.ipynb"))


def test_there_are_eight_notebooks():
    assert [p.stem[:2] for p in NOTEBOOKS] == ["01", "02", "03", "04", "05", "06", "07", "08"]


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
