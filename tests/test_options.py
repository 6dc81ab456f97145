"""The options have one home: their fields make the signature, the docstring names them."""

import inspect
import re
from dataclasses import fields

import pytest

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.component import SliderOptions
from landlab_mdslide.grid.options import GRID_DEFAULTS, option_defaults


def test_the_signature_is_the_options_with_their_defaults():
    params = inspect.signature(MDShallowLandslider).parameters
    keywords = {n: p.default for n, p in params.items() if p.kind is p.KEYWORD_ONLY}
    expected = {f.name: GRID_DEFAULTS.get(f.name, f.default) for f in fields(SliderOptions)}
    assert keywords == expected | {"client": None} == option_defaults()
    assert list(params)[0] == "grid"


def test_the_class_docstring_describes_every_keyword():
    described = set(re.findall(r"^    (\w+) : ", MDShallowLandslider.__doc__, re.MULTILINE))
    assert set(option_defaults()) | {"grid"} == described


def test_every_option_says_its_units():
    assert all("units" in f.metadata for f in fields(SliderOptions))


def test_a_misspelt_or_removed_keyword_is_a_type_error(flat_grid):
    with pytest.raises(TypeError, match="frictoin_angle_deg"):
        MDShallowLandslider(flat_grid, frictoin_angle_deg=30.0)
    with pytest.raises(TypeError, match="seed"):
        MDShallowLandslider(flat_grid, seed=1)  # removed: the component draws no numbers


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"blocks_per_cell": 0}, "blocks_per_cell must be an integer >= 1"),
        ({"soil_density": 1.8}, "soil_density must lie in"),
        ({"porosity": 0.0}, r"porosity must lie in \(0, 1\]"),
        ({"md_dt_s": -1.0}, "md_dt_s must be None or > 0"),
        ({"release": "all"}, "release must be one of"),
        ({"cohesion_pa": float("nan")}, "cohesion_pa must be a finite number"),
    ],
)
def test_bad_options_are_refused_by_name(options, message):
    with pytest.raises(ValueError, match=message):
        SliderOptions(**options)


@pytest.fixture
def flat_grid():
    from landlab import RasterModelGrid

    grid = RasterModelGrid((4, 4), xy_spacing=10.0)
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_ones("soil__depth", at="node")
    return grid
