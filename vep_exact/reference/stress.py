"""The reference under an imposed stress (eta > 0): any stress history, and creep.

eta epsdot = sigma(t) - mu U (eq. ``eq:stresselasticviscous``) gives the strain
rate that drives eq. ``eq-evol-u-smooth``.  The float64 path runs
:mod:`.scipy_engine`, the ``dps=`` path :mod:`.mp_engine`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..context import mp as mp_context
from ..errors import InvalidParameter, check_real
from .checks import check_history, check_max_step, check_times, check_viscous
from .mp_engine import mp_num, mp_stress
from .results import StressReferenceResult
from .scipy_engine import FloatProblem, default_atol, evaluate_pieces, float_engine, probe_times

__all__ = ["stress_history_reference", "creep_reference"]


def stress_history_reference(material, times, stress_fn, U0=0.0, method="LSODA", rtol=1e-10, atol=None,
                             t_eval=None, *, max_step=np.inf, time_limit=None, dps=None,
                             scan_points=64, time_scale=None, degree=None):
    """Reference solution of an imposed stress history (eta > 0), by ODE integration with events.

    eta epsdot = sigma(t) - mu U (eq. ``eq:stresselasticviscous``) and
    dU/dt = epsdot (1 - h(U) H(U epsdot)) (eq. ``eq-evol-u-smooth``); events where
    epsdot changes sign (sigma - mu U = 0), |U| reaches U_y / U_Y, U crosses 0.

    Parameters
    ----------
    material : Material with eta > 0
    times : increasing times >= 0 (start, restarts, end; output unless ``t_eval``)
    stress_fn : callable of t (mpf in the mp path)
    U0, method, rtol, atol, t_eval, max_step, time_limit, dps, scan_points, time_scale, degree :
        as in :func:`strain_history_reference` (mp default time_scale: min(lambda, span/4)).

    Returns
    -------
    StressReferenceResult
        Unpacks as ``t, U, strain_rate, strain`` (strain = 0 at ``times[0]``).

    Examples
    --------
    >>> import math
    >>> from vep_exact import Material, Heaviside
    >>> r = stress_history_reference(Material(1.0, 1.0, Heaviside(1.0)), [0.0, 1.0], lambda t: 0.5)
    >>> round(float(r.U[-1]), 9) == round(0.5 * (1 - math.exp(-1.0)), 9)
    True
    """
    material = check_viscous(material, "stress control")
    t, te, U0f, rtol, atol, time_limit = check_history(times, {"stress_fn": stress_fn}, U0, method, rtol, atol,
                                                       time_limit, t_eval, dps)
    if dps is not None:
        return mp_stress(material, t, te, stress_fn, U0, dps, scan_points, time_limit, time_scale, degree)
    max_step = check_max_step(max_step)
    mu, eta = float(material.mu), float(material.eta)

    def rate(tt, U):
        return (float(stress_fn(tt)) - mu * U) / eta

    s_probe = np.array([float(stress_fn(x)) for x in probe_times(t)])
    if not np.all(np.isfinite(s_probe)):
        raise InvalidParameter("stress_fn must return finite numbers")
    prob = FloatProblem(material, rate)
    s_max = float(np.max(np.abs(s_probe)))
    scale_U = max(min(prob.UY, s_max / mu), abs(U0f)) or prob.UY
    scale_eps = max(scale_U, (s_max + mu * abs(U0f)) / eta * (t[-1] - t[0]))
    atol_vec = default_atol(atol, rtol, scale_U, scale_eps)
    pieces, switches, nfev, _ = float_engine(prob, t, U0f, method=method, rtol=rtol, atol_vec=atol_vec,
                                             max_step=max_step, time_limit=time_limit)
    U, eps = evaluate_pieces(pieces, te)
    sig = np.array([float(stress_fn(x)) for x in te])
    srate = (sig - mu * U) / eta
    return StressReferenceResult(te, U, srate, eps, sig, tuple(switches), nfev, tuple(pieces))


def creep_reference(material, sigma_app, times, U0=0.0, method="LSODA", rtol=1e-10, atol=None, *,
                    time_limit=None, dps=None, scan_points=64, time_scale=None, degree=None):
    """Creep under a constant applied stress from t = 0 (paper, section "Creep"), integrated.

    eta epsdot = sigma_app - mu U, dU/dt = epsdot (1 - h(U) H(U epsdot)), U(0) = U0.

    Parameters
    ----------
    sigma_app : real (Pa), or str for the mp path
    times : output times >= 0, increasing (the integration starts at t = 0)
    dps : digits for the mpmath Taylor-series path

    Returns
    -------
    StressReferenceResult (strain counted from t = 0)

    Examples
    --------
    >>> import math
    >>> from vep_exact import Material, Heaviside
    >>> r = creep_reference(Material(1.0, 2.0, Heaviside(1.0)), 1.5, [0.0, 4.0, 6.0])
    >>> t_star = -2.0 * math.log(1 - 1 / 1.5)   # U reaches U_Y = 1 at t*
    >>> abs(r.switches[0].t - t_star) < 1e-8
    True
    >>> round(float(r.strain_rate[-1]), 8)      # (sigma - mu U_Y) / eta
    0.25
    """
    material = check_viscous(material, "creep")
    s = check_real("sigma_app", sigma_app)
    te = check_times("times", times, min_len=1)
    breaks = np.concatenate([[0.0], te]) if te[0] > 0 else te
    if len(breaks) < 2:
        raise InvalidParameter("times must reach beyond t = 0")
    if dps is not None:
        m = mp_context(dps).mp
        sm = mp_num(m, sigma_app)
        res = mp_stress(material, [breaks[0], breaks[-1]], breaks, lambda x: sm, U0, dps, scan_points,
                        time_limit, time_scale, degree)
    else:
        res = stress_history_reference(material, [breaks[0], breaks[-1]], lambda x: s, U0, method, rtol,
                                       atol, t_eval=breaks, time_limit=time_limit)
    if te[0] > 0:   # t = 0 was added as the start: not an output time
        res = replace(res, t=res.t[1:], U=res.U[1:], strain_rate=res.strain_rate[1:], strain=res.strain[1:],
                      stress=res.stress[1:])
    return res
