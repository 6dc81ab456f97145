import numpy as np
import pytest

from landlab_mdslide.md import BlockModel


def _perturbed_lattice(rng, nx=12, ny=10):
    """A jittered lattice whose 8 neighbours are all bonded and no new contact forms.

    The truncated 2-1 law has U(r_c) != 0, so a pair entering or leaving the cutoff changes
    the total energy by a jump no integrator removes; a cutoff of 1.6 bonds every diagonal
    of a lattice jittered by 0.03 and keeps next-nearest blocks (at 2) out of range.
    """
    ix, iy = np.divmod(np.arange(nx * ny), ny)
    x = ix + rng.normal(0, 0.03, nx * ny)
    y = iy + rng.normal(0, 0.03, nx * ny)
    mass = rng.uniform(0.8, 1.2, nx * ny)
    vx = rng.normal(0.05, 0.2, nx * ny)
    vy = rng.normal(-0.02, 0.2, nx * ny)
    return x, y, mass, vx, vy


@pytest.fixture
def bonded(free_params):
    return free_params.replace(cutoff=1.6)


def _momentum(ds):
    px = (ds.mass * ds.vx).sum("block").values
    py = (ds.mass * ds.vy).sum("block").values
    return px, py


def test_momentum_is_conserved(bonded, rng):
    x, y, mass, vx, vy = _perturbed_lattice(rng)
    model = BlockModel(x, y, mass, bonded, vx=vx, vy=vy)
    assert model.n_bonds == 416
    p0 = np.array([np.sum(mass * vx), np.sum(mass * vy)])
    ds = model.run(2000, record_every=10)
    px, py = _momentum(ds)
    assert model.moving.all()
    assert float(ds.potential_energy.max()) > 0  # the bonds did work
    err = np.hypot(px - p0[0], py - p0[1]).max() / np.hypot(*p0)
    assert err < 1e-10


def _energy_error(params, x, y, mass, vx, vy, t_end):
    n_steps = int(round(t_end / params.dt))
    model = BlockModel(x, y, mass, params, vx=vx, vy=vy)
    e0 = 0.5 * np.sum(mass * (vx**2 + vy**2)) + model.potential_energy()
    ds = model.run(n_steps, record_every=1)
    energy = ds.kinetic_energy.values + ds.potential_energy.values
    return np.abs(energy - e0).max() / e0


def test_energy_error_is_second_order_in_dt(bonded, rng):
    x, y, mass, vx, vy = _perturbed_lattice(rng)
    coarse = _energy_error(bonded.replace(dt=0.02), x, y, mass, vx, vy, 20.0)
    fine = _energy_error(bonded.replace(dt=0.01), x, y, mass, vx, vy, 20.0)
    assert 1e-5 < coarse < 1e-2
    assert coarse / fine == pytest.approx(4.0, rel=0.15)
