"""Write the example data files of this folder from the library's forward solutions of one material.

Run from the repository root: ``python3 examples/instruments/make_examples.py``.  Every file is
noise-free data of MATERIAL below (mu = 100 Pa, eta = 0.5 Pa s, power-law yield function U_Y = 0.2,
n = 2), computed in float64 by the library and printed with 17 significant digits, in the
layout of an instrument export or of the plain CSV contract of :mod:`vep_exact.instruments`:

* ``trios_amplitude_sweep.txt``, ``trios_creep.txt``, ``trios_laos.txt``: TA Instruments TRIOS
  "Export to LIMS" text (tab separated, ``[step]`` sections; strain in percent);
* ``rheocompass_amplitude_sweep.csv`` (UTF-16, decimal commas), ``rheocompass_flow_curve.csv``,
  ``rheocompass_creep.csv`` (stress in kPa): Anton Paar RheoCompass CSV exports;
* ``sweep.csv``, ``creep.csv``, ``recovery.csv``, ``startup.csv``, ``flow.csv``, ``waveform.csv``,
  ``stress_waveform.csv``: plain CSV, one per protocol, with units lines or units in the header.

The tests (tests/test_instruments.py) read them back and compare with the same forward solutions.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent.parent))

from vep_exact import Material, PowerLaw, flow_curve, moduli, recovery, startup, stress_oscillation  # noqa: E402
from vep_exact.creep import creep  # noqa: E402
from vep_exact.waveform import waveform  # noqa: E402

MATERIAL = Material(100.0, 0.5, PowerLaw(0.2, 2))
OMEGA = 2 * math.pi                       # 1 Hz
SWEEP_GAMMA = np.logspace(-2, 0, 7)
CREEP_STRESSES = (10.0, 30.0)
CREEP_TIMES = np.linspace(0.0, 2.0, 9)
RECOVERY = (30.0, 1.0, np.linspace(0.0, 3.0, 13))      # stress, loading time, times
STARTUP_RATE, STARTUP_TIMES = 0.5, np.linspace(0.0, 2.0, 9)
FLOW_RATES = np.logspace(-2, 2, 9)
WAVE_GAMMA, WAVE_POINTS = 0.5, 32
STRESS_WAVE_SIGMA0 = 30.0


def f17(x):
    return repr(float(x)) if float(x) != 0 else "0"


def sweep_values():
    r = moduli(MATERIAL, SWEEP_GAMMA, OMEGA)
    return SWEEP_GAMMA, np.asarray(r.storage, float), np.asarray(r.loss, float)


def creep_values(sigma):
    return CREEP_TIMES, np.asarray(creep(MATERIAL, sigma, CREEP_TIMES).strain, float)


def recovery_values():
    sigma, t_load, times = RECOVERY
    r = recovery(MATERIAL, sigma, t_load, times)
    return times, np.asarray(r.strain, float), np.where(times < t_load, sigma, 0.0)


def startup_values():
    return STARTUP_TIMES, np.asarray(startup(MATERIAL, STARTUP_RATE, STARTUP_TIMES)[1], float)


def flow_values():
    return FLOW_RATES, np.asarray(flow_curve(MATERIAL, FLOW_RATES), float)


def waveform_values():
    w = waveform(MATERIAL, WAVE_GAMMA, OMEGA, points_per_cycle=WAVE_POINTS, cycles=1, analysis=False)
    return np.asarray(w.t, float), np.asarray(w.strain, float), np.asarray(w.stress, float)


def stress_waveform_values():
    r = stress_oscillation(MATERIAL, STRESS_WAVE_SIGMA0, OMEGA)
    t = np.arange(WAVE_POINTS) * (2 * math.pi / OMEGA) / WAVE_POINTS
    _, _, strain = r.evaluate(t)
    return t, STRESS_WAVE_SIGMA0 * np.sin(OMEGA * t), np.asarray(strain, float)


OUT = [HERE]


def _write(name, text, encoding="utf-8"):
    (OUT[0] / name).write_bytes(text.replace("\n", "\r\n").encode(encoding) if encoding == "utf-16"
                              else text.encode(encoding))


TRIOS_HEAD = ("Filename\tvep_exact_example.tri\nInstrument serial number\t0000-0000\nInstrument name\tDiscovery HR-2\n"
              "operator\tvep_exact\nrundate\t2026-12-17\nSample name\tsynthetic foam (vep_exact forward solution)\n"
              "Geometry name\t40 mm parallel plate\nTA Instruments LIMS export format version\t1.0\n\n")


def _trios_step(name, columns, units, rows):
    out = ["[step]", f"Step name\t{name}", f"Number of points\t{len(rows)}",
           "Variables\t" + "\t".join(columns), "\t" + "\t".join(units)]
    out += ["Data point\t" + "\t".join(r) for r in rows]
    return "\n".join(out) + "\n\n"


def trios_files():
    g, gp, gpp = sweep_values()
    rows = [[f17(100 * a), f17(b), f17(c), f17(OMEGA), "25"] for a, b, c in zip(g, gp, gpp)]
    _write("trios_amplitude_sweep.txt", TRIOS_HEAD + _trios_step(
        "Amplitude sweep - 1", ["Oscillation strain", "Storage modulus", "Loss modulus", "Angular frequency",
                                "Temperature"], ["%", "Pa", "Pa", "rad/s", "°C"], rows))
    text = TRIOS_HEAD + _trios_step("Conditioning Sample - 1", ["Time", "Temperature"], ["s", "°C"],
                                    [["0", "25"], ["10", "25"]])
    for k, s in enumerate(CREEP_STRESSES, start=1):
        t, e = creep_values(s)
        rows = [[f17(a), f17(100 * b), f17(s), "25"] for a, b in zip(t, e)]
        text += _trios_step(f"Creep - {k}", ["Step time", "Strain", "Stress", "Temperature"], ["s", "%", "Pa", "°C"],
                            rows)
    _write("trios_creep.txt", text)
    t, e, s = waveform_values()
    rows = [[f17(a), f17(100 * b), f17(c), f17(OMEGA)] for a, b, c in zip(t, e, s)]
    _write("trios_laos.txt", TRIOS_HEAD + _trios_step(
        "Arbitrary Wave - 1", ["Step time", "Strain", "Stress", "Angular frequency"], ["s", "%", "Pa", "rad/s"], rows))


def _rc(result, columns, units, rows, comma=False, interval=1):
    fmt = (lambda v: v.replace(".", ",")) if comma else (lambda v: v)
    out = [f"Result:\t{result}", f"Interval and data points:\t{interval}\t{len(rows)}",
           "Interval data:\tPoint No.\t" + "\t".join(columns) + "\tStatus",
           "\t" * (len(columns) + 2), "\t\t" + "\t".join(f"[{u}]" for u in units) + "\t[]"]
    out += ["\t" + str(i + 1) + "\t" + "\t".join(fmt(v) for v in r) + "\tDy_auto" for i, r in enumerate(rows)]
    return "\n".join(out) + "\n"


def rheocompass_files():
    head = "Project:\tvep_exact examples\nTest:\t{}\n"
    g, gp, gpp = sweep_values()
    rows = [[f17(100 * a), f17(b), f17(c), "1"] for a, b, c in zip(g, gp, gpp)]
    _write("rheocompass_amplitude_sweep.csv", head.format("Amplitude sweep") + _rc(
        "Amplitude sweep 1", ["Shear Strain", "Storage Modulus", "Loss Modulus", "Frequency"],
        ["%", "Pa", "Pa", "Hz"], rows, comma=True), encoding="utf-16")
    r, s = flow_values()
    rows = [[f17(a), f17(b), f17(b / a)] for a, b in zip(r, s)]
    _write("rheocompass_flow_curve.csv", head.format("Flow curve") + _rc(
        "Flow curve 1", ["Shear Rate", "Shear Stress", "Viscosity"], ["1/s", "Pa", "Pa·s"], rows), encoding="utf-16")
    text = head.format("Creep")
    for k, sig in enumerate(CREEP_STRESSES, start=1):
        t, e = creep_values(sig)
        rows = [[f17(a), f17(100 * b), f17(sig / 1000)] for a, b in zip(t, e)]
        text += _rc(f"Creep {k}", ["Time", "Shear Strain", "Shear Stress"], ["s", "%", "kPa"], rows)
    _write("rheocompass_creep.csv", text, encoding="utf-16")


def _csv(name, header, rows, comments=(), units=None):
    lines = [f"# {c}" for c in comments] + [",".join(header)] + ([",".join(units)] if units else [])
    lines += [",".join(r) for r in rows]
    _write(name, "\n".join(lines) + "\n")


def plain_files():
    note = "noise-free data of vep_exact's Material(100, 0.5, PowerLaw(0.2, 2)); see make_examples.py"
    g, gp, gpp = sweep_values()
    _csv("sweep.csv", ["gamma", "Gp", "Gpp", "frequency"], [[f17(a), f17(b), f17(c), "1"] for a, b, c in zip(g, gp, gpp)],
         [note], ["1", "Pa", "Pa", "Hz"])
    rows = []
    for s in CREEP_STRESSES:
        t, e = creep_values(s)
        rows += [[f17(a), f17(100 * b), f17(s / 1000)] for a, b in zip(t, e)]
    _csv("creep.csv", ["time", "strain", "stress"], rows, [note, "two creep tests, 10 Pa and 30 Pa"], ["s", "%", "kPa"])
    t, e, s = recovery_values()
    _csv("recovery.csv", ["time", "strain", "stress"], [[f17(a), f17(b), f17(c)] for a, b, c in zip(t, e, s)],
         [note, "30 Pa for 1 s, then 0"], ["s", "1", "Pa"])
    t, s = startup_values()
    _csv("startup.csv", ["Time (ms)", "Shear stress (Pa)", "Shear rate (1/s)"],
         [[f17(1000 * a), f17(b), f17(STARTUP_RATE)] for a, b in zip(t, s)], [note])
    r, s = flow_values()
    _csv("flow.csv", ["shear rate", "shear stress"], [[f17(a), f17(1000 * b)] for a, b in zip(r, s)], [note],
         ["1/s", "mPa"])
    t, e, s = waveform_values()
    _csv("waveform.csv", ["time", "strain", "stress"], [[f17(a), f17(b), f17(c)] for a, b, c in zip(t, e, s)],
         [note, "omega = 1 Hz"])
    t, s, e = stress_waveform_values()
    _csv("stress_waveform.csv", ["time", "stress", "strain"], [[f17(a), f17(b), f17(c)] for a, b, c in zip(t, s, e)],
         [note, f"omega = {f17(OMEGA)}", "control = stress"])


def main(out=None):
    """Write every example file into ``out`` (default: this folder)."""
    OUT[0] = Path(out) if out is not None else HERE
    trios_files()
    rheocompass_files()
    plain_files()


if __name__ == "__main__":
    main()
