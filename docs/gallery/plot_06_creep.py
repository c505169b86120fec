"""
Creep under a constant stress
=============================

Under :math:`\\sigma_{app}` the strain rate follows from :math:`U` alone,
:math:`\\eta\\dot\\varepsilon = \\sigma_{app} - \\mu U`.  Below yield the flow
stops; above, the material flows at :math:`(\\sigma_{app} - \\mu U_Y)/\\eta`, and
with the abrupt :math:`h` it yields at a finite time (paper, Fig. 2).
"""

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Heaviside, Material
from vep_exact.creep import creep

material = Material(1.0, 1.0, Heaviside(1.0))      # lambda = eta/mu = 1 s
t = np.linspace(0.0, 4.0, 200)

fig, (ax_u, ax_r) = plt.subplots(1, 2, figsize=(8, 3.4), layout="constrained")
for i, s in enumerate((0.5, 0.7, 0.9, 1.1, 1.3, 1.5)):
    res = creep(material, s, t)
    ls = "-" if s < 1 else "--"
    ax_u.plot(t, res.U, f"C{i}", ls=ls, label=rf"$\sigma/\mu U_Y = {s}$")
    ax_r.plot(t, res.strain_rate, f"C{i}", ls=ls)
ax_u.set(xlabel=r"$t/\lambda$", ylabel="$U/U_Y$")
ax_r.set(xlabel=r"$t/\lambda$", ylabel=r"$\lambda\dot\varepsilon/U_Y$")
ax_u.legend(fontsize=7)
print(creep(material, 1.3, [0.0]).yield_time, -np.log(1 - 1 / 1.3))
