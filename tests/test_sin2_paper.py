"""The paper's sin^2(U/a) on the command line, and the small-amplitude coefficients of both sin^2 forms
(docs/errata.md) from an independent quadrature of the first-order law."""

from __future__ import annotations

import math

import mpmath
import pytest

from vep_exact import Material, Sin2
from vep_exact.cli import main
from vep_exact.cycle_moduli import moduli


def first_order_coefficients(c0, n=2):
    """h ~ c0 |U|^n (U_y = 0): 1 - G'/mu = (2 c0/(pi (n+1))) gamma^n int_0^1 x^(n+2)/sqrt(1-x^2) dx and
    G''/mu = (2 c0/pi) gamma^n int_0^1 x^(n+1) dx, to first order in c0 (the plastic strain c0 U^(n+1)/(n+1)
    of the loading leg in the G' integral of sqrt(gamma^2 - eps^2), the loss integral of U h dU)."""
    with mpmath.workdps(40):
        Ip = mpmath.quad(lambda x: x ** (n + 2) / mpmath.sqrt(1 - x * x), [0, 1])
        Il = mpmath.quad(lambda x: x ** (n + 1), [0, 1])
        return float(2 * c0 / (mpmath.pi * (n + 1)) * Ip), float(2 * c0 / mpmath.pi * Il)


@pytest.mark.parametrize("form", ["library", "paper"])
def test_small_amplitude_coefficients_of_both_sin2_forms(form):
    """Library Sin2(U_Y): 1 - G'/mu = (pi^2/32) r^2, G''/mu = (pi/8) r^2 (r = gamma/U_Y); the paper's
    sin^2(U/a): r^2/8 and r^2/(2 pi) (r = gamma/a) -- the rows of docs/errata.md."""
    if form == "library":
        yf, scale, c0 = Sin2(1.0), 1.0, (math.pi / 2) ** 2          # h = sin^2(pi U/2) ~ (pi/2)^2 U^2
        table = (math.pi ** 2 / 32, math.pi / 8)
    else:
        yf, scale, c0 = Sin2.from_paper(0.25), 0.25, 1 / 0.25 ** 2  # h = sin^2(U/a) ~ U^2/a^2
        table = (1 / 8, 1 / (2 * math.pi))
    cp, cl = first_order_coefficients(c0)
    r = 1e-3
    res = moduli(Material(1, 0, yf), r * scale, dps=30)
    dp, dl = float(1 - res.storage) / r ** 2, float(res.loss) / r ** 2
    assert abs(dp / (cp * scale ** 2) - 1) < 1e-5 and abs(dl / (cl * scale ** 2) - 1) < 1e-5
    assert abs(dp - table[0]) < 1e-5 * table[0] and abs(dl - table[1]) < 1e-5 * table[1]
    if form == "library":   # the values quoted for Sin2(1) at gamma = 1e-3
        assert f"{1 - float(res.storage):.3e}" == "3.084e-07" and f"{float(res.loss):.3e}" == "3.927e-07"


def test_cli_yield_sin2_paper(capsys):
    assert main(["moduli", "--yield", "sin2-paper", "--a", "0.1", "--gamma", "1e-3", "--json"]) == 0
    out = capsys.readouterr().out
    ref = moduli(Material(1, 0, Sin2.from_paper(0.1)), 1e-3)
    import json

    rec = json.loads(out)[0]
    # --a 0.1 is read exactly (U_Y = pi/20), the API's float 0.1 is 0.1 + 5.6e-18: the same moduli within
    # float64's stated accuracy, and the command's within its error estimate of the 40-digit value at a = 1/10
    assert rec["storage_modulus"] == pytest.approx(float(ref.storage), rel=1e-15)
    assert rec["loss_modulus"] == pytest.approx(float(ref.loss), rel=1e-15)
    exact = moduli(Material(1, 0, Sin2.from_paper("0.1")), "0.001", dps=40)
    for key, v in (("storage_modulus", exact.storage), ("loss_modulus", exact.loss)):
        assert abs(rec[key] - float(v)) <= max(rec["error_estimate"], 4e-16 * abs(float(v))), key
    assert abs(rec["storage_modulus"] - (1 - 0.01 ** 2 / 8)) < 1e-9


@pytest.mark.parametrize("argv, message", [
    (["--yield", "sin2-paper"], "needs --a"),
    (["--yield", "sin2", "--a", "0.1"], "--a goes with --yield sin2-paper"),
    (["--yield", "sin2-paper", "--a", "0.1", "--U_Y", "1"], "does not go with --yield sin2-paper"),
    (["--yield", "sin2-paper", "--a", "-1"], "must be > 0"),
])
def test_cli_yield_sin2_paper_bad_options(capsys, argv, message):
    assert main(["moduli", "--gamma", "0.1"] + argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_cli_sin2_paper_reads_a_exactly_at_high_precision():
    """`--yield sin2-paper --a 1 --dps 40`: U_Y = pi/2 to 40 digits (not a float), the same moduli as
    Sin2 given pi/2 as a 45-digit string."""
    import io
    import contextlib

    import mpmath

    from vep_exact import Material, Sin2, moduli
    from vep_exact.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["moduli", "--yield", "sin2-paper", "--a", "1", "--gamma", "3", "--dps", "40", "--json"]) == 0
    import json

    rec = json.loads(out.getvalue())[0]
    mpmath.mp.dps = 45
    ref = moduli(Material(1, 0, Sin2(mpmath.nstr(mpmath.pi / 2, 45))), "3", dps=40)
    assert abs(mpmath.mpf(str(rec["storage_modulus"])) - ref.storage) < mpmath.mpf(10) ** -38
