"""User errors of ``mdslide``: one line on stderr, exit status 2, no traceback, no output."""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid
from landlab.io import esri_ascii

from landlab_mdslide import cli, jobs

HEADER = "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\n"
ROWS = "1 2 3\n1 2 3\n1 2 3\n"
SMALL = ["--nx", "4", "--ny", "3", "--steps", "10", "--record-every", "5"]


def user_error(capsys, argv, *words):
    """Run ``mdslide argv``: exit 2 and one ``mdslide ...: error:`` line naming ``words``."""
    code = cli.main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("mdslide"), err
    assert ": error: " in lines[0]
    for word in words:
        assert word in lines[0]
    return lines[0]


def write_dem(tmp_path, text):
    path = tmp_path / "dem.asc"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda tmp: tmp / "missing.asc", ["not found", "missing.asc"]),
        (lambda tmp: tmp, ["directory"]),
        (lambda tmp: write_dem(tmp, ""), ["empty"]),
        (lambda tmp: write_dem(tmp, ROWS), ["header", "NCOLS"]),
        (lambda tmp: write_dem(tmp, HEADER + "cellsize 0\n" + ROWS), ["CELLSIZE", "> 0"]),
        (lambda tmp: write_dem(tmp, HEADER + "cellsize -10\n" + ROWS), ["CELLSIZE", "> 0"]),
        (
            lambda tmp: write_dem(tmp, HEADER + "dx 10\ndy 5\n" + ROWS),
            ["DX", "DY", "only square cells (CELLSIZE) are supported"],
        ),
        (
            lambda tmp: write_dem(
                tmp, HEADER + "cellsize 10\nnodata_value -9999\n" + "-9999 -9999 -9999\n" * 3
            ),
            ["nodata", "no valid cells"],
        ),
    ],
    ids=["missing", "folder", "empty", "no-header", "cellsize-0", "cellsize<0", "dx-dy", "nodata"],
)
def test_a_bad_dem_is_a_user_error(tmp_path, capsys, make, words):
    out = tmp_path / "out"
    user_error(capsys, ["run", "--dem", str(make(tmp_path)), "--out", str(out)], *words)
    assert not out.exists()


COMMANDS = [
    ["run"],
    ["paper", *SMALL],
    ["sweep", "--param", "viscosity", "0", *SMALL],
    ["reproduce"],
]


@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: c[0])
@pytest.mark.parametrize("under", [False, True], ids=["a-file", "under-a-file"])
def test_out_must_be_a_writable_folder(tmp_path, capsys, command, under):
    afile = tmp_path / "afile"
    afile.write_text("keep me\n")
    out = afile / "sub" if under else afile
    user_error(capsys, [*command, "--out", str(out)], "--out", "afile")
    assert afile.read_text() == "keep me\n"


def test_report_must_not_be_a_folder(tmp_path, capsys):
    argv = ["reproduce", "--out", str(tmp_path / "figs"), "--report", str(tmp_path)]
    user_error(capsys, argv, "--report", "is a folder")


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--steps", "0"], ["--steps", "must be > 0", "got 0"]),
        (["--steps", "-5"], ["--steps", "must be > 0", "got -5"]),
        (["--steps", "ten"], ["--steps", "'ten' is not an integer"]),
        (["--record-every", "100", "--steps", "10"], ["--record-every 100", "--steps 10"]),
        (["--record-every", "0"], ["--record-every", "must be > 0"]),
        (["--nx", "-1"], ["--nx", "must be > 0"]),
        (["--ny", "0"], ["--ny", "must be > 0"]),
        (["--seed", "-1"], ["--seed", "must be >= 0"]),
        (["--viscosity", "-0.5"], ["--viscosity", "must be >= 0"]),
        (["--viscosity", "nan"], ["--viscosity", "got nan"]),
    ],
)
def test_paper_refuses_bad_numbers(tmp_path, capsys, argv, words):
    out = tmp_path / "out"
    user_error(capsys, ["paper", *argv, "--out", str(out)], *words)
    assert not out.exists()


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--hours", "0"], ["--hours", "must be > 0", "got 0"]),
        (["--hours", "-1"], ["--hours", "must be > 0", "got -1"]),
        (["--dry-hours", "-1"], ["--dry-hours", "must be >= 0"]),
        (["--rain", "-3"], ["--rain", "must be >= 0"]),
        (["--antecedent-recharge", "-1"], ["--antecedent-recharge", "must be >= 0"]),
        (["--soil-depth", "-0.5"], ["--soil-depth", "must be >= 0", "got -0.5"]),
        (["--soil-depth", "inf"], ["--soil-depth", "got inf"]),
        (["--soil-min-depth", "-1"], ["--soil-min-depth", "must be >= 0"]),
        (["--soil-min-depth", "0.3"], ["--soil-min-depth is for a --dem"]),
    ],
)
def test_run_refuses_bad_numbers(tmp_path, capsys, argv, words):
    out = tmp_path / "out"
    user_error(capsys, ["run", *argv, "--out", str(out)], *words)
    assert not out.exists()


class Stop(Exception):
    """Raised by a stand-in for the storm: the work is not reached in these tests."""


@pytest.fixture
def storm_grid(monkeypatch):
    """The grid ``mdslide run`` hands to the storm, which raises ``Stop`` instead of running."""
    seen = []

    def storm(grid, **kwargs):
        seen.append(grid)
        raise Stop

    monkeypatch.setattr(jobs, "run_storm", storm)
    return seen


def test_soil_depth_zero_on_a_dem_is_zero(tmp_path, storm_grid):
    grid = RasterModelGrid((6, 5), xy_spacing=10.0)
    grid.add_field("topographic__elevation", 400.0 - 0.7 * grid.y_of_node, at="node")
    dem = write_dem(tmp_path, esri_ascii.dump(grid, name="topographic__elevation"))
    with pytest.raises(Stop):  # not a user error: any other exception still propagates
        cli.main(["run", "--dem", str(dem), "--soil-depth", "0", "--out", str(tmp_path / "o")])
    (seen,) = storm_grid
    assert np.all(seen.at_node["soil__depth"] == 0.0)


def test_soil_depth_zero_on_the_hillslope_is_zero(tmp_path, storm_grid):
    with pytest.raises(Stop):
        cli.main(["run", "--soil-depth", "0", "--out", str(tmp_path / "o")])
    (seen,) = storm_grid
    at = seen.at_node
    assert np.all(at["soil__depth"] == 0.0)
    np.testing.assert_array_equal(at["topographic__elevation"], at["bedrock__elevation"])


def test_a_bug_in_the_work_keeps_its_traceback(tmp_path, monkeypatch):
    def broken(grid, **kwargs):
        raise KeyError("a bug, not a user error")

    monkeypatch.setattr(jobs, "run_storm", broken)
    with pytest.raises(KeyError):
        cli.main(["run", "--hours", "1", "--out", str(tmp_path / "o")])


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--param", "dt", "1"], ["dt = 1.0", "stability limit"]),
        (["--param", "viscosity", "x"], ["--param viscosity", "numbers", "'x'"]),
        (["--param", "bond_rule", "glue"], ["bond_rule", "'glue'"]),
        (["--param", "viscosty", "0"], ["--param viscosty"]),
        (["--param", "viscosity", "0", "--workers", "-1"], ["--workers", "must be >= 0"]),
        (["--param", "viscosity", "0", "--seeds", "-1"], ["--seeds", "must be >= 0"]),
        (["--param", "viscosity", "0", "--record-every", "50"], ["--record-every 50"]),
    ],
    ids=["dt-unstable", "not-a-number", "bad-word", "unknown-field", "workers", "seeds", "rec"],
)
def test_sweep_refuses_bad_values_before_running(tmp_path, capsys, argv, words):
    out = tmp_path / "out"
    user_error(capsys, ["sweep", *SMALL, *argv, "--out", str(out)], *words)
    assert not out.exists()


@pytest.mark.parametrize("command", [["sweep", "--param", "viscosity", "0"], ["reproduce"]])
@pytest.mark.parametrize(
    "address", ["nonsense", "tcp://host", "host:99999", "http//host:8786", "tcp://a b:1"]
)
def test_scheduler_address_is_checked_up_front(tmp_path, capsys, command, address):
    argv = [*command, "--scheduler", address, "--out", str(tmp_path / "out")]
    user_error(capsys, argv, "--scheduler", repr(address))


@pytest.mark.parametrize("address", ["127.0.0.1:8786", "tcp://[::1]:8786", "tls://host.x:1"])
def test_scheduler_addresses_of_the_usual_forms_parse(address):
    args = cli.build_parser().parse_args(["reproduce", "--scheduler", address])
    assert args.scheduler == address


def test_scheduler_that_does_not_answer_is_a_quick_user_error(tmp_path, capsys, monkeypatch):
    pytest.importorskip("dask.distributed")
    monkeypatch.setattr(cli, "CONNECT_TIMEOUT_S", 1)
    out = tmp_path / "out"
    argv = ["sweep", "--param", "viscosity", "0", *SMALL, "--scheduler", "tcp://127.0.0.1:1"]
    user_error(capsys, [*argv, "--out", str(out)], "--scheduler", "127.0.0.1:1")
    assert not out.exists()


def test_reproduce_needs_two_seeds(tmp_path, capsys):
    argv = ["reproduce", "--seeds", "1", "--out", str(tmp_path / "out")]
    user_error(capsys, argv, "--seeds", "must be >= 2")


def test_usage_errors_are_one_line_too(capsys):
    user_error(capsys, ["sweep"], "--param")
    user_error(capsys, ["rn"], "invalid choice")


def test_help_still_exits_0(capsys):
    assert cli.main(["paper", "--help"]) == 0
    assert "--record-every" in capsys.readouterr().out


def test_soil_min_depth_thins_a_dem_with_slope(tmp_path, storm_grid):
    # Saulnier et al. (1997): linear in tan(slope), from the soil depth at 20 degrees to the
    # minimum at 45; a 35-degree plane lies in between, nodata nodes get none
    tan = math.tan(math.radians(35.0))
    grid = RasterModelGrid((6, 5), xy_spacing=10.0)
    grid.add_field("topographic__elevation", 400.0 - tan * grid.y_of_node, at="node")
    dem = write_dem(tmp_path, esri_ascii.dump(grid, name="topographic__elevation"))
    argv = ["run", "--dem", str(dem), "--soil-depth", "1.2", "--soil-min-depth", "0.3"]
    with pytest.raises(Stop):
        cli.main([*argv, "--out", str(tmp_path / "o")])
    (seen,) = storm_grid
    lo, hi = math.tan(math.radians(20.0)), math.tan(math.radians(45.0))
    expected = 1.2 - 0.9 * (tan - lo) / (hi - lo)
    depth = seen.at_node["soil__depth"][seen.core_nodes]
    np.testing.assert_allclose(depth, expected, rtol=1e-9)


def test_soil_min_depth_above_the_soil_depth_is_a_user_error(tmp_path, capsys):
    grid = RasterModelGrid((6, 5), xy_spacing=10.0)
    grid.add_field("topographic__elevation", 400.0 - 0.7 * grid.y_of_node, at="node")
    dem = write_dem(tmp_path, esri_ascii.dump(grid, name="topographic__elevation"))
    argv = ["run", "--dem", str(dem), "--soil-depth", "0.5", "--soil-min-depth", "0.8"]
    user_error(capsys, [*argv, "--out", str(tmp_path / "o")], "--soil-min-depth (0.8 m)", "0.5 m")
