"""Fits of the exact model to data sets of any protocol, one material shared by all: :func:`fit_measurements`.

The forward models are those of :mod:`.protocols` (through the unit material and the model's
scale invariance, paper eqs. ``eq:stresselasticviscous``, ``eq-evol-u-smooth``, ``gamma_(U)``
and ``G''integral``); the residuals, their weights and the Jacobian are those of
:mod:`.joint_problem`:

* sweep: log(model/data) of G' and G''; every other protocol (model - data)/scale_d, scale_d the
  RMS of the data set's observed column;
* data set d weighted by w_d = 1/n_d (n_d its number of residuals: every data set counts equally),
  or by ``weights``;
* exact Jacobian columns for mu and eta where the model is linear in them and for eta of creep
  (d strain/d eta = -(t/eta) d strain/dt), central differences in the internal coordinates otherwise.

Uncertainty.  The noise variance of each data set is estimated at the solution from its own
unweighted residuals, s_d^2 = RSS_d / (n_d (1 - p/N)) (N residuals in all, p free parameters:
the degrees of freedom shared in proportion), and the covariance of the internal coordinates is
the sandwich of weighted least squares, A^-1 B A^-1 with A = J^T W J and
B = sum_d s_d^2 J_d^T W_d^2 J_d (J the unweighted Jacobian, W the weights); for one data set it
is (J^T J)^-1 s^2.  It is mapped to natural units by the delta method (:mod:`.covariance`).
AIC = sum_d n_d ln(RSS_d/n_d) + 2p and BIC = sum_d n_d ln(RSS_d/n_d) + p ln N (the Gaussian
likelihood with one variance per data set, without the variances' own count, the same for every
model of the same data).

Identifiability.  A parameter on which no data set depends (the shape parameters of a flow
curve) or that moves along a null direction of the Jacobian (mu and U_Y of a flow curve, where
only mu U_Y counts) is reported in ``ProtocolFit.not_identified``, with a note.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter, NoConvergence
from .covariance import natural_covariance
from .fit import _fixed, _free
from .joint_problem import FAILURES, JointProblem
from .parameters import (check_kind, coordinates, make_yield_function, natural_shape, parameter_names,
                         shape_keywords, unit_shape)

__all__ = ["fit_measurements", "ProtocolFit"]

#: relative singular value below which a direction of the Jacobian counts as not identified
_NULL = 1e-9


@dataclass
class ProtocolFit:
    """A fit of one material to several data sets (:func:`fit_measurements`).

    Attributes
    ----------
    yield_kind : str
    params, stderr : dict
        Best-fit values in natural units and their standard uncertainties (0 for a fixed parameter,
        inf for one that is not identified).
    free : tuple of str
        Fitted parameters, the order of ``covariance``, ``z`` and the problem's coordinates.
    covariance : ndarray
        Covariance of the free parameters (natural units).
    measurements : list of Measurement
    residuals, predictions : list of list of ndarray
        Per data set, per block (G' and G'' for a sweep): weighted residuals and model values.
    noise : list of float
        The estimated standard deviation s_d of each data set's unweighted residuals.
    rss, aic, bic : float
    n_data : int
        Number of residuals.
    success, message, nfev
    not_identified : tuple of str
        Free parameters the data do not identify; ``notes`` says why.
    at_bound : tuple of str
    problem : JointProblem
        The least-squares problem (``free``, ``lo``, ``hi``, ``resid``, ``jac``, ``to_params``,
        ``to_internal``, ``blocks``), for profile likelihoods and resampling.
    z : ndarray
        The internal optimum.

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.measurement import Measurement
    >>> rate = np.geomspace(0.1, 10, 12)
    >>> f = fit_measurements([Measurement("flow", {"rate": rate, "stress": 40.0 + 3.0 * rate})])
    >>> round(f.params["mu"] * f.params["U_Y"], 9), round(f.params["eta"], 9), f.not_identified
    (40.0, 3.0, ('mu', 'U_Y'))
    """

    yield_kind: str
    params: dict
    stderr: dict
    free: tuple
    covariance: np.ndarray
    measurements: list
    residuals: list
    predictions: list
    noise: list
    rss: float
    aic: float
    bic: float
    n_data: int
    success: bool
    message: str
    nfev: int
    not_identified: tuple = ()
    at_bound: tuple = ()
    notes: tuple = ()
    problem: object = field(default=None, repr=False)
    z: np.ndarray = field(default=None, repr=False)

    def material(self):
        """The fitted :class:`~vep_exact.material.Material`."""
        from ..material import Material

        p = self.params
        yf = make_yield_function(self.yield_kind, p["U_Y"],
                                 **{k: v for k, v in p.items() if k not in ("mu", "eta", "U_Y")})
        return Material(p["mu"], p["eta"], yf)

    def records(self):
        """One record: each parameter under its name and its standard uncertainty as ``<name>_stderr``."""
        rec = {"yield_function": self.yield_kind}
        for k, v in self.params.items():
            rec[k] = v
            rec[f"{k}_stderr"] = self.stderr.get(k, 0.0)
        rec.update({"rss": self.rss, "aic": self.aic, "bic": self.bic, "n_data": self.n_data,
                    "success": self.success})
        return [rec]

    def predict(self, measurement):
        """Model values at the rows of any measurement (a list, one array per observed column)."""
        from .parameters import shape_names, unit_of
        from .protocols import forward_model

        p = self.params
        unit = unit_of({k: p[k] for k in shape_names(self.yield_kind)}, p["U_Y"])
        return forward_model(measurement).evaluate(self.yield_kind, dict(p), unit)[0]

    def summary(self):
        """A short text table of the parameters with their uncertainties."""
        protos = ", ".join(m.protocol for m in self.measurements)
        lines = [f"yield function: {self.yield_kind}   data sets: {protos}   residuals: {self.n_data}   "
                 f"rss: {self.rss:.6g}   AIC: {self.aic:.6g}   BIC: {self.bic:.6g}"]
        for k, v in self.params.items():
            tag = "" if k in self.free else "  (fixed)"
            if k in self.not_identified:
                tag = "  (not identified)"
            elif k in self.at_bound:
                tag = "  (at bound)"
            lines.append(f"  {k:>4} = {v:.6g} +/- {self.stderr.get(k, 0.0):.2g}{tag}")
        lines.extend(f"  note: {n}" for n in self.notes)
        return "\n".join(lines)


def _check_measurements(measurements):
    from ..measurement import Measurement

    if isinstance(measurements, Measurement):
        measurements = [measurements]
    try:
        ms = list(measurements)
    except TypeError:
        raise InvalidParameter(f"measurements={measurements!r} must be a list of Measurement") from None
    if not ms:
        raise InvalidParameter("no data set to fit: measurements is empty")
    for i, m in enumerate(ms):
        if not isinstance(m, Measurement):
            raise InvalidParameter(f"measurements[{i}]={m!r} is not a Measurement")
    return ms


def _solve(pb, z0, user_start, max_nfev):
    """least_squares from every start; (z, J, success, message, nfev) of the best."""
    from scipy.optimize import least_squares

    if not pb.free:
        return z0, np.zeros((pb.size, 0)), True, "nothing to fit", 1
    best, nfev, failures = None, 0, []
    starts = pb.starts(z0, user_start)
    for zs in starts:
        try:
            pb.raw_resid(zs)  # the start itself must be computable
        except FAILURES as exc:
            failures.append(str(exc))
            continue
        sol = least_squares(pb.resid, zs, jac=pb.jac, bounds=(pb.lo, pb.hi), method="trf", x_scale=1.0,
                            max_nfev=max_nfev, xtol=1e-15, ftol=1e-15, gtol=1e-15)
        nfev += int(sol.nfev)
        if best is None or sol.cost < best.cost:
            best = sol
    if best is None:
        raise NoConvergence(f"the fit failed from every start: {failures[0]}")
    for i, k in enumerate(pb.free):
        # a parameter ending on a bound (n) is solved once more from its retry value, as fit_sweep does
        again = pb.coords[k].retry(pb.p0[k])
        if again is None or k in user_start or not (best.x[i] <= pb.lo[i] + 1e-6 or best.x[i] >= pb.hi[i] - 1e-6):
            continue
        zs = best.x.copy()
        zs[i] = again
        sol = least_squares(pb.resid, zs, jac=pb.jac, bounds=(pb.lo, pb.hi), method="trf", x_scale=1.0,
                            max_nfev=max_nfev, xtol=1e-15, ftol=1e-15, gtol=1e-15)
        nfev += int(sol.nfev)
        if sol.cost < best.cost:
            best = sol
    message = str(best.message)
    if failures:
        message += f" ({len(failures)} of {len(starts)} starts failed: {failures[0]})"
    return best.x, pb.jac(best.x), bool(best.success), message, nfev


def _below_the_data(ms, p0):
    """A start with U_Y at half the data's largest strain (strain control) or yield stress at half the largest
    stress (stress control), when the start ``p0`` puts the threshold beyond them; else None."""
    strains, stresses = [], []
    for m in ms:
        c = m.columns
        if m.protocol == "sweep":
            strains.append(np.max(c["gamma"]))
        elif m.protocol == "waveform":
            strains.append((np.max(c["strain"]) - np.min(c["strain"])) / 2)
        elif m.protocol == "startup":
            strains.append(np.max(np.abs(c["rate"] * c["time"])))
        elif m.protocol in ("creep", "recovery", "stress_waveform"):
            stresses.append(np.max(np.abs(c["stress"])))
    candidates = []
    if strains and p0["U_Y"] > max(strains):
        candidates.append(0.5 * max(strains))
    if stresses and p0["mu"] * p0["U_Y"] > max(stresses):
        candidates.append(0.5 * max(stresses) / p0["mu"])
    if not candidates:
        return None
    p1 = dict(p0)
    scale = min(candidates) / p0["U_Y"]
    p1["U_Y"] = p0["U_Y"] * scale
    if "U_y" in p1:
        p1["U_y"] = p0["U_y"] * scale
    return p1


def _null_parameters(pb, J):
    """Free parameters moving along a null direction of J (columns scaled to unit norm)."""
    if J.shape[1] == 0:
        return ()
    norms = np.linalg.norm(J, axis=0)
    out = {pb.free[i] for i in np.flatnonzero(norms == 0)}
    live = np.flatnonzero(norms > 0)
    if live.size:
        _, s, Vt = np.linalg.svd(J[:, live] / norms[live], full_matrices=False)
        for row in Vt[s < _NULL * s[0]]:
            out |= {pb.free[live[i]] for i in np.flatnonzero(np.abs(row) > 1e-3)}
    return tuple(k for k in pb.free if k in out)


def _uncertainty(pb, z, J, p, names, not_identified):
    """stderr, covariance, noise, rss, aic, bic (see the module docstring)."""
    r = pb.raw_resid(z)
    N, k = pb.size, len(pb.free)
    if N <= k:
        raise InvalidParameter(f"{N} residuals: too few for {k} free parameters")
    wsq = pb.sqrt_weights()
    rss = float(np.sum((wsq * r) ** 2))
    noise, logterm = [], 0.0
    B = np.zeros((k, k))
    Jw = J  # already weighted
    for d in range(len(pb.models)):
        rows = np.concatenate([np.arange(a, e) for (a, e), dd in zip(pb.blocks, pb.block_data) if dd == d])
        n_d = rows.size
        rss_d = float(r[rows] @ r[rows])
        s2 = rss_d / (n_d * (1.0 - k / N))
        noise.append(math.sqrt(s2))
        B += s2 * pb.weights[d] * (Jw[rows].T @ Jw[rows])
        logterm += n_d * math.log(rss_d / n_d) if rss_d > 0 else -math.inf
    stderr = {n: 0.0 for n in names}
    cov = np.full((k, k), np.inf)
    if k:
        A = Jw.T @ Jw
        D = np.sqrt(np.diag(A))
        D[D == 0] = 1.0
        try:
            # the pseudo-inverse of the column-scaled A: the null directions (parameters not identified)
            # are left out, the identified combinations keep their variance
            Ai = np.linalg.pinv(A / np.outer(D, D), rcond=1e-12) / np.outer(D, D)
            cov = natural_covariance(Ai @ B @ Ai, p, pb.free, pb.coords)
        except np.linalg.LinAlgError:
            pass
        for i, n in enumerate(pb.free):
            if n in not_identified:
                cov[i, :] = cov[:, i] = np.inf
    for i, n in enumerate(pb.free):
        v = cov[i, i]
        stderr[n] = float(math.sqrt(v)) if np.isfinite(v) and v >= 0 else math.inf
    aic, bic = logterm + 2 * k, logterm + k * math.log(N)
    return stderr, cov, noise, rss, aic, bic


def _notes(measurements, free, not_identified, kind):
    protos = {m.protocol for m in measurements}
    notes = []
    if protos == {"flow"}:
        notes.append("a flow curve identifies only mu*U_Y and eta: mu and U_Y are not identified separately"
                     + (", the shape of the yield function not at all" if len(free) > 3 else ""))
    elif not_identified:
        notes.append(f"the data do not identify {', '.join(not_identified)} (a null direction of the Jacobian)")
    return tuple(notes)


def fit_measurements(measurements, yield_function="heaviside", *, fix=None, free=None, start=None, weights=None,
                     max_nfev=200, ctx=None) -> ProtocolFit:
    """Fit one material (mu, eta, U_Y and the family's shape) to data sets of any protocols together.

    Parameters
    ----------
    measurements : list of :class:`~vep_exact.measurement.Measurement` (or one)
        Any of the protocols sweep, creep, recovery, startup, flow, waveform, stress_waveform.
    yield_function : {"heaviside", "linear", "power", "sin2"} or another registered kind of number parameters
    fix : dict, optional
        Parameters held fixed, e.g. ``{"n": 2}``.
    free : iterable of str, optional
        Parameters to fit (default: every parameter not fixed).
    start : dict, optional
        Starting values (natural units); the others from a crude estimate per protocol (:mod:`.starts`).
    weights : list of float, optional
        w_d per data set (default 1/n_d, n_d its number of residuals).
    max_nfev : int
        Evaluations of each least-squares solve.
    ctx : number context, optional
        Evaluate the forward models in this context (default float64).

    Returns
    -------
    ProtocolFit

    Examples
    --------
    Two creep tests of abrupt yielding (mu = 100 Pa, eta = 5 Pa s, U_Y = 0.1), from a start far off:

    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.creep import creep
    >>> from vep_exact.measurement import Measurement
    >>> mat, t = Material(100.0, 5.0, Heaviside(0.1)), np.linspace(0.0, 1.0, 15)
    >>> cols = {"time": np.r_[t, t], "stress": np.repeat([5.0, 20.0], 15),
    ...         "strain": np.r_[creep(mat, 5.0, t).strain, creep(mat, 20.0, t).strain]}
    >>> f = fit_measurements([Measurement("creep", cols)], start={"mu": 300.0, "eta": 15.0, "U_Y": 0.3})
    >>> {k: round(v, 8) for k, v in f.params.items()}
    {'mu': 100.0, 'eta': 5.0, 'U_Y': 0.1}
    """
    from .protocols import forward_model
    from .starts import crude_start

    ms = _check_measurements(measurements)
    check_kind(yield_function)
    kind = yield_function
    names = parameter_names(kind)
    fix = _fixed(fix, names, kind)
    free = _free(free, fix, names, kind)
    start = dict(start or {})
    for k in start:
        if k not in names:
            raise InvalidParameter(f"start value for unknown parameter {k!r}: the {kind} model has parameters "
                                   f"{', '.join(names)}")
        try:
            start[k] = float(start[k])
        except (TypeError, ValueError):
            raise InvalidParameter(f"start {k}={start[k]!r} is not a number") from None
    models = [forward_model(m) for m in ms]
    n_res = sum(sum(o.size for o in mdl.observed) for mdl in models)
    if n_res <= len(free):
        raise InvalidParameter(f"{n_res} data values: too few for {len(free)} free parameters "
                               f"({', '.join(free)})")

    keywords = shape_keywords(kind, fix, {})
    p0 = crude_start(ms, kind, keywords)
    p0.update(natural_shape(kind, unit_shape(kind, check=False, **keywords), p0["U_Y"]))
    p0.update(start)
    p0.update(fix)
    for k, c in coordinates(names, None).items():
        c.check(p0, k, fix)
    coords = coordinates(names, p0["eta"] if p0["eta"] > 0 else 1e-3 * p0["mu"])
    pb = JointProblem(kind, models, p0, free, coords, weights, ctx)
    z0 = np.clip(pb.to_internal(p0), pb.lo, pb.hi)
    z, J, success, message, nfev = _solve(pb, z0, set(start), max_nfev)
    p1 = _below_the_data(ms, p0) if "U_Y" in free else None
    if p1 is not None:
        # the start's yield threshold lies beyond every datum: there the model hardly depends on U_Y
        # (not at all for abrupt yielding), so the fit is solved once more from a threshold inside the data
        z1 = np.clip(pb.to_internal(p1), pb.lo, pb.hi)
        try:
            sol = _solve(pb, z1, set(start) - {"U_Y"}, max_nfev)
        except NoConvergence:
            sol = None
        if sol is not None and float(np.sum(pb.resid(sol[0]) ** 2)) < float(np.sum(pb.resid(z) ** 2)):
            z, J, success, message, nfev = sol[0], sol[1], sol[2], sol[3], nfev + sol[4]
    p = pb.to_params(z)
    not_identified = _null_parameters(pb, J)
    stderr, cov, noise, rss, aic, bic = _uncertainty(pb, z, J, p, names, not_identified)
    r = pb.resid(z)
    preds = pb.predictions(z)
    residuals, predictions = [], []
    for d in range(len(models)):
        bs = [b for b, dd in enumerate(pb.block_data) if dd == d]
        residuals.append([r[pb.blocks[b][0]:pb.blocks[b][1]] for b in bs])
        predictions.append([preds[b] for b in bs])
    from .covariance import at_bound

    return ProtocolFit(kind, {k: float(p[k]) for k in names}, stderr, free, cov, ms, residuals, predictions, noise,
                       rss, aic, bic, pb.size, success, message, nfev, not_identified,
                       at_bound(free, z, pb.lo, pb.hi), _notes(ms, free, not_identified, kind), pb, z)
