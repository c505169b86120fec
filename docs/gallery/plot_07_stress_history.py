"""
Creep and recovery, and an oscillating stress
=============================================

:func:`vep_exact.recovery` applies a stress for a time and then releases it:
the elastic strain relaxes back, the plastic strain stays.
:func:`vep_exact.stress_oscillation` gives the periodic response to
:math:`\\sigma_0 \\sin \\omega t` and its first-harmonic moduli.
"""

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Linear, Material, recovery, stress_oscillation

material = Material(1.0, 1.0, Linear(1.0, 0.5))
t = np.linspace(0.0, 8.0, 400)

fig, ax = plt.subplots(figsize=(5.5, 3.6), layout="constrained")
for s in (0.6, 1.2):
    res = recovery(material, s, 3.0, t)
    ax.plot(res.times, res.strain, label=rf"strain, $\sigma = {s}\,\mu U_Y$ for $t < 3\lambda$")
    ax.plot(res.times, res.U, ls=":", label=rf"$U$, $\sigma = {s}\,\mu U_Y$")
ax.set(xlabel=r"$t/\lambda$", ylabel=r"strain / $U_Y$")
ax.legend(fontsize=7)

# %%
# The moduli of the stress-controlled cycle:
osc = stress_oscillation(material, 0.8, 1.0)
print(osc.G1, osc.G2)
