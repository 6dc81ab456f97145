import math
import warnings

import numpy as np
import pytest

from landlab_mdslide.md import PAPER, BlockModel, Parameters

INVALID = [
    ("mass_mean", -1.0),
    ("mass_mean", 0.0),
    ("mass_sd", -0.1),
    ("friction_sd", -0.01),
    ("cohesion_sd", -1.0),
    ("cohesion_mean", -0.1),
    ("dt", 0.0),
    ("dt", -0.01),
    ("slope_deg", 90.0),
    ("slope_deg", -1.0),
    ("slope_deg", 120.0),
    ("spacing", 0.0),
    ("cutoff", 0.5),
    ("zone_size", 0.0),
    ("exponent", 0.0),
    ("stiffness", -1.0),
    ("viscosity", -0.01),
    ("v_threshold", -1e-3),
    ("water_per_step", -1e-4),
    ("w0", -1.0),
    ("g", -9.81),
    ("mu_s", -0.1),
    ("dt", math.nan),
    ("g", math.inf),
    ("stiffness", "stiff"),
    ("bond_rule", "literal"),
    ("bond_rule", 1.0),
    ("bond_rule", None),
]


@pytest.mark.parametrize(("name", "value"), INVALID)
def test_invalid_value_names_the_field(name, value):
    with pytest.raises(ValueError, match=rf"Parameters\.{name}\b"):
        Parameters(**{name: value})


def test_wet_friction_above_dry_is_rejected():
    with pytest.raises(ValueError, match=r"Parameters\.mu_slow"):
        Parameters(mu_s=0.5, mu_slow=0.6)
    with pytest.raises(ValueError, match=r"Parameters\.mu_dlow"):
        Parameters(mu_d=0.5, mu_dlow=0.6)


def test_defaults_are_the_paper_preset_and_frozen():
    assert Parameters() == PAPER
    assert PAPER.dt == 0.01 and PAPER.spacing == 1.0
    assert PAPER.cutoff == pytest.approx(math.sqrt(2.0))
    with pytest.raises(AttributeError):
        PAPER.dt = 0.1


def test_replace_validates_and_attrs_are_flat_floats_and_names():
    assert PAPER.replace(viscosity=0.05).viscosity == 0.05
    with pytest.raises(ValueError, match="viscosity"):
        PAPER.replace(viscosity=-1)
    attrs = PAPER.to_attrs()
    assert set(attrs) == {
        "slope_deg",
        "g",
        "dt",
        "spacing",
        "mass_mean",
        "mass_sd",
        "water_per_step",
        "w0",
        "mu_s",
        "mu_slow",
        "mu_d",
        "mu_dlow",
        "friction_sd",
        "cohesion_mean",
        "cohesion_sd",
        "zone_size",
        "stiffness",
        "exponent",
        "cutoff",
        "viscosity",
        "v_threshold",
        "bond_rule",
    }
    assert attrs.pop("bond_rule") == "rest"
    assert all(isinstance(v, float) for v in attrs.values())


def test_from_attrs_round_trips_and_refuses_missing_fields():
    p = PAPER.replace(viscosity=0.05, bond_rule="cutoff")
    assert Parameters.from_attrs(p.to_attrs()) == p
    for name in ("bond_rule", "dt"):
        attrs = p.to_attrs()
        del attrs[name]
        with pytest.raises(ValueError, match=rf"Parameters\.{name}\b"):
            Parameters.from_attrs(attrs)


def test_water_ref_reproduces_the_paper_clock():
    # exp(-w / w_ref) with w = water_per_step * t / dt equals exp(-w0 t)
    p = Parameters(water_per_step=0.002, dt=0.01, w0=1.5)
    t = 0.73
    assert (p.water_per_step * t / p.dt) / p.water_ref == pytest.approx(p.w0 * t)
    assert Parameters(water_per_step=0.0).water_ref == math.inf
    assert Parameters(w0=0.0).water_ref == math.inf


# kinetic friction above the pull: with these means every block that fails is held
# in place by its kinetic friction; 160 of 160 blocks sat flagged moving, without a word
HELD = {"mu_s": 0.8, "mu_slow": 0.5, "mu_d": 0.7, "mu_dlow": 0.65}


def test_a_surface_whose_means_hold_every_failed_block_warns():
    with pytest.warns(UserWarning, match=r"wet friction \(mu_slow, mu_dlow\) = \(0.5, 0.65\)"):
        BlockModel.lattice(4, 3, Parameters(**HELD))
    with pytest.warns(UserWarning, match=r"dry friction \(mu_s, mu_d\)"):
        p = Parameters(slope_deg=40.0, mu_s=0.8, mu_slow=0.5, mu_d=0.85, mu_dlow=0.5)
        BlockModel.lattice(4, 3, p)


def test_the_held_warning_names_the_callers_line():
    p = Parameters(**HELD)  # a Parameters alone does not warn: it may be a sweep's
    for make in (
        lambda: BlockModel.lattice(4, 3, p),
        lambda: BlockModel([0.0, 1.0], [0.0, 0.0], [1.0, 1.0], p),
    ):
        with pytest.warns(UserWarning) as record:
            make()
        assert record[0].filename == __file__


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"mu_slow": 0.55, "mu_dlow": 0.56},
        {"slope_deg": 40.0, "mu_slow": 0.5, "mu_dlow": 0.55},
        {**HELD, "water_per_step": 0.0},  # no rain: the blocks never reach the wet pair
        {**HELD, "w0": 0.0},  # no decay: the same
    ],
)
def test_means_that_let_failed_blocks_slide_do_not_warn(changes):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        BlockModel.lattice(4, 3, Parameters(**changes))


def test_blocks_with_their_own_dynamic_friction_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        BlockModel.lattice(4, 3, Parameters(**HELD), dynamic_friction=(0.4, 0.3))


def test_parameters_take_keywords_only():
    # the block fields come first since Parameters extends BlockParameters: a positional
    # value would land elsewhere, so none is taken
    with pytest.raises(TypeError):
        Parameters(30.0)


def test_a_block_held_by_kinetic_friction_counts_as_moving_and_stays_put():
    # the definition the warning states: failed (moving), with zero speed and no displacement
    p = Parameters(**HELD, friction_sd=0.0, cohesion_sd=0.0)
    with pytest.warns(UserWarning):
        model = BlockModel.lattice(16, 10, p, seed=0)
    start = model.x.copy()
    model.advance(5000)
    assert model.moving.all()
    assert np.array_equal(model.vx, np.zeros(160)) and np.array_equal(model.vy, np.zeros(160))
    assert np.array_equal(model.x, start)
