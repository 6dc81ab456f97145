"""A numba compiler pipeline that marks array arguments ``noalias`` (C's ``restrict``).

Numba passes each array's data pointer to the compiled function as an argument of its own,
with no promise that two of them do not overlap. A loop that reads through an index array
(``x[bond_i[m]]``) and writes another array (``f[m]``) then cannot be vectorised: LLVM can
check two contiguous ranges for overlap at run time, but not a gather. This pipeline is
numba's own nopython pipeline with one flag set, ``noalias``, the one numba sets itself for
the bodies of parallel loops it has proved free of aliasing.

The promise is the caller's: no two arrays passed to a function compiled with it may
overlap where either is written. :class:`~landlab_mdslide.md.model.BlockModel` holds its
arrays as separate copies and checks it before each run (:func:`disjoint`). Numba marks every
pointer argument, so two more rules hold in the kernels: a function compiled with it returns
none of its arguments (the drivers that return the neighbour list are compiled without it),
and it takes no two views of one array (they share the reference count that numba updates:
the per-block rows are taken inside, from ``blocks``).

Numba's cache does not know the pipeline: after editing this module, clear the kernels'
cache (``landlab_mdslide/md/__pycache__/*.nb*``) or touch ``_kernels.py``.
"""

from __future__ import annotations

import numpy as np

try:  # numpy >= 2
    from numpy.lib.array_utils import byte_bounds
except ImportError:  # pragma: no cover - numpy 1.x
    byte_bounds = np.byte_bounds  # noqa: NPY201
from numba.core.compiler import CompilerBase, DefaultPassBuilder
from numba.core.compiler_machinery import FunctionPass, register_pass
from numba.core.untyped_passes import TranslateByteCode


@register_pass(mutates_CFG=False, analysis_only=True)
class _SetNoAlias(FunctionPass):
    _name = "landlab_mdslide_set_noalias"

    def __init__(self):
        FunctionPass.__init__(self)

    def run_pass(self, state):
        state.flags.noalias = True
        return False


class NoAliasCompiler(CompilerBase):
    """Numba's nopython pipeline with the ``noalias`` flag set on the function's arguments."""

    def define_pipelines(self):
        pipeline = DefaultPassBuilder.define_nopython_pipeline(self.state)
        pipeline.add_pass_after(_SetNoAlias, TranslateByteCode)
        pipeline.finalize()
        return [pipeline]


def disjoint(arrays):
    """Tell whether no two of ``arrays`` share memory (the promise of :class:`NoAliasCompiler`).

    Examples
    --------
    >>> a = np.zeros(4)
    >>> disjoint([a, np.zeros(4)]), disjoint([a, a[1:]])
    (True, False)
    """
    spans = sorted(byte_bounds(a) for a in arrays if a.size)
    return all(lo_next >= hi for (_, hi), (lo_next, _) in zip(spans, spans[1:], strict=False))
