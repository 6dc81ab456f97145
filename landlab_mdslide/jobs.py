"""The package's main job: a storm on a landscape, hour by hour, with files written out."""

from __future__ import annotations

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
    """Read a grid from an ESRI ASCII DEM (``landlab.io.esri_ascii``), nodata nodes closed.

    Nodes holding the file's ``NODATA_VALUE`` (or a non-finite elevation) are closed; their
    elevation is left at the nodata value (-9999 where the file gives none), so it stays
    finite for Landlab components, and their ``soil__depth`` is 0.

    Parameters
    ----------
    path : str or path-like
        ESRI ASCII grid with square cells (a ``CELLSIZE`` header), read at nodes.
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
    from landlab.io import esri_ascii

    from .terrain import _read_dem_text, _soil_depth_at_nodes

    text = _read_dem_text(path)
    try:
        nodata = float(esri_ascii.parse(text).get("nodata_value", -9999.0))
        grid = esri_ascii.loads(text, name="topographic__elevation", at="node")
    except (esri_ascii.EsriAsciiError, ValueError, TypeError, KeyError) as err:
        message = " ".join(str(err).split())
        raise ValueError(f"bad ESRI ASCII DEM {path}: {message}") from None
    z = grid.at_node["topographic__elevation"]
    fill = nodata if np.isfinite(nodata) else -9999.0
    z[~np.isfinite(z)] = fill
    grid.set_nodata_nodes_to_closed(z, fill)
    closed = grid.status_at_node == grid.BC_NODE_IS_CLOSED
    if closed.all():
        raise ValueError(f"DEM {path} has no valid cells (all are nodata)")
    grid.add_field(
        "soil__depth", _soil_depth_at_nodes(soil_depth_m, grid.shape, closed), at="node"
    )
    return grid


def run_storm(
    grid, *, rain_mm_per_hr=25.0, storm_hours=8, dry_hours=2, progress=None, **component_kwargs
):
    """Run ``MDShallowLandslider`` hourly through a storm and a dry spell.

    Returns the component and an :class:`xarray.Dataset` of :data:`RECORDED` fields per hour
    (dims ``time, y, x``; ``time`` in hours since the start of the storm).

    Examples
    --------
    >>> from landlab_mdslide.synthetic import hillslope_hollow
    >>> grid = hillslope_hollow(shape=(12, 8))
    >>> slider, fields = run_storm(grid, storm_hours=1, dry_hours=1, progress=False)
    >>> fields.sizes["time"], fields.landslide__factor_of_safety.attrs["units"]
    (2, '-')
    """
    rain = grid.add_zeros("rainfall__flux", at="node", clobber=True)
    slider = MDShallowLandslider(grid, **component_kwargs)
    frames, hours = [], []
    total = storm_hours + dry_hours
    for hour in tqdm(
        range(total),
        desc="storm",
        unit="h",
        disable=progress is False if progress is not None else None,
    ):
        rain[:] = rain_mm_per_hr if hour < storm_hours else 0.0
        slider.run_one_step(3600.0)
        frames.append({name: grid.at_node[name].reshape(grid.shape).copy() for name in RECORDED})
        hours.append(hour + 1.0)
    return slider, _fields_dataset(grid, frames, hours, rain_mm_per_hr, storm_hours)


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
        rank = 100.0 * float(np.mean(area[grid.core_nodes] < area[node]))
        # the soil water of a step's end holds through it: a trigger is dated to the step
        step = " (the hour that starts then)" if slider.options.hydrology == "topmodel" else ""
        together = int(np.count_nonzero(trig == trig[node]))
        first = (
            f"first trigger: {trig[node] / 3600.0:.2f} h{step} at x = "
            f"{grid.x_of_node[node]:.0f} m, y = {grid.y_of_node[node]:.0f} m, drainage area "
            f"{area[node]:.0f} m2 (larger than at {rank:.0f} % of the core nodes)"
            + ("" if together == 1 else f", one of {together} nodes that triggered then")
        )
    else:
        first = "first trigger: none"
    return [
        f"grid: {grid.shape[0]} x {grid.shape[1]} nodes of {grid.dx:g} m; "
        f"storm {fields.attrs['rain_mm_per_hr']:g} mm/h for {fields.attrs['storm_hours']} h, "
        f"then dry to {fields.time.values[-1]:g} h",
        f"failed area: {failed.sum() * cell:.0f} m2 ({int(failed.sum())} nodes) in "
        f"{n_slides} separate landslides",
        first,
        f"soil volume moved: {moved_m3:.1f} m3; exported off the grid: "
        f"{slider.exported_volume:.1f} m3; largest displacement: "
        f"{at['landslide__displacement'].max():.1f} m",
    ]


def write_outputs(grid, slider, fields, out):
    """``fields.nc``, four PNG maps and ``summary.txt`` in folder ``out``.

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

    from .plot import plot_factor_of_safety_map, plot_trigger_time_map

    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    fields.to_netcdf(out / "fields.nc")
    change = (
        grid.at_node["landslide__cumulative_deposition"]
        - grid.at_node["landslide__cumulative_erosion"]
    )
    written = []
    # trigger time is NaN where nothing triggered, FS inf where nothing drives: the helpers
    # draw those as their own colours
    for name, draw in (
        ("factor_of_safety.png", plot_factor_of_safety_map),
        ("trigger_time.png", plot_trigger_time_map),
    ):
        fig, ax = plt.subplots(figsize=(5, 7))
        draw(grid, ax=ax)
        fig.savefig(out / name, dpi=110, bbox_inches="tight")
        plt.close(fig)
        written.append(out / name)
    maps = {
        "displacement.png": (
            grid.at_node["landslide__displacement"],
            "displacement [m]",
            "magma_r",
            None,
        ),
        "erosion_deposition.png": (
            change,
            "deposition - erosion [m]",
            "RdBu",
            float(np.abs(change).max()) or 1.0,
        ),
    }
    for name, (values, label, cmap, limit) in maps.items():
        fig = plt.figure(figsize=(5, 7))
        kwargs = {"vmin": -limit, "vmax": limit} if limit else {}
        imshow_grid(grid, values, cmap=cmap, colorbar_label=label, plot_name=label, **kwargs)
        fig.savefig(out / name, dpi=110, bbox_inches="tight")
        plt.close(fig)
        written.append(out / name)
    lines = summarise(grid, slider, fields)
    lines.append(
        "wrote " + ", ".join(str(p) for p in [out / "fields.nc", *written, out / "summary.txt"])
    )
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    return lines
