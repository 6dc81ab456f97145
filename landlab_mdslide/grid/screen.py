"""The factor-of-safety screen and what the blocks feel: one friction law for both.

The screen's factor of safety (:func:`factor_of_safety`) and the ground's static friction
the blocks stand on (:func:`static_friction`) take the friction of the soil water of now
(paper eq. 3, :meth:`NodeInputs.wet_friction <.inputs.NodeInputs.wet_friction>`) times the
effective-stress fraction of the water table
(:func:`~landlab_mdslide.coupling.effective_friction`). :func:`terrain` builds the
:class:`~landlab_mdslide.coupling.Terrain` of the blocks, :func:`block_soil` and
:func:`block_rules` what a node's soil becomes.
"""

from __future__ import annotations

import math

import numpy as np

from .. import coupling as cp
from .. import patches as pt
from . import alerts
from . import inputs as ni
from .inputs import NodeInputs


def factor_of_safety(inputs, options, water_m, depth_m, pore_water_m):
    """Return the infinite-slope factor of safety of soil ``depth_m`` holding ``water_m``.

    :func:`~landlab_mdslide.coupling.factor_of_safety` with the wet friction of ``inputs``.
    """
    return cp.factor_of_safety(
        inputs.slope,
        depth_m,
        water_m,
        inputs.density,
        inputs.wet_friction(water_m, options),
        inputs.cohesion_pa,
        pore_water_m=pore_water_m,
    )


def static_friction(inputs, options, water_m, depth_m, pore_water_m):
    """Return the static friction of the soil water of now.

    Paper eq. 3 on the water held, times the effective-stress fraction of the water table
    (``hydrology="topmodel"``): the friction :func:`factor_of_safety` uses.
    """
    mu = inputs.wet_friction(water_m, options)
    return cp.effective_friction(mu, inputs.column_load(depth_m, water_m), pore_water_m)


def terrain(grid, inputs, options, static_mu, released, status=None) -> cp.Terrain:
    """Build what blocks feel on every node now.

    ``static_mu`` replaces the static friction, dry and wet, where given (the ground's of
    now, :func:`static_friction`); the mapped sources ``released`` have failed: no
    cohesion, every friction at the wet dynamic value. On the node statuses ``status``
    (default: the grid's).
    """
    o = options
    alpha = np.arctan(inputs.slope)
    voellmy = o.voellmy_mu if o.rheology == "voellmy" else None
    mu_s, mu_slow, mu_d, mu_dlow = cp.node_friction(
        inputs.tan_phi, inputs.slope, o.wet_friction_ratio, o.dynamic_friction_ratio, voellmy
    )
    if static_mu is not None:
        mu_s = mu_slow = static_mu
    cohesion = inputs.cohesion_pa * 1.0
    mu_s, mu_slow, mu_d = (np.where(released, mu_dlow, mu) for mu in (mu_s, mu_slow, mu_d))
    cohesion = np.where(released, 0.0, cohesion)
    return cp.Terrain(
        tuple(grid.shape),
        grid.dx,
        grid.dy,
        tuple(grid.xy_of_lower_left),
        mu_s,
        mu_slow,
        mu_d,
        mu_dlow,
        cohesion,
        cp.G * np.sin(alpha),
        inputs.down_x,
        inputs.down_y,
        cp.G * np.cos(alpha),
        cp.node_kinds(grid, status),
    )


def block_soil(inputs, base_m, water_m):
    """Return the :class:`~landlab_mdslide.patches.BlockSoil` new blocks inherit."""
    return pt.BlockSoil(base_m, inputs.density, water_m, inputs.slope)


def block_rules(options, md_dt_s) -> pt.BlockRules:
    """Return the :class:`~landlab_mdslide.patches.BlockRules` of the options."""
    o = options
    return pt.BlockRules(
        o.blocks_per_cell,
        o.youngs_modulus_pa,
        o.tensile_strength_pa,
        o.damping_per_s,
        o.v_threshold_m_per_s,
        o.wetting_depth_m,
        o.voellmy_xi_m_per_s2 if o.rheology == "voellmy" else math.inf,
        md_dt_s,
        o.contact_damping_ratio,
    )


class Screen:
    """The component's node inputs of now, its factor of safety and its terrain."""

    def _inputs_now(self) -> NodeInputs:
        """Return the :class:`~.inputs.NodeInputs` of now, made once per ground.

        Made again at each step (``_inputs`` is cleared: the fields may have changed) and
        when the ground under the active slides changed (``update_topography``): the same
        numbers as computing them at each use, bit for bit.
        """
        ground = ni.ground_elevation(self._grid, self._options, self._state.ledger)
        cached = self._inputs
        if cached is None or not same_bits(cached.ground_m, ground):
            self._inputs = ni.node_inputs(self._grid, self._options, ground)
        return self._inputs

    def _slope_field_and_gradient(self):
        ground = ni.ground_elevation(self._grid, self._options, self._state.ledger)
        return ni.slope_field_and_gradient(self._grid, ground)

    def _warn_if_slope_field_is_stale(self):
        warned = self._state.warned
        if {"stale slope", "radians slope"} <= warned:
            return
        last, now = self._slope_last, self._slope_field_and_gradient()
        self._slope_last = now
        alerts.warn_if_slope_field_is_stale(self._grid, last, now, warned)

    def _kinds(self, status=None) -> cp.NodeKinds:
        """Return the grid's shape and node kinds on ``status`` (default: the grid's)."""
        return cp.NodeKinds(tuple(self._grid.shape), cp.node_kinds(self._grid, status))

    def _fs(self, water_m, depth_m):
        """Return the factor of safety of soil ``depth_m`` holding ``water_m``."""
        pore = self._pore_water_m(depth_m, water_m)
        return factor_of_safety(self._inputs_now(), self._options, water_m, depth_m, pore)

    def _write_factor_of_safety(self):
        fs = self._fs(self._state.water_m, self._grid.at_node["soil__depth"])
        self._grid.at_node["landslide__factor_of_safety"][:] = fs

    def _terrain(self, status=None) -> cp.Terrain:
        """Build what blocks feel on every node now (on the node statuses ``status``)."""
        inputs, state = self._inputs_now(), self._state
        static_mu = None
        if self._options.hydrology == "topmodel":
            # the water state holds through the step: the ground's static friction is that
            # of now, wetting decay and pore pressure in it, for blocks wet or dry
            depth = self._grid.at_node["soil__depth"]
            pore = self._pore_water_m(depth, state.water_m)
            static_mu = static_friction(inputs, self._options, state.water_m, depth, pore)
        return terrain(self._grid, inputs, self._options, static_mu, state.released, status)

    def _soil(self):
        return block_soil(self._inputs_now(), self._state.ledger.base_m, self._state.water_m)

    def _rules(self):
        return block_rules(self._options, self._state.md_dt_s)


def same_bits(a, b):
    """Whether the float arrays ``a`` and ``b`` hold the same bits (NaNs included).

    Examples
    --------
    >>> import numpy as np
    >>> same_bits(np.array([np.nan, 0.0]), np.array([np.nan, 0.0]))
    True
    >>> same_bits(np.array([0.0]), np.array([-0.0]))
    False
    """
    a, b = np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))
