"""Triggering times: the paper's analytic triggering time of a block under uniform rain."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ..md.forces import wet_friction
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
        mu = wet_friction(mu_s, mu_slow, w0 * t, 1.0) if w0 > 0 else mu_s  # w / w_ref = w0 t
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


def centre_of_mass_shift(ds, water_rate=None, water_step=None):
    """Downslope shift of the centre of mass, ``sum m*_i (x_i - x0_i) / sum m*_i``, per record.

    One definition with the ``com_shift`` that :meth:`BlockModel.run` records (see
    ``md/dataset.py``): the weights are the wet masses ``m*_i(t) = m_i + w_i(t)`` at each
    record, because the material that moves carries its water (paper eq. 1). Dry masses
    alone, or the water of the end of the run at every record, would be a different centre
    of mass from the one the model records.

    Uses ``com_shift`` when the record has it. Otherwise computes it from ``x``, ``x0``,
    ``mass`` and ``water``:

    * ``water`` with a ``time`` dimension is ``w_i(t)`` itself;
    * ``water`` per block (what :meth:`BlockModel.run` records: the water at the end of the
      run) is taken back at the constant rate of a run, ``w_i(t) = water_i - water_rate_i
      (water_step - step(t))`` (this needs the record's ``step`` unless the rate is 0);
    * no ``water``: the dry masses (``m* = m``).

    Parameters
    ----------
    ds : xarray.Dataset
        A record.
    water_rate : float or array_like, optional
        Water absorbed per step by each block (default the record's ``water_per_step``
        attribute, else 0). Give it when the blocks rained at their own rates.
    water_step : int, optional
        Step at which ``water`` was taken (default the last record's ``step``, which is the
        end of the run when ``record_every`` divides ``n_steps``).

    Returns
    -------
    ndarray of float
        One value per record (length units).

    Examples
    --------
    >>> import numpy as np, xarray as xr
    >>> ds = xr.Dataset({"x": (("time", "block"), [[0.0, 1.0], [0.0, 2.0]]),
    ...                  "x0": ("block", [0.0, 1.0]), "mass": ("block", [1.0, 1.0]),
    ...                  "water": ("block", [0.5, 1.0])},
    ...                 coords={"step": ("time", [1, 2])}, attrs={"water_per_step": 0.5})
    >>> centre_of_mass_shift(ds).tolist()  # m* = (1, 1.5) at step 1, (1.5, 2) at step 2
    [0.0, 0.5714285714285714]
    """
    if "com_shift" in ds:
        return np.asarray(ds.com_shift.values, dtype=np.float64)
    shift = ds.x.values - ds.x0.values  # (time, block)
    mass = np.asarray(ds.mass.values, dtype=np.float64)
    if "water" not in ds:
        weight = np.broadcast_to(mass, shift.shape)
    elif "time" in ds.water.dims:
        weight = mass + ds.water.transpose("time", "block").values
    else:
        rate = ds.attrs.get("water_per_step", 0.0) if water_rate is None else water_rate
        rate = np.broadcast_to(np.asarray(rate, dtype=np.float64), mass.shape)
        if not rate.any():  # no rain: the water is the same at every record
            weight = np.broadcast_to(mass + ds.water.values, shift.shape)
        elif "step" not in ds.coords:
            raise ValueError("taking the water back to each record needs the record's step")
        else:
            steps = ds.step.values
            end = steps[-1] if water_step is None else water_step
            weight = mass + ds.water.values - np.outer(end - steps, rate)
    return np.sum(weight * shift, axis=1) / weight.sum(axis=1)


def centre_of_mass_start_time(ds, epsilon):
    """Return the paper's landslide start time ``T*``: when the centre of mass moved > epsilon.

    Paper eq. int5, ``sum m*_i (x_i(T*) - x_i(0)) / sum m*_i > epsilon`` (the paper divides by
    ``sum m_i``; the centre of mass needs the same weights above and below), with the wet
    masses ``m*_i(t)`` of each record: :func:`centre_of_mass_shift`, which is the record's
    ``com_shift`` when present and the same quantity computed from the positions otherwise.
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
    above = np.flatnonzero(centre_of_mass_shift(ds) > epsilon)
    return float(ds.time.values[above[0]]) if above.size else math.nan


def onset_mask(ds, retriggers=True):
    """Return, per record, whether some block started to move since the previous record.

    ``retriggers=True`` (the default): any start counts, a block that stuck and starts again
    as well as a first motion (``n_started > 0``). This is the paper's "steps for which the
    blocks start to move": every start is a local avalanche, and the lattice's blocks stick
    and slip many times. ``retriggers=False``: only first motions (steps of ``trigger_time``),
    so that each block makes at most one onset.

    Parameters
    ----------
    ds : xarray.Dataset
        A record with ``n_started``; with ``retriggers=False``, ``trigger_time`` (model time
        of each block's first motion), ``step`` and the time step ``dt`` (an attribute, or a
        variable as in an ensemble member).
    retriggers : bool
        Whether re-triggers count.

    Returns
    -------
    ndarray of bool

    Examples
    --------
    >>> import numpy as np, xarray as xr
    >>> ds = xr.Dataset({"n_started": ("time", [0, 2, 0, 1]),
    ...                  "trigger_time": ("block", [0.02, 0.02, np.nan])},
    ...                 coords={"step": ("time", [1, 2, 3, 4])}, attrs={"dt": 0.01})
    >>> onset_mask(ds).tolist(), onset_mask(ds, retriggers=False).tolist()
    ([False, True, False, True], [False, True, False, False])
    """
    if retriggers:
        return np.asarray(ds.n_started.values) > 0
    if "dt" in ds.variables:
        dt = float(ds["dt"])
    elif "dt" in ds.attrs:
        dt = float(ds.attrs["dt"])
    else:
        raise ValueError("retriggers=False needs the record's time step dt")
    first = ds.trigger_time.values
    first = np.rint(first[np.isfinite(first)] / dt).astype(np.int64)
    return np.isin(ds.step.values, first)


def onset_steps(ds, retriggers=True):
    """Return the steps at which at least one block started to move (needs ``record_every=1``).

    ``retriggers`` chooses whether a block that stuck and starts again makes an onset (the
    default) or only first motions do; see :func:`onset_mask`.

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
    return steps[onset_mask(ds, retriggers=retriggers)]


def inter_event_times(ds, retriggers=True):
    """Return the steps between successive onsets of motion (the paper's Table 2 samples).

    Onsets as :func:`onset_steps`: by default every start counts, re-triggers of blocks that
    stuck included (the paper's "steps for which the blocks start to move");
    ``retriggers=False`` counts first motions only.

    Examples
    --------
    >>> import xarray as xr
    >>> ds = xr.Dataset({"n_started": ("time", [0, 2, 0, 0, 1, 3])},
    ...                 coords={"step": ("time", [1, 2, 3, 4, 5, 6])})
    >>> inter_event_times(ds).tolist()
    [3, 1]
    """
    return np.diff(onset_steps(ds, retriggers=retriggers))
