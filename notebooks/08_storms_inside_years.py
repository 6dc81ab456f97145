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
# # 08 · Storms inside years: mixed time units
#
# Soil is made and moved over years to millennia; landslides happen in seconds to minutes, during storms of hours. This notebook couples the two on one grid, with three components that each keep their own time unit:
#
# | component | what it does | time step | rates |
# |---|---|---|---|
# | `PrecipitationDistribution` | draws storms and the dry spells between them | hours | `rainfall__flux` in mm/h, written *at grid* |
# | `ExponentialWeatherer` + `DepthDependentDiffuser` | make soil from bedrock and creep it downslope | years | `soil_production__rate` in m/yr, `soil__flux` in m²/yr |
# | `MDShallowLandslider` | soil water, factor of safety, slides | seconds | reads `rainfall__flux` (mm/h) at grid |
#
# The loop reads the storm/dry-spell sequence from `PrecipitationDistribution` (in hours). It steps the landslider through every storm hour *and* every dry spell in seconds, so the soil drains between storms. During each dry spell it runs the soil components in steps of at most one year. The three model clocks (hours, years, seconds) must agree at the end, and the soil volume is booked: what the weathering made, what creep carried out of the grid, and what slides carried out must add up to the change in the soil on the grid.
#
# The grid has `bedrock__elevation`, so the landslider moves `topographic__elevation` with the soil (`update_topography` defaults to True). `DepthDependentDiffuser` rebuilds `soil__depth` as elevation minus bedrock, so without it the diffuser would put back the soil the slides moved.

# %%
import os
QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook
# %matplotlib inline
import time
import matplotlib.pyplot as plt
import numpy as np
from landlab.components import (DepthDependentDiffuser, ExponentialWeatherer,
                                PrecipitationDistribution)
from landlab.plot import imshow_grid
from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.synthetic import hillslope_hollow

HOURS_PER_YEAR = 365.25 * 24.0
SECONDS_PER_HOUR = 3600.0
YEARS = 40.0 if QUICK else 1000.0   # CI runs the first 40 years of the same sequence
SOIL_DT_YR = 1.0                     # longest step of the soil components, years

# %% [markdown]
# ## The landscape and the components
# The built-in hillslope (40 × 24 nodes of 10 m: 32° above the break, 12° below, a hollow whose soil thickens from 0.5 m to 2 m in its axis), with bedrock at elevation minus soil. Parameters, with units:
#
# - `ExponentialWeatherer`: soil production `P0 exp(-H / H*)` with P0 = 2e-4 m/yr on bare rock and H* = 0.5 m (rates measured with cosmogenic nuclides are tens to hundreds of m per million years);
# - `DepthDependentDiffuser`: soil flux `K S H* (1 − exp(−H / H*))` with the transport velocity K = 0.01 m/yr and the same H* (S the slope, m/m);
# - `PrecipitationDistribution`: storms of 12 h and 60 mm on average (exponential laws), dry spells of 3 years on average, `delta_t=1` (storms are handed out in hourly pieces), over `total_t` = the run's length in hours;
# - `MDShallowLandslider`: its defaults (φ = 32°, c = 2 kPa, K_s = 1e-5 m/s, porosity 0.4).

# %%
grid = hillslope_hollow()
z = grid.at_node['topographic__elevation']
soil = grid.at_node['soil__depth']
bedrock = grid.add_field('bedrock__elevation', z - soil, at='node')
weather = ExponentialWeatherer(grid, soil_production_maximum_rate=2e-4,     # m/yr
                               soil_production_decay_depth=0.5)             # m
creep = DepthDependentDiffuser(grid, soil_transport_velocity=0.01,          # m/yr
                               soil_transport_decay_depth=0.5)              # m
# D8 routing for the soil water: on this planar 32-degree slope MFD spreads the water
# wider, the first storm fails far more soil, and its blocks creep for hours of model time
slider = MDShallowLandslider(grid, flow_director='D8')
storms = PrecipitationDistribution(grid, mean_storm_duration=12.0,           # h
                                   mean_interstorm_duration=3.0 * HOURS_PER_YEAR,  # h
                                   mean_storm_depth=60.0,                   # mm
                                   total_t=YEARS * HOURS_PER_YEAR,          # h
                                   delta_t=1.0, random_seed=1)              # h
print(f'update_topography = {slider.options.update_topography} (the grid has bedrock)')
CELL = grid.dx * grid.dy
CORE = grid.core_nodes
SOIL_START = soil.copy()

# %% [markdown]
# ## Booking the soil
# The soil on the core nodes changes by production (bedrock turned into soil), by creep across the open lower edge, and by slides across it (`slider.exported_volume`). `DepthDependentDiffuser` also clamps negative soil depths to 0, which would add soil where creep took more than there was, so that is booked too. Creep out of the grid is the diffuser's `soil__flux` (m²/yr, along each link) on the active links between core and boundary nodes, times the face width (m) and the step (yr).

# %%
is_core = np.zeros(grid.number_of_nodes, dtype=bool)
is_core[CORE] = True
LINKS = grid.active_links
TAIL, HEAD = grid.node_at_link_tail[LINKS], grid.node_at_link_head[LINKS]
OUT_AT_HEAD = is_core[TAIL] & ~is_core[HEAD]  # positive flux leaves the core
OUT_AT_TAIL = ~is_core[TAIL] & is_core[HEAD]  # negative flux leaves the core


def creep_out_m3_per_yr():
    q = grid.at_link['soil__flux'][LINKS]  # m2/yr
    return (q[OUT_AT_HEAD].sum() - q[OUT_AT_TAIL].sum()) * grid.dx


def soil_years(years, book):
    # production and creep over `years`, in steps of at most SOIL_DT_YR; books the volumes
    n = max(1, int(np.ceil(years / SOIL_DT_YR)))
    for _ in range(n):
        dt_yr = years / n
        weather.run_one_step()
        before = (z - bedrock)[CORE].copy()
        creep.run_one_step(dt_yr)  # years
        production = grid.at_node['soil_production__rate'][CORE]  # m/yr
        divergence = grid.calc_flux_div_at_node(grid.at_link['soil__flux'])[CORE]  # m/yr
        book['production'] += production.sum() * dt_yr * CELL
        book['creep out'] += creep_out_m3_per_yr() * dt_yr
        book['clamp'] += (soil[CORE] - (before + dt_yr * (production - divergence))).sum() * CELL


# %% [markdown]
# ## The loop: hours, years and seconds
# Every interval that `PrecipitationDistribution` yields is `(duration in hours, intensity in mm/h)`. A storm comes in pieces of at most one hour, a dry spell in one piece with intensity 0, and the generator writes the intensity to `grid.at_grid['rainfall__flux']` itself. The landslider steps `duration × 3600` seconds every time; after a dry spell's step the soil components run `duration / 8766` years. The loop records each storm, the soil map after the first storm that moved soil, and the soil volume over time.

# %%
book = {'production': 0.0, 'creep out': 0.0, 'clamp': 0.0}
VOLUME_START = soil[CORE].sum() * CELL
clock_h = clock_yr = 0.0
events, storm, series, first_slide = [], None, [(0.0, VOLUME_START)], None
start = time.perf_counter()
slider_seconds = 0.0
for duration_h, intensity in storms.yield_storm_interstorm_duration_intensity():
    assert grid.at_grid['rainfall__flux'] == intensity  # mm/h, written by the generator
    if intensity > 0 and storm is None:
        storm = {'year': clock_yr, 'rain_mm': 0.0, 'hours': 0.0, 'peak_mm_per_h': intensity,
                 'eroded_m': np.zeros(grid.number_of_nodes),
                 'exported_m3': slider.exported_volume}
    t = time.perf_counter()
    slider.run_one_step(duration_h * SECONDS_PER_HOUR)  # seconds
    slider_seconds += time.perf_counter() - t
    storm['eroded_m'] += grid.at_node['landslide__erosion']  # this step's erosion (m)
    clock_h += duration_h
    if intensity > 0:  # a piece of a storm
        storm['rain_mm'] += intensity * duration_h
        storm['hours'] += duration_h
        clock_yr += duration_h / HOURS_PER_YEAR
        continue
    # the dry spell after the storm: the landslider has drained it, now the soil's years
    storm['exported_m3'] = slider.exported_volume - storm['exported_m3']
    events.append(storm)
    if first_slide is None and storm['eroded_m'].max() > 0.1:
        first_slide = (clock_yr, soil.copy())
    storm = None
    years = duration_h / HOURS_PER_YEAR
    soil_years(years, book)
    clock_yr += years
    series.append((clock_yr, soil[CORE].sum() * CELL))
if storm is not None:  # the run ended inside a storm
    storm['exported_m3'] = slider.exported_volume - storm['exported_m3']
    events.append(storm)
MAIN_LOOP_SECONDS = time.perf_counter() - start
print(f'{len(events)} storms in {YEARS:.0f} years: {MAIN_LOOP_SECONDS:.1f} s of wall time, '
      f'{slider_seconds:.1f} s of it in the landslider')
print(f'clocks: PrecipitationDistribution {clock_h:.6f} h = {clock_h / HOURS_PER_YEAR:.6f} yr; '
      f'soil components {clock_yr:.6f} yr; landslider {slider.time:.6e} s = '
      f'{slider.time / SECONDS_PER_HOUR / HOURS_PER_YEAR:.6f} yr')
assert np.isclose(clock_h / HOURS_PER_YEAR, YEARS) and np.isclose(clock_yr, YEARS)
assert np.isclose(slider.time, YEARS * HOURS_PER_YEAR * SECONDS_PER_HOUR)

# %% [markdown]
# ## The soil volume, booked

# %%
volume_end = soil[CORE].sum() * CELL
booked = book['production'] - book['creep out'] + book['clamp'] - slider.exported_volume
rows = [('soil on the grid at the start', VOLUME_START), ('+ produced from bedrock', book['production']),
        ('- crept out through the open edge', -book['creep out']),
        ('+ added by the diffuser clamping depths at 0', book['clamp']),
        ('- carried out by slides', -slider.exported_volume),
        ('= booked at the end', VOLUME_START + booked), ('soil on the grid at the end', volume_end)]
for label, value in rows:
    print(f'{label:46s} {value:12.3f} m3')
print(f'difference {volume_end - VOLUME_START - booked:.2e} m3 '
      f'({(volume_end - VOLUME_START - booked) / VOLUME_START:.1e} of the soil)')

# %% [markdown]
# ## The storms
# Each storm's rain, and the soil its slides moved. That is the sum over the storm's steps of the *per-step* `landslide__erosion`, together with the drainage step after it; `landslide__cumulative_erosion` would give the net change since the start. Most storms move nothing. A storm that brings more water than the soil's friction can take strips the steep thick soil, and the same soil cannot fail again until production has rebuilt it.

# %%
print(f'{"year":>7s} {"rain [mm]":>9s} {"hours":>6s} {"peak [mm/h]":>11s} '
      f'{"nodes eroded > 0.1 m":>20s} {"eroded [m3]":>11s} {"exported [m3]":>13s}')
quiet = []
for e in events:
    eroded = e['eroded_m'][CORE]
    if eroded.max() > 0.1:
        print(f'{e["year"]:7.1f} {e["rain_mm"]:9.0f} {e["hours"]:6.1f} {e["peak_mm_per_h"]:11.1f} '
              f'{(eroded > 0.1).sum():20d} {eroded.sum() * CELL:11.0f} {e["exported_m3"]:13.0f}')
    else:
        quiet.append(e)
biggest = max(quiet, key=lambda e: e['rain_mm'])
print(f'the other {len(quiet)} storms moved no soil; the largest of them brought '
      f'{biggest["rain_mm"]:.0f} mm in {biggest["hours"]:.0f} h in year {biggest["year"]:.0f}')
years_, volume = np.array(series).T
fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
axes[0].stem([e['year'] for e in events], [e['rain_mm'] for e in events], markerfmt=' ',
             basefmt=' ')
slid = [e for e in events if e['eroded_m'].max() > 0.1]
axes[0].plot([e['year'] for e in slid], [e['rain_mm'] for e in slid], 'rv',
             label='storms with slides')
axes[0].set_ylabel('storm rain [mm]')
axes[0].legend()
axes[1].plot(years_, volume / 1e3, 'k')
axes[1].set_ylabel('soil on the grid [1000 m3]')
axes[1].set_xlabel('years');

# %% [markdown]
# ## The soil map evolving
# The soil at the start, after the first storm with slides, and at the end; then the net change that slides made (cumulative fields) and the change by everything else (production and creep).

# %%
slides = (grid.at_node['landslide__cumulative_deposition']
          - grid.at_node['landslide__cumulative_erosion'])
others = soil - SOIL_START - slides
SOIL = {'cmap': 'YlOrBr', 'vmin': 0, 'vmax': 2.5}
panels = [(SOIL_START, 'soil depth [m]\nat the start', SOIL)]
if first_slide is not None:
    panels.append((first_slide[1], f'soil depth [m]\nafter the storm of year {first_slide[0]:.0f}',
                   SOIL))
panels.append((soil.copy(), f'soil depth [m]\nat year {YEARS:.0f}', SOIL))
limit = max(np.abs(slides).max(), 1e-3)
panels.append((slides, 'change by slides [m]\n(cumulative fields)',
               {'cmap': 'RdBu', 'vmin': -limit, 'vmax': limit}))
limit = max(np.abs(others[CORE]).max(), 1e-6)
panels.append((others, 'change by production\nand creep [m]',
               {'cmap': 'PuOr', 'vmin': -limit, 'vmax': limit}))
fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 6))
for ax, (values, label, kw) in zip(axes, panels):
    plt.sca(ax)
    imshow_grid(grid, values, plot_name=label, color_for_closed='k', **kw)

# %% [markdown]
# ## What this shows
# - **Three clocks, one time.** The storm generator counts hours, the soil components years, the landslider seconds. The asserts check that they end at the same model time, to round-off. A slip of units (a step of years given to the landslider as seconds, or mm/h read as m/s) would break them at once.
# - **The soil is booked to round-off.** Production, creep out of the grid, the diffuser's clamp and the slides' export add up to the change of the soil on the grid. The landslider conserves soil exactly, and what the other components change between its steps it takes in at its next step.
# - **Slides and soil production work on different time scales.** The first big storm strips the steep slope (32°, up to 2 m of soil) and sends the debris to the foot and out of the grid. Production at 2e-4 m/yr on bare rock needs millennia to rebuild a metre of soil, so later storms find little to move, even storms of nearly a metre of rain. Over the full 1000 years the production and creep map shows the stripped slope growing its first decimetres of soil back, while creep smooths the lumpy deposit that the blocks left at the foot.
#
# ### Runtime to expect
# The printed wall time is the loop's. Steps without moving blocks (dry spells, most storms) cost milliseconds: the soil water, the flow routing (made again whenever the topography changed), and a quiescent skip over static blocks. The cost is in the few storms whose slides move. It is (moving blocks) × (MD steps while they move) × ~100–250 ns, so it grows with the number of blocks (the failing area × `blocks_per_cell`²), a smaller MD step and the seconds of sliding (long runout). The soil components cost little per year on this grid. CI runs the first 40 years (about 5 s for the notebook); the full 1000 years take about 30 s on a 2-core machine, most of it in the landslider's 350 storms and dry spells.
#
# ### What to try next
# - Stronger roots (`cohesion_pa=5000`): does the hollow axis fail alone, and refill between events (the hollow cycle of infilling and evacuation)?
# - A wet climate: `mean_storm_depth=120`, or `antecedent_recharge_mm_per_day` for a wet season.
# - Faster creep (`soil_transport_velocity=0.1`) to fill the scars from the sides.
# - A catchment grown by Landlab (notebook 05) instead of the hillslope.
