"""Imposed shear along monotone legs: unloading, reversal, start-up, flow curve."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from vep_exact import (FLOAT64, Heaviside, InvalidParameter, Linear, Material, PowerLaw, Sin2, elastic_strain,
                       flow_curve, imposed_shear, leg, mp, startup)

MP50 = mp(50)


def test_unloading_is_elastic_until_zero_then_loads_the_other_way():
    yf = PowerLaw(1.0, 2)
    # from U0 = 0.8, a leg of -0.5 unloads elastically
    assert float(leg(yf, 0.8, -0.5)) == pytest.approx(0.3, abs=1e-16)
    # a leg of -3: elastic to 0 (0.8 of strain), then loading downwards from rest over 2.2
    assert float(leg(yf, 0.8, -3.0)) == pytest.approx(-np.tanh(2.2), rel=1e-15)


def test_symmetry_of_directions():
    for yf in [Heaviside(0.3), Linear(1.0, 0.4), PowerLaw(1.0, 3.3), Sin2(0.7)]:
        d = np.array([0.01, 0.2, 1.0, 5.0])
        np.testing.assert_allclose(leg(yf, -0.1, -d), -leg(yf, 0.1, d), rtol=1e-15)


def test_heaviside_from_rest_and_above():
    yf = Heaviside(0.2)
    np.testing.assert_array_equal(elastic_strain(yf, [0.1, 0.2, 0.5, -0.5]), [0.1, 0.2, 0.2, -0.2])
    # a state prepared above U_Y stays there under loading (h = 1) and unloads elastically
    assert float(leg(yf, 0.5, 1.0)) == 0.5
    assert float(leg(yf, 0.5, -0.1)) == pytest.approx(0.4)


def test_power_law_relaxes_from_above():
    """h > 1 above U_Y: U tends back to U_Y (paper, 'whether from below or from above')."""
    yf = PowerLaw(1.0, 2)
    u = leg(yf, 2.0, np.array([0.1, 1.0, 40.0]))
    x0, t = 2.0, np.tanh(np.array([0.1, 1.0, 40.0]))
    np.testing.assert_allclose(u, (t + x0) / (1 + t * x0), rtol=1e-15)
    assert np.all(np.diff(u) < 0) and u[-1] == pytest.approx(1.0, rel=1e-15)


def test_imposed_shear_stress():
    m = Material(100.0, 15.0, Linear(0.2, 0.1))
    res = imposed_shear(m, [0.05, -0.05, 1.0], rate=0.5)
    np.testing.assert_allclose(res.stress, 100.0 * res.U + 15.0 * 0.5 * np.array([1, -1, 1]), rtol=1e-15)
    assert res.records()[0].keys() == {"strain", "U", "stress"}


def test_startup_and_flow_curve():
    m = Material(2.0, 3.0, PowerLaw(0.5, 2))
    U, s = startup(m, 0.1, [0.0, 1.0, 100.0])
    np.testing.assert_allclose(U, 0.5 * np.tanh(np.array([0.0, 0.1, 10.0]) / 0.5), rtol=1e-15)
    np.testing.assert_allclose(s, 2.0 * U + 3.0 * 0.1, rtol=1e-15)
    # the long-time start-up stress is the flow curve
    assert float(s[-1]) == pytest.approx(float(flow_curve(m, 0.1)[0]), rel=1e-15)
    np.testing.assert_allclose(flow_curve(m, [-1.0, 0.0, 2.0]), [-1.0 - 3.0, 0.0, 1.0 + 6.0])


def test_mp_inputs_read_exactly():
    yf = Heaviside("0.1")
    u = leg(yf, "0", MP50.convert(["0.05", "0.3"]), MP50)
    assert u[0] == MP50.mpf("0.05") and u[1] == MP50.mpf("0.1")


@pytest.mark.parametrize("call, match", [
    (lambda: leg(Heaviside(1.0), float("nan"), 1.0), "U0"),
    (lambda: leg(Heaviside(1.0), 0.0, [1.0, float("inf")]), "increment"),
    (lambda: leg(Heaviside(1.0), 0.0, "abc"), "increment"),
    (lambda: leg("heaviside", 0.0, 1.0), "Material or a YieldFunction"),
    (lambda: imposed_shear(Heaviside(1.0), [1.0]), "Material"),
    (lambda: imposed_shear(Material(1, 0, Heaviside(1.0)), [1.0], rate=-1), "rate"),
    (lambda: startup(Material(1, 0, Heaviside(1.0)), 1.0, [-1.0]), "times"),
    (lambda: Material(0, 1, Heaviside(1.0)), "mu"),
    (lambda: Material(1, -1, Heaviside(1.0)), "eta"),
    (lambda: Material(1, float("nan"), Heaviside(1.0)), "eta"),
    (lambda: Material(1, 1, "heaviside"), "yield_function"),
    (lambda: leg(Heaviside(1.0), 0.0, 1.0, dps=5), "dps"),
    (lambda: leg(Heaviside(1.0), 0.0, 1.0, dps=10 ** 6), "dps"),
    (lambda: leg(Heaviside(1.0), 0.0, 1.0, ctx=FLOAT64, dps=20), "ctx or dps"),
])
def test_bad_input(call, match):
    with pytest.raises(InvalidParameter, match=match):
        call()


yfs = st.one_of(
    st.floats(0.01, 5).map(Heaviside),
    st.tuples(st.floats(0.01, 5), st.floats(0, 0.99)).map(lambda p: Linear(p[0], p[0] * p[1])),
    st.tuples(st.floats(0.01, 5), st.floats(0.1, 20)).map(lambda p: PowerLaw(p[0], p[1])),
    st.floats(0.01, 5).map(Sin2),
)


@given(yf=yfs, u0=st.floats(-0.99, 0.99), incs=st.lists(st.floats(-10, 10), min_size=1, max_size=5))
def test_history_stays_within_saturation(yf, u0, incs):
    """Starting below saturation, |U| never exceeds U_Y along any sequence of legs."""
    U = u0 * yf.U_Y
    for inc in incs:
        U = float(leg(yf, U, inc * yf.U_Y))
        assert abs(U) <= yf.U_Y * (1 + 1e-15)


@given(yf=yfs, u0=st.floats(0.0, 0.99), back=st.floats(0, 1))
def test_unloading_leg_is_elastic(yf, u0, back):
    U0 = u0 * yf.U_Y
    d = back * U0
    assert float(leg(yf, U0, -d)) == pytest.approx(U0 - d, abs=1e-15 * yf.U_Y)


@given(yf=yfs, u0=st.floats(-0.99, 0.99), inc=st.floats(-20, 20))
def test_leg_float64_matches_mp(yf, u0, inc):
    a = float(leg(yf, u0 * yf.U_Y, inc * yf.U_Y))
    b = float(leg(yf, MP50.convert(u0 * yf.U_Y), MP50.convert(inc * yf.U_Y), MP50))
    assert abs(a - b) <= 1e-14 * max(abs(b), 1e-300) + 1e-300


def test_mp_initial_state_keeps_its_digits():
    U0 = MP50.mpf(1) / 3
    u = leg(PowerLaw(1.0, 2), U0, MP50.convert("0.25"), MP50)
    t = MP50.mp.tanh(MP50.mpf("0.25"))
    assert abs(u - (t + U0) / (1 + t * U0)) < MP50.mpf(10) ** -48
