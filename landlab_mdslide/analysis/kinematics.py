"""Kinematic and energetic summaries of a block-model run (an xarray record)."""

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


def mean_kinetic_energy(ds: xr.Dataset) -> xr.DataArray:
    """Kinetic energy per block at each record (``kinetic_energy / n_blocks``).

    Examples
    --------
    >>> import xarray as xr
    >>> ds = xr.Dataset({"kinetic_energy": ("time", [0.0, 4.0, 10.0], {"units": "J"})},
    ...                 coords={"block": [0, 1]})
    >>> mean_kinetic_energy(ds).values.tolist()
    [0.0, 2.0, 5.0]
    """
    out = ds.kinetic_energy / ds.sizes["block"]
    return out.assign_attrs(
        units=ds.kinetic_energy.attrs.get("units", ""), long_name="mean kinetic energy per block"
    )


def kinetic_energy_increments(ds: xr.Dataset) -> xr.DataArray:
    """Increments of the mean kinetic energy between successive records.

    With ``record_every=1`` these are the paper's per-step increments; their distribution
    (of the absolute, non-zero values) is the paper's Table 1.

    Examples
    --------
    >>> import xarray as xr
    >>> ds = xr.Dataset({"kinetic_energy": ("time", [0.0, 4.0, 10.0], {"units": "J"})},
    ...                 coords={"block": [0, 1]})
    >>> kinetic_energy_increments(ds).values.tolist()
    [2.0, 3.0]
    """
    ke = mean_kinetic_energy(ds)
    out = ke.diff("time")
    return out.assign_attrs(
        units=ke.attrs["units"], long_name="increment of the mean kinetic energy per record"
    )


def layer_displacement(ds: xr.Dataset, decimals: int = 6) -> xr.DataArray:
    """Relative mean displacement between adjacent vertical layers of a lattice, over time.

    Paper eq. "fukuzone": ``(1/N_r) sum_i (x_{i,j+1} - x_{i,j})`` over the ``N_r`` rows ``i``,
    for layers ``j`` (the columns of equal initial ``x0``), minus its initial value, so that
    it is zero for an intact lattice and large across a fracture.

    Returns
    -------
    DataArray, dims ``(time, layer_pair)``
        ``layer_pair = j`` holds layers ``j`` and ``j + 1`` (downslope).

    Examples
    --------
    >>> import numpy as np, xarray as xr
    >>> x0 = np.repeat([0.0, 1.0, 2.0], 2)            # 3 layers of 2 blocks
    >>> x = (x0 + np.array([0, 0, 0, 0, 0.5, 0.5]))[None]  # the last layer moved 0.5
    >>> ds = xr.Dataset({"x": (("time", "block"), x), "x0": ("block", x0),
    ...                  "y0": ("block", np.tile([0.0, 1.0], 3))})
    >>> layer_displacement(ds).values.tolist()
    [[0.0, 0.5]]
    """
    x0 = np.round(ds.x0.values, decimals)
    layers = np.unique(x0)
    index = np.searchsorted(layers, x0)
    counts = np.bincount(index, minlength=layers.size)
    if not (counts == counts[0]).all():
        raise ValueError(
            "layer_displacement needs a lattice: equal numbers of blocks per "
            f"layer of equal x0, got {counts.tolist()}"
        )
    shift = ds.x.values - ds.x0.values  # displacement of each block
    per_layer = np.stack([shift[:, index == j].mean(axis=1) for j in range(layers.size)], axis=1)
    rel = np.diff(per_layer, axis=1)
    return xr.DataArray(
        rel,
        dims=("time", "layer_pair"),
        coords={
            "time": ds.time.values if "time" in ds.coords else np.arange(rel.shape[0]),
            "layer_pair": np.arange(layers.size - 1),
        },
        attrs={
            "units": ds.x.attrs.get("units", ""),
            "long_name": "relative mean displacement of adjacent layers",
        },
    )
