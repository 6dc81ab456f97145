"""Patches as units: their frame, seeding, windows, growth and block properties."""

import math

import numpy as np
import pytest

from landlab_mdslide import coupling as cp
from landlab_mdslide import patches as pt
from landlab_mdslide.synthetic import demo_inputs

SHAPE = (6, 8)
N = SHAPE[0] * SHAPE[1]
TAN30 = math.tan(math.radians(30.0))


def new(nodes, per_side=1):
    terrain, soil, rules = demo_inputs(SHAPE)
    if per_side != 1:
        rules = pt.BlockRules(per_side, *list(vars(rules).values())[1:])
    dzdx = np.full(N, -TAN30)  # facing +x
    return terrain, pt.new_patch(
        terrain, soil, rules, np.asarray(nodes), 0.0, dzdx, np.zeros(N), np.zeros(N)
    )


def test_a_patch_frame_is_the_tangent_plane_of_its_nodes():
    _, patch = new([19, 20])
    assert patch.frame.dir_x == pytest.approx(1.0) and patch.frame.dir_y == pytest.approx(0.0)
    assert patch.frame.cos_slope == pytest.approx(math.cos(math.radians(30.0)))
    X, Y = patch.map_positions()
    assert np.allclose([X.mean(), Y.mean()], [35.0, 20.0])  # nodes 19, 20 at x = 30, 40 m


def test_each_node_is_seeded_with_its_soil_and_stands_on_its_origin():
    terrain, patch = new([19, 20, 27])
    assert patch.model.n_blocks == 3
    assert patch.origin.tolist() == [19, 20, 27]
    assert np.array_equal(patch.nodes_under(terrain), patch.origin)
    assert patch.volume_m3 == pytest.approx(np.full(3, 100.0))  # 1 m on 10 m cells
    assert patch.area_m2 == pytest.approx(np.full(3, 100.0))


def test_blocks_per_cell_split_a_node_into_sub_cells_of_the_same_soil():
    terrain, patch = new([19], per_side=2)
    assert patch.model.n_blocks == 4
    assert float(patch.volume_m3.sum()) == pytest.approx(100.0)
    assert (patch.nodes_under(terrain) == 19).all()


def test_the_window_holds_the_nodes_with_a_margin_and_unions_cover_both():
    window = pt.window_of(np.array([19, 20]), SHAPE)  # columns 3-4, row 2
    assert window == (1, 7, 0, 5)  # 2 cells around them, cut at the grid's edges
    corner = pt.window_of(np.array([0]), SHAPE)
    assert corner == (-1, 3, -1, 3)  # at most one ring beyond the grid
    assert pt.overlap(window, corner) and pt.union(window, corner) == (-1, 7, -1, 5)
    assert pt.interior(window, np.array([19, 20, 8]), SHAPE).tolist() == [True, True, False]


def test_dropping_blocks_keeps_the_others_and_their_bookkeeping():
    _, patch = new([19, 20, 27])
    pt.drop(patch, np.array([False, True, False]))
    assert patch.model.n_blocks == 2 and patch.origin.tolist() == [19, 27]
    assert patch.volume_m3.size == 2


def test_block_properties_carry_the_soil_and_the_voellmy_drag_of_the_depth():
    terrain, soil, rules = demo_inputs((3, 3))
    voellmy = pt.BlockRules(1, 5e6, 2000.0, 0.1, 0.01, 0.05, 500.0, 0.01)
    props = pt.block_properties(terrain, soil, voellmy, np.array([4]))
    assert props["mass"][0] == pytest.approx(1800.0 * 100.0)
    assert props["turbulence"][0] == cp.G / 500.0 / 1.0
    assert pt.block_properties(terrain, soil, rules, np.array([4]))["turbulence"][0] == 0.0
