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
# # 02 · A storm on a hillslope
#
# `MDShallowLandslider` on the package's built-in hillslope, `landlab_mdslide.synthetic.hillslope_hollow`: 40 × 24 nodes of 10 m, 32° above a slope break and 12° below it, with a convergent hollow down the middle whose soil thickens from 0.5 m on the flanks to 2 m in its axis. The lower edge is open (soil and water leave there), the other edges are closed.
#
# Rain comes from Landlab's `PrecipitationDistribution` (storms and dry spells: durations in hours, intensities in mm/h) and enters the soil through `SoilInfiltrationGreenAmpt`. When the grid has `soil_water_infiltration__depth` (cumulative infiltration, m), the landslider reads its increments instead of the rain.
#
# **What the landslider does with that water** (the default `hydrology="topmodel"`): the infiltrated water drains down to a perched water table, with time constant `n z / K_s` (porosity, soil depth, saturated conductivity), and the water table flows downslope along the flow routing. The factor of safety (FS) falls with the pore pressure of the water table and with the friction that wet soil loses. Where FS drops below `seed_fs` (default 1: the nodes that fail by themselves), blocks are seeded, with a halo of stable cells around them, and they slide when their own force balance fails. At the end the same hillslope goes through Landlab's `LandslideProbability`; notebook 06 compares the two in detail.

# %%
import os
QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from landlab.components import (FlowAccumulator, LandslideProbability,
                                PrecipitationDistribution, SoilInfiltrationGreenAmpt)
from landlab.plot import imshow_grid
from landlab_mdslide import MDShallowLandslider, terrain
from landlab_mdslide.synthetic import hillslope_hollow

grid = hillslope_hollow()
grid.add_full('surface_water__depth', 1e-8, at='node')            # m of ponded water
grid.add_full('soil_water_infiltration__depth', 1e-6, at='node')  # m, cumulative
K_S = 2e-5  # saturated hydraulic conductivity (m/s): the same soil for both components
infiltrate = SoilInfiltrationGreenAmpt(grid, hydraulic_conductivity=K_S)
slider = MDShallowLandslider(grid, update_topography=True, conductivity_m_per_s=K_S)
# storms of 6 h and 60 mm on average, dry spells of 12 h on average, for 48 h
storms = PrecipitationDistribution(grid, mean_storm_duration=6.0,
    mean_interstorm_duration=12.0, mean_storm_depth=60.0, total_t=48.0, random_seed=9)
AXIS = grid.number_of_node_columns // 2 + 30 * grid.number_of_node_columns  # hollow axis, 300 m up
print(f'hollow axis node {AXIS}: soil {grid.at_node["soil__depth"][AXIS]:.1f} m, '
      f'dry FS {grid.at_node["landslide__factor_of_safety"][AXIS]:.2f}')

# %% [markdown]
# ## Run: each storm and dry spell, in one-hour steps
# Each hour the storm's rain (mm/h × 1 h, in m) is added to the ponded water, Green-Ampt infiltrates what it can, and the landslider takes a step of 3600 s. The landslider's time unit is the second, whatever the other components use.

# %%
snapshots = []
hours = 0
for duration_h, intensity in storms.yield_storm_interstorm_duration_intensity():
    for _ in range(max(1, int(round(duration_h)))):
        grid.at_node['surface_water__depth'][:] += intensity * 1e-3  # mm/h over one hour, in m
        with np.errstate(divide='ignore', invalid='ignore'):
            infiltrate.run_one_step(3600.0)
        slider.run_one_step(3600.0)
        hours += 1
        snapshots.append((hours, intensity,
                          grid.at_node['landslide__factor_of_safety'][AXIS],
                          grid.at_node['soil__relative_wetness'][AXIS]))
failed = grid.at_node['landslide__failed']
moved = grid.at_node['landslide__cumulative_erosion'].sum() * grid.dx * grid.dy
water = slider.water_balance
print(f'{hours} h: {failed.sum()} nodes failed, {moved:.0f} m3 of soil moved, '
      f'{slider.exported_volume:.0f} m3 left through the open edge')
print('soil water (m3): ' + ', '.join(f'{k} {v:.0f}' for k, v in water.items()))

# %% [markdown]
# ## Maps
# `landslide__cumulative_erosion` and `landslide__cumulative_deposition` hold the net change that slides made since the component was created (m of soil); `landslide__erosion` and `landslide__deposition` hold that of the last step only. `soil__relative_wetness` is the thickness of the water table over the soil depth.

# %%
at = grid.at_node
change = at['landslide__cumulative_deposition'] - at['landslide__cumulative_erosion']
limit = max(np.abs(change).max(), 1e-3)
fig, axes = plt.subplots(1, 5, figsize=(20, 5))
for ax, (values, label, kw) in zip(axes, [
        (np.minimum(at['landslide__factor_of_safety'], 3), 'FS now (capped at 3)',
         {'cmap': 'viridis'}),
        (at['soil__relative_wetness'], 'relative wetness now [-]', {'cmap': 'Blues'}),
        (at['landslide__trigger_time'] / 3600, 'trigger time [h] (grey: none)',
         {'cmap': 'plasma', 'color_for_closed': '0.8'}),
        (at['landslide__displacement'], 'displacement [m]', {'cmap': 'magma_r'}),
        (change, 'deposition - erosion\nsince the start [m]',
         {'cmap': 'RdBu', 'vmin': -limit, 'vmax': limit})]):
    plt.sca(ax)
    imshow_grid(grid, np.ma.masked_invalid(values), plot_name=label, **kw)

# %% [markdown]
# ## FS and wetness over time at the hollow axis
# Friction decays with the water the soil holds (paper eq. 3), and the pore pressure of the water table adds to the weakening. In a dry spell the FS holds. The water moves down to the water table (the relative wetness goes on rising), but in hours hardly any of it leaves the 2 m of soil of the axis (K_s sin θ / n is about 10 cm per hour). The second storm then brings the FS to 1 and the hollow fails; after that the axis has no soil left, and the curve ends.

# %%
h, rain, fs, wet = map(np.array, zip(*snapshots))
fig, ax = plt.subplots(figsize=(9, 4))
soil_left = np.isfinite(fs) & (fs < 5)
ax.plot(h[soil_left], fs[soil_left], 'k', label='factor of safety')
ax.axhline(1, color='k', lw=0.5, ls=':')
trigger_h = grid.at_node['landslide__trigger_time'][AXIS] / 3600
if np.isfinite(trigger_h):
    ax.axvline(trigger_h, color='tab:red', label='the axis slides')
ax.set_xlabel('hours since the start')
ax.set_ylabel('factor of safety at the hollow axis')
twin = ax.twinx()
twin.bar(h - 0.5, rain, width=1, color='tab:blue', alpha=0.3, label='rain [mm/h]')
twin.plot(h[soil_left], 100 * wet[soil_left], 'tab:blue', label='relative wetness [%]')
twin.set_ylabel('rain [mm/h], relative wetness [%]')
fig.legend(loc='upper center', bbox_to_anchor=(0.45, 0.88));

# %% [markdown]
# ## Side by side with `LandslideProbability`
# Landlab's `LandslideProbability` (Strauch et al. 2018) draws soil properties and a recharge (mm/day) at random and counts how often the steady-state infinite-slope FS falls below 1. Here it gets the same friction angle, cohesion (as a mode with a spread around it) and conductivity, a contributing area from D8 flow routing, and a recharge of 50–100 mm/day. It runs on a fresh copy of the hillslope, so its fields do not reach the landslider. Notebook 06 makes a quantitative comparison.

# %%
fresh = hillslope_hollow()
FlowAccumulator(fresh, flow_director='D8').run_one_step()
slope = np.hypot(*terrain.surface_gradient(fresh.shape, fresh.dx, fresh.dy,
                                           fresh.at_node['topographic__elevation'],
                                           terrain.valid_nodes(fresh)))
cos = 1 / np.sqrt(1 + slope**2)
fresh.add_field('topographic__slope', slope, at='node')
fresh.add_field('topographic__specific_contributing_area',
                fresh.at_node['drainage_area'] / fresh.dx, at='node')  # m
fresh.add_field('soil__thickness', fresh.at_node['soil__depth'] * cos, at='node')  # normal to slope
for name, value in [('soil__density', 1800.0), ('soil__internal_friction_angle', 32.0),
        ('soil__mode_total_cohesion', 2000.0), ('soil__minimum_total_cohesion', 1500.0),
        ('soil__maximum_total_cohesion', 2500.0),
        ('soil__saturated_hydraulic_conductivity', K_S * 86400.0),  # m/day
        ('soil__transmissivity', 0.0)]:  # unused: LP computes it from Ksat and thickness
    fresh.add_full(name, value, at='node')
LandslideProbability(fresh, number_of_iterations=100 if QUICK else 250, seed=0,
    groundwater__recharge_min_value=50.0, groundwater__recharge_max_value=100.0
    ).calculate_landslide_probability()
fig, axes = plt.subplots(1, 2, figsize=(9, 5))
plt.sca(axes[0])
imshow_grid(fresh, fresh.at_node['landslide__probability_of_failure'],
            plot_name='LandslideProbability: P(failure)')
plt.sca(axes[1])
imshow_grid(grid, failed.astype(float), plot_name='MDShallowLandslider: failed', cmap='Greys')

# %% [markdown]
# ## What to try next
# - A drier or wetter soil: `conductivity_m_per_s` (and Green-Ampt's `hydraulic_conductivity`) from 1e-6 to 1e-4 m/s.
# - A wet season before the storms: `antecedent_recharge_mm_per_day=5` starts the soil in the TOPMODEL steady state of that recharge, with the hollow wetter than the flanks.
# - The paper's water, which only accumulates where it falls: `hydrology="paper"`.
# - Notebook 07 goes through every keyword.
