"""Landlab's own component checks (tests/components/test_components.py), for this class.

Landlab's test file is not installed with the package, so its seven checks are restated here
as Landlab writes them, plus ``landlab.cmd.landlab._validate_component``.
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


#: Inputs for which zero is not a valid value: the constructor refuses them, as Landlab's own
#: check skips components that cannot be built on all-zero inputs; these get ones instead.
#: Inputs whose zeros the component refuses, with a value it takes.
NONZERO_INPUTS = {"soil__density": 1800.0, "soil__saturated_hydraulic_conductivity": 1.0}


def test_component_output_fields():
    grid = RasterModelGrid((10, 10))
    for name, meta in Comp._info.items():
        if meta["intent"].startswith("in"):
            at = meta["mapping"]
            fill = NONZERO_INPUTS.get(name, 0)
            grid.add_field(name, np.full(grid.size(at), fill, dtype=meta["dtype"]), at=at)
    Comp(grid)
    for name, meta in Comp._info.items():
        if meta["intent"].endswith("out") and not meta["optional"]:
            at = meta["mapping"]
            assert name in grid[at], name
            assert grid[at][name].dtype == meta["dtype"], name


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
