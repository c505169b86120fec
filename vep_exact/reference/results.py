"""The result records of the reference: strain- and stress-controlled histories, and the moduli.

Frozen dataclasses that unpack like tuples; the history records also keep the
smooth pieces of the integration and evaluate U (and the strain) anywhere in
the integrated span from their dense output.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..errors import InvalidParameter

__all__ = ["ReferenceResult", "StressReferenceResult", "ModuliReference"]


def dense_eval(pieces, t, component):
    """Component ``component`` of the state [U, eps] at time(s) t, from the pieces' dense output."""
    t_arr = np.atleast_1d(np.asarray(t, dtype=float))
    if not pieces:
        raise InvalidParameter("no integrated pieces to evaluate")
    starts = np.array([float(p[0]) for p in pieces])
    t_lo, t_hi = float(pieces[0][0]), float(pieces[-1][1])
    span = max(abs(t_hi - t_lo), 1.0)
    if np.any(t_arr < t_lo - 1e-12 * span) or np.any(t_arr > t_hi + 1e-12 * span):
        raise InvalidParameter(f"t must lie in the integrated span [{t_lo}, {t_hi}]")
    idx = np.clip(np.searchsorted(starts, t_arr, side="right") - 1, 0, len(pieces) - 1)
    out = np.empty(t_arr.shape)
    for k, (ti, i) in enumerate(zip(t_arr, idx)):
        out[k] = float(np.asarray(pieces[i][4](ti))[component])
    return out if np.ndim(t) else out[0]


class _History:
    """What the two history records share: tuple unpacking of ``_unpack`` and U from the dense output."""

    _unpack: ClassVar[tuple] = ()

    def __iter__(self):
        return iter(tuple(getattr(self, name) for name in self._unpack))

    def U_at(self, t):
        """U at any time(s) inside the integrated span, from the dense output of the pieces."""
        return dense_eval(self.pieces, t, 0)


@dataclass(frozen=True)
class ReferenceResult(_History):
    """Strain-controlled reference solution.  Unpacks as ``t, strain, U, stress``.

    Attributes
    ----------
    t, strain, U, stress, strain_rate : arrays at the output times
        (float64, or object arrays of mpf in the mp path).
    switches : tuple of :class:`~vep_exact.reference.Switch`
        Every event located during the integration, in order.
    nfev : int
        Right-hand-side evaluations.
    pieces : tuple
        ``(t_start, t_end, mode, sign, dense)`` for each smooth piece; ``dense(t)``
        returns ``[U, eps]`` on the piece (scipy OdeSolution or mpmath odefun).

    Examples
    --------
    eps = 2 sin(t) from rest, abrupt yielding at U_Y = 1: elastic until
    eps = 1, at t = pi/6, found by the integrator's event:

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.reference import oscillation_reference
    >>> r = oscillation_reference(Material(1.0, 0.1, Heaviside(1.0)), 2.0, 1.0, cycles=1, points_per_cycle=8)
    >>> type(r).__name__, r.switches[0].kind, abs(r.switches[0].t - math.pi / 6) < 1e-8
    ('ReferenceResult', 'yield+', True)
    >>> t, strain, U, stress = r
    """

    _unpack: ClassVar[tuple] = ("t", "strain", "U", "stress")

    t: np.ndarray
    strain: np.ndarray
    U: np.ndarray
    stress: np.ndarray
    strain_rate: np.ndarray
    switches: tuple = ()
    nfev: int = 0
    pieces: tuple = field(default=(), repr=False)


@dataclass(frozen=True)
class StressReferenceResult(_History):
    """Stress-controlled reference solution.  Unpacks as ``t, U, strain_rate, strain``.

    Attributes as in :class:`ReferenceResult`, plus ``stress`` (the imposed stress).

    Examples
    --------
    Creep at sigma = 1.3 (mu = eta = U_Y = 1): yield at t = -log(1 - 1/1.3), then the rate 0.3:

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.reference import creep_reference
    >>> r = creep_reference(Material(1.0, 1.0, Heaviside(1.0)), 1.3, [0.0, 5.0])
    >>> type(r).__name__, abs(r.switches[0].t + math.log(1 - 1 / 1.3)) < 1e-8
    ('StressReferenceResult', True)
    >>> [round(float(x), 8) for x in r.strain_rate]
    [1.3, 0.3]
    """

    _unpack: ClassVar[tuple] = ("t", "U", "strain_rate", "strain")

    t: np.ndarray
    U: np.ndarray
    strain_rate: np.ndarray
    strain: np.ndarray
    stress: np.ndarray
    switches: tuple = ()
    nfev: int = 0
    pieces: tuple = field(default=(), repr=False)

    def strain_at(self, t):
        """Strain (from 0 at the start) at any time(s) inside the integrated span (dense output)."""
        return dense_eval(self.pieces, t, 1)


@dataclass(frozen=True)
class ModuliReference:
    """First-harmonic moduli of the periodic cycle.  Unpacks as ``storage, loss, error``.

    ``error`` = max(error_storage, error_loss): the disagreement of two
    successive periodic cycles, plus the disagreement of two quadratures
    (quadrature carried as ODE components, and Gauss-Legendre on the dense
    output split at every step and switch), plus 20 rtol (|G'| + |G''|) for the
    global integration error (a heuristic estimate, not a bound).

    Examples
    --------
    Abrupt yielding at gamma = 2 U_Y: G' = mu/2 and G'' = 1/pi, integrated:

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.reference import moduli_reference
    >>> storage, loss, error = moduli_reference(Material(1.0, 0.0, Heaviside(1.0)), 2.0, 1.0)
    >>> abs(storage - 0.5) < 1e-8, abs(loss - 1 / math.pi) < 1e-8
    (True, True)
    """

    storage: float
    loss: float
    error: float
    error_storage: float
    error_loss: float
    cycles: int
    U_start: float
    nfev: int = 0

    def __iter__(self):
        return iter((self.storage, self.loss, self.error))
