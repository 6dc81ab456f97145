"""Triggering times: the paper's analytic triggering time of a block under uniform rain."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ..md.parameters import Parameters


def analytic_trigger_time(mass, params, cohesion=None, mu_s=None, mu_slow=None):
    """Time at which a block on a regular lattice first moves under uniform rain.

    Paper eq. int3/int4, corrected (the printed eq. int4 drops the ``T`` factors). With pair
    forces absent (the force-free lattice) and ``v = 0``, the block starts to move when

        ``m*(T) g sin(alpha) = m*(T) g cos(alpha) mu_s,eff(T) + c'``,
        ``m*(T) = m + (dw/dt) T``, ``mu_s,eff = mu_s e^(-w0 T) + mu_slow (1 - e^(-w0 T))``,

    which rearranges to ``(A0 + B0 T) / (K + B T) = exp(w0 T)`` with
    ``A0 = (mu_s - mu_slow) m``, ``B0 = (mu_s - mu_slow) dw/dt``, ``A = (tan(alpha) -
    mu_slow) m``, ``B = (tan(alpha) - mu_slow) dw/dt`` and ``K = A - c' / (g cos(alpha))``.
    The root is found with :func:`scipy.optimize.brentq` on ``m* (tan(alpha) - mu_s,eff) -
    c' / (g cos(alpha))``, which has at most one sign change: it is negative while
    ``mu_s,eff > tan(alpha)`` and increasing afterwards.

    Parameters
    ----------
    mass : array_like of float
        Dry masses ``m_i`` (mass).
    params : Parameters
        Slope, gravity, ``dt``, ``water_per_step`` (``dw`` per step), ``w0``.
    cohesion : float or array_like, optional
        Cohesion force ``c'`` (default ``params.cohesion_mean``).
    mu_s, mu_slow : float or array_like, optional
        Dry and wet static friction (default the means in ``params``).

    Returns
    -------
    ndarray of float
        Triggering time ``T`` (model time) per block, ``inf`` where the block never moves.
        The stepped model moves the block at step ``ceil(T / dt)``.

    Examples
    --------
    >>> from landlab_mdslide.md import Parameters
    >>> p = Parameters(mu_slow=0.55, mu_dlow=0.56)  # wet friction below tan(30 deg)
    >>> analytic_trigger_time([1.0, 1.2], p).round(4)  # heavier blocks overcome c' sooner
    array([1.2197, 1.2   ])
    >>> float(analytic_trigger_time(1.0, p.replace(mu_slow=0.6)))  # 0.6 > tan(30 deg)
    inf
    """
    if not isinstance(params, Parameters):
        raise ValueError(f"params must be a Parameters instance, got {type(params)!r}")
    mass = np.asarray(mass, dtype=np.float64)
    cohesion = params.cohesion_mean if cohesion is None else cohesion
    mu_s = params.mu_s if mu_s is None else mu_s
    mu_slow = params.mu_slow if mu_slow is None else mu_slow
    mass, cohesion, mu_s, mu_slow = np.broadcast_arrays(
        mass, np.asarray(cohesion, float), np.asarray(mu_s, float), np.asarray(mu_slow, float)
    )
    if np.any(~(mass > 0)):
        raise ValueError("mass must be > 0")
    if np.any(cohesion < 0) or np.any(mu_slow > mu_s):
        raise ValueError("need cohesion >= 0 and mu_slow <= mu_s")
    out = np.empty(mass.shape)
    for idx in np.ndindex(mass.shape):
        out[idx] = _trigger_time_one(
            float(mass[idx]),
            float(cohesion[idx]),
            float(mu_s[idx]),
            float(mu_slow[idx]),
            params,
        )
    return out


def _trigger_time_one(mass, cohesion, mu_s, mu_slow, p):
    alpha = p.slope_rad
    tan_a = math.tan(alpha)
    rate = p.water_per_step / p.dt  # dw/dt
    # the friction decays with wetting (Parameters.water_ref): no rain, no decay
    w0 = p.w0 if rate > 0 else 0.0
    mu_inf = mu_slow if w0 > 0 else mu_s
    c_term = cohesion / (p.g * math.cos(alpha)) if p.g > 0 else math.inf

    def excess(t):  # m*(t) (tan(alpha) - mu_s,eff(t)) - c' / (g cos(alpha))
        mu = mu_slow + (mu_s - mu_slow) * math.exp(-w0 * t) if w0 > 0 else mu_s
        return (mass + rate * t) * (tan_a - mu) - c_term

    if excess(0.0) >= 0.0:
        return 0.0
    if tan_a <= mu_inf:  # the friction never falls below tan(alpha)
        return math.inf
    if rate == 0.0:  # constant load and friction: stable now, stable forever
        return math.inf
    # below t_lo the friction still exceeds tan(alpha), so the excess is negative there
    t_lo = 0.0 if tan_a >= mu_s else math.log((mu_s - mu_slow) / (tan_a - mu_slow)) / w0
    t_hi = max(t_lo, p.dt, 1.0 / w0 if w0 > 0 else 0.0)
    while excess(t_hi) < 0.0:
        t_hi *= 2.0
    if excess(t_lo) >= 0.0:
        return t_lo
    return brentq(excess, t_lo, t_hi, xtol=1e-14, rtol=1e-14, maxiter=500)


def centre_of_mass_start_time(ds, epsilon):
    """Return the paper's landslide start time ``T*``: when the centre of mass moved > epsilon.

    Paper eq. int5, ``sum m*_i (x_i(T*) - x_i(0)) / sum m*_i > epsilon`` (the paper divides by
    ``sum m_i``; the centre of mass needs the same weights above and below). Uses the record's
    ``com_shift`` when present, else computes it from ``x``, ``x0`` and ``mass`` (+ ``water``).
    Returns NaN if the centre of mass never moves that far.

    Examples
    --------
    >>> import numpy as np, xarray as xr
    >>> ds = xr.Dataset({"com_shift": ("time", [0.0, 0.01, 0.2, 0.5])},
    ...                 coords={"time": [1.0, 2.0, 3.0, 4.0]})
    >>> float(centre_of_mass_start_time(ds, 0.1))
    3.0
    """
    if not epsilon >= 0:
        raise ValueError(f"epsilon must be >= 0, got {epsilon!r}")
    if "com_shift" in ds:
        shift = ds.com_shift.values
    else:
        weight = ds.mass.values + (ds.water.values if "water" in ds else 0.0)
        shift = (ds.x.values - ds.x0.values) @ weight / weight.sum()
    above = np.flatnonzero(shift > epsilon)
    return float(ds.time.values[above[0]]) if above.size else math.nan


def onset_steps(ds):
    """Return the steps at which at least one block started to move (needs ``record_every=1``).

    Examples
    --------
    >>> import xarray as xr
    >>> ds = xr.Dataset({"n_started": ("time", [0, 2, 0, 0, 1, 3])},
    ...                 coords={"step": ("time", [1, 2, 3, 4, 5, 6])})
    >>> onset_steps(ds).tolist()
    [2, 5, 6]
    """
    steps = ds.step.values
    if steps.size > 1 and not (np.diff(steps) == 1).all():
        raise ValueError("onsets need a record of every step (run with record_every=1)")
    return steps[ds.n_started.values > 0]


def inter_event_times(ds):
    """Return the steps between successive onsets of motion (the paper's Table 2 samples).

    Examples
    --------
    >>> import xarray as xr
    >>> ds = xr.Dataset({"n_started": ("time", [0, 2, 0, 0, 1, 3])},
    ...                 coords={"step": ("time", [1, 2, 3, 4, 5, 6])})
    >>> inter_event_times(ds).tolist()
    [3, 1]
    """
    return np.diff(onset_steps(ds))
