"""Thread counts give the same bits; the step's stability bound bounds the fastest vibration."""

import numpy as np
import pytest

from landlab_mdslide.md import PAPER, BlockModel
from landlab_mdslide.md import running as md_running
from landlab_mdslide.md.parameters import SLIDING


def _run(threads, params=SLIDING, n_steps=300, **kwargs):
    model = BlockModel.lattice(30, 20, params, seed=4, threads=threads, **kwargs)
    ds = model.run(n_steps, record_every=50)
    return model, ds


@pytest.mark.parametrize("params", [SLIDING, PAPER], ids=["sliding", "paper"])
def test_any_thread_count_gives_the_same_bits(monkeypatch, params):
    serial, ds_serial = _run(1, params)  # 600 blocks: the serial build
    monkeypatch.setattr(md_running, "PARALLEL_MIN_BLOCKS", 10)  # the parallel build from here
    for threads in (1, 2):
        model, ds = _run(threads, params)
        for name in ("x", "y", "vx", "vy"):
            assert np.array_equal(getattr(model, name), getattr(serial, name)), name
        assert np.array_equal(model.trigger_time, serial.trigger_time, equal_nan=True)
        assert model.n_broken == serial.n_broken
        for name in ("kinetic_energy", "potential_energy", "n_moving"):
            assert np.array_equal(ds[name].values, ds_serial[name].values), name
    assert serial.moving.any()


def test_threads_must_be_a_usable_count():
    for bad in (0, -1, 1.5, True, 10**6):
        with pytest.raises(ValueError, match="threads"):
            BlockModel.lattice(3, 3, PAPER, threads=bad)


def _omega_max(model):
    """Largest angular frequency of the linearised bonded lattice (dense eigenproblem)."""
    n = model.n_blocks
    bi, bj, rest, _ = model.bonds()
    stiffness = np.zeros((2 * n, 2 * n))
    p = model.params
    for i, j, r in zip(bi, bj, rest, strict=True):
        e = np.array([model.x[i] - model.x[j], model.y[i] - model.y[j]]) / r
        k = p.exponent * p.stiffness / r * np.outer(e, e)
        for a, b, sign in ((i, i, 1), (j, j, 1), (i, j, -1), (j, i, -1)):
            stiffness[2 * a : 2 * a + 2, 2 * b : 2 * b + 2] += sign * k
    inv_sqrt_m = np.repeat(1.0 / np.sqrt(model.mass), 2)
    eig = np.linalg.eigvalsh(inv_sqrt_m[:, None] * stiffness * inv_sqrt_m[None, :])
    return float(np.sqrt(eig.max()))


def test_the_stability_bound_bounds_the_fastest_vibration_and_is_close_to_it():
    model = BlockModel.lattice(8, 6, PAPER, seed=2)
    omega = _omega_max(model)
    limit = model.stable_dt()
    assert 2.0 / omega >= limit  # a bound: never looser than the truth
    assert 2.0 / omega < 2.0 * limit  # and within a factor 2 of it


def test_a_step_just_inside_the_bound_runs_and_far_beyond_it_is_refused():
    probe = BlockModel.lattice(6, 6, PAPER)
    limit = probe.stable_dt()
    params = PAPER.replace(dt=0.9 * limit, water_per_step=0.0)
    model = BlockModel.lattice(6, 6, params, vx=np.full(36, 0.0))
    model.set_positions(model.x + 0.01 * np.sin(np.arange(36)), model.y)
    model.run(2000, record_every=2000)
    assert np.isfinite(model.potential_energy()) and model.potential_energy() < 1.0
    with pytest.raises(ValueError, match="stability limit"):
        BlockModel.lattice(6, 6, PAPER.replace(dt=1.01 * limit))
