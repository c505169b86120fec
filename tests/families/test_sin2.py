"""The sin^2 family (vep_exact.families.sin2): residuals, derivation agreement, saturation, Table I's own row."""

import math

import numpy as np
import pytest
import sympy as sp

from vep_exact import symbolic as S
from vep_exact.families import Sin2


@pytest.mark.parametrize("kind", ["sin2", "sin2_paper"])
def test_loading_residual_is_zero(kind, checks):
    checks.loading_residual_is_zero(kind)


@pytest.mark.parametrize("kind", ["sin2", "sin2_paper"])
def test_strain_residual_is_zero(kind, checks):
    checks.strain_residual_is_zero(kind)


@pytest.mark.parametrize("kind", ["sin2"])
def test_runtime_code_equals_derived_form(kind, checks):
    checks.runtime_form_equals_derived_form(kind)


@pytest.mark.parametrize("kind", ["sin2"])
def test_runtime_code_matches_derivation_at_60_digits(kind, checks):
    checks.runtime_code_matches_derivation_at_60_digits(kind)


def test_derived_loading_form_is_the_expected_closed_form(checks):
    expected = 2 * S.U_Y / sp.pi * sp.atan(sp.tan(sp.pi * S.u0 / (2 * S.U_Y)) + sp.pi * S.delta / (2 * S.U_Y))
    m = checks.private_mp(60)
    got = S.derive("sin2").loading
    f = S.mp_function((got - expected).subs(checks.PARAMS), [S.u0, S.delta])(m)
    for u, d in [("0.3", "0.1"), ("0.45", "2.5"), ("0.21", "0.001")]:
        assert abs(f(m.mpf(u), m.mpf(d))) < m.mpf(10) ** -55


def test_sin2_saturates_at_U_Y():
    yf = Sin2(0.3)
    assert float(yf.h(0.3)) == 1.0 and float(yf.h(0.45)) == 1.0
    assert 0 < float(yf.h(0.15)) < 1
    # the paper's parametrisation sin^2(U/a): saturation at pi a / 2, response a*atan(eps/a)
    a = 0.2
    p = Sin2.from_paper(a)
    assert math.isclose(p.U_Y, math.pi * a / 2, rel_tol=1e-15)
    eps = np.array([0.01, 0.1, 1.0, 10.0])
    np.testing.assert_allclose(p.loading(0.0, eps), a * np.arctan(eps / a), rtol=1e-14)


def test_printed_sin2_row_is_right_for_its_own_h(checks):
    m = checks.private_mp(30)
    f = S.mp_function(S.derive("sin2_paper").from_rest.subs(checks.PARAMS), [S.eps])(m)
    a = m.mpf("0.7")
    for e in ("0.2", "1.1"):
        Uv = f(m.mpf(e))
        q = m.quad(lambda v: 1 / (1 - m.sin(v / a) ** 2), [0, Uv])
        assert abs(q - m.mpf(e)) < m.mpf(10) ** -25
