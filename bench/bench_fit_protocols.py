"""Benchmark: a joint fit of one creep test, one amplitude sweep and one LAOS waveform (target < 30 s).

Run from the repository root:

    python bench/bench_fit_protocols.py            # prints a table and writes docs/fitting_benchmark.md
    python bench/bench_fit_protocols.py --no-write # prints only

The material is mu = 100 Pa, eta = 5 Pa s, abrupt yielding at U_Y = 0.1 (and the linear yield function
with U_y = 0.03).  The data, made by the library's dimensional calls in float64 without noise, are a creep
test at 30 Pa (40 times over 0.5 s), an amplitude sweep at omega = 2 rad/s (30 amplitudes from 0.05 U_Y to
20 U_Y) and a strain-controlled waveform at gamma = 3 U_Y, omega = 2 rad/s (64 samples of one cycle of the
periodic state).  The waveform joins the fit only where vep_exact.fitting.forward_waveform exists; the table
says which data sets were fitted.  Each fit starts a factor 3 off the truth (mu x3, eta /3, U_Y x3, U_y /3)
and is timed from the call of fit_measurements to its return.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import platform
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from vep_exact.creep import creep  # noqa: E402
from vep_exact.cycle_moduli import moduli  # noqa: E402
from vep_exact.families import make  # noqa: E402
from vep_exact.fitting import fit_measurements  # noqa: E402
from vep_exact.material import Material  # noqa: E402
from vep_exact.measurement import Measurement  # noqa: E402

TRUE = {"mu": 100.0, "eta": 5.0, "U_Y": 0.1}
CASES = [("heaviside", {}), ("linear", {"U_y": 0.03}), ("power", {"n": 2.0}), ("sin2", {})]
OMEGA = 2.0


def data(kind, shape):
    mat = Material(TRUE["mu"], TRUE["eta"], make(kind, U_Y=TRUE["U_Y"], **shape))
    t = np.linspace(0.0, 0.5, 40)
    cr = Measurement("creep", {"time": t, "stress": np.full(t.size, 30.0), "strain": creep(mat, 30.0, t).strain})
    g = TRUE["U_Y"] * np.geomspace(0.05, 20.0, 30)
    r = moduli(mat, g, omega=OMEGA)
    sw = Measurement("sweep", {"gamma": g, "Gp": r.storage, "Gpp": r.loss}, {"omega": OMEGA})
    out = [cr, sw]
    if importlib.util.find_spec("vep_exact.fitting.forward_waveform") is not None:
        from vep_exact.waveform import waveform

        w = waveform(mat, 3 * TRUE["U_Y"], OMEGA, points_per_cycle=64, cycles=1, analysis=False)
        out.append(Measurement("waveform", {"time": np.asarray(w.t, dtype=float),
                                            "strain": np.asarray(w.strain, dtype=float),
                                            "stress": np.asarray(w.stress, dtype=float)}, {"omega": OMEGA}))
    return out


def run():
    rows = []
    for kind, shape in CASES:
        truth = {**TRUE, **shape}
        ms = data(kind, shape)
        start = {k: v * 3 if i % 2 == 0 else v / 3 for i, (k, v) in enumerate(truth.items())}
        t0 = time.perf_counter()
        f = fit_measurements(ms, kind, start=start)
        wall = time.perf_counter() - t0
        err = max(abs(f.params[k] / v - 1) for k, v in truth.items())
        rows.append({"kind": kind, "data": " + ".join(m.protocol for m in ms), "wall_s": wall, "nfev": f.nfev,
                     "params": f.params, "max_rel_error": err, "success": f.success})
    return rows


def run_stress_waveforms():
    """Each family fitted to one stress-controlled waveform alone (tests/fit_data.py: sigma0 = 14 Pa, omega = 3
    rad/s, 40 samples over 1.5 periods, 30-digit data), from a start 3x off, the power law with n fixed at 2:
    the slow protocol (a collocation integration of the periodic oscillation per trial point)."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
    from fit_data import MAKERS, kind_of, start_off, truth

    rows = []
    for family in ("heaviside", "linear", "power", "sin2"):
        m = MAKERS["stress_waveform"](family)
        p = truth(family)
        fix = {"n": 2.0} if family == "power" else None
        start = start_off({k: v for k, v in p.items() if not (fix and k in fix)})
        t0 = time.perf_counter()
        f = fit_measurements([m], kind_of(family), fix=fix, start=start)
        wall = time.perf_counter() - t0
        err = max(abs(f.params[k] / v - 1) for k, v in p.items())
        rows.append({"kind": family, "data": "stress_waveform", "wall_s": wall, "nfev": f.nfev, "params": f.params,
                     "max_rel_error": err, "success": f.success})
    return rows


def table(rows):
    lines = ["| yield function | data sets | wall time (s) | nfev | recovered parameters | max relative error |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        ps = ", ".join(f"{k} = {v:.10g}" for k, v in r["params"].items())
        lines.append(f"| {r['kind']} | {r['data']} | {r['wall_s']:.2f} | {r['nfev']} | {ps} | {r['max_rel_error']:.1e} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-write", action="store_true", help="print only, do not write docs/fitting_benchmark.md")
    ap.add_argument("--quick", action="store_true", help="the joint fits only, not the stress-controlled waveforms")
    args = ap.parse_args(argv)
    rows = run()
    text = table(rows)
    if not args.quick:
        text += ("\n\nOne stress-controlled waveform alone (the slow protocol; see ``run_stress_waveforms``):\n\n"
                 + table(run_stress_waveforms()))
    print(text)
    if not args.no_write:
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        page = ("# Joint fit benchmark\n\n"
                "`python bench/bench_fit_protocols.py`: a joint fit of a creep test, an amplitude sweep and (where "
                "the waveform forward model exists) a LAOS waveform, from a start a factor 3 off "
                "(see the script's docstring for the data).\n\n"
                f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
                f"load average {load:.1f} at the start.\n\n" + text + "\n")
        path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "fitting_benchmark.md")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(page)
        print(f"wrote {os.path.normpath(path)}")


if __name__ == "__main__":
    main()
