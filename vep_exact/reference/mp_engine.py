"""The mp engine of the reference: mpmath's Taylor-series ``odefun`` piece by piece, switches by findroot.

The analogue at ``dps`` digits of :mod:`.scipy_engine`, on the same branch
and event logic (:mod:`.events`): on each smooth piece of eq.
``eq-evol-u-smooth`` the solution is a Taylor series (``mpmath.odefun``); the
events are found by scanning ``scan_points`` sub-intervals of every interval
of the given times for a sign change and locating it with ``findroot``.

``odefun`` needs a right-hand side analytic along each piece and evaluable at
a raised precision of the library's private context: the histories must be
written with ``m = vep_exact.mp(dps).mp`` (a callable that does not compute at
that precision is refused).  mpmath is imported with the context, when a
reference is computed at ``dps`` digits.
"""

from __future__ import annotations

import time

import numpy as np

from ..context import mp as mp_context
from ..errors import InvalidParameter, NoConvergence
from .checks import check_degree, check_int, check_time_scale
from .events import MAX_STALLED_RESTARTS, Switch, after_event, classify, dU_dt, event_value, events_of, sgn
from .results import ReferenceResult, StressReferenceResult

__all__ = ["mp_num", "mp_engine", "mp_strain", "mp_stress"]


def mp_num(m, x):
    """x as an mpf of the context ``m``: a float by its shortest repr (the decimal the user wrote)."""
    if isinstance(x, (np.floating, np.integer)):
        x = x.item()
    if isinstance(x, float):
        return m.mpf(repr(x))
    return m.mpf(x)


def mp_engine(material, breaks, t_out, rate_of, U0, ctx, scan_points, time_limit, time_scale, degree):
    """mp analogue of :func:`.scipy_engine.float_engine`; returns (pieces, switches, nfev, U_out, eps_out).

    ``rate_of(t, U)`` is the strain rate; U and eps are output at the times ``t_out``.
    """
    check_int("scan_points", scan_points, 1)
    m, dps = ctx.mp, ctx.dps
    yf = material.yield_function
    Uy, UY, clipped = yf.U_y_in(ctx), yf.U_Y_in(ctx), bool(yf.clipped)
    tiny = m.mpf(2) ** (-m.prec * 4)
    wall0 = time.monotonic()
    nfev = [0]
    Ts = mp_num(m, time_scale)
    degree = check_degree(degree)

    def hval(U):
        v = yf.h(U, ctx)
        return v[()] if isinstance(v, np.ndarray) else v

    def clock():
        if time_limit is not None and time.monotonic() - wall0 > time_limit:
            raise NoConvergence(f"reference integration (mp, dps={dps}) stalled: time_limit={time_limit} s exceeded")

    breaks = [mp_num(m, b) for b in breaks]
    t_out = [mp_num(m, x) for x in t_out]
    U_out = [None] * len(t_out)
    e_out = [None] * len(t_out)
    pieces, switches = [], []
    y = [mp_num(m, U0), m.zero]
    k_out = 0
    for ib in range(len(breaks) - 1):
        ta, tb = breaks[ib], breaks[ib + 1]
        span = tb - ta
        rs = 0
        for frac in (m.mpf(10) ** (-dps // 2), 0):   # the sign just after ta: a probe, not a root search
            rs = sgn(rate_of(ta + frac * span, y[0]))
            if rs:
                break
        new = classify(y[0], rs, Uy, UY, clipped)
        if ib > 0 and new != (mode, sign):   # a kink of the history at a breakpoint
            switches.append(Switch(ta, "breakpoint", y[0], new[0]))
        mode, sign = new
        grid = [ta + span * k / scan_points for k in range(1, scan_points + 1)]
        stalled = 0
        while True:
            clock()
            md, sg, t0, y0 = mode, sign, +ta, [+v for v in y]

            def F(s, yy, md=md, t0=t0):
                nfev[0] += 1
                if (nfev[0] & 255) == 0:
                    clock()
                tt = t0 + Ts * s
                U = yy[0]
                r = rate_of(tt, U)
                return [Ts * dU_dt(md, r, U, hval), Ts * r]

            sol_s = m.odefun(F, m.zero, y0, degree=degree)

            def sol(tt, sol_s=sol_s, t0=t0):
                s = (mp_num(m, tt) - t0) / Ts
                return sol_s(s if s > 0 else m.zero)

            specs = events_of(md, sg, clipped)

            def gvals(tt):
                yy = sol(tt)
                r = rate_of(tt, yy[0])
                return [event_value(nm, sg, yy[0], r, Uy, UY, tiny) for nm, _k in specs]

            g_prev = gvals(t0)
            t_prev = t0
            fired = None
            for tk in [x for x in grid if x > t0]:
                g_new = gvals(tk)
                hits = []
                for j, (nm, _k) in enumerate(specs):
                    if g_prev[j] < 0 <= g_new[j]:
                        def gj(tt, j=j):
                            return gvals(tt)[j]
                        root = _bracket_root(m, gj, t_prev, tk)
                        hits.append((root, nm))
                if hits:
                    t_e, fired = min(hits, key=lambda p: p[0])
                    break
                g_prev, t_prev = g_new, tk
            t_end = t_e if fired is not None else tb
            # outputs on [t0, t_end]
            while k_out < len(t_out) and t_out[k_out] <= t_end:
                yy = sol(t_out[k_out])
                U_out[k_out], e_out[k_out] = yy[0], yy[1]
                k_out += 1
            y_end = list(sol(t_end))
            pieces.append((t0, t_end, md, sg, sol))
            if fired is None:
                y = y_end
                break
            U_new, mode, sign = after_event(fired, md, sg, y_end[0], Uy, UY, clipped)
            y_end[0] = U_new
            switches.append(Switch(t_end, fired, U_new, mode))
            if t_end - t0 <= m.eps * max(abs(t0), span):
                stalled += 1
                if stalled > MAX_STALLED_RESTARTS:
                    raise NoConvergence(f"reference integration (mp) stalled near t={t0}")
            else:
                stalled = 0
            y, ta = y_end, t_end
    # outputs exactly at the end
    while k_out < len(t_out):
        U_out[k_out], e_out[k_out] = y[0], y[1]
        k_out += 1
    return pieces, switches, nfev[0], np.array(U_out, dtype=object), np.array(e_out, dtype=object)


def _check_mp_function(name, fn, t0, t1, m, dps):
    """Refuse a callable that does not compute at the working precision of ``m``.

    mpmath's Taylor-series odefun differentiates the right-hand side by finite
    differences at a raised precision of the *private* context, so the history
    must be written with that context: ``m = vep_exact.mp(dps).mp``.
    """
    t0 = m.mpf(t0)
    probe = t0 + (m.mpf(t1) - t0) / 7
    try:
        d = m.mpf(2) ** (-m.prec * 3)
        with m.workprec(m.prec * 4):
            fine = (m.mpf(fn(probe + d)) - m.mpf(fn(probe))) / d
        d2 = m.mpf(2) ** (-m.prec // 3)
        coarse = (m.mpf(fn(probe + d2)) - m.mpf(fn(probe))) / d2
    except (TypeError, ValueError, AttributeError) as exc:
        raise InvalidParameter(f"{name} must accept and return mpf numbers in the mp path ({exc})") from None
    if abs(coarse - fine) > m.mpf(2) ** (-m.prec // 8) * (1 + abs(coarse)):
        raise InvalidParameter(
            f"{name} does not compute at the working precision of the mp context: write it with "
            f"m = vep_exact.mp({dps}).mp (e.g. lambda t: g * m.sin(w * t))")


def _bracket_root(m, g, a, b):
    """Root of g in [a, b] with g(a) < 0 <= g(b): Anderson-Bjorck (mpmath findroot), bisection fallback.

    mpmath's own findroot, not ``ctx.findroot``: g is a scalar function of the Taylor solution with no
    derivative at hand, on which ``ctx.findroot`` would bisect (a series evaluation per bit), while
    Anderson-Bjorck converges superlinearly without one.
    """
    def gc(t):  # the solver may probe a hair outside the bracket
        return g(a if t < a else (b if t > b else t))

    try:
        r = m.findroot(gc, (a, b), solver="anderson", verify=False)
        if a <= r <= b and abs(g(r)) <= m.mpf(2) ** (-m.prec // 2):
            return r
    except (ValueError, ZeroDivisionError):
        pass
    # bisection on the predicate g >= 0, returning the crossed end (g(hi) >= 0) as an event must:
    # ctx.findroot returns a point within its tolerance on either side
    lo, hi = a, b
    for _ in range(4 * m.prec):
        mid = (lo + hi) / 2
        if g(mid) < 0:
            lo = mid
        else:
            hi = mid
        if hi - lo <= m.eps * max(abs(hi), 1):
            break
    return hi


def _run(material, ctx, breaks, t_out, name, fn, rate_of, U0, scan_points, time_limit, time_scale, degree):
    """Check the driving callable ``fn``, integrate; returns (pieces, switches, nfev, U, eps, t_out as mpf)."""
    m = ctx.mp
    _check_mp_function(name, fn, breaks[0], breaks[-1], m, ctx.dps)
    pieces, switches, nfev, U, eps = mp_engine(material, breaks, t_out, rate_of, U0, ctx, scan_points,
                                               time_limit, time_scale, degree)
    tm = np.array([mp_num(m, x) for x in t_out], dtype=object)
    return tuple(pieces), tuple(switches), nfev, U, eps, tm


def mp_strain(material, breaks, t_out, strain_fn, strain_rate_fn, U0, dps, scan_points, time_limit,
              time_scale, degree):
    """Strain control at ``dps`` digits (default time scale span / 4); a :class:`ReferenceResult`."""
    ctx = mp_context(dps)
    m = ctx.mp
    Ts = check_time_scale(time_scale, (float(breaks[-1]) - float(breaks[0])) / 4)

    def rate_of(tt, U):
        return m.mpf(strain_rate_fn(tt))

    pieces, switches, nfev, U, _eps, tm = _run(material, ctx, breaks, t_out, "strain_rate_fn", strain_rate_fn,
                                               rate_of, U0, scan_points, time_limit, Ts, degree)
    strain = np.array([m.mpf(strain_fn(x)) for x in tm], dtype=object)
    srate = np.array([m.mpf(strain_rate_fn(x)) for x in tm], dtype=object)
    mu, eta = material.params(ctx)
    stress = np.array([mu * u + eta * r for u, r in zip(U, srate)], dtype=object)
    return ReferenceResult(tm, strain, U, stress, srate, switches, nfev, pieces)


def mp_stress(material, breaks, t_out, stress_fn, U0, dps, scan_points, time_limit, time_scale, degree):
    """Stress control at ``dps`` digits (default time scale min(lambda, span / 4)); a :class:`StressReferenceResult`."""
    ctx = mp_context(dps)
    m = ctx.mp
    mu, eta = material.params(ctx)
    lam = float(material.eta) / float(material.mu)
    Ts = check_time_scale(time_scale, min(lam, (float(breaks[-1]) - float(breaks[0])) / 4))

    def rate_of(tt, U):
        return (m.mpf(stress_fn(tt)) - mu * U) / eta

    pieces, switches, nfev, U, eps, tm = _run(material, ctx, breaks, t_out, "stress_fn", stress_fn, rate_of, U0,
                                              scan_points, time_limit, Ts, degree)
    sig = np.array([m.mpf(stress_fn(x)) for x in tm], dtype=object)
    srate = np.array([(s - mu * u) / eta for s, u in zip(sig, U)], dtype=object)
    return StressReferenceResult(tm, U, srate, eps, sig, switches, nfev, pieces)
