"""Distributions of the paper (Tables 1 and 2): histograms, curve fits, goodness of fit.

The paper fits its histograms with MATLAB's curve-fitting tool and reports SSE, R-square,
adjusted R-square and RMSE. Those estimators are reproduced exactly by
:func:`goodness_of_fit`; :func:`fit_distribution` builds the histogram and fits it by
nonlinear least squares (:func:`scipy.optimize.curve_fit`), as that tool does.

Histogram choice (the paper does not state its own):

* ``gaussian`` and ``lognormal``: equal-width bins, counts per bin. ``lognormal`` is the
  paper's reading: a Gaussian fitted to the histogram of ``log(samples)``.
* ``exponential``: equal-width bins, counts per unit width; empty bins are dropped.
* ``power_law``: logarithmically spaced bins, counts per unit width (``counts / width``), so
  that a heavy tail is resolved; empty bins are dropped.

``bins`` is the number of bins (default: ``numpy``'s ``"auto"`` rule for equal-width bins,
``max(8, sqrt(n))`` for logarithmic ones).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit

KINDS = ("gaussian", "lognormal", "exponential", "power_law")


def gaussian(x, a1, b1, c1):
    """Paper eq. int6: ``a1 exp(-(x - b1)^2 / c1)`` (``c1 = 2 sigma^2``).

    Examples
    --------
    >>> float(gaussian(25.26, 295.3, 25.26, 3.901))  # the peak is a1
    295.3
    """
    return a1 * np.exp(-((x - b1) ** 2) / c1)


def exponential(x, a, b):
    """Paper eq. int7, read as ``a exp(b x)`` (the printed ``a exp(b)`` drops the ``x``).

    Examples
    --------
    >>> round(float(exponential(10.0, 15.61, -0.168)), 4)
    2.9093
    """
    return a * np.exp(b * x)


def power_law(x, a, b):
    """Paper eq. int8: ``a x^b``.

    Examples
    --------
    >>> float(power_law(4.0, 33.28, -1.0))
    8.32
    """
    return a * np.power(x, b)


_MODELS = {
    "gaussian": gaussian,
    "lognormal": gaussian,
    "exponential": exponential,
    "power_law": power_law,
}
_NAMES = {
    "gaussian": ("a1", "b1", "c1"),
    "lognormal": ("a1", "b1", "c1"),
    "exponential": ("a", "b"),
    "power_law": ("a", "b"),
}


def goodness_of_fit(y, y_fit, n_params):
    """SSE, R-square, adjusted R-square and RMSE as MATLAB's curve fitting defines them.

    ``SSE = sum (y - f)^2``, ``R2 = 1 - SSE / SST`` with ``SST = sum (y - mean(y))^2``,
    ``adj R2 = 1 - (1 - R2)(n - 1)/(n - m)`` and ``RMSE = sqrt(SSE / (n - m))``, ``m`` the
    number of fitted coefficients. (The paper prints ``(1 - R)^2`` and ``n - p - 1`` in the
    adjusted R-square; its tables follow MATLAB's form.)

    Examples
    --------
    >>> g = goodness_of_fit([1.0, 2.0, 3.0, 4.0], [1.1, 1.9, 3.2, 3.8], 2)
    >>> round(g["sse"], 6), round(g["r2"], 6), round(g["adj_r2"], 6), round(g["rmse"], 6)
    (0.1, 0.98, 0.97, 0.223607)
    """
    y = np.asarray(y, dtype=float)
    y_fit = np.asarray(y_fit, dtype=float)
    n, m = y.size, int(n_params)
    if n <= m:
        raise ValueError(f"need more points ({n}) than fitted coefficients ({m})")
    sse = float(np.sum((y - y_fit) ** 2))
    sst = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - sse / sst if sst > 0 else float("nan")
    return {
        "sse": sse,
        "r2": r2,
        "adj_r2": 1.0 - (1.0 - r2) * (n - 1) / (n - m),
        "rmse": float(np.sqrt(sse / (n - m))),
    }


@dataclass(frozen=True)
class DistributionFit:
    """A fitted histogram: ``x`` bin centres, ``y`` heights, ``y_fit`` the fitted curve.

    Examples
    --------
    >>> import numpy as np
    >>> fit = fit_distribution(np.random.default_rng(1).exponential(2.0, 5000), "exponential")
    >>> fit.kind, sorted(fit.coefficients), sorted(fit.goodness)
    ('exponential', ['a', 'b'], ['adj_r2', 'r2', 'rmse', 'sse'])
    >>> bool(np.allclose(fit.curve(fit.x), fit.y_fit))
    True
    """

    kind: str
    coefficients: dict
    goodness: dict
    x: np.ndarray
    y: np.ndarray
    y_fit: np.ndarray

    def curve(self, x):
        """Evaluate the fitted curve at ``x`` (for ``lognormal``: ``x`` is ``log`` of the data)."""
        return _MODELS[self.kind](np.asarray(x, dtype=float), *self.coefficients.values())


def histogram(samples, kind, bins=None):
    """Bin centres and heights of the histogram that :func:`fit_distribution` fits.

    Examples
    --------
    >>> import numpy as np
    >>> x, y = histogram(np.arange(100.0), "gaussian", bins=4)
    >>> x.tolist(), y.tolist()
    ([12.375, 37.125, 61.875, 86.625], [25.0, 25.0, 25.0, 25.0])
    """
    data = _prepare(samples, kind)
    if kind in ("gaussian", "lognormal"):
        counts, edges = np.histogram(data, bins="auto" if bins is None else bins)
        return 0.5 * (edges[1:] + edges[:-1]), counts.astype(float)
    if kind == "exponential":
        counts, edges = np.histogram(data, bins="auto" if bins is None else bins)
        keep = counts > 0
        return (0.5 * (edges[1:] + edges[:-1]))[keep], (counts / np.diff(edges))[keep]
    n_bins = int(bins or max(8, np.sqrt(data.size)))
    edges = np.geomspace(data.min(), data.max() * (1 + 1e-12), n_bins + 1)
    counts, edges = np.histogram(data, bins=edges)
    centres = np.sqrt(edges[1:] * edges[:-1])
    height = counts / np.diff(edges)
    keep = counts > 0
    return centres[keep], height[keep]


def fit_distribution(samples, kind, bins=None):
    """Histogram ``samples`` and fit the paper's law ``kind`` to it.

    Parameters
    ----------
    samples : array_like
        Data; ``lognormal``, ``exponential`` and ``power_law`` use the positive values only.
    kind : {"gaussian", "lognormal", "exponential", "power_law"}
    bins : int, optional
        Number of bins (see the module docstring for the defaults).

    Returns
    -------
    DistributionFit
        Coefficients by the paper's names (``a1, b1, c1`` or ``a, b``) and
        :func:`goodness_of_fit` of the fit to the histogram.

    Examples
    --------
    >>> import numpy as np
    >>> fit = fit_distribution(np.random.default_rng(0).normal(25.0, 1.4, 20000), "gaussian")
    >>> round(fit.coefficients["b1"], 1), round(fit.coefficients["c1"] / 2, 1)  # mean, var
    (25.0, 2.0)
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    x, y = histogram(samples, kind, bins)
    if x.size < len(_NAMES[kind]) + 2:
        raise ValueError(f"too few non-empty bins ({x.size}) to fit a {kind} law")
    p0 = _initial_guess(kind, x, y)
    model = _MODELS[kind]
    if kind == "power_law":  # fit in log space for the start, then in linear space (MATLAB)
        b, log_a = np.polyfit(np.log(x), np.log(y), 1)
        p0 = (np.exp(log_a), b)
    popt, _ = curve_fit(model, x, y, p0=p0, maxfev=20000)
    y_fit = model(x, *popt)
    return DistributionFit(
        kind,
        dict(zip(_NAMES[kind], map(float, popt), strict=True)),
        goodness_of_fit(y, y_fit, len(popt)),
        x,
        y,
        y_fit,
    )


def _prepare(samples, kind):
    data = np.asarray(samples, dtype=float).ravel()
    data = data[np.isfinite(data)]
    if kind != "gaussian":
        data = data[data > 0]
    if kind == "lognormal":
        data = np.log(data)
    if data.size < 10:
        raise ValueError(f"need at least 10 usable samples for a {kind} fit, got {data.size}")
    return data


def _initial_guess(kind, x, y):
    if kind in ("gaussian", "lognormal"):
        w = y / y.sum()
        mean = float(np.sum(w * x))
        var = float(np.sum(w * (x - mean) ** 2)) or float(np.ptp(x)) ** 2 / 12 or 1.0
        return (float(y.max()), mean, 2.0 * var)
    slope, log_a = np.polyfit(x, np.log(y), 1)
    return (float(np.exp(log_a)), float(slope))
