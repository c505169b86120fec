"""Coverage of the 95 % intervals of fits of every protocol with 1 % noise: profile likelihood and covariance.

Run from the repository root:

    python bench/bench_fit_protocol_coverage.py                        # 100 repetitions, writes docs/fitting_coverage_protocols.md
    python bench/bench_fit_protocol_coverage.py --count 3 --no-write   # a check that it runs (prints only)

The noise-free data of each protocol are the 30-digit forward solutions of tests/fit_data.py (the true
material mu = 100 Pa, eta = 5 Pa s, U_Y = 0.1, U_y = 0.03 for the linear family, made by the library's
dimensional calls, not by the fit's unit-material route).  Each repetition adds independent Gaussian
noise of standard deviation 1 % of the data set's RMS to the observed column (for a sweep: G' and G''
times exp(0.01 N(0, 1))), seed = the repetition number, fits all parameters from the crude start
(vep_exact.fitting.fit_measurements), and counts for each parameter whether the truth lies in the
95 % profile-likelihood interval (vep_exact.fitting.profile_likelihood) and in value +/- 1.96 stderr.
With 100 repetitions a true coverage of 95 % gives counts in [90, 99] with probability 0.98.
The flow curve identifies mu U_Y and eta only; it is left out (its eta interval is a straight line's).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time

import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "tests"))

from fit_data import MAKERS, kind_of, truth  # noqa: E402
from vep_exact.errors import VepError  # noqa: E402
from vep_exact.fitting import fit_measurements, profile_likelihood  # noqa: E402
from vep_exact.fitting.protocols import OBSERVED  # noqa: E402
from vep_exact.measurement import Measurement  # noqa: E402

PROTOCOLS = ("creep", "recovery", "startup", "sweep", "waveform")


def noisy(m, rng, level):
    cols = dict(m.columns)
    for c in OBSERVED[m.protocol]:
        y = cols[c]
        if m.protocol == "sweep":
            cols[c] = y * np.exp(level * rng.standard_normal(y.size))
        else:
            cols[c] = y + level * np.sqrt(np.mean(y ** 2)) * rng.standard_normal(y.size)
    return Measurement(m.protocol, cols, m.conditions, m.source, m.lines, m.notes)


def run(protocol, family, count, level):
    clean = MAKERS[protocol](family)
    p = truth(family)
    hits = {m: {k: 0 for k in p} for m in ("profile", "covariance")}
    failed = 0
    t0 = time.perf_counter()
    for rep in range(count):
        rng = np.random.default_rng(rep)
        try:
            f = fit_measurements([noisy(clean, rng, level)], kind_of(family))
            prof = profile_likelihood(f)
        except (VepError, ArithmeticError) as exc:
            failed += 1
            print(f"  {protocol} {family} rep {rep}: {exc}", file=sys.stderr)
            continue
        for k, (lo, hi) in prof.intervals().items():
            hits["profile"][k] += lo < p[k] < hi
        for k in p:
            s = f.stderr[k]
            hits["covariance"][k] += f.params[k] - 1.96 * s < p[k] < f.params[k] + 1.96 * s
    return hits, failed, time.perf_counter() - t0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--noise", type=float, default=0.01)
    ap.add_argument("--families", default="heaviside,linear")
    ap.add_argument("--protocols", default=",".join(PROTOCOLS))
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    lines = ["# Coverage of the 95 % intervals of fits of every protocol", "",
             f"Written by `python bench/bench_fit_protocol_coverage.py --count {args.count}` "
             f"({platform.machine()}, Python {platform.python_version()}, load average "
             f"{os.getloadavg()[0]:.1f}); {args.count} seeded repetitions, {args.noise:.0%} noise; the method is "
             "described in the script's docstring. Each cell: repetitions whose interval holds the truth.", "",
             "| protocol | family | parameter | profile | covariance | failed fits | time |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for fam in args.families.split(","):
        for proto in args.protocols.split(","):
            hits, failed, dt = run(proto, fam, args.count, args.noise)
            for k in hits["profile"]:
                row = (f"| {proto} | {fam} | {k} | {hits['profile'][k]}/{args.count} | "
                       f"{hits['covariance'][k]}/{args.count} | {failed} | {dt:.0f} s |")
                lines.append(row)
                print(row, flush=True)
    text = "\n".join(lines) + "\n"
    if not args.no_write:
        from vep_exact.outputs import write_text

        write_text(os.path.join(ROOT, "docs", "fitting_coverage_protocols.md"), text)
    print(text)


if __name__ == "__main__":
    main()
