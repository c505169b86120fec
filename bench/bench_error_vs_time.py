"""Error against run time of every method, and the pages built from it.

Usage (from the repository root)::

    python bench/bench_error_vs_time.py              # docs/performance.md + docs/figures/work_precision.png
    python bench/bench_error_vs_time.py --accuracy   # docs/accuracy.md (extreme-case table)
    python bench/bench_error_vs_time.py --quick      # fewer scenes/settings, print only (smoke run)

Performance: for the same scenes (moduli of several yield functions and
amplitudes; creep), each method's error against an exact value (mp at
TRUTH_DPS digits, quoted to 50 digits) and its run time:

* the float64 exact path;
* the mp exact path at 15, 30, 50, 100 digits;
* the certified path (``certify=True``: Arb balls of python-flint) at 15, 30, 50, 100 digits for the
  moduli scenes of the certifiable families, the error of the enclosures' midpoints;
* the numerical reference (vep_exact.reference: scipy solve_ivp with events)
  with RK45, DOP853, Radau, LSODA at rtol 1e-6, 1e-9, 1e-12, each under a
  wall-clock limit (``time_limit``) so that a stalled integrator is reported
  as "stalled" instead of hanging the run.

Drawn as work-precision diagrams (one panel per scene, one line per method
across its settings).  Plus the speed measurements of bench/bench_speed.py
(one amplitude against DOP853, the Heaviside sweep against the raw closed
form, ``--jobs 2`` against ``--jobs 1``, the cache), the peak memory and run time of a 10^6-amplitude float64 moduli sweep
(in a subprocess: tracemalloc peak and the process's maximum resident set)
and the import time of ``import vep_exact``.

Accuracy (--accuracy): every row of tests/test_extremes.py::CASES, float64
against mp at 50 digits and the reference's error, with the stated float64
accuracy and whether it is met.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from vep_exact import FLOAT64, Heaviside, Linear, Material, PowerLaw, Sin2, mp  # noqa: E402

TRUTH_DPS = 120
MP_DPS = (15, 30, 50, 100)
METHODS = ("RK45", "DOP853", "Radau", "LSODA")
RTOLS = (1e-6, 1e-9, 1e-12)
TIME_LIMIT = 20.0


# ----------------------------------------------------------------------------- scenes
class Scene:
    def __init__(self, name, kind, material, params):
        self.name, self.kind, self.material, self.params = name, kind, material, params

    def exact(self, ctx):
        if self.kind == "moduli":
            from vep_exact.cycle_moduli import moduli

            r = moduli(self.material, list(self.params["gamma"]), self.params["omega"], ctx=ctx)
            return list(r.storage) + list(r.loss)
        from vep_exact.creep import creep

        r = creep(self.material, self.params["sigma"], list(self.params["times"]), ctx=ctx)
        return list(r.U) + list(r.strain)

    def certified(self, dps):
        """Midpoints of the certified enclosures (moduli scenes of a certifiable family), None otherwise."""
        if self.kind != "moduli":
            return None
        from vep_exact.cycle_moduli import moduli
        from vep_exact.errors import InvalidParameter

        try:
            r = moduli(self.material, [repr(g) for g in self.params["gamma"]], repr(self.params["omega"]), dps=dps,
                       certify=True)
        except InvalidParameter:
            return None
        return list(r.storage) + list(r.loss)

    def reference(self, method, rtol):
        from vep_exact import reference as ref

        if self.kind == "moduli":
            out_s, out_l = [], []
            for g in self.params["gamma"]:
                R = ref.moduli_reference(self.material, g, self.params["omega"], method=method, rtol=rtol,
                                         time_limit=TIME_LIMIT)
                out_s.append(R.storage)
                out_l.append(R.loss)
            return out_s + out_l
        R = ref.creep_reference(self.material, self.params["sigma"], list(self.params["times"]), method=method,
                                rtol=rtol, time_limit=TIME_LIMIT)
        return list(R.U) + list(R.strain)

    def describe(self):
        if self.kind == "moduli":
            return (f"G', G'' of {self.material.yield_function!r}, mu={self.material.mu}, eta={self.material.eta}, "
                    f"gamma={list(self.params['gamma'])}, omega={self.params['omega']}")
        return (f"creep of {self.material.yield_function!r}, mu={self.material.mu}, eta={self.material.eta}, "
                f"sigma={self.params['sigma']}, t={list(self.params['times'])}")


def scenes(quick=False):
    out = [
        Scene("Heaviside moduli", "moduli", Material(1.0, 0.1, Heaviside(1.0)), {"gamma": (0.5, 2.0, 20.0), "omega": 1.0}),
        Scene("Linear moduli", "moduli", Material(1.0, 0.1, Linear(1.0, 0.3)), {"gamma": (0.5, 2.0, 20.0), "omega": 1.0}),
        Scene("PowerLaw n=2 moduli", "moduli", Material(1.0, 0.1, PowerLaw(1.0, 2)),
              {"gamma": (0.5, 2.0, 20.0), "omega": 1.0}),
        Scene("Sin2 moduli", "moduli", Material(1.0, 0.1, Sin2(1.0)), {"gamma": (0.5, 2.0, 20.0), "omega": 1.0}),
        Scene("PowerLaw n=0.7 moduli", "moduli", Material(1.0, 0.1, PowerLaw(1.0, 0.7)),
              {"gamma": (0.5, 2.0, 20.0), "omega": 1.0}),
        Scene("Linear creep", "creep", Material(1.0, 1.0, Linear(1.0, 0.3)), {"sigma": 1.5, "times": (0.5, 2.0, 10.0)}),
        Scene("Sin2 creep", "creep", Material(1.0, 1.0, Sin2(1.0)), {"sigma": 2.0, "times": (0.5, 2.0, 10.0)}),
    ]
    return out[1:2] + out[4:5] if quick else out


def rel_err(a, b):
    e = 0.0
    for x, y in zip(a, b):
        x, y = float(x), float(y)
        e = max(e, abs(x - y) / max(abs(y), 1e-300))
    return e


def rel_err_mp(a, b):
    """Relative error computed in mp (for mp results below float64 resolution)."""
    m = mp(TRUTH_DPS + 10).mp        # a private high-precision mpmath context (global mp.dps untouched)
    e = m.mpf(0)
    for x, y in zip(a, b):
        d = abs(m.mpf(x) - m.mpf(y)) / max(abs(m.mpf(y)), m.mpf("1e-300"))
        e = max(e, d)
    return float(e) if e > m.mpf("1e-300") else 0.0


def timed(fn, min_total=0.3, max_runs=50):
    """(result, best seconds per call): repeat until min_total seconds have been spent."""
    best = math.inf
    total = 0.0
    runs = 0
    res = None
    while runs < max_runs and (runs == 0 or total < min_total):
        t0 = time.perf_counter()
        res = fn()
        dt = time.perf_counter() - t0
        best = min(best, dt)
        total += dt
        runs += 1
    return res, best


def run_performance(quick=False):
    from vep_exact.errors import NoConvergence

    rows = []
    for sc in scenes(quick):
        print(f"== {sc.name}", flush=True)
        truth = sc.exact(mp(TRUTH_DPS))
        vals, t = timed(lambda: sc.exact(FLOAT64))
        rows.append(dict(scene=sc.name, method="exact float64", setting="", error=rel_err(vals, truth), time=t,
                         status="ok"))
        print(rows[-1], flush=True)
        for d in (MP_DPS[:2] if quick else MP_DPS):
            vals, t = timed(lambda d=d: sc.exact(mp(d)), min_total=0.0, max_runs=1)
            rows.append(dict(scene=sc.name, method="exact mp", setting=f"{d} digits", error=rel_err_mp(vals, truth),
                             time=t, status="ok"))
            print(rows[-1], flush=True)
        rows += certified_rows(sc, truth, quick)
        for meth in (METHODS[-1:] if quick else METHODS):
            for rtol in (RTOLS[:2] if quick else RTOLS):
                t0 = time.perf_counter()
                try:
                    vals = sc.reference(meth, rtol)
                    status, err = "ok", rel_err(vals, truth)
                except NoConvergence as exc:
                    status, err = ("stalled" if "stall" in str(exc) else "no convergence"), float("nan")
                t = time.perf_counter() - t0
                rows.append(dict(scene=sc.name, method=f"reference {meth}", setting=f"rtol={rtol:g}", error=err,
                                 time=t, status=status))
                print(rows[-1], flush=True)
    return rows


def memory_sweep(n=10**6, method="direct"):
    """Run time and peak memory of an n-amplitude float64 moduli sweep, in a fresh subprocess."""
    code = f"""
import resource, sys, time, tracemalloc, json
sys.path.insert(0, {ROOT!r})
import numpy as np
from vep_exact import Material, Linear
from vep_exact.cycle_moduli import moduli
m = Material(1.0, 0.1, Linear(1.0, 0.3))
g = np.logspace(-2, 3, {n})
moduli(m, g[:10])
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
tracemalloc.start()
t0 = time.perf_counter()
r = moduli(m, g, method={method!r})
dt = time.perf_counter() - t0
cur, peak = tracemalloc.get_traced_memory()
tracemalloc.stop()
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps(dict(n={n}, time=dt, tracemalloc_peak_MB=peak / 2**20, maxrss_MB=rss / 1024,
                      maxrss_before_MB=rss0 / 1024, finite=bool(np.all(np.isfinite(r.storage))))))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    if out.returncode:
        return {"error": out.stderr.strip().splitlines()[-1] if out.stderr else "failed"}
    res = json.loads(out.stdout.strip().splitlines()[-1])
    # the time without tracemalloc (its bookkeeping slows numpy allocations)
    code2 = code.replace("tracemalloc.start()", "").replace("cur, peak = tracemalloc.get_traced_memory()",
                                                              "peak = 0").replace("tracemalloc.stop()", "")
    out2 = subprocess.run([sys.executable, "-c", code2], capture_output=True, text=True, timeout=600)
    if out2.returncode == 0:
        r2 = json.loads(out2.stdout.strip().splitlines()[-1])
        res["time_untraced"] = r2["time"]
        res["maxrss_untraced_MB"] = r2["maxrss_MB"]
    return res


def import_time(repeats=7):
    """Median wall time of `python -c "import vep_exact"` minus that of `python -c "pass"`, and -X importtime."""
    def wall(code):
        ts = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)
            ts.append(time.perf_counter() - t0)
        return float(np.median(ts))
    base = wall("pass")
    full = wall("import vep_exact")
    out = subprocess.run([sys.executable, "-X", "importtime", "-c", "import vep_exact"], capture_output=True,
                         text=True, cwd=ROOT)
    cum = None
    heavy = []
    for line in out.stderr.splitlines():
        parts = line.split("|")
        if len(parts) == 3 and parts[2].strip() == "vep_exact":
            cum = int(parts[1]) / 1e6
        if len(parts) == 3 and parts[2].strip().split(".")[0] in ("scipy", "sympy", "mpmath", "matplotlib"):
            heavy.append(parts[2].strip())
    first_use = wall("import vep_exact; vep_exact.Material; vep_exact.Linear")
    osc = wall("from vep_exact.cycle_moduli import moduli")
    return dict(python_startup=base, with_import=full, import_only=full - base, importtime_cumulative=cum,
                heavy_modules=sorted(set(h.split(".")[0] for h in heavy)),
                first_use=first_use - base, oscillation=osc - base)


# ----------------------------------------------------------------------------- pages
def _fmt_err(e):
    if e is None or (isinstance(e, float) and math.isnan(e)):
        return "—"
    return "0" if e == 0 else f"{e:.1e}"


def _fmt_t(t):
    if t < 1e-3:
        return f"{t * 1e6:.0f} µs"
    if t < 1:
        return f"{t * 1e3:.1f} ms"
    return f"{t:.2f} s"


def plot(rows, path):
    """Work-precision diagrams: one panel per scene, error against run time, one line per method (the exact
    float64 path a point, the exact mp path across its precisions, each scipy integrator across its rtol)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(r["scene"] for r in rows))
    ncol = 3 if len(names) > 4 else 2
    nrow = math.ceil(len(names) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.7 * nrow), squeeze=False)
    styles = {"exact float64": ("o", "C0"), "exact mp": ("s", "C1"), "reference RK45": ("^", "C2"),
              "reference DOP853": ("v", "C3"), "reference Radau": ("D", "C4"), "reference LSODA": ("P", "C5"),
              "certified": ("*", "C6")}
    floor = 1e-110
    for ax, name in zip(axes.ravel(), names):
        for meth, (mk, col) in styles.items():
            pts = [r for r in rows if r["scene"] == name and r["method"] == meth]
            ok = [r for r in pts if r["status"] == "ok"]   # in the order of their settings
            if ok:
                ax.plot([r["time"] for r in ok], [max(r["error"], floor) for r in ok], marker=mk, color=col,
                        label=meth, lw=1.2, ms=5)
                if meth in ("exact mp", "certified"):
                    for r in ok:
                        ax.annotate(r["setting"].split()[0], (r["time"], max(r["error"], floor)), fontsize=6,
                                    xytext=(3, 3), textcoords="offset points", color=col)
            bad = [r for r in pts if r["status"] != "ok"]
            if bad:
                ax.scatter([r["time"] for r in bad], [1.0] * len(bad), marker="x", color=col, s=40)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(name, fontsize=9)
        ax.grid(True, which="major", alpha=0.3)
        ax.tick_params(labelsize=7)
    spare = list(axes.ravel()[len(names):])
    for ax in spare:
        ax.axis("off")
    for ax in axes[:, 0]:
        ax.set_ylabel(f"max rel. error vs mp {TRUTH_DPS}", fontsize=8)
    for ax in axes[-1, :]:
        ax.set_xlabel("run time (s)", fontsize=8)
    handles, labels = {}, {}
    for ax in axes.ravel()[:len(names)]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    where = spare[0] if spare else axes.ravel()[0]
    where.legend(list(handles.values()), list(handles), loc="center" if spare else "lower left", fontsize=8,
                 title="x at error 1: stalled / failed", title_fontsize=7)
    fig.suptitle("Work-precision: one line per method (mp labelled by digits; integrators across rtol "
                 + ", ".join(f"{t:g}" for t in RTOLS) + ")", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_performance(rows, mem, imp, path, cmd, elapsed, speed=None):
    sc_desc = {sc.name: sc.describe() for sc in scenes()}
    lines = [
        "# Performance: error against run time",
        "",
        f"Generated by `{cmd}` (run time of the whole benchmark: {elapsed / 60:.1f} min) on "
        f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
        f"numpy {np.__version__}, {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f} at the end of the run "
        "(other jobs shared the machine: times are indicative to a factor ~2).  Regenerate with the same command; the numbers below are "
        "measured by that run, nothing is typed in by hand.",
        "",
        "See also: [moduli sweeps](performance_moduli.md) (vectorised G', G'' over many amplitudes) and "
        "[fitting](performance_fit.md).  Accuracy at the extremes: [accuracy.md](accuracy.md).",
        "",
        "## Method",
        "",
        f"For each scene, the error is the largest relative error over its values against the exact value "
        f"computed by the mp path at {TRUTH_DPS} digits (so errors down to 1e-100 are resolved; the "
        "50-digit value used elsewhere is this value rounded).  Time: best of repeated calls "
        "(float64; at least 0.3 s of calls), one call for the mp path and the reference.  The reference "
        f"runs under `time_limit={TIME_LIMIT:g}` s per call; a run that hits it is reported as *stalled*.",
        "",
        "Scenes:",
        "",
    ]
    for name in dict.fromkeys(r["scene"] for r in rows):
        lines.append(f"* **{name}**: {sc_desc.get(name, '')}")
    lines += ["", "Work-precision diagrams: one panel per scene, one line per method across its settings (the exact "
              "float64 path is a single point; the mp path is labelled by its digits; each scipy integrator runs "
              "across its rtol).  Lower left is better.", "",
              "![work-precision diagrams](figures/work_precision.png)", ""]
    if speed:
        from bench_speed import section

        lines += section(speed)
    lines += ["## Table", ""]
    lines.append("| scene | method | setting | max rel. error | time | status |")
    lines.append("|---|---|---|---|---|---|")
    for r in rows:
        lines.append(f"| {r['scene']} | {r['method']} | {r['setting']} | {_fmt_err(r['error'])} | "
                     f"{_fmt_t(r['time'])} | {r['status']} |")
    # summary: speed-up of float64 against the best reference reaching 1e-9
    lines += ["", "## Summary", ""]
    for name in dict.fromkeys(r["scene"] for r in rows):
        f64 = [r for r in rows if r["scene"] == name and r["method"] == "exact float64"][0]
        refs = [r for r in rows if r["scene"] == name and r["method"].startswith("reference") and r["status"] == "ok"]
        best = min(refs, key=lambda r: r["error"]) if refs else None
        fast9 = [r for r in refs if r["error"] <= 1e-9]
        fast9 = min(fast9, key=lambda r: r["time"]) if fast9 else None
        s = (f"* {name}: float64 exact {_fmt_err(f64['error'])} in {_fmt_t(f64['time'])}")
        if best:
            s += (f"; most accurate {best['method']} {best['setting']}: {_fmt_err(best['error'])} "
                  f"in {_fmt_t(best['time'])}")
        if fast9:
            s += (f"; fastest reference within 1e-9: {fast9['method']} {fast9['setting']} {_fmt_t(fast9['time'])} "
                  f"({fast9['time'] / f64['time']:.0f} times the float64 time)")
        stalled = [r for r in rows if r["scene"] == name and r["status"] != "ok"]
        if stalled:
            s += "; " + ", ".join(f"{r['method']} {r['setting']} {r['status']}" for r in stalled)
        lines.append(s + ".")
    lines += ["", "## Memory of a 10^6-amplitude float64 moduli sweep", ""]
    if "error" in mem:
        lines.append(f"The sweep failed: `{mem['error']}`.")
    else:
        traced = (f" ({mem['time']:.2f} s under tracemalloc), tracemalloc peak {mem['tracemalloc_peak_MB']:.0f} MB "
                  "(allocations during the call)" if mem.get("tracemalloc_peak_MB") else "")
        lines.append(
            f"`moduli(Material(1, 0.1, Linear(1, 0.3)), np.logspace(-2, 3, 10**6), method=\"direct\")` in a fresh process: "
            f"run time {mem.get('time_untraced', mem['time']):.2f} s{traced}, "
            f"maximum resident set {mem.get('maxrss_untraced_MB', mem['maxrss_MB']):.0f} MB "
            f"(process, of which {mem['maxrss_before_MB']:.0f} MB before the call); all values finite: "
            f"{mem['finite']}.")
        au = mem.get("auto") or {}
        if "error" not in au and au:
            lines.append("")
            lines.append(
                f"The same sweep with the default `method=\"auto\"` (the verified interpolant in log amplitude): "
                f"run time {au.get('time_untraced', au['time']):.2f} s, maximum resident set "
                f"{au.get('maxrss_untraced_MB', au['maxrss_MB']):.0f} MB; all values finite: {au['finite']}.")
    lines += ["", "## Import time", ""]
    lines.append(
        f"`python -c \"import vep_exact\"`: {imp['with_import'] * 1e3:.0f} ms wall (median of 7), of which "
        f"{imp['python_startup'] * 1e3:.0f} ms is the interpreter's start-up (`python -c pass`): "
        + (f"**{imp['import_only'] * 1e3:.0f} ms** for the import. " if imp['import_only'] > 1e-3 else
           "the import itself is below the noise of this measurement (< 1 ms). ")
        
        + (f"`python -X importtime`: {imp['importtime_cumulative'] * 1e3:.1f} ms cumulative for the package itself "
           "(its `__init__` is lazy: numpy and the modules load on first use of a name). "
           if imp['importtime_cumulative'] is not None else "")
        + (f"First use, `vep_exact.Material; vep_exact.Linear` (loads numpy, material, the families): "
           f"{imp['first_use'] * 1e3:.0f} ms; `from vep_exact.cycle_moduli import moduli`: "
           f"{imp['oscillation'] * 1e3:.0f} ms (start-up subtracted). " if 'first_use' in imp else "")
        + ("Heavy modules imported: " + ", ".join(imp["heavy_modules"]) + "." if imp["heavy_modules"]
           else "No scipy, sympy, mpmath or matplotlib is imported."))
    lines += ["", "## Observations", ""]
    lines += observations(rows, mem)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def observations(rows, mem):
    """Statements computed from the measurements (nothing typed in by hand)."""
    out = []
    names = list(dict.fromkeys(r["scene"] for r in rows))
    f64 = {n: [r for r in rows if r["scene"] == n and r["method"] == "exact float64"][0] for n in names}
    worst = max(r["error"] for r in f64.values())
    out.append(f"* The float64 exact path's largest relative error over all scenes is {worst:.1e}.")
    ratios = []
    for n in names:
        refs = [r for r in rows if r["scene"] == n and r["method"].startswith("reference") and r["status"] == "ok"]
        if refs:
            ratios.append(min(r["time"] for r in refs) / f64[n]["time"])
    if ratios:
        out.append(f"* The fastest reference setting of a scene (whatever its error) takes {min(ratios):.0f} to "
                   f"{max(ratios):.0f} times the float64 exact time.")
    for d in MP_DPS:
        mps = [r for r in rows if r["method"] == "exact mp" and r["setting"] == f"{d} digits"]
        if mps:
            out.append(f"* mp at {d} digits: largest error {max(r['error'] for r in mps):.1e}, time "
                       f"{_fmt_t(min(r['time'] for r in mps))} to {_fmt_t(max(r['time'] for r in mps))}.")
    for rt in RTOLS:
        rs = [r for r in rows if r["method"].startswith("reference") and r["setting"] == f"rtol={rt:g}"
              and r["status"] == "ok"]
        if rs:
            out.append(f"* reference at rtol={rt:g}: errors {min(r['error'] for r in rs):.1e} to "
                       f"{max(r['error'] for r in rs):.1e}.")
    mods = [r for r in rows if r["method"].startswith("reference") and r["status"] == "ok" and "moduli" in r["scene"]]
    if mods:
        worst = max(r["error"] / float(r["setting"].split("=")[1]) for r in mods)
        out.append("* The moduli reference integrates several periods to reach the periodic cycle and adds a "
                   f"quadrature, so its error is not bounded by rtol (up to {worst:.0f} rtol here).")
    stalled = [r for r in rows if r["status"] != "ok"]
    if stalled:
        out.append(f"* Stalled under the {TIME_LIMIT:g} s limit (per call, i.e. per amplitude): " + ", ".join(f"{r['scene']} / {r['method']} {r['setting']}"
                                                              for r in stalled) + ".")
    if "error" not in mem:
        peak_MB = mem.get("tracemalloc_peak_MB") or mem.get("maxrss_untraced_MB", mem["maxrss_MB"])
        lin = [r for r in rows if r["scene"] == "Linear moduli" and r["method"] == "exact float64"]
        per = f" ({lin[0]['time'] / 3 * 1e6:.0f} µs per amplitude in the 3-amplitude Linear scene)" if lin else ""
        per_sweep = mem.get('time_untraced', mem['time']) / mem['n']
        gain = (lin and per_sweep < 0.5 * lin[0]['time'] / 3)
        out.append(f"* The 10^6-amplitude float64 sweep costs {per_sweep * 1e6:.0f} "
                   f"µs per amplitude{per}" + (", so vectorisation pays" if gain else
                                               ", so the vectorised path gains little from a long array")
                   + ", and it holds "
                   f"{peak_MB * 2**20 / mem['n'] / 1024:.1f} kB per amplitude at its peak "
                   f"({peak_MB / 1024:.2f} GB in all; the amplitudes are computed in blocks of 1024).")
    return out




def write_accuracy(path, cmd, dps=50):
    spec = importlib.util.spec_from_file_location("vep_test_extremes", os.path.join(ROOT, "tests", "test_extremes.py"))
    tx = importlib.util.module_from_spec(spec)
    sys.modules["vep_test_extremes"] = tx
    spec.loader.exec_module(tx)
    rows = []
    t_all = time.perf_counter()
    for c in tx.CASES:
        t0 = time.perf_counter()
        a = c.run(FLOAT64)
        t_f = time.perf_counter() - t0
        t0 = time.perf_counter()
        d_used = dps
        b = c.run(mp(d_used))
        t_m = time.perf_counter() - t0
        e = tx.rel_errors(a, b, c.floor)
        ref_e, ref_note = None, ""
        if c.reference is not None:
            try:
                t0 = time.perf_counter()
                r = c.reference()
                ref_e = tx.rel_errors(r, b, c.floor)
                ref_note = f"{time.perf_counter() - t0:.2f} s"
            except Exception as exc:  # noqa: BLE001 - reported in the table
                ref_note = f"{type(exc).__name__}: {str(exc)[:70]}"
        rows.append(dict(case=c, err=e, ref=ref_e, ref_note=ref_note, t_f=t_f, t_m=t_m, dps=d_used))
        print(f"{c.id:40s} {e:9.2e} {ref_e if ref_e is not None else ref_note}", flush=True)
    elapsed = time.perf_counter() - t_all
    lines = [
        "# Accuracy at the extremes",
        "",
        f"Generated by `{cmd}` ({elapsed / 60:.1f} min).  Each row is a case of `tests/test_extremes.py::CASES` "
        "(the same list the tests run): the largest relative error of the float64 path against the mp path at "
        f"{dps} digits, and of the numerical reference (`vep_exact.reference`, LSODA, rtol 1e-10 for the moduli, "
        "1e-12 for legs and creep) against the same values.  Inputs are floats and reach the mp path exactly "
        "(their binary value), so the error is the algorithm's, not the decimal rounding of the inputs.",
        "",
        "*required* is the float64 relative accuracy the test requires (`Case.tol`, below the library's own error estimates); *meets* says whether the "
        "float64 path meets it.  A row that does not is also an `xfail(strict=True)` test with the reason.",
        "",
    ]
    not_met = [r for r in rows if r["err"] > r["case"].tol]
    if not_met:
        lines.append("**Rows where float64 does NOT meet its required accuracy:** " +
                     ", ".join(f"`{r['case'].id}` ({r['err']:.1e})" for r in not_met) + ".")
    else:
        lines.append("**Every float64 row meets its required accuracy.**")
    ref_fail = [r for r in rows if r["case"].reference is not None and r["ref"] is None]
    if ref_fail:
        lines.append("")
        lines.append("**The reference fails on:** " + ", ".join(f"`{r['case'].id}` ({r['ref_note']})"
                                                             for r in ref_fail) + ".")
    group = None
    for r in rows:
        c = r["case"]
        if c.group != group:
            group = c.group
            lines += ["", f"## {group}", "",
                      "| case | scene | float64 error | required | meets | reference error | float64 time | "
                      "mp time |", "|---|---|---|---|---|---|---|---|"]
        ref_cell = _fmt_err(r["ref"]) if r["ref"] is not None else (r["ref_note"] or "—")
        dag = " †" if r["dps"] != dps else ""
        lines.append(f"| `{c.id}`{dag} | {c.scene} | {_fmt_err(r['err'])} | {c.tol:.0e} | "
                     f"{'yes' if r['err'] <= c.tol else '**NO**'} | {ref_cell} | {_fmt_t(r['t_f'])} | "
                     f"{_fmt_t(r['t_m'])} |")
    lines += ["", "## Notes", ""] + ACCURACY_NOTES
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


ACCURACY_NOTES = [
    "* The float64 moduli carry an absolute error estimate (`ModuliResult.error_estimate`, a few ulp of "
    "max(|G'|, |G''|) plus the quadrature's own estimate); the rows above check the *relative* error of each value, "
    "which is stricter where G'' is tiny (gamma just above U_Y or U_y).",
    "* The reference is an ODE integration: its error is set by rtol, not by the extremes, except where the "
    "ODE becomes stiff or overflows (n = 1000: h = (U/U_Y)^1000 overflows when a step overshoots U_Y).",
    "* Known failures outside this table (tests marked xfail in tests/): `creep` of Sin2 under sigma = 1e-300 Pa "
    "raises NoConvergence (it cannot resolve that creep; no silent NaN); the reference jumps to U_Y under a stress "
    "step of 3e-160 Pa.  (U_y/U_Y down to 5e-324 is handled by `stitch.strain_history` and "
    "`cycle.periodic_cycle`: an elastic piece shorter than the rounding of the strain is left out.)",
]


#: digits of the certified path (python-flint's Arb balls; moduli scenes)
CERTIFIED_DPS = (15, 30, 50, 100)


def certified_rows(sc, truth, quick=False):
    """The certified path's rows of a scene: error of the enclosures' midpoints and run time per digits."""
    rows = []
    if sc.kind != "moduli" or importlib.util.find_spec("flint") is None:
        return rows
    for d in (CERTIFIED_DPS[:2] if quick else CERTIFIED_DPS):
        t0 = time.perf_counter()
        vals = sc.certified(d)
        t = time.perf_counter() - t0
        if vals is None:
            break
        rows.append(dict(scene=sc.name, method="certified", setting=f"{d} digits", error=rel_err_mp(vals, truth),
                         time=t, status="ok"))
        print(rows[-1], flush=True)
    return rows


def add_certified_to_page(path, fig_path):
    """Measure the certified rows of every scene and put them into the table of the page (replacing earlier
    certified rows), then redraw the diagrams from the table."""
    rows = [r for r in rows_from_page(path) if r["method"] != "certified"]
    new = []
    for sc in scenes():
        if sc.kind == "moduli":
            new += certified_rows(sc, sc.exact(mp(TRUTH_DPS)))
    with open(path, encoding="utf-8") as f:
        text = f.read()
    lines = text.split("\n")
    out, done = [], False
    for ln in lines:
        cells = [c.strip() for c in ln.strip().strip("|").split("|")]
        if ln.startswith("| ") and len(cells) == 6 and cells[1] == "certified":
            continue
        out.append(ln)
    # after the last row of each scene's reference block, the certified rows of that scene
    final = []
    for i, ln in enumerate(out):
        final.append(ln)
        cells = [c.strip() for c in ln.strip().strip("|").split("|")]
        nxt = out[i + 1] if i + 1 < len(out) else ""
        ncells = [c.strip() for c in nxt.strip().strip("|").split("|")]
        if ln.startswith("| ") and len(cells) == 6 and cells[1] == "exact mp" and not (
                nxt.startswith("| ") and len(ncells) == 6 and ncells[1] == "exact mp"):
            for r in new:
                if r["scene"] == cells[0]:
                    final.append(f"| {r['scene']} | certified | {r['setting']} | {_fmt_err(r['error'])} | "
                                 f"{_fmt_t(r['time'])} | {r['status']} |")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(final))
    plot(rows + new, fig_path)
    return new


def rows_from_page(path):
    """The measurement rows of the table of an existing docs/performance.md (times back in seconds)."""
    units = {"µs": 1e-6, "ms": 1e-3, "s": 1.0}
    rows = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) != 6 or cells[0] in ("scene", "---") or not line.startswith("| "):
                continue
            err = math.nan if cells[3] == "—" else float(cells[3])
            val, unit = cells[4].split()
            rows.append(dict(scene=cells[0], method=cells[1], setting=cells[2], error=err,
                             time=float(val) * units[unit], status=cells[5]))
    return rows


def redraw_page(path, fig_path, speed):
    """Draw the work-precision diagrams from the table of the page at ``path`` (no new run of the scenes) and
    rewrite the page with them and with the speed section of this run."""
    rows = rows_from_page(path)
    plot(rows, fig_path)
    from bench_speed import section

    with open(path, encoding="utf-8") as f:
        text = f.read()
    head, _, rest = text.partition("## Table")
    head = head.split("![error against run time]")[0].split("Work-precision diagrams:")[0]
    head = head.split("## Speed:")[0].rstrip() + "\n\n"
    new = (head + "Work-precision diagrams: one panel per scene, one line per method across its settings (the exact "
           "float64 path is a single point; the mp path is labelled by its digits; each scipy integrator runs across "
           "its rtol); lower left is better.  Drawn from the table below by "
           "`python bench/bench_error_vs_time.py --redraw-from-page` (the table's run; the speed section below is "
           "measured by the same command, at the sizes it states).\n\n"
           "![work-precision diagrams](figures/work_precision.png)\n\n" + "\n".join(section(speed)) + "\n## Table" + rest)
    with open(path, "w", encoding="utf-8") as f:
        f.write(new)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--accuracy", action="store_true", help="write docs/accuracy.md instead")
    p.add_argument("--quick", action="store_true", help="a smoke run: fewer scenes and settings, no pages")
    p.add_argument("--no-memory", action="store_true", help="skip the 10^6-amplitude memory measurement")
    p.add_argument("--quick-speed", dest="quick_speed", action="store_true",
                   help="the speed section (bench_speed.py) at its small sizes")
    p.add_argument("--plot", default=None, metavar="PNG", help="with --quick: draw the diagrams to this file")
    p.add_argument("--save", default=None, metavar="JSON", help="also save the measurements to this JSON file")
    p.add_argument("--from-json", dest="from_json", default=None, metavar="JSON",
                   help="rewrite the page and the plot from measurements saved with --save (no new run)")
    p.add_argument("--redraw-from-page", dest="redraw", action="store_true",
                   help="draw the work-precision diagrams from the table of docs/performance.md, add the speed "
                        "section (bench_speed.py; small sizes with --quick-speed) and rewrite the page: no new run "
                        "of the scenes")
    p.add_argument("--add-certified", dest="add_certified", action="store_true",
                   help="measure the certified path of the moduli scenes and put its rows into the table of "
                        "docs/performance.md (replacing earlier ones), then redraw the diagrams: no other run")
    args = p.parse_args(argv)
    docs = os.path.join(ROOT, "docs")
    if args.add_certified:
        add_certified_to_page(os.path.join(docs, "performance.md"), os.path.join(docs, "figures", "work_precision.png"))
        return 0
    if args.redraw:
        from bench_speed import measure

        redraw_page(os.path.join(docs, "performance.md"), os.path.join(docs, "figures", "work_precision.png"),
                    measure(quick=args.quick_speed))
        return 0
    if args.accuracy:
        write_accuracy(os.path.join(docs, "accuracy.md"), "python bench/bench_error_vs_time.py --accuracy")
        return 0
    t0 = time.perf_counter()
    if args.from_json:
        with open(args.from_json) as f:
            saved = json.load(f)
        rows, mem, elapsed = saved["rows"], saved["memory"], saved["elapsed"]
        speed = saved.get("speed")
        imp = import_time()    # cheap: measured afresh
    else:
        rows = run_performance(args.quick)
        from bench_speed import measure

        speed = measure(quick=args.quick or args.quick_speed)
        if args.quick:
            if args.plot:
                plot(rows, args.plot)
            return 0
        mem = {"error": "skipped (--no-memory)"} if args.no_memory else memory_sweep()
        if "error" not in mem:
            mem["auto"] = memory_sweep(method="auto")
        print(mem, flush=True)
        imp = import_time()
        print(imp, flush=True)
        elapsed = time.perf_counter() - t0
        if args.save:
            with open(args.save, "w") as f:
                json.dump({"rows": rows, "memory": mem, "import": imp, "elapsed": elapsed, "speed": speed,
                           "loadavg": os.getloadavg()[0]}, f, indent=1)
    os.makedirs(os.path.join(docs, "figures"), exist_ok=True)
    plot(rows, os.path.join(docs, "figures", "work_precision.png"))
    write_performance(rows, mem, imp, os.path.join(docs, "performance.md"), "python bench/bench_error_vs_time.py",
                      elapsed, speed)
    return 0


if __name__ == "__main__":
    sys.exit(main())
