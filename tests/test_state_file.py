"""State files (``MDShallowLandslider.save`` / ``load``): damaged or foreign content fails."""

import math
import os

import netCDF4
import numpy as np
import pytest
import xarray as xr
from landlab import RasterModelGrid

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide import state as st

DX = 10.0


def planar(shape, slope_deg=35.0, rain=30.0):
    """A plane dipping east, 1 m of soil, uniform rain (mm/h)."""
    grid = RasterModelGrid(shape, xy_spacing=DX)
    tan = math.tan(math.radians(slope_deg))
    grid.add_field("topographic__elevation", 500.0 - tan * grid.x_of_node, at="node")
    grid.add_full("soil__depth", 1.0, at="node")
    grid.add_full("rainfall__flux", rain, at="node")
    return grid


def mid_storm(shape=(8, 6), steps=2):
    slider = MDShallowLandslider(planar(shape), seed_fs=1.3)  # blocks wait to trigger
    for _ in range(steps):
        slider.run_one_step(1800.0)
    assert slider.n_active_patches > 0  # saved with blocks waiting to trigger
    return slider


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A state file saved mid-storm, its bytes and the component it loads to."""
    path = tmp_path_factory.mktemp("state") / "mid_storm.nc"
    mid_storm().save(path)
    return path, path.read_bytes(), MDShallowLandslider.load(path)


@pytest.fixture(scope="module")
def foreign(tmp_path_factory):
    """A state file of a larger grid, whose patch stands on nodes beyond the small grid."""
    path = tmp_path_factory.mktemp("foreign") / "other_grid.nc"
    mid_storm(shape=(12, 10)).save(path)
    return path


def copy_of(saved, tmp_path, name="copy.nc"):
    path = tmp_path / name
    path.write_bytes(saved[1])
    return path


def assert_same_state(a, b, tmp_path=None):
    """Same grid, fields, bookkeeping and patches; with ``tmp_path``, then also the same
    file content when both are saved again."""
    assert a.grid.shape == b.grid.shape and (a.grid.dx, a.grid.dy) == (b.grid.dx, b.grid.dy)
    assert np.array_equal(a.grid.status_at_node, b.grid.status_at_node)
    assert set(a.grid.at_node) == set(b.grid.at_node)
    for name in a.grid.at_node:
        assert np.array_equal(a.grid.at_node[name], b.grid.at_node[name], equal_nan=True), name
    assert np.array_equal(a.state.water_m, b.state.water_m) and a.state.time_s == b.state.time_s
    assert len(a.state.patches) == len(b.state.patches)
    for p, q in zip(a.state.patches, b.state.patches, strict=True):
        xr.testing.assert_identical(p.model.state(), q.model.state())
        assert np.array_equal(p.origin, q.origin) and p.window == q.window
    if tmp_path is None:
        return
    a.save(tmp_path / "again_a.nc")
    b.save(tmp_path / "again_b.nc")
    assert st.content_digest_of(tmp_path / "again_a.nc") == st.content_digest_of(
        tmp_path / "again_b.nc"
    )


def flipped(data, offset, length=64, mask=0xFF):
    out = bytearray(data)
    for i in range(offset, min(offset + length, len(out))):
        out[i] ^= mask
    return bytes(out)


# --------------------------------------------------------------------------- round trip


def test_round_trip_continues_bit_for_bit(tmp_path):
    a = mid_storm(steps=2)
    b = mid_storm(steps=2)
    path = tmp_path / "state.nc"
    b.save(path)
    assert sorted(os.listdir(tmp_path)) == ["state.nc"]  # no temporary file left behind
    c = MDShallowLandslider.load(path)
    c.save(tmp_path / "resaved.nc")  # the loaded component writes the very same content
    assert st.content_digest_of(tmp_path / "resaved.nc") == st.content_digest_of(path)
    for _ in range(3):
        a.run_one_step(1800.0)
        c.run_one_step(1800.0)
    for name in a.grid.at_node:
        assert np.array_equal(a.grid.at_node[name], c.grid.at_node[name], equal_nan=True), name
    assert a.exported_volume == c.exported_volume
    assert np.isfinite(c.grid.at_node["landslide__trigger_time"]).any()


@pytest.mark.parametrize("rain", [30.0, [30.0]], ids=["scalar", "one value"])
def test_rain_at_grid_is_saved_and_the_run_continues_bit_for_bit(tmp_path, rain):
    # only node fields were saved: a loaded run lost PrecipitationDistribution's rain
    def storm():
        grid = planar((8, 6))
        grid.at_node.pop("rainfall__flux")
        grid.add_field("rainfall__flux", rain, at="grid")
        slider = MDShallowLandslider(grid, seed_fs=1.3)
        slider.run_one_step(1800.0)
        return slider

    a, b = storm(), storm()
    b.save(tmp_path / "state.nc")
    c = MDShallowLandslider.load(tmp_path / "state.nc")
    assert np.shape(c.grid.at_grid["rainfall__flux"]) == np.shape(rain)
    assert np.array_equal(c.grid.at_grid["rainfall__flux"], rain)
    for each in (a, c):
        each.run_one_step(1800.0)
    for name in a.grid.at_node:
        assert np.array_equal(a.grid.at_node[name], c.grid.at_node[name], equal_nan=True), name
    assert a.water_balance == c.water_balance


def test_fields_at_grid_of_any_shape_round_trip_and_text_is_left_out(tmp_path):
    path = tmp_path / "state.nc"
    slider = MDShallowLandslider(planar((8, 6)))
    at_grid = {"a": 3.0, "b": (3.0, 4.0), "d": True}
    for name, value in at_grid.items():
        slider.grid.at_grid[name] = value
    slider.grid.at_grid["note"] = "a string"
    with pytest.warns(UserWarning, match="'note' at grid holds <U8 values, not numbers"):
        slider.save(path)
    loaded = MDShallowLandslider.load(path).grid
    assert "note" not in loaded.at_grid.keys()
    for name, value in at_grid.items():
        assert np.array_equal(loaded.at_grid[name], value), name
        assert np.asarray(loaded.at_grid[name]).dtype == np.asarray(value).dtype, name


def test_a_field_at_grid_holding_no_numbers_fails_to_load(tmp_path):
    path = tmp_path / "state.nc"
    slider = MDShallowLandslider(planar((8, 6)))
    slider.grid.add_field("rainfall__flux", 30.0, at="grid")
    slider.save(path)
    with netCDF4.Dataset(path, "a") as nc:
        nc["at_grid"].createVariable("words", str, ())[...] = "a string"
    st._seal(path)
    with pytest.raises(ValueError, match=r"at_grid/words holds .* values, not numbers"):
        MDShallowLandslider.load(path)


def test_load_keeps_the_wet_factor_of_safety(tmp_path):
    # load() recomputed FS dry (1.210 where 1.119 was saved), and its "restore" copied the
    # xarray-backed field onto itself
    a = mid_storm(steps=2)
    a.save(tmp_path / "state.nc")
    fs = a.grid.at_node["landslide__factor_of_safety"]
    dry = MDShallowLandslider(planar((8, 6)), seed_fs=1.3).grid.at_node[
        "landslide__factor_of_safety"
    ]
    core = a.grid.core_nodes
    assert (fs[core] < dry[core]).all()  # the storm's water lowered it
    c = MDShallowLandslider.load(tmp_path / "state.nc")
    assert np.array_equal(c.grid.at_node["landslide__factor_of_safety"], fs)
    assert not np.shares_memory(c.grid.at_node["landslide__factor_of_safety"], fs)


def test_the_file_carries_its_checksum(saved):
    path = saved[0]
    with netCDF4.Dataset(path) as nc:
        stored = nc.getncattr(st.CHECKSUM_ATTR)
        assert int(nc.getncattr(st.FORMAT_ATTR)) == st.FORMAT_VERSION
    assert len(stored) == 64 and st.verify_state_file(path) == stored
    assert st.content_digest_of(path) == stored


# ------------------------------------------------------------------------ flipped bytes


def test_64_flipped_bytes_in_the_middle_fail_to_load(saved, tmp_path):
    path = tmp_path / "flipped.nc"
    path.write_bytes(flipped(saved[1], len(saved[1]) // 2))
    with pytest.raises(ValueError, match="flipped.nc") as err:
        MDShallowLandslider.load(path)
    assert "damaged" in str(err.value) or "not a readable" in str(err.value)


def test_a_flip_inside_a_field_is_caught_by_the_checksum(saved, tmp_path):
    # HDF5 checks none of the raw data: without the checksum this file loads, different
    elevation = saved[2].grid.at_node["topographic__elevation"].astype("<f8").tobytes()
    start = saved[1].find(elevation)
    assert start > 0
    path = tmp_path / "one_bit.nc"
    path.write_bytes(flipped(saved[1], start + 8 * 20 + 3, length=1, mask=0x01))
    with pytest.raises(ValueError, match=r"one_bit\.nc is damaged or was modified"):
        MDShallowLandslider.load(path)


@pytest.mark.parametrize(("length", "mask"), [(64, 0xFF), (1, 0x10)])
def test_flips_anywhere_fail_or_change_nothing(saved, tmp_path, length, mask):
    data, reference = saved[1], saved[2]
    outcomes = {"damaged": 0, "unreadable": 0, "unchanged": 0}
    path = tmp_path / "flipped.nc"
    start = 61 if length == 1 else 0  # the single-bit sweep looks at other offsets
    offsets = [
        *np.linspace(start, len(data) - length, 32).astype(int),
        *(
            data.find(values.astype("<f8").tobytes()) + 8
            for values in (
                reference.grid.at_node["topographic__elevation"],
                reference.state.patches[0].model.x,
            )
        ),
    ]  # and inside two arrays for sure
    for offset in offsets:
        path.write_bytes(flipped(data, int(offset), length, mask))
        try:
            loaded = MDShallowLandslider.load(path)
        except ValueError as err:  # nothing else may escape
            assert str(path) in str(err)
            outcomes["damaged" if "damaged or was modified" in str(err) else "unreadable"] += 1
        else:  # the flip hit padding that carries no content: the very same state
            assert st.content_digest_of(path) == st.content_digest_of(saved[0])
            assert_same_state(loaded, reference)
            outcomes["unchanged"] += 1
    assert outcomes["damaged"] >= 2, outcomes  # the flips inside the arrays, at least


def test_truncated_file_fails_to_load(saved, tmp_path):
    path = tmp_path / "truncated.nc"
    path.write_bytes(saved[1][: len(saved[1]) // 2])
    with pytest.raises(ValueError, match="truncated.nc is not a readable"):
        MDShallowLandslider.load(path)


# ------------------------------------------------------------------ modified with netCDF4


def _set_value(nc):
    nc["grid"]["soil__depth"][5] = 0.5


def _set_attr(nc):
    nc["component"].setncattr("time_s", 0.0)


def _add_variable(nc):
    nc["component"].createVariable("extra", "f8", ("node",))[:] = 1.0


def _set_patch_value(nc):
    var = nc["patch_0"]["x"]
    var[0] = var[0] + 1e-9


def _forge_checksum(nc):
    nc.setncattr(st.CHECKSUM_ATTR, "0" * 64)


@pytest.mark.parametrize(
    "modify", [_set_value, _set_attr, _add_variable, _set_patch_value, _forge_checksum]
)
def test_a_modified_file_fails_the_checksum(saved, tmp_path, modify):
    path = copy_of(saved, tmp_path)
    with netCDF4.Dataset(path, "a") as nc:
        modify(nc)
    with pytest.raises(ValueError, match=r"copy\.nc is damaged or was modified"):
        MDShallowLandslider.load(path)


def test_the_checksum_covers_variables_it_does_not_know(saved, tmp_path):
    # a per-node array added to the component group (as new soil-water state will be) is
    # in the checksum with no change to the checksum code
    path = copy_of(saved, tmp_path)
    with netCDF4.Dataset(path, "a") as nc:
        nc["component"].createVariable("new_store_m", "f8", ("node",))[:] = 0.25
    st._seal(path)
    st.verify_state_file(path)
    assert_same_state(MDShallowLandslider.load(path), saved[2], tmp_path)
    with netCDF4.Dataset(path, "a") as nc:
        nc["component"]["new_store_m"][3] = 0.5
    with pytest.raises(ValueError, match="damaged or was modified"):
        MDShallowLandslider.load(path)


# ------------------------------------------------------------------- foreign or unsound


def _rebuild(path, out, replace):
    """A copy of state file ``path`` with some groups replaced: ``{group: Dataset}``."""
    with netCDF4.Dataset(path) as nc:
        groups = list(nc.groups)
        root = {name: nc.getncattr(name) for name in nc.ncattrs()}
    mode = "w"
    for group in groups:
        if group in replace:
            ds = replace[group]
        else:
            with xr.open_dataset(path, group=group, engine="netcdf4") as ds:
                ds = ds.load()
        ds.to_netcdf(out, group=group, mode=mode, engine="netcdf4")
        mode = "a"
    with netCDF4.Dataset(out, "a") as nc:
        for name, value in root.items():
            nc.setncattr(name, value)
    return out


def test_a_patch_from_another_grid_fails_before_any_step(saved, foreign, tmp_path):
    with xr.open_dataset(foreign, group="patch_0", engine="netcdf4") as other:
        other = other.load()
    assert other["patch_origin"].values.max() >= saved[2].grid.number_of_nodes
    path = _rebuild(saved[0], tmp_path / "mixed.nc", {"patch_0": other})
    with pytest.raises(ValueError, match=r"mixed\.nc is damaged or was modified"):
        MDShallowLandslider.load(path)
    # even with a checksum that matches (a writer gone wrong), the layout checks catch it
    st._seal(path)
    with pytest.raises(
        ValueError,
        match=r"patch_0/patch_origin holds node indices .* "
        r"the grid has 48 nodes",
    ):
        MDShallowLandslider.load(path)


def test_component_arrays_must_fit_the_grid(saved, tmp_path):
    with xr.open_dataset(saved[0], group="component", engine="netcdf4") as comp:
        short = comp.load().isel(node=slice(0, -1))
    path = _rebuild(saved[0], tmp_path / "short.nc", {"component": short})
    st._seal(path)
    with pytest.raises(ValueError, match=r"component/\w+ has shape \(47,\).* 48 nodes"):
        MDShallowLandslider.load(path)


def test_a_patch_count_that_does_not_match_its_groups(saved, tmp_path):
    path = copy_of(saved, tmp_path)
    with netCDF4.Dataset(path, "a") as nc:
        nc["component"].setncattr("n_patches", 3)
    st._seal(path)
    with pytest.raises(ValueError, match="n_patches = 3"):
        MDShallowLandslider.load(path)


def test_files_that_are_no_state_files(tmp_path, saved):
    plain = tmp_path / "plain.nc"
    xr.Dataset({"soil__depth": ("node", np.ones(4))}).to_netcdf(plain, engine="netcdf4")
    empty = tmp_path / "empty.nc"
    empty.write_bytes(b"")
    text = tmp_path / "notes.nc"
    text.write_text("grid 8 x 6\n")
    legacy = tmp_path / "legacy.nc"  # the groups, no checksum (as saved before it had one)
    st._write_groups(saved[2], legacy)
    for path, match in (
        (plain, "no groups 'grid' and 'component'"),
        (empty, "empty"),
        (text, "netCDF/HDF5 cannot read it"),
        (legacy, "no checksum"),
        (tmp_path, "directory"),
    ):
        with pytest.raises(ValueError, match=match) as err:
            MDShallowLandslider.load(path)
        assert str(path) in str(err.value)
    with pytest.raises(FileNotFoundError, match="missing.nc"):
        MDShallowLandslider.load(tmp_path / "missing.nc")


@pytest.mark.parametrize(("version", "loads"), [(1, False), (2, True), (7, False)])
def test_only_files_of_this_layout_version_load(saved, tmp_path, version, loads):
    # layout 1 was never released: its compatibility code is gone
    path = tmp_path / "versioned.nc"
    path.write_bytes(saved[1])
    with netCDF4.Dataset(path, "a") as nc:
        nc.setncattr(st.FORMAT_ATTR, np.int32(version))
    with netCDF4.Dataset(path, "a") as nc:  # re-sealed, as that version wrote it
        nc.setncattr(st.CHECKSUM_ATTR, st.content_digest_of(path))
    if loads:
        MDShallowLandslider.load(path)
    else:
        with pytest.raises(ValueError, match="reads versions 2"):
            MDShallowLandslider.load(path)


def test_every_kinematic_and_ledger_array_is_saved_and_follows_the_blocks():
    # the named groups are the single declaration: a saved state holds each field, and
    # removing or adding blocks keeps each per-block field at one value per block
    from landlab_mdslide.md import PAPER, BlockModel
    from landlab_mdslide.md.arrays import Kinematics, Ledger

    model = BlockModel.lattice(6, 4, PAPER, seed=2)
    model.run(200, record_every=200)
    saved = set(model.state().data_vars)
    assert set(Kinematics._fields) | set(Ledger._fields) <= saved
    model.remove_blocks(np.arange(24) < 4)
    model.add_blocks([30.0, 31.0], [0.0, 0.0], [1.0, 1.0], vx=[0.5, 0.0])
    for name, values in model._kin._asdict().items():
        assert values.shape == (22,), name
    assert model.moving_flags[-2:].tolist() == [1, 0]
    assert model._kin.x0[-2:].tolist() == [30.0, 31.0]
    resumed = BlockModel.from_state(model.state())
    a, b = model.run(50).x.values, resumed.run(50).x.values
    np.testing.assert_array_equal(a, b)


def test_two_runs_of_one_seed_save_the_same_bytes():
    # a saved state holds only the filled part of the neighbour list, not its scratch tail
    from landlab_mdslide.md import PAPER, BlockModel

    states = []
    for _ in range(2):
        model = BlockModel.lattice(12, 6, PAPER, seed=4)
        model.run(400, record_every=400)
        states.append(model.state())
    for name in states[0].data_vars:
        a, b = states[0][name].values, states[1][name].values
        assert a.dtype == b.dtype and a.shape == b.shape, name
        assert a.tobytes() == b.tobytes(), name
    assert states[0]["nbr_j"].size == int(states[0]["nlist"].values[0])
