"""The soil ledger as a unit: every cubic metre of soil is in the grid, in blocks or exported."""

import numpy as np
import pytest

from landlab_mdslide import patches as pt
from landlab_mdslide.ledger import SoilLedger
from landlab_mdslide.synthetic import demo_inputs

CELL = 100.0  # m2: the 10 m cells of demo_inputs


def patch_on(nodes, shape=(6, 8)):
    """A patch of one block per node of ``nodes`` on demo_inputs' 30 degree slope."""
    terrain, soil, rules = demo_inputs(shape)
    n = shape[0] * shape[1]
    dzdx = np.full(n, -np.tan(np.radians(30.0)))
    zeros = np.zeros(n)
    patch = pt.new_patch(terrain, soil, rules, np.asarray(nodes), 0.0, dzdx, zeros, zeros)
    return terrain, patch


def total_m3(ledger, patches, terrain):
    """Soil in the grid plus in the blocks plus exported (m3)."""
    arrived, _, on_outlets = ledger.carried(patches, terrain, CELL)
    in_grid = float((ledger.base_m + arrived).sum() * CELL)
    return in_grid + on_outlets + ledger.exported_dissolved_m3


def test_seeding_hands_the_soil_to_the_blocks_and_keeps_the_total():
    terrain, patch = patch_on([19, 20, 27])
    ledger = SoilLedger.start(np.ones(48))
    ledger.hand_to_blocks([19, 20, 27], CELL)
    assert ledger.base_m[[19, 20, 27]].tolist() == [0.0, 0.0, 0.0]
    assert total_m3(ledger, [patch], terrain) == pytest.approx(48 * CELL, rel=1e-12)


def test_a_dissolved_patch_books_its_move_as_erosion_and_deposition():
    terrain, patch = patch_on([19, 20])
    ledger = SoilLedger.start(np.ones(48))
    ledger.hand_to_blocks([19, 20], CELL)
    patch.model.set_positions(patch.model.x + 10.0, patch.model.y)  # a cell downslope
    ledger.dissolve(patch, terrain, CELL)
    under = patch.nodes_under(terrain)
    assert sorted(under.tolist()) == [20, 21]
    assert ledger.base_m[19] == 0.0 and ledger.base_m[21] == pytest.approx(2.0)
    change = ledger.dissolved_change_m
    assert change[19] == pytest.approx(-1.0) and change[21] == pytest.approx(1.0)
    assert change[20] == pytest.approx(0.0)  # left by one block, reached by the other
    assert float(ledger.base_m.sum() * CELL) == pytest.approx(48 * CELL, rel=1e-12)


def test_blocks_on_an_outlet_are_exported_and_the_total_is_kept():
    terrain, patch = patch_on([19])
    ledger = SoilLedger.start(np.ones(48))
    ledger.hand_to_blocks([19], CELL)
    ledger.export(patch, np.array([True]), CELL)
    assert ledger.exported_dissolved_m3 == pytest.approx(CELL)
    assert ledger.dissolved_change_m[19] == pytest.approx(-1.0)


def test_an_external_removal_beyond_the_grid_soil_is_the_shortfall():
    ledger = SoilLedger.start(np.ones(4))
    ledger.hand_to_blocks([1], CELL)  # node 1 shows 1 m, all of it in blocks
    assert ledger.shortfall(np.array([1.0, 0.4, 1.0, 1.0])).tolist() == [0.0, 0.6, 0.0, 0.0]
    ledger.take_in(np.array([0.5, 1.0, 1.0, 1.0]), CELL)  # 0.5 m taken from node 0's grid soil
    assert ledger.external_change_m.tolist() == [-0.5, 0.0, 0.0, 0.0]
    assert ledger.unbooked_m3 == 0.0


def test_a_removal_with_no_soil_to_take_is_clamped_and_counted():
    ledger = SoilLedger.start(np.ones(2))
    ledger.take_in(np.array([-0.25, 1.0]), CELL)  # more than the node held, no blocks there
    assert ledger.base_m.tolist() == [0.0, 1.0]
    assert ledger.unbooked_m3 == pytest.approx(0.25 * CELL)
    assert ledger.external_change_m.tolist() == [-1.0, 0.0]
