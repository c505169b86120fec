"""Float64 sweeps of many amplitudes: G', G'' through a verified Chebyshev interpolant in log amplitude.

For one material the first-harmonic moduli of :mod:`vep_exact.cycle_moduli` are
smooth functions of the amplitude.  With u = log((gamma - U_y)/U_Y) on the
plastic amplitudes (gamma <= U_y is an elastic cycle: G' = mu, G'' = eta omega
exactly, no interpolation) the three quantities

    q1 = log((G'/mu) / m1(x)),   q2 = log((G''_ep/mu) / m2(x)),   q3 = s_m/(1 + x),
    x = e^u = (gamma - U_y)/U_Y,  m1 = (1 + x)^(-3/2),  m2 = x^p/(1 + x^(p+1)),
    s_m = log((U_Y - U_m)/(U_Y - U_y))      (the cycle amplitude of eq. (C)),

are analytic in u and tend to constants at both ends: G' ~ mu at small and
~ (U_Y/gamma)^(3/2) at large amplitude, G''_ep ~ x^p at small amplitude
(p = n for the power law, 1 for Linear with U_y = 0, 2 for Linear with
U_y > 0 and for Sin2: ``yf.small_amplitude_exponent()``) and ~ 1/x at large.  The models m1, m2 are evaluated
from gamma itself with the power function (no rounding of u enters), so
the interpolated q1, q2 = O(1) carry the *relative* values of G', G''.  A sweep then needs the exact computation only at the
points of pieces covering [u_min, u_max]:

* each piece (width <= 1 in u) gets the exact values at 16 Chebyshev points
  (first kind) and at 4 check points that the fit does not use;
* it is accepted when its Chebyshev series reproduces the check points to
  2e-14 in q1, q2 (relative error of G', G'') and 1e-14 relative in q3, and
  its last two coefficients are below that level -- or, where the exact
  values themselves are noisier, to twice their own error estimate and
  4 (p + 2) ulp (a steep power law's G'' moves by p ulp per ulp of U_m:
  conditioning); otherwise it is halved;
* a piece narrower than 1e-4 in u, or holding fewer amplitudes than two fits cost, or one with a non-positive or non-finite
  value (G'' underflowing at tiny amplitudes of a steep power law), is not
  interpolated: its amplitudes get the exact computation; so are the pieces
  left when the exact evaluations would exceed max(4000, N/4).

Each interpolated value carries as error estimate the exact path's estimate
(largest over the piece's points, relative) plus twice the largest check-point
deviation of its piece plus 4 ulp.  Cost: a few hundred exact evaluations
per sweep, then ~16 operations per amplitude and quantity; worth it from a
few thousand amplitudes on (``cycle_moduli.moduli(method="auto")`` uses it for
float64 sweeps of at least :data:`AUTO_MIN` amplitudes; ``method="direct"``
never does).
"""

from __future__ import annotations

import hashlib
import math

import numpy as np

from .cache import BoundedStore

from .chebyshev import chebyshev_points, clenshaw
from .context import FLOAT64

__all__ = ["interpolated_moduli", "AUTO_MIN", "NODES"]

NODES = 16
AUTO_MIN = 2000
MAX_WIDTH = 1.0
MIN_WIDTH = 1e-4
TOL_LOG = 2e-14
TOL_Q3 = 1e-14
# check points in [-1, 1], none of them a Chebyshev point of NODES
CHECK_T = np.array([-0.8137, -0.3091, 0.2718, 0.7071])
#: counts of the last call (pieces, fallback pieces, exact evaluations, directly computed amplitudes)
LAST_STATS = {}

#: fitted pieces per (yield function, amplitudes), kept across calls (:mod:`vep_exact.cache`): the same sweep of
#: the same material is fitted once
_FITS = BoundedStore("amplitude_interpolant.fits", 16)

_CHEB_T, _table = chebyshev_points(NODES, FLOAT64)
_DCT = _table * (2.0 / NODES)


def _clenshaw(C, t):
    """sum_k C[..., k] T_k(t) with C[..., 0] the full a_0 (the series is a_0/2 + ...)."""
    return clenshaw([0.5 * C[..., 0]] + [C[..., k] for k in range(1, C.shape[-1])], t)


def _models(gam, U_Y, U_y, p):
    """x, m1, m2 and log m2; ``m2`` is 0 where x^p/(1 + x^(p+1)) leaves the normal float64 range."""
    x = (gam - U_y) / U_Y
    with np.errstate(all="ignore"):
        m1 = np.power(1 + x, -1.5)
        small = x <= 1
        xs = np.where(small, x, 1.0)
        xl = np.where(small, 1.0, x)
        # x <= 1: x^p/(1 + x^(p+1)); x > 1: (1/x)/(1 + x^-(p+1))
        m2 = np.where(small, np.power(xs, p) / (1 + np.power(xs, p + 1)), 1 / (xl * (1 + np.power(xl, -p - 1))))
        lx = np.log(x)
        logm2 = np.where(small, p * lx - np.log1p(np.exp((p + 1) * np.minimum(lx, 0.0))),
                         -lx - np.log1p(np.exp(-(p + 1) * np.maximum(lx, 0.0))))
    normal = np.isfinite(m2) & (m2 >= 1e-300)
    return x, m1, np.where(normal, m2, 0.0), logm2


def _log_ratio2(g2, m2, logm2):
    """q2 = log(g2/m2): by the power-function model (~1 ulp) where it is a normal number, else from log m2
    (error ~ eps |log G''|, below the (p + 2) eps that conditioning costs a steep power law there)."""
    with np.errstate(all="ignore"):
        return np.where(m2 > 0, np.log(g2 / np.where(m2 > 0, m2, 1.0)), np.log(g2) - logm2)


def _G2(q2, m2, logm2):
    with np.errstate(all="ignore"):
        return np.where(m2 > 0, np.exp(q2) * m2, np.exp(q2 + logm2))


def _quantities(exact, gam, U_Y, U_y, p):
    g1, g2, (e1, e2), Um, sm = exact(gam)
    g1 = np.asarray(g1, dtype=float)
    g2 = np.asarray(g2, dtype=float)
    sm = np.asarray(sm, dtype=float)
    x, m1, m2, logm2 = _models(gam, U_Y, U_y, p)
    with np.errstate(all="ignore"):
        q = np.stack([np.log(g1 / m1), _log_ratio2(g2, m2, logm2), sm / (1 + x)])
        r1 = np.asarray(e1, dtype=float) / g1
        r2 = np.where(g2 > 0, np.asarray(e2, dtype=float) / g2, 0.0)
    return q, np.maximum(r1, r2), g2 == 0


def _fit(u, N, exact, U_Y, U_y, p):
    """The accepted pieces [(left, right, coefficients (3, NODES), relative error, G''-zero)] over the
    log amplitudes ``u`` of a sweep of N amplitudes, and the counts of the fit."""
    lo, hi = float(u.min()), float(u.max())
    n0 = max(1, int(math.ceil((hi - lo) / MAX_WIDTH)))
    bounds = lo + (hi - lo) * np.arange(n0 + 1) / n0
    todo = [(float(bounds[i]), float(bounds[i + 1])) for i in range(n0)] if hi > lo else []
    accepted = []   # (left, right, coefficients (3, NODES), relative error)
    fallback = []   # (left, right): exact computation of the amplitudes inside
    n_exact = 0
    budget = max(4000, N // 4)  # exact evaluations the interpolant may spend before it gives up splitting
    u_sorted = np.sort(u)
    per_piece = NODES + len(CHECK_T)

    def count(l, r):
        return int(np.searchsorted(u_sorted, r, side="right") - np.searchsorted(u_sorted, l, side="left"))

    def split_or_fallback(l, r, nxt):
        # halve a failed piece unless computing its own amplitudes exactly is cheaper than refitting it
        if r - l < 2 * MIN_WIDTH or count(l, r) <= 2 * per_piece:
            fallback.append((l, r))
        else:
            m = (l + r) / 2
            nxt.extend([(l, m), (m, r)])

    todo = [pc for pc in todo if count(*pc) > 0]  # pieces without amplitudes are never fitted
    while todo:
        if n_exact + len(todo) * per_piece > budget:
            fallback.extend(todo)
            break
        t_all = np.concatenate([_CHEB_T, CHECK_T])
        n_exact += len(todo) * len(t_all)
        us = np.concatenate([(l + r) / 2 + (r - l) / 2 * t_all for (l, r) in todo])
        q, rel, zero2 = _quantities(exact, U_y + U_Y * np.exp(us), U_Y, U_y, p)
        q = q.reshape(3, len(todo), len(t_all))
        rel = rel.reshape(len(todo), len(t_all))
        zero2 = zero2.reshape(len(todo), len(t_all))
        nxt = []
        for i, (l, r) in enumerate(todo):
            qi = q[:, i, :].copy()
            g2_zero = bool(np.all(zero2[i]))
            if g2_zero:
                # G'' below the float64 range at every point (small amplitudes of a steep power law; it
                # increases with gamma there): G'' = 0 on the piece, interpolate G' and s_m only
                qi[1] = 0.0
            if not np.all(np.isfinite(qi)):
                split_or_fallback(l, r, nxt)
                continue
            C = qi[:, :NODES] @ _DCT.T  # (3, NODES)
            check = _clenshaw(C, np.broadcast_to(CHECK_T, (3, len(CHECK_T))).T).T  # (3, checks)
            dev = np.abs(check - qi[:, NODES:])
            tail = np.abs(C[:, -2:]).max(axis=1)
            scale3 = max(1.0, float(np.abs(qi[2]).max()))
            # the exact values carry their own rounding noise: twice their estimate, and (p + 2) ulp for a
            # steep power law, whose G'' and U_m move by p ulp per ulp of U (conditioning, not error)
            tol = max(TOL_LOG, 2 * float(rel[i].max()), 4 * (p + 2) * 2.0 ** -52)
            ok = (dev[0].max() <= tol and dev[1].max() <= tol and dev[2].max() <= max(TOL_Q3, tol) * scale3
                  and tail[0] <= tol and tail[1] <= tol and tail[2] <= max(TOL_Q3, tol) * scale3)
            if ok:
                err = float(rel[i].max()) + 2 * float(max(dev[0].max(), dev[1].max())) + 4 * 2.0 ** -52
                accepted.append((l, r, C, err, g2_zero))
            else:
                split_or_fallback(l, r, nxt)
        todo = [pc for pc in nxt if count(*pc) > 0]
    stats = {"pieces": len(accepted), "fallback_pieces": len(fallback), "exact_points": n_exact}
    accepted.sort(key=lambda pc: pc[0])
    return accepted, stats


def interpolated_moduli(yf, g, exact):
    """(G'/mu, G''_ep/mu, (abs. errors), U_m, s_m) for float64 amplitudes ``g`` (1-d), as ``exact`` would.

    ``exact(g)`` is the exact float64 computation with the same return values
    (``cycle_moduli._chunked_moduli`` bound to the yield function).

    Examples
    --------
    Amplitudes below U_y stay elastic: G' = mu, no plastic loss, U_m = gamma,
    without a call of ``exact``:

    >>> from vep_exact import Linear
    >>> g1, g2, errors, U_m, s_m = interpolated_moduli(Linear(1.0, 0.5), [0.1, 0.4], exact=None)
    >>> g1.tolist(), g2.tolist(), U_m.tolist()
    ([1.0, 1.0], [0.0, 0.0], [0.1, 0.4])
    """
    g = np.asarray(g, dtype=float)
    U_Y = float(yf.U_Y)
    U_y = float(getattr(yf, "U_y", 0.0))
    a = U_Y - U_y
    p = yf.small_amplitude_exponent()
    N = len(g)
    g1 = np.ones(N)
    g2 = np.zeros(N)
    e1 = np.zeros(N)
    e2 = np.zeros(N)
    Um = g.copy()
    sm = np.zeros(N)
    plastic = g > U_y
    if not np.any(plastic):
        return g1, g2, (e1, e2), Um, sm
    gp = g[plastic]
    with np.errstate(divide="ignore"):
        u = np.log((gp - U_y) / U_Y)
    # everything the fit depends on: the yield function, the amplitudes, and the rules of this module
    settings = (NODES, MAX_WIDTH, MIN_WIDTH, TOL_LOG, TOL_Q3, _quantities)
    key = (yf, hashlib.blake2b(np.ascontiguousarray(gp).tobytes(), digest_size=16).hexdigest(), N, settings)
    fitted = []

    def fit():
        fitted.append(True)
        return _fit(u, N, exact, U_Y, U_y, p)

    accepted, stats = _FITS.get(key, fit)
    stats = dict(stats, cached=not fitted)   # cached: the pieces of an earlier call, no exact evaluation now
    # evaluate: amplitudes in accepted pieces by their series, the rest exactly
    out = np.zeros((3, len(gp)))
    relerr = np.zeros(len(gp))
    done = np.zeros(len(gp), dtype=bool)
    zero_piece = np.zeros(len(gp), dtype=bool)
    if accepted:
        lefts = np.array([pc[0] for pc in accepted])
        rights = np.array([pc[1] for pc in accepted])
        idx = np.clip(np.searchsorted(lefts, u, side="right") - 1, 0, len(accepted) - 1)
        inside = (u >= lefts[idx]) & (u <= rights[idx])
        if np.any(inside):
            ii = idx[inside]
            uu = u[inside]
            t = (2 * uu - (lefts[ii] + rights[ii])) / (rights[ii] - lefts[ii])
            table = np.stack([pc[2] for pc in accepted])  # (P, 3, NODES)
            for k in range(3):
                out[k, inside] = _clenshaw(table[ii, k, :], t)
            relerr[inside] = np.array([pc[3] for pc in accepted])[ii]
            zero_piece[inside] = np.array([pc[4] for pc in accepted])[ii]
            done[inside] = True
    x, m1, m2, logm2 = _models(gp, U_Y, U_y, p)
    G1 = np.exp(out[0]) * m1
    G2 = np.where(zero_piece, 0.0, _G2(out[1], m2, logm2))
    s_m = out[2] * (1 + x)
    E1 = relerr * G1
    E2 = np.where(zero_piece, np.finfo(float).tiny, relerr * G2)
    stats["direct_amplitudes"] = int((~done).sum())
    LAST_STATS.clear()
    LAST_STATS.update(stats)
    if not np.all(done):
        rest = ~done
        r1, r2, (re1, re2), rUm, rsm = exact(gp[rest])
        G1[rest] = np.asarray(r1, dtype=float)
        G2[rest] = np.asarray(r2, dtype=float)
        s_m[rest] = np.asarray(rsm, dtype=float)
        E1[rest] = np.asarray(re1, dtype=float)
        E2[rest] = np.asarray(re2, dtype=float)
    g1[plastic] = G1
    g2[plastic] = G2
    e1[plastic] = E1
    e2[plastic] = E2
    sm[plastic] = s_m
    Um[plastic] = U_y - a * np.expm1(s_m)
    return g1, g2, (e1, e2), Um, sm
