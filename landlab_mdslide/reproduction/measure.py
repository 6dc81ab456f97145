"""What the report measures on each member, and the ensembles' means and intervals."""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

from .. import analysis as an
from ..md import PAPER
from ..md.forces import wet_friction
from .experiment import KE_DEFINITIONS, KE_NOISE_FLOOR, PRE_STEPS, WINDOW_STEPS, WINDOWS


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
    decayed as paper eq. 4 (:func:`~landlab_mdslide.md.forces.wet_friction`): drag changes
    the motion when it is a sizeable part of that margin, not of the whole friction force.
    """
    member = member.sel(lag=slice(0, WINDOW_STEPS))  # the analysis window
    speed = member.mean_speed.values
    k = int(np.nanargmax(speed))
    step = int(member.first_trigger_step) + int(member.lag.values[k])
    water = params.water_per_step * step
    m_star = params.mass_mean + water
    mu_d = wet_friction(params.mu_d, params.mu_dlow, water, params.water_ref)
    a = params.slope_rad
    margin = m_star * params.g * abs(math.sin(a) - mu_d * math.cos(a))
    friction = m_star * params.g * math.cos(a) * mu_d
    drag = params.viscosity * float(speed[k])
    return {"drag": drag, "margin": margin, "friction": friction, "step": step}
