"""Certified enclosures of the power law h = (U/U_Y)^n for any exact rational n > 0 (Arb balls).

The part of :mod:`vep_exact.certify` for the power law of eq. ``eq:hpowerlaw`` with n other than 1 and 2
(U_y = 0).  With x = U/U_Y and z = x^n, the loading strain from rest is
eps(U) = int_0^U dV/(1 - (V/U_Y)^n) = U sum_k z^k/(1 + k n) = U 2F1(1, 1/n; 1 + 1/n; z), and the loss
integral of eq. ``G''integral`` int_0^U V h/(1 - h) dV = U^2 sum_{k>=1} z^k/(2 + k n)
= U^2 z/(2 + n) 2F1(1, 1 + 2/n; 2 + 2/n; z) (term by term from the geometric series of 1/(1 - h)).
Both are F_b(z) = 2F1(1, b; 1 + b; z) = sum_k b z^k/(b + k), evaluated

* for |1 - z| > 1/4 by Arb's rigorous ``acb.hypgeom_2f1``;
* for w = 1 - z, |w| <= 1/4 (U near U_Y, where z itself has lost the digits of w) by the logarithmic
  case c = a + b of the z -> 1 - z transformation (DLMF 15.8.10 with a = 1):
  F_b = b [-log(w) z^-b + sum_k c_k d_k w^k], c_k = (b)_k/k!, d_k = psi(k + 1) - psi(k + b), with the
  rigorous tail bound c_K |d_K| |w|^K/(1 - rho |w|), rho = max(1, (K + b)/(K + 1)) (c_k grows by at most
  rho per term, |d_k| decreases), w = -expm1(n log x) formed without cancellation.

The states are written in s = log(1 - x) (U = U_Y (1 - e^s), eq. (C) F(s) = U + eps(U) - 2 gamma = 0,
dF/ds = -U_Y e^s (1 + 1/w)) near U_Y and in y = -log x near U = 0, where z = e^{-n y} is analytic (the
branch point of x^n at U = 0 is sent to infinity).  The root s_m: bisection at 64 bits, Newton on
midpoints, then an interval Newton step that proves the unique root in its ball.  The plastic part of
G' (eq. ``G'integral``), int_0^{U_m} sqrt(D (2 gamma - D)) dU with D = eps(U_m) - eps(U):

* on U in [U_m/2, U_m] in s = s_m + t^2 (t <= 1, then plain in s), as
  int 2 t^2 sqrt((D/t^2)(U_m + eps)) U_Y e^s dt, where D/t^2 is enclosed by D'(ball) = U_Y e^s/w on a
  ball holding t = 0 (the mean value of D' over [0, t^2] lies in the convex hull of D' on the ball), so
  that the square root has no branch point there; w = e^s omega with omega = (1 - (1 - e^s)^n)/e^s enclosed
  without a tiny/tiny quotient (:meth:`PowerLawArb.omega`); where s_m + 1 < -L, the part s < -L is bounded
  by [0, gamma e^-L] instead (the integrand is at most gamma e^s), L chosen below the tolerance;
* on U in [U_Y e^{-y_T}, U_m/2] in y, as int sqrt(D (2 gamma - D)) U_Y e^{-y} dy, and the rest
  [0, U_Y e^{-y_T}] bounded by [0, gamma U_Y e^{-y_T}] (sqrt(gamma^2 - eps^2) <= gamma on the leg),
  y_T chosen so that this is below the tolerance;

each by Arb's rigorous ``acb.integral`` on an integrand that reports itself non-analytic wherever a
logarithm or square root meets its branch cut.

Cost (measured at 30 digits on a shared 2-core machine): U_m and U(eps) take milliseconds; G', G'' take
1 to 10 s per amplitude for n >= 1/4 (most of it in Arb's 2F1 inside the two integrals) and grow as n
decreases (37 s at n = 0.1), where h = x^n stays close to 1 over many decades of U.
"""

from __future__ import annotations

import math

from .errors import NoConvergence


class PowerLawArb:
    """h = (U/U_Y)^n on Arb balls (real ``arb`` or complex ``acb``), U_Y and n exact rationals.

    Examples
    --------
    >>> import flint
    >>> from fractions import Fraction
    >>> p = PowerLawArb(flint, Fraction(1), Fraction(3))
    >>> import mpmath                             # eps(1/2) = int_0^(1/2) dv/(1 - v^3), U_Y = 1
    >>> ref = mpmath.quad(lambda v: 1 / (1 - v ** 3), [0, 0.5])
    >>> bool(p.strain_x(flint.arb("0.5")).overlaps(flint.arb(str(ref), 1e-15)))
    True
    """

    def __init__(self, flint, Y, n):
        self.flint = flint
        self.Y = _ball(flint, Y)
        self.n = _ball(flint, n)
        self.b1 = 1 / self.n                       # eps: 2F1(1, 1/n; 1 + 1/n)
        self.b2 = 1 + 2 / self.n                   # loss: 2F1(1, 1 + 2/n; 2 + 2/n)
        self._psi = {}

    # ---- 2F1(1, b; 1 + b; z)
    def _series(self, b):
        """The coefficients c_k d_k, k < K, of the logarithmic series at the working precision, K the first
        index where c_K |d_K| 64^-K <= 2^-(prec + 12) with rho/64 < 1/2; and (c_K |d_K|, rho_K)."""
        arb = self.flint.arb
        key = (id(b), self.flint.ctx.prec)
        if key not in self._psi:
            c, d = arb(1), arb(1).digamma() - b.digamma()           # c_0 = 1, d_0 = psi(1) - psi(b)
            eps = arb(2) ** (-self.flint.ctx.prec - 12)
            coeffs = []
            for k in range(10 * self.flint.ctx.prec + 100):
                rho = ((k + b) / (k + 1)).upper()                    # c_{j+1}/c_j <= rho for every j >= k
                if not rho > 1:
                    rho = arb(1)
                if k > 0 and rho < 32 and abs(c * d) * arb(64) ** -k < eps:
                    break
                coeffs.append(c * d)
                c = c * (k + b) / (k + 1)
                d = d + 1 / arb(k + 1) - 1 / (k + b)
            self._psi[key] = coeffs, abs(c * d), rho
        return self._psi[key]

    def F(self, b, z, w, zmb, nl, analytic=False, lw=None):
        """2F1(1, b; 1 + b; z) with z = exp(nl), w = 1 - z given without cancellation (and log w, if given),
        zmb = z^-b as exp(-b nl); indeterminate on a complex ball where that is not the principal power
        (|Im nl| >= 1) or where ``analytic`` asks for holomorphy and z may touch the cut [1, inf)."""
        flint = self.flint
        cplx = isinstance(w, flint.acb)
        if cplx and not abs(nl.imag) < 1:
            return flint.acb("nan")
        W = abs(w).upper()
        if not W <= flint.arb(1) / 64:
            if cplx and analytic and not z.real < 1:
                return flint.acb("nan")
            one = z.__class__(1)
            return z.hypgeom_2f1(one, b, one + b, abc=True)      # c - a - b = 0 exactly
        if lw is None:
            lw = w.log(analytic=analytic) if cplx else w.log()
        if not lw.is_finite():
            return lw
        coeffs, cK, rho = self._series(b)
        total = w * 0
        for a in reversed(coeffs):                                   # Horner
            total = total * w + a
        tail = cK * W ** len(coeffs) / (1 - rho * W)
        return b * (-lw * zmb + total + _radius(flint, total, tail))

    # ---- eps and the loss integral from x, log x
    def _zw(self, logx):
        nl = self.n * logx
        return nl.exp(), -nl.expm1(), nl

    def strain(self, x, logx, analytic=False):
        """eps(U) at U = U_Y x (x and log x given accurately)."""
        z, w, nl = self._zw(logx)
        return self.Y * x * self.F(self.b1, z, w, 1 / x, nl, analytic)

    def strain_x(self, x):
        return self.strain(x, x.log())

    def loss(self, x, logx):
        """int_0^U V h/(1 - h) dV at U = U_Y x (real balls)."""
        z, w, nl = self._zw(logx)
        return self.Y * self.Y * x * x * z / (2 + self.n) * self.F(self.b2, z, w, 1 / (z * x * x), nl)

    # ---- the s variable, U = U_Y (1 - e^s)
    def logx_s(self, s, analytic=False):
        """log x = log(1 - e^s) without cancellation (log1p(-e^s) for Re s < -1, log(-expm1(s)) nearer 0);
        indeterminate where the ball may touch the branch cut and ``analytic`` asks for holomorphy."""
        acb = self.flint.acb
        if isinstance(s, acb):
            if s.real < -1:
                u = -s.exp()
                if analytic and not u.real > -1:
                    return acb("nan")
                return u.log1p()
            return (-s.expm1()).log(analytic=analytic)
        return (-s.exp()).log1p() if s < -1 else (-s.expm1()).log()

    def omega(self, u, lx):
        """omega = w/u = (1 - (1 - u)^n)/u at u = e^s, lx = log(1 - u): for |u| <= 2^-(prec + 10) the
        hull n (1 - B)^(n - 1) over the disc B of radius |u| about 0 (omega is the mean of
        n (1 - v)^(n - 1) over [0, u], a convex set of B), no tiny/tiny quotient; else -expm1(n lx)/u."""
        flint = self.flint
        R = abs(u).upper()
        if R <= flint.arb(2) ** (-flint.ctx.prec - 10):
            B = flint.arb(0, R)
            if isinstance(u, flint.acb):
                B = flint.acb(B, B)
            return self.n * ((self.n - 1) * (-B).log1p()).exp()
        return -(self.n * lx).expm1() / u

    def state_s(self, s, analytic=False):
        """(U, eps(U), omega = (1 - h)/e^s) at s."""
        u = s.exp()
        x = -s.expm1()
        lx = self.logx_s(s, analytic)
        nl = self.n * lx
        z = nl.exp()
        om = self.omega(u, lx)
        w = u * om
        lw = None
        if abs(w).upper() <= self.flint.arb(1) / 64:
            lw = s + (om.log(analytic=analytic) if isinstance(om, self.flint.acb) else om.log())
        return self.Y * x, self.Y * x * self.F(self.b1, z, w, 1 / x, nl, analytic, lw), om


def elastic_segment(flint, gb, p, q, tol):
    """The elastic segment of G' (U_y = 0), p = eps(U_m)/gamma, q = U_m/gamma = 2 - p:
    gamma^2/2 [2 asin(sqrt(q/2)) + (1 - p) sqrt(p q)], as 8 gamma^2 int_0^sqrt(q/2) v^2 sqrt(1 - v^2) dv
    at q < 1/2, where the two terms cancel to O(q^{3/2})."""
    arb, acb = flint.arb, flint.acb
    if q < arb(1) / 2:
        u = (q / 2).sqrt()
        return gb * gb * 8 * acb.integral(lambda v, analytic: v * v * (1 - v * v).sqrt(analytic=analytic), 0, acb(u),
                                          rel_tol=tol, abs_tol=tol * u ** 3 / 8).real
    return gb * gb / 2 * (2 * (q / 2).sqrt().asin() + (1 - p) * (p * q).sqrt())


def _ball(flint, q):
    return flint.arb(flint.fmpq(q.numerator, q.denominator))


def _radius(flint, like, r):
    """A ball centred on 0 of radius r, real or complex as ``like``."""
    b = flint.arb(0, r.upper() if hasattr(r, "upper") else r)
    return flint.acb(b, b) if isinstance(like, flint.acb) else b


def _root(flint, p, F, dF, what):
    """The root of the decreasing F on s < 0 (F(0) < 0): bracket and bisect at 64 bits, Newton on midpoints
    at the working precision, then the interval Newton step m - F(m)/F'(X) inside X = [m +- r] that proves
    a unique root in X."""
    arb = flint.arb
    prec = flint.ctx.prec
    with flint.ctx.workprec(64):
        lo, hi = arb(-1), arb(0)
        while not F(lo) > 0:
            lo = 2 * lo
            if lo < -(2 ** 80):
                raise NoConvergence(f"certify: no bracket of {what}")
        for _ in range(70):
            m = arb(((lo + hi) / 2).mid())
            v = F(m)
            if v > 0:
                lo = m
            elif v < 0:
                hi = m
            else:
                break
        m = arb(((lo + hi) / 2).mid())
    for _ in range(40):
        step = F(m) / dF(m)
        m = arb((m - step).mid())
        if abs(float(step.mid())) <= 2.0 ** (-prec + 6) * max(1.0, abs(float(m.mid()))):
            break
    r = arb(2) ** (-prec + 8) * max(1.0, abs(float(m.mid())))
    for _ in range(24):
        X = arb(m.mid(), r)
        N = m - F(m) / dF(X)
        if X.contains(N):
            return N
        r = r * 16
    raise NoConvergence(f"certify: the interval Newton step for {what} did not contract")


def amplitude_root(flint, p, gb):
    """Ball of s_m, the root of U + eps(U) = 2 gamma (eq. (C)) in s."""
    def F(s):
        U, e, _ = p.state_s(s)
        return U + e - 2 * gb

    def dF(s):                                   # -U_Y e^s (1 + 1/w), w = e^s omega
        return -p.Y * (s.exp() + 1 / p.state_s(s)[2])

    return _root(flint, p, F, dF, "U_m")


def loading(flint, Y, n, e):
    """U(e) from rest at the exact rational strain e > 0: the root of eps(U) = e in s."""
    p = PowerLawArb(flint, Y, n)
    eb = _ball(flint, e)

    def F(s):
        return p.state_s(s)[1] - eb

    def dF(s):                                   # -U_Y e^s/w
        return -p.Y / p.state_s(s)[2]

    s = _root(flint, p, F, dF, "the loading strain")
    return p.Y * (-s.expm1())


def amplitude(flint, Y, n, g):
    p = PowerLawArb(flint, Y, n)
    return p.Y * (-amplitude_root(flint, p, _ball(flint, g)).expm1())


def moduli(flint, g, Y, n):
    """(U_m, G'/mu, G''_ep/mu) balls of h = (U/U_Y)^n at the exact rational amplitude g (module docstring)."""
    arb, acb = flint.arb, flint.acb
    p = PowerLawArb(flint, Y, n)
    gb, Yb = _ball(flint, g), p.Y
    sm = amplitude_root(flint, p, gb)
    xm = -sm.expm1()
    lxm = p.logx_s(sm)
    Um = Yb * xm
    Lpm = p.strain(xm, lxm)
    tol = arb(2) ** (-flint.ctx.prec)
    seg = elastic_segment(flint, gb, Lpm / gb, Um / gb, tol)
    smc, Umc, Lpc, two_g = acb(sm), acb(Um), acb(Lpm), acb(2 * gb)

    # [U_m/2, U_m] in s = s_m + t^2
    s1 = (1 - xm / 2).log()

    def integrand_s(t, analytic):
        x = t * t
        s = smc + x
        es = s.exp()
        U, eps, om = p.state_s(s, analytic)
        if x.contains(0):
            Dx = Yb / om                                     # D'(ball) = U_Y e^s/w holds D/t^2 (convexity)
        else:
            Dx = (Lpc - eps) / x
        return 2 * x * (Dx * (Umc + eps)).sqrt(analytic=analytic) * es

    abs_tol = tol * seg / Yb
    # below s = -L the integrand sqrt(gamma^2 - eps^2) e^s <= gamma e^s adds at most gamma e^-L <= tol seg/U_Y
    L = math.ceil(float((-(tol * seg / (gb * Yb)).log()).mid()) + 2)
    if s1 - sm > 1:        # t^2 up to 1 only (s_m + t^2 would cancel at large t), the rest plain in s

        def integrand_plain(s, analytic):
            U, eps, om = p.state_s(s, analytic)
            return ((Lpc - eps) * (Umc + eps)).sqrt(analytic=analytic) * s.exp()

        if sm + 1 < -L and s1 > -L:                 # [s_m, -L] bounded, not integrated
            I1 = acb(arb(0).union(gb * (-arb(L)).exp()))
            I1 = I1 + acb.integral(integrand_plain, -L, acb(s1), rel_tol=tol, abs_tol=abs_tol)
        else:
            I1 = acb.integral(integrand_s, 0, 1, rel_tol=tol, abs_tol=abs_tol)
            I1 = I1 + acb.integral(integrand_plain, smc + 1, acb(s1), rel_tol=tol, abs_tol=abs_tol)
    else:
        I1 = acb.integral(integrand_s, 0, (s1 - sm).sqrt(), rel_tol=tol, abs_tol=abs_tol)

    # [U_Y e^{-y_T}, U_m/2] in y = -log x: z = e^{-n y} analytic
    y1 = -(lxm - arb(2).log())
    yT = max(math.ceil(float(y1.mid()) + 1), L)

    def integrand_y(y, analytic):
        x = (-y).exp()
        eps = p.strain(x, -y, analytic)
        D = Lpc - eps
        return (D * (two_g - D)).sqrt(analytic=analytic) * x

    I2 = acb.integral(integrand_y, acb(y1), yT, rel_tol=tol, abs_tol=abs_tol)
    tail = gb * (-arb(yT)).exp()                              # int_0^{U_Y e^-yT} sqrt(.) dU / U_Y
    I = I1.real + I2.real + arb(0).union(tail)
    g1 = 2 * (seg + Yb * I) / (arb.pi() * gb * gb)
    g2 = 2 * p.loss(xm, lxm) / (arb.pi() * gb * gb)
    return Um, g1, g2
