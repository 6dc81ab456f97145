"""Matplotlib views of block-model runs. Each ``plot_*`` takes ``ax=None`` and returns it."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .analysis import mean_moving_speed

STATIC_COLOR, MOVING_COLOR = "tab:red", "tab:green"


def _axes(ax):
    return plt.subplots()[1] if ax is None else ax


def _label(da):
    return f"{da.attrs.get('long_name', da.name)} [{da.attrs.get('units', '')}]"


def plot_blocks(ds, time_index=-1, ax=None, size=6.0):
    """Blocks in the tangent plane at one record: static red, moving green (as the paper).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> ds = BlockModel.lattice(6, 3, Parameters()).run(10, record_every=10)
    >>> plot_blocks(ds).get_xlabel()
    'downslope position [L]'
    """
    ax = _axes(ax)
    snap = ds.isel(time=time_index)
    moving = snap.moving.values.astype(bool)
    for mask, color, label in ((~moving, STATIC_COLOR, "static"),
                               (moving, MOVING_COLOR, "moving")):
        ax.scatter(snap.x.values[mask], snap.y.values[mask], s=size, c=color, label=label)
    ax.set_aspect("equal")
    ax.set_xlabel(_label(ds.x))
    ax.set_ylabel(_label(ds.y))
    ax.set_title(f"t = {float(snap.time):g} {ds.time.attrs.get('units', '')}")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_mean_velocity(ds, ax=None, **kwargs):
    """Mean speed of the moving blocks against time (paper fig. "mean velocity").

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> ds = BlockModel.lattice(6, 3, Parameters()).run(10)
    >>> plot_mean_velocity(ds).get_ylabel()
    'mean speed of the moving blocks [L T-1]'
    """
    ax = _axes(ax)
    speed = mean_moving_speed(ds)
    ax.plot(ds.time.values, speed.values, **kwargs)
    ax.set_xlabel(_label(ds.time))
    ax.set_ylabel(_label(speed))
    return ax


def plot_trigger_times(ds, ax=None):
    """Map of the blocks' first-motion times at their initial positions (grey: never)."""
    ax = _axes(ax)
    t = ds.trigger_time.values
    never = ~np.isfinite(t)
    ax.scatter(ds.x0.values[never], ds.y0.values[never], s=6, c="lightgrey", label="never")
    sc = ax.scatter(ds.x0.values[~never], ds.y0.values[~never], s=6, c=t[~never],
                    cmap="viridis")
    plt.colorbar(sc, ax=ax, label=_label(ds.trigger_time).replace(" (NaN: never moved)", ""))
    ax.set_aspect("equal")
    ax.set_xlabel(_label(ds.x0))
    ax.set_ylabel(_label(ds.y0))
    ax.legend(loc="upper right", fontsize="small")
    return ax
