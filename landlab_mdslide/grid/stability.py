"""The block-model step of the patches: the bonds' stability bound and the automatic step.

The grid side's one copy of the velocity-Verlet bound ``2 / sqrt(2 max_i sum_j k_ij /
m_i)`` (:func:`md_dt_limit`), for the blocks :mod:`landlab_mdslide.patches` seeds on flat
ground; the block model's own is :meth:`BlockModel.stable_dt
<landlab_mdslide.md.BlockModel.stable_dt>`, on its actual bonds.
"""

from __future__ import annotations

import math

import numpy as np

from ..md.forces import stable_dt_bound


def flat_lattice_bond_sum(dx, dy, blocks_per_cell):
    """Return ``sum_j R / R_ij`` over the bonds of an interior block seeded on flat ground.

    Blocks sit ``dx / n`` by ``dy / n`` apart (``n = blocks_per_cell``) and bond to every
    block within ``sqrt(2) R``, ``R = min(dx, dy) / n`` (:func:`.patches.bond_range` on a
    level plane).

    Examples
    --------
    >>> round(flat_lattice_bond_sum(10.0, 10.0, 1), 6)  # 4 at R, 4 at sqrt(2) R
    6.828427
    >>> flat_lattice_bond_sum(10.0, 20.0, 2)  # only the 2 neighbours along x are in range
    2.0
    """
    sx, sy = dx / blocks_per_cell, dy / blocks_per_cell
    spacing = min(sx, sy)
    reach = math.sqrt(2.0) * spacing * (1.0 + 1e-9)
    i, j = np.meshgrid(np.arange(-2, 3), np.arange(-2, 3), indexing="ij")
    distance = np.hypot(i * sx, j * sy).ravel()
    bonded = (distance > 0) & (distance <= reach)
    return float(np.sum(spacing / distance[bonded]))


def md_dt_limit(dx, dy, options, lightest_density):
    """Return the largest block-model step the bonds of a patch on flat ground allow (s).

    The bound ``2 / sqrt(2 max_i sum_j k_ij / m_i)`` (:func:`.md.forces.stable_dt_bound`)
    with the blocks :mod:`.patches` seeds: bond stiffness ``k_ij = E R s_ij / R_ij``
    (stiffness ``E R``, exponent 1, ``s_ij`` the thinner soil thickness ``h cos(alpha)``) and
    mass ``m_i = rho_i h_i A``, ``A = dx dy / n^2``. The depth cancels: ``sum_j k_ij / m_i <=
    E cos(alpha) / (rho_i A) sum_j R / R_ij``, largest for the lightest soil on flat ground,
    where an interior block of a patch reaches it (on square cells no slope is stiffer, its
    bonds being longer along the plane). A step at or above it blows up on flat ground; a
    stiffer geometry (a ``topographic__slope`` field far from the surface's gradient, contacts
    made later) is caught by the block model when the patch is seeded, before the grid
    changes.

    Examples
    --------
    >>> from landlab_mdslide.grid.options import SliderOptions
    >>> round(md_dt_limit(10.0, 10.0, SliderOptions(), 1800.0), 4)
    0.1027
    """
    area = dx * dy / options.blocks_per_cell**2
    bonds = flat_lattice_bond_sum(dx, dy, options.blocks_per_cell)
    return stable_dt_bound(options.youngs_modulus_pa * bonds / (lightest_density * area))


def md_dt(dx, dy, options, lightest_density):
    """Return the block-model step: the given ``md_dt_s``, checked, or the automatic one.

    The automatic step ``min(0.05, 0.05 sqrt(rho_min A / E))`` is about a tenth of
    :func:`md_dt_limit` on square cells. A given step at or above that limit raises
    :class:`ValueError`.

    Examples
    --------
    >>> from landlab_mdslide.grid.options import SliderOptions
    >>> round(md_dt(10.0, 10.0, SliderOptions(), 1800.0), 6)
    0.009487
    """
    o = options
    if o.md_dt_s is not None:
        limit = md_dt_limit(dx, dy, o, lightest_density)
        if not o.md_dt_s < limit:
            raise ValueError(
                f"md_dt_s = {o.md_dt_s!r} is beyond the stability limit {limit:.4g} s of "
                f"the block bonds (youngs_modulus_pa = {o.youngs_modulus_pa!r}, lightest "
                f"soil density {lightest_density:.4g} kg/m3, "
                f"blocks_per_cell = {o.blocks_per_cell}, cells {dx:g} x "
                f"{dy:g} m): the block model would blow up; use "
                f"md_dt_s < {limit:.4g}, leave it unset (automatic), or a lower "
                "youngs_modulus_pa"
            )
        return o.md_dt_s
    area = dx * dy / o.blocks_per_cell**2
    return min(0.05, 0.05 * math.sqrt(lightest_density * area / o.youngs_modulus_pa))


def lightest_density(density, core_nodes, default):
    """Return the lowest soil density (kg/m3) of the core nodes, where blocks are seeded."""
    density = density[core_nodes]
    density = density[np.isfinite(density) & (density > 0)]
    return float(density.min()) if density.size else default
