"""User yield functions probed from outside: the float64 route of the tabulated loading branch against the
closed forms of the built-in families (independent routes), deep saturation, abrupt and jumping h."""

from __future__ import annotations

import time

import numpy as np
import pytest

from vep_exact import CustomYield, Heaviside, InvalidParameter, Linear, Material, PowerLaw, Sin2, leg, moduli

PAIRS = [
    ("Min(1, (Abs(U)/0.3)**2)", PowerLaw(U_Y=0.3, n=2)),                                   # h'(U_Y) finite
    ("Piecewise((0, Abs(U) <= 0.2), (Min(1, (Abs(U) - 0.2)/0.5), True))", Linear(U_y=0.2, U_Y=0.7)),  # U_y > 0
    ("Piecewise((sin(pi*Abs(U)/(2*0.4))**2, Abs(U) < 0.4), (1, True))", Sin2(U_Y=0.4)),     # h touches 1
    ("Min(1, (Abs(U)/0.5)**1.5)", PowerLaw(U_Y=0.5, n=1.5)),                               # not analytic at 0
]


@pytest.mark.parametrize("formula, family", PAIRS, ids=["power2", "linear", "sin2", "power1.5"])
def test_custom_float64_moduli_match_the_family_at_30_digits_within_their_estimate(formula, family):
    yf = CustomYield(formula)
    g = np.geomspace(0.05, 1000, 17) * yf.U_Y
    got = moduli(Material(1, 0, yf), g)
    ref = moduli(Material(1, 0, family), g, dps=30)
    e1 = np.abs(got.storage - ref.storage.astype(float))
    e2 = np.abs(got.loss - ref.loss.astype(float))
    assert np.all(e1 <= got.storage_error) and np.all(e2 <= got.loss_error)
    assert np.all(got.error_estimate < 1e-13)


def test_custom_sweep_deep_in_saturation_is_computed_not_refused():
    yf = CustomYield("Min(1, (Abs(U)/0.3)**2)")
    g = np.array([7, 100, 1e4, 1e8]) * yf.U_Y
    got = moduli(Material(1, 0, yf), g)
    ref = moduli(Material(1, 0, PowerLaw(U_Y=0.3, n=2)), g)      # closed form, exact w
    assert np.all(np.abs(got.storage - ref.storage) <= got.storage_error + ref.storage_error)
    assert np.all(np.abs(got.loss - ref.loss) <= got.loss_error + ref.loss_error)


def test_custom_leg_matches_the_closed_form_branch():
    yf = CustomYield("Min(1, (Abs(U)/0.3)**2)")
    eps = np.linspace(0.01, 30, 64) * yf.U_Y
    U = leg(yf, 0.0, eps)
    Uref = leg(PowerLaw(U_Y=0.3, n=2), 0.0, eps)
    assert np.all(np.abs(U - Uref) <= 4e-16 * 0.3)
    # back through the strain where it is well conditioned (U_Y - U > 1e-3 U_Y: U's rounding moves it < 1e-12)
    far = (0.3 - U) > 3e-4
    s = yf.loading_strain(0.0, U[far])
    assert far.sum() >= 5 and np.allclose(s, eps[far], rtol=1e-12, atol=0)


def test_custom_float64_moduli_cost_well_under_a_tenth_of_a_second_per_amplitude():
    yf = CustomYield("Min(1, (Abs(U)/0.3)**2)")
    moduli(Material(1, 0, yf), [0.5])   # tables built once
    t0 = time.perf_counter()
    moduli(Material(1, 0, yf), np.geomspace(0.05, 50, 64))
    assert (time.perf_counter() - t0) / 64 < 0.05   # was 2.4 s per amplitude through 20-digit quadratures


@pytest.mark.parametrize("dps", [None, 40])
def test_custom_step_is_abrupt_and_equals_heaviside(dps):
    yf = CustomYield("Piecewise((0, Abs(U) < 0.1), (1, True))")
    assert yf.abrupt and yf.U_y == yf.U_Y == 0.1
    g = [0.05, 0.2, 1, 10] if dps is None else ["0.05", "0.2", "1", "10"]
    got = moduli(Material(1, 0, yf), g, dps=dps)
    ref = moduli(Material(1, 0, Heaviside(U_Y="0.1" if dps else 0.1)), g, dps=dps)
    tol = 1e-15 if dps is None else 1e-38
    assert all(abs(a - b) <= tol for a, b in zip(got.storage, ref.storage))
    assert all(abs(a - b) <= tol for a, b in zip(got.loss, ref.loss))


def test_a_rise_narrower_than_1e_25_is_a_jump_to_that_accuracy_and_more_digits_are_refused():
    yf = CustomYield("Min(1, Max(0, (Abs(U) - 0.1)/1e-30))")
    assert yf.abrupt
    got = moduli(Material(1, 0, yf), ["0.3"], dps=20)
    ref = moduli(Material(1, 0, Heaviside(U_Y="0.1")), ["0.3"], dps=40)
    assert abs(got.storage[0] - ref.storage[0]) < 1e-20          # the rise is 1e-29 of U_Y wide
    with pytest.raises(InvalidParameter) as exc:
        moduli(Material(1, 0, yf), ["0.3"], dps=40)
    assert "\n" not in str(exc.value) and "dps=40" in str(exc.value)


def test_custom_h_jumping_to_one_refuses_cycles_beyond_its_saturation_strain_in_one_line():
    yf = CustomYield("Piecewise((Abs(U), Abs(U) < 0.5), (1, True))")   # h(U_Y-) = 0.5: loading saturates
    ok = moduli(Material(1, 0, yf), [0.3])                             # below: a normal cycle
    assert np.isfinite(ok.storage).all() and ok.error_estimate[0] < 1e-13
    with pytest.raises(InvalidParameter) as exc:
        moduli(Material(1, 0, yf), [0.3, 5.0])
    msg = str(exc.value)
    assert "\n" not in msg and "finite strain" in msg and "gamma =" in msg


def test_custom_moduli_beyond_the_family_digits_are_refused_up_front():
    from vep_exact.families.custom import MAX_CUSTOM_DPS

    yf = CustomYield("Min(1, (Abs(U)/0.3)**2)")
    t0 = time.perf_counter()
    with pytest.raises(InvalidParameter) as exc:
        moduli(Material(1, 0, yf), ["0.5"], dps=MAX_CUSTOM_DPS + 1000)
    assert time.perf_counter() - t0 < 5 and "\n" not in str(exc.value) and str(MAX_CUSTOM_DPS) in str(exc.value)
