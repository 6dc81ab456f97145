"""Running :class:`~landlab_mdslide.md.model.BlockModel`: runs, advances, the quiescent skip.

A mixin of the model's run operations over the kernels of :mod:`._kernels`: it hands them the
model's named groups of arrays (:class:`~.arrays.System`, :class:`~.arrays.Ledger`, the
preallocated :class:`~.arrays.Scratch`, the :class:`~.arrays.Recording`) and turns their
status codes into exceptions.
"""

from __future__ import annotations

import operator
import sys

import numba
import numpy as np
from tqdm.auto import tqdm

from . import _kernels as K
from ._checks import raise_on
from ._noalias import disjoint
from .arrays import Recording, Scratch, bond_tables
from .dataset import PAPER_UNITS, build_dataset

#: The kernels' bonds leave out those broken and listed as contacts once they are more than
#: this share of the set (see ``BlockModel._drop_listed_broken_bonds``).
DROP_BROKEN_FRACTION = 0.25
#: Models with at least this many blocks run the parallel build of the kernels when
#: ``threads > 1`` (the same bits for any count); smaller ones, or one thread, run the serial
#: build, which starts no thread pool (OpenMP's is not fork-safe once started).
PARALLEL_MIN_BLOCKS = 5_000


def _check_count(name, value, low):
    if isinstance(value, bool) or int(value) != value or value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


class Running:
    """The model's run operations (mixed into ``BlockModel``)."""

    def run(self, n_steps, record_every=1, progress=None):
        """Advance ``n_steps`` steps and return the record as an :class:`xarray.Dataset`.

        A second call continues where the first stopped. Records are taken every
        ``record_every`` steps (the first ``record_every`` steps after the start of the call).

        Parameters
        ----------
        n_steps : int
            Steps to run (>= 0).
        record_every : int
            Record interval in steps (>= 1).
        progress : bool, optional
            Show a tqdm bar; default: only on a terminal and for long runs.

        Returns
        -------
        xarray.Dataset
            dims ``time``, ``block``; see :func:`~landlab_mdslide.md.dataset.build_dataset`.

        Raises
        ------
        FloatingPointError
            Two blocks came closer than a tenth of the spacing, or the state became
            non-finite: the integration blew up (reduce ``dt`` or ``stiffness``).
        RuntimeError
            A block moved more than half the Verlet skin in one step.
        """
        n_steps = _check_count("n_steps", n_steps, 0)
        record_every = _check_count("record_every", record_every, 1)
        n_rec = n_steps // record_every
        start = self.step
        records = self._step(n_steps, record_every, n_rec, progress)
        steps = start + record_every * np.arange(1, n_rec + 1)
        return build_dataset(self, records, steps, units=PAPER_UNITS)

    def advance(self, n_steps, progress=None) -> int:
        """Advance ``n_steps`` steps like :meth:`run`, recording nothing (no Dataset).

        Returns the number of steps taken: ``n_steps``, or fewer when the surface is bounded
        and a moving block reached its edge (then :attr:`edge_reached` is set; hand the model
        a larger surface with :meth:`replace_surface` and call again).
        """
        n_steps = _check_count("n_steps", n_steps, 0)
        start = self.step
        self._step(n_steps, n_steps + 1, 0, progress)
        return self.step - start

    def quiet_steps(self, n_max) -> int:
        """Count the steps (at most ``n_max``) that pass before any block moves, all static.

        0 when a block is moving (or a neighbour-list rebuild is pending). The quiescent skip
        crosses them in one search, so ``advance(quiet_steps(n))`` is cheap.

        Examples
        --------
        >>> from landlab_mdslide.md import BlockModel, Parameters
        >>> model = BlockModel.lattice(20, 10, Parameters(), seed=0)
        >>> model.quiet_steps(10_000)  # the first block starts to move at the step after
        266
        """
        if self.moving_flags.any() or self._ledger.nlist[1]:
            return 0
        steps = (self.step, self.step + int(n_max))
        first = K.next_trigger_step(
            steps, self._ledger.clock, self._kin, self._blocks, self._ground()
        )
        return int(min(first - 1 - self.step, n_max))

    def _scratch(self):
        """Return the step's work arrays, allocated again only when the sizes changed."""
        n, n_bonds = self.n_blocks, self._bonds.i.size
        s = getattr(self, "_scratch_arrays", None)
        if s is None or s.vhx.size != n or s.fb_x.size != n_bonds:
            s = Scratch(np.zeros(n), np.zeros(n), np.empty(n_bonds), np.empty(n_bonds))
            self._scratch_arrays = s
        return s

    def _step(self, n_steps, record_every, n_rec, progress):
        n = self.n_blocks
        records = {
            "x": np.empty((n_rec, n)),
            "y": np.empty((n_rec, n)),
            "vx": np.empty((n_rec, n)),
            "vy": np.empty((n_rec, n)),
            "moving": np.empty((n_rec, n), dtype=np.uint8),
            "scalars": np.empty((n_rec, K.N_SCALARS)),
        }
        self._ledger.clock[2] = self.step
        end = self.step + n_steps
        if progress is None:
            progress = sys.stderr.isatty() and n_steps * n > 10**8
        chunk = n_steps if not progress else max(min(record_every, n_steps), n_steps // 100)
        rows = tuple(records[name] for name in ("x", "y", "vx", "vy", "moving", "scalars"))
        kernel = K.advance_serial
        threads = numba.get_num_threads()
        if self.threads > 1 and n >= PARALLEL_MIN_BLOCKS:
            kernel = K.advance_parallel
            numba.set_num_threads(self.threads)
        try:
            bar = tqdm(total=n_steps, disable=not progress, desc="block model", unit="step")
            with bar:
                self._run_chunks(kernel, Recording(record_every, rows), end, chunk, bar)
        finally:
            numba.set_num_threads(threads)
        return records

    def _run_chunks(self, kernel, recording, end, chunk, bar):
        self._drop_listed_broken_bonds()
        system, scratch = self._system(), self._scratch()
        self._check_disjoint()
        while self.step < end:
            target = min(end, self.step + chunk)
            before = self.step
            status, nbr_j = kernel(
                target, system, self._ledger, scratch, recording, self.quiescent_skip, self._info
            )
            self._ledger = self._ledger._replace(nbr_j=nbr_j)
            if status == K.AT_EDGE:
                self.edge_reached = True
                if recording.rows[0].shape[0]:
                    raise RuntimeError(
                        f"block {int(self._info[2])} reached the edge of the bounded "
                        f"surface at step {self.step}; run() needs a surface that covers "
                        "the whole run"
                    )
                bar.update(self.step - before)
                break
            raise_on(status, self._info, self.params)
            bar.update(self.step - before)

    def _check_disjoint(self):
        """Refuse to run on arrays that share memory: the kernels are compiled ``noalias``.

        Every array is a copy of its own, so only arrays swapped in from outside can break
        this (``model.x = model.y``). The arrays last found disjoint are kept, so a run on the
        same arrays (a burst after a burst) skips the check: an array's memory never moves.
        The records of a run, the step's scratch and the ground's wall map are allocations of
        the model's own, which overlap nothing.
        """
        arrays = (*self._kin, *self._bonds, *self._ledger, self._blocks, self._info)
        arrays += (self.surface.zones,)
        checked = getattr(self, "_disjoint_arrays", ())
        if len(checked) == len(arrays) and all(map(operator.is_, arrays, checked)):
            return
        if not disjoint(arrays):
            raise ValueError(
                "the block arrays share memory (were x, y, vx or vy given the same array?): "
                "each must be an array of its own"
            )
        self._disjoint_arrays = arrays

    def _drop_listed_broken_bonds(self):
        """Leave out of the kernels' bonds those broken and listed as contacts, when many.

        Such a bond (``BOND_BROKEN``) is a contact of the neighbour list for good and adds a
        zero force in the bond pass, so the pass gets the same sums, bit for bit, without
        it, and a failing slope's patch soon has most of its bonds broken. Done when more
        than :data:`DROP_BROKEN_FRACTION` of the set is such, so at most a few dozen times
        in a run; :meth:`bonds` and :meth:`state` still give every bond made. (A run that
        stops because two blocks came closer than ``min_distance`` may name another pair,
        and stop with other forces written, than it would with the bond kept: the contact
        pass finds such a pair where the bond pass found it before.)
        """
        alive = self._bonds.alive
        if not np.count_nonzero(alive == K.BOND_BROKEN) > DROP_BROKEN_FRACTION * alive.size:
            return
        record = self._bond_record()
        live = np.flatnonzero(record.alive != K.BOND_BROKEN)
        rest = record.rest_table[record.rest_kind[live]]
        i, j = record.i[live], record.j[live]
        self._bonds = bond_tables(i, j, rest, record.alive[live], self.n_blocks)
        self._live_bonds = live
