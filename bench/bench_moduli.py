"""Benchmark of the exact moduli G'(gamma), G''(gamma): speed and accuracy, beside the numerical reference.

Regenerate docs/performance_moduli.md with:

    python bench/bench_moduli.py --write docs/performance_moduli.md

Columns: float64 amplitudes per second (vectorised, log-spaced gamma/U_Y in
1e-6..1e8), the largest float64 relative error of G' and G'' against the mp
context at 50 digits (on 9 amplitudes in that range), milliseconds per
amplitude at 30 digits, and -- when vep_exact.reference is present -- the
ODE reference (moduli_reference, rtol=1e-10): its relative error against
mp 50 digits and its time per amplitude.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time

import numpy as np

sys.path.insert(0, __import__("os").path.join(__import__("os").path.dirname(__file__), ".."))

from vep_exact.material import Material  # noqa: E402
from vep_exact.oscillation import moduli  # noqa: E402
from vep_exact.yielding import Heaviside, Linear, PowerLaw, Sin2  # noqa: E402

CASES = [
    ("heaviside U_Y=1", Heaviside(1.0), 1_000_000),
    ("linear U_Y=1 U_y=0.5", Linear(1.0, 0.5), 20_000),
    ("linear U_Y=1 U_y=0", Linear(1.0, 0.0), 20_000),
    ("power n=2", PowerLaw(1.0, 2), 20_000),
    ("sin2", Sin2(1.0), 20_000),
    ("power n=1.5", PowerLaw(1.0, 1.5), 5_000),
]
ACC_GAMMAS = [1e-6, 1e-3, 0.3, 0.99, 1.01, 3.0, 100.0, 1e4, 1e8]


def rel(a, b):
    b = float(b)
    return abs(float(a) - b) / abs(b) if b != 0 else abs(float(a))


def bench_case(name, yf, n, quick=False):
    mat = Material(1.0, 0.0, yf)
    g = np.logspace(-6, 8, n)
    moduli(mat, g[:100])
    reps = 3
    t = time.perf_counter()
    for _ in range(reps):
        moduli(mat, g)
    rate = reps * n / (time.perf_counter() - t)
    slow = yf.kind == "power" and yf.n not in (1.0, 2.0)
    acc_g = ACC_GAMMAS if not slow else [1e-3, 1.01, 1e4]
    r = moduli(mat, np.array(acc_g))
    err = 0.0
    ref = []
    for gi, s, l in zip(acc_g, r.storage, r.loss):
        m50 = moduli(mat, repr(gi), dps=50 if not slow else 30)
        err = max(err, rel(s, m50.storage), rel(l, m50.loss) if float(m50.loss) else 0.0)
        ref.append(m50)
    mp_g = ["0.5", "3", "1e4"]
    t = time.perf_counter()
    for gi in mp_g:
        moduli(mat, gi, dps=30)
    ms30 = (time.perf_counter() - t) / len(mp_g) * 1e3
    ref_col = None
    try:
        from vep_exact.reference import moduli_reference
    except ImportError:
        moduli_reference = None
    if moduli_reference is not None and not quick:
        errs, times = [], []
        for gi in [0.5, 3.0]:
            exact = moduli(mat, repr(gi), dps=50 if not slow else 30)
            t = time.perf_counter()
            G1, G2, _ = moduli_reference(mat, gi, 1.0, rtol=1e-10)
            times.append(time.perf_counter() - t)
            errs.append(max(rel(G1, exact.storage), rel(G2, exact.loss) if float(exact.loss) else 0.0))
        ref_col = (max(errs), 1e3 * sum(times) / len(times))
    return name, rate, err, ms30, ref_col, slow


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", default=None, help="write the markdown table to this file")
    ap.add_argument("--quick", action="store_true", help="skip the ODE reference")
    args = ap.parse_args(argv)
    rows = [bench_case(*c, quick=args.quick) for c in CASES]
    lines = [
        "# Performance of the exact moduli G', G''",
        "",
        "Regenerate: `python bench/bench_moduli.py --write docs/performance_moduli.md`",
        f"(machine: {platform.machine()}, {platform.python_version()}, numpy {np.__version__}; 2 cores shared).",
        "",
        "| yield function | float64 amplitudes/s | float64 max rel. error vs mp 50 digits | mp 30 digits ms/amplitude |"
        " reference (ODE, rtol 1e-10) max rel. error | reference ms/amplitude |",
        "|---|---|---|---|---|---|",
    ]
    for name, rate, err, ms30, ref, slow in rows:
        refe = f"{ref[0]:.1e}" if ref else "—"
        reft = f"{ref[1]:.0f}" if ref else "—"
        note = " (vs mp 30, 3 amplitudes)" if slow else ""
        lines.append(f"| {name} | {rate:.3g} | {err:.1e}{note} | {ms30:.1f} | {refe} | {reft} |")
    lines += [
        "",
        "Targets: Heaviside float64 >= 1e7/s; other built-ins >= 1e5/s; 30 digits < 50 ms per amplitude;",
        "float64 relative error <= 1e-13 for gamma/U_Y in 1e-6..1e8.  Rows that miss a target are stated in",
        "docs and in the module docstring of vep_exact.oscillation (mp general-n power law is slow: its",
        "plastic strain phi needs a series per node).",
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.write:
        with open(args.write, "w") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
