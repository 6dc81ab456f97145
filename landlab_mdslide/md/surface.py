"""The sliding surface: random friction and cohesion per zone, and gravity, fixed in space.

The surface is a regular raster in the slope's tangent plane. Each cell (a "zone", paper:
"roughness of the sliding surface") holds the friction coefficients, the cohesion force and
the gravity components felt by a block standing on it. Blocks look their zone up from their
current position every step; outside the raster they use the nearest edge cell.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import Parameters

#: Order of the layers in :attr:`Surface.layers`.
LAYERS = ("mu_s", "mu_slow", "mu_d", "mu_dlow", "cohesion", "g_x", "g_y", "g_normal")


@dataclass(frozen=True)
class Surface:
    """A raster of surface properties in the tangent plane.

    Attributes
    ----------
    x0, y0 : float
        Lower-left corner of cell ``(0, 0)`` (length).
    cell : float
        Side of a square cell (length).
    layers : ndarray of float64, shape (8, nx, ny)
        Per cell, in the order of :data:`LAYERS`: ``mu_s, mu_slow, mu_d, mu_dlow`` (-),
        cohesion force ``c'`` (force), tangential gravity ``g_x, g_y`` (acceleration, ``x``
        downslope) and normal gravity ``g_normal = g cos(alpha)`` (acceleration).

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.md import PAPER
    >>> surface = Surface.rough_plane(PAPER, (0.0, 9.0, 0.0, 3.0), np.random.default_rng(0))
    >>> surface.layers.shape, surface.cell
    ((8, 6, 4), 3.0)
    >>> bool((surface.layer("mu_slow") <= surface.layer("mu_s")).all())
    True
    """

    x0: float
    y0: float
    cell: float
    layers: np.ndarray

    def __post_init__(self):
        layers = np.ascontiguousarray(self.layers, dtype=np.float64)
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
        object.__setattr__(self, "layers", layers)

    @property
    def geometry(self) -> np.ndarray:
        """``[x0, y0, cell]`` as float64, the form the kernels take."""
        return np.array([self.x0, self.y0, self.cell], dtype=np.float64)

    def layer(self, name: str) -> np.ndarray:
        """One layer by name (a view), shape ``(nx, ny)``."""
        return self.layers[LAYERS.index(name)]

    @classmethod
    def rough_plane(
        cls, params: Parameters, bounds: tuple[float, float, float, float], rng
    ) -> Surface:
        """A plane of constant slope with friction and cohesion random per zone.

        Each zone draws ``mu_s, mu_slow, mu_d, mu_dlow`` independently from normal laws
        ``(mean, friction_sd)`` and the cohesion from ``(cohesion_mean, cohesion_sd)``;
        negative draws are set to zero and the wet coefficients are capped by the dry ones of
        the same zone (``mu_slow <= mu_s``, ``mu_dlow <= mu_d``) so that wetting never
        strengthens a zone.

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
        nx = int(np.floor((xmax - x0) / z)) + 2
        ny = int(np.floor((ymax - y0) / z)) + 2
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
            ]
        )
        return cls(x0=x0, y0=y0, cell=z, layers=layers)
