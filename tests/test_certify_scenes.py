"""Certified loading, creep and cycle amplitude (vep_exact.certify_scenes): thresholds and exact
differences, the CLI's --certify, and the one-line refusals."""

from __future__ import annotations

import json
import subprocess
import sys

import flint  # noqa: F401  (the certify extra is part of the test extra: a missing package fails here)
import mpmath
import pytest

from vep_exact import CustomYield, Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.certify_scenes import certified_creep, certified_cycle_amplitude, certified_loading
from vep_exact.creep import creep
from vep_exact.errors import InvalidParameter
from vep_exact.precision import PiMultiple

D = 30


def _inside(enc, ref, d=D):
    with mpmath.workdps(2 * d + 20):
        lo, hi = mpmath.mpf(enc[0]), mpmath.mpf(enc[1])
        tol = mpmath.mpf(10) ** -(2 * d - 6) * abs(ref)
        assert lo - tol <= ref <= hi + tol, (enc, ref)
        assert hi - lo <= mpmath.mpf(10) ** -(d - 1) * max(abs(lo), abs(hi)), enc


@pytest.mark.parametrize("excess", ["1e-12", "1e-25"])
def test_yield_time_keeps_the_digits_of_sigma_minus_mu_UY(excess):
    """sigma = mu U_Y (1 + excess): t_Y = lambda log(sigma/(sigma - mu U_Y)) with the difference exact;
    the reference is plain mpmath at 120 digits (a float sigma would keep only 16 - 12 digits of it)."""
    mu, eta, UY = "100", "10", "0.05"
    sigma = f"5.{'0' * (int(excess[3:]) - 1)}5"
    r = certified_creep(Material(mu, eta, Heaviside(UY)), sigma, ["0"], dps=D)
    with mpmath.workdps(120):
        s = mpmath.mpf(sigma)
        _inside(r.yield_time_enclosure, mpmath.mpf("0.1") * mpmath.log(s / (s - 5)))
        _inside(r.eta_eff_enclosure, 10 * s / (s - 5))


@pytest.mark.parametrize("yf", [Linear("0.05", "0.02"), PowerLaw("0.05", 1), PowerLaw("0.05", 2)],
                         ids=["linear", "power1", "power2"])
def test_creep_at_the_yield_stress(yf):
    """sigma = mu U_Y exactly (g = 0, the double root of the power law n = 2): U(t) against the mp route
    at 60 digits; the flow stops, eta_eff = inf."""
    m = Material("100", "10", yf)
    r = certified_creep(m, "5", ["0.01", "0.1", "2"], dps=D)
    ref = creep(m, "5", ["0.01", "0.1", "2"], dps=2 * D)
    for enc, u in zip(r.U_enclosure, ref.U):
        _inside(enc, u)
    assert r.eta_eff_enclosure == ("inf", "inf") and r.effective_viscosity == mpmath.inf


def test_creep_at_the_onset_time():
    """A time inside the ball of the onset time t_y: the enclosure is the union of the elastic and the
    plastic pieces and still holds U(t) (both pieces meet at U_y)."""
    m = Material("100", "10", Linear("0.05", "0.02"))
    ty = certified_creep(m, "7", ["0"], dps=D).onset_time
    with mpmath.workdps(80):
        t = mpmath.mpf("0.1") * mpmath.log(mpmath.mpf(7) / 5)
        r = certified_creep(m, "7", [t], dps=D)
        _inside(r.U_enclosure[0], mpmath.mpf("0.02"))
    assert abs(ty - t) < mpmath.mpf(10) ** -29 * t


def test_negative_stress_and_strain_are_odd():
    m = Material("2", "1", PowerLaw("1", 2))
    a, b = certified_creep(m, "3", ["0.7"], dps=D), certified_creep(m, "-3", ["0.7"], dps=D)
    assert b.U_enclosure[0] == tuple("-" + x for x in reversed(a.U_enclosure[0]))
    assert certified_loading(m, "-1", dps=D).enclosures[0] == tuple(
        "-" + x for x in reversed(certified_loading(m, "1", dps=D).enclosures[0]))


def test_loading_and_amplitude_below_the_thresholds_are_exact():
    m = Material("1", "0", Linear("1", "0.5"))
    assert certified_loading(m, "0.25", dps=D).enclosures[0][0] == "2.5000000000000000000000000000000e-1"
    assert certified_cycle_amplitude(m, ["0.25"], dps=D).enclosures[0] == ("2.5000000000000000000000000000000e-1",) * 2


@pytest.mark.parametrize("call, message", [
    (lambda: certified_loading(Material(1, 0, PowerLaw(1, PiMultiple(1))), "1", dps=D), "no exact rational"),
    (lambda: certified_cycle_amplitude(Material(1, 0, CustomYield("Min(1, Max(0, Abs(U) - 0.01)/0.05)")), "1", dps=D),
     "certified: U_y = 0"),
    (lambda: certified_creep(Material(1, 1, Sin2(1)), "2", ["1"], dps=D), "sin2 creep has no closed form"),
    (lambda: certified_creep(Material(1, 0, Heaviside(1)), "2", ["1"], dps=D), "eta = 0"),
    (lambda: certified_loading(Material(1, 0, Sin2(PiMultiple("1/2"))), "1", dps=D), "no exact rational"),
    (lambda: certified_creep(Material(1, 1, Heaviside(1)), "2", ["1", "0.5"], dps=D), "non-decreasing"),
    (lambda: certified_cycle_amplitude(Material(1, 0, Heaviside(1)), "0", dps=D), "must be > 0"),
])
def test_refusals_in_one_line(call, message):
    with pytest.raises(InvalidParameter, match=message) as exc:
        call()
    assert "\n" not in str(exc.value)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "vep_exact", "creep", *args], capture_output=True, text=True)


def test_cli_creep_certify_json():
    p = _cli("--yield", "heaviside", "--U_Y", "0.05", "--mu", "100", "--eta", "10", "--stress", "7",
             "--time", "0.01,1", "--certify", "--dps", "30", "--json")
    assert p.returncode == 0, p.stderr
    recs = json.loads(p.stdout)
    with mpmath.workdps(80):
        _inside(recs[0]["yield_time_enclosure"], mpmath.mpf("0.1") * mpmath.log(mpmath.mpf(7) / 2))
        _inside(recs[0]["eta_eff_enclosure"], mpmath.mpf(35))
        _inside(recs[0]["U_enclosure"], mpmath.mpf("0.07") * -mpmath.expm1(-mpmath.mpf("0.1")))
        _inside(recs[1]["U_enclosure"], mpmath.mpf("0.05"))              # U_Y past the yield time
    assert recs[0]["yield_time"].startswith("0.12527629684953679956881206219")


def test_cli_creep_certify_table_and_refusals():
    base = ["--yield", "linear", "--U_Y", "0.05", "--U_y", "0.01", "--mu", "100", "--eta", "10", "--stress", "3",
            "--time", "0:1:2"]
    p = _cli(*base, "--certify", "--dps", "20")
    assert p.returncode == 0, p.stderr
    assert "yield_time=none" in p.stdout and "effective_viscosity=inf..inf" in p.stdout
    for extra, msg in ((["--certify"], "needs --dps"), (["--certify", "--dps", "20", "--U0", "0.01"], "from rest")):
        p = _cli(*base, *extra)
        assert p.returncode != 0 and msg in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
