"""Certified enclosures of the power law h = (U/U_Y)^n for any exact rational n > 0 (Arb balls).

The part of :mod:`vep_exact.certify` for the power law of eq. ``eq:hpowerlaw`` with n other than 1 and 2
(U_y = 0).  With x = U/U_Y and z = x^n, the loading strain from rest is
eps(U) = int_0^U dV/(1 - (V/U_Y)^n) = U sum_k z^k/(1 + k n) = U 2F1(1, 1/n; 1 + 1/n; z), and the loss
integral of eq. ``G''integral`` int_0^U V h/(1 - h) dV = U^2 sum_{k>=1} z^k/(2 + k n)
= U^2 z/(2 + n) 2F1(1, 1 + 2/n; 2 + 2/n; z) (term by term from the geometric series of 1/(1 - h)).
Both are F_b(z) = 2F1(1, b; 1 + b; z) = sum_k b z^k/(b + k), evaluated

* for 1/16 <= |z| <= 1 - w_max by that series, truncated where its tail bound |z|^K/(1 - |z|) (b/(b + k) <= 1)
  reaches the precision;
* for w = 1 - z, |w| <= w_max (U near U_Y, where z itself has lost the digits of w) by the logarithmic
  case c = a + b of the z -> 1 - z transformation (DLMF 15.8.10 with a = 1):
  F_b = b [-log(w) z^-b + sum_k c_k d_k w^k], c_k = (b)_k/k!, d_k = psi(k + 1) - psi(k + b), with the
  rigorous tail bound c_K |d_K| |w|^K/(1 - rho |w|), rho = max(1, (K + b)/(K + 1)) (c_k grows by at most
  rho per term, |d_k| decreases), K >= 2 b + 2 chosen per |w|, w = -expm1(n log x) formed without
  cancellation; w_max = 1/2, or 1 - 2^(-2/b) for b > 2 (the two terms cancel by up to |z|^-b);
* elsewhere by Arb's rigorous ``acb.hypgeom_2f1`` (on real points and narrow balls; a wide complex ball off
  both series is reported indeterminate at b > 2, where Arb's bound is slow, and subdivided by the caller).

The series coefficients are cached per (n, precision): they depend on neither gamma nor U_Y.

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
* on U in [0, U_m/2] as :func:`lower_leg`: the elementary int phi(U) dU of phi(e) = sqrt((Lp_m - e)(U_m + e))
  in U (no 2F1), plus the difference phi(eps) - phi(U) = O(x^(n+2)) in y = -log x down to y_c ~ L/(n + 2),
  plus a rigorous bound beyond;

each by Arb's rigorous ``acb.integral`` on an integrand that reports itself non-analytic wherever a
logarithm or square root meets its branch cut.

On the wide complex balls of the quadrature's error bounds the integrands stay narrow: omega =
(1 - (1 - e^s)^n)/e^s is its binomial series for |e^s| <= 1/4 (:meth:`PowerLawArb.omega`), and eps is the
centred form eps(s_0) + eps'(S)(S - s_0) with the elementary eps' (:func:`_centred`), not the direct
evaluation, whose terms -log(w) z^-b and the w-series lose their dependency.  Where gamma > U_Y the work
runs log2(gamma/U_Y) bits above the caller's precision (D = Lp_m - eps loses them near U_m).

Cost (CPU seconds per amplitude, bench/bench_certify_power.py, n in {0.1, 0.5, 2.5, 3, 8}, gamma/U_Y in
[1e-6, 1e8]): about 0.02-0.12 s at 30 digits and 0.1-0.8 s at 100 digits.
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
        self.nq = n
        self.nk = f"{n.numerator}/{n.denominator}"      # the cache key of n (a str hashes once, a Fraction every time)
        self._wm = {}
        self.n = _ball(flint, n)
        self.b1 = 1 / self.n                       # eps: 2F1(1, 1/n; 1 + 1/n)
        self.b2 = 1 + 2 / self.n                   # loss: 2F1(1, 1 + 2/n; 2 + 2/n)

    # ---- 2F1(1, b; 1 + b; z)
    def _series(self, tag, b):
        """The coefficients c_k d_k of the logarithmic series at the working precision, k < K, K the first index
        >= 2 b + 2 with c_K |d_K| 2^-K <= 2^-(prec + 12) (enough for every |w| <= 1/2), and log2 |c_k d_k| as
        floats (to choose the truncation per w).  Cached per (n, b, precision): they do not depend on gamma."""
        arb = self.flint.arb
        prec = self.flint.ctx.prec
        key = (self.nk, tag, prec)
        if key not in _LOG_SERIES:
            c, d = arb(1), arb(1).digamma() - b.digamma()           # c_0 = 1, d_0 = psi(1) - psi(b)
            bf = float(b.mid())
            coeffs, logs = [], []
            for k in range(20 * prec + 100):
                cd = c * d
                lg = math.log2(abs(float(cd.mid())) + 2.0 ** -(prec + 40))
                if k > 2 * bf + 2 and lg - k < -(prec + 12):
                    break
                coeffs.append(cd)
                logs.append(lg)
                c = c * (k + b) / (k + 1)
                d = d + 1 / arb(k + 1) - 1 / (k + b)
            _LOG_SERIES[key] = coeffs, logs
        return _LOG_SERIES[key]

    def _log_series(self, tag, b, w, W):
        """sum_{k<K} c_k d_k w^k + a ball of radius c_K |d_K| W^K/(1 - rho W) (|w| <= W <= 1/2), K the first index
        >= 2 b + 2 where the float estimate of the tail is below 2^-(prec + 12); c_{k+1}/c_k = (k + b)/(k + 1)
        <= rho = max(1, (K + b)/(K + 1)) for k >= K and |d_k| decreases, so the tail is bounded."""
        arb = self.flint.arb
        coeffs, logs = self._series(tag, b)
        prec = self.flint.ctx.prec
        q = math.ceil(4 * math.log2(max(float(W.mid()), 2.0 ** -(prec + 40))))     # log2 W rounded up to 1/4
        key = (self.nk, tag, prec, q)
        K = _LOG_K.get(key)
        if K is None:
            K = len(coeffs) - 1
            for k in range(math.ceil(2 * float(b.mid()) + 2), len(coeffs)):
                if logs[k] + k * q / 4 < -(prec + 12):
                    K = k
                    break
            _LOG_K[key] = K
        total = _horner(self.flint, coeffs, K, w)
        rho = (K + b) / (K + 1)
        if not rho > 1:
            rho = arb(1)
        tail = abs(coeffs[K]) * W ** K / (1 - rho * W)
        return total + _radius(self.flint, total, tail)

    def _z_series(self, tag, b, z, Z):
        """sum_{k<K} b z^k/(b + k) + a ball of radius Z^K/(1 - Z) (|z| <= Z < 1; b/(b + k) <= 1)."""
        prec = self.flint.ctx.prec
        K = max(1, math.ceil((prec + 12) / -math.log2(max(float(Z.mid()), 2.0 ** -(prec + 40)))))
        key = (self.nk, tag, prec)
        coeffs = _Z_SERIES.get(key)
        if coeffs is None or len(coeffs) < K:
            coeffs = _Z_SERIES[key] = [b / (b + k) for k in range(max(K, 16))]
        total = _horner(self.flint, coeffs, K, z)
        return total + _radius(self.flint, total, Z ** K / (1 - Z))

    def _wmax(self, tag, b):
        """The largest |w| given to the logarithmic series: 1/2, or 1 - 2^(-2/b) for b > 2, where its two terms
        -log(w) z^-b and the sum cancel by up to |z|^-b (at most 2^2 so); the z-series takes |z| <= 1 - wmax."""
        key = (tag, self.flint.ctx.prec)
        if key not in self._wm:
            bf = float(b.mid())
            self._wm[key] = self.flint.arb(0.5 if bf <= 2 else 1 - 2.0 ** (-2 / bf))
        return self._wm[key]

    def F(self, b, z, w, zmb, nl, analytic=False, lw=None, tag=None):
        """2F1(1, b; 1 + b; z) with z = exp(nl), w = 1 - z given without cancellation (and log w, if given),
        zmb = z^-b as exp(-b nl): for 1/16 <= |z| <= 1 - wmax its Taylor series in z, for |w| <= wmax (:meth:`_wmax`)
        the logarithmic series in w,
        else Arb's ``hypgeom_2f1``, but at b > 2 a complex ball of radius >= 2^-10 by the logarithmic series up to
        |w| <= 1/2 and indeterminate beyond; indeterminate too where z^-b is not the principal power
        (|Im nl| >= 1) or where ``analytic`` asks for holomorphy and z may touch the cut [1, inf)."""
        flint = self.flint
        tag = tag if tag is not None else ("b1" if b is self.b1 else "b2")
        cplx = isinstance(w, flint.acb)
        if cplx and not abs(nl.imag) < 1:
            return flint.acb("nan")
        wmax = self._wmax(tag, b)
        Z = abs(z).upper()
        if Z <= 1 - wmax and not Z < flint.arb(1) / 16:             # below 1/16 Arb's own series is as fast
            return self._z_series(tag, b, z, Z)
        W = abs(w).upper()
        if not W <= wmax:
            if cplx and wmax < 0.5 and not z.rad() < _WIDE:
                # b > 2 on a wide ball: not Arb's slow bound, but the log-series up to |w| <= 1/2 (its radius
                # inflated by the cancellation, at most |z|^-b, still finite), else subdivided by the caller
                if not W <= flint.arb(1) / 2:
                    return flint.acb("nan")
            else:
                if cplx and analytic and not z.real < 1:
                    return flint.acb("nan")
                one = z.__class__(1)
                return z.hypgeom_2f1(one, b, one + b, abc=True)      # c - a - b = 0 exactly
        if lw is None:
            lw = w.log(analytic=analytic) if cplx else w.log()
        if not lw.is_finite():
            return lw
        return b * (-lw * zmb + self._log_series(tag, b, w, W))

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
        """omega = w/u = (1 - (1 - u)^n)/u at u = e^s, lx = log(1 - u): for |u| <= 1/4 its binomial series
        sum_k a_k u^k, a_k = (-1)^k C(n, k + 1), truncated at K >= n + 1 with the tail a ball of radius
        |a_K| |u|^K/(1 - |u|) (|a_{k+1}/a_k| = |n - k - 1|/(k + 2) <= 1 for k >= K): no tiny/tiny quotient and
        no dependency between u and 1 - (1 - u)^n on a wide complex ball; else -expm1(n lx)/u."""
        flint = self.flint
        R = abs(u).upper()
        if not R <= flint.arb(1) / 4:
            return -(self.n * lx).expm1() / u
        prec = flint.ctx.prec
        key = (self.nk, "omega", prec)
        if key not in _LOG_SERIES:
            a, coeffs, logs = self.n, [], []
            for k in range(prec + 40 + 2 * math.ceil(float(self.nq))):
                coeffs.append(a)
                logs.append(math.log2(abs(float(a.mid())) + 2.0 ** -(prec + 60)))
                a = -a * (self.n - k - 1) / (k + 2)
            _LOG_SERIES[key] = coeffs, logs
        coeffs, logs = _LOG_SERIES[key]
        lR = max(float(R.mid()), 2.0 ** -(prec + 40))
        q = math.ceil(4 * math.log2(lR))
        kkey = key + (q,)
        K = _LOG_K.get(kkey)
        if K is None:
            K = len(coeffs) - 1
            for k in range(math.ceil(float(self.nq)) + 1, len(coeffs)):
                if logs[k] + k * q / 4 < -(prec + 12):
                    K = k
                    break
            _LOG_K[kkey] = K
        total = _horner(flint, coeffs, K, u)
        return total + _radius(flint, total, abs(coeffs[K]) * R ** K / (1 - R))

    def state_s(self, s, analytic=False):
        """(U, eps(U), omega = (1 - h)/e^s) at s; on a wide complex ball S about a real point s_0, eps in the
        centred form eps(s_0) + eps'(S) (S - s_0), eps'(s) = -U_Y/omega(s) (:func:`_centred`)."""
        c = _centred(self.flint, s)
        if c is not None:
            s0, ds = c
            e0 = self._state_s(s0, analytic)[1]
            u = s.exp()
            om = self.omega(u, self.logx_s(s, analytic))
            return self.Y * (-s.expm1()), e0 - self.Y / om * ds, om
        return self._state_s(s, analytic)

    def strain_y(self, y, analytic=False):
        """eps at U = U_Y e^-y; on a wide complex ball Y about a real y_0 the centred form
        eps(y_0) + eps'(Y) (Y - y_0), eps'(y) = -U_Y e^-y/(1 - e^(-n y))."""
        c = _centred(self.flint, y)
        if c is not None:
            y0, dy = c
            return self.strain((-y0).exp(), -y0, analytic) - self.Y * (-y).exp() / (-(-self.n * y).expm1()) * dy
        return self.strain((-y).exp(), -y, analytic)

    def _state_s(self, s, analytic=False):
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


_LOG_SERIES, _Z_SERIES, _LOG_K, _POLY = {}, {}, {}, {}
_WIDE = 2.0 ** -10
_CENTRE = 2.0 ** -20          # coefficients per (n, b, precision), independent of gamma and U_Y


def _horner(flint, coeffs, K, z):
    """sum_{k<K} coeffs[k] z^k: Horner in Python for short sums, Arb's polynomial evaluation (C) for long ones."""
    if K > 24:
        key = (id(coeffs), K)
        if key not in _POLY:
            _POLY[key] = coeffs, flint.arb_poly(coeffs[:K])         # (coeffs kept alive: the id stays theirs)
        return _POLY[key][1](z)
    total = z * 0
    for a in reversed(coeffs[:K]):
        total = total * z + a
    return total


def _centred(flint, s):
    """(s_0, S - s_0) for a complex ball S of radius > 2^-20 that holds the real point s_0 = Re mid(S), else None.
    A function f holomorphic on the convex S with f' enclosed by f'(S) there satisfies
    f(s) - f(s_0) = (s - s_0) int_0^1 f'(s_0 + t (s - s_0)) dt in f'(S) (S - s_0) (a convex box), and is the
    continuation of its values on the real points of S: the centred form, which keeps the width
    |f'| rad(S) where the direct evaluation of eps loses the dependency between the terms of its series."""
    if not isinstance(s, flint.acb) or not s.rad() > _CENTRE:
        return None
    if not s.imag.contains(0):
        return None
    s0 = flint.acb(flint.arb(s.real.mid()))
    return s0, s - s0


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


def lower_leg(flint, p, xm, lxm, Lpm, Um, tol, abs_tol):
    """int_0^{x_1} phi(eps(U_Y x)) dx, x_1 = x_m/2, phi(e) = sqrt((Lp_m - e)(U_m + e)) (eq. ``G'integral`` with
    2 gamma - D = U_m + eps), as the elementary int_0^{x_1} phi(U_Y x) dx (in x, no 2F1) plus the difference
    int (phi(eps) - phi(U_Y x)) x dy in y = -log x on [y_1, y_c], plus the ball [-B, B] for the difference on
    x < x_c = e^-y_c: |phi(eps) - phi(U)| <= M (eps - U), M = max |phi'| over e in [0, eps(x_1)], and
    eps - U = U sum_{k>=1} z^k/(1 + k n) <= U z/(1 - z), so B = M U_Y x_c^(n+2)/((n + 2)(1 - z_c)).  The difference
    is O(x^(n+2)): y_c is ~ 1/(n + 2) of the range a plain integral in y would need down to its tolerance."""
    arb, acb = flint.arb, flint.acb
    Yb, n = p.Y, p.n
    Lpc, Umc = acb(Lpm), acb(Um)
    x1 = xm / 2
    y1 = -(lxm - arb(2).log())

    def phi(e, analytic=False):
        return ((Lpc - e) * (Umc + e)).sqrt(analytic=analytic)

    elem = acb.integral(lambda x, analytic: phi(Yb * x, analytic), 0, acb(x1), rel_tol=tol, abs_tol=abs_tol).real
    e1 = p.strain(x1, lxm - arb(2).log()).upper()
    E = arb(0).union(e1)                                             # phi > 0 on it: e1 < Lp_m
    M = abs((Lpm - Um - 2 * E) / (2 * ((Lpm - E) * (Um + E)).sqrt())).upper()
    # y_c from floats (any y_c >= y_1 is rigorous: B is bounded in Arb below)
    nf = float(n.mid())
    want = float((abs_tol * (n + 2) / (M * Yb)).mid()) / 4
    yc = max(float(y1.mid()), -math.log(want) / (nf + 2)) if want < 1 else float(y1.mid())
    yc = arb(yc) if yc > float(y1.mid()) else y1
    xc = (-yc).exp().upper()
    zc = (n * arb(xc).log()).exp().upper()
    B = M * Yb * xc ** (n + 2) / ((n + 2) * (1 - zc))

    def integrand_y(y, analytic):
        x = (-y).exp()
        eps = p.strain_y(y, analytic)
        return (phi(eps, analytic) - phi(Yb * x, analytic)) * x

    diff = acb.integral(integrand_y, acb(y1), acb(yc), rel_tol=tol, abs_tol=abs_tol).real if yc > y1 else arb(0)
    return elem + diff + arb(0, B.upper())


def moduli(flint, g, Y, n):
    """(U_m, G'/mu, G''_ep/mu) balls of h = (U/U_Y)^n at the exact rational amplitude g (module docstring), at
    log2(gamma/U_Y) bits above the caller's precision where gamma > U_Y (D = Lp_m - eps near U_m loses them:
    Lp_m ~ 2 gamma), with the quadrature tolerance of the caller's precision."""
    prec = flint.ctx.prec
    extra = max(0, math.ceil(math.log2(float(g / Y)))) if g > Y else 0
    with flint.ctx.workprec(prec + extra):
        return _moduli(flint, g, Y, n, flint.arb(2) ** (-prec + 16))


def _moduli(flint, g, Y, n, tol):
    arb, acb = flint.arb, flint.acb
    p = PowerLawArb(flint, Y, n)
    gb, Yb = _ball(flint, g), p.Y
    sm = amplitude_root(flint, p, gb)
    xm = -sm.expm1()
    lxm = p.logx_s(sm)
    Um = Yb * xm
    Lpm = p.strain(xm, lxm)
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

    I = I1.real + lower_leg(flint, p, xm, lxm, Lpm, Um, tol, abs_tol)
    g1 = 2 * (seg + Yb * I) / (arb.pi() * gb * gb)
    g2 = 2 * p.loss(xm, lxm) / (arb.pi() * gb * gb)
    return Um, g1, g2
