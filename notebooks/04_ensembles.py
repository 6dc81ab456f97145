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
# # 04 · Ensembles on a LocalCluster
#
# One run of the block model is one draw: the blocks' friction and cohesion and the rough surface are random, and which block goes first, and when, changes with the seed. A question about the model (does the viscosity change when a slope fails, or only how it moves after?) needs many runs. `run_ensemble` runs one member per (parameters, seed) pair, serially or as Dask tasks, and gathers them into one `xarray.Dataset` with a `member` dimension; a member's numbers do not depend on where it ran (`docs/scale-out.md`). Here a sweep over the paper's three viscosities and a few seeds on a LocalCluster of two single-threaded workers.

# %%
import os
QUICK = bool(os.environ.get('CI'))  # CI runs a shorter version of the same notebook
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from dask.distributed import Client, LocalCluster
from landlab_mdslide.ensemble import run_ensemble
from landlab_mdslide.md import PAPER
viscosities = [0.05, 0.01, 0.0]
seeds = [0, 1] if QUICK else [0, 1, 2, 3]
params = [PAPER.replace(viscosity=v) for v in viscosities for _ in seeds]
member_seeds = [s for _ in viscosities for s in seeds]

# %% [markdown]
# Each member is a (parameters, seed) pair: the same seeds at every viscosity, so that a difference between viscosities is not a difference of surfaces. The workers are separate processes of one thread each; a scheduler address instead of the cluster (`client='tcp://host:8786'`) runs the same on a real cluster.

# %%
with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
        Client(cluster) as client:
    ens = run_ensemble(params, member_seeds, nx=40, ny=15,
                       n_steps=1500 if QUICK else 6000, record_every=20, client=client)
ens

# %% [markdown]
# ## What the sweep shows
#
# Three numbers per member, against viscosity, coloured by seed: the first trigger (in steps), the fraction of the blocks that ever moved, and how far the centre of mass had moved at the end. The first trigger lines up by seed, not by viscosity: nothing moves before it, so the drag has nothing to act on, and the seed's weakest block decides. What happens after does depend on the viscosity: without drag the slide runs farther.

# %%
first = ens.trigger_time.min('block') / PAPER.dt
moved = ens.trigger_time.notnull().mean('block')
speed = ens.com_shift.isel(time=-1)
fig, axes = plt.subplots(1, 3, figsize=(14, 4))
for ax, values, label in zip(axes, (first, moved, speed),
        ('first trigger [steps]', 'fraction moved', 'centre-of-mass shift at the end')):
    ax.scatter(ens.viscosity, values, c=ens.seed, cmap='viridis')
    ax.set_xlabel('viscosity'); ax.set_ylabel(label)

# %% [markdown]
# ## Same seeds, same numbers
#
# A member run again serially gives the same bits as on the cluster: the seed fixes the lattice and the surface, and each member runs on one thread in a fixed order.

# %%
again = run_ensemble(params[:1], member_seeds[:1], nx=40, ny=15,
                     n_steps=1500 if QUICK else 6000, record_every=20)
print('member 0, serial again, same bits:',
      bool(np.array_equal(again.x.isel(member=0), ens.x.isel(member=0), equal_nan=True)))

# %% [markdown]
# ## What to try next
#
# - More seeds, and the ensemble mean with its spread: `ens.groupby('viscosity')`.
# - `mdslide sweep --param viscosity 0.05 0 --seeds 0 1 2 --workers 2` does the same from the command line.
# - The paper's full experiment, ten seeds per case with confidence intervals: `mdslide reproduce` (`docs/reproduction.md`).
