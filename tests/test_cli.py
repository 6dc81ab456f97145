import math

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
        assert ds.sizes["time"] == 6 and ds.soil__depth.attrs["units"] == "m"  # t = 0, 5 h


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


def _slope_onto_a_flat(tmp_path):
    """A 34-degree slope onto a flat, as a DEM file, and a source mapped on the slope."""
    grid = RasterModelGrid((24, 10), xy_spacing=10.0)
    y = grid.y_of_node
    z = np.where(y > 60.0, (y - 60.0) * np.tan(np.radians(34.0)), 0.0) + 0.01 * grid.x_of_node
    grid.add_field("topographic__elevation", z, at="node")
    dem = tmp_path / "dem.asc"
    dem.write_text(esri_ascii.dump(grid, name="topographic__elevation"))
    source = (y >= 170.0) & (y <= 190.0) & (grid.x_of_node >= 30.0) & (grid.x_of_node <= 60.0)
    ids = grid.add_field("mass__wasting_id", np.where(source, 1, 0), at="node")
    sources = tmp_path / "sources.asc"
    sources.write_text(esri_ascii.dump(grid, name="mass__wasting_id"))
    return grid, dem, sources, ids.astype(bool)


def test_run_releases_a_mapped_source_on_a_dem(tmp_path, capsys):
    import json

    import xarray as xr

    grid, dem, sources, source = _slope_onto_a_flat(tmp_path)
    out = tmp_path / "out"
    argv = ["run", "--dem", str(dem), "--sources", str(sources), "--release", "sources"]
    argv += ["--soil-depth", "1.0", "--hours", "0.5", "--dry-hours", "0.25"]
    argv += ["--set", "cohesion_pa=1500", "--out", str(out)]
    assert cli.main(argv) == 0
    text = capsys.readouterr().out
    n_source = int(source.sum())
    assert f"one of {n_source} nodes that triggered then" in text  # the source, at 0 h
    with xr.open_dataset(out / "fields.nc") as ds:
        assert ds.time.values.tolist() == [0.0, 0.5, 0.75]  # from the start, fractional
        eroded = ds.landslide__cumulative_erosion.values[-1].ravel() > 0
        failed = ds.landslide__failed.values[-1].ravel().astype(bool)
        assert (failed == source).all()  # the mapped source and nothing else
        assert eroded[source].all()
        assert not ds.landslide__failed.values[0].any()  # t = 0: the start
        options = json.loads(ds.attrs["component_options"])
        assert options["release"] == "sources" and options["cohesion_pa"] == 1500.0
        assert ds.attrs["dem_sha256"] == cli_checksum(dem)
        assert ds.attrs["sources_sha256"] == cli_checksum(sources)
        assert ds.attrs["landlab_mdslide_version"]


def cli_checksum(path):
    import hashlib

    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--set", "cohesion=3000"], ["cohesion=3000", "did you mean cohesion_pa?"]),
        (["--set", "cohesion_pa"], ["need NAME=VALUE"]),
        (["--set", "cohesion_pa=lots"], ["cohesion_pa=lots", "must be a number"]),
        (["--set", "entrainment=maybe"], ["entrainment=maybe", "true or false"]),
        (["--set", "hydrology=wet"], ["hydrology"]),  # the component's own check
    ],
)
def test_run_set_is_checked_against_the_component(tmp_path, capsys, extra, words):
    argv = ["run", "--hours", "1", "--dry-hours", "0", *extra, "--out", str(tmp_path / "o")]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and all(w in err for w in words), err


def test_sources_need_a_dem_and_must_lie_on_its_grid(tmp_path, capsys):
    grid, dem, sources, _ = _slope_onto_a_flat(tmp_path)
    assert cli.main(["run", "--sources", str(sources), "--out", str(tmp_path / "o")]) == 2
    assert "--sources is for a --dem" in capsys.readouterr().err
    other = RasterModelGrid((5, 5), xy_spacing=10.0)
    other.add_ones("mass__wasting_id", at="node")
    bad = tmp_path / "small.asc"
    bad.write_text(esri_ascii.dump(other, name="mass__wasting_id"))
    argv = ["run", "--dem", str(dem), "--sources", str(bad), "--out", str(tmp_path / "o")]
    assert cli.main(argv) == 2
    assert "is not on the DEM's grid" in capsys.readouterr().err


def test_version(capsys):
    from landlab_mdslide import __version__

    assert cli.main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"mdslide {__version__}"


def test_run_reads_a_geotiff_dem_and_writes_geotiffs_with_its_crs(tmp_path, capsys):
    rasterio = pytest.importorskip("rasterio")
    import xarray as xr
    from rasterio.crs import CRS

    from landlab_mdslide import rasters

    local, _, _, source = _slope_onto_a_flat(tmp_path)
    z = local.at_node["topographic__elevation"]
    grid = RasterModelGrid(local.shape, xy_spacing=10.0, xy_of_lower_left=(561000.0, 5120000.0))
    crs = CRS.from_epsg(32610)  # UTM zone 10N, Mt. St. Helens'
    where = rasters.georeference_of(grid, crs.to_wkt())
    dem, sources = tmp_path / "dem.tif", tmp_path / "sources.tif"
    rasters.write_geotiff(dem, grid, z, where)
    rasters.write_geotiff(sources, grid, source.astype(float), where)
    out = tmp_path / "out"
    argv = ["run", "--dem", str(dem), "--sources", str(sources), "--release", "sources"]
    argv += ["--soil-depth", "1.0", "--hours", "0.5", "--dry-hours", "0", "--out", str(out)]
    assert cli.main(argv) == 0
    capsys.readouterr()
    path = out / "geotiff" / "landslide__cumulative_erosion.tif"
    with rasterio.open(path) as tif:
        assert tif.crs == crs and tuple(tif.transform.to_gdal()) == where.transform
        eroded = tif.read(1)[::-1].ravel()  # north-up rows to Landlab's nodes
    assert (eroded[source] > 0).all() and (eroded[~source] <= 0).all()
    with rasterio.open(out / "geotiff" / "topographic__elevation.tif") as tif:
        assert tif.nodata == rasters.NODATA and tif.crs == crs
    with xr.open_dataset(out / "fields.nc") as ds:
        assert CRS.from_wkt(ds.spatial_ref.attrs["crs_wkt"]) == crs
        assert ds.landslide__failed.attrs["grid_mapping"] == "spatial_ref"
        assert ds.x.values[0] == 561000.0 and ds.y.values[0] == 5120000.0


def test_a_geotiff_in_degrees_or_feet_is_refused(tmp_path):
    pytest.importorskip("rasterio")
    from rasterio.crs import CRS

    from landlab_mdslide import jobs, rasters

    grid = RasterModelGrid((4, 5), xy_spacing=10.0)
    for epsg, words in ((4326, "geographic CRS"), (2927, "US survey foot")):
        path = tmp_path / f"dem_{epsg}.tif"
        where = rasters.georeference_of(grid, CRS.from_epsg(epsg).to_wkt())
        rasters.write_geotiff(path, grid, grid.y_of_node, where)
        with pytest.raises(ValueError, match=words):
            jobs.load_dem(path)


def test_soil_min_depth_does_not_thin_a_depth_raster(tmp_path, capsys):
    grid, dem, sources, _ = _slope_onto_a_flat(tmp_path)
    argv = ["run", "--dem", str(dem), "--soil-depth", str(sources), "--soil-min-depth", "0.2"]
    assert cli.main([*argv, "--out", str(tmp_path / "o")]) == 2
    assert "not a --soil-depth raster" in capsys.readouterr().err


def test_run_storm_refuses_hours_it_cannot_run():
    from landlab_mdslide import jobs
    from landlab_mdslide.synthetic import hillslope_hollow

    for storm, dry in ((-1.0, 2.0), (0.0, 0.0), (math.nan, 1.0)):
        with pytest.raises(ValueError, match="hours"):
            jobs.run_storm(hillslope_hollow(shape=(8, 6)), storm_hours=storm, dry_hours=dry)
