"""Landlab's own component checks (tests/components/test_components.py), for this class.

Landlab's test file is not installed with the package, so its checks are restated here as
Landlab writes them (its input fields as zeros, no value substituted), plus
``landlab.cmd.landlab._validate_component``.
"""

import numpy as np
import pytest
from landlab import RasterModelGrid
from landlab.cmd.landlab import _validate_component
from landlab.components import COMPONENTS

from landlab_mdslide import MDShallowLandslider

Comp = MDShallowLandslider
KEYS = {"doc", "mapping", "dtype", "intent", "optional", "units"}
LOCATIONS = {"grid", "node", "link", "patch", "corner", "face", "cell"}


def test_component_info_unit_agnostic():
    assert Comp._unit_agnostic in (True, False)


def _add_input_fields_to_grid(cls, grid):
    """Every input field, optional ones included, as zeros: Landlab's own helper, restated.

    Landlab's ``test_component_output_fields`` builds each component of
    ``landlab.components.COMPONENTS`` on a 10 x 10 raster with these fields and nothing
    else (at grid: ``grid.at_grid[name] = np.array(0, dtype=dtype)``), substituting no
    value; it skips only components it names in its ``_EXCLUDE_COMPONENTS`` (profilers,
    parcel initialisers, Lithology and a few others), none of them for refusing zeros.
    """
    for name, meta in cls._info.items():
        if meta["intent"].startswith("in"):
            at = cls.var_loc(name)
            dtype = cls.var_type(name)
            if at == "grid":
                grid.at_grid[name] = np.array(0, dtype=dtype)
            else:
                grid.add_zeros(name, at=at, dtype=dtype)
    return grid


def test_component_output_fields():
    grid = _add_input_fields_to_grid(Comp, RasterModelGrid((10, 10)))
    with pytest.warns(UserWarning, match="is used instead of"):  # zero fields, not keywords
        Comp(grid)
    for name, meta in Comp._info.items():
        if meta["intent"].endswith("out") and not meta["optional"]:
            at = meta["mapping"]
            assert name in grid[at], name
            assert grid[at][name].dtype == meta["dtype"], name


def test_a_step_on_all_zero_inputs_names_the_density_and_changes_nothing():
    """Zeros build (nothing reads the density of soil that is not there), but no step runs
    on a soil of no density: a slide may bring soil onto any node."""
    grid = _add_input_fields_to_grid(Comp, RasterModelGrid((10, 10)))
    with pytest.warns(UserWarning, match="is used instead of"):
        slider = Comp(grid)
    before = {
        (at, name): np.array(grid[at][name], copy=True)
        for at in ("node", "grid")
        for name in grid[at]
    }
    with pytest.raises(
        ValueError, match=r"soil__density must lie in \[100, 5000\] kg/m3.* 0\.0 at"
    ):
        slider.run_one_step(3600.0)
    after = {(at, name): grid[at][name] for at in ("node", "grid") for name in grid[at]}
    assert before.keys() == after.keys()
    for key, values in before.items():
        assert np.array_equal(values, after[key], equal_nan=True), key
    assert slider.time == 0.0


def test_component_info_missing_and_unknown_attrs():
    for name, meta in Comp._info.items():
        assert set(meta) == KEYS, name


def test_component_info_valid_dtype_and_location():
    for name, meta in Comp._info.items():
        np.dtype(meta["dtype"])
        assert meta["mapping"] in LOCATIONS, name


def test_consistent_doc_names():
    docs = {}
    for comp in COMPONENTS:
        for name, meta in getattr(comp, "_info", {}).items():
            docs.setdefault(name, set()).add(str(meta["doc"]))
    shared = [name for name in Comp._info if name in docs]
    assert len(shared) >= 10  # the Landlab names this component reuses
    for name in shared:
        assert docs[name] == {str(Comp._info[name]["doc"])}, name


def test_validate_component_reports_no_problem():
    assert _validate_component(Comp) == []


def test_name_and_citation():
    assert Comp._name == "MDShallowLandslider"
    assert "Martelloni" in Comp._cite_as


@pytest.mark.parametrize("name", ["landslide__trigger_time"])
def test_trigger_time_starts_as_never(name):
    grid = RasterModelGrid((4, 4))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    Comp(grid)
    assert np.isnan(grid.at_node[name]).all()
