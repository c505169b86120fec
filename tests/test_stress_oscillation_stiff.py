"""A stress oscillation far below saturation with a short relaxation time: the collocation ends.

Power law n = 2, mu = 300, eta = 5/3 (lambda = 1/180 s), sigma0 = 14 Pa at omega = 3 rad/s: U stays
below U_Y/6 and follows the stress closely, so each loading piece starts with a strain increment below
rounding.  The step control measured that increment's error relative to itself and shrank the step
without end; it now measures it against the strain scale of the load.  Checked against the 30-digit
path and against the scipy ODE reference (an independent route).
"""

import numpy as np
import pytest

from vep_exact import Material, PowerLaw
from vep_exact.stress_history import stress_oscillation


def test_small_lambda_far_below_saturation_is_solved_and_agrees_with_30_digits():
    m64 = Material(300.0, 5 / 3, PowerLaw(0.3, 2))
    r = stress_oscillation(m64, 14.0, 3.0)
    mp = stress_oscillation(Material("300", "1.666666666666666666666666666666666667", PowerLaw("0.3", 2)),
                            "14", "3", dps=30)
    assert float(r.J1) == pytest.approx(float(mp.J1), rel=1e-12)
    assert float(r.J2) == pytest.approx(float(mp.J2), rel=1e-10)
    t = np.linspace(0.0, 2 * np.pi / 3, 9)
    U64, _, e64 = r.evaluate(t)
    Ump, _, emp = mp.evaluate([str(x) for x in t])
    np.testing.assert_allclose(U64, [float(x) for x in Ump], rtol=1e-12, atol=1e-16)
    np.testing.assert_allclose(e64, [float(x) for x in emp], rtol=1e-11, atol=1e-15)


def test_small_lambda_against_the_ode_reference():
    """From the periodic state at t = 0, scipy's ODE integration over one period stays on the cycle."""
    from vep_exact.reference.stress import stress_history_reference

    m64 = Material(300.0, 5 / 3, PowerLaw(0.3, 2))
    r = stress_oscillation(m64, 14.0, 3.0)
    T = 2 * np.pi / 3
    t = np.linspace(0.0, T, 13)
    U, _, strain = r.evaluate(t)
    ref = stress_history_reference(m64, [0.0, T], lambda x: 14.0 * np.sin(3.0 * x), U0=float(U[0]),
                                   method="LSODA", rtol=1e-12, atol=1e-15, t_eval=t)
    np.testing.assert_allclose(ref.U, U, rtol=0, atol=1e-9 * np.max(np.abs(U)))
    np.testing.assert_allclose(ref.strain, strain - strain[0], rtol=0, atol=1e-9 * np.ptp(strain))
