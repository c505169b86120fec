"""Property-based verification across modules (hypothesis).

Every property holds the exact code against an independent route:

* the numerical reference :mod:`vep_exact.reference` (ODE with events, no
  closed form shared), with an error scaled by the reference tolerance;
* invariants of the exact periodic cycle (periodicity, U(t + T/2) = -U(t),
  continuity at every joint, energy balance: dissipated energy per cycle =
  loop area = pi gamma^2 G'' >= 0, G' <= mu, G'' >= eta omega) computed by
  quadrature of the sampled time signal, not by the moduli code;
* float64 against mp, and mp at d digits against 2d digits;
* random valid CustomYield functions (piecewise-linear ramps, clipped powers)
  against the built-in yield function they equal, and against the reference.

Default profile 'ci' (tests/conftest.py) is fast; the thorough run is
``VEP_HYPOTHESIS_PROFILE=thorough python -m pytest tests/test_properties.py``
(see bench/README.md for its measured run time).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import Phase, assume, given, settings
from hypothesis import strategies as st

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2, leg, mp
from vep_exact.errors import NoConvergence
from vep_exact.stitch import strain_history

from vep_exact import reference as ref  # noqa: E402


#: expensive properties do not shrink (a failing example is printed as found)
NO_SHRINK = (Phase.explicit, Phase.reuse, Phase.generate)


def _examples(fraction):
    """A share of the active profile's max_examples (expensive properties), at least 3."""
    return max(3, int(settings.default.max_examples * fraction))


# ----------------------------------------------------------------------------- strategies
U_Y_s = st.floats(1e-3, 2.0)


@st.composite
def yield_functions(draw, kinds=("heaviside", "linear", "power", "power_int", "sin2")):
    kind = draw(st.sampled_from(kinds))
    UY = draw(U_Y_s)
    if kind == "heaviside":
        return Heaviside(UY)
    if kind == "linear":
        # tiny U_y/U_Y (an elastic piece below the rounding of the strain) is drawn too
        return Linear(UY, draw(st.one_of(st.just(0.0), st.floats(1e-6, 0.95), st.sampled_from([1e-20, 1e-300]))) * UY)
    if kind == "power":
        return PowerLaw(UY, draw(st.floats(0.3, 6.0)))
    if kind == "power_int":
        return PowerLaw(UY, draw(st.sampled_from([1, 2])))
    return Sin2(UY)


@st.composite
def materials(draw, kinds=("heaviside", "linear", "power", "power_int", "sin2"), min_eta=0.0):
    yf = draw(yield_functions(kinds))
    mu = draw(st.floats(0.1, 1e3))
    eta = draw(st.floats(min_eta, 10.0))
    return Material(mu, eta, yf)


CLOSED = ("heaviside", "linear", "power_int", "sin2")   # mp paths that are fast


def _leg_reference(yf, U0, inc, rtol=1e-11):
    """U after the strain ramp eps = inc * t, t in [0, 1], by ODE integration."""
    m = Material(1.0, 0.0, yf)
    r = ref.strain_history_reference(m, [0.0, 1.0], lambda t: inc * t, lambda t: inc, U0=U0, rtol=rtol)
    return float(r.U[-1])


# ----------------------------------------------------------------------------- imposed shear
@given(yf=yield_functions(), u0=st.floats(-1.5, 1.5), inc=st.floats(-8.0, 8.0))
@settings(max_examples=_examples(1.0))
def test_leg_against_reference(yf, u0, inc):
    """leg (closed forms, eq. gamma_(U) inverted) = integrated dU/deps = 1 - h(U) H(U deps)."""
    UY = yf.U_Y
    U0 = u0 * UY
    incr = inc * UY
    assume(abs(incr) > 1e-6 * UY)
    if yf.clipped:
        assume(abs(U0) <= UY)
    exact = float(leg(yf, U0, incr))
    num = _leg_reference(yf, U0, incr)
    assert abs(exact - num) <= 1e-8 * max(UY, abs(U0)), (exact, num)


@st.composite
def histories(draw):
    """Alternating turning points (strain units of U_Y), 2 to 6 legs."""
    n = draw(st.integers(1, 5))
    pts = [0.0]
    d = draw(st.sampled_from([1, -1]))
    for _ in range(n):
        pts.append(pts[-1] + d * draw(st.floats(0.05, 5.0)))
        d = -d
    return pts


@given(yf=yield_functions(), pts=histories())
@settings(max_examples=_examples(0.6))
def test_strain_history_against_reference(yf, pts):
    """U at every turning point of a piecewise-linear history: stitched Path = reference."""
    UY = yf.U_Y
    tp = [p * UY for p in pts]
    path = strain_history(yf, tp)
    times = np.arange(len(tp), dtype=float)
    eps_f = lambda t: float(np.interp(t, times, tp))

    def rate(t):
        k = min(int(math.floor(t)), len(tp) - 2)
        return tp[k + 1] - tp[k]
    r = ref.strain_history_reference(Material(1.0, 0.0, yf), times, eps_f, rate, rtol=1e-11)
    from vep_exact.stitch import turning_states
    exact = np.array([float(u) for u in turning_states(path)])
    assert np.max(np.abs(exact - r.U)) <= 1e-8 * UY


@given(yf=yield_functions(), pts=histories(), frac=st.floats(0.0, 1.0))
@settings(max_examples=_examples(1.0))
def test_path_continuity_at_joints(yf, pts, frac):
    """Each segment's closed form, evaluated at its own end, equals the next segment's start."""
    UY = yf.U_Y
    path = strain_history(yf, [p * UY for p in pts])
    segs = path.segments
    for a, b in zip(segs[:-1], segs[1:]):
        assert float(a.eps1) == pytest.approx(float(b.eps0), abs=1e-14 * max(UY, 1))
        end = float(a.U(a.eps1, yf))
        assert abs(end - float(b.U0)) <= 1e-12 * max(UY, abs(end))
        assert abs(float(b.U(b.eps0, yf)) - float(b.U0)) <= 1e-12 * max(UY, abs(float(b.U0)))
    # U from the arc-length parametrisation is continuous across breakpoints
    bps = np.asarray(path.breakpoints, dtype=float)
    for s in bps[1:-1]:
        h = 1e-9 * max(UY, 1.0)
        left, right = float(path.U_at_arc(s - h)), float(path.U_at_arc(s + h))
        assert abs(left - right) <= 4 * h + 1e-13 * UY
    # the elastic strain never leaves [-U_Y, U_Y] from rest for clipped h (saturation)
    arcs = frac * float(bps[-1])
    assert abs(float(path.U_at_arc(arcs))) <= UY * (1 + 1e-12)


# ----------------------------------------------------------------------------- the periodic cycle
import vep_exact as osc  # noqa: E402


def _gauss_period(cyc, nodes=20, panels=16):
    """Gauss-Legendre over one period split at every switch time of the exact cycle (composite).

    Returns (t, w, eps, U, stress, rate) arrays of float on the nodes.
    """
    T = float(cyc.period)
    t0 = -T / 4
    cuts = sorted({t0, t0 + T, *[float(x) for x in cyc.switch_times]})
    cuts = [c for c in cuts if t0 <= c <= t0 + T]
    x, w = np.polynomial.legendre.leggauss(nodes)
    ts, ws = [], []
    fine = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        if b > a:
            fine += list(zip(np.linspace(a, b, panels + 1)[:-1], np.linspace(a, b, panels + 1)[1:]))
    for a, b in fine:
        ts.append(0.5 * (a + b) + 0.5 * (b - a) * x)
        ws.append(0.5 * (b - a) * w)
    t = np.concatenate(ts)
    wt = np.concatenate(ws)
    _, eps, U, sig = cyc.sample(t)
    om = float(cyc.omega)
    g = float(cyc.gamma)
    rate = g * om * np.cos(om * t)
    return t, wt, np.asarray(eps, float), np.asarray(U, float), np.asarray(sig, float), rate


gammas = st.floats(0.05, 30.0)   # in units of U_Y
omegas = st.floats(0.01, 100.0)


def test_heaviside_cycle_sample_saturates():
    # regression: PeriodicCycle.U_up once treated the whole up-leg as elastic when U_m == U_y
    # (Heaviside above U_Y), so U exceeded U_Y
    """Heaviside cycle above yield: U(t) must stay in [-U_Y, U_Y] and equal leg() along the up-leg."""
    m = Material(1.0, 0.0, Heaviside(1.0))
    cyc = osc.periodic_cycle(m, 2.0, 1.0)
    t = np.linspace(-math.pi / 2, math.pi / 2, 9)
    _, eps, U, _ = cyc.sample(t)
    expected = [float(leg(m.yield_function, -1.0, float(e) + 2.0)) for e in eps]   # min(U + d eps, U_Y)
    assert np.max(np.abs(np.asarray(U, float) - expected)) <= 1e-14


@given(m=materials(), gr=gammas, om=omegas)
@settings(max_examples=_examples(1.0))
def test_cycle_invariants(m, gr, om):
    """Periodicity, U(t+T/2) = -U(t), fixed point of the half-cycle map, energy = loop area."""
    UY = m.U_Y
    g = gr * UY
    cyc = osc.periodic_cycle(m, g, om)
    T = float(cyc.period)
    Um = float(cyc.U_m)
    # fixed point of the half-cycle map: the up-leg from -U_m ends at +U_m
    assert abs(float(leg(m.yield_function, -Um, 2 * g)) - Um) <= 1e-12 * max(UY, g)
    assert 0 < Um <= min(g, UY) * (1 + 1e-14) or (not m.yield_function.clipped and Um <= g)
    ts = np.linspace(-0.3 * T, 1.1 * T, 37)
    _, _, U, s = cyc.sample(ts)
    _, _, U2, s2 = cyc.sample(ts + T)
    _, _, Uh, sh = cyc.sample(ts + T / 2)
    U, U2, Uh = (np.asarray(a, float) for a in (U, U2, Uh))
    assert np.max(np.abs(U2 - U)) <= 1e-12 * UY + 1e-9 * g * 1e-3
    assert np.max(np.abs(Uh + U)) <= 1e-12 * UY + 1e-12 * g
    # energy balance: W = int sigma d eps over a period = pi gamma^2 G'' (first harmonic of the loss)
    t, w, eps, Uq, sig, rate = _gauss_period(cyc)
    W = float(np.sum(w * sig * rate))
    r = osc.moduli(m, g, om)
    Gp, Gpp = float(r.storage), float(r.loss)
    mu, eta = float(m.mu), float(m.eta)
    scale = mu * UY * g + eta * om * g * g
    assert W >= -1e-12 * scale
    assert abs(W - math.pi * g * g * Gpp) <= 1e-8 * scale
    # first harmonic in phase with the strain: G' = (omega/(pi gamma)) int sigma sin
    Gp_q = om / (math.pi * g) * float(np.sum(w * sig * np.sin(om * t)))
    assert abs(Gp_q - Gp) <= 1e-8 * mu * max(1.0, UY / g)
    # bounds
    assert Gp <= mu * (1 + 1e-12)
    assert Gpp >= eta * om * (1 - 1e-12)
    assert Gp > 0


@given(m=materials(), gr=st.floats(0.05, 20.0), om=st.floats(0.1, 10.0))
@settings(max_examples=_examples(0.5), phases=NO_SHRINK)
def test_moduli_against_reference(m, gr, om):
    """G', G'' exact = G', G'' of the numerically integrated periodic cycle (eq. G''integral)."""
    g = gr * m.U_Y
    r = osc.moduli(m, g, om)
    R = ref.moduli_reference(m, g, om, rtol=1e-10, time_limit=30)
    mu, eta = float(m.mu), float(m.eta)
    scale = mu * max(1.0, m.U_Y / g) + eta * om
    tol = 1e-7 * scale + 10 * R.error
    assert abs(float(r.storage) - R.storage) <= tol
    assert abs(float(r.loss) - R.loss) <= tol


@given(m=materials(kinds=CLOSED), grs=st.lists(st.floats(0.05, 50.0), min_size=1, max_size=4),
       om=omegas)
@settings(max_examples=_examples(0.4), phases=NO_SHRINK)
def test_moduli_float64_against_mp(m, grs, om):
    """float64 moduli agree with 30-digit moduli within the float64 error estimate (plus a few ulp)."""
    gs = [x * m.U_Y for x in grs]
    r = osc.moduli(m, gs, om)
    rm = osc.moduli(m, [repr(x) for x in gs], repr(om), dps=30)
    for k in range(len(gs)):
        for a, b in ((r.storage[k], rm.storage[k]), (r.loss[k], rm.loss[k])):
            err = abs(float(a) - float(b))
            assert err <= r.error_estimate[k] + 1e-13 * abs(float(b)), (gs[k], err, r.error_estimate[k])


@given(yf=yield_functions(kinds=CLOSED + ("power",)), u0=st.floats(-1.0, 1.0), inc=st.floats(-6.0, 6.0))
@settings(max_examples=_examples(0.6))
def test_leg_mp_d_against_2d(yf, u0, inc):
    """leg at 20 digits agrees with leg at 40 digits to ~1e-18 (and float64 to ~1e-14)."""
    UY = yf.U_Y
    U0, incr = repr(u0 * UY), repr(inc * UY)
    if isinstance(yf, PowerLaw) and yf.n not in (1, 2):
        assume(abs(u0) < 0.999)
    # (leg does not take a str increment: the values go in as mpf of each context)
    a = leg(yf, U0, mp(20).convert(incr), dps=20)
    b = leg(yf, U0, mp(40).convert(incr), dps=40)
    c = float(leg(yf, float(U0), float(incr)))
    assert abs(float(a - b)) <= 1e-18 * UY
    assert abs(c - float(b)) <= 1e-13 * UY


@given(m=materials(kinds=("heaviside", "linear", "power_int")), gr=st.floats(0.1, 20.0))
@settings(max_examples=_examples(0.3), phases=NO_SHRINK)
def test_moduli_mp_d_against_2d(m, gr):
    """moduli at 20 digits against 40 digits: agreement within the 20-digit error estimate."""
    g = repr(gr * m.U_Y)
    a = osc.moduli(m, g, "1.5", dps=20)
    b = osc.moduli(m, g, "1.5", dps=40)
    for x, y in ((a.storage, b.storage), (a.loss, b.loss)):
        assert abs(float(x - y)) <= float(a.error_estimate) + 1e-18 * abs(float(y))


# ----------------------------------------------------------------------------- creep and stress histories
from vep_exact import creep as creep_mod  # noqa: E402


# stress levels: 0 or |sigma| >= 1e-6 mu U_Y (tinier stresses: see the xfail tests below)
levels_s = st.one_of(st.just(0.0), st.floats(1e-6, 3.0), st.floats(-3.0, -1e-6))


@given(m=materials(min_eta=0.01), sr=levels_s, u0=st.floats(-0.9, 0.9),
       tmax=st.floats(0.1, 20.0))
@settings(max_examples=_examples(0.8))
def test_creep_against_reference(m, sr, u0, tmax):
    """creep (closed forms / quadrature) = integrated eta deps/dt = sigma - mu U with the kinetics."""
    mu = float(m.mu)
    UY = m.U_Y
    sigma = sr * mu * UY
    assume(abs(abs(sr) - 1) > 1e-3)       # the threshold itself is in test_extremes
    lam = m.relaxation_time
    times = list(np.linspace(0, tmax * lam, 6))
    U0 = u0 * UY
    c = creep_mod.creep(m, sigma, times, U0=U0)
    R = ref.creep_reference(m, sigma, times, U0=U0, rtol=1e-11, time_limit=30)
    assert np.max(np.abs(np.asarray(c.U, float) - R.U)) <= 1e-8 * UY
    escale = UY + abs(sigma) / mu * tmax + abs(U0)
    assert np.max(np.abs(np.asarray(c.strain, float) - R.strain)) <= 1e-7 * escale


from vep_exact import stress_history as sh_mod  # noqa: E402


@given(m=materials(kinds=("heaviside", "linear", "power_int", "sin2"), min_eta=0.05),
       levels=st.lists(levels_s, min_size=1, max_size=3))
@settings(max_examples=_examples(0.4))
def test_stress_history_against_reference(m, levels):
    """Piecewise-constant stress steps: exact step-by-step = integrated, restarted at every step."""
    mu = float(m.mu)
    UY = m.U_Y
    lam = m.relaxation_time
    sig = [x * mu * UY for x in levels]
    assume(all(abs(abs(x) - 1) > 1e-3 for x in levels))
    starts = [k * 2.0 * lam for k in range(len(sig))]
    steps = list(zip(starts, sig))
    tend = len(sig) * 2.0 * lam
    times = np.linspace(0, tend, 7)
    res = sh_mod.stress_history(m, steps, times)
    breaks = sorted(set(starts + [tend]))

    def stress_fn(t):
        k = int(np.searchsorted(starts, t, side="right")) - 1
        return sig[max(k, 0)]
    R = ref.stress_history_reference(m, breaks, stress_fn, rtol=1e-11, t_eval=times, time_limit=30)
    assert np.max(np.abs(np.asarray(res.U, float) - R.U)) <= 1e-8 * UY


@pytest.mark.xfail(strict=True, reason="reference.stress_history_reference: a 'saturation' event at t = 0 "
                   "sets U = U_Y under a stress of 3.4e-160 Pa (Sin2, three steps)")
def test_reference_tiny_stress_step():
    """Found by the thorough profile: the reference must keep U ~ 0 under a vanishing stress."""
    m = Material(227.50866818365617, 2.9309194478909846, Sin2(1.23361134549282))
    mu, UY, lam = float(m.mu), m.U_Y, m.relaxation_time
    sig = [x * mu * UY for x in (1.2186907826595532e-162, -2.166542260689791, 1.2186907826595532e-162)]
    starts = [k * 2.0 * lam for k in range(3)]
    times = np.linspace(0, 6 * lam, 7)

    def stress_fn(t):
        return sig[max(int(np.searchsorted(starts, t, side="right")) - 1, 0)]
    R = ref.stress_history_reference(m, starts + [6 * lam], stress_fn, rtol=1e-11, t_eval=times)
    exact = sh_mod.stress_history(m, list(zip(starts, sig)), times)
    assert np.max(np.abs(np.asarray(exact.U, float) - R.U)) <= 1e-8 * UY


@pytest.mark.xfail(strict=True, reason="creep cannot resolve Sin2 under sigma = 1e-300 Pa: it raises NoConvergence "
                   "(formerly a silent NaN); stress_history raises NoConvergence at 2.2e-309")
def test_creep_vanishing_stress():
    m = Material(375.47878386477765, 0.18295628962120242, Sin2(1.1302704590948784))
    lam = m.relaxation_time
    for s in (1e-300, 2.225073858507203e-309):
        c = creep_mod.creep(m, s, [0.1])
        expected = s / float(m.mu) * -math.expm1(-0.1 / lam)   # h ~ 0: elastic loading towards sigma/mu
        assert abs(float(c.U[0]) - expected) <= 1e-6 * expected


# ----------------------------------------------------------------------------- random CustomYield
from vep_exact.families import custom  # noqa: E402


@given(UY=st.floats(0.05, 2.0), r=st.one_of(st.just(0.0), st.floats(1e-3, 0.9)), u0=st.floats(-1.0, 1.0),
       inc=st.floats(-5.0, 5.0))
@settings(max_examples=_examples(0.3), phases=NO_SHRINK)
def test_custom_piecewise_linear_equals_linear(UY, r, u0, inc):
    """A random piecewise-linear CustomYield (quadrature + Newton) equals the built-in Linear closed form."""
    Uy = r * UY
    UYs, Uys = repr(UY), repr(Uy)
    yf = custom.CustomYield(f"Piecewise((0, Abs(U) <= {Uys}), ((Abs(U) - {Uys})/({UYs} - {Uys}), True))")
    lin = Linear(UY, Uy)
    assert yf.U_Y == pytest.approx(UY, rel=1e-14)
    assert yf.U_y == pytest.approx(Uy, rel=1e-14, abs=1e-300)
    U0, incr = u0 * UY, inc * UY
    a = float(leg(yf, U0, incr))
    b = float(leg(lin, U0, incr))
    assert abs(a - b) <= 1e-12 * UY


# U_Y with 3 decimals and n a multiple of 1/4: CustomYield hangs or overflows on long decimals in
# powers (see test_custom_long_decimal_power below)
@given(UY=st.integers(50, 2000).map(lambda k: k / 1000), n=st.integers(2, 20).map(lambda k: k / 4),
       u0=st.floats(-1.0, 1.0), inc=st.floats(-5.0, 5.0))
@settings(max_examples=_examples(0.3), phases=NO_SHRINK)
def test_custom_clipped_power_against_reference(UY, n, u0, inc):
    """A random clipped power Min(1, (|U|/U_Y)^n) CustomYield against the ODE reference."""
    yf = custom.CustomYield(f"Min(1, (Abs(U)/{UY!r})**{n!r})")
    assert yf.clipped
    assert yf.U_Y == pytest.approx(UY, rel=1e-12)
    U0, incr = u0 * UY, inc * UY
    assume(abs(incr) > 1e-6 * UY)
    a = float(leg(yf, U0, incr))
    b = _leg_reference(yf, U0, incr)
    assert abs(a - b) <= 1e-8 * UY
    # ... and it equals the non-clipped PowerLaw while U stays below U_Y (same h there)
    c = float(leg(PowerLaw(UY, n), U0, incr))
    assert abs(a - c) <= 1e-10 * UY


# ----------------------------------------------------------------------------- mp reference (mpmath odefun)
@given(yf=yield_functions(kinds=("linear", "power_int", "sin2")), u0=st.floats(-0.9, 0.9),
       inc=st.floats(-3.0, 3.0))
@settings(max_examples=_examples(0.12), phases=NO_SHRINK)
def test_leg_mp_against_mp_reference(yf, u0, inc):
    """leg at 25 digits = the reference's mpmath Taylor-series integration at 25 digits (to ~1e-20)."""
    UY = yf.U_Y
    U0, incr = u0 * UY, inc * UY
    assume(abs(incr) > 1e-3 * UY)
    m = Material(1.0, 0.0, yf)
    # decimal strings for both (the reference reads a float by its repr, the contexts by its binary value)
    U0s, d = repr(U0), mp(25).convert(repr(incr))
    r = ref.strain_history_reference(m, [0, 1], lambda t: d * t, lambda t: d, U0=U0s, dps=25)
    exact = leg(yf, U0s, d, dps=25)
    assert abs(float(r.U[-1] - exact)) <= 1e-20 * UY


@given(sr=st.floats(0.2, 3.0), kind=st.sampled_from(["linear", "power_int"]))
@settings(max_examples=_examples(0.12), phases=NO_SHRINK)
def test_creep_mp_against_mp_reference(sr, kind):
    """creep at 25 digits = mpmath odefun integration of eta deps/dt = sigma - mu U at 25 digits."""
    assume(abs(sr - 1) > 1e-2)
    yf = Linear(1.0, 0.3) if kind == "linear" else PowerLaw(1.0, 2)
    m = Material(1.0, 1.0, yf)
    c = creep_mod.creep(m, repr(sr), [1.0, 3.0], dps=25)      # the same decimal value for both
    R = ref.creep_reference(m, repr(sr), [1.0, 3.0], dps=25)
    for a, b in zip(c.U, R.U):
        assert abs(float(a - b)) <= 1e-20


@pytest.mark.xfail(strict=True, reason="custom: leg of a non-clipped CustomYield from U = U_Y with a tiny "
                   "increment (1e-100) is not resolved: leg raises NoConvergence (formerly inf; Linear gives U_Y)")
def test_custom_leg_tiny_increment_at_saturation():
    yf = custom.CustomYield("Piecewise((0, Abs(U) <= 0.0), ((Abs(U) - 0.0)/(0.05 - 0.0), True))")
    for d in (1e-300, 1e-100):
        assert float(leg(yf, 0.05, d)) == pytest.approx(float(leg(Linear(0.05, 0.0), 0.05, d)), rel=1e-14)


_LONG_POWER = "Min(1, (Abs(U)/0.5205726772698942)**1.213585244081103)"


@pytest.mark.xfail(strict=True, reason="custom.parse_formula turns decimals into exact Rationals: "
                   f"CustomYield({_LONG_POWER!r}) hangs in sympy (Rational**Rational); with the exponent "
                   "1.214 it raises ValueError (4300-digit integer), not InvalidParameter")
def test_custom_long_decimal_power():
    """Found by the thorough profile: a clipped power with full-precision decimals must build in seconds."""
    import subprocess
    import sys

    code = f"from vep_exact import CustomYield; CustomYield({_LONG_POWER!r}).h(0.3)"
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=15)
    except subprocess.TimeoutExpired:
        pytest.fail("CustomYield construction did not finish within 15 s")
    assert out.returncode == 0, out.stderr.decode()[-300:]
    from vep_exact.errors import InvalidParameter
    # the exponent 1.214: either the yield function builds and is the clipped power law, or it is refused
    # with InvalidParameter (not ValueError)
    try:
        yf = custom.CustomYield("Min(1, (Abs(U)/0.5205726772698942)**1.214)")
    except InvalidParameter:
        return
    assert yf.U_Y == pytest.approx(0.5205726772698942, rel=1e-14)
    assert float(yf.h(0.3)) == pytest.approx((0.3 / 0.5205726772698942) ** 1.214, rel=1e-14)


# ----------------------------------------------------------------------------- found by the thorough profile
@pytest.mark.xfail(strict=True, raises=NoConvergence, reason="reference.creep_reference at a state exactly at rest (U0 = sigma/mu on an "
                   "unloading branch, rate ~1e-17): scipy cannot bracket the rate event at t = 0 and the reference "
                   "raises NoConvergence (it used to jump to U = 0, a wrong number); the exact creep keeps U = U0")
def test_creep_reference_at_rest():
    m = Material(0.1, 1.0, Sin2(1.7065107788508171))
    UY, mu = m.U_Y, 0.1
    sigma, U0 = -0.46875 * mu * UY, -0.46875 * UY
    times = list(np.linspace(0, 2.0 * m.relaxation_time, 6))
    c = creep_mod.creep(m, sigma, times, U0=U0)
    assert np.max(np.abs(np.asarray(c.U, float) - U0)) <= 1e-15  # at rest: U stays where it is
    R = ref.creep_reference(m, sigma, times, U0=U0, rtol=1e-11, time_limit=30)
    assert np.max(np.abs(np.asarray(c.U, float) - R.U)) <= 1e-8 * UY


@pytest.mark.xfail(strict=True, raises=NoConvergence, reason="reference.stress_history_reference with LSODA: "
                   "'Unexpected istate' at "
                   "t = 9 (the unloading after a step from 1.25 mu U_Y to 0 of PowerLaw n = 2, eta/mu = 4.5) raises "
                   "NoConvergence")
def test_stress_history_reference_lsoda_step_to_zero():
    m = Material(1.5, 6.75, PowerLaw(1.0, 2))
    lam = m.relaxation_time
    sig = [1.25 * 1.5, 0.0]
    starts = [0.0, 2.0 * lam]
    times = np.linspace(0, 4.0 * lam, 7)
    res = sh_mod.stress_history(m, list(zip(starts, sig)), times)

    def stress_fn(t):
        return sig[0] if t < starts[1] else sig[1]
    R = ref.stress_history_reference(m, starts + [4.0 * lam], stress_fn, rtol=1e-11, t_eval=times, time_limit=30)
    assert np.max(np.abs(np.asarray(res.U, float) - R.U)) <= 1e-8
