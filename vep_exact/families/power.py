"""The power-law yield function h(U) = (|U|/U_Y)^n, any real n > 0 (paper eq. ``eq:hpowerlaw``): every closed form of the family."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..context import FLOAT64
from ..errors import InvalidParameter, check_positive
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
    other n: eps(U) = U 2F1(1, 1/n; 1 + 1/n; (U/U_Y)^n) = U_Y phi(U/U_Y), held as
    the Chebyshev representation f0 of :mod:`.power_strain` (the one the
    moduli integrate too); inverted by safeguarded Newton (``ctx.findroot``)
    in s = log(1 - U/U_Y), in which it is well conditioned.
    h > 1 above U_Y, so a state prepared above U_Y relaxes back to U_Y.

    Examples
    --------
    >>> yf = PowerLaw(U_Y=2.0, n=3)
    >>> float(yf.h(1.0))                                  # (1/2)^3
    0.125

    For n = 2, dU/deps = 1 - (U/U_Y)^2: U = U_Y tanh(eps/U_Y) from rest (Table I).

    >>> import math
    >>> abs(float(PowerLaw(1.0, 2).loading(0.0, 3.0)) - math.tanh(3.0)) < 1e-15
    True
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
        return UY * _power_loading(v0 / UY, delta / UY, self.n, ctx)

    def plastic_strain(self, v0, v1, ctx):
        UY = self.U_Y_in(ctx)
        if float(self.n) == 1.0:
            return -UY * ctx.log1p(-(v1 - v0) / (UY - v0))
        if float(self.n) == 2.0:
            # atanh(x1) - atanh(x0) = atanh((x1 - x0)/(1 - x0 x1))
            x0, x1 = v0 / UY, v1 / UY
            return UY * ctx.atanh((x1 - x0) / (1 - x0 * x1))
        x0, x1 = v0 / UY, v1 / UY
        return UY * (_phi(x1, self.n, ctx) - _phi(x0, self.n, ctx))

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

    def dps_limit(self):
        """The most digits the family computes at: n other than 1 and 2 holds its strain in Chebyshev tables
        built to at most :data:`~vep_exact.families.power_strain.MAX_TABLE_DPS` digits; None (no limit) else."""
        from .power_strain import MAX_TABLE_DPS

        return None if float(self.n) in (1.0, 2.0) else MAX_TABLE_DPS

    def thresholds_scaled(self, k):
        """This yield function with U_Y divided by 2**k (h depends on U/U_Y only); see
        :meth:`YieldFunction.thresholds_scaled`."""
        from .base import _thresholds_divided

        return _thresholds_divided(self, k)


# ----------------------------------------------------------------------------
# power law, general n, below saturation (x = U/U_Y < 1): eps/U_Y = phi(x) = int_0^x dt / (1 - t^n),
# the f0 of the Chebyshev representation in power_strain (the one the moduli integrate too), in the
# variable s = log(1 - x); d phi/ds = -w/v with w = e^s = 1 - x, v = 1 - x^n.
# ----------------------------------------------------------------------------

def _strain_table(n, ctx):
    from .power_strain import power_strain

    return power_strain(n, ctx)


def _phi(x, n, ctx):
    """phi(x) = int_0^x dt/(1 - t^n) for 0 <= x < 1 (eq. ``gamma_(U)`` in units of U_Y); n as given."""
    return _strain_table(n, ctx).evaluate_x(0, x)[0]


def _power_loading_below(x0, d, n, ctx):
    """x < 1 after a loading strain d from x0 < 1: phi(x) = phi(x0) + d solved for s = log(1 - x).

    |d phi/ds| = w/v lies between min(1, 1/n) and max(1, 1/n), so s = -P max(1, n) brackets the root;
    the start is the logarithmic asymptote phi = b (y - psi(b) - gamma_E), y = -log(1 - x^n) (DLMF 15.8.10)
    for large P, x = min(P, 2^-b) below."""
    table = _strain_table(n, ctx)
    nc = ctx.convert(n)
    b = 1 / nc
    P = d if not np.any(np.asarray(x0 != 0, dtype=bool)) else table.evaluate_x(0, x0)[0] + d  # phi(0) = 0
    last = {}

    def g(s):
        f, w, _, v = table.evaluate(0, s)
        last["s"], last["w"], last["v"] = s, w, v
        return P - f

    def dg(s):
        if last.get("s") is not s:
            g(s)
        w, v = last["w"], last["v"]
        # w/v -> 1/n where both underflow (s below -745 in float64)
        return ctx.where(v > 0, w / ctx.where(v > 0, v, 1 + 0 * v), b + 0 * v)

    y0 = P / b + ctx.digamma(b + 0 * P) + ctx.euler
    far = y0 > 2 * ctx.ln2
    # s = log(1 - (1 - e^-y)^b), = log(b) - y + O(e^-y) for y > 40
    deep = y0 > 40
    yf = ctx.where(far & ~deep, y0, 1 + 0 * y0)
    s_far = ctx.where(deep, ctx.log(b + 0 * y0) - y0, ctx.log(-ctx.expm1(b * ctx.log1p(-ctx.exp(-yf)))))
    x_near = ctx.where(P < table.x_h, P, table.x_h + 0 * P)
    s0 = ctx.where(far, s_far, ctx.log1p(-x_near))
    lo = -P * (nc if float(n) > 1 else 1)
    s = ctx.findroot(g, lo, 0 * P, df=dg, x0=s0, increasing=True, what=f"power-law loading (n={n})")
    x = -ctx.expm1(s)
    # below z = x^n = 1/2 the variable s carries x only to a few ulp (dx/x = (1 - x)/x ds): one Newton step
    # in x itself, d phi/dx = 1/(1 - x^n), gives x to the rounding of phi there (phi = x F(z), F = 1 + z H:
    # well conditioned); above, s keeps 1 - x to full accuracy and x is left as it is
    inA = np.asarray(x < table.x_h, dtype=bool)
    if np.any(inA):
        xA = ctx.where(inA, x, 0 * x)
        fA = table.evaluate_x(0, xA)[0]
        x = ctx.where(inA, xA + (P - fA) * (1 - ctx.power(xA, nc)), x)
    return x


def _power_loading(x0, d, n, ctx):
    """x after a loading strain d (units of U_Y) from x0, h = x^n, general n (as given)."""
    x0 = ctx.array(x0)
    d = ctx.array(d)
    above = x0 > 1
    if np.any(np.asarray(above, dtype=bool)):
        xa = _power_loading_above(ctx.where(above, x0, 2 + 0 * x0), ctx.where(above, d, 0 * d), ctx.convert(n), ctx)
    else:
        xa = x0
    at_sat = x0 == 1
    xb0 = ctx.where(above | at_sat, 0 * x0, x0)
    xb = _power_loading_below(xb0, ctx.where(above | at_sat, 0 * d, d), n, ctx)
    return ctx.where(above, xa, ctx.where(at_sat, x0, xb))


# ----------------------------------------------------------------------------
# power law above saturation (x = U/U_Y > 1, h > 1, U relaxes to U_Y): with r = 1/x, z = r^n < 1 and
# c = 1 - 1/n the strain is (1/n) int t^(c-1)/(1-t) dt in z.  power_strain represents phi below
# saturation only, so this branch keeps its own series (I in z <= 1/2) and the logarithmic form with
# T(c, v) above.
# ----------------------------------------------------------------------------

_GL_NODES = 24


def _T(c, v, ctx):
    """T(c, v) = int_0^v ((1-s)^(c-1) - 1)/s ds for 0 <= v <= 1/2 (smooth integrand)."""
    if not ctx.is_mp:
        # float64: one vectorised Gauss-Legendre pass over every point (the series below would loop
        # ~50 times); mp: the series, whose terms (1-c)_j/(j! j) v^j are all >= 0 for c <= 1
        s, w = ctx.gauss_legendre(_GL_NODES)
        v = np.asarray(v, dtype=float)
        sv = v[..., None] * s
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.expm1((c - 1.0) * np.log1p(-sv)) / sv
        f = np.where(sv == 0, 1.0 - c, f)
        return v * np.sum(w * f, axis=-1)
    v = ctx.array(v)
    # t_j = (1-c)_j v^j / (j! j), j >= 1: t_{j+1}/t_j = (j - c + 1) v j / (j + 1)^2
    return ctx.series_sum((1 - c) * v, lambda k: (k + 2 - c) * v * (k + 1) / ((k + 2) * (k + 2)),
                          what="T series")


def _I_series(c, z, ctx):
    """I(c, z) = int_0^z t^(c-1)/(1-t) dt = z^c sum_k z^k/(k+c), for c > 0 and 0 <= z <= 1/2."""
    z = ctx.array(z)
    total = ctx.series_sum(1 / c + 0 * z, lambda k: z * (k + c) / (k + 1 + c), what="power-law series")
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
    ln2 = ctx.ln2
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
    what = "power-law relaxation from above U_Y"
    # region A: I(c, z) = targetA in [z0, 1/2], I' = z^(c-1)/(1-z)
    loA = ctx.where(inA, z0, 0.25 + 0 * z0)
    z = ctx.findroot(lambda z: ctx.where(inA, _I_series(c, z, ctx) - targetA, 0 * z), loA, half,
                     df=lambda z: ctx.exp((c - 1) * ctx.log(z)) / (1 - z), x0=loA, what=what)
    xA = ctx.exp(-b * ctx.log(z))
    # region B: y >= log 2, K(y) = y - T(c, e^-y) = targetB, K' = (1 - e^-y)^(c-1); T(c, e^-y) lies
    # between 0 and T(c, 1/2), so y = targetB + T(c, 1/2) bounds the root
    y0 = ctx.where(inA, 1 + 0 * z0, ctx.where(targetB > ln2, targetB, ln2 + 0 * z0))
    hiB = ctx.where(inA, 1 + 0 * z0, y0 + ctx.fabs(_T(c, half, ctx)) + 1)
    loB = ctx.where(inA, 1 + 0 * z0, ln2 + 0 * z0)
    y = ctx.findroot(lambda y: ctx.where(inA, 0 * y, y - _T(c, ctx.exp(-y), ctx) - targetB), loB, hiB,
                     df=lambda y: ctx.exp((c - 1) * ctx.log1p(-ctx.exp(-y))), x0=y0, what=what)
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
        ctx = self.ctx
        # w/v -> 1/n where both underflow (s below -745 in float64)
        ratio = ctx.where(v > 0, w / ctx.where(v > 0, v, 1 + 0 * v), 1 / self.n + 0 * v)
        return -ratio * _s(self.UY)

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
        from ..quadrature import error_number, magnitude

        return (4 * (n_f + 2) * error_number(ctx, ctx.eps) + self.ps.rel_error) * magnitude(ctx, g2)
