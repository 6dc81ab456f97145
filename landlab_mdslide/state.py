"""Save and restore a `MDShallowLandslider` with its grid as one netCDF file (groups).

Group ``grid``: shape, spacing, origin, node status and every node field; group ``at_grid``
(when the grid has any): its fields at grid, such as the rain PrecipitationDistribution
writes there. Group ``component``: options, clock and bookkeeping arrays. Group
``patch_<k>``: each active patch's plane frame, bookkeeping and :meth:`BlockModel.state`.

The root group carries a format marker (:data:`FORMAT_ATTR`) and a SHA-256 checksum
(:data:`CHECKSUM_ATTR`) of the file's whole content: every group's dimensions and
attributes, every variable's name, dtype, dimensions, shape, attributes and raw bytes, in a
fixed (sorted) order; see :func:`content_digest_of`. The checksum is generic: a variable or
attribute added to any group is covered with no change here. :func:`read_state` recomputes
it and checks the layout (array lengths against the grid, node indices within it) before
it builds anything, so a damaged, modified or mismatched file raises :class:`ValueError`
instead of loading silently or failing later.

Examples
--------
>>> import pathlib, tempfile
>>> import numpy as np
>>> from landlab import RasterModelGrid
>>> from landlab_mdslide import MDShallowLandslider
>>> grid = RasterModelGrid((4, 4), xy_spacing=10.0)
>>> _ = grid.add_field("topographic__elevation", 100.0 - 0.7 * grid.x_of_node, at="node")
>>> _ = grid.add_ones("soil__depth", at="node")
>>> path = pathlib.Path(tempfile.mkdtemp()) / "state.nc"
>>> MDShallowLandslider(grid).save(path)
>>> verify_state_file(path) == content_digest_of(path)
True
>>> back = MDShallowLandslider.load(path)
>>> bool(np.array_equal(back.grid.at_node["soil__depth"], grid.at_node["soil__depth"]))
True
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import warnings
from dataclasses import asdict

import netCDF4
import numpy as np
import xarray as xr
from landlab import RasterModelGrid

from . import coupling as cp
from . import soil_water as sw
from .md import BlockModel
from .patches import Patch

_LEDGER_ARRAYS = (
    "base_m",
    "written_m",
    "dissolved_change_m",
    "slide_change_m",
    "external_change_m",
)
_PATCH_ARRAYS = ("origin", "volume_m3", "area_m2", "x0_map", "y0_map", "displacement_before")
_GONE_ARRAYS = ("gone_origin", "gone_moved_m")
_FRAME = ("origin_x", "origin_y", "dir_x", "dir_y", "cos_slope")
_COMPONENT_ATTRS = (
    "options",
    "time_s",
    "exported_dissolved_m3",
    "entrained_m3",
    "unbooked_m3",
    "md_dt_s",
    "sources_done",
    "n_patches_made",
    "n_patches",
    "water_balance",
    "warned",
)
_WATER_ARRAYS = ("water_m", "unsaturated_m", "saturated_m")
_PATCH_ATTRS = (
    *(f"frame_{n}" for n in _FRAME),
    "start_s",
    "md_dt_s",
    "had_motion",
    "window",
    "slow_for_s",
    "looked_at_s",
    "confined_for_s",
    "confined_path_m",
)
_NODE_STATUSES = (0, 1, 2, 3, 4)  # core, fixed value, fixed gradient, looped, closed
_CHECKED_VALUES = ("status_at_node", "patch_origin", "patch_gone_origin", "patch_visited_nodes")

#: Root attribute marking a state file; its value is the layout version.
FORMAT_ATTR = "landlab_mdslide_state"
FORMAT_VERSION = 2
#: Layout versions this version reads.
READABLE_VERSIONS = (FORMAT_VERSION,)
#: Root attribute holding the hex SHA-256 of the content (:func:`content_digest_of`).
CHECKSUM_ATTR = "landlab_mdslide_sha256"


def write_state(component, path):
    """Write ``component`` and its grid to ``path`` (netCDF groups, see the module).

    The file is written next to ``path`` under a temporary name, sealed with its checksum
    and then moved onto ``path``: an interrupted save leaves no half-written state file.
    """
    path = pathlib.Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        _write_groups(component, tmp)
        _seal(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def _stored(dims, values):
    """Return a field as a variable: booleans as int8, ``is_bool`` set (netCDF has no bool)."""
    is_bool = values.dtype == bool
    return dims, values.astype(np.int8) if is_bool else values, {"is_bool": int(is_bool)}


def _restored(var):
    """Return a field's values from its variable (a copy; booleans back from int8)."""
    return var.values.astype(bool) if var.attrs.get("is_bool") else var.values.copy()


def _write_groups(component, path):
    grid = component.grid
    fields = {name: _stored("node", grid.at_node[name]) for name in grid.at_node}
    fields["status_at_node"] = ("node", np.asarray(grid.status_at_node))
    grid_ds = xr.Dataset(
        fields,
        attrs={
            "shape": list(grid.shape),
            "dx": grid.dx,
            "dy": grid.dy,
            "xy_of_lower_left": list(grid.xy_of_lower_left),
        },
    )
    state = component.state
    infiltration_last = state.infiltration_last
    ledger = state.ledger
    comp_ds = xr.Dataset(
        {name: ("node", getattr(ledger, name)) for name in _LEDGER_ARRAYS}
        | {name: ("node", getattr(state, name)) for name in _WATER_ARRAYS}
        | {"released": ("node", state.released.astype(np.int8))}
        | (
            {"infiltration_last": ("node", infiltration_last)}
            if infiltration_last is not None
            else {}
        ),
        attrs={
            "options": json.dumps(asdict(component.options)),
            "time_s": state.time_s,
            "exported_dissolved_m3": ledger.exported_dissolved_m3,
            "entrained_m3": ledger.entrained_m3,
            "unbooked_m3": ledger.unbooked_m3,
            "md_dt_s": state.md_dt_s,
            "sources_done": int(state.sources_done),
            "n_patches_made": state.n_patches_made,
            "n_patches": len(state.patches),
            "water_balance": json.dumps(asdict(state.water_balance)),
            "warned": json.dumps(sorted(state.warned)),
        },
    )
    grid_ds.to_netcdf(path, group="grid", mode="w", engine="netcdf4")
    at_grid = _at_grid_fields(grid)
    if at_grid:  # rain at grid, as PrecipitationDistribution writes it
        xr.Dataset(at_grid).to_netcdf(path, group="at_grid", mode="a", engine="netcdf4")
    comp_ds.to_netcdf(path, group="component", mode="a", engine="netcdf4")
    for k, patch in enumerate(state.patches):
        ds = patch.model.state()
        for name in _PATCH_ARRAYS:
            ds[f"patch_{name}"] = ("patch_block", getattr(patch, name))
        for name in _GONE_ARRAYS:
            ds[f"patch_{name}"] = ("gone_block", getattr(patch, name))
        ds["patch_visited_nodes"] = ("visited_node", patch.visited_nodes)
        ds.attrs.update({f"frame_{n}": getattr(patch.frame, n) for n in _FRAME})
        ds.attrs.update(
            start_s=patch.start_s,
            md_dt_s=patch.md_dt_s,
            had_motion=int(patch.had_motion),
            window=list(patch.window),
            slow_for_s=patch.slow_for_s,
            looked_at_s=(np.nan if patch.looked_at_s is None else patch.looked_at_s),
            confined_for_s=patch.confined_for_s,
            confined_path_m=patch.confined_path_m,
        )
        ds.to_netcdf(path, group=f"patch_{k}", mode="a", engine="netcdf4")


def _at_grid_fields(grid):
    """Return the grid's numeric fields at grid, each on dimensions of its own (a scalar none).

    A field at grid that holds no numbers (a string, an object) is not saved, with a warning.
    """
    fields = {}
    for name in grid.at_grid.keys():  # (its items() are empty in Landlab 2.11)
        values = np.asarray(grid.at_grid[name])
        if values.dtype.kind not in "biuf":
            warnings.warn(
                f"MDShallowLandslider.save: the field {name!r} at grid holds {values.dtype} "
                "values, not numbers: it is not saved",
                UserWarning,
                stacklevel=4,
            )
            continue
        fields[name] = _stored(tuple(f"{name}__axis_{k}" for k in range(values.ndim)), values)
    return fields


def _seal(path):
    """Stamp the format marker on ``path`` and store the checksum of its content.

    The checksum is computed from the file as read back, so that reading recomputes
    exactly what was stored.
    """
    with netCDF4.Dataset(path, "a") as nc:
        nc.setncattr(FORMAT_ATTR, np.int32(FORMAT_VERSION))
        if CHECKSUM_ATTR in nc.ncattrs():
            nc.delncattr(CHECKSUM_ATTR)
        nc.setncattr(CHECKSUM_ATTR, _digest(nc, {}))


# ------------------------------------------------------------------------------ checksum


def _feed(h, tag, payload=b""):
    """One length-prefixed record, so that no two contents hash the same bytes."""
    if isinstance(payload, str):
        payload = payload.encode("utf-8")
    h.update(tag.encode("ascii") + b"\0" + len(payload).to_bytes(8, "little") + payload)


def _feed_array(h, tag, values):
    values = np.asarray(values)
    if values.dtype.kind in "OUS":  # strings (variable-length or fixed)
        _feed(h, tag + ":str", json.dumps(np.atleast_1d(values).shape))
        for item in np.ravel(values):
            _feed(h, "item", item if isinstance(item, (bytes, str)) else str(item))
        return
    canonical = np.ascontiguousarray(values, dtype=values.dtype.newbyteorder("<"))
    _feed(h, tag + ":dtype", canonical.dtype.str)
    _feed(h, tag + ":shape", json.dumps(list(canonical.shape)))
    _feed(h, tag + ":bytes", canonical.tobytes())


def _feed_attrs(h, obj, skip=()):
    for name in sorted(obj.ncattrs()):
        if name in skip:
            continue
        value = obj.getncattr(name)
        _feed(h, "attr", name)
        if isinstance(value, str):
            _feed(h, "attr:str", value)
        elif isinstance(value, (list, tuple)):
            _feed_array(h, "attr:list", np.asarray([str(v) for v in value], dtype=object))
        else:
            _feed_array(h, "attr:value", value)


def _digest(group, content, prefix="/"):
    """Hex SHA-256 of ``group``'s content and its subgroups', in sorted order.

    Fills ``content[path] = {"attrs": {...}, "vars": {name: (dims, array)}}`` on the way
    (the arrays' values only for the names in ``_CHECKED_VALUES``, else their shape and
    dtype).
    """
    h = hashlib.sha256()
    _walk(group, h, content, prefix)
    return h.hexdigest()


def _walk(group, h, content, path):
    _feed(h, "group", path)
    _feed_attrs(h, group, skip=(CHECKSUM_ATTR,) if path == "/" else ())
    for name in sorted(group.dimensions):
        _feed(h, "dim", name)
        _feed(h, "dim:size", str(len(group.dimensions[name])))
    entry = content.setdefault(path, {"attrs": {}, "vars": {}})
    entry["attrs"] = {name: group.getncattr(name) for name in group.ncattrs()}
    for name in sorted(group.variables):
        var = group.variables[name]
        var.set_auto_maskandscale(False)
        var.set_auto_chartostring(False)
        raw = np.asarray(var[...])
        _feed(h, "var", name)
        _feed(h, "var:dims", json.dumps(list(var.dimensions)))
        _feed(h, "var:dtype", str(var.dtype))
        _feed_array(h, "var:data", raw)
        _feed_attrs(h, var)
        # the checks need the values of a few index arrays only; the others keep their
        # dtype and shape in a view of one copied element (the data are let go)
        kept = raw
        if name not in _CHECKED_VALUES and raw.size:
            kept = np.broadcast_to(raw.ravel()[0], raw.shape)
        entry["vars"][name] = (tuple(var.dimensions), kept)
    for name in sorted(group.groups):
        _walk(group.groups[name], h, content, f"{path}{name}/")


def content_digest_of(path):
    """Hex SHA-256 of a netCDF file's content as :func:`write_state` defines it.

    Nothing else is checked.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import xarray as xr
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "plain.nc"
    >>> xr.Dataset({"a": ("x", [1.0, 2.0])}).to_netcdf(path, engine="netcdf4")
    >>> len(content_digest_of(path))
    64
    """
    nc = _open_image(path)
    try:
        return _digest(nc, {})
    finally:
        nc.close()


# ------------------------------------------------------------------------------ checking


def _not_readable(path, why):
    return ValueError(f"{path} is not a readable landlab_mdslide state file: {why}")


def _inconsistent(path, why):
    return ValueError(
        f"{path} is not a consistent landlab_mdslide state file "
        f"(damaged, edited, or written for another grid): {why}"
    )


def _open_image(path):
    """Open the file's bytes with netCDF4, in memory.

    The checks and the reading then see the very same bytes, and a damaged file that
    netCDF4 fails to open half-way (it then leaves the HDF5 file open) cannot poison a
    later open of the same file on disk.
    """
    path = pathlib.Path(path)
    if not path.exists():
        raise FileNotFoundError(f"no state file at {path}")
    if path.is_dir():
        raise _not_readable(path, "it is a directory")
    data = path.read_bytes()
    if not data:
        raise _not_readable(path, "the file is empty")
    try:
        return netCDF4.Dataset(path.name, "r", memory=data)
    except Exception as err:  # OSError, RuntimeError, ... from netCDF4 / HDF5
        raise _unreadable(path, err) from err


def _unreadable(path, err):
    return _not_readable(
        path,
        f"netCDF/HDF5 cannot read it, it is damaged or not netCDF-4 ({type(err).__name__}: {err})",
    )


def _verify(path, nc):
    """Checksum, version and layout of the open state file ``nc``; its checksum."""
    content = {}
    try:
        root = nc.ncattrs()
        if "grid" not in nc.groups or "component" not in nc.groups:
            raise _not_readable(
                path,
                "it has no groups 'grid' and 'component' (it was not "
                "written by MDShallowLandslider.save)",
            )
        if FORMAT_ATTR not in root or CHECKSUM_ATTR not in root:
            raise _not_readable(
                path,
                f"it has no checksum (root attributes {FORMAT_ATTR!r}, "
                f"{CHECKSUM_ATTR!r}): written by an older "
                "landlab_mdslide or by another program, it cannot be "
                "verified; save it again",
            )
        stored = nc.getncattr(CHECKSUM_ATTR)
        computed = _digest(nc, content)
    except ValueError:
        raise
    except Exception as err:  # a damaged variable or attribute
        raise _unreadable(path, err) from err
    if str(stored) != computed:
        raise ValueError(
            f"{path} is damaged or was modified after it was written: the "
            f"checksum of its content ({computed[:16]}...) does not match the "
            f"stored one ({str(stored)[:16]}...)"
        )
    version = content["/"]["attrs"][FORMAT_ATTR]
    if np.ndim(version) or int(version) not in READABLE_VERSIONS:
        raise _not_readable(
            path,
            f"layout version {version!r}; this landlab_mdslide reads versions "
            f"{', '.join(map(str, READABLE_VERSIONS))}",
        )
    _check_layout(path, content)
    return computed


def verify_state_file(path):
    """Check ``path`` is an intact, consistent state file; return its checksum.

    Raises
    ------
    FileNotFoundError
        No file at ``path``.
    ValueError
        Not a readable state file (not netCDF-4, damaged structure, no state groups), its
        checksum does not match its content (damaged or modified after it was written), or
        its content does not fit its own grid (array lengths, node indices, windows).
    """
    nc = _open_image(path)
    try:
        return _verify(path, nc)
    finally:
        nc.close()


def _attr(path, content, group, name):
    attrs = content[group]["attrs"]
    if name not in attrs:
        raise _inconsistent(path, f"group {group.strip('/')!r} has no attribute {name!r}")
    return attrs[name]


def _var(path, content, group, name, dims=None):
    variables = content[group]["vars"]
    if name not in variables:
        raise _inconsistent(path, f"group {group.strip('/')!r} has no variable {name!r}")
    got_dims, values = variables[name]
    if dims is not None and got_dims != dims:
        raise _inconsistent(
            path, f"{group.strip('/')}/{name} has dimensions {got_dims}, expected {dims}"
        )
    return values


def _numbers(path, where, value, count=None, integer=False):
    values = np.atleast_1d(np.asarray(value))
    if (
        values.dtype.kind not in "iuf"
        or (count is not None and values.size != count)
        or not np.isfinite(values.astype(float)).all()
        or (integer and not (values == np.round(values)).all())
    ):
        raise _inconsistent(
            path,
            f"{where} = {value!r} is not "
            f"{'integer' if integer else 'finite'} "
            f"{'number' if count in (None, 1) else f'x{count}'}",
        )
    return values


def _node_indices(path, where, values, n_nodes):
    values = np.asarray(values)
    if values.size == 0:
        return
    if values.dtype.kind not in "iu":
        raise _inconsistent(path, f"{where} holds {values.dtype} values, not node indices")
    if values.min() < 0 or values.max() >= n_nodes:
        raise _inconsistent(
            path,
            f"{where} holds node indices from {int(values.min())} to "
            f"{int(values.max())}, but the grid has {n_nodes} nodes",
        )


def _check_layout(path, content):
    """Everything :func:`read_state` relies on, checked against the saved grid."""
    shape = _numbers(
        path,
        "grid attribute shape",
        _attr(path, content, "/grid/", "shape"),
        count=2,
        integer=True,
    ).astype(int)
    if (shape < 1).any():
        raise _inconsistent(path, f"grid shape {tuple(shape)}")
    for name in ("dx", "dy"):
        if (
            _numbers(
                path, f"grid attribute {name}", _attr(path, content, "/grid/", name), count=1
            )[0]
            <= 0
        ):
            raise _inconsistent(path, f"grid spacing {name} <= 0")
    _numbers(
        path,
        "grid attribute xy_of_lower_left",
        _attr(path, content, "/grid/", "xy_of_lower_left"),
        count=2,
    )
    n_nodes = int(shape[0] * shape[1])
    for group in ("/grid/", "/component/"):
        for name, (dims, values) in content[group]["vars"].items():
            if "node" in dims and (dims != ("node",) or values.shape != (n_nodes,)):
                raise _inconsistent(
                    path,
                    f"{group.strip('/')}/{name} has shape "
                    f"{values.shape} on {dims}, but the grid "
                    f"{tuple(shape)} has {n_nodes} nodes",
                )
    for name in content["/grid/"]["vars"]:
        _var(path, content, "/grid/", name, ("node",))
    for name, (_, values) in content.get("/at_grid/", {"vars": {}})["vars"].items():
        if values.dtype.kind not in "biuf":
            raise _inconsistent(path, f"at_grid/{name} holds {values.dtype} values, not numbers")
    status = _var(path, content, "/grid/", "status_at_node", ("node",))
    if not np.isin(status, _NODE_STATUSES).all():
        raise _inconsistent(path, "grid/status_at_node holds values that are no node status")
    for name in (*_LEDGER_ARRAYS, *_WATER_ARRAYS, "released"):
        _var(path, content, "/component/", name, ("node",))
    for name in _COMPONENT_ATTRS:
        _attr(path, content, "/component/", name)
    try:
        options = json.loads(str(_attr(path, content, "/component/", "options")))
    except json.JSONDecodeError as err:
        raise _inconsistent(path, f"component options are not JSON ({err})") from err
    if not isinstance(options, dict):
        raise _inconsistent(path, "component options are not a mapping")
    n_patches = int(
        _numbers(
            path,
            "component attribute n_patches",
            _attr(path, content, "/component/", "n_patches"),
            count=1,
            integer=True,
        )[0]
    )
    groups = {g.strip("/") for g in content if g.startswith("/patch_")}
    expected = {f"patch_{k}" for k in range(n_patches)}
    if groups != expected:
        raise _inconsistent(
            path, f"n_patches = {n_patches} but the patch groups are {sorted(groups)}"
        )
    for k in range(n_patches):
        _check_patch(path, content, f"/patch_{k}/", shape)


def _check_patch(path, content, group, shape):
    n_nodes = int(shape[0] * shape[1])
    name_of = group.strip("/")
    for name in _PATCH_ATTRS:
        _attr(path, content, group, name)
    arrays = {
        name: _var(path, content, group, f"patch_{name}", ("patch_block",))
        for name in _PATCH_ARRAYS
    }
    gone = {
        name: _var(path, content, group, f"patch_{name}", ("gone_block",)) for name in _GONE_ARRAYS
    }
    n_blocks = _var(path, content, group, "x").shape[-1]
    for name, values in arrays.items():
        if values.shape != (n_blocks,):
            raise _inconsistent(
                path, f"{name_of}/patch_{name} has {values.shape} values for {n_blocks} blocks"
            )
    _node_indices(path, f"{name_of}/patch_origin", arrays["origin"], n_nodes)
    _node_indices(path, f"{name_of}/patch_gone_origin", gone["gone_origin"], n_nodes)
    for name in ("confined_for_s", "confined_path_m"):
        _numbers(path, f"{name_of} attribute {name}", _attr(path, content, group, name), count=1)
    visited = _var(path, content, group, "patch_visited_nodes", ("visited_node",))
    _node_indices(path, f"{name_of}/patch_visited_nodes", visited, n_nodes)
    c0, c1, r0, r1 = _numbers(
        path,
        f"{name_of} attribute window",
        _attr(path, content, group, "window"),
        count=4,
        integer=True,
    ).astype(int)
    rows, cols = int(shape[0]), int(shape[1])
    if not (-1 <= c0 < c1 <= cols + 1 and -1 <= r0 < r1 <= rows + 1):
        raise _inconsistent(
            path,
            f"{name_of} window {(c0, c1, r0, r1)} (columns, rows) "
            f"lies off the grid of {rows} x {cols} nodes",
        )
    layers = _var(path, content, group, "surface_layers")
    if layers.ndim != 3 or layers.shape[1:] != (c1 - c0, r1 - r0):
        raise _inconsistent(
            path,
            f"{name_of}/surface_layers has shape {layers.shape}, its "
            f"window {(c0, c1, r0, r1)} needs zones "
            f"{(c1 - c0, r1 - r0)}",
        )


# ------------------------------------------------------------------------------- reading


def read_state(cls, path):
    """Rebuild a component of class ``cls`` on a new grid, as :func:`write_state` saved it.

    The file is read once, checked (:func:`verify_state_file`: checksum, then the layout
    against the saved grid) and only then built from those same bytes: a damaged, modified
    or inconsistent file raises :class:`ValueError` naming it, a missing one
    :class:`FileNotFoundError`.
    """
    nc = _open_image(path)
    try:
        _verify(path, nc)
        return _build(cls, nc)
    finally:
        nc.close()


def _open_group(nc, group):
    # not closed: closing it would close ``nc`` (the caller does, once)
    return xr.open_dataset(xr.backends.NetCDF4DataStore(nc.groups[group])).load()


def _build(cls, nc):
    g = _open_group(nc, "grid")
    grid = RasterModelGrid(
        tuple(int(v) for v in g.attrs["shape"]),
        xy_spacing=(float(g.attrs["dx"]), float(g.attrs["dy"])),
        xy_of_lower_left=tuple(float(v) for v in g.attrs["xy_of_lower_left"]),
    )
    grid.status_at_node[:] = g["status_at_node"].values
    for name in g.data_vars:
        if name == "status_at_node":
            continue
        # a copy: add_field keeps the array it is given, and the constructor writes some
        # fields in place (the factor of safety), which would overwrite the saved values
        grid.add_field(name, _restored(g[name]), at="node", clobber=True)
    if "at_grid" in nc.groups:
        for name, var in _open_group(nc, "at_grid").data_vars.items():
            grid.add_field(name, _restored(var), at="grid")
    c = _open_group(nc, "component")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # it warned when it was made
        component = cls(grid, **json.loads(c.attrs["options"]))
    _restore_component_state(component.state, c)
    component.state.patches = [
        _patch_of(_open_group(nc, f"patch_{k}")) for k in range(int(c.attrs["n_patches"]))
    ]
    # the fields are the saved ones, not recomputed by the constructor
    for name in g.data_vars:
        if name != "status_at_node":
            grid.at_node[name][:] = _restored(g[name])
    return component


def _restore_component_state(state, c):
    """Set ``state`` (a :class:`~.grid.state.SliderState`) from the group ``component``."""
    ledger = state.ledger
    for name in _LEDGER_ARRAYS:
        setattr(ledger, name, c[name].values.copy())
    for name in _WATER_ARRAYS:
        setattr(state, name, c[name].values.copy())
    state.water_balance = sw.WaterBalance(**json.loads(c.attrs["water_balance"]))
    state.warned = set(json.loads(c.attrs["warned"]))
    state.released = c["released"].values.astype(bool)
    if "infiltration_last" in c:
        state.infiltration_last = c["infiltration_last"].values.copy()
    state.time_s = float(c.attrs["time_s"])
    state.md_dt_s = float(c.attrs["md_dt_s"])
    ledger.exported_dissolved_m3 = float(c.attrs["exported_dissolved_m3"])
    ledger.entrained_m3 = float(c.attrs["entrained_m3"])
    ledger.unbooked_m3 = float(c.attrs["unbooked_m3"])
    state.sources_done = bool(c.attrs["sources_done"])
    state.n_patches_made = int(c.attrs["n_patches_made"])


def _patch_of(p):
    """Rebuild a :class:`~.patches.Patch` from its group ``p``."""
    frame = cp.PlaneFrame(*(float(p.attrs[f"frame_{n}"]) for n in _FRAME))
    arrays = {name: p[f"patch_{name}"].values.copy() for name in _PATCH_ARRAYS + _GONE_ARRAYS}
    return Patch(
        frame=frame,
        model=BlockModel.from_state(p),
        window=tuple(int(v) for v in p.attrs["window"]),
        start_s=float(p.attrs["start_s"]),
        md_dt_s=float(p.attrs["md_dt_s"]),
        had_motion=bool(p.attrs["had_motion"]),
        slow_for_s=float(p.attrs["slow_for_s"]),
        looked_at_s=(None if np.isnan(p.attrs["looked_at_s"]) else float(p.attrs["looked_at_s"])),
        visited_nodes=p["patch_visited_nodes"].values.astype(np.int64),
        confined_for_s=float(p.attrs["confined_for_s"]),
        confined_path_m=float(p.attrs["confined_path_m"]),
        **arrays,
    )
