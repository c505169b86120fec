"""
Large-amplitude asymptotes of the moduli
========================================

At large amplitude every yield function gives
:math:`G' \\sim A \\mu (U_Y/\\gamma)^{3/2}` and
:math:`G'' \\sim (4/\\pi) \\mu U_Y/\\gamma + \\eta\\omega`.  For the abrupt model
:math:`A = 16/(3\\pi)`; the paper prints :math:`4/\\pi` (see the errata).
:func:`vep_exact.asymptotic_coefficient` gives :math:`A` for any yield function.
"""

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Heaviside, Material, asymptotic_coefficient, moduli

material = Material(1.0, 0.0, Heaviside(1.0))
gamma = np.logspace(0.0, 3.0, 100)
m = moduli(material, gamma)
A = float(asymptotic_coefficient(material.yield_function))

fig, ax = plt.subplots(figsize=(5.5, 4), layout="constrained")
ax.loglog(gamma, m.storage, label="$G'/\\mu$ exact")
ax.loglog(gamma, A * gamma ** -1.5, "k-.", lw=0.9, label=rf"${A:.4f}\,(U_Y/\gamma)^{{3/2}}$")
ax.loglog(gamma, 4 / np.pi * gamma ** -1.5, "k:", lw=0.9, label=r"printed $(4/\pi)(U_Y/\gamma)^{3/2}$")
ax.loglog(gamma, m.loss, label="$G''/\\mu$ exact")
ax.loglog(gamma, 4 / np.pi / gamma, "0.5", ls="-.", lw=0.9, label=r"$(4/\pi)\,U_Y/\gamma$")
ax.set(xlabel=r"$\gamma/U_Y$", ylabel="modulus / $\\mu$")
ax.legend(fontsize=8)
print(A, 16 / (3 * np.pi))
