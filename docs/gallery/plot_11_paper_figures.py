"""
The paper's figures
===================

:func:`vep_exact.paper.generate` (the command ``vep paper``) redraws the
figures of the paper from the library's exact solutions, in float64, and
writes next to each figure a CSV file holding exactly the numbers drawn.  This
page runs it when the site is built: the five figures below are the library's
current output, not stored pictures.  Where the printed paper has a slip (the
large-amplitude coefficient of :math:`G'`, the loss modulus
:math:`\\eta\\omega` rather than :math:`\\eta`), the figures follow the
corrected formulas of the errata.
"""

import tempfile
from pathlib import Path

from vep_exact.paper import FIGURES, generate

out_dir = Path(tempfile.mkdtemp()) / "paper_output"
written = generate(out_dir, formats=("png",), dpi=110)
for stem, title in FIGURES:
    csv_file = Path(written[stem][0])
    rows = len(csv_file.read_text().splitlines()) - 1
    print(f"{csv_file.name:<24} {rows:5d} rows: {title}")

# %%
# Responses from rest (paper Table I)
# -----------------------------------
# (a) The yield functions :math:`h(U)` of the paper's Table I and (b) the
# elastic strain :math:`U` under a monotone strain from rest, from the
# closed form of the plastic branch (eq. ``gamma_(U)``); for
# :math:`h = (U/U_Y)^2`, :math:`U = U_Y \tanh(\varepsilon/U_Y)`.
fig1_png = written["fig1_responses_from_rest"][1]

# %%
# Creep under a constant stress (Figs. "Creep" and "CreepSmooth")
# ---------------------------------------------------------------
# Elastic strain and strain rate against time, below (solid) and above
# (dashed) the yield stress :math:`\mu U_Y`: with the abrupt yield function
# the material yields at a finite time, with the smooth one
# (:math:`U_y = 0.75\, U_Y`) plasticity sets in progressively.
fig2_png = written["fig2_creep"][1]

# %%
# Periodic cycles under an oscillating strain
# -------------------------------------------
# The cycles :math:`U(\varepsilon)` at three amplitudes, abrupt and linear
# yield functions (elasto-plastic, :math:`\eta = 0`), from the fixed point of
# the half-cycle map (:func:`vep_exact.cycle_amplitude`).
fig3_png = written["fig3_cycles"][1]

# %%
# Storage and loss moduli of three materials
# ------------------------------------------
# :math:`G'(\gamma)`, :math:`G''(\gamma)` of the emulsion and the two foams
# of the paper, abrupt and smooth, with their small- and large-amplitude
# asymptotes (the large-amplitude :math:`G'` with the corrected coefficient
# :math:`16/(3\pi)`); panel (d), the paper's inset, is the strain-rate
# frequency superposition at a fixed :math:`\dot\gamma_0 = \omega\gamma`.
fig4_png = written["fig4_moduli"][1]

# %%
# Phase diagram
# -------------
# Trajectories of creep, start-up at a constant rate and a periodic cycle in
# the plane of the Weissenberg number :math:`Wi_M = \eta\dot\varepsilon/\mu`
# and the elastic strain, with the crossover lines
# (:func:`vep_exact.crossover_lines`).
fig5_png = written["fig5_phase_diagram"][1]
