"""Oscillating shear eps = gamma sin(omega t): the exact periodic cycle and its amplitude U_m.

Paper, section "Oscillating shear" (subsection "Hysteresis cycle and
non-linear response").  U depends on the strain path only, so the periodic
state is a fixed point of the half-cycle map.  The up-leg starts at
(eps = -gamma, U = -U_m), unloads elastically to U = 0 (strain U_m), loads
elastically up to U_y and plastically up to U_m at eps = +gamma:

    U_m + loading_strain(0, U_m) = 2 gamma.                        (C)

gamma <= U_y: purely elastic, U_m = gamma.  An abrupt yield function
(Heaviside): U_m = U_Y for gamma >= U_Y (``yf.abrupt_cycle``).  Every other
yield function: (C) is solved in the variable s = log((U_Y - U_m)/(U_Y - U_y))
of its loading branch (``yf.moduli_parametrisation(ctx)``), which stays well
conditioned when U_m approaches U_Y (s -> -inf) and when it approaches U_y
(s -> 0), by ``ctx.findroot`` from the family's start guess (Linear: the
root itself, (U_Y - U_m)/a = W(exp((U_Y + U_y - 2 gamma)/a)) with the Wright
omega function).  The moduli of the cycle are :mod:`vep_exact.cycle_moduli`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import precision as _precision
from .context import as_context
from .errors import InvalidParameter, NoConvergence, check_positive

__all__ = ["periodic_cycle", "PeriodicCycle", "cycle_amplitude", "transient_cycles", "saturation"]


# ----------------------------------------------------------------------------- inputs
def _material(material):
    from .material import Material

    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    return material


def _gamma_array(gamma, ctx):
    # float64 and a numeric array: validated and converted in one vectorised pass (mp reads each value exactly)
    if not ctx.is_mp and not isinstance(gamma, (str, bool)):
        try:
            arr = np.asarray(gamma)
        except Exception:  # pragma: no cover
            arr = None
        if arr is not None and arr.dtype.kind in "fiu" and arr.size:
            f = arr.astype(float).ravel()
            if not np.all(np.isfinite(f)):
                bad = float(f[~np.isfinite(f)][0])  # a plain number in the message, not a numpy repr
                raise InvalidParameter(f"gamma={bad!r} must be finite")
            if np.any(f <= 0):
                bad = float(f[f <= 0][0])
                raise InvalidParameter(f"gamma={bad!r} must be > 0 (a strain amplitude)")
            return f, (() if arr.ndim == 0 else arr.shape)
    if isinstance(gamma, str):
        vals = [gamma]
        scalar = True
    else:
        scalar = np.ndim(gamma) == 0
        vals = np.atleast_1d(np.asarray(gamma, dtype=object)).ravel().tolist()
    if not vals:
        raise InvalidParameter("gamma must hold at least one amplitude")
    fl = []
    for v in vals:
        if isinstance(v, bool):
            raise InvalidParameter(f"gamma={v!r} must be a real number")
        try:
            f = float(v)
        except (TypeError, ValueError):
            raise InvalidParameter(f"gamma={v!r} must be a real number") from None
        if isinstance(v, (np.floating, np.integer)):
            v = v.item()  # a plain number in the messages, not a numpy repr
        if not math.isfinite(f):
            raise InvalidParameter(f"gamma={v!r} must be finite")
        if f <= 0:
            # the sign read exactly: "1e-400" is positive (an mp context reads it; float64 refuses its range)
            try:
                check_positive("gamma", v)
            except InvalidParameter:
                raise InvalidParameter(f"gamma={v!r} must be > 0 (a strain amplitude)") from None
            if not ctx.is_mp:
                try:
                    ctx.convert(v)
                except InvalidParameter as exc:
                    raise InvalidParameter(str(exc).replace(f"value={v!r}", f"gamma={v!r}")) from None
        fl.append(f)
    if ctx.is_mp:  # mp reads each amplitude as given (a str keeps its digits); float64 takes the floats
        arr = ctx.array([v if not isinstance(v, (np.floating,)) else float(v) for v in vals])
    else:
        arr = np.asarray(fl, dtype=float)
    shape = () if scalar else np.shape(gamma)
    return arr, shape


def _omega(omega, ctx):
    check_positive("omega", omega)  # the sign read exactly ("1e-400" > 0: an mp context reads it)
    return ctx.convert(omega)



#: float64 range of gamma/U_Y of the cycle and its moduli: beyond it the cycle's strains and integrals
#: leave the float64 exponent range (an mp context has none: use dps)
RATIO_RANGE = (1e-300, 1e300)


def _unit_scale(yf, gamma, ctx):
    """(the yield function with U_Y in [1, 2), gamma / 2**k, k): the scale-free form of the cycle.

    The model depends on the strains through U/U_Y only (eq. ``def_h``), so the cycle of amplitude gamma
    is that of the scaled yield function at gamma/2**k, with U_m scaling back by 2**k; a power of two
    keeps every division exact, so the result does not depend on the absolute scale.  A yield function
    that cannot be scaled (a user formula) keeps its own.  float64: gamma/U_Y outside
    :data:`RATIO_RANGE` is refused (its strains leave the float64 range).
    """
    from fractions import Fraction

    try:
        f = Fraction(yf.U_Y)
        k = f.numerator.bit_length() - f.denominator.bit_length()
    except (TypeError, ValueError, AttributeError):
        k = 0
    yu = yf.thresholds_scaled(k) if k else None
    if yu is None:
        yu, k = yf, 0
    if not ctx.is_mp:
        g = np.asarray(gamma, dtype=float)
        with np.errstate(over="ignore", under="ignore"):
            gu = np.ldexp(g, -k) if k else g
        lo, hi = RATIO_RANGE
        # the range of gamma/U_Y from the extreme amplitudes (an array division per amplitude only when refusing)
        UYu = float(yu.U_Y_in(ctx))
        if g.size and lo <= float(gu.min()) / UYu and float(gu.max()) / UYu <= hi:
            return yu, gu, k
        with np.errstate(over="ignore", under="ignore"):
            ratio = gu / UYu
        bad = ~((ratio >= lo) & (ratio <= hi))
        if np.any(bad):
            i = int(np.nonzero(bad)[0][0])
            raise InvalidParameter(
                f"gamma={float(gamma[i])!r} with U_Y={yf.U_Y!r}: gamma/U_Y={float(ratio[i]):.3g} must lie in "
                f"[{lo:g}, {hi:g}] in float64 (the cycle's strains leave the float64 range beyond); use dps")
        return yu, gu, k
    if k:
        gamma = ctx.array([ctx.mp.ldexp(v, -k) for v in gamma])
    return yu, gamma, k


def _scale_back(x, k, ctx):
    """x * 2**k (a strain of the scaled cycle back at the absolute scale), exact."""
    if not k:
        return x
    if not ctx.is_mp:
        return np.ldexp(x, k)
    return ctx.array([ctx.mp.ldexp(v, k) for v in np.atleast_1d(x)]).reshape(np.shape(x))


def _solve_sm(sp, c, ctx):
    """Root s_m of the residual of eq. (C) in the variable s (c = 2(gamma - U_y) > 0), decreasing in s.

    The bracket [lo, 0] (residual(0) = -c < 0) is widened downwards from the start guess until the
    residual is positive at lo; then safeguarded Newton in it.
    """
    s = ctx.array(sp.guess(c, ctx))
    s = ctx.where(s < 0, s, -c / (4 * sp.a) + 0 * s)
    hi = 0 * s
    lo = ctx.where(s < 0, s, -1 + 0 * s)
    # lo -> 2 lo - 1 until the residual is positive there
    lo = ctx.expand_bracket(lambda x: sp.residual(x, c), 1, lo, increasing=False, what="the cycle amplitude U_m")
    x0 = ctx.where((s > lo) & (s < hi), s, (lo + hi) / 2)
    return ctx.findroot(lambda x: sp.residual(x, c), lo, hi, df=sp.residual_ds, x0=x0, increasing=False,
                        what="the cycle amplitude U_m")


# ----------------------------------------------------------------------------- the cycle amplitude
@dataclass(frozen=True)
class _CycleState:
    gamma: object   # amplitudes (array)
    Um: object      # U_m
    sm: object      # log((U_Y - U_m)/a) on the plastic amplitudes (0 elsewhere)
    Lpm: object     # plastic loading strain of the up-leg, 2 gamma - U_m - U_y (0 if elastic)
    elastic: np.ndarray  # bool: gamma <= U_y
    sp: object


def _cycle_state(yf, gamma, ctx):
    """The cycle amplitude of eq. (C) for amplitudes ``gamma`` (1-d array of ctx), with its parametrisation."""
    Uy = yf.U_y_in(ctx)
    elastic = np.asarray(gamma <= Uy, dtype=bool)
    if yf.abrupt:
        Um, Lpm = yf.abrupt_cycle(gamma, ctx)
        return _CycleState(gamma, Um, 0 * gamma, Lpm, elastic, None)
    sp = yf.moduli_parametrisation(ctx)
    c = ctx.where(elastic, 0 * gamma + sp.a, 2 * (gamma - Uy))
    sm = _solve_sm(sp, c, ctx)
    sm = ctx.where(elastic, 0 * gamma, sm)
    if not sp.exact:
        # log(64 eps) without float64 underflow of eps (below 1e-308 above 308 digits)
        floor = math.log(64) + (math.log(float(ctx.eps)) if float(ctx.eps) > 0 else float(ctx.mp.log(ctx.eps)))
        deep = (~elastic) & np.asarray(np.asarray(ctx.to_float(sm), dtype=float) <= floor, dtype=bool)
        if np.any(deep):
            bad = float(np.asarray(ctx.to_float(gamma), dtype=float)[deep][0])
            raise NoConvergence(
                f"gamma={bad!r}: U_m is within 64 ulp of U_Y, deeper in saturation than this precision resolves "
                f"for a {type(sp.yf).__name__} (no closed-form s parametrisation); use more digits (dps) "
                "or a smaller amplitude")
    Um = ctx.where(elastic, gamma, sp.U(sm, ctx))
    Lpm = ctx.where(elastic, 0 * gamma, sp.Lp(sm, ctx))
    return _CycleState(gamma, Um, sm, Lpm, elastic, sp)


def _saturation_rows(yf, gamma, st, ctx):
    """(U_Y - U_m, its log, 1 - h(U_m), its log) of cycle states ``st`` of the (unit-scaled) yield function.

    Plastic amplitudes from the root s_m of eq. (C) without cancellation: U_Y - U_m = a e^(s_m),
    1 - h(U_m) = -w/(dLp/ds)(s_m) (the parametrisation's identity dLp/ds = -w/(1 - h)), and their logs
    log a + s_m and log a + s_m - log(-dLp/ds), which stay finite where the values leave the float64
    range.  Elastic amplitudes: U_Y - gamma and 1 - h = 1; an abrupt family's plastic ones: 0 and 0."""
    UY = yf.U_Y_in(ctx)
    gap = UY - st.Um
    one = 1 + 0 * gamma
    zero = 0 * gamma
    if yf.abrupt:
        pl = ~st.elastic
        with np.errstate(divide="ignore"):
            lg = ctx.log(ctx.where(pl, one, gap))
        ninf = -ctx.inf + zero
        return (ctx.where(pl, zero, gap), ctx.where(pl, ninf, lg), ctx.where(pl, zero, one), ctx.where(pl, ninf, zero))
    sp = st.sp
    el = st.elastic
    s_at = ctx.where(el, -1 + zero, st.sm)
    with np.errstate(all="ignore"):
        d = -ctx.array(sp.dLp_ds(s_at, ctx))
        log_gap = ctx.log(zero + sp.a) + s_at
        w = ctx.exp(s_at) * sp.a
        omh = w / d
        log_omh = log_gap - ctx.log(d)
        lg_el = ctx.log(ctx.where(el, gap, one))
    return (ctx.where(el, gap, w), ctx.where(el, lg_el, log_gap), ctx.where(el, one, omh),
            ctx.where(el, zero, log_omh))


def saturation(material, gamma, ctx=None, *, dps=None):
    """Distance of the cycle from saturation, without cancellation: a dict of ``gap`` = U_Y - U_m,
    ``log_gap`` = log(U_Y - U_m), ``one_minus_h`` = 1 - h(U_m) and ``log_one_minus_h`` (numbers of ``ctx``,
    arrays for an array of amplitudes).  -(1 - h(U_m)) is the contraction factor of the half-cycle map
    (:func:`transient_cycles`).  The logs stay finite where the values underflow (deep saturation).

    >>> from vep_exact import Material, Linear
    >>> d = saturation(Material(1, 0, Linear(1.0, 0.5)), 10.0)
    >>> float(d["log_gap"]) < -36, float(d["one_minus_h"]) == float(d["gap"]) / 0.5
    (True, True)
    """
    yf = material.yield_function if hasattr(material, "yield_function") else material
    ctx = as_context(ctx, dps)
    g, shape = _gamma_array(gamma, ctx)
    yu, gu, k = _unit_scale(yf, g, ctx)
    gap, lgap, omh, lomh = _saturation_rows(yu, gu, _cycle_state(yu, gu, ctx), ctx)
    gap = _scale_back(gap, k, ctx)
    lgap = lgap + k * ctx.ln2
    out = {"gap": gap, "log_gap": lgap, "one_minus_h": omh, "log_one_minus_h": lomh}
    return {key: (v[0] if shape == () else v.reshape(shape)) for key, v in out.items()}


def cycle_amplitude(material, gamma, ctx=None, *, dps=None):
    """U_m, the elastic-strain amplitude of the periodic cycle under eps = gamma sin(omega t) (eq. (C)).

    >>> from vep_exact import Material, Linear
    >>> m = Material(1, 0, Linear(1.0, 0.5))
    >>> round(float(cycle_amplitude(m, 0.3)), 15)    # elastic: U_m = gamma
    0.3
    """
    yf = material.yield_function if hasattr(material, "yield_function") else material
    ctx = as_context(ctx, dps)
    g, shape = _gamma_array(gamma, ctx)
    yu, gu, k = _unit_scale(yf, g, ctx)
    out = _scale_back(_cycle_state(yu, gu, ctx).Um, k, ctx)
    return out[0] if shape == () else out.reshape(shape)



# ----------------------------------------------------------------------------- the periodic cycle
@dataclass(frozen=True)
class PeriodicCycle:
    """The exact periodic cycle under eps = gamma sin(omega t).

    Attributes
    ----------
    material, gamma, omega, ctx
    U_m : elastic-strain amplitude (eq. (C))
    path : Path of the up-leg then the down-leg, from t = -T/4 (eps = -gamma, U = -U_m)
    switch_times : times in [-T/4, 3T/4) of every joint (U = 0, U = +-U_y, reversals)

    Examples
    --------
    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> cyc = periodic_cycle(Material(1.0, 0.1, Heaviside(1.0)), 2.0)
    >>> float(cyc.U_m), round(float(cyc.period), 12) == round(2 * math.pi, 12)
    (1.0, True)
    """

    material: object
    gamma: object
    omega: object
    U_m: object
    path: object
    switch_times: tuple
    switch_strains: tuple
    ctx: object
    #: the mean elastic strain of the cycle (0 from rest and above the threshold; see :func:`periodic_cycle`)
    U_mean: object = 0
    #: how the cycle is reached from the prepared state: "exact", "geometric" (ratio :attr:`rate`) or "algebraic"
    approach: str = "geometric"
    #: the elastic strain the sample was prepared in (at t = 0, where eps = 0)
    U0: object = 0
    #: mp: (working context, gamma, omega, U_m, U_mean) with the guard digits of
    #: :func:`vep_exact.precision.working_context`; the samples are computed from them and rounded once
    work: object = field(default=None, repr=False, compare=False)

    def _at_work(self):
        """(context, gamma, omega, U_m, U_mean) the closed forms are evaluated with."""
        if self.work is None:
            return self.ctx, self.gamma, self.omega, self.U_m, self.U_mean
        return self.work

    @property
    def mean_stress(self):
        """Mean stress of the cycle, mu U_mean (Pa): 0 from rest, mu (U_Y - gamma) from U0 = U_Y (abrupt)."""
        return self.material.params(self.ctx)[0] * self.U_mean

    @property
    def rate(self):
        """The contraction factor -(1 - h(U_m)) of the half-cycle map where the approach is geometric, else None."""
        if self.approach != "geometric":
            return None
        return -self.saturation["one_minus_h"]

    @property
    def saturation(self):
        """U_Y - U_m, its log, 1 - h(U_m) and its log, without cancellation (:func:`saturation`)."""
        ctx, gamma = self._at_work()[:2]
        return {k: _precision.rounded(self.ctx, v) for k, v in saturation(self.material, gamma, ctx).items()}

    @property
    def saturation_gap(self):
        """U_Y - U_m (0 for an abrupt family above U_Y), from the root of eq. (C), not from the rounded U_m."""
        return self.saturation["gap"]

    @property
    def log_saturation_gap(self):
        """log(U_Y - U_m), finite where U_Y - U_m underflows."""
        return self.saturation["log_gap"]

    @property
    def period(self):
        ctx, _, om, _, _ = self._at_work()
        return _precision.rounded(self.ctx, 2 * ctx.pi / om)

    def U_up(self, eps):
        """U on the up-leg at strain(s) eps in [-gamma, gamma] (closed forms)."""
        return _precision.rounded(self.ctx, self._U_up(eps))

    def _U_up(self, eps):
        ctx, gamma, _, Um, _ = self._at_work()
        yf = self.material.yield_function
        eps = ctx.array(eps)
        Uy = yf.U_y_in(ctx)
        e1 = -gamma + Um + Uy   # end of the elastic part
        el = np.asarray(eps <= e1, dtype=bool) | bool(gamma <= Uy)
        Ue = eps + gamma - Um
        delta = ctx.where(el, 0 * eps, eps - e1)
        # the array on the left of every mp operation: mpf * ndarray first tries (and fails) to convert the
        # array through its repr, which costs more than the arithmetic
        Up = ctx.array(yf.loading(0 * eps + Uy, delta, ctx))
        return ctx.where(el, Ue, Up)

    def sample(self, t):
        """(t, strain, U, stress) at times t (s): U(t + T/2) = -U(t), period T = 2 pi/omega."""
        return tuple(_precision.rounded(self.ctx, v) for v in self._sample(t))

    def _sample(self, t):
        ctx, gamma, omega, _, U_mean = self._at_work()
        t = ctx.array(t)
        tf = np.asarray(ctx.to_float(t), dtype=float)
        if tf.size and not np.all(np.isfinite(tf)):
            bad = float(tf[~np.isfinite(tf)].ravel()[0])
            raise InvalidParameter(f"t={bad!r} must be finite (a time in s)")
        mu, eta = self.material.params(ctx)
        th = t * omega   # the array on the left (see U_up)
        eps = ctx.sin(th) * gamma
        rate = ctx.cos(th) * (gamma * omega)
        # phase reduced to [-pi/2, 3pi/2): up-leg on [-pi/2, pi/2]
        two_pi = 2 * ctx.pi
        ph = th + ctx.pi / 2
        k = np.floor(np.asarray(ctx.to_float(ph / two_pi), dtype=float))
        ph = ph - ctx.array(k) * two_pi if ctx.is_mp else ph - k * two_pi  # mp: k as mpf, not float
        up = np.asarray(ph <= ctx.pi, dtype=bool)
        Uu = self._U_up(ctx.where(up, eps, -eps))   # once: the down-leg is the up-leg reflected
        U = ctx.where(up, Uu, -Uu)
        if bool(U_mean != 0):   # an elastic cycle around a prepared mean strain
            U = U + U_mean
        stress = U * mu + rate * eta
        return t, eps, U, stress

    def records(self, points=64):
        ctx, _, om, _, _ = self._at_work()
        T = 2 * ctx.pi / om
        # mp: the sample times at the working precision; float64: one vectorised arange
        t = ctx.array([T * k / points for k in range(points)]) if ctx.is_mp else np.arange(points) * float(T) / points
        t, e, U, s = self.sample(t)
        return [{"t": a, "strain": b, "U": c, "stress": d} for a, b, c, d in zip(t, e, U, s)]


def _prepared_state(material, g, U0, ctx):
    """(U_mean, approach, U0) of the periodic cycle reached from the elastic strain U0 at t = 0 (eps = 0).

    Above the threshold (gamma > U_Y for an abrupt h, gamma > U_y otherwise) the cycle is unique: the one
    from rest, reached after the first reversal (abrupt) or geometrically with ratio 1 - h(U_m).  At or
    below it the cycle is elastic, U = U_mean + eps, and depends on the preparation: |U0| + gamma within
    the threshold keeps U_mean = U0 (exactly); beyond, plastic excursions pull the turning point back to
    the threshold: U_mean = sign(U0) (U_Y - gamma) after the first excursion (abrupt), or
    sign(U0) (U_y - gamma) only algebraically (h vanishes at U_y: the excess above U_y decays like 1/k
    with the cycle count k for a linear h)."""
    yf = material.yield_function
    UY, Uy = yf.U_Y_in(ctx), yf.U_y_in(ctx)
    if U0 is None:
        U0 = 0 * g
    else:
        if isinstance(U0, bool) or not math.isfinite(float(U0)):
            raise InvalidParameter(f"U0={U0!r} must be a finite real number (an elastic strain)")
        U0 = ctx.convert(U0)
        if bool(abs(U0) > UY) or (not yf.abrupt and bool(abs(U0) >= UY)):
            raise InvalidParameter(f"U0={float(U0)!r} must satisfy |U0| {'<=' if yf.abrupt else '<'} U_Y = "
                                   f"{float(UY)!r} (an elastic strain the material can hold)")
    thr = UY if yf.abrupt else Uy
    if bool(g > thr):
        return 0 * g, ("exact" if yf.abrupt else "geometric"), U0
    if bool(abs(U0) + g <= thr):
        return U0 + 0 * g, "exact", U0
    sign = 1 if bool(U0 > 0) else -1
    return sign * (thr - g), ("exact" if yf.abrupt else "algebraic"), U0


def _near_onset(out, work, yf, gamma):
    """The working context of the cycle: ``work`` plus, for a smooth h with U_y > 0, the conditioning digits
    of gamma against U_y once more.  h vanishes linearly at U_y, so gamma - U_m (the first joint, U = 0 at
    eps = U_m - gamma) is of second order in gamma - U_y: at gamma = U_y (1 + 1e-12) it is 1e-24 of U_y and
    cancels twice the digits of gamma - U_y."""
    if not out.is_mp or yf.abrupt or getattr(yf, "dps_limit", lambda: None)() is not None:
        return work
    from .context import MAX_WORK_DPS, mp

    try:
        extra = _precision.conditioning_digits([gamma], [getattr(yf, "U_y", None)])
    except (TypeError, ValueError, ArithmeticError):
        extra = 0
    return mp(min(work.dps + extra, MAX_WORK_DPS)) if extra else work


def periodic_cycle(material, gamma, omega=1, ctx=None, dps=None, *, U0=None, certify=False) -> PeriodicCycle:
    """The exact periodic cycle of eps = gamma sin(omega t) (fixed point of the half-cycle map, eq. (C)).

    ``U0``: the elastic strain the sample starts from at t = 0 (default: rest).  Below the threshold the
    cycle depends on it (an elastic cycle around ``U_mean``, mean stress ``mean_stress``); ``approach`` says
    whether it is reached exactly, geometrically (ratio ``rate``) or only algebraically (:func:`_prepared_state`).
    ``certify=True`` (with ``dps``, from rest): a :class:`vep_exact.certify_scenes.CertifiedCycle` instead, the
    Arb enclosures of U_m, G', G'' and the switch strains and times.

    >>> from vep_exact import Material, Heaviside
    >>> c = periodic_cycle(Material(1, 0, Heaviside(1.0)), 2.0)
    >>> float(c.U_m), [round(float(e), 12) for e in c.switch_strains]
    (1.0, [-1.0, 0.0, 2.0, 1.0, 0.0])
    """
    from .stitch import strain_history

    if certify:
        from .certify_scenes import certified_cycle, certify_dps

        return certified_cycle(material, gamma, omega, certify_dps(ctx, dps, U0=U0))
    material = _material(material)
    out = as_context(ctx, dps)
    # mp: computed with guard digits from the conditioning of gamma against U_y, U_Y (gamma read at them),
    # then rounded once (vep_exact.precision)
    ctx = _precision.working_context(out, material.yield_function, gamma)
    ctx = _near_onset(out, ctx, material.yield_function, gamma)
    g, shape = _gamma_array(gamma, ctx)
    if shape != ():
        raise InvalidParameter("periodic_cycle takes one amplitude gamma")
    om = _omega(omega, ctx)
    g = g[0]
    Um = cycle_amplitude(material, g, ctx)
    path = strain_history(material.yield_function, [-g, g, -g], U0=-Um, ctx=ctx)
    times, strains = [], []
    for seg in path.segments[1:]:
        e = seg.eps0
        # the joint lies on the leg of the previous segment's direction: asin maps [-g, g] to [-T/4, T/4]
        base = ctx.asin(ctx.where(e / g > 1, 1 + 0 * e, ctx.where(e / g < -1, -1 + 0 * e, e / g)))
        strains.append(e)
        times.append(base / om if seg.direction > 0 else (ctx.pi - base) / om)
    U_mean, approach, U0 = _prepared_state(material, g, U0, ctx)
    if not out.is_mp:
        return PeriodicCycle(material, g, om, Um, path, tuple(times), tuple(strains), ctx, U_mean, approach, U0)
    r = lambda x: _precision.rounded(out, x)   # noqa: E731
    return PeriodicCycle(material, r(g), r(om), r(Um), path, tuple(r(x) for x in times), tuple(r(x) for x in strains),
                         out, r(U_mean), approach, r(U0), work=(ctx, g, om, Um, U_mean))


def transient_cycles(material, gamma, n_half_cycles=20, ctx=None, *, dps=None, U0=0):
    """|U| at successive turning points of eps = gamma sin(omega t) started from U = U0 at eps = 0 (default rest).

    The first value is U at eps = +gamma after the first quarter period.  The
    half-cycle map u -> loading(0, 2 gamma - u) contracts at the fixed point
    with factor -(1 - h(U_m)): successive deviations u_k - U_m alternate in sign
    and shrink geometrically with ratio 1 - h(U_m) (0 for Heaviside above U_Y, so
    the cycle is reached after the first reversal; -1 below the threshold, where
    the cycle from rest is elastic at once; never exactly for U_y = 0 yield
    functions with h(U_m) < 1).  The factor is formed from U_Y - U_m without
    cancellation (:func:`saturation`): accurate deep in saturation, where 1 - h
    is far below the rounding of U_m.

    Returns (amplitudes, contraction factor -(1 - h(U_m))).

    Examples
    --------
    Abrupt yielding reaches its periodic state at the first turning point:

    >>> from vep_exact import Heaviside, Material
    >>> amps, factor = transient_cycles(Material(1.0, 0.0, Heaviside(1.0)), 2.0, 4)
    >>> [float(a) for a in amps], abs(float(factor))
    ([1.0, 1.0, 1.0, 1.0], 0.0)
    """
    from .stitch import strain_history, turning_states

    material = _material(material)
    ctx = as_context(ctx, dps)
    g, shape = _gamma_array(gamma, ctx)
    g = g[0]
    n = int(n_half_cycles)
    if n < 1:
        raise InvalidParameter(f"n_half_cycles={n_half_cycles!r} must be >= 1")
    pts = [0 * g] + [g if k % 2 == 0 else -g for k in range(n)]
    path = strain_history(material.yield_function, pts, U0=_prepared_state(material, g, U0, ctx)[2], ctx=ctx)
    amps = [abs(u) for u in turning_states(path)[1:]]
    # -(1 - h(U_m)) from the root s_m of eq. (C) (:func:`saturation`), not from the rounded U_m: near
    # saturation 1 - h(U_m) cancels to rounding noise or 0
    return amps, -saturation(material, g, ctx)["one_minus_h"]

