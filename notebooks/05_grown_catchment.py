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
# # 05 · A catchment grown with Landlab
#
# A 60 × 40 grid of 10 m cells, open on its lower edge only, is uplifted and eroded by `FastscapeEroder` and `LinearDiffuser` until ridges, hollows and channels form; `ExponentialWeatherer` and `DepthDependentDiffuser` then make its soil. On that terrain: a mapped source released as a debris flow, then a storm on the whole catchment. Nothing is read from files.

# %%
import os
QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook
# %matplotlib inline
import time
import matplotlib.pyplot as plt
import numpy as np
from scipy import ndimage
from landlab import RasterModelGrid
from landlab.components import (DepthDependentDiffuser, ExponentialWeatherer,
                                FastscapeEroder, FlowAccumulator, LinearDiffuser)
from landlab.plot import imshow_grid
from landlab_mdslide import MDShallowLandslider, terrain


def new_grid():
    grid = RasterModelGrid((60, 40), xy_spacing=10.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)  # right, top, left closed
    return grid


def grown():
    """A fresh grid carrying the grown surface and soil (set below)."""
    grid = new_grid()
    grid.add_field('topographic__elevation', Z0.copy(), at='node')
    grid.add_field('soil__depth', H0.copy(), at='node')
    return grid


# %% [markdown]
# ## Growing the terrain
# 300 steps of 1 kyr: uplift 1 mm/yr, stream power (K = 1e-4 /yr, m = 0.5, n = 1) and creep (D = 0.01 m²/yr) from a random surface; then 10 kyr of soil production (2e-4 m/yr at bare rock) and depth-dependent creep. It takes a few seconds, so CI grows the same terrain.

# %%
start = time.perf_counter()
rng = np.random.default_rng(7)
grid = new_grid()
z = grid.add_field('topographic__elevation', rng.random(grid.number_of_nodes), at='node')
flow = FlowAccumulator(grid, flow_director='D8', depression_finder='DepressionFinderAndRouter')
rivers = FastscapeEroder(grid, K_sp=1e-4, m_sp=0.5, n_sp=1.0)
creep = LinearDiffuser(grid, linear_diffusivity=0.01)
UPLIFT, DT = 1e-3, 1000.0  # m/yr, yr
for _ in range(300):
    z[grid.core_nodes] += UPLIFT * DT
    flow.run_one_step()
    rivers.run_one_step(DT)
    creep.run_one_step(DT)
h = grid.add_full('soil__depth', 0.3, at='node')
grid.add_field('bedrock__elevation', z - h, at='node')
weather = ExponentialWeatherer(grid, soil_production_maximum_rate=2e-4,
                               soil_production_decay_depth=0.5)
soil_creep = DepthDependentDiffuser(grid, soil_transport_velocity=0.01,
                                    soil_transport_decay_depth=0.5)
for _ in range(100):
    weather.run_one_step()
    soil_creep.run_one_step(100.0)
flow.run_one_step()  # drainage area of the final surface
print(f'grown in {time.perf_counter() - start:.1f} s')

# %%
Z0, H0 = z.copy(), h.copy()
AREA = grid.at_node['drainage_area'].copy()
CORE = np.zeros(grid.number_of_nodes, dtype=bool)
CORE[grid.core_nodes] = True
dzdx, dzdy = terrain.surface_gradient(grid.shape, grid.dx, grid.dy, Z0, terrain.valid_nodes(grid))
SLOPE = np.degrees(np.arctan(np.hypot(dzdx, dzdy)))
# landforms by D8 drainage area (m2; one cell is 100 m2)
LANDFORMS = {'nose / ridge': (0, 150), 'side slope': (150, 500), 'hollow': (500, 5000),
             'channel': (5000, np.inf)}
CELL = grid.dx * grid.dy


def landform(name):
    low, high = LANDFORMS[name]
    return CORE & (AREA > low) & (AREA <= high)


print(f'relief {np.ptp(Z0[CORE]):.0f} m; slope (degrees) median {np.median(SLOPE[CORE]):.0f}, '
      f'90th percentile {np.percentile(SLOPE[CORE], 90):.0f}, max {SLOPE[CORE].max():.0f}')
for name in LANDFORMS:
    m = landform(name)
    print(f'{name:13s} {m.sum():5d} nodes  slope {np.median(SLOPE[m]):4.1f} deg  '
          f'soil {np.median(H0[m]):.2f} m (median)')

# %%
fig, axes = plt.subplots(1, 4, figsize=(17, 5))
for ax, (values, label, cmap) in zip(axes, [
        (Z0, 'elevation [m]', 'terrain'), (SLOPE, 'slope [degrees]', 'magma'),
        (np.log10(np.maximum(AREA, CELL)), 'log10 drainage area [m2]', 'Blues'),
        (H0, 'soil depth [m]', 'YlOrBr')]):
    plt.sca(ax)
    imshow_grid(grid, values, plot_name=label, cmap=cmap, color_for_closed='k')

# %% [markdown]
# ## 1 · A mapped source in a hollow
# The source is the node scoring highest on A·tanβ among hollow nodes steeper than 30° in the upper half, away from the closed edges, and its eight neighbours: `mass__wasting_id = 1` there, `release='sources'`, 30 steps of 10 s, with the default Voellmy runout (μ = 0.1, ξ = 500 m/s²) and with the paper's Coulomb law. The path is the centroid of the displaced soil still on the grid after each step.

# %%
grid = grown()
x, y = grid.x_of_node, grid.y_of_node
away = CORE & (x >= 60) & (x <= x.max() - 60) & (y >= 250) & (y <= y.max() - 30)
candidates = np.flatnonzero(away & landform('hollow') & (SLOPE >= 30))
head = candidates[np.argmax((AREA * np.tan(np.radians(SLOPE)))[candidates])]
source = np.hypot(x - x[head], y - y[head]) <= 15  # the node and its 8 neighbours
print(f'source at ({x[head]:.0f}, {y[head]:.0f}) m: drainage area {AREA[head]:.0f} m2, '
      f'slope {SLOPE[head]:.0f} deg, {source.sum()} nodes, {(H0[source] * CELL).sum():.0f} m3')


def centroid(weights):
    return np.array([np.average(v, weights=weights) for v in (x, y, Z0)])


def nearest(px, py):
    return np.clip(np.round(py / grid.dy).astype(int), 0, grid.shape[0] - 1) * grid.shape[1] \
        + np.clip(np.round(px / grid.dx).astype(int), 0, grid.shape[1] - 1)


runs = {}
for rheology in ('voellmy', 'coulomb'):
    g = grown()
    g.add_zeros('mass__wasting_id', at='node', dtype=int)[source] = 1
    slider = MDShallowLandslider(g, release='sources', update_topography=True,
                                 rheology=rheology)
    path = [centroid(source)[:2]]
    for _ in range(30):
        slider.run_one_step(10.0)
        if g.at_node['landslide__cumulative_deposition'].any():
            path.append(centroid(g.at_node['landslide__cumulative_deposition'])[:2])
    path = np.array(path)
    ero = g.at_node['landslide__cumulative_erosion']
    dep = g.at_node['landslide__cumulative_deposition']
    start = centroid(ero)
    kept = dep.sum() * CELL > 0.5 * ero.sum() * CELL  # most of the soil stayed on the grid
    end = centroid(dep) if kept else np.append(path[-1], Z0[nearest(*path[-1])])
    H, L = start[2] - end[2], np.hypot(*(end[:2] - start[:2]))
    runs[rheology] = g, path, start, end
    print(f'{rheology}: {g.at_node["landslide__failed"].sum()} nodes failed; eroded '
          f'{ero.sum() * CELL:.0f} m3, deposited {dep.sum() * CELL:.0f} m3 on '
          f'{(dep > 0.01).sum()} nodes, exported {slider.exported_volume:.0f} m3; path '
          f'{np.hypot(*np.diff(path, axis=0).T).sum():.0f} m')
    print(f'    centre of mass of the {"deposit" if kept else "last soil on the grid"}: '
          f'H = {H:.0f} m over L = {L:.0f} m, H/L = {H / L:.2f}'
          + ('' if kept else ' (it left the grid: a bound, not the runout)'))
    if kept:
        under = dep > 0.01
        print(f'    deposit on slopes of {SLOPE[under].min():.0f}-{SLOPE[under].max():.0f} deg, '
              f'drainage areas {AREA[under].min():.0f}-{AREA[under].max():.0f} m2')

# %%
fig, axes = plt.subplots(1, 3, figsize=(17, 6), gridspec_kw={'width_ratios': [1, 1, 1.3]})
for ax, (rheology, (g, path, start, end)) in zip(axes, runs.items()):
    plt.sca(ax)
    change = (g.at_node['landslide__cumulative_deposition']
              - g.at_node['landslide__cumulative_erosion'])
    limit = max(np.abs(change).max(), 1e-3)
    imshow_grid(g, change, plot_name=f'{rheology}: deposition - erosion [m]', cmap='RdBu',
                vmin=-limit, vmax=limit, color_for_closed='k')
    ax.plot(path[:, 0], path[:, 1], 'k.-', lw=1)
    along = np.concatenate([[0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])
    dense = np.linspace(0, along[-1], 200)
    px, py = np.interp(dense, along, path[:, 0]), np.interp(dense, along, path[:, 1])
    ground = ndimage.map_coordinates(Z0.reshape(grid.shape), [py / grid.dy, px / grid.dx],
                                     order=1)
    axes[2].plot(dense, ground, label=f'{rheology}: ground along the path')
    ratio = (start[2] - end[2]) / np.hypot(*(end[:2] - start[:2]))
    axes[2].plot([0, dense[-1]], [start[2], end[2]], ':', color=axes[2].lines[-1].get_color(),
                 label=f'{rheology}: H/L = {ratio:.2f}')
axes[2].set_xlabel('distance along the path [m]')
axes[2].set_ylabel('elevation before [m]')
axes[2].legend();

# %% [markdown]
# ## 2 · A storm on the whole catchment
# A fresh copy of the grown terrain, 30 mm/h of rain in hourly steps (8 h; 4 h in CI), blocks released where the factor of safety falls below `seed_fs` (`release='unstable'`), default soil strength (φ = 32°, c = 2 kPa) and default soil water (`hydrology='topmodel'`, K_s = 1e-5 m/s, porosity 0.4, dry at the start). With `hydrology='topmodel'` the soil's water of the end of a step holds through the step, so trigger times are resolved to the step (here the hour).

# %%
grid = grown()
grid.add_full('rainfall__flux', 30.0, at='node')  # mm/h
slider = MDShallowLandslider(grid, release='unstable', update_topography=True)
fs_before = grid.at_node['landslide__factor_of_safety'].copy()
HOURS = 4 if QUICK else 8
start = time.perf_counter()
for hour in range(1, HOURS + 1):
    slider.run_one_step(3600.0)
    print(f'{hour} h: {grid.at_node["landslide__failed"].sum():4d} nodes failed, '
          f'{slider.n_blocks:4d} blocks in active patches, '
          f'exported {slider.exported_volume:6.0f} m3')
failed = grid.at_node['landslide__failed'].copy()
trigger_h = grid.at_node['landslide__trigger_time'] / 3600.0
ero = grid.at_node['landslide__cumulative_erosion']
dep = grid.at_node['landslide__cumulative_deposition']
seed_fs = slider.options.seed_fs
print(f'{time.perf_counter() - start:.0f} s; dry FS < seed_fs = {seed_fs:g} on '
      f'{(fs_before[CORE] < seed_fs).sum()} of {CORE.sum()} core nodes; '
      f'eroded {ero.sum() * CELL:.0f} m3, exported {slider.exported_volume:.0f} m3')

# %%
fig, axes = plt.subplots(1, 4, figsize=(17, 5))
change = dep - ero
limit = np.abs(change).max()
for ax, (values, label, kw) in zip(axes, [
        (np.minimum(fs_before, 3), 'FS before the storm (max 3)', {'cmap': 'viridis'}),
        (np.ma.masked_invalid(trigger_h), 'trigger time [h] (grey: none)',
         {'cmap': 'plasma', 'color_for_closed': '0.8'}),
        (failed.astype(float), 'failed', {'cmap': 'Greys'}),
        (change, 'deposition - erosion [m]', {'cmap': 'RdBu', 'vmin': -limit, 'vmax': limit})]):
    plt.sca(ax)
    imshow_grid(grid, values, plot_name=label, **{'color_for_closed': 'k', **kw})

# %% [markdown]
# ### Where failures start: hollows or noses?
# On the intact terrain (a copy with no blocks: `release='sources'` and no source) the same rain gives the factor of safety each hour. Nodes where it falls below 1 are where failures can start. Failed nodes also include soil dragged or pushed by the moving blocks. A second intact copy starts the same storm after a wet season, in the TOPMODEL steady state of 2 mm/day of recharge (`antecedent_recharge_mm_per_day=2`).

# %%
intact = grown()
intact.add_full('rainfall__flux', 30.0, at='node')
probe = MDShallowLandslider(intact, release='sources')  # no mass__wasting_id: never releases
below_1_h = np.full(grid.number_of_nodes, np.nan)  # hour by whose end intact FS < 1
for hour in range(1, HOURS + 1):
    probe.run_one_step(3600.0)
    newly = np.isnan(below_1_h) & (intact.at_node['landslide__factor_of_safety'] < 1) & CORE
    below_1_h[newly] = hour
can_start = np.isfinite(below_1_h)
first = np.nanargmin(trigger_h)
print(f'first block moved in hour {int(trigger_h[first]) + 1}: drainage area '
      f'{AREA[first]:.0f} m2, slope {SLOPE[first]:.0f} deg, soil {H0[first]:.2f} m, '
      f'dry FS {fs_before[first]:.2f}')
print(f'{can_start.sum()} nodes with intact FS < 1 by {HOURS} h; {failed.sum()} failed, '
      f'{(failed & ~can_start).sum()} of them with intact FS >= 1 throughout')
# the same storm after a wet season: the soil starts in the steady state of 2 mm/day
wet = grown()
wet.add_full('rainfall__flux', 30.0, at='node')
wet_probe = MDShallowLandslider(wet, release='sources', antecedent_recharge_mm_per_day=2.0)
wetness_wet_start = wet.at_node['soil__relative_wetness'].copy()
can_start_wet = np.zeros(grid.number_of_nodes, dtype=bool)
for hour in range(1, HOURS + 1):
    wet_probe.run_one_step(3600.0)
    can_start_wet |= (wet.at_node['landslide__factor_of_safety'] < 1) & CORE
wetness_dry_start = intact.at_node['soil__relative_wetness']
print(f'{"":13s} {"":>6s} {"dry start":>31s}   {"after a wet season":>18s}')
print(f'{"landform":13s} {"nodes":>6s} {"FS<1":>6s} {"failed":>7s} '
      f'{"wetness":>8s} {"slope, soil of FS<1":>22s} {"FS<1":>6s} {"wetness":>8s}')
share = {}
for name in LANDFORMS:
    m = landform(name)
    share[name] = [(v & m).sum() / max(v.sum(), 1) for v in (CORE, can_start, failed)]
    med = (f'{np.median(SLOPE[can_start & m]):4.1f} deg {np.median(H0[can_start & m]):5.2f} m'
           if (can_start & m).any() else '')
    print(f'{name:13s} {m.sum():6d} {(can_start & m).sum():6d} '
          f'{100 * (failed & m).sum() / m.sum():6.1f}% {wetness_dry_start[m].mean():8.2f} '
          f'{med:>22s} {(can_start_wet & m).sum():6d} {wet.at_node["soil__relative_wetness"][m].mean():8.2f}')
print('wetness: mean relative wetness (water table / soil depth) at the end of the storm')
fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
axes[0].scatter(AREA[CORE], SLOPE[CORE], s=4, c='0.75', label='core nodes')
axes[0].scatter(AREA[failed], SLOPE[failed], s=6, c='tab:red', label='failed')
axes[0].scatter(AREA[can_start], SLOPE[can_start], s=30, c='k', marker='x',
                label='intact FS < 1')
axes[0].set_xscale('log')
axes[0].set_xlabel('drainage area [m2]')
axes[0].set_ylabel('slope [degrees]')
axes[0].legend()
positions = np.arange(len(LANDFORMS))
for i, label in enumerate(('share of the core nodes', 'share of the intact FS < 1 nodes',
                           'share of the failed nodes')):
    axes[1].bar(positions + (i - 1) * 0.27, [v[i] for v in share.values()], 0.27, label=label)
axes[1].set_xticks(positions, list(LANDFORMS))
axes[1].set_ylabel('fraction')
axes[1].set_ylim(0, 1.15)
axes[1].legend(ncol=1, fontsize=8);

# %% [markdown]
# ## What this shows / limits
# - Landlab grows in seconds a small catchment with ridges, hollows and channels, slopes of 25° (median) up to 38°, thin soil on noses and thick soil in hollows and channels.
# - The mapped source: with the Voellmy law the debris runs down the hollow into the main channel and stops where the channel flattens, at a junction (Voellmy's μ = 0.1 is a runout angle of 5.7°); with the Coulomb law it stops on the hillslope within a few cells, at an H/L near its wet dynamic friction (0.85 × 0.8 × tan 32° = 0.42).
# - The storm from dry soil: the intact factor of safety falls below 1 only where steep slopes (above about 30°) carry enough soil: mostly side slopes and a few of the steepest hollows, never noses or channels. From a dry start the hollows are *less* prone per node than the side slopes, although the water converges there. In 8 hours little water flows in from upslope (Darcy flow at K_s sin θ / n, about 4 cm per hour), and thick hollow soil takes longest to drain its rain down to a water table (n z / K_s: 17 h for 1.55 m of soil, 8 h for 0.76 m). So at the end of the storm the hollows have the lowest water table of the hillslopes.
# - After a wet season (the steady state of 2 mm/day of recharge) the hollows start with a water table as high as the side slopes' (the table above), and a similar share of each, more than a third, falls below FS 1 in the same storm: 2 mm/day brings most of the hillslope near saturation, so the converging water no longer sets the hollows apart. A drier wet season does (`mdslide run` starts from 0.15 mm/day, and its first landslide is in a hollow's axis).
# - About half of the failed nodes never reached FS < 1 themselves: a patch (its nodes below `seed_fs` plus a halo) moves as a whole once a block gives, and its runout pushes static soil below it.
# - Limits: one random surface, D8 drainage for the landforms (MFD for the soil water), 10 m cells with one block each, uniform rain and soil strength, landforms by drainage-area thresholds only; soil that leaves through the open edge is only counted (`exported_volume`).
