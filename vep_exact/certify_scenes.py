"""Certified enclosures of the loading from rest, of creep and of the cycle amplitude U_m (Arb balls).

The companion of :mod:`vep_exact.certify` (the moduli) for the other closed forms of the model: every
number is an Arb ball (python-flint, optional) whose radius bounds every rounding, at a working precision
raised (by the bits the measured widths miss the target by) until the relative width is at most
10^-(d-1); the inputs enter as exact rationals (:func:`vep_exact.precision.exact`).  Certified here,
for the Heaviside, Linear, PowerLaw and Sin2 families and a CustomYield (creep: not the power law with n other
than 1 and 2, Sin2 nor a CustomYield, whose t(U) is a quadrature; the CustomYield by
:mod:`vep_exact.certify_custom`; anything else is refused in one line):

* :func:`certified_loading`, U(eps) along the monotone leg from rest (Table I, eq. ``finite_Um``):
  min(eps, U_Y) (abrupt h); U_Y - a exp(-(eps - U_y)/a), a = U_Y - U_y, above U_y (linear h, the power
  law n = 1 being U_y = 0); U_Y tanh(eps/U_Y) (n = 2); atan(k eps)/k, k = pi/(2 U_Y) (sin^2); for any
  other n the root of eps(U) = U 2F1(1, 1/n; 1 + 1/n; (U/U_Y)^n) = eps (``vep_exact.certify_power``);
* :func:`certified_creep`, creep from rest under a constant stress sigma (paper, section "Creep under
  constant applied stress", lambda dU/dt = (s - U)(1 - h(U)), s = sigma/mu): the elastic
  U = s (1 - e^{-t/lambda}); the onset time lambda log(s/(s - U_y)) and, for the abrupt h, the yield
  time -lambda log(1 - mu U_Y/sigma) = lambda log(sigma/(sigma - mu U_Y)), the difference
  sigma - mu U_Y (and sigma - mu U_y) formed exactly from the inputs; the plastic piece of the linear h
  w = w0 e^{-g kappa}/(1 + w0 kappa R(g kappa)) (w = A - U, A = min(s, U_Y), g = |s - U_Y|,
  kappa = (t - t_y)/(lambda a), R(x) = (1 - e^-x)/x); of the power law n = 2 the implicit
  t(U) = lambda U_Y^2 int_0^U dV/((s - V)(U_Y - V)(U_Y + V)) in closed form (partial fractions),
  inverted by interval Newton in z = log(A - U); eta_eff = eta sigma/(sigma - mu U_Y) above yield,
  inf where the flow stops (paper, eq. for eta_eff);
* :func:`certified_cycle_amplitude`, U_m of the periodic cycle (eq. (C)), the root proven by interval
  Newton (:mod:`vep_exact.certify`'s);
* :func:`certified_cycle`, the periodic cycle's U_m, G', G'' and its switch strains and times
  (:class:`CertifiedCycle`), behind ``periodic_cycle(..., certify=True)``; ``imposed_shear(...,
  certify=True)`` is :func:`certified_loading` and ``creep(..., certify=True)`` :func:`certified_creep`
  (:func:`certify_dps` refuses a request away from rest or without digits).

An enclosure is a (lower, upper) pair of decimal strings of d + 2 digits rounded outwards; a number known
exactly to be infinite (eta_eff below yield) is ("inf", "inf").
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .certify import (_ball, _bisect_then_newton, _endpoint, _family, _flint, _linear_root, _material, _next_prec, _rational,
                      _rel_width,
                      _smooth_root, _Smooth, enclosure_strings)
from . import certify_custom, certify_power
from .errors import InvalidParameter, NoConvergence

__all__ = ["certified_loading", "certified_creep", "certified_cycle_amplitude", "certified_cycle", "CertifiedValues",
           "CertifiedCreepResult", "CertifiedCycle"]

_INF = ("inf", "inf")


@dataclass(frozen=True)
class CertifiedValues:
    """``values`` (mp numbers, the midpoints) and ``enclosures`` ((lower, upper) decimal strings per value),
    each enclosure proven to contain the exact value; ``ctx`` the mp context of the values.

    Examples
    --------
    Loading from rest below U_Y is elastic, U = eps exactly:

    >>> from vep_exact import Heaviside, Material
    >>> certified_loading(Material(1, 0, Heaviside(1)), ["0.5"], dps=20).enclosures
    [('5.000000000000000000000e-1', '5.000000000000000000000e-1')]
    """

    values: np.ndarray
    enclosures: list
    ctx: object


@dataclass(frozen=True)
class CertifiedCreepResult:
    """Certified creep from rest: ``U`` / ``U_enclosure`` at ``times``; ``yield_time``, ``onset_time``
    (None where never reached) and ``effective_viscosity`` (inf where the flow stops), each with its
    ``*_enclosure`` (None for a time never reached).

    Examples
    --------
    Heaviside creep at sigma = 2 mu U_Y, lambda = 1: the yield time is -log(1 - mu U_Y/sigma) = log 2
    (mpmath at 40 digits lies in the enclosure), and eta_eff = sigma/rate = 2:

    >>> import mpmath
    >>> from vep_exact import Heaviside, Material
    >>> c = certified_creep(Material(1, 1, Heaviside(1)), 2, [1.0], dps=20)
    >>> lo, hi = c.yield_time_enclosure
    >>> with mpmath.workdps(40):
    ...     bool(mpmath.mpf(lo) <= mpmath.log(2) <= mpmath.mpf(hi))
    True
    >>> c.eta_eff_enclosure
    ('2.000000000000000000000e+0', '2.000000000000000000000e+0')
    """

    times: np.ndarray
    U: np.ndarray
    U_enclosure: list
    yield_time: object
    yield_time_enclosure: object
    onset_time: object
    onset_time_enclosure: object
    effective_viscosity: object
    eta_eff_enclosure: object
    ctx: object


# ----------------------------------------------------------------------------- the precision loop
def _certify(flint, dps, compute, what):
    """Balls of ``compute()`` (a list of arb or None) at a precision raised until every relative width
    is <= 10^-(d-1)/4 (raised by the bits the widths measured miss it by); returns [(ball, (lower, upper)) or None]."""
    target = 10.0 ** -(dps - 1) / 4
    prec = int(dps * 3.33) + 32
    for _ in range(8):
        with flint.ctx.workprec(prec):
            balls = compute()
            widths = [0.0 if b is None else _rel_width(b) for b in balls]
            if all(w <= target for w in widths):
                return [None if b is None else (b, enclosure_strings(flint, b, dps + 2)) for b in balls]
        last, prec = prec, _next_prec(prec, widths, target)
    raise NoConvergence(f"certify: no enclosure of relative width 1e-{dps - 1} of the {what} within {last} bits")


def _mid(out, flint, b):
    q = _endpoint(flint, b.mid())
    return out.mp.mpf(q.numerator) / q.denominator


def _setup(material, dps):
    from .context import as_context
    flint = _flint()
    if dps is None:
        raise InvalidParameter("certify=True needs dps (the enclosures are of dps digits)")
    material = _material(material)
    yf = material.yield_function
    kind = _family(yf)
    Y = _rational("U_Y", yf.U_Y)
    Uy = _rational("U_y", yf.U_y) if kind == "linear" else Fraction(0) if kind != "heaviside" else Y
    return flint, as_context(dps=dps), material, kind, Y, Uy


def _n(material):
    """The exponent of a power law as an exact rational (None for the other families)."""
    from .precision import exact

    return exact(getattr(material.yield_function, "n", None)) if hasattr(material.yield_function, "n") else None


def _values(name, values):
    scalar = isinstance(values, str) or np.ndim(values) == 0
    vals = [values] if scalar else list(np.asarray(values, dtype=object).ravel())
    if not vals:
        raise InvalidParameter(f"{name} is empty")
    return vals, [_rational(name, v) for v in vals]


# ----------------------------------------------------------------------------- loading from rest
def _loading_ball(flint, kind, Y, Uy, e, n=None, yf=None):
    """U(e) >= 0 along the leg from rest at the exact rational strain e >= 0 (``yf``: a CustomYield's)."""
    arb = flint.arb
    if kind == "custom":
        return certify_custom.loading(flint, yf, e) if e > 0 else arb(0)
    if kind == "heaviside" or e <= Uy and kind == "linear":
        return _ball(flint, min(e, Y) if kind == "heaviside" else e)
    if kind == "power":
        return certify_power.loading(flint, Y, n, e) if e > 0 else flint.arb(0)
    Yb = _ball(flint, Y)
    if kind == "linear":
        a = Y - Uy
        return Yb - _ball(flint, a) * (-_ball(flint, (e - Uy) / a)).exp()
    if kind == "power2":
        return Yb * (_ball(flint, e) / Yb).tanh()
    k = arb.pi() / (2 * Yb)
    return (k * _ball(flint, e)).atan() / k


def certified_loading(material, strain, dps=30) -> CertifiedValues:
    """Certified U(eps) along the monotone leg from rest (U0 = 0) to each strain (see the module
    docstring); U(-eps) = -U(eps).

    >>> from vep_exact import Material, PowerLaw
    >>> r = certified_loading(Material(1, 0, PowerLaw(1, 2)), "1", dps=20)   # tanh 1
    >>> r.enclosures[0]
    ('7.6159415595576488811e-1', '7.6159415595576488812e-1')
    """
    flint, out, material, kind, Y, Uy = _setup(material, dps)
    vals, qs = _values("strain", strain)
    rows = []
    for q in qs:
        sgn = -1 if q < 0 else 1
        rows.append(_certify(flint, dps, lambda: [sgn * _loading_ball(flint, kind, Y, Uy, abs(q), _n(material),
                                                                             material.yield_function)],
                             "loading")[0])
    return CertifiedValues(out.array([_mid(out, flint, b) for b, _ in rows]), [e for _, e in rows], out)


# ----------------------------------------------------------------------------- the cycle amplitude
def _amplitude_ball(flint, kind, Y, Uy, g, n=None, yf=None):
    if kind == "custom":
        return certify_custom.amplitude(flint, yf, g)
    if kind == "heaviside" or g <= Uy:
        return _ball(flint, min(g, Y))
    if kind == "power":
        return certify_power.amplitude(flint, Y, n, g)
    if kind == "linear":
        a = Y - Uy
        return _ball(flint, Y) - _ball(flint, a) * _linear_root(flint, Y + Uy - 2 * g, a).exp()
    sm = _smooth_root(flint, _Smooth(flint, kind, Y), g)
    return _ball(flint, Y) * (-sm.expm1())


def certified_cycle_amplitude(material, gamma, dps=30) -> CertifiedValues:
    """Certified U_m of the periodic cycle under eps = gamma sin(omega t) (eq. (C)) at each amplitude > 0.

    >>> from vep_exact import Material, Heaviside
    >>> certified_cycle_amplitude(Material(1, 0, Heaviside("0.5")), ["0.3", "2"], dps=16).enclosures
    [('2.99999999999999999e-1', '3.00000000000000001e-1'), ('5.00000000000000000e-1', '5.00000000000000000e-1')]
    """
    flint, out, material, kind, Y, Uy = _setup(material, dps)
    vals, qs = _values("gamma", gamma)
    if any(q <= 0 for q in qs):
        raise InvalidParameter(f"gamma={vals!r} must be > 0")
    rows = [_certify(flint, dps, lambda: [_amplitude_ball(flint, kind, Y, Uy, q, _n(material), material.yield_function)], "cycle amplitude")[0]
            for q in qs]
    return CertifiedValues(out.array([_mid(out, flint, b) for b, _ in rows]), [e for _, e in rows], out)


# ----------------------------------------------------------------------------- creep from rest
class _Creep:
    """The closed forms of creep from rest in the loading frame (s = |sigma|/mu > 0), at exact rationals."""

    def __init__(self, flint, kind, Y, Uy, mu, eta, sig):
        self.flint, self.kind, self.Y, self.Uy = flint, kind, Y, Uy
        self.s = sig / mu
        self.lam = eta / mu
        self.D_Y = sig - mu * Y                          # sigma - mu U_Y, exact
        self.D_y = sig - mu * Uy                         # sigma - mu U_y, exact
        self.mu, self.eta, self.sig = mu, eta, sig

    def onset(self):
        """t_y = lambda log(sigma/(sigma - mu U_y)) (None if never; 0 for U_y = 0)."""
        if self.kind == "heaviside":
            return self.yield_time()
        if self.Uy == 0:
            return self.flint.arb(0)
        if self.D_y <= 0:
            return None
        return _ball(self.flint, self.lam) * _ball(self.flint, self.sig / self.D_y).log()

    def yield_time(self):
        """Abrupt h only: lambda log(sigma/(sigma - mu U_Y)); the smooth families approach U_Y only
        asymptotically (None)."""
        if self.kind != "heaviside" or self.D_Y <= 0:
            return None
        return _ball(self.flint, self.lam) * _ball(self.flint, self.sig / self.D_Y).log()

    def eta_eff(self):
        if self.D_Y <= 0:
            return None                                  # the flow stops: inf
        return _ball(self.flint, self.eta * self.sig / self.D_Y)

    def elastic(self, t):
        return _ball(self.flint, self.s) * (-(-_ball(self.flint, t / self.lam)).expm1())

    def U(self, t):
        if t == 0:
            return self.flint.arb(0)                     # at rest, exactly
        if self.kind == "heaviside":
            tY = self.yield_time()
            return self._switch(t, tY, self.elastic, lambda t: _ball(self.flint, self.Y))
        ty = self.onset()
        if ty is None:
            return self.elastic(t)
        if self.Uy == 0:
            return self.plastic(t)
        return self._switch(t, ty, self.elastic, self.plastic)

    def _switch(self, t, ts, before, after):
        """before(t) for t < ts, after(t) beyond; the union of both where the ball ts holds t."""
        if ts is None:
            return before(t)
        tb = _ball(self.flint, t)
        if tb < ts:
            return before(t)
        if tb > ts:
            return after(t)
        if ts == 0 and t == 0:
            return before(t)
        return before(t).union(after(t))

    def plastic(self, t):
        flint, arb = self.flint, self.flint.arb
        ty = self.onset()
        tau = _ball(flint, t) - ty
        if not tau > 0:
            tau = arb(0).union(tau.upper()) if tau.upper() > 0 else arb(0)
        A = min(self.s, self.Y)
        Ab = _ball(flint, A)
        if self.kind == "linear":
            a = self.Y - self.Uy
            g = abs(self.s - self.Y)
            w0 = _ball(flint, A - self.Uy)
            kappa = tau / _ball(flint, self.lam * a)
            if g == 0:
                w = w0 / (1 + w0 * kappa)
            else:
                x = _ball(flint, g) * kappa
                if x > 0:
                    R = (-(-x).expm1()) / x
                else:                                    # tau straddles 0: R decreasing, R(0) = 1
                    xu = x.upper()
                    R = arb(1) if not xu > 0 else arb(1).union((-(-xu).expm1()) / xu)
                w = w0 * (-x).exp() / (1 + w0 * kappa * R)
            return Ab - w
        return Ab - self._power2_w(tau)

    # ---- the power law n = 2: t(w) in closed form, inverted by interval Newton in z = log w
    def _T(self, w):
        """t(U) at U = A - w (w > 0 a ball) and dt/dw, for the power law n = 2 (U_y = 0)."""
        flint = self.flint
        s, Y = self.s, self.Y
        sb, Yb = _ball(flint, s), _ball(flint, Y)
        c = _ball(flint, self.lam * Y * Y)
        A = min(s, Y)
        U = _ball(flint, A) - w
        if s == Y:    # 1/((Y - U)^2 (Y + U)): (1/(2Y)) 1/(Y-U)^2 + (1/(4Y^2)) [1/(Y-U) + 1/(Y+U)]
            T = (1 / w - 1 / Yb) / (2 * Yb) + ((Yb + U) / (Yb - U)).log() / (4 * Yb * Yb)
        else:
            Ac = 1 / _ball(flint, (Y - s) * (Y + s))
            Bc = 1 / _ball(flint, (s - Y) * 2 * Y)
            Cc = 1 / _ball(flint, (s + Y) * 2 * Y)
            if s > Y:      # w = Y - U
                l_s, l_Y, l_p = ((_ball(flint, s - Y) + w) / sb).log(), (w / Yb).log(), ((2 * Yb - w) / Yb).log()
            else:          # w = s - U
                l_s, l_Y, l_p = (w / sb).log(), ((_ball(flint, Y - s) + w) / Yb).log(), ((Yb + sb - w) / Yb).log()
            T = -Ac * l_s - Bc * l_Y + Cc * l_p
        dT = -c / ((sb - U) * (Yb - U) * (Yb + U))
        return c * T, dT

    def _power2_w(self, tau):
        flint, arb = self.flint, self.flint.arb
        A = min(self.s, self.Y)
        if tau == 0:
            return _ball(flint, A)
        F = lambda z: self._T(z.exp())[0] - tau                      # noqa: E731
        dF = lambda z: z.exp() * self._T(z.exp())[1]                 # noqa: E731
        lo, hi = arb(-1), _ball(flint, A).log()                      # F(hi) = -tau < 0, F decreasing in z
        while not F(lo) > 0:
            lo = 2 * lo - 1
        taum = arb(tau.mid())
        Fm = lambda z: self._T(z.exp())[0] - taum                    # noqa: E731
        return _bisect_then_newton(flint, Fm, F, dF, lo, hi, tries=40, what="the creep time").exp()


def certified_creep(material, sigma_app, times, dps=30) -> CertifiedCreepResult:
    """Certified creep from rest (U0 = 0) under the constant stress ``sigma_app`` (see the module docstring).

    >>> from vep_exact import Material, Heaviside
    >>> r = certified_creep(Material(1, 1, Heaviside(1)), "2", [0], dps=16)   # t_Y = log 2, eta_eff = 2
    >>> r.yield_time_enclosure, r.eta_eff_enclosure
    (('6.93147180559945309e-1', '6.93147180559945310e-1'), ('2.00000000000000000e+0', '2.00000000000000000e+0'))
    """
    flint, out, material, kind, Y, Uy = _setup(material, dps)
    if kind in ("sin2", "power", "custom"):
        what = {"sin2": "sin2", "custom": "custom"}.get(kind) or f"power-law (n={material.yield_function.n!r})"
        raise InvalidParameter(f"certify: {what} creep has no closed form (its t(U) is a quadrature); certified "
                               "creep: heaviside, linear, power n = 1 and 2; drop certify=True for its mp value")
    mu, eta = _rational("mu", material.mu), _rational("eta", material.eta)
    if eta == 0:
        raise InvalidParameter("certify: creep with eta = 0 is a jump, not a certified curve; give eta > 0")
    sig = _rational("sigma_app", sigma_app)
    if sig == 0:
        raise InvalidParameter("certify: sigma_app = 0 leaves the sample at rest; give sigma_app != 0")
    vals, ts = _values("times", times)
    if any(t < 0 for t in ts) or any(b < a for a, b in zip(ts, ts[1:])):
        raise InvalidParameter("times must be >= 0 and non-decreasing")
    d = 1 if sig > 0 else -1
    c = _Creep(flint, kind, Y, Uy, mu, eta, abs(sig))
    whole = _certify(flint, dps, lambda: [c.yield_time(), c.onset(), c.eta_eff()], "creep times")
    rows = [_certify(flint, dps, lambda: [d * c.U(t)], "creep U")[0] for t in ts]

    def num(x):
        return None if x is None else _mid(out, flint, x[0])

    yt, on, ee = whole
    return CertifiedCreepResult(
        out.array(vals), out.array([_mid(out, flint, b) for b, _ in rows]), [e for _, e in rows],
        num(yt), None if yt is None else yt[1], num(on), None if on is None else on[1],
        out.inf if ee is None else num(ee), _INF if ee is None else ee[1], out)


# ----------------------------------------------------------------------------- the certify=True keywords
def certify_dps(ctx, dps, **from_rest):
    """The digits of a ``certify=True`` request (``dps``, or an mp context's), refused in one line without
    them or away from rest (every keyword of ``from_rest``, U0 or rate, must be None or 0)."""
    from .context import as_context

    for name, value in from_rest.items():
        if value is not None and _rational(name, value) != 0:
            raise InvalidParameter(f"certify=True is certified from rest only (got {name}={value!r})")
    c = as_context(ctx, dps)
    if not c.is_mp:
        raise InvalidParameter("certify=True needs dps (or an mp context): the enclosures are of dps digits")
    return c.dps


# ----------------------------------------------------------------------------- the periodic cycle
@dataclass(frozen=True)
class CertifiedCycle:
    """Certified numbers of the periodic cycle under eps = gamma sin(omega t) from rest: ``U_m``,
    ``storage`` (G'), ``loss`` (G''), the midpoints of their ``*_enclosure`` (lower, upper) decimal strings
    (:func:`vep_exact.certify.certified_moduli`), and ``switch_strains`` / ``switch_times`` with
    ``switch_strain_enclosures`` / ``switch_time_enclosures``: the joints of the up-leg and the down-leg,
    in order, in [-T/4, 3T/4): U = 0 at -gamma + U_m, plastic onset U = U_y at -gamma + U_m + U_y (where
    0 < U_y < U_m), the reversal at gamma (t = T/4), and their mirrors gamma - U_m, gamma - U_m - U_y on the
    way down (t = (pi - asin(eps/gamma))/omega).  Below the threshold (gamma <= U_y) the cycle is elastic: the
    U = 0 joints and the reversal only.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> c = certified_cycle(Material(1, 0, Heaviside(1)), 2, dps=16)
    >>> c.switch_strain_enclosures[:3]                          # U = 0 at -1, U = U_Y at 0, reversal at 2
    [('-1.00000000000000000e+0', '-1.00000000000000000e+0'), ('0', '0'), ('2.00000000000000000e+0', '2.00000000000000000e+0')]
    """

    gamma: object
    omega: object
    U_m: object
    U_m_enclosure: tuple
    storage: object
    storage_enclosure: tuple
    loss: object
    loss_enclosure: tuple
    switch_strains: np.ndarray
    switch_strain_enclosures: list
    switch_times: np.ndarray
    switch_time_enclosures: list
    ctx: object


def certified_cycle(material, gamma, omega=1, dps=30) -> CertifiedCycle:
    """Certified U_m, G', G'' and the switch strains and times of the periodic cycle (eq. (C); see
    :class:`CertifiedCycle`).  The joints are exact given U_m: strains -gamma + U_m (+ U_y) and their
    mirrors, times asin(eps/gamma)/omega on the up-leg, (pi - asin(eps/gamma))/omega on the down-leg.

    Examples
    --------
    Abrupt yielding at gamma = 2 U_Y: U_m = U_Y, G' = mu/2 exactly enough to show (x - sin x)/(2 pi), x = pi:

    >>> from vep_exact import Material, Heaviside
    >>> c = certified_cycle(Material(1, 0, Heaviside("0.5")), "1", dps=16)
    >>> c.U_m_enclosure, c.storage_enclosure
    (('5.00000000000000000e-1', '5.00000000000000000e-1'), ('5.00000000000000000e-1', '5.00000000000000000e-1'))
    """
    from .certify import certified_moduli

    flint, out, material, kind, Y, Uy = _setup(material, dps)
    g = _rational("gamma", gamma)
    om = _rational("omega", omega)
    if g <= 0 or om <= 0:
        raise InvalidParameter(f"gamma={gamma!r} and omega={omega!r} must be > 0")
    mod = certified_moduli(material, gamma, omega, dps)
    n = _n(material)
    onset = g > Uy                                   # the plastic onset U = U_y is a joint of its own

    def joints():
        gb, omb = _ball(flint, g), _ball(flint, om)
        if kind == "heaviside" or g <= Uy:           # U_m = min(gamma, U_Y) rational: the joints exactly
            Um = min(g, Y)
            up = [_ball(flint, Um - g)] + ([_ball(flint, Um - g + Uy)] if onset else [])
        else:
            Um = _amplitude_ball(flint, kind, Y, Uy, g, n, material.yield_function)
            up = [Um - gb] + ([Um - gb + _ball(flint, Uy)] if onset and Uy > 0 else [])   # U = 0, U = U_y
        strains = up + [gb] + [-e for e in up]
        times = [(e / gb).asin() / omb for e in up] + [flint.arb.pi() / (2 * omb)]
        times += [(flint.arb.pi() - (-e / gb).asin()) / omb for e in up]
        return strains + times

    rows = _certify(flint, dps, joints, "cycle joints")
    half = len(rows) // 2
    s_rows, t_rows = rows[:half], rows[half:]
    return CertifiedCycle(out.convert(gamma), out.convert(omega), mod.U_m, tuple(mod.U_m_enclosure), mod.storage,
                          tuple(mod.storage_enclosure), mod.loss, tuple(mod.loss_enclosure),
                          out.array([_mid(out, flint, b) for b, _ in s_rows]), [e for _, e in s_rows],
                          out.array([_mid(out, flint, b) for b, _ in t_rows]), [e for _, e in t_rows], out)
