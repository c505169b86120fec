"""Plastic loading under a time-dependent stress: the saturation distance by Gauss-Legendre collocation.

Under the imposed stress s(t) = sigma(t)/mu the loading kinetics (paper, eqs.
``eq:stresselasticviscous`` and ``eq-evol-u-smooth``) read, in the frame where
loading is towards positive U (direction d = +-1, u = d U, s_d = d s),

    lambda du/dt = (s_d(t) - u)(1 - h(u)).

For a smooth h the state approaches U_Y without reaching it, so u itself is a
poor variable (float64 rounds it to U_Y, and then past it).  The piece is
integrated in z = log q, q = U_Y - u > 0 (the saturation distance):

    dz/dt = -R g(q),   R = (s_d - U_Y + q)/lambda (the strain rate, loading frame),
    g(q) = (1 - h(U_Y - q))/q,

with 1 - h taken from the family without cancellation
(:meth:`~vep_exact.families.base.YieldFunction.one_minus_h_near_saturation`).
Then U = d (U_Y - e^z) never exceeds U_Y in magnitude.  The strain E = int R
dt and the first-harmonic integrals int E sin(omega t), int E cos(omega t) are
quadrature components of the same collocation, so they carry its order.

The method is the s-stage Gauss-Legendre collocation (order 2s; s = 8 in
float64, more in mp), its stage equations solved by fixed-point iteration (the
problem is not stiff on the steps taken), the step size controlled by step
doubling, every accepted step stored as its two half steps.  A value at any
time t is a fresh collocation step from the stored node before t (never an
interpolant across a step); the end of loading, R = 0, is located by
bracketed secant iteration on such fresh steps.  The collocation tableau is
built in the context's own precision (float64: from numpy's Gauss-Legendre
nodes, the A matrix by an exact quadrature of the Lagrange basis in product
form; mp: nodes refined by Newton on the Legendre polynomial).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..errors import NoConvergence

__all__ = ["collocation_tableau", "SaturationPiece"]

#: the error allowed on a full step in float64 (the two half steps kept are ~2^-16 of it)
_TOL = 1e-13


def _legendre_nodes_mp(m, s):
    """Gauss-Legendre nodes and weights on [-1, 1] at the precision of the mpmath context m (Newton refined)."""
    x0, _ = np.polynomial.legendre.leggauss(s)
    xs, ws = [], []
    for xf in x0:
        x = m.mpf(float(xf))
        for _ in range(100):
            p0, p1 = m.one, x                    # P_0, P_1
            for k in range(2, s + 1):
                p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
            dp = s * (x * p1 - p0) / (x * x - 1)
            dx = p1 / dp
            x -= dx
            if abs(dx) <= m.eps * 4:
                break
        p0, p1 = m.one, x
        for k in range(2, s + 1):
            p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
        dp = s * (x * p1 - p0) / (x * x - 1)
        xs.append(x)
        ws.append(2 / ((1 - x * x) * dp * dp))
    return xs, ws


def _tableau(one, xs, ws):
    """c, A, b of the Gauss collocation from the nodes/weights on [-1, 1] (numbers of one kind)."""
    s = len(xs)
    c = [(one + x) / 2 for x in xs]
    b = [w / 2 for w in ws]
    A = []
    for i in range(s):
        row = []
        for j in range(s):
            # int_0^{c_i} l_j = c_i sum_m b_m l_j(c_i c_m): exact for the degree s-1 polynomial l_j
            tot = 0 * one
            for mm in range(s):
                x = c[i] * c[mm]
                lj = one
                for k in range(s):
                    if k != j:
                        lj = lj * (x - c[k]) / (c[j] - c[k])
                tot = tot + b[mm] * lj
            row.append(c[i] * tot)
        A.append(row)
    return c, A, b


def _halves(one, c):
    """L1, L2: l_j at the nodes of the two half steps, (c_i/2) and (1 + c_i)/2 (the predictor of the halves)."""
    s = len(c)

    def lag(j, x):
        v = one
        for k in range(s):
            if k != j:
                v = v * (x - c[k]) / (c[j] - c[k])
        return v

    L1 = [[lag(j, c[i] / 2) for j in range(s)] for i in range(s)]
    L2 = [[lag(j, (one + c[i]) / 2) for j in range(s)] for i in range(s)]
    return L1, L2


@lru_cache(maxsize=8)
def _tableau_float(s):
    xs, ws = np.polynomial.legendre.leggauss(s)
    c, A, b = _tableau(1.0, [float(x) for x in xs], [float(w) for w in ws])
    L1, L2 = _halves(1.0, c)
    return np.array(c), np.array(A), np.array(b), np.array(L1), np.array(L2)


_MP_TABLEAUX = {}


def collocation_tableau(ctx, s):
    """(c, A, b, L1, L2) of the s-stage Gauss-Legendre collocation as arrays of ``ctx`` (object arrays in mp).

    L1, L2 evaluate the collocation polynomial of a step at the nodes of its two half steps.
    """
    if not ctx.is_mp:
        return _tableau_float(s)
    m = ctx.mp
    key = (m.prec, s)
    if key not in _MP_TABLEAUX:
        with m.extraprec(20):
            xs, ws = _legendre_nodes_mp(m, s)
            c, A, b = _tableau(m.one, xs, ws)
            L1, L2 = _halves(m.one, c)
        arr = lambda v: np.array([+x for x in v], dtype=object)  # noqa: E731
        mat = lambda M: np.array([[+x for x in r] for r in M], dtype=object)  # noqa: E731
        if len(_MP_TABLEAUX) > 16:
            _MP_TABLEAUX.clear()
        _MP_TABLEAUX[key] = (arr(c), mat(A), arr(b), mat(L1), mat(L2))
    return _MP_TABLEAUX[key]


def _stages(ctx):
    """Stages of the collocation in a context: 8 (order 16) in float64, dps/3 (at least 8) in mp.

    At 30 digits 10 stages took 3.7 s for a half period of the linear h at omega lambda = 0.1,
    against 5.0 s for 14 and 7.2 s for 18 (more steps against more work per step).
    """
    return 8 if not ctx.is_mp else max(8, int(math.ceil(ctx.dps / 3)))


class SaturationPiece:
    """One plastic loading piece in direction d from (t0, U0 = d u0), u0 >= U_y, up to the end of loading or t_max.

    ``load`` is a :class:`~vep_exact.stress_segments.SineStress`; ``yf`` the yield function.
    After construction: ``t1`` (end time), ``ended`` (True when loading ended there, False at t_max),
    ``U1``, ``strain1`` (laboratory frame), ``first_harmonic`` = (int_{t0}^{t1} e sin(w t) dt,
    int_{t0}^{t1} e cos(w t) dt) with e the strain increment since t0 (laboratory frame),
    ``knots`` (the stored nodes).  Calling the piece at times t returns (U, strain rate, strain
    increment since t0), laboratory frame.
    """

    def __init__(self, ctx, yf, load, d, t0, U0, t_max):
        self.ctx, self.d, self.t0 = ctx, d, t0
        self.load = load
        self.lam = load.lam
        self.Y = yf.U_Y_in(ctx)
        self._omh = yf.one_minus_h_near_saturation(ctx)
        s = _stages(ctx)
        self.c, self.A, self.b, self._L1, self._L2 = collocation_tableau(ctx, s)
        self.order = 2 * s
        self.eps = ctx.eps
        self.tol = _TOL if not ctx.is_mp else ctx.eps * 1e3
        self._zmax = math.log(float(self.Y))
        if ctx.is_mp:
            obj = lambda x: np.array(x, dtype=object)  # noqa: E731
            self._w_arr, self._ds0_arr, self._dsm_arr = obj(load.w), obj(d * load.s0), obj(d * load.sm)
            self._Y_arr, self._lam_arr = obj(self.Y), obj(load.lam)
        q0 = self.Y - d * U0
        # at saturation (an abrupt h, or U_Y reached exactly) U stays there while loading: q = 0
        self._sat = not q0 > 0
        z0 = ctx.log(q0) if q0 > 0 else 0 * q0
        self._integrate(z0, t_max)

    # -- the right-hand side: z' = -R g(q), R = (s_d - Y + q)/lambda
    def _rhs(self, T, Z):
        ctx = self.ctx
        if ctx.is_mp:
            # arrays on the left of every operation: an mpf on the left tries (slowly) to convert the array
            q = ctx.exp(Z) if not self._sat else 0 * Z
            sn = ctx.sin(T * self._w_arr)
            R = (sn * self._ds0_arr + self._dsm_arr - self._Y_arr + q) / self._lam_arr
            if self._sat:
                return 0 * Z, R
            g = self._omh(q, -(q - self._Y_arr)) / q
            return -(R * g), R
        else:
            # q <= U_Y on the branch: a diverging iterate is clipped there (and the step refused)
            Zc = np.minimum(Z, self._zmax)
            q = np.exp(Zc)
            qg = np.exp(np.maximum(Zc, -690.0))   # g(q) -> its limit as q underflows
        if self._sat:
            q = 0 * q
        R = (self.d * (self.load.sm + self.load.s0 * ctx.sin(self.load.w * T)) - self.Y + q) / self.lam
        if self._sat:
            return 0 * Z, R
        g = self._omh(qg, self.Y - qg) / qg
        return -R * g, R

    def _step(self, t, z, h, want_harmonics=False, K0=None):
        """One collocation step from (t, z) of sizes h (arrays of one shape): (z1, dE, stage data, K) or None.

        ``K0``: a prediction of the stage derivatives (default: the derivative at the start).
        """
        ctx, A, b, c = self.ctx, self.A, self.b, self.c
        T = t[..., None] + h[..., None] * c
        if K0 is None:
            K, R = self._rhs(t[..., None] + 0 * c, z[..., None] + 0 * c)
        else:
            K = K0
        prev = None
        hh = h[..., None]
        for it in range(80):
            Z = z[..., None] + hh * np.dot(K, A.T)
            Kn, R = self._rhs(T, Z)
            delta = np.max(np.abs(np.asarray(ctx.to_float(hh * (Kn - K)) if ctx.is_mp else hh * (Kn - K))))
            K = Kn
            if not ctx.is_mp and not self._sat and not np.all(Z <= self._zmax + 1e-12):
                return None                      # left the branch: the step is too long
            scale = float(np.max(np.abs(ctx.to_float(Z) if ctx.is_mp else Z))) + 1.0
            if delta <= 2 * float(self.eps) * scale:
                break
            if prev is not None and it > 6 and delta > 0.7 * prev:
                if delta <= 1e3 * float(self.eps) * scale:   # stalled at rounding level
                    break
                return None
            prev = delta
        else:
            return None
        z1 = z + h * np.dot(K, b)
        dE = h * np.dot(R, b)
        if not want_harmonics:
            return z1, dE, None, K
        Est = hh * np.dot(R, A.T)            # E at the stages, relative to the step start
        w = self.load.w
        wT = T * (self._w_arr if ctx.is_mp else w)
        sn, cs = ctx.sin(wT), ctx.cos(wT)
        return z1, dE, (h * np.dot(sn, b), h * np.dot(cs, b), h * np.dot(Est * sn, b), h * np.dot(Est * cs, b)), K

    def _one(self, t, z, h, harm=False, K0=None):
        ctx = self.ctx
        r = self._step(ctx.array([t]), ctx.array([z]), ctx.array([h]), harm, None if K0 is None else K0[None, :])
        if r is None:
            return None
        z1, dE, hm, K = r
        return z1[0], dE[0], (None if hm is None else tuple(x[0] for x in hm)), K[0]

    def _g_end(self, t, z):
        """d s(t) - Y + q: the loading-frame strain rate times lambda (loading ends where it turns negative)."""
        ctx = self.ctx
        q = 0 * z if self._sat else ctx.exp(z)
        return self.d * (self.load.sm + self.load.s0 * ctx.sin(self.load.w * t)) - self.Y + q

    def _integrate(self, z0, t_max):
        ctx = self.ctx
        t, z, E, S, C = self.t0, z0, 0 * z0, 0 * z0, 0 * z0
        ts, zs, Es = [t], [z], [E]
        span = t_max - self.t0
        h = min(self.lam, span) / 32
        ended = False
        for _ in range(200000):
            if not t < t_max:
                break
            h = min(h, t_max - t)
            full = self._one(t, z, h)
            # the halves start from the full step's collocation polynomial (derivatives scaled by 1)
            a = self._one(t, z, h / 2, True, np.dot(self._L1, full[3])) if full is not None else None
            bb = self._one(t + h / 2, a[0], h - h / 2, True, np.dot(self._L2, full[3])) if a is not None else None
            if bb is None:
                h = h / 4
                if h < span * 1e-30:
                    raise NoConvergence("stress_oscillation: plastic step size underflow")
                continue
            z2 = bb[0]
            dE2 = a[1] + bb[1]
            ez = abs(ctx.to_float(full[0] - z2) if ctx.is_mp else full[0] - z2) / (1 + abs(float(z2)))
            eE = abs(ctx.to_float(full[1] - dE2) if ctx.is_mp else full[1] - dE2) / max(abs(float(E + dE2)), 1e-300)
            err = max(float(ez), float(eE)) / self.tol
            if err > 1:
                h = h * max(0.2, 0.8 * err ** (-1.0 / (self.order + 1)))
                continue
            tm = t + h / 2
            t1 = t + h if h < t_max - t else t_max
            # harmonic integrals over the two halves (E at each half's start carried in)
            sa, ca, Isa, Ica = a[2]
            sb, cb, Isb, Icb = bb[2]
            Em = E + a[1]
            S = S + E * sa + Isa + Em * sb + Isb
            C = C + E * ca + Ica + Em * cb + Icb
            if self._g_end(t1, z2) <= 0:
                # loading ends inside this step: locate R = 0 on fresh steps from the nodes t, tm,
                # then redo the step's harmonics up to it
                te = self._locate(t, z, tm, a[0], t1)
                S = S - (E * sa + Isa + Em * sb + Isb)
                C = C - (E * ca + Ica + Em * cb + Icb)
                if te > tm:
                    S, C = S + E * sa + Isa, C + E * ca + Ica
                    ts.append(tm)
                    zs.append(a[0])
                    Es.append(Em)
                    ta, za, Ea = tm, a[0], Em
                else:
                    ta, za, Ea = t, z, E
                if te > ta:
                    r = self._one(ta, za, te - ta, True)
                    sx, cx, Isx, Icx = r[2]
                    S, C = S + Ea * sx + Isx, C + Ea * cx + Icx
                    ts.append(te)
                    zs.append(r[0])
                    Es.append(Ea + r[1])
                t = te
                ended = True
                break
            ts += [tm, t1]
            zs += [a[0], z2]
            Es += [Em, E + dE2]
            t, z, E = t1, z2, E + dE2
            h = h * min(3.0, max(0.3, 0.8 * max(err, 1e-12) ** (-1.0 / (self.order + 1))))
        else:
            raise NoConvergence("stress_oscillation: too many plastic steps")
        if not ctx.is_mp:   # plain floats out of the numpy steps
            t, ts, zs, Es, S, C = float(t), [float(x) for x in ts], [float(x) for x in zs], \
                [float(x) for x in Es], float(S), float(C)
        self.t1, self.ended = t, ended
        self._ts, self._zs, self._Es = ts, zs, Es
        self._tsf = np.array([float(x) for x in ts])
        self.knots = tuple(ts)
        d = self.d
        self.U1 = d * (self.Y - (0 * zs[-1] if self._sat else ctx.exp(zs[-1])))
        self.strain1 = d * Es[-1]
        self.first_harmonic = (d * S, d * C)

    def _locate(self, t, z, tm, zm, t1):
        """The time in (t, t1] where d s - Y + q turns negative, to the working precision."""
        def g(x):
            if x == t:
                return self._g_end(t, z)
            if x <= tm:
                zx = self._one(t, z, x - t)[0]
            else:
                zx = self._one(tm, zm, x - tm)[0]
            return self._g_end(x, zx)

        lo, hi = t, t1
        glo, ghi = g(lo), g(hi)
        if glo <= 0:
            return lo
        side = 0
        tol = 4 * self.eps
        for _ in range(200):
            x = hi - ghi * (hi - lo) / (ghi - glo)
            if not (lo < x < hi):
                x = (lo + hi) / 2
            gx = g(x)
            if gx > 0:
                lo, glo = x, gx
                if side == 1:
                    ghi = ghi / 2
                side = 1
            else:
                hi, ghi = x, gx
                if side == -1:
                    glo = glo / 2
                side = -1
            if hi - lo <= tol * (abs(hi) + abs(t1 - t)):
                break
        return hi

    def __call__(self, times):
        """(U, strain rate, strain increment since t0) at ``times`` (laboratory frame), fresh steps from the nodes."""
        ctx = self.ctx
        t = ctx.array(times)
        shape = np.shape(t)
        flat = t.reshape(-1)
        tf = np.asarray(ctx.to_float(flat) if ctx.is_mp else flat, dtype=float)
        k = np.clip(np.searchsorted(self._tsf, tf, side="right") - 1, 0, len(self._ts) - 1)
        # a float64 image of an mp time may sit on the wrong side of a node: step back where needed
        ts = np.array(self._ts, dtype=object if ctx.is_mp else float)
        if ctx.is_mp:
            for i in range(len(flat)):
                while k[i] > 0 and flat[i] < ts[k[i]]:
                    k[i] -= 1
        ta = ts[k]
        za = np.array(self._zs, dtype=object if ctx.is_mp else float)[k]
        Ea = np.array(self._Es, dtype=object if ctx.is_mp else float)[k]
        h = flat - ta
        r = self._step(ta, za, h)
        if r is None:
            raise NoConvergence("stress_oscillation: evaluation step did not converge")
        z, dE = r[0], r[1]
        q = 0 * z if self._sat else ctx.exp(z)
        d = self.d
        U = d * (self.Y - q)
        rate = d * (d * (self.load.sm + self.load.s0 * ctx.sin(self.load.w * flat)) - self.Y + q) / self.lam
        E = d * (Ea + dE)
        return U.reshape(shape), rate.reshape(shape), E.reshape(shape)

    def harmonic(self, n, nodes=12):
        """(int e sin(n w t) dt, int e cos(n w t) dt) over the piece, e the strain increment since t0.

        n = 1: the integrals carried by the collocation.  Other n: Gauss-Legendre with ``nodes``
        points on every stored half step (the values by fresh steps, as everywhere).
        """
        if n == 1:
            return self.first_harmonic
        ctx = self.ctx
        ts = self._ts
        if ctx.is_mp:
            xs, ws = _legendre_nodes_mp(ctx.mp, nodes)
            xg = [(1 + x) / 2 for x in xs]
            wg = [w / 2 for w in ws]
        else:
            xg, wg = np.polynomial.legendre.leggauss(nodes)
            xg, wg = (xg + 1) / 2, wg / 2
        pts, wts = [], []
        kf = n * float(self.load.w)
        for a0, b0 in zip(ts[:-1], ts[1:]):
            if not b0 > a0:
                continue
            m = max(1, int(math.ceil(kf * float(b0 - a0) / 3)))   # sub-panels: 3 radians of sin(n w t) each
            for j in range(m):
                a = a0 + (b0 - a0) * j / m
                b = a0 + (b0 - a0) * (j + 1) / m if j + 1 < m else b0
                for x, w in zip(xg, wg):
                    pts.append(a + (b - a) * x)
                    wts.append((b - a) * w)
        if not pts:
            return 0 * self.t0, 0 * self.t0
        tt = ctx.array(pts)
        _, _, e = self(tt)
        wt = np.array(wts, dtype=object if ctx.is_mp else float)
        k = n * self.load.w
        arg = tt * (self._w_arr * n if ctx.is_mp else k)
        return np.dot(wt, e * ctx.sin(arg)), np.dot(wt, e * ctx.cos(arg))
