"""The generic half period of a stress oscillation: plastic pieces by an ODE solver.

Under the imposed stress sigma0 sin(omega t), s(t) = sigma0 sin(omega t)/mu,
the loading kinetics (paper, eqs. ``eq:stresselasticviscous`` and
``eq-evol-u-smooth``) read lambda dU/dt = (s(t) - U)(1 - h(U)), which has no
closed form for a smooth h.  The plastic (loading) pieces are integrated by
DOP853 (scipy, rtol 1e-13) in float64 and by mpmath's Taylor-series odefun in
an mp context (which needs h analytic on the branch:
:meth:`~vep_exact.families.base.YieldFunction.loading_h_function`); the
elastic pieces stay in closed form
(:class:`~vep_exact.stress_segments.SineStress`).  Segment ends (U = 0, rate
reversal, |U| = U_y, end of loading) are bracketed on a grid of 64 points per
piece and bisected to the working precision.

This is the fallback of
:meth:`~vep_exact.families.base.YieldFunction.stress_oscillation_half`.
"""

from __future__ import annotations

import math

from ..errors import InvalidParameter, NoConvergence
from ..stress_segments import Segment

__all__ = ["numerical_oscillation_half"]


def _refine(ctx, g, lo, hi, tol):
    """The end of a sign change of g in [lo, hi] to tol (1 + |hi|), by bisection.

    Not ctx.findroot: g may be non-smooth (|U| - U_y) and its sign change either way, and the
    tolerance is absolute near t = 0.
    """
    glo = g(lo)
    for _ in range(300):
        mid = (lo + hi) / 2
        gm = g(mid)
        if (gm > 0) == (glo > 0) and gm != 0:
            lo, glo = mid, gm
        else:
            hi = mid
        if hi - lo <= tol * (1 + ctx.fabs(hi)):
            break
    return hi


def _scan(ctx, g, ta, tb, tol, n=64):
    """First sign change of g on (ta, tb] away from a zero at ta; None if none."""
    h = (tb - ta) / n
    prev = g(ta + h * 1e-6) if g(ta) == 0 else g(ta)
    tp = ta
    for k in range(1, n + 1):
        tk = ta + k * h if k < n else tb
        gk = g(tk)
        if (gk > 0) != (prev > 0) or gk == 0:
            return _refine(ctx, g, tp, tk, tol)
        tp, prev = tk, gk
    return None


def _plastic_piece(ctx, hb, load, t, U, d, tol):
    """Plastic loading from (t, U) in direction d until s - U changes sign (or T/2): (tb, evaluator of (U, strain))."""
    s0, w, lam, T2 = load.s0, load.w, load.lam, load.T2
    if ctx.is_mp:  # mpmath's Taylor-series ODE solver to the working precision; float64 uses DOP853
        m = ctx.mp
        F = lambda tt, y: [(s0 * m.sin(w * tt) - y[0]) * (1 - hb(d * y[0])) / lam,  # noqa: E731
                           (s0 * m.sin(w * tt) - y[0]) / lam]
        sol = m.odefun(F, t, [U, 0 * U])
        te = _scan(ctx, lambda tt: d * (s0 * m.sin(w * tt) - sol(tt)[0]), t, T2, tol)
        return (T2 if te is None else te), (lambda tt: tuple(sol(tt)))
    from scipy.integrate import solve_ivp

    def F(tt, y):
        r_ = (s0 * math.sin(w * tt) - y[0]) / lam
        return [r_ * (1 - hb(d * y[0])), r_]

    def end(tt, y):
        return d * (s0 * math.sin(w * tt) - y[0])
    end.terminal = True
    end.direction = -1
    atol = 1e-16 * max(abs(float(s0)), 1e-300)
    sol = solve_ivp(F, (float(t), float(T2)), [float(U), 0.0], method="DOP853", rtol=1e-13,
                    atol=[atol, atol], dense_output=True, events=end)
    tb = sol.t_events[0][0] if len(sol.t_events[0]) else float(T2)
    return tb, (lambda tt: tuple(sol.sol(float(tt))))


def numerical_oscillation_half(yf, load, u0, ctx):
    """Segments of [0, T/2] from U(0) = u0 under ``load`` (a SineStress) for the yield function ``yf``.

    Returns a list of :class:`~vep_exact.stress_segments.Segment` (strain counted from each start).
    """
    Uy = yf.U_y_in(ctx)
    hb = yf.loading_h_function(ctx)
    if hb is None:
        raise InvalidParameter(f"stress_oscillation at dps: the {yf.kind} yield function is not analytic "
                               "on its branch (use float64)")
    s0, w, T2 = load.s0, load.w, load.T2
    cos = ctx.cos
    tol = 16 * ctx.eps
    segs = []
    t, U = 0 * T2, u0
    # the rate reversal is located to the ODE's accuracy in float64, to the working precision in mp
    rtol_ev = 1e-11 if not ctx.is_mp else ctx.eps * 1e4
    for _guard in range(60):
        if not t < T2:
            break
        r = load.s(t) - U
        if ctx.fabs(r) <= rtol_ev * s0:
            r = s0 * w * cos(w * t)           # at a rate reversal: the direction just after t
        d = 1 if r > 0 else -1
        loading = d * U >= 0
        if loading and d * U >= Uy:
            # plastic loading: lambda U' = (s - U)(1 - h(d U)), until s - U changes sign
            tb, ev = _plastic_piece(ctx, hb, load, t, U, d, tol)

            def evaluate(tt, ev=ev):
                Ut, e = ev(tt)
                return Ut, load.rate(tt, Ut), e

            U1 = ev(tb)[0]
            segs.append(Segment("plastic", t, tb, U, evaluate, U1=U1))
            t, U = tb, U1
            continue
        # elastic: closed form; ends at U = 0 while unloading, |U| = U_y while loading,
        # or when s - U changes sign at |U| >= U_y (unloading turns into plastic loading)
        f = load.elastic(t, U)
        cands = []
        for g in (lambda tt: f(tt),                              # U crosses 0
                  lambda tt, d=d: d * (load.s(tt) - f(tt)),      # the strain rate changes sign
                  lambda tt: ctx.fabs(f(tt)) - Uy):              # |U| reaches U_y
            te = _scan(ctx, g, t, T2, tol)
            if te is not None and te > t:
                cands.append(te)
        tb = min(cands) if cands else T2

        def evaluate(tt, f=f, Ua=U):
            Ut = f(tt)
            return Ut, load.rate(tt, Ut), Ut - Ua

        segs.append(Segment("elastic", t, tb, U, evaluate))
        t, U = tb, f(tb)
    else:
        raise NoConvergence("stress_oscillation: too many regime changes in a half period")
    return segs
