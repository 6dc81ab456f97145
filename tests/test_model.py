import numpy as np
import pytest
import xarray as xr

from landlab_mdslide.md import BlockModel, Parameters
from landlab_mdslide.md import _reference as ref
from landlab_mdslide.md.arrays import Neighbours
from landlab_mdslide.md.model import SKIN_FRACTION
from landlab_mdslide.md.parameters import CUTOFF_TOLERANCE
from landlab_mdslide.md.surface import Surface


def test_same_seed_gives_identical_dataset():
    a = BlockModel.lattice(20, 8, Parameters(), seed=11).run(600, record_every=3)
    b = BlockModel.lattice(20, 8, Parameters(), seed=11).run(600, record_every=3)
    xr.testing.assert_identical(a, b)
    for name in a.data_vars:
        assert a[name].values.tobytes() == b[name].values.tobytes()
    assert a.attrs["seed"] == 11


def test_other_seed_gives_other_masses_and_surface():
    a = BlockModel.lattice(10, 5, Parameters(), seed=1)
    b = BlockModel.lattice(10, 5, Parameters(), seed=2)
    assert not np.array_equal(a.mass, b.mass)
    assert not np.array_equal(a.surface.layers, b.surface.layers)
    assert (a.mass > 0).all()


def test_a_second_run_continues_the_first():
    whole = BlockModel.lattice(16, 6, Parameters(), seed=3)
    ds_whole = whole.run(500, record_every=5)
    split = BlockModel.lattice(16, 6, Parameters(), seed=3)
    first, second = split.run(230, record_every=5), split.run(270, record_every=5)
    joined = xr.concat(
        [first, second], "time", data_vars="minimal", coords="minimal", compat="override"
    )
    for name in ("x", "y", "vx", "vy", "moving", "kinetic_energy", "n_moving"):
        assert np.array_equal(joined[name].values, ds_whole[name].values)
    assert np.array_equal(split.trigger_time, whole.trigger_time, equal_nan=True)


def test_dataset_describes_itself_and_roundtrips_netcdf(tmp_path):
    ds = BlockModel.lattice(8, 4, Parameters(), seed=0).run(200, record_every=50)
    assert ds.sizes == {"time": 4, "block": 32}
    for name, var in {**ds.data_vars, "time": ds.time}.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    assert ds.time.values[0] == pytest.approx(0.5)
    assert ds.attrs["viscosity"] == Parameters().viscosity and "history" in ds.attrs
    path = tmp_path / "run.nc"
    ds.to_netcdf(path)
    with xr.open_dataset(path) as back:
        xr.testing.assert_identical(back.load(), ds)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(mass=[1.0, -1.0]), r"mass\[1\]"),
        (dict(mass=[1.0, np.nan]), r"mass\[1\]"),
        (dict(x=[0.0, np.inf]), r"x\[1\]"),
        (dict(y=[0.0]), "y must have 2 values"),
        (dict(water=[0.0, -0.1]), r"water\[1\]"),
        (dict(vx=[0.0, np.nan]), r"vx\[1\]"),
        (dict(params="paper"), "params must be a Parameters"),
        (dict(break_force=0.0), "break_force"),
    ],
)
def test_bad_block_input_is_rejected(kwargs, match):
    args = dict(x=[0.0, 1.0], y=[0.0, 0.0], mass=[1.0, 1.0], params=Parameters())
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        BlockModel(args.pop("x"), args.pop("y"), args.pop("mass"), args.pop("params"), **args)


@pytest.mark.parametrize(("nx", "ny"), [(0, 3), (3, 1.5), (-2, 2)])
def test_bad_lattice_size_is_rejected(nx, ny):
    with pytest.raises(ValueError, match="nx|ny"):
        BlockModel.lattice(nx, ny, Parameters())


@pytest.mark.parametrize(("n_steps", "record_every"), [(-1, 1), (10, 0), (2.5, 1), (10, True)])
def test_bad_run_arguments_are_rejected(n_steps, record_every):
    model = BlockModel.lattice(3, 3, Parameters())
    with pytest.raises(ValueError, match="n_steps|record_every"):
        model.run(n_steps, record_every)
    assert model.step == 0


def test_blow_up_names_the_blocks_and_the_step(free_params):
    p = free_params.replace(stiffness=1e-3)
    model = BlockModel([0.0, 1.2], [0.0, 0.0], [1.0, 1.0], p, vx=[10.0, -10.0])
    with pytest.raises(FloatingPointError, match=r"blocks 0 and 1 .* step 6"):
        model.run(100)


def test_a_block_may_move_any_distance_in_a_step(free_params):
    # a spacing per step, three times the Verlet skin: the list is rebuilt after the drift
    model = BlockModel([0.0], [0.0], [1.0], free_params, vx=[100.0])
    model.run(10)
    assert model.x.tolist() == [10.0] and model.vx.tolist() == [100.0]


def test_a_lattice_sliding_at_045_spacing_per_step_runs_and_keeps_its_bonds(free_params):
    vx = 0.45 * free_params.spacing / free_params.dt
    model = BlockModel.lattice(12, 5, free_params, vx=np.full(60, vx), vy=np.full(60, 0.3 * vx))
    x0, y0 = model.x.copy(), model.y.copy()
    model.run(300, record_every=300)
    assert model.n_broken == 0 and model.moving.all()
    np.testing.assert_allclose(model.x - x0, 300 * 0.45, rtol=1e-9)
    np.testing.assert_allclose(model.y - y0, 300 * 0.135, rtol=1e-9)
    fx, fy = model.pair_force_vectors
    assert np.abs(fx).max() < 1e-6 and np.abs(fy).max() < 1e-6


def test_a_slab_sliding_as_one_keeps_its_pair_list(free_params):
    # 100 steps of 0.01 spacing: each block moves 3 skins, the blocks not apart. The bound of
    # the moves relative to a common shift sums round-off only, so the list built at the
    # start still holds (the longest move alone rebuilt it every few steps: 0.1 left over)
    vx = 0.01 * free_params.spacing / free_params.dt
    model = BlockModel.lattice(12, 5, free_params, vx=np.full(60, vx))
    model.advance(100)
    assert model.moving.all() and model.x.min() > 0.99
    assert model._ledger.drift[0] < 1e-9


def crossing_lattices(p, vx_second, n_steps, held=False):
    """Two 3 x 4 lattices in offset lanes, the first at 45 (0.45 spacing per step) and the
    second at ``vx_second``, checked against the brute-force pair forces after every step.

    Returns the steps at which the second lattice felt a contact force.
    """
    y = np.arange(4.0)
    x = np.repeat([0.0, 1.0, 2.0], 4)
    model = BlockModel(
        np.r_[x, x + 8.0],
        np.r_[np.tile(y, 3), np.tile(y, 3) + 0.5],
        np.ones(24),
        p,
        vx=np.r_[np.full(12, 45.0), np.full(12, vx_second)],
    )
    bi, bj, rest = (b.tolist() for b in model.bonds()[:3])
    bonds = dict(zip(zip(bi, bj, strict=True), rest, strict=True))
    touched = 0
    for _ in range(n_steps):
        model.advance(1)
        if held:
            assert not model.moving[12:].any()  # the second lattice holds
        fx, fy = ref.pair_forces(model.x, model.y, bonds, p)
        got_x, got_y = model.pair_force_vectors
        np.testing.assert_allclose(got_x, fx, atol=1e-12)
        np.testing.assert_allclose(got_y, fy, atol=1e-12)
        touched += int(np.any(np.abs(fx[12:]) > 0))
    return touched


def test_a_slab_sliding_past_static_blocks_finds_its_contacts(free_params):
    # the moves' box includes the static blocks' zero moves: a slab passing a static lattice
    # rebuilds its list as a lone fast block would, and no contact is missed
    p = free_params.replace(mu_s=1.0, mu_slow=1.0, stiffness=1e-3)  # held, frictionless slide
    assert crossing_lattices(p, 0.0, 40, held=True) > 5  # the slab did pass the static blocks


def test_contacts_are_found_whatever_the_speed(free_params):
    # two lattices cross each other in offset lanes at 0.9 spacing per step relative speed:
    # after every step the pair forces are the brute-force ones (no contact missed)
    p = free_params.replace(stiffness=1e-3)
    assert crossing_lattices(p, -45.0, 30) > 5  # the lattices did meet


def test_a_step_beyond_the_bonds_stability_limit_is_refused(free_params):
    p = free_params.replace(stiffness=1e5)
    with pytest.raises(ValueError, match=r"Parameters.dt = 0.01 is beyond the stability limit"):
        BlockModel.lattice(4, 4, p)
    assert BlockModel.lattice(4, 4, free_params).stable_dt() > free_params.dt


def test_a_fast_block_never_crosses_a_wall_one_zone_thick(free_params):
    layers = np.zeros((9, 12, 3))
    layers[8, 6] = 1.0  # a wall across the plane, one zone thick
    surface = Surface(0.0, 0.0, 1.0, layers)
    # 2.5 zones per step: without sub-moves the block would jump the wall in one step
    model = BlockModel([1.5], [1.5], [1.0], free_params, vx=[250.0], surface=surface)
    model.run(20)
    assert 5.0 <= model.x[0] < 6.0 and model.vx[0] == 0.0


def test_pair_list_grows_when_blocks_crowd(free_params):
    # a dense cloud: more unbonded neighbours than the initial list (n + 16) holds
    rng = np.random.default_rng(0)
    x, y = rng.uniform(0, 12, 1500), rng.uniform(0, 12, 1500)
    keep = np.ones(x.size, bool)
    for i in range(x.size):  # no two blocks closer than 0.25
        if keep[i]:
            keep[(np.hypot(x - x[i], y - y[i]) < 0.25) & (np.arange(x.size) > i)] = False
    x, y = x[keep], y[keep]
    model = BlockModel(x, y, np.ones(x.size), free_params)
    n_entries = int(model._ledger.nlist[0])
    assert n_entries > x.size + 16  # more than the list held at first: it had to grow
    bonded = set(zip(*(b.tolist() for b in model.bonds()[:2]), strict=True))
    r_list = free_params.cutoff * (1 + CUTOFF_TOLERANCE) + SKIN_FRACTION * free_params.spacing
    owner = np.repeat(np.arange(x.size), np.diff(model._ledger.nbr_ptr))
    entries = list(zip(owner.tolist(), model._ledger.nbr_j[:n_entries].tolist(), strict=True))
    found = {(min(i, j), max(i, j)) for i, j in entries}
    assert len(entries) == 2 * len(found)  # each pair in both blocks' lists
    assert found == ref.pairs_within(x, y, r_list) - bonded


def test_state_roundtrip_through_netcdf_continues_bit_for_bit(tmp_path):
    whole = BlockModel.lattice(20, 8, Parameters(), seed=5)
    ref = whole.run(900, record_every=5)
    part = BlockModel.lattice(20, 8, Parameters(), seed=5)
    part.run(400, record_every=400)
    path = tmp_path / "state.nc"
    part.state().to_netcdf(path)
    with xr.open_dataset(path) as saved:
        resumed = BlockModel.from_state(saved.load())
    rest = resumed.run(500, record_every=5)
    tail = ref.isel(time=slice(ref.sizes["time"] - rest.sizes["time"], None))
    for name in ("x", "y", "vx", "vy", "moving", "kinetic_energy", "n_broken"):
        assert rest[name].values.tobytes() == tail[name].values.tobytes(), name
    assert np.array_equal(resumed.trigger_time, whole.trigger_time, equal_nan=True)


def test_set_water_rate_changes_the_wetting_from_now_on():
    model = BlockModel.lattice(3, 3, Parameters(), seed=0)
    model.run(100, record_every=100)
    before = model.water.copy()
    model.set_water_rate(0.0)
    model.run(100, record_every=100)
    assert np.array_equal(model.water, before)
    model.set_water_rate(0.01)
    model.run(10, record_every=10)
    assert np.allclose(model.water, before + 0.1)


def test_advance_is_run_without_records():
    a = BlockModel.lattice(16, 6, Parameters(), seed=8)
    b = BlockModel.lattice(16, 6, Parameters(), seed=8)
    a.advance(700)
    b.run(700, record_every=7)
    assert a.step == b.step == 700
    assert np.array_equal(a.x, b.x) and np.array_equal(a.vx, b.vx)
    assert np.array_equal(a.trigger_time, b.trigger_time, equal_nan=True)
    with pytest.raises(ValueError, match="n_steps"):
        a.advance(-3)


def test_a_broken_bond_is_a_contact_at_once_without_a_list_rebuild(free_params):
    # a jostled lattice whose bonds break by force while their blocks are still in contact
    # range: the pair's contact force comes from the bond pass until the list is next built
    # (no rebuild for a break), and equals the list's contact force to round-off
    rng = np.random.default_rng(7)
    x, y = np.meshgrid(np.arange(6.0), np.arange(6.0))
    n = x.size
    model = BlockModel(
        x.ravel(),
        y.ravel(),
        np.ones(n),
        free_params,
        vx=rng.normal(0.0, 0.4, n),
        vy=rng.normal(0.0, 0.4, n),
        break_force=0.4,
    )
    checked = 0
    for _ in range(400):
        before, ptr_before = model.n_broken, model._ledger.nbr_ptr.copy()
        model.advance(1)
        if model.n_broken == before:
            continue
        assert model._ledger.nlist[1] == 0  # no rebuild pending for the break
        if model._ledger.drift[0] > 0.0:  # the list was not rebuilt in this step for drift either
            np.testing.assert_array_equal(model._ledger.nbr_ptr, ptr_before)
        energy = model.potential_energy()
        fx, fy = model.pair_force_vectors
        listed = BlockModel.from_state(model.state())
        listed.set_positions(model.x, model.y)  # rebuilds the list: the pair is listed now
        np.testing.assert_allclose(listed.pair_force_vectors[0], fx, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(listed.pair_force_vectors[1], fy, rtol=1e-12, atol=1e-13)
        assert listed.potential_energy() == pytest.approx(energy, rel=1e-12, abs=1e-13)
        checked += 1
    assert checked >= 3


@pytest.mark.parametrize("damping", [0.0, 0.3])
def test_bonds_broken_and_listed_leave_the_bond_pass_with_the_same_bits(
    free_params, damping, monkeypatch
):
    # a jostled lattice whose bonds break: once most of them are broken and listed as
    # contacts, the kernels' bonds leave them out (their force there is 0); every bit of the
    # run is that of a model that keeps them all, and bonds() and state() still hold them
    from landlab_mdslide.md import running as model_module

    def jostled():
        rng = np.random.default_rng(7)
        x, y = np.meshgrid(np.arange(8.0), np.arange(8.0))
        n = x.size
        return BlockModel(
            x.ravel(), y.ravel(), np.ones(n), free_params, vx=rng.normal(0.0, 0.6, n),
            vy=rng.normal(0.0, 0.6, n), break_force=0.3, contact_damping=damping,
        )  # fmt: skip

    dropping = jostled()
    keeping = jostled()
    runs = []
    for model, fraction in ((dropping, model_module.DROP_BROKEN_FRACTION), (keeping, 2.0)):
        monkeypatch.setattr(model_module, "DROP_BROKEN_FRACTION", fraction)
        runs.append([model.run(40, record_every=10) for _ in range(10)])
    assert dropping._bonds.i.size < 0.75 * dropping.n_bonds  # left out: most broke
    assert keeping._bonds.i.size == keeping.n_bonds
    for a, b in zip(*runs, strict=True):
        for name in ("x", "y", "vx", "vy", "kinetic_energy", "potential_energy"):
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    for a, b in zip(dropping.bonds(), keeping.bonds(), strict=True):
        np.testing.assert_array_equal(a, b)
    saved_a, saved_b = dropping.state(), keeping.state()
    np.testing.assert_array_equal(saved_a["bond_alive"].values, saved_b["bond_alive"].values)
    assert dropping.n_broken == keeping.n_broken > 0


@pytest.mark.parametrize("crowded", [False, True])
def test_the_pair_list_is_the_same_whether_its_rows_spill_or_not(free_params, crowded):
    # the list is built in one scan into rows of LIST_ROW entries per block, and by a second
    # scan when a block has more: both give every pair within range once per block, in the
    # scan order
    from landlab_mdslide.md._kernels import LIST_ROW

    rng = np.random.default_rng(3)
    side = 6.0 if crowded else 30.0
    x, y = rng.uniform(0, side, 400), rng.uniform(0, side, 400)
    keep = np.ones(x.size, bool)
    for i in range(x.size):  # no two blocks closer than 0.3
        if keep[i]:
            keep[(np.hypot(x - x[i], y - y[i]) < 0.3) & (np.arange(x.size) > i)] = False
    x, y = x[keep], y[keep]
    model = BlockModel(x, y, np.ones(x.size), free_params, bond_range=0.01)  # no bonds
    assert model.n_bonds == 0
    counts = np.diff(model._ledger.nbr_ptr)
    assert (counts.max() > LIST_ROW) == crowded
    r_list = free_params.cutoff * (1 + CUTOFF_TOLERANCE) + SKIN_FRACTION * free_params.spacing
    owner = np.repeat(np.arange(x.size), counts)
    entries = list(zip(owner.tolist(), model._ledger.nbr_j[: counts.sum()].tolist(), strict=True))
    found = {(min(i, j), max(i, j)) for i, j in entries}
    assert len(entries) == 2 * len(found)
    assert found == ref.pairs_within(x, y, r_list)


@pytest.mark.parametrize("r", [0.55, 0.8, 0.999, 1.2, 1.414, 1.6])
@pytest.mark.parametrize("damping", [0.0, 0.5])
def test_a_pending_broken_pair_gets_the_listed_contact_force_bit_for_bit(free_params, r, damping):
    # a broken bond the list does not hold yet (flag 2) is a contact of the bond pass: the
    # same force, to the bit, as the list's contact of the same pair (flag 0, listed), with
    # the dashpot while pressed, unequal masses and stiffness scales
    from landlab_mdslide.md import _kernels as K

    angle = 0.3
    model = BlockModel(
        [0.0, r * np.cos(angle)],
        [0.0, r * np.sin(angle)],
        [1.0, 2.5],
        free_params,
        vx=[-0.5, 0.4],
        vy=[0.1, -0.2],
        stiffness_scale=[1.0, 0.6],
        contact_damping=damping,
        bond_range=2.0,  # a bond even beyond the contact range
    )
    assert model.n_bonds == 1
    forces = []
    for flag, nbr_ptr, nbr_j in (
        (K.BOND_UNLISTED, np.zeros(3, np.int32), np.zeros(2, np.int32)),
        (K.BOND_BROKEN, np.array([0, 1, 2], np.int32), np.array([1, 0], np.int32)),
    ):
        bonds = model._bonds._replace(alive=np.full(1, flag, np.uint8))
        kin = model._kin._replace(fx=np.zeros(2), fy=np.zeros(2))
        broken = K.pair_forces(
            kin, model._blocks, bonds, Neighbours(nbr_ptr, nbr_j), model._step_params,
            np.zeros(4, np.int64),
        )  # fmt: skip
        assert broken == 0
        forces.append((kin.fx, kin.fy))
    (fx_pending, fy_pending), (fx_listed, fy_listed) = forces
    np.testing.assert_array_equal(fx_pending, fx_listed)
    np.testing.assert_array_equal(fy_pending, fy_listed)
    assert (fx_pending != 0.0).any() == (r <= free_params.cutoff * (1 + CUTOFF_TOLERANCE))


def test_zones_near_a_wall_are_the_walls_and_their_eight_neighbours():
    # blocks in a zone marked 0 skip their wall checks: every zone that a move shorter than
    # the zone length can take a block into a wall from must be marked
    from landlab_mdslide.md import zones as Z

    surf = np.zeros((6, 5, len(Z.LAYERS)))
    surf[0, 4, Z.WALL] = 1.0  # a corner wall
    surf[3, 2, Z.WALL] = 1.0
    surf[5, 0, Z.WALL] = 2.0  # an outlet is no wall
    geom = Z.ZoneMap(False, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0, 0, False)
    near = Z.walls_near(surf, geom, 0.5)
    expected = np.zeros((6, 5), np.uint8)
    expected[0:2, 3:5] = 1
    expected[2:5, 1:4] = 1
    np.testing.assert_array_equal(near, expected)
    assert (Z.walls_near(surf, geom, 1.0) == 1).all()  # a reach of a zone: check everywhere
