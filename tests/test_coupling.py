"""The grid-block coupling as plain functions: the laws at known values."""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_mdslide import coupling as cp
from landlab_mdslide.synthetic import uniform_terrain


def test_the_effective_stress_fraction_at_known_values():
    # rho* = 2000 kg/m2: a water table of 0.5 m takes 500 kg/m2 off, one of 2 m all of it
    load = np.array([2000.0, 2000.0, 2000.0, 0.0])
    fraction = cp.effective_stress_fraction(load, np.array([0.0, 0.5, 2.0, 1.0]))
    assert fraction.tolist() == [1.0, 0.75, 0.0, 1.0]  # no load: 1


def test_the_effective_friction_is_the_friction_times_that_fraction():
    load = cp.column_load(1600.0, 1.0, 0.4)  # 1600 + 400
    assert float(load) == 2000.0
    assert float(cp.effective_friction(0.5, load, 1.0)) == 0.5 * 0.5


def test_the_factor_of_safety_reads_the_same_effective_friction():
    tan_a = math.tan(math.radians(30.0))
    dry = cp.factor_of_safety(tan_a, 1.0, 0.0, 2000.0, 0.5, 0.0)
    wet = cp.factor_of_safety(tan_a, 1.0, 0.4, 1600.0, 0.5, 0.0, pore_water_m=1.0)
    assert float(dry) == pytest.approx(0.5 / tan_a, rel=1e-12)  # tan(phi) / tan(alpha)
    assert float(wet / dry) == pytest.approx(float(cp.effective_stress_fraction(2000.0, 1.0)))
    flat = cp.factor_of_safety(0.0, 1.0, 0.0, 2000.0, 0.5, 0.0)
    assert np.isinf(flat)  # nothing drives


def test_wet_friction_decays_from_dry_to_wet_over_the_wetting_depth():
    mu = cp.wet_friction_coefficient(0.6, [0.0, 0.05, 10.0], 0.8, 0.05)
    assert mu[0] == pytest.approx(0.6) and mu[2] == pytest.approx(0.48)
    assert mu[1] == pytest.approx(0.6 * math.exp(-1) + 0.48 * (1 - math.exp(-1)))


def test_voellmy_turbulence_is_g_over_xi_h_and_none_for_coulomb():
    h = np.array([0.5, 2.0, 0.0])
    drag = cp.voellmy_turbulence(500.0, h)
    assert drag[:2].tolist() == [cp.G / 500.0 / 0.5, cp.G / 500.0 / 2.0]
    assert np.isfinite(drag[2])  # the depth is floored
    assert cp.voellmy_turbulence(math.inf, h).tolist() == [0.0, 0.0, 0.0]


def test_node_kinds_follow_the_statuses_and_nodata():
    grid = RasterModelGrid((3, 4))
    z = grid.add_zeros("topographic__elevation", at="node")
    z[5] = np.nan
    grid.status_at_node[0] = grid.BC_NODE_IS_CLOSED
    kind = cp.node_kinds(grid)
    assert kind[0] == cp.WALL and kind[5] == cp.WALL  # closed, and no elevation
    assert kind[6] == cp.GROUND and kind[1] == cp.OUTLET  # core; open boundary
    status = np.array(grid.status_at_node)
    status[6] = grid.BC_NODE_IS_CLOSED
    assert cp.node_kinds(grid, status)[6] == cp.WALL  # on the statuses given


def test_node_friction_caps_the_voellmy_coefficient_by_the_dry_dynamic_one():
    mu_s, mu_slow, mu_d, mu_dlow = cp.node_friction(np.array([0.6, 0.05]), 0.5, 0.8, 0.85, 0.1)
    assert mu_d.tolist() == pytest.approx([0.51, 0.0425])
    assert mu_dlow.tolist() == pytest.approx([0.1, 0.0425])


def test_a_uniform_terrain_pulls_down_its_slope():
    terrain = uniform_terrain((2, 3), 10.0, slope_deg=30.0)
    assert terrain.g_t == pytest.approx(cp.G * 0.5)
    assert terrain.g_n == pytest.approx(cp.G * math.cos(math.radians(30.0)))
    assert (terrain.down_x == 1.0).all() and (terrain.kind == cp.GROUND).all()
