"""Where a point of the plane stands on the sliding surface: the zone lookup, compiled.

The surface (:class:`~landlab_mdslide.md.surface.Surface`) is a raster of zones, read by the
kernels zone-major, ``zones[ix, iy, layer]`` with the layers of :data:`LAYERS`. A
:class:`ZoneMap` says which zone holds a point ``(x, y)``: axis-aligned
(``ix = floor((x - a0) / ax)``, ``iy = floor((y - b0) / ax)``) or, when ``affine`` is set,
``ix = floor(a0 + ax x + ay y) - off_x``, ``iy = floor(b0 + bx x + by y) - off_y``. Indices
outside the raster are clamped to its edge; a ``bounded`` surface instead stops the run before
a moving block reaches its outermost ring of zones.

This module imports nothing of the package: both the surface and the kernels use it.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from ._noalias import NoAliasCompiler

#: Order of the layers of a surface (``Surface.layers``, and the last axis of its zones).
LAYERS = ("mu_s", "mu_slow", "mu_d", "mu_dlow", "cohesion", "g_x", "g_y", "g_normal", "wall")
MU_S, MU_SLOW, MU_D, MU_DLOW, COHESION, G_X, G_Y, G_NORMAL, WALL = range(len(LAYERS))
#: Values of the surface's ``wall`` layer: a wall zone stops blocks, an outlet takes them off
#: the grid (:data:`landlab_mdslide.coupling.WALL`, :data:`~landlab_mdslide.coupling.OUTLET`)
WALL_ZONE, OUTLET_ZONE = 1.0, 2.0


class ZoneMap(NamedTuple):
    """The zone lookup of a surface: values the kernels keep in registers (see module doc).

    Examples
    --------
    >>> zmap = ZoneMap(False, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0, 0, False)  # 2-unit zones
    >>> zones_of(np.array([0.5, 4.5]), np.array([0.0, 3.0]), zmap, (3, 3))
    (array([0, 2]), array([0, 1]))
    """

    #: Whether the map is affine (else axis-aligned, with zones of side ``ax``).
    affine: bool
    a0: float
    ax: float
    ay: float
    b0: float
    bx: float
    by: float
    #: Offsets of the affine map's indices.
    off_x: int
    off_y: int
    #: Whether the run stops before a moving block reaches the outermost ring of zones.
    bounded: bool


@njit(cache=True, inline="always", error_model="numpy")
def raw_zone(x, y, zmap):
    """Zone indices of point ``(x, y)``, unclamped."""
    if not zmap.affine:
        return (
            int(math.floor((x - zmap.a0) / zmap.ax)),
            int(math.floor((y - zmap.b0) / zmap.ax)),
        )
    return (
        int(math.floor(zmap.a0 + zmap.ax * x + zmap.ay * y)) - zmap.off_x,
        int(math.floor(zmap.b0 + zmap.bx * x + zmap.by * y)) - zmap.off_y,
    )


@njit(cache=True, inline="always", error_model="numpy")
def zone(x, y, zmap, nsx, nsy):
    """Zone indices of point ``(x, y)`` on ``nsx x nsy`` zones, clamped to the raster.

    ``zmap`` is a :class:`ZoneMap` or a :class:`Ground` (any group with its fields).
    """
    ix, iy = raw_zone(x, y, zmap)
    return min(max(ix, 0), nsx - 1), min(max(iy, 0), nsy - 1)


@njit(cache=True, inline="always", error_model="numpy")
def zone_length(zmap):
    """Return the shortest move that can change a point's zone index (length)."""
    if not zmap.affine:
        return zmap.ax
    return 1.0 / max(math.sqrt(zmap.ax**2 + zmap.ay**2), math.sqrt(zmap.bx**2 + zmap.by**2))


@njit(cache=True, inline="always", error_model="numpy")
def near_edge(x, y, zmap, nsx, nsy):
    """On a bounded surface: whether ``(x, y)`` lies in or beyond its outermost ring of zones."""
    if not zmap.bounded:
        return False
    ix, iy = raw_zone(x, y, zmap)
    return ix < 1 or iy < 1 or ix > nsx - 2 or iy > nsy - 2


@njit(cache=True, inline="always", error_model="numpy")
def is_wall(x, y, zones, zmap):
    """Whether point ``(x, y)`` stands in a wall zone."""
    ix, iy = zone(x, y, zmap, zones.shape[0], zones.shape[1])
    return zones[ix, iy, WALL] == WALL_ZONE


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def zones_of(x, y, zmap, shape):
    """Clamped zone indices of many points on ``shape`` zones: the kernels' lookup, for Python."""
    nsx, nsy = shape
    ix = np.empty(x.size, np.int64)
    iy = np.empty(x.size, np.int64)
    for i in range(x.size):
        ix[i], iy[i] = zone(x[i], y[i], zmap, nsx, nsy)
    return ix, iy


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def walls_near(zones, zmap, reach):
    """Per zone, 1 where a wall zone is among it and its 8 neighbours (uint8, ``nx, ny``).

    From a zone marked 0 no move shorter than the zone length reaches a wall (each zone index
    changes by one at most, clamped or not), so a block there skips its wall checks, with the
    same result. ``reach`` is the longest move the caller checks that way: when it is not
    shorter than the zone length every zone is marked 1 (always check).
    """
    nsx, nsy = zones.shape[0], zones.shape[1]
    if reach >= zone_length(zmap):
        return np.ones((nsx, nsy), np.uint8)
    near = np.zeros((nsx, nsy), np.uint8)
    for ix in range(nsx):
        for iy in range(nsy):
            if zones[ix, iy, WALL] == WALL_ZONE:
                near[max(ix - 1, 0) : ix + 2, max(iy - 1, 0) : iy + 2] = 1
    return near


#: What the kernels read of the surface, built by :func:`ground` once per surface (never in
#: the step loop): ``zones`` (float64, ``(nx, ny, len(LAYERS))``, the zones' layers,
#: zone-major), ``walls`` (whether any zone is a wall or an outlet), ``near`` (uint8, ``(nx,
#: ny)``: :func:`walls_near`, zones marked 0 skip the wall checks), ``max_move`` (the longest
#: sub-move of a drift near walls, half a zone), then the fields of :class:`ZoneMap`. One flat
#: group, so that it crosses into the kernels' parallel loops (they take no nested groups);
#: the lookup functions above take it for a map.
Ground = NamedTuple(
    "Ground",
    [
        ("zones", np.ndarray),
        ("walls", bool),
        ("near", np.ndarray),
        ("max_move", float),
        *ZoneMap.__annotations__.items(),
    ],
)


def ground(zones, zmap, skin) -> Ground:
    """Return the :class:`Ground` of ``zones`` seen through ``zmap``, for a list ``skin``.

    Zones with no wall within a wall probe (half the skin) or a sub-move (half a zone) skip
    the wall checks.
    """
    max_move = 0.5 * zone_length(zmap)
    walls = bool(zones[:, :, WALL].max() > 0.0)  # walls (1) or outlets (2) somewhere
    near = walls_near(zones, zmap, max(0.5 * skin, max_move))
    return Ground(zones, walls, near, max_move, *zmap)
