"""An optional Bayesian posterior of the parameters of a fit, sampled with emcee (extra ``vep_exact[bayes]``).

Model: the residuals of block b (a data set with its own noise level, :mod:`.likelihood`) are
independent Gaussian of unknown variance s_b^2.  Priors: flat in the internal coordinates z
within the bounds lo/hi (log mu, eta, log U_Y, U_y/U_Y, log n: flat in log for the positive
scales), and the Jeffreys prior 1/s_b^2 for each variance, independent.  Integrating each s_b^2
out,

    int_0^inf s^-n exp(-RSS_b / (2 s^2)) ds^2 / s^2  proportional to  RSS_b^(-n_b/2),

the marginal log posterior is

    log p(z | data) = -1/2 sum_b n_b log RSS_b(z) + const   (z within lo/hi; -inf outside).

The walkers of emcee's affine-invariant ensemble start in a small Gaussian ball around the
optimum (a tenth of the asymptotic standard errors of :mod:`.likelihood`), clipped into the
bounds.  The first ``burn`` steps are discarded; the integrated autocorrelation time tau of each
coordinate is estimated (emcee's ``get_autocorr_time``), and a warning is given when the kept
chain is shorter than 50 tau (the estimate of tau itself is then unreliable).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter, check_int
from .likelihood import Likelihood
from .profile import problem_of

__all__ = ["PosteriorResult", "posterior", "ChainTooShort"]


class ChainTooShort(UserWarning):
    """The chain is shorter than 50 autocorrelation times: run more steps."""


def _emcee():
    try:
        import emcee
    except ImportError:
        raise InvalidParameter("the posterior needs emcee: pip install 'vep_exact[bayes]'") from None
    return emcee


@dataclass
class PosteriorResult:
    """Posterior samples of the free parameters.

    Attributes
    ----------
    names : tuple of str
    samples : ndarray, shape (draws, k)
        Natural units, burn-in discarded, the walkers flattened.
    internal : ndarray, shape (draws, k)
    acceptance_fraction : float
        Mean over the walkers.
    autocorr_time : ndarray
        tau of each internal coordinate (steps).
    level : float
    steps, walkers, burn : int

    Examples
    --------
    >>> s = np.array([[1.0], [2.0], [3.0], [4.0], [5.0]])
    >>> r = PosteriorResult(("a",), s, s, 0.4, np.array([2.0]), 0.5, 5, 1, 0)
    >>> r.medians(), r.intervals()
    ({'a': 3.0}, {'a': (2.0, 4.0)})
    """

    names: tuple
    samples: np.ndarray = field(repr=False)
    internal: np.ndarray = field(repr=False)
    acceptance_fraction: float
    autocorr_time: np.ndarray
    level: float
    steps: int
    walkers: int
    burn: int

    def medians(self):
        return {k: float(np.median(self.samples[:, i])) for i, k in enumerate(self.names)}

    def intervals(self):
        """{name: (lower, upper)}: the central ``level`` credible interval."""
        a = (1 - self.level) / 2
        return {k: (float(np.quantile(self.samples[:, i], a)), float(np.quantile(self.samples[:, i], 1 - a)))
                for i, k in enumerate(self.names)}


class _LogPosterior:
    """-1/2 sum_b n_b log RSS_b(z) within the bounds (a picklable callable)."""

    def __init__(self, like, lo, hi):
        self.like, self.lo, self.hi = like, lo, hi

    def __call__(self, z):
        if np.any(z < self.lo) or np.any(z > self.hi):
            return -math.inf
        v = self.like(z)
        return -0.5 * v if math.isfinite(v) else -math.inf


def posterior(fit, z=None, *, steps=2000, walkers=None, burn=None, seed=0, level=0.95, scale=0.1):
    """Sample the posterior of the free parameters with emcee (module docstring).

    Parameters
    ----------
    fit : FitResult or problem
        A result with ``problem`` and ``z`` (:func:`~.fit.fit_sweep`), or a problem, then give ``z``.
    steps : int
        Steps of each walker (default 2000).
    walkers : int, optional
        Default max(4k, 16), k free parameters.
    burn : int, optional
        Steps discarded (default steps // 4).
    seed : int
        Seeds the starting ball and the sampler.
    scale : float
        Radius of the starting ball in asymptotic standard errors.

    Returns
    -------
    PosteriorResult

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.fitting import fit_sweep, model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 20)
    >>> gp, gpp = model_moduli("heaviside", 1.7e3, 30.0, 0.045, g)
    >>> noise = np.exp(0.01 * np.random.default_rng(1).standard_normal((2, 20)))
    >>> f = fit_sweep(g, gp * noise[0], gpp * noise[1])
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     post = posterior(f, steps=150, seed=2)
    >>> lo, hi = post.intervals()["mu"]
    >>> bool(lo < f.params["mu"] < hi), 0.1 < post.acceptance_fraction < 0.9
    (True, True)
    """
    emcee = _emcee()
    pb, z_hat = problem_of(fit, z)
    steps = check_int("steps", steps, 10)
    k = len(pb.free)
    if k == 0:
        raise InvalidParameter("nothing to sample: the fit has no free parameter")
    walkers = check_int("walkers", max(4 * k, 16) if walkers is None else walkers, 2 * k + 1)
    if walkers % 2:
        walkers += 1
    burn = check_int("burn", steps // 4 if burn is None else burn, 0, steps - 1)
    if not (isinstance(level, (int, float)) and 0 < level < 1):
        raise InvalidParameter(f"level={level!r} must lie strictly between 0 and 1")
    like = Likelihood(pb, z_hat)
    lo, hi = np.asarray(pb.lo, dtype=float), np.asarray(pb.hi, dtype=float)
    cov = like.covariance()
    d = np.diag(cov) if np.all(np.isfinite(cov)) else np.full(k, np.nan)
    se = np.where(np.isfinite(d) & (d > 0), np.sqrt(np.abs(d)), 0.1 * np.maximum(1.0, np.abs(z_hat)))
    span = hi - lo
    se = np.where(np.isfinite(span), np.minimum(se, 0.25 * span), se)
    rng = np.random.default_rng(seed)
    p0 = z_hat + scale * se * rng.standard_normal((walkers, k))
    # inside the bounds: a walker on a bound or beyond is moved a little inside
    inner_lo = np.where(np.isfinite(lo), lo + 1e-3 * np.minimum(se, np.where(np.isfinite(span), span, se)), -np.inf)
    inner_hi = np.where(np.isfinite(hi), hi - 1e-3 * np.minimum(se, np.where(np.isfinite(span), span, se)), np.inf)
    p0 = np.clip(p0, inner_lo, inner_hi)
    p0 = np.where(p0 == inner_lo, inner_lo + scale * se * rng.random((walkers, k)), p0)
    p0 = np.where(p0 == inner_hi, inner_hi - scale * se * rng.random((walkers, k)), p0)
    logp = _LogPosterior(like, lo, hi)
    sampler = emcee.EnsembleSampler(walkers, k, logp)
    sampler.random_state = np.random.RandomState(seed).get_state()  # the moves of emcee draw from this state
    sampler.run_mcmc(p0, steps, progress=False)
    chain = sampler.get_chain(discard=burn, flat=True)
    tau = np.asarray(sampler.get_autocorr_time(discard=burn, quiet=True, tol=0), dtype=float)
    kept = steps - burn
    if not np.all(np.isfinite(tau)) or kept < 50 * float(np.max(tau)):
        warnings.warn(f"the chain of {kept} steps after burn-in is shorter than 50 autocorrelation times "
                      f"(tau up to {float(np.nanmax(tau)):.3g} steps): run more steps", ChainTooShort, stacklevel=2)
    samples = np.array([[float(pb.to_params(zz)[n]) for n in pb.free] for zz in chain])
    return PosteriorResult(tuple(pb.free), samples, chain, float(np.mean(sampler.acceptance_fraction)), tau,
                           float(level), steps, walkers, burn)
