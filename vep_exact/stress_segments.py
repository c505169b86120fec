"""Piecewise solutions under an imposed stress: one :class:`Segment` type, its constructors and the loading frame.

Under an imposed stress sigma(t) the state of the model is the elastic strain
U alone: the stress balance (eq. ``eq:stresselasticviscous``) gives the strain
rate, eta d(eps)/dt = sigma - mu U, and the kinetics (eq.
``eq-evol-u-smooth``) give, with lambda = eta/mu and s = sigma/mu,

    loading   (U and s - U of the same sign):  lambda dU/dt = (s - U) (1 - h(U)),
    unloading (opposite signs):                lambda dU/dt =  s - U.

A stress-controlled scene (creep, a stress history, a stress oscillation) is a
chain of :class:`Segment` objects, each with its own closed form (or a
numerical solution where a yield function has none).  This module owns the
pieces every scene and every yield-function family shares:

* :class:`Segment`: one piece on [t0, t1) with its evaluator;
* :func:`stress_difference`: sigma - mu X with one rounding (the quantity that
  cancels at the yield threshold);
* the elastic, flow and stationary pieces of a constant stress;
* :class:`LoadingFrame`: a plastic loading segment of a constant stress in
  the frame where it loads towards positive U, with the closed form shared by
  the families whose t(U) reduces to int dw/(w (w + g)) (partial fractions);
* :class:`SineStress`: the stress s0 sin(omega t) and its elastic closed form.

It imports numpy and the errors only, so that the families can build their
own segments.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InvalidParameter

__all__ = ["Segment", "KINDS", "stress_difference", "elastic_segment", "flow_segment", "stationary_segment",
           "LoadingFrame", "SineStress", "ElasticPiece", "evaluate_segments", "is_inf", "scalar"]

#: the kinds of stress-controlled segment
KINDS = ("stationary", "unloading", "elastic", "flow", "plastic", "instant")


@dataclass(frozen=True, slots=True)
class Segment:
    """One piece of a stress-controlled path, on [t0, t1) (t1 may be inf).

    ``evaluate(t)`` returns (U, strain_rate, strain increment since t0) at the
    absolute times t (numbers or arrays of the context), in the laboratory
    frame.  ``U1`` and ``strain1`` are U and the strain increment at t1 where
    they are known (None otherwise); ``rate_inf`` is the strain rate as
    t -> inf (meaningful on the last segment of a constant stress).
    ``kind`` is one of :data:`KINDS`.

    Examples
    --------
    >>> from vep_exact.context import FLOAT64
    >>> seg = stationary_segment(FLOAT64, 0.0, 0.3)
    >>> isinstance(seg, Segment), seg.kind, is_inf(seg.t1)
    (True, 'stationary', True)
    """

    kind: str
    t0: object
    t1: object
    U0: object
    evaluate: object
    U1: object = None
    strain1: object = None
    rate_inf: object = 0.0

    def __post_init__(self):
        if self.kind not in KINDS:
            raise InvalidParameter(f"kind={self.kind!r} must be one of {', '.join(KINDS)}")


# ----------------------------------------------------------------------------- small helpers
def is_inf(x):
    """Whether x (a float, an mpf or a 0-d array) is infinite.

    Examples
    --------
    >>> import numpy as np
    >>> is_inf(float("inf")), is_inf(np.array(1.0))
    (True, False)
    """
    try:
        return math.isinf(float(x))
    except (TypeError, ValueError, OverflowError):
        return False


def scalar(x):
    """A 0-d array as a scalar.

    Examples
    --------
    >>> import numpy as np
    >>> x = scalar(np.array(2.5))
    >>> np.ndim(x), float(x)
    (0, 2.5)
    """
    return x[()] if isinstance(x, np.ndarray) and x.ndim == 0 else x


def _two_prod_err(a: float, b: float, p: float) -> float:
    """Error of the float64 product p = fl(a*b) (Dekker), so that a*b = p + e exactly."""
    c = 134217729.0  # 2**27 + 1
    ta = c * a
    ah = ta - (ta - a)
    al = a - ah
    tb = c * b
    bh = tb - (tb - b)
    bl = b - bh
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


def stress_difference(ctx, sigma, mu, X):
    """sigma - mu * X with a single rounding at the context's precision.

    float64: error-free product (Dekker); mp: the parameters are read as exact
    rationals (a decimal string exactly) and combined exactly
    (:func:`vep_exact.precision.exact_difference`).  This is the quantity that cancels at the yield
    threshold (sigma close to mu U_Y).

    Examples
    --------
    >>> from vep_exact.context import FLOAT64
    >>> float(stress_difference(FLOAT64, 1.0, 2.0, 0.25))
    0.5
    """
    if ctx.is_mp:  # mp: the exact rationals of the operands (decimal strings too), rounded once
        from .precision import exact_difference

        return exact_difference(ctx, sigma, mu, X)
    s, a, b = float(sigma), float(mu), float(X)
    p = a * b
    if not math.isfinite(p):
        return s - p
    return (s - p) - _two_prod_err(a, b, p)


# ----------------------------------------------------------------------------- pieces of a constant stress
def elastic_segment(ctx, kind, t0, u_s, P, d, mu, eta, dur, u_end, sp):
    """Elastic piece in the frame of direction d: u = u_s + P (1 - exp(-tau/lambda)) = s - P exp(-tau/lambda).

    The first form is used near the start (tau/lambda < log 2), the second
    further on, so that U keeps its relative accuracy both near U_s and near
    the asymptote s (e.g. recovery towards s = 0).

    Examples
    --------
    Creep below yield from U = 0 towards s = sigma/mu = 0.5 (mu = eta = 1):
    U = 0.5 (1 - exp(-t)).

    >>> import math
    >>> import numpy as np
    >>> from vep_exact.context import FLOAT64
    >>> seg = elastic_segment(FLOAT64, "elastic", 0.0, 0.0, 0.5, 1, 1.0, 1.0, FLOAT64.inf, None, 0.5)
    >>> U, rate, strain = seg.evaluate(np.array([1.0]))
    >>> bool(abs(U[0] - 0.5 * (1 - math.exp(-1.0))) < 1e-16), bool(abs(rate[0] - 0.5 * math.exp(-1.0)) < 1e-16)
    (True, True)
    """
    ln2 = ctx.log(2)

    def evaluate(t):
        x = (ctx.array(t) - t0) * mu / eta
        em = -ctx.expm1(-x)              # 1 - e^-x, accurate for small x
        ex = ctx.exp(-x)
        u = ctx.where(x < ln2, u_s + P * em, sp - P * ex)
        rate = P * ex * mu / eta
        return d * u, d * rate, d * P * em

    t1 = t0 + dur if not is_inf(dur) else ctx.inf
    strain1 = None if is_inf(dur) else d * (u_end - u_s)
    return Segment(kind, t0, t1, d * u_s, evaluate, None if u_end is None else d * u_end, strain1,
                   rate_inf=0 * P)


def flow_segment(ctx, t0, u_v, excess, d, eta):
    """U stays at u_v (h = 1 there): constant strain rate excess/eta (excess = |sigma - mu U|).

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.context import FLOAT64
    >>> seg = flow_segment(FLOAT64, 0.0, 1.0, 0.5, 1, 2.0)      # U held at 1, rate 0.5/2
    >>> U, rate, strain = evaluate_segments([seg], np.array([4.0]), FLOAT64)
    >>> float(U[0]), float(rate[0]), float(strain[0])
    (1.0, 0.25, 1.0)
    """
    rate = d * excess / eta

    def evaluate(t):
        tau = ctx.array(t) - t0
        return d * u_v + 0 * tau, rate + 0 * tau, rate * tau

    return Segment("flow", t0, ctx.inf, d * u_v, evaluate, rate_inf=rate)


def stationary_segment(ctx, t0, U0):
    """sigma = mu U0: nothing moves.

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.context import FLOAT64
    >>> U, rate, strain = evaluate_segments([stationary_segment(FLOAT64, 0.0, 0.3)], np.array([0.0, 5.0]), FLOAT64)
    >>> U.tolist(), rate.tolist()
    ([0.3, 0.3], [0.0, 0.0])
    """
    def evaluate(t):
        tau = ctx.array(t) - t0
        return U0 + 0 * tau, 0 * tau, 0 * tau

    return Segment("stationary", t0, ctx.inf, U0, evaluate, rate_inf=0 * U0)


def evaluate_segments(segments, times, ctx, strain0=0):
    """U, strain rate and strain at ``times`` along a chain of segments (each on [t0, t1)).

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.context import FLOAT64
    >>> segs = [flow_segment(FLOAT64, 0.0, 1.0, 0.5, 1, 1.0)]
    >>> U, rate, strain = evaluate_segments(segs, np.array([0.0, 2.0]), FLOAT64, strain0=0.1)
    >>> rate.tolist(), strain.tolist()
    ([0.5, 0.5], [0.1, 1.1])
    """
    times = ctx.array(times)
    U = ctx.zeros_like(times)
    rate = ctx.zeros_like(times)
    strain = ctx.zeros_like(times)
    offset = ctx.convert(strain0) if not isinstance(strain0, np.ndarray) else strain0
    for k, seg in enumerate(segments):
        last = k == len(segments) - 1
        mask = np.asarray(times >= seg.t0, dtype=bool)
        if not last:
            mask &= np.asarray(times < seg.t1, dtype=bool)
        if np.any(mask):
            u, r, e = seg.evaluate(times[mask])
            U[mask] = u
            rate[mask] = r
            strain[mask] = offset + e
        if not last and seg.strain1 is not None:
            offset = offset + seg.strain1
    return U, rate, strain


# ----------------------------------------------------------------------------- plastic loading under a constant stress
def _R(ctx, x):
    """(1 - exp(-x))/x for x >= 0 (1 at x = 0), elementwise."""
    x = ctx.array(x)
    xs = ctx.where(x == 0, 1 + 0 * x, x)
    return ctx.where(x == 0, 1 + 0 * x, -ctx.expm1(-xs) / xs)


class LoadingFrame:
    """A plastic loading segment of a constant stress, in the loading frame (all quantities >= 0).

    u = A - w with A the asymptote (U_Y above yield, s below), g = |s - U_Y|,
    c1 = s - A, c2 = U_Y - A (one of them is 0, the other g), w0 = A - v0;
    d = +-1 is the direction of loading in the laboratory frame, v0 the start
    (U_y <= v0 < U_Y), sp = s and Y = U_Y in this frame.

    The segment starts at t0 and is solved from
    t = lambda int_{v0}^{u} dU / ((s - U)(1 - h(U))) (paper, section "Creep
    under constant applied stress"): ``segment`` wraps the family's solution
    (w, Delta = w0 - w, strain increment) at the times t into a :class:`Segment`.

    Examples
    --------
    Above yield (s = 1.5 > U_Y = 1) the asymptote is U_Y and the excess g = s - U_Y:

    >>> from vep_exact.context import FLOAT64
    >>> fr = LoadingFrame(FLOAT64, 1, 0.0, 1.0, 1.0, 1.5, 1.0, 0.5, 0.0, 1.0)
    >>> fr.above, fr.A, fr.g, fr.tau([2.0]).tolist()
    (True, 1.0, 0.5, [2.0])
    """

    __slots__ = ("ctx", "d", "t0", "mu", "eta", "sp", "Y", "v0", "w0", "above", "g", "c1", "c2", "A")

    def __init__(self, ctx, d, t0, mu, eta, sp, Y, EY, v0, w0):
        self.ctx, self.d, self.t0, self.mu, self.eta = ctx, d, t0, mu, eta
        self.sp, self.Y, self.v0, self.w0 = sp, Y, v0, w0
        above = EY > 0
        self.above = above
        self.g = EY if above else -EY
        self.c1 = EY if above else 0 * EY
        self.c2 = 0 * EY if above else -EY
        self.A = Y if above else sp

    def tau(self, t):
        """The time since the start of the segment, t - t0, as an array."""
        return self.ctx.array(t) - self.t0

    def segment(self, solve):
        """The plastic :class:`Segment` whose state at the times t is ``solve(t) = (w, Delta, strain increment)``."""
        d, mu, eta = self.d, self.mu, self.eta

        def evaluate(t):
            w, delta, strain = solve(t)
            u = self.v0 + delta
            rate = (self.c1 + w) * mu / eta
            return d * u, d * rate, d * strain

        return Segment("plastic", self.t0, self.ctx.inf, d * self.v0, evaluate, rate_inf=d * self.c1 * mu / eta)

    # -- the closed form in kappa = int_w^w0 dw'/(w'(w' + g)) shared by the linear and the quadratic h
    def kappa_inverse(self, kappa):
        """w and Delta = w0 - w from kappa = int_w^w0 dw'/(w'(w'+g)) (closed form)."""
        ctx, g, w0 = self.ctx, self.g, self.w0
        x = g * kappa
        R = _R(ctx, x)
        den = 1 + w0 * kappa * R
        w = w0 * ctx.exp(-x) / den
        delta = w0 * (w0 * kappa * R - ctx.expm1(-x)) / den
        return w, delta

    def log_w0_over_w(self, kappa):
        """log(w0/w) = g kappa + log1p(w0 kappa R(g kappa)): finite even where w underflows."""
        ctx = self.ctx
        x = self.g * kappa
        return x + ctx.log1p(self.w0 * kappa * _R(ctx, x))

    def log1p_delta_over(self, c, w, delta, kappa):
        """log1p(Delta/(c + w)) = log((c + w0)/(c + w)); c is c1 or c2 (0 or g)."""
        if c == 0:
            return self.log_w0_over_w(kappa)
        return self.ctx.log1p(delta / (c + w))


# ----------------------------------------------------------------------------- the stress s0 sin(omega t)
class SineStress:
    """The imposed stress sigma_m + sigma0 sin(omega t) in units of mu, s(t) = s_m + s0 sin(w t), lambda = eta/mu.

    Elastic pieces solve the linear ODE lambda dU/dt = s(t) - U in closed form,
    U = U_p(t) + (U_a - U_p(t_a)) exp(-(t - t_a)/lambda) with
    U_p = s_m + s0 (sin(w t) - w lambda cos(w t)) / (1 + w^2 lambda^2) (s_m = 0 by default).
    ``T2`` is the half period pi/w.

    Examples
    --------
    The periodic solution of lambda U' + U = s0 sin(w t) is
    s0 (sin(w t) - lambda w cos(w t))/(1 + (lambda w)^2):

    >>> import math
    >>> from vep_exact.context import FLOAT64
    >>> ss = SineStress(FLOAT64, 1.0, 1.0, 1.0)
    >>> round(float(ss.particular(0.0)), 15), round(float(ss.s(math.pi / 2)), 15)
    (-0.5, 1.0)
    """

    __slots__ = ("ctx", "s0", "w", "lam", "T2", "_wl", "_den", "sm")

    def __init__(self, ctx, s0, w, lam, sm=None):
        self.ctx, self.s0, self.w, self.lam = ctx, s0, w, lam
        self.sm = 0 * s0 if sm is None else sm
        self.T2 = ctx.pi / w
        self._wl = w * lam
        self._den = 1 + self._wl * self._wl

    def s(self, t):
        return self.sm + self.s0 * self.ctx.sin(self.w * t)

    def particular(self, t):
        """U_p(t), the periodic solution of the elastic ODE (the mean stress s_m included)."""
        ctx = self.ctx
        return self.sm + self.s0 * (ctx.sin(self.w * t) - self._wl * ctx.cos(self.w * t)) / self._den

    def elastic_U(self, ta, Ua, t):
        """U(t) on an elastic piece that starts at (ta, Ua)."""
        return self.particular(t) + (Ua - self.particular(ta)) * self.ctx.exp(-(t - ta) / self.lam)

    def elastic(self, ta, Ua):
        """U(t) on an elastic piece that starts at (ta, Ua), as a function of t."""
        c = Ua - self.particular(ta)
        ctx, lam = self.ctx, self.lam
        return lambda t: self.particular(t) + c * ctx.exp(-(t - ta) / lam)

    def rate(self, t, U):
        """The strain rate (s(t) - U)/lambda (eq. ``eq:stresselasticviscous``)."""
        return (self.s(t) - U) / self.lam

    def elastic_segment(self, ta, tb, Ua):
        """The elastic :class:`Segment` on [ta, tb) from U(ta) = Ua (its evaluator has ``harmonic(n)``)."""
        return Segment("elastic", ta, tb, Ua, ElasticPiece(self, ta, tb, Ua))

    # -- closed-form integrals over [a, b] of the pieces of an elastic solution
    def _int_sin(self, m, a, b):
        """int_a^b sin(m w t) dt (0 for m = 0), without cancellation for b close to a."""
        if m == 0:
            return 0 * a
        ctx, k = self.ctx, m * self.w
        return 2 * ctx.sin(k * (a + b) / 2) * ctx.sin(k * (b - a) / 2) / k

    def _int_cos(self, m, a, b):
        """int_a^b cos(m w t) dt (b - a for m = 0)."""
        if m == 0:
            return b - a
        ctx, k = self.ctx, m * self.w
        return 2 * ctx.cos(k * (a + b) / 2) * ctx.sin(k * (b - a) / 2) / k

    def elastic_harmonic(self, ta, Ua, a, b, n):
        """(int_a^b e sin(n w t) dt, int_a^b e cos(n w t) dt), e = U(t) - Ua on the elastic piece from (ta, Ua).

        U = U_p(t) + c exp(-(t - ta)/lambda), c = Ua - U_p(ta): products of sines by the
        product formulas, the exponential term by its antiderivative (closed forms, both contexts).
        """
        ctx, w, lam = self.ctx, self.w, self.lam
        A = self.s0 / self._den              # U_p = A sin(w t) - A w lambda cos(w t)
        B = -A * self._wl
        c = Ua - self.particular(ta)
        Si, Ci = self._int_sin, self._int_cos
        ss = (Ci(n - 1, a, b) - Ci(n + 1, a, b)) / 2      # int sin(wt) sin(nwt)
        cs = (Si(n + 1, a, b) + Si(n - 1, a, b)) / 2      # int cos(wt) sin(nwt)
        sc = (Si(n + 1, a, b) - Si(n - 1, a, b)) / 2      # int sin(wt) cos(nwt)
        cc = (Ci(n - 1, a, b) + Ci(n + 1, a, b)) / 2      # int cos(wt) cos(nwt)
        k = n * w
        den = 1 / (lam * lam) + k * k

        def expo(t, which):
            e = ctx.exp(-(t - ta) / lam)
            if which == "sin":
                return e * (-ctx.sin(k * t) / lam - k * ctx.cos(k * t)) / den
            return e * (k * ctx.sin(k * t) - ctx.cos(k * t) / lam) / den

        Is = A * ss + B * cs + c * (expo(b, "sin") - expo(a, "sin")) + (self.sm - Ua) * Si(n, a, b)
        Ic = A * sc + B * cc + c * (expo(b, "cos") - expo(a, "cos")) + (self.sm - Ua) * Ci(n, a, b)
        return Is, Ic


class ElasticPiece:
    """The evaluator of an elastic piece of a :class:`SineStress` on [ta, tb) from U(ta) = Ua.

    Called at times t: (U, strain rate, strain increment U - Ua since ta).  ``harmonic(n)``:
    the closed-form integrals of the strain increment against sin(n w t), cos(n w t) over
    the piece (:meth:`SineStress.elastic_harmonic`); ``first_harmonic`` is ``harmonic(1)``.

    Examples
    --------
    From rest under s(t) = sin t, lambda = 1: U = (sin t - cos t)/2 + exp(-t)/2, and its first
    harmonic against a quadrature of that closed form:

    >>> import math
    >>> import mpmath
    >>> from vep_exact.context import FLOAT64
    >>> piece = ElasticPiece(SineStress(FLOAT64, 1.0, 1.0, 1.0), 0.0, math.pi, 0.0)
    >>> U, rate, strain = piece(1.0)
    >>> closed = (math.sin(1.0) - math.cos(1.0)) / 2 + math.exp(-1.0) / 2
    >>> bool(abs(U - closed) < 1e-15), bool(abs(rate - (math.sin(1.0) - closed)) < 1e-15), bool(strain == U)
    (True, True, True)
    >>> Is, Ic = piece.first_harmonic
    >>> u = lambda t: (mpmath.sin(t) - mpmath.cos(t)) / 2 + mpmath.exp(-t) / 2
    >>> bool(abs(Is - float(mpmath.quad(lambda t: u(t) * mpmath.sin(t), [0, mpmath.pi]))) < 1e-14)
    True
    >>> bool(abs(Ic - float(mpmath.quad(lambda t: u(t) * mpmath.cos(t), [0, mpmath.pi]))) < 1e-14)
    True
    """

    __slots__ = ("load", "ta", "tb", "Ua", "_c")

    def __init__(self, load, ta, tb, Ua):
        self.load, self.ta, self.tb, self.Ua = load, ta, tb, Ua
        self._c = Ua - load.particular(ta)

    def __call__(self, t):
        ld = self.load
        U = ld.particular(t) + self._c * ld.ctx.exp(-(t - self.ta) / ld.lam)
        return U, ld.rate(t, U), U - self.Ua

    def harmonic(self, n):
        return self.load.elastic_harmonic(self.ta, self.Ua, self.ta, self.tb, n)

    @property
    def first_harmonic(self):
        return self.harmonic(1)
