"""landlab_mdslide: a rainfall-driven, particle-based shallow-landslide model for Landlab.

* :class:`MDShallowLandslider` -- the Landlab component (grid <-> blocks)
* :mod:`landlab_mdslide.md` -- the block model of Martelloni, Bagnoli and Massaro (no Landlab)
* :mod:`landlab_mdslide.analysis` -- the paper's measurements
"""

from ._version import __version__
from .component import BurstCostWarning, MDShallowLandslider

__all__ = ["BurstCostWarning", "MDShallowLandslider", "__version__"]
