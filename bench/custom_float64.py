"""Time of the custom yield function's float64 path: construction, the tables of its loading branch (built on
first float64 use), a strain leg of 64 points, the loading strain, and the moduli at 16 amplitudes.

Run: PYTHONPATH=. python3 bench/custom_float64.py   (a benchmark, not a test: the machine decides)
"""

import time

import numpy as np

from vep_exact import CustomYield, Material, leg, moduli

for formula in ("Min(1, (Abs(U)/0.3)**2)", "Min(1, Abs(U)/1e-100)", "Min(1, Abs(U)/1e5)"):
    t0 = time.perf_counter()
    yf = CustomYield(formula)
    t1 = time.perf_counter()
    if hasattr(yf, "_table"):
        yf._table()
    t2 = time.perf_counter()
    eps = np.linspace(0.01, 3, 64) * yf.U_Y
    U = leg(yf, 0.0, eps)
    t3 = time.perf_counter()
    s = yf.loading_strain(0.0, U[::8] * 0.999)
    t4 = time.perf_counter()
    moduli(Material(1, 0, yf), np.geomspace(0.05, 5, 16) * yf.U_Y)
    t5 = time.perf_counter()
    print(f"{formula:24s} construct {t1 - t0:5.2f} s  tables {t2 - t1:5.2f} s  leg x64 {t3 - t2:6.3f} s  "
          f"loading_strain x8 {t4 - t3:6.3f} s  moduli x16 {t5 - t4:6.2f} s ({(t5 - t4) / 16:.3f} s each)")
