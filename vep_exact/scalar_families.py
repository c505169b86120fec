"""The float forms of the Linear, PowerLaw n = 1, 2 and Sin2 yield functions for one float64 amplitude.

Used by :mod:`vep_exact.moduli_scalar` (paper, section "Oscillating shear", eq. (C) of the cycle
amplitude and eq. ``G''integral``), thresholds scaled to U_Y ~ 1.  Each form gives, on Python floats,
the parametrisation U(s), Lp(s) (eq. ``finite_Um``) and its slope for the root of eq. (C), a first guess
of the root, the closed form of the loss integral G2(s_m), and on one small numpy array of quadrature
nodes the integrand of the plastic part of G', sqrt(D E) w / gamma with D = Lp(s_m) - Lp(s) written
without cancellation near s_m (the same formulas as the families' ``LoadingParametrisation.DE``),
E = U_m + Lp(s), w = dU/ds, as few array operations as the formulas allow (constant factors folded
into one scale).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["LinearFloat", "Power2Float", "Sin2Float"]

EPS = float(np.finfo(float).eps)
#: below gamma = _TINY U_Y the factors D and E of the integrand are scaled by 1/gamma before their product
_TINY = 1e-100


class LinearFloat:
    """h = (U - U_y)/a (also PowerLaw n = 1, U_y = 0): Lp = -a s (eq. ``finite_Um``, corrected).

    >>> f = LinearFloat(1.0, 0.25)
    >>> f.U(0.0), f.Lp(-2.0), f.h(0.25 + 0.75 / 3)
    (0.25, 1.5, 0.3333333333333333)
    """

    exponent_law = None
    general = False   # the fixed panels of quadrature_scalar.affine_layout (True: general_quad)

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
        return -self.a * s, -self.a

    def guess(self, c):
        a = self.a
        if c >= 2 * a:   # -a expm1(s) - a s = c: s = -u - e^s, u = c/a - 1; two fixed-point steps from -u
            u = c / a - 1
            return -u - math.exp(-u - math.exp(-u))
        return math.log1p(-min(c, a) / (2 * a)) + (0.0 if c < a else -c / a)

    def integrand(self, S, sm, Um, g):
        """(f, scale): sqrt(D E) w / gamma = scale * f at the nodes S, D = a (s - s_m), E = U_m + U_y - a s,
        w = a e^s (each of D, E divided by gamma first: their product leaves float64 beyond 1e+-154)."""
        ag = self.a / g
        f = S - sm
        f *= ag
        np.maximum(f, 0.0, out=f)
        E = S * -ag
        E += (Um + self.Uy) / g
        f *= E
        np.sqrt(f, out=f)
        f *= np.exp(S)
        return f, self.a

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


class Power2Float(LinearFloat):
    """h = (U/U_Y)^2: Lp = U_Y atanh(x) = (U_Y/2)(log1p(x) - s), x = -expm1(s).

    >>> f = Power2Float(1.0)
    >>> abs(f.Lp(-1.0) - math.atanh(-math.expm1(-1.0))) < 1e-15
    True
    """

    def __init__(self, UY):
        self.UY, self.Uy, self.a = UY, 0.0, UY
        self.p = 2.0
        self.law = (2.0, 1.0 / UY ** 2)

    def Lp(self, s):
        return self.UY / 2 * (math.log1p(-math.expm1(s)) - s)

    def dLp_ds(self, s):
        return -self.UY / (2 - math.exp(s))

    def Lp_slope(self, s):
        Y = self.UY
        return Y / 2 * (math.log1p(-math.expm1(s)) - s), -Y / (2 - math.exp(s))

    def h(self, U):
        x = U / self.UY
        return x * x

    def guess(self, c):
        Y = self.UY
        if c >= 2.5 * Y:   # e^s << 1: log1p(x) = log 2 - w/2 + O(w^2), s = s0 - 5 w/2; two fixed-point steps
            s0 = math.log(2) + 2 * (Y - c) / Y
            return s0 - 2.5 * math.exp(s0 - 2.5 * math.exp(s0))
        return math.log(2) + 2 * (Y - c) / Y if c > Y else math.log1p(-c / (2 * Y))

    def integrand(self, S, sm, Um, g):
        """(f, scale) of sqrt(D E) w / gamma, D = (U_Y/2)((s - s_m) + log1p(-w expm1(s_m - s)/(1 + x))),
        E = U_m + (U_Y/2)(log1p(x) - s), w = U_Y e^s (families.power._Power2Parametrisation.DE)."""
        Y = self.UY
        w = np.exp(S)
        xm = np.expm1(S)                  # -x
        d = sm - S
        f = np.expm1(d)
        f *= w
        t = xm - 1.0                      # -(1 + x)
        f /= t                            # -w expm1(s_m - s)/(1 + x)
        np.log1p(f, out=f)
        f -= d                            # 2 D/U_Y
        np.negative(xm, out=xm)
        np.log1p(xm, out=xm)
        xm -= S
        xm += 2 * Um / Y                  # 2 E/U_Y > 0
        scale = Y * Y / (2 * g)
        if g < _TINY * Y:                 # D, E ~ gamma: each divided by gamma first, or their product underflows
            f *= 1 / g
            xm *= 1 / g
            scale = Y * Y / 2
        f *= xm
        np.maximum(f, 0.0, out=f)         # D >= 0 (rounding near s_m)
        np.sqrt(f, out=f)
        f *= w
        return f, scale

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


class Sin2Float(LinearFloat):
    """h = sin^2(k U), k = pi/(2 U_Y): Lp = tan(k U)/k = cot(k w)/k, w = U_Y e^s.

    >>> f = Sin2Float(1.0, [])
    >>> abs(f.Lp(-0.1) - math.tan(f.k * f.U(-0.1)) / f.k) < 1e-15
    True
    """

    def __init__(self, UY, coeffs):
        self.UY, self.Uy, self.a = UY, 0.0, UY
        self.k = math.pi / (2 * UY)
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

    def Lp_slope(self, s):
        """(Lp, dLp/ds) at s: the formulas of Lp and dLp_ds with one exponential."""
        Y, k = self.UY, self.k
        w = Y * math.exp(s)
        U = -Y * math.expm1(s)
        if U <= w:
            L = math.tan(k * U) / k
        else:
            t = math.tan(k * w)
            L = (1 / t if t else math.inf) / k
        sw = math.sin(k * w)
        return L, (-(w / sw) / sw if sw else -math.inf)

    def h(self, U):
        if U >= self.UY:
            return 1.0
        s = math.sin(self.k * U)
        return s * s

    def guess(self, c):
        Y, k = self.UY, self.k
        if c >= Y:   # cot(k w)/k = 1/(k^2 w) - w/3 + O(w^3): (4/3) w^2 + (c - Y) w - 1/k^2 = 0, its root > 0
            w = (2 / (k * k)) / ((c - Y) + math.hypot(c - Y, 4 / (math.sqrt(3.0) * k)))
            if w < Y:
                return math.log(w / Y)
        return math.log1p(-c / (2 * Y) * 0.999)

    def integrand(self, S, sm, Um, g):
        """(f, scale) of sqrt(D E) w / gamma, D = sin(k dw)/(k sin(k w) sin(k w_m)), dw = -w expm1(s_m - s),
        E = U_m + Lp(s) (families.sin2._Sin2Parametrisation.DE), w = U_Y e^s.  k Lp = cot(k w) as
        sin(k U)/sin(k w) (k U + k w = pi/2): each sine is taken where its argument is known to a few ulp,
        the one near pi/2 being flat there (the tan(k U) / cot(k w) choice of the parametrisation)."""
        k, Y = self.k, self.UY
        kY = k * Y
        e = np.exp(S)
        kw = e * kY
        t = np.expm1(S)
        t *= kY                               # -k U
        skw = np.sin(kw)
        np.sin(t, out=t)
        t /= skw                              # -k Lp(s)
        t -= k * Um                           # -k E
        d = np.expm1(sm - S)
        d *= kw
        np.sin(d, out=d)                      # -sin(k dw)
        d /= skw                              # -k sin(k w_m) D
        scale = Y / (k * math.sqrt(math.sin(k * (Y * math.exp(sm)))) * g)
        if g < _TINY * Y:                     # D, E ~ gamma: each divided by gamma first, or their product underflows
            d *= 1 / g
            t *= 1 / g
            scale *= g
        d *= t                                # k^2 sin(k w_m) D E
        np.maximum(d, 0.0, out=d)
        np.sqrt(d, out=d)
        d *= e
        return d, scale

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
