import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_mdslide import cli
from landlab_mdslide.jobs import load_dem
from landlab_mdslide.terrain import surface_gradient, thinned_soil_depth, valid_nodes

SLOPE_X, SLOPE_Y = 0.3, -0.7  # m/m of the test plane


def _plane(shape, dx, dy):
    """Flat node elevations of a plane with gradient (SLOPE_X, SLOPE_Y), Landlab order."""
    rows, cols = np.indices(shape)
    return (12.0 + SLOPE_X * dx * cols + SLOPE_Y * dy * rows).ravel().astype(float)


def _asc(tmp_path, rows_top_first, *, cellsize="10.0", nodata="-9999", extra=""):
    """An ESRI ASCII file with the given rows (top row first, as the format has them)."""
    lines = [
        f"ncols {len(rows_top_first[0])}",
        f"nrows {len(rows_top_first)}",
        "xllcorner 0.0",
        "yllcorner 0.0",
        f"cellsize {cellsize}",
        f"nodata_value {nodata}",
        *extra.splitlines(),
    ]
    lines += [" ".join(str(v) for v in row) for row in rows_top_first]
    path = tmp_path / "dem.asc"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize(
    ("shape", "dx", "dy"), [((6, 9), 10.0, 10.0), ((5, 3), 2.5, 7.0), ((2, 2), 1.0, 3.0)]
)
def test_gradient_matches_numpy_on_all_valid_grids(seed, shape, dx, dy):
    z = np.random.default_rng(seed).normal(100.0, 5.0, size=shape[0] * shape[1])
    expect_dzdy, expect_dzdx = np.gradient(z.reshape(shape), dy, dx)
    for valid in (None, np.ones(z.size, dtype=bool)):
        dzdx, dzdy = surface_gradient(shape, dx, dy, z, valid)
        assert dzdx.shape == dzdy.shape == (z.size,)
        np.testing.assert_allclose(dzdx, expect_dzdx.ravel(), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(dzdy, expect_dzdy.ravel(), rtol=1e-12, atol=1e-12)


def test_gradient_axes_follow_landlab_node_order():
    grid = RasterModelGrid((4, 5), xy_spacing=(2.0, 3.0))  # dx = 2, dy = 3
    z = 0.1 * grid.x_of_node + 0.4 * grid.y_of_node
    dzdx, dzdy = surface_gradient(grid.shape, grid.dx, grid.dy, z)
    np.testing.assert_allclose(dzdx, 0.1)
    np.testing.assert_allclose(dzdy, 0.4)


def test_plane_with_invalid_block_is_exact_at_every_valid_node():
    shape, dx, dy = (8, 10), 5.0, 4.0
    z = _plane(shape, dx, dy)
    valid = np.ones(shape, dtype=bool)
    valid[2:5, 3:6] = False  # an interior block of nodata
    valid[0, 0] = False  # and a corner node
    z2 = z.reshape(shape)
    z2[2:5, 3:6] = -9999.0
    z2[3, 4] = np.nan
    z2[0, 0] = np.nan
    dzdx, dzdy = surface_gradient(shape, dx, dy, z, valid.ravel())
    ok = valid.ravel()
    assert np.all(np.isfinite(dzdx)) and np.all(np.isfinite(dzdy))
    np.testing.assert_allclose(dzdx[ok], SLOPE_X, rtol=1e-12)
    np.testing.assert_allclose(dzdy[ok], SLOPE_Y, rtol=1e-12)
    assert np.all(dzdx[~ok] == 0.0) and np.all(dzdy[~ok] == 0.0)


def test_invalid_elevations_never_change_the_result():
    shape = (5, 6)
    z = np.random.default_rng(7).uniform(0.0, 50.0, size=30)
    valid = np.random.default_rng(8).random(30) > 0.3
    garbage = z.copy()
    garbage[~valid] = np.where(np.arange((~valid).sum()) % 2, np.nan, -9999.0)
    clean = surface_gradient(shape, 1.0, 1.0, np.where(valid, z, 0.0), valid)
    dirty = surface_gradient(shape, 1.0, 1.0, garbage, valid)
    for got, want in zip(dirty, clean, strict=True):
        np.testing.assert_array_equal(got, want)


def test_invalid_elevations_are_not_used_in_arithmetic():
    z = np.full(20, np.inf)  # inf - inf would raise under errstate(all="raise")
    valid = np.zeros(20, dtype=bool)
    valid[[0, 1, 7]] = True
    z[valid] = [1.0, 2.0, 3.0]
    with np.errstate(all="raise"):
        dzdx, dzdy = surface_gradient((4, 5), 1.0, 1.0, z, valid)
    np.testing.assert_array_equal(dzdx[[0, 1, 7]], [1.0, 1.0, 0.0])
    assert np.all(dzdy == 0.0) and np.count_nonzero(dzdx) == 2


def test_node_without_valid_neighbours_along_an_axis_gets_zero():
    shape = (3, 5)
    z = _plane(shape, 1.0, 1.0)
    valid = np.ones(shape, dtype=bool)
    valid[1, 1] = valid[1, 3] = False  # node (1, 2): no valid neighbour along x
    dzdx, dzdy = surface_gradient(shape, 1.0, 1.0, z, valid.ravel())
    node = 1 * 5 + 2
    assert dzdx[node] == 0.0
    assert dzdy[node] == pytest.approx(SLOPE_Y)  # y still has both neighbours
    # a single-column strip: no x neighbours anywhere, y differences still exact
    dzdx, dzdy = surface_gradient((4, 1), 1.0, 2.0, _plane((4, 1), 1.0, 2.0))
    assert np.all(dzdx == 0.0)
    np.testing.assert_allclose(dzdy, SLOPE_Y)


def test_one_sided_difference_uses_the_single_valid_neighbour():
    z = np.array([0.0, 1.0, 4.0, 9.0, 16.0])  # one row, x = 0..4, z = x**2
    valid = np.array([True, True, True, False, True])
    dzdx, _ = surface_gradient((1, 5), 1.0, 1.0, z, valid)
    np.testing.assert_array_equal(dzdx, [1.0, 2.0, 3.0, 0.0, 0.0])


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"shape": (3, 3), "dx": 0.0}, "dx"),
        ({"shape": (3, 3), "dy": -1.0}, "dy"),
        ({"shape": (3, 4)}, "elevation"),
        ({"shape": (3, 3), "valid": np.ones(9)}, "valid"),
        ({"shape": (3, 3), "valid": np.ones(8, dtype=bool)}, "valid"),
    ],
)
def test_gradient_rejects_bad_input(kwargs, word):
    args = {"dx": 1.0, "dy": 1.0, "elevation": np.zeros(9), "valid": None} | kwargs
    with pytest.raises(ValueError, match=word):
        surface_gradient(**args)


def test_valid_nodes_drops_closed_edges_and_nan():
    grid = RasterModelGrid((4, 5))
    z = grid.add_field("topographic__elevation", grid.x_of_node.copy(), at="node")
    sides = np.concatenate([grid.nodes_at_left_edge, grid.nodes_at_right_edge])
    grid.status_at_node[sides] = grid.BC_NODE_IS_CLOSED
    z[7] = np.nan
    z[12] = np.inf
    expect = np.ones(grid.shape, dtype=bool)
    expect[:, 0] = expect[:, -1] = False
    expect.ravel()[[7, 12]] = False
    np.testing.assert_array_equal(valid_nodes(grid), expect.ravel())
    assert valid_nodes(grid).dtype == bool


THIN = {"depth_max_m": 1.2, "depth_min_m": 0.3, "slope_min_deg": 10.0, "slope_max_deg": 45.0}


def test_thinned_soil_depth_endpoints_and_plateaus():
    tan_min, tan_max = np.tan(np.radians([10.0, 45.0]))
    slopes = [0.0, 0.5 * tan_min, tan_min, tan_max, 1.5 * tan_max, 10.0]
    np.testing.assert_allclose(
        thinned_soil_depth(slopes, **THIN), [1.2, 1.2, 1.2, 0.3, 0.3, 0.3], rtol=1e-12
    )


def test_thinned_soil_depth_midpoint_is_linear_in_the_tangent():
    tan_min, tan_max = np.tan(np.radians([10.0, 45.0]))
    quarter = tan_min + 0.25 * (tan_max - tan_min)
    mid = 0.5 * (tan_min + tan_max)
    assert thinned_soil_depth(mid, **THIN) == pytest.approx(0.75)
    assert thinned_soil_depth(quarter, **THIN) == pytest.approx(1.2 - 0.25 * 0.9)
    # not linear in the angle: the mid angle (27.5 deg) is below the mid tangent
    assert thinned_soil_depth(np.tan(np.radians(27.5)), **THIN) > 0.75


def test_thinned_soil_depth_is_monotone_and_bounded():
    slopes = np.linspace(0.0, 3.0, 303)
    depth = thinned_soil_depth(slopes, **THIN)
    assert depth.shape == slopes.shape
    assert np.all(np.diff(depth) <= 0.0) and np.any(np.diff(depth) < 0.0)
    assert depth.min() == pytest.approx(0.3) and depth.max() == pytest.approx(1.2)
    np.testing.assert_array_equal(
        thinned_soil_depth(slopes.reshape(3, 101), **THIN), depth.reshape(3, 101)
    )


@pytest.mark.parametrize(
    ("change", "word"),
    [
        ({"depth_min_m": 1.5}, "depth_min_m"),
        ({"depth_min_m": -0.1}, "depth_min_m"),
        ({"depth_max_m": np.nan}, "depth_max_m"),
        ({"slope_min_deg": 45.0}, "slope_min_deg"),
        ({"slope_min_deg": 50.0}, "slope_min_deg"),
        ({"slope_min_deg": -5.0}, "slope_min_deg"),
        ({"slope_max_deg": 90.0}, "slope_max_deg"),
    ],
)
def test_thinned_soil_depth_rejects_bad_parameters(change, word):
    with pytest.raises(ValueError, match=word) as info:
        thinned_soil_depth(0.5, **(THIN | change))
    assert str(next(iter(change.values())))[:3] in str(info.value)


def test_thinned_soil_depth_rejects_negative_slopes():
    with pytest.raises(ValueError, match="slope_tan"):
        thinned_soil_depth([0.1, -0.2], **THIN)


def test_load_dem_closes_nodata_and_zeroes_their_soil(tmp_path):
    # top row first: nodes at the top-left and bottom-right corners and one inside are nodata
    path = _asc(tmp_path, [[-9999, 13, 14, 15], [20, -9999, 22, 23], [30, 31, 32, -9999]])
    grid = load_dem(path, soil_depth_m=0.8)
    assert grid.shape == (3, 4) and grid.dx == 10.0
    nodata = np.zeros(grid.shape, dtype=bool)
    nodata[2, 0] = nodata[1, 1] = nodata[0, 3] = True  # Landlab rows: bottom row is 0
    closed = grid.status_at_node == grid.BC_NODE_IS_CLOSED
    np.testing.assert_array_equal(closed, nodata.ravel())
    soil = grid.at_node["soil__depth"]
    assert np.all(soil[closed] == 0.0) and np.all(soil[~closed] == 0.8)
    z = grid.at_node["topographic__elevation"]
    assert np.all(np.isfinite(z)) and np.all(z[closed] == -9999.0)
    assert z.reshape(grid.shape)[0, 0] == 30.0


def test_load_dem_closes_nan_cells_and_keeps_elevation_finite(tmp_path):
    path = _asc(tmp_path, [[1, 2, 3], [4, "nan", 6]])
    grid = load_dem(path)
    z = grid.at_node["topographic__elevation"]
    assert np.all(np.isfinite(z))
    assert grid.status_at_node[1] == grid.BC_NODE_IS_CLOSED
    assert grid.at_node["soil__depth"][1] == 0.0


def test_load_dem_takes_soil_depth_per_node(tmp_path):
    path = _asc(tmp_path, [[-9999, 2, 3], [4, 5, 6]])
    depth = np.arange(6, dtype=float) / 10.0  # Landlab order: bottom row first
    grid = load_dem(path, soil_depth_m=depth)
    expect = depth.copy()
    expect[3] = 0.0  # the nodata node: top-left, Landlab node 3
    np.testing.assert_allclose(grid.at_node["soil__depth"], expect)
    assert depth[3] == pytest.approx(0.3)  # the caller's array is left alone
    grid = load_dem(path, soil_depth_m=depth.reshape(2, 3))
    np.testing.assert_allclose(grid.at_node["soil__depth"], expect)
    with pytest.raises(ValueError, match="soil_depth_m has 5 values"):
        load_dem(path, soil_depth_m=np.ones(5))
    with pytest.raises(ValueError, match="soil_depth_m"):
        load_dem(path, soil_depth_m=-1.0)


def test_load_dem_errors_name_the_path(tmp_path):
    missing = tmp_path / "missing.asc"
    with pytest.raises(ValueError, match="not found") as info:
        load_dem(missing)
    assert str(missing) in str(info.value)
    with pytest.raises(ValueError, match="directory") as info:
        load_dem(tmp_path)
    assert str(tmp_path) in str(info.value)
    empty = tmp_path / "empty.asc"
    empty.write_text("  \n")
    with pytest.raises(ValueError, match="empty") as info:
        load_dem(empty)
    assert str(empty) in str(info.value)
    junk = tmp_path / "junk.asc"
    junk.write_text("1 2 3\n4 5 6\n")
    with pytest.raises(ValueError, match="no valid ESRI ASCII header") as info:
        load_dem(junk)
    assert str(junk) in str(info.value)


@pytest.mark.parametrize("cellsize", ["0", "-10.0", "abc"])
def test_load_dem_rejects_bad_cellsize(tmp_path, cellsize):
    path = _asc(tmp_path, [[1, 2], [3, 4]], cellsize=cellsize)
    with pytest.raises(ValueError, match="CELLSIZE") as info:
        load_dem(path)
    assert cellsize in str(info.value) and str(path) in str(info.value)


def test_load_dem_rejects_non_square_cells(tmp_path):
    path = tmp_path / "dxdy.asc"
    path.write_text("ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ndx 10.0\ndy 5.0\n1 2\n3 4\n")
    with pytest.raises(ValueError, match="non-square") as info:
        load_dem(path)
    assert "10.0" in str(info.value) and "5.0" in str(info.value)


def test_load_dem_rejects_data_that_do_not_fit_the_header(tmp_path):
    path = tmp_path / "short.asc"
    path.write_text("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5\n")
    with pytest.raises(ValueError, match="short.asc"):
        load_dem(path)
    all_nodata = _asc(tmp_path, [[-9999, -9999], [-9999, -9999]])
    with pytest.raises(ValueError, match="no valid cells"):
        load_dem(all_nodata)


def test_cli_run_with_missing_dem_is_a_one_line_error(tmp_path, capsys):
    missing = tmp_path / "missing.asc"
    code = cli.main(["run", "--dem", str(missing), "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and str(missing) in lines[0] and "Traceback" not in captured.err
    assert not (tmp_path / "out").exists()


def test_cli_run_with_bad_cellsize_is_a_one_line_error(tmp_path, capsys):
    path = _asc(tmp_path, [[1, 2], [3, 4]], cellsize="-5")
    assert cli.main(["run", "--dem", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "CELLSIZE" in err and "-5" in err
