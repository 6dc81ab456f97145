"""The bursts of a step: rounds, their cost, the progress bar, and the rest rules.

A step advances every active patch to the step's end in rounds (:func:`round_jobs`): each
round runs a burst of each patch's block model (:func:`~landlab_mdslide.burst.burst`, here or
as Dask tasks), then looks at the patches (exports, growth, entrainment, rest). The cost
estimate (:func:`jobs_cost`) warns (:class:`BurstCostWarning`) and shows progress.
"""

from __future__ import annotations

import contextlib
import math
import warnings

import numpy as np
from tqdm.auto import tqdm

from .. import coupling as cp
from .. import patches as pt
from ..burst import burst
from ..md._callers import caller_stacklevel

#: Block-model steps a burst may take while blocks move, between two looks at the blocks
#: (entrainment, window growth), at least / at most.
MIN_ROUND_STEPS, MAX_ROUND_STEPS = 20, 2000
#: Block steps (blocks x MD steps) of one patch's burst in a round at most, above the least
#: round: the progress bar then moves every few seconds whatever the size of the patches.
MAX_ROUND_BLOCK_STEPS = 2 * 10**7
#: Computing time of one moving block's MD step, for the cost estimate of the bursts: about
#: 100 ns on one thread, the upper end of what a grid patch takes with its walls, contacts,
#: dashpots and list rebuilds (70-100 ns in the Mt. St. Helens storm of
#: ``benchmarks/bench_terrain.py``; 42-49 ns for the lattice of ``bench_md.py``, 2-core Xeon,
#: 2026, ``docs/performance.md``).
SECONDS_PER_BLOCK_STEP = 1e-7
#: The same for a static block (8-11 ns with the quiescent skip off, the upper end kept; the
#: skip crosses a patch with no moving block at almost no cost).
SECONDS_PER_STATIC_BLOCK_STEP = 1.5e-8
#: Computing seconds per model second of runout above which a step warns
#: (:class:`BurstCostWarning`): the block model would run slower than the landslide.
COST_WARNING_RATIO = 1.0
#: A step whose bursts may need more computing than this (upper bound) shows a progress bar
#: (on a terminal or in a notebook; tqdm's rule).
PROGRESS_MIN_S = 5.0
#: A patch whose fastest block stays below this many sticking speeds for ``REST_TIME_S`` of
#: model time is at rest: a pile of blocks jammed by stiff contacts jitters at about the
#: sticking speed, going nowhere (at most ``3 v_d * 10 s = 0.3 m`` at the defaults).
REST_SPEED_FACTOR, REST_TIME_S = 3.0, 10.0
#: A patch whose fastest block has gone this many cells (its speed at the looks between
#: rounds times the time between them) while no block stood on a node the patch had not
#: covered goes round in circles, and is at rest too (:func:`~.patches.note_confinement`):
#: on cell-wise gravity, which is not the gradient of one surface, a block can orbit a cell
#: corner where the cells' downslope directions circulate, gaining energy on every loop,
#: or rattle across a valley narrower than a cell whose sides are both steeper than its
#: friction holds; neither goes anywhere, and neither would stop by its speed. (A slide's
#: tail that runs down onto its stopped toe over its own origins, for as long, is taken as
#: such too: docs/component.md, limitations.)
CONFINED_CELLS = 10.0


class BurstCostWarning(UserWarning):
    """The block model of a step would run slower than the landslide it simulates.

    Issued before the bursts run, with the blocks, the MD step, the estimated computing time
    per model second of runout and the remedies (see :meth:`MDShallowLandslider.burst_cost`).
    Made an error (``warnings.simplefilter("error", BurstCostWarning)``), it refuses such
    steps, and a refused step changes nothing.
    """


def duration(seconds):
    """``seconds`` as a short text in s, min, h or days.

    Examples
    --------
    >>> duration(5400.0), duration(12.0)
    ('1.5 h', '12 s')
    """
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


def jobs_cost(patches, target_s):
    """Estimate what running ``patches`` to the clock ``target_s`` costs.

    See :meth:`MDShallowLandslider.burst_cost` for the keys of the dict returned.
    """
    moving = [int(p.model.moving_flags.sum()) for p in patches]
    per_s = sum(p.model.n_blocks / p.md_dt_s for p in patches)
    ratio = sum(
        (n * SECONDS_PER_BLOCK_STEP + (p.model.n_blocks - n) * SECONDS_PER_STATIC_BLOCK_STEP)
        / p.md_dt_s
        for p, n in zip(patches, moving, strict=True)
        if n  # a patch with no moving block: crossed by the quiescent skip
    )
    seconds = max((target_s - min((p.time_s for p in patches), default=target_s)), 0.0)
    return {
        "patches": len(patches),
        "blocks": sum(p.model.n_blocks for p in patches),
        "moving_blocks": sum(moving),
        "md_dt_s": min((p.md_dt_s for p in patches), default=math.nan),
        "block_steps_per_s": per_s,
        "ratio": ratio,
        "seconds": seconds,
        "upper_bound_s": per_s * SECONDS_PER_BLOCK_STEP * seconds,  # all sliding, all along
    }


def warn_on_cost(cost, warned_ratio):
    """Warn once for a cost above ``COST_WARNING_RATIO``, again when it doubles.

    Returns the ratio last warned of (``warned_ratio`` when it does not warn).
    """
    ratio = cost["ratio"]
    if ratio <= COST_WARNING_RATIO or ratio < 2.0 * warned_ratio:
        return warned_ratio
    warnings.warn(
        f"MDShallowLandslider: the block model runs slower than the landslide: "
        f"{cost['blocks']:,} blocks ({cost['moving_blocks']:,} moving) in "
        f"{cost['patches']} patch{'es' if cost['patches'] != 1 else ''}, MD step "
        f"{cost['md_dt_s']:.3g} s, make {cost['block_steps_per_s']:.3g} block steps per "
        f"model second, about {ratio:.3g} s of computing per second of runout (at "
        f"{SECONDS_PER_BLOCK_STEP:g} s per moving and {SECONDS_PER_STATIC_BLOCK_STEP:g} s "
        f"per static block step); this step allows {cost['seconds']:,.0f} s of runout, up "
        f"to {duration(cost['upper_bound_s'])} if every block slides for all of it. "
        "Remedies: fewer blocks_per_cell (the cost grows as "
        "its cube) or a smaller youngs_modulus_pa (the MD step grows as 1/sqrt(E)). "
        "warnings.simplefilter('error', "
        "BurstCostWarning) refuses such steps (a refused step changes nothing).",
        BurstCostWarning,
        stacklevel=caller_stacklevel(),
    )
    return ratio


def round_jobs(patches, rate_m_per_s, target_s, terrain, cell_m):
    """Return the bursts of a round: ``(patch, water per step, MD steps, moving steps)``.

    Each patch runs to ``target_s`` at most, and while its blocks move for about the time
    its fastest block takes to cross a cell (``cell_m``), within the round bounds.
    """
    jobs = []
    for patch in patches:
        n_steps = int(math.floor((target_s - patch.time_s) / patch.md_dt_s + 1e-9))
        if n_steps <= 0:
            continue
        under = patch.nodes_under(terrain)
        rate = np.where(under >= 0, rate_m_per_s[np.maximum(under, 0)], 0.0)
        speed = float(np.sqrt(patch.model.vx**2 + patch.model.vy**2).max())
        moving_steps = (
            MAX_ROUND_STEPS
            if speed == 0
            else int(min(max(cell_m / (speed * patch.md_dt_s), MIN_ROUND_STEPS), MAX_ROUND_STEPS))
        )
        by_work = MAX_ROUND_BLOCK_STEPS // max(patch.model.n_blocks, 1)
        moving_steps = max(min(moving_steps, by_work), MIN_ROUND_STEPS)
        water = cp.WATER_DENSITY * rate * patch.area_m2 * patch.md_dt_s
        jobs.append((patch, water, n_steps, moving_steps))
    return jobs


def note_motion(patch, terrain, rest_speed_m_per_s):
    """Look at a patch after a round: how slow it is, and whether it gets anywhere."""
    model = patch.model
    fastest = float(np.sqrt(model.vx**2 + model.vy**2).max()) if model.n_blocks else 0.0
    since_s = patch.start_s if patch.looked_at_s is None else patch.looked_at_s
    patch.looked_at_s = patch.time_s
    pt.note_confinement(patch, terrain, fastest, patch.time_s - since_s)
    if not patch.had_motion or fastest >= rest_speed_m_per_s:
        patch.slow_for_s = 0.0
        return
    # slow only since the latest block started to move (a fresh trigger starts slow)
    started = model.trigger_time[np.isfinite(model.trigger_time)]
    latest_start_s = patch.start_s + float(started.max()) if started.size else since_s
    patch.slow_for_s += max(patch.time_s - max(since_s, latest_start_s), 0.0)


class Bursts:
    """The component's rounds of bursts, to the end of a sub-step."""

    def _advance_patches(self, rate_m_per_s, target_s, dt):
        """Run every patch to ``target_s`` in rounds, looking at the patches after each."""
        terrain = self._terrain() if self._state.patches else None
        with contextlib.ExitStack() as stack:
            bar, done_s = None, 0
            while True:
                jobs = self._jobs(rate_m_per_s, target_s, terrain)
                if not jobs:
                    break
                cost = jobs_cost([job[0] for job in jobs], target_s)
                state = self._state
                state.cost_warned_ratio = warn_on_cost(cost, state.cost_warned_ratio)
                if bar is None and cost["upper_bound_s"] > PROGRESS_MIN_S:
                    bar = stack.enter_context(_progress_bar(dt))
                    bar.update(done_s)
                self._run_bursts(jobs, bar)
                self._after_round(jobs, terrain)
                if not self._state.patches:
                    break
                seconds = int(
                    min(min(p.time_s for p in self._state.patches) - (target_s - dt), dt)
                )
                if seconds > done_s:  # whole model seconds done
                    if bar is not None:
                        bar.update(seconds - done_s)
                    done_s = seconds
            if bar is not None:
                bar.update(int(math.ceil(dt)) - done_s)  # the step is done

    def _jobs(self, rate_m_per_s, target_s, terrain):
        cell = min(self._grid.dx, self._grid.dy)
        return round_jobs(self._state.patches, rate_m_per_s, target_s, terrain, cell)

    def _after_round(self, jobs, terrain):
        """Look at the patches after a round: motion, exports, growth, entrainment, rest."""
        rest_speed = REST_SPEED_FACTOR * self._options.v_threshold_m_per_s
        for patch, _, _, _ in jobs:
            patch.had_motion |= bool(np.isfinite(patch.model.trigger_time).any())
            note_motion(patch, terrain, rest_speed)
            if patch in self._state.patches:
                self._export_from(patch, terrain)
            if patch.model.edge_reached and patch in self._state.patches:
                self._grow_to_blocks(patch, terrain)
        if self._options.entrainment:
            self._entrain(terrain)
        self._dissolve_rested(terrain)

    def _run_bursts(self, jobs, bar=None):
        """Run the bursts of ``jobs`` (here, or on the Dask client) and keep their models."""
        if self._client is None:
            models = []
            for k, (p, w, n, m) in enumerate(jobs):
                if bar is not None:
                    bar.set_postfix_str(f"patch {k + 1}/{len(jobs)}, {p.model.n_blocks:,} blocks")
                models.append(burst(p.model, w, n, m))
        else:
            futures = [
                self._client.submit(burst, p.model, w, n, m, pure=False, retries=3)
                for p, w, n, m in jobs
            ]
            models = self._client.gather(futures)
        for (patch, _, _, _), model in zip(jobs, models, strict=True):
            patch.model = model

    def _dissolve_rested(self, terrain=None):
        """Hand the patches at rest back to the grid (their motion recorded first)."""
        grid, state = self._grid, self._state
        cell_area = grid.dx * grid.dy
        if terrain is None and state.patches:
            terrain = self._terrain()
        rest_speed = REST_SPEED_FACTOR * self._options.v_threshold_m_per_s
        confined_m = CONFINED_CELLS * min(grid.dx, grid.dy)
        keep = []
        for patch in state.patches:
            if patch.at_rest(rest_speed, REST_TIME_S, confined_m):
                self._record_motion(patch, np.ones(patch.model.n_blocks, dtype=bool))
                state.ledger.dissolve(patch, terrain, cell_area)
            else:
                keep.append(patch)
        state.patches = keep
        mask = grid.at_node["landslide__unstable_mask"]
        mask[:] = False
        for patch in state.patches:
            mask[patch.origin] = True


def _progress_bar(dt):
    """Return the progress bar of a step of ``dt`` model seconds (where tqdm shows bars)."""
    return tqdm(
        total=int(math.ceil(dt)), unit="s", desc="MDShallowLandslider", leave=False, disable=None
    )
