"""Figures of the stress-controlled oscillation for docs/guide.md, written to docs/figures/.

Run from the repository root: ``python docs/stress_figures.py`` (needs matplotlib).
Material: mu = eta = 1 (lambda = 1), U_Y = 1; the linear h with U_y = 0.5, the quadratic power law
and the abrupt h.
"""

import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from vep_exact import Heaviside, Linear, Material, PowerLaw  # noqa: E402
from vep_exact.plotting import new_figure, save_figure_file  # noqa: E402
from vep_exact.stress_history import stress_oscillation  # noqa: E402
from vep_exact.stress_laos import stress_amplitude_sweep, stress_lissajous  # noqa: E402

OUT = ROOT / "docs" / "figures"
FAMILIES = [("abrupt", Heaviside(1.0)), ("linear, U_y = 0.5", Linear(1.0, 0.5)), ("power law n = 2", PowerLaw(1, 2))]


def cycle_figure(s0=3.0, w=0.1):
    fig, ax = new_figure(1, 2, figsize=(9, 3.4))
    T = 2 * np.pi / w
    t = np.linspace(0, T, 1200)
    for label, yf in FAMILIES:
        r = stress_oscillation(Material(1.0, 1.0, yf), s0, w)
        U, R, E = r.evaluate(t)
        ax[0, 0].plot(t / T, U, label=label)
        ax[0, 1].plot(t / T, E, label=label)
    ax[0, 0].plot(t / T, np.sin(w * t), "k:", lw=1, label="stress / sigma0")
    ax[0, 0].set_xlabel("t / T")
    ax[0, 0].set_ylabel("U / U_Y")
    ax[0, 1].set_xlabel("t / T")
    ax[0, 1].set_ylabel("centred strain")
    ax[0, 0].legend(fontsize="small")
    return save_figure_file(fig, str(OUT / "stress_cycle.png"))


def lissajous_figure(s0=3.0, w=0.1):
    fig, ax = new_figure(1, 2, figsize=(9, 3.4))
    for label, yf in FAMILIES:
        _, s, e, r = stress_lissajous(Material(1.0, 1.0, yf), s0, w, points=1200)
        ax[0, 0].plot(s / s0, e, label=label)
        ax[0, 1].plot(s / s0, r, label=label)
    ax[0, 0].set_xlabel("sigma / sigma0")
    ax[0, 0].set_ylabel("centred strain")
    ax[0, 1].set_xlabel("sigma / sigma0")
    ax[0, 1].set_ylabel("strain rate (lambda = 1)")
    ax[0, 0].legend(fontsize="small")
    return save_figure_file(fig, str(OUT / "stress_lissajous.png"))


def compliance_figure(w=1.0):
    s0s = np.geomspace(0.2, 20, 40)
    fig, ax = new_figure(1, 2, figsize=(9, 3.4))
    for label, yf in FAMILIES:
        sw = stress_amplitude_sweep(Material(1.0, 1.0, yf), s0s, w)
        ax[0, 0].loglog(s0s, sw["J1"], label=label)
        ax[0, 1].loglog(s0s, sw["J2"], label=label)
    ax[0, 0].set_xlabel("sigma0 / (mu U_Y)")
    ax[0, 0].set_ylabel("J' mu")
    ax[0, 1].set_xlabel("sigma0 / (mu U_Y)")
    ax[0, 1].set_ylabel("J'' mu")
    ax[0, 0].legend(fontsize="small")
    return save_figure_file(fig, str(OUT / "stress_compliance.png"))


if __name__ == "__main__":
    for p in (cycle_figure(), lissajous_figure(), compliance_figure()):
        print(p)
