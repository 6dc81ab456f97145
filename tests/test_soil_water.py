"""Soil water that drains and converges (``hydrology="topmodel"``), and the paper's mode."""

import warnings

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide import soil_water as sw
from landlab_mdslide.grid.hydrology import substep_ends
from landlab_mdslide.synthetic import hollow_and_flanks

MM_PER_DAY_AS_MM_PER_HR = 1.0 / 24.0


def planar(shape=(10, 6), slope_deg=25.0, depth=1.0, open_bottom=True):
    """A plane facing south (-y), its lower edge open, the other edges closed."""
    grid = RasterModelGrid(shape, xy_spacing=10.0)
    grid.add_field(
        "topographic__elevation", np.tan(np.radians(slope_deg)) * grid.y_of_node, at="node"
    )
    grid.add_full("soil__depth", depth, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, not open_bottom)
    return grid


def balance_error(slider):
    b = slider.water_balance
    return abs(b["stored"] - b["stored_start"] - (b["in"] - b["outflow"] - b["runoff"]))


def test_the_hollow_triggers_first_flanks_of_equal_slope_hold():
    grid = hollow_and_flanks()
    hollow = grid.y_of_node >= 100.0 - 1e-9  # at and above the channel head
    core = np.zeros(grid.number_of_nodes, bool)
    core[grid.core_nodes] = True
    grid.add_full("rainfall__flux", 5.0, at="node")
    slider = MDShallowLandslider(grid, conductivity_m_per_s=1e-4)
    trig = grid.at_node["landslide__trigger_time"]
    fs = grid.at_node["landslide__factor_of_safety"]
    for _ in range(48):
        slider.run_one_step(3600.0)
        if np.isfinite(trig).any():
            break
    assert np.isfinite(trig).any()
    first = int(np.nanargmin(trig))
    assert hollow[first]
    assert not np.isfinite(trig[~hollow]).any()  # the flanks have not moved
    assert fs[~hollow & core].min() > 1.0
    wet = grid.at_node["soil__relative_wetness"]
    assert wet[hollow & core].max() > 1.25 * wet[~hollow & core].max()
    # the paper's water stays where it falls: no hollow is wetter, the plane fails alike
    grid = hollow_and_flanks()
    grid.add_full("rainfall__flux", 5.0, at="node")
    paper = MDShallowLandslider(grid, hydrology="paper")
    paper.run_one_step(3600.0)
    water = grid.at_node["soil_water__depth"]
    assert np.allclose(water[core], 5e-3, rtol=1e-12)


def test_fs_recovers_towards_dry_after_a_storm_and_a_long_dry_spell():
    results = {}
    for hydrology in ("topmodel", "paper"):
        grid = planar()
        rain = grid.add_zeros("rainfall__flux", at="node")
        slider = MDShallowLandslider(grid, hydrology=hydrology, conductivity_m_per_s=1e-4)
        fs = grid.at_node["landslide__factor_of_safety"]
        core = grid.core_nodes
        fs_dry = fs[core].copy()
        fs_wet = fs_dry.copy()  # the lowest of each node (the water from upslope comes late)
        rain[:] = 10.0
        for step in range(12 + 60):
            if step == 12:
                rain[:] = 0.0
            slider.run_one_step(3600.0 if step < 12 else 86400.0)
            fs_wet = np.minimum(fs_wet, fs[core])
        assert not grid.at_node["landslide__failed"].any()
        results[hydrology] = fs_dry, fs_wet, fs[core].copy()
    fs_dry, fs_wet, fs_end = results["topmodel"]
    assert (fs_wet < fs_dry - 0.05).all()
    assert (fs_end > fs_wet).all() and (fs_end <= fs_dry + 1e-12).all()
    assert ((fs_dry - fs_end) < 0.1 * (fs_dry - fs_wet)).all()
    fs_dry, fs_wet, fs_end = results["paper"]  # water never leaves
    assert np.array_equal(fs_end, fs_wet) and (fs_wet < fs_dry).all()


@pytest.mark.parametrize("inputs", ["rain", "infiltration"])
def test_water_volume_balances_in_drained_stored_through_slides(inputs):
    grid = hollow_and_flanks()
    slider = MDShallowLandslider(
        grid, conductivity_m_per_s=1e-4, update_topography=True, antecedent_recharge_mm_per_day=0.5
    )
    rng = np.random.default_rng(3)
    if inputs == "rain":
        rain = grid.add_zeros("rainfall__flux", at="node")
    else:
        infiltrated = grid.add_zeros("soil_water_infiltration__depth", at="node")
    for hour in range(30):
        intensity = rng.uniform(0.0, 20.0, grid.number_of_nodes) if hour < 20 else 0.0
        if inputs == "rain":
            rain[:] = intensity
        else:
            infiltrated += intensity * 1e-3
        slider.run_one_step(3600.0)
    assert grid.at_node["landslide__failed"].any()  # soil moved and took water with it
    b = slider.water_balance
    assert b["in"] > 100.0 and b["outflow"] > 0 and b["runoff"] > 0
    assert balance_error(slider) <= 1e-9 * b["in"]


def _steady(grid, recharge_mm_per_day, **kwargs):
    grid.add_full("rainfall__flux", recharge_mm_per_day * MM_PER_DAY_AS_MM_PER_HR, at="node")
    slider = MDShallowLandslider(grid, cohesion_pa=1e7, **kwargs)
    for _ in range(6):
        slider.run_one_step(1e9)
    assert not np.isfinite(grid.at_node["landslide__trigger_time"]).any()
    return slider


def test_steady_wetness_is_the_closed_form_on_a_plane():
    grid = planar(shape=(12, 5), slope_deg=20.0)
    recharge = 2.0 * 1e-3 / 86400.0
    slider = _steady(grid, 2.0)
    core = grid.core_nodes
    rows = core // grid.shape[1]
    upslope_area = (grid.shape[0] - 1 - rows) * 100.0  # the core cells above and itself
    sin = np.sin(np.radians(20.0))
    closed_form = np.minimum(recharge * upslope_area / (1e-5 * 1.0 * 10.0 * sin), 1.0)
    wetness = grid.at_node["soil__relative_wetness"][core]
    assert 0.1 < closed_form.max() < 1.0  # the test is not at saturation
    assert np.allclose(wetness, closed_form, rtol=1e-9, atol=0.0)
    assert balance_error(slider) <= 1e-9 * slider.water_balance["in"]


def test_steady_wetness_is_the_closed_form_on_a_cone_with_the_users_routing():
    """D-infinity routing (FlowAccumulator's fields on the grid); on a cone the specific
    area ``a / b`` is ``r / 2``."""
    from landlab.components import FlowAccumulator

    grid = RasterModelGrid((31, 31), xy_spacing=10.0)
    r = np.hypot(grid.x_of_node - 145.0, grid.y_of_node - 145.0)  # the apex between nodes
    grid.add_field("topographic__elevation", 200.0 - 0.5 * r, at="node")
    grid.add_ones("soil__depth", at="node")
    FlowAccumulator(grid, flow_director="DINF").run_one_step()
    at = grid.at_node
    assert at["flow__receiver_node"].ndim == 2
    slider = _steady(grid, 1.0)
    # drainage area from the routing's own receivers and proportions (FlowAccumulator's
    # D-infinity drainage_area departs from them by about 5e-8)
    area = np.zeros(grid.number_of_nodes)
    area[grid.core_nodes] = 100.0
    receivers, proportions = at["flow__receiver_node"], at["flow__receiver_proportions"]
    for node in at["flow__upstream_node_order"][::-1]:
        for to, share in zip(receivers[node], proportions[node], strict=True):
            if to >= 0 and to != node:
                area[to] += share * area[node]
    assert np.allclose(area, at["drainage_area"], rtol=1e-6)
    inputs = slider._inputs_now()
    slope = np.hypot(inputs.dzdx, inputs.dzdy)
    closed_form = sw.steady_state_wetness(1e-3 / 86400.0, area, 10.0, 1e-5, slope)
    core = grid.core_nodes
    wetness = at["soil__relative_wetness"]
    assert 0.05 < closed_form[core].max() and closed_form[core].max() < 1.0
    assert np.allclose(wetness[core], closed_form[core], rtol=1e-9, atol=0.0)
    ring = core[(r[core] > 40.0) & (r[core] < 120.0)]
    assert abs(np.median(area[ring] / 10.0 / (r[ring] / 2.0)) - 1.0) < 0.15


def test_paper_mode_keeps_the_water_where_it_fell():
    grid = planar()
    grid.add_full("rainfall__flux", 3.6, at="node")  # 1e-6 m/s
    slider = MDShallowLandslider(grid, hydrology="paper")
    for _ in range(5):
        slider.run_one_step(1000.0)
    core = grid.core_nodes
    assert np.allclose(grid.at_node["soil_water__depth"][core], 5e-3, rtol=1e-12)
    assert (grid.at_node["soil__relative_wetness"] == 0).all()
    assert slider.water_balance["outflow"] == slider.water_balance["runoff"] == 0.0
    assert balance_error(slider) <= 1e-12


def test_the_water_table_weighs_on_the_fs_as_the_closed_form():
    grid = planar(slope_deg=25.0)
    with pytest.warns(UserWarning, match="unstable with the water they start with"):
        MDShallowLandslider(grid, antecedent_recharge_mm_per_day=3.0)
    core = grid.core_nodes
    at = grid.at_node
    h_w = at["soil__relative_wetness"][core] * 1.0
    water = at["soil_water__depth"][core]
    assert h_w.max() > 0.3
    a = np.radians(25.0)
    load = 1800.0 + 1000.0 * water
    mu = np.tan(np.radians(32.0)) * (0.8 + 0.2 * np.exp(-water / 0.05))
    fs = (2000.0 + (load - 1000.0 * h_w) * 9.80665 * np.cos(a) ** 2 * mu) / (
        load * 9.80665 * np.cos(a) * np.sin(a)
    )
    assert np.allclose(at["landslide__factor_of_safety"][core], fs, rtol=1e-12)


def test_a_wetter_start_never_raises_the_factor_of_safety():
    # the antecedent steady state fills the water table first, as a step does: a recharge
    # that saturates the soil puts its table at the surface (it used to fill the unsaturated
    # store first, so a wetter start left less pore pressure and a higher FS)
    fs, tables = [], []
    for recharge in (0.15, 50.0, 200.0, 1000.0, 5000.0):
        grid = planar(slope_deg=30.0)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            MDShallowLandslider(grid, antecedent_recharge_mm_per_day=recharge)
        assert all("unstable with the water they start with" in str(w.message) for w in caught)
        core = grid.core_nodes
        fs.append(grid.at_node["landslide__factor_of_safety"][core].min())
        tables.append(grid.at_node["soil__relative_wetness"][core].min())
    assert all(b <= a for a, b in zip(fs, fs[1:], strict=False)), fs
    assert tables[-1] == pytest.approx(1.0)  # saturated: the table at the surface


def test_erosion_and_deposition_are_per_step_totals_are_cumulative():
    grid = planar(shape=(10, 6), slope_deg=38.0)
    grid.add_full("rainfall__flux", 40.0, at="node")
    slider = MDShallowLandslider(grid, update_topography=True)
    at = grid.at_node
    steps = []
    for _ in range(8):
        slider.run_one_step(1800.0)
        steps.append(at["landslide__deposition"] - at["landslide__erosion"])
    net = at["landslide__cumulative_deposition"] - at["landslide__cumulative_erosion"]
    assert np.abs(net).max() > 0.1
    assert np.allclose(np.sum(steps, axis=0), net, atol=1e-12)
    grid.at_node["rainfall__flux"][:] = 0.0
    for _ in range(3):
        slider.run_one_step(3600.0)
    assert at["landslide__erosion"].max() == 0.0 and at["landslide__deposition"].max() == 0.0
    assert np.allclose(
        at["landslide__cumulative_deposition"] - at["landslide__cumulative_erosion"],
        net,
        atol=1e-12,
    )


def _ddd_loop(update_topography):
    from landlab.components import DepthDependentDiffuser

    grid = hollow_and_flanks(
        shape=(16, 13), channel_length_m=40.0, slope_deg=34.0, soil_depth_m=1.5
    )
    grid.status_at_node[grid.status_at_node == grid.BC_NODE_IS_FIXED_VALUE] = (
        grid.BC_NODE_IS_CLOSED
    )  # a closed box: no soil may leave
    z = grid.at_node["topographic__elevation"]
    grid.add_field("bedrock__elevation", z - grid.at_node["soil__depth"], at="node")
    grid.add_zeros("soil_production__rate", at="node")  # no soil is made
    diffuser = DepthDependentDiffuser(
        grid, linear_diffusivity=0.01, soil_transport_decay_depth=0.5
    )
    rain = grid.add_zeros("rainfall__flux", at="node")
    kwargs = {} if update_topography is None else {"update_topography": update_topography}
    slider = MDShallowLandslider(grid, cohesion_pa=1500.0, **kwargs)
    core = grid.core_nodes
    depth0 = grid.at_node["soil__depth"].copy()
    volume = [grid.at_node["soil__depth"][core].sum() * 100.0]
    for _storm in range(3):
        rain[:] = 25.0
        for _ in range(6):
            slider.run_one_step(3600.0)
        rain[:] = 0.0
        slider.run_one_step(86400.0)
        for _ in range(10):
            diffuser.run_one_step(10.0)  # years
        volume.append(grid.at_node["soil__depth"][core].sum() * 100.0)
    return grid, slider, np.array(volume), depth0


def test_depth_dependent_diffuser_loop_conserves_soil():
    grid, slider, volume, depth0 = _ddd_loop(None)
    assert slider.options.update_topography  # bedrock on the grid: the surface follows
    assert grid.at_node["landslide__cumulative_erosion"].max() > 0.3
    assert slider.exported_volume == 0.0
    assert np.allclose(volume, volume[0], rtol=1e-9, atol=0.0)
    scar = grid.at_node["landslide__cumulative_erosion"] > 0.3
    # the scars stay (the diffuser only begins to fill them)
    assert grid.at_node["soil__depth"][scar].mean() < depth0[scar].mean() - 0.5
    z = grid.at_node["topographic__elevation"]
    assert np.allclose(
        z, grid.at_node["bedrock__elevation"] + grid.at_node["soil__depth"], atol=1e-9
    )


def test_depth_dependent_diffuser_loop_without_the_surface_warns_and_makes_soil():
    with pytest.warns(UserWarning, match="bedrock__elevation"):
        grid, slider, volume, depth0 = _ddd_loop(False)
    scar = grid.at_node["landslide__cumulative_erosion"] > 0.3
    assert scar.any()
    # the diffuser rebuilt the soil from the unchanged surface: the scars filled again
    assert (grid.at_node["soil__depth"][scar] > depth0[scar] - 0.15).all()


def test_a_field_that_overrides_a_keyword_is_said_once():
    grid = planar()
    grid.add_zeros("rainfall__flux", at="node")  # a dry step, said to be meant
    grid.add_zeros("soil__mode_total_cohesion", at="node")  # LandslideProbability-style
    with pytest.warns(UserWarning, match="soil__mode_total_cohesion.*cohesion_pa=20000"):
        slider = MDShallowLandslider(grid, cohesion_pa=20000.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        slider.run_one_step(60.0)  # said once
    grid = planar()
    grid.add_full("soil__mode_total_cohesion", 20000.0, at="node")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        MDShallowLandslider(grid, cohesion_pa=20000.0)  # the same value: nothing to say


def test_landlab_units_of_the_conductivity_field():
    results = []
    for use_field in (False, True):
        grid = planar()
        grid.add_full("rainfall__flux", 10.0, at="node")
        if use_field:
            grid.add_full("soil__saturated_hydraulic_conductivity", 8.64, at="node")  # m/d
        slider = MDShallowLandslider(grid, conductivity_m_per_s=1e-4)
        slider.run_one_step(7200.0)
        results.append(grid.at_node["soil_water__depth"].copy())
    assert np.allclose(results[0], results[1], rtol=1e-12)


def test_numpy_scalars_are_accepted_for_dt_and_every_keyword():
    runs = []
    for cast in (lambda v: v, np.float32, np.float64):
        grid = planar()
        grid.add_full("rainfall__flux", 20.0, at="node")
        kwargs = {
            "cohesion_pa": cast(2000.0),
            "friction_angle_deg": cast(32.0),
            "porosity": cast(0.375),
            "conductivity_m_per_s": cast(2.0**-15),
            "antecedent_recharge_mm_per_day": cast(0.5),
            "halo_cells": np.int64(1),
            "blocks_per_cell": np.int32(1),
            "update_topography": np.bool_(True),
            "release": np.str_("both"),
            "hydrology": np.str_("topmodel"),
            "md_dt_s": cast(0.0078125),
        }
        slider = MDShallowLandslider(grid, **kwargs)
        for _ in range(3):
            slider.run_one_step(np.int64(3600))
        runs.append(grid.at_node["landslide__factor_of_safety"].copy())
    assert np.array_equal(runs[0], runs[1]) and np.array_equal(runs[0], runs[2])


@pytest.mark.parametrize(
    "bad",
    [
        {"porosity": 0.0},
        {"porosity": 1.5},
        {"conductivity_m_per_s": 0.0},
        {"antecedent_recharge_mm_per_day": -1.0},
        {"hydrology": "bucket"},
        {"flow_director": "D7"},
    ],
)
def test_bad_hydrology_keywords_are_rejected(bad):
    with pytest.raises(ValueError, match=list(bad)[0]):
        MDShallowLandslider(planar(), **bad)


def test_soil_water_never_goes_negative_through_slides_and_dry_spells():
    """Round-off once left -1e-18 m of water on a scar, and seeding there crashed."""
    from landlab_mdslide.synthetic import hillslope_hollow

    grid = hillslope_hollow()
    rain = grid.add_zeros("rainfall__flux", at="node")
    slider = MDShallowLandslider(grid, update_topography=True, conductivity_m_per_s=2e-5)
    lowest = np.inf
    for hour in range(1, 97):
        rain[:] = 3.0 if (hour % 24) < 8 else 0.0  # 8 h of 3 mm/h each day
        slider.run_one_step(3600.0)
        lowest = min(lowest, slider.state.unsaturated_m.min(), slider.state.saturated_m.min())
    assert grid.at_node["landslide__failed"].any()
    assert lowest >= 0.0 and grid.at_node["soil_water__depth"].min() >= 0.0
    assert balance_error(slider) <= 1e-9 * slider.water_balance["in"]


def test_a_water_table_at_the_surface_fills_the_pore_space():
    grid = planar(shape=(8, 4), slope_deg=5.0)
    _steady(grid, 200.0)  # far more than the soil can pass on
    core = grid.core_nodes
    wet = grid.at_node["soil__relative_wetness"][core]
    assert wet.max() == 1.0
    full = wet == 1.0
    assert np.allclose(grid.at_node["soil_water__depth"][core][full], 0.4, rtol=1e-12)


def test_the_main_job_fails_hollows_first_in_separate_landslides():
    """`mdslide run`'s built-in storm: several localised landslides, the first in a hollow."""
    from scipy import ndimage

    from landlab_mdslide import jobs
    from landlab_mdslide.synthetic import hollowed_hillslope

    grid = hollowed_hillslope()
    slider, _ = jobs.run_storm(grid, progress=False, antecedent_recharge_mm_per_day=0.15)
    failed = grid.at_node["landslide__failed"]
    _, n_slides = ndimage.label(failed.reshape(grid.shape), structure=np.ones((3, 3)))
    assert n_slides >= 2 and 0 < failed.sum() < 0.25 * grid.core_nodes.size
    trig = grid.at_node["landslide__trigger_time"]
    first = int(np.nanargmin(trig))
    assert trig[first] > 0  # nothing was unstable before the storm
    width = grid.x_of_node.max()
    axes = width * np.array([1, 3, 5]) / 6  # the hollows' axes, between the noses
    assert np.abs(grid.x_of_node[first] - axes).min() <= grid.dx
    area = slider.drainage_area
    assert area[first] > np.percentile(area[grid.core_nodes], 90)


# ------------------------------------------------------------------ long steps


def failed_after_a_storm(dry_steps, dry_days=30.0, **kwargs):
    """Nodes failed after 4 h of 15 mm/h and ``dry_days`` dry in ``dry_steps`` steps."""
    from landlab_mdslide.synthetic import hillslope_hollow

    grid = hillslope_hollow(shape=(30, 20))
    rain = grid.add_zeros("rainfall__flux", at="node", clobber=True)
    slider = MDShallowLandslider(grid, **kwargs)
    rain[:] = 15.0
    for _ in range(4):
        slider.run_one_step(3600.0)
    assert not grid.at_node["landslide__failed"].any()  # the table peaks after the rain
    rain[:] = 0.0
    for _ in range(dry_steps):
        slider.run_one_step(dry_days * 86400.0 / dry_steps)
    return int(grid.at_node["landslide__failed"].sum())


def test_one_long_dry_step_sees_the_water_table_peak_that_hourly_steps_see():
    # in one step the water of the month's end held through it: 110 nodes against 172
    hourly = failed_after_a_storm(720)
    assert hourly > 100
    assert failed_after_a_storm(1) == pytest.approx(hourly, rel=0.1)
    assert failed_after_a_storm(1, hydrology_substep_s=None) < 0.8 * hourly


def test_sub_steps_double_from_the_first_and_end_with_the_step():
    options = MDShallowLandslider(planar()).options
    hours = np.array(substep_ends(options, 0.0, 5 * 86400.0)) / 3600.0
    assert hours.tolist() == [1.0, 3.0, 7.0, 15.0, 31.0, 63.0, 120.0]
    assert substep_ends(options, 10.0, 3600.0) == [3610.0]  # an hourly step is one step
    paper = MDShallowLandslider(planar(), hydrology="paper").options
    assert substep_ends(paper, 0.0, 86400.0) == [86400.0]


@pytest.mark.parametrize("value", [0.0, -1.0, float("nan")])
def test_a_bad_sub_step_is_refused(value):
    with pytest.raises(ValueError, match="hydrology_substep_s"):
        MDShallowLandslider(planar(), hydrology_substep_s=value)
