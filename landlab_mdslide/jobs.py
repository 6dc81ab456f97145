"""The package's main job: a storm on a landscape, hour by hour, with files written out."""

from __future__ import annotations

import dataclasses
import math
import pathlib

import numpy as np
import xarray as xr
from tqdm.auto import tqdm

from .component import MDShallowLandslider

#: Fields recorded every hour in ``fields.nc``.
RECORDED = (
    "soil__depth",
    "topographic__elevation",
    "soil_water__depth",
    "soil__relative_wetness",
    "landslide__factor_of_safety",
    "landslide__unstable_mask",
    "landslide__failed",
    "landslide__displacement",
    "landslide__trigger_time",
    "landslide__erosion",
    "landslide__deposition",
    "landslide__cumulative_erosion",
    "landslide__cumulative_deposition",
)


def load_dem(path, soil_depth_m=1.0):
    """Read a grid from an ESRI ASCII DEM (``landlab.io.esri_ascii``) or a GeoTIFF.

    A ``.tif`` / ``.tiff`` file is read with rasterio (the ``geo`` extra; band 1, square
    north-up cells; :mod:`landlab_mdslide.rasters`), its georeference by
    :func:`read_georeference`. Nodata nodes are closed.

    Nodes holding the file's ``NODATA_VALUE`` (or a non-finite elevation) are closed; their
    elevation is left at the nodata value (-9999 where the file gives none), so it stays
    finite for Landlab components, and their ``soil__depth`` is 0.

    Parameters
    ----------
    path : str or path-like
        ESRI ASCII grid with square cells (a ``CELLSIZE`` header), read at nodes, or a
        GeoTIFF.
    soil_depth_m : float or array_like of float, optional
        Soil depth, m: one value for every node, or one per node (Landlab node order, flat
        or shaped like the grid). Must be finite and >= 0 on the valid nodes.

    Returns
    -------
    landlab.RasterModelGrid
        With node fields ``topographic__elevation`` and ``soil__depth``.

    Raises
    ------
    ValueError
        For a missing, unreadable or empty file, a directory, a file without a valid ESRI
        ASCII header, non-square cells (``DX``/``DY`` headers), ``CELLSIZE <= 0``, data that
        do not fit the header, a DEM with no valid cell, or a bad ``soil_depth_m``.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from landlab import RasterModelGrid
    >>> from landlab.io import esri_ascii
    >>> demo = RasterModelGrid((4, 5), xy_spacing=10.0)
    >>> _ = demo.add_field("topographic__elevation", 0.5 * demo.y_of_node, at="node")
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "demo.asc"
    >>> _ = path.write_text(esri_ascii.dump(demo, name="topographic__elevation"))
    >>> grid = load_dem(path, soil_depth_m=1.2)
    >>> grid.shape, float(grid.at_node["soil__depth"].max())
    ((4, 5), 1.2)
    """
    from landlab import RasterModelGrid

    from . import rasters
    from .terrain import _soil_depth_at_nodes

    raster = rasters.read_raster(path, "DEM")
    grid = RasterModelGrid(
        raster.values.shape, xy_spacing=raster.dx, xy_of_lower_left=raster.xy_of_lower_left
    )
    z = np.where(np.isnan(raster.values), raster.nodata, raster.values).ravel()
    grid.add_field("topographic__elevation", z, at="node")
    grid.set_nodata_nodes_to_closed(grid.at_node["topographic__elevation"], raster.nodata)
    closed = grid.status_at_node == grid.BC_NODE_IS_CLOSED
    if closed.all():
        raise ValueError(f"DEM {path} has no valid cells (all are nodata)")
    grid.add_field(
        "soil__depth", _soil_depth_at_nodes(soil_depth_m, grid.shape, closed), at="node"
    )
    return grid


def load_raster_like(path, grid, *, what="raster"):
    """Read an ESRI ASCII raster (or a GeoTIFF) of ``grid``'s nodes: its values, nodata NaN.

    The raster must have the grid's shape, cell size and lower-left corner (the DEM's
    header), so that its cells are the grid's nodes.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from landlab import RasterModelGrid
    >>> from landlab.io import esri_ascii
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> ids = grid.add_zeros("mass__wasting_id", at="node")
    >>> ids[5] = 1
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "ids.asc"
    >>> _ = path.write_text(esri_ascii.dump(grid, name="mass__wasting_id"))
    >>> load_raster_like(path, grid).nonzero()[0].tolist()
    [5]
    """
    from . import rasters

    raster = rasters.read_raster(path, what)
    there = (raster.values.shape, raster.dx, raster.xy_of_lower_left)
    values = raster.values.ravel()
    here = (grid.shape, grid.dx, tuple(grid.xy_of_lower_left))
    placed = np.allclose((there[1], *there[2]), (here[1], *here[2]), rtol=0.0, atol=1e-6 * grid.dx)
    if there[0] != here[0] or not placed:
        raise ValueError(
            f"{what} {path} is not on the DEM's grid: {there[0][1]} x {there[0][0]} cells of "
            f"{there[1]:g} m from {there[2]}, the DEM has {here[0][1]} x {here[0][0]} of "
            f"{here[1]:g} m from {here[2]}"
        )
    return values


def read_georeference(path):
    """Return the :class:`~landlab_mdslide.rasters.Georeference` of a GeoTIFF, else None.

    ESRI ASCII files carry no CRS; their outputs are written as they came.
    """
    from . import rasters

    return rasters.georeference_in(path)


def step_ends_h(storm_hours, dry_hours):
    """Return the ends of the steps of a storm and its dry spell (h): each hour, the storm's end.

    Examples
    --------
    >>> step_ends_h(2, 1)
    [1.0, 2.0, 3.0]
    >>> step_ends_h(1.5, 0.75)
    [1.0, 1.5, 2.0, 2.25]
    """
    total = float(storm_hours) + float(dry_hours)
    ends = {float(h) for h in range(1, math.ceil(total))} | {float(storm_hours), total}
    return sorted(end for end in ends if 0.0 < end <= total)


def run_storm(
    grid,
    *,
    rain_mm_per_hr=25.0,
    storm_hours=8,
    dry_hours=2,
    progress=None,
    provenance=None,
    **component_kwargs,
):
    """Run ``MDShallowLandslider`` hourly through a storm and a dry spell.

    Hours may be fractional: the steps end on every whole hour and at the storm's end.
    Returns the component and an :class:`xarray.Dataset` of :data:`RECORDED` fields at the
    start and at the end of every step (dims ``time, y, x``; ``time`` in hours since the
    start of the storm, from 0), with the package version, the component's options and
    ``provenance`` (a dict, e.g. the input files and their checksums) in its attributes.

    Examples
    --------
    >>> from landlab_mdslide.synthetic import hillslope_hollow
    >>> grid = hillslope_hollow(shape=(12, 8))
    >>> slider, fields = run_storm(grid, storm_hours=1, dry_hours=0.5, progress=False)
    >>> fields.time.values.tolist(), fields.landslide__factor_of_safety.attrs["units"]
    ([0.0, 1.0, 1.5], '-')
    """
    for name, hours_given in (("storm_hours", storm_hours), ("dry_hours", dry_hours)):
        if not (math.isfinite(hours_given) and hours_given >= 0):
            raise ValueError(f"{name} must be a finite number of hours >= 0, got {hours_given!r}")
    if storm_hours + dry_hours <= 0:
        raise ValueError("storm_hours + dry_hours must be > 0: nothing to run")
    rain = grid.add_zeros("rainfall__flux", at="node", clobber=True)
    slider = MDShallowLandslider(grid, **component_kwargs)
    frames, hours, now = [_frame(grid)], [0.0], 0.0
    for end in tqdm(
        step_ends_h(storm_hours, dry_hours),
        desc="storm",
        unit="step",
        disable=progress is False if progress is not None else None,
    ):
        rain[:] = rain_mm_per_hr if end <= storm_hours else 0.0
        slider.run_one_step((end - now) * 3600.0)
        frames.append(_frame(grid))
        hours.append(end)
        now = end
    fields = _fields_dataset(grid, frames, hours, rain_mm_per_hr, storm_hours)
    fields.attrs.update(_provenance(slider, provenance))
    return slider, fields


def _frame(grid):
    return {name: grid.at_node[name].reshape(grid.shape).copy() for name in RECORDED}


def _provenance(slider, extra):
    """Attributes that say how a run was made: version, options, inputs (netCDF-safe)."""
    import json

    from ._version import __version__

    options = dataclasses.asdict(slider.options)
    attrs = {
        "source": f"landlab_mdslide {__version__}",
        "landlab_mdslide_version": __version__,
        "component_options": json.dumps(options, sort_keys=True, default=repr),
        "history": "landlab_mdslide.jobs.run_storm",
    }
    attrs.update({key: str(value) for key, value in (extra or {}).items()})
    return attrs


def _fields_dataset(grid, frames, hours, rain_mm_per_hr, storm_hours):
    y = grid.y_of_node.reshape(grid.shape)[:, 0]
    x = grid.x_of_node.reshape(grid.shape)[0]
    data = {}
    for name in RECORDED:
        info = MDShallowLandslider._info[name]
        stack = np.stack([f[name] for f in frames])
        if stack.dtype == bool:
            stack = stack.astype(np.int8)
        data[name] = (
            ("time", "y", "x"),
            stack,
            {"units": info["units"], "long_name": info["doc"].strip()},
        )
    coords = {
        "time": ("time", np.asarray(hours), {"units": "h", "long_name": "storm time"}),
        "y": ("y", y, {"units": "m"}),
        "x": ("x", x, {"units": "m"}),
    }
    attrs = {"rain_mm_per_hr": rain_mm_per_hr, "storm_hours": storm_hours}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def file_checksum(path):
    """Return the SHA-256 of a file's bytes (hex), for a run's provenance."""
    import hashlib

    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def summarise(grid, slider, fields):
    """Failed area, separate landslides, where the first triggered, volumes: lines of text.

    Landslides are the 8-connected groups of failed nodes. The first trigger is placed by
    its map position and its drainage area (the flow routing the soil water used), with
    that area's percentile among the core nodes: a hollow collects far more than the slope
    around it.

    Examples
    --------
    >>> from landlab_mdslide.synthetic import hillslope_hollow
    >>> grid = hillslope_hollow(shape=(12, 8))
    >>> slider, fields = run_storm(grid, storm_hours=1, dry_hours=0, progress=False)
    >>> summarise(grid, slider, fields)[1]
    'failed area: 0 m2 (0 nodes) in 0 separate landslides'
    """
    from scipy import ndimage

    cell = grid.dx * grid.dy
    at = grid.at_node
    failed = at["landslide__failed"]
    _, n_slides = ndimage.label(failed.reshape(grid.shape), structure=np.ones((3, 3)))
    moved_m3 = float(at["landslide__cumulative_erosion"].sum() * cell)
    trig = at["landslide__trigger_time"]
    if np.isfinite(trig).any():
        node = int(np.nanargmin(trig))
        area = slider.drainage_area
        core = area[grid.core_nodes]
        rank = 1 + int(np.count_nonzero(core > area[node]))  # 1: the largest
        # the soil water of a step's end holds through it: a trigger is dated to the step
        step = " (the step that starts then)" if slider.options.hydrology == "topmodel" else ""
        together = int(np.count_nonzero(trig == trig[node]))
        first = (
            f"first trigger: {trig[node] / 3600.0:.2f} h{step} at x = "
            f"{grid.x_of_node[node]:.0f} m, y = {grid.y_of_node[node]:.0f} m, drainage area "
            f"{area[node]:.0f} m2 ({_ordinal(rank)} largest of {core.size} core nodes)"
            + ("" if together == 1 else f", one of {together} nodes that triggered then")
        )
    else:
        first = "first trigger: none"
    return [
        f"grid: {grid.shape[0]} x {grid.shape[1]} nodes of {grid.dx:g} m; "
        f"storm {fields.attrs['rain_mm_per_hr']:g} mm/h for {fields.attrs['storm_hours']:g} h, "
        f"then dry to {fields.time.values[-1]:g} h",
        f"failed area: {failed.sum() * cell:.0f} m2 ({int(failed.sum())} nodes) in "
        f"{n_slides} separate landslides",
        first,
        f"soil volume moved: {moved_m3:.1f} m3; exported off the grid: "
        f"{slider.exported_volume:.1f} m3; largest displacement: "
        f"{at['landslide__displacement'].max():.1f} m",
    ]


def _ordinal(k):
    """Return ``k`` as an English ordinal: 1st, 2nd, 3rd, 4th, 11th, 21st...

    Examples
    --------
    >>> [_ordinal(k) for k in (1, 2, 3, 4, 11, 12, 13, 21, 102)]
    ['1st', '2nd', '3rd', '4th', '11th', '12th', '13th', '21st', '102nd']
    """
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def write_outputs(grid, slider, fields, out, georeference=None):
    """``fields.nc``, four PNG maps and ``summary.txt`` in folder ``out``.

    With a ``georeference`` (:func:`read_georeference` of a GeoTIFF DEM), every recorded
    field's end state is also written as a GeoTIFF in ``out/geotiff/`` with the DEM's CRS
    and transform, and ``fields.nc`` carries them as a CF ``spatial_ref`` grid mapping.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from landlab_mdslide.synthetic import hillslope_hollow
    >>> grid = hillslope_hollow(shape=(12, 8))
    >>> slider, fields = run_storm(grid, storm_hours=1, dry_hours=0, progress=False)
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> _ = write_outputs(grid, slider, fields, out)
    >>> sorted(p.name for p in out.iterdir())[:3]
    ['displacement.png', 'erosion_deposition.png', 'factor_of_safety.png']
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from landlab.plot import imshow_grid

    from .plot import (
        plot_erosion_deposition_map,
        plot_factor_of_safety_map,
        plot_trigger_time_map,
    )

    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if georeference is not None:
        fields = _with_grid_mapping(fields, georeference)
    fields.to_netcdf(out / "fields.nc")
    written = []
    # trigger time is NaN where nothing triggered, FS inf where nothing drives: the helpers
    # draw those as their own colours; erosion and deposition each get their own scale
    for name, draw in (
        ("factor_of_safety.png", plot_factor_of_safety_map),
        ("trigger_time.png", plot_trigger_time_map),
        ("erosion_deposition.png", plot_erosion_deposition_map),
    ):
        fig, ax = plt.subplots(figsize=(6, 7))
        draw(grid, ax=ax)
        fig.savefig(out / name, dpi=110, bbox_inches="tight")
        plt.close(fig)
        written.append(out / name)
    fig = plt.figure(figsize=(5, 7))
    label = "displacement [m]"
    imshow_grid(grid, "landslide__displacement", cmap="magma_r", colorbar_label=label)
    plt.title(label)
    fig.savefig(out / "displacement.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    written.insert(2, out / "displacement.png")
    if georeference is not None:
        written += _write_geotiffs(grid, out / "geotiff", georeference)
    lines = summarise(grid, slider, fields)
    lines.append(
        "wrote " + ", ".join(str(p) for p in [out / "fields.nc", *written, out / "summary.txt"])
    )
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    return lines


def _with_grid_mapping(fields, georeference):
    """``fields`` with a CF ``spatial_ref`` grid mapping: the CRS and transform of the DEM."""
    fields = fields.assign_coords(spatial_ref=((), 0, georeference.cf_attrs()))
    for name in fields.data_vars:
        fields[name].attrs["grid_mapping"] = "spatial_ref"
    return fields


def _write_geotiffs(grid, folder, georeference):
    """Each recorded field's end state as ``folder/<field>.tif``; return the paths."""
    from . import rasters

    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in RECORDED:
        path = folder / f"{name}.tif"
        rasters.write_geotiff(path, grid, grid.at_node[name], georeference)
        paths.append(path)
    return paths
