"""Block-model throughput: particle-steps per second from 10^3 to 10^6 blocks.

Cases, on a square lattice with the full physics (friction, stick/slip, bond breaking, zone
lookup, 2-1 bonds, viscosity):

* ``sliding``  every block moves (static friction below tan(alpha), dynamic just below);
* ``static``   no block moves and the quiescent skip is off, so every step is computed;
* ``quiescent`` the paper preset up to its first trigger with the skip on (time per run).

Each figure is the median of ``--repeat`` timed runs after one warm-up run (numba compile).

    python benchmarks/bench_md.py                 # table
    python benchmarks/bench_md.py --json out.json # table and JSON
    python benchmarks/bench_md.py --sizes 1000 10000 --steps 200
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time

import numpy as np

from landlab_mdslide.md import PAPER, BlockModel

SLIDING = PAPER.replace(mu_s=0.5, mu_slow=0.5, mu_d=0.56, mu_dlow=0.55, friction_sd=0.005,
                        cohesion_mean=0.0, cohesion_sd=0.0, viscosity=0.01)
STATIC = PAPER.replace(water_per_step=0.0)


def lattice_shape(n_blocks):
    """A lattice of about ``n_blocks``, 3 times longer downslope than across."""
    ny = max(1, int(round(np.sqrt(n_blocks / 3))))
    return max(1, int(round(n_blocks / ny))), ny


def time_run(params, n_blocks, n_steps, repeat, quiescent_skip):
    nx, ny = lattice_shape(n_blocks)
    seconds = []
    for k in range(repeat + 1):  # the first run warms up the compiled kernels
        model = BlockModel.lattice(nx, ny, params, seed=k, quiescent_skip=quiescent_skip)
        start = time.perf_counter()
        model.run(n_steps, record_every=n_steps)
        seconds.append(time.perf_counter() - start)
    median = statistics.median(seconds[1:])
    return {"blocks": nx * ny, "steps": n_steps, "seconds": median,
            "particle_steps_per_s": nx * ny * n_steps / median,
            "ns_per_particle_step": 1e9 * median / (nx * ny * n_steps),
            "moving_at_end": int(model.moving.sum())}


def quiescent_phase(repeat):
    """Time to reach the step before the first trigger of the paper run, with the skip."""
    probe = BlockModel.lattice(60, 20, PAPER, seed=0)
    probe.run(400, record_every=400)
    first = int(round(np.nanmin(probe.trigger_time) / PAPER.dt))
    seconds = []
    for _ in range(repeat + 1):
        model = BlockModel.lattice(60, 20, PAPER, seed=0)
        start = time.perf_counter()
        model.run(first - 1, record_every=first - 1)
        seconds.append(time.perf_counter() - start)
        assert model.step == first - 1 and not model.moving.any()
    return {"blocks": model.n_blocks, "steps": first - 1,
            "seconds": statistics.median(seconds[1:])}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000, 1000000])
    parser.add_argument("--steps", type=int, default=None,
                        help="steps per run (default: about 2e7 particle-steps per run)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", help="also write the results to this JSON file")
    args = parser.parse_args(argv)

    rows = []
    for case, params, skip in (("sliding", SLIDING, True), ("static", STATIC, False)):
        for n in args.sizes:
            steps = args.steps or max(20, min(2000, int(2e7 / n)))
            row = time_run(params, n, steps, args.repeat, skip)
            rows.append({"case": case, **row})
            print(f"{case:8s} {row['blocks']:>8d} blocks {row['steps']:>5d} steps "
                  f"{row['particle_steps_per_s'] / 1e6:8.2f} M particle-steps/s "
                  f"{row['ns_per_particle_step']:7.1f} ns/particle-step "
                  f"(moving at end: {row['moving_at_end']})", flush=True)
    q = quiescent_phase(args.repeat)
    print(f"quiescent phase of the paper run ({q['blocks']} blocks, {q['steps']} steps to the "
          f"first trigger): {q['seconds'] * 1e3:.3f} ms")
    result = {
        "machine": {"python": sys.version.split()[0], "platform": platform.platform(),
                    "processor": platform.processor() or platform.machine()},
        "date": time.strftime("%Y-%m-%d"), "rows": rows, "quiescent": q,
    }
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return result


if __name__ == "__main__":
    main()
