"""Benchmark of the exact moduli G'(gamma), G''(gamma): speed and accuracy, beside the numerical reference.

Regenerate docs/performance_moduli.md with:

    python bench/bench_moduli.py --write docs/performance_moduli.md

Columns: float64 amplitudes per second (vectorised, log-spaced gamma/U_Y in
1e-6..1e8), for the exact computation of every amplitude ("direct") and for
the default sweep path (a verified interpolant in log amplitude); the largest
float64 relative error of G' and G'' against the mp context at 50 digits (9
amplitudes in that range); the first call and the mean warm call at 30 digits;
and -- when vep_exact.reference is present -- the ODE reference
(moduli_reference, rtol=1e-10): its relative error against mp 50 digits and
its time per amplitude, on the same machine in the same run.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time

import numpy as np

sys.path.insert(0, __import__("os").path.join(__import__("os").path.dirname(__file__), ".."))

from vep_exact.material import Material  # noqa: E402
from vep_exact.cycle_moduli import moduli  # noqa: E402
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2  # noqa: E402

CASES = [
    ("heaviside U_Y=1", Heaviside(1.0), 1_000_000),
    ("linear U_Y=1 U_y=0.5", Linear(1.0, 0.5), 20_000),
    ("linear U_Y=1 U_y=0", Linear(1.0, 0.0), 20_000),
    ("power n=2", PowerLaw(1.0, 2), 20_000),
    ("sin2", Sin2(1.0), 20_000),
    ("power n=1.5", PowerLaw(1.0, 1.5), 20_000),
    ("power n=0.5", PowerLaw(1.0, 0.5), 20_000),
    ("power n=7.3", PowerLaw(1.0, 7.3), 20_000),
    ("power n=0.05", PowerLaw(1.0, 0.05), 20_000),
    ("power n=100", PowerLaw(1.0, 100), 20_000),
]
ACC_GAMMAS = [1e-6, 1e-3, 0.3, 0.99, 1.01, 3.0, 100.0, 1e4, 1e8]
MP_GAMMAS = ["0.5", "3", "1e4"]


def rel(a, b):
    b = float(b)
    return abs(float(a) - b) / abs(b) if b != 0 else abs(float(a))


def _rate(mat, g, method, reps=3):
    """Steady-state amplitudes per second: one untimed call on the whole array first (it pays for the
    first touch of the result memory and for the cached per-material tables), then ``reps`` timed calls."""
    from vep_exact.amplitude_interpolant import _FITS

    moduli(mat, g, method=method)
    total = 0.0
    for _ in range(reps):
        _FITS.clear()   # the sweep's fit afresh in every call (the per-material tables stay cached)
        t = time.perf_counter()
        moduli(mat, g, method=method)
        total += time.perf_counter() - t
    return reps * len(g) / total


def bench_case(name, yf, n, quick=False):
    mat = Material(1.0, 0.0, yf)
    g = np.logspace(-6, 8, n)
    direct_rate = _rate(mat, g if n <= 20_000 else g, "direct")
    interp_rate = None if yf.kind == "heaviside" else _rate(mat, g, "auto")
    # accuracy: float64 (direct, and the sweep path on the same amplitudes) against mp at 50 digits
    r = moduli(mat, np.array(ACC_GAMMAS), method="direct")
    sweep = None if yf.kind == "heaviside" else moduli(mat, np.unique(np.concatenate([g, ACC_GAMMAS])))
    err = err_sweep = 0.0
    for gi, s, l in zip(ACC_GAMMAS, r.storage, r.loss):
        m50 = moduli(mat, repr(gi), dps=50)
        err = max(err, rel(s, m50.storage), rel(l, m50.loss) if float(m50.loss) else 0.0)
        if sweep is not None:
            k = int(np.searchsorted(sweep.gamma, gi))
            err_sweep = max(err_sweep, rel(sweep.storage[k], m50.storage),
                            rel(sweep.loss[k], m50.loss) if float(m50.loss) else 0.0)
    # 30 digits: the first call (builds per-material tables, e.g. the power law's Chebyshev series), then warm
    from vep_exact.families import power_strain as _ps

    _ps._cached.cache_clear()
    t = time.perf_counter()
    moduli(mat, "2", dps=30)
    cold30 = (time.perf_counter() - t) * 1e3
    t = time.perf_counter()
    for gi in MP_GAMMAS:
        moduli(mat, gi, dps=30)
    ms30 = (time.perf_counter() - t) / len(MP_GAMMAS) * 1e3
    ref_col = None
    try:
        from vep_exact.reference import moduli_reference
    except ImportError:
        moduli_reference = None
    if moduli_reference is not None and not quick:
        errs, times = [], []
        for gi in [0.5, 3.0]:
            exact = moduli(mat, repr(gi), dps=50)
            t = time.perf_counter()
            G1, G2, _ = moduli_reference(mat, gi, 1.0, rtol=1e-10)
            times.append(time.perf_counter() - t)
            # the reference's error is absolute (ODE tolerances): measure it against max(|G'|, |G''|), not
            # against a G'' that may be 1e-33 (steep power law at small amplitude)
            scale = max(abs(float(exact.storage)), abs(float(exact.loss)))
            errs.append(max(abs(float(G1) - float(exact.storage)), abs(float(G2) - float(exact.loss))) / scale)
        ref_col = (max(errs), 1e3 * sum(times) / len(times))
    return name, direct_rate, interp_rate, err, err_sweep, cold30, ms30, ref_col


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
        "| yield function | float64 direct amplitudes/s | float64 sweep (auto) amplitudes/s |"
        " float64 max rel. error vs mp 50 (direct / sweep) | mp 30 digits: first call ms | mp 30 digits ms/amplitude |"
        " reference (ODE, rtol 1e-10) max error / max(G', G'') | reference ms/amplitude |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, direct_rate, interp_rate, err, err_sweep, cold30, ms30, ref in rows:
        refe = f"{ref[0]:.1e}" if ref else "—"
        reft = f"{ref[1]:.0f}" if ref else "—"
        ir = f"{interp_rate:.3g}" if interp_rate else "(= direct)"
        es = f"{err_sweep:.1e}" if interp_rate else "—"
        lines.append(f"| {name} | {direct_rate:.3g} | {ir} | {err:.1e} / {es} | {cold30:.0f} | {ms30:.1f} | {refe} | {reft} |")
    lines += [
        "",
        "Amplitudes log-spaced in gamma/U_Y = 1e-6..1e8 (10^6 for Heaviside, 2e4 otherwise): one untimed call,",
        "then the mean of three timed calls.  The sweep path builds its interpolant afresh in every call (its store of fits is emptied before each; a second call of the same sweep reuses the fit: docs/performance.md).",
        "\"direct\": every amplitude by the exact computation (`moduli(..., method=\"direct\")`).  \"sweep\": the",
        "default for float64 sweeps of >= 2000 amplitudes, a Chebyshev interpolant in log amplitude built from",
        "exact values and checked at points it was not fitted to (vep_exact.amplitude_interpolant); its error",
        "column is measured on the same sweep with the nine accuracy amplitudes inserted.  mp columns: the",
        "first call at 30 digits includes per-material tables (the power law's Chebyshev series of phi at that",
        "precision, cached afterwards); then the mean over gamma = 0.5, 3, 1e4.",
        "",
        "Targets: Heaviside float64 >= 1e7/s; other built-ins >= 1e5/s; 30 digits < 50 ms per amplitude;",
        "float64 relative error <= 1e-13 for gamma/U_Y in 1e-6..1e8.",
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.write:
        with open(args.write, "w") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
