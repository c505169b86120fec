"""The float64 and mp stress oscillation against an independent mpmath ODE solution (22 digits).

tests/stress_oscillation_reference.py integrates lambda U' = (s - U)(1 - h(U)) in U itself with
mpmath's Taylor-series solver (another variable, another method than the library's collocation in
log(U_Y - |U|)); its values over sigma0/(mu U_Y) x omega lambda x family are stored in
tests/data/stress_oscillation_reference.json (the script regenerates them; one case is re-run here).
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.stress_history import stress_oscillation

HERE = Path(__file__).resolve().parent
DATA = json.loads((HERE / "data" / "stress_oscillation_reference.json").read_text())
FAMILIES = {"linear": Linear(1.0, 0.5), "power1": PowerLaw(1, 1), "power2": PowerLaw(1, 2),
            "power1.5": PowerLaw(1, 1.5), "sin2": Sin2(1.0)}


def _rel(a, b):
    return abs(float(a) - float(b)) / abs(float(b))


@pytest.mark.parametrize("key", sorted(DATA))
def test_float64_compliances_and_samples_within_1e13_of_the_reference(key):
    name, s0, w = key.split()
    ref = DATA[key]
    r = stress_oscillation(Material(1.0, 1.0, FAMILIES[name]), float(s0), float(w))
    assert _rel(r.J1, ref["J1"]) < 1e-13
    assert _rel(r.J2, ref["J2"]) < 1e-13
    assert abs(float(r.U0) - float(ref["U0"])) < 1e-13 * max(abs(float(ref["U0"])), 1e-3)
    assert abs(float(r.strain_offset) - float(ref["strain_offset"])) < 1e-13 * abs(float(ref["strain_offset"]))
    S = np.array([[float(x) for x in row] for row in ref["samples"]])
    U, R, E = r.evaluate(S[:, 0])
    # relative to the largest sample of each quantity (U and the rate pass through 0 within a cycle)
    for got, col in ((U, 1), (R, 2), (E, 3)):
        assert np.max(np.abs(np.asarray(got, float) - S[:, col])) < 1e-13 * np.max(np.abs(S[:, col]))


def test_reference_covers_every_smooth_family():
    assert {k.split()[0] for k in DATA} == set(FAMILIES)
    assert len(DATA) == 60          # 5 families x sigma0 in {0.5, 1.2, 3, 10} x omega in {0.1, 1, 10}


def test_reference_script_reproduces_a_stored_case():
    sys.path.insert(0, str(HERE))
    import stress_oscillation_reference as ref_mod

    r = stress_oscillation(Material(1.0, 1.0, Linear(1.0, 0.5)), 3.0, 10.0)
    v = ref_mod.reference_values("linear", "3", "10", r.U0)
    assert v["J1"][:18] == DATA["linear 3 10"]["J1"][:18]
    assert v["J2"][:18] == DATA["linear 3 10"]["J2"][:18]


@pytest.mark.parametrize("yf", list(FAMILIES.values()) + [Heaviside(1.0)], ids=lambda y: repr(y))
@pytest.mark.parametrize("s0, w", [(1.2, 0.1), (3.0, 0.1), (10.0, 0.1), (10.0, 1.0), (10.0, 10.0)])
def test_elastic_strain_never_exceeds_saturation(yf, s0, w):
    r = stress_oscillation(Material(1.0, 1.0, yf), s0, w)
    T = 2 * math.pi / w
    U, _, _ = r.evaluate(np.linspace(0.0, T, 3001))
    assert np.max(np.abs(U)) <= 1.0


def test_linear_at_a_long_plastic_piece_stays_at_or_below_U_Y():
    # this time once read 1.0000000024577593 (dense output of a long ODE step)
    r = stress_oscillation(Material(1.0, 1.0, Linear(1.0, 0.5)), 3.0, 0.1)
    T = 2 * math.pi / 0.1
    U, _, _ = r.evaluate(np.array([0.3495 * T, 0.3495 * T + T / 2]))
    assert U[0] <= 1.0 and U[1] >= -1.0
    assert 1.0 - U[0] < 1e-100          # deep in saturation, where U_Y - U ~ exp(-z) is not lost


@pytest.mark.parametrize("yf", list(FAMILIES.values()) + [Heaviside(1.0)], ids=lambda y: repr(y))
@pytest.mark.parametrize("s0, w", [(0.5, 1.0), (3.0, 0.1), (10.0, 0.1), (1.2, 10.0)])
def test_switches_list_regime_changes_only(yf, s0, w):
    r = stress_oscillation(Material(1.0, 1.0, yf), s0, w)
    times = [float(t) for t, _ in r.switches]
    kinds = [k for _, k in r.switches]
    assert times[0] == 0.0
    assert all(b > a for a, b in zip(times, times[1:]))
    assert all(a != b for a, b in zip(kinds, kinds[1:]))


def test_one_ulp_of_omega_moves_J1_by_rounding_only():
    m = Material(1.0, 1.0, PowerLaw(1, 2))
    a = stress_oscillation(m, 10.0, 0.1)
    b = stress_oscillation(m, 10.0, np.nextafter(0.1, 1.0))
    assert _rel(a.J1, b.J1) < 2e-14


def test_mp_route_for_a_non_integer_power_law_to_20_digits():
    ref = DATA.get("power1.5 1.2 10")
    if ref is None:        # the stored grid is generated family by family; fall back on a live reference
        sys.path.insert(0, str(HERE))
        import stress_oscillation_reference as ref_mod
        g = stress_oscillation(Material(1.0, 1.0, PowerLaw(1, 1.5)), 1.2, 10.0).U0
        ref = ref_mod.reference_values("power1.5", "1.2", "10", g)
    r = stress_oscillation(Material(1, 1, PowerLaw(1, "1.5")), "1.2", "10", dps=30)
    M = r.ctx.mp
    assert abs(r.J1 - M.mpf(ref["J1"])) < M.mpf(10) ** -20 * abs(r.J1)
    assert abs(r.J2 - M.mpf(ref["J2"])) < M.mpf(10) ** -20 * abs(r.J2)


def test_mp_route_at_a_long_plastic_piece_to_20_digits():
    ref = DATA["linear 3 0.1"]
    r = stress_oscillation(Material(1, 1, Linear(1, "0.5")), "3", "0.1", dps=30)
    M = r.ctx.mp
    for got, key in ((r.J1, "J1"), (r.J2, "J2"), (r.U0, "U0"), (r.strain_offset, "strain_offset")):
        assert abs(got - M.mpf(ref[key])) < M.mpf(10) ** -20 * abs(M.mpf(ref[key]))
    t = [M.mpf(row[0]) for row in ref["samples"]]
    U, R, E = r.evaluate(t)
    for k, row in enumerate(ref["samples"]):
        assert abs(U[k] - M.mpf(row[1])) < M.mpf(10) ** -20
        assert abs(E[k] - M.mpf(row[3])) < M.mpf(10) ** -20 * 20


def test_a_user_formula_takes_the_same_route_in_both_contexts():
    from vep_exact.families.custom import CustomYield

    yf = CustomYield("Min(1, (U/0.8)**2)")          # the quadratic power law with U_Y = 0.8
    ref = stress_oscillation(Material(1, 1, PowerLaw("0.8", 2)), 3, 1, dps=20)
    a = stress_oscillation(Material(1.0, 1.0, yf), 3.0, 1.0)
    b = stress_oscillation(Material(1, 1, yf), 3, 1, dps=20)
    assert _rel(a.J1, ref.J1) < 1e-13 and _rel(a.J2, ref.J2) < 1e-13
    assert abs(b.J1 - ref.J1) < 1e-18 * abs(ref.J1) and abs(b.J2 - ref.J2) < 1e-18 * abs(ref.J2)
