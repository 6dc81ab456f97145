"""The samples behind the paper's Tables 1 and 2, and the centre of mass of eq. int5."""

import numpy as np
import pytest
import xarray as xr

from landlab_mdslide.analysis import (
    centre_of_mass_start_time,
    inter_event_times,
    kinetic_energy_increments,
    onset_steps,
)
from landlab_mdslide.analysis.kinematics import KE_INCREMENT_DEFINITIONS
from landlab_mdslide.analysis.triggering import centre_of_mass_shift, onset_mask
from landlab_mdslide.md import BlockModel, Parameters

N_BLOCKS = 4
SLIDING = Parameters(mu_slow=0.55, mu_dlow=0.56)  # wet friction below tan(alpha): it slides
STICK_SLIP = Parameters(mu_slow=0.57)  # just below tan(30 deg): blocks slip, stick, slip again


def _record(total_ke, n_started, **extra):
    """A hand-made record: total kinetic energy of N_BLOCKS blocks, starts per step."""
    n = len(total_ke)
    return xr.Dataset(
        {
            "kinetic_energy": ("time", np.asarray(total_ke, float) * N_BLOCKS, {"units": "E"}),
            "n_started": ("time", np.asarray(n_started, np.int64)),
            **extra,
        },
        coords={"block": np.arange(N_BLOCKS), "step": ("time", np.arange(1, n + 1))},
        attrs={"dt": 0.5},
    )


@pytest.fixture(scope="module")
def run():
    with pytest.warns(UserWarning, match="held in place by its kinetic friction"):
        model = BlockModel.lattice(20, 6, STICK_SLIP, seed=0)  # the preset's point
    return model.run(1000, record_every=1)


# ----------------------------------------------------------------- signed and absolute


def test_signed_is_the_default_and_sums_to_the_net_change():
    ke = [0.0, 3.0, 1.0, 1.0, 6.0, 2.5]
    ds = _record(ke, [0] * 6)
    inc = kinetic_energy_increments(ds)
    xr.testing.assert_identical(inc, kinetic_energy_increments(ds, "signed"))
    assert inc.values.tolist() == [3.0, -2.0, 0.0, 5.0, -3.5]
    assert inc.sum() == pytest.approx(ke[-1] - ke[0])
    assert kinetic_energy_increments(ds, "absolute").values.tolist() == [3.0, 2.0, 0.0, 5.0, 3.5]


def test_signed_increments_of_a_run_sum_to_its_net_change(run):
    inc = kinetic_energy_increments(run, "signed")
    ke = run.kinetic_energy.values / run.sizes["block"]
    assert inc.sizes["time"] == run.sizes["time"] - 1
    assert float(inc.sum()) == pytest.approx(ke[-1] - ke[0], rel=1e-9, abs=1e-15)
    assert (inc < 0).any() and (inc > 0).any()
    np.testing.assert_array_equal(kinetic_energy_increments(run, "absolute"), np.abs(inc))


def test_unknown_definition_is_rejected():
    assert KE_INCREMENT_DEFINITIONS == ("signed", "absolute", "event")
    with pytest.raises(ValueError, match="definition"):
        kinetic_energy_increments(_record([0.0, 1.0], [0, 1]), "per_block")


# ------------------------------------------------------------------------------ events


def test_two_events_give_two_increments_of_known_size():
    # quiet at KE 1; event 1 starts at record 2 and rises to 7 (peak at record 4), decays;
    # event 2 starts at record 8 from 2, rises to 5 (peak at record 9), decays
    ke = [1.0, 1.0, 3.0, 5.0, 7.0, 4.0, 2.0, 2.0, 4.0, 5.0, 3.0, 3.0]
    started = [0, 0, 2, 0, 0, 0, 0, 0, 1, 0, 0, 0]
    ev = kinetic_energy_increments(_record(ke, started), "event")
    assert ev.dims == ("event",)
    assert ev.values.tolist() == [7.0 - 1.0, 5.0 - 2.0]
    assert ev.onset_step.values.tolist() == [3, 9]  # steps are record index + 1
    assert ev.end_step.values.tolist() == [5, 10]


def test_consecutive_onset_records_are_one_event():
    ke = [0.0, 1.0, 2.0, 4.0, 3.0]
    ev = kinetic_energy_increments(_record(ke, [0, 1, 1, 1, 0]), "event")
    assert ev.values.tolist() == [4.0]


def test_an_event_still_rising_ends_before_the_next_onset():
    # event 1 (onset record 1) rises through a quiet record into event 2 (onset record 3):
    # event 1 ends at record 2, event 2 takes the rise from there to the peak at record 4
    ke = [0.0, 1.0, 2.0, 4.0, 8.0, 1.0]
    ev = kinetic_energy_increments(_record(ke, [0, 1, 0, 1, 0, 0]), "event")
    assert ev.values.tolist() == [2.0, 6.0]
    assert ev.values.sum() == 8.0  # the whole rise, shared without overlap
    assert ev.end_step.values.tolist() == [3, 5]


def test_unclosed_events_are_left_out_and_a_loss_is_kept():
    # onset at the first record: no energy before it; the last event is still rising at the
    # end of the record: no peak
    ke = [5.0, 6.0, 2.0, 2.0, 3.0, 4.0]
    assert kinetic_energy_increments(_record(ke, [1, 0, 0, 0, 1, 0]), "event").size == 0
    # an onset while the moving blocks slow down more than the new ones gain: a loss
    ke = [5.0, 5.0, 4.0, 3.0, 3.0]
    ev = kinetic_energy_increments(_record(ke, [0, 0, 1, 0, 0]), "event")
    assert ev.values.tolist() == [-1.0]


def test_events_of_first_motions_only():
    # records 2 and 6 have starts; only record 2's is a block's first motion (steps 3)
    ke = [0.0, 0.0, 2.0, 3.0, 1.0, 1.0, 2.0, 1.0]
    started = [0, 0, 1, 0, 0, 0, 1, 0]
    ds = _record(ke, started, trigger_time=("block", [1.5, np.nan, 1.5, np.nan]))  # dt 0.5
    assert kinetic_energy_increments(ds, "event").values.tolist() == [3.0, 1.0]
    assert kinetic_energy_increments(ds, "event", retriggers=False).values.tolist() == [3.0]


def test_events_of_a_run_are_its_energy_between_onset_and_peak(run):
    ev = kinetic_energy_increments(run, "event")
    ke = run.kinetic_energy.values / run.sizes["block"]
    index = {int(s): k for k, s in enumerate(run.step.values)}
    on = np.array([index[int(s)] for s in ev.onset_step.values])
    end = np.array([index[int(s)] for s in ev.end_step.values])
    assert ev.size > 3
    assert (end >= on).all() and (on[1:] > end[:-1]).all()  # ordered, never overlapping
    np.testing.assert_allclose(ev.values, ke[end] - ke[on - 1], rtol=0, atol=0)
    started = run.n_started.values
    assert (started[on] > 0).all() and (started[on - 1] == 0).all()
    # each ends at its first peak, or just before the next onset while still rising (the
    # onset of an event that is itself left out, still rising at the end, counts too)
    cut = np.isin(end + 1, np.flatnonzero((started[1:] > 0) & (started[:-1] == 0)) + 1)
    assert (end < ke.size - 1).all() and ((ke[end + 1] <= ke[end]) | cut).all()
    assert all((np.diff(ke[a : b + 1]) > 0).all() for a, b in zip(on, end, strict=True))


# ----------------------------------------------------------------------------- onsets


def test_retriggers_count_as_onsets_unless_told_not_to():
    # block 0 starts at step 2, sticks, starts again at step 5; block 1 first moves at step 7
    ds = xr.Dataset(
        {
            "n_started": ("time", [0, 1, 0, 0, 1, 0, 1]),
            "trigger_time": ("block", [0.2, 0.7]),
        },
        coords={"step": ("time", np.arange(1, 8))},
        attrs={"dt": 0.1},
    )
    assert onset_steps(ds).tolist() == [2, 5, 7]
    assert onset_steps(ds, retriggers=False).tolist() == [2, 7]
    assert inter_event_times(ds).tolist() == [3, 2]
    assert inter_event_times(ds, retriggers=False).tolist() == [5]
    with pytest.raises(ValueError, match="dt"):
        onset_mask(ds.drop_attrs(), retriggers=False)


def test_first_motions_of_a_run_are_the_steps_of_its_trigger_times(run):
    first = onset_steps(run, retriggers=False)
    trigger = run.trigger_time.values
    steps = np.unique(np.rint(trigger[np.isfinite(trigger)] / STICK_SLIP.dt).astype(int))
    assert first.size > 3
    np.testing.assert_array_equal(first, steps)
    every = onset_steps(run)
    assert np.isin(first, every).all() and every.size > first.size  # blocks re-trigger


# ----------------------------------------------------------------------- centre of mass


@pytest.mark.parametrize("record_every", [1, 3])
def test_centre_of_mass_fallback_agrees_with_the_record(record_every):
    model = BlockModel.lattice(20, 6, SLIDING, seed=0)
    model.run(300, record_every=record_every)  # a second call: water at the start too
    ds = model.run(300, record_every=record_every)
    bare = ds.drop_vars("com_shift")
    assert float(ds.com_shift.max()) > 0.1
    np.testing.assert_allclose(centre_of_mass_shift(bare), ds.com_shift, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(centre_of_mass_shift(ds), ds.com_shift)
    for eps in (1e-3, 0.05):
        t = centre_of_mass_start_time(ds, eps)
        assert np.isfinite(t) and centre_of_mass_start_time(bare, eps) == t
    # the water of the end of the run at every record is another centre of mass
    weight = ds.mass + ds.water
    fixed = ((ds.x - ds.x0) * weight).sum("block") / weight.sum("block")
    assert np.abs(fixed - ds.com_shift).max() > 1e-6


def test_centre_of_mass_fallback_with_per_block_rain_and_per_record_water():
    rate = np.linspace(0.0, 0.001, 120)
    model = BlockModel.lattice(20, 6, SLIDING, seed=1, water_rate=rate)
    ds = model.run(500, record_every=5)
    bare = ds.drop_vars("com_shift")
    np.testing.assert_allclose(
        centre_of_mass_shift(bare, water_rate=rate), ds.com_shift, rtol=1e-12, atol=1e-15
    )
    # water given per record is used as it is
    assert float(ds.com_shift.max()) > 0.01
    water = ds.water.values - np.outer(ds.step.values[-1] - ds.step.values, rate)
    per_record = bare.assign(water=(("time", "block"), water))
    np.testing.assert_allclose(centre_of_mass_shift(per_record), ds.com_shift, rtol=1e-12)


def test_centre_of_mass_of_a_dry_record_weighs_the_dry_masses():
    x0 = np.array([0.0, 1.0])
    x = np.array([[0.0, 1.0], [0.0, 1.4], [0.5, 1.4]])
    ds = xr.Dataset(
        {"x": (("time", "block"), x), "x0": ("block", x0), "mass": ("block", [1.0, 3.0])},
        coords={"time": [1.0, 2.0, 3.0], "step": ("time", [1, 2, 3])},
    )
    np.testing.assert_allclose(centre_of_mass_shift(ds), [0.0, 0.3, 0.425])
    assert centre_of_mass_start_time(ds, 0.4) == 3.0


def test_centre_of_mass_without_rain_weighs_the_water_it_holds():
    x0 = np.array([0.0, 1.0])
    ds = xr.Dataset(
        {
            "x": (("time", "block"), [[0.0, 1.0], [0.0, 2.0]]),
            "x0": ("block", x0),
            "mass": ("block", [1.0, 1.0]),
            "water": ("block", [2.0, 0.0]),
        },
        coords={"time": [1.0, 2.0]},
    )
    np.testing.assert_allclose(centre_of_mass_shift(ds), [0.0, 0.25])  # m* = (3, 1)
    with pytest.raises(ValueError, match="step"):
        centre_of_mass_shift(ds, water_rate=0.1)


def test_events_of_a_kinetic_energy_that_only_rises_are_open():
    import xarray as xr

    from landlab_mdslide.analysis import kinetic_energy_increments

    ds = xr.Dataset(
        {"kinetic_energy": ("time", [0.0, 1.0, 2.0, 3.0]), "n_started": ("time", [0, 1, 0, 0])},
        coords={"step": ("time", [1, 2, 3, 4]), "block": [0]},
    )
    assert kinetic_energy_increments(ds, definition="event").size == 0  # never peaked
