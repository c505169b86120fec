"""The paper's results regenerated from the library's exact solutions (``vep paper``).

Every number plotted here comes from a public exact path of the library, in
float64 (:data:`vep_exact.context.FLOAT64`); the only formulas written in this
module are the drawn asymptote lines of Fig. 4 (their coefficient from
:func:`vep_exact.asymptotes.asymptotic_coefficient`) and the crossover lines of the
phase diagram (Fig. 5).  Each figure is written as PNG (and PDF) together with
a CSV file holding exactly the numbers drawn, in one long ("tidy") layout::

    panel, model, param_name, param_value, along_name, along, x_name, x, y_name, y

``along`` is the variable along the curve (the input of the library call:
strain, time, amplitude...), ``x``/``y`` are the plotted coordinates.  Rows of
drawn reference lines (asymptotes, crossover lines) have a model name starting
with ``line:``.

Figures (paper figure labels in brackets)

1. ``fig1_responses_from_rest``  [fig:HandFromrest, Table I, eq. ``gamma_(U)``]:
   (a) h(U) and (b) U/U_Y against eps/U_Y from rest, for the Table I yield
   functions: :func:`vep_exact.shear.elastic_strain`, ``YieldFunction.h``.
2. ``fig2_creep``  [fig:Creep, fig:CreepSmooth]: U(t)/U_Y and the strain rate
   lambda d(eps)/dt / U_Y against t/lambda, abrupt (Heaviside) and smooth
   (Linear, U_y = 0.75 U_Y), sigma/(mu U_Y) = 0.5, 0.7, 0.9 (solid) and
   1.1, 1.3, 1.5 (dashed): :func:`vep_exact.creep.creep`.
3. ``fig3_cycles``  [fig:GprimeGsecond_Heaviside]: periodic cycles U/U_Y
   against eps/U_Y at gamma/U_Y = 0.75, 1.1, 1.8, abrupt and Linear with
   U_y = 0.5 U_Y: amplitude U_m from
   :func:`vep_exact.cycle.cycle_amplitude` (fixed point of the
   half-cycle map), the legs from :func:`vep_exact.shear.leg` (up-leg from
   (-gamma, -U_m), down-leg from (gamma, U_m)).
4. ``fig4_moduli``  [fig:GprimeGsecondfigure_general, fig:GprimeGsecondJalmes,
   fig:GprimeGsecondRouyer]: G'(gamma), G''(gamma) for the emulsion, the
   polydisperse foam and the monodisperse foam (normalised), each with the
   abrupt elasto-plastic (eta = 0), abrupt visco-elasto-plastic and smooth
   (h = (U/U_Y)^2) visco-elasto-plastic models
   (:func:`vep_exact.cycle_moduli.moduli`), the asymptotes
   G' = mu, G'' = eta omega (small gamma) and
   G' = (16/(3 pi)) mu (U_Y/gamma)^(3/2), G'' = 4 mu U_Y/(pi gamma) + eta omega
   (large gamma, abrupt model; the paper prints 4/pi for G', see docs/errata.md);
   panel (d) is the paper's inset: strain-rate frequency superposition
   at fixed gammadot0 = omega gamma, against omega/(gammadot0/U_Y) = U_Y/gamma.
5. ``fig5_phase_diagram``  [diagramme_vep]: trajectories in the
   (Wi_M/U_Y, U/U_Y) plane (Wi_M = eta d(eps)/dt / mu, eq. ``def_CaM``) of
   creep (:func:`vep_exact.creep.creep`), start-up at constant rate
   (:func:`vep_exact.shear.startup`) and a periodic cycle, with the crossover
   lines mu|U| = eta|d(eps)/dt| and Wi_M = U_Y
   (:func:`vep_exact.phase.crossover_lines`).

Strains are the paper's scalar strain (a Couette rheometer measures the tensor
component epsilon_12 = eps/2).
"""

from __future__ import annotations

import math
import os
import sys
import time

import numpy as np

__all__ = ["generate", "FIGURES", "CSV_COLUMNS", "figure_data", "DEFAULT_OUT"]

DEFAULT_OUT = "paper_output"

CSV_COLUMNS = ["panel", "model", "param_name", "param_value", "along_name", "along",
               "x_name", "x", "y_name", "y"]

#: (stem, title) of each figure, in order
FIGURES = [
    ("fig1_responses_from_rest", "responses from rest for the Table I yield functions"),
    ("fig2_creep", "creep under constant stress, abrupt and smooth yielding"),
    ("fig3_cycles", "periodic cycles under oscillating strain"),
    ("fig4_moduli", "storage and loss moduli against amplitude, three materials, SRFS"),
    ("fig5_phase_diagram", "phase diagram: trajectories and crossover lines"),
]

#: the three materials of the paper's Figs. 9-11: (key, title, mu (Pa), U_Y, eta (Pa s), omega (rad/s), unit)
PAPER_MATERIALS = [
    ("emulsion", "monodisperse emulsion (Mason et al.)", 1.7e3, 0.045, 30.0, 1.0, "Pa"),
    ("polydisperse_foam", "polydisperse foam (Saint-Jalmes & Durian)", 100.0, 0.2, 15.0, 1.0, "Pa"),
    ("monodisperse_foam", r"monodisperse foam (Rouyer et al.), normalised: $\eta\omega/\mu = 0.08$",
     1.0, 1.0, 0.08, 1.0, r"$\mu$"),
]

CREEP_STRESSES = (0.5, 0.7, 0.9, 1.1, 1.3, 1.5)
CYCLE_AMPLITUDES = (0.75, 1.1, 1.8)


# ----------------------------------------------------------------------------- helpers
def _f(x):
    return float(x)


def _row(panel, model, param_name, param_value, along_name, along, x_name, x, y_name, y):
    return {"panel": panel, "model": model, "param_name": param_name,
            "param_value": "" if param_value is None else _f(param_value),
            "along_name": along_name, "along": _f(along), "x_name": x_name, "x": _f(x),
            "y_name": y_name, "y": _f(y)}


def _series(rows, panel, model, param_value=None):
    """(along, x, y) arrays of the rows of one curve."""
    sel = [r for r in rows if r["panel"] == panel and r["model"] == model
           and (param_value is None or r["param_value"] == param_value)]
    return (np.array([r["along"] for r in sel]), np.array([r["x"] for r in sel]),
            np.array([r["y"] for r in sel]))


def _yield_functions():
    from .families import Heaviside, Linear, PowerLaw, Sin2

    return [
        ("heaviside", r"abrupt: $\mathcal{H}(U - U_Y)$", Heaviside(1.0)),
        ("linear", r"linear, $U_y = 0.75\,U_Y$", Linear(1.0, 0.75)),
        ("power1", r"$(U/U_Y)^1$", PowerLaw(1.0, 1)),
        ("power2", r"$(U/U_Y)^2$", PowerLaw(1.0, 2)),
        ("sin2", r"$\sin^2(\pi U/2U_Y)$", Sin2(1.0)),
    ]


# ----------------------------------------------------------------------------- figure 1
def _data_fig1(quick):
    from .context import FLOAT64
    from .shear import elastic_strain

    n_h = 21 if quick else 101
    n_e = 31 if quick else 151
    U = np.unique(np.concatenate([np.linspace(0.0, 1.0, n_h), [0.75, 1.0 - 1e-9]]))
    eps = np.linspace(0.0, 3.0, n_e)
    rows = []
    for key, _, yf in _yield_functions():
        h = np.asarray(yf.h(U, FLOAT64), dtype=float)
        rows += [_row("a", key, "U_Y", 1.0, "U/U_Y", u, "U/U_Y", u, "h", v) for u, v in zip(U, h)]
        Ue = np.asarray(elastic_strain(yf, eps), dtype=float)
        rows += [_row("b", key, "U_Y", 1.0, "eps/U_Y", e, "eps/U_Y", e, "U/U_Y", v) for e, v in zip(eps, Ue)]
    return rows


def _plot_fig1(rows):
    from .plotting import COLOURS, new_figure

    fig, ax = new_figure(1, 2, figsize=(9.0, 3.8))
    styles = {"heaviside": dict(lw=2.6), "linear": dict(lw=1.4), "power1": dict(ls=":", lw=1.8),
              "power2": dict(ls="--", lw=1.6), "sin2": dict(ls="-.", lw=1.4)}
    for i, (key, label, _) in enumerate(_yield_functions()):
        for j, panel in enumerate("ab"):
            _, x, y = _series(rows, panel, key)
            ax[0, j].plot(x, y, color=COLOURS[i], label=label, **styles[key])
    a, b = ax[0]
    a.set_xlabel(r"elastic strain $U/U_Y$")
    a.set_ylabel(r"yield function $h(U)$")
    a.set_xlim(0, 1.05)
    a.set_ylim(-0.03, 1.05)
    a.set_title("(a) yield functions of Table I", fontsize="medium")
    a.legend(fontsize="small", loc="upper left")
    b.set_xlabel(r"applied strain $\varepsilon/U_Y$ (from rest, monotone)")
    b.set_ylabel(r"elastic strain $U/U_Y$")
    b.set_xlim(0, 3)
    b.set_ylim(0, 1.08)
    b.axhline(1.0, color="0.6", lw=0.8, zorder=0)
    b.set_title("(b) responses from rest", fontsize="medium")
    b.legend(fontsize="small", loc="lower right")
    return fig


# ----------------------------------------------------------------------------- figure 2
def _creep_materials():
    from .material import Material
    from .families import Heaviside, Linear

    return [("heaviside", "abrupt (Heaviside)", Material(1.0, 1.0, Heaviside(1.0))),
            ("linear", r"smooth (linear, $U_y = 0.75\,U_Y$)", Material(1.0, 1.0, Linear(1.0, 0.75)))]


def _data_fig2(quick):
    from .creep import creep, yield_time

    n = 41 if quick else 201
    base = np.linspace(0.0, 6.0, n)
    rows = []
    for key, _, m in _creep_materials():
        for s in CREEP_STRESSES:
            ty = yield_time(m, s)
            t = base if ty is None else np.unique(np.concatenate([base, [float(ty)]]))
            r = creep(m, s, t)
            U = np.asarray(r.U, dtype=float)
            rate = np.asarray(r.strain_rate, dtype=float)
            for ti, u, g in zip(t, U, rate):
                rows.append(_row("U", key, "sigma/(mu U_Y)", s, "t/lambda", ti, "t/lambda", ti, "U/U_Y", u))
                rows.append(_row("rate", key, "sigma/(mu U_Y)", s, "t/lambda", ti, "t/lambda", ti,
                                 "lambda*strain_rate/U_Y", g))
    return rows


def _plot_fig2(rows):
    from .plotting import COLOURS, new_figure

    fig, ax = new_figure(2, 2, figsize=(9.0, 6.8), sharex=True)
    for i, (key, title, _) in enumerate(_creep_materials()):
        for j, panel in enumerate(["U", "rate"]):
            a = ax[j, i]
            for k, s in enumerate(CREEP_STRESSES):
                _, x, y = _series(rows, panel, key, s)
                a.plot(x, y, color=COLOURS[k], ls="-" if s < 1 else "--", lw=1.5,
                       label=f"{s:g}")
            a.set_xlim(0, 6)
            letter = "abcd"[2 * i + j]
            if panel == "U":
                a.set_ylabel(r"elastic strain $U/U_Y$")
                a.set_ylim(0, 1.08)
                a.axhline(1.0, color="0.6", lw=0.8, zorder=0)
                a.set_title(f"({letter}) {title}: elastic strain", fontsize="medium")
            else:
                a.set_ylabel(r"strain rate $\lambda\,\dot\varepsilon/U_Y$")
                a.set_xlabel(r"time $t/\lambda$,  $\lambda = \eta/\mu$")
                a.set_ylim(0, 1.55)
                a.set_title(f"({letter}) {title}: strain rate", fontsize="medium")
    ax[1, 0].legend(fontsize="small", loc="upper right", ncol=2,
                    title=r"$\sigma_{\rm app}/(\mu U_Y)$ (solid: below yield, dashed: above)",
                    title_fontsize="small")
    return fig


# ----------------------------------------------------------------------------- figure 3
def _cycle_materials():
    from .material import Material
    from .families import Heaviside, Linear

    return [("heaviside", "(a) abrupt (Heaviside)", Material(1.0, 0.0, Heaviside(1.0))),
            ("linear", r"(b) gradual (linear, $U_y = 0.5\,U_Y$)", Material(1.0, 0.0, Linear(1.0, 0.5)))]


def _data_fig3(quick):
    from .cycle import cycle_amplitude
    from .shear import leg

    n = 41 if quick else 161
    rows = []
    for key, _, m in _cycle_materials():
        yf = m.yield_function
        for g in CYCLE_AMPLITUDES:
            Um = float(cycle_amplitude(m, g))
            # the joints (U = 0 at eps = -gamma + U_m, U = U_y at -gamma + U_m + U_y) are nodes: sharp corners
            joints = [e for e in (-g + Um, -g + Um + m.U_y) if -g < e < g]
            half = np.concatenate([np.linspace(0.0, g, n // 2 + 1), np.abs(joints)])
            eps = np.unique(np.concatenate([-half, half]))    # a grid symmetric about eps = 0
            up = np.asarray(leg(yf, -Um, eps + g), dtype=float)          # from (-gamma, -U_m)
            down = np.asarray(leg(yf, Um, eps[::-1] - g), dtype=float)    # from (gamma, U_m)
            rows += [_row(key, key, "gamma/U_Y", g, "up-leg eps/U_Y", e, "eps/U_Y", e, "U/U_Y", u)
                     for e, u in zip(eps, up)]
            rows += [_row(key, key, "gamma/U_Y", g, "down-leg eps/U_Y", e, "eps/U_Y", e, "U/U_Y", u)
                     for e, u in zip(eps[::-1], down)]
    return rows


def _plot_fig3(rows):
    from .plotting import COLOURS, new_figure

    fig, ax = new_figure(1, 2, figsize=(9.0, 4.0), sharey=True)
    for i, (key, title, _) in enumerate(_cycle_materials()):
        a = ax[0, i]
        for k, g in enumerate(CYCLE_AMPLITUDES):
            _, x, y = _series(rows, key, key, g)       # up-leg then down-leg: a closed loop
            a.plot(np.append(x, x[0]), np.append(y, y[0]), color=COLOURS[k], lw=1.5,
                   label=rf"$\gamma/U_Y = {g:g}$")
        a.axhline(1.0, color="0.6", lw=0.8, zorder=0)
        a.axhline(-1.0, color="0.6", lw=0.8, zorder=0)
        a.axhline(0.0, color="0.85", lw=0.6, zorder=0)
        a.axvline(0.0, color="0.85", lw=0.6, zorder=0)
        a.set_xlim(-1.9, 1.9)
        a.set_ylim(-1.15, 1.15)
        a.set_xlabel(r"applied strain $\varepsilon/U_Y$,  $\varepsilon = \gamma\sin\omega t$")
        a.set_title(title, fontsize="medium")
        a.legend(fontsize="small", loc="upper left")
    ax[0, 0].set_ylabel(r"elastic strain $U/U_Y$ ($= \sigma/\mu U_Y$ at $\eta = 0$)")
    return fig


# ----------------------------------------------------------------------------- figure 4
def _moduli_models(mu, UY, eta):
    from .material import Material
    from .families import Heaviside, PowerLaw

    return [("abrupt_ep", r"abrupt, elasto-plastic ($\eta = 0$)", Material(mu, 0.0, Heaviside(UY))),
            ("abrupt_vep", r"abrupt, with viscosity $\eta$", Material(mu, eta, Heaviside(UY))),
            ("smooth_vep", r"smooth $h = (U/U_Y)^2$, with $\eta$", Material(mu, eta, PowerLaw(UY, 2)))]


SRFS_RATES = (0.1, 1.0, 10.0)


def _data_fig4(quick):
    from .asymptotes import PRINTED_COEFFICIENT, asymptotic_coefficient
    from .cycle_moduli import moduli

    n = 21 if quick else 97
    rows = []
    for p, (key, _, mu, UY, eta, omega, _) in enumerate(PAPER_MATERIALS):
        panel = "abc"[p]
        gam = np.unique(np.concatenate([np.logspace(np.log10(UY / 50), np.log10(UY * 100), n), [UY]]))
        for mkey, _, m in _moduli_models(mu, UY, eta):
            r = moduli(m, gam, omega)
            Gp = np.asarray(r.storage, dtype=float)
            Gpp = np.asarray(r.loss, dtype=float)
            for g, a, b in zip(gam, Gp, Gpp):
                rows.append(_row(panel, mkey, "omega", omega, "gamma", g, "gamma", g, "G'", a))
                rows.append(_row(panel, mkey, "omega", omega, "gamma", g, "gamma", g, "G''", b))
        # drawn asymptotes of the abrupt model (the only formulas of this module)
        small = gam[gam <= 3 * UY]
        large = gam[gam >= UY]
        c = asymptotic_coefficient("heaviside")   # 16/(3 pi), the corrected eq. eq:Gsecondhigh
        for g in small:
            rows.append(_row(panel, "line:small_Gp", "omega", omega, "gamma", g, "gamma", g, "G'", mu))
            rows.append(_row(panel, "line:small_Gpp", "omega", omega, "gamma", g, "gamma", g, "G''", eta * omega))
        for g in large:
            rows.append(_row(panel, "line:large_Gp", "omega", omega, "gamma", g, "gamma", g, "G'",
                             c * mu * (UY / g) ** 1.5))
            rows.append(_row(panel, "line:large_Gpp_ep", "omega", omega, "gamma", g, "gamma", g, "G''",
                             4 * mu * UY / (math.pi * g)))
            rows.append(_row(panel, "line:large_Gpp_vep", "omega", omega, "gamma", g, "gamma", g, "G''",
                             4 * mu * UY / (math.pi * g) + eta * omega))
        if key == "monodisperse_foam":       # the paper's printed coefficient, for comparison (errata)
            for g in large:
                rows.append(_row(panel, "line:printed_Gp_4_over_pi", "omega", omega, "gamma", g, "gamma", g, "G'",
                                 PRINTED_COEFFICIENT * mu * (UY / g) ** 1.5))
    # (d) strain-rate frequency superposition for the monodisperse foam, smooth viscous model
    _, _, mu, UY, eta, _, _ = PAPER_MATERIALS[2]
    m = _moduli_models(mu, UY, eta)[2][2]
    nx = 13 if quick else 49
    gam = UY / np.logspace(-2, 2, nx)           # x = omega/(gammadot0/U_Y) = U_Y/gamma from 1e-2 to 1e2
    for gd in SRFS_RATES:
        for g in gam:
            om = gd / g
            r = moduli(m, g, om)
            x = om * UY / gd
            rows.append(_row("d", "smooth_vep", "gammadot0", gd, "gamma", g,
                             "omega/(gammadot0/U_Y)", x, "G'/mu", float(r.storage) / mu))
            rows.append(_row("d", "smooth_vep", "gammadot0", gd, "gamma", g,
                             "omega/(gammadot0/U_Y)", x, "G''/mu", float(r.loss) / mu))
    return rows


def _yseries(rows, panel, model, yname, param_value=None):
    sel = [r for r in rows if r["panel"] == panel and r["model"] == model and r["y_name"] == yname
           and (param_value is None or r["param_value"] == param_value)]
    return np.array([r["x"] for r in sel]), np.array([r["y"] for r in sel])


def _plot_fig4(rows):
    from .plotting import COLOURS, MODEL_STYLE, asymptote_style, new_figure

    fig, ax = new_figure(2, 2, figsize=(10.5, 8.6))
    cols = {"G'": COLOURS[0], "G''": COLOURS[1]}
    for p, (key, title, mu, UY, eta, omega, unit) in enumerate(PAPER_MATERIALS):
        panel = "abc"[p]
        a = ax.flat[p]
        for mkey, mlabel, _ in _moduli_models(mu, UY, eta):
            for yname in ("G'", "G''"):
                x, y = _yseries(rows, panel, mkey, yname)
                y = np.where(y > 0, y, np.nan)          # G'' = 0 below U_Y for eta = 0: off a log axis
                if unit != "Pa":
                    y = y / mu
                    x = x / UY
                lab = f"{yname}: {mlabel}"
                a.plot(x, y, color=cols[yname], label=lab, **MODEL_STYLE[mkey])
        st = asymptote_style()
        first = True
        for lkey in ("line:small_Gp", "line:small_Gpp", "line:large_Gp", "line:large_Gpp_ep",
                     "line:large_Gpp_vep"):
            yname = "G'" if "Gp" in lkey and "Gpp" not in lkey else "G''"
            x, y = _yseries(rows, panel, lkey, yname)
            if unit != "Pa":
                y, x = y / mu, x / UY
            a.plot(x, y, label="asymptotes (abrupt model)" if first else None, **st)
            first = False
        x, y = _yseries(rows, panel, "line:printed_Gp_4_over_pi", "G'")
        if len(x):
            h = a.plot(x / UY, y / mu, color="k", lw=0.9, ls=(0, (1, 2)), zorder=1)
            a.legend(h, [r"as printed: $G' \simeq (4/\pi)\,\mu\,(U_Y/\gamma)^{3/2}$ (see errata)"],
                     fontsize="x-small", loc="lower left")
        a.set_xscale("log")
        a.set_yscale("log")
        if unit == "Pa":
            a.set_xlabel(r"strain amplitude $\gamma$ (scalar strain)")
            a.set_ylabel(r"$G'$, $G''$ (Pa)")
            a.set_title(f"({panel}) {title}\n"
                        rf"$\mu = {mu:g}$ Pa, $U_Y = {UY:g}$, $\eta = {eta:g}$ Pa s, $\omega = {omega:g}$ rad/s",
                        fontsize="medium")
        else:
            a.set_xlabel(r"strain amplitude $\gamma/U_Y$")
            a.set_ylabel(r"$G'/\mu$, $G''/\mu$")
            a.set_title(f"({panel}) {title}", fontsize="medium")
        lo = eta * omega / mu
        a.set_ylim(max(lo * 0.25, 1e-3) * mu if unit == "Pa" else max(lo * 0.25, 1e-3), 2.5 * (mu if unit == "Pa" else 1))
    # (d) SRFS
    a = ax[1, 1]
    for k, gd in enumerate(SRFS_RATES):
        for yname, ls in (("G'/mu", "-"), ("G''/mu", "--")):
            x, y = _yseries(rows, "d", "smooth_vep", yname, gd)
            lab = rf"{yname.replace('/mu', '')}/$\mu$, $\dot\gamma_0 = {gd:g}\,U_Y$/s"
            a.plot(x, y, color=COLOURS[k + 2], ls=ls, lw=1.5, label=lab)
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel(r"rescaled pulsation $\omega/(\dot\gamma_0/U_Y) = U_Y/\gamma$")
    a.set_ylabel(r"$G'/\mu$, $G''/\mu$")
    a.set_title("(d) strain-rate frequency superposition (inset of the paper):\n"
                r"monodisperse foam, smooth model, $\eta/\mu = 0.08$ s, fixed $\dot\gamma_0 = \omega\gamma$",
                fontsize="medium")
    a.set_ylim(2e-3, 1.5e2)
    a.text(0.012, 60, r"solid: $G'/\mu$, the same curve for every $\dot\gamma_0$ (superposition)",
           fontsize="x-small", color="0.25")
    a.text(0.012, 28, r"dashed: $G''/\mu$, shifted by $\eta\omega/\mu$", fontsize="x-small", color="0.25")
    handles, labels = ax[0, 0].get_legend_handles_labels()
    order = [0, 1, 2, 3, 4, 5, 6]
    fig.legend([handles[i] for i in order], [labels[i] for i in order], loc="outside lower center", ncol=4,
               fontsize="small", frameon=False)
    a.legend(fontsize="x-small", loc="lower right", ncol=2)
    return fig


# ----------------------------------------------------------------------------- figure 5
def _phase_material():
    from .material import Material
    from .families import Heaviside, Linear

    return Material(1.0, 1.0, Heaviside(1.0)), Material(1.0, 1.0, Linear(1.0, 0.5))


PHASE_CREEP = (0.7, 1.3, 1.8)
PHASE_STARTUP = (0.4, 1.6)
PHASE_CYCLE = (1.8, 0.5)   # gamma/U_Y, omega*lambda


def _data_fig5(quick):
    from .creep import creep, yield_time
    from .cycle import cycle_amplitude
    from .phase import crossover_lines
    from .shear import leg, startup

    abrupt, smooth = _phase_material()
    n = 41 if quick else 161
    rows = []
    mu, eta, UY = 1.0, 1.0, 1.0
    for s in PHASE_CREEP:
        ty = yield_time(abrupt, s)
        t = np.linspace(0.0, 8.0, n)
        t = t if ty is None else np.unique(np.concatenate([t, [float(ty)]]))
        r = creep(abrupt, s, t)
        for ti, u, g in zip(t, np.asarray(r.U, dtype=float), np.asarray(r.strain_rate, dtype=float)):
            rows.append(_row("a", "creep heaviside", "sigma/(mu U_Y)", s, "t/lambda", ti,
                             "Wi_M/U_Y", eta * g / (mu * UY), "U/U_Y", u))
    for rate in PHASE_STARTUP:
        t = np.linspace(0.0, 4.0 / rate, n)
        U, _ = startup(smooth, rate, t)
        for ti, u in zip(t, np.asarray(U, dtype=float)):
            rows.append(_row("a", "startup linear", "strain_rate*lambda/U_Y", rate, "t/lambda", ti,
                             "Wi_M/U_Y", eta * rate / (mu * UY), "U/U_Y", u))
    g, om = PHASE_CYCLE
    Um = float(cycle_amplitude(smooth, g))
    th = np.linspace(-math.pi / 2, 3 * math.pi / 2, 2 * n)
    for x in th:
        e = g * math.sin(x)
        rate = g * om * math.cos(x)
        if x <= math.pi / 2:
            u = float(leg(smooth, -Um, e + g))
        else:
            u = float(leg(smooth, Um, e - g))
        rows.append(_row("a", "cycle linear", "gamma/U_Y", g, "omega*t", x,
                         "Wi_M/U_Y", eta * rate / (mu * UY), "U/U_Y", u))
    lines = crossover_lines(abrupt, np.linspace(-1.3, 2.3, 19))
    for rr, uu in zip(lines["rate"], lines["U_elastic_fluid"]):
        rows.append(_row("a", "line:elastic_fluid", "", None, "strain_rate", rr, "Wi_M/U_Y", rr * eta / (mu * UY),
                         "U/U_Y", uu / UY))
        rows.append(_row("a", "line:elastic_fluid", "", None, "strain_rate", rr, "Wi_M/U_Y", rr * eta / (mu * UY),
                         "U/U_Y", -uu / UY))
    xp = float(lines["rate_plastic_fluid"]) * eta / (mu * UY)
    for sgn in (1, -1):
        for yy in (-1.2, 1.3):
            rows.append(_row("a", "line:plastic_fluid", "", None, "U/U_Y", yy, "Wi_M/U_Y", sgn * xp, "U/U_Y", yy))
    return rows


def _plot_fig5(rows):
    from .plotting import COLOURS, new_figure

    fig, ax = new_figure(1, 1, figsize=(7.6, 5.6))
    a = ax[0, 0]
    sel = [r for r in rows if r["model"] == "line:elastic_fluid"]
    x = np.array([r["x"] for r in sel])
    y = np.array([r["y"] for r in sel])
    a.plot(x[0::2], y[0::2], "k--", lw=1, label=r"elastic/fluid: $\mu|U| = \eta|\dot\varepsilon|$ ($|{\rm Wi}_M| = |U|$)")
    a.plot(x[1::2], y[1::2], "k--", lw=1)
    sel = [r for r in rows if r["model"] == "line:plastic_fluid"]
    for k in range(0, len(sel), 2):
        a.plot([sel[k]["x"], sel[k + 1]["x"]], [sel[k]["y"], sel[k + 1]["y"]], "k:", lw=1.3,
               label=r"plastic/fluid: ${\rm Wi}_M = \pm U_Y$" if k == 0 else None)
    a.axhline(1.0, color="0.6", lw=0.8, zorder=0)
    a.axhline(-1.0, color="0.6", lw=0.8, zorder=0)
    a.axhline(0.0, color="0.85", lw=0.6, zorder=0)
    a.axvline(0.0, color="0.85", lw=0.6, zorder=0)
    for k, s in enumerate(PHASE_CREEP):
        _, x, y = _series(rows, "a", "creep heaviside", s)
        a.plot(x, y, color=COLOURS[k], lw=1.8, label=rf"creep, abrupt, $\sigma/\mu U_Y = {s:g}$")
        a.plot(x[:1], y[:1], "o", color=COLOURS[k], ms=4)
    for k, rate in enumerate(PHASE_STARTUP):
        _, x, y = _series(rows, "a", "startup linear", rate)
        a.plot(x, y, color=COLOURS[3 + k], lw=2.2, ls=(0, (5, 2)),
               label=rf"start-up, linear $U_y = 0.5\,U_Y$, $\lambda\dot\varepsilon/U_Y = {rate:g}$")
    g, om = PHASE_CYCLE
    _, x, y = _series(rows, "a", "cycle linear", g)
    a.plot(x, y, color="#882255", lw=1.3,
           label=rf"periodic cycle, linear $U_y = 0.5\,U_Y$, $\gamma = {g:g}\,U_Y$, $\omega\lambda = {om:g}$")
    a.text(-0.34, 0.42, "elastic solid", fontsize="medium", color="0.3")
    a.text(-0.75, 1.06, r"plastic ($U \to U_Y$, ${\rm Wi}_M < U_Y$)", fontsize="medium", color="0.3")
    a.text(1.55, -0.62, "fluid\n(viscous stress\ndominates)", fontsize="medium", color="0.3")
    a.set_xlim(-1.3, 2.3)
    a.set_ylim(-1.2, 1.3)
    a.set_xlabel(r"strain rate: ${\rm Wi}_M/U_Y = \eta\dot\varepsilon/(\mu U_Y)$")
    a.set_ylabel(r"elastic strain $U/U_Y$")
    a.set_title(r"Phase diagram, $\mu = \eta = U_Y = 1$ ($\lambda = \eta/\mu = 1$); dots: start of each creep",
                fontsize="medium")
    fig.legend(loc="outside lower center", ncol=2, fontsize="small", frameon=False)
    return fig


_BUILDERS = {
    "fig1_responses_from_rest": (_data_fig1, _plot_fig1),
    "fig2_creep": (_data_fig2, _plot_fig2),
    "fig3_cycles": (_data_fig3, _plot_fig3),
    "fig4_moduli": (_data_fig4, _plot_fig4),
    "fig5_phase_diagram": (_data_fig5, _plot_fig5),
}


def figure_data(stem, quick=False):
    """The rows (dicts with :data:`CSV_COLUMNS`) of figure ``stem``, computed in float64.

    >>> rows = figure_data("fig1_responses_from_rest", quick=True)
    >>> r = [r for r in rows if r["panel"] == "b" and r["model"] == "power2" and r["x"] == 3.0][0]
    >>> round(r["y"], 12) == round(math.tanh(3.0), 12)      # Table I: U = U_Y tanh(eps/U_Y)
    True
    """
    from .errors import InvalidParameter

    if stem not in _BUILDERS:
        raise InvalidParameter(f"figure={stem!r} must be one of {sorted(_BUILDERS)}")
    return _BUILDERS[stem][0](bool(quick))


_CSV_KEYS = {
    "fig1_responses_from_rest": "panel a: x = U/U_Y, y = h(U); panel b: x = eps/U_Y, y = U/U_Y from rest. "
                                "models: heaviside, linear (U_y = 0.75 U_Y), power1, power2, sin2 (U_Y = 1).",
    "fig2_creep": "panel U: y = U/U_Y; panel rate: y = lambda*strain_rate/U_Y; x = t/lambda; param = "
                  "sigma_app/(mu U_Y). models: heaviside, linear (U_y = 0.75 U_Y); mu = eta = U_Y = 1.",
    "fig3_cycles": "x = eps/U_Y, y = U/U_Y on the up-leg then the down-leg (along_name says which); "
                   "param = gamma/U_Y. models: heaviside, linear (U_y = 0.5 U_Y); eta = 0.",
    "fig4_moduli": "panels a (emulsion), b (polydisperse foam), c (monodisperse foam, normalised): x = gamma, "
                   "y = G' or G'' (Pa; mu units in c); models abrupt_ep, abrupt_vep, smooth_vep and line:* "
                   "asymptotes. panel d: SRFS, x = omega/(gammadot0/U_Y), y = G'/mu or G''/mu, param = gammadot0, "
                   "along = gamma (omega = gammadot0/gamma).",
    "fig5_phase_diagram": "x = Wi_M/U_Y = eta*strain_rate/(mu U_Y), y = U/U_Y; models: creep heaviside "
                          "(param sigma/(mu U_Y), along t/lambda), startup linear (param lambda*rate/U_Y), "
                          "cycle linear (param gamma/U_Y, along omega t, omega lambda = 0.5), line:* crossover "
                          "lines; mu = eta = U_Y = 1.",
}


def _index_text(written, quick):
    lines = ["# vep paper output", "",
             "Regenerated with `vep paper`" + (" --quick (fewer points)" if quick else "") +
             " from the exact solutions of vep_exact (float64).", "",
             "Each CSV holds the numbers drawn in the figure of the same name, one row per point:",
             "`" + ",".join(CSV_COLUMNS) + "`.",
             "`along` is the input of the library call (strain, time, amplitude), `x`/`y` the plotted",
             "coordinates; rows whose model starts with `line:` are drawn reference lines (asymptotes,",
             "crossover lines). Strains are the paper's scalar strain (Couette: epsilon_12 = eps/2).", "",
             "| figure | files | content | CSV key |", "|---|---|---|---|"]
    for stem, title in FIGURES:
        if stem in written:
            files = ", ".join(os.path.basename(p) for p in written[stem])
            lines.append(f"| {stem} | {files} | {title} | {_CSV_KEYS[stem]} |")
    return "\n".join(lines) + "\n"


def generate(out_dir=DEFAULT_OUT, *, quick=False, formats=("png", "pdf"), dpi=150, figures=None,
             progress=None):
    """Regenerate the paper's figures and tables into ``out_dir``.

    Parameters
    ----------
    out_dir : str
        Output directory: an existing directory, or a new one (created) whose parent exists.
        Every file is written atomically (:mod:`vep_exact.outputs`).
    quick : bool
        Fewer points per curve (for tests); same figures and files.
    formats : sequence of 'png', 'pdf', 'svg'
    dpi : int
        Resolution of the PNG files.
    figures : sequence of figure stems (default: all of :data:`FIGURES`)
    progress : file-like or None
        Where to write one progress line per figure (``sys.stderr`` for the CLI).

    Returns
    -------
    dict
        stem -> list of the paths written (CSV first), plus ``"index"`` -> [README.md path].

    Examples
    --------
    >>> import os
    >>> import tempfile
    >>> written = generate(tempfile.mkdtemp(), quick=True, formats=("png",), figures=["fig3_cycles"], dpi=40)
    >>> {k: [os.path.basename(p) for p in v] for k, v in written.items()}
    {'fig3_cycles': ['fig3_cycles.csv', 'fig3_cycles.png'], 'index': ['README.md']}
    """
    from .errors import InvalidParameter
    from .outputs import check_formats, make_output_dir, write_text
    from .plotting import require_matplotlib, save_figure, write_csv

    require_matplotlib()
    stems = [s for s, _ in FIGURES] if figures is None else list(figures)
    for s in stems:
        if s not in _BUILDERS:
            raise InvalidParameter(f"figure={s!r} must be one of {[f for f, _ in FIGURES]}")
    try:
        dpi = int(dpi)
    except (TypeError, ValueError):
        raise InvalidParameter(f"dpi={dpi!r} must be an integer") from None
    if not 20 <= dpi <= 1200:
        raise InvalidParameter(f"dpi={dpi} must be between 20 and 1200")
    formats = check_formats(formats, "format")
    make_output_dir(out_dir, "out")
    written = {}
    titles = dict(FIGURES)
    for i, stem in enumerate(stems, 1):
        t0 = time.perf_counter()
        data_fn, plot_fn = _BUILDERS[stem]
        rows = data_fn(bool(quick))
        csv_path = write_csv(os.path.join(out_dir, stem + ".csv"), CSV_COLUMNS, rows)
        fig = plot_fn(rows)
        paths = save_figure(fig, out_dir, stem, formats, dpi)
        written[stem] = [csv_path] + paths
        if progress is not None:
            progress.write(f"vep paper: [{i}/{len(stems)}] {stem}: {titles[stem]} "
                           f"({len(rows)} rows, {time.perf_counter() - t0:.1f} s)\n")
            progress.flush()
    index = os.path.join(out_dir, "README.md")
    write_text(index, _index_text(written, quick))
    written["index"] = [index]
    return written


if __name__ == "__main__":  # pragma: no cover
    generate(sys.argv[1] if len(sys.argv) > 1 else DEFAULT_OUT, progress=sys.stderr)
