"""landlab_mdslide: a rainfall-driven, particle-based shallow-landslide model for Landlab.

* :mod:`landlab_mdslide.md` -- the block model of Martelloni, Bagnoli and Massaro (no Landlab)
* :mod:`landlab_mdslide.analysis` -- the paper's measurements
"""

from ._version import __version__

__all__ = ["__version__"]
