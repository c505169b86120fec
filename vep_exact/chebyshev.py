"""Chebyshev series on [-1, 1]: first-kind points, coefficients by the discrete cosine transform, Clenshaw.

Shared by the per-material tables of :mod:`vep_exact.families.power_strain` and the sweep interpolant of
:mod:`vep_exact.amplitude_interpolant`.  Convention: f ~ a_0/2 + sum_{k>=1} a_k T_k, the coefficients
of :func:`dct_coefficients` carry the full a_0; :func:`clenshaw` takes a list whose first entry is
already halved.  Works on float64 arrays and on numpy object arrays of mpf (mp contexts: the DCT runs
in fixed point on Python integers).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["chebyshev_points", "dct_coefficients", "clenshaw", "clenshaw_scalar"]


@lru_cache(maxsize=64)
def chebyshev_points(N, ctx):
    """First-kind Chebyshev points cos(pi (j + 1/2)/N), j = 0..N-1, and the DCT table (cached).

    mp: the table in fixed point, Python integers scaled by 2^(prec + 20) (an integer dot product
    is ~20x faster than one of mpf numbers)."""
    if not ctx.is_mp:
        # cos(pi k (2j+1)/(2N)) through the index k (2j+1) mod 4N: no rounding of a large angle
        cosines = np.cos(np.pi * np.arange(4 * N) / (2 * N))
        j = np.arange(N)
        t = cosines[2 * j + 1]
        table = cosines[(np.arange(N)[:, None] * (2 * j + 1)[None, :]) % (4 * N)]
        return t, table
    from mpmath.libmp import to_fixed

    m = ctx.mp
    P = m.prec + 20
    four_n = 4 * N
    cosines = [m.cos(m.pi * q / (2 * N)) for q in range(four_n)]  # cos(pi q / 2N): 4N values
    fixed = [to_fixed(c._mpf_, P) for c in cosines]
    t = np.array([cosines[2 * j + 1] for j in range(N)], dtype=object)  # cos(pi (2j+1)/(2N))
    table = np.empty((N, N), dtype=object)
    for k in range(N):
        for j in range(N):
            table[k, j] = fixed[(k * (2 * j + 1)) % four_n]
    return t, (table, P)


def dct_coefficients(values, table, ctx):
    """a_k = (2/N) sum_j f(t_j) T_k(t_j): f ~ a_0/2 + sum_{k>=1} a_k T_k."""
    N = len(values)
    if not ctx.is_mp:
        return table @ values * (2.0 / N)
    from mpmath.libmp import to_fixed

    m = ctx.mp
    table, P = table
    big = max(abs(v) for v in values)
    if not big:
        return ctx.zeros_like(values)
    E = int(m.floor(m.log(big, 2))) + 1
    ints = np.array([to_fixed(m.ldexp(v, -E)._mpf_, P) for v in values], dtype=object)
    sums = table.dot(ints)
    return np.array([m.ldexp(m.mpf(int(r)), E - 2 * P + 1) / N for r in sums], dtype=object)


def clenshaw(coefs, t):
    """sum_k coefs[k] T_k(t) (coefs[0] already halved), vectorised; coefs: list (one series) or 2-d table rows."""
    b1 = 0 * t
    b2 = 0 * t
    two_t = 2 * t
    for c in reversed(coefs[1:]):
        b1, b2 = two_t * b1 - b2 + c, b1
    return t * b1 - b2 + coefs[0]


def clenshaw_scalar(coefs, t):
    """:func:`clenshaw` at one point, on Python floats: the same operations in the same order (so the same
    float64 result), for a handful of points, where numpy's cost per call exceeds the arithmetic."""
    b1 = b2 = 0.0
    two_t = 2 * t
    for c in reversed(coefs[1:]):
        b1, b2 = two_t * b1 - b2 + c, b1
    return t * b1 - b2 + coefs[0]
