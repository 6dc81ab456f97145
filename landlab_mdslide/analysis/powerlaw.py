"""Maximum-likelihood power-law fits, after Clauset, Shalizi & Newman (2009).

The paper fits ``y = a x^b`` to histograms by least squares
(:func:`~landlab_mdslide.analysis.distributions.fit_distribution`). A least-squares slope
depends on the binning and its R-square says little about the exponent; the estimator of
Clauset et al. does not bin at all:

* the exponent ``alpha`` of ``p(x) ~ x^-alpha`` for ``x >= xmin`` maximises the likelihood
  of the tail: ``alpha = 1 + n / sum(ln(x / xmin))`` for continuous data, and for whole
  numbers the maximum of ``-n ln zeta(alpha, xmin) - alpha sum(ln x)`` (``zeta`` the Hurwitz
  zeta function, the normaliser of the discrete law) on ``1 < alpha <= 6``
  (:data:`ALPHA_BOUNDS`);
* ``xmin``, unless given, is the sample value whose tail (at least :data:`MIN_TAIL`
  samples) has the smallest Kolmogorov-Smirnov distance between its empirical CDF and the
  fitted one;
* the 95 % interval of ``alpha`` comes from a nonparametric bootstrap: the whole sample is
  resampled with replacement and both ``xmin`` and ``alpha`` are estimated again.

Inter-event times are whole numbers of model steps, so the discrete estimator is the one
for them (``discrete=None`` picks it for whole-number samples). :func:`sample_power_law`
draws exact continuous or discrete power-law samples for tests and examples.

References
----------
A. Clauset, C. R. Shalizi and M. E. J. Newman, "Power-law distributions in empirical
data", SIAM Review 51(4), 661-703 (2009), doi:10.1137/070710111.

Examples
--------
>>> k = sample_power_law(2.0, 3000, discrete=True, seed=3)
>>> fit = fit_power_law(k, n_bootstrap=20)
>>> fit.discrete, round(fit.alpha, 1), fit.exponent == -fit.alpha
(True, 2.0, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar
from scipy.special import zeta

#: Smallest tail (samples ``>= xmin``) that :func:`fit_power_law` fits.
MIN_TAIL = 20
#: Range searched for the discrete exponent ``alpha`` (the continuous one is in closed form).
ALPHA_BOUNDS = (1.0 + 1e-6, 6.0)
_GRID = 33  # points per tail for the lower bounds of the KS distances (scan pruning)
_EXACT_BELOW = 1e12  # discrete sampling: exact inversion below, approximation above


@dataclass(frozen=True)
class PowerLawFit:
    """A maximum-likelihood power law ``p(x) ~ x^-alpha`` for ``x >= xmin``.

    Attributes
    ----------
    alpha : float
        Exponent of the density (or probability mass) ``x^-alpha``.
    exponent : float
        ``-alpha``: the ``b`` of the paper's ``y = a x^b``.
    xmin : float
        Start of the power-law tail.
    n_tail : int
        Number of samples ``>= xmin`` (those that ``alpha`` is fitted to).
    n : int
        Number of samples.
    ks_distance : float
        Kolmogorov-Smirnov distance between the tail's empirical CDF and the fitted one.
    alpha_ci95 : tuple of float
        2.5 and 97.5 % percentiles of the bootstrap estimates of ``alpha`` (``nan`` without
        bootstrap).
    discrete : bool
        Whether the discrete (whole-number) law was fitted.
    n_bootstrap : int
        Number of bootstrap resamples behind ``alpha_ci95``.

    Examples
    --------
    >>> fit = fit_power_law(sample_power_law(2.5, 2000, xmin=1.0, seed=0), xmin=1.0,
    ...                     n_bootstrap=0)
    >>> fit.n_tail, round(fit.alpha, 2), round(fit.exponent, 2)
    (2000, 2.5, -2.5)
    >>> print(fit)  # doctest: +NORMALIZE_WHITESPACE
    continuous power law p(x) ~ x^-2.502 (exponent -2.502) for x >= 1, 2000 of 2000
    samples in the tail, KS distance 0.00956, no bootstrap
    """

    alpha: float
    exponent: float
    xmin: float
    n_tail: int
    n: int
    ks_distance: float
    alpha_ci95: tuple
    discrete: bool
    n_bootstrap: int = 0

    def summary(self):
        """One human-readable line: law, exponent, interval, tail and KS distance."""
        law = "discrete" if self.discrete else "continuous"
        if self.n_bootstrap and np.all(np.isfinite(self.alpha_ci95)):
            lo, hi = self.alpha_ci95
            ci = f"alpha 95 % CI [{lo:.3f}, {hi:.3f}] ({self.n_bootstrap} bootstrap resamples)"
        else:
            ci = "no bootstrap"
        return (
            f"{law} power law p(x) ~ x^-{self.alpha:.3f} (exponent {self.exponent:.3f}) for "
            f"x >= {self.xmin:g}, {self.n_tail} of {self.n} samples in the tail, "
            f"KS distance {self.ks_distance:.3g}, {ci}"
        )

    def __str__(self):
        return self.summary()


def fit_power_law(samples, *, discrete=None, xmin=None, n_bootstrap=200, seed=0):
    """Fit ``p(x) ~ x^-alpha`` for ``x >= xmin`` by maximum likelihood (Clauset et al.).

    Parameters
    ----------
    samples : array_like
        Positive, finite values (e.g. inter-event times in steps).
    discrete : bool, optional
        Fit the discrete law (Hurwitz zeta normaliser; samples must be whole numbers) or
        the continuous one. Default: discrete exactly when all samples are whole numbers.
    xmin : float, optional
        Start of the tail. Default: the sample value, among those with at least
        :data:`MIN_TAIL` samples at or above it, that minimises the Kolmogorov-Smirnov
        distance between the tail's empirical and fitted CDFs.
    n_bootstrap : int, default 200
        Bootstrap resamples for ``alpha_ci95``: the whole sample is drawn again with
        replacement and fitted the same way (``xmin`` estimated again unless given).
        ``0`` skips the bootstrap.
    seed : int, default 0
        Seed of :func:`numpy.random.default_rng`, the only randomness (the bootstrap):
        the same seed gives the same result.

    Returns
    -------
    PowerLawFit

    Raises
    ------
    ValueError
        For no samples, non-finite or non-positive values, ``discrete=True`` with values
        that are not whole numbers, or fewer than :data:`MIN_TAIL` samples in the tail.

    Notes
    -----
    The discrete exponent maximises the log-likelihood on :data:`ALPHA_BOUNDS`; a fit at
    the upper bound means a tail steeper than ``x^-6``. The scan over ``xmin`` computes the
    exact KS distance of every candidate it cannot rule out by a lower bound (the largest
    deviation at a few points of the tail), so its choice is the full scan's.

    Examples
    --------
    >>> x = sample_power_law(1.5, 4000, discrete=True, seed=2)
    >>> fit = fit_power_law(x, n_bootstrap=30, seed=1)
    >>> round(fit.alpha, 2), bool(fit.alpha_ci95[0] < 1.5 < fit.alpha_ci95[1])
    (1.5, True)
    """
    data, discrete = _validate(samples, discrete)
    if xmin is not None:
        xmin = float(xmin)
        if not np.isfinite(xmin) or xmin <= 0:
            raise ValueError(f"xmin must be positive and finite, got {xmin}")
        if discrete and xmin != round(xmin):
            raise ValueError(f"a discrete power law needs a whole-number xmin, got {xmin}")
    n_bootstrap = int(n_bootstrap)
    if n_bootstrap < 0:
        raise ValueError(f"n_bootstrap must be >= 0, got {n_bootstrap}")
    alpha, x0, n_tail, ks = _fit_sorted(np.sort(data), discrete, xmin)
    ci = (float("nan"), float("nan"))
    if n_bootstrap:
        rng = np.random.default_rng(seed)
        boot = np.full(n_bootstrap, np.nan)
        for r in range(n_bootstrap):
            resample = np.sort(data[rng.integers(0, data.size, data.size)])
            try:
                boot[r] = _fit_sorted(resample, discrete, xmin)[0]
            except ValueError:  # a fixed xmin can leave a resample too small a tail
                continue
        if np.isfinite(boot).any():
            ci = tuple(float(v) for v in np.nanpercentile(boot, [2.5, 97.5]))
    return PowerLawFit(
        alpha=alpha,
        exponent=-alpha,
        xmin=x0,
        n_tail=n_tail,
        n=int(data.size),
        ks_distance=ks,
        alpha_ci95=ci,
        discrete=discrete,
        n_bootstrap=n_bootstrap,
    )


def sample_power_law(alpha, n, *, xmin=1, discrete=False, seed=0):
    """Draw ``n`` samples of the power law ``p(x) ~ x^-alpha`` for ``x >= xmin``.

    Parameters
    ----------
    alpha : float
        Exponent, ``> 1``.
    n : int
        Number of samples.
    xmin : float, default 1
        Smallest value (a positive whole number for ``discrete``).
    discrete : bool, default False
        Draw whole numbers with ``P(X = k) = k^-alpha / zeta(alpha, xmin)``.
    seed : int, default 0
        Seed of :func:`numpy.random.default_rng`.

    Returns
    -------
    numpy.ndarray
        ``float64`` (discrete samples are whole numbers stored as floats: for ``alpha``
        near 1 the tail overflows ``int64``).

    Notes
    -----
    Continuous: inversion, ``xmin u^(-1 / (alpha - 1))`` with ``u`` uniform on ``(0, 1]``.
    Discrete: exact inversion of the complementary CDF ``P(X >= k) = zeta(alpha, k) /
    zeta(alpha, xmin)``. Each sample starts at the inverse of its asymptotic form
    ``zeta(alpha, k) ~ (k - 1/2)^(1 - alpha) / (alpha - 1)``, i.e. ``floor(1/2 + (u (alpha -
    1) zeta(alpha, xmin))^(-1 / (alpha - 1)))`` (Clauset et al.'s approximation, their
    appendix D, with the exact normaliser), and is then moved, one integer at a time, to the
    ``k`` with ``P(X >= k + 1) < u <= P(X >= k)``. Beyond ``10^12`` the start is kept (its
    error in ``P`` there is below double precision). For ``alpha`` close to 1 the rare
    samples beyond the float64 range are ``inf``.

    Examples
    --------
    >>> sample_power_law(2.5, 8, discrete=True, seed=0).tolist()
    [1.0, 1.0, 1.0, 1.0, 2.0, 3.0, 1.0, 1.0]
    >>> bool(sample_power_law(2.5, 1000, xmin=2.0, seed=0).min() >= 2.0)
    True
    """
    alpha = float(alpha)
    if not alpha > 1:
        raise ValueError(f"a power law needs alpha > 1, got {alpha}")
    n = int(n)
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    xmin = float(xmin)
    if not np.isfinite(xmin) or xmin <= 0:
        raise ValueError(f"xmin must be positive and finite, got {xmin}")
    if discrete and xmin != round(xmin):
        raise ValueError(f"a discrete power law needs a whole-number xmin, got {xmin}")
    u = 1.0 - np.random.default_rng(seed).random(n)  # in (0, 1]
    with np.errstate(over="ignore"):  # alpha near 1: a few samples beyond float64 are inf
        if not discrete:
            return xmin * u ** (-1.0 / (alpha - 1.0))
        norm = zeta(alpha, xmin)
        k = np.floor(0.5 + (u * norm * (alpha - 1.0)) ** (-1.0 / (alpha - 1.0)))
    k = np.maximum(k, xmin)
    todo = np.flatnonzero(k < _EXACT_BELOW)
    while todo.size:
        kt, ut = k[todo], u[todo]
        down = zeta(alpha, kt) / norm < ut  # P(X >= k) < u: k too large
        up = ~down & (zeta(alpha, kt + 1.0) / norm >= ut)  # P(X >= k + 1) >= u: too small
        k[todo[down]] -= 1.0
        k[todo[up]] += 1.0
        todo = todo[down | up]
    return k


def _validate(samples, discrete):
    data = np.asarray(samples, dtype=float).ravel()
    if data.size == 0:
        raise ValueError("no samples to fit a power law to")
    if not np.isfinite(data).all():
        raise ValueError("power-law samples must be finite")
    if (data <= 0).any():
        raise ValueError(f"power-law samples must be positive, got a minimum of {data.min():g}")
    whole = bool(np.all(data == np.round(data)))
    if discrete is None:
        discrete = whole
    elif discrete and not whole:
        raise ValueError("discrete=True needs whole-number samples")
    if data.size < MIN_TAIL:
        raise ValueError(f"need at least MIN_TAIL = {MIN_TAIL} samples, got {data.size}")
    return data, bool(discrete)


def _nll(alpha, m, sum_log, x0):
    """Negative log-likelihood of a discrete tail (up to a constant)."""
    return m * np.log(zeta(alpha, x0)) + alpha * sum_log


def _golden_alpha(m, sum_log, x0, iterations=56):
    """Discrete MLE of many tails at once: golden sections of the convex likelihood."""
    g = (np.sqrt(5.0) - 1.0) / 2.0
    lo = np.full(np.shape(m), ALPHA_BOUNDS[0])
    hi = np.full(np.shape(m), ALPHA_BOUNDS[1])
    c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    fc, fd = _nll(c, m, sum_log, x0), _nll(d, m, sum_log, x0)
    for _ in range(iterations):
        left = fc < fd  # the minimum lies in [lo, d]
        lo, hi = np.where(left, lo, c), np.where(left, d, hi)
        c_new = np.where(left, hi - g * (hi - lo), d)
        d_new = np.where(left, c, lo + g * (hi - lo))
        f_new = _nll(np.where(left, c_new, d_new), m, sum_log, x0)
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
        c, d = c_new, d_new
    return 0.5 * (lo + hi)


def _discrete_alpha(m, sum_log, x0):
    res = minimize_scalar(
        lambda a: float(_nll(a, m, sum_log, x0)[()]),
        bounds=ALPHA_BOUNDS,
        method="bounded",
        options={"xatol": 1e-10},
    )
    return float(res.x)


class _Tails:
    """Sorted sample, its distinct values, and the KS deviations of candidate tails."""

    def __init__(self, x, discrete):
        self.discrete = discrete
        self.n = x.size
        self.u, self.lt = np.unique(x, return_index=True)  # values, count below each
        self.le = np.append(self.lt[1:], self.n)  # count at or below each value
        log_x = np.log(x)
        self.tail_log = np.append(np.cumsum(log_x[::-1])[::-1], 0.0)  # sum of log x[i:]

    def deviation(self, x0, lt0, alpha, norm, k):
        """Largest |empirical - fitted CDF| at the distinct values ``u[k]`` of tails.

        ``x0, lt0, alpha, norm`` (column arrays) describe the tails: start, samples below
        it, exponent and (discrete) ``zeta(alpha, x0)``; ``k`` indexes values ``>= x0``.
        Both CDFs are steps (discrete) or the fitted one is continuous, so the deviations
        just before and at each ``u[k]`` give the supremum.
        """
        m = self.n - lt0
        e_at = (self.le[k] - lt0) / m
        e_before = (self.lt[k] - lt0) / m
        v = self.u[k]
        if self.discrete:  # before u[k] means at u[k] - 1: P(X <= u - 1) = 1 - P(X >= u)
            f_before = 1.0 - zeta(alpha, v) / norm
            f_at = 1.0 - zeta(alpha, v + 1.0) / norm
        else:
            f_before = f_at = 1.0 - (v / x0) ** (1.0 - alpha)
        return np.maximum(np.abs(e_at - f_at), np.abs(e_before - f_before)).max(axis=-1)

    def ks(self, x0, lt0, alpha, k0):
        norm = zeta(alpha, x0) if self.discrete else 1.0
        k = np.arange(k0, self.u.size)
        return float(self.deviation(x0, lt0, alpha, norm, k))

    def alpha(self, x0, lt0, scan=False):
        m = self.n - lt0
        sum_log = self.tail_log[lt0]
        if not self.discrete:
            return 1.0 + m / (sum_log - m * np.log(x0))
        if scan:
            return _golden_alpha(m, sum_log, x0)
        return _discrete_alpha(m, sum_log, x0)

    def continuous_alpha(self, x, x0, lt0):
        """Return the closed-form exponent, summed afresh (running sums lose digits)."""
        return float(1.0 + (self.n - lt0) / np.sum(np.log(x[lt0:] / x0)))


def _fit_sorted(x, discrete, xmin):
    """``alpha, xmin, n_tail, ks`` of a sorted sample (``xmin`` None: KS scan)."""
    t = _Tails(x, discrete)
    if xmin is not None:
        lt0 = int(np.searchsorted(x, xmin, side="left"))
        if t.n - lt0 < MIN_TAIL:
            raise ValueError(
                f"need at least MIN_TAIL = {MIN_TAIL} samples >= xmin = {xmin:g}, got {t.n - lt0}"
            )
        if x[lt0] == x[-1] == xmin:
            raise ValueError(f"all tail samples equal xmin = {xmin:g}: no exponent")
        alpha = t.alpha(xmin, lt0) if discrete else t.continuous_alpha(x, xmin, lt0)
        k0 = int(np.searchsorted(t.u, xmin, side="left"))
        return alpha, xmin, t.n - lt0, t.ks(xmin, lt0, alpha, k0)
    last = t.u.size - 1
    # distinct values with a big enough tail that holds more than one value
    cand = np.flatnonzero(t.n - t.lt >= MIN_TAIL)
    cand = cand[cand < last]
    if cand.size == 0:
        raise ValueError(f"no tail of at least MIN_TAIL = {MIN_TAIL} samples has two values")
    x0, lt0 = t.u[cand], t.lt[cand]
    alpha = t.alpha(x0, lt0, scan=True)
    # lower bounds: deviations at _GRID points of each tail, then exact KS where needed
    grid = np.rint(cand[:, None] + np.linspace(0.0, 1.0, _GRID) * (last - cand[:, None]))
    col = (x0[:, None], lt0[:, None], alpha[:, None])
    norm = zeta(col[2], col[0]) if discrete else 1.0
    bound = t.deviation(*col, norm, grid.astype(np.int64))
    best, best_j = np.inf, -1
    for j in np.argsort(bound, kind="stable"):
        if bound[j] > best:
            break
        d = t.ks(x0[j], lt0[j], alpha[j], cand[j])
        if d < best or (d == best and j < best_j):  # ties: the larger tail
            best, best_j = d, j
    x0, lt0 = float(x0[best_j]), int(lt0[best_j])
    if discrete:  # refine the scan's golden-section exponent
        a = t.alpha(x0, lt0)
        return a, x0, t.n - lt0, t.ks(x0, lt0, a, cand[best_j])
    a = t.continuous_alpha(x, x0, lt0)
    return a, x0, t.n - lt0, t.ks(x0, lt0, a, cand[best_j])
