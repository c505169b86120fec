"""An independent numerical reference: the model ODEs integrated with events.

This module integrates the model equations *numerically*, sharing no closed
form with the exact engine.  It touches the yield function only through
``h(U, ctx)``, ``U_y``, ``U_Y`` and ``clipped`` (never ``loading`` or
``loading_strain``), and the material only through mu and eta.  It is what
the test suite holds the exact code against, and what a user can call for
histories the exact engine does not cover.

Equations (paper, eqs. ``def_P``, ``def_h``, ``eq-evol-u-smooth`` and
``eq:stresselasticviscous``)::

    dU/dt = epsdot (1 - h(U) H(U epsdot))        H(0) = 1
    sigma = mu U + eta epsdot

* strain control: epsdot(t) is given, sigma follows;
* stress control (eta > 0): epsdot = (sigma(t) - mu U) / eta.

No smoothing.  The right-hand side is piecewise smooth; the integration is cut
into *pieces* on each of which it is one fixed smooth branch:

``elastic``     |U| < U_y: dU/dt = epsdot (h = 0), whatever the sign of epsdot;
``unloading``   U epsdot < 0: dU/dt = epsdot;
``plastic``     loading (U epsdot >= 0) with |U| >= U_y: dU/dt = epsdot (1 - h(U));
``saturated``   loading with |U| >= U_Y and a clipped h (h = 1 there, e.g.
                Heaviside): dU/dt = 0.

A piece ends at an *event* (scipy ``solve_ivp`` events, or
:func:`mpmath.findroot` on the dense Taylor solution in the mp path):
|U| reaching U_y outwards, U crossing 0 while unloading, epsdot changing sign
(loading <-> unloading; epsdot = 0 counts as loading since H(0) = 1), |U|
reaching U_Y while loading a clipped h.  The integration restarts there on the
new branch; at an event on U the state is set to the exact threshold value (the
event *time* carries the integration error).  A sign change of epsdot inside
the elastic band |U| < U_y, and U crossing U_y inwards, do not change the
right-hand side and are not events.  For a non-clipped h (Linear, PowerLaw,
where h > 1 above U_Y) U_Y is a smooth fixed point, not a switch.

The strain is integrated along with U (d eps/dt = epsdot) so that the step-size
control resolves the imposed history even where dU/dt = 0 (saturated pieces).
scipy sees an event only as a sign change between the ends of a step; the dense
output is also sampled inside every step, so that a double crossing within one
step (U dipping through 0 and back) is caught too.  The solver works on the
state divided by its scale (atol / rtol), so tiny amplitudes keep their relative
accuracy.

The periodic cycle of :func:`moduli_reference` is found by iterating the
numerical period map with Steffensen acceleration; every value comes from the
integrator.

Limitations
    * Only the thresholds U_y, U_Y are switch points: a (custom) h with another
      discontinuity is integrated across it by the step-size control alone.
    * The mp path (``dps=``) uses mpmath's Taylor-series ``odefun``, which needs
      a right-hand side analytic along each piece and evaluable at a raised
      precision of the library's private context (write histories with
      ``m = vep_exact.mp(dps).mp``).  A power law with non-integer n loading
      from U = 0 is not analytic there: the series steps shrink and the run is
      slow (bound it with ``time_limit``).  Cost grows quickly with the length
      of the history; it is meant for short histories.
    * ``time_limit`` is checked between solver steps (every 64 right-hand-side
      calls in float64, 256 in mp), so a run stops shortly after the limit.

scipy and mpmath are imported inside the functions.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter, NoConvergence, check_positive, check_real
from ..material import Material

__all__ = [
    "METHODS",
    "ReferenceResult",
    "StressReferenceResult",
    "ModuliReference",
    "Switch",
    "strain_history_reference",
    "oscillation_reference",
    "moduli_reference",
    "stress_history_reference",
    "creep_reference",
]

#: the scipy.integrate.solve_ivp methods accepted
METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")

ELASTIC, UNLOADING, PLASTIC, SATURATED = "elastic", "unloading", "plastic", "saturated"

_MAX_PIECES = 1_000_000
_MAX_STALLED_RESTARTS = 200


class _Stalled(Exception):
    """Internal: the wall-clock limit was hit inside the right-hand side."""


# ---------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Switch:
    """A switch of branch: time, what happened, U there, and the branch entered.

    ``kind``: "yield+" / "yield-" (|U| reaches U_y outwards), "zero" (U crosses 0
    while unloading), "load" / "unload" (the strain rate changes sign),
    "saturation" (|U| reaches U_Y while loading a clipped h), "breakpoint" (the
    branch changes at one of the given times, a kink of the history).
    """

    t: object
    kind: str
    U: object
    mode: str


@dataclass(frozen=True)
class ReferenceResult:
    """Strain-controlled reference solution.  Unpacks as ``t, strain, U, stress``.

    Attributes
    ----------
    t, strain, U, stress, strain_rate : arrays at the output times
        (float64, or object arrays of mpf in the mp path).
    switches : tuple of :class:`Switch`
        Every event located during the integration, in order.
    nfev : int
        Right-hand-side evaluations.
    pieces : tuple
        ``(t_start, t_end, mode, sign, dense)`` for each smooth piece; ``dense(t)``
        returns ``[U, eps]`` on the piece (scipy OdeSolution or mpmath odefun).
    """

    t: np.ndarray
    strain: np.ndarray
    U: np.ndarray
    stress: np.ndarray
    strain_rate: np.ndarray
    switches: tuple = ()
    nfev: int = 0
    pieces: tuple = field(default=(), repr=False)

    def __iter__(self):
        return iter((self.t, self.strain, self.U, self.stress))

    def U_at(self, t):
        """U at any time(s) inside the integrated span, from the dense output of the pieces."""
        return _dense_eval(self.pieces, t, 0)


@dataclass(frozen=True)
class StressReferenceResult:
    """Stress-controlled reference solution.  Unpacks as ``t, U, strain_rate, strain``.

    Attributes as in :class:`ReferenceResult`, plus ``stress`` (the imposed stress).
    """

    t: np.ndarray
    U: np.ndarray
    strain_rate: np.ndarray
    strain: np.ndarray
    stress: np.ndarray
    switches: tuple = ()
    nfev: int = 0
    pieces: tuple = field(default=(), repr=False)

    def __iter__(self):
        return iter((self.t, self.U, self.strain_rate, self.strain))

    def U_at(self, t):
        """U at any time(s) inside the integrated span (dense output)."""
        return _dense_eval(self.pieces, t, 0)

    def strain_at(self, t):
        """Strain (from 0 at the start) at any time(s) inside the integrated span (dense output)."""
        return _dense_eval(self.pieces, t, 1)


@dataclass(frozen=True)
class ModuliReference:
    """First-harmonic moduli of the periodic cycle.  Unpacks as ``storage, loss, error``.

    ``error`` = max(error_storage, error_loss): the disagreement of two
    successive periodic cycles, plus the disagreement of two quadratures
    (quadrature carried as ODE components, and Gauss-Legendre on the dense
    output split at every step and switch), plus 20 rtol (|G'| + |G''|) for the
    global integration error (a heuristic estimate, not a bound).
    """

    storage: float
    loss: float
    error: float
    error_storage: float
    error_loss: float
    cycles: int
    U_start: float
    nfev: int = 0

    def __iter__(self):
        return iter((self.storage, self.loss, self.error))


def _dense_eval(pieces, t, component):
    t_arr = np.atleast_1d(np.asarray(t, dtype=float))
    if not pieces:
        raise InvalidParameter("no integrated pieces to evaluate")
    starts = np.array([float(p[0]) for p in pieces])
    t_lo, t_hi = float(pieces[0][0]), float(pieces[-1][1])
    span = max(abs(t_hi - t_lo), 1.0)
    if np.any(t_arr < t_lo - 1e-12 * span) or np.any(t_arr > t_hi + 1e-12 * span):
        raise InvalidParameter(f"t must lie in the integrated span [{t_lo}, {t_hi}]")
    idx = np.clip(np.searchsorted(starts, t_arr, side="right") - 1, 0, len(pieces) - 1)
    out = np.empty(t_arr.shape)
    for k, (ti, i) in enumerate(zip(t_arr, idx)):
        out[k] = float(np.asarray(pieces[i][4](ti))[component])
    return out if np.ndim(t) else out[0]


# ---------------------------------------------------------------------------
# branch logic (shared by the float and the mp engines)
# ---------------------------------------------------------------------------

def _sgn(x) -> int:
    return 1 if x > 0 else (-1 if x < 0 else 0)


def _classify(U, rate_sign, Uy, UY, clipped):
    """Branch (mode, sign) entered at state U when the strain rate has sign ``rate_sign`` next.

    rate_sign = 0 counts as loading (H(0) = 1).
    """
    a = abs(U)
    if a < Uy:
        return ELASTIC, 0
    sU = _sgn(U) or (rate_sign or 1)
    if rate_sign != 0 and sU * rate_sign < 0:
        return UNLOADING, sU
    if clipped and a >= UY:
        return SATURATED, sU
    return PLASTIC, sU


def _events_of(mode, sign, clipped):
    """Event specifications of a branch: (name, kind) with kind 'U' or 'rate'.

    Every event function is written so that it fires when it crosses from < 0 to >= 0.
    """
    if mode == ELASTIC:
        return [("yield+", "U"), ("yield-", "U")]
    if mode == UNLOADING:
        return [("zero", "U"), ("load", "rate")]
    evs = [("unload", "rate")]
    if mode == PLASTIC and clipped:
        evs.append(("saturation", "U"))
    return evs


def _event_value(name, sign, U, rate, Uy, UY, tiny):
    if name == "yield+":
        return U - Uy
    if name == "yield-":
        return -U - Uy
    if name == "zero":
        return -sign * U
    if name == "saturation":
        return sign * U - UY
    if name == "load":            # sign*rate from < 0 to >= 0 (rate = 0 is loading)
        g = sign * rate
        return g if g != 0 else tiny
    if name == "unload":          # sign*rate from >= 0 to < 0
        g = -sign * rate
        return g if g != 0 else -tiny
    raise AssertionError(name)


def _after_event(name, mode, sign, U, Uy, UY, clipped):
    """(new U, new mode, new sign) after an event; U is set to the exact threshold on U-events."""
    if name == "yield+":
        U, rs = Uy, 1
    elif name == "yield-":
        U, rs = -Uy, -1
    elif name == "zero":
        U, rs = 0 * U, -sign
    elif name == "saturation":
        U, rs = sign * UY, sign
    elif name == "load":
        rs = sign
    elif name == "unload":
        rs = -sign
    else:  # pragma: no cover
        raise AssertionError(name)
    new_mode, new_sign = _classify(U, rs, Uy, UY, clipped)
    return U, new_mode, new_sign


# ---------------------------------------------------------------------------
# validation helpers
# ---------------------------------------------------------------------------

def _check_material(material):
    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    return material


def _check_times(name, times, *, min_len=2, allow_negative=False):
    if isinstance(times, str):
        raise InvalidParameter(f"{name}={times!r} must be an array of times")
    try:
        t = np.asarray(times, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InvalidParameter(f"{name} must hold real numbers") from None
    if t.size < min_len:
        raise InvalidParameter(f"{name} must hold at least {min_len} times (got {t.size})")
    if not np.all(np.isfinite(t)):
        raise InvalidParameter(f"{name} must be finite")
    if not allow_negative and np.any(t < 0):
        raise InvalidParameter(f"{name} must be >= 0 (got min {t.min()!r})")
    if np.any(np.diff(t) <= 0):
        raise InvalidParameter(f"{name} must be strictly increasing")
    return t


def _check_method(method):
    if method not in METHODS:
        raise InvalidParameter(f"method={method!r} must be one of {', '.join(METHODS)}")
    return method


def _check_tol(rtol, atol):
    rtol = check_positive("rtol", rtol)
    if rtol >= 1:
        raise InvalidParameter(f"rtol={rtol!r} must be < 1")
    if rtol < 1e-14:
        raise InvalidParameter(f"rtol={rtol!r} must be >= 1e-14 in float64 (use dps= for more)")
    if atol is not None:
        atol = check_positive("atol", atol)
    return rtol, atol


def _check_time_limit(time_limit):
    if time_limit is None:
        return None
    return check_positive("time_limit", time_limit)


def _check_callable(name, fn):
    if not callable(fn):
        raise InvalidParameter(f"{name}={fn!r} must be a callable of t")
    return fn


def _t_eval_within(t_eval, t0, t1):
    te = _check_times("t_eval", t_eval, min_len=1, allow_negative=True)
    span = max(abs(t1 - t0), abs(t1), 1e-300)
    if te[0] < t0 - 1e-14 * span or te[-1] > t1 + 1e-14 * span:
        raise InvalidParameter(f"t_eval must lie within [{t0!r}, {t1!r}]")
    return np.clip(te, t0, t1)


# ---------------------------------------------------------------------------
# float64 engine (scipy.integrate.solve_ivp with terminal events)
# ---------------------------------------------------------------------------

class _FloatProblem:
    """Float data of the model and a rate function rate(t, U)."""

    def __init__(self, material, rate, *, stress_fn=None):
        yf = material.yield_function
        self.yf = yf
        self.mu = float(material.mu)
        self.eta = float(material.eta)
        self.Uy = float(yf.U_y)
        self.UY = float(yf.U_Y)
        self.clipped = bool(yf.clipped)
        self.rate = rate
        self.stress_fn = stress_fn

    def h(self, U):
        from ..context import FLOAT64
        v = float(np.asarray(self.yf.h(U, FLOAT64), dtype=float))
        if not math.isfinite(v):
            raise NoConvergence(f"h(U={U!r}) = {v!r} is not finite")
        return v


def _rate_sign_ahead(rate, t, U, t_next):
    """Sign of the strain rate just after t (probing forward where it vanishes at t)."""
    span = t_next - t
    for frac in (1e-9, 0.0):
        s = _sgn(rate(t + frac * span, U))
        if s:
            return s
    for k in range(30, -1, -1):
        s = _sgn(rate(t + span * 2.0 ** (-k), U))
        if s:
            return s
    return 0


def _float_engine(prob, breaks, U0, *, method, rtol, atol_vec, max_step, time_limit,
                  extra=None, record_dense=True):
    """Integrate over the breakpoints; return (pieces, switches, nfev, final y).

    ``extra`` is a list of functions f(t, U, rate) whose integrals are carried as
    additional ODE components (restarted from their value at every piece).
    """
    try:
        return _float_engine_body(prob, breaks, U0, method=method, rtol=rtol, atol_vec=atol_vec,
                                  max_step=max_step, time_limit=time_limit, extra=extra,
                                  record_dense=record_dense)
    except _Stalled as exc:
        raise NoConvergence(
            f"reference integration stalled: time_limit={time_limit} s exceeded at t={exc.args[0]!r} "
            f"(method {method}, rtol={rtol!r})") from None


def _float_engine_body(prob, breaks, U0, *, method, rtol, atol_vec, max_step, time_limit, extra,
                       record_dense):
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
        new = _classify(y[0], rs, Uy, UY, clipped)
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
                if m == PLASTIC:
                    dU = r * (1.0 - prob.h(U))
                elif m == SATURATED:
                    dU = 0.0
                else:
                    dU = r
                out = [dU, r]
                for f in extra:
                    out.append(f(t, U, r))
                return out

            specs = _events_of(m, s, clipped)
            evfuns = []
            for name, _kind in specs:
                def ev(t, yy, name=name, s=s):
                    U = yy[0]
                    return _event_value(name, s, U, prob.rate(t, U), Uy, UY, tiny)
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
                U_new, mode, sign = _after_event(now, m, s, y[0], Uy, UY, clipped)
                y = np.array(y, dtype=float)
                y[0] = U_new
                switches.append(Switch(ta, now, float(U_new), mode))
                stalled += 1
                if stalled > _MAX_STALLED_RESTARTS:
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
                U_new, mode, sign = _after_event(fired, m, s, y_end[0], Uy, UY, clipped)
                y_end[0] = U_new
                switches.append(Switch(t_end, fired, float(U_new), mode))
                if t_end - ta <= 1e-13 * max(abs(ta), abs(tb - ta)):
                    stalled += 1
                    if stalled > _MAX_STALLED_RESTARTS:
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
                    dense_output=True,
                    max_step=max_step)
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
        g = np.array([_event_value(name, sign, U, rate(t, U), Uy, UY, tiny) for t, U in zip(pts, Us)])
        hit = np.nonzero((g[:-1] < 0) & (g[1:] >= 0))[0]
        if hit.size == 0:
            continue
        k = hit[0]
        if best is not None and pts[k] >= best[0]:
            continue

        def gf(t, name=name):
            U = float(sol.sol(t)[0])
            return _event_value(name, sign, U, rate(t, U), Uy, UY, tiny)

        a_, b_ = float(pts[k]), float(pts[k + 1])
        if gf(a_) >= 0:
            root = a_
        elif gf(b_) < 0:
            root = b_
        else:
            root = brentq(gf, a_, b_, xtol=4e-16 * max(1.0, abs(b_)))
            lo, hi = a_, b_
            for _ in range(200):          # land on the crossed side, as scipy's terminal events do
                if gf(root) >= 0:
                    break
                lo = root
                root = np.nextafter(root, hi) if hi - root > 8e-16 * max(1.0, abs(hi)) else hi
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
        g = _event_value(name, sign, U, 0.0, Uy, UY, tiny)
        if -noise <= g < 0 and g > best_g:
            best, best_g = name, g
    return best


def _evaluate_pieces(pieces, t_out):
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


# ---------------------------------------------------------------------------
# strain control
# ---------------------------------------------------------------------------

def strain_history_reference(material, times, strain_fn, strain_rate_fn, U0=0.0, method="LSODA",
                             rtol=1e-10, atol=None, t_eval=None, *, max_step=np.inf,
                             time_limit=None, dps=None, scan_points=64, time_scale=None, degree=None,
                             strain_scale=None):
    """Reference solution of an imposed strain history, by ODE integration with events.

    Integrates eq. ``eq-evol-u-smooth``, dU/dt = epsdot (1 - h(U) H(U epsdot)),
    with the stress of eq. ``eq:stresselasticviscous``, sigma = mu U + eta epsdot,
    restarting at every switch of branch (see the module docstring).

    Parameters
    ----------
    material : Material
    times : increasing array of times >= 0
        Integration from ``times[0]`` (where U = U0) to ``times[-1]``; the
        integration is also restarted at every intermediate time (put the kinks
        of a piecewise history there).  Output at these times unless ``t_eval``.
    strain_fn, strain_rate_fn : callables of t
        eps(t) (used for the output) and d eps/dt (drives the ODE).  In the mp
        path they receive mpf numbers and must use mpmath functions.
    U0 : real
        Elastic strain at ``times[0]``.
    method : one of :data:`METHODS` (scipy ``solve_ivp``), default "LSODA".
    rtol, atol : tolerances (atol default: rtol times the scale of U, min(U_Y, strain travel),
        and rtol times the strain travel for the strain component).
    strain_scale : typical strain excursion (default: estimated by sampling ``strain_fn``
        at the given times and at 64 incommensurate points); sets the default atol.
    t_eval : optional output times within [times[0], times[-1]].
    max_step : largest solver step (default unbounded).
    time_limit : wall-clock seconds; beyond, :class:`NoConvergence` ("... stalled ...").
    dps : int, optional
        Integrate instead with mpmath's Taylor-series ``odefun`` at ``dps`` digits
        (short histories); switch points located by ``findroot`` on a scan of
        ``scan_points`` sub-intervals per interval of ``times``.  The callables
        must then compute with the library's private context
        ``m = vep_exact.mp(dps).mp`` (mpmath's Taylor method differentiates them
        at a raised precision of that context; a callable that does not is
        refused with InvalidParameter).
    time_scale, degree : mp path only
        Time unit of the Taylor steps (default span/4; a step is at most half
        of it) and the Taylor degree (default mpmath's, 3 + 1.5 dps; mpmath works at
        (degree + 1) times the precision while building a series, so a lower
        degree is faster, but mpmath sizes its steps from the last Taylor
        coefficient alone, which can vanish by symmetry: a low degree can then
        cost digits).

    Returns
    -------
    ReferenceResult
        Unpacks as ``t, strain, U, stress``.

    Examples
    --------
    >>> import math
    >>> from vep_exact import Material, Heaviside
    >>> r = strain_history_reference(Material(1.0, 0.0, Heaviside(1.0)), [0.0, 3.0],
    ...                              lambda t: t, lambda t: 1.0)
    >>> [round(float(u), 8) for u in r.U]           # U = min(eps, U_Y)
    [0.0, 1.0]
    >>> [(s.kind, round(s.t, 8)) for s in r.switches]
    [('yield+', 1.0)]
    """
    material = _check_material(material)
    t = _check_times("times", times)
    _check_callable("strain_fn", strain_fn)
    _check_callable("strain_rate_fn", strain_rate_fn)
    U0f = check_real("U0", U0)
    _check_method(method)
    rtol, atol = _check_tol(rtol, atol) if dps is None else (rtol, atol)
    time_limit = _check_time_limit(time_limit)
    te = t if t_eval is None else _t_eval_within(t_eval, t[0], t[-1])
    if dps is not None:
        return _mp_strain(material, t, te, strain_fn, strain_rate_fn, U0, dps, scan_points, time_limit,
                          time_scale, degree)
    try:
        max_step = float(max_step)
    except (TypeError, ValueError):
        raise InvalidParameter(f"max_step={max_step!r} must be a positive number") from None
    if not max_step > 0:
        raise InvalidParameter(f"max_step={max_step!r} must be > 0")

    def rate(tt, U):
        return float(strain_rate_fn(tt))

    probes = _probe_times(t)
    eps_probe = np.array([float(strain_fn(x)) for x in probes])
    r_probe = np.array([rate(x, 0.0) for x in probes])
    if not (np.all(np.isfinite(eps_probe)) and np.all(np.isfinite(r_probe))):
        raise InvalidParameter("strain_fn and strain_rate_fn must return finite numbers")
    prob = _FloatProblem(material, rate)
    travel = float(np.max(np.abs(eps_probe - eps_probe[0]))) if strain_scale is None else \
        check_positive("strain_scale", strain_scale)
    scale_U = max(min(prob.UY, travel), abs(U0f)) or prob.UY
    atol_vec = _atol_vec(atol, rtol, scale_U, max(travel, scale_U))
    pieces, switches, nfev, _ = _float_engine(prob, t, U0f, method=method, rtol=rtol, atol_vec=atol_vec,
                                              max_step=max_step, time_limit=time_limit)
    U, eps_int = _evaluate_pieces(pieces, te)
    strain = np.array([float(strain_fn(x)) for x in te])
    srate = np.array([rate(x, 0.0) for x in te])
    # the ODE is driven by strain_rate_fn; strain_fn must be its integral
    mismatch = float(np.max(np.abs(eps_int + eps_probe[0] - strain)))
    if mismatch > max(1e-6, 1e4 * rtol) * max(travel, float(np.max(np.abs(strain - eps_probe[0]))), 1e-300):
        raise InvalidParameter(
            f"strain_fn and strain_rate_fn disagree: the integral of strain_rate_fn differs from "
            f"strain_fn by {mismatch:.3g} (strain travel {travel:.3g})")
    stress = prob.mu * U + prob.eta * srate
    return ReferenceResult(te, strain, U, stress, srate, tuple(switches), nfev, tuple(pieces))


def _probe_times(t, n=64):
    """Where the history is sampled to set tolerances: the given times (at most 1000 of them)
    and n interior points at golden-ratio fractions of the span (incommensurate with any
    period, so that a periodic history is not sampled at one phase only)."""
    frac = np.mod(np.arange(1, n + 1) * 0.6180339887498949, 1.0)
    given = t if len(t) <= 1000 else t[np.linspace(0, len(t) - 1, 1000).astype(int)]
    return np.union1d(given, t[0] + (t[-1] - t[0]) * frac)


def _atol_vec(atol, rtol, scale_U, scale_eps, n_extra=0, extra_scale=1.0):
    """Absolute tolerances: rtol times the scale of U, of the strain and of the extra components."""
    a_U = atol if atol is not None else rtol * scale_U
    a_e = atol if atol is not None else rtol * scale_eps
    return np.array([a_U, a_e] + [rtol * extra_scale] * n_extra)


def _check_oscillation(gamma, omega):
    g = check_real("gamma", gamma)
    if g <= 0:
        raise InvalidParameter(f"gamma={gamma!r} must be > 0 (strain amplitude)")
    w = check_real("omega", omega)
    if w <= 0:
        raise InvalidParameter(f"omega={omega!r} must be > 0 (angular frequency, rad/s)")
    return g, w


def oscillation_reference(material, gamma, omega, cycles=3, points_per_cycle=200, method="LSODA",
                          rtol=1e-10, atol=None, *, time_limit=None, dps=None):
    """Oscillatory strain eps = gamma sin(omega t) from rest (U = 0 at t = 0), integrated.

    The paper's oscillating shear (section "Oscillating shear"), through
    :func:`strain_history_reference` with a restart at every period.

    Returns
    -------
    ReferenceResult on ``cycles * points_per_cycle + 1`` equally spaced times.

    Examples
    --------
    >>> from vep_exact import Material, Heaviside
    >>> r = oscillation_reference(Material(1.0, 0.0, Heaviside(1.0)), 2.0, 1.0, cycles=1,
    ...                           points_per_cycle=4)
    >>> [round(float(u), 6) for u in r.U]   # saturates at U_Y = 1 then unloads by 2
    [0.0, 1.0, -1.0, -1.0, 1.0]
    """
    material = _check_material(material)
    g, w = _check_oscillation(gamma, omega)
    if isinstance(cycles, bool) or not isinstance(cycles, (int, np.integer)) or cycles < 1:
        raise InvalidParameter(f"cycles={cycles!r} must be an integer >= 1")
    if isinstance(points_per_cycle, bool) or not isinstance(points_per_cycle, (int, np.integer)) \
            or points_per_cycle < 2:
        raise InvalidParameter(f"points_per_cycle={points_per_cycle!r} must be an integer >= 2")
    T = 2 * math.pi / w
    breaks = T * np.arange(cycles + 1)
    te = np.linspace(0.0, cycles * T, cycles * points_per_cycle + 1)
    if dps is not None:
        from ..context import mp as mp_ctx
        m = mp_ctx(dps).mp
        gm, wm = m.mpf(gamma) if not isinstance(gamma, float) else m.mpf(repr(gamma)), \
            m.mpf(omega) if not isinstance(omega, float) else m.mpf(repr(omega))
        Tm = 2 * m.pi / wm
        breaks = [Tm * k for k in range(cycles + 1)]
        te = [Tm * k / points_per_cycle for k in range(cycles * points_per_cycle + 1)]
        return _mp_strain(material, breaks, te, lambda x: gm * m.sin(wm * x), lambda x: gm * wm * m.cos(wm * x),
                          0, dps, 64, time_limit, 1 / wm, None)
    return strain_history_reference(material, breaks, lambda x: g * math.sin(w * x),
                                    lambda x: g * w * math.cos(w * x), 0.0, method, rtol, atol,
                                    t_eval=te, time_limit=time_limit, strain_scale=2 * g)


def moduli_reference(material, gamma, omega, method="LSODA", rtol=1e-10, atol=None, *, tol=None,
                     max_cycles=500, time_limit=None, gauss_nodes=8):
    """G', G'' of the periodic cycle under eps = gamma sin(omega t), by integration (eq. G''integral).

    With eps = gamma sin(omega t) over a period T = 2 pi / omega, eq. ``eq:G''integral``
    reads (first harmonic)::

        G'  = (omega / (pi gamma)) int_0^T sigma(t) sin(omega t) dt
        G'' = (omega / (pi gamma)) int_0^T sigma(t) cos(omega t) dt

    with sigma = mu U + eta epsdot from the integrated U(t).

    The periodic cycle: the state at the start of a period is U alone, so the
    period map U_k -> U_{k+1} is iterated from rest with Steffensen (Aitken)
    acceleration, every value coming from the integrator; it stops when two
    successive cycles start within ``tol`` (default 10 rtol min(U_Y, gamma)).  The two
    integrals are carried as ODE components (so they restart at every switch)
    and recomputed by Gauss-Legendre on the dense output split at every solver
    step and switch.

    Returns
    -------
    ModuliReference
        Unpacks as ``storage, loss, error``.

    Examples
    --------
    >>> from vep_exact import Material, Heaviside
    >>> G1, G2, err = moduli_reference(Material(2.0, 0.5, Heaviside(1.0)), 0.5, 3.0)
    >>> round(G1, 7), round(G2, 7)     # purely elastic: G' = mu, G'' = eta omega
    (2.0, 1.5)
    """
    material = _check_material(material)
    g, w = _check_oscillation(gamma, omega)
    _check_method(method)
    rtol, atol = _check_tol(rtol, atol)
    time_limit = _check_time_limit(time_limit)
    if isinstance(max_cycles, bool) or not isinstance(max_cycles, (int, np.integer)) or max_cycles < 2:
        raise InvalidParameter(f"max_cycles={max_cycles!r} must be an integer >= 2")
    mu, eta = float(material.mu), float(material.eta)
    UY = float(material.yield_function.U_Y)
    tol = 10 * rtol * min(UY, g) if tol is None else check_positive("tol", tol)
    T = 2 * math.pi / w
    wall0 = time.monotonic()

    def rate(tt, U):
        return g * w * math.cos(w * tt)

    prob = _FloatProblem(material, rate)

    def sig(tt, U, r):
        return mu * U + eta * r

    extra = [lambda tt, U, r: sig(tt, U, r) * math.sin(w * tt),
             lambda tt, U, r: sig(tt, U, r) * math.cos(w * tt)]
    scale_U = min(UY, g)
    sscale = (mu * scale_U + eta * g * w) * T
    atol_vec = _atol_vec(atol, rtol, scale_U, g, n_extra=2, extra_scale=sscale)
    nfev_total = [0]

    def cycle(U_start, dense=False):
        left = None if time_limit is None else time_limit - (time.monotonic() - wall0)
        if left is not None and left <= 0:
            raise NoConvergence(f"reference moduli stalled: time_limit={time_limit} s exceeded")
        pieces, switches, nfev, y = _float_engine(prob, [0.0, T], U_start, method=method, rtol=rtol,
                                                  atol_vec=atol_vec, max_step=T / 8, time_limit=left,
                                                  extra=extra, record_dense=dense)
        nfev_total[0] += nfev
        c = w / (math.pi * g)
        return float(y[0]), c * y[2], c * y[3], pieces

    # from rest: a first cycle, then Steffensen on the period map
    x = 0.0
    n_cycles = 0
    x1, *_ = cycle(x)
    n_cycles += 1
    x = x1
    converged = False
    while n_cycles < max_cycles:
        x1, *_ = cycle(x)
        n_cycles += 1
        if abs(x1 - x) <= tol:
            x = x1
            converged = True
            break
        x2, *_ = cycle(x1)
        n_cycles += 1
        if abs(x2 - x1) <= tol:
            x = x2
            converged = True
            break
        den = x2 - 2 * x1 + x
        xa = x - (x1 - x) ** 2 / den if den != 0 else x2
        bound = max(abs(x), abs(x1), abs(x2), UY, g) * 2
        x = xa if math.isfinite(xa) and abs(xa) <= bound else x2
    if not converged:
        raise NoConvergence(f"reference moduli: the cycle is not periodic to tol={tol!r} "
                            f"after {max_cycles} cycles (gamma={g!r})")
    # two successive periodic cycles, the second with dense output for the quadrature check
    xa_, G1a, G2a, _ = cycle(x)
    xb_, G1b, G2b, pieces = cycle(xa_, dense=True)
    n_cycles += 2
    G1q, G2q = _gauss_moduli(pieces, mu, eta, g, w, gauss_nodes)
    # cycle-to-cycle + quadrature disagreement, plus the global error of the
    # integration (observed up to ~ 15 rtol relative against the exact engine)
    floor = 20 * rtol * (abs(G1b) + abs(G2b))
    e1 = abs(G1a - G1b) + abs(G1b - G1q) + floor
    e2 = abs(G2a - G2b) + abs(G2b - G2q) + floor
    return ModuliReference(float(G1b), float(G2b), float(max(e1, e2)), float(e1), float(e2),
                           n_cycles, float(xa_), nfev_total[0])


def _gauss_moduli(pieces, mu, eta, g, w, n):
    """Gauss-Legendre quadrature of eq. G''integral on the dense output, split at every step."""
    x, wt = np.polynomial.legendre.leggauss(n)
    s1 = s2 = 0.0
    for (ta, tb, _m, _s, dense) in pieces:
        ts = np.asarray(dense.ts, dtype=float)
        ts = np.clip(ts, min(ta, tb), max(ta, tb))
        for a, b in zip(ts[:-1], ts[1:]):
            if b <= a:
                continue
            nodes = 0.5 * (a + b) + 0.5 * (b - a) * x
            U = dense(nodes)[0]
            sig = mu * U + eta * g * w * np.cos(w * nodes)
            s1 += 0.5 * (b - a) * np.sum(wt * sig * np.sin(w * nodes))
            s2 += 0.5 * (b - a) * np.sum(wt * sig * np.cos(w * nodes))
    c = w / (math.pi * g)
    return c * s1, c * s2


# ---------------------------------------------------------------------------
# stress control
# ---------------------------------------------------------------------------

def stress_history_reference(material, times, stress_fn, U0=0.0, method="LSODA", rtol=1e-10, atol=None,
                             t_eval=None, *, max_step=np.inf, time_limit=None, dps=None,
                             scan_points=64, time_scale=None, degree=None):
    """Reference solution of an imposed stress history (eta > 0), by ODE integration with events.

    eta epsdot = sigma(t) - mu U (eq. ``eq:stresselasticviscous``) and
    dU/dt = epsdot (1 - h(U) H(U epsdot)) (eq. ``eq-evol-u-smooth``); events where
    epsdot changes sign (sigma - mu U = 0), |U| reaches U_y / U_Y, U crosses 0.

    Parameters
    ----------
    material : Material with eta > 0
    times : increasing times >= 0 (start, restarts, end; output unless ``t_eval``)
    stress_fn : callable of t (mpf in the mp path)
    U0, method, rtol, atol, t_eval, max_step, time_limit, dps, scan_points, time_scale, degree :
        as in :func:`strain_history_reference` (mp default time_scale: min(lambda, span/4)).

    Returns
    -------
    StressReferenceResult
        Unpacks as ``t, U, strain_rate, strain`` (strain = 0 at ``times[0]``).

    Examples
    --------
    >>> import math
    >>> from vep_exact import Material, Heaviside
    >>> r = stress_history_reference(Material(1.0, 1.0, Heaviside(1.0)), [0.0, 1.0], lambda t: 0.5)
    >>> round(float(r.U[-1]), 9) == round(0.5 * (1 - math.exp(-1.0)), 9)
    True
    """
    material = _check_material(material)
    if float(material.eta) == 0:
        raise InvalidParameter("eta=0: stress control needs eta > 0 (eta epsdot = sigma - mu U)")
    t = _check_times("times", times)
    _check_callable("stress_fn", stress_fn)
    U0f = check_real("U0", U0)
    _check_method(method)
    rtol, atol = _check_tol(rtol, atol) if dps is None else (rtol, atol)
    time_limit = _check_time_limit(time_limit)
    te = t if t_eval is None else _t_eval_within(t_eval, t[0], t[-1])
    if dps is not None:
        return _mp_stress(material, t, te, stress_fn, U0, dps, scan_points, time_limit, time_scale, degree)
    try:
        max_step = float(max_step)
    except (TypeError, ValueError):
        raise InvalidParameter(f"max_step={max_step!r} must be a positive number") from None
    if not max_step > 0:
        raise InvalidParameter(f"max_step={max_step!r} must be > 0")
    mu, eta = float(material.mu), float(material.eta)

    def rate(tt, U):
        return (float(stress_fn(tt)) - mu * U) / eta

    s_probe = np.array([float(stress_fn(x)) for x in _probe_times(t)])
    if not np.all(np.isfinite(s_probe)):
        raise InvalidParameter("stress_fn must return finite numbers")
    prob = _FloatProblem(material, rate)
    s_max = float(np.max(np.abs(s_probe)))
    scale_U = max(min(prob.UY, s_max / mu), abs(U0f)) or prob.UY
    scale_eps = max(scale_U, (s_max + mu * abs(U0f)) / eta * (t[-1] - t[0]))
    atol_vec = _atol_vec(atol, rtol, scale_U, scale_eps)
    pieces, switches, nfev, _ = _float_engine(prob, t, U0f, method=method, rtol=rtol, atol_vec=atol_vec,
                                              max_step=max_step, time_limit=time_limit)
    U, eps = _evaluate_pieces(pieces, te)
    sig = np.array([float(stress_fn(x)) for x in te])
    srate = (sig - mu * U) / eta
    return StressReferenceResult(te, U, srate, eps, sig, tuple(switches), nfev, tuple(pieces))


def creep_reference(material, sigma_app, times, U0=0.0, method="LSODA", rtol=1e-10, atol=None, *,
                    time_limit=None, dps=None, scan_points=64, time_scale=None, degree=None):
    """Creep under a constant applied stress from t = 0 (paper, section "Creep"), integrated.

    eta epsdot = sigma_app - mu U, dU/dt = epsdot (1 - h(U) H(U epsdot)), U(0) = U0.

    Parameters
    ----------
    sigma_app : real (Pa), or str for the mp path
    times : output times >= 0, increasing (the integration starts at t = 0)
    dps : digits for the mpmath Taylor-series path

    Returns
    -------
    StressReferenceResult (strain counted from t = 0)

    Examples
    --------
    >>> import math
    >>> from vep_exact import Material, Heaviside
    >>> r = creep_reference(Material(1.0, 2.0, Heaviside(1.0)), 1.5, [0.0, 4.0, 6.0])
    >>> t_star = -2.0 * math.log(1 - 1 / 1.5)   # U reaches U_Y = 1 at t*
    >>> abs(r.switches[0].t - t_star) < 1e-8
    True
    >>> round(float(r.strain_rate[-1]), 8)      # (sigma - mu U_Y) / eta
    0.25
    """
    material = _check_material(material)
    if float(material.eta) == 0:
        raise InvalidParameter("eta=0: creep needs eta > 0 (eta epsdot = sigma - mu U)")
    s = check_real("sigma_app", sigma_app)
    te = _check_times("times", times, min_len=1)
    breaks = np.concatenate([[0.0], te]) if te[0] > 0 else te
    if len(breaks) < 2:
        raise InvalidParameter("times must reach beyond t = 0")
    if dps is not None:
        from ..context import mp as mp_ctx
        m = mp_ctx(dps).mp
        sm = m.mpf(sigma_app) if not isinstance(sigma_app, float) else m.mpf(repr(sigma_app))
        res = _mp_stress(material, [breaks[0], breaks[-1]], breaks, lambda x: sm, U0, dps, scan_points,
                         time_limit, time_scale, degree)
    else:
        res = stress_history_reference(material, [breaks[0], breaks[-1]], lambda x: s, U0, method, rtol,
                                       atol, t_eval=breaks, time_limit=time_limit)
    if te[0] > 0:
        res = StressReferenceResult(res.t[1:], res.U[1:], res.strain_rate[1:], res.strain[1:],
                                    res.stress[1:], res.switches, res.nfev, res.pieces)
    return res


# ---------------------------------------------------------------------------
# mp engine: mpmath odefun (Taylor series) piece by piece, switches by findroot
# ---------------------------------------------------------------------------

def _mp_num(m, x):
    if isinstance(x, (np.floating, np.integer)):
        x = x.item()
    if isinstance(x, float):
        return m.mpf(repr(x))
    return m.mpf(x)


def _mp_engine(material, breaks, t_out, rate_of, U0, dps, scan_points, time_limit, time_scale, degree):
    """mp analogue of :func:`_float_engine`; returns (pieces, switches, nfev, U_out, eps_out)."""
    from ..context import mp as mp_ctx

    if isinstance(scan_points, bool) or not isinstance(scan_points, (int, np.integer)) or scan_points < 1:
        raise InvalidParameter(f"scan_points={scan_points!r} must be an integer >= 1")
    ctx = mp_ctx(dps)
    m = ctx.mp
    yf = material.yield_function
    Uy, UY, clipped = yf.U_y_in(ctx), yf.U_Y_in(ctx), bool(yf.clipped)
    tiny = m.mpf(2) ** (-m.prec * 4)
    wall0 = time.monotonic()
    nfev = [0]
    Ts = _mp_num(m, time_scale)
    degree = _mp_degree(degree)

    def hval(U):
        v = yf.h(U, ctx)
        return v[()] if isinstance(v, np.ndarray) else v

    def clock():
        if time_limit is not None and time.monotonic() - wall0 > time_limit:
            raise NoConvergence(f"reference integration (mp, dps={dps}) stalled: time_limit={time_limit} s exceeded")

    breaks = [_mp_num(m, b) for b in breaks]
    t_out = [_mp_num(m, x) for x in t_out]
    U_out = [None] * len(t_out)
    e_out = [None] * len(t_out)
    pieces, switches = [], []
    y = [_mp_num(m, U0), m.zero]
    k_out = 0
    for ib in range(len(breaks) - 1):
        ta, tb = breaks[ib], breaks[ib + 1]
        span = tb - ta
        rs = 0
        for frac in (m.mpf(10) ** (-dps // 2), 0):
            rs = _sgn(rate_of(ta + frac * span, y[0]))
            if rs:
                break
        new = _classify(y[0], rs, Uy, UY, clipped)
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
                if md == PLASTIC:
                    dU = r * (1 - hval(U))
                elif md == SATURATED:
                    dU = 0 * r
                else:
                    dU = r
                return [Ts * dU, Ts * r]

            sol_s = m.odefun(F, m.zero, y0, degree=degree)

            def sol(tt, sol_s=sol_s, t0=t0):
                s = (_mp_num(m, tt) - t0) / Ts
                return sol_s(s if s > 0 else m.zero)

            specs = _events_of(md, sg, clipped)

            def gvals(tt):
                yy = sol(tt)
                r = rate_of(tt, yy[0])
                return [_event_value(nm, sg, yy[0], r, Uy, UY, tiny) for nm, _k in specs]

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
                        root = _mp_bracket_root(m, gj, t_prev, tk)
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
            U_new, mode, sign = _after_event(fired, md, sg, y_end[0], Uy, UY, clipped)
            y_end[0] = U_new
            switches.append(Switch(t_end, fired, U_new, mode))
            if t_end - t0 <= m.eps * max(abs(t0), span):
                stalled += 1
                if stalled > _MAX_STALLED_RESTARTS:
                    raise NoConvergence(f"reference integration (mp) stalled near t={t0}")
            else:
                stalled = 0
            y, ta = y_end, t_end
    # outputs exactly at the end
    while k_out < len(t_out):
        U_out[k_out], e_out[k_out] = y[0], y[1]
        k_out += 1
    return pieces, switches, nfev[0], np.array(U_out, dtype=object), np.array(e_out, dtype=object), ctx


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


def _mp_time_scale(time_scale, default):
    if time_scale is None:
        return default
    return check_positive("time_scale", time_scale)


def _mp_degree(degree):
    if degree is None:
        return None
    if isinstance(degree, bool) or not isinstance(degree, (int, np.integer)) or not 2 <= degree <= 500:
        raise InvalidParameter(f"degree={degree!r} must be an integer in [2, 500]")
    return int(degree)


def _mp_bracket_root(m, g, a, b):
    """Root of g in [a, b] with g(a) < 0 <= g(b): Anderson-Bjorck (mpmath findroot), bisection fallback."""
    def gc(t):  # the solver may probe a hair outside the bracket
        return g(a if t < a else (b if t > b else t))

    try:
        r = m.findroot(gc, (a, b), solver="anderson", verify=False)
        if a <= r <= b and abs(g(r)) <= m.mpf(2) ** (-m.prec // 2):
            return r
    except (ValueError, ZeroDivisionError):
        pass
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


def _mp_strain(material, breaks, t_out, strain_fn, strain_rate_fn, U0, dps, scan_points, time_limit,
               time_scale, degree):
    from ..context import mp as mp_ctx
    ctx = mp_ctx(dps)
    m = ctx.mp
    if isinstance(U0, float):
        U0 = repr(U0)
    span = float(breaks[-1]) - float(breaks[0])
    Ts = _mp_time_scale(time_scale, span / 4)

    _check_mp_function("strain_rate_fn", strain_rate_fn, breaks[0], breaks[-1], m, dps)

    def rate_of(tt, U):
        return m.mpf(strain_rate_fn(tt))

    pieces, switches, nfev, U, _eps, ctx = _mp_engine(material, breaks, t_out, rate_of, U0, dps, scan_points,
                                                      time_limit, Ts, degree)
    tm = np.array([_mp_num(m, x) for x in t_out], dtype=object)
    strain = np.array([m.mpf(strain_fn(x)) for x in tm], dtype=object)
    srate = np.array([m.mpf(strain_rate_fn(x)) for x in tm], dtype=object)
    mu, eta = material.params(ctx)
    stress = np.array([mu * u + eta * r for u, r in zip(U, srate)], dtype=object)
    return ReferenceResult(tm, strain, U, stress, srate, tuple(switches), nfev, tuple(pieces))


def _mp_stress(material, breaks, t_out, stress_fn, U0, dps, scan_points, time_limit, time_scale, degree):
    from ..context import mp as mp_ctx
    ctx = mp_ctx(dps)
    m = ctx.mp
    mu, eta = material.params(ctx)
    if isinstance(U0, float):
        U0 = repr(U0)
    span = float(breaks[-1]) - float(breaks[0])
    lam = float(material.eta) / float(material.mu)
    Ts = _mp_time_scale(time_scale, min(lam, span / 4))

    _check_mp_function("stress_fn", stress_fn, breaks[0], breaks[-1], m, dps)

    def rate_of(tt, U):
        return (m.mpf(stress_fn(tt)) - mu * U) / eta

    pieces, switches, nfev, U, eps, ctx = _mp_engine(material, breaks, t_out, rate_of, U0, dps, scan_points,
                                                     time_limit, Ts, degree)
    tm = np.array([_mp_num(m, x) for x in t_out], dtype=object)
    sig = np.array([m.mpf(stress_fn(x)) for x in tm], dtype=object)
    srate = np.array([(s - mu * u) / eta for s, u in zip(sig, U)], dtype=object)
    return StressReferenceResult(tm, U, srate, eps, sig, tuple(switches), nfev, tuple(pieces))
