"""Property tests of the block model's kernels, through the public API only.

Hypothesis draws small configurations; a brute-force NumPy oracle written from the documented
laws (every pair, no neighbour list) checks the pair forces and the potential energy. The
tests name no private array, so they hold across a rewrite of ``md/_kernels.py`` and
``md/model.py`` (``_kick`` is the one private name used: it keeps its name and signature).

Each test is derandomized (the same examples on every run, no example database), and its
example count keeps the module to a few seconds once the kernels are compiled.
"""

import math
from dataclasses import dataclass

import numpy as np
import pytest
import xarray as xr
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from landlab_mdslide.coupling import PlaneFrame
from landlab_mdslide.md import BlockModel, Parameters
from landlab_mdslide.md._kernels import _kick
from landlab_mdslide.md.parameters import CUTOFF_TOLERANCE

TOL = CUTOFF_TOLERANCE
#: Relative distance to a threshold (cutoff, bond range, break limit) under which a drawn
#: configuration is rejected: there, one rounding of the distance may flip the comparison.
TIE = 1e-12


def _settings(max_examples):
    return settings(
        max_examples=max_examples,
        deadline=None,
        derandomize=True,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    )


# ------------------------------------------------------------------------ the oracle


def law_force(r, rest, k, b):
    """``F = k [(R/r)^(2b) - (R/r)^b]``, positive when repulsive (docs of ``pair_force``)."""
    return k * ((rest / r) ** (2.0 * b) - (rest / r) ** b)


def _power_integral(r, rest, p):
    """Integral of ``(R / u)^p`` for ``u`` from ``R`` to ``r``."""
    if p == 1.0:
        return rest * np.log(r / rest)
    return rest * ((r / rest) ** (1.0 - p) - 1.0) / (1.0 - p)


def law_energy(r, rest, k, b):
    """``U = -int_R^r F``: zero at the rest length (docs of ``pair_energy``)."""
    return -k * (_power_integral(r, rest, 2.0 * b) - _power_integral(r, rest, b))


@dataclass
class Setup:
    """A drawn configuration: where the model is built, where it is moved, and its options."""

    x0: np.ndarray
    y0: np.ndarray
    x: np.ndarray
    y: np.ndarray
    params: Parameters
    kscale: np.ndarray
    attraction: bool
    break_force: float
    bond_range: float | None

    @property
    def n(self):
        return self.x0.size

    def model(self, **kwargs):
        return BlockModel(
            self.x0,
            self.y0,
            np.ones(self.n),
            self.params,
            stiffness_scale=self.kscale,
            contact_attraction=self.attraction,
            break_force=self.break_force,
            bond_range=self.bond_range,
            **kwargs,
        )


class Oracle:
    """Every pair of the setup, classified from the documented rules, with no neighbour list."""

    def __init__(self, s: Setup):
        p = s.params
        self.s = s
        self.i, self.j = np.triu_indices(s.n, 1)
        i, j = self.i, self.j
        self.d0 = np.hypot(s.x0[i] - s.x0[j], s.y0[i] - s.y0[j])
        self.bond_limit = (p.cutoff if s.bond_range is None else s.bond_range) * (1.0 + TOL)
        self.bonded = self.d0 <= self.bond_limit
        self.r_cut = p.cutoff * (1.0 + TOL)
        self.r_contact = self.r_cut if s.attraction else p.spacing
        self.scale = np.minimum(s.kscale[i], s.kscale[j])
        self.k = p.stiffness * self.scale
        self.rest = np.where(self.bonded, self.d0, p.spacing)
        if p.bond_rule == "cutoff":
            self.r_break = np.full(self.d0.shape, self.r_cut)
        else:
            self.r_break = self.d0 * (self.r_cut / p.spacing)

    def distances(self, x, y):
        return np.hypot(x[self.i] - x[self.j], y[self.i] - y[self.j])

    def breaking(self, x, y):
        """Per pair: an intact bond that is beyond its break limit at ``(x, y)``."""
        r = self.distances(x, y)
        tension = -law_force(r, self.rest, self.k, self.s.params.exponent)
        return self.bonded & ((r > self.r_break) | (tension > self.s.break_force * self.scale))

    def near_a_threshold(self, x, y):
        """Whether a comparison of the rules is within round-off of flipping at ``(x, y)``."""
        r = self.distances(x, y)
        close = [
            (self.d0, self.bond_limit),
            (r[~self.bonded], self.r_contact),
            (r[self.bonded], self.r_break[self.bonded]),
        ]
        if math.isfinite(self.s.break_force):
            tension = -law_force(r, self.rest, self.k, self.s.params.exponent)
            limit = self.s.break_force * self.scale
            close.append((tension[self.bonded], limit[self.bonded]))
        return any(np.any(np.abs(a - b) <= TIE * np.abs(b)) for a, b in close)

    def forces_and_energy(self, x, y):
        """Summed pair force per block and total pair energy, every bond intact."""
        b = self.s.params.exponent
        dx = x[self.i] - x[self.j]
        dy = y[self.i] - y[self.j]
        r = np.hypot(dx, dy)
        active = self.bonded | (r <= self.r_contact)
        f = np.where(active, law_force(r, self.rest, self.k, b), 0.0) / r
        fx = np.bincount(self.i, f * dx, self.s.n) - np.bincount(self.j, f * dx, self.s.n)
        fy = np.bincount(self.i, f * dy, self.s.n) - np.bincount(self.j, f * dy, self.s.n)
        energy = np.where(active, law_energy(r, self.rest, self.k, b), 0.0).sum()
        return fx, fy, float(energy)


def _random_points(rng, n, spacing):
    """``n`` points at least ``0.3 spacing`` apart, strictly (dart throwing in a square)."""
    side = spacing * max(1.5, 1.1 * math.sqrt(n))
    pts = []
    while len(pts) < n:
        c = rng.uniform(0.0, side, 2)
        if all(math.hypot(c[0] - q[0], c[1] - q[1]) > 0.3 * spacing for q in pts):
            pts.append(c)
    x, y = np.array(pts).T
    return x, y


@st.composite
def setups(draw, max_noise=0.05, keep_bonds=True):
    """A configuration of 2-30 blocks, the model's options, and positions to move it to.

    The move is a rigid motion (any rotation, a shift of up to 10 spacings), a stretch about
    the centroid by a factor in [0.85, 1.1] and a random noise of up to ``max_noise`` spacing
    per coordinate. With ``keep_bonds``, while a bond would be beyond its break limit the noise
    of its two blocks is halved (then zeroed), and after that the stretch is pulled back to 1:
    a contraction or a rigid motion breaks nothing, so every bond ends within its limits.
    """
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    spacing = draw(st.sampled_from([1.0, 0.5, 2.0]) | st.floats(0.5, 2.0))
    cutoff = spacing * draw(st.sampled_from([math.sqrt(2.0), 1.0]) | st.floats(1.0, 2.0))
    params = Parameters(
        spacing=spacing,
        cutoff=cutoff,
        stiffness=draw(st.floats(0.1, 10.0)),
        exponent=draw(st.sampled_from([1.0, 0.5, 0.75, 1.5, 2.0])),
        bond_rule=draw(st.sampled_from(["rest", "cutoff"])),
    )
    if draw(st.booleans()):  # a perturbed lattice
        nx, ny = draw(st.integers(1, 6)), draw(st.integers(2, 5))
        ix, iy = np.divmod(np.arange(nx * ny), ny)
        amp = draw(st.sampled_from([0.0, 0.1]) | st.floats(0.0, 0.1)) * spacing
        x0 = ix * spacing + rng.uniform(-amp, amp, ix.size)
        y0 = iy * spacing + rng.uniform(-amp, amp, ix.size)
    else:
        x0, y0 = _random_points(rng, draw(st.integers(2, 30)), spacing)
    n = x0.size
    kscale = rng.uniform(0.2, 3.0, n) if draw(st.booleans()) else np.ones(n)
    bond_range = None if draw(st.booleans()) else draw(st.floats(0.3, cutoff / spacing)) * spacing
    break_force = math.inf if draw(st.booleans()) else draw(st.floats(0.01, 5.0))
    attraction = draw(st.booleans())
    setup = Setup(x0, y0, x0, y0, params, kscale, attraction, break_force, bond_range)
    oracle = Oracle(setup)

    angle = draw(st.sampled_from([0.0]) | st.floats(-math.pi, math.pi))
    shift = rng.uniform(-10.0, 10.0, 2) * spacing * draw(st.sampled_from([0.0, 1.0]))
    stretch = draw(st.floats(0.85, 1.1) | st.sampled_from([1.0]))
    noise = rng.uniform(-1.0, 1.0, (2, n)) * draw(st.floats(0.0, max_noise)) * spacing
    cx, cy = x0.mean(), y0.mean()
    c, s = math.cos(angle), math.sin(angle)

    def moved():
        ux, uy = stretch * (x0 - cx), stretch * (y0 - cy)
        x = cx + shift[0] + c * ux - s * uy + noise[0]
        y = cy + shift[1] + s * ux + c * uy + noise[1]
        return x, y

    for attempt in range(200):
        x, y = moved()
        bad = oracle.breaking(x, y)
        if not keep_bonds or not bad.any():
            break
        ends = np.union1d(oracle.i[bad], oracle.j[bad])
        if np.any(noise[:, ends]):
            noise[:, ends] *= 0.5 if attempt < 40 else 0.0
        else:
            stretch = 1.0 + 0.5 * (stretch - 1.0) if stretch > 1.0 and attempt < 120 else 1.0
    setup.x, setup.y = x, y
    assume(not oracle.near_a_threshold(x0, y0) and not oracle.near_a_threshold(x, y))
    if keep_bonds:
        assert not oracle.breaking(x, y).any()
    return setup


# -------------------------------------------------------------- 1. forces and energy


@_settings(max_examples=400)
@given(setups())
def test_pair_forces_and_energy_match_a_brute_force_oracle(s):
    oracle = Oracle(s)
    model = s.model()
    assert model.n_bonds == int(oracle.bonded.sum())
    for moved in (False, True):  # as built (every bond at rest), then moved
        x, y = (s.x, s.y) if moved else (s.x0, s.y0)
        if moved:
            model.set_positions(x, y)
        fx, fy, energy = oracle.forces_and_energy(x, y)
        got_x, got_y = model.pair_force_vectors
        np.testing.assert_allclose(got_x, fx, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(got_y, fy, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(model.potential_energy(), energy, rtol=1e-12, atol=1e-12)
        assert model.n_broken == 0


def _still_pair(rule, **kwargs):
    """Two bonded blocks 1 apart on a level, frictional, dry plane: nothing moves by itself."""
    p = Parameters(
        slope_deg=0.0,
        mu_s=5.0,
        mu_slow=5.0,
        mu_d=5.0,
        mu_dlow=5.0,
        friction_sd=0.0,
        water_per_step=0.0,
        bond_rule=rule,
    )
    model = BlockModel([0.0, 1.0], [0.0, 0.0], [1.0, 1.0], p, quiescent_skip=False, **kwargs)
    assert model.n_bonds == 1
    return model


@pytest.mark.parametrize(
    ("rule", "r", "break_force"),
    [("rest", 1.6, math.inf), ("cutoff", 1.6, math.inf), ("rest", 1.2, 0.1)],
)
def test_a_bond_moved_past_its_limit_is_counted_broken_after_one_step(rule, r, break_force):
    model = _still_pair(rule, break_force=break_force)
    model.set_positions([0.0, r], [0.0, 0.0])  # 1.6 > sqrt 2; at 1.2 the tension is 0.56
    model.advance(1)
    assert model.step == 1 and not model.moving.any()
    assert model.n_broken == 1


@pytest.mark.parametrize("rule", ["rest", "cutoff"])
def test_a_bond_moved_past_its_limit_stops_pulling(rule):
    # once moved past its limit the bond is gone for good, and a repulsive-only contact at
    # 1.2 pulls nothing
    model = _still_pair(rule, contact_attraction=False)
    model.set_positions([0.0, 1.2], [0.0, 0.0])
    pull = -law_force(1.2, 1.0, 4.0, 1.0)  # > 0: block 0 is drawn towards block 1
    np.testing.assert_allclose(model.pair_force_vectors[0], [pull, -pull], rtol=1e-12)
    model.set_positions([0.0, 1.6], [0.0, 0.0])
    model.advance(1)
    model.set_positions([0.0, 1.2], [0.0, 0.0])
    assert not np.any(model.pair_force_vectors[0]) and model.potential_energy() == 0.0


@_settings(max_examples=60)
@given(
    rule=st.sampled_from(["rest", "cutoff"]),
    rest=st.floats(0.6, 1.4),
    speed=st.floats(0.5, 3.0),
    angle=st.floats(-math.pi, math.pi),
    aim=st.floats(-1.0, 1.0),
    stiffness=st.floats(0.5, 5.0),
    kscale=st.tuples(st.floats(0.3, 2.0), st.floats(0.3, 2.0)),
    break_force=st.just(math.inf) | st.floats(0.05, 3.0),
    attraction=st.booleans(),
)
def test_a_bond_breaks_at_the_first_step_past_its_limit(
    free_params, rule, rest, speed, angle, aim, stiffness, kscale, break_force, attraction
):
    # two free blocks (level, frictionless, inviscid, dry); one flies off roughly along the
    # bond, which stretches until its geometric or force limit, then breaks: the step whose
    # end positions first pass a limit is the first to count it, and from that step on the
    # pair acts as a contact (or not at all, beyond its range)
    p = free_params.replace(stiffness=stiffness, bond_rule=rule)
    c, s = math.cos(angle), math.sin(angle)
    heading = angle + 0.5 * aim
    model = BlockModel(
        [0.0, rest * c],
        [0.0, rest * s],
        [1.0, 1.0],
        p,
        vx=[0.0, speed * math.cos(heading)],
        vy=[0.0, speed * math.sin(heading)],
        stiffness_scale=list(kscale),
        break_force=break_force,
        contact_attraction=attraction,
    )
    assert model.n_bonds == 1
    r, broken, force = [], [], []
    for _ in range(150):
        model.advance(1)
        r.append(math.hypot(model.x[1] - model.x[0], model.y[1] - model.y[0]))
        broken.append(model.n_broken)
        fx, fy = model.pair_force_vectors
        np.testing.assert_allclose([fx[0], fy[0]], [-fx[1], -fy[1]], rtol=1e-12, atol=1e-15)
        # the pair force on block 1, radial (positive: away from block 0)
        ux, uy = (model.x[1] - model.x[0]) / r[-1], (model.y[1] - model.y[0]) / r[-1]
        force.append(fx[1] * ux + fy[1] * uy)
    r, broken, force = np.array(r), np.array(broken), np.array(force)
    scale = min(kscale)
    k = stiffness * scale
    r_cut = p.cutoff * (1 + TOL)
    r_break = r_cut * (1.0 if rule == "cutoff" else rest / p.spacing)
    r_contact = r_cut if attraction else p.spacing
    tension = -law_force(r, rest, k, 1.0)
    past = (r > r_break) | (tension > break_force * scale)
    for values, limit in ((r, r_break), (tension, break_force * scale), (r, r_contact)):
        assume(not np.any(np.isclose(values, limit, rtol=1e-9, atol=0.0)))
    first = int(np.argmax(past)) if past.any() else r.size
    assert (broken[:first] == 0).all() and (broken[first:] == 1).all()
    # a bond until it breaks; from the step it breaks, a contact at rest length `spacing`
    contact = np.where(r <= r_contact, law_force(r, p.spacing, k, 1.0), 0.0)
    expected = np.where(np.arange(r.size) < first, -tension, contact)
    np.testing.assert_allclose(force, expected, rtol=1e-9, atol=1e-12)


# ------------------------------------------------------------- 2. Newton's third law


@_settings(max_examples=80)
@given(setups(keep_bonds=False), st.integers(0, 20))
def test_pair_forces_sum_to_zero(s, n_steps):
    # bonds may break here, when moved and while stepping: the sum holds whatever the pairs
    model = s.model(quiescent_skip=False)
    model.set_positions(s.x, s.y)
    for _ in range(2):
        fx, fy = model.pair_force_vectors
        scale = max(1.0, np.abs(fx).sum() + np.abs(fy).sum())
        assert abs(fx.sum()) <= 1e-9 * scale and abs(fy.sum()) <= 1e-9 * scale
        model.advance(n_steps)


# ------------------------------------------------------------------------ 3. the kick

_component = st.just(0.0) | st.floats(1e-6, 10.0) | st.floats(-10.0, -1e-6)
_positive = st.just(0.0) | st.floats(1e-6, 100.0)


@_settings(max_examples=400)
@given(
    vx=_component,
    vy=_component,
    ax=_component,
    ay=_component,
    a_friction=_positive,
    h=st.floats(1e-4, 0.1),
    v_threshold=st.just(0.0) | st.floats(1e-6, 1.0),
)
def test_friction_in_a_kick_never_reverses_a_velocity(vx, vy, ax, ay, a_friction, h, v_threshold):
    out = np.array(_kick(vx, vy, ax, ay, a_friction, h, v_threshold))
    v, a = np.array([vx, vy]), np.array([ax, ay])
    fast = (vx != 0.0 or vy != 0.0) and vx * vx + vy * vy >= v_threshold * v_threshold
    if fast:  # the other forces first, then friction scales v' = v + h a by [0, 1]
        nv = np.array([vx + h * ax, vy + h * ay])
        assert (out * nv >= 0.0).all()  # no component changes sign (or becomes non-zero)
        speed = math.hypot(*nv)
        if speed == 0.0:
            assert (out == 0.0).all()
            return
        factor = out @ nv / speed**2
        assert -1e-12 <= factor <= 1.0 + 1e-12
        assert np.abs(out - factor * nv).max() <= 1e-12 * speed
        # friction takes h a_friction off the speed, down to rest
        assert math.hypot(*out) == pytest.approx(max(speed - h * a_friction, 0.0), abs=1e-12)
    else:  # slow or at rest: friction opposes the other forces, capped at their size
        push = h * a
        size = math.hypot(*push)
        change = out - v
        tol = 1e-12 * (np.abs(v).max() + size)
        if size == 0.0:
            assert (out == v).all()
            return
        share = change @ push / size**2
        assert -1e-12 <= share <= 1.0 + 1e-12
        assert np.abs(change - share * push).max() <= tol
        assert math.hypot(*change) <= size + tol  # never more than the other forces give
        expected = max(math.hypot(ax, ay) - a_friction, 0.0) * h
        assert math.hypot(*change) == pytest.approx(expected, abs=tol + 1e-15)


# -------------------------------------------------------------- 4. skip = stepping


@_settings(max_examples=100)
@given(
    nx=st.integers(2, 8),
    ny=st.integers(2, 8),
    seed=st.integers(0, 2**16),
    water_per_step=st.just(0.0) | st.floats(2e-4, 3e-3),
    mass_sd=st.floats(0.0, 0.3),
    friction_sd=st.sampled_from([0.0, 0.02, 0.05]),
    mu_slow=st.floats(0.45, 0.6),
    mu_d=st.floats(0.6, 0.8),
    mu_dlow=st.floats(0.55, 0.8),
    kicked=st.integers(0, 3),
    split=st.integers(0, 300),
    record_every=st.integers(1, 60),
)
@pytest.mark.filterwarnings("ignore:Parameters. wet friction:UserWarning")  # some draws: a point
def test_quiescent_skip_is_bit_identical_to_stepping(
    nx,
    ny,
    seed,
    water_per_step,
    mass_sd,
    friction_sd,
    mu_slow,
    mu_d,
    mu_dlow,
    kicked,
    split,
    record_every,
):
    # wet static friction near or below tan(30 deg) = 0.577 lets blocks trigger, and dynamic
    # friction above it stops them again. A few blocks kicked at the start slide a little,
    # stretch their bonds and stick: the skip then crosses a quiet spell with frozen, non-zero
    # pair forces (most such runs move again within the 600 steps)
    rng = np.random.default_rng(seed)
    v = np.zeros((2, nx * ny))
    v[:, rng.choice(nx * ny, kicked, replace=False)] = rng.uniform(-0.5, 0.5, (2, kicked))
    p = Parameters(
        water_per_step=water_per_step,
        mass_sd=mass_sd,
        friction_sd=friction_sd,
        mu_slow=mu_slow,
        mu_d=mu_d,
        mu_dlow=min(mu_dlow, mu_d),
    )
    out = []
    for skip in (True, False):
        model = BlockModel.lattice(nx, ny, p, seed=seed, quiescent_skip=skip, vx=v[0], vy=v[1])
        model.advance(split)
        ds = model.run(600 - split, record_every=record_every).drop_attrs()
        arrays = [model.x, model.y, model.vx, model.vy, model.trigger_time, model.moving]
        out.append((model.step, model.n_broken, arrays, ds))
    (step_a, broken_a, arrays_a, ds_a), (step_b, broken_b, arrays_b, ds_b) = out
    assert step_a == step_b == 600 and broken_a == broken_b
    for a, b in zip(arrays_a, arrays_b, strict=True):
        assert np.array_equal(a, b, equal_nan=True)
    xr.testing.assert_identical(ds_a, ds_b)


# ------------------------------------------------------------ 5. the plane frame


@_settings(max_examples=100)
@given(
    origin=st.tuples(st.floats(-1e4, 1e4), st.floats(-1e4, 1e4)),
    angle=st.floats(-math.pi, math.pi),
    cos_slope=st.floats(0.05, 1.0),
    seed=st.integers(0, 2**32 - 1),
)
def test_plane_frame_round_trips(origin, angle, cos_slope, seed):
    frame = PlaneFrame(origin[0], origin[1], math.cos(angle), math.sin(angle), cos_slope)
    rng = np.random.default_rng(seed)
    X, Y = np.array(origin)[:, None] + rng.uniform(-1e3, 1e3, (2, 50))
    size = np.abs(origin).max() + 1e3
    x, y = frame.to_plane(X, Y)
    X2, Y2 = frame.to_map(x, y)
    np.testing.assert_allclose(X2, X, rtol=1e-12, atol=1e-12 * size)
    np.testing.assert_allclose(Y2, Y, rtol=1e-12, atol=1e-12 * size)
    x3, y3 = frame.to_plane(*frame.to_map(x, y))
    np.testing.assert_allclose(x3, x, rtol=1e-12, atol=1e-12 * size / cos_slope)
    np.testing.assert_allclose(y3, y, rtol=1e-12, atol=1e-12 * size)
    # the downslope direction is the plane's x axis; across-slope lengths are kept
    np.testing.assert_allclose(frame.in_plane(frame.dir_x, frame.dir_y), (1.0, 0.0), atol=1e-15)
    np.testing.assert_allclose(frame.in_plane(-frame.dir_y, frame.dir_x), (0.0, 1.0), atol=1e-15)
    np.testing.assert_allclose(
        np.hypot(X - origin[0], Y - origin[1]) ** 2,
        (x * cos_slope) ** 2 + y**2,
        rtol=1e-9,
        atol=1e-9 * size**2,
    )
