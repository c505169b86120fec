"""CustomYield: safe parsing, validation messages, thresholds, and loading curves vs the built-ins."""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from vep_exact.context import mp
from vep_exact.families.custom import CustomYield, parse_formula
from vep_exact.errors import InvalidParameter
from vep_exact.shear import leg
from vep_exact.families import Linear, PowerLaw, Sin2

LINEAR_TEXT = "Piecewise((0, Abs(U) <= 0.2), ((Abs(U) - 0.2)/0.5, True))"
SIN2_TEXT = "Piecewise((sin(pi*Abs(U)/(2*0.7))**2, Abs(U) < 0.7), (1, True))"


@pytest.fixture(scope="module")
def linear_pair():
    return CustomYield(LINEAR_TEXT), Linear("0.7", "0.2")


# ------------------------------------------------------------------ parsing
@pytest.mark.parametrize("text, words", [
    ("__import__('os').system('x')", "dunder"),
    ("U.__class__", "dunder"),
    ("U.real", "attribute"),
    ("lambda: 1", "lambda"),
    ("open('f')", "'open' are not allowed"),
    ("eval('1')", "'eval' are not allowed"),
    ("exp(U).func", "attribute"),
    ("'U'", "strings"),
    ("f'{U}'", "strings"),
    ("U[0]", "indexing"),
    ("[U for U in (1,)]", "lists"),
    ("x + U", "unknown name 'x'"),
    ("exp", "must be called"),
    ("Min(1, U, key=U)", "keyword"),
    ("U ^ 2", "**"),
    ("U < 1", "only as Piecewise"),
    ("Piecewise((1, U))", "condition"),
    ("9**9**9", "too large"),
    ("U**100000", "too large"),
    ("1j*U", "complex"),
    ("U if U > 0 else 0", "IfExp"),
    ("(U := 2)", "NamedExpr"),
    ("U +", "not a valid expression"),
    ("", "empty"),
    ("U + " * 200 + "U", "too long"),
    ("sin(U, U)", "argument"),
])
def test_malicious_or_invalid_text_is_rejected(text, words):
    with pytest.raises(InvalidParameter) as info:
        parse_formula(text)
    assert words in str(info.value)


def test_decimal_literals_are_exact_rationals():
    e = parse_formula("Min(1, Abs(U)/0.3)")
    assert sp.Rational(3, 10) in [1 / a for a in e.atoms(sp.Rational)] or e.has(sp.Rational(10, 3))


def test_sympy_expression_input_and_one_symbol_rule():
    x = sp.Symbol("x")
    yf = CustomYield(sp.Min(1, (sp.Abs(x) / sp.Rational(1, 2)) ** 2))
    assert yf.U_Y == pytest.approx(0.5, abs=1e-15)
    with pytest.raises(InvalidParameter, match="one symbol"):
        CustomYield(sp.Min(1, x * sp.Symbol("y")))


# ------------------------------------------------------------------ validation messages
@pytest.mark.parametrize("text, msg", [
    ("0.5 + U**2", "h(0) = 0.5 but must be 0"),
    ("Min(1, Abs(sin(20*U)))", "h decreases between"),
    ("Min(1, U)", "not even"),
    ("Min(1, Abs(U)) - 0.2*Heaviside(Abs(U) - 2)", "beyond the saturation yield"),
    ("Min(1, Abs(U))*0.5", "never reaches 1"),
    ("Min(1, -Abs(U))", "decreases"),
    ("log(Abs(U))", "at U = 0"),
    ("Min(1, Abs(U)) + Max(0, Abs(U) - 2)*0 + Piecewise((0, Abs(U) < 3), (Abs(U) - 3, True))*0 - "
     "Piecewise((0, Abs(U) < 1.5), (0.5, True))", "beyond"),
])
def test_invalid_yield_functions_get_clear_messages(text, msg):
    with pytest.raises(InvalidParameter) as info:
        CustomYield(text)
    assert msg in str(info.value)


def test_non_monotone_below_yield_is_rejected():
    with pytest.raises(InvalidParameter, match="decreases"):
        CustomYield("Min(1, Abs(U)**2 * (1 + 0.5*sin(40*U)**2))")


# ------------------------------------------------------------------ thresholds
def test_thresholds_of_a_linear_piecewise(linear_pair):
    c, _ = linear_pair
    ctx = mp(40)
    assert abs(c.U_y_in(ctx) - ctx.mp.mpf("0.2")) < ctx.mp.mpf(10) ** -38
    assert abs(c.U_Y_in(ctx) - ctx.mp.mpf("0.7")) < ctx.mp.mpf(10) ** -38
    assert c.clipped is False
    assert c.kind == "custom"


def test_thresholds_tangent_saturation():
    # h'(U_Y) = 0 for the sin^2: U_Y still to full working precision (bisection at double digits)
    c = CustomYield(SIN2_TEXT)
    ctx = mp(30)
    assert abs(c.U_Y_in(ctx) - ctx.mp.mpf("0.7")) < ctx.mp.mpf(10) ** -28
    assert c.clipped is True
    assert c.U_y == 0.0


def test_power_law_threshold_is_the_root_of_h_minus_1():
    c = CustomYield("(Abs(U)/0.35)**3")
    ctx = mp(50)
    assert abs(c.U_Y_in(ctx) - ctx.mp.mpf("0.35")) < ctx.mp.mpf(10) ** -48


# ------------------------------------------------------------------ loading curves vs built-ins
@pytest.mark.parametrize("u0", [0.0, 0.1, 0.35, 0.69, 0.95])
def test_linear_custom_matches_builtin_float64(linear_pair, u0):
    c, L = linear_pair
    d = np.array([0.0, 1e-6, 0.05, 0.3, 1.0, 4.0, 30.0])
    got = c.loading(u0, d)
    ref = L.loading(u0, d)
    assert np.max(np.abs(got - ref)) < 1e-12


def test_linear_custom_matches_builtin_mp(linear_pair):
    c, L = linear_pair
    ctx = mp(40)
    d = ctx.array(["0.001", "0.4", "3", "25"])
    for u0 in ("0", "0.45", "0.85"):
        got = c.loading(ctx.convert(u0), d, ctx)
        ref = L.loading(ctx.convert(u0), d, ctx)
        assert max(abs(a - b) for a, b in zip(got, ref)) < ctx.mp.mpf(10) ** -36


def test_linear_custom_strain_matches_builtin(linear_pair):
    c, L = linear_pair
    ctx = mp(30)
    for a, b in [("0.05", "0.5"), ("0.25", "0.6999"), ("0.3", "0.3")]:
        got = c.loading_strain(ctx.convert(a), ctx.convert(b), ctx)
        ref = L.loading_strain(ctx.convert(a), ctx.convert(b), ctx)
        assert abs(got - ref) < ctx.mp.mpf(10) ** -26 * (1 + abs(ref))
    assert math.isinf(c.loading_strain(0.1, 0.7))


def test_power2_custom_matches_builtin_including_relaxation_from_above():
    c = CustomYield("U**2/0.49")
    P = PowerLaw("0.7", 2)
    d = np.array([0.01, 0.2, 1.0, 5.0])
    for u0 in (0.0, 0.3, 1.4):
        assert np.max(np.abs(c.loading(u0, d) - P.loading(u0, d))) < 1e-12


def test_sin2_custom_matches_builtin():
    c = CustomYield(SIN2_TEXT)
    S = Sin2("0.7")
    d = np.array([0.05, 0.5, 3.0])
    assert np.max(np.abs(c.loading(0.1, d) - S.loading(0.1, d))) < 1e-12


def test_infinite_slope_saturates_at_finite_strain():
    # h = 1 - sqrt(1 - U/U_Y): eps(0 -> U) = 2 U_Y (1 - sqrt(1 - U/U_Y)) reaches U_Y at eps = 2 U_Y
    c = CustomYield("Min(1, 1 - sqrt(1 - Min(1, Abs(U)/0.5)))")
    ctx = mp(30)
    m = ctx.mp
    for e in ("0.2", "0.6", "0.99"):
        ev = m.mpf(e)
        exact = m.mpf("0.5") * (1 - (1 - ev) ** 2)
        assert abs(c.loading(m.zero, ev, ctx) - exact) < m.mpf(10) ** -27
    assert c.loading(m.zero, m.mpf("1.2"), ctx) == c.U_Y_in(ctx)


def test_leg_accepts_a_custom_yield_function(linear_pair):
    c, L = linear_pair
    for U0, inc in [(0.0, 0.8), (0.5, -1.5), (-0.6, 2.0)]:
        assert abs(float(leg(c, U0, inc)) - float(leg(L, U0, inc))) < 1e-12


def test_h_evaluates_in_both_contexts(linear_pair):
    c, L = linear_pair
    x = np.array([-0.9, -0.3, 0.0, 0.25, 0.6])
    assert np.allclose(c.h(x), L.h(x), rtol=0, atol=1e-15)
    ctx = mp(30)
    got = c.h(ctx.array(["0.45"]), ctx)
    assert abs(got[0] - ctx.mp.mpf("0.5")) < ctx.mp.mpf(10) ** -29
    hm = c.hardening_ratio(np.array([0.1, 0.45]))
    assert math.isinf(hm[0]) and abs(hm[1] - 1.0) < 1e-14


def test_numeric_calls_keep_the_global_mpmath_precision(linear_pair):
    c, _ = linear_pair
    before = mpmath.mp.dps
    c.loading(0.1, 0.5)
    c.loading(mp(45).convert("0.1"), mp(45).convert("0.5"), mp(45))
    assert mpmath.mp.dps == before


def test_value_semantics():
    a = CustomYield("Min(1, (Abs(U)/0.3)**2)")
    b = CustomYield(" Min(1, (Abs(U)/0.3)**2) ")
    assert a == b and hash(a) == hash(b)
    assert "custom" in a.describe()
    assert "CustomYield(" in repr(a)
    assert isinstance(a.sympy_h, sp.Basic)


# ------------------------------------------------------------------ independent routes
from hypothesis import given, strategies as st  # noqa: E402


@given(u0=st.floats(0.0, 1.2), delta=st.floats(0.0, 8.0))
def test_property_linear_custom_equals_builtin(linear_pair, u0, delta):
    c, L = linear_pair
    assert abs(float(c.loading(u0, delta)) - float(L.loading(u0, delta))) < 1e-12


def test_erf_yield_function_matches_direct_quadrature_and_findroot():
    # no closed form: compare the s-variable quadrature + Newton branch with a plain route,
    # mpmath quad of 1/(1-h) in U and findroot (secant) on eps(U) = delta
    c = CustomYield("Min(1, 1.2*erf(Abs(U)/0.3))")
    ctx = mp(25)
    m = ctx.mp
    UY = c.U_Y_in(ctx)
    # U_Y solves 1.2 erf(U_Y/0.3) = 1
    assert abs(m.mpf("1.2") * m.erf(UY / m.mpf("0.3")) - 1) < m.mpf(10) ** -22
    h = lambda u: m.mpf("1.2") * m.erf(u / m.mpf("0.3"))  # noqa: E731
    u0 = m.mpf("0.05")
    for e in ("0.1", "0.4"):
        got = c.loading(u0, m.mpf(e), ctx)
        ref = m.findroot(lambda U: m.quad(lambda v: 1 / (1 - h(v)), [u0, U]) - m.mpf(e), (got * 0.99, got * 1.01),
                         solver="secant")
        assert abs(got - ref) < m.mpf(10) ** -20


def test_strain_and_loading_are_inverse_for_a_non_builtin(linear_pair):
    c = CustomYield("Min(1, 1.2*erf(Abs(U)/0.3))")
    ctx = mp(30)
    m = ctx.mp
    for u0, d in (("0", "0.3"), ("0.1", "2"), ("0.25", "0.01")):
        U = c.loading(m.mpf(u0), m.mpf(d), ctx)
        back = c.loading_strain(m.mpf(u0), U, ctx)
        assert abs(back - m.mpf(d)) < m.mpf(10) ** -25 * (1 + m.mpf(d))


@pytest.mark.parametrize("text", [
    "Min(1, Abs(U)*1e-7 + 1e-300*Abs(sin(exp(exp(exp(Abs(U)))))))",
    "Min(1, Abs(U)*1e-7 + 1e-300*2**(2**Abs(U)))",
])
def test_explosive_formulas_are_rejected_instead_of_hanging(text):
    # mp evaluation is guarded: exp/power results beyond exponent ~1e6 and trig of |x| > 1e30 raise
    with pytest.raises(InvalidParameter, match="cannot be evaluated"):
        CustomYield(text)
