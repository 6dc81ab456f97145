"""docs/reproduction.md is what `mdslide reproduce` writes, number for number."""

import pathlib

import pytest

from landlab_mdslide.reproduction import reproduce

COMMITTED = pathlib.Path(__file__).parents[1] / "docs" / "reproduction.md"


@pytest.mark.slow
def test_reproduction_report_regenerates_identically(tmp_path):
    report = reproduce(tmp_path / "reproduction")
    assert report == tmp_path / "reproduction.md"
    for name in (
        "mean_velocity.png",
        "ke_increments.png",
        "inter_event_times.png",
        "fukuzono.png",
        "blocks_and_layers.png",
        "trigger_time_vs_slope.png",
    ):
        assert (tmp_path / "reproduction" / name).stat().st_size > 10_000
        assert (COMMITTED.parent / "reproduction" / name).exists()
    assert report.read_text() == COMMITTED.read_text()
    text = COMMITTED.read_text()
    for paper_value in ("-2.508", "-1.485", "-1.183", "295.3", "33.28"):
        assert paper_value in text  # the paper's values stand beside ours
