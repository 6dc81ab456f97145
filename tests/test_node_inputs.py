"""The node inputs of a step are computed once, and are the numbers computed at each use."""

import numpy as np
import pytest
from slope_grids import planar

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.grid import inputs as ni

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


@pytest.fixture
def built(monkeypatch):
    """Count the NodeInputs the component builds."""
    count = {"n": 0}
    real = ni.node_inputs

    def counting(*args):
        count["n"] += 1
        return real(*args)

    monkeypatch.setattr(ni, "node_inputs", counting)
    return count


def test_an_hourly_step_builds_its_inputs_once(built):
    slider = MDShallowLandslider(planar((8, 6), rain=60.0))
    for _ in range(6):  # the storm fails the slope on the way
        built["n"] = 0
        slider.run_one_step(3600.0)
        assert built["n"] == 1
    assert slider.state.n_patches_made > 0
    built["n"] = 0
    assert slider.exported_volume >= 0.0 and built["n"] == 0  # no terrain rebuilt for it


def test_inputs_follow_the_ground_under_moving_slides_bit_for_bit():
    grid = planar((8, 6), rain=60.0)
    slider = MDShallowLandslider(grid, update_topography=True)
    for _ in range(6):
        slider.run_one_step(3600.0)
        ground = ni.ground_elevation(grid, slider.options, slider.state.ledger)
        fresh = ni.node_inputs(grid, slider.options, ground)
        cached = slider._inputs_now()
        for name in ("slope", "down_x", "down_y", "dzdx", "dzdy", "tan_phi", "density"):
            assert np.array_equal(getattr(cached, name), getattr(fresh, name)), name


def test_fields_replace_the_keywords_in_the_inputs():
    grid = planar((5, 5))
    grid.add_full("soil__density", 1500.0, at="node")
    grid.add_full("soil__saturated_hydraulic_conductivity", 0.864, at="node")  # m/day
    slider = MDShallowLandslider(grid, soil_density=1800.0)
    inputs = slider._inputs_now()
    assert (inputs.density == 1500.0).all()
    assert inputs.conductivity_m_per_s == pytest.approx(np.full(25, 1e-5))
    assert inputs.tan_phi == pytest.approx(np.full(25, np.tan(np.radians(32.0))))
