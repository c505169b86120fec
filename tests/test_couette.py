"""The Couette cell: steady flow, creep under a torque step, histories, the narrow-gap limit, bad input.

Every expected value is computed here by an independent route: closed forms integrated by mpmath.quad at
30 digits, a radial method-of-lines solution of the model's ODE (scipy solve_ivp at fixed radii,
Simpson in r), or the homogeneous exact solution in the narrow-gap limit.
"""

import json
import math

import mpmath
import numpy as np
import pytest
from scipy.integrate import simpson, solve_ivp

from vep_exact import Heaviside, InvalidParameter, Linear, Material, PowerLaw
from vep_exact.cli import main
from vep_exact.couette import CouetteCell, steady_flow, velocity_profile
from vep_exact.couette_creep import couette_creep, couette_history, couette_recovery, local_fields
from vep_exact.creep import creep, long_time_rate
from vep_exact.shear import flow_curve

MU, ETA, UY = 2.0, 3.0, 0.5                      # yield stress 1 Pa, lambda = 1.5 s
ABRUPT = Material(MU, ETA, Heaviside(UY))
CELL = CouetteCell(0.01, 0.02, 0.05)
GAMMA = 1.0 * 2 * math.pi * 0.05 * 0.01 ** 2 * 3.0   # sigma(R1) = 3 Pa: r_c(inf) = sqrt(3) R1 inside the gap


# ----------------------------------------------------------------------------- closed forms written out here
def _heaviside_strain(m, sigma, t):
    """Heaviside creep from rest, in mpmath: strain and strain rate at stress sigma, time t."""
    lam = m.mpf(ETA) / MU
    sY = m.mpf(MU) * m.mpf(UY)
    if sigma > sY:
        tY = -lam * m.log(1 - sY / sigma)
        if t > tY:
            return m.mpf(UY) + (sigma - sY) / ETA * (t - tY), (sigma - sY) / ETA
    return sigma / MU * (1 - m.exp(-t / lam)), sigma / ETA * m.exp(-t / lam)


def _front(m, G, t, R1, R2, H):
    rc = m.sqrt(G * (1 - m.exp(-t / (m.mpf(ETA) / MU))) / (2 * m.pi * H * MU * m.mpf(UY)))
    return min(max(rc, R1), R2)


def test_creep_step_against_mpmath_quadrature_of_closed_forms_30_digits():
    m = mpmath.mp.clone() if hasattr(mpmath.mp, "clone") else mpmath.MPContext()
    m.dps = 40
    G = m.mpf(GAMMA)
    R1, R2, H = m.mpf("0.01"), m.mpf("0.02"), m.mpf("0.05")
    times = ["0.7", "4"]
    r = couette_creep(ABRUPT, CouetteCell("0.01", "0.02", "0.05"), GAMMA, times, dps=30)
    for k, ts in enumerate(times):
        t = m.mpf(ts)
        rc = _front(m, G, t, R1, R2, H)
        sig = lambda x: G / (2 * m.pi * H * x * x)                          # noqa: E731
        pts = [R1, rc, R2] if R1 < rc < R2 else [R1, R2]
        theta = m.quad(lambda x: _heaviside_strain(m, sig(x), t)[0] / x, pts)
        omega = m.quad(lambda x: _heaviside_strain(m, sig(x), t)[1] / x, pts)
        assert abs(m.mpf(r.angle[k]) / theta - 1) < m.mpf(10) ** -28
        assert abs(m.mpf(r.rotation_rate[k]) / omega - 1) < m.mpf(10) ** -28
        assert abs(m.mpf(r.flowing_radius[k]) / rc - 1) < m.mpf(10) ** -28
        assert R1 < rc < R2


def _mol_strain(sigma, t_end):
    """The model's ODE at one radius (Heaviside, from rest), scipy: strain and rate at t_end.

    Elastic: eta d(eps)/dt = sigma - mu U, dU/dt = d(eps)/dt while |U| < U_Y (h = 0); the event U = U_Y
    ends it, then U stays at U_Y (h = 1) and the strain grows at (sigma - mu U_Y)/eta.
    """
    def rhs(t, y):
        rate = (sigma - MU * y[0]) / ETA
        return [rate, rate]

    ev = lambda t, y: y[0] - UY                                              # noqa: E731
    ev.terminal, ev.direction = True, 1
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-16, events=ev)
    if sol.status == 1:                                                      # yielded at sol.t_events
        tY = sol.t_events[0][0]
        eps_y = sol.y_events[0][0][1]
        rate = (sigma - MU * UY) / ETA
        return eps_y + rate * (t_end - tY), rate, tY
    eps = sol.y[1, -1]
    return eps, (sigma - MU * sol.y[0, -1]) / ETA, math.inf


def test_creep_step_against_radial_method_of_lines():
    R1, R2, H = 0.01, 0.02, 0.05
    G = GAMMA
    times = [0.9, 3.0]
    r = couette_creep(ABRUPT, CELL, G, times)
    sig = lambda x: G / (2 * math.pi * H * x * x)                            # noqa: E731
    for k, t in enumerate(times):
        # the yield front from the ODE itself: the radius whose ODE yield event falls at t (bisection)
        lo, hi = R1, R2
        for _ in range(60):
            mid = (lo + hi) / 2
            if _mol_strain(sig(mid), t)[2] <= t:
                lo = mid
            else:
                hi = mid
        rc = (lo + hi) / 2
        assert abs(float(r.flowing_radius[k]) / rc - 1) < 1e-8
        theta = omega = 0.0
        for a, b in ((R1, rc), (rc, R2)):
            xs = np.linspace(a, b, 201)
            vals = np.array([_mol_strain(sig(x), t)[:2] for x in xs])
            theta += simpson(vals[:, 0] / xs, x=xs)
            omega += simpson(vals[:, 1] / xs, x=xs)
        assert abs(float(r.angle[k]) / theta - 1) < 1e-8
        assert abs(float(r.rotation_rate[k]) / omega - 1) < 1e-8


# ----------------------------------------------------------------------------- steady flow
def test_steady_flow_closed_form_against_mpmath_quadrature_of_the_flow_curve():
    m = mpmath.MPContext()
    m.dps = 40
    R1, R2, H = m.mpf("0.01"), m.mpf("0.02"), m.mpf("0.05")
    torques = ["0.00002", "0.00005", "0.0002", "-0.0002"]      # below yield, partly, fully flowing, reversed
    r = steady_flow(ABRUPT, CouetteCell("0.01", "0.02", "0.05"), torques, dps=30)
    sY = m.mpf(MU) * m.mpf(UY)
    for k, gs in enumerate(torques):
        G = m.mpf(gs)
        rate = lambda x: max(abs(G) / (2 * m.pi * H * x * x) - sY, 0) / ETA      # noqa: E731
        rc = min(R2, m.sqrt(abs(G) / (2 * m.pi * H * sY)))
        want = m.sign(G) * (m.quad(lambda x: rate(x) / x, [R1, rc]) if rc > R1 else 0)
        got = m.mpf(r.rotation_rate[k])
        assert abs(got - want) <= m.mpf(10) ** -28 * abs(want)
        assert abs(m.mpf(r.flowing_radius[k]) - max(rc, R1)) < m.mpf(10) ** -30
    assert [float(x) for x in r.flowing_radius[[0, 2, 3]]] == [0.01, 0.02, 0.02] and 0.01 < r.flowing_radius[1] < 0.02
    assert r.rotation_rate[0] == 0 and r.rotation_rate[3] == -r.rotation_rate[2]
    # the inner-wall stress, and the apparent rate of the inner convention
    assert abs(m.mpf(r.inner_stress[2]) - m.mpf("0.0002") / (2 * m.pi * H * R1 ** 2)) < m.mpf(10) ** -28
    assert abs(m.mpf(r.apparent_rate[2]) - m.mpf(r.rotation_rate[2]) * 2 * R2 ** 2 / (R2 ** 2 - R1 ** 2)) \
        < m.mpf(10) ** -28


@pytest.mark.parametrize("yf", [Linear(0.5, 0.25), PowerLaw(0.5, n=2)])
def test_steady_flow_is_the_same_for_smooth_yield_functions(yf):
    """The long-time creep rate of a smooth h is the flow curve's (sigma - mu U_Y)/eta: the steady cell is shared."""
    m = Material(MU, ETA, yf)
    for s in (0.4, 1.0 + 1e-9, 1.7, 5.0):
        assert float(long_time_rate(m, s)) == pytest.approx(max(s - 1.0, 0) / ETA, rel=1e-15, abs=1e-300)
    G = [0.00005, 0.0002]
    a, b = steady_flow(m, CELL, G), steady_flow(ABRUPT, CELL, G)
    assert np.allclose(a.rotation_rate, b.rotation_rate, rtol=1e-15, atol=0)


def test_velocity_profile():
    G = GAMMA
    w, rate = velocity_profile(ABRUPT, CELL, G, [0.01, 0.013, 0.019])
    sig = lambda x: G / (2 * math.pi * 0.05 * x * x)                          # noqa: E731
    assert float(w[0]) == pytest.approx(float(steady_flow(ABRUPT, CELL, [G]).rotation_rate[0]), rel=1e-15)
    assert float(rate[1]) == pytest.approx((sig(0.013) - 1.0) / ETA, rel=1e-15)
    assert float(rate[2]) == 0.0 and float(w[2]) == 0.0                        # outside r_c = sqrt(3) R1
    m = mpmath.MPContext()
    m.dps = 20
    want = m.quad(lambda x: max(sig(float(x)) - 1.0, 0) / ETA / x, [0.013, math.sqrt(3) * 0.01])
    assert float(w[1]) == pytest.approx(float(want), rel=1e-13)


# ----------------------------------------------------------------------------- histories and recovery
def test_recovery_keeps_the_plastic_angle():
    """After the torque is removed every radius keeps its plastic strain: strain(t1) - U(t1) (closed forms)."""
    t1 = 2.0
    r = couette_recovery(ABRUPT, CELL, GAMMA, t1, [t1, 200.0])
    m = mpmath.MPContext()
    m.dps = 30
    G, H = m.mpf(GAMMA), m.mpf("0.05")
    sig = lambda x: G / (2 * m.pi * H * x * x)                                # noqa: E731
    rc = _front(m, G, m.mpf(t1), m.mpf("0.01"), m.mpf("0.02"), H)

    def plastic(x):
        e, _ = _heaviside_strain(m, sig(x), m.mpf(t1))
        lam = m.mpf(ETA) / MU
        U = min(m.mpf(UY), sig(x) / MU * (1 - m.exp(-m.mpf(t1) / lam)))
        return (e - U) / x

    want = m.quad(plastic, [m.mpf("0.01"), rc, m.mpf("0.02")])
    assert float(r.angle[1]) == pytest.approx(float(want), rel=1e-12)
    assert abs(float(r.rotation_rate[1])) < 1e-40
    assert float(r.torque[1]) == 0.0 and float(r.flowing_radius[1]) == 0.01   # nothing yields in a zero-torque step


def test_two_step_history_against_per_radius_quadrature():
    """A torque step up: theta(t) equals scipy's adaptive quadrature of the per-radius two-step closed forms."""
    from scipy.integrate import quad

    from vep_exact.stress_history import stress_history

    G1, G2, t1 = 0.6 * GAMMA, GAMMA, 1.0
    times = [0.5, 1.5, 4.0]
    r = couette_history(ABRUPT, CELL, [(0, G1), (t1, G2)], times)
    H = 0.05
    for k, t in enumerate(times):
        def f(x, which):
            s = 1 / (2 * math.pi * H * x * x)
            res = stress_history(ABRUPT, [(0, G1 * s), (t1, G2 * s)], [t])
            return float((res.strain if which == 0 else res.strain_rate)[0]) / x
        pts = [math.sqrt(g * (1 - math.exp(-tt / 1.5)) / (2 * math.pi * H)) for g, tt in ((G1, t), (G2, t))]
        pts = [p for p in pts if 0.01 < p < 0.02]
        want = quad(f, 0.01, 0.02, args=(0,), points=pts or None, epsabs=0, epsrel=1e-13, limit=400)[0]
        assert float(r.angle[k]) == pytest.approx(want, rel=1e-10)
    assert float(r.torque[0]) == G1 and float(r.torque[2]) == G2


@pytest.mark.parametrize("yf", [Linear(UY, 0.25), PowerLaw(UY, n=2)])
def test_smooth_yield_function_creep_against_adaptive_quadrature(yf):
    """A smooth h: theta(t) against scipy's adaptive quadrature in r of the per-radius creep strain."""
    from scipy.integrate import quad

    m = Material(MU, ETA, yf)
    times = [0.5, 8.0]
    r = couette_creep(m, CELL, GAMMA, times)
    for k, t in enumerate(times):
        f = lambda x: float(creep(m, GAMMA / (2 * math.pi * 0.05 * x * x), [t]).strain[0]) / x   # noqa: E731
        want = quad(f, 0.01, 0.02, epsabs=0, epsrel=1e-12, limit=500)[0]
        assert float(r.angle[k]) == pytest.approx(want, rel=1e-11)
    if isinstance(yf, PowerLaw):                       # U_y = 0: plastic flow from the start everywhere
        assert [float(x) for x in r.flowing_radius] == [0.02, 0.02]
    else:                                              # the onset front U = U_y moves out
        assert 0.01 < float(r.flowing_radius[0]) < 0.02


def test_step_down_history_against_per_radius_quadrature():
    """A torque step down: radii where the new stress is above the yield stress keep flowing, the others relax
    elastically (a kink fixed at sigma = mu U_Y); theta against scipy's adaptive quadrature split there."""
    from scipy.integrate import quad

    from vep_exact.stress_history import stress_history

    G1, G2, t1 = 2 * GAMMA, 0.6 * GAMMA, 1.5
    times = [2.0, 6.0]
    r = couette_history(ABRUPT, CELL, [(0, G1), (t1, G2)], times)
    H = 0.05
    kink = math.sqrt(G2 / (2 * math.pi * H * 1.0))                 # sigma = 1 Pa under G2
    front1 = math.sqrt(G1 * (1 - math.exp(-t1 / 1.5)) / (2 * math.pi * H))   # radii yielded in the first step
    pts = sorted(p for p in (kink, front1) if 0.01 < p < 0.02)
    for k, t in enumerate(times):
        for which, got in ((0, r.angle[k]), (1, r.rotation_rate[k])):
            def f(x):
                s = 1 / (2 * math.pi * H * x * x)
                res = stress_history(ABRUPT, [(0, G1 * s), (t1, G2 * s)], [t])
                return float((res.strain if which == 0 else res.strain_rate)[0]) / x
            want = quad(f, 0.01, 0.02, points=pts, epsabs=0, epsrel=1e-12, limit=400)[0]
            assert float(got) == pytest.approx(want, rel=1e-10)


def test_local_fields_are_the_homogeneous_creep_at_each_radius():
    U, e, rate = local_fields(ABRUPT, CELL, GAMMA, [0.01, 0.015], [0.5, 3.0])
    s = GAMMA / (2 * math.pi * 0.05 * 0.015 ** 2)
    ref = creep(ABRUPT, s, [0.5, 3.0])
    assert np.allclose(e[1], ref.strain, rtol=1e-14) and np.allclose(U[1], ref.U, rtol=1e-14)
    assert float(rate[0, 1]) == pytest.approx((3.0 - 1.0) / ETA, rel=1e-14)


# ----------------------------------------------------------------------------- narrow gap
NARROW = CouetteCell(1.0, 1.0 + 1e-6, 1.0)


def _rep_stress(cell, G):
    return float(cell.stress_constant("representative")) * G


def test_narrow_gap_steady_equals_homogeneous_flow_curve():
    for s_rep in (1.2, 3.0, 40.0):
        G = s_rep / float(NARROW.stress_constant("representative"))
        r = steady_flow(ABRUPT, NARROW, [G], convention="representative")
        rate = (s_rep - 1.0) / ETA                                      # the homogeneous steady rate
        assert float(r.apparent_rate[0]) == pytest.approx(rate, rel=1e-9)
        assert float(flow_curve(ABRUPT, [float(r.apparent_rate[0])])[0]) == pytest.approx(s_rep, rel=1e-9)
        # the inner-wall convention is first order in the gap: off by O(1e-6), still close
        ri = steady_flow(ABRUPT, NARROW, [G], convention="inner")
        assert float(ri.apparent_rate[0]) == pytest.approx((float(ri.apparent_stress[0]) - 1) / ETA, rel=1e-5)


@pytest.mark.parametrize("material", [ABRUPT, Material(MU, ETA, Linear(0.5, 0.25))])
def test_narrow_gap_creep_equals_homogeneous_creep(material):
    s_rep = 1.6
    G = s_rep / float(NARROW.stress_constant("representative"))
    times = [0.3, 1.2, 5.0]
    r = couette_creep(material, NARROW, G, times, convention="representative")
    ref = creep(material, s_rep, times)
    assert np.allclose(np.asarray(r.apparent_strain, float), np.asarray(ref.strain, float), rtol=1e-9, atol=0)
    assert np.allclose(np.asarray(r.apparent_rate, float), np.asarray(ref.strain_rate, float), rtol=1e-9, atol=0)
    assert float(r.apparent_stress[0]) == pytest.approx(s_rep, rel=1e-15)


# ----------------------------------------------------------------------------- bad input and the CLI
@pytest.mark.parametrize("args", [(0.02, 0.01, 0.05), (0.01, 0.01, 0.05), (0.01, 0.02, 0.0), (0.01, 0.02, -1),
                                  (float("nan"), 0.02, 0.05), (0.01, float("inf"), 0.05), ("x", 0.02, 0.05)])
def test_bad_cell(args):
    with pytest.raises(InvalidParameter):
        CouetteCell(*args)


def test_bad_inputs():
    with pytest.raises(InvalidParameter, match="convention"):
        steady_flow(ABRUPT, CELL, [1e-3], convention="outer")
    with pytest.raises(InvalidParameter, match="torque"):
        steady_flow(ABRUPT, CELL, [float("nan")])
    with pytest.raises(InvalidParameter, match="CouetteCell"):
        steady_flow(ABRUPT, (0.01, 0.02, 0.05), [1e-3])
    with pytest.raises(InvalidParameter, match="eta = 0"):
        steady_flow(Material(MU, 0, Heaviside(UY)), CELL, [GAMMA])
    with pytest.raises(InvalidParameter, match="radius"):
        velocity_profile(ABRUPT, CELL, GAMMA, [0.03])
    with pytest.raises(InvalidParameter):
        couette_creep(ABRUPT, CELL, GAMMA, [-1.0])
    with pytest.raises(InvalidParameter):
        couette_history(ABRUPT, CELL, [(1.0, GAMMA), (0.5, 0.0)], [1.0])
    with pytest.raises(InvalidParameter, match="t_load"):
        couette_recovery(ABRUPT, CELL, GAMMA, 0.0, [1.0])


def _cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


CLI_MAT = ["--U_Y", str(UY), "--mu", str(MU), "--eta", str(ETA), "--R1", "0.01", "--R2", "0.02", "--H", "0.05"]


def test_cli_steady_and_creep(capsys):
    code, out, err = _cli(capsys, "couette", *CLI_MAT, "--torque", f"0.00002,{GAMMA!r}", "--json")
    assert code == 0, err
    rec = json.loads(out)
    assert {"torque", "rotation_rate", "flowing_radius"} <= set(rec[0])
    assert rec[0]["rotation_rate"] == 0.0 and rec[0]["flowing_radius"] == 0.01
    assert rec[1]["flowing_radius"] == pytest.approx(math.sqrt(3) * 0.01, rel=1e-15)
    assert rec[1]["rotation_rate"] == pytest.approx(float(steady_flow(ABRUPT, CELL, [GAMMA]).rotation_rate[0]),
                                                    rel=1e-15)
    code, out, err = _cli(capsys, "couette", *CLI_MAT, "--creep-torque", repr(GAMMA), "--time", "0:2:3", "--json")
    assert code == 0, err
    rec = json.loads(out)
    assert [r["time"] for r in rec] == [0.0, 1.0, 2.0]
    assert {"time", "angle", "rotation_rate", "flowing_radius"} <= set(rec[0])
    want = couette_creep(ABRUPT, CELL, GAMMA, [1.0])
    assert rec[1]["angle"] == pytest.approx(float(want.angle[0]), rel=1e-15)
    assert rec[0]["angle"] == 0.0
    code, out, err = _cli(capsys, "couette", *CLI_MAT, "--creep-torque", repr(GAMMA), "--time", "3,9", "--t-load", "2",
                          "--json")
    assert code == 0, err
    rec = json.loads(out)
    want = couette_recovery(ABRUPT, CELL, GAMMA, 2.0, [3.0, 9.0])
    assert [r["angle"] for r in rec] == pytest.approx([float(x) for x in want.angle], rel=1e-15)
    assert [r["torque"] for r in rec] == [0.0, 0.0]


@pytest.mark.parametrize("extra", [["--R2", "0.005"], ["--H", "0"], ["--torque", "1", "--creep-torque", "1"], [],
                                   ["--creep-torque", "1"], ["--torque", "1", "--time", "1"]])
def test_cli_errors(capsys, extra):
    argv = list(CLI_MAT)
    for k in range(0, len(extra), 2):
        if extra[k] in argv:
            i = argv.index(extra[k])
            argv[i + 1] = extra[k + 1]
            extra_k = []
        else:
            extra_k = extra[k:k + 2]
        argv += extra_k
    code, out, err = _cli(capsys, "couette", *argv)
    assert code == 2 and err.startswith("vep: error:") and err.count("\n") == 1
