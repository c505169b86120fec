"""
Imposed shear from rest
=======================

Under an imposed strain the elastic strain ``U`` depends on the strain path
only: loading follows :math:`dU/d\\varepsilon = 1 - h(U)` and unloading is
elastic.  From rest, each yield function of the paper's Table I gives a curve
:math:`U(\\varepsilon)` that saturates at :math:`U_Y` (paper, Fig. 1).
"""

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Heaviside, Linear, PowerLaw, Sin2, elastic_strain

UY = 1.0
eps = np.linspace(0.0, 3.0, 301)
families = {
    "Heaviside": Heaviside(UY),
    "Linear, $U_y = U_Y/2$": Linear(UY, 0.5),
    "PowerLaw, $n = 2$": PowerLaw(UY, 2),
    "Sin2": Sin2(UY),
}

fig, (ax_h, ax_u) = plt.subplots(1, 2, figsize=(8, 3.4), layout="constrained")
Us = np.linspace(0.0, 1.5, 301)
for label, yf in families.items():
    ax_h.plot(Us, yf.h(Us), label=label)
    ax_u.plot(eps, elastic_strain(yf, eps), label=label)
ax_h.set(xlabel="$U/U_Y$", ylabel="$h(U)$", title="yield functions")
ax_u.set(xlabel=r"$\varepsilon/U_Y$", ylabel="$U/U_Y$", title="elastic strain from rest")
ax_u.legend(fontsize=8)

# %%
# The power law :math:`n = 2` from rest is exactly :math:`U = U_Y \tanh(\varepsilon/U_Y)`:
print(elastic_strain(PowerLaw(UY, 2), [0.5, 1.0]), np.tanh([0.5, 1.0]))
