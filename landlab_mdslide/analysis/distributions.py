"""Distributions of the paper (Tables 1 and 2): histograms, curve fits, goodness of fit.

The paper fits its histograms with MATLAB's curve-fitting tool and reports SSE, R-square,
adjusted R-square and RMSE. Those estimators are reproduced exactly by
:func:`goodness_of_fit`; :func:`fit_distribution` builds the histogram and fits it by
nonlinear least squares (:func:`scipy.optimize.curve_fit`), as that tool does. For a
power-law exponent itself, prefer the maximum-likelihood estimate of
:func:`~landlab_mdslide.analysis.powerlaw.fit_power_law`.

Histogram choice (the paper does not state its own):

* Whole-number samples (inter-event times in model steps, counts) get **unit-width bins**,
  one per integer value, for every kind: the height is the count at that value, i.e. the
  density per unit width, and the bin centres are the integers. Logarithmic bins narrower
  than one step hold one integer each (or none), and dividing their counts by their width
  multiplies a discrete law by up to ``x^-1``: 6000 samples of the discrete power laws
  ``k^-1.2``, ``k^-1.5``, ``k^-2`` and ``k^-2.5`` (drawn by ``sample_power_law``, seed 0)
  come back with exponents -1.67, -3.04, -3.41 and -3.51 and R-square above 0.999; their
  unit bins give -1.22, -1.50, -2.02 and -2.47. Unit bins are also what the paper's tables
  imply: Table 2's ``SSE / RMSE^2 + 2`` is 12, 17 and 21 bins, the number of distinct
  inter-event times of a run, not a logarithmic bin count.
* Other (continuous) samples:

  * ``gaussian`` and ``lognormal``: equal-width bins, counts per bin. ``lognormal`` is the
    paper's reading: a Gaussian fitted to the histogram of ``log(samples)``.
  * ``exponential``: equal-width bins, counts per unit width; empty bins are dropped.
  * ``power_law``: logarithmically spaced bins, counts per unit width
    (``counts / width``), so that a heavy tail is resolved; empty bins are dropped.

  ``bins`` is the number of bins (default: ``numpy``'s ``"auto"`` rule for equal-width
  bins, ``max(8, sqrt(n))`` for logarithmic ones).

With unit bins, ``gaussian`` keeps the empty integers between the smallest and the largest
sample (as its equal-width bins keep empty bins), ``exponential`` and ``power_law`` drop
them (the log-log fit needs positive heights), and ``lognormal`` places bin ``k`` at
``log(k)`` with its count divided by the bin's width in ``log x``,
``log(k + 1/2) - log(k - 1/2)`` (the density of ``log x``, whose Gaussian is the
log-normal law; counts per integer there would tilt it by ``1/k``).

``discrete`` chooses: ``None`` (default) uses unit bins when every usable sample is a whole
number and ``bins`` is not given (a bin count asks for the continuous bins), and when the
``gaussian`` / ``lognormal`` range spans at most :data:`MAX_UNIT_BINS` integers; ``True``
forces unit bins (whole numbers required, ``bins`` must be ``None``); ``False`` forces the
continuous bins, which is how this module binned all data before.

A fit the histogram does not determine is **degenerate** (``DistributionFit.degenerate``,
with its ``reason``): least squares can end on a curve that matches a few bins by a
coefficient without bound, e.g. the flank of a Gaussian peaked far outside the data with an
amplitude of 10^19 where the counts are below 100. Such coefficients are not results, and
they do not even reproduce: the same data give 7.6e19 on one processor and 8.1e19 on
another. A fit is degenerate when its covariance is not finite or has a negative variance,
or, for ``gaussian`` and ``lognormal``, when its width ``c1`` is not positive, its peak
``b1`` lies outside the binned range (the data see a flank, on which height, centre and
width trade off without bound), or the peak is narrower than a bin (one bin fixes only a
product of height and width). Its
goodness of fit is still what the law's best approach to the histogram achieves: well
determined where the coefficients are not.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit

KINDS = ("gaussian", "lognormal", "exponential", "power_law")
#: Most integer values a ``gaussian`` / ``lognormal`` unit-bin histogram may span.
MAX_UNIT_BINS = 1_000_000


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

    ``discrete`` says whether the histogram had unit-width bins (whole-number samples, see
    the module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> fit = fit_distribution(np.random.default_rng(1).exponential(2.0, 5000), "exponential")
    >>> fit.kind, sorted(fit.coefficients), sorted(fit.goodness), fit.discrete
    ('exponential', ['a', 'b'], ['adj_r2', 'r2', 'rmse', 'sse'], False)
    >>> fit.degenerate, fit.reason
    (False, '')
    >>> bool(np.allclose(fit.curve(fit.x), fit.y_fit))
    True
    """

    kind: str
    coefficients: dict
    goodness: dict
    x: np.ndarray
    y: np.ndarray
    y_fit: np.ndarray
    discrete: bool = False
    #: Standard errors of the coefficients (square roots of the covariance's diagonal).
    standard_errors: dict | None = None
    #: Why the histogram does not determine the fit (module docstring); ``""`` if it does.
    reason: str = ""

    @property
    def degenerate(self) -> bool:
        """Whether the histogram does not determine the fit (see :attr:`reason`)."""
        return bool(self.reason)

    def curve(self, x):
        """Evaluate the fitted curve at ``x`` (for ``lognormal``: ``x`` is ``log`` of the data)."""
        return _MODELS[self.kind](np.asarray(x, dtype=float), *self.coefficients.values())


def histogram(samples, kind, bins=None, *, discrete=None):
    """Bin centres and heights of the histogram that :func:`fit_distribution` fits.

    Parameters
    ----------
    samples : array_like
        Data; ``lognormal``, ``exponential`` and ``power_law`` use the positive values only.
    kind : {"gaussian", "lognormal", "exponential", "power_law"}
    bins : int, optional
        Number of continuous bins (see the module docstring for the defaults).
    discrete : bool, optional
        Unit-width bins, one per integer value (``True``), the continuous bins (``False``),
        or unit bins exactly when all usable samples are whole numbers and ``bins`` is
        ``None`` (``None``, the default). Continuous bins of whole-number data bias a
        power law by about ``x^-1`` (module docstring).

    Returns
    -------
    x, y : numpy.ndarray
        Bin centres (for ``lognormal``: in ``log`` of the data) and heights.

    Raises
    ------
    ValueError
        For an unknown ``kind``, fewer than 10 usable samples, or ``discrete=True`` with
        ``bins`` given or samples that are not whole numbers.

    Examples
    --------
    >>> import numpy as np
    >>> x, y = histogram(np.arange(100.0), "gaussian", bins=4)
    >>> x.tolist(), y.tolist()
    ([12.375, 37.125, 61.875, 86.625], [25.0, 25.0, 25.0, 25.0])

    Whole numbers: one bin per integer, the count at each value (empty ones dropped here)

    >>> x, y = histogram([1, 1, 1, 1, 2, 2, 3, 5, 5, 8], "power_law")
    >>> x.tolist(), y.tolist()
    ([1.0, 2.0, 3.0, 5.0, 8.0], [4.0, 2.0, 1.0, 2.0, 1.0])
    """
    return _histogram(samples, kind, bins, discrete)[:2]


def fit_distribution(samples, kind, bins=None, *, discrete=None):
    """Histogram ``samples`` and fit the paper's law ``kind`` to it.

    Parameters
    ----------
    samples : array_like
        Data; ``lognormal``, ``exponential`` and ``power_law`` use the positive values only.
    kind : {"gaussian", "lognormal", "exponential", "power_law"}
    bins : int, optional
        Number of continuous bins (see the module docstring for the defaults).
    discrete : bool, optional
        Unit-width bins for whole-number samples; see :func:`histogram` (default: when
        all usable samples are whole numbers and ``bins`` is ``None``).

    Returns
    -------
    DistributionFit
        Coefficients by the paper's names (``a1, b1, c1`` or ``a, b``), their standard
        errors, :func:`goodness_of_fit` of the fit to the histogram, and whether the fit is
        degenerate (module docstring): a degenerate fit's coefficients are not results.

    Raises
    ------
    ValueError
        For an unknown ``kind``, too few samples or non-empty bins (see also
        :func:`histogram`).

    Examples
    --------
    >>> import numpy as np
    >>> fit = fit_distribution(np.random.default_rng(0).normal(25.0, 1.4, 20000), "gaussian")
    >>> round(fit.coefficients["b1"], 1), round(fit.coefficients["c1"] / 2, 1)  # mean, var
    (25.0, 2.0)

    Whole-number samples of a discrete power law ``p(k) ~ k^-1.5`` (unit bins):

    >>> from landlab_mdslide.analysis.powerlaw import sample_power_law
    >>> k = sample_power_law(1.5, 6000, discrete=True, seed=1)
    >>> fit = fit_distribution(k, "power_law")
    >>> fit.discrete, round(fit.coefficients["b"], 1)
    (True, -1.5)

    A Gaussian fitted to exponential samples sees only a flank: its peak lies outside the
    data, and its coefficients are not results.

    >>> fit = fit_distribution(np.random.default_rng(0).exponential(1.0, 1000), "gaussian",
    ...                        bins=12)
    >>> fit.degenerate, fit.reason.split(" = ")[0]
    (True, 'the peak b1')
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    x, y, unit = _histogram(samples, kind, bins, discrete)
    if x.size < len(_NAMES[kind]) + 2:
        raise ValueError(f"too few non-empty bins ({x.size}) to fit a {kind} law")
    p0 = _initial_guess(kind, x, y)
    model = _MODELS[kind]
    if kind == "power_law":  # fit in log space for the start, then in linear space (MATLAB)
        b, log_a = np.polyfit(np.log(x), np.log(y), 1)
        p0 = (np.exp(log_a), b)
    with warnings.catch_warnings():  # a covariance that cannot be estimated: degenerate
        warnings.simplefilter("ignore", OptimizeWarning)
        popt, pcov = curve_fit(model, x, y, p0=p0, maxfev=20000)
    y_fit = model(x, *popt)
    names = _NAMES[kind]
    with np.errstate(invalid="ignore"):
        errors = np.sqrt(np.diag(pcov))
    return DistributionFit(
        kind,
        dict(zip(names, map(float, popt), strict=True)),
        goodness_of_fit(y, y_fit, len(popt)),
        x,
        y,
        y_fit,
        unit,
        dict(zip(names, map(float, errors), strict=True)),
        _degeneracy(kind, popt, pcov, x),
    )


def _degeneracy(kind, popt, pcov, x):
    """Why the histogram at ``x`` does not determine the fit ``popt`` (``""`` if it does)."""
    if not (np.isfinite(popt).all() and np.isfinite(pcov).all()):
        return "the covariance of the coefficients is not finite"
    if (np.diag(pcov) < 0).any():
        return "the covariance has a negative variance"
    if kind not in ("gaussian", "lognormal"):
        return ""
    centre, width = float(popt[1]), float(popt[2])
    spacing = float(np.min(np.diff(x))) if x.size > 1 else 0.0
    low, high = float(x.min()) - 0.5 * spacing, float(x.max()) + 0.5 * spacing
    if width <= 0:
        return f"the width c1 = {width:.4g} is not positive"
    if not low <= centre <= high:
        return f"the peak b1 = {centre:.4g} lies outside the histogram [{low:.4g}, {high:.4g}]"
    if math.sqrt(width / 2.0) < 0.5 * spacing:
        return (
            f"the peak (sigma {math.sqrt(width / 2.0):.4g}) is narrower than a bin ({spacing:.4g})"
        )
    return ""


def _histogram(samples, kind, bins, discrete):
    """Centres, heights and whether the bins are unit-width (see :func:`histogram`)."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    data = _prepare(samples, kind)
    if _unit_bins_wanted(data, kind, bins, discrete):
        return (*_unit_bins(data, kind), True)
    if kind == "lognormal":
        data = np.log(data)
    if kind in ("gaussian", "lognormal"):
        counts, edges = np.histogram(data, bins="auto" if bins is None else bins)
        return 0.5 * (edges[1:] + edges[:-1]), counts.astype(float), False
    if kind == "exponential":
        counts, edges = np.histogram(data, bins="auto" if bins is None else bins)
        keep = counts > 0
        return (0.5 * (edges[1:] + edges[:-1]))[keep], (counts / np.diff(edges))[keep], False
    n_bins = int(bins or max(8, np.sqrt(data.size)))
    edges = np.geomspace(data.min(), data.max() * (1 + 1e-12), n_bins + 1)
    counts, edges = np.histogram(data, bins=edges)
    centres = np.sqrt(edges[1:] * edges[:-1])
    height = counts / np.diff(edges)
    keep = counts > 0
    return centres[keep], height[keep], False


def _unit_bins_wanted(data, kind, bins, discrete):
    whole = bool(np.all(data == np.round(data)))
    spans_few = kind not in ("gaussian", "lognormal") or np.ptp(data) < MAX_UNIT_BINS
    if discrete is None:
        return bins is None and whole and spans_few
    if not discrete:
        return False
    if bins is not None:
        raise ValueError("discrete=True bins by integer value: leave bins=None")
    if not whole:
        raise ValueError("discrete=True needs whole-number samples")
    if not spans_few:
        raise ValueError(f"a {kind} unit-bin histogram may span at most {MAX_UNIT_BINS} values")
    return True


def _unit_bins(data, kind):
    """One bin per integer value: centres and heights (module docstring)."""
    if kind in ("exponential", "power_law"):  # the non-empty bins only
        values, counts = np.unique(data, return_counts=True)
        return values, counts.astype(float)
    low = data.min()
    counts = np.bincount((data - low).astype(np.int64)).astype(float)
    k = low + np.arange(counts.size, dtype=float)
    if kind == "gaussian":
        return k, counts
    return np.log(k), counts / (np.log(k + 0.5) - np.log(k - 0.5))  # density of log x


def _prepare(samples, kind):
    data = np.asarray(samples, dtype=float).ravel()
    data = data[np.isfinite(data)]
    if kind != "gaussian":
        data = data[data > 0]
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
