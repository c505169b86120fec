"""Creep under a constant applied stress (paper, section "Creep under constant applied stress").

Under an imposed stress sigma the stress balance (eq. ``eq:stresselasticviscous``)
gives the strain rate from the elastic strain alone,

    eta * d(eps)/dt = sigma - mu U,

and the kinetics (eq. ``eq-evol-u-smooth``) give, with lambda = eta/mu and
s = sigma/mu,

    loading   (U and s - U of the same sign):  lambda dU/dt = (s - U) (1 - h(U)),
    unloading (opposite signs):                lambda dU/dt =  s - U.

So a constant stress produces at most three segments
(:class:`~vep_exact.stress_segments.Segment`), each solved in closed form or
by an implicit closed form t(U):

1. elastic unloading towards s while U has the sign opposite to s - U, until U = 0;
2. elastic loading below the plasticity yield U_y:
   U = U_s + (s - U_s)(1 - exp(-t/lambda)), reaching U_y at
   t_y = lambda log1p((U_y - U_s)/(s - U_y)) when s > U_y;
3. plastic loading, t(U) = lambda int dU / ((s - U)(1 - h(U))), which the
   yield function solves
   (:meth:`~vep_exact.families.base.YieldFunction.creep_plastic_segment`):

   * the abrupt h (eq. ``eq:hHeaviside``): U stays at U_Y and the material flows
     at the constant rate (sigma - mu U_Y)/eta (paper, Fig. ``fig:Creep``);
   * the linear h (eq. ``h_interpolate``; the power law n = 1 is the linear h
     with U_y = 0): with w the distance to the asymptote A = min(s, U_Y), g = |s - U_Y| and
     kappa = t/(lambda (U_Y - U_y)), partial fractions give
     kappa = int dw/(w (w + g)), inverted in closed form
     w = w0 exp(-g kappa) / (1 + w0 kappa R(g kappa)),  R(x) = (1 - e^-x)/x;
   * the power law n = 2: the same kappa plus a bounded term, solved by
     safeguarded Newton in kappa;
   * a state above saturation (h > 1 there) relaxes back to U_Y where the
     family has the solution (the linear h:
     :meth:`~vep_exact.families.base.YieldFunction.creep_above_saturation`);
     other non-clipped yield functions prepared above U_Y raise InvalidParameter;
   * any other yield function (sin^2, the power law with general n, a user
     formula): t(w) and eps(w) by quadrature in z = log w, inverted by safeguarded
     Newton (:mod:`vep_exact.families.creep_quadrature`).

Every difference that cancels (sigma - mu U near the threshold) is computed
from the parameters with a single rounding
(:func:`~vep_exact.stress_segments.stress_difference`), so the results keep
full relative accuracy even at sigma/(mu U_Y) = 1 +- 1e-12.

The long-time strain rate is (sigma - mu U_Y)/eta above yield and 0 below; the
effective viscosity eta_eff = sigma / rate(t -> inf) = eta / (1 - mu U_Y/|sigma|)
above yield, inf where the flow stops (paper, eq. for eta_eff).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .context import as_context
from .errors import InvalidParameter, NoConvergence, check_real, check_size, shown
from .material import Material
from .stress_segments import (LoadingFrame, Segment, elastic_segment, evaluate_segments, flow_segment,
                              scalar as _sc, stationary_segment, stress_difference)

__all__ = ["creep", "CreepResult", "yield_time", "long_time_rate", "effective_viscosity"]


# ----------------------------------------------------------------------------- the constant-stress solver
@dataclass
class _CreepInfo:
    yield_time: object = None
    onset_time: object = None
    long_time_rate: object = 0.0


def _instant_segments(ctx, yf, mu, sigma, U0, t0):
    """eta = 0: U jumps at t0 to its final state; the strain jumps by the loading strain (a step).

    Below the yield stress the final state is elastic-plastic equilibrium, mu U = sigma, and the strain rate
    is 0 after the step; at or above it (sigma >= mu U_Y in the loading direction) the flow is unbounded,
    which is refused (InvalidParameter) rather than answered with inf.
    """
    D = stress_difference(ctx, sigma, mu, U0)
    mu_raw, mu = mu, ctx.convert(mu)   # the raw value for the one-rounding differences, a number for the rest
    info = _CreepInfo()
    if D == 0:
        return [stationary_segment(ctx, t0, U0)], info
    d = 1 if D > 0 else -1
    sp = d * ctx.convert(sigma) / mu
    u0 = d * U0
    Y = yf.U_Y_in(ctx)
    EY = stress_difference(ctx, sigma, mu_raw, _signed(d, yf, "U_Y", ctx)) * d
    jump = 0 * sp
    start = u0
    if u0 < 0:
        if sp <= 0:                          # elastic relaxation to s without crossing 0
            final, jump, start = sp, sp - u0, None
        else:
            jump, start = -u0, 0 * u0
    if start is not None:
        if start >= Y and yf.clipped:
            final, above = start, True
        elif start > Y:
            raise InvalidParameter(f"|U0|={abs(float(U0))!r} above U_Y={yf.U_Y!r} is not supported for "
                                   f"{yf.kind} creep with eta = 0")
        elif EY > 0:
            final, above = Y, True
        else:
            final, above = sp, False
        if not above:
            with np.errstate(divide="ignore"):     # an infinite strain is refused below, not warned of
                jump = jump + _sc(yf.loading_strain(start, final, ctx))
            # sigma = mu U_Y exactly and a smooth h: U_Y is reached only after an infinite strain
            above = not np.isfinite(float(jump))
        if above:
            # sigma - mu U_Y = eta d(eps)/dt > 0 with eta = 0: no finite strain or strain rate answers
            raise InvalidParameter(
                f"sigma={shown(sigma)} with eta = 0 is at or above the yield stress mu U_Y = "
                f"{float(mu) * float(Y):.6g} (from U = {float(U0):.6g} at t = {float(t0):.6g}): the flow is "
                "unbounded (infinite strain and strain rate); give eta > 0 or a stress below the yield stress")
        else:
            # flow starts at U_y, except for an abrupt h, which needs sigma > mu U_Y
            if final > yf.U_y_in(ctx) or (final == yf.U_y_in(ctx) and not yf.abrupt):
                info.onset_time = t0
    fU, fj = d * final, d * jump
    rate_after = info.long_time_rate

    def evaluate(t):
        tau = ctx.array(t) - t0
        at0 = tau == 0
        U = ctx.where(at0, U0 + 0 * tau, fU + 0 * tau)
        strain = ctx.where(at0, 0 * tau, fj + 0 * tau)
        # the jump at t0 is a step of U and of the strain (the values at t0 are those before it); the
        # strain rate reported is the one after the step (a Dirac delta at t0 is not a number)
        rate = rate_after + 0 * tau
        return U, rate, strain

    return [Segment("instant", t0, ctx.inf, U0, evaluate, rate_inf=rate_after)], info


def _signed(d, yf, name, ctx):
    """d times the threshold ``name`` (U_Y or U_y) as given, an exact Fraction where it has one, so that
    sigma - mu U_Y is formed from the decimal strings themselves (:func:`~vep_exact.stress_segments.stress_difference`);
    the number of ``ctx`` for a family that computes its thresholds (a user formula)."""
    from .families import YieldFunction
    from .precision import exact

    method = "U_Y_in" if name == "U_Y" else "U_y_in"
    if getattr(type(yf), method) is getattr(YieldFunction, method):
        q = exact(getattr(yf, name))
        if q is not None:
            return d * q
    return d * getattr(yf, method)(ctx)


def creep_segments(material: Material, sigma, U0, ctx, t0=0):
    """Segments of the response to the constant stress ``sigma`` applied from state U0 at time t0.

    Returns (segments, info) with info.yield_time, info.onset_time (absolute
    times or None) and info.long_time_rate.  ``sigma`` and ``U0`` may be raw
    parameters (str, float) or numbers of ``ctx``.
    """
    yf = material.yield_function
    mu_raw = material.mu
    mu, eta = material.params(ctx)
    t0 = ctx.convert(t0)
    U0_raw, U0 = U0, ctx.convert(U0)
    if eta == 0:
        return _instant_segments(ctx, yf, mu_raw, sigma, U0, t0)
    info = _CreepInfo()
    D = stress_difference(ctx, sigma, mu_raw, U0_raw)  # sigma - mu U0, from U0 as given
    if D == 0:
        return [stationary_segment(ctx, t0, U0)], info
    d = 1 if D > 0 else -1
    lam = eta / mu
    sp = d * ctx.convert(sigma) / mu                   # s in the loading frame
    u0 = d * U0
    P = d * D / mu                                     # s - u0 > 0
    segs = []
    t = t0
    if u0 < 0:                                         # elastic unloading towards s
        if sp > 0:
            # log(1 - u0/s); the ratio overflows for a subnormal s, the difference of logs does not
            dur = lam * (ctx.log1p(-u0 / sp) if -u0 <= sp else ctx.log(sp - u0) - ctx.log(sp))
            segs.append(elastic_segment(ctx, "unloading", t, u0, P, d, mu, eta, dur, 0 * u0, sp))
            t = t + dur
            u0 = 0 * u0
            P = sp
        else:
            segs.append(elastic_segment(ctx, "unloading", t, u0, P, d, mu, eta, ctx.inf, None, sp))
            return segs, info
    Uy, Y = yf.U_y_in(ctx), yf.U_Y_in(ctx)
    v0 = u0
    v0_raw = None                                      # the name of the threshold v0 sits at, if any
    if u0 < Uy:                                        # elastic loading below U_y
        Ey = d * stress_difference(ctx, sigma, mu_raw, _signed(d, yf, "U_y", ctx)) / mu      # s - U_y
        if Ey > 0:
            dur = lam * ctx.log1p((Uy - u0) / Ey)
            segs.append(elastic_segment(ctx, "elastic", t, u0, P, d, mu, eta, dur, Uy, sp))
            t = t + dur
            v0 = Uy
            v0_raw = "U_y"
        else:
            segs.append(elastic_segment(ctx, "elastic", t, u0, P, d, mu, eta, ctx.inf, None, sp))
            return segs, info
    info.onset_time = t
    EY = d * stress_difference(ctx, sigma, mu_raw, _signed(d, yf, "U_Y", ctx)) / mu           # s - U_Y
    if v0 >= Y and (yf.clipped or v0 == Y):
        info.yield_time = t
        at = _signed(d, yf, v0_raw, ctx) if v0_raw else d * v0
        ex = d * stress_difference(ctx, sigma, mu_raw, at)               # |sigma - mu v0|
        seg = flow_segment(ctx, t, v0, ex, d, eta)
        info.long_time_rate = seg.rate_inf
        segs.append(seg)
        return segs, info
    seg = yf.creep_above_saturation(v0 - Y, EY, d, mu, eta, t, ctx) if v0 > Y else None
    if seg is not None:
        info.long_time_rate = seg.rate_inf
        segs.append(seg)
        return segs, info
    if v0 > Y:
        raise InvalidParameter(
            f"|U0|={abs(float(U0))!r} above U_Y={yf.U_Y!r}: creep from above saturation is not implemented "
            f"for the {yf.kind} yield function")
    above = EY > 0
    if above:
        w0 = Y - v0
    else:
        # s - v0: from the initial state (P) or from U_y (computed with one rounding)
        at = _signed(d, yf, v0_raw, ctx) if v0_raw else d * v0
        w0 = P if v0 == u0 else d * stress_difference(ctx, sigma, mu_raw, at) / mu
    seg = yf.creep_plastic_segment(LoadingFrame(ctx, d, t, mu, eta, sp, Y, EY, v0, w0), ctx)
    info.long_time_rate = seg.rate_inf
    segs.append(seg)
    return segs, info




def _check_times(times, ctx, name="times"):
    check_size(name, times)          # at most MAX_POINTS times, refused before any conversion
    arr = np.atleast_1d(np.asarray(times, dtype=object))
    try:
        f = np.array([float(x) for x in arr.reshape(-1)], dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidParameter(f"{name} must hold real numbers ({exc})") from None
    if f.size == 0:
        raise InvalidParameter(f"{name} is empty")
    if not np.all(np.isfinite(f)):
        raise InvalidParameter(f"{name} must be finite")
    if np.any(f < 0):
        raise InvalidParameter(f"{name} must be >= 0 (got {f.min()!r})")
    if np.any(np.diff(f) < 0):
        raise InvalidParameter(f"{name} must be non-decreasing")
    out = ctx.array(list(arr.reshape(-1)))
    return out


def _check_stress(name, sigma):
    if isinstance(sigma, str):
        check_real(name, sigma)
        return sigma
    try:
        float(sigma)
    except (TypeError, ValueError):
        raise InvalidParameter(f"{name}={sigma!r} must be a real number") from None
    check_real(name, float(sigma))
    return sigma


def _check_material(material):
    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")


# ----------------------------------------------------------------------------- public API
@dataclass(frozen=True)
class CreepResult:
    """Response to a constant applied stress.

    Attributes
    ----------
    times, U, strain_rate, strain : arrays (numbers of ``ctx``)
        Time (s), elastic strain, total strain rate d(eps)/dt (1/s) and total
        strain eps(t) - eps(0).
    yield_time : number or None
        First time at which |U| reaches the saturation yield U_Y while loading;
        None when it is never reached (below yield, or a smooth yield function
        whose approach to U_Y is only asymptotic).
    onset_time : number or None
        First time at which plastic flow starts (|U| reaches U_y while loading).
    long_time_rate : number
        lim d(eps)/dt: (sigma - mu U_Y)/eta above yield, 0 where the flow stops.
    effective_viscosity : number
        sigma / long_time_rate (inf where the flow stops), paper's eta_eff.

    Examples
    --------
    Abrupt yielding (mu = eta = U_Y = 1) at sigma = 1.3: U = 1.3 (1 - exp(-t))
    reaches U_Y at t = -log(1 - 1/1.3), then the flow rate is 0.3:

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> r = creep(Material(1.0, 1.0, Heaviside(1.0)), 1.3, [0.5, 5.0])
    >>> isinstance(r, CreepResult), abs(float(r.yield_time) + math.log(1 - 1 / 1.3)) < 1e-14
    (True, True)
    >>> round(float(r.strain_rate[1]), 14), round(float(r.long_time_rate), 14)
    (0.3, 0.3)
    """

    times: np.ndarray
    U: np.ndarray
    strain_rate: np.ndarray
    strain: np.ndarray
    yield_time: object
    onset_time: object
    long_time_rate: object
    effective_viscosity: object
    ctx: object = field(repr=False, default=None)

    def records(self):
        return [{"time": t, "U": u, "strain_rate": r, "strain": e}
                for t, u, r, e in zip(self.times, self.U, self.strain_rate, self.strain)]


def _eta_eff(ctx, sigma, rate):
    if rate == 0:
        return ctx.inf
    return ctx.convert(sigma) / rate


def creep(material: Material, sigma_app, times, U0=0, ctx=None, dps=None, *, certify=False) -> CreepResult:
    """Creep under the constant stress ``sigma_app`` applied at t = 0 from the state U0.

    Implements the paper's section "Creep under constant applied stress":
    eq. ``eq:stresselasticviscous`` with sigma = sigma_app and eq.
    ``eq-evol-u-smooth`` (see the module docstring for the closed forms).

    Parameters
    ----------
    material : Material
    sigma_app : real (Pa); str for an exact mp value
    times : array of times >= 0 (s), non-decreasing
    U0 : elastic strain at t = 0 (default 0)
    ctx, dps : number context (default float64) or digits of an mp context
    certify : True (with dps, from rest): a :class:`vep_exact.certify_scenes.CertifiedCreepResult` instead,
        Arb enclosures of U(t), the yield and onset times and eta_eff

    Returns
    -------
    CreepResult

    Examples
    --------
    >>> from vep_exact import Material, Heaviside
    >>> r = creep(Material(1.0, 1.0, Heaviside(1.0)), 2.0, [0.0, 10.0])
    >>> round(float(r.yield_time), 12)            # -lambda log(1 - mu U_Y / sigma) = log 2
    0.693147180560
    >>> float(r.strain_rate[1]), float(r.effective_viscosity)   # (sigma - mu U_Y)/eta; eta/(1 - mu U_Y/sigma)
    (1.0, 2.0)
    """
    _check_material(material)
    if certify:
        from .certify_scenes import certified_creep, certify_dps

        return certified_creep(material, sigma_app, times, certify_dps(ctx, dps, U0=U0))
    ctx = as_context(ctx, dps)
    sigma = _check_stress("sigma_app", sigma_app)
    check_real("U0", U0)
    t = _check_times(times, ctx)
    segs, info = creep_segments(material, sigma, U0, ctx)
    if info.long_time_rate == 0:
        info.long_time_rate = ctx.convert(0)      # +0, whatever the direction
    U, rate, strain = evaluate_segments(segs, t, ctx)
    _no_silent_nan(ctx, U=U, strain_rate=rate, strain=strain)
    return CreepResult(t, U, rate, strain, info.yield_time, info.onset_time, info.long_time_rate,
                       _eta_eff(ctx, sigma, info.long_time_rate), ctx)


def _no_silent_nan(ctx, **arrays):
    """Raise NoConvergence instead of returning a NaN (a case the segment solvers did not resolve)."""
    for name, a in arrays.items():
        f = np.asarray(ctx.to_float(a), dtype=float)
        if np.isnan(f).any():
            raise NoConvergence(f"creep: {name} could not be resolved at this stress/state (NaN at "
                                f"{int(np.isnan(f).sum())} of {f.size} times); try an mp context (dps=...)")


def yield_time(material: Material, sigma_app, U0=0, ctx=None, dps=None):
    """Time at which |U| reaches U_Y under the constant stress sigma_app (None if never).

    Heaviside from U0 = 0: t_Y = -lambda log(1 - mu U_Y/sigma) = lambda log1p(mu U_Y/(sigma - mu U_Y)).

    >>> from vep_exact import Material, Heaviside
    >>> yield_time(Material(1.0, 1.0, Heaviside(1.0)), 0.5) is None
    True
    """
    _check_material(material)
    ctx = as_context(ctx, dps)
    _, info = creep_segments(material, _check_stress("sigma_app", sigma_app), check_real("U0", U0), ctx)
    return info.yield_time


def long_time_rate(material: Material, sigma_app, U0=0, ctx=None, dps=None):
    """lim_{t->inf} d(eps)/dt under constant stress: (sigma - mu U_Y)/eta above yield, 0 below.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> m = Material(2.0, 4.0, Heaviside(0.5))          # yield stress mu U_Y = 1
    >>> float(long_time_rate(m, 3.0)), float(long_time_rate(m, 0.8))   # (3 - 1)/4, stops below
    (0.5, 0.0)
    """
    _check_material(material)
    ctx = as_context(ctx, dps)
    _, info = creep_segments(material, _check_stress("sigma_app", sigma_app), check_real("U0", U0), ctx)
    return info.long_time_rate if info.long_time_rate != 0 else ctx.convert(0)


def effective_viscosity(material: Material, sigma_app, U0=0, ctx=None, dps=None):
    """eta_eff = sigma_app / rate(t -> inf): inf where the flow stops, eta/(1 - mu U_Y/|sigma|) above.

    >>> from vep_exact import Material, Heaviside
    >>> float(effective_viscosity(Material(1.0, 3.0, Heaviside(1.0)), 4.0))
    4.0
    """
    rate = long_time_rate(material, sigma_app, U0, ctx, dps)
    return _eta_eff(as_context(ctx, dps), sigma_app, rate)
