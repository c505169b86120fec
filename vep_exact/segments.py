"""Piecewise solutions along a strain history: :class:`Segment` and the stitched :class:`Path`.

Under an imposed strain history the elastic strain U depends on the strain path
only (paper, section "Imposed shear" and eq. ``eq-evol-u-smooth``).  Along a
monotone leg of strain in direction ``d = sign(d eps)`` the solution is a chain
of pieces, each with a closed form in eps:

``ELASTIC``
    dU = d(eps): unloading (d*U < 0) until U = 0, or loading below the
    plasticity yield U_y.  U = U0 + (eps - eps0).
``PLASTIC``
    loading at d*U >= U_y: dU/d(eps) = 1 - h(U), so
    U = d * loading(d*U0, d*(eps - eps0)) (the yield function's closed form of
    eq. ``gamma_(U)`` inverted).  It may start just below U_y when the elastic
    piece up to U_y is shorter than the rounding of the strain and was left
    out (``loading`` goes elastically up to U_y first).

A :class:`Path` owns its breakpoints (the design of scipy's ``OdeSolution``):
they are positions along the *arc length* of the strain path,
``s = int |d eps|``, which increases strictly even when the strain reverses;
the Path checks this and the continuity of U at every joint.

Tie rule: at a breakpoint the later segment is used (right-continuous in arc
length); U is continuous there, so both sides agree to rounding.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from .context import FLOAT64
from .errors import InvalidParameter

__all__ = ["Kind", "ELASTIC", "PLASTIC", "Segment", "Path"]


class Kind(str, enum.Enum):
    """The two kinds of piece of a strain leg.

    Examples
    --------
    >>> [k.value for k in Kind]
    ['elastic', 'plastic']
    """

    ELASTIC = "elastic"
    PLASTIC = "plastic"


ELASTIC = Kind.ELASTIC
PLASTIC = Kind.PLASTIC


@dataclass(frozen=True, slots=True)
class Segment:
    """One piece of a monotone strain leg, from (eps0, U0) to (eps1, U1).

    Parameters
    ----------
    kind : Kind
        ``ELASTIC`` (U = U0 + eps - eps0) or ``PLASTIC`` (dU/d eps = 1 - h(U)).
    direction : int
        +1 when the strain increases along the segment, -1 when it decreases.
    eps0, U0, eps1, U1 : numbers of one context
        Strain and elastic strain at both ends.

    >>> s = Segment(ELASTIC, -1, 1.0, 0.5, 0.2, -0.3)
    >>> float(s.length)
    0.8
    """

    kind: Kind
    direction: int
    eps0: object
    U0: object
    eps1: object
    U1: object

    def __post_init__(self):
        if self.direction not in (1, -1):
            raise InvalidParameter(f"direction={self.direction!r} must be +1 or -1")
        if not isinstance(self.kind, Kind):
            raise InvalidParameter(f"kind={self.kind!r} must be ELASTIC or PLASTIC")
        if self.direction * (self.eps1 - self.eps0) < 0:
            raise InvalidParameter(
                f"segment from eps0={self.eps0} to eps1={self.eps1} does not go in direction {self.direction}")

    @property
    def length(self):
        """Arc length |eps1 - eps0| of the segment."""
        return self.direction * (self.eps1 - self.eps0)

    def U(self, eps, yield_function, ctx=FLOAT64):
        """Elastic strain at strain(s) ``eps`` inside the segment (closed form of the piece)."""
        eps = ctx.array(eps)
        if self.kind is ELASTIC:
            return self.U0 + (eps - self.eps0)
        d = self.direction
        return d * yield_function.loading(d * self.U0, d * (eps - self.eps0), ctx)


@dataclass(frozen=True)
class Path:
    """Segments stitched end to end, with checked breakpoints.

    Parameters
    ----------
    segments : sequence of Segment
        Consecutive pieces: each starts where the previous one ended (same
        strain; U continuous within ``tol`` times max(1, |U|)).
    yield_function : YieldFunction
        Used to evaluate plastic pieces.
    ctx : context
        The number context of the segment data.
    tol : float
        Relative tolerance of the continuity check (default 64 ulp of ctx).

    Attributes
    ----------
    breakpoints : ndarray
        Arc length s at the start of each segment, then the total length;
        strictly increasing.

    Tie rule: :meth:`U_at_arc` at a breakpoint uses the later segment.

    Examples
    --------
    >>> from vep_exact import Heaviside, strain_history
    >>> path = strain_history(Heaviside(1.0), [0.0, 2.0, 0.5])
    >>> isinstance(path, Path), [s.kind.value for s in path.segments]
    (True, ['elastic', 'plastic', 'elastic', 'elastic'])
    """

    segments: tuple
    yield_function: object
    ctx: object = FLOAT64
    tol: float = None
    breakpoints: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        segs = tuple(self.segments)
        if not segs:
            raise InvalidParameter("a Path needs at least one segment")
        ctx = self.ctx
        tol = self.tol if self.tol is not None else 64 * float(ctx.eps)
        bps = [ctx.convert(0)]
        for i, s in enumerate(segs):
            if not isinstance(s, Segment):
                raise InvalidParameter(f"segments[{i}]={s!r} is not a Segment")
            if s.length <= 0:
                raise InvalidParameter(f"segments[{i}] has zero length: breakpoints must increase strictly")
            if i:
                p = segs[i - 1]
                scale = max(1.0, abs(float(p.U1)), abs(float(p.eps1)))
                if abs(float(p.eps1 - s.eps0)) > tol * scale:
                    raise InvalidParameter(f"segments[{i}] starts at eps={s.eps0}, not where segments[{i-1}] ends ({p.eps1})")
                if abs(float(p.U1 - s.U0)) > tol * scale:
                    raise InvalidParameter(f"U jumps at joint {i}: {p.U1} -> {s.U0} (U must be continuous)")
            bps.append(bps[-1] + s.length)
        object.__setattr__(self, "segments", segs)
        arr = ctx.array(bps)
        object.__setattr__(self, "breakpoints", arr)

    def __len__(self):
        return len(self.segments)

    @property
    def total_length(self):
        return self.breakpoints[-1]

    def segment_index(self, arc):
        """Index of the segment holding arc length ``arc`` (tie: the later segment)."""
        a = np.asarray(self.ctx.to_float(self.ctx.array(arc)), dtype=float)
        b = np.asarray(self.ctx.to_float(self.breakpoints), dtype=float)
        idx = np.searchsorted(b, a, side="right") - 1
        return np.clip(idx, 0, len(self.segments) - 1)

    def _on_segments(self, arc, value):
        """value(segment, eps) at arc length(s) ``arc``, each point on the segment that holds it."""
        ctx = self.ctx
        arc = ctx.array(arc)
        idx = np.atleast_1d(self.segment_index(arc))
        flat = np.atleast_1d(arc)
        out = ctx.zeros_like(flat)
        for k in np.unique(idx):
            m = idx == k
            seg = self.segments[k]
            out[m] = value(seg, seg.eps0 + seg.direction * (flat[m] - self.breakpoints[k]))
        return out.reshape(np.shape(arc)) if np.ndim(arc) else out[0]

    def U_at_arc(self, arc):
        """Elastic strain at arc length(s) ``arc`` in [0, total_length]."""
        return self._on_segments(arc, lambda seg, eps: seg.U(eps, self.yield_function, self.ctx))

    def strain_at_arc(self, arc):
        """Strain at arc length(s) ``arc`` in [0, total_length]."""
        return self._on_segments(arc, lambda seg, eps: eps)

    def switch_points(self):
        """(eps, U) at every joint between segments (reversals and elastic/plastic switches)."""
        return [(s.eps0, s.U0) for s in self.segments[1:]]
