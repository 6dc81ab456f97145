"""Command line: ``mdslide paper`` runs the paper's experiment with the block model alone."""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np


def _paper(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import plot
    from .md import PAPER, BlockModel

    params = PAPER.replace(viscosity=args.viscosity)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    model = BlockModel.lattice(args.nx, args.ny, params, seed=args.seed)
    ds = model.run(args.steps, record_every=args.record_every, progress=None)
    ds.to_netcdf(out / "paper_run.nc")

    fig, axes = plt.subplots(3, 1, figsize=(10, 9), constrained_layout=True)
    moving = ds.n_moving.values
    snap = int(np.argmax(moving)) if moving.any() else -1
    plot.plot_blocks(ds, time_index=snap, ax=axes[0])
    plot.plot_blocks(ds, time_index=-1, ax=axes[1])
    plot.plot_trigger_times(ds, ax=axes[2])
    fig.savefig(out / "paper_blocks.png", dpi=120)
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    plot.plot_mean_velocity(ds, ax=ax)
    fig.savefig(out / "paper_mean_velocity.png", dpi=120)

    steps = model.trigger_time / params.dt
    moved = np.isfinite(steps)
    lines = [
        f"paper experiment: {args.nx} x {args.ny} blocks, viscosity {params.viscosity}, "
        f"{args.steps} steps of dt = {params.dt}, seed {args.seed}",
        f"first trigger at step {int(np.nanmin(steps)) if moved.any() else 'never'}; "
        f"{int(moved.sum())} of {model.n_blocks} blocks moved at least once",
        f"moving at the end: {int(moving[-1]) if moving.size else 0}; onsets of motion: "
        f"{int(ds.n_started.sum())}; re-sticking events: {int(ds.n_stopped.sum())}",
        f"broken bonds: {model.n_broken} of {model.n_bonds}; centre of mass moved "
        f"{float(ds.x_com[-1] - ds.x_com[0]) if ds.sizes['time'] else 0.0:.3f} downslope",
        f"wrote {out / 'paper_run.nc'}, {out / 'paper_blocks.png'}, "
        f"{out / 'paper_mean_velocity.png'}",
    ]
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mdslide", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    paper = sub.add_parser("paper", help="the paper's experiment with the block model alone")
    paper.add_argument("--nx", type=int, default=60, help="blocks downslope (default 60)")
    paper.add_argument("--ny", type=int, default=20, help="blocks across (default 20)")
    paper.add_argument("--steps", type=int, default=3000, help="steps (default 3000)")
    paper.add_argument("--record-every", type=int, default=10)
    paper.add_argument("--viscosity", type=float, default=0.01,
                       help="viscous drag mu: the paper's 0.05, 0.01 or 0 (default 0.01)")
    paper.add_argument("--seed", type=int, default=0)
    paper.add_argument("--out", default="mdslide_paper", help="output folder")
    paper.set_defaults(func=_paper)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ValueError as err:  # bad parameters: say what, not a traceback
        print(f"mdslide: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
