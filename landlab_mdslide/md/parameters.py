"""Model quantities of the block model, validated once, frozen afterwards."""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, fields

from ._callers import caller_stacklevel

#: Relative tolerance that makes the pair cutoff inclusive: a lattice diagonal at
#: exactly ``sqrt(2) * spacing`` counts as inside a ``sqrt(2) * spacing`` cutoff.
CUTOFF_TOLERANCE = 1e-9

#: The bond-breaking rules of :attr:`Parameters.bond_rule`, in the order of their kernel code.
BOND_RULES = ("rest", "cutoff")

#: Fields that hold one of a set of names instead of a real number.
_CHOICES = {"bond_rule": BOND_RULES}


@dataclass(frozen=True, kw_only=True)
class BlockParameters:
    """What the block model itself uses: its step, pair law, drag and sticking speed.

    A :class:`BlockModel <landlab_mdslide.md.model.BlockModel>` built on these needs its
    ``surface``, and takes its masses, water and rates per block (the grid component's
    patches are built so). :class:`Parameters` adds the paper's lattice, rain and rough
    surface to these fields (it is a subclass); :attr:`Parameters.block` gives them alone.
    Both take keywords only.

    Parameters
    ----------
    dt, spacing, stiffness, exponent, cutoff, viscosity, v_threshold, bond_rule
        As in :class:`Parameters`; ``viscosity`` is the default per-block drag.

    Examples
    --------
    >>> BlockParameters(dt=0.005).replace(spacing=2.0, cutoff=3.0).cutoff
    3.0
    >>> BlockParameters(spacing=2.0)
    Traceback (most recent call last):
    ...
    ValueError: BlockParameters.cutoff = 1.4142135623730951 is invalid: the cutoff must be >= ...
    >>> PAPER.block == BlockParameters()
    True
    """

    dt: float = 0.01
    spacing: float = 1.0
    stiffness: float = 4.0
    exponent: float = 1.0
    cutoff: float = math.sqrt(2.0)
    viscosity: float = 0.01
    v_threshold: float = 0.001
    bond_rule: str = "rest"

    def __post_init__(self):
        name = type(self).__name__
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in _CHOICES:
                if not isinstance(value, str) or value not in _CHOICES[f.name]:
                    raise ValueError(
                        f"{name}.{f.name} = {value!r} is invalid: must be one of "
                        f"{', '.join(map(repr, _CHOICES[f.name]))}"
                    )
                continue
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"{name}.{f.name} must be a real number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"{name}.{f.name} must be finite, got {value!r}")
            object.__setattr__(self, f.name, float(value))
        self._check()

    def replace(self, **changes):
        """Return a copy with ``changes`` applied (validated again)."""
        return dataclasses.replace(self, **changes)

    def to_attrs(self) -> dict[str, float | str]:
        """Every parameter as a flat ``dict`` for ``xarray`` / netCDF attributes.

        Floats, except the names of the choice fields (``bond_rule``).
        """
        return dataclasses.asdict(self)

    @classmethod
    def from_attrs(cls, attrs):
        """Rebuild from :meth:`to_attrs` (e.g. read back from netCDF attributes).

        A missing field raises ``ValueError``.

        Examples
        --------
        >>> p = Parameters(viscosity=0.05, bond_rule="cutoff")
        >>> Parameters.from_attrs(p.to_attrs()) == p
        True
        """
        values = {}
        for f in fields(cls):
            if f.name not in attrs:
                raise ValueError(f"{cls.__name__}.{f.name} is missing from the attributes")
            value = attrs[f.name]
            values[f.name] = str(value) if f.name in _CHOICES else float(value)
        return cls(**values)

    def _require(self, ok: bool, name: str, rule: str) -> None:
        if not ok:
            raise ValueError(
                f"{type(self).__name__}.{name} = {getattr(self, name)!r} is invalid: {rule}"
            )

    def _check(self):
        """Check the block model's own requirements."""
        require = self._require
        require(self.dt > 0.0, "dt", "the time step must be > 0")
        require(self.spacing > 0.0, "spacing", "the lattice spacing must be > 0")
        for name in ("stiffness", "viscosity", "v_threshold"):
            require(getattr(self, name) >= 0.0, name, "must be >= 0")
        require(self.exponent > 0.0, "exponent", "the pair-law exponent b must be > 0")
        spacing = self.spacing
        require(self.cutoff >= spacing, "cutoff", f"the cutoff must be >= spacing = {spacing}")


@dataclass(frozen=True, kw_only=True)
class Parameters(BlockParameters):
    """Every quantity of the 2D block model (paper units unless told otherwise).

    The defaults are the package's ``paper`` preset: a 30 degree slope, unit lattice spacing,
    ``dt = 0.01`` (the paper's step) and rain that wets the blocks uniformly, tuned so that the
    first blocks trigger between step 80 and step 180 (the paper's range) while only a subset of
    the rough surface ever fails. ``docs/model.md`` gives the reasons for each value.

    Parameters
    ----------
    slope_deg : float
        Slope angle alpha of the sliding plane, degrees, in [0, 90).
    g : float
        Gravitational acceleration (length / time**2).
    dt : float
        Integration step (time). The paper uses 0.01.
    spacing : float
        Lattice spacing R: distance between neighbouring blocks at rest, and rest length of
        contacts made during the run (length).
    mass_mean, mass_sd : float
        Mean and standard deviation of the blocks' dry mass ``m_i`` (mass). Masses are drawn
        from a normal law truncated to positive values.
    water_per_step : float
        Water ``Delta w`` absorbed by every block per step (mass per step); ``w_i(t)``, paper
        eq. 2, grows by this much each step and adds to the block's gravitating mass.
    w0 : float
        Rate of the friction decay with wetting (1 / time), paper eq. 3 and 4.
    mu_s, mu_slow : float
        Mean static friction coefficient of the dry (``t = 0``) and of the fully wet
        (``t -> inf``) surface; ``mu_slow <= mu_s``.
    mu_d, mu_dlow : float
        The same for dynamic friction; ``mu_dlow <= mu_d``. A block that fails where its
        kinetic friction still exceeds the pull (``mu_d,eff >= tan(alpha)`` on a force-free
        lattice) stays where it is: the kick never reverses a velocity, so from rest it
        gains none. It counts as moving (it has failed: paper eq. "condition") until it is
        unloaded below its static threshold. A ``BlockModel`` whose blocks take a rough plane
        drawn from means that make every failing block do so (``mu_slow < tan(alpha) <=
        mu_dlow`` under rain, or the same of the dry pair) warns (``UserWarning``).
    friction_sd : float
        Standard deviation of each friction coefficient between zones of the rough surface.
    cohesion_mean, cohesion_sd : float
        Mean and standard deviation of the cohesion force ``c'`` per block (force), drawn per
        zone and truncated at zero.
    zone_size : float
        Side of the square zones of the rough surface (length); each zone draws its own
        friction coefficients and cohesion, fixed in space.
    stiffness : float
        Pair-force scale ``k`` of the 2-1 law (force): ``F = k[(R/r)^(2b) - (R/r)^b]``.
    exponent : float
        Exponent ``b`` of the pair law (``b = 1`` is the paper's 2-1 law).
    cutoff : float
        Interaction range ``r_c`` (length), inclusive, ``>= spacing``. Default ``sqrt(2)``: the
        8 lattice neighbours. ``bond_rule`` says how it breaks bonds.
    viscosity : float
        Viscous drag coefficient ``mu`` (force / velocity): the paper's 0.05, 0.01 or 0.
    v_threshold : float
        Speed ``v_d`` below which a block may stick again (length / time).
    bond_rule : {"rest", "cutoff"}
        When a bond (a pair within ``cutoff`` at construction, rest length its initial
        distance) breaks. ``"rest"`` (default): when stretched past ``rest * cutoff /
        spacing``, the same strain for every bond (41 % by default, what the cutoff allows an
        axial pair). ``"cutoff"``: the paper's literal rule ("an interaction among those
        particles at distance below a given threshold", Simulation Methodology): past
        ``cutoff`` for every bond, so a lattice diagonal (rest ``sqrt(2) R = r_c``) breaks as
        soon as it stretches at all while an axial bond still stretches 41 %.

    Examples
    --------
    >>> p = Parameters(viscosity=0.05)
    >>> p.viscosity, p.dt, round(p.cutoff, 4)
    (0.05, 0.01, 1.4142)
    >>> Parameters(mu_slow=0.9)
    Traceback (most recent call last):
    ...
    ValueError: Parameters.mu_slow = 0.9 is invalid: wet static friction must be <= mu_s = 0.8
    """

    # dt, spacing, stiffness, exponent, cutoff, viscosity, v_threshold, bond_rule: inherited
    slope_deg: float = 30.0
    g: float = 9.81
    mass_mean: float = 1.0
    mass_sd: float = 0.1
    water_per_step: float = 0.0005
    w0: float = 2.0
    mu_s: float = 0.8
    mu_slow: float = 0.6
    mu_d: float = 0.7
    mu_dlow: float = 0.58
    friction_sd: float = 0.02
    cohesion_mean: float = 0.05
    cohesion_sd: float = 0.03
    zone_size: float = 3.0

    @property
    def slope_rad(self) -> float:
        """Slope angle alpha in radians."""
        return math.radians(self.slope_deg)

    @property
    def water_ref(self) -> float:
        """Absorbed water at which friction has decayed by ``1/e`` (mass).

        The friction decay of paper eq. 3 runs on a clock ``exp(-w0 t)``; the model runs it on
        each block's own wetting, ``exp(-w_i / water_ref)``, which is the paper's clock exactly
        under its uniform rain (``w_i = water_per_step * t / dt``) and does not weaken a dry
        slope. ``inf`` (no decay) when ``w0 = 0`` or when no water falls.
        """
        if self.w0 == 0.0 or self.water_per_step == 0.0:
            return math.inf
        return self.water_per_step / (self.dt * self.w0)

    @property
    def block(self) -> BlockParameters:
        """The fields the block model itself uses, as :class:`BlockParameters`."""
        return BlockParameters(**{f.name: getattr(self, f.name) for f in fields(BlockParameters)})

    def _check(self):
        """Check the block model's requirements, then the paper preset's own."""
        super()._check()
        require = self._require
        require(0.0 <= self.slope_deg < 90.0, "slope_deg", "the slope must lie in [0, 90) degrees")
        require(self.g >= 0.0, "g", "gravity must be >= 0")
        require(self.mass_mean > 0.0, "mass_mean", "the mean block mass must be > 0")
        for name in ("mass_sd", "friction_sd", "cohesion_sd"):
            require(getattr(self, name) >= 0.0, name, "a standard deviation must be >= 0")
        nonnegative = ("water_per_step", "w0", "cohesion_mean", "mu_s", "mu_slow", "mu_d")
        for name in (*nonnegative, "mu_dlow"):
            require(getattr(self, name) >= 0.0, name, "must be >= 0")
        mu_s, mu_d = self.mu_s, self.mu_d
        require(self.mu_slow <= mu_s, "mu_slow", f"wet static friction must be <= mu_s = {mu_s}")
        require(self.mu_dlow <= mu_d, "mu_dlow", f"wet dynamic friction must be <= mu_d = {mu_d}")
        require(self.zone_size > 0.0, "zone_size", "the zone size must be > 0")


def warn_if_held(p):
    """Warn when every block that fails at the mean friction is held by kinetic friction.

    Called where a :class:`~landlab_mdslide.md.model.BlockModel` draws its rough plane from
    the means and its blocks take the plane's dynamic friction; the grid component's blocks
    carry their own surface and dynamic friction.
    """
    tan_a = math.tan(p.slope_rad)
    ends = [("dry", p.mu_s, p.mu_d, "mu_s, mu_d")]
    if p.water_ref < math.inf:  # the friction decays to the wet pair only under rain
        ends.append(("wet", p.mu_slow, p.mu_dlow, "mu_slow, mu_dlow"))
    for end, static, kinetic, names in ends:
        if static < tan_a <= kinetic:
            warnings.warn(
                f"Parameters: {end} friction ({names}) = ({static:g}, {kinetic:g}) around "
                f"tan(slope_deg) = {tan_a:.4g}: a block that fails there is held in place by "
                "its kinetic friction, flagged moving at zero speed; kinetic friction below "
                "tan(slope_deg) lets failed blocks slide",
                UserWarning,
                stacklevel=caller_stacklevel(),
            )


#: The paper preset (the defaults), under a name.
PAPER = Parameters()

#: The paper's lattice set to slide as one from its first steps: static and dynamic friction
#: below ``tan(slope_deg)`` dry and wet (0.5 and 0.56 against 0.577), no cohesion, a nearly
#: uniform surface (``friction_sd`` 0.005) and viscous drag 0.01. The kernels' benchmark
#: (``benchmarks/bench_md.py``) and the tests of its thread counts run it.
SLIDING = PAPER.replace(
    mu_s=0.5,
    mu_slow=0.5,
    mu_d=0.56,
    mu_dlow=0.55,
    friction_sd=0.005,
    cohesion_mean=0.0,
    cohesion_sd=0.0,
    viscosity=0.01,
)
