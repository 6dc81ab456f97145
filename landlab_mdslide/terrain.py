"""Terrain helpers: surface gradients that respect nodata, valid-node masks, slope-thinned soil.

All node arrays are flat and in Landlab node order: row-major, row 0 at the bottom of the
grid, ``y`` increasing with the row index, ``x`` with the column index.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np

#: ESRI ASCII header keys that must be present (lower case).
_REQUIRED_KEYS = ("ncols", "nrows", "cellsize")


def surface_gradient(shape, dx, dy, elevation, valid=None):
    """Gradient of a surface on a raster, skipping invalid (closed or nodata) nodes.

    Along each axis, at each valid node: the central difference when both neighbours are
    valid, the one-sided (first-order) difference to the one valid neighbour when only one
    is, and 0 when neither is. Invalid nodes get 0 and their elevations are never used, so
    nodata values such as -9999 or NaN there do not leak into the result. With ``valid``
    None (or all True) the result is that of ``np.gradient(z.reshape(shape), dy, dx)``
    (central differences inside, one-sided first-order differences on the grid edges),
    except that an axis of length 1 gives 0 instead of an error.

    Parameters
    ----------
    shape : tuple of int
        ``(n_rows, n_cols)`` of the raster.
    dx, dy : float
        Node spacing along x (columns) and y (rows), m; both > 0.
    elevation : array_like of float
        Surface elevation at the ``n_rows * n_cols`` nodes, m, in Landlab node order.
    valid : array_like of bool, optional
        Node mask: False at closed or nodata nodes. Default: every node valid.

    Returns
    -------
    dzdx, dzdy : ndarray of float
        Flat node arrays of the slope components along x and y (m/m).

    Examples
    --------
    A plane rising 0.5 m per m in x and 0.2 m per m in y, with a nodata node in the middle:
    one-sided differences are exact on a plane, so every valid node sees the true slope.

    >>> import numpy as np
    >>> x, y = np.meshgrid(np.arange(5) * 10.0, np.arange(5) * 10.0)
    >>> z = (0.5 * x + 0.2 * y).ravel()
    >>> valid = np.ones(25, dtype=bool)
    >>> valid[12] = False
    >>> z[12] = np.nan
    >>> dzdx, dzdy = surface_gradient((5, 5), 10.0, 10.0, z, valid)
    >>> dzdx.reshape(5, 5)
    array([[0.5, 0.5, 0.5, 0.5, 0.5],
           [0.5, 0.5, 0.5, 0.5, 0.5],
           [0.5, 0.5, 0. , 0.5, 0.5],
           [0.5, 0.5, 0.5, 0.5, 0.5],
           [0.5, 0.5, 0.5, 0.5, 0.5]])
    >>> bool(np.allclose(dzdy[valid], 0.2)), float(dzdy[12])
    (True, 0.0)
    """
    rows, cols = _check_shape(shape)
    dx, dy = _positive_spacing("dx", dx), _positive_spacing("dy", dy)
    z = np.asarray(elevation, dtype=float)
    if z.size != rows * cols:
        raise ValueError(
            f"elevation has {z.size} values; shape {(rows, cols)} needs {rows * cols}"
        )
    z = z.reshape(rows, cols)
    ok = _valid_mask(valid, rows, cols)
    z = np.where(ok, z, 0.0)  # invalid elevations are replaced before any arithmetic
    dzdy = _gradient_along_rows(z, ok, dy)
    dzdx = _gradient_along_rows(z.T, ok.T, dx).T
    return dzdx.ravel(), dzdy.ravel()


def _check_shape(shape):
    """``(n_rows, n_cols)`` as ints, or ValueError."""
    try:
        rows, cols = (int(n) for n in shape)
    except (TypeError, ValueError):
        raise ValueError(f"shape must be (n_rows, n_cols), got {shape!r}") from None
    if rows < 1 or cols < 1:
        raise ValueError(f"shape must be positive, got {shape!r}")
    return rows, cols


def _positive_spacing(name, value):
    """``value`` as a finite float > 0, or ValueError naming ``name``."""
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a finite spacing > 0 m, got {value}")
    return value


def _valid_mask(valid, rows, cols):
    """Return the ``(rows, cols)`` boolean mask of valid nodes (all True for None)."""
    if valid is None:
        return np.ones((rows, cols), dtype=bool)
    ok = np.asarray(valid)
    if ok.dtype != bool:
        raise ValueError(f"valid must be a boolean node mask, got dtype {ok.dtype}")
    if ok.size != rows * cols:
        raise ValueError(f"valid has {ok.size} values; shape {(rows, cols)} needs {rows * cols}")
    return ok.reshape(rows, cols)


def _gradient_along_rows(z, ok, spacing):
    """Return d z / d(row) of a 2-D array whose invalid entries are already 0 (see ``ok``)."""
    z_pad = np.pad(z, ((1, 1), (0, 0)))
    ok_pad = np.pad(ok, ((1, 1), (0, 0)), constant_values=False)
    above, below = z_pad[2:], z_pad[:-2]
    has_above, has_below = ok & ok_pad[2:], ok & ok_pad[:-2]
    central = (above - below) / (2.0 * spacing)
    forward = (above - z) / spacing
    backward = (z - below) / spacing
    return np.select(
        [has_above & has_below, has_above, has_below], [central, forward, backward], default=0.0
    )


def valid_nodes(grid):
    """Nodes that are not closed and whose ``topographic__elevation`` is finite.

    Parameters
    ----------
    grid : landlab.RasterModelGrid
        A grid with the node field ``topographic__elevation``.

    Returns
    -------
    ndarray of bool
        Node mask, True at valid nodes.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4))
    >>> z = grid.add_zeros("topographic__elevation", at="node")
    >>> z[6] = np.nan
    >>> grid.status_at_node[grid.nodes_at_left_edge] = grid.BC_NODE_IS_CLOSED
    >>> valid_nodes(grid).reshape(grid.shape).astype(int)
    array([[0, 1, 1, 1],
           [0, 1, 0, 1],
           [0, 1, 1, 1]])
    """
    z = np.asarray(grid.at_node["topographic__elevation"], dtype=float)
    return (grid.status_at_node != grid.BC_NODE_IS_CLOSED) & np.isfinite(z)


def thinned_soil_depth(slope_tan, depth_max_m, depth_min_m, slope_min_deg, slope_max_deg):
    """Soil depth that thins linearly with slope (Saulnier, Beven & Obled, 1997).

    Saulnier et al. (1997) let the effective soil depth fall linearly with the local slope
    between a maximum on gentle ground and a minimum on the steepest ground. The slope here
    is the TOPMODEL slope value, the tangent ``tan(beta)``, so the depth is linear in
    ``tan(beta)`` (not in the angle) between ``tan(slope_min_deg)`` and
    ``tan(slope_max_deg)``::

        depth = depth_max - (depth_max - depth_min) * (tan(beta) - tan_min) / (tan_max - tan_min)

    held at ``depth_max_m`` for slopes at or below ``slope_min_deg`` and at ``depth_min_m``
    at or above ``slope_max_deg``. The bounds are given as angles (degrees) for readability
    and converted to tangents. NaN slopes give NaN depths.

    Parameters
    ----------
    slope_tan : array_like of float
        Slope gradient magnitude ``tan(beta)``, m/m, >= 0 (e.g. ``hypot(dzdx, dzdy)``).
    depth_max_m : float
        Depth on gentle ground (slope <= ``slope_min_deg``), m.
    depth_min_m : float
        Depth on steep ground (slope >= ``slope_max_deg``), m; 0 <= ``depth_min_m`` <=
        ``depth_max_m``.
    slope_min_deg, slope_max_deg : float
        Slope angles, degrees, between which the depth thins;
        0 <= ``slope_min_deg`` < ``slope_max_deg`` < 90.

    Returns
    -------
    ndarray of float or float
        Soil depth, m, shaped like ``slope_tan`` (a scalar for a scalar).

    Raises
    ------
    ValueError
        For a negative slope, negative or non-finite depths, ``depth_min_m >
        depth_max_m``, or slope bounds out of order or outside [0, 90).

    References
    ----------
    Saulnier, G.-M., Beven, K. and Obled, C. (1997). Including spatially variable
    effective soil depths in TOPMODEL. Journal of Hydrology 202, 158-172.

    Examples
    --------
    A typical use: 1.2 m of soil on gentle ground (up to 10 degrees) thinning to 0.3 m on
    45 degree slopes. Halfway in tangent between the two bounds gives the mean depth.

    >>> import numpy as np
    >>> tan_mid = 0.5 * (np.tan(np.radians(10.0)) + np.tan(np.radians(45.0)))
    >>> depth = thinned_soil_depth([0.0, tan_mid, 1.0, 2.0], depth_max_m=1.2,
    ...                            depth_min_m=0.3, slope_min_deg=10.0, slope_max_deg=45.0)
    >>> np.round(depth, 3)
    array([1.2 , 0.75, 0.3 , 0.3 ])
    """
    tan_min, tan_max = _check_thinning(depth_max_m, depth_min_m, slope_min_deg, slope_max_deg)
    slope = np.asarray(slope_tan, dtype=float)
    if np.any(slope < 0.0):
        raise ValueError(
            f"slope_tan must be >= 0 (a gradient magnitude), got minimum {np.nanmin(slope)}"
        )
    fraction = np.clip((slope - tan_min) / (tan_max - tan_min), 0.0, 1.0)
    depth = depth_max_m - (depth_max_m - depth_min_m) * fraction
    return depth[()]


def thin_grid_soil(grid, depth_max_m, depth_min_m, slope_min_deg, slope_max_deg):
    """Set a DEM grid's ``soil__depth`` to :func:`thinned_soil_depth` of its surface slope.

    The slope is that of :func:`surface_gradient` over the :func:`valid_nodes`; other nodes
    (closed, nodata) get no soil. The grid must hold ``topographic__elevation`` and
    ``soil__depth`` (e.g. from :func:`landlab_mdslide.jobs.load_dem`).

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> _ = grid.add_field("topographic__elevation", 0.5 * grid.x_of_node, at="node")
    >>> _ = grid.add_ones("soil__depth", at="node")
    >>> thin_grid_soil(grid, 1.2, 0.3, 20.0, 45.0)  # tan 0.5: 26.6 degrees
    >>> float(grid.at_node["soil__depth"][5].round(3))
    1.008
    """
    valid = valid_nodes(grid)
    z = grid.at_node["topographic__elevation"]
    slope = np.hypot(*surface_gradient(grid.shape, grid.dx, grid.dy, z, valid))
    depth = thinned_soil_depth(slope, depth_max_m, depth_min_m, slope_min_deg, slope_max_deg)
    grid.at_node["soil__depth"][:] = np.where(valid, depth, 0.0)


def slope_as_angles(slope, gradient_tan, from_deg=15.0):
    """Tell a slope field of angles in radians from one of tangents.

    On the nodes whose surface gradient ``gradient_tan`` is steeper than ``from_deg`` (where
    a tangent exceeds its angle by more than 2.4 % at 15 degrees), compare the median log
    ratio of ``slope`` to the gradient (``as_tangent``) and to its arctangent (``as_angle``).
    An angle field falls short of the tangent and matches the angle by far closer.

    Returns
    -------
    tuple or None
        ``(n_steep, as_tangent, as_angle)`` when ``slope`` holds angles; ``None`` when it
        holds tangents, or fewer than 10 nodes are steep enough to tell.

    Examples
    --------
    >>> import numpy as np
    >>> tan = np.tan(np.radians(np.linspace(16.0, 40.0, 20)))
    >>> slope_as_angles(np.tan(np.arctan(tan)), tan) is None  # tangents
    True
    >>> n, as_tangent, as_angle = slope_as_angles(np.arctan(tan), tan)  # Landlab's radians
    >>> n, round(as_angle, 6), as_tangent < -0.02
    (20, 0.0, True)
    """
    steep = (gradient_tan > math.tan(math.radians(from_deg))) & (slope > 0)
    if steep.sum() < 10:
        return None
    as_tangent = float(np.median(np.log(slope[steep] / gradient_tan[steep])))
    as_angle = float(np.median(np.log(slope[steep] / np.arctan(gradient_tan[steep]))))
    if not (as_tangent < -0.02 and abs(as_angle) < abs(as_tangent) / 4):
        return None
    return int(steep.sum()), as_tangent, as_angle


def _check_thinning(depth_max_m, depth_min_m, slope_min_deg, slope_max_deg):
    """Validate :func:`thinned_soil_depth`'s parameters; return the two bound tangents."""
    values = {
        "depth_max_m": depth_max_m,
        "depth_min_m": depth_min_m,
        "slope_min_deg": slope_min_deg,
        "slope_max_deg": slope_max_deg,
    }
    for name, value in values.items():
        if not (math.isfinite(value) and value >= 0.0):
            raise ValueError(f"{name} must be finite and >= 0, got {value}")
    if depth_min_m > depth_max_m:
        raise ValueError(
            f"depth_min_m ({depth_min_m}) must not exceed depth_max_m ({depth_max_m})"
        )
    if slope_min_deg >= slope_max_deg:
        raise ValueError(
            f"slope_min_deg ({slope_min_deg}) must be below slope_max_deg ({slope_max_deg})"
        )
    if slope_max_deg >= 90.0:
        raise ValueError(f"slope_max_deg must be below 90 degrees, got {slope_max_deg}")
    return math.tan(math.radians(slope_min_deg)), math.tan(math.radians(slope_max_deg))


def _read_dem_text(path):
    """Read the text of an ESRI ASCII DEM; raise ValueError saying why it cannot be read."""
    path = pathlib.Path(path)
    if not path.exists():
        raise ValueError(f"DEM file not found: {path}")
    if path.is_dir():
        raise ValueError(f"DEM path is a directory, not a file: {path}")
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise ValueError(f"DEM file is not text (ESRI ASCII expected): {path}") from None
    except OSError as err:
        raise ValueError(f"cannot read DEM file {path}: {err.strerror}") from None
    if not text.strip():
        raise ValueError(f"DEM file is empty: {path}")
    _check_header(path, text)
    return text


def _header_items(text):
    """``{key: value}`` (keys lower case, values as text) of the leading ``KEY VALUE`` lines."""
    items = {}
    for line in text.splitlines():
        words = line.split()
        if len(words) != 2 or not words[0][0].isalpha():
            break
        items[words[0].lower()] = words[1]
    return items


def _check_header(path, text):
    """ValueError for a missing header, DX/DY (non-square cells) or a CELLSIZE <= 0."""
    items = _header_items(text)
    if "dx" in items or "dy" in items:
        raise ValueError(
            f"DEM {path} has non-square cell headers (DX {items.get('dx')}, "
            f"DY {items.get('dy')}); only square cells (CELLSIZE) are "
            "supported"
        )
    missing = [key.upper() for key in _REQUIRED_KEYS if key not in items]
    if missing:
        raise ValueError(f"no valid ESRI ASCII header in {path}: missing {', '.join(missing)}")
    try:
        cellsize = float(items["cellsize"])
    except ValueError:
        cellsize = math.nan
    if not (math.isfinite(cellsize) and cellsize > 0.0):
        raise ValueError(f"DEM {path}: CELLSIZE must be a number > 0, got {items['cellsize']}")


def _soil_depth_at_nodes(soil_depth_m, shape, closed):
    """Flat node soil depths from a scalar or per-node ``soil_depth_m``; 0 where ``closed``."""
    n_nodes = shape[0] * shape[1]
    try:
        depth = np.asarray(soil_depth_m, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"soil_depth_m must be a number or an array of numbers, got {soil_depth_m!r}"
        ) from None
    if depth.ndim == 0:
        depth = np.full(n_nodes, float(depth))
    elif depth.size == n_nodes:
        depth = depth.reshape(-1).copy()
    else:
        raise ValueError(
            f"soil_depth_m has {depth.size} values; the DEM has {n_nodes} "
            f"nodes ({shape[0]} x {shape[1]})"
        )
    open_depth = depth[~closed]
    if not (np.all(np.isfinite(open_depth)) and np.all(open_depth >= 0.0)):
        raise ValueError(
            f"soil_depth_m must be finite and >= 0 on valid nodes, got "
            f"minimum {np.min(open_depth)}"
        )
    depth[closed] = 0.0
    return depth
