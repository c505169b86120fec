"""Residual-bootstrap confidence intervals of the parameters of a fit.

The residuals of the fits are affine in a transform of the data: r(z) = s (g(model(z)) - g(data))
with g = log and s the square root of the weight (``log`` residuals), or g = identity and s =
weight^(1/2) / scale with a fixed scale (``(model - data)/scale``).  Resampled data y* with
s g(y*) = s g(model(z_hat)) - e* therefore have the residuals

    r*(z) = s (g(model(z)) - g(model(z_hat))) + e* = r(z) - r(z_hat) + e*,

so the bootstrap refit minimises the sum of squares of r(z) - r(z_hat) + e* over z without
building the data: the same code serves every problem with the interface of :class:`~.solve.Problem` (``resid``,
``jac``, ``lo``, ``hi``, ``to_params``, ``blocks``).  The sweep fit's ``relative`` residuals
(model - data)/data take the observed data as the fixed scale (its Jacobian does as well).

e* is drawn with replacement within each block (a data set with its own noise level,
``problem.blocks``; a problem without blocks is one block) from the residuals of the solution
that are not identically zero (a residual of zero weight stays zero), centred on their block's
mean.  With ``leverage=True`` they are first divided by sqrt(1 - h_ii), h_ii the diagonal of the
hat matrix J (J^T J)^-1 J^T of the solution (Davison & Hinkley 1997, eq. 6.9: the raw residuals
of a least-squares fit are too small by that factor on average).  Each replicate is refitted
from z_hat (scipy.optimize.least_squares within lo/hi, the estimator of the fit itself); the
interval is the percentile interval of the replicates, in natural units.  The draws depend on
``seed`` only; the replicates are split into chunks of ``chunk`` and run on ``executor`` (any
``concurrent.futures.Executor``, :mod:`vep_exact.parallel`) with the same result as serially.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter, NoConvergence, check_int
from .profile import problem_of

__all__ = ["BootstrapResult", "bootstrap"]

_SOLVE_ERRORS = (NoConvergence, InvalidParameter, OverflowError, FloatingPointError, ValueError)


@dataclass
class BootstrapResult:
    """Bootstrap replicates of a fit and their percentile intervals.

    Attributes
    ----------
    names : tuple of str
        The free parameters (columns of ``samples``).
    samples : ndarray, shape (n, k)
        Replicate values in natural units (rows of failed refits removed).
    internal : ndarray, shape (n, k)
        The same in internal coordinates.
    value : dict
        The fit's values.
    level : float
    n_failed : int
        Replicates whose refit failed.
    seed : int

    Examples
    --------
    >>> r = BootstrapResult(("a",), np.array([[1.0], [2.0], [3.0]]), np.zeros((3, 1)), {"a": 2.0}, 0.5, 0, 0)
    >>> r.intervals(), r.medians()
    ({'a': (1.5, 2.5)}, {'a': 2.0})
    """

    names: tuple
    samples: np.ndarray = field(repr=False)
    internal: np.ndarray = field(repr=False)
    value: dict
    level: float
    n_failed: int
    seed: int

    def intervals(self):
        """{name: (lower, upper)}: the central ``level`` percentile interval of the replicates."""
        a = (1 - self.level) / 2
        return {k: (float(np.quantile(self.samples[:, i], a)), float(np.quantile(self.samples[:, i], 1 - a)))
                for i, k in enumerate(self.names)}

    def medians(self):
        return {k: float(np.median(self.samples[:, i])) for i, k in enumerate(self.names)}

    def stderr(self):
        """Standard deviation of the replicates of each parameter."""
        return {k: float(np.std(self.samples[:, i], ddof=1)) for i, k in enumerate(self.names)}


def _private(pb):
    """A shallow copy of the problem with caches of its own (so threads do not share them)."""
    pb = copy.copy(pb)
    for k, v in list(vars(pb).items()):
        if k.endswith("cache") and isinstance(v, dict):
            setattr(pb, k, {})
        elif k == "failed_points" and isinstance(v, list):
            setattr(pb, k, [])
    return pb


def _replicates(pb, z_hat, r_hat, draws, max_nfev):
    """The refitted z of each row of ``draws`` (NaN rows where the refit failed)."""
    from scipy.optimize import least_squares

    pb = _private(pb)
    out = np.full((len(draws), len(z_hat)), np.nan)
    for j, e in enumerate(draws):
        shift = e - r_hat
        try:
            sol = least_squares(lambda z: pb.resid(z) + shift, z_hat, jac=pb.jac, bounds=(pb.lo, pb.hi), method="trf",
                                max_nfev=max_nfev)
        except _SOLVE_ERRORS:
            continue
        if np.all(np.isfinite(sol.x)) and np.isfinite(sol.cost):
            out[j] = sol.x
    return out


def _pools(pb, z_hat, r_hat, leverage):
    """Per block: (indices of the informative residuals, the centred residuals to draw from)."""
    blocks = getattr(pb, "blocks", None) or [(0, len(r_hat))]
    e = r_hat.copy()
    if leverage:
        J = np.asarray(pb.jac(z_hat), dtype=float)
        if J.shape[1]:
            Q, _ = np.linalg.qr(J)
            h = np.sum(Q * Q, axis=1)
            e = e / np.sqrt(np.clip(1.0 - h, 1e-12, None))
    pools = []
    for a, b in blocks:
        idx = np.arange(a, b)[r_hat[a:b] != 0]
        if idx.size < 2:
            raise InvalidParameter(f"residual block ({a}, {b}) has {idx.size} non-zero residuals: too few to resample")
        pool = e[idx] - e[idx].mean()
        pools.append((idx, pool))
    return pools


def bootstrap(fit, z=None, *, n=200, seed=0, level=0.95, leverage=False, executor=None, progress=None, chunk=10,
              max_nfev=100):
    """Residual-bootstrap percentile intervals of the free parameters (module docstring).

    Parameters
    ----------
    fit : FitResult or problem
        A result with ``problem`` and ``z`` (:func:`~.fit.fit_sweep`), or a problem, then give ``z``.
    n : int
        Number of replicates (default 200).
    seed : int
        Seed of the draws (numpy ``default_rng``).
    level : float
        Level of the percentile intervals.
    leverage : bool
        Resample the leverage-corrected residuals e_i / sqrt(1 - h_ii).
    executor : concurrent.futures.Executor, optional
        Runs the chunks of replicates; the result does not depend on it.
    progress : bool or None
        A bar on standard error (:mod:`vep_exact.progress`).

    Returns
    -------
    BootstrapResult

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.fitting import fit_sweep, model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 20)
    >>> gp, gpp = model_moduli("heaviside", 1.7e3, 30.0, 0.045, g)
    >>> noise = np.exp(0.01 * np.random.default_rng(1).standard_normal((2, 20)))
    >>> f = fit_sweep(g, gp * noise[0], gpp * noise[1])
    >>> b = bootstrap(f, n=40, seed=3)
    >>> lo, hi = b.intervals()["U_Y"]
    >>> bool(lo < f.params["U_Y"] < hi), b.samples.shape, b.n_failed
    (True, (40, 3), 0)
    """
    from ..parallel import chunks, map_chunks

    n = check_int("n", n, 2, 100000)
    chunk = check_int("chunk", chunk, 1)
    if not (isinstance(level, (int, float)) and 0 < level < 1):
        raise InvalidParameter(f"level={level!r} must lie strictly between 0 and 1")
    pb, z_hat = problem_of(fit, z)
    r_hat = np.asarray(pb.resid(z_hat), dtype=float)
    if not np.all(np.isfinite(r_hat)):
        raise InvalidParameter("the residuals at the optimum are not finite")
    pools = _pools(pb, z_hat, r_hat, leverage)
    rng = np.random.default_rng(seed)
    draws = np.zeros((int(n), r_hat.size))
    for j in range(int(n)):
        for idx, pool in pools:
            draws[j, idx] = pool[rng.integers(0, pool.size, size=idx.size)]
    tasks = [(pb, z_hat, r_hat, draws[a:b], max_nfev) for a, b in chunks(int(n), chunk)]
    parts = map_chunks(_replicates, tasks, executor, progress, desc="bootstrap",
                       weights=[len(t[3]) for t in tasks], unit="refit")
    Z = np.vstack(parts)
    ok = np.all(np.isfinite(Z), axis=1)
    Z = Z[ok]
    names = tuple(pb.free)
    if Z.shape[0] < 2:
        raise NoConvergence(f"{int(n) - Z.shape[0]} of {n} bootstrap refits failed")
    samples = np.array([[float(pb.to_params(zz)[k]) for k in names] for zz in Z])
    p_hat = pb.to_params(z_hat)
    return BootstrapResult(names, samples, Z, {k: float(p_hat[k]) for k in names}, float(level),
                           int(n) - int(Z.shape[0]), int(seed))
