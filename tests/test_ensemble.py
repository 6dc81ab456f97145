import os
import signal
import threading
import time

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_mdslide import MDShallowLandslider
from landlab_mdslide.ensemble import run_ensemble
from landlab_mdslide.md import PAPER

distributed = pytest.importorskip("dask.distributed")

MEMBERS = dict(nx=20, ny=8, n_steps=600, record_every=20)
PARAMS = [PAPER.replace(viscosity=v) for v in (0.05, 0.01, 0.0, 0.01)]
SEEDS = [0, 1, 2, 3]


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as c:
        yield c


@pytest.fixture(scope="module")
def serial():
    return run_ensemble(PARAMS, SEEDS, **MEMBERS)


def _same_bits(a, b):
    assert a.sizes == b.sizes
    for name in a.variables:
        assert a[name].values.tobytes() == b[name].values.tobytes(), name


def test_serial_ensemble_has_members_and_parameters(serial):
    assert serial.sizes["member"] == 4
    assert serial.viscosity.values.tolist() == [0.05, 0.01, 0.0, 0.01]
    assert serial.seed.values.tolist() == SEEDS
    assert "viscosity" not in serial.attrs  # a coordinate now, not an attribute


def test_bad_ensemble_arguments():
    with pytest.raises(ValueError, match="one per seed"):
        run_ensemble(PARAMS[:2], SEEDS, **MEMBERS)
    with pytest.raises(ValueError, match="Parameters"):
        run_ensemble(["paper"], [0], **MEMBERS)


@pytest.mark.slow
def test_cluster_by_address_equals_serial(cluster, serial):
    _same_bits(run_ensemble(PARAMS, SEEDS, **MEMBERS, client=cluster.scheduler_address), serial)


@pytest.mark.slow
def test_a_killed_worker_loses_no_member(cluster):
    params = [PAPER.replace(viscosity=0.01)] * 6
    seeds = list(range(10, 16))
    long = dict(nx=40, ny=20, n_steps=4000, record_every=500)  # ~1 s per member
    expected = run_ensemble(params, seeds, **long)
    with distributed.Client(cluster) as client:
        out = []
        runner = threading.Thread(
            target=lambda: out.append(run_ensemble(params, seeds, **long, client=client))
        )
        runner.start()
        deadline = time.time() + 60
        while time.time() < deadline and not any(client.processing().values()):
            time.sleep(0.05)
        busy = [w for w, tasks in client.processing().items() if tasks]
        assert busy, "no member was running"
        pid = client.run(os.getpid, workers=busy[:1])[busy[0]]
        os.kill(pid, signal.SIGKILL)  # a hard kill from outside; the nanny starts a new one
        runner.join(timeout=300)
    assert out, "the ensemble did not finish"
    assert out[0].sizes["member"] == 6
    _same_bits(out[0], expected)


def _storm(client):
    grid = RasterModelGrid((8, 6), xy_spacing=10.0)
    grid.add_field("topographic__elevation", 100 - 0.7 * grid.x_of_node, at="node")
    grid.add_ones("soil__depth", at="node")
    grid.add_full("rainfall__flux", 30.0, at="node")
    slider = MDShallowLandslider(grid, client=client)
    for _ in range(4):
        slider.run_one_step(3600.0)
    return grid, slider


@pytest.mark.slow
def test_component_with_a_client_equals_without(cluster):
    grid_a, a = _storm(None)
    with distributed.Client(cluster) as client:
        grid_b, b = _storm(client)
    assert grid_a.at_node["landslide__failed"].any()
    for name in grid_a.at_node:
        assert np.array_equal(grid_a.at_node[name], grid_b.at_node[name], equal_nan=True), name
    assert a.exported_volume == b.exported_volume


@pytest.mark.slow
def test_the_reports_member_function_on_the_cluster_equals_serial(cluster):
    """The reproduction report's members (scalar series only) are Dask tasks too."""
    from landlab_mdslide.reproduction import paper_member

    kwargs = dict(nx=20, ny=8, n_steps=200, member=paper_member)
    serial = run_ensemble(PAPER, [0, 1], **kwargs)
    assert serial.sizes["lag"] > 200 and "x" not in serial  # no per-block positions kept
    with distributed.Client(cluster) as client:
        _same_bits(run_ensemble(PAPER, [0, 1], **kwargs, client=client), serial)


def test_members_of_other_dt_keep_their_own_times():
    # join="override" gave every member the first member's time axis
    from landlab_mdslide.ensemble import run_member, stack_members
    from landlab_mdslide.md import PAPER

    params = [PAPER, PAPER.replace(dt=0.005)]
    members = [run_member(p, 3, 6, 3, 40, 10) for p in params]
    ens = stack_members(members, params, [3, 3])
    for k, member in enumerate(members):
        assert np.array_equal(ens.member_time[k].values, member.time.values)
        assert np.array_equal(ens.kinetic_energy[k].values, member.kinetic_energy.values)
    assert "time" not in ens.indexes and ens.member_time.attrs == members[0].time.attrs
    same = stack_members(members[:1] * 2, params[:1] * 2, [3, 4])
    assert "member_time" not in same.coords and np.array_equal(same.time, members[0].time)
