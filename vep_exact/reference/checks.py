"""Validation of the reference's inputs at the boundary: one check per kind of argument.

Every public function of :mod:`vep_exact.reference` validates through these,
so that a bad input raises :class:`~vep_exact.errors.InvalidParameter` with a
message naming the value and the rule, before any integration starts.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidParameter, check_positive, check_real
from ..material import Material

__all__ = ["METHODS"]

#: the scipy.integrate.solve_ivp methods accepted
METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


def check_material(material):
    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    return material


def check_viscous(material, scene):
    """Stress control needs eta > 0 (eq. ``eq:stresselasticviscous`` solved for epsdot)."""
    material = check_material(material)
    if float(material.eta) == 0:
        raise InvalidParameter(f"eta=0: {scene} needs eta > 0 (eta epsdot = sigma - mu U)")
    return material


def check_times(name, times, *, min_len=2, allow_negative=False):
    if isinstance(times, str):
        raise InvalidParameter(f"{name}={times!r} must be an array of times")
    try:
        t = np.asarray(times, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InvalidParameter(f"{name} must hold real numbers") from None
    if t.size < min_len:
        raise InvalidParameter(f"{name} must hold at least {min_len} times (got {t.size})")
    if not np.all(np.isfinite(t)):
        raise InvalidParameter(f"{name} must be finite")
    if not allow_negative and np.any(t < 0):
        raise InvalidParameter(f"{name} must be >= 0 (got min {t.min()!r})")
    if np.any(np.diff(t) <= 0):
        raise InvalidParameter(f"{name} must be strictly increasing")
    return t


def check_method(method):
    if method not in METHODS:
        raise InvalidParameter(f"method={method!r} must be one of {', '.join(METHODS)}")
    return method


def check_tol(rtol, atol):
    rtol = check_positive("rtol", rtol)
    if rtol >= 1:
        raise InvalidParameter(f"rtol={rtol!r} must be < 1")
    if rtol < 1e-14:
        raise InvalidParameter(f"rtol={rtol!r} must be >= 1e-14 in float64 (use dps= for more)")
    if atol is not None:
        atol = check_positive("atol", atol)
    return rtol, atol


def check_time_limit(time_limit):
    if time_limit is None:
        return None
    return check_positive("time_limit", time_limit)


def check_int(name, value, lo, hi=None):
    """An integer (not a bool) >= lo, and <= hi if given."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lo \
            or (hi is not None and value > hi):
        rule = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        raise InvalidParameter(f"{name}={value!r} must be an integer {rule}")
    return value


def check_max_step(max_step):
    try:
        max_step = float(max_step)
    except (TypeError, ValueError):
        raise InvalidParameter(f"max_step={max_step!r} must be a positive number") from None
    if not max_step > 0:
        raise InvalidParameter(f"max_step={max_step!r} must be > 0")
    return max_step


def check_oscillation(gamma, omega):
    g = check_real("gamma", gamma)
    if g <= 0:
        raise InvalidParameter(f"gamma={gamma!r} must be > 0 (strain amplitude)")
    w = check_real("omega", omega)
    if w <= 0:
        raise InvalidParameter(f"omega={omega!r} must be > 0 (angular frequency, rad/s)")
    return g, w


def check_history(times, functions, U0, method, rtol, atol, time_limit, t_eval, dps):
    """The arguments an imposed history shares, in order; returns (t, t_out, U0 as float, rtol, atol, time_limit).

    ``functions`` maps argument names to the callables of t that drive the history.
    The tolerances are checked in float64 only (the mp path has none).
    """
    t = check_times("times", times)
    for name, fn in functions.items():
        if not callable(fn):
            raise InvalidParameter(f"{name}={fn!r} must be a callable of t")
    U0f = check_real("U0", U0)
    check_method(method)
    rtol, atol = check_tol(rtol, atol) if dps is None else (rtol, atol)
    time_limit = check_time_limit(time_limit)
    te = t if t_eval is None else t_eval_within(t_eval, t[0], t[-1])
    return t, te, U0f, rtol, atol, time_limit


def t_eval_within(t_eval, t0, t1):
    te = check_times("t_eval", t_eval, min_len=1, allow_negative=True)
    span = max(abs(t1 - t0), abs(t1), 1e-300)
    if te[0] < t0 - 1e-14 * span or te[-1] > t1 + 1e-14 * span:
        raise InvalidParameter(f"t_eval must lie within [{t0!r}, {t1!r}]")
    return np.clip(te, t0, t1)


def check_time_scale(time_scale, default):
    """The mp path's time unit of the Taylor steps (default ``default``)."""
    if time_scale is None:
        return default
    return check_positive("time_scale", time_scale)


def check_degree(degree):
    """The mp path's Taylor degree: None (mpmath's default) or an integer in [2, 500]."""
    if degree is None:
        return None
    return int(check_int("degree", degree, 2, 500))
