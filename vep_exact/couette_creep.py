"""The Couette cell under a piecewise-constant torque: creep, multi-step histories, recovery.

Geometry, conventions and the rheometer constants: :mod:`vep_exact.couette`.  Each radius r follows the
exact stress-controlled solution (:func:`vep_exact.stress_history.stress_history`; paper, "Creep under
constant applied stress") under sigma(r, t) = Gamma(t) q(r), q = 1/(2 pi H r^2), and

    theta(t) = (1/2) int_{q2}^{q1} eps(q, t) dq/q,   Omega(t) = (1/2) int_{q2}^{q1} epsdot(q, t) dq/q.

The integrals are Gauss-Legendre panels in q, split at the fronts where a radius changes regime exactly
at t (yield, or onset of plastic flow, in the current step, or at the end of an earlier one; found by
root finding on the per-radius event times of a 24-point grid in q) and at the radii whose stress is a
yield threshold in some step, and graded so that no panel is longer than its distance to the nearest
non-analytic point outside it (the yield thresholds, q = 0): a Bernstein ellipse rho >= 5.8 on every
panel, so 12 nodes a panel give float64 and 3 2^k nodes (about dps/1.5) an mp context.  The abrupt
yield function from rest has the closed-form front r_c(t) = sqrt(|Gamma| (1 - exp(-t/lambda))/(2 pi H
mu U_Y)) (from t_Y(sigma) = -lambda log(1 - mu U_Y/sigma)), which the root finding reproduces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .context import as_context
from .couette import _check_cell, _check_convention
from .creep import _check_material, _check_times
from .errors import InvalidParameter, check_real
from .stress_history import _normalise_steps, stress_history

__all__ = ["CouetteTransient", "couette_creep", "couette_history", "couette_recovery", "local_fields"]


# ----------------------------------------------------------------------------- quadrature in q
def _nodes(ctx):
    """Gauss-Legendre nodes and weights on [0, 1]: 12 in float64, enough for the digits of an mp context
    on a panel no longer than its distance to the nearest singularity (Bernstein ellipse rho >= 5.8)."""
    if not ctx.is_mp:
        return ctx.gauss_legendre(12)
    from .quadrature import _mp_nodes

    need = ctx.dps / (2 * math.log10(5.8)) + 3
    deg = 1
    while 3 * 2 ** (deg - 1) < need:
        deg += 1
    return _mp_nodes(ctx, deg)


def _panels(ctx, a, b, breaks, singular, floor=None, end_singular=()):
    """[a, b] cut at the breaks, each piece graded so that no panel is longer than its distance to the nearest
    singular point outside it.  A singular point at a panel end is a kink of an integrand analytic on either
    side (no constraint), except those of ``end_singular``: geometric grading towards them down to ``floor``
    times the length of [a, b] (by default the working precision)."""
    pts = sorted({a, b, *[x for x in breaks if a < x < b]})
    ends = list(end_singular)
    if floor is None:
        floor = ctx.convert(10) ** (-(ctx.dps + 3)) if ctx.is_mp else 2.0 ** -55
    floor = (b - a) * floor
    out = []
    for lo, hi in zip(pts[:-1], pts[1:]):
        stack = [(lo, hi)]
        while stack:
            l, h = stack.pop()
            L = h - l
            best, side = None, 0
            for p in singular:
                if l < p < h:
                    continue
                dist = l - p if p <= l else p - h
                if dist == 0 and not any(p == e for e in ends):
                    continue
                if best is None or dist < best:
                    best, side = dist, (-1 if p <= l else 1)
            if best is None or L <= best or L <= floor:
                out.append((l, h))
            elif best <= floor:        # a singular point at an end: halve towards it
                m = l + L / 2
                out.append((m, h) if side < 0 else (l, m))
                stack.append((l, m) if side < 0 else (m, h))
            elif side < 0:             # the panel next to it as long as its distance, the rest graded on
                out.append((l, l + best))
                stack.append((l + best, h))
            else:
                out.append((h - best, h))
                stack.append((l, h - best))
    return out


def _rule(ctx, panels):
    x, w = _nodes(ctx)
    qs, ws = [], []
    for lo, hi in panels:
        L = hi - lo
        qs += [lo + L * xi for xi in x]
        ws += [L * wi for wi in w]
    return qs, ws


# ----------------------------------------------------------------------------- transient torques
@dataclass(frozen=True)
class CouetteTransient:
    """Response of the cell to a piecewise-constant torque (arrays of one entry a time).

    ``times`` (s), ``torque`` (N m, applied), ``angle`` theta (rad, from 0 at t = 0), ``rotation_rate`` Omega
    (rad/s), ``flowing_radius`` (m: the radius inside which the current step has brought the material to
    plastic flow, its yield front: where the yield time, |U| = U_Y, equals t for a yield function that
    reaches U_Y in a finite time, the onset of plastic flow, |U| = U_y, otherwise; R1 when no radius has,
    R2 when all have), ``apparent_stress`` (Pa),
    ``apparent_strain`` (1), ``apparent_rate`` (1/s) of the convention ``convention``.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.couette import CouetteCell
    >>> r = couette_creep(Material(1.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0), 0.5, [1.0])
    >>> exact = 0.5 * (1 - math.exp(-1)) * (1 - 1 / 4) / (4 * math.pi)   # Gamma (1 - e^-t)(1/R1^2 - 1/R2^2)/(4 pi H mu)
    >>> abs(float(r.angle[0]) / exact - 1) < 1e-14
    True
    """

    times: np.ndarray
    torque: np.ndarray
    angle: np.ndarray
    rotation_rate: np.ndarray
    flowing_radius: np.ndarray
    apparent_stress: np.ndarray
    apparent_strain: np.ndarray
    apparent_rate: np.ndarray
    convention: str = "inner"
    ctx: object = field(repr=False, default=None)

    def records(self):
        return [{"time": t, "torque": g, "angle": a, "rotation_rate": w, "flowing_radius": r,
                 "apparent_stress": s, "apparent_strain": e, "apparent_rate": v}
                for t, g, a, w, r, s, e, v in zip(self.times, self.torque, self.angle, self.rotation_rate,
                                                  self.flowing_radius, self.apparent_stress,
                                                  self.apparent_strain, self.apparent_rate)]


class _History:
    """A torque history on the cell: the per-radius stress histories, their events and fronts."""

    def __init__(self, material, cell, steps, ctx, U0):
        self.material, self.cell, self.ctx, self.U0 = material, cell, ctx, U0
        self.plan = _normalise_steps(steps)
        self.torques = [(ctx.convert(t0), None if t1 is None else ctx.convert(t1), ctx.convert(G))
                        for t0, t1, G in self.plan]
        self.q2, self.q1, self.width = cell.q_bounds(ctx)
        mu = ctx.convert(material.mu)
        yf = material.yield_function
        thresholds = [mu * yf.U_Y_in(ctx)] + ([mu * yf.U_y_in(ctx)] if yf.U_y_in(ctx) > 0 else [])
        self.fixed = sorted({s / abs(G) for _, _, G in self.torques if G != 0 for s in thresholds})
        self._grid = None

    def steps_at(self, q):
        return [(t0, t1, G * q) if t1 is not None else (t0, G * q) for t0, t1, G in self.torques]

    def point(self, q, times):
        r = stress_history(self.material, self.steps_at(q), times, U0=self.U0, ctx=self.ctx)
        return r

    def events(self, q):
        """[(yield_time, onset_time) of each step] at q, inf where none (absolute times)."""
        r = self.point(q, [0])
        inf = self.ctx.inf
        return [(inf if s.yield_time is None else s.yield_time, inf if s.onset_time is None else s.onset_time)
                for s in r.steps]

    def grid(self):
        if self._grid is None:
            ctx = self.ctx
            n = 24
            ratio = self.q1 / self.q2
            qs = [self.q2 * ratio ** (ctx.convert(k) / n) for k in range(n + 1)]
            qs[0], qs[-1] = self.q2, self.q1
            qs = sorted(set(qs + [x for x in self.fixed if self.q2 < x < self.q1]))
            self._grid = (qs, [self.events(q) for q in qs])
        return self._grid

    def _root(self, j, kind, target, lo, hi, glo, ghi):
        """q in [lo, hi] where the event time (step j, kind 0 yield / 1 onset) equals target (Illinois)."""
        ctx = self.ctx
        tol = (ctx.convert(10) ** (-ctx.dps - 1) if ctx.is_mp else 4e-16) * hi
        g = lambda q: self._capped(self.events(q)[j][kind]) - target       # noqa: E731
        side = 0
        x = lo
        for _ in range(200):
            if hi - lo <= tol:
                break
            x = hi - ghi * (hi - lo) / (ghi - glo) if (glo != ghi and ctx.fabs(ghi) != ctx.inf and
                                                        ctx.fabs(glo) != ctx.inf) else (lo + hi) / 2
            if not lo < x < hi:
                x = (lo + hi) / 2
            gx = g(x)
            if gx == 0:
                return x
            if (gx > 0) == (glo > 0):
                lo, glo = x, gx
                if side == -1 and ghi != ctx.inf:
                    ghi = ghi / 2
                side = -1
            else:
                hi, ghi = x, gx
                if side == 1 and ctx.fabs(glo) != ctx.inf:
                    glo = glo / 2
                side = 1
            if ctx.fabs(ghi) == ctx.inf or ctx.fabs(glo) == ctx.inf:
                side = 0
        return (lo + hi) / 2

    def _capped(self, x):
        # an infinite event time is capped far beyond every time of the history (a finite secant)
        return x if x != self.ctx.inf else self._cap

    def fronts(self, t):
        """The kinks of q -> eps(q, t) at the time t and the front q of the current step."""
        ctx = self.ctx
        qs, evs = self.grid()
        last_end = max([t1 for _, t1, _ in self.torques if t1 is not None], default=0 * t)
        self._cap = 4 * (abs(t) + abs(last_end)) + 1
        kinks = []
        front = None
        cur = max(j for j, (t0, _, _) in enumerate(self.torques) if t0 <= t)
        for j, (t0, t1, _) in enumerate(self.torques):
            if t0 > t:
                break
            target = t if (t1 is None or t < t1) else t1
            for kind in (0, 1):
                g = [self._capped(e[j][kind]) - target for e in evs]
                for i in range(len(qs) - 1):
                    if g[i] == 0:
                        kinks.append(qs[i])
                    elif (g[i] > 0) != (g[i + 1] > 0) and g[i + 1] != 0:
                        kinks.append(self._root(j, kind, target, qs[i], qs[i + 1], g[i], g[i + 1]))
            if j == cur:
                kind = 0 if any(e[j][0] != ctx.inf for e in evs) else 1
                done = [e[j][kind] <= t for e in evs]
                if not any(done):
                    front = self.q1
                elif all(done):
                    front = self.q2
                else:
                    i = max(k for k in range(len(qs)) if not done[k])
                    g0, g1 = self._capped(evs[i][j][kind]) - t, self._capped(evs[i + 1][j][kind]) - t
                    front = self._root(j, kind, t, qs[i], qs[i + 1], g0, g1) if g1 != 0 else qs[i + 1]
        return kinks, front

    def integrate(self, t):
        """(theta, Omega, front q) at the time t."""
        ctx = self.ctx
        kinks, front = self.fronts(t)
        singular = [0 * self.q1] + list(self.fixed)
        pans = _panels(ctx, self.q2, self.q1, kinks + list(self.fixed), singular)
        qs, ws = _rule(ctx, pans)
        th = om = 0 * self.q1
        tt = ctx.array([t])
        for q, w in zip(qs, ws):
            r = self.point(q, tt)
            th = th + w * r.strain[0] / q
            om = om + w * r.strain_rate[0] / q
        return th / 2, om / 2, front


def _radius_of_q(cell, q, ctx):
    q2, q1, _ = cell.q_bounds(ctx)
    if q == q1 or q == q2:                  # the walls themselves, not their roundings
        return ctx.convert(cell.R1 if q == q1 else cell.R2)
    return ctx.sqrt(1 / (2 * ctx.pi * ctx.convert(cell.H) * q))


def couette_history(material, cell, steps, times, convention="inner", U0=0, ctx=None, dps=None) -> CouetteTransient:
    """The cell under a piecewise-constant torque history: angle theta(t), rotation rate Omega(t), yield front.

    ``steps`` as for :func:`vep_exact.stress_history.stress_history` with torques (N m) in place of stresses:
    (t_start, Gamma) or (t_start, t_end, Gamma), zero torque in gaps.  Each radius r follows the exact
    solution under Gamma(t)/(2 pi H r^2) from the elastic strain U0 (paper, "Creep under constant applied
    stress", eqs. ``eq:stresselasticviscous``, ``eq-evol-u-smooth``); theta and Omega are their integrals
    in r (module docstring), ``flowing_radius`` the front of the current step.

    Examples
    --------
    Creep then recovery below yield everywhere: each radius is a Kelvin-Voigt solid, theta recovers fully:

    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.couette import CouetteCell
    >>> m, cell = Material(1.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0)
    >>> r = couette_history(m, cell, [(0, 1.0, 1.0)], [1.0, 40.0])
    >>> float(r.angle[1]) < 1e-13 * float(r.angle[0]), [float(x) for x in r.flowing_radius]
    (True, [1.0, 1.0])
    """
    _check_material(material)
    _check_cell(cell)
    ctx = as_context(ctx, dps)
    _check_convention(convention)
    check_real("U0", U0)
    t = _check_times(times, ctx)
    hist = _History(material, cell, steps, ctx, U0)
    th, om, rc, G = ctx.zeros_like(t), ctx.zeros_like(t), ctx.zeros_like(t), ctx.zeros_like(t)
    for i, ti in enumerate(t):
        a, w, qf = hist.integrate(ti)
        th[i], om[i] = a, w
        rc[i] = _radius_of_q(cell, qf, ctx)
        G[i] = [g for t0, t1, g in hist.torques if t0 <= ti and (t1 is None or ti < t1)][-1]
    Ks, Kg = cell.stress_constant(convention, ctx), cell.strain_constant(convention, ctx)
    return CouetteTransient(t, G, th, om, rc, G * Ks, th * Kg, om * Kg, convention, ctx)


def couette_creep(material, cell, torque, times, convention="inner", U0=0, ctx=None, dps=None) -> CouetteTransient:
    """The cell under the torque step Gamma applied at t = 0 (every radius creeps under Gamma/(2 pi H r^2)).

    Abrupt yield function from rest: a radius yields at t_Y(sigma) = -(eta/mu) log(1 - mu U_Y/sigma), so
    the yield front is r_c(t) = sqrt(|Gamma| (1 - exp(-t/lambda))/(2 pi H mu U_Y)), clamped to [R1, R2].

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.couette import CouetteCell
    >>> m, cell = Material(1.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0)
    >>> r = couette_creep(m, cell, 6 * math.pi, [2.0])
    >>> rc = math.sqrt(3 * (1 - math.exp(-2.0)))                  # Gamma/(2 pi H mu U_Y) = 3
    >>> abs(float(r.flowing_radius[0]) - rc) < 1e-14
    True
    """
    check_real("torque", torque)
    return couette_history(material, cell, [(0, torque)], times, convention, U0, ctx, dps)


def couette_recovery(material, cell, torque, t_load, times, convention="inner", ctx=None, dps=None) -> CouetteTransient:
    """Torque Gamma on [0, t_load), then none: the angle recovers by the elastic part of every radius.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.couette import CouetteCell
    >>> m, cell = Material(1.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0)
    >>> r = couette_recovery(m, cell, 12.0, 3.0, [3.0, 60.0])
    >>> 0 < float(r.angle[1]) < float(r.angle[0]), float(r.rotation_rate[1]) < 1e-20   # plastic angle stays
    (True, True)
    """
    if check_real("t_load", t_load) <= 0:
        raise InvalidParameter(f"t_load={t_load!r} must be > 0")
    check_real("torque", torque)
    return couette_history(material, cell, [(0, t_load, torque)], times, convention, 0, ctx, dps)


def local_fields(material, cell, steps, radii, times, U0=0, ctx=None, dps=None):
    """U(r, t), strain(r, t) and strain rate(r, t) (arrays of shape (radii, times)) under a torque history.

    ``steps`` as in :func:`couette_history` (a number: one torque step at t = 0).

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.couette import CouetteCell
    >>> m, cell = Material(1.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0)
    >>> U, e, rate = local_fields(m, cell, 4 * math.pi, [1.0, 2.0], [10.0])   # sigma(R1) = 2, sigma(R2) = 0.5
    >>> round(float(U[0, 0]), 12), round(float(rate[0, 0]), 12), round(float(U[1, 0]), 6)
    (1.0, 1.0, 0.49998)
    """
    _check_material(material)
    _check_cell(cell)
    ctx = as_context(ctx, dps)
    if not isinstance(steps, (list, tuple)):
        check_real("torque", steps)
        steps = [(0, steps)]
    R1, R2, H = cell._nums(ctx)
    rs = ctx.array(np.atleast_1d(np.asarray(radii, dtype=object)))
    for x in rs:
        if not R1 <= x <= R2:
            raise InvalidParameter(f"radius {float(x)!r} must be in [R1, R2] = [{float(R1)!r}, {float(R2)!r}]")
    t = _check_times(times, ctx)
    hist = _History(material, cell, steps, ctx, U0)
    out = [np.empty((len(rs), len(t)), dtype=object if ctx.is_mp else float) for _ in range(3)]
    for i, x in enumerate(rs):
        r = hist.point(1 / (2 * ctx.pi * H * x * x), t)
        out[0][i], out[1][i], out[2][i] = r.U, r.strain, r.strain_rate
    return tuple(out)
