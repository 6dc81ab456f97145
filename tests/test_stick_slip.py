import math

import numpy as np
import pytest

from landlab_mdslide.md import BlockModel, Parameters

DRY = dict(water_per_step=0.0, friction_sd=0.0, cohesion_sd=0.0, viscosity=0.0, stiffness=0.0)


def _threshold_cohesion(p, mass):
    """Cohesion at which a dry block's weight exactly balances friction plus cohesion."""
    a = p.slope_rad
    return mass * p.g * (math.sin(a) - math.cos(a) * p.mu_s)


@pytest.mark.parametrize("skip", [False, True])
def test_block_just_below_threshold_stays_exactly_at_rest(skip):
    p = Parameters(slope_deg=40.0, mu_s=0.8, mu_slow=0.8, **DRY)
    c = _threshold_cohesion(p, 1.0) * (1 + 1e-9) + 1e-12
    p = p.replace(cohesion_mean=c)
    model = BlockModel([3.0], [2.0], [1.0], p, quiescent_skip=skip)
    ds = model.run(10_000, record_every=1)
    assert (ds.x.values == 3.0).all() and (ds.y.values == 2.0).all()
    assert (ds.vx.values == 0.0).all() and not ds.moving.values.any()
    assert np.isnan(model.trigger_time[0])


def test_block_just_above_threshold_moves():
    p = Parameters(slope_deg=40.0, mu_s=0.8, mu_slow=0.8, **DRY)
    p = p.replace(cohesion_mean=_threshold_cohesion(p, 1.0) * (1 - 1e-9))
    model = BlockModel([3.0], [2.0], [1.0], p)
    ds = model.run(200, record_every=1)
    assert model.trigger_time[0] == p.dt  # the first step
    assert ds.x.values[-1, 0] > 3.0 and ds.moving.values[-1, 0]


def test_sliding_block_decelerates_sticks_and_never_reverses():
    # slope gentler than the dynamic friction: tan(20 deg) = 0.364 < mu_d = 0.5
    p = Parameters(
        slope_deg=20.0,
        mu_s=0.6,
        mu_slow=0.6,
        mu_d=0.5,
        mu_dlow=0.5,
        cohesion_mean=0.0,
        v_threshold=1e-3,
        **{**DRY, "viscosity": 0.01},
    )
    model = BlockModel([0.0], [0.0], [1.0], p, vx=[2.0], vy=[0.3])
    ds = model.run(3000, record_every=1)
    vx, vy = ds.vx.values[:, 0], ds.vy.values[:, 0]
    speed = np.hypot(vx, vy)
    assert (vx >= 0).all() and (vy >= 0).all()  # never reverses
    assert (np.diff(speed) <= 1e-15).all()  # decelerates
    stop = int(np.argmax(~ds.moving.values[:, 0]))
    assert stop > 0 and not ds.moving.values[stop:, 0].any()  # sticks for good
    assert (speed[stop:] == 0).all() and np.ptp(ds.x.values[stop:, 0]) == 0.0


def test_stopping_distance_of_a_sliding_block():
    p = Parameters(
        slope_deg=20.0,
        mu_s=0.6,
        mu_slow=0.6,
        mu_d=0.5,
        mu_dlow=0.5,
        cohesion_mean=0.0,
        v_threshold=1e-3,
        **DRY,
    )
    model = BlockModel([0.0], [0.0], [1.0], p, vx=[2.0])
    model.run(1000, record_every=1000)
    decel = p.g * (p.mu_d * math.cos(p.slope_rad) - math.sin(p.slope_rad))
    assert not model.moving[0]
    assert model.x[0] == pytest.approx(2.0**2 / (2 * decel), abs=2.0 * p.dt)
