"""Every output field in Landlab's own tools: imshow_grid, esri_ascii.dump, and fields.nc."""

import json
import warnings

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402
from landlab.io import esri_ascii  # noqa: E402
from landlab.plot import imshow_grid  # noqa: E402

from landlab_mdslide import MDShallowLandslider, __version__, jobs, outputs  # noqa: E402
from landlab_mdslide.synthetic import hillslope_hollow  # noqa: E402

OUTPUTS = [name for name, info in MDShallowLandslider._info.items() if info["intent"] == "out"]


@pytest.fixture(scope="module")
def stormed():
    """The hillslope after 6 h of 25 mm/h: failed nodes, scars, never-triggered nodes."""
    grid = hillslope_hollow()
    grid.add_full("rainfall__flux", 25.0, at="node")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        slider = MDShallowLandslider(grid)
        for _ in range(6):
            slider.run_one_step(3600.0)
    assert np.isinf(grid.at_node["landslide__factor_of_safety"]).any()
    assert np.isnan(grid.at_node["landslide__trigger_time"]).any()
    assert np.isfinite(grid.at_node["landslide__trigger_time"]).any()
    return grid


@pytest.mark.parametrize("name", OUTPUTS)
def test_every_output_shows_in_imshow_grid_on_its_own_range(stormed, name):
    values = np.asarray(stormed.at_node[name], dtype=float)
    shown = np.isfinite(values) & (stormed.status_at_node != stormed.BC_NODE_IS_CLOSED)
    fig = plt.figure()
    imshow_grid(stormed, outputs.masked(stormed, name))
    image = (fig.axes[0].images or fig.axes[0].collections)[0]
    assert np.array_equal(np.ma.getmaskarray(image.get_array()).ravel(), ~shown)
    low, high = float(values[shown].min()), float(values[shown].max())
    if low < high:  # colours over the finite values, not +-0.1 about nothing
        assert (image.norm.vmin, image.norm.vmax) == pytest.approx((low, high))
    plt.close(fig)


def test_the_raw_fields_that_need_masking_do(stormed):
    """What a user met: the raw FS and trigger time scale imshow_grid's colours to +-0.1."""
    for name in ("landslide__factor_of_safety", "landslide__trigger_time"):
        fig = plt.figure()
        imshow_grid(stormed, name)
        image = (fig.axes[0].images or fig.axes[0].collections)[0]
        assert (image.norm.vmin, image.norm.vmax) == pytest.approx((-0.1, 0.1))
        plt.close(fig)


@pytest.mark.parametrize("name", OUTPUTS)
def test_every_output_dumps_to_esri_ascii_and_reads_back(stormed, name):
    text = outputs.dump_esri_ascii(stormed, name)
    assert "nan" not in text.lower() and "inf" not in text.lower()
    back = esri_ascii.loads(text, name="back").at_node["back"]
    values = np.asarray(stormed.at_node[name], dtype=float)
    good = np.isfinite(values) & (stormed.status_at_node != stormed.BC_NODE_IS_CLOSED)
    assert np.array_equal(back[good], values[good])
    assert (back[~good] == outputs.NODATA).all()


def test_fields_nc_starts_at_zero_with_provenance_and_reads_back(tmp_path):
    grid = hillslope_hollow(shape=(12, 8))
    slider, fields = jobs.run_storm(
        grid, storm_hours=1, dry_hours=0.5, progress=False, provenance={"dem": "test"}
    )
    jobs.write_outputs(grid, slider, fields, tmp_path)
    with xr.open_dataset(tmp_path / "fields.nc") as ds:
        assert ds.time.values.tolist() == [0.0, 1.0, 1.5]
        start = ds.sel(time=0.0)
        assert np.isnan(start.landslide__trigger_time).all()  # nothing has happened yet
        assert (start.landslide__cumulative_erosion == 0).all()
        assert np.array_equal(ds.soil__depth.values[-1].ravel(), grid.at_node["soil__depth"])
        assert ds.attrs["landlab_mdslide_version"] == __version__
        assert ds.attrs["dem"] == "test"
        options = json.loads(ds.attrs["component_options"])
        assert options["hydrology"] == slider.options.hydrology
        for name in jobs.RECORDED:
            assert ds[name].attrs["units"] == MDShallowLandslider._info[name]["units"]
