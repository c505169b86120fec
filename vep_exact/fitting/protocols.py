"""One forward model per protocol: the exact model at the rows of a :class:`~vep_exact.measurement.Measurement`.

Every model goes through the unit material (mu = 1, eta = 1 or 0, U_Y = 1, the
same shape at U_Y = 1: U_y/U_Y, n) and the model's exact scale invariance:
every yield function of number parameters depends on U/U_Y only, and the
equations (paper eqs. ``eq:stresselasticviscous`` and ``eq-evol-u-smooth``)
are invariant under U -> U/U_Y, sigma -> sigma/(mu U_Y), t -> t mu/eta.

================  ==========================================================================
protocol          model (``u``, ``e``, ``f1``, ``f2``: functions of the unit material)
================  ==========================================================================
sweep             G' = mu f1(gamma/U_Y), G'' = mu f2(gamma/U_Y) + eta omega (eq. ``G''integral``,
                  :func:`.model.unit_moduli`)
startup           sigma(t) = mu U_Y u(rate t/U_Y) + eta rate, u the loading branch from rest
                  (eq. ``gamma_(U)``, :func:`vep_exact.shear.leg`)
flow              sigma = mu U_Y sign(rate) + eta rate (:func:`vep_exact.shear.flow_curve`);
                  identifies mu U_Y and eta only
creep             strain(t) = U_Y e(t mu/eta; sigma/(mu U_Y)), e the unit creep strain from rest
                  (:func:`vep_exact.creep.creep`), one test per distinct stress value
recovery          the same with e the unit response to the piecewise-constant history
                  (:func:`vep_exact.stress_history.stress_history`)
waveform          sigma = mu U + eta d(eps)/dt, U and the rate from
                  ``forward_waveform.strain_waveform_parts``
stress_waveform   strain from ``forward_waveform.stress_waveform_strain``
================  ==========================================================================

Each model returns its model values per block (the observed column; a sweep
has two blocks, G' then G'') and the exact derivatives with respect to the
natural parameters it knows in closed form: mu and eta where the model is
linear in them (sweep, startup, flow, waveform), and for creep from rest
d strain/d eta = -(t/eta) d strain/dt exactly, from the model's own strain
rate (strain depends on eta only through t mu/eta).  The other derivatives
(U_Y, the shape, mu of creep and recovery, every parameter of a stress
waveform) are left to finite differences (:mod:`.joint_problem`); a recovery
history has step times that scale with eta as well, so its eta derivative is a
finite difference too.  Under an imposed strain U depends on the strain path,
U_Y and the shape only, so the strain waveform's U is cached on those.

Conventions of the data: a recovery data set starts a new test where time
decreases; each test starts from rest at t = 0, and a stress step starts at the
time of the first row that carries its stress value.  A creep data set with
several stress values holds independent tests from rest, one per value, each
with its time measured from the application of its stress.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidParameter
from .parameters import make_yield_function

__all__ = ["forward_model", "ProtocolModel", "OBSERVED"]

#: the observed column(s) of each protocol, one per residual block
OBSERVED = {"sweep": ("Gp", "Gpp"), "creep": ("strain",), "recovery": ("strain",), "startup": ("stress",),
            "flow": ("stress",), "waveform": ("stress",), "stress_waveform": ("strain",)}


def _unit_material(kind, unit_shape, eta=1.0):
    from ..material import Material

    return Material(1.0, eta, make_yield_function(kind, 1.0, **unit_shape))


def _material(kind, p, names):
    from ..material import Material

    shape = {k: p[k] for k in names if k not in ("mu", "eta", "U_Y")}
    return Material(p["mu"], p["eta"], make_yield_function(kind, p["U_Y"], **shape))


class ProtocolModel:
    """The forward model of one measurement; subclasses per protocol.

    ``evaluate(kind, p, unit)`` returns (values, exact): values a list of arrays (one per block, at the
    rows of the measurement), exact a dict name -> list of arrays, d(values)/d(parameter) in natural units.

    Examples
    --------
    >>> from vep_exact.measurement import Measurement
    >>> m = forward_model(Measurement("flow", {"rate": [-1.0, 2.0], "stress": [0.0, 0.0]}))
    >>> values, exact = m.evaluate("heaviside", {"mu": 1.0, "eta": 0.5, "U_Y": 1.0}, {})
    >>> values[0].tolist(), exact["eta"][0].tolist()
    ([-1.5, 2.0], [-1.0, 2.0])
    """

    #: parameters whose derivatives :meth:`evaluate` gives exactly
    exact = ("mu", "eta")

    def __init__(self, measurement):
        self.measurement = measurement
        self.protocol = measurement.protocol
        self.observed = [np.asarray(measurement[c], dtype=float) for c in OBSERVED[self.protocol]]
        self.n = len(measurement)

    def depends_on(self, name):
        """False where the model does not depend on a parameter at all (its column is zero)."""
        return True

    def evaluate(self, kind, p, unit, ctx=None):  # pragma: no cover - overridden
        raise NotImplementedError


class _Sweep(ProtocolModel):
    def __init__(self, measurement):
        super().__init__(measurement)
        cols = measurement.columns
        if "omega" in cols:
            self.omega = cols["omega"]
        elif "omega" in measurement.conditions:
            self.omega = np.full(self.n, float(measurement.conditions["omega"]))
        else:
            raise InvalidParameter(f"{measurement.source}: a sweep needs an omega column or conditions['omega']")
        for c in ("gamma", "Gp", "Gpp"):
            if np.any(cols[c] <= 0):
                raise InvalidParameter(f"{measurement.source}: column {c} of a sweep must be > 0")
        self.gamma = cols["gamma"]

    def evaluate(self, kind, p, unit, ctx=None):
        from .model import unit_moduli

        model = None if ctx is None else (lambda mat, x: _moduli_at(mat, x, ctx))
        f1, f2 = unit_moduli(kind, self.gamma / p["U_Y"], unit, model)
        mu, eta = p["mu"], p["eta"]
        return [mu * f1, mu * f2 + eta * self.omega], {"mu": [f1, f2], "eta": [0 * f1, self.omega]}


class _Startup(ProtocolModel):
    def __init__(self, measurement):
        super().__init__(measurement)
        self.t, self.rate = measurement["time"], measurement["rate"]
        if np.any(self.t < 0):
            raise InvalidParameter(f"{measurement.source}: start-up times must be >= 0")

    def evaluate(self, kind, p, unit, ctx=None):
        from ..shear import leg

        u = np.asarray(leg(make_yield_function(kind, 1.0, **unit), 0.0, self.rate * self.t / p["U_Y"], ctx),
                       dtype=float)
        elastic = p["U_Y"] * u
        return [p["mu"] * elastic + p["eta"] * self.rate], {"mu": [elastic], "eta": [self.rate]}


class _Flow(ProtocolModel):
    def __init__(self, measurement):
        super().__init__(measurement)
        self.rate = measurement["rate"]
        self.sign = np.sign(self.rate)

    def depends_on(self, name):
        return name in ("mu", "eta", "U_Y")

    def evaluate(self, kind, p, unit, ctx=None):
        return ([p["mu"] * p["U_Y"] * self.sign + p["eta"] * self.rate],
                {"mu": [p["U_Y"] * self.sign], "eta": [self.rate]})


def _tests_by_stress(t, sigma):
    """Row indices of each creep test (one per distinct stress value), sorted by time."""
    out = []
    for s in np.unique(sigma):
        idx = np.flatnonzero(sigma == s)
        out.append((float(s), idx[np.argsort(t[idx], kind="stable")]))
    return out


class _Creep(ProtocolModel):
    exact = ("eta",)

    def __init__(self, measurement):
        super().__init__(measurement)
        self.t, self.sigma = measurement["time"], measurement["stress"]
        if np.any(self.t < 0):
            raise InvalidParameter(f"{measurement.source}: creep times must be >= 0")
        self.tests = _tests_by_stress(self.t, self.sigma)

    def evaluate(self, kind, p, unit, ctx=None):
        from ..creep import creep

        mu, eta, UY = p["mu"], p["eta"], p["U_Y"]
        if not eta > 0:
            raise InvalidParameter("creep needs eta > 0")
        um = _unit_material(kind, unit)
        strain, rate = np.empty(self.n), np.empty(self.n)
        a = mu / eta
        for s, idx in self.tests:
            r = creep(um, s / (mu * UY), self.t[idx] * a, ctx=ctx)
            strain[idx] = UY * np.asarray(r.strain, dtype=float)
            rate[idx] = UY * a * np.asarray(r.strain_rate, dtype=float)
        return [strain], {"eta": [-(self.t / eta) * rate]}


def _recovery_tests(t, sigma, source):
    """(rows, steps) of each test: a new test where time decreases; a step starts at its first row."""
    starts = [0] + [int(i) + 1 for i in np.flatnonzero(np.diff(t) < 0)] + [len(t)]
    out = []
    for a, b in zip(starts[:-1], starts[1:]):
        rows = np.arange(a, b)
        ts, ss = t[rows], sigma[rows]
        steps = [(0.0, float(ss[0]))]
        for i in range(1, len(rows)):
            if ss[i] != ss[i - 1]:
                if ts[i] <= steps[-1][0]:
                    raise InvalidParameter(f"{source}: two stress values at the time {ts[i]!r} of one recovery test")
                steps.append((float(ts[i]), float(ss[i])))
        out.append((rows, steps))
    return out


class _Recovery(ProtocolModel):
    exact = ()

    def __init__(self, measurement):
        super().__init__(measurement)
        self.t, self.sigma = measurement["time"], measurement["stress"]
        if np.any(self.t < 0):
            raise InvalidParameter(f"{measurement.source}: recovery times must be >= 0")
        self.tests = _recovery_tests(self.t, self.sigma, measurement.source)

    def evaluate(self, kind, p, unit, ctx=None):
        from ..stress_history import stress_history

        mu, eta, UY = p["mu"], p["eta"], p["U_Y"]
        if not eta > 0:
            raise InvalidParameter("recovery needs eta > 0")
        um = _unit_material(kind, unit)
        a = mu / eta
        strain = np.empty(self.n)
        for rows, steps in self.tests:
            unit_steps = [(t0 * a, s / (mu * UY)) for t0, s in steps]
            r = stress_history(um, unit_steps, self.t[rows] * a, ctx=ctx)
            strain[rows] = UY * np.asarray(r.strain, dtype=float)
        return [strain], {}


def _moduli_at(material, x, ctx):
    from ..cycle_moduli import moduli

    res = moduli(material, x, ctx=ctx)
    return np.asarray(ctx.to_float(res.storage), dtype=float), np.asarray(ctx.to_float(res.loss), dtype=float)


def _waveform_module():
    import importlib

    try:
        return importlib.import_module("vep_exact.fitting.forward_waveform")
    except ImportError as exc:
        raise InvalidParameter(f"waveform fits need vep_exact.fitting.forward_waveform ({exc})") from None


class _Waveform(ProtocolModel):
    def __init__(self, measurement):
        super().__init__(measurement)
        if "omega" not in measurement.conditions:
            raise InvalidParameter(f"{measurement.source}: a waveform needs conditions['omega'] (rad/s)")
        self._parts = {}

    def evaluate(self, kind, p, unit, ctx=None):
        # U depends on the strain path, U_Y and the shape only: cached on those (mu, eta enter linearly)
        key = (p["U_Y"],) + tuple(sorted(unit.items()))
        if key not in self._parts:
            mat = _material(kind, p, ("U_Y",) + tuple(unit))
            U, rate = _waveform_module().strain_waveform_parts(mat, self.measurement)
            if len(self._parts) > 16:
                self._parts.clear()
            self._parts[key] = (np.asarray(U, dtype=float), np.asarray(rate, dtype=float))
        U, rate = self._parts[key]
        return [p["mu"] * U + p["eta"] * rate], {"mu": [U], "eta": [rate]}


class _StressWaveform(ProtocolModel):
    exact = ()

    def __init__(self, measurement):
        super().__init__(measurement)
        if "omega" not in measurement.conditions:
            raise InvalidParameter(f"{measurement.source}: a stress waveform needs conditions['omega'] (rad/s)")

    def evaluate(self, kind, p, unit, ctx=None):
        mat = _material(kind, p, ("U_Y",) + tuple(unit))
        strain = _waveform_module().stress_waveform_strain(mat, self.measurement)
        return [np.asarray(strain, dtype=float)], {}


_MODELS = {"sweep": _Sweep, "startup": _Startup, "flow": _Flow, "creep": _Creep, "recovery": _Recovery,
           "waveform": _Waveform, "stress_waveform": _StressWaveform}


def forward_model(measurement) -> ProtocolModel:
    """The :class:`ProtocolModel` of a measurement (its protocol's forward model, data checked).

    Examples
    --------
    Start-up of abrupt yielding at the rate 2/s: sigma = mu min(2 t, U_Y) + 2 eta.

    >>> from vep_exact.measurement import Measurement
    >>> m = forward_model(Measurement("startup", {"time": [0.25, 1.0], "rate": [2.0, 2.0], "stress": [0, 0]}))
    >>> m.evaluate("heaviside", {"mu": 3.0, "eta": 0.5, "U_Y": 1.0}, {})[0][0].tolist()
    [2.5, 4.0]
    """
    from ..measurement import Measurement

    if not isinstance(measurement, Measurement):
        raise InvalidParameter(f"{measurement!r} is not a Measurement")
    return _MODELS[measurement.protocol](measurement)

