"""The float64 engine of the reference: scipy ``solve_ivp`` piece by piece, with terminal events.

It integrates eq. ``eq-evol-u-smooth``, dU/dt = epsdot (1 - h(U) H(U epsdot)),
together with the strain (d eps/dt = epsdot, so that the step-size control
resolves the imposed history even where dU/dt = 0), on one smooth branch at a
time (:mod:`.events`), restarting at every event and at every given
breakpoint.  scipy sees an event only as a sign change between the ends of a
step; the dense output is also sampled inside every step, so that a double
crossing within one step (U dipping through 0 and back) is caught too.  The
solver works on the state divided by its scale (atol / rtol), so tiny
amplitudes keep their relative accuracy.

scipy is imported inside the functions that integrate, never at import time.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..context import FLOAT64
from ..errors import NoConvergence
from .events import (MAX_STALLED_RESTARTS, Switch, after_event, classify, dU_dt, event_value, events_of,
                     sgn)

#: switches in one integration before it is declared stalled
_MAX_PIECES = 1_000_000


class _Stalled(Exception):
    """Internal: the wall-clock limit was hit inside the right-hand side."""


class FloatProblem:
    """Float data of the model and a rate function rate(t, U)."""

    def __init__(self, material, rate):
        yf = material.yield_function
        self.yf = yf
        self.mu = float(material.mu)
        self.eta = float(material.eta)
        self.Uy = yf.U_y_in(FLOAT64)
        self.UY = yf.U_Y_in(FLOAT64)
        self.clipped = bool(yf.clipped)
        self.rate = rate

    def h(self, U):
        v = float(np.asarray(self.yf.h(U, FLOAT64), dtype=float))
        if not math.isfinite(v):
            raise NoConvergence(f"h(U={U!r}) = {v!r} is not finite")
        return v


def _rate_sign_ahead(rate, t, U, t_next):
    """Sign of the strain rate just after t (probing forward where it vanishes at t)."""
    # a probe of the sign at a few points, not a root search: it stops at the first nonzero sign
    span = t_next - t
    for frac in (1e-9, 0.0):
        s = sgn(rate(t + frac * span, U))
        if s:
            return s
    for k in range(30, -1, -1):
        s = sgn(rate(t + span * 2.0 ** (-k), U))
        if s:
            return s
    return 0


def float_engine(prob, breaks, U0, *, method, rtol, atol_vec, max_step, time_limit,
                 extra=None, record_dense=True):
    """Integrate over the breakpoints; return (pieces, switches, nfev, final y).

    ``extra`` is a list of functions f(t, U, rate) whose integrals are carried as
    additional ODE components (restarted from their value at every piece).
    """
    try:
        return _integrate_pieces(prob, breaks, U0, method=method, rtol=rtol, atol_vec=atol_vec,
                                 max_step=max_step, time_limit=time_limit, extra=extra,
                                 record_dense=record_dense)
    except _Stalled as exc:
        raise NoConvergence(
            f"reference integration stalled: time_limit={time_limit} s exceeded at t={exc.args[0]!r} "
            f"(method {method}, rtol={rtol!r})") from None


def _integrate_pieces(prob, breaks, U0, *, method, rtol, atol_vec, max_step, time_limit, extra,
                      record_dense):
    """The body of :func:`float_engine`: one solve_ivp per smooth piece, restarted at every event."""
    from scipy.integrate import solve_ivp

    extra = extra or []
    t_start_wall = time.monotonic()
    Uy, UY, clipped = prob.Uy, prob.UY, prob.clipped
    tiny = 1e-300
    nfev = [0]

    where = [float(breaks[0])]

    timed_out = [False]

    def check_clock():
        if timed_out[0] or (time_limit is not None and time.monotonic() - t_start_wall > time_limit):
            timed_out[0] = True
            raise _Stalled(where[0])

    pieces, switches = [], []
    y = np.array([float(U0), 0.0] + [0.0] * len(extra), dtype=float)
    # the solver works on y / scale (scale = atol / rtol: each component O(1)), so
    # that tiny amplitudes (gamma = 1e-300) keep their relative accuracy
    # (floored at 1e-300: a subnormal scale or tolerance stalls the step-size control)
    scale = np.maximum(np.asarray(atol_vec, dtype=float) / rtol, 1e-300)
    mode = None
    sign = 0
    stalled = 0
    for ib in range(len(breaks) - 1):
        ta, tb = float(breaks[ib]), float(breaks[ib + 1])
        rs = _rate_sign_ahead(prob.rate, ta, y[0], tb)
        new = classify(y[0], rs, Uy, UY, clipped)
        if mode is not None and new != (mode, sign):   # a kink of the history at a breakpoint
            switches.append(Switch(ta, "breakpoint", float(y[0]), new[0]))
        mode, sign = new
        while True:
            check_clock()
            m, s = mode, sign

            def fun(t, yy, m=m, s=s):
                nfev[0] += 1
                if time_limit is not None and (timed_out[0] or (nfev[0] & 63) == 0):
                    where[0] = t if not timed_out[0] else where[0]
                    if method == "LSODA":
                        # never raise through LSODA's Fortran callback (its state survives the
                        # exception and corrupts the next run): return NaN, LSODA then fails
                        if timed_out[0] or time.monotonic() - t_start_wall > time_limit:
                            timed_out[0] = True
                            return [math.nan] * (2 + len(extra))
                    else:
                        check_clock()
                U = yy[0]
                r = prob.rate(t, U)
                out = [dU_dt(m, r, U, prob.h), r]
                for f in extra:
                    out.append(f(t, U, r))
                return out

            specs = events_of(m, s, clipped)
            evfuns = []
            for name, _kind in specs:
                def ev(t, yy, name=name, s=s):
                    U = yy[0]
                    return event_value(name, s, U, prob.rate(t, U), Uy, UY, tiny)
                ev.terminal = True
                ev.direction = 1
                evfuns.append(ev)
            where[0] = ta
            # a U-threshold closer than the integration noise fires at once: scipy's root
            # bracketing on the dense output cannot resolve it (e.g. U_y = 1e-300)
            now = _immediate_event(specs, m, s, y[0], prob.rate, ta, tb, Uy, UY, tiny, 4 * atol_vec[0])
            if now is None:
                try:
                    try:
                        sol = _scaled_solve_ivp(solve_ivp, fun, (ta, tb), y, scale, method=method, rtol=rtol,
                                                atol=atol_vec, events=evfuns, max_step=max_step)
                    finally:
                        # LSODA calls fun from Fortran: an exception raised there may come
                        # back as another error, or be swallowed
                        if timed_out[0]:
                            raise _Stalled(where[0])
                except ValueError as exc:
                    if "strictly increasing" in str(exc):   # seen with LSODA at very tight atol
                        raise NoConvergence(
                            f"solve_ivp ({method}) took zero-length steps on the {m} branch from t={ta!r}; "
                            f"try another method or a larger atol") from None
                    if "different signs" not in str(exc):
                        raise
                    # scipy could not bracket an event at the start of the piece: accept a U-threshold only
                    # if U is within the integration noise of it (any farther one would be a wrong jump)
                    now = _immediate_event(specs, m, s, y[0], prob.rate, ta, tb, Uy, UY, tiny,
                                           1e3 * 4 * atol_vec[0])
                    if now is None:
                        raise NoConvergence(f"event location failed near t={ta!r}: {exc}") from None
            if now is not None:
                U_new, mode, sign = after_event(now, m, s, y[0], Uy, UY, clipped)
                y = np.array(y, dtype=float)
                y[0] = U_new
                switches.append(Switch(ta, now, float(U_new), mode))
                stalled += 1
                if stalled > MAX_STALLED_RESTARTS:
                    raise NoConvergence(f"reference integration stalled: {stalled} events without progress "
                                        f"near t={ta!r}")
                continue
            if sol.status < 0:
                raise NoConvergence(f"solve_ivp failed at t={sol.t[-1]!r}: {sol.message}")
            t_end = float(sol.t[-1])
            y_end = np.array(sol.y[:, -1], dtype=float)
            # scipy sees an event only as a sign change between step ends: a double
            # crossing inside one step (e.g. U dipping through 0 and back) goes unseen.
            # Sample the dense output inside every step and take the earliest crossing.
            missed = _missed_event(sol, specs, s, prob.rate, ta, t_end, Uy, UY, tiny)
            if missed is not None:
                t_end, name = missed
                y_end = np.array(sol.sol(t_end), dtype=float)
                sol.status = 1
                sol.t_events = [np.array([t_end]) if nm == name else np.array([]) for nm, _k in specs]
                sol.t = np.array([ta, t_end])
            if t_end > ta and record_dense:
                pieces.append((ta, t_end, m, s, sol.sol))
            elif t_end > ta:
                pieces.append((ta, t_end, m, s, None))
            if sol.status == 1:
                # which terminal event fired: the one whose last root is t_end
                fired = None
                for j, tev in enumerate(sol.t_events):
                    if len(tev) and tev[-1] == sol.t[-1]:
                        fired = specs[j][0]
                        break
                if fired is None:  # pragma: no cover - scipy always reports it
                    raise NoConvergence("solve_ivp stopped on an unidentified event")
                U_new, mode, sign = after_event(fired, m, s, y_end[0], Uy, UY, clipped)
                y_end[0] = U_new
                switches.append(Switch(t_end, fired, float(U_new), mode))
                if t_end - ta <= 1e-13 * max(abs(ta), abs(tb - ta)):
                    stalled += 1
                    if stalled > MAX_STALLED_RESTARTS:
                        raise NoConvergence(
                            f"reference integration stalled: {stalled} events without progress near t={ta!r}")
                else:
                    stalled = 0
                if len(switches) > _MAX_PIECES:
                    raise NoConvergence("reference integration stalled: too many switches")
                y, ta = y_end, t_end
                if ta >= tb:
                    break
                continue
            y = y_end
            break
    return pieces, switches, nfev[0], y


class _ScaledDense:
    """Dense output of the scaled solution, returned in the original units."""

    def __init__(self, dense, scale):
        self._dense = dense
        self._scale = scale
        self.ts = dense.ts

    def __call__(self, t):
        z = self._dense(t)
        return z * (self._scale if np.ndim(z) == 1 else self._scale[:, None])


class _ScaledSolution:
    """The result of solve_ivp on the scaled state, in the original units."""

    def __init__(self, sol, scale):
        self.status = sol.status
        self.message = sol.message
        self.t = sol.t
        self.y = sol.y * scale[:, None]
        self.t_events = sol.t_events
        self.sol = _ScaledDense(sol.sol, scale) if sol.sol is not None else None


def _scaled_solve_ivp(solve_ivp, fun, span, y0, scale, *, method, rtol, atol, events, max_step):
    """solve_ivp on z = y / scale; results in the units of y."""
    def fz(t, z):
        return np.asarray(fun(t, z * scale), dtype=float) / scale

    evz = []
    for ev in events:
        def e(t, z, ev=ev):
            return ev(t, z * scale)
        e.terminal = ev.terminal
        e.direction = ev.direction
        evz.append(e)
    sol = solve_ivp(fz, span, np.asarray(y0, dtype=float) / scale, method=method, rtol=rtol,
                    atol=np.maximum(np.asarray(atol, dtype=float) / scale, 1e-6 * rtol), events=evz,
                    dense_output=True, max_step=max_step)
    return _ScaledSolution(sol, scale)


def _missed_event(sol, specs, sign, rate, ta, t_end, Uy, UY, tiny, per_step=4):
    """Earliest event crossing (from < 0 to >= 0) of the dense output strictly inside (ta, t_end).

    Returns (t, name) located by brentq, or None.
    """
    from scipy.optimize import brentq

    ts = np.asarray(sol.t, dtype=float)
    if len(ts) < 2 or t_end <= ta:
        return None
    frac = (np.arange(1, per_step + 1) / (per_step + 1))
    inner = (ts[:-1, None] + (ts[1:] - ts[:-1])[:, None] * frac[None, :]).ravel()
    pts = np.concatenate([[ta], np.sort(np.concatenate([inner, ts[1:-1]]))])
    pts = pts[pts < t_end - 1e-9 * (t_end - ta)]
    if len(pts) < 2:
        return None
    Us = sol.sol(pts)[0]
    best = None
    for name, _kind in specs:
        g = np.array([event_value(name, sign, U, rate(t, U), Uy, UY, tiny) for t, U in zip(pts, Us)])
        hit = np.nonzero((g[:-1] < 0) & (g[1:] >= 0))[0]
        if hit.size == 0:
            continue
        k = hit[0]
        if best is not None and pts[k] >= best[0]:
            continue

        def gf(t, name=name):
            U = float(sol.sol(t)[0])
            return event_value(name, sign, U, rate(t, U), Uy, UY, tiny)

        a_, b_ = float(pts[k]), float(pts[k + 1])
        if gf(a_) >= 0:
            root = a_
        elif gf(b_) < 0:
            root = b_
        else:
            # brentq, not ctx.findroot: no derivative of g is at hand, and findroot would then bisect
            root = brentq(gf, a_, b_, xtol=4e-16 * max(1.0, abs(b_)))
            # not a root search: step by ulps onto the crossed side (g >= 0), as scipy's terminal events do
            for _ in range(200):
                if gf(root) >= 0:
                    break
                root = np.nextafter(root, b_) if b_ - root > 8e-16 * max(1.0, abs(b_)) else b_
        if best is None or root < best[0]:
            best = (float(root), name)
    return best


def _immediate_event(specs, mode, sign, U, rate, ta, tb, Uy, UY, tiny, noise):
    """The U-event (if any) whose threshold lies within ``noise`` ahead of U at the start of a piece."""
    best, best_g = None, -math.inf
    rs = None
    for name, kind in specs:
        if kind != "U":
            continue
        if name in ("yield+", "yield-"):
            if rs is None:
                rs = _rate_sign_ahead(rate, ta, U, tb)
            if rs == 0 or (name == "yield+") != (rs > 0):
                continue
        g = event_value(name, sign, U, 0.0, Uy, UY, tiny)
        if -noise <= g < 0 and g > best_g:
            best, best_g = name, g
    return best


def evaluate_pieces(pieces, t_out):
    """U and eps at the output times from the pieces' dense output."""
    starts = np.array([p[0] for p in pieces])
    idx = np.clip(np.searchsorted(starts, t_out, side="right") - 1, 0, len(pieces) - 1)
    U = np.empty(len(t_out))
    eps = np.empty(len(t_out))
    for i in np.unique(idx):
        sel = idx == i
        vals = pieces[i][4](t_out[sel])
        U[sel] = vals[0]
        eps[sel] = vals[1]
    return U, eps


def probe_times(t, n=64):
    """Where the history is sampled to set tolerances: the given times (at most 1000 of them)
    and n interior points at golden-ratio fractions of the span (incommensurate with any
    period, so that a periodic history is not sampled at one phase only)."""
    frac = np.mod(np.arange(1, n + 1) * 0.6180339887498949, 1.0)
    given = t if len(t) <= 1000 else t[np.linspace(0, len(t) - 1, 1000).astype(int)]
    return np.union1d(given, t[0] + (t[-1] - t[0]) * frac)


def default_atol(atol, rtol, scale_U, scale_eps, n_extra=0, extra_scale=1.0):
    """Absolute tolerances: rtol times the scale of U, of the strain and of the extra components."""
    a_U = atol if atol is not None else rtol * scale_U
    a_e = atol if atol is not None else rtol * scale_eps
    return np.array([a_U, a_e] + [rtol * extra_scale] * n_extra)

