"""Patch keeping: where blocks are seeded, grown, merged, taken out and entrained.

:class:`PatchKeeping` is the part of :class:`~landlab_mdslide.MDShallowLandslider` that
keeps the active patches of its :class:`~landlab_mdslide.grid.state.SliderState`: it
seeds the nodes the screen finds unstable and the mapped sources, keeps the patches'
windows disjoint (merging), takes out the blocks that leave the grid or stand on closed
nodes, seeds the soil ahead of moving blocks (entrainment) and takes in what other
components did to ``soil__depth``. The patches themselves are :mod:`landlab_mdslide.patches`;
the soil's bookkeeping :mod:`landlab_mdslide.ledger`.
"""

from __future__ import annotations

import warnings

import numpy as np

from .. import coupling as cp
from .. import patches as pt
from ..md._callers import caller_stacklevel
from .fields import field_or_none


def removal_share(short_m, arrived_m, depth_m):
    """Return the share of the blocks' soil per node that a removal of ``short_m`` takes.

    ``arrived_m`` is the soil depth blocks carry onto each node; where the grid's soil is
    gone (``depth_m <= 0``) the whole of it, and a share within 1e-12 of 1 is 1.

    Examples
    --------
    >>> import numpy as np
    >>> removal_share(np.array([0.5, 0.0, 1.0]), np.array([2.0, 1.0, 1.0]), np.ones(3))
    array([0.25, 0.  , 1.  ])
    """
    share = np.zeros_like(arrived_m)
    taken = (arrived_m > 0) & (short_m > 0)
    np.divide(short_m, arrived_m, out=share, where=taken)
    share[taken & (np.asarray(depth_m) <= 0)] = 1.0
    share = np.minimum(share, 1.0)
    share[share > 1.0 - 1e-12] = 1.0  # nothing left to speak of: the whole block
    return share


class PatchKeeping:
    """The component's active patches: seeding, merging, taking out, entrainment."""

    # ------------------------------------------------------- external soil

    def _take_in_soil(self, depth, status=None):
        """Take in what other components did to ``soil__depth`` since the last write-back.

        The change goes to the ledger as an external change (not landslide erosion or
        deposition). Where a removal exceeds the soil the grid holds outside blocks, the rest
        comes out of the blocks standing on the node, all of them by the same fraction of
        their soil: the slide sets that part down there first (booked as a dissolved
        patch's: the slide's erosion at their origin, its deposition here) and the other
        component then takes it from the grid. Blocks left with no soil are taken out of
        their patch; the others are thinned (mass, drag and bond thickness with their soil),
        so ``soil__depth`` never goes negative.
        """
        ledger, patches = self._state.ledger, self._state.patches
        cell = self._grid.dx * self._grid.dy
        short = ledger.shortfall(depth)
        if patches and short.any():
            kinds = self._kinds(status)
            arrived = ledger.carried(patches, kinds, cell)[0]
            share = removal_share(short, arrived, depth)
            for patch in list(patches):
                under = patch.nodes_under(kinds)
                on = (under >= 0) & (kinds.kind[np.maximum(under, 0)] == cp.GROUND)
                taken = np.zeros(patch.model.n_blocks)
                taken[on] = share[under[on]]
                if taken.any():
                    self._thin_blocks(patch, taken, under)
        ledger.take_in(depth, cell)

    def _thin_blocks(self, patch, share, under):
        """Take the fraction ``share`` of each block's soil out of ``patch`` (set down first).

        Blocks whose whole soil is taken leave the patch (their motion recorded, as blocks
        that leave through an outlet); the others keep ``1 - share`` of their soil, mass,
        drag and bond thickness (their Voellmy drag, inverse to the thickness, grows).
        """
        cell = self._grid.dx * self._grid.dy
        taken = share > 0
        self._state.ledger.set_down(
            patch, taken, under[taken], patch.volume_m3[taken] * share[taken], cell
        )
        thin = taken & (share < 1.0)
        if thin.any():
            keep = 1.0 - share[thin]
            patch.volume_m3[thin] *= keep
            patch.model.thin_blocks(thin, keep)
        gone = share >= 1.0
        if gone.any():
            self._take_out(patch, gone)

    # ------------------------------------------------------------------ seed

    def _occupied(self, terrain):
        taken = np.zeros(self._grid.number_of_nodes, dtype=bool)
        for patch in self._state.patches:
            taken[patch.origin] = True
            under = patch.nodes_under(terrain)
            taken[under[under >= 0]] = True
        return taken

    def _seedable(self, terrain):
        grid = self._grid
        ok = np.zeros(grid.number_of_nodes, dtype=bool)
        ok[grid.core_nodes] = True
        ok &= terrain.kind == cp.GROUND
        deep = self._state.ledger.base_m >= self._options.min_soil_depth_m
        return ok & deep & ~self._occupied(terrain)

    def _seed_unstable(self, unstable):
        """Seed the nodes of ``unstable`` that can be, in connected groups grown by a halo."""
        terrain = self._terrain()
        seedable = self._seedable(terrain)
        if not (unstable & seedable).any():
            return
        labels, n = cp.label_patches(
            self._grid.shape, unstable & seedable, self._options.halo_cells
        )
        groups = [np.flatnonzero((labels == k) & seedable) for k in range(1, n + 1)]
        self._seed_groups([g for g in groups if g.size], terrain)

    def _release_sources(self):
        """Seed the mapped sources (``mass__wasting_id > 0``), one group per id."""
        ids = field_or_none(self._grid, "mass__wasting_id")
        if ids is None:
            return
        source = np.asarray(ids > 0)
        self._state.released = source.copy()
        terrain = self._terrain()
        seedable = self._seedable(terrain)
        groups = [np.flatnonzero((ids == k) & seedable) for k in np.unique(ids[source])]
        self._seed_groups([g for g in groups if g.size], terrain)

    def _seed_groups(self, groups, terrain):
        """Seed each group of nodes, as a new patch or into the patches it reaches.

        A group goes into the patch(es) whose window it reaches (merging those first), so
        that windows stay disjoint.
        """
        state, inputs = self._state, self._inputs_now()
        soil, rules = self._soil(), self._rules()
        displacement = self._grid.at_node["landslide__displacement"]
        cell = self._grid.dx * self._grid.dy
        for nodes in groups:
            window = pt.window_of(nodes, terrain.shape)
            hosts = [p for p in state.patches if pt.overlap(p.window, window)]
            if not hosts:
                patch = pt.new_patch(
                    terrain, soil, rules, nodes, state.time_s, inputs.dzdx, inputs.dzdy,
                    displacement,
                )  # fmt: skip
                state.patches.append(patch)
                state.n_patches_made += 1
                state.ledger.hand_to_blocks(nodes, cell)
                continue
            host = self._absorb_overlaps(hosts[0], terrain, pt.union(hosts[0].window, window))
            got = pt.add_nodes(host, terrain, soil, rules, nodes, displacement)
            state.ledger.hand_to_blocks(got, cell)

    def _absorb_overlaps(self, host, terrain, window):
        """Grow ``host`` onto ``window``, merging every patch whose window it then meets."""
        patches = self._state.patches
        while True:
            guests = [p for p in patches if p is not host and pt.overlap(p.window, window)]
            if not guests:
                break
            for guest in guests:
                window = pt.union(window, guest.window)
                pt.merge(host, guest, terrain)
                patches.remove(guest)
        pt.grow(host, terrain, window)
        return host

    def _grow_to_blocks(self, patch, terrain):
        under = patch.nodes_under(terrain)
        window = pt.union(patch.window, pt.window_of(under[under >= 0], terrain.shape))
        self._absorb_overlaps(patch, terrain, window)

    def _soak_patches(self):
        """Bring every active patch up to the ground and the soil water of now.

        Every active patch stands on the ground's friction of now, and its blocks that never
        moved hold their node's water now (the water table rose or fell).
        """
        if not self._state.patches:
            return
        terrain = self._terrain()
        for patch in self._state.patches:
            pt.grow(patch, terrain, patch.window)
            pt.soak(patch, self._state.water_m)

    # -------------------------------------------------------------- take out

    def _export_from(self, patch, terrain):
        """Book and take out the blocks of ``patch`` that reached an outlet.

        Blocks that reached an outlet have left the grid: taken out, they do not dam the
        blocks behind them.
        """
        under = patch.nodes_under(terrain)
        leaving = (under < 0) | (terrain.kind[np.maximum(under, 0)] == cp.OUTLET)
        if leaving.any():
            self._state.ledger.export(patch, leaving, self._grid.dx * self._grid.dy)
            self._take_out(patch, leaving)

    def _follow_status_change(self):
        """Stand the patches on the grid's new node statuses.

        A closed node holds no soil and a block never enters one, so blocks that stand on one
        stand there because its status changed under them: they are taken out, and their
        soil leaves the grid as through an outlet (booked as exported), with a warning.
        """
        self._state.status_last = np.array(self._grid.status_at_node)
        self._take_out_from_closed_nodes()
        terrain = self._terrain()
        for patch in self._state.patches:
            pt.grow(patch, terrain, patch.window)  # its walls and outlets as they are now

    def _take_out_from_closed_nodes(self):
        """Take out, and book as exported, the blocks on closed nodes (with a warning)."""
        grid = self._grid
        closed = np.asarray(grid.status_at_node) == grid.BC_NODE_IS_CLOSED
        n_blocks, volume_m3, first = 0, 0.0, None
        for patch in list(self._state.patches):
            under = patch.nodes_under(grid)
            leaving = (under >= 0) & closed[np.maximum(under, 0)]
            if leaving.any():
                n_blocks += int(leaving.sum())
                volume_m3 += float(patch.volume_m3[leaving].sum())
                first = int(under[leaving][0]) if first is None else first
                self._state.ledger.export(patch, leaving, grid.dx * grid.dy)
                self._take_out(patch, leaving)
        if n_blocks:
            warnings.warn(
                f"MDShallowLandslider: {n_blocks} blocks of active slides, carrying "
                f"{volume_m3:.4g} m3 of soil, stand on nodes closed since they got there "
                f"(e.g. node {first}): closed nodes hold no soil, so they are taken out and "
                "their soil is booked as exported (exported_volume), as if it had left "
                "through an outlet; close nodes where no slide stands to keep it on the grid",
                UserWarning,
                stacklevel=caller_stacklevel(),
            )

    def _take_out(self, patch, leaving):
        """Take the blocks ``leaving`` out of ``patch``, their motion recorded first.

        Their origins' displacement keeps counting them (``gone_origin``); a patch left with
        no block is removed. The caller books their soil.
        """
        self._record_motion(patch, leaving)
        X, Y = patch.map_positions()
        moved = np.hypot(X - patch.x0_map, Y - patch.y0_map)
        patch.gone_origin = np.concatenate([patch.gone_origin, patch.origin[leaving]])
        patch.gone_moved_m = np.concatenate([patch.gone_moved_m, moved[leaving]])
        pt.drop(patch, leaving)
        if patch.model.n_blocks == 0:
            self._state.patches.remove(patch)

    # ------------------------------------------------------------- entrain

    def _entrain(self, terrain):
        """Seed the soil one cell ahead of every moving block.

        The cell under a moving block holds that block: its soil is seeded once the block
        has moved on, if it is then ahead of another.
        """
        grid = self._grid
        ahead = [(p, self._nodes_ahead(p)) for p in self._state.patches if p.model.moving.any()]
        if not ahead:
            return
        seedable = self._seedable(terrain)
        soil, rules = self._soil(), self._rules()
        for patch, nodes in ahead:
            nodes = nodes[seedable[nodes]]
            if nodes.size and patch in self._state.patches:
                got = pt.add_nodes(
                    patch, terrain, soil, rules, nodes, grid.at_node["landslide__displacement"]
                )
                self._state.ledger.hand_to_blocks(got, grid.dx * grid.dy, entrained=True)
                seedable[got] = False

    def _nodes_ahead(self, patch):
        """Return the nodes one cell ahead of the moving blocks of ``patch``, in its window."""
        grid, model = self._grid, patch.model
        moving = model.moving
        X, Y = patch.map_positions()
        vX, vY = patch.frame.to_map(model.vx, model.vy)
        vX, vY = vX - patch.frame.origin_x, vY - patch.frame.origin_y
        speed = np.hypot(vX, vY)[moving]
        step = np.minimum(grid.dx, grid.dy) / np.maximum(speed, 1e-300)
        px, py = X[moving] + vX[moving] * step, Y[moving] + vY[moving] * step
        nodes = cp.node_at(grid.shape, grid.dx, grid.dy, grid.xy_of_lower_left, px, py)
        nodes = np.unique(nodes[nodes >= 0])
        return nodes[pt.interior(patch.window, nodes, grid.shape)]
