"""Brute-force NumPy versions of the kernels' pair search and pair forces: a test oracle.

O(N^2) and written for clarity, not speed; the tests compare the compiled kernels with these
on random configurations.
"""

from __future__ import annotations

import numpy as np

from .parameters import CUTOFF_TOLERANCE


def pairs_within(x, y, r_max):
    """All pairs ``(i, j)``, ``i < j``, closer than ``r_max``, as a set of tuples."""
    d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    i, j = np.nonzero(np.triu(d <= r_max, k=1))
    return set(zip(i.tolist(), j.tolist(), strict=True))


def pair_force_law(r, rest, stiffness, exponent):
    """``k [(R/r)^(2b) - (R/r)^b]`` on arrays."""
    s = (rest / r) ** exponent
    return stiffness * (s * s - s)


def pair_forces(x, y, bonds, params):
    """Net pair force on every block.

    ``bonds`` maps ``(i, j)`` (``i < j``) to the rest length of an intact bond; every other
    pair within the inclusive cutoff interacts at rest length ``params.spacing``.
    """
    n = x.size
    fx, fy = np.zeros(n), np.zeros(n)
    r_cut = params.cutoff * (1.0 + CUTOFF_TOLERANCE)
    for i in range(n):
        for j in range(i + 1, n):
            dx, dy = x[i] - x[j], y[i] - y[j]
            r = np.hypot(dx, dy)
            if (i, j) in bonds:
                f = pair_force_law(r, bonds[(i, j)], params.stiffness, params.exponent)
            elif r <= r_cut:
                f = pair_force_law(r, params.spacing, params.stiffness, params.exponent)
            else:
                continue
            fx[i] += f * dx / r
            fy[i] += f * dy / r
            fx[j] -= f * dx / r
            fy[j] -= f * dy / r
    return fx, fy


def bond_breaks(r, rest, params):
    """Whether an intact bond of rest length ``rest`` breaks at distance ``r`` (geometry only).

    ``Parameters.bond_rule``: ``"rest"`` breaks past ``rest * cutoff / spacing``, ``"cutoff"``
    (the paper's single interaction range) past ``cutoff``; the cutoff is inclusive.
    """
    r_cut = params.cutoff * (1.0 + CUTOFF_TOLERANCE)
    if params.bond_rule == "cutoff":
        return np.asarray(r) > r_cut
    return np.asarray(r) > np.asarray(rest) * (r_cut / params.spacing)
