"""Built-in synthetic landscapes for examples, tests and the command line."""

from __future__ import annotations

import numpy as np
from landlab import RasterModelGrid


def hillslope_hollow(shape=(40, 24), spacing=10.0, steep_deg=32.0, gentle_deg=12.0,
                     hollow_depth_m=4.0, soil_nose_m=0.5, soil_axis_m=2.0):
    """A hillslope with a convergent hollow: steep above, gentle below, soil thick in the axis.

    Rows run upslope (north), columns across; the slope faces south (``-y``). The upper
    ``60 %`` of the profile is ``steep_deg``, the lower part ``gentle_deg``, joined smoothly;
    a parabolic hollow ``hollow_depth_m`` deep at its axis (the middle column) makes the
    contours converge, and the soil thickens from ``soil_nose_m`` on the flanks to
    ``soil_axis_m`` in the axis, as colluvium does in hollows. The lower edge is open
    (fixed value), the others closed.

    Returns
    -------
    RasterModelGrid
        With ``topographic__elevation`` and ``soil__depth`` at nodes (m).

    Examples
    --------
    >>> grid = hillslope_hollow()
    >>> grid.shape
    (40, 24)
    >>> z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    >>> bool((z[-1] > z[0]).all())  # upslope is higher
    True
    """
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    y = grid.y_of_node
    x = grid.x_of_node
    length = y.max()
    y_break = 0.4 * length
    width = 0.1 * length
    steep, gentle = np.tan(np.radians(steep_deg)), np.tan(np.radians(gentle_deg))
    # slope varies from gentle to steep across the break: integrate a logistic gradient
    s = np.linspace(0.0, length, 2001)
    grad = gentle + (steep - gentle) / (1.0 + np.exp(-(s - y_break) / (0.25 * width)))
    profile = np.concatenate([[0.0], np.cumsum(0.5 * (grad[1:] + grad[:-1]) * np.diff(s))])
    z = np.interp(y, s, profile)
    half = 0.5 * (x.max() - x.min())
    across = (x - x.min() - half) / half  # -1 .. 1
    z += hollow_depth_m * (across**2 - 1.0) * np.clip(y / length, 0.0, 1.0)
    soil = soil_nose_m + (soil_axis_m - soil_nose_m) * (1.0 - across**2)
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("soil__depth", soil, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)
    return grid
