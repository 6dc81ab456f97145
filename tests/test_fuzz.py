"""A property-based fuzz harness of ``MDShallowLandslider``.

Hypothesis draws small raster grids (3..8 rows and columns, dx 5..30 m), their fields
(planes or random slopes, nodata holes on closed or open nodes, closed edges; soil of none,
thin films or 0.2-2 m; rain 0..50 mm/h at node or at grid), a few options of the component
and 1-3 steps of 60..3600 s, with "other components" changing the fields between steps
(soil scaled by [0, 1.5], noise on the core elevation, rain set to 0). It checks that:

* only ``ValueError`` or ``FieldError`` are raised, and a call that raises leaves the grid's
  fields as they were;
* accepted runs leave no NaN in the fields (``landslide__trigger_time`` excepted: NaN is
  "never") and no negative ``soil__depth``;
* ``sum(soil__depth) dx dy + exported_volume - external_soil_volume`` is the start's soil
  volume to 1e-9 relative (``ledger.py``);
* the same inputs give the same bits.

Settings (printed in every pytest run's header, ``tests/conftest.py``):
``max_examples=MAX_EXAMPLES``, ``deadline=None``, ``derandomize=True``, ``database=None``; the
noise between the steps is drawn by ``numpy.random.default_rng`` from a seed hypothesis draws
(so it is fixed by the derandomized examples too).
"""

import copy
import warnings

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from landlab import FieldError, RasterModelGrid

from landlab_mdslide import MDShallowLandslider

MAX_EXAMPLES = 30
RTOL = 1e-9
NODATA = -9999.0

SETTINGS = settings(
    max_examples=MAX_EXAMPLES,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


# ------------------------------------------------------------------ the strategies


@st.composite
def scenarios(draw):
    rows = draw(st.integers(3, 8))
    cols = draw(st.integers(3, 8))
    n = rows * cols
    sc = {
        "shape": (rows, cols),
        "dx": draw(st.floats(5.0, 30.0)),
        "terrain": draw(st.sampled_from(["plane", "random"])),
        # half the slopes steep (35-50 degrees), so that slides start, move and export
        "tan": draw(st.floats(0.0, 1.2) | st.floats(0.7, 1.2)),
        "azimuth": draw(st.floats(0.0, 2 * np.pi)),
        "closed_edges": draw(st.lists(st.booleans(), min_size=4, max_size=4)),
        "holes": draw(st.lists(st.integers(0, n - 1), max_size=3, unique=True)),
        # True: the holes are closed (set_nodata_nodes_to_closed); False: left open (refused)
        "close_holes": draw(st.booleans()),
        "soil": draw(st.sampled_from(["zeros", "film", "normal", "mixed"])),
        "rain": draw(st.floats(0.0, 50.0)),
        "rain_at": draw(st.sampled_from(["node", "grid", "none"])),
        "kwargs": {
            "blocks_per_cell": draw(st.integers(1, 2)),
            "hydrology": draw(st.sampled_from(["topmodel", "paper"])),
            "seed_fs": draw(st.floats(0.8, 1.3)),
            "cohesion_pa": draw(st.just(0.0) | st.floats(0.0, 5000.0)),
            "friction_angle_deg": draw(st.floats(20.0, 40.0)),
        },
        "dts": draw(st.lists(st.floats(60.0, 3600.0), min_size=1, max_size=3)),
        "mutations": draw(
            st.lists(
                st.tuples(
                    # "bad_soil" / "bad_rain" put a value the next step must refuse
                    st.sampled_from(["none", "scale", "noise", "dry", "bad_soil", "bad_rain"]),
                    st.floats(0.0, 1.5),
                ),
                min_size=3,
                max_size=3,
            )
        ),
        "seed": draw(st.integers(0, 2**32 - 1)),
    }
    return sc


def build(sc):
    """The grid of a scenario, from its values only (so it can be built twice)."""
    rng = np.random.default_rng(sc["seed"])
    grid = RasterModelGrid(sc["shape"], xy_spacing=sc["dx"])
    x, y = grid.x_of_node, grid.y_of_node
    if sc["terrain"] == "plane":
        a = sc["azimuth"]
        z = 500.0 - sc["tan"] * (np.cos(a) * x + np.sin(a) * y)
    else:
        z = 500.0 - sc["tan"] * x + rng.uniform(0.0, sc["tan"] * sc["dx"], grid.number_of_nodes)
    z = np.asarray(z, dtype=float)
    n = grid.number_of_nodes
    h = {
        "zeros": np.zeros(n),
        "film": np.full(n, 1e-4),
        "normal": rng.uniform(0.2, 2.0, n),
        "mixed": rng.choice([0.0, 1e-4, 0.5, 1.5], n),
    }[sc["soil"]]
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("soil__depth", h.astype(float), at="node")
    right, top, left, bottom = sc["closed_edges"]
    grid.set_closed_boundaries_at_grid_edges(right, top, left, bottom)
    z = grid.at_node["topographic__elevation"]
    for k in sc["holes"]:
        z[k] = NODATA
    if sc["holes"] and sc["close_holes"]:
        grid.set_nodata_nodes_to_closed(z, NODATA)
    if sc["rain_at"] == "node":
        grid.add_full("rainfall__flux", sc["rain"], at="node")
    elif sc["rain_at"] == "grid":
        grid.at_grid["rainfall__flux"] = sc["rain"]
    return grid


# ------------------------------------------------------------------ the checks


def snapshot(grid):
    # (landlab's field groups yield nothing from ``items()``: go through the keys)
    fields = {("node", k): copy.deepcopy(grid.at_node[k]) for k in grid.at_node.keys()}
    fields.update({("grid", k): copy.deepcopy(grid.at_grid[k]) for k in grid.at_grid.keys()})
    return fields, grid.status_at_node.copy()


def same(a, b):
    """Bit for bit, NaN equal to NaN."""
    fa, sa = a
    fb, sb = b
    if fa.keys() != fb.keys() or not np.array_equal(sa, sb):
        return False
    for key in fa:
        x, y = np.atleast_1d(fa[key]), np.atleast_1d(fb[key])
        if x.dtype != y.dtype or x.shape != y.shape:
            return False
        if x.dtype.kind == "f":
            if not np.array_equal(x.view(np.uint8), y.view(np.uint8)):
                return False
        elif not np.array_equal(x, y):
            return False
    return True


def check_accepted(grid, slider, start_volume):
    for name in grid.at_node.keys():
        values = np.asarray(grid.at_node[name])
        if name == "landslide__trigger_time" or values.dtype.kind != "f":
            continue
        assert not np.isnan(values).any(), name
    depth = grid.at_node["soil__depth"]
    assert (depth >= 0.0).all(), depth.min()
    volume = float(depth.sum() * grid.dx * grid.dy)
    exported, external = slider.exported_volume, slider.external_soil_volume
    assert np.isfinite(exported) and np.isfinite(external)
    scale = max(start_volume, volume, abs(exported), abs(external))
    assert abs(volume + exported - external - start_volume) <= RTOL * scale + 1e-12, (
        volume,
        exported,
        external,
        start_volume,
    )


def mutate(grid, kind, factor, rng):
    """What "other components" do between two steps."""
    if kind == "scale":
        grid.at_node["soil__depth"][:] *= factor
    elif kind == "noise":
        core = grid.core_nodes
        grid.at_node["topographic__elevation"][core] += rng.normal(0.0, 0.05, core.size)
    elif kind == "dry":
        if "rainfall__flux" in grid.at_node:
            grid.at_node["rainfall__flux"][:] = 0.0
        if "rainfall__flux" in grid.at_grid:
            grid.at_grid["rainfall__flux"] = 0.0
    elif kind == "bad_soil":  # negative or NaN soil at one node
        k = rng.integers(grid.number_of_nodes)
        grid.at_node["soil__depth"][k] = -0.1 if factor < 0.75 else np.nan
    elif kind == "bad_rain":  # NaN or negative rain, where the rain is
        value = np.nan if factor < 0.75 else -1.0
        if "rainfall__flux" in grid.at_node:
            grid.at_node["rainfall__flux"][rng.integers(grid.number_of_nodes)] = value
        else:
            grid.at_grid["rainfall__flux"] = value


def guarded(grid, call):
    """Run ``call``; on ValueError/FieldError check the fields are unchanged, return it."""
    before = snapshot(grid)
    try:
        call()
    except (ValueError, FieldError) as error:
        assert same(before, snapshot(grid)), f"{type(error).__name__} changed the fields"
        return error
    return None


def run(sc):
    """One run of a scenario: the final fields and what was refused (type and message)."""
    rng = np.random.default_rng(sc["seed"] + 1)
    grid = build(sc)
    box = {}

    def make():
        box["slider"] = MDShallowLandslider(grid, **sc["kwargs"])

    error = guarded(grid, make)
    if error is not None:
        return snapshot(grid), repr(error), None
    slider = box["slider"]
    start_volume = float(grid.at_node["soil__depth"].sum() * grid.dx * grid.dy)
    check_accepted(grid, slider, start_volume)
    for dt, (kind, factor) in zip(sc["dts"], sc["mutations"], strict=False):
        error = guarded(grid, lambda dt=dt: slider.run_one_step(dt))
        if error is not None:
            return snapshot(grid), repr(error), slider
        check_accepted(grid, slider, start_volume)
        mutate(grid, kind, factor, rng)
        if kind not in ("bad_soil", "bad_rain"):
            check_accepted(grid, slider, start_volume)  # a change not yet taken in is booked
    return snapshot(grid), None, slider


# ------------------------------------------------------------------ the harness


@SETTINGS
@given(scenarios())
def test_fuzz_component(sc):
    """Fuzz harness: max_examples=30, deadline=None, derandomize=True, database=None.

    The noise between steps comes from ``numpy.random.default_rng(seed)`` with a seed drawn
    by hypothesis (derandomized: the same on every run).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        first, refused, slider = run(sc)
        second, refused_again, slider_again = run(sc)
    assert ("node", "soil__depth") in first[0]  # the snapshots hold the fields
    assert refused == refused_again
    assert same(first, second), "the same inputs gave different fields"
    if slider is not None:  # (NaN while a refused NaN is still in soil__depth)
        for name in ("exported_volume", "external_soil_volume"):
            a, b = getattr(slider, name), getattr(slider_again, name)
            assert np.array_equal([a], [b], equal_nan=True), name
    bad = [kind.startswith("bad") for kind, _ in sc["mutations"][: len(sc["dts"]) - 1]]
    if refused is None and any(bad):
        raise AssertionError("a bad value put between two steps was not refused")
    if sc["holes"] and not sc["close_holes"]:
        # nodata on open nodes is refused, unless the holes all fell on closed edges
        grid = build(sc)
        if (grid.status_at_node[sc["holes"]] != grid.BC_NODE_IS_CLOSED).any():
            assert refused is not None and "nodata" in refused
