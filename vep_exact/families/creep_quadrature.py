"""The generic plastic creep segment: t(U) and eps(U) by quadrature, for a yield function without a closed form.

Under the constant stress sigma = mu s (paper, section "Creep under constant
applied stress"; eqs. ``eq:stresselasticviscous`` and ``eq-evol-u-smooth``),
a plastic loading segment from v0 (U_y <= v0 < U_Y) follows

    t(U) = lambda int_{v0}^{U} dU' / ((s - U')(1 - h(U'))),    eps(U) = int_{v0}^{U} dU' / (1 - h(U')).

In the loading frame (:class:`~vep_exact.stress_segments.LoadingFrame`) with
w the distance to the asymptote, both are integrated in z = log w (tanh-sinh
panels in float64, mpmath quad at the working precision in mp) and t(w) is
inverted by safeguarded Newton.  This is the fallback of
:meth:`~vep_exact.families.base.YieldFunction.creep_plastic_segment`; the
family supplies 1 - h without cancellation near saturation
(:meth:`~vep_exact.families.base.YieldFunction.one_minus_h_near_saturation`).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import NoConvergence
from ..stress_segments import scalar as _sc

__all__ = ["quadrature_creep_plastic", "CreepQuadrature"]

_TS_CACHE = {}


def _tanh_sinh(hstep=1.0 / 8, tmax=3.3):
    key = (hstep, tmax)
    if key not in _TS_CACHE:
        k = np.arange(-int(round(tmax / hstep)), int(round(tmax / hstep)) + 1)
        t = k * hstep
        u = 0.5 * math.pi * np.sinh(t)
        wt = hstep * 0.5 * math.pi * np.cosh(t) / np.cosh(u) ** 2
        # (1 + x)/2 and (1 - x)/2 of the node x = tanh(u), without cancellation
        e = np.exp(-2 * np.abs(u))
        small = e / (1 + e)
        # distance of each node from the upper end, as a fraction of the interval
        from_hi = np.where(u > 0, small, 1 - small)
        _TS_CACHE[key] = (from_hi, wt / 2)
    return _TS_CACHE[key]


class CreepQuadrature:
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
        self._omh = yf.one_minus_h_near_saturation(ctx)
        # the integrand is not analytic at U = 0 (z = z0) when h is not (e.g. h = U^n, n not an integer)
        self._rough0 = not yf.h_analytic_at_zero() and fr.v0 == 0

    def integrands(self, z):
        ctx, fr = self.ctx, self.fr
        if ctx.is_mp and not isinstance(z, np.ndarray):  # one point of mpmath's quad: no array overhead
            return self._integrands_mp(z)
        w = ctx.exp(z)
        w = ctx.where(w < fr.w0, w, fr.w0 + 0 * w)
        q = fr.c2 + w
        u = fr.v0 + fr.w0 * (-ctx.expm1(z - self.z0))
        u = ctx.where(u > fr.v0, u, fr.v0 + 0 * u)
        f = self._omh(q, u)
        if not isinstance(z, np.ndarray):
            w, f = _sc(w), _sc(f)
        ew = w / f
        return self.lam * ew / (fr.c1 + w), ew

    def _integrands_mp(self, z):
        """The integrands at one mp point (mpmath's quad calls them point by point): scalar arithmetic."""
        m, fr = self.ctx.mp, self.fr
        w = m.exp(z)
        if w > fr.w0:
            w = fr.w0
        q = fr.c2 + w
        u = fr.v0 + fr.w0 * (-m.expm1(z - self.z0))
        if u < fr.v0:
            u = fr.v0
        f = _sc(self._omh(q, u))
        ew = w / f
        return self.lam * ew / (fr.c1 + w), ew

    def integrate(self, zb, width, which=(0, 1)):
        """Integrals over [zb - width, zb] of dt/dz (index 0) and deps/dz (index 1).

        The width is passed, not the lower end, so that short intervals keep their
        relative accuracy (zb - width would be rounded).
        """
        ctx = self.ctx
        if ctx.is_mp:  # adaptive mpmath quad to the working precision; float64 has a fixed tanh-sinh table
            m = ctx.mp
            # Gauss-Legendre on smooth panels; tanh-sinh where the panel ends at U = 0 and h is not
            # analytic there (e.g. h = U^n with n not an integer)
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
        # not ctx.findroot: every step costs a quadrature and the tolerance is relative to D, not to zeta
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


def quadrature_creep_plastic(yf, fr, ctx):
    """The plastic creep :class:`~vep_exact.stress_segments.Segment` of ``yf`` in the frame ``fr`` by quadrature."""
    gen = CreepQuadrature(ctx, yf, fr, fr.eta / fr.mu)

    def solve(t):
        tau = fr.tau(t)
        flat = tau.reshape(-1)
        order = sorted(range(flat.size), key=lambda i: float(flat[i]))
        W = ctx.zeros_like(flat)
        Delta = ctx.zeros_like(flat)
        strain = ctx.zeros_like(flat)
        for i in order:
            W[i], Delta[i], strain[i] = gen.solve(flat[i])
        sh = tau.shape
        return W.reshape(sh), Delta.reshape(sh), strain.reshape(sh)

    return fr.segment(solve)
