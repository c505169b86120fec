"""The yield functions' loading branches: float64 against mp, mp against 2x digits, against quadrature."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from vep_exact.context import FLOAT64, mp
from vep_exact.errors import InvalidParameter
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2

MP50 = mp(50)

BUILTINS = [
    Heaviside(1.0),
    Linear(1.0, 0.0), Linear(1.0, 0.5), Linear(1.0, 0.75), Linear(1.0, 1 - 1e-12), Linear(2.5, 1e-9),
    PowerLaw(1.0, 1), PowerLaw(1.0, 2), PowerLaw(1.0, 0.05), PowerLaw(1.0, 0.3), PowerLaw(1.0, 0.5),
    PowerLaw(1.0, 0.999), PowerLaw(1.0, 1.5), PowerLaw(1.0, 3.7), PowerLaw(1.0, 10), PowerLaw(1.0, 100),
    PowerLaw(1.0, 1000), PowerLaw(0.045, 2.5),
    Sin2(1.0), Sin2(0.2),
]
STRAINS = np.logspace(-12, 6, 37)


def _rel(a, b):
    a = np.asarray(a, dtype=float)
    b = np.asarray(MP50.to_float(b) if np.asarray(b).dtype == object else b, dtype=float)
    scale = np.maximum(np.abs(b), 1e-300)
    return np.max(np.abs(a - b) / scale)


@pytest.mark.parametrize("yf", BUILTINS, ids=repr)
def test_float64_matches_mp50_from_rest(yf):
    d = STRAINS * yf.U_Y
    f = yf.loading(0.0, d)
    m = yf.loading(MP50.convert(0), MP50.convert(d), MP50)
    assert _rel(f, m) <= 1e-14


@pytest.mark.parametrize("yf", BUILTINS, ids=repr)
@pytest.mark.parametrize("start", [0.3, 0.9, 0.999999])
def test_float64_matches_mp50_from_any_state(yf, start):
    u0 = start * yf.U_Y
    d = STRAINS * yf.U_Y
    f = yf.loading(u0, d)
    m = yf.loading(MP50.convert(u0), MP50.convert(d), MP50)
    assert _rel(f, m) <= 1e-14


@pytest.mark.parametrize("yf", [y for y in BUILTINS if y.kind in ("linear", "power")
                                and not (y.kind == "power" and y.n <= 1)], ids=repr)
def test_float64_matches_mp50_above_saturation(yf):
    """A state prepared above U_Y relaxes back to U_Y under loading (h > 1 there)."""
    u0 = 1.5 * yf.U_Y
    d = STRAINS[::4] * yf.U_Y
    f = yf.loading(u0, d)
    m = yf.loading(MP50.convert(u0), MP50.convert(d), MP50)
    assert np.all(f <= u0) and np.all(f >= yf.U_Y * (1 - 1e-15))
    tol = 1e-14 if yf.kind == "linear" or yf.n < 100 else 1e-10
    assert _rel(f, m) <= tol


@pytest.mark.parametrize("yf", [Linear(1.0, 0.5), PowerLaw(1.0, 2), PowerLaw(1.0, 3.7), PowerLaw(1.0, 0.3), Sin2(1.0)],
                         ids=repr)
@pytest.mark.parametrize("d", [20, 30])
def test_mp_d_digits_against_2d(yf, d):
    lo, hi = mp(d), mp(2 * d)
    strains = ["1e-10", "0.01", "0.7", "3", "40"]
    a = yf.loading(lo.convert("0.2"), lo.convert(strains), lo)
    b = yf.loading(hi.convert("0.2"), hi.convert(strains), hi)
    for x, y in zip(a, b):
        err = abs(hi.mpf(x) - y) / abs(y)
        assert err < hi.mpf(10) ** (-(d - 2))


@pytest.mark.parametrize("yf", [Linear(1.0, 0.5), PowerLaw(1.0, 1), PowerLaw(1.0, 2), PowerLaw(1.0, 3.7),
                                PowerLaw(1.0, 0.3), PowerLaw(1.0, 40), Sin2(1.0)], ids=repr)
def test_loading_strain_against_quadrature(yf):
    """eps(U) = int dU/(1 - h(U)) (eq. gamma_(U)) by mpmath quad, an independent route."""
    m = MP50.mp
    for u0, u1 in [(0.0, 0.3), (0.1, 0.9), (0.5, 0.999), (0.0, 0.9999999)]:
        brk = [u0] + ([yf.U_y] if u0 < yf.U_y < u1 else []) + [u1]
        ref = m.quad(lambda u: 1 / (1 - MP50.array(yf.h(MP50.convert(u), MP50))[()]), brk)
        got = yf.loading_strain(MP50.convert(u0), MP50.convert(u1), MP50)
        assert abs(got - ref) <= m.mpf(10) ** -25 * abs(ref)
        got64 = yf.loading_strain(u0, u1)
        assert abs(float(got64) - float(ref)) <= 1e-14 * float(ref)


@pytest.mark.parametrize("yf", BUILTINS, ids=repr)
def test_loading_inverts_loading_strain(yf):
    u = np.array([1e-9, 0.01, 0.2, 0.6, 0.95, 0.999999]) * yf.U_Y
    if yf.kind == "heaviside":
        np.testing.assert_allclose(yf.loading_strain(0.0, u), u, rtol=1e-15)
        return
    e = yf.loading_strain(0.0, u)
    np.testing.assert_allclose(yf.loading(0.0, e), u, rtol=2e-15)


@pytest.mark.parametrize("bad, match", [
    (lambda: Heaviside(0), "U_Y"), (lambda: Heaviside(-1), "U_Y"), (lambda: Heaviside(float("nan")), "U_Y"),
    (lambda: Heaviside(float("inf")), "U_Y"), (lambda: Linear(1.0, 1.0), "U_y"), (lambda: Linear(1.0, 1.2), "U_y"),
    (lambda: Linear(1.0, -0.1), "U_y"), (lambda: PowerLaw(1.0, 0), "n"), (lambda: PowerLaw(1.0, -2), "n"),
    (lambda: PowerLaw(1.0, float("nan")), "n"), (lambda: PowerLaw(1.0, "abc"), "n"), (lambda: Sin2(0), "U_Y"),
    (lambda: Heaviside(True), "U_Y"),
])
def test_bad_parameters(bad, match):
    with pytest.raises(InvalidParameter, match=match):
        bad()


yield_functions = st.one_of(
    st.floats(0.01, 10).map(Heaviside),
    st.tuples(st.floats(0.01, 10), st.floats(0, 0.99)).map(lambda p: Linear(p[0], p[0] * p[1])),
    st.tuples(st.floats(0.01, 10), st.floats(0.05, 50)).map(lambda p: PowerLaw(p[0], p[1])),
    st.floats(0.01, 10).map(Sin2),
)


@given(yf=yield_functions, start=st.floats(0, 0.999), d=st.lists(st.floats(0, 50), min_size=2, max_size=6))
def test_loading_is_monotone_and_bounded(yf, start, d):
    u0 = start * yf.U_Y
    d = np.sort(np.array(d)) * yf.U_Y
    u = yf.loading(u0, d)
    assert np.all(np.diff(u) >= 0)
    assert np.all(u >= u0) and np.all(u <= yf.U_Y)


@given(yf=yield_functions)
def test_loading_tends_to_saturation(yf):
    """Exponential approach exp(-h'(U_Y) eps) where h'(U_Y) is finite (h' = n/U_Y for the power law);
    sin^2 has h'(U_Y) = 0: algebraic, U_Y - U ~ 4 U_Y^2/(pi^2 eps)."""
    eps = 200 * yf.U_Y * (max(1.0, 1 / yf.n) if yf.kind == "power" else 1.0)
    u = float(yf.loading(0.0, eps))
    if yf.kind == "sin2":
        assert yf.U_Y - u == pytest.approx(4 * yf.U_Y ** 2 / (math.pi ** 2 * eps), rel=1e-4)
    else:
        assert u == pytest.approx(yf.U_Y, rel=1e-9)


@given(yf=yield_functions, start=st.floats(0, 0.99), d=st.floats(1e-6, 20))
def test_float64_agrees_with_mp(yf, start, d):
    u0, dd = start * yf.U_Y, d * yf.U_Y
    f = float(yf.loading(u0, dd))
    m = float(yf.loading(MP50.convert(u0), MP50.convert(dd), MP50))
    assert abs(f - m) <= 1e-14 * abs(m)
