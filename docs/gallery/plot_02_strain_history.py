"""
A strain history: loading, reversal, reloading
==============================================

:func:`vep_exact.strain_history` stitches the exact elastic and plastic
segments through a list of turning points of the strain.  Each reversal
starts an elastic unloading (:math:`dU = d\\varepsilon`); plasticity resumes
once :math:`U` and the strain rate have the same sign again.
"""

import matplotlib.pyplot as plt
import numpy as np

from vep_exact import Linear, strain_history

yf = Linear(1.0, 0.4)
turning_points = [2.0, -1.0, 1.5, -2.5, 0.0]
path = strain_history(yf, turning_points)

arc = np.linspace(0.0, float(path.total_length), 800)
eps = path.strain_at_arc(arc)
U = path.U_at_arc(arc)

fig, ax = plt.subplots(figsize=(5.5, 3.6), layout="constrained")
ax.plot(eps, U)
for e, u in path.switch_points():
    ax.plot(float(e), float(u), "k.", ms=5)
ax.set(xlabel=r"strain $\varepsilon$", ylabel="elastic strain $U$",
       title=f"{len(path)} exact segments; dots: the switches between them")
