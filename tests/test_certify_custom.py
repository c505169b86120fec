"""Certified moduli of user yield functions (vep_exact.certify_custom): formulas with a built-in twin against the
twin's certified enclosure and its mp moduli at twice the digits, a formula without a twin against the
library's mp route of the same CustomYield at more digits, and the refusals (one line each)."""

from __future__ import annotations

import flint  # noqa: F401  (the certify extra is part of the test extra: a missing package fails here)
import mpmath
import pytest
import sympy

from vep_exact import CustomYield, Material, PowerLaw, Sin2
from vep_exact.certify_custom import compile_h
from vep_exact.cycle_moduli import moduli
from vep_exact.errors import InvalidParameter, NoConvergence

D = 30


def _inside(enc, ref, d=D, slack=None):
    """ref inside [lower, upper] (up to the error of ref); width <= 10^-(d-1) relative."""
    with mpmath.workdps(2 * d + 20):
        lo, hi = mpmath.mpf(enc[0]), mpmath.mpf(enc[1])
        tol = (slack if slack is not None else mpmath.mpf(10) ** -(2 * d - 8)) * abs(ref)
        assert lo - tol <= ref <= hi + tol, (enc, ref)
        assert lo <= hi and hi - lo <= mpmath.mpf(10) ** -(d - 1) * max(abs(lo), abs(hi)), enc


def _overlap(a, b):
    with mpmath.workdps(2 * D + 20):
        assert mpmath.mpf(a[0]) <= mpmath.mpf(b[1]) and mpmath.mpf(b[0]) <= mpmath.mpf(a[1]), (a, b)


TWINS = [
    ("Min(1, (Abs(U)/0.5)**2)", PowerLaw("0.5", 2), "0.01"),
    ("Min(1, Abs(U)/0.5)", PowerLaw("0.5", 1), "0.7"),
    ("Piecewise((sin(pi*Abs(U))**2, Abs(U) < 1/2), (1, True))", Sin2("0.5"), "1"),
]


@pytest.mark.parametrize("formula,twin,gamma", TWINS)
def test_formula_with_a_twin_matches_the_certified_family_and_mp_at_twice_the_digits(formula, twin, gamma):
    """The custom route (double integral in s, interval Newton on an integral) against the built-in closed
    forms: the enclosures overlap the family's certified ones and contain its mp moduli at 60 digits."""
    c = moduli(Material("1.7", "0.3", CustomYield(formula)), gamma, omega="2", dps=D, certify=True)
    t = moduli(Material("1.7", "0.3", twin), gamma, omega="2", dps=D, certify=True)
    r = moduli(Material("1.7", "0.3", twin), gamma, omega="2", dps=2 * D)
    for enc, tw, ref in ((c.storage_enclosure, t.storage_enclosure, r.storage),
                         (c.loss_enclosure, t.loss_enclosure, r.loss), (c.U_m_enclosure, t.U_m_enclosure, r.U_m)):
        _overlap(enc, tw)
        _inside(enc, ref, slack=mpmath.mpf(10) ** -(2 * D - 12))


def test_formula_without_a_twin_against_the_mp_route_of_the_same_yield_function():
    """h = (e^U - 1)/(e - 1), clipped at U_Y = 1: no built-in family; the reference is the library's mp route
    of the same CustomYield (Gauss-Legendre strain and moduli quadratures, no Arb) at 36 digits, whose error
    is far below the 1e-29 width."""
    yf = CustomYield("Min(1, (exp(Abs(U)) - 1)/(E - 1))")
    c = moduli(Material(1, 0, yf), "0.2", dps=D, certify=True)
    r = moduli(Material(1, 0, yf), "0.2", dps=36)
    for enc, ref in ((c.storage_enclosure, r.storage), (c.loss_enclosure, r.loss), (c.U_m_enclosure, r.U_m)):
        _inside(enc, ref, slack=mpmath.mpf(10) ** -34)


def test_walker_maps_each_function_onto_arb():
    """Every supported function against mpmath at a point (a ball of radius 0 in, a ball holding the value out)."""
    U = sympy.Symbol("U", real=True)
    expr = (sympy.exp(U) + sympy.log(1 + U) + sympy.sqrt(U) + sympy.sin(U) * sympy.cos(U) + sympy.tan(U)
            + sympy.tanh(U) + sympy.atan(U) + sympy.erf(U) + sympy.pi * U ** 3 + sympy.E ** U + 2 ** U
            + U ** sympy.Rational(3, 2) + sympy.Rational(1, 3) / (1 + U) ** 2)
    c = compile_h(flint, expr, U, sympy.Rational(1, 10 ** 9))
    with mpmath.workdps(40):
        x = mpmath.mpf(3) / 10
        ref = sympy.lambdify(U, expr, "mpmath")(x)
    with flint.ctx.workprec(120):
        v = c.fn(flint.acb(flint.arb(3) / 10), True)
        diff = v.real - flint.arb(mpmath.nstr(ref, 40, strip_zeros=False))
        assert abs(diff) < flint.arb("1e-33") and v.real.rad() < flint.arb("1e-30") and v.imag == 0
    assert c.conditions == []


@pytest.mark.parametrize("make,needle", [
    (lambda: CustomYield(sympy.Min(1, sympy.Float(2.5) * sympy.Abs(sympy.Symbol("U", real=True)))), "is a float"),
    (lambda: CustomYield("Heaviside(Abs(U) - 1/2)"), "abrupt"),
    (lambda: CustomYield("(Abs(U)/0.5)**2"), "not clipped"),
    (lambda: CustomYield("Min(1, Max(0, Abs(U) - 0.2)/0.5)"), "U_y = 0.2"),
])
def test_what_cannot_be_certified_is_refused_in_one_line(make, needle):
    with pytest.raises(InvalidParameter) as e:
        moduli(Material(1, 0, make()), "1", dps=20, certify=True)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_a_function_without_an_arb_counterpart_is_named():
    """The formulas CustomYield accepts all map onto Arb; a sympy expression beyond them is refused by name."""
    U = sympy.Symbol("U", real=True)
    with pytest.raises(InvalidParameter, match="^certify: custom yield function: sinh has no certified Arb counterpart"):
        compile_h(flint, sympy.Min(1, sympy.sinh(U)), U, sympy.Rational(1, 10 ** 9))


def test_a_kink_below_the_amplitude_is_refused():
    """h linear with a change of slope at U = 0.2 < U_m: the branch chosen above U = 0 stops holding."""
    yf = CustomYield("Min(1, Piecewise((Abs(U), Abs(U) < 0.2), (0.2 + 2*(Abs(U) - 0.2), True)))")
    with pytest.raises((InvalidParameter, NoConvergence)) as e:
        moduli(Material(1, 0, yf), "1", dps=20, certify=True)
    assert "kink" in str(e.value) and "\n" not in str(e.value)
    # below the kink the branch holds on [0, U_m] and the moduli are those of the linear h = U, U_Y = 1
    c = moduli(Material(1, 0, yf), "0.05", dps=20, certify=True)
    r = moduli(Material(1, 0, PowerLaw(1, 1)), "0.05", dps=40)
    _inside(c.storage_enclosure, r.storage, d=20, slack=mpmath.mpf(10) ** -36)


def test_loading_and_cycle_amplitude_against_closed_forms():
    """U(eps) from rest of h = (U/U_Y)^2 is U_Y tanh(eps/U_Y) (mpmath at 60 digits); U_m against the certified
    twin's enclosure; creep is refused in one line."""
    from vep_exact.certify_scenes import certified_creep, certified_cycle_amplitude, certified_loading

    m = Material(1, 1, CustomYield("Min(1, (Abs(U)/0.5)**2)"))
    r = certified_loading(m, ["0.3", "-1.5"], dps=D)
    with mpmath.workdps(2 * D):
        for enc, e in zip(r.enclosures, ["0.3", "-1.5"]):
            _inside(enc, mpmath.mpf("0.5") * mpmath.tanh(mpmath.mpf(e) / mpmath.mpf("0.5")))
    a = certified_cycle_amplitude(m, "2", dps=D).enclosures[0]
    b = certified_cycle_amplitude(Material(1, 1, PowerLaw("0.5", 2)), "2", dps=D).enclosures[0]
    _overlap(a, b)
    with pytest.raises(InvalidParameter, match="custom creep has no closed form"):
        certified_creep(m, "2", [1], dps=20)
