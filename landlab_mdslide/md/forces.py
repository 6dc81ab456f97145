"""Laws of the block model, each defined once: pair law, dashpot, wet friction, Voellmy, bounds.

Each law is a compiled scalar function of plain numbers, usable from Python (for tests, plots
and the grid side) and inlined into the kernels of :mod:`landlab_mdslide.md._kernels`, which
write none of them out again:

* the 2-1 pair law, :func:`pair_force_per_length` (and :func:`pair_force`,
  :func:`pair_energy`), with the normal dashpot :func:`dashpot_per_length`;
* wet friction, :func:`wet_friction` (:func:`wetting_decay`, :func:`friction_at`), and its
  floor :func:`friction_floor`;
* Voellmy's turbulent drag, :func:`voellmy_turbulence` and :func:`voellmy_deceleration`;
* the stability bound of velocity Verlet, :func:`stable_dt_bound`;
* the quiescent skip's bounds, :func:`margin_rate_bound` and :func:`quiet_steps_bound`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def _two_one(rest_over_r, exponent):
    """Return the 2-1 law's shape ``s^2 - s``, ``s = (R/r)^b``: the one definition of the law."""
    s = rest_over_r if exponent == 1.0 else rest_over_r**exponent
    return s * s - s


@njit(cache=True, error_model="numpy")
def pair_force_per_length(inv_r, rest, stiffness, exponent):
    """:func:`pair_force` divided by ``r``, from ``1 / r``: the form the kernels use.

    ``F(r) / r = k [(R/r)^(2b) - (R/r)^b] / r``; a pair at offset ``(dx, dy)`` feels
    ``F / r (dx, dy)``. One division per pair (for ``1 / r``) instead of two.

    Examples
    --------
    >>> pair_force_per_length(1.0 / 0.5, 1.0, 10.0, 1.0) == pair_force(0.5, 1.0, 10.0, 1.0) / 0.5
    True
    """
    return stiffness * _two_one(rest * inv_r, exponent) * inv_r


@njit(cache=True, error_model="numpy")
def pair_force(r, rest, stiffness, exponent):
    """Radial pair force of the 2-1 law, positive when repulsive.

    ``F(r) = k [(R/r)^(2b) - (R/r)^b]``: zero at the rest length ``R``, repulsive below it,
    attractive above it (paper eq. "lennard", read as the force law: written as ``-grad`` of
    the printed potential its minimum would sit at ``2R``, against the paper's own equilibrium
    at ``R_ij``; see ``docs/model.md``). The caller applies the cutoff.

    Parameters
    ----------
    r : float
        Distance between the two blocks (length, > 0).
    rest : float
        Rest length ``R`` of the pair (length).
    stiffness : float
        ``k`` (force); the linear spring constant at ``r = R`` is ``b k / R``.
    exponent : float
        ``b``; 1 for the paper's 2-1 law.

    Examples
    --------
    >>> pair_force(1.0, 1.0, 10.0, 1.0)
    0.0
    >>> pair_force(0.5, 1.0, 10.0, 1.0) > 0.0 > pair_force(1.2, 1.0, 10.0, 1.0)
    True
    """
    return stiffness * _two_one(rest / r, exponent)


@njit(cache=True, error_model="numpy")
def dashpot_per_length(v_n, r, stiffness, spacing, m_eff, zeta):
    """Return the normal dashpot of a bond or pressed contact, per unit of the offset.

    The offset is ``(dx, dy)``: ``f = -2 zeta sqrt(k_ij / R  m_eff) v_n`` along the pair,
    with ``k_ij / R`` the pair's linear stiffness at rest (``stiffness`` is ``k_ij``, already
    scaled), ``m_eff = m_i m_j / (m_i + m_j)`` and ``v_n`` the normal relative velocity: the
    damping of a soft-sphere DEM contact, ratio ``zeta`` (0 in paper mode). Opposite for the
    two blocks, so it conserves momentum while it dissipates energy.

    Examples
    --------
    >>> dashpot_per_length(0.0, 1.0, 4.0, 1.0, 0.5, 0.3)  # no approach, no force
    -0.0
    >>> dashpot_per_length(-1.0, 1.0, 4.0, 1.0, 0.5, 0.5) > 0.0  # approaching: repulsive
    True
    """
    c = 2.0 * zeta * math.sqrt(stiffness / spacing * m_eff)
    return -c * v_n / r


@njit(cache=True, error_model="numpy")
def _power_integral(r, rest, p):
    # integral of (rest / u)^p du from rest to r
    if p == 1.0:
        return rest * math.log(r / rest)
    return rest * ((r / rest) ** (1.0 - p) - 1.0) / (1.0 - p)


@njit(cache=True, error_model="numpy")
def pair_energy(r, rest, stiffness, exponent):
    """Potential energy of the 2-1 law, zero at the rest length: ``F = -dU/dr``.

    For ``b = 1`` this is paper eq. "potential", ``U(r) = k R (ln(r/R) + R/r - 1)``, with the
    paper's integration constant chosen so that ``U(R) = 0``.

    Examples
    --------
    >>> pair_energy(1.0, 1.0, 10.0, 1.0)
    0.0
    >>> round(pair_energy(2.0, 1.0, 1.0, 1.0), 6)  # ln 2 - 1/2
    0.193147
    """
    return -stiffness * (
        _power_integral(r, rest, 2.0 * exponent) - _power_integral(r, rest, exponent)
    )


_INV_E = math.exp(-1.0)


@njit(cache=True, error_model="numpy")
def wetting_decay(water, water_ref):
    """Return the wetting factor ``e^(-w / w_ref)`` of paper eqs. 3 and 4 (1 dry, 0 soaked)."""
    return np.exp(-water / water_ref)


@njit(cache=True, error_model="numpy")
def friction_at(mu_dry, mu_wet, decay):
    """Friction at wetting factor ``decay``: ``mu_dry decay + mu_wet (1 - decay)``."""
    return mu_wet + (mu_dry - mu_wet) * decay


@njit(cache=True, error_model="numpy")
def wet_friction(mu_dry, mu_wet, water, water_ref):
    """Friction coefficient of a block that has absorbed ``water``.

    Paper eq. 3 (static) and 4 (dynamic), corrected: the printed forms carry an extra leading
    ``mu_s`` (``mu_d``) factor and ``exp(+w0 t)`` in the second term. Implemented as
    ``mu = mu_dry e^(-w/w_ref) + mu_wet (1 - e^(-w/w_ref))``, which is the paper's
    ``e^(-w0 t)`` clock under its uniform rain (``w = t dw/dt``, ``w_ref = (dw/dt) / w0``).

    This is the one place the wetting law lives: the kernels (through
    :func:`wetting_decay` and :func:`friction_at`, which share the exponential between the
    static and the dynamic coefficient), the grid's factor of safety and the analytic
    triggering time all call it, and :func:`friction_floor` and :func:`margin_rate_bound`
    below are the two facts about it that the quiescent skip relies on. Scalars or arrays.

    Examples
    --------
    >>> wet_friction(0.8, 0.5, 0.0, 1.0)
    0.8
    >>> wet_friction(0.8, 0.5, 1e9, 1.0)
    0.5
    """
    return friction_at(mu_dry, mu_wet, wetting_decay(water, water_ref))


@njit(cache=True, error_model="numpy")
def friction_floor(mu_dry, mu_wet):
    """Return the least value :func:`wet_friction` takes at any wetting (``mu_wet <= mu_dry``).

    A static block whose active force is below the threshold with this friction holds
    whatever its water (the kernels' cheap test, no exponential).

    Examples
    --------
    >>> friction_floor(0.8, 0.5)
    0.5
    """
    return min(mu_dry, mu_wet)


@njit(cache=True, error_model="numpy")
def margin_rate_bound(water_rate, mass, water_ref, mu_dry, mu_wet, g_t, g_n):
    """Upper bound of how fast a static block's margin ``|F_a| - (F_s + c')`` rises per step.

    With ``m* = m + w`` and ``F_s = m* g_n mu(w)`` (:func:`wet_friction`), ``d|F_a|/dw <=
    |g_t|`` and ``-dF_s/dw = -g_n (mu + m* mu')`` with ``mu' = -(mu_dry - mu_wet) e^(-w /
    w_ref) / w_ref``. The largest of ``m* e^(-w / w_ref) / w_ref`` over ``w >= 0`` is at most
    ``m / w_ref + 1/e``, so the margin rises by at most ``dw (|g_t| + g_n (mu_dry + (mu_dry -
    mu_wet)(m / w_ref + 1/e)))`` per step of ``dw`` water (with a relative margin of 1e-9 for
    round-off). The quiescent skip jumps by this bound and never steps over a trigger.
    Specific to this law: change :func:`wet_friction`, change this.

    Examples
    --------
    >>> margin_rate_bound(0.0, 1.0, 1.0, 0.8, 0.5, 0.5, 0.8)  # no rain: the margin is frozen
    0.0
    """
    spread = mu_dry - mu_wet
    return (
        water_rate * (g_t + g_n * (mu_dry + spread * (mass / water_ref + _INV_E))) * (1.0 + 1e-9)
    )


@njit(cache=True, error_model="numpy")
def quiet_steps_bound(margin, rate):
    """Return the steps a static block's margin needs at least to climb from ``margin`` to 0.

    ``margin = |F_a| - (F_s + c')`` (< 0 while the block holds) rises by at most ``rate`` per
    step (:func:`margin_rate_bound`), so no trigger comes before ``-margin / rate`` steps:
    the quiescent skip jumps that far.

    Examples
    --------
    >>> quiet_steps_bound(-3.0, 1.5), quiet_steps_bound(0.5, 1.5)
    (2.0, 0.0)
    """
    return max(-margin, 0.0) / rate


@njit(cache=True, error_model="numpy")
def voellmy_turbulence(g_over_xi, depth):
    """Voellmy's turbulence coefficient ``g / (xi h)`` of a block of soil depth ``h`` (1/length).

    ``g_over_xi`` is ``g / xi`` (-); a block thinned to a share ``keep`` of its soil gets
    ``voellmy_turbulence(turbulence, keep)``. See :func:`voellmy_deceleration`.

    Examples
    --------
    >>> voellmy_turbulence(0.02, 2.0)  # g / xi = 0.02 on 2 m of soil
    0.01
    """
    return g_over_xi / depth


@njit(cache=True, inline="always", error_model="numpy")
def voellmy_deceleration(turbulence, vx, vy):
    """Voellmy's turbulent drag, ``g |v|^2 / (xi h)``, from ``turbulence = g / (xi h)``.

    A deceleration against the velocity ``(vx, vy)``, beside Coulomb friction (0 when
    ``turbulence`` is 0, the paper's Coulomb law).

    Examples
    --------
    >>> voellmy_deceleration(0.5, 3.0, 4.0)
    12.5
    """
    return turbulence * (vx * vx + vy * vy)


@njit(cache=True, error_model="numpy")
def stable_dt_bound(k_over_m_max):
    """Largest velocity-Verlet step of bonded blocks: ``2 / omega_max``, ``inf`` with no bond.

    ``omega_max^2 <= 2 max_i sum_j k_ij / m_i`` bounds the fastest vibration of the bonded
    blocks (``k_ij`` a bond's linear stiffness at rest, ``m_i`` a block's mass): pass
    ``k_over_m_max = max_i sum_j k_ij / m_i``. The bound holds for any masses and geometry
    (the Rayleigh quotient's, with ``(|u_i| + |u_j|)^2 <= 2 (u_i^2 + u_j^2)``); a step above
    it lets a bond's vibration grow.

    Examples
    --------
    >>> stable_dt_bound(2.0), stable_dt_bound(0.0)  # omega_max = 2: a step of at most 1
    (1.0, inf)
    """
    omega2 = 2.0 * k_over_m_max
    return math.inf if omega2 == 0.0 else 2.0 / math.sqrt(omega2)
