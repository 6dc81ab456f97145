"""Real terrain: MDShallowLandslider on the Mt. St. Helens DEM and a 1000 x 1000 catchment.

Cases (``--cases``, default all four; ``a``/``b``/``c``/``d`` work as aliases):

* ``sources`` (a): the Mt. St. Helens 2021 landslide, released from its mapped source
  (``landslide_polygon.asc`` -> ``mass__wasting_id`` = 1 on the core nodes inside it) on the
  pre-failure DEM with 1.2 m of soil everywhere (``load_dem``), ``release="sources"``,
  ``update_topography=True``, 60 steps of 10 s. Also: cells whose elevation changed by more
  than 1 cm, the volume exported, the H/L travel angle (highest source node minus lowest node
  with more than 1 cm of deposition, over the horizontal distance between the two) and, for
  context only (nothing is calibrated), the cells the observed ``DEM_of_Difference.asc``
  changed by more than 0.5 m.
* ``storm`` (b): the same DEM under 6 hours of 20 mm/h (hourly steps), ``release=
  "unstable"``, the soil thinned on steep slopes (:data:`HELENS_SOIL`). Also the deposits:
  the thickest on a node, the nodes with more than 5 m, and the steepest drop of the
  surface from a node with more than 1 m to a neighbour (D8).
* ``drain`` (d): the same DEM and soil, 4 h of 15 mm/h (:data:`HELENS_SHOWER`) and then a
  dry spell: 5 days in hourly steps, in one step, and in one step without the hydrology's
  sub-steps (``hydrology_substep_s=None``), and a dry year in one step with and without
  them. The nodes failed after the rain and at the end of each run.
* ``synthetic`` (c): a 1000 x 1000 ridge-and-valley catchment of 10 m cells
  (:func:`landlab_mdslide.synthetic.ridge_and_valley` with :data:`SYNTHETIC_TERRAIN`) under
  :data:`SYNTHETIC_STORM`, serially and again with ``client=`` on a 2-worker
  ``LocalCluster(n_workers=2, threads_per_worker=1, processes=True)``; the two runs must give
  the same fields to the bit. ``--quick`` makes it 300 x 300.

The Mt. St. Helens rasters are read at run time from ``../shared/data/mt_st_helens_2021``
relative to the repository root (or ``--data``); cases a and b are skipped, saying so, when
the folder is absent.

Per case: the wall time of the run (component construction and all steps; loading the grid
is reported apart), with the CPU time of this process and the 1-minute load average before
and after (they tell whether other work shared the cores); the most blocks active at once
(summed over the patches, looked at before every burst round) and the blocks seeded in all;
the particle-steps; the wall time spent in the block-model bursts and in the soil water's
flow routing (the rest is the component's other work on the grid: screening, seeding,
writing back); and the peak memory: the ``tracemalloc`` peak of the case, grid included, and
the process's peak resident set (``getrusage`` ``ru_maxrss``, the whole process so far; for
the cluster run, the largest worker's too). tracemalloc slows Python-heavy work (Landlab's
MFD routing several times over): ``--no-tracemalloc`` times without it (no peak then), and
``--flow-director`` passes the component's ``flow_director`` (default its own, MFD).

Particle-steps are measured, not estimated: the component's ``_run_bursts``,
``_seed_groups`` and ``_entrain`` are wrapped on the instance (its code is untouched), and
each burst adds (block-model steps advanced) x (blocks of that patch). That count includes
the steps that the quiescent skip crosses without computing them. In the serial runs the
steps it crossed in its search before each burst are counted too (``skipped``), so
``advanced - skipped`` bounds the computed particle-steps from above. Numba's kernels are
loaded by a small run before any clock starts.

    python benchmarks/bench_terrain.py                    # table
    python benchmarks/bench_terrain.py --json out.json    # table and JSON
    python benchmarks/bench_terrain.py --cases a b --quick
    python benchmarks/bench_terrain.py --cases c --no-tracemalloc --flow-director D8
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import platform
import resource
import subprocess
import sys
import time
import tracemalloc
import warnings

import numpy as np

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.md import BlockModel

ROOT = pathlib.Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "mt_st_helens_2021"
CASES = ("sources", "storm", "synthetic", "drain")
ALIASES = {"a": "sources", "b": "storm", "c": "synthetic", "d": "drain"}

#: Case b's soil: 1.2 m up to 20 degrees, thinning linearly in tan(slope) to 0.3 m at 45
#: degrees and steeper (Saulnier et al. 1997, ``terrain.thinned_soil_depth``).
HELENS_SOIL = dict(depth_max_m=1.2, depth_min_m=0.3, slope_min_deg=20.0, slope_max_deg=45.0)
HELENS_STORM = dict(rain_mm_per_hr=20.0, hours=6)
#: Case d's shower, before its dry spells.
HELENS_SHOWER = dict(rain_mm_per_hr=15.0, hours=4)
#: Case c's landscape (keywords of ``ridge_and_valley``) and storm.
SYNTHETIC_TERRAIN = dict(
    spacing=10.0, soil_max_m=1.5, soil_min_m=0.5, thin_from_deg=20.0, thin_to_deg=50.0
)
SYNTHETIC_STORM = dict(rain_mm_per_hr=5.0, hours=6)


# ------------------------------------------------------------------------ measuring


#: Set by ``main``: trace memory (``--no-tracemalloc`` clears it), and component keywords
#: every case adds (``--flow-director``).
SETTINGS = {"trace_memory": True, "component": {}}


class Probe:
    """Blocks and particle-steps of one component, from wrappers set on the instance."""

    def __init__(self, slider):
        self.slider = slider
        self.max_blocks = 0
        self.seeded = 0
        self.advanced = 0  # particle-steps: block-model steps advanced x blocks
        self.skipped = 0  # of which crossed by the quiescent search before a burst (serial)
        self.bursts = 0
        self.rounds = 0
        self.burst_s = 0.0  # wall time inside the bursts (serial: the block model itself)
        self.routing_s = 0.0  # wall time in the soil water's flow routing
        self.largest_sliding = None  # state of the largest patch seen with half its blocks moving
        self.exact = all(
            hasattr(slider, name)
            for name in ("_run_bursts", "_seed_groups", "_entrain", "state", "_routing_now")
        )
        if self.exact:
            self._wrap()

    def _wrap(self):
        slider = self.slider
        run_bursts, seed_groups, entrain = (
            slider._run_bursts,
            slider._seed_groups,
            slider._entrain,
        )

        def counted_bursts(jobs, bar=None):
            self.max_blocks = max(self.max_blocks, slider.n_blocks)
            self._keep_largest_sliding([patch.model for patch, *_ in jobs])
            before = [(patch.model.step, patch.model.n_blocks) for patch, *_ in jobs]
            start = time.perf_counter()
            run_bursts(jobs, bar)
            self.burst_s += time.perf_counter() - start
            for (patch, *_), (step, n) in zip(jobs, before, strict=True):
                self.advanced += (patch.model.step - step) * n
            self.bursts += len(jobs)
            self.rounds += 1

        def counted(method):
            def wrapper(*args, **kwargs):
                before = slider.n_blocks
                out = method(*args, **kwargs)
                self.seeded += slider.n_blocks - before
                self.max_blocks = max(self.max_blocks, slider.n_blocks)
                return out

            return wrapper

        routing_now = slider._routing_now

        def timed_routing():
            start = time.perf_counter()
            out = routing_now()
            self.routing_s += time.perf_counter() - start
            return out

        slider._run_bursts = counted_bursts
        slider._routing_now = timed_routing
        slider._seed_groups = counted(seed_groups)
        slider._entrain = counted(entrain)

    def _keep_largest_sliding(self, models):
        best = 0 if self.largest_sliding is None else self.largest_sliding.sizes["block"]
        for model in models:
            if model.n_blocks > best and 2 * model.moving_flags.sum() >= model.n_blocks:
                self.largest_sliding, best = model.state(), model.n_blocks

    def run_one_step(self, dt):
        if self.exact:
            self.slider.run_one_step(dt)
            return
        # fallback (the component's internals changed): blocks seen after the step only,
        # particle-steps as an upper-bound estimate of every block moving all the time
        before = self.slider.n_blocks
        self.slider.run_one_step(dt)
        blocks = max(before, self.slider.n_blocks)
        self.max_blocks = max(self.max_blocks, blocks)
        self.advanced += int(blocks * dt / self.slider.md_dt_s)

    def summary(self):
        return {
            "max_blocks": int(self.max_blocks),
            "seeded_blocks": int(self.seeded) if self.exact else None,
            "particle_steps": int(self.advanced),
            "particle_steps_how": "measured per burst" if self.exact else "estimated upper bound",
            "skipped_particle_steps": int(self.skipped),
            "bursts": self.bursts,
            "burst_rounds": self.rounds,
            "burst_s": self.burst_s if self.exact else None,
            "routing_s": self.routing_s if self.exact else None,
        }


def patch_steps(state, n_steps=400):
    """Time ``n_steps`` block-model steps of a saved patch, and count its list rebuilds.

    The patch of a real storm: walls, outlets, contacts, dashpots and breaking bonds, the
    grid component's kernel load (``bench_md.py`` times the paper's lattice). Rebuilds are
    counted on a second copy stepped one step at a time (the same bits): a step that ends
    with the list's drift bound at 0 rebuilt it.
    """
    model = BlockModel.from_state(state)
    start = time.perf_counter()
    model.advance(n_steps)
    seconds = time.perf_counter() - start
    model = BlockModel.from_state(state)
    rebuilds = 0
    for _ in range(n_steps):
        model.advance(1)
        rebuilds += int(model._ledger.drift[0] == 0.0 and model.moving_flags.any())
    return {
        "patch_blocks": int(state.sizes["block"]),
        "patch_steps": n_steps,
        "patch_ns_per_block_step": 1e9 * seconds / n_steps / state.sizes["block"],
        "patch_rebuilds": rebuilds,
    }


class QuietCounter:
    """Counts the particle-steps ``BlockModel.quiet_steps`` lets a burst cross at once
    (in this process only: serial runs)."""

    def __init__(self):
        self.probe = None

    def __enter__(self):
        original = BlockModel.quiet_steps
        counter = self

        def quiet_steps(model, n_max):
            steps = original(model, n_max)
            if counter.probe is not None:
                counter.probe.skipped += steps * model.n_blocks
            return steps

        self._original = original
        BlockModel.quiet_steps = quiet_steps
        return self

    def __exit__(self, *exc):
        BlockModel.quiet_steps = self._original


def maxrss_mib():
    """Peak resident set of this process so far, MiB (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def run_case(build, steps, **component_kwargs):
    """Build the grid, make the component, run ``steps`` (a list of ``(dt, before)``, where
    ``before(grid)`` sets the forcing); time, memory and probe figures plus the grid, and
    the state of the largest patch seen sliding (half its blocks moving; None: none)."""
    component_kwargs = {**SETTINGS["component"], **component_kwargs}
    with QuietCounter() as quiet:
        return _run_case(
            build, steps, None if component_kwargs.get("client") else quiet, **component_kwargs
        )


def _run_case(build, steps, quiet, **component_kwargs):
    trace = SETTINGS["trace_memory"]
    if trace:
        tracemalloc.start()
    start = time.perf_counter()
    grid = build()
    setup_s = time.perf_counter() - start
    start, cpu, load = time.perf_counter(), time.process_time(), os.getloadavg()[0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        slider = MDShallowLandslider(grid, **component_kwargs)
        probe = Probe(slider)
        if quiet is not None:
            quiet.probe = probe
        z0 = grid.at_node["topographic__elevation"].copy()
        for dt, before in steps:
            before(grid)
            probe.run_one_step(dt)
    run_s, cpu_s = time.perf_counter() - start, time.process_time() - cpu
    peak = tracemalloc.get_traced_memory()[1] if trace else None
    if trace:
        tracemalloc.stop()
    if quiet is not None:
        quiet.probe = None
    figures = {
        "setup_s": setup_s,
        "run_s": run_s,
        "cpu_s": cpu_s,
        "md_dt_s": slider.md_dt_s,
        "load_avg_1min": [load, os.getloadavg()[0]],
        "nodes": int(grid.number_of_nodes),
        "core_nodes": int(grid.core_nodes.size),
        "tracemalloc_peak_mib": None if peak is None else peak / 2**20,
        "component_options": dict(SETTINGS["component"]),
        "maxrss_mib": maxrss_mib(),
        "exported_m3": float(slider.exported_volume),
        "warnings": sorted({str(w.message)[:160] for w in caught}),
        **probe.summary(),
    }
    return grid, slider, z0, figures, probe.largest_sliding


def moved_m3(grid):
    return float(grid.at_node["landslide__cumulative_erosion"].sum() * grid.dx * grid.dy)


def failed_cells(grid):
    return int(grid.at_node["landslide__failed"][grid.core_nodes].sum())


# ------------------------------------------------------------------------ cases


def _read_asc(path):
    from landlab.io import esri_ascii

    grid = esri_ascii.loads(pathlib.Path(path).read_text(), name="v", at="node")
    return grid.at_node["v"]


def helens_missing(data):
    names = ("pre_runout_DEM.asc", "landslide_polygon.asc", "DEM_of_Difference.asc")
    missing = [n for n in names if not (data / n).exists()]
    return missing


def case_sources(data):
    """(a) Mapped-source release, 60 x 10 s, topography updated."""
    from landlab_mdslide.jobs import load_dem

    def build():
        grid = load_dem(data / "pre_runout_DEM.asc", soil_depth_m=1.2)
        inside = _read_asc(data / "landslide_polygon.asc") == 1
        ids = np.zeros(grid.number_of_nodes, dtype=int)
        ids[grid.core_nodes] = inside[grid.core_nodes]
        grid.add_field("mass__wasting_id", ids, at="node")
        return grid

    grid, slider, z0, row, _ = run_case(
        build, [(10.0, lambda g: None)] * 60, release="sources", update_topography=True
    )
    z = grid.at_node["topographic__elevation"]
    valid = grid.status_at_node != grid.BC_NODE_IS_CLOSED
    change = np.where(valid, z - z0, 0.0)
    source = grid.at_node["mass__wasting_id"] > 0
    deposit = grid.at_node["landslide__cumulative_deposition"] > 0.01
    row.update(
        case="sources",
        label="Mt. St. Helens, mapped source, 60 x 10 s",
        source_cells=int(source.sum()),
        changed_cells_1cm=int((np.abs(change) > 0.01).sum()),
        moved_m3=moved_m3(grid),
    )
    if source.any() and deposit.any():
        top = np.flatnonzero(source)[np.argmax(z0[source])]
        low = np.flatnonzero(deposit)[np.argmin(z0[deposit])]
        drop = float(z0[top] - z0[low])
        length = float(
            np.hypot(
                grid.x_of_node[top] - grid.x_of_node[low],
                grid.y_of_node[top] - grid.y_of_node[low],
            )
        )
        row.update(
            h_m=drop,
            l_m=length,
            h_over_l=drop / length if length else None,
            travel_angle_deg=float(np.degrees(np.arctan2(drop, length))),
        )
    else:
        row.update(h_m=None, l_m=None, h_over_l=None, travel_angle_deg=None)
    dod = _read_asc(data / "DEM_of_Difference.asc")
    observed = (dod != -9999) & np.isfinite(dod)
    row["observed_changed_cells_0p5m"] = int((np.abs(dod[observed]) > 0.5).sum())
    row["observed_valid_cells"] = int(observed.sum())
    # where the deposit lies against the observed one (context only, nothing calibrated)
    laid = grid.at_node["landslide__cumulative_deposition"]
    seen = observed & (dod > 0.5)
    row["deposit_cells_1cm"] = int(deposit.sum())
    row["deposit_cells_on_observed_deposit"] = int((deposit & seen).sum())
    if deposit.any() and seen.any():
        x, y = grid.x_of_node, grid.y_of_node
        row["deposit_centre_to_observed_m"] = float(
            np.hypot(
                (x * laid).sum() / laid.sum() - x[seen].mean(),
                (y * laid).sum() / laid.sum() - y[seen].mean(),
            )
        )
    depth_file = data / "landslide_depth.asc"
    if depth_file.exists():  # the mapped source's depth (negative: lowering)
        depth = _read_asc(depth_file)
        mapped = source & (depth != -9999)
        row["mapped_source_m3"] = float(-depth[mapped].sum() * grid.dx * grid.dy)
    return row


def _storm_steps(rain_mm_per_hr, hours):
    def rain(grid):
        grid.at_node["rainfall__flux"][:] = rain_mm_per_hr

    return [(3600.0, rain)] * hours


def _dry(grid):
    grid.at_node["rainfall__flux"][:] = 0.0


def _helens_thinned(data):
    """The Mt. St. Helens DEM with :data:`HELENS_SOIL` and a rain field of 0."""
    from landlab_mdslide.jobs import load_dem
    from landlab_mdslide.terrain import thin_grid_soil

    def build():
        grid = load_dem(data / "pre_runout_DEM.asc", soil_depth_m=1.2)
        thin_grid_soil(grid, **HELENS_SOIL)
        grid.add_zeros("rainfall__flux", at="node")
        return grid

    return build


def deposit_figures(grid, z0):
    """The thickest deposit on a node (m), the nodes with more than 5 m, and the steepest
    drop of the surface (degrees) from a node with more than 1 m to one of its 8 neighbours."""
    deposit = grid.at_node["landslide__cumulative_deposition"]
    change = deposit - grid.at_node["landslide__cumulative_erosion"]
    surface = (z0 + change).reshape(grid.shape)
    ground = (np.asarray(grid.status_at_node) == grid.BC_NODE_IS_CORE).reshape(grid.shape)
    thick = (deposit > 1.0).reshape(grid.shape) & ground
    steepest = 0.0
    rows, cols = grid.shape
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr == dc == 0:
                continue
            here = (slice(max(-dr, 0), rows - max(dr, 0)), slice(max(-dc, 0), cols - max(dc, 0)))
            there = (slice(max(dr, 0), rows + min(dr, 0)), slice(max(dc, 0), cols + min(dc, 0)))
            drop = (surface[here] - surface[there]) / np.hypot(dr * grid.dy, dc * grid.dx)
            drop = drop[thick[here] & ground[there]]
            steepest = max(steepest, float(drop.max(initial=0.0)))
    return {
        "deposit_max_m": float(deposit.max()),
        "deposit_nodes_over_5m": int((deposit > 5.0).sum()),
        "deposit_steepest_drop_deg": float(np.degrees(np.arctan(steepest))),
    }


def case_storm(data):
    """(b) 6 h of 20 mm/h, release="unstable", soil thinned on steep slopes."""
    grid, slider, z0, row, sliding = run_case(
        _helens_thinned(data), _storm_steps(**HELENS_STORM), release="unstable"
    )
    row.update(
        case="storm",
        label=f"Mt. St. Helens, {HELENS_STORM['hours']} h of "
        f"{HELENS_STORM['rain_mm_per_hr']:g} mm/h",
        failed_cells=failed_cells(grid),
        failed_fraction=failed_cells(grid) / grid.core_nodes.size,
        moved_m3=moved_m3(grid),
        soil_rule=HELENS_SOIL,
        storm=HELENS_STORM,
        **deposit_figures(grid, z0),
        **(patch_steps(sliding) if sliding is not None else {}),
    )
    return row


def case_drain(data):
    """(d) A shower, then a dry spell as hourly steps, one step, one step without sub-steps."""
    shower = _storm_steps(**HELENS_SHOWER)
    days, year, whole = 5 * 86400.0, 365.25 * 86400.0, {"hydrology_substep_s": None}
    spells = (
        ("5 days, hourly", [(3600.0, _dry)] * 120, {}),
        ("5 days, one step", [(days, _dry)], {}),
        ("5 days, one step, no sub-steps", [(days, _dry)], whole),
        ("a year, one step", [(year, _dry)], {}),
        ("a year, one step, no sub-steps", [(year, _dry)], whole),
    )
    after_rain = run_case(_helens_thinned(data), shower, release="unstable")[0]
    row = {
        "case": "drain",
        "label": f"Mt. St. Helens, {HELENS_SHOWER['hours']} h of "
        f"{HELENS_SHOWER['rain_mm_per_hr']:g} mm/h, then dry",
        "failed_after_rain": failed_cells(after_rain),
        "spells": [],
    }
    for label, spell, options in spells:
        grid, _, _, figures, _ = run_case(
            _helens_thinned(data), shower + spell, release="unstable", **options
        )
        row["spells"].append({"spell": label, "failed_cells": failed_cells(grid), **figures})
    return row


def _synthetic_build(shape):
    from landlab_mdslide.synthetic import ridge_and_valley

    def build():
        grid = ridge_and_valley(shape=shape, **SYNTHETIC_TERRAIN)
        grid.add_zeros("rainfall__flux", at="node")
        return grid

    return build


def _warm_workers():
    """Load the kernels in a worker (the same small run as in this process)."""
    _warm_up()
    return os.getpid()


def _worker_maxrss():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def case_synthetic(shape, workers=2):
    """(c) the catchment, serial and through a LocalCluster."""
    from dask.distributed import Client, LocalCluster

    build = _synthetic_build(shape)
    steps = _storm_steps(**SYNTHETIC_STORM)
    grid, slider, _, serial, _ = run_case(build, steps, release="unstable")
    fields = {
        name: grid.at_node[name].copy()
        for name in ("soil__depth", "landslide__failed", "landslide__displacement")
    }
    label = (
        f"{shape[0]} x {shape[1]} ridge_and_valley, {SYNTHETIC_STORM['hours']} h of "
        f"{SYNTHETIC_STORM['rain_mm_per_hr']:g} mm/h"
    )
    serial.update(
        case="synthetic",
        label=label + ", serial",
        failed_cells=failed_cells(grid),
        failed_fraction=failed_cells(grid) / grid.core_nodes.size,
        moved_m3=moved_m3(grid),
        terrain=SYNTHETIC_TERRAIN,
        storm=SYNTHETIC_STORM,
    )
    del grid, slider
    with (
        LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        client.run(_warm_workers)  # kernels loaded before the clock starts
        grid, slider, _, cluster_row, _ = run_case(build, steps, release="unstable", client=client)
        rss = client.run(_worker_maxrss)
    same = all(np.array_equal(fields[name], grid.at_node[name]) for name in fields)
    cluster_row.update(
        case="synthetic-cluster",
        label=label + f", {workers} workers",
        failed_cells=failed_cells(grid),
        failed_fraction=failed_cells(grid) / grid.core_nodes.size,
        moved_m3=moved_m3(grid),
        same_as_serial=bool(same),
        worker_maxrss_mib=max(rss.values()),
        speed_up=serial["run_s"] / cluster_row["run_s"],
    )
    return [serial, cluster_row]


# ------------------------------------------------------------------------ output


def _warm_up():
    """A few hours on a small hollow: numba's kernels compiled or loaded from the cache."""
    from landlab_mdslide.synthetic import hillslope_hollow

    grid = hillslope_hollow(shape=(12, 8))
    grid.add_full("rainfall__flux", 30.0, at="node")
    slider = MDShallowLandslider(grid)
    for _ in range(3):
        slider.run_one_step(3600.0)


def machine():
    import numba

    def cpu_model():
        try:
            out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        except OSError:
            return platform.processor() or platform.machine()
        for line in out.splitlines():
            if line.startswith("Model name"):
                return line.split(":", 1)[1].strip()
        return platform.processor() or platform.machine()

    return {
        "python": sys.version.split()[0],
        "numba": numba.__version__,
        "numpy": np.__version__,
        "platform": platform.platform(),
        "cpus": os.cpu_count(),
        "cpu_model": cpu_model(),
    }


def _fmt(value, spec="", missing="-"):
    return missing if value is None else format(value, spec)


def print_drain(row):
    print(f"{row['label']}: {row['failed_after_rain']:,} cells failed after the rain", flush=True)
    for spell in row["spells"]:
        print(
            f"  {spell['spell']}: {spell['failed_cells']:,} failed at the end; run "
            f"{spell['run_s']:.2f} s (rain included)",
            flush=True,
        )


def print_row(row):
    if row["case"] == "drain":
        print_drain(row)
        return
    line = (
        f"{row['label']}: run {row['run_s']:.2f} s (of which bursts "
        f"{_fmt(row['burst_s'], '.2f')} s in {row['burst_rounds']} rounds, routing "
        f"{_fmt(row['routing_s'], '.2f')} s; this process's "
        f"CPU {row['cpu_s']:.2f} s; grid {row['setup_s']:.2f} s; load "
        f"{row['load_avg_1min'][0]:.1f} -> {row['load_avg_1min'][1]:.1f}), "
        f"blocks max {row['max_blocks']:,}, seeded {_fmt(row['seeded_blocks'], ',')}, "
        f"particle-steps {row['particle_steps']:.3g} ({row['particle_steps_how']}"
    )
    if row["skipped_particle_steps"]:
        line += f"; >= {row['skipped_particle_steps']:.3g} crossed by the quiescent skip"
    line += (
        f"), md dt {row['md_dt_s'] * 1e3:.2f} ms, tracemalloc peak "
        f"{_fmt(row['tracemalloc_peak_mib'], '.0f', 'off')} MiB, maxrss "
        f"{row['maxrss_mib']:.0f} MiB"
    )
    if "worker_maxrss_mib" in row:
        line += f" (largest worker {row['worker_maxrss_mib']:.0f} MiB)"
    print(line, flush=True)
    if row["case"] == "sources":
        print(
            f"  {row['source_cells']} source cells; cells changed > 1 cm: "
            f"{row['changed_cells_1cm']}; moved {row['moved_m3']:.0f} m3, exported "
            f"{row['exported_m3']:.0f} m3; H/L {_fmt(row['h_over_l'], '.3f')} "
            f"(H {_fmt(row['h_m'], '.0f')} m, L {_fmt(row['l_m'], '.0f')} m, travel angle "
            f"{_fmt(row['travel_angle_deg'], '.1f')} deg); observed DoD: "
            f"{row['observed_changed_cells_0p5m']} of {row['observed_valid_cells']} cells "
            "changed > 0.5 m (context only, nothing calibrated)",
            flush=True,
        )
        print(
            f"  deposit: {row['deposit_cells_on_observed_deposit']} of its "
            f"{row['deposit_cells_1cm']} cells > 1 cm on observed deposit > 0.5 m; its centre "
            f"{_fmt(row.get('deposit_centre_to_observed_m'), '.0f')} m from the observed "
            f"deposit's; mapped source {_fmt(row.get('mapped_source_m3'), '.0f')} m3",
            flush=True,
        )
    else:
        print(
            f"  failed cells {row['failed_cells']:,} ({100 * row['failed_fraction']:.2f} % "
            f"of core nodes), moved {row['moved_m3']:.0f} m3, exported "
            f"{row['exported_m3']:.0f} m3",
            flush=True,
        )
    if row["case"] == "storm":
        s = row["soil_rule"]
        print(
            f"  soil: {s['depth_max_m']} m up to {s['slope_min_deg']:g} deg, thinning "
            f"linearly in tan(slope) to {s['depth_min_m']} m at {s['slope_max_deg']:g} deg "
            "and steeper (Saulnier et al. 1997)",
            flush=True,
        )
        print(
            f"  deposits: at most {row['deposit_max_m']:.1f} m on a node, "
            f"{row['deposit_nodes_over_5m']} nodes over 5 m, surface drops of up to "
            f"{row['deposit_steepest_drop_deg']:.0f} deg from a node over 1 m to a neighbour",
            flush=True,
        )
        if "patch_blocks" in row:
            print(
                f"  largest patch seen sliding, {row['patch_blocks']:,} blocks: "
                f"{row['patch_steps']} steps at {row['patch_ns_per_block_step']:.1f} ns per "
                f"block-step, {row['patch_rebuilds']} list rebuilds",
                flush=True,
            )
    if row["case"] == "synthetic-cluster":
        print(
            f"  speed-up {row['speed_up']:.2f}x over serial; fields identical to the "
            f"serial run: {row['same_as_serial']}",
            flush=True,
        )
    for message in row["warnings"]:
        print(f"  warning: {message}", flush=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=[*CASES, *ALIASES])
    parser.add_argument(
        "--quick", action="store_true", help="the synthetic catchment at 300 x 300 (a smoke test)"
    )
    parser.add_argument(
        "--data", type=pathlib.Path, default=DATA, help="folder of the Mt. St. Helens rasters"
    )
    parser.add_argument("--json", help="also write the results to this JSON file")
    parser.add_argument(
        "--no-tracemalloc", action="store_true", help="time without tracing memory (no peak)"
    )
    parser.add_argument(
        "--flow-director", help="the component's flow_director for every case (MFD, D8, ...)"
    )
    args = parser.parse_args(argv)
    SETTINGS["trace_memory"] = not args.no_tracemalloc
    SETTINGS["component"] = (
        {} if args.flow_director is None else {"flow_director": args.flow_director}
    )
    cases = list(dict.fromkeys(ALIASES.get(c, c) for c in args.cases))
    _warm_up()
    rows, skipped = [], []
    for case in cases:
        helens = {"sources": case_sources, "storm": case_storm, "drain": case_drain}
        if case in helens:
            missing = helens_missing(args.data)
            if missing:
                message = f"case {case} skipped: {', '.join(missing)} not found in {args.data}"
                print(message, flush=True)
                skipped.append(message)
                continue
            new = [helens[case](args.data)]
        else:
            new = case_synthetic((300, 300) if args.quick else (1000, 1000))
        for row in new:
            print_row(row)
        rows += new
    result = {
        "machine": machine(),
        "date": time.strftime("%Y-%m-%d"),
        "command": " ".join(
            [
                "python",
                "benchmarks/bench_terrain.py",
                *(argv if argv is not None else sys.argv[1:]),
            ]
        ),
        "rows": rows,
        "skipped": skipped,
    }
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return result


if __name__ == "__main__":
    main()
