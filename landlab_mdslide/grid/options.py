"""The component's options: the one home of their defaults, units, ranges and choices.

:class:`SliderOptions` holds every keyword of :class:`~landlab_mdslide.MDShallowLandslider`
(its default, its units in ``metadata``) and validates them once; the component's signature
is generated from its fields (:func:`signature_of_options`), and the class docstring
describes each of them (checked by ``tests/test_options.py``).

Examples
--------
>>> SliderOptions().friction_angle_deg
32.0
>>> SliderOptions(halo_cells=-1)
Traceback (most recent call last):
...
ValueError: halo_cells must be an integer >= 0, got -1
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field, fields

import numpy as np

from .. import soil_water as sw

RELEASES = ("unstable", "sources", "both")
RHEOLOGIES = ("voellmy", "coulomb")
HYDROLOGIES = ("topmodel", "paper")
FLOW_DIRECTORS = ("MFD", "D8", "DINF", "Steepest")
#: Soil bulk densities the component takes (kg/m3): beyond them the value is another unit's
#: (g/cm3 or t/m3 give 1-3) or not a soil's (dry peat is about 100, rock under 3,000).
SOIL_DENSITY_RANGE = (100.0, 5000.0)


def _unit(units, default):
    """Return a dataclass field with its default and its units."""
    return field(default=default, metadata={"units": units})


@dataclass(frozen=True)
class SliderOptions:
    """The options of :class:`MDShallowLandslider`, validated once (see its docstring)."""

    friction_angle_deg: float = _unit("degrees", 32.0)
    cohesion_pa: float = _unit("Pa", 2000.0)
    soil_density: float = _unit("kg/m3", 1800.0)
    wet_friction_ratio: float = _unit("-", 0.8)
    dynamic_friction_ratio: float = _unit("-", 0.85)
    wetting_depth_m: float = _unit("m", 0.05)
    youngs_modulus_pa: float = _unit("Pa", 5e6)
    tensile_strength_pa: float = _unit("Pa", 2000.0)
    damping_per_s: float = _unit("1/s", 0.1)
    v_threshold_m_per_s: float = _unit("m/s", 0.01)
    blocks_per_cell: int = _unit("-", 1)
    seed_fs: float = _unit("-", 1.0)
    halo_cells: int = _unit("cells", 1)
    failure_displacement_m: float = _unit("m", 0.5)
    md_dt_s: float | None = _unit("s", None)
    update_topography: bool = _unit("-", False)
    hydrology: str = _unit("-", "topmodel")
    porosity: float = _unit("-", sw.POROSITY)
    conductivity_m_per_s: float = _unit("m/s", sw.CONDUCTIVITY_M_PER_S)
    antecedent_recharge_mm_per_day: float = _unit("mm/day", 0.0)
    flow_director: str = _unit("-", "MFD")
    hydrology_substep_s: float | None = _unit("s", 3600.0)
    release: str = _unit("-", "both")
    rheology: str = _unit("-", "voellmy")
    voellmy_mu: float = _unit("-", 0.1)
    voellmy_xi_m_per_s2: float = _unit("m/s2", 500.0)
    min_soil_depth_m: float = _unit("m", 0.1)
    entrainment: bool = _unit("-", False)
    contact_damping_ratio: float = _unit("-", 0.35)

    def __post_init__(self):
        """Check every option and store it in its type (float, int, str, bool)."""
        for name in _FLOATS:
            self._set(name, _real(name, getattr(self, name)))
        for name, low in _INTEGERS.items():
            self._set(name, _integer(name, getattr(self, name), low))
        for name in _POSITIVE:
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")
        for name in _NON_NEGATIVE:
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)!r}")
        self._check_ranges()
        for name in ("md_dt_s", "hydrology_substep_s"):
            if getattr(self, name) is not None:
                self._set(name, _real(name, getattr(self, name)))
                if not getattr(self, name) > 0:
                    raise ValueError(f"{name} must be None or > 0, got {getattr(self, name)!r}")
        for name, choices in _CHOICES.items():
            if getattr(self, name) not in choices:
                raise ValueError(f"{name} must be one of {choices}, got {getattr(self, name)!r}")
        for name in _CHOICES:
            self._set(name, str(getattr(self, name)))
        self._set("update_topography", bool(self.update_topography))
        self._set("entrainment", bool(self.entrainment))

    def _set(self, name, value):
        object.__setattr__(self, name, value)

    def _check_ranges(self):
        low, high = SOIL_DENSITY_RANGE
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


#: The options read as floats, in the order they are checked.
_FLOATS = (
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
#: Integer options and their least value.
_INTEGERS = {"blocks_per_cell": 1, "halo_cells": 0}
_POSITIVE = (
    "soil_density",
    "wetting_depth_m",
    "youngs_modulus_pa",
    "seed_fs",
    "failure_displacement_m",
    "voellmy_xi_m_per_s2",
    "conductivity_m_per_s",
)
_NON_NEGATIVE = (
    "cohesion_pa",
    "tensile_strength_pa",
    "damping_per_s",
    "v_threshold_m_per_s",
    "voellmy_mu",
    "min_soil_depth_m",
    "contact_damping_ratio",
    "antecedent_recharge_mm_per_day",
)
_CHOICES = {
    "release": RELEASES,
    "rheology": RHEOLOGIES,
    "hydrology": HYDROLOGIES,
    "flow_director": FLOW_DIRECTORS,
}
#: Keywords of the component whose default differs from the option's: ``None`` there is
#: worked out from the grid (``update_topography``: True when it has ``bedrock__elevation``).
GRID_DEFAULTS = {"update_topography": None}


def _real(name, value):
    """Return ``value`` as a finite float, or raise ``ValueError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return value


def _integer(name, value, low):
    """Return ``value`` as an int ``>= low``, or raise ``ValueError`` naming ``name``."""
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float | np.number)
        or int(value) != value
        or value < low
    ):
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def option_defaults():
    """Return the component's keywords and their defaults, in the order of the signature.

    Examples
    --------
    >>> defaults = option_defaults()
    >>> len(defaults), defaults["update_topography"], defaults["client"]
    (30, None, None)
    """
    defaults = {f.name: GRID_DEFAULTS.get(f.name, f.default) for f in fields(SliderOptions)}
    return defaults | {"client": None}


def signature_of_options(init):
    """Return the signature of the component's ``__init__``: ``(self, grid, *, options)``.

    Its keyword-only parameters are :func:`option_defaults`, so ``inspect.signature`` and
    ``help`` show every option with its default, written nowhere else.
    """
    keyword = inspect.Parameter.KEYWORD_ONLY
    head = list(inspect.signature(init).parameters.values())[:2]  # self, grid
    options = [inspect.Parameter(k, keyword, default=v) for k, v in option_defaults().items()]
    return inspect.Signature([*head, *options])
