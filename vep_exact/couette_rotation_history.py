"""Imposed rotations of the inner cylinder of a Couette cell, and the cell's geometry check.

A strain-controlled rheometer imposes Omega(t) (rad/s), with theta(t) = int_0^t Omega dt'; the kinds
supported by :func:`vep_exact.couette_rotation.couette_rotation`: a constant rate (start-up from
rest), piecewise-constant rates and Omega0 cos(omega t).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InvalidParameter, check_positive, check_real
from .reference.checks import check_times

__all__ = ["check_cell", "RotationHistory", "constant_rotation", "step_rotation", "oscillating_rotation"]


def check_cell(cell):
    """(R1, R2, H) as floats from any object with those attributes; R2 > R1 > 0, H > 0.

    >>> from collections import namedtuple
    >>> check_cell(namedtuple("Cell", "R1 R2 H")(1.0, 1.5, 2.0))
    (1.0, 1.5, 2.0)
    """
    try:
        R1, R2, H = cell.R1, cell.R2, cell.H
    except AttributeError:
        raise InvalidParameter(f"cell={cell!r} must have the attributes R1, R2, H (radii and height, m)") from None
    R1 = check_positive("R1", R1)
    R2 = check_real("R2", R2)
    H = check_positive("H", H)
    if not R2 > R1:
        raise InvalidParameter(f"R2={R2!r} must be > R1={R1!r} (outer radius beyond the inner one)")
    return R1, R2, H


@dataclass(frozen=True)
class RotationHistory:
    """An imposed rotation rate Omega(t) of the inner cylinder (rad/s) of a supported kind.

    ``kind`` is "constant", "steps" or "oscillation"; build it with :func:`constant_rotation`,
    :func:`step_rotation` or :func:`oscillating_rotation`.

    >>> r = oscillating_rotation(2.0, 0.5)
    >>> r.kind, r.rate(0.0), round(r.angle(math.pi), 12)     # theta = (Omega0/omega) sin(omega t)
    ('oscillation', 2.0, 4.0)
    """

    kind: str
    amplitude: float = 0.0
    omega: float = 0.0
    starts: tuple = ()
    rates: tuple = ()

    def rate(self, t):
        """Omega(t), right-continuous at the steps."""
        if self.kind == "constant":
            return self.amplitude
        if self.kind == "oscillation":
            return self.amplitude * math.cos(self.omega * t)
        k = int(np.searchsorted(self.starts, t, side="right")) - 1
        return self.rates[k] if k >= 0 else 0.0

    def angle(self, t):
        """theta(t) = int_0^t Omega dt'."""
        if self.kind == "constant":
            return self.amplitude * t
        if self.kind == "oscillation":
            return self.amplitude / self.omega * math.sin(self.omega * t)
        th = 0.0
        for k, (a, w) in enumerate(zip(self.starts, self.rates)):
            b = self.starts[k + 1] if k + 1 < len(self.starts) else math.inf
            if t > a:
                th += w * (min(t, b) - a)
        return th

    def breakpoints(self, t0, t1):
        """Times in (t0, t1) where Omega jumps."""
        return [s for s in self.starts if t0 < s < t1]

    def scale(self):
        """Largest |Omega|."""
        return max([abs(self.amplitude)] + [abs(w) for w in self.rates])


def constant_rotation(Omega):
    """Omega(t) = Omega for t >= 0 (start-up from rest).

    >>> constant_rotation(0.3).rate(5.0)
    0.3
    """
    return RotationHistory("constant", check_real("Omega", Omega))


def step_rotation(starts, rates):
    """Piecewise-constant Omega(t) = rates[k] on [starts[k], starts[k+1]); starts[0] = 0.

    >>> r = step_rotation([0.0, 2.0], [1.0, -1.0])
    >>> r.rate(1.0), r.rate(2.0), r.angle(3.0)
    (1.0, -1.0, 1.0)
    """
    s = check_times("starts", starts, min_len=1)
    if s[0] != 0:
        raise InvalidParameter(f"starts[0]={float(s[0])!r} must be 0 (the rotation starts at t = 0)")
    w = [check_real(f"rates[{k}]", v) for k, v in enumerate(np.atleast_1d(rates))] \
        if not isinstance(rates, str) else None
    if w is None or len(w) != len(s):
        raise InvalidParameter(f"rates must hold one rate per start ({len(s)})")
    return RotationHistory("steps", starts=tuple(float(x) for x in s), rates=tuple(w))


def oscillating_rotation(Omega0, omega):
    """Omega(t) = Omega0 cos(omega t), so that theta(t) = (Omega0/omega) sin(omega t).

    >>> oscillating_rotation(1.0, 2.0).omega
    2.0
    """
    a = check_real("Omega0", Omega0)
    w = check_positive("omega", omega)
    return RotationHistory("oscillation", a, w)


def _rotation(rotation):
    if isinstance(rotation, RotationHistory):
        return rotation
    if isinstance(rotation, (int, float, np.floating, np.integer)) and not isinstance(rotation, bool):
        return constant_rotation(rotation)
    raise InvalidParameter(
        f"rotation={rotation!r} is not a supported imposed rotation: give a number (constant rate), "
        "constant_rotation(Omega), step_rotation(starts, rates) or oscillating_rotation(Omega0, omega)")
