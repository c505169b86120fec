"""Joint fits: several data sets sharing one material, their weights, and the Jacobian against 30 digits.

The Jacobian of the joint problem (exact columns for mu and eta, and for eta of creep; central differences
otherwise) is compared with central differences of the residuals evaluated independently: the library's
dimensional calls (creep, stress_history, startup, flow_curve, moduli) with the real material at 30 digits.
"""

from __future__ import annotations

import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from fit_data import MAKERS, TRUE, kind_of, start_off, truth  # noqa: E402
from vep_exact.creep import creep  # noqa: E402
from vep_exact.cycle_moduli import moduli  # noqa: E402
from vep_exact.families import make  # noqa: E402
from vep_exact.fitting import fit_measurements  # noqa: E402
from vep_exact.fitting.protocols import OBSERVED  # noqa: E402
from vep_exact.material import Material  # noqa: E402
from vep_exact.measurement import Measurement  # noqa: E402
from vep_exact.shear import flow_curve, startup  # noqa: E402
from vep_exact.stress_history import stress_history  # noqa: E402

DPS = 30


@pytest.mark.parametrize("family", ["heaviside", "linear", "power", "sin2"])
def test_creep_at_two_stresses_and_a_sweep_give_the_material(family):
    cr, sw = MAKERS["creep"](family), MAKERS["sweep"](family, n=20)
    p = truth(family)
    fix = {"n": 2.0} if family == "power" else None
    f = fit_measurements([cr, sw], kind_of(family), fix=fix,
                         start=start_off({k: v for k, v in p.items() if k != "n"}))
    assert f.success, f.message
    assert f.params == pytest.approx(p, rel=1e-8)
    n_c, m = len(cr), len(sw)
    assert f.problem.blocks == [(0, n_c), (n_c, n_c + m), (n_c + m, n_c + 2 * m)]
    assert [len(r) for r in f.residuals] == [1, 2] and [len(q) for q in f.predictions] == [1, 2]
    assert f.n_data == n_c + 2 * m and f.not_identified == ()
    assert all(v > 0 for k, v in f.stderr.items() if k in f.free)
    # a protocol not in the fit, predicted by the fitted material
    t = np.linspace(0.0, 0.3, 5)
    su = Measurement("startup", {"time": t, "rate": np.ones(5), "stress": np.zeros(5)})
    np.testing.assert_allclose(f.predict(su)[0], startup(f.material(), 1.0, t)[1], rtol=1e-12)


def test_a_flow_curve_joined_to_creep_is_identified():
    f = fit_measurements([MAKERS["creep"]("heaviside"), MAKERS["flow"]("heaviside"), MAKERS["startup"]("heaviside"),
                          MAKERS["recovery"]("heaviside")], start=start_off(TRUE))
    assert f.params == pytest.approx(TRUE, rel=1e-8) and f.not_identified == () and f.notes == ()


def test_every_data_set_counts_equally_whatever_its_number_of_points_and_weights_override():
    cr, fl = MAKERS["creep"]("heaviside"), MAKERS["flow"]("heaviside")
    twice = Measurement("flow", {k: np.r_[v, v] for k, v in fl.columns.items()})
    off = {"mu": 120.0, "eta": 4.0, "U_Y": 0.09}
    f1 = fit_measurements([cr, fl], start=off, max_nfev=1)
    f2 = fit_measurements([cr, twice], start=off, max_nfev=1)
    z = f1.problem.to_internal(off)

    def parts(pb, z):
        r = pb.resid(z)
        return [float(r[a:b] @ r[a:b]) for a, b in pb.blocks]

    a, b = parts(f1.problem, z), parts(f2.problem, f2.problem.to_internal(off))
    assert b == pytest.approx(a, rel=1e-13) and a[1] > 0
    f3 = fit_measurements([cr, fl], start=off, max_nfev=1, weights=[1.0 / len(cr), 3.0 / len(fl)])
    c = parts(f3.problem, f3.problem.to_internal(off))
    assert c == pytest.approx([a[0], 3 * a[1]], rel=1e-13)


# ----------------------------------------------------------------------------- the Jacobian at 30 digits
def _mp_material(kind, p):
    s = {k: mpmath.nstr(v, 40) for k, v in p.items()}
    shape = {k: s[k] for k in p if k not in ("mu", "eta", "U_Y")}
    return Material(s["mu"], s["eta"], make(kind, U_Y=s["U_Y"], **shape))


def _mp_params(pb, z):
    """Natural parameters at z computed in mp (the coordinates of vep_exact.fitting.parameters)."""
    with mpmath.workdps(DPS + 10):
        p = {}
        for k, v in zip(pb.free, z):
            v = mpmath.mpf(v)
            if k in ("mu", "U_Y", "n"):
                p[k] = mpmath.exp(v)
            elif k == "eta":
                p[k] = v * mpmath.mpf(pb.coords["eta"].scale)
        for k, v in zip(pb.free, z):
            if k == "U_y":
                p[k] = mpmath.mpf(v) * p["U_Y"]
    return p


def _mp_model(meas, mat):
    """Model values of a measurement by the direct dimensional call at 30 digits (a list per block)."""
    c = meas.columns
    if meas.protocol == "sweep":
        r = moduli(mat, list(c["gamma"]), omega=meas.conditions["omega"], dps=DPS)
        return [list(r.storage), list(r.loss)]
    if meas.protocol == "creep":
        out = [None] * len(meas)
        for s in np.unique(c["stress"]):
            idx = np.flatnonzero(c["stress"] == s)
            r = creep(mat, repr(float(s)), list(c["time"][idx]), dps=DPS)
            for i, v in zip(idx, r.strain):
                out[i] = v
        return [out]
    if meas.protocol == "recovery":
        t, s = c["time"], c["stress"]
        cut = [0] + [i + 1 for i in np.flatnonzero(np.diff(t) < 0)] + [len(t)]
        out = []
        for a, b in zip(cut[:-1], cut[1:]):
            tt, ss = t[a:b], s[a:b]
            steps = [(0, repr(float(ss[0])))] + [(repr(float(tt[i])), repr(float(ss[i])))
                                                  for i in range(1, len(tt)) if ss[i] != ss[i - 1]]
            out.extend(stress_history(mat, steps, list(tt), dps=DPS).strain)
        return [out]
    if meas.protocol == "startup":
        out = [None] * len(meas)
        for g in np.unique(c["rate"]):
            idx = np.flatnonzero(c["rate"] == g)
            _, s = startup(mat, repr(float(g)), list(c["time"][idx]), dps=DPS)
            for i, v in zip(idx, s):
                out[i] = v
        return [out]
    return [list(flow_curve(mat, list(c["rate"]), dps=DPS))]


def _mp_resid(pb, kind, measurements, p):
    mat = _mp_material(kind, {**{k: pb.p0[k] for k in pb.p0}, **p})
    out = []
    with mpmath.workdps(DPS):
        b = 0
        for meas in measurements:
            for vals, col in zip(_mp_model(meas, mat), OBSERVED[meas.protocol]):
                w = mpmath.sqrt(mpmath.mpf(pb.weights[pb.block_data[b]]))
                for v, d in zip(vals, meas[col]):
                    if pb.logs[b]:
                        out.append(w * mpmath.log(v / mpmath.mpf(d)))
                    else:
                        out.append(w * (v - mpmath.mpf(d)) / mpmath.mpf(pb.scales[b]))
                b += 1
    return out


def _mp_jacobian(pb, kind, measurements, z, h=mpmath.mpf("1e-10")):
    cols = []
    for i in range(len(z)):
        with mpmath.workdps(DPS + 10):  # the steps exactly (z_i + h would round to 53 bits at mpmath's default)
            zp = [mpmath.mpf(v) for v in z]
            zm = list(zp)
            zp[i] += h
            zm[i] -= h
        rp = _mp_resid(pb, kind, measurements, _mp_params(pb, zp))
        rm = _mp_resid(pb, kind, measurements, _mp_params(pb, zm))
        with mpmath.workdps(DPS):
            cols.append([float((a - b) / (2 * h)) for a, b in zip(rp, rm)])
    return np.array(cols).T


def _small(family):
    # quadrature families (general n, sin^2) are the slow ones at 30 digits: one creep stress, fewer rows
    # (their recovery columns are those of the creep segments, checked through the linear family)
    light = family in ("power_n", "sin2")
    return ([MAKERS["creep"](family, stresses=(30.0,) if light else (15.0, 30.0), n=4)]
            + ([] if light else [MAKERS["recovery"](family, tests=((20.0, 0.2),), n=3)])
            + [MAKERS["startup"](family, n=4), MAKERS["sweep"](family, n=2 if light else 4), MAKERS["flow"](family, n=6)])


@pytest.mark.parametrize("family,offset", [("linear", 1.3), ("linear", 0.8), ("power_n", 1.2), ("sin2", 0.9)])
def test_the_jacobian_matches_central_differences_at_30_digits(family, offset):
    kind = kind_of(family)
    ms = _small(family)
    p = {k: v * offset ** (i + 1) for i, (k, v) in enumerate(truth(family).items())}
    if "U_y" in p:
        p["U_y"] = 0.4 * p["U_Y"]
    f = fit_measurements(ms, kind, start=p, max_nfev=1)
    pb = f.problem
    z = pb.to_internal(p)
    J = pb.jac(z)
    Jmp = _mp_jacobian(pb, kind, ms, z)
    assert J.shape == Jmp.shape == (pb.size, len(pb.free))
    for i, k in enumerate(pb.free):
        scale = np.max(np.abs(Jmp[:, i]))
        assert scale > 0
        np.testing.assert_allclose(J[:, i], Jmp[:, i], rtol=0, atol=2e-7 * scale, err_msg=k)
    # the exact columns (mu, eta of the sweep, start-up and flow rows; eta of creep) to rounding
    exact_rows = np.concatenate([np.arange(a, b) for (a, b), d in zip(pb.blocks, pb.block_data)
                                 if ms[d].protocol in ("sweep", "startup", "flow")])
    for k in ("mu", "eta"):
        i = pb.free.index(k)
        np.testing.assert_allclose(J[exact_rows, i], Jmp[exact_rows, i], rtol=1e-9,
                                   atol=1e-12 * np.max(np.abs(Jmp[:, i])))
    creep_rows = np.arange(*pb.blocks[0])
    i = pb.free.index("eta")
    np.testing.assert_allclose(J[creep_rows, i], Jmp[creep_rows, i], rtol=1e-9,
                               atol=1e-12 * np.max(np.abs(Jmp[:, i])))


def test_the_joint_covariance_matches_the_scatter_of_noisy_joint_fits():
    """Creep (noise 1 % of its RMS strain) and a sweep (3 % log-normal noise) of different noise levels: the
    per-data-set variances and the sandwich covariance against the spread of 20 seeded fits."""
    rng = np.random.default_rng(3)
    cr, sw = MAKERS["creep"]("heaviside"), MAKERS["sweep"]("heaviside", n=12)
    rms = np.sqrt(np.mean(cr["strain"] ** 2))
    est, errs, noise = [], [], []
    for _ in range(20):
        c = Measurement("creep", {**cr.columns, "strain": cr["strain"] + 0.01 * rms * rng.standard_normal(len(cr))})
        s = Measurement("sweep", {"gamma": sw["gamma"], "Gp": sw["Gp"] * np.exp(0.03 * rng.standard_normal(12)),
                                  "Gpp": sw["Gpp"] * np.exp(0.03 * rng.standard_normal(12))}, sw.conditions)
        f = fit_measurements([c, s], start=TRUE)
        est.append([f.params[k] for k in ("mu", "eta", "U_Y")])
        errs.append([f.stderr[k] for k in ("mu", "eta", "U_Y")])
        noise.append(f.noise)
    spread, typical = np.std(est, axis=0, ddof=1), np.median(errs, axis=0)
    assert np.all(typical > 0.55 * spread) and np.all(typical < 1.8 * spread), (typical, spread)
    np.testing.assert_allclose(np.median(noise, axis=0), [0.01, 0.03], rtol=0.25)


def test_waveform_data_sets_go_through_the_forward_waveform_functions(monkeypatch):
    """The plumbing of the two waveform protocols (lazy import, exact mu and eta columns, the cache of U), with
    stand-in functions of the published names: U = U_Y tanh(strain/U_Y) for the strain-controlled one and the
    Kelvin-Voigt strain of a sine stress for the stress-controlled one."""
    import types

    def parts(material, meas):
        UY = material.U_Y
        t, e = meas["time"], meas["strain"]
        w = meas.conditions["omega"]
        return UY * np.tanh(e / UY), 0.4 * w * np.cos(w * t)

    def strain(material, meas):
        lam = float(material.eta) / float(material.mu)
        w, t = meas.conditions["omega"], meas["time"]
        s0 = np.max(np.abs(meas["stress"])) / (float(material.mu) * material.U_Y)
        return material.U_Y * s0 * (np.sin(w * t) - lam * w * np.cos(w * t)) / (1 + (lam * w) ** 2)

    stub = types.ModuleType("vep_exact.fitting.forward_waveform")
    stub.strain_waveform_parts, stub.stress_waveform_strain = parts, strain
    monkeypatch.setitem(sys.modules, "vep_exact.fitting.forward_waveform", stub)
    mat = Material(100.0, 5.0, make("heaviside", U_Y=0.1))
    t = np.linspace(0.0, np.pi, 40)
    e = 0.4 * np.sin(2.0 * t)
    U, rate = parts(mat, Measurement("waveform", {"time": t, "strain": e, "stress": e}, {"omega": 2.0}))
    wf = Measurement("waveform", {"time": t, "strain": e, "stress": 100.0 * U + 5.0 * rate}, {"omega": 2.0})
    sig = 30.0 * np.sin(2.0 * t)
    sw = Measurement("stress_waveform", {"time": t, "stress": sig, "strain": np.zeros(40)}, {"omega": 2.0})
    sw = Measurement("stress_waveform", {"time": t, "stress": sig, "strain": strain(mat, sw)}, {"omega": 2.0})
    f = fit_measurements([wf, sw], start=start_off(TRUE))
    assert f.params == pytest.approx(TRUE, rel=1e-8), f.message
    np.testing.assert_allclose(f.predict(wf)[0], wf["stress"], rtol=1e-9)
    pb = f.problem
    z = pb.to_internal({"mu": 130.0, "eta": 4.0, "U_Y": 0.12})
    J = pb.jac(z)
    for i in range(3):  # the exact columns (mu, eta) and the differences (U_Y) against central differences
        h = 1e-6
        zp, zm = z.copy(), z.copy()
        zp[i] += h
        zm[i] -= h
        np.testing.assert_allclose(J[:, i], (pb.resid(zp) - pb.resid(zm)) / (2 * h), rtol=0,
                                   atol=1e-7 * np.max(np.abs(J[:, i])))
