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
float64, more in mp), its stage equations solved by fixed-point iteration in
float64 (the problem is not stiff on the steps taken) and by simplified Newton
in mp (the Jacobian in float64, the tableau products in integer fixed point),
the step size controlled by step doubling, every accepted step stored as its
two half steps.  In mp a piece that starts at U = 0 where h is not analytic
(a power law of non-integer n: U - U(t0) has powers of (t - t0)^(1/2)) is
integrated in x with t = t0 + x^2, where the solution is smooth.  A value at any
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

from ..context import FLOAT64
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

    Chosen with the fixed-point stage solver (at 30 digits 10 stages took 3.7 s for a half period
    of the linear h at omega lambda = 0.1, against 5.0 s for 14 and 7.2 s for 18).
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
        # the strain error of a step is measured against the strain accumulated, but never against less
        # than 1e-3 of the strain scale of the load (a piece that starts near the end of loading adds a
        # strain below rounding, whose relative error cannot shrink with the step)
        self._E_floor = 1e-3 * (abs(float(load.s0)) + abs(float(load.sm))) + 1e-300
        if ctx.is_mp:
            self._omh64 = yf.one_minus_h_near_saturation(FLOAT64)
            self._Y64, self._lam64 = float(self.Y), float(load.lam)
            w64, s064, sm64 = float(load.w), float(d * load.s0), float(d * load.sm)
            self._d64s = lambda T: sm64 + s064 * np.sin(w64 * T)  # noqa: E731
            self._A64 = np.array([[float(x) for x in row] for row in self.A])
            from mpmath.libmp import to_fixed

            Q = ctx.mp.prec + 10
            self._Aint = ([[to_fixed(x._mpf_, Q) for x in row] for row in self.A], Q)
            obj = lambda x: np.array(x, dtype=object)  # noqa: E731
            self._w_arr, self._ds0_arr, self._dsm_arr = obj(load.w), obj(d * load.s0), obj(d * load.sm)
            self._Y_arr, self._lam_arr = obj(self.Y), obj(load.lam)
        q0 = self.Y - d * U0
        # at saturation (an abrupt h, or U_Y reached exactly) U stays there while loading: q = 0
        self._sat = not q0 > 0
        # mp, a start at U = 0 where h is not analytic (a power law of non-integer n): U - U(t0) has
        # powers of (t - t0)^(1/2) (u^1.5 ~ (t - t0)^1.5), so the piece is integrated in x with
        # t = t0 + x^2, in which U is smooth (as the reference solution does for n < 2)
        self._sub = bool(ctx.is_mp and not self._sat and U0 == 0 and not yf.h_analytic_at_zero())
        z0 = ctx.log(q0) if q0 > 0 else 0 * q0
        self._integrate(z0, t_max)

    def _tmap(self, x):
        """The time at the integration variable x: x itself, or t0 + x^2 under the substitution."""
        if not self._sub:
            return x
        return x * x + self.t0

    def _xmap(self, t):
        """The integration variable at time t (the inverse of :meth:`_tmap`, t >= t0)."""
        if not self._sub:
            return t
        d = t - self.t0
        return self.ctx.sqrt(d) if d > 0 else 0 * d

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
            # 1 - h element by element: a family's constants (mpf) times an object array would go
            # through mpmath's conversion attempt (a repr of the array) on every operation
            Y, omh = self.Y, self._omh
            g = np.array([omh(x, Y - x) / x for x in q.reshape(-1)], dtype=object).reshape(q.shape)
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

    def _step(self, t, z, h, want_harmonics=False, K0=None, harm_n=1):
        """One collocation step from (t, z) of sizes h (arrays of one shape): (z1, dE, stage data, K) or None.

        ``K0``: a prediction of the stage derivatives (default: the derivative at the start).
        """
        ctx, A, b, c = self.ctx, self.A, self.b, self.c
        X = t[..., None] + h[..., None] * c
        T = X
        Jst = None
        if self._sub:   # t = t0 + x^2: dz/dx = 2 x dz/dt, dE = 2 x R dx
            T = self._tmap(X)
            Jst = X * 2
        if K0 is None:
            T0 = self._tmap(t[..., None] + 0 * c)
            K, R = self._rhs(T0, z[..., None] + 0 * c)
            if Jst is not None:
                K = K * (t[..., None] * 2 + 0 * c)
        else:
            K = K0
        prev = None
        hh = h[..., None]
        if ctx.is_mp:
            K, R = self._newton(T, z, h, K, Jst)
            if K is None:
                return None
            if Jst is not None:
                R = R * Jst          # dE/dx
        else:
            for it in range(80):
                Z = z[..., None] + hh * np.dot(K, A.T)
                Kn, R = self._rhs(T, Z)
                delta = np.max(np.abs(hh * (Kn - K)))
                K = Kn
                if not self._sat and not np.all(Z <= self._zmax + 1e-12):
                    return None                      # left the branch: the step is too long
                scale = float(np.max(np.abs(Z))) + 1.0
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
        if harm_n != 1:
            wT = wT * harm_n
        sn, cs = ctx.sin(wT), ctx.cos(wT)
        if Jst is not None:   # dt = 2 x dx
            sn, cs = sn * Jst, cs * Jst
        return z1, dE, (h * np.dot(sn, b), h * np.dot(cs, b), h * np.dot(Est * sn, b), h * np.dot(Est * cs, b)), K

    def _f64(self, T, Z):
        """The right-hand side -R g(q) in float64 (for the Jacobian of the mp stage equations)."""
        if self._sat:
            return 0 * Z
        q = np.exp(np.clip(Z, -700.0, self._zmax))
        R = (self._d64s(T) - self._Y64 + q) / self._lam64
        return -R * (self._omh64(q, self._Y64 - q) / q)

    def _newton(self, T, z, h, K, Jst=None):
        """Stage derivatives K of one mp step by simplified Newton: (K, R) at convergence, (None, None) if not.

        The stage equations K_i = f(T_i, z + h sum_j A_ij K_j) have the Jacobian
        I - h diag(df/dz(T_i, Z_i)) A; it is formed in float64 (central differences of the
        float64 right-hand side at the current stages, ~1e-8 relative) on the first iterations
        and while the residual is large, so each iteration gains ~7 digits against ~1 of the
        fixed-point iteration.
        """
        ctx = self.ctx
        hh = h[..., None]
        Af = self._A64
        hf = np.asarray(ctx.to_float(h), dtype=float)
        Tf = np.asarray(ctx.to_float(T), dtype=float)
        Jf = None if Jst is None else np.asarray(ctx.to_float(Jst), dtype=float)
        s = len(self.c)

        def jacobian_inverse(Z):
            Zf = np.asarray(ctx.to_float(Z), dtype=float)
            dz = 1e-6 * np.maximum(1.0, np.abs(Zf))
            fz = (self._f64(Tf, Zf + dz) - self._f64(Tf, Zf - dz)) / (2 * dz)
            if Jf is not None:
                fz = fz * Jf
            return np.linalg.inv(np.eye(s) - hf[..., None, None] * fz[..., :, None] * Af)

        prev = None
        eps = self.eps
        hh_eps = hh / eps
        # eps/h (0 on a step of length 0, where any K gives the same Z)
        eps_h = np.array([1 / x if x else 0 * x for x in hh_eps.reshape(-1)], dtype=object).reshape(hh.shape)
        for it in range(30):
            Z = z[..., None] + hh * self._dotA(K)
            F, R = self._rhs(T, Z)
            if Jst is not None:
                F = F * Jst
            r = K - F
            hr = np.asarray(ctx.to_float(hh_eps * r), dtype=float)   # h r in units of eps
            delta = float(np.max(np.abs(hr)))
            scale = float(np.max(np.abs(np.asarray(ctx.to_float(Z), dtype=float)))) + 1.0
            if delta <= 2 * scale:
                return F, R
            if prev is not None and it > 2 and delta > 0.5 * prev:
                if delta <= 1e3 * scale:     # stalled at rounding level
                    return F, R
                return None, None
            prev = delta
            if it < 3 or delta > 1e8 * scale:
                # the Jacobian at the current stages while they are far from converged (a long
                # evaluation step from a constant predictor); then kept
                try:
                    Minv = jacobian_inverse(Z)
                except np.linalg.LinAlgError:
                    return None, None
            # the correction needs the Jacobian's ~8 digits only: solved in float64, applied in mp
            corr = np.matmul(Minv, hr[..., None])[..., 0]
            K = K - np.array([ctx.mpf(float(x)) for x in corr.reshape(-1)], dtype=object).reshape(K.shape) * eps_h
        return None, None

    def _dotA(self, K):
        """np.dot(K, A.T) in mp by integer fixed-point dot products (exact products, one rounding per sum).

        Each row of K is scaled by its largest entry to prec + 8 bits below it; the tableau is held
        as integers of prec + 10 bits.  Some 20 times faster than the object-array product.
        """
        from mpmath.libmp import from_man_exp, to_fixed

        m = self.ctx.mp
        prec, mk = m.prec, m.make_mpf
        Aint, Q = self._Aint
        s = len(Aint)
        Kf = K.reshape(-1, s)
        out = np.empty(Kf.shape, dtype=object)
        for n, row in enumerate(Kf):
            tups = [x._mpf_ for x in row]
            e = max((t[2] + t[3] for t in tups if t[1]), default=None)
            if e is None:
                out[n, :] = [m.zero] * s
                continue
            P = prec + 8 - e
            ints = [to_fixed(t, P) for t in tups]
            sh = -(P + Q)
            out[n, :] = [mk(from_man_exp(sum(a * k for a, k in zip(Ai, ints)), sh, prec, "n")) for Ai in Aint]
        return out.reshape(K.shape)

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
        # t, ts, t_max, h, ...: the integration variable x (the time unless substituted)
        ctx = self.ctx
        h = min(self.lam, t_max - self.t0) / 32
        if self._sub:
            h = ctx.sqrt(h)
        t_max = self._xmap(t_max)
        t, z, E, S, C = self._xmap(self.t0), z0, 0 * z0, 0 * z0, 0 * z0
        ts, zs, Es = [t], [z], [E]
        Ks = []            # the stage derivatives of the step from each node to the next
        span = t_max - t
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
            eE = abs(ctx.to_float(full[1] - dE2) if ctx.is_mp else full[1] - dE2) / max(abs(float(E + dE2)), self._E_floor)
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
            if self._g_end(self._tmap(t1), z2) <= 0:
                # loading ends inside this step: locate R = 0 on fresh steps from the nodes t, tm,
                # then redo the step's harmonics up to it
                te = self._locate(t, z, tm, a[0], t1)
                S = S - (E * sa + Isa + Em * sb + Isb)
                C = C - (E * ca + Ica + Em * cb + Icb)
                if te > tm:
                    S, C = S + E * sa + Isa, C + E * ca + Ica
                    ts.append(tm)
                    Ks.append(a[3])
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
                    Ks.append(r[3])
                    zs.append(r[0])
                    Es.append(Ea + r[1])
                t = te
                ended = True
                break
            ts += [tm, t1]
            Ks += [a[3], bb[3]]
            zs += [a[0], z2]
            Es += [Em, E + dE2]
            t, z, E = t1, z2, E + dE2
            h = h * min(3.0, max(0.3, 0.8 * max(err, 1e-12) ** (-1.0 / (self.order + 1))))
        else:
            raise NoConvergence("stress_oscillation: too many plastic steps")
        if not ctx.is_mp:   # plain floats out of the numpy steps
            t, ts, zs, Es, S, C = float(t), [float(x) for x in ts], [float(x) for x in zs], \
                [float(x) for x in Es], float(S), float(C)
        self._xs, self._Ks = ts, Ks
        self._xsf = np.array([float(x) for x in ts])
        if self._sub:
            t, ts = self._tmap(t), [self._tmap(x) for x in ts]
        self.t1, self.ended = t, ended
        self._ts, self._zs, self._Es = ts, zs, Es
        self.knots = tuple(ts)
        d = self.d
        self.U1 = d * (self.Y - (0 * zs[-1] if self._sat else ctx.exp(zs[-1])))
        self.strain1 = d * Es[-1]
        self.first_harmonic = (d * S, d * C)

    def _locate(self, t, z, tm, zm, t1):
        """The time in (t, t1] where d s - Y + q turns negative, to the working precision."""
        def g(x):
            if x == t:
                return self._g_end(self._tmap(t), z)
            if x <= tm:
                zx = self._one(t, z, x - t)[0]
            else:
                zx = self._one(tm, zm, x - tm)[0]
            return self._g_end(self._tmap(x), zx)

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
            # mp: also done when the secant correction from x is below the tolerance (the
            # one-sided regula falsi otherwise takes ~60 fresh steps at 30 digits to close the bracket)
            if self.ctx.is_mp and ghi != glo and \
                    abs(gx) * (hi - lo) <= tol * (abs(hi) + abs(t1 - t)) * abs(ghi - glo):
                return x
        return hi

    def __call__(self, times):
        """(U, strain rate, strain increment since t0) at ``times`` (laboratory frame), fresh steps from the nodes."""
        ctx = self.ctx
        t = ctx.array(times)
        shape = np.shape(t)
        flat = t.reshape(-1)
        if self._sub:
            flat_t, flat = flat, np.array([self._xmap(x) for x in flat], dtype=object)
        tf = np.asarray(ctx.to_float(flat) if ctx.is_mp else flat, dtype=float)
        k = np.clip(np.searchsorted(self._xsf, tf, side="right") - 1, 0, len(self._xs) - 1)
        # a float64 image of an mp time may sit on the wrong side of a node: step back where needed
        ts = np.array(self._xs, dtype=object if ctx.is_mp else float)
        if ctx.is_mp:
            for i in range(len(flat)):
                while k[i] > 0 and flat[i] < ts[k[i]]:
                    k[i] -= 1
        ta = ts[k]
        za = np.array(self._zs, dtype=object if ctx.is_mp else float)[k]
        Ea = np.array(self._Es, dtype=object if ctx.is_mp else float)[k]
        h = flat - ta
        r = self._step(ta, za, h, K0=self._predict(k, h)) if ctx.is_mp else None
        if r is None:
            r = self._step(ta, za, h)
        if r is None:
            raise NoConvergence("stress_oscillation: evaluation step did not converge")
        z, dE = r[0], r[1]
        q = 0 * z if self._sat else ctx.exp(z)
        d = self.d
        U = d * (self.Y - q)
        if self._sub:
            flat = flat_t
        rate = d * (d * (self.load.sm + self.load.s0 * ctx.sin(self.load.w * flat)) - self.Y + q) / self.lam
        E = d * (Ea + dE)
        return U.reshape(shape), rate.reshape(shape), E.reshape(shape)

    def _predict(self, k, h):
        """mp: stage derivatives of steps of sizes h from the nodes k, from the stored step of each node.

        The collocation polynomial of the stored step (its derivatives at the nodes c_j) evaluated
        in float64 at the new stages (h/H) c_i: a predictor good to ~1e-16, so that the Newton
        solve of an evaluation step takes two or three iterations instead of six from a constant.
        None when a node has no stored step (the end of the piece).
        """
        ctx, Ks, xs = self.ctx, self._Ks, self._xsf
        if len(Ks) == 0 or np.any(k >= len(Ks)):
            return None
        c = np.asarray(ctx.to_float(self.c), dtype=float)
        H = xs[k + 1] - xs[k]
        if np.any(H <= 0):
            return None
        theta = np.asarray(ctx.to_float(h), dtype=float) / H
        Y = theta[:, None] * c[None, :]                      # (n, s): the new stages in the stored step
        s = len(c)
        L = np.ones(Y.shape + (s,))
        for j in range(s):
            for m in range(s):
                if m != j:
                    L[..., j] *= (Y - c[m]) / (c[j] - c[m])
        Kf = np.array([[float(x) for x in Ks[i]] for i in k])
        P = np.einsum("nij,nj->ni", L, Kf)
        return np.array([ctx.mpf(float(x)) for x in P.reshape(-1)], dtype=object).reshape(P.shape)

    def harmonic(self, n, nodes=12, carried=True):
        """(int e sin(n w t) dt, int e cos(n w t) dt) over the piece, e the strain increment since t0.

        n = 1 (and ``carried``): the integrals carried by the collocation.  Otherwise, in mp and
        ``carried``, each stored half step spanning at most 0.09 s radians of sin(n w t) redone as one
        collocation step with the n-th harmonic quadrature.  The rest (everything in float64 or
        when not ``carried``, an independent quadrature): Gauss-Legendre with ``nodes`` points on
        the stored half steps (the values by fresh steps, as everywhere; in the variable x of
        t = t0 + x^2 when the piece is substituted).
        """
        if n == 1 and carried:
            return self.first_harmonic
        ctx = self.ctx
        ts = self._xs      # panels in the integration variable (t = t0 + x^2 under the substitution)
        S = C = 0 * self.t0
        if ctx.is_mp and carried:
            # mp: a stored half step spanning <= 0.09 s radians of sin(n w t) is integrated by its
            # own collocation step redone with the n-th harmonic quadrature (one Newton iteration
            # from its stored stages) instead of fresh steps at Gauss nodes.  The s-point Gauss rule
            # errs by ~(e a/(4 s))^(2 s) on sin over 2a radians: 10^(-dps) at 2a = 0.09 s, s = dps/3
            rest = []
            kf = n * float(self.load.w)
            span_max = 0.09 * len(self.c)
            for k in range(len(self._Ks)):
                a0, b0 = ts[k], ts[k + 1]
                if not b0 > a0:
                    continue
                if kf * float(self._tmap(b0) - self._tmap(a0)) > span_max:
                    rest.append((a0, b0))
                    continue
                r = self._step(ctx.array([a0]), ctx.array([self._zs[k]]), ctx.array([b0 - a0]), True,
                               self._Ks[k][None, :], harm_n=n)
                if r is None:
                    rest.append((a0, b0))
                    continue
                sa, ca, Isa, Ica = (x[0] for x in r[2])
                S, C = S + self._Es[k] * sa + Isa, C + self._Es[k] * ca + Ica
            S, C = self.d * S, self.d * C
            pairs = rest
        else:
            pairs = list(zip(ts[:-1], ts[1:]))
        if ctx.is_mp:
            xs, ws = _legendre_nodes_mp(ctx.mp, nodes)
            xg = [(1 + x) / 2 for x in xs]
            wg = [w / 2 for w in ws]
        else:
            xg, wg = np.polynomial.legendre.leggauss(nodes)
            xg, wg = (xg + 1) / 2, wg / 2
        pts, wts = [], []
        kf = n * float(self.load.w)
        for a0, b0 in pairs:
            if not b0 > a0:
                continue
            m = max(1, int(math.ceil(kf * float(self._tmap(b0) - self._tmap(a0)) / 3)))   # 3 radians of sin(n w t)
            for j in range(m):
                a = a0 + (b0 - a0) * j / m
                b = a0 + (b0 - a0) * (j + 1) / m if j + 1 < m else b0
                for x, w in zip(xg, wg):
                    xx = a + (b - a) * x
                    pts.append(self._tmap(xx))
                    wts.append((b - a) * w * (2 * xx if self._sub else 1))
        if not pts:
            return S, C
        tt = ctx.array(pts)
        _, _, e = self(tt)
        wt = np.array(wts, dtype=object if ctx.is_mp else float)
        k = n * self.load.w
        arg = tt * (self._w_arr * n if ctx.is_mp else k)
        return S + np.dot(wt, e * ctx.sin(arg)), C + np.dot(wt, e * ctx.cos(arg))
