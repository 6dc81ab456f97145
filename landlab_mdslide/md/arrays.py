"""The block model's arrays, in named groups: what the kernels take and a saved state holds.

Plain data, JAX-MD style: NamedTuples of numpy arrays, read by name in the compiled kernels
(:mod:`._kernels`, where numba compiles them to the same code as bare arrays) and saved and
loaded field by field by :meth:`~landlab_mdslide.md.model.BlockModel.state` and
:meth:`~landlab_mdslide.md.model.BlockModel.from_state`. A new array is declared once, in its
group here, and follows the blocks through removal, addition, saving and loading.

Examples
--------
>>> import numpy as np
>>> kin = new_kinematics(np.array([0.0, 1.0]), np.zeros(2), np.zeros(2), np.array([0.0, 0.5]))
>>> kin.moving_flags.tolist(), kin.trigger_step.tolist()  # a block with a velocity moves
([0, 1], [-1, 0])
>>> kin.x0 is kin.x  # copies of their own
False
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Kinematics(NamedTuple):
    """Per-block arrays of the motion, one value per block each.

    The accelerations and pair forces are those of the current step: with the positions and
    velocities they are all the next step needs (velocity Verlet).
    """

    #: Downslope and cross-slope positions on the tangent plane (length).
    x: np.ndarray
    y: np.ndarray
    #: Velocities (length per time).
    vx: np.ndarray
    vy: np.ndarray
    #: uint8: 1 while the block moves, 0 while it sticks.
    moving_flags: np.ndarray
    #: int64: the step at which the block first moved (-1: never).
    trigger_step: np.ndarray
    #: Acceleration of every force but dynamic friction (length per time squared).
    ax: np.ndarray
    ay: np.ndarray
    #: Dynamic-friction deceleration, applied against the motion (length per time squared).
    afr: np.ndarray
    #: Sum of the pair forces on the block (force).
    fx: np.ndarray
    fy: np.ndarray
    #: Positions at construction (length): the displacement's origin.
    x0: np.ndarray
    y0: np.ndarray


#: The dtype of each :class:`Kinematics` field (float64 where not named).
KINEMATICS_DTYPES = {"moving_flags": np.dtype(np.uint8), "trigger_step": np.dtype(np.int64)}


def new_kinematics(x, y, vx, vy, moving_flags=None, trigger_step=None) -> Kinematics:
    """Return :class:`Kinematics` of blocks at ``(x, y)`` moving at ``(vx, vy)``, as copies.

    Blocks with a non-zero velocity move (unless ``moving_flags`` says) and moved first at step
    0 (unless ``trigger_step`` says); accelerations and pair forces start at 0.
    """
    x, y, vx, vy = (np.array(a, dtype=np.float64) for a in (x, y, vx, vy))
    if moving_flags is None:
        moving_flags = np.hypot(vx, vy) > 0
    moving_flags = np.array(moving_flags, dtype=np.uint8)
    if trigger_step is None:
        trigger_step = np.where(moving_flags, 0, -1)
    zeros = {name: np.zeros(x.size) for name in ("ax", "ay", "afr", "fx", "fy")}
    return Kinematics(
        x=x,
        y=y,
        vx=vx,
        vy=vy,
        moving_flags=moving_flags,
        trigger_step=np.array(trigger_step, dtype=np.int64),
        x0=x.copy(),
        y0=y.copy(),
        **zeros,
    )


def select_blocks(kin: Kinematics, keep) -> Kinematics:
    """Return the blocks of ``kin`` where ``keep`` (a mask or indices), as contiguous copies."""
    return Kinematics(*(np.ascontiguousarray(a[keep]) for a in kin))


def join_blocks(first: Kinematics, second: Kinematics) -> Kinematics:
    """Return the blocks of ``first`` followed by those of ``second``."""
    return Kinematics(*(np.concatenate(pair) for pair in zip(first, second, strict=True)))


class Bonds(NamedTuple):
    """Bonds with ``i < j``, sorted by ``(i, j)``, built by :func:`bond_tables`.

    A model holds two: its record of every bond made, and the kernels' set (the record less
    the bonds broken and listed as contacts). A lattice has a handful of rest lengths, like
    LAMMPS's bond types, so each bond holds an index into their table.
    """

    #: int32: the bond's lower and higher block.
    i: np.ndarray
    j: np.ndarray
    #: uint16 (int32 beyond 65,536 rest lengths): the bond's rest length is
    #: ``rest_table[rest_kind]``.
    rest_kind: np.ndarray
    #: uint8: ``BOND_INTACT`` (1); ``BOND_UNLISTED`` (2), broken since the neighbour list was
    #: built, a contact of the bond pass; ``BOND_BROKEN`` (0), broken before, a contact of the
    #: list (:mod:`._kernels`).
    alive: np.ndarray
    #: int32, n + 1: block ``i``'s bonds to higher blocks are ``out_ptr[i]:out_ptr[i + 1]``.
    out_ptr: np.ndarray
    #: int32: the ids of block ``i``'s bonds to lower blocks are
    #: ``in_id[in_ptr[i]:in_ptr[i + 1]]``.
    in_ptr: np.ndarray
    in_id: np.ndarray
    #: float64: the distinct rest lengths.
    rest_table: np.ndarray


class Ledger(NamedTuple):
    """The clock, the event counters and the Verlet neighbour list (int64 unless noted)."""

    #: ``[step, water_step_base, run_start]``: a block's water is its ``water_base`` plus
    #: ``(step - water_step_base)`` times its rate; records count from ``run_start``.
    clock: np.ndarray
    #: ``[n_moving, n_started, n_stopped, n_broken]`` (started and stopped since the last
    #: record).
    counters: np.ndarray
    #: ``[n_entries, rebuild_requested]`` of the neighbour list.
    nlist: np.ndarray
    #: float64 ``[bound]``: the sum, over the steps since the list was built, of a bound of
    #: the step's moves relative to a common shift (the smaller of the longest move and half
    #: the diagonal of the box of all moves): no block moved farther than that from the sum
    #: of the shifts since the build.
    drift: np.ndarray
    #: int32, n + 1, and int32 (grown when needed): block ``i``'s list entries, the other
    #: blocks within the list range that are not intact bonds (both directions), are
    #: ``nbr_j[nbr_ptr[i]:nbr_ptr[i + 1]]``.
    nbr_ptr: np.ndarray
    nbr_j: np.ndarray


#: The dtype of each :class:`Ledger` field.
LEDGER_DTYPES = {
    "clock": np.dtype(np.int64),
    "counters": np.dtype(np.int64),
    "nlist": np.dtype(np.int64),
    "drift": np.dtype(np.float64),
    "nbr_ptr": np.dtype(np.int32),
    "nbr_j": np.dtype(np.int32),
}


def ledger_shapes(n: int) -> dict:
    """Return the shape each :class:`Ledger` field has for ``n`` blocks (``None``: any)."""
    return {
        "clock": (3,),
        "counters": (4,),
        "nlist": (2,),
        "drift": (1,),
        "nbr_ptr": (n + 1,),
        "nbr_j": None,
    }


def new_ledger(n: int, n_moving: int) -> Ledger:
    """Return the :class:`Ledger` of ``n`` blocks at step 0, ``n_moving`` of them moving."""
    return Ledger(
        clock=np.zeros(3, dtype=np.int64),
        counters=np.array([n_moving, 0, 0, 0], dtype=np.int64),
        nlist=np.zeros(2, dtype=np.int64),
        drift=np.zeros(1),
        nbr_ptr=np.zeros(n + 1, np.int32),
        nbr_j=np.empty(n // 4 + 16, np.int32),
    )


def bond_tables(bi, bj, rest, alive, n: int) -> Bonds:
    """Return the :class:`Bonds` of bonds ``(i, j, rest, alive)`` among ``n`` blocks.

    The ends are ordered ``i < j`` and the bonds sorted by ``(i, j)``; ``alive`` holds the
    kernels' flags.

    Examples
    --------
    >>> b = bond_tables([1, 0], [0, 2], [1.0, 2.0], [1, 1], 3)
    >>> b.i.tolist(), b.j.tolist(), b.rest_table[b.rest_kind].tolist()
    ([0, 0], [1, 2], [1.0, 2.0])
    >>> b.out_ptr.tolist(), b.in_ptr.tolist(), b.in_id.tolist()
    ([0, 2, 2, 2], [0, 0, 1, 2], [0, 1])
    """
    bi, bj = np.asarray(bi, np.int64), np.asarray(bj, np.int64)
    lo, hi = np.minimum(bi, bj), np.maximum(bi, bj)
    order = np.lexsort((hi, lo))
    lo, hi = lo[order], hi[order]
    rest_table, rest_kind = np.unique(np.asarray(rest, np.float64)[order], return_inverse=True)
    kind_type = np.uint16 if rest_table.size <= 2**16 else np.int32
    blocks = np.arange(n + 1)
    by_upper = np.argsort(hi, kind="stable")
    return Bonds(
        i=lo.astype(np.int32),
        j=hi.astype(np.int32),
        rest_kind=rest_kind.reshape(-1).astype(kind_type),
        alive=np.ascontiguousarray(np.asarray(alive, np.uint8)[order]),
        out_ptr=np.searchsorted(lo, blocks).astype(np.int32),
        in_ptr=np.searchsorted(hi[by_upper], blocks).astype(np.int32),
        in_id=by_upper.astype(np.int32),
        rest_table=np.ascontiguousarray(rest_table),
    )


#: ``Bonds.alive`` flags: broken (a contact of the neighbour list's, when in range), intact,
#: and broken since the list was built (a contact of the bond pass's until the next build)
BOND_BROKEN, BOND_INTACT, BOND_UNLISTED = 0, 1, 2


class StepParams(NamedTuple):
    """The step and the pair law: the scalars every kernel reads, each with its own type.

    Saved in a state as the float64 ``fparams`` array (:func:`step_params_array`).
    """

    #: Time step (time).
    dt: float
    #: Lattice spacing, the rest length of contacts (length).
    spacing: float
    #: ``k`` and ``b`` of the 2-1 pair law (:func:`~landlab_mdslide.md.forces.pair_force`).
    stiffness: float
    exponent: float
    #: Interaction range (length; inclusive, with ``CUTOFF_TOLERANCE``).
    cutoff: float
    #: Speed below which an unloaded moving block sticks (length per time).
    v_threshold: float
    #: Tension above which a bond breaks (force; ``inf``: geometric rule only).
    break_force: float
    #: Blocks closer than this stop the run (length).
    min_distance: float
    #: Verlet-list skin (length).
    skin: float
    #: Whether unbonded pairs attract within the cutoff (else repel only, closer than spacing).
    contact_attraction: bool
    #: Damping ratio of the normal dashpot of bonds and pressed contacts (0: none).
    contact_damping: float
    #: Index of ``Parameters.bond_rule`` in ``BOND_RULES`` (0 ``rest``, 1 ``cutoff``).
    bond_rule: int


def step_params_array(p: StepParams) -> np.ndarray:
    """Return ``p`` as the float64 ``fparams`` array of a saved state (flags as 0.0 or 1.0)."""
    return np.array([float(v) for v in p], dtype=np.float64)


def step_params_from_array(values) -> StepParams:
    """Return the :class:`StepParams` of a saved ``fparams`` array.

    Examples
    --------
    >>> p = StepParams(0.01, 1.0, 4.0, 1.0, 1.5, 1e-3, np.inf, 0.1, 0.3, True, 0.0, 1)
    >>> step_params_from_array(step_params_array(p)) == p
    True
    """
    v = [float(a) for a in values]
    return StepParams(*v[:9], v[9] != 0.0, v[10], int(v[11]))


class Neighbours(NamedTuple):
    """The Verlet list: block ``i``'s entries are ``j[ptr[i]:ptr[i + 1]]`` (int32 both)."""

    ptr: np.ndarray
    j: np.ndarray


class XY(NamedTuple):
    """Two per-block arrays: the components of a position, a velocity or a force."""

    x: np.ndarray
    y: np.ndarray


class Scratch(NamedTuple):
    """Work arrays of the step, allocated by the model, not in the step loop."""

    #: The half-step velocities of the blocks (those the dashpots and viscous terms read).
    vhx: np.ndarray
    vhy: np.ndarray
    #: Each bond's force on its lower block, this step (one per bond of the kernels' set).
    fb_x: np.ndarray
    fb_y: np.ndarray


class System(NamedTuple):
    """What a step reads and moves: the blocks, their bonds, the ground and the parameters."""

    kin: Kinematics
    #: float64, ``(N_BLOCK_PROPS, n)``: the per-block properties (rows in :mod:`._kernels`).
    blocks: np.ndarray
    bonds: Bonds
    #: :class:`~landlab_mdslide.md.zones.Ground`.
    ground: tuple
    params: StepParams


class Recording(NamedTuple):
    """Where a run writes its records: one row every ``every`` steps since its start."""

    every: int
    #: ``(x, y, vx, vy, moving, scalars)``.
    rows: tuple
