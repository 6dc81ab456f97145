"""The component on terrain users bring: boundaries, nodata, release modes, runout, entrainment,
interacting patches, grid-aligned blocks, thin soil, cost that follows the slide."""

import math
import time
import warnings

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_mdslide import MDShallowLandslider, synthetic
from landlab_mdslide import patches as pt
from landlab_mdslide.grid import scheduler

DX = 10.0


def plane(shape, slope_deg, depth=1.0, closed=(False, False, False, False)):
    """A plane dipping east (``-dz/dx``), uniform soil; ``closed`` = right, top, left, bottom."""
    grid = RasterModelGrid(shape, xy_spacing=DX)
    tan = math.tan(math.radians(slope_deg))
    grid.add_field("topographic__elevation", 1000.0 - tan * grid.x_of_node, at="node")
    grid.add_full("soil__depth", depth, at="node")
    grid.set_closed_boundaries_at_grid_edges(*closed)
    return grid


def volume(grid, slider):
    return grid.at_node["soil__depth"].sum() * DX * DX + slider.exported_volume


def source(grid, cols, rows):
    ids = grid.add_zeros("mass__wasting_id", at="node", dtype=int, clobber=True)
    c, r = grid.node_x // DX, grid.node_y // DX
    ids[(c >= cols[0]) & (c < cols[1]) & (r >= rows[0]) & (r < rows[1])] = 1
    return ids


# ------------------------------------------------------------------ release modes


@pytest.mark.parametrize(
    ("release", "sources_fail", "screen_fails"),
    [("sources", True, False), ("unstable", False, True), ("both", True, True)],
)
def test_release_modes(release, sources_fail, screen_fails):
    # left half 20 degrees (stable even wet), a mapped source there; right half 45 degrees,
    # stable dry (FS 1.06) and unstable wet (0.95)
    grid = RasterModelGrid((8, 16), xy_spacing=DX)
    x = grid.x_of_node
    z = np.where(
        x < 80,
        -np.tan(np.radians(20)) * x,
        -np.tan(np.radians(20)) * 80 - np.tan(np.radians(45)) * (x - 80),
    )
    grid.add_field("topographic__elevation", z + 1000.0, at="node")
    grid.add_full("soil__depth", 0.6, at="node")
    grid.add_full("rainfall__flux", 40.0, at="node")
    grid.set_closed_boundaries_at_grid_edges(False, True, True, True)
    ids = source(grid, (2, 5), (2, 6))
    slider = MDShallowLandslider(grid, release=release, cohesion_pa=2300.0)
    for _ in range(3):
        slider.run_one_step(3600.0)
    failed = grid.at_node["landslide__failed"]
    steep = (x > 90) & (grid.status_at_node == grid.BC_NODE_IS_CORE)
    assert bool(failed[ids > 0].any()) == sources_fail
    assert bool(failed[steep].any()) == screen_fails


def test_dry_unstable_inputs_warn_once_with_the_remedies():
    grid = plane((6, 6), 45.0, depth=2.0)
    grid.add_zeros("rainfall__flux", at="node")  # a dry step, said to be meant
    with pytest.warns(UserWarning, match=r"16 of 16 soil-covered core nodes.*release='sources'"):
        slider = MDShallowLandslider(grid, cohesion_pa=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        slider.run_one_step(1.0)  # once only
        MDShallowLandslider(plane((6, 6), 45.0, depth=2.0), cohesion_pa=0.0, release="sources")
        MDShallowLandslider(plane((6, 6), 30.0, depth=1.0))


def test_a_start_too_wet_to_hold_warns_with_the_remedies():
    # stable dry, unstable with the antecedent water table: they fail before any rain
    with pytest.warns(UserWarning, match=r"16 of 16 .* hold when dry are unstable with the wat"):
        MDShallowLandslider(plane((6, 6), 30.0, depth=1.0), antecedent_recharge_mm_per_day=200.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        MDShallowLandslider(plane((6, 6), 30.0, depth=1.0), antecedent_recharge_mm_per_day=0.15)


# ------------------------------------------------------------------ boundaries


def test_closed_edges_are_walls_nothing_leaves_nothing_lands_on_them():
    grid = plane((10, 12), 35.0, closed=(True, True, True, True))
    source(grid, (2, 6), (3, 7))
    slider = MDShallowLandslider(grid, release="sources", update_topography=True)
    v0 = volume(grid, slider)
    z0 = grid.at_node["topographic__elevation"].copy()
    for _ in range(12):
        slider.run_one_step(10.0)
    closed = grid.status_at_node == grid.BC_NODE_IS_CLOSED
    assert slider.exported_volume == 0.0
    assert grid.at_node["landslide__cumulative_deposition"][closed].max() == 0.0
    assert grid.at_node["soil__depth"][closed].tolist() == [1.0] * int(closed.sum())
    assert np.array_equal(grid.at_node["topographic__elevation"][closed], z0[closed])
    assert abs(volume(grid, slider) - v0) < 1e-9 * v0
    # the debris ran down to the lower wall and piled against it
    core = grid.status_at_node == grid.BC_NODE_IS_CORE
    east = core & (grid.node_x == grid.node_x[grid.core_nodes].max())
    assert grid.at_node["landslide__cumulative_deposition"][east].max() > 0.5
    for patch in slider.state.patches:
        under = patch.nodes_under(slider._terrain())
        assert not closed[under].any()


def slide_on_a_plane(hydrology="topmodel"):
    grid = plane((8, 30), 30.0, depth=0.0)
    ids = source(grid, (4, 8), (2, 6))
    grid.at_node["soil__depth"][ids > 0] = 1.0
    slider = MDShallowLandslider(grid, release="sources", hydrology=hydrology)
    slider.run_one_step(5.0)
    return grid, slider


def close_three_nodes_under_the_slide(grid, slider):
    """Close three nodes under the slide's blocks; return them and the soil on them (m3)."""
    (patch,) = slider.state.patches
    under = patch.nodes_under(grid)
    closing = np.unique(under)[:3]
    grid.status_at_node[closing] = grid.BC_NODE_IS_CLOSED
    return closing, float(patch.volume_m3[np.isin(under, closing)].sum())


def test_blocks_on_nodes_closed_under_them_leave_as_exported_with_a_warning():
    grid, slider = slide_on_a_plane()
    exported, n_blocks = slider.exported_volume, slider.n_blocks
    closing, on_them = close_three_nodes_under_the_slide(grid, slider)
    with pytest.warns(UserWarning, match=r"stand on nodes closed since they got there"):
        slider.run_one_step(1.0)
    assert on_them > 0
    assert slider.n_blocks < n_blocks
    assert slider.exported_volume == pytest.approx(exported + on_them, rel=1e-12)
    assert volume(grid, slider) == pytest.approx(16 * 100.0, rel=1e-12)
    assert (grid.at_node["soil__depth"][closing] == 0).all()
    for patch in slider.state.patches:
        assert not np.isin(patch.nodes_under(grid), closing).any()


def test_soil_removed_where_nodes_are_closed_under_a_slide_is_an_external_removal():
    # as jobs.load_dem does for nodata: closed, and no soil; it was booked both as exported
    # and as a removal with nothing to take
    grid, slider = slide_on_a_plane()
    exported = slider.exported_volume
    closing, on_them = close_three_nodes_under_the_slide(grid, slider)
    grid.at_node["soil__depth"][closing] = 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        slider.run_one_step(1.0)
    assert slider.exported_volume == exported
    assert slider.external_soil_volume == pytest.approx(-on_them, rel=1e-12)
    assert slider.state.ledger.unbooked_m3 == 0.0
    assert volume(grid, slider) - slider.external_soil_volume == pytest.approx(1600.0)


@pytest.mark.parametrize("hydrology", ["topmodel", "paper"])
def test_blocks_do_not_walk_onto_nodes_closed_ahead_of_them(hydrology):
    grid, slider = slide_on_a_plane(hydrology)
    (patch,) = slider.state.patches
    X, _ = patch.map_positions()
    column = int(X.max() // DX) + 2
    ahead = np.flatnonzero(grid.node_x // DX == column)
    grid.status_at_node[ahead] = grid.BC_NODE_IS_CLOSED
    slider.run_one_step(3.0)
    for patch in slider.state.patches:
        assert not np.isin(patch.nodes_under(grid), ahead).any()


@pytest.mark.parametrize("kept_up", [False, True])
def test_a_slope_field_left_as_the_slides_change_the_surface_is_warned_of(kept_up):
    grid = plane((8, 30), 30.0, depth=0.0)
    ids = source(grid, (4, 8), (2, 6))
    grid.at_node["soil__depth"][ids > 0] = 1.0
    slope = grid.add_full("topographic__slope", math.tan(math.radians(30.0)), at="node")
    slider = MDShallowLandslider(grid, release="sources", update_topography=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        slider.run_one_step(60.0)  # the slide changes the surface
    if kept_up:
        slope[:] = grid.calc_slope_at_node(grid.at_node["topographic__elevation"])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        slider.run_one_step(1.0)
        slider.run_one_step(1.0)
    stale = [w for w in caught if "has not changed while the surface did" in str(w.message)]
    assert len(stale) == (0 if kept_up else 1)


def test_open_edge_is_an_outlet_that_counts_what_leaves():
    grid = plane((10, 12), 35.0, closed=(False, True, True, True))  # east edge open
    source(grid, (2, 6), (3, 7))
    slider = MDShallowLandslider(grid, release="sources")
    v0 = volume(grid, slider)
    for _ in range(18):
        slider.run_one_step(10.0)
    assert slider.exported_volume > 0.5 * 16 * DX * DX  # most of the 16 source cells left
    assert abs(volume(grid, slider) - v0) < 1e-9 * v0
    outlet = grid.status_at_node == grid.BC_NODE_IS_FIXED_VALUE
    assert grid.at_node["landslide__cumulative_deposition"][outlet].max() == 0.0


def test_nodata_does_not_corrupt_the_gradient_or_the_fs():
    grid = plane((8, 8), 30.0)
    z = grid.at_node["topographic__elevation"]
    hole = (grid.node_x > 25) & (grid.node_x < 45) & (grid.node_y > 25) & (grid.node_y < 45)
    z[hole] = -9999.0
    grid.set_nodata_nodes_to_closed(z, -9999.0)
    grid.at_node["soil__depth"][hole] = 0.0
    slider = MDShallowLandslider(grid)
    fs = grid.at_node["landslide__factor_of_safety"]
    reference = plane((8, 8), 30.0)
    MDShallowLandslider(reference)
    expected = reference.at_node["landslide__factor_of_safety"][grid.core_nodes]
    assert np.allclose(fs[grid.core_nodes], expected, rtol=1e-12)
    with pytest.warns(UserWarning, match="no rainfall__flux"):
        slider.run_one_step(60.0)  # and it runs, dry
    assert np.isfinite(fs[grid.core_nodes]).all()


# ------------------------------------------------------------------ blocks and nodes


def heterogeneous(shape=(9, 10), seed=11):
    rng = np.random.default_rng(seed)
    grid = RasterModelGrid(shape, xy_spacing=DX)
    z = (
        500.0
        - 0.65 * grid.x_of_node
        - 0.2 * grid.y_of_node
        + rng.normal(0, 1.5, grid.number_of_nodes)
    )
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("soil__depth", rng.uniform(0.4, 2.0, grid.number_of_nodes), at="node")
    grid.add_field(
        "soil__internal_friction_angle", rng.uniform(25.0, 40.0, grid.number_of_nodes), at="node"
    )
    grid.add_field(
        "soil__mode_total_cohesion", rng.uniform(0.0, 8000.0, grid.number_of_nodes), at="node"
    )
    grid.add_field("soil__density", rng.uniform(1500.0, 2100.0, grid.number_of_nodes), at="node")
    return grid


@pytest.mark.parametrize("blocks_per_cell", [1, 2])
def test_every_block_reads_its_own_node(blocks_per_cell):
    grid = heterogeneous()
    # its fields, not keywords; random strengths: some nodes unstable dry
    with pytest.warns(UserWarning, match="is used instead of|unstable with no water at all"):
        slider = MDShallowLandslider(
            grid, seed_fs=100.0, blocks_per_cell=blocks_per_cell, release="unstable"
        )
    fs = grid.at_node["landslide__factor_of_safety"].copy()
    slider._seed_unstable(np.ones(grid.number_of_nodes, bool))
    terrain = slider._terrain()
    (patch,) = slider.state.patches
    force, threshold = patch.model.loads()
    assert np.array_equal(patch.nodes_under(terrain), patch.origin)
    ratio = threshold / force
    assert patch.model.n_blocks == grid.number_of_core_nodes * blocks_per_cell**2
    assert np.allclose(ratio, fs[patch.origin], rtol=1e-9, atol=0)
    assert fs[patch.origin].std() > 0.2  # the field really is heterogeneous


def test_isolated_block_on_heterogeneous_ground_triggers_within_one_md_step():
    grid = heterogeneous(shape=(3, 3))
    core = grid.core_nodes[0]
    rain_mm_h = 20.0
    grid.add_full("rainfall__flux", rain_mm_h, at="node")
    grid.at_node["soil__internal_friction_angle"][core] = 33.0
    with pytest.warns(UserWarning, match="is used instead of"):  # its fields, not keywords
        slider = MDShallowLandslider(
            grid, halo_cells=0, seed_fs=100.0, release="unstable", hydrology="paper"
        )

    def fs_of(w):
        return slider._fs(np.full(grid.number_of_nodes, w), grid.at_node["soil__depth"])[core]

    assert fs_of(0.0) > 1.0
    from scipy.optimize import brentq

    water = brentq(lambda w: fs_of(w) - 1.0, 0.0, 2.0, xtol=1e-15)
    t_cross = water / (rain_mm_h * 1e-3 / 3600.0)
    for _ in range(int(t_cross // 3600) + 2):
        slider.run_one_step(3600.0)
    trigger = grid.at_node["landslide__trigger_time"][core]
    assert abs(trigger - t_cross) <= slider.md_dt_s + 1e-6


def test_thin_films_are_not_seeded_and_do_not_shrink_the_md_step():
    grid = plane((6, 8), 40.0, depth=1.0)
    thin = grid.node_x < 35
    grid.at_node["soil__depth"][thin] = 1e-18
    grid.add_full("rainfall__flux", 50.0, at="node")
    with pytest.warns(UserWarning, match="unstable with no water at all"):  # 40 degrees, c = 0
        slider = MDShallowLandslider(grid, cohesion_pa=0.0)
    with pytest.warns(UserWarning, match="unstable with no water at all"):
        dt_thick = MDShallowLandslider(plane((6, 8), 40.0)).md_dt_s
    assert slider.md_dt_s == dt_thick
    slider.run_one_step(600.0)
    for patch in slider.state.patches:
        assert (grid.at_node["soil__depth"][patch.origin] == 0).all()
        assert not thin[patch.origin].any()


def test_diffuser_and_slider_loop_does_little_work(monkeypatch):
    """The films a diffuser leaves (~1e-18 m) seed nothing: the loop's work is the slide's.

    Counted in bursts and block steps (one patch of 8 bursts, 4e5 block steps), with a
    processor-time bound 40 times the loop's 0.8 s for a runaway.
    """
    from landlab.components import DepthDependentDiffuser, ExponentialWeatherer

    counts = {"bursts": 0, "block_steps": 0}
    real_burst = scheduler.burst

    def counting(model, water, n_steps, max_moving_steps=None):
        before = model.step
        out = real_burst(model, water, n_steps, max_moving_steps)
        counts["bursts"] += 1
        counts["block_steps"] += out.n_blocks * (out.step - before)
        return out

    monkeypatch.setattr(scheduler, "burst", counting)

    grid = plane((20, 16), 33.0, depth=0.0, closed=(False, True, True, True))
    grid.add_zeros("bedrock__elevation", at="node")
    grid.at_node["bedrock__elevation"][:] = grid.at_node["topographic__elevation"]
    grid.at_node["soil__depth"][grid.node_x > 60] = 0.8
    grid.at_node["bedrock__elevation"][:] -= grid.at_node["soil__depth"]
    grid.add_zeros("soil_production__rate", at="node")
    grid.add_full("rainfall__flux", 30.0, at="node")
    # rates per second (0.1 mm/yr production, 1 mm/yr transport velocity)
    weatherer = ExponentialWeatherer(
        grid, soil_production_maximum_rate=3e-12, soil_production_decay_depth=0.5
    )
    diffuser = DepthDependentDiffuser(
        grid, soil_transport_velocity=3e-11, soil_transport_decay_depth=0.5
    )
    slider = MDShallowLandslider(grid, update_topography=True)
    start = time.process_time()
    for _ in range(6):
        weatherer.calc_soil_prod_rate()
        diffuser.run_one_step(3600.0)  # leaves films of ~1e-18 m where there was no soil
        slider.run_one_step(3600.0)
    assert time.process_time() - start < 30.0
    assert slider.state.n_patches_made == 1  # the soil-covered part, none on the films
    assert counts["bursts"] <= 50 and counts["block_steps"] <= 2_000_000
    assert np.isfinite(grid.at_node["landslide__factor_of_safety"][grid.core_nodes]).all()


# ------------------------------------------------------------------ runout


def slope_and_fan(slope_deg=33.0, fan_deg=5.0, rows=9, cols=70, break_col=20):
    """A 33 degree slope above a 5 degree fan, sloping east; edges closed except the east."""
    grid = RasterModelGrid((rows, cols), xy_spacing=DX)
    x = grid.x_of_node
    xb = break_col * DX
    z = np.where(x < xb, (xb - x) * np.tan(np.radians(slope_deg)), 0.0) - x * np.tan(
        np.radians(fan_deg)
    )
    grid.add_field("topographic__elevation", z + 500.0, at="node")
    grid.add_full("soil__depth", 0.0, at="node")
    grid.set_closed_boundaries_at_grid_edges(False, True, True, True)
    return grid


def test_debris_released_on_a_steep_slope_stops_on_a_fan_with_a_real_travel_angle():
    grid = slope_and_fan()
    ids = source(grid, (3, 8), (2, 7))
    grid.at_node["soil__depth"][ids > 0] = 2.0
    slider = MDShallowLandslider(grid, release="sources", update_topography=True)
    z0 = grid.at_node["topographic__elevation"].copy()
    v_source = float(grid.at_node["soil__depth"].sum() * DX * DX)
    top_speed = 0.0
    for _ in range(40):
        slider.run_one_step(5.0)
        for patch in slider.state.patches:
            top_speed = max(top_speed, float(np.hypot(patch.model.vx, patch.model.vy).max()))
        if not slider.state.patches:
            break
    assert slider.n_active_patches == 0  # came to rest
    assert slider.exported_volume == 0.0
    dep = grid.at_node["landslide__cumulative_deposition"] > 0.01
    H = z0[ids > 0].max() - z0[dep].min()
    far = np.flatnonzero(dep)[np.argmax(grid.x_of_node[dep])]
    top = np.flatnonzero(ids > 0)[np.argmax(z0[ids > 0])]
    L = math.hypot(
        grid.x_of_node[far] - grid.x_of_node[top], grid.y_of_node[far] - grid.y_of_node[top]
    )
    # deposited on the fan, beyond the slope break
    assert grid.x_of_node[far] > 20 * DX
    # Corominas (1996), debris flows: log10(H/L) = -0.012 - 0.105 log10(V) +- 0.386 (95 %)
    centre = -0.012 - 0.105 * math.log10(v_source)
    assert abs(math.log10(H / L) - centre) < 0.386
    # Rickenmann (1999): L = 1.9 V^0.16 H^0.83; within his data's scatter (a factor 2.6)
    L_r = 1.9 * v_source**0.16 * H**0.83
    assert L_r / 2.6 < L < 2.6 * L_r
    assert 2.0 < top_speed < 40.0  # metres per second, like real debris


def swirl_around_a_corner(turn_deg):
    """Four nodes around a cell corner, each dipping ``tan = 0.6`` inwards turned ``turn_deg``
    clockwise (by the central differences of their neighbours), a 1 m source on one of them.

    Turned, the cells' downslope directions circulate around the corner: cell-wise gravity
    that is not the gradient of any surface.
    """
    n = 10
    z = np.full((n, n), 100.0)
    for r, c in [(4, 4), (4, 5), (5, 4), (5, 5)]:
        px, py = c - 4.5, r - 4.5
        inward, clockwise = -np.array([px, py]), np.array([py, -px])
        turn = math.radians(turn_deg)
        d = math.cos(turn) * inward + math.sin(turn) * clockwise
        gx, gy = -0.6 * d / np.hypot(*d)
        if c == 4:
            z[r, 3] = z[r, 5] - 2 * DX * gx
        else:
            z[r, 6] = z[r, 4] + 2 * DX * gx
        if r == 4:
            z[3, c] = z[5, c] - 2 * DX * gy
        else:
            z[6, c] = z[4, c] + 2 * DX * gy
    grid = RasterModelGrid((n, n), xy_spacing=DX)
    grid.add_field("topographic__elevation", z.ravel(), at="node")
    grid.add_zeros("soil__depth", at="node")[4 * n + 4] = 1.0
    grid.add_zeros("mass__wasting_id", at="node", dtype=int)[4 * n + 4] = 1
    return grid


@pytest.mark.parametrize("turn_deg", [0.0, 31.0])
def test_a_block_circling_a_cell_corner_is_at_rest_within_the_step(turn_deg):
    # turned 31 degrees, the block gained energy on every loop and its patch never came to
    # rest: a day's step took hours; in a pit (0 degrees) it stops by its speed
    grid = swirl_around_a_corner(turn_deg)
    slider = MDShallowLandslider(grid, release="sources")
    slider.run_one_step(600.0)
    assert slider.n_active_patches == 0
    assert volume(grid, slider) == pytest.approx(100.0, abs=1e-9)
    corner = [44, 45, 54, 55]
    assert grid.at_node["soil__depth"][corner].sum() * DX * DX == pytest.approx(100.0)


def test_where_a_patch_went_is_saved_and_a_loaded_one_comes_to_rest_as_the_first(tmp_path):
    grid = swirl_around_a_corner(31.0)
    slider = MDShallowLandslider(grid, release="sources")
    for _ in range(12):  # until it has circled for a while, not yet at rest
        slider.run_one_step(1.0)
        (patch,) = slider.state.patches
        if patch.confined_for_s > 3.0:
            break
    assert patch.confined_for_s > 3.0 and patch.visited_nodes.size > 1
    slider.save(tmp_path / "circling.nc")
    loaded = MDShallowLandslider.load(tmp_path / "circling.nc")
    for each in (slider, loaded):
        each.run_one_step(30.0)
    assert slider.n_active_patches == loaded.n_active_patches == 0
    for name in ("soil__depth", "landslide__displacement"):
        assert np.array_equal(slider.grid.at_node[name], loaded.grid.at_node[name]), name


def test_coulomb_rheology_stops_on_the_slope_voellmy_runs_out():
    reach = {}
    for rheology in ("coulomb", "voellmy"):
        grid = slope_and_fan()
        ids = source(grid, (3, 8), (2, 7))
        grid.at_node["soil__depth"][ids > 0] = 2.0
        slider = MDShallowLandslider(grid, release="sources", rheology=rheology)
        for _ in range(30):
            slider.run_one_step(5.0)
        dep = grid.at_node["landslide__cumulative_deposition"] > 0.01
        reach[rheology] = grid.x_of_node[dep].max()
    # Coulomb (dynamic friction 0.85 tan 32 = 0.53) slides on 33 degrees but stops a few
    # cells past the break; Voellmy debris runs farther out on the fan
    assert reach["coulomb"] < reach["voellmy"] - 2 * DX


# ------------------------------------------------------------------ entrainment


def test_entrainment_mobilises_the_soil_ahead_and_keeps_the_volume_exact():
    grid = slope_and_fan()
    grid.at_node["soil__depth"][(grid.x_of_node > 70) & (grid.x_of_node < 200)] = 0.8
    ids = source(grid, (3, 7), (3, 6))
    grid.at_node["soil__depth"][ids > 0] = 2.0
    grid.add_full("rainfall__flux", 0.0, at="node")
    slider = MDShallowLandslider(grid, release="sources", entrainment=True, cohesion_pa=500.0)
    v0 = volume(grid, slider)
    for _ in range(20):
        slider.run_one_step(5.0)
        assert abs(volume(grid, slider) - v0) < 1e-9 * v0
    source_m3 = 2.0 * (ids > 0).sum() * DX * DX
    assert slider.entrained_volume > 0.1 * source_m3
    eroded_outside = grid.at_node["landslide__cumulative_erosion"][ids == 0].sum() * DX * DX
    assert eroded_outside > 0
    assert slider.entrained_volume >= eroded_outside - 1e-9


# ------------------------------------------------------------------ interacting patches


def valley(rows=9, cols=21, side_deg=35.0):
    """A V-shaped valley along y: two slopes facing each other across the middle column."""
    grid = RasterModelGrid((rows, cols), xy_spacing=DX)
    axis = (cols - 1) / 2 * DX
    z = np.abs(grid.x_of_node - axis) * np.tan(np.radians(side_deg)) - 0.02 * grid.y_of_node
    grid.add_field("topographic__elevation", z + 300.0, at="node")
    grid.add_full("soil__depth", 0.0, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    return grid


def test_patches_sliding_into_each_other_merge_and_never_overlap():
    grid = valley()
    ids = grid.add_zeros("mass__wasting_id", at="node", dtype=int)
    col, row = grid.node_x // DX, grid.node_y // DX
    ids[(col >= 3) & (col <= 5) & (row >= 3) & (row <= 5)] = 1
    ids[(col >= 15) & (col <= 17) & (row >= 3) & (row <= 5)] = 2
    grid.at_node["soil__depth"][ids > 0] = 1.5
    slider = MDShallowLandslider(grid, release="sources")
    v0 = volume(grid, slider)
    slider.run_one_step(0.5)
    assert slider.n_active_patches == 2
    merged = False
    for _ in range(60):
        slider.run_one_step(0.5)
        windows = [p.window for p in slider.state.patches]
        for a in range(len(windows)):  # the invariant: windows stay disjoint
            for b in range(a + 1, len(windows)):
                assert not pt.overlap(windows[a], windows[b])
        for patch in slider.state.patches:
            X, Y = patch.map_positions()
            d = np.hypot(X[:, None] - X[None, :], Y[:, None] - Y[None, :])
            np.fill_diagonal(d, np.inf)
            assert d.min() > 0.5 * DX  # no two blocks ever overlap
        merged |= any(
            ids[p.origin].min() == 1 and ids[p.origin].max() == 2 for p in slider.state.patches
        )
    assert merged
    assert abs(volume(grid, slider) - v0) < 1e-9 * v0


def test_merged_models_conserve_momentum_in_a_collision():
    # two patches on flat frictionless ground, in different planes, thrown at each other
    terrain = synthetic.uniform_terrain((10, 30), DX, slope_deg=0.0, mu_s=0.0)
    rules = pt.BlockRules(1, 5e6, 1e9, 0.0, 0.0, 0.05, math.inf, 0.005)
    soil = pt.BlockSoil(np.full(300, 1.0), np.full(300, 1800.0), np.zeros(300), np.zeros(300))
    disp = np.zeros(300)
    grad = np.zeros(300)
    left = pt.new_patch(
        terrain, soil, rules, np.array([130, 131, 160, 161]), 0.0, grad + 0.1, grad, disp
    )
    right = pt.new_patch(
        terrain, soil, rules, np.array([136, 137, 166, 167]), 0.0, grad, grad - 0.3, disp
    )
    left.model.vx[:] = 0.0
    for patch, speed in ((left, 3.0), (right, -3.0)):
        vx_map = speed
        # plane velocity of a map velocity (vx_map, 0)
        x1, y1 = patch.frame.to_plane(patch.frame.origin_x + vx_map, patch.frame.origin_y)
        patch.model.vx[:] = x1
        patch.model.vy[:] = y1
        patch.model.moving_flags[:] = 1
        patch.model._ledger.counters[0] = patch.model.n_blocks
    pt.merge(left, right, terrain)
    pt.grow(left, terrain, (-1, 31, -1, 11))
    model = left.model

    def map_momentum():
        vX, vY = left.frame.to_map(model.vx, model.vy)
        vX, vY = vX - left.frame.origin_x, vY - left.frame.origin_y
        return np.array([(model.mass * vX).sum(), (model.mass * vY).sum()])

    p0 = map_momentum()
    assert abs(p0[0]) < 1e-6 * np.abs(model.mass * 3.0).sum()  # head-on: zero total
    X0 = left.map_positions()[0].copy()
    assert model.advance(4000) == 4000  # they meet, bounce (contacts only repel), fly apart
    X1 = left.map_positions()[0]
    assert (np.sign(X1 - X0)[:4] < 0).all() and (np.sign(X1 - X0)[4:] > 0).all()
    np.testing.assert_allclose(map_momentum(), p0, atol=1e-6 * np.abs(model.mass * 3).sum())


# ------------------------------------------------------------------ cost


def test_a_patch_costs_its_reach_not_the_grid():
    sizes = []
    for shape in ((30, 30), (200, 200)):
        grid = plane(shape, 35.0, depth=0.0)
        ids = source(grid, (5, 8), (5, 8))
        grid.at_node["soil__depth"][ids > 0] = 1.0
        slider = MDShallowLandslider(grid, release="sources")
        slider.run_one_step(1.0)
        (patch,) = slider.state.patches
        sizes.append(patch.model.surface.layers.nbytes)
        for _ in range(3):
            slider.run_one_step(2.0)
        (patch,) = slider.state.patches
        c0, c1, r0, r1 = patch.window
        under = patch.nodes_under(slider._terrain())
        cols, rows = under % shape[1], under // shape[1]
        # the window has grown with the blocks, and holds them with a margin
        assert c0 < cols.min() and cols.max() < c1 - 1 and r0 < rows.min() and rows.max() < r1 - 1
        assert (c1 - c0) * (r1 - r0) < 0.5 * shape[0] * shape[1] or shape == (30, 30)
    assert sizes[0] == sizes[1]
