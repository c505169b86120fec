"""
The periodic cycle of oscillating shear
=======================================

Under :math:`\\varepsilon = \\gamma \\sin \\omega t` the periodic cycle is the
fixed point of the half-cycle map: its elastic-strain amplitude :math:`U_m`
solves one equation (:func:`vep_exact.cycle_amplitude`), and the cycle itself
is a chain of exact segments (:func:`vep_exact.periodic_cycle`; paper, Fig. 3).
"""

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Linear, Material, cycle_amplitude, periodic_cycle

soft = Material(1.0, 0.0, Linear(1.0, 0.5))
t = np.linspace(0.0, 2 * np.pi, 400)

fig, ax = plt.subplots(figsize=(5.5, 3.8), layout="constrained")
for gamma in (0.75, 1.1, 1.8):
    cyc = periodic_cycle(soft, gamma, omega=1.0)
    _, strain, U, stress = cyc.sample(t)
    ax.plot(strain, U, label=rf"$\gamma/U_Y = {gamma}$, $U_m = {float(cycle_amplitude(soft, gamma)):.3f}$")
ax.set(xlabel=r"$\varepsilon/U_Y$", ylabel="$U/U_Y$", title="periodic cycles, linear $h$, $U_y = U_Y/2$")
ax.legend(fontsize=8)
