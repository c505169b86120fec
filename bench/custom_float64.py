"""Time of the custom yield function's float64 path: a strain leg of 64 points, and the loading strain.

Run: PYTHONPATH=. python3 bench/custom_float64.py   (a benchmark, not a test: the machine decides)
"""

import time

import numpy as np

from vep_exact import CustomYield, leg

for formula in ("Min(1, (Abs(U)/0.3)**2)", "Min(1, Abs(U)/1e-100)", "Min(1, Abs(U)/1e5)"):
    t0 = time.perf_counter()
    yf = CustomYield(formula)
    t1 = time.perf_counter()
    eps = np.linspace(0.01, 3, 64) * yf.U_Y
    U = leg(yf, 0.0, eps)
    t2 = time.perf_counter()
    s = yf.loading_strain(0.0, U[::8] * 0.999)
    t3 = time.perf_counter()
    print(f"{formula:28s} construct {t1 - t0:6.2f} s   leg x64 {t2 - t1:6.2f} s   loading_strain x8 {t3 - t2:6.2f} s")
