import numpy as np
import pytest
from landlab import RasterModelGrid
from landlab.io import esri_ascii

from landlab_mdslide import cli


def test_paper_command_writes_its_files(tmp_path, capsys):
    assert (
        cli.main(["paper", "--nx", "20", "--ny", "8", "--steps", "400", "--out", str(tmp_path)])
        == 0
    )
    out = capsys.readouterr().out
    assert "first trigger at step" in out
    for name in ("paper_run.nc", "paper_blocks.png", "paper_mean_velocity.png", "summary.txt"):
        assert (tmp_path / name).stat().st_size > 0


@pytest.mark.slow
def test_run_command_on_a_dem(tmp_path, capsys):
    grid = RasterModelGrid((20, 12), xy_spacing=10.0)
    z = 400.0 - np.tan(np.radians(34.0)) * grid.y_of_node
    grid.add_field("topographic__elevation", z, at="node")
    dem = tmp_path / "slope.asc"
    dem.write_text(esri_ascii.dump(grid, name="topographic__elevation"))
    out = tmp_path / "out"
    assert (
        cli.main(
            [
                "run",
                "--dem",
                str(dem),
                "--soil-depth",
                "1.0",
                "--rain",
                "30",
                "--hours",
                "4",
                "--dry-hours",
                "1",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "failed area" in text and "first trigger" in text
    for name in (
        "fields.nc",
        "factor_of_safety.png",
        "trigger_time.png",
        "displacement.png",
        "erosion_deposition.png",
        "summary.txt",
    ):
        assert (out / name).stat().st_size > 0
    import xarray as xr

    with xr.open_dataset(out / "fields.nc") as ds:
        assert ds.sizes["time"] == 5 and ds.soil__depth.attrs["units"] == "m"


def test_bad_option_is_a_clean_error(tmp_path, capsys):
    assert cli.main(["paper", "--viscosity", "-1", "--out", str(tmp_path)]) == 2
    assert "viscosity" in capsys.readouterr().err


def test_sweep_command(tmp_path, capsys):
    assert (
        cli.main(
            [
                "sweep",
                "--param",
                "viscosity",
                "0.05",
                "0",
                "--seeds",
                "0",
                "1",
                "--nx",
                "12",
                "--ny",
                "5",
                "--steps",
                "300",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    assert "4 members" in capsys.readouterr().out
    import xarray as xr

    with xr.open_dataset(tmp_path / "ensemble.nc") as ens:
        assert ens.sizes["member"] == 4
        assert sorted(set(ens.viscosity.values.tolist())) == [0.0, 0.05]
    assert (tmp_path / "sweep_summary.png").stat().st_size > 0


def test_sweep_rejects_unknown_parameter(tmp_path, capsys):
    assert cli.main(["sweep", "--param", "viscosty", "0.1", "--out", str(tmp_path)]) == 2
    assert "viscosty" in capsys.readouterr().err


def test_sweep_over_dt_reports_each_members_trigger_step(tmp_path, capsys):
    # trigger times are model times: the 0.005 member takes twice the steps of the 0.01 one
    from landlab_mdslide.md import PAPER, BlockModel

    dts, seed = (0.01, 0.005), 1
    expected = []
    for dt in dts:
        model = BlockModel.lattice(12, 5, PAPER.replace(dt=dt), seed=seed)
        model.run(400, record_every=50)
        expected.append(int(np.rint(np.nanmin(model.trigger_time) / dt)))
    assert expected[1] == 2 * expected[0] and expected[1] < 400  # both trigger in the run
    argv = ["sweep", "--param", "dt", *map(str, dts), "--seeds", str(seed), "--nx", "12"]
    argv += ["--ny", "5", "--steps", "400", "--out", str(tmp_path)]
    assert cli.main(argv) == 0
    out = capsys.readouterr().out
    for dt, steps in zip(dts, expected, strict=True):
        assert f"dt = {dt:g}, seed {seed}: first trigger {steps} steps," in out


def test_sweep_over_the_bond_rule_takes_words(tmp_path, capsys):
    from landlab_mdslide.cli import main

    argv = [
        "sweep",
        "--param",
        "bond_rule",
        "rest",
        "cutoff",
        "--seeds",
        "0",
        "--steps",
        "300",
        "--nx",
        "10",
        "--ny",
        "4",
        "--out",
        str(tmp_path),
    ]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "bond_rule = rest" in out and "bond_rule = cutoff" in out
