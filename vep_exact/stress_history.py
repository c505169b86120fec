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
from .creep import _check_material, _check_stress, _check_times, creep_segments, evaluate_segments
from .errors import InvalidParameter, check_real

__all__ = ["stress_history", "recovery", "StressHistoryResult", "StepInfo"]


@dataclass(frozen=True)
class StepInfo:
    """One constant-stress step: [t_start, t_end), applied stress, state at its start.

    ``yield_time`` / ``onset_time``: absolute times at which |U| reaches U_Y /
    plastic flow starts during the step (None if not within the step).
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
    """
    t_load_f = check_real("t_load", t_load)
    if t_load_f <= 0:
        raise InvalidParameter(f"t_load={t_load!r} must be > 0")
    return stress_history(material, [(0, t_load, sigma_app)], times, U0=U0, ctx=ctx, dps=dps)
