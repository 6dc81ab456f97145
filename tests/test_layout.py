"""The code's shape: module, function and kernel sizes the layout holds to (docs/architecture.md).

A non-kernel module holds at most 700 lines (the component 600), a function at most 80 lines
(its docstring included), and a numba kernel at most 8 arguments (structured arguments: named
groups of :mod:`landlab_mdslide.md.arrays`).
"""

import ast
import pathlib

import pytest

PACKAGE = pathlib.Path(__file__).parents[1] / "landlab_mdslide"
MODULES = sorted(PACKAGE.rglob("*.py"))
KERNEL_MODULES = {"_kernels.py"}  # the numba loops of a step: exempt from the module size
MAX_MODULE_LINES, MAX_COMPONENT_LINES = 700, 600
MAX_FUNCTION_LINES, MAX_KERNEL_ARGS = 80, 8


def _functions(tree):
    return [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]


def _is_kernel(function):
    return any("jit" in ast.unparse(d) for d in function.decorator_list)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_module_size(path):
    lines = path.read_text().count("\n")
    limit = MAX_COMPONENT_LINES if path.name == "component.py" else MAX_MODULE_LINES
    if path.name not in KERNEL_MODULES:
        assert lines <= limit, f"{path.name}: {lines} lines > {limit}"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_function_sizes_and_kernel_arguments(path):
    tree = ast.parse(path.read_text())
    long = {f.name: f.end_lineno - f.lineno + 1 for f in _functions(tree)}
    long = {name: n for name, n in long.items() if n > MAX_FUNCTION_LINES}
    wide = {
        f.name: len(f.args.args) + len(f.args.kwonlyargs)
        for f in _functions(tree)
        if (_is_kernel(f) or path.name in KERNEL_MODULES)
        and len(f.args.args) + len(f.args.kwonlyargs) > MAX_KERNEL_ARGS
    }
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines: {long}"
    assert not wide, f"kernels over {MAX_KERNEL_ARGS} arguments: {wide}"


def test_the_checks_catch_a_long_function_and_a_wide_kernel():
    source = (
        "@njit\ndef k(a, b, c, d, e, f, g, h, i):\n    pass\n\n"
        "def f():\n" + "    x = 1\n" * MAX_FUNCTION_LINES
    )
    functions = {f.name: f for f in _functions(ast.parse(source))}
    assert _is_kernel(functions["k"]) and not _is_kernel(functions["f"])
    assert len(functions["k"].args.args) > MAX_KERNEL_ARGS
    assert functions["f"].end_lineno - functions["f"].lineno + 1 > MAX_FUNCTION_LINES
