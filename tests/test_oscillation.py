"""Oscillating shear: the stitching engine, the exact periodic cycle, G' and G''.

Independent routes: mpmath quadrature of the first-harmonic integrals of the
time signal (split at the switch times), scipy quadrature in float64, the
naive closed forms at high precision, the mp context at 2d digits, shear.leg
for the half-cycle map, limiting cases.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from vep_exact.context import FLOAT64, mp
from vep_exact.errors import InvalidParameter
from vep_exact.material import Material
from vep_exact.cycle import cycle_amplitude, periodic_cycle, transient_cycles
from vep_exact.cycle_moduli import loss_modulus, moduli, storage_modulus
from vep_exact.segments import ELASTIC, PLASTIC, Path, Segment
from vep_exact.shear import leg
from vep_exact.stitch import evaluate, half_cycle_map, strain_history, turning_states
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2

BUILTINS = [
    Heaviside(1.0), Linear(1.0, 0.0), Linear(1.0, 0.5), Linear(2.0, 1.5),
    PowerLaw(1.0, 1), PowerLaw(1.0, 2), PowerLaw(0.5, 3), PowerLaw(1.0, 0.5), Sin2(1.0),
]


# ----------------------------------------------------------------------------- engine
def test_strain_history_rejects_bad_histories():
    yf = Linear(1.0, 0.2)
    with pytest.raises(InvalidParameter, match="at least two"):
        strain_history(yf, [0.5])
    with pytest.raises(InvalidParameter, match="alternate"):
        strain_history(yf, [0.0, 1.0, 2.0])
    with pytest.raises(InvalidParameter, match="non-zero"):
        strain_history(yf, [0.0, 1.0, 1.0])
    with pytest.raises(InvalidParameter):
        strain_history(yf, [0.0, float("nan")])


def test_path_checks_continuity_and_breakpoints():
    a = Segment(ELASTIC, 1, 0.0, 0.0, 0.5, 0.5)
    with pytest.raises(InvalidParameter, match="jumps"):
        Path((a, Segment(ELASTIC, -1, 0.5, 0.4, 0.0, -0.1)), Linear(1.0, 0.6))
    with pytest.raises(InvalidParameter, match="zero length"):
        Path((a, Segment(ELASTIC, -1, 0.5, 0.5, 0.5, 0.5)), Linear(1.0, 0.6))
    with pytest.raises(InvalidParameter):
        Segment(ELASTIC, 1, 1.0, 0.0, 0.0, -1.0)  # goes down with direction +1


@pytest.mark.parametrize("yf", BUILTINS[:7] + [Sin2(1.0)], ids=lambda y: repr(y))
def test_strain_history_matches_shear_leg(yf):
    """U along each leg agrees with shear.leg (an independent route through the same closed forms)."""
    pts = [0.0, 1.7, -0.4, 2.5, 1.9]
    path = strain_history(yf, pts)
    U = 0.0
    for k in range(len(pts) - 1):
        a, b = pts[k], pts[k + 1]
        eps = np.linspace(a, b, 7)
        got = np.asarray(evaluate(path, eps, leg=k), dtype=float)
        want = np.array([float(leg(yf, U, e - a)) for e in eps])
        np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-15)
        U = float(leg(yf, U, b - a))
    assert abs(float(turning_states(path)[-1]) - U) < 1e-14
    # breakpoints increase strictly and kinds alternate sensibly
    assert np.all(np.diff(np.asarray(path.breakpoints, dtype=float)) > 0)
    assert {s.kind for s in path.segments} <= {ELASTIC, PLASTIC}


def test_switch_points_are_exact_mp():
    ctx = mp(40)
    yf = Linear("1", "0.25")
    path = strain_history(yf, ["-0.5", "2", "-3"], U0="0.1", ctx=ctx)
    kinds = [s.kind for s in path.segments]
    assert kinds == [ELASTIC, PLASTIC, ELASTIC, ELASTIC, PLASTIC]
    # first switch at U = U_y: strain -0.5 + (0.25 - 0.1) exactly
    assert path.segments[1].eps0 == ctx.convert("-0.35")
    assert path.segments[1].U0 == ctx.convert("0.25")


# ----------------------------------------------------------------------------- cycle amplitude
@pytest.mark.parametrize("yf", BUILTINS, ids=lambda y: repr(y))
@pytest.mark.parametrize("gamma", [1e-3, 0.4, 0.9, 1.3, 4.0, 60.0])
def test_cycle_is_a_fixed_point_of_the_half_cycle_map(yf, gamma):
    """shear.leg over the up-leg from -U_m ends at +U_m (checked at 40 digits)."""
    ctx = mp(40)
    Um = cycle_amplitude(yf, str(gamma), ctx)
    end = half_cycle_map(yf, str(gamma), -Um, ctx)
    assert abs(end - Um) <= ctx.convert("1e-36") * max(1, abs(Um))
    assert Um <= ctx.convert(str(gamma)) and Um <= yf.U_Y_in(ctx) * (1 + ctx.convert("1e-38"))


def test_linear_lambert_w_closed_form():
    """U_Y - U_m = a W(exp((U_Y + U_y - 2 gamma)/a)), a = U_Y - U_y (mpmath lambertw)."""
    import mpmath

    yf = Linear("1.5", "0.4")
    ctx = mp(50)
    m = mpmath.MPContext()
    m.dps = 60
    for g in ["0.41", "0.7", "2", "9"]:
        a = m.mpf("1.1")
        want = m.mpf("1.5") - a * m.lambertw(m.exp((m.mpf("1.9") - 2 * m.mpf(g)) / a))
        got = cycle_amplitude(yf, g, ctx)
        assert abs(m.mpf(got) - want) < m.mpf("1e-48")


def test_deep_saturation_amplitude_is_accurate():
    """gamma = 1e8 U_Y: w_m = U_Y - U_m underflows float64; the variable s keeps the cycle exact."""
    yf = Linear(1.0, 0.0)
    r = moduli(Material(1.0, 0.0, yf), 1e8)
    r50 = moduli(Material(1.0, 0.0, yf), "1e8", dps=50)
    assert abs(r.storage - float(r50.storage)) <= 1e-14 * float(r50.storage)
    assert abs(r.loss - float(r50.loss)) <= 1e-14 * float(r50.loss)


# ----------------------------------------------------------------------------- Heaviside closed form
def _heaviside_naive(g, UY, m):
    """G'/mu, G''/mu from the printed-form closed expressions at high precision (no rewriting)."""
    g = m.mpf(g)
    UY = m.mpf(UY)
    if g <= UY:
        return m.one, m.zero
    x = 4 * m.asin(m.sqrt(UY / g))
    return (x - m.sin(x)) / (2 * m.pi), 4 * (UY / g) * (1 - UY / g) / m.pi


HEAVISIDE_GAMMAS = ([10.0 ** k for k in range(-8, 13)]
                    + [1 + 10.0 ** -k for k in range(1, 16)] + [1 - 10.0 ** -k for k in range(1, 16)])


def test_heaviside_float64_against_mp_50_digits():
    import mpmath

    m = mpmath.MPContext()
    m.dps = 80
    UY = 0.37
    g = np.array(HEAVISIDE_GAMMAS) * UY
    r = moduli(Material(2.5, 0.0, Heaviside(UY)), g)
    for gi, s, l in zip(g, r.storage, r.loss):
        ws, wl = _heaviside_naive(gi, UY, m)
        assert abs(s - 2.5 * float(ws)) <= 1e-14 * 2.5 * float(ws), gi
        if wl != 0:
            assert abs(l - 2.5 * float(wl)) <= 1e-14 * 2.5 * float(wl), gi
        else:
            assert l == 0


def test_heaviside_mp_against_naive_2d_digits():
    import mpmath

    m = mpmath.MPContext()
    m.dps = 100
    ctx = mp(50)
    for g in ["1e-8", "0.999999999", "1.000000001", "1.5", "1e12"]:
        r = moduli(Material(1, 0, Heaviside("1")), g, ctx=ctx)
        ws, wl = _heaviside_naive(g, "1", m)  # at the decimal gamma itself: read exactly, guard digits near U_Y
        assert abs(m.mpf(r.storage) - ws) <= m.mpf("1e-47") * ws
        assert abs(m.mpf(r.loss) - wl) <= m.mpf("1e-47") * max(wl, m.mpf("1e-300"))


def test_heaviside_large_amplitude_storage_coefficient():
    """Erratum (eq. Gsecondhigh): G' ~ (16/(3 pi)) mu (U_Y/gamma)^(3/2), not (4/pi) mu (U_Y/gamma)^(3/2)."""
    g = 1e10
    s = float(storage_modulus(Material(1.0, 0.0, Heaviside(1.0)), g))
    coeff = s * g ** 1.5
    assert abs(coeff - 16 / (3 * math.pi)) < 1e-4
    assert abs(coeff - 4 / math.pi) > 0.4
    # loss: 4 U_Y/(pi gamma) as printed
    l = float(loss_modulus(Material(1.0, 0.0, Heaviside(1.0)), g))
    assert abs(l * g - 4 / math.pi) < 1e-8


# ----------------------------------------------------------------------------- independent time-domain route
def _time_domain_mp(material, gamma, omega, dps):
    ctx = mp(dps)
    m = ctx.mp
    c = periodic_cycle(material, gamma, omega=omega, ctx=ctx)
    om, g = c.omega, c.gamma
    T = c.period
    mu, eta = material.params(ctx)
    # U(t) from the path (the yield function's loading closed forms), sigma = mu U + eta epsdot
    path = c.path

    def U_of_t(t):
        th = om * t  # t in [-T/4, 3T/4]
        e = g * m.sin(th)
        arc = (e + g) if th <= m.pi / 2 else 2 * g + (g - e)
        return path.U_at_arc(arc)

    def sig(t):
        return mu * U_of_t(t) + eta * g * om * m.cos(om * t)

    pts = sorted({-T / 4, 3 * T / 4, T / 4, *c.switch_times})
    I1 = m.quad(lambda t: sig(t) * m.sin(om * t), pts)
    I2 = m.quad(lambda t: sig(t) * m.cos(om * t), pts)
    return om / (m.pi * g) * I1, om / (m.pi * g) * I2, ctx


@pytest.mark.parametrize("yf,gamma", [
    (Heaviside(1.0), "1.5"), (Heaviside(1.0), "0.7"), (Linear("1", "0.3"), "1.7"), (Linear("1", "0"), "6"),
    (PowerLaw("1", "2"), "0.8"), (Sin2("1"), "3"), (Sin2("1"), "0.4"),
])
def test_moduli_against_time_domain_quadrature_mp(yf, gamma):
    mat = Material("2", "0.3", yf)
    G1, G2, ctx = _time_domain_mp(mat, gamma, "1.3", 20)
    r = moduli(mat, gamma, omega="1.3", ctx=ctx)
    assert abs(r.storage - G1) <= ctx.convert("1e-17") * abs(G1)
    assert abs(r.loss - G2) <= ctx.convert("1e-17") * abs(G2)


@pytest.mark.parametrize("n,gamma", [(1.5, 0.7), (0.5, 2.0), (3.0, 5.0)])
def test_general_power_law_against_scipy_time_domain(n, gamma):
    """float64: scipy quad of the time signal (U from PowerLaw.loading, independent of the s variable)."""
    from scipy.integrate import quad

    yf = PowerLaw(1.0, n)
    mat = Material(1.0, 0.0, yf)
    c = periodic_cycle(mat, gamma)
    Um = float(c.U_m)

    def U(th):
        e = gamma * math.sin(th)
        if th <= math.pi / 2:
            return float(leg(yf, -Um, e + gamma))
        return float(leg(yf, Um, e - gamma))

    pts = [float(t) for t in c.switch_times if -math.pi / 2 < float(t) < 1.5 * math.pi] + [math.pi / 2]
    I1 = quad(lambda t: U(t) * math.sin(t), -math.pi / 2, 1.5 * math.pi, points=pts, limit=400, epsabs=0, epsrel=1e-13)[0]
    I2 = quad(lambda t: U(t) * math.cos(t), -math.pi / 2, 1.5 * math.pi, points=pts, limit=400, epsabs=0, epsrel=1e-13)[0]
    r = moduli(mat, gamma)
    assert abs(r.storage - I1 / (math.pi * gamma)) < 1e-10 * abs(I1 / (math.pi * gamma))
    assert abs(r.loss - I2 / (math.pi * gamma)) < 1e-10 * abs(I2 / (math.pi * gamma))


# ----------------------------------------------------------------------------- float64 vs mp, precision ladder
FAST_MP = [Heaviside(1.0), Linear(1.0, 0.0), Linear(1.0, 0.5), PowerLaw(1.0, 2), Sin2(1.0),
           PowerLaw(1.0, 1.5), PowerLaw(1.0, 0.5), PowerLaw(1.0, 7.3)]


@pytest.mark.parametrize("yf", FAST_MP, ids=lambda y: repr(y))
def test_float64_against_mp50(yf):
    g = np.array([1e-6, 1e-3, 0.3, 0.99, 1.01, 3.0, 1e3, 1e8]) * yf.U_Y
    mat = Material(1.0, 0.0, yf)  # eta = 0: the elastic-plastic G'' alone (viscosity: separate test)
    r = moduli(mat, g, omega=2.0)
    r50 = moduli(mat, [repr(float(x)) for x in g], omega=2, dps=50)
    s50 = np.asarray(r50.storage, dtype=float)
    l50 = np.asarray(r50.loss, dtype=float)
    np.testing.assert_allclose(r.storage, s50, rtol=1e-13, atol=0)
    np.testing.assert_allclose(r.loss, l50, rtol=1e-13, atol=0)
    assert np.all(np.abs(r.loss - l50) <= r.loss_error + 1e-300)
    # error estimates are honest (they bound the observed error) and small
    assert np.all(np.abs(r.storage - s50) <= r.storage_error + 1e-300)
    assert np.all(r.storage_error <= 1e-13 * np.abs(s50))


def test_general_power_law_float64_against_mp():
    """Non-integer n (graded panels towards U = 0): float64 against mp at 25 digits (slow route, one amplitude)."""
    yf = PowerLaw(1.0, 1.5)
    r = moduli(Material(1, 0, yf), 0.8)
    r25 = moduli(Material(1, 0, yf), "0.8", dps=25)
    assert abs(r.storage - float(r25.storage)) <= 1e-13 * float(r25.storage)
    assert abs(r.loss - float(r25.loss)) <= 1e-13 * float(r25.loss)
    assert float(r25.error_estimate) < 1e-22
    # d digits against 2d digits, and the error estimate bounds the observed error
    for n in ["0.5", "1.5"]:
        m = Material(1, 0, PowerLaw("1", n))
        a = moduli(m, "2.5", dps=20)
        b = moduli(m, "2.5", dps=40)
        assert abs(a.storage - b.storage) <= a.storage_error
        assert abs(a.loss - b.loss) <= a.loss_error
        assert a.error_estimate < 1e-17


@pytest.mark.parametrize("yf", [Linear("1", "0.25"), PowerLaw("1", "2"), Sin2("1"), Heaviside("1"),
                                PowerLaw("1", "1.5"), PowerLaw("1", "0.3")],
                         ids=lambda y: repr(y))
def test_mp_d_digits_against_2d(yf):
    d = 20
    g = ["0.01", "0.9", "1.2", "7", "1e6"]
    mat = Material("1.5", "0.2", yf)
    a = moduli(mat, g, ctx=mp(d))
    b = moduli(mat, g, ctx=mp(2 * d))
    for x, y, e in zip(a.storage, b.storage, a.storage_error):
        assert abs(x - y) <= mp(2 * d).convert(f"1e-{d - 3}") * abs(y)
        assert e < 10.0 ** -(d - 3) * float(abs(y))
    for x, y in zip(a.loss, b.loss):
        assert abs(x - y) <= mp(2 * d).convert(f"1e-{d - 3}") * abs(y)


@pytest.mark.parametrize("yf", [Linear("1", "0.25"), PowerLaw("1", "2"), Sin2("1"), PowerLaw("1", "1.5")],
                         ids=lambda y: repr(y))
def test_mp_100_digits_against_200(yf):
    """The top of the precision range: 100 digits agree with 200 to 10^-97 and the estimate bounds the error."""
    mat = Material("1.5", "0.2", yf)
    a = moduli(mat, "7", ctx=mp(100))
    b = moduli(mat, "7", ctx=mp(200))
    for x, y, e in ((a.storage, b.storage, a.storage_error), (a.loss, b.loss, a.loss_error)):
        assert abs(x - y) <= mp(200).convert("1e-97") * abs(y)
        assert abs(x - y) <= e
        assert e < 1e-97 * float(abs(y))


@pytest.mark.parametrize("n", ["30", "1000"])
def test_steep_power_law_mp_against_60_digits(n):
    """n > 6: phi(1 - e^s) is singular off the real s axis (x^n = 1, at Im s ~ -pi/2 for the first ones);
    panels are split so those points stay outside each panel's Bernstein ellipse (a G' off by 1e-17 at 30
    digits, with an estimate of 1e-23, before)."""
    mat = Material(1, 0, PowerLaw("1", n))
    for g in ["3", "1000"]:
        a = moduli(mat, g, ctx=mp(30))
        b = moduli(mat, g, ctx=mp(60))
        for x, y, e in ((a.storage, b.storage, a.storage_error), (a.loss, b.loss, a.loss_error)):
            assert abs(x - y) <= mp(60).convert("1e-27") * abs(y)
            assert abs(x - y) <= e


# ----------------------------------------------------------------------------- limits and properties
def test_small_amplitude_limits():
    """gamma << U_Y: G' -> mu, G'' -> eta omega; power law n = 1: G'' ~ 2 mu gamma/(3 pi U_Y)."""
    for yf in BUILTINS:
        x = 1e-7
        # the first plastic correction is of order h(gamma) ~ (gamma/U_Y)^n for a power law
        tol = 3 * 10 * x ** min(getattr(yf, "n", 1.0), 1.0)
        r = moduli(Material(3.0, 0.25, yf), x * yf.U_Y, omega=4.0)
        assert abs(r.storage - 3.0) < tol
        assert abs(r.loss - 1.0) < tol
    g = 1e-6
    l = float(loss_modulus(Material(1.0, 0.0, PowerLaw(1.0, 1)), g))
    assert abs(l / (2 * g / (3 * math.pi)) - 1) < 1e-5


@pytest.mark.parametrize("yf", BUILTINS, ids=lambda y: repr(y))
def test_large_amplitude_loss_limit(yf):
    """gamma >> U_Y: G'' -> (4/pi) mu U_Y/gamma + eta omega for every yield function."""
    g = 1e7 * yf.U_Y
    r = moduli(Material(1.0, 0.0, yf), g)
    assert abs(r.loss * g / yf.U_Y - 4 / math.pi) < 1e-4


def test_viscous_term_adds_eta_omega_to_loss_only():
    """Erratum: the viscous part of G'' is eta*omega (the paper prints eta, true for omega = 1 only)."""
    yf = Linear(1.0, 0.3)
    g = np.array([0.1, 1.0, 5.0])
    base = moduli(Material(2.0, 0.0, yf), g, omega=1.0)
    for omega in [0.5, 3.0]:
        r = moduli(Material(2.0, 0.7, yf), g, omega=omega)
        np.testing.assert_allclose(r.storage, base.storage, rtol=1e-15)
        np.testing.assert_allclose(r.loss - base.loss, 0.7 * omega, rtol=1e-13)


@settings(deadline=None)
@given(st.floats(1e-6, 1e6), st.floats(0.0, 0.95), st.floats(0.0, 5.0), st.floats(0.1, 10.0))
def test_bounds_hypothesis(gamma, ratio, eta, omega):
    """G' <= mu and G'' >= eta omega for every amplitude; G' decreases with gamma."""
    mat = Material(1.3, eta, Linear(1.0, ratio))
    r = moduli(mat, [gamma, gamma * 1.5], omega=omega)
    assert np.all(r.storage <= 1.3 * (1 + 1e-15))
    assert np.all(r.loss >= eta * omega * (1 - 1e-15))
    assert r.storage[1] <= r.storage[0] * (1 + 1e-14)


@pytest.mark.parametrize("yf", [Linear(1.0, 0.4), PowerLaw(1.0, 2), Heaviside(1.0), Sin2(1.0)], ids=lambda y: repr(y))
def test_periodic_cycle_symmetries(yf):
    c = periodic_cycle(Material(1.0, 0.2, yf), 1.6, omega=2.0)
    T = float(c.period)
    t = np.linspace(-1.3, 4.1, 57)
    _, e, U, s = c.sample(t)
    _, e2, U2, s2 = c.sample(t + T)
    _, e3, U3, s3 = c.sample(t + T / 2)
    np.testing.assert_allclose(U2, U, atol=1e-14)
    np.testing.assert_allclose(U3, -U, atol=1e-14)
    np.testing.assert_allclose(s3, -s, atol=1e-13)
    assert np.max(np.abs(U)) <= float(c.U_m) + 1e-15
    # U at the turning points is +-U_m
    _, _, Ut, _ = c.sample(np.array([T / 4, -T / 4]))
    np.testing.assert_allclose(Ut, [float(c.U_m), -float(c.U_m)], atol=1e-14)


def test_transient_converges_at_the_predicted_rate():
    """Half-cycle map contraction -(1 - h(U_m)) for U_y = 0 (power law n = 2); Heaviside is exact after one reversal."""
    mat = Material(1.0, 0.0, PowerLaw(1.0, 2))
    amps, q = transient_cycles(mat, 0.8, 14, ctx=mp(30))
    Um = cycle_amplitude(mat, "0.8", mp(30))
    dev = [a - Um for a in amps]
    ratios = [dev[k + 1] / dev[k] for k in range(6, 10)]
    for r in ratios:
        assert abs(r - q) < 1e-3
    assert -1 < float(q) < 0
    amps_h, qh = transient_cycles(Material(1.0, 0.0, Heaviside(1.0)), 2.0, 4)
    assert [float(a) for a in amps_h] == [1.0, 1.0, 1.0, 1.0]
    assert float(qh) == 0.0


@pytest.mark.parametrize("bad", [
    dict(gamma=0.0), dict(gamma=-1.0), dict(gamma=float("nan")), dict(gamma=float("inf")),
    dict(gamma=1.0, omega=0.0), dict(gamma=1.0, omega=-2.0), dict(gamma=1.0, dps=10),
    dict(gamma=[]),
])
def test_bad_inputs(bad):
    with pytest.raises(InvalidParameter):
        moduli(Material(1.0, 0.0, Linear(1.0, 0.1)), **bad)


def test_not_a_material():
    with pytest.raises(InvalidParameter, match="Material"):
        moduli(Linear(1.0, 0.1), 1.0)


# ----------------------------------------------------------------------------- CLI
def _run_cli(argv, capsys):
    from vep_exact.cli import main

    rc = main(argv)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_cli_moduli_json(capsys):
    import json

    rc, out, err = _run_cli(["moduli", "--yield", "heaviside", "--U_Y", "1", "--mu", "2", "--eta", "0.5",
                             "--omega", "3", "--gamma", "0.5,2", "--json"], capsys)
    assert rc == 0, err
    rec = json.loads(out)
    assert [r["gamma"] for r in rec] == [0.5, 2.0]
    assert abs(rec[0]["storage_modulus"] - 2.0) < 1e-15 and abs(rec[0]["loss_modulus"] - 1.5) < 1e-15
    # gamma = 2 U_Y: G' = mu (x - sin x)/(2 pi), x = pi; G'' = 4 mu (1/2)(1/2)/pi + eta omega
    assert abs(rec[1]["storage_modulus"] - 2 * 0.5) < 1e-15
    assert abs(rec[1]["loss_modulus"] - (2 / math.pi + 1.5)) < 1e-14
    assert all("error_estimate" in r for r in rec)


def test_cli_moduli_mp_csv(capsys):
    rc, out, err = _run_cli(["moduli", "--yield", "linear", "--U_Y", "1", "--U_y", "0.5", "--gamma", "0.1:10:3:log",
                             "--dps", "30", "--csv"], capsys)
    assert rc == 0, err
    lines = out.strip().splitlines()
    assert lines[0].startswith("# units: gamma=1,storage_modulus=Pa")
    assert lines[1].startswith("gamma,storage_modulus,loss_modulus,error_estimate")
    assert len(lines) == 5
    assert len(lines[3].split(",")[1]) > 25  # all digits kept


def test_cli_cycle(capsys, tmp_path):
    rc, out, err = _run_cli(["cycle", "--yield", "power", "--U_Y", "1", "--n", "2", "--gamma", "1.8",
                             "--points", "8"], capsys)
    assert rc == 0, err
    assert "# U_m" in out and "harmonic 3" in out and "LAOS" in out
    rows = [l for l in out.splitlines() if l and not l.startswith("#")]
    assert len(rows) == 10 and rows[1].split() == ["[s]", "[1]", "[1]", "[Pa]"]  # header, units, 8 samples


@pytest.mark.parametrize("argv", [
    ["moduli", "--yield", "linear", "--U_Y", "1", "--gamma", "0"],
    ["moduli", "--yield", "linear", "--U_Y", "1", "--gamma", "inf"],
    ["moduli", "--yield", "linear", "--U_Y", "1", "--gamma", "1", "--omega", "-1"],
    ["moduli", "--yield", "linear", "--U_Y", "1", "--gamma", "1", "--dps", "12"],
    ["cycle", "--yield", "linear", "--U_Y", "1", "--gamma", "-2"],
    ["cycle", "--yield", "linear", "--U_Y", "1", "--gamma", "1", "--points", "1"],
])
def test_cli_bad_input(argv, capsys):
    rc, out, err = _run_cli(argv, capsys)
    assert rc == 2
    assert err.startswith("vep: error:") and len(err.strip().splitlines()) == 1


# ----------------------------------------------------------------------------- asymptotes
@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.0), Linear(2.0, 1.0), PowerLaw(1.0, 2),
                                PowerLaw(1.0, 1.5), Sin2(1.0)], ids=repr)
def test_asymptotes_against_exact_moduli(yf):
    """The derived expansions (moduli_asymptotes) against the exact moduli far out in gamma."""
    from vep_exact.asymptotes import moduli_asymptotes

    a = moduli_asymptotes(yf, dps=20)
    UY = yf.U_Y
    g = 1e6 * UY
    r = moduli(Material(1.0, 0.0, yf), g)
    x = UY / g
    tolA = 1e-5 if not isinstance(yf, Sin2) else 2e-3
    assert abs(r.storage / x ** 1.5 / a["large"]["A"] - 1) < tolA
    if a["large"]["B"] is not None:
        assert abs((r.loss - 4 / math.pi * x) / x ** 2 / a["large"]["B"] - 1) < 1e-4
    if a["small"] is not None:
        n = a["small"]["n"]
        gs = 1e-5 * UY
        rs = moduli(Material(1.0, 0.0, yf), gs)
        assert abs((1 - rs.storage) / gs ** n / a["small"]["storage"] - 1) < 1e-3
        assert abs(rs.loss / gs ** n / a["small"]["loss"] - 1) < 1e-3


def test_paper_large_amplitude_coefficient_is_a_slip():
    """Paper eq. Gsecondhigh prints G' ~ (4/pi) mu (U_Y/gamma)^(3/2); derived: 16/(3 pi)."""
    from vep_exact.asymptotes import moduli_asymptotes

    A = moduli_asymptotes(Heaviside(1.0), dps=20)["large"]["A"]
    assert abs(A - 16 / (3 * math.pi)) < 1e-15
    assert abs(A / (4 / math.pi) - 4 / 3) < 1e-14


def test_custom_yield_goes_through_the_generic_route():
    """CustomYield (user formula) agrees with the built-in power law below saturation and deep in it
    (1 - h near saturation from the formula's table: no silent inf, no request for more digits)."""
    from vep_exact.families import custom

    cy = custom.CustomYield("Min(1, (Abs(U)/0.2)**3)")
    g = [0.05, 0.3]
    a = moduli(Material(1.0, 0.0, cy), g)
    b = moduli(Material(1.0, 0.0, PowerLaw(0.2, 3)), g)
    np.testing.assert_allclose(a.storage, b.storage, rtol=1e-11)
    np.testing.assert_allclose(a.loss, b.loss, rtol=1e-11)
    deep = [2.0, 200.0]
    a = moduli(Material(1.0, 0.0, cy), deep)
    b = moduli(Material(1.0, 0.0, PowerLaw(0.2, 3)), deep)
    assert np.all(np.abs(a.storage - b.storage) <= a.storage_error + b.storage_error)
    assert np.all(np.abs(a.loss - b.loss) <= a.loss_error + b.loss_error)
