"""Failure-time forecast from the inverse velocity (Fukuzono 1985, Voight 1988)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit

from .distributions import goodness_of_fit


def voight_inverse_velocity(t, A, t_failure, alpha):
    """``1/v = [A (alpha - 1)(t_f - t)]^(1 / (alpha - 1))`` (Voight's rate law, ``alpha > 1``).

    The paper's eq. "fukuzono" prints ``(t_r - 1)`` for ``(t_r - t)`` and fits an
    ``alpha < 1`` that this form does not admit; ``alpha = 2`` is Fukuzono's linear rule.

    Examples
    --------
    >>> round(float(voight_inverse_velocity(90.0, 0.01, 100.0, 2.0)), 12)  # A (t_f - t)
    0.1
    """
    base = np.clip(A * (alpha - 1.0) * (t_failure - np.asarray(t, dtype=float)), 0.0, None)
    return base ** (1.0 / (alpha - 1.0))


@dataclass(frozen=True)
class Forecast:
    """A failure-time forecast: ``t_failure`` with its standard error, and the fit.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 80.0, 100)
    >>> f = inverse_velocity_forecast(t, 1 / voight_inverse_velocity(t, 0.02, 100.0, 2.0))
    >>> round(f.t_failure, 3), round(f.alpha, 3), f.fitted.shape
    (100.0, 2.0, (100,))
    """

    t_failure: float
    t_failure_sd: float
    alpha: float
    alpha_sd: float
    A: float
    t: np.ndarray
    inverse_velocity: np.ndarray
    fitted: np.ndarray
    goodness: dict


def inverse_velocity_forecast(t, v, alpha=None, window=None):
    """Forecast the failure time from a velocity series that accelerates towards failure.

    Fits :func:`voight_inverse_velocity` to ``1/v`` by weighted nonlinear least squares with
    relative weights (``sigma = 1/v``), which suits multiplicative noise and keeps the late,
    small ``1/v`` values (the ones that point at ``t_f``) from being swamped by the early
    ones; the start comes from the linear ``alpha = 2`` fit.

    Parameters
    ----------
    t, v : array_like
        Times and speeds (e.g. :func:`~.kinematics.mean_moving_speed`); non-finite and
        non-positive speeds are dropped.
    alpha : float, optional
        Fix Voight's exponent (2: Fukuzono's linear rule); fitted in (1, 10) when None.
    window : (t_start, t_end), optional
        Fit only this interval (the accelerating phase before failure).

    Returns
    -------
    Forecast

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 90.0, 200)
    >>> v = 1.0 / voight_inverse_velocity(t, 0.01, 100.0, 2.0)
    >>> round(inverse_velocity_forecast(t, v, alpha=2).t_failure, 6)
    100.0
    """
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if t.shape != v.shape:
        raise ValueError(f"t and v must have the same shape, got {t.shape} and {v.shape}")
    keep = np.isfinite(t) & np.isfinite(v) & (v > 0)
    if window is not None:
        keep &= (t >= window[0]) & (t <= window[1])
    t, inv_v = t[keep], 1.0 / v[keep]
    if t.size < 4:
        raise ValueError(f"need at least 4 usable points to forecast, got {t.size}")
    if alpha is not None and not alpha > 1:
        raise ValueError(f"alpha must be > 1, got {alpha!r}")
    slope, intercept = np.polyfit(t, inv_v, 1, w=1.0 / inv_v)
    t_end, span = t.max(), np.ptp(t)
    t_f0 = -intercept / slope if slope < 0 else t_end + span
    t_f0 = max(t_f0, t_end + 1e-3 * span)
    a0 = max(-slope, 1e-12)
    lower_tf = t_end + 1e-9 * max(span, 1.0)
    if alpha is None:

        def model(x, A, t_f, a):
            return voight_inverse_velocity(x, A, t_f, a)

        p0 = (a0, t_f0, 2.0)
        bounds = ([0.0, lower_tf, 1.0 + 1e-3], [np.inf, np.inf, 10.0])
    else:

        def model(x, A, t_f):
            return voight_inverse_velocity(x, A, t_f, float(alpha))

        a0 = max(inv_v[0] ** (alpha - 1) / ((alpha - 1) * (t_f0 - t[0])), 1e-12)
        p0 = (a0, t_f0)
        bounds = ([0.0, lower_tf], [np.inf, np.inf])
    popt, pcov = curve_fit(model, t, inv_v, p0=p0, sigma=inv_v, bounds=bounds, maxfev=20000)
    sd = np.sqrt(np.diag(pcov))
    fitted = model(t, *popt)
    return Forecast(
        t_failure=float(popt[1]),
        t_failure_sd=float(sd[1]),
        alpha=float(popt[2]) if alpha is None else float(alpha),
        alpha_sd=float(sd[2]) if alpha is None else 0.0,
        A=float(popt[0]),
        t=t,
        inverse_velocity=inv_v,
        fitted=fitted,
        goodness=goodness_of_fit(inv_v, fitted, len(popt)),
    )
