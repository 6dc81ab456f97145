"""What a component carries from one step to the next: :class:`SliderState`.

The component holds one (``slider.state``); :meth:`MDShallowLandslider.save` writes it with
the grid (:mod:`landlab_mdslide.state`), and a step that fails puts the copy it took before
back.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from .. import soil_water as sw
from ..ledger import SoilLedger


@dataclass
class SliderState:
    """The clock, the soil water, the soil ledger and the active patches of a component.

    Attributes
    ----------
    time_s : float
        Model time (s) since the component was made.
    md_dt_s : float
        The block-model step (s) of every patch.
    ledger : SoilLedger
        Where the soil is (:mod:`landlab_mdslide.ledger`).
    water_m, unsaturated_m, saturated_m : numpy.ndarray
        Water the soil holds per node (m), and, with ``hydrology="topmodel"``, its
        unsaturated and saturated stores.
    water_balance : landlab_mdslide.soil_water.WaterBalance
        Soil water volumes in and out since the component was made.
    released : numpy.ndarray of bool
        Mapped source nodes (``mass__wasting_id > 0``) released.
    sources_done : bool
        Whether the mapped sources were released (at the first step).
    patches : list of landlab_mdslide.patches.Patch
        The active patches.
    n_patches_made : int
        Patches made since the start.
    infiltration_last : numpy.ndarray or None
        ``soil_water_infiltration__depth`` at the last step (it is cumulative).
    warned : set of str
        The warnings given once, already given.
    cost_warned_ratio : float
        The cost ratio last warned of (:class:`~landlab_mdslide.BurstCostWarning`).
    status_last : numpy.ndarray
        The grid's node statuses at the last step (a change is followed at the next).
    """

    time_s: float
    md_dt_s: float
    ledger: SoilLedger
    water_m: np.ndarray
    unsaturated_m: np.ndarray
    saturated_m: np.ndarray
    status_last: np.ndarray
    released: np.ndarray
    water_balance: sw.WaterBalance = field(default_factory=sw.WaterBalance)
    sources_done: bool = False
    patches: list = field(default_factory=list)
    n_patches_made: int = 0
    infiltration_last: np.ndarray | None = None
    warned: set = field(default_factory=set)
    cost_warned_ratio: float = 0.0

    @classmethod
    def start(cls, grid, md_dt_s, warned):
        """Return the state of a component made on ``grid`` now: dry, no patch.

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((3, 4))
        >>> _ = grid.add_ones("soil__depth", at="node")
        >>> state = SliderState.start(grid, 0.01, set())
        >>> state.time_s, state.patches, float(state.ledger.base_m.sum())
        (0.0, [], 12.0)
        """
        n = grid.number_of_nodes
        return cls(
            time_s=0.0,
            md_dt_s=md_dt_s,
            ledger=SoilLedger.start(grid.at_node["soil__depth"]),
            water_m=np.zeros(n),
            unsaturated_m=np.zeros(n),
            saturated_m=np.zeros(n),
            status_last=np.array(grid.status_at_node),
            released=np.zeros(n, dtype=bool),
            warned=warned,
        )


#: Component attributes a step does not change, or only replaces (never mutates in place):
#: not copied before a step.
STEP_SHARED = (
    "_grid",
    "_client",
    "_options",
    "_routing",
    "_routing_elevation",
    "_slope_last",
    "_inputs",
)


def save_step_state(component, written):
    """Copy what a step may change: the fields ``written``, the component's own state."""
    at = component.grid.at_node
    fields = {name: at[name].copy() for name in written}
    own = vars(component)
    state = {k: v for k, v in own.items() if k not in STEP_SHARED}
    shared = {k: v for k, v in own.items() if k in STEP_SHARED}
    return fields, copy.deepcopy(state), shared


def restore_step_state(component, saved):
    """Put the grid fields and ``component`` back as :func:`save_step_state` found them.

    The fields are written in place (their arrays stay the grid's, and the user's).
    """
    fields, state, shared = saved
    at = component.grid.at_node
    for name, values in fields.items():
        if name in at and at[name].shape == values.shape and at[name].flags.writeable:
            at[name][...] = values
    own = vars(component)
    for name in [k for k in own if k not in state and k not in shared]:
        delattr(component, name)  # made by the failed step
    own.update(state)
    own.update(shared)
