"""The paper's 2D molecular-dynamics block model, with no Landlab in it.

``Parameters`` holds every quantity of the paper's model (its lattice, rain and rough surface
included), ``BlockParameters`` only what the block model itself uses, ``BlockModel`` owns the
blocks and runs the compiled kernels (:mod:`._kernels`) on its arrays, grouped by name in
:mod:`.arrays`, ``Surface`` is the sliding surface, and :mod:`.forces` has the scalar laws.
"""

from .forces import pair_energy, pair_force, wet_friction
from .model import BlockModel, kernels_compiled
from .parameters import PAPER, BlockParameters, Parameters
from .surface import Surface

__all__ = [
    "BlockModel",
    "BlockParameters",
    "PAPER",
    "Parameters",
    "Surface",
    "kernels_compiled",
    "pair_energy",
    "pair_force",
    "wet_friction",
]
