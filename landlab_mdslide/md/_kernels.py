"""Compiled loops of the block model. Plain arrays in, arrays mutated in place.

Nothing here validates or allocates per step: :class:`~landlab_mdslide.md.model.BlockModel`
owns the arrays, checks its inputs and turns the status codes returned here into exceptions.

Layout of the small bookkeeping arrays (all int64 unless noted):

``clock``     ``[step, water_step_base, run_start]``
``counters``  ``[n_moving, n_started, n_stopped, n_broken]`` (started/stopped since last record)
``nlist``     ``[n_pairs, rebuild_requested]``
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

import numpy as np
from numba import njit

from .forces import pair_energy, pair_force
from .parameters import CUTOFF_TOLERANCE

OK, PAIR_OVERFLOW, TOO_CLOSE, NOT_FINITE, STEP_TOO_LONG, AT_EDGE = 0, 1, 2, 3, 4, 5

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
# surface layers (see surface.LAYERS)
WALL = 8
# geom slots
G_MODE, G_A0, G_AX, G_AY, G_B0, G_BX, G_BY, G_OFF_X, G_OFF_Y, G_BOUNDED = range(10)
N_GEOM = 10

# columns of the per-record scalars
KE, PE, N_MOVING, N_STARTED, N_STOPPED, N_BROKEN, X_COM, Y_COM = range(8)
N_SCALARS = 8

_INV_E = math.exp(-1.0)


@njit(cache=True, inline="always")
def _geom_tuple(g):
    """Return the zone lookup as a tuple: values, not memory.

    The compiler then keeps its mode and coefficients in registers across loops that write
    arrays (as an array it reloads them and the branch on the mode stays in the loop: 5x
    slower static blocks).
    """
    return (g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9])


@njit(cache=True, inline="always")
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


@njit(cache=True, inline="always")
def _zone(x, y, geom, nsx, nsy):
    ix, iy = _raw_zone(x, y, geom)
    return min(max(ix, 0), nsx - 1), min(max(iy, 0), nsy - 1)


@njit(cache=True, inline="always")
def _near_edge(x, y, geom, nsx, nsy):
    """On a bounded surface: whether ``(x, y)`` lies in or beyond its outermost ring of zones."""
    if geom[G_BOUNDED] == 0.0:
        return False
    ix, iy = _raw_zone(x, y, geom)
    return ix < 1 or iy < 1 or ix > nsx - 2 or iy > nsy - 2


@njit(cache=True, inline="always")
def _is_wall(x, y, surf, geom):
    ix, iy = _zone(x, y, geom, surf.shape[1], surf.shape[2])
    return surf[WALL, ix, iy] == 1.0


@njit(cache=True, inline="always")
def _is_outlet(x, y, surf, geom):
    ix, iy = _zone(x, y, geom, surf.shape[1], surf.shape[2])
    return surf[WALL, ix, iy] == 2.0


@njit(cache=True)
def zones_of(x, y, geom, nsx, nsy):
    """Clamped zone indices of many points: the lookup the kernels use, for Python callers."""
    ix = np.empty(x.size, np.int64)
    iy = np.empty(x.size, np.int64)
    for i in range(x.size):
        ix[i], iy[i] = _zone(x[i], y[i], geom, nsx, nsy)
    return ix, iy


@njit(cache=True, inline="always")
def _water(i, step, clock, blocks):
    return blocks[WATER_BASE, i] + (step - clock[1]) * blocks[WATER_RATE, i]


@njit(cache=True, inline="always")
def _block_terms(i, water, x, y, vx, vy, fx, fy, blocks, surf, geom):
    """Active force, static threshold and dynamic-friction deceleration of block ``i``.

    Paper eq. "condition": ``F_a = F_g + sum_j F_ij - mu v`` with ``F_g = m* g_t`` (eq. 1,
    ``m* = m + w``); threshold ``F_s + c' = m* g cos(alpha) mu_s,eff + c'`` (eq. 3 corrected,
    :func:`~landlab_mdslide.md.forces.wet_friction` written out to share its exponential);
    dynamic friction deceleration ``g cos(alpha) mu_d,eff`` (eq. 4 corrected: the paper drops
    ``g``; its direction is applied by :func:`_kick`), plus, for the Voellmy law of the grid
    component, the turbulent term ``g |v|^2 / (xi h)`` with the velocity ``(vx, vy)`` passed
    in (the half-step velocity). The zone's cohesion is scaled by the block's ``area`` (1 in
    paper mode, where cohesion is a force per block).
    """
    ix, iy = _zone(x[i], y[i], geom, surf.shape[1], surf.shape[2])
    m_star = blocks[MASS, i] + water
    decay = math.exp(-water / blocks[WATER_REF, i])  # the same wetting for both frictions
    mu_s = surf[1, ix, iy] + (surf[0, ix, iy] - surf[1, ix, iy]) * decay
    if blocks[MU_DYN_DRY, i] >= 0.0:  # the moving soil carries its own rheology
        mu_d = blocks[MU_DYN_WET, i] + (blocks[MU_DYN_DRY, i] - blocks[MU_DYN_WET, i]) * decay
    else:
        mu_d = surf[3, ix, iy] + (surf[2, ix, iy] - surf[3, ix, iy]) * decay
    g_normal = surf[7, ix, iy]
    drag = blocks[DRAG, i]
    fa_x = m_star * surf[5, ix, iy] + fx[i] - drag * vx
    fa_y = m_star * surf[6, ix, iy] + fy[i] - drag * vy
    threshold = m_star * g_normal * mu_s + surf[4, ix, iy] * blocks[AREA, i]
    a_friction = g_normal * mu_d + blocks[TURBULENCE, i] * (vx * vx + vy * vy)
    return m_star, fa_x, fa_y, threshold, a_friction


@njit(cache=True, inline="always")
def _norm(x, y):
    # sqrt(x^2 + y^2): libm's hypot guards against overflow nobody needs here, at 4x the cost
    return math.sqrt(x * x + y * y)


@njit(cache=True, inline="always")
def _loaded(fa_x, fa_y, threshold):
    """Whether the active force reaches the static threshold, ``|F_a| >= F_s + c'``.

    The one test both the stepping and the quiescent skip use (``threshold >= 0``).
    """
    return fa_x * fa_x + fa_y * fa_y >= threshold * threshold


@njit(cache=True, inline="always")
def _surely_stable(i, water, x, y, fx, fy, blocks, surf, geom):
    """Tell whether static block ``i`` holds whatever its wetting: ``|F_a| < F_s,min + c'``.

    ``mu_s,eff >= mu_slow``, so the threshold is at least ``m* g cos(alpha) mu_slow + c'``;
    a block below that needs no exponential to know it stays put. Exact: it says yes only
    where :func:`_loaded` would say no (the same ``F_a``, a threshold no larger).
    """
    ix, iy = _zone(x[i], y[i], geom, surf.shape[1], surf.shape[2])
    m_star = blocks[MASS, i] + water
    drag = blocks[DRAG, i]
    fa_x = m_star * surf[5, ix, iy] + fx[i] - drag * 0.0
    fa_y = m_star * surf[6, ix, iy] + fy[i] - drag * 0.0
    floor = m_star * surf[7, ix, iy] * surf[1, ix, iy] + surf[4, ix, iy] * blocks[AREA, i]
    return fa_x * fa_x + fa_y * fa_y < floor * floor


@njit(cache=True, inline="always")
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


@njit(cache=True, inline="always")
def _stop(i, vx, vy, moving, counters, nlist, damped):
    """Stop block ``i`` (it sticks, or stops on an outlet): at rest, counted as stopped.

    When the last moving block stops, a list rebuild is requested so that its dashpot forces
    are dropped before a quiet spell freezes the pair forces.
    """
    vx[i] = 0.0
    vy[i] = 0.0
    moving[i] = 0
    counters[0] -= 1
    counters[2] += 1
    if damped and counters[0] == 0:
        nlist[1] = 1


@njit(cache=True, inline="always")
def _drift_by_walls(i, x, y, vhx, vhy, dt, surf, geom):
    """Drift ``x += dt v'`` of block ``i`` that never ends in a wall zone.

    If the full move would, the block moves along the one plane axis that stays clear (the
    other velocity component is lost: an inelastic wall), or stays put with no velocity.
    """
    nx_ = x[i] + dt * vhx[i]
    ny_ = y[i] + dt * vhy[i]
    if _is_wall(nx_, ny_, surf, geom):
        if not _is_wall(nx_, y[i], surf, geom):
            ny_ = y[i]
            vhy[i] = 0.0
        elif not _is_wall(x[i], ny_, surf, geom):
            nx_ = x[i]
            vhx[i] = 0.0
        else:
            nx_, ny_ = x[i], y[i]
            vhx[i] = 0.0
            vhy[i] = 0.0
    x[i] = nx_
    y[i] = ny_


@njit(cache=True)
def find_pairs(x, y, r_max, bond_ptr, bond_adj, bond_adj_id, bond_alive, out_i, out_j):
    """Pairs closer than ``r_max`` that are not intact bonds, in O(N log N).

    Blocks are binned into square cells of side ``r_max`` and sorted by cell key; each block
    then scans its own cell and four of its eight neighbour cells (a half stencil, so each
    pair is seen once) through binary search on the sorted keys. Writes at most
    ``out_i.size`` pairs and returns how many pairs there are (more than the capacity means
    the caller must grow ``out_i, out_j`` and call again).
    """
    n = x.size
    if n < 2:
        return 0
    xmin, ymin, ymax = x.min(), y.min(), y.max()
    ncy = int((ymax - ymin) / r_max) + 3
    keys = np.empty(n, dtype=np.int64)
    for i in range(n):
        keys[i] = (int((x[i] - xmin) / r_max) + 1) * ncy + int((y[i] - ymin) / r_max) + 1
    order = np.argsort(keys, kind="mergesort")
    skeys = keys[order]
    r2max = r_max * r_max
    capacity = out_i.size
    count = 0
    for a in range(n):
        i = order[a]
        k = skeys[a]
        lo2 = np.searchsorted(skeys, k + ncy - 1)
        hi2 = np.searchsorted(skeys, k + ncy + 2)
        hi1 = np.searchsorted(skeys, k + 2)
        for rng in range(2):
            lo, hi = (a + 1, hi1) if rng == 0 else (lo2, hi2)
            for b in range(lo, hi):
                j = order[b]
                dx = x[i] - x[j]
                dy = y[i] - y[j]
                if dx * dx + dy * dy > r2max:
                    continue
                bonded = False
                for s in range(bond_ptr[i], bond_ptr[i + 1]):
                    if bond_adj[s] == j and bond_alive[bond_adj_id[s]]:
                        bonded = True
                        break
                if bonded:
                    continue
                if count < capacity:
                    out_i[count] = i
                    out_j[count] = j
                count += 1
    return count


@njit(cache=True)
def pair_forces(
    x,
    y,
    fx,
    fy,
    kscale,
    bond_i,
    bond_j,
    bond_rest,
    bond_alive,
    pair_i,
    pair_j,
    n_pairs,
    fparams,
    info,
):
    """Pair forces of all blocks into ``fx, fy`` (Newton's third law, each pair once).

    Intact bonds use their own rest length (the initial distance of the pair, so the initial
    state is force-free) and break when stretched past ``rest * cutoff / spacing`` (bond rule
    ``rest``) or past ``cutoff`` (rule ``cutoff``, the paper's single interaction range for
    every pair) or, when ``break_force`` is finite, when their tension exceeds it (see
    ``Parameters.bond_rule``; the cutoff is inclusive either way); a broken bond is an ordinary
    pair from that step on. Other pairs interact at rest length ``spacing`` within the
    inclusive ``cutoff`` (or, when ``contact_attraction`` is 0, only while closer than
    ``spacing``: repulsive contacts). A pair's stiffness and break force are scaled by the
    smaller ``kscale`` of its two blocks (1 in paper mode; the soil thickness in the grid
    component, so a thin block's bonds are as soft as it is light). Returns the number of
    bonds broken in this call, or -1 when two blocks came closer than ``min_distance``
    (``info`` names them).
    """
    fx[:] = 0.0
    fy[:] = 0.0
    spacing, k, b = fparams[SPACING], fparams[STIFFNESS], fparams[EXPONENT]
    r_cut = fparams[CUTOFF] * (1.0 + CUTOFF_TOLERANCE)
    stretch_max = r_cut / spacing
    cutoff_rule = fparams[BOND_RULE] != 0.0
    break_force, r_min = fparams[BREAK_FORCE], fparams[MIN_DISTANCE]
    r_contact = r_cut if fparams[CONTACT_ATTRACTION] != 0.0 else spacing
    broken = 0
    for m in range(bond_i.size):
        if not bond_alive[m]:
            continue
        i, j = bond_i[m], bond_j[m]
        dx = x[i] - x[j]
        dy = y[i] - y[j]
        r = math.sqrt(dx * dx + dy * dy)
        if r < r_min:
            info[2], info[3] = i, j
            return -1
        rest = bond_rest[m]
        scale = min(kscale[i], kscale[j])
        f = pair_force(r, rest, k * scale, b)
        r_break = r_cut if cutoff_rule else rest * stretch_max
        if r > r_break or -f > break_force * scale:
            bond_alive[m] = 0
            broken += 1
            # from now on an ordinary contact, which the neighbour list only learns at its
            # next rebuild: apply the contact law here for this step
            if r > r_contact:
                continue
            f = pair_force(r, spacing, k * scale, b)
        f /= r
        fx[i] += f * dx
        fy[i] += f * dy
        fx[j] -= f * dx
        fy[j] -= f * dy
    r2_cut = r_contact * r_contact
    for p in range(n_pairs):
        i, j = pair_i[p], pair_j[p]
        dx = x[i] - x[j]
        dy = y[i] - y[j]
        r2 = dx * dx + dy * dy
        if r2 > r2_cut:
            continue
        r = math.sqrt(r2)
        if r < r_min:
            info[2], info[3] = i, j
            return -1
        f = pair_force(r, spacing, k * min(kscale[i], kscale[j]), b) / r
        fx[i] += f * dx
        fy[i] += f * dy
        fx[j] -= f * dx
        fy[j] -= f * dy
    return broken


@njit(cache=True)
def pair_damping(
    x,
    y,
    vx,
    vy,
    fx,
    fy,
    kscale,
    mass,
    bond_i,
    bond_j,
    bond_alive,
    pair_i,
    pair_j,
    n_pairs,
    fparams,
):
    """Add a normal dashpot to every intact bond and every pressed contact (``r < R``).

    ``f = -2 zeta sqrt(k_ij / R  m_eff) v_n`` along the pair, with ``k_ij / R`` the pair's
    linear stiffness at rest, ``m_eff = m_i m_j / (m_i + m_j)`` and ``v_n`` the normal
    relative velocity (the half-step one): the damping of a soft-sphere DEM contact, ratio
    ``zeta = contact_damping`` (0 in paper mode). Pairwise opposite, so it conserves
    momentum while it dissipates energy.
    """
    zeta = fparams[CONTACT_DAMPING]
    spacing, k = fparams[SPACING], fparams[STIFFNESS]
    for m in range(bond_i.size + n_pairs):
        if m < bond_i.size:
            if not bond_alive[m]:
                continue
            i, j = bond_i[m], bond_j[m]
        else:
            i, j = pair_i[m - bond_i.size], pair_j[m - bond_i.size]
        dx = x[i] - x[j]
        dy = y[i] - y[j]
        r = math.sqrt(dx * dx + dy * dy)
        if m >= bond_i.size and r >= spacing:
            continue
        v_n = ((vx[i] - vx[j]) * dx + (vy[i] - vy[j]) * dy) / r
        if v_n == 0.0:
            continue
        m_eff = mass[i] * mass[j] / (mass[i] + mass[j])
        c = 2.0 * zeta * math.sqrt(k * min(kscale[i], kscale[j]) / spacing * m_eff)
        f = -c * v_n / r
        fx[i] += f * dx
        fy[i] += f * dy
        fx[j] -= f * dx
        fy[j] -= f * dy


@njit(cache=True)
def potential_energy(
    x, y, kscale, bond_i, bond_j, bond_rest, bond_alive, pair_i, pair_j, n_pairs, fparams
):
    """Total pair energy: intact bonds about their rest length, other pairs in contact."""
    spacing, k, b = fparams[SPACING], fparams[STIFFNESS], fparams[EXPONENT]
    r_cut = fparams[CUTOFF] * (1.0 + CUTOFF_TOLERANCE)
    if fparams[CONTACT_ATTRACTION] == 0.0:
        r_cut = spacing
    energy = 0.0
    for m in range(bond_i.size):
        if bond_alive[m]:
            i, j = bond_i[m], bond_j[m]
            energy += pair_energy(
                _norm(x[i] - x[j], y[i] - y[j]), bond_rest[m], k * min(kscale[i], kscale[j]), b
            )
    for p in range(n_pairs):
        i, j = pair_i[p], pair_j[p]
        r = _norm(x[i] - x[j], y[i] - y[j])
        if r <= r_cut:
            energy += pair_energy(r, spacing, k * min(kscale[i], kscale[j]), b)
    return energy


@njit(cache=True)
def block_loads(clock, x, y, vx, vy, fx, fy, blocks, surf, geom, out_force, out_threshold):
    """Per block, ``|F_a|`` and the static threshold ``F_s + c'`` of the current state."""
    for i in range(x.size):
        w = _water(i, clock[0], clock, blocks)
        _, fa_x, fa_y, threshold, _ = _block_terms(
            i, w, x, y, vx[i], vy[i], fx, fy, blocks, surf, geom
        )
        out_force[i] = _norm(fa_x, fa_y)
        out_threshold[i] = threshold


@njit(cache=True)
def _write_record(
    row,
    step,
    clock,
    x,
    y,
    vx,
    vy,
    moving,
    blocks,
    counters,
    energy,
    rec_x,
    rec_y,
    rec_vx,
    rec_vy,
    rec_moving,
    rec_scalar,
):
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


@njit(cache=True)
def _trigger_search_terms(i, x, y, fx, fy, blocks, surf, geom):
    """Return the per-block constants of the skip's search.

    They are the Lipschitz bound per step, |g_t|, g_n, mu_slow, |P| and c' (see
    :func:`next_trigger_step`).
    """
    ix, iy = _zone(x[i], y[i], geom, surf.shape[1], surf.shape[2])
    g_t = _norm(surf[5, ix, iy], surf[6, ix, iy])
    g_n = surf[7, ix, iy]
    mu_dry, mu_wet = surf[0, ix, iy], surf[1, ix, iy]
    lipschitz = (
        blocks[WATER_RATE, i]
        * (
            g_t
            + g_n
            * (mu_dry + (mu_dry - mu_wet) * (blocks[MASS, i] / blocks[WATER_REF, i] + _INV_E))
        )
        * (1.0 + 1e-9)
    )
    return (lipschitz, g_t, g_n, mu_wet, _norm(fx[i], fy[i]), surf[4, ix, iy] * blocks[AREA, i])


@njit(cache=True)
def next_trigger_step(step, step_end, clock, x, y, fx, fy, blocks, surf, geom):
    """First step in ``(step, step_end]`` at which a static block would start to move.

    Used while every block is static: positions and pair forces are then frozen, so a block's
    stability margin ``|F_a| - (F_s + c')`` depends on its water only. The search advances
    conservatively with a Lipschitz bound of the margin per step, ``L = dw (|g_t| + g_n
    (mu_s + (mu_s - mu_slow)(m / w_ref + 1/e)))``, so it never steps over a crossing, and
    decides with the very test the stepping uses (:func:`_loaded`), so both agree on the step.
    Blocks are searched in the order of their first bound, and the search stops once that
    bound passes the best step found. Returns ``step_end + 1`` when no block triggers.
    """
    geom = _geom_tuple(geom)
    n = x.size
    first = np.empty(n, dtype=np.int64)
    for i in range(n):  # a lower bound on each block's trigger step
        lipschitz = _trigger_search_terms(i, x, y, fx, fy, blocks, surf, geom)[0]
        w = _water(i, step + 1, clock, blocks)
        m_star, fa_x, fa_y, threshold, _ = _block_terms(
            i, w, x, y, 0.0, 0.0, fx, fy, blocks, surf, geom
        )
        if _loaded(fa_x, fa_y, threshold):
            first[i] = step + 1
        elif lipschitz == 0.0:
            first[i] = step_end + 1
        else:
            jump = max(_norm(fa_x, fa_y) - threshold, -1e300) / -lipschitz
            first[i] = step + 1 + int(min(max(jump, 0.0), float(step_end - step)))
    best = step_end + 1
    for i in np.argsort(first, kind="mergesort"):
        if first[i] >= best:
            break
        lipschitz, g_t, g_n, mu_wet, p_mag, cohesion = _trigger_search_terms(
            i, x, y, fx, fy, blocks, surf, geom
        )
        k = first[i]
        while k < best:
            w = _water(i, k, clock, blocks)
            m_star, fa_x, fa_y, threshold, _ = _block_terms(
                i, w, x, y, 0.0, 0.0, fx, fy, blocks, surf, geom
            )
            if _loaded(fa_x, fa_y, threshold):
                best = k
                break
            if lipschitz == 0.0:
                break
            # the margin is bounded above by m*(|g_t| - g_n mu_wet) + |P| - c', which only
            # falls with wetting when |g_t| <= g_n mu_wet: then a negative bound is final
            if g_t <= g_n * mu_wet and m_star * (g_t - g_n * mu_wet) + p_mag - cohesion < 0.0:
                break
            margin = _norm(fa_x, fa_y) - threshold  # < 0 up to round-off: the jump's size
            jump = max(-margin, 0.0) / lipschitz
            if jump >= best - k:
                break
            k += max(1, int(jump))
    return best


@njit(cache=True)
def prime(
    clock,
    x,
    y,
    vx,
    vy,
    ax,
    ay,
    afr,
    fx,
    fy,
    blocks,
    surf,
    geom,
    bond_i,
    bond_j,
    bond_rest,
    bond_alive,
    pair_i,
    pair_j,
    nlist,
    fparams,
    info,
):
    """Compute the forces and accelerations of the current state (before the first step)."""
    broken = pair_forces(
        x,
        y,
        fx,
        fy,
        blocks[STIFFNESS_SCALE],
        bond_i,
        bond_j,
        bond_rest,
        bond_alive,
        pair_i,
        pair_j,
        nlist[0],
        fparams,
        info,
    )
    if broken < 0:
        info[0], info[1] = TOO_CLOSE, clock[0]
        return TOO_CLOSE
    if fparams[CONTACT_DAMPING] > 0.0:
        pair_damping(
            x,
            y,
            vx,
            vy,
            fx,
            fy,
            blocks[STIFFNESS_SCALE],
            blocks[MASS],
            bond_i,
            bond_j,
            bond_alive,
            pair_i,
            pair_j,
            nlist[0],
            fparams,
        )
    if broken > 0:
        nlist[1] = 1
    for i in range(x.size):
        w = _water(i, clock[0], clock, blocks)
        m_star, fa_x, fa_y, _, a_fric = _block_terms(
            i, w, x, y, vx[i], vy[i], fx, fy, blocks, surf, geom
        )
        ax[i] = fa_x / m_star
        ay[i] = fa_y / m_star
        afr[i] = a_fric
    return OK


@njit(cache=True)
def advance(
    step_end,
    clock,
    x,
    y,
    vx,
    vy,
    ax,
    ay,
    afr,
    fx,
    fy,
    vhx,
    vhy,
    moving,
    trigger_step,
    blocks,
    surf,
    geom,
    bond_i,
    bond_j,
    bond_rest,
    bond_alive,
    bond_ptr,
    bond_adj,
    bond_adj_id,
    pair_i,
    pair_j,
    nlist,
    x_ref,
    y_ref,
    fparams,
    counters,
    record_every,
    rec_x,
    rec_y,
    rec_vx,
    rec_vy,
    rec_moving,
    rec_scalar,
    quiescent_skip,
    info,
):
    """Advance the blocks from ``clock[0]`` to ``step_end`` (velocity Verlet, stick/slip).

    One step, ``n -> n+1``:

    1. half kick of moving blocks, ``v' = v + dt/2 a`` (:func:`_kick`: friction never
       reverses a velocity); rebuild the Verlet list if a block would leave half the skin;
    2. drift ``x += dt v'``;
    3. pair forces at the new positions; bonds past their limit break;
    4. per block, active force with the half-step velocity in the viscous term and the water
       of step ``n+1``; a static block whose ``|F_a|`` reaches ``F_s + c'`` starts to move
       (paper eq. "condition"), a moving one gets the second half kick and sticks again when
       ``|v| < v_d`` while ``|F_a| < F_s + c'``.

    While every block is static and ``quiescent_skip`` is set, the clock jumps to the step
    before the next trigger (:func:`next_trigger_step`), filling the records it passes with the
    unchanged state. Returns a status code; on an error ``info`` says where.
    """
    dt = fparams[DT]
    h = 0.5 * dt
    v_d = fparams[V_THRESHOLD]
    half_skin2 = (0.5 * fparams[SKIN]) ** 2
    r_list = fparams[CUTOFF] * (1.0 + CUTOFF_TOLERANCE) + fparams[SKIN]
    n = x.size
    nsx, nsy = surf.shape[1], surf.shape[2]
    geom = _geom_tuple(geom)
    walls = surf[WALL].max() > 0.0  # walls (1) or outlets (2) somewhere
    probe = 0.5 * fparams[SKIN]  # the farthest a block moves in one step
    damped = fparams[CONTACT_DAMPING] > 0.0
    while clock[0] < step_end:
        step = clock[0]
        # a pending list rebuild may change the frozen forces: take one plain step first
        if quiescent_skip and counters[0] == 0 and not nlist[1]:
            target = min(
                next_trigger_step(step, step_end, clock, x, y, fx, fy, blocks, surf, geom) - 1,
                step_end,
            )
            if target > step:
                first = step + 1 + (-(step + 1 - clock[2])) % record_every
                if first <= target:
                    energy = potential_energy(
                        x,
                        y,
                        blocks[STIFFNESS_SCALE],
                        bond_i,
                        bond_j,
                        bond_rest,
                        bond_alive,
                        pair_i,
                        pair_j,
                        nlist[0],
                        fparams,
                    )
                    for s in range(first, target + 1, record_every):
                        _write_record(
                            (s - clock[2]) // record_every - 1,
                            s,
                            clock,
                            x,
                            y,
                            vx,
                            vy,
                            moving,
                            blocks,
                            counters,
                            energy,
                            rec_x,
                            rec_y,
                            rec_vx,
                            rec_vy,
                            rec_moving,
                            rec_scalar,
                        )
                clock[0] = target
                if target >= step_end:
                    continue
                step = target  # the next step is the trigger: take it without searching again

        # 1. half kick, and the neighbour list for the positions it leads to
        max_d2 = 0.0
        for i in range(n):
            if moving[i]:
                if _near_edge(x[i], y[i], geom, nsx, nsy):  # nothing of this step done yet
                    info[0], info[1], info[2], info[3] = AT_EDGE, step, i, -1
                    return AT_EDGE
                vhx[i], vhy[i] = _kick(vx[i], vy[i], ax[i], ay[i], afr[i], h, v_d)
                dx = x[i] + dt * vhx[i] - x_ref[i]
                dy = y[i] + dt * vhy[i] - y_ref[i]
                max_d2 = max(max_d2, dx * dx + dy * dy)
            else:
                vhx[i] = 0.0
                vhy[i] = 0.0
        rebuilt = bool(nlist[1]) or max_d2 > half_skin2
        if rebuilt:
            n_pairs = find_pairs(
                x, y, r_list, bond_ptr, bond_adj, bond_adj_id, bond_alive, pair_i, pair_j
            )
            if n_pairs > pair_i.size:
                info[0], info[1], info[2] = PAIR_OVERFLOW, step, n_pairs
                return PAIR_OVERFLOW
            nlist[0] = n_pairs
            nlist[1] = 0
            x_ref[:] = x
            y_ref[:] = y
            for i in range(n):
                if moving[i] and (dt * dt * (vhx[i] ** 2 + vhy[i] ** 2) > half_skin2):
                    info[0], info[1], info[2], info[3] = STEP_TOO_LONG, step, i, -1
                    return STEP_TOO_LONG

        # 2. drift; a wall zone is never entered: the blocked velocity component is lost
        drifted = counters[0] > 0
        for i in range(n):
            if moving[i]:
                if walls:
                    _drift_by_walls(i, x, y, vhx, vhy, dt, surf, geom)
                else:
                    x[i] += dt * vhx[i]
                    y[i] += dt * vhy[i]
                if not (math.isfinite(x[i]) and math.isfinite(y[i])):
                    info[0], info[1], info[2], info[3] = NOT_FINITE, step + 1, i, -1
                    return NOT_FINITE

        # 3. pair forces (unchanged, bit for bit, when nothing moved and the list is the same)
        broken = 0
        if drifted or rebuilt:
            broken = pair_forces(
                x,
                y,
                fx,
                fy,
                blocks[STIFFNESS_SCALE],
                bond_i,
                bond_j,
                bond_rest,
                bond_alive,
                pair_i,
                pair_j,
                nlist[0],
                fparams,
                info,
            )
            if damped and broken >= 0:
                pair_damping(
                    x,
                    y,
                    vhx,
                    vhy,
                    fx,
                    fy,
                    blocks[STIFFNESS_SCALE],
                    blocks[MASS],
                    bond_i,
                    bond_j,
                    bond_alive,
                    pair_i,
                    pair_j,
                    nlist[0],
                    fparams,
                )
        if broken < 0:
            info[0], info[1] = TOO_CLOSE, step + 1
            return TOO_CLOSE
        if broken > 0:
            counters[3] += broken
            nlist[1] = 1

        # 4. stick/slip and second half kick
        step += 1
        clock[0] = step
        for i in range(n):
            w = _water(i, step, clock, blocks)
            if not moving[i] and _surely_stable(i, w, x, y, fx, fy, blocks, surf, geom):
                continue  # stays static; its a and a_fric are set when it triggers
            if walls and _is_outlet(x[i], y[i], surf, geom):
                if moving[i]:  # an outlet: the block has left the grid, it stops for good
                    _stop(i, vx, vy, moving, counters, nlist, damped)
                continue
            m_star, fa_x, fa_y, threshold, a_fric = _block_terms(
                i, w, x, y, vhx[i], vhy[i], fx, fy, blocks, surf, geom
            )
            if walls:  # a wall within a step's reach takes the force pushing into it
                if fa_x != 0.0 and _is_wall(x[i] + math.copysign(probe, fa_x), y[i], surf, geom):
                    fa_x = 0.0
                if fa_y != 0.0 and _is_wall(x[i], y[i] + math.copysign(probe, fa_y), surf, geom):
                    fa_y = 0.0
            ax[i] = fa_x / m_star
            ay[i] = fa_y / m_star
            afr[i] = a_fric
            loaded = _loaded(fa_x, fa_y, threshold)
            if moving[i]:
                nvx, nvy = _kick(vhx[i], vhy[i], ax[i], ay[i], a_fric, h, v_d)
                if not loaded and nvx * nvx + nvy * nvy < v_d * v_d:
                    _stop(i, vx, vy, moving, counters, nlist, damped)
                else:
                    vx[i] = nvx
                    vy[i] = nvy
            elif loaded:
                moving[i] = 1
                counters[0] += 1
                counters[1] += 1
                if trigger_step[i] < 0:
                    trigger_step[i] = step
                vx[i], vy[i] = _kick(0.0, 0.0, ax[i], ay[i], a_fric, h, v_d)
            if not (math.isfinite(vx[i]) and math.isfinite(vy[i])):
                info[0], info[1], info[2], info[3] = NOT_FINITE, step, i, -1
                return NOT_FINITE

        if (step - clock[2]) % record_every == 0:
            energy = potential_energy(
                x,
                y,
                blocks[STIFFNESS_SCALE],
                bond_i,
                bond_j,
                bond_rest,
                bond_alive,
                pair_i,
                pair_j,
                nlist[0],
                fparams,
            )
            _write_record(
                (step - clock[2]) // record_every - 1,
                step,
                clock,
                x,
                y,
                vx,
                vy,
                moving,
                blocks,
                counters,
                energy,
                rec_x,
                rec_y,
                rec_vx,
                rec_vy,
                rec_moving,
                rec_scalar,
            )
    info[0] = OK
    return OK
