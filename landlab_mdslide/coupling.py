"""Plain functions between a raster grid and block models, used by the component.

Everything here takes and returns arrays (node arrays are flat, in Landlab's node order); no
function keeps state or touches grid fields. SI units throughout.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import constants, ndimage

from .md.surface import LAYERS, Surface

G = constants.g  # m s-2, the value LandslideProbability uses
WATER_DENSITY = 1000.0  # kg m-3
#: Friction coefficient and cohesion of the cells outside the grid: a block that reaches
#: them stops within a step and stays (it has left the grid: exported).
SINK_FRICTION = 1e3
SINK_COHESION = 1e12
_EIGHT_NEIGHBOURS = np.ones((3, 3), dtype=bool)


def wet_friction_coefficient(tan_phi, water_m, wet_ratio, wetting_depth_m):
    """Static friction of soil that has absorbed ``water_m`` of water.

    Paper eq. 3 (corrected, see ``docs/model.md``) on the grid's wetting clock:
    ``mu = mu_s e^(-w/w_ref) + mu_slow (1 - e^(-w/w_ref))`` with ``mu_s = tan(phi)``,
    ``mu_slow = wet_ratio tan(phi)`` and ``w_ref = wetting_depth_m``.

    Examples
    --------
    >>> wet_friction_coefficient(0.6, [0.0, 10.0], 0.8, 0.05).round(3).tolist()  # dry, wet
    [0.6, 0.48]
    """
    decay = np.exp(-np.asarray(water_m) / wetting_depth_m)
    return tan_phi * (wet_ratio + (1.0 - wet_ratio) * decay)


def factor_of_safety(slope_tan, depth_m, water_m, density, mu, cohesion_pa, g=G):
    """Infinite-slope factor of safety with the forces of the block rule.

    ``FS = (c + rho* g cos^2(a) mu) / (rho* g cos(a) sin(a))`` with ``rho* = rho_s z +
    rho_w w`` the mass per unit horizontal area of soil (vertical depth ``z``) and absorbed
    water (depth ``w``). A block of that column is at its threshold exactly when ``FS = 1``:
    dividing the block rule ``m* g sin(a) >= m* g cos(a) mu + c' `` by the block's plane area
    gives ``FS <= 1``. ``inf`` where nothing drives (flat ground or no soil).

    Examples
    --------
    >>> import numpy as np
    >>> fs = factor_of_safety(np.tan(np.radians(30.0)), 1.0, 0.0, 2000.0, 0.5, 0.0)
    >>> round(float(fs), 6)  # cohesionless: tan(phi) / tan(alpha)
    0.866025
    """
    alpha = np.arctan(slope_tan)
    load = np.asarray(density * depth_m + WATER_DENSITY * np.asarray(water_m), dtype=float)
    resisting = cohesion_pa + load * g * np.cos(alpha) ** 2 * mu
    driving = load * g * np.cos(alpha) * np.sin(alpha)
    driving, resisting = np.broadcast_arrays(driving, resisting)
    out = np.full(driving.shape, np.inf)
    np.divide(resisting, driving, out=out, where=driving > 0)
    return out


def surface_gradient(shape, dx, dy, elevation):
    """``(dz/dx, dz/dy)`` at nodes by central differences (one-sided at the edges).

    Examples
    --------
    >>> import numpy as np
    >>> y, x = np.mgrid[0:3, 0:4] * 10.0
    >>> dzdx, dzdy = surface_gradient((3, 4), 10.0, 10.0, 0.5 * x - 0.2 * y)
    >>> round(float(dzdx.mean()), 12), round(float(dzdy.mean()), 12)
    (0.5, -0.2)
    """
    dzdy, dzdx = np.gradient(np.asarray(elevation, dtype=float).reshape(shape), dy, dx)
    return dzdx.ravel(), dzdy.ravel()


def label_patches(shape, mask, halo):
    """Connected patches (8-connectivity) of ``mask`` grown by ``halo`` cells.

    Returns flat labels (0 outside every patch) and the number of patches; patches whose
    halos touch are one patch.

    Examples
    --------
    >>> import numpy as np
    >>> mask = np.zeros((5, 8), bool)
    >>> mask[1, 1] = mask[3, 6] = True
    >>> label_patches((5, 8), mask.ravel(), 0)[1], label_patches((5, 8), mask.ravel(), 1)[1]
    (2, 2)
    >>> int((label_patches((5, 8), mask.ravel(), 1)[0] > 0).sum())  # two 3 x 3 halos
    18
    """
    grid_mask = np.asarray(mask, dtype=bool).reshape(shape)
    if halo > 0 and grid_mask.any():
        grid_mask = ndimage.binary_dilation(grid_mask, _EIGHT_NEIGHBOURS, iterations=halo)
    labels, n = ndimage.label(grid_mask, structure=_EIGHT_NEIGHBOURS)
    return labels.ravel(), n


@dataclass(frozen=True)
class PlaneFrame:
    """The tangent plane of a patch: map ``(X, Y)`` <-> plane ``(x downslope, y across)``.

    A horizontal distance ``h`` downslope is ``h / cos(alpha)`` along the plane; across-slope
    distances are the same on both.

    Examples
    --------
    >>> frame = PlaneFrame(0.0, 0.0, 1.0, 0.0, cos_slope=0.5)  # downslope = east, 60 degrees
    >>> x, y = frame.to_plane(10.0, 3.0)
    >>> float(x), float(y), round(frame.slope_deg, 6)
    (20.0, 3.0, 60.0)
    >>> [float(v) for v in frame.to_map(x, y)]
    [10.0, 3.0]
    """

    origin_x: float
    origin_y: float
    dir_x: float  # unit downslope direction in the map
    dir_y: float
    cos_slope: float

    @classmethod
    def of_patch(cls, x_of_node, y_of_node, dzdx, dzdy, nodes):
        gx, gy = -float(np.mean(dzdx[nodes])), -float(np.mean(dzdy[nodes]))
        tan_slope = float(np.hypot(gx, gy))
        if tan_slope > 0:
            ux, uy = gx / tan_slope, gy / tan_slope
        else:
            ux, uy = 1.0, 0.0
        return cls(float(np.mean(x_of_node[nodes])), float(np.mean(y_of_node[nodes])), ux, uy,
                   1.0 / float(np.sqrt(1.0 + tan_slope**2)))

    @property
    def slope_deg(self) -> float:
        return float(np.degrees(np.arccos(self.cos_slope)))

    def to_plane(self, X, Y):
        dX, dY = np.asarray(X) - self.origin_x, np.asarray(Y) - self.origin_y
        along = dX * self.dir_x + dY * self.dir_y
        across = -dX * self.dir_y + dY * self.dir_x
        return along / self.cos_slope, across

    def to_map(self, x, y):
        along = np.asarray(x) * self.cos_slope
        y = np.asarray(y)
        return (self.origin_x + along * self.dir_x - y * self.dir_y,
                self.origin_y + along * self.dir_y + y * self.dir_x)

    def in_plane(self, vx_map, vy_map):
        """Components of a map direction in the plane's (downslope, across) basis."""
        return (vx_map * self.dir_x + vy_map * self.dir_y,
                -vx_map * self.dir_y + vy_map * self.dir_x)


def node_at(shape, dx, dy, xy_of_lower_left, X, Y):
    """Node whose cell holds map point ``(X, Y)``; -1 off the grid.

    Examples
    --------
    >>> node_at((3, 4), 10.0, 10.0, (0.0, 0.0), [0.0, 14.0, 31.0, 99.0], [0.0, 6.0, 21.0, 0.0])
    array([ 0,  5, 11, -1])
    """
    col = np.rint((np.asarray(X) - xy_of_lower_left[0]) / dx).astype(np.int64)
    row = np.rint((np.asarray(Y) - xy_of_lower_left[1]) / dy).astype(np.int64)
    on = (col >= 0) & (col < shape[1]) & (row >= 0) & (row < shape[0])
    return np.where(on, row * shape[1] + col, -1)


def seed_lattice(shape, dx, dy, xy_of_lower_left, frame, nodes, spacing_m):
    """A square lattice of spacing ``spacing_m`` in the plane over the cells of ``nodes``.

    Returns plane positions ``x, y`` and the node under each block (only blocks over
    ``nodes`` are kept), ordered downslope-major like :meth:`BlockModel.lattice`.

    Examples
    --------
    >>> frame = PlaneFrame(0.0, 0.0, 1.0, 0.0, cos_slope=1.0)  # flat: plane = map
    >>> x, y, under = seed_lattice((3, 3), 10.0, 10.0, (0.0, 0.0), frame, [4], 5.0)
    >>> x.tolist(), y.tolist(), under.tolist()  # 2 x 2 blocks over the centre cell
    ([7.5, 7.5, 12.5, 12.5], [7.5, 12.5, 7.5, 12.5], [4, 4, 4, 4])
    """
    nodes = np.asarray(nodes)
    cx = xy_of_lower_left[0] + (nodes % shape[1]) * dx
    cy = xy_of_lower_left[1] + (nodes // shape[1]) * dy
    corner_x = np.concatenate([cx - dx / 2, cx + dx / 2, cx - dx / 2, cx + dx / 2])
    corner_y = np.concatenate([cy - dy / 2, cy - dy / 2, cy + dy / 2, cy + dy / 2])
    px, py = frame.to_plane(corner_x, corner_y)
    xs = np.arange(px.min() + spacing_m / 2, px.max(), spacing_m)
    ys = np.arange(py.min() + spacing_m / 2, py.max(), spacing_m)
    x, y = (a.ravel() for a in np.meshgrid(xs, ys, indexing="ij"))
    under = node_at(shape, dx, dy, xy_of_lower_left, *frame.to_map(x, y))
    keep = np.isin(under, nodes)
    return x[keep], y[keep], under[keep]


def patch_surface(shape, dx, dy, xy_of_lower_left, frame, node_layers, cell_m):
    """The sliding surface of a patch: node properties resampled on a plane raster.

    ``node_layers`` has shape ``(8, n_nodes)`` in the order of
    :data:`~landlab_mdslide.md.surface.LAYERS` (gravity already in the patch's plane basis).
    The raster covers the whole grid; cells outside it are sinks (huge friction, no slope).

    Examples
    --------
    >>> import numpy as np
    >>> frame = PlaneFrame(10.0, 10.0, 1.0, 0.0, cos_slope=1.0)
    >>> per_node = [0.6, 0.5, 0.5, 0.4, 2000.0, 4.9, 0.0, 8.5]  # LAYERS, one value each
    >>> layers = np.tile(np.array(per_node)[:, None], (1, 9))
    >>> s = patch_surface((3, 3), 10.0, 10.0, (0.0, 0.0), frame, layers, 10.0)
    >>> s.layers.shape, float(s.layers[0].min()), float(s.layers[0].max())  # sinks around
    ((8, 5, 5), 0.6, 1000.0)
    """
    x_edges = xy_of_lower_left[0] + np.array([-0.5, shape[1] - 0.5]) * dx
    y_edges = xy_of_lower_left[1] + np.array([-0.5, shape[0] - 0.5]) * dy
    cx, cy = np.meshgrid(x_edges, y_edges)
    px, py = frame.to_plane(cx.ravel(), cy.ravel())
    x0, y0 = px.min() - cell_m, py.min() - cell_m
    nx = int(np.ceil((px.max() + cell_m - x0) / cell_m))
    ny = int(np.ceil((py.max() + cell_m - y0) / cell_m))
    gx, gy = np.meshgrid(x0 + (np.arange(nx) + 0.5) * cell_m,
                         y0 + (np.arange(ny) + 0.5) * cell_m, indexing="ij")
    under = node_at(shape, dx, dy, xy_of_lower_left, *frame.to_map(gx, gy))
    layers = np.empty((len(LAYERS), nx, ny))
    on = under >= 0
    sink = {"mu_s": SINK_FRICTION, "mu_slow": SINK_FRICTION, "mu_d": SINK_FRICTION,
            "mu_dlow": SINK_FRICTION, "cohesion": SINK_COHESION, "g_x": 0.0, "g_y": 0.0,
            "g_normal": G}
    for k, name in enumerate(LAYERS):
        layers[k] = np.where(on, node_layers[k][np.where(on, under, 0)], sink[name])
    return Surface(x0=x0, y0=y0, cell=cell_m, layers=layers)


def node_layers(frame, tan_phi, cohesion_pa, slope_tan, down_x, down_y, wet_ratio,
                dynamic_ratio, residual=None, g=G):
    """Per-node surface layers (:data:`~landlab_mdslide.md.surface.LAYERS`) for a patch.

    Dry static friction ``tan(phi)``, wet ``wet_ratio tan(phi)``, dynamic ones
    ``dynamic_ratio`` times those; gravity ``g sin(a)`` along the node's downslope direction
    expressed in the patch's plane basis, ``g cos(a)`` normal. Nodes flagged ``residual``
    (mapped source areas) have no cohesion and their static friction at the wet dynamic
    value, so they fail where the slope exceeds it.

    Examples
    --------
    >>> import numpy as np
    >>> frame = PlaneFrame(0.0, 0.0, 1.0, 0.0, cos_slope=1.0)
    >>> layers = node_layers(frame, np.tan(np.radians(30.0)), 2000.0, np.array([0.5, 0.5]),
    ...                      np.array([1.0, 0.0]), np.array([0.0, 1.0]), 0.8, 0.85)
    >>> layers.shape, layers[6].round(3).tolist()  # g_y: the second node slopes across
    ((8, 2), [0.0, 4.386])
    """
    alpha = np.arctan(slope_tan)
    mu_s = np.asarray(tan_phi, dtype=float) * np.ones_like(alpha)
    mu_slow = wet_ratio * mu_s
    mu_d, mu_dlow = dynamic_ratio * mu_s, dynamic_ratio * mu_slow
    cohesion = np.asarray(cohesion_pa, dtype=float) * np.ones_like(alpha)
    if residual is not None:
        mu_s = np.where(residual, mu_dlow, mu_s)
        mu_slow = np.where(residual, mu_dlow, mu_slow)
        mu_d = np.where(residual, mu_dlow, mu_d)
        cohesion = np.where(residual, 0.0, cohesion)
    along, across = frame.in_plane(down_x, down_y)
    g_t = g * np.sin(alpha)
    return np.stack([mu_s, mu_slow, mu_d, mu_dlow, cohesion, g_t * along, g_t * across,
                     g * np.cos(alpha)])
