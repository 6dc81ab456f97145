import math
import time

import numpy as np
import pytest
import xarray as xr

from landlab_mdslide.analysis import analytic_trigger_time
from landlab_mdslide.md import BlockModel, Parameters


@pytest.mark.parametrize("skip", [True, False])
def test_independent_blocks_trigger_at_the_analytic_time(uniform_params, rng, skip):
    p = uniform_params.replace(stiffness=0.0)
    mass = rng.uniform(0.6, 1.6, 80)
    model = BlockModel(np.arange(80) * 2.0, np.zeros(80), mass, p, quiescent_skip=skip)
    model.run(600, record_every=600)
    expected = analytic_trigger_time(mass, p)
    assert np.isfinite(expected).all() and np.isfinite(model.trigger_time).all()
    assert np.abs(model.trigger_time - expected).max() < p.dt
    # the step is the first one at or after T
    assert np.array_equal(np.rint(model.trigger_time / p.dt), np.ceil(expected / p.dt - 1e-9))


@pytest.mark.parametrize("cohesion", [0.0, 0.05, 0.2])
def test_analytic_time_solves_the_corrected_int4(uniform_params, cohesion):
    p = uniform_params
    m = np.array([0.7, 1.0, 1.4])
    t = analytic_trigger_time(m, p, cohesion=cohesion)
    a = p.slope_rad
    mu0, mu1, dw = p.mu_s, p.mu_slow, p.water_per_step / p.dt
    A0, B0 = (mu0 - mu1) * m, (mu0 - mu1) * dw
    A, B = (math.tan(a) - mu1) * m, (math.tan(a) - mu1) * dw
    Kc = A - cohesion / (p.g * math.cos(a))
    assert np.allclose((A0 + B0 * t) / (Kc + B * t), np.exp(p.w0 * t), rtol=1e-9)


def test_analytic_time_without_a_root_is_inf(uniform_params):
    p = uniform_params
    assert analytic_trigger_time(1.0, p.replace(mu_slow=0.7, mu_dlow=0.7)) == math.inf
    assert analytic_trigger_time(1.0, p.replace(water_per_step=0.0)) == math.inf
    assert analytic_trigger_time(1.0, p.replace(slope_deg=60.0)) == 0.0
    # heavy cohesion is never overcome when the rain adds no weight
    dry = p.replace(water_per_step=0.0, w0=0.0, mu_s=0.5, mu_slow=0.5)
    assert analytic_trigger_time(1.0, dry, cohesion=100.0) == math.inf
    assert analytic_trigger_time(1.0, dry, cohesion=0.0) == 0.0
    assert analytic_trigger_time([1.0, 2.0], dry, cohesion=100.0).shape == (2,)


def test_lattice_first_block_moves_at_the_analytic_time(uniform_params):
    model = BlockModel.lattice(12, 6, uniform_params, seed=4)
    fx, fy = model.pair_force_vectors
    assert np.abs(fx).max() == 0.0 and np.abs(fy).max() == 0.0  # force-free start
    model.run(400, record_every=400)
    first = np.nanmin(model.trigger_time)
    expected = analytic_trigger_time(model.mass, uniform_params).min()
    assert abs(first - expected) < uniform_params.dt
    assert first >= expected


def test_quiescent_skip_reproduces_plain_stepping(uniform_params):
    runs = []
    for skip in (True, False):
        model = BlockModel.lattice(20, 8, Parameters(), seed=7, quiescent_skip=skip)
        ds = model.run(700, record_every=5)
        runs.append(ds.drop_attrs())
    assert int(runs[0].n_moving.max()) > 0  # something happened after the skip
    xr.testing.assert_identical(runs[0], runs[1])


def test_quiescent_skip_with_frozen_pair_forces_matches_stepping():
    # block 1 is kicked downslope, stretches its bond to block 0 and sticks: all is quiet
    # with a non-zero bond force, until the rain weakens block 0 enough for that force to
    # pull it loose. The skip must find that step exactly.
    p = Parameters(
        mu_s=0.8,
        mu_slow=0.6,
        mu_d=0.75,
        mu_dlow=0.75,
        friction_sd=0.0,
        cohesion_sd=0.0,
        stiffness=4.0,
    )
    alone = analytic_trigger_time(1.0, p)
    out = []
    for skip in (True, False):
        model = BlockModel(
            [0.0, 1.0], [0.0, 0.0], [1.0, 1.0], p, vx=[0.0, 1.0], quiescent_skip=skip
        )
        out.append(model.run(1000, record_every=1).drop_attrs())
    moving = out[1].n_moving.values
    quiet = int(np.argmax(moving == 0))
    assert quiet > 0 and moving[quiet:].max() > 0  # quiet, then motion again
    assert np.abs(model.pair_force_vectors[0]).max() > 0
    assert np.isfinite(model.trigger_time[0]) and alone == math.inf  # the bond did it
    xr.testing.assert_identical(out[0], out[1])


def test_quiescent_skip_is_cheap():
    # A dry slope (no rain: no wetting, no weight gain) never fails, so every step is quiet
    # and the skip crosses the whole run in one trigger search (it finds none, jumps the
    # clock to the end and fills the records it passes with the unchanged state). Skipping
    # and stepping give the same bits (checked below), so only the work tells them apart:
    # the CPU time of 10**7 steps of 100 blocks is bounded. Measured on a 2-core machine:
    # ~1-2 ms with the skip; ~0.08 s per 10**5 steps without it, so ~8 s here. The 0.5 s
    # bound leaves a slow runner >100x headroom and fails by >10x if the skip were disabled
    # or stopped trusting the search (10**6 steps would not do: stepping them takes ~0.8 s).
    # process_time, not wall time: other processes' load does not count; the kernels are
    # compiled (or loaded from the cache) before the timed call.
    n = 10**7
    p = Parameters(water_per_step=0.0)
    BlockModel.lattice(2, 2, p, seed=0).run(2, record_every=1)
    model = BlockModel.lattice(10, 10, p, seed=0)
    x0, y0 = model.x.copy(), model.y.copy()
    assert model.quiet_steps(n) == n  # no block would move in the whole run
    start = time.process_time()
    ds = model.run(n, record_every=n // 10)
    cpu = time.process_time() - start
    assert model.step == n and not model.moving.any()
    assert ds.step.values.tolist() == list(range(n // 10, n + 1, n // 10))
    for name, initial in (("x", x0), ("y", y0), ("vx", 0.0), ("vy", 0.0), ("moving", False)):
        assert (ds[name].values == initial).all(), name
    for name in ("n_moving", "n_started", "n_broken", "kinetic_energy", "potential_energy"):
        assert (ds[name].values == 0).all(), name
    assert cpu < 0.5, f"{n} quiet steps of 100 blocks took {cpu:.2f} s of CPU: no skip?"
    # plain stepping reaches the same state, bit for bit, at a step both models reach
    stepped = BlockModel.lattice(10, 10, p, seed=0, quiescent_skip=False)
    skipped = BlockModel.lattice(10, 10, p, seed=0)
    a, b = stepped.run(3000, record_every=300), skipped.run(3000, record_every=300)
    xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
    for name in ("x", "y", "vx", "vy", "trigger_time"):
        for other in (skipped, model):
            assert np.array_equal(getattr(stepped, name), getattr(other, name), equal_nan=True)
