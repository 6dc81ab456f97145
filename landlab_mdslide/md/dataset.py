"""Records of a block-model run as a self-describing :class:`xarray.Dataset`."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .._version import __version__
from . import _kernels as K

#: Units of the paper's nondimensional system (length L, mass M, time T).
PAPER_UNITS = {"length": "L", "mass": "M", "time": "T"}


def _units(units):
    L, M, T = units["length"], units["mass"], units["time"]
    return {
        "length": L,
        "time": T,
        "mass": M,
        "speed": f"{L} {T}-1",
        "energy": f"{M} {L}2 {T}-2",
        "count": "1",
    }


def _record_scalars(scal, var):
    """Return the Dataset variables of the per-record scalars of the kernels' records."""
    return {
        "kinetic_energy": var(
            ("time",), scal[:, K.KE], "energy", "total kinetic energy, sum of m* v^2 / 2"
        ),
        "potential_energy": var(("time",), scal[:, K.PE], "energy", "total pair energy"),
        "n_moving": var(
            ("time",), scal[:, K.N_MOVING].astype(np.int64), "count", "number of moving blocks"
        ),
        "n_started": var(
            ("time",),
            scal[:, K.N_STARTED].astype(np.int64),
            "count",
            "blocks that started to move since the previous record",
        ),
        "n_stopped": var(
            ("time",),
            scal[:, K.N_STOPPED].astype(np.int64),
            "count",
            "blocks that stuck again since the previous record",
        ),
        "n_broken": var(
            ("time",),
            scal[:, K.N_BROKEN].astype(np.int64),
            "count",
            "bonds broken since the start of the model",
        ),
        "x_com": var(
            ("time",), scal[:, K.X_COM], "length", "downslope centre of mass (weights m* = m + w)"
        ),
        "y_com": var(("time",), scal[:, K.Y_COM], "length", "cross-slope centre of mass"),
    }


def build_dataset(model, records, steps, units=PAPER_UNITS):
    """Turn the arrays filled by the kernel into a Dataset.

    Variables: per record and block ``x, y, vx, vy, moving``; per block ``mass, water,
    trigger_time, x0, y0``; per record ``kinetic_energy, potential_energy, n_moving,
    n_started, n_stopped, n_broken, x_com, y_com, com_shift``. Every variable has ``units`` and
    ``long_name``; the attributes hold every parameter, the seed, the package version and a
    history line, so ``to_netcdf`` writes a complete record.

    Examples
    --------
    :meth:`BlockModel.run` calls it:

    >>> from landlab_mdslide.md import PAPER, BlockModel
    >>> ds = BlockModel.lattice(3, 2, PAPER).run(10, record_every=5)
    >>> dict(ds.sizes), ds.x.attrs["units"], ds.kinetic_energy.attrs["units"]
    ({'time': 2, 'block': 6}, 'L', 'M L2 T-2')
    """
    u = _units(units)
    p = model.params
    time = np.asarray(steps, dtype=np.float64) * p.dt
    # the weights m* = m + w(step) of each record (water rates are constant within a run)
    m_star = model.wet_mass_at(steps)
    com_shift = (
        np.sum(m_star * (records["x"] - model.x0), axis=1) / m_star.sum(axis=1)
        if len(steps)
        else np.empty(0)
    )

    def var(dims, data, unit, long_name, **extra):
        return (dims, data, {"units": u[unit], "long_name": long_name, **extra})

    tb = ("time", "block")
    data_vars = {
        "x": var(tb, records["x"], "length", "downslope position"),
        "y": var(tb, records["y"], "length", "cross-slope position"),
        "vx": var(tb, records["vx"], "speed", "downslope velocity"),
        "vy": var(tb, records["vy"], "speed", "cross-slope velocity"),
        "moving": (
            tb,
            records["moving"].astype(bool),
            {"long_name": "block is moving", "units": "1"},
        ),
        "mass": var(("block",), model.mass, "mass", "dry mass m"),
        "water": var(("block",), model.water, "mass", "absorbed water w at the end of the run"),
        "trigger_time": var(
            ("block",),
            model.trigger_time,
            "time",
            "model time of the first motion (NaN: never moved)",
        ),
        "x0": var(("block",), model.x0, "length", "initial downslope position"),
        "y0": var(("block",), model.y0, "length", "initial cross-slope position"),
        **_record_scalars(records["scalars"], var),
        "com_shift": var(
            ("time",),
            com_shift,
            "length",
            "downslope shift of the centre of mass from the initial positions, "
            "sum m* (x - x0) / sum m*",
        ),
    }
    coords = {
        "time": ("time", time, {"units": u["time"], "long_name": "model time"}),
        "step": (
            "time",
            np.asarray(steps, dtype=np.int64),
            {"units": "1", "long_name": "step number"},
        ),
        "block": ("block", np.arange(model.n_blocks), {"long_name": "block index"}),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=_attrs(model, steps, units))


def _attrs(model, steps, units):
    """Return the attributes of a run's Dataset: parameters, seed, version, history."""
    span = f"steps {steps[0]}..{steps[-1]}" if len(steps) else "no records"
    return {
        **model.params.to_attrs(),
        "seed": model.seed,
        "quiescent_skip": int(model.quiescent_skip),
        "n_bonds": model.n_bonds,
        "unit_system": ", ".join(f"{k}: {v}" for k, v in units.items()),
        "landlab_mdslide_version": __version__,
        # no wall-clock time: the same seed and calls must give an identical Dataset
        "history": f"landlab_mdslide {__version__} BlockModel.run: {span}",
    }
