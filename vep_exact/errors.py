"""The library's one exception family.

Every error the library raises on purpose derives from :class:`VepError`.
Bad input raises :class:`InvalidParameter`, which is also a :class:`ValueError`
so that generic callers can catch it the usual way; an iteration that does not
reach its tolerance raises :class:`NoConvergence` (an :class:`ArithmeticError`).
"""

from __future__ import annotations

import math

__all__ = ["VepError", "InvalidParameter", "NoConvergence", "check_real", "check_positive", "finite_float"]


class VepError(Exception):
    """Base class of every error raised by vep_exact."""


class InvalidParameter(VepError, ValueError):
    """A parameter breaks a rule; the message names the parameter and the rule."""


class NoConvergence(VepError, ArithmeticError):
    """An iteration (root finding, series, quadrature) did not reach its tolerance."""


def _as_float(name: str, value) -> float:
    if isinstance(value, bool):
        raise InvalidParameter(f"{name}={value!r} must be a real number, not a bool")
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameter(f"{name}={value!r} must be a real number") from None
    return x


def check_real(name: str, value) -> float:
    """Return ``float(value)`` or raise if it is not a finite real number."""
    x = _as_float(name, value)
    if not math.isfinite(x):
        raise InvalidParameter(f"{name}={value!r} must be finite")
    return x


def check_positive(name: str, value, *, allow_zero: bool = False) -> float:
    """Return ``float(value)`` or raise unless it is finite and > 0 (>= 0 with allow_zero)."""
    x = check_real(name, value)
    if allow_zero:
        if x < 0:
            raise InvalidParameter(f"{name}={value!r} must be >= 0")
    elif x <= 0:
        raise InvalidParameter(f"{name}={value!r} must be > 0")
    return x


def finite_float(text, label: str) -> float:
    """``float(text)`` of a number read from text (a command-line value, a file field), or raise.

    ``label`` names the value where it was read (``"gamma='abc'"``, ``"sweep.csv: line 3, column 2: 'x'"``);
    the messages are ``"<label> is not a number"`` and ``"<label> must be finite"``.
    """
    try:
        x = float(text)
    except (TypeError, ValueError):
        raise InvalidParameter(f"{label} is not a number") from None
    if not math.isfinite(x):
        raise InvalidParameter(f"{label} must be finite")
    return x
