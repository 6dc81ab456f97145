"""Maps of the component's outputs: NaN trigger times and infinite factors of safety show."""

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from landlab import RasterModelGrid  # noqa: E402
from landlab.plot import imshow_grid  # noqa: E402
from matplotlib.colors import TwoSlopeNorm, to_rgba  # noqa: E402

from landlab_mdslide import MDShallowLandslider  # noqa: E402
from landlab_mdslide.plot import (  # noqa: E402
    CLOSED_COLOR,
    NEVER_TRIGGERED_COLOR,
    SCAR_COLOR,
    STABLE_COLOR,
    plot_erosion_deposition_map,
    plot_factor_of_safety_map,
    plot_trigger_time_map,
)

TRIGGER, FS = "landslide__trigger_time", "landslide__factor_of_safety"


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def small_grid(shape=(5, 6), closed=()):
    grid = RasterModelGrid(shape, xy_spacing=10.0)
    grid.add_full(TRIGGER, np.nan, at="node")
    grid.add_full(FS, 2.0, at="node")
    grid.status_at_node[list(closed)] = grid.BC_NODE_IS_CLOSED
    return grid


def pixel_at_node(ax, grid, node):
    """RGBA (0-1) the rendered figure shows at the centre of ``node``."""
    fig = ax.figure
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())
    x, y = ax.transData.transform((grid.x_of_node[node], grid.y_of_node[node]))
    return rgba[rgba.shape[0] - 1 - int(round(y)), int(round(x))] / 255.0


def shows(ax, grid, node, color):
    return np.allclose(pixel_at_node(ax, grid, node), to_rgba(color), atol=0.02)


def never_triggered_visible(ax, grid, node):
    """What the tests below ask of a never-triggered node: the image's data are finite or
    masked, its bad colour is opaque and not the closed colour, and the node is drawn so."""
    images = ax.images or ax.collections
    data = images[0].get_array()
    bad = images[0].cmap.get_bad()
    finite_or_masked = bool(np.all(np.isfinite(np.ma.getdata(data)) | np.ma.getmaskarray(data)))
    return (
        finite_or_masked
        and np.ma.getmaskarray(data).ravel()[node]
        and bad[3] > 0
        and not np.allclose(bad, to_rgba(CLOSED_COLOR))
        and shows(ax, grid, node, NEVER_TRIGGERED_COLOR)
    )


def legend_texts(ax):
    legend = ax.get_legend()
    return [] if legend is None else [t.get_text() for t in legend.get_texts()]


def test_nothing_triggered_still_shows_the_grid_in_grey():
    grid = small_grid()
    ax = plot_trigger_time_map(grid)
    image = ax.images[0].get_array()
    assert np.ma.isMaskedArray(image) and image.mask.all()
    assert np.isfinite(image.data).all()  # the fill, not NaN
    assert to_rgba(ax.images[0].cmap.get_bad()) == to_rgba(NEVER_TRIGGERED_COLOR)
    assert all(shows(ax, grid, node, NEVER_TRIGGERED_COLOR) for node in (0, 14, 29))
    assert ax.get_title() == "trigger time: no node triggered"
    assert "never triggered" in legend_texts(ax)


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # landlab's cmap.set_bad
def test_the_checker_rejects_raw_nans_through_imshow_grid():
    # the maps as they were drawn before: raw NaNs (or masked_invalid) through imshow_grid
    # come out in the closed-node colour with a broken colour scale
    grid = small_grid()
    grid.at_node[TRIGGER][[7, 8]] = [3600.0, 7200.0]
    for values in (
        grid.at_node[TRIGGER] / 3600.0,
        np.ma.masked_invalid(grid.at_node[TRIGGER] / 3600.0),
    ):
        fig = plt.figure()
        imshow_grid(grid, values, cmap="viridis")
        assert not never_triggered_visible(fig.axes[0], grid, 0)
    assert never_triggered_visible(plot_trigger_time_map(grid), grid, 0)


def test_some_triggered_keeps_the_times_and_greys_the_rest():
    grid = small_grid(closed=(0, 1))
    t = grid.at_node[TRIGGER]
    t[[7, 8, 15]] = [1800.0, 5400.0, 9000.0]
    ax = plot_trigger_time_map(grid)
    image = ax.images[0].get_array().ravel()
    triggered = np.isfinite(t)
    assert np.array_equal(image.mask, ~triggered)
    assert np.array_equal(image.data[triggered], t[triggered] / 3600.0)
    assert np.isfinite(image.data).all()
    assert (ax.images[0].norm.vmin, ax.images[0].norm.vmax) == (0.5, 2.5)
    assert ax.get_title() == "trigger time: 3 of 28 nodes triggered"
    assert never_triggered_visible(ax, grid, 20)
    assert shows(ax, grid, 0, CLOSED_COLOR) and shows(ax, grid, 1, CLOSED_COLOR)
    cmap, norm = ax.images[0].cmap, ax.images[0].norm
    assert shows(ax, grid, 8, cmap(norm(1.5)))
    assert {"never triggered", "closed node"} <= set(legend_texts(ax))
    colorbar = ax.images[0].colorbar
    assert colorbar is not None and colorbar.ax.get_ylabel() == "trigger time [h]"


def test_trigger_times_in_seconds_and_bad_units():
    grid = small_grid()
    grid.at_node[TRIGGER][3] = 1234.5
    ax = plot_trigger_time_map(grid, units="s")
    assert float(ax.images[0].get_array().max()) == 1234.5
    assert ax.get_title() == "trigger time: 1 of 30 nodes triggered"
    with pytest.raises(ValueError, match="units"):
        plot_trigger_time_map(grid, units="days")


def test_fs_clips_at_vmax_and_shows_inf_as_stable():
    grid = small_grid(closed=(29,))
    fs = grid.at_node[FS]
    fs[:] = np.linspace(0.4, 6.0, fs.size)
    fs[[3, 4]] = np.inf  # no soil
    ax = plot_factor_of_safety_map(grid, vmax=3.0)
    image = ax.images[0].get_array().ravel()
    shown = np.isfinite(fs) & (grid.status_at_node != grid.BC_NODE_IS_CLOSED)
    assert np.array_equal(image.mask, ~shown)
    assert np.array_equal(image.data[shown], np.minimum(fs[shown], 3.0))
    assert np.isfinite(image.data).all()
    norm = ax.images[0].norm
    assert isinstance(norm, TwoSlopeNorm) and norm.vcenter == 1.0 and norm.vmax == 3.0
    assert to_rgba(ax.images[0].cmap.get_bad()) == to_rgba(STABLE_COLOR)
    assert shows(ax, grid, 3, STABLE_COLOR) and shows(ax, grid, 29, CLOSED_COLOR)
    assert shows(ax, grid, 20, ax.images[0].cmap(norm(3.0)))  # fs 4.26, clipped
    assert {"stable (no soil or flat)", "closed / no data", "FS = 1"} <= set(legend_texts(ax))
    labels = [t.get_text() for t in ax.images[0].colorbar.ax.get_yticklabels()]
    assert labels[-1] == ">= 3" and "1" in labels
    assert len(ax.collections) == 1  # the FS = 1 contour
    n_below = int((fs[shown] < 1.0).sum())
    assert n_below > 0 and ax.get_title() == f"factor of safety: {n_below} of 29 nodes below 1"


def test_fs_everywhere_stable_has_no_contour_and_rejects_bad_vmax():
    grid = small_grid()
    grid.at_node[FS][:10] = np.inf
    ax = plot_factor_of_safety_map(grid)
    assert len(ax.collections) == 0 and "FS = 1" not in legend_texts(ax)
    assert np.array_equal(ax.images[0].get_array().ravel().data[10:], np.full(20, 2.0))
    grid.at_node[FS][:] = np.inf  # all inf: still a grey-blue map, not a blank one
    ax = plot_factor_of_safety_map(grid)
    assert ax.images[0].get_array().mask.all() and shows(ax, grid, 12, STABLE_COLOR)
    with pytest.raises(ValueError, match="vmax"):
        plot_factor_of_safety_map(grid, vmax=1.0)


def test_maps_of_a_short_storm():
    grid = RasterModelGrid((8, 6), xy_spacing=10.0)
    tan = math.tan(math.radians(35.0))
    grid.add_field("topographic__elevation", 500.0 - tan * grid.x_of_node, at="node")
    depth = grid.add_full("soil__depth", 1.0, at="node")
    depth[grid.x_of_node < 15.0] = 0.0  # soil-free: infinite factor of safety while dry
    grid.add_full("rainfall__flux", 30.0, at="node")
    slider = MDShallowLandslider(grid)
    t, fs = grid.at_node[TRIGGER], grid.at_node[FS]
    for _ in range(8):  # until the first nodes trigger (about 2 h of rain)
        slider.run_one_step(1800.0)
        if np.isfinite(t).any():
            break
    assert np.isnan(t).any() and np.isfinite(t).any()
    _, (left, right) = plt.subplots(1, 2)
    assert plot_trigger_time_map(grid, ax=left) is left
    assert plot_factor_of_safety_map(grid, ax=right) is right
    trig = left.images[0].get_array().ravel()
    assert np.array_equal(trig.compressed(), t[np.isfinite(t)] / 3600.0)
    never = int(np.flatnonzero(np.isnan(t))[0])
    assert never_triggered_visible(left, grid, never)
    shown = right.images[0].get_array().ravel()
    assert np.array_equal(shown.compressed(), np.minimum(fs[np.isfinite(fs)], 3.0))
    assert np.array_equal(shown.mask, ~np.isfinite(fs))
    for node in np.flatnonzero(np.isinf(fs))[:1]:  # no soil (nor water held): nothing drives
        assert shows(right, grid, node, STABLE_COLOR)


def test_a_scar_is_not_drawn_stable():
    """A failed node whose soil is gone has FS inf, as bare ground: it is a scar."""
    grid = small_grid()
    grid.at_node[FS][[8, 9]] = np.inf
    failed = grid.add_zeros("landslide__failed", at="node", dtype=bool)
    failed[9] = True
    ax = plot_factor_of_safety_map(grid)
    assert shows(ax, grid, 8, STABLE_COLOR) and shows(ax, grid, 9, SCAR_COLOR)
    assert {"stable (no soil or flat)", "scar (failed, no soil left)"} <= set(legend_texts(ax))


def test_erosion_and_deposition_have_a_scale_each_and_the_legend_clears_the_colorbars():
    grid = small_grid(shape=(8, 6), closed=(0,))
    eroded = grid.add_zeros("landslide__cumulative_erosion", at="node")
    laid = grid.add_zeros("landslide__cumulative_deposition", at="node")
    eroded[[14, 15]] = [0.5, 1.0]  # a metre-deep scar
    laid[[32, 33]] = [10.0, 30.0]  # a deposit thirty times deeper
    ax = plot_erosion_deposition_map(grid)
    erosion, deposition = ax.images[:2]
    assert (erosion.norm.vmin, erosion.norm.vmax) == (0.0, 1.0)
    assert (deposition.norm.vmin, deposition.norm.vmax) == (0.0, 30.0)
    assert shows(ax, grid, 15, erosion.cmap(1.0)) and shows(ax, grid, 33, deposition.cmap(1.0))
    assert shows(ax, grid, 14, erosion.cmap(0.5))  # half a metre: visible, half the scale
    assert shows(ax, grid, 20, "white") and shows(ax, grid, 0, CLOSED_COLOR)
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legend = ax.get_legend().get_window_extent(renderer)
    for bar in (erosion.colorbar, deposition.colorbar):
        box = bar.ax.get_tightbbox(renderer)
        assert not legend.overlaps(box)
    first, second = (b.ax.get_tightbbox(renderer) for b in (erosion.colorbar, deposition.colorbar))
    assert not first.overlaps(second)


def test_the_fs_legend_clears_its_colorbar():
    grid = small_grid(shape=(30, 6), closed=(0,))  # a narrow map: the old legend ran under it
    grid.at_node[FS][:] = np.linspace(0.5, 4.0, grid.number_of_nodes)
    grid.at_node[FS][[5, 6]] = np.inf
    ax = plot_factor_of_safety_map(grid)
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legend = ax.get_legend().get_window_extent(renderer)
    assert not legend.overlaps(ax.images[0].colorbar.ax.get_tightbbox(renderer))
