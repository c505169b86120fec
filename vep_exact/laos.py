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
the smooth pieces between switch times (float64; mpmath quad in mp).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .context import as_context
from .errors import InvalidParameter, check_positive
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


def _cycle(obj, gamma=None, omega=1, ctx=None, dps=None):
    from .cycle import PeriodicCycle

    if isinstance(obj, PeriodicCycle):
        return obj
    if gamma is None:
        raise InvalidParameter("give a PeriodicCycle, or a Material and gamma")
    return periodic_cycle(obj, gamma, omega=omega, ctx=ctx, dps=dps)


def harmonics(cycle_or_material, gamma=None, omega=1, nmax=15, ctx=None, dps=None, panels=8, nodes=48) -> Harmonics:
    """Odd Fourier harmonics G'_n, G''_n (n <= nmax) and Chebyshev coefficients of the exact cycle.

    Float64: Gauss-Legendre (``panels`` x ``nodes`` per smooth piece of the
    up-leg, split at every switch time), accurate to about 1e-12 relative for
    moderate amplitudes.  The up-leg gives the whole coefficient by the
    half-wave symmetry: G'_n = (2/(pi gamma)) int_{-pi/2}^{pi/2} sigma sin(n theta) d theta.

    >>> from vep_exact import Material, Heaviside
    >>> h = harmonics(Material(1.0, 0.0, Heaviside(1.0)), 0.5)   # elastic: one harmonic
    >>> round(float(h.storage[0]), 12), round(float(abs(h.storage[1])), 12)
    (1.0, 0.0)
    """
    c = _cycle(cycle_or_material, gamma, omega, ctx, dps)
    if int(nmax) < 1:
        raise InvalidParameter(f"nmax={nmax!r} must be >= 1")
    ctx = c.ctx
    orders = np.arange(1, int(nmax) + 1, 2)
    g = float(c.gamma)
    om = float(c.omega)
    # switch phases on the up-leg
    cuts = sorted({-math.pi / 2, math.pi / 2} | {float(c.omega * t) for t in c.switch_times
                                                  if -math.pi / 2 < float(c.omega * t) < math.pi / 2})
    if ctx.is_mp:  # mp: mpmath quadrature split at the switches; float64: fixed Gauss rules below
        m = ctx.mp

        def sig(th):
            out = c.sample(ctx.array(th / c.omega))[3]
            return out[()] if isinstance(out, np.ndarray) else out
        pts = [m.mpf(x) for x in cuts]
        pts[0], pts[-1] = -m.pi / 2, m.pi / 2
        Gs = [2 * m.quad(lambda th: sig(th) * m.sin(k * th), pts) / (m.pi * c.gamma) for k in orders]
        Gl = [2 * m.quad(lambda th: sig(th) * m.cos(k * th), pts) / (m.pi * c.gamma) for k in orders]
        Gs = np.array([float(x) for x in Gs])
        Gl = np.array([float(x) for x in Gl])
    else:
        x, w = ctx.gauss_legendre(int(nodes))
        ths, ws = [], []
        for a, b in zip(cuts[:-1], cuts[1:]):
            edges = np.linspace(a, b, int(panels) + 1)
            for p0, p1 in zip(edges[:-1], edges[1:]):
                ths.append(p0 + (p1 - p0) * x)
                ws.append((p1 - p0) * w)
        th = np.concatenate(ths)
        wt = np.concatenate(ws)
        _, _, _, s = c.sample(th / om)
        Gs = np.array([2 * np.sum(wt * s * np.sin(k * th)) / (math.pi * g) for k in orders])
        Gl = np.array([2 * np.sum(wt * s * np.cos(k * th)) / (math.pi * g) for k in orders])
    sign = (-1.0) ** ((orders - 1) // 2)
    e = Gs * sign
    v = Gl / om
    G_M = float(np.sum(orders * Gs))
    G_L = float(np.sum(Gs * sign))
    eta_M = float(np.sum(orders * Gl * sign)) / om
    eta_L = float(np.sum(Gl)) / om
    S = (G_L - G_M) / G_L if G_L != 0 else math.nan
    T = (eta_L - eta_M) / eta_L if eta_L != 0 else math.nan
    return Harmonics(orders, Gs, Gl, e, v, om, G_M, G_L, eta_M, eta_L, S, T)


def laos_measures(cycle_or_material, gamma=None, omega=1, ctx=None, dps=None):
    """Exact G'_M, G'_L, eta'_M, eta'_L, S, T of the cycle (closed forms, see the module docstring).

    Returns a dict of numbers of the cycle's context.  T and S are NaN-free:
    eta'_L = 0 (eta = 0 and U_up(0) = 0) gives T = 0 by convention.

    Examples
    --------
    Abrupt yielding at gamma = 2 U_Y: the cycle is elastic (slope mu) through
    eps = 0 and held at mu U_Y at eps = gamma, so G'_M = mu, G'_L = mu U_Y/gamma,
    S = (G'_L - G'_M)/G'_L = -1:

    >>> from vep_exact import Heaviside, Material
    >>> r = laos_measures(Material(1.0, 0.0, Heaviside(1.0)), 2.0)
    >>> {k: round(float(v), 12) for k, v in r.items()}
    {'G_M': 1.0, 'G_L': 0.5, 'eta_M': 0.0, 'eta_L': 0.5, 'S': -1.0, 'T': 1.0}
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
    plastic_at_zero = bool(e1 < 0) and not bool(c.gamma <= Uy)
    if plastic_at_zero:
        h0 = yf.h(U0, ctx)
        h0 = h0[()] if isinstance(h0, np.ndarray) else h0
        G_M = mu * (1 - h0)
    else:
        G_M = mu + 0 * c.gamma
    G_L = mu * c.U_m / c.gamma
    eta_L = mu * U0 / (c.gamma * c.omega) + eta
    eta_M = eta + 0 * c.gamma
    S = (G_L - G_M) / G_L
    T = (eta_L - eta_M) / eta_L if eta_L != 0 else 0 * c.gamma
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
    gam = float(rate_amplitude) / om
    G1, G2 = [], []
    for o, gg in zip(om, gam):
        r = moduli(material, float(gg), omega=float(o), ctx=ctx)
        G1.append(r.storage)
        G2.append(r.loss)
    # object arrays keep mp numbers as they are; float64 results become a float array
    return {"omega": om, "gamma": gam, "storage": np.array(G1, dtype=object if ctx.is_mp else float),
            "loss": np.array(G2, dtype=object if ctx.is_mp else float),
            "rescaled_omega": om / (float(rate_amplitude) / material.U_Y)}
