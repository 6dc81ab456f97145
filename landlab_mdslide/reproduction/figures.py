"""The report's figures, drawn from the ensembles, their summary table and the forecast."""

from __future__ import annotations

import numpy as np

from .. import analysis as an
from .. import plot
from ..md import PAPER, BlockModel
from .experiment import (
    KE_DEFINITIONS,
    PAPER_KE_LAW,
    PAPER_TABLE2,
    READINGS,
    VISCOSITIES,
    WINDOW_STEPS,
)
from .measure import _inter_event, _ke_samples, _try_fit, _window
from .report import FIGURES, _case


def draw_figures(runs, table, fukuzono, out):
    """Write the report's figures into the folder ``out`` (PNG files, by the Agg backend).

    Parameters
    ----------
    runs : dict
        The ensembles, ``{(reading, bond_rule, mu): [member, ...]}`` (:func:`run_ensembles`).
    table : dict
        Their summary (:func:`summarise`).
    fukuzono : tuple
        The inverse-velocity forecast of the first member at μ = 0 (``measure._fukuzono``).
    out : pathlib.Path
        The figure folder.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    draw = {
        "mean_velocity.png": lambda: _mean_velocity(plt, runs),
        "ke_increments.png": lambda: _ke_increments(plt, runs),
        "inter_event_times.png": lambda: _inter_event_times(plt, runs),
        "exponent_vs_viscosity.png": lambda: _exponent_vs_viscosity(plt, table),
        "fukuzono.png": lambda: _fukuzono_figure(plt, fukuzono),
        "blocks_and_layers.png": lambda: _blocks_and_layers(plt),
        "trigger_time_vs_slope.png": lambda: _trigger_time_vs_slope(plt),
    }
    for name in FIGURES:
        fig = draw[name]()
        fig.savefig(out / name, dpi=100)
        plt.close(fig)


def _mean_velocity(plt, runs):
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True, constrained_layout=True)
    for ax, mu in zip(axes, VISCOSITIES, strict=True):
        for member in runs["force", "rest", mu][:5]:
            ax.plot(member.lag, member.mean_speed, lw=0.7, label=f"seed {int(member.seed)}")
        ax.set_ylabel("mean speed")
        ax.set_title(f"viscosity mu = {mu}", fontsize="small")
    axes[0].legend(fontsize="x-small", ncol=5)
    axes[-1].set_xlabel("steps after the first trigger")
    return fig


def _ke_increments(plt, runs):
    fig, axes = plt.subplots(3, 3, figsize=(12, 10), constrained_layout=True)
    for row, definition in zip(axes, KE_DEFINITIONS, strict=True):
        for ax, mu in zip(row, VISCOSITIES, strict=True):
            samples = np.concatenate(
                [
                    _ke_samples(_window(m, WINDOW_STEPS), definition)
                    for m in runs["force", "rest", mu]
                ]
            )
            fit = _try_fit(samples, PAPER_KE_LAW[mu])
            if fit is None:
                ax.text(
                    0.5, 0.5, f"{PAPER_KE_LAW[mu]}: no fit", ha="center", transform=ax.transAxes
                )
            else:
                plot.plot_distribution(fit, ax=ax)
                if PAPER_KE_LAW[mu] == "gaussian":
                    ax.set_xscale("linear")
                    ax.set_yscale("linear")
                ax.legend(fontsize="xx-small")
            ax.set_title(f"{definition} KE increments, mu = {mu}, all seeds", fontsize="small")
    return fig


def _inter_event_times(plt, runs):
    fig, axes = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
    for ax, mu in zip(axes, VISCOSITIES, strict=True):
        gaps = np.concatenate(
            [_inter_event(_window(m, WINDOW_STEPS)) for m in runs["force", "rest", mu]]
        )
        plot.plot_distribution(an.fit_distribution(gaps, "power_law"), ax=ax)
        ax.legend(fontsize="xx-small")
        ax.set_title(f"inter-event times [steps], mu = {mu}, all seeds", fontsize="small")
    return fig


def _exponent_vs_viscosity(plt, table):
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    x = np.arange(len(VISCOSITIES))
    for shift, reading in zip((-0.1, 0.1), READINGS, strict=True):
        cases = [_case(table, reading=reading, mu=mu)["b_hist"] for mu in VISCOSITIES]
        mean = np.array([c["mean"] for c in cases])
        err = np.array([[c["mean"] - c["low"], c["high"] - c["mean"]] for c in cases]).T
        ax.errorbar(
            x + shift,
            mean,
            yerr=err,
            fmt="o",
            capsize=4,
            label=f"ours, viscosity read {reading.replace('_', ' ')}",
        )
    ax.plot(x, [PAPER_TABLE2[mu]["b"] for mu in VISCOSITIES], "k*", ms=10, label="paper")
    ax.set_xticks(x, [f"mu = {mu:g}" for mu in VISCOSITIES])
    ax.set_ylabel("inter-event exponent b (unit bins)")
    ax.legend(fontsize="small")
    return fig


def _fukuzono_figure(plt, fukuzono):
    t, speed, t_obs, window, forecast, _ = fukuzono
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    plot.plot_inverse_velocity(forecast, t, speed, ax=ax)
    ax.axvline(t_obs, color="tab:red", label=f"observed peak t = {t_obs:.1f}")
    ax.set_ylim(0, 30)
    ax.legend(fontsize="x-small")
    return fig


def _blocks_and_layers(plt):
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), constrained_layout=True)
    model = BlockModel.lattice(60, 20, PAPER.replace(viscosity=0.0), seed=0)
    parts = [model.run(1000, record_every=1) for _ in range(3)]
    snap = parts[-1].isel(time=[-1])
    plot.plot_blocks(snap, ax=axes[0], size=4)
    for k, label in ((0, "layers x1-x2"), (29, "layers x30-x31")):
        axes[1].plot(
            np.concatenate([p.time.values for p in parts]),
            np.concatenate([an.layer_displacement(p).values[:, k] for p in parts]),
            label=label,
        )
    axes[1].set_xlabel("time")
    axes[1].set_ylabel("relative mean displacement")
    axes[1].legend(fontsize="small")
    return fig


def _trigger_time_vs_slope(plt):
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    plot.plot_trigger_time_vs_slope(
        PAPER.replace(friction_sd=0.0, cohesion_sd=0.0),
        [0.0, 0.05, 0.1, 0.2],
        np.linspace(29.0, 45.0, 65),
        ax=ax,
    )
    return fig
