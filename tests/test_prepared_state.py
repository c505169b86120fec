"""Cycles from a prepared state U0 (the elastic strain at t = 0, eps = 0), against the scipy ODE reference
integrated from that U0 (vep_exact.reference)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw
from vep_exact.cycle import periodic_cycle, transient_cycles
from vep_exact.cycle_moduli import moduli
from vep_exact.errors import InvalidParameter
from vep_exact.laos import harmonics
from vep_exact.reference.strain import strain_history_reference
from vep_exact.waveform import waveform


def reference_from(mat, g, om, U0, cycles, points=64):
    T = 2 * math.pi / om
    te = np.linspace((cycles - 1) * T, cycles * T, points, endpoint=False)
    r = strain_history_reference(mat, T * np.arange(cycles + 1), lambda t: g * math.sin(om * t),
                                 lambda t: g * om * math.cos(om * t), U0=U0, rtol=1e-11, t_eval=te)
    return te, np.asarray(r.U, dtype=float), np.asarray(r.stress, dtype=float)


@pytest.mark.parametrize("U0, mean", [(0.2, 0.1), (-0.2, -0.1), (0.05, 0.05), (0.0, 0.0)])
def test_heaviside_below_threshold_cycles_around_the_prepared_mean(U0, mean):
    """From U0 = U_Y an abrupt material cycles elastically around mu (U_Y - gamma), reached exactly."""
    mat = Material(100.0, 0.7, Heaviside(0.2))
    c = periodic_cycle(mat, 0.1, omega=1.3, U0=U0)
    assert c.approach == "exact" and abs(float(c.U_mean) - mean) < 1e-15
    assert abs(float(c.mean_stress) - 100 * mean) < 1e-12
    te, U, s = reference_from(mat, 0.1, 1.3, U0, 2)
    _, _, Uc, sc = c.sample(te)
    assert np.max(np.abs(Uc - U)) < 1e-8 and np.max(np.abs(sc - s)) < 1e-6
    assert abs(np.mean(sc) - float(c.mean_stress)) < 1e-9             # the samples' mean is the cycle's


def test_linear_below_threshold_relaxes_only_algebraically():
    """Linear(1, 0.5) at gamma = 0.3 from U0 = 0.4: the top of the cycle tends to U_y like 1/k."""
    mat = Material(1.0, 0.0, Linear(1.0, 0.5))
    c = periodic_cycle(mat, 0.3, U0=0.4)
    assert c.approach == "algebraic" and c.rate is None and abs(float(c.U_mean) - 0.2) < 1e-15
    amps, _ = transient_cycles(mat, 0.3, 400, U0=0.4)
    tops = np.array([float(a) for a in amps[::2]])
    excess = tops - 0.5
    k = np.arange(1, len(tops) + 1)
    assert np.all(np.diff(excess) < 0) and excess[-1] > 0
    ratio = excess[-1] * k[-1] / (excess[len(k) // 2] * k[len(k) // 2])
    assert abs(ratio - 1) < 0.05             # k * excess -> const: algebraic, not geometric
    # the turning points against the ODE reference from U0 over the first cycles
    te = np.array([math.pi / 2 + m * math.pi for m in range(6)])
    r = strain_history_reference(mat, 2 * math.pi * np.arange(4), lambda t: 0.3 * math.sin(t),
                                 lambda t: 0.3 * math.cos(t), U0=0.4, rtol=1e-11, t_eval=te)
    assert np.max(np.abs(np.abs(np.asarray(r.U, dtype=float)) - np.array([float(a) for a in amps[:6]]))) < 1e-8


def test_above_threshold_the_cycle_forgets_the_preparation_geometrically():
    """PowerLaw (U_y = 0): from U0 = 0.15 the reference converges to the cycle from rest."""
    mat = Material(2.0, 0.3, PowerLaw(0.2, 2))
    c = periodic_cycle(mat, 0.5, U0=0.15)
    assert c.approach == "geometric" and float(c.U_mean) == 0.0 and -1 < float(c.rate) < 0
    te, U, s = reference_from(mat, 0.5, 1.0, 0.15, 12)
    _, _, Uc, sc = c.sample(te)
    assert np.max(np.abs(Uc - U)) < 1e-7


def test_prepared_state_on_moduli_harmonics_waveform():
    mat = Material(100.0, 0.0, Heaviside(0.2))
    r = moduli(mat, [0.1, 0.5], U0=0.2)
    assert list(r.approach) == ["exact", "exact"]
    np.testing.assert_allclose(np.asarray(r.mean_stress, dtype=float), [10.0, 0.0], atol=1e-12)
    assert float(r.storage[0]) == 100.0                               # the limit cycle is elastic
    h = harmonics(mat, 0.1, U0=0.2)
    assert abs(h.storage[0] - 100.0) < 1e-10 and abs(h.loss[0]) < 1e-10 and h.T == 0.0
    w = waveform(mat, 0.1, U0=0.2, points_per_cycle=64)
    assert abs(np.mean(w.stress) - 10.0) < 1e-12 and "prepared state: U0=0.2" in w.laos_text()
    with pytest.raises(InvalidParameter, match="U0"):
        periodic_cycle(mat, 0.1, U0=0.3)
    with pytest.raises(InvalidParameter, match="U0"):
        periodic_cycle(Material(1, 0, Linear(1.0, 0.5)), 0.1, U0=1.0)


def test_cli_cycle_U0_json_samples_carry_the_mean_stress(capsys):
    import json

    from vep_exact.cli import main

    assert main(["cycle", "--yield", "heaviside", "--U_Y", "0.2", "--mu", "100", "--gamma", "0.1", "--U0", "0.2",
                 "--points", "16", "--json"]) == 0
    recs = json.loads(capsys.readouterr().out)
    assert abs(np.mean([r["stress"] for r in recs]) - 10.0) < 1e-12
    assert main(["moduli", "--yield", "linear", "--U_Y", "1", "--U_y", "0.5", "--gamma", "0.3", "--U0", "0.4",
                 "--json"]) == 0
    rec = json.loads(capsys.readouterr().out)[0]
    assert rec["approach"] == "algebraic" and abs(rec["mean_stress"] - 0.2) < 1e-15
