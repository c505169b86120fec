"""Profile-likelihood confidence intervals of every free parameter of a fit.

For the free parameter i, the internal coordinate z_i is held at a value t and every other
coordinate is refitted (scipy.optimize.least_squares on the reduced vector, within the bounds
lo/hi); with one unknown noise variance per block of residuals profiled out
(:mod:`.likelihood`),

    D_i(t) = min_{z_j, j != i} sum_b n_b log RSS_b(z) - min_z sum_b n_b log RSS_b(z).

The interval at ``level`` is {t : D_i(t) <= q}.  With ``calibration="chi2"``, q = chi2_1(level) (Wilks:
D_i is asymptotically chi-square with one degree of freedom), 3.84 for 95 %.  The default
``calibration="F"`` uses the small-sample threshold q = N log(1 + F_{1,N-p}(level)/(N - p)) (N residuals
of non-zero weight, p free parameters), which tends to chi2_1(level) for large N and makes the interval
of a model linear in its parameters with one block exactly the Student-t interval
z_i +/- t_{N-p} s sqrt(C_ii), s^2 = RSS/(N - p): the ML variance RSS/N of the plain chi-square
threshold makes intervals too short at a few tens of points (about 90 % coverage for a nominal 95 %
at 24 amplitudes of a sweep).  Each end is bracketed by steps of growing size from
the optimum (starting at half the asymptotic standard error) and then root-found by Brent's
method, each evaluation a refit warm-started from the nearest solution.  An end is

* ``"found"``: D_i crosses the threshold there;
* ``"bound"``: D_i stays below it up to the bound of the coordinate (eta = 0, U_y = 0, n = 200...),
  the interval ends at the bound;
* ``"limit"``: it stays below it up to the search limit, the natural value a factor ``search_factor``
  (1e3) away from the optimum: no end;
* ``"failed"``: a refit could not be evaluated.

With several blocks the minimum over the others of sum_b n_b log RSS_b is found by iteratively
reweighted least squares (weights n_b / RSS_b recomputed until they settle: at the fixed point the
gradient of the weighted sum of squares is that of the log likelihood).  For a model linear in its
parameters with one block, D_i(t) = n log(1 + (t - z_i)^2 / (C_ii RSS)) (C = (J^T J)^-1) exactly,
so the interval is z_i +/- sqrt(C_ii RSS (exp(chi2/n) - 1)), which tends to the covariance
interval z_i +/- sqrt(chi2 C_ii RSS/n) for large n.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter, NoConvergence
from .likelihood import Likelihood

__all__ = ["ParameterProfile", "ProfileResult", "profile_likelihood", "chi2_threshold", "f_threshold", "ml_refit"]

_EVAL_ERRORS = (NoConvergence, InvalidParameter, OverflowError, FloatingPointError, ValueError)
#: step multiples of the standard error tried in turn before the steps grow geometrically
_STEPS = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.5, 8.0)


def f_threshold(level, n, p):
    """The small-sample threshold N log(1 + F_{1,N-p}(level)/(N - p)) of D_i (module docstring).

    Examples
    --------
    >>> round(f_threshold(0.95, 48, 3), 4), round(f_threshold(0.95, 10**6, 3), 4)   # -> chi2_1 = 3.8415
    (4.143, 3.8415)
    """
    if not (isinstance(level, (int, float)) and 0 < level < 1):
        raise InvalidParameter(f"level={level!r} must lie strictly between 0 and 1")
    if not n > p:
        raise InvalidParameter(f"{n} residuals for {p} free parameters: no degrees of freedom left")
    from scipy.stats import f as fdist

    return float(n * math.log1p(fdist.ppf(level, 1, n - p) / (n - p)))


def chi2_threshold(level):
    """The chi-square quantile of one degree of freedom at ``level`` (3.841 for 0.95).

    Examples
    --------
    >>> round(chi2_threshold(0.95), 4), round(chi2_threshold(0.6827), 3)
    (3.8415, 1.0)
    """
    if not (isinstance(level, (int, float)) and 0 < level < 1):
        raise InvalidParameter(f"level={level!r} must lie strictly between 0 and 1")
    from scipy.stats import chi2

    return float(chi2.ppf(level, 1))


def problem_of(fit, z=None):
    """(problem, z) of a fit result (its ``problem`` and ``z``) or of a problem and its optimum."""
    if z is None:
        pb, z = getattr(fit, "problem", None), getattr(fit, "z", None)
        if pb is None or z is None:
            raise InvalidParameter("give a fit result with .problem and .z, or a problem and its optimum z")
        return pb, np.asarray(z, dtype=float)
    return fit, np.asarray(z, dtype=float)


def ml_refit(problem, like, z_start, fixed=None, max_nfev=100, iterations=6):
    """The maximum-likelihood z (with z[i] = t held for ``fixed = (i, t)``) from ``z_start``.

    Returns (z, -2 log L).  One block: one least-squares solve; several: iteratively reweighted.

    Examples
    --------
    >>> import numpy as np
    >>> class Line:
    ...     free, lo, hi = ("a", "b"), np.array([-np.inf] * 2), np.array([np.inf] * 2)
    ...     x, y = np.arange(4.0), np.array([0.1, 0.9, 2.1, 2.9])
    ...     def resid(self, z): return z[0] + z[1] * self.x - self.y
    ...     def jac(self, z): return np.column_stack([np.ones(4), self.x])
    >>> z, _ = ml_refit(Line(), Likelihood(Line(), [0, 1]), [0.0, 1.0], fixed=(1, 1.0))
    >>> round(float(z[0]), 12), float(z[1])       # a = mean(y - x) with the slope held at 1
    (0.0, 1.0)
    """
    from scipy.optimize import least_squares

    pb = problem
    k = len(pb.free)
    z_start = np.asarray(z_start, dtype=float).copy()
    if fixed is not None:
        z_start[fixed[0]] = fixed[1]
    others = np.array([j for j in range(k) if fixed is None or j != fixed[0]], dtype=int)
    if others.size == 0:
        return z_start, like(z_start)
    lo, hi = np.asarray(pb.lo, dtype=float)[others], np.asarray(pb.hi, dtype=float)[others]

    def full(x):
        z = z_start.copy()
        z[others] = x
        return z

    x = np.clip(z_start[others], lo, hi)
    w = like.row_weights(pb.resid(full(x))) if len(like.blocks) > 1 else 1.0
    best = None
    for _ in range(iterations if len(like.blocks) > 1 else 1):
        col = np.reshape(w, (-1, 1)) if np.ndim(w) else w

        def fun(v, w=w):
            return w * pb.resid(full(v))

        def jac(v, col=col):
            return col * np.asarray(pb.jac(full(v)), dtype=float)[:, others]

        sol = least_squares(fun, x, jac=jac, bounds=(lo, hi), method="trf", max_nfev=max_nfev)
        x = sol.x
        val = like(full(x))
        if best is None or val < best[1]:
            best = (full(x), val)
        if len(like.blocks) == 1:
            break
        w_new = like.row_weights(pb.resid(full(x)))
        if np.max(np.abs(w_new / w - 1.0)) < 1e-7:
            break
        w = w_new
    return best


@dataclass
class ParameterProfile:
    """The profile likelihood of one parameter.

    Attributes
    ----------
    name : str
    value : float
        The maximum-likelihood value (natural units).
    lower, upper : float
        The interval at ``level`` in natural units (where an end has status "limit", the farthest
        value searched: the interval extends at least that far).
    lower_status, upper_status : {"found", "bound", "limit", "failed"}
    internal : (float, float)
        The interval of the internal coordinate.
    t, delta : ndarray
        The internal values evaluated and D_i there (sorted by t), for plots.
    level : float

    Examples
    --------
    >>> p = ParameterProfile("a", 1.0, 0.5, 1.5, "found", "found", (0.5, 1.5), np.zeros(1), np.zeros(1), 0.95)
    >>> p.status
    'identified'
    """

    name: str
    value: float
    lower: float
    upper: float
    lower_status: str
    upper_status: str
    internal: tuple
    t: np.ndarray = field(repr=False)
    delta: np.ndarray = field(repr=False)
    level: float = 0.95
    notes: tuple = ()

    @property
    def status(self):
        """"identified", "bounded below only", "bounded above only" or "not identified"."""
        lo, hi = self.lower_status == "found", self.upper_status == "found"
        if lo and hi:
            return "identified"
        if lo:
            return "bounded below only"
        if hi:
            return "bounded above only"
        return "not identified"


@dataclass
class ProfileResult:
    """Profiles of the free parameters of a fit: ``profiles[name]``, ``intervals()``.

    Examples
    --------
    >>> r = ProfileResult({}, 0.95, 3.84, 0.0, np.zeros(0))
    >>> r.intervals()
    {}
    """

    profiles: dict
    level: float
    threshold: float
    minimum: float
    z: np.ndarray = field(repr=False)

    def intervals(self):
        """{name: (lower, upper)} in natural units."""
        return {k: (p.lower, p.upper) for k, p in self.profiles.items()}

    def statuses(self):
        """{name: identifiability status}."""
        return {k: p.status for k, p in self.profiles.items()}

    def __getitem__(self, name):
        return self.profiles[name]


def _natural(pb, z, i):
    return float(pb.to_params(z)[pb.free[i]])


class _NaturalOfRatio:
    """The problem in coordinates where the natural value of a ratio parameter can be held fixed.

    A ratio coordinate z_i = U_y/U_Y held fixed while U_Y is refitted profiles the ratio, not U_y.  Here
    z'_i = U_y itself (>= 0) and the slot j of the reference holds w = log(U_Y - U_y/r_max) (r_max the
    ratio's upper bound, 0.98), so U_Y = U_y/r_max + e^w: every (U_y, w) is a feasible point, U_y = 0
    included (then U_Y = e^w), and holding z'_i holds U_y.  Every other coordinate is unchanged; the
    Jacobian by the chain rule.
    """

    def __init__(self, pb, i, j):
        self.pb, self.i, self.j = pb, i, j
        self.free = pb.free
        self.r_max = float(pb.hi[i])
        self.lo = np.array(pb.lo, dtype=float)
        self.hi = np.array(pb.hi, dtype=float)
        self.lo[i], self.hi[i] = 0.0, np.inf
        self.lo[j], self.hi[j] = -np.inf, np.inf
        self.blocks = getattr(pb, "blocks", None)
        self._names = (pb.free[i], pb.free[j])

    def _params(self, zp):
        uy_name, UY_name = self._names
        z = np.array(zp, dtype=float)
        z[self.i] = 0.5 * (self.pb.lo[self.i] + self.pb.hi[self.i])   # a feasible placeholder ratio
        z[self.j] = 0.0
        p = dict(self.pb.to_params(z))
        p[uy_name] = max(float(zp[self.i]), 0.0)
        p[UY_name] = p[uy_name] / self.r_max + math.exp(zp[self.j])
        return p

    def inner(self, zp):
        p = self._params(zp)
        uy_name, UY_name = self._names
        z = np.array(zp, dtype=float)
        z[self.i] = p[uy_name] / p[UY_name]
        z[self.j] = self.pb.coords[UY_name].internal(p, UY_name)
        return z

    def outer(self, z):
        uy_name, UY_name = self._names
        p = self.pb.to_params(z)
        zp = np.array(z, dtype=float)
        zp[self.i] = float(p[uy_name])
        gap = float(p[UY_name]) - float(p[uy_name]) / self.r_max
        zp[self.j] = math.log(max(gap, 1e-300))
        return zp

    def resid(self, zp):
        return self.pb.resid(self.inner(zp))

    def jac(self, zp):
        z = self.inner(zp)
        J = np.asarray(self.pb.jac(z), dtype=float)
        uy_name, UY_name = self._names
        p = self.pb.to_params(z)
        Uy, UY = float(p[uy_name]), float(p[UY_name])
        e_w = math.exp(zp[self.j])
        dUY_dzj = self.pb.coords[UY_name].derivative(p, UY_name)       # d U_Y / d z_j
        M = np.eye(len(self.free))
        # z_i = U_y/U_Y with U_Y = U_y/r_max + e^w; z_j = c(U_Y)
        dUY_dUy, dUY_dw = 1.0 / self.r_max, e_w
        M[self.i, self.i] = 1.0 / UY - Uy / UY ** 2 * dUY_dUy
        M[self.i, self.j] = -Uy / UY ** 2 * dUY_dw
        M[self.j, self.i] = dUY_dUy / dUY_dzj
        M[self.j, self.j] = dUY_dw / dUY_dzj
        return J @ M

    def to_params(self, zp):
        return self.pb.to_params(self.inner(zp))

    def to_internal(self, p):
        return self.outer(self.pb.to_internal(p))


def _ratio_of(pb, i):
    """The index of the free parameter coordinate i is a ratio to, when it is one and that one is free."""
    coords = getattr(pb, "coords", None)
    if not coords:
        return None
    ref = getattr(coords.get(pb.free[i]), "relative_to", None)
    return pb.free.index(ref) if ref in pb.free else None


class _Side:
    """The search of one end of the interval of coordinate i (direction s = +1 or -1)."""

    def __init__(self, pb, like, z0, d0, i, s, se, q, factor, max_nfev):
        self.pb, self.like, self.z0, self.d0 = pb, like, z0, d0
        self.i, self.s, self.se, self.q, self.factor, self.max_nfev = i, s, se, q, factor, max_nfev
        self.points = {0.0: (z0.copy(), 0.0)}
        self.v0 = _natural(pb, z0, i)

    def evaluate(self, t):
        """D_i at z_i = z0_i + t, warm-started from the nearest point already solved."""
        if t in self.points:
            return self.points[t][1]
        near = min(self.points, key=lambda u: abs(u - t))
        z, val = ml_refit(self.pb, self.like, self.points[near][0], (self.i, self.z0[self.i] + t), self.max_nfev)
        d = val - self.d0
        self.points[t] = (z, d)
        return d

    def beyond_limit(self, t):
        v = _natural(self.pb, self.points[t][0], self.i)
        natural = self.z0[self.i] == self.v0          # the coordinate is the natural value itself (U_y)
        if self.v0 != 0 and v / self.v0 > 0 and not (natural and abs(self.v0) <= self.se):
            # a factor away from the optimum (not for a natural value near zero: there, steps of se)
            r = abs(v / self.v0)
            return r > self.factor or r < 1.0 / self.factor
        return abs(t) > self.factor * max(self.se, abs(self.z0[self.i]))

    def run(self):
        """(t_end, status)."""
        from scipy.optimize import brentq

        i, s = self.i, self.s
        bound = (self.pb.hi if s > 0 else self.pb.lo)[i] - self.z0[i]
        prev, k = 0.0, 0
        while True:
            c = _STEPS[k] if k < len(_STEPS) else _STEPS[-1] * 1.5 ** (k - len(_STEPS) + 1)
            k += 1
            t = s * c * self.se
            at_bound = np.isfinite(bound) and abs(t) >= abs(bound)
            if at_bound:
                t = float(bound)
            try:
                d = self.evaluate(t)
            except _EVAL_ERRORS:
                return prev, "failed"
            if not math.isfinite(d):
                return prev, "failed"
            if d > self.q:
                try:
                    root = brentq(lambda u: self.evaluate(u) - self.q, prev, t, xtol=1e-6 * self.se, rtol=1e-12,
                                  maxiter=60)
                except (_EVAL_ERRORS + (RuntimeError,)):
                    return prev, "failed"
                return float(root), "found"
            prev = t
            if at_bound:
                return t, "bound"
            if self.beyond_limit(t) or k > 200:
                return t, "limit"


def profile_likelihood(fit, z=None, *, level=0.95, names=None, search_factor=1e3, max_nfev=100, calibration="F"):
    """Profile-likelihood intervals of the free parameters of a fit (module docstring).

    Parameters
    ----------
    fit : FitResult or problem
        A result with ``problem`` and ``z`` (:func:`~.fit.fit_sweep`), or a problem, then give ``z``.
    z : array, optional
        The optimum of ``problem`` in its internal coordinates.
    level : float
        Confidence level (default 0.95).
    names : iterable of str, optional
        The parameters to profile (default every free one).
    search_factor : float
        An end is searched up to the natural value a factor ``search_factor`` from the optimum.
    calibration : {"F", "chi2"}
        The threshold of the profile (module docstring): the small-sample F form (default) or the
        asymptotic chi-square quantile.

    Returns
    -------
    ProfileResult

    Examples
    --------
    A straight line: the profile interval is the Student-t interval a +/- t_{n-2} s sqrt(C_aa), and with
    ``calibration="chi2"`` a +/- sqrt(C_aa RSS (exp(chi2/n) - 1)).

    >>> import numpy as np
    >>> class Line:
    ...     free, lo, hi = ("a", "b"), np.array([-np.inf] * 2), np.array([np.inf] * 2)
    ...     x = np.arange(6.0); y = 1 + 2 * x + np.array([0.1, -0.2, 0.05, 0.1, -0.1, 0.03])
    ...     def resid(self, z): return z[0] + z[1] * self.x - self.y
    ...     def jac(self, z): return np.column_stack([np.ones(6), self.x])
    ...     def to_params(self, z): return {"a": z[0], "b": z[1]}
    >>> pb = Line(); A = pb.jac(None); zh = np.linalg.lstsq(A, pb.y, rcond=None)[0]
    >>> from scipy.stats import t
    >>> rss = float(np.sum(pb.resid(zh) ** 2)); C = np.linalg.inv(A.T @ A)
    >>> lo, hi = profile_likelihood(pb, zh).intervals()["a"]
    >>> half = t.ppf(0.975, 4) * np.sqrt(rss / 4 * C[0, 0])
    >>> bool(abs(lo - (zh[0] - half)) < 1e-8 and abs(hi - (zh[0] + half)) < 1e-8)
    True
    >>> res = profile_likelihood(pb, zh, calibration="chi2")
    >>> half = np.sqrt(C[0, 0] * rss * np.expm1(chi2_threshold(0.95) / 6))
    >>> lo, hi = res.intervals()["a"]
    >>> bool(abs(lo - (zh[0] - half)) < 1e-8 and abs(hi - (zh[0] + half)) < 1e-8), res["a"].status
    (True, 'identified')
    """
    pb, z_hat = problem_of(fit, z)
    if not (search_factor > 1):
        raise InvalidParameter(f"search_factor={search_factor!r} must be > 1")
    like = Likelihood(pb, z_hat)
    if calibration == "F":
        q = f_threshold(level, int(like.counts.sum()), len(pb.free))
    elif calibration == "chi2":
        q = chi2_threshold(level)
    else:
        raise InvalidParameter(f"calibration={calibration!r} must be 'F' or 'chi2'")
    z0, d0 = ml_refit(pb, like, z_hat, None, max_nfev)
    if d0 > like.value:
        z0, d0 = z_hat, like.value
    cov = Likelihood(pb, z0).covariance()
    free = tuple(pb.free)
    names = free if names is None else tuple(names)
    out = {}
    for name in names:
        if name not in free:
            raise InvalidParameter(f"cannot profile {name!r}: the free parameters are {', '.join(free)}")
        i = free.index(name)
        pb_i, like_i, z0_i, d0_i, cov_i = pb, like, z0, d0, cov
        j = _ratio_of(pb, i)
        if j is not None:
            # a ratio coordinate (U_y/U_Y): profile the natural value, not the ratio
            pb_i = _NaturalOfRatio(pb, i, j)
            z0_i = pb_i.outer(z0)
            like_i = Likelihood(pb_i, z0_i)
            d0_i = like_i.value
            cov_i = like_i.covariance()
        out[name] = _profile_one(pb_i, like_i, z0_i, d0_i, cov_i, i, name, q, search_factor, max_nfev, level)
    return ProfileResult(out, level, q, d0, z0)


def _profile_one(pb, like, z0, d0, cov, i, name, q, search_factor, max_nfev, level):
    """The profile of coordinate i of pb from its optimum z0 (-2 log L = d0 there)."""
    v = cov[i, i]
    se = math.sqrt(v) if np.isfinite(v) and v > 0 else 0.1 * max(1.0, abs(z0[i]))
    span = pb.hi[i] - pb.lo[i]
    if np.isfinite(span):
        se = min(se, 0.25 * span)
    ends, pts, notes = {}, {}, []
    for s in (-1, 1):
        side = _Side(pb, like, z0, d0, i, s, se, q, search_factor, max_nfev)
        t, status = side.run()
        if t not in side.points:  # Brent's last estimate need not be a point it evaluated
            try:
                side.evaluate(t)
            except _EVAL_ERRORS:
                status = "failed"
        zt = side.points[t][0] if t in side.points else z0
        ends[s] = (z0[i] + t, _natural(pb, zt, i), status)
        pts.update(side.points)
    ts = np.array(sorted(pts))
    ds = np.array([pts[t][1] for t in ts])
    if ds.min() < -1e-6:
        notes.append(f"the profile of {name} went {-ds.min():.3g} below the optimum: the fit was not at the "
                     "maximum likelihood")
    (zl, nl, sl), (zu, nu, su) = ends[-1], ends[1]
    if nl > nu:  # a decreasing natural value of the coordinate
        nl, nu, sl, su = nu, nl, su, sl
    return ParameterProfile(name, _natural(pb, z0, i), nl, nu, sl, su, (zl, zu), z0[i] + ts, ds, level,
                            tuple(notes))
