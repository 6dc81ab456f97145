import math

import numpy as np
import pytest

from landlab_mdslide.md import BlockModel, pair_energy, pair_force, wet_friction
from landlab_mdslide.md import _kernels as K
from landlab_mdslide.md import _reference as ref
from landlab_mdslide.md.arrays import bond_tables


@pytest.mark.parametrize("exponent", [1.0, 0.5, 2.0, 1.7])
def test_pair_law_sign_and_zero(exponent):
    k, rest = 3.0, 1.3
    assert pair_force(rest, rest, k, exponent) == 0.0
    for r in np.linspace(0.3, 0.99, 7) * rest:
        assert pair_force(r, rest, k, exponent) > 0.0  # repulsive below
    for r in np.linspace(1.01, 1.9, 7) * rest:
        assert pair_force(r, rest, k, exponent) < 0.0  # attractive above


@pytest.mark.parametrize("exponent", [1.0, 0.5, 2.0, 1.7])
def test_force_is_minus_energy_gradient(exponent):
    k, rest, h = 2.5, 1.0, 1e-6
    assert pair_energy(rest, rest, k, exponent) == 0.0
    for r in np.linspace(0.6, 1.9, 14):
        dU = pair_energy(r + h, rest, k, exponent) - pair_energy(r - h, rest, k, exponent)
        assert pair_force(r, rest, k, exponent) == pytest.approx(-dU / (2 * h), rel=1e-6, abs=1e-9)


def test_energy_b1_is_the_paper_potential():
    r = np.linspace(0.5, 2.0, 9)
    expected = 4.0 * 1.0 * (np.log(r) + 1.0 / r - 1.0)
    assert np.allclose([pair_energy(v, 1.0, 4.0, 1.0) for v in r], expected)


def test_unbonded_pair_is_cut_off_inclusively(free_params):
    # two blocks apart: no bond at construction; approach them to just in / just out
    p = free_params
    for r, inside in [(math.sqrt(2.0), True), (math.sqrt(2.0) * (1 + 1e-6), False), (1.2, True)]:
        m = BlockModel(np.array([0.0, 5.0]), np.zeros(2), np.ones(2), p)
        m.set_positions([0.0, r], [0.0, 0.0])
        fx, _ = m.pair_force_vectors
        expected = pair_force(r, 1.0, p.stiffness, 1.0) if inside else 0.0
        assert m.n_bonds == 0
        assert fx[1] == pytest.approx(expected) and fx[0] == pytest.approx(-expected)


def test_wet_friction_limits():
    assert wet_friction(0.8, 0.4, 0.0, 2.0) == 0.8
    assert wet_friction(0.8, 0.4, 2.0, 2.0) == pytest.approx(0.4 + 0.4 * math.exp(-1.0))
    assert wet_friction(0.8, 0.4, 5.0, math.inf) == 0.8


def _random_blocks(rng, n=150):
    x = rng.uniform(0, 12, n)
    y = rng.uniform(0, 6, n)
    keep = np.ones(n, bool)
    for i in range(n):  # no two closer than 0.3 (a valid configuration)
        if keep[i]:
            d = np.hypot(x - x[i], y - y[i])
            keep[(d < 0.3) & (np.arange(n) > i)] = False
    return x[keep], y[keep]


def _neighbours(x, y, r_max, capacity=20000):
    no_bonds = bond_tables(np.empty(0), np.empty(0), np.empty(0), np.empty(0), x.size)
    ptr = np.zeros(x.size + 1, np.int32)
    nbr_j, count, ok = K.build_neighbours(x, y, r_max, no_bonds, ptr, np.empty(capacity, np.int32))
    owner = np.repeat(np.arange(x.size), np.diff(ptr))
    return list(zip(owner.tolist(), nbr_j[:count].tolist(), strict=True)), ok


def test_neighbour_search_matches_brute_force(rng):
    x, y = _random_blocks(rng)
    for r_max in (0.5, 1.0, 1.7, 3.1):
        entries, ok = _neighbours(x, y, r_max)
        found = {(min(i, j), max(i, j)) for i, j in entries}
        assert ok and len(entries) == 2 * len(found)  # each pair once in either block's list
        assert found == ref.pairs_within(x, y, r_max)


def test_neighbour_search_grows_its_list(rng):
    x, y = _random_blocks(rng)
    entries, ok = _neighbours(x, y, 1.7, capacity=3)
    assert ok and len(entries) == 2 * len(ref.pairs_within(x, y, 1.7))


def test_kernel_forces_match_reference_and_newton(rng, free_params):
    x, y = _random_blocks(rng)
    model = BlockModel(x, y, np.ones(x.size), free_params)
    # displace the blocks so bonds carry force and new unbonded contacts appear
    model.set_positions(x + rng.normal(0, 0.08, x.size), y + rng.normal(0, 0.08, x.size))
    fx, fy = model.pair_force_vectors
    bi, bj, rest, alive = model.bonds()
    bonds = {(int(i), int(j)): r for i, j, r, a in zip(bi, bj, rest, alive, strict=True) if a}
    rfx, rfy = ref.pair_forces(model.x, model.y, bonds, free_params)
    assert np.abs(fx).max() > 0.1
    assert np.allclose(fx, rfx, atol=1e-12) and np.allclose(fy, rfy, atol=1e-12)
    assert abs(fx.sum()) < 1e-12 and abs(fy.sum()) < 1e-12


def test_repulsive_contacts_have_no_attraction(free_params):
    # two unbonded blocks drifting apart through [R, r_c]: attraction only in paper mode
    for attraction, expect_pull in ((True, True), (False, False)):
        model = BlockModel(
            [0.0, 1.5], [0.0, 0.0], [1.0, 1.0], free_params, contact_attraction=attraction
        )
        model.set_positions([0.0, 1.2], [0.0, 0.0])
        model.run(1)
        fx, _ = model.pair_force_vectors
        assert (fx[1] < 0) == expect_pull
        assert (fx[1] == 0.0) == (not expect_pull)
        model.set_positions([0.0, 0.8], [0.0, 0.0])
        model.run(1)
        assert model.pair_force_vectors[0][1] > 0  # contacts always repel when pressed
