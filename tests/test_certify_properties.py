"""Property tests of the certified enclosures over random materials (hypothesis): every enclosure of the
loading from rest, of creep and of the cycle amplitude U_m contains the value computed at 2d digits
through another route (the defining integral equation by mpmath.quad, or the library's mp route), and is
at most 10^-(d-1) wide relative."""

from __future__ import annotations

from decimal import Decimal

import flint  # noqa: F401  (the certify extra is part of the test extra: a missing package fails here)
import mpmath
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.certify_scenes import certified_creep, certified_cycle_amplitude, certified_loading
from vep_exact.creep import creep
from vep_exact.cycle import cycle_amplitude

D = 30
SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def materials(draw, families=("heaviside", "linear", "power1", "power2", "sin2")):
    kind = draw(st.sampled_from(families))
    k = draw(st.integers(1, 300))
    UY = Decimal(k) / 100                                   # 0.01 .. 3
    yf = {"heaviside": lambda: Heaviside(str(UY)),
          "linear": lambda: Linear(str(UY), str(UY * draw(st.integers(1, 9)) / 10)),
          "power1": lambda: PowerLaw(str(UY), 1), "power2": lambda: PowerLaw(str(UY), 2),
          "sin2": lambda: Sin2(str(UY))}[kind]()
    mu = Decimal(draw(st.integers(1, 10000))) / 100
    eta = Decimal(draw(st.integers(1, 10000))) / 100
    return Material(str(mu), str(eta), yf), kind, UY


def _mpf(text):
    return mpmath.mpf(text)


def _check(enclosure, ref, d=D, slack=None):
    """ref (a 2d-digit value) inside [lower, upper] up to a relative slack 10^-(2d - 6) (the error of ref
    itself, far below the width); the width at most 10^-(d-1) relative."""
    with mpmath.workdps(2 * d + 20):
        lo, hi = _mpf(enclosure[0]), _mpf(enclosure[1])
        tol = (slack if slack is not None else mpmath.mpf(10) ** -(2 * d - 6)) * abs(ref)
        assert lo - tol <= ref <= hi + tol, (enclosure, ref)
        assert lo <= hi
        scale = max(abs(lo), abs(hi))
        assert scale == 0 or (hi - lo) / scale <= mpmath.mpf(10) ** -(d - 1), enclosure


def _h(kind, U, UY, Uy):
    """h(U) of the family, written here from its definition (paper, Table I)."""
    if kind == "linear":
        return (U - Uy) / (UY - Uy) if U > Uy else mpmath.mpf(0)
    if kind == "power1":
        return U / UY
    if kind == "power2":
        return (U / UY) ** 2
    return mpmath.sin(mpmath.pi * U / (2 * UY)) ** 2


def _loading_strain(kind, U, UY, Uy):
    """eps(U) = int_0^U dV/(1 - h(V)) by mpmath.quad (split at U_y)."""
    pts = [0, Uy, U] if 0 < Uy < U else [0, U]
    return mpmath.quad(lambda v: 1 / (1 - _h(kind, v, UY, Uy)), pts)


def _Uy(m, kind):
    return _mpf(str(m.yield_function.U_y)) if kind == "linear" else mpmath.mpf(0)


@SETTINGS
@given(materials(), st.integers(1, 400))
def test_loading_solves_its_defining_integral(mat, j):
    """U(eps) from rest: eps(lower) <= eps <= eps(upper) with eps(U) = int_0^U dV/(1 - h) by quadrature."""
    m, kind, UY = mat
    eps = UY * j / 100                                      # 0.01 .. 4 U_Y
    r = certified_loading(m, str(eps), dps=D)
    enc = r.enclosures[0]
    with mpmath.workdps(2 * D):
        Y, e = _mpf(str(UY)), _mpf(str(eps))
        if kind == "heaviside":
            _check(enc, min(e, Y))
            return
        Uy = _Uy(m, kind)
        lo, hi = _mpf(enc[0]), _mpf(enc[1])
        tol = mpmath.mpf(10) ** -(2 * D - 6) * e
        if e <= Uy:
            _check(enc, e)
            return
        assert _loading_strain(kind, lo, Y, Uy) <= e + tol and e - tol <= _loading_strain(kind, hi, Y, Uy)
        _check(enc, mpmath.findroot(lambda u: _loading_strain(kind, u, Y, Uy) - e, (lo + hi) / 2),
               slack=mpmath.mpf(10) ** -(2 * D - 10))


@SETTINGS
@given(materials(), st.integers(1, 1000))
def test_cycle_amplitude_solves_eq_C(mat, j):
    """U_m: 2 gamma = U_m + eps(U_m) (eq. (C)) brackets, eps by quadrature; and the library's mp U_m at 2d."""
    m, kind, UY = mat
    g = UY * j / 100                                        # 0.01 .. 10 U_Y
    enc = certified_cycle_amplitude(m, str(g), dps=D).enclosures[0]
    ref = cycle_amplitude(m, str(g), dps=2 * D)
    _check(enc, ref)
    if kind == "heaviside":
        return
    with mpmath.workdps(2 * D):
        Y, gb, Uy = _mpf(str(UY)), _mpf(str(g)), _Uy(m, kind)
        if gb <= Uy:
            return
        G = lambda u: u + _loading_strain(kind, u, Y, Uy)  # noqa: E731
        lo, hi = _mpf(enc[0]), _mpf(enc[1])
        tol = mpmath.mpf(10) ** -(2 * D - 8) * gb
        assert G(lo) <= 2 * gb + tol and 2 * gb - tol <= G(hi)


@SETTINGS
@given(materials(("heaviside", "linear", "power1", "power2")), st.integers(1, 400), st.integers(0, 300),
       st.booleans())
def test_creep_contains_the_mp_route(mat, js, jt, negative):
    """U(t), yield time, onset time and eta_eff of creep from rest against the library's mp route at 2d and
    the plain formulas at 2d (t_Y = -lambda log(1 - mu U_Y/sigma), eta_eff = eta/(1 - mu U_Y/sigma))."""
    m, kind, UY = mat
    mu, eta = Decimal(m.mu), Decimal(m.eta)
    sigma = mu * UY * js / 100                              # 0.01 .. 4 times the yield stress
    if negative:
        sigma = -sigma
    lam = eta / mu
    t = lam * jt / 100                                      # 0 .. 3 lambda
    r = certified_creep(m, str(sigma), [str(t)], dps=D)
    ref = creep(m, str(sigma), [str(t)], dps=2 * D)
    _check(r.U_enclosure[0], ref.U[0])
    with mpmath.workdps(2 * D):
        s, Y = abs(_mpf(str(sigma))), _mpf(str(UY))
        mub, etab = _mpf(str(mu)), _mpf(str(eta))
        above = abs(sigma) > mu * UY
        if kind == "heaviside" and above:
            _check(r.yield_time_enclosure, -etab / mub * mpmath.log(1 - mub * Y / s))
        else:
            assert r.yield_time_enclosure is None and ref.yield_time is None
        if above:
            _check(r.eta_eff_enclosure, etab / (1 - mub * Y / s))
            _check(r.eta_eff_enclosure, abs(ref.effective_viscosity))
        else:
            assert r.eta_eff_enclosure == ("inf", "inf")
        if kind == "linear" and abs(sigma) > mu * Decimal(m.yield_function.U_y):
            _check(r.onset_time_enclosure, -etab / mub * mpmath.log(1 - mub * _Uy(m, kind) / s))
        if ref.onset_time is not None and r.onset_time_enclosure is not None and ref.onset_time != 0:
            _check(r.onset_time_enclosure, ref.onset_time)


@pytest.mark.parametrize("kind", ["linear", "power2"])
def test_creep_U_solves_its_defining_integral(kind):
    """U(t) of the plastic piece: t = lambda int_0^U dV/((s - V)(1 - h(V))) by quadrature brackets t."""
    UY, mu, eta = "0.05", "100", "10"
    yf = Linear(UY, "0.02") if kind == "linear" else PowerLaw(UY, 2)
    m = Material(mu, eta, yf)
    for sigma in ("3", "5", "7"):                           # below, at and above the yield stress 5
        r = certified_creep(m, sigma, ["0.05", "0.3"], dps=D)
        with mpmath.workdps(2 * D):
            s, Y, Uy, lam = _mpf(sigma) / 100, _mpf(UY), _Uy(m, kind), _mpf("0.1")
            T = lambda u: lam * mpmath.quad(                               # noqa: E731
                lambda v: 1 / ((s - v) * (1 - _h(kind, v, Y, Uy))), [0, Uy, u] if 0 < Uy < u else [0, u])
            for t, enc in zip(("0.05", "0.3"), r.U_enclosure):
                lo, hi = _mpf(enc[0]), _mpf(enc[1])
                assert T(lo) <= _mpf(t) * (1 + mpmath.mpf(10) ** -50) and _mpf(t) * (1 - mpmath.mpf(10) ** -50) <= T(hi)


@pytest.mark.parametrize("d", [100])
def test_at_100_digits(d):
    """The three scenes at 100 digits against the library's mp route at 200."""
    m = Material("2", "0.5", PowerLaw("1", 2))
    with mpmath.workdps(2 * d + 20):
        _check(certified_loading(m, "0.7", dps=d).enclosures[0], mpmath.tanh(mpmath.mpf("0.7")), d=d)
    _check(certified_cycle_amplitude(m, "2", dps=d).enclosures[0], cycle_amplitude(m, "2", dps=2 * d), d=d)
    r = certified_creep(m, "3", ["1"], dps=d)
    _check(r.U_enclosure[0], creep(m, "3", ["1"], dps=2 * d).U[0], d=d)
    h = certified_creep(Material("2", "0.5", Heaviside("1")), "3", ["1"], dps=d)
    with mpmath.workdps(2 * d + 20):
        _check(h.yield_time_enclosure, -mpmath.mpf("0.25") * mpmath.log(1 - mpmath.mpf(2) / 3), d=d)


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(materials(("power2", "sin2", "linear")), st.integers(1, 2000))
def test_moduli_contain_the_mp_route(mat, j):
    """The certified G', G'' of the smooth families (their plastic integral with D/t^2) against the
    library's mp route at 2d digits."""
    from vep_exact.cycle_moduli import moduli

    m, kind, UY = mat
    g = str(UY * j / 200)                                   # 0.005 .. 10 U_Y
    c = moduli(m, [g], omega="0.7", dps=D, certify=True)
    ref = moduli(m, [g], omega="0.7", dps=2 * D)
    _check(c.storage_enclosure[0], ref.storage[0], slack=mpmath.mpf(10) ** -(2 * D - 10))
    _check(c.loss_enclosure[0], ref.loss[0], slack=mpmath.mpf(10) ** -(2 * D - 10))
