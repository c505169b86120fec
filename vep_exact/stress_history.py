"""Piecewise-constant stress histories: multi-step creep and recovery.

The state of the model under an imposed stress is the elastic strain U alone
(eq. ``eq:stresselasticviscous`` gives the strain rate from U), so a
piecewise-constant stress history is solved step by step: each step is a creep
(:func:`vep_exact.creep.creep_segments`, closed forms) started from the U reached
at the end of the previous step, and the strain is accumulated across steps.
Within a step the usual regimes apply: elastic unloading while sigma - mu U has
the sign opposite to U, elastic loading below U_y, plastic loading above.

Recovery (the stress removed after a creep) is the two-step history
sigma -> 0: U relaxes elastically, U = U_1 exp(-(t - t_1)/lambda), and the
strain recovers by U_1 (the plastic strain stays).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .context import as_context
from .creep import _check_material, _check_stress, _check_times, creep_segments
from .errors import InvalidParameter, check_count, check_positive, check_real
from .stress_segments import SineStress, evaluate_segments

#: the most stress steps of one history (each is a creep solved from the state the previous one left)
MAX_STEPS = 10_000

__all__ = ["stress_history", "recovery", "StressHistoryResult", "StepInfo", "stress_oscillation",
           "StressOscillationResult"]


@dataclass(frozen=True)
class StepInfo:
    """One constant-stress step: [t_start, t_end), applied stress, state at its start.

    ``yield_time`` / ``onset_time``: absolute times at which |U| reaches U_Y /
    plastic flow starts during the step (None if not within the step).

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> step = recovery(Material(1.0, 1.0, Heaviside(1.0)), 0.5, 1.0, [2.0]).steps[0]
    >>> isinstance(step, StepInfo), float(step.t_start), float(step.t_end), float(step.sigma)
    (True, 0.0, 1.0, 0.5)
    """

    t_start: object
    t_end: object
    sigma: object
    U_start: object
    strain_start: object
    yield_time: object
    onset_time: object


@dataclass(frozen=True)
class StressHistoryResult:
    """Response to a piecewise-constant stress history.

    ``times``, ``stress`` (applied), ``U``, ``strain_rate``, ``strain`` (from 0
    at t = 0) are arrays; ``steps`` lists :class:`StepInfo` (including the
    zero-stress intervals before the first step and in gaps); ``yield_time`` is
    the first time |U| reaches U_Y (None if never).

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> r = recovery(Material(1.0, 1.0, Heaviside(1.0)), 0.5, 1.0, [0.5, 2.0])
    >>> isinstance(r, StressHistoryResult), r.stress.tolist(), len(r.steps)
    (True, [0.5, 0.0], 2)
    """

    times: np.ndarray
    stress: np.ndarray
    U: np.ndarray
    strain_rate: np.ndarray
    strain: np.ndarray
    steps: list
    yield_time: object
    ctx: object = field(repr=False, default=None)

    def records(self):
        return [{"time": t, "stress": s, "U": u, "strain_rate": r, "strain": e}
                for t, s, u, r, e in zip(self.times, self.stress, self.U, self.strain_rate, self.strain)]


def _normalise_steps(steps):
    """Steps as a list of (t_start, t_end or None, sigma) with zero-stress gaps filled in."""
    if isinstance(steps, (str, bytes)) or not hasattr(steps, "__iter__"):
        raise InvalidParameter("steps must be a list of (t_start, sigma) or (t_start, t_end, sigma)")
    if hasattr(steps, "__len__"):
        check_count("steps", len(steps), MAX_STEPS)
    raw = list(steps)
    if not raw:
        raise InvalidParameter("steps is empty")
    out = []
    for i, st in enumerate(raw):
        try:
            st = tuple(st)
        except TypeError:
            raise InvalidParameter(f"steps[{i}]={st!r} must be (t_start, sigma) or (t_start, t_end, sigma)") from None
        if len(st) == 2:
            t0, sig = st
            t1 = None
        elif len(st) == 3:
            t0, t1, sig = st
        else:
            raise InvalidParameter(f"steps[{i}]={st!r} must be (t_start, sigma) or (t_start, t_end, sigma)")
        f0 = check_real(f"steps[{i}] t_start", t0)
        if f0 < 0:
            raise InvalidParameter(f"steps[{i}] t_start={t0!r} must be >= 0")
        if t1 is not None:
            f1 = check_real(f"steps[{i}] t_end", t1)
            if not f1 > f0:
                raise InvalidParameter(f"steps[{i}] t_end={t1!r} must be > t_start={t0!r}")
        _check_stress(f"steps[{i}] sigma", sig)
        out.append((t0, t1, sig))
    filled = []
    prev_end = 0.0
    prev_end_raw = 0
    for i, (t0, t1, sig) in enumerate(out):
        f0 = float(t0)
        if i > 0:
            pf0 = float(out[i - 1][0])
            if not f0 > pf0:
                raise InvalidParameter(f"steps[{i}] t_start={t0!r} must be > steps[{i-1}] t_start={out[i-1][0]!r}")
            if out[i - 1][1] is not None and float(out[i - 1][1]) > f0:
                raise InvalidParameter(f"steps[{i-1}] (ends at {out[i-1][1]!r}) overlaps steps[{i}] "
                                       f"(starts at {t0!r})")
        if f0 > prev_end:
            filled.append((prev_end_raw, t0, 0))
        end = t1 if t1 is not None else (out[i + 1][0] if i + 1 < len(out) else None)
        filled.append((t0, end, sig))
        if end is None:
            break
        prev_end, prev_end_raw = float(end), end
    if filled[-1][1] is not None:
        filled.append((filled[-1][1], None, 0))
    return filled


def stress_history(material, steps, times, U0=0, ctx=None, dps=None) -> StressHistoryResult:
    """Response to a piecewise-constant applied stress (multi-step creep).

    Each step is solved in closed form (paper, section "Creep under constant
    applied stress", eqs. ``eq:stresselasticviscous`` and ``eq-evol-u-smooth``)
    from the state U reached at the end of the previous step.

    Parameters
    ----------
    material : Material
    steps : list of (t_start, sigma) or (t_start, t_end, sigma)
        t_start strictly increasing, >= 0.  A 2-tuple step lasts until the next
        step starts (the last one for ever); a 3-tuple step ends at t_end, and the
        stress is 0 in gaps, before the first step and after the last 3-tuple step.
        Steps may not overlap.
    times : non-decreasing times >= 0 (s)
    U0 : elastic strain at t = 0
    ctx, dps : number context or digits

    Examples
    --------
    >>> from vep_exact import Material, Heaviside
    >>> m = Material(1.0, 1.0, Heaviside(1.0))
    >>> r = stress_history(m, [(0, 0.5), (1.0, 0.0)], [1.0, 2.0])
    >>> round(float(r.U[1] / r.U[0]), 12) == round(math.exp(-1), 12)   # elastic recovery
    True
    """
    _check_material(material)
    ctx = as_context(ctx, dps)
    check_real("U0", U0)
    t = _check_times(times, ctx)
    plan = _normalise_steps(steps)
    U = ctx.zeros_like(t)
    rate = ctx.zeros_like(t)
    strain = ctx.zeros_like(t)
    stress = ctx.zeros_like(t)
    infos = []
    u_state = ctx.convert(U0)
    e_state = 0 * u_state
    yt = None
    for t0_raw, t1_raw, sig in plan:
        t0 = ctx.convert(t0_raw)
        t1 = ctx.convert(t1_raw) if t1_raw is not None else ctx.inf
        segs, info = creep_segments(material, sig, u_state, ctx, t0=t0)
        last = t1_raw is None
        mask = np.asarray(t >= t0, dtype=bool)
        if not last:
            mask &= np.asarray(t < t1, dtype=bool)
        if np.any(mask):
            u, r, e = evaluate_segments(segs, t[mask], ctx)
            U[mask] = u
            rate[mask] = r
            strain[mask] = e_state + e
            stress[mask] = ctx.convert(sig)
        in_step = lambda x: x is not None and (last or x < t1)  # noqa: E731
        yts = info.yield_time if in_step(info.yield_time) else None
        ons = info.onset_time if in_step(info.onset_time) else None
        infos.append(StepInfo(t0, t1, ctx.convert(sig), u_state, e_state, yts, ons))
        if yt is None and yts is not None:
            yt = yts
        if not last:
            u1, _, e1 = evaluate_segments(segs, ctx.array([t1]), ctx)
            u_state = u1[0]
            e_state = e_state + e1[0]
    return StressHistoryResult(t, stress, U, rate, strain, infos, yt, ctx)


def recovery(material, sigma_app, t_load, times, U0=0, ctx=None, dps=None) -> StressHistoryResult:
    """Creep under sigma_app on [0, t_load), then recovery at zero stress.

    >>> from vep_exact import Material, Heaviside
    >>> r = recovery(Material(1.0, 1.0, Heaviside(1.0)), 2.0, 5.0, [100.0])
    >>> float(r.U[0]) < 1e-40                        # U relaxes to 0 ...
    True

    Examples
    --------
    Below yield (mu = eta = U_Y = 1, sigma = 0.5 for 1 s): U = 0.5 (1 - exp(-t)),
    then the elastic strain relaxes as exp(-(t - 1)):

    >>> import math
    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> r = recovery(Material(1.0, 1.0, Heaviside(1.0)), 0.5, 1.0, [0.5, 2.0])
    >>> U_load = 0.5 * (1 - math.exp(-1.0))
    >>> bool(np.allclose(r.U, [0.5 * (1 - math.exp(-0.5)), U_load * math.exp(-1.0)], rtol=1e-14, atol=0))
    True
    """
    t_load_f = check_real("t_load", t_load)
    if t_load_f <= 0:
        raise InvalidParameter(f"t_load={t_load!r} must be > 0")
    return stress_history(material, [(0, t_load, sigma_app)], times, U0=U0, ctx=ctx, dps=dps)


# ============================================================================ stress-controlled oscillation
@dataclass(frozen=True)
class StressOscillationResult:
    """Periodic response to the stress sigma0 sin(omega t).

    Attributes
    ----------
    U0 : U at t = 0 (mod T) in the periodic cycle (U(t + T/2) = -U(t)).
    switches : times in [0, T/2) where the half-period changes regime, with the regime
        that starts there ('elastic' or 'plastic'): one entry per regime change, the first at 0,
        never two of the same regime in a row.
    J1, J2 : first-harmonic storage and loss compliances, strain =
        sigma0 (J' sin(omega t) - J'' cos(omega t)) + higher harmonics (1/Pa).
    G1, G2 : the moduli G' + i G'' = 1/(J' - i J'').
    strain_offset : the mean over a period of eps(t) - eps(0) along the periodic cycle, which
        is eps(T/2)/2 with eps counted from t = 0 (the centred strain eps(t) - eps(0) - strain_offset
        is what :meth:`evaluate` returns).  It is not the strain accumulated from rest: a start
        from rest reaches the cycle with a transient, see :mod:`vep_exact.stress_laos`.

    Examples
    --------
    Below yield the material is a Kelvin-Voigt solid: G' + i G'' = mu + i eta omega,
    J' - i J'' = 1/(G' + i G''):

    >>> from vep_exact import Heaviside, Material
    >>> r = stress_oscillation(Material(1.0, 1.0, Heaviside(1.0)), 0.5, 1.0)
    >>> [round(float(x), 12) for x in (r.G1, r.G2, r.J1, r.J2)]
    [1.0, 1.0, 0.5, 0.5]
    """

    sigma0: object
    omega: object
    U0: object
    switches: tuple
    J1: object
    J2: object
    G1: object
    G2: object
    strain_offset: object
    ctx: object = field(repr=False, default=None)
    _half: object = field(repr=False, default=None)
    #: (segments of [0, T/2], strain offsets at their starts, the SineStress, the material)
    _pieces: object = field(repr=False, default=None)

    def evaluate(self, times):
        """(U, strain_rate, strain) of the periodic cycle at ``times`` (strain eps(t) - eps(0) - strain_offset).

        The times are folded onto [0, T/2) with U(t + T/2) = -U(t) (the centred strain and the
        strain rate are antisymmetric in the same way), then each piece evaluates its own times
        at once.
        """
        ctx = self.ctx
        t = ctx.array(times)
        sh = t.shape
        flat = t.reshape(-1)
        T2 = ctx.pi / ctx.convert(self.omega)
        k = np.array([int(math.floor(float(ti / T2))) for ti in flat], dtype=int)
        tau = flat - k * T2 if not ctx.is_mp else np.array([ti - int(ki) * T2 for ti, ki in zip(flat, k)],
                                                             dtype=object)
        neg = np.asarray(tau < 0, dtype=bool)        # float64 rounding of the floor near a multiple of T/2
        if np.any(neg):
            tau = ctx.where(neg, tau + T2, tau)
            k = np.where(neg, k - 1, k)
        sgn = np.where(k % 2 == 1, -1, 1)
        U, R, E = self._half(tau)
        return (sgn * U).reshape(sh), (sgn * R).reshape(sh), (sgn * (E - self.strain_offset)).reshape(sh)


def _panels(a, b, lam, T2):
    """[a, b] cut into panels no longer than min(lambda, T/2)/4 (the elastic exponential and the sine resolved)."""
    L = min(lam, T2) / 4
    n = max(1, min(4096, int(math.ceil(float((b - a) / L)))))
    step = (b - a) / n
    return [(a + i * step, a + (i + 1) * step if i + 1 < n else b) for i in range(n)]


def _mp_periodic_state(material, sigma0, omega, yf, ctx, bound, tol, half, end_U):
    """(lo, hi, F(lo), F(hi)) for the mp fixed point of F(u) = U(T/2; u) + u; lo == hi when solved.

    Newton from the float64 periodic state u_0: the first step with the float64 slope F'(u_0)
    (central differences of the float64 half-period map, ~1e-8 relative), the next ones with the
    secant slope of the last two mp values.  The float64 state is good to ~1e-14, so the first
    step leaves ~1e-22 and the second the working precision: three mp half periods at 30
    digits (the last one is the cycle returned), instead of a bracket refined by secant steps.
    Solved when the next correction is below ``tol`` * bound (or stalls at the noise of F);
    otherwise the bracket of the values found (or +-bound) for the regula falsi of the caller.
    """
    from .context import FLOAT64

    lo, hi = -bound, bound
    u64 = float(stress_oscillation(material, sigma0, omega).U0)
    mu64, eta64 = material.params(FLOAT64)
    load64 = SineStress(FLOAT64, FLOAT64.convert(sigma0) / mu64, FLOAT64.convert(omega), eta64 / mu64)
    b64 = float(bound)
    dl = 1e-6 * b64
    ua, ub = max(-b64, u64 - dl), min(b64, u64 + dl)
    Fa = float(end_U(yf.stress_oscillation_half(load64, ua, FLOAT64))) + ua
    Fb = float(end_U(yf.stress_oscillation_half(load64, ub, FLOAT64))) + ub
    slope = ctx.convert((Fb - Fa) / (ub - ua))
    pts = []
    if slope > 0:
        u = ctx.convert(u64)
        du_prev = None
        for _ in range(8):
            Fu = end_U(half(u)) + u
            if pts:
                up, Fp = pts[-1]
                if u != up and Fu != Fp and (Fu - Fp) / (u - up) > 0:
                    slope = (Fu - Fp) / (u - up)
            pts.append((u, Fu))
            du = Fu / slope
            adu = ctx.fabs(du)
            if Fu == 0 or adu <= tol * bound:
                return u, u, Fu, Fu
            if du_prev is not None and adu > du_prev / 4 and adu <= 1e6 * tol * bound:
                return u, u, Fu, Fu          # stalled at the noise of F: u is as good as F allows
            du_prev = adu
            un = u - du
            if not (lo < un < hi):
                break
            u = un
    # fall back on a bracket: the closest values found on either side, else the whole range
    neg = [(x, F) for x, F in pts if F <= 0]
    pos = [(x, F) for x, F in pts if F >= 0]
    if neg:
        lo, Flo = max(neg, key=lambda p: p[0])
    else:
        Flo = end_U(half(lo)) + lo
    if pos:
        hi, Fhi = min(pos, key=lambda p: p[0])
    else:
        Fhi = end_U(half(hi)) + hi
    return lo, hi, Flo, Fhi


def stress_oscillation(material, sigma0, omega, ctx=None, dps=None) -> StressOscillationResult:
    """Periodic cycle under the imposed stress sigma0 sin(omega t), eta > 0.

    Eqs. ``eq:stresselasticviscous`` and ``eq-evol-u-smooth`` with sigma(t) =
    sigma0 sin(omega t).  The half period [0, T/2] from U(0) = u is a chain of
    segments supplied by the yield function
    (:meth:`~vep_exact.families.base.YieldFunction.stress_oscillation_half`):
    elastic segments solve the linear ODE lambda dU/dt = s0 sin(omega t) - U in
    closed form, U = U_p(t) + (U_a - U_p(t_a)) exp(-(t - t_a)/lambda) with
    U_p = s0 (sin(omega t) - omega lambda cos(omega t)) / (1 + omega^2 lambda^2);
    plastic segments stay at U = +-U_Y while s(t) exceeds U_Y for the abrupt h
    (eq. ``eq:hHeaviside``; switch times to the working precision), and are
    integrated numerically for a smooth one, lambda dU/dt = (s(t) - U)(1 - h(U)),
    in z = log(U_Y - |U|) by Gauss-Legendre collocation with step doubling
    (:mod:`vep_exact.families.gauss_collocation`; the same code in float64 and
    mp, every yield function, |U| < U_Y by construction), values at any time by
    a fresh step from the stored node before it.  Measured against an
    independent mpmath ODE solution: U0, J', J'' and the evaluated U, strain
    and strain rate within 7e-14 relative in float64 (mostly a few 1e-15)
    (tests/test_stress_oscillation_accuracy.py).  The periodic state is the fixed
    point U(T/2) = -U(0) of the half-period map, found by bracketed root finding
    in float64 and in mp by Newton steps from the float64 state (three half
    periods at 30 digits; every built-in family in ~2-4 s at omega lambda = 0.1,
    sigma0 = 3 mu U_Y on a loaded 2-core machine); the first-harmonic compliances come
    from integrals of the strain against sin and cos carried by each piece
    (closed forms on the elastic pieces, quadrature components of the
    collocation on the plastic ones).

    >>> from vep_exact import Material, Heaviside
    >>> r = stress_oscillation(Material(2.0, 1.0, Heaviside(1.0)), 1.0, 1.0)   # below yield
    >>> round(float(r.J1), 12), round(float(r.J2), 12)          # Kelvin-Voigt: mu/(mu^2+w^2 eta^2), w eta/(...)
    (0.4, 0.2)
    """
    _check_material(material)
    ctx = as_context(ctx, dps)
    yf = material.yield_function
    if float(material.eta) <= 0:
        raise InvalidParameter("stress_oscillation needs eta > 0")
    check_positive("sigma0", sigma0)
    check_positive("omega", omega)
    mu, eta = material.params(ctx)
    w = ctx.convert(omega)
    sig0 = ctx.convert(sigma0)
    load = SineStress(ctx, sig0 / mu, w, eta / mu)
    s0, T2 = load.s0, load.T2
    Y = yf.U_Y_in(ctx)

    cache = {}

    def half(u0):
        if u0 not in cache:
            cache.clear()            # only the last one is asked again (the final state)
            cache[u0] = yf.stress_oscillation_half(load, u0, ctx)
        return cache[u0]

    def end_U(segs):
        return segs[-1].evaluate(segs[-1].t1)[0]

    # periodic state: F(u) = U(T/2; u) + u = 0, F increasing, F(-bound) <= 0 <= F(bound)
    bound = Y if s0 > Y else s0 + 0 * Y
    tol = yf.stress_oscillation_rtol(ctx)
    lo, hi = -bound, bound
    if ctx.is_mp:
        lo, hi, Flo, Fhi = _mp_periodic_state(material, sigma0, omega, yf, ctx, bound, tol, half, end_U)
    else:
        Flo, Fhi = end_U(half(lo)) + lo, end_U(half(hi)) + hi
    # Illinois regula falsi, not ctx.findroot: F has no derivative and every value costs a half period
    u = ctx.regula_falsi(lambda v: end_U(half(v)) + v, lo, hi, Flo, Fhi, xtol=tol * bound, ftol=tol * bound / 8)
    segs = half(u)
    offsets = [0 * T2]
    for seg in segs[:-1]:
        offsets.append(offsets[-1] + seg.evaluate(seg.t1)[2])

    def half_eval(tau):
        """(U, rate, strain from t = 0) at the times tau of [0, T/2] (an array), each piece on its own times."""
        tau = ctx.array(tau)
        U, R, E = ctx.zeros_like(tau), ctx.zeros_like(tau), ctx.zeros_like(tau)
        done = np.zeros(tau.shape, dtype=bool)
        for k in range(len(segs) - 1, -1, -1):
            sel = ~done & (np.asarray(tau >= segs[k].t0, dtype=bool) | (k == 0))
            if np.any(sel):
                u_, r_, e_ = segs[k].evaluate(tau[sel])
                U[sel], R[sel], E[sel] = u_, r_, offsets[k] + e_
                done |= sel
        return U, R, E

    # first harmonics: over a full period the second half is the negated first half
    # int_0^T eps sin = 2 int_0^{T/2} (eps - c) sin with c the mean; same for cos
    def quad(f, a, b):
        if ctx.is_mp:  # adaptive quadrature to the working precision; float64: one 48-point Gauss-Legendre rule
            return ctx.mp.quad(f, [a, b])
        x, wt = ctx.gauss_legendre(48)
        vals = np.array([float(f(a + (b - a) * xi)) for xi in x])
        return (b - a) * float(np.dot(wt, vals))

    sin, cos = ctx.sin, ctx.cos
    Is = Ic = 0 * T2
    for k, seg in enumerate(segs):
        a_, b_ = seg.t0, seg.t1
        if not b_ > a_:
            continue
        fh = getattr(seg.evaluate, "first_harmonic", None)
        if fh is not None:
            # the piece integrated int e sin, int e cos with its own collocation: add the offset's share
            Is = Is + fh[0] + offsets[k] * (cos(w * a_) - cos(w * b_)) / w
            Ic = Ic + fh[1] + offsets[k] * (sin(w * b_) - sin(w * a_)) / w
            continue
        for pa, pb in ([(a_, b_)] if ctx.is_mp else _panels(a_, b_, load.lam, T2)):
            Is = Is + quad(lambda t, k=k, seg=seg: (offsets[k] + seg.evaluate(t)[2]) * sin(w * t), pa, pb)
            Ic = Ic + quad(lambda t, k=k, seg=seg: (offsets[k] + seg.evaluate(t)[2]) * cos(w * t), pa, pb)
    # eps(t + T/2) = c - (eps(t) - c)  with c = eps(T/2)/2 (antisymmetry about the mean)
    eT2 = half_eval(ctx.array([T2]))[2][0]
    c = eT2 / 2
    # int_0^{T/2} sin = 2/w, int_0^{T/2} cos = 0
    Is_c = Is - c * 2 / w
    Ic_c = Ic
    # full-period integrals: 2 * half-period of the centred strain; J' = (2/(sig0 T)) int eps sin
    T = 2 * T2
    J1 = 2 * (2 * Is_c) / (sig0 * T)
    J2 = -2 * (2 * Ic_c) / (sig0 * T)
    mod2 = J1 * J1 + J2 * J2
    sw = []
    for seg in segs:   # regime changes only: no repeated regime, no piece of zero length
        if not seg.t1 > seg.t0 and seg is not segs[-1]:
            continue
        if sw and sw[-1][1] == seg.kind:
            continue
        sw.append((seg.t0, seg.kind))
    sw = tuple(sw)
    return StressOscillationResult(sig0, w, u, sw, J1, J2, J1 / mod2, J2 / mod2, c, ctx, half_eval,
                                   (segs, offsets, load, material))
