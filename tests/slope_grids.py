"""Small grids the component tests share (imported by name: pytest puts ``tests/`` on the path)."""

import math

from landlab import RasterModelGrid

DX = 10.0


def planar(shape=(7, 6), slope_deg=35.0, depth=1.0, rain=20.0):
    """A plane dipping east, soil of uniform depth, uniform rain (mm/h)."""
    grid = RasterModelGrid(shape, xy_spacing=DX)
    tan = math.tan(math.radians(slope_deg))
    grid.add_field("topographic__elevation", 500.0 - tan * grid.x_of_node, at="node")
    grid.add_full("soil__depth", depth, at="node")
    grid.add_full("rainfall__flux", rain, at="node")
    return grid
