"""Noise-free synthetic data of every protocol, made by the library's dimensional forward paths at 30 digits.

The fits go through the unit material and the scale invariance (vep_exact.fitting.protocols); these data do
not: each is the direct call (creep, stress_history, startup, flow_curve, moduli) with the real material in an
mp context of 30 digits, then rounded to float64.
"""

from __future__ import annotations

import numpy as np

from vep_exact.creep import creep
from vep_exact.cycle_moduli import moduli
from vep_exact.families import make
from vep_exact.material import Material
from vep_exact.measurement import Measurement
from vep_exact.shear import flow_curve, startup
from vep_exact.stress_history import stress_history

DPS = 30
#: the true material: mu (Pa), eta (Pa s), U_Y; shapes per family (natural units)
TRUE = {"mu": 100.0, "eta": 5.0, "U_Y": 0.1}
FAMILIES = {
    "heaviside": {},
    "linear": {"U_y": 0.03},
    "power": {"n": 2.0},
    "power_n": {"n": 2.5},
    "sin2": {},
}


def kind_of(family):
    return "power" if family == "power_n" else family


def truth(family):
    return {**TRUE, **FAMILIES[family]}


def material(family, exact=True):
    """The true material; with ``exact`` its numbers as decimal strings (read exactly by the mp context)."""
    p = truth(family)
    conv = repr if exact else float
    shape = {k: conv(v) for k, v in FAMILIES[family].items()}
    return Material(conv(p["mu"]), conv(p["eta"]), make(kind_of(family), U_Y=conv(p["U_Y"]), **shape))


def _f(a):
    return np.array([float(x) for x in np.atleast_1d(a)])


def sweep(family, n=24, omega=2.0):
    gamma = TRUE["U_Y"] * np.geomspace(0.05, 20.0, n)
    r = moduli(material(family), gamma, omega=omega, dps=DPS)
    return Measurement("sweep", {"gamma": gamma, "Gp": _f(r.storage), "Gpp": _f(r.loss)}, {"omega": omega})


def creep_data(family, stresses=(15.0, 30.0), n=20, t_end=0.5):
    t = np.linspace(0.0, t_end, n)
    cols = {"time": [], "stress": [], "strain": []}
    for s in stresses:
        r = creep(material(family), repr(s), t, dps=DPS)
        cols["time"].append(t)
        cols["stress"].append(np.full(n, s))
        cols["strain"].append(_f(r.strain))
    return Measurement("creep", {k: np.concatenate(v) for k, v in cols.items()})


def recovery_data(family, tests=((20.0, 0.25), (40.0, 0.15)), n=12, t_end=0.5):
    """Creep-recovery tests one after the other (time restarts at 0); a row sits at each removal time."""
    cols = {"time": [], "stress": [], "strain": []}
    for s, t1 in tests:
        t = np.r_[np.linspace(0.0, t1, n)[:-1], np.linspace(t1, t_end, n)]
        r = stress_history(material(family), [(0, repr(t1), repr(s))], t, dps=DPS)
        cols["time"].append(t)
        cols["stress"].append(np.where(t < t1, s, 0.0))
        cols["strain"].append(_f(r.strain))
    return Measurement("recovery", {k: np.concatenate(v) for k, v in cols.items()})


def startup_data(family, rates=(0.5, 2.0), n=15, t_end=0.6):
    t = np.linspace(0.0, t_end, n)
    cols = {"time": [], "rate": [], "stress": []}
    for g in rates:
        _, s = startup(material(family), repr(g), list(t), dps=DPS)
        cols["time"].append(t)
        cols["rate"].append(np.full(n, g))
        cols["stress"].append(_f(s))
    return Measurement("startup", {k: np.concatenate(v) for k, v in cols.items()})


def flow_data(family, n=20):
    rates = np.r_[-np.geomspace(0.01, 10.0, n // 2), np.geomspace(0.01, 10.0, n - n // 2)]
    s = flow_curve(material(family), list(rates), dps=DPS)
    return Measurement("flow", {"rate": rates, "stress": _f(s)})


MAKERS = {"sweep": sweep, "creep": creep_data, "recovery": recovery_data, "startup": startup_data, "flow": flow_data}


def start_off(p, factor=3.0):
    """Every parameter a factor off the truth, alternately times and divided by ``factor``."""
    out = {}
    for i, (k, v) in enumerate(p.items()):
        out[k] = v * factor if i % 2 == 0 else v / factor
    return out


def waveform_data(family, gamma=0.25, omega=3.0, n=48, t0=0.37):
    """A strain-controlled waveform in its periodic state, sampled over 1.5 cycles from an arbitrary clock
    origin: the library's waveform at 30 digits (its own sampling grid, shifted by t0 on the data clock)."""
    from vep_exact.waveform import waveform

    w = waveform(material(family), repr(gamma), repr(omega), points_per_cycle=32, cycles=2, analysis=False, dps=DPS)
    t, strain, stress = _f(w.t)[:n], _f(w.strain)[:n], _f(w.stress)[:n]
    return Measurement("waveform", {"time": t + t0, "strain": strain, "stress": stress},
                       {"omega": omega, "phase": repr(-omega * t0)})


def stress_waveform_data(family, sigma0=14.0, omega=3.0, n=40):
    """A stress-controlled waveform in its periodic state: the exact periodic stress oscillation at 30 digits."""
    from vep_exact.context import mp
    from vep_exact.stress_history import stress_oscillation

    ctx = mp(DPS)
    r = stress_oscillation(material(family), repr(sigma0), repr(omega), dps=DPS)
    t = [ctx.mpf(3) * ctx.pi / (ctx.mpf(omega) * n) * k for k in range(n)]   # 1.5 periods
    _, _, strain = r.evaluate(t)
    stress = [ctx.mpf(sigma0) * ctx.sin(ctx.mpf(omega) * x) for x in t]
    return Measurement("stress_waveform", {"time": _f(t), "stress": _f(stress), "strain": _f(strain) + 0.01},
                       {"omega": omega})


MAKERS.update({"waveform": waveform_data, "stress_waveform": stress_waveform_data})
