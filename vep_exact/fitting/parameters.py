"""The parameters of a fit: which kinds, which names, their checks and the coordinates they are fitted in.

The kinds and their parameters come from the registry
(:mod:`vep_exact.families`): every kind of number parameters
(:func:`~vep_exact.families.builtin_kinds`) can be fitted, with the
parameters mu, eta and the constructor parameters of its family.  Each
parameter is fitted in an internal coordinate z (the optimiser sees z, the
result is reported in natural units):

========  ==============================  ==========================================
name      internal coordinate             bounds of z
========  ==============================  ==========================================
mu, U_Y   log of the value                none
eta       eta / eta_scale                 z >= 0
U_y       U_y / U_Y (a ratio to U_Y)       0 <= z <= 0.98
n         log n                           n in [0.05, 200]
other     the value itself                none
========  ==============================  ==========================================

A ratio parameter (U_y) is given to the recipe and to the large-amplitude
coefficient as ``<name>_ratio`` (``U_y_ratio``), the others by their name.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidParameter

__all__ = ["YIELD_PARAMETERS", "fit_kinds", "check_kind", "parameter_names", "shape_names", "make_yield_function",
           "unit_shape", "natural_shape", "unit_of", "shape_keywords", "coordinates", "Coordinate", "CoordinateMap"]


def fit_kinds() -> tuple:
    """The kinds a sweep can be fitted with: the registry's kinds of number parameters."""
    from ..families import builtin_kinds

    return builtin_kinds()


def _registry_shapes():
    from ..families import defaults

    return {k: defaults(k) for k in fit_kinds()}


#: shape parameters of each fitted yield function beyond U_Y, with their defaults (read from the registry)
YIELD_PARAMETERS = _registry_shapes()


def check_kind(kind):
    """InvalidParameter unless ``kind`` can be fitted."""
    if kind not in fit_kinds():
        raise InvalidParameter(f"yield function {kind!r} must be one of {', '.join(fit_kinds())}")


def shape_names(kind) -> tuple:
    """The parameters of a kind beyond U_Y (``("U_y",)`` for linear)."""
    from ..families import parameters

    return tuple(p for p in parameters(kind) if p != "U_Y")


def parameter_names(kind) -> tuple:
    """Every parameter of a fit of ``kind``: mu, eta, then those of the family."""
    from ..families import parameters

    return ("mu", "eta") + tuple(parameters(kind))


def make_yield_function(kind, U_Y, U_y=None, n=None, **shape):
    """A yield function of number parameters from its kind and parameters (floats).

    Parameters
    ----------
    kind : {"heaviside", "linear", "power", "sin2"} or another registered kind of number parameters
    U_Y : float > 0
        Saturation yield.
    U_y : float, optional
        Plasticity yield of ``linear`` (default 0), ``0 <= U_y < U_Y``.
    n : float, optional
        Exponent of ``power`` (default 2).
    **shape
        The parameters of another registered family.

    Examples
    --------
    >>> make_yield_function("linear", 0.1, U_y=0.02), make_yield_function("power", 0.1, n=3)
    (Linear(U_Y=0.1, U_y=0.02), PowerLaw(U_Y=0.1, n=3.0))
    """
    from ..families import kinds, make, parameters

    check_kind(kind)
    given = {k: v for k, v in {"U_y": U_y, "n": n, **shape}.items() if v is not None}
    for k in given:
        if k not in parameters(kind):
            owners = [o for o in kinds() if k in parameters(o)]
            raise InvalidParameter(f"{k} goes with the {' or '.join(owners) or 'no'} yield function, not {kind}")
    return make(kind, U_Y=float(U_Y), **{k: float(v) for k, v in given.items()})


def _keyword(name):
    """The recipe's keyword of a shape parameter: ``U_y_ratio`` for a ratio to U_Y, else the name."""
    return f"{name}_ratio" if _COORDINATES.get(name, _PLAIN).relative_to else name


def unit_shape(kind, *, check=True, **keywords) -> dict:
    """The shape parameters of ``kind`` for U_Y = 1 from the recipe's keywords (``U_y_ratio``, ``n``).

    A keyword that is None or absent takes the registry's default; keywords of other kinds are
    ignored.  With ``check``, a ratio must lie in [0, 1).

    >>> unit_shape("linear", U_y_ratio=0.25, n=3)
    {'U_y': 0.25}
    """
    from ..families import defaults

    out = {}
    for name in shape_names(kind):
        key = _keyword(name)
        value = keywords.get(key)
        value = defaults(kind).get(name) if value is None else value
        if value is None:
            raise InvalidParameter(f"the {kind} yield function needs {key}")
        x = float(value)
        ref = _COORDINATES.get(name, _PLAIN).relative_to
        if check and ref and not 0 <= x < 1:
            raise InvalidParameter(f"{key}={keywords.get(key)!r} must satisfy 0 <= {name}/{ref} < 1")
        out[name] = x
    return out


def natural_shape(kind, unit, U_Y) -> dict:
    """Shape parameters in natural units from those of U_Y = 1 (ratios multiplied by U_Y)."""
    return {k: (v * U_Y if _COORDINATES.get(k, _PLAIN).relative_to else v) for k, v in unit.items()}


def unit_of(shape, U_Y) -> dict:
    """Shape parameters at U_Y = 1 from those in natural units (ratios divided by U_Y)."""
    return {k: (float(v) / float(U_Y) if _COORDINATES.get(k, _PLAIN).relative_to else v) for k, v in shape.items()}


def shape_keywords(kind, fixed, given=None) -> dict:
    """The recipe's shape keywords for ``kind`` from fixed parameters, else from ``given`` keywords.

    A ratio keyword comes from the fixed values when the parameter and its reference are both fixed.

    >>> shape_keywords("linear", {"U_y": 0.01, "U_Y": 0.04})
    {'U_y_ratio': 0.25}
    >>> shape_keywords("power", {}, {"U_y_ratio": 0.0, "n": 2.0})
    {'n': 2.0}
    """
    given = given or {}
    out = {}
    for name in shape_names(kind):
        key = _keyword(name)
        ref = _COORDINATES.get(name, _PLAIN).relative_to
        if ref and name in fixed and ref in fixed:
            out[key] = fixed[name] / fixed[ref]
        elif not ref and name in fixed:
            out[key] = fixed[name]
        elif key in given:
            out[key] = given[key]
    return out


# ----------------------------------------------------------------------------- internal coordinates
class Coordinate:
    """A parameter fitted as itself, without bounds; the base of the other coordinates."""

    lo, hi = -np.inf, np.inf
    #: name of the parameter this one is a ratio of (set on the value after the others)
    relative_to = None
    #: internal starting values tried in turn when the user gives no start for the parameter
    starts = ()

    def internal(self, p, name):
        return p[name]

    def natural(self, z, p):
        return z

    def derivative(self, p, name):
        """d(value)/dz at the parameters p (the delta method of the covariance)."""
        return 1.0

    def step(self, z, h):
        """The finite-difference step of the Jacobian at z."""
        return h

    def retry(self, value):
        """Internal start of a second solve when the first, started at ``value``, ends on a bound
        (None: no second solve)."""
        return None

    def check(self, p, name, fixed):
        """Validate (or, when not fixed, repair) the starting value p[name]."""


class _Log(Coordinate):
    def internal(self, p, name):
        return math.log(p[name])

    def natural(self, z, p):
        return math.exp(min(max(z, -700.0), 700.0))

    def derivative(self, p, name):
        return p[name]

    def check(self, p, name, fixed):
        if not p[name] > 0:
            raise InvalidParameter(f"{name}={p[name]!r} must be > 0")


class _Scaled(Coordinate):
    """eta / scale, eta >= 0 (the scale makes the step of eta comparable to those of the logs)."""

    lo = 0.0

    def __init__(self, scale):
        self.scale = scale

    def internal(self, p, name):
        return p[name] / self.scale

    def natural(self, z, p):
        return z * self.scale

    def derivative(self, p, name):
        return self.scale

    def check(self, p, name, fixed):
        if p[name] < 0:
            raise InvalidParameter(f"{name}={p[name]!r} must be >= 0")


class _Ratio(Coordinate):
    """value / p[relative_to] in [0, hi]; the cost is not convex in it: several starts."""

    lo = 0.0
    starts = (0.5, 0.15, 0.85)

    def __init__(self, relative_to, hi):
        self.relative_to, self.hi = relative_to, hi

    def internal(self, p, name):
        return min(max(p[name] / p[self.relative_to], 0.0), self.hi)

    def natural(self, z, p):
        return z * p[self.relative_to]

    def derivative(self, p, name):
        return p[self.relative_to]  # (the part through the reference is the cross term of the covariance)

    def step(self, z, h):
        return h if z + h <= self.hi else -h

    def check(self, p, name, fixed):
        ref = self.relative_to
        if not 0 <= p[name] < p[ref]:
            if name in fixed:
                raise InvalidParameter(f"{name}={p[name]!r} must satisfy 0 <= {name} < {ref}={p[ref]!r}")
            p[name] = 0.0


class _BoundedLog(_Log):
    """log of the value, the value in [vmin, vmax]; a second start on the other side of 4 at a bound."""

    def __init__(self, vmin, vmax):
        self.vmin, self.vmax = vmin, vmax
        self.lo, self.hi = math.log(vmin), math.log(vmax)

    def internal(self, p, name):
        return math.log(min(max(p[name], self.vmin), self.vmax))

    def natural(self, z, p):
        return math.exp(z)

    def retry(self, value):
        return math.log(4.0 if value < 4.0 else 1.0)


_PLAIN = Coordinate()
_COORDINATES = {"mu": _Log(), "U_Y": _Log(), "U_y": _Ratio("U_Y", 0.98), "n": _BoundedLog(0.05, 200.0)}


def coordinates(names, eta_scale) -> dict:
    """The coordinate of each name (eta scaled by ``eta_scale``), in the order of ``names``."""
    return {k: (_Scaled(eta_scale) if k == "eta" else _COORDINATES.get(k, _PLAIN)) for k in names}


class CoordinateMap:
    """The map between the internal coordinates z of the free parameters and the natural parameters.

    Shared by the fit problems (:class:`~.solve.Problem`, :class:`~.joint_problem.JointProblem`), which set
    ``free`` (names), ``coords`` (a :class:`Coordinate` per name) and ``p0`` (every parameter: the fixed
    ones keep these values).

    Examples
    --------
    >>> m = CoordinateMap()
    >>> m.free, m.p0 = ("mu", "U_Y", "U_y"), {"mu": 1.0, "eta": 0.0, "U_Y": 1.0, "U_y": 0.1}
    >>> m.coords = coordinates(("mu", "eta", "U_Y", "U_y"), 1.0)
    >>> p = m.to_params(m.to_internal({"mu": 2.0, "eta": 0.0, "U_Y": 0.5, "U_y": 0.25}))
    >>> [round(p[k], 12) for k in ("mu", "U_Y", "U_y")], m.feasible(p)
    ([2.0, 0.5, 0.25], True)
    """

    free: tuple = ()
    coords: dict = {}
    p0: dict = {}

    def to_internal(self, p):
        return np.array([self.coords[k].internal(p, k) for k in self.free], dtype=float)

    def to_params(self, z):
        """The natural parameters at z (a ratio parameter is set after the value it is a ratio of)."""
        p = dict(self.p0)
        ratios = []
        for k, v in zip(self.free, np.asarray(z, dtype=float)):
            c = self.coords[k]
            if c.relative_to:
                ratios.append((k, c, float(v)))
            else:
                p[k] = c.natural(float(v), p)
        for k, c, v in ratios:
            p[k] = c.natural(v, p)
        return p

    def feasible(self, p):
        """False where a ratio parameter (U_y) is not below its reference (U_Y)."""
        return all(p[k] < p[c.relative_to] for k, c in self.coords.items() if c.relative_to)
