"""The mp route of the stress oscillation for every smooth built-in family against the 22-digit reference.

The reference (tests/data/stress_oscillation_reference.json, written by
tests/stress_oscillation_reference.py) is mpmath's Taylor-series ODE solver in U, not the
library's collocation in log(U_Y - |U|); at 30 digits the library must agree with it to 1e-20
(the reference carries 22 digits) in U0, J', J'', the strain offset and the sampled U, strain
rate and strain.  Then the route against itself at 40 digits (to 1e-28).
"""

import json
from pathlib import Path

import pytest

from vep_exact import Linear, Material, PowerLaw, Sin2
from vep_exact.stress_history import stress_oscillation

HERE = Path(__file__).resolve().parent
DATA = json.loads((HERE / "data" / "stress_oscillation_reference.json").read_text())
FAMILIES = {"linear": lambda: Linear(1, "0.5"), "power1": lambda: PowerLaw(1, 1),
            "power2": lambda: PowerLaw(1, 2), "power1.5": lambda: PowerLaw(1, "1.5"),
            "sin2": lambda: Sin2(1)}
# one case per family, plastic over much of the cycle (sigma0 = 3 mu U_Y), at omega lambda = 1
CASES = [f"{name} 3 1" for name in FAMILIES]


@pytest.mark.parametrize("key", CASES)
def test_mp_route_within_1e20_of_the_reference(key):
    name, s0, w = key.split()
    ref = DATA[key]
    r = stress_oscillation(Material(1, 1, FAMILIES[name]()), s0, w, dps=30)
    M = r.ctx.mp
    tol = M.mpf(10) ** -20
    for got, k in ((r.J1, "J1"), (r.J2, "J2"), (r.U0, "U0"), (r.strain_offset, "strain_offset")):
        assert abs(got - M.mpf(ref[k])) < tol * abs(M.mpf(ref[k])), k
    t = [M.mpf(row[0]) for row in ref["samples"]]
    U, R, E = r.evaluate(t)
    scale = [max(abs(M.mpf(row[c])) for row in ref["samples"]) for c in (1, 2, 3)]
    for k, row in enumerate(ref["samples"]):
        for got, c in ((U[k], 1), (R[k], 2), (E[k], 3)):
            assert abs(got - M.mpf(row[c])) < tol * scale[c - 1], (k, c)


@pytest.mark.parametrize("name, s0, w", [("power1.5", "10", "1"), ("sin2", "1.2", "10")])
def test_mp_route_at_30_digits_against_40(name, s0, w):
    a = stress_oscillation(Material(1, 1, FAMILIES[name]()), s0, w, dps=30)
    b = stress_oscillation(Material(1, 1, FAMILIES[name]()), s0, w, dps=40)
    M = b.ctx.mp
    for x, y in ((a.J1, b.J1), (a.J2, b.J2), (a.U0, b.U0), (a.strain_offset, b.strain_offset)):
        assert abs(M.mpf(x) - y) < M.mpf(10) ** -28 * abs(y)



def test_mp_harmonics_against_gauss_panels_and_an_fft():
    """PowerLaw n = 1.5 (pieces substituted t = t0 + x^2): the harmonics by the collocation steps
    against Gauss-Legendre panels of the evaluated strain (1e-26) and against a float64 FFT of
    2048 samples of the strain over a period (1e-10: the FFT of a strain with jumps in its second
    derivative converges like N^-3)."""
    import numpy as np

    from vep_exact.families.gauss_collocation import SaturationPiece
    from vep_exact.stress_laos import stress_harmonics

    r = stress_oscillation(Material(1, 1, PowerLaw(1, "1.5")), "3", "1", dps=30)
    M = r.ctx.mp
    pieces = [seg.evaluate for seg in r._pieces[0] if isinstance(seg.evaluate, SaturationPiece)]
    assert pieces and all(p._sub for p in pieces)
    for p in pieces:
        for n in (3, 5):
            a, b = p.harmonic(n), p.harmonic(n, carried=False)
            for x, y in zip(a, b):
                assert abs(x - y) < M.mpf(10) ** -26 * (abs(y) + 1)
    h = stress_harmonics(r, nmax=5)
    assert h.J1_error < M.mpf(10) ** -25 and h.J2_error < M.mpf(10) ** -25
    N = 2048
    _, _, E = r.evaluate([M.mpf(k) * 2 * M.pi / N for k in range(N)])
    F = np.fft.rfft(np.array([float(x) for x in E])) / N
    for i, n in enumerate((1, 3, 5)):
        # strain = sigma0 sum_n (J'_n sin(n t) - J''_n cos(n t)) + const
        assert abs(-2 * F[n].imag / 3 - float(h.storage[i])) < 1e-10
        assert abs(-2 * F[n].real / 3 - float(h.loss[i])) < 1e-10
