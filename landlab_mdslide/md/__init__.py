"""The paper's 2D molecular-dynamics block model, with no Landlab in it.

``Parameters`` holds every quantity of the paper's model (its lattice, rain and rough surface
included), ``BlockParameters`` only what the block model itself uses, ``BlockModel`` owns the
blocks and runs the compiled kernels on its arrays, and ``Surface`` is the sliding surface.

Modules: :mod:`.forces` has every law, once (pair law, dashpot, wet friction, Voellmy, the
stability and skip bounds); :mod:`.model` builds the model (with :mod:`.editing`, its block
operations, :mod:`.running`, its runs, and :mod:`.snapshot`, its public state object);
:mod:`.arrays` names the groups of arrays the kernels take; :mod:`._kernels` is the step,
:mod:`.neighbours` the Verlet list and :mod:`.zones` the zone lookup of the surface
(:mod:`.surface`); :mod:`.dataset` writes a run's records.
"""

from .forces import pair_energy, pair_force, stable_dt_bound, wet_friction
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
    "stable_dt_bound",
    "wet_friction",
]
