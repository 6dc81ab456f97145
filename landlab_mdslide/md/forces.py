"""Force laws of the block model: the 2-1 pair law and the wet-friction decay.

Each law is a compiled scalar function of plain numbers, usable from Python (for tests and
plots) and inlined into the kernels of :mod:`landlab_mdslide.md._kernels`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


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
    if exponent == 1.0:
        s = rest * inv_r
    else:
        s = (rest * inv_r) ** exponent
    return stiffness * (s * s - s) * inv_r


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
    if exponent == 1.0:
        s = rest / r
    else:
        s = (rest / r) ** exponent
    return stiffness * (s * s - s)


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
