"""The paper's 2D molecular-dynamics block model, with no Landlab in it.

``Parameters`` holds every model quantity, ``BlockModel`` owns the blocks and runs the compiled
kernels, ``Surface`` is the rough sliding surface, and :mod:`.forces` has the scalar laws.
"""

from .forces import pair_energy, pair_force, wet_friction
from .model import BlockModel
from .parameters import PAPER, Parameters
from .surface import Surface

__all__ = [
    "BlockModel",
    "PAPER",
    "Parameters",
    "Surface",
    "pair_energy",
    "pair_force",
    "wet_friction",
]
