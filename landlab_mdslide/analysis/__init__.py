"""The paper's measurements on block-model runs."""

from .triggering import analytic_trigger_time

__all__ = ["analytic_trigger_time"]
