"""Uncertainties of a sweep fit: the covariance of the parameters and the information criteria.

The covariance of the internal coordinates is (J^T J)^-1 s^2 with
s^2 = RSS/(N - p) (N residuals of non-zero weight, p free parameters); it is
mapped to natural units by the delta method, cov = T cov_z T^T, T the
Jacobian of the natural parameters with respect to the internal ones (a
ratio parameter, U_y = q U_Y, has the cross term dU_y/dlog U_Y = U_y).
AIC = N ln(RSS/N) + 2p and BIC = N ln(RSS/N) + p ln N.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidParameter

__all__ = ["Uncertainty", "uncertainty"]


class Uncertainty:
    """rss, covariance (natural units, order of ``free``), stderr (0 for a fixed parameter, inf where the
    Jacobian is rank deficient), at_bound, aic and bic of a solution."""

    def __init__(self, rss, covariance, stderr, at_bound, aic, bic):
        self.rss, self.covariance, self.stderr = rss, covariance, stderr
        self.at_bound, self.aic, self.bic = at_bound, aic, bic


def at_bound(free, z, lo, hi):
    """The free parameters whose internal coordinate sits on a bound."""
    return tuple(k for k, v, a, b in zip(free, z, lo, hi) if (np.isfinite(a) and abs(v - a) < 1e-9 * max(1, abs(a)))
                 or (np.isfinite(b) and abs(v - b) < 1e-9 * max(1, abs(b))))


def _natural_covariance(J, s2, p, free, coords):
    k_free = len(free)
    JTJ = J.T @ J
    try:
        if np.linalg.matrix_rank(JTJ) < k_free:
            raise np.linalg.LinAlgError
        cov_int = np.linalg.inv(JTJ) * s2
    except np.linalg.LinAlgError:
        cov_int = np.full((k_free, k_free), np.inf)
    return natural_covariance(cov_int, p, free, coords)


def natural_covariance(cov_int, p, free, coords):
    """The covariance of the internal coordinates mapped to natural units: T cov_int T^T (delta method)."""
    k_free = len(free)
    T = np.diag([coords[k].derivative(p, k) for k in free])
    for i, k in enumerate(free):
        ref = coords[k].relative_to
        if ref in free:
            T[i, free.index(ref)] = p[k]  # d(q ref)/d(log ref) = q ref
    with np.errstate(invalid="ignore"):
        return T @ cov_int @ T.T if np.all(np.isfinite(cov_int)) else np.full((k_free, k_free), np.inf)


def uncertainty(problem, z, J, p, r, W, names):
    """The :class:`Uncertainty` of the solution z (Jacobian J, parameters p, weighted residuals r)."""
    free = problem.free
    rss = float(r @ r)
    N = int(np.count_nonzero(W))  # residuals that carry information (zero weights do not count)
    k_free = len(free)
    if N <= k_free:
        raise InvalidParameter(f"{N} residuals with non-zero weight: too few for {k_free} free parameters")
    s2 = rss / (N - k_free)
    at_bound_ = at_bound(free, z, problem.lo, problem.hi)
    cov = _natural_covariance(J, s2, p, free, problem.coords) if k_free else np.zeros((0, 0))
    stderr = {k: 0.0 for k in names}
    for i, k in enumerate(free):
        v = cov[i, i]
        stderr[k] = float(math.sqrt(v)) if np.isfinite(v) and v >= 0 else math.inf
    logterm = N * math.log(rss / N) if rss > 0 else -math.inf
    return Uncertainty(rss, cov, stderr, at_bound_, logterm + 2 * k_free, logterm + k_free * math.log(N))
