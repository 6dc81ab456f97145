"""docs/reproduction.md is what `mdslide reproduce` writes: its numbers within tolerances."""

import json
import math
import pathlib

import numpy as np
import pytest

from landlab_mdslide import reproduction as rp
from landlab_mdslide.md import PAPER

DOCS = pathlib.Path(__file__).parents[1] / "docs"
COMMITTED = DOCS / "reproduction.md"
NUMBERS = DOCS / "reproduction" / "numbers.json"
#: Fits (curve_fit, the MLE's optimiser) may move in the last digits between numpy and scipy
#: versions; the simulations are the same bits (numba, one thread).
RTOL, ATOL = 1e-3, 1e-9


def _compare(new, old, path="numbers"):
    if isinstance(old, dict):
        assert set(new) == set(old), path
        for key in old:
            _compare(new[key], old[key], f"{path}/{key}")
    elif isinstance(old, list):
        assert len(new) == len(old), path
        for k, (a, b) in enumerate(zip(new, old, strict=True)):
            _compare(a, b, f"{path}[{k}]")
    elif isinstance(old, float) and math.isnan(old):
        assert isinstance(new, float) and math.isnan(new), path
    elif isinstance(old, int | float) and not isinstance(old, bool):
        assert np.isclose(new, old, rtol=RTOL, atol=ATOL), (path, new, old)
    else:
        assert new == old, path


@pytest.mark.slow
def test_reproduction_regenerates_within_tolerances(tmp_path):
    report = rp.reproduce(tmp_path / "reproduction")
    assert report == tmp_path / "reproduction.md"
    for name in (
        "mean_velocity.png",
        "ke_increments.png",
        "inter_event_times.png",
        "exponent_vs_viscosity.png",
        "fukuzono.png",
        "blocks_and_layers.png",
        "trigger_time_vs_slope.png",
    ):
        assert (tmp_path / "reproduction" / name).stat().st_size > 10_000
        assert (DOCS / "reproduction" / name).exists()
    new = json.loads((tmp_path / "reproduction" / "numbers.json").read_text())
    _compare(new, json.loads(NUMBERS.read_text()))
    text = COMMITTED.read_text()
    for paper_value in ("-2.508", "-1.485", "-1.183", "295.3"):
        assert paper_value in text  # the paper's values stand beside ours
    assert f"ensemble of {len(rp.SEEDS)} seeds" in text and len(rp.SEEDS) >= 10


def test_a_member_is_its_window_after_the_first_trigger():
    member = rp.paper_member(PAPER, 0, 12, 6, 100)
    first = int(member.first_trigger_step)
    assert first > 0 and member.lag.values[0] == -rp.PRE_STEPS and member.lag.values[-1] == 100
    assert int(member.n_started.sel(lag=0)) > 0
    assert (member.n_started.sel(lag=slice(-rp.PRE_STEPS, -1)) == 0).all()
    # the same numbers as a plain run recorded every step
    from landlab_mdslide.md import BlockModel

    ds = BlockModel.lattice(12, 6, PAPER, seed=0).run(first + 100)
    assert np.array_equal(
        ds.kinetic_energy.values[first - 1 - rp.PRE_STEPS :], member.kinetic_energy.values
    )


def test_intervals_are_student_t_of_the_mean():
    mean, low, high, n = rp.interval([1.0, 2.0, 3.0, np.nan])
    assert n == 3 and mean == 2.0
    assert math.isclose(high - mean, 4.302653 / math.sqrt(3), rel_tol=1e-6)  # t(0.975, 2)
    assert math.isnan(rp.interval([1.0])[1])


def test_the_committed_report_is_the_committed_numbers_rendered():
    numbers = json.loads(NUMBERS.read_text())
    text = rp.render_report(numbers, DOCS / "reproduction", COMMITTED)
    assert text == COMMITTED.read_text()
