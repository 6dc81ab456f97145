import re

import numpy as np
import pytest
import xarray as xr

from landlab_mdslide.analysis import (
    centre_of_mass_start_time,
    fit_distribution,
    goodness_of_fit,
    inter_event_times,
    inverse_velocity_forecast,
    kinetic_energy_increments,
    layer_displacement,
    voight_inverse_velocity,
)
from landlab_mdslide.md import BlockModel, Parameters

N = 40000  # samples per known-law test: bin-count noise ~1 %, so 3-5 % tolerances


@pytest.fixture
def rng():
    return np.random.default_rng(42)


def test_gaussian_fit_recovers_mean_and_variance(rng):
    fit = fit_distribution(rng.normal(25.26, 1.4, N), "gaussian")
    assert fit.coefficients["b1"] == pytest.approx(25.26, abs=0.03)
    assert fit.coefficients["c1"] == pytest.approx(2 * 1.4**2, rel=0.03)  # c1 = 2 sigma^2
    assert fit.goodness["r2"] > 0.99


def test_sound_fits_are_not_degenerate_and_carry_standard_errors(rng):
    for kind, samples in [
        ("gaussian", rng.normal(25.26, 1.4, N)),
        ("lognormal", rng.lognormal(2.9, 0.5, N)),
        ("exponential", rng.exponential(6.0, N)),
        ("power_law", 1.0 + rng.pareto(1.5, N)),
    ]:
        fit = fit_distribution(samples, kind)
        assert not fit.degenerate and fit.reason == "", kind
        assert set(fit.standard_errors) == set(fit.coefficients), kind
        assert all(np.isfinite(v) and v > 0 for v in fit.standard_errors.values()), kind


@pytest.mark.parametrize(
    ("samples", "reason"),
    [
        # a decaying histogram: the Gaussian's peak is fitted beyond its first bin
        (np.random.default_rng(0).exponential(1.0, 1000), "the peak b1 = .* lies outside"),
        # one value and a few outliers: a spike narrower than its bin
        (np.r_[np.zeros(500), np.linspace(-1.0, 1.0, 11)], "narrower than a bin"),
    ],
)
def test_a_gaussian_the_histogram_does_not_determine_is_degenerate(samples, reason):
    fit = fit_distribution(samples, "gaussian", bins=12)
    assert fit.degenerate
    assert re.search(reason, fit.reason), fit.reason


def test_lognormal_fit_is_a_gaussian_of_the_logs(rng):
    fit = fit_distribution(rng.lognormal(2.9, 0.5, N), "lognormal")
    assert fit.coefficients["b1"] == pytest.approx(2.9, abs=0.02)
    assert fit.coefficients["c1"] == pytest.approx(2 * 0.5**2, rel=0.03)


def test_exponential_fit_recovers_the_rate(rng):
    fit = fit_distribution(rng.exponential(1 / 0.168, N), "exponential")
    assert fit.coefficients["b"] == pytest.approx(-0.168, rel=0.05)


def test_power_law_fit_recovers_the_pareto_exponent(rng):
    # Pareto with x_m = 1 and tail index 1.5: density x^-(2.5)
    fit = fit_distribution(1.0 + rng.pareto(1.5, N), "power_law")
    assert fit.coefficients["b"] == pytest.approx(-2.5, rel=0.05)
    assert fit.goodness["r2"] > 0.98


def test_goodness_of_fit_is_matlabs_formulas():
    y = np.array([3.0, 5.0, 4.0, 8.0, 10.0, 9.0])
    f = np.array([2.5, 5.5, 4.5, 7.0, 10.5, 9.5])
    n, m = y.size, 3
    sse = np.sum((y - f) ** 2)
    r2 = 1 - sse / np.sum((y - y.mean()) ** 2)
    g = goodness_of_fit(y, f, m)
    assert g["sse"] == sse and g["r2"] == r2
    assert g["adj_r2"] == 1 - (1 - r2) * (n - 1) / (n - m)
    assert g["rmse"] == np.sqrt(sse / (n - m))
    with pytest.raises(ValueError):
        goodness_of_fit(y[:3], f[:3], 3)


def test_unknown_kind_and_too_few_samples_are_rejected():
    with pytest.raises(ValueError, match="kind"):
        fit_distribution(np.ones(100), "weibull")
    with pytest.raises(ValueError, match="at least 10"):
        fit_distribution(np.arange(5.0), "gaussian")


@pytest.mark.parametrize("alpha", [1.6, 2.0, 2.4])
def test_voight_forecast_within_two_percent_with_noise(alpha, rng):
    t_f = 184.0
    t = np.linspace(0.0, 0.9 * t_f, 300)
    v = 1.0 / voight_inverse_velocity(t, 0.02, t_f, alpha)
    for _ in range(5):
        noisy = v * (1 + 0.02 * rng.standard_normal(t.size))
        forecast = inverse_velocity_forecast(t, noisy)
        assert forecast.t_failure == pytest.approx(t_f, rel=0.02)
        assert forecast.alpha == pytest.approx(alpha, rel=0.1)
        linear = inverse_velocity_forecast(t, noisy, alpha=alpha)
        assert linear.t_failure == pytest.approx(t_f, rel=0.02)


def test_forecast_rejects_bad_input():
    with pytest.raises(ValueError, match="alpha"):
        inverse_velocity_forecast(np.arange(10.0), np.arange(1.0, 11.0), alpha=0.88)
    with pytest.raises(ValueError, match="at least 4"):
        inverse_velocity_forecast(np.arange(3.0), np.ones(3))


def test_centre_of_mass_start_time_is_exact():
    # two blocks; block 1 (mass 3) moves 0.1 per record from record 2 on
    time = np.arange(1.0, 9.0)
    x0 = np.array([0.0, 1.0])
    x = np.tile(x0, (8, 1))
    x[2:, 1] += 0.1 * np.arange(1, 7)
    ds = xr.Dataset(
        {"x": (("time", "block"), x), "x0": ("block", x0), "mass": ("block", [1.0, 3.0])},
        coords={"time": time},
    )
    # shift = 3 * 0.1 k / 4 > 0.2  <=>  k > 2.67: k = 3, record index 4, t = 5
    assert centre_of_mass_start_time(ds, 0.2) == 5.0
    assert np.isnan(centre_of_mass_start_time(ds, 10.0))


def test_record_com_shift_agrees_with_the_positions():
    p = Parameters(mu_slow=0.55, mu_dlow=0.56)  # wet friction below tan(alpha): it slides
    ds = BlockModel.lattice(20, 6, p, seed=0).run(600, record_every=1)
    weight = ds.mass + ds.step * p.water_per_step  # m* = m + w(step), dry at the start
    expected = ((ds.x - ds.x0) * weight).sum("block") / weight.sum("block")
    assert float(ds.com_shift.max()) > 0.1
    assert np.allclose(ds.com_shift, expected, rtol=1e-12, atol=1e-15)
    t_star = centre_of_mass_start_time(ds, 1e-3)
    assert np.nanmin(ds.trigger_time) < t_star < ds.time.values[-1]
    # x_com alone also moves with the changing water weights: it is not T*'s measure
    assert centre_of_mass_start_time(ds, 0.5) > t_star


def test_layer_displacement_locates_a_constructed_fracture():
    nx, ny = 8, 5
    ix, iy = np.divmod(np.arange(nx * ny), ny)
    x0 = ix.astype(float)
    x = np.stack([x0, x0 + np.where(ix >= 5, 0.7, 0.0)])  # a crack opens between 4 and 5
    ds = xr.Dataset(
        {"x": (("time", "block"), x), "x0": ("block", x0), "y0": ("block", iy.astype(float))},
        coords={"time": [0.0, 1.0]},
    )
    rel = layer_displacement(ds)
    assert rel.sizes["layer_pair"] == nx - 1
    assert int(np.argmax(rel.isel(time=1).values)) == 4
    assert float(rel.isel(time=1).max()) == pytest.approx(0.7)
    assert float(abs(rel.isel(time=0)).max()) == 0.0


def test_inter_event_times_and_increments_on_a_run():
    ds = BlockModel.lattice(20, 8, Parameters(), seed=0).run(800, record_every=1)
    dt_events = inter_event_times(ds)
    assert dt_events.size > 5 and (dt_events >= 1).all()
    inc = kinetic_energy_increments(ds)
    assert inc.sizes["time"] == ds.sizes["time"] - 1
    with pytest.raises(ValueError, match="record_every=1"):
        inter_event_times(ds.isel(time=slice(None, None, 2)))
