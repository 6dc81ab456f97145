"""Compiled loops of the block model. Named groups of arrays in, arrays mutated in place.

Nothing here validates: :class:`~landlab_mdslide.md.model.BlockModel` owns the arrays, checks
its inputs and turns the status codes returned here into exceptions. One step is velocity
Verlet with stick/slip, in three passes over the blocks (:func:`advance`):

1. **kick and drift** (:func:`_kick_drift`): ``v' = v + dt/2 a`` with friction that never
   reverses a velocity, then ``x += dt v'`` (in sub-moves that never skip a wall zone);
2. **neighbours** (:mod:`.neighbours`): the Verlet list is rebuilt *after* the drift
   whenever some block may have moved half the skin, relative to a common shift, since the
   last build, so a block may move any distance in a step, and a slab that slides as one
   keeps its list; a bond that breaks stays with the bond pass as a contact until the next
   build, so breaking needs no rebuild;
3. **forces and stick/slip** (:func:`_forces_and_update`): each block gathers its own pair
   forces (its bonds, then its contacts, in a fixed order), then the threshold test of paper
   eq. "condition" and the second half kick.

The laws come from :mod:`.forces` (pair law, dashpot, wet friction, Voellmy, the skip's
bounds), each called, never written out here. The loops are compiled ``noalias``
(:mod:`._noalias`), so those that read through index arrays vectorise (the bond pass:
gathers). Each pass writes only its own block's entries, so the passes run in parallel
(``prange``) with the same bits for any thread count: :func:`advance_parallel` is
:func:`advance` compiled with ``parallel=True``, and the serial one is used for small models.

The arguments come in named groups (:mod:`.arrays`): a :class:`~.arrays.System` (the
:class:`~.arrays.Kinematics`, the per-block properties, the :class:`~.arrays.Bonds`, the
:class:`~.zones.Ground` and the :class:`~.arrays.StepParams`), the
:class:`~.arrays.Ledger` (clock, counters, neighbour list), the :class:`~.arrays.Scratch`
of the step and the :class:`~.arrays.Recording`; ``span`` is a range ``(lo, hi)`` of blocks
or bonds. The per-block properties:

``blocks``    float64, shape (10, n): per block ``mass`` (dry), ``water_base`` (water at step
              ``water_step_base``), ``water_rate`` (per step), ``water_ref`` (wetting scale),
              ``area`` (multiplies the surface's cohesion), ``drag`` (viscous coefficient),
              ``stiffness_scale`` (a pair's stiffness and break force are scaled by the
              smaller of its two blocks') and ``turbulence`` (Voellmy's ``g / (xi h)``, 1 /
              length: :func:`~.forces.voellmy_deceleration`; 0 is Coulomb friction),
              ``mu_dyn_dry, mu_dyn_wet`` (the block's own dynamic friction, dry and fully
              wet, carried with it; negative: the zone's ``mu_d, mu_dlow``)
``info``      ``[status, step, block_i, block_j]`` filled when a run stops on an error
"""

from __future__ import annotations

import math
from types import FunctionType
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from . import neighbours as _neighbours
from ._noalias import NoAliasCompiler
from .arrays import (
    BOND_BROKEN,
    BOND_INTACT,
    BOND_UNLISTED,
    XY,
    Neighbours,
    Scratch,
)
from .forces import (
    dashpot_per_length,
    friction_at,
    friction_floor,
    margin_rate_bound,
    pair_energy,
    pair_force_per_length,
    quiet_steps_bound,
    voellmy_deceleration,
    wetting_decay,
)
from .neighbours import LIST_ROW, MAX_SPREAD, _build_neighbours
from .parameters import CUTOFF_TOLERANCE
from .zones import (
    COHESION,
    G_NORMAL,
    G_X,
    G_Y,
    LAYERS,
    MU_D,
    MU_DLOW,
    MU_S,
    MU_SLOW,
    OUTLET_ZONE,
    WALL,
    WALL_ZONE,
    ZoneMap,
    is_wall,
    near_edge,
    zone,
)

__all__ = [
    "BOND_BROKEN",
    "BOND_INTACT",
    "BOND_UNLISTED",
    "LAYERS",
    "LIST_ROW",
    "MAX_SPREAD",
    "WALL_ZONE",
    "advance_parallel",
    "advance_serial",
    "block_loads",
    "build_neighbours",
    "next_trigger_step",
    "pair_forces",
    "potential_energy",
    "prime",
]

OK, TOO_CLOSE, NOT_FINITE, AT_EDGE, TOO_SPREAD = 0, 2, 3, 5, 6
# rows of the per-block property array
(
    MASS,
    WATER_BASE,
    WATER_RATE,
    WATER_REF,
    AREA,
    DRAG,
    STIFFNESS_SCALE,
    TURBULENCE,
    MU_DYN_DRY,
    MU_DYN_WET,
) = range(10)
N_BLOCK_PROPS = 10
#: Names of the rows of the per-block property array, in order.
BLOCK_PROPS = (
    "mass",
    "water_base",
    "water_rate",
    "water_ref",
    "area",
    "drag",
    "stiffness_scale",
    "turbulence",
    "mu_dyn_dry",
    "mu_dyn_wet",
)

# columns of the per-record scalars
KE, PE, N_MOVING, N_STARTED, N_STOPPED, N_BROKEN, X_COM, Y_COM = range(8)
N_SCALARS = 8

#: Blocks per task of the parallel passes: each task is one compiled call over a range of
#: blocks (the per-block helpers are inlined there, where numba's parfor pass cannot take
#: them), so a call's cost is spread over many blocks.
CHUNK = 512
#: The serial build's task: all blocks in one call (a task's order is the blocks' order, and
#: its counts and bounds are exact, so the bits are those of any chunking).
SERIAL_CHUNK = 2**62


class Now(NamedTuple):
    """The step being taken, whether its pair forces are computed, and the ledger's clock."""

    step: int
    recompute: bool
    #: int64 ``[step, water_step_base, run_start]`` (:class:`~.arrays.Ledger`).
    clock: np.ndarray


class Chunk(NamedTuple):
    """Blocks ``lo:hi`` of a pass, with :class:`Now`'s fields (one flat group)."""

    lo: int
    hi: int
    step: int
    recompute: bool
    clock: np.ndarray


# ------------------------------------------------------------------ one block's forces


@njit(cache=True, inline="always", error_model="numpy")
def _zone_of(i, x, y, zmap, shape):
    """Zone indices of block ``i`` on ``shape = (nx, ny)`` zones (clamped: :func:`.zones.zone`)."""
    return zone(x[i], y[i], zmap, shape[0], shape[1])


@njit(cache=True, inline="always", error_model="numpy")
def _zmap(ground):
    """Return the :class:`~.zones.ZoneMap` of ``ground``: its values only, no arrays.

    The per-block helpers take it, not the ground, which holds arrays: a group of arrays
    handed to a helper in a loop costs a reference count update per array and call.
    """
    g = ground
    return ZoneMap(g.affine, g.a0, g.ax, g.ay, g.b0, g.bx, g.by, g.off_x, g.off_y, g.bounded)


@njit(cache=True, inline="always", error_model="numpy")
def _water(i, step, clock, blocks):
    return blocks[WATER_BASE, i] + (step - clock[1]) * blocks[WATER_RATE, i]


@njit(cache=True, inline="always", error_model="numpy")
def _decay(i, water, blocks):
    """Wetting factor of block ``i`` holding ``water`` (paper eqs. 3-4, :func:`wetting_decay`)."""
    return wetting_decay(water, blocks[WATER_REF, i])


@njit(cache=True, inline="always", error_model="numpy")
def _block_terms(i, wetting, zone_i, v, pair, blocks, surf):
    """Active force, static threshold and dynamic-friction deceleration of block ``i``.

    Paper eq. "condition": ``F_a = F_g + sum_j F_ij - mu v`` with ``F_g = m* g_t`` (eq. 1,
    ``m* = m + w``); threshold ``F_s + c' = m* g cos(alpha) mu_s,eff + c'`` (eq. 3 corrected,
    :func:`~landlab_mdslide.md.forces.wet_friction`, its exponential shared by both
    frictions); dynamic friction deceleration ``g cos(alpha) mu_d,eff`` (eq. 4 corrected: the
    paper drops ``g``; its direction is applied by :func:`_kick`), plus, for the Voellmy law
    of the grid component, the turbulent term
    (:func:`~landlab_mdslide.md.forces.voellmy_deceleration`) with the velocity ``v = (vx,
    vy)`` passed in (the half-step velocity). ``pair`` is the block's pair force ``(fx,
    fy)``. The zone's cohesion is scaled by the block's ``area`` (1 in paper mode, where
    cohesion is a force per block). ``wetting`` is ``(water, decay)``: the block's water and
    its wetting factor (:func:`_decay`); ``zone_i`` the block's zone (:func:`_zone_of`).
    """
    water, decay = wetting
    ix, iy = zone_i
    vx, vy = v
    m_star = blocks[MASS, i] + water
    mu_s = friction_at(surf[ix, iy, MU_S], surf[ix, iy, MU_SLOW], decay)
    if blocks[MU_DYN_DRY, i] >= 0.0:  # the moving soil carries its own rheology
        mu_d = friction_at(blocks[MU_DYN_DRY, i], blocks[MU_DYN_WET, i], decay)
    else:
        mu_d = friction_at(surf[ix, iy, MU_D], surf[ix, iy, MU_DLOW], decay)
    g_normal = surf[ix, iy, G_NORMAL]
    drag = blocks[DRAG, i]
    fa_x = m_star * surf[ix, iy, G_X] + pair[0] - drag * vx
    fa_y = m_star * surf[ix, iy, G_Y] + pair[1] - drag * vy
    threshold = m_star * g_normal * mu_s + surf[ix, iy, COHESION] * blocks[AREA, i]
    a_friction = g_normal * mu_d + voellmy_deceleration(blocks[TURBULENCE, i], vx, vy)
    return m_star, fa_x, fa_y, threshold, a_friction


@njit(cache=True, inline="always", error_model="numpy")
def _norm(x, y):
    # sqrt(x^2 + y^2): libm's hypot guards against overflow nobody needs here, at 4x the cost
    return math.sqrt(x * x + y * y)


@njit(cache=True, inline="always", error_model="numpy")
def _loaded(fa_x, fa_y, threshold):
    """Whether the active force reaches the static threshold, ``|F_a| >= F_s + c'``.

    The one test both the stepping and the quiescent skip use (``threshold >= 0``).
    """
    return fa_x * fa_x + fa_y * fa_y >= threshold * threshold


@njit(cache=True, inline="always", error_model="numpy")
def _surely_stable(i, water, zone_i, fx, fy, blocks, surf):
    """Tell whether static block ``i`` holds whatever its wetting: ``|F_a| < F_s,min + c'``.

    The threshold is at least ``m* g cos(alpha) mu_floor + c'``
    (:func:`~landlab_mdslide.md.forces.friction_floor`); a block below that needs no
    exponential to know it stays put. Exact: it says yes only where :func:`_loaded` would say
    no (the same ``F_a``, a threshold no larger).
    """
    ix, iy = zone_i
    m_star = blocks[MASS, i] + water
    # F_a of _block_terms at rest: its viscous term, - drag * 0.0, subtracts +0.0 (drag is
    # finite), which leaves every value as it is
    fa_x = m_star * surf[ix, iy, G_X] + fx[i]
    fa_y = m_star * surf[ix, iy, G_Y] + fy[i]
    mu_floor = friction_floor(surf[ix, iy, MU_S], surf[ix, iy, MU_SLOW])
    floor = m_star * surf[ix, iy, G_NORMAL] * mu_floor + surf[ix, iy, COHESION] * blocks[AREA, i]
    return fa_x * fa_x + fa_y * fa_y < floor * floor


@njit(cache=True, inline="always", error_model="numpy")
def _kick(vx, vy, ax, ay, a_friction, h, v_threshold):
    """Half kick ``v += h a`` with dynamic friction that never reverses the velocity.

    A block at least as fast as ``v_threshold`` gets the other forces first, ``v' = v + h a``,
    then friction against ``v'`` that removes at most ``|v'|`` (the velocity is scaled by a
    factor in [0, 1], so no component changes sign through friction). A slower moving block
    feels friction against the other forces, capped at their size (DESIGN: "when |v| < v_d
    but the block is moving, friction opposes F_a").
    """
    if vx != 0.0 or vy != 0.0:
        if vx * vx + vy * vy >= v_threshold * v_threshold:
            nvx = vx + h * ax
            nvy = vy + h * ay
            speed = _norm(nvx, nvy)
            dv = h * a_friction
            if speed <= dv:
                return 0.0, 0.0
            scale = 1.0 - dv / speed
            return nvx * scale, nvy * scale
    a = _norm(ax, ay)
    if a == 0.0:
        return vx, vy
    scale = (a - min(a_friction, a)) / a
    return vx + h * ax * scale, vy + h * ay * scale


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _drift_by_walls(start, v, dt, surf, zmap, max_move):
    """Drift ``x += dt v'`` from ``start = (x0, y0)`` that never ends in, or crosses, a wall.

    The move is cut into sub-moves of at most ``max_move`` (half a zone), each checked: where
    one would end in a wall, the block moves along the one plane axis that stays clear (the
    other velocity component is lost: an inelastic wall), or stays put with no velocity.
    Returns the new position and velocity.
    """
    x0, y0 = start
    vx, vy = v
    sx, sy = dt * vx, dt * vy
    length = _norm(sx, sy)
    n_sub = 1
    if length > max_move and length < max_move * 1e6:
        n_sub = int(math.ceil(length / max_move))
        sx, sy = sx / n_sub, sy / n_sub
    px, py = x0, y0
    for _ in range(n_sub):
        nx_ = px + sx
        ny_ = py + sy
        if is_wall(nx_, ny_, surf, zmap):
            if not is_wall(nx_, py, surf, zmap):
                ny_ = py
                vy, sy = 0.0, 0.0
            elif not is_wall(px, ny_, surf, zmap):
                nx_ = px
                vx, sx = 0.0, 0.0
            else:
                return px, py, 0.0, 0.0
        px, py = nx_, ny_
    return px, py, vx, vy


# ------------------------------------------------------------------ pair forces


@njit(cache=True, inline="always", error_model="numpy")
def _pair_terms(params):
    """Return the pair law's constants: spacing, k, b, cutoff, bond limits, contact range."""
    r_cut = params.cutoff * (1.0 + CUTOFF_TOLERANCE)
    r_contact = r_cut if params.contact_attraction else params.spacing
    return (
        params.spacing,
        params.stiffness,
        params.exponent,
        r_cut,
        r_cut / params.spacing,
        params.bond_rule != 0,
        params.break_force,
        params.min_distance,
        r_contact,
        params.contact_damping,
    )


@njit(cache=True, inline="always", error_model="numpy")
def _dashpot(pair, offset, r, vel, props, law):
    """Return :func:`~.forces.dashpot_per_length` of pair ``(i, j)`` at ``offset = (dx, dy)``.

    ``v_n`` is the normal relative velocity from ``vel`` (the half-step one), ``m_eff`` the
    pair's reduced mass from ``props = (kscale, mass)``, and the stiffness ``k`` scaled by
    the smaller stiffness scale of the two blocks; ``law`` is ``(spacing, k, zeta)``.
    """
    i, j = pair
    dx, dy = offset
    vx, vy = vel
    kscale, mass = props
    spacing, k, zeta = law
    v_n = ((vx[i] - vx[j]) * dx + (vy[i] - vy[j]) * dy) / r
    m_eff = mass[i] * mass[j] / (mass[i] + mass[j])
    return dashpot_per_length(v_n, r, k * min(kscale[i], kscale[j]), spacing, m_eff, zeta)


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def bond_forces_range(span, pos, blocks, bonds, params, scratch):
    """Force of bonds ``span = (lo, hi)`` on their lower block into ``scratch.fb_x, fb_y``.

    Intact bonds use their own rest length (the initial distance of the pair, so the initial
    state is force-free) and break when stretched past ``rest * cutoff / spacing`` (bond rule
    ``rest``) or past ``cutoff`` (rule ``cutoff``, the paper's single interaction range for
    every pair) or, when ``break_force`` is finite, when their tension exceeds it (see
    ``Parameters.bond_rule``; the cutoff is inclusive either way). From the step it breaks
    a bond is an ordinary contact, with the contact law of :func:`pair_forces_range`: here
    (flag ``BOND_UNLISTED``) until the neighbour list is next built, then the list's (flag
    ``BOND_BROKEN``, force 0 here), so a break needs no rebuild of the list. A pair's
    stiffness and break force are scaled by the smaller ``kscale`` of its two blocks (1 in
    paper mode; the soil thickness in the grid component, so a thin block's bonds are as
    soft as it is light); with ``contact_damping`` each intact bond adds :func:`_dashpot`
    with the velocities ``scratch.vhx, vhy``. Each bond is computed once, by itself, so the
    pass runs in any order. Returns ``(broken, m)``: bonds broken, and the first bond whose
    blocks are closer than ``min_distance`` (-1: none; the caller stops the run there).
    """
    props = (blocks[STIFFNESS_SCALE], blocks[MASS])  # views made here: see _noalias
    b = params.exponent
    damped = params.contact_damping > 0.0
    # the 2-1 law, damped (the grid component) or not (the paper), gets loops of its own
    # with the law's branches folded away
    if b == 1.0 and damped:
        return _bond_loop(span, pos, props, bonds, params, scratch, (1.0, True))
    if b == 1.0:
        return _bond_loop(span, pos, props, bonds, params, scratch, (1.0, False))
    return _bond_loop(span, pos, props, bonds, params, scratch, (b, damped))


@njit(cache=True, inline="always", error_model="numpy")
def _bond_loop(span, pos, props, bonds, params, scratch, law):
    """Run the loop of :func:`bond_forces_range` for ``law = (exponent b, damped)``."""
    lo, hi = span
    x, y = pos
    kscale = props[0]
    b, damped = law
    vel = (scratch.vhx, scratch.vhy)
    fb_x, fb_y = scratch.fb_x, scratch.fb_y
    bond_i, bond_j, rest_kind, bond_alive = bonds.i, bonds.j, bonds.rest_kind, bonds.alive
    rest_table = bonds.rest_table
    spacing, k, _, r_cut, stretch_max, cutoff_rule, break_force, r_min, r_contact, zeta = (
        _pair_terms(params)
    )
    dash_law = (spacing, k, zeta)
    r2_contact = r_contact * r_contact
    broken = 0
    close = hi
    # no branch leaves the loop, and broken bonds are computed and discarded, so that it
    # vectorises (the indexed loads become gathers: see ._noalias); unsigned indices spare
    # numba's wraparound of negative ones, which the vectoriser does not see through
    for m in range(np.uint64(lo), np.uint64(hi)):
        i, j = np.uint32(bond_i[m]), np.uint32(bond_j[m])
        dx = x[i] - x[j]
        dy = y[i] - y[j]
        r2 = dx * dx + dy * dy
        r = math.sqrt(r2)
        close = min(close, np.int64(m) if r < r_min else hi)
        inv_r = 1.0 / r
        rest = rest_table[rest_kind[m]]
        scale = min(kscale[i], kscale[j])
        f = pair_force_per_length(inv_r, rest, k * scale, b)
        r_break = r_cut if cutoff_rule else rest * stretch_max
        flag = bond_alive[m]
        intact = flag == BOND_INTACT
        breaks = intact and (r > r_break or -f * r > break_force * scale)
        dash = _dashpot((i, j), (dx, dy), r, vel, props, dash_law) if damped else 0.0
        # a broken pair the contact list does not hold yet is a contact here, with the same
        # law as pair_forces_range's contacts (the one pair_force_per_length; the two are
        # held to the same bits by a test), so a break needs no list rebuild
        f_contact = (
            pair_force_per_length(inv_r, spacing, k * scale, b) if r2 <= r2_contact else 0.0
        )
        if damped and r < spacing:
            f_contact += dash
        if intact and not breaks:
            if damped:
                f += dash
        elif breaks or flag == BOND_UNLISTED:
            f = f_contact
        else:
            f = 0.0
        bond_alive[m] = BOND_UNLISTED if breaks else flag
        broken += 1 if breaks else 0
        fb_x[m] = f * dx
        fb_y[m] = f * dy
    return broken, (close if close < hi else -1)


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def pair_forces_range(span, pos, force, blocks, bonds, nbrs, params, scratch):
    """Sum the pair forces on blocks ``span = (lo, hi)`` into ``force``: bonds, then contacts.

    A block's bonds' forces come from :func:`bond_forces_range` (``scratch.fb_x, fb_y``: to
    higher blocks, then to lower ones).

    Contacts (the :class:`~.arrays.Neighbours` ``nbrs``) interact at rest length ``spacing``
    within the inclusive ``cutoff`` (or, when ``contact_attraction`` is off, only while
    closer than ``spacing``: repulsive contacts), with the smaller stiffness scale of the two
    blocks, and with ``contact_damping`` a :func:`_dashpot` while pressed. Each block sums its
    own pairs in a fixed order, so its force does not depend on which blocks were computed
    first, and a pair's two forces are exactly opposite. Returns ``(i, j)``: the first block
    ``i`` closer than ``min_distance`` to a block ``j`` (-1, -1: none; the pass stops there).
    """
    lo, hi = span
    x, y = pos
    fx, fy = force
    fb_x, fb_y = scratch.fb_x, scratch.fb_y
    vel = (scratch.vhx, scratch.vhy)
    out_ptr, in_ptr, in_id = bonds.out_ptr, bonds.in_ptr, bonds.in_id
    nbr_ptr, nbr_j = nbrs.ptr, nbrs.j
    props = (blocks[STIFFNESS_SCALE], blocks[MASS])
    kscale = props[0]
    spacing, k, b, r_cut, stretch_max, cutoff_rule, break_force, r_min, r_contact, zeta = (
        _pair_terms(params)
    )
    dash_law = (spacing, k, zeta)
    damped = zeta > 0.0
    r2_contact = r_contact * r_contact
    for i in range(np.uint64(lo), np.uint64(hi)):  # unsigned: see bond_forces_range
        gx = 0.0
        gy = 0.0
        for m in range(np.uint32(out_ptr[i]), np.uint32(out_ptr[i + 1])):  # bonds to higher
            gx += fb_x[m]  # blocks: ids in a row
            gy += fb_y[m]
        for s in range(np.uint32(in_ptr[i]), np.uint32(in_ptr[i + 1])):  # to lower blocks
            gx -= fb_x[np.uint32(in_id[s])]
            gy -= fb_y[np.uint32(in_id[s])]
        xi, yi, ki = x[i], y[i], kscale[i]
        for s in range(np.uint32(nbr_ptr[i]), np.uint32(nbr_ptr[i + 1])):  # contacts
            j = np.uint32(nbr_j[s])
            dx = xi - x[j]
            dy = yi - y[j]
            r2 = dx * dx + dy * dy
            if r2 > r2_contact:
                continue
            r = math.sqrt(r2)
            if r < r_min:
                return np.int64(i), np.int64(j)
            f = pair_force_per_length(1.0 / r, spacing, k * min(ki, kscale[j]), b)
            if damped and r < spacing:
                f += _dashpot((i, j), (dx, dy), r, vel, props, dash_law)
            gx += f * dx
            gy += f * dy
        fx[i] = gx
        fy[i] = gy
    return -1, -1


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def pair_forces(kin, blocks, bonds, nbrs, params, info):
    """Pair forces of all blocks into ``kin.fx, fy`` (bonds, then gathered per block), one pass.

    The dashpots read the velocities ``kin.vx, vy``. Returns the number of bonds broken, or -1
    when two blocks came closer than ``min_distance`` (``info[2:]`` names them).
    """
    scratch = Scratch(kin.vx, kin.vy, np.empty(bonds.i.size), np.empty(bonds.i.size))
    pos = XY(kin.x, kin.y)
    broken, m = bond_forces_range((0, bonds.i.size), pos, blocks, bonds, params, scratch)
    if m >= 0:
        info[2], info[3] = bonds.i[m], bonds.j[m]
        return -1
    span = (0, kin.x.size)
    i, j = pair_forces_range(span, pos, XY(kin.fx, kin.fy), blocks, bonds, nbrs, params, scratch)
    if i >= 0:
        info[2], info[3] = i, j
        return -1
    return broken


# ------------------------------------------------------------------ energy, loads, records


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def potential_energy(pos, kscale, bonds, nbrs, params):
    """Total pair energy: intact bonds about their rest length, other pairs in contact."""
    x, y = pos
    nbr_ptr, nbr_j = nbrs.ptr, nbrs.j
    bond_i, bond_j, rest_kind, bond_alive = bonds.i, bonds.j, bonds.rest_kind, bonds.alive
    rest_table = bonds.rest_table
    spacing, k, b = params.spacing, params.stiffness, params.exponent
    r_cut = params.cutoff * (1.0 + CUTOFF_TOLERANCE)
    if not params.contact_attraction:
        r_cut = spacing
    energy = 0.0
    for m in range(bond_i.size):
        i, j = bond_i[m], bond_j[m]
        r = _norm(x[i] - x[j], y[i] - y[j])
        if bond_alive[m] == BOND_INTACT:
            energy += pair_energy(r, rest_table[rest_kind[m]], k * min(kscale[i], kscale[j]), b)
        elif bond_alive[m] == BOND_UNLISTED and r <= r_cut:  # a contact not in the list yet
            energy += pair_energy(r, spacing, k * min(kscale[i], kscale[j]), b)
    for i in range(x.size):
        for s in range(nbr_ptr[i], nbr_ptr[i + 1]):
            j = nbr_j[s]
            if j < i:
                continue
            r = _norm(x[i] - x[j], y[i] - y[j])
            if r <= r_cut:
                energy += pair_energy(r, spacing, k * min(kscale[i], kscale[j]), b)
    return energy


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def block_loads(clock, kin, blocks, ground, out):
    """Per block, ``|F_a|`` and the static threshold ``F_s + c'`` now, into ``out`` (2 arrays)."""
    x, y, vx, vy, fx, fy = kin.x, kin.y, kin.vx, kin.vy, kin.fx, kin.fy
    out_force, out_threshold = out
    surf, zmap = ground.zones, _zmap(ground)
    shape = (surf.shape[0], surf.shape[1])
    for i in range(x.size):
        w = _water(i, clock[0], clock, blocks)
        _, fa_x, fa_y, threshold, _ = _block_terms(
            i, (w, _decay(i, w, blocks)), _zone_of(i, x, y, zmap, shape), (vx[i], vy[i]),
            (fx[i], fy[i]), blocks, surf,
        )  # fmt: skip
        out_force[i] = _norm(fa_x, fa_y)
        out_threshold[i] = threshold


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _write_record(step, energy, kin, blocks, clock, counters, recording):
    """Write the record row of ``step`` (one every ``recording.every`` steps since the start).

    ``energy`` is the pair energy now (:func:`potential_energy`).
    """
    x, y, vx, vy, moving = kin.x, kin.y, kin.vx, kin.vy, kin.moving_flags
    row = (step - clock[2]) // recording.every - 1
    rec_x, rec_y, rec_vx, rec_vy, rec_moving, rec_scalar = recording.rows
    kinetic = 0.0
    mx = 0.0
    my = 0.0
    m_total = 0.0
    for i in range(x.size):
        m_star = blocks[MASS, i] + _water(i, step, clock, blocks)
        kinetic += 0.5 * m_star * (vx[i] * vx[i] + vy[i] * vy[i])
        mx += m_star * x[i]
        my += m_star * y[i]
        m_total += m_star
    rec_x[row, :] = x
    rec_y[row, :] = y
    rec_vx[row, :] = vx
    rec_vy[row, :] = vy
    rec_moving[row, :] = moving
    rec_scalar[row, KE] = kinetic
    rec_scalar[row, PE] = energy
    rec_scalar[row, N_MOVING] = counters[0]
    rec_scalar[row, N_STARTED] = counters[1]
    rec_scalar[row, N_STOPPED] = counters[2]
    rec_scalar[row, N_BROKEN] = counters[3]
    rec_scalar[row, X_COM] = mx / m_total
    rec_scalar[row, Y_COM] = my / m_total
    counters[1] = 0
    counters[2] = 0


# ------------------------------------------------------------------ the quiescent skip


@njit(cache=True, inline="always", error_model="numpy")
def _trigger_search_terms(i, zone_i, p, blocks, surf):
    """Return the per-block constants of the skip's search.

    They are the margin's rate bound per step
    (:func:`~landlab_mdslide.md.forces.margin_rate_bound`), |g_t|, g_n, the friction floor,
    |P| and c' (see :func:`next_trigger_step`), of block ``i`` in zone ``zone_i`` with the
    pair force ``p = (fx, fy)``.
    """
    ix, iy = zone_i
    g_t = _norm(surf[ix, iy, G_X], surf[ix, iy, G_Y])
    g_n = surf[ix, iy, G_NORMAL]
    mu_dry, mu_wet = surf[ix, iy, MU_S], surf[ix, iy, MU_SLOW]
    rate = margin_rate_bound(
        blocks[WATER_RATE, i], blocks[MASS, i], blocks[WATER_REF, i], mu_dry, mu_wet, g_t, g_n
    )
    mu_floor = friction_floor(mu_dry, mu_wet)
    p_mag = _norm(p[0], p[1])
    return rate, g_t, g_n, mu_floor, p_mag, surf[ix, iy, COHESION] * blocks[AREA, i]


@njit(cache=True, inline="always", error_model="numpy")
def _static_terms(i, k, clock, zone_i, p, blocks, surf):
    """:func:`_block_terms` of static block ``i`` with the water of step ``k``."""
    w = _water(i, k, clock, blocks)
    return _block_terms(i, (w, _decay(i, w, blocks)), zone_i, (0.0, 0.0), p, blocks, surf)


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def next_trigger_step(steps, clock, kin, blocks, ground):
    """First step in ``steps = (step, step_end]`` at which a static block would start to move.

    Used while every block is static: positions and pair forces are then frozen, so a block's
    stability margin ``|F_a| - (F_s + c')`` depends on its water only. The search advances
    conservatively with a bound of the margin's rise per step
    (:func:`~landlab_mdslide.md.forces.margin_rate_bound`,
    :func:`~landlab_mdslide.md.forces.quiet_steps_bound`), so it never steps over a
    crossing, and decides with the very test the stepping uses (:func:`_loaded`), so both
    agree on the step. Blocks are searched in the order of their first bound, and the search
    stops once that bound passes the best step found. Returns ``step_end + 1`` when no block
    triggers.
    """
    step, step_end = steps
    x, y, fx, fy = kin.x, kin.y, kin.fx, kin.fy
    surf, zmap = ground.zones, _zmap(ground)
    shape = (surf.shape[0], surf.shape[1])
    n = x.size
    first = np.empty(n, dtype=np.int64)
    for i in range(n):  # a lower bound on each block's trigger step
        zone_i, p = _zone_of(i, x, y, zmap, shape), (fx[i], fy[i])
        rate = _trigger_search_terms(i, zone_i, p, blocks, surf)[0]
        m_star, fa_x, fa_y, threshold, _ = _static_terms(
            i, step + 1, clock, zone_i, p, blocks, surf
        )
        if _loaded(fa_x, fa_y, threshold):
            first[i] = step + 1
        elif rate == 0.0:
            first[i] = step_end + 1
        else:
            jump = quiet_steps_bound(_norm(fa_x, fa_y) - threshold, rate)
            first[i] = step + 1 + int(min(jump, float(step_end - step)))
    best = step_end + 1
    for i in np.argsort(first, kind="mergesort"):
        if first[i] >= best:
            break
        zone_i, p = _zone_of(i, x, y, zmap, shape), (fx[i], fy[i])
        rate, g_t, g_n, mu_floor, p_mag, cohesion = _trigger_search_terms(
            i, zone_i, p, blocks, surf
        )
        k = first[i]
        while k < best:
            m_star, fa_x, fa_y, threshold, _ = _static_terms(i, k, clock, zone_i, p, blocks, surf)
            if _loaded(fa_x, fa_y, threshold):
                best = k
                break
            if rate == 0.0:
                break
            # the margin is bounded above by m*(|g_t| - g_n mu_floor) + |P| - c', which only
            # falls with wetting when |g_t| <= g_n mu_floor: then a negative bound is final
            if g_t <= g_n * mu_floor and m_star * (g_t - g_n * mu_floor) + p_mag - cohesion < 0.0:
                break
            # the margin is < 0 up to round-off: the jump's size
            jump = quiet_steps_bound(_norm(fa_x, fa_y) - threshold, rate)
            if jump >= best - k:
                break
            k += max(1, int(jump))
    return best


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _skip_quiet_steps(step_end, system, nbrs, clock, counters, recording):
    """Move the clock to the step before the next trigger, or to ``step_end`` (quiescent skip).

    Only while every block is static (positions and forces frozen); the records the clock
    passes get the unchanged state. Returns the step the clock is at.
    """
    kin, blocks = system.kin, system.blocks
    step = clock[0]
    trigger = next_trigger_step((step, step_end), clock, kin, blocks, system.ground)
    target = min(trigger - 1, step_end)
    if target <= step:
        return step
    every = recording.every
    first = step + 1 + (-(step + 1 - clock[2])) % every
    if first <= target:  # frozen: the same energy in each row
        pos = XY(kin.x, kin.y)
        energy = potential_energy(pos, blocks[STIFFNESS_SCALE], system.bonds, nbrs, system.params)
        for s in range(first, target + 1, every):
            _write_record(s, energy, kin, blocks, clock, counters, recording)
    clock[0] = target
    return target


# ------------------------------------------------------------------ the step's passes


def _edge_pass(kin, ground):
    """Lowest moving block in or beyond a bounded surface's outermost ring (``n``: none)."""
    moving, x, y = kin.moving_flags, kin.x, kin.y
    nsx, nsy = ground.zones.shape[0], ground.zones.shape[1]
    g = ground  # the map, built by its class: a group that crosses into the parallel loop
    zmap = ZoneMap(g.affine, g.a0, g.ax, g.ay, g.b0, g.bx, g.by, g.off_x, g.off_y, g.bounded)
    n = x.size
    first = n
    for i in prange(n):
        if moving[i] and near_edge(x[i], y[i], zmap, nsx, nsy):
            first = min(first, i)
    return first


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _kick_drift_chunk(span, kin, ground, params, scratch):
    """Half kick and drift of blocks ``span = (lo, hi)`` that move (static ones: ``v' = 0``).

    Returns the longest move squared, the box of the moves ``(min dx, max dx, min dy, max
    dy)``, static blocks' zero moves included, and the lowest block whose position is not
    finite (``n``: none).
    """
    lo, hi = span
    x, y, vx, vy, moving = kin.x, kin.y, kin.vx, kin.vy, kin.moving_flags
    ax, ay, afr = kin.ax, kin.ay, kin.afr
    vhx, vhy = scratch.vhx, scratch.vhy
    surf, walls, near, max_move = ground.zones, ground.walls, ground.near, ground.max_move
    zmap = _zmap(ground)
    n = x.size
    dt = params.dt
    h = 0.5 * dt
    v_d = params.v_threshold
    nsx, nsy = surf.shape[0], surf.shape[1]
    longest2 = 0.0
    dx_lo, dx_hi, dy_lo, dy_hi = math.inf, -math.inf, math.inf, -math.inf
    bad = n
    for i in range(np.uint64(lo), np.uint64(hi)):  # unsigned: see bond_forces_range
        move2, bad_i = 0.0, n
        mx, my = 0.0, 0.0
        if moving[i]:
            ux, uy = _kick(vx[i], vy[i], ax[i], ay[i], afr[i], h, v_d)
            x0, y0 = x[i], y[i]
            # one sub-move of _drift_by_walls with no wall in reach is the plain drift
            if walls and (
                near[zone(x0, y0, zmap, nsx, nsy)] != 0 or _norm(dt * ux, dt * uy) > max_move
            ):
                nx_, ny_, ux, uy = _drift_by_walls((x0, y0), (ux, uy), dt, surf, zmap, max_move)
            else:
                nx_ = x0 + dt * ux
                ny_ = y0 + dt * uy
            vhx[i] = ux
            vhy[i] = uy
            x[i] = nx_
            y[i] = ny_
            if math.isfinite(nx_) and math.isfinite(ny_):
                mx = nx_ - x0
                my = ny_ - y0
                move2 = mx * mx + my * my
            else:
                bad_i = np.int64(i)
        else:
            vhx[i] = 0.0
            vhy[i] = 0.0
        longest2 = max(longest2, move2)
        dx_lo = min(dx_lo, mx)
        dx_hi = max(dx_hi, mx)
        dy_lo = min(dy_lo, my)
        dy_hi = max(dy_hi, my)
        bad = min(bad, bad_i)
    return longest2, dx_lo, dx_hi, dy_lo, dy_hi, bad


def _kick_drift(kin, ground, params, scratch):
    """Pass 1: half kick and drift of every moving block, in chunks (see :data:`CHUNK`).

    Returns a bound of how far any block moved relative to a common shift, and the lowest
    block whose position is not finite (``n``: none). The bound is the smaller of the longest
    move (shift 0) and half the diagonal of the box of all moves (shift its centre): a slab
    that slides as one moves its blocks far but not apart, so its pair list stays valid.
    """
    n = kin.x.size
    longest2 = 0.0
    dx_lo, dx_hi, dy_lo, dy_hi = math.inf, -math.inf, math.inf, -math.inf
    bad = n
    for c in prange((n + CHUNK - 1) // CHUNK):
        span = (c * CHUNK, min(n, (c + 1) * CHUNK))
        move2, cx_lo, cx_hi, cy_lo, cy_hi, first_bad = _kick_drift_chunk(
            span, kin, ground, params, scratch
        )
        longest2 = max(longest2, move2)
        dx_lo = min(dx_lo, cx_lo)
        dx_hi = max(dx_hi, cx_hi)
        dy_lo = min(dy_lo, cy_lo)
        dy_hi = max(dy_hi, cy_hi)
        bad = min(bad, first_bad)
    spread = 0.5 * math.sqrt((dx_hi - dx_lo) ** 2 + (dy_hi - dy_lo) ** 2)
    return min(math.sqrt(longest2), spread), bad


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _forces_and_update_chunk(chunk, kin, blocks, bonds, ground, params, nbrs, scratch):
    """Pair forces (when anything moved) and stick/slip of the blocks of ``chunk``.

    ``chunk`` is a :class:`Chunk`: the blocks, the step, whether the pair forces are computed
    (else they are those of the last step), and the clock; the groups are a
    :class:`~.arrays.System`'s. Per block, the active force with the
    half-step velocity in the viscous term and the water of ``step``; a static block whose
    ``|F_a|`` reaches ``F_s + c'`` starts to move (paper eq. "condition"), a moving one gets
    the second half kick and sticks again when ``|v| < v_d`` while ``|F_a| < F_s + c'``.
    Returns ``(started, stopped, close, bad)``: counts, and the lowest block closer than
    ``min_distance`` to another, and the lowest with a non-finite velocity (``n``: none).
    """
    lo, hi, step, recompute, clock = chunk
    span = (lo, hi)
    x, y, vx, vy, ax, ay, afr = kin.x, kin.y, kin.vx, kin.vy, kin.ax, kin.ay, kin.afr
    fx, fy, moving, trigger_step = kin.fx, kin.fy, kin.moving_flags, kin.trigger_step
    vhx, vhy = scratch.vhx, scratch.vhy
    surf, walls, near = ground.zones, ground.walls, ground.near
    # the map's fields read from the ground itself: a ZoneMap built here (as in the other
    # passes) made this loop 5-15 % slower on static blocks (measured)
    zmap, shape = ground, (surf.shape[0], surf.shape[1])
    n = x.size
    h = 0.5 * params.dt
    v_d = params.v_threshold
    probe = 0.5 * params.skin  # a wall this close takes the force pushing into it
    started, stopped, close, bad = 0, 0, n, n
    last_water, last_ref, decay = math.nan, math.nan, 1.0
    if recompute:
        first, _ = pair_forces_range(
            span, XY(x, y), XY(fx, fy), blocks, bonds, nbrs, params, scratch
        )
        if first >= 0:
            return 0, 0, first, n
    for i in range(np.uint64(lo), np.uint64(hi)):  # unsigned: see bond_forces_range
        # written out: numba's inlining of a helper here compiles to a loop several times
        # slower (measured), as it does for the pair loops above
        w = _water(i, step, clock, blocks)
        zone_i = _zone_of(i, x, y, zmap, shape)
        if not moving[i] and _surely_stable(i, w, zone_i, fx, fy, blocks, surf):
            continue  # stays static; its a and a_fric are set when it triggers
        if walls and surf[zone_i[0], zone_i[1], WALL] == OUTLET_ZONE:
            if moving[i]:  # an outlet: the block has left the grid, it stops for good
                vx[i], vy[i] = 0.0, 0.0
                moving[i] = 0
                stopped += 1
            continue
        w_ref = blocks[WATER_REF, i]
        if w != last_water or w_ref != last_ref:  # blocks in a row share their water: one
            last_water, last_ref, decay = w, w_ref, _decay(i, w, blocks)  # exp for all
        m_star, fa_x, fa_y, threshold, a_fric = _block_terms(
            i, (w, decay), zone_i, (vhx[i], vhy[i]), (fx[i], fy[i]), blocks, surf
        )
        if walls and near[zone_i] != 0:
            if fa_x != 0.0 and is_wall(x[i] + math.copysign(probe, fa_x), y[i], surf, zmap):
                fa_x = 0.0
            if fa_y != 0.0 and is_wall(x[i], y[i] + math.copysign(probe, fa_y), surf, zmap):
                fa_y = 0.0
        inv_m = 1.0 / m_star
        a_x = fa_x * inv_m
        a_y = fa_y * inv_m
        ax[i], ay[i], afr[i] = a_x, a_y, a_fric
        loaded = _loaded(fa_x, fa_y, threshold)
        if moving[i]:
            nvx, nvy = _kick(vhx[i], vhy[i], a_x, a_y, a_fric, h, v_d)
            if not loaded and nvx * nvx + nvy * nvy < v_d * v_d:
                nvx, nvy = 0.0, 0.0
                moving[i] = 0
                stopped += 1
        elif loaded:
            moving[i] = 1
            started += 1
            if trigger_step[i] < 0:
                trigger_step[i] = step
            nvx, nvy = _kick(0.0, 0.0, a_x, a_y, a_fric, h, v_d)
        else:
            continue
        vx[i], vy[i] = nvx, nvy
        if not (math.isfinite(nvx) and math.isfinite(nvy)):
            bad = min(bad, np.int64(i))
    return started, stopped, close, bad


def _forces_and_update(now, kin, blocks, bonds, ground, params, nbrs, scratch):
    """Pass 3: pair forces and stick/slip of every block, in chunks (see :data:`CHUNK`).

    When anything moved (``now.recompute``; the groups are those of :class:`~.arrays.System`,
    each passed by itself: a parallel loop takes no nested groups), the bonds' forces first
    (:func:`bond_forces_range`, each bond once), then per block its pair force gathered and
    its stick/slip. Returns ``(started, stopped, broken, close, bad)``: counts, and the
    lowest block closer than ``min_distance`` to another, and the lowest with a non-finite
    velocity (``n``: none).
    """
    recompute = now.recompute
    n = kin.x.size
    n_bonds = scratch.fb_x.size
    broken = 0
    close_bond = n_bonds
    if recompute:
        pos = XY(kin.x, kin.y)
        for c in prange((n_bonds + CHUNK - 1) // CHUNK):
            span = (c * CHUNK, min(n_bonds, (c + 1) * CHUNK))
            count, m = bond_forces_range(span, pos, blocks, bonds, params, scratch)
            broken += count
            close_bond = min(close_bond, n_bonds if m < 0 else m)
    if close_bond < n_bonds:
        return 0, 0, broken, bonds.i[close_bond], n
    started = 0
    stopped = 0
    close = n
    bad = n
    for c in prange((n + CHUNK - 1) // CHUNK):
        chunk = Chunk(c * CHUNK, min(n, (c + 1) * CHUNK), now.step, recompute, now.clock)
        counts = _forces_and_update_chunk(chunk, kin, blocks, bonds, ground, params, nbrs, scratch)
        started += counts[0]
        stopped += counts[1]
        close = min(close, counts[2])
        bad = min(bad, counts[3])
    return started, stopped, broken, close, bad


@njit(cache=True, inline="always", error_model="numpy")
def _zero(vx, vy):
    """Set two velocity arrays to 0."""
    vx[:] = 0.0
    vy[:] = 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _stop(info, status, where):
    """Fill ``info`` with ``status`` and ``where = (step, block_i, block_j)``; return status."""
    info[0], info[1], info[2], info[3] = status, where[0], where[1], where[2]
    return status


def _drift_step(step, system, ledger, scratch, info):
    """Pass 1 of a step, and the bound of the moves it adds to ``ledger.drift``.

    Returns a status: nothing of the step is done when a block reaches the edge.
    """
    kin, ground = system.kin, system.ground
    n = kin.x.size
    if ground.bounded:
        edge = _edge_pass(kin, ground)
        if edge < n:
            return _stop(info, AT_EDGE, (step, edge, -1))
    relative_move, bad = _kick_drift(kin, ground, system.params, scratch)
    if bad < n:
        return _stop(info, NOT_FINITE, (step + 1, bad, -1))
    # |d_i - C| <= drift for a common shift C, so a pair's distance has changed by at
    # most 2 drift since the list was built: it holds while that is within the skin
    ledger.drift[0] += relative_move
    return OK


def advance(step_end, system, ledger, scratch, recording, quiescent_skip, info):
    """Advance the blocks from ``clock[0]`` to ``step_end`` (velocity Verlet, stick/slip).

    ``system`` is the :class:`~landlab_mdslide.md.arrays.System`, ``ledger`` the
    :class:`~landlab_mdslide.md.arrays.Ledger`, ``scratch`` the step's
    :class:`~landlab_mdslide.md.arrays.Scratch` (its half-step velocities are zeroed here),
    ``recording`` the :class:`~landlab_mdslide.md.arrays.Recording`. One step, ``n -> n+1``
    (see the module docstring for the passes):

    1. ``v' = v + dt/2 a`` and ``x += dt v'`` (:func:`_kick_drift`);
    2. the Verlet list, rebuilt when a block may have moved half the skin since it was built;
    3. pair forces at the new positions, stick/slip and the second half kick
       (:func:`_forces_and_update`); bonds past their limit break.

    While every block is static and ``quiescent_skip`` is set, the clock jumps to the step
    before the next trigger (:func:`_skip_quiet_steps`). Returns ``(status, nbr_j)``:
    ``nbr_j`` is a larger array than ``ledger.nbr_j`` when the list grew (the caller keeps
    it). On an error ``info`` says where.
    """
    kin, blocks, bonds, params = system.kin, system.blocks, system.bonds, system.params
    clock, counters, nlist, drift = ledger.clock, ledger.counters, ledger.nlist, ledger.drift
    nbrs = Neighbours(ledger.nbr_ptr, ledger.nbr_j)  # a larger list replaces it when it grows
    half_skin = 0.5 * params.skin
    r_list = params.cutoff * (1.0 + CUTOFF_TOLERANCE) + params.skin
    n = kin.x.size
    damped = params.contact_damping > 0.0
    _zero(scratch.vhx, scratch.vhy)  # half-step velocities: the first kick makes them
    while clock[0] < step_end:
        # a pending list rebuild may change the frozen forces: take one plain step first
        if quiescent_skip and counters[0] == 0 and not nlist[1]:
            skipped_to = _skip_quiet_steps(step_end, system, nbrs, clock, counters, recording)
            if skipped_to >= step_end:
                continue
        step = clock[0]  # the next step is the trigger: taken without searching again

        # 1. kick and drift; nothing of this step is done when a block reaches the edge
        drifted = counters[0] > 0
        if drifted:
            status = _drift_step(step, system, ledger, scratch, info)
            if status != OK:
                return status, nbrs.j
        elif nlist[1]:  # blocks that stopped last step keep no dashpot velocity
            _zero(scratch.vhx, scratch.vhy)

        # 2. the neighbour list, after the drift: any speed is fine
        rebuilt = bool(nlist[1]) or drift[0] > half_skin
        if rebuilt:
            nbr_j, count, ok = _build_neighbours(kin.x, kin.y, r_list, bonds, nbrs.ptr, nbrs.j)
            if not ok:
                return _stop(info, TOO_SPREAD, (step + 1, -1, -1)), nbr_j
            nbrs = Neighbours(nbrs.ptr, nbr_j)
            nlist[0], nlist[1], drift[0] = count, 0, 0.0

        # 3. pair forces (unchanged, bit for bit, when nothing moved and the list is the same),
        # stick/slip and the second half kick
        step += 1
        clock[0] = step
        started, stopped, broken, close, bad = _forces_and_update(
            Now(step, drifted or rebuilt, clock), kin, blocks, bonds, system.ground, params,
            nbrs, scratch,
        )  # fmt: skip
        counters[3] += broken  # broken bonds are contacts of the bond pass: no rebuild
        if close < n:
            partner = _close_partner(close, XY(kin.x, kin.y), bonds, nbrs, params)
            return _stop(info, TOO_CLOSE, (step, close, partner)), nbrs.j
        if bad < n:
            return _stop(info, NOT_FINITE, (step, bad, -1)), nbrs.j
        counters[0] += started - stopped
        counters[1], counters[2] = counters[1] + started, counters[2] + stopped
        if damped and stopped > 0 and counters[0] == 0:
            nlist[1] = 1  # drop the dashpots before a quiet spell freezes the forces

        if (step - clock[2]) % recording.every == 0:
            pos = XY(kin.x, kin.y)
            energy = potential_energy(pos, blocks[STIFFNESS_SCALE], bonds, nbrs, params)
            _write_record(step, energy, kin, blocks, clock, counters, recording)
    info[0] = OK
    return OK, nbrs.j


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _close_partner(i, pos, bonds, nbrs, params):
    """Return the block that came closer than ``min_distance`` to block ``i`` (-1: none)."""
    x, y = pos
    nbr_ptr, nbr_j = nbrs.ptr, nbrs.j
    bond_i, bond_j, bond_alive = bonds.i, bonds.j, bonds.alive
    out_ptr, in_ptr, in_id = bonds.out_ptr, bonds.in_ptr, bonds.in_id
    r_min = params.min_distance
    for s in range(out_ptr[i], out_ptr[i + 1]):
        if bond_alive[s] and _norm(x[i] - x[bond_j[s]], y[i] - y[bond_j[s]]) < r_min:
            return bond_j[s]
    for s in range(in_ptr[i], in_ptr[i + 1]):
        j = bond_i[in_id[s]]
        if bond_alive[in_id[s]] and _norm(x[i] - x[j], y[i] - y[j]) < r_min:
            return j
    for s in range(nbr_ptr[i], nbr_ptr[i + 1]):
        j = nbr_j[s]
        if _norm(x[i] - x[j], y[i] - y[j]) < r_min:
            return j
    return -1


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def prime(system, ledger, info):
    """Compute the forces and accelerations of the current state (before the first step).

    Bonds stretched past their limit break here, and are counted.
    """
    kin, blocks, ground = system.kin, system.blocks, system.ground
    x, y, vx, vy, ax, ay, afr = kin.x, kin.y, kin.vx, kin.vy, kin.ax, kin.ay, kin.afr
    fx, fy, clock = kin.fx, kin.fy, ledger.clock
    nbrs = Neighbours(ledger.nbr_ptr, ledger.nbr_j)
    surf, zmap = ground.zones, _zmap(ground)
    shape = (surf.shape[0], surf.shape[1])
    broken = pair_forces(kin, blocks, system.bonds, nbrs, system.params, info)
    if broken < 0:
        info[0], info[1] = TOO_CLOSE, clock[0]
        return TOO_CLOSE
    if broken > 0:
        ledger.nlist[1] = 1
        ledger.counters[3] += broken
    for i in range(x.size):
        w = _water(i, clock[0], clock, blocks)
        m_star, fa_x, fa_y, _, a_fric = _block_terms(
            i, (w, _decay(i, w, blocks)), _zone_of(i, x, y, zmap, shape), (vx[i], vy[i]),
            (fx[i], fy[i]), blocks, surf,
        )  # fmt: skip
        ax[i] = fa_x / m_star
        ay[i] = fa_y / m_star
        afr[i] = a_fric
    return OK


# ------------------------------------------------------------------ serial and parallel builds


def _compile(py_func, namespace, suffix, parallel, noalias=True):
    """``py_func`` compiled under its own name, resolving globals in ``namespace``.

    ``noalias`` (:mod:`._noalias`) for the passes; not for the drivers, which return one of
    their arguments (the neighbour list), against the flag's promise not to capture them.
    """
    name = f"{py_func.__name__.lstrip('_')}_{suffix}"
    func = FunctionType(py_func.__code__, namespace, name, py_func.__defaults__)
    func.__qualname__ = name
    func.__doc__ = py_func.__doc__
    options = {"cache": True, "error_model": "numpy"}
    if noalias:
        options["pipeline_class"] = NoAliasCompiler
    return njit(parallel=parallel, **options)(func)


_PASSES = (
    _neighbours._cell_keys,
    _neighbours._neighbour_counts,
    _edge_pass,
    _kick_drift,
    _forces_and_update,
)


def _build(suffix, parallel):
    """Compile the step's passes, with ``prange`` parallel or not, and the drivers over them.

    Returns the driver :func:`advance` and, for the serial build, the neighbour list's
    (:func:`.neighbours._build_neighbours`).
    """
    # the drivers find the passes of this build by their names
    namespace = {**vars(_neighbours), **globals()}
    if not parallel:
        namespace["prange"] = range
        namespace["CHUNK"] = SERIAL_CHUNK
    for py_func in _PASSES:
        namespace[py_func.__name__] = _compile(py_func, namespace, suffix, parallel)
    for py_func in (_neighbours._build_neighbours, _drift_step):
        namespace[py_func.__name__] = _compile(py_func, namespace, suffix, False, False)
    return _compile(advance, namespace, suffix, False, False), namespace["_build_neighbours"]


advance_serial, build_neighbours = _build("serial", False)
advance_parallel, _ = _build("parallel", True)
