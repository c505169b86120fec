"""Creep under constant stress: closed forms against independent routes.

Independent references used here (none of them shares code with vep_exact.creep):
* t(U) = lambda int dU / ((s - U)(1 - h(U))) and eps(U) = int dU/(1 - h) by
  mpmath quad in the variable U at 40 digits, with h written from its definition;
* mpmath odefun (Taylor series) of the ODE system for analytic h;
* sympy dsolve / apart for the Heaviside and Linear closed forms;
* limiting cases (eta -> 0, sigma << mu U_Y).
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

from vep_exact.context import FLOAT64, mp
from vep_exact.creep import creep, effective_viscosity, long_time_rate, stress_difference, yield_time
from vep_exact.errors import InvalidParameter
from vep_exact.material import Material
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2

YIELDS = {
    "heaviside": Heaviside(1.0),
    "linear": Linear(1.0, 0.75),
    "linear0": Linear(1.0, 0.0),
    "power1": PowerLaw(1.0, 1),
    "power2": PowerLaw(1.0, 2),
    "power3.5": PowerLaw(1.0, 3.5),
    "power0.5": PowerLaw(1.0, 0.5),
    "sin2": Sin2(1.0),
}
CLOSED = ["heaviside", "linear", "linear0", "power1", "power2"]
GENERIC = ["power3.5", "power0.5", "sin2"]


def _h_ref(name, M):
    """h(U) for 0 <= U <= U_Y = 1 written from the definitions (mpmath context M)."""
    if name == "heaviside":
        return lambda u: M.one if u >= 1 else M.zero
    if name == "linear":
        return lambda u: M.zero if u <= M.mpf("0.75") else (u - M.mpf("0.75")) / M.mpf("0.25")
    if name in ("linear0", "power1"):
        return lambda u: u
    if name == "power2":
        return lambda u: u ** 2
    if name == "power3.5":
        return lambda u: u ** M.mpf("3.5")
    if name == "power0.5":
        return lambda u: M.sqrt(u)
    if name == "sin2":
        return lambda u: M.sin(M.pi * u / 2) ** 2
    raise KeyError(name)


def _rel(a, b, floor=1e-300):
    """Relative error, divided by the conditioning allowance of exp(-x): values like
    e^-500 cannot be closer than 500 ulp to the exact one (the time itself is rounded)."""
    a = np.asarray([float(x) for x in np.ravel(a)])
    bm = [abs(mpmath.mpf(x)) for x in np.ravel(b)]
    b = np.asarray([float(x) for x in np.ravel(b)])
    cond = np.array([max(1.0, float(-mpmath.log(x)) / 300) if 0 < x < 1e-300 * 1e300 * 1e-100 else 1.0 for x in bm])
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), floor) / cond))


def _rel_mp(a, b):
    return max(abs(x - y) / max(abs(y), mpmath.mpf(10) ** -300) for x, y in zip(a, b))


# ---------------------------------------------------------------- independent reference: quadrature in U
@pytest.mark.parametrize("name", list(YIELDS))
@pytest.mark.parametrize("ratio", ["0.5", "0.9", "1", "1.5", "3"])
def test_against_quadrature_of_t_of_U(name, ratio):
    M = mpmath.MPContext()
    M.dps = 40
    h = _h_ref(name, M)
    mu, eta = M.mpf(2), M.mpf(3)
    lam = eta / mu
    s = M.mpf(ratio)
    sigma = mu * s
    Uy = {"heaviside": 1, "linear": M.mpf("0.75")}.get(name, 0)
    A = min(s, M.one)
    if name == "heaviside" and s > 1:
        targets = [M.mpf("0.3"), M.mpf("0.9"), M.mpf("0.999")]
    else:
        targets = [A * f for f in (M.mpf("0.3"), M.mpf("0.8"), M.mpf("0.99"), 1 - M.mpf("1e-6"))]
    mat = Material(2.0, 3.0, YIELDS[name])

    def t_of(u):
        pts = [M.zero] + ([M.mpf(Uy)] if 0 < Uy < u else []) + [u]
        return lam * M.quad(lambda x: 1 / ((s - x) * (1 - h(x))), pts)

    def e_of(u):
        pts = [M.zero] + ([M.mpf(Uy)] if 0 < Uy < u else []) + [u]
        return M.quad(lambda x: 1 / (1 - h(x)), pts)

    times = [t_of(u) for u in targets]
    tf = [float(t) for t in times]
    for ctx in (FLOAT64, mp(30)):
        if ctx.is_mp:
            r = creep(mat, M.nstr(sigma, 40), [M.nstr(t, 40) for t in times], ctx=ctx)
            slack = [0.0] * len(targets)
            tol = 1e-25
        else:
            r = creep(mat, float(sigma), tf, ctx=ctx)
            tol = 1e-13
            # float64 reads sigma and the times rounded: allow for their effect on U
            slack = [float(abs((s - u) * (1 - h(u)) / lam * (times[k] - M.mpf(tf[k]))) / u)
                     + float(abs(M.mpf(float(sigma)) - sigma) / sigma) * 1e3 for k, u in enumerate(targets)]
        for k, u in enumerate(targets):
            e_ref = e_of(u)
            rate_ref = (s - u) / lam
            assert abs(M.mpf(r.U[k]) - u) / u <= tol + 2 * slack[k], (ctx, k)
            assert abs(M.mpf(r.strain[k]) - e_ref) / e_ref <= 10 * tol + 4 * slack[k] * float(u / e_ref), (ctx, k)
            assert abs(M.mpf(r.strain_rate[k]) - rate_ref) / rate_ref <= 10 * tol + 4 * slack[k] * float(u / (s - u)), (ctx, k)


# ---------------------------------------------------------------- forward integration with odefun
@pytest.mark.parametrize("name", ["power2", "sin2", "linear0", "power3.5"])
@pytest.mark.parametrize("ratio", ["0.6", "1.4"])
def test_against_odefun(name, ratio):
    M = mpmath.MPContext()
    M.dps = 20
    h = _h_ref(name, M)
    s, lam = M.mpf(ratio), M.mpf(1)
    # start slightly above 0 (U^3.5 is not analytic at 0): state from the library at t = 0.05
    t0 = M.mpf("0.05")
    mat = Material(1.0, 1.0, YIELDS[name])
    r0 = creep(mat, ratio, [t0], dps=30)
    F = lambda t, y: [(s - y[0]) * (1 - h(y[0])) / lam, (s - y[0]) / lam]  # noqa: E731
    sol = M.odefun(F, t0, [M.mpf(r0.U[0]), M.mpf(r0.strain[0])])
    times = [M.mpf(x) for x in ("0.4", "1.5")]
    r = creep(mat, ratio, [str(t) for t in times], dps=30)
    for k, t in enumerate(times):
        U, e = sol(t)
        assert abs(M.mpf(r.U[k]) - U) / U < 1e-17
        assert abs(M.mpf(r.strain[k]) - e) / e < 1e-17


# ---------------------------------------------------------------- float64 vs mp(50), hard regimes
RATIOS = [0.5, 1 - 1e-12, 1.0, 1 + 1e-12, 1.5, 3.0]


@pytest.mark.parametrize("name", CLOSED)
@pytest.mark.parametrize("lam", [1e-8, 1.0, 1e8])
def test_float64_vs_mp50_closed(name, lam):
    mu = 3.0
    mat = Material(mu, lam * mu, YIELDS[name])
    times = [x * lam for x in (0.0, 1e-9, 1e-3, 0.3, 1.0, 3.0, 30.0, 1e3, 1e6)]
    for ratio in RATIOS:
        sigma = ratio * mu * 1.0
        a = creep(mat, sigma, times)
        b = creep(mat, sigma, times, dps=50)
        for fa, fb in ((a.U, b.U), (a.strain_rate, b.strain_rate), (a.strain, b.strain)):
            assert _rel(fa, fb) <= 1e-13, (name, lam, ratio)


@pytest.mark.parametrize("name", GENERIC)
def test_float64_vs_mp50_generic(name):
    lam = 1e-3
    mat = Material(1.0, lam, YIELDS[name])
    times = [x * lam for x in (0.0, 1e-9, 1e-3, 0.3, 3.0, 1e3, 1e6)]
    for ratio in (0.5, 1 - 1e-12, 1 + 1e-12, 2.0):
        a = creep(mat, ratio, times)
        b = creep(mat, ratio, times, dps=50)
        for fa, fb in ((a.U, b.U), (a.strain_rate, b.strain_rate), (a.strain, b.strain)):
            assert _rel(fa, fb) <= 1e-13, (name, ratio)


@pytest.mark.parametrize("name", list(YIELDS))
def test_mp_d_vs_2d(name):
    mat = Material("1.3", "0.7", YIELDS[name])
    times = ["0", "0.01", "0.5", "2", "20"]
    ratios = ("0.8", "1", "1.000000000001", "1.7")
    if name in GENERIC:                       # quadrature route: slower in mp, keep the hard cases
        times, ratios = ["0", "0.01", "2"], ("1", "1.000000000001", "1.7")
    for ratio in ratios:
        sigma = str(1.3 * float(ratio)) if ratio != "1" else "1.3"
        a = creep(mat, sigma, times, dps=20)
        b = creep(mat, sigma, times, dps=40)
        for fa, fb in ((a.U, b.U), (a.strain_rate, b.strain_rate), (a.strain, b.strain)):
            assert _rel_mp(fa, fb) < mpmath.mpf(10) ** -17, (name, ratio)


# ---------------------------------------------------------------- closed forms re-derived with sympy
def test_heaviside_yield_time_long_time_rate_eta_eff_sympy():
    import sympy as sp
    t, lam, s, UY, mu, sig, eta = sp.symbols("t lambda s U_Y mu sigma eta", positive=True)
    U = sp.Function("U")
    sol = sp.dsolve(sp.Eq(lam * U(t).diff(t), s - U(t)), U(t), ics={U(0): 0}).rhs
    tY = sp.solve(sp.Eq(sol, UY), t)[0]
    # printed form: t_Y = -lambda log(1 - mu U_Y / sigma)
    assert sp.simplify(sp.expand_log(tY - (-lam * sp.log(1 - UY / s)), force=True)) == 0
    vals = {lam: sp.Rational(7, 3), s: sp.Rational(13, 10), UY: sp.Rational(9, 10)}
    mat = Material("1", "2.3333333333333333333333333333333333333333", Heaviside("0.9"))
    got = yield_time(mat, "1.3", dps=40)
    M = mpmath.MPContext()
    M.dps = 50
    assert abs(M.mpf(got) - M.mpf(str(sp.N(tY.subs(vals), 45)))) < M.mpf(10) ** -37
    # long-time rate (sigma - mu U_Y)/eta and the printed eta_eff = eta / (1 - mu U_Y / sigma)
    m2 = Material("2", "5", Heaviside("0.9"))
    rate = long_time_rate(m2, "3", dps=40)
    assert abs(M.mpf(rate) - (3 - 2 * M.mpf("0.9")) / 5) < M.mpf(10) ** -38
    eeff = effective_viscosity(m2, "3", dps=40)
    printed = sp.N((eta / (1 - mu * UY / sig)).subs({eta: 5, mu: 2, UY: sp.Rational(9, 10), sig: 3}), 45)
    assert abs(M.mpf(eeff) - M.mpf(str(printed))) < M.mpf(10) ** -37
    # negative stress: the printed form holds with |sigma| (eta_eff > 0, rate < 0)
    assert abs(M.mpf(effective_viscosity(m2, "-3", dps=40)) - M.mpf(str(printed))) < M.mpf(10) ** -37
    assert long_time_rate(m2, "-3", dps=40) == -rate
    assert effective_viscosity(m2, 1.8) == math.inf          # sigma = mu U_Y exactly: flow stops
    assert effective_viscosity(m2, 1.0) == math.inf
    assert yield_time(m2, 1.8) is None


def test_linear_closed_inverse_sympy():
    """kappa = int_w^w0 dw/(w (w+g)) inverts to w = w0 e^{-g kappa}/(1 + w0 kappa (1-e^{-g kappa})/(g kappa))."""
    import sympy as sp
    w, w0, g, k, x = sp.symbols("w w0 g kappa x", positive=True)
    kap = sp.integrate(1 / (x * (x + g)), (x, w, w0))
    winv = w0 * sp.exp(-g * k) / (1 + w0 * k * (1 - sp.exp(-g * k)) / (g * k))
    res = kap.subs(w, winv) - k
    M = mpmath.MPContext()
    M.dps = 40
    for vals in ({w0: sp.Rational(3, 7), g: sp.Rational(1, 9), k: sp.Rational(5, 2)},
                 {w0: sp.Rational(1, 2), g: sp.Rational(10, 1), k: sp.Rational(1, 30)},
                 {w0: sp.Rational(2, 1), g: sp.Rational(1, 10**8), k: sp.Rational(40, 1)}):
        assert abs(M.mpf(str(sp.N(res.subs(vals), 40)))) < M.mpf(10) ** -35
    # the n = 2 partial fractions used by the power-law solver
    u, s_, Y = sp.symbols("u s Y", positive=True)
    lhs = 1 / ((s_ - u) * (Y - u) * (Y + u))
    rhs = 1 / (2 * Y) / ((s_ - u) * (Y - u)) + 1 / (2 * Y * (s_ + Y)) * (1 / (s_ - u) + 1 / (Y + u))
    assert sp.simplify(lhs - rhs) == 0


def test_heaviside_explicit_formulas():
    mat = Material(2.0, 6.0, Heaviside(0.5))       # lambda = 3, mu U_Y = 1
    sigma = 1.5
    tY = -3 * math.log(1 - 1 / 1.5)
    times = [0.5 * tY, tY, tY + 4.0]
    r = creep(mat, sigma, times, dps=30)
    M = r.ctx.mp
    s = M.mpf("0.75")
    t0 = M.mpf(times[0])
    assert abs(r.U[0] - s * (1 - M.exp(-t0 / 3))) < 1e-29
    assert abs(r.yield_time - 3 * M.log(3)) < 1e-29
    t2 = M.mpf(times[2])
    assert r.U[2] == M.mpf("0.5")
    assert abs(r.strain_rate[2] - M.mpf("0.5") / 6) < 1e-29
    assert abs(r.strain[2] - (M.mpf("0.5") + (t2 - 3 * M.log(3)) * M.mpf("0.5") / 6)) < 1e-28


# ---------------------------------------------------------------- limits
@pytest.mark.parametrize("name", list(YIELDS))
def test_eta_to_zero_limit(name):
    yf = YIELDS[name]
    inst = creep(Material(1.0, 0.0, yf), 0.6, [0.0, 1.0])
    small = creep(Material(1.0, 1e-14, yf), 0.6, [1.0])
    assert inst.U[0] == 0.0
    assert abs(float(inst.U[1]) - float(small.U[0])) < 1e-12
    assert inst.strain_rate[1] == 0
    assert abs(float(inst.strain[1]) - float(small.strain[0])) < 1e-9


@pytest.mark.parametrize("name", list(YIELDS))
def test_eta_zero_below_yield_is_a_step_with_a_finite_rate(name):
    """Below the yield stress the jump at t = 0 is a step of U and strain; no rate is infinite."""
    inst = creep(Material(1.0, 0.0, YIELDS[name]), 0.6, [0.0, 0.0, 1.0])
    assert np.all(np.isfinite(np.asarray(inst.strain_rate, float))) and inst.strain_rate[0] == 0
    assert inst.strain[0] == 0 and inst.U[0] == 0 and float(inst.U[2]) == pytest.approx(0.6, rel=1e-15)


@pytest.mark.parametrize("name", list(YIELDS))
def test_eta_zero_at_or_above_yield_is_refused_as_unbounded(name):
    """sigma >= mu U_Y with eta = 0: the flow is unbounded, said in one line (not inf strain and rate)."""
    yf = YIELDS[name]
    for sigma in (1.4, float(yf.U_Y_in(FLOAT64)) if not yf.abrupt else 1.4):
        with pytest.raises(InvalidParameter) as exc:
            creep(Material(1.0, 0.0, yf), sigma, [0.0, 1.0])
        msg = str(exc.value)
        assert "unbounded" in msg and "eta > 0" in msg and "\n" not in msg


@pytest.mark.parametrize("name", ["power1", "power2", "sin2", "power3.5"])
def test_small_stress_is_elastic(name):
    """sigma << mu U_Y: U = s (1 - exp(-t/lambda)) up to O(s^(n+1)) (h(U) = O(U^n))."""
    mat = Material(1.0, 2.0, YIELDS[name])
    s = 1e-4
    t = [0.5, 2.0, 10.0]
    r = creep(mat, s, t)
    el = np.array([s * -math.expm1(-x / 2) for x in t])
    n = {"power1": 1, "power2": 2, "sin2": 2, "power3.5": 3.5}[name]
    assert np.max(np.abs(np.asarray(r.U, float) - el) / el) < 10 * s ** n


def test_below_at_above_yield_heaviside():
    mat = Material(1.0, 1.0, Heaviside(1.0))
    for ratio, flows in ((1 - 1e-12, False), (1.0, False), (1 + 1e-12, True)):
        r = creep(mat, ratio, [1e6])
        if flows:
            g = ratio - 1.0                     # exact (Sterbenz): the float ratio is not 1 + 1e-12
            assert abs(float(r.strain_rate[0]) - g) / g < 1e-15
            assert r.yield_time is not None
            assert abs(r.yield_time - math.log1p(1 / g)) < 1e-15 * 28
            assert abs(float(r.effective_viscosity) * g / ratio - 1) < 1e-15
        else:
            assert r.yield_time is None
            assert r.strain_rate[0] == 0.0
            assert r.effective_viscosity == math.inf


def test_stress_difference_exact():
    # sigma - mu X where mu X is not representable: exact value from fractions
    from fractions import Fraction

    sigma, mu, X = 0.30000000000000004, 3.0, 0.1
    exact = Fraction(sigma) - Fraction(mu) * Fraction(X)
    assert stress_difference(FLOAT64, sigma, mu, X) == float(exact)
    got = stress_difference(mp(30), "1.000000000001", "1", "1")
    M = mpmath.MPContext()
    M.dps = 60
    assert abs(M.mpf(got) - M.mpf("1e-12")) < M.mpf(10) ** -40


def test_symmetry_and_unloading():
    mat = Material(1.0, 1.0, Linear(1.0, 0.3))
    t = [0.0, 0.2, 1.0, 3.0]
    a = creep(mat, 1.2, t, U0=-0.4)
    b = creep(mat, -1.2, t, U0=0.4)
    assert np.allclose(np.asarray(a.U, float), -np.asarray(b.U, float), rtol=0, atol=1e-16)
    assert np.allclose(np.asarray(a.strain, float), -np.asarray(b.strain, float), rtol=0, atol=1e-15)
    # unloading from U0 = -0.4 under sigma = 1.2: elastic until U = 0 at t = log(1 + 0.4/1.2)
    M = mpmath.MPContext()
    M.dps = 40
    t0 = M.log1p(M.mpf("0.4") / M.mpf("1.2"))
    r = creep(mat, "1.2", [M.nstr(t0 / 2, 40), M.nstr(t0, 40)], U0="-0.4", dps=30)
    assert abs(M.mpf(r.U[0]) - (M.mpf("1.2") - M.mpf("1.6") * M.exp(-t0 / 2))) < 1e-28
    assert abs(M.mpf(r.U[1])) < 1e-28
    assert abs(M.mpf(r.strain[1]) - M.mpf("0.4")) < 1e-28


def test_recovery_at_zero_stress():
    mat = Material(2.0, 1.0, Sin2(1.0))
    r = creep(mat, 0.0, [0.0, 0.5, 2.0], U0=0.7)
    lam = 0.5
    for k, t in enumerate([0.0, 0.5, 2.0]):
        assert abs(float(r.U[k]) - 0.7 * math.exp(-t / lam)) < 1e-16
        assert abs(float(r.strain[k]) - (0.7 * math.exp(-t / lam) - 0.7)) < 1e-16
    assert r.yield_time is None and r.onset_time is None


def test_heaviside_from_saturation():
    mat = Material(1.0, 2.0, Heaviside(1.0))
    r = creep(mat, 1.5, [0.0, 4.0], U0=1.0)
    assert float(r.yield_time) == 0.0
    assert float(r.U[1]) == 1.0 and abs(float(r.strain[1]) - 1.0) < 1e-15


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, match", [
    (dict(sigma_app=float("nan"), times=[1.0]), "sigma_app"),
    (dict(sigma_app=float("inf"), times=[1.0]), "sigma_app"),
    (dict(sigma_app="abc", times=[1.0]), "sigma_app"),
    (dict(sigma_app=1.0, times=[-1.0]), "times"),
    (dict(sigma_app=1.0, times=[2.0, 1.0]), "non-decreasing"),
    (dict(sigma_app=1.0, times=[float("nan")]), "times"),
    (dict(sigma_app=1.0, times=[]), "times"),
    (dict(sigma_app=1.0, times=[1.0], U0=float("nan")), "U0"),
])
def test_bad_input(kwargs, match):
    mat = Material(1.0, 1.0, Heaviside(1.0))
    with pytest.raises(InvalidParameter, match=match):
        creep(mat, **kwargs)


def test_bad_material():
    with pytest.raises(InvalidParameter, match="material"):
        creep("foam", 1.0, [1.0])


# ---------------------------------------------------------------- the numerical reference (ODE with events)
@pytest.mark.parametrize("name", ["heaviside", "linear", "power2", "power3.5", "sin2"])
@pytest.mark.parametrize("ratio, U0", [(0.7, 0.0), (1.6, 0.0), (-1.4, 0.5)])
def test_against_reference_ode(name, ratio, U0):
    from vep_exact.reference import creep_reference

    mat = Material(2.0, 1.0, YIELDS[name])
    times = [0.0, 0.1, 0.4, 1.0, 2.5, 6.0]
    ref = creep_reference(mat, 2.0 * ratio, times, U0=U0, rtol=1e-12)
    r = creep(mat, 2.0 * ratio, times, U0=U0)
    scale = max(abs(ratio), 1.0)
    assert np.max(np.abs(np.asarray(ref.U, float) - np.asarray(r.U, float))) < 1e-8 * scale
    assert np.max(np.abs(np.asarray(ref.strain_rate, float) - np.asarray(r.strain_rate, float))) < 1e-7 * scale
    assert np.max(np.abs(np.asarray(ref.strain, float) - np.asarray(r.strain, float))) < 1e-7 * (1 + 6 * scale)


# ---------------------------------------------------------------- phase diagram
def test_phase_trajectory_lies_on_the_stress_line():
    from vep_exact.phase import crossover_lines, phase_trajectory

    mat = Material(2.0, 0.5, Linear(1.0, 0.4))
    r = creep(mat, 3.0, np.linspace(0, 5, 41))
    tr = phase_trajectory(mat, r)
    # sigma = mu U + eta rate  <=>  Wi_M = sigma/mu - U
    assert np.max(np.abs(tr.Wi - (1.5 - tr.U))) < 1e-14
    lines = crossover_lines(mat, [0.0, 1.0, 8.0])
    assert np.allclose(lines["U_elastic_fluid"], [0.0, 0.25, 2.0])
    assert lines["rate_plastic_fluid"] == 4.0          # eta rate = mu U_Y
    # the final state (plastic flow at U_Y, Wi_M = 0.5) is on the plastic side of Wi_M = U_Y
    assert abs(tr.U[-1] - 1.0) < 1e-6 and abs(tr.Wi[-1] - 0.5) < 1e-6


def test_plot_phase_if_matplotlib():
    import matplotlib

    matplotlib.use("Agg")
    from vep_exact.phase import plot_phase

    mat = Material(1.0, 1.0, Heaviside(1.0))
    ax = plot_phase(mat, creep(mat, 2.0, np.linspace(0, 3, 20)), creep(mat, 0.5, np.linspace(0, 3, 20)))
    assert len(ax.lines) >= 4


# ---------------------------------------------------------------- CLI
def test_cli_creep_json(capsys):
    import json

    from vep_exact.cli import main

    rc = main(["creep", "--yield", "heaviside", "--U_Y", "0.05", "--mu", "100", "--eta", "10",
               "--stress", "7", "--time", "0:2:5", "--json"])
    assert rc == 0
    recs = json.loads(capsys.readouterr().out)   # an array of records, each with the whole creep's results
    whole = {"yield_time", "onset_time", "long_time_rate", "effective_viscosity"}
    assert [set(r) for r in recs] == [{"time", "U", "strain_rate", "strain"} | whole] * 5
    assert all({k: r[k] for k in whole} == {k: recs[0][k] for k in whole} for r in recs)
    out = recs[0]
    assert abs(out["yield_time"] - (-0.1 * math.log(1 - 5 / 7))) < 1e-15
    assert abs(out["effective_viscosity"] - 10 / (1 - 5 / 7)) < 1e-12
    assert abs(recs[-1]["strain_rate"] - 0.2) < 1e-15
    rc = main(["creep", "--yield", "linear", "--U_Y", "1", "--U_y", "0.5", "--eta", "1", "--stress", "0.8",
               "--time", "1,10", "--json"])
    out = json.loads(capsys.readouterr().out)[0]
    assert out["yield_time"] is None and out["effective_viscosity"] == "inf" and out["long_time_rate"] == 0.0


def test_cli_creep_dps_and_errors(capsys):
    from vep_exact.cli import main

    assert main(["creep", "--yield", "power", "--U_Y", "1", "--n", "2", "--eta", "1", "--stress", "1.5",
                 "--time", "1", "--dps", "30", "--csv"]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[:2] == ["# units: time=s,U=1,strain_rate=1/s,strain=1", "time,U,strain_rate,strain"]
    assert "# effective_viscosity=3.0" in text
    for bad in (["--stress", "nan", "--time", "1"], ["--stress", "1", "--time", "2,1"],
                ["--stress", "1", "--time", "-1"], ["--stress", "x", "--time", "1"]):
        assert main(["creep", "--yield", "heaviside", "--U_Y", "1", "--eta", "1"] + bad) == 2
        err = capsys.readouterr().err
        assert err.startswith("vep: error:") and len(err.strip().splitlines()) == 1


def test_custom_yield_uses_the_quadrature_route():
    from vep_exact.families.custom import CustomYield

    custom = Material(1.0, 1.0, CustomYield("Min(1, (Abs(U)/0.8)**3)"))
    power = Material(1.0, 1.0, PowerLaw(0.8, 3))
    t = [0.0, 0.5, 2.0, 10.0]
    for s in (0.6, 1.2):
        a, b = creep(custom, s, t), creep(power, s, t)
        assert _rel(a.U, b.U) < 1e-12 and _rel(a.strain_rate[:-1], b.strain_rate[:-1]) < 1e-9
        assert _rel(a.strain, b.strain) < 1e-9


def test_approach_to_saturation_is_not_on_the_time_scale_lambda():
    """Paper: U 'saturates to U_Y ... over a characteristic time lambda'.  For the Linear h
    the distance U_Y - U decays like exp(-t (s - U_Y) / (lambda (U_Y - U_y))) (derived from
    the partial fractions), i.e. on a time scale that diverges at the yield stress; for the
    Heaviside h, U_Y is reached in the finite time -lambda log(1 - mu U_Y/sigma)."""
    mat = Material(1.0, 2.0, Linear(1.0, 0.75))          # lambda = 2, a = 0.25
    for s in (1.1, 1.5):
        t1 = 25 / ((s - 1) / 0.5)                          # (U_Y - U) ~ e^-25: well resolved at 60 digits
        r = creep(mat, s, [t1, t1 + 1.0], dps=60)
        M = r.ctx.mp
        rate = M.log((1 - r.U[0]) / (1 - r.U[1]))
        expected = (M.mpf(s) - 1) / (2 * M.mpf("0.25"))
        assert abs(rate - expected) < 1e-9 * expected     # corrections are O(e^-25)


@pytest.mark.parametrize("yf", [Linear(1.0, 0.5), PowerLaw(1.0, 1)])
@pytest.mark.parametrize("sigma, U0", [(2.0, 1.3), (-2.0, -1.3), (1.2, 1.5)])
def test_from_above_saturation_against_reference_ode(yf, sigma, U0):
    """h > 1 above U_Y (Linear, PowerLaw n=1): U relaxes back to U_Y while loading."""
    from vep_exact.reference import creep_reference

    mat = Material(1.0, 1.0, yf)
    t = [0.0, 0.1, 0.5, 2.0, 6.0]
    ref = creep_reference(mat, sigma, t, U0=U0, rtol=1e-12)
    r = creep(mat, sigma, t, U0=U0)
    assert np.max(np.abs(np.asarray(ref.U, float) - np.asarray(r.U, float))) < 1e-9
    assert np.max(np.abs(np.asarray(ref.strain, float) - np.asarray(r.strain, float))) < 1e-9
    b = creep(mat, sigma, t, U0=U0, dps=40)
    for fa, fb in ((r.U, b.U), (r.strain_rate, b.strain_rate), (r.strain, b.strain)):
        assert _rel(fa, fb, floor=1e-300) <= 1e-13


def test_from_above_saturation_unsupported():
    with pytest.raises(InvalidParameter, match="above"):
        creep(Material(1.0, 1.0, PowerLaw(1.0, 2)), 2.0, [1.0], U0=1.2)


def test_phase_trajectory_of_a_pair_and_bad_input():
    from vep_exact.phase import phase_trajectory
    from vep_exact.stress_history import stress_oscillation

    mat = Material(1.0, 1.0, Heaviside(1.0))
    osc = stress_oscillation(mat, 2.0, 1.0)
    U, R, _ = osc.evaluate(np.linspace(0, 2 * math.pi, 30))
    tr = phase_trajectory(mat, (R, U))
    assert np.max(np.abs(tr.U)) <= 1.0 + 1e-15        # the cycle stays within |U| <= U_Y
    assert np.all(np.abs(tr.Wi + tr.U - 2.0 * np.sin(np.linspace(0, 2 * math.pi, 30))) < 1e-12)
    with pytest.raises(InvalidParameter, match="strain_rate"):
        phase_trajectory(mat, object())


def test_subnormal_stress_from_a_prepared_state():
    """sigma = -5e-324 from U0 = 0.5: elastic relaxation through 0 towards -5e-324 (no overflow in the duration)."""
    from vep_exact import Heaviside, Material
    from vep_exact.creep import creep

    m = Material(1.0, 1.0, Heaviside(1.0))
    r = creep(m, -5e-324, [0.0, 1.0, 800.0], U0=0.5)
    assert float(r.U[1]) == pytest.approx(0.5 * math.exp(-1.0), rel=1e-14)
    assert float(r.strain[2]) == pytest.approx(-0.5, rel=1e-14)


def test_stress_scenes_name_no_family_class():
    """The stress-controlled scenes ask the yield function through its protocol (no family type switch)."""
    import ast
    import inspect

    import vep_exact.creep
    import vep_exact.stress_history
    import vep_exact.stress_segments

    families = {"Heaviside", "Linear", "PowerLaw", "Sin2", "CustomYield"}
    for mod in (vep_exact.creep, vep_exact.stress_history, vep_exact.stress_segments):
        tree = ast.parse(inspect.getsource(mod))
        used = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
        used |= {a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) for a in n.names}
        assert not used & families, (mod.__name__, used & families)


def test_stress_segment_is_frozen_and_checks_its_kind():
    import dataclasses

    from vep_exact.stress_segments import Segment, stationary_segment

    seg = stationary_segment(FLOAT64, 1.0, 0.5)
    assert seg.kind == "stationary" and seg.t1 == math.inf
    U, rate, strain = seg.evaluate(np.array([1.0, 3.0]))
    assert list(U) == [0.5, 0.5] and list(rate) == [0.0, 0.0] and list(strain) == [0.0, 0.0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        seg.t1 = 2.0
    with pytest.raises(InvalidParameter, match="kind"):
        Segment("sliding", 0.0, 1.0, 0.0, seg.evaluate)
