"""Warnings of inputs that are valid but look wrong: each said once, with its remedy.

Plain functions of the grid, the options and the set of warnings already given (``warned``,
which they add to): fields that replace a keyword with other values, units that look like
radians or kPa, no water coming in, a slope field in radians or stale, non-square cells,
soil unstable at the start.
"""

from __future__ import annotations

import difflib
import math
import warnings

import numpy as np

from ..md._callers import caller_stacklevel
from ..terrain import slope_as_angles, valid_nodes
from .fields import FIELD_FOR_KEYWORD, field_or_none

#: Values that look like another unit's when every core node has less: a friction angle
#: below pi/2 degrees (radians; soils have 15-50 degrees) and a cohesion below 50 Pa (kPa;
#: root and soil cohesions are 0, or 0.05-0.1 kPa for sands and burned soils up to 20 kPa,
#: Schmidt et al. 2001).
#: field -> (that bound, the units it is read in, the other units, their factor to these).
LOOKS_LIKE_OTHER_UNITS = {
    "soil__internal_friction_angle": (math.pi / 2, "degrees", "radians", math.degrees(1.0)),
    "soil__mode_total_cohesion": (50.0, "Pa", "kPa", 1000.0),
}
#: A ``topographic__slope`` that looks like radians is told from tangents on the core nodes
#: steeper than this (degrees): there a tangent exceeds its angle by more than 2.4 %.
RADIANS_CHECK_FROM_DEG = 15.0
#: Share of the soil-covered core nodes that, unstable with no water at all (or holding dry,
#: not with the water they start with), draws a warning.
DRY_UNSTABLE_WARNING_FRACTION = 0.01


def _warn(message):
    warnings.warn(message, UserWarning, stacklevel=caller_stacklevel())


def warn_if_fields_override(grid, options, info, warned):
    """Warn once per field that replaces a keyword of the same quantity, with other values.

    A field whose values are the keyword's is used silently.
    """
    core = grid.core_nodes
    for name, (keyword, factor) in FIELD_FOR_KEYWORD.items():
        values = field_or_none(grid, name)
        if values is None or name in warned:
            continue
        keyword_value = getattr(options, keyword)
        raw = np.asarray(values, dtype=float)[core]
        if np.allclose(raw * factor, keyword_value, rtol=1e-12, atol=0.0):
            continue
        warned.add(name)
        units = info[name]["units"]
        converted = "" if factor == 1.0 else f", {raw[0] * factor:g} in the keyword's units"
        _warn(
            f"MDShallowLandslider: the grid field {name} (e.g. {raw[0]:g} {units} at "
            f"node {int(core[0])}{converted}) is used instead of "
            f"{keyword}={keyword_value!r}; remove the field to use the keyword"
        )


def warn_if_units_look_wrong(grid, options, inputs):
    """Warn of a friction angle or cohesion whose values look like radians or kPa.

    Both pass the checks of valid values (any angle in [0, 90) degrees, any cohesion >= 0),
    but a friction angle below pi/2 degrees at every core node is no soil's, and neither is
    a cohesion below 50 Pa that is not 0 everywhere (:data:`LOOKS_LIKE_OTHER_UNITS`).
    ``inputs`` is a function ``(field name, keyword default) -> node values``.
    """
    core = grid.core_nodes
    for name, (bound, units, other, factor) in LOOKS_LIKE_OTHER_UNITS.items():
        keyword = FIELD_FOR_KEYWORD[name][0]
        values = inputs(name, getattr(options, keyword))[core]
        high = float(values.max(initial=0.0))
        if not 0.0 < high < bound:
            continue
        if name in grid.at_node:
            said = f"the grid field {name} is at most {high:g} at every core node"
        else:
            said = f"{keyword}={high:g}"
        _warn(
            f"MDShallowLandslider: {said}, which looks like {other}; it is read in "
            f"{units}: {high:g} {other} would be {high * factor:.4g} {units}"
        )


def warn_if_no_water(grid, options, warned):
    """Warn once when no field brings water in and failures are to come from water.

    Without ``rainfall__flux`` (at node or grid) and ``soil_water_infiltration__depth`` the
    soil only drains: a dry run may be meant (``release="sources"`` needs no water), but a
    rain field added under another name, or later, is a common slip; fields whose names are
    close to the two are named.
    """
    if "no water" in warned or options.release == "sources":
        return
    names = ("rainfall__flux", "soil_water_infiltration__depth")
    if "rainfall__flux" in grid.at_grid or any(name in grid.at_node for name in names):
        return
    warned.add("no water")
    present = [*grid.at_node.keys(), *grid.at_grid.keys()]
    alike = sorted({m for n in names for m in difflib.get_close_matches(n, present, 3, 0.75)})
    hint = f" (the grid has {', '.join(alike)}: misspelt?)" if alike else ""
    _warn(
        "MDShallowLandslider: no rainfall__flux (at node or grid) and no "
        f"soil_water_infiltration__depth on the grid{hint}: no water enters the soil, "
        "which only drains, in this step and until one is added"
    )


def warn_if_cells_not_square(grid):
    """Warn of cells that are not square (the blocks' bonds assume square cells)."""
    if not math.isclose(grid.dx, grid.dy, rel_tol=1e-9):
        _warn(
            f"MDShallowLandslider: cells of {grid.dx:g} x {grid.dy:g} m: the component "
            "assumes square cells, and blocks along the longer side are neither bonded "
            f"nor in contact until they come within {min(grid.dx, grid.dy):g} m / "
            "blocks_per_cell (docs/component.md, limitations); resample to square cells"
        )


def warn_if_bedrock_ignored(grid, update_topography):
    """Return ``update_topography`` or its default; warn of False on a grid with bedrock."""
    has_bedrock = "bedrock__elevation" in grid.at_node
    if update_topography is None:
        return has_bedrock
    if has_bedrock and not update_topography:
        _warn(
            "MDShallowLandslider: update_topography=False on a grid with "
            "bedrock__elevation: soil models that rebuild soil__depth from the elevation "
            "and the bedrock (DepthDependentDiffuser) will put back the soil the slides "
            "moved. Leave update_topography unset (True with bedrock) to keep "
            "topographic__elevation = bedrock__elevation + soil__depth."
        )
    return update_topography


def warn_if_slope_looks_like_radians(grid, slope_and_gradient, warned):
    """Warn once of a ``topographic__slope`` that holds angles in radians, not tangents.

    Landlab's ``calc_slope_at_node`` returns the angle; read as a tangent it makes every
    slope gentler (30 degrees would be 27.6), and a storm that fails hundreds of nodes fails
    none (:func:`~landlab_mdslide.terrain.slope_as_angles` tells them apart on the core
    nodes steeper than :data:`RADIANS_CHECK_FROM_DEG`).
    """
    if slope_and_gradient is None or "radians slope" in warned:
        return
    given, gradient = (values[grid.core_nodes] for values in slope_and_gradient)
    found = slope_as_angles(given, gradient, RADIANS_CHECK_FROM_DEG)
    if found is None:
        return
    n_steep, as_tangent, as_angle = found
    warned.add("radians slope")
    _warn(
        "MDShallowLandslider: the grid field topographic__slope looks like angles in "
        "radians (Landlab's calc_slope_at_node returns those): at the "
        f"{n_steep} core nodes steeper than {RADIANS_CHECK_FROM_DEG:g} degrees it "
        f"is {100 * (1 - math.exp(as_tangent)):.1f} % below the tangent of the surface's "
        f"gradient and within {100 * abs(math.expm1(as_angle)):.2f} % of its angle, but "
        "it is read as a tangent, which makes every slope gentler: store np.tan(slope), "
        "or remove the field to use the surface's gradient"
    )


def warn_if_slope_field_is_stale(grid, last, now, warned):
    """Warn once when a given ``topographic__slope`` stays as the surface changes under it.

    ``last`` and ``now`` are the field and the surface's gradient at the last step and now
    (:func:`~landlab_mdslide.grid.inputs.slope_field_and_gradient`). The field replaces the
    surface's gradient wherever it is given, and nothing updates it: a field that has not
    changed since the last step while the surface's gradient has (by more than 0.001
    somewhere: slides with ``update_topography``, or another component) is stale. A field
    added or changed since that looks like radians is warned of too.
    """
    warn_if_slope_looks_like_radians(grid, now, warned)
    if now is None or last is None or "stale slope" in warned:
        return
    if not np.array_equal(now[0], last[0]):
        return  # kept up
    moved = np.abs(now[1] - last[1])
    moved[~valid_nodes(grid)] = 0.0
    if not moved.max() > 1e-3:
        return
    warned.add("stale slope")
    _warn(
        "MDShallowLandslider: the grid field topographic__slope, read instead of the "
        "surface's gradient, has not changed while the surface did: the gradient moved "
        f"by up to {moved.max():.3g} (node {int(np.argmax(moved))}) since the last step, "
        f"at {int((moved > 1e-3).sum())} nodes by more than 0.001; update the field "
        "between steps, or remove it"
    )


def warn_if_unstable_at_start(grid, options, dry_fs, wet_fs):
    """Warn of nodes that fail at the first step: unstable dry, or with their start water.

    ``dry_fs`` and ``wet_fs`` are the factors of safety with no water and with the water the
    soil starts with.
    """
    if options.release == "sources":
        return
    soil = np.zeros(grid.number_of_nodes, dtype=bool)
    soil[grid.core_nodes] = True
    soil &= grid.at_node["soil__depth"] >= options.min_soil_depth_m
    dry = dry_fs < 1.0
    count = int((dry & soil).sum())
    if count and count >= DRY_UNSTABLE_WARNING_FRACTION * max(int(soil.sum()), 1):
        _warn(
            f"MDShallowLandslider: {count} of {int(soil.sum())} soil-covered core nodes "
            "are unstable with no water at all (factor of safety < 1 when dry): the "
            "inputs put too much soil on steep slopes, and these nodes will all fail at "
            "the first step. Remedies: thinner soil on steep slopes (e.g. "
            "landlab_mdslide.terrain.thinned_soil_depth), release='sources' to release "
            "only the mapped sources, or soil depth from a soil model (e.g. Landlab's "
            "DepthDependentDiffuser with ExponentialWeatherer)."
        )
    wet = wet_fs < 1.0
    count = int((wet & ~dry & soil).sum())  # stable dry, not with the water they start with
    if count and count >= DRY_UNSTABLE_WARNING_FRACTION * max(int(soil.sum()), 1):
        _warn(
            f"MDShallowLandslider: {count} of {int(soil.sum())} soil-covered core nodes "
            "that hold when dry are unstable with the water they start with "
            f"(antecedent_recharge_mm_per_day={options.antecedent_recharge_mm_per_day!r}"
            f", hydrology={options.hydrology!r}): they fail at the first step, "
            "before any rain of the run. Remedies: a drier start (a lower "
            "antecedent_recharge_mm_per_day), thinner soil where the water converges, or a "
            "higher soil__saturated_hydraulic_conductivity."
        )
