"""Patches of blocks on a grid: seeding, surface windows, merging and entrainment.

A :class:`Patch` is one block model standing on one window of the grid's cells, seen from
its own tangent plane. Plain functions build, grow, merge and feed patches; none of them
touches grid fields (the component does, through :mod:`landlab_mdslide.ledger`).

Invariant kept by the component: the windows of the active patches are disjoint. A window
holds all its patch's blocks at least one zone from its edge (the block model stops before a
moving block reaches the outermost ring), so blocks of two patches are always more than two
cells apart, beyond any pair cutoff: they cannot interact, and when a window must grow onto
another patch's window the two patches are merged into one model first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import coupling as cp
from .md import BlockModel, BlockParameters

#: Cells added around a patch's blocks when its window is made or grown.
WINDOW_MARGIN_CELLS = 2
#: New blocks (entrainment) are not placed closer than this fraction of the spacing to a
#: block already there.
MIN_SEED_GAP = 0.75


@dataclass
class BlockSoil:
    """Per-node inputs a new block inherits (plain node arrays).

    Soil depth (m), density (kg/m3), absorbed water (m) and slope (tangent).

    Examples
    --------
    >>> import numpy as np
    >>> soil = BlockSoil(np.ones(4), np.full(4, 1800.0), np.zeros(4), np.full(4, 0.5))
    >>> float(soil.depth_m.sum())
    4.0
    """

    depth_m: np.ndarray
    density: np.ndarray
    water_m: np.ndarray
    slope_tan: np.ndarray


@dataclass
class Patch:
    """One block model on a window ``(c0, c1, r0, r1)`` of grid cells (columns, rows).

    Per block: the node it started on (``origin``), the soil volume it carries and the
    horizontal area it stands for, its start position in the map. Made by
    :func:`new_patch` (see there for an example).
    """

    frame: cp.PlaneFrame
    model: BlockModel
    window: tuple
    origin: np.ndarray  # node each block started on
    volume_m3: np.ndarray  # soil volume each block carries
    area_m2: np.ndarray  # horizontal area each block stands for
    x0_map: np.ndarray
    y0_map: np.ndarray
    start_s: float
    md_dt_s: float
    had_motion: bool = False
    displacement_before: np.ndarray = field(default=None)
    slow_for_s: float = 0.0  # how long its fastest block has crept slower than rest speed
    looked_at_s: float | None = None  # model time of the last look at its speeds
    # nodes its blocks stood on at the looks, and how long and how far (its fastest block's
    # speed at the looks times the time between them) it has gone since a block last stood
    # on a node it had not covered
    visited_nodes: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))
    confined_for_s: float = 0.0
    confined_path_m: float = 0.0
    # blocks that left through an outlet: origin node and displacement (m) when they left
    gone_origin: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))
    gone_moved_m: np.ndarray = field(default_factory=lambda: np.empty(0))

    def at_rest(self, rest_speed_m_per_s, rest_time_s, confined_after_m=math.inf) -> bool:
        """Tell whether the patch has moved and is now still, or goes nowhere.

        Still: no block moving, or none faster than ``rest_speed_m_per_s`` for
        ``rest_time_s`` (blocks jammed in a pile jitter at the sticking speed for ever).
        Going nowhere: for ``rest_time_s`` and ``confined_after_m`` of its fastest block's
        path, no block has stood on a node the patch had not covered (see
        :func:`note_confinement`).
        """
        if not self.had_motion:
            return False
        confined = self.confined_for_s >= rest_time_s and self.confined_path_m >= confined_after_m
        return not self.model.moving.any() or self.slow_for_s >= rest_time_s or confined

    @property
    def time_s(self) -> float:
        """Model time of the patch's block model on the component's clock, s."""
        return self.start_s + self.model.step * self.md_dt_s

    def map_positions(self):
        """Return the map positions ``(X, Y)`` of the patch's blocks."""
        return self.frame.to_map(self.model.x, self.model.y)

    def nodes_under(self, terrain):
        """Node under each block (-1 off the grid): the very zone the block model reads.

        ``terrain`` is the grid's :class:`~landlab_mdslide.coupling.Terrain`, or anything
        with its ``shape`` (the grid itself).
        """
        ix, iy = self.model.surface.zone_of(self.model.x, self.model.y)
        c0, _, r0, _ = self.window
        col, row = ix + c0, iy + r0
        on = (col >= 0) & (col < terrain.shape[1]) & (row >= 0) & (row < terrain.shape[0])
        return np.where(on, row * terrain.shape[1] + col, -1)


def note_confinement(patch, terrain, fastest_m_per_s, elapsed_s):
    """Book a look at ``patch``: the nodes under its blocks, and its path since a new one.

    A block that stands on a node no block of the patch stood on at an earlier look (its
    origins count as covered) starts the count again; otherwise the patch has gone
    ``elapsed_s`` more, and its fastest block about ``fastest_m_per_s * elapsed_s`` farther,
    without getting anywhere.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.synthetic import demo_inputs
    >>> t, soil, rules = demo_inputs((6, 8))
    >>> slope = np.full(48, -0.577)  # dz/dx: facing +x
    >>> patch = new_patch(t, soil, rules, np.array([19]), 0.0, slope, np.zeros(48), np.zeros(48))
    >>> patch.had_motion = True
    >>> note_confinement(patch, t, 2.0, 5.0)  # still on its origin
    >>> patch.confined_for_s, patch.confined_path_m
    (5.0, 10.0)
    >>> patch.model.set_positions(patch.model.x + 10.0, patch.model.y)  # a cell downslope
    >>> note_confinement(patch, t, 2.0, 5.0)
    >>> patch.confined_for_s, patch.visited_nodes.tolist()
    (0.0, [19, 20])
    """
    under = patch.nodes_under(terrain)
    known = np.union1d(patch.visited_nodes, patch.origin)
    entered = np.setdiff1d(under[under >= 0], known)
    patch.visited_nodes = np.union1d(known, entered)
    if entered.size or not patch.had_motion:
        patch.confined_for_s = patch.confined_path_m = 0.0
    else:
        patch.confined_for_s += elapsed_s
        patch.confined_path_m += fastest_m_per_s * elapsed_s


def window_of(nodes, shape, margin=WINDOW_MARGIN_CELLS):
    """Return the window around ``nodes`` plus a margin.

    Columns and rows ``(c0, c1, r0, r1)`` (end exclusive), at most one ring beyond the grid.

    Examples
    --------
    >>> window_of([6], (4, 5), margin=1)
    (0, 3, 0, 3)
    """
    nodes = np.asarray(nodes)
    cols, rows = nodes % shape[1], nodes // shape[1]
    return (
        max(int(cols.min()) - margin, -1),
        min(int(cols.max()) + margin + 1, shape[1] + 1),
        max(int(rows.min()) - margin, -1),
        min(int(rows.max()) + margin + 1, shape[0] + 1),
    )


def union(a, b):
    """Return the smallest window holding windows ``a`` and ``b``.

    Examples
    --------
    >>> union((0, 3, 0, 3), (5, 7, 1, 2))
    (0, 7, 0, 3)
    """
    return (min(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), max(a[3], b[3]))


def overlap(a, b) -> bool:
    """Whether two windows share a cell.

    Examples
    --------
    >>> overlap((0, 3, 0, 3), (3, 5, 0, 3)), overlap((0, 3, 0, 3), (2, 5, 2, 4))
    (False, True)
    """
    return a[0] < b[1] and b[0] < a[1] and a[2] < b[3] and b[2] < a[3]


def interior(window, nodes, shape):
    """Which ``nodes`` lie inside ``window`` at least one cell from its edge.

    Examples
    --------
    >>> interior((0, 4, 0, 4), [0, 6, 7], (5, 5)).tolist()  # corner, inside, inside
    [False, True, True]
    """
    cols, rows = np.asarray(nodes) % shape[1], np.asarray(nodes) // shape[1]
    return (
        (cols > window[0]) & (cols < window[1] - 1) & (rows > window[2]) & (rows < window[3] - 1)
    )


@dataclass(frozen=True)
class BlockRules:
    """How a node's soil becomes blocks (from the component's options).

    Blocks per cell side, Young's modulus and tensile strength (Pa), drag (1/s), sticking
    speed (m/s), wetting depth (m), Voellmy's turbulence coefficient ``xi`` (m/s2; ``inf``
    for Coulomb: no drag, :func:`~landlab_mdslide.coupling.voellmy_turbulence`), the MD
    step (s) and the contact damping ratio.

    Examples
    --------
    >>> BlockRules(1, 5e6, 2000.0, 0.1, 0.01, 0.05, 500.0, 0.01).per_side
    1
    """

    per_side: int
    youngs_modulus_pa: float
    tensile_strength_pa: float
    damping_per_s: float
    v_threshold_m_per_s: float
    wetting_depth_m: float
    voellmy_xi_m_per_s2: float  # Voellmy's xi; inf for Coulomb (no turbulent drag)
    md_dt_s: float
    contact_damping: float = 0.0


def block_properties(terrain, soil, rules, under):
    """Masses and per-block model inputs of blocks standing on nodes ``under``.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.synthetic import demo_inputs
    >>> props = block_properties(*demo_inputs((3, 3)), np.array([4]))
    >>> float(props["volume"][0]), float(props["mass"][0])  # one 10 m cell of 1 m soil
    (100.0, 180000.0)
    """
    cell = terrain.dx * terrain.dy
    area = np.full(under.size, cell / rules.per_side**2)
    depth = soil.depth_m[under]
    volume = depth * area
    mass = soil.density[under] * volume
    cos_node = 1.0 / np.sqrt(1.0 + soil.slope_tan[under] ** 2)
    thickness = depth * cos_node  # normal to the slope: scales the bonds
    return {
        "mass": mass,
        "volume": volume,
        "area": area,
        "water": cp.WATER_DENSITY * soil.water_m[under] * area,
        "water_ref": cp.WATER_DENSITY * rules.wetting_depth_m * area,
        "plane_area": area / cos_node,
        "drag": rules.damping_per_s * mass,
        "stiffness_scale": thickness,
        "turbulence": cp.voellmy_turbulence(rules.voellmy_xi_m_per_s2, depth),
        "dynamic_friction": (terrain.mu_d[under], terrain.mu_dlow[under]),
    }


def new_patch(terrain, soil, rules, nodes, start_s, dzdx, dzdy, displacement):
    """Make a patch of blocks over the cells of ``nodes``.

    Its tangent plane comes from their mean gradient; it stands on a window of the grid
    around them.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.synthetic import demo_inputs
    >>> t, soil, rules = demo_inputs((6, 8))
    >>> slope = np.full(48, -0.577)  # dz/dx: facing +x
    >>> patch = new_patch(t, soil, rules, np.array([18, 19, 26, 27]), 0.0, slope,
    ...                   np.zeros(48), np.zeros(48))
    >>> patch.model.n_blocks, patch.window, round(patch.frame.slope_deg, 1)
    (4, (0, 6, 0, 6), 30.0)
    >>> bool((patch.nodes_under(t) == patch.origin).all())  # each block on its own node
    True
    """
    shape = terrain.shape
    x_of_node = (
        terrain.xy_of_lower_left[0] + (np.arange(shape[0] * shape[1]) % shape[1]) * terrain.dx
    )
    y_of_node = (
        terrain.xy_of_lower_left[1] + (np.arange(shape[0] * shape[1]) // shape[1]) * terrain.dy
    )
    frame = cp.PlaneFrame.of_patch(x_of_node, y_of_node, dzdx, dzdy, nodes)
    spacing = min(terrain.dx, terrain.dy) / rules.per_side
    x, y, under = cp.seed_cells(
        shape, terrain.dx, terrain.dy, terrain.xy_of_lower_left, frame, nodes, rules.per_side
    )
    props = block_properties(terrain, soil, rules, under)
    window = window_of(nodes, shape)
    surface = terrain.surface(frame, window)
    params = BlockParameters(
        dt=rules.md_dt_s,
        spacing=spacing,
        stiffness=rules.youngs_modulus_pa * spacing,
        exponent=1.0,
        cutoff=math.sqrt(2.0) * spacing,
        viscosity=0.0,  # the drag is per block (damping x mass)
        v_threshold=rules.v_threshold_m_per_s,
    )
    model = BlockModel(
        x,
        y,
        props["mass"],
        params,
        water=props["water"],
        surface=surface,
        water_ref=props["water_ref"],
        area=props["plane_area"],
        drag=props["drag"],
        break_force=rules.tensile_strength_pa * spacing,
        contact_attraction=False,
        stiffness_scale=props["stiffness_scale"],
        turbulence=props["turbulence"],
        dynamic_friction=props["dynamic_friction"],
        bond_range=bond_range(spacing, frame),
        contact_damping=rules.contact_damping,
    )
    X0, Y0 = frame.to_map(x, y)
    return Patch(
        frame,
        model,
        window,
        under,
        props["volume"],
        props["area"],
        X0,
        Y0,
        start_s,
        rules.md_dt_s,
        displacement_before=displacement[under].copy(),
    )


def bond_range(spacing, frame):
    """Return the bond range of blocks seeded ``spacing`` apart, seen in ``frame``.

    Neighbours of a cell lattice seen from a plane tilted by ``alpha`` lie up to
    ``sqrt(2) R / cos(alpha)`` apart: bond them all.

    Examples
    --------
    >>> round(bond_range(10.0, cp.PlaneFrame(0.0, 0.0, 1.0, 0.0, cos_slope=0.5)), 3)
    28.284
    """
    return math.sqrt(2.0) * spacing / frame.cos_slope


def add_nodes(patch, terrain, soil, rules, nodes, displacement):
    """Seed blocks on ``nodes`` (static, bonded among themselves) into an existing patch.

    Sub-cell positions within :data:`MIN_SEED_GAP` spacings of a block already there are left
    out. Returns the nodes that received blocks.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.synthetic import demo_inputs
    >>> t, soil, rules = demo_inputs((6, 8))
    >>> slope = np.full(48, -0.577)
    >>> patch = new_patch(t, soil, rules, np.array([18, 26]), 0.0, slope, np.zeros(48),
    ...                   np.zeros(48))
    >>> add_nodes(patch, t, soil, rules, np.array([19, 27]), np.zeros(48)).tolist()
    [19, 27]
    >>> patch.model.n_blocks, patch.origin.tolist()
    (4, [18, 26, 19, 27])
    """
    shape = terrain.shape
    x, y, under = cp.seed_cells(
        shape, terrain.dx, terrain.dy, terrain.xy_of_lower_left, patch.frame, nodes, rules.per_side
    )
    model = patch.model
    spacing = model.params.spacing
    if model.n_blocks:
        from scipy.spatial import cKDTree

        dist, _ = cKDTree(np.column_stack([model.x, model.y])).query(np.column_stack([x, y]))
        keep = dist >= MIN_SEED_GAP * spacing
        x, y, under = x[keep], y[keep], under[keep]
    if x.size == 0:
        return np.empty(0, np.int64)
    # a node hands all its soil to the blocks it received, however many
    count = np.bincount(under, minlength=terrain.shape[0] * terrain.shape[1])
    props = block_properties(terrain, soil, rules, under)
    share = rules.per_side**2 / count[under]
    for name in ("mass", "volume", "area", "water", "water_ref", "plane_area", "drag"):
        props[name] = props[name] * share
    model.add_blocks(
        x,
        y,
        props["mass"],
        water=props["water"],
        water_ref=props["water_ref"],
        area=props["plane_area"],
        drag=props["drag"],
        stiffness_scale=props["stiffness_scale"],
        turbulence=props["turbulence"],
        dynamic_friction=props["dynamic_friction"],
        bond_range=bond_range(spacing, patch.frame),
    )
    X0, Y0 = patch.frame.to_map(x, y)
    patch.origin = np.concatenate([patch.origin, under])
    patch.volume_m3 = np.concatenate([patch.volume_m3, props["volume"]])
    patch.area_m2 = np.concatenate([patch.area_m2, props["area"]])
    patch.x0_map = np.concatenate([patch.x0_map, X0])
    patch.y0_map = np.concatenate([patch.y0_map, Y0])
    patch.displacement_before = np.concatenate([patch.displacement_before, displacement[under]])
    return np.unique(under)


def drop(patch, remove):
    """Take blocks ``remove`` out of a patch (model and bookkeeping).

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.synthetic import demo_inputs
    >>> t, soil, rules = demo_inputs((6, 8))
    >>> patch = new_patch(t, soil, rules, np.array([18, 19]), 0.0, np.full(48, -0.577),
    ...                   np.zeros(48), np.zeros(48))
    >>> drop(patch, np.array([True, False]))
    >>> patch.model.n_blocks, patch.origin.tolist()
    (1, [19])
    """
    patch.model.remove_blocks(remove)
    keep = ~np.asarray(remove, dtype=bool)
    for name in ("origin", "volume_m3", "area_m2", "x0_map", "y0_map", "displacement_before"):
        setattr(patch, name, getattr(patch, name)[keep])


def grow(patch, terrain, window):
    """Stand the patch on the larger ``window`` (same ground, more of it).

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.synthetic import demo_inputs
    >>> t, soil, rules = demo_inputs((6, 8))
    >>> patch = new_patch(t, soil, rules, np.array([18]), 0.0, np.full(48, -0.577),
    ...                   np.zeros(48), np.zeros(48))
    >>> grow(patch, t, (-1, 9, -1, 7))
    >>> patch.model.surface.layers.shape  # the whole grid and a ring of walls
    (9, 10, 8)
    """
    patch.window = window
    patch.model.replace_surface(terrain.surface(patch.frame, window))


def soak(patch, water_m):
    """Give the blocks of ``patch`` that never moved the water of their node now.

    ``water_m`` is per node, m: a water table that rose or fell under a static patch weighs
    on it.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.synthetic import demo_inputs
    >>> t, soil, rules = demo_inputs((6, 8))
    >>> patch = new_patch(t, soil, rules, np.array([18, 19]), 0.0, np.full(48, -0.577),
    ...                   np.zeros(48), np.zeros(48))
    >>> soak(patch, np.full(48, 0.1))
    >>> patch.model.water.tolist()  # 0.1 m of water on 100 m2, kg
    [10000.0, 10000.0]
    """
    model = patch.model
    still = ~model.moving & ~np.isfinite(model.trigger_time)
    model.set_water_rate(0.0)
    water = cp.WATER_DENSITY * np.asarray(water_m)[patch.origin[still]] * patch.area_m2[still]
    model.set_water(water, which=still)


def merge(host, guest, terrain):
    """Move the blocks of ``guest`` into ``host``'s model (``host``'s plane and clock).

    Positions and velocities go through the map; intact bonds keep their strain (rest
    length scaled with the distance); each block keeps its water, trigger time and
    bookkeeping. The guest's clock may be up to one round ahead of the host's: its blocks
    join where they are.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_mdslide.synthetic import demo_inputs
    >>> t, soil, rules = demo_inputs((6, 12))
    >>> a = new_patch(t, soil, rules, np.array([26]), 0.0, np.full(72, -0.577),
    ...               np.zeros(72), np.zeros(72))
    >>> b = new_patch(t, soil, rules, np.array([33]), 0.0, np.full(72, -0.5),
    ...               np.zeros(72), np.zeros(72))
    >>> merge(a, b, t)
    >>> a.model.n_blocks, a.origin.tolist(), a.window
    (2, [26, 33], (0, 12, 0, 5))
    """
    g = guest.model
    X, Y = guest.map_positions()
    x, y = host.frame.to_plane(X, Y)
    vX, vY = guest.frame.to_map(g.vx, g.vy)
    vX, vY = vX - guest.frame.origin_x, vY - guest.frame.origin_y
    vx, vy = host.frame.to_plane(vX + host.frame.origin_x, vY + host.frame.origin_y)
    bi, bj, rest, alive = g.bonds()
    keep = alive.astype(bool)
    bi, bj, rest = bi[keep], bj[keep], rest[keep]
    r_old = np.hypot(g.x[bi] - g.x[bj], g.y[bi] - g.y[bj])
    r_new = np.hypot(x[bi] - x[bj], y[bi] - y[bj])
    rest = rest * r_new / r_old
    trig = np.maximum(guest.start_s + g.trigger_time - host.start_s, 0.0)
    host.model.add_blocks(
        x,
        y,
        vx=vx,
        vy=vy,
        moving=g.moving,
        trigger_time=trig,
        water=g.water,
        water_rate=0.0,
        bonds=(bi, bj, rest),
        **g.block_properties(),
    )
    for name in ("origin", "volume_m3", "area_m2", "x0_map", "y0_map", "displacement_before"):
        setattr(host, name, np.concatenate([getattr(host, name), getattr(guest, name)]))
    host.gone_origin = np.concatenate([host.gone_origin, guest.gone_origin])
    host.gone_moved_m = np.concatenate([host.gone_moved_m, guest.gone_moved_m])
    host.had_motion |= guest.had_motion
    host.slow_for_s = host.confined_for_s = host.confined_path_m = 0.0
    host.visited_nodes = np.union1d(host.visited_nodes, guest.visited_nodes)
    grow(host, terrain, union(host.window, guest.window))
