"""Plain functions between a raster grid and block models, used by the component.

Everything here takes and returns arrays (node arrays are flat, in Landlab's node order); no
function keeps state or touches grid fields. SI units throughout.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import constants, ndimage

from .md import forces
from .md.forces import wet_friction
from .md.surface import Surface

G = constants.g  # m s-2, the value LandslideProbability uses
WATER_DENSITY = 1000.0  # kg m-3
#: Friction coefficient and cohesion of outlet zones. The kernel stops a block on an outlet
#: for good; these values also keep the quiescent skip from seeing blocks there trigger.
SINK_FRICTION = 1e3
SINK_COHESION = 1e12
_EIGHT_NEIGHBOURS = np.ones((3, 3), dtype=bool)


def wet_friction_coefficient(tan_phi, water_m, wet_ratio, wetting_depth_m):
    """Return the static friction of soil that has absorbed ``water_m`` of water.

    Paper eq. 3 (corrected, see ``docs/model.md``) on the grid's wetting clock:
    ``mu = mu_s e^(-w/w_ref) + mu_slow (1 - e^(-w/w_ref))`` with ``mu_s = tan(phi)``,
    ``mu_slow = wet_ratio tan(phi)`` and ``w_ref = wetting_depth_m``: the block model's law
    (:func:`~landlab_mdslide.md.forces.wet_friction`).

    Examples
    --------
    >>> wet_friction_coefficient(0.6, [0.0, 10.0], 0.8, 0.05).round(3).tolist()  # dry, wet
    [0.6, 0.48]
    """
    tan_phi, water, ratio = (
        np.asarray(a, dtype=np.float64) for a in np.broadcast_arrays(tan_phi, water_m, wet_ratio)
    )
    mu = wet_friction(
        tan_phi.ravel(), (ratio * tan_phi).ravel(), water.ravel(), float(wetting_depth_m)
    )
    return mu.reshape(tan_phi.shape)


def factor_of_safety(slope_tan, depth_m, water_m, density, mu, cohesion_pa, g=G, pore_water_m=0.0):
    """Infinite-slope factor of safety with the forces of the block rule.

    ``FS = (c + (rho* - rho_w h_w) g cos^2(a) mu) / (rho* g cos(a) sin(a))`` with ``rho* =
    rho_s z + rho_w w`` the mass per unit horizontal area of soil (vertical depth ``z``) and
    the water it holds (depth ``w``), and ``h_w`` the thickness of a slope-parallel water
    table whose pore pressure ``rho_w g h_w cos^2(a)`` takes off the normal stress
    (Montgomery and Dietrich 1994; :func:`effective_stress_fraction`). A block of that column
    is at its threshold exactly when ``FS = 1``: dividing the block rule ``m* g sin(a) >=
    m* g cos(a) mu' + c'`` (``mu'`` the friction times the effective-stress fraction) by the
    block's plane area gives ``FS <= 1``. ``inf`` where nothing drives (flat ground or no
    soil).

    Examples
    --------
    >>> import numpy as np
    >>> fs = factor_of_safety(np.tan(np.radians(30.0)), 1.0, 0.0, 2000.0, 0.5, 0.0)
    >>> round(float(fs), 6)  # cohesionless: tan(phi) / tan(alpha)
    0.866025
    >>> wet = factor_of_safety(np.tan(np.radians(30.0)), 1.0, 0.4, 1600.0, 0.5, 0.0,
    ...                        pore_water_m=1.0)  # saturated: (1600 + 400 - 1000) / 2000
    >>> round(float(wet / fs), 6)
    0.5
    """
    alpha = np.arctan(slope_tan)
    load = column_load(density, depth_m, water_m)
    mu = effective_friction(mu, load, pore_water_m)
    resisting = cohesion_pa + load * g * np.cos(alpha) ** 2 * mu
    driving = load * g * np.cos(alpha) * np.sin(alpha)
    driving, resisting = np.broadcast_arrays(driving, resisting)
    out = np.full(driving.shape, np.inf)
    np.divide(resisting, driving, out=out, where=driving > 0)
    return out


def column_load(density, depth_m, water_m):
    """Return the mass per unit horizontal area (kg/m2) of a column of soil and its water.

    ``rho* = rho_s z + rho_w w`` for soil of density ``rho_s`` and vertical depth ``z``
    holding the water depth ``w``.

    Examples
    --------
    >>> float(column_load(1800.0, 1.0, 0.2))
    2000.0
    """
    return np.asarray(density * depth_m + WATER_DENSITY * np.asarray(water_m), dtype=float)


def effective_friction(mu, load_kg_per_m2, pore_water_m):
    """Return the friction ``mu`` times the effective-stress fraction of the water table.

    The friction the block rule and the factor of safety both use: the pore pressure of a
    slope-parallel water table ``pore_water_m`` thick takes off the normal stress
    (:func:`effective_stress_fraction`).

    Examples
    --------
    >>> float(effective_friction(0.4, 2000.0, 1.0))  # 0.4 x 0.5
    0.2
    """
    return mu * effective_stress_fraction(load_kg_per_m2, pore_water_m)


def voellmy_turbulence(xi_m_per_s2, depth_m):
    """Return Voellmy's turbulent drag coefficient ``g / (xi h)`` (1/m) of soil ``depth_m``.

    The drag on a block of mass ``m`` at speed ``v`` is ``m v^2`` times it (the ``m g v^2 /
    (xi h)`` of the Voellmy law, :func:`.md.forces.voellmy_turbulence`; ``xi = inf``: Coulomb,
    no drag). The depth is floored at 1e-12 m.

    Examples
    --------
    >>> float(voellmy_turbulence(500.0, 2.0)) == G / 500.0 / 2.0
    True
    >>> float(voellmy_turbulence(float("inf"), 1.0))
    0.0
    """
    return forces.voellmy_turbulence(G / xi_m_per_s2, np.maximum(depth_m, 1e-12))


@dataclass(frozen=True)
class NodeKinds:
    """The grid's shape and the kind of each node: what finding a block's node needs.

    Anything with a ``shape`` and a ``kind`` (a :class:`Terrain` too) serves
    :meth:`~landlab_mdslide.patches.Patch.nodes_under` and the ledger.
    """

    shape: tuple
    kind: np.ndarray


def node_kinds(grid, status=None):
    """Return the :data:`GROUND`, :data:`WALL` or :data:`OUTLET` kind of each node.

    On the node statuses ``status`` (default: the grid's): core nodes are ground, closed
    nodes and nodes of non-finite elevation walls, other open boundary nodes outlets.
    """
    status = np.asarray(grid.status_at_node if status is None else status)
    finite = np.isfinite(grid.at_node["topographic__elevation"])
    kind = np.full(grid.number_of_nodes, OUTLET, dtype=np.int64)
    kind[status == grid.BC_NODE_IS_CORE] = GROUND
    kind[(status == grid.BC_NODE_IS_CLOSED) | ~finite] = WALL
    return kind


def effective_stress_fraction(load_kg_per_m2, pore_water_m):
    """Return the effective over the total normal stress at the base of a soil column.

    The column has mass ``load`` per unit horizontal area (kg/m2) and a slope-parallel water
    table ``pore_water_m`` thick: ``max(rho* - rho_w h_w, 0) / rho*`` (1 where there is no
    load).

    Examples
    --------
    >>> float(effective_stress_fraction(2000.0, 0.5))
    0.75
    """
    load = np.asarray(load_kg_per_m2, dtype=float)
    effective = np.maximum(load - WATER_DENSITY * np.asarray(pore_water_m), 0.0)
    load, effective = np.broadcast_arrays(load, effective)
    out = np.ones(load.shape)
    np.divide(effective, load, out=out, where=load > 0)
    return out


def surface_gradient(shape, dx, dy, elevation, valid=None):
    """Return ``(dz/dx, dz/dy)`` at nodes, by central differences.

    One-sided next to the grid's edges and to invalid (closed or nodata) nodes; see
    :func:`landlab_mdslide.terrain.surface_gradient`.

    Examples
    --------
    >>> import numpy as np
    >>> y, x = np.mgrid[0:3, 0:4] * 10.0
    >>> dzdx, dzdy = surface_gradient((3, 4), 10.0, 10.0, 0.5 * x - 0.2 * y)
    >>> round(float(dzdx.mean()), 12), round(float(dzdy.mean()), 12)
    (0.5, -0.2)
    """
    from .terrain import surface_gradient as gradient

    return gradient(shape, dx, dy, np.asarray(elevation, dtype=float).ravel(), valid)


def label_patches(shape, mask, halo):
    """Label the connected patches (8-connectivity) of ``mask`` grown by ``halo`` cells.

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
        """Build the tangent plane of the patch of ``nodes``.

        Its origin is the nodes' mean map position and its downslope direction their mean
        downhill gradient (``+x`` where that is flat).
        """
        gx, gy = -float(np.mean(dzdx[nodes])), -float(np.mean(dzdy[nodes]))
        tan_slope = float(np.hypot(gx, gy))
        if tan_slope > 0:
            ux, uy = gx / tan_slope, gy / tan_slope
        else:
            ux, uy = 1.0, 0.0
        return cls(
            float(np.mean(x_of_node[nodes])),
            float(np.mean(y_of_node[nodes])),
            ux,
            uy,
            1.0 / float(np.sqrt(1.0 + tan_slope**2)),
        )

    @property
    def slope_deg(self) -> float:
        """Slope of the plane from the horizontal, degrees."""
        return float(np.degrees(np.arccos(self.cos_slope)))

    def to_plane(self, X, Y):
        """Convert map points ``(X, Y)`` to plane coordinates ``(x, y)``."""
        dX, dY = np.asarray(X) - self.origin_x, np.asarray(Y) - self.origin_y
        along = dX * self.dir_x + dY * self.dir_y
        across = -dX * self.dir_y + dY * self.dir_x
        return along / self.cos_slope, across

    def to_map(self, x, y):
        """Convert plane coordinates ``(x, y)`` to map points ``(X, Y)``."""
        along = np.asarray(x) * self.cos_slope
        y = np.asarray(y)
        return (
            self.origin_x + along * self.dir_x - y * self.dir_y,
            self.origin_y + along * self.dir_y + y * self.dir_x,
        )

    def in_plane(self, vx_map, vy_map):
        """Components of a map direction in the plane's (downslope, across) basis."""
        return (
            vx_map * self.dir_x + vy_map * self.dir_y,
            -vx_map * self.dir_y + vy_map * self.dir_x,
        )


def node_at(shape, dx, dy, xy_of_lower_left, X, Y):
    """Node whose cell holds map point ``(X, Y)``; -1 off the grid.

    A point on a cell edge belongs to the cell above / to the right (``floor(v + 1/2)``, the
    rounding the block model's zone lookup uses).

    Examples
    --------
    >>> node_at((3, 4), 10.0, 10.0, (0.0, 0.0), [0.0, 14.0, 31.0, 99.0], [0.0, 6.0, 21.0, 0.0])
    array([ 0,  5, 11, -1])
    """
    col = np.floor((np.asarray(X) - xy_of_lower_left[0]) / dx + 0.5).astype(np.int64)
    row = np.floor((np.asarray(Y) - xy_of_lower_left[1]) / dy + 0.5).astype(np.int64)
    on = (col >= 0) & (col < shape[1]) & (row >= 0) & (row < shape[0])
    return np.where(on, row * shape[1] + col, -1)


def seed_cells(shape, dx, dy, xy_of_lower_left, frame, nodes, per_side):
    """Seed blocks over the cells of ``nodes``, ``per_side`` x ``per_side`` per cell.

    Each block is at the centre of its sub-cell, in the plane of ``frame``. Every block stands
    inside its own node's cell (half a sub-cell from its edges), so each cell's soil is shared
    by exactly ``per_side**2`` blocks. Returns plane positions ``x, y`` and the node under each
    block.

    Examples
    --------
    >>> frame = PlaneFrame(0.0, 0.0, 1.0, 0.0, cos_slope=1.0)  # flat: plane = map
    >>> x, y, under = seed_cells((3, 3), 10.0, 10.0, (0.0, 0.0), frame, [4], 2)
    >>> x.tolist(), y.tolist(), under.tolist()  # 2 x 2 blocks over the centre cell
    ([7.5, 7.5, 12.5, 12.5], [7.5, 12.5, 7.5, 12.5], [4, 4, 4, 4])
    """
    nodes = np.asarray(nodes, dtype=np.int64)
    offsets = (np.arange(per_side) + 0.5) / per_side - 0.5
    ox, oy = (a.ravel() for a in np.meshgrid(offsets * dx, offsets * dy, indexing="ij"))
    cx = xy_of_lower_left[0] + (nodes % shape[1]) * dx
    cy = xy_of_lower_left[1] + (nodes // shape[1]) * dy
    X = (cx[:, None] + ox[None, :]).ravel()
    Y = (cy[:, None] + oy[None, :]).ravel()
    x, y = frame.to_plane(X, Y)
    return x, y, np.repeat(nodes, per_side * per_side)


def grid_affine_map(shape, dx, dy, xy_of_lower_left, frame, window):
    """Build the zone lookup of a patch's surface: plane ``(x, y)`` -> grid cell ``(col, row)``.

    ``col = floor((X - x_ll) / dx + 1/2)`` with ``X`` the map position of plane point
    ``(x, y)`` (:meth:`PlaneFrame.to_map`), written as ``floor(a0 + ax x + ay y)``, and the
    same for rows; ``window = (c0, c1, r0, r1)`` puts zone ``(0, 0)`` at column ``c0``, row
    ``r0``. Returns the ``affine_map`` of :meth:`~landlab_mdslide.md.surface.Surface.affine`.

    Examples
    --------
    >>> frame = PlaneFrame(10.0, 10.0, 1.0, 0.0, cos_slope=1.0)
    >>> grid_affine_map((3, 3), 10.0, 10.0, (0.0, 0.0), frame, (0, 3, 0, 3))
    (1.5, 0.1, -0.0, 1.5, 0.0, 0.1, 0.0, 0.0)
    """
    c0, _, r0, _ = window
    along_x = frame.cos_slope * frame.dir_x
    along_y = frame.cos_slope * frame.dir_y
    return (
        (frame.origin_x - xy_of_lower_left[0]) / dx + 0.5,
        along_x / dx,
        -frame.dir_y / dx,
        (frame.origin_y - xy_of_lower_left[1]) / dy + 0.5,
        along_y / dy,
        frame.dir_x / dy,
        float(c0),
        float(r0),
    )


#: Kinds of node for the blocks: ground, wall (closed nodes and off the grid: never
#: entered) and outlet (open boundary nodes: a block that reaches one stops and has left).
GROUND, WALL, OUTLET = 0, 1, 2


@dataclass(frozen=True)
class Terrain:
    """What a block standing on each node feels: plain node arrays, flat in node order.

    ``mu_s, mu_slow, mu_d, mu_dlow`` (friction coefficients), ``cohesion_pa``, ``g_t``
    (``g sin(alpha)``, m/s2) along the unit downslope direction ``down_x, down_y``, ``g_n``
    (``g cos(alpha)``) and ``kind`` (:data:`GROUND`, :data:`WALL` or :data:`OUTLET`).
    """

    shape: tuple
    dx: float
    dy: float
    xy_of_lower_left: tuple
    mu_s: np.ndarray
    mu_slow: np.ndarray
    mu_d: np.ndarray
    mu_dlow: np.ndarray
    cohesion_pa: np.ndarray
    g_t: np.ndarray
    down_x: np.ndarray
    down_y: np.ndarray
    g_n: np.ndarray
    kind: np.ndarray

    def window_nodes(self, window):
        """Return the node of each zone of ``window = (c0, c1, r0, r1)``.

        The array has shape ``(c1-c0, r1-r0)`` and holds -1 off the grid.
        """
        c0, c1, r0, r1 = window
        cols, rows = np.meshgrid(np.arange(c0, c1), np.arange(r0, r1), indexing="ij")
        on = (cols >= 0) & (cols < self.shape[1]) & (rows >= 0) & (rows < self.shape[0])
        return np.where(on, rows * self.shape[1] + cols, -1)

    def surface(self, frame, window):
        """Build the bounded surface of a patch in ``frame`` over the cells of ``window``.

        Each zone is one grid cell and holds its node's values, gravity expressed in the
        patch's plane basis. Layer ``wall`` is 1 off the grid and on closed nodes (never
        entered) and 2 on outlets, where a block stops for good (their friction and
        cohesion are also :data:`SINK_FRICTION`, :data:`SINK_COHESION`).

        Examples
        --------
        >>> import numpy as np
        >>> from landlab_mdslide.synthetic import uniform_terrain
        >>> t = uniform_terrain((3, 4), 10.0)
        >>> frame = PlaneFrame(15.0, 10.0, 1.0, 0.0, cos_slope=1.0)
        >>> s = t.surface(frame, (-1, 5, -1, 4))
        >>> s.layers.shape, int((s.layer("wall") == 1).sum())  # a ring of walls off the grid
        ((9, 6, 5), 18)
        """
        nodes = self.window_nodes(window)
        on = nodes >= 0
        at = np.where(on, nodes, 0)
        kind = np.where(on, self.kind[at], WALL)
        along, across = frame.in_plane(self.down_x[at], self.down_y[at])
        g_t = self.g_t[at]
        outlet = kind == OUTLET
        ground = kind == GROUND

        def per_zone(values, sink):
            return np.where(ground, values[at], np.where(outlet, sink, 0.0))

        layers = np.stack(
            [
                per_zone(self.mu_s, SINK_FRICTION),
                per_zone(self.mu_slow, SINK_FRICTION),
                per_zone(self.mu_d, SINK_FRICTION),
                per_zone(self.mu_dlow, SINK_FRICTION),
                per_zone(self.cohesion_pa, SINK_COHESION),
                np.where(ground, g_t * along, 0.0),
                np.where(ground, g_t * across, 0.0),
                np.where(ground, self.g_n[at], G),
                np.where(kind == WALL, 1.0, np.where(outlet, 2.0, 0.0)),
            ]
        )
        affine = grid_affine_map(
            self.shape, self.dx, self.dy, self.xy_of_lower_left, frame, window
        )
        return Surface.affine(layers, affine, bounded=True)


def node_friction(tan_phi, slope_tan, wet_ratio, dynamic_ratio, rheology_mu=None):
    """Return the static and dynamic friction coefficients per node, dry and wet.

    Dry static friction ``tan(phi)``, wet ``wet_ratio tan(phi)`` (the paper's ``mu_s``,
    ``mu_slow``). Dry dynamic friction ``dynamic_ratio tan(phi)`` (Coulomb); wet dynamic
    friction ``dynamic_ratio`` times the wet static one, or, when the basal law is Voellmy's,
    its friction coefficient ``rheology_mu`` of saturated debris (capped by the dry value).
    Between the two the paper's eq. 4 decay with absorbed water applies, so a dry soil
    pushed off its bed slides like soil and stops, and a wet one runs out like debris.

    Examples
    --------
    >>> import numpy as np
    >>> [v.round(3).tolist() for v in node_friction(np.array([0.6]), 0.5, 0.8, 0.85)]
    [[0.6], [0.48], [0.51], [0.408]]
    >>> [v.tolist() for v in node_friction(np.array([0.6]), 0.5, 0.8, 0.85, 0.1)[2:]]
    [[0.51], [0.1]]
    """
    mu_s = np.asarray(tan_phi, dtype=float) * np.ones_like(np.asarray(slope_tan, float))
    mu_slow = wet_ratio * mu_s
    mu_d = dynamic_ratio * mu_s
    if rheology_mu is None:
        return mu_s, mu_slow, mu_d, dynamic_ratio * mu_slow
    return mu_s, mu_slow, mu_d, np.minimum(float(rheology_mu), mu_d)
