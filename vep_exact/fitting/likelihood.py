"""The likelihood of a least-squares fit with one unknown noise level per data set, and its curvature.

A fit problem (the sweep fit's :class:`~.solve.Problem`, or any object with the same interface:
``free``, ``lo``, ``hi``, ``resid(z)``, ``jac(z)``, ``to_params(z)``, ``to_internal(p)`` and
optionally ``blocks``) returns weighted residuals r(z); ``blocks`` is the list of (start, stop)
index ranges of r, one per data set with its own noise level (a sweep: the G' rows and the G''
rows).  A problem without ``blocks`` is one block.

With Gaussian residuals of unknown variance s_b^2 in block b (n_b residuals), the log likelihood
maximised over each s_b^2 (s_b^2 = RSS_b / n_b) is, up to a constant,

    -2 log L(z) = sum_b n_b log RSS_b(z),          RSS_b = sum_{i in b} r_i(z)^2,

the objective of the profile likelihood (:mod:`.profile`).  Integrating each s_b^2 out against a
Jeffreys prior 1/s_b^2 instead gives -2 log p(data | z) = sum_b n_b log RSS_b(z) + const as
well (:mod:`.bayes`).  n_b counts the residuals of the block that are not identically zero (a
residual of zero weight carries no information): those non-zero at the optimum or at a point near it.

The Fisher information in the internal coordinates is I = sum_b (n_b / RSS_b) J_b^T J_b (J_b the
rows of the Jacobian in block b); its inverse is the asymptotic covariance, the step scale of the
profile search and of the walkers of the posterior.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidParameter

__all__ = ["Likelihood"]


class Likelihood:
    """-2 log L of a fit problem with the noise variance of each block profiled out.

    Parameters
    ----------
    problem : fit problem (see the module docstring)
    z : array
        The least-squares optimum in the internal coordinates.

    Attributes
    ----------
    blocks : list of (start, stop)
    counts : ndarray
        n_b, residuals of each block that are not identically zero (non-zero at the optimum or near it).
    r_hat : ndarray
        The residuals at the optimum.
    value : float
        -2 log L at the optimum (sum_b n_b log RSS_b).

    Examples
    --------
    A straight line through 4 points, one block: -2 log L = n log RSS.

    >>> import numpy as np
    >>> class Line:
    ...     free, lo, hi = ("a", "b"), np.array([-np.inf] * 2), np.array([np.inf] * 2)
    ...     x, y = np.arange(4.0), np.array([0.1, 0.9, 2.1, 2.9])
    ...     def resid(self, z): return z[0] + z[1] * self.x - self.y
    ...     def jac(self, z): return np.column_stack([np.ones(4), self.x])
    >>> L = Likelihood(Line(), [0.06, 0.96])
    >>> L.counts.tolist(), bool(np.isclose(L.value, 4 * np.log(L.rss(L.r_hat).sum())))
    ([4.0], True)
    """

    def __init__(self, problem, z):
        self.problem = problem
        self.z_hat = np.asarray(z, dtype=float)
        r = np.asarray(problem.resid(self.z_hat), dtype=float)
        if not np.all(np.isfinite(r)):
            raise InvalidParameter("the residuals at the optimum are not finite")
        self.r_hat = r
        self.blocks = [(int(a), int(b)) for a, b in getattr(problem, "blocks", None) or [(0, len(r))]]
        covered = sorted(self.blocks)
        if covered[0][0] != 0 or covered[-1][1] != len(r) or any(
                b0[1] != b1[0] for b0, b1 in zip(covered, covered[1:])) or any(a >= b for a, b in covered):
            raise InvalidParameter(f"blocks {self.blocks} do not cover the {len(r)} residuals once each")
        live = (r != 0) | (self._perturbed() != 0)
        self.counts = np.array([np.count_nonzero(live[a:b]) for a, b in self.blocks], dtype=float)
        if np.any(self.counts == 0):
            raise InvalidParameter("a block of residuals is zero at the optimum: its noise level cannot be estimated")
        self.value = self.of_residuals(r)

    def _perturbed(self):
        """The residuals at a point near the optimum (a residual zero at both is one of zero weight)."""
        pb, z = self.problem, self.z_hat
        lo = np.asarray(getattr(pb, "lo", np.full(z.size, -np.inf)), dtype=float)
        hi = np.asarray(getattr(pb, "hi", np.full(z.size, np.inf)), dtype=float)
        step = 1e-3 * (1.0 + np.abs(z))
        z2 = np.where(z + step <= hi, z + step, z - step)
        z2 = np.clip(z2, lo, hi)
        try:
            r2 = np.asarray(pb.resid(z2), dtype=float)
        except Exception:  # noqa: BLE001 - a point that cannot be evaluated: count the non-zero residuals only
            return np.zeros_like(self.r_hat)
        return np.where(np.isfinite(r2), r2, 0.0)

    def rss(self, r):
        """RSS_b of each block of the residual vector r."""
        return np.array([float(r[a:b] @ r[a:b]) for a, b in self.blocks])

    def of_residuals(self, r):
        """sum_b n_b log RSS_b of the residuals r (inf where they are not finite)."""
        r = np.asarray(r, dtype=float)
        if not np.all(np.isfinite(r)):
            return math.inf
        s = self.rss(r)
        if np.any(s <= 0):
            return -math.inf
        return float(self.counts @ np.log(s))

    def __call__(self, z):
        """-2 log L at z (inf where the residuals cannot be evaluated)."""
        return self.of_residuals(self.problem.resid(np.asarray(z, dtype=float)))

    def row_weights(self, r=None):
        """sqrt(n_b / RSS_b) for every residual: the residuals times these are of unit variance."""
        s = self.rss(self.r_hat if r is None else r)
        w = np.empty(len(self.r_hat))
        for (a, b), n, v in zip(self.blocks, self.counts, s):
            w[a:b] = math.sqrt(n / v)
        return w

    def covariance(self, J=None):
        """Inverse Fisher information in the internal coordinates (NaN-free: inf if singular)."""
        J = np.asarray(self.problem.jac(self.z_hat) if J is None else J, dtype=float)
        Jw = J * self.row_weights()[:, None]
        info = Jw.T @ Jw
        k = info.shape[0]
        if k == 0:
            return np.zeros((0, 0))
        if np.linalg.matrix_rank(info) < k:
            return np.full((k, k), np.inf)
        return np.linalg.inv(info)
