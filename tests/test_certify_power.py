"""Certified enclosures of the power law with any exponent n (vep_exact.certify_power): the moduli against the
library's mp route at twice the digits, the strain and loss series against mpmath quadrature of their
defining integrals, U(eps) and U_m against their defining equations, and hypothesis over random n, gamma."""

from __future__ import annotations

from decimal import Decimal
from fractions import Fraction

import flint  # noqa: F401  (the certify extra is part of the test extra: a missing package fails here)
import mpmath
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vep_exact import Material, PowerLaw
from vep_exact.certify_power import PowerLawArb
from vep_exact.certify_scenes import certified_creep, certified_cycle_amplitude, certified_loading
from vep_exact.cycle_moduli import moduli
from vep_exact.errors import InvalidParameter

D = 30
UY = "0.05"
EXPONENTS = ["0.5", "1.5", "3", "7.3"]


def _inside(enc, ref, d=D, slack=None):
    """ref inside [lower, upper] (up to the error of ref, far below the width); width <= 10^-(d-1) relative."""
    with mpmath.workdps(2 * d + 20):
        lo, hi = mpmath.mpf(enc[0]), mpmath.mpf(enc[1])
        tol = (slack if slack is not None else mpmath.mpf(10) ** -(2 * d - 8)) * abs(ref)
        assert lo - tol <= ref <= hi + tol, (enc, ref)
        assert lo <= hi and hi - lo <= mpmath.mpf(10) ** -(d - 1) * max(abs(lo), abs(hi)), enc


@pytest.mark.parametrize("ratio", ["1e-6", "0.5", "1.000000000001", "50", "1e8"])
@pytest.mark.parametrize("n", EXPONENTS)
def test_moduli_contain_the_mp_route_at_twice_the_digits(n, ratio):
    """G', G'', U_m at 30 digits inside enclosures of width <= 1e-29 relative; the reference is the library's
    mp route (Chebyshev strain, Gauss-Legendre quadrature in s, safeguarded Newton; no Arb) at 60 digits."""
    g = str(Decimal(ratio) * Decimal(UY))
    m = Material("1.7e3", "30", PowerLaw(UY, n))
    c = moduli(m, g, omega="2", dps=D, certify=True)
    r = moduli(m, g, omega="2", dps=2 * D)
    for enc, ref in ((c.storage_enclosure, r.storage), (c.loss_enclosure, r.loss), (c.U_m_enclosure, r.U_m)):
        _inside(enc, ref, slack=mpmath.mpf(10) ** -(2 * D - 12))


@pytest.mark.parametrize("ratio", ["1e-6", "3", "1e8"])
def test_small_exponent_moduli_contain_the_mp_route(ratio):
    """n = 0.1 (h = x^n near 1 over many decades, b = 1/n = 10: the series with the cancellation limit and the
    centred form on wide balls): G', G'', U_m at 30 digits against the mp route at 60 digits."""
    g = str(Decimal(ratio) * Decimal(UY))
    m = Material("1.7e3", "30", PowerLaw(UY, "0.1"))
    c = moduli(m, g, omega="2", dps=D, certify=True)
    r = moduli(m, g, omega="2", dps=2 * D)
    for enc, ref in ((c.storage_enclosure, r.storage), (c.loss_enclosure, r.loss), (c.U_m_enclosure, r.U_m)):
        _inside(enc, ref, slack=mpmath.mpf(10) ** -(2 * D - 12))


@pytest.mark.parametrize("n", ["1.5", "7.3"])
def test_moduli_at_100_digits(n):
    m = Material("1", "0", PowerLaw(UY, n))
    c = moduli(m, "0.15", dps=100, certify=True)
    r = moduli(m, "0.15", dps=200)
    for enc, ref in ((c.storage_enclosure, r.storage), (c.loss_enclosure, r.loss), (c.U_m_enclosure, r.U_m)):
        _inside(enc, ref, d=100, slack=mpmath.mpf(10) ** -180)


def _quad_strain(n, x):
    """eps/U_Y = int_0^x dv/(1 - v^n) = x int_0^1 du/(1 - (x u)^n) by mpmath.quad (tanh-sinh copes with the
    log end point at x -> 1; the scaled variable keeps quad's absolute tolerance relative)."""
    return x * mpmath.quad(lambda u: 1 / (1 - (x * u) ** n), [0, mpmath.mpf(1) / 2, 1])


def _quad_loss(n, x):
    """int_0^x v h/(1 - h) dv, h = v^n, as x^(n + 2) int_0^1 u^(n + 1)/(1 - (x u)^n) du."""
    return x ** (n + 2) * mpmath.quad(lambda u: u ** (n + 1) / (1 - (x * u) ** n), [0, mpmath.mpf(1) / 2, 1])


def _mp(ball):
    """The endpoints of an arb as mpf (call at the working precision: lower/upper round to it)."""
    with mpmath.workdps(100):
        return mpmath.mpf(ball.lower().str(80, radius=False)), mpmath.mpf(ball.upper().str(80, radius=False))


@pytest.mark.parametrize("n", EXPONENTS + ["0.01", "40"])
@pytest.mark.parametrize("s", ["-1e-9", "-0.3", "-3", "-6", "-12", "-50"])
def test_strain_and_loss_series_against_quadrature(n, s):
    """Both branches of 2F1(1, b; 1 + b; z) (Arb's function for |1 - z| > 1/64, the logarithmic series with
    its tail bound below) against the defining integrals at U = U_Y (1 - e^s), real and on a complex ball
    straddling the real axis (the integrands' evaluation)."""
    with flint.ctx.workprec(150):
        p = PowerLawArb(flint, Fraction(1), Fraction(n))
        sb = flint.arb(s)
        _, eps, _ = p.state_s(sb)
        _, ec, _ = p.state_s(flint.acb(sb, flint.arb(0, 1e-40)), True)
        loss = p.loss(-sb.expm1(), p.logx_s(sb))
        ends = [_mp(b) for b in (eps, ec.real, loss, ec.imag)]        # read at the working precision
    with mpmath.workdps(100):
        nm, x = mpmath.mpf(n), -mpmath.expm1(mpmath.mpf(s))
        for (lo, hi), ref in zip(ends, (_quad_strain(nm, x), _quad_strain(nm, x), _quad_loss(nm, x))):
            assert lo - mpmath.mpf(10) ** -60 * abs(ref) <= ref <= hi + mpmath.mpf(10) ** -60 * abs(ref), (lo, hi, ref)
            # at 150 bits: 45 digits less the conditioning (Arb's 2F1(1, 100; 101; z) for n = 0.01 loses ~20)
            assert hi - lo <= mpmath.mpf(10) ** (-35 if n in EXPONENTS else -24) * abs(ref), (lo, hi)
        assert abs(ends[3][1]) < mpmath.mpf(10) ** -20


def _loading_strain(n, U, Y):
    """eps(U) = int_0^U dV/(1 - (V/U_Y)^n) by quadrature."""
    return Y * _quad_strain(n, U / Y)


@pytest.mark.parametrize("n", EXPONENTS)
def test_loading_and_amplitude_solve_their_equations(n):
    """U(eps) from rest brackets eps(U) = eps, U_m brackets U_m + eps(U_m) = 2 gamma (eq. (C)), eps by
    quadrature at 60 digits; the odd symmetry of the loading."""
    m = Material("2", "1", PowerLaw(UY, n))
    strains = ["1e-7", "0.03", "0.05", "0.4"]
    r = certified_loading(m, strains, dps=D)
    a = certified_cycle_amplitude(m, strains, dps=D)
    with mpmath.workdps(2 * D):
        nm, Y = mpmath.mpf(n), mpmath.mpf(UY)
        tol = mpmath.mpf(10) ** -(2 * D - 8)
        for e, enc, am in zip(strains, r.enclosures, a.enclosures):
            eb = mpmath.mpf(e)
            lo, hi = mpmath.mpf(enc[0]), mpmath.mpf(enc[1])      # an upper end >= U_Y holds every larger root
            assert _loading_strain(nm, lo, Y) <= eb * (1 + tol)
            assert hi >= Y or eb * (1 - tol) <= _loading_strain(nm, hi, Y)
            lo, hi = mpmath.mpf(am[0]), mpmath.mpf(am[1])
            assert lo + _loading_strain(nm, lo, Y) <= 2 * eb * (1 + tol)
            assert hi >= Y or 2 * eb * (1 - tol) <= hi + _loading_strain(nm, hi, Y)
            for enc_ in (enc, am):
                assert mpmath.mpf(enc_[1]) - mpmath.mpf(enc_[0]) <= mpmath.mpf(10) ** -(D - 1) * mpmath.mpf(enc_[1])
    neg = certified_loading(m, "-0.03", dps=D).enclosures[0]
    assert neg == tuple("-" + v for v in reversed(r.enclosures[1]))


def test_power_law_creep_is_refused_in_one_line():
    with pytest.raises(InvalidParameter, match="power-law .* creep has no closed form") as e:
        certified_creep(Material("1", "1", PowerLaw(UY, 3)), "2", ["1"], dps=D)
    assert "\n" not in str(e.value)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(10, 900), st.integers(100, 999), st.integers(-6, 7))
def test_random_exponent_and_amplitude(k, mant, e):
    """n = k/100 in [0.1, 9] (1 and 2 excepted: their closed forms), gamma = U_Y (mant/100) 10^e in
    [1e-6, 1e8] U_Y: G', G'' and U_m against the mp route at 60 digits."""
    if k in (100, 200):
        k += 1
    n = str(Decimal(k) / 100)
    g = str(Decimal(UY) * Decimal(mant) / 100 * Decimal(10) ** e)
    m = Material("1", "0.1", PowerLaw(UY, n))
    c = moduli(m, g, dps=D, certify=True)
    r = moduli(m, g, dps=2 * D)
    for enc, ref in ((c.storage_enclosure, r.storage), (c.loss_enclosure, r.loss), (c.U_m_enclosure, r.U_m)):
        _inside(enc, ref, slack=mpmath.mpf(10) ** -(2 * D - 12))


@pytest.mark.parametrize("n", ["0.01", "0.1", "0.5", "2.5", "3", "8"])
def test_series_branches_overlap_arbs_hypergeometric_function(n):
    """The z-series and the logarithmic w-series of 2F1(1, b; 1 + b; z) (b = 1/n and 1 + 2/n) overlap Arb's own
    acb.hypgeom_2f1 (the route used before them everywhere) on a grid of z in both ranges, real and on narrow
    complex balls, and are at least as narrow as a few units of the precision."""
    with flint.ctx.workprec(120):
        p = PowerLawArb(flint, Fraction(1), Fraction(n))
        grid = ["0.07", "0.2", "0.45", "0.6", "0.75", "0.87", "0.93", "0.99", "0.999999"]
        for tag, b in (("b1", p.b1), ("b2", p.b2)):
            for zs in grid:
                for im in (None, "1e-3", "-0.02"):
                    z = flint.acb(flint.arb(zs), flint.arb(im)) if im else flint.arb(zs)
                    w = 1 - z
                    nl = z.log()
                    f = p.F(b, z, w, (-b * nl).exp(), nl, tag=tag)
                    one = z.__class__(1)
                    ref = z.hypgeom_2f1(one, b, one + b, abc=True)
                    assert f.overlaps(ref), (n, tag, zs, im, f, ref)
                    if im is None:
                        assert f.rad() <= 2.0 ** -90 * abs(ref.mid()), (n, tag, zs, f)


@pytest.mark.parametrize("n", ["0.1", "0.5", "3", "8", "40"])
def test_omega_series_overlaps_the_quotient(n):
    """omega = (1 - (1 - u)^n)/u by its binomial series (|u| <= 1/4) overlaps the quotient -expm1(n log1p(-u))/u
    (its form before, valid wherever the quotient is narrow), on real and complex u, and is narrow on a wide
    complex ball where the quotient is indeterminate."""
    with flint.ctx.workprec(120):
        p = PowerLawArb(flint, Fraction(1), Fraction(n))
        for us in ["1e-30", "1e-6", "0.01", "0.1", "0.24"]:
            for im in (None, "0.003"):
                u = flint.acb(flint.arb(us), flint.arb(im)) if im else flint.arb(us)
                lx = (-u).log1p()
                ref = -(p.n * lx).expm1() / u
                om = p.omega(u, lx)
                assert om.overlaps(ref) and om.rad() <= 2.0 ** -100 * abs(ref.mid()), (n, us, im, om, ref)
        s = flint.acb(flint.arb(-10, 2), flint.arb(0, 2))              # e^s over a disc of radius ~ e^-8
        assert p.omega(s.exp(), p.logx_s(s, True)).is_finite()


@pytest.mark.parametrize("n,ratio", [("0.5", "3"), ("3", "0.9"), ("3", "1e4"), ("8", "2"), ("0.1", "40")])
def test_lower_leg_overlaps_the_plain_integral_in_y(n, ratio):
    """int_0^{U_m/2} sqrt(D (2 gamma - D)) dU as the elementary part + the difference + its bound (lower_leg)
    overlaps the plain integral in y down to the tolerance with the bound [0, gamma e^-y_T] below (the route
    before it), both at 150 bits."""
    from vep_exact.certify_power import amplitude_root, lower_leg

    with flint.ctx.workprec(150):
        Y = Fraction(1, 20)
        p = PowerLawArb(flint, Y, Fraction(n))
        gb = flint.arb(flint.fmpq(*(Fraction(ratio) * Y).as_integer_ratio()))
        sm = amplitude_root(flint, p, gb)
        xm, lxm = -sm.expm1(), p.logx_s(sm)
        Um, Lpm = p.Y * xm, p.strain(xm, lxm)
        tol = flint.arb(2) ** -140
        new = lower_leg(flint, p, xm, lxm, Lpm, Um, tol, tol * Um)
        Lpc, Umc = flint.acb(Lpm), flint.acb(Um)
        y1, yT = -(lxm - flint.arb(2).log()), 110

        def plain(y, analytic):
            x = (-y).exp()
            eps = p.strain(x, -y, analytic)
            return ((Lpc - eps) * (Umc + eps)).sqrt(analytic=analytic) * x

        old = flint.acb.integral(plain, flint.acb(y1), yT, rel_tol=tol, abs_tol=tol * Um).real
        old = old + flint.arb(0).union(gb * flint.arb(-yT).exp())
        assert new.overlaps(old), (new, old)
        assert new.rad() <= 2.0 ** -120 * new.mid() and old.rad() <= 2.0 ** -120 * old.mid(), (new, old)


@pytest.mark.parametrize("n", ["0.1", "0.5", "3", "8"])
def test_centred_form_on_wide_balls_holds_the_point_values(n):
    """eps on a wide complex ball (the centred form of state_s and strain_y) holds eps at points of the ball
    evaluated directly (narrow balls, the route before it), and is as wide as the values spread over the ball
    (a few times), not the inflated enclosure of the direct evaluation."""
    import itertools

    with flint.ctx.workprec(120):
        p = PowerLawArb(flint, Fraction(1), Fraction(n))
        for (re, r), f in itertools.product([("-0.4", "0.05"), ("-3", "0.2"), ("-20", "1")], ("s", "y")):
            c, rad = flint.arb(re) if f == "s" else -flint.arb(re), flint.arb(r)
            if f == "y":                          # |Im n y| < 1: z^-b the principal power (F's domain)
                rad = min(rad, flint.arb(1) / (4 * p.n))
            ball = flint.acb(flint.arb(c, rad), flint.arb(0, rad))
            whole = p.state_s(ball, True)[1] if f == "s" else p.strain_y(ball, True)
            assert whole.is_finite(), (n, re, f, whole)
            vals = []
            for dx, dy in itertools.product(["-0.9", "0", "0.7"], ["-0.8", "0", "0.6"]):
                pt = flint.acb(c + rad * flint.arb(dx), rad * flint.arb(dy))
                val = p._state_s(pt, True)[1] if f == "s" else p.strain((-pt).exp(), -pt, True)
                assert val.is_finite() and whole.overlaps(val), (n, re, f, dx, dy, whole, val)
                vals.append(val)
            spread = max(abs(v - vals[4]).upper() for v in vals)          # vals[4]: the centre
            assert whole.rad() <= 4 * spread, (n, re, f, whole, spread)
