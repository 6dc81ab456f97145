"""The sliding surface: random friction and cohesion per zone, and gravity, fixed in space.

The surface is a regular raster of zones (paper: "roughness of the sliding surface"). Each
zone holds the friction coefficients, the cohesion, the gravity components felt by a block
standing on it, and whether it is a wall. Blocks look their zone up from their current
position every step. The paper's surface is a raster aligned with the plane's axes, and
outside it blocks use the nearest edge zone. The grid component's surface is a window of the
grid's cells seen from a patch's tilted plane (:meth:`Surface.affine`), so that a block reads
exactly the node whose cell it stands on; such a surface is *bounded*: the model stops before
a moving block leaves it, and the caller hands it a larger window.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .parameters import Parameters
from .zones import LAYERS, ZoneMap, zones_of

__all__ = ["LAYERS", "MAX_SURFACE_BYTES", "Surface"]

#: The largest rough plane :meth:`Surface.rough_plane` makes (bytes).
MAX_SURFACE_BYTES = 4 * 2**30


@dataclass(frozen=True)
class Surface:
    """A raster of surface properties in the tangent plane.

    Attributes
    ----------
    x0, y0 : float
        Lower-left corner of cell ``(0, 0)`` (length).
    cell : float
        Side of a square cell (length).
    layers : ndarray of float64, shape (9, nx, ny)
        Per cell, in the order of :data:`LAYERS`: ``mu_s, mu_slow, mu_d, mu_dlow`` (-),
        cohesion force ``c'`` (force), tangential gravity ``g_x, g_y`` (acceleration, ``x``
        downslope), normal gravity ``g_normal = g cos(alpha)`` (acceleration) and ``wall``
        (0: ground; 1: a wall, never entered; 2: an outlet, where a moving block stops for
        good). An ``(8, nx, ny)`` array is taken as
        having no walls. A view of :attr:`zones`.
    zones : ndarray of float64, shape (nx, ny, 9)
        The same values zone-major (set from ``layers``): the form the kernels read.
    affine : tuple of 8 floats, optional
        ``(a0, ax, ay, b0, bx, by, off_x, off_y)``: zone ``(floor(a0 + ax x + ay y) - off_x,
        floor(b0 + bx x + by y) - off_y)`` holds point ``(x, y)``, instead of the axis-aligned
        ``x0, y0, cell`` (see :meth:`affine`).
    bounded : bool
        Whether the model must stop before a moving block reaches the outermost ring of zones
        (default False: outside the raster the nearest edge zone is used).

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.md import PAPER
    >>> surface = Surface.rough_plane(PAPER, (0.0, 9.0, 0.0, 3.0), np.random.default_rng(0))
    >>> surface.layers.shape, surface.cell
    ((9, 6, 4), 3.0)
    >>> bool((surface.layer("mu_slow") <= surface.layer("mu_s")).all())
    True
    """

    x0: float
    y0: float
    cell: float
    layers: np.ndarray
    affine_map: tuple | None = None
    bounded: bool = False

    def __post_init__(self):
        layers = np.ascontiguousarray(self.layers, dtype=np.float64)
        if layers.ndim == 3 and layers.shape[0] == len(LAYERS) - 1:
            layers = np.concatenate([layers, np.zeros((1, *layers.shape[1:]))])
        if layers.ndim != 3 or layers.shape[0] != len(LAYERS) or 0 in layers.shape:
            raise ValueError(
                f"Surface.layers must have shape ({len(LAYERS)}, nx, ny), got {layers.shape}"
            )
        if not np.all(np.isfinite(layers)):
            raise ValueError("Surface.layers must be finite")
        if not self.cell > 0:
            raise ValueError(f"Surface.cell must be > 0, got {self.cell!r}")
        if np.any(layers[:5] < 0):
            raise ValueError("Surface friction and cohesion layers must be >= 0")
        if np.any(layers[1] > layers[0]) or np.any(layers[3] > layers[2]):
            raise ValueError("Surface: need mu_slow <= mu_s and mu_dlow <= mu_d in every zone")
        if self.affine_map is not None:
            affine = tuple(float(v) for v in self.affine_map)
            if len(affine) != 8 or not all(np.isfinite(affine)):
                raise ValueError(f"Surface.affine_map must be 8 finite numbers, got {affine!r}")
            object.__setattr__(self, "affine_map", affine)
        # stored zone-major, (nx, ny, layer): a block's lookup reads one cache line, not nine
        object.__setattr__(self, "zones", np.ascontiguousarray(np.moveaxis(layers, 0, -1)))
        object.__setattr__(self, "layers", self.zones.transpose(2, 0, 1))
        object.__setattr__(self, "bounded", bool(self.bounded))

    @classmethod
    def affine(cls, layers, affine_map, bounded=True) -> Surface:
        """Make a surface whose zones are found through an affine map of the plane.

        Examples
        --------
        >>> import numpy as np
        >>> layers = np.zeros((9, 4, 3))
        >>> s = Surface.affine(layers, (0.5, 0.1, 0.0, 0.5, 0.0, 0.1, 0, 0))  # 10-unit zones
        >>> [v.tolist() for v in s.zone_of(np.array([0.0, 14.0]), np.array([0.0, 26.0]))]
        [[0, 1], [0, 2]]
        """
        return cls(x0=0.0, y0=0.0, cell=1.0, layers=layers, affine_map=affine_map, bounded=bounded)

    zones: np.ndarray = field(init=False, repr=False, compare=False)

    @property
    def geometry(self) -> ZoneMap:
        """The zone lookup, the form the kernels take (:class:`~.zones.ZoneMap`)."""
        if self.affine_map is None:
            x0, y0, cell = float(self.x0), float(self.y0), float(self.cell)
            return ZoneMap(False, x0, cell, 0.0, y0, 0.0, 0.0, 0, 0, self.bounded)
        a0, ax, ay, b0, bx, by, off_x, off_y = self.affine_map
        return ZoneMap(True, a0, ax, ay, b0, bx, by, int(off_x), int(off_y), self.bounded)

    def zone_of(self, x, y):
        """Zone indices ``(ix, iy)`` of points, clamped: the very lookup of the kernels."""
        x = np.ascontiguousarray(x, dtype=np.float64)
        y = np.ascontiguousarray(y, dtype=np.float64)
        return zones_of(x, y, self.geometry, self.zones.shape[:2])

    def layer(self, name: str) -> np.ndarray:
        """One layer by name (a view), shape ``(nx, ny)``."""
        return self.layers[LAYERS.index(name)]

    @classmethod
    def rough_plane(
        cls, params: Parameters, bounds: tuple[float, float, float, float], rng
    ) -> Surface:
        """Make a plane of constant slope with friction and cohesion random per zone.

        Each zone draws ``mu_s, mu_slow, mu_d, mu_dlow`` independently from normal laws
        ``(mean, friction_sd)`` and the cohesion from ``(cohesion_mean, cohesion_sd)``;
        negative draws are set to zero and the wet coefficients are capped by the dry ones of
        the same zone (``mu_slow <= mu_s``, ``mu_dlow <= mu_d``) so that wetting never
        strengthens a zone.

        The draws are the paper's, independent, so a zone's kinetic friction may exceed its
        static one (``mu_dlow > mu_slow`` in about a quarter of the paper preset's zones). A
        block that fails there while its kinetic friction exceeds the pull stays put, flagged
        moving (see :class:`Parameters`). A :class:`~landlab_mdslide.md.model.BlockModel`
        drawing its plane from means that make every failing block do so (``mu_slow <
        tan(alpha) <= mu_dlow`` under rain, or the dry pair alike) warns.

        Parameters
        ----------
        params : Parameters
        bounds : (xmin, xmax, ymin, ymax)
            Region the raster must cover (length); it is padded by one zone on every side.
        rng : numpy.random.Generator
        """
        xmin, xmax, ymin, ymax = bounds
        z = params.zone_size
        x0, y0 = xmin - z, ymin - z
        nx_f, ny_f = np.floor((xmax - x0) / z) + 2, np.floor((ymax - y0) / z) + 2
        size = nx_f * ny_f * len(LAYERS) * 8
        if not size <= MAX_SURFACE_BYTES:
            raise ValueError(
                f"Parameters.zone_size = {z!r} makes {nx_f:.3g} x {ny_f:.3g} zones over the "
                f"blocks' extent, {size / 2**30:.3g} GiB of surface (at most "
                f"{MAX_SURFACE_BYTES / 2**30:.0f} GiB): use larger zones"
            )
        nx, ny = int(nx_f), int(ny_f)
        means = (params.mu_s, params.mu_slow, params.mu_d, params.mu_dlow)
        draws = [rng.normal(m, params.friction_sd, (nx, ny)) for m in means]
        cohesion = rng.normal(params.cohesion_mean, params.cohesion_sd, (nx, ny))
        mu_s, mu_slow, mu_d, mu_dlow = (np.maximum(d, 0.0) for d in draws)
        mu_slow = np.minimum(mu_slow, mu_s)
        mu_dlow = np.minimum(mu_dlow, mu_d)
        alpha = params.slope_rad
        layers = np.stack(
            [
                mu_s,
                mu_slow,
                mu_d,
                mu_dlow,
                np.maximum(cohesion, 0.0),
                np.full((nx, ny), params.g * np.sin(alpha)),
                np.zeros((nx, ny)),
                np.full((nx, ny), params.g * np.cos(alpha)),
                np.zeros((nx, ny)),
            ]
        )
        return cls(x0=x0, y0=y0, cell=z, layers=layers)
