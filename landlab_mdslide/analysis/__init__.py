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
    kinetic_energy_increments,
    layer_displacement,
    mean_kinetic_energy,
    mean_moving_speed,
)
from .triggering import (
    analytic_trigger_time,
    centre_of_mass_start_time,
    inter_event_times,
    onset_steps,
)

__all__ = [
    "DistributionFit",
    "Forecast",
    "analytic_trigger_time",
    "centre_of_mass_start_time",
    "exponential",
    "fit_distribution",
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
    "voight_inverse_velocity",
]
