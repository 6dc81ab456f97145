"""Block-model throughput: particle-steps per second from 10^3 to 10^6 blocks.

Cases, on a square lattice with the full physics (friction, stick/slip, bond breaking, zone
lookup, 2-1 bonds, viscosity):

* ``sliding``  every block moves (static friction below tan(alpha), dynamic just below);
* ``static``   no block moves and the quiescent skip is off, so every step is computed;
* ``quiescent`` the paper preset up to its first trigger with the skip on (time per run);
* ``lammps``   when the ``lammps`` package is installed: the design's anchor, LAMMPS on the
  same lattice with the same 2-1 force (``pair_style table``), cutoff 1.415, the same drag
  (``fix viscous``) and the same net driving force, gravity minus the wet dynamic friction
  (``fix addforce``), so both lattices slide at the same speed and rebuild their lists alike;
  one MPI rank and thread (``pip install lammps==2025.7.22.4.0 mpich``). The benchmark prints
  the ratio of the sliding case, one thread, to it.

Sizes from ``--parallel-from`` on also run with each of ``--threads`` and print the speed-up
over one thread and whether the bits are the same.

Each figure is the median of ``--repeat`` timed runs after one warm-up run (numba compile).

    python benchmarks/bench_md.py                 # table
    python benchmarks/bench_md.py --json out.json # table and JSON
    python benchmarks/bench_md.py --sizes 1000 10000 --steps 200
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import platform
import statistics
import sys
import tempfile
import time

import numpy as np

from landlab_mdslide.md import PAPER, BlockModel
from landlab_mdslide.md.parameters import SLIDING

STATIC = PAPER.replace(water_per_step=0.0)
#: The sliding blocks' driving force per unit mass once wet (a few steps in): gravity minus
#: dynamic friction, ``g (sin alpha - mu_dlow cos alpha)``; LAMMPS gets it as ``addforce``.
NET_FORCE = SLIDING.g * (
    math.sin(math.radians(SLIDING.slope_deg))
    - SLIDING.mu_dlow * math.cos(math.radians(SLIDING.slope_deg))
)


def lattice_shape(n_blocks):
    """A lattice of about ``n_blocks``, 3 times longer downslope than across."""
    ny = max(1, int(round(np.sqrt(n_blocks / 3))))
    return max(1, int(round(n_blocks / ny))), ny


def time_run(params, n_blocks, n_steps, repeat, quiescent_skip, threads=1):
    nx, ny = lattice_shape(n_blocks)
    seconds = []
    for k in range(repeat + 1):  # the first run warms up the compiled kernels
        model = BlockModel.lattice(
            nx, ny, params, seed=k, quiescent_skip=quiescent_skip, threads=threads
        )
        start = time.perf_counter()
        model.advance(n_steps)
        seconds.append(time.perf_counter() - start)
    median = statistics.median(seconds[1:])
    return {
        "threads": threads,
        "final_x": model.x,  # the last repeat's, for the thread comparison (not in the JSON)
        "blocks": nx * ny,
        "steps": n_steps,
        "seconds": median,
        "particle_steps_per_s": nx * ny * n_steps / median,
        "ns_per_particle_step": 1e9 * median / (nx * ny * n_steps),
        "moving_at_end": int(model.moving.sum()),
    }


def quiescent_phase(repeat):
    """Time to reach the step before the first trigger of the paper run, with the skip."""
    probe = BlockModel.lattice(60, 20, PAPER, seed=0)
    probe.run(400, record_every=400)
    first = int(round(np.nanmin(probe.trigger_time) / PAPER.dt))
    seconds = []
    for _ in range(repeat + 1):
        model = BlockModel.lattice(60, 20, PAPER, seed=0)
        start = time.perf_counter()
        model.advance(first - 1)
        seconds.append(time.perf_counter() - start)
        assert model.step == first - 1 and not model.moving.any()
    return {
        "blocks": model.n_blocks,
        "steps": first - 1,
        "seconds": statistics.median(seconds[1:]),
    }


def _lammps():
    """The LAMMPS Python module, or None when it is not installed."""
    libdir = os.path.join(sys.prefix, "lib")
    for name in ("libmpi.so.12", "libmpi.so"):
        path = os.path.join(libdir, name)
        if os.path.exists(path):  # the mpich wheel's library, before lammps dlopens it
            ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
            break
    try:
        from lammps import lammps
    except (ImportError, OSError):
        return None
    return lammps


def _two_one_table(path, r_min=0.5, r_cut=1.415, n=2000):
    r = np.linspace(r_min, r_cut, n)
    energy = np.log(r) + 1.0 / r - 1.0  # k = R = 1
    force = 1.0 / r**2 - 1.0 / r
    with open(path, "w") as f:
        f.write(f"TWOONE\nN {n} R {r_min} {r_cut}\n\n")
        for k in range(n):
            f.write(f"{k + 1} {r[k]:.10f} {energy[k]:.12e} {force[k]:.12e}\n")


def time_lammps(n_blocks, n_steps, repeat):
    lammps = _lammps()
    if lammps is None:
        return None
    nx, ny = lattice_shape(n_blocks)
    with tempfile.TemporaryDirectory() as tmp:
        table = os.path.join(tmp, "two_one.table")
        _two_one_table(table)
        lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
        for line in [
            "units lj",
            "dimension 2",
            "atom_style atomic",
            "boundary p p p",
            "lattice sq 1.0",
            f"region box block 0 {nx} 0 {ny} -0.5 0.5",
            "create_box 1 box",
            "create_atoms 1 box",
            "mass 1 1.0",
            "pair_style table linear 2000",
            f"pair_coeff 1 1 {table} TWOONE 1.415",
            "neighbor 0.3 bin",
            "neigh_modify every 1 delay 0 check yes",
            "fix 1 all nve",
            "fix 2 all viscous 0.01",
            f"fix 3 all addforce {NET_FORCE:.10f} 0.0 0.0",
            "fix 4 all enforce2d",
            "timestep 0.01",
            "thermo 0",
            "run 10",
        ]:
            lmp.command(line)
        seconds = []
        for _ in range(repeat):
            start = time.perf_counter()
            lmp.command(f"run {n_steps}")
            seconds.append(time.perf_counter() - start)
        n_atoms = lmp.get_natoms()
        lmp.close()
    median = statistics.median(seconds)
    return {
        "blocks": int(n_atoms),
        "steps": n_steps,
        "seconds": median,
        "particle_steps_per_s": n_atoms * n_steps / median,
        "ns_per_particle_step": 1e9 * median / (n_atoms * n_steps),
        "moving_at_end": -1,
    }


def pass_times(n_blocks=10**4, warm_steps=300, repeat=20):
    """ns per block of each pass of a sliding step (serial build), the lattice in motion.

    The passes are called directly on the state after ``warm_steps`` steps: the kick and
    drift, the forces and stick/slip with and without the pair forces (their difference is
    the bonds' forces and the gather), and one rebuild of the neighbour list.
    """
    from landlab_mdslide.md import _kernels as K
    from landlab_mdslide.md.arrays import Neighbours

    nx, ny = lattice_shape(n_blocks)
    model = BlockModel.lattice(nx, ny, SLIDING, seed=1, threads=1)
    model.advance(warm_steps)
    passes = K.advance_serial.py_func.__globals__  # the serial build's passes
    system, led, n = model._system(), model._ledger, model.n_blocks
    kin, blocks, bonds, ground, params = system
    scratch = model._scratch()._replace(vhx=model.vx.copy(), vhy=model.vy.copy())
    nbrs = Neighbours(led.nbr_ptr, led.nbr_j)
    r_list = SLIDING.cutoff * (1 + 1e-9) + 0.3 * SLIDING.spacing

    def forces(recompute):
        now = K.Now(model.step + 1, recompute, led.clock)
        return passes["_forces_and_update"](now, *system, nbrs, scratch)

    calls = {
        "kick_and_drift": lambda: passes["_kick_drift"](kin, ground, params, scratch),
        "stick_slip": lambda: forces(False),
        "forces_and_stick_slip": lambda: forces(True),
        "neighbour_rebuild": lambda: passes["_build_neighbours"](
            model.x, model.y, r_list, bonds, led.nbr_ptr, led.nbr_j
        ),
    }
    out = {"blocks": n, "moving": int(model.moving.sum())}
    for name, call in calls.items():
        call()
        start = time.perf_counter()
        for _ in range(repeat):
            call()
        out[f"{name}_ns_per_block"] = 1e9 * (time.perf_counter() - start) / repeat / n
    return out


def _floor_loops():
    """Compile the three stripped loops of :func:`step_floor`."""
    from numba import njit

    from landlab_mdslide.md import _kernels as K
    from landlab_mdslide.md._noalias import NoAliasCompiler

    compiled = njit(error_model="numpy", pipeline_class=NoAliasCompiler)

    @compiled
    def bonds(bi, bj, kind, table, x, y, fbx, fby):
        for m in range(np.uint64(0), np.uint64(bi.size)):
            i, j = np.uint32(bi[m]), np.uint32(bj[m])
            dx, dy = x[i] - x[j], y[i] - y[j]
            inv_r = 1.0 / math.sqrt(dx * dx + dy * dy)
            s = table[kind[m]] * inv_r
            f = (s * s - s) * inv_r
            fbx[m], fby[m] = f * dx, f * dy

    @compiled
    def gather(out_ptr, in_ptr, in_id, fbx, fby, fx, fy):
        for i in range(np.uint64(0), np.uint64(fx.size)):
            gx, gy = 0.0, 0.0
            for m in range(np.uint32(out_ptr[i]), np.uint32(out_ptr[i + 1])):
                gx += fbx[m]
                gy += fby[m]
            for s in range(np.uint32(in_ptr[i]), np.uint32(in_ptr[i + 1])):
                gx -= fbx[np.uint32(in_id[s])]
                gy -= fby[np.uint32(in_id[s])]
            fx[i], fy[i] = gx, gy

    g_x, g_y, mu_d, g_n = K.G_X, K.G_Y, K.MU_D, K.G_NORMAL

    @compiled
    def kick_drift(x, y, vx, vy, fx, fy, mass, surf, x0, y0, cell, dt):
        nsx, nsy = surf.shape[0], surf.shape[1]
        for i in range(np.uint64(0), np.uint64(x.size)):
            ix = np.uint64(min(max(int(math.floor((x[i] - x0) / cell)), 0), nsx - 1))
            iy = np.uint64(min(max(int(math.floor((y[i] - y0) / cell)), 0), nsy - 1))
            inv_m = 1.0 / mass[i]
            a_x = (mass[i] * surf[ix, iy, g_x] + fx[i]) * inv_m
            a_y = (mass[i] * surf[ix, iy, g_y] + fy[i]) * inv_m
            nvx, nvy = vx[i] + dt * a_x, vy[i] + dt * a_y
            friction = dt * surf[ix, iy, mu_d] * surf[ix, iy, g_n]
            scale = 1.0 - friction / math.sqrt(nvx**2 + nvy**2)
            vx[i], vy[i] = nvx * scale, nvy * scale
            x[i] += dt * vx[i]
            y[i] += dt * vy[i]

    return bonds, gather, kick_drift


def step_floor(n_blocks=10**4, warm_steps=300, repeat=20):
    """ns per block of a stripped step on the sliding lattice: what any kernel must do.

    Three loops over the same arrays as :func:`pass_times` (the lattice in motion): the bonds'
    2-1 force (positions and rest length read through the bond ends, one square root and one
    division per bond, no breaking and no flags), each block's gather of its bonds' forces
    (no contacts), and per block the zone lookup, gravity, dynamic friction and one kick and
    drift (one square root, three divisions: no stick/slip, no wetting, no drag), each the
    fastest of five batches. A kernel with the full physics costs more than their sum, which
    is to be read against 3x LAMMPS.
    """
    bonds, gather, kick_drift = _floor_loops()
    nx, ny = lattice_shape(n_blocks)
    model = BlockModel.lattice(nx, ny, SLIDING, seed=1, threads=1)
    model.advance(warm_steps)
    b, n, geom = model._bonds, model.n_blocks, model.surface.geometry
    x, y, vx, vy = (a.copy() for a in (model.x, model.y, model.vx, model.vy))
    fbx, fby, fx, fy = np.zeros(b.i.size), np.zeros(b.i.size), np.zeros(n), np.zeros(n)
    calls = {
        "bonds": lambda: bonds(b.i, b.j, b.rest_kind, b.rest_table, x, y, fbx, fby),
        "gather": lambda: gather(b.out_ptr, b.in_ptr, b.in_id, fbx, fby, fx, fy),
        "kick_drift": lambda: kick_drift(
            x,
            y,
            vx,
            vy,
            fx,
            fy,
            model.mass,
            model.surface.zones,
            geom.a0,
            geom.b0,
            geom.ax,
            1e-3,
        ),
    }
    out = {"blocks": n}
    for name, call in calls.items():
        call()
        best = math.inf  # a floor: the fastest of five batches
        for _ in range(5):
            start = time.perf_counter()
            for _ in range(repeat):
                call()
            best = min(best, time.perf_counter() - start)
        out[f"{name}_ns_per_block"] = 1e9 * best / repeat / n
    out["total_ns_per_block"] = sum(out[f"{name}_ns_per_block"] for name in calls)
    return out


def fs_screen(n=1000, repeat=3):
    """FS screen + patch labelling of an ``n x n`` grid, as the component does per step."""
    from landlab_mdslide import coupling as cp

    rng = np.random.default_rng(0)
    shape, dx = (n, n), 10.0
    y, x = np.mgrid[0:n, 0:n] * dx
    z = (0.6 * y + 20.0 * np.sin(x / 300.0) * np.cos(y / 250.0)).ravel()
    depth = rng.uniform(0.5, 2.0, n * n)
    water = np.full(n * n, 0.05)
    seconds = []
    for _ in range(repeat + 1):
        start = time.perf_counter()
        dzdx, dzdy = cp.surface_gradient(shape, dx, dx, z)
        mu = cp.wet_friction_coefficient(np.tan(np.radians(32.0)), water, 0.8, 0.05)
        fs = cp.factor_of_safety(np.hypot(dzdx, dzdy), depth, water, 1800.0, mu, 2000.0)
        labels, n_patches = cp.label_patches(shape, fs < 1.3, 1)
        seconds.append(time.perf_counter() - start)
    return {
        "nodes": n * n,
        "seconds": statistics.median(seconds[1:]),
        "patches": int(n_patches),
        "unstable_fraction": float(np.mean(fs < 1.3)),
    }


def _arrays(value):
    if isinstance(value, np.ndarray):
        yield value
    elif isinstance(value, tuple | list):
        for item in value:
            yield from _arrays(item)


def state_bytes_per_block(nx=200, ny=50):
    """Bytes per block of every array the model holds between steps (its surface apart)."""
    model = BlockModel.lattice(nx, ny, PAPER, seed=0)
    arrays = {id(a): a for v in vars(model).values() for a in _arrays(v)}
    arrays.pop(id(model.surface.zones), None)  # the surface, counted apart
    per_block = sum(a.nbytes for a in arrays.values()) / model.n_blocks
    surface = model.surface.zones.nbytes / model.n_blocks
    return {
        "blocks": model.n_blocks,
        "bytes_per_block": per_block,
        "surface_bytes_per_block": surface,
    }


def _print_row(case, row):
    print(
        f"{case:8s} {row['blocks']:>8d} blocks {row['steps']:>5d} steps "
        f"{row.get('threads', 1):>2d} thr "
        f"{row['particle_steps_per_s'] / 1e6:8.2f} M particle-steps/s "
        f"{row['ns_per_particle_step']:7.1f} ns/particle-step"
        + (f" (moving at end: {row['moving_at_end']})" if row["moving_at_end"] >= 0 else ""),
        flush=True,
    )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000, 1000000])
    parser.add_argument(
        "--steps",
        type=int,
        default=None,
        help="steps per run (default: about 2e7 particle-steps per run)",
    )
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument(
        "--threads", type=int, nargs="+", default=[1, 2], help="thread counts of the large runs"
    )
    parser.add_argument(
        "--parallel-from", type=int, default=10**5, help="run several thread counts from here"
    )
    parser.add_argument("--json", help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    rows = _model_rows(args)
    _lammps_rows(args, rows)
    for row in rows:
        row.pop("final_x", None)
    result = {
        "machine": {
            "python": sys.version.split()[0],
            "platform": platform.platform(),
            "processor": platform.processor() or platform.machine(),
        },
        "date": time.strftime("%Y-%m-%d"),
        "rows": rows,
        **_extras(rows, args.repeat),
    }
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return result


def _model_rows(args):
    """Time the block model's cases at every size (and thread count from the parallel size)."""
    rows = []
    for case, params, skip in (("sliding", SLIDING, True), ("static", STATIC, False)):
        for n in args.sizes:
            steps = args.steps or max(20, min(2000, int(2e7 / n)))
            for threads in args.threads if n >= args.parallel_from else [1]:
                row = time_run(params, n, steps, args.repeat, skip, threads)
                if threads > 1:  # same bits as one thread
                    one = next(
                        r for r in rows if (r["case"], r["blocks"]) == (case, row["blocks"])
                    )
                    row["speedup"] = one["seconds"] / row["seconds"]
                    row["same_bits_as_1_thread"] = bool(
                        np.array_equal(one["final_x"], row["final_x"])
                    )
                rows.append({"case": case, **row})
                _print_row(case, row)
                if threads > 1:
                    print(
                        f"         {threads} threads: {row['speedup']:.2f}x one thread, "
                        f"same bits: {row['same_bits_as_1_thread']}"
                    )
    return rows


def _lammps_rows(args, rows):
    """Time LAMMPS on the design's anchor sizes, when it is installed, into ``rows``."""
    for n in args.sizes:
        if n < 10**4 or n > 10**5:
            continue  # the design's anchor range
        steps = args.steps or max(20, min(2000, int(2e7 / n)))
        row = time_lammps(n, steps, args.repeat)
        if row is None:
            print("lammps not installed: no LAMMPS column")
            break
        row = {"case": "lammps", **row}
        rows.append(row)
        _print_row("lammps", row)
        ours = next(
            r
            for r in rows
            if (r["case"], r["blocks"], r.get("threads")) == ("sliding", row["blocks"], 1)
        )
        row["sliding_over_lammps"] = ours["particle_steps_per_s"] / row["particle_steps_per_s"]
        print(f"         sliding, one thread, over LAMMPS: {row['sliding_over_lammps']:.2f}x")


def _extras(rows, repeat):
    """Time and print the quiescent phase, the passes, the floor, the FS screen and memory."""
    q = quiescent_phase(repeat)
    print(
        f"quiescent phase of the paper run ({q['blocks']} blocks, {q['steps']} steps to the "
        f"first trigger): {q['seconds'] * 1e3:.3f} ms"
    )
    parts = pass_times()
    print(
        f"passes of a sliding step ({parts['blocks']} blocks, one thread), ns per block: "
        f"kick and drift {parts['kick_and_drift_ns_per_block']:.1f}, stick/slip "
        f"{parts['stick_slip_ns_per_block']:.1f}, with the pair forces "
        f"{parts['forces_and_stick_slip_ns_per_block']:.1f}, one neighbour rebuild "
        f"{parts['neighbour_rebuild_ns_per_block']:.1f}"
    )
    floor = step_floor()
    lammps_10k = next((r for r in rows if r["case"] == "lammps"), None)
    target = (
        ""
        if lammps_10k is None
        else (f"; 3x LAMMPS is {lammps_10k['ns_per_particle_step'] / 3:.1f} ns")
    )
    print(
        f"floor of a step ({floor['blocks']} blocks, one thread; bonds' force, gather, zone, "
        f"gravity, friction, kick, drift; nothing else), ns per block: bonds "
        f"{floor['bonds_ns_per_block']:.1f}, gather {floor['gather_ns_per_block']:.1f}, kick "
        f"and drift {floor['kick_drift_ns_per_block']:.1f}, total "
        f"{floor['total_ns_per_block']:.1f}{target}"
    )
    screen = fs_screen()
    print(
        f"FS screen + patch labelling of a {screen['nodes']:,} node grid: "
        f"{screen['seconds'] * 1e3:.1f} ms ({screen['patches']} patches, "
        f"{100 * screen['unstable_fraction']:.0f} % of nodes below FS 1.3)"
    )
    memory = state_bytes_per_block()
    print(
        f"model state: {memory['bytes_per_block']:.0f} bytes per block (+ surface raster "
        f"{memory['surface_bytes_per_block']:.0f} bytes per block on the paper lattice)"
    )
    return {
        "quiescent": q,
        "passes": parts,
        "floor": floor,
        "fs_screen": screen,
        "state_memory": memory,
    }


if __name__ == "__main__":
    main()
