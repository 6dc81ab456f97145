"""The soil ledger of the component: where every cubic metre of soil is, exactly.

Soil is either in the grid (``base_m``, per node, vertical depth) or carried by a block of an
active patch, or exported (it left through an outlet). A seeded node hands all its soil to its
blocks; a dissolved patch hands its blocks' soil to the nodes they stand on.

What other components (or the user) did to ``soil__depth`` between two steps is an
*external change*, taken in at the start of the next step (:meth:`SoilLedger.take_in`) and
booked in :attr:`SoilLedger.external_change_m`, never as landslide erosion or deposition. The
soil ``soil__depth`` shows at a node is the node's column: the soil in the grid there plus the
soil of the blocks standing on it. A removal takes the grid's soil first; what it takes beyond
that comes out of the blocks standing on the node (the component thins them, or takes them
out when nothing is left), as if the slide had first set that part of them down there
(:meth:`SoilLedger.set_down`: booked as the slide's erosion at the blocks' origin and
deposition at the node, as a dissolved patch is) and the other component had then removed it
from the grid. So, at every node and at any time::

    soil__depth - soil__depth at the start
        = landslide__cumulative_deposition - landslide__cumulative_erosion
          + external_change_m (+ the change not yet taken in)

and over the grid ``sum(soil__depth) dx dy + exported = sum(soil__depth at the start) dx dy
+ external volume``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .coupling import GROUND


@dataclass
class SoilLedger:
    """Per-node soil bookkeeping (m) and the volumes (m3) that left or were entrained.

    Examples
    --------
    >>> import numpy as np
    >>> ledger = SoilLedger.start(np.ones(4))
    >>> ledger.hand_to_blocks([1, 2], cell_area_m2=100.0, entrained=True)
    >>> ledger.base_m.tolist(), ledger.entrained_m3
    ([1.0, 0.0, 0.0, 1.0], 200.0)
    >>> ledger.take_in(np.array([1.0, 1.0, 1.0, 1.5]))  # a diffuser added 0.5 m at node 3
    >>> ledger.base_m.tolist()  # nodes 1 and 2 still gave their soil to blocks
    [1.0, 0.0, 0.0, 1.5]
    >>> ledger.external_change_m.tolist()  # booked as an external change, not a slide's
    [0.0, 0.0, 0.0, 0.5]
    """

    base_m: np.ndarray  # soil in the grid, not carried by any block
    written_m: np.ndarray  # soil__depth as written by the last step
    dissolved_change_m: np.ndarray  # net change by patches already dissolved
    slide_change_m: np.ndarray  # net change by all slides so far (for the topography)
    exported_dissolved_m3: float = 0.0
    entrained_m3: float = 0.0
    #: removals that found no soil to take, neither in the grid nor in blocks on ``GROUND``
    #: (round-off, or a node's status changed under blocks): clamped at no soil, not booked
    unbooked_m3: float = 0.0
    #: net soil depth (m) other components or the user added (+) or removed (-) per node,
    #: taken in at the starts of the steps
    external_change_m: np.ndarray = field(default=None)

    def __post_init__(self):
        if self.external_change_m is None:
            self.external_change_m = np.zeros(np.shape(self.base_m))

    @classmethod
    def start(cls, depth_m):
        """Open a ledger on a grid whose soil is all in the grid, none in blocks.

        Parameters
        ----------
        depth_m : array_like of float
            ``soil__depth`` per node, m.

        Returns
        -------
        SoilLedger
            With ``base_m`` and ``written_m`` equal to ``depth_m`` and no changes booked.
        """
        depth = np.asarray(depth_m, dtype=float)
        n = depth.size
        return cls(depth.copy(), depth.copy(), np.zeros(n), np.zeros(n))

    def shortfall(self, depth_m):
        """Soil depth (m) per node that an external change took beyond the grid's soil.

        Where ``depth_m`` (``soil__depth`` now) is less than the soil the grid holds outside
        blocks, the rest of the removal must come out of the blocks standing on the node.
        """
        return np.maximum(-(self.base_m + (np.asarray(depth_m) - self.written_m)), 0.0)

    def set_down(self, patch, blocks, under, volume_m3, cell_area_m2):
        """Set down ``volume_m3`` of ``blocks`` of ``patch`` on the nodes ``under`` (the slide).

        As a dissolved patch does, for part of some blocks' soil: the node gets it in the
        grid, booked as the slide's deposition there and erosion at the blocks' origin. The
        caller takes that volume off the blocks (before an external removal takes it from
        the grid).
        """
        depth = np.asarray(volume_m3, dtype=float) / cell_area_m2
        np.add.at(self.base_m, under, depth)
        np.add.at(self.dissolved_change_m, under, depth)
        np.subtract.at(self.dissolved_change_m, patch.origin[blocks], depth)

    def take_in(self, depth_m, cell_area_m2=1.0):
        """Book soil changed by other components since the last write (diffusion, production).

        The change ``depth_m - written_m`` goes to the grid's soil and to
        :attr:`external_change_m`. A removal beyond the grid's soil must first have been
        set down from the blocks standing there (:meth:`shortfall`, :meth:`set_down`); what
        is still missing then (no block there to take it from) is clamped at no soil,
        counted in :attr:`unbooked_m3` and not booked.
        """
        depth = np.asarray(depth_m, dtype=float)
        change = depth - self.written_m
        self.base_m += change
        short = np.minimum(self.base_m, 0.0)
        if short.any():
            self.unbooked_m3 -= float(short.sum() * cell_area_m2)
            self.base_m -= short
            change = change - short
        self.external_change_m += change
        self.written_m = depth.copy()

    def pending_m3(self, depth_m, cell_area_m2):
        """Return the external change (m3) made since the last write, not yet taken in."""
        return float(np.sum(np.asarray(depth_m, dtype=float) - self.written_m) * cell_area_m2)

    def hand_to_blocks(self, nodes, cell_area_m2, entrained=False):
        """Seeded ``nodes`` give all their soil to their blocks."""
        nodes = np.asarray(nodes)
        if entrained:
            self.entrained_m3 += float(self.base_m[nodes].sum() * cell_area_m2)
        self.base_m[nodes] = 0.0

    def carried(self, patches, terrain, cell_area_m2):
        """Sum up what the blocks of active patches carry.

        Returns
        -------
        arrived : numpy.ndarray
            Soil depth (m) carried by blocks onto each node.
        left : numpy.ndarray
            Soil depth (m) taken by blocks from each origin node.
        exported : float
            Volume (m3) of the blocks standing on outlets (exported).
        """
        n = self.base_m.size
        arrived, left = np.zeros(n), np.zeros(n)
        exported = 0.0
        for patch in patches:
            under = patch.nodes_under(terrain)
            on = (under >= 0) & (terrain.kind[np.maximum(under, 0)] == GROUND)
            np.add.at(arrived, under[on], patch.volume_m3[on] / cell_area_m2)
            np.add.at(left, patch.origin, patch.volume_m3 / cell_area_m2)
            exported += float(patch.volume_m3[~on].sum())
        return arrived, left, exported

    def export(self, patch, leaving, cell_area_m2):
        """Blocks ``leaving`` a patch through an outlet: their soil has left the grid."""
        np.subtract.at(
            self.dissolved_change_m, patch.origin[leaving], patch.volume_m3[leaving] / cell_area_m2
        )
        self.exported_dissolved_m3 += float(patch.volume_m3[leaving].sum())

    def dissolve(self, patch, terrain, cell_area_m2):
        """Hand a patch at rest back to the grid: soil to the nodes under its blocks."""
        under = patch.nodes_under(terrain)
        on = (under >= 0) & (terrain.kind[np.maximum(under, 0)] == GROUND)
        depth = patch.volume_m3[on] / cell_area_m2
        np.add.at(self.base_m, under[on], depth)
        np.add.at(self.dissolved_change_m, under[on], depth)
        np.subtract.at(self.dissolved_change_m, patch.origin, patch.volume_m3 / cell_area_m2)
        self.exported_dissolved_m3 += float(patch.volume_m3[~on].sum())
