"""The soil ledger of the component: where every cubic metre of soil is, exactly.

Soil is either in the grid (``base_m``, per node, vertical depth) or carried by a block of an
active patch, or exported (it left through an outlet). A seeded node hands all its soil to its
blocks; a dissolved patch hands its blocks' soil to the nodes they stand on. What other
components did to ``soil__depth`` between two steps is taken in as it is.
"""

from __future__ import annotations

from dataclasses import dataclass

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
    """

    base_m: np.ndarray  # soil in the grid, not carried by any block
    written_m: np.ndarray  # soil__depth as written by the last step
    dissolved_change_m: np.ndarray  # net change by patches already dissolved
    slide_change_m: np.ndarray  # net change by all slides so far (for the topography)
    exported_dissolved_m3: float = 0.0
    entrained_m3: float = 0.0
    unbooked_m3: float = 0.0  # soil other components took from nodes whose soil was in blocks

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

    def take_in(self, depth_m, cell_area_m2=1.0):
        """Soil changed by other components since the last write (diffusion, production).

        Where blocks carry a node's soil, the grid holds none of it: another component
        cannot take it away. What it tried to remove there is not booked (the change is
        clamped at no soil) and is counted in :attr:`unbooked_m3`.
        """
        self.base_m += depth_m - self.written_m
        short = np.minimum(self.base_m, 0.0)
        if short.any():
            self.unbooked_m3 -= float(short.sum() * cell_area_m2)
            self.base_m -= short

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
