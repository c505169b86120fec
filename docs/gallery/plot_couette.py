"""
The Couette cell
================

Between a rotating inner cylinder (radius :math:`R_1`) and a fixed outer one
(:math:`R_2`) the torque :math:`\\Gamma` sets the stress
:math:`\\sigma(r) = \\Gamma/(2\\pi H r^2)`, so every radius is a
stress-controlled material point (:mod:`vep_exact.couette`).  (a) The steady
flow is localised inside :math:`r_c = \\sqrt{\\Gamma/(2\\pi H \\mu U_Y)}`, and
the apparent flow curve a rheometer reports (inner-wall stress against the
Newtonian rate :math:`2\\Omega R_2^2/(R_2^2 - R_1^2)`) lies off the material's
flow curve; (b) under a torque step the yield front :math:`r_c(t)` moves out
and the angle grows (:mod:`vep_exact.couette_creep`); (c) under an oscillating
torque the apparent moduli differ from the homogeneous ones at the inner-wall
stress amplitude: the Couette correction (:mod:`vep_exact.couette_oscillation`).
This script draws ``docs/figures/couette.png``.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Heaviside, Material
from vep_exact.couette import CouetteCell, steady_flow
from vep_exact.couette_creep import couette_creep
from vep_exact.couette_oscillation import couette_correction
from vep_exact.shear import flow_curve

material = Material(1.0, 1.0, Heaviside(1.0))         # mu = eta = 1, yield stress mu U_Y = 1 Pa
fig, ax = plt.subplots(1, 3, figsize=(12, 3.6), layout="constrained")

# (a) the apparent flow curve against the material's
rates = np.logspace(-3, 1, 60)
ax[0].loglog(rates, flow_curve(material, rates), "k", lw=2, label="material (homogeneous)")
for i, d in enumerate((1.1, 1.5, 2.0)):
    cell = CouetteCell(1.0, d, 1.0)
    torques = np.logspace(0.01, 1.2, 60) / float(cell.stress_constant())   # inner-wall stress 1.02 .. 16 Pa
    r = steady_flow(material, cell, torques)
    ax[0].loglog(r.apparent_rate, r.apparent_stress, f"C{i}", ls="--", label=f"apparent, $R_2/R_1 = {d:g}$")
ax[0].set(xlabel="shear rate (1/s)", ylabel="stress (Pa)", title="(a) steady flow", ylim=(0.8, 20))
ax[0].legend(fontsize=7)

# (b) creep under a torque step: angle and yield front
cell = CouetteCell(1.0, 2.0, 1.0)
t = np.linspace(0.0, 4.0, 41)
for i, s1 in enumerate((1.5, 3.0, 6.0)):              # inner-wall stress (Pa)
    r = couette_creep(material, cell, s1 * 2 * math.pi, t)
    ax[1].plot(t, r.angle, f"C{i}", label=rf"$\sigma(R_1) = {s1:g}$ Pa")
    ax[1].plot(t, r.flowing_radius, f"C{i}", ls=":")
ax[1].set(xlabel=r"$t/\lambda$", ylabel=r"angle $\theta$ (rad); dotted: $r_c(t)/R_1$",
          title=r"(b) torque step, $R_2/R_1 = 2$")
ax[1].legend(fontsize=7)

# (c) the Couette correction of G' (inner-wall convention) against the stress amplitude
amps = [1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 7.0, 10.0]
for i, d in enumerate((1.1, 1.5)):
    recs = couette_correction(material, [d], amps, 1.0)
    ax[2].plot(amps, [float(x["G1_correction"]) for x in recs], f"C{i}o-", ms=3, label=f"$G'$, $R_2/R_1 = {d:g}$")
    ax[2].plot(amps, [float(x["G2_correction"]) for x in recs], f"C{i}s--", ms=3, label=f"$G''$, $R_2/R_1 = {d:g}$")
ax[2].axhline(1.0, color="0.55", lw=0.9, ls="-.")
ax[2].set(xlabel="apparent stress amplitude (Pa)", ylabel="apparent / homogeneous modulus",
          title=r"(c) oscillating torque, $\omega\lambda = 1$")
ax[2].legend(fontsize=7)
