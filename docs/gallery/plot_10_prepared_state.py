"""
Cycles from a prepared state
============================

Below the threshold the periodic cycle depends on the elastic strain ``U0`` the
sample was prepared in (:func:`vep_exact.cycle.periodic_cycle`, ``U0=``): an
abrupt material cycles elastically around ``mu U0`` or ``mu (U_Y - gamma)``;
a linear one reaches its elastic cycle only algebraically, while above the
threshold the cycle from rest is reached geometrically.  This script draws
``docs/figures/prepared_state.png``.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Heaviside, Linear, Material
from vep_exact.cycle import periodic_cycle, transient_cycles

fig, ax = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
hard = Material(100.0, 0.0, Heaviside(0.2))
t = np.linspace(0, 4 * math.pi, 800)
for U0, color in ((0.0, "C0"), (0.05, "C1"), (0.2, "C2")):
    cyc = periodic_cycle(hard, 0.1, U0=U0)
    ax[0].plot(t / (2 * math.pi), cyc.sample(t)[3], color=color,
               label=f"U0 = {U0}: mean stress {float(cyc.mean_stress):g} Pa")
ax[0].set(xlabel="t / T", ylabel="stress (Pa)", title="(a) Heaviside(U_Y = 0.2), mu = 100 Pa, gamma = 0.1")
ax[0].legend(fontsize=8)

soft = Material(1.0, 0.0, Linear(1.0, 0.5))
amps, _ = transient_cycles(soft, 0.3, 600, U0=0.4)
tops = np.array([float(a) for a in amps[::2]])
k = np.arange(1, len(tops) + 1)
ax[1].loglog(k, tops - 0.5, "C3", label="gamma = 0.3 from U0 = 0.4: U_top - U_y (algebraic)")
ax[1].loglog(k, (tops[-1] - 0.5) * k[-1] / k, "k:", lw=1, label="~ 1/k")
amps2, factor = transient_cycles(soft, 1.1, 40)
u = np.array([float(a) for a in amps2])
Um = float(periodic_cycle(soft, 1.1).U_m)
ax[1].loglog(np.arange(1, len(u) + 1) / 2, np.abs(u - Um), "C0.", ms=3,
             label=f"gamma = 1.1 from rest: |u_k - U_m| (geometric, ratio {float(factor):.3f})")
ax[1].set(xlabel="cycle k", ylabel="distance to the periodic cycle", title="(b) Linear(U_Y = 1, U_y = 0.5)",
          ylim=(1e-17, 1))
ax[1].legend(fontsize=8)
