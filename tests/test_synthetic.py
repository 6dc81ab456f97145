import numpy as np
import pytest

from landlab_mdslide.synthetic import ridge_and_valley
from landlab_mdslide.terrain import surface_gradient, valid_nodes

SHAPE = (200, 300)  # 2 x 3 km of 10 m cells: side valleys on both sides of the main one


@pytest.fixture(scope="module")
def grid():
    return ridge_and_valley(shape=SHAPE, spacing=10.0)


def _slope_deg(grid):
    valid = valid_nodes(grid)
    dzdx, dzdy = surface_gradient(
        grid.shape, grid.dx, grid.dy, grid.at_node["topographic__elevation"], valid
    )
    return np.degrees(np.arctan(np.hypot(dzdx, dzdy)))[grid.core_nodes]


def test_shape_spacing_and_fields(grid):
    assert grid.shape == SHAPE
    assert grid.dx == grid.dy == 10.0
    for name in ("topographic__elevation", "soil__depth"):
        assert np.isfinite(grid.at_node[name]).all()


def test_lower_edge_open_others_closed(grid):
    status = grid.status_at_node
    inner_bottom = grid.nodes_at_bottom_edge[1:-1]
    assert (status[inner_bottom] == grid.BC_NODE_IS_FIXED_VALUE).all()
    for edge in (
        grid.nodes_at_top_edge,
        grid.nodes_at_left_edge[1:],
        grid.nodes_at_right_edge[1:],
    ):  # the lower corners belong to the open edge
        assert (status[edge] == grid.BC_NODE_IS_CLOSED).all()
    assert grid.core_nodes.size == (SHAPE[0] - 2) * (SHAPE[1] - 2)


def test_slopes_from_gentle_floors_to_steep_flanks(grid):
    slope = _slope_deg(grid)
    assert np.percentile(slope, 5) < 5.0  # valley floors
    assert 33.0 < slope.max() < 42.0  # steep flanks, no cliffs
    assert 0.0 < np.mean(slope > 30.0) < 0.2  # steep ground is a small part


def test_soil_within_bounds_and_thinner_on_steep_ground(grid):
    soil = grid.at_node["soil__depth"]
    assert soil.min() >= 0.5 - 1e-12 and soil.max() <= 1.5 + 1e-12
    slope = _slope_deg(grid)
    core = soil[grid.core_nodes]
    assert (core[slope <= 20.0] == 1.5).all()
    assert core[slope > 30.0].max() < 1.5


def test_outlet_is_the_lowest_edge_and_deterministic(grid):
    z = grid.at_node["topographic__elevation"].reshape(SHAPE)
    assert z[0].min() == z.min()  # the channel leaves through the open lower edge
    again = ridge_and_valley(shape=SHAPE, spacing=10.0)
    assert np.array_equal(
        again.at_node["topographic__elevation"], grid.at_node["topographic__elevation"]
    )


def test_bad_arguments():
    with pytest.raises(ValueError, match="shape"):
        ridge_and_valley(shape=(2, 10))
    with pytest.raises(ValueError, match="spacing"):
        ridge_and_valley(shape=(10, 10), spacing=0.0)
    with pytest.raises(ValueError, match="relief_modulation"):
        ridge_and_valley(shape=(10, 10), relief_modulation=1.5)
