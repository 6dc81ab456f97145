"""`MDShallowLandslider`: the block model as a Landlab component on a raster grid."""

from __future__ import annotations

import contextlib
import copy
import difflib
import math
import warnings
from dataclasses import asdict, dataclass

import numpy as np
from landlab import Component, FieldError, RasterModelGrid
from tqdm.auto import tqdm

from . import coupling as cp
from . import patches as pt
from . import soil_water as sw
from .burst import burst
from .ledger import SoilLedger
from .md._callers import caller_stacklevel
from .state import read_state, write_state
from .terrain import slope_as_angles, valid_nodes

_INOUT_FLOATS = ("topographic__elevation", "soil__depth")
_IN_FLOATS = (
    "topographic__slope",
    "rainfall__flux",
    "soil_water_infiltration__depth",
    "soil__density",
    "soil__internal_friction_angle",
    "soil__mode_total_cohesion",
    "soil__saturated_hydraulic_conductivity",
)
_MM_PER_HR = 1e-3 / 3600.0  # m/s
_M_PER_DAY = 1.0 / 86400.0  # m/s
_RELEASES = ("unstable", "sources", "both")
_RHEOLOGIES = ("voellmy", "coulomb")
_HYDROLOGIES = ("topmodel", "paper")
_FLOW_DIRECTORS = ("MFD", "D8", "DINF", "Steepest")
#: Grid fields that, where present, replace a keyword of the same quantity:
#: field -> (keyword, factor from the field's units to the keyword's).
_FIELD_FOR_KEYWORD = {
    "soil__density": ("soil_density", 1.0),
    "soil__internal_friction_angle": ("friction_angle_deg", 1.0),
    "soil__mode_total_cohesion": ("cohesion_pa", 1.0),
    "soil__saturated_hydraulic_conductivity": ("conductivity_m_per_s", _M_PER_DAY),
}
#: Other spellings of the declared units of the input fields (compared in lower case,
#: without spaces); units Landlab leaves unsaid ("?"), or generic ones ("[depth unit]/[time
#: unit]"), are taken as the declared ones.
_UNIT_SPELLINGS = {
    "m": ("m", "meter", "meters", "metre", "metres"),
    "tan theta": ("tantheta", "-", "m/m", "1"),
    "mm/hr": ("mm/hr", "mm/h", "mm/hour", "mmh-1", "mmhr-1", "mm.h-1"),
    "kg/m3": ("kg/m3", "kg/m^3", "kg/m**3", "kgm-3", "kg.m-3"),
    "degrees": ("degrees", "degree", "deg", "°"),
    "Pa or kg/m-s2": ("paorkg/m-s2", "pa", "kg/m-s2", "kg/m/s2", "kg/m/s^2", "n/m2", "n/m^2"),
    "m/day": ("m/day", "m/d", "md-1", "m/day-1", "m.d-1"),
    "-": ("-", "1", "none"),
}
_UNSAID_UNITS = ("?", "", "unknown")
#: Soil bulk densities the component takes (kg/m3): beyond them the value is another unit's
#: (g/cm3 or t/m3 give 1-3) or not a soil's (dry peat is about 100, rock under 3,000).
_SOIL_DENSITY_RANGE = (100.0, 5000.0)
#: Values that look like another unit's when every core node has less: a friction angle
#: below pi/2 degrees (radians; soils have 15-50 degrees) and a cohesion below 50 Pa (kPa;
#: root and soil cohesions are 0, or 0.05-0.1 kPa for sands and burned soils up to 20 kPa,
#: Schmidt et al. 2001).
#: field -> (that bound, the units it is read in, the other units, their factor to these).
_LOOKS_LIKE_OTHER_UNITS = {
    "soil__internal_friction_angle": (math.pi / 2, "degrees", "radians", math.degrees(1.0)),
    "soil__mode_total_cohesion": (50.0, "Pa", "kPa", 1000.0),
}
#: The values each input field may take: field -> (the test, the rule as said, whether a
#: step reads the field with these options, whether the constructor does). NaN and inf are
#: refused before these, at construction and at every step, and so is a negative value of
#: any field. A value that breaks a rule otherwise (a zero density or conductivity: no soil
#: has it, but Landlab's component check builds every component on all-zero inputs) is
#: refused at a step that reads the field, on every node (a slide may bring soil onto any
#: of them), and at construction only where the constructor reads it: on the nodes that
#: hold soil, for the factor of safety it writes (the density, the friction angle) and the
#: antecedent water (the conductivity, under ``hydrology="topmodel"`` with a recharge).
_VALUE_RULES = {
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
        lambda v: (v >= _SOIL_DENSITY_RANGE[0]) & (v <= _SOIL_DENSITY_RANGE[1]),
        "must lie in [{:g}, {:g}] kg/m3 (a soil's bulk density; g/cm3 times 1000)".format(
            *_SOIL_DENSITY_RANGE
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
#: A ``topographic__slope`` that looks like radians is told from tangents on the core nodes
#: steeper than this (degrees): there a tangent exceeds its angle by more than 2.4 %.
RADIANS_CHECK_FROM_DEG = 15.0
#: Elevations that are nodata markers of common DEM formats, not ground.
_NODATA_MARKERS = (-9999.0, -32768.0, -32767.0, -3.4028234663852886e38)
#: Block-model steps a burst may take while blocks move, between two looks at the blocks
#: (entrainment, window growth), at least / at most.
_MIN_ROUND_STEPS, _MAX_ROUND_STEPS = 20, 2000
#: Block steps (blocks x MD steps) of one patch's burst in a round at most, above the least
#: round: the progress bar then moves every few seconds whatever the size of the patches.
_MAX_ROUND_BLOCK_STEPS = 2 * 10**7
#: Computing time of one moving block's MD step, for the cost estimate of the bursts: about
#: 100 ns on one thread, the upper end of what a grid patch takes with its walls, contacts,
#: dashpots and list rebuilds (70-100 ns in the Mt. St. Helens storm of
#: ``benchmarks/bench_terrain.py``; 42-49 ns for the lattice of ``bench_md.py``, 2-core Xeon,
#: 2026, ``docs/performance.md``).
SECONDS_PER_BLOCK_STEP = 1e-7
#: The same for a static block (8-11 ns with the quiescent skip off, the upper end kept; the
#: skip crosses a patch with no moving block at almost no cost).
SECONDS_PER_STATIC_BLOCK_STEP = 1.5e-8
#: Computing seconds per model second of runout above which a step warns
#: (:class:`BurstCostWarning`): the block model would run slower than the landslide.
COST_WARNING_RATIO = 1.0
#: A step whose bursts may need more computing than this (upper bound) shows a progress bar
#: (on a terminal or in a notebook; tqdm's rule).
PROGRESS_MIN_S = 5.0
#: Values the output fields start from at construction, whatever they held before (stale
#: values of an earlier run or of another component): trigger time NaN (never), every other
#: output 0 / False. The factor of safety and the soil water are then computed.
_OUTPUT_START = {"landslide__trigger_time": np.nan}
#: Share of the soil-covered core nodes that, unstable with no water at all (or holding dry,
#: not with the water they start with), draws a warning.
DRY_UNSTABLE_WARNING_FRACTION = 0.01
#: A patch whose fastest block stays below this many sticking speeds for ``REST_TIME_S`` of
#: model time is at rest: a pile of blocks jammed by stiff contacts jitters at about the
#: sticking speed, going nowhere (at most ``3 v_d * 10 s = 0.3 m`` at the defaults).
REST_SPEED_FACTOR, REST_TIME_S = 3.0, 10.0
#: A patch whose fastest block has gone this many cells (its speed at the looks between
#: rounds times the time between them) while no block stood on a node the patch had not
#: covered goes round in circles, and is at rest too (:func:`~.patches.note_confinement`):
#: on cell-wise gravity, which is not the gradient of one surface, a block can orbit a cell
#: corner where the cells' downslope directions circulate, gaining energy on every loop,
#: or rattle across a valley narrower than a cell whose sides are both steeper than its
#: friction holds; neither goes anywhere, and neither would stop by its speed. (A slide's
#: tail that runs down onto its stopped toe over its own origins, for as long, is taken as
#: such too: docs/component.md, limitations.)
CONFINED_CELLS = 10.0


def _duration(seconds):
    """``seconds`` as a short text in s, min, h or days."""
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


class BurstCostWarning(UserWarning):
    """The block model of a step would run slower than the landslide it simulates.

    Issued before the bursts run, with the blocks, the MD step, the estimated computing time
    per model second of runout and the remedies (see :meth:`MDShallowLandslider.burst_cost`).
    Made an error (``warnings.simplefilter("error", BurstCostWarning)``), it refuses such
    steps, and a refused step changes nothing.
    """


@dataclass(frozen=True)
class SliderOptions:
    """The options of :class:`MDShallowLandslider`, validated once (see its docstring)."""

    friction_angle_deg: float = 32.0
    cohesion_pa: float = 2000.0
    soil_density: float = 1800.0
    wet_friction_ratio: float = 0.8
    dynamic_friction_ratio: float = 0.85
    wetting_depth_m: float = 0.05
    youngs_modulus_pa: float = 5e6
    tensile_strength_pa: float = 2000.0
    damping_per_s: float = 0.1
    v_threshold_m_per_s: float = 0.01
    blocks_per_cell: int = 1
    seed_fs: float = 1.0
    halo_cells: int = 1
    failure_displacement_m: float = 0.5
    md_dt_s: float | None = None
    update_topography: bool = False
    hydrology: str = "topmodel"
    porosity: float = sw.POROSITY
    conductivity_m_per_s: float = sw.CONDUCTIVITY_M_PER_S
    antecedent_recharge_mm_per_day: float = 0.0
    flow_director: str = "MFD"
    hydrology_substep_s: float | None = 3600.0
    release: str = "both"
    rheology: str = "voellmy"
    voellmy_mu: float = 0.1
    voellmy_xi_m_per_s2: float = 500.0
    min_soil_depth_m: float = 0.1
    entrainment: bool = False
    contact_damping_ratio: float = 0.35

    def __post_init__(self):
        floats = (
            "friction_angle_deg",
            "cohesion_pa",
            "soil_density",
            "wet_friction_ratio",
            "dynamic_friction_ratio",
            "wetting_depth_m",
            "youngs_modulus_pa",
            "tensile_strength_pa",
            "damping_per_s",
            "v_threshold_m_per_s",
            "seed_fs",
            "failure_displacement_m",
            "voellmy_mu",
            "voellmy_xi_m_per_s2",
            "min_soil_depth_m",
            "contact_damping_ratio",
            "porosity",
            "conductivity_m_per_s",
            "antecedent_recharge_mm_per_day",
        )
        for name in floats:
            object.__setattr__(self, name, _real(name, getattr(self, name)))
        for name in ("blocks_per_cell", "halo_cells"):
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float | np.number)
                or int(value) != value
                or value < (1 if name == "blocks_per_cell" else 0)
            ):
                low = 1 if name == "blocks_per_cell" else 0
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
            object.__setattr__(self, name, int(value))
        positive = (
            "soil_density",
            "wetting_depth_m",
            "youngs_modulus_pa",
            "seed_fs",
            "failure_displacement_m",
            "voellmy_xi_m_per_s2",
            "conductivity_m_per_s",
        )
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")
        for name in (
            "cohesion_pa",
            "tensile_strength_pa",
            "damping_per_s",
            "v_threshold_m_per_s",
            "voellmy_mu",
            "min_soil_depth_m",
            "contact_damping_ratio",
            "antecedent_recharge_mm_per_day",
        ):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)!r}")
        low, high = _SOIL_DENSITY_RANGE
        if not low <= self.soil_density <= high:
            raise ValueError(
                f"soil_density must lie in [{low:g}, {high:g}] kg/m3 (a soil's bulk density, "
                f"about 1,200-2,200; g/cm3 times 1000), got {self.soil_density!r}"
            )
        if not 0 <= self.friction_angle_deg < 90:
            raise ValueError(
                f"friction_angle_deg must lie in [0, 90), got {self.friction_angle_deg!r}"
            )
        for name in ("wet_friction_ratio", "dynamic_friction_ratio", "porosity"):
            if not 0 < getattr(self, name) <= 1:
                raise ValueError(f"{name} must lie in (0, 1], got {getattr(self, name)!r}")
        for name in ("md_dt_s", "hydrology_substep_s"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _real(name, getattr(self, name)))
                if not getattr(self, name) > 0:
                    raise ValueError(f"{name} must be None or > 0, got {getattr(self, name)!r}")
        if self.release not in _RELEASES:
            raise ValueError(f"release must be one of {_RELEASES}, got {self.release!r}")
        if self.rheology not in _RHEOLOGIES:
            raise ValueError(f"rheology must be one of {_RHEOLOGIES}, got {self.rheology!r}")
        if self.hydrology not in _HYDROLOGIES:
            raise ValueError(f"hydrology must be one of {_HYDROLOGIES}, got {self.hydrology!r}")
        if self.flow_director not in _FLOW_DIRECTORS:
            raise ValueError(
                f"flow_director must be one of {_FLOW_DIRECTORS}, got {self.flow_director!r}"
            )
        for name in ("release", "rheology", "hydrology", "flow_director"):
            object.__setattr__(self, name, str(getattr(self, name)))
        object.__setattr__(self, "update_topography", bool(self.update_topography))
        object.__setattr__(self, "entrainment", bool(self.entrainment))


def _flat_lattice_bond_sum(dx, dy, blocks_per_cell):
    """Return ``sum_j R / R_ij`` over the bonds of an interior block seeded on flat ground.

    Blocks sit ``dx / n`` by ``dy / n`` apart (``n = blocks_per_cell``) and bond to every
    block within ``sqrt(2) R``, ``R = min(dx, dy) / n`` (:func:`.patches.bond_range` on a
    level plane).

    Examples
    --------
    >>> round(_flat_lattice_bond_sum(10.0, 10.0, 1), 6)  # 4 at R, 4 at sqrt(2) R
    6.828427
    >>> _flat_lattice_bond_sum(10.0, 20.0, 2)  # only the 2 neighbours along x are in range
    2.0
    """
    sx, sy = dx / blocks_per_cell, dy / blocks_per_cell
    spacing = min(sx, sy)
    reach = math.sqrt(2.0) * spacing * (1.0 + 1e-9)
    i, j = np.meshgrid(np.arange(-2, 3), np.arange(-2, 3), indexing="ij")
    distance = np.hypot(i * sx, j * sy).ravel()
    bonded = (distance > 0) & (distance <= reach)
    return float(np.sum(spacing / distance[bonded]))


def _real(name, value):
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return value


def _read_only(name, component):
    return (
        f"{name} is read-only (flags.writeable is False) and {component} writes it: make it "
        f"writeable (grid.at_node[{name!r}].flags.writeable = True) or replace it with a "
        "writeable copy"
    )


class MDShallowLandslider(Component):
    """Rainfall-triggered shallow landslides as blocks sliding on the slope's tangent plane.

    Each step: wet the soil with rain (``rainfall__flux``, at node or at grid) or with the
    increment of cumulative infiltration (``soil_water_infiltration__depth``), and let the
    soil water drain down to the water table and along the flow routing downslope
    (``hydrology``, :mod:`landlab_mdslide.soil_water`); compute the infinite-slope factor of
    safety with the forces of the block rule (friction that decays with the water the soil
    holds now, pore pressure of the water table, cohesion, the water's weight); release
    blocks (``release``) on
    connected patches of nodes close to failure (8-connectivity, grown by a halo) and on the
    mapped source areas of ``mass__wasting_id``, one block per sub-cell of each node's cell,
    each carrying the soil, water and strength of its node; advance every patch with the
    block model of Martelloni, Bagnoli and Massaro (:mod:`.md`) on its tangent plane; let
    moving blocks entrain the soil ahead of them; and map the blocks back: displacement,
    failure, trigger time, and the soil they carried, conserved exactly. Patches whose blocks
    have moved and come to rest are dissolved back into ``soil__depth`` (and
    ``topographic__elevation`` if ``update_topography``).

    Closed nodes (and nodata, which Landlab closes) are walls that blocks never enter; open
    boundary nodes are outlets where soil leaves the grid (``exported_volume``). Gradients
    use valid neighbours only. See ``docs/component.md``.

    The constructor checks the grid as every :meth:`run_one_step` does (and a given
    ``md_dt_s`` against the bonds' stability limit): a grid or option it refuses raises
    ``ValueError`` or ``FieldError`` and leaves the grid as it was. One difference, so that
    the component builds on all-zero inputs as Landlab's component check asks: a value no
    soil has but harmless where nothing reads it (a density or conductivity of 0) is refused
    at construction only on the nodes where the constructor reads it (those holding soil),
    and at a step on every node; NaN, inf and negatives are refused always. Output fields
    already on the grid must have their declared dtype (``FieldError`` otherwise) and are
    reset to the start values: ``landslide__trigger_time`` NaN (never), the other outputs
    0 / False, then the factor of safety and the soil water of the start. Input fields are
    not touched.

    A step is all or nothing: besides the inputs, the fields it writes must be on the grid,
    writeable and of their declared dtype (``FieldError`` naming the field otherwise, before
    anything changes), and an error raised later in the step leaves the grid's fields and the
    component as they were before the call.

    Other components may change ``soil__depth`` between steps (a soil model, the user). The
    next step takes the change in as an *external* change, booked apart from the slides'
    erosion and deposition (``external_soil_volume``; :mod:`landlab_mdslide.ledger`): a
    removal takes the soil in the grid first, then the soil of the blocks standing on the
    node (thinned, or taken out when nothing is left), so removed soil stays removed and
    ``soil__depth`` never goes negative; ``sum(soil__depth) dx dy + exported_volume -
    external_soil_volume`` stays the soil volume of the start.

    Parameters
    ----------
    grid : RasterModelGrid
    friction_angle_deg : float
        Dry internal friction angle (degrees) where ``soil__internal_friction_angle`` is
        absent. Default 32, typical of colluvium (Montgomery and Dietrich 1994: 30-45).
    cohesion_pa : float
        Total (soil + root) cohesion (Pa) where ``soil__mode_total_cohesion`` is absent.
        Default 2000 Pa (root cohesion of forest soils is 1-10 kPa: Schmidt et al. 2001).
    soil_density : float
        Bulk density of the soil (kg/m3) where ``soil__density`` is absent. Default 1800.
    wet_friction_ratio : float
        ``tan(phi_wet) / tan(phi_dry)`` of fully wet soil, the paper's ``mu_slow / mu_s``
        (default 0.8; the paper preset has 0.75).
    dynamic_friction_ratio : float
        Dynamic over static friction of the Coulomb law (default 0.85).
    wetting_depth_m : float
        Absorbed water (m) over which friction decays by 1/e (default 0.05).
    youngs_modulus_pa : float
        Soil stiffness for the bonds: a pair of blocks of spacing ``R`` and soil thickness
        ``h = z cos(a)`` (the smaller of the two) has ``k = E h R`` (default 5e6 Pa).
    tensile_strength_pa : float
        A bond breaks when its tension exceeds ``sigma_t h R`` (default 2000 Pa), or when
        stretched past the paper's cutoff.
    damping_per_s : float
        Viscous drag per unit mass, ``F = -damping m v`` (default 0.1 /s).
    v_threshold_m_per_s : float
        Speed below which a block may stick again (default 0.01 m/s).
    blocks_per_cell : int
        Blocks per side of a cell: ``n x n`` blocks per cell, spacing ``R = dx / n``
        (default 1: each cell's soil is one block).
    seed_fs : float
        Nodes whose factor of safety falls below this during a step are seeded, with a halo
        of ``halo_cells`` around them (default 1.0: the nodes that fail by themselves). A
        larger value also turns ground near failure into blocks, which a slide above then
        pushes: the 2D blocks cannot override them, so on a long slope close to failure the
        whole slope is bulldozed as one sheet (in ``mdslide run`` ``seed_fs=1.3`` fails
        1195 nodes as one sheet, 1.0 fails 155 in 3 landslides). Ground that is not seeded
        is overridden: moving blocks slide over it.
    halo_cells : int
        Cells added around each unstable patch (default 1).
    failure_displacement_m : float
        Soil whose blocks moved farther than this on average has failed (default 0.5 m).
    md_dt_s : float, optional
        Block-model step; default ``0.05 sqrt(rho_min A / E)`` with ``A`` a block's
        horizontal area: stable for every block whatever its depth (its bonds are as thin
        as it is), at most 0.05 s. A given step at or above the stability limit of the bonds
        on flat ground (about 0.54 sqrt(rho_min A / E) on square cells, ten times the
        default) raises ``ValueError`` at construction.
    update_topography : bool, optional
        Add the soil moved by the slides to ``topographic__elevation``. Default: True when the
        grid has ``bedrock__elevation`` (soil models such as ``DepthDependentDiffuser`` rebuild
        ``soil__depth`` as elevation minus bedrock, and would otherwise put back the soil the
        slides moved), else False.
    hydrology : {"topmodel", "paper"}
        How the soil holds its water. ``"topmodel"`` (default): water drains down to a perched
        water table (time constant ``n z / K_s``) and flows downslope along Landlab's flow
        routing as slope-parallel Darcy flow, so hollows, where it converges, are wetter than
        noses; at steady state the water table is TOPMODEL's ``W = min(1, R a / (T b
        sin(theta)))``. The pore pressure of the water table lowers the effective normal
        stress, and friction decays with the water the soil holds now (paper eq. 3), so it
        recovers as the soil drains. The routing is FlowAccumulator's fields on the grid
        (``flow__receiver_node``, ``flow__upstream_node_order``, ``drainage_area``, and
        ``flow__receiver_proportions``) when they are there, else a multiple-flow-direction
        FlowAccumulator (MFD, which resolves the convergence of hollows) run on a private
        copy of the grid. The water state of a step's end holds through the step
        (implicit in time), so trigger times are resolved to the step (or its sub-step,
        ``hydrology_substep_s``). ``"paper"``: the
        paper's reading, absorbed water only accumulates where it falls and blocks absorb it
        during the step (trigger times resolved to the block-model step).
    porosity : float
        Drainable porosity ``n`` (default 0.4; sandy and silty colluvium 0.35-0.5, Freeze
        and Cherry 1979, Groundwater, table 2.4).
    conductivity_m_per_s : float
        Saturated hydraulic conductivity ``K_s`` (m/s) where
        ``soil__saturated_hydraulic_conductivity`` (m/day) is absent; transmissivity
        ``T = K_s z``. Default 1e-5 m/s (silty sand 1e-7 to 1e-3 m/s, Freeze and Cherry 1979,
        table 2.2; Coast Range colluvium 1e-5 to 1e-4 m/s, Montgomery et al. 1997, Water
        Resour. Res. 33, 91-109).
    antecedent_recharge_mm_per_day : float
        The soil starts holding the steady state of this recharge (``hydrology="topmodel"``):
        the wetness of a wet season before the storm (default 0: dry soil).
    flow_director : {"MFD", "D8", "DINF", "Steepest"}
        Flow director of the soil water's own FlowAccumulator, used when the grid has no
        FlowAccumulator fields (default "MFD": D8 puts a hollow's water on a few diagonal
        lines).
    hydrology_substep_s : float or None
        With ``hydrology="topmodel"``, a step longer than this is taken in sub-steps, the
        first this long and each twice the one before (a 5-day step: 1, 2, 4, 8, 16 and 32
        h, then the 57 h left), each drained, screened and released in turn: the water table
        peaks hours to days after the rain (``n z / K_s`` is 3-13 h for 0.3-1.2 m of soil
        at the defaults), and one long step would see only its end. Default 3600 s (an
        hourly step is one step); None: every step in one.
    release : {"both", "unstable", "sources"}
        Where blocks come from: the factor-of-safety screen (``"unstable"``), the mapped
        source areas ``mass__wasting_id > 0`` (``"sources"``; released at the first step
        with no cohesion and their static friction at the dynamic one), or both (default).
        Entrainment adds to either.
    rheology : {"voellmy", "coulomb"}
        Basal law of moving blocks. Each block carries its own dynamic friction, which
        decays from dry to wet with its absorbed water (paper eq. 4). ``"voellmy"``
        (default): dry soil slides with the Coulomb coefficient ``dynamic_friction_ratio
        tan(phi)``, wet soil runs out as debris with Voellmy's friction ``voellmy_mu`` plus
        turbulent drag ``m g v^2 / (xi h)`` (``h`` the block's soil depth), the law of the
        runout codes RAMMS, DAN3D and r.avaflow; mapped sources (``release``) run out as
        debris from the start. ``"coulomb"``: the paper's law, ``dynamic_friction_ratio``
        times the static friction, dry and wet, and no drag term.
    voellmy_mu : float
        Voellmy friction coefficient (default 0.1; Hungr and Evans 1996, Rock avalanche
        runout prediction using a dynamic model, Proc. 7th Int. Symp. Landslides, 233-238,
        best fit over 23 events: f = 0.1, xi = 500 m/s2; Revellino et al. 2004, Environ.
        Geol. 45, 295-311, found 0.07 and 200 m/s2 for Campanian debris avalanches).
    voellmy_xi_m_per_s2 : float
        Voellmy turbulence coefficient xi (m/s2, default 500; same references).
    min_soil_depth_m : float
        Nodes with less soil than this are not seeded; their soil stays in the grid
        (default 0.1 m, thinner than the shallowest landslide scars).
    entrainment : bool
        Moving blocks seed the soil one cell ahead of them as new static blocks,
        which fail (or not) by the block rule under the contact forces (default False: in a
        2D block model the debris cannot flow over the bed, so it bulldozes what it entrains;
        see ``docs/component.md``).
    contact_damping_ratio : float
        Damping ratio of a normal dashpot on every bond and pressed contact between blocks
        (default 0.35: a coefficient of restitution of 0.3 in a head-on contact, typical of
        soil clods; soft-sphere DEM practice, Cundall and Strack 1979). Without it a pile of
        blocks pressed against a wall rings for ever and never comes to rest.
    seed : int, optional
        Deprecated, no effect: the grid component draws no random numbers.
    client : dask.distributed.Client or str, optional
        Run the patches' block-model bursts as Dask tasks (a Client or a scheduler address);
        the results are the same bits as without.

    Examples
    --------
    A 35 degree slope of 1 m of soil: dry it holds, after enough rain it fails.

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> from landlab_mdslide import MDShallowLandslider
    >>> grid = RasterModelGrid((8, 6), xy_spacing=10.0)
    >>> z = grid.add_field("topographic__elevation", 100 - 0.7 * grid.x_of_node, at="node")
    >>> h = grid.add_ones("soil__depth", at="node")
    >>> rain = grid.add_full("rainfall__flux", 60.0, at="node")  # mm/hr
    >>> slider = MDShallowLandslider(grid)
    >>> bool(grid.at_node["landslide__factor_of_safety"][grid.core_nodes].min() > 1)
    True
    >>> volume = h.sum() * 100.0
    >>> for hour in range(6):
    ...     slider.run_one_step(3600.0)
    >>> bool(grid.at_node["landslide__failed"].any())
    True
    >>> bool(np.isclose(h.sum() * 100.0 + slider.exported_volume, volume, rtol=1e-12))
    True
    """

    _name = "MDShallowLandslider"
    _unit_agnostic = False
    _cite_as = """@article{martelloni2012md,
    author = {Martelloni, Gianluca and Bagnoli, Franco and Massaro, Emanuele},
    title = {A computational toy model for shallow landslides: Molecular Dynamics approach},
    journal = {Communications in Nonlinear Science and Numerical Simulation},
    year = {2013}, volume = {18}, number = {9}, pages = {2479--2492},
    doi = {10.1016/j.cnsns.2012.12.018}
    }"""
    _info = {
        "topographic__elevation": {
            "dtype": float,
            "intent": "inout",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Land surface topographic elevation",
        },
        "topographic__slope": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "tan theta",
            "mapping": "node",
            "doc": "gradient of the ground surface",
        },
        "soil__depth": {
            "dtype": float,
            "intent": "inout",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Depth of soil or weathered bedrock",
        },
        "rainfall__flux": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "mm/hr",
            "mapping": "node",
            "doc": "Depth of water delivered per unit time in each storm",
        },
        "soil_water_infiltration__depth": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "m",
            "mapping": "node",
            "doc": "Water column height above the surface previously absorbed into the soil. "
            "Note that this is NOT the actual depth of the wetted front, which also "
            "depends on the porosity.",
        },
        "soil__density": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "kg/m3",
            "mapping": "node",
            "doc": "wet bulk density of soil",
        },
        "soil__internal_friction_angle": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "degrees",
            "mapping": "node",
            "doc": "critical angle just before failure due to friction between particles",
        },
        "soil__mode_total_cohesion": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "Pa or kg/m-s2",
            "mapping": "node",
            "doc": "mode of combined root and soil cohesion at node",
        },
        "soil__saturated_hydraulic_conductivity": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "m/day",
            "mapping": "node",
            "doc": "mode rate of water transmitted through soil - provided if transmissivity "
            "is NOT provided to calculate tranmissivity with soil depth",
        },
        "bedrock__elevation": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "m",
            "mapping": "node",
            "doc": "elevation of the bedrock surface",
        },
        "mass__wasting_id": {
            "dtype": int,
            "intent": "in",
            "optional": True,
            "units": "-",
            "mapping": "node",
            "doc": "integer or float id of each mass wasting area is assigned"
            "                 to all nodes representing the mass wasting area.",
        },
        "landslide__factor_of_safety": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "-",
            "mapping": "node",
            "doc": "infinite-slope factor of safety with the forces of the block rule "
            "(static friction decayed by the absorbed water, cohesion, water weight)",
        },
        "landslide__unstable_mask": {
            "dtype": bool,
            "intent": "out",
            "optional": False,
            "units": "-",
            "mapping": "node",
            "doc": "node carries blocks of an active unstable patch",
        },
        "landslide__failed": {
            "dtype": bool,
            "intent": "out",
            "optional": False,
            "units": "-",
            "mapping": "node",
            "doc": "soil of the node moved farther than the failure displacement",
        },
        "landslide__displacement": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "mean horizontal displacement of the blocks that started at the node",
        },
        "landslide__trigger_time": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "s",
            "mapping": "node",
            "doc": "model time at which the first block of the node moved (NaN: never)",
        },
        "landslide__erosion": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Total erosion caused by landsliding ",
        },
        "landslide__deposition": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Total deposition of derived sediment",
        },
        "landslide__cumulative_erosion": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "net soil depth removed by landslides since the component was made",
        },
        "landslide__cumulative_deposition": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "net soil depth deposited by landslides since the component was made",
        },
        "soil_water__depth": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "depth of water held by the soil per unit horizontal area, unsaturated "
            "and saturated zones together",
        },
        "soil__relative_wetness": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "-",
            "mapping": "node",
            "doc": "thickness of the perched water table over the soil depth (TOPMODEL "
            "wetness, 0 to 1)",
        },
    }

    def __init__(
        self,
        grid,
        *,
        friction_angle_deg=32.0,
        cohesion_pa=2000.0,
        soil_density=1800.0,
        wet_friction_ratio=0.8,
        dynamic_friction_ratio=0.85,
        wetting_depth_m=0.05,
        youngs_modulus_pa=5e6,
        tensile_strength_pa=2000.0,
        damping_per_s=0.1,
        v_threshold_m_per_s=0.01,
        blocks_per_cell=1,
        seed_fs=1.0,
        halo_cells=1,
        failure_displacement_m=0.5,
        md_dt_s=None,
        update_topography=None,
        release="both",
        rheology="voellmy",
        voellmy_mu=0.1,
        voellmy_xi_m_per_s2=500.0,
        min_soil_depth_m=0.1,
        entrainment=False,
        contact_damping_ratio=0.35,
        hydrology="topmodel",
        porosity=sw.POROSITY,
        conductivity_m_per_s=sw.CONDUCTIVITY_M_PER_S,
        antecedent_recharge_mm_per_day=0.0,
        flow_director="MFD",
        hydrology_substep_s=3600.0,
        seed=None,
        client=None,
    ):
        """Check the grid and the options, create the output fields, write the FS.

        The parameters are those of the class (see its docstring).
        """
        if not isinstance(grid, RasterModelGrid):
            raise ValueError(
                f"MDShallowLandslider needs a RasterModelGrid, got {type(grid).__name__}"
            )
        options = {
            k: v
            for k, v in locals().items()
            if k not in ("self", "grid", "seed", "client", "__class__")
        }
        has_bedrock = "bedrock__elevation" in grid.at_node
        if update_topography is None:
            options["update_topography"] = has_bedrock
        elif has_bedrock and not update_topography:
            warnings.warn(
                "MDShallowLandslider: update_topography=False on a grid with "
                "bedrock__elevation: soil models that rebuild soil__depth from the elevation "
                "and the bedrock (DepthDependentDiffuser) will put back the soil the slides "
                "moved. Leave update_topography unset (True with bedrock) to keep "
                "topographic__elevation = bedrock__elevation + soil__depth.",
                UserWarning,
                stacklevel=2,
            )
        self._options = SliderOptions(**options)
        if seed is not None:
            warnings.warn(
                "MDShallowLandslider: `seed` is deprecated and has no effect (the "
                "grid component draws no random numbers)",
                FutureWarning,
                stacklevel=2,
            )
        super().__init__(grid)
        # the checks of run_one_step, before anything is written: a grid it would refuse is
        # refused here, with the same message, and left as it was
        self._infiltration_last = None
        self._warned: set[str] = set()
        self._cost_warned_ratio = 0.0  # BurstCostWarning: the ratio last warned of
        self._check_inputs()
        self._md_dt_s = self._stable_md_dt()  # a given step beyond the bonds' limit raises
        from .ensemble import _client

        self._client = _client(client)[0]
        self._start_output_fields()
        n = grid.number_of_nodes
        self._time_s = 0.0
        self._water_m = np.zeros(n)  # water the soil holds per node (m)
        self._unsaturated_m = np.zeros(n)  # hydrology="topmodel": its two stores (m)
        self._saturated_m = np.zeros(n)
        self._water_balance = sw.WaterBalance()
        self._routing = None  # sw.Routing, and the elevation it was made on
        self._routing_elevation = None
        self._ledger = SoilLedger.start(grid.at_node["soil__depth"])
        self._sources_done = False
        self._released = np.zeros(n, dtype=bool)  # mapped sources, released
        self._patches: list[pt.Patch] = []
        self._n_patches_made = 0
        self._warn_if_fields_override()
        self._warn_if_units_look_wrong()
        if not math.isclose(grid.dx, grid.dy, rel_tol=1e-9):
            warnings.warn(
                f"MDShallowLandslider: cells of {grid.dx:g} x {grid.dy:g} m: the component "
                "assumes square cells, and blocks along the longer side are neither bonded "
                f"nor in contact until they come within {min(grid.dx, grid.dy):g} m / "
                "blocks_per_cell (docs/component.md, limitations); resample to square cells",
                UserWarning,
                stacklevel=2,
            )
        self._start_antecedent_water()
        self._write_factor_of_safety()
        self._write_water()
        self._warn_if_unstable_at_start()
        self._slope_last = self._slope_field_and_gradient()  # the stale-slope warning's
        self._warn_if_slope_looks_like_radians(self._slope_last)
        self._status_last = np.array(grid.status_at_node)  # to see changes between steps

    # ----------------------------------------------------------- properties

    @property
    def options(self) -> SliderOptions:
        """The component's options (frozen)."""
        return self._options

    @property
    def _opts(self) -> dict:
        return asdict(self._options)

    @property
    def exported_volume(self) -> float:
        """Soil volume (m3) carried off the grid through its outlets so far."""
        cell = self._grid.dx * self._grid.dy
        terrain = self._terrain()
        exported = self._ledger.carried(self._patches, terrain, cell)[2]
        return self._ledger.exported_dissolved_m3 + exported

    @property
    def external_soil_volume(self) -> float:
        """Net soil volume (m3) that other components or the user put into ``soil__depth``.

        Positive where they added soil, negative where they removed it, since the component
        was made, including a change made since the last step (taken in at the next one).
        Such a change is not landslide erosion or deposition: it is booked apart
        (:mod:`landlab_mdslide.ledger`), and a removal from a node whose soil blocks carry
        thins those blocks, so that at any time ``sum(soil__depth) dx dy + exported_volume -
        external_soil_volume`` is the soil volume at the start, to round-off.
        """
        cell = self._grid.dx * self._grid.dy
        ledger = self._ledger
        pending = ledger.pending_m3(self._grid.at_node["soil__depth"], cell)
        return float(ledger.external_change_m.sum() * cell) + pending

    @property
    def entrained_volume(self) -> float:
        """Soil volume (m3) that moving blocks mobilised outside the released areas."""
        return self._ledger.entrained_m3

    @property
    def n_active_patches(self) -> int:
        """Patches whose blocks are still on the move or waiting to trigger."""
        return len(self._patches)

    @property
    def n_blocks(self) -> int:
        """Blocks in the active patches."""
        return sum(p.model.n_blocks for p in self._patches)

    @property
    def md_dt_s(self) -> float:
        """The block-model step (s) of every patch."""
        return self._md_dt_s

    @property
    def time(self) -> float:
        """Model time (s) since the component was made."""
        return self._time_s

    @property
    def drainage_area(self) -> np.ndarray:
        """Drainage area (m2) of each node in the flow routing the soil water follows."""
        return self._routing_now().drainage_area.copy()

    @property
    def water_balance(self) -> dict:
        """Soil water volumes (m3) since the component was made.

        A dict: ``in`` (rain or infiltration on core nodes), ``outflow`` (saturated flow out
        through the outlets), ``runoff`` (water that found no pore space: saturation excess,
        and the water of soil that slides took away), and ``stored`` now (``stored_start``
        when made). ``stored - stored_start = in - outflow - runoff`` to round-off.
        """
        cell = self._grid.dx * self._grid.dy
        b = self._water_balance
        core = self._grid.core_nodes
        return {
            "in": b.in_m3,
            "outflow": b.outflow_m3,
            "runoff": b.runoff_m3,
            "stored": float(self._water_m[core].sum() * cell),
            "stored_start": b.stored_start_m3,
        }

    # ------------------------------------------------------------------ run

    def run_one_step(self, dt):
        """Advance by ``dt`` seconds: wet and drain, screen, release, slide, write back.

        All or nothing: the inputs and the fields the step writes are checked before
        anything changes (a ``ValueError`` or ``FieldError`` naming the field), and an error
        raised later in the step (a burst that fails, an interrupt) puts the grid fields the
        step writes and the component's clock, water, ledger and patches back as they were
        before the call, then propagates.

        Soil that other components changed since the last step is taken in first
        (:meth:`_take_in_soil`): removed soil stays removed, also where blocks carried it.

        Parameters
        ----------
        dt : float
            Duration of the step (s, > 0); numpy scalars are accepted.
        """
        if isinstance(dt, bool | np.bool_) or not (
            isinstance(dt, int | float | np.integer | np.floating) and math.isfinite(dt) and dt > 0
        ):
            raise ValueError(f"dt must be a finite number of seconds > 0, got {dt!r}")
        dt = float(dt)
        self._check_inputs(step=True)  # nothing changes before the inputs are known to be good
        saved = self._save_step_state()
        try:
            self._warn_if_fields_override()
            self._warn_if_no_water()
            self._step(dt)
        except BaseException:
            self._restore_step_state(saved)
            raise

    def _step(self, dt):
        rate = self._water_rate(dt)
        depth = self._grid.at_node["soil__depth"]
        # on the statuses of the last step: a removal where nodes were closed since comes out
        # of the blocks standing there, as it would have before
        self._take_in_soil(depth, self._status_last)
        if not np.array_equal(self._grid.status_at_node, self._status_last):
            self._follow_status_change()
        self._warn_if_slope_field_is_stale()
        self._infiltration_last = self._infiltration_now()
        slide_change_before = self._ledger.slide_change_m.copy()
        start_s = self._time_s
        for end_s in self._substep_ends(start_s, dt):
            self._substep(rate, end_s - self._time_s, end_s)
        self._write_step_change(slide_change_before)

    def _substep_ends(self, start_s, dt):
        """Return the clock at the end of each sub-step of a step (``hydrology_substep_s``)."""
        first = self._options.hydrology_substep_s
        if self._options.hydrology != "topmodel" or first is None:
            return [start_s + dt]
        ends, done, length = [], 0.0, first
        while done + length < dt:
            done += length
            ends.append(start_s + done)
            length *= 2.0
        return [*ends, start_s + dt]

    def _write_step_change(self, slide_change_before):
        """Erosion and deposition over the whole step, its sub-steps together.

        As BedrockLandslider's ``landslide__erosion`` and ``landslide__deposition``.
        """
        at = self._grid.at_node
        step_change = self._ledger.slide_change_m - slide_change_before
        at["landslide__erosion"][:] = np.maximum(-step_change, 0.0)
        at["landslide__deposition"][:] = np.maximum(step_change, 0.0)

    def _substep(self, rate, dt, end_s):
        """Drain ``dt`` seconds at ``rate``, screen, release, slide to ``end_s``, write back."""
        o = self._options
        depth = self._grid.at_node["soil__depth"]
        if o.hydrology == "paper":
            water_end = self._water_m + rate * dt
            block_rate = rate
            core = self._grid.core_nodes
            cell = self._grid.dx * self._grid.dy
            self._water_balance.in_m3 += float(rate[core].sum() * dt * cell)
        else:
            self._drain(rate, dt, depth)
            water_end = self._water_m
            block_rate = np.zeros_like(rate)
            self._soak_patches()
        if not self._sources_done:
            if o.release in ("sources", "both"):
                self._release_sources()
            self._sources_done = True
        if o.release in ("unstable", "both"):
            fs_end = self._fs(water_end, self._ledger.base_m)
            self._seed_unstable(fs_end < o.seed_fs)
        self._advance_patches(block_rate, end_s, dt)
        self._water_m = water_end
        self._time_s = end_s
        self._write_back()
        self._dissolve_rested()
        self._write_water()

    #: component state a step does not change, or only replaces (never mutates in place)
    _STEP_SHARED = (
        "_grid",
        "_client",
        "_options",
        "_routing",
        "_routing_elevation",
        "_slope_last",
    )

    def _written_fields(self):
        """Names of the grid fields a step writes (at node)."""
        names = ["soil__depth", *self._output_names()]
        if self._options.update_topography:
            names.append("topographic__elevation")
        return names

    def _save_step_state(self):
        """Copy what a step may change: the fields it writes, the component's own state."""
        at = self._grid.at_node
        fields = {name: at[name].copy() for name in self._written_fields()}
        state = {k: v for k, v in vars(self).items() if k not in self._STEP_SHARED}
        shared = {k: v for k, v in vars(self).items() if k in self._STEP_SHARED}
        return fields, copy.deepcopy(state), shared

    def _restore_step_state(self, saved):
        """Put the grid fields and the component back as :meth:`_save_step_state` found them.

        The fields are written in place (their arrays stay the grid's, and the user's).
        """
        fields, state, shared = saved
        at = self._grid.at_node
        for name, values in fields.items():
            if name in at and at[name].shape == values.shape and at[name].flags.writeable:
                at[name][...] = values
        for name in [k for k in vars(self) if k not in state and k not in shared]:
            delattr(self, name)  # made by the failed step
        vars(self).update(state)
        vars(self).update(shared)

    # ------------------------------------------------------- external soil

    def _take_in_soil(self, depth, status=None):
        """Take in what other components did to ``soil__depth`` since the last write-back.

        The change goes to the ledger as an external change (not landslide erosion or
        deposition). Where a removal exceeds the soil the grid holds outside blocks, the rest
        comes out of the blocks standing on the node, all of them by the same fraction of
        their soil: the slide sets that part down there first (booked as a dissolved
        patch's: the slide's erosion at their origin, its deposition here) and the other
        component then takes it from the grid. Blocks left with no soil are taken out of
        their patch; the others are thinned (mass, drag and bond thickness with their soil),
        so ``soil__depth`` never goes negative.
        """
        ledger = self._ledger
        cell = self._grid.dx * self._grid.dy
        short = ledger.shortfall(depth)
        if self._patches and short.any():
            terrain = self._terrain(status)
            arrived = ledger.carried(self._patches, terrain, cell)[0]
            share = np.zeros_like(arrived)
            np.divide(short, arrived, out=share, where=(arrived > 0) & (short > 0))
            share[(arrived > 0) & (short > 0) & (np.asarray(depth) <= 0)] = 1.0
            share = np.minimum(share, 1.0)
            share[share > 1.0 - 1e-12] = 1.0  # nothing left to speak of: the whole block
            for patch in list(self._patches):
                under = patch.nodes_under(terrain)
                on = (under >= 0) & (terrain.kind[np.maximum(under, 0)] == cp.GROUND)
                taken = np.zeros(patch.model.n_blocks)
                taken[on] = share[under[on]]
                if taken.any():
                    self._thin_blocks(patch, taken, under)
        ledger.take_in(depth, cell)

    def _thin_blocks(self, patch, share, under):
        """Take the fraction ``share`` of each block's soil out of ``patch`` (set down first).

        Blocks whose whole soil is taken leave the patch (their motion recorded, as blocks
        that leave through an outlet); the others keep ``1 - share`` of their soil, mass,
        drag and bond thickness (their Voellmy drag, inverse to the thickness, grows).
        """
        cell = self._grid.dx * self._grid.dy
        taken = share > 0
        self._ledger.set_down(
            patch, taken, under[taken], patch.volume_m3[taken] * share[taken], cell
        )
        thin = taken & (share < 1.0)
        if thin.any():
            keep = 1.0 - share[thin]
            patch.volume_m3[thin] *= keep
            patch.model.thin_blocks(thin, keep)
        gone = share >= 1.0
        if gone.any():
            self._take_out(patch, gone)

    # -------------------------------------------------------------- inputs

    def _field(self, name):
        return self._grid.at_node[name] if name in self._grid.at_node else None

    def _check_inputs(self, step=False):
        """Refuse fields the component cannot use, before it changes anything.

        The constructor and :meth:`run_one_step` (``step=True``) both call it: input fields
        of a wrong dtype, with non-finite or out-of-range values, nodata markers on open
        nodes, rain at another location than node or grid, a cumulative infiltration that
        fell; fields the component writes that are read-only; and output fields already on
        the grid with another dtype or shape than they are declared with, or, at a step,
        missing (:meth:`_check_output_fields`). Raises :class:`ValueError` or
        :class:`~landlab.FieldError` naming the field and the bad value.

        NaN, inf and negative values are refused always; a value outside a soil's range
        (a density of 0) at a step that reads the field, and at construction only on the
        nodes where the constructor reads it (:data:`_VALUE_RULES`): the component builds
        on all-zero inputs, as Landlab's component check asks.
        """
        grid = self._grid
        self._check_output_fields(required=step)
        for name in _INOUT_FLOATS:
            values = self._field(name)
            writes = name == "soil__depth" or self._options.update_topography
            if values is not None and writes and not values.flags.writeable:
                raise FieldError(_read_only(name, self._name))
        open_nodes = grid.status_at_node != grid.BC_NODE_IS_CLOSED
        for name in _INOUT_FLOATS + _IN_FLOATS:
            values = self._field(name)
            if values is None:
                continue
            if name in _INOUT_FLOATS and values.dtype != np.float64:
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
        z = grid.at_node["topographic__elevation"]
        nodata = open_nodes & (np.isin(z, _NODATA_MARKERS) | (z < -1e30))
        if nodata.any():
            k = int(np.flatnonzero(nodata)[0])
            raise ValueError(
                f"topographic__elevation holds the nodata marker {z[k].item()!r} at open "
                f"node {k} "
                f"({int(nodata.sum())} nodes): close them first, e.g. "
                f"grid.set_nodata_nodes_to_closed(z, {z[k].item()!r})"
            )
        soil = np.asarray(grid.at_node["soil__depth"]) > 0
        for name, (ok, rule, read_at_step, read_at_start) in _VALUE_RULES.items():
            values = self._field(name)
            if values is None:
                continue
            read = read_at_step if step else read_at_start
            read_at = (True if step else soil) if read is None or read(self._options) else False
            bad = ~ok(values) & ((values < 0) | read_at)
            if bad.any():
                k = int(np.flatnonzero(bad)[0])
                raise ValueError(f"{name} {rule}: value {values[k].item()!r} at node {k}")
        self._check_units()
        self._check_mass_wasting_id()
        self._rain_m_per_s()  # where the rain is, and that it is good
        infiltration = self._field("soil_water_infiltration__depth")
        if infiltration is not None and self._infiltration_last is not None:
            fell = infiltration < self._infiltration_last
            if fell.any():
                k = int(np.flatnonzero(fell)[0])
                raise ValueError(
                    "soil_water_infiltration__depth is cumulative and must not decrease: "
                    f"{infiltration[k].item()!r} at node {k} after "
                    f"{self._infiltration_last[k].item()!r} "
                    "at the last step"
                )

    def _check_units(self):
        """Refuse an input field whose units attribute names other units than its declared ones.

        The component reads each field in its declared units (``rainfall__flux`` in mm/hr,
        ``soil__saturated_hydraulic_conductivity`` in m/day, ...): a field added with
        ``units="m/s"`` would be read wrong by orders of magnitude. Fields whose units are
        left unsaid pass.
        """
        grid = self._grid
        for name, info in self._info.items():
            if "in" not in info["intent"]:
                continue
            for at in ("node", "grid"):
                if name not in grid[at]:
                    continue
                units = str(grid.field_units(name, at=at))
                said = units.strip().lower().replace(" ", "")
                if said in _UNSAID_UNITS or "[" in said:
                    continue
                declared = info["units"]
                if said not in _UNIT_SPELLINGS.get(declared, (declared.lower(),)):
                    raise ValueError(
                        f"{name} at {at} has units {units!r}, but the component reads it in "
                        f"{declared!r}: convert its values, or add it without units"
                    )

    def _output_names(self):
        return tuple(name for name, info in self._info.items() if info["intent"] == "out")

    def _check_output_fields(self, required=False):
        """Refuse output fields on the grid that the component cannot write as declared.

        An output field must have the dtype of ``_info`` (float64 for the float fields,
        bool for the masks), one value per node, and be writeable: an int factor of safety
        would truncate, an int trigger time could not hold NaN (never), a float
        ``landslide__failed`` could not be or-ed into. With ``required`` (at a step: the
        constructor made them all) every output must be on the grid.
        """
        n = self._grid.number_of_nodes
        for name in self._output_names():
            values = self._field(name)
            if values is None:
                if required:
                    declared = np.dtype(self._info[name]["dtype"])
                    raise FieldError(
                        f"{name} is an output of {self._name} and is not on the grid (removed "
                        f"since the component was made?): add it back, e.g. "
                        f"grid.add_zeros({name!r}, at='node', dtype={declared.name})"
                    )
                continue
            declared = np.dtype(self._info[name]["dtype"])
            if values.dtype != declared:
                raise FieldError(
                    f"{name} is an output of {self._name}, declared {declared}, and the grid "
                    f"holds it as {values.dtype}: remove it (grid.at_node.pop({name!r})) or "
                    f"add it with dtype={declared.name}"
                )
            if values.shape != (n,):
                raise FieldError(
                    f"{name} is an output of {self._name} and must hold one value per node "
                    f"(shape ({n},)), got shape {values.shape}"
                )
            if not values.flags.writeable:
                raise FieldError(_read_only(name, self._name))

    def _start_output_fields(self):
        """Create the output fields, or reset those already there to the start values.

        Stale values (an earlier run, another component) would otherwise leak in: a zero
        ``landslide__trigger_time`` reads as "triggered at t = 0", a NaN displacement never
        counts as failed. Start values: ``landslide__trigger_time`` NaN (never), every other
        output 0 (False for the masks); the factor of safety and the soil water are written
        next. Input fields are not touched.
        """
        self.initialize_output_fields()
        at = self._grid.at_node
        for name in self._output_names():
            at[name].fill(_OUTPUT_START.get(name, 0))

    def _check_mass_wasting_id(self):
        ids = self._field("mass__wasting_id")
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

    def _rain_m_per_s(self):
        """Rain (m/s) per node from ``rainfall__flux`` at node or at grid; None without."""
        grid = self._grid
        elsewhere = [
            at
            for at in ("link", "patch", "corner", "face", "cell")
            if "rainfall__flux" in grid[at]
        ]
        if elsewhere:
            raise FieldError(f"rainfall__flux must be at node or at grid, found at {elsewhere[0]}")
        at_grid = "rainfall__flux" in grid.at_grid
        if at_grid and "rainfall__flux" in grid.at_node:
            if "rainfall__flux at grid" not in self._warned:
                self._warned.add("rainfall__flux at grid")
                warnings.warn(
                    "MDShallowLandslider: rainfall__flux is both at node and at "
                    "grid; the node field is used",
                    UserWarning,
                    stacklevel=4,
                )
            at_grid = False
        if not at_grid:
            rain = self._field("rainfall__flux")
            return None if rain is None else np.asarray(rain, dtype=float) * _MM_PER_HR
        value = np.asarray(grid.at_grid["rainfall__flux"], dtype=float)
        if value.size != 1 or not np.isfinite(value).all() or value.ravel()[0] < 0:
            raise ValueError(
                f"rainfall__flux at grid must be one finite value >= 0 (mm/hr), "
                f"got {grid.at_grid['rainfall__flux']!r}"
            )
        return np.full(grid.number_of_nodes, float(value.ravel()[0]) * _MM_PER_HR)

    def _valid(self):
        """Nodes that count for gradients: not closed, elevation finite."""
        return valid_nodes(self._grid)

    def _node_param(self, name, default):
        values = self._field(name)
        if values is None:
            return np.full(self._grid.number_of_nodes, float(default))
        return np.asarray(values, dtype=float)

    def _conductivity(self):
        """Saturated hydraulic conductivity (m/s) per node."""
        field = self._field("soil__saturated_hydraulic_conductivity")
        if field is None:
            return np.full(self._grid.number_of_nodes, self._options.conductivity_m_per_s)
        return np.asarray(field, dtype=float) * _M_PER_DAY

    def _warn_if_fields_override(self):
        """Warn once per field that replaces a keyword of the same quantity, with other values.

        A field whose values are the keyword's is used silently.
        """
        core = self._grid.core_nodes
        for name, (keyword, factor) in _FIELD_FOR_KEYWORD.items():
            values = self._field(name)
            if values is None or name in self._warned:
                continue
            keyword_value = getattr(self._options, keyword)
            raw = np.asarray(values, dtype=float)[core]
            if np.allclose(raw * factor, keyword_value, rtol=1e-12, atol=0.0):
                continue
            self._warned.add(name)
            units = self._info[name]["units"]
            converted = "" if factor == 1.0 else f", {raw[0] * factor:g} in the keyword's units"
            warnings.warn(
                f"MDShallowLandslider: the grid field {name} (e.g. {raw[0]:g} {units} at "
                f"node {int(core[0])}{converted}) is used instead of "
                f"{keyword}={keyword_value!r}; remove the field to use the keyword",
                UserWarning,
                stacklevel=3,
            )

    def _warn_if_units_look_wrong(self):
        """Warn of a friction angle or cohesion whose values look like radians or kPa.

        Both pass the checks of valid values (any angle in [0, 90) degrees, any cohesion >= 0),
        but a friction angle below pi/2 degrees at every core node is no soil's, and neither
        is a cohesion below 50 Pa that is not 0 everywhere (:data:`_LOOKS_LIKE_OTHER_UNITS`).
        """
        core = self._grid.core_nodes
        for name, (bound, units, other, factor) in _LOOKS_LIKE_OTHER_UNITS.items():
            keyword = _FIELD_FOR_KEYWORD[name][0]
            values = self._node_param(name, getattr(self._options, keyword))[core]
            high = float(values.max(initial=0.0))
            if not 0.0 < high < bound:
                continue
            if name in self._grid.at_node:
                said = f"the grid field {name} is at most {high:g} at every core node"
            else:
                said = f"{keyword}={high:g}"
            warnings.warn(
                f"MDShallowLandslider: {said}, which looks like {other}; it is read in "
                f"{units}: {high:g} {other} would be {high * factor:.4g} {units}",
                UserWarning,
                stacklevel=3,
            )

    def _warn_if_no_water(self):
        """Warn once when no field brings water in and failures are to come from water.

        Without ``rainfall__flux`` (at node or grid) and ``soil_water_infiltration__depth`` the
        soil only drains: a dry run may be meant (``release="sources"`` needs no water), but a
        rain field added under another name, or later, is a common slip; fields whose names
        are close to the two are named.
        """
        grid = self._grid
        if "no water" in self._warned or self._options.release == "sources":
            return
        names = ("rainfall__flux", "soil_water_infiltration__depth")
        if "rainfall__flux" in grid.at_grid or any(name in grid.at_node for name in names):
            return
        self._warned.add("no water")
        present = [*grid.at_node.keys(), *grid.at_grid.keys()]
        alike = sorted({m for n in names for m in difflib.get_close_matches(n, present, 3, 0.75)})
        hint = f" (the grid has {', '.join(alike)}: misspelt?)" if alike else ""
        warnings.warn(
            "MDShallowLandslider: no rainfall__flux (at node or grid) and no "
            f"soil_water_infiltration__depth on the grid{hint}: no water enters the soil, "
            "which only drains, in this step and until one is added",
            UserWarning,
            stacklevel=3,
        )

    def _infiltration_now(self):
        infiltration = self._field("soil_water_infiltration__depth")
        return None if infiltration is None else np.asarray(infiltration, dtype=float).copy()

    def _water_rate(self, dt):
        """Water absorbed per second at each node during this step (m/s)."""
        infiltration = self._field("soil_water_infiltration__depth")
        if infiltration is not None:
            last = (
                np.zeros(infiltration.shape)
                if self._infiltration_last is None
                else self._infiltration_last
            )
            return (np.asarray(infiltration, dtype=float) - last) / dt
        rain = self._rain_m_per_s()
        return np.zeros(self._grid.number_of_nodes) if rain is None else rain

    # ----------------------------------------------------------- soil water

    def _routing_now(self):
        """Return the flow routing of the saturated flow.

        FlowAccumulator's fields when the grid has them, else a private MFD one on the ground
        under the active slides (as :meth:`_gradient`), made again when that ground changed:
        with ``update_topography`` a moving slide changes the surface every step, the ground
        only when its patch dissolves.
        """
        grid = self._grid
        names = ("flow__receiver_node", "flow__upstream_node_order", "drainage_area")
        if all(name in grid.at_node for name in names):
            return sw.routing_of(grid)
        valid = self._valid()
        z = self._ground_elevation()
        z = np.where(valid, z, np.max(z[valid]) + 1.0 if valid.any() else 0.0)
        if self._routing is None or not np.array_equal(z, self._routing_elevation):
            self._routing = sw.routing_of(
                grid, elevation=z, flow_director=self._options.flow_director
            )
            self._routing_elevation = z
        return self._routing

    def _hydraulics(self, depth_m):
        """Routing, conductivity and outflow coefficient for soil of ``depth_m``."""
        o, grid = self._options, self._grid
        routing = self._routing_now()
        conductivity = self._conductivity()
        slope = self._slope_and_direction()[0]
        coefficient = (
            sw.outflow_coefficient_per_s(
                slope, o.porosity, conductivity, grid.dx, grid.dx * grid.dy
            )
            * routing.core
        )
        return routing, conductivity, coefficient

    def _drain(self, rate_m_per_s, dt, depth_m):
        """Advance the soil water by ``dt`` (``hydrology="topmodel"``)."""
        o, grid = self._options, self._grid
        cell = grid.dx * grid.dy
        if not (rate_m_per_s.any() or self._unsaturated_m.any() or self._saturated_m.any()):
            return  # dry soil, no rain: nothing to drain (and no routing to make)
        routing, conductivity, coefficient = self._hydraulics(depth_m)
        u, s, runoff, outflow = sw.drain(
            self._unsaturated_m,
            self._saturated_m,
            rate_m_per_s,
            dt,
            depth_m=depth_m,
            porosity=o.porosity,
            conductivity_m_per_s=conductivity,
            routing=routing,
            coefficient_per_s=coefficient,
            area_m2=cell,
        )
        balance = self._water_balance
        balance.in_m3 += float(rate_m_per_s[routing.core].sum() * dt * cell)
        balance.outflow_m3 += outflow
        balance.runoff_m3 += float(runoff[routing.core].sum() * cell)
        self._unsaturated_m, self._saturated_m = u, s
        self._water_m = u + s

    def _start_antecedent_water(self):
        """Start the soil water at the steady state of the antecedent recharge (TOPMODEL).

        The recharge is ``antecedent_recharge_mm_per_day``; with ``hydrology="paper"`` or no
        recharge nothing is done.
        """
        o, grid = self._options, self._grid
        if o.hydrology == "paper" or o.antecedent_recharge_mm_per_day == 0:
            return
        recharge = o.antecedent_recharge_mm_per_day * 1e-3 * _M_PER_DAY
        depth = np.asarray(grid.at_node["soil__depth"], dtype=float)
        routing, conductivity, _ = self._hydraulics(depth)
        slope = self._slope_and_direction()[0]
        wetness = sw.steady_state_wetness(
            recharge, routing.drainage_area, grid.dx, conductivity * depth, slope
        )
        capacity = o.porosity * depth
        # the water table first, the unsaturated water in the pore space above it, as in a
        # step (sw.drain): a node the recharge saturates has its table at the surface
        s = np.minimum(wetness * capacity, capacity)
        u = np.minimum(
            recharge * sw.drainage_time_s(depth, o.porosity, conductivity), capacity - s
        )
        self._unsaturated_m = np.where(routing.core, u, 0.0)
        self._saturated_m = np.where(routing.core, s, 0.0)
        self._water_m = self._unsaturated_m + self._saturated_m
        self._water_balance.stored_start_m3 = float(
            self._water_m[routing.core].sum() * grid.dx * grid.dy
        )

    def _pore_water_m(self, depth_m=None, water_m=None):
        """Thickness of the perched water table ``h_w = s / n`` (m).

        At most the soil ``depth_m`` (default ``soil__depth``); 0 where the soil holds no
        water (``water_m``) and with ``hydrology="paper"``.
        """
        if self._options.hydrology == "paper":
            return np.zeros(self._grid.number_of_nodes)
        depth = self._grid.at_node["soil__depth"] if depth_m is None else depth_m
        pore = np.minimum(self._saturated_m / self._options.porosity, depth)
        return pore if water_m is None else np.where(np.asarray(water_m) > 0, pore, 0.0)

    def _write_water(self):
        at = self._grid.at_node
        at["soil_water__depth"][:] = self._water_m
        depth = at["soil__depth"]
        wetness = np.zeros(self._grid.number_of_nodes)
        np.divide(self._pore_water_m(), depth, out=wetness, where=depth > 0)
        at["soil__relative_wetness"][:] = wetness

    def _soak_patches(self):
        """Bring every active patch up to the ground and the soil water of now.

        Every active patch stands on the ground's friction of now, and its blocks that never
        moved hold their node's water now (the water table rose or fell).
        """
        if not self._patches:
            return
        terrain = self._terrain()
        for patch in self._patches:
            pt.grow(patch, terrain, patch.window)
            pt.soak(patch, self._water_m)

    def _lightest_density(self):
        """Return the lowest soil density (kg/m3) of the core nodes, where blocks are seeded."""
        o = self._options
        density = self._node_param("soil__density", o.soil_density)[self._grid.core_nodes]
        density = density[np.isfinite(density) & (density > 0)]
        return float(density.min()) if density.size else o.soil_density

    def _md_dt_limit(self):
        """Return the largest block-model step the bonds of a patch on flat ground allow (s).

        :meth:`BlockModel.stable_dt <landlab_mdslide.md.BlockModel.stable_dt>`'s bound
        ``2 / sqrt(2 max_i sum_j k_ij / m_i)`` with the blocks :mod:`.patches` seeds: bond
        stiffness ``k_ij = E R s_ij / R_ij`` (stiffness ``E R``, exponent 1, ``s_ij`` the
        thinner soil thickness ``h cos(alpha)``) and mass ``m_i = rho_i h_i A``, ``A = dx dy
        / n^2``. The depth cancels: ``sum_j k_ij / m_i <= E cos(alpha) / (rho_i A) sum_j R /
        R_ij``, largest for the lightest soil on flat ground, where an interior block of a
        patch reaches it (on square cells no slope is stiffer, its bonds being longer along
        the plane). A step at or above it blows up on flat ground; a stiffer geometry (a
        ``topographic__slope`` field far from the surface's gradient, contacts made later)
        is caught by the block model when the patch is seeded, before the grid changes.
        """
        o, grid = self._options, self._grid
        area = grid.dx * grid.dy / o.blocks_per_cell**2
        bonds = _flat_lattice_bond_sum(grid.dx, grid.dy, o.blocks_per_cell)
        omega2 = 2.0 * o.youngs_modulus_pa * bonds / (self._lightest_density() * area)
        return 2.0 / math.sqrt(omega2)

    def _stable_md_dt(self):
        """Return the block-model step: the given ``md_dt_s``, checked, or the automatic one.

        The automatic step ``min(0.05, 0.05 sqrt(rho_min A / E))`` is about a tenth of
        :meth:`_md_dt_limit` on square cells. A given step at or above that limit raises
        :class:`ValueError`.
        """
        o = self._options
        if o.md_dt_s is not None:
            limit = self._md_dt_limit()
            if not o.md_dt_s < limit:
                raise ValueError(
                    f"md_dt_s = {o.md_dt_s!r} is beyond the stability limit {limit:.4g} s of "
                    f"the block bonds (youngs_modulus_pa = {o.youngs_modulus_pa!r}, lightest "
                    f"soil density {self._lightest_density():.4g} kg/m3, "
                    f"blocks_per_cell = {o.blocks_per_cell}, cells {self._grid.dx:g} x "
                    f"{self._grid.dy:g} m): the block model would blow up; use "
                    f"md_dt_s < {limit:.4g}, leave it unset (automatic), or a lower "
                    "youngs_modulus_pa"
                )
            return o.md_dt_s
        area = self._grid.dx * self._grid.dy / o.blocks_per_cell**2
        rho_min = self._lightest_density()
        return min(0.05, 0.05 * math.sqrt(rho_min * area / o.youngs_modulus_pa))

    # ---------------------------------------------------------------- screen

    def _gradient(self):
        """Gradient of the ground the blocks slide on.

        The surface less the soil that the active patches' blocks carry (with
        ``update_topography`` that soil is in the elevation, and a moving slide must not
        slide down its own front).
        """
        grid = self._grid
        valid = self._valid()
        z = np.where(valid, self._ground_elevation(), 0.0)
        return cp.surface_gradient(grid.shape, grid.dx, grid.dy, z, valid)

    def _ground_elevation(self):
        """Return the elevation of the ground under the active slides (m).

        The surface less the soil the active patches carry, when that soil is in the surface
        (``update_topography``).
        """
        z = self._grid.at_node["topographic__elevation"]
        if self._options.update_topography:
            ledger = self._ledger
            z = z - (ledger.slide_change_m - ledger.dissolved_change_m)
        return z

    def _slope_and_direction(self):
        dzdx, dzdy = self._gradient()
        slope = self._field("topographic__slope")
        grad = np.hypot(dzdx, dzdy)
        if slope is None:
            slope = grad
        with np.errstate(invalid="ignore", divide="ignore"):
            down_x = np.where(grad > 0, -dzdx / grad, 1.0)
            down_y = np.where(grad > 0, -dzdy / grad, 0.0)
        return slope, down_x, down_y, dzdx, dzdy

    def _slope_field_and_gradient(self):
        """Return the given ``topographic__slope`` and the surface's gradient (None: no field)."""
        given = self._field("topographic__slope")
        if given is None:
            return None
        dzdx, dzdy = self._gradient()
        return np.array(given, dtype=float), np.hypot(dzdx, dzdy)

    def _warn_if_slope_looks_like_radians(self, slope_and_gradient):
        """Warn once of a ``topographic__slope`` that holds angles in radians, not tangents.

        Landlab's ``calc_slope_at_node`` returns the angle; read as a tangent it makes every
        slope gentler (30 degrees would be 27.6), and a storm that fails hundreds of nodes
        fails none (:func:`~landlab_mdslide.terrain.slope_as_angles` tells them apart on the
        core nodes steeper than :data:`RADIANS_CHECK_FROM_DEG`).
        """
        if slope_and_gradient is None or "radians slope" in self._warned:
            return
        given, gradient = (values[self._grid.core_nodes] for values in slope_and_gradient)
        found = slope_as_angles(given, gradient, RADIANS_CHECK_FROM_DEG)
        if found is None:
            return
        n_steep, as_tangent, as_angle = found
        self._warned.add("radians slope")
        warnings.warn(
            "MDShallowLandslider: the grid field topographic__slope looks like angles in "
            "radians (Landlab's calc_slope_at_node returns those): at the "
            f"{n_steep} core nodes steeper than {RADIANS_CHECK_FROM_DEG:g} degrees it "
            f"is {100 * (1 - math.exp(as_tangent)):.1f} % below the tangent of the surface's "
            f"gradient and within {100 * abs(math.expm1(as_angle)):.2f} % of its angle, but "
            "it is read as a tangent, which makes every slope gentler: store np.tan(slope), "
            "or remove the field to use the surface's gradient",
            UserWarning,
            stacklevel=caller_stacklevel(),
        )

    def _warn_if_slope_field_is_stale(self):
        """Warn once when a given ``topographic__slope`` stays as the surface changes under it.

        The field replaces the surface's gradient wherever it is given, and nothing updates
        it: a field that has not changed since the last step while the surface's gradient
        has (by more than 0.001 somewhere: slides with ``update_topography``, or another
        component) is stale. A field added or changed since looks like radians is warned
        of too (:meth:`_warn_if_slope_looks_like_radians`).
        """
        if {"stale slope", "radians slope"} <= self._warned:
            return
        last, now = self._slope_last, self._slope_field_and_gradient()
        self._slope_last = now
        self._warn_if_slope_looks_like_radians(now)
        if now is None or last is None or "stale slope" in self._warned:
            return
        if not np.array_equal(now[0], last[0]):
            return  # kept up
        moved = np.abs(now[1] - last[1])
        moved[~self._valid()] = 0.0
        if not moved.max() > 1e-3:
            return
        self._warned.add("stale slope")
        warnings.warn(
            "MDShallowLandslider: the grid field topographic__slope, read instead of the "
            "surface's gradient, has not changed while the surface did: the gradient moved "
            f"by up to {moved.max():.3g} (node {int(np.argmax(moved))}) since the last step, "
            f"at {int((moved > 1e-3).sum())} nodes by more than 0.001; update the field "
            "between steps, or remove it",
            UserWarning,
            stacklevel=caller_stacklevel(),
        )

    def _tan_phi(self):
        return np.tan(
            np.radians(
                self._node_param("soil__internal_friction_angle", self._options.friction_angle_deg)
            )
        )

    def _fs(self, water_m, depth_m):
        o = self._options
        mu = cp.wet_friction_coefficient(
            self._tan_phi(), water_m, o.wet_friction_ratio, o.wetting_depth_m
        )
        slope = self._slope_and_direction()[0]
        return cp.factor_of_safety(
            slope,
            depth_m,
            water_m,
            self._node_param("soil__density", o.soil_density),
            mu,
            self._node_param("soil__mode_total_cohesion", o.cohesion_pa),
            pore_water_m=self._pore_water_m(depth_m, water_m),
        )

    def _static_friction_now(self, depth_m):
        """Return the static friction of the soil water of now.

        Paper eq. 3 on the water held, times the effective-stress fraction of the water
        table (``hydrology="topmodel"``).
        """
        o = self._options
        water = self._water_m
        mu = cp.wet_friction_coefficient(
            self._tan_phi(), water, o.wet_friction_ratio, o.wetting_depth_m
        )
        load = (
            self._node_param("soil__density", o.soil_density) * depth_m + cp.WATER_DENSITY * water
        )
        return mu * cp.effective_stress_fraction(load, self._pore_water_m(depth_m, water))

    def _write_factor_of_safety(self):
        fs = self._fs(self._water_m, self._grid.at_node["soil__depth"])
        self._grid.at_node["landslide__factor_of_safety"][:] = fs

    def _warn_if_unstable_at_start(self):
        """Warn of nodes that fail at the first step: unstable dry, or with their start water."""
        if self._options.release == "sources":
            return
        depth = self._grid.at_node["soil__depth"]
        soil = np.zeros(self._grid.number_of_nodes, dtype=bool)
        soil[self._grid.core_nodes] = True
        soil &= depth >= self._options.min_soil_depth_m
        dry = self._fs(np.zeros_like(depth), depth) < 1.0
        count = int((dry & soil).sum())
        if count and count >= DRY_UNSTABLE_WARNING_FRACTION * max(int(soil.sum()), 1):
            warnings.warn(
                f"MDShallowLandslider: {count} of {int(soil.sum())} soil-covered core nodes "
                "are unstable with no water at all (factor of safety < 1 when dry): the "
                "inputs put too much soil on steep slopes, and these nodes will all fail at "
                "the first step. Remedies: thinner soil on steep slopes (e.g. "
                "landlab_mdslide.terrain.thinned_soil_depth), release='sources' to release "
                "only the mapped sources, or soil depth from a soil model (e.g. Landlab's "
                "DepthDependentDiffuser with ExponentialWeatherer).",
                UserWarning,
                stacklevel=3,
            )
        wet = self._grid.at_node["landslide__factor_of_safety"] < 1.0
        count = int((wet & ~dry & soil).sum())  # stable dry, not with the water they start with
        if count and count >= DRY_UNSTABLE_WARNING_FRACTION * max(int(soil.sum()), 1):
            warnings.warn(
                f"MDShallowLandslider: {count} of {int(soil.sum())} soil-covered core nodes "
                "that hold when dry are unstable with the water they start with "
                f"(antecedent_recharge_mm_per_day={self._options.antecedent_recharge_mm_per_day!r}"
                f", hydrology={self._options.hydrology!r}): they fail at the first step, "
                "before any rain of the run. Remedies: a drier start (a lower "
                "antecedent_recharge_mm_per_day), thinner soil where the water converges, or a "
                "higher soil__saturated_hydraulic_conductivity.",
                UserWarning,
                stacklevel=3,
            )

    def _terrain(self, status=None) -> cp.Terrain:
        """Build what blocks feel on every node now.

        On the node statuses ``status`` (default: the grid's). Returns a
        :class:`~landlab_mdslide.coupling.Terrain`.
        """
        grid, o = self._grid, self._options
        slope, down_x, down_y, _, _ = self._slope_and_direction()
        alpha = np.arctan(slope)
        voellmy = o.voellmy_mu if o.rheology == "voellmy" else None
        mu_s, mu_slow, mu_d, mu_dlow = cp.node_friction(
            self._tan_phi(), slope, o.wet_friction_ratio, o.dynamic_friction_ratio, voellmy
        )
        if o.hydrology == "topmodel":
            # the water state holds through the step: the ground's static friction is that
            # of now, wetting decay and pore pressure in it, for blocks wet or dry
            depth = self._grid.at_node["soil__depth"]
            mu_s = mu_slow = self._static_friction_now(depth)
        cohesion = self._node_param("soil__mode_total_cohesion", o.cohesion_pa) * 1.0
        released = self._released
        # mapped sources have failed: no cohesion, every friction at the wet dynamic value
        mu_s, mu_slow, mu_d = (np.where(released, mu_dlow, mu) for mu in (mu_s, mu_slow, mu_d))
        cohesion = np.where(released, 0.0, cohesion)
        status = np.asarray(grid.status_at_node if status is None else status)
        finite = np.isfinite(grid.at_node["topographic__elevation"])
        kind = np.full(grid.number_of_nodes, cp.OUTLET, dtype=np.int64)
        kind[status == grid.BC_NODE_IS_CORE] = cp.GROUND
        # not ~self._valid(): that reads the grid's statuses, not ``status``
        kind[(status == grid.BC_NODE_IS_CLOSED) | ~finite] = cp.WALL
        return cp.Terrain(
            tuple(grid.shape),
            grid.dx,
            grid.dy,
            tuple(grid.xy_of_lower_left),
            mu_s,
            mu_slow,
            mu_d,
            mu_dlow,
            cohesion,
            cp.G * np.sin(alpha),
            down_x,
            down_y,
            cp.G * np.cos(alpha),
            kind,
        )

    def _soil(self, slope):
        o = self._options
        return pt.BlockSoil(
            self._ledger.base_m,
            self._node_param("soil__density", o.soil_density),
            self._water_m,
            slope,
        )

    def _rules(self) -> pt.BlockRules:
        o = self._options
        turbulence = cp.G / o.voellmy_xi_m_per_s2 if o.rheology == "voellmy" else 0.0
        return pt.BlockRules(
            o.blocks_per_cell,
            o.youngs_modulus_pa,
            o.tensile_strength_pa,
            o.damping_per_s,
            o.v_threshold_m_per_s,
            o.wetting_depth_m,
            turbulence,
            self._md_dt_s,
            o.contact_damping_ratio,
        )

    # ------------------------------------------------------------------ seed

    def _occupied(self, terrain):
        taken = np.zeros(self._grid.number_of_nodes, dtype=bool)
        for patch in self._patches:
            taken[patch.origin] = True
            under = patch.nodes_under(terrain)
            taken[under[under >= 0]] = True
        return taken

    def _seedable(self, terrain):
        grid = self._grid
        ok = np.zeros(grid.number_of_nodes, dtype=bool)
        ok[grid.core_nodes] = True
        ok &= terrain.kind == cp.GROUND
        return (
            ok & (self._ledger.base_m >= self._options.min_soil_depth_m) & ~self._occupied(terrain)
        )

    def _seed_unstable(self, unstable):
        terrain = self._terrain()
        seedable = self._seedable(terrain)
        if not (unstable & seedable).any():
            return
        labels, n = cp.label_patches(
            self._grid.shape, unstable & seedable, self._options.halo_cells
        )
        groups = [np.flatnonzero((labels == k) & seedable) for k in range(1, n + 1)]
        self._seed_groups([g for g in groups if g.size], terrain)

    def _release_sources(self):
        ids = self._field("mass__wasting_id")
        if ids is None:
            return
        source = np.asarray(ids > 0)
        self._released = source.copy()
        terrain = self._terrain()
        seedable = self._seedable(terrain)
        groups = [np.flatnonzero((ids == k) & seedable) for k in np.unique(ids[source])]
        self._seed_groups([g for g in groups if g.size], terrain)

    def _seed_groups(self, groups, terrain):
        """Seed each group of nodes, as a new patch or into the patches it reaches.

        A group goes into the patch(es) whose window it reaches (merging those first), so
        that windows stay disjoint.
        """
        slope, _, _, dzdx, dzdy = self._slope_and_direction()
        soil, rules = self._soil(slope), self._rules()
        displacement = self._grid.at_node["landslide__displacement"]
        cell = self._grid.dx * self._grid.dy
        for nodes in groups:
            window = pt.window_of(nodes, terrain.shape)
            hosts = [p for p in self._patches if pt.overlap(p.window, window)]
            if not hosts:
                patch = pt.new_patch(
                    terrain, soil, rules, nodes, self._time_s, dzdx, dzdy, displacement
                )
                self._patches.append(patch)
                self._n_patches_made += 1
                self._ledger.hand_to_blocks(nodes, cell)
                continue
            host = self._absorb_overlaps(hosts[0], terrain, pt.union(hosts[0].window, window))
            got = pt.add_nodes(host, terrain, soil, rules, nodes, displacement)
            self._ledger.hand_to_blocks(got, cell)

    def _absorb_overlaps(self, host, terrain, window):
        """Grow ``host`` onto ``window``, merging every patch whose window it then meets."""
        while True:
            guests = [p for p in self._patches if p is not host and pt.overlap(p.window, window)]
            if not guests:
                break
            for guest in guests:
                window = pt.union(window, guest.window)
                pt.merge(host, guest, terrain)
                self._patches.remove(guest)
        pt.grow(host, terrain, window)
        return host

    # ---------------------------------------------------------------- advance

    def _advance_patches(self, rate_m_per_s, target_s, dt):
        terrain = self._terrain() if self._patches else None
        with contextlib.ExitStack() as stack:
            bar = None
            done_s = 0
            while True:
                jobs = self._round_jobs(rate_m_per_s, target_s, terrain)
                if not jobs:
                    break
                cost = self._jobs_cost([job[0] for job in jobs], target_s)
                self._warn_on_cost(cost)
                if bar is None and cost["upper_bound_s"] > PROGRESS_MIN_S:
                    bar = stack.enter_context(
                        tqdm(
                            total=int(math.ceil(dt)),
                            unit="s",
                            desc="MDShallowLandslider",
                            leave=False,
                            disable=None,
                        )
                    )
                    bar.update(done_s)
                self._run_bursts(jobs, bar)
                for patch, _, _, _ in jobs:
                    patch.had_motion |= bool(np.isfinite(patch.model.trigger_time).any())
                    self._note_motion(patch, terrain)
                    if patch in self._patches:
                        self._export_from(patch, terrain)
                    if patch.model.edge_reached and patch in self._patches:
                        self._grow_to_blocks(patch, terrain)
                if self._options.entrainment:
                    self._entrain(terrain)
                self._dissolve_rested(terrain)
                if not self._patches:
                    break
                seconds = int(min(min(p.time_s for p in self._patches) - (target_s - dt), dt))
                if seconds > done_s:  # whole model seconds done
                    if bar is not None:
                        bar.update(seconds - done_s)
                    done_s = seconds
            if bar is not None:
                bar.update(int(math.ceil(dt)) - done_s)  # the step is done

    def burst_cost(self, dt=None):
        """Estimate what the block model of the active patches costs to run.

        The estimate is the one a step makes before each round of bursts (it warns with
        :class:`BurstCostWarning` when ``ratio > COST_WARNING_RATIO``): block steps per model
        second ``n_blocks / md_dt_s`` per patch, a moving block's at
        ``SECONDS_PER_BLOCK_STEP`` (the sliding cost) and a static one's at
        ``SECONDS_PER_STATIC_BLOCK_STEP``. Patches with no moving block count nothing: the
        quiescent skip crosses them at almost no cost until a block triggers, and the next
        round's estimate sees it move.

        Parameters
        ----------
        dt : float, optional
            Model seconds ahead (default 0): ``upper_bound_s`` is the computing time if every
            block slid for all of them.

        Returns
        -------
        dict
            ``patches``, ``blocks``, ``moving_blocks``, ``md_dt_s`` (the smallest),
            ``block_steps_per_s`` (block steps per model second, all blocks), ``ratio``
            (computing seconds per model second now), ``seconds`` (``dt``) and
            ``upper_bound_s``.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((5, 5), xy_spacing=10.0)
        >>> _ = grid.add_field("topographic__elevation", 100.0 - 0.7 * grid.x_of_node, at="node")
        >>> _ = grid.add_ones("soil__depth", at="node")
        >>> _ = grid.add_zeros("rainfall__flux", at="node")
        >>> MDShallowLandslider(grid).burst_cost(3600.0)["blocks"]  # no patch yet
        0
        """
        seconds = 0.0 if dt is None else float(dt)
        return self._jobs_cost(self._patches, self._time_s + seconds)

    def _jobs_cost(self, patches, target_s):
        moving = [int(p.model.moving_flags.sum()) for p in patches]
        per_s = sum(p.model.n_blocks / p.md_dt_s for p in patches)
        ratio = sum(
            (n * SECONDS_PER_BLOCK_STEP + (p.model.n_blocks - n) * SECONDS_PER_STATIC_BLOCK_STEP)
            / p.md_dt_s
            for p, n in zip(patches, moving, strict=True)
            if n  # a patch with no moving block: crossed by the quiescent skip
        )
        seconds = max((target_s - min((p.time_s for p in patches), default=target_s)), 0.0)
        return {
            "patches": len(patches),
            "blocks": sum(p.model.n_blocks for p in patches),
            "moving_blocks": sum(moving),
            "md_dt_s": min((p.md_dt_s for p in patches), default=math.nan),
            "block_steps_per_s": per_s,
            "ratio": ratio,
            "seconds": seconds,
            "upper_bound_s": per_s * SECONDS_PER_BLOCK_STEP * seconds,  # all sliding, all along
        }

    def _warn_on_cost(self, cost):
        """Warn once for a cost above ``COST_WARNING_RATIO``, again when it doubles."""
        ratio = cost["ratio"]
        if ratio <= COST_WARNING_RATIO or ratio < 2.0 * self._cost_warned_ratio:
            return
        self._cost_warned_ratio = ratio
        warnings.warn(
            f"MDShallowLandslider: the block model runs slower than the landslide: "
            f"{cost['blocks']:,} blocks ({cost['moving_blocks']:,} moving) in "
            f"{cost['patches']} patch{'es' if cost['patches'] != 1 else ''}, MD step "
            f"{cost['md_dt_s']:.3g} s, make {cost['block_steps_per_s']:.3g} block steps per "
            f"model second, about {ratio:.3g} s of computing per second of runout (at "
            f"{SECONDS_PER_BLOCK_STEP:g} s per moving and {SECONDS_PER_STATIC_BLOCK_STEP:g} s "
            f"per static block step); this step allows {cost['seconds']:,.0f} s of runout, up "
            f"to {_duration(cost['upper_bound_s'])} if every block slides for all of it. "
            "Remedies: fewer blocks_per_cell (the cost grows as "
            "its cube) or a smaller youngs_modulus_pa (the MD step grows as 1/sqrt(E)). "
            "warnings.simplefilter('error', "
            "BurstCostWarning) refuses such steps (a refused step changes nothing).",
            BurstCostWarning,
            stacklevel=caller_stacklevel(),
        )

    def _note_motion(self, patch, terrain):
        """Look at a patch after a round: how slow it is, and whether it gets anywhere."""
        model = patch.model
        rest_speed = REST_SPEED_FACTOR * self._options.v_threshold_m_per_s
        fastest = float(np.sqrt(model.vx**2 + model.vy**2).max()) if model.n_blocks else 0.0
        since_s = patch.start_s if patch.looked_at_s is None else patch.looked_at_s
        patch.looked_at_s = patch.time_s
        pt.note_confinement(patch, terrain, fastest, patch.time_s - since_s)
        if not patch.had_motion or fastest >= rest_speed:
            patch.slow_for_s = 0.0
            return
        # slow only since the latest block started to move (a fresh trigger starts slow)
        started = model.trigger_time[np.isfinite(model.trigger_time)]
        latest_start_s = patch.start_s + float(started.max()) if started.size else since_s
        patch.slow_for_s += max(patch.time_s - max(since_s, latest_start_s), 0.0)

    def _round_jobs(self, rate_m_per_s, target_s, terrain):
        jobs = []
        cell = min(self._grid.dx, self._grid.dy)
        for patch in self._patches:
            n_steps = int(math.floor((target_s - patch.time_s) / patch.md_dt_s + 1e-9))
            if n_steps <= 0:
                continue
            under = patch.nodes_under(terrain)
            rate = np.where(under >= 0, rate_m_per_s[np.maximum(under, 0)], 0.0)
            speed = float(np.sqrt(patch.model.vx**2 + patch.model.vy**2).max())
            moving_steps = (
                _MAX_ROUND_STEPS
                if speed == 0
                else int(
                    min(max(cell / (speed * patch.md_dt_s), _MIN_ROUND_STEPS), _MAX_ROUND_STEPS)
                )
            )
            by_work = _MAX_ROUND_BLOCK_STEPS // max(patch.model.n_blocks, 1)
            moving_steps = max(min(moving_steps, by_work), _MIN_ROUND_STEPS)
            water = cp.WATER_DENSITY * rate * patch.area_m2 * patch.md_dt_s
            jobs.append((patch, water, n_steps, moving_steps))
        return jobs

    def _run_bursts(self, jobs, bar=None):
        if self._client is None:
            models = []
            for k, (p, w, n, m) in enumerate(jobs):
                if bar is not None:
                    bar.set_postfix_str(f"patch {k + 1}/{len(jobs)}, {p.model.n_blocks:,} blocks")
                models.append(burst(p.model, w, n, m))
        else:
            futures = [
                self._client.submit(burst, p.model, w, n, m, pure=False, retries=3)
                for p, w, n, m in jobs
            ]
            models = self._client.gather(futures)
        for (patch, _, _, _), model in zip(jobs, models, strict=True):
            patch.model = model

    def _export_from(self, patch, terrain):
        """Book and take out the blocks of ``patch`` that reached an outlet.

        Blocks that reached an outlet have left the grid: taken out, they do not dam the
        blocks behind them.
        """
        under = patch.nodes_under(terrain)
        leaving = (under < 0) | (terrain.kind[np.maximum(under, 0)] == cp.OUTLET)
        if leaving.any():
            self._ledger.export(patch, leaving, self._grid.dx * self._grid.dy)
            self._take_out(patch, leaving)

    def _follow_status_change(self):
        """Stand the patches on the grid's new node statuses.

        A closed node holds no soil and a block never enters one, so blocks that stand on one
        stand there because its status changed under them: they are taken out, and their
        soil leaves the grid as through an outlet (booked as exported), with a warning.
        """
        self._status_last = np.array(self._grid.status_at_node)
        self._take_out_from_closed_nodes()
        terrain = self._terrain()
        for patch in self._patches:
            pt.grow(patch, terrain, patch.window)  # its walls and outlets as they are now

    def _take_out_from_closed_nodes(self):
        """Take out, and book as exported, the blocks on closed nodes (with a warning)."""
        grid = self._grid
        closed = np.asarray(grid.status_at_node) == grid.BC_NODE_IS_CLOSED
        n_blocks, volume_m3, first = 0, 0.0, None
        for patch in list(self._patches):
            under = patch.nodes_under(grid)
            leaving = (under >= 0) & closed[np.maximum(under, 0)]
            if leaving.any():
                n_blocks += int(leaving.sum())
                volume_m3 += float(patch.volume_m3[leaving].sum())
                first = int(under[leaving][0]) if first is None else first
                self._ledger.export(patch, leaving, grid.dx * grid.dy)
                self._take_out(patch, leaving)
        if n_blocks:
            warnings.warn(
                f"MDShallowLandslider: {n_blocks} blocks of active slides, carrying "
                f"{volume_m3:.4g} m3 of soil, stand on nodes closed since they got there "
                f"(e.g. node {first}): closed nodes hold no soil, so they are taken out and "
                "their soil is booked as exported (exported_volume), as if it had left "
                "through an outlet; close nodes where no slide stands to keep it on the grid",
                UserWarning,
                stacklevel=caller_stacklevel(),
            )

    def _take_out(self, patch, leaving):
        """Take the blocks ``leaving`` out of ``patch``, their motion recorded first.

        Their origins' displacement keeps counting them (``gone_origin``); a patch left with
        no block is removed. The caller books their soil.
        """
        self._record_motion(patch, leaving)
        X, Y = patch.map_positions()
        moved = np.hypot(X - patch.x0_map, Y - patch.y0_map)
        patch.gone_origin = np.concatenate([patch.gone_origin, patch.origin[leaving]])
        patch.gone_moved_m = np.concatenate([patch.gone_moved_m, moved[leaving]])
        pt.drop(patch, leaving)
        if patch.model.n_blocks == 0:
            self._patches.remove(patch)

    def _grow_to_blocks(self, patch, terrain):
        under = patch.nodes_under(terrain)
        window = pt.union(patch.window, pt.window_of(under[under >= 0], terrain.shape))
        self._absorb_overlaps(patch, terrain, window)

    def _entrain(self, terrain):
        """Seed the soil one cell ahead of every moving block.

        The cell under a moving block holds that block: its soil is seeded once the block
        has moved on, if it is then ahead of another.
        """
        grid = self._grid
        ahead = []
        for patch in self._patches:
            model = patch.model
            moving = model.moving
            if not moving.any():
                continue
            X, Y = patch.map_positions()
            vX, vY = patch.frame.to_map(model.vx, model.vy)
            vX, vY = vX - patch.frame.origin_x, vY - patch.frame.origin_y
            speed = np.hypot(vX, vY)[moving]
            step = np.minimum(grid.dx, grid.dy) / np.maximum(speed, 1e-300)
            px, py = X[moving] + vX[moving] * step, Y[moving] + vY[moving] * step
            nodes = cp.node_at(grid.shape, grid.dx, grid.dy, grid.xy_of_lower_left, px, py)
            nodes = np.unique(nodes[nodes >= 0])
            ahead.append((patch, nodes[pt.interior(patch.window, nodes, grid.shape)]))
        if not ahead:
            return
        seedable = self._seedable(terrain)
        soil, rules = self._soil(self._slope_and_direction()[0]), self._rules()
        for patch, nodes in ahead:
            nodes = nodes[seedable[nodes]]
            if nodes.size and patch in self._patches:
                got = pt.add_nodes(
                    patch, terrain, soil, rules, nodes, grid.at_node["landslide__displacement"]
                )
                self._ledger.hand_to_blocks(got, grid.dx * grid.dy, entrained=True)
                seedable[got] = False

    # ------------------------------------------------------------ write back

    def _write_back(self):
        grid, o = self._grid, self._options
        cell_area = grid.dx * grid.dy
        terrain = self._terrain()
        at = grid.at_node
        arrived, left, _ = self._ledger.carried(self._patches, terrain, cell_area)
        for patch in self._patches:
            self._record_motion(patch, np.ones(patch.model.n_blocks, dtype=bool))
        ledger = self._ledger
        new_depth = ledger.base_m + arrived
        slide_change = ledger.dissolved_change_m + arrived - left
        if o.update_topography:
            # in place on the array: the field's own ``+=`` sets its shape, which NumPy 2.5
            # deprecates (Landlab 2.11's FieldDataset.set_value)
            elevation = at["topographic__elevation"]
            elevation += slide_change - ledger.slide_change_m
        ledger.slide_change_m = slide_change
        at["soil__depth"][:] = new_depth
        ledger.written_m = new_depth.copy()
        # since the start (over the whole step: _write_step_change)
        at["landslide__cumulative_erosion"][:] = np.maximum(-slide_change, 0.0)
        at["landslide__cumulative_deposition"][:] = np.maximum(slide_change, 0.0)
        self._write_factor_of_safety()

    def _record_motion(self, patch, blocks):
        """Displacement, trigger time and failure of the origin nodes of ``blocks``."""
        at, n = self._grid.at_node, self._grid.number_of_nodes
        origin = patch.origin[blocks]
        X, Y = patch.map_positions()
        moved = np.hypot(X - patch.x0_map, Y - patch.y0_map)[blocks]
        # the mean over all of a node's blocks, those that left through an outlet included
        gone = np.isin(patch.gone_origin, origin)
        count = np.bincount(np.concatenate([origin, patch.gone_origin[gone]]), minlength=n)
        mean_moved = np.bincount(
            np.concatenate([origin, patch.gone_origin[gone]]),
            weights=np.concatenate([moved, patch.gone_moved_m[gone]]),
            minlength=n,
        )
        nodes = np.flatnonzero(np.bincount(origin, minlength=n))
        disp = at["landslide__displacement"]
        first = np.full(n, np.nan)
        np.fmin.at(first, origin, patch.start_s + patch.model.trigger_time[blocks])
        disp[origin] = (
            patch.displacement_before[blocks] + (mean_moved / np.maximum(count, 1))[origin]
        )
        trig = at["landslide__trigger_time"]
        trig[nodes] = np.fmin(trig[nodes], first[nodes])
        at["landslide__failed"][nodes] |= disp[nodes] > self._options.failure_displacement_m

    def _dissolve_rested(self, terrain=None):
        """Hand the patches at rest back to the grid (their motion recorded first)."""
        cell_area = self._grid.dx * self._grid.dy
        if terrain is None and self._patches:
            terrain = self._terrain()
        rest_speed = REST_SPEED_FACTOR * self._options.v_threshold_m_per_s
        confined_m = CONFINED_CELLS * min(self._grid.dx, self._grid.dy)
        keep = []
        for patch in self._patches:
            if patch.at_rest(rest_speed, REST_TIME_S, confined_m):
                self._record_motion(patch, np.ones(patch.model.n_blocks, dtype=bool))
                self._ledger.dissolve(patch, terrain, cell_area)
            else:
                keep.append(patch)
        self._patches = keep
        mask = self._grid.at_node["landslide__unstable_mask"]
        mask[:] = False
        for patch in self._patches:
            mask[patch.origin] = True

    # ------------------------------------------------------------ save/load

    def save(self, path):
        """Write the grid's fields and the component's whole state to a netCDF file."""
        write_state(self, path)

    @classmethod
    def load(cls, path):
        """Load a component saved with :meth:`save`.

        It stands on a new grid holding the saved fields and continues bit for bit.
        """
        return read_state(cls, path)
