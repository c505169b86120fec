"""Stress-controlled large-amplitude oscillation (LAOStress) from the exact periodic cycle.

Under the imposed stress sigma = sigma0 sin(theta), theta = omega t (paper, eqs.
``eq:stresselasticviscous`` and ``eq-evol-u-smooth``; the cycle is
:func:`vep_exact.stress_history.stress_oscillation`), the centred strain of the
periodic cycle is odd under half a period, so only odd harmonics appear:

    eps(t) = sigma0 sum_{n odd} [J'_n sin(n theta) - J''_n cos(n theta)],
    J'_n = (2/(sigma0 T)) int_0^T eps sin(n theta) dt,  J''_n = -(2/(sigma0 T)) int_0^T eps cos(n theta) dt,

and the strain rate is sigma0 sum [phi'_n sin(n theta) + phi''_n cos(n theta)]
with the fluidities phi'_n = n omega J''_n (in phase with the stress) and
phi''_n = n omega J'_n.  The stress-controlled LAOS measures are those of
Laeuger & Stettin (Rheol. Acta 49, 909 (2010)) and Dimitriou, Ewoldt &
McKinley (J. Rheol. 57, 27 (2013)): the minimum- and large-stress compliances
and fluidities

    J'_M = d eps'/d sigma at sigma = 0,   J'_L = eps'/sigma at sigma = sigma0,
    phi'_M = d rate'/d sigma at sigma = 0, phi'_L = rate'/sigma at sigma = sigma0,

where eps' and rate' are the parts of strain and strain rate even under
theta -> pi - theta (the averages of the two branches at one stress).  With
sin(n theta) = (-1)^((n-1)/2) T_n(sin theta) (Chebyshev) they are the series

    J'_M = sum n J'_n,  J'_L = sum (-1)^((n-1)/2) J'_n,  phi'_M = sum n phi'_n,  phi'_L = sum (-1)^((n-1)/2) phi'_n,

(derived here) and, from the cycle itself, J'_L = eps(T/4)/sigma0,
J'_M = rate(0)/(omega sigma0), phi'_L = rate(T/4)/sigma0, phi'_M =
d(rate)/dt(0)/(omega sigma0) with d(rate)/dt = (d sigma/dt - mu dU/dt)/eta.
The ratios S_J = (J'_L - J'_M)/J'_L and T_phi = (phi'_L - phi'_M)/phi'_L are
defined here by analogy with the strain-controlled S and T
(:mod:`vep_exact.laos`).  The energy dissipated per cycle is
W = closed-integral of sigma d eps = pi sigma0^2 J''_1.

Harmonic integrals: closed forms on the elastic pieces
(:meth:`~vep_exact.stress_segments.SineStress.elastic_harmonic`), the
collocation's own quadrature on the plastic pieces, Gauss-Legendre panels
elsewhere.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .context import as_context
from .errors import InvalidParameter, check_count, check_int, check_positive, MAX_POINTS
from .families.gauss_collocation import SaturationPiece
from .stress_history import StressOscillationResult, stress_oscillation

__all__ = ["StressHarmonics", "stress_harmonics", "stress_laos_measures", "stress_lissajous",
           "dissipated_energy", "stress_amplitude_sweep", "StressTransient", "stress_transient",
           "plot_stress_lissajous", "StressRatchet", "stress_ratchet", "ratchet_harmonics"]


def _result(obj, sigma0=None, omega=None, ctx=None, dps=None) -> StressOscillationResult:
    if isinstance(obj, StressOscillationResult):
        return obj
    if sigma0 is None or omega is None:
        raise InvalidParameter("give a StressOscillationResult, or a Material with sigma0 and omega")
    return stress_oscillation(obj, sigma0, omega, ctx=ctx, dps=dps)


def _half_integrals(r, n):
    """(int_0^{T/2} eps sin(n w t), int_0^{T/2} eps cos(n w t)), eps counted from t = 0."""
    segs, offsets, load, _ = r._pieces
    ctx = r.ctx
    Is = Ic = 0 * load.T2
    for k, seg in enumerate(segs):
        a, b = seg.t0, seg.t1
        if not b > a:
            continue
        hm = getattr(seg.evaluate, "harmonic", None)
        if hm is not None:
            s_, c_ = hm(n)
        else:   # a piece without its own integrals (the abrupt family's plastic plateau): panels
            s_, c_ = _panel_integrals(ctx, seg.evaluate, a, b, n * load.w, load)
        Is = Is + s_ + offsets[k] * load._int_sin(n, a, b)
        Ic = Ic + c_ + offsets[k] * load._int_cos(n, a, b)
    return Is, Ic


def _panel_integrals(ctx, evaluate, a, b, k, load, nodes=24):
    L = min(min(load.lam, load.T2) / 8, 3 / k)      # the exponential and sin(k t) resolved
    m = max(1, min(4096, int(math.ceil(float((b - a) / L)))))
    if ctx.is_mp:
        f_s = ctx.mp.quad(lambda t: evaluate(ctx.array([t]))[2][0] * ctx.mp.sin(k * t),
                          [a + (b - a) * i / m for i in range(m + 1)])
        f_c = ctx.mp.quad(lambda t: evaluate(ctx.array([t]))[2][0] * ctx.mp.cos(k * t),
                          [a + (b - a) * i / m for i in range(m + 1)])
        return f_s, f_c
    x, w = ctx.gauss_legendre(nodes)
    edges = np.linspace(float(a), float(b), m + 1)
    tt = (edges[:-1, None] + np.diff(edges)[:, None] * x[None, :]).ravel()
    ww = (np.diff(edges)[:, None] * w[None, :]).ravel()
    e = np.asarray(evaluate(tt)[2], dtype=float)
    return float(np.dot(ww, e * np.sin(k * tt))), float(np.dot(ww, e * np.cos(k * tt)))


@dataclass(frozen=True)
class StressHarmonics:
    """Odd harmonics of the strain under sigma0 sin(omega t) and the LAOStress measures.

    ``n`` (odd orders), ``storage`` (J'_n), ``loss`` (J''_n), ``fluidity`` (phi'_n = n omega J''_n),
    ``fluidity_loss`` (phi''_n = n omega J'_n), ``ratio`` (|J*_n|/|J*_1|, e.g. J3/J1 at n = 3);
    the series measures ``J_M``, ``J_L``, ``phi_M``, ``phi_L``, ``S_J``, ``T_phi``;
    ``J1_error``, ``J2_error``: the difference between J'_1, J''_1 of the cycle and the same
    integrals by Gauss-Legendre panels of the evaluated strain (an a-posteriori estimate).

    Below yield (sigma0 < mu U_Y) the material is a Kelvin-Voigt solid: J' - i J'' = 1/(mu + i eta omega)
    = 1/(2 + i), so J' = 2/5, J'' = 1/5 (and no higher harmonics):

    >>> from vep_exact import Heaviside, Material
    >>> h = stress_harmonics(Material(2.0, 1.0, Heaviside(1.0)), 1.0, 1.0, nmax=3)
    >>> isinstance(h, StressHarmonics), round(float(h.storage[0]), 12), round(float(h.loss[0]), 12)
    (True, 0.4, 0.2)
    >>> bool(abs(h.ratio[1]) < 1e-12)                                   # J3/J1
    True
    """

    n: np.ndarray
    storage: np.ndarray
    loss: np.ndarray
    fluidity: np.ndarray
    fluidity_loss: np.ndarray
    ratio: np.ndarray
    J_M: object
    J_L: object
    phi_M: object
    phi_L: object
    S_J: object
    T_phi: object
    J1_error: object
    J2_error: object

    def records(self):
        return [{"n": int(k), "J_n_storage": a, "J_n_loss": b, "phi_n": c, "phi_n_loss": d, "ratio": e}
                for k, a, b, c, d, e in zip(self.n, self.storage, self.loss, self.fluidity,
                                            self.fluidity_loss, self.ratio)]


def stress_harmonics(result_or_material, sigma0=None, omega=None, nmax=15, ctx=None, dps=None) -> StressHarmonics:
    """Odd harmonics J'_n, J''_n (n <= nmax) of the strain of the periodic stress-controlled cycle.

    >>> from vep_exact import Material, Heaviside
    >>> h = stress_harmonics(Material(2.0, 1.0, Heaviside(1.0)), 1.0, 1.0, nmax=3)  # below yield
    >>> [round(float(x), 12) for x in h.storage], [round(float(x), 12) for x in h.loss]
    ([0.4, 0.0], [0.2, 0.0])
    """
    r = _result(result_or_material, sigma0, omega, ctx, dps)
    nmax = check_int("nmax", nmax)
    if nmax < 1:
        raise InvalidParameter(f"nmax={nmax!r} must be >= 1")
    check_count("nmax", nmax, 1001)
    ctx = r.ctx
    segs, offsets, load, _ = r._pieces
    w, s0c, T2 = load.w, r.sigma0, load.T2
    T = 2 * T2
    c = r.strain_offset
    orders = list(range(1, nmax + 1, 2))
    Js, Jl = [], []
    for n in orders:
        Is, Ic = _half_integrals(r, n)
        Is_c = Is - c * 2 / (n * w)
        Js.append(4 * Is_c / (s0c * T))
        Jl.append(-4 * Ic / (s0c * T))
    dtype = object if ctx.is_mp else float
    Js, Jl = np.array(Js, dtype=dtype), np.array(Jl, dtype=dtype)
    nn = np.array(orders)
    sg = np.array([(-1) ** ((k - 1) // 2) for k in orders])
    phi = nn * w * Jl
    phil = nn * w * Js
    mod = np.array([ctx.sqrt(a * a + b * b) for a, b in zip(Js, Jl)], dtype=dtype)
    J_M, J_L = np.sum(nn * Js), np.sum(sg * Js)
    p_M, p_L = np.sum(nn * phi), np.sum(sg * phi)
    # a-posteriori check of J'_1, J''_1: panels of the evaluated strain instead of the carried integrals
    Is = Ic = 0 * T2
    for k, seg in enumerate(segs):
        if seg.t1 > seg.t0:
            if ctx.is_mp and isinstance(seg.evaluate, SaturationPiece):
                # a collocation piece: its own stored steps, all nodes in one evaluation (not
                # mpmath's quad, point by point: 150 s against ~2 s at 30 digits)
                s_, c_ = seg.evaluate.harmonic(1, nodes=16, carried=False)
            else:
                s_, c_ = _panel_integrals(ctx, seg.evaluate, seg.t0, seg.t1, w, load)
            Is = Is + s_ + offsets[k] * load._int_sin(1, seg.t0, seg.t1)
            Ic = Ic + c_ + offsets[k] * load._int_cos(1, seg.t0, seg.t1)
    e1 = ctx.fabs(4 * (Is - c * 2 / w) / (s0c * T) - r.J1) + 16 * ctx.eps * ctx.fabs(r.J1)
    e2 = ctx.fabs(-4 * Ic / (s0c * T) - r.J2) + 16 * ctx.eps * ctx.fabs(r.J2)
    return StressHarmonics(nn, Js, Jl, phi, phil, mod / mod[0], J_M, J_L, p_M, p_L,
                           (J_L - J_M) / J_L, (p_L - p_M) / p_L, e1, e2)


def stress_laos_measures(result_or_material, sigma0=None, omega=None, ctx=None, dps=None):
    """J'_M, J'_L, phi'_M, phi'_L, S_J, T_phi from the cycle itself (all harmonics, no truncation).

    J'_L = eps(T/4)/sigma0, J'_M = rate(0)/(omega sigma0), phi'_L = rate(T/4)/sigma0,
    phi'_M = rate'(0)/(omega sigma0), rate' = (omega sigma0 - mu dU/dt(0))/eta at t = 0
    (see the module docstring).

    >>> from vep_exact import Material, Heaviside
    >>> m = stress_laos_measures(Material(2.0, 1.0, Heaviside(1.0)), 1.0, 1.0)   # Kelvin-Voigt
    >>> [round(float(m[k]), 12) for k in ("J_M", "J_L")]
    [0.4, 0.4]
    """
    r = _result(result_or_material, sigma0, omega, ctx, dps)
    ctx = r.ctx
    segs, _, load, material = r._pieces
    mu, eta = material.params(ctx)
    w, s0 = r.omega, r.sigma0
    T2 = load.T2
    U, R, E = r.evaluate(ctx.array([0 * T2, T2 / 2]))
    U0 = U[0]
    yf = material.yield_function
    lam = load.lam
    # dU/dt at t = 0: loading (sign(s - U) = sign(U), |U| >= U_y) follows the plastic law
    r0 = -U0                     # s(0) - U(0) in units of mu
    loading = r0 * U0 > 0 and ctx.fabs(U0) >= yf.U_y_in(ctx)
    dU = r0 / lam * (1 - (yf.h(ctx.array([U0]), ctx)[0] if loading else 0))
    rate_dot = (w * s0 - mu * dU) / eta
    J_L = E[1] / s0
    J_M = R[0] / (w * s0)
    p_L = R[1] / s0
    p_M = rate_dot / (w * s0)
    return {"J_M": J_M, "J_L": J_L, "phi_M": p_M, "phi_L": p_L, "S_J": (J_L - J_M) / J_L,
            "T_phi": (p_L - p_M) / p_L}


def stress_lissajous(result_or_material, sigma0=None, omega=None, points=256, ctx=None, dps=None):
    """(times, stress, strain, strain rate) of one period at ``points`` equally spaced times (strain centred).

    Examples
    --------
    Below yield (sigma0 < mu U_Y) the material is a Kelvin-Voigt solid: J' - i J'' = 1/(mu + i eta omega)
    = 1/(2 + i), so J' = 2/5, J'' = 1/5: eps = sigma0 (J' sin - J'' cos) on the cycle.

    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> t, stress, strain, rate = stress_lissajous(Material(2.0, 1.0, Heaviside(1.0)), 1.0, 1.0, points=8)
    >>> bool(np.allclose(strain, 0.4 * np.sin(t) - 0.2 * np.cos(t), atol=1e-14))
    True
    """
    r = _result(result_or_material, sigma0, omega, ctx, dps)
    points = check_int("points", points)
    if points < 2:
        raise InvalidParameter(f"points={points!r} must be >= 2")
    check_count("points", points, MAX_POINTS)
    ctx = r.ctx
    T = 2 * ctx.pi / r.omega
    t = ctx.array([T * k / points for k in range(points)])
    U, R, E = r.evaluate(t)
    return t, r.sigma0 * ctx.sin(r.omega * t), E, R


def dissipated_energy(result_or_material, sigma0=None, omega=None, ctx=None, dps=None):
    """W = closed-integral of sigma d eps over one cycle = pi sigma0^2 J''_1 (J/m^3 for sigma in Pa).

    Examples
    --------
    Kelvin-Voigt below yield: the energy per cycle is pi sigma0^2 J'' = pi/5:

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> bool(abs(dissipated_energy(Material(2.0, 1.0, Heaviside(1.0)), 1.0, 1.0) - math.pi / 5) < 1e-14)
    True
    """
    r = _result(result_or_material, sigma0, omega, ctx, dps)
    return r.ctx.pi * r.sigma0 * r.sigma0 * r.J2


def stress_amplitude_sweep(material, sigma0s, omega, ctx=None, dps=None):
    """J', J'' (and G', G'') of the periodic cycle for each stress amplitude: a dict of arrays.

    Examples
    --------
    Below yield J' and J'' do not depend on sigma0 (Kelvin-Voigt, 2/5 and 1/5):

    >>> from vep_exact import Heaviside, Material
    >>> r = stress_amplitude_sweep(Material(2.0, 1.0, Heaviside(1.0)), [0.5, 1.0], 1.0)
    >>> [round(float(x), 12) for x in r["J1"]], [round(float(x), 12) for x in r["J2"]]
    ([0.4, 0.4], [0.2, 0.2])
    """
    try:
        vals = list(sigma0s)
    except TypeError:
        raise InvalidParameter(f"sigma0s={sigma0s!r} must be a list of stress amplitudes") from None
    if not vals:
        raise InvalidParameter("sigma0s is empty")
    check_count("sigma0s", len(vals), MAX_POINTS)
    ctx = as_context(ctx, dps)
    out = {"sigma0": [], "J1": [], "J2": [], "G1": [], "G2": []}
    for s in vals:
        r = stress_oscillation(material, s, omega, ctx=ctx)
        for key, v in (("sigma0", r.sigma0), ("J1", r.J1), ("J2", r.J2), ("G1", r.G1), ("G2", r.G2)):
            out[key].append(v)
    dtype = object if ctx.is_mp else float
    return {k: np.array(v, dtype=dtype) for k, v in out.items()}


@dataclass(frozen=True)
class StressTransient:
    """The response to sigma0 sin(omega t) switched on at t = 0 from U(0) = U_start, half period by half period.

    ``t_half`` (k T/2), ``U_half`` and ``strain_half``: U and the strain (0 at t = 0) at those times;
    ``U_periodic``: U(0) of the periodic cycle; ``strain_shift``: eps(t) - eps_centred(t) at the last
    half period, the strain offset the transient leaves (it tends to a constant as the cycle is reached).
    ``evaluate(times)`` gives (U, strain rate, strain) for 0 <= t <= the last half period.

    Kelvin-Voigt from rest: U(t) = 0.4 sin t - 0.2 cos t + 0.2 exp(-2 t) (mu = 2, eta = 1, omega = 1),
    so at t = T/2 = pi, U = 0.2 (1 + exp(-2 pi)):

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> tr = stress_transient(Material(2.0, 1.0, Heaviside(1.0)), 1.0, 1.0, cycles=2)
    >>> bool(abs(tr.U_half[1] - 0.2 * (1 + math.exp(-2 * math.pi))) < 1e-14)
    True
    """

    t_half: np.ndarray
    U_half: np.ndarray
    strain_half: np.ndarray
    U_periodic: object
    strain_shift: object
    ctx: object = None
    _halves: object = None

    def evaluate(self, times):
        ctx = self.ctx
        t = ctx.array(times)
        flat = t.reshape(-1)
        T2 = self.t_half[1]
        out = [ctx.zeros_like(flat) for _ in range(3)]
        for i, ti in enumerate(flat):
            k = min(int(math.floor(float(ti / T2))), len(self._halves) - 1)
            if k < 0 or ti > self.t_half[-1]:
                raise InvalidParameter(f"time {float(ti)!r} must be in [0, {float(self.t_half[-1])!r}]")
            sgn, segs, offs = self._halves[k]
            tau = ti - k * T2
            for j in range(len(segs) - 1, -1, -1):
                if tau >= segs[j].t0 or j == 0:
                    u, r_, e = segs[j].evaluate(ctx.array([tau]))
                    out[0][i], out[1][i] = sgn * u[0], sgn * r_[0]
                    out[2][i] = self.strain_half[k] + sgn * (offs[j] + e[0])
                    break
        return tuple(o.reshape(t.shape) for o in out)


def stress_transient(material, sigma0, omega, cycles=5, U_start=0, ctx=None, dps=None) -> StressTransient:
    """Start-up of sigma0 sin(omega t) from rest (U_start = 0) or from a prepared state U(0) = U_start.

    Since s(t + T/2) = -s(t), the half period k is the mirror image of the half period from
    (-1)^k U(k T/2) (:meth:`~vep_exact.families.base.YieldFunction.stress_oscillation_half`).

    Examples
    --------
    Kelvin-Voigt from rest: U(t) = 0.4 sin t - 0.2 cos t + 0.2 exp(-2 t) (mu = 2, eta = 1, omega = 1),
    so at t = T/2 = pi, U = 0.2 (1 + exp(-2 pi)):

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> tr = stress_transient(Material(2.0, 1.0, Heaviside(1.0)), 1.0, 1.0, cycles=2)
    >>> bool(abs(tr.U_half[1] - 0.2 * (1 + math.exp(-2 * math.pi))) < 1e-14)
    True
    """
    from .stress_segments import SineStress

    ctx = as_context(ctx, dps)
    cycles = check_int("cycles", cycles)
    if cycles < 1:
        raise InvalidParameter(f"cycles={cycles!r} must be >= 1")
    check_count("cycles", cycles, 10_000)
    check_positive("sigma0", sigma0)
    check_positive("omega", omega)
    if float(material.eta) <= 0:
        raise InvalidParameter("stress_transient needs eta > 0")
    per = stress_oscillation(material, sigma0, omega, ctx=ctx)
    mu, eta = material.params(ctx)
    load = SineStress(ctx, ctx.convert(sigma0) / mu, ctx.convert(omega), eta / mu)
    yf = material.yield_function
    u = ctx.convert(U_start)
    th, uh, eh, halves = [0 * load.T2], [u], [0 * u], []
    for k in range(2 * cycles):
        sgn = -1 if k % 2 else 1
        segs = yf.stress_oscillation_half(load, sgn * u, ctx)
        offs = [0 * u]
        for seg in segs[:-1]:
            offs.append(offs[-1] + seg.evaluate(ctx.array([seg.t1]))[2][0])
        Ue, _, ee = segs[-1].evaluate(ctx.array([load.T2]))
        halves.append((sgn, segs, offs))
        u = sgn * Ue[0]
        eh.append(eh[-1] + sgn * (offs[-1] + ee[0]))
        uh.append(u)
        th.append((k + 1) * load.T2)
    dtype = object if ctx.is_mp else float
    last_centred = per.evaluate(ctx.array([th[-1]]))[2][0]
    return StressTransient(np.array(th, dtype=dtype), np.array(uh, dtype=dtype), np.array(eh, dtype=dtype),
                           per.U0, eh[-1] - last_centred, ctx, halves)


@dataclass(frozen=True)
class StressRatchet:
    """The periodic state under sigma_m + sigma0 sin(omega t): U(T) = U(0), the strain ratcheting per cycle.

    ``U0``: U at t = 0 (mod T); ``strain_per_cycle``: eps(t + T) - eps(t); ``ratchet_rate``: that over T
    (the mean strain rate, (sigma_m - mu <U>)/eta); ``switches``: regime changes in [0, T).
    ``evaluate(times)``: (U, strain rate, strain) at times t >= 0 along the periodic state, the
    strain counted from t = 0 (it grows by ``strain_per_cycle`` each period).

    Below yield there is no ratchet: the strain per cycle is zero.

    >>> from vep_exact import Heaviside, Material
    >>> r = stress_ratchet(Material(1.0, 1.0, Heaviside(1.0)), 0.3, 0.5, 1.0)
    >>> isinstance(r, StressRatchet), abs(float(r.strain_per_cycle)) < 1e-14
    (True, True)
    """

    sigma_mean: object
    sigma0: object
    omega: object
    U0: object
    strain_per_cycle: object
    ratchet_rate: object
    switches: tuple
    ctx: object = None
    _segs: object = None

    def evaluate(self, times):
        ctx = self.ctx
        t = ctx.array(times)
        flat = t.reshape(-1)
        if np.any(np.asarray(flat < 0, dtype=bool)):
            raise InvalidParameter("times must be >= 0")
        T = 2 * ctx.pi / self.omega
        k = np.array([int(math.floor(float(ti / T))) for ti in flat], dtype=int)
        tau = ctx.array([ti - int(ki) * T for ti, ki in zip(flat, k)])
        neg = np.asarray(tau < 0, dtype=bool)        # float64 rounding of the floor near a multiple of T
        if np.any(neg):
            tau = ctx.where(neg, tau + T, tau)
            k = np.where(neg, k - 1, k)
        segs, offsets = self._segs
        U, R, E = ctx.zeros_like(tau), ctx.zeros_like(tau), ctx.zeros_like(tau)
        done = np.zeros(tau.shape, dtype=bool)
        for j in range(len(segs) - 1, -1, -1):
            sel = ~done & (np.asarray(tau >= segs[j].t0, dtype=bool) | (j == 0))
            if np.any(sel):
                u_, r_, e_ = segs[j].evaluate(tau[sel])
                U[sel], R[sel], E[sel] = u_, r_, offsets[j] + e_
                done |= sel
        E = E + ctx.array([int(ki) for ki in k]) * self.strain_per_cycle
        return U.reshape(t.shape), R.reshape(t.shape), E.reshape(t.shape)


def stress_ratchet(material, sigma_mean, sigma0, omega, ctx=None, dps=None) -> StressRatchet:
    """Ratcheting under a stress offset, sigma = sigma_mean + sigma0 sin(omega t) (eta > 0).

    The stress has no half-period antisymmetry, so the periodic state is the fixed point
    U(T) = U(0) of the full-period map, every yield function (the abrupt one included) through
    the collocation route of :mod:`vep_exact.families.stress_ode` (eqs. ``eq:stresselasticviscous``,
    ``eq-evol-u-smooth``); the strain then grows by ``strain_per_cycle`` every period.

    >>> from vep_exact import Material, Heaviside
    >>> r = stress_ratchet(Material(1.0, 1.0, Heaviside(1.0)), 0.3, 0.5, 1.0)   # below yield: no ratchet
    >>> abs(float(r.strain_per_cycle)) < 1e-14
    True
    """
    from .creep import _check_stress
    from .families.stress_ode import numerical_oscillation_half
    from .stress_segments import SineStress

    ctx = as_context(ctx, dps)
    _check_stress("sigma_mean", sigma_mean)
    check_positive("sigma0", sigma0)
    check_positive("omega", omega)
    if float(material.eta) <= 0:
        raise InvalidParameter("stress_ratchet needs eta > 0")
    mu, eta = material.params(ctx)
    yf = material.yield_function
    sm, s0 = ctx.convert(sigma_mean) / mu, ctx.convert(sigma0) / mu
    load = SineStress(ctx, s0, ctx.convert(omega), eta / mu, sm)
    T = 2 * load.T2
    Y = yf.U_Y_in(ctx)
    top = ctx.fabs(sm) + s0
    bound = Y if top > Y else top
    cache = {}

    def full(u):
        if u not in cache:
            cache.clear()
            cache[u] = numerical_oscillation_half(yf, load, u, ctx, t_end=T)
        return cache[u]

    def F(u):   # U(T; u) - u: decreasing, F(-bound) >= 0 >= F(bound)
        segs = full(u)
        return segs[-1].evaluate(ctx.array([T]))[0][0] - u

    lo, hi = -bound, bound
    Flo, Fhi = F(lo), F(hi)
    tol = 16 * ctx.eps
    u = ctx.regula_falsi(F, lo, hi, Flo, Fhi, xtol=tol * bound, ftol=tol * bound / 8, increasing=False)
    segs = full(u)
    offsets = [0 * T]
    for seg in segs:
        offsets.append(offsets[-1] + seg.evaluate(ctx.array([seg.t1]))[2][0])
    dE = offsets.pop()
    sw = []
    for seg in segs:
        if seg.t1 > seg.t0 and (not sw or sw[-1][1] != seg.kind):
            sw.append((seg.t0, seg.kind))
    return StressRatchet(ctx.convert(sigma_mean), ctx.convert(sigma0), ctx.convert(omega), u, dE, dE / T,
                         tuple(sw), ctx, (segs, offsets))


def ratchet_harmonics(ratchet, nmax=8):
    """Harmonics of the strain of the ratcheting state, every order n = 1..nmax (no half-period symmetry).

    The strain less its drift, eps(t) - (ratchet rate) t, is T-periodic under sigma_m + sigma0
    sin(omega t); written sigma0 sum_n (J'_n sin(n omega t) - J''_n cos(n omega t)) + const,
    J'_n = 2/(sigma0 T) int_0^T eps~ sin(n omega t) dt and J''_n = -2/(sigma0 T) int_0^T eps~ cos(n omega t) dt
    (the compliances of the stress-controlled LAOS analysis, convention as in
    :func:`~vep_exact.stress_laos.stress_harmonics`, with even orders since sigma_m breaks the
    symmetry).
    The integrals come from each piece (closed forms on elastic pieces, the collocation's own steps
    on plastic ones) plus the closed forms of the offsets and of int_0^T t sin(k t) dt = -T/k.
    Returns (orders, J'_n, J''_n) as arrays.

    >>> from vep_exact import Material, Heaviside
    >>> r = stress_ratchet(Material(1.0, 1.0, Heaviside(1.0)), 0.3, 0.5, 1.0)   # below yield: Kelvin-Voigt
    >>> n, Js, Jl = ratchet_harmonics(r, nmax=2)
    >>> [round(float(x), 12) for x in Js], [round(float(x), 12) for x in Jl]
    ([0.5, 0.0], [0.5, 0.0])
    """
    nmax = check_int("nmax", nmax)
    if nmax < 1:
        raise InvalidParameter(f"nmax={nmax!r} must be >= 1")
    check_count("nmax", nmax, 1001)
    ctx = ratchet.ctx
    segs, offsets = ratchet._segs
    w = ratchet.omega
    T = 2 * ctx.pi / w
    load = _segment_load(segs)
    Js, Jl = [], []
    for n in range(1, nmax + 1):
        Is = Ic = 0 * T
        for k, seg in enumerate(segs):
            a, b = seg.t0, seg.t1
            if not b > a:
                continue
            s_, c_ = seg.evaluate.harmonic(n)
            Is = Is + s_ + offsets[k] * load._int_sin(n, a, b)
            Ic = Ic + c_ + offsets[k] * load._int_cos(n, a, b)
        Is = Is + ratchet.ratchet_rate * T / (n * w)      # minus rate * int_0^T t sin(n w t) dt = -T/(n w)
        Js.append(2 * Is / (ratchet.sigma0 * T))
        Jl.append(-2 * Ic / (ratchet.sigma0 * T))
    dtype = object if ctx.is_mp else float
    return np.arange(1, nmax + 1), np.array(Js, dtype=dtype), np.array(Jl, dtype=dtype)


def _segment_load(segs):
    """The SineStress the segments were computed under (every piece holds it)."""
    for seg in segs:
        load = getattr(seg.evaluate, "load", None)
        if load is not None:
            return load
    raise InvalidParameter("the ratchet state holds no segments")


def plot_stress_lissajous(result_or_material, filename, sigma0=None, omega=None, points=512):
    """Elastic (strain vs stress) and viscous (rate vs stress) Lissajous curves to a figure file.

    Examples
    --------
    >>> import os, tempfile
    >>> from vep_exact import Heaviside, Material
    >>> path = os.path.join(tempfile.mkdtemp(), "lissajous.png")
    >>> _ = plot_stress_lissajous(Material(2.0, 1.0, Heaviside(1.0)), path, 1.0, 1.0, points=64)
    >>> os.path.getsize(path) > 0
    True
    """
    from .plotting import new_figure, save_figure_file

    t, s, e, r = stress_lissajous(result_or_material, sigma0, omega, points)
    fig, ax = new_figure(1, 2, figsize=(8, 3.4))
    ax[0, 0].plot(np.asarray(s, float), np.asarray(e, float))
    ax[0, 0].set_xlabel("stress (Pa)")
    ax[0, 0].set_ylabel("strain (centred)")
    ax[0, 1].plot(np.asarray(s, float), np.asarray(r, float))
    ax[0, 1].set_xlabel("stress (Pa)")
    ax[0, 1].set_ylabel("strain rate (1/s)")
    return save_figure_file(fig, filename)
