"""The precision contract of the mp contexts: inputs read exactly, guard digits from the conditioning.

At ``dps = d`` a result is meant to be right to a few units of its d-th digit.  Two things stand in the way
besides the algorithms' own rounding, and this module owns both:

* a decimal input (``"0.05"``) is not a binary number: read at d digits it is rounded, and a difference
  that cancels (sigma - mu U_Y at sigma = mu U_Y (1 + 1e-12), gamma - U_Y at gamma = U_Y (1 + 1e-12)) keeps
  only the digits the rounding left.  :func:`exact` reads str, int, float, Fraction, Decimal and mpf
  values as exact rationals and :func:`exact_difference` forms sigma - mu X from them with a single
  rounding;
* the algorithms (root of eq. (C), quadrature of the moduli) lose a few digits to accumulated rounding,
  and as many as log10 of the condition number to an amplitude near a threshold.  :func:`working_context`
  adds guard digits for both: :data:`GUARD_DIGITS` plus the conditioning digits of the amplitude with
  respect to the thresholds U_y, U_Y (:func:`conditioning_digits`); the result is then rounded once to d
  digits (:func:`rounded`).

:class:`PiMultiple` is a parameter pi * q with q rational (the paper's sin^2(U/a) saturates at
U_Y = pi a/2): each context reads it at its own precision, never through a float.
"""

from __future__ import annotations

import dataclasses
import math
from decimal import Decimal
from fractions import Fraction

import numpy as np

__all__ = ["exact", "exact_difference", "srfs_amplitudes", "conditioning_digits", "working_context", "rounded",
           "PiMultiple", "GUARD_DIGITS"]

#: guard digits of every mp moduli computation beyond the conditioning's (measured: 3 leave the worst row
#: of the extreme table of tests/test_digits.py at 2e-31 relative at 30 digits, 6 at 1e-35)
GUARD_DIGITS = 6


class PiMultiple:
    """The number pi * q, q rational, read by each context at its own precision.

    >>> from vep_exact.context import mp
    >>> U = PiMultiple("1/2")
    >>> float(U) == 3.141592653589793 / 2, str(mp(40).convert(U))
    (True, '1.570796326794896619231321691639751442099')
    """

    __slots__ = ("q",)

    def __init__(self, q):
        self.q = Fraction(q)

    def __float__(self):
        return math.pi * float(self.q)

    def _mpmath_(self, prec, rounding):
        import mpmath

        ctx = mpmath.MPContext()
        ctx.prec = prec + 10
        v = ctx.pi * self.q.numerator / self.q.denominator
        return ctx.make_mpf(mpmath.libmp.mpf_pos(v._mpf_, prec, rounding or "n"))

    def __repr__(self):
        return f"PiMultiple({str(self.q)!r})"

    def __eq__(self, other):
        return isinstance(other, PiMultiple) and other.q == self.q

    def __hash__(self):
        return hash(("pi", self.q))


def exact(value):
    """``value`` as an exact Fraction (str, int, float, Fraction, Decimal, numpy scalar, mpf), or None
    where it has none (a :class:`PiMultiple`, NaN, inf, anything else).

    Examples
    --------
    >>> from fractions import Fraction
    >>> exact("0.05") == Fraction(1, 20), exact(0.5) == Fraction(1, 2)
    (True, True)
    >>> exact(0.1) == Fraction(3602879701896397, 2 ** 55)     # the binary float, not 1/10
    True
    >>> exact(float("nan")) is None, exact(PiMultiple("1/2")) is None
    (True, True)
    """
    if isinstance(value, bool):
        return None
    if isinstance(value, Fraction):
        return value
    if isinstance(value, (int, np.integer)):
        return Fraction(int(value))
    if isinstance(value, (float, np.floating)):
        return Fraction(float(value)) if math.isfinite(value) else None
    if isinstance(value, (str, Decimal)):
        try:
            return Fraction(value.strip() if isinstance(value, str) else value)
        except (ValueError, ZeroDivisionError, OverflowError):
            return None
    mpf_ = getattr(value, "_mpf_", None)
    if mpf_ is not None:
        sign, man, exp, _ = mpf_
        if not man:
            return Fraction(0) if mpf_[:3] == (0, 0, 0) else None
        man = -man if sign else man
        return Fraction(man * 2 ** exp) if exp >= 0 else Fraction(man, 2 ** -exp)
    if isinstance(value, np.ndarray) and value.shape == ():
        return exact(value.item())
    return None


def exact_difference(ctx, a, b, X):
    """a - b * X rounded once to the precision of the mp context ``ctx`` (an mpf).

    Every operand with an exact rational (:func:`exact`) enters exactly, so the difference keeps every
    digit however much it cancels; an operand without one (a :class:`PiMultiple`) is read at three times
    the working precision plus 64 bits.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from vep_exact.context import mp
    >>> d = exact_difference(mp(30), "1.000000000001", 1, "1")
    >>> abs(exact(d) - Fraction(1, 10 ** 12)) < Fraction(1, 10 ** 41)    # every digit kept: 1e-12 to 30 digits
    True
    """
    fa, fb, fx = exact(a), exact(b), exact(X)
    m = ctx.mp
    if fa is not None and fb is not None and fx is not None:
        d = fa - fb * fx
        return m.mpf(d.numerator) / d.denominator
    with m.extraprec(2 * m.prec + 64):
        v = ctx.mpf(a) - ctx.mpf(b) * ctx.mpf(X)
    return +v


def _digits_of(value, threshold) -> int:
    """Decimal digits of |threshold| / |value - threshold| (0 below 1, or where either is 0 or not a
    number): the digits a rounding of the inputs loses in the difference value - threshold."""
    fv, ft = exact(value), exact(threshold)
    if fv is None or ft is None:
        try:
            v, t = float(value), float(threshold)
        except (TypeError, ValueError, OverflowError):
            return 0
        if not (math.isfinite(v) and math.isfinite(t)) or t == 0:
            return 0
        if v == t:
            return 17             # equal in float64 but not known exactly: as far as float64 can tell
        return max(0, math.ceil(math.log10(abs(t) / abs(v - t))))
    if ft == 0 or fv == ft:
        return 0
    r = abs(ft) / abs(fv - ft)
    if r <= 1:
        return 0
    return max(0, math.ceil(math.log10(r.numerator) - math.log10(r.denominator)))


def conditioning_digits(values, thresholds) -> int:
    """The most digits any of ``values`` loses against any non-zero threshold (see ``_digits_of``),
    plus those lost between the thresholds themselves (U_Y - U_y).

    Examples
    --------
    >>> import math
    >>> conditioning_digits(["1.000000000001"], [1, None])       # 1 / (gamma - 1) = 1e12
    12
    >>> conditioning_digits(["2"], [1, None]), math.ceil(math.log10(1 / (2 - 1)))
    (0, 0)
    """
    ts = [t for t in thresholds if t is not None]
    out = 0
    for i, t in enumerate(ts):
        for v in values:
            out = max(out, _digits_of(v, t))
        for u in ts[i + 1:]:
            out = max(out, _digits_of(u, t))
    return out


def _values(gamma):
    if isinstance(gamma, (str, bytes)) or np.ndim(gamma) == 0:
        return [gamma]
    return list(np.asarray(gamma, dtype=object).ravel())


def working_context(ctx, yield_function, gamma=()):
    """The context to compute in for results at ``ctx``: ``ctx`` itself in float64; in mp, ctx.dps plus
    :data:`GUARD_DIGITS` plus the conditioning digits of the amplitudes ``gamma`` with respect to the
    thresholds of ``yield_function`` (at most the library's working limit).

    Examples
    --------
    >>> from vep_exact import Heaviside
    >>> from vep_exact.context import FLOAT64, mp
    >>> working_context(FLOAT64, Heaviside(1.0), 2.0) is FLOAT64
    True
    >>> working_context(mp(30), Heaviside(1.0), "1.000000000001").dps == 30 + GUARD_DIGITS + 12
    True
    """
    if not ctx.is_mp:
        return ctx
    from .context import MAX_WORK_DPS, mp

    try:
        thresholds = (getattr(yield_function, "U_Y", None), getattr(yield_function, "U_y", None))
        cond = conditioning_digits(_values(gamma), thresholds)
    except (TypeError, ValueError, ArithmeticError):
        cond = 0
    work = min(ctx.dps + GUARD_DIGITS + cond, MAX_WORK_DPS)
    limit = getattr(yield_function, "dps_limit", lambda: None)()
    if limit is not None:
        # a family with a precision limit (the general power law's tables) refuses the user's digits above it,
        # and computes at most at it
        work = ctx.dps if ctx.dps > limit else min(work, limit)
    return mp(work)


def rounded(ctx, x):
    """``x`` (an mpf, or an array of them) rounded once to the precision of ``ctx``; anything else as is.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from vep_exact.context import FLOAT64, mp
    >>> x = mp(40).mpf(1) / 3
    >>> r = rounded(mp(15), x)
    >>> abs(exact(r) - Fraction(1, 3)) < Fraction(1, 10 ** 15), exact(r) != exact(x)
    (True, True)
    >>> rounded(FLOAT64, 0.25)
    0.25
    """
    if not ctx.is_mp:
        return x
    if isinstance(x, np.ndarray):
        if x.dtype != object:
            return x
        out = np.empty(x.shape, dtype=object)
        for idx, v in np.ndenumerate(x):
            out[idx] = ctx.mpf(v) if hasattr(v, "_mpf_") else v
        return out
    return ctx.mpf(x) if hasattr(x, "_mpf_") else x


def rounded_result(result, ctx, numbers, errors=None):
    """The dataclass ``result`` computed at a working context with its ``numbers`` fields rounded to ``ctx``
    (and ``ctx`` in its field ``ctx``); ``errors`` maps an error field to the number fields whose rounding
    (an ulp of ``ctx`` of the largest) it gains."""
    if not ctx.is_mp:
        return result
    changes = {name: rounded(ctx, getattr(result, name)) for name in numbers}
    for name, of in (errors or {}).items():
        e = getattr(result, name)
        if e is None:
            continue
        if np.asarray(e).dtype == object:
            # mpf error numbers (no exponent range: an error below 1e-308 does not read 0), rounded up to
            # 3 significant digits
            m = ctx.mp
            mags = [np.abs(np.asarray(ctx.array(np.asarray(changes[n], dtype=object)), dtype=object)) for n in of]
            total = np.asarray(e, dtype=object) + ctx.eps * np.maximum.reduce(mags)
            changes[name] = np.vectorize(lambda x: m.mpf(_up3(m, x)), otypes=[object])(total)
            continue
        mags = [np.abs(np.asarray(ctx.to_float(np.asarray(changes[n], dtype=object)), dtype=float)) for n in of]
        changes[name] = np.asarray(e, dtype=float) + float(ctx.eps) * np.maximum.reduce(mags)
    if any(f.name == "ctx" for f in dataclasses.fields(result)):
        changes["ctx"] = ctx
    return dataclasses.replace(result, **changes)


def _up3(m, x):
    """An error number x > 0 as a decimal string of 3 significant digits not below it (rounded in a 30-bit
    context: the digits of x's full mantissa are never formed)."""
    with m.workprec(30):
        return m.nstr(m.mpf(x) * m.mpf("1.01"), 3)


def srfs_amplitudes(material, rate_amplitude, omegas, ctx):
    """(omegas, amplitudes gamma = gamma0_dot/omega, U_Y/gamma) of a strain-rate frequency superposition in
    the mp context ``ctx``: omega and gamma exact rationals where the inputs have them (the moduli read them
    exactly), else numbers of ctx; U_Y/gamma rounded once.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.context import mp
    >>> om, gam, UY_over_gamma = srfs_amplitudes(Material(1.0, 0.0, Heaviside(1.0)), "0.1", ["0.5", "2"], mp(20))
    >>> om == [Fraction(1, 2), 2], gam == [Fraction(1, 5), Fraction(1, 20)]      # gamma = 0.1 / omega
    (True, True)
    >>> [float(v) for v in UY_over_gamma]                                       # U_Y = 1
    [5.0, 20.0]
    """
    raw = list(np.atleast_1d(np.asarray(omegas, dtype=object)).ravel())
    rate = exact(rate_amplitude)
    om, gam = [], []
    for o in raw:
        q = exact(o)
        if rate is not None and q is not None:
            om.append(q)
            gam.append(rate / q)
        else:
            om.append(ctx.convert(o))
            gam.append(ctx.convert(rate_amplitude) / om[-1])
    work = working_context(ctx, material.yield_function)
    UY = material.yield_function.U_Y_in(work)
    rescaled = ctx.array([rounded(ctx, UY / work.convert(g)) for g in gam])
    return om, gam, rescaled
