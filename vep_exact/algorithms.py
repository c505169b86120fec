"""The algorithm layer of the number contexts: root finding and series summation, each written once.

Like mpmath's ``ctx.findroot`` / ``ctx.nsum``, the algorithms here know
nothing about foams: they take a context (:mod:`vep_exact.context`) and
touch numbers only through it, so the same code runs vectorised in float64
and on object arrays of ``mpf`` at any precision.  The contexts expose them
as methods (``ctx.findroot``, ``ctx.series_sum``); every stopping rule
lives here, one per algorithm, scaled by the context's ``eps``:

* :func:`findroot` stops when two consecutive safeguarded Newton steps are
  below ``tol |x|`` (``tol = 4 eps`` by default; a bracket shrunk to
  ``2 tol |x|`` counts as such a step), or where f = 0 exactly.  Newton converges
  quadratically, so the error left after the second small step is far below
  ``tol``.
* :func:`series_sum` stops when a term is below ``eps / 8`` of the partial
  sum (for series whose terms decrease at least geometrically with ratio
  below 1/2 from there on, the neglected tail is then below ``eps / 8`` too).

The quadrature of the library (graded Gauss-Legendre panels) is
:mod:`vep_exact.quadrature`.
"""

from __future__ import annotations

import numpy as np

from .errors import NoConvergence

__all__ = ["findroot", "expand_bracket", "regula_falsi", "series_sum", "SERIES_STOP"]

#: a series stops when |term| <= SERIES_STOP * eps * |partial sum|
SERIES_STOP = 0.125


def _all(ctx, cond):
    return bool(np.all(np.asarray(cond, dtype=bool)))


def _finite(ctx, x):
    return np.asarray(np.isfinite(np.asarray(ctx.to_float(x), dtype=float)), dtype=bool)


def expand_bracket(ctx, f, fixed, moving, *, increasing=True, factor=2, maxiter=200, what="root"):
    """Move the end ``moving`` of a bracket away from ``fixed`` until f changes sign across it, vectorised.

    The end moves to fixed + factor (moving - fixed) per iteration; returns the new end.
    """
    moving = ctx.array(moving)
    sign = 1 if increasing else -1
    upper = np.asarray(moving > fixed, dtype=bool)
    for _ in range(maxiter):
        with np.errstate(all="ignore"):
            fm = sign * f(moving)
        done = np.where(upper, np.asarray(fm > 0, dtype=bool), np.asarray(fm < 0, dtype=bool))
        if np.all(done):
            return moving
        moving = ctx.where(done, moving, fixed + factor * (moving - fixed))
    raise NoConvergence(f"{what}: could not bracket the root")


def findroot(ctx, f, lo, hi, *, df=None, x0=None, increasing=True, tol=None, maxiter=200, what="root"):
    """Root of a monotone function in the bracket [lo, hi], vectorised: safeguarded Newton with bisection.

    Parameters
    ----------
    ctx : a number context (``FLOAT64`` or ``mp(dps)``)
    f : callable, f(x) -> values of the shape of x
    lo, hi : finite arrays (or numbers) bracketing the root (see :func:`expand_bracket`)
    df : callable or None
        f'(x); without it every step is a bisection.
    x0 : start (default the midpoint of the bracket; a start outside it is replaced by the midpoint)
    increasing : whether f increases through the root (f(lo) <= 0 <= f(hi))
    tol : relative tolerance on x (default 4 eps of the context)
    maxiter : iteration cap; reaching it raises :class:`NoConvergence` naming ``what``

    Returns
    -------
    x with f(x) = 0 to the tolerance, of the broadcast shape of lo, hi and x0.
    """
    tol = 4 * ctx.eps if tol is None else tol
    lo, hi = np.broadcast_arrays(ctx.array(lo), ctx.array(hi))
    lo, hi = lo.copy(), hi.copy()
    x = (lo + hi) / 2
    if x0 is not None:
        x0 = ctx.array(x0) + 0 * x
        x = ctx.where(np.asarray((x0 >= lo) & (x0 <= hi), dtype=bool), x0, x)
    sign = 1 if increasing else -1
    quiet = np.zeros(np.shape(x), dtype=int)
    for _ in range(maxiter):
        with np.errstate(all="ignore"):
            fx = f(x)
        root = np.asarray(fx == 0, dtype=bool)
        lo = ctx.where(np.asarray(sign * fx < 0, dtype=bool), x, lo)
        hi = ctx.where(np.asarray(sign * fx > 0, dtype=bool), x, hi)
        if df is None:
            xn = (lo + hi) / 2
            tiny = np.zeros(np.shape(x), dtype=bool)
        else:
            with np.errstate(all="ignore"):
                step = fx / df(x)
                xn = x - step
            ok = _finite(ctx, xn)
            tiny = ok & np.asarray(ctx.fabs(ctx.where(ok, step, 0 * x)) <= tol * ctx.fabs(x), dtype=bool)
            inside = ok & np.asarray((xn > lo) & (xn < hi), dtype=bool)
            # a step below the tolerance that rounding puts on an edge of the bracket is convergence, not a
            # reason to bisect (a bisection restarts from the middle of the bracket, far from the root)
            xn = ctx.where(inside | tiny, xn, (lo + hi) / 2)
        xn = ctx.where(root, x, xn)
        small = np.asarray(ctx.fabs(xn - x) <= tol * ctx.fabs(xn), dtype=bool) | tiny | root
        x = xn
        # a bracket narrower than the tolerance counts like a small step: the iteration still has to be
        # quiet twice (a Newton step from the bracket's end then lands on the root, not just near it)
        narrow = np.asarray(hi - lo <= 2 * tol * ctx.fabs(x), dtype=bool)
        quiet = np.where(small | narrow, quiet + 1, 0)
        if np.all((quiet >= 2) | root):
            return x
    raise NoConvergence(f"{what} did not converge in {maxiter} iterations")


def regula_falsi(ctx, f, lo, hi, f_lo, f_hi, *, xtol, ftol, increasing=True, maxiter=400):
    """A root of the monotone scalar f in [lo, hi] (f_lo = f(lo), f_hi = f(hi) of opposite signs) by the
    Illinois regula falsi: no derivative, one value of f per step (for an f whose every value is costly).

    The secant point of the bracket (its midpoint where that falls outside or f_lo = f_hi); an end kept
    twice in a row has its value halved (Illinois), so that the bracket shrinks from both sides.  Stops at
    the first point u with f(u) = 0, |f(u)| <= ``ftol`` or a bracket narrower than ``xtol`` before it, and
    returns u (lo itself when lo = hi; the last point after ``maxiter`` steps).

    >>> from vep_exact.context import FLOAT64
    >>> u = regula_falsi(FLOAT64, lambda x: x ** 3 - 2, 0.0, 2.0, -2.0, 6.0, xtol=1e-15, ftol=1e-15)
    >>> abs(u - 2 ** (1 / 3)) < 1e-14
    True
    """
    sign = 1 if increasing else -1
    u, side = lo, 0
    for _ in range(0 if lo == hi else maxiter):
        if f_hi == f_lo:
            u = (lo + hi) / 2
        else:
            u = hi - f_hi * (hi - lo) / (f_hi - f_lo)
            if not (lo < u < hi):
                u = (lo + hi) / 2
        fu = f(u)
        if fu == 0 or hi - lo <= xtol or ctx.fabs(fu) <= ftol:
            break
        if sign * fu < 0:
            lo, f_lo = u, fu
            if side == -1:
                f_hi = f_hi / 2
            side = -1
        else:
            hi, f_hi = u, fu
            if side == 1:
                f_lo = f_lo / 2
            side = 1
    return u


def series_sum(ctx, first, ratio, *, nmax=100000, what="series"):
    """Sum of the series t_0 + t_1 + ... with t_0 = ``first`` and t_{k+1} = t_k * ratio(k), vectorised.

    Stops when every |t_k| <= SERIES_STOP * eps * |partial sum| (or the partial sum is 0 and the
    term too); reaching ``nmax`` terms raises :class:`NoConvergence` naming ``what``.
    """
    total = first
    term = first
    stop = SERIES_STOP * ctx.eps
    for k in range(nmax):
        term = term * ratio(k)
        total = total + term
        if _all(ctx, ctx.fabs(term) <= stop * ctx.fabs(total)):
            return total
    raise NoConvergence(f"{what} did not converge in {nmax} terms")
