"""The vep command line: shear, shared conventions, one-line errors with exit status 2."""

import json
import subprocess
import sys

import pytest

from vep_exact.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_shear_json(capsys):
    code, out, err = run(capsys, "shear", "--yield", "power", "--n", "2", "--U_Y", "0.2", "--strain", "0.1,0.5,2",
                         "--mu", "100", "--json")
    assert code == 0, err
    rec = json.loads(out)
    assert [r["strain"] for r in rec] == [0.1, 0.5, 2.0]
    import math
    assert rec[1]["U"] == pytest.approx(0.2 * math.tanh(2.5), rel=1e-15)
    assert rec[1]["stress"] == pytest.approx(100 * rec[1]["U"], rel=1e-15)


def test_shear_dps_keeps_all_digits(capsys):
    code, out, _ = run(capsys, "shear", "--yield", "linear", "--U_Y", "1", "--U_y", "0.5", "--strain", "2",
                       "--dps", "40", "--json")
    assert code == 0
    rec = json.loads(out)[0]
    assert isinstance(rec["U"], str)
    import mpmath
    ctx = mpmath.MPContext()
    ctx.dps = 60
    exact = 1 - ctx.mpf("0.5") * ctx.exp(-(ctx.mpf(2) - ctx.mpf("0.5")) / ctx.mpf("0.5"))
    assert abs(ctx.mpf(rec["U"]) - exact) < ctx.mpf(10) ** -39


def test_ranges_and_csv(capsys):
    code, out, _ = run(capsys, "shear", "--U_Y", "1", "--strain", "1e-3:1e3:7:log", "--csv")
    assert code == 0
    lines = out.strip().splitlines()
    assert lines[0] == "# units: strain=1,U=1,stress=Pa"
    assert lines[1] == "strain,U,stress" and len(lines) == 9
    assert float(lines[2].split(",")[0]) == 1e-3 and float(lines[-1].split(",")[0]) == 1e3
    code, out, _ = run(capsys, "shear", "--U_Y", "1", "--strain", "0:2:5")
    lines = out.strip().splitlines()
    assert code == 0 and len(lines) == 7 and lines[1].split() == ["[1]", "[1]", "[Pa]"]


@pytest.mark.parametrize("argv, words", [
    (["shear", "--U_Y", "0", "--strain", "1"], "U_Y"),
    (["shear", "--U_Y", "1", "--strain", "1,,2"], "empty item"),
    (["shear", "--U_Y", "1", "--strain", "a"], "not a number"),
    (["shear", "--U_Y", "1", "--strain", "1:2"], "start:stop:count"),
    (["shear", "--U_Y", "1", "--strain", "0:2:3:log"], "log range"),
    (["shear", "--U_Y", "1", "--strain", "1:2:x"], "count"),
    (["shear", "--yield", "linear", "--U_Y", "1", "--U_y", "1", "--strain", "1"], "U_y"),
    (["shear", "--yield", "power", "--U_Y", "1", "--n", "-1", "--strain", "1"], "n="),
    (["shear", "--yield", "power", "--U_Y", "1", "--n", "nan", "--strain", "1"], "finite"),
    (["shear", "--U_Y", "1", "--strain", "1", "--mu", "-3"], "mu"),
    (["shear", "--U_Y", "1", "--strain", "1", "--eta", "inf"], "eta"),
    (["shear", "--U_Y", "1", "--strain", "1", "--dps", "3"], "dps"),
    (["shear", "--U_Y", "1", "--strain", "1", "--dps", "x"], "dps"),
    (["shear", "--strain", "1"], "needs --U_Y"),
    (["shear", "--U_Y", "1"], "strain"),
    (["shear", "--yield", "custom", "--strain", "1"], "formula"),
    (["shear", "--yield", "bogus", "--U_Y", "1", "--strain", "1"], "invalid choice"),
    (["shear", "--U_Y", "1", "--n", "2", "--strain", "1"], "--n goes with"),
    (["nosuchcommand"], "invalid choice"),
])
def test_bad_input_one_line_exit_2(capsys, argv, words):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("vep: error:") and words in err
    assert "Traceback" not in err


def test_console_script_exit_status():
    p = subprocess.run([sys.executable, "-m", "vep_exact", "shear", "--U_Y", "-1", "--strain", "1"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.startswith("vep: error:") and p.stderr.count("\n") == 1


# ----------------------------------------------------------------------------- families from the registry
@pytest.fixture
def registered(monkeypatch):
    """Two families registered for one test: a Heaviside under a new kind, and a power law whose
    default exponent is 3 (registry line only, no edit of the CLI)."""
    from dataclasses import dataclass

    from vep_exact import families

    @dataclass(frozen=True, repr=False)
    class Abrupt(families.Heaviside):
        kind = "abrupt"

    @dataclass(frozen=True, repr=False)
    class Cubic(families.PowerLaw):
        kind = "cubic"

    monkeypatch.setitem(families._FAMILIES, "abrupt", (Abrupt, {}))
    monkeypatch.setitem(families._FAMILIES, "cubic", (Cubic, {"n": 3.0}))
    return families


def test_a_registered_family_is_a_yield_choice_with_its_defaults(registered, capsys):
    strain = ["--strain", "0.05,0.2,0.7", "--mu", "3"]
    _, ref, _ = run(capsys, "shear", "--yield", "heaviside", "--U_Y", "0.1", *strain)
    code, out, err = run(capsys, "shear", "--yield", "abrupt", "--U_Y", "0.1", *strain)
    assert code == 0, err
    assert out == ref
    _, ref, _ = run(capsys, "shear", "--yield", "power", "--U_Y", "0.1", "--n", "3", *strain)
    code, out, err = run(capsys, "shear", "--yield", "cubic", "--U_Y", "0.1", *strain)
    assert code == 0, err
    assert out == ref
    code, _, err = run(capsys, "shear", "--yield", "abrupt", "--U_Y", "0.1", "--n", "2", *strain)
    assert code == 2 and "--n goes with --yield power or cubic, not abrupt" in err


def test_a_registered_family_is_a_fit_kind(registered):
    import numpy as np

    from vep_exact.fitting import HEAVISIDE_COEFFICIENT, model_moduli, recipe
    from vep_exact.fitting.parameters import fit_kinds, parameter_names

    assert "abrupt" in fit_kinds() and parameter_names("cubic") == ("mu", "eta", "U_Y", "n")
    g = 0.05 * np.geomspace(1e-2, 50, 30)
    gp, gpp = model_moduli("heaviside", 100.0, 2.0, 0.05, g)
    rec = recipe(g, gp, gpp, yield_function="abrupt")   # its coefficient by quadrature, not the closed form
    assert rec.coefficient == pytest.approx(HEAVISIDE_COEFFICIENT, rel=1e-9)
    assert rec.U_Y == pytest.approx(recipe(g, gp, gpp).U_Y, rel=1e-9)
