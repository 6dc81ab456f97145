"""Ensembles of block-model runs, serial or on a Dask cluster (``dask.distributed``).

Every member is a pure task: its parameters and seed in, its Dataset out, so Dask may retry it
or run it again on another worker after a worker is lost, and the ensemble is the same bits as
the serial runs. See ``docs/scale-out.md``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import xarray as xr

from .md import BlockModel, Parameters

#: How often Dask may retry a member whose task raised (a lost worker is handled by the
#: scheduler itself, which reruns the task elsewhere).
RETRIES = 3


def run_member(params, seed, nx, ny, n_steps, record_every):
    """One member: ``BlockModel.lattice(nx, ny, params, seed).run(n_steps, record_every)``.

    Examples
    --------
    >>> from landlab_mdslide.md import PAPER
    >>> dict(run_member(PAPER, 3, 4, 2, 20, 10).sizes)
    {'time': 2, 'block': 8}
    """
    return BlockModel.lattice(nx, ny, params, seed=seed).run(n_steps, record_every=record_every)


def _member_list(params, seeds):
    seeds = [int(s) for s in np.atleast_1d(seeds)]
    if isinstance(params, Parameters):
        params = [params] * len(seeds)
    params = list(params)
    if not all(isinstance(p, Parameters) for p in params):
        raise ValueError("params must be a Parameters or a list of Parameters")
    if len(params) != len(seeds):
        raise ValueError(
            f"got {len(params)} parameter sets for {len(seeds)} seeds; give one "
            "Parameters or one per seed"
        )
    if not seeds:
        raise ValueError("an ensemble needs at least one seed")
    return params, seeds


def _client(client):
    """``(client, close_after)`` from None, a Client, or a scheduler address."""
    if client is None or not isinstance(client, str):
        return client, False
    try:
        from dask.distributed import Client
    except ImportError as err:  # pragma: no cover - the extra is not installed
        raise ImportError(
            "a scheduler address needs dask.distributed: "
            "pip install 'landlab_mdslide[distributed]'"
        ) from err
    return Client(client), True


def run_ensemble(
    params, seeds, *, nx, ny, n_steps, record_every=1, client=None, member=run_member
):
    """Run one block model per seed, serially or on Dask, and gather one Dataset.

    Parameters
    ----------
    params : Parameters or list of Parameters
        One set for every member, or one per member.
    seeds : sequence of int
        One member per seed (the lattice masses and the rough surface).
    nx, ny, n_steps, record_every : int
        Lattice size and run length, as :meth:`BlockModel.lattice` and :meth:`BlockModel.run`.
    client : None, dask.distributed.Client or str
        None runs serially here; a Client (e.g. on a ``LocalCluster``) or a scheduler address
        (``"tcp://host:8786"``) runs the members as Dask tasks, retried on failure.
    member : callable
        ``member(params, seed, nx, ny, n_steps, record_every) -> Dataset``, a module-level
        function (Dask sends it by reference): default :func:`run_member`; the paper's
        report uses :func:`landlab_mdslide.reproduction.paper_member`, which keeps scalar
        series only.

    Returns
    -------
    xarray.Dataset
        The members' records stacked along a new ``member`` dimension, with each member's
        ``seed`` and parameters as ``member`` coordinates; bit for bit the serial runs.

    Examples
    --------
    >>> from landlab_mdslide.md import Parameters
    >>> ens = run_ensemble([Parameters(viscosity=v) for v in (0.05, 0.0)], [1, 1],
    ...                    nx=8, ny=4, n_steps=200, record_every=100)
    >>> ens.sizes["member"], ens.viscosity.values.tolist()
    (2, [0.05, 0.0])
    """
    params, seeds = _member_list(params, seeds)
    args = dict(nx=nx, ny=ny, n_steps=n_steps, record_every=record_every)
    client, close = _client(client)
    try:
        if client is None:
            members = [member(p, s, **args) for p, s in zip(params, seeds, strict=True)]
        else:
            futures = [
                client.submit(
                    member,
                    p,
                    s,
                    **args,
                    retries=RETRIES,
                    pure=True,
                    key=f"mdslide-{member.__name__}-{k}-{s}-{hash(p) & 0xFFFFFFFF:x}",
                )
                for k, (p, s) in enumerate(zip(params, seeds, strict=True))
            ]
            members = client.gather(futures)
    finally:
        if close:
            client.close()
    return stack_members(members, params, seeds)


def stack_members(members, params, seeds):
    """Stack member Datasets along ``member``, parameters and seed as coordinates.

    Examples
    --------
    >>> from landlab_mdslide.md import PAPER
    >>> members = [run_member(PAPER, s, 4, 2, 20, 10) for s in (0, 1)]
    >>> ens = stack_members(members, [PAPER, PAPER], [0, 1])
    >>> dict(ens.sizes), ens.seed.values.tolist()
    ({'member': 2, 'time': 2, 'block': 8}, [0, 1])

    Members recorded at other times (another ``dt``) keep their own: ``time`` is then a
    plain record axis and ``member_time`` (member, time) holds each member's model times.

    >>> other = run_member(PAPER.replace(dt=0.005), 0, 4, 2, 20, 10)
    >>> ens = stack_members([members[0], other], [PAPER, PAPER.replace(dt=0.005)], [0, 0])
    >>> ens.member_time.values.tolist()
    [[0.1, 0.2], [0.05, 0.1]]
    """
    times = [m["time"] for m in members if "time" in m.coords]
    if len(times) not in (0, len(members)) or any(t.shape != times[0].shape for t in times):
        raise ValueError(
            "stack_members: the members' records do not line up (record counts "
            f"{sorted({t.size for t in times})} among {len(members)} members with a time "
            "axis); run them with the same n_steps and record_every"
        )
    own_times = any(not np.array_equal(t.values, times[0].values) for t in times)
    if own_times:  # one time axis would give every member the first member's times
        members = [m.drop_vars("time") for m in members]
    ens = xr.concat(
        members,
        dim="member",
        coords="minimal",
        compat="override",
        combine_attrs="drop_conflicts",
        join="override",
    )
    coords = {
        "member": ("member", np.arange(len(members))),
        "seed": ("member", np.asarray(seeds, dtype=np.int64)),
    }
    for f in dataclasses.fields(Parameters):
        coords[f.name] = ("member", np.array([getattr(p, f.name) for p in params]))
    if own_times:
        coords["member_time"] = (("member", "time"), np.stack([t.values for t in times]))
    ens = ens.assign_coords(coords)
    if own_times:
        ens["member_time"].attrs = dict(times[0].attrs)
    for name in ("seed", *[f.name for f in dataclasses.fields(Parameters)]):
        ens.attrs.pop(name, None)
    return ens
