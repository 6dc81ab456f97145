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
# # 06 · MDShallowLandslider beside LandslideProbability
#
# Landlab already has a landslide component, `LandslideProbability` (Strauch et al. 2018, *Earth Surf. Dynam.* 6, 49–75). It is the SINMAP form of the infinite-slope factor of safety under TOPMODEL's steady-state water table, evaluated by Monte Carlo: at each node it draws cohesion, friction angle, soil thickness and transmissivity from triangular distributions and a groundwater recharge, and reports the probability that FS ≤ 1. `MDShallowLandslider` solves the same infinite-slope balance, but deterministically and through time: its soil water drains and converges in time (`hydrology="topmodel"`), and once the balance fails the soil slides and runs out as blocks.
#
# This notebook runs both on the same catchment with consistent parameters and measures how far they agree:
#
# 1. **Steady state, same physics.** Our component started in the steady state of LP's recharge, with the friction loss of wet soil turned off (`wet_friction_ratio=1`). It should reproduce LP's FS at the distributions' modes, and rank the nodes like LP's probability of failure.
# 2. **Transient.** The same recharge falls as steady rain on dry soil for 20 days. Our component wets up towards that steady state, releases slides on the way and lets them run out.
#
# The comparison measures are the Spearman rank correlation between LP's probability and our FS (expected negative: high probability, low FS), and hit rates: of the nodes LP calls unstable (P > 0.5), the share our component fails or puts below FS = 1, and the other way round.

# %%
import os
QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook
# %matplotlib inline
import time
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap
from scipy.stats import spearmanr
from landlab import RasterModelGrid
from landlab.components import FlowAccumulator, LandslideProbability
from landlab.plot import imshow_grid
from landlab_mdslide import MDShallowLandslider, terrain
from landlab_mdslide.synthetic import ridge_and_valley

# %% [markdown]
# ## 1 · The catchment
# `synthetic.ridge_and_valley` builds a catchment analytically, with no random numbers: a main valley along `y`, winding side valleys across it, hollows and noses on their flanks. The soil thins with slope, from 1.5 m below 20° towards 0.5 m at 50° (Saulnier et al. 1997). Here it is 100 × 80 nodes of 10 m (1 km × 0.8 km), with side valleys every 500 m (80 m deep on average) and hollows every 100 m (8 m deep). Only the lower edge is open.
#
# Both components must see the same drainage, so the grid gets Landlab's `FlowAccumulator` (D8) fields. `MDShallowLandslider` routes its water table along `flow__receiver_node` when the grid has it, and LP gets the specific contributing area `drainage_area / dx` (m) from the same run.

# %%
TERRAIN = dict(shape=(100, 80), spacing=10.0, side_valley_spacing_m=500.0,
               side_valley_relief_m=80.0, hollow_spacing_m=100.0, hollow_relief_m=8.0,
               relief_wavelength_m=1100.0, meander_m=50.0, meander_wavelength_m=900.0)


def catchment():
    # a fresh copy of the catchment, with D8 flow routing
    grid = ridge_and_valley(**TERRAIN)
    FlowAccumulator(grid, flow_director='D8').run_one_step()
    return grid


grid = catchment()
CORE = grid.core_nodes
CELL = grid.dx * grid.dy
Z = grid.at_node['soil__depth'].copy()
# the slope our component computes: central differences over the open nodes (tan)
SLOPE = np.hypot(*terrain.surface_gradient(grid.shape, grid.dx, grid.dy,
                                           grid.at_node['topographic__elevation'],
                                           terrain.valid_nodes(grid)))
AREA = grid.at_node['drainage_area'].copy()
deg = np.degrees(np.arctan(SLOPE[CORE]))
print(f'{CORE.size} core nodes; slope (degrees) median {np.median(deg):.0f}, '
      f'90th percentile {np.percentile(deg, 90):.0f}, max {deg.max():.0f}; '
      f'soil {Z[CORE].min():.2f}-{Z[CORE].max():.2f} m')
fig, axes = plt.subplots(1, 4, figsize=(18, 5))
for ax, (values, label, cmap) in zip(axes, [
        (grid.at_node['topographic__elevation'], 'elevation [m]', 'terrain'),
        (np.degrees(np.arctan(SLOPE)), 'slope [degrees]', 'magma'),
        (np.log10(np.maximum(AREA, CELL)), 'log10 drainage area [m2]', 'Blues'),
        (Z, 'soil depth [m]', 'YlOrBr')]):
    plt.sca(ax)
    imshow_grid(grid, values, plot_name=label, cmap=cmap, color_for_closed='k')

# %% [markdown]
# ## 2 · One set of parameters for both
#
# | quantity | `LandslideProbability` (field, units) | `MDShallowLandslider` (keyword) |
# |---|---|---|
# | friction angle φ | `soil__internal_friction_angle` = 32° (mode; LP draws from 0.82 φ to 1.32 φ) | `friction_angle_deg=32` |
# | cohesion c | `soil__mode_total_cohesion` 2000 Pa, min 1000, max 3000 | `cohesion_pa=2000` |
# | density | `soil__density` = 2000 kg/m³, the *wet* bulk density (LP fixes the water-to-soil density ratio at 0.5) | `soil_density=1600`, the *dry* soil; the water the soil holds adds its weight, so saturated soil (porosity 0.4) weighs 2000 kg/m³ |
# | soil | `soil__thickness` = z cos θ, normal to the slope (SINMAP's h) | `soil__depth` z, vertical |
# | transmissivity | `soil__transmissivity` = K_s z (m²/day); `soil__saturated_hydraulic_conductivity` = 0, so that LP uses the transmissivity | `conductivity_m_per_s=1e-4` (T = K_s z) |
# | recharge R | `groundwater__recharge_min_value` = `max_value` = 40 mm/day | `antecedent_recharge_mm_per_day=40` (steady state), or rain of 40/24 mm/h |
#
# With these inputs both give the same steady-state relative wetness, W = min(1, R a / (T sin θ)) with specific area a, and the same FS at the modes: FS = c / (ρ g h sin θ) + (1 − 0.5 W) tan φ / tan θ. The only differences are that LP draws its inputs at random (its φ distribution is skewed upwards, its thickness and transmissivity downwards), and that our column weighs less where the soil is only partly wet.
#
# K_s = 1e-4 m/s is the upper end of Oregon Coast Range colluvium (Montgomery et al. 1997), the component's default being 1e-5 m/s. With 1.5 m of soil, T = 13 m²/day, and 40 mm/day of recharge (inside LP's default range of 20–120 mm/day) saturates the soil where the specific contributing area exceeds T sin θ / R: 80–130 m on slopes of 14–24°, i.e. where 8–13 cells drain through a node. LP runs on a copy of the grid that holds only its own fields. Our component warns when a grid field replaces one of its keywords with a different value, and keeping the two grids apart means nothing is replaced silently.

# %%
PHI_DEG = 32.0                         # friction angle, degrees
COHESION_PA = 2000.0                   # mode; LP draws from a triangle between min and max
COHESION_MIN_PA, COHESION_MAX_PA = 1000.0, 3000.0
POROSITY = 0.4                         # drainable porosity (-)
WET_DENSITY = 2000.0                   # kg/m3, LP's soil__density
DRY_DENSITY = WET_DENSITY - 1000.0 * POROSITY  # kg/m3, ours (water added as it comes)
K_S = 1e-4                             # saturated hydraulic conductivity, m/s
RECHARGE = 40.0                        # mm/day
N_MONTE_CARLO = 250 if QUICK else 1000
SEED = 2024
OURS = dict(friction_angle_deg=PHI_DEG, cohesion_pa=COHESION_PA, soil_density=DRY_DENSITY,
            porosity=POROSITY, conductivity_m_per_s=K_S)


def lp_grid():
    # a grid with LandslideProbability's fields only
    lp = RasterModelGrid(grid.shape, xy_spacing=grid.dx)
    lp.status_at_node[:] = grid.status_at_node
    cos = 1.0 / np.sqrt(1.0 + SLOPE**2)
    fields = {
        'topographic__slope': SLOPE,                                      # tan
        'topographic__specific_contributing_area': AREA / grid.dx,        # m
        'soil__thickness': Z * cos,                                       # m, normal to slope
        'soil__transmissivity': K_S * 86400.0 * Z,                        # m2/day
        'soil__saturated_hydraulic_conductivity': np.zeros_like(Z),      # 0: use T
        'soil__mode_total_cohesion': np.full_like(Z, COHESION_PA),        # Pa
        'soil__minimum_total_cohesion': np.full_like(Z, COHESION_MIN_PA),
        'soil__maximum_total_cohesion': np.full_like(Z, COHESION_MAX_PA),
        'soil__internal_friction_angle': np.full_like(Z, PHI_DEG),        # degrees
        'soil__density': np.full_like(Z, WET_DENSITY),                    # kg/m3
    }
    for name, values in fields.items():
        lp.add_field(name, np.asarray(values, dtype=float).copy(), at='node')
    return lp


lp = lp_grid()
start = time.perf_counter()
LandslideProbability(lp, number_of_iterations=N_MONTE_CARLO,
                     groundwater__recharge_distribution='uniform',
                     groundwater__recharge_min_value=RECHARGE,
                     groundwater__recharge_max_value=RECHARGE,
                     seed=SEED).calculate_landslide_probability()
LP_SECONDS = time.perf_counter() - start
P = lp.at_node['landslide__probability_of_failure']
LP_UNSTABLE = P > 0.5
print(f'LandslideProbability: {N_MONTE_CARLO} draws per node in {LP_SECONDS:.1f} s; '
      f'P > 0.5 on {LP_UNSTABLE[CORE].sum()} of {CORE.size} core nodes, '
      f'0 < P < 1 on {((P > 0) & (P < 1))[CORE].sum()}')

# %% [markdown]
# ## 3 · Steady state, the same physics
# `antecedent_recharge_mm_per_day=40` starts our soil in the steady state of LP's recharge, and `wet_friction_ratio=1` turns off the friction that wet soil loses in the paper's eq. 3, so that only the pore pressure of the water table weakens the soil, as in LP. `release='sources'` on a grid without `mass__wasting_id` releases nothing: we only read the factor of safety that the constructor writes.
#
# First a check: LP's FS at the modes of its distributions, computed from its formula, against ours.

# %%
steady = catchment()
MDShallowLandslider(steady, antecedent_recharge_mm_per_day=RECHARGE, wet_friction_ratio=1.0,
                    release='sources', **OURS)
FS = steady.at_node['landslide__factor_of_safety'].copy()
W = steady.at_node['soil__relative_wetness'].copy()

sin, cos = SLOPE / np.sqrt(1 + SLOPE**2), 1 / np.sqrt(1 + SLOPE**2)
with np.errstate(divide='ignore', invalid='ignore'):
    w_modal = np.minimum(1.0, RECHARGE * 1e-3 * (AREA / grid.dx) / (K_S * 86400 * Z * sin))
    fs_modal = (COHESION_PA / (Z * cos * WET_DENSITY * 9.80665 * sin)
                + (1 - 0.5 * w_modal) * np.tan(np.radians(PHI_DEG)) / np.tan(np.arctan(SLOPE)))
rel = np.abs(FS - fs_modal)[CORE] / fs_modal[CORE]
print(f'relative wetness: ours {W[CORE].mean():.3f} on average, TOPMODEL at the modes '
      f'{w_modal[CORE].mean():.3f}, LP (mean over its draws) '
      f'{lp.at_node["soil__mean_relative_wetness"][CORE].mean():.3f}')
print(f'FS, ours against LP at the modes: median difference {100 * np.median(rel):.2f} %, '
      f'largest {100 * rel.max():.1f} %; FS < 1 on {(FS[CORE] < 1).sum()} nodes (ours), '
      f'{(fs_modal[CORE] < 1).sum()} (LP at the modes)')


# %% [markdown]
# The two formulas agree where the soil is dry or saturated. In between, our column is lighter than LP's constant wet density, which makes our FS a little different. Now the measures, over the core nodes:

# %%
def agreement(lp_unstable, ours_unstable, what):
    # hit rates both ways, and the 2 x 2 table, over the core nodes
    a, b = lp_unstable[CORE], ours_unstable[CORE]
    both = (a & b).sum()
    print(f'{what}:')
    print(f'  of the {a.sum()} nodes LP calls unstable (P > 0.5), {both / max(a.sum(), 1):.0%} '
          f'are {what} in ours')
    print(f'  of the {b.sum()} nodes {what} in ours, {both / max(b.sum(), 1):.0%} have P > 0.5')
    print(f'  both {both}, LP only {(a & ~b).sum()}, ours only {(~a & b).sum()}, '
          f'neither {(~a & ~b).sum()}')
    return both / max(a.sum(), 1), both / max(b.sum(), 1)


RHO_STEADY = spearmanr(P[CORE], FS[CORE]).statistic
contested = (P[CORE] > 0) & (P[CORE] < 1)
RHO_CONTESTED = spearmanr(P[CORE][contested], FS[CORE][contested]).statistic
print(f'Spearman rank correlation of LP probability and our FS: {RHO_STEADY:.3f} over all '
      f'core nodes, {RHO_CONTESTED:.3f} over the {contested.sum()} nodes with 0 < P < 1')
HIT_STEADY = agreement(LP_UNSTABLE, FS < 1, 'below FS 1')


# %%
def agreement_map(lp_unstable, ours_unstable):
    return np.where(lp_unstable & ours_unstable, 3, np.where(ours_unstable, 2,
                    np.where(lp_unstable, 1, 0))).astype(float)


CLASSES = ListedColormap(['0.92', 'tab:orange', 'tab:blue', 'tab:red'])
fig, axes = plt.subplots(1, 4, figsize=(20, 5), gridspec_kw={'width_ratios': [1, 1, 1, 1.1]})
plt.sca(axes[0])
imshow_grid(grid, P, plot_name='LP: probability of failure', cmap='viridis',
            color_for_closed='k')
plt.sca(axes[1])
imshow_grid(grid, np.minimum(FS, 3), plot_name='ours: FS at steady state (max 3)',
            cmap='viridis_r', color_for_closed='k')
plt.sca(axes[2])
imshow_grid(grid, agreement_map(LP_UNSTABLE, FS < 1), cmap=CLASSES, vmin=-0.5, vmax=3.5,
            plot_name='grey neither, orange LP only,\nblue ours only, red both',
            allow_colorbar=False, color_for_closed='k')
axes[3].scatter(FS[CORE], P[CORE], s=3, c=np.degrees(np.arctan(SLOPE[CORE])), cmap='magma')
axes[3].axvline(1, color='k', lw=0.5)
axes[3].axhline(0.5, color='k', lw=0.5)
axes[3].set_xlim(0.5, 2.5)
axes[3].set_xlabel('our FS at steady state')
axes[3].set_ylabel('LP probability of failure')
axes[3].set_title(f'Spearman {RHO_STEADY:.2f} (colour: slope)');

# %% [markdown]
# ## 4 · Transient: the same recharge as rain on dry soil
# Now our component runs as it is meant to: the soil starts dry, 40 mm/day (1.67 mm/h) of rain falls for 20 days, the component steps 12 h at a time, and blocks are released where FS falls below `seed_fs` (`release='both'`, the default) and run out under the Voellmy law. Still `wet_friction_ratio=1`, so the water table alone weakens the soil, as in LP.
#
# Two copies of the catchment run side by side. `storm` has slides. `intact` has no blocks (`release='sources'`, no sources), so its FS shows where slides *can start*. `storm`'s `landslide__failed` shows where soil *moved*, runout and dragged halos included.

# %%
DAYS, STEP_H = 20, 12
storm, intact = catchment(), catchment()
for g in (storm, intact):
    g.at_grid['rainfall__flux'] = RECHARGE / 24.0  # mm/h, at grid: the same everywhere
slider = MDShallowLandslider(storm, wet_friction_ratio=1.0, **OURS)
probe = MDShallowLandslider(intact, wet_friction_ratio=1.0, release='sources', **OURS)
fs_min = intact.at_node['landslide__factor_of_safety'].copy()
history = []
start = time.perf_counter()
for step in range(DAYS * 24 // STEP_H):
    slider.run_one_step(STEP_H * 3600.0)  # seconds
    probe.run_one_step(STEP_H * 3600.0)
    fs_min = np.minimum(fs_min, intact.at_node['landslide__factor_of_safety'])
    history.append(((step + 1) * STEP_H, (fs_min[CORE] < 1).sum(),
                    storm.at_node['landslide__failed'][CORE].sum(),
                    (LP_UNSTABLE & (fs_min < 1))[CORE].sum()))
MAIN_LOOP_SECONDS = time.perf_counter() - start
FAILED = storm.at_node['landslide__failed'].copy()
CAN_START = fs_min < 1
print(f'{DAYS} days in {DAYS * 24 // STEP_H} steps: {MAIN_LOOP_SECONDS:.1f} s of wall time; '
      f'{CAN_START[CORE].sum()} nodes below FS 1 at some time, {FAILED[CORE].sum()} failed; '
      f'{storm.at_node["landslide__cumulative_erosion"].sum() * CELL:.0f} m3 of soil moved, '
      f'{slider.exported_volume:.0f} m3 left the catchment')
print(f'relative wetness at the end: {intact.at_node["soil__relative_wetness"][CORE].mean():.3f}'
      f' on average (steady state {W[CORE].mean():.3f})')

# %%
RHO_TRANSIENT = spearmanr(P[CORE], fs_min[CORE]).statistic
RHO_FAILED = spearmanr(P[CORE], FAILED[CORE]).statistic
print(f'Spearman of LP probability with our lowest FS over the rain: {RHO_TRANSIENT:.3f}; '
      f'with our failure (0/1): {RHO_FAILED:.3f}')
HIT_START = agreement(LP_UNSTABLE, CAN_START, 'below FS 1 at some time')
HIT_FAILED = agreement(LP_UNSTABLE, FAILED, 'failed')
h, below, failed_n, hits = map(np.array, zip(*history))
fig, axes = plt.subplots(1, 3, figsize=(18, 5), gridspec_kw={'width_ratios': [1, 1, 1.2]})
plt.sca(axes[0])
imshow_grid(grid, agreement_map(LP_UNSTABLE, FAILED), cmap=CLASSES, vmin=-0.5, vmax=3.5,
            plot_name=f'failed after {DAYS} days: grey neither, orange LP only,\n'
                      'blue ours only, red both', allow_colorbar=False, color_for_closed='k')
plt.sca(axes[1])
change = (storm.at_node['landslide__cumulative_deposition']
          - storm.at_node['landslide__cumulative_erosion'])
limit = max(np.abs(change).max(), 1e-3)
imshow_grid(grid, change, plot_name='ours: deposition - erosion [m]', cmap='RdBu',
            vmin=-limit, vmax=limit, color_for_closed='k')
axes[2].plot(h / 24, below, label='ours: nodes below FS 1 so far (intact)')
axes[2].plot(h / 24, failed_n, label='ours: nodes failed so far')
axes[2].plot(h / 24, hits, label='ours: below FS 1 so far and LP P > 0.5')
axes[2].axhline(LP_UNSTABLE[CORE].sum(), color='k', ls=':', label='LP: nodes with P > 0.5')
axes[2].set_xlabel('days of rain')
axes[2].set_ylabel('nodes')
axes[2].legend(fontsize=8);

# %% [markdown]
# ### Why the transient run differs: slide history
# Every node LP calls unstable goes below FS 1 on the intact copy, yet not all of them fail in the run with slides. And some nodes fail there that LP calls stable. The cell below follows the D8 routing downslope from every failed node.

# %%
is_core = np.zeros(grid.number_of_nodes, dtype=bool)
is_core[CORE] = True
receivers = storm.at_node['flow__receiver_node']
below_a_slide = np.zeros(grid.number_of_nodes, dtype=bool)
for node in storm.at_node['flow__upstream_node_order'][::-1]:  # upslope nodes first
    if receivers[node] != node and (FAILED[node] or below_a_slide[node]):
        below_a_slide[receivers[node]] = True
missed = LP_UNSTABLE & ~FAILED & is_core
extra = FAILED & ~LP_UNSTABLE & is_core
wet_storm = storm.at_node['soil__relative_wetness']
wet_intact = intact.at_node['soil__relative_wetness']
print(f'{missed.sum()} nodes with P > 0.5 never failed in ours; {(missed & below_a_slide).sum()} '
      f'of them lie downslope of a node that failed. Their relative wetness at the end: median '
      f'{np.median(wet_storm[missed]):.2f}, against {np.median(wet_intact[missed]):.2f} on the '
      f'intact copy; FS at the end: median '
      f'{np.median(storm.at_node["landslide__factor_of_safety"][missed]):.2f}')
print(f'{extra.sum()} nodes failed in ours with P <= 0.5: {(extra & CAN_START).sum()} of them '
      f'went below FS 1 on the intact copy, the other {(extra & ~CAN_START).sum()} were dragged '
      f'or pushed by slides (halo, runout)')
water = slider.water_balance
print(f'water (m3): in {water["in"]:.0f}, runoff {water["runoff"]:.0f}, outflow through the '
      f'outlet {water["outflow"]:.0f}, stored {water["stored"]:.0f}')

# %% [markdown]
# The nodes that LP calls unstable and that did not fail in ours all lie below earlier slides. A scar holds no soil, so the rain on it leaves as runoff, and so does the water of the soil that slid away. The component does not route runoff over the surface, so none of it soaks back in downslope. The nodes below are cut off from the water table that fed them, dry out, and stay standing. In LP, each node stands alone and keeps the steady state whatever happens above it. Conversely, ours fails stable soil that a slide drags along (the patch's halo) or pushes. Most of the runoff, though, comes from the saturated valley floors, as in TOPMODEL.

# %% [markdown]
# ### With the default friction loss
# With the default `wet_friction_ratio=0.8`, wet soil also loses a fifth of its friction (the paper's eq. 3). This is a weakening that LP does not have, so more nodes fall below FS 1 at the same steady state:

# %%
default = catchment()
MDShallowLandslider(default, antecedent_recharge_mm_per_day=RECHARGE, release='sources', **OURS)
fs_default = default.at_node['landslide__factor_of_safety']
print(f'steady state, FS < 1 on {(fs_default[CORE] < 1).sum()} nodes with '
      f'wet_friction_ratio=0.8 against {(FS[CORE] < 1).sum()} with 1.0; '
      f'Spearman with LP {spearmanr(P[CORE], fs_default[CORE]).statistic:.3f}')
agreement(LP_UNSTABLE, fs_default < 1, 'below FS 1 (default friction loss)');

# %% [markdown]
# ## 5 · What the numbers say, and why they differ
#
# - **Rank.** Our steady-state FS and LP's probability rank the nodes alike. The Spearman correlation over all core nodes is strongly negative, and closer to −1 over the nodes whose probability is neither 0 nor 1 (ties at P = 0 and P = 1 weaken it over all nodes). Both formulas are the same infinite slope under the same TOPMODEL water table; the check in section 3 shows our FS within a few per cent of LP's at its modes.
# - **Hit rates.** Nearly every node LP calls unstable is below FS 1 in ours. The other way round the share is lower: LP's friction angle is drawn from 0.82 φ to 1.32 φ (mean 1.05 φ), so nodes just below FS 1 at the modes still fail in fewer than half of LP's draws. A probability threshold of 0.5 is stricter than FS < 1 at the modes.
# - **Transient.** From dry soil, our FS approaches the steady state over two to three weeks. The vertical drainage is quick (`n z / K_s`: 100 min for 1.5 m here), but the pore space fills at only R / (n z), about 7 % of the soil a day. The nodes fall below FS 1 in the order of their LP probability, LP's unstable nodes first, and the count approaches the steady-state one from below. LP's steady state stands for a recharge sustained for weeks; a storm gives the same water table only if it brings as much water into the soil.
# - **Failed is not the same as unstable.** A slide in ours moves a patch (its nodes below `seed_fs` plus a halo) once a block gives, and its runout pushes soil below the source: those nodes fail in ours and stand in LP, which has no runout. A slide also changes the hillslope below it: the scar sheds its water as runoff, and unstable nodes downslope dry out before they fail. History matters in ours; in LP each node is independent. So the hit rates for failure are the lowest of the three.
# - **What LP has that ours has not**: uncertainty. Our component is deterministic; for a probability, run it over an ensemble of parameters (`landlab_mdslide.ensemble`, notebook 04).
#
# ### Runtime to expect
# LP costs about the same per node whatever the terrain (a Python loop over the core nodes, `number_of_iterations` draws each). Ours costs almost nothing until slides move; then it costs (moving blocks) × (MD steps while they move) × ~100–250 ns. It grows with the number of blocks (`blocks_per_cell`² per seeded cell), with a smaller MD step (`md_dt_s`, stiffer or lighter soil) and with the seconds that slides keep moving (long runout). The cell below prints this run's wall times. The notebook as a whole takes about 10 s on a 2-core machine (LP with 1000 draws per node; CI uses 250 and takes about 8 s).
#
# ### What to try next
# - `K_S = 1e-5` (the component's default): the soil saturates almost everywhere at 40 mm/day and both components call most steep ground unstable.
# - LP's default recharge, `groundwater__recharge_min_value=20`, `max_value=120`, against our storm at the mean (70 mm/day).
# - A catchment grown by Landlab (notebook 05) instead of the analytical one.

# %%
print(f'LandslideProbability ({N_MONTE_CARLO} draws per node): {LP_SECONDS:.1f} s; '
      f'MDShallowLandslider, {DAYS} days with slides plus the intact probe: '
      f'{MAIN_LOOP_SECONDS:.1f} s')
print(f'SUMMARY rho_steady={RHO_STEADY:.3f} rho_contested={RHO_CONTESTED:.3f} '
      f'rho_transient={RHO_TRANSIENT:.3f} rho_failed={RHO_FAILED:.3f} '
      f'hit_steady={HIT_STEADY[0]:.2f}/{HIT_STEADY[1]:.2f} '
      f'hit_start={HIT_START[0]:.2f}/{HIT_START[1]:.2f} '
      f'hit_failed={HIT_FAILED[0]:.2f}/{HIT_FAILED[1]:.2f}')
