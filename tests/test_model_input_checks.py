"""The block model refuses what it cannot run, with errors that say what to change."""

import numpy as np
import pytest

from landlab_mdslide.md import PAPER, BlockModel


def _state():
    model = BlockModel.lattice(6, 4, PAPER, seed=1)
    model.run(300, record_every=300)
    return model.state()


def _damaged(change):
    state = _state().copy(deep=True)
    change(state)
    return state


def _set(name, index, value):
    def change(state):
        values = state[name].values.copy()
        values[index] = value
        state[name] = (state[name].dims, values)

    return change


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (_set("bond_i", 0, 10**6), "bond ends outside"),  # a segfault before
        (_set("bond_j", 3, -5), "bond ends outside"),
        (_set("x", 2, np.nan), "x holds non-finite"),
        (_set("blocks", (0, 1), -1.0), "mass must be valid"),
        (_set("blocks", (5, 2), np.inf), "drag must be valid"),  # the kernels take it finite
        (_set("bond_alive", 1, 3), "bad bond flags"),
        (_set("bond_rest", 0, 0.0), "rest lengths"),
        (_set("moving_flags", 0, 7), "moving flags"),
        (_set("nbr_ptr", 3, 10**6), "neighbour list"),
    ],
)
def test_a_damaged_state_is_refused(change, match):
    with pytest.raises(ValueError, match=match):
        BlockModel.from_state(_damaged(change))


def test_a_state_with_fewer_blocks_than_its_bonds_refer_to_is_refused():
    state = _state()
    fewer = state.isel(block=slice(0, 10))  # bonds still name blocks up to 23
    with pytest.raises(ValueError, match="BlockModel state is invalid"):
        BlockModel.from_state(fewer)


def test_an_intact_state_still_loads_and_continues():
    state = _state()
    model = BlockModel.from_state(state)
    model.run(10)
    assert model.step == 310


def test_drag_beyond_the_explicit_step_limit_is_refused():
    # damping 1e6 gave "reduce dt" at every dt the user tried; the limit is dt drag / m < 2
    with pytest.raises(ValueError, match=r"dt drag / m = .* must be < 2; use dt < "):
        BlockModel.lattice(3, 3, PAPER.replace(viscosity=1e6))
    BlockModel.lattice(3, 3, PAPER.replace(viscosity=150.0))  # dt drag / m = 1.5 (masses ~1)


def test_an_overlap_with_a_law_that_barely_repels_says_so(free_params):
    model = BlockModel(
        [0.0, 1.5], [0.0, 0.0], [1.0, 1.0], free_params.replace(stiffness=0.0), vx=[5.0, -5.0]
    )
    with pytest.raises(FloatingPointError, match="barely repels .* raise stiffness"):
        model.run(100)


def test_an_overlap_names_both_remedies_and_the_barrier(free_params):
    p = free_params.replace(stiffness=1e-3)
    model = BlockModel([0.0, 1.2], [0.0, 0.0], [1.0, 1.0], p, vx=[10.0, -10.0])
    with pytest.raises(
        FloatingPointError, match=r"reduce dt\), or .* barrier of about 0.0067 \(raise stiffness"
    ):
        model.run(100)


def test_zones_too_small_to_allocate_are_refused_before_allocating():
    with pytest.raises(ValueError, match=r"zone_size = 1e-06 makes .* GiB of surface"):
        BlockModel.lattice(10, 10, PAPER.replace(zone_size=1e-6))


def test_block_arrays_that_share_memory_are_refused_before_a_step():
    # the kernels are compiled noalias: two arrays over one buffer would give wrong forces
    model = BlockModel.lattice(6, 4, PAPER, seed=1)
    model.vy = model.vx
    x_before = model.x.copy()
    with pytest.raises(ValueError, match="share memory"):
        model.advance(10)
    assert model.step == 0
    np.testing.assert_array_equal(model.x, x_before)


def test_arrays_made_to_share_memory_after_a_run_are_refused_too():
    # the check is skipped for the arrays it last passed, not for arrays swapped in since
    model = BlockModel.lattice(6, 4, PAPER, seed=1)
    model.advance(5)
    model.vy = model.vx
    with pytest.raises(ValueError, match="share memory"):
        model.advance(5)
    assert model.step == 5


def test_disjoint_tells_overlapping_views_from_separate_arrays():
    from landlab_mdslide.md._noalias import disjoint

    base = np.zeros((3, 5))
    assert disjoint([base[0], base[1], base[2], np.zeros(5)])
    assert not disjoint([base[0], base[0, 2:]])
    assert disjoint([base[0], np.zeros(0), np.zeros(0)])


def test_a_state_missing_an_array_or_with_a_wrong_dtype_is_refused():
    state = _state()
    with pytest.raises(ValueError, match="no 'afr'"):
        BlockModel.from_state(state.drop_vars("afr"))
    wrong = state.copy(deep=True)
    wrong["trigger_step"] = wrong["trigger_step"].astype(np.float64)
    with pytest.raises(ValueError, match="trigger_step has dtype float64, not int64"):
        BlockModel.from_state(wrong)


@pytest.mark.parametrize("name", ["x", "y", "vx", "vy"])
def test_a_position_or_velocity_of_the_wrong_length_is_refused_and_changes_nothing(name):
    model = BlockModel.lattice(6, 4, PAPER, seed=1)
    before = getattr(model, name).copy()
    with pytest.raises(ValueError, match=rf"{name} must have shape \(24,\)"):
        setattr(model, name, np.zeros(23))
    np.testing.assert_array_equal(getattr(model, name), before)


def test_a_refused_add_blocks_changes_nothing():
    # the new blocks are refused only once the stability check sees them with their bonds
    model = BlockModel.lattice(4, 2, PAPER, seed=1)
    model.run(50)
    before = model.state()
    with pytest.raises(ValueError, match="beyond the stability limit"):
        model.add_blocks([5.0, 5.0], [0.0, 1.0], [1e-9, 1e-9])
    after = model.state()
    assert (model.n_blocks, model.n_bonds) == (8, 16)
    for name in before.data_vars:
        np.testing.assert_array_equal(after[name].values, before[name].values, name)
    np.testing.assert_array_equal(
        model.run(20).x.values, BlockModel.from_state(before).run(20).x.values
    )


def test_a_read_only_position_array_is_refused():
    model = BlockModel.lattice(4, 2, PAPER, seed=1)
    frozen = np.zeros(8)
    frozen.setflags(write=False)
    with pytest.raises(ValueError, match="vx must be a writeable array"):
        model.vx = frozen


@pytest.mark.parametrize(("name", "dtype"), [("nbr_j", np.int64), ("blocks", np.float32)])
def test_a_state_whose_ledger_or_properties_have_another_dtype_is_refused(name, dtype):
    state = _state()
    state[name] = state[name].astype(dtype)
    with pytest.raises(ValueError, match=f"{name} has dtype"):
        BlockModel.from_state(state)
