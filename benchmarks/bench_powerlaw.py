"""Maximum-likelihood power laws: ``analysis.fit_power_law`` beside the ``powerlaw`` package.

    python benchmarks/bench_powerlaw.py [--json out.json]

For each case (3,000 samples of an exponent 1.5 or 2.5, continuous or discrete, drawn by
``sample_power_law``, seed 3) both fit the exponent and ``x_min`` (KS distance) with no
bootstrap; each time is the median of 3 runs. The ``powerlaw`` package (Alstott et al. 2014)
comes with the test extra, where it is the oracle of ``tests/test_powerlaw.py``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
import warnings

import powerlaw

from landlab_mdslide.analysis.powerlaw import fit_power_law, sample_power_law

CASES = [(alpha, discrete) for discrete in (False, True) for alpha in (1.5, 2.5)]


def median_time(fit, args, repeat):
    seconds, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fit(*args)
        seconds.append(time.perf_counter() - start)
    return statistics.median(seconds), result


def ours(x, discrete):
    return fit_power_law(x, discrete=discrete, n_bootstrap=0)


def theirs(x, discrete):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit = powerlaw.Fit(x, discrete=discrete, verbose=False)
        return float(fit.alpha), float(fit.xmin)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    rows = []
    print(
        f"{'case':<22}{'ours alpha':>11}{'x_min':>9}{'s':>8}{'powerlaw':>10}{'x_min':>9}{'s':>8}"
    )
    for alpha, discrete in CASES:
        x = sample_power_law(alpha, 3000, discrete=discrete, seed=3)
        t_ours, mine = median_time(ours, (x, discrete), args.repeat)
        t_theirs, (a_theirs, xmin_theirs) = median_time(theirs, (x, discrete), args.repeat)
        name = f"alpha {alpha}, {'discrete' if discrete else 'continuous'}"
        print(
            f"{name:<22}{-mine.exponent:>11.4f}{mine.xmin:>9.4g}{t_ours:>8.3f}"
            f"{a_theirs:>10.4f}{xmin_theirs:>9.4g}{t_theirs:>8.3f}"
        )
        rows.append(
            dict(alpha=alpha, discrete=discrete, ours_alpha=-mine.exponent, ours_xmin=mine.xmin,
                 ours_s=t_ours, powerlaw_alpha=a_theirs, powerlaw_xmin=xmin_theirs,
                 powerlaw_s=t_theirs)
        )  # fmt: skip
    if args.json:
        with open(args.json, "w") as out:
            json.dump(rows, out, indent=2)


if __name__ == "__main__":
    main()
