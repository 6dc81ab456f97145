"""Regenerate ``docs/reproduction.md``: the paper's experiments as ensembles with intervals.

``mdslide reproduce --out docs/reproduction`` (or :func:`reproduce`) runs the 60 x 20 lattice
of the paper preset at the paper's three viscosities, each as an ensemble of seeds through
:func:`~landlab_mdslide.ensemble.run_ensemble` (on Dask when a client is given), measures what
the paper measures on a window of the paper's time scale after the first trigger, and writes
the figures, the numbers (``numbers.json``) and the report. It also runs the two readings of
the paper's viscosity and the two bond rules. Same seeds, same numbers.
"""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import xarray as xr
from scipy import stats

from . import analysis as an
from .ensemble import run_ensemble
from .md import PAPER, BlockModel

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


# --------------------------------------------------------------------------- ensembles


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


def _window(member, window):
    """Return a member's series on ``[first trigger - 1, first trigger + window]``.

    dims ``time`` (``step`` = steps after the first trigger) and ``block``: what the
    analysis functions take.
    """
    # from the record before the first trigger: an event's gain is measured from there
    rec = member.sel(lag=slice(-1, window)).rename(lag="time")
    return rec.assign_coords(step=("time", rec.time.values))


def _inter_event(rec):
    return an.inter_event_times(rec)


def _ke_samples(rec, definition):
    inc = an.kinetic_energy_increments(rec, definition=definition).values
    inc = inc[np.isfinite(inc)]
    if definition == "signed":
        return inc[np.abs(inc) > KE_NOISE_FLOOR * np.abs(inc).max()] if inc.size else inc
    return inc[inc > KE_NOISE_FLOOR * inc.max()] if inc.size else inc


def _try_fit(samples, kind):
    import warnings

    # curve_fit tries wild parameters on the way: overflows there are not results
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            return an.fit_distribution(samples, kind)
        except (RuntimeError, ValueError):  # no convergence, or too few samples
            return None


def _degenerate(fit):
    """1.0 for a degenerate fit, 0.0 for a sound one, NaN for none (too few samples)."""
    return math.nan if fit is None else float(fit.degenerate)


def _sound(fit):
    """Tell whether the histogram determines the fit's coefficients (a fit, not degenerate)."""
    return fit is not None and not fit.degenerate


def _member_numbers(member, window, dt):
    """Measure what the paper measures on one member's window (a flat dict of numbers)."""
    if int(member.first_trigger_step) < 0:
        return None
    rec = _window(member, window)
    gaps = _inter_event(rec)
    out = {
        "first_trigger_step": int(member.first_trigger_step),
        "blocks_moved": int((member.trigger_lag.values <= window).sum()),
        "broken_bonds": int(rec.n_broken.values[-1]),
        "onsets": int(gaps.size + 1),
        "max_mean_speed": float(np.nanmax(rec.mean_speed.values)),
        "com_shift": float(rec.com_shift.values[-1]),
        "t_star": an.centre_of_mass_start_time(  # model time since the start
            rec.assign_coords(time=(int(member.first_trigger_step) + rec.step) * dt), 0.01
        ),
    }
    fit = _try_fit(gaps, "power_law")
    out["hist_degenerate"] = _degenerate(fit)
    out["b_hist"] = fit.coefficients["b"] if _sound(fit) else math.nan
    out["r2_hist"] = fit.goodness["r2"] if fit else math.nan
    out["n_bins"] = int(fit.x.size) if fit else 0
    geometric = _try_fit(gaps, "exponential")  # the rival law of whole-number gaps
    out["r2_exp_hist"] = geometric.goodness["r2"] if geometric else math.nan
    out["exp_beats_power"] = float(
        bool(fit and geometric and geometric.goodness["r2"] > fit.goodness["r2"])
    )
    try:
        mle = an.fit_power_law(gaps, discrete=True, n_bootstrap=0)
        out["b_mle"], out["xmin_mle"] = mle.exponent, float(mle.xmin)
    except ValueError:
        out["b_mle"], out["xmin_mle"] = math.nan, math.nan
    for definition in KE_DEFINITIONS:
        samples = _ke_samples(rec, definition)
        for kind in an.distributions.KINDS:
            fit = _try_fit(samples, kind)
            out[f"ke_{definition}_{kind}_degenerate"] = _degenerate(fit)
            out[f"ke_{definition}_{kind}_r2"] = fit.goodness["r2"] if fit else math.nan
            if _sound(fit) and kind == "gaussian":
                for name in ("a1", "b1", "c1"):
                    out[f"ke_{definition}_gaussian_{name}"] = fit.coefficients[name]
    return out


#: The definitions of the kinetic-energy increment compared (``analysis``).
KE_DEFINITIONS = ("absolute", "signed", "event")


def interval(values, bounds=(-math.inf, math.inf)):
    """Mean and 95 % confidence interval of the mean (Student t) of the finite ``values``.

    Returns ``(mean, low, high, n)``; NaN where fewer than two values. The interval is
    clipped to ``bounds``, the range the quantity can take (counts are >= 0, R-square <= 1):
    the t interval of a few values near a bound would cross it.

    Examples
    --------
    >>> [round(v, 3) for v in interval([1.0, 2.0, 3.0])[:3]]
    [2.0, -0.484, 4.484]
    >>> [round(v, 3) for v in interval([1.0, 2.0, 3.0], bounds=(0.0, math.inf))[:3]]
    [2.0, 0.0, 4.484]
    """
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], dtype=float)
    if v.size < 2:
        mean = float(v.mean()) if v.size else math.nan
        return mean, math.nan, math.nan, int(v.size)
    half = stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / math.sqrt(v.size)
    low, high = max(v.mean() - half, bounds[0]), min(v.mean() + half, bounds[1])
    return float(v.mean()), float(low), float(high), int(v.size)


def _bounds(key):
    """Return the range a report quantity can take."""
    if "r2" in key:
        return (-math.inf, 1.0)
    if key in (
        "first_trigger_step",
        "blocks_moved",
        "broken_bonds",
        "onsets",
        "n_bins",
        "max_mean_speed",
        "xmin_mle",
        "exp_beats_power",
    ) or key.endswith(("_a1", "_c1", "_degenerate")):
        return (0.0, math.inf)
    return (-math.inf, math.inf)


# ------------------------------------------------------------------------- the runs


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


def _numbers(members, window):
    rows = [_member_numbers(m, window, PAPER.dt) for m in members]
    return [r for r in rows if r is not None], sum(r is None for r in rows)


def summarise(runs):
    """Aggregate the members' numbers: mean, 95 % interval and range of each, per case."""
    table = {}
    for (reading, rule, mu), members in runs.items():
        windows = WINDOWS if (reading, rule) == ("force", "rest") else (WINDOW_STEPS,)
        for window in windows:
            rows, silent = _numbers(members, window)
            keys = sorted({k for r in rows for k in r})
            entry = {"n_members": len(members), "no_trigger": silent}
            for key in keys:
                values = [r.get(key, math.nan) for r in rows]
                mean, low, high, n = interval(values, _bounds(key))
                finite = [v for v in values if np.isfinite(v)]
                entry[key] = {
                    "mean": mean,
                    "low": low,
                    "high": high,
                    "n": n,
                    "min": min(finite) if finite else math.nan,
                    "max": max(finite) if finite else math.nan,
                    "values": values,
                }
            if window == WINDOW_STEPS:
                entry["ke_best"] = _best_laws(rows)
            table[f"{reading}/{rule}/{mu:g}/{window}"] = entry
    return table


def _best_laws(rows):
    """For each KE definition, how many members each law fits best (highest R^2)."""
    out = {}
    for definition in KE_DEFINITIONS:
        counts = dict.fromkeys(an.distributions.KINDS, 0)
        for r in rows:
            r2 = {k: r.get(f"ke_{definition}_{k}_r2", math.nan) for k in counts}
            r2 = {k: v for k, v in r2.items() if np.isfinite(v)}
            if r2:
                counts[max(r2, key=r2.get)] += 1
        out[definition] = counts
    return out


# ------------------------------------------------------------------------ the report


def _ci(entry, key, fmt="{:.3g}"):
    """``mean [low, high]`` of an aggregated number; ``—`` if there is none.

    ``(n = k)`` follows when fewer members than the ensemble's give the number (a fit that
    did not converge on the others, or was degenerate).
    """
    e = entry.get(key)
    if not e or not np.isfinite(e["mean"]):
        return "—"
    few = "" if e["n"] >= entry["n_members"] - entry["no_trigger"] else f" (n = {e['n']})"
    if not np.isfinite(e["low"]):
        return fmt.format(e["mean"]) + few
    return f"{fmt.format(e['mean'])} [{fmt.format(e['low'])}, {fmt.format(e['high'])}]{few}"


def _range(entry, key, fmt="{:.0f}"):
    e = entry.get(key)
    if not e or not np.isfinite(e["min"]):
        return "—"
    return f"{fmt.format(e['min'])}–{fmt.format(e['max'])}"


def _count(entry, key):
    return int(sum(v == 1.0 for v in entry[key]["values"]))


def _fitted(entry, definition, kind="gaussian"):
    """How many members had enough samples for a ``kind`` fit of the ``definition`` KE."""
    return int(entry[f"ke_{definition}_{kind}_degenerate"]["n"])


def _case(table, reading="force", rule="rest", mu=0.0, window=WINDOW_STEPS):
    return table[f"{reading}/{rule}/{mu:g}/{window}"]


def _trend(table, key, reading="force", rule="rest", window=WINDOW_STEPS):
    """Tell whether the ensemble means of ``key`` rise with falling viscosity.

    As the paper's inter-event exponents do; and whether the 95 % intervals of neighbours
    are apart.
    """
    cases = [_case(table, reading, rule, mu, window)[key] for mu in VISCOSITIES]
    means = [c["mean"] for c in cases]
    rising = all(a < b for a, b in zip(means, means[1:], strict=False))
    apart = all(
        a["high"] < b["low"] or b["high"] < a["low"]
        for a, b in zip(cases, cases[1:], strict=False)
    )
    return rising, apart, means


def _report_tables(table):
    lines = {}
    rows = []
    for mu in VISCOSITIES:
        c = _case(table, mu=mu)
        rows.append(
            f"| {mu:g} | {_ci(c, 'first_trigger_step', '{:.0f}')} ({_range(c, 'first_trigger_step')}) "
            f"| {_ci(c, 'blocks_moved', '{:.0f}')} ({_range(c, 'blocks_moved')}) "
            f"| {_ci(c, 'onsets', '{:.0f}')} "
            f"| {_ci(c, 'broken_bonds', '{:.1f}')} ({_range(c, 'broken_bonds')}; "
            f"{sum(v == 0 for v in c['broken_bonds']['values'])} of {c['n_members']} none) "
            f"| {_ci(c, 'max_mean_speed', '{:.3f}')} | {_ci(c, 't_star', '{:.2f}')} "
            f"| {_ci(c, 'com_shift', '{:.3f}')} |"
        )
    lines["summary"] = "\n".join(rows)
    rows = []
    for reading in READINGS:
        for mu in VISCOSITIES:
            c = _case(table, reading=reading, mu=mu)
            rows.append(
                f"| {reading} | {mu:g} | {PAPER_TABLE2[mu]['b']:.4g} | {_ci(c, 'b_hist')} "
                f"| {_ci(c, 'r2_hist', '{:.3f}')} | {_ci(c, 'n_bins', '{:.0f}')} "
                f"| {_ci(c, 'r2_exp_hist', '{:.3f}')} "
                f"| {_count(c, 'exp_beats_power')} of {c['n_members'] - c['no_trigger']} "
                f"| {_ci(c, 'b_mle')} | {_ci(c, 'xmin_mle', '{:.1f}')} |"
            )
    lines["table2"] = "\n".join(rows)
    rows = []
    for mu in VISCOSITIES:
        cells = [_ci(_case(table, mu=mu, window=w), "b_hist") for w in WINDOWS]
        rows.append(f"| {mu:g} | {PAPER_TABLE2[mu]['b']:.4g} | " + " | ".join(cells) + " |")
    lines["windows"] = "\n".join(rows)
    rows = []
    for definition in KE_DEFINITIONS:
        for reading in READINGS:
            for mu in VISCOSITIES:
                if reading == "per_step" and mu == 0.0:
                    continue  # the same runs as "force"
                c = _case(table, reading=reading, mu=mu)
                best = c["ke_best"][definition]
                r2 = " | ".join(
                    _ci(c, f"ke_{definition}_{k}_r2", "{:.3f}") for k in an.distributions.KINDS
                )
                wins = ", ".join(f"{k} {n}" for k, n in best.items() if n)
                rows.append(
                    f"| {definition} | {reading} | {mu:g} | {PAPER_KE_LAW[mu]} | {r2} "
                    f"| {wins or '—'} |"
                )
    lines["table1"] = "\n".join(rows)
    rows = []
    for definition in KE_DEFINITIONS:
        c = _case(table, mu=0.05)
        cells = [
            f"{PAPER_TABLE1['gaussian'][k]:.4g} / {_ci(c, f'ke_{definition}_gaussian_{k}')}"
            for k in ("a1", "b1", "c1")
        ]
        degenerate = (
            f"{_count(c, f'ke_{definition}_gaussian_degenerate')} of {_fitted(c, definition)}"
        )
        rows.append(f"| {definition} | " + " | ".join(cells) + f" | {degenerate} |")
    lines["gauss"] = "\n".join(rows)
    rows = []
    for rule in BOND_RULES:
        for mu in VISCOSITIES:
            c = _case(table, rule=rule, mu=mu)
            rows.append(
                f"| {rule} | {mu:g} | {_ci(c, 'broken_bonds', '{:.1f}')} "
                f"| {_ci(c, 'blocks_moved', '{:.0f}')} | {_ci(c, 'max_mean_speed', '{:.3f}')} "
                f"| {_ci(c, 'b_hist')} |"
            )
    lines["bonds"] = "\n".join(rows)
    return lines


def _smooth(v, width=101):
    v = np.where(np.isfinite(v), v, 0.0)
    return np.convolve(v, np.ones(width) / width, mode="same")


def _fukuzono(member):
    """Forecast from the accelerating phase; 'observed' failure = peak of the mean speed."""
    t = (int(member.first_trigger_step) + member.lag.values) * PAPER.dt
    speed = _smooth(member.mean_speed.values)
    t_obs = float(t[int(np.argmax(speed))])
    t0 = float(t[PRE_STEPS])
    window = (t0 + 0.4 * (t_obs - t0), t0 + 0.85 * (t_obs - t0))
    forecast = an.inverse_velocity_forecast(t, speed, window=window)
    linear = an.inverse_velocity_forecast(t, speed, alpha=2.0, window=window)
    return t, speed, t_obs, window, forecast, linear


def _drag_margin(member, params=PAPER):
    """Drag ``mu v`` at the peak mean speed against the net force on a mean sliding block.

    The net force of a sliding block is gravity less its dynamic friction, ``m* g (sin a -
    mu_d(w) cos a)``, with its water ``w`` of the uniform rain at that step and ``mu_d(w)``
    decayed as paper eq. 4: drag changes the motion when it is a sizeable part of that
    margin, not of the whole friction force.
    """
    member = member.sel(lag=slice(0, WINDOW_STEPS))  # the analysis window
    speed = member.mean_speed.values
    k = int(np.nanargmax(speed))
    step = int(member.first_trigger_step) + int(member.lag.values[k])
    water = params.water_per_step * step
    m_star = params.mass_mean + water
    decay = math.exp(-water / params.water_ref)
    mu_d = params.mu_dlow + (params.mu_d - params.mu_dlow) * decay
    a = params.slope_rad
    margin = m_star * params.g * abs(math.sin(a) - mu_d * math.cos(a))
    friction = m_star * params.g * math.cos(a) * mu_d
    drag = params.viscosity * float(speed[k])
    return {"drag": drag, "margin": margin, "friction": friction, "step": step}


def _figures(runs, table, out):
    with np.errstate(all="ignore"):  # curves of laws that do not fit may be NaN: not errors
        return _draw(runs, table, out)


def _draw(runs, table, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import plot

    def save(fig, name):
        fig.savefig(out / name, dpi=100)
        plt.close(fig)

    first = {mu: runs["force", "rest", mu][0] for mu in VISCOSITIES}
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True, constrained_layout=True)
    for ax, mu in zip(axes, VISCOSITIES, strict=True):
        for member in runs["force", "rest", mu][:5]:
            ax.plot(member.lag, member.mean_speed, lw=0.7, label=f"seed {int(member.seed)}")
        ax.set_ylabel("mean speed")
        ax.set_title(f"viscosity mu = {mu}", fontsize="small")
    axes[0].legend(fontsize="x-small", ncol=5)
    axes[-1].set_xlabel("steps after the first trigger")
    save(fig, "mean_velocity.png")

    fig, axes = plt.subplots(3, 3, figsize=(12, 10), constrained_layout=True)
    for row, definition in zip(axes, KE_DEFINITIONS, strict=True):
        for ax, mu in zip(row, VISCOSITIES, strict=True):
            samples = np.concatenate(
                [
                    _ke_samples(_window(m, WINDOW_STEPS), definition)
                    for m in runs["force", "rest", mu]
                ]
            )
            fit = _try_fit(samples, PAPER_KE_LAW[mu])
            if fit is None:
                ax.text(
                    0.5, 0.5, f"{PAPER_KE_LAW[mu]}: no fit", ha="center", transform=ax.transAxes
                )
            else:
                plot.plot_distribution(fit, ax=ax)
                if PAPER_KE_LAW[mu] == "gaussian":
                    ax.set_xscale("linear")
                    ax.set_yscale("linear")
                ax.legend(fontsize="xx-small")
            ax.set_title(f"{definition} KE increments, mu = {mu}, all seeds", fontsize="small")
    save(fig, "ke_increments.png")

    fig, axes = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
    for ax, mu in zip(axes, VISCOSITIES, strict=True):
        gaps = np.concatenate(
            [_inter_event(_window(m, WINDOW_STEPS)) for m in runs["force", "rest", mu]]
        )
        plot.plot_distribution(an.fit_distribution(gaps, "power_law"), ax=ax)
        ax.legend(fontsize="xx-small")
        ax.set_title(f"inter-event times [steps], mu = {mu}, all seeds", fontsize="small")
    save(fig, "inter_event_times.png")

    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    x = np.arange(len(VISCOSITIES))
    for shift, reading in zip((-0.1, 0.1), READINGS, strict=True):
        cases = [_case(table, reading=reading, mu=mu)["b_hist"] for mu in VISCOSITIES]
        mean = np.array([c["mean"] for c in cases])
        err = np.array([[c["mean"] - c["low"], c["high"] - c["mean"]] for c in cases]).T
        ax.errorbar(
            x + shift,
            mean,
            yerr=err,
            fmt="o",
            capsize=4,
            label=f"ours, viscosity read {reading.replace('_', ' ')}",
        )
    ax.plot(x, [PAPER_TABLE2[mu]["b"] for mu in VISCOSITIES], "k*", ms=10, label="paper")
    ax.set_xticks(x, [f"mu = {mu:g}" for mu in VISCOSITIES])
    ax.set_ylabel("inter-event exponent b (unit bins)")
    ax.legend(fontsize="small")
    save(fig, "exponent_vs_viscosity.png")

    t, speed, t_obs, window, forecast, _ = _fukuzono(first[0.0])
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    plot.plot_inverse_velocity(forecast, t, speed, ax=ax)
    ax.axvline(t_obs, color="tab:red", label=f"observed peak t = {t_obs:.1f}")
    ax.set_ylim(0, 30)
    ax.legend(fontsize="x-small")
    save(fig, "fukuzono.png")

    fig, axes = plt.subplots(2, 1, figsize=(10, 7), constrained_layout=True)
    model = BlockModel.lattice(60, 20, PAPER.replace(viscosity=0.0), seed=0)
    parts = [model.run(1000, record_every=1) for _ in range(3)]
    snap = parts[-1].isel(time=[-1])
    plot.plot_blocks(snap, ax=axes[0], size=4)
    for k, label in ((0, "layers x1-x2"), (29, "layers x30-x31")):
        axes[1].plot(
            np.concatenate([p.time.values for p in parts]),
            np.concatenate([an.layer_displacement(p).values[:, k] for p in parts]),
            label=label,
        )
    axes[1].set_xlabel("time")
    axes[1].set_ylabel("relative mean displacement")
    axes[1].legend(fontsize="small")
    save(fig, "blocks_and_layers.png")

    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    plot.plot_trigger_time_vs_slope(
        PAPER.replace(friction_sd=0.0, cohesion_sd=0.0),
        [0.0, 0.05, 0.1, 0.2],
        np.linspace(29.0, 45.0, 65),
        ax=ax,
    )
    save(fig, "trigger_time_vs_slope.png")
    return {"fukuzono": (t_obs, window, forecast, _)}


def reproduce(out="docs/reproduction", report=None, seeds=SEEDS, client=None, seed=None):
    """Run the ensembles, write the figures and ``numbers.json`` into ``out``, and the report.

    The report goes to ``report`` (default ``<out>.md``). Returns the report's path.

    Parameters
    ----------
    out : str or path
        Folder of the figures and of ``numbers.json``.
    report : str or path, optional
        The Markdown report (default ``<out>.md``).
    seeds : sequence of int
        The seeds of every ensemble (default :data:`SEEDS`, 10).
    client : dask.distributed.Client or str, optional
        Run the members as Dask tasks (same numbers).
    seed : int, optional
        Deprecated: one seed; use ``seeds``.

    Examples
    --------
    About two minutes on this project's 2-core machine; ``tests/test_reproduction.py`` runs
    it and checks the committed report's numbers within tolerances.

    >>> reproduce("docs/reproduction")  # doctest: +SKIP
    PosixPath('docs/reproduction.md')
    """
    if seed is not None:
        import warnings

        warnings.warn(
            "reproduce(seed=...) is deprecated: give seeds=[...]", FutureWarning, stacklevel=2
        )
        seeds = (int(seed),)
    seeds = tuple(int(s) for s in seeds)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report = pathlib.Path(report) if report else out.with_suffix(".md")
    runs = run_ensembles(seeds, client)
    table = summarise(runs)
    extra = _figures(runs, table, out)
    t_obs, window, forecast, linear = extra["fukuzono"]
    drag = _drag_margin(runs["force", "rest", 0.05][0])
    numbers = {
        "seeds": list(seeds),
        "window_steps": WINDOW_STEPS,
        "windows": list(WINDOWS),
        "cases": table,
        "drag": drag,
        "fukuzono": {
            "t_obs": t_obs,
            "window": list(window),
            "alpha": forecast.alpha,
            "t_failure": forecast.t_failure,
            "t_failure_linear": linear.t_failure,
        },
    }
    (out / "numbers.json").write_text(json.dumps(numbers, indent=1, default=float) + "\n")
    report.write_text(render_report(json.loads((out / "numbers.json").read_text()), out, report))
    return report


def render_report(numbers, out, report):
    """Write the report's Markdown from the numbers :func:`reproduce` saved.

    ``numbers`` is the content of ``numbers.json``; ``out`` the figure folder and ``report``
    the report's path (the figures are linked relative to it). The committed report is this
    function of the committed numbers (``tests/test_reproduction.py``).
    """
    from types import SimpleNamespace

    f = numbers["fukuzono"]
    forecast = SimpleNamespace(alpha=f["alpha"], t_failure=f["t_failure"])
    linear = SimpleNamespace(t_failure=f["t_failure_linear"])
    extra = {"fukuzono": (f["t_obs"], tuple(f["window"]), forecast, linear)}
    out, report = pathlib.Path(out), pathlib.Path(report)
    return _report_text(
        numbers["cases"], tuple(numbers["seeds"]), out, report, numbers["drag"], extra
    )


def _say(rising, apart):
    if rising and apart:
        return "holds: the means follow it and neighbouring 95 % intervals are apart"
    if rising:
        return "the means follow it, but the 95 % intervals overlap: not resolved"
    if apart:
        return "does not hold: the means do not follow it and the intervals are apart"
    return "not shown: the means do not follow it, but the 95 % intervals overlap"


def _verdicts(table):
    """Make the report's closing list, each line from the numbers."""
    lines = []
    first = [_case(table, mu=mu)["first_trigger_step"] for mu in VISCOSITIES]
    low, high = min(c["min"] for c in first), max(c["max"] for c in first)
    lines.append(
        f"* **First triggers between 80 and 180 steps** (paper): ours from {low:.0f} to "
        f"{high:.0f} over every seed: {'holds' if 80 <= low and high <= 180 else 'does not hold'}."
    )
    n = _case(table, mu=0.0)["n_members"]
    cracked = {
        rule: [
            sum(v > 0 for v in _case(table, rule=rule, mu=mu)["broken_bonds"]["values"])
            for mu in VISCOSITIES
        ]
        for rule in BOND_RULES
    }
    lines.append(
        "* **Fractures at every viscosity** (paper, one run each): bonds break in "
        f"{', '.join(map(str, cracked['rest']))} of {n} seeds at μ = 0.05, 0.01, 0 with bonds "
        f"by rest length, and in {', '.join(map(str, cracked['cutoff']))} of {n} under the "
        "paper's literal single cutoff (diagonals leave at any stretch): "
        + (
            "holds under both rules"
            if min(cracked["rest"]) == n
            else "holds for every seed only under the literal rule"
            if min(cracked["cutoff"]) == n
            else "not for every seed"
        )
        + "."
    )
    rising, apart, means = _trend(table, "max_mean_speed")
    lines.append(
        "* **The final acceleration grows as the viscosity falls** (paper's mean-velocity "
        f"figures): peak mean speeds {', '.join(f'{m:.3f}' for m in means)} for μ = 0.05, "
        f"0.01, 0: {_say(rising, apart)}."
    )
    said = []
    for reading in READINGS:
        rising, apart, means = _trend(table, "b_hist", reading=reading)
        cases = [_case(table, reading=reading, mu=mu)["b_hist"] for mu in VISCOSITIES]
        inside = [
            f"{mu:g}"
            for mu, c in zip(VISCOSITIES, cases, strict=True)
            if c["low"] <= PAPER_TABLE2[mu]["b"] <= c["high"]
        ]
        said.append(
            f"read {reading.replace('_', ' ')}, ours are "
            + ", ".join(f"{c['mean']:.2f} [{c['low']:.2f}, {c['high']:.2f}]" for c in cases)
            + f": {_say(rising, apart)}; the paper's value lies inside our interval at "
            + (f"μ = {', '.join(inside)}" if inside else "no viscosity")
        )
    lines.append(
        "* **The inter-event exponent steepens with viscosity** (paper: −2.508, −1.485, "
        "−1.183 for μ = 0.05, 0.01, 0). With the viscosity " + "; with it ".join(said) + "."
    )
    better = sum(_count(_case(table, mu=mu), "exp_beats_power") for mu in VISCOSITIES)
    r2 = ", ".join(f"{_case(table, mu=mu)['r2_hist']['mean']:.2f}" for mu in VISCOSITIES)
    lines.append(
        "* **Inter-event times follow a power law** (paper, R² 0.98–0.998 on its unit bins): "
        f"on unit bins a power law fits ours with R² "
        f"{r2}, "
        f"but a geometric law (exponential on unit bins) fits better in {better} of "
        f"{len(VISCOSITIES) * n} members"
        + (
            ": the gaps are closer to geometric than to a power law (the maximum-likelihood "
            "exponent above its estimated cut-off, Table 2, says the same: the tail is "
            "steeper than the histogram's slope)."
            if 2 * better > len(VISCOSITIES) * n
            else ": the power law holds against the geometric law."
        )
    )
    for definition in KE_DEFINITIONS:
        said = []
        for reading in READINGS:
            best = [
                _case(table, reading=reading, mu=mu)["ke_best"][definition] for mu in VISCOSITIES
            ]
            top = ["/".join(k for k, n in b.items() if n == max(b.values())) for b in best]
            follows = all(t == PAPER_KE_LAW[mu] for t, mu in zip(top, VISCOSITIES, strict=True))
            said.append(
                f"viscosity read {reading.replace('_', ' ')}: {', '.join(top)}, "
                f"{'holds' if follows else 'does not hold'}"
            )
        lines.append(
            f"* **Gauss → log-normal → power law of the KE increments** ({definition} "
            "definition): the law that fits most seeds best (a/b: a tie) at μ = 0.05, 0.01, 0, "
            "with the "
            f"{'; with the '.join(said)}."
        )
    return "\n".join(lines)


def _report_text(table, seeds, out, report, drag, extra):
    rel = lambda p: p.relative_to(report.parent) if p.is_relative_to(report.parent) else p  # noqa: E731
    names = (
        "mean_velocity.png",
        "ke_increments.png",
        "inter_event_times.png",
        "exponent_vs_viscosity.png",
        "fukuzono.png",
        "blocks_and_layers.png",
        "trigger_time_vs_slope.png",
    )
    fig = {n: rel(out / n) for n in names}
    t_obs, window, forecast, linear = extra["fukuzono"]
    if forecast.alpha < 1.01:
        voight = (
            "Voight's law with α free runs to its bound α → 1 (exponential rather than "
            "finite-time acceleration) and gives no meaningful failure time"
        )
    elif forecast.alpha > 9.99:
        voight = (
            f"Voight's law with α free runs to its upper bound α = 10 (t_f = "
            f"{forecast.t_failure:.1f}, {100 * (forecast.t_failure / t_obs - 1):+.1f} % from "
            "the observed peak): the fit has no interior optimum, so the forecast is not a "
            "measurement"
        )
    else:
        voight = (
            f"Voight's law with α free forecasts t_f = {forecast.t_failure:.1f} with "
            f"α = {forecast.alpha:.2f} ({100 * (forecast.t_failure / t_obs - 1):+.1f} % "
            "from the observed peak)"
        )
    lines = _report_tables(table)
    return REPORT.format(
        n=len(seeds),
        seeds=f"{seeds[0]}–{seeds[-1]}" if len(seeds) > 1 else seeds[0],
        window=WINDOW_STEPS,
        windows=", ".join(map(str, WINDOWS)),
        fig=fig,
        summary=lines["summary"],
        table2=lines["table2"],
        windows_table=lines["windows"],
        window_head=" | ".join(f"{w} steps" for w in WINDOWS),
        window_rule="|---" * (len(WINDOWS) + 2) + "|",
        table1=lines["table1"],
        gauss=lines["gauss"],
        bonds=lines["bonds"],
        verdicts=_verdicts(table),
        t_obs=t_obs,
        w0=window[0],
        w1=window[1],
        voight=voight,
        tf_lin=linear.t_failure,
        err_lin=100 * (linear.t_failure / t_obs - 1),
        drag=drag["drag"],
        margin=drag["margin"],
        friction=drag["friction"],
        drag_margin=100 * drag["drag"] / drag["margin"],
        drag_friction=100 * drag["drag"] / drag["friction"],
        drag_verdict=(
            "Drag that large changes how a slide accelerates: it is not negligible."
            if drag["drag"] > 0.1 * drag["margin"]
            else "Even against the margin the drag is small: the viscosity hardly changes "
            "how the slide accelerates in this preset."
        ),
        floor=KE_NOISE_FLOOR,
    )


REPORT = """# Reproduction of the paper's experiments

Generated by `mdslide reproduce --out docs/reproduction`: the paper preset (`docs/model.md`) on
a 60 × 20 lattice, `dt = 0.01`, recorded every step, at the paper's three viscosities, each an
ensemble of {n} seeds ({seeds}) run through `run_ensemble` (on Dask with `--scheduler` or
`--workers`; same numbers). Every number below is the ensemble mean with its 95 % confidence
interval (Student t over the seeds, clipped to the range the quantity can take) in brackets;
ranges over the seeds in parentheses; `(n = k)` where only k seeds give the number (a fit
that did not converge on the others; for coefficients, also one that was degenerate: least
squares ended on coefficients the histogram does not determine, such as a Gaussian peaked
far outside the data with an amplitude of 10¹⁹, which `analysis.fit_distribution` flags and
this report leaves out; its R-square, what the law's best approach to the histogram achieves,
is kept). All
numbers are also in `numbers.json` beside the figures. The paper does not list all of its
parameters and reports single runs, so this checks its *qualitative* claims with our preset;
its values stand beside ours for reference.

**The window.** Statistics are taken over the {window} steps after each member's first
trigger, the paper's time scale (its runs last about 10³ steps after the first trigger).
Over longer windows continuous rain keeps loading the blocks (after 15,000 steps they carry
8.5 times their dry mass in water) and the statistics drift: see the window table.

## What happens (viscosity as a force coefficient, bonds by rest length)

| viscosity | first trigger (step) | blocks moved | onsets | broken bonds | max mean speed | T* (ε = 0.01) | COM shift |
|---|---|---|---|---|---|---|---|
{summary}

![mean velocity]({fig[mean_velocity.png]})

Mean speed of the moving blocks after the first trigger, five seeds per viscosity.

![blocks and layers]({fig[blocks_and_layers.png]})

Above: the lattice at μ = 0, seed 0, after 3,000 steps (static red, moving green). Below:
relative mean displacement between layers 1–2 (upslope edge) and 30–31 (centre), as in the
paper's figure 21: a jump marks a fracture between the two layers.

![triggering time against slope]({fig[trigger_time_vs_slope.png]})

Analytic triggering time of a mean block (eq. int4, corrected) against slope for four
cohesions, the paper's figure 3a.

## Table 2: inter-event times

Samples: the steps between successive steps at which at least one block starts to move
(re-triggers of blocks that had stopped count as onsets, as in the paper's "new events").
They are whole numbers of steps, so the histogram has **unit-width bins**, which the paper's
own tables imply (SSE / RMSE² of its Table 2 gives 10, 15 and 19 degrees of freedom: 12, 17
and 21 bins for a two-parameter law, what unit bins over its gaps give); logarithmic bins
narrower than one step would divide by their width and steepen the exponent by about one.
`b` is the exponent of `a x^b` fitted to that histogram with the paper's MATLAB-style
goodness of fit; `b (MLE)` is the discrete maximum-likelihood exponent with its estimated
lower cut-off `x_min` (Clauset, Shalizi & Newman 2009), the estimator that does not depend
on bins. Whole-number gaps have a rival law, the geometric (an exponential on unit bins):
its R-square stands beside, with the number of seeds it fits better. The viscosity is read
two ways: as the coefficient of `F = −μ v` (`force`), or per
step, `F = −(μ/Δt) v` (`per_step`: the paper writes its update per step).

| reading | viscosity | paper b | b (unit bins) | R-square | bins | R² exponential | exponential fits better | b (MLE) | x_min |
|---|---|---|---|---|---|---|---|---|---|
{table2}

![exponent against viscosity]({fig[exponent_vs_viscosity.png]})

![inter-event times]({fig[inter_event_times.png]})

How the exponent (unit bins) moves with the window (steps after the first trigger):

| viscosity | paper | {window_head} |
{window_rule}
{windows_table}

## Table 1: kinetic-energy increments

The increments of the kinetic energy are defined three ways (`analysis.kinetic_energy_increments`):
`absolute`, the size of the change of the mean kinetic energy per block between steps (the
earlier definition: its histogram always peaks at zero, so a Gaussian peaked away from zero,
like the paper's at μ = 0.05, cannot be fitted by construction); `signed`, the change itself;
`event`, the kinetic energy gained from each onset to the end of its rise. Changes below
{floor:g} times the largest are round-off, not events. For each definition and viscosity: the
law the paper fits, the R-square of each law (mean [95 % interval]), and how many seeds each
law fits best.

| definition | reading | viscosity | paper's law | R² gaussian | R² lognormal | R² exponential | R² power law | best law (seeds) |
|---|---|---|---|---|---|---|---|---|
{table1}

Gaussian coefficients at μ = 0.05, paper / ours (`a1 exp(−(x − b1)²/c1)`, eq. int6; our energies are
in the preset's units, so only the shapes compare):

| definition | a1 | b1 | c1 | degenerate fits (left out) |
|---|---|---|---|---|
{gauss}

![KE increments]({fig[ke_increments.png]})

Above: the increments of all seeds pooled, one row per definition, each fitted with the law
the paper fits at that viscosity ("no fit": the fit does not converge on that sample).

## The bond rule

`bond_rule="rest"` (default) breaks a bond stretched past `rest × r_c / R`, the strain the
cutoff allows an axial pair; `"cutoff"` is the paper's literal single cutoff, under which a
diagonal bond leaves at any stretch.

| bond rule | viscosity | broken bonds | blocks moved | max mean speed | b (unit bins) |
|---|---|---|---|---|---|
{bonds}

## Fukuzono / Voight forecast (μ = 0, seed 0)

The observed failure is taken as the peak of the smoothed (101-step running mean) speed of
the moving blocks, at t = {t_obs:.1f}. Over the window [{w0:.1f}, {w1:.1f}] (from 40 % to
85 % of the way from the first trigger to that peak): {voight}. Fukuzono's linear rule
(α = 2) on the same window gives t_f = {tf_lin:.1f} ({err_lin:+.1f} % from the observed
peak).

![Fukuzono]({fig[fukuzono.png]})

## Drag against the force that drives the slide

At μ = 0.05 (seed 0) and the highest mean speed in the window, the drag `μ v` is {drag:.4f} per block. The
whole dynamic friction is {friction:.3f} ({drag_friction:.2g} % of it in drag), but the right
comparison is the net force on a sliding block, gravity less dynamic friction,
`m* g |sin α − μ_d(w) cos α|` = {margin:.4f}, with the block's water `w` of the rain at that
step: the drag is {drag_margin:.0f} % of it. {drag_verdict}

## What holds and what does not

{verdicts}

Every statement above is made by `mdslide reproduce` from the numbers of this run: with
other seeds or windows it changes with them.
"""
