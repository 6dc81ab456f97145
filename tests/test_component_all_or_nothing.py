"""No negative soil whatever other components do, and steps that are all or nothing.

1. Soil that another component (or the user) removes, halves or adds under active patches
   between two steps is taken in at the start of the next step: a removal takes the grid's
   soil first and then the soil of the blocks standing on the node (thinned, or taken out
   when nothing is left), so ``soil__depth`` never goes negative, the removed soil stays
   removed, and the change is booked as an external change (``external_soil_volume``), not
   as landslide erosion or deposition::

       sum(soil__depth) dx dy + exported_volume - external_soil_volume = volume at the start
       soil__depth - start = cumulative_deposition - cumulative_erosion + external change

2. A step that fails leaves no trace: what can be checked (output fields present, writeable)
   is checked before anything changes, with a ``FieldError`` naming the field; an error that
   arises mid-step (here a ``FloatingPointError`` in a burst) restores the grid's fields and
   the component's clock, water, ledger and patches as they were before the call.
"""

import copy

import numpy as np
import pytest
from landlab import FieldError, RasterModelGrid
from slope_grids import DX, planar

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.md import BlockModel

RTOL = 1e-9


pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


def waiting():
    """A slope of 35 degrees under 30 mm/h, update_topography, after one hour.

    ``seed_fs=1.1`` seeds the near-critical slope, whose blocks then wait to trigger: a patch
    is active between the steps (at ``seed_fs=1`` its blocks slide and dissolve within the
    step, and no patch is active between steps).
    """
    grid = planar(rain=30.0)
    slider = MDShallowLandslider(grid, update_topography=True, seed_fs=1.1)
    start = start_state(grid)
    slider.run_one_step(3600.0)
    assert slider.n_active_patches == 1 and slider.n_blocks == 20
    return grid, slider, start


def sources(shape=(7, 12), tan=0.6):
    """Every core node a mapped source: one slide released at the first step."""
    grid = RasterModelGrid(shape, xy_spacing=DX)
    grid.add_field("topographic__elevation", 500.0 - tan * grid.x_of_node, at="node")
    grid.add_ones("soil__depth", at="node")
    ids = grid.add_zeros("mass__wasting_id", at="node", dtype=int)
    ids[grid.core_nodes] = 1
    return grid


def moving(steps=2):
    """A mapped slide on the move between steps of 2 s, its blocks off their origin nodes."""
    grid = sources()
    slider = MDShallowLandslider(grid, release="sources", update_topography=True)
    start = start_state(grid)
    for _ in range(steps):
        slider.run_one_step(2.0)
    terrain = slider._terrain()
    assert slider.n_active_patches == 1 and slider.state.patches[0].model.moving.any()
    assert (slider.state.patches[0].nodes_under(terrain) != slider.state.patches[0].origin).all()
    return grid, slider, start


def start_state(grid):
    return {
        "depth": grid.at_node["soil__depth"].copy(),
        "z": grid.at_node["topographic__elevation"].copy(),
        "volume": float(grid.at_node["soil__depth"].sum() * DX * DX),
    }


def assert_books_balance(grid, slider, start, external):
    """The component's balance and the per-node one, with the external change known here.

    ``external`` is the net depth per node that the test added (+) or removed (-) itself.
    """
    depth = grid.at_node["soil__depth"]
    assert (depth >= 0.0).all(), depth.min()
    volume = depth.sum() * DX * DX
    # the soil the test removed stays removed, what it added stays added
    expected = start["volume"] + external.sum() * DX * DX
    assert abs(volume + slider.exported_volume - expected) <= RTOL * start["volume"]
    assert slider.external_soil_volume == pytest.approx(external.sum() * DX * DX, abs=1e-9)
    assert (
        abs(volume + slider.exported_volume - slider.external_soil_volume - start["volume"])
        <= RTOL * start["volume"]
    )
    # the external change is not landslide erosion or deposition
    ero = grid.at_node["landslide__cumulative_erosion"]
    dep = grid.at_node["landslide__cumulative_deposition"]
    assert np.allclose(depth - start["depth"], dep - ero + external, rtol=0.0, atol=1e-9)
    assert ((ero == 0) | (dep == 0)).all()
    if slider.options.update_topography:  # the surface moved with the slides only
        z = grid.at_node["topographic__elevation"]
        assert np.allclose(z - start["z"], dep - ero, rtol=0.0, atol=1e-9)


# ------------------------------------------------------------ 1. no negative soil


def test_soil_zeroed_under_a_waiting_patch_stays_removed_and_is_booked():
    """Zeroed soil__depth under an active patch, then two more steps."""
    grid, slider, start = waiting()
    before = grid.at_node["soil__depth"].copy()
    grid.at_node["soil__depth"][:] = 0.0
    external = -before
    # booked at once, before the next step takes it in
    assert slider.external_soil_volume == pytest.approx(external.sum() * DX * DX, abs=1e-9)
    for _ in range(2):
        slider.run_one_step(3600.0)  # no exception: its own output is good input
        assert_books_balance(grid, slider, start, external)
    assert (grid.at_node["soil__depth"] == 0.0).all()  # the blocks' soil was taken too
    assert slider.n_blocks == 0 and slider.n_active_patches == 0


def test_soil_halved_under_a_moving_slide_thins_its_blocks():
    grid, slider, start = moving()
    depth = grid.at_node["soil__depth"]
    carried = sum(float(p.volume_m3.sum()) for p in slider.state.patches)
    n_blocks = slider.n_blocks
    before = depth.copy()
    depth *= 0.5
    external = depth - before
    slider.run_one_step(2.0)
    assert_books_balance(grid, slider, start, external)
    # the blocks standing on the halved nodes lost half their soil
    after = sum(float(p.volume_m3.sum()) for p in slider.state.patches)
    gone = slider.exported_volume
    assert slider.n_blocks <= n_blocks and after < 0.5 * carried + 1e-9 * carried
    for _ in range(3):
        slider.run_one_step(2.0)
        assert_books_balance(grid, slider, start, external)
    assert slider.exported_volume > gone  # the thinned slide runs on


def test_soil_another_component_moves_from_under_blocks_is_not_created():
    """A diffuser that moves soil from nodes under blocks to others conserves it."""
    grid, slider, start = moving()
    depth = grid.at_node["soil__depth"]
    terrain = slider._terrain()
    under = np.unique(slider.state.patches[0].nodes_under(terrain))
    under = under[(under >= 0) & np.isin(under, grid.core_nodes) & (depth[under] > 0)]
    before = depth.copy()
    taken = 0.5 * depth[under]
    depth[under] -= taken
    depth[grid.core_nodes[0]] += taken.sum()  # put where no block stands
    external = depth - before
    assert abs(external.sum()) < 1e-12 and (external[under] < 0).all()
    for _ in range(3):
        slider.run_one_step(2.0)
        assert_books_balance(grid, slider, start, external)


def test_soil_added_under_a_waiting_patch_is_kept_and_booked():
    grid, slider, start = waiting()
    mask = grid.at_node["landslide__unstable_mask"].copy()
    depth = grid.at_node["soil__depth"]
    before = depth.copy()
    depth[mask] += 0.25
    external = depth - before
    slider.run_one_step(3600.0)
    assert_books_balance(grid, slider, start, external)
    assert (grid.at_node["soil__depth"][mask] >= 0.25).all()
    slider.run_one_step(3600.0)
    assert_books_balance(grid, slider, start, external)


def test_external_volume_is_zero_without_other_components():
    grid, slider, start = moving(steps=3)
    assert slider.external_soil_volume == 0.0
    assert_books_balance(grid, slider, start, np.zeros(grid.number_of_nodes))


# ------------------------------------------------------------ 2. all or nothing


def grid_copy(grid):
    return {
        at: {name: np.array(grid[at][name], copy=True) for name in grid[at]}
        for at in ("node", "link", "patch", "corner", "face", "cell", "grid")
    }


def component_copy(slider):
    """Deep copies of what a step changes in the component."""
    return {
        "time": slider.time,
        "water_balance": copy.deepcopy(slider.water_balance),
        "water": [
            a.copy()
            for a in (slider.state.water_m, slider.state.unsaturated_m, slider.state.saturated_m)
        ],
        "exported": slider.exported_volume,
        "external": slider.external_soil_volume,
        "entrained": slider.entrained_volume,
        "ledger": copy.deepcopy(vars(slider.state.ledger)),
        "blocks": [
            (p.model.step, p.model.x.copy(), p.model.vx.copy(), p.volume_m3.copy(), p.window)
            for p in slider.state.patches
        ],
        "n_patches_made": slider.state.n_patches_made,
        "sources_done": slider.state.sources_done,
    }


def assert_same(a, b, where=""):
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for key in a:
            assert_same(a[key], b[key], f"{where}/{key}")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{k}]")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, where
        assert np.array_equal(a, b, equal_nan=True), where
    else:
        assert a == b or (a != a and b != b), where


def twins(make):
    """Two identical runs of ``make``; the second never fails (the reference)."""
    return make(), make()


def test_read_only_output_field_is_refused_before_anything_changes():
    """It gave numpy's "assignment destination is read-only" after the clock moved on."""
    (grid, slider, _), (ref_grid, ref, _) = twins(moving)
    grid.at_node["landslide__displacement"].flags.writeable = False
    grid_before, before = grid_copy(grid), component_copy(slider)
    with pytest.raises(FieldError, match=r"landslide__displacement .*read-only"):
        slider.run_one_step(2.0)
    assert_same(grid_copy(grid), grid_before)
    assert_same(component_copy(slider), before)
    grid.at_node["landslide__displacement"].flags.writeable = True
    slider.run_one_step(2.0)
    ref.run_one_step(2.0)
    assert_same(grid_copy(grid), grid_copy(ref_grid))
    assert_same(component_copy(slider), component_copy(ref))


@pytest.mark.parametrize("name", ["soil__depth", "topographic__elevation"])
def test_read_only_field_the_step_writes_is_refused(name):
    grid, slider, _ = waiting()
    grid.at_node[name].flags.writeable = False
    grid_before, before = grid_copy(grid), component_copy(slider)
    with pytest.raises(FieldError, match=rf"{name} .*read-only"):
        slider.run_one_step(3600.0)
    assert_same(grid_copy(grid), grid_before)
    assert_same(component_copy(slider), before)


def test_output_field_removed_between_steps_is_refused_before_anything_changes():
    """It gave a bare FieldError('landslide__failed') mid-step."""
    (grid, slider, _), (ref_grid, ref, _) = twins(moving)
    failed = grid.at_node.pop("landslide__failed")
    grid_before, before = grid_copy(grid), component_copy(slider)
    with pytest.raises(FieldError, match=r"landslide__failed is an output .* not on the grid"):
        slider.run_one_step(2.0)
    assert_same(grid_copy(grid), grid_before)
    assert_same(component_copy(slider), before)
    grid.add_field("landslide__failed", failed, at="node")
    slider.run_one_step(2.0)
    ref.run_one_step(2.0)
    assert_same(grid_copy(grid), grid_copy(ref_grid))


def test_read_only_output_field_is_refused_at_construction():
    grid = planar(rain=30.0)
    grid.add_zeros("landslide__erosion", at="node").flags.writeable = False
    before = grid_copy(grid)
    with pytest.raises(FieldError, match=r"landslide__erosion .*read-only"):
        MDShallowLandslider(grid)
    assert_same(grid_copy(grid), before)


def test_failure_mid_burst_restores_grid_and_component(monkeypatch):
    """A FloatingPointError in a burst, after earlier rounds of the step had run."""
    advance = BlockModel.advance
    calls = []

    def counting(self, n_steps, progress=None):
        calls.append(n_steps)
        return advance(self, n_steps, progress)

    def make():
        grid = sources((9, 14))
        slider = MDShallowLandslider(grid, release="sources", update_topography=True)
        slider.run_one_step(2.0)
        return grid, slider

    (grid, slider), (ref_grid, ref) = twins(make)
    monkeypatch.setattr(BlockModel, "advance", counting)
    ref.run_one_step(20.0)  # the reference step: how many bursts it takes
    monkeypatch.undo()
    n_calls = len(calls)
    assert n_calls >= 4
    calls.clear()

    def failing(self, n_steps, progress=None):
        calls.append(n_steps)
        if len(calls) == n_calls // 2 + 1:
            raise FloatingPointError("overflow encountered in the burst")
        return advance(self, n_steps, progress)

    grid_before, before = grid_copy(grid), component_copy(slider)
    monkeypatch.setattr(BlockModel, "advance", failing)
    with pytest.raises(FloatingPointError, match="overflow encountered in the burst"):
        slider.run_one_step(20.0)
    monkeypatch.undo()
    assert_same(grid_copy(grid), grid_before)
    assert_same(component_copy(slider), before)
    # and it goes on as if nothing had happened
    slider.run_one_step(20.0)
    assert_same(grid_copy(grid), grid_copy(ref_grid))
    assert_same(component_copy(slider), component_copy(ref))


def test_external_changes_survive_a_save_and_load(tmp_path):
    grid, slider, start = waiting()
    grid.at_node["soil__depth"][:] *= 0.5
    slider.run_one_step(3600.0)
    booked = slider.external_soil_volume
    assert booked < 0.0
    slider.save(tmp_path / "state.nc")
    loaded = MDShallowLandslider.load(tmp_path / "state.nc")
    assert loaded.external_soil_volume == pytest.approx(booked, rel=1e-12, abs=1e-12)
