"""The yield functions h(U) and their plastic loading branches.

A yield function interpolates between elastic (h = 0) and fully plastic
(h = 1) behaviour (paper, section "Gradual transition to plasticity",
eq. ``def_h``).  Each one here knows

* ``h(U)``, even in U;
* its plasticity yield ``U_y`` (largest U with h = 0) and saturation yield
  ``U_Y`` (smallest U with h = 1);
* its loading branch: along a monotone strain leg in the direction of U,
  dU/d(eps) = 1 - h(U) (eq. ``eq-evol-u-smooth``), so that

  - ``loading_strain(u0, u1)`` = int_{u0}^{u1} dU / (1 - h(U))   (eq. ``gamma_(U)``)
  - ``loading(u0, delta)``     = the U reached after a loading strain delta >= 0

  both in the frame where loading is towards positive U (u = sign * U >= 0).

The closed forms below are derived in :mod:`vep_exact.symbolic` (tests check
that each one is the sympy solution and that its residual in the governing
equation vanishes); they are written here once, in forms that do not cancel in
float64 (``expm1``, ``log1p``, addition theorems, series).

Conventions: U and the strains are the paper's *scalar* strain (twice the
tensor component epsilon_12 measured by a Couette rheometer); all thresholds
are dimensionless strains.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .context import FLOAT64
from .errors import InvalidParameter, NoConvergence, check_positive, check_real

__all__ = [
    "YieldFunction",
    "Heaviside",
    "Linear",
    "PowerLaw",
    "Sin2",
    "BUILTIN_YIELD_FUNCTIONS",
]


class YieldFunction:
    """Base class: see the module docstring for the interface."""

    #: short name used by the CLI
    kind = "abstract"
    #: whether the loading branch needs no iteration (closed-form inverse)
    closed_form_inverse = True
    #: True when h stays 1 above U_Y (U above saturation stays put under loading);
    #: False when h > 1 there (U relaxes back to U_Y from above)
    clipped = True

    # -- thresholds as numbers of a context
    def U_Y_in(self, ctx):
        return ctx.convert(self.U_Y_value)

    def U_y_in(self, ctx):
        return ctx.convert(self.U_y_value)

    @property
    def U_Y(self) -> float:
        return float(self.U_Y_value)

    @property
    def U_y(self) -> float:
        return float(self.U_y_value)

    @staticmethod
    def _U(U, ctx):
        """U as an array of ctx; NaN raises (h(NaN) would be a silent NaN)."""
        U = ctx.array(U)
        if not ctx.is_mp and np.isnan(U).any():
            raise InvalidParameter(f"U={U!r} must not be NaN")
        return U

    # -- to be provided
    def h(self, U, ctx=FLOAT64):  # pragma: no cover - abstract
        raise NotImplementedError

    def _plastic(self, v0, delta, ctx):  # pragma: no cover - abstract
        """U after a loading strain delta from v0 >= U_y (plastic part of the branch)."""
        raise NotImplementedError

    def _plastic_strain(self, v0, v1, ctx):  # pragma: no cover - abstract
        """int_{v0}^{v1} dU/(1-h) for U_y <= v0 <= v1 (below saturation) or v1 <= v0 (above)."""
        raise NotImplementedError

    # -- shared loading logic: elastic up to U_y, then the plastic branch
    def loading(self, u0, delta, ctx=FLOAT64):
        """U after a loading strain ``delta >= 0`` starting from ``u0 >= 0`` (eq. gamma_(U) inverted)."""
        u0 = ctx.array(u0)
        delta = ctx.array(delta)
        Uy = self.U_y_in(ctx)
        elastic_room = np.maximum(Uy - u0, 0) if not ctx.is_mp else ctx.where(u0 < Uy, Uy - u0, 0 * u0)
        in_elastic = delta <= elastic_room
        v0 = ctx.where(in_elastic, u0, ctx.where(u0 < Uy, Uy + 0 * u0, u0))
        rest = ctx.where(in_elastic, 0 * delta, delta - elastic_room)
        plastic = self._plastic(v0, rest, ctx)
        out = ctx.where(in_elastic, u0 + delta, plastic)
        return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out

    def loading_strain(self, u0, u1, ctx=FLOAT64):
        """Loading strain that takes U from ``u0`` to ``u1`` (0 <= u0 <= u1 < U_Y), eq. gamma_(U)."""
        u0 = ctx.array(u0)
        u1 = ctx.array(u1)
        Uy = self.U_y_in(ctx)
        e0 = ctx.where(u0 < Uy, u0, Uy + 0 * u0)
        e1 = ctx.where(u1 < Uy, u1, Uy + 0 * u1)
        elastic = ctx.where(e1 > e0, e1 - e0, 0 * u0)
        v0 = ctx.where(u0 < Uy, Uy + 0 * u0, u0)
        v1 = ctx.where(u1 < Uy, Uy + 0 * u1, u1)
        out = elastic + self._plastic_strain(v0, v1, ctx)
        return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out

    def hardening_ratio(self, U, ctx=FLOAT64):
        """K/mu = 1/h(U) - 1, the hardening modulus in units of mu (inf where h = 0).

        See :meth:`vep_exact.material.Material.hardening_modulus`; the paper prints
        K = 1/h - 1 without the factor mu (docs/errata.md).
        """
        hv = ctx.array(self.h(U, ctx))
        with np.errstate(divide="ignore"):
            return ctx.where(hv == 0, ctx.inf + 0 * hv, 1 / ctx.where(hv == 0, 1 + 0 * hv, hv) - 1)

    def describe(self) -> str:
        return repr(self)


@dataclass(frozen=True, slots=True)
class Heaviside(YieldFunction):
    """Abrupt transition h(U) = H(|U| - U_Y) (eq. ``eq:hHeaviside``); U_y = U_Y."""

    U_Y_value: object = 1.0
    kind = "heaviside"
    clipped = True

    def __post_init__(self):
        check_positive("U_Y", self.U_Y_value)

    @property
    def U_y_value(self):
        return self.U_Y_value

    def h(self, U, ctx=FLOAT64):
        U = self._U(U, ctx)
        return ctx.where(ctx.fabs(U) >= self.U_Y_in(ctx), 1 + 0 * U, 0 * U)

    def _plastic(self, v0, delta, ctx):
        # at or above U_Y, h = 1: the state does not move under loading
        return v0 + 0 * delta

    def _plastic_strain(self, v0, v1, ctx):
        # the plastic branch of the abrupt transition is the point U = U_Y: going past it takes infinite strain
        return ctx.where(v1 > v0, ctx.inf + 0 * v0, 0 * v0)


@dataclass(frozen=True, slots=True)
class Linear(YieldFunction):
    """Piecewise-linear h between U_y and U_Y (eq. ``h_interpolate``).

    h = 0 for |U| <= U_y and h = (|U| - U_y)/(U_Y - U_y) above; h keeps growing
    past U_Y as printed, so a state prepared above U_Y relaxes back to U_Y.
    Loading branch (eq. ``finite_Um``, corrected, see docs/errata.md):
    U = U_Y - (U_Y - v0) exp(-delta/(U_Y - U_y)) from v0 >= U_y.
    """

    U_Y_value: object = 1.0
    U_y_value: object = 0.0
    kind = "linear"
    clipped = False

    def __post_init__(self):
        UY = check_positive("U_Y", self.U_Y_value)
        Uy = check_positive("U_y", self.U_y_value, allow_zero=True)
        if not Uy < UY:
            raise InvalidParameter(f"U_y={self.U_y_value!r} must be < U_Y={self.U_Y_value!r}")

    def _a(self, ctx):
        return self.U_Y_in(ctx) - self.U_y_in(ctx)

    def h(self, U, ctx=FLOAT64):
        U = ctx.fabs(self._U(U, ctx))
        Uy = self.U_y_in(ctx)
        return ctx.where(U <= Uy, 0 * U, (U - Uy) / self._a(ctx))

    def _plastic(self, v0, delta, ctx):
        UY = self.U_Y_in(ctx)
        return v0 - (UY - v0) * ctx.expm1(-delta / self._a(ctx))

    def _plastic_strain(self, v0, v1, ctx):
        UY = self.U_Y_in(ctx)
        return -self._a(ctx) * ctx.log1p(-(v1 - v0) / (UY - v0))


@dataclass(frozen=True, slots=True)
class Sin2(YieldFunction):
    """h(U) = sin^2(pi |U| / (2 U_Y)) for |U| <= U_Y, and 1 beyond.

    ``U_Y`` is the saturation yield as defined in the paper (smallest U with
    h = 1).  The paper's Table I writes sin^2(U/U_Y), which saturates at
    (pi/2) U_Y and decreases beyond: use :meth:`from_paper` for that
    parametrisation (see docs/errata.md).  Loading branch from v0:
    tan(k U) = tan(k v0) + k delta with k = pi/(2 U_Y), written as
    U = v0 + atan(k delta / (1 + T0 (T0 + k delta)))/k.
    """

    U_Y_value: object = 1.0
    kind = "sin2"
    clipped = True
    U_y_value = 0.0

    def __post_init__(self):
        check_positive("U_Y", self.U_Y_value)

    @classmethod
    def from_paper(cls, a):
        """The paper's h = sin^2(U/a) (Table I), clipped at its saturation U_Y = pi a / 2."""
        check_positive("a", a)
        if isinstance(a, (int, float)):
            return cls(math.pi * float(a) / 2)
        return cls(f"{math.pi * float(a) / 2!r}")

    def _k(self, ctx):
        return ctx.pi / (2 * self.U_Y_in(ctx))

    def h(self, U, ctx=FLOAT64):
        U = ctx.fabs(self._U(U, ctx))
        s = ctx.sin(self._k(ctx) * ctx.where(U < self.U_Y_in(ctx), U, 0 * U))
        return ctx.where(U < self.U_Y_in(ctx), s * s, 1 + 0 * U)

    def _plastic(self, v0, delta, ctx):
        UY = self.U_Y_in(ctx)
        k = self._k(ctx)
        below = v0 < UY
        # tan(k v0) = 1/tan(k (U_Y - v0)): the complement keeps its digits near saturation
        w0 = ctx.where(below, UY - v0, UY + 0 * v0)
        T0 = ctx.cos(k * w0) / ctx.sin(k * w0)
        kd = k * delta
        inc = ctx.atan(kd / (1 + T0 * (T0 + kd))) / k
        return ctx.where(below, v0 + inc, v0)

    def _plastic_strain(self, v0, v1, ctx):
        k = self._k(ctx)
        UY = self.U_Y_in(ctx)
        ok = v1 < UY
        v1c = ctx.where(ok, v1, v0)
        # cos(k v) = sin(k (U_Y - v)), accurate near saturation
        val = ctx.sin(k * (v1c - v0)) / (k * ctx.sin(k * (UY - v0)) * ctx.sin(k * (UY - v1c)))
        return ctx.where(ok, val, ctx.where(v1 > v0, ctx.inf + 0 * v0, 0 * v0))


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

    U_Y_value: object = 1.0
    n_value: object = 2.0
    kind = "power"
    clipped = False
    U_y_value = 0.0

    def __post_init__(self):
        check_positive("U_Y", self.U_Y_value)
        n = check_positive("n", self.n_value)
        if n > 1e6:
            raise InvalidParameter(f"n={self.n_value!r} must be <= 1e6 (use Heaviside for the limit n -> inf)")

    @property
    def n(self) -> float:
        return float(self.n_value)

    @property
    def closed_form_inverse(self):  # type: ignore[override]
        return self.n in (1.0, 2.0)

    def _n(self, ctx):
        return ctx.convert(self.n_value)

    def h(self, U, ctx=FLOAT64):
        U = ctx.fabs(self._U(U, ctx))
        x = U / self.U_Y_in(ctx)
        return ctx.power(x, self._n(ctx))

    # ---- plastic branch
    def _plastic(self, v0, delta, ctx):
        UY = self.U_Y_in(ctx)
        if self.n == 1.0:
            return v0 - (UY - v0) * ctx.expm1(-delta / UY)
        if self.n == 2.0:
            t = ctx.tanh(delta / UY)
            x0 = v0 / UY
            return UY * (t + x0) / (1 + t * x0)
        return UY * _power_loading(v0 / UY, delta / UY, self._n(ctx), ctx)

    def _plastic_strain(self, v0, v1, ctx):
        UY = self.U_Y_in(ctx)
        if self.n == 1.0:
            return -UY * ctx.log1p(-(v1 - v0) / (UY - v0))
        if self.n == 2.0:
            # atanh(x1) - atanh(x0) = atanh((x1 - x0)/(1 - x0 x1))
            x0, x1 = v0 / UY, v1 / UY
            return UY * ctx.atanh((x1 - x0) / (1 - x0 * x1))
        n = self._n(ctx)
        x0, x1 = v0 / UY, v1 / UY
        return UY * (_phi(x1, n, ctx) - _phi(x0, n, ctx))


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


BUILTIN_YIELD_FUNCTIONS = {
    "heaviside": Heaviside,
    "linear": Linear,
    "power": PowerLaw,
    "sin2": Sin2,
}
