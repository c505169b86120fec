"""Large-amplitude oscillatory shear from the exact periodic cycle: harmonics, Chebyshev, Lissajous, SRFS.

Paper, section "Hysteresis cycle and non-linear response" and the strain-rate
frequency superposition paragraph of "Comparison with experiments".

With eps = gamma sin(theta), theta = omega t, the stress of the periodic
cycle is odd under half a period (U(t + T/2) = -U(t)), so only odd harmonics
appear:

    sigma(t) = gamma sum_{n odd} [G'_n sin(n theta) + G''_n cos(n theta)],
    G'_n = (1/(pi gamma)) int_0^{2pi} sigma sin(n theta) d theta  (n = 1: eq. G''integral).

Chebyshev coefficients (Ewoldt, Hosoi & McKinley, J. Rheol. 52, 1427 (2008)):
e_n = G'_n (-1)^((n-1)/2), v_n = G''_n / omega; the LAOS measures

    G'_M = sum n G'_n,  G'_L = sum G'_n (-1)^((n-1)/2),
    eta'_M = (1/omega) sum n G''_n (-1)^((n-1)/2),  eta'_L = (1/omega) sum G''_n,
    S = (G'_L - G'_M)/G'_L,  T = (eta'_L - eta'_M)/eta'_L.

From the exact cycle these limits have closed forms (derived here, checked by
the tests against finite differences of the cycle): the elastic stress is
sigma'(eps) = mu (U_up(eps) - U_up(-eps))/2 and the viscous stress
sigma''(rate) = mu (U_up(x) + U_up(-x))/2 + eta rate (x = gamma sqrt(1 - (rate/(gamma omega))^2)), so

    G'_L = mu U_m/gamma,  G'_M = mu U_up'(0) (= mu (1 - h(U_up(0))) on a plastic piece, mu if elastic),
    eta'_L = mu U_up(0)/(gamma omega) + eta,  eta'_M = eta.

The harmonics are computed by Gauss-Legendre quadrature of the time signal on
the smooth pieces between switch times: fixed panels in float64, panels bisected
to the working precision in mp (the stress sampled once per round for every
order); in mp they are mp numbers.  A cycle from a prepared state (``U0``) has
a mean stress; the harmonics are those of the oscillating part.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .context import as_context
from .errors import InvalidParameter, NoConvergence, check_positive
from .cycle import periodic_cycle
from .cycle_moduli import moduli

__all__ = ["Harmonics", "harmonics", "laos_measures", "lissajous", "plot_lissajous", "srfs"]


@dataclass(frozen=True)
class Harmonics:
    """Odd harmonics of the stress of the periodic cycle (Pa per unit strain).

    Attributes: ``n`` (odd orders), ``storage`` (G'_n), ``loss`` (G''_n),
    ``e`` and ``v`` (Chebyshev coefficients, v in Pa s), and the truncated-series
    LAOS measures ``G_M``, ``G_L``, ``eta_M``, ``eta_L``, ``S``, ``T``.

    Examples
    --------
    Abrupt elasto-plastic cycle at gamma = 2 U_Y: G'_1 = mu/2, G''_1 = 4 mu U_Y (gamma - U_Y)/(pi gamma^2);
    the harmonics against a plain FFT of the sampled exact cycle:

    >>> import math
    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.waveform import fft_harmonics, waveform
    >>> m = Material(1.0, 0.0, Heaviside(1.0))
    >>> h = harmonics(m, 2.0, nmax=5)
    >>> isinstance(h, Harmonics), h.n.tolist()
    (True, [1, 3, 5])
    >>> round(float(h.storage[0]), 12), bool(abs(h.loss[0] - 1 / math.pi) < 1e-14)
    (0.5, True)
    >>> w = waveform(m, 2.0, points_per_cycle=4096, analysis=False)
    >>> k, Gp, Gpp = fft_harmonics(w.t, w.stress, 1.0, 2.0, n_max=5)
    >>> bool(np.allclose(Gpp, h.loss, atol=1e-5)), bool(np.allclose(Gp, h.storage, atol=1e-5))
    (True, True)
    """

    n: np.ndarray
    storage: np.ndarray
    loss: np.ndarray
    e: np.ndarray
    v: np.ndarray
    omega: float
    G_M: float
    G_L: float
    eta_M: float
    eta_L: float
    S: float
    T: float

    def records(self):
        return [{"n": int(k), "G_n_storage": a, "G_n_loss": b, "e_n": c, "v_n": d}
                for k, a, b, c, d in zip(self.n, self.storage, self.loss, self.e, self.v)]


def _cycle(obj, gamma=None, omega=1, ctx=None, dps=None, U0=None):
    from .cycle import PeriodicCycle

    if isinstance(obj, PeriodicCycle):
        return obj
    if gamma is None:
        raise InvalidParameter("give a PeriodicCycle, or a Material and gamma")
    return periodic_cycle(obj, gamma, omega=omega, ctx=ctx, dps=dps, U0=U0)


def _up_leg_cuts(c):
    """Phases of the switches of the up-leg in [-pi/2, pi/2] (numbers of the cycle's context), sorted."""
    ctx = c.ctx
    half = ctx.pi / 2
    inner = sorted({c.omega * t for t in c.switch_times if -half < c.omega * t < half}, key=float)
    return [-half] + inner + [half]


def _mp_gauss(ctx, degree):
    """Gauss-Legendre rule of 3 2^(degree-1) nodes on [0, 1] at the context's precision (cached)."""
    from .quadrature import _mp_nodes

    return _mp_nodes(ctx, degree)


def _non_analytic_switches(c, cuts):
    """The interior cuts of the up-leg next to which the stress may not be analytic: the start of the plastic
    piece (eps = -gamma + U_m + U_y) when the family's loading branch is not analytic there (a non-integer
    power, graded_top > 0, or a yield function without closed forms).  The elastic pieces are linear in eps,
    an abrupt family's plastic piece constant: both analytic."""
    yf = c.material.yield_function
    if yf.abrupt or len(cuts) < 3:
        return []
    ctx = c.ctx
    sp = yf.moduli_parametrisation(ctx)
    if sp.exact and not sp.graded_top > 0:
        return []
    e1 = -c.gamma + c.U_m + yf.U_y_in(ctx)
    out = []
    for a, b in zip(cuts[1:-1], cuts[2:]):
        if c.gamma * ctx.mp.sin((a + b) / 2) > e1:   # the piece after the cut a is plastic
            out.append(a)
            break
    return out


def _mp_harmonic_integrals(c, orders):
    """int_{-pi/2}^{pi/2} sigma(theta) (sin k theta, cos k theta) d theta for every k of ``orders`` (mp).

    Gauss-Legendre panels on the smooth pieces between the switch phases of the up-leg, bisected where a
    rule of n nodes and one of n/2 differ by more than 10^-(dps+1) of the stress scale times the panel
    width (towards a switch where the stress is not analytic, and where complex singularities come close
    at large amplitude); every round samples the stress once at the nodes of all open panels, for all
    orders at once.  n = 3 2^(d-1) >= 0.6 dps + 8 nodes.  Returns (sin integrals, cos integrals, error
    bound), mp numbers."""
    ctx = c.ctx
    m = ctx.mp
    degree = 2
    while 3 * 2 ** (degree - 1) < 0.6 * ctx.dps + 8:
        degree += 1
    (xf, wf), (xc, wc) = _mp_gauss(ctx, degree), _mp_gauss(ctx, degree - 1)
    mu, eta = c.material.params(ctx)
    scale = abs(mu) * abs(c.U_m) + abs(eta) * c.gamma * c.omega
    tol = scale * m.mpf(10) ** (-(ctx.dps + 1))
    cuts = _up_leg_cuts(c)
    switch_set = set(_non_analytic_switches(c, cuts))
    width_floor = m.pi * m.mpf(10) ** (-(ctx.dps + 4))
    ks = np.array([m.mpf(int(k)) for k in orders], dtype=object)
    # a panel is (a, b, touches a switch): next to a switch the stress may not be analytic (h(U) of a
    # non-integer power, a jump of h'), and the rules converge only algebraically there
    open_panels = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        mid = (a + b) / 2
        open_panels += [(a, mid, a in switch_set), (mid, b, b in switch_set)]
    S = [m.zero] * len(ks)
    C = [m.zero] * len(ks)
    err = m.zero
    for _ in range(200):
        if not open_panels:
            break
        nodes = []
        for a, b, _ in open_panels:
            h = b - a
            nodes += [a + h * x for x in xf] + [a + h * x for x in xc]
        sig = c.sample(ctx.array(nodes) / c.omega)[3] - c.mean_stress   # the harmonics of the oscillating part
        th = np.array(nodes, dtype=object)
        sk = {int(k): ctx.sin(th * k) for k in ks}
        ck = {int(k): ctx.cos(th * k) for k in ks}
        nf, nc = len(xf), len(xc)
        stride = nf + nc
        still = []
        for i, (a, b, at_switch) in enumerate(open_panels):
            h = b - a
            lo = i * stride
            f_idx = slice(lo, lo + nf)
            c_idx = slice(lo + nf, lo + stride)
            qs_f = [h * np.dot(wf, sig[f_idx] * sk[int(k)][f_idx]) for k in orders]
            qc_f = [h * np.dot(wf, sig[f_idx] * ck[int(k)][f_idx]) for k in orders]
            qs_c = [h * np.dot(wc, sig[c_idx] * sk[int(k)][c_idx]) for k in orders]
            qc_c = [h * np.dot(wc, sig[c_idx] * ck[int(k)][c_idx]) for k in orders]
            d = max(max(abs(x - y) for x, y in zip(qs_f, qs_c)), max(abs(x - y) for x, y in zip(qc_f, qc_c)))
            # away from the switches the rules converge geometrically (error ~ rho^-2n): the fine rule's
            # error is about the square of the coarse one's, d^2 / (scale h); next to one, d itself bounds it
            accept = d <= tol * h if at_switch else d * d <= tol * h * scale * h
            if accept or h < width_floor:
                S = [u + v for u, v in zip(S, qs_f)]
                C = [u + v for u, v in zip(C, qc_f)]
                err += d
            else:
                # towards a switch geometrically (ratio 1/4: the new panel beside the small one still sees the
                # switch at a third of its width, Bernstein parameter 3), elsewhere by halves
                mid = a + h / 4 if (at_switch and a in switch_set) else (b - h / 4 if at_switch else (a + b) / 2)
                still += [(a, mid, a in switch_set), (mid, b, b in switch_set)]
        open_panels = still
    else:  # pragma: no cover - the width floor ends the bisection long before
        raise NoConvergence("the harmonics quadrature did not converge")
    return S, C, err


def _guarded_ratio(num, den, floor):
    """(num/den) with round-off-level guards: 0 when |num| <= floor (the difference is noise) or
    |den| <= floor (no measure to normalise by: 0 by convention, as for an elastic cycle)."""
    if abs(den) <= floor or abs(num) <= floor:
        return 0 * abs(den)
    return num / den


def harmonics(cycle_or_material, gamma=None, omega=1, nmax=15, ctx=None, dps=None, panels=8, nodes=48, *,
              U0=None) -> Harmonics:
    """Odd Fourier harmonics G'_n, G''_n (n <= nmax) and Chebyshev coefficients of the exact cycle.

    Float64: Gauss-Legendre (``panels`` x ``nodes`` per smooth piece of the
    up-leg, split at every switch time), accurate to about 1e-12 relative for
    moderate amplitudes.  mp: Gauss-Legendre panels between the switch phases,
    bisected to the working precision (:func:`_mp_harmonic_integrals`); the
    results are mp numbers.  The up-leg gives the whole coefficient by the
    half-wave symmetry: G'_n = (2/(pi gamma)) int_{-pi/2}^{pi/2} sigma sin(n theta) d theta, of the
    oscillating stress (the mean stress of a cycle from a prepared state ``U0`` apart, see
    :func:`vep_exact.cycle.periodic_cycle`).

    The truncated-series measures G'_M, G'_L, eta'_M, eta'_L (sums over n <= nmax, what a
    MITlaos-type analysis with nmax harmonics computes) carry round-off-level guards: S (T) is 0
    when G'_L - G'_M (eta'_L - eta'_M) or G'_L (eta'_L) is below the quadrature's noise
    (an elastic cycle has T = 0, not the ratio of two rounding errors).

    >>> from vep_exact import Material, Heaviside
    >>> h = harmonics(Material(1.0, 0.0, Heaviside(1.0)), 0.5)   # elastic: one harmonic
    >>> round(float(h.storage[0]), 12), round(float(abs(h.storage[1])), 12), float(h.T)
    (1.0, 0.0, 0.0)
    """
    c = _cycle(cycle_or_material, gamma, omega, ctx, dps, U0)
    if int(nmax) < 1:
        raise InvalidParameter(f"nmax={nmax!r} must be >= 1")
    ctx = c.ctx
    orders = np.arange(1, int(nmax) + 1, 2)
    if ctx.is_mp:
        m = ctx.mp
        Si, Ci, qerr = _mp_harmonic_integrals(c, orders)
        f = 2 / (m.pi * c.gamma)
        Gs = np.array([f * x for x in Si], dtype=object)
        Gl = np.array([f * x for x in Ci], dtype=object)
        om = c.omega
        noise = f * qerr + 64 * ctx.eps * f * (abs(c.U_m) * abs(c.material.params(ctx)[0]))
    else:
        g = float(c.gamma)
        om = float(c.omega)
        cuts = [float(x) for x in _up_leg_cuts(c)]
        x, w = ctx.gauss_legendre(int(nodes))
        ths, ws = [], []
        for a, b in zip(cuts[:-1], cuts[1:]):
            edges = np.linspace(a, b, int(panels) + 1)
            for p0, p1 in zip(edges[:-1], edges[1:]):
                ths.append(p0 + (p1 - p0) * x)
                ws.append((p1 - p0) * w)
        th = np.concatenate(ths)
        wt = np.concatenate(ws)
        s = c.sample(th / om)[3] - float(c.mean_stress)   # the oscillating part (a prepared mean stress apart)
        Gs = np.array([2 * np.sum(wt * s * np.sin(k * th)) / (math.pi * g) for k in orders])
        Gl = np.array([2 * np.sum(wt * s * np.cos(k * th)) / (math.pi * g) for k in orders])
        noise = 0.0
    sign = np.array([(-1) ** ((int(k) - 1) // 2) for k in orders])
    e = Gs * sign
    v = Gl / om
    G_M = np.sum(orders * Gs)
    G_L = np.sum(Gs * sign)
    eta_M = np.sum(orders * Gl * sign) / om
    eta_L = np.sum(Gl) / om
    # the noise floor of the sums: the quadrature's error, or 1e-12 (float64) of the harmonics' total size
    size = np.sum(orders * (np.abs(Gs) + np.abs(Gl)))
    floor = max(noise, (1e-12 if not ctx.is_mp else 10 * ctx.eps) * size)
    if not ctx.is_mp:
        G_M, G_L, eta_M, eta_L = (float(x) for x in (G_M, G_L, eta_M, eta_L))
    S = _guarded_ratio(G_L - G_M, G_L, floor)
    T = _guarded_ratio(eta_L - eta_M, eta_L, floor / om)
    return Harmonics(orders, Gs, Gl, e, v, om, G_M, G_L, eta_M, eta_L, S, T)


def laos_measures(cycle_or_material, gamma=None, omega=1, ctx=None, dps=None):
    """Exact G'_M, G'_L, eta'_M, eta'_L, S, T of the cycle (closed forms, see the module docstring).

    Returns a dict of numbers of the cycle's context.  G'_M is the slope of the elastic stress
    sigma'(eps) = mu (U_up(eps) - U_up(-eps))/2 at eps = 0, mu (U_up'(0+) + U_up'(0-))/2: when the
    elastic-plastic switch of the up-leg sits exactly at eps = 0 (Heaviside at gamma = 2 U_Y) it is the
    mean of the elastic slope 1 and the plastic one 1 - h(U_y+) (0 for an abrupt h): mu/2 there, and
    S = 0.  T and S are NaN-free: eta'_L = 0 (eta = 0 and U_up(0) = 0) gives T = 0 by convention, and a
    difference at the rounding level of its terms (an elastic cycle) gives S = 0, T = 0.

    Examples
    --------
    Abrupt yielding at gamma = 3 U_Y: the up-leg saturates at eps = -U_Y, so the stress is flat through
    eps = 0 (G'_M = 0) and mu U_Y at eps = gamma (G'_L = mu U_Y/gamma): S = (G'_L - G'_M)/G'_L = 1:

    >>> from vep_exact import Heaviside, Material
    >>> r = laos_measures(Material(1.0, 0.0, Heaviside(1.0)), 3.0)
    >>> {k: round(float(v), 12) for k, v in r.items()}
    {'G_M': 0.0, 'G_L': 0.333333333333, 'eta_M': 0.0, 'eta_L': 0.333333333333, 'S': 1.0, 'T': 1.0}

    At gamma = 2 U_Y the switch sits on eps = 0: the slope there is the mean of mu and 0.

    >>> r = laos_measures(Material(1.0, 0.0, Heaviside(1.0)), 2.0)
    >>> round(float(r["G_M"]), 12), round(float(r["S"]), 12)
    (0.5, 0.0)
    """
    c = _cycle(cycle_or_material, gamma, omega, ctx, dps)
    ctx = c.ctx
    mat = c.material
    mu, eta = mat.params(ctx)
    yf = mat.yield_function
    U0 = c.U_up(0 * c.gamma)
    U0 = U0[()] if isinstance(U0, np.ndarray) else U0
    Uy = yf.U_y_in(ctx)
    e1 = -c.gamma + c.U_m + Uy
    elastic_cycle = bool(c.gamma <= Uy)

    def plastic_slope():
        if yf.abrupt:
            return 0 * c.gamma
        h0 = yf.h(U0 if bool(e1 < 0) else Uy, ctx)
        return 1 - (h0[()] if isinstance(h0, np.ndarray) else h0)

    if elastic_cycle or bool(e1 > 0):
        G_M = mu + 0 * c.gamma
    elif bool(e1 < 0):
        G_M = mu * plastic_slope()
    else:  # the switch at eps = 0: the mean of the slopes on either side
        G_M = mu * (1 + plastic_slope()) / 2
    G_L = mu * c.U_m / c.gamma
    eta_L = mu * U0 / (c.gamma * c.omega) + eta
    eta_M = eta + 0 * c.gamma
    tiny = 4 * ctx.eps
    S = _guarded_ratio(G_L - G_M, G_L, tiny * (abs(G_L) + abs(G_M)))
    T = _guarded_ratio(eta_L - eta_M, eta_L, tiny * (abs(eta_L) + abs(eta_M)))
    return {"G_M": G_M, "G_L": G_L, "eta_M": eta_M, "eta_L": eta_L, "S": S, "T": T}


def lissajous(cycle_or_material, gamma=None, omega=1, points=256, ctx=None, dps=None):
    """Lissajous-Bowditch curves over one period: arrays (strain, rate, stress) at ``points`` times.

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> strain, rate, stress = lissajous(Material(1.0, 0.0, Heaviside(1.0)), 2.0, points=4)
    >>> np.round(strain, 12).tolist(), np.round(stress, 12).tolist()  # t = 0, T/4, T/2, 3T/4
    ([0.0, 2.0, 0.0, -2.0], [1.0, 1.0, -1.0, -1.0])
    """
    c = _cycle(cycle_or_material, gamma, omega, ctx, dps)
    n = int(points)
    if n < 2:
        raise InvalidParameter(f"points={points!r} must be >= 2")
    T = float(c.period)
    t = np.arange(n) * T / n
    if c.ctx.is_mp:  # the sample times at the working precision (k T / n rounded once, not in float64)
        t = c.ctx.array([c.period * k / n for k in range(n)])
    _, e, U, s = c.sample(t)
    rate = c.gamma * c.omega * c.ctx.cos(c.omega * t)
    return e, rate, s


def plot_lissajous(cycle_or_material, filename, gamma=None, omega=1, points=512):
    """Plot the elastic (stress vs strain) and viscous (stress vs rate) Lissajous curves to ``filename``.

    matplotlib (optional dependency ``plot``) is imported here; the plot is drawn on a
    :class:`matplotlib.figure.Figure` of its own (:func:`vep_exact.plotting.new_figure`): no pyplot,
    no change of the global backend.

    Examples
    --------
    >>> import os, tempfile
    >>> from vep_exact import Material, PowerLaw
    >>> path = os.path.join(tempfile.mkdtemp(), "lissajous.png")
    >>> fig = plot_lissajous(Material(1.0, 0.1, PowerLaw(1.0, 2)), path, gamma=1.5, points=64)
    >>> os.path.getsize(path) > 0
    True
    """
    from .plotting import new_figure

    e, r, s = lissajous(cycle_or_material, gamma, omega, points)
    e, r, s = (np.asarray(v, dtype=float) for v in (e, r, s))
    fig, axes = new_figure(1, 2, figsize=(9, 4))
    ax = axes[0]
    ax[0].plot(np.append(e, e[0]), np.append(s, s[0]))
    ax[0].set_xlabel("strain")
    ax[0].set_ylabel("stress (Pa)")
    ax[1].plot(np.append(r, r[0]), np.append(s, s[0]))
    ax[1].set_xlabel("strain rate (1/s)")
    ax[1].set_ylabel("stress (Pa)")
    fig.savefig(filename)
    return filename


def srfs(material, rate_amplitude, omegas, ctx=None, dps=None):
    """Strain-rate frequency superposition: moduli at a fixed maximum strain rate gamma0_dot = omega gamma.

    For each omega, gamma = gamma0_dot/omega; returns a dict of arrays
    ``omega``, ``gamma``, ``storage``, ``loss``, ``rescaled_omega`` =
    omega/(gamma0_dot/U_Y) = U_Y/gamma (the paper's rescaling, Fig. Rouyer inset).

    Examples
    --------
    At the fixed rate amplitude 2: omega = 1 is gamma = 2 (G' = mu/2 for abrupt
    yielding), omega = 4 is gamma = 0.5 (elastic):

    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> r = srfs(Material(1.0, 0.0, Heaviside(1.0)), 2.0, [1.0, 4.0])
    >>> r["gamma"].tolist(), np.round(r["storage"], 12).tolist(), r["rescaled_omega"].tolist()
    ([2.0, 0.5], [0.5, 1.0], [0.5, 2.0])
    """
    check_positive("rate_amplitude", rate_amplitude)
    om = np.atleast_1d(np.asarray(omegas, dtype=float))
    if om.size == 0 or not np.all(np.isfinite(om)) or np.any(om <= 0):
        raise InvalidParameter("omegas must be finite and > 0")
    ctx = as_context(ctx, dps)
    if ctx.is_mp:
        # mp: gamma = gamma0_dot/omega as an exact rational of the inputs (decimal strings read exactly),
        # the moduli at it, omega, gamma and U_Y/gamma rounded once
        from .precision import srfs_amplitudes

        om, gam, rescaled = srfs_amplitudes(material, rate_amplitude, omegas, ctx)
    else:
        gam = float(rate_amplitude) / om
        rescaled = om / (float(rate_amplitude) / material.U_Y)
    G1, G2 = [], []
    for o, gg in zip(om, gam):
        r = moduli(material, gg, omega=o, ctx=ctx)
        G1.append(r.storage)
        G2.append(r.loss)
    if ctx.is_mp:
        om, gam = ctx.array(list(om)), ctx.array(list(gam))
    # object arrays keep mp numbers as they are; float64 results become a float array
    return {"omega": om, "gamma": gam, "storage": np.array(G1, dtype=object if ctx.is_mp else float),
            "loss": np.array(G2, dtype=object if ctx.is_mp else float),
            "rescaled_omega": rescaled}
