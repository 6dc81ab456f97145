"""Doctest names: the patch fixtures, for the examples of ``patches.soak`` and ``merge``."""

import pytest

from landlab_mdslide.synthetic import demo_inputs


@pytest.fixture(autouse=True)
def _patch_fixtures(doctest_namespace):
    """Give every doctest ``demo_inputs`` (:mod:`landlab_mdslide.synthetic`)."""
    doctest_namespace["demo_inputs"] = demo_inputs
