"""Kinematic and energetic summaries of a block-model run (an xarray record).

The event increments of :func:`kinetic_energy_increments` end at the peak of a rise, not at
the record where no block moves any more: once a slide of the paper's lattice is under way
some block is always moving (``n_moving > 0`` from the first trigger to the end of the run at
each of the paper's viscosities, seeds 0-4 at 2000 steps and seed 0 at 15000), so that rule
would merge every event into one; and a block at rest has no kinetic energy, so the peak
comes no later than the moment the motion stops.

Which definition can have the shapes of the paper's Table 1: its Gaussian at viscosity
0.05 (``b1 = 25.26``, ``c1 = 3.901``, so ``sigma = sqrt(c1 / 2) = 1.40``) peaks 18
``sigma`` away from zero. ``"absolute"`` cannot: its histogram always peaks at 0. Nor can
``"signed"``: rises and falls alternate, so it is centred near 0 (its values sum to only
``KE_last - KE_first``). Only ``"event"`` could, being one value per event, the energy
that event added. With this package's preset it does not give the paper's Gaussian: on
the 60 x 20 paper lattice (seed 0 at 15000 steps, seeds 0-4 at 2000, viscosity 0.05, 0.01
and 0) the event histograms fall away from zero at every viscosity. Their Gaussian fits
centre within 1.5 ``sigma`` of zero, mostly at or below it, and no viscosity turns the
shape from Gaussian to power law.
"""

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


#: The definitions of :func:`kinetic_energy_increments`.
KE_INCREMENT_DEFINITIONS = ("signed", "absolute", "event")


def kinetic_energy_increments(ds: xr.Dataset, definition="signed", *, retriggers=True):
    """Increments of the mean kinetic energy per block, by one of three definitions.

    ``KE_t`` is :func:`mean_kinetic_energy` at record ``t``. With ``record_every=1`` the
    records are the paper's steps.

    * ``"signed"`` (the default, and what this function has always returned): the per-record
      increments ``dKE_t = KE_{t+1} - KE_t``, ``n_records - 1`` values that sum to
      ``KE_last - KE_first``.
    * ``"absolute"``: ``|dKE_t|``, the samples :mod:`landlab_mdslide.reproduction.measure`
      fits for Table 1 (it then drops those below a noise floor).
    * ``"event"``: one value per event of motion, the kinetic energy it adds. An event's
      *onset* is a record ``t_on >= 1`` with an onset of motion (``n_started > 0``; see
      ``retriggers``) after a record without one. Its *end* is the record at which the kinetic
      energy stops rising: the first ``s >= t_on`` with ``KE_{s+1} <= KE_s``, its peak. The
      value is ``KE_end - KE_{t_on - 1}``: from the last record before the onset, whose kick
      is already in ``KE_{t_on}``, to the peak. Three rules close the definition:

      - an event that is still rising when the next event begins ends at the record before
        that onset, so events never overlap and the values of a rising stretch add up to
        its whole rise;
      - an event still rising at the end of the record has no peak and is left out, as is an
        onset at the first record (the energy before it is not recorded);
      - the value may be negative (the blocks already moving slowed more than the new ones
        gained); the positive-only laws of
        :func:`~landlab_mdslide.analysis.fit_distribution` drop those.

      Why the peak, and which definition could give the paper's Table 1: see the
      module's docstring.

    Parameters
    ----------
    ds : xarray.Dataset
        A record with ``kinetic_energy`` (and a ``block`` dimension); ``"event"`` also needs
        ``n_started`` (and ``trigger_time`` with ``retriggers=False``).
    definition : {"signed", "absolute", "event"}
        Which increments.
    retriggers : bool
        ``"event"`` only: whether a block that stuck and starts again makes an onset (the
        default, as in :func:`~landlab_mdslide.analysis.onset_steps`), or only first
        motions do.

    Returns
    -------
    xarray.DataArray
        ``"signed"``, ``"absolute"``: dim ``time`` (the later record of each pair).
        ``"event"``: dim ``event``, with coordinates ``onset_step`` and ``end_step`` (record
        steps; record indices if the record has no ``step``).

    Examples
    --------
    >>> import xarray as xr
    >>> ds = xr.Dataset({"kinetic_energy": ("time", [0.0, 4.0, 10.0], {"units": "J"})},
    ...                 coords={"block": [0, 1]})
    >>> kinetic_energy_increments(ds).values.tolist()
    [2.0, 3.0]
    >>> ds = xr.Dataset({"kinetic_energy": ("time", [2.0, 6.0, 10.0, 4.0, 4.0, 8.0, 6.0]),
    ...                  "n_started": ("time", [0, 1, 0, 0, 3, 0, 0])},
    ...                 coords={"block": [0, 1], "step": ("time", range(1, 8))})
    >>> kinetic_energy_increments(ds, "absolute").values.tolist()
    [2.0, 2.0, 3.0, 0.0, 2.0, 1.0]
    >>> ev = kinetic_energy_increments(ds, "event")  # mean KE 1 -> 5, then 2 -> 4
    >>> ev.values.tolist(), ev.onset_step.values.tolist(), ev.end_step.values.tolist()
    ([4.0, 2.0], [2, 5], [3, 6])
    """
    if definition not in KE_INCREMENT_DEFINITIONS:
        raise ValueError(
            f"definition must be one of {KE_INCREMENT_DEFINITIONS}, got {definition!r}"
        )
    ke = mean_kinetic_energy(ds)
    units = ke.attrs["units"]
    if definition == "event":
        return _event_increments(ds, ke.values, units, retriggers)
    out = ke.diff("time")
    long_name = "increment of the mean kinetic energy per record"
    if definition == "absolute":
        out = abs(out)
        long_name = "absolute " + long_name
    return out.assign_attrs(units=units, long_name=long_name)


def _event_increments(ds, ke, units, retriggers):
    from .triggering import onset_mask

    onset = onset_mask(ds, retriggers=retriggers)
    n = ke.size
    starts = np.flatnonzero(onset[1:] & ~onset[:-1]) + 1  # onset after a quiet record
    falls = np.flatnonzero(ke[1:] <= ke[:-1])  # s with KE_{s+1} <= KE_s: a peak at s
    last = np.append(starts[1:] - 1, n - 1)  # an event ends before the next one begins
    k = np.searchsorted(falls, starts)
    if falls.size:
        peak = np.where(k < falls.size, falls[np.minimum(k, falls.size - 1)], n)
    else:  # the kinetic energy only rises: no event has peaked
        peak = np.full(starts.size, n)
    end = np.minimum(peak, last)
    closed = (peak <= last) | (last < n - 1)  # peaked, or cut by the next onset
    starts, end = starts[closed], end[closed]
    steps = ds.step.values if "step" in ds.coords else np.arange(n)
    return xr.DataArray(
        ke[end] - ke[starts - 1],
        dims="event",
        coords={"onset_step": ("event", steps[starts]), "end_step": ("event", steps[end])},
        attrs={
            "units": units,
            "long_name": "mean kinetic energy gained per event, onset to peak",
        },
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
