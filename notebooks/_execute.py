"""Execute notebooks in place and save them with the outputs a reader should see.

Each notebook is a pair: ``NN_name.py`` (a jupytext percent script, the source to edit and
review) and ``NN_name.ipynb`` (the same cells with their saved outputs, committed). After
editing one side, bring the other up to date with ``jupytext --sync notebooks/NN_name.py``
(``tests/test_notebooks.py`` fails while a pair differs). Then, to refresh the saved outputs
of some notebooks (e.g. 05), run from the repository root::

    python notebooks/_execute.py 05_grown_catchment

This runs the notebook with nbclient (its own folder as the working directory) and drops
tqdm's progress-bar widgets from the outputs, joining the printed lines they split, so that
the saved notebook shows no "Loading widget..." placeholders.
"""

import pathlib
import sys

import jupytext
import nbformat as nbf

HERE = pathlib.Path(__file__).parent


def _sources(nb):
    return [(cell.cell_type, cell.source) for cell in nb.cells]


def _execute(path, timeout_s=1800):
    """Run a notebook in place (its directory as the working directory), outputs settled."""
    from nbclient import NotebookClient

    nb = nbf.read(path, as_version=4)
    NotebookClient(
        nb,
        timeout=timeout_s,
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
    ).execute()
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = _settled(cell.outputs)
    nb.metadata.pop("widgets", None)
    nbf.write(nb, path)


def _settled(outputs):
    """The outputs a reader should see: progress bars (tqdm's widgets, gone when a step
    ends) dropped, and the printed lines they split joined again."""
    kept = []
    for out in outputs:
        if "application/vnd.jupyter.widget-view+json" in out.get("data", {}):
            continue
        last = kept[-1] if kept else None
        if (
            last is not None
            and out.output_type == last.output_type == "stream"
            and out.name == last.name
        ):
            last.text += out.text
        else:
            kept.append(out)
    return kept


def main(names):
    """Execute the named notebooks (``05_grown_catchment`` or ``05_grown_catchment.ipynb``)."""
    paths = [HERE / (pathlib.Path(name).stem + ".ipynb") for name in names]
    missing = [p.name for p in paths if not p.exists()]
    if not names or missing:
        sys.exit(f"usage: python notebooks/_execute.py NAME ...; not found: {missing}")
    for path in paths:
        script = jupytext.read(path.with_suffix(".py"))
        if _sources(script) != _sources(nbf.read(path, as_version=4)):
            sys.exit(
                f"{path.name} differs from its .py: run jupytext --sync {path.with_suffix('.py')}"
            )
    for path in paths:
        print(f"executing {path.name}", flush=True)
        _execute(path)


if __name__ == "__main__":  # importing (e.g. by pytest) must not execute anything
    main(sys.argv[1:])
