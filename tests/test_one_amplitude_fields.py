"""The one-amplitude path, the chunked sweep and the array path give the same result fields."""
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2, moduli

FAMILIES = [Heaviside(0.2), Linear(0.2, 0.1), PowerLaw(0.2, 2), PowerLaw(0.2, 2.5), Sin2(0.2)]


@pytest.mark.parametrize("yf", FAMILIES, ids=lambda y: repr(y))
@pytest.mark.parametrize("gamma", [0.05, 0.2, 0.3, 3.0, 1e-30])
def test_scalar_saturation_gap_equals_array_path(yf, gamma):
    m = Material(1.0, 0.5, yf)
    one = moduli(m, gamma)
    arr = moduli(m, np.array([gamma, 2 * gamma]))
    assert one.saturation_gap == pytest.approx(arr.saturation_gap[0], rel=1e-13, abs=0)
    if np.isfinite(arr.log_saturation_gap[0]):
        assert one.log_saturation_gap == pytest.approx(arr.log_saturation_gap[0], rel=1e-13)
    else:
        assert one.log_saturation_gap == arr.log_saturation_gap[0]


def test_saturation_gap_against_mpmath_closed_form():
    """Linear: U_Y - U_m from the fixed point by mpmath at 40 digits (an independent route)."""
    import mpmath

    mpmath.mp.dps = 40
    UY, Uy, g = mpmath.mpf("0.2"), mpmath.mpf("0.1"), mpmath.mpf(3)
    # Linear loading from -U_m to U_m over 2 gamma: U_m = U_Y - a exp(-(2 gamma - (U_m + U_y))/a) above U_y
    a = UY - Uy
    Um = mpmath.findroot(lambda u: u - (UY - a * mpmath.exp(-(2 * g - (u + Uy)) / a)), UY)
    gap = UY - Um
    r = moduli(Material(1.0, 0.0, Linear(0.2, 0.1)), 3.0)
    assert float(r.saturation_gap) == pytest.approx(float(gap), rel=1e-12)


def test_executor_with_prepared_state_equals_serial():
    m = Material(1.0, 0.3, Heaviside(0.2))
    g = np.array([0.05, 0.1, 0.15, 0.3])
    serial = moduli(m, g, U0=0.2)
    with ThreadPoolExecutor(2) as ex:
        par = moduli(m, g, U0=0.2, executor=ex, chunk=1)
    assert list(map(float, par.mean_stress)) == list(map(float, serial.mean_stress))
    assert list(par.approach) == list(serial.approach)
    assert list(map(float, par.saturation_gap)) == list(map(float, serial.saturation_gap))
