"""The derivation document: up to date, compiles cleanly, CLI, registry, custom derivations."""

import os
import shutil
from pathlib import Path

import pytest
import sympy as sp

from vep_exact import derivation_doc as D
from vep_exact import symbolic as S
from vep_exact.symbolic_custom import derive_from_h
from vep_exact.cli import main
from vep_exact.families.custom import CustomYield

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "derivations" / "vep_derivations.tex"
HAVE_PDFLATEX = shutil.which("pdflatex") is not None


def test_checked_in_document_is_up_to_date():
    fresh = D.builtin_document()
    assert DOC.is_file(), "derivations/vep_derivations.tex is missing: python -m vep_exact derive --out " + str(DOC)
    assert DOC.read_text(encoding="utf-8") == fresh, (
        "derivations/vep_derivations.tex is stale: regenerate with "
        "python -m vep_exact derive --out derivations/vep_derivations.tex")


def test_document_holds_every_builtin_and_the_errata():
    text = DOC.read_text(encoding="utf-8")
    for kind in S.BUILTIN_KINDS:
        sol = S.derive(kind)
        if sol.from_rest is not None:
            assert sp.latex(sp.Eq(sp.Symbol("U"), sol.from_rest)) in text, kind
    assert text.count(r"\textbf{Erratum}") == len(S.table_I_discrepancies())
    assert "W" in text  # the Lambert W of the linear cycle
    assert r"\begin{dmath*}" in text


@pytest.mark.skipif(not HAVE_PDFLATEX and not os.environ.get("CI"),
                    reason="pdflatex absent (outside CI); CI installs texlive and must run this")
def test_document_compiles_without_errors_or_wide_overfull_boxes(tmp_path):
    tex = tmp_path / "vep_derivations.tex"
    shutil.copy(DOC, tex)
    pdf, log = D.compile_pdf(str(tex))
    assert os.path.getsize(pdf) > 1000
    assert "! " not in "\n".join(line[:2] for line in log.splitlines())
    assert D.overfull_boxes(log, 20.0) == []


def test_overfull_box_parser():
    log = "Overfull \\hbox (25.1pt too wide) in paragraph at lines 3--4\nOverfull \\hbox (3.0pt too wide) x\n"
    assert [pt for pt, _ in D.overfull_boxes(log, 20.0)] == [25.1]


def test_registry_accepts_contributed_sections():
    @D.register_section("zz-test", order=999)
    def _sec():
        return "Test section", [(D.plain("a_b ^ c -> d & 50%"), sp.Symbol("x") ** 2)]

    try:
        keys = [k for k, _ in D.registered_sections()]
        assert keys[-1] == "zz-test"
        # not a contributor module: left out of the library's document
        assert "zz-test" not in [k for k, _ in D.document_sections()]
        text = D.latex_document([f() for _, f in D.registered_sections()])
        assert "\\section{Test section}" in text
        assert r"a\_b \textasciicircum{} c $\to$ d \& 50\%" in text
        assert "x^{2}" in text
    finally:
        D._REGISTRY.pop("zz-test")
    assert "zz-test" not in [k for k, _ in D.registered_sections()]


def test_custom_derivation_closed_case():
    yf = CustomYield("Piecewise((0, Abs(U) <= 0.2), ((Abs(U) - 0.2)/0.5, True))")
    title, items = D.custom_section(yf, timeout=20)
    inverse = [e for t, e in items if t.startswith("Its inverse")][0].rhs
    rest = [e for t, e in items if t.startswith("Elastic strain from rest")][0].rhs
    assert sp.simplify(rest - (sp.Rational(7, 10) - sp.Rational(1, 2) * sp.exp(-(S.eps - sp.Rational(1, 5)) * 2))) == 0
    creep = [e for t, e in items if t.startswith("Creep")][0].rhs
    assert not creep.has(sp.Integral)
    u0, d = S.u0, S.delta
    # the derived inverse is the linear branch U_Y - (U_Y - u0) exp(-delta/(U_Y - U_y))
    ref = sp.Rational(7, 10) - (sp.Rational(7, 10) - u0) * sp.exp(-d / sp.Rational(1, 2))
    assert sp.simplify(inverse - ref) == 0
    assert not any("stops" in t for t, _ in items)


def test_custom_derivation_says_where_it_stops():
    yf = CustomYield("Min(1, erf(Abs(U))*2)")
    steps, stopped = derive_from_h(yf.sympy_h, yf.U_y, yf.U_Y, timeout=10)
    assert stopped is not None and "plastic-branch integral" in stopped


def test_custom_derivation_time_limit():
    yf = CustomYield("Min(1, (Abs(U)/0.3)**2 + sin(Abs(U))**2*0.01)")
    steps, stopped = derive_from_h(yf.sympy_h, yf.U_y, yf.U_Y, timeout=0.01)
    assert stopped is not None and "exceeded" in stopped


def test_cli_writes_a_custom_document(tmp_path, capsys):
    out = tmp_path / "h.tex"
    rc = main(["derive", "--yield", "custom", "--formula", "Min(1, (Abs(U)/0.3)**2)", "--out", str(out),
               "--timeout", "4"])
    assert rc == 0
    text = out.read_text()
    assert text.startswith("\\documentclass") and text.rstrip().endswith("\\end{document}")
    assert "tanh" in text or "log" in text or "atanh" in text


def test_cli_one_builtin_to_stdout(capsys):
    assert main(["derive", "--yield", "linear"]) == 0
    out = capsys.readouterr().out
    assert "W\\left(" in out or "W" in out
    assert "\\section{Piecewise-linear" in out


@pytest.mark.parametrize("argv, msg", [
    (["derive", "--yield", "custom"], "needs --formula"),
    (["derive", "--formula", "U"], "goes with --yield custom"),
    (["derive", "--yield", "custom", "--formula", "open('x')"], "not allowed"),
    (["derive", "--yield", "linear", "--pdf"], "--pdf needs --out"),
    (["derive", "--timeout", "-1"], "timeout"),
])
def test_cli_errors_are_one_line_exit_2(argv, msg, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("vep: error:") and msg in err and err.count("\n") == 1
