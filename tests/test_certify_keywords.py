"""The certify=True keywords of the scene functions (periodic_cycle, imposed_shear, creep) and `vep cycle
--certify`: each returns the certified result type, whose enclosures contain the scene's mp value at twice
the digits; requests away from rest or without digits are refused in one line."""

from __future__ import annotations

import json
import subprocess
import sys

import flint  # noqa: F401  (the certify extra is part of the test extra: a missing package fails here)
import mpmath
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.certify_scenes import CertifiedCreepResult, CertifiedCycle, CertifiedValues
from vep_exact.creep import creep
from vep_exact.cycle import periodic_cycle
from vep_exact.cycle_moduli import moduli
from vep_exact.errors import InvalidParameter
from vep_exact.shear import imposed_shear

D = 30


def _inside(enc, ref, d=D):
    with mpmath.workdps(2 * d + 20):
        lo, hi = mpmath.mpf(enc[0]), mpmath.mpf(enc[1])
        tol = mpmath.mpf(10) ** -(2 * d - 8) * abs(ref)
        assert lo - tol <= ref <= hi + tol, (enc, ref)
        assert hi - lo <= mpmath.mpf(10) ** -(d - 1) * max(abs(lo), abs(hi)), enc


@pytest.mark.parametrize("yf", [Heaviside("0.05"), Linear("0.05", "0.02"), PowerLaw("0.05", 2), PowerLaw("0.05", "1.5"),
                                Sin2("0.05")], ids=lambda y: f"{y.kind}")
def test_periodic_cycle_certified_against_the_mp_cycle(yf):
    """U_m, G', G'' and every switch strain and time of the certified cycle against periodic_cycle and
    moduli at 60 digits (the stitched path's joints, a different route)."""
    m = Material("3", "0.2", yf)
    c = periodic_cycle(m, "0.13", omega="0.7", dps=D, certify=True)
    assert isinstance(c, CertifiedCycle)
    ref = periodic_cycle(m, "0.13", omega="0.7", dps=2 * D)
    mod = moduli(m, "0.13", omega="0.7", dps=2 * D)
    _inside(c.U_m_enclosure, ref.U_m)
    _inside(c.storage_enclosure, mod.storage)
    _inside(c.loss_enclosure, mod.loss)
    assert len(c.switch_strain_enclosures) == len(ref.switch_strains)
    for enc, e in zip(c.switch_strain_enclosures, ref.switch_strains):
        _inside(enc, e)
    for enc, t in zip(c.switch_time_enclosures, ref.switch_times):
        _inside(enc, t)


def test_imposed_shear_and_creep_delegate():
    m = Material("2", "0.5", PowerLaw("0.05", 2))
    r = imposed_shear(m, ["0.01", "0.2"], dps=D, certify=True)
    assert isinstance(r, CertifiedValues)
    ref = imposed_shear(m, ["0.01", "0.2"], dps=2 * D)
    for enc, u in zip(r.enclosures, ref.U):
        _inside(enc, u)
    c = creep(m, "0.3", ["0.1", "1"], dps=D, certify=True)
    assert isinstance(c, CertifiedCreepResult)
    for enc, u in zip(c.U_enclosure, creep(m, "0.3", ["0.1", "1"], dps=2 * D).U):
        _inside(enc, u)


@pytest.mark.parametrize("call, message", [
    (lambda: periodic_cycle(Material(1, 0, Heaviside(1)), 2, certify=True), "needs dps"),
    (lambda: periodic_cycle(Material(1, 0, Heaviside(1)), 2, dps=D, U0="0.5", certify=True), "from rest only"),
    (lambda: imposed_shear(Material(1, 1, Heaviside(1)), [1], rate=2, dps=D, certify=True), "from rest only"),
    (lambda: imposed_shear(Material(1, 1, Heaviside(1)), [1], U0="0.1", dps=D, certify=True), "from rest only"),
    (lambda: creep(Material(1, 1, Heaviside(1)), 2, [1], U0="0.1", dps=D, certify=True), "from rest only"),
    (lambda: creep(Material(1, 1, Heaviside(1)), 2, [1], certify=True), "needs dps"),
])
def test_refusals(call, message):
    with pytest.raises(InvalidParameter, match=message) as e:
        call()
    assert "\n" not in str(e.value)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "vep_exact", "cycle", *args], capture_output=True, text=True)


def test_cli_cycle_certify_json():
    p = _cli("--yield", "linear", "--U_Y", "0.05", "--U_y", "0.02", "--mu", "3", "--eta", "0.2", "--gamma", "0.13",
             "--omega", "0.7", "--dps", "30", "--certify", "--json")
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)[0]
    m = Material("3", "0.2", Linear("0.05", "0.02"))
    ref = periodic_cycle(m, "0.13", omega="0.7", dps=60)
    mod = moduli(m, "0.13", omega="0.7", dps=60)
    _inside(rec["U_m_enclosure"], ref.U_m)
    _inside(rec["storage_modulus_enclosure"], mod.storage)
    _inside(rec["loss_modulus_enclosure"], mod.loss)
    for k, t in enumerate(ref.switch_times, 1):
        _inside(rec[f"switch_time_{k}_enclosure"], t)
    with mpmath.workdps(60):
        assert abs(mpmath.mpf(rec["U_m"]) - ref.U_m) <= mpmath.mpf(10) ** -30 * ref.U_m


def test_cli_cycle_certify_refusals():
    base = ["--yield", "heaviside", "--U_Y", "0.05", "--gamma", "0.1"]
    for extra, msg in ((["--certify"], "needs dps"), (["--certify", "--dps", "20", "--U0", "0.01"], "from rest only")):
        p = _cli(*base, *extra)
        assert p.returncode != 0 and msg in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
