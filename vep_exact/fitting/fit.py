"""The least-squares fit of the exact model to an amplitude sweep, and the ranking of yield functions.

:func:`fit_sweep` adjusts mu, eta, U_Y and the shape of a yield function to
G' and G'' together (paper eq. ``G''integral`` through :mod:`.model`),
starting from the paper's recipe (:mod:`.recipe`).  Its three steps live in
their own modules: the parameters and their internal coordinates
(:mod:`.parameters`), the solve (:mod:`.solve`), the covariance and the
information criteria (:mod:`.covariance`).  :func:`compare_yield_functions`
ranks yield functions by AIC.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter
from .asymptotic import coefficient_of
from .covariance import uncertainty
from .parameters import (check_kind, coordinates, fit_kinds, make_yield_function, natural_shape, parameter_names,
                         shape_keywords, unit_shape)
from .recipe import RecipeResult, as_sweep, recipe
from .solve import Problem, solve

__all__ = ["FitResult", "fit_sweep", "compare_yield_functions"]


@dataclass
class FitResult:
    """Least-squares fit of the exact model to an amplitude sweep.

    Attributes
    ----------
    yield_kind : str
    params : dict
        Best-fit values: mu (Pa), eta (Pa s), U_Y, and U_y (linear) or n (power).
    stderr : dict
        Standard uncertainty of each parameter (0 for a fixed one; NaN-free:
        ``inf`` if the Jacobian is rank deficient).
    free : tuple of str
        Names of the fitted parameters, in the order of ``covariance``.
    covariance : ndarray
        Covariance of the free parameters in natural units, from the Jacobian
        (J^T J)^-1 scaled by the residual variance RSS/(N - p).
    gamma, Gp, Gpp, omega : ndarray
        The data (sorted by amplitude).
    Gp_fit, Gpp_fit : ndarray
        Model curves at the data amplitudes.
    residuals : ndarray, shape (2, m)
        Weighted residuals of G' (row 0) and G'' (row 1).
    rss, aic, bic : float
        Residual sum of squares, and AIC = N ln(RSS/N) + 2p, BIC = N ln(RSS/N) + p ln N,
        N = number of residuals with non-zero weight (2m without weights), p free parameters.
    start : RecipeResult
        The recipe the fit started from.
    success : bool
    message : str
    nfev : int
    at_bound : tuple of str
        Free parameters that ended on a bound (their uncertainty is not meaningful).
    problem : Problem
        The least-squares problem that was solved (:class:`~.solve.Problem`, internal coordinates).
    z : ndarray
        The optimum in the internal coordinates of ``problem`` (``problem.to_params(z)`` = params).

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.fitting import model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 40)
    >>> f = fit_sweep(g, *model_moduli("heaviside", 1.7e3, 30.0, 0.045, g))
    >>> isinstance(f, FitResult), f.success, f.free
    (True, True, ('mu', 'eta', 'U_Y'))
    >>> {k: round(v, 6) for k, v in f.params.items()}
    {'mu': 1700.0, 'eta': 30.0, 'U_Y': 0.045}
    >>> f.material().yield_function.kind
    'heaviside'
    """

    yield_kind: str
    params: dict
    stderr: dict
    free: tuple
    covariance: np.ndarray
    gamma: np.ndarray
    Gp: np.ndarray
    Gpp: np.ndarray
    omega: np.ndarray
    Gp_fit: np.ndarray
    Gpp_fit: np.ndarray
    residuals: np.ndarray
    rss: float
    aic: float
    bic: float
    residual_kind: str
    start: RecipeResult
    success: bool
    message: str
    nfev: int
    at_bound: tuple = ()
    problem: object = field(default=None, repr=False)
    z: np.ndarray = field(default=None, repr=False)

    @property
    def n_data(self):
        """Number of residuals (2 per point, including any of zero weight)."""
        return 2 * self.gamma.size

    @property
    def dof(self):
        return self.n_data - len(self.free)

    def material(self):
        """The fitted :class:`~vep_exact.material.Material`."""
        from ..material import Material

        p = self.params
        yf = make_yield_function(self.yield_kind, p["U_Y"], **{k: v for k, v in p.items() if k not in ("mu", "eta", "U_Y")})
        return Material(p["mu"], p["eta"], yf)

    def summary(self):
        """A short text table of the parameters with their uncertainties."""
        lines = [f"yield function: {self.yield_kind}   residuals: {self.residual_kind}   "
                 f"points: {self.gamma.size}   rss: {self.rss:.6g}   AIC: {self.aic:.6g}   BIC: {self.bic:.6g}"]
        for k, v in self.params.items():
            s = self.stderr.get(k, 0.0)
            tag = "" if k in self.free else "  (fixed)"
            if k in self.at_bound:
                tag = "  (at bound)"
            lines.append(f"  {k:>4} = {v:.6g} +/- {s:.2g}{tag}")
        return "\n".join(lines)

    def records(self):
        """One record per parameter (name, value, stderr, free) for tables and JSON."""
        return [{"parameter": k, "value": v, "stderr": self.stderr.get(k, 0.0), "free": k in self.free}
                for k, v in self.params.items()]

    def plot(self, path=None, ax=None):
        """Plot data and fitted curves (log-log); save to ``path`` if given. Returns the figure."""
        from .plot import plot_fit

        return plot_fit(self, path=path, ax=ax)


def fit_sweep(sweep, Gp=None, Gpp=None, *, omega=1.0, yield_function="heaviside", fix=None, free=None,
              start=None, residuals="log", weights=None, model=None, U_y_ratio=0.0, n=2.0, max_nfev=200):
    """Fit the exact model to G' and G'' of an amplitude sweep (scipy.optimize.least_squares, :mod:`.solve`).

    Parameters
    ----------
    sweep : Sweep or array
        The data (or the amplitudes; then give ``Gp``, ``Gpp``).
    omega : float
        Pulsation (rad/s) when the sweep has no frequency column.
    yield_function : {"heaviside", "linear", "power", "sin2"}
    fix : dict, optional
        Parameters held fixed, e.g. ``{"U_y": 0.0}`` or ``{"n": 2, "eta": 15}``.
    free : iterable of str, optional
        Parameters to fit; default every parameter of the yield function that is not in ``fix``
        (mu, eta, U_Y, plus U_y for linear, n for power).
    start : dict, optional
        Starting values overriding the recipe's.
    residuals : {"log", "relative"}
        log(model/data) or (model - data)/data, for G' and G'' together.
    weights : array, optional
        Multiplies the squared residuals: shape (m,) (same for G' and G'') or (2, m).
    model : callable, optional
        Replaces the library's moduli (see :func:`model_moduli`); for tests.
    U_y_ratio, n : float
        Shape assumed by the starting recipe (and the default fixed value when not free).

    Returns
    -------
    FitResult

    Examples
    --------
    >>> from vep_exact.fitting import model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 50, 40)
    >>> gp, gpp = model_moduli("power", 1.7e3, 30.0, 0.045, g, n=2)
    >>> f = fit_sweep(g, gp, gpp, yield_function="power", fix={"n": 2})
    >>> {k: round(v, 6) for k, v in f.params.items()}
    {'mu': 1700.0, 'eta': 30.0, 'U_Y': 0.045, 'n': 2.0}

    Notes
    -----
    Free parameters are fitted as log mu, eta (>= 0), log U_Y, U_y/U_Y in
    [0, 0.98] and log n (n in [0.05, 200]); the covariance (J^T J)^-1 s^2,
    s^2 = RSS/(N - p), is mapped to natural units by the delta method.
    """
    sw = as_sweep(sweep, Gp, Gpp).sorted()
    check_kind(yield_function)
    kind = yield_function
    if residuals not in ("log", "relative"):
        raise InvalidParameter(f"residuals={residuals!r} must be 'log' or 'relative'")
    names = parameter_names(kind)
    fix = _fixed(fix, names, kind)
    free = _free(free, fix, names, kind)
    m = len(sw)
    if 2 * m <= len(free):
        raise InvalidParameter(f"{m} points give {2 * m} residuals: too few for {len(free)} free parameters")
    w_om = sw.omega_or(omega)
    W = _weights(weights, m, lambda: np.argsort(as_sweep(sweep, Gp, Gpp).gamma, kind="stable"))

    # starting point: the recipe, then the user's start, then the fixed values
    keywords = shape_keywords(kind, fix, {"U_y_ratio": U_y_ratio, "n": n})
    rec = _start(sw, w_om, kind, omega, fix, start, keywords)
    p0 = {"mu": rec.mu, "eta": rec.eta, "U_Y": rec.U_Y}
    p0.update(natural_shape(kind, unit_shape(kind, check=False, **keywords), rec.U_Y))
    if start:
        for k, v in start.items():
            if k not in names:
                raise InvalidParameter(f"start value for unknown parameter {k!r}")
            p0[k] = float(v)
    p0.update(fix)
    for k, c in coordinates(names, None).items():
        c.check(p0, k, fix)
    coords = coordinates(names, max(p0["eta"], 1e-6 * p0["mu"] / float(np.median(w_om))))

    pb = Problem(kind, sw, w_om, np.sqrt(W), p0, free, coords, residuals, model)
    z0 = np.clip(pb.to_internal(p0), pb.lo, pb.hi)
    z, J, success, message, nfev = solve(pb, z0, set(start or ()), max_nfev)
    p = pb.to_params(z)
    r = pb.resid(z)
    u = uncertainty(pb, z, J, p, r, W, names)
    _, f1, f2 = pb.unit(z)  # cached: the curves at the solution
    gp, gpp = pb.curves(p, f1, f2)
    params = {k: float(p[k]) for k in names}
    return FitResult(kind, params, u.stderr, free, u.covariance, sw.gamma, sw.Gp, sw.Gpp, w_om, gp, gpp,
                     r.reshape(2, m), u.rss, u.aic, u.bic, residuals, rec, success, message, nfev, u.at_bound,
                     pb, np.asarray(z, dtype=float))


def _fixed(fix, names, kind):
    """The fixed parameters as floats (InvalidParameter for an unknown name or a non-finite value)."""
    fix = dict(fix or {})
    for k in fix:
        if k not in names:
            raise InvalidParameter(f"cannot fix {k!r}: the {kind} model has parameters {', '.join(names)}")
        v = fix[k]
        try:
            fix[k] = float(v)
        except (TypeError, ValueError):
            raise InvalidParameter(f"fixed {k}={v!r} is not a number") from None
        if not math.isfinite(fix[k]):
            raise InvalidParameter(f"fixed {k}={v!r} must be finite")
    return fix


def _free(free, fix, names, kind):
    """The fitted parameters: ``free`` checked, or every parameter not fixed."""
    if free is None:
        return tuple(k for k in names if k not in fix)
    free = tuple(free)
    for k in free:
        if k not in names:
            raise InvalidParameter(f"cannot fit {k!r}: the {kind} model has parameters {', '.join(names)}")
        if k in fix:
            raise InvalidParameter(f"{k!r} is both fixed and free")
    return free


def _weights(weights, m, order):
    """Weights of the (2, m) residuals, in the order of the sorted data (``order()``: the sorting)."""
    if weights is None:
        return np.ones((2, m))
    W = np.asarray(weights, dtype=float)
    if W.shape == (m,):
        W = np.vstack([W, W])
    if W.shape != (2, m):
        raise InvalidParameter(f"weights have shape {np.shape(weights)}; need ({m},) or (2, {m})")
    if not np.all(np.isfinite(W)) or np.any(W < 0):
        raise InvalidParameter("weights must be finite and >= 0")
    # the data are sorted: sort the user's weights the same way
    return W[:, order()]


def _start(sw, w_om, kind, omega, fix, start, keywords):
    """The recipe the fit starts from; where it does not apply, the lowest-amplitude points and a given U_Y."""
    try:
        return recipe(sw, omega=omega, yield_function=kind, **keywords)
    except InvalidParameter as exc:
        UY_given = fix.get("U_Y", (start or {}).get("U_Y"))
        if UY_given is None:
            raise InvalidParameter(f"{exc}; give a starting value start={{'U_Y': ...}} or fix U_Y") from None
        C = coefficient_of(kind, unit_shape(kind, **keywords))
        k = min(3, len(sw))
        mu0 = float(np.exp(np.mean(np.log(sw.Gp[:k]))))
        eta0 = float(np.exp(np.mean(np.log((sw.Gpp / w_om)[:k]))))
        UYg = float(UY_given)
        gc = UYg * C ** (2.0 / 3.0)
        return RecipeResult(mu0, eta0, UYg, C, gc, mu0 * gc ** 1.5, np.arange(k), np.arange(0), kind, {},
                            (f"recipe not applicable ({exc}); started from the given U_Y",))


def _fit_one(sweep, Gp, Gpp, omega, kind, residuals, weights, model, fix):
    return fit_sweep(sweep, Gp, Gpp, omega=omega, yield_function=kind, residuals=residuals, weights=weights,
                     model=model, fix=fix)


def compare_yield_functions(sweep, Gp=None, Gpp=None, *, kinds=None, omega=1.0, residuals="log", weights=None,
                            model=None, fix=None, executor=None, progress=None):
    """Fit each yield function and rank them by AIC (residual norm and BIC reported as well).

    ``kinds`` defaults to every kind of number parameters of the registry
    (heaviside, linear, power, sin2).
    ``fix`` may map a kind to its fixed parameters, e.g. ``{"linear": {"U_y": 0}}``.
    Returns a list of records sorted by AIC, each with kind, rss, aic, bic,
    delta_aic, akaike_weight, the parameters and the :class:`FitResult` (key ``fit``).
    ``executor`` (a ``concurrent.futures.Executor``) runs the fits side by side, ``progress`` shows a bar
    (:mod:`vep_exact.parallel`, :mod:`vep_exact.progress`); the results do not depend on either.

    Examples
    --------
    Data of the power law h = (U/U_Y)^2: the power law wins against abrupt yielding.

    >>> import numpy as np
    >>> from vep_exact.fitting import model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 40)
    >>> ranked = compare_yield_functions(g, *model_moduli("power", 1.7e3, 30.0, 0.045, g, n=2),
    ...                                  kinds=["heaviside", "power"])
    >>> [(r["kind"], round(r["akaike_weight"], 3)) for r in ranked]
    [('power', 1.0), ('heaviside', 0.0)]
    """
    from ..parallel import map_chunks

    fix = fix or {}
    kinds = list(fit_kinds() if kinds is None else kinds)
    for kind in kinds:
        check_kind(kind)
    fits = map_chunks(_fit_one, [(sweep, Gp, Gpp, omega, kind, residuals, weights, model, fix.get(kind))
                                 for kind in kinds], executor, progress, desc="fits", unit="fit")
    best = min(f.aic for f in fits)
    rel = np.array([math.exp(-0.5 * (f.aic - best)) for f in fits])
    wts = rel / rel.sum()
    out = []
    for f, wt in zip(fits, wts):
        rec = {"kind": f.yield_kind, "free": len(f.free), "rss": f.rss, "aic": f.aic, "bic": f.bic,
               "delta_aic": f.aic - best, "akaike_weight": float(wt)}
        rec.update(f.params)
        rec["fit"] = f
        out.append(rec)
    out.sort(key=lambda r: r["aic"])
    return out
