"""Bounded cost: a step says what its bursts cost; long quiet steps stay cheap."""

import math
import re
import warnings

import numpy as np
import pytest
from landlab import RasterModelGrid
from slope_grids import planar

import landlab_mdslide.grid.scheduler as scheduler
from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.grid.scheduler import (
    COST_WARNING_RATIO,
    SECONDS_PER_BLOCK_STEP,
    SECONDS_PER_STATIC_BLOCK_STEP,
    BurstCostWarning,
)

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


def fields_of(grid):
    return {name: grid.at_node[name].copy() for name in grid.at_node}


def storm(**options):
    """An 8 x 10 plane under 30 mm/h whose first hour fails nothing and second 48 cells."""
    slider = MDShallowLandslider(planar((8, 10), rain=30.0), **options)
    slider.run_one_step(3600.0)
    return slider


def test_twenty_blocks_per_cell_are_refused_with_the_numbers_before_the_runout():
    # 19,200 blocks at a 0.47 ms MD step ran 180 s with no word; now the step warns as soon
    # as they move (the first round crosses the wait to the trigger), and made an error, it
    # refuses within seconds and changes nothing
    slider = storm(blocks_per_cell=20)
    grid = slider.grid
    before, time_s = fields_of(grid), slider.state.time_s
    with warnings.catch_warnings():
        warnings.simplefilter("error", BurstCostWarning)
        with pytest.raises(BurstCostWarning) as info:
            slider.run_one_step(3600.0)
    message = str(info.value)
    for pattern in (
        r"1\d,\d\d\d blocks \(1\d,\d\d\d moving\) in 1 patch,",  # of 19,200 seeded
        r"MD step 0.000474 s",
        r"[\d.]+ s of computing per second of runout",
        r"allows [\d,]+ s of runout, up to [\d.]+ h if every block slides",
        r"fewer blocks_per_cell",
        r"youngs_modulus_pa",
    ):
        assert re.search(pattern, message), pattern
    ratio = float(re.search(r"about ([\d.]+) s of computing", message)[1])
    assert COST_WARNING_RATIO < ratio <= 4.05
    assert slider.state.time_s == time_s and slider.n_active_patches == 0
    for name, values in before.items():
        assert np.array_equal(grid.at_node[name], values, equal_nan=True), name


def test_the_warning_names_the_callers_line(monkeypatch):
    slider = storm()
    monkeypatch.setattr(scheduler, "COST_WARNING_RATIO", 1e-9)  # this small storm warns
    monkeypatch.setattr(scheduler, "MAX_ROUND_BLOCK_STEPS", 48 * 100)  # once it moves
    with pytest.warns(BurstCostWarning) as record:
        slider.run_one_step(3600.0)
    assert record[0].filename == __file__


def test_a_stiff_soil_warns_with_its_md_step():
    # the MD step shrinks as 1/sqrt(E): 2.1 us at 1e14 Pa, 2.3 s of computing per model second
    slider = storm(youngs_modulus_pa=1e14)
    with warnings.catch_warnings():
        warnings.simplefilter("error", BurstCostWarning)
        with pytest.raises(
            BurstCostWarning, match=r"48 blocks \(48 moving\) in 1 patch, MD step 2.12e-06 s"
        ):
            slider.run_one_step(3600.0)
    assert slider.state.time_s == 3600.0


def test_the_default_storm_does_not_warn_and_its_estimate_adds_up(monkeypatch):
    slider = storm()
    seen = []
    real = scheduler.jobs_cost

    def spy(patches, target_s):
        cost = real(patches, target_s)
        blocks = [(p.model.n_blocks, int(p.model.moving.sum()), p.md_dt_s) for p in patches]
        seen.append((cost, blocks))
        return cost

    monkeypatch.setattr(scheduler, "jobs_cost", spy)
    monkeypatch.setattr(scheduler, "MAX_ROUND_BLOCK_STEPS", 48 * 100)  # several rounds
    with warnings.catch_warnings():
        warnings.simplefilter("error", BurstCostWarning)
        slider.run_one_step(3600.0)
    assert len(seen) > 1  # the rounds were estimated: first waiting, then moving
    first, (cost, patches) = seen[0][0], seen[1]
    assert first["blocks"] == 48 and first["moving_blocks"] == 0 and first["ratio"] == 0.0
    assert cost["blocks"] == sum(n for n, _, _ in patches) == 48
    assert cost["moving_blocks"] == sum(m for _, m, _ in patches) > 0
    assert cost["block_steps_per_s"] == pytest.approx(sum(n / dt for n, _, dt in patches))
    expected = sum(
        (m * SECONDS_PER_BLOCK_STEP + (n - m) * SECONDS_PER_STATIC_BLOCK_STEP) / dt
        for n, m, dt in patches
    )
    assert cost["ratio"] == pytest.approx(expected) and 0 < cost["ratio"] < COST_WARNING_RATIO
    assert cost["upper_bound_s"] == pytest.approx(
        cost["block_steps_per_s"] * SECONDS_PER_BLOCK_STEP * cost["seconds"]
    )


def test_the_warning_is_given_once_and_again_when_the_cost_doubles():
    calls = []
    cost = {
        "patches": 1,
        "blocks": 10,
        "moving_blocks": 10,
        "md_dt_s": 1e-3,
        "block_steps_per_s": 1e7,
        "ratio": 1.0,
        "seconds": 60.0,
        "upper_bound_s": 60.0,
    }
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", BurstCostWarning)
        warned_ratio = 0.0
        for ratio in (0.5, 1.0, 1.5, 1.9, 2.0, 3.0, 4.0, 100.0):
            warned_ratio = scheduler.warn_on_cost({**cost, "ratio": ratio}, warned_ratio)
            calls.append(len(caught))
    # not at or below the limit, once above it, then at each doubling of the last warned
    assert calls == [0, 0, 1, 1, 1, 2, 2, 3]


def test_burst_cost_of_the_active_patches():
    slider = MDShallowLandslider(planar((8, 6), rain=30.0), seed_fs=1.3)  # blocks wait
    for _ in range(2):
        slider.run_one_step(1800.0)
    assert slider.n_active_patches > 0
    cost = slider.burst_cost(100.0)
    models = [p.model for p in slider.state.patches]
    assert cost["blocks"] == sum(m.n_blocks for m in models) == slider.n_blocks
    # blocks waiting to trigger cost nothing now: the quiescent skip crosses the wait
    assert cost["moving_blocks"] == 0 and cost["ratio"] == 0.0 and cost["upper_bound_s"] > 0
    # the patches stand a fraction of an MD step behind the component's clock
    assert cost["seconds"] == pytest.approx(
        100.0, abs=max(p.md_dt_s for p in slider.state.patches)
    )
    assert slider.burst_cost()["upper_bound_s"] == pytest.approx(0.0, abs=1e-3)


def runout_onto_a_floor():
    """A 35 degree slope onto a flat floor, all edges closed: the debris rests on the grid."""
    grid = RasterModelGrid((8, 16), xy_spacing=10.0)
    x = grid.x_of_node
    slope = 500.0 - math.tan(math.radians(35.0)) * np.minimum(x, 80.0)
    grid.add_field("topographic__elevation", slope, at="node")
    grid.add_full("soil__depth", 1.0, at="node")
    grid.add_full("rainfall__flux", 30.0, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    return grid


@pytest.fixture
def counted_bursts(monkeypatch):
    """Count the bursts a step runs, and the block steps they integrate (quiet ones not)."""
    counts = {"bursts": 0, "block_steps": 0}

    def counting(model, water, n_steps, max_moving_steps=None):
        quiet = model.quiet_steps(n_steps) if max_moving_steps is not None else 0
        before = model.step
        out = scheduler.burst.__wrapped__(model, water, n_steps, max_moving_steps)
        counts["bursts"] += 1
        counts["block_steps"] += out.n_blocks * (out.step - before - quiet)
        return out

    counting.__wrapped__ = scheduler.burst
    monkeypatch.setattr(scheduler, "burst", counting)
    return counts


@pytest.mark.parametrize("dt", [1e6, 4e6])
def test_a_long_step_costs_what_its_runout_costs(counted_bursts, dt):
    # the debris rests within the first 1e5 s: a 40x longer step must not run more bursts.
    # Piles that jittered at the sticking speed were kept and stepped (3,365 bursts, 68 s
    # for 1e5 s; 22,914 bursts, 472 s for 1e6 s); a resting patch now dissolves
    runs = {}
    for step_s in (1e5, dt):
        counted_bursts.update(bursts=0, block_steps=0)
        grid = runout_onto_a_floor()
        slider = MDShallowLandslider(grid, update_topography=True)
        slider.run_one_step(step_s)
        assert slider.n_active_patches == 0  # rested and dissolved
        assert grid.at_node["landslide__failed"].sum() == 48
        runs[step_s] = dict(counted_bursts)
    assert 0 < runs[1e5]["bursts"] <= 50
    assert runs[dt] == runs[1e5]


class RecordingBar:
    """A stand-in for tqdm that records what the component tells it."""

    made = []

    def __init__(self, total, **kwargs):
        self.total, self.kwargs, self.updates, self.postfixes = total, kwargs, [], []
        RecordingBar.made.append(self)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def update(self, n):
        self.updates.append(n)

    def set_postfix_str(self, text):
        self.postfixes.append(text)


def test_a_costly_step_shows_a_bar_that_moves_per_patch_and_per_round(monkeypatch):
    # the bar was decided from the blocks at the start of the step: none before the storm's
    # first failure, so a step that seeded 19,200 blocks showed nothing at all
    slider = storm()
    RecordingBar.made = []
    monkeypatch.setattr(scheduler, "tqdm", RecordingBar)
    monkeypatch.setattr(scheduler, "PROGRESS_MIN_S", 0.0)  # this small storm counts as costly
    monkeypatch.setattr(scheduler, "MAX_ROUND_BLOCK_STEPS", 48 * 100)  # rounds of 100 steps
    slider.run_one_step(3600.0)
    (bar,) = RecordingBar.made
    assert bar.total == 3600 and bar.kwargs["disable"] is None  # tqdm.auto: notebooks too
    assert len(bar.postfixes) > 1 and all(p.startswith("patch 1/1, ") for p in bar.postfixes)
    assert sum(bar.updates) == 3600 and len([n for n in bar.updates if n > 0]) > 2


def test_a_cheap_step_shows_no_bar(monkeypatch):
    slider = storm()
    RecordingBar.made = []
    monkeypatch.setattr(scheduler, "tqdm", RecordingBar)
    slider.run_one_step(3600.0)
    assert RecordingBar.made == []


def test_rounds_are_cut_by_their_work(monkeypatch, counted_bursts):
    # a round of a big patch ran 2,000 steps between two looks at it (and two bar updates)
    slider = storm()
    rounds = []
    real = scheduler.round_jobs

    def spy(*args):
        jobs = real(*args)
        rounds.extend((p.model.n_blocks, moving) for p, _, _, moving in jobs)
        return jobs

    monkeypatch.setattr(scheduler, "round_jobs", spy)
    monkeypatch.setattr(scheduler, "MAX_ROUND_BLOCK_STEPS", 48 * 30)
    slider.run_one_step(3600.0)
    assert rounds
    assert all(moving <= max(48 * 30 // n, scheduler.MIN_ROUND_STEPS) for n, moving in rounds)
    assert any(moving == 30 for n, moving in rounds if n == 48)
