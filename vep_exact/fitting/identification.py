"""What the data determine: identifiability of each parameter from its profile, and the correlations.

From the two ends of a parameter's profile-likelihood interval (:mod:`.profile`): both ends
found, the parameter is ``"identified"``; only the lower (upper) end found, it is ``"bounded
below only"`` (``"bounded above only"``): the profile stays below the threshold up to the
coordinate's bound or up to the search limit (the natural value a factor 1e3 away) on the other
side; no end found, ``"not identified"``.  Each parameter gets one sentence for a result summary;
where the data tell why (a sweep that stops below the yield strain, or before the large-amplitude
regime of G' ~ gamma^(-3/2), paper eq. ``eq:Gsecondhigh``; the smallest amplitude above U_y), the
sentence says so.  A problem may give its own reasons with a method
``identifiability_reason(name, params) -> str or None``.

The correlations are those of the asymptotic covariance (inverse Fisher information,
:mod:`.likelihood`) of the internal coordinates (log mu, eta, log U_Y, U_y/U_Y, log n): a
correlation above 0.9 in magnitude is reported as a sentence too.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .likelihood import Likelihood
from .profile import ParameterProfile, problem_of, profile_likelihood

__all__ = ["Identifiability", "identifiability", "profile_sentence", "sweep_reason"]

#: gamma/U_Y beyond which a sweep reaches the large-amplitude regime G' ~ gamma^(-3/2)
LARGE_AMPLITUDE = 5.0


def _g(x):
    return f"{x:.4g}"


def profile_sentence(p: ParameterProfile, reason=None, factor=1e3):
    """The sentence of one parameter's profile (``reason``, if given, is appended after a colon).

    Examples
    --------
    >>> import numpy as np
    >>> p = ParameterProfile("U_Y", 0.1, 0.036, 112.0, "found", "limit", (0, 0), np.zeros(1), np.zeros(1))
    >>> profile_sentence(p, "the sweep stops below the yield strain (largest gamma/U_Y = 0.8)")
    'U_Y is only bounded below (U_Y > 0.036 at 95 %): the sweep stops below the yield strain (largest gamma/U_Y = 0.8)'
    """
    pct = f"{100 * p.level:g} %"
    n = p.name

    def reach(status, end):
        if status == "bound":
            return f"up to its bound {_g(end)}"
        if status == "limit":
            return f"over a factor {factor:g} (to {_g(end)})"
        return f"as far as a refit could be evaluated ({_g(end)})"

    st = p.status
    if st == "identified":
        text = f"{n} = {_g(p.value)} is identified ({pct} profile interval {_g(p.lower)} to {_g(p.upper)})"
    elif st == "bounded below only":
        text = f"{n} is only bounded below ({n} > {_g(p.lower)} at {pct})"
        if reason is None:
            text += f"; the profile likelihood stays flat {reach(p.upper_status, p.upper)}"
    elif st == "bounded above only":
        text = f"{n} is only bounded above ({n} < {_g(p.upper)} at {pct})"
        if reason is None:
            text += f"; the profile likelihood stays flat {reach(p.lower_status, p.lower)}"
    else:
        text = (f"{n} is not identified: the profile likelihood stays within the {pct} threshold "
                f"from {_g(p.lower)} to {_g(p.upper)}")
    if reason and st != "identified":
        text += f": {reason}"
    return text


def sweep_reason(problem, name, params):
    """Why a parameter of a sweep fit is not identified, read off the data (None when nothing is clear).

    Examples
    --------
    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> pb = SimpleNamespace(sw=SimpleNamespace(gamma=np.array([0.01, 0.04])))
    >>> sweep_reason(pb, "U_Y", {"U_Y": 0.05})
    'the sweep stops below the yield strain (largest gamma/U_Y = 0.8 at the fitted U_Y)'
    """
    sw = getattr(problem, "sw", None)
    gamma = getattr(sw, "gamma", None)
    if gamma is None or "U_Y" not in params:
        return None
    gamma = np.asarray(gamma, dtype=float)
    x = float(gamma.max() / params["U_Y"])
    if name in ("U_Y", "n") or (name not in ("mu", "eta", "U_y")):
        if x < 1:
            return f"the sweep stops below the yield strain (largest gamma/U_Y = {x:.2g} at the fitted U_Y)"
        if x < LARGE_AMPLITUDE:
            return f"the data do not reach the large-amplitude regime (largest gamma/U_Y = {x:.2g} at the fitted U_Y)"
    if name == "U_y" and params.get("U_y", 0) > 0:
        y = float(gamma.min() / params["U_y"])
        if y > 1:
            return f"the smallest amplitude is above the plasticity yield (smallest gamma/U_y = {y:.2g})"
        if x < 1:
            return f"the sweep stops below the yield strain (largest gamma/U_Y = {x:.2g} at the fitted U_Y)"
    if name == "eta":
        om = getattr(problem, "w_om", None)
        Gpp = getattr(sw, "Gpp", None)
        if om is not None and Gpp is not None:
            share = float(np.max(params["eta"] * np.asarray(om) / np.asarray(Gpp)))
            if share < 0.05:
                return f"the viscous part eta*omega is at most {100 * share:.2g} % of G''"
    return None


@dataclass
class Identifiability:
    """Identifiability of each free parameter and the correlations of a fit.

    Attributes
    ----------
    status : dict
        name -> "identified", "bounded below only", "bounded above only" or "not identified".
    sentences : dict
        name -> one sentence for a result summary.
    names : tuple of str
    correlation : ndarray
        Correlations of the internal coordinates (NaN where the covariance is singular).
    profile : ProfileResult

    Examples
    --------
    >>> r = Identifiability({}, {}, (), np.zeros((0, 0)), None)
    >>> r.summary()
    ''
    """

    status: dict
    sentences: dict
    names: tuple
    correlation: np.ndarray
    profile: object = field(repr=False)
    correlation_threshold: float = 0.9

    def correlated_pairs(self):
        """[(a, b, rho)] with a correlation above the threshold in magnitude."""
        out = []
        for i, a in enumerate(self.names):
            for j in range(i + 1, len(self.names)):
                rho = self.correlation[i, j]
                if np.isfinite(rho) and abs(rho) > self.correlation_threshold:
                    out.append((a, self.names[j], float(rho)))
        return out

    def summary(self):
        """The sentences, one per line, then those of the strong correlations."""
        lines = [self.sentences[k] + "." for k in self.names if k in self.sentences]
        lines += [f"{a} and {b} are strongly correlated (rho = {rho:.3f})." for a, b, rho in self.correlated_pairs()]
        return "\n".join(lines)


def identifiability(fit, z=None, *, profile=None, level=0.95, correlation_threshold=0.9, **profile_options):
    """Identifiability of every free parameter (module docstring) and the correlations of a fit.

    Parameters
    ----------
    fit : FitResult or problem
        As for :func:`~.profile.profile_likelihood`.
    profile : ProfileResult, optional
        Profiles already computed (else computed here at ``level``).

    Returns
    -------
    Identifiability

    Examples
    --------
    A sweep that stops at 0.8 U_Y: G' = mu and G'' = eta omega exactly, U_Y is only bounded below.

    >>> import numpy as np
    >>> from vep_exact.fitting import fit_sweep, model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 0.8, 12)
    >>> gp, gpp = model_moduli("heaviside", 1.7e3, 30.0, 0.045, g)
    >>> noise = np.exp(0.01 * np.random.default_rng(0).standard_normal((2, 12)))
    >>> f = fit_sweep(g, gp * noise[0], gpp * noise[1], start={"U_Y": 0.1})
    >>> r = identifiability(f)
    >>> r.status["U_Y"], r.status["mu"]
    ('bounded below only', 'identified')
    >>> r.sentences["U_Y"].split(":")[1]
    ' the sweep stops below the yield strain (largest gamma/U_Y = 0.36 at the fitted U_Y)'
    """
    pb, z_hat = problem_of(fit, z)
    if profile is None:
        profile = profile_likelihood(pb, z_hat, level=level, **profile_options)
    params = pb.to_params(profile.z)
    own = getattr(pb, "identifiability_reason", None)
    status, sentences = {}, {}
    for name, p in profile.profiles.items():
        status[name] = p.status
        reason = None
        if p.status != "identified":
            reason = own(name, params) if own is not None else sweep_reason(pb, name, params)
        sentences[name] = profile_sentence(p, reason, profile_options.get("search_factor", 1e3))
    names = tuple(pb.free)
    cov = Likelihood(pb, profile.z).covariance()
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.sqrt(np.diag(cov))
        corr = cov / np.outer(d, d) if np.all(np.isfinite(cov)) else np.full(cov.shape, np.nan)
    return Identifiability(status, sentences, names, corr, profile, correlation_threshold)
