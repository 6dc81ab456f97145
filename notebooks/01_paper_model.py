# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 01 · The paper's block model
#
# Martelloni, Bagnoli and Massaro model a shallow landslide as a lattice of soil blocks on the plane of a slope. Each block is held by static friction plus cohesion; rain soaks into it, makes it heavier and weakens both; when the pull of gravity along the slope exceeds what holds it (the paper's Mohr-Coulomb-like threshold) the block starts to slide, with dynamic friction and a viscous drag, and pulls on its neighbours through bonds that act like springs and break when stretched too far. Nothing here needs a grid: this notebook runs the block model alone (`landlab_mdslide.md`), as the paper does, and makes the paper's measurements on it (`landlab_mdslide.analysis`).
#
# The equations as implemented, with the paper's typos corrected, are in `docs/model.md`; `docs/reproduction.md` repeats these experiments as ensembles of ten seeds with confidence intervals. Here one seed per case, to see what happens.

# %%
import os
QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from landlab_mdslide import analysis as an, plot
from landlab_mdslide.md import PAPER, BlockModel
STEPS = 3000 if QUICK else 12000
PAPER

# %% [markdown]
# `PAPER` is the preset: the paper's lattice (60 × 20 blocks on a 30° slope), its rain, its friction and cohesion, drawn per block from Gaussians, and the rest of its parameters. `PAPER.replace(viscosity=...)` changes one value and keeps the others.
#
# ## When does a block start to move?
#
# Rain adds water to a block at a constant rate until the threshold is crossed. For a mean block the paper gives that time in closed form (eq. int4, corrected): on the left, against slope, for four cohesions. Gentler slopes and stronger soils wait longer, and below the dry friction angle a block never moves however long it rains. On the right, the time each block of a run first moved: the blocks differ (their friction and cohesion are random), so the first to go are scattered, and motion spreads from them.

# %%
fig, axes = plt.subplots(1, 2, figsize=(12, 4))
plot.plot_trigger_time_vs_slope(PAPER.replace(friction_sd=0.0, cohesion_sd=0.0),
                                [0.0, 0.05, 0.1, 0.2], ax=axes[0])
runs = {}
for mu in (0.05, 0.01, 0.0):
    model = BlockModel.lattice(60, 20, PAPER.replace(viscosity=mu), seed=0)
    runs[mu] = (model, model.run(STEPS, record_every=10))
plot.plot_trigger_times(runs[0.01][1], ax=axes[1])
first = np.nanmin(runs[0.01][0].trigger_time) / PAPER.dt
print(f'first trigger at step {first:.0f}')

# %% [markdown]
# ## Static (red) and moving (green) blocks
#
# The same lattice without drag (μ = 0) a third of the way through the run and at its end. Moving blocks drag static ones along through their bonds, and a bond that stretches past its limit breaks: the lattice tears into a sliding mass and the blocks left behind, as a landslide separates from the ground around it.

# %%
ds = runs[0.0][1]
fig, axes = plt.subplots(2, 1, figsize=(11, 7))
plot.plot_blocks(ds, time_index=len(ds.time) // 3, ax=axes[0], size=4)
plot.plot_blocks(ds, time_index=-1, ax=axes[1], size=4)

# %% [markdown]
# ## Viscosity sets how the slide moves
#
# The paper's central result: with a strong viscous drag (μ = 0.05) the mean velocity of the moving blocks levels off, a slow landslide; with little or none it keeps growing, a fast one. The onset is the same in all three (nothing moves before the first trigger, so the drag cannot act on it); what follows is not.

# %%
fig, ax = plt.subplots(figsize=(9, 4))
for mu, (model, ds) in runs.items():
    plot.plot_mean_velocity(ds, ax=ax, label=f'mu = {mu}')
ax.legend()

# %% [markdown]
# ## Kinetic-energy increments and their fits
#
# The paper histograms the increments of the mean kinetic energy and fits its laws to them (Gaussian, lognormal, exponential, power law; MATLAB-style goodness of fit, `analysis.fit_distribution`). Increments need a record of every step, so this is a shorter run at μ = 0. A fit whose histogram does not determine its coefficients (a Gaussian peaked outside the data, for one) is flagged `degenerate`, and its coefficients are not results: the title says so.

# %%
model = BlockModel.lattice(60, 20, PAPER.replace(viscosity=0.0), seed=0)
every = model.run(STEPS // 2, record_every=1)
inc = np.abs(an.kinetic_energy_increments(every).values)
inc = inc[inc > 1e-6 * inc.max()]
fig, axes = plt.subplots(1, 2, figsize=(12, 4))
for ax, kind in zip(axes, ('lognormal', 'power_law')):
    fit = an.fit_distribution(inc, kind)
    plot.plot_distribution(fit, ax=ax)
    print(kind, {k: round(v, 3) for k, v in fit.goodness.items()},
          'degenerate: ' + fit.reason if fit.degenerate else 'sound')

# %% [markdown]
# ## Forecasting the failure from the velocity (Fukuzono)
#
# Before a slope fails its creep accelerates, and the inverse of the velocity falls towards zero roughly linearly (Fukuzono 1985; Voight 1989): extrapolating that line to zero forecasts the failure time, as monitoring does on real slopes. Here on the accelerating mean velocity of the run above.

# %%
speed = an.mean_moving_speed(every).values
t = every.time.values
window = (0.4 * t[-1], 0.9 * t[-1])
forecast = an.inverse_velocity_forecast(t, speed, alpha=2.0, window=window)
plot.plot_inverse_velocity(forecast, t, speed)
print(f'forecast failure time {forecast.t_failure:.1f} ± {forecast.t_failure_sd:.1f}')

# %% [markdown]
# ## What to try next
#
# - Another seed (`seed=1`): the first trigger moves, the behaviour with viscosity does not; `run_ensemble` runs many (notebook 04).
# - The bond rule (`bond_rule='cutoff'`) or a steeper slope (`slope_deg=35`).
# - The same physics on a Landlab grid, with soil water that drains: notebook 02.
