"""Crude starting values of mu, eta and U_Y from each protocol's data, so that a fit needs no user start.

Each estimate reads the data as the limiting forms of the model do:

* sweep: the paper's recipe (:func:`.recipe.recipe`: G' plateau, G''/omega at low amplitude,
  crossing of the plateau and the G' ~ gamma^(-3/2) asymptote);
* start-up: sigma(0) = eta rate, the initial slope d sigma/dt = mu rate, the plateau
  mu U_Y + eta rate;
* flow: the least-squares line sigma = mu U_Y sign(rate) + eta rate (U_Y taken as 0.1 when no
  other data set gives it: a flow curve does not identify it);
* creep: the late-time rate (sigma - mu U_Y)/eta over the tests (one line through the rates of
  the tests above yield, or sigma/eta for one test), the late-time intercept of strain for U_Y;
* recovery and waveforms: the least-squares fit of the observed column by a Kelvin-Voigt body
  (stress = mu strain + eta rate, rates by finite differences), U_Y a third of the largest strain.

Estimates are combined in the order sweep, start-up, waveform, creep, recovery, flow (the first
data set that gives a parameter sets it).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidParameter

__all__ = ["crude_start"]

_ORDER = ("sweep", "startup", "waveform", "stress_waveform", "creep", "recovery", "flow")


def _pos(x, default):
    x = float(x)
    return x if math.isfinite(x) and x > 0 else default


def _sweep(m, kind, keywords):
    from .recipe import as_sweep, recipe

    om = m.columns.get("omega")
    sw = as_sweep(m["gamma"], m["Gp"], m["Gpp"], om).sorted()
    omega = float(m.conditions.get("omega", 1.0)) if om is None else 1.0
    try:
        r = recipe(sw, omega=omega, yield_function=kind, **keywords)
        return {"mu": r.mu, "eta": r.eta, "U_Y": r.U_Y}
    except InvalidParameter:
        w = sw.omega_or(omega)
        return {"mu": float(sw.Gp[0]), "eta": float(sw.Gpp[0] / w[0]), "U_Y": float(sw.gamma[len(sw) // 2])}


def _startup(m):
    t, s, rate = m["time"], m["stress"], m["rate"]
    i = np.argsort(t)
    t, s, rate = t[i], s[i], rate[i]
    r0 = float(rate[0]) if rate[0] != 0 else 1.0
    eta = _pos(s[0] / r0, 0.0) if t[0] == 0 else 0.0
    k = min(2, len(t) - 1)
    mu = _pos((s[k] - s[0]) / (r0 * (t[k] - t[0])) if k > 0 and t[k] > t[0] else np.nan, 1.0)
    plateau = float(s[-1]) - eta * r0
    return {"mu": mu, "eta": eta, "U_Y": _pos(plateau / (mu * r0 / abs(r0)), 0.1)}


def _flow(m):
    rate, s = m["rate"], m["stress"]
    A = np.vstack([np.sign(rate), rate]).T
    (a, eta), *_ = np.linalg.lstsq(A, s, rcond=None)
    return {"yield_stress": _pos(a, float(np.max(np.abs(s))) / 2), "eta": _pos(eta, 0.0)}


def _creep(m):
    t, s, e = m["time"], m["stress"], m["strain"]
    rates, stresses, intercepts = [], [], []
    for v in np.unique(s):
        idx = np.flatnonzero(s == v)
        idx = idx[np.argsort(t[idx])]
        if idx.size < 4:
            continue
        tail = idx[-max(2, idx.size // 4):]
        slope, icpt = np.polyfit(t[tail], e[tail], 1) if np.ptp(t[tail]) > 0 else (0.0, e[tail[-1]])
        rates.append(slope)
        stresses.append(v)
        intercepts.append(icpt)
    if not rates:
        return {}
    rates, stresses = np.abs(np.array(rates)), np.abs(np.array(stresses))
    flowing = rates > 1e-12 * max(1.0, float(rates.max()))
    if np.count_nonzero(flowing) >= 2:
        inv_eta, c = np.polyfit(stresses[flowing], rates[flowing], 1)
        eta = _pos(1.0 / inv_eta, 1.0) if inv_eta > 0 else float(stresses.max() / rates.max())
        ystress = _pos(-c * eta, float(stresses.min()) / 2)
    elif np.any(flowing):
        eta = float(stresses[flowing][0] / rates[flowing][0])
        ystress = float(stresses[flowing][0]) / 2
    else:
        return {"U_Y": _pos(np.max(np.abs(intercepts)), 0.1)}
    UY = _pos(np.max(np.abs(np.array(intercepts)[flowing])), 0.1)
    return {"mu": ystress / UY, "eta": eta, "U_Y": UY}


def _kelvin_voigt(t, strain, stress):
    """(mu, eta) of stress = mu strain + eta d strain/dt by least squares (rates by finite differences)."""
    rate = np.gradient(strain, t) if np.all(np.diff(t) > 0) else np.zeros_like(t)
    A = np.vstack([strain, rate]).T
    (mu, eta), *_ = np.linalg.lstsq(A, stress, rcond=None)
    return mu, eta


def _series(m):
    t, e, s = m["time"], m["strain"], m["stress"]
    out = {"U_Y": _pos(np.max(np.abs(e)) / 3, 0.1)}
    if len(t) >= 3:
        try:
            mu, eta = _kelvin_voigt(t, e, s)
        except np.linalg.LinAlgError:
            return out
        if mu > 0:
            out["mu"] = float(mu)
        if eta > 0:
            out["eta"] = float(eta)
    return out


def crude_start(measurements, kind, keywords) -> dict:
    """mu, eta, U_Y estimated from the data sets (the first data set in :data:`_ORDER` that gives each).

    Examples
    --------
    >>> from vep_exact.measurement import Measurement
    >>> crude_start([Measurement("flow", {"rate": [1.0, 2.0], "stress": [3.0, 4.0]})], "heaviside", {})
    {'mu': 20.0, 'eta': 1.0, 'U_Y': 0.1}
    """
    found = {}
    ystress = None
    for proto in _ORDER:
        for m in measurements:
            if m.protocol != proto:
                continue
            if proto == "sweep":
                est = _sweep(m, kind, keywords)
            elif proto == "startup":
                est = _startup(m)
            elif proto == "flow":
                est = _flow(m)
            elif proto == "creep":
                est = _creep(m)
            else:
                est = _series(m)
            if "yield_stress" in est:
                ystress = ystress or est.pop("yield_stress")
            for k, v in est.items():
                if k not in found and v is not None and math.isfinite(v) and v >= 0:
                    found[k] = float(v)
    UY = found.setdefault("U_Y", 0.1)
    if "mu" not in found:
        found["mu"] = (ystress / UY) if ystress else 1.0
    found.setdefault("eta", 1e-3 * found["mu"])
    if found["eta"] <= 0:
        found["eta"] = 1e-3 * found["mu"]
    return {"mu": found["mu"], "eta": found["eta"], "U_Y": found["U_Y"]}
