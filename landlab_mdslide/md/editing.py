"""Block editing of :class:`~landlab_mdslide.md.model.BlockModel`: add, remove, thin, move, wet.

A mixin of the model's public operations that change its set of blocks or their properties
from outside a run (entrainment, merging two models, blocks that leave the domain, soil taken
by another component, a water table that rose): each changes nothing when it raises.
"""

from __future__ import annotations

import functools

import numpy as np

from . import _kernels as K
from ._checks import block_array, dynamic_friction
from .arrays import bond_tables, join_blocks, new_kinematics, select_blocks
from .forces import voellmy_turbulence
from .parameters import CUTOFF_TOLERANCE


def all_or_nothing(method):
    """Make a method that changes the model's arrays change nothing when it raises."""

    @functools.wraps(method)
    def call(self, *args, **kwargs):
        groups = (self._kin, self._bonds, self._all_bonds, self._ledger)
        others = (self._blocks, self._live_bonds)
        saved = [[a.copy() for a in group] for group in groups] + [[self._blocks.copy()]]
        try:
            return method(self, *args, **kwargs)
        except BaseException:
            for group, copies in zip((*groups, others[:1]), saved, strict=True):
                for a, copy in zip(group, copies, strict=True):
                    a[...] = copy
            self._kin, self._bonds, self._all_bonds, self._ledger = groups
            self._blocks, self._live_bonds = others
            raise

    return call


def close_pairs(x, y, r_max):
    """Pairs ``(i < j)`` closer than ``r_max``, sorted by ``(i, j)``."""
    n = x.size
    no_bonds = bond_tables(np.empty(0), np.empty(0), np.empty(0), np.empty(0), n)
    ptr = np.zeros(n + 1, np.int32)
    nbr_j, count, ok = K.build_neighbours(
        x, y, r_max, no_bonds, ptr, np.empty(8 * n + 16, np.int32)
    )
    if not ok:
        raise ValueError(f"the blocks spread over more than {K.MAX_SPREAD:.0e} bond ranges")
    bi = np.repeat(np.arange(n), np.diff(ptr))
    bj = nbr_j[:count].astype(np.int64)
    upper = bj > bi
    bi, bj = bi[upper], bj[upper]
    order = np.lexsort((bj, bi))
    return bi[order], bj[order]


def block_props(n, params, values):
    """Return the ``(N_BLOCK_PROPS, n)`` properties of ``n`` new blocks, checked.

    ``values`` maps the constructor's per-block argument names (``mass``, ``water``,
    ``water_rate``, ``water_ref``, ``area``, ``drag``, ``stiffness_scale``, ``turbulence``,
    ``dynamic_friction``) to their values; ``drag`` None is ``params.viscosity``.
    """
    v = values
    props = np.empty((K.N_BLOCK_PROPS, n))
    props[K.MASS] = block_array("mass", v["mass"], n, positive=True)
    props[K.WATER_BASE] = block_array("water", v["water"], n, min_=0.0)
    props[K.WATER_RATE] = block_array("water_rate", v["water_rate"], n, min_=0.0)
    props[K.WATER_REF] = block_array("water_ref", v["water_ref"], n, positive=True, allow_inf=True)
    props[K.AREA] = block_array("area", v["area"], n, min_=0.0)
    drag = params.viscosity if v["drag"] is None else v["drag"]
    props[K.DRAG] = block_array("drag", drag, n, min_=0.0)
    props[K.STIFFNESS_SCALE] = block_array(
        "stiffness_scale", v["stiffness_scale"], n, positive=True
    )
    props[K.TURBULENCE] = block_array("turbulence", v["turbulence"], n, min_=0.0)
    props[[K.MU_DYN_DRY, K.MU_DYN_WET]] = dynamic_friction(v["dynamic_friction"], n)
    return props


def _new_bonds(x, y, bonds, r_bond):
    """Bonds ``(i, j, rest)`` among new blocks: given, or the pairs closer than ``r_bond``."""
    if bonds is None:
        bi, bj = close_pairs(x, y, r_bond * (1.0 + CUTOFF_TOLERANCE))
        return bi, bj, np.hypot(x[bi] - x[bj], y[bi] - y[bj])
    bi, bj, rest = (np.asarray(a) for a in bonds)
    bi, bj = np.minimum(bi, bj).astype(np.int64), np.maximum(bi, bj).astype(np.int64)
    return bi, bj, np.asarray(rest, dtype=np.float64)


class BlockEditing:
    """The model's operations on its blocks between runs (mixed into ``BlockModel``)."""

    def block_properties(self) -> dict:
        """Return the blocks' own properties, copies keyed as :meth:`add_blocks` takes them.

        ``mass``, ``water_ref``, ``area``, ``drag``, ``stiffness_scale``, ``turbulence`` and
        ``dynamic_friction`` (the pair ``(dry, wet)``; -1 where a block takes the surface's):
        with the positions, velocities and :attr:`water` they carry a block into another
        model (``other.add_blocks(x, y, water=model.water, **model.block_properties())``).

        Examples
        --------
        >>> from landlab_mdslide.md import BlockModel, Parameters
        >>> props = BlockModel.lattice(2, 1, Parameters(mass_sd=0.0)).block_properties()
        >>> props["mass"].tolist(), props["area"].tolist()
        ([1.0, 1.0], [1.0, 1.0])
        """
        b = self._blocks
        rows = ("mass", "water_ref", "area", "drag", "stiffness_scale", "turbulence")
        props = {name: b[K.BLOCK_PROPS.index(name)].copy() for name in rows}
        props["dynamic_friction"] = (b[K.MU_DYN_DRY].copy(), b[K.MU_DYN_WET].copy())
        return props

    def set_water_rate(self, water_rate) -> None:
        """Absorb ``water_rate`` (mass per step, per block or one value) from now on."""
        rate = block_array("water_rate", water_rate, self.n_blocks, min_=0.0)
        self._blocks[K.WATER_BASE] = self.water
        self._ledger.clock[1] = self._ledger.clock[0]
        self._blocks[K.WATER_RATE] = rate

    def set_water(self, water, which=None) -> None:
        """Give the blocks flagged in ``which`` (default all) the absorbed ``water`` now.

        ``water`` (mass, >= 0) is one value or one per flagged block; the other blocks keep
        theirs, and every block keeps its water rate.

        Examples
        --------
        >>> from landlab_mdslide.md import BlockModel, Parameters
        >>> model = BlockModel.lattice(2, 1, Parameters(water_per_step=0.0))
        >>> model.set_water([0.5], which=[False, True])
        >>> model.water.tolist()
        [0.0, 0.5]
        """
        which = np.ones(self.n_blocks, bool) if which is None else np.asarray(which, bool)
        if which.shape != (self.n_blocks,):
            raise ValueError(f"which must have {self.n_blocks} flags, got {which.shape}")
        n = int(which.sum())
        values = np.broadcast_to(np.asarray(water, dtype=np.float64), (n,))
        if n:
            values = block_array("water", values, n, min_=0.0)
        self.set_water_rate(self._blocks[K.WATER_RATE])  # water bases at the current step
        self._blocks[K.WATER_BASE, which] = values

    @all_or_nothing
    def add_blocks(self, x, y, mass, *, vx=None, vy=None, moving=None, trigger_time=None,
                   water=None, water_rate=0.0, water_ref=np.inf, area=1.0, drag=None,
                   stiffness_scale=1.0, turbulence=0.0, dynamic_friction=None, bonds=None,
                   bond_range=None):  # fmt: skip
        """Append blocks to the model now (entrainment; merging two models' blocks).

        The new blocks bond among themselves: pairs closer than ``bond_range`` (default the
        cutoff) at their current distance, unless ``bonds = (i, j, rest)`` (indices among the
        new blocks) is given. They meet the old blocks through contacts only. Per-block
        arguments are as in the constructor; ``moving`` and ``trigger_time`` (model time, NaN:
        never) carry a merged model's state. Pair forces are recomputed at the next step.

        Examples
        --------
        >>> from landlab_mdslide.md import BlockModel, Parameters
        >>> model = BlockModel.lattice(3, 2, Parameters())
        >>> model.add_blocks([5.0, 5.0], [0.0, 1.0], [1.0, 1.0])
        >>> model.n_blocks, model.n_bonds  # 11 bonds of the lattice + 1 between the new two
        (8, 12)
        """
        n_old = self.n_blocks
        x = block_array("x", x)
        k = x.size
        y = block_array("y", y, k)
        self.set_water_rate(self._blocks[K.WATER_RATE])  # water bases at the current step
        values = {"mass": mass, "water": 0.0 if water is None else water}
        values.update(water_rate=water_rate, water_ref=water_ref, area=area, drag=drag)
        values.update(stiffness_scale=stiffness_scale, turbulence=turbulence)
        props = block_props(k, self.params, {**values, "dynamic_friction": dynamic_friction})
        vx = block_array("vx", 0.0 if vx is None else vx, k)
        vy = block_array("vy", 0.0 if vy is None else vy, k)
        flags = np.hypot(vx, vy) > 0 if moving is None else np.asarray(moving, bool)
        trig = np.full(k, np.nan) if trigger_time is None else np.asarray(trigger_time, float)
        trig_step = np.where(
            np.isfinite(trig), np.rint(np.nan_to_num(trig) / self.params.dt), -1
        ).astype(np.int64)
        r_bond = self.params.cutoff if bond_range is None else float(bond_range)
        bi, bj, rest = _new_bonds(x, y, bonds, r_bond)
        old_i, old_j, old_rest, old_alive = self.bonds()
        self._set_bonds(
            bond_tables(
                np.concatenate([old_i, bi + n_old]),
                np.concatenate([old_j, bj + n_old]),
                np.concatenate([old_rest, rest]),
                np.concatenate([old_alive, np.ones(bi.size, np.uint8)]),
                n_old + k,
            )
        )
        self._kin = join_blocks(self._kin, new_kinematics(x, y, vx, vy, flags, trig_step))
        self._blocks = np.ascontiguousarray(np.concatenate([self._blocks, props], axis=1))
        self._resize_ledger()  # the list rebuilt for the new blocks
        self._check_stability()
        self._prime()

    @all_or_nothing
    def remove_blocks(self, remove) -> None:
        """Take the blocks flagged in ``remove`` out of the model (they left its domain).

        Their bonds go with them; the other blocks keep their state, and pair forces are
        recomputed at the next step.

        Examples
        --------
        >>> from landlab_mdslide.md import BlockModel, Parameters
        >>> model = BlockModel.lattice(3, 2, Parameters())
        >>> model.remove_blocks([False, False, False, False, True, True])
        >>> model.n_blocks, model.n_bonds  # the 2 x 2 lattice left: 4 axial + 2 diagonal
        (4, 6)
        """
        remove = np.asarray(remove, dtype=bool)
        if remove.shape != (self.n_blocks,):
            raise ValueError(f"remove must have {self.n_blocks} flags, got {remove.shape}")
        if not remove.any():
            return
        keep = ~remove
        new_index = np.cumsum(keep) - 1
        bi, bj, rest, alive = self.bonds()
        kept = keep[bi] & keep[bj]
        self._set_bonds(
            bond_tables(
                new_index[bi[kept]], new_index[bj[kept]], rest[kept], alive[kept], int(keep.sum())
            )
        )
        self._kin = select_blocks(self._kin, keep)
        self._blocks = np.ascontiguousarray(self._blocks[:, keep])
        self._resize_ledger()

    @all_or_nothing
    def set_positions(self, x, y) -> None:
        """Move the blocks to ``(x, y)`` now and recompute the pair forces there.

        Velocities and water are kept; a bond stretched past its limit breaks now (and counts
        in :attr:`n_broken`). The public way to pose a configuration (tests, initial
        conditions).

        Examples
        --------
        >>> from landlab_mdslide.md import BlockModel, Parameters
        >>> model = BlockModel([0.0, 1.0], [0.0, 0.0], [1.0, 1.0], Parameters())
        >>> model.set_positions([0.0, 1.2], [0.0, 0.0])  # the bond stretched: attraction
        >>> fx, _ = model.pair_force_vectors
        >>> bool(fx[0] > 0.0 > fx[1])
        True
        """
        x = block_array("x", x, self.n_blocks)
        y = block_array("y", y, self.n_blocks)
        self.x[:] = x
        self.y[:] = y
        self._rebuild_pairs()
        self._prime()

    @all_or_nothing
    def thin_blocks(self, which, keep) -> None:
        """Keep the share ``keep`` of the soil of the blocks flagged in ``which``.

        ``keep`` lies in (0, 1]: one value, or one per flagged block. A block's dry mass,
        viscous drag and stiffness scale are proportional to its soil thickness and its
        Voellmy coefficient ``g / (xi h)`` inversely so
        (:func:`~landlab_mdslide.md.forces.voellmy_turbulence`): they are scaled by ``keep``
        (and ``1 / keep``); its water and area stay. Pair forces are recomputed at the
        positions now (another component took soil from under the blocks).

        Examples
        --------
        >>> from landlab_mdslide.md import BlockModel, Parameters
        >>> model = BlockModel.lattice(2, 1, Parameters(mass_sd=0.0))
        >>> model.thin_blocks([True, False], 0.5)
        >>> model.mass.tolist()
        [0.5, 1.0]
        """
        which = np.asarray(which, dtype=bool)
        if which.shape != (self.n_blocks,):
            raise ValueError(f"which must have {self.n_blocks} flags, got {which.shape}")
        keep = np.broadcast_to(np.asarray(keep, dtype=np.float64), (int(which.sum()),))
        bad = ~((keep > 0) & (keep <= 1))
        if bad.any():
            raise ValueError(f"keep must lie in (0, 1], got {float(keep[bad][0])!r}")
        b = self._blocks
        for row in (K.MASS, K.DRAG, K.STIFFNESS_SCALE):
            b[row, which] *= keep
        b[K.TURBULENCE, which] = voellmy_turbulence(b[K.TURBULENCE, which], np.array(keep))
        self._rebuild_pairs()
        self._prime()
