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
#: Each number of the report is compared at a tolerance that suits its conditioning, so that
#: the test holds on any machine, not only the one that wrote numbers.json (bits are the same
#: only for the same processor and build: numpy and scipy dispatch on the CPU's vector
#: units). The simulations themselves (steps, counts, speeds, shifts: one thread, numba,
#: no fast-math) came out the same to rtol 1e-9 on an Intel AVX-512 and an AMD AVX2 machine;
#: a fit's goodness is flat at its optimum, so R-square is compared in absolute terms (the
#: two machines' R-squares differed by 5e-6 at most, degenerate fits included); a
#: sound fit's coefficients at rtol 1e-3 (curve_fit's and the MLE's stopping rules); a
#: degenerate fit has no coefficients (NaN) and must stay degenerate.
SIMULATION = {"rtol": 1e-9, "atol": 0.0}
GOODNESS = {"rtol": 0.0, "atol": 1e-4}
COEFFICIENT = {"rtol": 1e-3, "atol": 0.0}
#: Quantities that are fitted coefficients (the others are the simulation's, or R-squares).
COEFFICIENTS = ("b_hist", "b_mle", "_a1", "_b1", "_c1", "t_failure", "alpha")


def _tolerance(path):
    parts = [part.split("[")[0] for part in path.split("/")]
    quantity = next(part for part in reversed(parts) if part not in _STATISTICS)
    if "r2" in quantity:
        return GOODNESS
    if quantity.startswith(COEFFICIENTS) or quantity.endswith(COEFFICIENTS):
        return COEFFICIENT
    return SIMULATION


_STATISTICS = ("mean", "low", "high", "n", "min", "max", "values")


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
        assert isinstance(new, float) and math.isnan(new), (path, new, old)
    elif "/ke_best/" in path:  # argmax over R-squares: a near-tie may go either way
        assert abs(new - old) <= 1, (path, new, old)
    elif isinstance(old, int | float) and not isinstance(old, bool):
        assert np.isclose(new, old, **_tolerance(path)), (path, new, old, _tolerance(path))
    else:
        assert new == old, path


def test_a_degenerate_fit_of_the_committed_numbers_is_no_number():
    """The committed report holds no coefficient of a degenerate fit (a Gaussian's a1 of
    7.6e19 once stood in it, and came out 8.1e19 on another processor)."""
    cases = json.loads(NUMBERS.read_text())["cases"]
    checked = 0
    for entry in cases.values():
        counts = {"/".join(k.split("_")[:3]): v for k, v in entry.items() if "degenerate" in k}
        for key, value in entry.items():
            if not isinstance(value, dict) or not key.endswith(("_a1", "_b1", "_c1")):
                continue
            flags = counts["/".join(key.split("_")[:3])]["values"]
            for coefficient, degenerate in zip(value["values"], flags, strict=True):
                assert degenerate != 1.0 or math.isnan(coefficient), key
                checked += degenerate == 1.0
            finite = [v for v in value["values"] if math.isfinite(v)]
            assert all(abs(v) < 1e6 for v in finite), (key, max(finite, key=abs))
    assert checked > 0  # the report's ensembles do meet degenerate fits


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
