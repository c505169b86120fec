"""Float64 sweeps of the abrupt yield function at the cost of its raw closed form.

For h = H(|U| - U_Y) (paper eq. ``eq:hHeaviside``) the moduli of the periodic cycle are closed
forms of r = U_Y/gamma and q = 1 - r = (gamma - U_Y)/gamma (eq. ``G''integral``, corrected):

    G'/mu = (x - sin x)/(2 pi),  x = 4 asin(sqrt(r)),    G''_ep/mu = (4/pi) r q     (gamma > U_Y),

and G' = mu, G'' = eta omega below.  Written stable in float64 with one arcsine and one sine per
amplitude, as the raw formula: with a = 4 asin(sqrt(min(r, q))) and d = a - sin a (its Horner
series below a = 1, where the difference cancels),

    G'/mu = d/(2 pi)          for r <= 1/2   (x = a),
    G'/mu = 1 - d/(2 pi)      for r > 1/2    (x = 2 pi - a: asin(sqrt r) = pi/2 - asin(sqrt q)),

so neither the arcsine near 1 nor x - sin x near 0 loses digits.  The error estimate is that of
:func:`vep_exact.cycle_moduli.moduli` (32 ulp of each value; at least 4 of its ulps where a value
is subnormal).  Measured against the raw numpy closed form on 10^6 amplitudes in
docs/performance.md (bench/bench_error_vs_time.py).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["heaviside_sweep"]

EPS = float(np.finfo(float).eps)
_TINY_SAFE = float(np.finfo(float).tiny) * 2.0 ** 54   # above it, 32 ulp >= 4 spacings of any value
# sum_{k>=1} (-1)^(k+1) a^(2k+1)/(2k+1)!, a < 1: 8 terms (the first left out, a^19/19!, is below
# 6/19! = 5e-17 of a^3/6), highest first
_COEF = [((-1.0) ** (k + 1)) / math.factorial(2 * k + 1) for k in range(8, 0, -1)]


def _a_minus_sin(a):
    """a - sin a for a >= 0 (NaN passes through), the series on the entries below 1."""
    d = a - np.sin(a)
    small = np.flatnonzero(a < 1)
    if small.size:
        xs = a[small]
        y = xs * xs
        acc = np.full_like(xs, _COEF[0])
        for c in _COEF[1:]:
            acc *= y
            acc += c
        d[small] = acc * xs * y
    return d


def heaviside_sweep(UY, mu, eta, om, g):
    """(storage, loss, error, U_m, storage_error, loss_error) of the abrupt yield function at saturation yield
    ``UY`` (float), for the float64 amplitudes ``g`` (1-d, finite, > 0, gamma/U_Y in the float64 range)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        r = UY / g
        q = g - UY                         # exact near gamma = U_Y (Sterbenz)
        q /= g
        a = np.minimum(r, q)
        np.sqrt(a, out=a)
        np.arcsin(a, out=a)
        a *= 4
        g1 = _a_minus_sin(a)
        g1 *= 1 / (2 * math.pi)
        np.subtract(1.0, g1, out=g1, where=r > 0.5)
        np.copyto(g1, 1.0, where=q <= 0)   # gamma <= U_Y: elastic cycle, G' = mu
        g2 = r                             # (4/pi) r q, 0 where elastic (q <= 0)
        g2 *= q
        np.maximum(g2, 0.0, out=g2)
        g2 *= 4 / math.pi
    storage = g1 if mu == 1.0 else g1 * mu
    loss = g2 if mu == 1.0 else g2 * mu
    if eta * om != 0:
        loss += eta * om
    # both values are >= 0: 32 ulp of each, at least 4 spacings where a value is subnormal
    e1 = storage * (32 * EPS)
    e2 = loss * (32 * EPS)
    if storage.size and not float(storage.min()) > _TINY_SAFE:
        e1 = np.maximum(e1, 4 * np.spacing(storage))
    if loss.size and not float(loss.min()) > _TINY_SAFE:
        e2 = np.maximum(e2, 4 * np.spacing(loss))
    err = np.maximum(e1, e2)
    Um = np.minimum(g, UY)
    return storage, loss, err, Um, e1, e2
