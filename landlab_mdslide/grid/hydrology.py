"""The soil water of a step: the water coming in, its drainage, and the water table.

:func:`water_rate` and :func:`pore_water_m` are plain functions; :class:`SoilWater` is the
part of :class:`~landlab_mdslide.MDShallowLandslider` that keeps the water in its
:class:`~landlab_mdslide.grid.state.SliderState` (``hydrology="topmodel"``:
:mod:`landlab_mdslide.soil_water`).
"""

from __future__ import annotations

import numpy as np

from .. import soil_water as sw
from ..terrain import valid_nodes
from .fields import M_PER_DAY, field_or_none, rain_m_per_s
from .inputs import ground_elevation


def infiltration_now(grid):
    """Return a copy of ``soil_water_infiltration__depth`` as floats (None without)."""
    infiltration = field_or_none(grid, "soil_water_infiltration__depth")
    return None if infiltration is None else np.asarray(infiltration, dtype=float).copy()


def water_rate(grid, infiltration_last, warned, dt):
    """Water absorbed per second at each node during a step of ``dt`` s (m/s).

    The increment of the cumulative ``soil_water_infiltration__depth`` since
    ``infiltration_last`` over ``dt``, else the rain (:func:`~.fields.rain_m_per_s`), else 0.
    """
    infiltration = field_or_none(grid, "soil_water_infiltration__depth")
    if infiltration is not None:
        last = np.zeros(infiltration.shape) if infiltration_last is None else infiltration_last
        return (np.asarray(infiltration, dtype=float) - last) / dt
    rain = rain_m_per_s(grid, warned)
    return np.zeros(grid.number_of_nodes) if rain is None else rain


def pore_water_m(options, saturated_m, depth_m, water_m=None):
    """Thickness of the perched water table ``h_w = s / n`` (m).

    At most the soil ``depth_m``; 0 where the soil holds no water (``water_m``) and with
    ``hydrology="paper"``.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.grid.options import SliderOptions
    >>> pore_water_m(SliderOptions(porosity=0.4), np.array([0.2, 0.8]), np.ones(2)).tolist()
    [0.5, 1.0]
    """
    if options.hydrology == "paper":
        return np.zeros(np.shape(depth_m))
    pore = np.minimum(saturated_m / options.porosity, depth_m)
    return pore if water_m is None else np.where(np.asarray(water_m) > 0, pore, 0.0)


class SoilWater:
    """The component's soil water: routing, drainage, antecedent water, water fields."""

    def _pore_water_m(self, depth_m=None, water_m=None):
        """:func:`pore_water_m` of the component (default depth ``soil__depth``)."""
        depth = self._grid.at_node["soil__depth"] if depth_m is None else depth_m
        return pore_water_m(self._options, self._state.saturated_m, depth, water_m)

    def _routing_now(self):
        """Return the flow routing of the saturated flow.

        FlowAccumulator's fields when the grid has them, else a private one (``flow_director``)
        on the ground under the active slides, made again when that ground changed: with
        ``update_topography`` a moving slide changes the surface every step, the ground only
        when its patch dissolves.
        """
        grid = self._grid
        names = ("flow__receiver_node", "flow__upstream_node_order", "drainage_area")
        if all(name in grid.at_node for name in names):
            return sw.routing_of(grid)
        valid = valid_nodes(grid)
        z = ground_elevation(grid, self._options, self._state.ledger)
        z = np.where(valid, z, np.max(z[valid]) + 1.0 if valid.any() else 0.0)
        if self._routing is None or not np.array_equal(z, self._routing_elevation):
            self._routing = sw.routing_of(
                grid, elevation=z, flow_director=self._options.flow_director
            )
            self._routing_elevation = z
        return self._routing

    def _hydraulics(self, depth_m):
        """Routing, conductivity and outflow coefficient for soil of ``depth_m``."""
        o, grid = self._options, self._grid
        routing = self._routing_now()
        inputs = self._inputs_now()
        conductivity = inputs.conductivity_m_per_s
        coefficient = (
            sw.outflow_coefficient_per_s(
                inputs.slope, o.porosity, conductivity, grid.dx, grid.dx * grid.dy
            )
            * routing.core
        )
        return routing, conductivity, coefficient

    def _drain(self, rate_m_per_s, dt, depth_m):
        """Advance the soil water by ``dt`` (``hydrology="topmodel"``)."""
        o, grid, state = self._options, self._grid, self._state
        cell = grid.dx * grid.dy
        if not (rate_m_per_s.any() or state.unsaturated_m.any() or state.saturated_m.any()):
            return  # dry soil, no rain: nothing to drain (and no routing to make)
        routing, conductivity, coefficient = self._hydraulics(depth_m)
        u, s, runoff, outflow = sw.drain(
            state.unsaturated_m,
            state.saturated_m,
            rate_m_per_s,
            dt,
            depth_m=depth_m,
            porosity=o.porosity,
            conductivity_m_per_s=conductivity,
            routing=routing,
            coefficient_per_s=coefficient,
            area_m2=cell,
        )
        balance = state.water_balance
        balance.in_m3 += float(rate_m_per_s[routing.core].sum() * dt * cell)
        balance.outflow_m3 += outflow
        balance.runoff_m3 += float(runoff[routing.core].sum() * cell)
        state.unsaturated_m, state.saturated_m = u, s
        state.water_m = u + s

    def _start_antecedent_water(self):
        """Start the soil water at the steady state of the antecedent recharge (TOPMODEL).

        The recharge is ``antecedent_recharge_mm_per_day``; with ``hydrology="paper"`` or no
        recharge nothing is done.
        """
        o, grid, state = self._options, self._grid, self._state
        if o.hydrology == "paper" or o.antecedent_recharge_mm_per_day == 0:
            return
        recharge = o.antecedent_recharge_mm_per_day * 1e-3 * M_PER_DAY
        depth = np.asarray(grid.at_node["soil__depth"], dtype=float)
        routing, conductivity, _ = self._hydraulics(depth)
        slope = self._inputs_now().slope
        wetness = sw.steady_state_wetness(
            recharge, routing.drainage_area, grid.dx, conductivity * depth, slope
        )
        capacity = o.porosity * depth
        # the water table first, the unsaturated water in the pore space above it, as in a
        # step (sw.drain): a node the recharge saturates has its table at the surface
        s = np.minimum(wetness * capacity, capacity)
        u = np.minimum(
            recharge * sw.drainage_time_s(depth, o.porosity, conductivity), capacity - s
        )
        state.unsaturated_m = np.where(routing.core, u, 0.0)
        state.saturated_m = np.where(routing.core, s, 0.0)
        state.water_m = state.unsaturated_m + state.saturated_m
        state.water_balance.stored_start_m3 = float(
            state.water_m[routing.core].sum() * grid.dx * grid.dy
        )

    def _write_water(self):
        """Write ``soil_water__depth`` and ``soil__relative_wetness``."""
        at = self._grid.at_node
        at["soil_water__depth"][:] = self._state.water_m
        depth = at["soil__depth"]
        wetness = np.zeros(self._grid.number_of_nodes)
        np.divide(self._pore_water_m(), depth, out=wetness, where=depth > 0)
        at["soil__relative_wetness"][:] = wetness


def substep_ends(options, start_s, dt):
    """Return the clock at the end of each sub-step of a step (``hydrology_substep_s``).

    Examples
    --------
    >>> from landlab_mdslide.grid.options import SliderOptions
    >>> substep_ends(SliderOptions(), 0.0, 5 * 3600.0)  # 1 h, 2 h, then the 2 h left
    [3600.0, 10800.0, 18000.0]
    """
    first = options.hydrology_substep_s
    if options.hydrology != "topmodel" or first is None:
        return [start_s + dt]
    ends, done, length = [], 0.0, first
    while done + length < dt:
        done += length
        ends.append(start_s + done)
        length *= 2.0
    return [*ends, start_s + dt]
