"""Distance from saturation: U_Y - U_m, 1 - h(U_m) and the contraction factor of the half-cycle map,
against independent closed forms at twice the digits (mpmath)."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.cycle import periodic_cycle, saturation, transient_cycles
from vep_exact.cycle_moduli import moduli


def linear_exact(gamma, UY, Uy, dps):
    """Linear: (U_Y - U_m)/a = W(exp((U_Y + U_y - 2 gamma)/a)), 1 - h = (U_Y - U_m)/a (Wright omega)."""
    with mpmath.workdps(dps):
        a = mpmath.mpf(UY) - mpmath.mpf(Uy)
        X = (mpmath.mpf(UY) + mpmath.mpf(Uy) - 2 * mpmath.mpf(gamma)) / a
        w = mpmath.lambertw(mpmath.exp(X)).real
        return a * w, w


def power2_exact(gamma, dps):
    """PowerLaw(1, 2): U_m + atanh(U_m) = 2 gamma; with w = 1 - U_m = e^L: 1 - w + (log(2 - w) - L)/2 = 2 gamma,
    solved for L; 1 - h = 1 - U_m^2 = w (2 - w)."""
    with mpmath.workdps(dps):
        g = mpmath.mpf(gamma)
        f = lambda L: 1 - mpmath.exp(L) + (mpmath.log(2 - mpmath.exp(L)) - L) / 2 - 2 * g  # noqa: E731
        L = mpmath.findroot(f, mpmath.log(2) - 4 * g + 2)
        w = mpmath.exp(L)
        return w, w * (2 - w)


GAMMAS = [1.2, 3.0, 10.0, 30.0, 100.0, 300.0]


def test_contraction_factor_float64_to_1e_12_where_normal():
    for g in GAMMAS:
        for mat, ref in ((Material(1, 0, Linear(1.0, 0.5)), lambda g: linear_exact(g, 1, 0.5, 40)[1]),
                         (Material(1, 0, PowerLaw(1.0, 2)), lambda g: power2_exact(g, 40)[1])):
            _, f = transient_cycles(mat, g, 2)
            exact = -ref(g)
            if abs(exact) > 2.2250738585072014e-308:
                assert abs(f - float(exact)) <= 1e-12 * abs(float(exact)), (mat, g, f, exact)


def test_contraction_factor_near_saturation_is_not_rounding_noise():
    """PowerLaw(1, 2) at gamma = 10: -1.2556531e-16 (was -2.22e-16); Linear(1, 0.5): not -0.0."""
    _, f = transient_cycles(Material(1, 0, PowerLaw(1.0, 2)), 10.0, 2)
    assert abs(f / -1.2556531168e-16 - 1) < 1e-9
    _, f = transient_cycles(Material(1, 0, Linear(1.0, 0.5)), 10.0, 2)
    assert f < 0 and abs(f - float(-linear_exact(10.0, 1, 0.5, 40)[1])) < 1e-12 * abs(f)


@pytest.mark.parametrize("dps", [20, 30])
def test_contraction_factor_mp_to_d_minus_3_digits_for_any_gamma(dps):
    with mpmath.workdps(2 * dps):   # the references keep their 2d digits through the comparisons
        _check_mp_factors(dps)


def _check_mp_factors(dps):
    for g in ["1.2", "10", "100", "1000"]:
        _, f = transient_cycles(Material(1, 0, Linear(1, "0.5")), g, 2, dps=dps)
        exact = -linear_exact(g, 1, "0.5", 2 * dps)[1]
        assert abs(f - exact) <= mpmath.mpf(10) ** (3 - dps) * abs(exact), (g, f, exact)
        _, f = transient_cycles(Material(1, 0, PowerLaw(1, 2)), g, 2, dps=dps)
        exact = -power2_exact(g, 2 * dps)[1]
        assert abs(f - exact) <= mpmath.mpf(10) ** (3 - dps) * abs(exact), (g, f, exact)


def test_saturation_gap_and_its_log_beyond_the_float64_range():
    """U_Y - U_m is lost in float64 from U_m for gamma >~ 11 U_Y; the gap and its log are not."""
    d = saturation(Material(1, 0, Linear(1.0, 0.5)), [10.0, 400.0])
    w10, _ = linear_exact(10.0, 1, 0.5, 40)
    assert abs(d["gap"][0] - float(w10)) < 1e-12 * float(w10)
    X = (1.5 - 800.0) / 0.5                    # W(e^X) = e^X (1 - e^X ...): log gap = log a + X
    assert abs(d["log_gap"][1] - (math.log(0.5) + X)) < 1e-12 * abs(X) and d["gap"][1] == 0.0
    c = periodic_cycle(Material(1, 0, PowerLaw(1.0, 2)), 10.0)
    w, _ = power2_exact(10.0, 40)
    assert abs(c.saturation_gap - float(w)) < 1e-12 * float(w)
    assert abs(c.log_saturation_gap - float(mpmath.log(w))) < 1e-13 * abs(float(mpmath.log(w)))


def test_heaviside_factor_zero_above_and_minus_one_below_threshold():
    assert transient_cycles(Material(1, 0, Heaviside(1.0)), 2.0, 2)[1] == 0.0
    assert transient_cycles(Material(1, 0, Heaviside(1.0)), 0.5, 2)[1] == -1.0


def test_storage_never_above_mu_nor_loss_below_eta_omega_in_float64():
    """PowerLaw n = 5 at small amplitudes: G'/mu = 1 - O(gamma^5) rounded, never 1 + ulp."""
    g = np.geomspace(1e-6, 1e-1, 400)
    r = moduli(Material(1.0, 0.3, PowerLaw(1.0, 5)), g, omega=2.0, method="direct")
    assert np.all(r.storage <= 1.0) and np.all(r.loss >= 0.3 * 2.0)
    assert float(moduli(Material(1.0, 0.0, PowerLaw(1.0, 5)), 1e-3).storage) <= 1.0


def test_moduli_carry_the_saturation_gap_and_its_log():
    """moduli(...).saturation_gap / log_saturation_gap against the Wright-omega closed form (float64 and
    dps = 30 deep in saturation, gap ~ 7e-1737)."""
    mat = Material(1, 0, Linear(1.0, 0.5))
    r = moduli(mat, [0.3, 2.0, 10.0], method="direct")
    assert float(r.saturation_gap[0]) == 0.7
    for i, g in ((1, 2.0), (2, 10.0)):
        w, _ = linear_exact(g, 1, 0.5, 40)
        assert abs(r.saturation_gap[i] - float(w)) < 1e-12 * float(w)
        assert abs(r.log_saturation_gap[i] - float(mpmath.log(w))) < 1e-13 * abs(float(mpmath.log(w)))
    r = moduli(Material(1, 0, Linear(1, "0.5")), "1000", dps=30)
    with mpmath.workdps(60):
        w, _ = linear_exact("1000", 1, "0.5", 60)
        assert abs(r.saturation_gap - w) < mpmath.mpf(10) ** -27 * w
        assert abs(r.log_saturation_gap - mpmath.log(w)) < mpmath.mpf(10) ** -27 * abs(mpmath.log(w))
    h = moduli(Material(1, 0, Heaviside(0.3)), [0.1, 2.0])
    assert list(h.saturation_gap) == [0.19999999999999998, 0.0] and h.log_saturation_gap[1] == -math.inf


@pytest.mark.parametrize("yf", [PowerLaw(1.0, 5), PowerLaw(1.0, 3.5), Linear(1.0, 0.5), Sin2(1.0)], ids=repr)
def test_storage_deficit_without_cancellation(yf):
    """1 - G'/mu in float64 against 1 - G'/mu formed at 40 digits (where the deficit is 1e-17 .. 1)."""
    from vep_exact.cycle_moduli import storage_deficit

    mat = Material(1, 0, yf)
    gs = [1e-3, 0.1, 0.51, 1.0, 3.0, 30.0]
    d = storage_deficit(mat, gs)
    ref = moduli(mat, gs, dps=40)
    for x, s in zip(d, ref.storage):
        exact = 1 - s
        assert abs(x - float(exact)) <= 4e-15 * float(exact), (x, exact)


def test_storage_deficit_of_the_abrupt_h_just_above_U_Y():
    """Heaviside at gamma = U_Y (1 + 1e-8): (x - sin x)/(2 pi) of the complementary angle, against mpmath
    at 50 digits of 1 - (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma)) (1 - G'/mu from G' is 7e-5 off)."""
    from vep_exact.cycle_moduli import storage_deficit

    g = 1.0 + 1e-8
    d = storage_deficit(Material(1, 0, Heaviside(1.0)), g)
    with mpmath.workdps(50):
        x = 4 * mpmath.asin(mpmath.sqrt(1 / mpmath.mpf(g)))
        exact = 1 - (x - mpmath.sin(x)) / (2 * mpmath.pi)
        assert abs(d - float(exact)) < 1e-13 * float(exact)
    dm = storage_deficit(Material(1, 0, Heaviside(1)), "1.00000001", dps=30)
    with mpmath.workdps(30):
        g30 = mpmath.mpf("1.00000001")   # the amplitude as the 30-digit context reads it (the deficit's
    with mpmath.workdps(60):             # condition number is 1.5 gamma/(gamma - U_Y) = 1.5e8)
        x = 4 * mpmath.asin(mpmath.sqrt(1 / g30))
        exact = 1 - (x - mpmath.sin(x)) / (2 * mpmath.pi)
        assert abs(dm - exact) < mpmath.mpf(10) ** -27 * exact
