"""The parameter scan behind the paper preset (docs/model.md, "The preset").

Runs the 60 x 20 lattice for 3000 steps at viscosity 0.01 over a grid of wet static friction,
wet dynamic friction and bond stiffness (all else at the preset) and prints a Markdown table.

    python docs/preset_scan.py
"""

import itertools

import numpy as np

from landlab_mdslide.md import PAPER, BlockModel


def summarise(params, seed):
    model = BlockModel.lattice(60, 20, params, seed=seed)
    ds = model.run(3000, record_every=10)
    steps = model.trigger_time / params.dt
    moved = np.isfinite(steps)
    return (
        int(np.nanmin(steps)) if moved.any() else None,
        int(moved.sum()),
        int(ds.n_moving[-1]),
        model.n_broken,
        int(ds.n_stopped.sum()),
        float(ds.x_com[-1] - ds.x_com[0]),
    )


def main():
    print(
        "| mu_slow | mu_dlow | stiffness | seed | first trigger (step) | ever moved | "
        "moving at end | broken bonds | re-sticks | COM shift |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for mu_slow, mu_dlow, k in itertools.product([0.585, 0.6], [0.575, 0.58, 0.59], [4.0, 8.0]):
        params = PAPER.replace(mu_slow=mu_slow, mu_dlow=mu_dlow, stiffness=k)
        for seed in (0, 1):
            first, moved, end, broken, resticks, shift = summarise(params, seed)
            print(
                f"| {mu_slow} | {mu_dlow} | {k:g} | {seed} | {first} | {moved} | {end} | "
                f"{broken} | {resticks} | {shift:.2f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
