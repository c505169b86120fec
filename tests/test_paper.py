"""Tests of ``vep paper``: the files, and the numbers of every CSV against the library at 30 digits.

The generation runs once (quick mode: fewer points, same figures) into a
temporary directory.  For each CSV a sample of rows is recomputed here with
the library's public calls in an mp(30) context, written out independently of
vep_exact.paper (its own materials, its own mapping of the columns), and the
float64 numbers in the file must agree to ~1e-12 relative.  A few rows are also
held against closed forms and limits that do not go through the library
(Table I responses, the creep flow rate, cycle closure, moduli plateaux, the
large-amplitude G' coefficient 16/(3 pi) instead of the printed 4/pi).
"""

from __future__ import annotations

import csv
import math
import os
import random

import numpy as np
import pytest

import matplotlib  # noqa: E402,F401 (a test dependency: fail, never skip)

from vep_exact import cli
from vep_exact.context import mp
from vep_exact.material import Material
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2

STEMS = ["fig1_responses_from_rest", "fig2_creep", "fig3_cycles", "fig4_moduli", "fig5_phase_diagram"]
COLUMNS = ["panel", "model", "param_name", "param_value", "along_name", "along", "x_name", "x", "y_name", "y"]
CTX = mp(30)
TOL = 1e-12


@pytest.fixture(scope="module")
def outdir(tmp_path_factory):
    from vep_exact.paper import generate

    d = tmp_path_factory.mktemp("paper")
    generate(str(d), quick=True, formats=("png", "pdf"), dpi=60)
    return d


def _rows(outdir, stem):
    with open(os.path.join(outdir, stem + ".csv"), newline="") as fh:
        r = csv.reader(fh)
        header = next(r)
        assert header == COLUMNS
        rows = []
        for line in r:
            d = dict(zip(header, line))
            for k in ("along", "x", "y"):
                d[k] = float(d[k])
            d["param_value"] = float(d["param_value"]) if d["param_value"] else None
            rows.append(d)
    return rows


def _sample(rows, k, seed, pred=lambda r: True):
    pool = [r for r in rows if pred(r) and not r["model"].startswith("line:")]
    assert pool, "no rows to sample"
    return random.Random(seed).sample(pool, min(k, len(pool)))


def _close(csv_value, exact, tol=TOL):
    exact = float(exact)
    assert abs(csv_value - exact) <= tol * max(1.0, abs(exact)), (csv_value, exact)


# ----------------------------------------------------------------------------- files
def test_all_files_written(outdir):
    for stem in STEMS:
        for ext in ("csv", "png", "pdf"):
            p = outdir / f"{stem}.{ext}"
            assert p.is_file() and p.stat().st_size > 500, p
        assert (outdir / f"{stem}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (outdir / f"{stem}.pdf").read_bytes()[:5] == b"%PDF-"
    index = (outdir / "README.md").read_text()
    for stem in STEMS:
        for ext in ("csv", "png", "pdf"):
            assert f"{stem}.{ext}" in index


def test_csv_numbers_are_finite(outdir):
    for stem in STEMS:
        rows = _rows(outdir, stem)
        assert len(rows) > 50
        assert all(math.isfinite(r["x"]) and math.isfinite(r["y"]) and math.isfinite(r["along"]) for r in rows)


# ----------------------------------------------------------------------------- figure 1
YF1 = {"heaviside": Heaviside("1"), "linear": Linear("1", "0.75"), "power1": PowerLaw("1", "1"),
       "power2": PowerLaw("1", "2"), "sin2": Sin2("1")}


def test_fig1_against_mp30(outdir):
    from vep_exact.shear import elastic_strain

    rows = _rows(outdir, "fig1_responses_from_rest")
    assert {r["model"] for r in rows} == set(YF1)
    for r in _sample(rows, 12, 1):
        yf = YF1[r["model"]]
        if r["panel"] == "a":
            assert r["x_name"] == "U/U_Y" and r["y_name"] == "h"
            exact = yf.h(CTX.array([r["x"]]), CTX)[0]
        else:
            assert r["x_name"] == "eps/U_Y" and r["y_name"] == "U/U_Y"
            exact = elastic_strain(yf, CTX.array([r["x"]]), ctx=CTX)[0]
        _close(r["y"], exact)


def test_fig1_table_I_closed_forms(outdir):
    # Table I with U_Y = 1: (U/U_Y)^1 -> 1 - exp(-eps); ^2 -> tanh(eps); library sin^2(pi U/2) -> (2/pi) atan(pi eps/2)
    rows = [r for r in _rows(outdir, "fig1_responses_from_rest") if r["panel"] == "b"]
    forms = {"power1": lambda e: -math.expm1(-e), "power2": math.tanh,
             "sin2": lambda e: 2 / math.pi * math.atan(math.pi * e / 2), "heaviside": lambda e: min(e, 1.0)}
    for r in rows:
        if r["model"] in forms:
            assert abs(r["y"] - forms[r["model"]](r["x"])) < 1e-14, r


# ----------------------------------------------------------------------------- figure 2
def test_fig2_against_mp30(outdir):
    from vep_exact.creep import creep

    rows = _rows(outdir, "fig2_creep")
    mats = {"heaviside": Material("1", "1", Heaviside("1")), "linear": Material("1", "1", Linear("1", "0.75"))}
    assert {r["param_value"] for r in rows} == {0.5, 0.7, 0.9, 1.1, 1.3, 1.5}
    for r in _sample(rows, 12, 2):
        res = creep(mats[r["model"]], r["param_value"], CTX.array([r["along"]]), ctx=CTX)
        exact = res.U[0] if r["panel"] == "U" else res.strain_rate[0]   # mu = eta = U_Y = 1
        _close(r["y"], exact)


def test_fig2_heaviside_flow_rate_and_yield_time(outdir):
    # above yield the abrupt material flows at (sigma - mu U_Y)/eta after t_Y = -lambda log(1 - mu U_Y/sigma)
    rows = _rows(outdir, "fig2_creep")
    for s in (1.1, 1.3, 1.5):
        tY = -math.log1p(-1 / s)
        rate = [r for r in rows if r["model"] == "heaviside" and r["panel"] == "rate" and r["param_value"] == s]
        U = [r for r in rows if r["model"] == "heaviside" and r["panel"] == "U" and r["param_value"] == s]
        assert any(abs(r["x"] - tY) < 1e-12 for r in U)          # the kink is a node
        for r in rate:
            if r["x"] > tY + 1e-9:
                assert abs(r["y"] - (s - 1)) < 1e-13
        for r in U:
            if r["x"] < tY - 1e-9:                            # elastic loading U = s (1 - exp(-t))
                assert abs(r["y"] + s * math.expm1(-r["x"])) < 1e-13


# ----------------------------------------------------------------------------- figure 3
def test_fig3_against_mp30(outdir):
    from vep_exact.cycle import cycle_amplitude
    from vep_exact.shear import leg

    rows = _rows(outdir, "fig3_cycles")
    mats = {"heaviside": Material("1", "0", Heaviside("1")), "linear": Material("1", "0", Linear("1", "0.5"))}
    for r in _sample(rows, 12, 3):
        m = mats[r["model"]]
        g = CTX.convert(r["param_value"])
        Um = cycle_amplitude(m, g, CTX)
        e = CTX.convert(r["along"])
        if r["along_name"].startswith("up"):
            exact = leg(m, -Um, e + g, CTX)
        else:
            assert r["along_name"].startswith("down")
            exact = leg(m, Um, e - g, CTX)
        _close(r["y"], exact)


def test_fig3_cycles_close(outdir):
    # the periodic state: up-leg from (-gamma, -U_m) ends at (gamma, U_m); U(eps) on the down-leg is -U_up(-eps)
    rows = _rows(outdir, "fig3_cycles")
    for model in ("heaviside", "linear"):
        for g in (0.75, 1.1, 1.8):
            up = {r["x"]: r["y"] for r in rows if r["model"] == model and r["param_value"] == g
                  and r["along_name"].startswith("up")}
            down = {r["x"]: r["y"] for r in rows if r["model"] == model and r["param_value"] == g
                    and r["along_name"].startswith("down")}
            assert abs(up[g] - down[g]) < 1e-13 and abs(up[-g] - down[-g]) < 1e-13
            assert abs(up[g] + up[-g]) < 1e-13
            for e, u in up.items():
                assert abs(down[-e] + u) < 1e-13
            if model == "heaviside":
                assert abs(up[g] - min(g, 1.0)) < 1e-15


# ----------------------------------------------------------------------------- figure 4
MATS4 = {"a": ("1.7e3", "0.045", "30"), "b": ("100", "0.2", "15"), "c": ("1", "1", "0.08")}


def _model4(key, mu, UY, eta):
    return {"abrupt_ep": Material(mu, "0", Heaviside(UY)), "abrupt_vep": Material(mu, eta, Heaviside(UY)),
            "smooth_vep": Material(mu, eta, PowerLaw(UY, "2"))}[key]


def test_fig4_against_mp30(outdir):
    from vep_exact.cycle_moduli import moduli

    rows = _rows(outdir, "fig4_moduli")
    assert {r["model"] for r in rows if r["panel"] in "abc" and not r["model"].startswith("line:")} == \
        {"abrupt_ep", "abrupt_vep", "smooth_vep"}
    picks = _sample(rows, 6, 4, lambda r: r["panel"] in "abc" and r["model"] == "smooth_vep")
    picks += _sample(rows, 4, 5, lambda r: r["panel"] in "abc" and r["model"] != "smooth_vep")
    for r in picks:
        mu, UY, eta = MATS4[r["panel"]]
        res = moduli(_model4(r["model"], mu, UY, eta), CTX.convert(r["along"]), r["param_value"], CTX)
        _close(r["y"], res.storage if r["y_name"] == "G'" else res.loss)
    # (d) strain-rate frequency superposition: gamma = along, omega = gammadot0 / gamma
    m = _model4("smooth_vep", "1", "1", "0.08")
    for r in _sample(rows, 3, 6, lambda r: r["panel"] == "d"):
        g, gd = r["along"], r["param_value"]
        om = gd / g
        assert abs(r["x"] - om / gd) <= 1e-15 * r["x"]
        res = moduli(m, CTX.convert(g), CTX.convert(om), CTX)
        _close(r["y"], res.storage if r["y_name"] == "G'/mu" else res.loss)


def test_fig4_plateaux_and_drawn_asymptotes(outdir):
    rows = _rows(outdir, "fig4_moduli")
    for panel, (mu, UY, eta) in MATS4.items():
        mu, UY, eta = float(mu), float(UY), float(eta)
        sel = [r for r in rows if r["panel"] == panel]
        for r in sel:
            if r["model"] in ("abrupt_ep", "abrupt_vep") and r["x"] <= UY:   # linear regime of the abrupt model
                want = mu if r["y_name"] == "G'" else (eta if r["model"] == "abrupt_vep" else 0.0)
                assert abs(r["y"] - want) <= 1e-12 * mu
            if r["model"] == "line:large_Gp":
                assert abs(r["y"] - 16 / (3 * math.pi) * mu * (UY / r["x"]) ** 1.5) <= 1e-14 * r["y"]
            if r["model"] == "line:printed_Gp_4_over_pi":
                assert panel == "c" and abs(r["y"] - 4 / math.pi * mu * (UY / r["x"]) ** 1.5) <= 1e-14 * r["y"]
            if r["model"] == "line:large_Gpp_vep":
                assert abs(r["y"] - (4 * mu * UY / (math.pi * r["x"]) + eta)) <= 1e-14 * r["y"]


def test_large_amplitude_storage_coefficient_is_16_over_3pi_not_4_over_pi():
    """Paper eq. Gsecondhigh prints G' ~ (4/pi) mu (U_Y/gamma)^(3/2); the exact abrupt model gives 16/(3 pi)."""
    from vep_exact.cycle_moduli import moduli

    m = Material("1", "0", Heaviside("1"))
    g = CTX.convert("1e8")
    coeff = float(moduli(m, g, 1, CTX).storage * g ** CTX.convert("1.5"))
    assert abs(coeff - 16 / (3 * math.pi)) < 1e-6
    assert abs(coeff - 4 / math.pi) > 0.4
    loss = float(moduli(m, g, 1, CTX).loss * g)          # G'' ~ (4/pi) mu U_Y / gamma (as printed)
    assert abs(loss - 4 / math.pi) < 1e-6


# ----------------------------------------------------------------------------- figure 5
def test_fig5_against_mp30(outdir):
    from vep_exact.creep import creep
    from vep_exact.cycle import cycle_amplitude
    from vep_exact.shear import leg, startup

    rows = _rows(outdir, "fig5_phase_diagram")
    abrupt = Material("1", "1", Heaviside("1"))
    smooth = Material("1", "1", Linear("1", "0.5"))
    models = {r["model"] for r in rows}
    assert {"creep heaviside", "startup linear", "cycle linear", "line:elastic_fluid", "line:plastic_fluid"} <= models
    for r in _sample(rows, 4, 7, lambda r: r["model"] == "creep heaviside"):
        res = creep(abrupt, r["param_value"], CTX.array([r["along"]]), ctx=CTX)
        _close(r["y"], res.U[0])
        _close(r["x"], res.strain_rate[0])                 # Wi_M / U_Y = eta rate/(mu U_Y), all = 1
        assert abs(r["x"] + r["y"] - r["param_value"]) < 1e-13   # creep runs along sigma = mu U + eta rate
    for r in _sample(rows, 3, 8, lambda r: r["model"] == "startup linear"):
        U, _ = startup(smooth, r["param_value"], CTX.array([r["along"]]), ctx=CTX)
        _close(r["y"], U[0])
        assert r["x"] == r["param_value"]
    for r in _sample(rows, 4, 9, lambda r: r["model"] == "cycle linear"):
        g = CTX.convert(r["param_value"])
        th = CTX.convert(r["along"])
        Um = cycle_amplitude(smooth, g, CTX)
        e = g * CTX.sin(th)
        exact = leg(smooth, -Um, e + g, CTX) if th <= CTX.pi / 2 else leg(smooth, Um, e - g, CTX)
        _close(r["y"], exact)
        _close(r["x"], g * CTX.convert("0.5") * CTX.cos(th))
    for r in rows:
        if r["model"] == "line:elastic_fluid":
            assert abs(abs(r["y"]) - abs(r["x"])) < 1e-15
        if r["model"] == "line:plastic_fluid":
            assert abs(abs(r["x"]) - 1.0) < 1e-15


# ----------------------------------------------------------------------------- CLI
def test_cli_paper_default_out_and_progress(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    rc = cli.main(["paper", "--quick", "--format", "png", "--dpi", "40", "--figure", "fig1_responses_from_rest"])
    assert rc == 0
    err = capsys.readouterr().err
    assert err.count("vep paper: [") == 1 and "fig1_responses_from_rest" in err
    assert (tmp_path / "paper_output" / "fig1_responses_from_rest.png").is_file()
    assert (tmp_path / "paper_output" / "fig1_responses_from_rest.csv").is_file()
    assert not (tmp_path / "paper_output" / "fig1_responses_from_rest.pdf").exists()
    assert (tmp_path / "paper_output" / "README.md").is_file()


@pytest.mark.parametrize("argv, word", [
    (["--format", "jpeg"], "format"),
    (["--dpi", "abc"], "dpi"),
    (["--dpi", "5"], "dpi"),
    (["--figure", "fig9"], "figure"),
])
def test_cli_paper_bad_input_one_line(tmp_path, capsys, argv, word):
    rc = cli.main(["paper", "--quick", "--out", str(tmp_path / "o")] + argv)
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("vep: error:") and word in err[0]
