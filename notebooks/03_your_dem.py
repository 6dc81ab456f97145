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
# # 03 · Your DEM
#
# This notebook takes a DEM from file to landslide maps and back to files: load it, give it soil, check that the start is not already failing, run a storm, look at what failed, re-run a mapped landslide, and write the results where a GIS reads them.
#
# Set `DEM_PATH` to an ESRI ASCII DEM (`.asc`) or a GeoTIFF (`.tif`, with `pip install 'landlab_mdslide[geo]'`) of yours. By default the notebook writes a synthetic one: a 34° planar slope over a gentle valley floor, 30 × 16 nodes of 10 m. `jobs.load_dem` reads it at nodes, closes the nodata nodes (they become walls) and adds a `soil__depth`.

# %%
import os
QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook
# %matplotlib inline
import pathlib, tempfile, warnings
import matplotlib.pyplot as plt
import numpy as np
from landlab import RasterModelGrid
from landlab.io import esri_ascii
from landlab.plot import imshow_grid
from landlab_mdslide import MDShallowLandslider, jobs, outputs, plot, terrain
DEM_PATH = None  # e.g. 'my_dem.asc' or 'my_dem.tif'
if DEM_PATH is None:
    demo = RasterModelGrid((30, 16), xy_spacing=10.0)
    y = demo.y_of_node
    z = np.where(y > 100, (y - 100) * np.tan(np.radians(34)), 0) + 0.1 * y
    demo.add_field('topographic__elevation', z, at='node')
    DEM_PATH = pathlib.Path(tempfile.mkdtemp()) / 'demo.asc'
    DEM_PATH.write_text(esri_ascii.dump(demo, name='topographic__elevation'))
grid = jobs.load_dem(DEM_PATH, soil_depth_m=1.0)  # 1 m of soil everywhere
grid

# %% [markdown]
# ## Is the start already failing?
#
# A soil depth is an input the DEM does not give, and it decides. Where soil is deep on steep ground its factor of safety is below 1 before any rain: such nodes fail at the first step, at 0.00 h, whatever the storm, and the component warns of them when it is made. On the Mt. St. Helens DEM of `../shared/data` one metre everywhere is unstable dry at 545 of its 9,360 core nodes. Count them before the storm: the count says whether the run will show rain-triggered landslides or the inputs' own instability. One metre on this 34° slope holds when dry (φ = 32° and 2 kPa of cohesion, the component's defaults).

# %%
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter('always')
    MDShallowLandslider(grid)
fs = grid.at_node['landslide__factor_of_safety'][grid.core_nodes]
print(f'{int((fs < 1).sum())} of {fs.size} core nodes have FS < 1 at the start')
for w in caught:
    print('warning:', str(w.message)[:160], '...')

# %% [markdown]
# Real hillslopes hold less soil where they are steep: soil creeps off them faster than it forms. `terrain.thin_grid_soil` thins it linearly in tan(slope), here from 1 m at 20° to 0.3 m at 45° and steeper (Saulnier et al. 1997), which is what `mdslide run --dem` does by default, so that a DEM's start is not already failing. A soil map, or soil grown by Landlab's `ExponentialWeatherer` and `DepthDependentDiffuser` (notebooks 02 and 05), beats both rules. The storm below runs on the thinned soil.

# %%
terrain.thin_grid_soil(grid, 1.0, 0.3, 20.0, 45.0)
slider = MDShallowLandslider(grid)
fs = grid.at_node['landslide__factor_of_safety'][grid.core_nodes]
depth = grid.at_node['soil__depth'][grid.core_nodes]
print(f'soil {depth.min():.2f}-{depth.max():.2f} m; '
      f'{int((fs < 1).sum())} of {fs.size} core nodes have FS < 1 at the start')

# %% [markdown]
# ## The storm
#
# 30 mm/h of rain for 6 h (3 h in CI), then one dry hour, stepped hour by hour by `jobs.run_storm`. The rain drains down to a perched water table that flows downslope (`hydrology='topmodel'`, the default), so the foot of the slope, where the water converges, wets first. Extra keywords of `run_storm` go to `MDShallowLandslider`, e.g. `cohesion_pa=5000` or `antecedent_recharge_mm_per_day=0.1` for a wet start.

# %%
slider, fields = jobs.run_storm(grid, rain_mm_per_hr=30.0,
                                storm_hours=3 if QUICK else 6, dry_hours=1, progress=False)
print('\n'.join(jobs.summarise(grid, slider, fields)))
cell = grid.dx * grid.dy
moved = grid.at_node['landslide__cumulative_erosion'].sum() * cell
print(f'soil moved since the start (landslide__cumulative_erosion): {moved:.0f} m3')

# %% [markdown]
# `fields` is an `xarray.Dataset` of the output fields at the start and at the end of every hour. The maps show the end: the factor of safety (scars, where the soil has gone, in tan), when each node triggered, and the soil the slides removed and laid down, each on its own scale. On the right, how many nodes had failed hour by hour: none at first, while the water table rises, then the slope goes.

# %%
fig, axes = plt.subplots(1, 4, figsize=(20, 6))
plot.plot_factor_of_safety_map(grid, ax=axes[0])
plot.plot_trigger_time_map(grid, ax=axes[1])
plot.plot_erosion_deposition_map(grid, ax=axes[2])
axes[3].plot(fields.time, fields.landslide__failed.sum(('x', 'y')), 'k.-')
axes[3].set_xlabel('hours'); axes[3].set_ylabel('nodes failed');

# %% [markdown]
# ## Re-run a mapped landslide
#
# A landslide mapped in the field or from air photos is a set of source nodes: `mass__wasting_id > 0`. With `release='sources'` only those are released, at the start: their cohesion is removed and their friction set to the wet dynamic value, so the soil runs out as debris under the Voellmy law, and the block model computes where it goes. One step of 600 s, on a fresh copy of the DEM with 1 m of soil.

# %%
grid = jobs.load_dem(DEM_PATH, soil_depth_m=1.0)
ids = grid.add_zeros('mass__wasting_id', at='node', dtype=int)
source = (grid.y_of_node > 180) & (grid.y_of_node < 240) & (abs(grid.x_of_node - 75) < 30)
ids[source] = 1
slider = MDShallowLandslider(grid, release='sources')
slider.run_one_step(600.0)
plot.plot_erosion_deposition_map(grid)
print(f'{grid.at_node["landslide__failed"].sum()} nodes failed; '
      f'{(source * grid.at_node["soil__depth"]).sum() * grid.dx * grid.dy:.0f} m3 left on '
      f'the source; {slider.exported_volume:.0f} m3 left the grid')

# %% [markdown]
# The command line does the same with rasters on the DEM's grid: `mdslide run --dem dem.asc --sources polygon.asc --soil-depth depth.asc --release sources --hours 1`.
#
# ## Results to files
#
# Two output fields hold non-numbers on purpose: the factor of safety is `inf` where nothing drives (no soil, flat ground) and the trigger time NaN where nothing moved. `outputs.masked` gives Landlab's `imshow_grid` an array it can scale, and `outputs.dump_esri_ascii` writes a field with Landlab's writer, nodata (-9999) for those values. (`jobs.write_outputs` writes `fields.nc` and the maps; from a GeoTIFF DEM also a GeoTIFF per field, with the DEM's CRS.)

# %%
plt.figure(figsize=(5, 6))
imshow_grid(grid, outputs.masked(grid, 'landslide__trigger_time'),
            plot_name='trigger time [s]', color_for_closed='lightgrey')
out = pathlib.Path(tempfile.mkdtemp())
(out / 'trigger_time.asc').write_text(outputs.dump_esri_ascii(grid, 'landslide__trigger_time'))
back = esri_ascii.loads((out / 'trigger_time.asc').read_text(), name='t').at_node['t']
print(f'{int((back == outputs.NODATA).sum())} nodes never triggered (nodata in the file)')

# %% [markdown]
# ## What to try next
#
# - Your own DEM and a soil map: `jobs.load_dem(path, soil_depth_m=array)` takes one depth per node.
# - A wetter start: `antecedent_recharge_mm_per_day`; a stronger soil: `cohesion_pa`.
# - Runout laws: `rheology='coulomb'`, or `voellmy_mu` between 0.05 and 0.3 (notebook 07).
