"""The power-law yield function h(U) = (|U|/U_Y)^n, any real n > 0 (paper eq. ``eq:hpowerlaw``): every closed form of the family."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..context import FLOAT64
from ..errors import InvalidParameter, NoConvergence, check_positive
from .base import YieldFunction

__all__ = ["PowerLaw"]


# ---- stress-controlled scenes: the creep segment of the quadratic power law
def power2_creep_plastic(fr, ctx):
    """Plastic creep segment of h = (u/U_Y)^2 in the loading frame ``fr``.

    Partial fractions: 1/((s-U)(U_Y-U)(U_Y+U)) = (1/2U_Y) 1/((s-U)(U_Y-U)) + gamma [1/(s-U) + 1/(U_Y+U)],
    gamma = 1/(2 U_Y (s + U_Y)), so t/lambda = (U_Y/2) kappa + gamma U_Y^2 [log terms] with the kappa of
    the linear h (:meth:`~vep_exact.stress_segments.LoadingFrame.kappa_inverse`); solved by safeguarded
    Newton in kappa (paper, section "Creep under constant applied stress", eq. ``eq:hpowerlaw`` with n = 2).
    """
    Y, sp, mu, eta = fr.Y, fr.sp, fr.mu, fr.eta
    half = Y / 2
    cY = Y / (2 * (sp + Y))          # gamma * U_Y^2

    def extra(w, delta, k):
        return fr.log1p_delta_over(fr.c1, w, delta, k) + ctx.log1p(delta / (Y + fr.v0))

    def solve(t):
        T = fr.tau(t) * mu / eta        # t / lambda
        last = {}                        # w, Delta at the last kappa of F, which findroot passes on to dF

        def F(k):
            w, delta = last["wd"] = fr.kappa_inverse(k)
            last["k"] = k
            return half * k + cY * extra(w, delta, k) - T

        def dF(k):
            w, delta = last["wd"] if last.get("k") is k else fr.kappa_inverse(k)
            u = fr.v0 + delta
            a1 = (w + fr.g) if fr.c1 == 0 else w * (w + fr.g) / (fr.c1 + w)   # w(w+g)/(c1+w), no 0*inf
            return half + cY * (a1 + w * (w + fr.g) / (Y + u))

        hi = T / half
        k = ctx.findroot(F, 0 * T, hi, df=dF, x0=hi, increasing=True,
                         what="power-law (n=2) creep: Newton in kappa")
        w, delta = fr.kappa_inverse(k)
        strain = half * (ctx.log1p(delta / (Y + fr.v0)) + fr.log1p_delta_over(fr.c2, w, delta, k))
        return w, delta, strain

    return fr.segment(solve)


@dataclass(frozen=True, slots=True)
class PowerLaw(YieldFunction):
    """Power-law yield function h(U) = (|U|/U_Y)^n, any real n > 0 (eq. ``eq:hpowerlaw``); U_y = 0.

    n = 1: U = U_Y - (U_Y - v0) exp(-delta/U_Y).
    n = 2: U = U_Y tanh(delta/U_Y + artanh(v0/U_Y)), by the addition theorem.
    other n: eps(U) = U 2F1(1, 1/n; 1 + 1/n; (U/U_Y)^n), evaluated by its
    power series for (U/U_Y)^n <= 1/2 and by the logarithmic form at z -> 1
    (with digamma and a smooth remainder integral) above; inverted by
    Newton's method in a variable in which it is well conditioned.
    h > 1 above U_Y, so a state prepared above U_Y relaxes back to U_Y.
    """

    U_Y: object = 1.0
    n: object = 2.0
    kind = "power"
    parameters = ("U_Y", "n")
    clipped = False
    U_y = 0.0

    def __post_init__(self):
        check_positive("U_Y", self.U_Y)
        n = check_positive("n", self.n)
        if n > 1e6:
            raise InvalidParameter(f"n={self.n!r} must be <= 1e6 (use Heaviside for the limit n -> inf)")

    def creep_plastic_segment(self, fr, ctx):
        """Plastic creep segment (eq. ``eq-evol-u-smooth`` with eq. ``eq:hpowerlaw``): closed forms for n = 1
        (the linear h with U_y = 0) and n = 2
        (:func:`power2_creep_plastic`), the generic quadrature otherwise; see
        :meth:`YieldFunction.creep_plastic_segment`."""
        if float(self.n) == 1.0:
            from .linear import linear_creep_plastic

            return linear_creep_plastic(fr, self.U_Y_in(ctx))
        if float(self.n) == 2.0:
            return power2_creep_plastic(fr, ctx)
        return YieldFunction.creep_plastic_segment(self, fr, ctx)

    def creep_above_saturation(self, w0, gp, d, mu, eta, t0, ctx):
        """Relaxation back to U_Y under creep: closed form for n = 1 (the linear h with U_y = 0), None otherwise."""
        if float(self.n) != 1.0:
            return None
        from .linear import linear_creep_above_saturation

        Y = self.U_Y_in(ctx)
        return linear_creep_above_saturation(w0, gp, Y, Y, d, mu, eta, t0, ctx)

    def one_minus_h_near_saturation(self, ctx):
        """1 - h of eq. ``eq:hpowerlaw``: -expm1(n log1p(-q/U_Y)) for q = U_Y - u < U_Y/2 (no cancellation as q -> 0),
        1 - (u/U_Y)^n further down; see :meth:`YieldFunction.one_minus_h_near_saturation`."""
        Y, n = self.U_Y_in(ctx), self._n(ctx)

        def one_minus_h(q, u):
            if np.ndim(q) == 0 and np.ndim(u) == 0:   # one point: only the form that applies
                return -ctx.expm1(n * ctx.log1p(-q / Y)) if q < Y / 2 else 1 - ctx.power(u / Y, n)
            near = q < Y / 2
            qn = ctx.where(near, q, 0 * q)
            un = ctx.where(near, Y / 2 + 0 * u, u)
            return ctx.where(near, -ctx.expm1(n * ctx.log1p(-qn / Y)), 1 - ctx.power(un / Y, n))

        return one_minus_h

    def h_analytic_at_zero(self) -> bool:
        """(U/U_Y)^n is analytic at U = 0 for an integer n only."""
        return float(self.n).is_integer()

    def loading_h_function(self, ctx):
        """(u/U_Y)^n (eq. ``eq:hpowerlaw``) on the loading branch; in mp for an integer n only (analytic there), see
        :meth:`YieldFunction.loading_h_function`."""
        if not ctx.is_mp:
            return YieldFunction.loading_h_function(self, ctx)
        if not float(self.n).is_integer():
            return None
        Y, ni = self.U_Y_in(ctx), int(self.n)
        return lambda u: (u / Y) ** ni

    @property
    def closed_form_inverse(self):  # type: ignore[override]
        return float(self.n) in (1.0, 2.0)

    def _n(self, ctx):
        return ctx.convert(self.n)

    def h(self, U, ctx=FLOAT64):
        U = ctx.fabs(self._U(U, ctx))
        x = U / self.U_Y_in(ctx)
        return ctx.power(x, self._n(ctx))

    # ---- plastic branch
    def plastic_branch(self, v0, delta, ctx):
        UY = self.U_Y_in(ctx)
        if float(self.n) == 1.0:
            return v0 - (UY - v0) * ctx.expm1(-delta / UY)
        if float(self.n) == 2.0:
            t = ctx.tanh(delta / UY)
            x0 = v0 / UY
            return UY * (t + x0) / (1 + t * x0)
        return UY * _power_loading(v0 / UY, delta / UY, self._n(ctx), ctx)

    def plastic_strain(self, v0, v1, ctx):
        UY = self.U_Y_in(ctx)
        if float(self.n) == 1.0:
            return -UY * ctx.log1p(-(v1 - v0) / (UY - v0))
        if float(self.n) == 2.0:
            # atanh(x1) - atanh(x0) = atanh((x1 - x0)/(1 - x0 x1))
            x0, x1 = v0 / UY, v1 / UY
            return UY * ctx.atanh((x1 - x0) / (1 - x0 * x1))
        n = self._n(ctx)
        x0, x1 = v0 / UY, v1 / UY
        return UY * (_phi(x1, n, ctx) - _phi(x0, n, ctx))

    # ---- oscillating shear: the moduli parametrisation and the small-amplitude law
    interpolates_moduli = True

    def moduli_parametrisation(self, ctx):
        """Lp in s = log(1 - U/U_Y) (eq. ``gamma_(U)``): n = 1 as the linear law with U_y = 0, n = 2 as
        U_Y atanh(U/U_Y), any other n through the Chebyshev tables of phi and of the loss integral
        (:mod:`vep_exact.families.power_strain`); G'' is a closed form in s_m for every n."""
        if float(self.n) == 1.0:
            from .linear import _LinearParametrisation

            return _LinearParametrisation(self, ctx)
        if float(self.n) == 2.0:
            return _Power2Parametrisation(self, ctx)
        return _PowerNParametrisation(self, ctx)

    def small_amplitude_law(self, ctx):
        """h = (|U|/U_Y)^n (eq. ``eq:G-low-amplitude``: c0 = U_Y^-n)."""
        return self._n(ctx), 1 / self.U_Y_in(ctx) ** self._n(ctx)


# ----------------------------------------------------------------------------
# power law, general n: eps/U_Y = phi(x) = int_0^x dt / (1 - t^n), x = U/U_Y < 1
#
#   z = x^n, b = 1/n.
#   z <= 1/2 :  phi = x sum_k z^k / (1 + n k)                       (series A)
#   z >  1/2 :  phi = b [ -log(1-z) - psi(b) - gamma - T(b, 1-z) ]     (form B)
#               T(c, v) = int_0^v ((1-s)^(c-1) - 1)/s ds, smooth on [0, 1/2]
# (form B is the logarithmic case of 2F1(1, b; 1+b; z) at z -> 1, DLMF 15.8.10.)
# ----------------------------------------------------------------------------

_GL_NODES = 24


def _series_A(x, z, n, ctx):
    total = ctx.zeros_like(z) + 1
    term = total
    zk = total
    k = 0
    while True:
        k += 1
        zk = zk * z
        term = zk / (1 + n * k)
        total = total + term
        if np.all(np.asarray(ctx.fabs(term) <= ctx.eps * 0.25 * ctx.fabs(total), dtype=bool)):
            break
        if k > 10000:
            raise NoConvergence("power-law series did not converge")
    return x * total


def _T(c, v, ctx):
    """T(c, v) = int_0^v ((1-s)^(c-1) - 1)/s ds for 0 <= v <= 1/2 (smooth integrand)."""
    if not ctx.is_mp:
        s, w = ctx.gauss_legendre(_GL_NODES)
        v = np.asarray(v, dtype=float)
        sv = v[..., None] * s
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.expm1((c - 1.0) * np.log1p(-sv)) / sv
        f = np.where(sv == 0, 1.0 - c, f)
        return v * np.sum(w * f, axis=-1)
    # mp: T(c, v) = sum_{j>=1} (1-c)_j / (j! j) v^j; every term >= 0 for c <= 1 (no cancellation)
    # (for c > 1 the terms alternate; callers then work with guard digits, see _phi_B)
    v = ctx.array(v)
    coef = ctx.zeros_like(v) + 1
    total = ctx.zeros_like(v)
    vj = ctx.zeros_like(v) + 1
    j = 0
    while True:
        j += 1
        coef = coef * (j - c) / j
        vj = vj * v
        term = coef * vj / j
        total = total + term
        if np.all(np.asarray(ctx.fabs(term) <= ctx.eps * 0.125 * ctx.fabs(total), dtype=bool)):
            break
        if j > 100000:
            raise NoConvergence("T series did not converge")
    return total


_LN2 = 0.6931471805599453


def _Q(b, y, ctx):
    """Q(y) = int_{ln 2}^{y} (1 - e^-s)^(b-1) ds for b > 1: a positive, smooth integrand.

    float64: composite Gauss-Legendre on panels of width 2 up to min(y, Y*), with
    Y* = 40 + log(b), and the exactly integrable remainder 1 beyond (the neglected
    part is below 1e-17 relative).  mp: mpmath quadrature.
    """
    if ctx.is_mp:
        m = ctx.mp
        bm = m.mpf(b)
        ln2 = m.log(2)
        one = lambda yy: m.quad(lambda s: m.exp((bm - 1) * m.log1p(-m.exp(-s))), [ln2, yy]) if yy > ln2 else m.zero  # noqa: E731
        return np.frompyfunc(one, 1, 1)(y)
    y = np.asarray(y, dtype=float)
    ystar = 40.0 + math.log(float(b))
    top = np.minimum(y, ystar)
    s, w = ctx.gauss_legendre(16)
    total = np.zeros_like(y)
    edges = np.arange(_LN2, ystar + 2.0, 2.0)
    for a0 in edges:
        a1 = np.minimum(a0 + 2.0, top)
        width = np.maximum(a1 - a0, 0.0)
        if not np.any(width > 0):
            break
        nodes = a0 + width[..., None] * s
        g = np.exp((float(b) - 1.0) * np.log1p(-np.exp(-nodes)))
        total = total + width * np.sum(w * g, axis=-1)
    return total + np.maximum(y - ystar, 0.0)


def _guard_bits(b):
    """Bits lost to cancellation in form B when b = 1/n > 1 (terms ~ 2^b, 1.5^b)."""
    return int(1.6 * float(b)) + 32


def _phi_B(y, v, b, n, ctx):
    """phi in region B (z > 1/2) from y = -log(1-z) and v = 1 - z.

    For b <= 1 every term of b [y - psi(b) - gamma - T(b, v)] is of the size of
    the result.  For b > 1 they cancel: float64 then integrates the positive
    form phi(x_h) + b Q(y) instead; mp keeps the form B with guard digits.
    """
    if float(b) > 1:
        if ctx.is_mp:
            with ctx.mp.extraprec(_guard_bits(b)):
                vg = ctx.exp(-y)  # v consistent with y at the guard precision
                val = b * (y - ctx.digamma(b + 0 * vg) - ctx.mp.euler - _T(b, vg, ctx))
            return val * 1
        x_h = ctx.exp(-b * ctx.log(2 + 0 * v))
        return _series_A(x_h, 0.5 + 0 * v, n, ctx) + b * _Q(b, y, ctx)
    return b * (y - ctx.digamma(b + 0 * v) - ctx.euler - _T(b, v, ctx))


def _phi(x, n, ctx):
    """phi(x) = int_0^x dt/(1 - t^n) for 0 <= x < 1 (see the comment above)."""
    x = ctx.array(x)
    b = 1 / n
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = ctx.where(x > 0, x, 1 + 0 * x)
        lnz = n * ctx.log(xs)
        z = ctx.where(x > 0, ctx.exp(lnz), 0 * x)
    inA = z <= 0.5
    zA = ctx.where(inA, z, 0 * z)
    a = _series_A(x, zA, n, ctx)
    if ctx.is_mp and float(b) > 1:
        with ctx.mp.extraprec(_guard_bits(b)):  # y and v to the guard digits form B needs
            lnzg = n * ctx.log(xs)
            v = ctx.where(inA, 0.5 + 0 * z, -ctx.expm1(lnzg))
            bform = _phi_B(-ctx.log(v), v, b, n, ctx)
            bform = bform * 1
    else:
        v = ctx.where(inA, 0.5 + 0 * z, -ctx.expm1(lnz))  # 1 - z
        bform = _phi_B(-ctx.log(v), v, b, n, ctx)
    return ctx.where(inA, a, bform)


def _power_loading(x0, d, n, ctx):
    """x after a loading strain d (units of U_Y) from x0, h = x^n, general n."""
    x0 = ctx.array(x0)
    d = ctx.array(d)
    above = x0 > 1
    if np.any(np.asarray(above, dtype=bool)):
        xa = _power_loading_above(ctx.where(above, x0, 2 + 0 * x0), ctx.where(above, d, 0 * d), n, ctx)
    else:
        xa = x0
    at_sat = x0 == 1
    xb0 = ctx.where(above | at_sat, 0 * x0, x0)
    xb = _power_loading_below(xb0, ctx.where(above | at_sat, 0 * d, d), n, ctx)
    return ctx.where(above, xa, ctx.where(at_sat, x0, xb))


def _power_loading_below(x0, d, n, ctx):
    b = 1 / n
    P = _phi(x0, n, ctx) + d
    half = ctx.convert(0.5)
    x_h = ctx.exp(-b * ctx.log(2 + 0 * half))
    P_h = _phi(x_h, n, ctx)
    inA = P <= P_h
    tol = 64 * ctx.eps  # Newton is quadratic: the last step leaves an error far below tol
    # region A: Newton in x on phi(x) = P, from the right of the root (phi convex)
    x = ctx.where(inA, ctx.where(P < x_h, P, x_h + 0 * P), x_h + 0 * P)
    for it in range(100):
        zA = ctx.where(x > 0, ctx.exp(n * ctx.log(ctx.where(x > 0, x, 1 + 0 * x))), 0 * x)
        f = _series_A(x, ctx.where(inA, zA, 0 * zA), n, ctx) - P
        dx = ctx.where(inA & (x > 0), f * (1 - zA), 0 * x)
        x = x - dx
        if np.all(np.asarray(ctx.fabs(dx) <= tol * ctx.fabs(x), dtype=bool)):
            break
    else:
        raise NoConvergence(f"power-law loading (n={n}) did not converge (region A)")
    xA = x
    # region B: Newton in y = -log(1 - z) on phi_B(y) = P
    psi_b = ctx.digamma(b + 0 * P)
    y = P / b + psi_b + ctx.euler
    y = ctx.where(inA, 2 + 0 * y, ctx.where(y > 0.6931471805599453, y, 0.6931471805599453 + 0 * y))
    for it in range(100):
        v = ctx.exp(-y)  # 1 - z
        vv = ctx.where(inA, 0.5 + 0 * v, v)
        g = _phi_B(ctx.where(inA, _LN2 + 0 * y, y), vv, b, n, ctx) - P
        dg = b * ctx.exp((b - 1) * ctx.log1p(-v))
        dy = ctx.where(inA, 0 * y, g / dg)
        y = y - dy
        y = ctx.where(y > 0.6931471805599453, y, 0.6931471805599453 + 0 * y)
        # stop when the relative change of x = (1 - e^-y)^b is below tol
        if np.all(np.asarray(ctx.fabs(dy) * b * v <= tol * (1 - v), dtype=bool)):
            break
    else:
        raise NoConvergence(f"power-law loading (n={n}) did not converge (region B)")
    xB = ctx.exp(b * ctx.log1p(-ctx.exp(-y)))
    return ctx.where(inA, xA, xB)


def _I_series(c, z, ctx):
    """I(c, z) = int_0^z t^(c-1)/(1-t) dt = z^c sum_k z^k/(k+c), for c > 0 and 0 <= z <= 1/2."""
    total = ctx.zeros_like(z)
    zk = ctx.zeros_like(z) + 1
    k = 0
    while True:
        term = zk / (k + c)
        total = total + term
        if np.all(np.asarray(ctx.fabs(term) <= ctx.eps * 0.125 * ctx.fabs(total), dtype=bool)):
            break
        zk = zk * z
        k += 1
        if k > 10000:
            raise NoConvergence("series did not converge")
    with np.errstate(divide="ignore"):
        zc = ctx.where(z > 0, ctx.exp(c * ctx.log(ctx.where(z > 0, z, 1 + 0 * z))), 0 * z)
    return zc * total


def _power_loading_above(x0, d, n, ctx):
    """x after loading d from x0 > 1 (h = x^n > 1, x decreases towards 1).

    With r = 1/x, z = r^n and c = 1 - 1/n: d = (1/n) int_{z0}^{z} t^(c-1)/(1-t) dt.
    z <= 1/2 (needs c > 0, i.e. n > 1): I(c, z) by its series, Newton in z;
    z > 1/2: I(c, z) + psi(c) + gamma = y - T(c, e^-y), y = -log(1-z), Newton in y.
    """
    b = 1 / n
    c = 1 - b
    z0 = ctx.exp(-n * ctx.log(x0))
    startA = z0 < 0.5
    if np.any(np.asarray(startA, dtype=bool)) and float(c) <= 0:
        raise InvalidParameter(
            "a power-law state above 2**(1/n) U_Y with n <= 1 is outside the supported range")
    half = 0.5 + 0 * z0
    if float(c) > 0:
        I0 = ctx.where(startA, _I_series(c, ctx.where(startA, z0, half), ctx), 0 * z0)
        I_h = _I_series(c, half, ctx)
        const = ctx.digamma(c + 0 * z0) + ctx.euler
    else:
        I0 = I_h = const = 0 * z0
    targetA = I0 + d / b
    inA = startA & (targetA <= I_h)
    # K-form target for region B
    vB0 = ctx.where(startA, half, 1 - z0)
    KB0 = -ctx.log(vB0) - _T(c, vB0, ctx)
    targetB = ctx.where(startA, targetA + const, KB0 + d / b)
    tol = 64 * ctx.eps
    # region A: Newton in z on I(c, z) = targetA, bracketed in [z0, 1/2]
    lo, hi = ctx.where(inA, z0, 0.25 + 0 * z0), half
    z = lo
    for it in range(200):
        f = ctx.where(inA, _I_series(c, z, ctx) - targetA, 0 * z)
        df = ctx.exp((c - 1) * ctx.log(z)) / (1 - z)
        lo = ctx.where(f < 0, z, lo)
        hi = ctx.where(f > 0, z, hi)
        zn = z - f / df
        zn = ctx.where((zn < lo) | (zn > hi), (lo + hi) / 2, zn)
        done = ctx.fabs(zn - z) <= tol * zn
        z = zn
        if np.all(np.asarray(done, dtype=bool)):
            break
    else:
        raise NoConvergence("power-law relaxation from above U_Y did not converge")
    xA = ctx.exp(-b * ctx.log(z))
    # region B: y >= log 2, y - T(c, e^-y) = targetB
    y = ctx.where(inA, 1 + 0 * z0, ctx.where(targetB > _LN2, targetB, _LN2 + 0 * z0))
    for it in range(200):
        v = ctx.exp(-y)
        g = ctx.where(inA, 0 * y, y - _T(c, v, ctx) - targetB)
        dg = ctx.exp((c - 1) * ctx.log1p(-v))
        dy = g / dg
        y = y - dy
        y = ctx.where(y > _LN2, y, _LN2 + 0 * y)
        if np.all(np.asarray(ctx.fabs(dy) * b * v <= tol * (1 - v), dtype=bool)):
            break
    else:
        raise NoConvergence("power-law relaxation from above U_Y did not converge")
    xB = ctx.exp(-b * ctx.log1p(-ctx.exp(-y)))
    return ctx.where(inA, xA, xB)


# ---- oscillating shear: the loading branch in the variable s of the cycle and the moduli
from functools import lru_cache  # noqa: E402

from .base import LoadingParametrisation, _c, _s  # noqa: E402


class _Power2Parametrisation(LoadingParametrisation):
    """h = (U/U_Y)^2: Lp = U_Y atanh(x) = (U_Y/2)(log1p(x) - s), x = -expm1(s)."""

    def Lp(self, s, M):
        x = -M.expm1(s)
        return self.UY / 2 * (M.log1p(x) - s)

    def dLp(self, sm, s, M):
        x = -M.expm1(s)
        num = -M.exp(s) * M.expm1(sm - s)  # x_m - x = e^s - e^sm
        return self.UY / 2 * ((s - sm) + M.log1p(num / (1 + x)))

    def dLp_ds(self, s, M):
        return -self.UY / (2 - M.exp(s))

    def r(self, s, M):
        x = -M.expm1(s)
        return self.UY * x * x / (1 + x)

    def guess(self, c, ctx):
        big = c > self.UY
        cs = ctx.where(big, 0 * c, c)
        small_guess = ctx.log1p(-cs / (2 * self.UY))
        cb = ctx.where(big, c, 2 * self.UY + 0 * c)
        big_guess = ctx.log(2 + 0 * c) + 2 * (self.UY - cb) / self.UY
        return ctx.where(big, big_guess, small_guess)

    def G2(self, sm, ctx):
        # (U_Y^2/2) [-log(1 - z) - z], z = x_m^2, 1 - z = e^s (2 - e^s)
        x = -ctx.expm1(sm)
        z = x * x
        small = z < 0.5
        zs = ctx.where(small, z, 0 * z)
        ser = ctx.series_sum(zs * zs / 2, lambda j: zs * (j + 2) / (j + 3), what="the power-law loss integral")
        big = -sm - ctx.log1p(x) - z
        return self.UY * self.UY / 2 * ctx.where(small, ser, big)



@lru_cache(maxsize=64)
def _power_law_singularities(n):
    """Singularities of phi(x(s)), x = 1 - e^s, off the real s axis: x^n = 1 on the principal branch, i.e.
    x = e^(i theta_k), theta_k = 2 pi k/n <= pi, s_k = log(1 - e^(i theta_k))
    = log(2 sin(theta_k/2)) + i (theta_k - pi)/2 (and conjugates).  For large n the points with small k crowd
    at Im s = -pi/2: all k <= 64, then k growing by 2 % (a finer set than any panel resolves)."""
    kmax = int(math.floor(n / 2))
    if kmax < 1:
        return np.zeros(0, dtype=complex)
    ks = list(range(1, min(kmax, 64) + 1))
    k = 64.0
    while k * 1.02 < kmax:
        k *= 1.02
        ks.append(int(k))
    ks.append(kmax)
    theta = 2 * math.pi * np.unique(np.array(ks, dtype=float)) / n
    theta = theta[theta <= math.pi]
    s_k = np.log(2 * np.sin(theta / 2)) + 1j * (theta - math.pi) / 2
    return s_k



class _PowerNParametrisation(LoadingParametrisation):
    """h = (U/U_Y)^n, any real n: Lp = U_Y f0(s), f0 = phi(x) = int_0^x dt/(1 - t^n) (eq. gamma_(U)).

    phi and the loss integral int_0^U U' h/(1-h) dU' = U_Y^2 f1 come from the per-(n, context)
    Chebyshev representation of :mod:`vep_exact.families.power_strain` (no series per quadrature node);
    G'' is then a closed form in s_m.  Non-integer n: h is not analytic at U = 0 (s = 0), so the
    G' panels are graded geometrically towards s = 0.
    """

    graded_top = 0.0

    def __init__(self, yf, ctx):
        from .power_strain import power_strain

        super().__init__(yf, ctx)
        self.n = _c(yf._n(ctx), ctx)
        self.ps = power_strain(yf.n, ctx)
        nf = float(yf.n)
        self.graded_top = nf if nf != round(nf) else 0.0
        self.singular_points = _power_law_singularities(nf)

    def Lp(self, s, M):
        return self.ps.f0(s) * _s(self.UY)

    def DE(self, smm, Lpm, Umm, s):
        f, w, z, v = self.ps.evaluate(0, s)
        L = f * _s(self.UY)
        return Lpm - L, Umm + L, w * _s(self.a)

    def dLp_ds(self, s, M):
        f, w, z, v = self.ps.evaluate(0, s)
        return -(w / v) * _s(self.UY)

    def G2(self, sm, ctx):
        return self.ps.f1(sm) * (_s(self.UY) * _s(self.UY))

    def guess(self, c, ctx):
        big = c > self.UY
        cs = ctx.where(big, 0 * c, c)
        return ctx.where(big, -self.n * c / self.UY, ctx.log1p(-cs / (2 * self.UY)))


    def loss_error(self, g2):
        # G'' ~ U_m^(n+2): the rounding of s_m (a few ulp) moves it by ~(n + 2) times as much, and the
        # representation of f1 has its own bound
        ctx = self.ctx
        n_f = float(_s(self.n))
        return (4 * (n_f + 2) * float(ctx.eps) + self.ps.rel_error) * np.abs(np.asarray(ctx.to_float(g2), dtype=float))
