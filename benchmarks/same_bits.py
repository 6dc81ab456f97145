"""Same bits before and after a change: hash every array of fixed runs, then compare two trees.

A refactor that must not change behaviour is checked by running this in the tree before and
the tree after (run from each tree's root so that its package is imported) and comparing::

    python benchmarks/same_bits.py capture /tmp/before [--terrain DATA]   # in the old tree
    python benchmarks/same_bits.py capture /tmp/after [--terrain DATA]    # in the new tree
    python benchmarks/same_bits.py compare /tmp/before /tmp/after

The runs: the paper run (30 x 10 lattice, 20,000 steps, a record every 500); the sliding
lattice (150 x 50, past the parallel threshold) on 1 and 2 threads, its ``state()``, the model
resumed from it and the model continued, 200 steps on; the quickstart job's ``fields.nc``; and
with ``--terrain`` (the Mt. St. Helens folder) every node field of every grid of
``bench_terrain.py``'s cases a, b and d. ``hashes.json`` holds a SHA-256 prefix, dtype and
shape per array. Same bits hold on one machine and build, not across processors
(``docs/model.md``).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import pathlib
import subprocess
import sys
import tempfile

import numpy as np


def _digest(values):
    a = np.ascontiguousarray(np.asarray(values))
    return f"{hashlib.sha256(a.tobytes()).hexdigest()[:16]} {a.dtype} {a.shape}"


def _dataset_hashes(prefix, ds, out):
    for name in sorted(ds.variables):
        out[f"{prefix}/{name}"] = _digest(ds[name].values)


def block_model_hashes(out):
    """The paper run and the sliding lattice on 1 and 2 threads, with its saved state."""
    from landlab_mdslide.md import PAPER, BlockModel
    from landlab_mdslide.md.parameters import SLIDING

    ds = BlockModel.lattice(30, 10, PAPER, seed=1).run(20000, record_every=500, progress=None)
    _dataset_hashes("paper", ds, out)
    for threads in (1, 2):
        model = BlockModel.lattice(150, 50, SLIDING, seed=3, threads=threads)
        model.advance(600)
        state = model.state()
        _dataset_hashes(f"sliding_t{threads}_state", state, out)
        resumed = BlockModel.from_state(state)
        resumed.advance(200)
        model.advance(200)
        _dataset_hashes(f"sliding_t{threads}_resumed", resumed.state(), out)
        _dataset_hashes(f"sliding_t{threads}_continued", model.state(), out)


def quickstart_hashes(out):
    """Every field of the quickstart job's ``fields.nc`` (``mdslide run``)."""
    import xarray as xr

    folder = tempfile.mkdtemp()
    env = {**os.environ, "PYTHONPATH": os.getcwd()}
    command = [sys.executable, "-m", "landlab_mdslide", "run", "--out", folder]
    subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL)
    with xr.open_dataset(pathlib.Path(folder) / "fields.nc") as ds:
        _dataset_hashes("quickstart", ds.load(), out)


def terrain_hashes(data, out):
    """Every node field of every grid of ``bench_terrain.py``'s cases a, b and d."""
    sys.path.insert(0, str(pathlib.Path(__file__).parent))
    import bench_terrain

    grids = []
    run = bench_terrain._run_case

    def keep_grid(build, steps, quiet, **kwargs):
        result = run(build, steps, quiet, **kwargs)
        grids.append(result[0])
        return result

    bench_terrain._run_case = keep_grid
    for name, case in (("a", bench_terrain.case_sources), ("b", bench_terrain.case_storm)):
        grids.clear()
        case(data)
        for k, grid in enumerate(grids):
            for field in sorted(grid.at_node):
                out[f"terrain_{name}{k}/{field}"] = _digest(grid.at_node[field])
    grids.clear()
    bench_terrain.case_drain(data)
    for k, grid in enumerate(grids):
        for field in sorted(grid.at_node):
            out[f"terrain_d{k}/{field}"] = _digest(grid.at_node[field])


def compare(before, after):
    """Print the arrays that differ or are missing; return how many."""
    a = json.loads((pathlib.Path(before) / "hashes.json").read_text())
    b = json.loads((pathlib.Path(after) / "hashes.json").read_text())
    differ = [k for k in sorted(a) if b.get(k) != a[k]]
    for key in differ:
        print("different" if key in b else "missing", key, a[key], b.get(key))
    print(f"{len(a) - len(differ)} identical, {len(differ)} different or missing")
    return len(differ)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    cap = sub.add_parser("capture", help="run the fixed cases, write OUT/hashes.json")
    cap.add_argument("out", type=pathlib.Path)
    cap.add_argument("--terrain", type=pathlib.Path, help="the Mt. St. Helens folder")
    cmp_ = sub.add_parser("compare", help="compare two captures")
    cmp_.add_argument("before")
    cmp_.add_argument("after")
    args = parser.parse_args(argv)
    if args.command == "compare":
        return 1 if compare(args.before, args.after) else 0
    sys.path.insert(0, os.getcwd())  # the tree this runs in, not an installed copy
    hashes = {}
    block_model_hashes(hashes)
    quickstart_hashes(hashes)
    if args.terrain is not None:
        terrain_hashes(args.terrain, hashes)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "hashes.json").write_text(json.dumps(hashes, indent=1, sort_keys=True))
    print(f"{len(hashes)} arrays hashed into {args.out / 'hashes.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
