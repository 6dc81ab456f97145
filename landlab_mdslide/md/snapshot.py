"""The block model's public state object: one :class:`xarray.Dataset` holds a whole model.

:meth:`BlockModel.state <landlab_mdslide.md.model.BlockModel.state>` writes it and
:meth:`BlockModel.from_state <landlab_mdslide.md.model.BlockModel.from_state>` continues it
exactly, bit for bit (after a netCDF round trip too). Its layout:

* per block (dim ``block``), every :class:`~.arrays.Kinematics` field by name;
* the :class:`~.arrays.Ledger` fields by name, each on a dim of its own (``<name>_dim``),
  the neighbour list cut to its entries;
* ``blocks`` (dims ``block_prop, block``): the per-block properties, rows in the order of
  :data:`~._kernels.BLOCK_PROPS`;
* ``fparams``: the :class:`~.arrays.StepParams` as float64 (flags as 0.0 or 1.0, the bond
  rule as its index);
* ``bond_i, bond_j, bond_rest, bond_alive`` (dim ``bond``): every bond made, with the
  kernels' flags;
* ``surface_layers`` (dims ``layer, zone_x, zone_y``) and the attributes ``surface_x0``,
  ``surface_y0``, ``surface_cell``, ``surface_bounded`` and, for an affine surface,
  ``surface_affine``;
* the attributes of the parameters (``Parameters.to_attrs``), ``seed`` and
  ``quiescent_skip``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from . import _checks
from .arrays import (
    Kinematics,
    Ledger,
    bond_tables,
    step_params_array,
    step_params_from_array,
)
from .parameters import BlockParameters, Parameters
from .surface import Surface

#: Names of the saved bond arrays.
BOND_NAMES = ("bond_i", "bond_j", "bond_rest", "bond_alive")


def _own_dim(name):
    """Return the netCDF dimensions of a saved bookkeeping array: one of its own."""
    return (f"{name}_dim",)


def _surface_attrs(surface):
    attrs = {
        "surface_x0": surface.x0,
        "surface_y0": surface.y0,
        "surface_cell": surface.cell,
        "surface_bounded": int(surface.bounded),
    }
    if surface.affine_map is not None:
        attrs["surface_affine"] = list(surface.affine_map)
    return attrs


def model_state(model) -> xr.Dataset:
    """Return the state of ``model`` as a Dataset of copies (see the module docstring)."""
    data = {name: (("block",), a.copy()) for name, a in model._kin._asdict().items()}
    ledger = model._ledger._replace(nbr_j=model._ledger.nbr_j[: int(model._ledger.nlist[0])])
    data.update({name: (_own_dim(name), a.copy()) for name, a in ledger._asdict().items()})
    data["blocks"] = (("block_prop", "block"), model._blocks.copy())
    data["fparams"] = (_own_dim("fparams"), step_params_array(model._step_params))
    b = model._bond_record()
    bond_arrays = (b.i.copy(), b.j.copy(), b.rest_table[b.rest_kind], b.alive.copy())
    for name, values in zip(BOND_NAMES, bond_arrays, strict=True):  # flags as they are
        data[name] = ("bond", values)  # from_state builds the rest from these
    data["surface_layers"] = (("layer", "zone_x", "zone_y"), model.surface.layers)
    attrs = {
        **model.params.to_attrs(),
        "seed": model.seed,
        "quiescent_skip": int(model.quiescent_skip),
        **_surface_attrs(model.surface),
    }
    return xr.Dataset(data, attrs=attrs)


def _saved(state, name):
    if name not in state:
        raise ValueError(f"BlockModel state is invalid: it has no {name!r}")
    return np.array(state[name].values, order="C")


def _surface(state):
    attrs = state.attrs
    return Surface(
        float(attrs["surface_x0"]),
        float(attrs["surface_y0"]),
        float(attrs["surface_cell"]),
        state["surface_layers"].values,
        affine_map=None if "surface_affine" not in attrs else tuple(attrs["surface_affine"]),
        bounded=bool(attrs["surface_bounded"]),
    )


def _step_params(state):
    fparams = _saved(state, "fparams")
    if fparams.shape != (_checks.N_FPARAMS,) or fparams.dtype != np.float64:
        raise ValueError(
            f"BlockModel state is invalid: fparams has shape {fparams.shape} and dtype "
            f"{fparams.dtype}, not ({_checks.N_FPARAMS},) float64"
        )
    return step_params_from_array(fparams)


def model_from_state(cls, state: xr.Dataset):
    """Rebuild a ``cls`` model saved by :func:`model_state`; it owns copies of the arrays."""
    self = cls.__new__(cls)
    paper = "slope_deg" in state.attrs
    self.params = (Parameters if paper else BlockParameters).from_attrs(state.attrs)
    self.seed = int(state.attrs["seed"])
    self.quiescent_skip = bool(state.attrs["quiescent_skip"])
    self._step_params = _step_params(state)
    self.surface = _surface(state)
    self.edge_reached = False
    self._kin = Kinematics(*(_saved(state, name) for name in Kinematics._fields))
    n = self._kin.x.size
    self._ledger = Ledger(*(_saved(state, name) for name in Ledger._fields))
    self._blocks = _saved(state, "blocks")
    self._set_bonds(bond_tables(*(_saved(state, name) for name in BOND_NAMES), n))
    self.threads = _checks.threads(None)
    self._info = np.zeros(4, dtype=np.int64)
    _checks.check_state(self)
    self._check_stability()
    return self
