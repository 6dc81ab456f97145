"""`BlockModel`: the paper's 2D block model, owning its arrays and running the kernels."""

from __future__ import annotations

import functools
import math
import operator
import sys

import numba
import numpy as np
import xarray as xr
from tqdm.auto import tqdm

from . import _kernels as K
from ._noalias import disjoint
from .arrays import (
    KINEMATICS_DTYPES,
    LEDGER_DTYPES,
    Kinematics,
    Ledger,
    bond_tables,
    join_blocks,
    ledger_shapes,
    new_kinematics,
    new_ledger,
    select_blocks,
)
from .dataset import PAPER_UNITS, build_dataset
from .parameters import BOND_RULES, CUTOFF_TOLERANCE, BlockParameters, Parameters, warn_if_held
from .surface import Surface

#: Blocks closer than this fraction of the spacing mean the integration blew up.
MIN_DISTANCE_FRACTION = 0.1
#: Verlet-list skin as a fraction of the spacing.
SKIN_FRACTION = 0.3


def _all_or_nothing(method):
    """Make a method that changes the model's arrays change nothing when it raises."""

    @functools.wraps(method)
    def call(self, *args, **kwargs):
        groups = (self._kin, self._bonds, self._all_bonds, self._ledger)
        others = (self._blocks, self._live_bonds)
        saved = [[a.copy() for a in group] for group in groups] + [[self._blocks.copy()]]
        try:
            return method(self, *args, **kwargs)
        except BaseException:
            for group, copies in zip((*groups, others[:1]), saved, strict=True):
                for a, copy in zip(group, copies, strict=True):
                    a[...] = copy
            self._kin, self._bonds, self._all_bonds, self._ledger = groups
            self._blocks, self._live_bonds = others
            raise

    return call


def _kinematic(name, doc):
    """Return a settable property for the model's array ``name`` (:class:`~.arrays.Kinematics`)."""
    return property(
        lambda self: getattr(self._kin, name),
        lambda self, value: self._set_kinematics(name, value),
        doc=doc,
    )


class BlockModel:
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
        the paper's undamped law; see :func:`~landlab_mdslide.md._kernels._dashpot`).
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

    def __init__(
        self,
        x,
        y,
        mass,
        params,
        *,
        vx=None,
        vy=None,
        water=None,
        seed=0,
        quiescent_skip=True,
        surface=None,
        water_rate=None,
        water_ref=None,
        area=None,
        drag=None,
        break_force=math.inf,
        contact_attraction=True,
        stiffness_scale=None,
        turbulence=None,
        dynamic_friction=None,
        bond_range=None,
        contact_damping=0.0,
        threads=None,
    ):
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
        x = _block_array("x", x)
        n = x.size
        y = _block_array("y", y, n)
        self.params = params
        self.seed = int(seed)
        self.quiescent_skip = bool(quiescent_skip)
        self._kin = new_kinematics(
            x,
            y,
            _block_array("vx", 0.0 if vx is None else vx, n),
            _block_array("vy", 0.0 if vy is None else vy, n),
        )
        self._blocks = np.empty((K.N_BLOCK_PROPS, n))
        self._blocks[K.MASS] = _block_array("mass", mass, n, positive=True)
        self._blocks[K.WATER_BASE] = _block_array(
            "water", 0.0 if water is None else water, n, min_=0.0
        )
        self._blocks[K.WATER_RATE] = _block_array(
            "water_rate",
            (params.water_per_step if paper else 0.0) if water_rate is None else water_rate,
            n,
            min_=0.0,
        )
        self._blocks[K.WATER_REF] = _block_array(
            "water_ref",
            (params.water_ref if paper else math.inf) if water_ref is None else water_ref,
            n,
            positive=True,
            allow_inf=True,
        )
        self._blocks[K.AREA] = _block_array("area", 1.0 if area is None else area, n, min_=0.0)
        self._blocks[K.DRAG] = _block_array(
            "drag", params.viscosity if drag is None else drag, n, min_=0.0
        )
        self._blocks[K.STIFFNESS_SCALE] = _block_array(
            "stiffness_scale",
            1.0 if stiffness_scale is None else stiffness_scale,
            n,
            positive=True,
        )
        self._blocks[K.TURBULENCE] = _block_array(
            "turbulence", 0.0 if turbulence is None else turbulence, n, min_=0.0
        )
        self._blocks[[K.MU_DYN_DRY, K.MU_DYN_WET]] = _dynamic_friction(dynamic_friction, n)
        self.edge_reached = False
        if not (break_force > 0):
            raise ValueError(f"break_force must be > 0 (inf: cutoff only), got {break_force!r}")
        if surface is None:
            if dynamic_friction is None:  # the blocks will take the plane's
                warn_if_held(params)
            surface = Surface.rough_plane(params, self._surface_bounds(), self._rng(1))
        elif not isinstance(surface, Surface):
            raise ValueError(f"surface must be a Surface, got {type(surface)!r}")
        self.surface = surface
        self._fparams = np.zeros(K.N_FPARAMS)
        self._fparams[[K.DT, K.SPACING, K.STIFFNESS, K.EXPONENT, K.CUTOFF]] = (
            params.dt,
            params.spacing,
            params.stiffness,
            params.exponent,
            params.cutoff,
        )
        if not (contact_damping >= 0):
            raise ValueError(f"contact_damping must be >= 0, got {contact_damping!r}")
        self._fparams[
            [
                K.V_THRESHOLD,
                K.BREAK_FORCE,
                K.MIN_DISTANCE,
                K.SKIN,
                K.CONTACT_ATTRACTION,
                K.CONTACT_DAMPING,
            ]
        ] = (
            params.v_threshold,
            break_force,
            MIN_DISTANCE_FRACTION * params.spacing,
            SKIN_FRACTION * params.spacing,
            float(bool(contact_attraction)),
            float(contact_damping),
        )
        self._fparams[K.BOND_RULE] = BOND_RULES.index(params.bond_rule)
        self._ledger = new_ledger(n, int(self.moving_flags.sum()))
        self._make_bonds(params.cutoff if bond_range is None else float(bond_range))
        self.threads = _threads(threads)
        self._check_stability()
        self._rebuild_pairs()
        self._info = np.zeros(4, dtype=np.int64)
        self._prime()
        self._ledger.nlist[1] = 0  # list and forces are fresh: nothing pending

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
        mass = _truncated_normal(rng, params.mass_mean, params.mass_sd, nx * ny)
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

    def set_water_rate(self, water_rate) -> None:
        """Absorb ``water_rate`` (mass per step, per block or one value) from now on."""
        rate = _block_array("water_rate", water_rate, self.n_blocks, min_=0.0)
        self._blocks[K.WATER_BASE] = self.water
        self._ledger.clock[1] = self._ledger.clock[0]
        self._blocks[K.WATER_RATE] = rate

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
        return float(
            K.potential_energy(
                self.x,
                self.y,
                self._blocks[K.STIFFNESS_SCALE],
                self._bonds,
                self._ledger.nbr_ptr,
                self._ledger.nbr_j,
                self._fparams,
            )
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
        force, threshold = np.empty(self.n_blocks), np.empty(self.n_blocks)
        K.block_loads(
            self._ledger.clock,
            self.x,
            self.y,
            self.vx,
            self.vy,
            self._kin.fx,
            self._kin.fy,
            self._blocks,
            self.surface.zones,
            self.surface.geometry,
            force,
            threshold,
        )
        return force, threshold

    # ------------------------------------------------------------ save/load

    def state(self) -> xr.Dataset:
        """Return the whole model state as a Dataset; :meth:`from_state` continues it exactly.

        The Dataset holds copies: a snapshot that later steps leave alone.

        Examples
        --------
        >>> a = BlockModel.lattice(8, 4, Parameters(), seed=3)
        >>> _ = a.run(150)
        >>> b = BlockModel.from_state(a.state())
        >>> bool((a.run(100).x == b.run(100).x).all())
        True
        """
        data = {name: (("block",), a.copy()) for name, a in self._kin._asdict().items()}
        ledger = self._ledger._replace(nbr_j=self._ledger.nbr_j[: int(self._ledger.nlist[0])])
        data.update({name: (_own_dim(name), a.copy()) for name, a in ledger._asdict().items()})
        data["blocks"] = (("block_prop", "block"), self._blocks.copy())
        data["fparams"] = (_own_dim("fparams"), self._fparams.copy())
        b = self._bond_record()
        bond_arrays = (b.i.copy(), b.j.copy(), b.rest_table[b.rest_kind], b.alive.copy())
        for name, values in zip(_BOND_NAMES, bond_arrays, strict=True):  # flags as they are
            data[name] = ("bond", values)  # from_state builds the rest from these
        data["surface_layers"] = (("layer", "zone_x", "zone_y"), self.surface.layers)
        attrs = {
            **self.params.to_attrs(),
            "seed": self.seed,
            "quiescent_skip": int(self.quiescent_skip),
            "surface_x0": self.surface.x0,
            "surface_y0": self.surface.y0,
            "surface_cell": self.surface.cell,
            "surface_bounded": int(self.surface.bounded),
        }
        if self.surface.affine_map is not None:
            attrs["surface_affine"] = list(self.surface.affine_map)
        return xr.Dataset(data, attrs=attrs)

    @classmethod
    def from_state(cls, state: xr.Dataset) -> BlockModel:
        """Rebuild a model saved with :meth:`state` (e.g. after a netCDF round trip).

        The model owns copies of the arrays: running it leaves ``state`` alone.
        """
        self = cls.__new__(cls)
        paper = "slope_deg" in state.attrs  # older files: always Parameters
        self.params = (Parameters if paper else BlockParameters).from_attrs(state.attrs)
        self.seed = int(state.attrs["seed"])
        self.quiescent_skip = bool(state.attrs["quiescent_skip"])
        self.surface = Surface(
            float(state.attrs["surface_x0"]),
            float(state.attrs["surface_y0"]),
            float(state.attrs["surface_cell"]),
            state["surface_layers"].values,
            affine_map=(
                None
                if "surface_affine" not in state.attrs
                else tuple(state.attrs["surface_affine"])
            ),
            bounded=bool(state.attrs.get("surface_bounded", 0)),
        )
        self.edge_reached = False

        def saved(name):
            if name not in state:
                raise ValueError(f"BlockModel state is invalid: it has no {name!r}")
            return np.array(state[name].values, order="C")

        self._kin = Kinematics(*(saved(name) for name in Kinematics._fields))
        n = self._kin.x.size
        ledger = new_ledger(n, 0)._asdict()  # files of 0.4 and before: no neighbour list
        self._ledger = Ledger(
            **{name: saved(name) if name in state else a for name, a in ledger.items()}
        )
        self._blocks, self._fparams = saved("blocks"), saved("fparams")
        if self._fparams.size < K.N_FPARAMS:  # saved before the bond rule had its slot
            self._fparams = np.concatenate(
                [self._fparams, np.zeros(K.N_FPARAMS - self._fparams.size)]
            )
            self._fparams[K.BOND_RULE] = BOND_RULES.index(self.params.bond_rule)
        self._set_bonds(bond_tables(*(saved(name) for name in _BOND_NAMES), n))
        self.threads = _threads(None)
        self._info = np.zeros(4, dtype=np.int64)
        self._check_state()
        self._check_stability()
        if "nbr_j" not in state:
            self._rebuild_pairs()
        return self

    def _check_state(self):
        """Refuse a loaded state whose arrays do not fit together (damaged or foreign files).

        Checks every shape, index, flag and finite value the kernels rely on: they do not
        check bounds, so a bad index would read or write outside an array.
        """
        n = self.x.size

        def fail(what):
            raise ValueError(f"BlockModel state is invalid: {what}")

        arrays = {**self._kin._asdict(), **self._ledger._asdict()}
        arrays.update(blocks=self._blocks, fparams=self._fparams)
        shapes = {name: (n,) for name in Kinematics._fields}
        shapes.update(ledger_shapes(n), blocks=(K.N_BLOCK_PROPS, n), fparams=(K.N_FPARAMS,))
        for name, shape in shapes.items():
            if shape is not None and arrays[name].shape != shape:
                fail(f"{name} has shape {arrays[name].shape}, not {shape}")
        dtypes = {name: KINEMATICS_DTYPES.get(name, np.dtype(np.float64)) for name in shapes}
        dtypes.update(LEDGER_DTYPES, blocks=np.dtype(np.float64), fparams=np.dtype(np.float64))
        for name, dtype in dtypes.items():
            if arrays[name].dtype != dtype:
                fail(f"{name} has dtype {arrays[name].dtype}, not {dtype}")
        for name, a in self._kin._asdict().items():
            if a.dtype.kind == "f" and not np.isfinite(a).all():
                fail(f"{name} holds non-finite values")
        b = self._blocks
        rows = {"mass": b[K.MASS] > 0, "water": b[K.WATER_BASE] >= 0}
        rows.update({"water_rate": b[K.WATER_RATE] >= 0, "water_ref": b[K.WATER_REF] > 0})
        rows.update({"area": b[K.AREA] >= 0, "drag": np.isfinite(b[K.DRAG]) & (b[K.DRAG] >= 0)})
        rows.update({"stiffness_scale": b[K.STIFFNESS_SCALE] > 0})
        rows.update({"turbulence": b[K.TURBULENCE] >= 0})
        for name, ok in rows.items():
            if not ok.all():
                fail(f"{name} must be valid for every block (first bad: block "
                     f"{int(np.flatnonzero(~ok)[0])})")  # fmt: skip
        if not np.isin(self.moving_flags, (0, 1)).all():
            fail("moving flags other than 0 and 1")
        if self._ledger.counters[0] != int(self.moving_flags.sum()) or self._ledger.clock[0] < 0:
            fail("its counters do not match its blocks")
        bi, bj, rest, _ = self.bonds()
        flags = (K.BOND_BROKEN, K.BOND_INTACT, K.BOND_UNLISTED)
        if bi.size and not (
            (bi >= 0).all()
            and (bj < n).all()
            and (bi < bj).all()
            and np.isin(self._all_bonds.alive, flags).all()
        ):
            fail(f"bond ends outside the {n} blocks, or bad bond flags")
        if not (np.isfinite(rest) & (rest > 0)).all():
            fail("bond rest lengths must be finite and > 0")
        ptr, nbr_j, count = self._ledger.nbr_ptr, self._ledger.nbr_j, int(self._ledger.nlist[0])
        if ptr[0] != 0 or (np.diff(ptr) < 0).any() or ptr[-1] != count or count > nbr_j.size:
            fail("its neighbour list does not fit its blocks")
        if count and not ((nbr_j[:count] >= 0) & (nbr_j[:count] < n)).all():
            fail(f"neighbour indices outside the {n} blocks")

    # -------------------------------------------------------------------- run

    def run(self, n_steps, record_every=1, progress=None):
        """Advance ``n_steps`` steps and return the record as an :class:`xarray.Dataset`.

        A second call continues where the first stopped. Records are taken every
        ``record_every`` steps (the first ``record_every`` steps after the start of the call).

        Parameters
        ----------
        n_steps : int
            Steps to run (>= 0).
        record_every : int
            Record interval in steps (>= 1).
        progress : bool, optional
            Show a tqdm bar; default: only on a terminal and for long runs.

        Returns
        -------
        xarray.Dataset
            dims ``time``, ``block``; see :func:`~landlab_mdslide.md.dataset.build_dataset`.

        Raises
        ------
        FloatingPointError
            Two blocks came closer than a tenth of the spacing, or the state became
            non-finite: the integration blew up (reduce ``dt`` or ``stiffness``).
        RuntimeError
            A block moved more than half the Verlet skin in one step.
        """
        for name, value, low in (("n_steps", n_steps, 0), ("record_every", record_every, 1)):
            if isinstance(value, bool) or int(value) != value or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
        n_steps, record_every = int(n_steps), int(record_every)
        n_rec = n_steps // record_every
        start = self.step
        records = self._step(n_steps, record_every, n_rec, progress)
        steps = start + record_every * np.arange(1, n_rec + 1)
        return build_dataset(self, records, steps, units=PAPER_UNITS)

    def advance(self, n_steps, progress=None) -> int:
        """Advance ``n_steps`` steps like :meth:`run`, recording nothing (no Dataset).

        Returns the number of steps taken: ``n_steps``, or fewer when the surface is bounded
        and a moving block reached its edge (then :attr:`edge_reached` is set; hand the model
        a larger surface with :meth:`replace_surface` and call again).
        """
        if isinstance(n_steps, bool) or int(n_steps) != n_steps or n_steps < 0:
            raise ValueError(f"n_steps must be an integer >= 0, got {n_steps!r}")
        start = self.step
        self._step(int(n_steps), int(n_steps) + 1, 0, progress)
        return self.step - start

    def quiet_steps(self, n_max) -> int:
        """Count the steps (at most ``n_max``) that pass before any block moves, all static.

        0 when a block is moving (or a neighbour-list rebuild is pending). The quiescent skip
        crosses them in one search, so ``advance(quiet_steps(n))`` is cheap.

        Examples
        --------
        >>> model = BlockModel.lattice(20, 10, Parameters(), seed=0)
        >>> model.quiet_steps(10_000)  # the first block starts to move at the step after
        266
        """
        if self.moving_flags.any() or self._ledger.nlist[1]:
            return 0
        first = K.next_trigger_step(
            self.step,
            self.step + int(n_max),
            self._ledger.clock,
            self.x,
            self.y,
            self._kin.fx,
            self._kin.fy,
            self._blocks,
            self.surface.zones,
            self.surface.geometry,
        )
        return int(min(first - 1 - self.step, n_max))

    @_all_or_nothing
    def remove_blocks(self, remove) -> None:
        """Take the blocks flagged in ``remove`` out of the model (they left its domain).

        Their bonds go with them; the other blocks keep their state, and pair forces are
        recomputed at the next step.

        Examples
        --------
        >>> model = BlockModel.lattice(3, 2, Parameters())
        >>> model.remove_blocks([False, False, False, False, True, True])
        >>> model.n_blocks, model.n_bonds  # the 2 x 2 lattice left: 4 axial + 2 diagonal
        (4, 6)
        """
        remove = np.asarray(remove, dtype=bool)
        if remove.shape != (self.n_blocks,):
            raise ValueError(f"remove must have {self.n_blocks} flags, got {remove.shape}")
        if not remove.any():
            return
        keep = ~remove
        new_index = np.cumsum(keep) - 1
        bi, bj, rest, alive = self.bonds()
        kept = keep[bi] & keep[bj]
        self._set_bonds(
            bond_tables(
                new_index[bi[kept]], new_index[bj[kept]], rest[kept], alive[kept], int(keep.sum())
            )
        )
        self._kin = select_blocks(self._kin, keep)
        self._blocks = np.ascontiguousarray(self._blocks[:, keep])
        self._resize_ledger()

    @_all_or_nothing
    def set_positions(self, x, y) -> None:
        """Move the blocks to ``(x, y)`` now and recompute the pair forces there.

        Velocities and water are kept; a bond stretched past its limit breaks now (and counts
        in :attr:`n_broken`). The public way to pose a configuration (tests, initial
        conditions).

        Examples
        --------
        >>> model = BlockModel([0.0, 1.0], [0.0, 0.0], [1.0, 1.0], Parameters())
        >>> model.set_positions([0.0, 1.2], [0.0, 0.0])  # the bond stretched: attraction
        >>> fx, _ = model.pair_force_vectors
        >>> bool(fx[0] > 0.0 > fx[1])
        True
        """
        x = _block_array("x", x, self.n_blocks)
        y = _block_array("y", y, self.n_blocks)
        self.x[:] = x
        self.y[:] = y
        self._rebuild_pairs()
        self._prime()

    @_all_or_nothing
    def thin_blocks(self, which, keep) -> None:
        """Keep the share ``keep`` of the soil of the blocks flagged in ``which``.

        ``keep`` lies in (0, 1]: one value, or one per flagged block. A block's dry mass,
        viscous drag and stiffness scale are proportional to its soil thickness and its
        Voellmy coefficient ``g / (xi h)`` inversely so: they are scaled by ``keep`` (and
        ``1 / keep``); its water and area stay. Pair forces are recomputed at the positions
        now (another component took soil from under the blocks).

        Examples
        --------
        >>> model = BlockModel.lattice(2, 1, Parameters(mass_sd=0.0))
        >>> model.thin_blocks([True, False], 0.5)
        >>> model.mass.tolist()
        [0.5, 1.0]
        """
        which = np.asarray(which, dtype=bool)
        if which.shape != (self.n_blocks,):
            raise ValueError(f"which must have {self.n_blocks} flags, got {which.shape}")
        keep = np.broadcast_to(np.asarray(keep, dtype=np.float64), (int(which.sum()),))
        bad = ~((keep > 0) & (keep <= 1))
        if bad.any():
            raise ValueError(f"keep must lie in (0, 1], got {float(keep[bad][0])!r}")
        b = self._blocks
        for row in (K.MASS, K.DRAG, K.STIFFNESS_SCALE):
            b[row, which] *= keep
        b[K.TURBULENCE, which] /= keep
        self._rebuild_pairs()
        self._prime()

    def replace_surface(self, surface) -> None:
        """Stand the blocks on ``surface`` from now on (a larger window of the same ground)."""
        if not isinstance(surface, Surface):
            raise ValueError(f"surface must be a Surface, got {type(surface)!r}")
        self.surface = surface
        self.edge_reached = False

    def _step(self, n_steps, record_every, n_rec, progress):
        n = self.n_blocks
        records = {
            "x": np.empty((n_rec, n)),
            "y": np.empty((n_rec, n)),
            "vx": np.empty((n_rec, n)),
            "vy": np.empty((n_rec, n)),
            "moving": np.empty((n_rec, n), dtype=np.uint8),
            "scalars": np.empty((n_rec, K.N_SCALARS)),
        }
        self._ledger.clock[2] = self.step
        end = self.step + n_steps
        if progress is None:
            progress = sys.stderr.isatty() and n_steps * n > 10**8
        chunk = n_steps if not progress else max(min(record_every, n_steps), n_steps // 100)
        rows = tuple(records[name] for name in ("x", "y", "vx", "vy", "moving", "scalars"))
        kernel = K.advance_serial
        threads = numba.get_num_threads()
        if self.threads > 1 and n >= PARALLEL_MIN_BLOCKS:
            kernel = K.advance_parallel
            numba.set_num_threads(self.threads)
        try:
            self._run_chunks(kernel, rows, end, chunk, record_every, n_rec, progress, n_steps)
        finally:
            numba.set_num_threads(threads)
        return records

    def _run_chunks(self, kernel, rows, end, chunk, record_every, n_rec, progress, n_steps):
        self._check_disjoint()
        self._drop_listed_broken_bonds()
        with tqdm(total=n_steps, disable=not progress, desc="block model", unit="step") as bar:
            while self.step < end:
                target = min(end, self.step + chunk)
                before = self.step
                status, nbr_j = kernel(
                    target,
                    self._kin,
                    self._blocks,
                    self.surface.zones,
                    self.surface.geometry,
                    self._bonds,
                    self._ledger,
                    self._fparams,
                    record_every,
                    rows,
                    self.quiescent_skip,
                    self._info,
                )
                self._ledger = self._ledger._replace(nbr_j=nbr_j)
                if status == K.AT_EDGE:
                    self.edge_reached = True
                    if n_rec:
                        raise RuntimeError(
                            f"block {int(self._info[2])} reached the edge of the bounded "
                            f"surface at step {self.step}; run() needs a surface that covers "
                            "the whole run"
                        )
                    bar.update(self.step - before)
                    break
                self._raise_on(status)
                bar.update(self.step - before)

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

    def _drop_listed_broken_bonds(self):
        """Leave out of the kernels' bonds those broken and listed as contacts, when many.

        Such a bond (``BOND_BROKEN``) is a contact of the neighbour list for good and adds a
        zero force in the bond pass, so the pass gets the same sums, bit for bit, without
        it, and a failing slope's patch soon has most of its bonds broken. Done when more
        than :data:`DROP_BROKEN_FRACTION` of the set is such, so at most a few dozen times
        in a run; :meth:`bonds` and :meth:`state` still give every bond made. (A run that
        stops because two blocks came closer than ``min_distance`` may name another pair,
        and stop with other forces written, than it would with the bond kept: the contact
        pass finds such a pair where the bond pass found it before.)
        """
        alive = self._bonds.alive
        if not np.count_nonzero(alive == K.BOND_BROKEN) > DROP_BROKEN_FRACTION * alive.size:
            return
        record = self._bond_record()
        live = np.flatnonzero(record.alive != K.BOND_BROKEN)
        rest = record.rest_table[record.rest_kind[live]]
        i, j = record.i[live], record.j[live]
        self._bonds = bond_tables(i, j, rest, record.alive[live], self.n_blocks)
        self._live_bonds = live

    def _make_bonds(self, bond_range):
        bi, bj = _close_pairs(self.x, self.y, bond_range * (1.0 + CUTOFF_TOLERANCE))
        rest = np.hypot(self.x[bi] - self.x[bj], self.y[bi] - self.y[bj])
        self._set_bonds(bond_tables(bi, bj, rest, np.ones(bi.size, np.uint8), self.n_blocks))

    @_all_or_nothing
    def add_blocks(
        self,
        x,
        y,
        mass,
        *,
        vx=None,
        vy=None,
        moving=None,
        trigger_time=None,
        water=None,
        water_rate=0.0,
        water_ref=math.inf,
        area=1.0,
        drag=None,
        stiffness_scale=1.0,
        turbulence=0.0,
        dynamic_friction=None,
        bonds=None,
        bond_range=None,
    ):
        """Append blocks to the model now (entrainment; merging two models' blocks).

        The new blocks bond among themselves: pairs closer than ``bond_range`` (default the
        cutoff) at their current distance, unless ``bonds = (i, j, rest)`` (indices among the
        new blocks) is given. They meet the old blocks through contacts only. Per-block
        arguments are as in the constructor; ``moving`` and ``trigger_time`` (model time, NaN:
        never) carry a merged model's state. Pair forces are recomputed at the next step.

        Examples
        --------
        >>> model = BlockModel.lattice(3, 2, Parameters())
        >>> model.add_blocks([5.0, 5.0], [0.0, 1.0], [1.0, 1.0])
        >>> model.n_blocks, model.n_bonds  # 11 bonds of the lattice + 1 between the new two
        (8, 12)
        """
        n_old = self.n_blocks
        x = _block_array("x", x)
        k = x.size
        y = _block_array("y", y, k)
        props = np.empty((K.N_BLOCK_PROPS, k))
        props[K.MASS] = _block_array("mass", mass, k, positive=True)
        self.set_water_rate(self._blocks[K.WATER_RATE])  # water bases at the current step
        props[K.WATER_BASE] = _block_array("water", 0.0 if water is None else water, k, min_=0.0)
        props[K.WATER_RATE] = _block_array("water_rate", water_rate, k, min_=0.0)
        props[K.WATER_REF] = _block_array("water_ref", water_ref, k, positive=True, allow_inf=True)
        props[K.AREA] = _block_array("area", area, k, min_=0.0)
        props[K.DRAG] = _block_array(
            "drag", self.params.viscosity if drag is None else drag, k, min_=0.0
        )
        props[K.STIFFNESS_SCALE] = _block_array(
            "stiffness_scale", stiffness_scale, k, positive=True
        )
        props[K.TURBULENCE] = _block_array("turbulence", turbulence, k, min_=0.0)
        props[[K.MU_DYN_DRY, K.MU_DYN_WET]] = _dynamic_friction(dynamic_friction, k)
        vx = _block_array("vx", 0.0 if vx is None else vx, k)
        vy = _block_array("vy", 0.0 if vy is None else vy, k)
        flags = np.hypot(vx, vy) > 0 if moving is None else np.asarray(moving, bool)
        trig = np.full(k, np.nan) if trigger_time is None else np.asarray(trigger_time, float)
        trig_step = np.where(
            np.isfinite(trig), np.rint(np.nan_to_num(trig) / self.params.dt), -1
        ).astype(np.int64)
        if bonds is None:
            r_bond = self.params.cutoff if bond_range is None else float(bond_range)
            bi, bj = _close_pairs(x, y, r_bond * (1.0 + CUTOFF_TOLERANCE))
            rest = np.hypot(x[bi] - x[bj], y[bi] - y[bj])
        else:
            bi, bj, rest = (np.asarray(a) for a in bonds)
            bi, bj = np.minimum(bi, bj).astype(np.int64), np.maximum(bi, bj).astype(np.int64)
            rest = np.asarray(rest, dtype=np.float64)
        old_i, old_j, old_rest, old_alive = self.bonds()
        self._set_bonds(
            bond_tables(
                np.concatenate([old_i, bi + n_old]),
                np.concatenate([old_j, bj + n_old]),
                np.concatenate([old_rest, rest]),
                np.concatenate([old_alive, np.ones(bi.size, np.uint8)]),
                n_old + k,
            )
        )
        self._kin = join_blocks(self._kin, new_kinematics(x, y, vx, vy, flags, trig_step))
        self._blocks = np.ascontiguousarray(np.concatenate([self._blocks, props], axis=1))
        self._resize_ledger()  # the list rebuilt for the new blocks
        self._check_stability()
        self._prime()

    def _prime(self):
        """Compute the forces and accelerations of the current state, before the next step."""
        status = K.prime(
            self._kin,
            self._blocks,
            self.surface.zones,
            self.surface.geometry,
            self._bonds,
            self._ledger,
            self._fparams,
            self._info,
        )
        self._raise_on(status)

    def _check_disjoint(self):
        """Refuse to run on arrays that share memory: the kernels are compiled ``noalias``.

        Every array is a copy of its own, so only arrays swapped in from outside can break
        this (``model.x = model.y``). The arrays last found disjoint are kept, so a run on the
        same arrays (a burst after a burst) skips the check: an array's memory never moves.
        The records of a run are fresh allocations, which overlap nothing.
        """
        arrays = (*self._kin, *self._bonds, *self._ledger, self._blocks, self._info)
        arrays += (self._fparams, self.surface.zones, self.surface.geometry)
        checked = getattr(self, "_disjoint_arrays", ())
        if len(checked) == len(arrays) and all(map(operator.is_, arrays, checked)):
            return
        if not disjoint(arrays):
            raise ValueError(
                "the block arrays share memory (were x, y, vx or vy given the same array?): "
                "each must be an array of its own"
            )
        self._disjoint_arrays = arrays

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
        r_list = self.params.cutoff * (1.0 + CUTOFF_TOLERANCE) + self._fparams[K.SKIN]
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

        ``omega_max^2 <= 2 max_i sum_j k_ij / m_i`` bounds the fastest vibration of the bonded
        blocks, with ``k_ij = b k s_ij / R_ij`` a bond's linear stiffness at rest (the 2-1 law's
        slope there, ``s_ij`` its stiffness scale) and ``m_i`` the dry mass (water only makes
        a block heavier). The bound holds for any masses and geometry (it is the Rayleigh
        quotient's, with ``(|u_i| + |u_j|)^2 <= 2 (u_i^2 + u_j^2)``); a step above it lets a
        bond's vibration grow. Contacts made later stiffen the pile further; a blow-up then
        still stops the run with an error.

        Examples
        --------
        >>> model = BlockModel.lattice(4, 4, Parameters(mass_sd=0.0))
        >>> round(model.stable_dt(), 4)  # 8 bonds of k = 4, masses 1: 2 / sqrt(2 * 27.3)
        0.2706
        """
        bi, bj, rest, _ = self.bonds()
        p = self.params
        scale = np.minimum(
            self._blocks[K.STIFFNESS_SCALE][bi], self._blocks[K.STIFFNESS_SCALE][bj]
        )
        k_lin = p.exponent * p.stiffness * scale / rest
        total = np.bincount(bi, k_lin, self.n_blocks) + np.bincount(bj, k_lin, self.n_blocks)
        omega2 = 2.0 * float(np.max(total / self._blocks[K.MASS], initial=0.0))
        return math.inf if omega2 == 0.0 else 2.0 / math.sqrt(omega2)

    def _check_stability(self):
        p = self.params
        # the viscous term, explicit with the half-step velocity, multiplies it by
        # (1 - dt drag / m) per step: stable below 2
        ratio = p.dt * self._blocks[K.DRAG] / self._blocks[K.MASS]
        if ratio.size and not ratio.max() < 2.0:
            k = int(np.argmax(ratio))
            raise ValueError(
                f"drag = {float(self._blocks[K.DRAG][k])!r} on block {k} (mass "
                f"{float(self._blocks[K.MASS][k]):.3g}) is beyond the stability limit of the "
                f"explicit viscous step: dt drag / m = {float(ratio[k]):.3g} must be < 2; use "
                f"dt < {2.0 * float(self._blocks[K.MASS][k] / self._blocks[K.DRAG][k]):.3g}"
            )
        limit = self.stable_dt()
        if not p.dt < limit:
            raise ValueError(
                f"{type(p).__name__}.dt = {p.dt!r} is beyond the stability limit {limit:.3g} of "
                f"the bonds (stiffness = {p.stiffness!r}, exponent = {p.exponent!r}, lightest "
                f"block {float(self._blocks[K.MASS].min()):.3g}): the integration would blow "
                f"up; use dt < {limit:.3g}, or a lower stiffness"
            )

    def _overlap_advice(self):
        p = self.params
        # the 2-1 law's energy to squeeze a pair from R to 0.1 R: k R (ln 0.1 + 10 - 1)
        barrier = p.stiffness * p.spacing * (math.log(MIN_DISTANCE_FRACTION) + 1.0 / 0.1 - 1.0)
        if p.stiffness == 0.0 or p.exponent < 0.5:
            return (
                f"the pair law barely repels (stiffness = {p.stiffness!r}, exponent = "
                f"{p.exponent!r}), so blocks run through each other; raise stiffness or exponent"
            )
        return (
            "the pair law could not hold them apart: the integration blew up (reduce dt), or "
            f"they met with more energy than its barrier of about {barrier:.3g} (raise "
            "stiffness)"
        )

    def _raise_on(self, status):
        if status == K.OK:
            return
        step, i, j = (int(v) for v in self._info[1:])
        t = step * self.params.dt
        if status == K.TOO_CLOSE:
            raise FloatingPointError(
                f"blocks {i} and {j} came closer than {MIN_DISTANCE_FRACTION} x spacing at "
                f"step {step} (t = {t:g}): {self._overlap_advice()}"
            )
        if status == K.NOT_FINITE:
            raise FloatingPointError(
                f"block {i} has a non-finite position or velocity at step {step} (t = {t:g});"
                " reduce dt or stiffness"
            )
        if status == K.TOO_SPREAD:
            raise FloatingPointError(
                f"the blocks spread over more than {K.MAX_SPREAD:.0e} cutoffs at step {step} "
                f"(t = {t:g}): the integration blew up; reduce dt or stiffness"
            )
        raise RuntimeError(f"block-model kernel returned unknown status {status}")


_BOND_NAMES = ("bond_i", "bond_j", "bond_rest", "bond_alive")
#: The kernels' bonds leave out those broken and listed as contacts once they are more than
#: this share of the set (see ``BlockModel._drop_listed_broken_bonds``).
DROP_BROKEN_FRACTION = 0.25
#: Models with at least this many blocks run the parallel build of the kernels when
#: ``threads > 1`` (the same bits for any count); smaller ones, or one thread, run the serial
#: build, which starts no thread pool (OpenMP's is not fork-safe once started).
PARALLEL_MIN_BLOCKS = 5_000


def _threads(threads):
    """Return the validated thread count (default: numba's)."""
    if threads is None:
        return numba.get_num_threads()
    if (
        isinstance(threads, bool)
        or int(threads) != threads
        or not 1 <= threads <= numba.config.NUMBA_NUM_THREADS
    ):
        raise ValueError(
            f"threads must be an integer in [1, {numba.config.NUMBA_NUM_THREADS}], got {threads!r}"
        )
    return int(threads)


def _own_dim(name):
    """Return the netCDF dimensions of a saved bookkeeping array: one of its own."""
    return (f"{name}_dim",)


def _block_array(name, values, n=None, *, positive=False, min_=None, allow_inf=False):
    """Return a float64 copy of per-block ``values`` (a scalar is broadcast to ``n`` blocks)."""
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim == 0 and n is not None:
        arr = np.full(n, arr)
    arr = np.array(arr, dtype=np.float64)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise ValueError(f"{name} must have {n} values, got {arr.size}")
    bad = np.isnan(arr) if allow_inf else ~np.isfinite(arr)
    if positive:
        bad |= ~(arr > 0)
    if min_ is not None:
        bad |= arr < min_
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        rule = "> 0" if positive else (f">= {min_}" if min_ is not None else "finite")
        raise ValueError(f"{name}[{k}] = {arr[k]!r} is invalid: values must be {rule}")
    return arr


def _dynamic_friction(dynamic_friction, n):
    """Rows ``mu_dyn_dry, mu_dyn_wet`` of the block properties (-1: the surface's)."""
    if dynamic_friction is None:
        return np.full((2, n), -1.0)
    dry, wet = (
        _block_array(name, v, n, min_=0.0)
        for name, v in zip(
            ("dynamic_friction dry", "dynamic_friction wet"), dynamic_friction, strict=True
        )
    )
    if np.any(wet > dry):
        raise ValueError("dynamic_friction: the wet coefficient must be <= the dry one")
    return np.stack([dry, wet])


def _close_pairs(x, y, r_max):
    """Pairs ``(i < j)`` closer than ``r_max``, sorted by ``(i, j)``."""
    n = x.size
    no_bonds = bond_tables(np.empty(0), np.empty(0), np.empty(0), np.empty(0), n)
    ptr = np.zeros(n + 1, np.int32)
    nbr_j, count, ok = K.build_neighbours(
        x, y, r_max, no_bonds, ptr, np.empty(8 * n + 16, np.int32)
    )
    if not ok:
        raise ValueError(f"the blocks spread over more than {K.MAX_SPREAD:.0e} bond ranges")
    bi = np.repeat(np.arange(n), np.diff(ptr))
    bj = nbr_j[:count].astype(np.int64)
    upper = bj > bi
    bi, bj = bi[upper], bj[upper]
    order = np.lexsort((bj, bi))
    return bi[order], bj[order]


def _truncated_normal(rng, mean, sd, n):
    values = rng.normal(mean, sd, n)
    while (bad := values <= 0).any():
        values[bad] = rng.normal(mean, sd, int(bad.sum()))
    return values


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
