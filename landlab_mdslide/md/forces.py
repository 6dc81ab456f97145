"""Scalar force laws of the block model: the 2-1 pair law and the wet-friction decay.

Each law is a compiled scalar function of plain numbers, usable from Python (for tests and
plots) and inlined into the kernels of :mod:`landlab_mdslide.md._kernels`.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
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


@njit(cache=True)
def _power_integral(r, rest, p):
    # integral of (rest / u)^p du from rest to r
    if p == 1.0:
        return rest * math.log(r / rest)
    return rest * ((r / rest) ** (1.0 - p) - 1.0) / (1.0 - p)


@njit(cache=True)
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


@njit(cache=True)
def wet_friction(mu_dry, mu_wet, water, water_ref):
    """Friction coefficient of a block that has absorbed ``water``.

    Paper eq. 3 (static) and 4 (dynamic), corrected: the printed forms carry an extra leading
    ``mu_s`` (``mu_d``) factor and ``exp(+w0 t)`` in the second term. Implemented as
    ``mu = mu_dry e^(-w/w_ref) + mu_wet (1 - e^(-w/w_ref))``, which is the paper's
    ``e^(-w0 t)`` clock under its uniform rain (``w = t dw/dt``, ``w_ref = (dw/dt) / w0``).

    Examples
    --------
    >>> wet_friction(0.8, 0.5, 0.0, 1.0)
    0.8
    >>> wet_friction(0.8, 0.5, 1e9, 1.0)
    0.5
    """
    decay = math.exp(-water / water_ref)
    return mu_wet + (mu_dry - mu_wet) * decay
