"""Piecewise-constant stress histories (multi-step creep, recovery).

Independent routes: for each step, t(U) by mpmath quad in the variable U from
the state at the start of the step (elastic unloading written out by hand, then
the loading integral), the elastic recovery formula, and the semigroup property
(splitting a constant stress into two equal steps changes nothing).
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

from vep_exact.context import mp
from vep_exact.creep import creep
from vep_exact.errors import InvalidParameter
from vep_exact.material import Material
from vep_exact.stress_history import recovery, stress_history
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2


def _rel(a, b):
    a = np.asarray([float(x) for x in a])
    b = np.asarray([float(x) for x in b])
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.5), PowerLaw(1.0, 2), Sin2(1.0), PowerLaw(1.0, 3.0)])
def test_semigroup_split_step(yf):
    mat = Material(1.0, 2.0, yf)
    times = [0.0, 0.7, 1.9, 2.0, 2.1, 6.0, 15.0]
    for s in (0.8, 1.3):
        one = creep(mat, s, times)
        two = stress_history(mat, [(0, s), (2.0, s)], times)
        for a, b in ((one.U, two.U), (one.strain, two.strain), (one.strain_rate, two.strain_rate)):
            assert _rel(b, a) < 1e-13


@pytest.mark.parametrize("name", ["power2", "sin2", "linear"])
def test_step_up_then_reversal_against_quadrature(name):
    """sigma: 0.7 on [0, 1.5), 1.4 on [1.5, 4), -0.6 from 4; each piece checked by quadrature in U."""
    M = mpmath.MPContext()
    M.dps = 40
    yf = {"power2": PowerLaw(1.0, 2), "sin2": Sin2(1.0), "linear": Linear(1.0, 0.25)}[name]
    h = {"power2": lambda u: u * u, "sin2": lambda u: M.sin(M.pi * u / 2) ** 2,
         "linear": lambda u: M.zero if u <= M.mpf("0.25") else (u - M.mpf("0.25")) / M.mpf("0.75")}[name]
    Uy = M.mpf("0.25") if name == "linear" else M.zero
    lam = M.one
    mat = Material("1", "1", yf)
    ctx = mp(30)

    def t_load(s, u0, u1):     # loading time from u0 to u1 (0 <= u0 < u1 < min(s, 1))
        pts = [u0] + ([Uy] if u0 < Uy < u1 else []) + [u1]
        return lam * M.quad(lambda x: 1 / ((s - x) * (1 - h(x))), pts)

    def e_load(u0, u1):
        pts = [u0] + ([Uy] if u0 < Uy < u1 else []) + [u1]
        return M.quad(lambda x: 1 / (1 - h(x)), pts)

    steps = [("0", "0.7"), ("1.5", "1.4"), ("4", "-0.6")]
    # state at the switches, from the library (the quantity under test is the stitching)
    r_sw = stress_history(mat, steps, ["1.5", "4"], ctx=ctx)
    U1, U2 = r_sw.U
    e1, e2 = r_sw.strain
    # step 1 end: check against quadrature
    assert abs(t_load(M.mpf("0.7"), M.zero, M.mpf(U1)) - M.mpf("1.5")) < 1e-25
    assert abs(e_load(M.zero, M.mpf(U1)) - M.mpf(e1)) < 1e-25
    # step 2: loading from U1 under 1.4
    assert abs(1.5 + t_load(M.mpf("1.4"), M.mpf(U1), M.mpf(U2)) - 4) < 1e-24
    assert abs(e1 + e_load(M.mpf(U1), M.mpf(U2)) - M.mpf(e2)) < 1e-24
    # step 3: elastic unloading from U2 > 0 towards s = -0.6, U = 0 at tc, then loading downwards
    s3 = M.mpf("0.6")
    U2m = M.mpf(U2)
    tc = 4 + lam * M.log1p(U2m / s3)
    targets = [M.mpf("0.1"), M.mpf("0.4"), M.mpf("0.59")]
    times = [4 + (tc - 4) / 3, tc] + [tc + t_load(s3, M.zero, u) for u in targets]
    r = stress_history(mat, steps, [M.nstr(t, 35) for t in times], ctx=ctx)
    x = (times[0] - 4) / lam
    assert abs(r.U[0] - (-s3 + (U2m + s3) * M.exp(-x))) < 1e-25
    assert abs(r.strain[0] - (e2 + (r.U[0] - U2m))) < 1e-25
    assert abs(r.U[1]) < 1e-25
    for k, u in enumerate(targets):
        assert abs(r.U[2 + k] + u) / u < 1e-24
        assert abs(r.strain[2 + k] - (M.mpf(e2) - U2m - e_load(M.zero, u))) < 1e-23
        assert abs(r.strain_rate[2 + k] - (-s3 + u) / lam) < 1e-24


def test_recovery_elastic():
    mat = Material(1.0, 0.5, Linear(1.0, 0.3))
    r1 = creep(mat, 1.2, [3.0])
    t = [3.0, 3.5, 10.0]
    r = recovery(mat, 1.2, 3.0, t)
    U1, e1 = float(r1.U[0]), float(r1.strain[0])
    for k, tk in enumerate(t):
        x = (tk - 3.0) / 0.5
        assert abs(float(r.U[k]) - U1 * math.exp(-x)) < 1e-15
        assert abs(float(r.strain[k]) - (e1 - U1 * -math.expm1(-x))) < 1e-14
        assert abs(float(r.strain_rate[k]) + U1 * math.exp(-x) / 0.5) < 1e-14
    assert [float(s) for s in r.stress] == [0.0, 0.0, 0.0]
    assert len(r.steps) == 2 and float(r.steps[1].sigma) == 0.0


def test_gaps_and_info():
    mat = Material(1.0, 1.0, Heaviside(1.0))
    r = stress_history(mat, [(1.0, 2.0, 2.0), (3.0, 1.5)], [0.0, 0.5, 1.0, 2.5, 3.0])
    assert [float(x) for x in r.stress] == [0.0, 0.0, 2.0, 0.0, 1.5]
    assert float(r.U[0]) == 0.0 and float(r.strain[1]) == 0.0
    # yield at t = 1 + log 2 during the first step
    assert abs(float(r.yield_time) - (1 + math.log(2))) < 1e-15
    kinds = [(float(s.t_start), float(s.t_end)) for s in r.steps]
    assert kinds == [(0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, math.inf)]


def test_float64_vs_mp50_history():
    for yf in (Heaviside(1.0), Linear(1.0, 0.5), PowerLaw(1.0, 2)):
        mat = Material(3.0, 3e-4, yf)
        steps = [(0, 3.0 * (1 + 1e-12)), (1e-3, -1.5), (2e-3, 0.0), (5e-3, 6.0)]
        times = [0, 5e-4, 1e-3, 1.5e-3, 2e-3, 3e-3, 5e-3, 6e-3, 1.0]
        a = stress_history(mat, steps, times)
        b = stress_history(mat, steps, times, dps=50)
        assert _rel(a.U, b.U) < 1e-13 or np.max(np.abs(np.asarray(a.U, float) - np.asarray(b.U, float))) < 1e-16
        assert np.max(np.abs(np.asarray(a.strain, float) - np.asarray(b.strain, float))
                      / np.maximum(np.abs(np.asarray(b.strain, float)), 1e-3)) < 1e-13


def test_eta_zero_history():
    mat = Material(1.0, 0.0, Linear(1.0, 0.5))
    r = stress_history(mat, [(0, 0.8), (1.0, -0.2)], [0.5, 1.5])
    assert abs(float(r.U[0]) - 0.8) < 1e-16
    assert abs(float(r.U[1]) + 0.2) < 1e-16
    # strain: loading 0 -> 0.8, then elastic unloading by 0.8 and loading 0 -> 0.2 in the other direction
    e1 = 0.5 + 0.5 * math.log(0.5 / 0.2)
    assert abs(float(r.strain[0]) - e1) < 1e-15
    assert abs(float(r.strain[1]) - (e1 - 0.8 - 0.2)) < 1e-15


@pytest.mark.parametrize("steps, times, match", [
    ([(0, 1.0)], [-1.0], "times"),
    ([(0, 1.0)], [2.0, 1.0], "non-decreasing"),
    ([(0, float("nan"))], [1.0], "sigma"),
    ([(0, float("inf"))], [1.0], "sigma"),
    ([(0, 1.0), (0, 2.0)], [1.0], "t_start"),
    ([(1.0, 1.0), (0.5, 2.0)], [1.0], "t_start"),
    ([(0, 2.0, 1.0), (1.0, 2.0)], [1.0], "overlaps"),
    ([(0, 0.0, 1.0)], [1.0], "t_end"),
    ([(-1.0, 1.0)], [1.0], "t_start"),
    ([], [1.0], "empty"),
    ([(0,)], [1.0], "steps"),
    ("0,1", [1.0], "steps"),
])
def test_bad_input(steps, times, match):
    mat = Material(1.0, 1.0, Heaviside(1.0))
    with pytest.raises(InvalidParameter, match=match):
        stress_history(mat, steps, times)


def test_recovery_bad_t_load():
    with pytest.raises(InvalidParameter, match="t_load"):
        recovery(Material(1.0, 1.0, Heaviside(1.0)), 1.0, 0.0, [1.0])


# ---------------------------------------------------------------- stress-controlled oscillation
from vep_exact.stress_history import stress_oscillation  # noqa: E402


@pytest.mark.parametrize("mu, eta, omega", [(2.0, 1.0, 1.0), (1.0, 3.0, 0.2), (5.0, 0.01, 40.0)])
def test_oscillation_below_yield_is_kelvin_voigt(mu, eta, omega):
    """sigma0 < mu U_Y: sigma = mu eps + eta epsdot, J* = 1/(mu + i omega eta)."""
    r = stress_oscillation(Material(mu, eta, Heaviside(1.0)), 0.9 * mu, omega, dps=30)
    M = r.ctx.mp
    d = M.mpf(mu) ** 2 + (M.mpf(omega) * M.mpf(eta)) ** 2
    assert abs(r.J1 - M.mpf(mu) / d) < 1e-27 * abs(M.mpf(mu) / d)
    assert abs(r.J2 - M.mpf(omega) * M.mpf(eta) / d) < 1e-27 * abs(M.mpf(mu) / d)
    assert abs(r.G1 - mu) < 1e-26 and abs(r.G2 - M.mpf(omega) * M.mpf(eta)) < 1e-26 * (1 + omega * eta)


@pytest.mark.parametrize("s0, omega", [(2.0, 1.0), (1.3, 3.0), (4.0, 0.5)])
def test_oscillation_against_reference_integration(s0, omega):
    from vep_exact.reference import stress_history_reference

    m = Material(1.0, 1.0, Heaviside(1.0))
    r = stress_oscillation(m, s0, omega)
    T = 2 * math.pi / omega
    n = int(math.ceil(36 / T)) + 1            # transients decay like exp(-t/lambda)
    tt = np.linspace(n * T, (n + 1) * T, 13)
    ref = stress_history_reference(m, [0, (n + 1) * T], lambda t: s0 * math.sin(omega * t), t_eval=tt, rtol=1e-12)
    U, R, E = r.evaluate(tt)
    assert np.max(np.abs(np.asarray(ref.U, float) - np.asarray(U, float))) < 1e-8
    assert np.max(np.abs(np.asarray(ref.strain_rate, float) - np.asarray(R, float))) < 1e-8
    de_ref = np.asarray(ref.strain, float) - float(ref.strain[0])
    de = np.asarray(E, float) - float(E[0])
    assert np.max(np.abs(de_ref - de)) < 1e-7 * (1 + np.max(np.abs(de)))


def test_oscillation_fp_vs_mp_and_periodicity():
    m = Material(1.0, 0.5, Heaviside(0.8))
    a = stress_oscillation(m, 1.7, 2.0)
    b = stress_oscillation(m, 1.7, 2.0, dps=40)
    for x, y in ((a.J1, b.J1), (a.J2, b.J2), (a.U0, b.U0)):
        assert abs(float(x) - float(y)) <= 1e-13 * abs(float(y))
    M = b.ctx.mp
    T = 2 * M.pi / 2
    U, _, E = b.evaluate([0, T / 2, T, M.mpf("0.3"), M.mpf("0.3") + T])
    assert abs(U[0] + U[1]) < 1e-35 and abs(U[0] - U[2]) < 1e-35
    assert abs(E[3] - E[4]) < 1e-35
    # J'' from the dissipated energy: W = int sigma d eps over a cycle = pi sigma0^2 J''
    w = M.mpf(2)
    sw = [x for x, _ in b.switches]
    pts = sw + [x + T / 2 for x in sw] + [T]          # split at the kinks of the strain rate
    W = M.quad(lambda t: 1.7 * M.sin(w * t) * b.evaluate([t])[1][0], pts)
    assert abs(W - M.pi * M.mpf(1.7) ** 2 * b.J2) < 1e-30


def test_oscillation_bad_input():
    with pytest.raises(InvalidParameter, match="eta"):
        stress_oscillation(Material(1.0, 0.0, Heaviside(1.0)), 1.0, 1.0)
    with pytest.raises(InvalidParameter, match="omega"):
        stress_oscillation(Material(1.0, 1.0, Heaviside(1.0)), 1.0, -1.0)
    with pytest.raises(InvalidParameter, match="sigma0"):
        stress_oscillation(Material(1.0, 1.0, Heaviside(1.0)), float("nan"), 1.0)


@pytest.mark.parametrize("yf, s0, omega", [(Sin2(1.0), 1.5, 1.0), (Linear(1.0, 0.5), 1.3, 2.0),
                                           (PowerLaw(1.0, 2), 0.8, 0.5), (PowerLaw(1.0, 3.5), 2.0, 1.0)])
def test_smooth_oscillation_against_reference_integration(yf, s0, omega):
    from vep_exact.reference import stress_history_reference

    m = Material(1.0, 1.0, yf)
    r = stress_oscillation(m, s0, omega)
    T = 2 * math.pi / omega
    n = int(math.ceil(36 / T)) + 1
    tt = np.linspace(n * T, (n + 1) * T, 13)
    ref = stress_history_reference(m, [0, (n + 1) * T], lambda t: s0 * math.sin(omega * t), t_eval=tt, rtol=1e-12)
    U, R, E = r.evaluate(tt)
    assert np.max(np.abs(np.asarray(ref.U, float) - np.asarray(U, float))) < 1e-9
    assert np.max(np.abs(np.asarray(ref.strain_rate, float) - np.asarray(R, float))) < 1e-9
    de_ref = np.asarray(ref.strain, float) - float(ref.strain[0])
    assert np.max(np.abs(de_ref - (np.asarray(E, float) - float(E[0])))) < 1e-8
    # J'' from the dissipated energy per cycle, W = pi sigma0^2 J''
    from scipy.integrate import quad

    sw = [float(x) for x, _ in r.switches] + [float(x) + T / 2 for x, _ in r.switches] + [T]
    W = sum(quad(lambda t: s0 * math.sin(omega * t) * float(r.evaluate([t])[1][0]), a, b, epsabs=1e-13)[0]
            for a, b in zip(sw[:-1], sw[1:]))
    assert abs(W - math.pi * s0 ** 2 * float(r.J2)) < 1e-9
