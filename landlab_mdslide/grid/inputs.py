"""The node quantities of a step, computed once: :class:`NodeInputs`.

The slope and its downslope direction (of the ground under the active slides), the dry
friction ``tan(phi)``, the soil density, cohesion and hydraulic conductivity, from the grid's
fields where present, else from the options. The factor-of-safety screen, the terrain the
blocks feel, the soil water and the seeding all read them from one :class:`NodeInputs`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import coupling as cp
from ..terrain import valid_nodes
from .fields import M_PER_DAY, field_or_none


@dataclass(frozen=True)
class NodeInputs:
    """What the grid gives every node, for one step (flat node arrays, SI units).

    ``ground_m`` is the elevation the gradient is taken on (:func:`ground_elevation`);
    ``slope`` the given ``topographic__slope`` or the gradient's magnitude (a tangent);
    ``down_x, down_y`` the unit downslope direction (``+x`` on flat ground); ``dzdx, dzdy``
    the gradient; ``tan_phi`` the dry friction; ``density`` (kg/m3), ``cohesion_pa`` and
    ``conductivity_m_per_s``.
    """

    ground_m: np.ndarray
    slope: np.ndarray
    down_x: np.ndarray
    down_y: np.ndarray
    dzdx: np.ndarray
    dzdy: np.ndarray
    tan_phi: np.ndarray
    density: np.ndarray
    cohesion_pa: np.ndarray
    conductivity_m_per_s: np.ndarray

    def wet_friction(self, water_m, options):
        """Return the static friction of soil holding ``water_m`` (paper eq. 3)."""
        return cp.wet_friction_coefficient(
            self.tan_phi, water_m, options.wet_friction_ratio, options.wetting_depth_m
        )

    def column_load(self, depth_m, water_m):
        """Return the mass per unit horizontal area (kg/m2) of soil ``depth_m`` and water."""
        return cp.column_load(self.density, depth_m, water_m)


def node_param(grid, name, default):
    """Return the field ``name`` as floats, or ``default`` on every node without it."""
    values = field_or_none(grid, name)
    if values is None:
        return np.full(grid.number_of_nodes, float(default))
    return np.asarray(values, dtype=float)


def conductivity(grid, options):
    """Saturated hydraulic conductivity (m/s) per node (the field is in m/day)."""
    values = field_or_none(grid, "soil__saturated_hydraulic_conductivity")
    if values is None:
        return np.full(grid.number_of_nodes, options.conductivity_m_per_s)
    return np.asarray(values, dtype=float) * M_PER_DAY


def ground_elevation(grid, options, ledger):
    """Return the elevation of the ground under the active slides (m).

    The surface less the soil the active patches carry, when that soil is in the surface
    (``update_topography``): a moving slide must not slide down its own front.
    """
    z = grid.at_node["topographic__elevation"]
    if options.update_topography:
        z = z - (ledger.slide_change_m - ledger.dissolved_change_m)
    return z


def gradient(grid, ground_m):
    """Return ``(dz/dx, dz/dy)`` of ``ground_m`` on the valid nodes (not closed, finite)."""
    valid = valid_nodes(grid)
    z = np.where(valid, ground_m, 0.0)
    return cp.surface_gradient(grid.shape, grid.dx, grid.dy, z, valid)


def node_inputs(grid, options, ground_m):
    """Build the :class:`NodeInputs` of ``grid`` on the ground ``ground_m``.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> from landlab_mdslide.grid.options import SliderOptions
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> z = grid.add_field("topographic__elevation", 0.5 * grid.x_of_node, at="node")
    >>> inputs = node_inputs(grid, SliderOptions(), z)
    >>> float(inputs.slope[5]), float(inputs.down_x[5]), round(float(inputs.tan_phi[5]), 4)
    (0.5, -1.0, 0.6249)
    """
    dzdx, dzdy = gradient(grid, ground_m)
    given = field_or_none(grid, "topographic__slope")
    grad = np.hypot(dzdx, dzdy)
    slope = grad if given is None else given
    with np.errstate(invalid="ignore", divide="ignore"):
        down_x = np.where(grad > 0, -dzdx / grad, 1.0)
        down_y = np.where(grad > 0, -dzdy / grad, 0.0)
    friction = node_param(grid, "soil__internal_friction_angle", options.friction_angle_deg)
    return NodeInputs(
        ground_m=np.array(ground_m, dtype=float),
        slope=slope,
        down_x=down_x,
        down_y=down_y,
        dzdx=dzdx,
        dzdy=dzdy,
        tan_phi=np.tan(np.radians(friction)),
        density=node_param(grid, "soil__density", options.soil_density),
        cohesion_pa=node_param(grid, "soil__mode_total_cohesion", options.cohesion_pa),
        conductivity_m_per_s=conductivity(grid, options),
    )


def slope_field_and_gradient(grid, ground_m):
    """Return the given ``topographic__slope`` and the ground's gradient (None: no field)."""
    given = field_or_none(grid, "topographic__slope")
    if given is None:
        return None
    dzdx, dzdy = gradient(grid, ground_m)
    return np.array(given, dtype=float), np.hypot(dzdx, dzdy)
