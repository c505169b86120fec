"""The Couette cell under an oscillating torque Gamma0 sin(omega t): angle harmonics, apparent moduli.

Every radius is a stress-controlled material point under sigma0(r) sin(omega t), sigma0(r) = Gamma0 q(r),
q = 1/(2 pi H r^2) (:mod:`vep_exact.couette`), and reaches the periodic cycle of
:func:`vep_exact.stress_history.stress_oscillation` (paper eqs. ``eq:stresselasticviscous``,
``eq-evol-u-smooth``), with odd harmonics eps = sigma0 sum [J'_n sin(n omega t) - J''_n cos(n omega t)]
(:func:`vep_exact.stress_laos.stress_harmonics`).  The angle theta = (1/2) int eps dq/q has the harmonics

    theta'_n = (Gamma0/2) int_{q2}^{q1} J'_n(Gamma0 q) dq,   theta''_n likewise with J''_n,

and a stress-controlled rheometer reports the apparent compliances J'_n,app = K_gamma theta'_n /
(K_sigma Gamma0) (apparent stress K_sigma Gamma0, apparent strain K_gamma theta; conventions of
:meth:`~vep_exact.couette.CouetteCell.stress_constant`), i.e. K_gamma/(2 K_sigma) times the integral of
J_n over q, and the apparent moduli G'_app + i G''_app = 1/(J'_1,app - i J''_1,app).  The "Couette
correction" compares them with the homogeneous moduli at the apparent stress amplitude
(:func:`couette_correction`): with the representative convention the two agree to O((R2/R1 - 1)^2)
(the mean of J over q against J at the mean q), with the inner-wall one to O(R2/R1 - 1).

Quadrature: Gauss-Legendre panels in q (:mod:`vep_exact.couette_creep`), split at the amplitudes where a radius
starts to yield (the Kelvin-Voigt elastic strain amplitude sigma0/(mu sqrt(1 + (omega lambda)^2))
reaching U_Y, or U_y), graded towards them (J_n - J_n,KV grows like the excess amplitude there, with a
fractional-power correction); float64 down to panels of 1e-6 of the gap in q, mp to 10^(-dps/2.5).
"""

from __future__ import annotations

import math  # noqa: F401 - the namespace of the examples
from dataclasses import dataclass, field

import numpy as np

from .context import as_context
from .couette import CouetteCell, _check_cell, _check_convention
from .couette_creep import _panels, _rule
from .creep import _check_material
from .errors import InvalidParameter, check_count, check_int, check_positive
from .stress_history import stress_oscillation
from .stress_laos import stress_harmonics

__all__ = ["CouetteOscillation", "couette_oscillation", "couette_correction", "plot_couette_correction"]


@dataclass(frozen=True)
class CouetteOscillation:
    """The periodic response of the cell to Gamma0 sin(omega t).

    Attributes
    ----------
    torque0, omega : the torque amplitude (N m) and pulsation (rad/s).
    n : odd harmonic orders; ``angle_storage``, ``angle_loss``: theta'_n, theta''_n (rad), theta =
        sum theta'_n sin(n omega t) - theta''_n cos(n omega t) (centred on its mean).
    apparent_stress_amplitude : K_sigma Gamma0 (Pa); ``J1``, ``J2``, ``G1``, ``G2``: the apparent
        first-harmonic compliances (1/Pa) and moduli (Pa) of the convention ``convention``;
        ``apparent_storage``, ``apparent_loss``: the apparent J'_n, J''_n.
    homogeneous_G1, homogeneous_G2 : the homogeneous moduli at the apparent stress amplitude.

    Examples
    --------
    Below yield everywhere the cell is a Kelvin-Voigt solid, as is every radius: the apparent moduli are
    mu and eta omega with the Newtonian (here: linear) constants, for either convention:

    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.couette import CouetteCell
    >>> r = couette_oscillation(Material(2.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0), 1.0, 1.0)
    >>> round(float(r.G1), 12), round(float(r.G2), 12), round(float(r.homogeneous_G1), 12)
    (2.0, 1.0, 2.0)
    """

    torque0: object
    omega: object
    n: np.ndarray
    angle_storage: np.ndarray
    angle_loss: np.ndarray
    apparent_stress_amplitude: object
    apparent_storage: np.ndarray
    apparent_loss: np.ndarray
    J1: object
    J2: object
    G1: object
    G2: object
    homogeneous_G1: object
    homogeneous_G2: object
    convention: str = "inner"
    ctx: object = field(repr=False, default=None)
    _nodes: object = field(repr=False, default=None)

    def angle(self, times):
        """theta(t) of the periodic state (rad, centred) at ``times``: (1/2) int eps(q, t) dq/q on the same nodes.

        >>> from vep_exact import Heaviside, Material
        >>> from vep_exact.couette import CouetteCell
        >>> r = couette_oscillation(Material(2.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0), 1.0, 1.0)
        >>> th = r.angle([math.pi / 2])[0]                 # theta'_1 sin + ...: at t = T/4 the storage part
        >>> abs(float(th) - float(r.angle_storage[0])) < 1e-14
        True
        """
        ctx = self.ctx
        t = ctx.array(np.atleast_1d(np.asarray(times, dtype=object)))
        total = ctx.zeros_like(t)
        for q, w, res in self._nodes:
            total = total + w * res.evaluate(t)[2] / q
        return total / 2


def _thresholds(material, omega, ctx):
    """Stress amplitudes where a radius starts to flow: mu U_Y sqrt(1 + (omega lambda)^2), and with U_y."""
    mu, eta = material.params(ctx)
    yf = material.yield_function
    f = ctx.sqrt(1 + (omega * eta / mu) ** 2)
    out = [mu * yf.U_Y_in(ctx) * f]
    if yf.U_y_in(ctx) > 0:
        out.append(mu * yf.U_y_in(ctx) * f)
    return out


def couette_oscillation(material, cell, torque0, omega, nmax=1, convention="inner", ctx=None,
                        dps=None) -> CouetteOscillation:
    """The cell under the torque Gamma0 sin(omega t) (eta > 0): angle harmonics and the apparent moduli.

    Each radius is the exact stress-controlled periodic cycle (module docstring); ``nmax`` the highest odd
    harmonic of the angle; ``convention`` that of the rheometer constants.

    Examples
    --------
    Narrow gap, representative convention: the apparent moduli are the homogeneous ones:

    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.couette import CouetteCell
    >>> cell = CouetteCell(1.0, 1.001, 1.0)
    >>> G0 = 3.0 / float(cell.stress_constant("representative"))
    >>> r = couette_oscillation(Material(1.0, 1.0, Heaviside(1.0)), cell, G0, 1.0, convention="representative")
    >>> abs(float(r.G1 / r.homogeneous_G1) - 1) < 1e-6
    True
    """
    _check_material(material)
    _check_cell(cell)
    ctx = as_context(ctx, dps)
    _check_convention(convention)
    check_positive("torque0", torque0)
    check_positive("omega", omega)
    nmax = check_int("nmax", nmax)
    if nmax < 1:
        raise InvalidParameter(f"nmax={nmax!r} must be >= 1")
    check_count("nmax", nmax, 1001)
    if float(material.eta) <= 0:
        raise InvalidParameter("couette_oscillation needs eta > 0")
    G0, w = ctx.convert(torque0), ctx.convert(omega)
    q2, q1, _ = cell.q_bounds(ctx)
    kinks = [s / G0 for s in _thresholds(material, w, ctx)]
    floor = ctx.convert(10) ** (-(ctx.dps * 2) // 5) if ctx.is_mp else 1e-6
    # below the lowest threshold every radius is a Kelvin-Voigt solid (J constant): no grading from below
    cuts = sorted({q2, q1, *[k for k in kinks if q2 < k < q1]})
    pans = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        ends = [a] if a in kinks else []
        pans += _panels(ctx, a, b, [], [0 * q1] + kinks, floor=floor * (q1 - q2) / (b - a), end_singular=ends)
    qs, ws = _rule(ctx, pans)
    orders = list(range(1, nmax + 1, 2))
    S = [0 * q1 for _ in orders]
    L = [0 * q1 for _ in orders]
    nodes = []
    for q, wt in zip(qs, ws):
        res = stress_oscillation(material, G0 * q, w, ctx=ctx)
        if nmax == 1:
            js, jl = [res.J1], [res.J2]
        else:
            h = stress_harmonics(res, nmax=nmax)
            js, jl = list(h.storage), list(h.loss)
        for k in range(len(orders)):
            S[k] = S[k] + wt * js[k]
            L[k] = L[k] + wt * jl[k]
        nodes.append((q, wt, res))
    dtype = object if ctx.is_mp else float
    th_s = np.array([G0 * x / 2 for x in S], dtype=dtype)
    th_l = np.array([G0 * x / 2 for x in L], dtype=dtype)
    Ks, Kg = cell.stress_constant(convention, ctx), cell.strain_constant(convention, ctx)
    s_app = Ks * G0
    Js, Jl = Kg * th_s / s_app, Kg * th_l / s_app
    J1, J2 = Js[0], Jl[0]
    mod2 = J1 * J1 + J2 * J2
    hom = stress_oscillation(material, s_app, w, ctx=ctx)
    return CouetteOscillation(G0, w, np.array(orders), th_s, th_l, s_app, Js, Jl, J1, J2, J1 / mod2, J2 / mod2,
                              hom.G1, hom.G2, convention, ctx, nodes)


def couette_correction(material, ratios, amplitudes, omega, convention="inner", ctx=None, dps=None):
    """The Couette correction: apparent against homogeneous moduli, for each gap ratio R2/R1 and amplitude.

    ``amplitudes`` are apparent stress amplitudes K_sigma Gamma0 (Pa); the correction depends on the
    geometry through R2/R1 only (the cell is taken with R1 = H = 1).  Returns one record per
    (ratio, amplitude): ``ratio``, ``stress_amplitude``, ``G1_apparent``, ``G2_apparent``,
    ``G1_homogeneous``, ``G2_homogeneous``, ``G1_correction`` = G1_apparent/G1_homogeneous,
    ``G2_correction``.

    Examples
    --------
    Below yield (Kelvin-Voigt) there is no correction; above it the apparent G' of the inner-wall
    convention exceeds the homogeneous G' at the inner-wall stress: the outer radii, at lower stress, are
    stiffer, and the instrument underestimates the softening:

    >>> from vep_exact import Heaviside, Material
    >>> recs = couette_correction(Material(1.0, 1.0, Heaviside(1.0)), [1.5], [0.5, 4.0], 1.0)
    >>> round(float(recs[0]["G1_correction"]), 12), float(recs[1]["G1_correction"]) > 1
    (1.0, True)
    """
    ctx = as_context(ctx, dps)
    try:
        ratios, amplitudes = list(ratios), list(amplitudes)
    except TypeError:
        raise InvalidParameter("ratios and amplitudes must be lists of numbers") from None
    if not ratios or not amplitudes:
        raise InvalidParameter("ratios and amplitudes must not be empty")
    check_count("ratios x amplitudes", len(ratios) * len(amplitudes), 10_000)
    out = []
    for d in ratios:
        if check_positive("ratio", d) <= 1:
            raise InvalidParameter(f"ratio R2/R1={d!r} must be > 1")
        cell = CouetteCell(1, d, 1)
        Ks = cell.stress_constant(convention, ctx)
        for s in amplitudes:
            check_positive("amplitude", s)
            r = couette_oscillation(material, cell, ctx.convert(s) / Ks, omega, convention=convention, ctx=ctx)
            out.append({"ratio": ctx.convert(d), "stress_amplitude": r.apparent_stress_amplitude,
                        "G1_apparent": r.G1, "G2_apparent": r.G2,
                        "G1_homogeneous": r.homogeneous_G1, "G2_homogeneous": r.homogeneous_G2,
                        "G1_correction": r.G1 / r.homogeneous_G1, "G2_correction": r.G2 / r.homogeneous_G2})
    return out


def plot_couette_correction(records, filename):
    """G'_app/G' and G''_app/G'' against the apparent stress amplitude, one curve per R2/R1, to a file.

    ``records`` from :func:`couette_correction`; figure style of :mod:`vep_exact.plotting`.

    Examples
    --------
    >>> import os, tempfile
    >>> from vep_exact import Heaviside, Material
    >>> recs = couette_correction(Material(1.0, 1.0, Heaviside(1.0)), [1.2], [0.5, 2.0], 1.0)
    >>> path = plot_couette_correction(recs, os.path.join(tempfile.mkdtemp(), "c.png"))
    >>> os.path.getsize(path) > 0
    True
    """
    from .plotting import COLOURS, new_figure, save_figure_file

    if not records:
        raise InvalidParameter("records is empty")
    fig, ax = new_figure(1, 2, figsize=(8, 3.4))
    ratios = sorted({float(r["ratio"]) for r in records})
    for i, d in enumerate(ratios):
        rec = sorted((r for r in records if float(r["ratio"]) == d), key=lambda r: float(r["stress_amplitude"]))
        s = [float(r["stress_amplitude"]) for r in rec]
        for k, key in enumerate(("G1_correction", "G2_correction")):
            ax[0, k].plot(s, [float(r[key]) for r in rec], color=COLOURS[i % len(COLOURS)], marker="o", ms=3,
                          label=f"$R_2/R_1 = {d:g}$")
    for k, name in enumerate(("G'", "G''")):
        ax[0, k].axhline(1.0, color="0.55", lw=0.9, ls="-.", zorder=1)
        ax[0, k].set_xscale("log")
        ax[0, k].set_xlabel("apparent stress amplitude (Pa)")
        ax[0, k].set_ylabel(f"${name}_{{app}} / {name}$")
    ax[0, 0].legend(fontsize=7)
    return save_figure_file(fig, filename)
