"""Fits of one protocol at a time: the forward models against the dimensional calls, recovery of noise-free data.

The forward models of vep_exact.fitting.protocols go through the unit material and the scale invariance;
each is checked here against the library's direct call with the real material (float64), and the fits
recover the parameters of 30-digit data (tests/fit_data.py) to 1e-8 from a start a factor 3 off.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from fit_data import FAMILIES, MAKERS, TRUE, kind_of, material, start_off, truth  # noqa: E402
from vep_exact.creep import creep  # noqa: E402
from vep_exact.cycle_moduli import moduli  # noqa: E402
from vep_exact.errors import InvalidParameter  # noqa: E402
from vep_exact.fitting import ProtocolFit, fit_measurements  # noqa: E402
from vep_exact.fitting.parameters import shape_names, unit_of  # noqa: E402
from vep_exact.fitting.protocols import forward_model  # noqa: E402
from vep_exact.measurement import Measurement  # noqa: E402
from vep_exact.shear import flow_curve, startup  # noqa: E402
from vep_exact.stress_history import stress_history  # noqa: E402


def _evaluate(family, meas, p=None):
    p = truth(family) if p is None else p
    kind = kind_of(family)
    unit = unit_of({k: p[k] for k in shape_names(kind)}, p["U_Y"])
    return forward_model(meas).evaluate(kind, p, unit)


# ----------------------------------------------------------------------------- the scaling
@pytest.mark.parametrize("family", list(FAMILIES))
def test_forward_models_equal_the_dimensional_calls(family):
    """Unit material + scale invariance == the direct call with the real material (float64 both)."""
    mat = material(family, exact=False)
    t = np.linspace(0.0, 0.4, 9)
    # creep at two stresses (rows of the two tests interleaved: the model groups them)
    sig = np.r_[np.full(9, 7.0), np.full(9, 25.0)]
    tt = np.r_[t, t]
    order = np.argsort(tt, kind="stable")
    m = Measurement("creep", {"time": tt[order], "stress": sig[order], "strain": np.zeros(18)})
    (got,), exact = _evaluate(family, m)
    want = np.r_[creep(mat, 7.0, t).strain, creep(mat, 25.0, t).strain][order]
    np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-14)
    rate = np.r_[creep(mat, 7.0, t).strain_rate, creep(mat, 25.0, t).strain_rate][order]
    np.testing.assert_allclose(exact["eta"][0], -(tt[order] / 5.0) * rate, rtol=1e-11, atol=1e-14)
    # recovery: two tests, the second where time decreases
    t1 = np.r_[np.linspace(0, 0.2, 5)[:-1], np.linspace(0.2, 0.5, 6)]
    m = Measurement("recovery", {"time": np.r_[t1, t1], "strain": np.zeros(20),
                                 "stress": np.r_[np.where(t1 < 0.2, 30.0, 0.0), np.where(t1 < 0.2, 5.0, -4.0)]})
    (got,), _ = _evaluate(family, m)
    want = np.r_[stress_history(mat, [(0, 0.2, 30.0)], t1).strain,
                 stress_history(mat, [(0, 5.0), (0.2, -4.0)], t1).strain]
    np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-14)
    # start-up at two rates, flow curve, sweep
    m = Measurement("startup", {"time": np.r_[t, t], "rate": np.repeat([0.3, -2.0], 9), "stress": np.zeros(18)})
    (got,), _ = _evaluate(family, m)
    want = np.r_[startup(mat, 0.3, t)[1], startup(mat, -2.0, t)[1]]
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    rates = np.array([-3.0, -0.1, 0.2, 5.0])
    (got,), _ = _evaluate(family, Measurement("flow", {"rate": rates, "stress": np.zeros(4)}))
    np.testing.assert_allclose(got, flow_curve(mat, rates), rtol=1e-14)
    g = 0.1 * np.geomspace(0.1, 10, 7)
    om = np.linspace(0.5, 3.0, 7)
    (gp, gpp), _ = _evaluate(family, Measurement("sweep", {"gamma": g, "Gp": g, "Gpp": g, "omega": om}))
    want = [moduli(mat, [x], omega=w) for x, w in zip(g, om)]
    np.testing.assert_allclose(gp, [float(r.storage[0]) for r in want], rtol=1e-11)
    np.testing.assert_allclose(gpp, [float(r.loss[0]) for r in want], rtol=1e-11)


# ----------------------------------------------------------------------------- recovery of the parameters
CASES = [(f, proto) for f in FAMILIES for proto in ("sweep", "creep", "recovery", "startup")]


@pytest.mark.parametrize("family,protocol", CASES)
def test_noise_free_data_are_recovered_from_a_start_three_times_off(family, protocol):
    meas = MAKERS[protocol](family)
    p = truth(family)
    kind = kind_of(family)
    fix = {"n": 2.0} if family == "power" else None
    start = start_off({k: v for k, v in p.items() if not (fix and k in fix)})
    f = fit_measurements([meas], kind, fix=fix, start=start)
    assert isinstance(f, ProtocolFit) and f.success, f.message
    for k, v in p.items():
        assert f.params[k] == pytest.approx(v, rel=1e-8, abs=1e-12), (k, f.params, f.message)
    assert f.not_identified == ()
    # the fitted material predicts the data (and the residuals vanish)
    np.testing.assert_allclose(np.concatenate(f.predict(meas)), np.concatenate(meas_observed(meas)),
                               rtol=1e-7, atol=1e-9 * np.max(np.abs(np.concatenate(meas_observed(meas)))))


def meas_observed(meas):
    from vep_exact.fitting.protocols import OBSERVED

    return [meas[c] for c in OBSERVED[meas.protocol]]


@pytest.mark.parametrize("family", list(FAMILIES))
def test_a_flow_curve_gives_the_yield_stress_and_eta_and_says_the_rest_is_not_identified(family):
    meas = MAKERS["flow"](family)
    p = truth(family)
    f = fit_measurements([meas], kind_of(family), start=start_off(p))
    assert f.params["mu"] * f.params["U_Y"] == pytest.approx(TRUE["mu"] * TRUE["U_Y"], rel=1e-8)
    assert f.params["eta"] == pytest.approx(TRUE["eta"], rel=1e-8)
    assert {"mu", "U_Y"} <= set(f.not_identified)
    assert set(f.not_identified) == set(f.free) - {"eta"}
    assert any("mu*U_Y" in n for n in f.notes)
    assert f.stderr["mu"] == np.inf and np.isfinite(f.stderr["eta"])


@pytest.mark.parametrize("family,protocol", [(f, p) for f in ("heaviside", "linear")
                                              for p in ("sweep", "creep", "recovery", "startup")])
def test_the_crude_start_is_enough(family, protocol):
    f = fit_measurements([MAKERS[protocol](family)], kind_of(family))
    assert f.params == pytest.approx(truth(family), rel=1e-8), f.message


def test_the_uncertainties_of_noisy_creep_data_match_the_scatter_of_the_estimates():
    """The covariance of one fit against the spread of 30 fits of independently noisy copies (noise of 1 % of
    the RMS strain, the same at every row, as the residuals assume)."""
    rng = np.random.default_rng(7)
    clean = MAKERS["creep"]("heaviside")
    est, errs = [], []
    for _ in range(30):
        e = clean["strain"] + 0.01 * np.sqrt(np.mean(clean["strain"] ** 2)) * rng.standard_normal(len(clean))
        m = Measurement("creep", {**clean.columns, "strain": e})
        f = fit_measurements([m], "heaviside", start=TRUE)
        est.append([f.params[k] for k in ("mu", "eta", "U_Y")])
        errs.append([f.stderr[k] for k in ("mu", "eta", "U_Y")])
    spread = np.std(est, axis=0, ddof=1)
    typical = np.median(errs, axis=0)
    assert np.all(typical > 0.6 * spread) and np.all(typical < 1.6 * spread), (typical, spread)


# ----------------------------------------------------------------------------- the result and bad input
def test_records_predictions_and_the_problem_interface():
    meas = MAKERS["creep"]("linear")
    f = fit_measurements([meas], "linear", start=truth("linear"))
    (rec,) = f.records()
    for k in ("mu", "eta", "U_Y", "U_y"):
        assert rec[k] == f.params[k] and rec[f"{k}_stderr"] == f.stderr[k] > 0
    pb = f.problem
    assert pb.free == ("mu", "eta", "U_Y", "U_y") and pb.lo.shape == pb.hi.shape == (4,)
    assert pb.blocks == [(0, len(meas))]
    np.testing.assert_allclose(pb.to_internal(pb.to_params(f.z)), f.z, rtol=1e-14)
    r = pb.resid(f.z)
    assert r @ r == pytest.approx(f.rss, rel=1e-12, abs=1e-30)
    assert pb.jac(f.z).shape == (len(meas), 4)
    # a protocol not in the fit: the start-up of the fitted material, as the direct call gives it
    su = Measurement("startup", {"time": [0.0, 0.1, 0.5], "rate": [1.0, 1.0, 1.0], "stress": [0, 0, 0]})
    np.testing.assert_allclose(f.predict(su)[0], startup(f.material(), 1.0, [0.0, 0.1, 0.5])[1], rtol=1e-12)


def test_the_sweep_problem_of_fit_sweep_has_one_block_as_its_covariance():
    from vep_exact.fitting import fit_sweep
    from vep_exact.fitting.parameters import coordinates
    from vep_exact.fitting.recipe import as_sweep
    from vep_exact.fitting.solve import Problem

    m = MAKERS["sweep"]("heaviside", n=12)
    sw = as_sweep(m["gamma"], m["Gp"], m["Gpp"]).sorted()
    names = ("mu", "eta", "U_Y")
    Gpp_only = np.vstack([np.zeros(12), np.ones(12)])  # weights: G'' rows only
    pb = Problem("heaviside", sw, np.full(12, 2.0), Gpp_only, dict(TRUE), names, coordinates(names, 5.0), "log", None)
    assert pb.blocks == [(0, 24)]   # G' then G'' rows, one noise level (the covariance's s^2)
    r = pb.resid(pb.to_internal({"mu": 110.0, "eta": 5.0, "U_Y": 0.1}))
    assert np.all(r[:12] == 0) and np.any(r[12:] != 0)  # mu enters G'' above yield only
    assert fit_sweep(m["gamma"], m["Gp"], m["Gpp"], omega=2.0).params == pytest.approx(TRUE, rel=1e-8)


@pytest.mark.parametrize("call,match", [
    (lambda: fit_measurements([]), "empty"),
    (lambda: fit_measurements([MAKERS["flow"]("heaviside")], fix={"q": 1.0}), "cannot fix 'q'"),
    (lambda: fit_measurements([MAKERS["flow"]("heaviside")], start={"U_y": 0.1}), "unknown parameter 'U_y'"),
    (lambda: fit_measurements([Measurement("flow", {"rate": [1.0, 2.0], "stress": [1.0, 2.0]})]), "too few"),
    (lambda: fit_measurements(["creep.csv"]), "not a Measurement"),
    (lambda: fit_measurements([MAKERS["flow"]("heaviside")], weights=[1.0, 2.0]), "one per data set"),
    (lambda: fit_measurements([MAKERS["flow"]("heaviside")], "nope"), "yield function 'nope'"),
    (lambda: fit_measurements([Measurement("sweep", {"gamma": [0.1] * 5, "Gp": [1.0] * 5, "Gpp": [1.0] * 5})]),
     "omega"),
])
def test_bad_input_is_one_clear_invalid_parameter(call, match):
    with pytest.raises(InvalidParameter, match=match):
        call()


def test_an_mp_context_evaluates_the_forward_models_at_its_digits():
    from vep_exact.context import mp

    meas = [MAKERS["startup"]("linear", n=6), MAKERS["creep"]("linear", n=6)]
    f64 = fit_measurements(meas, "linear", start=truth("linear"))
    f20 = fit_measurements(meas, "linear", start=truth("linear"), ctx=mp(20), max_nfev=5)
    assert f20.params == pytest.approx(truth("linear"), rel=1e-9)
    assert f20.params == pytest.approx(f64.params, rel=1e-9)


# ----------------------------------------------------------------------------- the waveform protocols
# strain control: every family; stress control: abrupt yielding here (a smooth family's stress oscillation
# costs 0.1-1 s per evaluation, so its fit takes a minute: measured in bench/bench_fit_protocols.py)
WAVE_CASES = [(f, "waveform") for f in FAMILIES] + [("heaviside", "stress_waveform")]


@pytest.mark.parametrize("family,protocol", WAVE_CASES)
def test_waveforms_are_recovered_from_a_start_three_times_off(family, protocol):
    """The start puts the yield threshold beyond the data (elastic everywhere, no gradient in U_Y for
    abrupt yielding): the fit also starts from a threshold inside the data and keeps the better solution."""
    meas = MAKERS[protocol](family)
    p = truth(family)
    fix = {"n": 2.0} if family == "power" else None
    start = start_off({k: v for k, v in p.items() if not (fix and k in fix)})
    f = fit_measurements([meas], kind_of(family), fix=fix, start=start)
    for k, v in p.items():
        assert f.params[k] == pytest.approx(v, rel=1e-8, abs=1e-12), (k, f.params, f.message)
    assert f.not_identified == ()
