"""Matplotlib views of block-model runs. Each ``plot_*`` takes ``ax=None`` and returns it."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .analysis import mean_moving_speed

STATIC_COLOR, MOVING_COLOR = "tab:red", "tab:green"


def _axes(ax):
    return plt.subplots()[1] if ax is None else ax


def _label(da):
    return f"{da.attrs.get('long_name', da.name)} [{da.attrs.get('units', '')}]"


def plot_blocks(ds, time_index=-1, ax=None, size=6.0):
    """Blocks in the tangent plane at one record: static red, moving green (as the paper).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> ds = BlockModel.lattice(6, 3, Parameters()).run(10, record_every=10)
    >>> plot_blocks(ds).get_xlabel()
    'downslope position [L]'
    """
    ax = _axes(ax)
    snap = ds.isel(time=time_index)
    moving = snap.moving.values.astype(bool)
    for mask, color, label in ((~moving, STATIC_COLOR, "static"),
                               (moving, MOVING_COLOR, "moving")):
        ax.scatter(snap.x.values[mask], snap.y.values[mask], s=size, c=color, label=label)
    ax.set_aspect("equal")
    ax.set_xlabel(_label(ds.x))
    ax.set_ylabel(_label(ds.y))
    ax.set_title(f"t = {float(snap.time):g} {ds.time.attrs.get('units', '')}")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_mean_velocity(ds, ax=None, **kwargs):
    """Mean speed of the moving blocks against time (paper fig. "mean velocity").

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> ds = BlockModel.lattice(6, 3, Parameters()).run(10)
    >>> plot_mean_velocity(ds).get_ylabel()
    'mean speed of the moving blocks [L T-1]'
    """
    ax = _axes(ax)
    speed = mean_moving_speed(ds)
    ax.plot(ds.time.values, speed.values, **kwargs)
    ax.set_xlabel(_label(ds.time))
    ax.set_ylabel(_label(speed))
    return ax


def plot_trigger_times(ds, ax=None):
    """Map of the blocks' first-motion times at their initial positions (grey: never).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> ds = BlockModel.lattice(6, 3, Parameters()).run(10, record_every=10)
    >>> plot_trigger_times(ds).get_ylabel()
    'initial cross-slope position [L]'
    """
    ax = _axes(ax)
    t = ds.trigger_time.values
    never = ~np.isfinite(t)
    ax.scatter(ds.x0.values[never], ds.y0.values[never], s=6, c="lightgrey", label="never")
    sc = ax.scatter(ds.x0.values[~never], ds.y0.values[~never], s=6, c=t[~never],
                    cmap="viridis")
    plt.colorbar(sc, ax=ax, label=_label(ds.trigger_time).replace(" (NaN: never moved)", ""))
    ax.set_aspect("equal")
    ax.set_xlabel(_label(ds.x0))
    ax.set_ylabel(_label(ds.y0))
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_distribution(fit, ax=None, label=None):
    """A histogram and its fitted law (:func:`~landlab_mdslide.analysis.fit_distribution`)
    on log-log axes (semi-log x for ``lognormal``, whose ``x`` is already a logarithm).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from landlab_mdslide.analysis import fit_distribution
    >>> fit = fit_distribution(np.random.default_rng(0).pareto(1.5, 2000) + 1, "power_law")
    >>> plot_distribution(fit).get_xscale()
    'log'
    """
    ax = _axes(ax)
    ax.plot(fit.x, fit.y, "o", ms=3, label=label or "histogram")
    xs = np.linspace(fit.x.min(), fit.x.max(), 200) if fit.kind == "lognormal" else np.geomspace(
        fit.x.min(), fit.x.max(), 200)
    coeffs = ", ".join(f"{k} = {v:.4g}" for k, v in fit.coefficients.items())
    ax.plot(xs, fit.curve(xs), "-", label=f"{fit.kind}: {coeffs}\nR² = {fit.goodness['r2']:.3f}")
    if fit.kind != "lognormal":
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.legend(fontsize="x-small")
    return ax


def plot_inverse_velocity(forecast, t=None, v=None, ax=None):
    """Inverse velocity, the fitted Voight/Fukuzono curve and the forecast failure time.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from landlab_mdslide.analysis import inverse_velocity_forecast
    >>> t = np.linspace(0.0, 80.0, 50)
    >>> f = inverse_velocity_forecast(t, 1.0 / (0.02 * (100.0 - t)), alpha=2.0)
    >>> plot_inverse_velocity(f, t).get_xlabel()
    'time'
    """
    ax = _axes(ax)
    if t is not None and v is not None:
        with np.errstate(divide="ignore"):
            ax.plot(t, 1.0 / np.asarray(v), ".", ms=2, color="0.6", label="1/v (all)")
    ax.plot(forecast.t, forecast.inverse_velocity, ".", ms=3, label="1/v (fitted window)")
    ax.plot(forecast.t, forecast.fitted, "-", label=f"Voight fit, alpha = {forecast.alpha:.2f}")
    ax.axvline(forecast.t_failure, ls="--", color="k",
               label=f"forecast t_f = {forecast.t_failure:.1f} ± {forecast.t_failure_sd:.1f}")
    ax.set_xlabel("time")
    ax.set_ylabel("1 / mean speed of the moving blocks")
    ax.legend(fontsize="x-small")
    return ax


def plot_trigger_time_vs_slope(params, cohesions, slopes_deg=None, ax=None):
    """Analytic triggering time of a mean block against slope, one curve per cohesion.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import PAPER
    >>> ax = plot_trigger_time_vs_slope(PAPER.replace(mu_slow=0.55, mu_dlow=0.56), [0.0, 0.1],
    ...                                 [30.0, 35.0, 40.0])
    >>> len(ax.get_lines())
    2
    """
    from .analysis import analytic_trigger_time

    ax = _axes(ax)
    slopes_deg = np.linspace(25.0, 45.0, 81) if slopes_deg is None else np.asarray(slopes_deg)
    for c in cohesions:
        steps = [analytic_trigger_time(params.mass_mean, params.replace(slope_deg=float(s)),
                                       cohesion=c) / params.dt for s in slopes_deg]
        ax.plot(slopes_deg, steps, label=f"c' = {c:g}")
    ax.set_xlabel("slope [degrees]")
    ax.set_ylabel("triggering time [steps]")
    ax.set_yscale("log")
    ax.legend(fontsize="small")
    return ax
