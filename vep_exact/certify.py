"""Certified enclosures of the moduli G', G'' and of U_m with Arb ball arithmetic (python-flint, optional).

``moduli(..., dps=d, certify=True)`` returns for every number an interval that provably contains the exact
value of the model, of relative width at most 10^-(d-1): every operation is done on Arb balls, whose
radius bounds every rounding and truncation error, at a working precision raised until the widths reach
the target (cancellation costs precision, never correctness).  The inputs enter as exact rationals
(:func:`vep_exact.precision.exact`: a decimal string exactly).  Certified here:

* Heaviside (eq. ``hHeaviside``), closed forms (eq. ``G''integral``): U_m = min(gamma, U_Y),
  G'/mu = (x - sin x)/(2 pi), x = 4 acos(sqrt(q)), q = (gamma - U_Y)/gamma (= 4 asin(sqrt(U_Y/gamma)),
  written without its cancellation at gamma -> U_Y), G''/mu = (4/pi)(U_Y/gamma) q + eta omega/mu;
* Linear between U_y and U_Y (eq. ``h_interpolate``; the power law n = 1 is U_y = 0), in s = log((U_Y - U)/(U_Y - U_y)), a = U_Y - U_y:
  Lp = -a s, so eq. (C) reads f(s) = U_Y + U_y - 2 gamma - a (e^s + s) = 0, whose root s_m is enclosed by
  interval Newton (N(X) = m - f(m)/f'(X) inside X proves a unique root in X); U_m = U_Y - a e^{s_m};
  G'/mu = (2/(pi gamma^2)) [segment + a int_0^{sqrt(-s_m)} 2 t^2 sqrt(a (2 gamma - a t^2)) e^{s_m + t^2} dt]
  (s = s_m + t^2 removes the square root at U_m; the integral by Arb's rigorous ``acb.integral``), the
  elastic segment g^2/2 [pi - 2 asin(sqrt(p/2)) ... ] in closed form with p = -a s_m/gamma, and
  G''_ep/mu = (2 a/(pi gamma^2)) [U_Y (-s_m) - (U_Y + a) E + a E (2 - E)/2], E = -expm1(s_m).

* the power law n = 2 and Sin2 (U_y = 0), in the same s = log((U_Y - U)/U_Y): Lp = (U_Y/2)(log(2 - e^s) - s),
  resp. cot(k U_Y e^s)/k (k = pi/(2 U_Y)); s_m by bisection on Arb balls, then interval Newton; the plastic
  G' by ``acb.integral`` of 2 t^2 sqrt((D/t^2)(U_m + Lp(s))) e^s, s = s_m + t^2, D = Lp(s_m) - Lp(s)
  written without its cancellation (and D/t^2 enclosed by D' on a ball holding t = 0, so that the square
  root has no branch point there; Sin2: D and Lp as products of sinc factors, :func:`_sin2_factors`, and beyond
  t = 1 in x = s - s_m with e^{x/2} outside the root, so that no factor e^x loses its dependency on the
  quadrature's wide complex balls); the elastic segment from q = U_m/gamma (eq. (C): 2 gamma - Lp_m = U_m);
  G''_ep in closed form (U_Y^2 [-x^2/2 - log(1 - x^2)/2], resp. U tan(kU)/k + log cos(kU)/k^2 - U^2/2
  at U_m), by its integral int_0^{U_m} U h/(1 - h) dU below U_m = U_Y/2 where the closed form cancels.

The working precision starts at 3.33 d + 32 bits and is raised by the bits the measured widths miss the
target by (a cancellation costs a fixed number of digits, which the first attempt measures).

The power law with any other exact rational n: ``vep_exact.certify_power`` (its strain
U 2F1(1, 1/n; 1 + 1/n; (U/U_Y)^n) by Arb's rigorous hypergeometric function and the logarithmic
z -> 1 - z series with a tail bound, G' in two variables that keep the integrands holomorphic).

A user formula (:class:`~vep_exact.families.CustomYield`): :mod:`vep_exact.certify_custom` (its sympy
expression walked onto Arb functions, the strain an integral, G' a double integral with rigorous inner
values, each branch of Min/Max/Piecewise/Abs/Heaviside proven on [0, U_m]; U_y = 0 and clipped h only).

Anything else (a formula with no Arb counterpart, a parameter without an exact value) is refused in one line (:class:`~vep_exact.errors.InvalidParameter`), never answered with an unproven interval.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from . import certify_custom, certify_power
from .errors import InvalidParameter, NoConvergence
from .precision import exact

__all__ = ["certified_moduli", "CertifiedModuliResult", "enclosure_strings"]


def _flint():
    try:
        import flint
    except ImportError:
        raise InvalidParameter("certify=True needs python-flint (pip install 'vep_exact[certify]')") from None
    return flint


@dataclass(frozen=True)
class CertifiedModuliResult:
    """The fields of a :class:`~vep_exact.cycle_moduli.ModuliResult` (its values the midpoints of certified
    enclosures, its errors their radii) and ``storage_enclosure``, ``loss_enclosure``, ``U_m_enclosure``:
    (lower, upper) pairs of decimal strings (rounded outwards) per amplitude, each proven to contain the
    exact value of the model.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> r = certified_moduli(Material(1, 0, Heaviside(1)), 2, dps=20)
    >>> r.method, sorted(k for k in r.records()[0] if k.endswith("_enclosure"))
    ('certified', ['U_m_enclosure', 'loss_modulus_enclosure', 'storage_modulus_enclosure'])
    """

    gamma: object
    omega: object
    storage: object
    loss: object
    error_estimate: np.ndarray
    U_m: object
    ctx: object
    storage_error: np.ndarray = None
    loss_error: np.ndarray = None
    method: str = "certified"
    storage_enclosure: object = None
    loss_enclosure: object = None
    U_m_enclosure: object = None

    def records(self):
        from .moduli_records import moduli_records

        out = moduli_records(self.gamma, self.storage, self.loss, self.error_estimate, self.U_m)
        encl = (np.atleast_1d(np.asarray(self.storage_enclosure, dtype=object).reshape(-1, 2)),
                np.atleast_1d(np.asarray(self.loss_enclosure, dtype=object).reshape(-1, 2)),
                np.atleast_1d(np.asarray(self.U_m_enclosure, dtype=object).reshape(-1, 2)))
        for rec, s, l, u in zip(out, *encl):
            rec["storage_modulus_enclosure"] = [str(s[0]), str(s[1])]
            rec["loss_modulus_enclosure"] = [str(l[0]), str(l[1])]
            rec["U_m_enclosure"] = [str(u[0]), str(u[1])]
        return out


# ----------------------------------------------------------------------------- exact inputs and outputs
def _material(material):
    from .material import Material

    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    return material


def _rational(name, value):
    q = exact(value)
    if q is None:
        raise InvalidParameter(f"certify: {name}={value!r} has no exact rational value (give a decimal string, "
                               "an int, a float or a Fraction)")
    return q


def _ball(flint, q):
    return flint.arb(flint.fmpq(q.numerator, q.denominator))


def _endpoint(flint, x):
    """The exact dyadic endpoint ``x`` (an arb of radius 0) as a Fraction."""
    man, e = x.man_exp()
    man, e = int(man), int(e)
    return Fraction(man * 2 ** e) if e >= 0 else Fraction(man, 2 ** -e)


def _decimal(q: Fraction, digits: int, up: bool) -> str:
    """q rounded to ``digits`` significant decimal digits towards +inf (up) or -inf, as a string."""
    if q == 0:
        return "0"
    a = abs(q)
    e = len(str(a.numerator)) - len(str(a.denominator))
    if Fraction(10) ** e > a:
        e -= 1
    if Fraction(10) ** (e + 1) <= a:
        e += 1
    scale = Fraction(10) ** (digits - 1 - e)
    v = q * scale
    n = -((-v.numerator) // v.denominator) if up else v.numerator // v.denominator
    sign, t = ("-", str(-n)) if n < 0 else ("", str(n))
    if len(t) > digits:                          # rounded up to the next power of ten
        t, e = t[:digits], e + 1
    return f"{sign}{t[0]}.{t[1:]}e{e:+d}" if digits > 1 else f"{sign}{t}e{e:+d}"


def enclosure_strings(flint, x, digits):
    """(lower, upper) of the ball ``x`` as decimal strings of ``digits`` digits, rounded outwards.

    Examples
    --------
    >>> import flint
    >>> enclosure_strings(flint, flint.arb(1) / 3, 10)      # 1/3 lies strictly between them
    ('3.333333333e-1', '3.333333334e-1')
    """
    return (_decimal(_endpoint(flint, x.lower()), digits, False), _decimal(_endpoint(flint, x.upper()), digits, True))


def _rel_width(x):
    """rad/|mid| of the ball x (0 for an exact ball, inf for a non-finite one or one centred on 0), formed
    in Arb so that a tiny radius or midpoint does not underflow to a float 0."""
    if not x.is_finite():
        return float("inf")
    if x.rad() == 0:
        return 0.0
    if x.mid() == 0:
        return float("inf")
    return float((x.rad() / abs(x.mid())).mid())


def _next_prec(prec, widths, target):
    """The working precision of the next attempt: the bits the widths miss the target by (the digits the
    cancellation cost, measured) plus 16, at most twice ``prec``; twice where a width is not finite."""
    import math

    worst = max(widths)
    if not math.isfinite(worst) or worst <= 0:
        return 2 * prec
    return min(2 * prec, prec + max(16, math.ceil(math.log2(worst / target)) + 16))


# ----------------------------------------------------------------------------- the families
def _heaviside(flint, g, Y):
    """(U_m, G'/mu, G''_ep/mu) balls of the abrupt h at the exact rationals g, Y."""
    arb = flint.arb
    if g <= Y:
        return _ball(flint, g), arb(1), arb(0)
    q = _ball(flint, (g - Y) / g)
    r = _ball(flint, Y / g)
    x = 4 * q.sqrt().acos()
    return _ball(flint, Y), (x - x.sin()) / (2 * arb.pi()), 4 * r * q / arb.pi()


def _linear_root(flint, c, a):
    """Ball of the root s_m < 0 of f(s) = c - a (e^s + s) (c = U_Y + U_y - 2 gamma < -a), proven by
    interval Newton."""
    arb = flint.arb
    cb, ab = _ball(flint, c), _ball(flint, a)
    f = lambda s: cb - ab * (s.exp() + s)            # noqa: E731
    df = lambda s: -ab * (s.exp() + 1)               # noqa: E731
    # a start from Newton on midpoints: s + e^s = c/a, s ~ c/a for large |c/a|
    m = arb(float(c / a))
    for _ in range(200):
        mm = arb(m.mid())
        step = f(mm) / df(mm)
        m = arb((mm - step).mid())
        if abs(float(step.mid())) <= 2.0 ** (-flint.ctx.prec + 4) * max(1.0, abs(float(m.mid()))):
            break
    r = arb(2) ** (-flint.ctx.prec + 8) * max(1.0, abs(float(m.mid())))
    for _ in range(20):
        X = arb(m.mid(), r)                                 # [m - r, m + r]
        N = m - f(m) / df(X)
        if X.contains(N):
            return N
        r = r * 16
    raise NoConvergence("certify: the interval Newton step for U_m did not contract")


def _linear(flint, g, Y, Uy):
    """(U_m, G'/mu, G''_ep/mu) balls of the linear h between Uy and Y at the exact rational amplitude g."""
    arb, acb = flint.arb, flint.acb
    if g <= Uy:
        return _ball(flint, g), arb(1), arb(0)
    a = Y - Uy
    sm = _linear_root(flint, Y + Uy - 2 * g, a)
    ab, gb, Yb = _ball(flint, a), _ball(flint, g), _ball(flint, Y)
    Um = Yb - ab * sm.exp()
    # elastic segment: int_{-g}^{c} sqrt(g^2 - v^2) dv, c = g (1 - p), p = Lp_m/gamma = -a s_m/gamma
    p = -ab * sm / gb
    seg = gb * gb / 2 * (arb.pi() - 2 * (p / 2).sqrt().asin() + (1 - p) * (p * (2 - p)).sqrt())
    two_g = 2 * gb
    smc = acb(sm)

    def integrand(t, analytic):
        u = ab * (two_g - ab * t * t)
        root = u.sqrt(analytic=analytic)
        return 2 * t * t * root * (smc + t * t).exp()

    top = (-sm).sqrt()
    I = acb.integral(integrand, 0, top, rel_tol=arb(2) ** (-flint.ctx.prec))
    g1 = 2 * (seg + ab * I.real) / (arb.pi() * gb * gb)
    E = -sm.expm1()
    loss = ab * (Yb * (-sm) - (Yb + ab) * E + ab * E * (2 - E) / 2)
    g2 = 2 * loss / (arb.pi() * gb * gb)
    return Um, g1, g2


class _Smooth:
    """Lp(s) and dLp/ds of a family with U_y = 0 in s = log((U_Y - U)/U_Y) (a = U_Y), as Arb balls, and the
    loss integral int_0^{U_m} U h/(1 - h) dU in closed form at s_m."""

    def __init__(self, flint, kind, Y):
        self.flint, self.kind, self.Y = flint, kind, _ball(flint, Y)
        self.k = flint.arb.pi() / (2 * self.Y)

    def Lp(self, s):
        Y = self.Y
        if self.kind == "power2":      # U_Y artanh(U/U_Y) = (U_Y/2)(log(2 - e^s) - s)
            return Y / 2 * ((2 - s.exp()).log() - s)
        w = Y * s.exp()                # sin2: tan(k U)/k = cot(k w)/k
        return (self.k * w).cot() / self.k

    def dLp(self, s):
        Y, e = self.Y, s.exp()
        if self.kind == "power2":
            return -Y / 2 * (e / (2 - e) + 1)
        w = Y * e
        sw = (self.k * w).sin()
        return -w / (sw * sw)

    def loss(self, sm):
        Y, e = self.Y, sm.exp()
        if self.kind == "power2":      # U_Y^2 [-x^2/2 - log(1 - x^2)/2], 1 - x^2 = e^s (2 - e^s)
            x = -sm.expm1()
            return -Y * Y / 2 * (x * x + sm + (2 - e).log())
        k, w = self.k, Y * e           # U tan(kU)/k + log cos(kU)/k^2 - U^2/2, cos(k U_m) = sin(k w_m)
        U = Y - w
        return U * (k * w).cot() / k + (k * w).sin().log() / (k * k) - U * U / 2


def _smooth_root(flint, fam, g):
    """Ball of the root s_m of F(s) = U_Y (1 - e^s) + Lp(s) - 2 gamma, proven by interval Newton."""
    arb = flint.arb
    gb = _ball(flint, g)
    F = lambda s: fam.Y * (-s.expm1()) + fam.Lp(s) - 2 * gb          # noqa: E731
    dF = lambda s: -fam.Y * s.exp() + fam.dLp(s)                       # noqa: E731
    # start: bisection on midpoints in [lo, 0], lo widened until F(lo) > 0
    lo, hi = arb(-1), arb(0)
    while F(lo) < 0:
        lo = 2 * lo
    return _bisect_then_newton(flint, F, F, dF, lo, hi, tries=20, what="U_m")


def _bisect_then_newton(flint, F_sign, F, dF, lo, hi, *, tries, what):
    """A ball proven to hold the root of the decreasing F in [lo, hi] (F(lo) > 0 > F(hi)): bisection on
    midpoints by the sign of ``F_sign`` to the working precision, then an interval Newton step
    m - F(m)/F'(X) contained in X = [m +- r], r grown by 16 up to ``tries`` times."""
    arb = flint.arb
    m = (lo + hi) / 2
    for _ in range(flint.ctx.prec + 40):
        m = arb(((lo + hi) / 2).mid())
        if F_sign(m) > 0:
            lo = m
        else:
            hi = m
        if float((hi - lo).mid()) <= 2.0 ** (-flint.ctx.prec + 6) * max(1.0, abs(float(m.mid()))):
            break
    r = arb(2) ** (-flint.ctx.prec + 8) * max(1.0, abs(float(m.mid())))
    for _ in range(tries):
        X = arb(m.mid(), r)
        N = m - F(m) / dF(X)
        if X.contains(N):
            return N
        r = r * 16
    raise NoConvergence(f"certify: the interval Newton step for {what} did not contract")


def _log1p(z, analytic):
    """log(1 + z) of an acb ball without the cancellation of 1 + z at small z; indeterminate where the
    ball may touch the branch cut z <= -1 and the integrand must be holomorphic."""
    if analytic and not z.real > -1:
        return z * 0 + z.__class__("nan")
    return z.log1p()


def _expm1_over(flint, x):
    """expm1(x)/x of an acb ball: the quotient away from 0; on a ball holding 0 the ball 1 +- (e^r - 1 - r)/r,
    r >= |x| on the ball (|sum_{j>=1} x^j/(j + 1)!| <= sum r^j/(j + 1)!)."""
    if not x.contains(0):
        return x.expm1() / x
    r = flint.arb(x.abs_upper())
    if r == 0:
        return x * 0 + 1
    b = (r.exp() - 1 - r) / r
    return x * 0 + flint.acb(flint.arb(1, b.upper()), flint.arb(0, b.upper()))


def _sin2_factors(flint, x, es, c, sinc_c, k, Yb, Umc, scaled=False):
    """(A, B) with A B = Dx (U_m + Lp(s)) e^{2s} for h = sin^2(k U) in s = s_m + x (k = pi/(2 U_Y)).

    With y = k U_Y e^s = c e^x (c = k U_Y e^{s_m}), D = (cot c - cot y)/k = sin(y - c)/(k sin c sin y) and
    y - c = c expm1(x), sin z = z sinc z, e^{s_m}/(k c) = 1/(k^2 U_Y):
    A = D e^s/x = (expm1(x)/x) sinc(c expm1 x)/(k^2 U_Y sinc(c) sinc(y)),
    B = U_m e^s + e^s Lp = U_m e^s + cos(y)/(k^2 U_Y sinc(y)).  Unlike sin(c expm1 x)/(x sin y) and cot(y)/k,
    whose factors e^x grow together and lose their dependency on a wide complex ball (the ball of A B then
    holds 0 and the square root is indeterminate), A and B are products of factors that each stay near 1 or
    vary as e^x alone.  ``scaled``: x e^{-x} A = -expm1(-x) sinc(c expm1 x)/(k^2 U_Y sinc(c) sinc(y)) instead
    of A (near 1 wherever Re x >= 1).
    """
    y = c * x.exp()
    sy = y.sinc()
    e1 = -(-x).expm1() if scaled else _expm1_over(flint, x)
    A = e1 * (c * x.expm1()).sinc() / (k * k * Yb * sinc_c * sy)
    B = Umc * es + y.cos() / (k * k * Yb * sy)
    return A, B


def _smooth(flint, g, Y, kind):
    """(U_m, G'/mu, G''_ep/mu) balls for the power law n = 2 and Sin2 (U_y = 0).

    Written without cancellation: with q = 2 - p = U_m/gamma (eq. (C): 2 gamma - Lp_m = U_m) the elastic
    segment is gamma^2/2 [2 asin(sqrt(q/2)) + (1 - p) sqrt(p q)] (= 8 gamma^2 int_0^sqrt(q/2) v^2 sqrt(1 - v^2) dv,
    its form at q < 1/2, where the two terms cancel); in the plastic integral
    D = Lp_m - Lp(s) = (U_Y/2)[log1p(e^{s_m} expm1(t^2)/(2 - e^s)) + t^2], resp.
    sin(k U_Y e^{s_m} expm1(t^2))/(k sin(k w_m) sin(k w)), and 2 gamma - D = U_m + Lp(s); G''_ep by the
    integral int_0^{U_m} U h/(1 - h) dU where U_m < U_Y/2 (its closed form cancels as (U_m/U_Y)^2 there).
    """
    arb, acb = flint.arb, flint.acb
    fam = _Smooth(flint, kind, Y)
    sm = _smooth_root(flint, fam, g)
    gb, Yb = _ball(flint, g), fam.Y
    Um = Yb * (-sm.expm1())
    Lpm = fam.Lp(sm)
    p, q = Lpm / gb, Um / gb
    tol = arb(2) ** (-flint.ctx.prec)
    seg = certify_power.elastic_segment(flint, gb, p, q, tol)
    smc, Umc, k = acb(sm), acb(Um), fam.k
    em = smc.exp()

    c = k * Yb * em                                          # sin2: k U_Y e^{s_m}
    sinc_c = c.sinc()

    def integrand(t, analytic):
        x = t * t
        s = smc + x
        es = s.exp()
        # Dx = D/x, analytic at x = 0 (D = O(x)): on a ball holding 0, the mean value of D' over [0, x]
        # lies in D'(ball) (a convex set), so D'(ball) encloses it
        if kind == "power2":          # D = (U_Y/2)(F(x) + x), F = log1p(e^{s_m} expm1(x)/(2 - e^s)), F' = e^s/(2 - e^s)
            Fx = es / (2 - es) if x.contains(0) else _log1p(em * x.expm1() / (2 - es), analytic) / x
            Dx = Yb / 2 * (Fx + 1)
            Lp = Yb / 2 * ((2 - es).log(analytic=analytic) - s)
        else:                         # the factors e^x of D and of 1/Lp cancelled by hand (see _sin2_factors)
            A, B = _sin2_factors(flint, x, es, c, sinc_c, k, Yb, Umc)
            return 2 * x * (A * B).sqrt(analytic=analytic)
        # 2 t sqrt(D (2 gamma - D)) e^s = 2 t^2 sqrt(Dx (U_m + Lp(s))) e^s: no branch point at t = 0
        return 2 * x * (Dx * (Umc + Lp)).sqrt(analytic=analytic) * es

    if kind == "sin2" and sm < -2:
        # beyond t = 1 in x = s - s_m itself (2 t^2 sqrt(AB) dt = sqrt(x AB) dx = e^{x/2} sqrt(x e^{-x} A B) dx):
        # the growth e^{x/2} outside the square root, whose argument stays near a constant on wide balls
        def in_x(x, analytic):
            A, B = _sin2_factors(flint, x, (smc + x).exp(), c, sinc_c, k, Yb, Umc, scaled=True)
            return (x / 2).exp() * (A * B).sqrt(analytic=analytic)

        I = (acb.integral(integrand, 0, 1, rel_tol=tol, abs_tol=tol * seg / Yb)
             + acb.integral(in_x, 1, -sm, rel_tol=tol, abs_tol=tol * seg / Yb))
    else:
        I = acb.integral(integrand, 0, (-sm).sqrt(), rel_tol=tol, abs_tol=tol * seg / Yb)    # seg, I > 0
    g1 = 2 * (seg + Yb * I.real) / (arb.pi() * gb * gb)
    if Um < Yb / 2:
        def h_loss(U, analytic):                             # U h/(1 - h)
            if kind == "power2":
                x2 = (U / Yb) ** 2
                return U * x2 / (1 - x2)
            return U * (k * U).tan() ** 2

        loss = acb.integral(h_loss, 0, Umc, rel_tol=tol, abs_tol=tol * Um ** 4 / (16 * Yb * Yb)).real
    else:
        loss = fam.loss(sm)
    g2 = 2 * loss / (arb.pi() * gb * gb)
    return Um, g1, g2


def _family(yf):
    from .families import CustomYield, Heaviside, Linear, PowerLaw, Sin2

    if type(yf) is Heaviside:
        return "heaviside"
    if type(yf) is Linear or (type(yf) is PowerLaw and exact(yf.n) == 1):   # n = 1: the linear h, U_y = 0
        return "linear"
    if type(yf) is PowerLaw and float(yf.n) == 2.0 and exact(yf.n) == 2:
        return "power2"
    if type(yf) is Sin2:
        return "sin2"
    if type(yf) is CustomYield:
        return "custom"
    if type(yf) is PowerLaw:
        if exact(yf.n) is None:
            raise InvalidParameter(f"certify: n={yf.n!r} has no exact rational value")
        return "power"
    raise InvalidParameter(f"certify: the {yf.kind} yield function cannot be certified (certified: heaviside, "
                           "linear, power, sin2, custom); drop certify=True for its mp value with guard digits")


def certified_moduli(material, gamma, omega=1, dps=30) -> CertifiedModuliResult:
    """Certified G', G'', U_m of the periodic cycle at ``dps`` digits (see the module docstring).

    Examples
    --------
    Abrupt yielding at gamma = 2 U_Y: G' = mu/2 and G'' = 4 mu U_Y (gamma - U_Y)/(pi gamma^2) = mu/pi;
    both lie in their 20-digit enclosures (1/pi here from mpmath at 40 digits):

    >>> import mpmath
    >>> from vep_exact import Heaviside, Material
    >>> r = certified_moduli(Material(1, 0, Heaviside(1)), 2, dps=20)
    >>> (lo1, hi1), (lo2, hi2) = r.storage_enclosure, r.loss_enclosure     # one amplitude: one pair each
    >>> with mpmath.workdps(40):
    ...     mpmath.mpf(lo1) <= 0.5 <= mpmath.mpf(hi1), mpmath.mpf(lo2) <= 1 / mpmath.pi <= mpmath.mpf(hi2)
    (True, True)
    """
    from .context import as_context
    flint = _flint()
    material = _material(material)
    out = as_context(dps=dps)
    yf = material.yield_function
    kind = _family(yf)
    mu, eta, om = (_rational(n, v) for n, v in (("mu", material.mu), ("eta", material.eta), ("omega", omega)))
    if om <= 0:
        raise InvalidParameter(f"omega={omega!r} must be > 0")
    Y = _rational("U_Y", yf.U_Y)
    Uy = _rational("U_y", yf.U_y) if kind == "linear" else Y
    n_exact = exact(yf.n) if kind == "power" else None
    if kind == "custom":
        certify_custom.prepare(flint, yf)            # refused before any amplitude, in one line
    scalar = isinstance(gamma, str) or np.ndim(gamma) == 0
    shape = () if scalar else np.shape(gamma)
    vals = [gamma] if scalar else list(np.asarray(gamma, dtype=object).ravel())
    if not vals:
        raise InvalidParameter("gamma must hold at least one amplitude")
    for v in vals:
        if _rational("gamma", v) <= 0:
            raise InvalidParameter(f"gamma={v!r} must be > 0 (a strain amplitude)")
    target = 10.0 ** -(dps - 1)
    rows = []
    for v in vals:
        g = _rational("gamma", v)
        prec = int(dps * 3.33) + 32
        for _ in range(8):
            with flint.ctx.workprec(prec):
                if kind == "heaviside":
                    Um, g1, g2 = _heaviside(flint, g, Y)
                elif kind == "linear":
                    Um, g1, g2 = _linear(flint, g, Y, Uy)
                elif kind == "power":
                    Um, g1, g2 = certify_power.moduli(flint, g, Y, n_exact)
                elif kind == "custom":
                    Um, g1, g2 = certify_custom.moduli(flint, g, yf)
                else:
                    Um, g1, g2 = _smooth(flint, g, Y, kind)
                G1 = _ball(flint, mu) * g1
                G2 = _ball(flint, mu) * g2 + _ball(flint, eta) * _ball(flint, om)
                widths = [_rel_width(x) for x in (Um, G1, G2)]
                if all(w <= target / 4 for w in widths):
                    rows.append(tuple((x, enclosure_strings(flint, x, dps + 2)) for x in (Um, G1, G2)))
                    break
            last, prec = prec, _next_prec(prec, widths, target / 4)
        else:
            raise NoConvergence(f"certify: no enclosure of relative width 1e-{dps - 1} at gamma={v!r} "
                                f"within {last} bits")
    m = out.mp

    def mids(i):
        return out.array([m.mpf(_endpoint(flint, r[i][0].mid()).numerator) / _endpoint(flint, r[i][0].mid()).denominator
                          for r in rows])

    Um, G1, G2 = mids(0), mids(1), mids(2)
    encl = [np.array([r[i][1] for r in rows], dtype=object) for i in range(3)]
    half = lambda i: np.array([float(r[i][0].rad()) for r in rows])  # noqa: E731
    err1, err2 = half(1), half(2)
    g = out.array(vals)
    sh = shape if shape != () else ()
    pick = (lambda x: x[0]) if shape == () else (lambda x: x.reshape(shape))
    pick_e = (lambda x: x.reshape(-1, 2)[0]) if shape == () else (lambda x: x.reshape(shape + (2,)))
    return CertifiedModuliResult(pick(g), out.convert(om), pick(G1), pick(G2), pick(np.maximum(err1, err2)).reshape(sh),
                                 pick(Um), out, pick(err1).reshape(sh), pick(err2).reshape(sh), "certified",
                                 pick_e(encl[1]), pick_e(encl[2]), pick_e(encl[0]))
