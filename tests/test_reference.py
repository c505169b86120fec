"""Tests of the independent numerical reference (vep_exact.reference).

Expected values come from limiting cases derived by hand in the comments
(elementary ODE solutions), from mpmath at 30 digits, from the reference's own
different methods, and, as a cross-check of the exact code, from
vep_exact.shear.leg.  Nothing here is copied from the code's output.
"""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

import vep_exact
from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2, leg
from vep_exact.errors import InvalidParameter, NoConvergence
from vep_exact.reference import (
    METHODS,
    creep_reference,
    moduli_reference,
    oscillation_reference,
    strain_history_reference,
    stress_history_reference,
)

import scipy  # noqa: E402,F401 (a test dependency: fail, never skip)

RTOL = 1e-10


def ramp(rate):
    return (lambda t: rate * t), (lambda t: rate)


# ---------------------------------------------------------------------------
# strain control from rest: elementary solutions of dU/deps = 1 - h(U)
# ---------------------------------------------------------------------------

def test_heaviside_from_rest_is_min_of_strain_and_UY():
    # h = H(|U| - U_Y): dU = d eps below U_Y, dU = 0 at U_Y  =>  U = min(eps, U_Y).
    # (Table I prints eps - H(eps/U_Y - 1) eps, which is 0 above yield: see errata.)
    UY, rate = 0.3, 2.0
    t = np.linspace(0.0, 1.0, 21)
    r = strain_history_reference(Material(5.0, 0.2, Heaviside(UY)), t, *ramp(rate))
    np.testing.assert_allclose(r.U, np.minimum(rate * t, UY), rtol=0, atol=20 * RTOL)
    np.testing.assert_allclose(r.stress, 5.0 * np.minimum(rate * t, UY) + 0.2 * rate, atol=1e-8)
    assert [s.kind for s in r.switches] == ["yield+"]
    assert r.switches[0].t == pytest.approx(UY / rate, abs=1e-9)
    assert r.switches[0].mode == "saturated"


def test_powerlaw2_from_rest_is_tanh():
    # h = (U/U_Y)^2: dU/deps = 1 - U^2/U_Y^2  =>  artanh(U/U_Y) = eps/U_Y.
    UY = 0.7
    t = np.linspace(0.0, 3.0, 16)
    r = strain_history_reference(Material(1.0, 0.0, PowerLaw(UY, 2)), t, *ramp(1.0))
    np.testing.assert_allclose(r.U, UY * np.tanh(t / UY), rtol=0, atol=20 * RTOL)


def test_powerlaw1_from_rest_is_exponential():
    # h = U/U_Y: dU/deps = (U_Y - U)/U_Y  =>  U = U_Y (1 - exp(-eps/U_Y)).
    t = np.linspace(0.0, 4.0, 9)
    r = strain_history_reference(Material(1.0, 0.0, PowerLaw(1.5, 1)), t, *ramp(1.0), method="DOP853")
    np.testing.assert_allclose(r.U, 1.5 * -np.expm1(-t / 1.5), rtol=0, atol=20 * RTOL)


def test_linear_from_rest_matches_derived_not_printed():
    # h = (U - U_y)/(U_Y - U_y) above U_y: dU/deps = (U_Y - U)/(U_Y - U_y), so for eps >= U_y
    #   U = U_Y - (U_Y - U_y) exp(-(eps - U_y)/(U_Y - U_y)).
    # The paper's eq. finite_Um prints U_Y/(U_Y - U_y) - (U_Y/(U_Y - U_y) - U_y) exp(...).
    UY, Uy = 1.0, 0.75
    eps = np.linspace(0.0, 2.0, 21)
    r = strain_history_reference(Material(1.0, 0.0, Linear(UY, Uy)), eps, *ramp(1.0))
    a = UY - Uy
    derived = np.where(eps <= Uy, eps, UY - a * np.exp(-(eps - Uy) / a))
    printed = np.where(eps <= Uy, eps, UY / a - (UY / a - Uy) * np.exp(-(eps - Uy) / a))
    np.testing.assert_allclose(r.U, derived, atol=20 * RTOL)
    assert np.max(np.abs(r.U - printed)) > 0.1
    assert r.switches[0].kind == "yield+" and r.switches[0].t == pytest.approx(Uy, abs=1e-9)


def test_sin2_paper_parametrisation_is_arctan():
    # h = sin^2(U/a): dU/deps = cos^2(U/a)  =>  tan(U/a) = eps/a, U = a atan(eps/a)
    # (Table I's row, with a the paper's "U_Y"; saturation is at pi a/2).
    a = 0.4
    yf = Sin2.from_paper(a)
    eps = np.linspace(0.0, 5.0, 11)
    r = strain_history_reference(Material(1.0, 0.0, yf), eps, *ramp(1.0))
    np.testing.assert_allclose(r.U, a * np.arctan(eps / a), atol=20 * RTOL)


def test_linear_above_saturation_relaxes_back():
    # non-clipped h > 1 above U_Y: dU/deps = (U_Y - U)/a also above U_Y  =>  U = U_Y + (U0 - U_Y) e^{-eps/a}
    UY, Uy, U0 = 1.0, 0.5, 1.4
    eps = np.linspace(0.0, 2.0, 11)
    r = strain_history_reference(Material(1.0, 0.0, Linear(UY, Uy)), eps, *ramp(1.0), U0=U0)
    np.testing.assert_allclose(r.U, UY + (U0 - UY) * np.exp(-eps / (UY - Uy)), atol=20 * RTOL)


def test_heaviside_above_saturation_stays_while_loading_and_unloads_elastically():
    # clipped h = 1 at and above U_Y: loading leaves U put; unloading dU = d eps.
    yf = Heaviside(1.0)
    tri = lambda t: t if t <= 1 else 2 - t  # noqa: E731
    trid = lambda t: 1.0 if t < 1 else -1.0  # noqa: E731
    r = strain_history_reference(Material(1.0, 0.0, yf), [0.0, 0.5, 1.0, 1.5, 2.0], tri, trid, U0=1.3)
    np.testing.assert_allclose(r.U, [1.3, 1.3, 1.3, 0.8, 0.3], atol=20 * RTOL)


def test_hold_of_the_strain_keeps_the_state():
    # ramp to eps = 2, hold (epsdot = 0 exactly), then back by 0.5: U = 1, 1, 0.5 (Heaviside, U_Y = 1)
    def eps(t):
        return 2 * t if t <= 1 else (2.0 if t <= 2 else 2.0 - (t - 2) * 0.5)

    def rate(t):
        return 2.0 if t < 1 else (0.0 if t < 2 else -0.5)

    r = strain_history_reference(Material(1.0, 0.0, Heaviside(1.0)), [0.0, 1.0, 2.0, 3.0], eps, rate,
                                 t_eval=[0.25, 1.0, 1.5, 2.0, 3.0])
    np.testing.assert_allclose(r.U, [0.5, 1.0, 1.0, 1.0, 0.5], atol=20 * RTOL)


# ---------------------------------------------------------------------------
# oscillation: event locations, moduli
# ---------------------------------------------------------------------------

def test_heaviside_oscillation_switch_times():
    # eps = g sin(w t), Heaviside U_Y < g: yield at sin = U_Y/g; reversal at T/4 with U = U_Y;
    # unloading U = U_Y - (g - eps): U = 0 at sin = 1 - U_Y/g, U = -U_Y at sin = 1 - 2 U_Y/g (2nd quarter).
    UY, g, w = 1.0, 3.0, 2.0
    r = oscillation_reference(Material(1.0, 0.1, Heaviside(UY)), g, w, cycles=1, points_per_cycle=8)
    got = [(s.kind, s.t) for s in r.switches]
    want = [("yield+", math.asin(UY / g) / w), ("unload", math.pi / (2 * w)),
            ("zero", (math.pi - math.asin(1 - UY / g)) / w),
            ("yield-", (math.pi - math.asin(1 - 2 * UY / g)) / w), ("unload", 3 * math.pi / (2 * w))]
    assert [k for k, _ in got[:5]] == [k for k, _ in want]
    for (_, tg), (_, tw) in zip(got, want):
        assert tg == pytest.approx(tw, abs=1e-8)


def test_linear_oscillation_events_and_dense_output():
    UY, Uy, g, w = 1.0, 0.4, 1.5, 1.0
    r = oscillation_reference(Material(1.0, 0.0, Linear(UY, Uy)), g, w, cycles=1, points_per_cycle=16)
    kinds = [s.kind for s in r.switches]
    assert kinds[:4] == ["yield+", "unload", "zero", "yield-"]
    assert r.switches[0].t == pytest.approx(math.asin(Uy / g) / w, abs=1e-9)
    assert r.switches[1].t == pytest.approx(math.pi / 2 / w, abs=1e-8)
    # at the zero crossing the unloading has undone U_max of strain: eps = g - U_max
    Umax = r.U_at(math.pi / 2 / w)
    assert r.switches[2].t == pytest.approx((math.pi - math.asin(1 - Umax / g)) / w, abs=1e-8)
    assert abs(r.U_at(r.switches[2].t)) < 1e-9


@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.6)])
@pytest.mark.parametrize("eta,omega", [(0.0, 1.0), (0.3, 2.5)])
def test_elastic_oscillation_moduli(yf, eta, omega):
    # gamma < U_y: U = eps, sigma = mu g sin + eta g w cos  =>  G' = mu, G'' = eta omega
    # (the paper's eq. G-low-amplitude prints G'' = eta: see errata)
    mu = 2.0
    G1, G2, err = moduli_reference(Material(mu, eta, yf), 0.5, omega)
    assert G1 == pytest.approx(mu, abs=1e-8)
    assert G2 == pytest.approx(eta * omega, abs=1e-8)
    assert 0 <= err < 1e-7


def _heaviside_cycle_moduli(mu, eta, UY, g, w):
    """G', G'' of the Heaviside periodic cycle from the hand-derived U(theta), by mpmath quadrature.

    Over the half period theta in [pi/2, 3pi/2] (eps = g sin theta decreasing from g):
    U = U_Y - (g - eps) until U = -U_Y at sin(theta1) = 1 - 2 U_Y/g, then U = -U_Y;
    the other half is U(theta + pi) = -U(theta).
    """
    import mpmath
    m = mpmath.mp.clone() if hasattr(mpmath.mp, "clone") else mpmath.MPContext()
    m.dps = 30
    th1 = m.asin(1 - 2 * m.mpf(UY) / g)

    def U(th):
        if th <= m.pi - th1:
            return UY - g + g * m.sin(th)
        return -m.mpf(UY)

    pts = [m.pi / 2, m.pi - th1, 3 * m.pi / 2]
    G1 = 2 * mu * m.quad(lambda th: U(th) * m.sin(th), pts) / (m.pi * g)
    G2 = 2 * mu * m.quad(lambda th: U(th) * m.cos(th), pts) / (m.pi * g) + eta * w
    return float(G1), float(G2)


@pytest.mark.parametrize("g", [1.2, 3.0, 10.0])
def test_heaviside_moduli_against_hand_cycle(g):
    mu, eta, UY, w = 2.0, 0.3, 1.0, 1.5
    G1, G2, err = moduli_reference(Material(mu, eta, Heaviside(UY)), g, w)
    H1, H2 = _heaviside_cycle_moduli(mu, eta, UY, g, w)
    assert G1 == pytest.approx(H1, abs=1e-8)
    assert G2 == pytest.approx(H2, abs=1e-8)
    # the loop area of the parallelogram: G'' = 4 mu U_Y (g - U_Y)/(pi g^2) + eta w
    assert G2 == pytest.approx(4 * mu * UY * (g - UY) / (math.pi * g * g) + eta * w, abs=1e-8)
    assert err < 1e-7


def test_heaviside_storage_large_amplitude_coefficient():
    # g >> U_Y: the unloading arc lasts delta = 2 sqrt(U_Y/g) in phase and gives
    # G' ~ (16 / (3 pi)) mu (U_Y/g)^(3/2); the paper's eq. Gsecondhigh prints 4/pi.
    mu, UY = 1.0, 1.0
    coef = []
    for g in (400.0, 1600.0):
        G1, _G2, _err = moduli_reference(Material(mu, 0.0, Heaviside(UY)), g, 1.0)
        coef.append(G1 * (g / UY) ** 1.5 / mu)
    # first correction is O(sqrt(U_Y/g)): halve it by quadrupling g
    extrap = 2 * coef[1] - coef[0]
    assert extrap == pytest.approx(16 / (3 * math.pi), rel=2e-3)
    assert abs(extrap - 4 / math.pi) > 0.3


def test_moduli_periodic_cycle_for_slow_convergence():
    # PowerLaw n=2 at small amplitude: the period map contracts slowly; the reference must still
    # reach a periodic cycle, and two methods must agree within their error estimates.
    mat = Material(1.0, 0.1, PowerLaw(1.0, 2))
    a = moduli_reference(mat, 0.3, 1.0, method="LSODA")
    b = moduli_reference(mat, 0.3, 1.0, method="DOP853")
    assert a.storage == pytest.approx(b.storage, abs=10 * (a.error + b.error) + 1e-9)
    assert a.loss == pytest.approx(b.loss, abs=10 * (a.error + b.error) + 1e-9)
    assert 0 < a.loss - 0.1 < 0.1          # plastic dissipation on top of eta omega
    assert 0.9 < a.storage < 1.0


# ---------------------------------------------------------------------------
# methods agree with each other; the exact code agrees with the reference
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("method", METHODS)
def test_methods_agree(method):
    mat = Material(1.0, 0.2, Linear(1.0, 0.3))
    base = oscillation_reference(mat, 1.4, 1.0, cycles=1, points_per_cycle=12, method="DOP853", rtol=1e-12)
    r = oscillation_reference(mat, 1.4, 1.0, cycles=1, points_per_cycle=12, method=method, rtol=1e-8)
    np.testing.assert_allclose(r.U, base.U, atol=3e-6)
    assert [s.kind for s in r.switches] == [s.kind for s in base.switches]
    np.testing.assert_allclose([s.t for s in r.switches], [s.t for s in base.switches], atol=1e-5)


def _leg_chain(yf, eps_values, U0=0.0):
    """U along a piecewise-monotone strain path through eps_values, with vep_exact.shear.leg."""
    out, U = [U0], U0
    for a, b in zip(eps_values[:-1], eps_values[1:]):
        U = float(leg(yf, U, b - a))
        out.append(U)
    return np.array(out)


@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.4), PowerLaw(1.0, 2), PowerLaw(0.8, 3.5),
                                Sin2(1.0)], ids=lambda y: f"{y.kind}")
def test_exact_leg_agrees_with_reference_on_oscillation(yf):
    g, w = 1.7, 2.0
    r = oscillation_reference(Material(1.0, 0.0, yf), g, w, cycles=2, points_per_cycle=8)
    # outputs at multiples of T/8 include the extrema (T/4, 3T/4), so each step is monotone
    eps = g * np.sin(w * r.t)
    exact = _leg_chain(yf, eps)
    np.testing.assert_allclose(r.U, exact, atol=200 * RTOL)


YIELDS = st.one_of(
    st.builds(Linear, st.just(1.0), st.floats(0.0, 0.9)),
    st.builds(PowerLaw, st.just(1.0), st.sampled_from([1, 2, 0.7, 3.0])),
    st.builds(Heaviside, st.just(1.0)),
    st.builds(Sin2, st.just(1.0)),
)


@given(yf=YIELDS, U0=st.floats(-0.95, 0.95),
       steps=st.lists(st.floats(-2.0, 2.0).filter(lambda x: abs(x) > 1e-3), min_size=1, max_size=4))
def test_exact_leg_agrees_with_reference_on_random_paths(yf, U0, steps):
    knots = np.concatenate([[0.0], np.cumsum(steps)])
    times = np.arange(len(knots), dtype=float)

    def eps(t):
        k = min(int(t), len(steps) - 1)
        return knots[k] + (t - k) * steps[k]

    def rate(t):
        return steps[min(int(t), len(steps) - 1)]

    r = strain_history_reference(Material(1.0, 0.0, yf), times, eps, rate, U0=U0)
    np.testing.assert_allclose(r.U, _leg_chain(yf, knots, U0), atol=100 * RTOL)


@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.5), PowerLaw(1.0, 2), PowerLaw(1.0, 0.5),
                                Sin2(1.0)], ids=lambda y: f"{y.kind}")
@pytest.mark.parametrize("g", [0.01, 0.4, 1.5])
def test_exact_moduli_agree_with_reference(yf, g):
    from vep_exact import cycle_moduli as oscillation
    mat = Material(1.3, 0.2, yf)
    ref = moduli_reference(mat, g, 2.0)
    ex = oscillation.moduli(mat, g, 2.0)
    assert float(np.ravel(ex.storage)[0]) == pytest.approx(ref.storage, abs=3 * ref.error)
    assert float(np.ravel(ex.loss)[0]) == pytest.approx(ref.loss, abs=3 * ref.error)


@pytest.mark.parametrize("Uy", [1e-300, 1e-12])
def test_tiny_elastic_band(Uy):
    # U_y far below the integration noise: must behave as U_y = 0 (PowerLaw n = 1 is Linear(U_Y, 0))
    knots = np.array([0.0, 1.0, -0.5625])

    def eps(t):
        return t if t <= 1 else 1.0 - (t - 1) * 1.5625

    def rate(t):
        return 1.0 if t < 1 else -1.5625

    r = strain_history_reference(Material(1.0, 0.0, Linear(1.0, Uy)), [0.0, 1.0, 2.0], eps, rate)
    np.testing.assert_allclose(r.U, _leg_chain(PowerLaw(1.0, 1), knots), atol=100 * RTOL)


# ---------------------------------------------------------------------------
# stress control
# ---------------------------------------------------------------------------

def test_creep_heaviside_below_yield():
    # sigma < mu U_Y: elastic, eta dU/dt = sigma - mu U  =>  U = (sigma/mu)(1 - exp(-t/lambda))
    mu, eta, s = 2.0, 1.0, 1.2
    lam = eta / mu
    t = np.linspace(0.0, 5.0, 11)
    r = creep_reference(Material(mu, eta, Heaviside(1.0)), s, t)
    want = s / mu * -np.expm1(-t / lam)
    np.testing.assert_allclose(r.U, want, atol=20 * RTOL)
    np.testing.assert_allclose(r.strain, want, atol=20 * RTOL)       # no plasticity: eps = U
    np.testing.assert_allclose(r.strain_rate, (s - mu * want) / eta, atol=1e-8)
    assert r.switches == ()


def test_creep_heaviside_above_yield():
    # sigma > mu U_Y: U reaches U_Y at t* = -lambda log(1 - mu U_Y / sigma), then stays;
    # the rate is (sigma - mu U_Y)/eta for ever (paper, section "Creep").
    mu, eta, UY, s = 1.0, 2.0, 1.0, 1.5
    lam = eta / mu
    tstar = -lam * math.log(1 - mu * UY / s)
    t = np.array([0.5, 1.0, 3.0, 6.0, 20.0])
    r = creep_reference(Material(mu, eta, Heaviside(UY)), s, t)
    assert r.switches[0].kind == "yield+" and r.switches[0].t == pytest.approx(tstar, abs=1e-9)
    below = t < tstar
    want_U = np.where(below, s / mu * -np.expm1(-t / lam), UY)
    np.testing.assert_allclose(r.U, want_U, atol=20 * RTOL)
    late = ~below
    np.testing.assert_allclose(r.strain_rate[late], (s - mu * UY) / eta, atol=1e-9)
    np.testing.assert_allclose(r.strain[late], UY + (s - mu * UY) / eta * (t[late] - tstar), rtol=1e-8)


def test_creep_smooth_yield_long_time_rate():
    # above yield the long-time rate is (sigma - mu U_Y)/eta; how fast U -> U_Y depends on h:
    # Linear: d(U_Y - U)/d eps = -(U_Y - U)/(U_Y - U_y), exponential in the strain;
    # Sin2: 1 - h = sin^2(k (U_Y - U)) ~ k^2 delta^2, so 1/delta = k^2 eps + C (algebraic, slow).
    mu, eta, s = 1.0, 1.0, 1.8
    r = creep_reference(Material(mu, eta, Linear(1.0, 0.75)), s, [0.0, 60.0])
    assert r.strain_rate[-1] == pytest.approx((s - mu * 1.0) / eta, rel=1e-8)
    r = creep_reference(Material(mu, eta, Sin2(1.0)), s, [0.0, 30.0, 60.0])
    k = math.pi / 2
    delta = 1.0 - r.U
    assert np.all(delta[1:] > 0)
    assert delta[2] * k * k * r.strain[2] == pytest.approx(1.0, rel=0.05)
    # 1/delta grows like k^2 eps: its slope between the two late times
    slope = (1 / delta[2] - 1 / delta[1]) / (r.strain[2] - r.strain[1])
    assert slope == pytest.approx(k * k, rel=0.02)


@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.5), PowerLaw(1.0, 2), Sin2(1.0)],
                         ids=lambda y: y.kind)
@pytest.mark.parametrize("s", [0.6, 1.7])
def test_exact_creep_agrees_with_reference(yf, s):
    from vep_exact import creep
    mat = Material(1.0, 0.7, yf)
    t = np.linspace(0.0, 10.0, 6)
    ref = creep_reference(mat, s, t, method="DOP853", rtol=1e-12)
    ex = creep.creep(mat, s, t)
    np.testing.assert_allclose(np.asarray(ex.U, dtype=float), ref.U, atol=1e-10)
    np.testing.assert_allclose(np.asarray(ex.strain, dtype=float), ref.strain, atol=1e-10)


@given(yf=YIELDS, mu=st.floats(0.5, 2.0), eta=st.floats(0.1, 2.0), s=st.floats(-3.0, 3.0),
       U0=st.floats(-0.99, 0.99), T=st.floats(0.5, 10.0))
def test_exact_creep_agrees_with_reference_random(yf, mu, eta, s, U0, T):
    from vep_exact import creep
    mat = Material(mu, eta, yf)
    t = np.linspace(0.0, T, 5)
    ref = creep_reference(mat, s, t, U0=U0, method="DOP853", rtol=1e-12)
    ex = creep.creep(mat, s, t, U0=U0)
    np.testing.assert_allclose(np.asarray(ex.U, dtype=float), ref.U, atol=1e-9)
    scale = max(1.0, float(np.max(np.abs(ref.strain))))
    np.testing.assert_allclose(np.asarray(ex.strain, dtype=float), ref.strain, atol=1e-9 * scale)


def test_stress_elastic_sine_is_the_linear_ode_solution():
    # |U| < U_y: eta dU/dt = A sin t - mu U  =>  U = A/(mu(1 + l^2)) (sin t - l cos t + l e^{-t/l}), l = eta/mu
    mu, eta, A = 1.0, 0.5, 1.5
    lam = eta / mu
    t = np.linspace(0.0, 6.0, 13)
    r = stress_history_reference(Material(mu, eta, Heaviside(10.0)), t, lambda x: A * math.sin(x))
    want = A / (mu * (1 + lam ** 2)) * (np.sin(t) - lam * np.cos(t) + lam * np.exp(-t / lam))
    np.testing.assert_allclose(r.U, want, atol=20 * RTOL)


def test_double_crossing_inside_one_step_is_caught():
    # U0 > 0 unloads through U = 0 and the rate turns positive soon after: with DOP853's long
    # steps both sign changes of U fall inside one step (found by a fuzz run); every method must
    # report the zero crossing and agree.
    mat = Material(0.5722960150421057, 0.23594763763300447, PowerLaw(1.0, 1))
    U0, A, w, c = 0.023383418400413136, 2.2980835763919365, 4.4384459330026225, -0.3763959363293954
    t = np.linspace(0.0, 2.0, 7)
    res = [stress_history_reference(mat, t, lambda x: c + A * math.sin(w * x), U0=U0, method=m, rtol=1e-12)
           for m in ("DOP853", "LSODA", "Radau")]
    for r in res:
        assert [s.kind for s in r.switches][:3] == ["zero", "unload", "zero"]
        np.testing.assert_allclose(r.U, res[0].U, atol=1e-8)
    # just after the first switch U has turned negative, as unloading through 0 requires
    t1 = res[0].switches[0].t
    assert res[0].U_at(t1 + 1e-4) < 0 < res[0].U_at(t1 - 1e-4)


def test_stress_oscillation_methods_agree():
    mat = Material(1.0, 0.5, Linear(1.0, 0.5))
    t = np.linspace(0.0, 8.0, 9)
    a = stress_history_reference(mat, t, lambda x: 1.5 * math.sin(x), method="DOP853", rtol=1e-12)
    b = stress_history_reference(mat, t, lambda x: 1.5 * math.sin(x), method="Radau", rtol=1e-9)
    np.testing.assert_allclose(b.U, a.U, atol=1e-7)
    np.testing.assert_allclose(b.strain, a.strain, atol=1e-6)
    assert [s.kind for s in a.switches] == [s.kind for s in b.switches]
    assert [s.kind for s in a.switches][:4] == ["yield+", "unload", "zero", "yield-"]


def test_stress_and_strain_control_agree():
    # U depends on the strain path only: replaying the strain of a stress-controlled run as an
    # imposed strain history must give back the same U(t).
    mu, eta = 1.0, 0.5
    mat = Material(mu, eta, Linear(1.0, 0.4))
    t = np.linspace(0.0, 9.0, 19)
    rs = stress_history_reference(mat, t, lambda x: 1.4 * math.sin(x), method="DOP853", rtol=1e-12)

    def rate(x):
        return (1.4 * math.sin(x) - mu * rs.U_at(x)) / eta

    re = strain_history_reference(mat, t, rs.strain_at, rate, method="DOP853", rtol=1e-10)
    np.testing.assert_allclose(re.U, rs.U, atol=1e-8)
    np.testing.assert_allclose(re.stress, 1.4 * np.sin(t), atol=1e-8)
    kinds = [s.kind for s in rs.switches]
    assert [s.kind for s in re.switches] == kinds


@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.4), PowerLaw(1.0, 2), Sin2(1.0)],
                         ids=lambda y: y.kind)
def test_exact_leg_agrees_with_reference_under_stress_control(yf):
    # the strain of a stress-controlled run is monotone between the rate reversals: chain exact legs
    mu, eta = 1.0, 0.5
    t_out = np.linspace(0.0, 9.0, 10)
    r = stress_history_reference(Material(mu, eta, yf), t_out, lambda x: 1.4 * math.sin(x),
                                 method="DOP853", rtol=1e-12)
    rev = [s.t for s in r.switches if s.kind in ("load", "unload")]
    times = np.array(sorted(set(t_out) | set(rev)))
    eps = r.strain_at(times)
    U = _leg_chain(yf, eps)
    keep = np.isin(times, t_out)
    np.testing.assert_allclose(U[keep], r.U, atol=1e-9)


# ---------------------------------------------------------------------------
# high precision (mpmath odefun) path
# ---------------------------------------------------------------------------

def test_mp_creep_heaviside_to_25_digits():
    ctx = vep_exact.mp(30)
    m = ctx.mp
    r = creep_reference(Material("1", "2", Heaviside("1")), "1.5", [0, 1, 2, 4], dps=30)
    lam = m.mpf(2)
    tstar = -lam * m.log(1 - 1 / m.mpf("1.5"))
    assert abs(r.switches[0].t - tstar) < m.mpf(10) ** -25
    for t, U in zip([0, 1, 2], r.U[:3]):
        assert abs(U - m.mpf("1.5") * (1 - m.exp(-m.mpf(t) / lam))) < m.mpf(10) ** -25
    assert r.U[3] == 1
    assert abs(r.strain_rate[3] - m.mpf("0.25")) < m.mpf(10) ** -25
    assert abs(r.strain[3] - (1 + (4 - tstar) / 4)) < m.mpf(10) ** -25


def test_mp_powerlaw2_ramp_is_tanh_to_25_digits():
    m = vep_exact.mp(30).mp
    r = strain_history_reference(Material(1, 0, PowerLaw(1, 2)), [0, 1, 2], lambda t: t,
                                 lambda t: m.mpf(1), dps=30)
    for t, U in zip([0, 1, 2], r.U):
        assert abs(U - m.tanh(t)) < m.mpf(10) ** -25


def test_mp_agrees_with_float_path_on_a_stress_oscillation():
    m = vep_exact.mp(30).mp
    mat = Material(1.0, 0.5, Heaviside(1.0))
    t = np.linspace(0.0, 3.0, 4)
    rf = stress_history_reference(mat, t, lambda x: 1.5 * math.sin(x), method="DOP853", rtol=1e-12)
    rm = stress_history_reference(mat, t, lambda x: m.mpf("1.5") * m.sin(x), dps=30)
    np.testing.assert_allclose(rm.U.astype(float), rf.U, atol=1e-10)
    assert [s.kind for s in rm.switches] == [s.kind for s in rf.switches] == ["yield+", "unload"]
    assert abs(float(rm.switches[0].t) - rf.switches[0].t) < 1e-10
    assert abs(rm.switches[1].t - m.pi / 2) > 0      # the reversal is where 1.5 sin t = mu U_Y, not pi/2
    assert abs(m.mpf("1.5") * m.sin(rm.switches[1].t) - 1) < m.mpf(10) ** -25


def test_mp_refuses_a_low_precision_history():
    mat = Material(1.0, 0.5, Heaviside(1.0))
    with pytest.raises(InvalidParameter, match="working precision"):
        stress_history_reference(mat, [0.0, 1.0], lambda x: 1.5 * math.sin(x), dps=30)


# ---------------------------------------------------------------------------
# time limit and bad inputs
# ---------------------------------------------------------------------------

def test_time_limit_stops_with_no_convergence():
    mat = Material(1.0, 0.5, PowerLaw(1.0, 0.5))
    for method in ("LSODA", "RK45", "Radau"):          # LSODA calls back from Fortran
        for limit in (0.05, 0.2, 0.35):
            with pytest.raises(NoConvergence, match="stalled"):
                oscillation_reference(mat, 2.0, 1.0, cycles=100000, points_per_cycle=2, method=method,
                                      time_limit=limit)
    with pytest.raises(NoConvergence, match="stalled"):
        moduli_reference(mat, 2.0, 1.0, time_limit=1e-6)


MAT = Material(1.0, 0.5, Heaviside(1.0))
MAT0 = Material(1.0, 0.0, Heaviside(1.0))
R = ramp(1.0)

BAD = [
    (lambda: moduli_reference(MAT, 0.0, 1.0), "gamma"),
    (lambda: moduli_reference(MAT, -1.0, 1.0), "gamma"),
    (lambda: moduli_reference(MAT, float("nan"), 1.0), "gamma"),
    (lambda: moduli_reference(MAT, float("inf"), 1.0), "gamma"),
    (lambda: moduli_reference(MAT, 1.0, 0.0), "omega"),
    (lambda: oscillation_reference(MAT, 1.0, -2.0), "omega"),
    (lambda: oscillation_reference(MAT, 1.0, 1.0, cycles=0), "cycles"),
    (lambda: oscillation_reference(MAT, 1.0, 1.0, points_per_cycle=1), "points_per_cycle"),
    (lambda: strain_history_reference(MAT, [-1.0, 1.0], *R), "times"),
    (lambda: strain_history_reference(MAT, [0.0, 2.0, 1.0], *R), "times"),
    (lambda: strain_history_reference(MAT, [0.0, 0.0], *R), "times"),
    (lambda: strain_history_reference(MAT, [1.0], *R), "times"),
    (lambda: strain_history_reference(MAT, [0.0, float("nan")], *R), "times"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], 3.0, R[1]), "strain_fn"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], R[0], None), "strain_rate_fn"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], *R, U0=float("nan")), "U0"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], *R, method="Euler"), "method"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], *R, rtol=0.0), "rtol"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], *R, rtol=2.0), "rtol"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], *R, atol=-1.0), "atol"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], *R, max_step=0.0), "max_step"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], *R, time_limit=-1.0), "time_limit"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], *R, t_eval=[0.5, 2.0]), "t_eval"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], lambda t: t, lambda t: float("nan")), "finite"),
    (lambda: strain_history_reference("foam", [0.0, 1.0], *R), "material"),
    (lambda: strain_history_reference(MAT, [0.0, 1.0], lambda t: 2 * t, lambda t: 1.0), "disagree"),
    (lambda: stress_history_reference(MAT0, [0.0, 1.0], lambda t: 1.0), "eta"),
    (lambda: creep_reference(MAT0, 1.0, [0.0, 1.0]), "eta"),
    (lambda: creep_reference(MAT, float("inf"), [0.0, 1.0]), "sigma_app"),
    (lambda: creep_reference(MAT, 1.0, [0.0]), "times"),
    (lambda: creep_reference(MAT, 1.0, [0.0, 1.0], dps=3), "dps"),
    (lambda: creep_reference(MAT, 1.0, [0.0, 1.0], dps=30, degree=1), "degree"),
    (lambda: creep_reference(MAT, 1.0, [0.0, 1.0], dps=30, scan_points=0), "scan_points"),
    (lambda: creep_reference(MAT, 1.0, [0.0, 1.0], dps=30, time_scale=-1.0), "time_scale"),
    (lambda: moduli_reference(MAT, 1.0, 1.0, max_cycles=1), "max_cycles"),
]


@pytest.mark.parametrize("call,word", BAD, ids=[f"{i}-{w}" for i, (_c, w) in enumerate(BAD)])
def test_bad_inputs_raise_invalid_parameter(call, word):
    with pytest.raises(InvalidParameter, match=word):
        call()


# ---------------------------------------------------------------------------
# the event logic, on its own (pure functions shared by both engines)
# ---------------------------------------------------------------------------

def test_classify_branches():
    from vep_exact.reference.events import ELASTIC, PLASTIC, SATURATED, UNLOADING, classify
    Uy, UY = 0.5, 1.0
    assert classify(0.2, 1, Uy, UY, False) == (ELASTIC, 0)
    assert classify(-0.2, -1, Uy, UY, False) == (ELASTIC, 0)
    assert classify(0.7, 1, Uy, UY, False) == (PLASTIC, 1)
    assert classify(0.7, 0, Uy, UY, False) == (PLASTIC, 1)       # a vanishing rate counts as loading
    assert classify(0.7, -1, Uy, UY, False) == (UNLOADING, 1)
    assert classify(-0.7, 1, Uy, UY, False) == (UNLOADING, -1)
    assert classify(-1.0, -1, Uy, UY, True) == (SATURATED, -1)
    assert classify(1.2, 1, Uy, UY, False) == (PLASTIC, 1)       # not clipped: U_Y is no switch


def test_after_event_lands_on_the_threshold():
    from vep_exact.reference.events import ELASTIC, PLASTIC, SATURATED, UNLOADING, after_event
    Uy, UY = 0.5, 1.0
    assert after_event("yield+", ELASTIC, 0, 0.4999, Uy, UY, True) == (Uy, PLASTIC, 1)
    assert after_event("yield-", ELASTIC, 0, -0.4999, Uy, UY, True) == (-Uy, PLASTIC, -1)
    assert after_event("saturation", PLASTIC, -1, -0.9999, Uy, UY, True) == (-UY, SATURATED, -1)
    assert after_event("unload", SATURATED, 1, 1.0, Uy, UY, True) == (1.0, UNLOADING, 1)
    U, mode, sign = after_event("zero", UNLOADING, 1, 1e-17, 0.0, UY, False)
    assert (U, mode, sign) == (0.0, PLASTIC, -1)                 # U_y = 0: through zero onto loading


def test_event_values_fire_from_below_zero():
    from vep_exact.reference.events import event_value, events_of
    Uy, UY, tiny = 0.5, 1.0, 1e-300
    assert [n for n, _k in events_of("elastic", 0, True)] == ["yield+", "yield-"]
    assert [n for n, _k in events_of("plastic", 1, True)] == ["unload", "saturation"]
    assert [n for n, _k in events_of("plastic", 1, False)] == ["unload"]
    assert event_value("yield+", 0, 0.4, 1.0, Uy, UY, tiny) < 0 <= event_value("yield+", 0, 0.5, 1.0, Uy, UY, tiny)
    assert event_value("load", -1, 0.3, 0.0, Uy, UY, tiny) > 0     # rate = 0 is loading
    assert event_value("unload", 1, 0.7, 0.0, Uy, UY, tiny) < 0


# ---------------------------------------------------------------------------
# the subpackage's face and its independence of the exact engine
# ---------------------------------------------------------------------------

PUBLIC = ["METHODS", "ReferenceResult", "StressReferenceResult", "ModuliReference", "Switch",
          "strain_history_reference", "oscillation_reference", "moduli_reference",
          "stress_history_reference", "creep_reference"]


def test_public_names():
    import vep_exact.reference as ref
    assert sorted(ref.__all__) == sorted(PUBLIC)
    for name in PUBLIC:
        assert getattr(ref, name) is not None
    for name in ("strain_history_reference", "oscillation_reference", "moduli_reference",
                 "stress_history_reference", "creep_reference"):
        assert getattr(vep_exact, name) is getattr(ref, name)


def test_import_loads_neither_scipy_nor_mpmath():
    import subprocess
    import sys
    code = ("import sys, vep_exact.reference; "
            "print([m for m in ('scipy', 'mpmath', 'sympy') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def _reference_sources():
    import pathlib
    return sorted((pathlib.Path(vep_exact.__file__).parent / "reference").glob("*.py"))


def test_reference_imports_nothing_of_the_exact_engine():
    import ast
    allowed = {"errors", "material", "context"}
    for path in _reference_sources():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 2:
                assert node.module in allowed, f"{path.name} imports vep_exact.{node.module}"
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                assert not (node.module or "").startswith("vep_exact"), path.name


def test_reference_code_names_no_family_class():
    import ast
    families = {"Heaviside", "Linear", "PowerLaw", "Sin2", "CustomYield"}
    for path in _reference_sources():
        names = {n.id for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Name)}
        names |= {n.attr for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Attribute)}
        assert not names & families, f"{path.name} names {names & families}"


def test_mp_accepts_numpy_scalars():
    a = creep_reference(MAT, 1.5, [0.0, 1.0], U0=0.25, dps=20)
    b = creep_reference(MAT, np.float64(1.5), [0.0, 1.0], U0=np.float64(0.25), dps=20)
    assert list(a.U) == list(b.U)
