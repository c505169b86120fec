"""The periodic cycle to the last digit: at dps = 30, U_m, the switch times and sampled U and stress agree
with the same cycle at dps = 60 to 5e-30 relative, including gamma within 1e-12 of U_Y and of U_y, with
decimal-string inputs that are not binary numbers (the differences gamma - U_Y, gamma - U_y are formed at
the guard digits of the conditioning, vep_exact.precision)."""

from __future__ import annotations

from decimal import Decimal

import mpmath
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.cycle import periodic_cycle

UY = "0.05"
TOL = mpmath.mpf("5e-30")
FAMILIES = {"heaviside": Heaviside(UY), "linear": Linear(UY, "0.025"), "power2": PowerLaw(UY, 2),
            "power2.5": PowerLaw(UY, "2.5"), "sin2": Sin2(UY)}
CASES = [(name, r) for name in FAMILIES for r in ("0.999999999999", "1.000000000001", "3", "1e5")] + [
    ("linear", "0.499999999999"), ("linear", "0.500000000001")]      # gamma = U_y (1 -+ 1e-12)


@pytest.fixture(autouse=True)
def _global_precision():
    with mpmath.workdps(90):
        yield


def _err(a, b, scale):
    """|a - b| relative to |b|; where |b| is below 1e-3 of ``scale`` (a sample near its zero crossing),
    relative to ``scale`` instead."""
    a, b, scale = mpmath.mpf(a), mpmath.mpf(b), abs(mpmath.mpf(scale))
    return abs(a - b) / (abs(b) if abs(b) >= scale / 1000 else scale)


@pytest.mark.parametrize("name,ratio", CASES)
def test_periodic_cycle_to_the_last_digit(name, ratio):
    m = Material("1", "0.1", FAMILIES[name])
    g = str(Decimal(ratio) * Decimal(UY))
    c30, c60 = periodic_cycle(m, g, "1", dps=30), periodic_cycle(m, g, "1", dps=60)
    assert c30.ctx.dps == 30 and c30.U_m.context.prec == c30.ctx.mp.prec     # rounded to the digits asked
    assert _err(c30.U_m, c60.U_m, c60.U_m) <= TOL
    assert len(c30.switch_times) == len(c60.switch_times)
    for a, b in zip(c30.switch_times, c60.switch_times):
        # the first joint (U = 0) is at t ~ -(gamma - U_m)/gamma, 2.5e-25 at gamma = U_y (1 + 1e-12): relative
        assert _err(a, b, b if b else c60.period) <= TOL
    for key in ("gap", "one_minus_h"):      # U_Y - U_m, 1 - h(U_m) (0 for the abrupt h above U_Y)
        a, b = c30.saturation[key], c60.saturation[key]
        assert (a == 0 and b == 0) if b == 0 else _err(a, b, b) <= TOL
    r30, r60 = c30.records(7), c60.records(7)
    smax = max(abs(x["stress"]) for x in r60)
    for a, b in zip(r30, r60):
        assert _err(a["t"], b["t"], c60.period) <= TOL
        assert _err(a["U"], b["U"], c60.U_m) <= TOL
        assert _err(a["stress"], b["stress"], smax) <= TOL
        assert a["U"].context.prec == c30.ctx.mp.prec


def test_prepared_cycle_is_rounded_once():
    """An elastic cycle around a prepared mean strain: U_mean and the samples at 30 digits agree with 60."""
    m = Material("1", "0.1", Linear(UY, "0.025"))
    c30, c60 = (periodic_cycle(m, "0.01", "1", dps=d, U0="0.0100000000001") for d in (30, 60))
    assert _err(c30.U_mean, c60.U_mean, c60.U_mean) <= TOL
    for a, b in zip(c30.records(5), c60.records(5)):
        assert _err(a["U"], b["U"], c60.gamma) <= TOL


@pytest.mark.parametrize("name", FAMILIES)
def test_loading_from_rest_to_the_last_digit_near_the_thresholds(name):
    """Loading from rest is well conditioned at strains within 1e-12 of U_Y (and of U_y): U(eps) and the
    stress at 30 digits agree with 60 digits without extra guard digits."""
    from vep_exact.shear import imposed_shear, leg

    m = Material("1", "0.1", FAMILIES[name])
    ratios = ["0.999999999999", "1.000000000001", "3", "1e5"] + (
        ["0.499999999999", "0.500000000001"] if name == "linear" else [])
    strains = [str(Decimal(r) * Decimal(UY)) for r in ratios]
    a, b = imposed_shear(m, strains, rate="0.1", dps=30), imposed_shear(m, strains, rate="0.1", dps=60)
    la, lb = leg(FAMILIES[name], "0", strains, dps=30), leg(FAMILIES[name], "0", strains, dps=60)
    for x, y, s, t, p, q in zip(a.U, b.U, a.stress, b.stress, la, lb):
        assert _err(x, y, y) <= TOL and _err(s, t, t) <= TOL and _err(p, q, q) <= TOL
