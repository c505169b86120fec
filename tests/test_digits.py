"""The precision contract: at dps = d every mp result is right to a few units of its d-th digit.

Checked against values at twice the digits through a different route where one exists (mpmath's own
quadrature and root finding of the cycle written from eq. (C) and eq. ``G''integral``, the closed forms of
the abrupt h), and against the library at 60 digits over the whole extreme table.
"""

from __future__ import annotations

from decimal import Decimal
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.asymptotes import asymptotic_coefficient, moduli_asymptotes
from vep_exact.context import mp
from vep_exact.creep import creep
from vep_exact.cycle_moduli import moduli
from vep_exact.laos import srfs
from vep_exact.precision import conditioning_digits, exact, exact_difference

D = 30
TOL = mpmath.mpf("5e-30")
UY = "0.05"   # not a binary number: the decimal strings must be read exactly
FAMILIES = {
    "heaviside": Heaviside(UY), "linear": Linear(UY), "linear_Uy_0.999": Linear(UY, "0.04995"),
    "power1": PowerLaw(UY, 1), "power2": PowerLaw(UY, 2), "power8": PowerLaw(UY, 8),
    "power2.5": PowerLaw(UY, "2.5"), "sin2": Sin2(UY),
}
RATIOS = ["1e-6", "1e-3", "0.5", "0.999999999999", "1.000000000001", "3", "50", "1e4", "1e8"]


def _gamma(ratio):
    return str(Decimal(ratio) * Decimal(UY))


def _rel(a, b):
    a, b = mpmath.mpf(a), mpmath.mpf(b)
    return abs(a - b) / abs(b) if b else abs(a - b)


@pytest.fixture(autouse=True)
def _global_precision():
    with mpmath.workdps(90):
        yield


# ----------------------------------------------------------------------------- independent routes
def _heaviside_exact(g, Y):
    """G'/mu, G''/mu of the abrupt h from the closed forms, in plain mpmath at 90 digits."""
    g, Y = mpmath.mpf(Fraction(g).numerator) / Fraction(g).denominator, mpmath.mpf(Fraction(Y).numerator) / Fraction(Y).denominator
    if g <= Y:
        return mpmath.mpf(1), mpmath.mpf(0)
    r = Y / g
    x = 4 * mpmath.asin(mpmath.sqrt(r))
    return (x - mpmath.sin(x)) / (2 * mpmath.pi), 4 * r * (1 - r) / mpmath.pi


def _plastic_strain(kind, U, Y, Uy):
    """int_{U_y}^{U} dU/(1 - h) for the smooth families (closed forms, eq. ``gamma_(U)``)."""
    if kind == "sin2":
        k = mpmath.pi / (2 * Y)
        return mpmath.tan(k * U) / k
    if kind == "power2":
        return Y * mpmath.atanh(U / Y)
    a = Y - Uy                                  # linear: h = (U - U_y)/a
    return a * mpmath.log(a / (Y - U))


def _h(kind, U, Y, Uy):
    if kind == "sin2":
        return mpmath.sin(mpmath.pi * U / (2 * Y)) ** 2
    if kind == "power2":
        return (U / Y) ** 2
    return (U - Uy) / (Y - Uy)


def _smooth_direct(kind, g, Y, Uy):
    """G'/mu, G''_ep/mu from eq. (C) and eq. ``G''integral`` by mpmath's findroot and quad (90 digits):
    the up-leg eps_up(U) = U + U_m - gamma up to U_y, then U_y + U_m - gamma + Lp(U); U_m + U_y + Lp(U_m) = 2 gamma."""
    g, Y, Uy = (mpmath.mpf(Fraction(v).numerator) / Fraction(v).denominator for v in (g, Y, Uy))
    if g <= Uy:
        return mpmath.mpf(1), mpmath.mpf(0)
    f = lambda u: u + Uy + _plastic_strain(kind, u, Y, Uy) - 2 * g  # noqa: E731
    # bisection in t = log(U_Y - U) (f decreases in t), to the last bit of 90 digits
    lo, hi = mpmath.log(Y - Uy) - 150, mpmath.log(Y - Uy)
    for _ in range(420):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if f(Y - mpmath.exp(mid)) > 0 else (lo, mid)
    Um = Y - mpmath.exp((lo + hi) / 2)
    eps = lambda u: (u + Um - g) if u <= Uy else (Uy + Um - g + _plastic_strain(kind, u, Y, Uy))  # noqa: E731
    pts = [-Um, Uy, Um] if Uy > 0 else [-Um, 0, Um]
    Is = mpmath.quad(lambda u: mpmath.sqrt(max(g * g - eps(u) ** 2, 0)), pts)   # >= 0 up to rounding at U_m
    Il = mpmath.quad(lambda u: u * _h(kind, u, Y, Uy) / (1 - _h(kind, u, Y, Uy)), [Uy, Um])
    return 2 * Is / (mpmath.pi * g * g), 2 * Il / (mpmath.pi * g * g)


# ----------------------------------------------------------------------------- the extreme table
@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("name", list(FAMILIES))
def test_moduli_to_the_last_digit_over_the_extreme_table(name, ratio):
    """dps = 30 against dps = 60 (relative error <= 5e-30 for G', G'' and U_m)."""
    m = Material("1", "0", FAMILIES[name])
    g = _gamma(ratio)
    a = moduli(m, g, dps=D)
    b = moduli(m, g, dps=2 * D)
    assert a.ctx.dps == D and isinstance(a.storage, type(mp(D).mpf(1)))
    for x, y in ((a.storage, b.storage), (a.loss, b.loss), (a.U_m, b.U_m)):
        assert _rel(x, y) <= TOL, (name, ratio, _rel(x, y))


@pytest.mark.parametrize("ratio", RATIOS)
def test_heaviside_against_its_closed_form_in_plain_mpmath(ratio):
    g = _gamma(ratio)
    r = moduli(Material("1", "0", Heaviside(UY)), g, dps=D)
    s, l = _heaviside_exact(g, UY)
    assert _rel(r.storage, s) <= TOL
    assert (r.loss == 0 and l == 0) or _rel(r.loss, l) <= TOL


NEAR = ["0.999999999999", "1.000000000001"]
DIRECT = ([("linear", r) for r in ["1e-3", "0.5", *NEAR, "3"]] + [("power2", r) for r in ["1e-3", "0.5", *NEAR, "3"]]
          + [("sin2", r) for r in ["1e-3", "0.5", *NEAR, "3", "50"]] + [("linear_Uy_0.999", r) for r in ["0.5", *NEAR]])


@pytest.mark.parametrize("kind, ratio", DIRECT)
def test_smooth_moduli_against_mpmath_quadrature_of_the_cycle(kind, ratio):
    """A different route: bisection for eq. (C) and mpmath's tanh-sinh quadrature of eq. ``G''integral``
    at 90 digits (where U_Y - U_m keeps its digits in U itself: not deep in saturation)."""
    yf = FAMILIES[kind]
    g = _gamma(ratio)
    r = moduli(Material("1", "0", yf), g, dps=D)
    s, l = _smooth_direct(kind.split("_")[0], g, UY, getattr(yf, "U_y", 0) or 0)
    assert _rel(r.storage, s) <= TOL, _rel(r.storage, s)
    assert (r.loss == 0 and l == 0) or _rel(r.loss, l) <= TOL, _rel(r.loss, l)


# ----------------------------------------------------------------------------- ill-conditioned corners
def test_heaviside_loss_modulus_just_above_yield_from_decimal_strings():
    """G'' at gamma = U_Y (1 + 1e-12), both decimal strings: 30 digits (the rounded inputs left 20)."""
    g = "0.05000000000005"
    r = moduli(Material("1", "0", Heaviside(UY)), g, dps=D)
    x = Fraction(UY) / Fraction(g)
    exact_loss = 4 * (mpmath.mpf(x.numerator) / x.denominator) * (1 - mpmath.mpf(x.numerator) / x.denominator) / mpmath.pi
    assert _rel(r.loss, exact_loss) <= mpmath.mpf("1e-30")


def test_creep_at_one_plus_1e_minus_12_of_the_yield_stress_is_exact():
    """sigma = mu U_Y (1 + 1e-12) with U_Y = 0.05: eta_eff = eta sigma/(sigma - mu U_Y) = 1000000000001 exactly,
    yield time lambda log1p(mu U_Y/(sigma - mu U_Y)) to the last digit."""
    r = creep(Material("1", "1", Heaviside(UY)), "0.05000000000005", [0], dps=D)
    assert r.effective_viscosity == 1000000000001
    t = mpmath.log1p(mpmath.mpf(10) ** 12)
    assert _rel(r.yield_time, t) <= mpmath.mpf("1e-30")
    assert r.long_time_rate == mp(D).mpf("5e-14")


def test_creep_cli_prints_the_exact_effective_viscosity():
    import json
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "vep_exact", "creep", "--yield", "heaviside", "--U_Y", "0.05",
                          "--eta", "1", "--stress", "0.05000000000005", "--time", "0", "--dps", "30", "--json"],
                         capture_output=True, text=True, check=True).stdout
    rec = json.loads(out)[0]
    assert mpmath.mpf(rec["effective_viscosity"]) == 1000000000001
    assert _rel(rec["yield_time"], mpmath.log1p(mpmath.mpf(10) ** 12)) <= mpmath.mpf("1e-30")


def test_exact_difference_cancels_without_rounding():
    ctx = mp(20)
    d = exact_difference(ctx, "0.1000000000000000000000000001", "3", "0.0333333333333333333333333333")
    assert d == ctx.mpf("2e-28")      # 0.1000..0001 - 0.0999..9999: no digit of the inputs survives at 20 digits
    assert exact(mp(30).mpf("0.1")) == Fraction(mp(30).mpf("0.1").man, 2 ** -mp(30).mpf("0.1").exp)
    assert conditioning_digits(["1.000000000001"], ["1", None]) == 12
    assert conditioning_digits(["3"], ["1", "0.999"]) == 3          # U_Y - U_y: 3 digits


# ----------------------------------------------------------------------------- every dps returns mp
def test_sin2_from_paper_with_a_string_keeps_every_digit():
    """h = sin^2(U/a), a = "0.7": loading from rest a atan(eps/a) (the paper's closed form) to 40 digits."""
    yf = Sin2.from_paper("0.7")
    ctx = mp(40)
    a = mpmath.mpf("0.7")
    assert _rel(yf.U_Y_in(ctx), mpmath.pi * a / 2) <= mpmath.mpf("1e-40")
    u = yf.loading(0, ctx.array(["0.3", "2"]), ctx)
    for ui, e in zip(u, ("0.3", "2")):
        assert _rel(ui, a * mpmath.atan(mpmath.mpf(e) / a)) <= mpmath.mpf("1e-39")
    assert float(yf.U_Y) == pytest.approx(np.pi * 0.35, rel=1e-15)


def test_asymptotes_are_mp_numbers_right_to_their_digits():
    mpf = type(mp(D).mpf(1))
    a = moduli_asymptotes(PowerLaw("1", 2), dps=D)
    assert all(isinstance(v, mpf) for v in (a["large"]["A"], a["large"]["B"], a["small"]["storage"]))
    # C = (sqrt 2/pi) [4/3 + 2 int_0^1 sqrt(1 + artanh x) dx] for h = U^2 (F(x) = artanh x), by mpmath
    C = mpmath.sqrt(2) / mpmath.pi * (mpmath.mpf(4) / 3 + 2 * mpmath.quad(lambda x: mpmath.sqrt(1 + mpmath.atanh(x)), [0, 1]))
    assert _rel(a["large"]["A"], C) <= TOL
    c = asymptotic_coefficient("power", n=2, dps=D)
    assert isinstance(c, mpf) and _rel(c, C) <= TOL
    h = asymptotic_coefficient("heaviside", dps=50)
    assert _rel(h, 16 / (3 * mpmath.pi)) <= mpmath.mpf("5e-50")
    assert isinstance(asymptotic_coefficient("heaviside"), float)


def test_srfs_forms_gamma_in_mp():
    m = Material("1", "0", Heaviside(UY))
    r = srfs(m, "0.3", ["7"], dps=D)
    mpf = type(mp(D).mpf(1))
    assert all(isinstance(r[k][0], mpf) for k in ("omega", "gamma", "storage", "loss", "rescaled_omega"))
    g = mpmath.mpf(3) / 70
    assert _rel(r["gamma"][0], g) <= mpmath.mpf("1e-30")
    s, _ = _heaviside_exact(Fraction(3, 70), UY)
    assert _rel(r["storage"][0], s) <= TOL
    assert _rel(r["rescaled_omega"][0], mpmath.mpf("0.05") / g) <= mpmath.mpf("1e-30")
