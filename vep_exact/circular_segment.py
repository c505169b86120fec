"""The circular-segment area (x - sin x)/(2 pi) of the elastic part of G' (paper eq. ``G''integral``).

Along the elastic parts of the periodic cycle U = eps + const, so their share of
the storage integral G' = (2 mu/(pi gamma^2)) int sqrt(gamma^2 - eps^2) dU is the
area of a circular segment: mu (x - sin x)/(2 pi) with x = 4 asin(sqrt(p)),
p = (U_m + U_y)/(2 gamma) (:mod:`vep_exact.cycle_moduli`; for the abrupt
yield function U_m = U_y = U_Y and it is the whole of G').
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["x_minus_sin", "segment_angle"]


def x_minus_sin(x, ctx):
    """x - sin(x) without cancellation (series below x = 1), x >= 0, vectorised."""
    x = ctx.array(x)
    if not ctx.is_mp:
        # float64: a fixed Horner polynomial of 11 terms (1/25! < 1e-25) on the small entries, faster than a
        # series summed to a stopping rule
        out = x - np.sin(x)
        small = x < 1
        if np.any(small):
            xs = x[small]
            y = xs * xs
            acc = np.zeros_like(xs)
            for k in range(11, 0, -1):  # sum_{k>=1} (-1)^(k+1) x^(2k+1)/(2k+1)!
                acc = acc * y + ((-1.0) ** (k + 1)) / math.factorial(2 * k + 1)
            out[small] = acc * xs * y
        return out
    # mp: the series x^3/3! - x^5/5! + ... to the working precision
    small = x < 1
    xs = ctx.where(small, x, 0 * x)
    x2 = xs * xs
    total = ctx.series_sum(xs * x2 / 6, lambda j: -x2 / ((2 * j + 4) * (2 * j + 5)), what="x - sin x")
    return ctx.where(small, total, x - ctx.sin(ctx.where(small, 1 + 0 * x, x)))


def segment_angle(p, q, ctx):
    """x = 4 asin(sqrt(p)) with q = 1 - p given separately (no cancellation near p = 1)."""
    return 4 * ctx.atan2(ctx.sqrt(p), ctx.sqrt(q))
