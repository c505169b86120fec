"""The power-law yield function h(U) = (|U|/U_Y)^n, any real n > 0 (paper eq. ``eq:hpowerlaw``): every closed form of the family."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..context import FLOAT64
from ..errors import InvalidParameter, check_positive
from .base import YieldFunction

__all__ = ["PowerLaw"]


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
    return -ctx.expm1(s)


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
