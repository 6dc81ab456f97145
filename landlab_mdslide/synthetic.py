"""Built-in synthetic landscapes for examples, tests and the command line."""

from __future__ import annotations

import math

import numpy as np
from landlab import RasterModelGrid

from . import coupling as cp
from . import patches as pt


def hillslope_hollow(
    shape=(40, 24),
    spacing=10.0,
    steep_deg=32.0,
    gentle_deg=12.0,
    hollow_depth_m=4.0,
    soil_nose_m=0.5,
    soil_axis_m=2.0,
):
    """Build a hillslope with a convergent hollow, steep above and gentle below.

    Rows run upslope (north), columns across; the slope faces south (``-y``). The upper
    ``60 %`` of the profile is ``steep_deg``, the lower part ``gentle_deg``, joined smoothly;
    a parabolic hollow ``hollow_depth_m`` deep at its axis (the middle column) makes the
    contours converge, and the soil thickens from ``soil_nose_m`` on the flanks to
    ``soil_axis_m`` in the axis, as colluvium does in hollows. The lower edge is open
    (fixed value), the others closed.

    Not to be confused with :func:`hollowed_hillslope`, the ``mdslide run`` landscape: three
    hollows between noses, its soil grown by Landlab. This one is a single hollow with a
    prescribed soil, quick to build, for examples and tests.

    Returns
    -------
    RasterModelGrid
        With ``topographic__elevation`` and ``soil__depth`` at nodes (m).

    Examples
    --------
    >>> grid = hillslope_hollow()
    >>> grid.shape
    (40, 24)
    >>> z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    >>> bool((z[-1] > z[0]).all())  # upslope is higher
    True
    """
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    y = grid.y_of_node
    x = grid.x_of_node
    length = y.max()
    z = _steep_above_a_break(y, length, 0.4, steep_deg, gentle_deg)
    half = 0.5 * (x.max() - x.min())
    across = (x - x.min() - half) / half  # -1 .. 1
    z += hollow_depth_m * (across**2 - 1.0) * np.clip(y / length, 0.0, 1.0)
    soil = soil_nose_m + (soil_axis_m - soil_nose_m) * (1.0 - across**2)
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("soil__depth", soil, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)
    return grid


def hollowed_hillslope(
    shape=(50, 48),
    spacing=10.0,
    *,
    steep_deg=27.0,
    gentle_deg=12.0,
    n_hollows=3,
    hollow_relief_m=15.0,
    soil_years=20000.0,
    production_m_per_yr=7.7e-5,
    production_depth_m=0.5,
    transport_velocity_m_per_yr=0.01,
    transport_depth_m=0.5,
):
    """Build a hillslope of hollows and noses whose soil Landlab grew from bare bedrock.

    The profile is the one of :func:`hillslope_hollow` (``gentle_deg`` below, ``steep_deg``
    above a smooth break at 35 % of the length); across it ``n_hollows`` hollows alternate
    with noses, ``hollow_relief_m`` deep at most (each hollow a little shallower or deeper
    than the next, as the cosine of its position across) and deepening upslope. The soil
    is then grown for ``soil_years`` from bare bedrock by Landlab's
    :class:`~landlab.components.ExponentialWeatherer` (soil production ``P0 exp(-h / h*)``,
    ``P0 = production_m_per_yr``, ``h* = production_depth_m``; Heimsath et al. 1997,
    Nature 388, 358-361: 77 m/Myr and 0.5 m on the Tennessee Valley hillslopes) and
    :class:`~landlab.components.DepthDependentDiffuser` (soil flux
    ``V h0 (1 - exp(-h / h0)) S``, ``V h0`` = 0.005 m2/yr with the defaults; hillslope
    diffusivities are 0.001 to 0.01 m2/yr, Roering et al. 1999, Water Resour. Res. 35,
    853-870), in 40 steps. It comes out thin on the noses, thicker on the planar slopes and
    thickest in the hollows and at the foot, where the diffuser carries it. The lower edge
    is open (fixed value), the others closed. It is the landscape of ``mdslide run`` (not to
    be confused with :func:`hillslope_hollow`, one hollow with a prescribed soil).

    Returns
    -------
    RasterModelGrid
        With ``topographic__elevation``, ``bedrock__elevation`` and ``soil__depth`` at
        nodes (m); the grid keeps the weatherer's and the diffuser's fields.

    Examples
    --------
    >>> import numpy as np
    >>> grid = hollowed_hillslope(shape=(30, 24))
    >>> h = grid.at_node["soil__depth"].reshape(grid.shape)
    >>> z, rock = (grid.at_node[name] for name in ("topographic__elevation",
    ...                                            "bedrock__elevation"))
    >>> bool(np.allclose(z, rock + h.ravel()))
    True
    >>> bool(h[20, 4].round(2) > h[20, 8].round(2))  # hollow axis deeper than the nose
    True
    """
    from landlab.components import DepthDependentDiffuser, ExponentialWeatherer

    grid = RasterModelGrid(shape, xy_spacing=spacing)
    x, y = grid.x_of_node, grid.y_of_node
    length, width = y.max(), x.max()
    z = _steep_above_a_break(y, length, 0.35, steep_deg, gentle_deg)
    relief = hollow_relief_m * (0.75 + 0.25 * np.cos(2 * np.pi * x / width + 0.5))
    upslope = np.clip((y - 0.2 * length) / (0.8 * length), 0.0, 1.0) ** 0.7
    z = z + relief * 0.5 * (1.0 + np.cos(2 * np.pi * n_hollows * x / width)) * upslope
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("bedrock__elevation", z.copy(), at="node")
    grid.add_zeros("soil__depth", at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)
    weatherer = ExponentialWeatherer(
        grid,
        soil_production_maximum_rate=production_m_per_yr,
        soil_production_decay_depth=production_depth_m,
    )
    diffuser = DepthDependentDiffuser(
        grid,
        soil_transport_velocity=transport_velocity_m_per_yr,
        soil_transport_decay_depth=transport_depth_m,
    )
    n_steps = 40
    for _ in range(n_steps):
        weatherer.run_one_step()
        diffuser.run_one_step(soil_years / n_steps)
    return grid


def _steep_above_a_break(y, length, break_fraction, steep_deg, gentle_deg):
    """Return the elevation at ``y`` of a profile with a smooth break of slope.

    The profile is ``gentle_deg`` below and ``steep_deg`` above a smooth break at
    ``break_fraction`` of ``length`` (a logistic gradient, integrated).
    """
    y_break, width = break_fraction * length, 0.1 * length
    steep, gentle = np.tan(np.radians(steep_deg)), np.tan(np.radians(gentle_deg))
    s = np.linspace(0.0, length, 2001)
    grad = gentle + (steep - gentle) / (1.0 + np.exp(-(s - y_break) / (0.25 * width)))
    profile = np.concatenate([[0.0], np.cumsum(0.5 * (grad[1:] + grad[:-1]) * np.diff(s))])
    return np.interp(y, s, profile)


def hollow_and_flanks(
    shape=(26, 21), spacing=10.0, slope_deg=30.0, channel_length_m=100.0, soil_depth_m=1.0
):
    """Planar flanks and a convergent hollow of one slope, draining to a channel.

    The elevation is ``tan(slope) d`` with ``d`` the distance to a channel, the segment of
    the middle column from the lower edge up ``channel_length_m``: beside the channel the
    flanks are planes that drain straight to it (parallel flow), above its head the contours
    are circles and the flow converges on the head (a hollow). Both have the same slope, so
    only where the water goes tells them apart. The channel nodes are open (fixed value),
    the grid's edges closed; the soil is uniform.

    Returns
    -------
    RasterModelGrid
        With ``topographic__elevation`` and ``soil__depth`` at nodes (m).

    Examples
    --------
    >>> import numpy as np
    >>> grid = hollow_and_flanks()
    >>> slope = np.hypot(*np.gradient(grid.at_node["topographic__elevation"]
    ...                               .reshape(grid.shape), 10.0))
    >>> round(float(np.median(slope)), 3)  # tan(30 degrees)
    0.577
    >>> int((grid.status_at_node == grid.BC_NODE_IS_FIXED_VALUE).sum())  # the channel
    11
    """
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    x, y = grid.x_of_node, grid.y_of_node
    x_mid = x[(shape[1] // 2)]
    beside = y <= channel_length_m
    distance = np.where(beside, np.abs(x - x_mid), np.hypot(x - x_mid, y - channel_length_m))
    grid.add_field("topographic__elevation", np.tan(np.radians(slope_deg)) * distance, at="node")
    grid.add_full("soil__depth", float(soil_depth_m), at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    channel = (np.abs(x - x_mid) < 1e-9 * spacing) & beside
    grid.status_at_node[channel] = grid.BC_NODE_IS_FIXED_VALUE
    return grid


def ridge_and_valley(
    shape=(1000, 1000),
    spacing=10.0,
    *,
    regional_slope=0.02,
    valley_grade=0.1,
    side_valley_spacing_m=1200.0,
    side_valley_relief_m=180.0,
    relief_modulation=0.5,
    relief_wavelength_m=2500.0,
    meander_m=150.0,
    meander_wavelength_m=3000.0,
    hollow_spacing_m=240.0,
    hollow_relief_m=12.0,
    soil_max_m=1.5,
    soil_min_m=0.5,
    thin_from_deg=20.0,
    thin_to_deg=50.0,
):
    """Build a catchment of ridges, side valleys, hollows and a main channel, analytically.

    Rows run upslope (north, ``+y``), columns across (``x``). The elevation is the sum of
    four smooth, deterministic terms (no random numbers; :func:`ridge_and_valley_elevation`):
    a regional tilt, a main valley along ``y``, winding side valleys across it of varying
    depth, and hollows and noses down their flanks; the channels drain to the lower edge,
    the outlet. The soil thins with slope (:func:`~.terrain.thinned_soil_depth`, Saulnier
    et al. 1997): ``soil_max_m`` up to ``thin_from_deg``, falling linearly in ``tan`` of the
    slope to ``soil_min_m`` at ``thin_to_deg``; the slope is the one the component sees (the
    gradient over the open nodes). The lower edge is open (fixed value), the others closed.

    Parameters
    ----------
    shape : tuple of int
        ``(n_rows, n_cols)``, each at least 3.
    spacing : float
        Node spacing, m.
    regional_slope, valley_grade : float
        Tangents of the regional tilt and of the main valley's steepest flanks.
    side_valley_spacing_m, side_valley_relief_m : float
        Distance between side-valley axes and their mean depth below the ridges, m.
    relief_modulation, relief_wavelength_m : float
        Relative amplitude (0 to 1) and wavelength (along ``x``, m) of the side valleys'
        varying depth.
    meander_m, meander_wavelength_m : float
        Amplitude and wavelength (along ``x``) of the side valleys' winding, m.
    hollow_spacing_m, hollow_relief_m : float
        Distance between hollow axes and their depth below the noses, m.
    soil_max_m, soil_min_m, thin_from_deg, thin_to_deg : float
        The soil thinning rule (see above).

    Returns
    -------
    RasterModelGrid
        With ``topographic__elevation`` and ``soil__depth`` at nodes (m).

    Examples
    --------
    >>> grid = ridge_and_valley(shape=(60, 50), spacing=20.0)
    >>> z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    >>> bool(z[-1].mean() > z[0].mean())  # upslope is higher
    True
    >>> h = grid.at_node["soil__depth"]
    >>> bool((h >= 0.5).all() and (h <= 1.5).all())
    True
    >>> int(grid.status_at_node[grid.nodes_at_bottom_edge][1])  # open outlet edge
    1
    """
    terms = {name: value for name, value in locals().items() if name in _ELEVATION_TERMS}
    rows, cols, spacing = _check_ridge_and_valley(shape, spacing, terms)
    grid = RasterModelGrid((rows, cols), xy_spacing=spacing)
    z = ridge_and_valley_elevation(rows, cols, spacing, **terms)
    grid.add_field("topographic__elevation", z.ravel(), at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)
    soil = _thinned_on_open_slope(grid, soil_max_m, soil_min_m, thin_from_deg, thin_to_deg)
    grid.add_field("soil__depth", soil, at="node")
    return grid


def _thinned_on_open_slope(grid, *rule):
    """Return the soil depth of the thinning ``rule`` on the slope the component sees.

    The gradient over the open nodes (:func:`~.terrain.thinned_soil_depth`'s rule).
    """
    from .terrain import surface_gradient, thinned_soil_depth, valid_nodes

    z, spacing = grid.at_node["topographic__elevation"], grid.dx
    valid = valid_nodes(grid)
    slope_open = np.hypot(*surface_gradient(grid.shape, spacing, spacing, z, valid))
    slope_all = np.hypot(*surface_gradient(grid.shape, spacing, spacing, z))
    slope = np.where(valid, slope_open, slope_all)
    return np.asarray(thinned_soil_depth(slope, *rule), dtype=float)


#: The keywords of :func:`ridge_and_valley` that shape its elevation.
_ELEVATION_TERMS = (
    "regional_slope",
    "valley_grade",
    "side_valley_spacing_m",
    "side_valley_relief_m",
    "relief_modulation",
    "relief_wavelength_m",
    "meander_m",
    "meander_wavelength_m",
    "hollow_spacing_m",
    "hollow_relief_m",
)


def _check_ridge_and_valley(shape, spacing, terms):
    """Refuse a shape, spacing or terms :func:`ridge_and_valley` cannot use.

    Returns the rows, columns and spacing.
    """
    rows, cols = (int(n) for n in shape)
    if rows < 3 or cols < 3:
        raise ValueError(f"shape must be at least (3, 3), got {shape!r}")
    spacing = float(spacing)
    if not (np.isfinite(spacing) and spacing > 0):
        raise ValueError(f"spacing must be a finite number > 0, got {spacing!r}")
    modulation = terms["relief_modulation"]
    if not 0 <= modulation <= 1:
        raise ValueError(f"relief_modulation must lie in [0, 1], got {modulation!r}")
    lengths = ("side_valley_spacing_m", "hollow_spacing_m", "meander_wavelength_m")
    for name in (*lengths, "relief_wavelength_m"):
        if not terms[name] > 0:
            raise ValueError(f"{name} must be > 0, got {terms[name]!r}")
    return rows, cols, spacing


def ridge_and_valley_elevation(
    rows,
    cols,
    spacing,
    *,
    regional_slope,
    valley_grade,
    side_valley_spacing_m,
    side_valley_relief_m,
    relief_modulation,
    relief_wavelength_m,
    meander_m,
    meander_wavelength_m,
    hollow_spacing_m,
    hollow_relief_m,
):
    """Return the elevation (m, ``(rows, cols)``) of :func:`ridge_and_valley`'s catchment.

    The sum of four smooth, deterministic terms (no random numbers), all in metres:

    * a regional tilt ``regional_slope * y`` towards the lower edge, the catchment's outlet;
    * a main valley along ``y`` in the middle of the grid, ``valley_grade * W / (2 pi) *
      (1 - cos(2 pi (x - x_c) / W))`` (``W`` the grid's width): its flanks are steepest
      (``valley_grade``) a quarter of the width from its axis and flatten onto ridges at
      the side edges;
    * side valleys across it, ``A |sin(pi y' / L)|^1.5`` with ``L =
      side_valley_spacing_m`` and ``y' = y + meander_m sin(2 pi x / meander_wavelength_m)``
      (valleys that wind): flat-floored valleys (the exponent 1.5 makes the floors gentle),
      rounded ridges between them and the steepest ground on the flanks, up to about
      ``0.93 pi A / L``. Their depth below the ridges, ``A = side_valley_relief_m (1 +
      relief_modulation sin(2 pi (x + y / phi) / relief_wavelength_m))`` (``phi`` the
      golden ratio, so that no two side valleys are alike), varies across the catchment (90
      to 270 m with the defaults: flanks of 12 to 33 degrees before the other terms add to
      them), so that the steepest ground covers a small part of it. The side-valley
      relief fades out towards the main valley's axis (over ``L / 2``), where the side
      valleys' floors join its floor;
    * hollows and noses down the flanks of the side valleys, ``hollow_relief_m *
      |sin(pi x / hollow_spacing_m)|^1.5`` scaled by ``|sin(pi y' / L)|`` (none on the
      valley floors).

    The side valleys' floors rise away from the main valley, whose floor falls to the lower
    edge, so the channels drain to the outlet. With the defaults on 10 m cells and 1000 x 1000
    nodes, slopes run from about 1 degree on the valley floors to 37 degrees on the steepest
    flanks (median 18, 90th percentile 30, 99th 35 degrees).
    """
    x = np.arange(cols) * spacing  # separable terms on 1-D axes, broadcast to 2-D
    y = (np.arange(rows) * spacing)[:, None]
    width = x[-1]
    across = x - 0.5 * width
    main = valley_grade * width / (2 * np.pi) * (1.0 - np.cos(2 * np.pi * across / width))
    fade = 1.0 - np.exp(-((across / (0.5 * side_valley_spacing_m)) ** 2))
    y_wound = y + meander_m * np.sin(2 * np.pi * x / meander_wavelength_m)
    side = np.abs(np.sin(np.pi * y_wound / side_valley_spacing_m))
    golden = 0.5 * (1.0 + np.sqrt(5.0))  # no two side valleys alike
    relief = side_valley_relief_m * (
        1.0 + relief_modulation * np.sin(2 * np.pi * (x + y / golden) / relief_wavelength_m)
    )
    hollows = np.abs(np.sin(np.pi * x / hollow_spacing_m)) ** 1.5
    return (
        regional_slope * y + main + fade * (relief * side**1.5 + hollow_relief_m * hollows * side)
    )


# ------------------------------------------------ patch fixtures (examples, tests)


def uniform_terrain(shape, dx, slope_deg=30.0, mu_s=0.6, cohesion_pa=0.0):
    """Build a :class:`~.coupling.Terrain` of one slope facing ``+x``, every node ground.

    Examples
    --------
    >>> uniform_terrain((2, 3), 10.0).kind.tolist()
    [0, 0, 0, 0, 0, 0]
    """
    n = shape[0] * shape[1]
    a = np.radians(slope_deg)
    full = lambda v: np.full(n, float(v))  # noqa: E731
    return cp.Terrain(
        tuple(shape),
        dx,
        dx,
        (0.0, 0.0),
        full(mu_s),
        full(mu_s),
        full(mu_s),
        full(mu_s),
        full(cohesion_pa),
        full(cp.G * np.sin(a)),
        full(1.0),
        full(0.0),
        full(cp.G * np.cos(a)),
        np.zeros(n, np.int64),
    )


def demo_inputs(shape, slope_deg=30.0, depth_m=1.0):
    """Build the terrain, soil and rules of a uniform slope facing ``+x``.

    10 m cells and 1 block per cell, for examples and tests.

    Examples
    --------
    >>> terrain, soil, rules = demo_inputs((3, 4))
    >>> terrain.shape, float(soil.depth_m[0]), rules.per_side
    ((3, 4), 1.0, 1)
    """
    n = shape[0] * shape[1]
    tan = math.tan(math.radians(slope_deg))
    terrain = uniform_terrain(shape, 10.0, slope_deg=slope_deg)
    soil = pt.BlockSoil(
        np.full(n, float(depth_m)), np.full(n, 1800.0), np.zeros(n), np.full(n, tan)
    )
    return terrain, soil, pt.BlockRules(1, 5e6, 2000.0, 0.1, 0.01, 0.05, math.inf, 0.01)
