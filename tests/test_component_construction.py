"""Checks at construction: the constructor refuses what ``run_one_step`` refuses.

A grid the component would refuse at its first step is refused when it is made, with the same
message, and left as it was; a given ``md_dt_s`` beyond the bonds' stability limit is refused
there too; output fields already on the grid must have their declared dtype and start from
the component's initial values, whatever they held.
"""

import math
import warnings

import numpy as np
import pytest
from landlab import FieldError, RasterModelGrid
from slope_grids import DX, planar

from landlab_mdslide import MDShallowLandslider

E_DEFAULT, RHO_DEFAULT = 5e6, 1800.0
OUTPUTS = tuple(n for n, m in MDShallowLandslider._info.items() if m["intent"] == "out")
INPUTS = tuple(n for n, m in MDShallowLandslider._info.items() if "in" in m["intent"])


pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


def sources(shape=(7, 7), tan=0.001, slope_field=None):
    """Every core node a mapped source (released at the first step, whatever its FS)."""
    grid = RasterModelGrid(shape, xy_spacing=DX)
    grid.add_field("topographic__elevation", 500.0 - tan * grid.x_of_node, at="node")
    grid.add_ones("soil__depth", at="node")
    ids = grid.add_zeros("mass__wasting_id", at="node", dtype=int)
    ids[grid.core_nodes] = 1
    if slope_field is not None:
        grid.add_full("topographic__slope", slope_field, at="node")
    return grid


def snapshot(grid):
    return {
        at: {name: np.array(grid[at][name], copy=True) for name in grid[at]}
        for at in ("node", "link", "cell", "grid")
    }


def assert_unchanged(before, grid):
    after = snapshot(grid)
    for at in before:
        assert before[at].keys() == after[at].keys(), at
        for name in before[at]:
            assert before[at][name].dtype == after[at][name].dtype, name
            assert np.array_equal(before[at][name], after[at][name], equal_nan=True), name


def flat_limit(blocks_per_cell=1, rho_min=RHO_DEFAULT, youngs=E_DEFAULT):
    """BlockModel.stable_dt of an interior block on flat ground, by hand.

    8 bonds, 4 at ``R`` and 4 at ``sqrt(2) R``, each ``k = E R h / R_ij``, mass ``rho h A``:
    ``sum k / m = (4 + 2 sqrt(2)) E / (rho A)``.
    """
    area = DX * DX / blocks_per_cell**2
    return 2.0 / math.sqrt(2.0 * (4.0 + 2.0 * math.sqrt(2.0)) * youngs / (rho_min * area))


# --------------------------------------------------- inputs: the checks of run_one_step


BAD_FIELDS = [
    ("soil__depth", np.nan, ValueError, "soil__depth has non-finite values"),
    ("soil__depth", -0.5, ValueError, "soil__depth must be >= 0: value -0.5 at node 7"),
    ("topographic__elevation", np.nan, ValueError, "topographic__elevation has non-finite"),
    ("topographic__elevation", -9999.0, ValueError, "nodata marker -9999.0 at open node 7"),
    ("topographic__slope", np.nan, ValueError, "topographic__slope has non-finite"),
    ("topographic__slope", -1.0, ValueError, "slope below 90 degrees"),
    ("topographic__slope", np.inf, ValueError, "topographic__slope has non-finite"),
    ("rainfall__flux", -3.0, ValueError, "rainfall__flux must be >= 0: value -3.0"),
    ("rainfall__flux", np.nan, ValueError, "rainfall__flux has non-finite"),
    ("soil_water_infiltration__depth", -0.1, ValueError, "infiltration__depth must be >= 0"),
    ("soil__density", 0.0, ValueError, r"soil__density must lie in \[100, 5000\] kg/m3"),
    ("soil__internal_friction_angle", 95.0, ValueError, "must lie in \\[0, 90\\) degrees"),
    ("soil__mode_total_cohesion", -1.0, ValueError, "soil__mode_total_cohesion must be >= 0"),
    ("soil__saturated_hydraulic_conductivity", -1.0, ValueError, "conductivity must be > 0"),
    ("mass__wasting_id", -1, ValueError, "mass__wasting_id must be whole numbers >= 0"),
]


def grid_with(field):
    """The planar grid, with ``field`` added at a valid value if it is not there."""
    grid = planar()
    if field == "mass__wasting_id":
        grid.add_zeros(field, at="node", dtype=int)
    elif field not in grid.at_node:
        grid.add_full(field, {"soil__density": 1800.0}.get(field, 0.5), at="node")
    return grid


def bad_grid(field, value):
    grid = grid_with(field)
    grid.at_node[field][7] = value  # an open (core) node
    return grid


@pytest.mark.parametrize(("field", "value", "error", "match"), BAD_FIELDS)
def test_bad_input_field_is_refused_at_construction_and_changes_nothing(
    field, value, error, match
):
    """The old constructor accepted these and wrote FS = 0 (failed) everywhere."""
    grid = bad_grid(field, value)
    before = snapshot(grid)
    with pytest.raises(error, match=match):
        MDShallowLandslider(grid)
    assert_unchanged(before, grid)  # no output field added, no value written


@pytest.mark.parametrize(("field", "value", "error", "match"), BAD_FIELDS[::3])
def test_construction_raises_the_message_of_run_one_step(field, value, error, match):
    grid = grid_with(field)
    slider = MDShallowLandslider(grid)
    grid.at_node[field][7] = value
    with pytest.raises(error) as at_step:
        slider.run_one_step(600.0)
    with pytest.raises(error) as at_construction:
        MDShallowLandslider(bad_grid(field, value))
    assert str(at_construction.value) == str(at_step.value)


@pytest.mark.parametrize(
    ("field", "value", "options"),
    [
        ("soil__density", 0.0, {}),
        ("soil__internal_friction_angle", 95.0, {}),
        ("soil__saturated_hydraulic_conductivity", 0.0, {}),
        ("soil__saturated_hydraulic_conductivity", 0.0, {"antecedent_recharge_mm_per_day": 5.0}),
    ],
)
def test_a_value_no_soil_has_is_refused_where_and_when_it_is_read(field, value, options):
    """A soil's range is checked where the constructor reads the field, and at every step on
    every node; NaN, inf and negatives are refused always (BAD_FIELDS)."""
    bare = 0  # a corner node: closed, no soil
    grid = grid_with(field)
    grid.at_node["soil__depth"][bare] = 0.0
    grid.at_node[field][bare] = value
    slider = MDShallowLandslider(grid, **options)  # nothing reads it where there is no soil
    before = snapshot(grid)
    with pytest.raises(ValueError, match=f"{field} must .* at node {bare}"):
        slider.run_one_step(600.0)  # a step may bring soil there
    assert_unchanged(before, grid)
    grid = grid_with(field)
    grid.at_node[field][7] = value  # under soil
    before = snapshot(grid)
    read_at_start = field != "soil__saturated_hydraulic_conductivity" or options
    if read_at_start:  # the start's factor of safety, or its antecedent water
        with pytest.raises(ValueError, match=f"{field} must .* at node 7"):
            MDShallowLandslider(grid, **options)
        assert_unchanged(before, grid)
    else:  # no antecedent water: the conductivity is first read at a step
        slider = MDShallowLandslider(grid, **options)
        with pytest.raises(ValueError, match=f"{field} must be > 0: value 0.0 at node 7"):
            slider.run_one_step(600.0)


def test_the_conductivity_is_not_read_without_topmodel():
    grid = grid_with("soil__saturated_hydraulic_conductivity")
    grid.at_node["soil__saturated_hydraulic_conductivity"][7] = 0.0
    slider = MDShallowLandslider(grid, hydrology="paper")
    slider.run_one_step(600.0)
    grid.at_node["soil__saturated_hydraulic_conductivity"][7] = -1.0  # negative: refused always
    with pytest.raises(ValueError, match="conductivity must be > 0: value -1.0 at node 7"):
        slider.run_one_step(600.0)


@pytest.mark.parametrize(
    ("where", "value", "error", "match"),
    [
        ("link", 1.0, FieldError, "rainfall__flux must be at node or at grid, found at link"),
        ("grid", -1.0, ValueError, "rainfall__flux at grid must be one finite value >= 0"),
        ("grid", np.nan, ValueError, "rainfall__flux at grid must be one finite value >= 0"),
    ],
)
def test_bad_rain_location_or_value_is_refused_at_construction(where, value, error, match):
    grid = planar()
    grid.at_node.pop("rainfall__flux")
    if where == "grid":
        grid.at_grid["rainfall__flux"] = value
    else:
        grid.add_full("rainfall__flux", value, at=where)
    before = snapshot(grid)
    with pytest.raises(error, match=match):
        MDShallowLandslider(grid)
    assert_unchanged(before, grid)


# --------------------------------------------------------------- md_dt_s: the bonds' limit


@pytest.mark.parametrize(("blocks_per_cell", "rho_min"), [(1, None), (2, 1500.0)])
def test_md_dt_s_beyond_the_bonds_limit_is_refused_at_construction(blocks_per_cell, rho_min):
    """The old constructor accepted it; the block model blew up at the first seeding."""
    grid = sources()
    if rho_min is not None:
        density = grid.add_full("soil__density", 1800.0, at="node")
        density[grid.core_nodes[3]] = rho_min
    limit = flat_limit(blocks_per_cell, rho_min or RHO_DEFAULT)
    before = snapshot(grid)
    with pytest.raises(ValueError, match=r"md_dt_s = .* is beyond the stability limit"):
        MDShallowLandslider(
            grid, release="sources", blocks_per_cell=blocks_per_cell, md_dt_s=1.001 * limit
        )
    assert_unchanged(before, grid)
    # just below it, the patch on (nearly) flat ground seeds and steps: the bound is tight
    slider = MDShallowLandslider(
        grid, release="sources", blocks_per_cell=blocks_per_cell, md_dt_s=0.999 * limit
    )
    slider.run_one_step(1.0)
    (patch,) = slider.state.patches
    assert limit <= patch.model.stable_dt() < 1.0001 * limit


@pytest.mark.parametrize("slope_deg", [20.0, 45.0, 70.0])
@pytest.mark.parametrize("azimuth_deg", [0.0, 30.0])
def test_a_step_below_the_limit_seeds_on_any_slope_of_square_cells(slope_deg, azimuth_deg):
    """No uniform slope is stiffer than flat ground: the constructor's bound is the binding one."""
    grid = RasterModelGrid((9, 9), xy_spacing=DX)
    tan, az = math.tan(math.radians(slope_deg)), math.radians(azimuth_deg)
    grid.add_field(
        "topographic__elevation",
        2000.0 - tan * (math.cos(az) * grid.x_of_node + math.sin(az) * grid.y_of_node),
        at="node",
    )
    grid.add_ones("soil__depth", at="node")
    ids = grid.add_zeros("mass__wasting_id", at="node", dtype=int)
    ids[grid.core_nodes] = 1
    slider = MDShallowLandslider(grid, release="sources", md_dt_s=0.999 * flat_limit())
    slider.run_one_step(0.5)
    assert all(p.model.stable_dt() >= flat_limit() for p in slider.state.patches)


def test_seeding_beyond_the_limit_raises_before_the_grid_changes():
    """A geometry stiffer than flat ground, past the constructor, stops the step unwritten.

    A ``topographic__slope`` field of 0 on a surface of gradient 3 makes flat-ground blocks
    on a steep patch plane: more neighbours within the bond range than on flat ground.
    """
    grid = sources((13, 13), tan=3.0, slope_field=0.0)
    slider = MDShallowLandslider(grid, release="sources", md_dt_s=0.97 * flat_limit())
    before = snapshot(grid)
    with pytest.raises(ValueError, match="beyond the stability limit"):
        slider.run_one_step(1.0)
    assert_unchanged(before, grid)


# ------------------------------------------------------------------------- output fields


@pytest.mark.parametrize(
    ("name", "dtype"),
    [
        ("landslide__trigger_time", np.int64),
        ("landslide__factor_of_safety", np.int64),
        ("landslide__displacement", np.float32),
        ("landslide__failed", np.float64),
        ("landslide__unstable_mask", np.int8),
        ("soil_water__depth", np.int64),
    ],
)
def test_output_field_of_another_dtype_is_refused_at_construction(name, dtype):
    grid = planar()
    grid.add_zeros(name, at="node", dtype=dtype)
    before = snapshot(grid)
    declared = np.dtype(MDShallowLandslider._info[name]["dtype"])
    with pytest.raises(FieldError, match=rf"{name} .*declared {declared}.*as {np.dtype(dtype)}"):
        MDShallowLandslider(grid)
    assert_unchanged(before, grid)


def test_output_field_replaced_between_steps_with_another_dtype_is_refused():
    """A float ``landslide__failed`` gave ``TypeError: bitwise_or`` mid-step."""
    grid = sources((6, 6), tan=0.6)
    slider = MDShallowLandslider(grid, release="sources")
    grid.at_node["landslide__failed"] = np.zeros(grid.number_of_nodes)
    before = snapshot(grid)
    with pytest.raises(FieldError, match="landslide__failed .*declared bool"):
        slider.run_one_step(60.0)
    assert_unchanged(before, grid)


def stale(grid):
    """Fill every output field with values of some earlier run, of the declared dtypes."""
    n = grid.number_of_nodes
    grid.add_zeros("landslide__trigger_time", at="node")  # "all triggered at t = 0"
    grid.add_full("landslide__displacement", np.nan, at="node")
    grid.add_ones("landslide__failed", at="node", dtype=bool)
    grid.add_ones("landslide__unstable_mask", at="node", dtype=bool)
    grid.add_full("landslide__factor_of_safety", -1.0, at="node")
    for name in OUTPUTS:
        if name not in grid.at_node:
            grid.add_field(name, np.linspace(0.5, 3.0, n), at="node")
    return grid


def test_stale_outputs_are_reset_at_construction_and_inputs_untouched():
    fresh = planar(depth=1.2)
    MDShallowLandslider(fresh, antecedent_recharge_mm_per_day=20.0)
    grid = stale(planar(depth=1.2))
    inputs = {n: grid.at_node[n] for n in INPUTS if n in grid.at_node}
    values = {n: a.copy() for n, a in inputs.items()}
    outputs = {n: grid.at_node[n] for n in OUTPUTS}
    MDShallowLandslider(grid, antecedent_recharge_mm_per_day=20.0)
    assert np.isnan(grid.at_node["landslide__trigger_time"]).all()  # never, not t = 0
    for name in OUTPUTS:
        assert grid.at_node[name] is outputs[name], name  # reset in place
        assert np.array_equal(grid.at_node[name], fresh.at_node[name], equal_nan=True), name
    for name, array in inputs.items():
        assert grid.at_node[name] is array and np.array_equal(array, values[name]), name


def test_stale_outputs_do_not_leak_into_a_run():
    """A zero trigger time read as "triggered at 0"; a NaN displacement never failed."""
    runs = []
    for make in (lambda g: g, stale):
        grid = make(sources((6, 7), tan=0.6))
        slider = MDShallowLandslider(grid, release="sources")
        slider.run_one_step(120.0)
        runs.append(grid)
    fresh, reused = runs
    assert fresh.at_node["landslide__failed"].any()
    trig = fresh.at_node["landslide__trigger_time"]
    assert np.isfinite(trig).any() and np.nanmin(trig) > 0.0
    for name in fresh.at_node:
        assert np.array_equal(fresh.at_node[name], reused.at_node[name], equal_nan=True), name


@pytest.mark.parametrize(
    ("name", "units", "at"),
    [
        ("rainfall__flux", "m/s", "node"),
        ("rainfall__flux", "m/s", "grid"),
        ("soil__saturated_hydraulic_conductivity", "m/s", "node"),
        ("soil__density", "g/cm3", "node"),
        ("soil__depth", "cm", "node"),
    ],
)
def test_an_input_field_in_other_units_is_refused_and_the_grid_left_alone(name, units, at):
    # the component reads each field in its declared units: m/s read as mm/hr would be off
    # by 3.6e6; the refusal names the field, its units and the declared ones
    grid = planar(slope_deg=10.0)
    values = {"soil__density": 1800.0, "soil__saturated_hydraulic_conductivity": 1.0}
    if name in grid.at_node:
        grid.at_node.pop(name)
    size = 1 if at == "grid" else grid.number_of_nodes
    grid.add_field(name, np.full(size, values.get(name, 1.0)), at=at, units=units)
    before = snapshot(grid)
    declared = MDShallowLandslider._info[name]["units"]
    with pytest.raises(ValueError, match=rf"{name} at {at} has units '{units}'.*'{declared}'"):
        MDShallowLandslider(grid)
    assert_unchanged(before, grid)


@pytest.mark.parametrize(
    ("name", "units"),
    [("rainfall__flux", "mm/h"), ("rainfall__flux", "?"), ("topographic__slope", "m/m"),
     ("soil__mode_total_cohesion", "Pa"), ("rainfall__flux", "[depth unit]/[time unit]")],
)  # fmt: skip
def test_input_fields_in_the_declared_units_or_unsaid_are_taken(name, units):
    grid = planar(slope_deg=10.0)
    if name in grid.at_node:
        grid.at_node.pop(name)
    grid.add_zeros(name, at="node", units=units)
    MDShallowLandslider(grid)


@pytest.mark.parametrize("where", ["field", "keyword"])
def test_a_soil_density_in_g_per_cm3_is_refused(where):
    grid = planar(slope_deg=10.0)
    kwargs = {}
    if where == "field":
        grid.add_full("soil__density", 1.8, at="node")
    else:
        kwargs["soil_density"] = 1.8
    before = snapshot(grid)
    with pytest.raises(ValueError, match=r"soil_?_?density.*\[100, 5000\] kg/m3.*1.8"):
        MDShallowLandslider(grid, **kwargs)
    assert_unchanged(before, grid)


@pytest.mark.parametrize(
    "name, keyword, value, said",
    [
        ("soil__internal_friction_angle", "friction_angle_deg", 0.6, "0.6 radians would be 34.38"),
        ("soil__mode_total_cohesion", "cohesion_pa", 5.0, "5 kPa would be 5000 Pa"),
    ],
)
@pytest.mark.parametrize("where", ["field", "keyword"])
def test_a_friction_angle_in_radians_or_a_cohesion_in_kpa_is_warned_of(
    where, name, keyword, value, said
):
    grid = planar(slope_deg=10.0)
    kwargs = {}
    if where == "field":
        grid.add_full(name, value, at="node")
    else:
        kwargs[keyword] = value
    with pytest.warns(UserWarning, match=f"looks like .*{said}"):
        MDShallowLandslider(grid, **kwargs)


@pytest.mark.parametrize(
    "kwargs", [{"cohesion_pa": 0.0}, {"friction_angle_deg": 0.0, "cohesion_pa": 1e6}, {}]
)
def test_no_unit_warning_for_zero_or_plausible_values(kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        MDShallowLandslider(planar(slope_deg=10.0), **kwargs)


def test_non_square_cells_are_warned_of():
    grid = RasterModelGrid((6, 6), xy_spacing=(10.0, 5.0))
    grid.add_field("topographic__elevation", 0.1 * grid.x_of_node, at="node")
    grid.add_full("soil__depth", 1.0, at="node")
    with pytest.warns(UserWarning, match="cells of 10 x 5 m: the component assumes square"):
        MDShallowLandslider(grid)


def test_a_field_replacing_a_keyword_is_quoted_in_its_own_units():
    grid = planar(slope_deg=10.0)
    grid.add_full("soil__saturated_hydraulic_conductivity", 1e-5, at="node")
    with pytest.warns(UserWarning, match=r"1e-05 m/day at node \d+, 1\.15741e-10 in the keyword"):
        MDShallowLandslider(grid)


def test_a_run_with_no_water_field_warns_once_and_names_a_look_alike():
    grid = planar(slope_deg=10.0)
    grid.add_field("rainfall_flux", grid.at_node.pop("rainfall__flux"), at="node")  # misspelt
    slider = MDShallowLandslider(grid)
    with pytest.warns(UserWarning, match=r"the grid has rainfall_flux: misspelt\?\): no water"):
        slider.run_one_step(60.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        slider.run_one_step(60.0)  # once
        sources_only = sources()
        MDShallowLandslider(sources_only, release="sources").run_one_step(10.0)


def test_a_slope_field_in_radians_is_warned_of():
    """Landlab's calc_slope_at_node returns angles; read as tangents, a storm that fails
    hundreds of nodes on this hillslope failed none, in silence."""
    from landlab_mdslide.synthetic import hillslope_hollow

    grid = hillslope_hollow()
    z = grid.at_node["topographic__elevation"]
    grid.add_field("topographic__slope", grid.calc_slope_at_node(z), at="node")
    with pytest.warns(UserWarning, match="topographic__slope looks like angles in radians"):
        MDShallowLandslider(grid)
    grid.at_node["topographic__slope"][:] = np.tan(grid.at_node["topographic__slope"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # tangents: no word
        MDShallowLandslider(grid)


def test_a_slope_field_in_radians_added_later_is_warned_of_at_the_step():
    from landlab_mdslide.synthetic import hillslope_hollow

    grid = hillslope_hollow()
    grid.add_zeros("rainfall__flux", at="node")
    slider = MDShallowLandslider(grid)
    z = grid.at_node["topographic__elevation"]
    grid.add_field("topographic__slope", grid.calc_slope_at_node(z), at="node")
    with pytest.warns(UserWarning, match="looks like angles in radians"):
        slider.run_one_step(60.0)
