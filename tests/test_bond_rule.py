"""The bond-breaking rule ``Parameters.bond_rule``: ``"rest"`` (default) or ``"cutoff"``.

``"rest"`` breaks a bond stretched past ``rest * r_c / R`` (the same strain for every bond);
``"cutoff"`` is the paper's literal single interaction range: past ``r_c`` for every bond, so
a lattice diagonal (rest ``sqrt(2) R = r_c``) breaks at any stretch.
"""

import math

import numpy as np
import pytest
import xarray as xr

from landlab_mdslide.analysis.kinematics import mean_moving_speed
from landlab_mdslide.md import PAPER, BlockModel, Parameters
from landlab_mdslide.md import _reference as ref

SQUARE_X = np.array([0.0, 0.0, 1.0, 1.0])
SQUARE_Y = np.array([0.0, 1.0, 0.0, 1.0])


def _velocities():
    """Outward velocities of the 2 x 2 square: every bond stretches by 0.1 % per step."""
    return {"vx": 0.1 * (SQUARE_X - 0.5), "vy": 0.1 * (SQUARE_Y - 0.5)}


def _broken_rest_lengths(model):
    _, _, rest, alive = model.bonds()
    return sorted(rest[alive == 0].tolist())


@pytest.mark.parametrize(("rule", "broken"), [("rest", []), ("cutoff", [math.sqrt(2.0)] * 2)])
def test_a_stretched_diagonal_breaks_only_under_the_literal_rule(free_params, rule, broken):
    model = BlockModel(
        SQUARE_X, SQUARE_Y, np.ones(4), free_params.replace(bond_rule=rule), **_velocities()
    )
    assert model.n_bonds == 6  # 4 axial + 2 diagonal
    model.advance(1)  # 0.1 % stretch: far below the 41 % the rest rule allows
    assert model.n_broken == len(broken)
    assert _broken_rest_lengths(model) == pytest.approx(broken)
    model.advance(20)  # 2 % stretch: the axial bonds hold under both rules
    assert model.n_broken == len(broken)


def test_the_literal_rule_keeps_a_resting_lattice_whole():
    # diagonals at exactly r_c are inside the inclusive cutoff: nothing breaks at rest
    params = PAPER.replace(water_per_step=0.0, bond_rule="cutoff")
    model = BlockModel.lattice(12, 6, params, seed=0, quiescent_skip=False)
    model.advance(300)
    assert model.n_broken == 0 and not model.moving.any()
    assert np.abs(model.pair_force_vectors[0]).max() == 0.0


@pytest.mark.parametrize("rule", ["rest", "cutoff"])
def test_kernel_breaks_the_bonds_the_reference_rule_names(free_params, rule):
    params = free_params.replace(bond_rule=rule)
    rng = np.random.default_rng(7)
    model = BlockModel.lattice(12, 8, params)
    # set_positions computes the forces there and breaks what is past the limit
    bi, bj, rest, _ = model.bonds()
    model.set_positions(
        model.x + rng.normal(0, 0.2, model.n_blocks), model.y + rng.normal(0, 0.2, model.n_blocks)
    )
    alive = model.bonds()[3]
    count = model.n_broken
    r = np.hypot(model.x[bi] - model.x[bj], model.y[bi] - model.y[bj])
    expected = ref.bond_breaks(r, rest, params)
    assert count == int(expected.sum()) > 0
    assert np.array_equal(alive == 0, expected)


def test_default_is_the_rest_rule_bit_for_bit():
    assert Parameters() == Parameters(bond_rule="rest") == PAPER
    a = BlockModel.lattice(20, 10, PAPER, seed=0)
    b = BlockModel.lattice(20, 10, PAPER.replace(bond_rule="rest"), seed=0)
    assert a.state().fparams.values[-1] == 0.0  # the saved rule: its index
    ds_a, ds_b = a.run(500), b.run(500)
    xr.testing.assert_identical(ds_a, ds_b)
    for name in ds_a.data_vars:
        assert ds_a[name].values.tobytes() == ds_b[name].values.tobytes(), name
    assert ds_a.attrs["bond_rule"] == "rest"


def test_literal_rule_state_round_trip_continues_bit_for_bit(tmp_path):
    params = PAPER.replace(bond_rule="cutoff")
    whole = BlockModel.lattice(20, 8, params, seed=5)
    full = whole.run(900, record_every=5)
    part = BlockModel.lattice(20, 8, params, seed=5)
    part.run(400, record_every=400)
    path = tmp_path / "state.nc"
    part.state().to_netcdf(path)
    with xr.open_dataset(path) as saved:
        resumed = BlockModel.from_state(saved.load())
    assert resumed.params == params and resumed.state().fparams.values[-1] == 1.0
    rest = resumed.run(500, record_every=5)
    tail = full.isel(time=slice(full.sizes["time"] - rest.sizes["time"], None))
    for name in ("x", "y", "vx", "vy", "moving", "kinetic_energy", "n_broken"):
        assert rest[name].values.tobytes() == tail[name].values.tobytes(), name
    assert resumed.n_broken == whole.n_broken > part.n_broken  # bonds broke after the save


def test_a_state_without_the_rule_is_refused():
    model = BlockModel.lattice(4, 3, PAPER, seed=5)
    state = model.state()
    del state.attrs["bond_rule"]
    with pytest.raises(ValueError, match="bond_rule"):
        BlockModel.from_state(state)
    short = model.state().isel(fparams_dim=slice(0, 11))  # a slot short
    with pytest.raises(ValueError, match="fparams"):
        BlockModel.from_state(short)


@pytest.mark.parametrize("rule", ["rest", "cutoff"])
def test_added_and_kept_blocks_follow_the_rule(free_params, rule):
    model = BlockModel([0.0, 1.0], [0.0, 0.0], [1.0, 1.0], free_params.replace(bond_rule=rule))
    model.add_blocks(SQUARE_X + 10.0, SQUARE_Y, np.ones(4), **_velocities())
    assert model.n_bonds == 7
    model.advance(1)
    expected = [math.sqrt(2.0)] * 2 if rule == "cutoff" else []
    assert _broken_rest_lengths(model) == pytest.approx(expected)
    model.remove_blocks([True, True, False, False, False, False])
    assert model.n_bonds == 6 and model.n_broken == len(expected)
    assert model.state().fparams.values[-1] == float(rule == "cutoff")
    model.advance(20)  # the axial bonds of the square still hold
    assert _broken_rest_lengths(model) == pytest.approx(expected)


def test_paper_preset_under_both_rules():
    """Report broken bonds and the peak mean speed; the literal rule breaks at least as many."""
    params = PAPER.replace(viscosity=0.01)
    broken = {}
    for rule in ("rest", "cutoff"):
        model = BlockModel.lattice(60, 20, params.replace(bond_rule=rule), seed=0)
        ds = model.run(3000, record_every=10)
        speed = float(np.hypot(ds.vx, ds.vy).mean("block").max())
        moving_speed = float(mean_moving_speed(ds).max())
        broken[rule] = model.n_broken
        print(
            f"\nbond_rule={rule!r}: {model.n_broken} of {model.n_bonds} bonds broken, "
            f"max mean speed {speed:.4f}, max mean speed of the moving blocks "
            f"{moving_speed:.4f}"
        )
    assert broken["cutoff"] >= broken["rest"]
