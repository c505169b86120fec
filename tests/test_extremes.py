"""Extreme and stiff cases: float64 against mp at high precision, one test per row of docs/accuracy.md.

Each :class:`Case` computes a few numbers of one scene with a given number
context; the test compares the float64 values with the mp values (TEST_DPS
digits; the table in docs/accuracy.md uses 50 digits and also lists the
numerical reference's error).  The relative error must stay within the case's
stated float64 accuracy ``tol``; a row where the float64 path does not meet it
is marked ``xfail(strict=True)`` with the reason, and said so in the table.

Inputs are floats and reach the mp context exactly (their binary value), so
the comparison measures the algorithm, not the decimal rounding of the inputs.

The same CASES list generates docs/accuracy.md:  python bench/bench_error_vs_time.py --accuracy
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from vep_exact import FLOAT64, Heaviside, Linear, Material, PowerLaw, Sin2, leg, mp

TEST_DPS = 30


@dataclass
class Case:
    """One extreme scene.

    ``run(ctx)`` returns a list of numbers of ``ctx``; ``reference()`` (optional)
    the same quantities from vep_exact.reference (float); ``tol`` the float64
    relative accuracy the library states for this scene; ``xfail`` a reason
    when the float64 path does not meet it.
    """

    id: str
    group: str
    scene: str
    run: object
    tol: float = 1e-12
    reference: object = None
    xfail: str = None
    floor: float = 0.0          # absolute error floor (units of the values)
    test_dps: int = None        # digits of the mp comparison in the test run (default TEST_DPS)
    marks: list = field(default_factory=list)


def _f(x):
    return float(x)


def rel_errors(a, b, floor=0.0):
    """max |a - b| / max(|b|, floor) over the lists (b is the more accurate)."""
    out = 0.0
    for x, y in zip(a, b):
        x, y = _f(x), _f(y)
        if math.isinf(y) and x == y:
            continue
        den = max(abs(y), floor, 1e-300)
        out = max(out, abs(x - y) / den)
    return out


def _num(x, ctx):
    """The float x as a number of ctx, exactly (mp reads the binary value, not its decimal repr)."""
    return ctx.convert(x) if ctx.is_mp else float(x)


# ----------------------------------------------------------------------------- scene builders
def _moduli_case(yf, gammas, mu=1.0, eta=0.0, omega=1.0):
    m = Material(mu, eta, yf)

    def run(ctx):
        from vep_exact.cycle_moduli import moduli

        r = moduli(m, list(gammas), omega, ctx=ctx)
        return list(r.storage) + list(r.loss)
    return run, m


def _moduli_ref(m, gammas, omega=1.0, rtol=1e-10):
    def ref():
        from vep_exact.reference import moduli_reference

        out_s, out_l = [], []
        for g in gammas:
            R = moduli_reference(m, g, omega, rtol=rtol, time_limit=60)
            out_s.append(R.storage)
            out_l.append(R.loss)
        return out_s + out_l
    return ref


def _leg_case(yf, U0, incs):
    def run(ctx):
        return [leg(yf, _num(U0, ctx), _num(d, ctx), ctx) for d in incs]
    return run


def _leg_ref(yf, U0, incs):
    def ref():
        from vep_exact.reference import strain_history_reference

        m = Material(1.0, 0.0, yf)
        out = []
        for d in incs:
            r = strain_history_reference(m, [0.0, 1.0], lambda t, d=d: d * t, lambda t, d=d: d, U0=U0,
                                         rtol=1e-12, time_limit=60)
            out.append(float(r.U[-1]))
        return out
    return ref


def _creep_case(m, sigma, times, U0=0.0):
    def run(ctx):
        from vep_exact.creep import creep

        r = creep(m, sigma, list(times), U0=U0, ctx=ctx)
        vals = list(r.U) + list(r.strain)
        if r.yield_time is not None:
            vals.append(r.yield_time)
        return vals
    return run


def _creep_ref(m, sigma, times, U0=0.0, with_yield=False):
    def ref():
        from vep_exact.reference import creep_reference

        R = creep_reference(m, sigma, times, U0=U0, rtol=1e-12, time_limit=60)
        vals = list(R.U) + list(R.strain)
        if with_yield:
            ys = [s.t for s in R.switches if s.kind.startswith("saturat") or s.kind.startswith("yield")]
            vals.append(ys[-1] if ys else float("nan"))
        return vals
    return ref


# ----------------------------------------------------------------------------- the cases
def _build_cases():
    cases = []
    yfs = {"Heaviside": Heaviside(1.0), "Linear(U_y=0.3)": Linear(1.0, 0.3), "PowerLaw(n=2)": PowerLaw(1.0, 2),
           "Sin2": Sin2(1.0), "PowerLaw(n=0.7)": PowerLaw(1.0, 0.7)}
    # 1. gamma / U_Y over 24 decades
    for name, yf in yfs.items():
        for e in (-12, -6, 0.3, 3, 6, 12):
            g = 10.0 ** e
            run, m = _moduli_case(yf, [g])
            refr = _moduli_ref(m, [g]) if 0.3 <= e <= 3 else None
            cases.append(Case(f"amp-{name}-1e{e:g}", "gamma/U_Y from 1e-12 to 1e12",
                              f"{name}: G', G'' at gamma/U_Y = 1e{e:g}", run, reference=refr,
                              ))
    # 2. gamma -> U_Y (Heaviside: elastic/plastic switch of the cycle) and gamma -> U_y (Linear)
    for side, sgn in (("below", -1), ("above", 1)):
        for k in (4, 8, 12):
            g = 1.0 + sgn * 10.0 ** -k
            run, m = _moduli_case(Heaviside(1.0), [g])
            cases.append(Case(f"gammaUY-{side}-1e-{k}", "gamma -> U_Y from both sides",
                              f"Heaviside: gamma = U_Y (1 {'+' if sgn > 0 else '-'} 1e-{k})", run))
            run, m = _moduli_case(Linear(1.0, 0.3), [0.3 * g])
            cases.append(Case(f"gammaUy-{side}-1e-{k}", "gamma -> U_Y from both sides",
                              f"Linear(U_y=0.3): gamma = U_y (1 {'+' if sgn > 0 else '-'} 1e-{k})", run))
    # 3. U_y / U_Y -> 0 and -> 1
    for r in (1e-12, 1e-6, 1 - 1e-6, 1 - 1e-12):
        yf = Linear(1.0, r)
        for g in (0.5 if r < 0.5 else 1.0 + 1e-3, 3.0):
            run, m = _moduli_case(yf, [g])
            cases.append(Case(f"Uy-{r:.12g}-g{g:g}", "U_y/U_Y -> 0 and -> 1",
                              f"Linear: U_y/U_Y = {r:.12g}, gamma/U_Y = {g:g}", run,
                              reference=_moduli_ref(m, [g]) if g == 3.0 else None))
    # 4. power-law exponent n -> 0 and n up to 1000
    for n in (0.05, 0.2, 10.0, 100.0, 1000.0):
        yf = PowerLaw(1.0, n)
        cases.append(Case(f"n-{n:g}-leg", "n -> 0 (0.05) and n up to 1000",
                          f"PowerLaw n={n:g}: U after loading legs 0.5, 2, 20 U_Y from rest",
                          _leg_case(yf, 0.0, [0.5, 2.0, 20.0]), reference=_leg_ref(yf, 0.0, [0.5, 2.0, 20.0])))
        run, m = _moduli_case(yf, [2.0])
        cases.append(Case(f"n-{n:g}-moduli", "n -> 0 (0.05) and n up to 1000",
                          f"PowerLaw n={n:g}: G', G'' at gamma = 2 U_Y", run,
                          test_dps=20, reference=_moduli_ref(m, [2.0])))
    # 5. eta / mu from 1e-8 to 1e8 (moduli and creep)
    for q in (1e-8, 1e8):
        run, m = _moduli_case(Linear(1.0, 0.3), [3.0], mu=1.0, eta=q, omega=2.0)
        cases.append(Case(f"eta-{q:g}-moduli", "eta/mu from 1e-8 to 1e8",
                          f"Linear: eta/mu = {q:g} s, G', G'' at gamma = 3 U_Y, omega = 2", run,
                          reference=_moduli_ref(m, [3.0], omega=2.0)))
        mc = Material(1.0, q, PowerLaw(1.0, 2))
        ts = [q * x for x in (0.1, 1.0, 10.0)]
        cases.append(Case(f"eta-{q:g}-creep", "eta/mu from 1e-8 to 1e8",
                          f"PowerLaw n=2 creep, sigma = 2 mu U_Y, eta/mu = {q:g} s, t/lambda = 0.1, 1, 10",
                          _creep_case(mc, 2.0, ts), reference=_creep_ref(mc, 2.0, ts)))
    # 6. units: tiny U_Y, huge mu
    for UY, mu in ((1e-10, 1.0), (1e-3, 1e12), (1e-10, 1e12)):
        yf = Linear(UY, 0.3 * UY)
        run, m = _moduli_case(yf, [3.0 * UY], mu=mu, eta=1e-3 * mu)
        cases.append(Case(f"units-UY{UY:g}-mu{mu:g}", "U_Y down to 1e-10, mu up to 1e12",
                          f"Linear: U_Y = {UY:g}, mu = {mu:g} Pa, G', G'' at gamma = 3 U_Y", run,
                          reference=_moduli_ref(m, [3.0 * UY])))
        mc = Material(mu, 1e-3 * mu, Heaviside(UY))
        cases.append(Case(f"units-creep-UY{UY:g}-mu{mu:g}", "U_Y down to 1e-10, mu up to 1e12",
                          f"Heaviside creep: U_Y = {UY:g}, mu = {mu:g}, sigma = 1.5 mu U_Y",
                          _creep_case(mc, 1.5 * mu * UY, [1e-3, 1e-2]),
                          reference=_creep_ref(mc, 1.5 * mu * UY, [1e-3, 1e-2], with_yield=True)))
    # 7. sigma_app -> mu U_Y from both sides
    for side, sgn in (("below", -1), ("above", 1)):
        for k in (6, 12):
            s = 1.0 + sgn * 10.0 ** -k
            for name, yf in (("Heaviside", Heaviside(1.0)), ("Linear(U_y=0.3)", Linear(1.0, 0.3)),
                             ("Sin2", Sin2(1.0))):
                mc = Material(1.0, 1.0, yf)
                ts = [1.0, 10.0, 50.0]
                cases.append(Case(f"sigma-{name}-{side}-1e-{k}", "sigma_app -> mu U_Y from both sides",
                                  f"{name} creep: sigma = mu U_Y (1 {'+' if sgn > 0 else '-'} 1e-{k}), "
                                  "t/lambda = 1, 10, 50",
                                  _creep_case(mc, s, ts),
                                  reference=_creep_ref(mc, s, ts) if k == 6 else None,
                                  ))
    # 8. long times
    for name, yf in (("Heaviside", Heaviside(1.0)), ("Linear(U_y=0.3)", Linear(1.0, 0.3)),
                     ("PowerLaw(n=2)", PowerLaw(1.0, 2))):
        mc = Material(1.0, 1.0, yf)
        ts = [1e3, 1e6, 1e9]
        cases.append(Case(f"long-{name}", "long times",
                          f"{name} creep, sigma = 2 mu U_Y, t/lambda = 1e3, 1e6, 1e9",
                          _creep_case(mc, 2.0, ts)))
    # many half-cycles of an oscillation from rest (transient towards the periodic cycle)
    for name, yf in (("Linear(U_y=0.3)", Linear(1.0, 0.3)), ("PowerLaw(n=2)", PowerLaw(1.0, 2))):
        def run(ctx, yf=yf):
            from vep_exact.cycle import transient_cycles

            amps, _ = transient_cycles(Material(1.0, 0.0, yf), 2.0, 200, ctx=ctx)
            return [amps[-1], amps[50]]
        cases.append(Case(f"long-cycles-{name}", "long times",
                          f"{name}: |U| at the 50th and 200th turning point of gamma = 2 U_Y from rest", run))
    return cases


CASES = _build_cases()


def evaluate_case(case, dps):
    """(float64 values, mp values) of a case."""
    return case.run(FLOAT64), case.run(mp(dps))


def _params():
    out = []
    for c in CASES:
        marks = list(c.marks)
        if c.xfail:
            marks.append(pytest.mark.xfail(strict=True, reason=c.xfail))
        out.append(pytest.param(c, id=c.id, marks=marks))
    return out


@pytest.mark.parametrize("case", _params())
def test_float64_against_mp(case):
    a, b = evaluate_case(case, case.test_dps or TEST_DPS)
    assert len(a) == len(b)
    assert all(math.isfinite(_f(x)) or math.isinf(_f(y)) for x, y in zip(a, b))
    err = rel_errors(a, b, case.floor)
    assert err <= case.tol, f"relative error {err:.3g} > {case.tol:g}"


# ----------------------------------------------------------------------------- bugs found at the extremes
TINY_U_y = [1e-17, 1e-20, 1e-300, 5e-324]   # U_y/U_Y below the rounding of the strain (5e-324: subnormal)
TINY_DPS = [None, 30]


def _check_path(path, yf, ctx):
    """Joints exactly continuous, no zero-length piece, each closed form ends at its stored end value."""
    segs = path.segments
    assert all(s.length > 0 for s in segs)
    assert np.all(np.diff(np.asarray(path.breakpoints, dtype=float)) >= 0)
    for a, b in zip(segs[:-1], segs[1:]):
        assert a.eps1 == b.eps0 and a.U1 == b.U0
    for s in segs:
        assert abs(float(s.U(s.eps1, yf, ctx) - s.U1)) <= 8 * float(ctx.eps) * max(1.0, abs(float(s.eps1)))


@pytest.mark.parametrize("dps", TINY_DPS)
@pytest.mark.parametrize("ratio", TINY_U_y)
@pytest.mark.parametrize("pts", [[0.0, 1.0, 0.0], [0.0, 1.0, -1.0, 1.0], [0.0, -1.0, 1.0, -1.0], [5.0, 6.0, -3.0]],
                         ids=["up-down", "up-down-up", "down-up-down", "offset"])
def test_tiny_U_y_strain_history(pts, ratio, dps):
    """U_y/U_Y tiny: a reversal must still give a valid Path (the elastic piece up to U_y is shorter than
    the rounding of the strain); U at every turning point and along every leg equals shear.leg's."""
    from vep_exact.context import as_context
    from vep_exact.stitch import evaluate, strain_history, turning_states

    ctx = as_context(None, dps)
    yf = Linear(1.0, ratio)
    p = strain_history(yf, pts, ctx=ctx)
    _check_path(p, yf, ctx)
    tol = 8 * float(ctx.eps)
    U = ctx.convert(0)
    for k, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
        a, b = ctx.convert(a), ctx.convert(b)
        eps = [a + (b - a) * j / 5 for j in range(5)] + [b]
        got = evaluate(p, ctx.array(eps), leg=k)
        for e, g in zip(eps, got):
            assert abs(float(g - leg(yf, U, e - a, ctx))) <= tol * max(1.0, abs(float(e)))
        U = leg(yf, U, b - a, ctx)
        assert abs(float(turning_states(p)[k + 1] - U)) <= tol
    assert abs(float(p.segments[-1].U1 - U)) <= tol
    # the same history with U_y = 0 differs by at most U_y (the path is the U_y -> 0 limit)
    p0 = strain_history(Linear(1.0, 0.0), pts, ctx=ctx)
    assert abs(float(p.segments[-1].U1 - p0.segments[-1].U1)) <= 4 * ratio + tol


@pytest.mark.parametrize("dps", TINY_DPS)
@pytest.mark.parametrize("pts, U0", [([1.0, 2.0], -1e-300), ([1.0, 0.0], 1e-300), ([1.0, 2.0], 1e-25),
                                     ([1.0, 2.0, 0.0], 0.0)],
                         ids=["unload-tiny-up", "unload-tiny-down", "below-U_y", "from-offset"])
def test_tiny_U_y_leg_starting_within_rounding(pts, U0, dps):
    """A leg whose elastic pieces (unloading |U0|, loading to U_y) are both shorter than the rounding of
    the strain starts plastic from U0 itself: U continuous with the previous state, ends at shear.leg's U."""
    from vep_exact.context import as_context
    from vep_exact.stitch import strain_history

    ctx = as_context(None, dps)
    yf = Linear(1.0, 1e-20 if U0 != 1e-25 else 1e-24)
    p = strain_history(yf, pts, U0=U0, ctx=ctx)
    _check_path(p, yf, ctx)
    assert p.segments[0].U0 == ctx.convert(U0)
    U = ctx.convert(U0)
    for a, b in zip(pts[:-1], pts[1:]):
        U = leg(yf, U, ctx.convert(b) - ctx.convert(a), ctx)
    assert abs(float(p.segments[-1].U1 - U)) <= 8 * float(ctx.eps)


@pytest.mark.parametrize("dps", TINY_DPS)
@pytest.mark.parametrize("ratio", TINY_U_y)
def test_tiny_U_y_periodic_cycle(ratio, dps):
    """periodic_cycle with U_y/U_Y tiny: the same U_m as moduli, a valid closed path, U(t + T/2) = -U(t)."""
    from vep_exact.context import as_context
    from vep_exact.cycle import periodic_cycle
    from vep_exact.cycle_moduli import moduli
    from vep_exact.stitch import evaluate, turning_states

    ctx = as_context(None, dps)
    tol = 16 * float(ctx.eps)
    m = Material(1.0, 0.0, Linear(1.0, ratio))
    c = periodic_cycle(m, 2.0, ctx=ctx)
    Um = moduli(m, 2.0, ctx=ctx).U_m
    assert abs(float(c.U_m - Um)) <= tol * abs(float(Um))
    _check_path(c.path, m.yield_function, ctx)
    # the up-leg from -U_m ends at +U_m, the down-leg back at -U_m
    start, top, end = turning_states(c.path)
    # the path is kept at the cycle's working precision (guard digits), U_m is rounded once to dps
    assert abs(float(start + c.U_m)) <= tol and abs(float(top - c.U_m)) <= tol and abs(float(end + c.U_m)) <= tol
    T = c.period
    ts = [T * k / 7 for k in range(7)]
    _, eps, U, _ = c.sample(ctx.array(ts))
    _, _, U_half, _ = c.sample(ctx.array([t + T / 2 for t in ts]))
    for u, v in zip(U, U_half):
        assert abs(float(u + v)) <= tol
    # the closed forms of sample() agree with the stitched path on the up-leg (t in [-T/4, T/4])
    t_up = [T * (k / 10 - 0.2) for k in range(5)]
    _, eps_up, U_up, _ = c.sample(ctx.array(t_up))
    got = evaluate(c.path, eps_up, leg=0)
    for g, u in zip(got, U_up):
        assert abs(float(g - u)) <= tol * 2


def test_mp_moduli_error_estimate_is_a_bound():
    from vep_exact.cycle_moduli import moduli

    m = Material(1.0, 0.1, Sin2(1.0))
    a = moduli(m, [0.5, 2.0, 20.0], 1.0, dps=30)
    b = moduli(m, [0.5, 2.0, 20.0], 1.0, dps=80)
    for k in range(3):
        err = max(abs(float(a.storage[k] - b.storage[k])), abs(float(a.loss[k] - b.loss[k])))
        assert err <= a.error_estimate[k], (k, err, a.error_estimate[k])
