"""Number contexts: every numerical algorithm of the library is written once, against a context.

Two kinds of context exist (the design of mpmath's ``ctx_fp`` / ``ctx_mp``):

``FLOAT64``
    numpy float64, vectorised over arrays.  It never imports mpmath.
``mp(dps)``
    arbitrary precision at ``dps`` decimal digits, on a *private*
    :class:`mpmath.MPContext`, so the global ``mpmath.mp.dps`` is never read
    or changed.  Arrays are numpy object arrays of ``mpf`` numbers, so the same
    array code runs in both contexts.

An algorithm touches numbers only through the context: ``ctx.exp``,
``ctx.expm1``, ``ctx.where``, ``ctx.convert``, ``ctx.digamma``, ... and the
algorithm layer (:mod:`vep_exact.algorithms`): ``ctx.findroot``,
``ctx.expand_bracket``, ``ctx.series_sum``, each with one stopping rule.
"""

from __future__ import annotations

import math
from fractions import Fraction
from decimal import Decimal
from functools import lru_cache

import numpy as np

from . import algorithms as _algorithms
from .errors import InvalidParameter, shown

__all__ = ["FLOAT64", "Float64Context", "MPContext", "mp", "as_context", "MIN_DPS", "MAX_DPS", "MAX_WORK_DPS"]

MIN_DPS = 15
MAX_DPS = 5000

_EULER_GAMMA = 0.57721566490153286060651209008240243


def _float64_digamma(x):
    """Digamma function psi(x) for x > 0, float64, vectorised.

    Recurrence psi(x) = psi(x + 1) - 1/x up to x >= 12, then the asymptotic
    (Stirling) series; absolute error below 1e-15 for x > 0.
    """
    x = np.asarray(x, dtype=float)
    shift = np.zeros_like(x)
    comp = np.zeros_like(x)  # Kahan compensation of the recurrence sum
    y = x.copy()
    for _ in range(13):
        small = y < 12.0
        if not np.any(small):
            break
        term = np.where(small, -1.0 / y, 0.0) - comp
        total = shift + term
        comp = (total - shift) - term
        shift = total
        y = np.where(small, y + 1.0, y)
    inv2 = 1.0 / (y * y)
    series = inv2 * (1.0 / 12 - inv2 * (1.0 / 120 - inv2 * (1.0 / 252 - inv2 * (1.0 / 240 - inv2 * (1.0 / 132 - inv2 * (691.0 / 32760 - inv2 / 12.0))))))
    return shift + ((np.log(y) - 0.5 / y) - series)


def _float64_wright_omega(x):
    """Wright omega function w(x), the solution of w + log(w) = x (real x), float64.

    w(x) = W0(exp(x)) without overflow.  Halley iterations from an asymptotic
    start; relative error a few ulp.
    """
    x = np.asarray(x, dtype=float)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        big = x > 1.0
        lx = np.log(np.where(big, x, 2.0))
        w = np.where(big, x - lx + lx / x, np.exp(np.minimum(x, 1.0)))
        small = x < -2.0
        w = np.where(small, np.exp(x) * (1.0 - np.exp(x)), w)
        w = np.where((~big) & (~small), np.exp(x) / (1.0 + np.exp(x)) * (1 + 0.5 * np.exp(x) / (1 + np.exp(x))), w)
        for _ in range(10):
            # Newton on f(w) = w + log(w) - x, f'(w) = 1 + 1/w
            r = x - w - np.log(w)
            w_new = w + r * w / (1.0 + w)
            w_new = np.where(w_new > 0, w_new, 0.5 * w)
            done = np.all(np.abs(w_new - w) <= 2e-16 * np.abs(w_new))
            w = w_new
            if done:
                break
    return w


# Gauss-Legendre nodes on [0, 1] for smooth integrands in float64
def _gauss_legendre_01(n: int):
    t, wts = np.polynomial.legendre.leggauss(n)
    return 0.5 * (t + 1.0), 0.5 * wts


class _Algorithms:
    """The algorithm layer shared by both contexts (:mod:`vep_exact.algorithms`), as methods."""

    def findroot(self, f, lo, hi, **options):
        """Safeguarded Newton / bisection in a bracket: :func:`vep_exact.algorithms.findroot`."""
        return _algorithms.findroot(self, f, lo, hi, **options)

    def expand_bracket(self, f, fixed, moving, **options):
        """Widen a bracket until f changes sign: :func:`vep_exact.algorithms.expand_bracket`."""
        return _algorithms.expand_bracket(self, f, fixed, moving, **options)

    def regula_falsi(self, f, lo, hi, f_lo, f_hi, **options):
        """A root of a costly monotone scalar f without derivative: :func:`vep_exact.algorithms.regula_falsi`."""
        return _algorithms.regula_falsi(self, f, lo, hi, f_lo, f_hi, **options)

    def series_sum(self, first, ratio, **options):
        """Sum of a series by term ratios, one stopping rule: :func:`vep_exact.algorithms.series_sum`."""
        return _algorithms.series_sum(self, first, ratio, **options)

    def quad(self, f, a, depth, **options):
        """A batch of integrals on graded Gauss-Legendre panels, with error estimates: :func:`vep_exact.quadrature.quad`."""
        from . import quadrature  # loaded on first use, like mpmath with the mp context

        return quadrature.quad(self, f, a, depth, **options)


#: the float64 range a parameter given exactly (str, Fraction, Decimal) must round into
FLOAT64_RANGE = (float(np.finfo(float).tiny) * float(np.finfo(float).eps), float(np.finfo(float).max))


def _rounded(value):
    try:
        return float(value)
    except OverflowError:   # a Fraction beyond 1.8e308
        return math.inf if value > 0 else -math.inf


def _float_in_range(value, x):
    """``x = float(value)`` of an exact number, or InvalidParameter when it rounds to 0 or +-inf although
    ``value`` is a finite non-zero number ("1e-400" and "1e400" are not float64 numbers: use dps)."""
    if x != 0 and math.isfinite(x):
        return x
    if isinstance(value, str) and not math.isfinite(x) and value.strip().lower().lstrip("+-") in (
            "inf", "infinity", "nan"):
        return x   # not a number that leaves the range: the parameter's own check refuses it
    try:
        exact = Decimal(value.strip().replace("_", "")) if isinstance(value, str) else value
        zero = exact == 0
    except (ArithmeticError, ValueError):
        return x
    if zero:
        return x
    lo, hi = FLOAT64_RANGE
    text = shown(value)
    if len(text) > 40:   # a Fraction of hundreds of digits: its order of magnitude
        f = Fraction(value)
        e = len(str(abs(f.numerator))) - len(str(f.denominator))
        text = f"{'-' if f < 0 else ''}~1e{e}"
    raise InvalidParameter(f"value={text} is outside the float64 range ({lo:.3g} to {hi:.3g} in "
                           f"magnitude, it would round to {float(x)!r}); use dps (an mp context reads it exactly)")


class Float64Context(_Algorithms):
    """numpy float64 context, vectorised.  Results carry about 16 significant digits.

    Examples
    --------
    >>> ctx = Float64Context()
    >>> ctx.name, ctx.is_mp, float(ctx.expm1(1e-20))
    ('float64', False, 1e-20)
    """

    name = "float64"
    dps = 15
    eps = float(np.finfo(float).eps)
    tiny = float(np.finfo(float).tiny)
    pi = math.pi
    euler = _EULER_GAMMA
    ln2 = math.log(2)
    inf = math.inf
    is_mp = False

    exp = staticmethod(np.exp)
    expm1 = staticmethod(np.expm1)
    log = staticmethod(np.log)
    log1p = staticmethod(np.log1p)
    sqrt = staticmethod(np.sqrt)
    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    tan = staticmethod(np.tan)
    asin = staticmethod(np.arcsin)
    acos = staticmethod(np.arccos)
    atan = staticmethod(np.arctan)
    atan2 = staticmethod(np.arctan2)
    tanh = staticmethod(np.tanh)
    atanh = staticmethod(np.arctanh)
    sinh = staticmethod(np.sinh)
    cosh = staticmethod(np.cosh)
    fabs = staticmethod(np.abs)
    power = staticmethod(np.power)
    digamma = staticmethod(_float64_digamma)
    wright_omega = staticmethod(_float64_wright_omega)

    def convert(self, value):
        """A parameter or array as float64 (strings and Fractions are read exactly, then rounded)."""
        if isinstance(value, (str, Fraction, Decimal)):
            return _float_in_range(value, _rounded(value))
        if isinstance(value, np.ndarray) and value.dtype == object:
            out = value.astype(float)
            # an exact number (str, Fraction, Decimal) that rounds to 0 or +-inf is outside float64's range
            for idx in zip(*np.nonzero((out == 0) | np.isinf(out))):
                if isinstance(value[idx], (str, Fraction, Decimal)):
                    _float_in_range(value[idx], out[idx])
            return out
        try:
            return np.asarray(value, dtype=float) if np.ndim(value) else float(value)
        except TypeError:  # an mpf
            return float(value)

    def array(self, value):
        return np.asarray(self.convert(value), dtype=float)

    def zeros_like(self, x):
        return np.zeros(np.shape(x))

    def where(self, cond, a, b):
        return np.where(cond, a, b)

    def to_float(self, x):
        return np.asarray(x, dtype=float)

    def gauss_legendre(self, n: int):
        """Nodes and weights on [0, 1] (cached)."""
        return _gl_cache(n)

    def __repr__(self):
        return "FLOAT64"

    def __reduce__(self):
        # pickled by name: the one float64 context of the package (sweeps travel to other processes)
        return "FLOAT64"


@lru_cache(maxsize=16)
def _gl_cache(n):
    return _gauss_legendre_01(n)


class MPContext(_Algorithms):
    """Arbitrary-precision context on a private :class:`mpmath.MPContext` at ``dps`` digits.

    Arrays are numpy object arrays of ``mpf``; scalar results are ``mpf``.

    Examples
    --------
    >>> ctx = MPContext(30)
    >>> ctx.dps, ctx.is_mp
    (30, True)
    >>> str(ctx.pi)
    '3.14159265358979323846264338328'
    """

    is_mp = True

    def __init__(self, dps: int):
        import mpmath  # imported only when a high-precision context is asked for

        self.mpmath = mpmath
        self._mp = mpmath.MPContext()
        self._mp.dps = int(dps)
        self.dps = int(dps)
        self.name = f"mp{self.dps}"
        m = self._mp
        self.eps = m.eps
        self.tiny = m.mpf(2) ** (-m.prec * 8)
        self.pi = +m.pi
        self.euler = +m.euler
        self.ln2 = +m.ln2
        self.inf = m.inf
        u = lambda f: np.frompyfunc(f, 1, 1)  # noqa: E731
        self.exp = u(m.exp)
        self.expm1 = u(self._expm1)
        self.log1p = u(self._log1p)
        # mpmath's own functions, elementwise over object arrays, under the numpy names of Float64Context
        for name in ("log", "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "tanh", "atanh", "sinh", "cosh",
                     "fabs", "digamma"):
            setattr(self, name, u(getattr(m, name)))
        self.atan2 = np.frompyfunc(m.atan2, 2, 1)
        self.power = np.frompyfunc(m.power, 2, 1)
        self.wright_omega = u(lambda x: m.lambertw(m.exp(x)) if x < 600 else self._omega_large(x))

    def _expm1(self, x):
        """exp(x) - 1 as exp(x) at enough guard bits, minus 1: the subtraction cancels about -log2|x| bits
        when |x| < 1/2, so 10 + max(0, -mag(x)) guard bits keep the result to the working precision
        (mpmath's own expm1 finds the same by repeated tries, several times slower); |x| < 2^-prec: x + x^2/2."""
        m = self._mp
        if not x:
            return m.zero
        mag = m.mag(x)
        if mag < -m.prec:
            return x + x * x / 2
        with m.extraprec(10 + max(0, -mag)):
            r = m.exp(x) - 1
        return +r

    def _log1p(self, x):
        """log(1 + x): mpmath's log1p near 0; for |x| >= 1/2, log of 1 + x formed exactly at 10 guard bits."""
        m = self._mp
        if abs(x) < 0.5:
            return m.log1p(x)
        with m.extraprec(10):
            r = m.log(1 + x)
        return +r

    def _omega_large(self, x):
        m = self._mp
        w = x - m.log(x)
        for _ in range(200):
            r = x - w - m.log(w)
            dw = r * w / (1 + w)
            w += dw
            if abs(dw) < m.eps * abs(w):
                break
        return w

    @property
    def mp(self):
        """The private :class:`mpmath.MPContext` (for quad, findroot, odefun)."""
        return self._mp

    def mpf(self, value):
        m = self._mp
        if isinstance(value, Fraction):
            return m.mpf(value.numerator) / value.denominator
        if isinstance(value, Decimal):
            return m.mpf(str(value))
        if isinstance(value, (np.floating, np.integer)):
            return m.mpf(value.item())
        return m.mpf(value)

    def convert(self, value):
        """A parameter or array as mpf numbers (strings are read at full precision)."""
        if isinstance(value, np.ndarray) or isinstance(value, (list, tuple)):
            arr = np.asarray(value, dtype=object)
            out = np.empty(arr.shape, dtype=object)
            for idx, v in np.ndenumerate(arr):
                out[idx] = self.mpf(v)
            return out
        return self.mpf(value)

    def array(self, value):
        v = self.convert(value)
        if not isinstance(v, np.ndarray):
            v = np.array(v, dtype=object)
        return v

    def zeros_like(self, x):
        out = np.empty(np.shape(x), dtype=object)
        out[...] = self._mp.zero
        return out

    def where(self, cond, a, b):
        return np.where(np.asarray(cond, dtype=bool), a, b)

    def to_float(self, x):
        return np.asarray(x, dtype=object).astype(float)

    def __repr__(self):
        return f"mp(dps={self.dps})"

    def __reduce__(self):
        # pickled by its precision: the receiving process builds (or reuses) its own context
        return (mp, (self.dps,))


FLOAT64 = Float64Context()


#: the working precision the library itself may use above a user's MAX_DPS digits (guard digits, thresholds
#: refined at twice the digits): a context asked of :func:`mp` by the library, never a user's limit
MAX_WORK_DPS = 2 * MAX_DPS + 100


def _check_dps(dps, limit=MAX_DPS) -> int:
    if isinstance(dps, bool) or not isinstance(dps, (int, np.integer)):
        raise InvalidParameter(f"dps={shown(dps)} must be an integer number of decimal digits")
    dps = int(dps)
    if dps < MIN_DPS:
        raise InvalidParameter(f"dps={dps} must be >= {MIN_DPS} (use the float64 context below that)")
    if dps > limit:
        raise InvalidParameter(f"dps={dps} must be <= {MAX_DPS}" if limit == MAX_DPS else
                               f"dps={dps}: the working precision must be <= {limit} digits")
    return dps


@lru_cache(maxsize=32)
def _mp_cached(dps: int) -> MPContext:
    return MPContext(dps)


def mp(dps: int) -> MPContext:
    """The arbitrary-precision context at ``dps`` decimal digits (cached per dps).

    A user asks at most :data:`MAX_DPS` digits: every public function checks its ``dps`` or ``ctx``
    against that limit (:func:`as_context`).  The library's own working contexts carry guard digits
    above a user's precision, so this constructor accepts up to :data:`MAX_WORK_DPS`.

    Examples
    --------
    >>> ctx = mp(25)
    >>> ctx.dps, ctx is mp(25)                       # cached per dps
    (25, True)
    """
    return _mp_cached(_check_dps(dps, MAX_WORK_DPS))


def as_context(ctx=None, dps=None):
    """Resolve the ``ctx`` / ``dps`` arguments of a public function to a context (at most MAX_DPS digits).

    Examples
    --------
    >>> as_context().name
    'float64'
    >>> as_context(dps=40).dps
    40
    """
    if ctx is not None and dps is not None:
        raise InvalidParameter("give either ctx or dps, not both")
    if dps is not None:
        return _mp_cached(_check_dps(dps))
    if ctx is None:
        return FLOAT64
    if isinstance(ctx, Float64Context):
        return ctx
    if isinstance(ctx, MPContext):
        if ctx.dps > MAX_DPS:
            raise InvalidParameter(f"ctx=mp(dps={ctx.dps}) must have dps <= {MAX_DPS}")
        return ctx
    raise InvalidParameter(f"ctx={ctx!r} must be FLOAT64 or mp(dps)")
