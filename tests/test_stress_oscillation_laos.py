"""Stress-controlled LAOS analysis (vep_exact.stress_laos) against independent routes."""

import math

import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.errors import InvalidParameter
from vep_exact.stress_history import stress_oscillation
from vep_exact.stress_laos import (dissipated_energy, stress_amplitude_sweep, stress_harmonics,
                                   stress_laos_measures, stress_lissajous, stress_transient)

CASES = [(Linear(1.0, 0.5), 3.0, 0.1), (Heaviside(1.0), 3.0, 0.1), (PowerLaw(1, 1.5), 3.0, 1.0),
         (Sin2(1.0), 10.0, 0.1), (PowerLaw(1, 2), 1.2, 10.0)]


@pytest.mark.parametrize("yf, s0, w", CASES, ids=lambda x: repr(x))
def test_harmonics_agree_with_an_fft_of_the_evaluated_strain(yf, s0, w):
    r = stress_oscillation(Material(1.0, 1.0, yf), s0, w)
    h = stress_harmonics(r, nmax=7)
    N = 2 ** 14
    T = 2 * math.pi / w
    _, _, E = r.evaluate(np.arange(N) * (T / N))
    F = np.fft.rfft(np.asarray(E, float)) * (2 / N)
    scale = math.hypot(float(h.storage[0]), float(h.loss[0]))
    for k, n in enumerate(h.n):
        # eps = s0 sum (J'_n sin - J''_n cos): the FFT coefficient is s0 (-J''_n - i J'_n)
        assert abs(-F[n].imag / s0 - float(h.storage[k])) < 1e-12 * scale
        assert abs(-F[n].real / s0 - float(h.loss[k])) < 1e-12 * scale
    assert abs(float(h.storage[0]) - float(r.J1)) < 1e-15 * scale
    assert float(h.ratio[1]) == pytest.approx(math.hypot(F[3].real, F[3].imag) / math.hypot(F[1].real, F[1].imag),
                                              rel=1e-10)
    assert h.J1_error < 1e-12 * scale and h.J2_error < 1e-12 * scale


def test_third_harmonic_of_the_abrupt_yield_function():
    h = stress_harmonics(Material(1.0, 1.0, Heaviside(1.0)), 3.0, 0.1, nmax=3)
    assert round(float(h.storage[1]), 3) == 0.108 and round(float(h.loss[1]), 3) == -0.372
    assert round(float(h.loss[0]), 2) == 5.86


@pytest.mark.parametrize("mu, eta, w", [(2.0, 1.0, 1.0), (1.0, 3.0, 0.2)])
def test_below_yield_the_measures_are_kelvin_voigt(mu, eta, w):
    m = Material(mu, eta, Heaviside(1.0))
    s0 = 0.5 * mu
    J1, J2 = mu / (mu ** 2 + (w * eta) ** 2), w * eta / (mu ** 2 + (w * eta) ** 2)
    h = stress_harmonics(m, s0, w, nmax=5)
    assert np.max(np.abs(np.asarray(h.storage[1:], float))) < 1e-14
    meas = stress_laos_measures(m, s0, w)
    for key, val in (("J_M", J1), ("J_L", J1), ("phi_M", w * J2), ("phi_L", w * J2)):
        assert float(meas[key]) == pytest.approx(val, rel=1e-13)
        assert float(getattr(h, key)) == pytest.approx(val, rel=1e-13)


@pytest.mark.parametrize("yf, s0, w", CASES[:3], ids=lambda x: repr(x))
def test_exact_measures_are_the_limits_of_the_series(yf, s0, w):
    r = stress_oscillation(Material(1.0, 1.0, yf), s0, w)
    meas = stress_laos_measures(r)
    h = stress_harmonics(r, nmax=201)
    # J'_L and phi'_L: the series converge like the harmonics (n^-4); the M measures like n^-2
    assert abs(float(h.J_L) - float(meas["J_L"])) < 1e-5 * abs(float(meas["J_L"]))
    assert abs(float(h.phi_L) - float(meas["phi_L"])) < 1e-4 * abs(float(meas["phi_L"]))
    assert abs(float(h.J_M) - float(meas["J_M"])) < 2e-2 * abs(float(meas["J_M"]))
    # J'_M by a centred difference of the even part of the strain at sigma = 0
    T = 2 * math.pi / w
    d = 1e-5 * T
    _, _, E = r.evaluate(np.array([d, T / 2 - d, -d, T / 2 + d]))
    even = lambda a, b: (a + b) / 2  # noqa: E731
    slope = (even(E[0], E[1]) - even(E[2], E[3])) / (2 * s0 * math.sin(w * d))
    assert float(meas["J_M"]) == pytest.approx(slope, rel=1e-8)


@pytest.mark.parametrize("yf, s0, w", CASES, ids=lambda x: repr(x))
def test_dissipated_energy_is_the_work_of_the_stress_over_a_cycle(yf, s0, w):
    r = stress_oscillation(Material(1.0, 1.0, yf), s0, w)
    T = 2 * math.pi / w
    sw = sorted({float(t) for t, _ in r.switches} | {float(t) + T / 2 for t, _ in r.switches} | {T})
    x, wt = np.polynomial.legendre.leggauss(40)
    W = 0.0
    for a, b in zip(sw[:-1], sw[1:]):
        for k in range(32):      # panels between the switches
            pa, pb = a + (b - a) * k / 32, a + (b - a) * (k + 1) / 32
            tt = (pa + pb) / 2 + (pb - pa) / 2 * x
            _, R, _ = r.evaluate(tt)
            W += (pb - pa) / 2 * np.dot(wt, s0 * np.sin(w * tt) * np.asarray(R, float))
    assert W == pytest.approx(float(dissipated_energy(r)), rel=1e-12)


def test_lissajous_is_one_period_of_the_cycle():
    r = stress_oscillation(Material(1.0, 1.0, Linear(1.0, 0.5)), 3.0, 1.0)
    t, s, e, rate = stress_lissajous(r, points=64)
    assert len(t) == 64 and float(t[1] - t[0]) == pytest.approx(2 * math.pi / 64)
    np.testing.assert_allclose(s, 3.0 * np.sin(t), rtol=0, atol=1e-15)
    _, R, E = r.evaluate(t)
    np.testing.assert_array_equal(e, E)
    np.testing.assert_array_equal(rate, R)
    with pytest.raises(InvalidParameter, match="points"):
        stress_lissajous(r, points=1)


def test_transient_from_rest_agrees_with_the_scipy_reference():
    from vep_exact.reference import stress_history_reference

    m = Material(1.0, 1.0, Linear(1.0, 0.5))
    tr = stress_transient(m, 1.5, 1.0, cycles=2)
    tt = np.linspace(0.0, 4 * math.pi, 17)
    ref = stress_history_reference(m, [0, 4 * math.pi], lambda t: 1.5 * math.sin(t), t_eval=tt, rtol=1e-12)
    U, R, E = tr.evaluate(tt)
    np.testing.assert_allclose(np.asarray(U, float), np.asarray(ref.U, float), atol=1e-9)
    np.testing.assert_allclose(np.asarray(E, float), np.asarray(ref.strain, float), atol=1e-8)
    np.testing.assert_allclose(np.asarray(R, float), np.asarray(ref.strain_rate, float), atol=1e-9)


def test_transient_from_the_periodic_state_stays_periodic():
    m = Material(1.0, 1.0, PowerLaw(1, 2))
    per = stress_oscillation(m, 3.0, 1.0)
    tr = stress_transient(m, 3.0, 1.0, cycles=2, U_start=per.U0)
    signs = np.array([1, -1, 1, -1, 1])
    np.testing.assert_allclose(np.asarray(tr.U_half, float), signs * float(per.U0), rtol=0, atol=1e-14)
    # and the strain is the periodic one, shifted by eps(0) - eps_centred(0) = strain_offset
    assert float(tr.strain_shift) == pytest.approx(float(per.strain_offset), rel=1e-12)


def test_transient_from_rest_leaves_a_strain_offset_of_the_first_loading():
    m = Material(1.0, 1.0, Heaviside(1.0))
    tr = stress_transient(m, 3.0, 0.1, cycles=3)
    per = stress_oscillation(m, 3.0, 0.1)
    # saturation in the first half period erases the memory of the start: U is periodic from then on
    assert abs(float(tr.U_half[2]) - float(per.U0)) < 1e-14
    shifts = []
    for k in (2, 4, 6):
        c = per.evaluate(np.array([float(tr.t_half[k])]))[2][0]
        shifts.append(float(tr.strain_half[k]) - float(c))
    assert shifts[0] == pytest.approx(shifts[1], rel=1e-13) == pytest.approx(shifts[2], rel=1e-13)


def test_amplitude_sweep_matches_single_cycles():
    m = Material(1.0, 1.0, Sin2(1.0))
    sw = stress_amplitude_sweep(m, [0.5, 2.0], 1.0)
    r = stress_oscillation(m, 2.0, 1.0)
    assert sw["J1"][1] == r.J1 and sw["J2"][1] == r.J2
    assert sw["G1"][0] == pytest.approx(1 / (sw["J1"][0] + sw["J2"][0] ** 2 / sw["J1"][0]), rel=1e-14)
    with pytest.raises(InvalidParameter, match="empty"):
        stress_amplitude_sweep(m, [], 1.0)


@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.5), PowerLaw(1, 1.5), Sin2(1.0)], ids=repr)
def test_ratcheting_under_a_mean_stress_agrees_with_the_scipy_reference(yf):
    from vep_exact.reference import stress_history_reference
    from vep_exact.stress_laos import stress_ratchet

    m = Material(1.0, 1.0, yf)
    r = stress_ratchet(m, 0.5, 2.0, 1.0)
    T = 2 * math.pi
    n = 14                                            # transients decay like exp(-t/lambda) or faster
    tt = np.array([n * T, n * T + 1.0, (n + 1) * T])
    ref = stress_history_reference(m, [0, (n + 1) * T], lambda x: 0.5 + 2.0 * math.sin(x), t_eval=tt,
                                   rtol=1e-12)
    assert float(ref.strain[2] - ref.strain[0]) == pytest.approx(float(r.strain_per_cycle), rel=1e-9)
    U, R, E = r.evaluate(tt)
    np.testing.assert_allclose(np.asarray(U, float), np.asarray(ref.U, float), atol=1e-9)
    np.testing.assert_allclose(np.asarray(R, float), np.asarray(ref.strain_rate, float), atol=1e-9)
    assert float(E[2] - E[0]) == pytest.approx(float(r.strain_per_cycle), rel=1e-14)
    assert float(r.ratchet_rate) == pytest.approx(float(r.strain_per_cycle) / T, rel=1e-15)


def test_ratcheting_without_mean_is_the_symmetric_cycle():
    from vep_exact.stress_laos import stress_ratchet

    m = Material(1.0, 1.0, Linear(1.0, 0.5))
    r = stress_ratchet(m, 0.0, 3.0, 1.0)
    p = stress_oscillation(m, 3.0, 1.0)
    assert abs(float(r.U0) - float(p.U0)) < 1e-14
    assert abs(float(r.strain_per_cycle)) < 1e-13


def test_ratcheting_far_above_yield_approaches_viscous_flow():
    from vep_exact.stress_laos import stress_ratchet

    # sigma_m - sigma0 > mu U_Y: U stays at U_Y and the mean rate is (sigma_m - mu U_Y)/eta
    r = stress_ratchet(Material(1.0, 2.0, Heaviside(1.0)), 5.0, 1.0, 1.0)
    assert float(r.ratchet_rate) == pytest.approx((5.0 - 1.0) / 2.0, rel=1e-13)


@pytest.mark.parametrize("yf, tol", [(PowerLaw(1, 2), 1e-12), (Sin2(1.0), 1e-12), (Heaviside(1.0), 1e-10)])
def test_ratchet_harmonics_against_an_fft_of_the_evaluated_strain(yf, tol):
    """All orders (sigma_m breaks the half-period symmetry) against a float64 FFT of 4096 samples of
    eps(t) - (ratchet rate) t over a period (slower for the abrupt h: its strain rate has kinks)."""
    from vep_exact.stress_laos import ratchet_harmonics, stress_ratchet

    r = stress_ratchet(Material(1.0, 1.0, yf), 0.5, 2.0, 1.0)
    n, Js, Jl = ratchet_harmonics(r, 4)
    N = 4096
    t = np.arange(N) * 2 * np.pi / N
    e = np.asarray(r.evaluate(t)[2], float) - float(r.ratchet_rate) * t
    F = np.fft.rfft(e) / N
    assert np.max(np.abs(Js - (-F[1:5].imag))) < tol        # sigma0 = 2: J'_n = -2 Im F_n / sigma0
    assert np.max(np.abs(Jl - (-F[1:5].real))) < tol
    assert abs(Js[1]) > 1e-3 or abs(Jl[1]) > 1e-3                # the even orders are there


def test_ratchet_harmonics_without_offset_match_the_symmetric_cycle():
    """sigma_m = 0: the ratchet state is the symmetric cycle (its odd harmonics, no even ones)."""
    from vep_exact.stress_laos import ratchet_harmonics, stress_harmonics, stress_ratchet

    m = Material(1.0, 1.0, PowerLaw(1, 2))
    n, Js, Jl = ratchet_harmonics(stress_ratchet(m, 0.0, 3.0, 1.0), 5)
    h = stress_harmonics(m, 3.0, 1.0, nmax=5)
    assert np.max(np.abs(Js[0::2] - h.storage)) < 1e-12 and np.max(np.abs(Jl[0::2] - h.loss)) < 1e-12
    assert np.max(np.abs(Js[1::2])) < 1e-12 and np.max(np.abs(Jl[1::2])) < 1e-12
