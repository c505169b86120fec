"""Benchmark: least-squares fit of a 50-point amplitude sweep in float64 (target < 5 s per fit).

Run from the repository root:

    python bench/bench_fit.py            # prints a table and writes docs/performance_fit.md
    python bench/bench_fit.py --no-write # prints only

Synthetic sweeps are made by the library (vep_exact.fitting.model_moduli) with
3 % multiplicative log-normal noise (seed 0), mu = 100 Pa, eta = 15 Pa s,
U_Y = 0.2, amplitudes 10^-2 .. 30 U_Y (50 points, log-spaced), omega = 1 rad/s.
Each fit is timed from the call to fit_sweep (recipe start included) to its return;
the best of ``--repeat`` runs is reported, together with the number of model
evaluations and the recovered parameters.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from vep_exact.fitting import fit_sweep, model_moduli  # noqa: E402

CASES = [
    ("heaviside", {}, {}, {}),
    ("linear", {"U_y": 0.1}, {}, {}),
    ("linear U_y fixed", {"U_y": 0.1}, {"U_y": 0.1}, {}),
    ("power n=2 fixed", {"n": 2.0}, {"n": 2.0}, {}),
    ("power n free", {"n": 2.0}, {}, {"n": 1.5}),
    ("sin2", {}, {}, {}),
]


def run(repeat=3, points=50):
    mu, eta, UY = 100.0, 15.0, 0.2
    g = UY * np.geomspace(1e-2, 30.0, points)
    rows = []
    for label, truth, fix, start_shape in CASES:
        kind = label.split()[0]
        gp, gpp = model_moduli(kind, mu, eta, UY, g, 1.0, **truth)
        rng = np.random.default_rng(0)
        gpn = gp * np.exp(0.03 * rng.standard_normal(points))
        gppn = gpp * np.exp(0.03 * rng.standard_normal(points))
        best = np.inf
        fit = None
        err = None
        for _ in range(repeat):
            t0 = time.perf_counter()
            try:
                fit = fit_sweep(g, gpn, gppn, yield_function=kind, fix=fix, **start_shape)
            except Exception as exc:  # report, do not hide
                err = f"{type(exc).__name__}: {exc}"
                break
            best = min(best, time.perf_counter() - t0)
        if err is not None:
            rows.append((label, None, None, err))
            continue
        pars = ", ".join(f"{k}={v:.4g}+/-{fit.stderr[k]:.2g}" for k, v in fit.params.items() if k in fit.free)
        rows.append((label, best, fit.nfev, pars))
    return rows


def engine_cost(points=50):
    from vep_exact.fitting import make_yield_function
    from vep_exact.material import Material
    from vep_exact.cycle_moduli import moduli

    x = np.geomspace(1e-2, 30.0, points)
    out = []
    for label, kind, kw in [("heaviside", "heaviside", {}), ("linear U_y/U_Y = 0.5", "linear", {"U_y": 0.5}),
                            ("power n = 2 (closed form)", "power", {"n": 2.0}),
                            ("power n = 1.885 (general n)", "power", {"n": 1.885}), ("sin2", "sin2", {})]:
        m = Material(1.0, 0.0, make_yield_function(kind, 1.0, **kw))
        best = np.inf
        for _ in range(3):
            t0 = time.perf_counter()
            moduli(m, x)
            best = min(best, time.perf_counter() - t0)
        out.append((label, best))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--points", type=int, default=50)
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args(argv)
    rows = run(a.repeat, a.points)
    lines = [
        "# Performance: fitting an amplitude sweep",
        "",
        f"Command: `python bench/bench_fit.py` (best of {a.repeat} runs; {a.points} points, float64, "
        "3 % noise, seed 0; target < 5 s per fit).",
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"{os.cpu_count()} CPUs; measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.",
        "",
        "| case | time (s) | residual evaluations (least_squares nfev; each Jacobian adds one model evaluation per nonlinear parameter) | fitted parameters (value +/- 1 sigma) |",
        "|---|---:|---:|---|",
    ]
    for label, t, nfev, pars in rows:
        if t is None:
            lines.append(f"| {label} | failed | - | {pars} |")
        else:
            lines.append(f"| {label} | {t:.3f} | {nfev} | {pars} |")
    lines += ["", "True values: mu = 100 Pa, eta = 15 Pa s, U_Y = 0.2, U_y = 0.1 (linear), n = 2 (power).", ""]
    lines += ["Cost of one evaluation of the exact moduli at the 50 amplitudes (vep_exact.cycle_moduli.moduli, "
              "float64, best of 3); a fit needs one per iteration plus one per nonlinear parameter "
              "(U_Y, U_y, n) for the Jacobian (mu and eta enter linearly and are differentiated analytically):", "",
              "| yield function | time per evaluation (s) |", "|---|---:|"]
    for label, t in engine_cost(a.points):
        lines.append(f"| {label} | {t:.4f} |")
    lines.append("")
    text = "\n".join(lines)
    print(text)
    if not a.no_write:
        out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "performance_fit.md")
        os.makedirs(os.path.dirname(out), exist_ok=True)
        with open(out, "w", encoding="utf-8") as fh:
            fh.write(text)
        print(f"written {os.path.normpath(out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
