"""Certified enclosures (Arb balls, python-flint): every interval contains a value at twice the digits
computed through another route, and is at most 10^-(d-1) wide relative."""

from __future__ import annotations

import json
import subprocess
import sys
from decimal import Decimal
from fractions import Fraction

import flint  # noqa: F401  (the certify extra is part of the test extra: a missing package fails here)
import mpmath
import pytest

from vep_exact import CustomYield, Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.cycle_moduli import moduli
from vep_exact.errors import InvalidParameter
from vep_exact.precision import PiMultiple

UY = "0.05"
RATIOS = ["1e-6", "1e-3", "0.5", "0.999999999999", "1.000000000001", "3", "50", "1e4", "1e8"]
FAMILIES = {"heaviside": Heaviside(UY), "linear": Linear(UY), "linear_Uy_0.999": Linear(UY, "0.04995"),
            "linear_Uy_0.3": Linear(UY, "0.015"), "power1": PowerLaw(UY, 1), "power2": PowerLaw(UY, 2),
            "sin2": Sin2(UY)}


@pytest.fixture(autouse=True)
def _global_precision():
    with mpmath.workdps(250):
        yield


def _mpf(q):
    q = Fraction(q)
    return mpmath.mpf(q.numerator) / q.denominator


def _heaviside(g, Y):
    """Plain mpmath closed forms at 250 digits (x = 4 asin(sqrt(U_Y/gamma)), the form of the paper)."""
    g, Y = _mpf(g), _mpf(Y)
    if g <= Y:
        return g, mpmath.mpf(1), mpmath.mpf(0)
    r = Y / g
    x = 4 * mpmath.asin(mpmath.sqrt(r))
    return Y, (x - mpmath.sin(x)) / (2 * mpmath.pi), 4 * r * (1 - r) / mpmath.pi


def _check(res, ref, d):
    for key, value in zip(("U_m", "storage", "loss"), ref):
        lo, hi = (mpmath.mpf(v) for v in getattr(res, f"{key}_enclosure"))
        assert lo <= value <= hi, (key, lo, value, hi)
        width = (hi - lo) / abs(value) if value else hi - lo
        assert width <= mpmath.mpf(10) ** -(d - 1), (key, width)


@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("name", list(FAMILIES))
def test_enclosures_contain_the_value_at_twice_the_digits(name, ratio):
    """Heaviside against its closed form in plain mpmath; the others against the library's mp route (its
    Gauss-Legendre quadrature in s and safeguarded Newton, not Arb) at 60 digits."""
    yf = FAMILIES[name]
    g = str(Decimal(ratio) * Decimal(UY))
    m = Material("1.7e3", "30", yf)
    res = moduli(m, g, omega="2", dps=30, certify=True)
    if name == "heaviside":
        Um, g1, g2 = _heaviside(g, UY)
        ref = (Um, 1700 * g1, 1700 * g2 + 60)
    else:
        r = moduli(m, g, omega="2", dps=60)
        ref = (mpmath.mpf(r.U_m), mpmath.mpf(r.storage), mpmath.mpf(r.loss))
    _check(res, ref, 30)
    # the plain values are the midpoints rounded to 30 digits: within an ulp of the enclosures
    lo, hi = (mpmath.mpf(v) for v in res.storage_enclosure)
    assert lo - 2 * res.ctx.eps * hi <= res.storage <= hi + 2 * res.ctx.eps * hi


@pytest.mark.parametrize("name", ["heaviside", "linear", "linear_Uy_0.3", "power2", "sin2"])
def test_one_hundred_digits(name):
    yf = FAMILIES[name]
    m = Material("1", "0", yf)
    for g in ("0.0500000000000000000001", "0.15", "500"):
        res = moduli(m, g, dps=100, certify=True)
        if name == "heaviside":
            ref = _heaviside(g, UY)
        else:
            r = moduli(m, g, dps=200)
            ref = (mpmath.mpf(r.U_m), mpmath.mpf(r.storage), mpmath.mpf(r.loss))
        _check(res, ref, 100)


def test_arrays_keep_their_shape():
    res = moduli(Material("1", "0", Linear(UY)), ["0.01", "0.1", "1"], dps=20, certify=True)
    assert res.storage.shape == (3,) and len(res.storage_enclosure) == 3 and res.method == "certified"
    assert [len(r) for r in res.records()] == [8, 8, 8]


@pytest.mark.parametrize("yf", [CustomYield("Min(1, Max(0, Abs(U) - 0.01)/0.05)")], ids=lambda y: y.kind)
def test_what_cannot_be_certified_is_refused_in_one_line(yf):
    with pytest.raises(InvalidParameter, match=r"cannot be certified|certified: U_y = 0") as e:  # one line
        moduli(Material("1", "0", yf), "0.1", dps=30, certify=True)
    assert "\n" not in str(e.value)


def test_refusals_without_digits_or_exact_parameters():
    with pytest.raises(InvalidParameter, match="certify=True needs dps"):
        moduli(Material("1", "0", Heaviside(UY)), "0.1", certify=True)
    with pytest.raises(InvalidParameter, match="no exact rational value"):
        moduli(Material("1", "0", Heaviside(PiMultiple(1))), "10", dps=30, certify=True)


def test_cli_json_has_the_enclosure_keys():
    out = subprocess.run([sys.executable, "-m", "vep_exact", "moduli", "--yield", "heaviside", "--U_Y", UY,
                          "--gamma", "0.05000000000005", "--dps", "30", "--certify", "--json"],
                         capture_output=True, text=True, check=True).stdout
    rec = json.loads(out)[0]
    Um, g1, g2 = _heaviside("0.05000000000005", UY)
    for key, value in (("storage_modulus", g1), ("loss_modulus", g2), ("U_m", Um)):
        lo, hi = rec[f"{key}_enclosure"]
        assert mpmath.mpf(lo) <= value <= mpmath.mpf(hi)
        assert abs(mpmath.mpf(rec[key]) - value) <= mpmath.mpf("1e-29") * value
    err = subprocess.run([sys.executable, "-m", "vep_exact", "moduli", "--yield", "custom", "--formula",
                          "Min(1, Max(0, Abs(U) - 0.01)/0.05)", "--gamma", "0.1", "--dps", "30", "--certify"],
                         capture_output=True, text=True)
    assert err.returncode == 2 and len(err.stderr.strip().splitlines()) == 1 and "certified: U_y = 0" in err.stderr
