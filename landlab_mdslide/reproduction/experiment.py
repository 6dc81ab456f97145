"""The experiments of the reproduction report: the paper's values, the ensembles and their members.

The paper preset's 60 x 20 lattice at the paper's three viscosities, under the two readings of
its viscosity and the two bond rules, each an ensemble of seeds run through
:func:`~landlab_mdslide.ensemble.run_ensemble`; each member recorded as its scalar series
around its first trigger (:func:`paper_member`).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .. import analysis as an
from ..ensemble import run_ensemble
from ..md import PAPER, BlockModel

VISCOSITIES = (0.05, 0.01, 0.0)
#: Seeds of every ensemble (the lattice masses and the rough surface of each member).
SEEDS = tuple(range(10))
#: Analysis window after the first trigger, in steps: the paper's time scale (its runs last
#: about 10^3 steps after the first trigger; continuous rain over 15,000 steps makes the
#: blocks 8.5 times heavier with water and the statistics drift).
WINDOW_STEPS = 1000
#: Windows of the sensitivity table (steps after the first trigger).
WINDOWS = (500, 1000, 2000, 5000)
#: How the paper's viscosity is read: as the drag coefficient of ``F = -mu v`` (``"force"``)
#: or per step, ``F = -(mu / dt) v`` (``"per_step"``; the paper's update is written per step).
READINGS = ("force", "per_step")
BOND_RULES = ("rest", "cutoff")
CHUNK = 500
#: Increments of the mean kinetic energy below this fraction of the largest are round-off
#: (the water weight of blocks at rest in the "moving" state), not events.
KE_NOISE_FLOOR = 1e-6
#: The paper's Table 1 and Table 2 (its values, as printed).
PAPER_TABLE1 = {
    "gaussian": {
        "sse": 2702,
        "r2": 0.991,
        "adj_r2": 0.991,
        "rmse": 7.583,
        "a1": 295.3,
        "b1": 25.26,
        "c1": 3.901,
    },
    "lognormal": {
        "sse": 1.862,
        "r2": 1.0,
        "adj_r2": 1.0,
        "rmse": 0.331,
        "a1": 370.4,
        "b1": 18.07,
        "c1": 0.515,
    },
    "exponential": {
        "sse": 50.4,
        "r2": 0.947,
        "adj_r2": 0.944,
        "rmse": 1.833,
        "a": 15.61,
        "b": -0.168,
    },
    "power_law": {
        "sse": 26.95,
        "r2": 0.972,
        "adj_r2": 0.970,
        "rmse": 1.34,
        "a": 33.28,
        "b": -1.033,
    },
}
PAPER_TABLE2 = {
    0.05: {"sse": 72.41, "r2": 0.9942, "adj_r2": 0.9937, "rmse": 2.691, "a": 152, "b": -2.508},
    0.01: {"sse": 26.31, "r2": 0.9816, "adj_r2": 0.9803, "rmse": 1.324, "a": 37.06, "b": -1.485},
    0.0: {"sse": 119.2, "r2": 0.9979, "adj_r2": 0.9976, "rmse": 2.504, "a": 48.33, "b": -1.183},
}
#: Which law the paper's Table 1 fits at each viscosity.
PAPER_KE_LAW = {0.05: "gaussian", 0.01: "lognormal", 0.0: "power_law"}
#: The definitions of the kinetic-energy increment compared (``analysis``).
KE_DEFINITIONS = ("absolute", "signed", "event")
#: Steps kept before the first trigger in a member's record.
PRE_STEPS = 50


def paper_member(params, seed, nx, ny, n_steps, record_every=1):
    """Run one paper lattice until ``n_steps`` steps after its first trigger.

    A member function for :func:`~landlab_mdslide.ensemble.run_ensemble`: the record of every
    step, reduced to the lattice's scalar series (total kinetic energy, mean speed of the
    moving blocks, blocks started and moving, bonds broken, centre-of-mass shift) on the
    steps from :data:`PRE_STEPS` before the first trigger to ``n_steps`` after it (dim
    ``lag``, steps after the first trigger), so that members of different trigger times
    stack and an ensemble of long runs fits in memory. The wait for the first trigger runs in
    chunks of :data:`CHUNK` steps (the quiescent skip makes it cheap).

    Parameters
    ----------
    params : Parameters
        The preset of the member.
    seed : int
        The member's seed.
    nx, ny : int
        Lattice size.
    n_steps : int
        Steps to run after the first trigger (at most ``100 n_steps`` steps before it).
    record_every : int
        Must be 1 (onsets need every step).

    Returns
    -------
    xarray.Dataset
        dims ``lag`` and ``block`` (``trigger_lag``: each block's first motion, steps after
        the lattice's first trigger, NaN if never); attrs ``first_trigger_step`` (-1: none
        within the budget, and the series are NaN) and ``n_bonds`` as 0-d variables (they
        survive the stacking of an ensemble).

    Examples
    --------
    >>> ds = paper_member(PAPER, 0, 12, 6, 100)
    >>> ds.sizes["lag"], int(ds.n_started.sel(lag=0)) > 0
    (151, True)
    """
    if record_every != 1:
        raise ValueError(f"paper_member records every step, got record_every={record_every}")
    model = BlockModel.lattice(nx, ny, params, seed=seed)
    parts, first = [], -1
    while model.step < (100 * n_steps if first < 0 else first + n_steps):
        ds = model.run(CHUNK, record_every=1)
        parts.append(
            xr.Dataset(
                {
                    "kinetic_energy": ds.kinetic_energy,
                    "mean_speed": an.mean_moving_speed(ds),
                    "n_started": ds.n_started,
                    "n_moving": ds.n_moving,
                    "n_broken": ds.n_broken,
                    "com_shift": ds.com_shift,
                }
            ).swap_dims(time="step")
        )
        started = np.flatnonzero(ds.n_started.values > 0)
        if first < 0 and started.size:
            first = int(ds.step.values[started[0]])
    lags = np.arange(-PRE_STEPS, n_steps + 1)
    series = xr.concat(parts, dim="step").drop_vars("time")
    if first >= 0:
        series = series.reindex(step=first + lags)
    else:
        series = (series.isel(step=slice(0, lags.size)) * np.nan).assign_coords(
            step=lags + 1 + PRE_STEPS
        )
    series = series.assign_coords(lag=("step", lags)).swap_dims(step="lag").drop_vars("step")
    trigger_lag = model.trigger_time / params.dt - first
    series["trigger_lag"] = ("block", np.where(np.isfinite(trigger_lag), trigger_lag, np.nan))
    series["first_trigger_step"] = ((), first)
    series["n_bonds"] = ((), model.n_bonds)
    return series


def _ensemble(params, seeds, n_steps, client):
    return run_ensemble(
        [params] * len(seeds),
        list(seeds),
        nx=60,
        ny=20,
        n_steps=n_steps,
        client=client,
        member=paper_member,
    )


def _viscosity(mu, reading, params=PAPER):
    return mu if reading == "force" else mu / params.dt


def run_ensembles(seeds=SEEDS, client=None):
    """Every ensemble the report needs: ``{(reading, bond_rule, mu): [member, ...]}``.

    ``("force", "rest")`` members run :data:`WINDOWS`'s longest window (the window table);
    the others :data:`WINDOW_STEPS`.
    """
    runs = {}
    plan = [
        ("force", "rest", max(WINDOWS)),
        ("per_step", "rest", WINDOW_STEPS),
        ("force", "cutoff", WINDOW_STEPS),
    ]
    for reading, rule, n_steps in plan:
        for mu in VISCOSITIES:
            if reading == "per_step" and mu == 0.0:
                continue  # no drag under either reading: the same runs as "force"
            params = PAPER.replace(viscosity=_viscosity(mu, reading), bond_rule=rule)
            ens = _ensemble(params, seeds, n_steps, client)
            runs[reading, rule, mu] = [ens.isel(member=k) for k in range(ens.sizes["member"])]
    for rule in ("rest",):
        runs["per_step", rule, 0.0] = runs["force", rule, 0.0]
    return runs
