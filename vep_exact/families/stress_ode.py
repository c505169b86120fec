"""The generic half period of a stress oscillation: elastic pieces in closed form, plastic pieces by collocation.

Under the imposed stress sigma0 sin(omega t), s(t) = sigma0 sin(omega t)/mu,
the loading kinetics (paper, eqs. ``eq:stresselasticviscous`` and
``eq-evol-u-smooth``) read lambda dU/dt = (s(t) - U)(1 - h(U)), which has no
closed form for a smooth h.  The plastic (loading) pieces are integrated in
the log of the saturation distance by Gauss-Legendre collocation
(``SaturationPiece`` of :mod:`vep_exact.families.gauss_collocation`, the same code
in float64 and in mp, for every yield function); the elastic pieces (unloading,
or loading below U_y) solve lambda dU/dt = s - U in closed form
(:class:`~vep_exact.stress_segments.SineStress`) and form one segment between
two plastic pieces.  Elastic events (U = 0, |U| = U_y, rate reversal) are
bracketed on a grid of 64 points and bisected to the working precision; the U
reached at U = 0 or |U| = U_y is set to that value exactly.

This is the fallback of
:meth:`~vep_exact.families.base.YieldFunction.stress_oscillation_half`.
"""

from __future__ import annotations

from ..errors import NoConvergence
from ..stress_segments import Segment
from .gauss_collocation import SaturationPiece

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


def numerical_oscillation_half(yf, load, u0, ctx, t_end=None):
    """Segments of [0, T/2] (or [0, t_end]) from U(0) = u0 under ``load`` (a SineStress) for ``yf``.

    Returns a list of :class:`~vep_exact.stress_segments.Segment` (strain counted from each start),
    elastic and plastic alternately (no two elastic segments in a row, none of zero length).
    """
    Uy = yf.U_y_in(ctx)
    s0, w = load.s0, load.w
    T2 = load.T2 if t_end is None else t_end
    cos = ctx.cos
    tol = 16 * ctx.eps
    segs = []
    t, U = 0 * T2, u0
    el_start = None          # (t, U) where the current elastic stretch began
    for _guard in range(400):
        if not t < T2:
            break
        r = load.s(t) - U
        if ctx.fabs(r) <= 64 * ctx.eps * (s0 + ctx.fabs(load.sm) + ctx.fabs(U)):
            r = s0 * w * cos(w * t)           # at a rate reversal: the direction just after t
        d = 1 if r > 0 else -1
        if d * U >= 0 and d * U >= Uy:
            if el_start is not None:
                segs.append(_elastic(load, el_start, t))
                el_start = None
            # plastic loading: lambda U' = (s - U)(1 - h(d U)), until s - U changes sign
            piece = SaturationPiece(ctx, yf, load, d, t, U, T2)
            segs.append(Segment("plastic", t, piece.t1, U, piece, U1=piece.U1, strain1=piece.strain1))
            t, U = piece.t1, piece.U1
            continue
        # elastic: ends at U = 0 while unloading, |U| = U_y while loading,
        # or when s - U changes sign at |U| >= U_y (unloading turns into plastic loading)
        if el_start is None:
            el_start = (t, U)
        f = load.elastic(*el_start)
        best, what = T2, None
        checks = ((lambda tt: f(tt), "zero"),                            # U crosses 0
                  (lambda tt, d=d: d * (load.s(tt) - f(tt)), "reversal"),  # the strain rate changes sign
                  (lambda tt: ctx.fabs(f(tt)) - Uy, "yield"))              # |U| reaches U_y
        for g, kind in checks:
            if kind == "yield" and not Uy > 0:
                continue
            te = _scan(ctx, g, t, T2, tol)
            if te is not None and te > t and te < best:
                best, what = te, kind
        Ub = f(best)
        if what == "zero":
            Ub = 0 * Ub
        elif what == "yield" and ctx.fabs(Ub) >= Uy * (1 - 1e3 * ctx.eps) and d * Ub > 0:
            Ub = d * Uy
        t, U = best, Ub
    else:
        raise NoConvergence("stress_oscillation: too many regime changes in a half period")
    if el_start is not None:
        segs.append(_elastic(load, el_start, T2))
    return segs


def _elastic(load, start, tb):
    """The elastic segment on [ta, tb) from (ta, Ua): one closed form, whatever events it crossed."""
    return load.elastic_segment(start[0], tb, start[1])
