"""Seconds per amplitude of the certified moduli of the power law h = (U/U_Y)^n (vep_exact.certify_power).

    python bench/bench_certify_power.py [--dps 30 100] [--n 0.1 0.5 2.5 3 8]

For each n and dps, one row: the CPU seconds (time.process_time, insensitive to other processes on a shared
machine; the wall seconds beside them) of ``moduli(..., certify=True)`` at gamma/U_Y in {1e-6, 1e-3, 3, 1e4,
1e8} (U_Y = "0.05"), in that order in one process (the first amplitude of each (n, dps) pays for the series
coefficients cached per precision), and the widest relative enclosure of G', G'' and U_m.  Prints the load
average it ran under.
"""

from __future__ import annotations

import argparse
import os
import time
from decimal import Decimal

import mpmath

from vep_exact import Material, PowerLaw
from vep_exact.cycle_moduli import moduli

UY = "0.05"
RATIOS = ["1e-6", "1e-3", "3", "1e4", "1e8"]


def rel_width(enc):
    with mpmath.workdps(250):
        lo, hi = mpmath.mpf(enc[0]), mpmath.mpf(enc[1])
        return float((hi - lo) / max(abs(lo), abs(hi)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dps", type=int, nargs="+", default=[30, 100])
    ap.add_argument("--n", nargs="+", default=["0.1", "0.5", "2.5", "3", "8"])
    args = ap.parse_args(argv)
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    head = " | ".join(f"{r:>13}" for r in RATIOS)
    print(f"| dps | n    | {head} | widest rel. width |")
    print("|" + "---|" * (len(RATIOS) + 3))
    for dps in args.dps:
        for n in args.n:
            m = Material("1", "0", PowerLaw(UY, n))
            cells, widest = [], 0.0
            for r in RATIOS:
                g = str(Decimal(r) * Decimal(UY))
                t0, w0 = time.process_time(), time.perf_counter()
                c = moduli(m, g, dps=dps, certify=True)
                cpu, wall = time.process_time() - t0, time.perf_counter() - w0
                encs = (c.storage_enclosure, c.loss_enclosure, c.U_m_enclosure)
                widest = max([widest] + [rel_width(e) for e in encs])
                cells.append(f"{cpu:5.3f} ({wall:5.3f})")
            print(f"| {dps:3d} | {n:4s} | " + " | ".join(cells) + f" | {widest:.1e} |", flush=True)
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
