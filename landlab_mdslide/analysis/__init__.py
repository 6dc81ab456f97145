"""The paper's measurements on block-model runs."""

from .kinematics import mean_moving_speed
from .triggering import analytic_trigger_time

__all__ = ["analytic_trigger_time", "mean_moving_speed"]
