"""The reference under an imposed strain history: any history, and the oscillating shear.

The strain rate drives eq. ``eq-evol-u-smooth``; the stress follows from eq.
``eq:stresselasticviscous``, sigma = mu U + eta epsdot.  The float64 path runs
:mod:`.scipy_engine`, the ``dps=`` path :mod:`.mp_engine`.
"""

from __future__ import annotations

import math

import numpy as np

from ..context import mp as mp_context
from ..errors import InvalidParameter, check_positive
from .checks import check_history, check_int, check_material, check_max_step, check_oscillation
from .mp_engine import mp_num, mp_strain
from .results import ReferenceResult
from .scipy_engine import FloatProblem, default_atol, evaluate_pieces, float_engine, probe_times

__all__ = ["strain_history_reference", "oscillation_reference"]


def strain_history_reference(material, times, strain_fn, strain_rate_fn, U0=0.0, method="LSODA",
                             rtol=1e-10, atol=None, t_eval=None, *, max_step=np.inf,
                             time_limit=None, dps=None, scan_points=64, time_scale=None, degree=None,
                             strain_scale=None):
    """Reference solution of an imposed strain history, by ODE integration with events.

    Integrates eq. ``eq-evol-u-smooth``, dU/dt = epsdot (1 - h(U) H(U epsdot)),
    with the stress of eq. ``eq:stresselasticviscous``, sigma = mu U + eta epsdot,
    restarting at every switch of branch (see :mod:`vep_exact.reference`).

    Parameters
    ----------
    material : Material
    times : increasing array of times >= 0
        Integration from ``times[0]`` (where U = U0) to ``times[-1]``; the
        integration is also restarted at every intermediate time (put the kinks
        of a piecewise history there).  Output at these times unless ``t_eval``.
    strain_fn, strain_rate_fn : callables of t
        eps(t) (used for the output) and d eps/dt (drives the ODE).  In the mp
        path they receive mpf numbers and must use mpmath functions.
    U0 : real
        Elastic strain at ``times[0]``.
    method : one of :data:`METHODS` (scipy ``solve_ivp``), default "LSODA".
    rtol, atol : tolerances (atol default: rtol times the scale of U, min(U_Y, strain travel),
        and rtol times the strain travel for the strain component).
    strain_scale : typical strain excursion (default: estimated by sampling ``strain_fn``
        at the given times and at 64 incommensurate points); sets the default atol.
    t_eval : optional output times within [times[0], times[-1]].
    max_step : largest solver step (default unbounded).
    time_limit : wall-clock seconds; beyond, :class:`NoConvergence` ("... stalled ...").
    dps : int, optional
        Integrate instead with mpmath's Taylor-series ``odefun`` at ``dps`` digits
        (short histories); switch points located by ``findroot`` on a scan of
        ``scan_points`` sub-intervals per interval of ``times``.  The callables
        must then compute with the library's private context
        ``m = vep_exact.mp(dps).mp`` (mpmath's Taylor method differentiates them
        at a raised precision of that context; a callable that does not is
        refused with InvalidParameter).
    time_scale, degree : mp path only
        Time unit of the Taylor steps (default span/4; a step is at most half
        of it) and the Taylor degree (default mpmath's, 3 + 1.5 dps; mpmath works at
        (degree + 1) times the precision while building a series, so a lower
        degree is faster, but mpmath sizes its steps from the last Taylor
        coefficient alone, which can vanish by symmetry: a low degree can then
        cost digits).

    Returns
    -------
    ReferenceResult
        Unpacks as ``t, strain, U, stress``.

    Examples
    --------
    >>> import math
    >>> from vep_exact import Material, Heaviside
    >>> r = strain_history_reference(Material(1.0, 0.0, Heaviside(1.0)), [0.0, 3.0],
    ...                              lambda t: t, lambda t: 1.0)
    >>> [round(float(u), 8) for u in r.U]           # U = min(eps, U_Y)
    [0.0, 1.0]
    >>> [(s.kind, round(s.t, 8)) for s in r.switches]
    [('yield+', 1.0)]
    """
    material = check_material(material)
    t, te, U0f, rtol, atol, time_limit = check_history(
        times, {"strain_fn": strain_fn, "strain_rate_fn": strain_rate_fn}, U0, method, rtol, atol, time_limit,
        t_eval, dps)
    if dps is not None:
        return mp_strain(material, t, te, strain_fn, strain_rate_fn, U0, dps, scan_points, time_limit,
                         time_scale, degree)
    max_step = check_max_step(max_step)

    def rate(tt, U):
        return float(strain_rate_fn(tt))

    probes = probe_times(t)
    eps_probe = np.array([float(strain_fn(x)) for x in probes])
    r_probe = np.array([rate(x, 0.0) for x in probes])
    if not (np.all(np.isfinite(eps_probe)) and np.all(np.isfinite(r_probe))):
        raise InvalidParameter("strain_fn and strain_rate_fn must return finite numbers")
    prob = FloatProblem(material, rate)
    travel = float(np.max(np.abs(eps_probe - eps_probe[0]))) if strain_scale is None else \
        check_positive("strain_scale", strain_scale)
    scale_U = max(min(prob.UY, travel), abs(U0f)) or prob.UY
    atol_vec = default_atol(atol, rtol, scale_U, max(travel, scale_U))
    pieces, switches, nfev, _ = float_engine(prob, t, U0f, method=method, rtol=rtol, atol_vec=atol_vec,
                                             max_step=max_step, time_limit=time_limit)
    U, eps_int = evaluate_pieces(pieces, te)
    strain = np.array([float(strain_fn(x)) for x in te])
    srate = np.array([rate(x, 0.0) for x in te])
    # the ODE is driven by strain_rate_fn; strain_fn must be its integral
    mismatch = float(np.max(np.abs(eps_int + eps_probe[0] - strain)))
    if mismatch > max(1e-6, 1e4 * rtol) * max(travel, float(np.max(np.abs(strain - eps_probe[0]))), 1e-300):
        raise InvalidParameter(
            f"strain_fn and strain_rate_fn disagree: the integral of strain_rate_fn differs from "
            f"strain_fn by {mismatch:.3g} (strain travel {travel:.3g})")
    stress = prob.mu * U + prob.eta * srate
    return ReferenceResult(te, strain, U, stress, srate, tuple(switches), nfev, tuple(pieces))


def oscillation_reference(material, gamma, omega, cycles=3, points_per_cycle=200, method="LSODA",
                          rtol=1e-10, atol=None, *, time_limit=None, dps=None):
    """Oscillatory strain eps = gamma sin(omega t) from rest (U = 0 at t = 0), integrated.

    The paper's oscillating shear (section "Oscillating shear"), through
    :func:`strain_history_reference` with a restart at every period.

    Returns
    -------
    ReferenceResult on ``cycles * points_per_cycle + 1`` equally spaced times.

    Examples
    --------
    >>> from vep_exact import Material, Heaviside
    >>> r = oscillation_reference(Material(1.0, 0.0, Heaviside(1.0)), 2.0, 1.0, cycles=1,
    ...                           points_per_cycle=4)
    >>> [round(float(u), 6) for u in r.U]   # saturates at U_Y = 1 then unloads by 2
    [0.0, 1.0, -1.0, -1.0, 1.0]
    """
    material = check_material(material)
    g, w = check_oscillation(gamma, omega)
    check_int("cycles", cycles, 1)
    check_int("points_per_cycle", points_per_cycle, 2)
    T = 2 * math.pi / w
    breaks = T * np.arange(cycles + 1)
    te = np.linspace(0.0, cycles * T, cycles * points_per_cycle + 1)
    if dps is not None:
        m = mp_context(dps).mp
        gm, wm = mp_num(m, gamma), mp_num(m, omega)
        Tm = 2 * m.pi / wm
        breaks = [Tm * k for k in range(cycles + 1)]
        te = [Tm * k / points_per_cycle for k in range(cycles * points_per_cycle + 1)]
        return mp_strain(material, breaks, te, lambda x: gm * m.sin(wm * x), lambda x: gm * wm * m.cos(wm * x),
                         0, dps, 64, time_limit, 1 / wm, None)
    return strain_history_reference(material, breaks, lambda x: g * math.sin(w * x),
                                    lambda x: g * w * math.cos(w * x), 0.0, method, rtol, atol,
                                    t_eval=te, time_limit=time_limit, strain_scale=2 * g)
