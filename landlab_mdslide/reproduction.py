"""Regenerate ``docs/reproduction.md``: the paper's experiments at three viscosities.

``mdslide reproduce --out docs/reproduction`` (or :func:`reproduce`) runs the 60 x 20 lattice of
the paper preset at viscosity 0.05, 0.01 and 0 (seed 0), measures what the paper measures, and
writes the figures to the output folder and the report beside it. Same seed, same numbers.
"""

from __future__ import annotations

import pathlib
from dataclasses import dataclass

import numpy as np

from . import analysis as an
from .md import PAPER, BlockModel

VISCOSITIES = (0.05, 0.01, 0.0)
N_STEPS, CHUNK = 15000, 1000
#: The paper's Table 1 and Table 2 (its values, as printed).
PAPER_TABLE1 = {
    "gaussian": {
        "sse": 2702,
        "r2": 0.991,
        "adj_r2": 0.991,
        "rmse": 7.583,
        "a1": 295.3,
        "b1": 25.26,
        "c1": 3.901,
    },
    "lognormal": {
        "sse": 1.862,
        "r2": 1.0,
        "adj_r2": 1.0,
        "rmse": 0.331,
        "a1": 370.4,
        "b1": 18.07,
        "c1": 0.515,
    },
    "exponential": {
        "sse": 50.4,
        "r2": 0.947,
        "adj_r2": 0.944,
        "rmse": 1.833,
        "a": 15.61,
        "b": -0.168,
    },
    "power_law": {
        "sse": 26.95,
        "r2": 0.972,
        "adj_r2": 0.970,
        "rmse": 1.34,
        "a": 33.28,
        "b": -1.033,
    },
}
PAPER_TABLE2 = {
    0.05: {"sse": 72.41, "r2": 0.9942, "adj_r2": 0.9937, "rmse": 2.691, "a": 152, "b": -2.508},
    0.01: {"sse": 26.31, "r2": 0.9816, "adj_r2": 0.9803, "rmse": 1.324, "a": 37.06, "b": -1.485},
    0.0: {"sse": 119.2, "r2": 0.9979, "adj_r2": 0.9976, "rmse": 2.504, "a": 48.33, "b": -1.183},
}


@dataclass
class _Run:
    """Scalar series of one run (every step) and a few snapshots."""

    viscosity: float
    time: np.ndarray
    mean_speed: np.ndarray
    mean_ke: np.ndarray
    n_started: np.ndarray
    com_shift: np.ndarray
    layers: np.ndarray  # (time, pair) relative displacement of layers 1-2 and 30-31
    model: BlockModel
    snapshots: dict


def _run_experiment(viscosity, seed=0, n_steps=N_STEPS, params=PAPER):
    """One paper run, recorded every step in chunks (scalars kept, positions at snapshots)."""
    model = BlockModel.lattice(60, 20, params.replace(viscosity=viscosity), seed=seed)
    parts, snapshots = [], {}
    for _ in range(n_steps // CHUNK):
        ds = model.run(CHUNK, record_every=1)
        rel = an.layer_displacement(ds).values[:, [0, 29]]
        parts.append(
            (
                ds.time.values,
                an.mean_moving_speed(ds).values,
                an.mean_kinetic_energy(ds).values,
                ds.n_started.values,
                ds.com_shift.values,
                rel,
            )
        )
        snapshots[float(ds.time.values[-1])] = ds.isel(time=[-1])
    cols = [np.concatenate(c) for c in zip(*parts, strict=True)]
    return _Run(viscosity, *cols, model=model, snapshots=snapshots)


#: Increments below this fraction of the largest are round-off (e.g. the water weight of
#: blocks at rest in the "moving" state), not events, and are left out of Table 1.
KE_NOISE_FLOOR = 1e-6


def _ke_samples(run):
    inc = np.abs(np.diff(run.mean_ke))
    return inc[inc > KE_NOISE_FLOOR * inc.max()]


def _fit(samples, kind):
    try:
        return an.fit_distribution(samples, kind)
    except (RuntimeError, ValueError) as err:  # no convergence: say so in the report
        return str(err).split("\n")[0]


def _smooth(v, width=101):
    v = np.where(np.isfinite(v), v, 0.0)
    return np.convolve(v, np.ones(width) / width, mode="same")


def _fukuzono(run):
    """Forecast from the accelerating phase; 'observed' failure = peak of the mean speed."""
    speed = _smooth(run.mean_speed)
    t_obs = float(run.time[int(np.argmax(speed))])
    window = (0.4 * t_obs, 0.85 * t_obs)
    forecast = an.inverse_velocity_forecast(run.time, speed, window=window)
    linear = an.inverse_velocity_forecast(run.time, speed, alpha=2.0, window=window)
    return t_obs, window, forecast, linear


def _figures(runs, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import plot

    def save(fig, name):
        fig.savefig(out / name, dpi=100)
        plt.close(fig)

    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True, constrained_layout=True)
    for ax, run in zip(axes, runs, strict=True):
        ax.plot(run.time, run.mean_speed, lw=0.8)
        ax.set_ylabel("mean speed")
        ax.set_title(f"viscosity mu = {run.viscosity}", fontsize="small")
    axes[-1].set_xlabel("time")
    save(fig, "mean_velocity.png")

    fig, axes = plt.subplots(2, 2, figsize=(10, 8), constrained_layout=True)
    panels = [
        (runs[0], "gaussian"),
        (runs[1], "lognormal"),
        (runs[2], "exponential"),
        (runs[2], "power_law"),
    ]
    for ax, (run, kind) in zip(axes.ravel(), panels, strict=True):
        fit = _fit(_ke_samples(run), kind)
        if isinstance(fit, str):
            ax.text(
                0.5,
                0.5,
                f"{kind}: no fit\n{fit}",
                ha="center",
                transform=ax.transAxes,
                fontsize="small",
            )
        else:
            plot.plot_distribution(fit, ax=ax)
        ax.set_title(f"|KE increment|, mu = {run.viscosity}, {kind}", fontsize="small")
    save(fig, "ke_increments.png")

    fig, axes = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
    for ax, run in zip(axes, runs, strict=True):
        dt = np.diff(np.flatnonzero(run.n_started > 0))
        plot.plot_distribution(an.fit_distribution(dt, "power_law"), ax=ax)
        ax.set_title(f"inter-event times [steps], mu = {run.viscosity}", fontsize="small")
    save(fig, "inter_event_times.png")

    t_obs, window, forecast, _ = _fukuzono(runs[2])
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    plot.plot_inverse_velocity(forecast, runs[2].time, _smooth(runs[2].mean_speed), ax=ax)
    ax.axvline(t_obs, color="tab:red", label=f"observed peak t = {t_obs:.1f}")
    ax.set_ylim(0, 30)
    ax.legend(fontsize="x-small")
    save(fig, "fukuzono.png")

    fig, axes = plt.subplots(2, 1, figsize=(10, 7), constrained_layout=True)
    run = runs[2]
    snap = run.snapshots[min(run.snapshots, key=lambda t: abs(t - t_obs))]
    plot.plot_blocks(snap, ax=axes[0], size=4)
    axes[1].plot(run.time, run.layers[:, 0], label="layers x1-x2")
    axes[1].plot(run.time, run.layers[:, 1], label="layers x30-x31")
    axes[1].set_xlabel("time")
    axes[1].set_ylabel("relative mean displacement")
    axes[1].legend(fontsize="small")
    save(fig, "blocks_and_layers.png")

    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    plot.plot_trigger_time_vs_slope(
        PAPER.replace(friction_sd=0.0, cohesion_sd=0.0),
        [0.0, 0.05, 0.1, 0.2],
        np.linspace(29.0, 45.0, 65),
        ax=ax,
    )
    save(fig, "trigger_time_vs_slope.png")


def _table1(runs):
    samples = [_ke_samples(r) for r in runs]
    ours = {
        "gaussian": _fit(samples[0], "gaussian"),
        "lognormal": _fit(samples[1], "lognormal"),
        "exponential": _fit(samples[2], "exponential"),
        "power_law": _fit(samples[2], "power_law"),
    }
    head = (
        "| KDE | mu = 0.05 (Gauss) paper | ours | mu = 0.01 (log-normal) paper | ours | "
        "mu = 0 exponential paper | ours | mu = 0 power law paper | ours |"
    )
    lines = [head, "|" + "---|" * 9]
    rows = [
        ("SSE", "sse"),
        ("R-square", "r2"),
        ("Adj. R-square", "adj_r2"),
        ("RMSE", "rmse"),
        ("a1 / a", ("a1", "a")),
        ("b1 / b", ("b1", "b")),
        ("c1", ("c1",)),
    ]
    for label, key in rows:
        cells = []
        for kind in ("gaussian", "lognormal", "exponential", "power_law"):
            keys = key if isinstance(key, tuple) else (key,)
            paper = next((PAPER_TABLE1[kind][k] for k in keys if k in PAPER_TABLE1[kind]), None)
            fit = ours[kind]
            if isinstance(fit, str):
                mine = "no fit"
            else:
                values = {**fit.goodness, **fit.coefficients}
                mine = next((f"{values[k]:.4g}" for k in keys if k in values), "—")
            cells += ["—" if paper is None else f"{paper:.4g}", mine]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    matrix = ["| mu | " + " | ".join(an.distributions.KINDS) + " |", "|---|---|---|---|---|"]
    for run, s in zip(runs, samples, strict=True):
        r2 = []
        for kind in an.distributions.KINDS:
            fit = _fit(s, kind)
            r2.append("no fit" if isinstance(fit, str) else f"{fit.goodness['r2']:.3f}")
        matrix.append(f"| {run.viscosity} | " + " | ".join(r2) + " |")
    return lines, matrix, samples


def _table2(runs):
    lines = [
        "| T_r distribution (power law) | mu = 0.05 paper | ours | mu = 0.01 paper | ours | "
        "mu = 0 paper | ours |",
        "|" + "---|" * 7,
    ]
    fits = {
        r.viscosity: an.fit_distribution(np.diff(np.flatnonzero(r.n_started > 0)), "power_law")
        for r in runs
    }
    for label, key in [
        ("SSE", "sse"),
        ("R-square", "r2"),
        ("Adj. R-square", "adj_r2"),
        ("RMSE", "rmse"),
        ("a", "a"),
        ("b", "b"),
    ]:
        cells = []
        for mu in VISCOSITIES:
            values = {**fits[mu].goodness, **fits[mu].coefficients}
            cells += [f"{PAPER_TABLE2[mu][key]:.4g}", f"{values[key]:.4g}"]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return lines, fits


def reproduce(out="docs/reproduction", report=None, seed=0):
    """Run the experiments, write the figures into ``out`` and the report.

    The report goes to ``report`` (default ``<out>.md``). Returns the report's path.

    Examples
    --------
    About 40 s on a laptop; ``tests/test_reproduction.py`` runs it and checks that the
    committed report is exactly what it writes.

    >>> reproduce("docs/reproduction")  # doctest: +SKIP
    PosixPath('docs/reproduction.md')
    """
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report = pathlib.Path(report) if report else out.with_suffix(".md")
    runs = [_run_experiment(mu, seed=seed) for mu in VISCOSITIES]
    scaled = [_run_experiment(20 * mu, seed=seed, n_steps=6000) for mu in VISCOSITIES]
    _figures(runs, out)
    table1, matrix, _ = _table1(runs)
    table2, fits2 = _table2(runs)
    t_obs, window, forecast, linear = _fukuzono(runs[2])
    if forecast.alpha < 1.01:
        voight = (
            "Voight's law with α free runs to its bound α → 1 (exponential rather than "
            "finite-time acceleration) and gives no meaningful failure time "
            "(the fitted t_f, far beyond the run, is not reported: it depends on the "
            "optimiser's path, and so on the numpy and scipy versions)"
        )
    else:
        voight = (
            f"Voight's law with α free forecasts t_f = {forecast.t_failure:.1f} ± "
            f"{forecast.t_failure_sd:.1f} with α = {forecast.alpha:.2f} "
            f"({100 * (forecast.t_failure / t_obs - 1):+.1f} % from the observed peak)"
        )
    v_max = [float(np.nanmax(r.mean_speed)) for r in runs]
    drag = VISCOSITIES[0] * v_max[0]
    weight = PAPER.mass_mean * PAPER.g * np.cos(PAPER.slope_rad) * PAPER.mu_dlow
    rel = lambda p: p.relative_to(report.parent) if p.is_relative_to(report.parent) else p  # noqa: E731
    fig = {
        name: rel(out / name)
        for name in (
            "mean_velocity.png",
            "ke_increments.png",
            "inter_event_times.png",
            "fukuzono.png",
            "blocks_and_layers.png",
            "trigger_time_vs_slope.png",
        )
    }
    summary = []
    for r in runs:
        trig = r.model.trigger_time / PAPER.dt
        t_star = an.centre_of_mass_start_time(_as_ds(r), 0.01)
        summary.append(
            f"| {r.viscosity} | {int(np.nanmin(trig))} | {int(np.isfinite(trig).sum())} | "
            f"{int((r.n_started > 0).sum())} | {r.model.n_broken} | {np.nanmax(r.mean_speed):.3f}"
            f" | {t_star:.2f} | {r.com_shift[-1]:.2f} |"
        )
    sens = []
    for r in scaled:
        b = an.fit_distribution(np.diff(np.flatnonzero(r.n_started > 0)), "power_law")
        sens.append(
            f"| {r.viscosity:g} | {np.nanmax(r.mean_speed):.3f} | {r.model.n_broken} | "
            f"{b.coefficients['b']:.3f} | {b.goodness['r2']:.3f} |"
        )
    text = REPORT.format(
        steps=N_STEPS,
        seed=seed,
        fig=fig,
        summary="\n".join(summary),
        table1="\n".join(table1),
        matrix="\n".join(matrix),
        table2="\n".join(table2),
        b=[f"{fits2[mu].coefficients['b']:.3f}" for mu in VISCOSITIES],
        t_obs=t_obs,
        w0=window[0],
        w1=window[1],
        voight=voight,
        tf_lin=linear.t_failure,
        err_lin=100 * (linear.t_failure / t_obs - 1),
        sens="\n".join(sens),
        floor=KE_NOISE_FLOOR,
        vmax=[f"{v:.2f}" for v in v_max],
        drop=100 * (1 - v_max[0] / v_max[2]),
        drag=drag,
        friction=weight,
        ratio=weight / drag,
    )
    report.write_text(text)
    return report


def _as_ds(run):
    import xarray as xr

    return xr.Dataset({"com_shift": ("time", run.com_shift)}, coords={"time": run.time})


REPORT = """# Reproduction of the paper's experiments

Generated by `mdslide reproduce --out docs/reproduction` (seed {seed}; same seed, same
numbers). The paper preset (`docs/model.md`) on a 60 × 20 lattice, {steps} steps of
`dt = 0.01`, recorded every step, at the paper's three viscosities. The paper does not list
all of its parameters, so this is a reproduction of its *qualitative* claims with our preset,
not of its numbers; its values stand beside ours for reference.

## What happens

| viscosity | first trigger (step) | blocks ever moved | steps with onsets | broken bonds | max mean speed | T* (ε = 0.01) | final COM shift |
|---|---|---|---|---|---|---|---|
{summary}

![mean velocity]({fig[mean_velocity.png]})

First triggers fall in the paper's 80–180 steps. The mean-velocity curves have the shapes the
paper describes: at μ = 0.05 phases of acceleration and deceleration (stick-slip-like), at
μ = 0.01 acceleration phases, and at μ = 0 a rapid final acceleration. Fractures (broken bonds,
gaps between layers) and detachment of the toe appear in all three.

![blocks and layers]({fig[blocks_and_layers.png]})

Above: the lattice at the time of the μ = 0 velocity peak (static red, moving green). Below:
relative mean displacement between layers 1–2 (upslope edge) and 30–31 (centre), as in the
paper's figure 21: a jump marks a fracture between the two layers.

![triggering time against slope]({fig[trigger_time_vs_slope.png]})

Analytic triggering time of a mean block (eq. int4, corrected) against slope for four
cohesions, the paper's figure 3a: steeper slopes and weaker cohesion trigger sooner, and below
a slope that rises with cohesion a block never triggers.

## Table 1: kinetic-energy increments

Samples: absolute increments of the mean kinetic energy per block between successive steps,
above a noise floor of {floor:g} times the largest (smaller ones are round-off, not events).
Histograms and fits as in `landlab_mdslide.analysis.distributions` (equal-width bins for
Gauss, log-normal and exponential, logarithmic bins for the power law). Layout as the paper's
Table 1, paper's value then ours.

{table1}

R-square of every law for every viscosity (which law fits best):

{matrix}

![KE increments]({fig[ke_increments.png]})

## Table 2: inter-event times

Samples: steps between successive steps at which at least one block starts to move;
power-law fit on logarithmic bins.

{table2}

![inter-event times]({fig[inter_event_times.png]})

## Fukuzono / Voight forecast (μ = 0)

The observed failure is taken as the peak of the smoothed (101-step running mean) speed of
the moving blocks, at t = {t_obs:.1f}. Voight's law fitted to 1/v over the window
[{w0:.1f}, {w1:.1f}] (from 40 % to 85 % of that time): {voight}. Fukuzono's linear rule
(α = 2) on the same window gives t_f = {tf_lin:.1f} ({err_lin:+.1f} % from the observed peak).

![Fukuzono]({fig[fukuzono.png]})

## Sensitivity: viscosity twenty times larger

| viscosity | max mean speed | broken bonds | inter-event exponent b | R-square |
|---|---|---|---|---|
{sens}

## What reproduces and what does not

* **Reproduces:** first triggers between 80 and 180 steps for a subset of blocks;
  fractures, detachments and patchy failure of the rough surface; mean-velocity curves whose
  final acceleration grows as viscosity falls (maximum mean speed {vmax[0]}, {vmax[1]},
  {vmax[2]} for μ = 0.05, 0.01, 0); power-law-like inter-event-time distributions for every
  viscosity (R-square above 0.98); a Fukuzono forecast of the failure time from the
  accelerating phase within about ten per cent of the observed velocity peak.
* **Does not reproduce:** the trend of the inter-event exponent with viscosity (paper:
  −2.508, −1.485, −1.183 for μ = 0.05, 0.01, 0; ours: {b[0]}, {b[1]}, {b[2]}, no monotone
  trend). Nor the Gauss → log-normal → power-law change of the kinetic-energy increments:
  here the increments have much the same heavy-tailed, roughly log-normal shape at every
  viscosity (no Gaussian fits at μ = 0.05), and the coefficients are not comparable with the
  paper's because the energy scales differ. Voight's law with a free exponent does not give a
  stable forecast on this run.
* **Why, as far as we can tell:** in this preset the viscous force is small beside friction.
  At μ = 0.05 and the highest mean speed, `μ v` is about {drag:.3f}, against a dynamic
  friction force of about {friction:.1f} per block ({ratio:.0f} times larger). The drag
  lowers the peak speed by {drop:.0f} % over 150 time units but does not change the
  character of the events. The paper's trend needs a regime where drag competes with the
  friction margin, and its parameters for that regime are not given. With the viscosity
  twenty times larger (table above) the drag does change the motion, but the inter-event
  exponent still does not follow the paper's trend. Its inter-event statistics seem to depend
  on parameters the paper does not report (zone size, friction spread, bond strength).
"""
