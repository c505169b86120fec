"""
Storage and loss moduli against amplitude
=========================================

:func:`vep_exact.moduli` returns the first-harmonic moduli
:math:`G'(\\gamma)`, :math:`G''(\\gamma)` of the exact periodic cycle, each with
an error estimate.  The emulsion of the paper (Fig. 4a): :math:`\\mu = 1.7`
kPa, :math:`U_Y = 0.045`, :math:`\\eta = 30` Pa s, smooth yielding
:math:`h = (U/U_Y)^2`, against the abrupt model.
"""

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Heaviside, Material, PowerLaw, moduli

gamma = np.logspace(-3, 0.5, 120)
models = {
    "abrupt": Material(1.7e3, 30.0, Heaviside(0.045)),
    "smooth, $h = (U/U_Y)^2$": Material(1.7e3, 30.0, PowerLaw(0.045, 2)),
}

fig, ax = plt.subplots(figsize=(5.5, 4), layout="constrained")
for (label, material), ls in zip(models.items(), ("--", "-")):
    m = moduli(material, gamma, omega=1.0)
    ax.loglog(gamma, m.storage, "C0", ls=ls, label=f"$G'$, {label}")
    ax.loglog(gamma, m.loss, "C3", ls=ls, label=f"$G''$, {label}")
ax.set(xlabel=r"strain amplitude $\gamma$", ylabel="modulus (Pa)", ylim=(5, 3e3))
ax.legend(fontsize=8)

# %%
# The largest estimated error of the smooth model's sweep, in Pa:
print(float(np.max(moduli(models["smooth, $h = (U/U_Y)^2$"], gamma).error_estimate)))
