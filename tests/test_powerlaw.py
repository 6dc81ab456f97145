"""Maximum-likelihood power laws (Clauset et al. 2009) and unit-bin histograms of integers."""

import warnings

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from scipy.special import zeta

from landlab_mdslide.analysis import (
    PowerLawFit,
    fit_distribution,
    fit_power_law,
    histogram,
    sample_power_law,
)
from landlab_mdslide.analysis.powerlaw import ALPHA_BOUNDS, MIN_TAIL

N = 6000  # samples per recovery test: the standard error of alpha is (alpha - 1) / sqrt(N)


# --- the sampler -------------------------------------------------------------------------


@pytest.mark.parametrize(("alpha", "xmin"), [(1.2, 1), (2.5, 1), (2.0, 4)])
def test_discrete_sampler_is_the_exact_inverse_ccdf(alpha, xmin):
    # each sample is the k with P(X >= k + 1) < u <= P(X >= k), u the sampler's uniforms
    k = sample_power_law(alpha, 4000, xmin=xmin, discrete=True, seed=3)
    u = 1.0 - np.random.default_rng(3).random(4000)
    exact = k < 1e12
    ccdf = lambda v: zeta(alpha, v) / zeta(alpha, xmin)  # noqa: E731
    assert exact.mean() > 0.99 and (k == np.round(k)).all() and k.min() >= xmin
    assert (ccdf(k[exact] + 1) < u[exact]).all()
    assert (u[exact] <= ccdf(k[exact])).all()


@pytest.mark.parametrize(("alpha", "xmin"), [(1.5, 1), (2.5, 1), (3.0, 5)])
def test_discrete_sampler_frequencies_are_the_zeta_law(alpha, xmin):
    n = 50000
    k = sample_power_law(alpha, n, xmin=xmin, discrete=True, seed=11)
    values = xmin + np.arange(10.0)
    p = values**-alpha / zeta(alpha, xmin)
    tail = zeta(alpha, xmin + 10.0) / zeta(alpha, xmin)
    freq = np.append([(k == v).mean() for v in values], (k >= xmin + 10).mean())
    p = np.append(p, tail)
    z = (freq - p) / np.sqrt(p * (1 - p) / n)
    assert np.abs(z).max() < 4.0
    # the approximation it starts from alone is visibly off at the head for alpha = 2.5
    if alpha == 2.5:
        u = 1.0 - np.random.default_rng(11).random(n)
        approx = np.floor((xmin - 0.5) * u ** (-1 / (alpha - 1)) + 0.5)
        assert abs((approx == 1).mean() - p[0]) > 0.05


def test_continuous_sampler_is_pareto():
    x = sample_power_law(2.5, 50000, xmin=2.0, seed=5)
    assert x.min() >= 2.0
    for q in (2.5, 4.0, 10.0, 50.0):  # P(X >= q) = (q / xmin)^(1 - alpha)
        p = (q / 2.0) ** -1.5
        assert (x >= q).mean() == pytest.approx(p, abs=4 * np.sqrt(p * (1 - p) / x.size))


# --- maximum likelihood --------------------------------------------------------------------


@pytest.mark.parametrize("alpha", [1.2, 1.5, 2.0, 2.5])
def test_discrete_mle_recovers_alpha_inside_its_bootstrap_interval(alpha):
    x = sample_power_law(alpha, N, discrete=True, seed=0)
    fit = fit_power_law(x, n_bootstrap=40, seed=1)
    assert isinstance(fit, PowerLawFit) and fit.discrete
    assert fit.alpha == pytest.approx(alpha, abs=0.05)
    assert fit.exponent == -fit.alpha
    lo, hi = fit.alpha_ci95
    assert lo < alpha < hi and hi - lo < 0.2
    assert fit.n == N and MIN_TAIL <= fit.n_tail <= N
    assert fit.n_tail == int((x >= fit.xmin).sum())
    # the known xmin = 1: the whole sample, a tighter estimate
    known = fit_power_law(x, xmin=1, n_bootstrap=0)
    assert known.n_tail == N and known.alpha == pytest.approx(alpha, abs=3 * (alpha - 1) / N**0.5)


@pytest.mark.parametrize("alpha", [1.2, 1.5, 2.0, 2.5])
def test_unit_bin_histogram_fixes_the_log_bin_bias_on_integers(alpha):
    x = sample_power_law(alpha, N, discrete=True, seed=0)
    fit = fit_distribution(x, "power_law")
    assert fit.discrete
    assert (fit.x == np.round(fit.x)).all() and fit.y.sum() == N  # counts per integer
    assert fit.coefficients["b"] == pytest.approx(-alpha, abs=0.1)
    # what it was: log bins narrower than one step, counts / width, about x^-1 too steep
    old = fit_distribution(x, "power_law", discrete=False)
    assert not old.discrete
    assert old.coefficients["b"] < -alpha - 0.4
    assert old.goodness["r2"] > 0.99  # and a fine-looking R-square


@pytest.mark.parametrize("alpha", [1.5, 2.5])
def test_continuous_mle_and_histogram(alpha):
    x = sample_power_law(alpha, N, xmin=1.0, seed=2)
    fit = fit_power_law(x, n_bootstrap=25, seed=1)
    assert not fit.discrete
    assert fit.alpha == pytest.approx(alpha, abs=0.05)
    assert fit.alpha_ci95[0] < alpha < fit.alpha_ci95[1]
    known = fit_power_law(x, xmin=1.0, n_bootstrap=0)  # the closed form, by hand
    assert known.alpha == pytest.approx(1 + N / np.log(x).sum(), rel=1e-12)
    hist = fit_distribution(x, "power_law")  # continuous data: log bins, as before
    edges = np.geomspace(x.min(), x.max() * (1 + 1e-12), int(np.sqrt(N)) + 1)
    counts = np.histogram(x, edges)[0]
    keep = counts > 0
    assert not hist.discrete
    assert np.array_equal(hist.x, np.sqrt(edges[1:] * edges[:-1])[keep])
    assert np.array_equal(hist.y, (counts / np.diff(edges))[keep])
    assert hist.coefficients["b"] == pytest.approx(-alpha, rel=0.05)


def test_xmin_is_found_above_a_non_power_law_body():
    rng = np.random.default_rng(4)
    body = rng.integers(1, 10, 3000).astype(float)  # uniform on 1..9
    x = np.concatenate([body, sample_power_law(2.5, 3000, xmin=10, discrete=True, seed=4)])
    fit = fit_power_law(x, n_bootstrap=20)
    assert 10 <= fit.xmin <= 12
    assert fit.alpha == pytest.approx(2.5, abs=0.1)
    assert fit_power_law(x, xmin=1, n_bootstrap=0).alpha < 2.0  # the body spoils xmin = 1

    xc = np.concatenate([rng.uniform(1.0, 5.0, 1000), sample_power_law(2.0, 3000, xmin=5.0)])
    fit = fit_power_law(xc, n_bootstrap=20)
    assert 4.5 < fit.xmin < 5.5
    assert fit.alpha == pytest.approx(2.0, abs=0.07)


def _brute_force_scan(x, discrete):
    """Clauset et al.'s scan written out: every candidate, every value of its tail."""
    x = np.sort(x)
    best = (np.inf, None, None)
    for x0 in np.unique(x)[:-1]:
        t = x[x >= x0]
        m = t.size
        if m < MIN_TAIL:
            continue
        if discrete:
            s = np.log(t).sum()
            a = minimize_scalar(
                lambda a, m=m, s=s, x0=x0: m * np.log(zeta(a, x0)) + a * s,
                bounds=ALPHA_BOUNDS,
                method="bounded",
                options={"xatol": 1e-10},
            ).x
            v = np.arange(x0, t.max() + 1)
            d = np.abs(np.searchsorted(t, v, side="right") / m - 1 + zeta(a, v + 1) / zeta(a, x0))
        else:
            a = 1 + m / np.log(t / x0).sum()
            f = 1 - (t / x0) ** (1 - a)
            i = np.arange(1, m + 1)
            d = np.maximum(np.abs(i / m - f), np.abs((i - 1) / m - f))
        if d.max() < best[0] - 1e-9:
            best = (d.max(), x0, a)
    return best


@pytest.mark.parametrize("discrete", [True, False])
def test_pruned_xmin_scan_is_the_full_scan(discrete):
    rng = np.random.default_rng(8)
    for trial in range(3):
        alpha = rng.uniform(1.8, 3.0)  # the brute force visits every integer of the tail
        body = rng.integers(1, 6, 300).astype(float) if discrete else rng.uniform(1, 6, 300)
        tail = sample_power_law(alpha, 500, xmin=6, discrete=discrete, seed=trial)
        x = np.concatenate([body, tail])
        fit = fit_power_law(x, discrete=discrete, n_bootstrap=0)
        ks, x0, a = _brute_force_scan(x, discrete)
        assert fit.xmin == x0
        assert fit.alpha == pytest.approx(a, abs=1e-7)
        assert fit.ks_distance == pytest.approx(ks, abs=1e-7)


def test_same_seed_same_bits():
    x = sample_power_law(1.8, 2000, discrete=True, seed=9)
    assert np.array_equal(x, sample_power_law(1.8, 2000, discrete=True, seed=9))
    assert not np.array_equal(x, sample_power_law(1.8, 2000, discrete=True, seed=10))
    a, b = fit_power_law(x, n_bootstrap=15, seed=3), fit_power_law(x, n_bootstrap=15, seed=3)
    assert a == b and str(a) == str(b)
    assert fit_power_law(x, n_bootstrap=15, seed=4).alpha_ci95 != a.alpha_ci95


def test_summary_is_readable():
    fit = fit_power_law(sample_power_law(2.0, 1000, discrete=True, seed=1), n_bootstrap=10)
    text = str(fit)
    assert text == fit.summary()
    assert text.startswith("discrete power law p(x) ~ x^-")
    parts = (f"{fit.alpha:.3f}", f"{fit.xmin:g}", f"{fit.n_tail} of 1000", "95 % CI", "10 boot")
    assert all(part in text for part in parts)
    assert "no bootstrap" in str(fit_power_law(np.arange(1.0, 40.0), n_bootstrap=0))
    assert np.isnan(fit_power_law(np.arange(1.0, 40.0), n_bootstrap=0).alpha_ci95).all()


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="no samples"):
        fit_power_law([])
    with pytest.raises(ValueError, match="positive"):
        fit_power_law(np.r_[np.arange(1.0, 50.0), 0.0])
    with pytest.raises(ValueError, match="positive"):
        fit_power_law(np.r_[np.arange(1.0, 50.0), -3.0])
    with pytest.raises(ValueError, match="finite"):
        fit_power_law(np.r_[np.arange(1.0, 50.0), np.nan])
    with pytest.raises(ValueError, match=f"at least MIN_TAIL = {MIN_TAIL}"):
        fit_power_law(np.arange(1.0, MIN_TAIL))
    with pytest.raises(ValueError, match=f"at least MIN_TAIL = {MIN_TAIL} samples >= xmin"):
        fit_power_law(np.arange(1.0, 100.0), xmin=90)
    with pytest.raises(ValueError, match="whole-number samples"):
        fit_power_law(np.arange(1.0, 50.0) + 0.5, discrete=True)
    with pytest.raises(ValueError, match="whole-number xmin"):
        fit_power_law(np.arange(1.0, 50.0), xmin=2.5)
    with pytest.raises(ValueError, match="equal xmin"):
        fit_power_law(np.full(50, 3.0), xmin=3)
    with pytest.raises(ValueError, match="two values"):
        fit_power_law(np.full(50, 3.0))
    with pytest.raises(ValueError, match="alpha > 1"):
        sample_power_law(1.0, 10)
    with pytest.raises(ValueError, match="whole-number xmin"):
        sample_power_law(2.0, 10, xmin=1.5, discrete=True)


# --- unit bins for the other kinds ---------------------------------------------------------


def test_unit_bins_for_every_kind_of_integer_sample():
    rng = np.random.default_rng(6)
    k = np.round(rng.normal(25.0, 3.0, 20000))
    x, y = histogram(k, "gaussian")
    assert np.array_equal(x, np.arange(k.min(), k.max() + 1)) and y.sum() == k.size
    fit = fit_distribution(k, "gaussian")
    assert fit.discrete and fit.coefficients["b1"] == pytest.approx(25.0, abs=0.05)
    assert fit.coefficients["c1"] == pytest.approx(2 * (9 + 1 / 12), rel=0.03)  # + rounding

    # log-normal: bins at log k, heights per unit of log k (counts per integer would shift
    # the mean of the logs by -sigma^2 = -0.25)
    k = np.round(rng.lognormal(3.0, 0.5, 20000))
    fit = fit_distribution(k, "lognormal")
    assert fit.discrete and np.allclose(np.exp(fit.x), np.round(np.exp(fit.x)))
    assert fit.coefficients["b1"] == pytest.approx(3.0, abs=0.03)
    assert fit.coefficients["c1"] == pytest.approx(2 * 0.5**2, rel=0.05)

    k = 1 + np.floor(rng.exponential(1 / 0.168, 20000))  # geometric, P(k) ~ exp(-0.168 k)
    fit = fit_distribution(k, "exponential")
    assert fit.discrete and fit.coefficients["b"] == pytest.approx(-0.168, rel=0.05)


def test_discrete_switch():
    k = sample_power_law(2.0, 500, discrete=True, seed=0)
    assert not fit_distribution(k, "power_law", bins=12).discrete  # a bin count: log bins
    assert fit_distribution(k, "power_law", bins=12).x.size <= 12
    with pytest.raises(ValueError, match="leave bins=None"):
        histogram(k, "power_law", bins=12, discrete=True)
    with pytest.raises(ValueError, match="whole-number"):
        histogram(k + 0.5, "power_law", discrete=True)
    assert fit_distribution(k + 0.5, "power_law").discrete is False


@pytest.mark.parametrize("discrete", [False, True])
@pytest.mark.parametrize("alpha", [1.5, 2.5])
def test_the_fit_agrees_with_the_powerlaw_package(alpha, discrete):
    """The `powerlaw` package (Alstott et al. 2014) as an oracle: the same MLE and KS x_min.

    Kept as our own because it is 12-20 times faster on these samples
    (benchmarks/bench_powerlaw.py, docs/analysis.md).
    """
    powerlaw = pytest.importorskip("powerlaw")
    x = sample_power_law(alpha, 3000, discrete=discrete, seed=3)
    ours = fit_power_law(x, discrete=discrete, n_bootstrap=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # its own divide-by-zero and deprecation warnings
        theirs = powerlaw.Fit(x, discrete=discrete, verbose=False)
        theirs_alpha, theirs_xmin = float(theirs.alpha), float(theirs.xmin)
    assert -ours.exponent == pytest.approx(theirs_alpha, rel=2e-3)
    assert ours.xmin == pytest.approx(theirs_xmin, rel=2e-3)
