"""The Verlet neighbour list of the blocks: binned into cells, sorted, scanned. O(N log N).

Per block, the other blocks closer than a range that are not intact bonds, in a fixed order
(both directions: each pair is in either block's list). The kernels (:mod:`._kernels`) rebuild
it after a drift whenever some block may have moved half the skin relative to a common shift
since the last build. The functions without a decorator are compiled by
:func:`landlab_mdslide.md._kernels._build`, serial and parallel (``prange``); use
:data:`landlab_mdslide.md._kernels.build_neighbours` from Python.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from ._noalias import NoAliasCompiler
from .arrays import BOND_BROKEN, BOND_INTACT, BOND_UNLISTED

#: Positions spread over more than this many list ranges mean the integration blew up.
MAX_SPREAD = 1e9
#: Entries per block of the neighbour list's one-scan build (a block with more is listed by a
#: second scan): 16 take 64 bytes per block for the build's duration.
LIST_ROW = 16


def _cell_keys(x, y, r_max):
    """Cell of side ``r_max`` of each block, as a sortable key, and the key's row stride.

    Returns ``(keys, ncy)``, or ``(keys, -1)`` when the blocks spread over more than
    :data:`MAX_SPREAD` cells in a direction (the integration blew up).
    """
    n = x.size
    xmin, xmax, ymin, ymax = x.min(), x.max(), y.min(), y.max()
    keys = np.empty(n, dtype=np.int64)
    if not ((xmax - xmin) / r_max < MAX_SPREAD and (ymax - ymin) / r_max < MAX_SPREAD):
        return keys, -1
    ncy = int((ymax - ymin) / r_max) + 3
    for i in prange(n):
        keys[i] = (int((x[i] - xmin) / r_max) + 1) * ncy + int((y[i] - ymin) / r_max) + 1
    return keys, ncy


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _column_starts(skeys, ncy):
    """Return where each sorted block's 3 x 3 neighbourhood starts, column by column.

    ``starts[c + 1, a]`` is the first sorted block in column ``c`` (-1, 0, +1) of the
    neighbourhood of sorted block ``a``. One merge-like sweep per column: the keys are
    sorted, so the starts only move forward.
    """
    n = skeys.size
    starts = np.empty((3, n), dtype=np.int32)
    for c in range(3):
        offset = (c - 1) * ncy - 1
        b = 0
        for a in range(n):
            target = skeys[a] + offset
            while b < n and skeys[b] < target:
                b += 1
            starts[c, a] = b
    return starts


class Cells(NamedTuple):
    """The blocks binned into square cells of side ``r_max``, sorted by cell (stable)."""

    r_max: float
    #: The key's row stride (:func:`_cell_keys`).
    ncy: int
    #: The blocks in the order of their cell, and their sorted keys.
    order: np.ndarray
    skeys: np.ndarray
    #: :func:`_column_starts` of the sorted keys.
    starts: np.ndarray


def _neighbour_counts(x, y, cells, bonds, nbr_ptr, nbr_j, fill):
    """One pass over the blocks: count each one's list, and write it when ``fill`` is set.

    Block ``order[a]`` of ``cells`` scans the sorted blocks from ``starts[c, a]`` while their
    key is in its 3 x 3 neighbourhood, column by column, so its list comes in a fixed order.
    ``nbr_j``
    is the list itself (``fill`` 1: ``nbr_ptr`` holds the starts already) or a scratch of
    :data:`LIST_ROW` entries per block (``fill`` 2: ``nbr_j[i * LIST_ROW:]``, the first
    ``LIST_ROW`` entries of block ``i``, while the counts go to ``nbr_ptr[i + 1]``).
    """
    n = x.size
    r_max, ncy, order, skeys, starts = cells
    r2max = r_max * r_max
    bond_i, bond_j, bond_alive = bonds.i, bonds.j, bonds.alive
    out_ptr, in_ptr, in_id = bonds.out_ptr, bonds.in_ptr, bonds.in_id
    for a in prange(n):
        i = order[a]
        xi, yi = x[i], y[i]
        count = 0
        start = nbr_ptr[i] if fill == 1 else i * LIST_ROW
        for c in range(3):
            last = skeys[a] + (c - 1) * ncy + 1
            b = starts[c, a]
            while b < n and skeys[b] <= last:
                j = order[b]
                b += 1
                dx = xi - x[j]
                dy = yi - y[j]
                if j == i or dx * dx + dy * dy > r2max:
                    continue
                bonded = (
                    False  # an intact bond? (written out: see _kernels._forces_and_update_chunk)
                )
                if j > i:
                    for m in range(out_ptr[i], out_ptr[i + 1]):
                        if bond_j[m] == j:
                            bonded = bond_alive[m] == BOND_INTACT
                            break
                else:
                    for s in range(in_ptr[i], in_ptr[i + 1]):
                        if bond_i[in_id[s]] == j:
                            bonded = bond_alive[in_id[s]] == BOND_INTACT
                            break
                if bonded:
                    continue
                if fill == 1 or (fill == 2 and count < LIST_ROW):
                    nbr_j[start + count] = j
                count += 1
        if fill != 1:
            nbr_ptr[i + 1] = count


def _build_neighbours(x, y, r_max, bonds, nbr_ptr, nbr_j):
    """Per block, the other blocks closer than ``r_max`` that are not intact bonds: O(N log N).

    Blocks are binned into square cells of side ``r_max`` and sorted by cell (stable); each
    block scans its own and its 8 neighbour cells, found by :func:`_column_starts` in the
    sorted keys. Fills ``nbr_ptr`` and returns ``(nbr_j, count, ok)``: ``nbr_j`` is a new,
    larger array when the list did not fit; ``ok`` is False (and nothing is written) when
    the blocks spread over more than :data:`MAX_SPREAD` cells (the integration blew up).
    """
    n = x.size
    nbr_ptr[0] = 0
    if n < 2:
        nbr_ptr[:] = 0
        return nbr_j, 0, True
    keys, ncy = _cell_keys(x, y, r_max)
    if ncy < 0:
        return nbr_j, 0, False
    order = np.argsort(keys, kind="mergesort")
    skeys = keys[order]
    cells = Cells(r_max, ncy, order, skeys, _column_starts(skeys, ncy))
    # one scan into rows of LIST_ROW entries, packed after; a second scan only if a row spills
    rows = np.empty(n * LIST_ROW, dtype=np.int32)
    _neighbour_counts(x, y, cells, bonds, nbr_ptr, rows, 2)
    spilled = False
    for i in range(n):
        spilled = spilled or nbr_ptr[i + 1] > LIST_ROW
        nbr_ptr[i + 1] += nbr_ptr[i]
    count = nbr_ptr[n]
    if count > nbr_j.size:
        nbr_j = np.empty(int(1.5 * count) + 16, dtype=np.int32)
    if spilled:
        _neighbour_counts(x, y, cells, bonds, nbr_ptr, nbr_j, 1)
    else:
        for i in range(n):
            for s in range(nbr_ptr[i + 1] - nbr_ptr[i]):
                nbr_j[nbr_ptr[i] + s] = rows[i * LIST_ROW + s]
    bond_alive = bonds.alive
    for m in range(bond_alive.size):  # the list now holds the pairs broken since the last
        if bond_alive[m] == BOND_UNLISTED:
            bond_alive[m] = BOND_BROKEN
    return nbr_j, count, True
