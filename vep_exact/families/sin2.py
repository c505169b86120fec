"""The yield function h(U) = sin^2(pi |U| / (2 U_Y)), clipped at 1 beyond U_Y: every closed form of the family."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..context import FLOAT64
from ..errors import check_positive
from .base import YieldFunction

__all__ = ["Sin2"]


@dataclass(frozen=True, slots=True)
class Sin2(YieldFunction):
    """h(U) = sin^2(pi |U| / (2 U_Y)) for |U| <= U_Y, and 1 beyond.

    ``U_Y`` is the saturation yield as defined in the paper (smallest U with
    h = 1).  The paper's Table I writes sin^2(U/U_Y), which saturates at
    (pi/2) U_Y and decreases beyond: use :meth:`from_paper` for that
    parametrisation (see docs/errata.md).  Loading branch from v0:
    tan(k U) = tan(k v0) + k delta with k = pi/(2 U_Y), written as
    U = v0 + atan(k delta / (1 + T0 (T0 + k delta)))/k.

    Examples
    --------
    >>> yf = Sin2(U_Y=1.0)
    >>> round(float(yf.h(0.5)), 15), float(yf.h(2.0))       # sin^2(pi/4), saturated
    (0.5, 1.0)

    From rest dU/deps = cos^2(pi U/(2 U_Y)), so tan(pi U/(2 U_Y)) = pi eps/(2 U_Y):

    >>> import math
    >>> abs(float(yf.loading(0.0, 1.0)) - 2 / math.pi * math.atan(math.pi / 2)) < 1e-14
    True
    """

    U_Y: object = 1.0
    kind = "sin2"
    parameters = ("U_Y",)
    clipped = True
    U_y = 0.0

    def __post_init__(self):
        check_positive("U_Y", self.U_Y)

    def one_minus_h_near_saturation(self, ctx):
        """1 - h = cos^2(k u) = sin^2(k q) at q = U_Y - u, k = pi/(2 U_Y) (Table ``tab:hfunctions``,
        no cancellation as q -> 0);
        see :meth:`YieldFunction.one_minus_h_near_saturation`."""
        k = self._k(ctx)

        def one_minus_h(q, u):
            s = ctx.sin(k * q)
            return s * s

        return one_minus_h

    def h_analytic_at_zero(self) -> bool:
        """sin^2(k U) is analytic at U = 0."""
        return True

    @classmethod
    def from_paper(cls, a):
        """The paper's h = sin^2(U/a) (Table I), clipped at its saturation U_Y = pi a / 2.

        A float or int ``a`` gives the float U_Y; a str, Fraction or Decimal gives U_Y = pi a/2 held
        exactly (:class:`~vep_exact.precision.PiMultiple`), which an mp context reads at its own digits.

        >>> from vep_exact.context import mp
        >>> str(Sin2.from_paper("1").U_Y_in(mp(30)))
        '1.57079632679489661923132169164'
        """
        check_positive("a", a)
        if isinstance(a, (int, float)):
            return cls(math.pi * float(a) / 2)
        from ..precision import PiMultiple, exact

        return cls(PiMultiple(exact(a) / 2))

    def _k(self, ctx):
        return ctx.pi / (2 * self.U_Y_in(ctx))

    def h(self, U, ctx=FLOAT64):
        U = ctx.fabs(self._U(U, ctx))
        s = ctx.sin(self._k(ctx) * ctx.where(U < self.U_Y_in(ctx), U, 0 * U))
        return ctx.where(U < self.U_Y_in(ctx), s * s, 1 + 0 * U)

    def plastic_branch(self, v0, delta, ctx):
        UY = self.U_Y_in(ctx)
        k = self._k(ctx)
        below = v0 < UY
        # tan(k v0) = 1/tan(k (U_Y - v0)): the complement keeps its digits near saturation
        w0 = ctx.where(below, UY - v0, UY + 0 * v0)
        T0 = ctx.cos(k * w0) / ctx.sin(k * w0)
        kd = k * delta
        inc = ctx.atan(kd / (1 + T0 * (T0 + kd))) / k
        return ctx.where(below, v0 + inc, v0)

    def plastic_strain(self, v0, v1, ctx):
        k = self._k(ctx)
        UY = self.U_Y_in(ctx)
        ok = v1 < UY
        v1c = ctx.where(ok, v1, v0)
        # cos(k v) = sin(k (U_Y - v)), accurate near saturation
        val = ctx.sin(k * (v1c - v0)) / (k * ctx.sin(k * (UY - v0)) * ctx.sin(k * (UY - v1c)))
        return ctx.where(ok, val, ctx.where(v1 > v0, ctx.inf + 0 * v0, 0 * v0))

    # ---- oscillating shear: the moduli parametrisation and the asymptotes' laws
    interpolates_moduli = True
    #: Lp ~ 1/(k^2 (U_Y - U)) near saturation: int Lp dU diverges and G'' carries a log(gamma) term
    finite_loss_asymptote = False

    def moduli_parametrisation(self, ctx):
        """Lp = tan(k U)/k = cot(k w)/k in s = log(w/U_Y), w = U_Y - U, k = pi/(2 U_Y) (eq. ``gamma_(U)``), with
        G'' in closed form."""
        return _Sin2Parametrisation(self, ctx)

    def small_amplitude_law(self, ctx):
        """h ~ (k U)^2 near 0 (eq. ``eq:G-low-amplitude``: n = 2, c0 = (pi/(2 U_Y))^2)."""
        return 2, self._k(ctx) ** 2

    def thresholds_scaled(self, k):
        """This yield function with U_Y divided by 2**k (h depends on U/U_Y only); see
        :meth:`YieldFunction.thresholds_scaled`."""
        from .base import _thresholds_divided

        return _thresholds_divided(self, k)


# ---- oscillating shear: the loading branch in the variable s of the cycle and the moduli
from fractions import Fraction  # noqa: E402
from functools import lru_cache  # noqa: E402

import numpy as np  # noqa: E402

from .base import LoadingParametrisation, _c  # noqa: E402


@lru_cache(maxsize=8)
def _tan_series_coeffs(nterms):
    """c_n (n >= 2) of g(y) = y tan y + log cos y - y^2/2 = sum c_n y^(2n), exact Fractions."""
    # Bernoulli numbers B_0..B_{2N} (Akiyama-Tanigawa)
    N = 2 * nterms + 2
    B = []
    a = [Fraction(0)] * (N + 1)
    for m in range(N + 1):
        a[m] = Fraction(1, m + 1)
        for j in range(m, 0, -1):
            a[j - 1] = j * (a[j - 1] - a[j])
        B.append(a[0])  # B_1 = +1/2 here, unused
    out = []
    for n in range(1, nterms + 1):
        fact_2n = math.factorial(2 * n)
        c = Fraction(2 ** (2 * n) * (2 ** (2 * n) - 1)) * abs(B[2 * n]) / fact_2n * Fraction(2 * n - 1, 2 * n)
        out.append(c)
    return tuple(out[1:])  # from n = 2


def _tan_series_coeff_mp(m, n):
    """c_n of :func:`_tan_series_coeffs` as an mpf of the mpmath context m: 2^2n (2^2n - 1) |B_2n| (2n - 1)
    / ((2n)! 2n)."""
    return (m.mpf(2) ** (2 * n) * (m.mpf(2) ** (2 * n) - 1) * abs(m.bernoulli(2 * n)) * (2 * n - 1)
            / (m.factorial(2 * n) * (2 * n)))



class _Sin2Parametrisation(LoadingParametrisation):
    """h = sin^2(k U), k = pi/(2 U_Y): Lp = tan(k U)/k = cot(k w)/k."""

    def __init__(self, yf, ctx):
        super().__init__(yf, ctx)
        self.k = _c(ctx.pi / (2 * yf.U_Y_in(ctx)), ctx)

    def _cot(self, s, M):
        w = self.UY * M.exp(s)
        U = -self.UY * M.expm1(s)
        if M is self.ctx:
            return self.ctx.where(U <= w, M.tan(self.k * U), 1 / M.tan(self.k * w))
        return M.tan(self.k * U) if U <= w else 1 / M.tan(self.k * w)

    def Lp(self, s, M):
        return self._cot(s, M) / self.k

    def dLp(self, sm, s, M):
        k = self.k
        w = self.UY * M.exp(s)
        wm = self.UY * M.exp(sm)
        dw = -w * M.expm1(sm - s)
        return M.sin(k * dw) / (k * M.sin(k * wm) * M.sin(k * w))

    def dLp_ds(self, s, M):
        w = self.UY * M.exp(s)
        sw = M.sin(self.k * w)
        return -(w / sw) / sw  # not w/sw^2: sw^2 underflows float64 deep in saturation

    def DE(self, smm, Lpm, Umm, s):
        """The G' integrand's factors with one exp, two expm1, one tan and two sin per node."""
        ctx = self.ctx
        k = self.k
        w = self.UY * ctx.exp(s)
        U = -self.UY * ctx.expm1(s)
        near = np.asarray(U <= w, dtype=bool)
        tq = ctx.tan(ctx.where(near, k * U, k * w))
        L = ctx.where(near, tq, 1 / tq) / k  # tan(kU)/k = cot(kw)/k, from the smaller angle
        skw = ctx.sin(k * w)
        swm = ctx.sin(k * (self.UY * ctx.exp(smm)))  # per amplitude
        dw = -w * ctx.expm1(smm - s)
        # (sin(k dw)/sin(k w))/(k sin(k w_m)): both sines are ~ w_m deep in saturation, whose product
        # underflows float64 (U_Y/gamma < 1e-154)
        D = ctx.sin(k * dw) / skw / (k * swm)
        return D, Umm + L, w

    def r(self, s, M):
        w = self.UY * M.exp(s)
        ct = self._cot(s, M)
        return w * ct * ct

    def guess(self, c, ctx):
        big = c > 2 * self.UY
        cs = ctx.where(big, 0 * c, c)
        small_guess = ctx.log1p(-cs / (2 * self.UY) * 0.999)
        cb = ctx.where(big, c, 3 * self.UY + 0 * c)
        big_guess = -ctx.log((cb - self.UY) * self.k * self.k * self.UY)
        return ctx.where(big, big_guess, small_guess)

    def G2(self, sm, ctx):
        k = self.k
        Um = self.U(sm, ctx)
        y = k * Um
        small = y < 0.5
        ys = ctx.where(small, y, 0 * y)
        y2 = ys * ys
        nterms = 30 if not ctx.is_mp else int(ctx.dps * 1.1) + 10
        # float64: 30 exact Fractions; mp: the same c_n from mpmath's Bernoulli numbers, term by term
        # (the exact recurrence costs O(nterms^2) big Fractions: seconds at 300 digits)
        coeffs = _tan_series_coeffs(nterms) if not ctx.is_mp else (_tan_series_coeff_mp(ctx.mp, n)
                                                                     for n in range(2, nterms + 1))
        total = 0 * ys
        p = y2 * y2
        # a power series with tabulated coefficients (not a ratio of consecutive terms): summed here
        for c in coeffs:
            cc = (c.numerator / c.denominator) if not ctx.is_mp else c
            term = cc * p
            total = total + term
            p = p * y2
            if np.all(np.asarray(ctx.fabs(term) <= ctx.eps * 0.0625 * ctx.fabs(total) + (total == 0), dtype=bool)):
                break
        yb = ctx.where(small, 1 + 0 * y, y)
        smb = ctx.where(small, 0 * sm - 1, sm)
        wmb = self.UY * ctx.exp(smb)
        big = yb * self._cot(smb, ctx) + ctx.log(ctx.sin(k * wmb)) - yb * yb / 2
        return ctx.where(small, total, big) / (k * k)

