"""The grid side of one step: the pipeline :class:`~landlab_mdslide.MDShallowLandslider` runs.

Modules, in the order of a step (``docs/component.md``, "One step"):

- :mod:`.options`: the options, their defaults, units and checks (:class:`SliderOptions`);
- :mod:`.fields`: the checks of the grid's fields, before anything changes;
- :mod:`.alerts`: warnings of inputs that are valid but look wrong;
- :mod:`.inputs`: the node quantities of a step, computed once (:class:`NodeInputs`);
- :mod:`.hydrology`: the water coming in, its drainage, the water table;
- :mod:`.screen`: the factor of safety and the terrain the blocks feel, one friction law;
- :mod:`.stability`: the block-model step and the bonds' stability bound;
- :mod:`.seeding`: seeding, merging, taking out and entraining patches;
- :mod:`.scheduler`: the rounds of bursts, their cost, progress and the rest rules;
- :mod:`.writeback`: the blocks mapped back onto the fields;
- :mod:`.state`: what the component carries between steps (:class:`SliderState`).

No module here imports :mod:`landlab_mdslide.component`; the block model
(:mod:`landlab_mdslide.md`) is used through :mod:`landlab_mdslide.patches` and
:func:`landlab_mdslide.burst.burst`.
"""
