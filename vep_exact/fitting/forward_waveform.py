"""Forward models of measured LAOS waveforms: the exact periodic response at the rows of a data set.

A fit of a waveform compares, row by row, a measured signal with the model's
periodic response to the imposed oscillation.  This module builds that
response for the two waveform protocols of :class:`~vep_exact.measurement.Measurement`.

Equations (paper, section "Oscillating shear", eqs. ``def_P``, ``def_h``,
``eq-evol-u-smooth`` and ``eq:stresselasticviscous``)::

    dU/dt = (d eps/dt) (1 - h(U) H(U d eps/dt))          (the elastic strain U)
    sigma = mu U + eta d eps/dt                          (the total stress)

``waveform`` (strain control)
    The imposed strain is eps(t) = gamma sin(omega t + phi).  U depends on the
    strain path only (not on mu, eta or omega), so U at a row is the exact
    periodic cycle of :func:`vep_exact.cycle.periodic_cycle` evaluated at the
    phase theta = omega t + phi (the cycle of eps = gamma sin(theta), the
    fixed point of the half-cycle map, eq. (C) of :mod:`vep_exact.cycle`), and
    d eps/dt = gamma omega cos(theta).  :func:`strain_waveform_parts` returns
    (U, d eps/dt); the model stress is mu U + eta d eps/dt, linear in mu and eta.
    The cycle is computed once per (yield function, gamma, precision) and kept
    (a fit that varies mu and eta, or evaluates a yield function again, does
    not recompute it).  Above the threshold (gamma > U_Y for an abrupt h,
    gamma > U_y otherwise) the periodic cycle is unique; at or below it the
    cycle is elastic and depends on the preparation: the one used is the cycle
    from rest (U = 0 where eps crosses 0, zero mean stress).  A constant offset
    of the measured strain does not change U (only strain increments enter):
    it is reported by :func:`imposed_sinusoid`, not modelled.

``stress_waveform`` (stress control, eta > 0)
    The imposed stress is sigma(t) = sigma0 sin(omega t + phi); eta d eps/dt =
    sigma - mu U drives U.  The strain at a row is the exact periodic stress
    oscillation of :func:`vep_exact.stress_history.stress_oscillation` at the
    time t + phi/omega (its centred strain, of zero mean over a period).  The
    origin of a measured strain is arbitrary (and the periodic state reached
    from rest carries a mean strain that depends on the transient), so
    :func:`stress_waveform_strain` shifts the model strain by a constant: its
    mean over the rows equals the mean of the measured strain column.  A mean
    stress would make the strain drift (a ratchet), which this forward model
    does not describe: the stress column must be a sinusoid around zero.

The amplitude and phase of the imposed signal come from ``conditions``
(``"gamma"`` or ``"sigma0"``, and ``"phase"``, in rad) when given, else from a
linear least-squares fit of the imposed column at the known omega
(:func:`sinusoid`).  The imposed column must be a sinusoid at omega: an rms
residual of the fit above :data:`SINUSOID_RTOL` of the amplitude is refused
(a stress column also when its mean exceeds that fraction of the amplitude).

Both functions compute in float64 by default and at any precision with ``ctx``
or ``dps`` (numpy object arrays of mpf): the rows are float64 numbers, read
exactly, and the amplitude and phase given as strings in ``conditions`` keep
their digits.  In float64 the rounding of the phase omega t + phi bounds the
accuracy (a few ulp of |omega t + phi| times gamma).  Measured against the scipy
ODE reference integrated from rest to the periodic state (every built-in
family, tests/test_forward_waveform.py): U within 1.2e-11 and the stress within 8e-12
relative under strain control, the strain within 1.6e-10 of its range
under stress control (the reference's tolerance); mp at 30 digits agrees with
float64 to the phase rounding and with the 30-digit cycle to 1e-27.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from typing import NamedTuple

import numpy as np

from ..context import as_context
from ..errors import InvalidParameter, check_positive, check_real

__all__ = ["SINUSOID_RTOL", "MIN_ROWS", "ImposedSinusoid", "sinusoid", "imposed_sinusoid",
           "strain_waveform_parts", "stress_waveform_strain"]

#: the largest rms residual of the sinusoid fit of the imposed column, as a fraction of its amplitude
#: (and, for a stress column, the largest mean stress as a fraction of the amplitude)
SINUSOID_RTOL = 0.05

#: the fewest rows of a waveform data set (three unknowns of the sinusoid fit, and a residual)
MIN_ROWS = 4

#: the imposed column and the condition holding its amplitude, per protocol
_IMPOSED = {"waveform": ("strain", "gamma"), "stress_waveform": ("stress", "sigma0")}

#: how many periodic cycles / stress oscillations are kept
_CACHE_SIZE = 32
_CYCLES: OrderedDict = OrderedDict()
_OSCILLATIONS: OrderedDict = OrderedDict()


class ImposedSinusoid(NamedTuple):
    """The imposed oscillation of a waveform data set: column = amplitude sin(omega t + phase) + offset.

    ``amplitude`` and ``phase`` are those the forward model uses (from the conditions when given, as given;
    else from the fit); ``offset`` and ``rms_residual`` always come from the fit of the column.
    ``source`` says where amplitude and phase come from: ``"fit"``, ``"conditions"`` or ``"mixed"``.

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.measurement import Measurement
    >>> t = np.linspace(0.0, 6.0, 50)
    >>> m = Measurement("waveform", {"time": t, "strain": 0.2 * np.sin(2 * t + 0.5) + 0.01,
    ...                              "stress": 0 * t}, {"omega": 2.0})
    >>> d = imposed_sinusoid(m)
    >>> [round(float(x), 12) for x in (d.amplitude, d.phase, d.offset)], d.column, d.source
    ([0.2, 0.5, 0.01], 'strain', 'fit')
    """

    amplitude: object
    phase: object
    offset: float
    rms_residual: float
    omega: object
    column: str
    source: str


# ----------------------------------------------------------------------------- the sinusoid fit
def sinusoid(time, signal, omega):
    """Linear least-squares fit signal ~ A sin(omega t + phi) + c at a known pulsation omega.

    The model a sin(omega t) + b cos(omega t) + c is linear in (a, b, c); A = hypot(a, b) >= 0 and
    phi = atan2(b, a) in (-pi, pi].  The columns are scaled to unit norm before the solve; rows that
    do not determine the three coefficients (fewer than 3, or times covering too little of a period)
    are refused.

    Parameters
    ----------
    time, signal : 1-d arrays of equal length (s, and any unit)
    omega : real > 0 (rad/s)

    Returns
    -------
    (amplitude, phase, offset, rms_residual) : floats; rms_residual = sqrt(mean(residual^2)).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 10.0, 200)
    >>> A, phi, c, rms = sinusoid(t, 3.0 * np.sin(1.5 * t - 2.0) - 0.25, 1.5)
    >>> round(A, 12), round(phi, 12), round(c, 12), rms < 1e-14
    (3.0, -2.0, -0.25, True)
    """
    w = check_positive("omega", omega)
    try:
        t = np.asarray(time, dtype=float).ravel()
        y = np.asarray(signal, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InvalidParameter("time and signal must be arrays of real numbers") from None
    if t.shape != y.shape:
        raise InvalidParameter(f"time and signal must have equal lengths ({t.size}, {y.size})")
    if t.size < 3:
        raise InvalidParameter(f"a sinusoid fit needs at least 3 rows, got {t.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise InvalidParameter("time and signal must be finite")
    th = w * t
    X = np.column_stack([np.sin(th), np.cos(th), np.ones_like(th)])
    norms = np.linalg.norm(X, axis=0)
    if np.any(norms == 0):
        raise InvalidParameter("the times do not determine a sinusoid at this omega (a column of the fit vanishes)")
    Xs = X / norms
    sv = np.linalg.svd(Xs, compute_uv=False)
    if sv[-1] <= 1e-8 * sv[0]:
        raise InvalidParameter(f"the times cover too little of a period 2 pi/omega = {2 * math.pi / w:.6g} s to "
                               "determine a sinusoid (condition number of the fit above 1e8)")
    coef, *_ = np.linalg.lstsq(Xs, y, rcond=None)
    a, b, c = coef / norms
    res = y - X @ np.array([a, b, c])
    rms = float(np.sqrt(np.mean(res * res)))
    return float(math.hypot(a, b)), float(math.atan2(b, a)), float(c), rms


# ----------------------------------------------------------------------------- the data set
def _check_measurement(measurement, protocol):
    """(float times, omega as given) of a waveform data set, or InvalidParameter naming the problem."""
    from ..measurement import Measurement

    if not isinstance(measurement, Measurement):
        raise InvalidParameter(f"measurement={measurement!r} must be a Measurement")
    if measurement.protocol != protocol:
        raise InvalidParameter(f"{measurement.source}: a {measurement.protocol} data set, not a {protocol} one")
    cond = measurement.conditions or {}
    if "omega" not in cond:
        raise InvalidParameter(f"{measurement.source}: a {protocol} data set needs conditions['omega'] (rad/s)")
    omega = cond["omega"]
    check_positive("omega", omega)
    n = len(measurement)
    if n < MIN_ROWS:
        raise InvalidParameter(f"{measurement.source}: a {protocol} data set needs at least {MIN_ROWS} rows, got {n}")
    t = measurement.columns["time"]
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise InvalidParameter(f"{measurement.source}: times must increase (time {t[i]!r}"
                               f"{measurement._at(i)} follows {t[i - 1]!r})")
    return t, omega


def imposed_sinusoid(measurement):
    """The imposed oscillation of a ``waveform`` (strain) or ``stress_waveform`` (stress) data set.

    The imposed column is fitted by :func:`sinusoid` at ``conditions["omega"]``; ``conditions["gamma"]``
    (waveform) or ``conditions["sigma0"]`` (stress waveform) and ``conditions["phase"]`` (rad), when given,
    replace the fitted amplitude and phase (kept as given: a string keeps its digits for an mp context).
    Refused: a fit whose rms residual exceeds :data:`SINUSOID_RTOL` of the amplitude (the column is not a
    sinusoid at omega), and for a stress column a mean above that fraction of the amplitude.

    Returns
    -------
    ImposedSinusoid

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.measurement import Measurement
    >>> t = np.linspace(0.0, 6.0, 50)
    >>> m = Measurement("waveform", {"time": t, "strain": np.sign(np.sin(t)), "stress": 0 * t}, {"omega": 1.0})
    >>> imposed_sinusoid(m)  # a square wave  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: <data>: the strain column is not a sinusoid at omega=1.0 rad/s: rms residual ... (at most 5 %)
    """
    protocol = getattr(measurement, "protocol", None)
    if protocol not in _IMPOSED:
        raise InvalidParameter(f"measurement={measurement!r} must be a Measurement of protocol waveform or "
                               "stress_waveform")
    t, omega = _check_measurement(measurement, protocol)
    column, amp_key = _IMPOSED[protocol]
    A, phi, c, rms = sinusoid(t, measurement.columns[column], float(omega))
    src = measurement.source
    if not A > 0:
        raise InvalidParameter(f"{src}: the {column} column does not oscillate (fitted amplitude 0)")
    if rms > SINUSOID_RTOL * A:
        raise InvalidParameter(f"{src}: the {column} column is not a sinusoid at omega={float(omega)!r} rad/s: rms "
                               f"residual {rms:.3g} of the fit is {100 * rms / A:.2g} % of its amplitude {A:.3g} "
                               f"(at most {100 * SINUSOID_RTOL:g} %)")
    if column == "stress" and abs(c) > SINUSOID_RTOL * A:
        raise InvalidParameter(f"{src}: the stress column has a mean {c:.3g} Pa, {100 * abs(c) / A:.2g} % of its "
                               f"amplitude {A:.3g} Pa (at most {100 * SINUSOID_RTOL:g} %): a mean stress makes the "
                               "strain drift, which the periodic stress oscillation does not describe")
    cond = measurement.conditions
    given = [k in cond for k in (amp_key, "phase")]
    if amp_key in cond:
        check_positive(f"conditions[{amp_key!r}]", cond[amp_key])
        A = cond[amp_key]
    if "phase" in cond:
        check_real("conditions['phase']", cond["phase"])
        phi = cond["phase"]
    source = "conditions" if all(given) else ("mixed" if any(given) else "fit")
    return ImposedSinusoid(A, phi, c, rms, omega, column, source)


def _phases(t, drive, ctx):
    """(omega, theta = omega t + phi) at the rows, numbers of ctx (mp reads the float rows exactly)."""
    w = ctx.convert(drive.omega)
    phi = ctx.convert(drive.phase)
    tt = ctx.array(t)
    return w, tt * w + phi


def _cache_get(cache, key, make):
    if key in cache:
        cache.move_to_end(key)
        return cache[key]
    value = make()
    cache[key] = value
    if len(cache) > _CACHE_SIZE:
        cache.popitem(last=False)
    return value


def _ctx_key(ctx):
    return ("mp", ctx.dps) if ctx.is_mp else ("float64",)


def _hashable(yf):
    try:
        hash(yf)
    except TypeError:
        return None
    return (type(yf), yf)


# ----------------------------------------------------------------------------- strain control
def _unit_cycle(yf, gamma, ctx):
    """The periodic cycle of eps = gamma sin(theta) of a material with yield function yf, mu = 1, eta = 0, omega = 1.

    U does not depend on mu, eta or omega, so one cycle serves every material with this yield function."""
    from ..cycle import periodic_cycle
    from ..material import Material

    def make():
        return periodic_cycle(Material(1, 0, yf), gamma, 1, ctx=ctx)

    key = _hashable(yf)
    if key is None:
        return make()
    return _cache_get(_CYCLES, key + (gamma, _ctx_key(ctx)), make)


def strain_waveform_parts(material, measurement, ctx=None, *, dps=None):
    """The model's elastic strain U and the imposed strain rate at the rows of a ``waveform`` data set.

    The imposed strain eps = gamma sin(omega t + phi) (:func:`imposed_sinusoid`) drives the exact periodic
    cycle (eq. (C) of :mod:`vep_exact.cycle`, paper section "Oscillating shear"): U at the phase
    omega t + phi, d eps/dt = gamma omega cos(omega t + phi), so that the model stress is
    mu U + eta d eps/dt (eq. ``eq:stresselasticviscous``).  Times may span several periods and start
    anywhere.  At or below the threshold the elastic cycle from rest (zero mean) is used.

    Parameters
    ----------
    material : Material
    measurement : Measurement of protocol ``waveform``
    ctx, dps : number context or digits (default float64)

    Returns
    -------
    (U, strain_rate) : arrays of ctx numbers, one value per row (strain_rate in 1/s).

    Examples
    --------
    Abrupt yielding, gamma = 2 U_Y sampled at a phase offset of pi/3: the stress is mu U + eta rate,
    the library's periodic cycle at the shifted times:

    >>> import math
    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.cycle import periodic_cycle
    >>> from vep_exact.measurement import Measurement
    >>> mat = Material(3.0, 0.5, Heaviside(1.0))
    >>> t = np.linspace(0.0, 10.0, 41)
    >>> m = Measurement("waveform", {"time": t, "strain": 2.0 * np.sin(t + math.pi / 3),
    ...                              "stress": 0 * t}, {"omega": 1.0})
    >>> U, rate = strain_waveform_parts(mat, m)
    >>> stress = 3.0 * U + 0.5 * rate
    >>> ref = periodic_cycle(mat, 2.0).sample(t + math.pi / 3)[3]
    >>> bool(np.max(np.abs(stress - ref)) < 1e-12)
    True
    """
    from ..cycle import _material

    _material(material)
    ctx = as_context(ctx, dps)
    drive = imposed_sinusoid(_checked(measurement, "waveform"))
    w, th = _phases(measurement.columns["time"], drive, ctx)
    g = ctx.convert(drive.amplitude)
    cyc = _unit_cycle(material.yield_function, g, ctx)
    U = cyc.sample(th)[2]
    rate = ctx.cos(th) * (g * w)
    return U, rate


def _checked(measurement, protocol):
    if getattr(measurement, "protocol", protocol) != protocol:
        raise InvalidParameter(f"{measurement.source}: a {measurement.protocol} data set, not a {protocol} one")
    return measurement


# ----------------------------------------------------------------------------- stress control
def _oscillation(material, sigma0, ctx, omega):
    from ..stress_history import stress_oscillation

    def make():
        return stress_oscillation(material, sigma0, omega, ctx=ctx)

    key = _hashable(material.yield_function)
    if key is None:
        return make()
    mu, eta = material.params(ctx)
    return _cache_get(_OSCILLATIONS, key + (mu, eta, sigma0, omega, _ctx_key(ctx)), make)


def stress_waveform_strain(material, measurement, ctx=None, *, dps=None):
    """The model strain at the rows of a ``stress_waveform`` data set, its mean matched to the data's.

    The imposed stress sigma0 sin(omega t + phi) (:func:`imposed_sinusoid`) drives the exact periodic
    stress oscillation (:func:`vep_exact.stress_history.stress_oscillation`: eta d eps/dt = sigma - mu U
    and eq. ``eq-evol-u-smooth``), evaluated at the times t + phi/omega; the strain origin of a measurement
    is arbitrary, so the model strain is shifted by the constant that makes its mean over the rows equal
    to the mean of the measured strain column.  Needs eta > 0.

    Parameters
    ----------
    material : Material with eta > 0
    measurement : Measurement of protocol ``stress_waveform``
    ctx, dps : number context or digits (default float64)

    Returns
    -------
    strain : array of ctx numbers, one value per row.

    Examples
    --------
    Below yield the material is a Kelvin-Voigt solid: strain = sigma0 |J*| sin(omega t + phi - delta)
    with J* = 1/(mu + i eta omega), tan(delta) = eta omega / mu (mean over the rows matched):

    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.measurement import Measurement
    >>> t = np.linspace(0.0, 4 * np.pi, 64, endpoint=False)
    >>> m = Measurement("stress_waveform", {"time": t, "stress": 0.5 * np.sin(t + 1.0),
    ...                                     "strain": 0 * t + 7.0}, {"omega": 1.0})
    >>> e = stress_waveform_strain(Material(1.0, 1.0, Heaviside(1.0)), m)
    >>> kv = 0.5 / np.sqrt(2) * np.sin(t + 1.0 - np.pi / 4)
    >>> bool(np.max(np.abs(e - (kv + 7.0))) < 1e-13)
    True
    """
    from ..cycle import _material

    _material(material)
    ctx = as_context(ctx, dps)
    drive = imposed_sinusoid(_checked(measurement, "stress_waveform"))
    w = ctx.convert(drive.omega)
    tt = ctx.array(measurement.columns["time"]) + ctx.convert(drive.phase) / w
    s0 = ctx.convert(drive.amplitude)
    strain = _oscillation(material, s0, ctx, w).evaluate(tt)[2]
    data = measurement.columns["strain"]
    if ctx.is_mp:
        fsum = ctx.mp.fsum
        shift = (fsum(ctx.array(data)) - fsum(strain)) / len(data)
    else:
        shift = (math.fsum(data) - math.fsum(strain)) / len(data)
    return strain + shift
