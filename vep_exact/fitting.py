"""Material parameters from an amplitude sweep: the paper's graphical recipe and a least-squares fit.

Paper section "Comparison with experiments on emulsions and foams": mu is read
from the low-amplitude plateau of G', eta from the low-amplitude value (or the
minimum) of G'', and U_Y from the intersection of the G' plateau with its
large-amplitude power law G' ~ gamma^(-3/2).  Two corrections to the printed
text are built in (see docs/errata.md):

* the viscous loss modulus is ``eta * omega`` (sigma = mu U + eta d(eps)/dt
  with eps = gamma sin(omega t)); eqs. ``eq:G-low-amplitude`` and
  ``eq:Gsecondhigh`` print ``G'' = eta``, which holds only for omega = 1 rad/s;
* the large-amplitude asymptote of G' for the Heaviside yield function is
  ``G' ~ (16 / (3 pi)) mu (U_Y/gamma)^(3/2)`` (expand the exact
  ``G' = mu (x - sin x)/(2 pi)``, ``x = 4 asin(sqrt(U_Y/gamma))``, to order
  x^3), not the printed ``4/pi`` (eq. ``eq:Gsecondhigh``).

Asymptotic coefficient for any yield function (derived here, see
:func:`asymptotic_coefficient`): at large amplitude the cycle is a square wave
of height U_Y except within a strain O(U_Y) of each reversal, so

    C = (sqrt(2)/pi) [ 4/3 + 2 int_0^1 sqrt(1 + F(x)) dx ],

with F(x) = (1/U_Y) int_0^{x U_Y} dU / (1 - h(U)) the loading strain from
U = 0 to x U_Y in units of U_Y (eq. ``gamma_(U)``).  Heaviside: F(x) = x and
C = 16/(3 pi).  Consequently the plateau mu and the power law C mu
(U_Y/gamma)^(3/2) cross at gamma_c = C^(2/3) U_Y, not at U_Y: the recipe
returns U_Y = gamma_c / C^(2/3).

The fit (:func:`fit_sweep`) adjusts the exact model (:mod:`vep_exact.cycle_moduli`)
to G' and G'' together; :func:`compare_yield_functions` ranks yield functions
by AIC/BIC.  scipy and matplotlib are imported only when needed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .errors import InvalidParameter, NoConvergence
from .sweepio import Sweep

__all__ = [
    "asymptotic_coefficient",
    "HEAVISIDE_COEFFICIENT",
    "PRINTED_COEFFICIENT",
    "RecipeResult",
    "recipe",
    "FitResult",
    "fit_sweep",
    "compare_yield_functions",
    "make_yield_function",
    "model_moduli",
    "YIELD_PARAMETERS",
]

#: large-amplitude coefficient of G' for the Heaviside yield function, 16/(3 pi)
HEAVISIDE_COEFFICIENT = 16.0 / (3.0 * math.pi)
#: the coefficient printed in the paper's eq. ``eq:Gsecondhigh`` (a slip)
PRINTED_COEFFICIENT = 4.0 / math.pi

#: shape parameters of each built-in yield function beyond U_Y, with their defaults
YIELD_PARAMETERS = {"heaviside": {}, "linear": {"U_y": 0.0}, "power": {"n": 2.0}, "sin2": {}}


# ----------------------------------------------------------------------------- yield functions
def make_yield_function(kind, U_Y, U_y=None, n=None):
    """A built-in yield function from its kind and parameters.

    Parameters
    ----------
    kind : {"heaviside", "linear", "power", "sin2"}
    U_Y : float > 0
        Saturation yield.
    U_y : float, optional
        Plasticity yield of ``linear`` (default 0), ``0 <= U_y < U_Y``.
    n : float, optional
        Exponent of ``power`` (default 2).
    """
    from .families import Heaviside, Linear, PowerLaw, Sin2

    if kind not in YIELD_PARAMETERS:
        raise InvalidParameter(f"yield function {kind!r} must be one of {', '.join(YIELD_PARAMETERS)}")
    if kind != "linear" and U_y is not None:
        raise InvalidParameter(f"U_y goes with the linear yield function, not {kind}")
    if kind != "power" and n is not None:
        raise InvalidParameter(f"n goes with the power yield function, not {kind}")
    if kind == "heaviside":
        return Heaviside(float(U_Y))
    if kind == "linear":
        return Linear(float(U_Y), float(U_y) if U_y is not None else 0.0)
    if kind == "power":
        return PowerLaw(float(U_Y), float(n) if n is not None else 2.0)
    return Sin2(float(U_Y))


_C_CACHE: dict = {}


def asymptotic_coefficient(yield_function="heaviside", *, U_y_ratio=None, n=None):
    """Coefficient C of the large-amplitude storage modulus G' ~ C mu (U_Y/gamma)^(3/2).

    Derivation (corrects eq. ``eq:Gsecondhigh``).  For gamma >> U_Y write the
    descending half-cycle as eps = gamma cos(phi), 0 <= phi <= pi; U is a
    function g(s) of s = gamma - eps only (eq. ``eq-evol-u-smooth``), with
    g -> -U_Y once s >> U_Y.  Then, to leading order in U_Y/gamma,

        G' = (2 mu / (pi gamma)) int_0^pi (g + U_Y) cos(phi) dphi
           = (sqrt(2) mu / (pi gamma^(3/2))) int_0^inf (g(s) + U_Y) s^(-1/2) ds,

    and an integration by parts in U (s = U_Y - U for U > 0, s = U_Y + F(|U|)
    below) gives C = (sqrt(2)/pi) [4/3 + 2 int_0^1 sqrt(1 + F(x)) dx],
    F the loading strain from 0 to x U_Y in units of U_Y (eq. ``gamma_(U)``).

    Parameters
    ----------
    yield_function : str or YieldFunction
        A kind (``"heaviside"``, ``"linear"``, ``"power"``, ``"sin2"``; then
        ``U_y_ratio`` = U_y/U_Y, default 0, or ``n``, default 2) or a yield
        function object (its own U_Y and shape are used).

    Returns
    -------
    float

    Examples
    --------
    >>> round(asymptotic_coefficient("heaviside") * 3 * math.pi / 16, 12)
    1.0
    >>> round(asymptotic_coefficient("power", n=2), 4)
    1.7565
    """
    from .families import YieldFunction

    if isinstance(yield_function, YieldFunction):
        yf = yield_function
        key = None
    else:
        kind = str(yield_function)
        if kind == "heaviside":
            return HEAVISIDE_COEFFICIENT
        if kind == "linear":
            q = 0.0 if U_y_ratio is None else float(U_y_ratio)
            if not 0 <= q < 1:
                raise InvalidParameter(f"U_y_ratio={U_y_ratio!r} must satisfy 0 <= U_y/U_Y < 1")
            yf = make_yield_function("linear", 1.0, U_y=q)
        elif kind == "power":
            yf = make_yield_function("power", 1.0, n=2.0 if n is None else n)
        elif kind == "sin2":
            yf = make_yield_function("sin2", 1.0)
        else:
            raise InvalidParameter(f"yield function {kind!r} must be one of {', '.join(YIELD_PARAMETERS)}")
        key = (kind, U_y_ratio, n)
        if key in _C_CACHE:
            return _C_CACHE[key]
    from scipy.integrate import quad

    UY = float(yf.U_Y)

    def integrand(t):
        # x = 1 - t^2 removes the endpoint singularity of F at x -> 1
        u = UY * (1.0 - t * t)
        F = float(yf.loading_strain(0.0, u)) / UY
        return 2.0 * t * math.sqrt(1.0 + F)

    J, err = quad(integrand, 0.0, 1.0, limit=200, epsabs=1e-13, epsrel=1e-12)
    C = math.sqrt(2.0) / math.pi * (4.0 / 3.0 + 2.0 * J)
    if key is not None:
        _C_CACHE[key] = C
    return C


# ----------------------------------------------------------------------------- the recipe
@dataclass(frozen=True)
class RecipeResult:
    """Parameters read from a sweep without fitting (paper, "Comparison with experiments").

    Attributes
    ----------
    mu, eta, U_Y : float
        Shear modulus (Pa), viscosity (Pa s), saturation yield.
    coefficient : float
        The C used in G' ~ C mu (U_Y/gamma)^(3/2).
    crossing : float
        gamma_c where the plateau mu meets the power law (= C^(2/3) U_Y).
    amplitude : float
        A in G' = A gamma^(-3/2), fitted on the large-amplitude points.
    plateau_points, power_points : ndarray of int
        Indices (into the sorted sweep) of the points used.
    yield_kind : str
    shape : dict
        The shape parameters assumed (U_y or n).
    notes : tuple of str
    slope : float
        Diagnostic: the log-log slope of G' fitted freely on the power-law points
        (the model predicts -3/2 at large amplitude; a note is added when it is off by more than 0.25).
    """

    mu: float
    eta: float
    U_Y: float
    coefficient: float
    crossing: float
    amplitude: float
    plateau_points: np.ndarray
    power_points: np.ndarray
    yield_kind: str = "heaviside"
    shape: dict = field(default_factory=dict)
    notes: tuple = ()
    slope: float = -1.5

    def params(self):
        """The parameters as a dict (mu, eta, U_Y and the shape parameters)."""
        d = {"mu": self.mu, "eta": self.eta, "U_Y": self.U_Y}
        d.update(self.shape)
        return d

    def material(self):
        """The :class:`~vep_exact.material.Material` these parameters describe."""
        from .material import Material

        return Material(self.mu, self.eta, make_yield_function(self.yield_kind, self.U_Y, **self._shape_kw()))

    def _shape_kw(self):
        return {k: v for k, v in self.shape.items()}


def _as_sweep(sweep, Gp=None, Gpp=None, omega=None):
    if isinstance(sweep, Sweep):
        if Gp is not None or Gpp is not None:
            raise InvalidParameter("give either a Sweep or the arrays gamma, Gp, Gpp")
        return sweep
    if Gp is None or Gpp is None:
        raise InvalidParameter("give a Sweep or the arrays gamma, Gp, Gpp")
    om = None if omega is None or np.ndim(omega) == 0 else np.asarray(omega, dtype=float)
    return Sweep(np.asarray(sweep, dtype=float), np.asarray(Gp, dtype=float), np.asarray(Gpp, dtype=float), om)


def _check_kind(kind):
    if kind not in YIELD_PARAMETERS:
        raise InvalidParameter(f"yield function {kind!r} must be one of {', '.join(YIELD_PARAMETERS)}")


def recipe(sweep, Gp=None, Gpp=None, *, omega=1.0, yield_function="heaviside", U_y_ratio=0.0, n=2.0,
           eta_from="low", plateau_points=3, power_factor=4.0, min_power_points=2):
    """The paper's reading of mu, eta and U_Y off an amplitude sweep, with the corrected coefficient.

    Parameters
    ----------
    sweep : Sweep or array
        The sweep, or the strain amplitudes (then give ``Gp`` and ``Gpp``).
    omega : float
        Pulsation (rad/s) used when the sweep has no frequency column (default 1).
    yield_function : str
        The yield function whose asymptotic coefficient C is used (see
        :func:`asymptotic_coefficient`); ``U_y_ratio`` (linear) and ``n``
        (power) give its shape.
    eta_from : {"low", "min"}
        eta = G''/omega averaged over the ``plateau_points`` lowest amplitudes
        ("low", paper default) or its minimum over the sweep ("min", the
        paper's choice for the emulsion of its Fig. 5).
    plateau_points : int
        Number of lowest-amplitude points averaged (geometric mean) for mu and eta.
    power_factor : float
        The power law is fitted (slope fixed to -3/2) on the points with
        gamma >= power_factor * gamma_c, gamma_c found iteratively; if fewer
        than ``min_power_points`` qualify, the ``min_power_points`` largest
        amplitudes are used and a note says so.

    Returns
    -------
    RecipeResult

    Examples
    --------
    The emulsion of the paper's Fig. 5 (mu = 1.7e3 Pa, eta = 30 Pa s, U_Y = 0.045, h = (U/U_Y)^2):

    >>> g = 0.045 * np.geomspace(1e-2, 50, 40)
    >>> gp, gpp = model_moduli("power", 1.7e3, 30.0, 0.045, g, n=2)
    >>> r = recipe(g, gp, gpp, yield_function="power", n=2)
    >>> round(r.mu), round(r.eta, 1), round(r.U_Y, 4)
    (1700, 30.0, 0.0443)
    """
    sw = _as_sweep(sweep, Gp, Gpp).sorted()
    _check_kind(yield_function)
    if eta_from not in ("low", "min"):
        raise InvalidParameter(f"eta_from={eta_from!r} must be 'low' or 'min'")
    k = int(plateau_points)
    if k < 1:
        raise InvalidParameter(f"plateau_points={plateau_points!r} must be >= 1")
    m = len(sw)
    if m < k + min_power_points:
        raise InvalidParameter(f"the sweep has {m} points; the recipe needs at least "
                               f"{k + min_power_points} (plateau_points + min_power_points)")
    if not power_factor > 0:
        raise InvalidParameter(f"power_factor={power_factor!r} must be > 0")
    w = sw.omega_or(omega)
    shape = {}
    if yield_function == "linear":
        q = float(U_y_ratio)
        if not 0 <= q < 1:
            raise InvalidParameter(f"U_y_ratio={U_y_ratio!r} must satisfy 0 <= U_y/U_Y < 1")
        C = asymptotic_coefficient("linear", U_y_ratio=q)
    elif yield_function == "power":
        C = asymptotic_coefficient("power", n=float(n))
        shape = {"n": float(n)}
    else:
        C = asymptotic_coefficient(yield_function)
    low = np.arange(k)
    mu = float(np.exp(np.mean(np.log(sw.Gp[low]))))
    ratio = sw.Gpp / w
    eta = float(np.exp(np.mean(np.log(ratio[low])))) if eta_from == "low" else float(np.min(ratio))
    notes = []
    # power law with slope -3/2: log A = mean(log G' + 1.5 log gamma) over the selected points
    sel = np.arange(m - min_power_points, m)
    for _ in range(50):
        A = float(np.exp(np.mean(np.log(sw.Gp[sel]) + 1.5 * np.log(sw.gamma[sel]))))
        gc = (A / mu) ** (2.0 / 3.0)
        new = np.nonzero(sw.gamma >= power_factor * gc)[0]
        new = new[new >= k]
        if new.size < min_power_points:
            new = np.arange(m - min_power_points, m)
            if not notes:
                notes.append(f"fewer than {min_power_points} points beyond {power_factor:g} gamma_c: the power law "
                             f"uses the {min_power_points} largest amplitudes")
        if np.array_equal(new, sel):
            break
        sel = new
    frac = float(np.max(sw.Gp[sel]) / mu)
    if frac > 0.5:
        raise InvalidParameter("the sweep does not reach the large-amplitude regime (G' at the largest "
                               f"amplitudes is still {frac:.0%} of the plateau; the recipe needs G' < 50 %)")
    if gc >= sw.gamma[-1]:
        raise InvalidParameter("the sweep does not reach the large-amplitude regime "
                               f"(estimated crossing {gc:.3g} >= largest amplitude {sw.gamma[-1]:.3g})")
    if gc <= sw.gamma[k - 1]:
        notes.append("the estimated crossing lies inside the points averaged for the plateau")
    U_Y = gc / C ** (2.0 / 3.0)
    if sel.size >= 2 and np.ptp(np.log(sw.gamma[sel])) > 0:
        slope = float(np.polyfit(np.log(sw.gamma[sel]), np.log(sw.Gp[sel]), 1)[0])
    else:
        slope = -1.5
    if abs(slope + 1.5) > 0.25:
        notes.append(f"the large-amplitude slope of G' is {slope:.2f}, not the model's -3/2")
    if yield_function == "linear":
        shape = {"U_y": float(U_y_ratio) * U_Y}
    return RecipeResult(mu, eta, U_Y, C, gc, A, low, sel, yield_function, shape, tuple(notes), slope)


# ----------------------------------------------------------------------------- the model
def model_moduli(kind, mu, eta, U_Y, gamma, omega=1.0, *, U_y=None, n=None, model=None):
    """G'(gamma) and G''(gamma) of the exact model (float64 arrays).

    Uses two exact properties of the model: U depends on the strain path only,
    so G' and the plastic part of G'' do not depend on eta or omega, and the
    viscous stress eta d(eps)/dt adds exactly eta*omega to G''; and every
    built-in yield function depends on U/U_Y only (with U_y/U_Y fixed), so
    G'/mu and (G'' - eta omega)/mu are functions of gamma/U_Y.  The cycle is
    computed once by :func:`vep_exact.cycle_moduli.moduli` for mu = 1,
    eta = 0, U_Y = 1 at gamma/U_Y.

    ``model``, if given, replaces that call: ``model(material, x)`` returns
    (G', G'') of ``material`` (mu = 1, eta = 0, U_Y = 1) at the amplitudes x.
    """
    gamma = np.asarray(gamma, dtype=float)
    x = gamma / float(U_Y)
    q = None if U_y is None else float(U_y) / float(U_Y)
    gp, gpp = _unit_moduli(kind, x, q, n, model)
    return float(mu) * gp, float(mu) * gpp + float(eta) * np.asarray(omega, dtype=float)


def _unit_moduli(kind, x, q, n, model=None):
    """(G'/mu, G''_plastic/mu) at x = gamma/U_Y for U_Y = 1 (shape q = U_y/U_Y or n)."""
    from .material import Material

    unit = Material(1.0, 0.0, make_yield_function(kind, 1.0, U_y=q, n=n))
    if model is None:
        from .cycle_moduli import moduli

        res = moduli(unit, x)
        gp, gpp = np.asarray(res.storage, dtype=float), np.asarray(res.loss, dtype=float)
    else:
        gp, gpp = model(unit, x)
        gp, gpp = np.asarray(gp, dtype=float), np.asarray(gpp, dtype=float)
    if not (np.all(np.isfinite(gp)) and np.all(np.isfinite(gpp))):
        raise NoConvergence(f"the moduli of the {kind} model are not finite at some amplitude "
                            f"(U_y/U_Y={q}, n={n})")
    return gp, gpp


# ----------------------------------------------------------------------------- the fit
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

    @property
    def n_data(self):
        """Number of residuals (2 per point, including any of zero weight)."""
        return 2 * self.gamma.size

    @property
    def dof(self):
        return self.n_data - len(self.free)

    def material(self):
        """The fitted :class:`~vep_exact.material.Material`."""
        from .material import Material

        p = self.params
        yf = make_yield_function(self.yield_kind, p["U_Y"], U_y=p.get("U_y"), n=p.get("n"))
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
        return plot_fit(self, path=path, ax=ax)


_ALL_PARAMS = ("mu", "eta", "U_Y", "U_y", "n")


def _parameter_names(kind):
    return ("mu", "eta", "U_Y") + tuple(YIELD_PARAMETERS[kind])


def fit_sweep(sweep, Gp=None, Gpp=None, *, omega=1.0, yield_function="heaviside", fix=None, free=None,
              start=None, residuals="log", weights=None, model=None, U_y_ratio=0.0, n=2.0, max_nfev=200):
    """Fit the exact model to G' and G'' of an amplitude sweep (scipy.optimize.least_squares).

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
    from scipy.optimize import least_squares

    sw = _as_sweep(sweep, Gp, Gpp).sorted()
    _check_kind(yield_function)
    kind = yield_function
    if residuals not in ("log", "relative"):
        raise InvalidParameter(f"residuals={residuals!r} must be 'log' or 'relative'")
    names = _parameter_names(kind)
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
    if free is None:
        free = tuple(k for k in names if k not in fix)
    else:
        free = tuple(free)
        for k in free:
            if k not in names:
                raise InvalidParameter(f"cannot fit {k!r}: the {kind} model has parameters {', '.join(names)}")
            if k in fix:
                raise InvalidParameter(f"{k!r} is both fixed and free")
    m = len(sw)
    if 2 * m <= len(free):
        raise InvalidParameter(f"{m} points give {2 * m} residuals: too few for {len(free)} free parameters")
    w_om = sw.omega_or(omega)
    # weights
    if weights is None:
        W = np.ones((2, m))
    else:
        W = np.asarray(weights, dtype=float)
        if W.shape == (m,):
            W = np.vstack([W, W])
        if W.shape != (2, m):
            raise InvalidParameter(f"weights have shape {np.shape(weights)}; need ({m},) or (2, {m})")
        if not np.all(np.isfinite(W)) or np.any(W < 0):
            raise InvalidParameter("weights must be finite and >= 0")
        # the data are sorted: sort the user's weights the same way
        order = np.argsort(_as_sweep(sweep, Gp, Gpp).gamma, kind="stable")
        W = W[:, order]
    sqW = np.sqrt(W)

    # starting point: the recipe, then the user's start, then the fixed values
    q0 = fix.get("U_y", None)
    ratio = U_y_ratio if q0 is None or "U_Y" not in fix else q0 / fix["U_Y"]
    try:
        rec = recipe(sw, omega=omega, yield_function=kind, U_y_ratio=ratio, n=fix.get("n", n))
    except InvalidParameter as exc:
        UY_given = fix.get("U_Y", (start or {}).get("U_Y"))
        if UY_given is None:
            raise InvalidParameter(f"{exc}; give a starting value start={{'U_Y': ...}} or fix U_Y") from None
        # start from the lowest-amplitude points and the given U_Y
        C = asymptotic_coefficient(kind, **({"U_y_ratio": ratio} if kind == "linear" else
                                            {"n": fix.get("n", n)} if kind == "power" else {}))
        k = min(3, len(sw))
        mu0 = float(np.exp(np.mean(np.log(sw.Gp[:k]))))
        eta0 = float(np.exp(np.mean(np.log((sw.Gpp / w_om)[:k]))))
        UYg = float(UY_given)
        gc = UYg * C ** (2.0 / 3.0)
        rec = RecipeResult(mu0, eta0, UYg, C, gc, mu0 * gc ** 1.5, np.arange(k), np.arange(0), kind, {},
                           (f"recipe not applicable ({exc}); started from the given U_Y",))
    p0 = {"mu": rec.mu, "eta": rec.eta, "U_Y": rec.U_Y}
    if kind == "linear":
        p0["U_y"] = float(U_y_ratio) * rec.U_Y
    if kind == "power":
        p0["n"] = float(fix.get("n", n))
    if start:
        for k, v in start.items():
            if k not in names:
                raise InvalidParameter(f"start value for unknown parameter {k!r}")
            p0[k] = float(v)
    p0.update(fix)
    for k in ("mu", "U_Y"):
        if not p0[k] > 0:
            raise InvalidParameter(f"{k}={p0[k]!r} must be > 0")
    if p0["eta"] < 0:
        raise InvalidParameter(f"eta={p0['eta']!r} must be >= 0")
    if kind == "linear" and not 0 <= p0["U_y"] < p0["U_Y"]:
        if "U_y" in fix:
            raise InvalidParameter(f"U_y={p0['U_y']!r} must satisfy 0 <= U_y < U_Y={p0['U_Y']!r}")
        p0["U_y"] = 0.0
    if kind == "power" and not p0["n"] > 0:
        raise InvalidParameter(f"n={p0['n']!r} must be > 0")
    eta_scale = max(p0["eta"], 1e-6 * p0["mu"] / float(np.median(w_om)))

    # internal coordinates
    Q_MAX, N_MIN, N_MAX = 0.98, 0.05, 200.0

    def to_internal(p):
        out = []
        for k in free:
            if k == "mu":
                out.append(math.log(p["mu"]))
            elif k == "eta":
                out.append(p["eta"] / eta_scale)
            elif k == "U_Y":
                out.append(math.log(p["U_Y"]))
            elif k == "U_y":
                out.append(min(max(p["U_y"] / p["U_Y"], 0.0), Q_MAX))
            elif k == "n":
                out.append(math.log(min(max(p["n"], N_MIN), N_MAX)))
        return np.array(out)

    def to_params(z):
        p = dict(p0)
        q = None
        for k, v in zip(free, z):
            v = float(v)
            if k == "mu":
                p["mu"] = math.exp(min(max(v, -700.0), 700.0))
            elif k == "eta":
                p["eta"] = v * eta_scale
            elif k == "U_Y":
                p["U_Y"] = math.exp(min(max(v, -700.0), 700.0))
            elif k == "U_y":
                q = v
            elif k == "n":
                p["n"] = math.exp(v)
        if kind == "linear" and "U_y" in free:
            p["U_y"] = q * p["U_Y"]
        return p

    lo, hi = [], []
    for k in free:
        if k == "eta":
            lo.append(0.0)
            hi.append(np.inf)
        elif k == "U_y":
            lo.append(0.0)
            hi.append(Q_MAX)
        elif k == "n":
            lo.append(math.log(N_MIN))
            hi.append(math.log(N_MAX))
        else:
            lo.append(-np.inf)
            hi.append(np.inf)
    lo, hi = np.array(lo), np.array(hi)

    cache = {}

    def unit(z):
        """(p, f1, f2): parameters and the normalised moduli at x = gamma/U_Y (cached per z)."""
        key = tuple(np.asarray(z, dtype=float).tolist())
        if key not in cache:
            p = to_params(z)
            q = p["U_y"] / p["U_Y"] if kind == "linear" else None
            f1, f2 = _unit_moduli(kind, sw.gamma / p["U_Y"], q, p.get("n"), model)
            if len(cache) > 64:
                cache.clear()
            cache[key] = (p, f1, f2)
        return cache[key]

    def _scale(gp, gpp):
        # d(residual)/d(model) for each row
        if residuals == "log":
            return 1.0 / np.maximum(gp, 1e-300), 1.0 / np.maximum(gpp, 1e-300)
        return 1.0 / sw.Gp, 1.0 / sw.Gpp

    def resid(z):
        p = to_params(z)
        if kind == "linear" and not p["U_y"] < p["U_Y"]:
            return np.full(2 * m, 1e3)
        try:
            p, f1, f2 = unit(z)
        except (NoConvergence, InvalidParameter, OverflowError, FloatingPointError) as exc:
            # a trial point where the model cannot be evaluated: a large residual makes the
            # trust-region step be rejected (the start and the solution are checked separately)
            failed_points.append(str(exc))
            return np.full(2 * m, 1e3)
        gp, gpp = p["mu"] * f1, p["mu"] * f2 + p["eta"] * w_om
        if residuals == "log":
            with np.errstate(divide="ignore", invalid="ignore"):
                r = np.vstack([np.log(np.maximum(gp, 1e-300) / sw.Gp), np.log(np.maximum(gpp, 1e-300) / sw.Gpp)])
        else:
            r = np.vstack([(gp - sw.Gp) / sw.Gp, (gpp - sw.Gpp) / sw.Gpp])
        return (sqW * r).ravel()

    failed_points = []
    H = 1e-7  # forward-difference step for the nonlinear parameters (the moduli are exact to ~1e-15)

    def jac(z):
        """Jacobian: mu and eta analytically (the model is linear in them), U_Y and the shape by one
        extra model evaluation each."""
        z = np.asarray(z, dtype=float)
        p, f1, f2 = unit(z)
        gp, gpp = p["mu"] * f1, p["mu"] * f2 + p["eta"] * w_om
        s1, s2 = _scale(gp, gpp)
        J = np.zeros((2, m, len(free)))
        for i, k in enumerate(free):
            if k == "mu":
                J[0, :, i] = s1 * gp
                J[1, :, i] = s2 * p["mu"] * f2
            elif k == "eta":
                J[1, :, i] = s2 * eta_scale * w_om
            else:
                step = H if k != "U_y" else (H if z[i] + H <= Q_MAX else -H)
                z2 = z.copy()
                z2[i] += step
                try:
                    p2, g1, g2 = unit(z2)
                except (NoConvergence, InvalidParameter, OverflowError, FloatingPointError):
                    step = -step
                    z2 = z.copy()
                    z2[i] += step
                    p2, g1, g2 = unit(z2)
                J[0, :, i] = s1 * p["mu"] * (g1 - f1) / step
                J[1, :, i] = s2 * p["mu"] * (g2 - f2) / step
        return (sqW[:, :, None] * J).reshape(2 * m, len(free))

    z0 = np.clip(to_internal(p0), lo, hi)
    # shape parameters: several starts unless the user gave one (the cost is not convex in U_y/U_Y or n,
    # and U_y = 0 is a bound where the fit can stall)
    starts = [z0]
    user_start = set(start or ())
    if "U_y" in free and "U_y" not in user_start:
        i = free.index("U_y")
        starts = []
        for q in (0.5, 0.15, 0.85):
            z = z0.copy()
            z[i] = q
            starts.append(z)
    if "n" in free and "n" not in user_start:
        i = free.index("n")
        base = list(starts)
        starts = []
        # one start at the given n (the moduli of a general n are the slowest to evaluate); a second
        # start is tried below only if the first one ends on a bound of n
        for nn in (p0["n"],):
            for zb in base:
                z = zb.copy()
                z[i] = math.log(min(max(nn, N_MIN), N_MAX))
                starts.append(z)
    if free:
        best_sol, nfev, failures = None, 0, []
        for zs in starts:
            try:
                unit(zs)  # the start itself must be computable
                sol = least_squares(resid, zs, jac=jac, bounds=(lo, hi), method="trf", x_scale=1.0,
                                    max_nfev=max_nfev)
            except NoConvergence as exc:
                failures.append(str(exc))
                continue
            nfev += int(sol.nfev)
            if best_sol is None or sol.cost < best_sol.cost:
                best_sol = sol
        if best_sol is not None and "n" in free and "n" not in user_start:
            i = free.index("n")
            if best_sol.x[i] <= lo[i] + 1e-6 or best_sol.x[i] >= hi[i] - 1e-6:
                zs = best_sol.x.copy()
                zs[i] = math.log(4.0 if p0["n"] < 4.0 else 1.0)
                try:
                    sol = least_squares(resid, zs, jac=jac, bounds=(lo, hi), method="trf", x_scale=1.0,
                                        max_nfev=max_nfev)
                    nfev += int(sol.nfev)
                    if sol.cost < best_sol.cost:
                        best_sol = sol
                except NoConvergence as exc:
                    failures.append(str(exc))
        if best_sol is None:
            raise NoConvergence(f"the fit failed from every start: {failures[0]}")
        sol = best_sol
        z, J, success, message = sol.x, sol.jac, bool(sol.success), str(sol.message)
        if failures:
            message += f" ({len(failures)} of {len(starts)} starts failed: {failures[0]})"
        if failed_points:
            message += f" ({len(failed_points)} trial points could not be evaluated and were rejected)"
    else:
        z, J, success, message, nfev = z0, np.zeros((2 * m, 0)), True, "nothing to fit", 1
    p = to_params(z)
    r = resid(z)
    rss = float(r @ r)
    N = int(np.count_nonzero(W))  # residuals that carry information (zero weights do not count)
    k_free = len(free)
    if N <= k_free:
        raise InvalidParameter(f"{N} residuals with non-zero weight: too few for {k_free} free parameters")
    s2 = rss / (N - k_free)
    # covariance in internal coordinates, then delta method
    at_bound = tuple(k for k, v, a, b in zip(free, z, lo, hi) if (np.isfinite(a) and abs(v - a) < 1e-9 * max(1, abs(a)))
                     or (np.isfinite(b) and abs(v - b) < 1e-9 * max(1, abs(b))))
    if k_free:
        JTJ = J.T @ J
        try:
            if np.linalg.matrix_rank(JTJ) < k_free:
                raise np.linalg.LinAlgError
            cov_int = np.linalg.inv(JTJ) * s2
        except np.linalg.LinAlgError:
            cov_int = np.full((k_free, k_free), np.inf)
        D = np.zeros(k_free)
        for i, k in enumerate(free):
            if k == "mu":
                D[i] = p["mu"]
            elif k == "eta":
                D[i] = eta_scale
            elif k == "U_Y":
                D[i] = p["U_Y"]
            elif k == "U_y":
                D[i] = p["U_Y"]  # U_y = q U_Y (the U_Y part is neglected in the diagonal; see cov below)
            elif k == "n":
                D[i] = p["n"]
        # full Jacobian of natural parameters w.r.t. internal ones
        T = np.diag(D)
        if kind == "linear" and "U_y" in free and "U_Y" in free:
            iy, iY = free.index("U_y"), free.index("U_Y")
            T[iy, iY] = p["U_y"]  # dU_y/dlogU_Y = q U_Y
        with np.errstate(invalid="ignore"):
            cov = T @ cov_int @ T.T if np.all(np.isfinite(cov_int)) else np.full((k_free, k_free), np.inf)
    else:
        cov = np.zeros((0, 0))
    stderr = {k: 0.0 for k in names}
    for i, k in enumerate(free):
        v = cov[i, i]
        stderr[k] = float(math.sqrt(v)) if np.isfinite(v) and v >= 0 else math.inf
    _, f1, f2 = unit(z)  # cached: the curves at the solution
    gp, gpp = p["mu"] * f1, p["mu"] * f2 + p["eta"] * w_om
    params = {k: float(p[k]) for k in names}
    logterm = N * math.log(rss / N) if rss > 0 else -math.inf
    return FitResult(kind, params, stderr, free, cov, sw.gamma, sw.Gp, sw.Gpp, w_om, gp, gpp,
                     r.reshape(2, m), rss, logterm + 2 * k_free, logterm + k_free * math.log(N), residuals, rec,
                     success, message, nfev, at_bound)


def compare_yield_functions(sweep, Gp=None, Gpp=None, *, kinds=("heaviside", "linear", "power", "sin2"),
                            omega=1.0, residuals="log", weights=None, model=None, fix=None):
    """Fit each yield function and rank them by AIC (residual norm and BIC reported as well).

    ``fix`` may map a kind to its fixed parameters, e.g. ``{"linear": {"U_y": 0}}``.
    Returns a list of records sorted by AIC, each with kind, rss, aic, bic,
    delta_aic, akaike_weight, the parameters and the :class:`FitResult` (key ``fit``).
    """
    fix = fix or {}
    fits = []
    for kind in kinds:
        _check_kind(kind)
        fits.append(fit_sweep(sweep, Gp, Gpp, omega=omega, yield_function=kind, residuals=residuals,
                              weights=weights, model=model, fix=fix.get(kind)))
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


def plot_fit(result, path=None, ax=None):
    """Log-log plot of G', G'' data and fitted curves (matplotlib, imported here; Agg if saving)."""
    import matplotlib

    if path is not None and ax is None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 4.5))
    else:
        fig = ax.figure
    g = result.gamma
    ax.loglog(g, result.Gp, "o", mfc="none", label="G' data")
    ax.loglog(g, result.Gpp, "^", mfc="none", label="G'' data")
    gg = np.geomspace(g.min(), g.max(), 200)
    p = result.params
    try:
        om = float(np.median(result.omega))
        gp, gpp = model_moduli(result.yield_kind, p["mu"], p["eta"], p["U_Y"], gg, om, U_y=p.get("U_y"), n=p.get("n"))
    except Exception:  # fall back to the curves at the data points
        gg, gp, gpp = g, result.Gp_fit, result.Gpp_fit
    ax.loglog(gg, gp, "-", label="G' fit")
    ax.loglog(gg, gpp, "--", label="G'' fit")
    ax.set_xlabel("strain amplitude gamma")
    ax.set_ylabel("moduli (Pa)")
    ax.set_title(f"{result.yield_kind}: mu={p['mu']:.3g} Pa, eta={p['eta']:.3g} Pa s, U_Y={p['U_Y']:.3g}")
    ax.legend()
    if path is not None:
        fig.savefig(path, dpi=120, bbox_inches="tight")
    return fig
