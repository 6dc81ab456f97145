import contextlib
import math

import numpy as np
import pytest
from landlab import FieldError, HexModelGrid
from scipy.optimize import brentq
from slope_grids import DX, planar

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide import coupling as cp
from landlab_mdslide.synthetic import hillslope_hollow


def closed_form_fs(
    slope_deg, depth, water, phi=32.0, c=2000.0, rho=1800.0, ratio=0.8, wetting=0.05
):
    a = math.radians(slope_deg)
    mu = math.tan(math.radians(phi)) * (ratio + (1 - ratio) * math.exp(-water / wetting))
    load = rho * depth + 1000.0 * water
    return (c + load * cp.G * math.cos(a) ** 2 * mu) / (load * cp.G * math.cos(a) * math.sin(a))


def soil_volume(grid, slider):
    return grid.at_node["soil__depth"].sum() * DX * DX + slider.exported_volume


def test_fs_on_a_planar_slope_is_the_closed_form():
    grid = planar()
    slider = MDShallowLandslider(grid, hydrology="paper")
    fs = grid.at_node["landslide__factor_of_safety"]
    assert np.allclose(fs, closed_form_fs(35.0, 1.0, 0.0), rtol=1e-12)
    slider.run_one_step(1800.0)  # 10 mm of rain absorbed
    assert np.allclose(fs[grid.core_nodes], closed_form_fs(35.0, 1.0, 0.01), rtol=1e-12)


def test_blocks_start_moving_when_fs_crosses_one():
    rain = 20.0
    grid = planar(rain=rain)
    slider = MDShallowLandslider(grid, update_topography=False, hydrology="paper")
    # the absorbed water at which FS = 1, and when the rain brings it
    water = brentq(lambda w: closed_form_fs(35.0, 1.0, w) - 1.0, 0.0, 1.0, xtol=1e-15)
    t_cross = water / (rain * 1e-3 / 3600.0)
    for _ in range(int(t_cross // 1800) + 2):
        slider.run_one_step(1800.0)
    trig = grid.at_node["landslide__trigger_time"][grid.core_nodes]
    md_dt = max(p.md_dt_s for p in slider.state.patches) if slider.state.patches else 0.05
    assert np.isfinite(trig).any()
    assert abs(np.nanmin(trig) - t_cross) <= md_dt + 1e-6


#: Input fields at the values of the keywords they replace (in the fields' units).
KEYWORD_VALUES = {
    "soil__internal_friction_angle": 32.0,
    "soil__saturated_hydraulic_conductivity": 1e-5 * 86400.0,  # m/day
}


@pytest.mark.parametrize(("cohesion_shift", "moves"), [(-1.0, True), (+1.0, False)])
def test_isolated_block_obeys_the_fs_written(cohesion_shift, moves):
    # one seeded core node, dry: cohesion set so that FS is just below / above 1
    grid = planar(shape=(3, 3), rain=0.0)
    a = math.radians(35.0)
    load = 1800.0
    mu = math.tan(math.radians(32.0))
    c_star = load * cp.G * math.cos(a) * (math.sin(a) - math.cos(a) * mu)
    c = c_star + cohesion_shift * 1e-6 * c_star
    dry_unstable = pytest.warns(UserWarning, match="unstable with no water at all")
    with dry_unstable if moves else contextlib.nullcontext():
        slider = MDShallowLandslider(grid, cohesion_pa=c, blocks_per_cell=1.0, halo_cells=0)
    fs = grid.at_node["landslide__factor_of_safety"][4]
    assert (fs < 1.0) == moves and abs(fs - 1.0) < 1e-5
    slider.run_one_step(60.0)
    assert np.isfinite(grid.at_node["landslide__trigger_time"][4]) == moves


@pytest.fixture(scope="module")
def storm():
    grid = hillslope_hollow()  # 32 degrees above the break, 12 below
    grid.add_full("rainfall__flux", 25.0, at="node")
    slider = MDShallowLandslider(grid, update_topography=True)
    depth0 = grid.at_node["soil__depth"].copy()
    z0 = grid.at_node["topographic__elevation"].copy()
    volume0 = soil_volume(grid, slider)
    volumes = []
    for _ in range(5):
        slider.run_one_step(3600.0)
        volumes.append(soil_volume(grid, slider))
    return grid, slider, depth0, z0, volume0, np.array(volumes)


@pytest.mark.slow
def test_storm_fails_the_steep_part_only(storm):
    grid, slider, depth0, z0, volume0, volumes = storm
    failed = grid.at_node["landslide__failed"]
    slope_deg = np.degrees(
        np.arctan(np.hypot(*cp.surface_gradient(grid.shape, grid.dx, grid.dy, z0)))
    )
    assert failed.sum() > 20
    assert not (failed & (slope_deg < 20.0)).any()  # the gentle foot holds
    assert (slope_deg[failed] > 24.0).all()
    assert (grid.at_node["landslide__displacement"][failed] > 0).all()
    assert np.isfinite(grid.at_node["landslide__trigger_time"][failed]).all()


@pytest.mark.slow
def test_storm_conserves_soil_and_accounts_erosion(storm):
    grid, slider, depth0, z0, volume0, volumes = storm
    assert np.abs(volumes - volume0).max() / volume0 < 1e-9
    change = grid.at_node["soil__depth"] - depth0
    ero = grid.at_node["landslide__cumulative_erosion"]
    dep = grid.at_node["landslide__cumulative_deposition"]
    assert np.allclose(dep - ero, change, atol=1e-12)
    assert ((ero == 0) | (dep == 0)).all() and ero.max() > 0.1 and dep.max() > 0.1
    # update_topography: the surface moved with the soil
    assert np.allclose(grid.at_node["topographic__elevation"] - z0, change, atol=1e-9)


@pytest.mark.slow
def test_flow_accumulator_runs_on_the_updated_topography(storm):
    from landlab.components import FlowAccumulator

    grid = storm[0]
    fa = FlowAccumulator(grid, flow_director="D8")
    fa.run_one_step()
    area = grid.at_node["drainage_area"]
    assert np.isfinite(area).all() and area.max() > 10 * DX * DX


def test_green_ampt_infiltration_drives_the_wetting():
    from landlab.components import SoilInfiltrationGreenAmpt

    grid = planar(slope_deg=28.0, rain=0.0)  # stays stable: FS is not changed by slides
    grid.add_full("surface_water__depth", 1e-8, at="node")
    infiltration = grid.add_full("soil_water_infiltration__depth", 1e-6, at="node")
    infiltrate = SoilInfiltrationGreenAmpt(grid, hydraulic_conductivity=2e-6)
    slider = MDShallowLandslider(grid, hydrology="paper")
    fs = []
    for _ in range(4):
        grid.at_node["surface_water__depth"][:] += 0.02  # 20 mm of rain this hour
        with np.errstate(divide="ignore", invalid="ignore"):
            infiltrate.run_one_step(3600.0)
        slider.run_one_step(3600.0)
        fs.append(grid.at_node["landslide__factor_of_safety"][grid.core_nodes].copy())
    core = grid.core_nodes
    assert infiltration[core].min() > 0.01
    assert (np.diff(np.array(fs), axis=0) < 0).all()  # wetter, weaker
    # the component absorbed exactly what Green-Ampt infiltrated (rainfall__flux is 0)
    expected = [closed_form_fs(28.0, 1.0, w) for w in infiltration[core]]
    assert np.allclose(fs[-1], expected, rtol=1e-9)
    assert not grid.at_node["landslide__failed"].any()


def test_precipitation_component_feeds_the_rain():
    """PrecipitationDistribution writes rainfall__flux at grid: the component reads it."""
    from landlab.components import PrecipitationDistribution

    grid = planar(slope_deg=25.0, rain=0.0)
    grid.at_node.pop("rainfall__flux")
    storms = PrecipitationDistribution(
        grid,
        mean_storm_duration=2.0,
        mean_interstorm_duration=6.0,
        mean_storm_depth=15.0,
        total_t=48.0,
        random_seed=7,
    )
    slider = MDShallowLandslider(grid, hydrology="paper")
    absorbed = 0.0
    for duration_h, intensity_mm_h in storms.yield_storm_interstorm_duration_intensity():
        assert grid.at_grid["rainfall__flux"] == intensity_mm_h
        slider.run_one_step(duration_h * 3600.0)
        absorbed += intensity_mm_h * duration_h * 1e-3
    assert absorbed > 0.005
    fs = grid.at_node["landslide__factor_of_safety"][grid.core_nodes]
    assert np.allclose(fs, closed_form_fs(25.0, 1.0, absorbed), rtol=1e-9)


def test_side_by_side_with_landslide_probability():
    from landlab.components import LandslideProbability

    grid = hillslope_hollow()
    slope = np.hypot(
        *cp.surface_gradient(grid.shape, grid.dx, grid.dy, grid.at_node["topographic__elevation"])
    )
    grid.add_field("topographic__slope", slope, at="node")
    grid.add_full("soil__density", 1800.0, at="node")
    grid.add_full("soil__internal_friction_angle", 32.0, at="node")
    grid.add_full("soil__mode_total_cohesion", 2000.0, at="node")
    grid.add_full("soil__minimum_total_cohesion", 1500.0, at="node")
    grid.add_full("soil__maximum_total_cohesion", 2500.0, at="node")
    grid.add_full("soil__saturated_hydraulic_conductivity", 0.5, at="node")
    grid.add_full("soil__transmissivity", 0.5, at="node")
    grid.add_field("soil__thickness", grid.at_node["soil__depth"].copy(), at="node")
    grid.add_full("topographic__specific_contributing_area", 50.0, at="node")
    grid.add_full("rainfall__flux", 25.0, at="node")
    with pytest.warns(UserWarning, match="saturated_hydraulic_conductivity .* is used instead of"):
        slider = MDShallowLandslider(grid)  # LandslideProbability's field, not the keyword
    for _ in range(2):  # wet, before the slide
        slider.run_one_step(3600.0)
    fs = grid.at_node["landslide__factor_of_safety"].copy()
    ls = LandslideProbability(
        grid,
        number_of_iterations=50,
        seed=3,
        groundwater__recharge_distribution="uniform",
        groundwater__recharge_min_value=50.0,
        groundwater__recharge_max_value=100.0,
    )
    ls.calculate_landslide_probability()
    prob = grid.at_node["landslide__probability_of_failure"]
    core = grid.core_nodes
    slope_deg = np.degrees(np.arctan(slope[core]))
    steep, gentle = slope_deg > 24.0, slope_deg < 20.0
    # both screens single out the steep upper slope and spare the gentle foot
    assert fs[core][steep].mean() < 1.3 < fs[core][gentle].min()
    assert prob[core][steep].mean() > 0.3 > prob[core][gentle].max()
    # where failure is more probable our FS is lower (rank correlation)
    ranks = lambda v: np.argsort(np.argsort(v))  # noqa: E731
    rho = np.corrcoef(ranks(fs[core]), ranks(prob[core]))[0, 1]
    assert rho < -0.5


def test_save_load_mid_storm_continues_identically(tmp_path):
    def make():
        grid = planar(shape=(8, 6), slope_deg=35.0, rain=30.0)
        return grid, MDShallowLandslider(grid, seed_fs=1.3)  # blocks wait to trigger

    grid_a, a = make()
    for _ in range(5):
        a.run_one_step(1800.0)
    grid_b, b = make()
    for _ in range(2):
        b.run_one_step(1800.0)
    assert b.n_active_patches > 0  # saved with blocks waiting to trigger
    path = tmp_path / "mid_storm.nc"
    b.save(path)
    c = MDShallowLandslider.load(path)
    for _ in range(3):
        c.run_one_step(1800.0)
    for name in grid_a.at_node:
        assert np.array_equal(grid_a.at_node[name], c.grid.at_node[name], equal_nan=True), name
    assert a.exported_volume == c.exported_volume
    assert np.isfinite(c.grid.at_node["landslide__trigger_time"]).any()


def test_mapped_source_area_is_released():
    grid = planar(shape=(10, 8), slope_deg=30.0, rain=0.0)
    ids = grid.add_zeros("mass__wasting_id", at="node", dtype=int)
    source = (
        (grid.x_of_node < 35)
        & (grid.x_of_node > 5)
        & (grid.y_of_node > 25)
        & (grid.y_of_node < 65)
    )
    ids[source] = 1
    slider = MDShallowLandslider(grid)
    assert (grid.at_node["landslide__factor_of_safety"][source] > 1).all()  # stable itself
    slider.run_one_step(600.0)
    failed = grid.at_node["landslide__failed"]
    assert failed[source].all() and not failed[~source].any()
    # the released debris runs down the 30 degree plane (Voellmy) and out of its open edge
    deposited = grid.at_node["landslide__cumulative_deposition"][~source].sum() * DX * DX
    assert deposited + slider.exported_volume > 0.5 * 1.0 * DX * DX * source.sum()


def _snapshot(grid):
    return {name: grid.at_node[name].copy() for name in grid.at_node}


@pytest.mark.parametrize(
    ("field", "value", "error", "match"),
    [
        ("soil__depth", np.nan, ValueError, "soil__depth"),
        ("soil__depth", -0.5, ValueError, "soil__depth must be >= 0"),
        ("topographic__elevation", np.nan, ValueError, "topographic__elevation"),
        ("topographic__slope", np.nan, ValueError, "topographic__slope"),
        ("topographic__slope", -1.0, ValueError, "slope below 90 degrees"),
        ("topographic__slope", np.inf, ValueError, "topographic__slope"),
        ("rainfall__flux", -3.0, ValueError, "rainfall__flux must be >= 0"),
        ("soil__internal_friction_angle", 95.0, ValueError, "soil__internal_friction_angle"),
        ("topographic__elevation", -9999.0, ValueError, "nodata marker -9999.0 at open node"),
        ("topographic__elevation", -3.4028234663852886e38, ValueError, "nodata marker"),
        ("mass__wasting_id", np.nan, ValueError, "mass__wasting_id must be whole numbers"),
        ("mass__wasting_id", -1.0, ValueError, "mass__wasting_id must be whole numbers"),
        ("mass__wasting_id", 1.5, ValueError, "mass__wasting_id must be whole numbers"),
        ("soil_water_infiltration__depth", 0.0, ValueError, "must not decrease"),
        ("soil_water_infiltration__depth", -0.1, ValueError, "must be >= 0"),
        ("soil__saturated_hydraulic_conductivity", 0.0, ValueError, "must be > 0"),
    ],
)
def test_bad_field_values_are_rejected_and_change_nothing(field, value, error, match):
    grid = planar()
    if field == "mass__wasting_id":
        grid.add_zeros(field, at="node", dtype=int)
    elif field not in grid.at_node:  # at the keyword's value: no word of it
        grid.add_full(field, KEYWORD_VALUES.get(field, 0.5), at="node")
    slider = MDShallowLandslider(grid)
    slider.run_one_step(600.0)
    if field == "mass__wasting_id" and value != int(value if np.isfinite(value) else 0):
        grid.at_node[field] = grid.at_node[field].astype(float)  # float ids, after the start
    grid.at_node[field][7] = value  # an open (core) node
    before = _snapshot(grid)
    with pytest.raises(error, match=match):
        slider.run_one_step(600.0)
    after = _snapshot(grid)
    assert before.keys() == after.keys()
    for name in before:
        assert np.array_equal(before[name], after[name], equal_nan=True), name


@pytest.mark.parametrize("at", ["link", "cell"])
def test_rain_at_another_location_is_an_error(at):
    grid = planar(rain=0.0)
    grid.at_node.pop("rainfall__flux")
    slider = MDShallowLandslider(grid)
    grid.add_ones("rainfall__flux", at=at)
    before = _snapshot(grid)
    with pytest.raises(FieldError, match=f"rainfall__flux must be at node or at grid.*{at}"):
        slider.run_one_step(60.0)
    for name, values in before.items():
        assert np.array_equal(values, grid.at_node[name], equal_nan=True), name


def test_rain_at_grid_is_read_and_a_bad_one_rejected():
    results = []
    for where in ("node", "grid"):
        grid = planar(rain=0.0)
        grid.at_node.pop("rainfall__flux")
        slider = MDShallowLandslider(grid)
        grid.add_field(
            "rainfall__flux",
            20.0 if where == "grid" else np.full(grid.number_of_nodes, 20.0),
            at=where,
        )
        slider.run_one_step(3600.0)
        results.append(grid.at_node["soil_water__depth"].copy())
    assert np.array_equal(*results) and results[0].max() > 0.0
    grid.at_grid["rainfall__flux"] = -1.0
    with pytest.raises(ValueError, match="rainfall__flux at grid"):
        slider.run_one_step(60.0)


def test_float32_inout_field_is_a_field_error_float32_input_is_read():
    grid = planar()
    grid.add_field(
        "soil__depth", np.ones(grid.number_of_nodes, np.float32), at="node", clobber=True
    )
    with pytest.raises(FieldError, match="soil__depth"):
        MDShallowLandslider(grid)
    runs = {}
    for dtype in (np.float64, np.float32, np.int64):
        grid = planar()
        slider = MDShallowLandslider(grid)
        grid.at_node["rainfall__flux"] = np.full(grid.number_of_nodes, 5.0, dtype=dtype)
        slider.run_one_step(np.int64(600))
        runs[dtype] = grid.at_node["landslide__factor_of_safety"].copy()
    assert np.array_equal(runs[np.float64], runs[np.float32])
    assert np.array_equal(runs[np.float64], runs[np.int64])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(friction_angle_deg=95.0), "friction_angle_deg"),
        (dict(seed_fs=0.0), "seed_fs"),
        (dict(wet_friction_ratio=1.5), "wet_friction_ratio"),
        (dict(halo_cells=-1), "halo_cells"),
        (dict(md_dt_s=-1.0), "md_dt_s"),
        (dict(cohesion_pa=np.nan), "cohesion_pa"),
    ],
)
def test_bad_keywords_are_rejected(kwargs, match):
    grid = planar()
    before = _snapshot(grid)
    with pytest.raises(ValueError, match=match):
        MDShallowLandslider(grid, **kwargs)
    assert set(grid.at_node) == set(before)


def test_misspelt_keyword_is_a_type_error_naming_it():
    grid = planar()
    with pytest.raises(TypeError, match="friction_angel_deg"):
        MDShallowLandslider(grid, friction_angel_deg=30.0)


def test_non_raster_grid_and_bad_dt_are_rejected():
    hexgrid = HexModelGrid((4, 4))
    hexgrid.add_zeros("topographic__elevation", at="node")
    hexgrid.add_zeros("soil__depth", at="node")
    with pytest.raises(ValueError, match="RasterModelGrid"):
        MDShallowLandslider(hexgrid)
    slider = MDShallowLandslider(planar())
    for dt in (0.0, -1.0, np.nan, "1h"):
        with pytest.raises(ValueError, match="dt"):
            slider.run_one_step(dt)
