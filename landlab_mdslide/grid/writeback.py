"""Write-back: the blocks mapped back onto the grid's fields.

:func:`record_motion` writes the displacement, trigger time and failure of the nodes the
blocks came from; :class:`WriteBack`, the part of
:class:`~landlab_mdslide.MDShallowLandslider` that writes the soil the blocks carry into
``soil__depth`` (and ``topographic__elevation`` with ``update_topography``), the erosion and
deposition fields and the factor of safety.
"""

from __future__ import annotations

import numpy as np

from .fields import output_names


def record_motion(at_node, patch, blocks, failure_displacement_m):
    """Displacement, trigger time and failure of the origin nodes of ``blocks``.

    ``at_node`` is the grid's node fields; a node's displacement is the mean over all of its
    blocks, those that left through an outlet included (``patch.gone_origin``).
    """
    n = at_node["landslide__displacement"].size
    origin = patch.origin[blocks]
    X, Y = patch.map_positions()
    moved = np.hypot(X - patch.x0_map, Y - patch.y0_map)[blocks]
    gone = np.isin(patch.gone_origin, origin)
    count = np.bincount(np.concatenate([origin, patch.gone_origin[gone]]), minlength=n)
    mean_moved = np.bincount(
        np.concatenate([origin, patch.gone_origin[gone]]),
        weights=np.concatenate([moved, patch.gone_moved_m[gone]]),
        minlength=n,
    )
    nodes = np.flatnonzero(np.bincount(origin, minlength=n))
    disp = at_node["landslide__displacement"]
    first = np.full(n, np.nan)
    np.fmin.at(first, origin, patch.start_s + patch.model.trigger_time[blocks])
    disp[origin] = patch.displacement_before[blocks] + (mean_moved / np.maximum(count, 1))[origin]
    trig = at_node["landslide__trigger_time"]
    trig[nodes] = np.fmin(trig[nodes], first[nodes])
    at_node["landslide__failed"][nodes] |= disp[nodes] > failure_displacement_m


def write_step_change(at_node, step_change_m):
    """Write the erosion and deposition of a whole step, its sub-steps together.

    As BedrockLandslider's ``landslide__erosion`` and ``landslide__deposition``.
    """
    at_node["landslide__erosion"][:] = np.maximum(-step_change_m, 0.0)
    at_node["landslide__deposition"][:] = np.maximum(step_change_m, 0.0)


class WriteBack:
    """The component's write-back of the blocks onto the grid's fields."""

    def _record_motion(self, patch, blocks):
        """:func:`record_motion` of the blocks ``blocks`` of ``patch``."""
        record_motion(self._grid.at_node, patch, blocks, self._options.failure_displacement_m)

    def _write_back(self):
        """Write the soil the blocks carry, the slides' change since the start, and the FS."""
        grid, o, state = self._grid, self._options, self._state
        cell_area = grid.dx * grid.dy
        at, ledger = grid.at_node, state.ledger
        arrived, left, _ = ledger.carried(state.patches, self._kinds(), cell_area)
        for patch in state.patches:
            self._record_motion(patch, np.ones(patch.model.n_blocks, dtype=bool))
        new_depth = ledger.base_m + arrived
        slide_change = ledger.dissolved_change_m + arrived - left
        if o.update_topography:
            # in place on the array: the field's own ``+=`` sets its shape, which NumPy 2.5
            # deprecates (Landlab 2.11's FieldDataset.set_value)
            elevation = at["topographic__elevation"]
            elevation += slide_change - ledger.slide_change_m
        ledger.slide_change_m = slide_change
        at["soil__depth"][:] = new_depth
        ledger.written_m = new_depth.copy()
        # since the start (over the whole step: write_step_change)
        at["landslide__cumulative_erosion"][:] = np.maximum(-slide_change, 0.0)
        at["landslide__cumulative_deposition"][:] = np.maximum(slide_change, 0.0)
        self._write_factor_of_safety()


def written_fields(info, options):
    """Names of the grid fields a step writes (at node): the soil, the outputs of ``info``."""
    names = ["soil__depth", *output_names(info)]
    if options.update_topography:
        names.append("topographic__elevation")
    return names
