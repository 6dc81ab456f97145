"""landlab_mdslide: a rainfall-driven, particle-based shallow-landslide model for Landlab.

* :class:`MDShallowLandslider` -- the Landlab component (grid <-> blocks), its options
  (:class:`SliderOptions`) and its state between steps (:class:`SliderState`)
* :mod:`landlab_mdslide.grid` -- the step pipeline the component runs
* :mod:`landlab_mdslide.md` -- the block model of Martelloni, Bagnoli and Massaro (no Landlab)
* :mod:`landlab_mdslide.analysis` -- the paper's measurements
"""

from ._version import __version__
from .component import BurstCostWarning, MDShallowLandslider, SliderOptions, SliderState

__all__ = [
    "BurstCostWarning",
    "MDShallowLandslider",
    "SliderOptions",
    "SliderState",
    "__version__",
]
