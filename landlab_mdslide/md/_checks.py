"""Checks of the block model's input and state, and the errors a run stops with.

Used by :class:`~landlab_mdslide.md.model.BlockModel`: per-block arrays, thread counts, the
stability of a step, a loaded state's consistency, and the kernels' status codes turned into
exceptions that say what to change.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from . import _kernels as K
from .arrays import KINEMATICS_DTYPES, LEDGER_DTYPES, Kinematics, ledger_shapes
from .forces import stable_dt_bound

#: Blocks closer than this fraction of the spacing mean the integration blew up.
MIN_DISTANCE_FRACTION = 0.1
#: Length of the saved ``fparams`` array (:func:`~.arrays.step_params_array`).
N_FPARAMS = 12


def threads(value):
    """Return the validated thread count (default: numba's)."""
    if value is None:
        return numba.get_num_threads()
    if (
        isinstance(value, bool)
        or int(value) != value
        or not 1 <= value <= numba.config.NUMBA_NUM_THREADS
    ):
        raise ValueError(
            f"threads must be an integer in [1, {numba.config.NUMBA_NUM_THREADS}], got {value!r}"
        )
    return int(value)


def block_array(name, values, n=None, *, positive=False, min_=None, allow_inf=False):
    """Return a float64 copy of per-block ``values`` (a scalar is broadcast to ``n`` blocks)."""
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim == 0 and n is not None:
        arr = np.full(n, arr)
    arr = np.array(arr, dtype=np.float64)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise ValueError(f"{name} must have {n} values, got {arr.size}")
    bad = np.isnan(arr) if allow_inf else ~np.isfinite(arr)
    if positive:
        bad |= ~(arr > 0)
    if min_ is not None:
        bad |= arr < min_
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        rule = "> 0" if positive else (f">= {min_}" if min_ is not None else "finite")
        raise ValueError(f"{name}[{k}] = {arr[k]!r} is invalid: values must be {rule}")
    return arr


def dynamic_friction(values, n):
    """Rows ``mu_dyn_dry, mu_dyn_wet`` of the block properties (-1: the surface's)."""
    if values is None:
        return np.full((2, n), -1.0)
    dry, wet = (
        block_array(name, v, n, min_=0.0)
        for name, v in zip(("dynamic_friction dry", "dynamic_friction wet"), values, strict=True)
    )
    if np.any(wet > dry):
        raise ValueError("dynamic_friction: the wet coefficient must be <= the dry one")
    return np.stack([dry, wet])


def truncated_normal(rng, mean, sd, n):
    """Draw ``n`` values of a normal law, drawing the non-positive ones again."""
    values = rng.normal(mean, sd, n)
    while (bad := values <= 0).any():
        values[bad] = rng.normal(mean, sd, int(bad.sum()))
    return values


def bond_stable_dt(bonds, exponent, stiffness, kscale, mass):
    """Return :func:`~.forces.stable_dt_bound` of blocks of ``mass`` joined by ``bonds``.

    ``bonds`` is ``(i, j, rest)``; a bond's linear stiffness at rest is ``b k s_ij / R_ij``
    (``s_ij`` the smaller stiffness scale of its blocks).
    """
    bi, bj, rest = bonds
    n = mass.size
    k_lin = exponent * stiffness * np.minimum(kscale[bi], kscale[bj]) / rest
    total = np.bincount(bi, k_lin, n) + np.bincount(bj, k_lin, n)
    return stable_dt_bound(float(np.max(total / mass, initial=0.0)))


def check_stability(p, blocks, limit):
    """Refuse a step ``p.dt`` beyond the viscous term's limit or the bonds' ``limit``."""
    # the viscous term, explicit with the half-step velocity, multiplies it by
    # (1 - dt drag / m) per step: stable below 2
    drag, mass = blocks[K.DRAG], blocks[K.MASS]
    ratio = p.dt * drag / mass
    if ratio.size and not ratio.max() < 2.0:
        k = int(np.argmax(ratio))
        raise ValueError(
            f"drag = {float(drag[k])!r} on block {k} (mass {float(mass[k]):.3g}) is beyond the "
            f"stability limit of the explicit viscous step: dt drag / m = {float(ratio[k]):.3g} "
            f"must be < 2; use dt < {2.0 * float(mass[k] / drag[k]):.3g}"
        )
    if not p.dt < limit:
        raise ValueError(
            f"{type(p).__name__}.dt = {p.dt!r} is beyond the stability limit {limit:.3g} of "
            f"the bonds (stiffness = {p.stiffness!r}, exponent = {p.exponent!r}, lightest "
            f"block {float(mass.min()):.3g}): the integration would blow "
            f"up; use dt < {limit:.3g}, or a lower stiffness"
        )


def _overlap_advice(p):
    # the 2-1 law's energy to squeeze a pair from R to 0.1 R: k R (ln 0.1 + 10 - 1)
    barrier = p.stiffness * p.spacing * (math.log(MIN_DISTANCE_FRACTION) + 1.0 / 0.1 - 1.0)
    if p.stiffness == 0.0 or p.exponent < 0.5:
        return (
            f"the pair law barely repels (stiffness = {p.stiffness!r}, exponent = "
            f"{p.exponent!r}), so blocks run through each other; raise stiffness or exponent"
        )
    return (
        "the pair law could not hold them apart: the integration blew up (reduce dt), or "
        f"they met with more energy than its barrier of about {barrier:.3g} (raise "
        "stiffness)"
    )


def raise_on(status, info, p):
    """Turn a kernel's ``status`` (and its ``info``) into an exception; OK passes."""
    if status == K.OK:
        return
    step, i, j = (int(v) for v in info[1:])
    t = step * p.dt
    if status == K.TOO_CLOSE:
        raise FloatingPointError(
            f"blocks {i} and {j} came closer than {MIN_DISTANCE_FRACTION} x spacing at "
            f"step {step} (t = {t:g}): {_overlap_advice(p)}"
        )
    if status == K.NOT_FINITE:
        raise FloatingPointError(
            f"block {i} has a non-finite position or velocity at step {step} (t = {t:g});"
            " reduce dt or stiffness"
        )
    if status == K.TOO_SPREAD:
        raise FloatingPointError(
            f"the blocks spread over more than {K.MAX_SPREAD:.0e} cutoffs at step {step} "
            f"(t = {t:g}): the integration blew up; reduce dt or stiffness"
        )
    raise RuntimeError(f"block-model kernel returned unknown status {status}")


def _fail(what):
    raise ValueError(f"BlockModel state is invalid: {what}")


def _check_arrays(model, n):
    """Check the shapes, dtypes and finite values of a loaded state's arrays."""
    arrays = {**model._kin._asdict(), **model._ledger._asdict(), "blocks": model._blocks}
    shapes = {name: (n,) for name in Kinematics._fields}
    shapes.update(ledger_shapes(n), blocks=(K.N_BLOCK_PROPS, n))
    for name, shape in shapes.items():
        if shape is not None and arrays[name].shape != shape:
            _fail(f"{name} has shape {arrays[name].shape}, not {shape}")
    dtypes = {name: KINEMATICS_DTYPES.get(name, np.dtype(np.float64)) for name in shapes}
    dtypes.update(LEDGER_DTYPES, blocks=np.dtype(np.float64))
    for name, dtype in dtypes.items():
        if arrays[name].dtype != dtype:
            _fail(f"{name} has dtype {arrays[name].dtype}, not {dtype}")
    for name, a in model._kin._asdict().items():
        if a.dtype.kind == "f" and not np.isfinite(a).all():
            _fail(f"{name} holds non-finite values")
    b = model._blocks
    rows = {"mass": b[K.MASS] > 0, "water": b[K.WATER_BASE] >= 0}
    rows.update({"water_rate": b[K.WATER_RATE] >= 0, "water_ref": b[K.WATER_REF] > 0})
    rows.update({"area": b[K.AREA] >= 0, "drag": np.isfinite(b[K.DRAG]) & (b[K.DRAG] >= 0)})
    rows.update({"stiffness_scale": b[K.STIFFNESS_SCALE] > 0})
    rows.update({"turbulence": b[K.TURBULENCE] >= 0})
    for name, ok in rows.items():
        if not ok.all():
            _fail(f"{name} must be valid for every block (first bad: block "
                  f"{int(np.flatnonzero(~ok)[0])})")  # fmt: skip


def check_state(model):
    """Refuse a loaded state whose arrays do not fit together (damaged or foreign files).

    Checks every shape, index, flag and finite value the kernels rely on: they do not
    check bounds, so a bad index would read or write outside an array.
    """
    n = model.x.size
    _check_arrays(model, n)
    if not np.isin(model.moving_flags, (0, 1)).all():
        _fail("moving flags other than 0 and 1")
    if model._ledger.counters[0] != int(model.moving_flags.sum()) or model._ledger.clock[0] < 0:
        _fail("its counters do not match its blocks")
    bi, bj, rest, _ = model.bonds()
    flags = (K.BOND_BROKEN, K.BOND_INTACT, K.BOND_UNLISTED)
    if bi.size and not (
        (bi >= 0).all()
        and (bj < n).all()
        and (bi < bj).all()
        and np.isin(model._all_bonds.alive, flags).all()
    ):
        _fail(f"bond ends outside the {n} blocks, or bad bond flags")
    if not (np.isfinite(rest) & (rest > 0)).all():
        _fail("bond rest lengths must be finite and > 0")
    ledger = model._ledger
    ptr, nbr_j, count = ledger.nbr_ptr, ledger.nbr_j, int(ledger.nlist[0])
    if ptr[0] != 0 or (np.diff(ptr) < 0).any() or ptr[-1] != count or count > nbr_j.size:
        _fail("its neighbour list does not fit its blocks")
    if count and not ((nbr_j[:count] >= 0) & (nbr_j[:count] < n)).all():
        _fail(f"neighbour indices outside the {n} blocks")
