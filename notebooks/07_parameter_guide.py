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
# # 07 · A guide to the parameters
#
# Every keyword of `MDShallowLandslider`, grouped by what it controls, with its default, the range in the literature (the references are those of the class docstring, `help(MDShallowLandslider)`, and of `landlab_mdslide.soil_water`), and what changing it does. After the tables come small sensitivity runs: the factor of safety (FS) and the first time it falls below 1 against the water and strength keywords, the runout against the rheology keywords, and the cost against the block keywords.
#
# All keywords are SI except where the name says otherwise (`_mm_per_day`, `_deg`). Grid fields replace the keyword of the same quantity where they exist (`soil__density`, `soil__internal_friction_angle`, `soil__mode_total_cohesion`, `soil__saturated_hydraulic_conductivity` in m/day); the component warns once when their values differ from the keyword's.

# %% [markdown]
# ### Soil strength
#
# | keyword | default | units | literature range, reference | raising it / what it does |
# |---|---|---|---|---|
# | `friction_angle_deg` | `32.0` | degrees | colluvium 30–45 (Montgomery & Dietrich 1994) | FS ∝ tan φ: stronger soil, later or no triggers; field `soil__internal_friction_angle` replaces it |
# | `cohesion_pa` | `2000.0` | Pa | root + soil cohesion of forest soils 1–10 kPa (Schmidt et al. 2001); 0 for clean sand | adds c / (ρ g z cos θ sin θ) to FS: matters most on thin soil, so noses hold and thick hollows go; field `soil__mode_total_cohesion` |
# | `soil_density` | `1800.0` | kg/m³ | dry bulk density of soils ~1200–1800 (LandslideProbability's `soil__density` is the wet one) | heavier soil: the cohesion counts for less; the water held adds to it; field `soil__density` |
# | `wet_friction_ratio` | `0.8` | – | the paper's preset 0.75 (Martelloni et al. 2013) | tan φ_wet / tan φ_dry of fully wet soil (paper eq. 3); 1 turns the friction loss off (pore pressure alone, as in SHALSTAB/LandslideProbability) |
# | `wetting_depth_m` | `0.05` | m | model parameter (the paper's wetting clock) | water held over which friction falls by 1/e towards the wet value: larger = slower weakening, later triggers |

# %% [markdown]
# ### Water
#
# | keyword | default | units | literature range, reference | raising it / what it does |
# |---|---|---|---|---|
# | `hydrology` | `'topmodel'` | – | TOPMODEL (Beven & Kirkby 1979), SHALSTAB (Montgomery & Dietrich 1994) | `'paper'`: water only accumulates where it falls (no drainage, no water table) |
# | `porosity` | `0.4` | – | sandy and silty colluvium 0.35–0.5 (Freeze & Cherry 1979, table 2.4) | more pore space: a storm raises the water table less, the column drains more slowly (τ = n z / K_s) |
# | `conductivity_m_per_s` | `1e-05` | m/s | silty sand 1e-7–1e-3 (Freeze & Cherry 1979, table 2.2); Coast Range colluvium 1e-5–1e-4 (Montgomery et al. 1997) | faster vertical drainage (τ = n z / K_s) and faster downslope flow (T = K_s z): wetter sooner in a storm, drier at steady state; field `soil__saturated_hydraulic_conductivity` (m/day) |
# | `antecedent_recharge_mm_per_day` | `0.0` | mm/day | LandslideProbability's default recharge 20–120 (Strauch et al. 2018); a wet season of a few mm/day | the soil starts in the TOPMODEL steady state of this recharge: hollows wet, noses dry |
# | `flow_director` | `'MFD'` | – | Landlab's FlowAccumulator directors: 'MFD', 'D8', 'DINF', 'Steepest' | routing of the soil water when the grid has no FlowAccumulator fields; D8 puts a hollow's water on a few diagonal lines, MFD spreads it like the terrain |
# | `hydrology_substep_s` | `3600.0` | s | numerical: the water table peaks hours to days after rain (τ = n z / K_s is 3–13 h for 0.3–1.2 m of soil at the defaults) | a longer step is drained, screened and released in sub-steps that start this long and double, so one long dry step sees the peak after a storm; None: one piece |

# %% [markdown]
# ### Blocks and numerics
#
# | keyword | default | units | literature range, reference | raising it / what it does |
# |---|---|---|---|---|
# | `youngs_modulus_pa` | `5000000.0` | Pa | soils ~1e6 (soft) to 1e8 (dense) (geotechnical handbooks) | bond stiffness k = E h R: stiffer = smaller automatic MD step (cost ∝ √E); little effect on triggering |
# | `tensile_strength_pa` | `2000.0` | Pa | of the order of the cohesion (model choice) | bonds break above σ_t h R: stronger = slabs move as one |
# | `damping_per_s` | `0.1` | 1/s | model parameter | viscous drag −damping m v: slower, shorter runout |
# | `v_threshold_m_per_s` | `0.01` | m/s | model parameter | below this speed a block may stick again |
# | `contact_damping_ratio` | `0.35` | – | restitution ≈ 0.3, soft-sphere DEM practice (Cundall & Strack 1979) | dashpot on bonds and contacts: piles come to rest instead of ringing |
# | `blocks_per_cell` | `1` | – | model choice | n × n blocks per cell: finer slides; cost ∝ n² blocks × n (the MD step ∝ 1/n) |
# | `md_dt_s` | `None` | s | automatic: min(0.05, 0.05 √(ρ_min A / E)), A = dx dy / n² | a fixed MD step; larger than the automatic one can be unstable |

# %% [markdown]
# ### Runout
#
# | keyword | default | units | literature range, reference | raising it / what it does |
# |---|---|---|---|---|
# | `rheology` | `'voellmy'` | – | the basal law of RAMMS, DAN3D and r.avaflow | `'coulomb'`: the paper's law, wet debris stops on slopes below ~23° |
# | `dynamic_friction_ratio` | `0.85` | – | model parameter (Coulomb) | dry moving soil keeps this share of its static friction: higher = shorter dry runout |
# | `voellmy_mu` | `0.1` | – | 0.1 best fit over 23 events (Hungr & Evans 1996); 0.07 Campanian debris avalanches (Revellino et al. 2004) | basal friction of wet debris: the runout angle is about atan(μ) |
# | `voellmy_xi_m_per_s2` | `500.0` | m/s² | 500 (Hungr & Evans 1996); 200 (Revellino et al. 2004) | turbulent drag m g v² / (ξ h): larger ξ = less drag, faster and farther |
# | `entrainment` | `False` | – | model choice (off: in 2D debris bulldozes) | moving blocks mobilise the soil one cell ahead of them |

# %% [markdown]
# ### Release
#
# | keyword | default | units | literature range, reference | raising it / what it does |
# |---|---|---|---|---|
# | `release` | `'both'` | – | – | `'unstable'`: the FS screen; `'sources'`: the mapped `mass__wasting_id > 0` |
# | `seed_fs` | `1.0` | – | model choice (1: the nodes that fail by themselves) | nodes whose FS falls below it get blocks (plus the halo). Higher turns ground near failure into blocks too, which a slide above then pushes as one sheet; ground that is not seeded is overridden by moving blocks |
# | `halo_cells` | `1` | cells | model choice | stable soil around each patch, which a slide can drag along |
# | `min_soil_depth_m` | `0.1` | m | thinner than the shallowest scars | nodes with less soil are never seeded |
# | `failure_displacement_m` | `0.5` | m | model choice | the displacement that sets `landslide__failed` (a flag only) |

# %% [markdown]
# ### Coupling
#
# | keyword | default | units | literature range, reference | raising it / what it does |
# |---|---|---|---|---|
# | `update_topography` | `None` | – | None: True when the grid has `bedrock__elevation` | move `topographic__elevation` with the soil (needed with DepthDependentDiffuser) |
# | `client` | `None` | – | a `dask.distributed.Client` or address | patch bursts as Dask tasks, the same bits |

# %%
import os
QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook
# %matplotlib inline
import inspect
import time
import warnings
import matplotlib.pyplot as plt
import numpy as np
from landlab.components import FlowAccumulator
from landlab.plot import imshow_grid
from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.synthetic import hillslope_hollow, hollow_and_flanks

GUIDE_DEFAULTS = {'friction_angle_deg': '32.0', 'cohesion_pa': '2000.0', 'soil_density': '1800.0', 'wet_friction_ratio': '0.8', 'wetting_depth_m': '0.05', 'hydrology': "'topmodel'", 'porosity': '0.4', 'conductivity_m_per_s': '1e-05', 'antecedent_recharge_mm_per_day': '0.0', 'flow_director': "'MFD'", 'hydrology_substep_s': '3600.0', 'youngs_modulus_pa': '5000000.0', 'tensile_strength_pa': '2000.0', 'damping_per_s': '0.1', 'v_threshold_m_per_s': '0.01', 'contact_damping_ratio': '0.35', 'blocks_per_cell': '1', 'md_dt_s': 'None', 'rheology': "'voellmy'", 'dynamic_friction_ratio': '0.85', 'voellmy_mu': '0.1', 'voellmy_xi_m_per_s2': '500.0', 'entrainment': 'False', 'release': "'both'", 'seed_fs': '1.0', 'halo_cells': '1', 'min_soil_depth_m': '0.1', 'failure_displacement_m': '0.5', 'update_topography': 'None', 'client': 'None'}
signature = inspect.signature(MDShallowLandslider.__init__)
keywords = {n: p.default for n, p in signature.parameters.items() if n not in ('self', 'grid')}
missing = sorted(set(keywords) - set(GUIDE_DEFAULTS))
stale = sorted(set(GUIDE_DEFAULTS) - set(keywords))
wrong = {k: (GUIDE_DEFAULTS[k], repr(v)) for k, v in keywords.items()
         if k in GUIDE_DEFAULTS and GUIDE_DEFAULTS[k] != repr(v)}
assert not (missing or stale or wrong), (missing, stale, wrong)
print(f'the tables above cover all {len(keywords)} keywords, with their defaults')


# %% [markdown]
# ## Water and strength: FS at the hollow axis in a storm
# A small copy of the built-in hillslope (`hillslope_hollow(shape=(24, 14))`: 32° above the slope break, 2 m of soil in the hollow axis, 0.5 m on the flanks) gets 20 mm/h of rain for 24 h, in steps of 15 min. The component runs with `release='sources'` and no sources, so no blocks move and each run costs a fraction of a second. Each panel changes one keyword from its default. It shows the FS of the hollow axis, 180 m up the slope, and its legend gives the first hour at which FS falls below 1 anywhere (— : never).

# %%
def small():
    return hillslope_hollow(shape=(24, 14))


NC = small().number_of_node_columns
AXIS = NC // 2 + 18 * NC  # the hollow axis, 180 m up: 2 m of soil on 32 degrees
RAIN_MM_PER_H, STEP_S, HOURS = 20.0, 900.0, 24


def probe(**keywords):
    # FS at AXIS through the storm, and the first hour FS < 1 anywhere (NaN: never)
    grid = small()
    grid.add_full('rainfall__flux', RAIN_MM_PER_H, at='node')
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')  # e.g. 'unstable when dry' for cohesion 0
        slider = MDShallowLandslider(grid, release='sources', **keywords)
    fs = grid.at_node['landslide__factor_of_safety']
    series, first = [fs[AXIS]], np.nan
    for step in range(int(HOURS * 3600 / STEP_S)):
        slider.run_one_step(STEP_S)
        series.append(fs[AXIS])
        if np.isnan(first) and fs[grid.core_nodes].min() < 1:
            first = (step + 1) * STEP_S / 3600
    return np.array(series), first


SWEEPS = {
    'conductivity_m_per_s': [1e-6, 1e-5, 1e-4, 1e-3],
    'porosity': [0.3, 0.4, 0.5],
    'antecedent_recharge_mm_per_day': [0.0, 2.0, 10.0],
    'cohesion_pa': [0.0, 2000.0, 5000.0, 10000.0],
    'friction_angle_deg': [30.0, 32.0, 36.0, 40.0],
    'soil_density': [1400.0, 1800.0, 2000.0],
    'wet_friction_ratio': [0.6, 0.8, 1.0],
    'wetting_depth_m': [0.01, 0.05, 0.2],
    'hydrology': ['topmodel', 'paper'],
}
hours = np.arange(int(HOURS * 3600 / STEP_S) + 1) * STEP_S / 3600
start = time.perf_counter()
fig, axes = plt.subplots(3, 3, figsize=(16, 12), sharex=True)
FIRST = {}
for ax, (name, values) in zip(axes.flat, SWEEPS.items()):
    for value in values:
        series, first = probe(**{name: value})
        FIRST[name, value] = first
        when = '—' if np.isnan(first) else f'{first:.2f} h'
        ax.plot(hours, series, label=f'{value}: FS < 1 at {when}')
    ax.axhline(1, color='k', lw=0.5, ls=':')
    ax.set_title(name)
    ax.legend(fontsize=8)
for ax in axes[-1]:
    ax.set_xlabel('hours of rain (20 mm/h)')
for ax in axes[:, 0]:
    ax.set_ylabel('FS at the hollow axis')
SENSITIVITY_SECONDS = time.perf_counter() - start
print(f'{sum(len(v) for v in SWEEPS.values())} runs in {SENSITIVITY_SECONDS:.1f} s')

# %% [markdown]
# What the panels show:
#
# - **`conductivity_m_per_s`** acts twice. Faster vertical drainage (τ = n z / K_s: 22 h at 1e-5 m/s for 2 m of soil, 13 min at 1e-3) builds the water table sooner. Faster downslope flow (T = K_s z) takes it away. So the storm weakens the soil most at an intermediate conductivity: the FS minimum is not monotonic in K_s.
# - **`porosity`**: the same rain fills less of a more porous soil, so its water table is lower.
# - **`antecedent_recharge_mm_per_day`** starts the storm from a wet season's steady state. 2 mm/day already put the hollow axis below FS 1 before any rain falls.
# - **`cohesion_pa`, `friction_angle_deg`** shift the whole curve. 5 kPa of roots keep this 2 m hollow standing through the storm.
# - **`wet_friction_ratio`, `wetting_depth_m`** set how much and how fast wet soil loses friction (paper eq. 3). With the defaults that loss, not the water table, brings the first trigger in the first hours. With `wet_friction_ratio=1` only the pore pressure weakens the soil, and the trigger comes much later.
# - **`hydrology='paper'`** keeps all the water where it falls, as unsaturated water with no pore pressure: the friction loss is the same, but the water table's share of the weakening is missing.

# %% [markdown]
# ## Water that converges: FS maps against conductivity and routing
# `synthetic.hollow_and_flanks` has planar flanks and a hollow of *the same slope* (30°) and the same 1 m of soil, draining to a channel (the open nodes of the middle column). Only where the water goes tells them apart. The soil starts in the steady state of 5 mm/day of recharge, for three conductivities and two flow routings. Top: the component's own D8 routing, with no flow fields on the grid. Bottom: Landlab's `FlowAccumulator(flow_director='MFD')` run on the grid first, whose `flow__receiver_proportions` the component then uses. With D8, the water of the amphitheatre above the channel head gathers along a few diagonal lines, a D8 artefact, and those fail first. Multiple-flow routing spreads it over the hollow. The wetter the soil (the lower K_s), the more of the slope falls below 1.

# %%
fig, axes = plt.subplots(2, 3, figsize=(15, 10))
for row, director in zip(axes, ['D8 (internal)', 'MFD']):
    for ax, conductivity in zip(row, [1e-5, 5e-5, 1e-4]):
        grid = hollow_and_flanks()
        if director == 'MFD':
            FlowAccumulator(grid, flow_director='MFD').run_one_step()
        MDShallowLandslider(grid, release='sources', conductivity_m_per_s=conductivity,
                            antecedent_recharge_mm_per_day=5.0)
        fs = grid.at_node['landslide__factor_of_safety']
        plt.sca(ax)
        imshow_grid(grid, np.minimum(fs, 2), vmin=0.6, vmax=2, cmap='RdYlGn',
                    plot_name=f'{director}, K_s = {conductivity:g} m/s\n'
                              f'FS (max 2): {(fs[grid.core_nodes] < 1).sum()} nodes below 1',
                    color_for_closed='k')


# %% [markdown]
# ## Runout: the rheology keywords
# A mapped source of 3 × 3 cells (2 m of soil in the hollow axis, 500 m up a 32° slope) released on a longer hillslope whose foot is nearly flat (`gentle_deg=3`), for 60 steps of 10 s (`release='sources'`). L is the horizontal distance from the source's centroid to the deposit's, i.e. the centroids of `landslide__cumulative_erosion` and `landslide__cumulative_deposition`. Voellmy debris stops where the slope falls below about atan(μ): 5.7° at μ = 0.1. The paper's Coulomb law stops it near the slope break.

# %%
def runout(**keywords):
    grid = hillslope_hollow(shape=(60, 24), gentle_deg=3.0)
    x, y = grid.x_of_node, grid.y_of_node
    ids = grid.add_zeros('mass__wasting_id', at='node', dtype=int)
    ids[(np.abs(x - 115) < 16) & (np.abs(y - 500) < 16)] = 1
    slider = MDShallowLandslider(grid, release='sources', **keywords)
    start = time.perf_counter()
    for _ in range(60):
        slider.run_one_step(10.0)  # s
    seconds = time.perf_counter() - start
    ero = grid.at_node['landslide__cumulative_erosion']
    dep = grid.at_node['landslide__cumulative_deposition']
    length = np.average(y, weights=ero) - np.average(y, weights=dep) if dep.any() else np.nan
    return length, ero.sum() * grid.dx * grid.dy, slider.exported_volume, seconds


CASES = {'default (voellmy, mu 0.1, xi 500)': {}, 'rheology coulomb': {'rheology': 'coulomb'},
         'voellmy_mu 0.05': {'voellmy_mu': 0.05}, 'voellmy_mu 0.2': {'voellmy_mu': 0.2},
         'voellmy_mu 0.3': {'voellmy_mu': 0.3},
         'voellmy_xi 200': {'voellmy_xi_m_per_s2': 200.0},
         'voellmy_xi 2000': {'voellmy_xi_m_per_s2': 2000.0},
         'damping_per_s 1.0': {'damping_per_s': 1.0},
         'entrainment': {'entrainment': True}}
RUNOUT = {label: runout(**kw) for label, kw in CASES.items()}
for label, (length, moved, exported, seconds) in RUNOUT.items():
    print(f'{label:34s} L = {length:5.0f} m   moved {moved:6.0f} m3   exported {exported:5.0f} m3'
          f'   {seconds:.2f} s')
fig, ax = plt.subplots(figsize=(9, 4))
ax.barh(list(RUNOUT), [v[0] for v in RUNOUT.values()])
ax.invert_yaxis()
ax.set_xlabel('runout L, source centroid to deposit centroid [m]');


# %% [markdown]
# `entrainment=True` makes the slide bulldoze the soil ahead of it: several times the source's volume moves, and the centroid of that larger mass travels a shorter distance.
#
# ## Blocks, release and cost
# A storm of 20 mm/h for 4 h on the small hillslope, this time with slides (`release='unstable'`). `blocks_per_cell` halves the block spacing and the MD step together; `seed_fs` and `halo_cells` set how much soil gets blocks; `youngs_modulus_pa` sets the automatic MD step. The table gives the MD step, the nodes whose blocks moved (a finite `landslide__trigger_time`), the nodes failed and the wall time.

# %%
def storm(**keywords):
    grid = small()
    grid.add_full('rainfall__flux', RAIN_MM_PER_H, at='node')
    slider = MDShallowLandslider(grid, release='unstable', **keywords)
    start = time.perf_counter()
    for _ in range(4):
        slider.run_one_step(3600.0)
    moved = int(np.isfinite(grid.at_node['landslide__trigger_time']).sum())
    return (slider.md_dt_s, moved, int(grid.at_node['landslide__failed'].sum()),
            time.perf_counter() - start)


print(f'{"case":28s} {"MD step [s]":>11s} {"moved":>7s} {"failed":>7s} {"wall [s]":>9s}')
for label, kw in {'default': {}, 'blocks_per_cell 2': {'blocks_per_cell': 2},
                  'blocks_per_cell 3': {'blocks_per_cell': 3},
                  'seed_fs 1.3': {'seed_fs': 1.3}, 'halo_cells 0': {'halo_cells': 0},
                  'youngs_modulus_pa 5e7': {'youngs_modulus_pa': 5e7}}.items():
    dt, moved, failed, seconds = storm(**kw)
    print(f'{label:28s} {dt:11.4f} {moved:7d} {failed:7d} {seconds:9.2f}')

# %% [markdown]
# ### Runtime to expect
# Every run above takes well under a second: the grids are small and the slides short. The cost of the component is (moving blocks) × (MD steps while they move) × ~100–250 ns per block and step. Static blocks waiting for their trigger cost almost nothing (a quiescent skip jumps to the trigger), and so does the soil water (a few array operations per step, plus the flow routing when the topography changed). It therefore grows with:
#
# - the number of blocks: `blocks_per_cell`² per seeded cell, and the seeded area (`seed_fs`, `halo_cells`);
# - the MD step, `0.05 √(ρ A / E)`: ∝ 1/`blocks_per_cell` and 1/√`youngs_modulus_pa`;
# - the seconds that slides keep moving: long runout (low `voellmy_mu`, high ξ), entrainment.
#
# The whole notebook takes 15–25 s on a 2-core machine, in CI and full (it runs the same either way).
#
# ## What to try next
# - Any keyword on a catchment of your own (notebooks 03 and 05).
# - A probability of failure from an ensemble over the uncertain keywords (`landlab_mdslide.ensemble.run_ensemble`, notebook 04).
# - Grid fields instead of keywords for spatially varying soil (`soil__mode_total_cohesion`, `soil__saturated_hydraulic_conductivity`, ...).
