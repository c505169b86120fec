"""The power-law family (vep_exact.families.power, power_strain): residuals, derivation agreement, Table I
rows, and the Chebyshev representation of the strain phi and of the loss integral.

Independent route for the representation: mpmath's hypergeometric function at 60 digits,
f0 = x 2F1(1, 1/n; 1 + 1/n; x^n), f1 = x^2 x^n/(n + 2) 2F1(1, c; 1 + c; x^n), c = (n + 2)/n.
"""

import math
import random

import mpmath
import numpy as np
import pytest
import sympy as sp

from vep_exact import symbolic as S
from vep_exact.families import PowerLaw

from vep_exact.context import FLOAT64, mp
from vep_exact.families.power_strain import PowerStrain, power_strain

NS = ["0.05", "0.3", "0.5", "0.999", "1.0001", "1.5", "2.5", "7.3", "100", "1000"]
S_VALUES = [-10 ** (k / 4) for k in range(-48, 7)] + [-1e-300, -0.6931471805599453, -700.0, -1e4]


def _ref(n, s, kind, dps=60):
    if s < -300:
        # deep saturation, w = e^s below 1e-130: f = b (y - psi(c) - gamma_E) + O(w), y = -s - log n (DLMF 15.8.10)
        with mpmath.workdps(dps):
            n = mpmath.mpf(n)
            c = 1 / n if kind == 0 else (n + 2) / n
            return (-mpmath.mpf(s) - mpmath.log(n) - mpmath.digamma(c) - mpmath.euler) / n
    with mpmath.workdps(dps):
        n = mpmath.mpf(n)
        x = -mpmath.expm1(mpmath.mpf(s))
        z = x ** n
        if kind == 0:
            return x * mpmath.hyp2f1(1, 1 / n, 1 + 1 / n, z)
        c = (n + 2) / n
        return x * x * z / (n + 2) * mpmath.hyp2f1(1, c, 1 + c, z)


def _bound(n, s, rel_error, eps):
    # conditioning: f depends on s through x^n; the rounding of x = -expm1(s) moves x^n by n/2 ulp
    return rel_error + (4 + 2 * float(n)) * eps


@pytest.mark.parametrize("n", NS)
def test_float64_against_hypergeometric(n):
    P = PowerStrain(n, FLOAT64)
    s = np.array(S_VALUES)
    for kind in (0, 1):
        vals = P.evaluate(kind, s)[0]
        for si, vi in zip(S_VALUES, vals):
            r = _ref(n, si, kind)
            if r == 0 or abs(r) < 1e-300:
                assert abs(vi) <= 1e-290
                continue
            err = abs((mpmath.mpf(float(vi)) - r) / r)
            assert err <= _bound(n, si, P.rel_error, 2.0 ** -53), (n, kind, si, float(err))


@pytest.mark.parametrize("n", ["0.05", "1.5", "7.3", "1000"])
@pytest.mark.parametrize("dps", [20, 30])
def test_mp_against_hypergeometric(n, dps):
    ctx = mp(dps)
    P = PowerStrain(n, ctx)
    svals = S_VALUES[::3]
    s = ctx.array(svals)
    for kind in (0, 1):
        vals = P.evaluate(kind, s)[0]
        for si, vi in zip(svals, vals):
            r = _ref(n, si, kind, dps=2 * dps + 20)
            err = abs((vi - r) / r)
            assert err <= _bound(n, si, P.rel_error, float(ctx.eps)), (n, kind, si, float(err))


@pytest.mark.parametrize("n", ["0.05", "1.5", "100"])
def test_continuous_across_pieces(n):
    """At every piece edge (region A/B, y-pieces, B1/B2) both neighbours give the same value."""
    P = PowerStrain(n, FLOAT64)
    for kind in (0, 1):
        part = P.parts[kind]
        ys = list(part["y_edges"])
        for y in ys:
            # s with -log(1 - x^n) = y: x = (1 - e^-y)^(1/n), s = log(1 - x)
            x = (1 - math.exp(-y)) ** (1 / float(n))
            s0 = math.log1p(-x)
            s = np.array([s0 * (1 - 1e-12), s0 * (1 + 1e-12)])
            v = P.evaluate(kind, s)[0]
            assert abs(v[0] - v[1]) <= 1e-10 * abs(v[0]) + 1e-300, (n, kind, y, v)


def test_derivative_is_the_hardening_law():
    """d f0/ds = -w/(1 - z) (dLp/dU = 1/(1 - h)), checked by a centred difference in mp."""
    ctx = mp(40)
    P = PowerStrain("1.5", ctx)
    for s0 in ["-0.01", "-0.5", "-3", "-20"]:
        s = ctx.mpf(s0)
        h = ctx.mpf("1e-12")
        f = P.f0(ctx.array([s - h, s + h]))
        d = (f[1] - f[0]) / (2 * h)
        f, w, z, v = P.evaluate(0, ctx.array([s]))
        expected = -w[0] / v[0]
        assert abs(d - expected) <= 1e-20 * abs(expected)


def test_cached_and_validated():
    assert power_strain("1.5", FLOAT64) is power_strain(1.5, FLOAT64)
    with pytest.raises(ValueError):
        PowerStrain(-1.0, FLOAT64)
    with pytest.raises(ValueError):
        PowerStrain(float("nan"), FLOAT64)


def test_float64_build_needs_no_mpmath():
    import subprocess
    import sys

    code = ("import sys; from vep_exact.context import FLOAT64; from vep_exact.families.power_strain import PowerStrain; "
            "PowerStrain('1.5', FLOAT64).f0([-0.5]); print('mpmath' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "False"


# ------------------------------------------------------------------ the derivation and the code
@pytest.mark.parametrize("kind", ["power1", "power2"])
def test_loading_residual_is_zero(kind, checks):
    checks.loading_residual_is_zero(kind)


@pytest.mark.parametrize("kind", ["power1", "power2"])
def test_strain_residual_is_zero(kind, checks):
    checks.strain_residual_is_zero(kind)


@pytest.mark.parametrize("kind", ["power1", "power2", "power"])
def test_runtime_code_equals_derived_form(kind, checks):
    """n = 1, 2: the closed forms; general n: the code's strain (power_strain's f0) against the derived
    U 2F1(1, 1/n; 1 + 1/n; (U/U_Y)^n), and its branch (findroot on f0) against that strain."""
    checks.runtime_form_equals_derived_form(kind)


@pytest.mark.parametrize("kind", ["power1", "power2"])
def test_runtime_code_matches_derivation_at_60_digits(kind, checks):
    checks.runtime_code_matches_derivation_at_60_digits(kind)


def test_derived_loading_form_is_the_expected_closed_form(checks):
    expected = S.U_Y * sp.tanh(S.delta / S.U_Y + sp.atanh(S.u0 / S.U_Y))
    m = checks.private_mp(60)
    got = S.derive("power2").loading
    f = S.mp_function((got - expected).subs(checks.PARAMS), [S.u0, S.delta])(m)
    for u, d in [("0.3", "0.1"), ("0.45", "2.5"), ("0.21", "0.001")]:
        assert abs(f(m.mpf(u), m.mpf(d))) < m.mpf(10) ** -55


def test_general_power_strain_solves_the_branch_equation_numerically(checks):
    # d/dU [U 2F1(1, 1/n; 1+1/n; (U/U_Y)^n)] = 1/(1 - (U/U_Y)^n), at 50 digits
    m = checks.private_mp(50)
    sol = S.derive("power")
    F = S.mp_function(sol.antiderivative.subs(checks.PARAMS), [S.U])(m)
    rng = random.Random(1)
    for _ in range(5):
        x = m.mpf(rng.uniform(0.05, 0.65))
        d = m.diff(F, x)
        exact = 1 / (1 - (x / m.mpf("0.7")) ** m.mpf("2.5"))
        assert abs(d - exact) < m.mpf(10) ** -40 * abs(exact)


def test_general_power_code_is_the_representation_f0():
    """One phi_n: the family's plastic strain from 0 is power_strain's f0 at s = log(1 - U/U_Y)."""
    for n in ("1.5", "0.3", "7.3"):
        yf = PowerLaw(1.0, n)
        x = np.array([1e-6, 0.2, 0.7, 0.95, 0.999999])
        got = yf.plastic_strain(0 * x, x, FLOAT64)
        ref = power_strain(n, FLOAT64).f0(np.log1p(-x))
        np.testing.assert_allclose(got, ref, rtol=8e-16)


def test_table_one_rows():
    """Table I: n = 1 -> 1 - exp(-eps/U_Y); n = 2 -> tanh."""
    eps = np.linspace(0, 5, 11)
    np.testing.assert_allclose(PowerLaw(1.0, 1).loading(0.0, eps), -np.expm1(-eps), rtol=1e-15, atol=0)
    np.testing.assert_allclose(PowerLaw(1.0, 2).loading(0.0, eps), np.tanh(eps), rtol=1e-15, atol=0)
