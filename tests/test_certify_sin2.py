"""The certified Sin2 integrand written without the dependency of its factors e^x, against the direct form it
replaced, and the certified power law n = 2 of vep_exact.certify against the general route of certify_power."""

from __future__ import annotations

import itertools
from fractions import Fraction

import flint
import pytest

from vep_exact import certify, certify_power

Y = Fraction(1, 20)
GRID = ["1e-3", "0.5", "1.000000000001", "3", "50", "1e4", "1e8"]


def _direct_plastic(g, prec):
    """int_0^sqrt(-s_m) 2 t^2 sqrt(Dx (U_m + Lp)) e^s dt with D = sin(c expm1 x)/(k sin(c) sin(k w)),
    Lp = cot(k w)/k (w = U_Y e^s, x = t^2): the direct form, D' on a ball holding x = 0."""
    acb, arb = flint.acb, flint.arb
    with flint.ctx.workprec(prec):
        fam = certify._Smooth(flint, "sin2", Y)
        sm = certify._smooth_root(flint, fam, g)
        Yb, k = fam.Y, fam.k
        Umc, smc = acb(Yb * (-sm.expm1())), acb(sm)
        c = k * Yb * smc.exp()

        def f(t, analytic):
            x = t * t
            es = (smc + x).exp()
            kw = k * Yb * es
            num = c * x.exp() * (c * x.expm1()).cos() if x.contains(0) else (c * x.expm1()).sin() / x
            Dx = num / (k * c.sin() * kw.sin())
            return 2 * x * (Dx * (Umc + kw.cot() / k)).sqrt(analytic=analytic) * es

        tol = arb(2) ** -prec
        return sm, acb.integral(f, 0, (-sm).sqrt(), rel_tol=tol, abs_tol=tol * Yb).real


@pytest.mark.parametrize("ratio", GRID)
def test_sin2_storage_overlaps_the_direct_integrand(ratio):
    """G' of the new integrand (t <= 1, then in x with e^{x/2} outside the root) overlaps G' formed from the
    direct integral, both of relative width below 2^-100."""
    g = Fraction(ratio) * Y
    prec = 140
    sm, I = _direct_plastic(g, prec)
    with flint.ctx.workprec(prec):
        Um, g1, g2 = certify._smooth(flint, g, Y, "sin2")
        fam = certify._Smooth(flint, "sin2", Y)
        gb = certify._ball(flint, g)
        p, q = fam.Lp(sm) / gb, Um / gb
        seg = certify_power.elastic_segment(flint, gb, p, q, flint.arb(2) ** -prec)
        old = 2 * (seg + fam.Y * I) / (flint.arb.pi() * gb * gb)
        assert g1.overlaps(old), (ratio, g1, old)
        for v in (g1, old):
            assert v.rad() <= 2.0 ** -100 * abs(v.mid()), (ratio, v)


@pytest.mark.parametrize("ratio", ["3", "1e8"])
def test_sin2_factors_on_wide_balls_hold_the_point_values(ratio):
    """A B of _sin2_factors equals Dx (U_m + Lp) e^{2s} at points (direct evaluation on narrow balls), the
    scaled A is x e^{-x} A, and on a wide complex ball both hold the values at points of the ball."""
    acb, arb = flint.acb, flint.arb
    with flint.ctx.workprec(120):
        fam = certify._Smooth(flint, "sin2", Y)
        sm = certify._smooth_root(flint, fam, Fraction(ratio) * Y)
        Yb, k = fam.Y, fam.k
        Umc, smc = acb(Yb * (-sm.expm1())), acb(sm)
        c = k * Yb * smc.exp()
        sc = c.sinc()

        def factors(x, scaled=False):
            return certify._sin2_factors(flint, x, (smc + x).exp(), c, sc, k, Yb, Umc, scaled)

        def direct(x):
            es = (smc + x).exp()
            kw = k * Yb * es
            Dx = (c * x.expm1()).sin() / (x * k * c.sin() * kw.sin())
            return Dx * (Umc + kw.cot() / k) * es * es

        top = float(-sm.mid())
        balls = [(0.3 * top, 0.05 * top), (0.6 * top, 0.2 * top), (1.5, 0.4), (0.6 * top, 0.5), (0.9 * top, 0.3)]
        for centre, r in [(m, r) for m, r in balls if m + r < top]:     # inside the path's neighbourhood
            ball = acb(arb(centre, r), arb(0, r))
            A, B = factors(ball)
            As, Bs = factors(ball, True)
            assert (A * B).is_finite() and (As * Bs).is_finite()
            for dx, dy in itertools.product(["-0.9", "0", "0.7"], ["-0.8", "0", "0.6"]):
                pt = acb(arb(centre) + arb(r) * arb(dx), arb(r) * arb(dy))
                a, b = factors(pt)
                a_s, _ = factors(pt, True)
                ref = direct(pt)
                assert (a * b).overlaps(ref), (ratio, centre, dx, dy, a * b, ref)
                assert a_s.overlaps(a * pt * (-pt).exp())
                assert (A * B).overlaps(ref) and (As * Bs).overlaps(ref * pt * (-pt).exp())


def test_expm1_over_x_on_balls_holding_zero():
    acb, arb = flint.acb, flint.arb
    with flint.ctx.workprec(100):
        for r in ["1e-30", "0.01", "0.5", "3"]:
            ball = acb(arb(0, arb(r)), arb(0, arb(r)))
            whole = certify._expm1_over(flint, ball)
            for dx, dy in itertools.product(["-0.7", "0.3", "0.9"], ["-0.7", "0.5"]):
                pt = acb(arb(r) * arb(dx), arb(r) * arb(dy))
                assert whole.overlaps(pt.expm1() / pt), (r, dx, dy)
        assert certify._expm1_over(flint, acb(0)).overlaps(acb(1))


@pytest.mark.parametrize("dps", [30, 60])
def test_power2_routes_overlap(dps):
    """The n = 2 closed forms (artanh strain) and the general rational-n route (2F1 series) of the same
    model: U_m, G', G'' overlap on the grid, each of relative width below 10^-(dps - 2) at the first working
    precision (the n = 2 form loses about log10(gamma/U_Y) digits at gamma >> U_Y, which the caller's second
    attempt restores)."""
    prec = int(dps * 3.33) + 32
    for ratio in GRID:
        g = Fraction(ratio) * Y
        with flint.ctx.workprec(prec):
            a = certify._smooth(flint, g, Y, "power2")
            b = certify_power.moduli(flint, g, Y, Fraction(2))
            for x, y in zip(a, b):
                assert x.overlaps(y), (ratio, x, y)
                for v in (x, y):
                    assert certify._rel_width(v) <= 10.0 ** -(dps - 2), (ratio, v)
