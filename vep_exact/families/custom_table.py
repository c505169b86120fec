"""The float64 route of a user yield function: its plastic loading branch tabulated once, in Chebyshev panels.

On the plastic branch U_y <= U < U_Y the loading strain is Lp = int dU/(1 - h(U)) (paper eq. ``gamma_(U)``).
In the variable of the moduli, s = log(w/a) with w = U_Y - U and a = U_Y - U_y
(:class:`~vep_exact.families.base.LoadingParametrisation`),

    Lp(s) = int_s^0 g(t) dt,   g = w/(1 - h(U_Y - w)),   r = g h = h w/(1 - h),

g bounded where h'(U_Y) is finite (g -> 1/h'(U_Y) as s -> -inf: the strain grows linearly in s).
The table is built once per yield function: g and r are evaluated by the user's formula in mp, at the digits
that 1 - h needs near saturation (w/U_Y's decades plus 30: no cancellation in 1 - h), on panels of s split at
every kink of h (the zeros of its Piecewise conditions, Min/Max and Abs arguments) and halved until the
last three coefficients of the degree-:data:`DEGREE` Chebyshev series of g and of r fall below
:data:`TAIL` of their largest value on the panel (their geometric decay then puts the truncation below 1e-16 of
the panel's scale).  Lp is the integral of the series of g, summed panel by panel from s = 0 (the error
estimates of the panels are summed alongside, ``CustomTable.error``).  Below the table's end
:data:`S_END` (w/a = e^-52 ~ 2.6e-23) g is g_end e^(-k (s - S_END)) to a relative e^-52, with k measured
at three points (and checked): k = 0 where h'(U_Y) is finite (Lp linear in s), k > 0 where h touches 1
tangentially (1 - h ~ w^(1+k): Lp grows like e^(-k s)), k < 0 where h reaches 1 with an infinite slope or
a jump (Lp tends to a finite saturation strain).

A float64 evaluation is then a Clenshaw sum per point, vectorised over amplitudes and nodes: the moduli of
a user formula cost about as much as those of a built-in family (docs/performance_moduli.md,
bench/custom_float64.py).  The mp contexts keep the quadrature route of :mod:`vep_exact.families.custom`.
"""

from __future__ import annotations

import math

import numpy as np

from ..chebyshev import chebyshev_points, clenshaw
from ..context import FLOAT64
from ..errors import InvalidParameter, NoConvergence
from .base import LoadingParametrisation

__all__ = ["CustomTable", "CustomParametrisation", "DEGREE", "TAIL", "S_END"]

#: Chebyshev points per panel
DEGREE = 32
#: a panel is accepted when its last three coefficients are below TAIL times its largest value
TAIL = 4e-16
#: the end of the table in s = log(w/a) (below it g is a power of w, checked)
S_END = -52.0
_MIN_WIDTH = 1e-14
_MAX_PANELS = 3000
# geometric towards s = 0 (U -> U_y), where Lp and r vanish: each panel then keeps the relative accuracy of
# its own values
_BASE_EDGES = [0.0] + [-2.0 ** -k for k in range(5, 53)] + [-1 / 16, -1 / 8, -1 / 4, -1 / 2, -1.0, -1.5, -2.0, -3.0, -4.0, -6.0, -8.0] + \
    [-8.0 - 4 * k for k in range(1, 12)]


class CustomTable:
    """The Chebyshev panels of g and r in s for a :class:`~vep_exact.families.custom.CustomYield` (float64)."""

    def __init__(self, yf):
        self.yf = yf
        m = yf._ctx(50)
        Uy, UY = yf._thresholds(m)
        self.UY_mp, self.Uy_mp, self.a_mp = UY, Uy, UY - Uy
        # the floats the yield function reports (U(s) = U_y - a expm1(s) reaches its U_Y as s -> -inf)
        self.UY, self.Uy = float(yf.U_Y), float(yf.U_y)
        self.a = self.UY - self.Uy
        self._x, self._dct = chebyshev_points(DEGREE, FLOAT64)
        self._gl_t, self._gl_w = FLOAT64.gauss_legendre(16)   # on [0, 1]
        edges = set(_BASE_EDGES)
        for k in yf._kink_points(m):
            if Uy < k < UY:
                sk = float(m.log((UY - k) / self.a_mp))
                if sk < 0:
                    edges.add(sk)
        edges = sorted(edges, reverse=True)           # 0 first, downwards
        panels = []
        for hi, lo in zip(edges[:-1], edges[1:]):
            panels.extend(self._fit(lo, hi))
        self.tail = self._tail(panels)
        self._store(panels)

    # ---------------------------------------------------------- building
    def _values(self, s_nodes):
        """g and r at the nodes s (floats), from the formula in mp at the digits 1 - h needs there."""
        g = np.empty(len(s_nodes))
        r = np.empty(len(s_nodes))
        for i, s in enumerate(s_nodes):
            # digits: w/a = e^s's decades (U = U_Y - w resolved), then those of 1 - h (no cancellation in it)
            dps = 30 + 10 * (int(-s / math.log(10) / 10) + 1)
            for _ in range(4):
                m = self.yf._ctx(dps)
                Uy, UY = self.yf._thresholds(m)
                w = (UY - Uy) * m.exp(s)
                hv = self.yf._fn(m)(UY - w)
                om = 1 - hv
                if not om > 0:
                    raise InvalidParameter(f"custom yield function {self.yf.formula!r}: h = 1 below U_Y "
                                           f"(at U_Y - U = {m.nstr(w, 6)})")
                need = 25 + int(-float(m.log10(om))) + int(-s / math.log(10))
                if need <= dps:
                    break
                dps = 10 * (need // 10 + 1)
            g[i] = float(w / om)
            r[i] = float(w * hv / om)
        return g, r

    def _fit(self, lo, hi):
        """Accepted panels of [lo, hi]: (lo, hi, coefficients of g, of r, error estimate of g's integral)."""
        out = []
        todo = [(lo, hi)]
        while todo:
            a, b = todo.pop()
            mid, hw = (a + b) / 2, (b - a) / 2
            g, r = self._values(mid + hw * self._x)
            cg = self._dct @ g * (2.0 / DEGREE)
            cr = self._dct @ r * (2.0 / DEGREE)
            cg[0] /= 2
            cr[0] /= 2
            tg = np.abs(cg[-3:]).max()
            tr = np.abs(cr[-3:]).max()
            # relative to the largest value (the values' rounding, ~eps of it, is the floor of the coefficients)
            ok = tg <= TAIL * np.abs(g).max() and tr <= TAIL * max(np.abs(r).max(), 1e-300)
            if len(out) + len(todo) > _MAX_PANELS:
                raise NoConvergence(f"custom yield function {self.yf.formula!r}: its loading branch needs more "
                                    f"than {_MAX_PANELS} panels near U_Y - U = {self.a * math.exp(mid):.3g} "
                                    "(h too rough there for float64 tables); use dps")
            if ok or hw < _MIN_WIDTH:
                # the panel's error: its tail coefficients (thrice, for the rest of the series; 30 times on a
                # panel that stopped at the smallest width, a jump that no kink marked) over its width, and the
                # rounding of the values (4 ulp of the largest)
                err = ((3 if ok else 30) * tg + 4 * FLOAT64.eps * np.abs(cg).max()) * 2 * hw
                out.append((a, b, cg, cr, err))
            else:
                todo.extend([(a, mid), (mid, b)])
        return out

    def _tail(self, panels):
        """g below the table's end: g_end e^(-k (s - S_END)) (1 + O(w/a)), w/a < e^-52 there, with k from
        three points: (k, g_end, error bound of the tail's integral).  k = 0: 1 - h ~ h'(U_Y) w, Lp linear in
        s; k > 0: h touches 1 tangentially (1 - h ~ w^(1+k)), Lp grows like e^(-k s); k < 0: h reaches 1 with
        an infinite slope or a jump, Lp tends to a finite saturation strain."""
        g = self._values([S_END, S_END + 4, S_END + 8])[0]
        if not np.all(g > 0):
            raise InvalidParameter(f"custom yield function {self.yf.formula!r}: 1 - h vanishes faster than any "
                                   "power of U_Y - U near U_Y (no strain of the loading branch resolves it)")
        k1 = math.log(g[0] / g[1]) / 4
        k2 = math.log(g[1] / g[2]) / 4
        if abs(k1 - k2) > 1e-9 * max(1.0, abs(k1)):
            raise InvalidParameter(f"custom yield function {self.yf.formula!r}: 1 - h is no power of U_Y - U "
                                   f"near U_Y (exponents {1 + k2:.6g} and {1 + k1:.6g} at U_Y - U ~ "
                                   f"{self.a * math.exp(S_END):.3g}); the loading branch cannot be tabulated")
        if abs(k1) <= 1e-9:
            k1 = 0.0
        return k1, float(g[0]), abs(k1 - k2) * 4 * float(g[0])

    @staticmethod
    def _integral(panel):
        a, b, cg, _, _ = panel
        return float(clenshaw(_integral_coefficients(cg, (b - a) / 2), 1.0))

    def _store(self, panels):
        panels.sort(key=lambda p: -p[1])   # from s = 0 downwards
        self.lo = np.array([p[0] for p in panels])
        self.hi = np.array([p[1] for p in panels])
        self.mid = (self.lo + self.hi) / 2
        self.hw = (self.hi - self.lo) / 2
        self.cg = np.array([p[2] for p in panels]).T          # (DEGREE, panels): rows for clenshaw
        self.cr = np.array([p[3] for p in panels]).T
        ci = np.array([_integral_coefficients(p[2], (p[1] - p[0]) / 2) for p in panels])
        self.ci = ci.T
        full = clenshaw(self.ci, np.ones(len(panels)))       # each panel's integral
        self.bottom = np.cumsum(full)                          # Lp at each panel's lower end
        self.top = self.bottom - full
        self.error = np.cumsum([p[4] for p in panels]) + self.tail[2]   # error bound of Lp (tail included)
        self.s_end = float(self.lo[-1])
        self.L_end = float(self.bottom[-1])

    # ---------------------------------------------------------- evaluation (float64, vectorised)
    def _locate(self, s):
        s = np.asarray(s, dtype=float)
        j = np.clip(np.searchsorted(-self.lo, -s, side="left"), 0, len(self.lo) - 1)
        x = np.clip((s - self.mid[j]) / self.hw[j], -1.0, 1.0)
        return s, j, x

    def _beyond(self, s):
        """(Lp, g) below the table's end, from its tail g_end e^(-k (s - S_END))."""
        k, g_end, _ = self.tail
        d = self.s_end - s
        with np.errstate(over="ignore", invalid="ignore"):
            if k == 0:
                return self.L_end + g_end * d, g_end + 0 * d
            return self.L_end + g_end * np.expm1(k * d) / k, g_end * np.exp(k * d)

    def Lp(self, s):
        """Lp(s) = int_s^0 g (s <= 0), float64 array."""
        s, j, x = self._locate(s)
        inside = self.bottom[j] - clenshaw(self.ci[:, j], x)
        top = j == 0
        if np.any(top):
            # the first panel: Lp -> 0 as s -> 0, where the antiderivative's difference would keep only an
            # absolute accuracy; Gauss-Legendre (16 nodes: exact for the degree-31 series) on [s, 0] instead
            st = s[top] if s.ndim else s
            xs = (st[..., None] * self._gl_t - self.mid[0]) / self.hw[0]
            vals = clenshaw(self.cg[:, 0], xs)
            inside = np.array(inside, dtype=float)
            if s.ndim:
                inside[top] = -st * (vals @ self._gl_w)
            else:
                inside = np.float64(-st * (vals @ self._gl_w))
        below = s < self.s_end
        if not np.any(below):
            return inside
        return np.where(below, self._beyond(np.minimum(s, self.s_end))[0], inside)

    def g(self, s):
        """g(s) = w/(1 - h) = -dLp/ds."""
        s, j, x = self._locate(s)
        inside = clenshaw(self.cg[:, j], x)
        below = s < self.s_end
        if not np.any(below):
            return inside
        return np.where(below, self._beyond(np.minimum(s, self.s_end))[1], inside)

    def r(self, s):
        """r(s) = h w/(1 - h), from its own series (no cancellation where h is small); g - w below the table."""
        s, j, x = self._locate(s)
        inside = clenshaw(self.cr[:, j], x)
        below = s < self.s_end
        if not np.any(below):
            return inside
        return np.where(below, self.g(s) - self.a * np.exp(s), inside)

    def saturation_strain(self):
        """The plastic strain from U_y to U_Y when it is finite (h reaches 1 with an infinite slope or a
        jump: g decays), else None."""
        k, g_end, _ = self.tail
        return self.L_end + g_end / -k if k < 0 else None

    def s_of(self, L):
        """The s at which Lp(s) = L (L >= 0): -inf where L is at or beyond a finite saturation strain."""
        L = np.asarray(L, dtype=float)
        out = np.empty(L.shape)
        k, g_end, _ = self.tail
        beyond = L >= self.L_end
        excess = L[beyond] - self.L_end
        with np.errstate(divide="ignore", invalid="ignore"):
            if k == 0:
                out[beyond] = self.s_end - excess / g_end
            else:
                arg = k * excess / g_end
                out[beyond] = np.where(arg > -1, self.s_end - np.log1p(np.maximum(arg, -1.0)) / k, -np.inf)
        inn = ~beyond
        if np.any(inn):
            Li = L[inn]
            j = np.clip(np.searchsorted(self.bottom, Li, side="left"), 0, len(self.lo) - 1)
            # hw I_j(x) = bottom_j - L, I_j increasing from 0 at x = -1: safeguarded Newton in x
            target = self.bottom[j] - Li
            lo = -np.ones(len(Li))
            hi = np.ones(len(Li))
            full = self.bottom[j] - self.top[j]
            x = np.clip(2 * target / np.where(full > 0, full, 1.0) - 1, -1.0, 1.0)
            for _ in range(100):
                f = clenshaw(self.ci[:, j], x) - target
                lo = np.where(f < 0, x, lo)
                hi = np.where(f >= 0, x, hi)
                d = clenshaw(self.cg[:, j], x) * self.hw[j]
                with np.errstate(all="ignore"):
                    xn = x - f / d
                bad = ~((xn > lo) & (xn < hi)) | ~np.isfinite(xn)
                xn = np.where(bad, (lo + hi) / 2, xn)
                done = np.abs(xn - x) <= 4e-16
                x = xn
                if np.all(done):
                    break
            out[inn] = self.mid[j] + self.hw[j] * x
        return out


def _integral_coefficients(c, hw):
    """Chebyshev coefficients (on [-1, 1]) of x -> hw int_{-1}^x sum c_k T_k (c[0] already halved)."""
    # clenshaw's first entry is the coefficient of T_0 itself (a_0/2), numpy's convention too
    return np.polynomial.chebyshev.chebint(np.array(c, dtype=float), lbnd=-1) * hw


class CustomParametrisation(LoadingParametrisation):
    """The moduli parametrisation of a user yield function in float64, from its :class:`CustomTable`:
    w = a e^s exactly, Lp, dLp/ds = -g and r = h w/(1 - h) from the series (no loss near saturation)."""

    exact = True
    #: h of a user formula may be non-analytic where the branch starts (|U|^n, (|U| - U_y)^n at U_y): the
    #: moduli's panels are graded towards s = 0 as for a power (-s)^(p+2) with p = 1/2 (any n >= 1/2)
    graded_top = 0.5

    def __init__(self, yf, ctx, table):
        super().__init__(yf, ctx)
        self.table = table

    def Lp(self, s, M):
        return self.table.Lp(s)

    def dLp(self, sm, s, M):
        return self.table.Lp(sm) - self.table.Lp(s)

    def dLp_ds(self, s, M):
        return -self.table.g(s)

    def r(self, s, M):
        return self.table.r(s)

    def guess(self, c, ctx):
        L = self.table.saturation_strain()
        if L is not None:
            # beyond a finite saturation strain the up-leg has a flow at U = U_Y of finite length: no s_m
            bad = np.asarray(c, dtype=float) >= self.a + L
            if np.any(bad):
                gmax = float(self.Uy) + (float(self.a) + L) / 2
                raise InvalidParameter(
                    f"custom yield function {self.yf.formula!r}: h reaches 1 at U_Y with an infinite slope or a "
                    f"jump, so loading saturates after a finite strain; the cycle's moduli are computed up to "
                    f"gamma = {gmax:.6g} (a cycle beyond flows at U = U_Y)")
        # the root of -a expm1(s) + Lp(s) = c from the table's inverse, two fixed-point steps (the default
        # guess -c/a is far below the root where Lp grows like e^(-k s), and Newton then creeps up by 1/k a step)
        cf = np.asarray(c, dtype=float)
        s1 = self.table.s_of(np.maximum(cf - float(self.a), 0.0))
        s2 = self.table.s_of(np.maximum(cf + float(self.a) * np.expm1(np.maximum(s1, -750.0)), 0.0))
        return np.where(np.isfinite(s2) & (s2 < 0), s2, super().guess(c, ctx))

    def loss_error(self, g2):
        """The table's rounding (4 ulp of the value) and its panels' summed error estimates relative to
        the strain they integrate."""
        t = self.table
        rel = 4 * FLOAT64.eps + float(t.error[-1]) / max(t.L_end, t.a)
        return rel * np.abs(np.asarray(g2, dtype=float))
