"""One amplitude in float64: the moduli G', G'' of the periodic cycle on Python floats.

The same equations as :mod:`vep_exact.cycle_moduli` (paper, section "Oscillating shear",
eq. (C) of the cycle amplitude and eq. ``G''integral``), for a scalar strain amplitude and a
built-in yield function, without the array machinery that a sweep needs:

* Heaviside (eq. ``eq:hHeaviside``): G'/mu = (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma)),
  G''_ep/mu = (4/pi)(U_Y/gamma)(1 - U_Y/gamma);
* Linear (eq. ``h_interpolate``), PowerLaw n = 1 and n = 2 (eq. ``eq:hpowerlaw``), Sin2 (float
  forms in :mod:`vep_exact.scalar_families`): the root s_m of eq. (C) by safeguarded Newton on
  floats (math module) from a guess of the family's asymptotics, the closed form of the loss
  integral G2(s_m), and the plastic part of G' by the fixed rule of :mod:`vep_exact.quadrature`
  (panels graded towards both ends, 24- and 16-node Gauss-Legendre on each, the t^2 substitution
  at the square-root end s_m): the nodes and width-weighted weights of one panel count kept in
  affine form (:func:`vep_exact.quadrature_scalar.affine_layout`), the integrand in a few in-place
  array operations on one flat array, both rules' sums in one dot product;
* PowerLaw, any other n (:mod:`vep_exact.scalar_power`): Lp from the refitted degree-11 pieces of
  the Chebyshev tables of :mod:`vep_exact.families.power_strain` (``float_pieces``, cached per n;
  one gather and one Horner for all nodes, Horner on floats in the root solve), the panels and rules
  of ``ctx.quad`` (graded towards the non-analytic end, split around the complex singularities,
  :func:`vep_exact.quadrature_scalar.general_quad`), the part towards s = 0 ending at a fixed point
  whose nodes and Lp values are kept per yield function.

The error estimate is built term by term as in :func:`vep_exact.cycle_moduli.moduli` (rule
difference, truncated tail, the root's tolerance, 32 ulp of the values), and the tests hold the
results to the array path and to mpmath at 30 digits within it (tests/test_speed_paths.py).
Anything else (mp contexts, strings, arrays, user formulas, the small-ratio band of a yield
function without a small-amplitude law, ratios outside the float64 range) returns None: the
caller then takes the array path.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from .cache import BoundedStore
from .context import FLOAT64
from .quadrature_scalar import _RULE_FACTOR, affine_layout, general_quad
from .scalar_families import LinearFloat as _Linear, Power2Float as _Power2, Sin2Float as _Sin2
from .scalar_power import PowerNFloat as _PowerN

__all__ = ["scalar_moduli", "fast_moduli"]

EPS = float(np.finfo(float).eps)
_PI = math.pi
_LN10 = math.log(10)
_SSTAR0 = 17.0 * _LN10  # target digits of the float64 quadrature (quadrature.target_digits)

def _xms(x):
    """x - sin x without cancellation (the Horner polynomial of circular_segment.x_minus_sin below 1)."""
    if x >= 1:
        return x - math.sin(x)
    y = x * x
    acc = 0.0
    for k in range(11, 0, -1):
        acc = acc * y + _XMS_COEF[k]
    return acc * x * y


_XMS_COEF = [0.0] + [((-1.0) ** (k + 1)) / math.factorial(2 * k + 1) for k in range(1, 12)]


def _unit_scale(value):
    """k with value / 2**k in [1, 2) (as cycle._unit_scale), from the exact Fraction of the parameter."""
    f = Fraction(value)
    return f.numerator.bit_length() - f.denominator.bit_length()


def _scaled(value, k):
    """float(value / 2**k), the scaled threshold as the array path rounds it."""
    if isinstance(value, float):
        out = math.ldexp(value, -k)
        if out != 0 and math.ldexp(out, k) == value:
            return out
    return float(Fraction(value) / Fraction(2) ** k)


# ----------------------------------------------------------------------------- eq. (C) and the G' integral
def _solve_sm(fam, c):
    """Root s_m < 0 of R(s) = -a expm1(s) + Lp(s) - c (decreasing in s, R(0) = -c): safeguarded Newton from
    the family's guess; the bracket [lo, hi] starts as (-inf, 0] and is doubled away from 0 while no point
    with R > 0 is known and a step fails."""
    a = fam.a
    both = fam.Lp_slope
    expm1, exp = math.expm1, math.exp
    x = fam.guess(c)
    if not x < 0:
        x = -c / (4 * a)
    lo, hi = -math.inf, 0.0
    L, dL = both(x)
    f = -a * expm1(x) + L - c
    prev = 0.0   # the previous Newton step (0 after a bisection)
    for _ in range(2300):
        if f == 0:
            return x
        if f > 0:
            lo = x
        else:
            hi = x
        d = -a * exp(x) + dL
        if -math.inf < d < 0:   # R decreases: a finite d < 0, else bisect
            step = f / d
            xn = x - step
            st = abs(step)
            if st <= 2 * EPS * abs(xn) or (st < 0.01 * prev and (st / prev) ** 2 * st <= EPS / 16 * abs(xn)):
                # converged, even where rounding puts the last step just outside the bracket; or, in the quadratic
                # regime (next step ~ step^2 / prev^2 * step), the next step is below eps/16 of s_m
                return xn
            prev = st
            if not lo < xn < hi:
                xn = (lo + hi) / 2 if lo > -math.inf else 2 * hi - 1
                prev = 0.0
        else:
            xn = (lo + hi) / 2 if lo > -math.inf else 2 * hi - 1
            prev = 0.0
        if abs(xn - x) <= 2 * EPS * abs(xn) or hi - lo <= 2 * EPS * abs(lo) < math.inf:
            return xn
        x = xn
        L, dL = both(x)
        f = -a * expm1(x) + L - c
    return x


def _gprime_quad(fam, g, sm, Lpm, Um, Sstar):
    """(q, error of q) of q = int sqrt(D E)/gamma w ds over [max(s_m, -S*), 0] (cycle_moduli._gprime_plastic)."""
    h, A, B, W = affine_layout(sm, Sstar)
    S = B * h
    S += A
    f, scale = fam.integrand(S, sm, Um, g)
    a0, a1, b0, b1 = np.dot(f, W).tolist()           # fine and coarse sums: a + h b
    q, q2 = (a0 + h * b0) * scale, (a1 + h * b1) * scale
    return q, max(abs(q - q2) * _RULE_FACTOR, 4 * EPS * abs(q))


_gprime_quad_general = general_quad


def _plastic(fam, g):
    """(G'/mu, G''_ep/mu, e1, e2, U_m) of a plastic amplitude g > U_y (cycle_moduli._normalised_moduli)."""
    Uy, a, UY = fam.Uy, fam.a, fam.UY
    sm = _solve_sm(fam, 2 * (g - Uy))
    Um = fam.U(sm)
    Lpm, dLm = fam.Lp_slope(sm)
    p = (Um + Uy) / (2 * g)
    qv = Lpm / (2 * g)
    x = 4 * math.atan2(math.sqrt(p), math.sqrt(qv))
    g1_el = _xms(x) / (2 * _PI)
    Sstar = _SSTAR0 + 4.0 + 0.5 * math.log(max(g / UY, 1.0))
    if -Sstar < sm < 0 and g1_el > 0:
        # the rest of the integral below -S is at most 4 a e^(-S)/(pi gamma) (cycle_moduli._gprime_plastic):
        # below eps/8 of G'_el <= G' from S_need on, so the end s_m deeper than that is left out (and counted)
        S_need = math.log(32 * a / (_PI * g * g1_el * EPS))
        if 0 < S_need < -sm:
            Sstar = S_need
    if fam.general:
        if sm < -Sstar and sm < -math.ceil(Sstar):
            Sstar = float(math.ceil(Sstar))   # a deeper truncation, an integer: its nodes are kept (right_part)
        q, e_rule = _gprime_quad_general(fam, g, sm, Lpm, Um, Sstar)
        e_rule += fam.plastic_error(q)
    else:
        q, e_rule = _gprime_quad(fam, g, sm, Lpm, Um, Sstar)
    g1 = min(g1_el + 2 * q / (_PI * g), 1.0)   # G' <= mu: the two parts' roundings may add up past it
    e1 = e_rule * 2 / (_PI * g) + (4 * a * math.exp(-Sstar) / (_PI * g) if sm < -Sstar else 0.0)
    g2 = 2 * (fam.G2(sm) / g) / (_PI * g)
    e2 = fam.loss_error(g2)
    # the root's tolerance ds = 4 eps |s_m| (cycle_moduli._normalised_moduli)
    slope = abs(dLm)
    wf = a * math.exp(sm)
    ds = 4 * EPS * abs(sm)
    hm = abs(fam.h(Um))
    e2 += 2 / _PI * (Um / g) * (min(hm, 1.0) * slope / g) * ds
    e1 += 2 * abs(g1) * (wf + slope) * ds / (2 * g)
    return g1, g2, e1, e2, Um, sm


def _law(fam, g):
    """The first-order law of the small-ratio band (cycle_moduli._small_amplitude_law_rows) at one amplitude."""
    n, c0 = fam.law
    cg = c0 * g ** n if g ** n > 0 else 0.0
    Bn = math.sqrt(_PI) * math.exp(math.lgamma((n + 3) / 2) - math.lgamma(n / 2 + 2)) / 2
    g1 = 1 - 2 * Bn * cg / (_PI * (n + 1))
    g2 = 2 * cg / (_PI * (n + 2))
    return g1, g2, 8 * EPS * abs(g1), 8 * EPS * g2, g - g * cg / (2 * (n + 1))


# ----------------------------------------------------------------------------- dispatch
def _family(yf, k):
    """The float form of a built-in yield function with thresholds divided by 2**k, or None."""
    from .families import Heaviside, Linear, PowerLaw, Sin2

    t = type(yf)
    if t is Heaviside:
        return "abrupt"
    if t is Linear:
        return _Linear(_scaled(yf.U_Y, k), _scaled(yf.U_y, k))
    if t is Sin2:
        from .families.sin2 import _tan_series_coeffs

        return _Sin2(_scaled(yf.U_Y, k), [c.numerator / c.denominator for c in _tan_series_coeffs(30)])
    if t is PowerLaw:
        n = float(yf.n)
        if n == 1.0:
            return _Linear(_scaled(yf.U_Y, k), 0.0)
        if n == 2.0:
            return _Power2(_scaled(yf.U_Y, k))
        return _PowerN(_scaled(yf.U_Y, k), yf)
    return None


_FAMILIES = BoundedStore("moduli_scalar.families", 64)


def _cached_family(yf):
    """(k, the float form of yf at U_Y/2**k), stored per yield function (:mod:`vep_exact.cache`)."""

    def build():
        k = _unit_scale(yf.U_Y)
        return k, _family(yf, k)

    return _FAMILIES.get(yf, build)


def _material_class():
    global _MATERIAL
    if _MATERIAL is None:
        from .material import Material

        _MATERIAL = Material
    return _MATERIAL


_MATERIAL = None


def _real(value):
    """value as a float when it is a plain real number (not bool, not str), else None."""
    t = type(value)
    if t is float or t is int:
        f = float(value)
    elif t is bool or not isinstance(value, (int, float, np.floating, np.integer)):
        return None
    else:
        f = float(value)
    return f if 0.0 < f < math.inf else None


_LN2 = math.log(2.0)


def scalar_moduli(material, gamma, omega=1, ctx=None, dps=None, method="auto"):
    """The fields of :class:`~vep_exact.cycle_moduli.ModuliResult` for one float64 amplitude, or None.

    None whenever the call is not a plain float64 scalar call of a built-in yield function: the
    caller (:func:`vep_exact.cycle_moduli.moduli`) then takes its array path, which also gives the
    error messages.
    """
    if (ctx is not None and ctx is not FLOAT64) or dps is not None or method not in ("auto", "direct"):
        return None
    if type(material) is not _material_class():
        return None
    g0, om = _real(gamma), _real(omega)
    if g0 is None or om is None:
        return None
    yf = material.yield_function
    try:
        k, fam = _cached_family(yf)
    except (TypeError, ValueError, AttributeError, ZeroDivisionError):
        return None
    if fam is None:
        return None
    try:
        g = math.ldexp(g0, -k)
    except OverflowError:  # gamma/U_Y beyond the float64 range: the array path refuses it
        return None
    try:
        mu, eta = float(material.mu), float(material.eta)
    except (TypeError, ValueError):
        return None
    if fam == "abrupt":
        UY = _scaled(yf.U_Y, k)
        r_ = g / UY
        if not 1e-300 <= r_ <= 1e300:
            return None
        if g <= UY:
            g1, g2, e1, e2, Um = 1.0, 0.0, 0.0, 0.0, g
            gap = UY - g
        else:
            r, q = UY / g, (g - UY) / g
            x = 4 * math.atan2(math.sqrt(r), math.sqrt(q))
            g1, g2, e1, e2, Um = _xms(x) / (2 * _PI), 4 * r * q / _PI, 0.0, 0.0, UY
            gap = 0.0
    else:
        r_ = g / fam.UY
        if not 1e-300 <= r_ <= 1e300:
            return None
        p = fam.p
        if 10.0 ** (-325 / p) < r_ < 10.0 ** (-290 / (p + 2)):
            if fam.law is None:
                return None
            g1, g2, e1, e2, Um = _law(fam, g)
            gap = fam.UY - Um        # U_m << U_Y in this band: no cancellation
        elif g <= fam.Uy:
            g1, g2, e1, e2, Um = 1.0, 0.0, 0.0, 0.0, g
            gap = fam.UY - g
        else:
            try:
                g1, g2, e1, e2, Um, sm = _plastic(fam, g)
            except (ArithmeticError, ValueError):  # a float operation outside its domain: the array path
                return None
            gap = None   # a e^(s_m), its log s_m + log a (cycle_moduli._gap: no cancellation)
            lgap = sm + math.log(fam.a)
            gap_k = math.ldexp(fam.a * math.exp(sm), k) if lgap + k * _LN2 > -745.2 else 0.0
    storage = mu * g1
    loss = mu * g2 + eta * om
    e1 = e1 * mu + 32 * EPS * abs(storage)
    e2 = e2 * mu + 32 * EPS * abs(loss)
    e1 = max(e1, 4 * math.ulp(storage))   # a subnormal value keeps fewer than 53 bits
    e2 = max(e2, 4 * math.ulp(loss))
    f64 = np.float64
    if gap is not None:   # U_Y - U_m and its log, scaled back by 2**k
        lgap = math.log(gap) + k * _LN2 if gap > 0 else -math.inf
        gap_k = math.ldexp(gap, k)
    else:
        lgap += k * _LN2
    return (f64(g0), om, f64(storage), f64(loss), np.array(max(e1, e2)), f64(math.ldexp(Um, k)), FLOAT64,
            np.array(e1), np.array(e2), "direct", None, None, f64(gap_k), f64(lgap))


#: float64 Heaviside sweeps from this many amplitudes on go through :mod:`vep_exact.heaviside_sweep`
SWEEP_MIN = 64


def fast_moduli(material, gamma, omega=1, ctx=None, dps=None, method="auto"):
    """The fields of a :class:`~vep_exact.cycle_moduli.ModuliResult` by a fast float64 route, or None.

    One amplitude of a built-in yield function: :func:`scalar_moduli`.  A float64 array of at least
    :data:`SWEEP_MIN` amplitudes of the abrupt yield function: :func:`vep_exact.heaviside_sweep.heaviside_sweep`.
    Anything else: None (the array path of :func:`vep_exact.cycle_moduli.moduli`).
    """
    if not isinstance(gamma, np.ndarray) or gamma.ndim == 0:
        return scalar_moduli(material, gamma, omega, ctx, dps, method)
    if ((ctx is not None and ctx is not FLOAT64) or dps is not None or method not in ("auto", "direct")
            or gamma.dtype != np.float64 or gamma.size < SWEEP_MIN or type(material) is not _material_class()):
        return None
    from .families import Heaviside

    yf = material.yield_function
    om = _real(omega)
    if type(yf) is not Heaviside or om is None:
        return None
    try:
        UY, mu, eta = float(yf.U_Y), float(material.mu), float(material.eta)
    except (TypeError, ValueError):
        return None
    lo, hi = float(gamma.min()), float(gamma.max())
    if not (lo > 0 and hi < math.inf and 1e-300 <= lo / UY and hi / UY <= 1e300):
        return None  # NaN, inf, <= 0 or outside the float64 range: the array path (and its messages)
    from .heaviside_sweep import heaviside_sweep

    shape = gamma.shape
    g = np.array(gamma, dtype=float).ravel()
    storage, loss, err, Um, e1, e2 = heaviside_sweep(UY, mu, eta, om, g)
    return (g.reshape(shape), om, storage.reshape(shape), loss.reshape(shape), err.reshape(shape),
            Um.reshape(shape), FLOAT64, e1.reshape(shape), e2.reshape(shape), "direct")
