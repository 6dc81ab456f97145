"""Kinematic summaries of a block-model run."""

from __future__ import annotations

import numpy as np
import xarray as xr


def mean_moving_speed(ds: xr.Dataset) -> xr.DataArray:
    """Mean speed of the moving blocks per record (the paper's "landslide mean velocity").

    NaN at records where no block moves.

    Examples
    --------
    >>> import numpy as np, xarray as xr
    >>> ds = xr.Dataset({"vx": (("time", "block"), [[3.0, 0.0], [0.0, 0.0]]),
    ...                  "vy": (("time", "block"), [[4.0, 0.0], [0.0, 0.0]]),
    ...                  "moving": (("time", "block"), [[True, False], [False, False]])})
    >>> mean_moving_speed(ds).values
    array([ 5., nan])
    """
    speed = np.hypot(ds.vx, ds.vy)
    out = speed.where(ds.moving).mean("block")
    units = ds.vx.attrs.get("units", "")
    return out.assign_attrs(units=units, long_name="mean speed of the moving blocks")
