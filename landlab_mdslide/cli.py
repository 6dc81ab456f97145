"""Command line.

``mdslide run``    a storm on a built-in synthetic hillslope (or your DEM), hour by hour
``mdslide paper``  the paper's experiment with the block model alone
``mdslide reproduce``  regenerate docs/reproduction.md and its figures
``mdslide sweep``  an ensemble over a parameter grid and seeds, serial or on Dask
"""

from __future__ import annotations

import argparse
import difflib
import math
import os
import pathlib
import re
import sys

import numpy as np

#: Seconds to wait for a ``--scheduler`` to answer (Dask's own default is 30).
CONNECT_TIMEOUT_S = 5
#: ``mdslide run --soil-min-depth``: the soil thins between these slopes (degrees), as in
#: ``benchmarks/bench_terrain.py``'s storm on the Mt. St. Helens DEM.
THIN_FROM_DEG, THIN_TO_DEG = 20.0, 45.0
#: ``mdslide run --dem``: the soil depth (m) and the depth it thins to on steep slopes, so
#: that the default start is not already failing: on the Mt. St. Helens DEM a uniform 1 m
#: is unstable dry at 545 core nodes, thinned to 0.3 m at none; and the antecedent recharge
#: of the built-in hillslope (mm/day), 0 on a DEM (0.15 left 263 nodes of that thinned soil
#: unstable before any rain; 0.05, 23 triggered at 0 h; docs/component.md, the commands).
DEM_SOIL_DEPTH_M, DEM_SOIL_MIN_DEPTH_M = 1.0, 0.3
HILLSLOPE_RECHARGE_MM_PER_DAY = 0.15

#: ``host:port`` or ``tcp://host:port`` (also tls, ucx, ws, wss; ``[::1]`` for IPv6 hosts).
_ADDRESS = re.compile(r"(?:(?:tcp|tls|ucx|wss?)://)?(?:\[[0-9A-Fa-f:.]+\]|[\w.-]+):(\d{1,5})")


class _Parser(argparse.ArgumentParser):
    """A user error is one line on stderr, ``mdslide run: error: ...``, and exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {' '.join(str(message).split())}\n")


def _number(kind, low, *, above=False, note=""):
    """Make an argparse ``type``: a finite ``kind`` (int or float) >= ``low`` (> if ``above``)."""
    word = "an integer" if kind is int else "a number"

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {word}") from None
        if not (math.isfinite(value) and (value > low if above else value >= low)):
            bound = f"{'>' if above else '>='} {low}"
            raise argparse.ArgumentTypeError(f"must be {bound}{note}, got {text}")
        return value

    return parse


_positive = _number(int, 0, above=True)
_count = _number(int, 0)
_amount = _number(float, 0)


def _unwritable(folder):
    """Why files cannot be written in ``folder`` (made if missing), or None if they can."""
    if folder.exists() and not folder.is_dir():
        return f"{folder} exists and is not a folder"
    base = next(p for p in (folder, *folder.parents) if p.exists())
    if not base.is_dir():
        return f"cannot make {folder}: {base} is a file"
    if not os.access(base, os.W_OK | os.X_OK):
        return f"cannot write in {base}"
    return None


def _folder(text):
    """Check an output folder (argparse ``type``): it exists or can be made, and is writable."""
    why = _unwritable(pathlib.Path(text))
    if why:
        raise argparse.ArgumentTypeError(why)
    return text


def _file(text):
    """Check an output file path (argparse ``type``): not a folder, in a writable folder."""
    path = pathlib.Path(text)
    why = f"{path} is a folder" if path.is_dir() else _unwritable(path.parent)
    if why:
        raise argparse.ArgumentTypeError(why)
    return text


def _address(text):
    """Check a Dask scheduler address (argparse ``type``): ``[tcp://]host:port``."""
    match = _ADDRESS.fullmatch(text)
    if not match or not 0 < int(match.group(1)) < 65536:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a scheduler address like tcp://host:8786 or host:8786"
        )
    return text


def _check_recording(args):
    """ValueError unless ``--record-every`` fits in ``--steps`` (one record at least)."""
    if args.record_every > args.steps:
        raise ValueError(
            f"--record-every {args.record_every} is more than --steps {args.steps}: "
            "nothing would be recorded"
        )


def _paper(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import plot
    from .md import PAPER, BlockModel

    _check_recording(args)
    params = PAPER.replace(viscosity=args.viscosity)
    model = BlockModel.lattice(args.nx, args.ny, params, seed=args.seed)
    ds = model.run(args.steps, record_every=args.record_every, progress=None)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(out / "paper_run.nc")

    fig, axes = plt.subplots(3, 1, figsize=(10, 9), constrained_layout=True)
    moving = ds.n_moving.values
    snap = int(np.argmax(moving)) if moving.any() else -1
    plot.plot_blocks(ds, time_index=snap, ax=axes[0])
    plot.plot_blocks(ds, time_index=-1, ax=axes[1])
    plot.plot_trigger_times(ds, ax=axes[2])
    fig.savefig(out / "paper_blocks.png", dpi=120)
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    plot.plot_mean_velocity(ds, ax=ax)
    fig.savefig(out / "paper_mean_velocity.png", dpi=120)

    steps = model.trigger_time / params.dt
    moved = np.isfinite(steps)
    lines = [
        f"paper experiment: {args.nx} x {args.ny} blocks, viscosity {params.viscosity}, "
        f"{args.steps} steps of dt = {params.dt}, seed {args.seed}",
        f"first trigger at step {int(np.nanmin(steps)) if moved.any() else 'never'}; "
        f"{int(moved.sum())} of {model.n_blocks} blocks moved at least once",
        f"moving at the end: {int(moving[-1]) if moving.size else 0}; onsets of motion: "
        f"{int(ds.n_started.sum())}; re-sticking events: {int(ds.n_stopped.sum())}",
        f"broken bonds: {model.n_broken} of {model.n_bonds}; centre of mass moved "
        f"{float(ds.x_com[-1] - ds.x_com[0]) if ds.sizes['time'] else 0.0:.3f} downslope",
        f"wrote {out / 'paper_run.nc'}, {out / 'paper_blocks.png'}, "
        f"{out / 'paper_mean_velocity.png'}",
    ]
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


def _run(args) -> int:
    from . import jobs
    from .synthetic import hollowed_hillslope

    for given, name in ((args.soil_min_depth, "--soil-min-depth"), (args.sources, "--sources")):
        if given is not None and not args.dem:
            raise ValueError(f"{name} is for a --dem; give one")
    depth_raster = args.soil_depth is not None and not isinstance(args.soil_depth, float)
    if depth_raster and not args.dem:
        raise ValueError("--soil-depth as a raster is for a --dem; give one")
    if depth_raster and args.soil_min_depth is not None:
        raise ValueError("--soil-min-depth thins a soil depth in m, not a --soil-depth raster")
    options = _component_options(args)  # checked by the component's options, before any work
    provenance = {}
    if args.dem:
        grid = jobs.load_dem(args.dem, soil_depth_m=0.0)  # bad file: ValueError
        provenance.update(dem=args.dem, dem_sha256=jobs.file_checksum(args.dem))
        if depth_raster:
            _soil_from_raster(grid, args.soil_depth)
            provenance.update(
                soil_depth=args.soil_depth, soil_depth_sha256=jobs.file_checksum(args.soil_depth)
            )
        else:
            depth_m = DEM_SOIL_DEPTH_M if args.soil_depth is None else args.soil_depth
            grid.at_node["soil__depth"][grid.status_at_node != grid.BC_NODE_IS_CLOSED] = depth_m
            thin_to = args.soil_min_depth
            if thin_to is None:
                thin_to = min(DEM_SOIL_MIN_DEPTH_M, depth_m)
            _thin_soil(grid, depth_m, thin_to)
    else:
        grid = hollowed_hillslope()
        provenance["dem"] = "built-in: landlab_mdslide.synthetic.hollowed_hillslope()"
        if args.soil_depth is not None:
            grid.at_node["soil__depth"][:] = args.soil_depth
            grid.at_node["topographic__elevation"][:] = (
                grid.at_node["bedrock__elevation"] + args.soil_depth
            )
    if args.sources:
        _add_sources(grid, args.sources)
        provenance.update(sources=args.sources, sources_sha256=jobs.file_checksum(args.sources))
    _say_if_compiling()
    slider, fields = jobs.run_storm(
        grid,
        rain_mm_per_hr=args.rain,
        storm_hours=args.hours,
        dry_hours=args.dry_hours,
        provenance=provenance,
        **options,
    )
    georeference = jobs.read_georeference(args.dem) if args.dem else None
    print("\n".join(jobs.write_outputs(grid, slider, fields, args.out, georeference)))
    return 0


def _component_options(args):
    """Return the component's keywords from ``--antecedent-recharge``, ``--release``, ``--set``.

    ``--set NAME=VALUE`` names a keyword of :class:`~landlab_mdslide.MDShallowLandslider`;
    its value is read in the type of the keyword's default (``None`` for none, ``true`` or
    ``false`` for a flag, a number or a word otherwise), and the component checks it.
    """
    import inspect

    from .component import MDShallowLandslider

    keywords = {
        name: p.default
        for name, p in inspect.signature(MDShallowLandslider).parameters.items()
        if p.kind is p.KEYWORD_ONLY and name not in ("seed", "client")
    }
    recharge = args.antecedent_recharge
    if recharge is None:
        recharge = 0.0 if args.dem else HILLSLOPE_RECHARGE_MM_PER_DAY
    options = {"antecedent_recharge_mm_per_day": recharge}
    if args.release is not None:
        options["release"] = args.release
    for item in args.set or []:
        name, sep, text = item.partition("=")
        name = name.strip().replace("-", "_")
        if not sep or name not in keywords:
            close = difflib.get_close_matches(name, keywords, 1)
            hint = f" (did you mean {close[0]}?)" if close else ""
            raise ValueError(
                f"--set {item!r}: need NAME=VALUE with NAME a keyword of MDShallowLandslider"
                f"{hint}; keywords: {', '.join(sorted(keywords))}"
            )
        options[name] = _option_value(name, text.strip(), keywords[name])
    from .component import SliderOptions

    SliderOptions(**options)  # a bad value is refused here, in the component's words
    return options


def _option_value(name, text, default):
    """``text`` in the type of ``default`` (``--set``)."""
    if text.lower() == "none":
        return None
    if isinstance(default, bool) or text.lower() in ("true", "false"):
        if text.lower() not in ("true", "false"):
            raise ValueError(f"--set {name}={text}: must be true or false")
        return text.lower() == "true"
    if isinstance(default, str):
        return text
    try:
        number = float(text)
    except ValueError:
        if default is None:
            return text
        raise ValueError(f"--set {name}={text}: must be a number") from None
    if isinstance(default, int) and number.is_integer():
        return int(number)
    return number


def _soil_from_raster(grid, path):
    """``soil__depth`` (m) from a raster on the DEM's grid (``--soil-depth RASTER``)."""
    from . import jobs

    depth = jobs.load_raster_like(path, grid, what="soil depth raster")
    open_nodes = grid.status_at_node != grid.BC_NODE_IS_CLOSED
    depth = np.where(np.isfinite(depth) & open_nodes, depth, 0.0)
    if (depth < 0).any():
        k = int(np.flatnonzero(depth < 0)[0])
        lowering = " (all its values are <= 0: a lowering, pre minus post? negate it)"
        raise ValueError(
            f"soil depth raster {path} must be >= 0, got {depth[k].item()!r} at node {k}"
            + (lowering if (depth <= 0).all() else "")
        )
    grid.at_node["soil__depth"][:] = depth


def _depth(text):
    """``--soil-depth``: a depth in m (>= 0), or the path of a raster of depths."""
    try:
        float(text)
    except ValueError:
        if not pathlib.Path(text).is_file():
            raise argparse.ArgumentTypeError(
                f"{text!r} is neither a depth in m nor a raster file"
            ) from None
        return text
    return _amount(text)


def _add_sources(grid, path):
    """``mass__wasting_id`` from a raster of source ids (``--sources``): > 0 in a source."""
    from . import jobs

    values = jobs.load_raster_like(path, grid, what="sources raster")
    open_nodes = grid.status_at_node != grid.BC_NODE_IS_CLOSED
    values = np.where(np.isfinite(values) & open_nodes, values, 0.0)
    bad = (values < 0) | (values != np.round(values))
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"sources raster {path} must hold whole-number ids >= 0 (0 or nodata: no "
            f"source), got {values[k].item()!r} at node {k}"
        )
    ids = values.astype(np.int64)
    if not ids.any():
        raise ValueError(f"sources raster {path} maps no source on an open node (no id > 0)")
    grid.add_field("mass__wasting_id", ids, at="node", clobber=True)


def _say_if_compiling():
    """Say so, on one line, when the block model's kernels are to be compiled (first use)."""
    from .md import kernels_compiled

    if not kernels_compiled():
        print(
            "compiling the block model's kernels (first use only: about 1-2 minutes; "
            "they are cached after)",
            file=sys.stderr,
            flush=True,
        )


def _thin_soil(grid, depth_max_m, depth_min_m):
    """Thin a loaded DEM's soil with slope (``--soil-min-depth``); nodata nodes keep none."""
    from .terrain import thin_grid_soil

    if depth_min_m > depth_max_m:  # said in the options' words (thin_grid_soil checks too)
        raise ValueError(
            f"--soil-min-depth ({depth_min_m:g} m) must not exceed the soil depth "
            f"({depth_max_m:g} m)"
        )
    thin_grid_soil(grid, depth_max_m, depth_min_m, THIN_FROM_DEG, THIN_TO_DEG)


def _with_client(args, job):
    """Run ``job(client)``, serially or on Dask.

    Serially with ``--workers 0``, on ``--scheduler``, or on a LocalCluster of ``--workers``
    single-threaded processes.
    """
    if args.scheduler:
        with _connect(args.scheduler) as client:
            return job(client)
    if args.workers == 0:
        return job(None)
    from dask.distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=args.workers, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        return job(client)


def _connect(address):
    """Connect to the scheduler at ``address``; ValueError if it does not answer in time."""
    from dask.distributed import Client

    try:
        return Client(address, timeout=CONNECT_TIMEOUT_S)
    except OSError as err:  # a timeout too: nothing answers there
        raise ValueError(f"argument --scheduler: {err}") from None


def _reproduce(args) -> int:
    from .reproduction import reproduce

    seeds = range(args.seeds)
    report = _with_client(
        args, lambda client: reproduce(args.out, report=args.report, seeds=seeds, client=client)
    )
    print(f"wrote {report}")
    return 0


def _param_values(name, values):
    """``--param NAME VALUE...``: the values in the field's own type (bond_rule is a word)."""
    from .md import PAPER

    fields = set(PAPER.to_attrs())
    if name not in fields or not values:
        raise ValueError(
            f"--param {name}: need a Parameters field and at least one value;"
            f" fields: {sorted(fields)}"
        )
    if isinstance(getattr(PAPER, name), str):
        return list(values)
    try:
        return [float(v) for v in values]
    except ValueError:
        raise ValueError(f"--param {name}: values must be numbers, got {values}") from None


def _sweep(args) -> int:
    import itertools

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .ensemble import run_ensemble
    from .md import PAPER, BlockModel

    _check_recording(args)
    names = [name for name, *_ in args.param]
    grids = [_param_values(name, values) for name, *values in args.param]
    combos = list(itertools.product(*grids))
    params = [
        PAPER.replace(**dict(zip(names, combo, strict=True)))
        for combo in combos
        for _ in args.seeds
    ]
    seeds = [seed for _ in combos for seed in args.seeds]
    for p, seed in zip(params, seeds, strict=True):  # bad values (dt too long) before any run
        BlockModel.lattice(args.nx, args.ny, p, seed=seed)
    kwargs = dict(nx=args.nx, ny=args.ny, n_steps=args.steps, record_every=args.record_every)
    ens = _with_client(args, lambda client: run_ensemble(params, seeds, **kwargs, client=client))
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ens.to_netcdf(out / "ensemble.nc")
    # trigger times are model times: each member's own dt turns them into steps (dt may be
    # one of the swept parameters)
    first = np.rint(ens.trigger_time.min("block") / ens["dt"])
    moved = ens.trigger_time.notnull().mean("block")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    x = ens[names[0]].values
    for ax, values, label in (
        (axes[0], first.values, "first trigger [steps]"),
        (axes[1], moved.values, "fraction of blocks moved"),
    ):
        ax.plot(x, values, "o", alpha=0.6)
        ax.set_xlabel(names[0])
        ax.set_ylabel(label)
    fig.savefig(out / "sweep_summary.png", dpi=110)
    lines = [
        f"sweep over {', '.join(names)}: {len(combos)} combinations x {len(args.seeds)} "
        f"seeds = {ens.sizes['member']} members"
    ]
    for k in range(ens.sizes["member"]):
        setting = ", ".join(f"{n} = {ens[n].values[k]}" for n in names)
        lines.append(
            f"  {setting}, seed {int(ens.seed[k])}: first trigger "
            f"{float(first[k]):.0f} steps, {100 * float(moved[k]):.0f} % moved"
        )
    lines.append(
        f"wrote {out / 'ensemble.nc'}, {out / 'sweep_summary.png'}, {out / 'summary.txt'}"
    )
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


def _add_run(sub):
    run = sub.add_parser("run", help="a storm on a synthetic hillslope or your DEM")
    run.add_argument(
        "--dem",
        help="ESRI ASCII DEM, or a GeoTIFF (.tif; pip install 'landlab_mdslide[geo]'), "
        "whose CRS the outputs keep (default: the built-in hillslope of hollows, its soil "
        "grown by Landlab)",
    )
    run.add_argument(
        "--soil-depth",
        type=_depth,
        default=None,
        help="soil depth in m, 0 allowed, or with --dem a raster (ESRI ASCII or GeoTIFF) of "
        "depths on its grid, e.g. a mapped landslide's depth (default: the hillslope's own; "
        f"{DEM_SOIL_DEPTH_M:g} m on a DEM, thinned with slope)",
    )
    run.add_argument(
        "--soil-min-depth",
        type=_amount,
        default=None,
        help="with --dem and a depth in m: thin the soil linearly in tan(slope), from the "
        f"soil depth up to {THIN_FROM_DEG:g} degrees to this depth in m at {THIN_TO_DEG:g} "
        "degrees and steeper (Saulnier et al. 1997, terrain.thinned_soil_depth; default "
        f"{DEM_SOIL_MIN_DEPTH_M:g} m: soil as deep on steep slopes is unstable when dry; "
        "the soil depth itself for uniform soil)",
    )
    run.add_argument(
        "--sources",
        help="with --dem: a raster (ESRI ASCII or GeoTIFF) of mapped landslide sources on the "
        "DEM's grid, "
        "whole-number ids > 0 in a source (0 or nodata elsewhere), e.g. a mapped polygon",
    )
    run.add_argument(
        "--release",
        choices=("unstable", "sources", "both"),
        default=None,
        help="what fails: ground that becomes unstable, the mapped --sources (released at "
        "the start, they run out as debris), or both (default: both)",
    )
    run.add_argument("--rain", type=_amount, default=25.0, help="rain rate, mm/h (default 25)")
    run.add_argument(
        "--hours", type=_number(float, 0, above=True), default=8, help="storm, h (default 8)"
    )
    run.add_argument("--dry-hours", type=_amount, default=2, help="dry hours after (default 2)")
    run.add_argument(
        "--antecedent-recharge",
        type=_amount,
        default=None,
        help="the soil starts wet with the steady state of this recharge, mm/day (default "
        f"{HILLSLOPE_RECHARGE_MM_PER_DAY:g} on the built-in hillslope, a wet season; 0 on a "
        "DEM, whose soil was not grown to its water: a wet start fails hollows before rain)",
    )
    run.add_argument(
        "--set",
        action="append",
        metavar="NAME=VALUE",
        help="a keyword of MDShallowLandslider, e.g. --set cohesion_pa=3000 --set "
        "hydrology=paper (repeat for more; help(MDShallowLandslider) lists them)",
    )
    run.add_argument(
        "--out",
        type=_folder,
        default="mdslide_output",
        help="output folder (default mdslide_output)",
    )
    run.set_defaults(func=_run, parser=run)


def _add_paper(sub):
    paper = sub.add_parser("paper", help="the paper's experiment with the block model alone")
    paper.add_argument("--nx", type=_positive, default=60, help="blocks downslope (default 60)")
    paper.add_argument("--ny", type=_positive, default=20, help="blocks across (default 20)")
    paper.add_argument("--steps", type=_positive, default=3000, help="steps (default 3000)")
    paper.add_argument("--record-every", type=_positive, default=10)
    paper.add_argument(
        "--viscosity",
        type=_amount,
        default=0.01,
        help="viscous drag mu: the paper's 0.05, 0.01 or 0 (default 0.01)",
    )
    paper.add_argument("--seed", type=_count, default=0)
    paper.add_argument("--out", type=_folder, default="mdslide_paper", help="output folder")
    paper.set_defaults(func=_paper, parser=paper)


def _add_dask(command):
    command.add_argument(
        "--workers",
        type=_number(int, 0, note=" (0: serial; 1 or more: a LocalCluster)"),
        default=0,
        help="LocalCluster workers, 1 or more (default 0: serial)",
    )
    command.add_argument(
        "--scheduler",
        type=_address,
        default=None,
        help="address of a running Dask scheduler, tcp://host:port or host:port",
    )


def _add_reproduce(sub):
    rep = sub.add_parser(
        "reproduce",
        help="the paper's experiments at three viscosities: figures and a Markdown report",
    )
    rep.add_argument("--out", type=_folder, default="docs/reproduction", help="figure folder")
    rep.add_argument("--report", type=_file, default=None, help="report path (default: <out>.md)")
    rep.add_argument(
        "--seeds",
        type=_number(int, 2, note=" (intervals need two seeds)"),
        default=10,
        help="seeds per ensemble, 0..N-1, at least 2 (default 10)",
    )
    _add_dask(rep)
    rep.set_defaults(func=_reproduce, parser=rep)


def _add_sweep(sub):
    sw = sub.add_parser("sweep", help="an ensemble over parameters and seeds (Dask optional)")
    sw.add_argument(
        "--param",
        nargs="+",
        action="append",
        required=True,
        metavar=("NAME", "VALUE"),
        help="a Parameters field and its values, e.g. --param viscosity 0.05 0",
    )
    sw.add_argument("--seeds", type=_count, nargs="+", default=[0])
    sw.add_argument("--nx", type=_positive, default=30)
    sw.add_argument("--ny", type=_positive, default=10)
    sw.add_argument("--steps", type=_positive, default=2000)
    sw.add_argument("--record-every", type=_positive, default=50)
    _add_dask(sw)
    sw.add_argument("--out", type=_folder, default="mdslide_sweep")
    sw.set_defaults(func=_sweep, parser=sw)


def build_parser() -> argparse.ArgumentParser:
    """Build the ``mdslide`` argument parser (``run``, ``paper``, ``reproduce``, ``sweep``).

    A user error (a bad value, a DEM that cannot be read, an output folder that cannot be
    written) is one line on stderr and exit status 2.

    Examples
    --------
    >>> args = build_parser().parse_args(["run", "--rain", "30", "--hours", "12"])
    >>> args.command, args.rain, args.hours, args.out
    ('run', 30.0, 12.0, 'mdslide_output')
    """
    parser = _Parser(
        prog="mdslide",
        description=__doc__.replace("``", ""),  # the docstring's RST quotes, not for a terminal
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from ._version import __version__

    parser.add_argument("--version", action="version", version=f"mdslide {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for add in (_add_run, _add_paper, _add_reproduce, _add_sweep):
        add(sub)
    return parser


def main(argv=None) -> int:
    """Run ``mdslide`` with ``argv`` (default: the command line); returns the exit code.

    A user error returns 2 after one line on stderr: a bad option (argparse), or a
    ValueError from the work (a bad DEM, parameters the model refuses). Other exceptions
    are bugs and propagate with their traceback.

    Examples
    --------
    >>> import tempfile
    >>> main(["paper", "--nx", "6", "--ny", "3", "--steps", "50",  # doctest: +ELLIPSIS
    ...       "--out", tempfile.mkdtemp()])
    paper experiment: 6 x 3 blocks, viscosity 0.01, 50 steps of dt = 0.01, seed 0
    ...
    0
    >>> main(["paper", "--steps", "0"])
    2
    """
    try:
        args = build_parser().parse_args(argv)
        try:
            return args.func(args)
        except ValueError as err:  # bad input found by the work: say what, not a traceback
            args.parser.error(str(err))
    except SystemExit as stop:  # argparse's exit: 2 for a user error, 0 for --help
        return stop.code


if __name__ == "__main__":
    sys.exit(main())
