"""The library's one exception family.

Every error the library raises on purpose derives from :class:`VepError`.
Bad input raises :class:`InvalidParameter`, which is also a :class:`ValueError`
so that generic callers can catch it the usual way; an iteration that does not
reach its tolerance raises :class:`NoConvergence` (an :class:`ArithmeticError`).

The validation layer every public function goes through (one line per refusal, naming the value as the
user wrote it, the rule and the limit):

* :func:`check_real`, :func:`check_positive`, :func:`check_range`: a finite number (in a range); strings,
  Fractions and Decimals are checked exactly, never through a float that may underflow;
* :func:`check_int`: an integer in a range (``dps``, counts);
* :func:`check_count`, :func:`check_size`: a request of at most :data:`MAX_POINTS` values, refused up front;
* :func:`finite_float`: a number read from text (command line, files);
* :func:`shown`: a value for a message (``0.0``, never ``np.float64(0.0)``).
"""

from __future__ import annotations

import math
from decimal import Decimal
from fractions import Fraction

import numpy as np

__all__ = ["VepError", "InvalidParameter", "NoConvergence", "MAX_POINTS", "shown", "check_real", "check_positive",
           "check_range", "check_int", "check_count", "check_size", "finite_float"]


class VepError(Exception):
    """Base class of every error raised by vep_exact.

    Examples
    --------
    >>> from vep_exact import Heaviside
    >>> try:
    ...     Heaviside(U_Y=-1.0)
    ... except VepError as e:
    ...     print(type(e).__name__)
    InvalidParameter
    """


class InvalidParameter(VepError, ValueError):
    """A parameter breaks a rule; the message names the parameter and the rule.

    Examples
    --------
    >>> from vep_exact import Heaviside
    >>> Heaviside(U_Y=-1.0)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: U_Y=-1.0 must be > 0
    >>> issubclass(InvalidParameter, ValueError)
    True
    """


class NoConvergence(VepError, ArithmeticError):
    """An iteration (root finding, series, quadrature) did not reach its tolerance.

    Examples
    --------
    >>> issubclass(NoConvergence, VepError), issubclass(NoConvergence, ArithmeticError)
    (True, True)
    """


#: the most values (strains, times, stresses, amplitudes) one call evaluates: a larger request is refused
#: up front, naming this limit (split it into chunks of at most MAX_POINTS)
MAX_POINTS = 1_000_000


def shown(value) -> str:
    """``value`` as the user wrote it, for a message: a string as typed (``'1e-400'``), a numpy scalar as
    the Python number it holds (``0.0``, not ``np.float64(0.0)``), an mpf in its shortest decimal form.

    Examples
    --------
    >>> shown("1e-400"), shown(0.1)
    ("'1e-400'", '0.1')
    """
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, np.generic):
        return repr(value.item())
    if type(value).__name__ in ("mpf", "mpc"):
        return str(value)
    if isinstance(value, np.ndarray):
        return np.array2string(value, threshold=6, edgeitems=2, precision=6)
    if isinstance(value, Fraction):
        return str(value)
    return repr(value)


def _exact(name: str, value):
    """An exact rational of a str/Fraction/Decimal/int, or a float of anything else; None for NaN, +-inf."""
    if isinstance(value, bool):
        raise InvalidParameter(f"{name}={value!r} must be a real number, not a bool")
    if isinstance(value, (str, Fraction, Decimal)) and not isinstance(value, bool):
        try:
            return Fraction(value.strip() if isinstance(value, str) else value)
        except (ValueError, ZeroDivisionError):
            pass
        except OverflowError:
            return None
        try:
            x = float(value)
        except (TypeError, ValueError):
            raise InvalidParameter(f"{name}={shown(value)} must be a real number") from None
        return None if not math.isfinite(x) else x
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameter(f"{name}={shown(value)} must be a real number") from None
    return x if math.isfinite(x) else None


def _float(name, value, x) -> float:
    try:
        return float(x)
    except OverflowError:
        raise InvalidParameter(f"{name}={shown(value)} is beyond the float range (1.8e308 in magnitude)") from None


def check_real(name: str, value) -> float:
    """Return ``float(value)``, or raise InvalidParameter unless it is a finite real number.

    Strings, Fractions and Decimals are checked exactly ("1e-400" is a finite non-zero number even
    though it rounds to the float 0.0); the float returned is their rounding.

    Examples
    --------
    >>> check_real("mu", 2)
    2.0
    >>> check_real("mu", float("nan"))
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: mu=nan must be finite
    """
    x = _exact(name, value)
    if x is None:
        raise InvalidParameter(f"{name}={shown(value)} must be finite")
    return _float(name, value, x)


def check_positive(name: str, value, *, allow_zero: bool = False) -> float:
    """Return ``float(value)``, or raise unless it is finite and > 0 (>= 0 with allow_zero).

    The sign of a string is read exactly (``check_positive("U_Y", "1e-400")`` passes and returns 0.0:
    a high-precision context reads the string itself).

    Examples
    --------
    >>> check_positive("eta", 0, allow_zero=True)
    0.0
    >>> check_positive("eta", -1)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: eta=-1 must be > 0
    """
    x = _exact(name, value)
    if x is None:
        raise InvalidParameter(f"{name}={shown(value)} must be finite")
    if allow_zero:
        if x < 0:
            raise InvalidParameter(f"{name}={shown(value)} must be >= 0")
    elif x <= 0:
        raise InvalidParameter(f"{name}={shown(value)} must be > 0")
    return _float(name, value, x)


def check_range(name: str, value, lo=None, hi=None, *, lo_open=False, hi_open=False) -> float:
    """Return ``float(value)``, or raise unless it is finite and in the range [lo, hi] (open ends with
    ``lo_open`` / ``hi_open``; ``None`` for no bound); the message names the bound broken.

    >>> check_range("n", 0.5, 1, 200)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: n=0.5 must be >= 1
    """
    x = _exact(name, value)
    if x is None:
        raise InvalidParameter(f"{name}={shown(value)} must be finite")
    if lo is not None and (x <= lo if lo_open else x < lo):
        raise InvalidParameter(f"{name}={shown(value)} must be {'>' if lo_open else '>='} {lo}")
    if hi is not None and (x >= hi if hi_open else x > hi):
        raise InvalidParameter(f"{name}={shown(value)} must be {'<' if hi_open else '<='} {hi}")
    return _float(name, value, x)


def check_int(name: str, value, lo=None, hi=None) -> int:
    """Return ``int(value)``, or raise unless it is an integer (not a bool, not a float) in [lo, hi].

    Examples
    --------
    >>> check_int("n", 3, 1, 10)
    3
    >>> check_int("n", 2.0, 1, 10)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: n=2.0 must be an integer
    """
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InvalidParameter(f"{name}={shown(value)} must be an integer")
    v = int(value)
    if lo is not None and v < lo:
        raise InvalidParameter(f"{name}={v} must be >= {lo}")
    if hi is not None and v > hi:
        raise InvalidParameter(f"{name}={v} must be <= {hi}")
    return v


def check_count(name: str, n, limit: int = MAX_POINTS) -> int:
    """Return ``n``, or raise when a request of ``n`` values exceeds ``limit`` (named in the message).

    Examples
    --------
    >>> check_count("points", 5)
    5
    >>> check_count("points", 10**7)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: points: 10000000 values requested, at most 1000000 per call (split the request into chunks)
    """
    n = int(n)
    if n > limit:
        raise InvalidParameter(f"{name}: {n} values requested, at most {limit} per call "
                               f"(split the request into chunks)")
    return n


def check_size(name: str, values, limit: int = MAX_POINTS):
    """Return ``values`` unchanged, or raise when it holds more than ``limit`` numbers; checked before
    any conversion, so an enormous request costs nothing.

    Examples
    --------
    >>> check_size("gamma", [1.0, 2.0])
    [1.0, 2.0]
    >>> check_size("gamma", [0.1] * 5, limit=3)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: gamma: 5 values requested, at most 3 per call (split the request into chunks)
    """
    if isinstance(values, (str, bytes)) or np.ndim(values) == 0:
        return values
    n = int(np.size(values)) if isinstance(values, np.ndarray) else _len(values)
    check_count(name, n, limit)
    return values


def _len(values):
    try:
        return len(values) if np.ndim(values) == 1 else int(np.size(np.asarray(values, dtype=object)))
    except TypeError:
        return 0


def finite_float(text, label: str) -> float:
    """``float(text)`` of a number read from text (a command-line value, a file field), or raise.

    ``label`` names the value where it was read (``"gamma='abc'"``, ``"sweep.csv: line 3, column 2: 'x'"``);
    the messages are ``"<label> is not a number"`` and ``"<label> must be finite"``.

    Examples
    --------
    >>> finite_float("1e3", "--mu")
    1000.0
    >>> finite_float("abc", "--mu")
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: --mu is not a number
    """
    try:
        x = float(text)
    except (TypeError, ValueError):
        raise InvalidParameter(f"{label} is not a number") from None
    if not math.isfinite(x):
        raise InvalidParameter(f"{label} must be finite")
    return x
