"""The stitching engine: a strain history given by its turning points -> segments -> U anywhere.

A strain history is a list of turning points ``eps_0, eps_1, ...`` with
alternating direction (``eps_1 - eps_0``, ``eps_2 - eps_1``, ... alternate in
sign and none is zero).  Each monotone leg from (eps_a, U_a) in direction d is
the chain (paper eq. ``eq-evol-u-smooth``, H(U epsdot) selecting the branch):

1. elastic unloading while d*U < 0, until U = 0 (strain eps_a - U_a);
2. elastic loading while 0 <= d*U < U_y, up to d*U = U_y;
3. plastic loading from d*U = max(d*U, U_y), closed form ``yield_function.loading``.

The switch points are exact: U = 0 is reached after the strain |U_a|, and U_y
after the strain U_y - d*U.  An elastic piece shorter than the rounding of the
strain (e.g. U_y/U_Y = 1e-20 in float64) is left out, and the next piece
starts where it would have started (see :func:`leg_segments`).  A Heaviside
material (U_y = U_Y) stays at U_Y on its plastic piece.  A state prepared
above U_Y with a non-clipped yield function (h > 1, e.g. Linear, PowerLaw)
relaxes on its plastic piece back towards U_Y (the loading closed forms cover
it).

>>> from vep_exact.families import Heaviside
>>> p = strain_history(Heaviside(1.0), [0.0, 2.0, -0.5])
>>> [(s.kind.value, float(s.eps0), float(s.U0)) for s in p.segments]
[('elastic', 0.0, 0.0), ('plastic', 1.0, 1.0), ('elastic', 2.0, 1.0), ('elastic', 1.0, 0.0), ('plastic', -0.0, -1.0)]
>>> float(evaluate(p, -0.25, leg=1))
-1.0
"""

from __future__ import annotations

import numpy as np

from .context import as_context
from .errors import InvalidParameter, check_real, check_size
from .segments import ELASTIC, PLASTIC, Path, Segment

__all__ = ["strain_history", "leg_segments", "evaluate", "turning_states", "half_cycle_map"]


def _yf(obj):
    from .material import Material
    from .families import YieldFunction

    if isinstance(obj, Material):
        return obj.yield_function
    if isinstance(obj, YieldFunction):
        return obj
    raise InvalidParameter(f"{obj!r} must be a Material or a YieldFunction")


def leg_segments(yield_function, eps_a, U_a, eps_b, ctx):
    """Segments of one monotone leg from (eps_a, U_a) to eps_b (eps_b != eps_a), scalars of ``ctx``.

    Returns a list of :class:`Segment` (elastic unloading, elastic loading,
    plastic loading; empty pieces are left out).

    An elastic piece whose strain length rounds to zero in ``ctx`` (U_y, or the
    |U_a| left to unload, below the rounding of the strain: U_y/U_Y = 1e-20 in
    float64) is left out too, and the next piece starts where it would have
    started: both closed forms cover it (elastic is dU = d eps; the plastic
    piece's ``loading`` goes elastically up to U_y first), so no piece has
    zero length and U is continuous at every joint (equal end and start
    values).

    Examples
    --------
    >>> from vep_exact import Heaviside
    >>> from vep_exact.context import FLOAT64
    >>> segs = leg_segments(Heaviside(1.0), 0.0, 0.0, 2.0, FLOAT64)
    >>> [(s.kind.value, float(s.eps1), float(s.U1)) for s in segs]
    [('elastic', 1.0, 1.0), ('plastic', 2.0, 1.0)]
    """
    yf = yield_function
    d = 1 if eps_b > eps_a else -1
    if eps_b == eps_a:
        raise InvalidParameter("a strain leg must have non-zero length")
    Uy = yf.U_y_in(ctx)
    segs = []
    e0, U0 = eps_a, U_a  # start of the next piece
    zero = 0 * U_a
    if d * U_a < 0:  # 1. elastic unloading to U = 0
        e_sw = e0 - U0
        if d * (eps_b - e_sw) <= 0:
            return [Segment(ELASTIC, d, e0, U0, eps_b, U0 + (eps_b - e0))]
        if d * (e_sw - e0) > 0:
            segs.append(Segment(ELASTIC, d, e0, U0, e_sw, zero))
            e0, U0 = e_sw, zero
    if d * U0 < Uy:  # 2. elastic loading up to U_y (from U0, or from U_a when piece 1 was left out)
        e_sw = e0 + d * (Uy - d * U0)
        if d * (eps_b - e_sw) <= 0:
            segs.append(Segment(ELASTIC, d, e0, U0, eps_b, U0 + (eps_b - e0)))
            return segs
        if d * (e_sw - e0) > 0:
            segs.append(Segment(ELASTIC, d, e0, U0, e_sw, d * Uy))
            e0, U0 = e_sw, d * Uy
    # 3. plastic loading (from d*U0 = U_y, or just below it when piece 2 was left out)
    U_end = d * yf.loading(d * U0, d * (eps_b - e0), ctx)
    segs.append(Segment(PLASTIC, d, e0, U0, eps_b, U_end))
    return segs


def strain_history(yield_function, turning_points, U0=0, ctx=None, *, dps=None) -> Path:
    """Stitch the segments of the strain history through ``turning_points`` from state U0.

    Parameters
    ----------
    yield_function : YieldFunction or Material
    turning_points : sequence of reals
        eps_0 (start), eps_1, ...: at least two values; successive legs must
        alternate in direction and have non-zero length.
    U0 : real
        Elastic strain at eps_0.
    ctx, dps : number context (default float64) or digits.

    Returns
    -------
    Path
        With segments whose breakpoints include every reversal and every
        elastic/plastic switch.

    Raises
    ------
    InvalidParameter
        No leg (fewer than two points), a zero-length leg, two successive legs
        in the same direction, a non-finite value.

    Examples
    --------
    Abrupt yielding at U_Y = 1: elastic to eps = 1, plastic to 2, then an
    elastic unloading of 1.5 ends at U = 1 - 1.5:

    >>> from vep_exact import Heaviside
    >>> path = strain_history(Heaviside(1.0), [0.0, 2.0, 0.5])
    >>> [float(u) for u in turning_states(path)]
    [0.0, 1.0, -0.5]
    """
    yf = _yf(yield_function)
    ctx = as_context(ctx, dps)
    if not isinstance(turning_points, (str, bytes)) and hasattr(turning_points, "__len__"):
        check_size("turning_points", turning_points)        # refused before any work, the limit named
    pts = list(turning_points) if not isinstance(turning_points, (str, bytes)) else None
    if pts is None or len(pts) < 2:
        raise InvalidParameter("turning_points must hold at least two strains (a start and one turning point)")
    for i, p in enumerate(pts):
        check_real(f"turning_points[{i}]", p)
    pts = [ctx.convert(p) for p in pts]
    check_real("U0", U0)
    U = ctx.convert(U0)  # the value itself, not its float (mp states keep all digits)
    prev_dir = 0
    segs = []
    for i in range(1, len(pts)):
        step = pts[i] - pts[i - 1]
        if step == 0:
            raise InvalidParameter(f"turning_points[{i}] equals turning_points[{i-1}]: a leg must have non-zero length")
        d = 1 if step > 0 else -1
        if d == prev_dir:
            raise InvalidParameter(
                f"turning_points must alternate in direction: legs {i-1} and {i} both go {'up' if d > 0 else 'down'}")
        prev_dir = d
        leg = leg_segments(yf, pts[i - 1], U, pts[i], ctx)
        segs.extend(leg)
        U = leg[-1].U1
    path = Path(tuple(segs), yf, ctx)
    object.__setattr__(path, "turning_points", tuple(pts))
    return path


def turning_states(path):
    """U at each turning point of a Path built by :func:`strain_history` (start included).

    Examples
    --------
    >>> from vep_exact import Heaviside
    >>> [float(u) for u in turning_states(strain_history(Heaviside(1.0), [0.0, 3.0, 1.0]))]
    [0.0, 1.0, -1.0]
    """
    out = [path.segments[0].U0]
    for a, b in zip(path.segments[:-1], path.segments[1:]):
        if a.direction != b.direction:
            out.append(a.U1)
    out.append(path.segments[-1].U1)
    return out


def evaluate(path, eps, leg=0):
    """U at strain(s) ``eps`` on leg number ``leg`` (0-based) of a Path from :func:`strain_history`.

    ``eps`` must lie between the leg's end points.  Tie rule at a switch: the
    later segment (U is continuous there).

    Examples
    --------
    >>> from vep_exact import Heaviside
    >>> path = strain_history(Heaviside(1.0), [0.0, 2.0, 0.5])
    >>> float(evaluate(path, 1.5, leg=1))                 # U = 1 - (2 - 1.5) on the way back
    0.5
    """
    tp = getattr(path, "turning_points", None)
    if tp is None:
        raise InvalidParameter("evaluate needs a Path built by strain_history")
    if not 0 <= leg < len(tp) - 1:
        raise InvalidParameter(f"leg={leg} must be in 0..{len(tp) - 2}")
    ctx = path.ctx
    a, b = tp[leg], tp[leg + 1]
    d = 1 if b > a else -1
    e = ctx.array(eps)
    lo, hi = (a, b) if d > 0 else (b, a)
    ef = np.atleast_1d(e)
    if np.any([(x < lo) or (x > hi) for x in ef]):
        raise InvalidParameter(f"eps must lie on leg {leg}, between {a} and {b}")
    arc0 = path.breakpoints[0] + sum(abs(tp[i + 1] - tp[i]) for i in range(leg))
    return path.U_at_arc(arc0 + d * (e - a))


def half_cycle_map(yield_function, gamma, U_start, ctx):
    """U at eps = +gamma after the up-leg from (eps = -gamma, U_start): the map whose fixed point is -U_m.

    (An equation of the cycle: the periodic state solves half_cycle_map(-U_m) = U_m.)

    Examples
    --------
    Abrupt yielding, gamma = 2: from U = -1 at eps = -2 the up-leg unloads
    elastically to U = 1 at eps = 0, then flows at U_Y: -U_m = -1 is the fixed point.

    >>> from vep_exact import Heaviside
    >>> from vep_exact.context import FLOAT64
    >>> float(half_cycle_map(Heaviside(1.0), 2.0, -1.0, FLOAT64))
    1.0
    """
    ctx = as_context(ctx)
    g = ctx.convert(gamma)
    return strain_history(yield_function, [-g, g], U0=U_start, ctx=ctx).segments[-1].U1
