"""What every family's derivation passes, as a fixture for the tests/families/test_<family>.py modules.

``checks`` (one object per session) runs, for a derivation kind of :mod:`vep_exact.symbolic`:

* the residuals of the derived closed forms in dU/d(eps) = 1 - h(U) (sympy simplify);
* the run-time code itself (``plastic_branch``, ``plastic_strain`` of the family at mp(60)) against the
  derived closed forms at random points of the branch.
"""

import random
import types

import mpmath
import pytest
import sympy as sp

from vep_exact import symbolic as S
from vep_exact.context import mp

#: parameter values of the derivation checks: U_Y = 0.7, U_y = 0.2, n = 5/2
PARAMS = {S.U_Y: sp.Rational(7, 10), S.U_y: sp.Rational(1, 5), S.n: sp.Rational(5, 2)}


def private_mp(dps):
    m = mpmath.MPContext()
    m.dps = dps
    return m


def loading_residual_is_zero(kind):
    r, start = S.loading_residual(kind)
    assert r == 0
    assert start == 0


def strain_residual_is_zero(kind):
    r, start = S.strain_residual(kind)
    assert r == 0
    assert start == 0


def runtime_code_matches_derivation_at_60_digits(kind):
    """The family's own plastic_branch / plastic_strain at 60 digits = the derived closed forms."""
    yf = S.family_instance(kind, PARAMS)
    ctx = mp(60)
    m = ctx.mp
    sol = S.derive(kind)
    load = S.mp_function(sol.loading.subs(PARAMS), [S.u0, S.delta])(m)
    strain = S.mp_function(sol.strain.subs(PARAMS), [S.u0, S.U])(m)
    rng = random.Random(11)
    Uy = 0.2 if kind == "linear" else 0.0
    for _ in range(12):
        v0 = m.mpf(rng.uniform(Uy, 0.69))
        d = m.mpf(10) ** rng.uniform(-8, 1.5)
        got = yf.plastic_branch(ctx.array([v0]), ctx.array([d]), ctx)[0]
        ref = load(v0, d)
        assert abs(got - ref) <= m.mpf(10) ** -55 * abs(ref)
        v1 = v0 + (m.mpf("0.7") - v0) * m.mpf(rng.random())
        got = yf.plastic_strain(ctx.array([v0]), ctx.array([v1]), ctx)[0]
        ref = strain(v0, v1)
        assert abs(got - ref) <= m.mpf(10) ** -50 * (abs(ref) + m.mpf(10) ** -10)


def runtime_form_equals_derived_form(kind, tol=mpmath.mpf(10) ** -50):
    """symbolic.runtime_deviation: the code's branch and strain against the derivation, 20 random points."""
    worst = S.runtime_deviation(kind, PARAMS, dps=60, samples=20, seed=7)
    assert worst["loading"] < tol, worst
    assert worst["strain"] < tol, worst


@pytest.fixture(scope="session")
def checks():
    return types.SimpleNamespace(
        PARAMS=PARAMS, private_mp=private_mp, loading_residual_is_zero=loading_residual_is_zero,
        strain_residual_is_zero=strain_residual_is_zero,
        runtime_code_matches_derivation_at_60_digits=runtime_code_matches_derivation_at_60_digits,
        runtime_form_equals_derived_form=runtime_form_equals_derived_form)
