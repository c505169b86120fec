"""Creep under a constant applied stress (paper, section "Creep under constant applied stress").

Under an imposed stress sigma the stress balance (eq. ``eq:stresselasticviscous``)
gives the strain rate from the elastic strain alone,

    eta * d(eps)/dt = sigma - mu U,

and the kinetics (eq. ``eq-evol-u-smooth``) give, with lambda = eta/mu and
s = sigma/mu,

    loading   (U and s - U of the same sign):  lambda dU/dt = (s - U) (1 - h(U)),
    unloading (opposite signs):                lambda dU/dt =  s - U.

So a constant stress produces at most three segments, each solved here in
closed form or by an implicit closed form t(U):

1. elastic unloading towards s while U has the sign opposite to s - U, until U = 0;
2. elastic loading below the plasticity yield U_y:
   U = U_s + (s - U_s)(1 - exp(-t/lambda)), reaching U_y at
   t_y = lambda log1p((U_y - U_s)/(s - U_y)) when s > U_y;
3. plastic loading, t(U) = lambda int dU / ((s - U)(1 - h(U))):

   * Heaviside: U stays at U_Y and the material flows at the constant rate
     (sigma - mu U_Y)/eta (paper, Fig. ``fig:Creep``);
   * Linear (and PowerLaw n = 1, which is Linear with U_y = 0): with w the
     distance to the asymptote A = min(s, U_Y), g = |s - U_Y| and
     kappa = t/(lambda (U_Y - U_y)), partial fractions give
     kappa = int dw/(w (w + g)), inverted in closed form
     w = w0 exp(-g kappa) / (1 + w0 kappa R(g kappa)),  R(x) = (1 - e^-x)/x;
   * PowerLaw n = 2: 1/((s-U)(U_Y-U)(U_Y+U)) = (1/2U_Y) 1/((s-U)(U_Y-U))
     + gamma [1/(s-U) + 1/(U_Y+U)], gamma = 1/(2 U_Y (s + U_Y)): the same
     kappa plus a bounded term, solved by safeguarded Newton in kappa;
   * Linear / PowerLaw n = 1 from a state above saturation (h > 1 there): U
     relaxes back to U_Y in closed form (see ``_linear_above``); other
     non-clipped yield functions prepared above U_Y raise InvalidParameter;
   * any other yield function (Sin2, PowerLaw with general n, CustomYield):
     t(w) and eps(w) by quadrature in z = log w (tanh-sinh panels in float64,
     mpmath quad at working precision), inverted by safeguarded Newton.

Every difference that cancels (sigma - mu U near the threshold) is computed
from the parameters with a single rounding (error-free product in float64,
extra precision in mp), so the results keep full relative accuracy even at
sigma/(mu U_Y) = 1 +- 1e-12.

The long-time strain rate is (sigma - mu U_Y)/eta above yield and 0 below; the
effective viscosity eta_eff = sigma / rate(t -> inf) = eta / (1 - mu U_Y/|sigma|)
above yield, inf where the flow stops (paper, eq. for eta_eff).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .context import as_context
from .errors import InvalidParameter, NoConvergence, check_real
from .material import Material

__all__ = ["creep", "CreepResult", "yield_time", "long_time_rate", "effective_viscosity"]


# ----------------------------------------------------------------------------- small helpers
def _is_inf(ctx, x):
    try:
        return math.isinf(float(x))
    except (TypeError, ValueError, OverflowError):
        return False


def _two_prod_err(a: float, b: float, p: float) -> float:
    """Error of the float64 product p = fl(a*b) (Dekker), so that a*b = p + e exactly."""
    c = 134217729.0  # 2**27 + 1
    ta = c * a
    ah = ta - (ta - a)
    al = a - ah
    tb = c * b
    bh = tb - (tb - b)
    bl = b - bh
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


def stress_difference(ctx, sigma, mu, X):
    """sigma - mu * X with a single rounding at the context's precision.

    float64: error-free product (Dekker); mp: the parameters are read and
    combined at extra precision.  This is the quantity that cancels at the yield
    threshold (sigma close to mu U_Y).
    """
    if ctx.is_mp:
        m = ctx.mp
        with m.extraprec(2 * m.prec + 64):
            v = ctx.mpf(sigma) - ctx.mpf(mu) * ctx.mpf(X)
        return +v
    s, a, b = float(sigma), float(mu), float(X)
    p = a * b
    if not math.isfinite(p):
        return s - p
    return (s - p) - _two_prod_err(a, b, p)


def _R(ctx, x):
    """(1 - exp(-x))/x for x >= 0 (1 at x = 0), elementwise."""
    x = ctx.array(x)
    xs = ctx.where(x == 0, 1 + 0 * x, x)
    return ctx.where(x == 0, 1 + 0 * x, -ctx.expm1(-xs) / xs)


def _sc(x):
    """A 0-d array as a scalar."""
    return x[()] if isinstance(x, np.ndarray) and x.ndim == 0 else x


# ----------------------------------------------------------------------------- segments
@dataclass
class Segment:
    """One piece of a stress-controlled path, on [t0, t1) (t1 may be inf).

    ``evaluate(tau)`` returns (U, strain_rate, strain increment) at the times
    t0 + tau, in the laboratory frame; the strain increment is counted from t0.
    ``U1`` and ``strain1`` are U and the increment at t1 (finite segments).
    ``kind``: 'stationary', 'unloading', 'elastic', 'flow', 'plastic', 'instant'.
    """

    kind: str
    t0: object
    t1: object
    U0: object
    evaluate: object
    U1: object = None
    strain1: object = None
    rate_inf: object = 0.0          # strain rate as t -> inf on this segment (last segment only)


def _elastic_segment(ctx, kind, t0, u_s, P, d, mu, eta, dur, u_end, sp):
    """Elastic segment in the frame of direction d: u = u_s + P (1 - exp(-tau/lambda)) = s - P exp(-tau/lambda).

    The first form is used near the start (x < log 2), the second further on, so
    that U keeps its relative accuracy both near U_s and near the asymptote s
    (e.g. recovery towards s = 0).
    """

    def evaluate(tau):
        x = ctx.array(tau) * mu / eta
        em = -ctx.expm1(-x)              # 1 - e^-x, accurate for small x
        ex = ctx.exp(-x)
        u = ctx.where(x < 0.6931471805599453, u_s + P * em, sp - P * ex)
        rate = P * ex * mu / eta
        return d * u, d * rate, d * P * em

    t1 = t0 + dur if not _is_inf(ctx, dur) else ctx.inf
    strain1 = None if _is_inf(ctx, dur) else d * (u_end - u_s)
    return Segment(kind, t0, t1, d * u_s, evaluate, None if u_end is None else d * u_end, strain1,
                   rate_inf=0 * P)


def _flow_segment(ctx, t0, u_v, excess, d, eta):
    """U stays at u_v (h = 1 there): constant strain rate excess/eta (excess = |sigma - mu U|)."""
    rate = d * excess / eta

    def evaluate(tau):
        tau = ctx.array(tau)
        return d * u_v + 0 * tau, rate + 0 * tau, rate * tau

    return Segment("flow", t0, ctx.inf, d * u_v, evaluate, rate_inf=rate)


def _stationary_segment(ctx, t0, U0):
    def evaluate(tau):
        tau = ctx.array(tau)
        return U0 + 0 * tau, 0 * tau, 0 * tau

    return Segment("stationary", t0, ctx.inf, U0, evaluate, rate_inf=0 * U0)


class _Frame:
    """Quantities of a plastic loading segment in the loading frame (all >= 0).

    u = A - w with A the asymptote (U_Y above yield, s below), g = |s - U_Y|,
    c1 = s - A, c2 = U_Y - A (one of them is 0, the other g), w0 = A - v0.
    """

    def __init__(self, ctx, sp, Y, EY, v0, w0):
        self.ctx = ctx
        self.sp, self.Y, self.v0, self.w0 = sp, Y, v0, w0
        above = EY > 0
        self.above = above
        self.g = EY if above else -EY
        self.c1 = EY if above else 0 * EY
        self.c2 = 0 * EY if above else -EY
        self.A = Y if above else sp


def _kappa_inverse(ctx, fr, kappa):
    """w and Delta = w0 - w from kappa = int_w^w0 dw'/(w'(w'+g)) (closed form)."""
    g, w0 = fr.g, fr.w0
    x = g * kappa
    R = _R(ctx, x)
    den = 1 + w0 * kappa * R
    w = w0 * ctx.exp(-x) / den
    delta = w0 * (w0 * kappa * R - ctx.expm1(-x)) / den
    return w, delta


def _log_w0_over_w(ctx, fr, kappa):
    """log(w0/w) = g kappa + log1p(w0 kappa R(g kappa)): finite even where w underflows."""
    x = fr.g * kappa
    return x + ctx.log1p(fr.w0 * kappa * _R(ctx, x))


def _log1p_delta_over(ctx, fr, c, w, delta, kappa):
    """log1p(Delta/(c + w)) = log((c + w0)/(c + w)); c is c1 or c2 (0 or g)."""
    if c == 0:
        return _log_w0_over_w(ctx, fr, kappa)
    return ctx.log1p(delta / (c + w))


def _linear_plastic(ctx, fr, a, d, mu, eta, t0):
    """Plastic segment of Linear (slope 1/a of h) / PowerLaw n = 1 (a = U_Y)."""

    def evaluate(tau):
        kappa = ctx.array(tau) * mu / (eta * a)
        w, delta = _kappa_inverse(ctx, fr, kappa)
        u = fr.v0 + delta
        rate = (fr.c1 + w) * mu / eta
        strain = a * _log1p_delta_over(ctx, fr, fr.c2, w, delta, kappa)
        return d * u, d * rate, d * strain

    return Segment("plastic", t0, ctx.inf, d * fr.v0, evaluate, rate_inf=d * fr.c1 * mu / eta)


def _linear_above(ctx, w0, gp, Y, a, d, mu, eta, t0):
    """Linear h (slope 1/a) from a state above saturation, u0 = U_Y + w0 < s (h > 1 there).

    u relaxes back to U_Y while the material flows: with w = u - U_Y and g' = s - U_Y > w0,
    t/(lambda a) = int_w^w0 dw'/(w'(g' - w')), so w = g' w0 e^-x / (g' + w0 expm1(-x)),
    x = g' t/(lambda a); the strain is a log(w0/w) = a (x + log1p(w0 expm1(-x)/g')).
    """

    def evaluate(tau):
        x = gp * ctx.array(tau) * mu / (eta * a)
        em = ctx.expm1(-x)
        den = gp + w0 * em
        w = gp * w0 * ctx.exp(-x) / den
        delta = w0 * (-em) * (gp - w0) / den           # w0 - w, without cancellation
        u = Y + w0 - delta
        rate = (gp - w) * mu / eta
        strain = a * (x + ctx.log1p(w0 * em / gp))
        return d * u, d * rate, d * strain

    return Segment("plastic", t0, ctx.inf, d * (Y + w0), evaluate, rate_inf=d * gp * mu / eta)


def _power2_plastic(ctx, fr, d, mu, eta, t0):
    """Plastic segment of PowerLaw n = 2: Newton in kappa (see the module docstring)."""
    Y, sp = fr.Y, fr.sp
    half = Y / 2
    cY = Y / (2 * (sp + Y))          # gamma * U_Y^2
    tol = 8 * ctx.eps

    def extra(w, delta, k):
        return _log1p_delta_over(ctx, fr, fr.c1, w, delta, k) + ctx.log1p(delta / (Y + fr.v0))

    def evaluate(tau):
        T = ctx.array(tau) * mu / eta        # t / lambda
        hi = T / half
        lo = 0 * T
        k = hi
        for _ in range(200):
            w, delta = _kappa_inverse(ctx, fr, k)
            F = half * k + cY * extra(w, delta, k) - T
            u = fr.v0 + delta
            a1 = (w + fr.g) if fr.c1 == 0 else w * (w + fr.g) / (fr.c1 + w)   # w(w+g)/(c1+w), no 0*inf
            dF = half + cY * (a1 + w * (w + fr.g) / (Y + u))
            lo = ctx.where(F < 0, k, lo)
            hi = ctx.where(F > 0, k, hi)
            kn = k - F / dF
            bad = (kn < lo) | (kn > hi)
            kn = ctx.where(bad, (lo + hi) / 2, kn)
            done = ctx.fabs(kn - k) <= tol * ctx.fabs(kn)
            k = kn
            if np.all(np.asarray(done, dtype=bool)):
                break
        else:
            raise NoConvergence("power-law (n=2) creep: Newton in kappa did not converge")
        w, delta = _kappa_inverse(ctx, fr, k)
        u = fr.v0 + delta
        rate = (fr.c1 + w) * mu / eta
        strain = half * (ctx.log1p(delta / (Y + fr.v0)) + _log1p_delta_over(ctx, fr, fr.c2, w, delta, k))
        return d * u, d * rate, d * strain

    return Segment("plastic", t0, ctx.inf, d * fr.v0, evaluate, rate_inf=d * fr.c1 * mu / eta)


# ----------------------------------------------------------------------------- generic quadrature route
def _one_minus_h(yf, q, u, ctx):
    """1 - h(U) at U = u = U_Y - q (0 <= u <= U_Y), without cancellation near saturation (q -> 0).

    Both u and q are passed, each computed without cancellation where it is small.
    """
    from .families import Heaviside, Linear, PowerLaw, Sin2

    Y = yf.U_Y_in(ctx)
    if isinstance(yf, Sin2):
        s = ctx.sin(yf._k(ctx) * q)
        return s * s
    if isinstance(yf, PowerLaw):
        n = yf._n(ctx)
        near = q < Y / 2
        qn = ctx.where(near, q, 0 * q)
        un = ctx.where(near, Y / 2 + 0 * u, u)
        return ctx.where(near, -ctx.expm1(n * ctx.log1p(-qn / Y)), 1 - ctx.power(un / Y, n))
    if isinstance(yf, Linear):
        a = Y - yf.U_y_in(ctx)
        return ctx.where(q >= a, 1 + 0 * q, q / a)
    if isinstance(yf, Heaviside):
        return 1 + 0 * q
    return 1 - yf.h(u, ctx)


_TS_CACHE = {}


def _tanh_sinh(hstep=1.0 / 8, tmax=3.3):
    key = (hstep, tmax)
    if key not in _TS_CACHE:
        k = np.arange(-int(round(tmax / hstep)), int(round(tmax / hstep)) + 1)
        t = k * hstep
        u = 0.5 * math.pi * np.sinh(t)
        x = np.tanh(u)
        wt = hstep * 0.5 * math.pi * np.cosh(t) / np.cosh(u) ** 2
        # (1 + x)/2 and (1 - x)/2 without cancellation
        e = np.exp(-2 * np.abs(u))
        small = e / (1 + e)
        # distance of each node from the upper end, as a fraction of the interval
        from_hi = np.where(u > 0, small, 1 - small)
        _TS_CACHE[key] = (from_hi, wt / 2)
    return _TS_CACHE[key]


class _Generic:
    """t(w) and eps(w) of a plastic loading segment by quadrature in z = log w.

    dt/dz = lambda w / ((c1 + w)(1 - h)),  deps/dz = w / (1 - h).
    A table of both integrals at z_j = log w0 - j (panels of width 1 in z) is
    built up to the largest time asked for, or down to w = eps w0, beyond which
    the integrands are continued by their local exponential trend (a constant for
    a simple pole, error O(w)).
    """

    def __init__(self, ctx, yf, fr, lam):
        self.ctx, self.yf, self.fr, self.lam = ctx, yf, fr, lam
        self.z0 = ctx.log(fr.w0)
        self.zs = [self.z0]
        self.D = [0 * fr.w0]          # z0 - z_j, exact sums of the panel widths
        self.T = [0 * fr.w0]
        self.E = [0 * fr.w0]
        self.delta_z = 1
        wmin = fr.w0 * ctx.eps / 16
        self.zmin = ctx.log(wmin)
        from .families import Linear, PowerLaw, Sin2
        if isinstance(yf, Sin2):
            self._k = yf._k(ctx)
        if isinstance(yf, PowerLaw):
            self._n = yf._n(ctx)
        # the integrand is not analytic at U = 0 (z = z0) for h = U^n with non-integer n
        self._rough0 = not (isinstance(yf, Sin2) or (isinstance(yf, PowerLaw) and float(yf.n).is_integer()))
        self._rough0 = self._rough0 and fr.v0 == 0
        if isinstance(yf, Linear):
            self._a = yf.U_Y_in(ctx) - yf.U_y_in(ctx)

    def integrands(self, z):
        ctx, fr = self.ctx, self.fr
        if ctx.is_mp and not isinstance(z, np.ndarray):
            return self._integrands_mp(z)
        w = ctx.exp(z)
        w = ctx.where(w < fr.w0, w, fr.w0 + 0 * w)
        q = fr.c2 + w
        u = fr.v0 + fr.w0 * (-ctx.expm1(z - self.z0))
        u = ctx.where(u > fr.v0, u, fr.v0 + 0 * u)
        f = _one_minus_h(self.yf, q, u, ctx)
        if not isinstance(z, np.ndarray):
            w, f = _sc(w), _sc(f)
        ew = w / f
        return self.lam * ew / (fr.c1 + w), ew

    def _integrands_mp(self, z):
        from .families import Heaviside, Linear, PowerLaw, Sin2

        m, fr, yf = self.ctx.mp, self.fr, self.yf
        w = m.exp(z)
        if w > fr.w0:
            w = fr.w0
        q = fr.c2 + w
        u = fr.v0 + fr.w0 * (-m.expm1(z - self.z0))
        if u < fr.v0:
            u = fr.v0
        if isinstance(yf, Sin2):
            f = m.sin(self._k * q) ** 2
        elif isinstance(yf, PowerLaw):
            f = -m.expm1(self._n * m.log1p(-q / fr.Y)) if q < fr.Y / 2 else 1 - (u / fr.Y) ** self._n
        elif isinstance(yf, Heaviside):
            f = m.one
        elif isinstance(yf, Linear):
            f = q / self._a if q < self._a else m.one
        else:
            f = 1 - _sc(yf.h(u, self.ctx))
        ew = w / f
        return self.lam * ew / (fr.c1 + w), ew

    def integrate(self, zb, width, which=(0, 1)):
        """Integrals over [zb - width, zb] of dt/dz (index 0) and deps/dz (index 1).

        The width is passed, not the lower end, so that short intervals keep their
        relative accuracy (zb - width would be rounded).
        """
        ctx = self.ctx
        if ctx.is_mp:
            m = ctx.mp
            # Gauss-Legendre on smooth panels; tanh-sinh where the panel ends at U = 0 for a
            # power law (h = U^n is not analytic there)
            method = "tanh-sinh" if (self._rough0 and zb == self.z0) else "gauss-legendre"
            return tuple(m.quad(lambda x, i=i: self._integrands_mp(zb - x)[i], [0, width], method=method)
                         for i in which)
        from_hi, wt = _tanh_sinh()
        vals = self.integrands(zb - width * from_hi)
        return tuple(width * float(np.dot(wt, vals[i])) for i in which)

    def _next_width(self):
        """Panel width in z: 1, doubled (up to 64) while dt/dz is flat (simple-pole regime)."""
        if len(self.zs) < 3:
            return self.delta_z
        wprev = self.zs[-2] - self.zs[-1]
        c1 = self.integrands(self.zs[-1])[0]
        c0 = self.integrands(self.zs[-2])[0]
        if 0.95 < c1 / c0 < 1.05:
            return min(2 * wprev, 64)
        return self.delta_z

    def extend_to(self, tmax):
        while self.T[-1] < tmax and self.zs[-1] > self.zmin:
            width = self._next_width()
            za = self.zs[-1] - width
            It, Ie = self.integrate(self.zs[-1], width)
            self.D.append(self.D[-1] + width)
            self.zs.append(za)
            self.T.append(self.T[-1] + It)
            self.E.append(self.E[-1] + Ie)
            if len(self.zs) > 100000:
                raise NoConvergence("creep quadrature table did not reach the requested time")

    def solve(self, tau):
        """(w, Delta, strain increment) at the time tau >= 0 (a scalar)."""
        ctx, fr = self.ctx, self.fr
        if tau == 0:
            return fr.w0, 0 * fr.w0, 0 * fr.w0
        self.extend_to(tau)
        T = self.T
        j = int(np.searchsorted(np.asarray([float(t) for t in T]), float(tau), side="right")) - 1
        j = max(min(j, len(T) - 1), 0)
        while j + 1 < len(T) and T[j + 1] <= tau:
            j += 1
        while j > 0 and T[j] > tau:
            j -= 1
        if j == len(T) - 1:
            return self._tail(tau)
        zb = self.zs[j]
        # Newton in the distance zeta = zb - z >= 0 (relative accuracy near the start of the
        # segment, where U - U_start = w0 (1 - exp(-D)) with D = D_j + zeta is tiny)
        width = self.D[j + 1] - self.D[j]
        lo, hi = 0 * width, width              # F(lo) <= 0 <= F(hi)
        zeta = (tau - T[j]) / (T[j + 1] - T[j]) * width
        tol = 8 * ctx.eps
        for _ in range(100):
            It = self.integrate(zb, zeta, (0,))[0] if zeta > 0 else 0 * zeta
            F = T[j] + It - tau
            dF = self.integrands(zb - zeta)[0]
            if F < 0:
                lo = zeta
            elif F > 0:
                hi = zeta
            else:
                break
            zn = zeta - F / dF
            D = self.D[j] + zeta
            if ctx.fabs(zn - zeta) <= tol * D:
                zeta = zn
                break
            if not (lo <= zn <= hi):
                zn = (lo + hi) / 2
            if hi - lo <= tol * D:
                zeta = zn
                break
            zeta = zn
        else:
            raise NoConvergence("creep: Newton on the quadrature of t(U) did not converge")
        Ie = self.integrate(zb, zeta, (1,))[0] if zeta > 0 else 0 * zeta
        D = self.D[j] + zeta
        w = fr.w0 * ctx.exp(-D)
        delta = fr.w0 * (-ctx.expm1(-D))
        return w, delta, self.E[j] + Ie

    def _tail(self, tau):
        ctx = self.ctx
        zJ = self.zs[-1]
        ct, ce = self.integrands(zJ)
        dzl = self.zs[-2] - zJ if len(self.zs) > 1 else self.delta_z
        ct1, ce1 = self.integrands(zJ + dzl)
        bt = ctx.log(ct / ct1) / dzl      # growth rate of dt/dz towards -z
        be = ctx.log(ce / ce1) / dzl if ce1 != 0 and ce != 0 else 0 * ct
        dt = tau - self.T[-1]
        if ctx.fabs(bt) < 1e-3:
            dz = dt / ct
        else:
            dz = ctx.log1p(bt * dt / ct) / bt
        if ctx.fabs(be) < 1e-3:
            Ie = ce * dz
        else:
            Ie = ce * ctx.expm1(be * dz) / be
        D = self.D[-1] + dz
        w = self.fr.w0 * ctx.exp(-D)
        delta = self.fr.w0 * (-ctx.expm1(-D))
        return w, delta, self.E[-1] + Ie


def _generic_plastic(ctx, yf, fr, d, mu, eta, t0):
    lam = eta / mu
    gen = _Generic(ctx, yf, fr, lam)

    def evaluate(tau):
        tau = ctx.array(tau)
        flat = tau.reshape(-1)
        order = sorted(range(flat.size), key=lambda i: float(flat[i]))
        U = ctx.zeros_like(flat)
        rate = ctx.zeros_like(flat)
        strain = ctx.zeros_like(flat)
        for i in order:
            w, delta, e = gen.solve(flat[i])
            U[i] = fr.v0 + delta
            rate[i] = (fr.c1 + w) * mu / eta
            strain[i] = e
        sh = tau.shape
        return d * U.reshape(sh), d * rate.reshape(sh), d * strain.reshape(sh)

    return Segment("plastic", t0, ctx.inf, d * fr.v0, evaluate, rate_inf=d * fr.c1 * mu / eta)


# ----------------------------------------------------------------------------- the constant-stress solver
@dataclass
class _CreepInfo:
    yield_time: object = None
    onset_time: object = None
    long_time_rate: object = 0.0


def _instant_segments(ctx, yf, mu, sigma, U0, t0):
    """eta = 0: U jumps at t0 to its final state; the strain jumps by the loading strain."""
    D = stress_difference(ctx, sigma, mu, U0)
    mu_raw, mu = mu, ctx.convert(mu)   # the raw value for the one-rounding differences, a number for the rest
    info = _CreepInfo()
    if D == 0:
        return [_stationary_segment(ctx, t0, U0)], info
    d = 1 if D > 0 else -1
    sp = d * ctx.convert(sigma) / mu
    u0 = d * U0
    Y = yf.U_Y_in(ctx)
    EY = stress_difference(ctx, sigma, mu_raw, d * Y) * d
    jump = 0 * sp
    start = u0
    if u0 < 0:
        if sp <= 0:                          # elastic relaxation to s without crossing 0
            final, jump, start = sp, sp - u0, None
        else:
            jump, start = -u0, 0 * u0
    if start is not None:
        if start >= Y and yf.clipped:
            final, above = start, True
        elif start > Y:
            raise InvalidParameter(f"|U0|={abs(float(U0))!r} above U_Y={yf.U_Y!r} is not supported for "
                                   f"{yf.kind} creep with eta = 0")
        elif EY > 0:
            final, above = Y, True
        else:
            final, above = sp, False
        if above:
            jump = ctx.inf
            info.long_time_rate = d * ctx.inf
            info.onset_time = t0
            if yf.kind == "heaviside" or start >= Y:
                info.yield_time = t0
        else:
            jump = jump + _sc(yf.loading_strain(start, final, ctx))
            if final > yf.U_y_in(ctx) or (final == yf.U_y_in(ctx) and yf.kind != "heaviside"):
                info.onset_time = t0
    fU, fj = d * final, d * jump
    rate_after = info.long_time_rate

    def evaluate(tau):
        tau = ctx.array(tau)
        at0 = tau == 0
        U = ctx.where(at0, U0 + 0 * tau, fU + 0 * tau)
        strain = ctx.where(at0, 0 * tau, fj + 0 * tau)
        rate = ctx.where(at0, d * ctx.inf + 0 * tau, rate_after + 0 * tau)
        return U, rate, strain

    return [Segment("instant", t0, ctx.inf, U0, evaluate, rate_inf=rate_after)], info


def creep_segments(material: Material, sigma, U0, ctx, t0=0):
    """Segments of the response to the constant stress ``sigma`` applied from state U0 at time t0.

    Returns (segments, info) with info.yield_time, info.onset_time (absolute
    times or None) and info.long_time_rate.  ``sigma`` and ``U0`` may be raw
    parameters (str, float) or numbers of ``ctx``.
    """
    yf = material.yield_function
    mu_raw, eta_raw = material.mu, material.eta
    mu, eta = material.params(ctx)
    t0 = ctx.convert(t0)
    U0 = ctx.convert(U0)
    if eta == 0:
        return _instant_segments(ctx, yf, mu_raw, sigma, U0, t0)
    info = _CreepInfo()
    D = stress_difference(ctx, sigma, mu_raw, U0)     # sigma - mu U0
    if D == 0:
        return [_stationary_segment(ctx, t0, U0)], info
    d = 1 if D > 0 else -1
    lam = eta / mu
    sp = d * ctx.convert(sigma) / mu                   # s in the loading frame
    u0 = d * U0
    P = d * D / mu                                     # s - u0 > 0
    segs = []
    t = t0
    if u0 < 0:                                         # elastic unloading towards s
        if sp > 0:
            # log(1 - u0/s); the ratio overflows for a subnormal s, the difference of logs does not
            dur = lam * (ctx.log1p(-u0 / sp) if -u0 <= sp else ctx.log(sp - u0) - ctx.log(sp))
            segs.append(_elastic_segment(ctx, "unloading", t, u0, P, d, mu, eta, dur, 0 * u0, sp))
            t = t + dur
            u0 = 0 * u0
            P = sp
        else:
            segs.append(_elastic_segment(ctx, "unloading", t, u0, P, d, mu, eta, ctx.inf, None, sp))
            return segs, info
    Uy, Y = yf.U_y_in(ctx), yf.U_Y_in(ctx)
    v0 = u0
    if u0 < Uy:                                        # elastic loading below U_y
        Ey = d * stress_difference(ctx, sigma, mu_raw, d * Uy) / mu      # s - U_y
        if Ey > 0:
            dur = lam * ctx.log1p((Uy - u0) / Ey)
            segs.append(_elastic_segment(ctx, "elastic", t, u0, P, d, mu, eta, dur, Uy, sp))
            t = t + dur
            v0 = Uy
        else:
            segs.append(_elastic_segment(ctx, "elastic", t, u0, P, d, mu, eta, ctx.inf, None, sp))
            return segs, info
    from .families import Linear, PowerLaw

    info.onset_time = t
    EY = d * stress_difference(ctx, sigma, mu_raw, d * Y) / mu           # s - U_Y
    if v0 >= Y and (yf.clipped or v0 == Y):
        info.yield_time = t
        ex = d * stress_difference(ctx, sigma, mu_raw, d * v0)           # |sigma - mu v0|
        seg = _flow_segment(ctx, t, v0, ex, d, eta)
        info.long_time_rate = seg.rate_inf
        segs.append(seg)
        return segs, info
    if v0 > Y and (isinstance(yf, Linear) or (isinstance(yf, PowerLaw) and float(yf.n) == 1.0)):
        seg = _linear_above(ctx, v0 - Y, EY, Y, (Y - Uy) if isinstance(yf, Linear) else Y, d, mu, eta, t)
        info.long_time_rate = seg.rate_inf
        segs.append(seg)
        return segs, info
    if v0 > Y:
        raise InvalidParameter(
            f"|U0|={abs(float(U0))!r} above U_Y={yf.U_Y!r}: creep from above saturation is not implemented "
            f"for the {yf.kind} yield function")
    above = EY > 0
    if above:
        w0 = Y - v0
    else:
        # s - v0: from the initial state (P) or from U_y (computed with one rounding)
        w0 = P if v0 == u0 else d * stress_difference(ctx, sigma, mu_raw, d * v0) / mu
    fr = _Frame(ctx, sp, Y, EY, v0, w0)

    if isinstance(yf, Linear):
        seg = _linear_plastic(ctx, fr, Y - Uy, d, mu, eta, t)
    elif isinstance(yf, PowerLaw) and float(yf.n) == 1.0:
        seg = _linear_plastic(ctx, fr, Y, d, mu, eta, t)
    elif isinstance(yf, PowerLaw) and float(yf.n) == 2.0:
        seg = _power2_plastic(ctx, fr, d, mu, eta, t)
    else:
        seg = _generic_plastic(ctx, yf, fr, d, mu, eta, t)
    info.long_time_rate = seg.rate_inf
    segs.append(seg)
    return segs, info


def evaluate_segments(segments, times, ctx, strain0=0):
    """U, strain rate and strain at ``times`` along a chain of segments (each on [t0, t1))."""
    times = ctx.array(times)
    U = ctx.zeros_like(times)
    rate = ctx.zeros_like(times)
    strain = ctx.zeros_like(times)
    offset = ctx.convert(strain0) if not isinstance(strain0, np.ndarray) else strain0
    for k, seg in enumerate(segments):
        last = k == len(segments) - 1
        mask = np.asarray(times >= seg.t0, dtype=bool)
        if not last:
            mask &= np.asarray(times < seg.t1, dtype=bool)
        if np.any(mask):
            u, r, e = seg.evaluate(times[mask] - seg.t0)
            U[mask] = u
            rate[mask] = r
            strain[mask] = offset + e
        if not last and seg.strain1 is not None:
            offset = offset + seg.strain1
    return U, rate, strain


def _check_times(times, ctx, name="times"):
    arr = np.atleast_1d(np.asarray(times, dtype=object))
    try:
        f = np.array([float(x) for x in arr.reshape(-1)], dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameter(f"{name} must hold real numbers ({exc})") from None
    if f.size == 0:
        raise InvalidParameter(f"{name} is empty")
    if not np.all(np.isfinite(f)):
        raise InvalidParameter(f"{name} must be finite")
    if np.any(f < 0):
        raise InvalidParameter(f"{name} must be >= 0 (got {f.min()!r})")
    if np.any(np.diff(f) < 0):
        raise InvalidParameter(f"{name} must be non-decreasing")
    out = ctx.array(list(arr.reshape(-1)))
    return out


def _check_stress(name, sigma):
    if isinstance(sigma, str):
        check_real(name, sigma)
        return sigma
    try:
        float(sigma)
    except (TypeError, ValueError):
        raise InvalidParameter(f"{name}={sigma!r} must be a real number") from None
    check_real(name, float(sigma))
    return sigma


def _check_material(material):
    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")


# ----------------------------------------------------------------------------- public API
@dataclass(frozen=True)
class CreepResult:
    """Response to a constant applied stress.

    Attributes
    ----------
    times, U, strain_rate, strain : arrays (numbers of ``ctx``)
        Time (s), elastic strain, total strain rate d(eps)/dt (1/s) and total
        strain eps(t) - eps(0).
    yield_time : number or None
        First time at which |U| reaches the saturation yield U_Y while loading;
        None when it is never reached (below yield, or a smooth yield function
        whose approach to U_Y is only asymptotic).
    onset_time : number or None
        First time at which plastic flow starts (|U| reaches U_y while loading).
    long_time_rate : number
        lim d(eps)/dt: (sigma - mu U_Y)/eta above yield, 0 where the flow stops.
    effective_viscosity : number
        sigma / long_time_rate (inf where the flow stops), paper's eta_eff.
    """

    times: np.ndarray
    U: np.ndarray
    strain_rate: np.ndarray
    strain: np.ndarray
    yield_time: object
    onset_time: object
    long_time_rate: object
    effective_viscosity: object
    ctx: object = field(repr=False, default=None)

    def records(self):
        return [{"time": t, "U": u, "strain_rate": r, "strain": e}
                for t, u, r, e in zip(self.times, self.U, self.strain_rate, self.strain)]


def _eta_eff(ctx, sigma, rate):
    if rate == 0:
        return ctx.inf
    return ctx.convert(sigma) / rate


def creep(material: Material, sigma_app, times, U0=0, ctx=None, dps=None) -> CreepResult:
    """Creep under the constant stress ``sigma_app`` applied at t = 0 from the state U0.

    Implements the paper's section "Creep under constant applied stress":
    eq. ``eq:stresselasticviscous`` with sigma = sigma_app and eq.
    ``eq-evol-u-smooth`` (see the module docstring for the closed forms).

    Parameters
    ----------
    material : Material
    sigma_app : real (Pa); str for an exact mp value
    times : array of times >= 0 (s), non-decreasing
    U0 : elastic strain at t = 0 (default 0)
    ctx, dps : number context (default float64) or digits of an mp context

    Returns
    -------
    CreepResult

    Examples
    --------
    >>> from vep_exact import Material, Heaviside
    >>> r = creep(Material(1.0, 1.0, Heaviside(1.0)), 2.0, [0.0, 10.0])
    >>> round(float(r.yield_time), 12)            # -lambda log(1 - mu U_Y / sigma) = log 2
    0.693147180560
    >>> float(r.strain_rate[1]), float(r.effective_viscosity)   # (sigma - mu U_Y)/eta; eta/(1 - mu U_Y/sigma)
    (1.0, 2.0)
    """
    _check_material(material)
    ctx = as_context(ctx, dps)
    sigma = _check_stress("sigma_app", sigma_app)
    check_real("U0", U0)
    t = _check_times(times, ctx)
    segs, info = creep_segments(material, sigma, U0, ctx)
    if info.long_time_rate == 0:
        info.long_time_rate = ctx.convert(0)      # +0, whatever the direction
    U, rate, strain = evaluate_segments(segs, t, ctx)
    _no_silent_nan(ctx, U=U, strain_rate=rate, strain=strain)
    return CreepResult(t, U, rate, strain, info.yield_time, info.onset_time, info.long_time_rate,
                       _eta_eff(ctx, sigma, info.long_time_rate), ctx)


def _no_silent_nan(ctx, **arrays):
    """Raise NoConvergence instead of returning a NaN (a case the segment solvers did not resolve)."""
    for name, a in arrays.items():
        f = np.asarray(ctx.to_float(a), dtype=float)
        if np.isnan(f).any():
            raise NoConvergence(f"creep: {name} could not be resolved at this stress/state (NaN at "
                                f"{int(np.isnan(f).sum())} of {f.size} times); try an mp context (dps=...)")


def yield_time(material: Material, sigma_app, U0=0, ctx=None, dps=None):
    """Time at which |U| reaches U_Y under the constant stress sigma_app (None if never).

    Heaviside from U0 = 0: t_Y = -lambda log(1 - mu U_Y/sigma) = lambda log1p(mu U_Y/(sigma - mu U_Y)).

    >>> from vep_exact import Material, Heaviside
    >>> yield_time(Material(1.0, 1.0, Heaviside(1.0)), 0.5) is None
    True
    """
    _check_material(material)
    ctx = as_context(ctx, dps)
    _, info = creep_segments(material, _check_stress("sigma_app", sigma_app), check_real("U0", U0), ctx)
    return info.yield_time


def long_time_rate(material: Material, sigma_app, U0=0, ctx=None, dps=None):
    """lim_{t->inf} d(eps)/dt under constant stress: (sigma - mu U_Y)/eta above yield, 0 below."""
    _check_material(material)
    ctx = as_context(ctx, dps)
    _, info = creep_segments(material, _check_stress("sigma_app", sigma_app), check_real("U0", U0), ctx)
    return info.long_time_rate if info.long_time_rate != 0 else ctx.convert(0)


def effective_viscosity(material: Material, sigma_app, U0=0, ctx=None, dps=None):
    """eta_eff = sigma_app / rate(t -> inf): inf where the flow stops, eta/(1 - mu U_Y/|sigma|) above.

    >>> from vep_exact import Material, Heaviside
    >>> float(effective_viscosity(Material(1.0, 3.0, Heaviside(1.0)), 4.0))
    4.0
    """
    rate = long_time_rate(material, sigma_app, U0, ctx, dps)
    return _eta_eff(as_context(ctx, dps), sigma_app, rate)
