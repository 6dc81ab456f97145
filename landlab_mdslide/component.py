"""`MDShallowLandslider`: the block model as a Landlab component on a raster grid.

The component is a thin adapter over the step pipeline of :mod:`landlab_mdslide.grid`: its
options (:mod:`~landlab_mdslide.grid.options`), field checks (:mod:`~.grid.fields`), the
node inputs of a step (:mod:`~.grid.inputs`), the soil water (:mod:`~.grid.hydrology`), the
screen (:mod:`~.grid.screen`), the patches (:mod:`~.grid.seeding`), the bursts
(:mod:`~.grid.scheduler`) and the write-back (:mod:`~.grid.writeback`), with its state in
one :class:`~landlab_mdslide.grid.state.SliderState`.
"""

from __future__ import annotations

import numpy as np
from landlab import Component, RasterModelGrid

from .grid import alerts
from .grid import fields as fd
from .grid import inputs as ni
from .grid.hydrology import SoilWater, infiltration_now, substep_ends, water_rate
from .grid.options import SliderOptions, signature_of_options
from .grid.scheduler import (
    COST_WARNING_RATIO,
    PROGRESS_MIN_S,
    SECONDS_PER_BLOCK_STEP,
    SECONDS_PER_STATIC_BLOCK_STEP,
    BurstCostWarning,
    Bursts,
    jobs_cost,
)
from .grid.screen import Screen
from .grid.seeding import PatchKeeping
from .grid.stability import lightest_density, md_dt
from .grid.state import SliderState, restore_step_state, save_step_state
from .grid.writeback import WriteBack, write_step_change, written_fields
from .state import read_state, write_state

__all__ = [
    "COST_WARNING_RATIO",
    "PROGRESS_MIN_S",
    "SECONDS_PER_BLOCK_STEP",
    "SECONDS_PER_STATIC_BLOCK_STEP",
    "BurstCostWarning",
    "MDShallowLandslider",
    "SliderOptions",
    "SliderState",
]


class MDShallowLandslider(Screen, SoilWater, PatchKeeping, Bursts, WriteBack, Component):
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
    _info = fd.info_at_node(
        {
            "topographic__elevation": (float, "inout", False, "m"),
            "topographic__slope": (float, "in", True, "tan theta"),
            "soil__depth": (float, "inout", False, "m"),
            "rainfall__flux": (float, "in", True, "mm/hr"),
            "soil_water_infiltration__depth": (float, "in", True, "m"),
            "soil__density": (float, "in", True, "kg/m3"),
            "soil__internal_friction_angle": (float, "in", True, "degrees"),
            "soil__mode_total_cohesion": (float, "in", True, "Pa or kg/m-s2"),
            "soil__saturated_hydraulic_conductivity": (float, "in", True, "m/day"),
            "bedrock__elevation": (float, "in", True, "m"),
            "mass__wasting_id": (int, "in", True, "-"),
            "landslide__factor_of_safety": (float, "out", False, "-"),
            "landslide__unstable_mask": (bool, "out", False, "-"),
            "landslide__failed": (bool, "out", False, "-"),
            "landslide__displacement": (float, "out", False, "m"),
            "landslide__trigger_time": (float, "out", False, "s"),
            "landslide__erosion": (float, "out", False, "m"),
            "landslide__deposition": (float, "out", False, "m"),
            "landslide__cumulative_erosion": (float, "out", False, "m"),
            "landslide__cumulative_deposition": (float, "out", False, "m"),
            "soil_water__depth": (float, "out", False, "m"),
            "soil__relative_wetness": (float, "out", False, "-"),
        }
    )

    def __init__(self, grid, *, client=None, **options):
        """Check the grid and the options, create the output fields, write the FS.

        The parameters are those of the class (see its docstring); the signature is
        :class:`SliderOptions`' (:func:`~landlab_mdslide.grid.options.signature_of_options`).
        """
        if not isinstance(grid, RasterModelGrid):
            raise ValueError(
                f"MDShallowLandslider needs a RasterModelGrid, got {type(grid).__name__}"
            )
        options["update_topography"] = alerts.warn_if_bedrock_ignored(
            grid, options.get("update_topography")
        )
        self._options = SliderOptions(**options)
        super().__init__(grid)
        # the checks of run_one_step, before anything is written: a grid it would refuse is
        # refused here, with the same message, and left as it was
        warned: set[str] = set()
        fd.check_inputs(grid, self._options, self._info, None, warned)
        density = ni.node_param(grid, "soil__density", self._options.soil_density)
        rho_min = lightest_density(density, grid.core_nodes, self._options.soil_density)
        dt = md_dt(grid.dx, grid.dy, self._options, rho_min)  # beyond the bonds' limit raises
        from .ensemble import _client

        self._client = _client(client)[0]
        self.initialize_output_fields()
        fd.start_output_fields(grid, self._info)
        self._state = SliderState.start(grid, dt, warned)
        self._routing = self._routing_elevation = self._inputs = None
        self._start(grid)

    __init__.__signature__ = signature_of_options(__init__)

    def _start(self, grid):
        """Warn of inputs that look wrong, start the soil water, write the FS and the water."""
        o, warned = self._options, self._state.warned
        alerts.warn_if_fields_override(grid, o, self._info, warned)
        alerts.warn_if_units_look_wrong(grid, o, lambda name, v: ni.node_param(grid, name, v))
        alerts.warn_if_cells_not_square(grid)
        self._start_antecedent_water()
        self._write_factor_of_safety()
        self._write_water()
        depth = grid.at_node["soil__depth"]
        dry_fs = self._fs(np.zeros_like(depth), depth)
        alerts.warn_if_unstable_at_start(
            grid, o, dry_fs, grid.at_node["landslide__factor_of_safety"]
        )
        self._slope_last = self._slope_field_and_gradient()  # the stale-slope warning's
        alerts.warn_if_slope_looks_like_radians(grid, self._slope_last, warned)

    # ----------------------------------------------------------- properties

    @property
    def options(self) -> SliderOptions:
        """The component's options (frozen)."""
        return self._options

    @property
    def state(self) -> SliderState:
        """The component's state between steps (:class:`~.grid.state.SliderState`).

        Clock, soil water, soil ledger and active patches: what :meth:`save` writes. Read
        it; a change to it is a change to the model.
        """
        return self._state

    @property
    def exported_volume(self) -> float:
        """Soil volume (m3) carried off the grid through its outlets so far."""
        cell = self._grid.dx * self._grid.dy
        ledger = self._state.ledger
        exported = ledger.carried(self._state.patches, self._kinds(), cell)[2]
        return ledger.exported_dissolved_m3 + exported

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
        ledger = self._state.ledger
        pending = ledger.pending_m3(self._grid.at_node["soil__depth"], cell)
        return float(ledger.external_change_m.sum() * cell) + pending

    @property
    def entrained_volume(self) -> float:
        """Soil volume (m3) that moving blocks mobilised outside the released areas."""
        return self._state.ledger.entrained_m3

    @property
    def n_active_patches(self) -> int:
        """Patches whose blocks are still on the move or waiting to trigger."""
        return len(self._state.patches)

    @property
    def n_blocks(self) -> int:
        """Blocks in the active patches."""
        return sum(p.model.n_blocks for p in self._state.patches)

    @property
    def md_dt_s(self) -> float:
        """The block-model step (s) of every patch."""
        return self._state.md_dt_s

    @property
    def time(self) -> float:
        """Model time (s) since the component was made."""
        return self._state.time_s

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
        b = self._state.water_balance
        core = self._grid.core_nodes
        return {
            "in": b.in_m3,
            "outflow": b.outflow_m3,
            "runoff": b.runoff_m3,
            "stored": float(self._state.water_m[core].sum() * cell),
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
        dt = fd.check_dt(dt)
        state = self._state
        o, last = self._options, state.infiltration_last
        # nothing changes before the inputs are known to be good
        fd.check_inputs(self._grid, o, self._info, last, state.warned, step=True)
        self._inputs = None  # the fields may have changed since the last step
        saved = save_step_state(self, written_fields(self._info, self._options))
        try:
            alerts.warn_if_fields_override(self._grid, self._options, self._info, state.warned)
            alerts.warn_if_no_water(self._grid, self._options, state.warned)
            self._step(dt)
        except BaseException:
            restore_step_state(self, saved)
            raise

    def _step(self, dt):
        """One step: take in outside changes, then drain, screen, release, slide, write back."""
        grid, state = self._grid, self._state
        rate = water_rate(grid, state.infiltration_last, state.warned, dt)
        depth = grid.at_node["soil__depth"]
        # on the statuses of the last step: a removal where nodes were closed since comes out
        # of the blocks standing there, as it would have before
        self._take_in_soil(depth, state.status_last)
        if not np.array_equal(grid.status_at_node, state.status_last):
            self._follow_status_change()
        self._warn_if_slope_field_is_stale()
        state.infiltration_last = infiltration_now(grid)
        slide_change_before = state.ledger.slide_change_m.copy()
        for end_s in substep_ends(self._options, state.time_s, dt):
            self._substep(rate, end_s - self._state.time_s, end_s)
        write_step_change(grid.at_node, self._state.ledger.slide_change_m - slide_change_before)

    def _substep(self, rate, dt, end_s):
        """Drain ``dt`` seconds at ``rate``, screen, release, slide to ``end_s``, write back."""
        o, state = self._options, self._state
        depth = self._grid.at_node["soil__depth"]
        if o.hydrology == "paper":
            water_end = state.water_m + rate * dt
            block_rate = rate
            core = self._grid.core_nodes
            cell = self._grid.dx * self._grid.dy
            state.water_balance.in_m3 += float(rate[core].sum() * dt * cell)
        else:
            self._drain(rate, dt, depth)
            water_end = state.water_m
            block_rate = np.zeros_like(rate)
            self._soak_patches()
        if not state.sources_done:
            if o.release in ("sources", "both"):
                self._release_sources()
            state.sources_done = True
        if o.release in ("unstable", "both"):
            fs_end = self._fs(water_end, state.ledger.base_m)
            self._seed_unstable(fs_end < o.seed_fs)
        self._advance_patches(block_rate, end_s, dt)
        state.water_m = water_end
        state.time_s = end_s
        self._write_back()
        self._dissolve_rested()
        self._write_water()

    def burst_cost(self, dt=None):
        """Estimate what the block model of the active patches costs to run.

        The estimate a step makes before each round of bursts (:func:`.grid.scheduler.
        jobs_cost`; it warns with :class:`BurstCostWarning` when ``ratio >
        COST_WARNING_RATIO``): block steps per model second ``n_blocks / md_dt_s`` per patch,
        a moving block's at ``SECONDS_PER_BLOCK_STEP`` and a static one's at
        ``SECONDS_PER_STATIC_BLOCK_STEP``; patches with no moving block count nothing (the
        quiescent skip crosses them at almost no cost).

        Parameters
        ----------
        dt : float, optional
            Model seconds ahead (default 0): ``upper_bound_s`` is the computing time if every
            block slid for all of them.

        Returns
        -------
        dict
            ``patches``, ``blocks``, ``moving_blocks``, ``md_dt_s`` (the smallest),
            ``block_steps_per_s``, ``ratio`` (computing seconds per model second now),
            ``seconds`` (``dt``) and ``upper_bound_s``.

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
        return jobs_cost(self._state.patches, self._state.time_s + seconds)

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
