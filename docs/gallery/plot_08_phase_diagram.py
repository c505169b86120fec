"""
The phase diagram
=================

A volume element is a point in the (strain rate, :math:`U`) plane.  The
crossover lines separate the elastic, plastic and fluid regimes:
:math:`\\mu U = \\eta\\dot\\varepsilon` and :math:`\\eta\\dot\\varepsilon = \\mu U_Y`
(paper, Fig. 5).  Here: creep trajectories at three stresses.
"""

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Heaviside, Material, crossover_lines, phase_trajectory
from vep_exact.creep import creep

material = Material(1.0, 1.0, Heaviside(1.0))
lines = crossover_lines(material, rates=np.logspace(-2, 1, 100))

fig, ax = plt.subplots(figsize=(5.5, 4), layout="constrained")
ax.plot(lines["rate"], lines["U_elastic_fluid"], "0.5", ls="-.", lw=0.9, label=r"$\mu U = \eta\dot\varepsilon$")
ax.axvline(lines["rate_plastic_fluid"], color="0.5", ls="--", lw=0.9, label=r"$\eta\dot\varepsilon = \mu U_Y$")
for s in (0.7, 1.3, 1.8):
    tr = phase_trajectory(material, creep(material, s, np.linspace(0.0, 5.0, 300)))
    ok = tr.strain_rate > 0
    ax.plot(tr.strain_rate[ok], tr.U[ok], label=rf"creep, $\sigma = {s}\,\mu U_Y$")
ax.set(xscale="log", xlabel=r"strain rate $\dot\varepsilon$ (1/s)", ylabel="$U/U_Y$", ylim=(0, 1.1))
ax.legend(fontsize=7)
