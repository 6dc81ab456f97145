"""Write the notebooks from the cells below (run once; the .ipynb files are committed).

    python notebooks/_build_notebooks.py && jupyter nbconvert --to notebook --execute --inplace notebooks/0*.ipynb
"""

import pathlib

import nbformat as nbf

HERE = pathlib.Path(__file__).parent
QUICK = (
    "import os\n"
    "QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook\n"
)


def notebook(name, cells):
    nb = nbf.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [nbf.v4.new_markdown_cell(c[3:]) if c.startswith("md:") else
                nbf.v4.new_code_cell(c) for c in cells]
    nbf.write(nb, HERE / name)


def _write_all():
    notebook("01_paper_model.ipynb", [
        "md:# 01 · The paper's block model\n\nThe 2D molecular-dynamics model of Martelloni, "
        "Bagnoli and Massaro with no grid: a 60 × 20 lattice of blocks on a 30° slope, wetted by "
        "uniform rain. Equations and the paper's corrected typos: `docs/model.md`.",
        QUICK + "%matplotlib inline\nimport matplotlib.pyplot as plt\nimport numpy as np\n"
        "from landlab_mdslide import analysis as an, plot\n"
        "from landlab_mdslide.md import PAPER, BlockModel\n"
        "STEPS = 3000 if QUICK else 12000\nPAPER",
        "md:## Triggering times\nThe analytic triggering time (corrected eq. int4) against slope "
        "for several cohesions, and the map of when each block first moved in a run.",
        "fig, axes = plt.subplots(1, 2, figsize=(12, 4))\n"
        "plot.plot_trigger_time_vs_slope(PAPER.replace(friction_sd=0.0, cohesion_sd=0.0),\n"
        "                                [0.0, 0.05, 0.1, 0.2], ax=axes[0])\n"
        "runs = {}\nfor mu in (0.05, 0.01, 0.0):\n"
        "    model = BlockModel.lattice(60, 20, PAPER.replace(viscosity=mu), seed=0)\n"
        "    runs[mu] = (model, model.run(STEPS, record_every=10))\n"
        "plot.plot_trigger_times(runs[0.01][1], ax=axes[1])\n"
        "first = np.nanmin(runs[0.01][0].trigger_time) / PAPER.dt\n"
        "print(f'first trigger at step {first:.0f}')",
        "md:## Static (red) and moving (green) blocks",
        "ds = runs[0.0][1]\nfig, axes = plt.subplots(2, 1, figsize=(11, 7))\n"
        "plot.plot_blocks(ds, time_index=len(ds.time) // 3, ax=axes[0], size=4)\n"
        "plot.plot_blocks(ds, time_index=-1, ax=axes[1], size=4)",
        "md:## Mean velocity at the three viscosities",
        "fig, ax = plt.subplots(figsize=(9, 4))\nfor mu, (model, ds) in runs.items():\n"
        "    plot.plot_mean_velocity(ds, ax=ax, label=f'mu = {mu}')\nax.legend()",
        "md:## Kinetic-energy increments and their fits\nPer-step increments need a record of "
        "every step: a shorter run at μ = 0.",
        "model = BlockModel.lattice(60, 20, PAPER.replace(viscosity=0.0), seed=0)\n"
        "every = model.run(STEPS // 2, record_every=1)\n"
        "inc = np.abs(an.kinetic_energy_increments(every).values)\ninc = inc[inc > 1e-6 * inc.max()]\n"
        "fig, axes = plt.subplots(1, 2, figsize=(12, 4))\n"
        "for ax, kind in zip(axes, ('lognormal', 'power_law')):\n"
        "    plot.plot_distribution(an.fit_distribution(inc, kind), ax=ax)",
        "md:## Inverse-velocity forecast (Fukuzono)",
        "speed = an.mean_moving_speed(every).values\nt = every.time.values\n"
        "window = (0.4 * t[-1], 0.9 * t[-1])\n"
        "forecast = an.inverse_velocity_forecast(t, speed, alpha=2.0, window=window)\n"
        "plot.plot_inverse_velocity(forecast, t, speed)\n"
        "print(f'forecast failure time {forecast.t_failure:.1f} ± {forecast.t_failure_sd:.1f}')",
    ])

    notebook("02_storm_on_a_hillslope.ipynb", [
        "md:# 02 · A storm on a hillslope\n\n`MDShallowLandslider` on the built-in hillslope "
        "with a convergent hollow, with rain from `PrecipitationDistribution` infiltrating "
        "through `SoilInfiltrationGreenAmpt`, beside Landlab's `LandslideProbability`.",
        QUICK + "%matplotlib inline\nimport matplotlib.pyplot as plt\nimport numpy as np\n"
        "from landlab.components import (LandslideProbability, PrecipitationDistribution,\n"
        "                                SoilInfiltrationGreenAmpt)\nfrom landlab.plot import imshow_grid\n"
        "from landlab_mdslide import MDShallowLandslider\n"
        "from landlab_mdslide.synthetic import hillslope_hollow\n"
        "grid = hillslope_hollow()\n"
        "grid.add_full('surface_water__depth', 1e-8, at='node')\n"
        "grid.add_full('soil_water_infiltration__depth', 1e-6, at='node')\n"
        "infiltrate = SoilInfiltrationGreenAmpt(grid, hydraulic_conductivity=2e-5)\n"
        "slider = MDShallowLandslider(grid, update_topography=True)\n"
        "storms = PrecipitationDistribution(grid, mean_storm_duration=6.0,\n"
        "    mean_interstorm_duration=12.0, mean_storm_depth=120.0,\n"
        "    total_t=24.0 if QUICK else 48.0, random_seed=3)",
        "md:## Run: each storm and dry spell, in one-hour steps",
        "snapshots = []\nhours = 0.0\n"
        "for duration_h, intensity in storms.yield_storm_interstorm_duration_intensity():\n"
        "    for _ in range(max(1, int(round(duration_h)))):\n"
        "        grid.at_node['surface_water__depth'] += intensity * 1e-3  # mm in an hour\n"
        "        with np.errstate(divide='ignore', invalid='ignore'):\n"
        "            infiltrate.run_one_step(3600.0)\n"
        "        slider.run_one_step(3600.0)\n"
        "        hours += 1\n"
        "        snapshots.append((hours, grid.at_node['landslide__factor_of_safety'].copy()))\n"
        "failed = grid.at_node['landslide__failed']\n"
        "print(f'{hours:.0f} h: {failed.sum()} nodes failed, exported {slider.exported_volume:.0f} m3')",
        "md:## Maps",
        "fig, axes = plt.subplots(1, 4, figsize=(16, 5))\n"
        "change = grid.at_node['landslide__deposition'] - grid.at_node['landslide__erosion']\n"
        "for ax, (values, label) in zip(axes, [\n"
        "        (np.minimum(grid.at_node['landslide__factor_of_safety'], 3), 'FS (capped at 3)'),\n"
        "        (grid.at_node['landslide__trigger_time'] / 3600, 'trigger time [h]'),\n"
        "        (grid.at_node['landslide__displacement'], 'displacement [m]'),\n"
        "        (change, 'deposition - erosion [m]')]):\n"
        "    plt.sca(ax)\n    imshow_grid(grid, np.ma.masked_invalid(values), plot_name=label)",
        "md:## FS over time at the hollow axis",
        "axis = grid.number_of_node_columns // 2 + 30 * grid.number_of_node_columns\n"
        "plt.plot([h for h, _ in snapshots], [fs[axis] for _, fs in snapshots])\n"
        "plt.xlabel('hours'); plt.ylabel('factor of safety at the hollow axis')",
        "md:## Side by side with `LandslideProbability`",
        "from landlab_mdslide import coupling as cp\nfresh = hillslope_hollow()\n"
        "slope = np.hypot(*cp.surface_gradient(fresh.shape, fresh.dx, fresh.dy,\n"
        "                                      fresh.at_node['topographic__elevation']))\n"
        "fresh.add_field('topographic__slope', slope, at='node')\n"
        "for name, value in [('soil__density', 1800.0), ('soil__internal_friction_angle', 32.0),\n"
        "        ('soil__mode_total_cohesion', 2000.0), ('soil__minimum_total_cohesion', 1500.0),\n"
        "        ('soil__maximum_total_cohesion', 2500.0),\n"
        "        ('soil__saturated_hydraulic_conductivity', 0.5), ('soil__transmissivity', 0.5),\n"
        "        ('topographic__specific_contributing_area', 50.0)]:\n"
        "    fresh.add_full(name, value, at='node')\n"
        "fresh.add_field('soil__thickness', fresh.at_node['soil__depth'].copy(), at='node')\n"
        "LandslideProbability(fresh, number_of_iterations=50, seed=0,\n"
        "    groundwater__recharge_min_value=50.0, groundwater__recharge_max_value=100.0\n"
        "    ).calculate_landslide_probability()\n"
        "fig, axes = plt.subplots(1, 2, figsize=(9, 5))\nplt.sca(axes[0])\n"
        "imshow_grid(fresh, fresh.at_node['landslide__probability_of_failure'], plot_name='P(failure)')\n"
        "plt.sca(axes[1])\nimshow_grid(grid, failed.astype(float), plot_name='failed (MD)')",
    ])

    notebook("03_your_dem.ipynb", [
        "md:# 03 · Your DEM\n\nSet `DEM_PATH` to an ESRI ASCII DEM of yours; by default the "
        "notebook writes a synthetic one (a 34° planar slope over a gentle valley floor). Then "
        "set soil and storm, run, plot, and re-run a mapped source area via `mass__wasting_id`.",
        QUICK + "%matplotlib inline\nimport pathlib, tempfile\nimport matplotlib.pyplot as plt\n"
        "import numpy as np\nfrom landlab import RasterModelGrid\nfrom landlab.io import esri_ascii\n"
        "from landlab.plot import imshow_grid\nfrom landlab_mdslide import MDShallowLandslider, jobs\n"
        "DEM_PATH = None  # e.g. 'my_dem.asc'\n"
        "if DEM_PATH is None:\n"
        "    demo = RasterModelGrid((30, 16), xy_spacing=10.0)\n"
        "    y = demo.y_of_node\n"
        "    z = np.where(y > 100, (y - 100) * np.tan(np.radians(34)), 0) + 0.1 * y\n"
        "    demo.add_field('topographic__elevation', z, at='node')\n"
        "    DEM_PATH = pathlib.Path(tempfile.mkdtemp()) / 'demo.asc'\n"
        "    DEM_PATH.write_text(esri_ascii.dump(demo, name='topographic__elevation'))\n"
        "grid = jobs.load_dem(DEM_PATH, soil_depth_m=1.0)\ngrid",
        "md:## Soil and storm, then run",
        "slider, fields = jobs.run_storm(grid, rain_mm_per_hr=30.0,\n"
        "                                storm_hours=3 if QUICK else 6, dry_hours=1, progress=False)\n"
        "print('\\n'.join(jobs.summarise(grid, slider, fields)))",
        "fig, axes = plt.subplots(1, 2, figsize=(10, 6))\nplt.sca(axes[0])\n"
        "imshow_grid(grid, grid.at_node['landslide__displacement'], plot_name='displacement [m]')\n"
        "plt.sca(axes[1])\nchange = grid.at_node['landslide__deposition'] - grid.at_node['landslide__erosion']\n"
        "imshow_grid(grid, change, plot_name='deposition - erosion [m]', cmap='RdBu')",
        "md:## Re-run a mapped landslide\nNodes with `mass__wasting_id > 0` are released as given "
        "source areas (cohesion and static excess removed); the block model computes the runout.",
        "grid = jobs.load_dem(DEM_PATH, soil_depth_m=1.0)\n"
        "ids = grid.add_zeros('mass__wasting_id', at='node', dtype=int)\n"
        "source = (grid.y_of_node > 180) & (grid.y_of_node < 240) & (abs(grid.x_of_node - 75) < 30)\n"
        "ids[source] = 1\nslider = MDShallowLandslider(grid)\nslider.run_one_step(600.0)\n"
        "plt.figure(figsize=(5, 6))\n"
        "imshow_grid(grid, grid.at_node['landslide__deposition'] - grid.at_node['landslide__erosion'],\n"
        "            plot_name='mapped source: deposition - erosion [m]', cmap='RdBu')\n"
        "print(grid.at_node['landslide__failed'].sum(), 'nodes failed')",
    ])

    notebook("04_ensembles.ipynb", [
        "md:# 04 · Ensembles on a LocalCluster\n\nA sweep over viscosity and seeds of the rough "
        "surface, run as Dask tasks (`docs/scale-out.md`).",
        QUICK + "%matplotlib inline\nimport matplotlib.pyplot as plt\nimport numpy as np\n"
        "from dask.distributed import Client, LocalCluster\n"
        "from landlab_mdslide.ensemble import run_ensemble\nfrom landlab_mdslide.md import PAPER\n"
        "viscosities = [0.05, 0.01, 0.0]\nseeds = [0, 1] if QUICK else [0, 1, 2, 3]\n"
        "params = [PAPER.replace(viscosity=v) for v in viscosities for _ in seeds]\n"
        "member_seeds = [s for _ in viscosities for s in seeds]",
        "with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \\\n"
        "        Client(cluster) as client:\n"
        "    ens = run_ensemble(params, member_seeds, nx=40, ny=15,\n"
        "                       n_steps=1500 if QUICK else 6000, record_every=20, client=client)\n"
        "ens",
        "md:## What the sweep shows\nThe first trigger depends on the surface (seed), not on the "
        "viscosity (nothing moves before it); the later motion does.",
        "first = ens.trigger_time.min('block') / PAPER.dt\n"
        "moved = ens.trigger_time.notnull().mean('block')\nspeed = ens.com_shift.isel(time=-1)\n"
        "fig, axes = plt.subplots(1, 3, figsize=(14, 4))\n"
        "for ax, values, label in zip(axes, (first, moved, speed),\n"
        "        ('first trigger [steps]', 'fraction moved', 'centre-of-mass shift at the end')):\n"
        "    ax.scatter(ens.viscosity, values, c=ens.seed, cmap='viridis')\n"
        "    ax.set_xlabel('viscosity'); ax.set_ylabel(label)",
    ])


if __name__ == "__main__":  # importing (e.g. by pytest) must not rewrite them
    _write_all()
