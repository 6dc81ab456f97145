"""Where a warning points: the user's line, not the package's own frames."""

from __future__ import annotations

import os
import sys

#: The ``landlab_mdslide`` package's directory: warnings name the first frame outside it.
_PACKAGE_DIR = os.path.join(os.path.dirname(os.path.dirname(__file__)), "")


def caller_stacklevel():
    """``stacklevel`` that names the first frame outside the ``landlab_mdslide`` package.

    Public calls reach a warning through different frames (``BlockModel.lattice(...)`` and
    ``BlockModel(...)``; ``run_one_step`` and its helpers): it should name the user's line
    either way. Call it from the function that calls :func:`warnings.warn`.
    """
    frame, level = sys._getframe(2), 2  # the caller of warnings.warn is level 1
    while frame is not None and frame.f_code.co_filename.startswith(_PACKAGE_DIR):
        frame, level = frame.f_back, level + 1
    return level
