"""GeoTIFF rasters in and out (rasterio, the optional ``geo`` extra), their georeference kept.

A GeoTIFF's rows run north to south and Landlab's nodes south to north: :func:`read_geotiff`
flips them, and :func:`write_geotiff` flips them back. Pixel centres are the nodes, so a grid
read from a GeoTIFF has the raster's cell size and its lower-left pixel centre as
``xy_of_lower_left``, and its :class:`Georeference` (the CRS and the affine transform) says
where it lies. ESRI ASCII needs none of this (:func:`landlab_mdslide.jobs.load_dem`).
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
    georeference = Georeference(crs.to_wkt() if crs else None, tuple(t.to_gdal()))
    return values, float(t.a), xy, georeference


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
