"""The sympy derivations of the moduli against the numeric moduli (cycle, cycle_moduli) (two independent routes)."""

import mpmath
import pytest
import sympy as sp

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact import moduli_symbolic as S
from vep_exact.cycle import cycle_amplitude
from vep_exact.cycle_moduli import moduli

DPS = 30
M = mpmath.MPContext()
M.dps = 60


def _num(expr, subs):
    return sp.N(expr.subs(subs), DPS + 10)


@pytest.mark.parametrize("g", ["1.0001", "1.5", "3", "250"])
def test_heaviside_closed_forms(g):
    hm = S.heaviside_moduli()
    subs = {S.gamma: sp.Rational(g), S.UY: 1, S.mu: 1, S.eta: sp.Rational(3, 10), S.omega: 2}
    a, b = _num(hm.storage, subs), _num(hm.storage_compact, subs)
    assert abs(a - b) < sp.Float(10) ** -(DPS + 5)
    assert abs(_num(hm.loss, subs) - _num(hm.loss_compact, subs)) < sp.Float(10) ** -(DPS + 5)
    r = moduli(Material(1, "0.3", Heaviside(1)), g, 2, dps=DPS)
    assert abs(M.mpf(str(a)) - M.mpf(r.storage)) < M.mpf(10) ** -(DPS - 3)
    assert abs(M.mpf(str(_num(hm.loss, subs))) - M.mpf(r.loss)) < M.mpf(10) ** -(DPS - 3)


def test_heaviside_series_coefficient():
    gp, gpp = S.heaviside_series(4)
    lead = sp.expand(gp / S.r ** sp.Rational(3, 2)).subs(S.r, 0)
    assert sp.simplify(lead - sp.Rational(16, 3) / sp.pi) == 0
    assert sp.simplify(gpp - 4 * S.r * (1 - S.r) / sp.pi) == 0


CASES = [
    ("linear", Linear(1, "0.5"), {S.Uy: sp.Rational(1, 2)}),
    ("power1", PowerLaw(1, 1), {}),
    ("power2", PowerLaw(1, 2), {}),
    ("sin2", Sin2(1), {}),
]


@pytest.mark.parametrize("kind, yf, extra", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("g", ["0.8", "2", "40"])
def test_loop_area_equals_numeric_loss_modulus(kind, yf, extra, g):
    """G'' = eta omega + (2 mu/(pi gamma^2)) int U h/(1-h) dU (closed form) vs the engine's quadrature."""
    m = Material(1, 0, yf)
    Um = cycle_amplitude(m, g, dps=120)  # U_Y - U_m ~ exp(-2 gamma) must keep DPS digits
    area = S.loop_area(kind)
    subs = {S.UY: 1, S.Um: sp.Float(str(Um), 120), **extra}
    val = sp.N(2 / (sp.pi * sp.Rational(g) ** 2) * area.subs(subs), 120)
    r = moduli(m, g, dps=DPS)
    assert abs(M.mpf(str(val)) - M.mpf(r.loss)) < M.mpf(10) ** -(DPS - 4) * max(1, abs(M.mpf(r.loss)))


@pytest.mark.parametrize("yf", [PowerLaw(1.0, 2), PowerLaw(0.7, 1.5), PowerLaw(2.0, 0.5), Sin2(1.3)], ids=repr)
def test_small_amplitude_law_sympy_against_the_numeric_asymptotes(yf):
    """B_n integrated by sympy against the Gamma-function form the numeric asymptotes use, per yield function."""
    from vep_exact.asymptotes import moduli_asymptotes
    from vep_exact.moduli_symbolic import small_amplitude_coefficients

    sym = small_amplitude_coefficients()
    small = moduli_asymptotes(yf, dps=30)["small"]
    n = sp.nsimplify(small["n"])
    UY = sp.nsimplify(yf.U_Y)
    c0 = (sp.pi / (2 * UY)) ** 2 if yf.kind == "sin2" else UY ** -n
    subs = {sym["n"]: n, sym["c0"]: c0}
    assert abs(float(sym["storage"].subs(subs).evalf(30)) / small["storage"] - 1) < 1e-14
    assert abs(float(sym["loss"].subs(subs).evalf(30)) / small["loss"] - 1) < 1e-14
