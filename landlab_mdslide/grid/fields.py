"""Field checks: what the component refuses before it changes anything.

Plain functions of the grid, the options and the component's ``_info``: input fields of a
wrong dtype, non-finite or out-of-range values, nodata markers on open nodes, rain at a
location other than node or grid, a cumulative infiltration that fell, read-only fields the
component writes, and output fields of another dtype or shape than declared. Each raises
``ValueError`` or :class:`~landlab.FieldError` naming the field and the bad value.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from landlab import FieldError

from ..md._callers import caller_stacklevel
from .options import SOIL_DENSITY_RANGE

NAME = "MDShallowLandslider"
INOUT_FLOATS = ("topographic__elevation", "soil__depth")
IN_FLOATS = (
    "topographic__slope",
    "rainfall__flux",
    "soil_water_infiltration__depth",
    "soil__density",
    "soil__internal_friction_angle",
    "soil__mode_total_cohesion",
    "soil__saturated_hydraulic_conductivity",
)
MM_PER_HR = 1e-3 / 3600.0  # m/s
M_PER_DAY = 1.0 / 86400.0  # m/s
#: Grid fields that, where present, replace a keyword of the same quantity:
#: field -> (keyword, factor from the field's units to the keyword's).
FIELD_FOR_KEYWORD = {
    "soil__density": ("soil_density", 1.0),
    "soil__internal_friction_angle": ("friction_angle_deg", 1.0),
    "soil__mode_total_cohesion": ("cohesion_pa", 1.0),
    "soil__saturated_hydraulic_conductivity": ("conductivity_m_per_s", M_PER_DAY),
}
#: Other spellings of the declared units of the input fields (compared in lower case,
#: without spaces); units Landlab leaves unsaid ("?"), or generic ones ("[depth unit]/[time
#: unit]"), are taken as the declared ones.
UNIT_SPELLINGS = {
    "m": ("m", "meter", "meters", "metre", "metres"),
    "tan theta": ("tantheta", "-", "m/m", "1"),
    "mm/hr": ("mm/hr", "mm/h", "mm/hour", "mmh-1", "mmhr-1", "mm.h-1"),
    "kg/m3": ("kg/m3", "kg/m^3", "kg/m**3", "kgm-3", "kg.m-3"),
    "degrees": ("degrees", "degree", "deg", "°"),
    "Pa or kg/m-s2": ("paorkg/m-s2", "pa", "kg/m-s2", "kg/m/s2", "kg/m/s^2", "n/m2", "n/m^2"),
    "m/day": ("m/day", "m/d", "md-1", "m/day-1", "m.d-1"),
    "-": ("-", "1", "none"),
}
UNSAID_UNITS = ("?", "", "unknown")
#: The values each input field may take: field -> (the test, the rule as said, whether a
#: step reads the field with these options, whether the constructor does). NaN and inf are
#: refused before these, at construction and at every step, and so is a negative value of
#: any field. A value that breaks a rule otherwise (a zero density or conductivity: no soil
#: has it, but Landlab's component check builds every component on all-zero inputs) is
#: refused at a step that reads the field, on every node (a slide may bring soil onto any
#: of them), and at construction only where the constructor reads it: on the nodes that
#: hold soil, for the factor of safety it writes (the density, the friction angle) and the
#: antecedent water (the conductivity, under ``hydrology="topmodel"`` with a recharge).
VALUE_RULES = {
    "soil__depth": (lambda v: v >= 0, "must be >= 0", None, None),
    "topographic__slope": (
        lambda v: v >= 0,
        "must be a tangent >= 0 (slope below 90 degrees)",
        None,
        None,
    ),
    "rainfall__flux": (lambda v: v >= 0, "must be >= 0", None, None),
    "soil_water_infiltration__depth": (lambda v: v >= 0, "must be >= 0", None, None),
    "soil__density": (
        lambda v: (v >= SOIL_DENSITY_RANGE[0]) & (v <= SOIL_DENSITY_RANGE[1]),
        "must lie in [{:g}, {:g}] kg/m3 (a soil's bulk density; g/cm3 times 1000)".format(
            *SOIL_DENSITY_RANGE
        ),
        None,
        None,
    ),
    "soil__internal_friction_angle": (
        lambda v: (v >= 0) & (v < 90),
        "must lie in [0, 90) degrees",
        None,
        None,
    ),
    "soil__mode_total_cohesion": (lambda v: v >= 0, "must be >= 0", None, None),
    "soil__saturated_hydraulic_conductivity": (
        lambda v: v > 0,
        "must be > 0",
        lambda o: o.hydrology == "topmodel",
        lambda o: o.hydrology == "topmodel" and o.antecedent_recharge_mm_per_day > 0,
    ),
}
#: Elevations that are nodata markers of common DEM formats, not ground.
NODATA_MARKERS = (-9999.0, -32768.0, -32767.0, -3.4028234663852886e38)
#: Values the output fields start from at construction, whatever they held before (stale
#: values of an earlier run or of another component): trigger time NaN (never), every other
#: output 0 / False. The factor of safety and the soil water are then computed.
OUTPUT_START = {"landslide__trigger_time": np.nan}


def field_or_none(grid, name):
    """Return the node field ``name``, or None where the grid does not have it."""
    return grid.at_node[name] if name in grid.at_node else None


def output_names(info):
    """Return the names of the output fields of ``info`` (a component's ``_info``)."""
    return tuple(name for name, meta in info.items() if meta["intent"] == "out")


def read_only_message(name):
    """Say that the field ``name`` the component writes is read-only, and the remedy."""
    return (
        f"{name} is read-only (flags.writeable is False) and {NAME} writes it: make it "
        f"writeable (grid.at_node[{name!r}].flags.writeable = True) or replace it with a "
        "writeable copy"
    )


def check_inputs(grid, options, info, infiltration_last, warned, step=False):
    """Refuse fields the component cannot use, before it changes anything.

    The constructor and ``run_one_step`` (``step=True``) both call it: input fields of a
    wrong dtype, with non-finite or out-of-range values, nodata markers on open nodes, rain
    at another location than node or grid, a cumulative infiltration that fell (from
    ``infiltration_last``); fields the component writes that are read-only; and output
    fields already on the grid with another dtype or shape than they are declared with, or,
    at a step, missing (:func:`check_output_fields`). Raises :class:`ValueError` or
    :class:`~landlab.FieldError` naming the field and the bad value.

    NaN, inf and negative values are refused always; a value outside a soil's range (a
    density of 0) at a step that reads the field, and at construction only on the nodes
    where the constructor reads it (:data:`VALUE_RULES`): the component builds on all-zero
    inputs, as Landlab's component check asks.
    """
    check_output_fields(grid, info, required=step)
    _check_numbers(grid, options)
    _check_nodata(grid)
    soil = np.asarray(grid.at_node["soil__depth"]) > 0
    for name, (ok, rule, read_at_step, read_at_start) in VALUE_RULES.items():
        values = field_or_none(grid, name)
        if values is None:
            continue
        read = read_at_step if step else read_at_start
        read_at = (True if step else soil) if read is None or read(options) else False
        bad = ~ok(values) & ((values < 0) | read_at)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise ValueError(f"{name} {rule}: value {values[k].item()!r} at node {k}")
    check_units(grid, info)
    check_mass_wasting_id(grid)
    rain_m_per_s(grid, warned)  # where the rain is, and that it is good
    _check_infiltration(grid, infiltration_last)


def _check_numbers(grid, options):
    """Refuse read-only written fields, and input fields of a wrong dtype or not finite."""
    for name in INOUT_FLOATS:
        values = field_or_none(grid, name)
        writes = name == "soil__depth" or options.update_topography
        if values is not None and writes and not values.flags.writeable:
            raise FieldError(read_only_message(name))
    open_nodes = grid.status_at_node != grid.BC_NODE_IS_CLOSED
    for name in INOUT_FLOATS + IN_FLOATS:
        values = field_or_none(grid, name)
        if values is None:
            continue
        if name in INOUT_FLOATS and values.dtype != np.float64:
            raise FieldError(
                f"{name} must be float64 (the component writes it), got "
                f"{values.dtype}: add it with dtype=float"
            )
        if values.dtype == bool or not np.issubdtype(values.dtype, np.number):
            raise FieldError(f"{name} must hold numbers, got {values.dtype}")
        # closed nodes (nodata) may hold anything in the elevation: it is never read
        bad = ~np.isfinite(values) & (open_nodes if name == "topographic__elevation" else True)
        if bad.any():
            raise ValueError(
                f"{name} has non-finite values, e.g. "
                f"{values[bad][0].item()!r} at node "
                f"{int(np.flatnonzero(bad)[0])}"
            )


def _check_nodata(grid):
    """Refuse open nodes whose elevation is a nodata marker."""
    open_nodes = grid.status_at_node != grid.BC_NODE_IS_CLOSED
    z = grid.at_node["topographic__elevation"]
    nodata = open_nodes & (np.isin(z, NODATA_MARKERS) | (z < -1e30))
    if nodata.any():
        k = int(np.flatnonzero(nodata)[0])
        raise ValueError(
            f"topographic__elevation holds the nodata marker {z[k].item()!r} at open "
            f"node {k} "
            f"({int(nodata.sum())} nodes): close them first, e.g. "
            f"grid.set_nodata_nodes_to_closed(z, {z[k].item()!r})"
        )


def _check_infiltration(grid, infiltration_last):
    """Refuse a cumulative infiltration below the one of the last step."""
    infiltration = field_or_none(grid, "soil_water_infiltration__depth")
    if infiltration is not None and infiltration_last is not None:
        fell = infiltration < infiltration_last
        if fell.any():
            k = int(np.flatnonzero(fell)[0])
            raise ValueError(
                "soil_water_infiltration__depth is cumulative and must not decrease: "
                f"{infiltration[k].item()!r} at node {k} after "
                f"{infiltration_last[k].item()!r} "
                "at the last step"
            )


def check_units(grid, info):
    """Refuse an input field whose units attribute names other units than its declared ones.

    The component reads each field in its declared units (``rainfall__flux`` in mm/hr,
    ``soil__saturated_hydraulic_conductivity`` in m/day, ...): a field added with
    ``units="m/s"`` would be read wrong by orders of magnitude. Fields whose units are
    left unsaid pass.
    """
    for name, meta in info.items():
        if "in" not in meta["intent"]:
            continue
        for at in ("node", "grid"):
            if name not in grid[at]:
                continue
            units = str(grid.field_units(name, at=at))
            said = units.strip().lower().replace(" ", "")
            if said in UNSAID_UNITS or "[" in said:
                continue
            declared = meta["units"]
            if said not in UNIT_SPELLINGS.get(declared, (declared.lower(),)):
                raise ValueError(
                    f"{name} at {at} has units {units!r}, but the component reads it in "
                    f"{declared!r}: convert its values, or add it without units"
                )


def check_output_fields(grid, info, required=False):
    """Refuse output fields on the grid that the component cannot write as declared.

    An output field must have the dtype of ``info`` (float64 for the float fields, bool for
    the masks), one value per node, and be writeable: an int factor of safety would
    truncate, an int trigger time could not hold NaN (never), a float ``landslide__failed``
    could not be or-ed into. With ``required`` (at a step: the constructor made them all)
    every output must be on the grid.
    """
    n = grid.number_of_nodes
    for name in output_names(info):
        values = field_or_none(grid, name)
        declared = np.dtype(info[name]["dtype"])
        if values is None:
            if required:
                raise FieldError(
                    f"{name} is an output of {NAME} and is not on the grid (removed "
                    f"since the component was made?): add it back, e.g. "
                    f"grid.add_zeros({name!r}, at='node', dtype={declared.name})"
                )
            continue
        if values.dtype != declared:
            raise FieldError(
                f"{name} is an output of {NAME}, declared {declared}, and the grid "
                f"holds it as {values.dtype}: remove it (grid.at_node.pop({name!r})) or "
                f"add it with dtype={declared.name}"
            )
        if values.shape != (n,):
            raise FieldError(
                f"{name} is an output of {NAME} and must hold one value per node "
                f"(shape ({n},)), got shape {values.shape}"
            )
        if not values.flags.writeable:
            raise FieldError(read_only_message(name))


def start_output_fields(grid, info):
    """Reset the output fields (made by ``initialize_output_fields``) to the start values.

    Stale values (an earlier run, another component) would otherwise leak in: a zero
    ``landslide__trigger_time`` reads as "triggered at t = 0", a NaN displacement never
    counts as failed. Start values: ``landslide__trigger_time`` NaN (never), every other
    output 0 (False for the masks); the factor of safety and the soil water are written
    next. Input fields are not touched.
    """
    for name in output_names(info):
        grid.at_node[name].fill(OUTPUT_START.get(name, 0))


def check_mass_wasting_id(grid):
    """Refuse ``mass__wasting_id`` values that are not whole numbers >= 0."""
    ids = field_or_none(grid, "mass__wasting_id")
    if ids is None:
        return
    if ids.dtype == bool or not np.issubdtype(ids.dtype, np.number):
        raise FieldError(f"mass__wasting_id must hold integer ids, got {ids.dtype}")
    bad = ~np.isfinite(ids) | (ids < 0) | (ids != np.round(ids))
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"mass__wasting_id must be whole numbers >= 0 (0: no source), "
            f"got {ids[k].item()!r} at node {k}"
        )


def rain_m_per_s(grid, warned):
    """Rain (m/s) per node from ``rainfall__flux`` at node or at grid; None without.

    Warns once (``warned``, a set it adds to) when the rain is at node and at grid both.
    """
    elsewhere = [
        at for at in ("link", "patch", "corner", "face", "cell") if "rainfall__flux" in grid[at]
    ]
    if elsewhere:
        raise FieldError(f"rainfall__flux must be at node or at grid, found at {elsewhere[0]}")
    at_grid = "rainfall__flux" in grid.at_grid
    if at_grid and "rainfall__flux" in grid.at_node:
        if "rainfall__flux at grid" not in warned:
            warned.add("rainfall__flux at grid")
            warnings.warn(
                "MDShallowLandslider: rainfall__flux is both at node and at "
                "grid; the node field is used",
                UserWarning,
                stacklevel=caller_stacklevel(),
            )
        at_grid = False
    if not at_grid:
        rain = field_or_none(grid, "rainfall__flux")
        return None if rain is None else np.asarray(rain, dtype=float) * MM_PER_HR
    value = np.asarray(grid.at_grid["rainfall__flux"], dtype=float)
    if value.size != 1 or not np.isfinite(value).all() or value.ravel()[0] < 0:
        raise ValueError(
            f"rainfall__flux at grid must be one finite value >= 0 (mm/hr), "
            f"got {grid.at_grid['rainfall__flux']!r}"
        )
    return np.full(grid.number_of_nodes, float(value.ravel()[0]) * MM_PER_HR)


def check_dt(dt):
    """Return the step ``dt`` (s) as a float, or raise ``ValueError`` if it is no duration."""
    if isinstance(dt, bool | np.bool_) or not (
        isinstance(dt, int | float | np.integer | np.floating) and math.isfinite(dt) and dt > 0
    ):
        raise ValueError(f"dt must be a finite number of seconds > 0, got {dt!r}")
    return float(dt)


def info_at_node(fields):
    """Return Landlab's ``_info`` of ``fields``: name -> (dtype, intent, optional, units).

    Every field is at node; its ``doc`` is :data:`FIELD_DOCS`'.
    """
    keys = ("dtype", "intent", "optional", "units")
    return {
        name: dict(zip(keys, spec, strict=True)) | {"mapping": "node", "doc": FIELD_DOCS[name]}
        for name, spec in fields.items()
    }


#: The ``doc`` of each field of ``MDShallowLandslider._info`` (Landlab's wording where
#: the field is one of Landlab's standard names).
FIELD_DOCS = {
    "topographic__elevation": "Land surface topographic elevation",
    "topographic__slope": "gradient of the ground surface",
    "soil__depth": "Depth of soil or weathered bedrock",
    "rainfall__flux": "Depth of water delivered per unit time in each storm",
    "soil_water_infiltration__depth": (
        "Water column height above the surface previously absorbed into the soil. Note"
        " that this is NOT the actual depth of the wetted front, which also depends on"
        " the porosity."
    ),
    "soil__density": "wet bulk density of soil",
    "soil__internal_friction_angle": (
        "critical angle just before failure due to friction between particles"
    ),
    "soil__mode_total_cohesion": "mode of combined root and soil cohesion at node",
    "soil__saturated_hydraulic_conductivity": (
        "mode rate of water transmitted through soil - provided if transmissivity is NOT"
        " provided to calculate tranmissivity with soil depth"
    ),
    "bedrock__elevation": "elevation of the bedrock surface",
    "mass__wasting_id": (
        "integer or float id of each mass wasting area is assigned                 to"
        " all nodes representing the mass wasting area."
    ),
    "landslide__factor_of_safety": (
        "infinite-slope factor of safety with the forces of the block rule (static"
        " friction decayed by the absorbed water, cohesion, water weight)"
    ),
    "landslide__unstable_mask": "node carries blocks of an active unstable patch",
    "landslide__failed": "soil of the node moved farther than the failure displacement",
    "landslide__displacement": (
        "mean horizontal displacement of the blocks that started at the node"
    ),
    "landslide__trigger_time": (
        "model time at which the first block of the node moved (NaN: never)"
    ),
    "landslide__erosion": "Total erosion caused by landsliding ",
    "landslide__deposition": "Total deposition of derived sediment",
    "landslide__cumulative_erosion": (
        "net soil depth removed by landslides since the component was made"
    ),
    "landslide__cumulative_deposition": (
        "net soil depth deposited by landslides since the component was made"
    ),
    "soil_water__depth": (
        "depth of water held by the soil per unit horizontal area, unsaturated and"
        " saturated zones together"
    ),
    "soil__relative_wetness": (
        "thickness of the perched water table over the soil depth (TOPMODEL wetness, 0 to 1)"
    ),
}
