"""BlockParameters: what the block model itself uses, apart from the paper preset."""

import math
import warnings

import numpy as np
import pytest
import xarray as xr
from slope_grids import planar

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.md import PAPER, BlockModel, BlockParameters, Parameters, Surface
from landlab_mdslide.md.parameters import BOND_RULES


def test_the_block_fields_are_the_paper_presets_own():
    block = list(BlockParameters.__dataclass_fields__)
    assert issubclass(Parameters, BlockParameters) and len(block) == 8
    assert list(Parameters.__dataclass_fields__)[:8] == block  # the preset adds the rest
    assert {"slope_deg", "g", "mass_mean", "mu_s", "water_per_step", "zone_size"}.isdisjoint(block)
    p = PAPER.replace(dt=0.005, stiffness=2.0, bond_rule=BOND_RULES[1])
    assert p.block == BlockParameters(dt=0.005, stiffness=2.0, bond_rule="cutoff")
    assert PAPER.block == BlockParameters()


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"dt": 0.0}, r"BlockParameters\.dt = 0\.0 is invalid"),
        ({"cutoff": 0.5}, r"BlockParameters\.cutoff = 0\.5 is invalid"),
        ({"viscosity": -1.0}, r"BlockParameters\.viscosity = -1\.0 is invalid"),
        ({"stiffness": math.nan}, r"BlockParameters\.stiffness must be finite"),
        ({"bond_rule": "never"}, r"BlockParameters\.bond_rule = 'never' is invalid"),
        ({"exponent": True}, r"BlockParameters\.exponent must be a real number"),
    ],
)
def test_bad_block_parameters_name_the_field(changes, message):
    with pytest.raises(ValueError, match=message):
        BlockParameters(**changes)


def test_attributes_round_trip():
    p = BlockParameters(dt=0.002, spacing=0.5, cutoff=0.75, bond_rule="cutoff")
    assert BlockParameters.from_attrs(p.to_attrs()) == p
    with pytest.raises(ValueError, match=r"BlockParameters\.dt is missing"):
        BlockParameters.from_attrs({k: v for k, v in p.to_attrs().items() if k != "dt"})


def a_plane(params=PAPER, seed=0):
    return Surface.rough_plane(params, (-1.0, 30.0, -1.0, 5.0), np.random.default_rng(seed))


def kicked_pair(params, **kwargs):
    return BlockModel([0.0, 1.0], [0.0, 0.0], [1.0, 1.2], params, vx=[0.0, 1.0], **kwargs)


def test_a_model_needs_its_surface_and_no_lattice_without_the_preset():
    with pytest.raises(ValueError, match="surface is required with BlockParameters"):
        kicked_pair(BlockParameters())
    with pytest.raises(ValueError, match="BlockModel.lattice needs Parameters"):
        BlockModel.lattice(3, 2, BlockParameters(), surface=a_plane())
    with pytest.raises(ValueError, match="Parameters or BlockParameters"):
        kicked_pair({"dt": 0.01})


def test_the_block_fields_alone_run_the_same_bits():
    # what the paper preset adds is defaults (water, its rate, the rough plane): given them,
    # a model on its block fields is the same model
    surface = a_plane()
    water = {"water_rate": PAPER.water_per_step, "water_ref": PAPER.water_ref}
    runs = []
    for params in (PAPER, PAPER.block):
        model = kicked_pair(params, surface=surface, **water)
        runs.append(model.run(600, record_every=50).drop_attrs())
    xr.testing.assert_identical(runs[0], runs[1])
    model = kicked_pair(PAPER.block, surface=surface)
    assert (model.water == 0.0).all()  # no rain by default
    model.advance(100)
    assert (model.water == 0.0).all()


def test_a_block_model_state_round_trips_with_the_type_of_its_parameters():
    model = kicked_pair(PAPER.block, surface=a_plane(), water_rate=1e-3, water_ref=0.2)
    model.advance(50)
    state = model.state()
    again = BlockModel.from_state(state)
    assert type(again.params) is BlockParameters and again.params == model.params
    # a state that carries a whole Parameters loads with Parameters
    older = state.copy()
    older.attrs.update(PAPER.replace(**PAPER.block.to_attrs()).to_attrs())
    old = BlockModel.from_state(older)
    assert type(old.params) is Parameters
    for m in (model, again, old):
        m.advance(300)
    for m in (again, old):
        assert np.array_equal(m.x, model.x) and np.array_equal(m.vx, model.vx)


def test_grid_patches_carry_only_the_block_fields():
    # the component invented a slope, means, spreads, masses and a zone size its blocks
    # never read (and their mean friction then drew a warning of the paper's surface)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        slider = MDShallowLandslider(planar((8, 6), rain=30.0), seed_fs=1.3)
        for _ in range(2):
            slider.run_one_step(1800.0)
    assert slider.n_active_patches > 0
    for patch in slider.state.patches:
        p = patch.model.params
        assert type(p) is BlockParameters
        assert p.dt == slider.md_dt_s and p.viscosity == 0.0
