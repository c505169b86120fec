"""
LAOS: harmonics and Lissajous curves
====================================

Beyond the first harmonic, :mod:`vep_exact.laos` gives the odd harmonics of
the exact cycle, Ewoldt's LAOS measures and the elastic Lissajous curve
(stress against strain).
"""

import matplotlib.pyplot as plt

from vep_exact import Material, PowerLaw, harmonics, laos_measures, lissajous

material = Material(1.0, 0.1, PowerLaw(1.0, 2))

fig, ax = plt.subplots(figsize=(5.5, 4), layout="constrained")
for gamma in (0.5, 1.5, 4.0):
    strain, rate, stress = lissajous(material, gamma, omega=1.0)
    ax.plot(strain / gamma, stress, label=rf"$\gamma/U_Y = {gamma}$")
ax.set(xlabel=r"$\varepsilon/\gamma$", ylabel=r"$\sigma/(\mu U_Y)$", title="elastic Lissajous curves")
ax.legend(fontsize=8)

# %%
# Third harmonic relative to the first, and the LAOS measures at gamma = 1.5:
h = harmonics(material, 1.5, nmax=5)
print(h.storage[:3])
print(laos_measures(material, 1.5))
