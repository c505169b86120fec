"""Symbolic derivations (vep_exact.symbolic) across the families: Table I, creep, compilation.

Each family's own residuals and the agreement of its run-time code with its derivation are in
tests/families/test_<family>.py.  Here: Table I as derived equals mpmath quadrature of
eps(U) = int dU/(1-h) and the numeric code (vep_exact.shear.leg at mp(50)); the printed table's
slips are shown to be slips by the same quadrature; the creep times; the registry of derivations.
"""

import mpmath
import pytest
import sympy as sp

from vep_exact import symbolic as S
from vep_exact.context import mp
from vep_exact.shear import leg
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2

PARAMS = {S.U_Y: sp.Rational(7, 10), S.U_y: sp.Rational(1, 5), S.n: sp.Rational(5, 2)}


def _m(dps):
    m = mpmath.MPContext()
    m.dps = dps
    return m


def _yf(kind):
    return {"heaviside": Heaviside("0.7"), "linear": Linear("0.7", "0.2"), "power1": PowerLaw("0.7", 1),
            "power2": PowerLaw("0.7", 2), "sin2": Sin2("0.7"), "power": PowerLaw("0.7", "2.5")}[kind]


# ------------------------------------------------------------------ (c) Table I vs quadrature
def _quad_strain(kind, U, m):
    """eps(0 -> U) = int_0^U dV/(1-h(V)) by mpmath quad (split at U_y), independent of sympy's algebra."""
    yf = _yf(kind)
    ctx = mp(m.dps)
    hv = lambda v: ctx.array(yf.h(ctx.array([v]), ctx))[0]  # noqa: E731
    pts = [m.mpf(0)] + ([m.mpf("0.2")] if kind == "linear" and U > m.mpf("0.2") else []) + [U]
    return m.quad(lambda v: 1 / (1 - hv(v)), pts)


@pytest.mark.parametrize("kind", ["linear", "power1", "power2", "sin2", "power"])
def test_strain_from_rest_matches_quadrature(kind):
    m = _m(40)
    F = S.mp_function(S.derive(kind).strain_from_rest.subs(PARAMS), [S.U])(m)
    for Uv in ("0.1", "0.2", "0.35", "0.6", "0.69"):
        Uv = m.mpf(Uv)
        q = _quad_strain(kind, Uv, m)
        assert abs(F(Uv) - q) < m.mpf(10) ** -30 * q


@pytest.mark.parametrize("kind", ["heaviside", "linear", "power1", "power2", "sin2"])
def test_table_I_derived_column_matches_the_numeric_code(kind):
    m = _m(50)
    sol = S.derive(kind)
    f = S.mp_function(sol.from_rest.subs(PARAMS), [S.eps])(m)
    ctx = mp(50)
    for e in ("0.05", "0.3", "0.9", "4"):
        got = leg(_yf(kind), 0, ctx.convert(e), ctx)
        ref = f(m.mpf(e))
        assert abs(got - ref) < m.mpf(10) ** -45


def test_table_I_derived_column_inverts_the_quadrature():
    # U(eps) derived, then eps(U) by quadrature gives back eps
    m = _m(40)
    for kind in ["linear", "power2", "sin2"]:
        f = S.mp_function(S.derive(kind).from_rest.subs(PARAMS), [S.eps])(m)
        for e in ("0.4", "1.5"):
            Uv = f(m.mpf(e))
            assert abs(_quad_strain(kind, Uv, m) - m.mpf(e)) < m.mpf(10) ** -28


def test_printed_table_I_slips_are_real():
    m = _m(30)
    found = dict(S.table_I_discrepancies())
    assert set(found) == {"heaviside", "linear (eq. finite_Um)", "sin^2(U/U_Y) (paper)"}
    rows = {r[0]: r for r in S.table_I()}
    # printed eq. finite_Um at large strain is not the U whose quadrature strain is eps
    printed = rows["linear (eq. finite_Um)"][2].subs(PARAMS)
    val = S.mp_function(printed, [S.eps])(m)(m.mpf(3))
    assert val > m.mpf("0.7")  # tends to U_Y/(U_Y - U_y) = 1.4 > U_Y: not an elastic strain below U_Y
    # printed Heaviside row: U_Y*(eps - H(eps/U_Y - 1) eps) is 0 above the yield, not U_Y
    ph = rows["heaviside"][2].subs(PARAMS)
    assert sp.N(ph.subs(S.eps, 2)) == 0
    # the paper's sin^2(U/U_Y): U(eps) -> (pi/2) U_Y, above U_Y
    f = S.mp_function(S.derive("sin2_paper").from_rest.subs(PARAMS), [S.eps])(m)
    assert f(m.mpf(10) ** 6) > m.mpf("0.7") * 1.5
    # the n = 0 row agrees (h = 1: U = 0)
    assert rows["(U/U_Y)^0"][2] == rows["(U/U_Y)^0"][3]


@pytest.mark.parametrize("kind", ["linear", "power2", "heaviside"])
def test_creep_time_matches_quadrature(kind):
    m = _m(40)
    sol = S.derive(kind)
    for sv in ("0.5", "1.3"):  # below and above the yield stress (s = sigma/mu vs U_Y = 0.7)
        p = dict(PARAMS)
        p[S.s] = sp.Rational(sv)
        t = S.mp_function(sol.creep.subs(p), [S.u0, S.U])(m)
        hb = S.mp_function(sol.h_branch.subs(p), [S.U])(m)
        u0v = m.mpf("0.25")
        u1v = m.mpf("0.45") if kind != "heaviside" else m.mpf("0.4")
        q = m.quad(lambda v: 1 / ((m.mpf(sv) - v) * (1 - hb(v))), [u0v, u1v])
        assert abs(t(u0v, u1v) - q) < m.mpf(10) ** -30 * abs(q)


def test_mp_function_uses_the_private_context_only():
    m = _m(80)
    f = S.mp_function(sp.pi * S.U, [S.U])(m)
    before = mpmath.mp.dps
    v = f(m.mpf(1))
    assert mpmath.mp.dps == before
    assert abs(v - m.pi) < m.mpf(10) ** -75


def test_approach_to_saturation_exponential_vs_algebraic():
    # h'(U_Y) finite: exponential approach (eps * gap -> 0); sin^2: h' = 0 at saturation, gap ~ c/eps
    for kind in ("linear", "power1", "power2"):
        assert S.saturation_gap(kind) == 0
    assert sp.simplify(S.saturation_gap("sin2_paper") - S.U_Y ** 2) == 0
    assert sp.simplify(S.saturation_gap("sin2") - 4 * S.U_Y ** 2 / sp.pi ** 2) == 0
    # independent check by quadrature: eps(U) for the library sin^2 near U_Y behaves as c/(U_Y - U)
    m = _m(30)
    a = m.mpf("0.7")
    k = m.pi / (2 * a)
    for w in (m.mpf("1e-4"), m.mpf("1e-6")):
        e = m.quad(lambda v: 1 / m.cos(k * v) ** 2, [0, a - w])
        assert abs(e * w - 4 * a ** 2 / m.pi ** 2) < 10 * w


def test_derivations_follow_the_registry():
    """The derivation kinds are the registered families with a sympy form, in registry order; each one
    that parametrises a family builds that family through the registry."""
    from vep_exact import families

    assert S.BUILTIN_KINDS == S.derivable_kinds() == (
        "heaviside", "linear", "power1", "power2", "power", "sin2", "sin2_paper")
    for kind in S.BUILTIN_KINDS:
        got = S.family_of(kind)
        if got is None:
            continue
        assert got[0] in families.builtin_kinds()
        assert S.family_instance(kind, PARAMS).kind == got[0]
    assert S.family_of("sin2_paper") is None
    assert S.family_instance("power1", PARAMS).n == 1
