"""The reproduction report's Markdown: its tables, its verdicts and its template."""

from __future__ import annotations

import pathlib

import numpy as np

from .. import analysis as an
from .experiment import (
    BOND_RULES,
    KE_DEFINITIONS,
    KE_NOISE_FLOOR,
    PAPER_KE_LAW,
    PAPER_TABLE1,
    PAPER_TABLE2,
    READINGS,
    VISCOSITIES,
    WINDOW_STEPS,
    WINDOWS,
)

#: The report's figures (files in its figure folder, drawn by ``figures.draw_figures``).
FIGURES = (
    "mean_velocity.png",
    "ke_increments.png",
    "inter_event_times.png",
    "exponent_vs_viscosity.png",
    "fukuzono.png",
    "blocks_and_layers.png",
    "trigger_time_vs_slope.png",
)


def _ci(entry, key, fmt="{:.3g}"):
    """``mean [low, high]`` of an aggregated number; ``—`` if there is none.

    ``(n = k)`` follows when fewer members than the ensemble's give the number (a fit that
    did not converge on the others, or was degenerate).
    """
    e = entry.get(key)
    if not e or not np.isfinite(e["mean"]):
        return "—"
    few = "" if e["n"] >= entry["n_members"] - entry["no_trigger"] else f" (n = {e['n']})"
    if not np.isfinite(e["low"]):
        return fmt.format(e["mean"]) + few
    return f"{fmt.format(e['mean'])} [{fmt.format(e['low'])}, {fmt.format(e['high'])}]{few}"


def _range(entry, key, fmt="{:.0f}"):
    e = entry.get(key)
    if not e or not np.isfinite(e["min"]):
        return "—"
    return f"{fmt.format(e['min'])}–{fmt.format(e['max'])}"


def _count(entry, key):
    return int(sum(v == 1.0 for v in entry[key]["values"]))


def _fitted(entry, definition, kind="gaussian"):
    """How many members had enough samples for a ``kind`` fit of the ``definition`` KE."""
    return int(entry[f"ke_{definition}_{kind}_degenerate"]["n"])


def _case(table, reading="force", rule="rest", mu=0.0, window=WINDOW_STEPS):
    return table[f"{reading}/{rule}/{mu:g}/{window}"]


def _trend(table, key, reading="force", rule="rest", window=WINDOW_STEPS):
    """Tell whether the ensemble means of ``key`` rise with falling viscosity.

    As the paper's inter-event exponents do; and whether the 95 % intervals of neighbours
    are apart.
    """
    cases = [_case(table, reading, rule, mu, window)[key] for mu in VISCOSITIES]
    means = [c["mean"] for c in cases]
    rising = all(a < b for a, b in zip(means, means[1:], strict=False))
    apart = all(
        a["high"] < b["low"] or b["high"] < a["low"]
        for a, b in zip(cases, cases[1:], strict=False)
    )
    return rising, apart, means


def _report_tables(table):
    lines = {}
    rows = []
    for mu in VISCOSITIES:
        c = _case(table, mu=mu)
        rows.append(
            f"| {mu:g} | {_ci(c, 'first_trigger_step', '{:.0f}')} ({_range(c, 'first_trigger_step')}) "
            f"| {_ci(c, 'blocks_moved', '{:.0f}')} ({_range(c, 'blocks_moved')}) "
            f"| {_ci(c, 'onsets', '{:.0f}')} "
            f"| {_ci(c, 'broken_bonds', '{:.1f}')} ({_range(c, 'broken_bonds')}; "
            f"{sum(v == 0 for v in c['broken_bonds']['values'])} of {c['n_members']} none) "
            f"| {_ci(c, 'max_mean_speed', '{:.3f}')} | {_ci(c, 't_star', '{:.2f}')} "
            f"| {_ci(c, 'com_shift', '{:.3f}')} |"
        )
    lines["summary"] = "\n".join(rows)
    rows = []
    for reading in READINGS:
        for mu in VISCOSITIES:
            c = _case(table, reading=reading, mu=mu)
            rows.append(
                f"| {reading} | {mu:g} | {PAPER_TABLE2[mu]['b']:.4g} | {_ci(c, 'b_hist')} "
                f"| {_ci(c, 'r2_hist', '{:.3f}')} | {_ci(c, 'n_bins', '{:.0f}')} "
                f"| {_ci(c, 'r2_exp_hist', '{:.3f}')} "
                f"| {_count(c, 'exp_beats_power')} of {c['n_members'] - c['no_trigger']} "
                f"| {_ci(c, 'b_mle')} | {_ci(c, 'xmin_mle', '{:.1f}')} |"
            )
    lines["table2"] = "\n".join(rows)
    rows = []
    for mu in VISCOSITIES:
        cells = [_ci(_case(table, mu=mu, window=w), "b_hist") for w in WINDOWS]
        rows.append(f"| {mu:g} | {PAPER_TABLE2[mu]['b']:.4g} | " + " | ".join(cells) + " |")
    lines["windows"] = "\n".join(rows)
    rows = []
    for definition in KE_DEFINITIONS:
        for reading in READINGS:
            for mu in VISCOSITIES:
                if reading == "per_step" and mu == 0.0:
                    continue  # the same runs as "force"
                c = _case(table, reading=reading, mu=mu)
                best = c["ke_best"][definition]
                r2 = " | ".join(
                    _ci(c, f"ke_{definition}_{k}_r2", "{:.3f}") for k in an.distributions.KINDS
                )
                wins = ", ".join(f"{k} {n}" for k, n in best.items() if n)
                rows.append(
                    f"| {definition} | {reading} | {mu:g} | {PAPER_KE_LAW[mu]} | {r2} "
                    f"| {wins or '—'} |"
                )
    lines["table1"] = "\n".join(rows)
    rows = []
    for definition in KE_DEFINITIONS:
        c = _case(table, mu=0.05)
        cells = [
            f"{PAPER_TABLE1['gaussian'][k]:.4g} / {_ci(c, f'ke_{definition}_gaussian_{k}')}"
            for k in ("a1", "b1", "c1")
        ]
        degenerate = (
            f"{_count(c, f'ke_{definition}_gaussian_degenerate')} of {_fitted(c, definition)}"
        )
        rows.append(f"| {definition} | " + " | ".join(cells) + f" | {degenerate} |")
    lines["gauss"] = "\n".join(rows)
    rows = []
    for rule in BOND_RULES:
        for mu in VISCOSITIES:
            c = _case(table, rule=rule, mu=mu)
            rows.append(
                f"| {rule} | {mu:g} | {_ci(c, 'broken_bonds', '{:.1f}')} "
                f"| {_ci(c, 'blocks_moved', '{:.0f}')} | {_ci(c, 'max_mean_speed', '{:.3f}')} "
                f"| {_ci(c, 'b_hist')} |"
            )
    lines["bonds"] = "\n".join(rows)
    return lines


def render_report(numbers, out, report):
    """Write the report's Markdown from the numbers :func:`reproduce` saved.

    ``numbers`` is the content of ``numbers.json``; ``out`` the figure folder and ``report``
    the report's path (the figures are linked relative to it). The committed report is this
    function of the committed numbers (``tests/test_reproduction.py``).
    """
    from types import SimpleNamespace

    f = numbers["fukuzono"]
    forecast = SimpleNamespace(alpha=f["alpha"], t_failure=f["t_failure"])
    linear = SimpleNamespace(t_failure=f["t_failure_linear"])
    extra = {"fukuzono": (f["t_obs"], tuple(f["window"]), forecast, linear)}
    out, report = pathlib.Path(out), pathlib.Path(report)
    return _report_text(
        numbers["cases"], tuple(numbers["seeds"]), out, report, numbers["drag"], extra
    )


def _say(rising, apart):
    if rising and apart:
        return "holds: the means follow it and neighbouring 95 % intervals are apart"
    if rising:
        return "the means follow it, but the 95 % intervals overlap: not resolved"
    if apart:
        return "does not hold: the means do not follow it and the intervals are apart"
    return "not shown: the means do not follow it, but the 95 % intervals overlap"


def _verdicts(table):
    """Make the report's closing list, each line from the numbers."""
    n = _case(table, mu=0.0)["n_members"]
    lines = [
        _first_trigger_verdict(table),
        _fracture_verdict(table, n),
        _acceleration_verdict(table),
        _exponent_verdict(table),
        _power_law_verdict(table, n),
    ]
    lines += [_ke_law_verdict(table, definition) for definition in KE_DEFINITIONS]
    return "\n".join(lines)


def _first_trigger_verdict(table):
    first = [_case(table, mu=mu)["first_trigger_step"] for mu in VISCOSITIES]
    low, high = min(c["min"] for c in first), max(c["max"] for c in first)
    return (
        f"* **First triggers between 80 and 180 steps** (paper): ours from {low:.0f} to "
        f"{high:.0f} over every seed: {'holds' if 80 <= low and high <= 180 else 'does not hold'}."
    )


def _fracture_verdict(table, n):
    cracked = {
        rule: [
            sum(v > 0 for v in _case(table, rule=rule, mu=mu)["broken_bonds"]["values"])
            for mu in VISCOSITIES
        ]
        for rule in BOND_RULES
    }
    return (
        "* **Fractures at every viscosity** (paper, one run each): bonds break in "
        f"{', '.join(map(str, cracked['rest']))} of {n} seeds at μ = 0.05, 0.01, 0 with bonds "
        f"by rest length, and in {', '.join(map(str, cracked['cutoff']))} of {n} under the "
        "paper's literal single cutoff (diagonals leave at any stretch): "
        + (
            "holds under both rules"
            if min(cracked["rest"]) == n
            else "holds for every seed only under the literal rule"
            if min(cracked["cutoff"]) == n
            else "not for every seed"
        )
        + "."
    )


def _acceleration_verdict(table):
    rising, apart, means = _trend(table, "max_mean_speed")
    return (
        "* **The final acceleration grows as the viscosity falls** (paper's mean-velocity "
        f"figures): peak mean speeds {', '.join(f'{m:.3f}' for m in means)} for μ = 0.05, "
        f"0.01, 0: {_say(rising, apart)}."
    )


def _exponent_verdict(table):
    said = []
    for reading in READINGS:
        rising, apart, means = _trend(table, "b_hist", reading=reading)
        cases = [_case(table, reading=reading, mu=mu)["b_hist"] for mu in VISCOSITIES]
        inside = [
            f"{mu:g}"
            for mu, c in zip(VISCOSITIES, cases, strict=True)
            if c["low"] <= PAPER_TABLE2[mu]["b"] <= c["high"]
        ]
        said.append(
            f"read {reading.replace('_', ' ')}, ours are "
            + ", ".join(f"{c['mean']:.2f} [{c['low']:.2f}, {c['high']:.2f}]" for c in cases)
            + f": {_say(rising, apart)}; the paper's value lies inside our interval at "
            + (f"μ = {', '.join(inside)}" if inside else "no viscosity")
        )
    return (
        "* **The inter-event exponent steepens with viscosity** (paper: −2.508, −1.485, "
        "−1.183 for μ = 0.05, 0.01, 0). With the viscosity " + "; with it ".join(said) + "."
    )


def _power_law_verdict(table, n):
    better = sum(_count(_case(table, mu=mu), "exp_beats_power") for mu in VISCOSITIES)
    r2 = ", ".join(f"{_case(table, mu=mu)['r2_hist']['mean']:.2f}" for mu in VISCOSITIES)
    return (
        "* **Inter-event times follow a power law** (paper, R² 0.98–0.998 on its unit bins): "
        f"on unit bins a power law fits ours with R² "
        f"{r2}, "
        f"but a geometric law (exponential on unit bins) fits better in {better} of "
        f"{len(VISCOSITIES) * n} members"
        + (
            ": the gaps are closer to geometric than to a power law (the maximum-likelihood "
            "exponent above its estimated cut-off, Table 2, says the same: the tail is "
            "steeper than the histogram's slope)."
            if 2 * better > len(VISCOSITIES) * n
            else ": the power law holds against the geometric law."
        )
    )


def _ke_law_verdict(table, definition):
    said = []
    for reading in READINGS:
        best = [_case(table, reading=reading, mu=mu)["ke_best"][definition] for mu in VISCOSITIES]
        top = ["/".join(k for k, n in b.items() if n == max(b.values())) for b in best]
        follows = all(t == PAPER_KE_LAW[mu] for t, mu in zip(top, VISCOSITIES, strict=True))
        said.append(
            f"viscosity read {reading.replace('_', ' ')}: {', '.join(top)}, "
            f"{'holds' if follows else 'does not hold'}"
        )
    return (
        f"* **Gauss → log-normal → power law of the KE increments** ({definition} "
        "definition): the law that fits most seeds best (a/b: a tie) at μ = 0.05, 0.01, 0, "
        "with the "
        f"{'; with the '.join(said)}."
    )


def _report_text(table, seeds, out, report, drag, extra):
    rel = lambda p: p.relative_to(report.parent) if p.is_relative_to(report.parent) else p  # noqa: E731
    fig = {n: rel(out / n) for n in FIGURES}
    t_obs, window, forecast, linear = extra["fukuzono"]
    if forecast.alpha < 1.01:
        voight = (
            "Voight's law with α free runs to its bound α → 1 (exponential rather than "
            "finite-time acceleration) and gives no meaningful failure time"
        )
    elif forecast.alpha > 9.99:
        voight = (
            f"Voight's law with α free runs to its upper bound α = 10 (t_f = "
            f"{forecast.t_failure:.1f}, {100 * (forecast.t_failure / t_obs - 1):+.1f} % from "
            "the observed peak): the fit has no interior optimum, so the forecast is not a "
            "measurement"
        )
    else:
        voight = (
            f"Voight's law with α free forecasts t_f = {forecast.t_failure:.1f} with "
            f"α = {forecast.alpha:.2f} ({100 * (forecast.t_failure / t_obs - 1):+.1f} % "
            "from the observed peak)"
        )
    lines = _report_tables(table)
    return REPORT.format(
        n=len(seeds),
        seeds=f"{seeds[0]}–{seeds[-1]}" if len(seeds) > 1 else seeds[0],
        window=WINDOW_STEPS,
        windows=", ".join(map(str, WINDOWS)),
        fig=fig,
        summary=lines["summary"],
        table2=lines["table2"],
        windows_table=lines["windows"],
        window_head=" | ".join(f"{w} steps" for w in WINDOWS),
        window_rule="|---" * (len(WINDOWS) + 2) + "|",
        table1=lines["table1"],
        gauss=lines["gauss"],
        bonds=lines["bonds"],
        verdicts=_verdicts(table),
        t_obs=t_obs,
        w0=window[0],
        w1=window[1],
        voight=voight,
        tf_lin=linear.t_failure,
        err_lin=100 * (linear.t_failure / t_obs - 1),
        drag=drag["drag"],
        margin=drag["margin"],
        friction=drag["friction"],
        drag_margin=100 * drag["drag"] / drag["margin"],
        drag_friction=100 * drag["drag"] / drag["friction"],
        drag_verdict=(
            "Drag that large changes how a slide accelerates: it is not negligible."
            if drag["drag"] > 0.1 * drag["margin"]
            else "Even against the margin the drag is small: the viscosity hardly changes "
            "how the slide accelerates in this preset."
        ),
        floor=KE_NOISE_FLOOR,
    )


REPORT = """# Reproduction of the paper's experiments

Generated by `mdslide reproduce --out docs/reproduction`: the paper preset (`docs/model.md`) on
a 60 × 20 lattice, `dt = 0.01`, recorded every step, at the paper's three viscosities, each an
ensemble of {n} seeds ({seeds}) run through `run_ensemble` (on Dask with `--scheduler` or
`--workers`; same numbers). Every number below is the ensemble mean with its 95 % confidence
interval (Student t over the seeds, clipped to the range the quantity can take) in brackets;
ranges over the seeds in parentheses; `(n = k)` where only k seeds give the number (a fit
that did not converge on the others; for coefficients, also one that was degenerate: least
squares ended on coefficients the histogram does not determine, such as a Gaussian peaked
far outside the data with an amplitude of 10¹⁹, which `analysis.fit_distribution` flags and
this report leaves out; its R-square, what the law's best approach to the histogram achieves,
is kept). All
numbers are also in `numbers.json` beside the figures. The paper does not list all of its
parameters and reports single runs, so this checks its *qualitative* claims with our preset;
its values stand beside ours for reference.

**The window.** Statistics are taken over the {window} steps after each member's first
trigger, the paper's time scale (its runs last about 10³ steps after the first trigger).
Over longer windows continuous rain keeps loading the blocks (after 15,000 steps they carry
8.5 times their dry mass in water) and the statistics drift: see the window table.

## What happens (viscosity as a force coefficient, bonds by rest length)

| viscosity | first trigger (step) | blocks moved | onsets | broken bonds | max mean speed | T* (ε = 0.01) | COM shift |
|---|---|---|---|---|---|---|---|
{summary}

![mean velocity]({fig[mean_velocity.png]})

Mean speed of the moving blocks after the first trigger, five seeds per viscosity.

![blocks and layers]({fig[blocks_and_layers.png]})

Above: the lattice at μ = 0, seed 0, after 3,000 steps (static red, moving green). Below:
relative mean displacement between layers 1–2 (upslope edge) and 30–31 (centre), as in the
paper's figure 21: a jump marks a fracture between the two layers.

![triggering time against slope]({fig[trigger_time_vs_slope.png]})

Analytic triggering time of a mean block (eq. int4, corrected) against slope for four
cohesions, the paper's figure 3a.

## Table 2: inter-event times

Samples: the steps between successive steps at which at least one block starts to move
(re-triggers of blocks that had stopped count as onsets, as in the paper's "new events").
They are whole numbers of steps, so the histogram has **unit-width bins**, which the paper's
own tables imply (SSE / RMSE² of its Table 2 gives 10, 15 and 19 degrees of freedom: 12, 17
and 21 bins for a two-parameter law, what unit bins over its gaps give); logarithmic bins
narrower than one step would divide by their width and steepen the exponent by about one.
`b` is the exponent of `a x^b` fitted to that histogram with the paper's MATLAB-style
goodness of fit; `b (MLE)` is the discrete maximum-likelihood exponent with its estimated
lower cut-off `x_min` (Clauset, Shalizi & Newman 2009), the estimator that does not depend
on bins. Whole-number gaps have a rival law, the geometric (an exponential on unit bins):
its R-square stands beside, with the number of seeds it fits better. The viscosity is read
two ways: as the coefficient of `F = −μ v` (`force`), or per
step, `F = −(μ/Δt) v` (`per_step`: the paper writes its update per step).

| reading | viscosity | paper b | b (unit bins) | R-square | bins | R² exponential | exponential fits better | b (MLE) | x_min |
|---|---|---|---|---|---|---|---|---|---|
{table2}

![exponent against viscosity]({fig[exponent_vs_viscosity.png]})

![inter-event times]({fig[inter_event_times.png]})

How the exponent (unit bins) moves with the window (steps after the first trigger):

| viscosity | paper | {window_head} |
{window_rule}
{windows_table}

## Table 1: kinetic-energy increments

The increments of the kinetic energy are defined three ways (`analysis.kinetic_energy_increments`):
`absolute`, the size of the change of the mean kinetic energy per block between steps (the
earlier definition: its histogram always peaks at zero, so a Gaussian peaked away from zero,
like the paper's at μ = 0.05, cannot be fitted by construction); `signed`, the change itself;
`event`, the kinetic energy gained from each onset to the end of its rise. Changes below
{floor:g} times the largest are round-off, not events. For each definition and viscosity: the
law the paper fits, the R-square of each law (mean [95 % interval]), and how many seeds each
law fits best.

| definition | reading | viscosity | paper's law | R² gaussian | R² lognormal | R² exponential | R² power law | best law (seeds) |
|---|---|---|---|---|---|---|---|---|
{table1}

Gaussian coefficients at μ = 0.05, paper / ours (`a1 exp(−(x − b1)²/c1)`, eq. int6; our energies are
in the preset's units, so only the shapes compare):

| definition | a1 | b1 | c1 | degenerate fits (left out) |
|---|---|---|---|---|
{gauss}

![KE increments]({fig[ke_increments.png]})

Above: the increments of all seeds pooled, one row per definition, each fitted with the law
the paper fits at that viscosity ("no fit": the fit does not converge on that sample).

## The bond rule

`bond_rule="rest"` (default) breaks a bond stretched past `rest × r_c / R`, the strain the
cutoff allows an axial pair; `"cutoff"` is the paper's literal single cutoff, under which a
diagonal bond leaves at any stretch.

| bond rule | viscosity | broken bonds | blocks moved | max mean speed | b (unit bins) |
|---|---|---|---|---|---|
{bonds}

## Fukuzono / Voight forecast (μ = 0, seed 0)

The observed failure is taken as the peak of the smoothed (101-step running mean) speed of
the moving blocks, at t = {t_obs:.1f}. Over the window [{w0:.1f}, {w1:.1f}] (from 40 % to
85 % of the way from the first trigger to that peak): {voight}. Fukuzono's linear rule
(α = 2) on the same window gives t_f = {tf_lin:.1f} ({err_lin:+.1f} % from the observed
peak).

![Fukuzono]({fig[fukuzono.png]})

## Drag against the force that drives the slide

At μ = 0.05 (seed 0) and the highest mean speed in the window, the drag `μ v` is {drag:.4f} per block. The
whole dynamic friction is {friction:.3f} ({drag_friction:.2g} % of it in drag), but the right
comparison is the net force on a sliding block, gravity less dynamic friction,
`m* g |sin α − μ_d(w) cos α|` = {margin:.4f}, with the block's water `w` of the rain at that
step: the drag is {drag_margin:.0f} % of it. {drag_verdict}

## What holds and what does not

{verdicts}

Every statement above is made by `mdslide reproduce` from the numbers of this run: with
other seeds or windows it changes with them.
"""
