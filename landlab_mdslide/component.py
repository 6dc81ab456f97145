"""`MDShallowLandslider`: the block model as a Landlab component on a raster grid."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from landlab import Component, FieldError, RasterModelGrid

from . import coupling as cp
from .md import BlockModel, Parameters

_FLOAT_INPUTS = ("topographic__elevation", "topographic__slope", "soil__depth",
                 "rainfall__flux", "soil_water_infiltration__depth", "soil__density",
                 "soil__internal_friction_angle", "soil__mode_total_cohesion")
_MM_PER_HR = 1e-3 / 3600.0  # m/s


@dataclass
class _Patch:
    """One unstable patch: its tangent plane, its blocks and their bookkeeping."""

    frame: cp.PlaneFrame
    model: BlockModel
    origin: np.ndarray  # node each block started on
    volume_m3: np.ndarray  # soil volume each block carries
    area_m2: np.ndarray  # horizontal area each block stands for
    x0_map: np.ndarray
    y0_map: np.ndarray
    start_s: float
    md_dt_s: float
    had_motion: bool = False
    displacement_before: np.ndarray = field(default=None)

    @property
    def time_s(self) -> float:
        return self.start_s + self.model.step * self.md_dt_s

    def map_positions(self):
        return self.frame.to_map(self.model.x, self.model.y)


class MDShallowLandslider(Component):
    """Rainfall-triggered shallow landslides as blocks sliding on the slope's tangent plane.

    Each step: wet the soil with rain (``rainfall__flux``) or with the increment of
    cumulative infiltration (``soil_water_infiltration__depth``); compute the infinite-slope
    factor of safety with the forces of the block rule; seed blocks on connected patches of
    nodes close to failure (8-connectivity, grown by a halo), a square lattice in each patch's
    tangent plane, each block carrying the soil, water and strength of its node; advance
    every patch with the block model of Martelloni, Bagnoli and Massaro (:mod:`.md`); and map
    the blocks back: displacement, failure, trigger time, and the soil they carried,
    conserved exactly. Patches whose blocks have moved and come to rest are dissolved back
    into ``soil__depth`` (and ``topographic__elevation`` if ``update_topography``).

    The friction decay of the paper runs on each node's absorbed water, ``exp(-w /
    wetting_depth)``, so a dry spell does not weaken the slope. See ``docs/component.md``.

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
        Dynamic over static friction (default 0.85).
    wetting_depth_m : float
        Absorbed water (m) over which friction decays by 1/e (default 0.05).
    youngs_modulus_pa : float
        Soil stiffness for the bonds, ``k = E z cos(a) R`` (default 5e6 Pa).
    tensile_strength_pa : float
        A bond breaks when its tension exceeds ``sigma_t z cos(a) R`` (default 2000 Pa), or
        when stretched past the paper's cutoff. Real soil breaks at strains far below the 41 %
        the cutoff allows.
    damping_per_s : float
        Viscous drag per unit mass, ``F = -damping m v`` (default 0.1 /s).
    v_threshold_m_per_s : float
        Speed below which a block may stick again (default 0.01 m/s).
    blocks_per_cell : float
        Block spacing ``R = dx / blocks_per_cell`` (default 2, which puts at least one block on
        every cell of a patch).
    seed_fs : float
        Nodes whose factor of safety falls below this during a step are seeded (default 1.3).
    halo_cells : int
        Cells added around each unstable patch (default 1).
    failure_displacement_m : float
        Soil whose blocks moved farther than this on average has failed (default 0.5 m).
    md_dt_s : float, optional
        Block-model step; default ``0.05 sqrt(m_min R / k)`` per patch (stable for the stiffest
        bond and the lightest block), at most 0.05 s.
    update_topography : bool
        Add the soil moved by the slides to ``topographic__elevation`` (default False).
    seed : int
        Seed of the block model (no global random state is used).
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
    >>> rain = grid.add_full("rainfall__flux", 30.0, at="node")  # mm/hr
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
            "dtype": float, "intent": "inout", "optional": False, "units": "m",
            "mapping": "node", "doc": "Land surface topographic elevation",
        },
        "topographic__slope": {
            "dtype": float, "intent": "in", "optional": True, "units": "tan theta",
            "mapping": "node", "doc": "gradient of the ground surface",
        },
        "soil__depth": {
            "dtype": float, "intent": "inout", "optional": False, "units": "m",
            "mapping": "node", "doc": "Depth of soil or weathered bedrock",
        },
        "rainfall__flux": {
            "dtype": float, "intent": "in", "optional": True, "units": "mm/hr",
            "mapping": "node", "doc": "Depth of water delivered per unit time in each storm",
        },
        "soil_water_infiltration__depth": {
            "dtype": float, "intent": "in", "optional": True, "units": "m", "mapping": "node",
            "doc": "Water column height above the surface previously absorbed into the soil. "
                   "Note that this is NOT the actual depth of the wetted front, which also "
                   "depends on the porosity.",
        },
        "soil__density": {
            "dtype": float, "intent": "in", "optional": True, "units": "kg/m3",
            "mapping": "node", "doc": "wet bulk density of soil",
        },
        "soil__internal_friction_angle": {
            "dtype": float, "intent": "in", "optional": True, "units": "degrees",
            "mapping": "node",
            "doc": "critical angle just before failure due to friction between particles",
        },
        "soil__mode_total_cohesion": {
            "dtype": float, "intent": "in", "optional": True, "units": "Pa or kg/m-s2",
            "mapping": "node", "doc": "mode of combined root and soil cohesion at node",
        },
        "mass__wasting_id": {
            "dtype": int, "intent": "in", "optional": True, "units": "-", "mapping": "node",
            "doc": "integer or float id of each mass wasting area is assigned"
                   "                 to all nodes representing the mass wasting area.",
        },
        "landslide__factor_of_safety": {
            "dtype": float, "intent": "out", "optional": False, "units": "-",
            "mapping": "node",
            "doc": "infinite-slope factor of safety with the forces of the block rule "
                   "(static friction decayed by the absorbed water, cohesion, water weight)",
        },
        "landslide__unstable_mask": {
            "dtype": bool, "intent": "out", "optional": False, "units": "-",
            "mapping": "node", "doc": "node carries blocks of an active unstable patch",
        },
        "landslide__failed": {
            "dtype": bool, "intent": "out", "optional": False, "units": "-",
            "mapping": "node",
            "doc": "soil of the node moved farther than the failure displacement",
        },
        "landslide__displacement": {
            "dtype": float, "intent": "out", "optional": False, "units": "m",
            "mapping": "node",
            "doc": "mean horizontal displacement of the blocks that started at the node",
        },
        "landslide__trigger_time": {
            "dtype": float, "intent": "out", "optional": False, "units": "s",
            "mapping": "node",
            "doc": "model time at which the first block of the node moved (NaN: never)",
        },
        "landslide__erosion": {
            "dtype": float, "intent": "out", "optional": False, "units": "m",
            "mapping": "node", "doc": "Total erosion caused by landsliding ",
        },
        "landslide__deposition": {
            "dtype": float, "intent": "out", "optional": False, "units": "m",
            "mapping": "node", "doc": "Total deposition of derived sediment",
        },
    }

    _DEFAULTS = {
        "friction_angle_deg": 32.0, "cohesion_pa": 2000.0, "soil_density": 1800.0,
        "wet_friction_ratio": 0.8, "dynamic_friction_ratio": 0.85, "wetting_depth_m": 0.05,
        "youngs_modulus_pa": 5e6, "tensile_strength_pa": 2000.0, "damping_per_s": 0.1,
        "v_threshold_m_per_s": 0.01, "blocks_per_cell": 2.0, "seed_fs": 1.3,
        "halo_cells": 1, "failure_displacement_m": 0.5, "md_dt_s": None,
        "update_topography": False, "seed": 0, "client": None,
    }

    def __init__(self, grid, **kwargs):
        if not isinstance(grid, RasterModelGrid):
            raise ValueError(
                f"MDShallowLandslider needs a RasterModelGrid, got {type(grid).__name__}")
        unknown = sorted(set(kwargs) - set(self._DEFAULTS))
        if unknown:
            raise ValueError(f"MDShallowLandslider: unknown keyword(s) {unknown}; "
                             f"valid: {sorted(self._DEFAULTS)}")
        self._opts = {**self._DEFAULTS, **kwargs}
        _check_options(self._opts)
        from .ensemble import _client

        self._client = _client(self._opts["client"])[0]
        super().__init__(grid)
        created = [n for n in self._info if "out" == self._info[n]["intent"]
                   and n not in grid.at_node]
        self.initialize_output_fields()
        if "landslide__trigger_time" in created:
            grid.at_node["landslide__trigger_time"][:] = np.nan
        n = grid.number_of_nodes
        self._time_s = 0.0
        self._water_m = np.zeros(n)  # absorbed water depth per node
        self._base_m = grid.at_node["soil__depth"].astype(float).copy()
        self._written_m = self._base_m.copy()
        self._dissolved_change_m = np.zeros(n)
        self._slide_change_m = np.zeros(n)
        self._exported_dissolved_m3 = 0.0
        self._infiltration_last = None
        self._sources_done = False
        self._patches: list[_Patch] = []
        self._n_patches_made = 0
        if self._inputs_valid():
            self._write_factor_of_safety()

    # ----------------------------------------------------------- properties

    @property
    def exported_volume(self) -> float:
        """Soil volume (m3) carried off the grid by blocks so far."""
        exported = self._exported_dissolved_m3
        for patch in self._patches:
            X, Y = patch.map_positions()
            off = self._node_at(X, Y) < 0
            exported += float(patch.volume_m3[off].sum())
        return exported

    @property
    def n_active_patches(self) -> int:
        """Patches whose blocks are still on the move or waiting to trigger."""
        return len(self._patches)

    @property
    def time(self) -> float:
        """Model time (s) since the component was made."""
        return self._time_s

    # ------------------------------------------------------------------ run

    def run_one_step(self, dt):
        """Advance by ``dt`` seconds (wet, screen, seed, slide, write back)."""
        if isinstance(dt, bool) or not (isinstance(dt, int | float) and math.isfinite(dt)
                                        and dt > 0):
            raise ValueError(f"dt must be a finite number of seconds > 0, got {dt!r}")
        self._check_inputs()  # nothing changes before the inputs are known to be good
        grid = self._grid
        depth = grid.at_node["soil__depth"]
        self._base_m += depth - self._written_m  # soil changed by other components
        rate = self._water_rate(float(dt))
        water_end = self._water_m + rate * dt
        fs_end = self._fs(water_end, depth)
        if not self._sources_done:
            self._seed_sources()
            self._sources_done = True
        self._seed(fs_end < self._opts["seed_fs"])
        target = self._time_s + dt
        self._advance_patches(rate, target)
        self._water_m = water_end
        self._time_s = target
        self._write_back()
        self._dissolve_rested()

    # -------------------------------------------------------------- inputs

    def _field(self, name):
        return self._grid.at_node[name] if name in self._grid.at_node else None

    def _inputs_valid(self) -> bool:
        try:
            self._check_inputs()
        except (ValueError, FieldError):
            return False
        return True

    def _check_inputs(self):
        for name in _FLOAT_INPUTS:
            values = self._field(name)
            if values is None:
                continue
            if values.dtype != np.float64:
                raise FieldError(f"{name} must be float64, got {values.dtype}")
            bad = ~np.isfinite(values)
            if bad.any():
                raise ValueError(f"{name} has non-finite values, e.g. {values[bad][0]!r} at "
                                 f"node {int(np.flatnonzero(bad)[0])}")
        rules = {
            "soil__depth": (lambda v: v >= 0, "must be >= 0"),
            "topographic__slope": (lambda v: v >= 0,
                                   "must be a tangent >= 0 (slope below 90 degrees)"),
            "rainfall__flux": (lambda v: v >= 0, "must be >= 0"),
            "soil__density": (lambda v: v > 0, "must be > 0"),
            "soil__internal_friction_angle": (lambda v: (v >= 0) & (v < 90),
                                              "must lie in [0, 90) degrees"),
            "soil__mode_total_cohesion": (lambda v: v >= 0, "must be >= 0"),
        }
        for name, (ok, rule) in rules.items():
            values = self._field(name)
            if values is None:
                continue
            bad = ~ok(values)
            if bad.any():
                k = int(np.flatnonzero(bad)[0])
                raise ValueError(f"{name} {rule}: value {values[k]!r} at node {k}")

    def _node_param(self, name, default):
        values = self._field(name)
        return np.full(self._grid.number_of_nodes, float(default)) if values is None else values

    def _water_rate(self, dt):
        """Water absorbed per second at each node during this step (m/s)."""
        infiltration = self._field("soil_water_infiltration__depth")
        if infiltration is not None:
            last = (np.zeros_like(infiltration) if self._infiltration_last is None
                    else self._infiltration_last)
            self._infiltration_last = infiltration.copy()
            return np.maximum(infiltration - last, 0.0) / dt
        rain = self._field("rainfall__flux")
        if rain is None:
            return np.zeros(self._grid.number_of_nodes)
        return rain * _MM_PER_HR

    # ---------------------------------------------------------------- screen

    def _slope_and_direction(self):
        grid = self._grid
        dzdx, dzdy = cp.surface_gradient(grid.shape, grid.dx, grid.dy,
                                         grid.at_node["topographic__elevation"])
        slope = self._field("topographic__slope")
        grad = np.hypot(dzdx, dzdy)
        if slope is None:
            slope = grad
        with np.errstate(invalid="ignore", divide="ignore"):
            down_x = np.where(grad > 0, -dzdx / grad, 1.0)
            down_y = np.where(grad > 0, -dzdy / grad, 0.0)
        return slope, down_x, down_y, dzdx, dzdy

    def _fs(self, water_m, depth_m):
        o = self._opts
        tan_phi = np.tan(np.radians(self._node_param("soil__internal_friction_angle",
                                                     o["friction_angle_deg"])))
        mu = cp.wet_friction_coefficient(tan_phi, water_m, o["wet_friction_ratio"],
                                         o["wetting_depth_m"])
        slope = self._slope_and_direction()[0]
        return cp.factor_of_safety(slope, depth_m,
                                   water_m, self._node_param("soil__density",
                                                             o["soil_density"]),
                                   mu, self._node_param("soil__mode_total_cohesion",
                                                        o["cohesion_pa"]))

    def _write_factor_of_safety(self):
        fs = self._fs(self._water_m, self._grid.at_node["soil__depth"])
        self._grid.at_node["landslide__factor_of_safety"][:] = fs

    # ------------------------------------------------------------------ seed

    def _occupied(self):
        taken = np.zeros(self._grid.number_of_nodes, dtype=bool)
        for patch in self._patches:
            taken[patch.origin] = True
            under = self._node_at(*patch.map_positions())
            taken[under[under >= 0]] = True
        return taken

    def _seedable(self):
        grid = self._grid
        ok = np.zeros(grid.number_of_nodes, dtype=bool)
        ok[grid.core_nodes] = True
        return ok & (grid.at_node["soil__depth"] > 0) & ~self._occupied()

    def _seed(self, unstable):
        seedable = self._seedable()
        if not (unstable & seedable).any():
            return
        labels, n = cp.label_patches(self._grid.shape, unstable & seedable,
                                     self._opts["halo_cells"])
        terrain = self._slope_and_direction()
        for k in range(1, n + 1):
            nodes = np.flatnonzero((labels == k) & seedable)
            if nodes.size:
                self._make_patch(nodes, terrain, residual=None)

    def _seed_sources(self):
        ids = self._field("mass__wasting_id")
        if ids is None:
            return
        seedable = self._seedable()
        terrain = self._slope_and_direction()
        for source in np.unique(ids[ids > 0]):
            nodes = np.flatnonzero((ids == source) & seedable)
            if nodes.size:
                self._make_patch(nodes, terrain,
                                 residual=np.isin(np.arange(ids.size), nodes))

    def _make_patch(self, nodes, terrain, residual):
        """Seed one patch; ``terrain`` is :meth:`_slope_and_direction` of this step."""
        grid, o = self._grid, self._opts
        slope, down_x, down_y, dzdx, dzdy = terrain
        frame = cp.PlaneFrame.of_patch(grid.x_of_node, grid.y_of_node, dzdx, dzdy, nodes)
        spacing = min(grid.dx, grid.dy) / o["blocks_per_cell"]
        x, y, under = cp.seed_lattice(grid.shape, grid.dx, grid.dy, grid.xy_of_lower_left,
                                      frame, nodes, spacing)
        if x.size == 0:
            return
        count = np.bincount(under, minlength=grid.number_of_nodes)
        area = grid.dx * grid.dy / count[under]
        depth = grid.at_node["soil__depth"]
        density = self._node_param("soil__density", o["soil_density"])
        volume = depth[under] * area
        mass = density[under] * volume
        keep = mass > 0
        x, y, under, area, volume, mass = (a[keep] for a in (x, y, under, area, volume, mass))
        if x.size == 0:
            return
        cos_node = 1.0 / np.sqrt(1.0 + slope[under] ** 2)
        z_mean = float(np.mean(depth[under]))
        stiffness = o["youngs_modulus_pa"] * z_mean * frame.cos_slope * spacing
        md_dt = o["md_dt_s"] or min(0.05, 0.05 * math.sqrt(mass.min() * spacing / stiffness))
        tan_phi = np.tan(np.radians(self._node_param("soil__internal_friction_angle",
                                                     o["friction_angle_deg"])))
        layers = cp.node_layers(frame, tan_phi,
                                self._node_param("soil__mode_total_cohesion", o["cohesion_pa"]),
                                slope, down_x, down_y, o["wet_friction_ratio"],
                                o["dynamic_friction_ratio"], residual)
        surface = cp.patch_surface(grid.shape, grid.dx, grid.dy, grid.xy_of_lower_left, frame,
                                   layers, min(grid.dx, grid.dy))
        params = Parameters(
            slope_deg=frame.slope_deg, g=cp.G, dt=md_dt, spacing=spacing,
            mass_mean=float(mass.mean()), mass_sd=0.0, water_per_step=0.0, w0=0.0,
            mu_s=float(np.mean(layers[0, nodes])), mu_slow=float(np.mean(layers[1, nodes])),
            mu_d=float(np.mean(layers[2, nodes])), mu_dlow=float(np.mean(layers[3, nodes])),
            friction_sd=0.0, cohesion_mean=float(np.mean(layers[4, nodes])), cohesion_sd=0.0,
            zone_size=min(grid.dx, grid.dy), stiffness=stiffness, exponent=1.0,
            cutoff=math.sqrt(2.0) * spacing, viscosity=0.0,
            v_threshold=o["v_threshold_m_per_s"])
        model = BlockModel(
            x, y, mass, params, water=cp.WATER_DENSITY * self._water_m[under] * area,
            seed=o["seed"] + self._n_patches_made, surface=surface,
            water_ref=cp.WATER_DENSITY * o["wetting_depth_m"] * area, area=area / cos_node,
            drag=o["damping_per_s"] * mass,
            break_force=o["tensile_strength_pa"] * z_mean * frame.cos_slope * spacing,
            contact_attraction=False)
        X0, Y0 = frame.to_map(x, y)
        displacement = self._grid.at_node["landslide__displacement"]
        patch = _Patch(frame, model, under, volume, area, X0, Y0, self._time_s, md_dt,
                       displacement_before=displacement[under].copy())
        self._base_m[under] = 0.0  # a seeded node hands all its soil to its blocks
        self._patches.append(patch)
        self._n_patches_made += 1

    # ---------------------------------------------------------------- advance

    def _node_at(self, X, Y):
        g = self._grid
        return cp.node_at(g.shape, g.dx, g.dy, g.xy_of_lower_left, X, Y)

    def _advance_patches(self, rate_m_per_s, target_s):
        jobs = []
        for patch in self._patches:
            n_steps = int(math.floor((target_s - patch.time_s) / patch.md_dt_s + 1e-9))
            if n_steps <= 0:
                continue
            under = self._node_at(*patch.map_positions())
            rate = np.where(under >= 0, rate_m_per_s[np.maximum(under, 0)], 0.0)
            jobs.append((patch, cp.WATER_DENSITY * rate * patch.area_m2 * patch.md_dt_s,
                         n_steps))
        if self._client is None or len(jobs) == 0:
            models = [burst(patch.model, rate, n) for patch, rate, n in jobs]
        else:
            futures = [self._client.submit(burst, patch.model, rate, n, pure=False,
                                           retries=3) for patch, rate, n in jobs]
            models = self._client.gather(futures)
        for (patch, _, _), model in zip(jobs, models, strict=True):
            patch.model = model
            patch.had_motion |= bool(np.isfinite(model.trigger_time).any())

    # ------------------------------------------------------------ write back

    def _write_back(self):
        grid, o = self._grid, self._opts
        n = grid.number_of_nodes
        cell_area = grid.dx * grid.dy
        arrived = np.zeros(n)
        left = np.zeros(n)
        at = grid.at_node
        for patch in self._patches:
            X, Y = patch.map_positions()
            under = self._node_at(X, Y)
            on = under >= 0
            np.add.at(arrived, under[on], patch.volume_m3[on] / cell_area)
            np.add.at(left, patch.origin, patch.volume_m3 / cell_area)
            moved = np.hypot(X - patch.x0_map, Y - patch.y0_map)
            count = np.bincount(patch.origin, minlength=n)
            mean_moved = np.bincount(patch.origin, weights=moved, minlength=n)
            nodes = np.flatnonzero(count)
            disp = at["landslide__displacement"]
            first = np.full(n, np.nan)
            np.fmin.at(first, patch.origin, patch.start_s + patch.model.trigger_time)
            disp[patch.origin] = patch.displacement_before + (mean_moved / np.maximum(count, 1)
                                                              )[patch.origin]
            trig = at["landslide__trigger_time"]
            trig[nodes] = np.fmin(trig[nodes], first[nodes])
            at["landslide__failed"][nodes] |= disp[nodes] > o["failure_displacement_m"]
        depth = at["soil__depth"]
        new_depth = self._base_m + arrived
        slide_change = self._dissolved_change_m + arrived - left
        if o["update_topography"]:
            at["topographic__elevation"] += slide_change - self._slide_change_m
        self._slide_change_m = slide_change
        depth[:] = new_depth
        self._written_m = new_depth.copy()
        at["landslide__erosion"][:] = np.maximum(-slide_change, 0.0)
        at["landslide__deposition"][:] = np.maximum(slide_change, 0.0)
        self._write_factor_of_safety()

    def _dissolve_rested(self):
        cell_area = self._grid.dx * self._grid.dy
        keep = []
        for patch in self._patches:
            if patch.had_motion and not patch.model.moving.any():
                under = self._node_at(*patch.map_positions())
                on = under >= 0
                np.add.at(self._base_m, under[on], patch.volume_m3[on] / cell_area)
                np.add.at(self._dissolved_change_m, under[on], patch.volume_m3[on] / cell_area)
                np.subtract.at(self._dissolved_change_m, patch.origin,
                               patch.volume_m3 / cell_area)
                self._exported_dissolved_m3 += float(patch.volume_m3[~on].sum())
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
        from .state import _write_state

        _write_state(self, path)

    @classmethod
    def load(cls, path):
        """A component, on a new grid holding the saved fields, that continues bit for bit."""
        from .state import _read_state

        return _read_state(cls, path)


def burst(model, water_rate, n_steps):
    """One patch's block-model burst: a pure task (model in, advanced model out).

    Examples
    --------
    >>> from landlab_mdslide.md import PAPER, BlockModel
    >>> burst(BlockModel.lattice(4, 3, PAPER), 0.0, 25).step
    25
    """
    model.set_water_rate(water_rate)
    model.advance(n_steps)
    return model


def _check_options(o):
    positive = ("soil_density", "wetting_depth_m", "youngs_modulus_pa", "blocks_per_cell",
                "seed_fs", "failure_displacement_m")
    non_negative = ("cohesion_pa", "tensile_strength_pa", "damping_per_s",
                    "v_threshold_m_per_s")
    for name in positive + non_negative + ("friction_angle_deg", "wet_friction_ratio",
                                           "dynamic_friction_ratio"):
        value = o[name]
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
                value):
            raise ValueError(f"{name} must be a finite number, got {value!r}")
    for name in positive:
        if not o[name] > 0:
            raise ValueError(f"{name} must be > 0, got {o[name]!r}")
    for name in non_negative:
        if o[name] < 0:
            raise ValueError(f"{name} must be >= 0, got {o[name]!r}")
    if not 0 <= o["friction_angle_deg"] < 90:
        raise ValueError(f"friction_angle_deg must lie in [0, 90), got {o['friction_angle_deg']}")
    for name in ("wet_friction_ratio", "dynamic_friction_ratio"):
        if not 0 < o[name] <= 1:
            raise ValueError(f"{name} must lie in (0, 1], got {o[name]!r}")
    if int(o["halo_cells"]) != o["halo_cells"] or o["halo_cells"] < 0:
        raise ValueError(f"halo_cells must be an integer >= 0, got {o['halo_cells']!r}")
    if o["md_dt_s"] is not None and not (isinstance(o["md_dt_s"], int | float)
                                         and o["md_dt_s"] > 0):
        raise ValueError(f"md_dt_s must be None or > 0, got {o['md_dt_s']!r}")
