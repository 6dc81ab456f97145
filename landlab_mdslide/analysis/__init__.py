"""The paper's measurements on block-model runs (xarray records) or plain arrays."""

from .distributions import (
    DistributionFit,
    exponential,
    fit_distribution,
    gaussian,
    goodness_of_fit,
    histogram,
    power_law,
)
from .forecast import Forecast, inverse_velocity_forecast, voight_inverse_velocity
from .kinematics import (
    KE_INCREMENT_DEFINITIONS,
    kinetic_energy_increments,
    layer_displacement,
    mean_kinetic_energy,
    mean_moving_speed,
)
from .powerlaw import PowerLawFit, fit_power_law, sample_power_law
from .triggering import (
    analytic_trigger_time,
    centre_of_mass_shift,
    centre_of_mass_start_time,
    inter_event_times,
    onset_mask,
    onset_steps,
)

__all__ = [
    "KE_INCREMENT_DEFINITIONS",
    "centre_of_mass_shift",
    "onset_mask",
    "DistributionFit",
    "Forecast",
    "PowerLawFit",
    "analytic_trigger_time",
    "centre_of_mass_start_time",
    "exponential",
    "fit_distribution",
    "fit_power_law",
    "gaussian",
    "goodness_of_fit",
    "histogram",
    "inter_event_times",
    "inverse_velocity_forecast",
    "kinetic_energy_increments",
    "layer_displacement",
    "mean_kinetic_energy",
    "mean_moving_speed",
    "onset_steps",
    "power_law",
    "sample_power_law",
    "voight_inverse_velocity",
]
