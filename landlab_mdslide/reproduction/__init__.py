"""Regenerate ``docs/reproduction.md``: the paper's experiments as ensembles with intervals.

``mdslide reproduce --out docs/reproduction`` (or :func:`reproduce`) runs the 60 x 20 lattice
of the paper preset at the paper's three viscosities, each as an ensemble of seeds through
:func:`~landlab_mdslide.ensemble.run_ensemble` (on Dask when a client is given), measures what
the paper measures on a window of the paper's time scale after the first trigger, and writes
the figures, the numbers (``numbers.json``) and the report. It also runs the two readings of
the paper's viscosity and the two bond rules. Same seeds, same numbers.

The modules, in the order :func:`reproduce` uses them: ``experiment`` (the paper's values,
the ensembles and :func:`paper_member`), ``measure`` (each member's numbers, the ensembles'
intervals, :func:`summarise`), ``figures`` (the PNG files) and ``report`` (the Markdown,
:func:`render_report`). Every public name is importable from here.
"""

from __future__ import annotations

import json
import pathlib

import numpy as np

from .experiment import (
    BOND_RULES,
    CHUNK,
    KE_DEFINITIONS,
    KE_NOISE_FLOOR,
    PAPER_KE_LAW,
    PAPER_TABLE1,
    PAPER_TABLE2,
    PRE_STEPS,
    READINGS,
    SEEDS,
    VISCOSITIES,
    WINDOW_STEPS,
    WINDOWS,
    paper_member,
    run_ensembles,
)
from .measure import _drag_margin, _fukuzono, interval, summarise
from .report import REPORT, render_report

__all__ = [
    "BOND_RULES",
    "CHUNK",
    "KE_DEFINITIONS",
    "KE_NOISE_FLOOR",
    "PAPER_KE_LAW",
    "PAPER_TABLE1",
    "PAPER_TABLE2",
    "PRE_STEPS",
    "READINGS",
    "REPORT",
    "SEEDS",
    "VISCOSITIES",
    "WINDOWS",
    "WINDOW_STEPS",
    "interval",
    "paper_member",
    "render_report",
    "reproduce",
    "run_ensembles",
    "summarise",
]


def reproduce(out="docs/reproduction", report=None, seeds=SEEDS, client=None):
    """Run the ensembles, write the figures and ``numbers.json`` into ``out``, and the report.

    The report goes to ``report`` (default ``<out>.md``). Returns the report's path.

    Parameters
    ----------
    out : str or path
        Folder of the figures and of ``numbers.json``.
    report : str or path, optional
        The Markdown report (default ``<out>.md``).
    seeds : sequence of int
        The seeds of every ensemble (default :data:`SEEDS`, 10).
    client : dask.distributed.Client or str, optional
        Run the members as Dask tasks (same numbers).

    Examples
    --------
    About two minutes on this project's 2-core machine; ``tests/test_reproduction.py`` runs
    it and checks the committed report's numbers within tolerances.

    >>> reproduce("docs/reproduction")  # doctest: +SKIP
    PosixPath('docs/reproduction.md')
    """
    from .figures import draw_figures  # matplotlib only when the figures are drawn

    seeds = tuple(int(s) for s in seeds)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report = pathlib.Path(report) if report else out.with_suffix(".md")
    runs = run_ensembles(seeds, client)
    table = summarise(runs)
    with np.errstate(all="ignore"):  # curves of laws that do not fit may be NaN: not errors
        fukuzono = _fukuzono(runs["force", "rest", 0.0][0])
        draw_figures(runs, table, fukuzono, out)
    t_obs, window, forecast, linear = fukuzono[2:]
    drag = _drag_margin(runs["force", "rest", 0.05][0])
    numbers = {
        "seeds": list(seeds),
        "window_steps": WINDOW_STEPS,
        "windows": list(WINDOWS),
        "cases": table,
        "drag": drag,
        "fukuzono": {
            "t_obs": t_obs,
            "window": list(window),
            "alpha": forecast.alpha,
            "t_failure": forecast.t_failure,
            "t_failure_linear": linear.t_failure,
        },
    }
    (out / "numbers.json").write_text(json.dumps(numbers, indent=1, default=float) + "\n")
    report.write_text(render_report(json.loads((out / "numbers.json").read_text()), out, report))
    return report
