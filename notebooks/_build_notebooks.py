"""Write the notebooks from the cells below (run once; the .ipynb files are committed).

    python notebooks/_build_notebooks.py && jupyter nbconvert --to notebook --execute --inplace notebooks/0*.ipynb

Only some of them, e.g. 05, written and executed in place (with nbclient):

    python notebooks/_build_notebooks.py --execute 05_grown_catchment
"""

import pathlib
import sys

import nbformat as nbf

HERE = pathlib.Path(__file__).parent
QUICK = (
    "import os\n"
    "QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook\n"
)


ONLY = set()  # notebook names (with or without .ipynb) to write; empty: all of them
WRITTEN = []


def notebook(name, cells):
    if ONLY and name not in ONLY and pathlib.Path(name).stem not in ONLY:
        return
    WRITTEN.append(HERE / name)
    nb = nbf.v4.new_notebook()
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nb.cells = [
        nbf.v4.new_markdown_cell(c[3:]) if c.startswith("md:") else nbf.v4.new_code_cell(c)
        for c in cells
    ]
    nbf.write(nb, HERE / name)


def _write_all():
    notebook("01_paper_model.ipynb", PAPER_MODEL)
    notebook("02_storm_on_a_hillslope.ipynb", STORM_ON_A_HILLSLOPE)
    notebook("03_your_dem.ipynb", YOUR_DEM)
    notebook("04_ensembles.ipynb", ENSEMBLES)
    notebook("05_grown_catchment.ipynb", GROWN_CATCHMENT)
    notebook("06_compare_landslide_probability.ipynb", COMPARE_LANDSLIDE_PROBABILITY)
    notebook("07_parameter_guide.ipynb", PARAMETER_GUIDE)
    notebook("08_storms_inside_years.ipynb", STORMS_INSIDE_YEARS)


PAPER_MODEL = [
    "md:# 01 · The paper's block model\n\n"
    "Martelloni, Bagnoli and Massaro model a shallow landslide as a lattice of soil blocks on "
    "the plane of a slope. Each block is held by static friction plus cohesion; rain soaks "
    "into it, makes it heavier and weakens both; when the pull of gravity along the slope "
    "exceeds what holds it (the paper's Mohr-Coulomb-like threshold) the block starts to "
    "slide, with dynamic friction and a viscous drag, and pulls on its neighbours through "
    "bonds that act like springs and break when stretched too far. Nothing here needs a "
    "grid: this notebook runs the block model alone (`landlab_mdslide.md`), as the paper "
    "does, and makes the paper's measurements on it (`landlab_mdslide.analysis`).\n\n"
    "The equations as implemented, with the paper's typos corrected, are in "
    "`docs/model.md`; `docs/reproduction.md` repeats these experiments as ensembles of ten "
    "seeds with confidence intervals. Here one seed per case, to see what happens.",
    QUICK + "%matplotlib inline\nimport matplotlib.pyplot as plt\nimport numpy as np\n"
    "from landlab_mdslide import analysis as an, plot\n"
    "from landlab_mdslide.md import PAPER, BlockModel\n"
    "STEPS = 3000 if QUICK else 12000\nPAPER",
    "md:`PAPER` is the preset: the paper's lattice (60 × 20 blocks on a 30° slope), its rain, "
    "its friction and cohesion, drawn per block from Gaussians, and the rest of its "
    "parameters. `PAPER.replace(viscosity=...)` changes one value and keeps the others.\n\n"
    "## When does a block start to move?\n\n"
    "Rain adds water to a block at a constant rate until the threshold is crossed. For a "
    "mean block the paper gives that time in closed form (eq. int4, corrected): on the left, "
    "against slope, for four cohesions. Gentler slopes and stronger soils wait longer, and "
    "below the dry friction angle a block never moves however long it rains. On the right, "
    "the time each block of a run first moved: the blocks differ (their friction and "
    "cohesion are random), so the first to go are scattered, and motion spreads from them.",
    "fig, axes = plt.subplots(1, 2, figsize=(12, 4))\n"
    "plot.plot_trigger_time_vs_slope(PAPER.replace(friction_sd=0.0, cohesion_sd=0.0),\n"
    "                                [0.0, 0.05, 0.1, 0.2], ax=axes[0])\n"
    "runs = {}\nfor mu in (0.05, 0.01, 0.0):\n"
    "    model = BlockModel.lattice(60, 20, PAPER.replace(viscosity=mu), seed=0)\n"
    "    runs[mu] = (model, model.run(STEPS, record_every=10))\n"
    "plot.plot_trigger_times(runs[0.01][1], ax=axes[1])\n"
    "first = np.nanmin(runs[0.01][0].trigger_time) / PAPER.dt\n"
    "print(f'first trigger at step {first:.0f}')",
    "md:## Static (red) and moving (green) blocks\n\n"
    "The same lattice without drag (μ = 0) a third of the way through the run and at its end. "
    "Moving blocks drag static ones along through their bonds, and a bond that stretches past "
    "its limit breaks: the lattice tears into a sliding mass and the blocks left behind, as a "
    "landslide separates from the ground around it.",
    "ds = runs[0.0][1]\nfig, axes = plt.subplots(2, 1, figsize=(11, 7))\n"
    "plot.plot_blocks(ds, time_index=len(ds.time) // 3, ax=axes[0], size=4)\n"
    "plot.plot_blocks(ds, time_index=-1, ax=axes[1], size=4)",
    "md:## Viscosity sets how the slide moves\n\n"
    "The paper's central result: with a strong viscous drag (μ = 0.05) the mean velocity of "
    "the moving blocks levels off, a slow landslide; with little or none it keeps growing, a "
    "fast one. The onset is the same in all three (nothing moves before the first trigger, so "
    "the drag cannot act on it); what follows is not.",
    "fig, ax = plt.subplots(figsize=(9, 4))\nfor mu, (model, ds) in runs.items():\n"
    "    plot.plot_mean_velocity(ds, ax=ax, label=f'mu = {mu}')\nax.legend()",
    "md:## Kinetic-energy increments and their fits\n\n"
    "The paper histograms the increments of the mean kinetic energy and fits its laws to "
    "them (Gaussian, lognormal, exponential, power law; MATLAB-style goodness of fit, "
    "`analysis.fit_distribution`). Increments need a record of every step, so this is a "
    "shorter run at μ = 0. A fit whose histogram does not determine its coefficients (a "
    "Gaussian peaked outside the data, for one) is flagged `degenerate`, and its "
    "coefficients are not results: the title says so.",
    "model = BlockModel.lattice(60, 20, PAPER.replace(viscosity=0.0), seed=0)\n"
    "every = model.run(STEPS // 2, record_every=1)\n"
    "inc = np.abs(an.kinetic_energy_increments(every).values)\ninc = inc[inc > 1e-6 * inc.max()]\n"
    "fig, axes = plt.subplots(1, 2, figsize=(12, 4))\n"
    "for ax, kind in zip(axes, ('lognormal', 'power_law')):\n"
    "    fit = an.fit_distribution(inc, kind)\n"
    "    plot.plot_distribution(fit, ax=ax)\n"
    "    print(kind, {k: round(v, 3) for k, v in fit.goodness.items()},\n"
    "          'degenerate: ' + fit.reason if fit.degenerate else 'sound')",
    "md:## Forecasting the failure from the velocity (Fukuzono)\n\n"
    "Before a slope fails its creep accelerates, and the inverse of the velocity falls "
    "towards zero roughly linearly (Fukuzono 1985; Voight 1989): extrapolating that line "
    "to zero forecasts the failure time, as monitoring does on real slopes. Here on the "
    "accelerating mean velocity of the run above.",
    "speed = an.mean_moving_speed(every).values\nt = every.time.values\n"
    "window = (0.4 * t[-1], 0.9 * t[-1])\n"
    "forecast = an.inverse_velocity_forecast(t, speed, alpha=2.0, window=window)\n"
    "plot.plot_inverse_velocity(forecast, t, speed)\n"
    "print(f'forecast failure time {forecast.t_failure:.1f} ± {forecast.t_failure_sd:.1f}')",
    "md:## What to try next\n\n"
    "- Another seed (`seed=1`): the first trigger moves, the behaviour with viscosity does "
    "not; `run_ensemble` runs many (notebook 04).\n"
    "- The bond rule (`bond_rule='cutoff'`) or a steeper slope (`slope_deg=35`).\n"
    "- The same physics on a Landlab grid, with soil water that drains: notebook 02.",
]


ENSEMBLES = [
    "md:# 04 · Ensembles on a LocalCluster\n\n"
    "One run of the block model is one draw: the blocks' friction and cohesion and the rough "
    "surface are random, and which block goes first, and when, changes with the seed. A "
    "question about the model (does the viscosity change when a slope fails, or only how it "
    "moves after?) needs many runs. `run_ensemble` runs one member per (parameters, seed) "
    "pair, serially or as Dask tasks, and gathers them into one `xarray.Dataset` with a "
    "`member` dimension; a member's numbers do not depend on where it ran "
    "(`docs/scale-out.md`). Here a sweep over the paper's three viscosities and a few "
    "seeds on a LocalCluster of two single-threaded workers.",
    QUICK + "%matplotlib inline\nimport matplotlib.pyplot as plt\nimport numpy as np\n"
    "from dask.distributed import Client, LocalCluster\n"
    "from landlab_mdslide.ensemble import run_ensemble\nfrom landlab_mdslide.md import PAPER\n"
    "viscosities = [0.05, 0.01, 0.0]\nseeds = [0, 1] if QUICK else [0, 1, 2, 3]\n"
    "params = [PAPER.replace(viscosity=v) for v in viscosities for _ in seeds]\n"
    "member_seeds = [s for _ in viscosities for s in seeds]",
    "md:Each member is a (parameters, seed) pair: the same seeds at every viscosity, so that "
    "a difference between viscosities is not a difference of surfaces. The workers are "
    "separate processes of one thread each; a scheduler address instead of the cluster "
    "(`client='tcp://host:8786'`) runs the same on a real cluster.",
    "with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \\\n"
    "        Client(cluster) as client:\n"
    "    ens = run_ensemble(params, member_seeds, nx=40, ny=15,\n"
    "                       n_steps=1500 if QUICK else 6000, record_every=20, client=client)\n"
    "ens",
    "md:## What the sweep shows\n\n"
    "Three numbers per member, against viscosity, coloured by seed: the first trigger (in "
    "steps), the fraction of the blocks that ever moved, and how far the centre of mass had "
    "moved at the end. The first trigger lines up by seed, not by viscosity: nothing moves "
    "before it, so the drag has nothing to act on, and the seed's weakest block decides. "
    "What happens after does depend on the viscosity: without drag the slide runs farther.",
    "first = ens.trigger_time.min('block') / PAPER.dt\n"
    "moved = ens.trigger_time.notnull().mean('block')\nspeed = ens.com_shift.isel(time=-1)\n"
    "fig, axes = plt.subplots(1, 3, figsize=(14, 4))\n"
    "for ax, values, label in zip(axes, (first, moved, speed),\n"
    "        ('first trigger [steps]', 'fraction moved', 'centre-of-mass shift at the end')):\n"
    "    ax.scatter(ens.viscosity, values, c=ens.seed, cmap='viridis')\n"
    "    ax.set_xlabel('viscosity'); ax.set_ylabel(label)",
    "md:## Same seeds, same numbers\n\n"
    "A member run again serially gives the same bits as on the cluster: the seed fixes the "
    "lattice and the surface, and each member runs on one thread in a fixed order.",
    "again = run_ensemble(params[:1], member_seeds[:1], nx=40, ny=15,\n"
    "                     n_steps=1500 if QUICK else 6000, record_every=20)\n"
    "print('member 0, serial again, same bits:',\n"
    "      bool(np.array_equal(again.x.isel(member=0), ens.x.isel(member=0), equal_nan=True)))",
    "md:## What to try next\n\n"
    "- More seeds, and the ensemble mean with its spread: `ens.groupby('viscosity')`.\n"
    "- `mdslide sweep --param viscosity 0.05 0 --seeds 0 1 2 --workers 2` does the same from "
    "the command line.\n"
    "- The paper's full experiment, ten seeds per case with confidence intervals: "
    "`mdslide reproduce` (`docs/reproduction.md`).",
]


GROWN_CATCHMENT = [
    "md:# 05 · A catchment grown with Landlab\n\nA 60 × 40 grid of 10 m cells, open on its "
    "lower edge only, is uplifted and eroded by `FastscapeEroder` and `LinearDiffuser` until "
    "ridges, hollows and channels form; `ExponentialWeatherer` and `DepthDependentDiffuser` "
    "then make its soil. On that terrain: a mapped source released as a debris flow, then a "
    "storm on the whole catchment. Nothing is read from files.",
    QUICK
    + """%matplotlib inline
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
    \"\"\"A fresh grid carrying the grown surface and soil (set below).\"\"\"
    grid = new_grid()
    grid.add_field('topographic__elevation', Z0.copy(), at='node')
    grid.add_field('soil__depth', H0.copy(), at='node')
    return grid""",
    "md:## Growing the terrain\n300 steps of 1 kyr: uplift 1 mm/yr, stream power "
    "(K = 1e-4 /yr, m = 0.5, n = 1) and creep (D = 0.01 m²/yr) from a random surface; then "
    "10 kyr of soil production (2e-4 m/yr at bare rock) and depth-dependent creep. It takes a "
    "few seconds, so CI grows the same terrain.",
    """start = time.perf_counter()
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
print(f'grown in {time.perf_counter() - start:.1f} s')""",
    """Z0, H0 = z.copy(), h.copy()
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
          f'soil {np.median(H0[m]):.2f} m (median)')""",
    """fig, axes = plt.subplots(1, 4, figsize=(17, 5))
for ax, (values, label, cmap) in zip(axes, [
        (Z0, 'elevation [m]', 'terrain'), (SLOPE, 'slope [degrees]', 'magma'),
        (np.log10(np.maximum(AREA, CELL)), 'log10 drainage area [m2]', 'Blues'),
        (H0, 'soil depth [m]', 'YlOrBr')]):
    plt.sca(ax)
    imshow_grid(grid, values, plot_name=label, cmap=cmap, color_for_closed='k')""",
    "md:## 1 · A mapped source in a hollow\nThe source is the node scoring highest on "
    "A·tanβ among hollow nodes steeper than 30° in the upper half, away from the closed "
    "edges, and its eight neighbours: `mass__wasting_id = 1` there, `release='sources'`, 30 steps of 10 s, with "
    "the default Voellmy runout (μ = 0.1, ξ = 500 m/s²) and with the paper's Coulomb law. "
    "The path is the centroid of the displaced soil still on the grid after each step.",
    """grid = grown()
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
    return np.clip(np.round(py / grid.dy).astype(int), 0, grid.shape[0] - 1) * grid.shape[1] \\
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
    print(f'{rheology}: {g.at_node[\"landslide__failed\"].sum()} nodes failed; eroded '
          f'{ero.sum() * CELL:.0f} m3, deposited {dep.sum() * CELL:.0f} m3 on '
          f'{(dep > 0.01).sum()} nodes, exported {slider.exported_volume:.0f} m3; path '
          f'{np.hypot(*np.diff(path, axis=0).T).sum():.0f} m')
    print(f'    centre of mass of the {\"deposit\" if kept else \"last soil on the grid\"}: '
          f'H = {H:.0f} m over L = {L:.0f} m, H/L = {H / L:.2f}'
          + ('' if kept else ' (it left the grid: a bound, not the runout)'))
    if kept:
        under = dep > 0.01
        print(f'    deposit on slopes of {SLOPE[under].min():.0f}-{SLOPE[under].max():.0f} deg, '
              f'drainage areas {AREA[under].min():.0f}-{AREA[under].max():.0f} m2')""",
    """fig, axes = plt.subplots(1, 3, figsize=(17, 6), gridspec_kw={'width_ratios': [1, 1, 1.3]})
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
axes[2].legend();""",
    "md:## 2 · A storm on the whole catchment\nA fresh copy of the grown terrain, 30 mm/h "
    "of rain in hourly steps (8 h; 4 h in CI), blocks released where the factor of safety "
    "falls below `seed_fs` (`release='unstable'`), default soil strength (φ = 32°, "
    "c = 2 kPa) and default soil water (`hydrology='topmodel'`, K_s = 1e-5 m/s, porosity "
    "0.4, dry at the start). With `hydrology='topmodel'` the soil's water of the end of a "
    "step holds through the step, so trigger times are resolved to the step (here the hour).",
    """grid = grown()
grid.add_full('rainfall__flux', 30.0, at='node')  # mm/h
slider = MDShallowLandslider(grid, release='unstable', update_topography=True)
fs_before = grid.at_node['landslide__factor_of_safety'].copy()
HOURS = 4 if QUICK else 8
start = time.perf_counter()
for hour in range(1, HOURS + 1):
    slider.run_one_step(3600.0)
    print(f'{hour} h: {grid.at_node[\"landslide__failed\"].sum():4d} nodes failed, '
          f'{slider.n_blocks:4d} blocks in active patches, '
          f'exported {slider.exported_volume:6.0f} m3')
failed = grid.at_node['landslide__failed'].copy()
trigger_h = grid.at_node['landslide__trigger_time'] / 3600.0
ero = grid.at_node['landslide__cumulative_erosion']
dep = grid.at_node['landslide__cumulative_deposition']
seed_fs = slider.options.seed_fs
print(f'{time.perf_counter() - start:.0f} s; dry FS < seed_fs = {seed_fs:g} on '
      f'{(fs_before[CORE] < seed_fs).sum()} of {CORE.sum()} core nodes; '
      f'eroded {ero.sum() * CELL:.0f} m3, exported {slider.exported_volume:.0f} m3')""",
    """fig, axes = plt.subplots(1, 4, figsize=(17, 5))
change = dep - ero
limit = np.abs(change).max()
for ax, (values, label, kw) in zip(axes, [
        (np.minimum(fs_before, 3), 'FS before the storm (max 3)', {'cmap': 'viridis'}),
        (np.ma.masked_invalid(trigger_h), 'trigger time [h] (grey: none)',
         {'cmap': 'plasma', 'color_for_closed': '0.8'}),
        (failed.astype(float), 'failed', {'cmap': 'Greys'}),
        (change, 'deposition - erosion [m]', {'cmap': 'RdBu', 'vmin': -limit, 'vmax': limit})]):
    plt.sca(ax)
    imshow_grid(grid, values, plot_name=label, **{'color_for_closed': 'k', **kw})""",
    "md:### Where failures start: hollows or noses?\nOn the intact terrain (a copy with "
    "no blocks: `release='sources'` and no source) the same rain gives the factor of safety "
    "each hour. Nodes where it falls below 1 are where failures can start. Failed nodes "
    "also include soil dragged or pushed by the moving blocks. A second intact copy "
    "starts the same storm after a wet season, in the TOPMODEL steady state of 2 mm/day of "
    "recharge (`antecedent_recharge_mm_per_day=2`).",
    """intact = grown()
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
print(f'{\"\":13s} {\"\":>6s} {\"dry start\":>31s}   {\"after a wet season\":>18s}')
print(f'{\"landform\":13s} {\"nodes\":>6s} {\"FS<1\":>6s} {\"failed\":>7s} '
      f'{\"wetness\":>8s} {\"slope, soil of FS<1\":>22s} {\"FS<1\":>6s} {\"wetness\":>8s}')
share = {}
for name in LANDFORMS:
    m = landform(name)
    share[name] = [(v & m).sum() / max(v.sum(), 1) for v in (CORE, can_start, failed)]
    med = (f'{np.median(SLOPE[can_start & m]):4.1f} deg {np.median(H0[can_start & m]):5.2f} m'
           if (can_start & m).any() else '')
    print(f'{name:13s} {m.sum():6d} {(can_start & m).sum():6d} '
          f'{100 * (failed & m).sum() / m.sum():6.1f}% {wetness_dry_start[m].mean():8.2f} '
          f'{med:>22s} {(can_start_wet & m).sum():6d} {wet.at_node[\"soil__relative_wetness\"][m].mean():8.2f}')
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
axes[1].legend(ncol=1, fontsize=8);""",
    "md:## What this shows / limits\n"
    "- Landlab grows in seconds a small catchment with ridges, hollows and channels, slopes "
    "of 25° (median) up to 38°, thin soil on noses and thick soil in hollows and channels.\n"
    "- The mapped source: with the Voellmy law the debris runs down the hollow into the main "
    "channel and stops where the channel flattens, at a junction (Voellmy's μ = 0.1 is a "
    "runout angle of 5.7°); with the Coulomb law it stops on the hillslope within a few "
    "cells, at an H/L near its wet dynamic friction (0.85 × 0.8 × tan 32° = 0.42).\n"
    "- The storm from dry soil: the intact factor of safety falls below 1 only where steep "
    "slopes (above about 30°) carry enough soil: mostly side slopes and a few of the "
    "steepest hollows, never noses or channels. From a dry start the hollows are *less* "
    "prone per node than the side slopes, although the water converges there. In 8 hours "
    "little water flows in from upslope (Darcy flow at K_s sin θ / n, about 4 cm per "
    "hour), and thick hollow soil takes longest to drain its rain down to a water table "
    "(n z / K_s: 17 h for 1.55 m of soil, 8 h for 0.76 m). So at the end of the storm "
    "the hollows have the lowest water table of the hillslopes.\n"
    "- After a wet season (the steady state of 2 mm/day of recharge) the hollows start with "
    "a water table as high as the side slopes' (the table above), and a similar share of "
    "each, more than a third, falls below FS 1 in the same storm: 2 mm/day brings most of "
    "the hillslope near saturation, so the converging water no longer sets the hollows "
    "apart. A drier wet season does (`mdslide run` starts from 0.15 mm/day, and its first "
    "landslide is in a hollow's axis).\n"
    "- About half of the failed nodes never reached FS < 1 themselves: a patch (its nodes "
    "below `seed_fs` plus a halo) moves as a whole once a block gives, and its runout "
    "pushes static soil below it.\n"
    "- Limits: one random surface, D8 drainage for the landforms (MFD for the soil water), "
    "10 m cells with one block each, uniform rain and soil strength, landforms by "
    "drainage-area thresholds only; soil that leaves through the open edge is only counted "
    "(`exported_volume`).",
]


STORM_ON_A_HILLSLOPE = [
    "md:# 02 · A storm on a hillslope\n\n"
    "`MDShallowLandslider` on the package's built-in hillslope, "
    "`landlab_mdslide.synthetic.hillslope_hollow`: 40 × 24 nodes of 10 m, 32° above a slope "
    "break and 12° below it, with a convergent hollow down the middle whose soil thickens "
    "from 0.5 m on the flanks to 2 m in its axis. The lower edge is open (soil and water leave "
    "there), the other edges are closed.\n\n"
    "Rain comes from Landlab's `PrecipitationDistribution` (storms and dry spells: durations "
    "in hours, intensities in mm/h) and enters the soil through `SoilInfiltrationGreenAmpt`. "
    "When the grid has `soil_water_infiltration__depth` (cumulative infiltration, m), the "
    "landslider reads its increments instead of the rain.\n\n"
    '**What the landslider does with that water** (the default `hydrology="topmodel"`): the '
    "infiltrated water drains down to a perched water table, with time constant "
    "`n z / K_s` (porosity, soil depth, saturated conductivity), and the water table flows "
    "downslope along the flow routing. The factor of safety (FS) falls with the pore "
    "pressure of the water table and with the friction that wet soil loses. Where FS drops "
    "below `seed_fs` (default 1: the nodes that fail by themselves), blocks are seeded, with "
    "a halo of stable cells around them, and they slide when their own force balance "
    "fails. At the end the same hillslope goes through Landlab's `LandslideProbability`; "
    "notebook 06 compares the two in detail.",
    QUICK
    + """%matplotlib inline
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
      f'dry FS {grid.at_node["landslide__factor_of_safety"][AXIS]:.2f}')""",
    "md:## Run: each storm and dry spell, in one-hour steps\n"
    "Each hour the storm's rain (mm/h × 1 h, in m) is added to the ponded water, Green-Ampt "
    "infiltrates what it can, and the landslider takes a step of 3600 s. The landslider's "
    "time unit is the second, whatever the other components use.",
    """snapshots = []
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
print('soil water (m3): ' + ', '.join(f'{k} {v:.0f}' for k, v in water.items()))""",
    "md:## Maps\n"
    "`landslide__cumulative_erosion` and `landslide__cumulative_deposition` hold the net "
    "change that slides made since the component was created (m of soil); "
    "`landslide__erosion` and `landslide__deposition` hold that of the last step only. "
    "`soil__relative_wetness` is the thickness of the water table over the soil depth.",
    """at = grid.at_node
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
        (change, 'deposition - erosion\\nsince the start [m]',
         {'cmap': 'RdBu', 'vmin': -limit, 'vmax': limit})]):
    plt.sca(ax)
    imshow_grid(grid, np.ma.masked_invalid(values), plot_name=label, **kw)""",
    "md:## FS and wetness over time at the hollow axis\n"
    "Friction decays with the water the soil holds (paper eq. 3), and the pore pressure of "
    "the water table adds to the weakening. In a dry spell the FS holds. The water moves "
    "down to the water table (the relative wetness goes on rising), but in hours hardly any "
    "of it leaves the 2 m of soil of the axis (K_s sin θ / n is about 10 cm per hour). The "
    "second storm then brings the FS to 1 and the hollow fails; after that the axis has no "
    "soil left, and the curve ends.",
    """h, rain, fs, wet = map(np.array, zip(*snapshots))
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
fig.legend(loc='upper center', bbox_to_anchor=(0.45, 0.88));""",
    "md:## Side by side with `LandslideProbability`\n"
    "Landlab's `LandslideProbability` (Strauch et al. 2018) draws soil properties and a "
    "recharge (mm/day) at random and counts how often the steady-state infinite-slope FS "
    "falls below 1. Here it gets the same friction angle, cohesion (as a mode with a spread "
    "around it) and conductivity, a contributing area from D8 flow routing, and a recharge "
    "of 50–100 mm/day. It runs on a fresh copy of the hillslope, so its fields do not reach "
    "the landslider. Notebook 06 makes a quantitative comparison.",
    """fresh = hillslope_hollow()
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
imshow_grid(grid, failed.astype(float), plot_name='MDShallowLandslider: failed', cmap='Greys')""",
    "md:## What to try next\n"
    "- A drier or wetter soil: `conductivity_m_per_s` (and Green-Ampt's "
    "`hydraulic_conductivity`) from 1e-6 to 1e-4 m/s.\n"
    "- A wet season before the storms: `antecedent_recharge_mm_per_day=5` starts the soil "
    "in the TOPMODEL steady state of that recharge, with the hollow wetter than the flanks.\n"
    '- The paper\'s water, which only accumulates where it falls: `hydrology="paper"`.\n'
    "- Notebook 07 goes through every keyword.",
]

YOUR_DEM = [
    "md:# 03 · Your DEM\n\n"
    "This notebook takes a DEM from file to landslide maps and back to files: load it, give "
    "it soil, check that the start is not already failing, run a storm, look at what failed, "
    "re-run a mapped landslide, and write the results where a GIS reads them.\n\n"
    "Set `DEM_PATH` to an ESRI ASCII DEM (`.asc`) or a GeoTIFF (`.tif`, with `pip install "
    "'landlab_mdslide[geo]'`) of yours. By default the notebook writes a synthetic one: a "
    "34° planar slope over a gentle valley floor, 30 × 16 nodes of 10 m. `jobs.load_dem` "
    "reads it at nodes, closes the nodata nodes (they become walls) and adds a "
    "`soil__depth`.",
    QUICK
    + """%matplotlib inline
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
grid""",
    "md:## Is the start already failing?\n\n"
    "A soil depth is an input the DEM does not give, and it decides. Where soil is deep on "
    "steep ground its factor of safety is below 1 before any rain: such nodes fail at the "
    "first step, at 0.00 h, whatever the storm, and the component warns of them when it is "
    "made. On the Mt. St. Helens DEM of `../shared/data` one metre everywhere is unstable "
    "dry at 545 of its 9,360 core nodes. Count them before the storm: the count says whether "
    "the run will show rain-triggered landslides or the inputs' own instability. One metre on "
    "this 34° slope holds when dry (φ = 32° and 2 kPa of cohesion, the component's defaults).",
    """with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter('always')
    MDShallowLandslider(grid)
fs = grid.at_node['landslide__factor_of_safety'][grid.core_nodes]
print(f'{int((fs < 1).sum())} of {fs.size} core nodes have FS < 1 at the start')
for w in caught:
    print('warning:', str(w.message)[:160], '...')""",
    "md:Real hillslopes hold less soil where they are steep: soil creeps off them faster than "
    "it forms. `terrain.thin_grid_soil` thins it linearly in tan(slope), here from 1 m at 20° "
    "to 0.3 m at 45° and steeper (Saulnier et al. 1997), which is what `mdslide run --dem` "
    "does by default, so that a DEM's start is not already failing. A soil map, or soil grown "
    "by Landlab's `ExponentialWeatherer` and `DepthDependentDiffuser` (notebooks 02 and 05), "
    "beats both rules. The storm below runs on the thinned soil.",
    """terrain.thin_grid_soil(grid, 1.0, 0.3, 20.0, 45.0)
slider = MDShallowLandslider(grid)
fs = grid.at_node['landslide__factor_of_safety'][grid.core_nodes]
depth = grid.at_node['soil__depth'][grid.core_nodes]
print(f'soil {depth.min():.2f}-{depth.max():.2f} m; '
      f'{int((fs < 1).sum())} of {fs.size} core nodes have FS < 1 at the start')""",
    "md:## The storm\n\n"
    "30 mm/h of rain for 6 h (3 h in CI), then one dry hour, stepped hour by hour by "
    "`jobs.run_storm`. The rain drains down to a perched water table that flows downslope "
    "(`hydrology='topmodel'`, the default), so the foot of the slope, where the water "
    "converges, wets first. Extra keywords of `run_storm` go to `MDShallowLandslider`, e.g. "
    "`cohesion_pa=5000` or `antecedent_recharge_mm_per_day=0.1` for a wet start.",
    """slider, fields = jobs.run_storm(grid, rain_mm_per_hr=30.0,
                                storm_hours=3 if QUICK else 6, dry_hours=1, progress=False)
print('\\n'.join(jobs.summarise(grid, slider, fields)))
cell = grid.dx * grid.dy
moved = grid.at_node['landslide__cumulative_erosion'].sum() * cell
print(f'soil moved since the start (landslide__cumulative_erosion): {moved:.0f} m3')""",
    "md:`fields` is an `xarray.Dataset` of the output fields at the start and at the end of "
    "every hour. The maps show the end: the factor of safety (scars, where the soil has gone, "
    "in tan), when each node triggered, and the soil the slides removed and laid down, each on "
    "its own scale. On the right, how many nodes had failed hour by hour: none at first, while "
    "the water table rises, then the slope goes.",
    """fig, axes = plt.subplots(1, 4, figsize=(20, 6))
plot.plot_factor_of_safety_map(grid, ax=axes[0])
plot.plot_trigger_time_map(grid, ax=axes[1])
plot.plot_erosion_deposition_map(grid, ax=axes[2])
axes[3].plot(fields.time, fields.landslide__failed.sum(('x', 'y')), 'k.-')
axes[3].set_xlabel('hours'); axes[3].set_ylabel('nodes failed');""",
    "md:## Re-run a mapped landslide\n\n"
    "A landslide mapped in the field or from air photos is a set of source nodes: "
    "`mass__wasting_id > 0`. With `release='sources'` only those are released, at the start: "
    "their cohesion is removed and their friction set to the wet dynamic value, so the soil "
    "runs out as debris under the Voellmy law, and the block model computes where it goes. "
    "One step of 600 s, on a fresh copy of the DEM with 1 m of soil.",
    """grid = jobs.load_dem(DEM_PATH, soil_depth_m=1.0)
ids = grid.add_zeros('mass__wasting_id', at='node', dtype=int)
source = (grid.y_of_node > 180) & (grid.y_of_node < 240) & (abs(grid.x_of_node - 75) < 30)
ids[source] = 1
slider = MDShallowLandslider(grid, release='sources')
slider.run_one_step(600.0)
plot.plot_erosion_deposition_map(grid)
print(f'{grid.at_node["landslide__failed"].sum()} nodes failed; '
      f'{(source * grid.at_node["soil__depth"]).sum() * grid.dx * grid.dy:.0f} m3 left on '
      f'the source; {slider.exported_volume:.0f} m3 left the grid')""",
    "md:The command line does the same with rasters on the DEM's grid: `mdslide run --dem "
    "dem.asc --sources polygon.asc --soil-depth depth.asc --release sources --hours 1`.\n\n"
    "## Results to files\n\n"
    "Two output fields hold non-numbers on purpose: the factor of safety is `inf` where "
    "nothing drives (no soil, flat ground) and the trigger time NaN where nothing moved. "
    "`outputs.masked` gives Landlab's `imshow_grid` an array it can scale, and "
    "`outputs.dump_esri_ascii` writes a field with Landlab's writer, nodata (-9999) for those "
    "values. (`jobs.write_outputs` writes `fields.nc` and the maps; from a GeoTIFF DEM also "
    "a GeoTIFF per field, with the DEM's CRS.)",
    """plt.figure(figsize=(5, 6))
imshow_grid(grid, outputs.masked(grid, 'landslide__trigger_time'),
            plot_name='trigger time [s]', color_for_closed='lightgrey')
out = pathlib.Path(tempfile.mkdtemp())
(out / 'trigger_time.asc').write_text(outputs.dump_esri_ascii(grid, 'landslide__trigger_time'))
back = esri_ascii.loads((out / 'trigger_time.asc').read_text(), name='t').at_node['t']
print(f'{int((back == outputs.NODATA).sum())} nodes never triggered (nodata in the file)')""",
    "md:## What to try next\n\n"
    "- Your own DEM and a soil map: `jobs.load_dem(path, soil_depth_m=array)` takes one "
    "depth per node.\n"
    "- A wetter start: `antecedent_recharge_mm_per_day`; a stronger soil: `cohesion_pa`.\n"
    "- Runout laws: `rheology='coulomb'`, or `voellmy_mu` between 0.05 and 0.3 (notebook 07).",
]


COMPARE_LANDSLIDE_PROBABILITY = [
    "md:# 06 · MDShallowLandslider beside LandslideProbability\n\n"
    "Landlab already has a landslide component, `LandslideProbability` (Strauch et al. "
    "2018, *Earth Surf. Dynam.* 6, 49–75). It is the SINMAP form of the infinite-slope "
    "factor of safety under TOPMODEL's steady-state water table, evaluated by Monte Carlo: "
    "at each node it draws cohesion, friction angle, soil thickness and transmissivity from "
    "triangular distributions and a groundwater recharge, and reports the probability that "
    "FS ≤ 1. `MDShallowLandslider` solves the same infinite-slope balance, but "
    "deterministically and through time: its soil water drains and converges in time "
    '(`hydrology="topmodel"`), and once the balance fails the soil slides and runs out as '
    "blocks.\n\n"
    "This notebook runs both on the same catchment with consistent parameters and "
    "measures how far they agree:\n\n"
    "1. **Steady state, same physics.** Our component started in the steady state of LP's "
    "recharge, with the friction loss of wet soil turned off "
    "(`wet_friction_ratio=1`). It should reproduce LP's FS at the distributions' modes, and "
    "rank the nodes like LP's probability of failure.\n"
    "2. **Transient.** The same recharge falls as steady rain on dry soil for 20 days. Our "
    "component wets up towards that steady state, releases slides on the way and lets them "
    "run out.\n\n"
    "The comparison measures are the Spearman rank correlation between LP's probability and "
    "our FS (expected negative: high probability, low FS), and hit rates: of the nodes LP "
    "calls unstable (P > 0.5), the share our component fails or puts below FS = 1, and the "
    "other way round.",
    QUICK
    + """%matplotlib inline
import time
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap
from scipy.stats import spearmanr
from landlab import RasterModelGrid
from landlab.components import FlowAccumulator, LandslideProbability
from landlab.plot import imshow_grid
from landlab_mdslide import MDShallowLandslider, terrain
from landlab_mdslide.synthetic import ridge_and_valley""",
    "md:## 1 · The catchment\n"
    "`synthetic.ridge_and_valley` builds a catchment analytically, with no random numbers: "
    "a main valley along `y`, winding side valleys across it, hollows and noses on their "
    "flanks. The soil thins with slope, from 1.5 m below 20° towards 0.5 m at 50° "
    "(Saulnier et al. 1997). Here it is 100 × 80 nodes of 10 m (1 km × 0.8 km), with side "
    "valleys every 500 m (80 m deep on average) and hollows every 100 m (8 m deep). Only the "
    "lower edge is open.\n\n"
    "Both components must see the same drainage, so the grid gets Landlab's "
    "`FlowAccumulator` (D8) fields. `MDShallowLandslider` routes its water table along "
    "`flow__receiver_node` when the grid has it, and LP gets the specific contributing area "
    "`drainage_area / dx` (m) from the same run.",
    """TERRAIN = dict(shape=(100, 80), spacing=10.0, side_valley_spacing_m=500.0,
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
    imshow_grid(grid, values, plot_name=label, cmap=cmap, color_for_closed='k')""",
    "md:## 2 · One set of parameters for both\n\n"
    "| quantity | `LandslideProbability` (field, units) | `MDShallowLandslider` (keyword) |\n"
    "|---|---|---|\n"
    "| friction angle φ | `soil__internal_friction_angle` = 32° (mode; LP draws from "
    "0.82 φ to 1.32 φ) | `friction_angle_deg=32` |\n"
    "| cohesion c | `soil__mode_total_cohesion` 2000 Pa, min 1000, max 3000 | `cohesion_pa=2000` |\n"
    "| density | `soil__density` = 2000 kg/m³, the *wet* bulk density (LP fixes the "
    "water-to-soil density ratio at 0.5) | `soil_density=1600`, the *dry* soil; the water the "
    "soil holds adds its weight, so saturated soil (porosity 0.4) weighs 2000 kg/m³ |\n"
    "| soil | `soil__thickness` = z cos θ, normal to the slope (SINMAP's h) | "
    "`soil__depth` z, vertical |\n"
    "| transmissivity | `soil__transmissivity` = K_s z (m²/day); `soil__saturated_hydraulic_"
    "conductivity` = 0, so that LP uses the transmissivity | `conductivity_m_per_s=1e-4` "
    "(T = K_s z) |\n"
    "| recharge R | `groundwater__recharge_min_value` = `max_value` = 40 mm/day | "
    "`antecedent_recharge_mm_per_day=40` (steady state), or rain of 40/24 mm/h |\n\n"
    "With these inputs both give the same steady-state relative wetness, W = min(1, R a / "
    "(T sin θ)) with specific area a, and the same FS at the modes: "
    "FS = c / (ρ g h sin θ) + (1 − 0.5 W) tan φ / tan θ. The only differences are that LP "
    "draws its inputs at random (its φ distribution is skewed upwards, its thickness and "
    "transmissivity downwards), and that our column weighs less where the soil is only "
    "partly wet.\n\n"
    "K_s = 1e-4 m/s is the upper end of Oregon Coast Range colluvium (Montgomery et al. "
    "1997), the component's default being 1e-5 m/s. With 1.5 m of soil, T = 13 m²/day, and "
    "40 mm/day of recharge (inside LP's default range of 20–120 mm/day) saturates the soil "
    "where the specific contributing area exceeds T sin θ / R: 80–130 m on slopes of "
    "14–24°, i.e. where 8–13 cells drain through a node. LP runs on a copy of the grid that holds "
    "only its own fields. Our component warns when a grid field replaces one of its "
    "keywords with a different value, and keeping the two grids apart means nothing is "
    "replaced silently.",
    """PHI_DEG = 32.0                         # friction angle, degrees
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
      f'0 < P < 1 on {((P > 0) & (P < 1))[CORE].sum()}')""",
    "md:## 3 · Steady state, the same physics\n"
    "`antecedent_recharge_mm_per_day=40` starts our soil in the steady state of LP's "
    "recharge, and `wet_friction_ratio=1` turns off the friction that wet soil loses in the "
    "paper's eq. 3, so that only the pore pressure of the water table weakens the soil, as in "
    "LP. `release='sources'` on a grid without `mass__wasting_id` releases nothing: we "
    "only read the factor of safety that the constructor writes.\n\n"
    "First a check: LP's FS at the modes of its distributions, computed from its formula, "
    "against ours.",
    """steady = catchment()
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
      f'{(fs_modal[CORE] < 1).sum()} (LP at the modes)')""",
    "md:The two formulas agree where the soil is dry or saturated. In between, our column is "
    "lighter than LP's constant wet density, which makes our FS a little different. Now the "
    "measures, over the core nodes:",
    """def agreement(lp_unstable, ours_unstable, what):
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
HIT_STEADY = agreement(LP_UNSTABLE, FS < 1, 'below FS 1')""",
    """def agreement_map(lp_unstable, ours_unstable):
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
            plot_name='grey neither, orange LP only,\\nblue ours only, red both',
            allow_colorbar=False, color_for_closed='k')
axes[3].scatter(FS[CORE], P[CORE], s=3, c=np.degrees(np.arctan(SLOPE[CORE])), cmap='magma')
axes[3].axvline(1, color='k', lw=0.5)
axes[3].axhline(0.5, color='k', lw=0.5)
axes[3].set_xlim(0.5, 2.5)
axes[3].set_xlabel('our FS at steady state')
axes[3].set_ylabel('LP probability of failure')
axes[3].set_title(f'Spearman {RHO_STEADY:.2f} (colour: slope)');""",
    "md:## 4 · Transient: the same recharge as rain on dry soil\n"
    "Now our component runs as it is meant to: the soil starts dry, 40 mm/day "
    "(1.67 mm/h) of rain falls for 20 days, the component steps 12 h at a time, and blocks are "
    "released where FS falls below `seed_fs` (`release='both'`, the default) and run out under the "
    "Voellmy law. Still `wet_friction_ratio=1`, so the water table alone weakens the soil, "
    "as in LP.\n\n"
    "Two copies of the catchment run side by side. `storm` has slides. `intact` has no "
    "blocks (`release='sources'`, no sources), so its FS shows where slides *can start*. "
    "`storm`'s `landslide__failed` shows where soil *moved*, runout and dragged halos "
    "included.",
    """DAYS, STEP_H = 20, 12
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
      f' on average (steady state {W[CORE].mean():.3f})')""",
    """RHO_TRANSIENT = spearmanr(P[CORE], fs_min[CORE]).statistic
RHO_FAILED = spearmanr(P[CORE], FAILED[CORE]).statistic
print(f'Spearman of LP probability with our lowest FS over the rain: {RHO_TRANSIENT:.3f}; '
      f'with our failure (0/1): {RHO_FAILED:.3f}')
HIT_START = agreement(LP_UNSTABLE, CAN_START, 'below FS 1 at some time')
HIT_FAILED = agreement(LP_UNSTABLE, FAILED, 'failed')
h, below, failed_n, hits = map(np.array, zip(*history))
fig, axes = plt.subplots(1, 3, figsize=(18, 5), gridspec_kw={'width_ratios': [1, 1, 1.2]})
plt.sca(axes[0])
imshow_grid(grid, agreement_map(LP_UNSTABLE, FAILED), cmap=CLASSES, vmin=-0.5, vmax=3.5,
            plot_name=f'failed after {DAYS} days: grey neither, orange LP only,\\n'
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
axes[2].legend(fontsize=8);""",
    "md:### Why the transient run differs: slide history\n"
    "Every node LP calls unstable goes below FS 1 on the intact copy, yet not all of them "
    "fail in the run with slides. And some nodes fail there that LP calls stable. The cell "
    "below follows the D8 routing downslope from every failed node.",
    """is_core = np.zeros(grid.number_of_nodes, dtype=bool)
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
      f'outlet {water["outflow"]:.0f}, stored {water["stored"]:.0f}')""",
    "md:The nodes that LP calls unstable and that did not fail in ours all lie below earlier "
    "slides. A scar holds no soil, so the rain on it leaves as runoff, and so does the water "
    "of the soil that slid away. The component does not route runoff over the surface, so "
    "none of it soaks back in downslope. The nodes below are cut off from the water table "
    "that fed them, dry out, and stay standing. In LP, each node stands alone and keeps the "
    "steady state whatever happens above it. Conversely, ours fails stable soil that a slide "
    "drags along (the patch's halo) or pushes. Most of the runoff, though, comes from the "
    "saturated valley floors, as in TOPMODEL.",
    "md:### With the default friction loss\n"
    "With the default `wet_friction_ratio=0.8`, wet soil also loses a fifth of its "
    "friction (the paper's eq. 3). This is a weakening that LP does not have, so more nodes "
    "fall below FS 1 at the same steady state:",
    """default = catchment()
MDShallowLandslider(default, antecedent_recharge_mm_per_day=RECHARGE, release='sources', **OURS)
fs_default = default.at_node['landslide__factor_of_safety']
print(f'steady state, FS < 1 on {(fs_default[CORE] < 1).sum()} nodes with '
      f'wet_friction_ratio=0.8 against {(FS[CORE] < 1).sum()} with 1.0; '
      f'Spearman with LP {spearmanr(P[CORE], fs_default[CORE]).statistic:.3f}')
agreement(LP_UNSTABLE, fs_default < 1, 'below FS 1 (default friction loss)');""",
    "md:## 5 · What the numbers say, and why they differ\n\n"
    "- **Rank.** Our steady-state FS and LP's probability rank the nodes alike. The "
    "Spearman correlation over all core nodes is strongly negative, and closer to −1 over "
    "the nodes whose probability is neither 0 nor 1 (ties at P = 0 and P = 1 weaken it "
    "over all nodes). Both formulas are the same infinite slope under the same TOPMODEL "
    "water table; the check in section 3 shows our FS within a few per cent of LP's at its "
    "modes.\n"
    "- **Hit rates.** Nearly every node LP calls unstable is below FS 1 in ours. The other "
    "way round the share is lower: LP's friction angle is drawn from 0.82 φ to 1.32 φ "
    "(mean 1.05 φ), so nodes just below FS 1 at the modes still fail in fewer than half of "
    "LP's draws. A probability threshold of 0.5 is stricter than FS < 1 at the modes.\n"
    "- **Transient.** From dry soil, our FS approaches the steady state over two to three "
    "weeks. The vertical drainage is quick (`n z / K_s`: 100 min for 1.5 m here), but the "
    "pore space fills at only R / (n z), about 7 % of the soil a day. The nodes fall below "
    "FS 1 in the order of their LP probability, LP's unstable nodes first, and the count "
    "approaches the steady-state one from below. LP's steady state stands for a recharge "
    "sustained for weeks; a storm gives the same water table only if it brings as much "
    "water into the soil.\n"
    "- **Failed is not the same as unstable.** A slide in ours moves a patch (its nodes "
    "below `seed_fs` plus a halo) once a block gives, and its runout pushes soil "
    "below the source: those nodes fail in ours and stand in LP, which has no runout. "
    "A slide also changes the hillslope below it: the scar sheds its water as runoff, and "
    "unstable nodes downslope dry out before they fail. History matters in ours; in LP "
    "each node is independent. So the hit rates for failure are the lowest of the three.\n"
    "- **What LP has that ours has not**: uncertainty. Our component is deterministic; for "
    "a probability, run it over an ensemble of parameters (`landlab_mdslide.ensemble`, "
    "notebook 04).\n\n"
    "### Runtime to expect\n"
    "LP costs about the same per node whatever the terrain (a Python loop over the core "
    "nodes, `number_of_iterations` draws each). Ours costs almost nothing until slides "
    "move; then it costs (moving blocks) × (MD steps while they move) × ~100–250 ns. It grows "
    "with the number of blocks (`blocks_per_cell`² per seeded cell), with a smaller MD step "
    "(`md_dt_s`, stiffer or lighter soil) and with the seconds that slides keep moving "
    "(long runout). The cell below prints this run's wall times. The notebook as a whole "
    "takes about 10 s on a 2-core machine (LP with 1000 draws per node; CI uses 250 and "
    "takes about 8 s).\n\n"
    "### What to try next\n"
    "- `K_S = 1e-5` (the component's default): the soil saturates almost everywhere at "
    "40 mm/day and both components call most steep ground unstable.\n"
    "- LP's default recharge, `groundwater__recharge_min_value=20`, `max_value=120`, "
    "against our storm at the mean (70 mm/day).\n"
    "- A catchment grown by Landlab (notebook 05) instead of the analytical one.",
    """print(f'LandslideProbability ({N_MONTE_CARLO} draws per node): {LP_SECONDS:.1f} s; '
      f'MDShallowLandslider, {DAYS} days with slides plus the intact probe: '
      f'{MAIN_LOOP_SECONDS:.1f} s')
print(f'SUMMARY rho_steady={RHO_STEADY:.3f} rho_contested={RHO_CONTESTED:.3f} '
      f'rho_transient={RHO_TRANSIENT:.3f} rho_failed={RHO_FAILED:.3f} '
      f'hit_steady={HIT_STEADY[0]:.2f}/{HIT_STEADY[1]:.2f} '
      f'hit_start={HIT_START[0]:.2f}/{HIT_START[1]:.2f} '
      f'hit_failed={HIT_FAILED[0]:.2f}/{HIT_FAILED[1]:.2f}')""",
]


#: The guide's table: (group, keyword, default as written, units, range and reference, effect).
#: The notebook checks these defaults against ``inspect.signature(MDShallowLandslider)``.
GUIDE = [
    (
        "Soil strength",
        "friction_angle_deg",
        "32.0",
        "degrees",
        "colluvium 30–45 (Montgomery & Dietrich 1994)",
        "FS ∝ tan φ: stronger soil, later or no triggers; field "
        "`soil__internal_friction_angle` replaces it",
    ),
    (
        "Soil strength",
        "cohesion_pa",
        "2000.0",
        "Pa",
        "root + soil cohesion of forest soils 1–10 kPa (Schmidt et al. 2001); 0 for clean sand",
        "adds c / (ρ g z cos θ sin θ) to FS: matters most on thin soil, so noses hold and thick "
        "hollows go; field `soil__mode_total_cohesion`",
    ),
    (
        "Soil strength",
        "soil_density",
        "1800.0",
        "kg/m³",
        "dry bulk density of soils ~1200–1800 (LandslideProbability's `soil__density` is the "
        "wet one)",
        "heavier soil: the cohesion counts for less; the water held adds to it; field "
        "`soil__density`",
    ),
    (
        "Soil strength",
        "wet_friction_ratio",
        "0.8",
        "–",
        "the paper's preset 0.75 (Martelloni et al. 2013)",
        "tan φ_wet / tan φ_dry of fully wet soil (paper eq. 3); 1 turns the friction loss off "
        "(pore pressure alone, as in SHALSTAB/LandslideProbability)",
    ),
    (
        "Soil strength",
        "wetting_depth_m",
        "0.05",
        "m",
        "model parameter (the paper's wetting clock)",
        "water held over which friction falls by 1/e towards the wet value: larger = slower "
        "weakening, later triggers",
    ),
    (
        "Water",
        "hydrology",
        "'topmodel'",
        "–",
        "TOPMODEL (Beven & Kirkby 1979), SHALSTAB (Montgomery & Dietrich 1994)",
        "`'paper'`: water only accumulates where it falls (no drainage, no water table)",
    ),
    (
        "Water",
        "porosity",
        "0.4",
        "–",
        "sandy and silty colluvium 0.35–0.5 (Freeze & Cherry 1979, table 2.4)",
        "more pore space: a storm raises the water table less, the column drains more slowly "
        "(τ = n z / K_s)",
    ),
    (
        "Water",
        "conductivity_m_per_s",
        "1e-05",
        "m/s",
        "silty sand 1e-7–1e-3 (Freeze & Cherry 1979, table 2.2); Coast Range colluvium "
        "1e-5–1e-4 (Montgomery et al. 1997)",
        "faster vertical drainage (τ = n z / K_s) and faster downslope flow (T = K_s z): wetter "
        "sooner in a storm, drier at steady state; field `soil__saturated_hydraulic_"
        "conductivity` (m/day)",
    ),
    (
        "Water",
        "antecedent_recharge_mm_per_day",
        "0.0",
        "mm/day",
        "LandslideProbability's default recharge 20–120 (Strauch et al. 2018); a wet season of "
        "a few mm/day",
        "the soil starts in the TOPMODEL steady state of this recharge: hollows wet, noses dry",
    ),
    (
        "Water",
        "flow_director",
        "'MFD'",
        "–",
        "Landlab's FlowAccumulator directors: 'MFD', 'D8', 'DINF', 'Steepest'",
        "routing of the soil water when the grid has no FlowAccumulator fields; D8 puts a "
        "hollow's water on a few diagonal lines, MFD spreads it like the terrain",
    ),
    (
        "Water",
        "hydrology_substep_s",
        "3600.0",
        "s",
        "numerical: the water table peaks hours to days after rain (τ = n z / K_s is 3–13 h "
        "for 0.3–1.2 m of soil at the defaults)",
        "a longer step is drained, screened and released in sub-steps that start this long "
        "and double, so one long dry step sees the peak after a storm; None: one piece",
    ),
    (
        "Blocks and numerics",
        "youngs_modulus_pa",
        "5000000.0",
        "Pa",
        "soils ~1e6 (soft) to 1e8 (dense) (geotechnical handbooks)",
        "bond stiffness k = E h R: stiffer = smaller automatic MD step (cost ∝ √E); little "
        "effect on triggering",
    ),
    (
        "Blocks and numerics",
        "tensile_strength_pa",
        "2000.0",
        "Pa",
        "of the order of the cohesion (model choice)",
        "bonds break above σ_t h R: stronger = slabs move as one",
    ),
    (
        "Blocks and numerics",
        "damping_per_s",
        "0.1",
        "1/s",
        "model parameter",
        "viscous drag −damping m v: slower, shorter runout",
    ),
    (
        "Blocks and numerics",
        "v_threshold_m_per_s",
        "0.01",
        "m/s",
        "model parameter",
        "below this speed a block may stick again",
    ),
    (
        "Blocks and numerics",
        "contact_damping_ratio",
        "0.35",
        "–",
        "restitution ≈ 0.3, soft-sphere DEM practice (Cundall & Strack 1979)",
        "dashpot on bonds and contacts: piles come to rest instead of ringing",
    ),
    (
        "Blocks and numerics",
        "blocks_per_cell",
        "1",
        "–",
        "model choice",
        "n × n blocks per cell: finer slides; cost ∝ n² blocks × n (the MD step ∝ 1/n)",
    ),
    (
        "Blocks and numerics",
        "md_dt_s",
        "None",
        "s",
        "automatic: min(0.05, 0.05 √(ρ_min A / E)), A = dx dy / n²",
        "a fixed MD step; larger than the automatic one can be unstable",
    ),
    (
        "Runout",
        "rheology",
        "'voellmy'",
        "–",
        "the basal law of RAMMS, DAN3D and r.avaflow",
        "`'coulomb'`: the paper's law, wet debris stops on slopes below ~23°",
    ),
    (
        "Runout",
        "dynamic_friction_ratio",
        "0.85",
        "–",
        "model parameter (Coulomb)",
        "dry moving soil keeps this share of its static friction: higher = shorter dry runout",
    ),
    (
        "Runout",
        "voellmy_mu",
        "0.1",
        "–",
        "0.1 best fit over 23 events (Hungr & Evans 1996); 0.07 Campanian debris avalanches "
        "(Revellino et al. 2004)",
        "basal friction of wet debris: the runout angle is about atan(μ)",
    ),
    (
        "Runout",
        "voellmy_xi_m_per_s2",
        "500.0",
        "m/s²",
        "500 (Hungr & Evans 1996); 200 (Revellino et al. 2004)",
        "turbulent drag m g v² / (ξ h): larger ξ = less drag, faster and farther",
    ),
    (
        "Runout",
        "entrainment",
        "False",
        "–",
        "model choice (off: in 2D debris bulldozes)",
        "moving blocks mobilise the soil one cell ahead of them",
    ),
    (
        "Release",
        "release",
        "'both'",
        "–",
        "–",
        "`'unstable'`: the FS screen; `'sources'`: the mapped `mass__wasting_id > 0`",
    ),
    (
        "Release",
        "seed_fs",
        "1.0",
        "–",
        "model choice (1: the nodes that fail by themselves)",
        "nodes whose FS falls below it get blocks (plus the halo). Higher turns ground near "
        "failure into blocks too, which a slide above then pushes as one sheet; ground that is "
        "not seeded is overridden by moving blocks",
    ),
    (
        "Release",
        "halo_cells",
        "1",
        "cells",
        "model choice",
        "stable soil around each patch, which a slide can drag along",
    ),
    (
        "Release",
        "min_soil_depth_m",
        "0.1",
        "m",
        "thinner than the shallowest scars",
        "nodes with less soil are never seeded",
    ),
    (
        "Release",
        "failure_displacement_m",
        "0.5",
        "m",
        "model choice",
        "the displacement that sets `landslide__failed` (a flag only)",
    ),
    (
        "Coupling",
        "update_topography",
        "None",
        "–",
        "None: True when the grid has `bedrock__elevation`",
        "move `topographic__elevation` with the soil (needed with DepthDependentDiffuser)",
    ),
    (
        "Coupling",
        "client",
        "None",
        "–",
        "a `dask.distributed.Client` or address",
        "patch bursts as Dask tasks, the same bits",
    ),
    ("Coupling", "seed", "None", "–", "deprecated", "no effect (FutureWarning)"),
]


def _guide_tables():
    groups = []
    for group, *_ in GUIDE:
        if group not in groups:
            groups.append(group)
    cells = []
    for group in groups:
        rows = [r for r in GUIDE if r[0] == group]
        lines = [
            f"### {group}\n",
            "| keyword | default | units | literature range, reference | raising it / "
            "what it does |",
            "|---|---|---|---|---|",
        ]
        lines += [f"| `{k}` | `{d}` | {u} | {rng} | {eff} |" for _, k, d, u, rng, eff in rows]
        cells.append("md:" + "\n".join(lines))
    return cells


PARAMETER_GUIDE = [
    "md:# 07 · A guide to the parameters\n\n"
    "Every keyword of `MDShallowLandslider`, grouped by what it controls, with its default, "
    "the range in the literature (the references are those of the class docstring, "
    "`help(MDShallowLandslider)`, and of `landlab_mdslide.soil_water`), and what changing "
    "it does. After the tables come small sensitivity runs: the factor of safety (FS) and "
    "the first time it falls below 1 against the water and strength keywords, the runout "
    "against the rheology keywords, and the cost against the block keywords.\n\n"
    "All keywords are SI except where the name says otherwise (`_mm_per_day`, `_deg`). "
    "Grid fields replace the keyword of the same quantity where they exist "
    "(`soil__density`, `soil__internal_friction_angle`, `soil__mode_total_cohesion`, "
    "`soil__saturated_hydraulic_conductivity` in m/day); the component warns once when "
    "their values differ from the keyword's.",
    *_guide_tables(),
    QUICK
    + """%matplotlib inline
import inspect
import time
import warnings
import matplotlib.pyplot as plt
import numpy as np
from landlab.components import FlowAccumulator
from landlab.plot import imshow_grid
from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.synthetic import hillslope_hollow, hollow_and_flanks

GUIDE_DEFAULTS = """
    + repr({k: d for _, k, d, *_ in GUIDE})
    + """
signature = inspect.signature(MDShallowLandslider.__init__)
keywords = {n: p.default for n, p in signature.parameters.items() if n not in ('self', 'grid')}
missing = sorted(set(keywords) - set(GUIDE_DEFAULTS))
stale = sorted(set(GUIDE_DEFAULTS) - set(keywords))
wrong = {k: (GUIDE_DEFAULTS[k], repr(v)) for k, v in keywords.items()
         if k in GUIDE_DEFAULTS and GUIDE_DEFAULTS[k] != repr(v)}
assert not (missing or stale or wrong), (missing, stale, wrong)
print(f'the tables above cover all {len(keywords)} keywords, with their defaults')""",
    "md:## Water and strength: FS at the hollow axis in a storm\n"
    "A small copy of the built-in hillslope (`hillslope_hollow(shape=(24, 14))`: 32° above "
    "the slope break, 2 m of soil in the hollow axis, 0.5 m on the flanks) gets 20 mm/h of "
    "rain for 24 h, in steps of 15 min. The component runs with `release='sources'` and no "
    "sources, so no blocks move and each run costs a fraction of a second. Each panel "
    "changes one keyword from its default. It shows the FS of the hollow axis, 180 m up "
    "the slope, and its legend gives the first hour at which FS falls below 1 anywhere "
    "(— : never).",
    """def small():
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
print(f'{sum(len(v) for v in SWEEPS.values())} runs in {SENSITIVITY_SECONDS:.1f} s')""",
    "md:What the panels show:\n\n"
    "- **`conductivity_m_per_s`** acts twice. Faster vertical drainage (τ = n z / K_s: "
    "22 h at 1e-5 m/s for 2 m of soil, 13 min at 1e-3) builds the water table sooner. Faster "
    "downslope flow (T = K_s z) takes it away. So the storm weakens the soil most at an "
    "intermediate conductivity: the FS minimum is not monotonic in K_s.\n"
    "- **`porosity`**: the same rain fills less of a more porous soil, so its water "
    "table is lower.\n"
    "- **`antecedent_recharge_mm_per_day`** starts the storm from a wet season's steady "
    "state. 2 mm/day already put the hollow axis below FS 1 before any rain falls.\n"
    "- **`cohesion_pa`, `friction_angle_deg`** shift the whole curve. 5 kPa of roots keep "
    "this 2 m hollow standing through the storm.\n"
    "- **`wet_friction_ratio`, `wetting_depth_m`** set how much and how fast wet soil loses "
    "friction (paper eq. 3). With the defaults that loss, not the water table, brings the "
    "first trigger in the first hours. With `wet_friction_ratio=1` only the pore pressure "
    "weakens the soil, and the trigger comes much later.\n"
    "- **`hydrology='paper'`** keeps all the water where it falls, as unsaturated water "
    "with no pore pressure: the friction loss is the same, but the water table's share "
    "of the weakening is missing.",
    "md:## Water that converges: FS maps against conductivity and routing\n"
    "`synthetic.hollow_and_flanks` has planar flanks and a hollow of *the same slope* (30°) "
    "and the same 1 m of soil, draining to a channel (the open nodes of the middle column). "
    "Only where the water goes tells them apart. The soil starts in the steady state of "
    "5 mm/day of recharge, for three conductivities and two flow routings. Top: the "
    "component's own D8 routing, with no flow fields on the grid. Bottom: Landlab's "
    "`FlowAccumulator(flow_director='MFD')` run on the grid first, whose "
    "`flow__receiver_proportions` the component then uses. With D8, the water of the "
    "amphitheatre above the channel head gathers along a few diagonal lines, a D8 "
    "artefact, and those fail first. Multiple-flow routing spreads it over the hollow. The "
    "wetter the soil (the lower K_s), the more of the slope falls below 1.",
    """fig, axes = plt.subplots(2, 3, figsize=(15, 10))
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
                    plot_name=f'{director}, K_s = {conductivity:g} m/s\\n'
                              f'FS (max 2): {(fs[grid.core_nodes] < 1).sum()} nodes below 1',
                    color_for_closed='k')""",
    "md:## Runout: the rheology keywords\n"
    "A mapped source of 3 × 3 cells (2 m of soil in the hollow axis, 500 m up a 32° slope) "
    "released on a longer hillslope whose foot is nearly flat (`gentle_deg=3`), for 60 "
    "steps of 10 s (`release='sources'`). L is the horizontal distance from the source's "
    "centroid to the deposit's, i.e. the centroids of `landslide__cumulative_erosion` and "
    "`landslide__cumulative_deposition`. Voellmy debris stops where the slope falls below "
    "about atan(μ): 5.7° at μ = 0.1. The paper's Coulomb law stops it near the slope break.",
    """def runout(**keywords):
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
ax.set_xlabel('runout L, source centroid to deposit centroid [m]');""",
    "md:`entrainment=True` makes the slide bulldoze the soil ahead of it: several times the "
    "source's volume moves, and the centroid of that larger mass travels a shorter distance.\n\n"
    "## Blocks, release and cost\n"
    "A storm of 20 mm/h for 4 h on the small hillslope, this time with slides "
    "(`release='unstable'`). `blocks_per_cell` halves the block spacing and the MD step "
    "together; `seed_fs` and `halo_cells` set how much soil gets blocks; "
    "`youngs_modulus_pa` sets the automatic MD step. The table gives the MD step, the nodes "
    "whose blocks moved (a finite `landslide__trigger_time`), the nodes failed and the wall "
    "time.",
    """def storm(**keywords):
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
    print(f'{label:28s} {dt:11.4f} {moved:7d} {failed:7d} {seconds:9.2f}')""",
    "md:### Runtime to expect\n"
    "Every run above takes well under a second: the grids are small and the slides short. "
    "The cost of the component is (moving blocks) × (MD steps while they move) × "
    "~100–250 ns per block and step. Static blocks waiting for their trigger cost almost "
    "nothing (a quiescent skip jumps to the trigger), and so does the soil water (a few "
    "array operations per step, plus the flow routing when the topography changed). It "
    "therefore grows with:\n\n"
    "- the number of blocks: `blocks_per_cell`² per seeded cell, and the seeded area "
    "(`seed_fs`, `halo_cells`);\n"
    "- the MD step, `0.05 √(ρ A / E)`: ∝ 1/`blocks_per_cell` and 1/√`youngs_modulus_pa`;\n"
    "- the seconds that slides keep moving: long runout (low `voellmy_mu`, high ξ), "
    "entrainment.\n\n"
    "The whole notebook takes 15–25 s on a 2-core machine, in CI and full (it runs the "
    "same either way).\n\n"
    "## What to try next\n"
    "- Any keyword on a catchment of your own (notebooks 03 and 05).\n"
    "- A probability of failure from an ensemble over the uncertain keywords "
    "(`landlab_mdslide.ensemble.run_ensemble`, notebook 04).\n"
    "- Grid fields instead of keywords for spatially varying soil "
    "(`soil__mode_total_cohesion`, `soil__saturated_hydraulic_conductivity`, ...).",
]


STORMS_INSIDE_YEARS = [
    "md:# 08 · Storms inside years: mixed time units\n\n"
    "Soil is made and moved over years to millennia; landslides happen in seconds to "
    "minutes, during storms of hours. This notebook couples the two on one grid, with "
    "three components that each keep their own time unit:\n\n"
    "| component | what it does | time step | rates |\n"
    "|---|---|---|---|\n"
    "| `PrecipitationDistribution` | draws storms and the dry spells between them | hours | "
    "`rainfall__flux` in mm/h, written *at grid* |\n"
    "| `ExponentialWeatherer` + `DepthDependentDiffuser` | make soil from bedrock and "
    "creep it downslope | years | `soil_production__rate` in m/yr, `soil__flux` in m²/yr |\n"
    "| `MDShallowLandslider` | soil water, factor of safety, slides | seconds | reads "
    "`rainfall__flux` (mm/h) at grid |\n\n"
    "The loop reads the storm/dry-spell sequence from `PrecipitationDistribution` (in hours). "
    "It steps the landslider through every storm hour *and* every dry spell in seconds, so "
    "the soil drains between storms. During each dry spell it runs the soil components in "
    "steps of at most one year. The three model clocks (hours, years, seconds) must agree at "
    "the end, and the soil volume is booked: what the weathering made, what creep carried out "
    "of the grid, and what slides carried out must add up to the change in the soil on the "
    "grid.\n\n"
    "The grid has `bedrock__elevation`, so the landslider moves `topographic__elevation` "
    "with the soil (`update_topography` defaults to True). `DepthDependentDiffuser` rebuilds "
    "`soil__depth` as elevation minus bedrock, so without it the diffuser would put back the "
    "soil the slides moved.",
    QUICK
    + """%matplotlib inline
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
SOIL_DT_YR = 1.0                     # longest step of the soil components, years""",
    "md:## The landscape and the components\n"
    "The built-in hillslope (40 × 24 nodes of 10 m: 32° above the break, 12° below, a "
    "hollow whose soil thickens from 0.5 m to 2 m in its axis), with bedrock at elevation "
    "minus soil. Parameters, with units:\n\n"
    "- `ExponentialWeatherer`: soil production `P0 exp(-H / H*)` with P0 = 2e-4 m/yr on bare "
    "rock and H* = 0.5 m (rates measured with cosmogenic nuclides are tens to hundreds of m "
    "per million years);\n"
    "- `DepthDependentDiffuser`: soil flux `K S H* (1 − exp(−H / H*))` with the transport "
    "velocity K = 0.01 m/yr and the same H* (S the slope, m/m);\n"
    "- `PrecipitationDistribution`: storms of 12 h and 60 mm on average (exponential laws), "
    "dry spells of 3 years on average, `delta_t=1` (storms are handed out in hourly "
    "pieces), over `total_t` = the run's length in hours;\n"
    "- `MDShallowLandslider`: its defaults (φ = 32°, c = 2 kPa, K_s = 1e-5 m/s, porosity 0.4).",
    """grid = hillslope_hollow()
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
SOIL_START = soil.copy()""",
    "md:## Booking the soil\n"
    "The soil on the core nodes changes by production (bedrock turned into soil), by creep "
    "across the open lower edge, and by slides across it (`slider.exported_volume`). "
    "`DepthDependentDiffuser` also clamps negative soil depths to 0, which would add soil "
    "where creep took more than there was, so that is booked too. Creep out of the grid is "
    "the diffuser's `soil__flux` (m²/yr, along each link) on the active links between core "
    "and boundary nodes, times the face width (m) and the step (yr).",
    """is_core = np.zeros(grid.number_of_nodes, dtype=bool)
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
        book['clamp'] += (soil[CORE] - (before + dt_yr * (production - divergence))).sum() * CELL""",
    "md:## The loop: hours, years and seconds\n"
    "Every interval that `PrecipitationDistribution` yields is `(duration in hours, "
    "intensity in mm/h)`. A storm comes in pieces of at most one hour, a dry spell in one "
    "piece with intensity 0, and the generator writes the intensity to "
    "`grid.at_grid['rainfall__flux']` itself. The landslider steps `duration × 3600` "
    "seconds every time; after a dry spell's step the soil components run "
    "`duration / 8766` years. The loop records each storm, the soil map after the first "
    "storm that moved soil, and the soil volume over time.",
    """book = {'production': 0.0, 'creep out': 0.0, 'clamp': 0.0}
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
assert np.isclose(slider.time, YEARS * HOURS_PER_YEAR * SECONDS_PER_HOUR)""",
    "md:## The soil volume, booked",
    """volume_end = soil[CORE].sum() * CELL
booked = book['production'] - book['creep out'] + book['clamp'] - slider.exported_volume
rows = [('soil on the grid at the start', VOLUME_START), ('+ produced from bedrock', book['production']),
        ('- crept out through the open edge', -book['creep out']),
        ('+ added by the diffuser clamping depths at 0', book['clamp']),
        ('- carried out by slides', -slider.exported_volume),
        ('= booked at the end', VOLUME_START + booked), ('soil on the grid at the end', volume_end)]
for label, value in rows:
    print(f'{label:46s} {value:12.3f} m3')
print(f'difference {volume_end - VOLUME_START - booked:.2e} m3 '
      f'({(volume_end - VOLUME_START - booked) / VOLUME_START:.1e} of the soil)')""",
    "md:## The storms\n"
    "Each storm's rain, and the soil its slides moved. That is the sum over the storm's steps "
    "of the *per-step* `landslide__erosion`, together with the drainage step after it; "
    "`landslide__cumulative_erosion` would give the net change since the start. Most storms "
    "move nothing. A storm that brings more water than the soil's friction can take "
    "strips the steep thick soil, and the same soil cannot fail again until production has "
    "rebuilt it.",
    """print(f'{"year":>7s} {"rain [mm]":>9s} {"hours":>6s} {"peak [mm/h]":>11s} '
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
axes[1].set_xlabel('years');""",
    "md:## The soil map evolving\n"
    "The soil at the start, after the first storm with slides, and at the end; then the net "
    "change that slides made (cumulative fields) and the change by everything else "
    "(production and creep).",
    """slides = (grid.at_node['landslide__cumulative_deposition']
          - grid.at_node['landslide__cumulative_erosion'])
others = soil - SOIL_START - slides
SOIL = {'cmap': 'YlOrBr', 'vmin': 0, 'vmax': 2.5}
panels = [(SOIL_START, 'soil depth [m]\\nat the start', SOIL)]
if first_slide is not None:
    panels.append((first_slide[1], f'soil depth [m]\\nafter the storm of year {first_slide[0]:.0f}',
                   SOIL))
panels.append((soil.copy(), f'soil depth [m]\\nat year {YEARS:.0f}', SOIL))
limit = max(np.abs(slides).max(), 1e-3)
panels.append((slides, 'change by slides [m]\\n(cumulative fields)',
               {'cmap': 'RdBu', 'vmin': -limit, 'vmax': limit}))
limit = max(np.abs(others[CORE]).max(), 1e-6)
panels.append((others, 'change by production\\nand creep [m]',
               {'cmap': 'PuOr', 'vmin': -limit, 'vmax': limit}))
fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 6))
for ax, (values, label, kw) in zip(axes, panels):
    plt.sca(ax)
    imshow_grid(grid, values, plot_name=label, color_for_closed='k', **kw)""",
    "md:## What this shows\n"
    "- **Three clocks, one time.** The storm generator counts hours, the soil components "
    "years, the landslider seconds. The asserts check that they end at the same model time, "
    "to round-off. A slip of units (a step of years given to the landslider as seconds, or "
    "mm/h read as m/s) would break them at once.\n"
    "- **The soil is booked to round-off.** Production, creep out of the grid, the "
    "diffuser's clamp and the slides' export add up to the change of the soil on the grid. "
    "The landslider conserves soil exactly, and what the other components change between "
    "its steps it takes in at its next step.\n"
    "- **Slides and soil production work on different time scales.** The first big storm "
    "strips the steep slope (32°, up to 2 m of soil) and sends the debris to the foot and out "
    "of the grid. Production at 2e-4 m/yr on bare rock needs millennia to rebuild a metre of "
    "soil, so later storms find little to move, even storms of nearly a metre of rain. Over "
    "the full 1000 years the production and creep map shows the stripped slope growing its "
    "first decimetres of soil back, while creep smooths the lumpy deposit that the blocks "
    "left at the foot.\n\n"
    "### Runtime to expect\n"
    "The printed wall time is the loop's. Steps without moving blocks (dry spells, most "
    "storms) cost milliseconds: the soil water, the flow routing (made again whenever the "
    "topography changed), and a quiescent skip over static blocks. The cost is in the few "
    "storms whose slides move. It is (moving blocks) × (MD steps while they move) × "
    "~100–250 ns, so it grows with the number of blocks (the failing area × "
    "`blocks_per_cell`²), a smaller MD step and the seconds of sliding (long runout). The "
    "soil components cost little per year on this grid. CI runs the first 40 years "
    "(about 5 s for the notebook); the full 1000 years take about 30 s on a 2-core machine, "
    "most of it in the landslider's 350 storms and dry spells.\n\n"
    "### What to try next\n"
    "- Stronger roots (`cohesion_pa=5000`): does the hollow axis fail alone, and refill "
    "between events (the hollow cycle of infilling and evacuation)?\n"
    "- A wet climate: `mean_storm_depth=120`, or `antecedent_recharge_mm_per_day` for a "
    "wet season.\n"
    "- Faster creep (`soil_transport_velocity=0.1`) to fill the scars from the sides.\n"
    "- A catchment grown by Landlab (notebook 05) instead of the hillslope.",
]


def _execute(path, timeout_s=1800):
    """Run a written notebook in place (its directory as the working directory)."""
    from nbclient import NotebookClient

    nb = nbf.read(path, as_version=4)
    NotebookClient(
        nb,
        timeout=timeout_s,
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
    ).execute()
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = _settled(cell.outputs)
    nb.metadata.pop("widgets", None)
    nbf.write(nb, path)


def _settled(outputs):
    """The outputs a reader should see: progress bars (tqdm's widgets, gone when a step
    ends) dropped, and the printed lines they split joined again."""
    kept = []
    for out in outputs:
        if "application/vnd.jupyter.widget-view+json" in out.get("data", {}):
            continue
        last = kept[-1] if kept else None
        if (
            last is not None
            and out.output_type == last.output_type == "stream"
            and out.name == last.name
        ):
            last.text += out.text
        else:
            kept.append(out)
    return kept


if __name__ == "__main__":  # importing (e.g. by pytest) must not rewrite them
    args = sys.argv[1:]
    execute = "--execute" in args
    ONLY.update(a for a in args if a != "--execute")
    _write_all()
    if ONLY and not WRITTEN:
        sys.exit(f"no notebook called {sorted(ONLY)}")
    if execute:
        for path in WRITTEN:
            print(f"executing {path.name}", flush=True)
            _execute(path)
