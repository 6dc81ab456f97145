"""Rasters in and out: ESRI ASCII, and GeoTIFF (rasterio, the ``geo`` extra) with its CRS.

:func:`read_raster` reads either kind as node values in Landlab's order (the one reader of
:func:`landlab_mdslide.jobs.load_dem` and :func:`~landlab_mdslide.jobs.load_raster_like`).

A GeoTIFF's rows run north to south and Landlab's nodes south to north: :func:`read_geotiff`
flips them, and :func:`write_geotiff` flips them back. Pixel centres are the nodes, so a grid
read from a GeoTIFF has the raster's cell size and its lower-left pixel centre as
``xy_of_lower_left``, and its :class:`Georeference` (the CRS and the affine transform) says
where it lies. ESRI ASCII files are read with :mod:`landlab.io.esri_ascii` and carry no
CRS.
"""

from __future__ import annotations

import pathlib
from dataclasses import dataclass

import numpy as np

#: File suffixes read as GeoTIFF (others as ESRI ASCII).
GEOTIFF_SUFFIXES = (".tif", ".tiff")
#: Nodata of the GeoTIFFs written (float64).
NODATA = -9999.0


@dataclass(frozen=True)
class Georeference:
    """Where a raster lies: its CRS and the affine transform of its pixel edges.

    ``crs_wkt`` is the CRS as WKT (``None`` if the file has none), ``transform`` the GDAL
    geotransform ``(x_left, dx, 0, y_top, 0, -dy)``.
    """

    crs_wkt: str | None
    transform: tuple

    def cf_attrs(self):
        """Return the attributes of a CF ``grid_mapping`` variable (``spatial_ref``).

        What rioxarray and GDAL read back from a netCDF file.
        """
        attrs = {"GeoTransform": " ".join(f"{v!r}" for v in self.transform)}
        if self.crs_wkt:
            attrs.update(crs_wkt=self.crs_wkt, spatial_ref=self.crs_wkt)
        return attrs


@dataclass(frozen=True)
class Raster:
    """A raster's node values and where they lie (:func:`read_raster`).

    ``values`` has shape ``(rows, cols)``, row 0 the southernmost, nodata as NaN;
    ``nodata`` is the file's marker (-9999 where it gives none or a non-finite one);
    ``georeference`` is a GeoTIFF's, ``None`` for ESRI ASCII.
    """

    values: np.ndarray
    dx: float
    xy_of_lower_left: tuple
    nodata: float
    georeference: Georeference | None


def read_raster(path, what="raster"):
    """Read an ESRI ASCII raster or a GeoTIFF (by its suffix) as a :class:`Raster`.

    Raises
    ------
    ValueError
        Naming ``what`` and the path: a file that cannot be read, a bad ESRI ASCII header
        (:func:`landlab_mdslide.terrain._read_dem_text`), a GeoTIFF whose cells are not
        square and north-up or not in metres.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from landlab import RasterModelGrid
    >>> from landlab.io import esri_ascii
    >>> grid = RasterModelGrid((2, 3), xy_spacing=10.0, xy_of_lower_left=(100.0, 0.0))
    >>> z = grid.add_field("z", [1.0, 2.0, 3.0, 4.0, -9999.0, 6.0], at="node")
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "z.asc"
    >>> _ = path.write_text(esri_ascii.dump(grid, name="z"))
    >>> raster = read_raster(path)
    >>> raster.values.tolist(), raster.dx, raster.xy_of_lower_left, raster.nodata
    ([[1.0, 2.0, 3.0], [4.0, nan, 6.0]], 10.0, (100.0, 0.0), -9999.0)
    """
    if is_geotiff(path):
        values, dx, xy, georeference = read_geotiff(path, what)
        return Raster(values, dx, xy, NODATA, georeference)
    from landlab.io import esri_ascii

    from .terrain import _read_dem_text

    text = _read_dem_text(path)
    try:
        nodata = float(esri_ascii.parse(text).get("nodata_value", NODATA))
        grid = esri_ascii.loads(text, name="values", at="node")
    except (esri_ascii.EsriAsciiError, ValueError, TypeError, KeyError) as err:
        message = " ".join(str(err).split())
        raise ValueError(f"bad ESRI ASCII {what} {path}: {message}") from None
    nodata = nodata if np.isfinite(nodata) else NODATA
    values = np.array(grid.at_node["values"], dtype=float).reshape(grid.shape)
    values[(values == nodata) | ~np.isfinite(values)] = np.nan
    xy = tuple(float(v) for v in grid.xy_of_lower_left)
    return Raster(values, float(grid.dx), xy, nodata, None)


def georeference_in(path):
    """Return the :class:`Georeference` of a GeoTIFF from its header (``None`` for others)."""
    if not is_geotiff(path):
        return None
    rasterio = _rasterio()
    with rasterio.open(path) as src:
        return _georeference(src.crs, src.transform)


def _georeference(crs, transform):
    return Georeference(crs.to_wkt() if crs else None, tuple(transform.to_gdal()))


def is_geotiff(path):
    """Tell whether ``path`` is read as a GeoTIFF (by its suffix)."""
    return pathlib.Path(path).suffix.lower() in GEOTIFF_SUFFIXES


def _rasterio():
    try:
        import rasterio
    except ImportError:
        raise ValueError(
            "GeoTIFF files need rasterio: pip install 'landlab_mdslide[geo]'"
        ) from None
    return rasterio


def read_geotiff(path, what="GeoTIFF"):
    """Read band 1 of a GeoTIFF as node values in Landlab's order.

    Returns
    -------
    values : numpy.ndarray
        Float values, shape ``(rows, cols)``, row 0 the southernmost; the file's nodata
        (and any non-finite value) as NaN.
    dx : float
        The cell size.
    xy_of_lower_left : tuple of float
        The lower-left pixel's centre.
    georeference : Georeference

    Raises
    ------
    ValueError
        For a file that cannot be read, or one whose cells are not square and north-up.
    """
    rasterio = _rasterio()
    path = pathlib.Path(path)
    if not path.is_file():
        raise ValueError(f"{what} file not found: {path}")
    try:
        with rasterio.open(path) as src:
            band = src.read(1, masked=True).astype(float)
            t, crs = src.transform, src.crs
    except rasterio.errors.RasterioError as err:
        raise ValueError(f"cannot read {what} {path}: {err}") from None
    if t.b != 0 or t.d != 0 or not (t.a > 0 and np.isclose(-t.e, t.a, rtol=1e-9)):
        raise ValueError(
            f"{what} {path} must have square, north-up cells (no rotation); its transform "
            f"is {tuple(t)[:6]}"
        )
    _check_metres(crs, path, what)
    values = np.ma.filled(band, np.nan)[::-1].copy()
    values[~np.isfinite(values)] = np.nan
    rows = values.shape[0]
    xy = (t.c + 0.5 * t.a, t.f + rows * t.e - 0.5 * t.e)
    return values, float(t.a), xy, _georeference(crs, t)


def _check_metres(crs, path, what):
    """ValueError for a CRS whose horizontal unit is not the metre (degrees, feet).

    The component reads cell sizes and elevations in metres; a DEM in a geographic CRS (as
    SRTM is shipped) or in US survey feet would give wrong slopes in silence. Files with no
    CRS are taken as metres. Elevations are not checked: say them in metres too.
    """
    if crs is None:
        return
    if crs.is_geographic:
        raise ValueError(
            f"{what} {path} is in a geographic CRS (cells in degrees): reproject it to a "
            "projected CRS in metres, e.g. UTM (gdalwarp -t_srs EPSG:326NN)"
        )
    unit, factor = crs.linear_units_factor
    if not np.isclose(factor, 1.0):
        raise ValueError(
            f"{what} {path} has cells in {unit} ({factor:g} m): reproject it to metres, and "
            "give its elevations in metres"
        )


def write_geotiff(path, grid, values, georeference):
    """Write node ``values`` of ``grid`` as a float64 GeoTIFF with ``georeference``.

    Non-finite values and closed nodes are written as :data:`NODATA`.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0, xy_of_lower_left=(500.0, 100.0))
    >>> where = Georeference(None, (495.0, 10.0, 0.0, 125.0, 0.0, -10.0))
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "x.tif"
    >>> write_geotiff(path, grid, grid.x_of_node, where)
    >>> values, dx, xy, back = read_geotiff(path)
    >>> values[0].tolist(), dx, xy, back == where
    ([500.0, 510.0, 520.0, 530.0], 10.0, (500.0, 100.0), True)
    """
    rasterio = _rasterio()
    from rasterio.transform import Affine

    data = np.asarray(values, dtype=float).reshape(grid.shape).copy()
    data[(grid.status_at_node == grid.BC_NODE_IS_CLOSED).reshape(grid.shape)] = NODATA
    data[~np.isfinite(data)] = NODATA
    profile = {
        "driver": "GTiff",
        "height": grid.shape[0],
        "width": grid.shape[1],
        "count": 1,
        "dtype": "float64",
        "transform": Affine.from_gdal(*georeference.transform),
        "nodata": NODATA,
    }
    if georeference.crs_wkt:
        profile["crs"] = rasterio.crs.CRS.from_wkt(georeference.crs_wkt)
    with rasterio.open(path, "w", **profile) as dst:
        dst.write(data[::-1], 1)


def georeference_of(grid, crs_wkt=None):
    """Return the :class:`Georeference` of a grid's nodes as pixel centres, with ``crs_wkt``."""
    x0, y0 = grid.xy_of_lower_left
    top = y0 + (grid.shape[0] - 0.5) * grid.dy
    return Georeference(crs_wkt, (x0 - 0.5 * grid.dx, grid.dx, 0.0, top, 0.0, -grid.dy))
