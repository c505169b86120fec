"""One amplitude in float64: the moduli G', G'' of the periodic cycle on Python floats.

The same equations as :mod:`vep_exact.cycle_moduli` (paper, section "Oscillating shear",
eq. (C) of the cycle amplitude and eq. ``G''integral``), for a scalar strain amplitude and a
built-in yield function, without the array machinery that a sweep needs:

* Heaviside (eq. ``eq:hHeaviside``): G'/mu = (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma)),
  G''_ep/mu = (4/pi)(U_Y/gamma)(1 - U_Y/gamma);
* Linear (eq. ``h_interpolate``), PowerLaw n = 1 and n = 2 (eq. ``eq:hpowerlaw``), Sin2: the root
  s_m of eq. (C) by safeguarded Newton on floats (math module), the closed form of the loss
  integral G2(s_m), and the plastic part of G' by the fixed rule of :mod:`vep_exact.quadrature`
  (panels graded towards both ends, 24- and 16-node Gauss-Legendre on each, the t^2 substitution
  at the square-root end s_m), all nodes of one amplitude in one small numpy array;
* PowerLaw, any other n: Lp from the refitted degree-11 pieces of the Chebyshev tables of
  :mod:`vep_exact.families.power_strain` (``float_pieces``, cached per n; one gather and one Horner
  for all nodes, Horner on floats in the root solve), the panels and rules of ``ctx.quad`` (graded
  towards the non-analytic end, split around the complex singularities,
  :func:`vep_exact.quadrature_scalar.general_quad`), the part towards s = 0 ending at a fixed point
  whose nodes and Lp values are kept per yield function.

The error estimate is built term by term as in :func:`vep_exact.cycle_moduli.moduli` (rule
difference, truncated tail, the root's tolerance, 32 ulp of the values), and the tests hold the
results to the array path and to mpmath at 30 digits within it (tests/test_speed_paths.py).
Anything else (mp contexts, strings, arrays, user formulas, the small-ratio band of a yield
function without a small-amplitude law, ratios outside the float64 range) returns None: the
caller then takes the array path.
"""

from __future__ import annotations

import bisect
import math
from fractions import Fraction

import numpy as np

from .cache import BoundedStore
from .chebyshev import clenshaw_scalar
from .context import FLOAT64
from .quadrature_scalar import _RULE_FACTOR, _W_REG2, _W_SING2, general_nodes, general_panels, general_quad, nodes, pieces_horner

__all__ = ["scalar_moduli", "fast_moduli"]

EPS = float(np.finfo(float).eps)
_PI = math.pi
_LN10 = math.log(10)
_SSTAR0 = 17.0 * _LN10  # target digits of the float64 quadrature (quadrature.target_digits)

def _xms(x):
    """x - sin x without cancellation (the Horner polynomial of circular_segment.x_minus_sin below 1)."""
    if x >= 1:
        return x - math.sin(x)
    y = x * x
    acc = 0.0
    for k in range(11, 0, -1):
        acc = acc * y + _XMS_COEF[k]
    return acc * x * y


_XMS_COEF = [0.0] + [((-1.0) ** (k + 1)) / math.factorial(2 * k + 1) for k in range(1, 12)]


def _unit_scale(value):
    """k with value / 2**k in [1, 2) (as cycle._unit_scale), from the exact Fraction of the parameter."""
    f = Fraction(value)
    return f.numerator.bit_length() - f.denominator.bit_length()


def _scaled(value, k):
    """float(value / 2**k), the scaled threshold as the array path rounds it."""
    if isinstance(value, float):
        out = math.ldexp(value, -k)
        if out != 0 and math.ldexp(out, k) == value:
            return out
    return float(Fraction(value) / Fraction(2) ** k)


# ----------------------------------------------------------------------------- the families on floats
class _Linear:
    """h = (U - U_y)/a (also PowerLaw n = 1, U_y = 0): Lp = -a s (eq. ``finite_Um``, corrected)."""

    exponent_law = None

    def __init__(self, UY, Uy):
        self.UY, self.Uy, self.a = UY, Uy, UY - Uy
        self.p = 1.0 if Uy == 0 else 2.0
        self.law = (1.0, 1.0 / UY) if Uy == 0 else None

    def U(self, s):
        return self.Uy - self.a * math.expm1(s)

    def Lp(self, s):
        return -self.a * s

    def dLp_ds(self, s):
        return -self.a

    def h(self, U):
        return (U - self.Uy) / self.a

    def Lp_slope(self, s):
        return self.Lp(s), self.dLp_ds(s)

    def guess(self, c):
        a = self.a
        return math.log1p(-min(c, a) / (2 * a)) + (0.0 if c < a else -c / a)

    def DE(self, sm, Lpm, Um, s):
        return self.a * (s - sm), Um + self.Uy - self.a * s, self.a * np.exp(s)

    def G2(self, sm):
        # U_y a f1 + a^2 f2, f1 = expm1(s) - s, f2 = f1 - expm1(s)^2/2 (series for |s| < 1)
        if abs(sm) < 1:
            t = sm * sm / 2
            f1, f2, pw, k = t, 0.0, 2, 2
            for _ in range(400):
                k += 1
                t = t * sm / k
                pw *= 2
                f1 += t
                f2 += (2 - pw) * t
                if abs(t) * pw <= EPS * 0.0625 * (abs(f2) + (f2 == 0)) and k > 4:
                    break
        else:
            em = math.expm1(sm)
            f1 = em - sm
            f2 = f1 - em * em / 2
        return self.Uy * self.a * f1 + self.a * self.a * f2

    def loss_error(self, g2):
        return 0.0


class _Power2(_Linear):
    """h = (U/U_Y)^2: Lp = U_Y atanh(x) = (U_Y/2)(log1p(x) - s), x = -expm1(s)."""

    def __init__(self, UY):
        self.UY, self.Uy, self.a = UY, 0.0, UY
        self.p = 2.0
        self.law = (2.0, 1.0 / UY ** 2)

    def Lp(self, s):
        return self.UY / 2 * (math.log1p(-math.expm1(s)) - s)

    def dLp_ds(self, s):
        return -self.UY / (2 - math.exp(s))

    def h(self, U):
        x = U / self.UY
        return x * x

    def guess(self, c):
        Y = self.UY
        return math.log(2) + 2 * (Y - c) / Y if c > Y else math.log1p(-c / (2 * Y))

    def DE(self, sm, Lpm, Um, s):
        x = -np.expm1(s)
        w = np.exp(s)
        num = -w * np.expm1(sm - s)
        Y = self.UY
        D = Y / 2 * ((s - sm) + np.log1p(num / (1 + x)))
        E = Um + Y / 2 * (np.log1p(x) - s)
        return D, E, Y * w

    def G2(self, sm):
        # (U_Y^2/2) [-log(1 - z) - z], z = x_m^2
        x = -math.expm1(sm)
        z = x * x
        if z < 0.5:
            term = z * z / 2
            total = term
            j = 0
            while abs(term) > EPS * 0.0625 * abs(total):
                term = term * z * (j + 2) / (j + 3)
                total += term
                j += 1
            ser = total
        else:
            ser = -sm - math.log1p(x) - z
        return self.UY * self.UY / 2 * ser


class _Sin2(_Linear):
    """h = sin^2(k U), k = pi/(2 U_Y): Lp = tan(k U)/k = cot(k w)/k, w = U_Y e^s."""

    def __init__(self, UY, coeffs):
        self.UY, self.Uy, self.a = UY, 0.0, UY
        self.k = _PI / (2 * UY)
        self.p = 2.0
        self.law = (2.0, self.k ** 2)
        self.coeffs = coeffs

    def Lp(self, s):
        w = self.UY * math.exp(s)
        U = -self.UY * math.expm1(s)
        if U <= w:
            return math.tan(self.k * U) / self.k
        t = math.tan(self.k * w)
        return (1 / t if t else math.inf) / self.k

    def dLp_ds(self, s):
        w = self.UY * math.exp(s)
        sw = math.sin(self.k * w)
        return -(w / sw) / sw if sw else -math.inf

    def h(self, U):
        if U >= self.UY:
            return 1.0
        s = math.sin(self.k * U)
        return s * s

    def guess(self, c):
        Y, k = self.UY, self.k
        return -math.log((c - Y) * k * k * Y) if c > 2 * Y else math.log1p(-c / (2 * Y) * 0.999)

    def DE(self, sm, Lpm, Um, s):
        k, Y = self.k, self.UY
        w = Y * np.exp(s)
        U = -Y * np.expm1(s)
        near = U <= w
        tq = np.tan(np.where(near, k * U, k * w))
        L = np.where(near, tq, 1 / tq) / k
        skw = np.sin(k * w)
        swm = math.sin(k * (Y * math.exp(sm)))
        dw = -w * np.expm1(sm - s)
        D = np.sin(k * dw) / skw / (k * swm)
        return D, Um + L, w

    def G2(self, sm):
        k = self.k
        Um = self.U(sm)
        y = k * Um
        if y < 0.5:
            y2 = y * y
            p = y2 * y2
            total = 0.0
            for c in self.coeffs:
                term = c * p
                total += term
                p *= y2
                if abs(term) <= EPS * 0.0625 * abs(total) + (total == 0):
                    break
            return total / (k * k)
        wm = self.UY * math.exp(sm)
        big = y * self.Lp(sm) * k + math.log(math.sin(k * wm)) - y * y / 2
        return big / (k * k)


class _PowerN(_Linear):
    """h = (U/U_Y)^n, any other n: Lp = U_Y f0(s) from the Chebyshev tables of power_strain."""

    def __init__(self, UY, yf):
        from .families.power_strain import power_strain

        self.UY, self.Uy, self.a = UY, 0.0, UY
        self.yf_n = yf.n
        self.ps = power_strain(yf.n, FLOAT64)
        self.n = float(yf.n)
        self.p = self.n
        self.law = (self.n, 1.0 / UY ** self.n)
        self.parts = (self.ps._part(0), self.ps._part(1))
        from .families.power import _power_law_singularities

        pts = _power_law_singularities(self.n)
        self.pts = list(zip(pts.real.tolist(), pts.imag.tolist()))
        self.pieces = self.ps.float_pieces(0)
        p = self.parts[0]
        self.inv_alpha = 1 / p["alpha"]
        self.log_n = math.log(self.n)
        self.y_edges = None if p["B1"] is None else np.asarray(p["y_edges"], dtype=float)
        self.piece_rows = self.pieces["table"].T.tolist()   # Chebyshev coefficients, one row per piece
        self.mono_rows = self.pieces["monomial"]            # the same in powers of u, one contiguous row per piece
        self.layouts = {}
        self.rel_error = self.ps.rel_error

    def L_nodes(self, S, deep=False):
        """(Lp, U_Y w) at the float array S (s >= -390: S* stays far above the underflow of v): f0 from the
        refitted pieces of power_strain.float_pieces in monomial form (one gather, one Horner of degree
        PIECE_DEGREE), z = x^n and v = 1 - z from one log (PowerStrain._evaluate_wx)."""
        ps, part, P = self.ps, self.parts[0], self.pieces
        M = P["M"]
        if deep and self.y_edges is None:   # every s below the table's region A: B2 alone (z >= 1/2)
            return self._L_deep(S)
        w = np.exp(S)
        x = -np.expm1(S)
        nl = np.where(S > -_LN2, np.log(x), np.log1p(-w))
        nl *= self.n
        z = np.exp(nl)
        v = -np.expm1(nl)
        inA = S >= ps.s_A_f
        y = -np.log(v)
        h = np.where(inA, z * (2 * M), v * (M / part["v1"]))      # (t + 1) M / 2 of the region's t
        base = np.where(inA, 0, P["B2"])
        if self.y_edges is not None:
            e = self.y_edges
            b1 = ~(inA | (y >= part["Y1_f"]))
            i = np.clip(np.searchsorted(e, y, side="right") - 1, 0, len(e) - 2)
            lo, hi = e[i], e[i + 1]
            h = np.where(b1, (y - lo) / (hi - lo) * M, h)
            base = np.where(b1, P["B1"] + M * i, base)
        ser = pieces_horner(self.mono_rows, h, base, M)
        if self.y_edges is None:
            f = np.where(inA, x * (z * ser + self.inv_alpha), y * ps.b + ser)
        else:
            f = np.where(inA, x * (z * ser + self.inv_alpha), np.where(b1, ser, y * ps.b + ser))
        f *= self.UY
        w *= self.UY
        return f, w

    def _eval(self, kind, s):
        """(f, w, v) of power_strain's table ``kind`` at one s (PowerStrain._evaluate_wx on floats)."""
        ps, part, n = self.ps, self.parts[kind], self.n
        w = math.exp(s)
        x = -math.expm1(s)
        near = s > -math.log(2)
        if s >= ps.s_A_f:
            z = x ** n if near else math.exp(math.log1p(-w) * n)
            F = 1 / part["alpha"] + z * clenshaw_scalar(part["A_rows"], 4 * z - 1)
            return (x * F if kind == 0 else x * x * z * F), w, 1 - z
        logx = math.log(x) if near else math.log1p(-w)
        vB = -math.expm1(logx * n)
        y = -s - math.log(n) if s < -700.0 else -math.log(vB)
        if y >= part["Y1_f"]:
            return y * ps.b + clenshaw_scalar(part["B2_rows"], 2 * vB / part["v1"] - 1), w, vB
        e = part["y_edges"]
        i = min(max(bisect.bisect_right(e, y) - 1, 0), len(e) - 2)
        lo, hi = float(e[i]), float(e[i + 1])
        return clenshaw_scalar(part["B1_rows"][i], (2 * y - (lo + hi)) / (hi - lo)), w, vB

    def _L_deep(self, S):
        """L_nodes where every s < s_A (x^n >= 1/2, no B1 pieces): f0 = b y + G(v) only."""
        P, M = self.pieces, self.pieces["M"]
        w = np.exp(S)
        nl = np.log1p(-w)
        nl *= self.n
        v = -np.expm1(nl)
        y = -np.log(v)
        h = v * (M / self.parts[0]["v1"])
        ser = pieces_horner(self.mono_rows, h, P["B2"], M)
        y *= self.ps.b
        y += ser
        y *= self.UY
        w *= self.UY
        return y, w

    def right_part(self, H):
        """(Lp, U_Y w, sums) at the nodes of the panels on [-H, 0] (general_panels, left=False), kept (128 H)."""
        hit = self.layouts.get(H)
        if hit is None:
            if len(self.layouts) >= 128:
                self.layouts.clear()
            S, meta = general_nodes(general_panels(-2 * H - 1, H, self.n, self.pts, half=H, left=False))
            with np.errstate(all="ignore"):
                L, w = self.L_nodes(S)
            hit = self.layouts[H] = (L, w, meta)
        return hit

    def _eval0(self, s):
        """(f0, w, v) at one s from the refitted pieces (the same pieces as L_nodes, so that D = Lp(s_m) - Lp(s)
        vanishes at s_m on both)."""
        ps, part, n, P = self.ps, self.parts[0], self.n, self.pieces
        M = P["M"]
        w = math.exp(s)
        x = -math.expm1(s)
        nl = n * (math.log(x) if s > -_LN2 else math.log1p(-w))
        z = math.exp(nl)
        v = -math.expm1(nl)
        if s >= ps.s_A_f:
            t, base, kind = 4 * z - 1, 0, 0
        else:
            y = -s - self.log_n if s < -700.0 else -math.log(v)
            if y >= part["Y1_f"]:
                t, base, kind = 2 * v / part["v1"] - 1, P["B2"], 1
            else:
                e = part["y_edges"]
                i = min(max(bisect.bisect_right(e, y) - 1, 0), len(e) - 2)
                lo, hi = float(e[i]), float(e[i + 1])
                t, base, kind = (2 * y - (lo + hi)) / (hi - lo), P["B1"] + M * i, 2
        u = (t + 1) * M
        j = min(max(math.floor(u * 0.5), 0), M - 1)
        ser = clenshaw_scalar(self.piece_rows[base + j], u - (2 * j + 1))
        if kind == 0:
            return x * (self.inv_alpha + z * ser), w, v
        return (y * ps.b + ser if kind == 1 else ser), w, v

    def U(self, s):
        return -self.UY * math.expm1(s)

    def Lp(self, s):
        return self._eval0(s)[0] * self.UY

    def dLp_ds(self, s):
        return self.Lp_slope(s)[1]

    def Lp_slope(self, s):
        f, w, v = self._eval0(s)
        return f * self.UY, -(w / v if v > 0 else 1 / self.n) * self.UY

    def h(self, U):
        return (U / self.UY) ** self.n

    def guess(self, c):
        Y = self.UY
        return -self.n * c / Y if c > Y else math.log1p(-c / (2 * Y))

    def G2(self, sm):
        return self._eval(1, sm)[0] * self.UY * self.UY

    def loss_error(self, g2):
        return (4 * (self.n + 2) * EPS + self.rel_error) * abs(g2)

    def plastic_error(self, q):
        """The refitted pieces' error (relative to f0) on the plastic integral q, taken as relative."""
        return (self.pieces["error"] + self.rel_error) * abs(q)


# ----------------------------------------------------------------------------- eq. (C) and the G' integral
def _solve_sm(fam, c):
    """Root s_m < 0 of R(s) = -a expm1(s) + Lp(s) - c (decreasing in s, R(0) = -c): safeguarded Newton."""
    a = fam.a

    def R(s):
        return -a * math.expm1(s) + fam.Lp(s) - c

    s = fam.guess(c)
    if not s < 0:
        s = -c / (4 * a)
    hi = 0.0
    lo = s
    for _ in range(2100):
        if R(lo) > 0:
            break
        lo = 2 * lo - 1
    x = s if lo < s < hi else (lo + hi) / 2
    both = fam.Lp_slope
    for _ in range(200):
        L, dL = both(x)
        f = -a * math.expm1(x) + L - c
        if f == 0:
            return x
        if f > 0:
            lo = x
        else:
            hi = x
        d = -a * math.exp(x) + dL
        if -math.inf < d < 0:   # R decreases: a finite d < 0, else bisect
            xn = x - f / d
            if abs(xn - x) <= 2 * EPS * abs(xn):
                return xn       # converged, even where rounding puts the last step just outside the bracket
            if not lo < xn < hi:
                xn = (lo + hi) / 2
        else:
            xn = (lo + hi) / 2
        if abs(xn - x) <= 2 * EPS * abs(xn) or hi - lo <= 2 * EPS * abs(lo):
            return xn
        x = xn
    return x


def _gprime_quad(fam, g, sm, Lpm, Um, Sstar):
    """(q, error of q) of q = int sqrt(D E)/gamma w ds over [max(s_m, -S*), 0] (cycle_moduli._gprime_plastic)."""
    S, wd, j = nodes(sm, Sstar)
    D, E, w = fam.DE(sm, Lpm, Um, S)
    ig = 1 / g
    # sqrt((D/gamma)(E/gamma)): D and E are ~ gamma, whose square leaves float64 beyond 1e+-154
    f = np.sqrt(np.maximum(D, 0.0) * ig * (E * ig)) * w
    r = f @ _W_REG2                                  # per panel: (fine, coarse) sums
    if j >= 0:
        r[j] = f[j] @ _W_SING2
    q, q2 = (wd @ r).tolist()
    return q, max(abs(q - q2) * _RULE_FACTOR, 4 * EPS * abs(q))


_gprime_quad_general = general_quad


def _plastic(fam, g):
    """(G'/mu, G''_ep/mu, e1, e2, U_m) of a plastic amplitude g > U_y (cycle_moduli._normalised_moduli)."""
    Uy, a, UY = fam.Uy, fam.a, fam.UY
    sm = _solve_sm(fam, 2 * (g - Uy))
    Um = fam.U(sm)
    Lpm, dLm = fam.Lp_slope(sm)
    p = (Um + Uy) / (2 * g)
    qv = Lpm / (2 * g)
    x = 4 * math.atan2(math.sqrt(p), math.sqrt(qv))
    g1_el = _xms(x) / (2 * _PI)
    Sstar = _SSTAR0 + 4.0 + 0.5 * math.log(max(g / UY, 1.0))
    if -Sstar < sm < 0 and g1_el > 0:
        # the rest of the integral below -S is at most 4 a e^(-S)/(pi gamma) (cycle_moduli._gprime_plastic):
        # below eps/8 of G'_el <= G' from S_need on, so the end s_m deeper than that is left out (and counted)
        S_need = math.log(32 * a / (_PI * g * g1_el * EPS))
        if 0 < S_need < -sm:
            Sstar = S_need
    if sm < -Sstar and isinstance(fam, _PowerN) and sm < -math.ceil(Sstar):
        Sstar = float(math.ceil(Sstar))   # a deeper truncation, an integer: its nodes are kept (right_part)
    quad = _gprime_quad_general if isinstance(fam, _PowerN) else _gprime_quad
    q, e_rule = quad(fam, g, sm, Lpm, Um, Sstar)
    if quad is _gprime_quad_general:
        e_rule += fam.plastic_error(q)
    g1 = min(g1_el + 2 * q / (_PI * g), 1.0)   # G' <= mu: the two parts' roundings may add up past it
    e1 = e_rule * 2 / (_PI * g) + (4 * a * math.exp(-Sstar) / (_PI * g) if sm < -Sstar else 0.0)
    g2 = 2 * (fam.G2(sm) / g) / (_PI * g)
    e2 = fam.loss_error(g2)
    # the root's tolerance ds = 4 eps |s_m| (cycle_moduli._normalised_moduli)
    slope = abs(dLm)
    wf = a * math.exp(sm)
    ds = 4 * EPS * abs(sm)
    hm = abs(fam.h(Um))
    e2 += 2 / _PI * (Um / g) * (min(hm, 1.0) * slope / g) * ds
    e1 += 2 * abs(g1) * (wf + slope) * ds / (2 * g)
    return g1, g2, e1, e2, Um, sm


def _law(fam, g):
    """The first-order law of the small-ratio band (cycle_moduli._small_amplitude_law_rows) at one amplitude."""
    n, c0 = fam.law
    cg = c0 * g ** n if g ** n > 0 else 0.0
    Bn = math.sqrt(_PI) * math.exp(math.lgamma((n + 3) / 2) - math.lgamma(n / 2 + 2)) / 2
    g1 = 1 - 2 * Bn * cg / (_PI * (n + 1))
    g2 = 2 * cg / (_PI * (n + 2))
    return g1, g2, 8 * EPS * abs(g1), 8 * EPS * g2, g - g * cg / (2 * (n + 1))


# ----------------------------------------------------------------------------- dispatch
def _family(yf, k):
    """The float form of a built-in yield function with thresholds divided by 2**k, or None."""
    from .families import Heaviside, Linear, PowerLaw, Sin2

    t = type(yf)
    if t is Heaviside:
        return "abrupt"
    if t is Linear:
        return _Linear(_scaled(yf.U_Y, k), _scaled(yf.U_y, k))
    if t is Sin2:
        from .families.sin2 import _tan_series_coeffs

        return _Sin2(_scaled(yf.U_Y, k), [c.numerator / c.denominator for c in _tan_series_coeffs(30)])
    if t is PowerLaw:
        n = float(yf.n)
        if n == 1.0:
            return _Linear(_scaled(yf.U_Y, k), 0.0)
        if n == 2.0:
            return _Power2(_scaled(yf.U_Y, k))
        return _PowerN(_scaled(yf.U_Y, k), yf)
    return None


_FAMILIES = BoundedStore("moduli_scalar.families", 64)


def _cached_family(yf):
    """(k, the float form of yf at U_Y/2**k), stored per yield function (:mod:`vep_exact.cache`)."""

    def build():
        k = _unit_scale(yf.U_Y)
        return k, _family(yf, k)

    return _FAMILIES.get(yf, build)


def _material_class():
    global _MATERIAL
    if _MATERIAL is None:
        from .material import Material

        _MATERIAL = Material
    return _MATERIAL


_MATERIAL = None


def _real(value):
    """value as a float when it is a plain real number (not bool, not str), else None."""
    t = type(value)
    if t is not float and (t is bool or not isinstance(value, (int, float, np.floating, np.integer))):
        return None
    f = float(value)
    return f if math.isfinite(f) and f > 0 else None


_LN2 = math.log(2.0)


def scalar_moduli(material, gamma, omega=1, ctx=None, dps=None, method="auto"):
    """The fields of :class:`~vep_exact.cycle_moduli.ModuliResult` for one float64 amplitude, or None.

    None whenever the call is not a plain float64 scalar call of a built-in yield function: the
    caller (:func:`vep_exact.cycle_moduli.moduli`) then takes its array path, which also gives the
    error messages.
    """
    if (ctx is not None and ctx is not FLOAT64) or dps is not None or method not in ("auto", "direct"):
        return None
    if type(material) is not _material_class():
        return None
    g0, om = _real(gamma), _real(omega)
    if g0 is None or om is None:
        return None
    yf = material.yield_function
    try:
        k, fam = _cached_family(yf)
    except (TypeError, ValueError, AttributeError, ZeroDivisionError):
        return None
    if fam is None:
        return None
    try:
        g = math.ldexp(g0, -k)
    except OverflowError:  # gamma/U_Y beyond the float64 range: the array path refuses it
        return None
    try:
        mu, eta = float(material.mu), float(material.eta)
    except (TypeError, ValueError):
        return None
    if fam == "abrupt":
        UY = _scaled(yf.U_Y, k)
        r_ = g / UY
        if not 1e-300 <= r_ <= 1e300:
            return None
        if g <= UY:
            g1, g2, e1, e2, Um = 1.0, 0.0, 0.0, 0.0, g
            gap = UY - g
        else:
            r, q = UY / g, (g - UY) / g
            x = 4 * math.atan2(math.sqrt(r), math.sqrt(q))
            g1, g2, e1, e2, Um = _xms(x) / (2 * _PI), 4 * r * q / _PI, 0.0, 0.0, UY
            gap = 0.0
    else:
        r_ = g / fam.UY
        if not 1e-300 <= r_ <= 1e300:
            return None
        p = fam.p
        if 10.0 ** (-325 / p) < r_ < 10.0 ** (-290 / (p + 2)):
            if fam.law is None:
                return None
            g1, g2, e1, e2, Um = _law(fam, g)
            gap = fam.UY - Um        # U_m << U_Y in this band: no cancellation
        elif g <= fam.Uy:
            g1, g2, e1, e2, Um = 1.0, 0.0, 0.0, 0.0, g
            gap = fam.UY - g
        else:
            try:
                g1, g2, e1, e2, Um, sm = _plastic(fam, g)
            except (ArithmeticError, ValueError):  # a float operation outside its domain: the array path
                return None
            gap = None   # a e^(s_m), its log s_m + log a (cycle_moduli._gap: no cancellation)
            lgap = sm + math.log(fam.a)
            gap_k = math.ldexp(fam.a * math.exp(sm), k) if lgap + k * _LN2 > -745.2 else 0.0
    storage = mu * g1
    loss = mu * g2 + eta * om
    e1 = e1 * mu + 32 * EPS * abs(storage)
    e2 = e2 * mu + 32 * EPS * abs(loss)
    e1 = max(e1, 4 * math.ulp(storage))   # a subnormal value keeps fewer than 53 bits
    e2 = max(e2, 4 * math.ulp(loss))
    f64 = np.float64
    if gap is not None:   # U_Y - U_m and its log, scaled back by 2**k
        lgap = math.log(gap) + k * _LN2 if gap > 0 else -math.inf
        gap_k = math.ldexp(gap, k)
    else:
        lgap += k * _LN2
    return (f64(g0), om, f64(storage), f64(loss), np.array(max(e1, e2)), f64(math.ldexp(Um, k)), FLOAT64,
            np.array(e1), np.array(e2), "direct", None, None, f64(gap_k), f64(lgap))


#: float64 Heaviside sweeps from this many amplitudes on go through :mod:`vep_exact.heaviside_sweep`
SWEEP_MIN = 64


def fast_moduli(material, gamma, omega=1, ctx=None, dps=None, method="auto"):
    """The fields of a :class:`~vep_exact.cycle_moduli.ModuliResult` by a fast float64 route, or None.

    One amplitude of a built-in yield function: :func:`scalar_moduli`.  A float64 array of at least
    :data:`SWEEP_MIN` amplitudes of the abrupt yield function: :func:`vep_exact.heaviside_sweep.heaviside_sweep`.
    Anything else: None (the array path of :func:`vep_exact.cycle_moduli.moduli`).
    """
    if not isinstance(gamma, np.ndarray) or gamma.ndim == 0:
        return scalar_moduli(material, gamma, omega, ctx, dps, method)
    if ((ctx is not None and ctx is not FLOAT64) or dps is not None or method not in ("auto", "direct")
            or gamma.dtype != np.float64 or gamma.size < SWEEP_MIN or type(material) is not _material_class()):
        return None
    from .families import Heaviside

    yf = material.yield_function
    om = _real(omega)
    if type(yf) is not Heaviside or om is None:
        return None
    try:
        UY, mu, eta = float(yf.U_Y), float(material.mu), float(material.eta)
    except (TypeError, ValueError):
        return None
    lo, hi = float(gamma.min()), float(gamma.max())
    if not (lo > 0 and hi < math.inf and 1e-300 <= lo / UY and hi / UY <= 1e300):
        return None  # NaN, inf, <= 0 or outside the float64 range: the array path (and its messages)
    from .heaviside_sweep import heaviside_sweep

    shape = gamma.shape
    g = np.array(gamma, dtype=float).ravel()
    storage, loss, err, Um, e1, e2 = heaviside_sweep(UY, mu, eta, om, g)
    return (g.reshape(shape), om, storage.reshape(shape), loss.reshape(shape), err.reshape(shape),
            Um.reshape(shape), FLOAT64, e1.reshape(shape), e2.reshape(shape), "direct")
