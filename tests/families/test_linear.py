"""The linear family (vep_exact.families.linear): residuals, derivation agreement, eq. finite_Um, cycle."""

import random

import numpy as np
import pytest
import sympy as sp

from vep_exact import symbolic as S
from vep_exact.families import Linear

KINDS = ["linear"]


@pytest.mark.parametrize("kind", KINDS)
def test_loading_residual_is_zero(kind, checks):
    checks.loading_residual_is_zero(kind)


@pytest.mark.parametrize("kind", KINDS)
def test_strain_residual_is_zero(kind, checks):
    checks.strain_residual_is_zero(kind)


@pytest.mark.parametrize("kind", KINDS)
def test_runtime_code_equals_derived_form(kind, checks):
    checks.runtime_form_equals_derived_form(kind)


@pytest.mark.parametrize("kind", KINDS)
def test_runtime_code_matches_derivation_at_60_digits(kind, checks):
    checks.runtime_code_matches_derivation_at_60_digits(kind)


def test_derived_loading_form_is_the_expected_closed_form(checks):
    expected = S.U_Y - (S.U_Y - S.u0) * sp.exp(-S.delta / (S.U_Y - S.U_y))
    m = checks.private_mp(60)
    got = S.derive("linear").loading
    f = S.mp_function((got - expected).subs(checks.PARAMS), [S.u0, S.delta])(m)
    for u, d in [("0.3", "0.1"), ("0.45", "2.5"), ("0.21", "0.001")]:
        assert abs(f(m.mpf(u), m.mpf(d))) < m.mpf(10) ** -55


def test_finite_Um_corrected():
    """eq. finite_Um: U = U_Y - (U_Y - U_y) exp(-(eps - U_y)/(U_Y - U_y)) for eps >= U_y (printed form differs)."""
    UY, Uy = 0.2, 0.15
    yf = Linear(UY, Uy)
    eps = np.array([0.16, 0.2, 0.5, 1.0])
    right = UY - (UY - Uy) * np.exp(-(eps - Uy) / (UY - Uy))
    np.testing.assert_allclose(yf.loading(0.0, eps), right, rtol=1e-15)
    printed = UY / (UY - Uy) - (UY / (UY - Uy) - Uy) * np.exp(-(eps - Uy) / (UY - Uy))
    assert np.all(np.abs(printed - right) > 0.1)


def test_linear_cycle_lambert_w_solves_the_cycle_equation(checks):
    m = checks.private_mp(40)
    sol = S.derive("linear")
    Um = S.mp_function(sol.cycle_solution.subs(checks.PARAMS), [S.gamma])(m)
    a, Uy = m.mpf("0.5"), m.mpf("0.2")
    for g in ("0.1", "0.3", "0.8", "5"):
        g = m.mpf(g)
        u = Um(g)
        # U_m + eps(0 -> U_m) = 2 gamma, eps by quadrature
        e = u if u <= Uy else Uy + m.quad(lambda v: a / (m.mpf("0.7") - v), [Uy, u])
        assert abs(u + e - 2 * g) < m.mpf(10) ** -30
