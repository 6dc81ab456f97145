"""The paper's qualitative behaviour with the default preset (60 x 20 blocks, mu = 0.01)."""

import numpy as np
import pytest

from landlab_mdslide.md import PAPER, BlockModel


@pytest.fixture(scope="module")
def paper_run():
    model = BlockModel.lattice(60, 20, PAPER, seed=0)
    ds = model.run(3000, record_every=1)
    return model, ds


@pytest.mark.slow
def test_first_triggers_between_80_and_180_steps(paper_run):
    model, ds = paper_run
    steps = model.trigger_time / PAPER.dt
    first = np.nanmin(steps)
    assert 80 <= first <= 180
    # a subset, not all blocks, has moved by step 180
    early = np.sum(steps <= 180)
    assert 0 < early < 0.5 * model.n_blocks


@pytest.mark.slow
def test_motion_fractures_and_resticking(paper_run):
    model, ds = paper_run
    assert ds.n_moving.max() > 100  # motion spreads
    assert int(ds.n_broken[-1]) > 0  # bonds break: fractures
    assert int(ds.n_stopped.sum()) > 0  # blocks stick again
    assert int(ds.n_started.sum()) > np.isfinite(model.trigger_time).sum()  # and restart
    assert float(ds.x_com[-1] - ds.x_com[0]) > 0.1  # the mass moved downslope
    assert not ds.moving.values[-1].all()  # part of the lattice holds
