"""The Heaviside family (vep_exact.families.heaviside): residuals, derivation agreement, Table I row, cycle."""

import numpy as np
import pytest
import sympy as sp

from vep_exact import symbolic as S
from vep_exact.families import Heaviside

KINDS = ["heaviside"]


@pytest.mark.parametrize("kind", KINDS)
def test_loading_residual_is_zero(kind, checks):
    checks.loading_residual_is_zero(kind)


@pytest.mark.parametrize("kind", KINDS)
def test_strain_residual_is_zero(kind, checks):
    checks.strain_residual_is_zero(kind)


@pytest.mark.parametrize("kind", KINDS)
def test_runtime_code_equals_derived_form(kind, checks):
    checks.runtime_form_equals_derived_form(kind)


def test_table_one_row():
    """Table I: Heaviside -> min(eps, U_Y) (the printed row is a slip)."""
    eps = np.linspace(0, 5, 11)
    np.testing.assert_allclose(Heaviside(1.0).loading(0.0, eps), np.minimum(eps, 1.0), rtol=0, atol=0)
    printed = eps - np.heaviside(eps - 1, 1) * eps  # Table I as printed: 0 above the yield strain
    assert np.any(np.abs(printed - np.minimum(eps, 1.0)) > 0.5)


def test_heaviside_cycle_solution():
    assert S.derive("heaviside").cycle_solution == sp.Min(S.gamma, S.U_Y)
