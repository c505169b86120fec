"""Adding a yield function is one new module in families/ plus one registry line: a new family, written in
a temporary module as its own class (h = min(1, (|U|/U_Y)^2), the clipped square), registered, and run
through a leg, a strain history and ``families.make``; its numbers against PowerLaw(n=2), which equals it
below U_Y, and against an independent quadrature of eps(U) = int dU/(1 - h)."""

import importlib.util
import textwrap

import numpy as np
import pytest

from vep_exact import families
from vep_exact.context import mp
from vep_exact.errors import InvalidParameter
from vep_exact.families import PowerLaw
from vep_exact.shear import leg
from vep_exact.stitch import strain_history

FAMILY_MODULE = '''
    """The clipped square h(U) = min(1, (|U|/U_Y)^2): eps(U) = U_Y atanh(U/U_Y) below U_Y (paper eq. gamma_(U))."""

    from dataclasses import dataclass

    from vep_exact.context import FLOAT64
    from vep_exact.errors import check_positive
    from vep_exact.families.base import YieldFunction


    @dataclass(frozen=True)
    class ClippedSquare(YieldFunction):
        U_Y: object = 1.0
        kind = "clipped_square"
        parameters = ("U_Y",)
        U_y = 0.0

        def __post_init__(self):
            check_positive("U_Y", self.U_Y)

        def h(self, U, ctx=FLOAT64):
            x = ctx.fabs(self._U(U, ctx)) / self.U_Y_in(ctx)
            return ctx.where(x < 1, x * x, 1 + 0 * x)

        def plastic_branch(self, v0, delta, ctx):
            # U = U_Y tanh(delta/U_Y + atanh(v0/U_Y)) by the addition theorem; U_Y and above stay put
            UY = self.U_Y_in(ctx)
            x0 = ctx.where(v0 < UY, v0 / UY, 0 * v0)
            t = ctx.tanh(delta / UY)
            return ctx.where(v0 < UY, UY * (t + x0) / (1 + t * x0), v0)

        def plastic_strain(self, v0, v1, ctx):
            UY = self.U_Y_in(ctx)
            x0, x1 = v0 / UY, v1 / UY
            return UY * ctx.atanh((x1 - x0) / (1 - x0 * x1))
'''


@pytest.fixture
def clipped_square(tmp_path, monkeypatch):
    """The new family, imported from its own module file and registered (the registry restored after)."""
    path = tmp_path / "clipped_square.py"
    path.write_text(textwrap.dedent(FAMILY_MODULE))
    spec = importlib.util.spec_from_file_location("clipped_square", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(families, "_FAMILIES", dict(families._FAMILIES))
    families.register("clipped_square", module.ClippedSquare)   # the one registry line
    return module.ClippedSquare


def test_registered_and_made_by_name(clipped_square):
    assert "clipped_square" in families.kinds()
    assert "clipped_square" in families.builtin_kinds()
    assert families.family("clipped_square") is clipped_square
    assert families.parameters("clipped_square") == ("U_Y",)
    yf = families.make("clipped_square", U_Y=0.5)
    assert isinstance(yf, clipped_square) and yf.U_Y == 0.5
    with pytest.raises(InvalidParameter, match="n"):
        families.make("clipped_square", U_Y=0.5, n=2)
    with pytest.raises(InvalidParameter, match="already registered"):
        families.register("clipped_square", clipped_square)


def test_leg_equals_the_power_law_below_saturation(clipped_square):
    yf = families.make("clipped_square", U_Y=0.5)
    ref = PowerLaw(0.5, 2)
    inc = np.array([1e-9, 0.01, 0.3, 0.9, 3.0, -0.2, -1.5])
    for U0 in (0.0, 0.2, -0.4):
        np.testing.assert_allclose(leg(yf, U0, inc), leg(ref, U0, inc), rtol=1e-15, atol=0)
    ctx = mp(40)
    got = leg(yf, ctx.convert("0.1"), ctx.convert(["0.3", "2"]), ctx)
    want = leg(ref, ctx.convert("0.1"), ctx.convert(["0.3", "2"]), ctx)
    for a, b in zip(got, want):
        assert abs(a - b) <= ctx.mp.mpf(10) ** -38 * abs(b)


def test_leg_against_quadrature(clipped_square):
    """eps(U) = int_0^U dV/(1 - h(V)) by mpmath quad, then the leg of that strain gives back U."""
    yf = families.make("clipped_square", U_Y="0.5")
    ctx = mp(30)
    m = ctx.mp
    for Uv in ("0.05", "0.3", "0.49"):
        Uv = m.mpf(Uv)
        e = m.quad(lambda v: 1 / (1 - (v / m.mpf("0.5")) ** 2), [0, Uv])
        assert abs(leg(yf, 0, e, ctx) - Uv) <= m.mpf(10) ** -27
        assert abs(float(leg(yf, 0.0, float(e))) - float(Uv)) <= 1e-15


def test_strain_history_equals_the_power_law(clipped_square):
    yf = families.make("clipped_square", U_Y=0.5)
    pts = [0.0, 0.8, -0.3, 1.7, 0.2]
    a = strain_history(yf, pts)
    b = strain_history(PowerLaw(0.5, 2), pts)
    eps = np.linspace(0.0, a.total_length, 41)
    np.testing.assert_allclose(np.asarray(a.U_at_arc(eps), float), np.asarray(b.U_at_arc(eps), float), rtol=1e-14, atol=1e-16)


def test_stays_at_saturation(clipped_square):
    """Unlike the power law (h > 1 above U_Y, relaxation), the clipped family keeps a state at or above U_Y."""
    yf = families.make("clipped_square", U_Y=0.5)
    assert float(leg(yf, 0.5, 1.0)) == 0.5
    assert float(leg(yf, 0.7, 1.0)) == 0.7
    assert float(leg(PowerLaw(0.5, 2), 0.7, 1.0)) < 0.7


def test_register_refuses_what_is_no_family():
    with pytest.raises(InvalidParameter, match="subclass"):
        families.register("dict", dict)
    with pytest.raises(InvalidParameter, match="own kind"):
        families.register("other", PowerLaw)



def test_moduli_and_creep_through_the_generic_fallbacks(clipped_square):
    """The new family writes no cycle, moduli or creep code: the protocol's generic routes (quadrature in s,
    quadrature in log w) give the same numbers as the power law's closed forms, which it equals below U_Y."""
    from vep_exact import Material
    from vep_exact.creep import creep
    from vep_exact.cycle_moduli import moduli

    new = Material(2.0, 0.3, families.make("clipped_square", U_Y=0.5))
    ref = Material(2.0, 0.3, PowerLaw(0.5, 2))
    gamma = [0.1, 0.6, 1.5]   # the generic route stops where U_m is within 64 ulp of U_Y (gamma/U_Y >~ 8 here)
    a, b = moduli(new, gamma, omega=1.5), moduli(ref, gamma, omega=1.5)
    np.testing.assert_allclose(np.asarray(a.storage, float), np.asarray(b.storage, float), rtol=1e-12)
    np.testing.assert_allclose(np.asarray(a.loss, float), np.asarray(b.loss, float), rtol=1e-12)
    assert np.all(np.asarray(a.storage_error, float) <= 1e-10 * np.asarray(a.storage, float))
    times = [0.0, 0.05, 0.4, 3.0]
    for sigma in (0.6, 1.5):                      # below and above the yield stress mu U_Y = 1
        c, d = creep(new, sigma, times), creep(ref, sigma, times)
        # the generic creep route in float64 (quadrature in log w, then Newton) holds ~1e-10 relative at
        # long times, the closed form of the power law a few ulp; at 30 digits both agree to the last ones
        np.testing.assert_allclose(np.asarray(c.U, float), np.asarray(d.U, float), rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(np.asarray(c.strain, float), np.asarray(d.strain, float), rtol=1e-9, atol=1e-14)
        c30 = creep(new, str(sigma), ["0.4", "3"], dps=30)
        d30 = creep(ref, str(sigma), ["0.4", "3"], dps=30)
        for x, y in zip(list(c30.strain) + list(c30.U), list(d30.strain) + list(d30.U)):
            assert abs(x - y) <= 1e-26 * abs(y)
