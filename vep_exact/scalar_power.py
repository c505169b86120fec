"""The float form of the general power law h = (U/U_Y)^n (n other than 1 and 2) for one float64 amplitude.

Used by :mod:`vep_exact.moduli_scalar` (paper eq. ``eq:hpowerlaw``, eq. (C) and eq. ``G''integral``):
Lp = U_Y f0(s) from the refitted degree-11 pieces of the Chebyshev tables of
:mod:`vep_exact.families.power_strain` (``float_pieces``, cached per n; one gather and one Horner for
all nodes, Horner on floats in the root solve), G2 from the second table, and the nodes and Lp values
of the quadrature's part towards s = 0 kept per end point (:func:`vep_exact.quadrature_scalar.general_quad`).
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from .chebyshev import clenshaw_scalar
from .context import FLOAT64
from .quadrature_scalar import general_nodes, general_panels, pieces_horner
from .scalar_families import LinearFloat

__all__ = ["PowerNFloat"]

EPS = float(np.finfo(float).eps)
_LN2 = math.log(2.0)


class PowerNFloat(LinearFloat):
    """h = (U/U_Y)^n, any other n: Lp = U_Y f0(s) from the Chebyshev tables of power_strain."""

    general = True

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

