"""Speed where users feel it: one amplitude, the Heaviside sweep, parallel sweeps, the cache.

Usage (from the repository root)::

    python bench/bench_speed.py           # full sizes, prints a JSON summary
    python bench/bench_speed.py --quick   # small sizes (seconds), same measurements

Measured, each in one run of this script:

* one float64 amplitude (gamma = 1.8, U_Y = 1) of every built-in family through ``moduli``, and of
  PowerLaw(0.2, 2.5) (gamma = 0.3, 1.8, 50) and PowerLaw(0.2, 3.5) (gamma = 1.8) with mu = 100, eta = 15:
  the minimum time per call over many short repeats, error against mp at 50 digits, and the same cycle by the scipy reference (DOP853,
  rtol 1e-12): its time and error, and the ratios;
* a Heaviside sweep of 10^6 log-spaced amplitudes (``--quick``: 10^5) against the raw numpy closed
  form on the same amplitudes;
* ``vep moduli`` over 200 amplitudes of PowerLaw(n = 2.5) at 30 digits (``--quick``: 16 at 20) with
  ``--jobs 1`` and ``--jobs 2``: wall times and whether stdout is identical;
* a 2e4-amplitude float64 sweep (``--quick``: 4000) of PowerLaw(n = 2.5): first call after
  ``clear_cache()`` and the second call.

:mod:`bench_error_vs_time` calls :func:`measure` and writes the results into docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2  # noqa: E402


def _best(fn, repeat=5, number=1):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def one_amplitude(quick=False):
    from vep_exact.cycle_moduli import moduli
    from vep_exact.reference import moduli_reference

    cases = [(Material(1.0, 0.1, yf), 1.8) for yf in
             (Heaviside(1.0), Linear(1.0, 0.3), PowerLaw(1.0, 1), PowerLaw(1.0, 2), Sin2(1.0), PowerLaw(1.0, 2.5))]
    cases += [(Material(100, 15, PowerLaw(0.2, 2.5)), g) for g in (0.3, 1.8, 50.0)]
    cases += [(Material(100, 15, PowerLaw(0.2, 3.5)), 1.8)]
    out = []
    for m, g in cases:
        yf = m.yield_function
        moduli(m, g)
        # the minimum over many short repeats: robust to the other jobs of a shared machine
        t = _best(lambda: moduli(m, g), repeat=200 if quick else 1000, number=2)
        r = moduli(m, g)
        ref = moduli(m, repr(g), dps=50)
        err = max(abs(float(r.storage) - float(ref.storage)) / float(ref.storage),
                  abs(float(r.loss) - float(ref.loss)) / float(ref.loss))
        t0 = time.perf_counter()
        R = moduli_reference(m, g, 1.0, method="DOP853", rtol=1e-12, time_limit=60)
        t_ref = time.perf_counter() - t0
        err_ref = max(abs(R.storage - float(ref.storage)) / float(ref.storage),
                      abs(R.loss - float(ref.loss)) / float(ref.loss))
        out.append(dict(family=repr(yf), mu=float(m.mu), eta=float(m.eta), gamma=g, time_us=t * 1e6, error=err, dop853_time_s=t_ref, dop853_error=err_ref,
                        speedup=t_ref / t, error_ratio=err_ref / max(err, 1e-17)))
        print(out[-1], flush=True)
    return out


def heaviside_sweep(quick=False):
    from vep_exact.cycle_moduli import moduli

    n = 10 ** 5 if quick else 10 ** 6
    g = np.logspace(-2, 3, n)
    m = Material(1.0, 0.1, Heaviside(1.0))

    def raw():
        el = g <= 1.0
        r = np.where(el, 0.5, 1.0 / g)
        x = 4 * np.arcsin(np.sqrt(r))
        return np.where(el, 1.0, (x - np.sin(x)) / (2 * np.pi)), np.where(el, 0.1, 4 / np.pi * r * (1 - r) + 0.1)

    moduli(m, g)
    t_raw, t_mod = math.inf, math.inf
    for _ in range(5):      # interleaved, so that both see the same load
        t_raw = min(t_raw, _best(raw, repeat=1))
        t_mod = min(t_mod, _best(lambda: moduli(m, g), repeat=1))
    out = dict(amplitudes=n, raw_s=t_raw, moduli_s=t_mod, ratio=t_mod / t_raw)
    print(out, flush=True)
    return out


def jobs(quick=False):
    n, dps = (16, 20) if quick else (200, 30)
    cmd = [sys.executable, "-m", "vep_exact", "moduli", "--yield", "power", "--U_Y", "1", "--n", "2.5",
           "--gamma", f"0.1:100:{n}:log", "--dps", str(dps), "--csv", "--no-progress"]
    env = dict(os.environ, PYTHONPATH=ROOT)
    res = {}
    for j in (1, 2):
        t0 = time.perf_counter()
        p = subprocess.run(cmd + ["--jobs", str(j)], capture_output=True, text=True, env=env, check=True)
        res[j] = (time.perf_counter() - t0, p.stdout)
    out = dict(amplitudes=n, dps=dps, jobs1_s=res[1][0], jobs2_s=res[2][0], speedup=res[1][0] / res[2][0],
               identical=res[1][1] == res[2][1])
    print(out, flush=True)
    return out


def cache(quick=False):
    from vep_exact.cache import clear_cache
    from vep_exact.cycle_moduli import moduli

    n = 4000 if quick else 20000
    g = np.logspace(-2, 3, n)
    m = Material(1.0, 0.1, PowerLaw(1.0, 2.5))
    clear_cache()
    t0 = time.perf_counter()
    a = moduli(m, g)
    t1 = time.perf_counter() - t0
    t2 = _best(lambda: moduli(m, g), repeat=3)
    b = moduli(m, g)
    out = dict(amplitudes=n, first_s=t1, second_s=t2, speedup=t1 / t2,
               identical=bool(np.array_equal(a.storage, b.storage) and np.array_equal(a.loss, b.loss)))
    print(out, flush=True)
    return out


def measure(quick=False):
    return {"one_amplitude": one_amplitude(quick), "heaviside_sweep": heaviside_sweep(quick), "jobs": jobs(quick),
            "cache": cache(quick), "loadavg": os.getloadavg()[0], "quick": quick}


def section(s):
    """Markdown lines of the measurements ``s`` (for docs/performance.md)."""
    size = "`--quick`: small sizes" if s.get("quick") else "full sizes"
    L = ["## Speed: one amplitude, long sweeps, parallel runs, the cache", "",
         f"Measured by `python bench/bench_speed.py` ({size}; load average {s['loadavg']:.1f} at the end: "
         "the machine was shared with other jobs, so the times are indicative to a factor ~2).", "",
         "One float64 amplitude (`moduli(m, gamma)`, the minimum time per call over many short repeats) against "
         "the scipy reference on the same cycle (DOP853, rtol 1e-12); errors relative to mp at 50 digits:", "",
         "| yield function | mu, eta | gamma | time per call | error | DOP853 time | DOP853 error | speed-up | "
         "error ratio |",
         "|---|---|---|---|---|---|---|---|---|"]
    for r in s["one_amplitude"]:
        me = f"{r.get('mu', 1.0):g}, {r.get('eta', 0.1):g}"
        L.append(f"| {r['family']} | {me} | {r.get('gamma', 1.8):g} | {r['time_us']:.0f} us | {r['error']:.1e} | {r['dop853_time_s'] * 1e3:.0f} ms | "
                 f"{r['dop853_error']:.1e} | {r['speedup']:.0f}x | {r['error_ratio']:.0e} |")
    h = s["heaviside_sweep"]
    L += ["", f"Heaviside sweep of {h['amplitudes']:.0e} amplitudes: `moduli` {h['moduli_s'] * 1e3:.0f} ms, the raw "
          f"numpy closed form {h['raw_s'] * 1e3:.0f} ms on the same amplitudes: **{h['ratio']:.2f}x** "
          "(the stable form and the error estimate included).", ""]
    j = s["jobs"]
    L += [f"`vep moduli` over {j['amplitudes']} amplitudes of PowerLaw(n = 2.5) at {j['dps']} digits: `--jobs 1` "
          f"{j['jobs1_s']:.1f} s, `--jobs 2` {j['jobs2_s']:.1f} s (**{j['speedup']:.2f}x**, process start-up "
          f"included); standard output identical: {j['identical']}.", ""]
    c = s["cache"]
    L += [f"A {c['amplitudes']}-amplitude float64 sweep of PowerLaw(n = 2.5): first call {c['first_s'] * 1e3:.0f} ms "
          f"(after `clear_cache()`), second call {c['second_s'] * 1e3:.0f} ms (**{c['speedup']:.1f}x**; the fitted "
          f"interpolant is reused, `vep_exact.cache`); identical digits: {c['identical']}.", ""]
    return L


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="small sizes")
    p.add_argument("--save", default=None, metavar="JSON")
    args = p.parse_args(argv)
    s = measure(args.quick)
    if args.save:
        with open(args.save, "w") as f:
            json.dump(s, f, indent=1)
    print("\n".join(section(s)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
