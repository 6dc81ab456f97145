"""`BlockModel`: the paper's 2D block model, owning its arrays and running the kernels.

The class is assembled from three parts: construction, properties and the state object here,
the block editing of :mod:`.editing` and the runs of :mod:`.running`.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from . import _kernels as K
from ._checks import (
    MIN_DISTANCE_FRACTION,
    block_array,
    bond_stable_dt,
    check_stability,
    raise_on,
    truncated_normal,
)
from ._checks import threads as threads_of
from .arrays import (
    XY,
    Neighbours,
    StepParams,
    System,
    bond_tables,
    new_kinematics,
    new_ledger,
)
from .editing import BlockEditing, block_props, close_pairs
from .parameters import BOND_RULES, CUTOFF_TOLERANCE, BlockParameters, Parameters, warn_if_held
from .running import DROP_BROKEN_FRACTION, PARALLEL_MIN_BLOCKS, Running
from .snapshot import model_from_state, model_state
from .surface import Surface
from .zones import ground

__all__ = [
    "DROP_BROKEN_FRACTION",
    "MIN_DISTANCE_FRACTION",
    "PARALLEL_MIN_BLOCKS",
    "SKIN_FRACTION",
    "BlockModel",
    "kernels_compiled",
]

#: Verlet-list skin as a fraction of the spacing.
SKIN_FRACTION = 0.3


def _kinematic(name, doc):
    """Return a settable property for the model's array ``name`` (:class:`~.arrays.Kinematics`)."""
    return property(
        lambda self: getattr(self._kin, name),
        lambda self, value: self._set_kinematics(name, value),
        doc=doc,
    )


def _step_params(params, break_force, contact_attraction, contact_damping) -> StepParams:
    """Return the :class:`~.arrays.StepParams` of ``params`` and the constructor's options."""
    if not (break_force > 0):
        raise ValueError(f"break_force must be > 0 (inf: cutoff only), got {break_force!r}")
    if not (contact_damping >= 0):
        raise ValueError(f"contact_damping must be >= 0, got {contact_damping!r}")
    return StepParams(
        dt=float(params.dt),
        spacing=float(params.spacing),
        stiffness=float(params.stiffness),
        exponent=float(params.exponent),
        cutoff=float(params.cutoff),
        v_threshold=float(params.v_threshold),
        break_force=float(break_force),
        min_distance=float(MIN_DISTANCE_FRACTION * params.spacing),
        skin=float(SKIN_FRACTION * params.spacing),
        contact_attraction=bool(contact_attraction),
        contact_damping=float(contact_damping),
        bond_rule=BOND_RULES.index(params.bond_rule),
    )


class BlockModel(BlockEditing, Running):
    """Blocks on the tangent plane of a slope: gravity, wet friction, 2-1 bonds, stick/slip.

    ``x`` points downslope, ``y`` across. Each block carries its dry mass and absorbed water;
    the sliding surface (:class:`~landlab_mdslide.md.surface.Surface`) carries friction,
    cohesion and gravity per zone. Pairs within the cutoff at construction become *bonds*
    whose rest length is their initial distance, so the initial state is force-free (the
    paper: "the system is prepared in equilibrium"); contacts made later use rest length
    ``params.spacing``. A bond breaks past ``rest * cutoff / spacing`` or, with
    ``params.bond_rule = "cutoff"`` (the paper's literal single interaction range), past
    ``cutoff``. See ``docs/model.md`` for every equation.

    Parameters
    ----------
    x, y : array_like of float, shape (n,)
        Block positions in the tangent plane (length).
    mass : array_like of float, shape (n,)
        Dry masses ``m_i`` (> 0).
    params : Parameters or BlockParameters
        :class:`Parameters` (the paper preset) also give the defaults of the water, the rates
        and the rough surface; :class:`BlockParameters` hold only what the block model itself
        uses (step, pair law, drag, sticking speed): then ``surface`` is required and the
        water rate defaults to 0, its wetting scale to ``inf`` (no decay).
    vx, vy : array_like of float, optional
        Initial velocities (default 0). Blocks with a non-zero velocity start as moving.
    water : array_like of float, optional
        Initial absorbed water ``w_i`` (mass, >= 0; default 0).
    seed : int
        Seed of the rough surface (``numpy.random.default_rng`` through a ``SeedSequence``).
    quiescent_skip : bool
        While every block is static, jump to the next trigger instead of stepping.
    surface : Surface, optional
        The sliding surface; default a rough plane drawn from ``params`` and ``seed`` that
        covers the blocks, padded downslope by twice their extent plus ten zones.
    water_rate : array_like of float, optional
        Water absorbed per step by each block (default ``params.water_per_step``, 0 for
        :class:`BlockParameters`).
    water_ref : array_like of float, optional
        Per-block wetting scale of the friction decay (default ``params.water_ref``, ``inf``
        for :class:`BlockParameters`).
    area : array_like of float, optional
        Per-block factor of the surface's cohesion (default 1: in paper mode the cohesion is
        a force per block; the grid component stores a stress and passes each block's area).
    drag : array_like of float, optional
        Per-block viscous coefficient (default ``params.viscosity``).
    break_force : float
        Tension (force) above which a bond breaks, beside the geometric rule of
        ``params.bond_rule``; default ``inf``, the paper's rule (geometric only).
    contact_attraction : bool
        Whether unbonded pairs attract within the cutoff (the paper's law, default) or only
        repel while closer than ``spacing`` (granular contacts, used by the grid component).
    stiffness_scale : array_like of float, optional
        Per-block factor of the pair stiffness and break force; a pair uses the smaller of its
        two blocks' (default 1; the grid component passes the soil thickness).
    turbulence : array_like of float, optional
        Per-block Voellmy coefficient ``g / (xi h)`` (1 / length): moving blocks feel the
        extra deceleration ``turbulence |v|^2`` against their velocity (default 0, the paper's
        Coulomb friction).
    dynamic_friction : tuple of array_like, optional
        ``(dry, wet)`` dynamic friction coefficients carried by each block (the moving soil's
        own rheology, decaying from dry to wet with the block's water like paper eq. 4),
        instead of the surface's ``mu_d, mu_dlow`` (default).
    bond_range : float, optional
        Pairs closer than this at construction are bonded (default ``params.cutoff``).
    contact_damping : float
        Damping ratio ``zeta`` of a normal dashpot on bonds and pressed contacts (default 0,
        the paper's undamped law; see :func:`~landlab_mdslide.md.forces.dashpot_per_length`).
    threads : int, optional
        Threads for models of at least :data:`PARALLEL_MIN_BLOCKS` blocks (default: numba's
        thread count, ``NUMBA_NUM_THREADS``). The result is the same to the bit for any
        thread count: each block sums its own pair forces in a fixed order.

    Raises
    ------
    ValueError
        On invalid block input, or when ``params.dt`` is beyond the stability limit of the
        bonds (:meth:`stable_dt`).

    Examples
    --------
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> model = BlockModel.lattice(20, 10, Parameters(), seed=0)
    >>> model.n_blocks, float(abs(model.pair_force_vectors[0]).max())  # force-free start
    (200, 0.0)
    >>> ds = model.run(400, record_every=100)
    >>> ds.sizes["time"], ds.sizes["block"]
    (4, 200)
    >>> float(ds.trigger_time.min()), int(ds.n_moving[-1])  # a few blocks slide
    (2.67, 9)
    """

    def __init__(self, x, y, mass, params, *, vx=None, vy=None, water=None, seed=0,
                 quiescent_skip=True, surface=None, water_rate=None, water_ref=None, area=None,
                 drag=None, break_force=math.inf, contact_attraction=True, stiffness_scale=None,
                 turbulence=None, dynamic_friction=None, bond_range=None, contact_damping=0.0,
                 threads=None):  # fmt: skip
        if not isinstance(params, BlockParameters):  # Parameters are BlockParameters too
            raise ValueError(
                f"params must be a Parameters or BlockParameters instance, got {type(params)!r}"
            )
        paper = isinstance(params, Parameters)
        if surface is None and not paper:
            raise ValueError(
                "surface is required with BlockParameters (Parameters draw the paper's rough "
                "plane)"
            )
        x = block_array("x", x)
        n = x.size
        y = block_array("y", y, n)
        self.params = params
        self.seed = int(seed)
        self.quiescent_skip = bool(quiescent_skip)
        vx = block_array("vx", 0.0 if vx is None else vx, n)
        self._kin = new_kinematics(x, y, vx, block_array("vy", 0.0 if vy is None else vy, n))
        values = {"mass": mass, "water": 0.0 if water is None else water, "drag": drag}
        values["water_rate"] = (
            (params.water_per_step if paper else 0.0) if water_rate is None else water_rate
        )
        values["water_ref"] = (
            (params.water_ref if paper else math.inf) if water_ref is None else water_ref
        )
        values["area"] = 1.0 if area is None else area
        values["stiffness_scale"] = 1.0 if stiffness_scale is None else stiffness_scale
        values["turbulence"] = 0.0 if turbulence is None else turbulence
        self._blocks = block_props(n, params, {**values, "dynamic_friction": dynamic_friction})
        self.edge_reached = False
        self._step_params = _step_params(params, break_force, contact_attraction, contact_damping)
        self.surface = self._own_surface(surface, dynamic_friction)
        self._ledger = new_ledger(n, int(self.moving_flags.sum()))
        self._make_bonds(params.cutoff if bond_range is None else float(bond_range))
        self.threads = threads_of(threads)
        self._check_stability()
        self._rebuild_pairs()
        self._info = np.zeros(4, dtype=np.int64)
        self._prime()
        self._ledger.nlist[1] = 0  # list and forces are fresh: nothing pending

    def _own_surface(self, surface, dynamic_friction):
        """Return the given ``surface``, checked, or the rough plane drawn from the parameters."""
        if surface is None:
            if dynamic_friction is None:  # the blocks will take the plane's
                warn_if_held(self.params)
            return Surface.rough_plane(self.params, self._surface_bounds(), self._rng(1))
        if not isinstance(surface, Surface):
            raise ValueError(f"surface must be a Surface, got {type(surface)!r}")
        return surface

    @classmethod
    def lattice(cls, nx, ny, params, seed=0, quiescent_skip=True, **kwargs):
        """Build the paper's regular square lattice: ``nx`` blocks downslope by ``ny`` across.

        Block ``i`` sits at ``(i // ny, i % ny) * spacing``; masses are drawn from a normal
        law ``(mass_mean, mass_sd)`` truncated to positive values (negative draws are drawn
        again), from the first child of ``SeedSequence(seed)``; the surface uses the second.

        Examples
        --------
        >>> model = BlockModel.lattice(3, 2, Parameters(mass_sd=0.0))
        >>> model.x.tolist(), model.y.tolist()
        ([0.0, 0.0, 1.0, 1.0, 2.0, 2.0], [0.0, 1.0, 0.0, 1.0, 0.0, 1.0])
        >>> model.n_bonds  # 7 axial + 2 x 2 diagonal
        11
        """
        if not isinstance(params, Parameters):
            raise ValueError(
                "BlockModel.lattice needs Parameters (the paper's masses and rough plane), got "
                f"{type(params)!r}"
            )
        for name, value in (("nx", nx), ("ny", ny)):
            if int(value) != value or value < 1:
                raise ValueError(f"{name} must be a positive integer, got {value!r}")
        nx, ny = int(nx), int(ny)
        ix, iy = np.divmod(np.arange(nx * ny), ny)
        rng = np.random.default_rng(np.random.SeedSequence(int(seed)).spawn(2)[0])
        mass = truncated_normal(rng, params.mass_mean, params.mass_sd, nx * ny)
        return cls(
            ix * params.spacing,
            iy * params.spacing,
            mass,
            params,
            seed=seed,
            quiescent_skip=quiescent_skip,
            **kwargs,
        )

    # ------------------------------------------------------------------ state

    # positions, velocities and moving flags: the model's own arrays (not copies)
    x = _kinematic("x", "Downslope position of each block on the tangent plane (length).")
    y = _kinematic("y", "Cross-slope position of each block on the tangent plane (length).")
    vx = _kinematic("vx", "Downslope velocity of each block (length per time).")
    vy = _kinematic("vy", "Cross-slope velocity of each block (length per time).")
    moving_flags = property(
        lambda self: self._kin.moving_flags,
        doc="1 where a block is moving, 0 where it sticks (uint8; :attr:`moving` as bools).",
    )
    x0 = property(
        lambda self: self._kin.x0,
        doc="Downslope position of each block when it joined the model (length; a view).",
    )
    y0 = property(
        lambda self: self._kin.y0,
        doc="Cross-slope position of each block when it joined the model (length; a view).",
    )

    def _set_kinematics(self, name, value):
        """Hand the model ``value`` as its array ``name`` (float64, one value per block)."""
        arr = np.ascontiguousarray(value, dtype=np.float64)
        if arr.shape != (self.n_blocks,):
            raise ValueError(f"{name} must have shape ({self.n_blocks},), got {arr.shape}")
        if not arr.flags.writeable:
            raise ValueError(f"{name} must be a writeable array (the model updates it)")
        self._kin = self._kin._replace(**{name: arr})

    @property
    def n_blocks(self) -> int:
        """Number of blocks."""
        return self._kin.x.size

    @property
    def n_bonds(self) -> int:
        """Number of bonds made at construction."""
        return self._all_bonds.i.size

    def bonds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Return the bonds made so far as copies: ends ``i < j``, rest length, intact flag.

        Examples
        --------
        >>> model = BlockModel.lattice(2, 2, Parameters())
        >>> i, j, rest, alive = model.bonds()
        >>> i.tolist(), j.tolist(), alive.tolist()
        ([0, 0, 0, 1, 1, 2], [1, 2, 3, 2, 3, 3], [1, 1, 1, 1, 1, 1])
        >>> rest.round(3).tolist()
        [1.0, 1.0, 1.414, 1.414, 1.0, 1.0]
        """
        b = self._bond_record()
        intact = (b.alive == K.BOND_INTACT).astype(np.uint8)
        return b.i.copy(), b.j.copy(), b.rest_table[b.rest_kind], intact

    @property
    def n_broken(self) -> int:
        """Bonds broken so far."""
        return int(self._ledger.counters[3])

    @property
    def step(self) -> int:
        """Steps done so far."""
        return int(self._ledger.clock[0])

    @property
    def time(self) -> float:
        """Model time (``step * dt``)."""
        return self.step * self.params.dt

    @property
    def mass(self) -> np.ndarray:
        """Dry mass of each block (a view)."""
        return self._blocks[K.MASS]

    @property
    def moving(self) -> np.ndarray:
        """Whether each block is moving (a copy)."""
        return self.moving_flags.astype(bool)

    @property
    def water(self) -> np.ndarray:
        """Absorbed water of each block now (mass)."""
        b = self._blocks
        return b[K.WATER_BASE] + (self.step - self._ledger.clock[1]) * b[K.WATER_RATE]

    def wet_mass_at(self, steps) -> np.ndarray:
        """Return ``m* = m + w`` of each block at each of ``steps``, shape ``(steps, blocks)``.

        With the water rates of now: the weights of a run's records.

        Examples
        --------
        >>> model = BlockModel.lattice(2, 1, Parameters(mass_sd=0.0, water_per_step=0.5))
        >>> model.wet_mass_at([0, 2]).tolist()
        [[1.0, 1.0], [2.0, 2.0]]
        """
        b = self._blocks
        schedule = np.outer(np.asarray(steps) - self._ledger.clock[1], b[K.WATER_RATE])
        return b[K.MASS] + b[K.WATER_BASE] + schedule

    @property
    def trigger_time(self) -> np.ndarray:
        """Model time at which each block first moved; NaN if it never did."""
        t = self._kin.trigger_step * self.params.dt
        return np.where(self._kin.trigger_step >= 0, t, np.nan)

    @property
    def pair_force_vectors(self) -> tuple[np.ndarray, np.ndarray]:
        """Sum of pair forces on each block at the last step (copies)."""
        return self._kin.fx.copy(), self._kin.fy.copy()

    def potential_energy(self) -> float:
        """Total pair energy now (see :func:`landlab_mdslide.md.forces.pair_energy`)."""
        pos = XY(self.x, self.y)
        kscale = self._blocks[K.STIFFNESS_SCALE]
        return float(
            K.potential_energy(pos, kscale, self._bonds, self._neighbours(), self._step_params)
        )

    def loads(self) -> tuple[np.ndarray, np.ndarray]:
        """Return, per block, ``|F_a|`` and the static threshold ``F_s + c'`` now.

        Paper eq. "condition": a static block starts to move where the first reaches the
        second.

        Examples
        --------
        >>> model = BlockModel.lattice(3, 2, Parameters(friction_sd=0.0, cohesion_sd=0.0))
        >>> force, threshold = model.loads()
        >>> bool((force < threshold).all())  # dry: everything holds
        True
        """
        out = (np.empty(self.n_blocks), np.empty(self.n_blocks))
        K.block_loads(self._ledger.clock, self._kin, self._blocks, self._ground(), out)
        return out

    # ------------------------------------------------------------ save/load

    def state(self) -> xr.Dataset:
        """Return the whole model state as a Dataset; :meth:`from_state` continues it exactly.

        The public state object (its layout: :mod:`landlab_mdslide.md.snapshot`). The Dataset
        holds copies: a snapshot that later steps leave alone.

        Examples
        --------
        >>> a = BlockModel.lattice(8, 4, Parameters(), seed=3)
        >>> _ = a.run(150)
        >>> b = BlockModel.from_state(a.state())
        >>> bool((a.run(100).x == b.run(100).x).all())
        True
        """
        return model_state(self)

    @classmethod
    def from_state(cls, state: xr.Dataset) -> BlockModel:
        """Rebuild a model saved with :meth:`state` (e.g. after a netCDF round trip).

        The model owns copies of the arrays: running it leaves ``state`` alone. A state that
        does not fit together raises ``ValueError``.
        """
        return model_from_state(cls, state)

    # ------------------------------------------------------------ the kernels' groups

    def _neighbours(self):
        return Neighbours(self._ledger.nbr_ptr, self._ledger.nbr_j)

    def _ground(self):
        """Return the :class:`~.zones.Ground` of the surface, made once per surface."""
        cached = getattr(self, "_ground_of", None)
        if cached is None or cached[0] is not self.surface:
            zones, skin = self.surface.zones, self._step_params.skin
            self._ground_of = (self.surface, ground(zones, self.surface.geometry, skin))
        return self._ground_of[1]

    def _system(self):
        """Return the :class:`~.arrays.System` the kernels step."""
        return System(self._kin, self._blocks, self._bonds, self._ground(), self._step_params)

    def _prime(self):
        """Compute the forces and accelerations of the current state, before the next step."""
        status = K.prime(self._system(), self._ledger, self._info)
        raise_on(status, self._info, self.params)

    def _resize_ledger(self):
        """Fit the neighbour list to a changed number of blocks (rebuilt now)."""
        self._ledger.counters[0] = int(self.moving_flags.sum())
        self._ledger = self._ledger._replace(nbr_ptr=np.zeros(self.n_blocks + 1, np.int32))
        self._rebuild_pairs()

    def _rebuild_pairs(self):
        """Build the neighbour list now; the kernel rebuilds it again at its next step.

        The rebuild there (same positions, so the same list) recomputes the pair forces, in
        case the positions were changed from outside.
        """
        r_list = self.params.cutoff * (1.0 + CUTOFF_TOLERANCE) + self._step_params.skin
        nbr_j, count, ok = K.build_neighbours(
            self.x, self.y, r_list, self._bonds, self._ledger.nbr_ptr, self._ledger.nbr_j
        )
        self._ledger = self._ledger._replace(nbr_j=nbr_j)
        if not ok:
            raise ValueError(
                "the blocks spread over more than "
                f"{K.MAX_SPREAD:.0e} cutoffs: positions are not usable"
            )
        self._ledger.nlist[:] = (count, 1)
        self._ledger.drift[0] = 0.0

    def stable_dt(self) -> float:
        """Return the largest step the bonds allow: ``2 / omega_max`` (velocity Verlet).

        :func:`~landlab_mdslide.md.forces.stable_dt_bound` of the bonded blocks, with ``k_ij
        = b k s_ij / R_ij`` a bond's linear stiffness at rest (the 2-1 law's slope there,
        ``s_ij`` its stiffness scale) and ``m_i`` the dry mass (water only makes a block
        heavier). Contacts made later stiffen the pile further; a blow-up then still stops
        the run with an error.

        Examples
        --------
        >>> model = BlockModel.lattice(4, 4, Parameters(mass_sd=0.0))
        >>> round(model.stable_dt(), 4)  # 8 bonds of k = 4, masses 1: 2 / sqrt(2 * 27.3)
        0.2706
        """
        bi, bj, rest, _ = self.bonds()
        p, b = self.params, self._blocks
        return bond_stable_dt(
            (bi, bj, rest), p.exponent, p.stiffness, b[K.STIFFNESS_SCALE], b[K.MASS]
        )

    def _check_stability(self):
        check_stability(self.params, self._blocks, self.stable_dt())

    def replace_surface(self, surface) -> None:
        """Stand the blocks on ``surface`` from now on (a larger window of the same ground)."""
        if not isinstance(surface, Surface):
            raise ValueError(f"surface must be a Surface, got {type(surface)!r}")
        self.surface = surface
        self.edge_reached = False

    # -------------------------------------------------------------- internals

    def _rng(self, child):
        return np.random.default_rng(np.random.SeedSequence(self.seed).spawn(2)[child])

    def _surface_bounds(self):
        extent = max(self.x.max() - self.x.min(), self.params.spacing)
        pad = 2.0 * extent + 10.0 * self.params.zone_size
        return (self.x.min(), self.x.max() + pad, self.y.min(), self.y.max())

    def _set_bonds(self, bonds):
        """Take ``bonds`` as the bonds made so far, every one of them in the kernels' set."""
        self._all_bonds = self._bonds = bonds
        self._live_bonds = None  # the kernels' bond m is bond m of the record

    def _bond_record(self):
        """Return every bond made so far, with the flags the kernels left in their set."""
        if self._live_bonds is not None:
            self._all_bonds.alive[self._live_bonds] = self._bonds.alive
        return self._all_bonds

    def _make_bonds(self, bond_range):
        bi, bj = close_pairs(self.x, self.y, bond_range * (1.0 + CUTOFF_TOLERANCE))
        rest = np.hypot(self.x[bi] - self.x[bj], self.y[bi] - self.y[bj])
        self._set_bonds(bond_tables(bi, bj, rest, np.ones(bi.size, np.uint8), self.n_blocks))


def kernels_compiled() -> bool:
    """Tell whether numba's cache holds the block model's main kernel for this source.

    ``False`` when the first step will compile the kernels (a minute or two; they are cached
    in ``landlab_mdslide/md/__pycache__`` after), or when the cache cannot be read. It reads
    numba's cache index, whose layout is numba's own: a guess that is wrong only costs a
    notice.
    """
    try:
        return bool(K.advance_serial._cache._cache_file._load_index())
    except Exception:  # noqa: BLE001 - another numba's cache: say it may compile
        return False
