"""Compiled loops of the block model. Plain arrays in, arrays mutated in place.

Nothing here validates: :class:`~landlab_mdslide.md.model.BlockModel` owns the arrays, checks
its inputs and turns the status codes returned here into exceptions. One step is velocity
Verlet with stick/slip, in three passes over the blocks (:func:`advance`):

1. **kick and drift** (:func:`_kick_drift`): ``v' = v + dt/2 a`` with friction that never
   reverses a velocity, then ``x += dt v'`` (in sub-moves that never skip a wall zone);
2. **neighbours** (:func:`build_neighbours`): the Verlet list is rebuilt *after* the drift
   whenever some block may have moved half the skin, relative to a common shift, since the
   last build, so a block may move any distance in a step, and a slab that slides as one
   keeps its list; a bond that breaks stays with the bond pass as a contact until the next
   build, so breaking needs no rebuild;
3. **forces and stick/slip** (:func:`_forces_and_update`): each block gathers its own pair
   forces (its bonds, then its contacts, in a fixed order), then the threshold test of paper
   eq. "condition" and the second half kick.

The loops are compiled ``noalias`` (:mod:`._noalias`), so those that read through index
arrays vectorise (the bond pass: gathers). Each pass writes only its own block's entries, so
the passes run in parallel (``prange``)
with the same bits for any thread count: :func:`advance_parallel` is :func:`advance` compiled
with ``parallel=True``, and the serial one is used for small models.

The per-block motion, the bonds and the clock, counters and neighbour list come in named
groups, :class:`~.arrays.Kinematics`, :class:`~.arrays.Bonds` and :class:`~.arrays.Ledger`
(:mod:`.arrays` says what each array holds); the other arrays:

``fparams``   float64 ``[dt, spacing, stiffness, exponent, cutoff, v_threshold, break_force,
              min_distance, skin, contact_attraction, contact_damping, bond_rule]``
              (``bond_rule``: the index of ``Parameters.bond_rule`` in
              :data:`~landlab_mdslide.md.parameters.BOND_RULES`, 0 ``rest``, 1 ``cutoff``)
``blocks``    float64, shape (10, n): per block ``mass`` (dry), ``water_base`` (water at step
              ``water_step_base``), ``water_rate`` (per step), ``water_ref`` (wetting scale),
              ``area`` (multiplies the surface's cohesion), ``drag`` (viscous coefficient),
              ``stiffness_scale`` (a pair's stiffness and break force are scaled by the
              smaller of its two blocks') and ``turbulence`` (Voellmy's ``g / (xi h)``, 1 /
              length: a drag deceleration ``turbulence * |v|^2``; 0 is Coulomb friction),
              ``mu_dyn_dry, mu_dyn_wet`` (the block's own dynamic friction, dry and fully
              wet, carried with it; negative: the zone's ``mu_d, mu_dlow``)
``surf``      float64, shape (nx, ny, 9): the zones' layers (:data:`~.surface.LAYERS`),
              zone-major (:attr:`~.surface.Surface.zones`)
``geom``      float64 ``[mode, a0, ax, ay, b0, bx, by, off_x, off_y, bounded]``: the zone of a
              point ``(x, y)``. Mode 0 (axis-aligned): ``ix = floor((x - a0) / ax)``,
              ``iy = floor((y - b0) / ax)``. Mode 1 (affine): ``ix = floor(a0 + ax x + ay y) -
              off_x``, ``iy = floor(b0 + bx x + by y) - off_y``. Indices outside the raster are
              clamped to its edge; a ``bounded`` surface instead stops the run (status
              ``AT_EDGE``) before a moving block reaches its outermost ring of zones.
``info``      ``[status, step, block_i, block_j]`` filled when a run stops on an error
"""

from __future__ import annotations

import math
from types import FunctionType

import numpy as np
from numba import njit, prange

from ._noalias import NoAliasCompiler
from .forces import (
    friction_at,
    friction_floor,
    margin_rate_bound,
    pair_energy,
    pair_force_per_length,
    wetting_decay,
)
from .parameters import CUTOFF_TOLERANCE
from .surface import LAYERS

OK, TOO_CLOSE, NOT_FINITE, AT_EDGE, TOO_SPREAD = 0, 2, 3, 5, 6
#: ``bond_alive`` flags: broken (a contact of the neighbour list's, when in range), intact, and
#: broken since the list was built (a contact of the bond pass's until the next build)
BOND_BROKEN, BOND_INTACT, BOND_UNLISTED = 0, 1, 2

# fparams slots
(
    DT,
    SPACING,
    STIFFNESS,
    EXPONENT,
    CUTOFF,
    V_THRESHOLD,
    BREAK_FORCE,
    MIN_DISTANCE,
    SKIN,
    CONTACT_ATTRACTION,
    CONTACT_DAMPING,
    BOND_RULE,
) = range(12)
N_FPARAMS = 12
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
# the surface's layers, last axis of ``surf``
MU_S, MU_SLOW, MU_D, MU_DLOW, COHESION, G_X, G_Y, G_NORMAL, WALL = (
    LAYERS.index(name)
    for name in (
        "mu_s",
        "mu_slow",
        "mu_d",
        "mu_dlow",
        "cohesion",
        "g_x",
        "g_y",
        "g_normal",
        "wall",
    )
)
#: Values of the surface's ``wall`` layer: a wall zone stops blocks, an outlet takes them off
#: the grid (:data:`landlab_mdslide.coupling.WALL`, :data:`~landlab_mdslide.coupling.OUTLET`)
WALL_ZONE, OUTLET_ZONE = 1.0, 2.0
# geom slots
G_MODE, G_A0, G_AX, G_AY, G_B0, G_BX, G_BY, G_OFF_X, G_OFF_Y, G_BOUNDED = range(10)

# columns of the per-record scalars
KE, PE, N_MOVING, N_STARTED, N_STOPPED, N_BROKEN, X_COM, Y_COM = range(8)
N_SCALARS = 8

#: Positions spread over more than this many list ranges mean the integration blew up.
MAX_SPREAD = 1e9
#: Blocks per task of the parallel passes: each task is one compiled call over a range of
#: blocks (the per-block helpers are inlined there, where numba's parfor pass cannot take
#: them), so a call's cost is spread over many blocks.
CHUNK = 512
#: Entries per block of the neighbour list's one-scan build (a block with more is listed by a
#: second scan): 16 take 64 bytes per block for the build's duration.
LIST_ROW = 16


# ------------------------------------------------------------------ zones of the surface


@njit(cache=True, inline="always", error_model="numpy")
def _geom_tuple(g):
    """Return the zone lookup as a tuple: values, not memory.

    The compiler then keeps its mode and coefficients in registers across loops that write
    arrays (as an array it reloads them and the branch on the mode stays in the loop: 5x
    slower static blocks).
    """
    return (g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9])


@njit(cache=True, inline="always", error_model="numpy")
def _raw_zone(x, y, geom):
    """Zone indices of point ``(x, y)``, unclamped (see ``geom`` in the module docstring)."""
    if geom[G_MODE] == 0.0:
        return (
            int(math.floor((x - geom[G_A0]) / geom[G_AX])),
            int(math.floor((y - geom[G_B0]) / geom[G_AX])),
        )
    return (
        int(math.floor(geom[G_A0] + geom[G_AX] * x + geom[G_AY] * y)) - int(geom[G_OFF_X]),
        int(math.floor(geom[G_B0] + geom[G_BX] * x + geom[G_BY] * y)) - int(geom[G_OFF_Y]),
    )


@njit(cache=True, inline="always", error_model="numpy")
def _zone(x, y, geom, nsx, nsy):
    ix, iy = _raw_zone(x, y, geom)
    return min(max(ix, 0), nsx - 1), min(max(iy, 0), nsy - 1)


@njit(cache=True, inline="always", error_model="numpy")
def _zone_length(geom):
    """Return the shortest move that can change a point's zone index (length)."""
    if geom[G_MODE] == 0.0:
        return geom[G_AX]
    return 1.0 / max(
        math.sqrt(geom[G_AX] ** 2 + geom[G_AY] ** 2), math.sqrt(geom[G_BX] ** 2 + geom[G_BY] ** 2)
    )


@njit(cache=True, inline="always", error_model="numpy")
def _near_edge(x, y, geom, nsx, nsy):
    """On a bounded surface: whether ``(x, y)`` lies in or beyond its outermost ring of zones."""
    if geom[G_BOUNDED] == 0.0:
        return False
    ix, iy = _raw_zone(x, y, geom)
    return ix < 1 or iy < 1 or ix > nsx - 2 or iy > nsy - 2


@njit(cache=True, inline="always", error_model="numpy")
def _zone_of(i, x, y, geom, surf):
    """Zone indices of block ``i`` on ``surf`` (clamped: see :func:`_zone`)."""
    return _zone(x[i], y[i], geom, surf.shape[0], surf.shape[1])


@njit(cache=True, inline="always", error_model="numpy")
def _is_wall(x, y, surf, geom):
    ix, iy = _zone(x, y, geom, surf.shape[0], surf.shape[1])
    return surf[ix, iy, WALL] == WALL_ZONE


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def zones_of(x, y, geom, nsx, nsy):
    """Clamped zone indices of many points: the lookup the kernels use, for Python callers."""
    ix = np.empty(x.size, np.int64)
    iy = np.empty(x.size, np.int64)
    for i in range(x.size):
        ix[i], iy[i] = _zone(x[i], y[i], geom, nsx, nsy)
    return ix, iy


# ------------------------------------------------------------------ one block's forces


@njit(cache=True, inline="always", error_model="numpy")
def _water(i, step, clock, blocks):
    return blocks[WATER_BASE, i] + (step - clock[1]) * blocks[WATER_RATE, i]


@njit(cache=True, inline="always", error_model="numpy")
def _decay(i, water, blocks):
    """Wetting factor of block ``i`` holding ``water`` (paper eqs. 3-4, :func:`wetting_decay`)."""
    return wetting_decay(water, blocks[WATER_REF, i])


@njit(cache=True, inline="always", error_model="numpy")
def _block_terms(i, water, decay, zone, vx, vy, fx, fy, blocks, surf):
    """Active force, static threshold and dynamic-friction deceleration of block ``i``.

    Paper eq. "condition": ``F_a = F_g + sum_j F_ij - mu v`` with ``F_g = m* g_t`` (eq. 1,
    ``m* = m + w``); threshold ``F_s + c' = m* g cos(alpha) mu_s,eff + c'`` (eq. 3 corrected,
    :func:`~landlab_mdslide.md.forces.wet_friction`, its exponential shared by both
    frictions); dynamic friction deceleration ``g cos(alpha) mu_d,eff`` (eq. 4 corrected: the
    paper drops ``g``; its direction is applied by :func:`_kick`), plus, for the Voellmy law
    of the grid component, the turbulent term ``g |v|^2 / (xi h)`` with the velocity ``(vx,
    vy)`` passed in (the half-step velocity). The zone's cohesion is scaled by the block's
    ``area`` (1 in paper mode, where cohesion is a force per block). ``decay`` is the
    wetting factor of ``water`` (:func:`_decay`), ``zone`` the block's (:func:`_zone_of`).
    """
    ix, iy = zone
    m_star = blocks[MASS, i] + water
    mu_s = friction_at(surf[ix, iy, MU_S], surf[ix, iy, MU_SLOW], decay)
    if blocks[MU_DYN_DRY, i] >= 0.0:  # the moving soil carries its own rheology
        mu_d = friction_at(blocks[MU_DYN_DRY, i], blocks[MU_DYN_WET, i], decay)
    else:
        mu_d = friction_at(surf[ix, iy, MU_D], surf[ix, iy, MU_DLOW], decay)
    g_normal = surf[ix, iy, G_NORMAL]
    drag = blocks[DRAG, i]
    fa_x = m_star * surf[ix, iy, G_X] + fx[i] - drag * vx
    fa_y = m_star * surf[ix, iy, G_Y] + fy[i] - drag * vy
    threshold = m_star * g_normal * mu_s + surf[ix, iy, COHESION] * blocks[AREA, i]
    a_friction = g_normal * mu_d + blocks[TURBULENCE, i] * (vx * vx + vy * vy)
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
def _surely_stable(i, water, zone, fx, fy, blocks, surf):
    """Tell whether static block ``i`` holds whatever its wetting: ``|F_a| < F_s,min + c'``.

    The threshold is at least ``m* g cos(alpha) mu_floor + c'``
    (:func:`~landlab_mdslide.md.forces.friction_floor`); a block below that needs no
    exponential to know it stays put. Exact: it says yes only where :func:`_loaded` would say
    no (the same ``F_a``, a threshold no larger).
    """
    ix, iy = zone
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
def _drift_by_walls(x0, y0, vx, vy, dt, surf, geom, max_move):
    """Drift ``x += dt v'`` from ``(x0, y0)`` that never ends in, or crosses, a wall zone.

    The move is cut into sub-moves of at most ``max_move`` (half a zone), each checked: where
    one would end in a wall, the block moves along the one plane axis that stays clear (the
    other velocity component is lost: an inelastic wall), or stays put with no velocity.
    Returns the new position and velocity.
    """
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
        if _is_wall(nx_, ny_, surf, geom):
            if not _is_wall(nx_, py, surf, geom):
                ny_ = py
                vy, sy = 0.0, 0.0
            elif not _is_wall(px, ny_, surf, geom):
                nx_ = px
                vx, sx = 0.0, 0.0
            else:
                return px, py, 0.0, 0.0
        px, py = nx_, ny_
    return px, py, vx, vy


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _walls_near(surf, geom, reach):
    """Per zone, 1 where a wall zone is among it and its 8 neighbours (uint8, ``nx, ny``).

    From a zone marked 0 no move shorter than the zone length reaches a wall (each zone index
    changes by one at most, clamped or not), so a block there skips its wall checks, with the
    same result. ``reach`` is the longest move the caller checks that way: when it is not
    shorter than the zone length every zone is marked 1 (always check).
    """
    nsx, nsy = surf.shape[0], surf.shape[1]
    if reach >= _zone_length(geom):
        return np.ones((nsx, nsy), np.uint8)
    near = np.zeros((nsx, nsy), np.uint8)
    for ix in range(nsx):
        for iy in range(nsy):
            if surf[ix, iy, WALL] == WALL_ZONE:
                near[max(ix - 1, 0) : ix + 2, max(iy - 1, 0) : iy + 2] = 1
    return near


@njit(cache=True, inline="always", error_model="numpy")
def _pair_terms(fparams):
    """Return the pair law's constants: spacing, k, b, cutoff, bond limits, contact range."""
    r_cut = fparams[CUTOFF] * (1.0 + CUTOFF_TOLERANCE)
    r_contact = r_cut if fparams[CONTACT_ATTRACTION] != 0.0 else fparams[SPACING]
    return (
        fparams[SPACING],
        fparams[STIFFNESS],
        fparams[EXPONENT],
        r_cut,
        r_cut / fparams[SPACING],
        fparams[BOND_RULE] != 0.0,
        fparams[BREAK_FORCE],
        fparams[MIN_DISTANCE],
        r_contact,
        fparams[CONTACT_DAMPING],
    )


@njit(cache=True, inline="always", error_model="numpy")
def _dashpot(i, j, dx, dy, r, vx, vy, kscale, mass, spacing, k, zeta):
    """Return the normal dashpot of a bond or pressed contact, per unit of ``(dx, dy)``.

    ``f = -2 zeta sqrt(k_ij / R  m_eff) v_n`` along the pair, with ``k_ij / R`` the pair's
    linear stiffness at rest, ``m_eff = m_i m_j / (m_i + m_j)`` and ``v_n`` the normal
    relative velocity (the half-step one): the damping of a soft-sphere DEM contact, ratio
    ``zeta = contact_damping`` (0 in paper mode). Opposite for the two blocks, so it
    conserves momentum while it dissipates energy.
    """
    v_n = ((vx[i] - vx[j]) * dx + (vy[i] - vy[j]) * dy) / r
    m_eff = mass[i] * mass[j] / (mass[i] + mass[j])
    c = 2.0 * zeta * math.sqrt(k * min(kscale[i], kscale[j]) / spacing * m_eff)
    return -c * v_n / r


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def bond_forces_range(lo, hi, x, y, vx, vy, blocks, bonds, fparams, fb_x, fb_y):
    """Force of bonds ``lo:hi`` on their lower block into ``fb_x, fb_y``.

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
    soft as it is light); with ``contact_damping`` each intact bond adds :func:`_dashpot`.
    Each bond is computed once, by itself, so the pass runs in any order. Returns ``(broken,
    m)``: bonds broken, and the first bond whose blocks are closer than ``min_distance`` (-1:
    none; the caller stops the run there).
    """
    kscale, mass = blocks[STIFFNESS_SCALE], blocks[MASS]  # views made here: see _noalias
    b = fparams[EXPONENT]
    damped = fparams[CONTACT_DAMPING] > 0.0
    # the 2-1 law, damped (the grid component) or not (the paper), gets loops of its own
    # with the law's branches folded away
    if b == 1.0 and damped:
        return _bond_loop(
            lo, hi, x, y, vx, vy, kscale, mass, bonds, fparams, fb_x, fb_y, 1.0, True
        )
    if b == 1.0:
        return _bond_loop(
            lo, hi, x, y, vx, vy, kscale, mass, bonds, fparams, fb_x, fb_y, 1.0, False
        )
    return _bond_loop(lo, hi, x, y, vx, vy, kscale, mass, bonds, fparams, fb_x, fb_y, b, damped)


@njit(cache=True, inline="always", error_model="numpy")
def _bond_loop(lo, hi, x, y, vx, vy, kscale, mass, bonds, fparams, fb_x, fb_y, b, damped):
    """Run the loop of :func:`bond_forces_range` for pair-law exponent ``b`` and ``damped``."""
    bond_i, bond_j, rest_kind, bond_alive = bonds.i, bonds.j, bonds.rest_kind, bonds.alive
    rest_table = bonds.rest_table
    spacing, k, _, r_cut, stretch_max, cutoff_rule, break_force, r_min, r_contact, zeta = (
        _pair_terms(fparams)
    )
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
        dash = _dashpot(i, j, dx, dy, r, vx, vy, kscale, mass, spacing, k, zeta) if damped else 0.0
        # a broken pair the contact list does not hold yet is a contact here, with the law
        # of pair_forces_range's contacts written out again (a shared helper made the
        # contacts' loop 15 % slower; the two are held to the same bits by a test), so a
        # break needs no list rebuild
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
def pair_forces_range(
    lo, hi, x, y, vx, vy, fx, fy, blocks, bonds, nbr_ptr, nbr_j, fparams, fb_x, fb_y
):
    """Sum the pair forces on blocks ``lo:hi`` into ``fx, fy``: bonds, then contacts.

    A block's bonds' forces come from :func:`bond_forces_range` (to higher blocks, then to
    lower ones).

    Contacts interact at rest length ``spacing`` within the inclusive ``cutoff`` (or, when
    ``contact_attraction`` is 0, only while closer than ``spacing``: repulsive contacts),
    with the smaller stiffness scale of the two blocks, and with ``contact_damping`` a
    :func:`_dashpot` while pressed. Each block sums its own pairs in a fixed order, so its
    force does not depend on which blocks were computed first, and a pair's two forces are
    exactly opposite. Returns ``(i, j)``: the first block ``i`` closer than
    ``min_distance`` to a block ``j`` (-1, -1: none; the pass stops there).
    """
    out_ptr, in_ptr, in_id = bonds.out_ptr, bonds.in_ptr, bonds.in_id
    kscale, mass = blocks[STIFFNESS_SCALE], blocks[MASS]
    spacing, k, b, r_cut, stretch_max, cutoff_rule, break_force, r_min, r_contact, zeta = (
        _pair_terms(fparams)
    )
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
                f += _dashpot(i, j, dx, dy, r, vx, vy, kscale, mass, spacing, k, zeta)
            gx += f * dx
            gy += f * dy
        fx[i] = gx
        fy[i] = gy
    return -1, -1


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def pair_forces(x, y, vx, vy, fx, fy, blocks, bonds, nbr_ptr, nbr_j, fparams, info):
    """Pair forces of all blocks into ``fx, fy`` (bonds, then gathered per block), one pass.

    Returns the number of bonds broken, or -1 when two blocks came closer than
    ``min_distance`` (``info[2:]`` names them).
    """
    fb_x = np.empty(bonds.i.size)
    fb_y = np.empty(bonds.i.size)
    broken, m = bond_forces_range(0, fb_x.size, x, y, vx, vy, blocks, bonds, fparams, fb_x, fb_y)
    if m >= 0:
        info[2], info[3] = bonds.i[m], bonds.j[m]
        return -1
    i, j = pair_forces_range(
        0, x.size, x, y, vx, vy, fx, fy, blocks, bonds, nbr_ptr, nbr_j, fparams, fb_x, fb_y
    )
    if i >= 0:
        info[2], info[3] = i, j
        return -1
    return broken


# ------------------------------------------------------------------ neighbour list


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


def _neighbour_counts(x, y, r_max, ncy, order, skeys, starts, bonds, nbr_ptr, nbr_j, fill):
    """One pass over the blocks: count each one's list, and write it when ``fill`` is set.

    Block ``order[a]`` scans the sorted blocks from ``starts[c, a]`` while their key is in
    its 3 x 3 neighbourhood, column by column, so its list comes in a fixed order. ``nbr_j``
    is the list itself (``fill`` 1: ``nbr_ptr`` holds the starts already) or a scratch of
    :data:`LIST_ROW` entries per block (``fill`` 2: ``nbr_j[i * LIST_ROW:]``, the first
    ``LIST_ROW`` entries of block ``i``, while the counts go to ``nbr_ptr[i + 1]``).
    """
    n = x.size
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
                bonded = False  # an intact bond? (written out: see _forces_and_update_chunk)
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
    starts = _column_starts(skeys, ncy)
    # one scan into rows of LIST_ROW entries, packed after; a second scan only if a row spills
    rows = np.empty(n * LIST_ROW, dtype=np.int32)
    _neighbour_counts(x, y, r_max, ncy, order, skeys, starts, bonds, nbr_ptr, rows, 2)
    spilled = False
    for i in range(n):
        spilled = spilled or nbr_ptr[i + 1] > LIST_ROW
        nbr_ptr[i + 1] += nbr_ptr[i]
    count = nbr_ptr[n]
    if count > nbr_j.size:
        nbr_j = np.empty(int(1.5 * count) + 16, dtype=np.int32)
    if spilled:
        _neighbour_counts(x, y, r_max, ncy, order, skeys, starts, bonds, nbr_ptr, nbr_j, 1)
    else:
        for i in range(n):
            for s in range(nbr_ptr[i + 1] - nbr_ptr[i]):
                nbr_j[nbr_ptr[i] + s] = rows[i * LIST_ROW + s]
    bond_alive = bonds.alive
    for m in range(bond_alive.size):  # the list now holds the pairs broken since the last
        if bond_alive[m] == BOND_UNLISTED:
            bond_alive[m] = BOND_BROKEN
    return nbr_j, count, True


# ------------------------------------------------------------------ energy, loads, records


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def potential_energy(x, y, kscale, bonds, nbr_ptr, nbr_j, fparams):
    """Total pair energy: intact bonds about their rest length, other pairs in contact."""
    bond_i, bond_j, rest_kind, bond_alive = bonds.i, bonds.j, bonds.rest_kind, bonds.alive
    rest_table = bonds.rest_table
    spacing, k, b = fparams[SPACING], fparams[STIFFNESS], fparams[EXPONENT]
    r_cut = fparams[CUTOFF] * (1.0 + CUTOFF_TOLERANCE)
    if fparams[CONTACT_ATTRACTION] == 0.0:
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
def block_loads(clock, x, y, vx, vy, fx, fy, blocks, surf, geom, out_force, out_threshold):
    """Per block, ``|F_a|`` and the static threshold ``F_s + c'`` of the current state."""
    for i in range(x.size):
        w = _water(i, clock[0], clock, blocks)
        _, fa_x, fa_y, threshold, _ = _block_terms(
            i, w, _decay(i, w, blocks), _zone_of(i, x, y, geom, surf), vx[i], vy[i], fx, fy,
            blocks, surf,
        )  # fmt: skip
        out_force[i] = _norm(fa_x, fa_y)
        out_threshold[i] = threshold


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _write_record(step, energy, kin, blocks, clock, counters, record_every, records):
    """Write the record row of ``step`` (one every ``record_every`` steps since the run's start).

    ``energy`` is the pair energy now (:func:`potential_energy`).
    """
    x, y, vx, vy, moving = kin.x, kin.y, kin.vx, kin.vy, kin.moving_flags
    row = (step - clock[2]) // record_every - 1
    rec_x, rec_y, rec_vx, rec_vy, rec_moving, rec_scalar = records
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


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _trigger_search_terms(i, x, y, fx, fy, blocks, surf, geom):
    """Return the per-block constants of the skip's search.

    They are the margin's rate bound per step
    (:func:`~landlab_mdslide.md.forces.margin_rate_bound`), |g_t|, g_n, the friction floor,
    |P| and c' (see :func:`next_trigger_step`).
    """
    ix, iy = _zone(x[i], y[i], geom, surf.shape[0], surf.shape[1])
    g_t = _norm(surf[ix, iy, G_X], surf[ix, iy, G_Y])
    g_n = surf[ix, iy, G_NORMAL]
    mu_dry, mu_wet = surf[ix, iy, MU_S], surf[ix, iy, MU_SLOW]
    rate = margin_rate_bound(
        blocks[WATER_RATE, i], blocks[MASS, i], blocks[WATER_REF, i], mu_dry, mu_wet, g_t, g_n
    )
    mu_floor = friction_floor(mu_dry, mu_wet)
    return rate, g_t, g_n, mu_floor, _norm(fx[i], fy[i]), surf[ix, iy, COHESION] * blocks[AREA, i]


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def next_trigger_step(step, step_end, clock, x, y, fx, fy, blocks, surf, geom):
    """First step in ``(step, step_end]`` at which a static block would start to move.

    Used while every block is static: positions and pair forces are then frozen, so a block's
    stability margin ``|F_a| - (F_s + c')`` depends on its water only. The search advances
    conservatively with a bound of the margin's rise per step
    (:func:`~landlab_mdslide.md.forces.margin_rate_bound`), so it never steps over a
    crossing, and decides with the very test the stepping uses (:func:`_loaded`), so both
    agree on the step. Blocks are searched in the order of their first bound, and the search
    stops once that bound passes the best step found. Returns ``step_end + 1`` when no block
    triggers.
    """
    geom = _geom_tuple(geom)
    n = x.size
    first = np.empty(n, dtype=np.int64)
    for i in range(n):  # a lower bound on each block's trigger step
        rate = _trigger_search_terms(i, x, y, fx, fy, blocks, surf, geom)[0]
        w = _water(i, step + 1, clock, blocks)
        m_star, fa_x, fa_y, threshold, _ = _block_terms(
            i, w, _decay(i, w, blocks), _zone_of(i, x, y, geom, surf), 0.0, 0.0, fx, fy,
            blocks, surf,
        )  # fmt: skip
        if _loaded(fa_x, fa_y, threshold):
            first[i] = step + 1
        elif rate == 0.0:
            first[i] = step_end + 1
        else:
            jump = max(_norm(fa_x, fa_y) - threshold, -1e300) / -rate
            first[i] = step + 1 + int(min(max(jump, 0.0), float(step_end - step)))
    best = step_end + 1
    for i in np.argsort(first, kind="mergesort"):
        if first[i] >= best:
            break
        rate, g_t, g_n, mu_floor, p_mag, cohesion = _trigger_search_terms(
            i, x, y, fx, fy, blocks, surf, geom
        )
        zone = _zone_of(i, x, y, geom, surf)
        k = first[i]
        while k < best:
            w = _water(i, k, clock, blocks)
            m_star, fa_x, fa_y, threshold, _ = _block_terms(
                i, w, _decay(i, w, blocks), zone, 0.0, 0.0, fx, fy, blocks, surf
            )
            if _loaded(fa_x, fa_y, threshold):
                best = k
                break
            if rate == 0.0:
                break
            # the margin is bounded above by m*(|g_t| - g_n mu_floor) + |P| - c', which only
            # falls with wetting when |g_t| <= g_n mu_floor: then a negative bound is final
            if g_t <= g_n * mu_floor and m_star * (g_t - g_n * mu_floor) + p_mag - cohesion < 0.0:
                break
            margin = _norm(fa_x, fa_y) - threshold  # < 0 up to round-off: the jump's size
            jump = max(-margin, 0.0) / rate
            if jump >= best - k:
                break
            k += max(1, int(jump))
    return best


# ------------------------------------------------------------------ the step's passes


def _edge_pass(moving, x, y, geom, nsx, nsy):
    """Lowest moving block in or beyond a bounded surface's outermost ring (``n``: none)."""
    n = x.size
    first = n
    for i in prange(n):
        if moving[i] and _near_edge(x[i], y[i], geom, nsx, nsy):
            first = min(first, i)
    return first


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _kick_drift_chunk(lo, hi, kin, vhx, vhy, fparams, surf, geom, walls, near, max_move):
    """Half kick and drift of blocks ``lo:hi`` that move (static ones: ``v' = 0``).

    Returns the longest move squared, the box of the moves ``(min dx, max dx, min dy, max
    dy)``, static blocks' zero moves included, and the lowest block whose position is not
    finite (``n``: none).
    """
    x, y, vx, vy, moving = kin.x, kin.y, kin.vx, kin.vy, kin.moving_flags
    ax, ay, afr = kin.ax, kin.ay, kin.afr
    n = x.size
    dt = fparams[DT]
    h = 0.5 * dt
    v_d = fparams[V_THRESHOLD]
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
                near[_zone(x0, y0, geom, nsx, nsy)] != 0 or _norm(dt * ux, dt * uy) > max_move
            ):
                nx_, ny_, ux, uy = _drift_by_walls(x0, y0, ux, uy, dt, surf, geom, max_move)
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


def _kick_drift(kin, vhx, vhy, fparams, surf, geom, walls, near, max_move):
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
        move2, cx_lo, cx_hi, cy_lo, cy_hi, first_bad = _kick_drift_chunk(
            c * CHUNK, min(n, (c + 1) * CHUNK), kin, vhx, vhy, fparams, surf, geom, walls, near,
            max_move,
        )  # fmt: skip
        longest2 = max(longest2, move2)
        dx_lo = min(dx_lo, cx_lo)
        dx_hi = max(dx_hi, cx_hi)
        dy_lo = min(dy_lo, cy_lo)
        dy_hi = max(dy_hi, cy_hi)
        bad = min(bad, first_bad)
    spread = 0.5 * math.sqrt((dx_hi - dx_lo) ** 2 + (dy_hi - dy_lo) ** 2)
    return min(math.sqrt(longest2), spread), bad


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _forces_and_update_chunk(
    lo,
    hi,
    step,
    clock,
    recompute,
    kin,
    vhx,
    vhy,
    blocks,
    surf,
    geom,
    bonds,
    nbr_ptr,
    nbr_j,
    fparams,
    walls,
    near,
    fb_x,
    fb_y,
):
    """Pair forces (when anything moved) and stick/slip of blocks ``lo:hi`` at ``step``.

    Per block, the active force with the half-step velocity in the viscous term and the water
    of ``step``; a static block whose ``|F_a|`` reaches ``F_s + c'`` starts to move (paper eq.
    "condition"), a moving one gets the second half kick and sticks again when ``|v| < v_d``
    while ``|F_a| < F_s + c'``. Returns ``(started, stopped, close, bad)``: counts, and the
    lowest block closer than ``min_distance`` to another, and the lowest with a non-finite
    velocity (``n``: none).
    """
    x, y, vx, vy, ax, ay, afr = kin.x, kin.y, kin.vx, kin.vy, kin.ax, kin.ay, kin.afr
    fx, fy, moving, trigger_step = kin.fx, kin.fy, kin.moving_flags, kin.trigger_step
    n = x.size
    h = 0.5 * fparams[DT]
    v_d = fparams[V_THRESHOLD]
    probe = 0.5 * fparams[SKIN]  # a wall this close takes the force pushing into it
    started = 0
    stopped = 0
    close = n
    bad = n
    last_water, last_ref, decay = math.nan, math.nan, 1.0
    if recompute:
        first, _ = pair_forces_range(
            lo,
            hi,
            x,
            y,
            vhx,
            vhy,
            fx,
            fy,
            blocks,
            bonds,
            nbr_ptr,
            nbr_j,
            fparams,
            fb_x,
            fb_y,
        )
        if first >= 0:
            return 0, 0, first, n
    for i in range(np.uint64(lo), np.uint64(hi)):  # unsigned: see bond_forces_range
        # written out: numba's inlining of a helper here compiles to a loop several times
        # slower (measured), as it does for the pair loops above
        w = _water(i, step, clock, blocks)
        zone = _zone_of(i, x, y, geom, surf)
        if not moving[i] and _surely_stable(i, w, zone, fx, fy, blocks, surf):
            continue  # stays static; its a and a_fric are set when it triggers
        if walls and surf[zone[0], zone[1], WALL] == OUTLET_ZONE:
            if moving[i]:  # an outlet: the block has left the grid, it stops for good
                vx[i] = 0.0
                vy[i] = 0.0
                moving[i] = 0
                stopped += 1
            continue
        w_ref = blocks[WATER_REF, i]
        if w != last_water or w_ref != last_ref:  # blocks in a row share their water: one
            last_water, last_ref, decay = w, w_ref, _decay(i, w, blocks)  # exp for all
        m_star, fa_x, fa_y, threshold, a_fric = _block_terms(
            i, w, decay, zone, vhx[i], vhy[i], fx, fy, blocks, surf
        )
        if walls and near[zone] != 0:
            if fa_x != 0.0 and _is_wall(x[i] + math.copysign(probe, fa_x), y[i], surf, geom):
                fa_x = 0.0
            if fa_y != 0.0 and _is_wall(x[i], y[i] + math.copysign(probe, fa_y), surf, geom):
                fa_y = 0.0
        inv_m = 1.0 / m_star
        a_x = fa_x * inv_m
        a_y = fa_y * inv_m
        ax[i] = a_x
        ay[i] = a_y
        afr[i] = a_fric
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
        vx[i] = nvx
        vy[i] = nvy
        if not (math.isfinite(nvx) and math.isfinite(nvy)):
            bad = min(bad, np.int64(i))
    return started, stopped, close, bad


def _forces_and_update(
    step, clock, recompute, kin, vhx, vhy, blocks, surf, geom, bonds, nbr_ptr, nbr_j, fparams,
    walls, near, fb_x, fb_y,
):  # fmt: skip
    """Pass 3: pair forces and stick/slip of every block, in chunks (see :data:`CHUNK`).

    When anything moved, the bonds' forces first (:func:`bond_forces_range`, each bond once),
    then per block its pair force gathered and its stick/slip. Returns ``(started, stopped,
    broken, close, bad)``: counts, and the lowest block closer than ``min_distance`` to
    another, and the lowest with a non-finite velocity (``n``: none).
    """
    x, y = kin.x, kin.y
    n = x.size
    n_bonds = fb_x.size
    broken = 0
    close_bond = n_bonds
    if recompute:
        for c in prange((n_bonds + CHUNK - 1) // CHUNK):
            count, m = bond_forces_range(
                c * CHUNK, min(n_bonds, (c + 1) * CHUNK), x, y, vhx, vhy, blocks, bonds,
                fparams, fb_x, fb_y,
            )  # fmt: skip
            broken += count
            close_bond = min(close_bond, n_bonds if m < 0 else m)
    if close_bond < n_bonds:
        return 0, 0, broken, bonds.i[close_bond], n
    started = 0
    stopped = 0
    close = n
    bad = n
    for c in prange((n + CHUNK - 1) // CHUNK):
        counts = _forces_and_update_chunk(
            c * CHUNK, min(n, (c + 1) * CHUNK), step, clock, recompute, kin, vhx, vhy, blocks,
            surf, geom, bonds, nbr_ptr, nbr_j, fparams, walls, near, fb_x, fb_y,
        )  # fmt: skip
        started += counts[0]
        stopped += counts[1]
        close = min(close, counts[2])
        bad = min(bad, counts[3])
    return started, stopped, broken, close, bad


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _skip_quiet_steps(step_end, kin, blocks, surf, geom, bonds, nbr_ptr, nbr_j, fparams, clock,
                      counters, record_every, records):  # fmt: skip
    """Move the clock to the step before the next trigger, or to ``step_end`` (quiescent skip).

    Only while every block is static (positions and forces frozen); the records the clock
    passes get the unchanged state. Returns the step the clock is at.
    """
    step = clock[0]
    trigger = next_trigger_step(step, step_end, clock, kin.x, kin.y, kin.fx, kin.fy, blocks, surf,
                                geom)  # fmt: skip
    target = min(trigger - 1, step_end)
    if target <= step:
        return step
    first = step + 1 + (-(step + 1 - clock[2])) % record_every
    if first <= target:  # frozen: the same energy in each row
        energy = potential_energy(
            kin.x, kin.y, blocks[STIFFNESS_SCALE], bonds, nbr_ptr, nbr_j, fparams
        )
        for s in range(first, target + 1, record_every):
            _write_record(s, energy, kin, blocks, clock, counters, record_every, records)
    clock[0] = target
    return target


def advance(
    step_end, kin, blocks, surf, geom, bonds, ledger, fparams, record_every, records,
    quiescent_skip, info,
):  # fmt: skip
    """Advance the blocks from ``clock[0]`` to ``step_end`` (velocity Verlet, stick/slip).

    ``kin`` is the :class:`~landlab_mdslide.md.arrays.Kinematics`, ``bonds`` the
    :class:`~landlab_mdslide.md.arrays.Bonds`, ``ledger`` the
    :class:`~landlab_mdslide.md.arrays.Ledger`; ``records`` is ``(x, y, vx, vy, moving,
    scalars)``, one row per ``record_every`` steps. One step, ``n -> n+1`` (see the module
    docstring for the passes):

    1. ``v' = v + dt/2 a`` and ``x += dt v'`` (:func:`_kick_drift`);
    2. the Verlet list, rebuilt when a block may have moved half the skin since it was built;
    3. pair forces at the new positions, stick/slip and the second half kick
       (:func:`_forces_and_update`); bonds past their limit break.

    While every block is static and ``quiescent_skip`` is set, the clock jumps to the step
    before the next trigger (:func:`_skip_quiet_steps`). Returns ``(status, nbr_j)``:
    ``nbr_j`` is a larger array than ``ledger.nbr_j`` when the list grew (the caller keeps
    it). On an error ``info`` says where.
    """
    clock, counters, nlist, drift, nbr_ptr = (
        ledger.clock, ledger.counters, ledger.nlist, ledger.drift, ledger.nbr_ptr
    )  # fmt: skip
    nbr_j = ledger.nbr_j  # replaced by a larger one when the list grows: read only this
    half_skin = 0.5 * fparams[SKIN]
    r_list = fparams[CUTOFF] * (1.0 + CUTOFF_TOLERANCE) + fparams[SKIN]
    n = kin.x.size
    nsx, nsy = surf.shape[0], surf.shape[1]
    geom = _geom_tuple(geom)
    walls = surf[:, :, WALL].max() > 0.0  # walls (1) or outlets (2) somewhere
    max_move = 0.5 * _zone_length(geom)
    # zones with no wall within a probe or a sub-move skip the wall checks
    near = _walls_near(surf, geom, max(0.5 * fparams[SKIN], max_move))
    damped = fparams[CONTACT_DAMPING] > 0.0
    vhx = np.zeros(n)  # half-step velocities: the first kick makes them from v and a
    vhy = np.zeros(n)
    fb_x = np.empty(bonds.i.size)  # each bond's force on its lower block, this step
    fb_y = np.empty(bonds.i.size)
    while clock[0] < step_end:
        # a pending list rebuild may change the frozen forces: take one plain step first
        if quiescent_skip and counters[0] == 0 and not nlist[1]:
            skipped_to = _skip_quiet_steps(
                step_end, kin, blocks, surf, geom, bonds, nbr_ptr, nbr_j, fparams, clock,
                counters, record_every, records,
            )  # fmt: skip
            if skipped_to >= step_end:
                continue
        step = clock[0]  # the next step is the trigger: taken without searching again

        # 1. kick and drift; nothing of this step is done when a block reaches the edge
        drifted = counters[0] > 0
        if drifted:
            if geom[G_BOUNDED] != 0.0:
                edge = _edge_pass(kin.moving_flags, kin.x, kin.y, geom, nsx, nsy)
                if edge < n:
                    info[0], info[1], info[2], info[3] = AT_EDGE, step, edge, -1
                    return AT_EDGE, nbr_j
            relative_move, bad = _kick_drift(
                kin, vhx, vhy, fparams, surf, geom, walls, near, max_move
            )
            if bad < n:
                info[0], info[1], info[2], info[3] = NOT_FINITE, step + 1, bad, -1
                return NOT_FINITE, nbr_j
            # |d_i - C| <= drift for a common shift C, so a pair's distance has changed by at
            # most 2 drift since the list was built: it holds while that is within the skin
            drift[0] += relative_move
        elif nlist[1]:
            vhx[:] = 0.0  # blocks that stopped last step keep no dashpot velocity
            vhy[:] = 0.0

        # 2. the neighbour list, after the drift: any speed is fine
        rebuilt = bool(nlist[1]) or drift[0] > half_skin
        if rebuilt:
            nbr_j, count, ok = _build_neighbours(kin.x, kin.y, r_list, bonds, nbr_ptr, nbr_j)
            if not ok:
                info[0], info[1], info[2], info[3] = TOO_SPREAD, step + 1, -1, -1
                return TOO_SPREAD, nbr_j
            nlist[0] = count
            nlist[1] = 0
            drift[0] = 0.0

        # 3. pair forces (unchanged, bit for bit, when nothing moved and the list is the same),
        # stick/slip and the second half kick
        step += 1
        clock[0] = step
        started, stopped, broken, close, bad = _forces_and_update(
            step, clock, drifted or rebuilt, kin, vhx, vhy, blocks, surf, geom, bonds, nbr_ptr,
            nbr_j, fparams, walls, near, fb_x, fb_y,
        )  # fmt: skip
        counters[3] += broken  # broken bonds are contacts of the bond pass: no rebuild
        if close < n:
            info[0], info[1], info[2] = TOO_CLOSE, step, close
            info[3] = _close_partner(close, kin.x, kin.y, bonds, nbr_ptr, nbr_j, fparams)
            return TOO_CLOSE, nbr_j
        if bad < n:
            info[0], info[1], info[2], info[3] = NOT_FINITE, step, bad, -1
            return NOT_FINITE, nbr_j
        counters[0] += started - stopped
        counters[1] += started
        counters[2] += stopped
        if damped and stopped > 0 and counters[0] == 0:
            nlist[1] = 1  # drop the dashpots before a quiet spell freezes the forces

        if (step - clock[2]) % record_every == 0:
            energy = potential_energy(
                kin.x, kin.y, blocks[STIFFNESS_SCALE], bonds, nbr_ptr, nbr_j, fparams
            )
            _write_record(step, energy, kin, blocks, clock, counters, record_every, records)
    info[0] = OK
    return OK, nbr_j


@njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler)
def _close_partner(i, x, y, bonds, nbr_ptr, nbr_j, fparams):
    """Return the block that came closer than ``min_distance`` to block ``i`` (-1: none)."""
    bond_i, bond_j, bond_alive = bonds.i, bonds.j, bonds.alive
    out_ptr, in_ptr, in_id = bonds.out_ptr, bonds.in_ptr, bonds.in_id
    r_min = fparams[MIN_DISTANCE]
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
def prime(kin, blocks, surf, geom, bonds, ledger, fparams, info):
    """Compute the forces and accelerations of the current state (before the first step).

    Bonds stretched past their limit break here, and are counted.
    """
    x, y, vx, vy, ax, ay, afr = kin.x, kin.y, kin.vx, kin.vy, kin.ax, kin.ay, kin.afr
    fx, fy, clock = kin.fx, kin.fy, ledger.clock
    broken = pair_forces(
        x, y, vx, vy, fx, fy, blocks, bonds, ledger.nbr_ptr, ledger.nbr_j, fparams, info
    )
    if broken < 0:
        info[0], info[1] = TOO_CLOSE, clock[0]
        return TOO_CLOSE
    if broken > 0:
        ledger.nlist[1] = 1
        ledger.counters[3] += broken
    geom = _geom_tuple(geom)
    for i in range(x.size):
        w = _water(i, clock[0], clock, blocks)
        m_star, fa_x, fa_y, _, a_fric = _block_terms(
            i, w, _decay(i, w, blocks), _zone_of(i, x, y, geom, surf), vx[i], vy[i], fx, fy,
            blocks, surf,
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


_PASSES = (_cell_keys, _neighbour_counts, _edge_pass, _kick_drift, _forces_and_update)


def _build(suffix, parallel):
    """Compile the step's passes, with ``prange`` parallel or not, and the drivers over them."""
    namespace = dict(globals())  # the drivers find the passes of this build by their names
    if not parallel:
        namespace["prange"] = range
    for py_func in _PASSES:
        namespace[py_func.__name__] = _compile(py_func, namespace, suffix, parallel)
    namespace["_build_neighbours"] = _compile(_build_neighbours, namespace, suffix, False, False)
    return _compile(advance, namespace, suffix, False, False), namespace["_build_neighbours"]


advance_serial, build_neighbours = _build("serial", False)
advance_parallel, build_neighbours_parallel = _build("parallel", True)
