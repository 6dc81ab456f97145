"""Soil water that drains and converges: a transient TOPMODEL on the grid's flow routing.

Every node's soil column holds water in two stores (depths of water per unit horizontal
area, m):

* the **unsaturated store** ``u``: rain (or the increment of cumulative infiltration) enters
  it and drains downwards to the water table as a linear reservoir,
  ``du/dt = I - u / tau`` with ``tau = n z / K_s`` (porosity ``n``, soil depth ``z``,
  saturated conductivity ``K_s``): a saturated column drains at ``K_s``, the unit-gradient
  flux, and the drainage falls in proportion to the water left (a linearised gravity
  drainage; Iverson 2000, Water Resour. Res. 36, 1897-1910, puts the vertical response at
  ``Z^2 / D_0``, hours for shallow soils);
* the **saturated store** ``s`` (the perched water table of thickness ``h_w = s / n`` on the
  soil-bedrock contact): fed by that drainage and by the saturated flow from the nodes
  upslope, it drains downslope along the flow routing as slope-parallel Darcy flow,
  ``Q = K_s h_w sin(theta) b`` (m3/s, contour width ``b``).

At steady state under a recharge ``R`` every node passes on ``R a`` (``a`` its drainage
area), so the relative wetness ``W = h_w / z`` is TOPMODEL's and SHALSTAB's
``W = min(1, R a / (T b sin(theta)))`` with transmissivity ``T = K_s z`` (Beven and Kirkby
1979, Hydrol. Sci. Bull. 24, 43-69; Montgomery and Dietrich 1994, Water Resour. Res. 30,
1153-1171): :func:`steady_state_wetness`. Water that finds no pore space left (``u + s >
n z``) leaves as saturation-excess runoff; water that reaches an open boundary node leaves
as outflow. The balance ``stored(t) - stored(0) = in - outflow - runoff`` holds to round-off:
the vertical store is integrated exactly over a step, the saturated one by implicit Euler in
upstream-to-downstream order (unconditionally stable, and its steady state is exactly the
closed form on the routing's drainage area).

The routing is Landlab's :class:`~landlab.components.FlowAccumulator`: its fields on the
grid when they are there (``flow__receiver_node``, ``flow__upstream_node_order``, and
``flow__receiver_proportions`` for multiple-flow directors), or one run on a private copy of
the grid (:func:`routing_of`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numba
import numpy as np

#: Drainable porosity (-) of the soil where no field gives it. Sandy and silty colluvium:
#: 0.35-0.5 (Freeze and Cherry 1979, Groundwater, table 2.4).
POROSITY = 0.4
#: Saturated hydraulic conductivity (m/s). Silty sand 1e-7 to 1e-3 m/s (Freeze and Cherry
#: 1979, table 2.2); forest colluvium of the Oregon Coast Range about 1e-5 to 1e-4 m/s
#: (Montgomery et al. 1997, Water Resour. Res. 33, 91-109).
CONDUCTIVITY_M_PER_S = 1e-5


class FlowNetwork(NamedTuple):
    """The arrays of a :class:`Routing` the saturated step reads (a numba argument group)."""

    order: np.ndarray
    receivers: np.ndarray
    proportions: np.ndarray
    core: np.ndarray


@dataclass(frozen=True)
class Routing:
    """Where each node's saturated flow goes (plain node arrays).

    ``order``: the core nodes, every node after all the nodes that drain into it;
    ``receivers``, ``proportions``: shape ``(n_nodes, k)``, receiver nodes (-1: none) and the
    share of the node's outflow each gets; ``core``: the nodes whose water is solved (water
    that reaches any other node has left the grid); ``drainage_area`` (m2).
    """

    order: np.ndarray
    receivers: np.ndarray
    proportions: np.ndarray
    core: np.ndarray
    drainage_area: np.ndarray

    @property
    def network(self) -> FlowNetwork:
        """The flow network as one argument group for the numba step."""
        return FlowNetwork(self.order, self.receivers, self.proportions, self.core)


def routing_of(grid, elevation=None, flow_director="D8"):
    """Return the :class:`Routing` of ``grid``.

    From FlowAccumulator's fields on it, or from a FlowAccumulator run on a private copy of
    the grid over ``elevation``.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 5), xy_spacing=10.0)
    >>> routing = routing_of(grid, elevation=grid.x_of_node * 0.5)  # draining to x = 0
    >>> routing.drainage_area[grid.core_nodes].tolist()
    [300.0, 200.0, 100.0]
    >>> routing.order.tolist()  # upslope first
    [8, 7, 6]
    """
    names = ("flow__receiver_node", "flow__upstream_node_order", "drainage_area")
    if elevation is None and all(name in grid.at_node for name in names):
        at = grid.at_node
        proportions = (
            at["flow__receiver_proportions"] if "flow__receiver_proportions" in at else None
        )
        return _routing(
            grid,
            at["flow__receiver_node"],
            proportions,
            at["flow__upstream_node_order"],
            at["drainage_area"],
        )
    from landlab import RasterModelGrid
    from landlab.components import FlowAccumulator

    copy = RasterModelGrid(
        grid.shape, xy_spacing=(grid.dx, grid.dy), xy_of_lower_left=grid.xy_of_lower_left
    )
    copy.status_at_node[:] = grid.status_at_node
    z = grid.at_node["topographic__elevation"] if elevation is None else elevation
    copy.add_field("topographic__elevation", np.asarray(z, dtype=float).copy(), at="node")
    FlowAccumulator(copy, flow_director=flow_director).run_one_step()
    at = copy.at_node
    return _routing(
        copy,
        at["flow__receiver_node"],
        at.get("flow__receiver_proportions"),
        at["flow__upstream_node_order"],
        at["drainage_area"],
    )


def _routing(grid, receivers, proportions, upstream_order, drainage_area):
    n = grid.number_of_nodes
    receivers = np.asarray(receivers, dtype=np.int64).reshape(n, -1)
    if proportions is None:
        proportions = np.ones(receivers.shape)
    proportions = np.asarray(proportions, dtype=float).reshape(n, -1)
    core = np.zeros(n, dtype=bool)
    core[grid.core_nodes] = True
    order = np.asarray(upstream_order, dtype=np.int64)[::-1]  # Landlab's is downstream first
    return Routing(
        order[core[order]],
        receivers,
        proportions,
        core,
        np.asarray(drainage_area, dtype=float).copy(),
    )


def steady_state_wetness(
    recharge_m_per_s, drainage_area_m2, width_m, transmissivity_m2_per_s, slope_tan
):
    """TOPMODEL/SHALSTAB relative wetness ``W = min(1, R a / (T b sin(theta)))``.

    ``1`` where nothing drains (flat ground or no transmissivity) and water comes in.

    Examples
    --------
    >>> round(float(steady_state_wetness(1e-7, 1000.0, 10.0, 1e-5, 0.75)), 6)
    1.0
    >>> round(float(steady_state_wetness(1e-8, 1000.0, 10.0, 1e-5, 0.75)), 6)  # sin = 0.6
    0.166667
    """
    sin = np.asarray(slope_tan, dtype=float) / np.sqrt(1.0 + np.asarray(slope_tan) ** 2)
    capacity = np.asarray(transmissivity_m2_per_s * width_m * sin, dtype=float)
    inflow = np.asarray(recharge_m_per_s * np.asarray(drainage_area_m2), dtype=float)
    inflow, capacity = np.broadcast_arrays(inflow, capacity)
    wetness = np.where(inflow > 0, 1.0, 0.0)
    np.divide(inflow, capacity, out=wetness, where=capacity > 0)
    return np.minimum(wetness, 1.0)


def drainage_time_s(depth_m, porosity, conductivity_m_per_s):
    """Time constant ``tau = n z / K_s`` (s) of the unsaturated store (0 without soil).

    Examples
    --------
    >>> float(drainage_time_s(1.0, 0.4, 1e-5))
    40000.0
    """
    depth = np.asarray(depth_m, dtype=float)
    depth, conductivity = np.broadcast_arrays(depth, np.asarray(conductivity_m_per_s, dtype=float))
    out = np.zeros(depth.shape)
    # no soil, no store: 0 even where the conductivity of bare ground is 0 (Landlab's zeros)
    np.divide(porosity * depth, conductivity, out=out, where=depth > 0)
    return out if out.ndim else float(out)


def outflow_coefficient_per_s(slope_tan, porosity, conductivity_m_per_s, width_m, area_m2):
    """Return ``k`` of the saturated store's outflow ``Q / A = k s`` (1/s).

    ``k = K_s sin(theta) b / (n A)``.

    Examples
    --------
    >>> round(float(outflow_coefficient_per_s(0.75, 0.4, 1e-5, 10.0, 100.0)), 12)
    1.5e-06
    """
    sin = np.asarray(slope_tan, dtype=float) / np.sqrt(1.0 + np.asarray(slope_tan) ** 2)
    return conductivity_m_per_s * sin * width_m / (porosity * area_m2)


@dataclass
class WaterBalance:
    """Water volumes (m3) since the start.

    Water in, out through the outlets, run off, and the water stored at the start.
    """

    in_m3: float = 0.0
    outflow_m3: float = 0.0
    runoff_m3: float = 0.0
    stored_start_m3: float = 0.0


def drain(
    unsaturated_m,
    saturated_m,
    rate_m_per_s,
    dt_s,
    *,
    depth_m,
    porosity,
    conductivity_m_per_s,
    routing,
    coefficient_per_s,
    area_m2,
):
    """Run one step of both stores.

    Returns ``(u, s, runoff_m, outflow_m3)``: the stores at the end of the step, the runoff
    per node (m) and the volume that left through the outlets.

    The input ``rate_m_per_s`` (>= 0) falls on the core nodes; water beyond the pore space
    ``n z`` runs off. Soil that is gone (a slide took it) leaves its water as runoff first.

    Examples
    --------
    A 3 x 5 grid draining west: after a storm the water is in, out or still there.

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 5), xy_spacing=10.0)
    >>> routing = routing_of(grid, elevation=grid.x_of_node * 0.5)
    >>> z = np.ones(15)
    >>> k = outflow_coefficient_per_s(0.5, 0.4, 1e-4, 10.0, 100.0) * routing.core
    >>> u, s, runoff, out = drain(np.zeros(15), np.zeros(15), np.full(15, 1e-5), 3600.0,
    ...                           depth_m=z, porosity=0.4, conductivity_m_per_s=1e-4,
    ...                           routing=routing, coefficient_per_s=k, area_m2=100.0)
    >>> stored = (u + s)[routing.core].sum() * 100.0
    >>> bool(np.isclose(stored + runoff.sum() * 100.0 + out, 3 * 1e-5 * 3600 * 100.0))
    True
    """
    core = routing.core
    capacity = porosity * np.asarray(depth_m, dtype=float)
    u0 = np.where(core, unsaturated_m, 0.0)
    s0 = np.where(core, saturated_m, 0.0)
    # soil that is gone leaves its water: the unsaturated water first
    excess = np.maximum(u0 + s0 - capacity, 0.0)
    from_u = np.minimum(excess, u0)
    u0 = np.maximum(u0 - from_u, 0.0)
    s0 = np.maximum(s0 - (excess - from_u), 0.0)  # round-off must not leave -1e-18 of water
    runoff = excess.copy()
    rate = np.where(core, rate_m_per_s, 0.0)
    tau = drainage_time_s(depth_m, porosity, conductivity_m_per_s)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        keep = np.where(tau > 0, np.exp(-dt_s / tau), 0.0)
    u1 = u0 * keep + rate * tau * (1.0 - keep)
    room = capacity - s0  # what the unsaturated water may fill
    infiltration_excess = np.maximum(u1 - room, 0.0)
    u1 = np.maximum(u1 - infiltration_excess, 0.0)
    runoff += infiltration_excess
    # >= 0 but for round-off (1e-20), which must not reach the blocks as negative water
    recharge = np.maximum(u0 + rate * dt_s - u1 - infiltration_excess, 0.0)
    s1, store_runoff, outflow_m3 = _saturated_step(
        routing.network,
        np.asarray(coefficient_per_s, dtype=float),
        s0,
        recharge,
        capacity,
        float(dt_s),
        float(area_m2),
    )
    # a water table risen to the surface leaves no room for the unsaturated water above it
    overflow = np.maximum(u1 + s1 - capacity, 0.0)
    u1 = np.maximum(u1 - overflow, 0.0)
    return u1, s1, runoff + store_runoff + overflow, outflow_m3


@numba.njit(cache=True)
def _saturated_step(network, k, s0, recharge, cap, dt, area):
    """Take one implicit Euler step of ``ds/dt = r + Q_in / A - k s``, node by node.

    Upslope first along ``network`` (a :class:`FlowNetwork`), the store capped at ``cap``
    (the excess runs off). Returns ``(s1, runoff, outflow_m3)``.
    """
    order, receivers, proportions, core = network
    n = s0.size
    s1 = s0.copy()
    runoff = np.zeros(n)
    inflow = np.zeros(n)  # m3 over the step, from the nodes upslope
    outflow = 0.0
    for node in order:
        leaving = 0.0  # share of the outflow that reaches another node (0 in a pit)
        for j in range(receivers.shape[1]):
            to = receivers[node, j]
            if to >= 0 and to != node:
                leaving += proportions[node, j]
        rate = dt * k[node] * leaving
        supply = s0[node] + recharge[node] + inflow[node] / area
        s = supply / (1.0 + rate)
        if s > cap[node]:
            s = max(cap[node], 0.0)
            runoff[node] = supply - s * (1.0 + rate)
        s1[node] = s
        out_m3 = dt * k[node] * s * area
        for j in range(receivers.shape[1]):
            to = receivers[node, j]
            if to < 0 or to == node:
                continue
            if core[to]:
                inflow[to] += proportions[node, j] * out_m3
            else:
                outflow += proportions[node, j] * out_m3
    return s1, runoff, outflow
