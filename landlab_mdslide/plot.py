"""Matplotlib views of block-model runs. Each ``plot_*`` takes ``ax=None`` and returns it."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .analysis import mean_moving_speed

STATIC_COLOR, MOVING_COLOR = "tab:red", "tab:green"


def _axes(ax):
    return plt.subplots()[1] if ax is None else ax


def _label(da):
    return f"{da.attrs.get('long_name', da.name)} [{da.attrs.get('units', '')}]"


def plot_blocks(ds, time_index=-1, ax=None, size=6.0):
    """Blocks in the tangent plane at one record: static red, moving green (as the paper).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> ds = BlockModel.lattice(6, 3, Parameters()).run(10, record_every=10)
    >>> plot_blocks(ds).get_xlabel()
    'downslope position [L]'
    """
    ax = _axes(ax)
    snap = ds.isel(time=time_index)
    moving = snap.moving.values.astype(bool)
    for mask, color, label in (
        (~moving, STATIC_COLOR, "static"),
        (moving, MOVING_COLOR, "moving"),
    ):
        ax.scatter(snap.x.values[mask], snap.y.values[mask], s=size, c=color, label=label)
    ax.set_aspect("equal")
    ax.set_xlabel(_label(ds.x))
    ax.set_ylabel(_label(ds.y))
    ax.set_title(f"t = {float(snap.time):g} {ds.time.attrs.get('units', '')}")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_mean_velocity(ds, ax=None, **kwargs):
    """Mean speed of the moving blocks against time (paper fig. "mean velocity").

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> ds = BlockModel.lattice(6, 3, Parameters()).run(10)
    >>> plot_mean_velocity(ds).get_ylabel()
    'mean speed of the moving blocks [L T-1]'
    """
    ax = _axes(ax)
    speed = mean_moving_speed(ds)
    ax.plot(ds.time.values, speed.values, **kwargs)
    ax.set_xlabel(_label(ds.time))
    ax.set_ylabel(_label(speed))
    return ax


def plot_trigger_times(ds, ax=None):
    """Map of the blocks' first-motion times at their initial positions (grey: never).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import BlockModel, Parameters
    >>> ds = BlockModel.lattice(6, 3, Parameters()).run(10, record_every=10)
    >>> plot_trigger_times(ds).get_ylabel()
    'initial cross-slope position [L]'
    """
    ax = _axes(ax)
    t = ds.trigger_time.values
    never = ~np.isfinite(t)
    ax.scatter(ds.x0.values[never], ds.y0.values[never], s=6, c="lightgrey", label="never")
    sc = ax.scatter(ds.x0.values[~never], ds.y0.values[~never], s=6, c=t[~never], cmap="viridis")
    plt.colorbar(sc, ax=ax, label=_label(ds.trigger_time).replace(" (NaN: never moved)", ""))
    ax.set_aspect("equal")
    ax.set_xlabel(_label(ds.x0))
    ax.set_ylabel(_label(ds.y0))
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_distribution(fit, ax=None, label=None):
    """Plot a histogram and its fitted law on log-log axes.

    The fit comes from :func:`~landlab_mdslide.analysis.fit_distribution`; the axes are
    semi-log x for ``lognormal``, whose ``x`` is already a logarithm.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from landlab_mdslide.analysis import fit_distribution
    >>> fit = fit_distribution(np.random.default_rng(0).pareto(1.5, 2000) + 1, "power_law")
    >>> plot_distribution(fit).get_xscale()
    'log'
    """
    ax = _axes(ax)
    ax.plot(fit.x, fit.y, "o", ms=3, label=label or "histogram")
    xs = (
        np.linspace(fit.x.min(), fit.x.max(), 200)
        if fit.kind == "lognormal"
        else np.geomspace(fit.x.min(), fit.x.max(), 200)
    )
    coeffs = ", ".join(f"{k} = {v:.4g}" for k, v in fit.coefficients.items())
    ax.plot(xs, fit.curve(xs), "-", label=f"{fit.kind}: {coeffs}\nR² = {fit.goodness['r2']:.3f}")
    if fit.kind != "lognormal":
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.legend(fontsize="x-small")
    return ax


def plot_inverse_velocity(forecast, t=None, v=None, ax=None):
    """Inverse velocity, the fitted Voight/Fukuzono curve and the forecast failure time.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from landlab_mdslide.analysis import inverse_velocity_forecast
    >>> t = np.linspace(0.0, 80.0, 50)
    >>> f = inverse_velocity_forecast(t, 1.0 / (0.02 * (100.0 - t)), alpha=2.0)
    >>> plot_inverse_velocity(f, t).get_xlabel()
    'time'
    """
    ax = _axes(ax)
    if t is not None and v is not None:
        with np.errstate(divide="ignore"):
            ax.plot(t, 1.0 / np.asarray(v), ".", ms=2, color="0.6", label="1/v (all)")
    ax.plot(forecast.t, forecast.inverse_velocity, ".", ms=3, label="1/v (fitted window)")
    ax.plot(forecast.t, forecast.fitted, "-", label=f"Voight fit, alpha = {forecast.alpha:.2f}")
    ax.axvline(
        forecast.t_failure,
        ls="--",
        color="k",
        label=f"forecast t_f = {forecast.t_failure:.1f} ± {forecast.t_failure_sd:.1f}",
    )
    ax.set_xlabel("time")
    ax.set_ylabel("1 / mean speed of the moving blocks")
    ax.legend(fontsize="x-small")
    return ax


def plot_trigger_time_vs_slope(params, cohesions, slopes_deg=None, ax=None):
    """Analytic triggering time of a mean block against slope, one curve per cohesion.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab_mdslide.md import PAPER
    >>> ax = plot_trigger_time_vs_slope(PAPER.replace(mu_slow=0.55, mu_dlow=0.56), [0.0, 0.1],
    ...                                 [30.0, 35.0, 40.0])
    >>> len(ax.get_lines())
    2
    """
    from .analysis import analytic_trigger_time

    ax = _axes(ax)
    slopes_deg = np.linspace(25.0, 45.0, 81) if slopes_deg is None else np.asarray(slopes_deg)
    for c in cohesions:
        steps = [
            analytic_trigger_time(params.mass_mean, params.replace(slope_deg=float(s)), cohesion=c)
            / params.dt
            for s in slopes_deg
        ]
        ax.plot(slopes_deg, steps, label=f"c' = {c:g}")
    ax.set_xlabel("slope [degrees]")
    ax.set_ylabel("triggering time [steps]")
    ax.set_yscale("log")
    ax.legend(fontsize="small")
    return ax


# ------------------------------------------------------------------------- maps of a grid

#: Colour of the nodes that never triggered (``landslide__trigger_time`` NaN).
NEVER_TRIGGERED_COLOR = "lightgrey"
#: Colour of the nodes with an infinite factor of safety (no soil, or flat: nothing drives).
STABLE_COLOR = "lightsteelblue"
#: Colour of the scars: nodes that failed and hold no soil now (their factor of safety is
#: infinite, as bare ground's, but they are not "stable").
SCAR_COLOR = "tan"
#: Colour of closed nodes (as :func:`landlab.plot.imshow_grid` draws them) and of no data.
CLOSED_COLOR = "black"
_TIME_UNITS = {"s": 1.0, "min": 60.0, "h": 3600.0}


def _raster(grid):
    shape = getattr(grid, "shape", None)
    if shape is None or len(shape) != 2 or not hasattr(grid, "dx"):
        raise TypeError(f"maps need a raster grid, got {type(grid).__name__}")
    return shape


def _extent(grid):
    """Cell-centred pixels: node (r, c) covers its cell, as in ``imshow_grid``."""
    x0, y0 = grid.xy_of_lower_left
    rows, cols = grid.shape
    return (
        x0 - 0.5 * grid.dx,
        x0 + (cols - 0.5) * grid.dx,
        y0 - 0.5 * grid.dy,
        y0 + (rows - 0.5) * grid.dy,
    )


def _closed(grid):
    return np.asarray(grid.status_at_node == grid.BC_NODE_IS_CLOSED)


def _node_image(ax, grid, values, mask, cmap, norm):
    """Draw ``values`` (a node array) as a masked image.

    ``mask`` is drawn in the colormap's bad colour; the data under the mask are set to a
    finite fill (0), never NaN or inf.
    """
    shown = np.ma.masked_array(np.where(mask, 0.0, values), mask=mask, fill_value=np.nan)
    return ax.imshow(
        shown.reshape(grid.shape),
        origin="lower",
        extent=_extent(grid),
        cmap=cmap,
        norm=norm,
        interpolation="nearest",
    )


def _overlay(ax, grid, where, color):
    """``where`` (node mask) painted ``color`` on top (closed nodes, no data)."""
    from matplotlib.colors import ListedColormap

    cmap = ListedColormap([color]).with_extremes(bad=(0.0, 0.0, 0.0, 0.0))
    layer = np.ma.masked_array(np.zeros(where.size), mask=~where)
    return ax.imshow(
        layer.reshape(grid.shape),
        origin="lower",
        extent=_extent(grid),
        cmap=cmap,
        vmin=0.0,
        vmax=1.0,
        interpolation="nearest",
    )


def _colorbar(image, ax, **kwargs):
    """Draw a colorbar as tall as the map, in an axes of its own at the map's right.

    A second colorbar of the same map stands to the right of the first, clear of its labels.
    """
    import matplotlib.pyplot as plt
    from mpl_toolkits.axes_grid1 import make_axes_locatable

    bars = getattr(ax, "_mdslide_colorbars", None)
    if bars is None:
        bars = ax._mdslide_colorbars = [make_axes_locatable(ax), 0]
    cax = bars[0].append_axes("right", size="4%", pad=0.1 if bars[1] == 0 else 0.75)
    bars[1] += 1
    return plt.colorbar(image, cax=cax, **kwargs)


def _frame(ax, grid, handles):
    units = getattr(grid, "axis_units", ("-", "-"))
    if tuple(units) == ("-", "-"):
        ax.set_xlabel("X")
        ax.set_ylabel("Y")
    else:
        ax.set_xlabel(f"X ({units[1]})")
        ax.set_ylabel(f"Y ({units[0]})")
    ax.set_aspect("equal")
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(4))  # a DEM's six-figure eastings stay apart
    if handles:
        ax.legend(  # one column under the map, within its width: clear of the colorbars
            handles=handles,
            loc="upper left",
            bbox_to_anchor=(0.0, -0.1),
            ncol=1,
            fontsize="small",
            frameon=False,
        )


def _swatch(color, label):
    from matplotlib.patches import Patch

    return Patch(facecolor=color, edgecolor="0.4", label=label)


def _time_range(times):
    """Colour range of the trigger times: their span, 1 wide about a single time, else [0, 1]."""
    if not times.size:
        return 0.0, 1.0
    low, high = float(times.min()), float(times.max())
    return (low - 0.5, high + 0.5) if low == high else (low, high)


def plot_trigger_time_map(grid, ax=None, units="h", cmap="viridis"):
    """Map of ``landslide__trigger_time`` on a raster grid, never-triggered nodes in grey.

    The field is NaN where no block ever moved; drawn raw (e.g. with ``imshow_grid``) such
    nodes are transparent, and a map where nothing or little triggered looks blank. Here
    the image holds a masked array: triggered nodes carry their time in ``units``, nodes
    that never triggered are masked (their data filled with 0, never NaN) and drawn in
    :data:`NEVER_TRIGGERED_COLOR` (the colormap's bad colour), with the legend entry
    "never triggered". Closed nodes are drawn :data:`CLOSED_COLOR` on top, as
    ``imshow_grid`` does. The title says how many of the open nodes triggered, or "no node
    triggered" (then the map is all grey and has no colorbar).

    Parameters
    ----------
    grid : RasterModelGrid
        With the node field ``landslide__trigger_time`` (s).
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.
    units : {"h", "min", "s"}
        Unit of the colour scale.
    cmap : str
        Colormap of the trigger times.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax.images[0]`` is the trigger-time image, ``ax.images[1]`` (if any node is
        closed) the closed-node overlay.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 5), xy_spacing=10.0)
    >>> t = grid.add_full("landslide__trigger_time", np.nan, at="node")
    >>> t[[6, 7]] = [3600.0, 7200.0]
    >>> ax = plot_trigger_time_map(grid)
    >>> ax.get_title()
    'trigger time: 2 of 20 nodes triggered'
    >>> image = ax.images[0].get_array()
    >>> float(image.max()), int(image.mask.sum()), float(image.data[0, 0])  # h; 18 never
    (2.0, 18, 0.0)
    >>> t[:] = np.nan
    >>> plot_trigger_time_map(grid).get_title()
    'trigger time: no node triggered'
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize

    _raster(grid)
    if units not in _TIME_UNITS:
        raise ValueError(f"units must be one of {sorted(_TIME_UNITS)}, got {units!r}")
    ax = _axes(ax)
    t = np.asarray(grid.at_node["landslide__trigger_time"], dtype=float) / _TIME_UNITS[units]
    closed = _closed(grid)
    triggered = np.isfinite(t) & ~closed
    never = ~triggered & ~closed
    cmap = plt.colormaps[cmap].with_extremes(bad=NEVER_TRIGGERED_COLOR)
    image = _node_image(ax, grid, t, ~triggered, cmap, Normalize(*_time_range(t[triggered])))
    handles = []
    if never.any():
        handles.append(_swatch(NEVER_TRIGGERED_COLOR, "never triggered"))
    if closed.any():
        _overlay(ax, grid, closed, CLOSED_COLOR)
        handles.append(_swatch(CLOSED_COLOR, "closed node"))
    if triggered.any():
        _colorbar(image, ax, label=f"trigger time [{units}]")
        ax.set_title(
            f"trigger time: {int(triggered.sum())} of {int((~closed).sum())} nodes triggered"
        )
    else:
        ax.set_title("trigger time: no node triggered")
    _frame(ax, grid, handles)
    return ax


def _fs_classes(grid, fs, closed):
    """Masks of the FS map: no data, scars, stable (inf) and the nodes the colours show."""
    no_data = closed | np.isnan(fs) | np.isneginf(fs)
    at = grid.at_node
    failed = np.asarray(at["landslide__failed"] if "landslide__failed" in at else 0, dtype=bool)
    bare = np.asarray(at["soil__depth"] <= 0) if "soil__depth" in at else True
    scar = np.isposinf(fs) & ~no_data & failed & bare
    stable = np.isposinf(fs) & ~no_data & ~scar
    return no_data, scar, stable, ~no_data & ~stable & ~scar


def _fs_overlays(ax, grid, stable, scar, no_data):
    """Draw the scar and no-data overlays; return the legend handles of the classes there are."""
    handles = []
    if stable.any():
        handles.append(_swatch(STABLE_COLOR, "stable (no soil or flat)"))
    if scar.any():
        _overlay(ax, grid, scar, SCAR_COLOR)
        handles.append(_swatch(SCAR_COLOR, "scar (failed, no soil left)"))
    if no_data.any():
        _overlay(ax, grid, no_data, CLOSED_COLOR)
        handles.append(_swatch(CLOSED_COLOR, "closed / no data"))
    return handles


def _fs_contour(ax, grid, fs_masked):
    """Draw the FS = 1 contour of the masked node values; return its legend handle."""
    from matplotlib.lines import Line2D

    rows, cols = grid.shape
    x0, y0 = grid.xy_of_lower_left
    xs, ys = x0 + np.arange(cols) * grid.dx, y0 + np.arange(rows) * grid.dy
    ax.contour(xs, ys, fs_masked.reshape(grid.shape), levels=[1.0], colors="k", linewidths=1.0)
    return Line2D([], [], color="k", lw=1.0, label="FS = 1")


def _fs_ticks(bar, vmin, vmax):
    """Colorbar ticks every 0.5 (or vmin, 1, vmax when too many), the top one ">= vmax"."""
    ticks = [v for v in np.linspace(0.0, vmax, int(round(2 * vmax)) + 1) if vmin <= v < vmax]
    ticks = sorted({*ticks, 1.0, vmax} if len(ticks) <= 8 else {vmin, 1.0, vmax})
    bar.set_ticks(ticks)
    bar.set_ticklabels([f">= {v:g}" if v == vmax else f"{v:g}" for v in ticks])


def plot_factor_of_safety_map(grid, ax=None, vmax=3.0, cmap="RdYlBu"):
    """Map of ``landslide__factor_of_safety`` on a raster grid, diverging about FS = 1.

    The colours diverge at FS = 1 (:class:`matplotlib.colors.TwoSlopeNorm`: red below,
    blue above); values above ``vmax`` are clipped to it for display and the colorbar's top
    tick reads ">= vmax". The field is ``inf`` where nothing drives a block (no soil, or
    flat ground): those nodes are masked in the image (data filled with 0, never inf) and
    drawn in the colormap's bad colour :data:`STABLE_COLOR`, legend "stable (no soil or
    flat)"; where they failed (``landslide__failed``) and hold no soil they are scars, drawn
    :data:`SCAR_COLOR` on top, legend "scar (failed, no soil left)". Closed nodes (and NaN,
    if any) are drawn :data:`CLOSED_COLOR` on top, legend "closed / no data". The FS = 1
    contour is drawn in black where the map crosses 1.
    The title says how many open nodes have FS < 1.

    Parameters
    ----------
    grid : RasterModelGrid
        With the node field ``landslide__factor_of_safety``.
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.
    vmax : float
        Top of the colour scale (> 1); larger factors of safety are shown as ``vmax``.
    cmap : str
        A diverging colormap.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax.images[0]`` is the FS image, then the scar and the closed/no-data overlays
        (those there are).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 5), xy_spacing=10.0)
    >>> fs = grid.add_field("landslide__factor_of_safety",
    ...                     np.linspace(0.5, 5.0, 20), at="node")
    >>> fs[:2] = np.inf  # no soil
    >>> ax = plot_factor_of_safety_map(grid)
    >>> image = ax.images[0].get_array()
    >>> float(image.max()), int(image.mask.sum())  # clipped at vmax; the two inf masked
    (3.0, 2)
    >>> ax.get_title()
    'factor of safety: 1 of 20 nodes below 1'
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import TwoSlopeNorm

    _raster(grid)
    vmax = float(vmax)
    if not vmax > 1.0 or not np.isfinite(vmax):
        raise ValueError(f"vmax must be a finite number > 1, got {vmax!r}")
    ax = _axes(ax)
    fs = np.asarray(grid.at_node["landslide__factor_of_safety"], dtype=float)
    closed = _closed(grid)
    no_data, scar, stable, shown = _fs_classes(grid, fs, closed)
    clipped = np.minimum(fs, vmax)
    vmin = min(0.0, float(fs[shown].min())) if shown.any() else 0.0
    cmap = plt.colormaps[cmap].with_extremes(bad=STABLE_COLOR)
    norm = TwoSlopeNorm(vcenter=1.0, vmin=vmin, vmax=vmax)
    image = _node_image(ax, grid, clipped, ~shown, cmap, norm)
    handles = _fs_overlays(ax, grid, stable, scar, no_data)
    values = clipped[shown]
    if values.size and values.min() < 1.0 < values.max():
        handles.append(_fs_contour(ax, grid, np.ma.masked_array(clipped, mask=~shown)))
    bar = _colorbar(
        image,
        ax,
        label="factor of safety",
        extend="max" if (fs[shown] > vmax).any() else "neither",
    )
    _fs_ticks(bar, vmin, vmax)
    below = int((shown & (fs < 1.0)).sum())
    ax.set_title(f"factor of safety: {below} of {int((~closed).sum())} nodes below 1")
    _frame(ax, grid, handles)
    return ax


def plot_erosion_deposition_map(grid, ax=None):
    """Map of the net soil slides removed or laid down since the start, each on its own scale.

    The net change ``landslide__cumulative_deposition - landslide__cumulative_erosion``:
    where it is a loss in reds, where a gain in blues, each scaled from 0 to its own largest
    value, with a colorbar each: on a real DEM deposits pile up to tens of metres where the
    scars are a metre deep, and one scale for both hides the scars. Nodes of no net change
    (untouched, or eroded and refilled as much) are white; closed nodes
    :data:`CLOSED_COLOR`. The title counts the nodes of net loss and of net gain.

    Parameters
    ----------
    grid : RasterModelGrid
        With the two node fields.
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax.images[0]`` is the erosion image, ``ax.images[1]`` the deposition image.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 5), xy_spacing=10.0)
    >>> eroded = grid.add_zeros("landslide__cumulative_erosion", at="node")
    >>> laid = grid.add_zeros("landslide__cumulative_deposition", at="node")
    >>> eroded[6], laid[13] = 1.0, 20.0
    >>> ax = plot_erosion_deposition_map(grid)
    >>> [float(image.norm.vmax) for image in ax.images[:2]]  # a scale each
    [1.0, 20.0]
    >>> ax.get_title()
    'erosion 1 nodes (max 1 m), deposition 1 nodes (max 20 m)'
    """
    from matplotlib.colors import Normalize

    _raster(grid)
    ax = _axes(ax)
    at = grid.at_node
    net = at["landslide__cumulative_deposition"] - at["landslide__cumulative_erosion"]
    closed = _closed(grid)
    titles = []
    for name, values, cmap in (("erosion", -net, "Reds"), ("deposition", net, "Blues")):
        where = (values > 0) & ~closed
        top = float(values[where].max()) if where.any() else 1.0
        colours = plt.colormaps[cmap].with_extremes(bad=(0.0, 0.0, 0.0, 0.0))
        image = _node_image(ax, grid, values, ~where, colours, Normalize(0.0, top))
        _colorbar(image, ax, label=f"{name} [m]")
        titles.append(f"{name} {int(where.sum())} nodes (max {top if where.any() else 0:.3g} m)")
    handles = []
    if closed.any():
        _overlay(ax, grid, closed, CLOSED_COLOR)
        handles.append(_swatch(CLOSED_COLOR, "closed node"))
    ax.set_title(", ".join(titles), fontsize="medium")
    _frame(ax, grid, handles)
    return ax
