"""The Couette cell under an oscillating torque: angle harmonics and the apparent moduli.

Checked against scipy's adaptive quadrature of the per-radius compliances, the homogeneous moduli in the
narrow-gap limit, the Kelvin-Voigt closed form below yield, and the order in R2/R1 - 1 of the correction.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from vep_exact import Heaviside, InvalidParameter, Linear, Material
from vep_exact.couette import CouetteCell
from vep_exact.couette_oscillation import couette_correction, couette_oscillation
from vep_exact.stress_history import stress_oscillation
from vep_exact.stress_laos import stress_harmonics

MU, ETA, UY = 2.0, 3.0, 0.5
ABRUPT = Material(MU, ETA, Heaviside(UY))


def test_wide_gap_angle_harmonic_against_adaptive_quadrature():
    cell = CouetteCell(1.0, 1.5, 1.0)
    G0 = 4.0 * 2 * math.pi                                     # inner-wall stress amplitude 4 Pa
    r = couette_oscillation(ABRUPT, cell, G0, 1.0)
    q1 = 1 / (2 * math.pi)
    q2 = q1 / 2.25
    qs = MU * UY * math.sqrt(1 + (ETA / MU) ** 2) / G0       # where a radius starts to yield
    assert q2 < qs < q1
    for attr, name in (("J1", "angle_storage"), ("J2", "angle_loss")):
        f = lambda q: float(getattr(stress_oscillation(ABRUPT, G0 * q, 1.0), attr))     # noqa: E731
        want = G0 / 2 * (quad(f, q2, qs, epsabs=0, epsrel=1e-13)[0] + quad(f, qs, q1, epsabs=0, epsrel=1e-13)[0])
        assert float(getattr(r, name)[0]) == pytest.approx(want, rel=1e-11)
    # the apparent moduli of the inner convention from the angle harmonic: J = K_gamma theta/(K_sigma Gamma0)
    K = 2 * 2.25 / (2.25 - 1)
    J1, J2 = K * r.angle_storage[0] / 4.0, K * r.angle_loss[0] / 4.0
    assert float(r.G1) == pytest.approx(J1 / (J1 ** 2 + J2 ** 2), rel=1e-14)
    assert float(r.homogeneous_G1) == pytest.approx(float(stress_oscillation(ABRUPT, 4.0, 1.0).G1), rel=1e-15)


@pytest.mark.parametrize("material", [ABRUPT, Material(MU, ETA, Linear(UY, 0.25))])
def test_narrow_gap_moduli_equal_homogeneous(material):
    cell = CouetteCell(1.0, 1.0 + 1e-6, 1.0)
    s_app = 3.0
    G0 = s_app / float(cell.stress_constant("representative"))
    r = couette_oscillation(material, cell, G0, 0.7, nmax=3, convention="representative")
    hom = stress_oscillation(material, s_app, 0.7)
    h = stress_harmonics(hom, nmax=3)
    assert float(r.G1) == pytest.approx(float(hom.G1), rel=1e-9)
    assert float(r.G2) == pytest.approx(float(hom.G2), rel=1e-9)
    assert float(r.apparent_storage[1]) == pytest.approx(float(h.storage[1]), rel=1e-8, abs=1e-9 * abs(h.storage[0]))
    assert float(r.apparent_loss[1]) == pytest.approx(float(h.loss[1]), rel=1e-8, abs=1e-9 * abs(h.loss[0]))


def test_kelvin_voigt_below_yield_has_no_correction():
    cell = CouetteCell(0.01, 0.03, 0.02)
    for conv in ("inner", "representative"):
        r = couette_oscillation(ABRUPT, cell, 1e-6, 2.0, convention=conv)   # sigma(R1) = 0.08 Pa
        assert float(r.G1) == pytest.approx(MU, rel=1e-13)
        assert float(r.G2) == pytest.approx(ETA * 2.0, rel=1e-13)


def test_correction_order_in_the_gap():
    """Deviation of the correction from 1: O(delta - 1) for the inner-wall constants, O((delta - 1)^2) for the
    representative ones (halving the gap halves / quarters it)."""
    m = ABRUPT
    dev = {}
    for conv in ("inner", "representative"):
        recs = couette_correction(m, [1.02, 1.01], [4.0], 1.0, convention=conv)
        dev[conv] = [abs(float(x["G1_correction"]) - 1) for x in recs]
    assert dev["inner"][0] / dev["inner"][1] == pytest.approx(2, rel=0.05)
    assert dev["representative"][0] / dev["representative"][1] == pytest.approx(4, rel=0.05)
    assert dev["representative"][1] < 1e-2 * dev["inner"][1]


def test_angle_waveform_first_harmonic():
    cell = CouetteCell(1.0, 1.3, 1.0)
    w = 1.0
    r = couette_oscillation(ABRUPT, cell, 3.5 * 2 * math.pi, w)
    T = 2 * math.pi / w
    t = np.linspace(0, T, 513)[:-1]
    th = np.asarray(r.angle(t), float)
    assert abs(th.mean()) < 1e-12 * np.abs(th).max()                        # centred
    s1 = 2 / len(t) * np.sum(th * np.sin(w * t))
    c1 = -2 / len(t) * np.sum(th * np.cos(w * t))
    assert s1 == pytest.approx(float(r.angle_storage[0]), rel=1e-6)
    assert c1 == pytest.approx(float(r.angle_loss[0]), rel=1e-6)


def test_bad_inputs():
    cell = CouetteCell(1.0, 2.0, 1.0)
    with pytest.raises(InvalidParameter, match="torque0"):
        couette_oscillation(ABRUPT, cell, 0.0, 1.0)
    with pytest.raises(InvalidParameter, match="omega"):
        couette_oscillation(ABRUPT, cell, 1.0, -1.0)
    with pytest.raises(InvalidParameter, match="eta > 0"):
        couette_oscillation(Material(1.0, 0.0, Heaviside(1.0)), cell, 1.0, 1.0)
    with pytest.raises(InvalidParameter, match="ratio"):
        couette_correction(ABRUPT, [1.0], [1.0], 1.0)
    with pytest.raises(InvalidParameter, match="convention"):
        couette_oscillation(ABRUPT, cell, 1.0, 1.0, convention="mean")


def test_mp_path():
    """At 30 digits: the narrow-gap limit (representative convention, the O(gap^2) term ~ 5e-13 left) and the
    float64 result of a moderate gap to float64 accuracy."""
    import mpmath

    cell = CouetteCell(1, "1.000001", 1)
    s_app = 3
    Ks = cell.stress_constant("representative", ctx=None)
    r = couette_oscillation(ABRUPT, cell, s_app / float(Ks), 0.7, convention="representative", dps=30)
    hom = stress_oscillation(ABRUPT, r.apparent_stress_amplitude, 0.7, dps=30)
    assert isinstance(r.G1, mpmath.mpf) or type(r.G1).__name__ == "mpf"
    assert abs(r.G1 / hom.G1 - 1) < 1e-11 and abs(r.G2 / hom.G2 - 1) < 1e-11
    cell = CouetteCell(1, "1.01", 1)
    G0 = 4 / float(cell.stress_constant())
    mp_ = couette_oscillation(ABRUPT, cell, G0, 0.7, dps=30)
    f64 = couette_oscillation(ABRUPT, cell, G0, 0.7)
    assert float(mp_.G1) == pytest.approx(float(f64.G1), rel=1e-13)
    assert float(mp_.G2) == pytest.approx(float(f64.G2), rel=1e-13)
