"""Speed-up of an 8-member ensemble on a 2-worker LocalCluster against serial runs.

    python benchmarks/bench_ensemble.py [--json out.json]

Members: the paper preset on a 60 x 20 lattice, 12000 steps recorded every 100, 8 seeds (new
ones for every timed run, serial and cluster alike, so no result can be reused). The cluster
is started and the kernels loaded before the clock starts; each figure is the median of 3
timed runs.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from dask.distributed import Client, LocalCluster

from landlab_mdslide.ensemble import run_ensemble
from landlab_mdslide.md import PAPER

MEMBERS = dict(nx=60, ny=20, n_steps=12000, record_every=100)


def timed(client, repeat):
    seconds = []
    for r in range(repeat):  # fresh seeds each time: Dask must not reuse a result it holds
        start = time.perf_counter()
        run_ensemble(PAPER, list(range(8 * r + 100, 8 * r + 108)), **MEMBERS, client=client)
        seconds.append(time.perf_counter() - start)
    return statistics.median(seconds)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    run_ensemble(PAPER, [0], **{**MEMBERS, "n_steps": 100})  # compile here
    serial = timed(None, args.repeat)
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        client.run(lambda: run_ensemble(PAPER, [0], **{**MEMBERS, "n_steps": 100}))  # warm
        parallel = timed(client, args.repeat)
    result = {
        "members": 8,
        "workers": 2,
        "serial_s": serial,
        "cluster_s": parallel,
        "speed_up": serial / parallel,
        "date": time.strftime("%Y-%m-%d"),
    }
    print(
        f"8 members: serial {serial:.2f} s, 2 workers {parallel:.2f} s, "
        f"speed-up {serial / parallel:.2f}x"
    )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return result


if __name__ == "__main__":
    main()
