"""
Tutorial: from an amplitude sweep to creep and a LAOS waveform
==============================================================

A worked session as a rheologist would run it: read a measured amplitude
sweep :math:`G'(\\gamma)`, :math:`G''(\\gamma)`, read the material parameters
off it with the paper's graphical recipe, refine them by a least-squares fit
of the exact moduli, predict what the same material does under a constant
stress (creep), and export the exact large-amplitude (LAOS) stress waveform in
a file another analysis tool reads.

The sweep used here, ``examples/sweep.csv`` in the source tree, was written by
the library itself for an emulsion-like material (``vep moduli --yield power
--n 2 --U_Y 0.045 --mu 1700 --eta 30 --gamma 1e-3:1:25:log --digits 6 --csv``)
and rounded to six digits, so the fit has a known answer to recover:
:math:`\\mu = 1700` Pa, :math:`\\eta = 30` Pa s, :math:`U_Y = 0.045` and
:math:`h(U) = (U/U_Y)^2` below :math:`U_Y`.  With a file of your own, change the
path (and, if its columns are not named as here, the ``columns`` argument of
:func:`~vep_exact.read_sweep`).
"""

# %%
# 1. Read the sweep
# -----------------
# :func:`~vep_exact.read_sweep` recognises the column names (``gamma``,
# ``storage_modulus``, ``loss_modulus``; ``G'``, ``G''`` and the usual
# rheometer headings work too) and the units comment, and returns a
# :class:`~vep_exact.Sweep` with the strain as an absolute number (not %) and
# the moduli in Pa.
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import vep_exact
from vep_exact import compare_yield_functions, fit_sweep, read_laos, read_sweep, recipe
from vep_exact.creep import creep
from vep_exact.waveform import fft_harmonics, waveform

SWEEP_FILE = Path(vep_exact.__file__).resolve().parent.parent / "examples" / "sweep.csv"
sweep = read_sweep(SWEEP_FILE)
print(f"{len(sweep)} points, gamma from {sweep.gamma.min():g} to {sweep.gamma.max():g}")

fig, ax = plt.subplots(figsize=(5.5, 4), layout="constrained")
ax.loglog(sweep.gamma, sweep.Gp, "o", mfc="none", label="$G'$")
ax.loglog(sweep.gamma, sweep.Gpp, "^", mfc="none", label="$G''$")
ax.set(xlabel=r"strain amplitude $\gamma$", ylabel="moduli (Pa)",
       title="the measured sweep")
ax.legend()

# %%
# 2. The paper's recipe: parameters read off the curves
# -----------------------------------------------------
# The low-amplitude plateau of :math:`G'` is :math:`\mu`, the low-amplitude
# :math:`G''/\omega` is :math:`\eta`, and the plateau meets the
# large-amplitude power law :math:`G' \propto \gamma^{-3/2}` at
# :math:`\gamma_c = C^{2/3} U_Y`.  :func:`~vep_exact.recipe` does this with the
# corrected coefficient :math:`C` of the chosen yield function (the paper
# prints :math:`4/\pi` for the abrupt one; see the errata).  The numbers are
# close, and a fit starts from them.
start = recipe(sweep, yield_function="power", n=2)
print(f"recipe: mu = {start.mu:.1f} Pa, eta = {start.eta:.2f} Pa s, "
      f"U_Y = {start.U_Y:.4f}")
print(f"crossing of the plateau and the power law: gamma_c = {start.crossing:.4f}")

# %%
# 3. Least-squares fit of the exact moduli
# ----------------------------------------
# :func:`~vep_exact.fit_sweep` fits the exact :math:`G'`, :math:`G''` of the
# model to the data (log residuals, :math:`G'` and :math:`G''` together).
# Which yield function?  :func:`~vep_exact.compare_yield_functions` fits each
# family and ranks them by the Akaike information criterion; here the
# power law :math:`h = (U/U_Y)^n` wins, and its fit with :math:`n` free
# recovers the parameters the sweep was made with.
ranked = compare_yield_functions(sweep, kinds=["heaviside", "linear", "power"])
for r in ranked:
    print(f"{r['kind']:>9}: AIC = {r['aic']:8.1f}, "
          f"Akaike weight {r['akaike_weight']:.3f}")
fit = fit_sweep(sweep, yield_function="power")
print(fit.summary())

fig = fit.plot()
fig.axes[0].set_title("data and the fitted exact moduli")

# %%
# The residuals are at the level of the six-digit rounding of the file:
print(f"largest |log(model/data)|: {np.abs(fit.residuals).max():.1e}")

# %%
# 4. Predicted creep
# ------------------
# The fitted :class:`~vep_exact.Material` predicts every other scene.  Under a
# constant stress :math:`\sigma` below the yield stress :math:`\mu U_Y` the
# material creeps and stops; above it, it flows at the rate
# :math:`(\sigma - \mu U_Y)/\eta` once the elastic strain has reached
# :math:`U_Y` (:func:`vep_exact.creep.creep`, paper Fig. 2).  The time scale
# is :math:`\lambda = \eta/\mu`, here about 18 ms.
material = fit.material()
mu, eta, U_Y = fit.params["mu"], fit.params["eta"], fit.params["U_Y"]
sigma_Y = mu * U_Y
t = np.linspace(0.0, 0.2, 400)            # s
fig, (ax_s, ax_r) = plt.subplots(1, 2, figsize=(8.5, 3.4), layout="constrained")
for i, ratio in enumerate((0.5, 0.9, 1.1, 1.5)):
    res = creep(material, ratio * sigma_Y, t)
    ls = "-" if ratio < 1 else "--"
    ax_s.plot(t, res.strain, f"C{i}", ls=ls, label=rf"$\sigma = {ratio}\,\mu U_Y$")
    ax_r.plot(t, res.strain_rate, f"C{i}", ls=ls)
ax_s.set(xlabel="time (s)", ylabel=r"strain $\varepsilon$",
         title="creep of the fitted material")
ax_r.set(xlabel="time (s)", ylabel=r"strain rate $\dot\varepsilon$ (1/s)")
ax_s.legend(fontsize=8)

# %%
# Far above yield the rate is the viscous flow of the excess stress:
res = creep(material, 1.5 * sigma_Y, [0.2])
print(f"rate at t = 0.2 s: {res.strain_rate[0]:.4f} 1/s")
print(f"(sigma - mu U_Y)/eta = {0.5 * sigma_Y / eta:.4f} 1/s")

# %%
# 5. A LAOS waveform for another tool
# -----------------------------------
# At an amplitude past yield the stress is no longer a sine.
# :func:`vep_exact.waveform.waveform` samples the exact periodic stress as a
# rheometer would (here 256 points per cycle) and attaches the exact
# harmonics; :meth:`~vep_exact.Waveform.write` writes it as CSV or in the
# ``.laos`` format of RepTate's LAOS application, so that an FFT, Chebyshev
# or SPP analysis can be checked against exact numbers.
wave = waveform(material, gamma=0.2, omega=1.0, points_per_cycle=256)
out_dir = tempfile.mkdtemp()
laos_file = os.path.join(out_dir, "fitted_material.laos")
wave.write(laos_file, format="laos")
with open(laos_file, encoding="utf-8") as fh:
    head = [next(fh).rstrip("\n") for _ in range(5)]
for line in head:                          # the first lines, cut at 88 characters
    print(line if len(line) <= 88 else line[:85] + "...")

# %%
# The file read back (:func:`~vep_exact.read_laos`) and analysed by a plain
# FFT (:func:`~vep_exact.fft_harmonics`) gives the exact first harmonic, the
# check another tool's output should pass:
params, t_s, strain, stress = read_laos(laos_file)
k, Gp_k, Gpp_k = fft_harmonics(t_s, stress, params["omega"], params["gamma"], n_max=5)
print(f"G'  exact {wave.storage:.4f} Pa, FFT of the file {Gp_k[0]:.4f} Pa")
print(f"G'' exact {wave.loss:.4f} Pa, FFT of the file {Gpp_k[0]:.4f} Pa")
third = np.hypot(Gp_k[1], Gpp_k[1]) / np.hypot(Gp_k[0], Gpp_k[0])
print(f"relative third harmonic |G*_3|/|G*_1| = {third:.4f}")

fig, (ax_t, ax_l) = plt.subplots(1, 2, figsize=(8.5, 3.4), layout="constrained")
ax_t.plot(t_s, stress, "C0")
ax_t.plot(t_s, wave.storage * strain, "C1:",
          label=r"$G'\varepsilon$ (first harmonic, elastic part)")
ax_t.set(xlabel="time (s)", ylabel=r"stress $\sigma$ (Pa)",
         title=r"exact waveform, $\gamma = 0.2$")
ax_t.legend(fontsize=8)
ax_l.plot(strain, stress, "C0")
ax_l.set(xlabel=r"strain $\varepsilon$", ylabel=r"stress $\sigma$ (Pa)",
         title="elastic Lissajous curve")
