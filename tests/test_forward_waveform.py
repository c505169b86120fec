"""Forward models of LAOS waveform data sets, held against independent routes.

* the scipy ODE reference (vep_exact.reference) integrated from rest over enough periods to reach the
  periodic state, for strain and stress control;
* the library's sampled waveform (vep_exact.waveform) at a phase-shifted, time-offset sampling, also
  through a .laos file read back by read_laos;
* 30-digit mp against float64;
* the sinusoid fit on known signals, with and without noise.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.errors import InvalidParameter
from vep_exact.fitting.forward_waveform import (SINUSOID_RTOL, imposed_sinusoid, sinusoid, strain_waveform_parts,
                                                stress_waveform_strain)
from vep_exact.measurement import Measurement
from vep_exact.reference import strain_history_reference, stress_history_reference
from vep_exact.waveform import read_laos, waveform

FAMILIES = {
    "heaviside": Heaviside(1.0),
    "linear": Linear(1.0, 0.5),
    "power2": PowerLaw(1.0, 2),
    "sin2": Sin2(1.0),
}


def _rows(lo, hi, n=60, seed=1):
    return np.sort(np.random.default_rng(seed).uniform(lo, hi, n))


# ----------------------------------------------------------------------------- the sinusoid fit
def test_sinusoid_recovers_a_known_signal_exactly():
    t = np.linspace(-3.0, 17.0, 301)
    A, phi, c, rms = sinusoid(t, 0.8 * np.sin(2.2 * t + 2.9) + 1.5, 2.2)
    assert abs(A - 0.8) < 1e-14 and abs(phi - 2.9) < 1e-13 and abs(c - 1.5) < 1e-14 and rms < 1e-14
    # a negative amplitude is a phase shift by pi: A >= 0, phi in (-pi, pi]
    A, phi, c, rms = sinusoid(t, -0.8 * np.sin(2.2 * t), 2.2)
    assert abs(A - 0.8) < 1e-14 and abs(abs(phi) - math.pi) < 1e-13 and abs(c) < 1e-14


def test_sinusoid_with_noise_within_its_standard_errors():
    rng = np.random.default_rng(7)
    n, sd = 400, 1e-3
    t = np.sort(rng.uniform(0.0, 3 * 2 * math.pi / 1.3, n))
    y = 0.7 * np.sin(1.3 * t + 0.3) + 0.1 + rng.normal(0.0, sd, n)
    A, phi, c, rms = sinusoid(t, y, 1.3)
    se = sd * math.sqrt(2.0 / n)   # standard error of a, b (and c ~ sd/sqrt(n)) for ~uniform phases
    assert abs(A - 0.7) < 5 * se and abs(phi - 0.3) < 5 * se / 0.7 and abs(c - 0.1) < 5 * sd / math.sqrt(n)
    assert abs(rms - sd) < 0.15 * sd


def test_sinusoid_refuses_undetermined_rows():
    with pytest.raises(InvalidParameter, match="too little of a period"):
        sinusoid(np.linspace(0.0, 1e-6, 10), np.arange(10.0), 1.0)
    with pytest.raises(InvalidParameter, match="at least 3 rows"):
        sinusoid([0.0, 1.0], [0.0, 1.0], 1.0)
    with pytest.raises(InvalidParameter, match="omega"):
        sinusoid([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], -1.0)


# ----------------------------------------------------------------------------- strain control
@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_strain_waveform_against_the_ode_reference(kind):
    # from rest at t = 0 with eps = gamma sin(omega t + phi) (a unique cycle above the threshold), rows in
    # periods 12 .. 15: the reference has converged to its periodic state there
    mat = Material(2.0, 0.3, FAMILIES[kind])
    g, w, phi = 1.7, 2.5, 0.7
    T = 2 * math.pi / w
    t = _rows(12 * T, 15 * T)
    ref = strain_history_reference(mat, T * np.arange(16), lambda x: g * math.sin(w * x + phi),
                                   lambda x: g * w * math.cos(w * x + phi), rtol=1e-12, t_eval=t)
    m = Measurement("waveform", {"time": t, "strain": g * np.sin(w * t + phi) + 0.03, "stress": ref.stress},
                    {"omega": w})
    U, rate = strain_waveform_parts(mat, m)
    assert np.max(np.abs(U - ref.U)) < 1e-9
    assert np.max(np.abs(2.0 * U + 0.3 * rate - ref.stress)) / np.max(np.abs(ref.stress)) < 1e-9
    d = imposed_sinusoid(m)
    assert abs(d.offset - 0.03) < 1e-14 and d.source == "fit"


@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_strain_waveform_against_the_library_waveform_shifted(kind):
    mat = Material(1.5, 0.2, FAMILIES[kind])
    g, w = 2.3, 0.8
    wf = waveform(mat, g, w, points_per_cycle=64, cycles=3, analysis=False)
    t_off = 7.3   # the data clock starts 7.3 s after the waveform's: strain = g sin(w t + w t_off)
    t = np.asarray(wf.t, dtype=float) - t_off
    m = Measurement("waveform", {"time": t, "strain": wf.strain, "stress": wf.stress}, {"omega": w})
    d = imposed_sinusoid(m)
    assert abs(d.amplitude - g) < 1e-14 and abs(math.remainder(d.phase - w * t_off, 2 * math.pi)) < 1e-13
    U, rate = strain_waveform_parts(mat, m)
    assert np.max(np.abs(U - wf.U)) < 1e-13
    assert np.max(np.abs(1.5 * U + 0.2 * rate - wf.stress)) < 1e-13 * np.max(np.abs(wf.stress))


def test_measurement_from_a_laos_file(tmp_path):
    mat = Material(3.0, 0.4, Linear(0.6, 0.2))
    wf = waveform(mat, 1.1, 2.0, points_per_cycle=32, cycles=2, analysis=False)
    path = tmp_path / "w.laos"
    wf.write(path, format="laos")
    params, t, strain, stress = read_laos(path)
    m = Measurement("waveform", {"time": t, "strain": strain, "stress": stress}, {"omega": params["omega"]},
                    source=str(path))
    U, rate = strain_waveform_parts(mat, m)
    assert np.max(np.abs(3.0 * U + 0.4 * rate - stress)) < 1e-13 * np.max(np.abs(stress))


def test_strain_waveform_elastic_cycle_from_rest():
    # below U_y the cycle from rest is elastic around zero: U = the strain without its offset
    mat = Material(1.0, 0.0, Linear(1.0, 0.5))
    t = np.linspace(-4.0, 9.0, 50)
    eps = 0.3 * np.sin(1.7 * t - 2.0)
    m = Measurement("waveform", {"time": t, "strain": eps - 0.2, "stress": 0 * t}, {"omega": 1.7})
    U, rate = strain_waveform_parts(mat, m)
    assert np.max(np.abs(U - eps)) < 1e-15 and np.max(np.abs(rate - 0.3 * 1.7 * np.cos(1.7 * t - 2.0))) < 1e-14


def test_strain_waveform_cache_tells_yield_functions_apart():
    t = np.linspace(0.0, 10.0, 40)
    m = Measurement("waveform", {"time": t, "strain": 2.0 * np.sin(t), "stress": 0 * t}, {"omega": 1.0})
    U1 = strain_waveform_parts(Material(1.0, 0.0, Linear(1.0, 0.5)), m)[0]
    U2 = strain_waveform_parts(Material(1.0, 0.0, Linear(1.0, 0.4)), m)[0]
    U3 = strain_waveform_parts(Material(5.0, 2.0, Linear(1.0, 0.5)), m)[0]   # U does not depend on mu, eta
    assert np.max(np.abs(U1 - U2)) > 1e-3 and np.array_equal(U1, U3)


@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_strain_waveform_mp_agrees_with_float64(kind):
    mat = Material(2.0, 0.3, FAMILIES[kind])
    t = _rows(-5.0, 20.0, 40)
    m = Measurement("waveform", {"time": t, "strain": 1.7 * np.sin(2.5 * t + 0.7), "stress": 0 * t},
                    {"omega": 2.5, "gamma": "1.7", "phase": "0.7"})
    U, rate = strain_waveform_parts(mat, m)
    Um, ratem = strain_waveform_parts(mat, m, dps=30)
    assert Um.dtype == object and str(type(Um[0]).__name__) == "mpf"
    # float64 is limited by the rounding of the phase omega t + phi (~50 here): 2 ulp of it times |dU/dtheta| <= gamma
    tol = 2 * np.finfo(float).eps * np.max(np.abs(2.5 * t + 0.7)) * 1.7
    assert np.max(np.abs(np.asarray(Um, dtype=float) - U)) < tol
    assert np.max(np.abs(np.asarray(ratem, dtype=float) - rate)) < tol * 2.5
    # the conditions give gamma and phase to 30 digits: the mp rate is gamma omega cos(omega t + phi) at 30 digits,
    # and U the 30-digit cycle of eps = gamma sin(omega t) sampled at t + phi/omega
    import mpmath

    from vep_exact import mp
    from vep_exact.cycle import periodic_cycle

    c30 = mp(30)
    ts = c30.array(t) + c30.convert("0.7") / c30.convert("2.5")
    U30 = periodic_cycle(mat, "1.7", "2.5", dps=30).sample(ts)[2]
    assert max(abs(a - b) for a, b in zip(Um, U30)) < mpmath.mpf(10) ** -27

    with mpmath.workdps(30):
        r0 = mpmath.mpf("1.7") * mpmath.mpf("2.5") * mpmath.cos(mpmath.mpf("2.5") * mpmath.mpf(float(t[3]))
                                                                 + mpmath.mpf("0.7"))
        assert abs(ratem[3] - r0) < mpmath.mpf(10) ** -27


# ----------------------------------------------------------------------------- stress control
@pytest.mark.parametrize("kind", sorted(FAMILIES))
def test_stress_waveform_against_the_ode_reference(kind):
    mat = Material(2.0, 0.3, FAMILIES[kind])
    s0, w, phi = 3.0, 2.5, 0.7
    T = 2 * math.pi / w
    t = _rows(8 * T, 11 * T)
    ref = stress_history_reference(mat, T * np.arange(12), lambda x: s0 * math.sin(w * x + phi), rtol=1e-12,
                                   t_eval=t)
    m = Measurement("stress_waveform", {"time": t, "stress": s0 * np.sin(w * t + phi), "strain": ref.strain - 4.0},
                    {"omega": w})
    e = stress_waveform_strain(mat, m)
    assert np.max(np.abs(e - (ref.strain - 4.0))) < 1e-9 * np.ptp(ref.strain)


@pytest.mark.parametrize("kind", ["heaviside", "linear"])
def test_stress_waveform_mp_agrees_with_float64(kind):
    mat = Material(2.0, 0.3, FAMILIES[kind])
    t = _rows(-3.0, 12.0, 30)
    m = Measurement("stress_waveform", {"time": t, "stress": 3.0 * np.sin(2.5 * t + 0.7), "strain": 0 * t + 1.0},
                    {"omega": 2.5, "sigma0": "3", "phase": "0.7"})
    e = stress_waveform_strain(mat, m)
    em = stress_waveform_strain(mat, m, dps=30)
    assert em.dtype == object
    assert np.max(np.abs(np.asarray(em, dtype=float) - e)) < 1e-13
    import mpmath

    assert abs(mpmath.fsum(em) / len(em) - 1) < mpmath.mpf(10) ** -27   # means matched at 30 digits


# ----------------------------------------------------------------------------- errors
def _wave(**cond):
    t = np.linspace(0.0, 10.0, 30)
    return t, {"omega": 1.0, **cond}


def test_errors_name_the_problem():
    mat = Material(1.0, 0.1, Heaviside(1.0))
    t, cond = _wave()
    good = {"time": t, "strain": np.sin(t), "stress": 0 * t}
    with pytest.raises(InvalidParameter, match=r"needs conditions\['omega'\]"):
        strain_waveform_parts(mat, Measurement("waveform", good))
    with pytest.raises(InvalidParameter, match="omega"):
        strain_waveform_parts(mat, Measurement("waveform", good, {"omega": -1.0}))
    with pytest.raises(InvalidParameter, match="at least 4 rows"):
        strain_waveform_parts(mat, Measurement("waveform", {k: v[:3] for k, v in good.items()}, cond))
    back = dict(good, time=t[::-1].copy())
    with pytest.raises(InvalidParameter, match="times must increase .* at row 1"):
        strain_waveform_parts(mat, Measurement("waveform", back, cond))
    with pytest.raises(InvalidParameter, match="not a sinusoid at omega=1.0"):
        strain_waveform_parts(mat, Measurement("waveform", dict(good, strain=np.sin(1.4 * t)), cond))
    with pytest.raises(InvalidParameter, match="not a stress_waveform one"):
        stress_waveform_strain(mat, Measurement("waveform", good, cond))
    with pytest.raises(InvalidParameter, match="must be a Measurement"):
        strain_waveform_parts(mat, {"time": t})
    with pytest.raises(InvalidParameter, match="gamma"):
        strain_waveform_parts(mat, Measurement("waveform", good, dict(cond, gamma=-1.0)))
    sw = {"time": t, "stress": np.sin(t), "strain": 0 * t}
    with pytest.raises(InvalidParameter, match="eta > 0"):
        stress_waveform_strain(Material(1.0, 0.0, Heaviside(1.0)), Measurement("stress_waveform", sw, cond))
    with pytest.raises(InvalidParameter, match="mean .* makes the strain drift"):
        stress_waveform_strain(mat, Measurement("stress_waveform", dict(sw, stress=np.sin(t) + 2 * SINUSOID_RTOL),
                                                cond))
    with pytest.raises(InvalidParameter, match="does not oscillate"):
        strain_waveform_parts(mat, Measurement("waveform", dict(good, strain=0 * t), cond))


def test_noisy_imposed_column_accepted_up_to_the_documented_fraction():
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 30.0, 600)
    mat = Material(1.0, 0.1, Linear(1.0, 0.5))
    for sd, ok in ((0.6 * SINUSOID_RTOL, True), (1.5 * SINUSOID_RTOL, False)):
        eps = 2.0 * np.sin(t) + rng.normal(0.0, 2.0 * sd, t.size)   # rms residual ~ sd times the amplitude 2
        m = Measurement("waveform", {"time": t, "strain": eps, "stress": 0 * t}, {"omega": 1.0})
        if ok:
            d = imposed_sinusoid(m)
            assert abs(d.amplitude - 2.0) < 5 * 2.0 * sd * math.sqrt(2 / t.size)
            assert abs(d.rms_residual / d.amplitude - sd) < 0.1 * sd
            strain_waveform_parts(mat, m)
        else:
            with pytest.raises(InvalidParameter, match="not a sinusoid"):
                strain_waveform_parts(mat, m)
