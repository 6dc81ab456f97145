"""pytest in this folder: the .ipynb files run under nbmake; their paired .py scripts are not
collected (``--doctest-modules`` would import them, i.e. run each notebook once more)."""

collect_ignore_glob = ["0*.py"]
