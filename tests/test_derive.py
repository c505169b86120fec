"""The derivation document: up to date, printed as a physicist writes, equal to what the code evaluates,
cross-referenced, compiled without overfull lines; the CLI, the registry, custom derivations."""

import os
import random
import re
import shutil
from pathlib import Path

import mpmath
import pytest
import sympy as sp

from vep_exact import derivation_doc as D
from vep_exact import derivation_latex as L
from vep_exact import symbolic as S
from vep_exact.cli import main
from vep_exact.context import FLOAT64, mp
from vep_exact.families.custom import CustomYield
from vep_exact.symbolic_custom import derive_from_h

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "derivations" / "vep_derivations.tex"
PDF = DOC.with_suffix(".pdf")
HAVE_PDFLATEX = shutil.which("pdflatex") is not None

#: sympy's machine order inside a group: "- U + U_{Y}", "{- U_{Y} + s}", "\left(- U_{Y} + U_{y}\right)"
_TERM = r"(?:[A-Za-z0-9_^]|\{[^{}]*\}|\\[a-zA-Z]+ ?)+"
MACHINE_ORDER = re.compile(r"(?:^|\\left\(|\{|=|\()\s*- ?" + _TERM + r"(?: " + _TERM + r")* \+ ")


def _equations(text):
    return re.findall(r"\\begin\{dmath\*?\}(?:\[[^\]]*\])?\n(.*?)\n\\end\{dmath\*?\}", text, re.S)


def test_checked_in_document_is_up_to_date():
    fresh = D.builtin_document()
    assert DOC.is_file(), "derivations/vep_derivations.tex is missing: python -m vep_exact derive --out " + str(DOC)
    assert DOC.read_text(encoding="utf-8") == fresh, (
        "derivations/vep_derivations.tex is stale: regenerate with "
        "python -m vep_exact derive --out derivations/vep_derivations.tex --pdf")


def test_checked_in_pdf_is_built_from_the_checked_in_tex():
    text = DOC.read_text(encoding="utf-8")
    body = text[text.index("\\begin{document}"):]
    got = re.search(rb"vep-source-sha256:([0-9a-f]{64})", PDF.read_bytes())
    assert got is not None, "derivations/vep_derivations.pdf carries no source digest"
    assert got.group(1).decode() == D.source_digest(body), (
        "derivations/vep_derivations.pdf is stale: python -m vep_exact derive --out "
        "derivations/vep_derivations.tex --pdf")


def test_every_erratum_stands_in_the_document():
    listed = {int(m) for m in re.findall(r"^\| (\d+) \|", (ROOT / "docs" / "errata.md").read_text(), re.M)}
    shown = {int(m) for m in re.findall(r"\\begin\{erratum\}\{(\d+)\}", DOC.read_text(encoding="utf-8"))}
    assert listed and shown == listed


def test_every_builtin_derivation_is_printed():
    text = DOC.read_text(encoding="utf-8")
    for kind in S.BUILTIN_KINDS:
        sol = S.derive(kind)
        for expr in (sol.strain, sol.from_rest, sol.loading, sol.creep):
            if expr is not None:
                assert D.latex(expr) in text, kind
    assert "W\\left(" in text   # the Lambert W of the linear cycle
    assert "\\tableofcontents" in text and "hyperref" in text


def test_no_machine_order_in_the_document():
    # the pattern catches sympy's own printing, so the test can fail
    for expr in (S.U_Y - S.U, (S.U_Y - S.U_y) * sp.log(S.U) / (S.s - S.U_Y), S.U_Y + (S.U_y - S.U_Y) * sp.exp(S.eps),
                 S.U_Y ** 2 / S.U ** 2 - 1):
        assert MACHINE_ORDER.search(sp.latex(expr)), sp.latex(expr)
    text = DOC.read_text(encoding="utf-8")
    bad = [eq for eq in _equations(text) if MACHINE_ORDER.search(eq)]
    assert not bad, bad[:3]
    assert len(_equations(text)) > 80


def test_printer_writes_the_conventional_order():
    U, UY, Uy, u0, s, eps = S.U, S.U_Y, S.U_y, S.u0, S.s, S.eps
    assert D.latex(UY - U) == "U_{Y} - U"
    assert D.latex(1 / (s - UY)) == r"\frac{1}{s - U_{Y}}"
    assert D.latex((UY - Uy) * sp.log(U) / (s - UY)) == r"\frac{U_{Y} - U_{y}}{s - U_{Y}} \ln{\left(U \right)}"
    assert D.latex(-(U - UY) / (UY - u0)) == r"\frac{U_{Y} - U}{U_{Y} - u_{0}}"
    assert D.latex(UY + (Uy - UY) * sp.exp(-eps / UY)) == r"U_{Y} - \left(U_{Y} - U_{y}\right) \exp\left(- \frac{\varepsilon}{U_{Y}}\right)"
    assert r"\varepsilon \leq U_{y}" in D.latex(sp.Piecewise((eps, Uy >= eps), (UY, True)))
    assert D.latex(sp.log(UY - U) - sp.log(UY - u0)) == r"- \ln{\left(\frac{U_{Y} - u_{0}}{U_{Y} - U} \right)}"


def test_no_raw_paper_labels_in_the_text():
    text = DOC.read_text(encoding="utf-8")
    prose = re.sub(r"\\(?:label|eqref|ref)\{[^}]*\}|label=\{[^}]*\}", "", text)
    for label in D.PAPER_LABELS:
        for form in {label, label.replace("_", "\\_")}:
            assert form not in prose, label
    assert "eq." not in prose   # equations are cited by number or named in words


def test_every_cross_reference_resolves():
    text = DOC.read_text(encoding="utf-8")
    labels = re.findall(r"label=\{([^}]+)\}", text)
    refs = set(re.findall(r"\\eqref\{([^}]+)\}", text))
    assert len(labels) == len(set(labels)) > 80
    assert refs and refs <= set(labels), refs - set(labels)


# ------------------------------------------------------------------ the printed expressions are the derived ones
def _branch_point(rng):
    """A random point of the branch: U_y < u0 < U < U_Y < s (U_Y = 1 scaled), eps > U_y, gamma > U_Y."""
    UY = rng.uniform(0.5, 2.0)
    Uy = UY * rng.uniform(0.05, 0.6)
    u0 = Uy + (UY - Uy) * rng.uniform(0.05, 0.5)
    U = u0 + (UY - u0) * rng.uniform(0.1, 0.9)
    vals = {S.U_Y: UY, S.U_y: Uy, S.u0: u0, S.U: U, S.V: (u0 + U) / 2, S.s: UY * rng.uniform(1.2, 3),
            S.n: rng.uniform(1.5, 4), S.delta: UY * rng.uniform(0.01, 2), S.eps: Uy + UY * rng.uniform(0.1, 3),
            S.gamma: UY * rng.uniform(1.1, 5), S.U_m: Uy + (UY - Uy) * rng.uniform(0.1, 0.9), S.lam: 1.3}
    for name, v in {"mu": 2.0, "eta": 0.7, "omega": 1.5, "r": rng.uniform(0.05, 0.8), "x": rng.uniform(0.1, 0.9),
                    "t": 1.1, "c0": 0.8, "gamma_c": 1.0}.items():
        vals[sp.Symbol(name, positive=True)] = v
    point = {k: sp.Float(v, 30) for k, v in vals.items()}
    for aux, value in D.stable_definitions("sin2").items():   # k = pi/(2 U_Y), T_0 = tan(k u_0)
        point[aux] = sp.N(value.xreplace(point), 30)
    return point


def _numeric(expr, point):
    expr = expr.replace(lambda e: isinstance(e, sp.UnevaluatedExpr), lambda e: e.args[0])
    return complex(sp.N(expr.xreplace(point), 25))


def _sides(expr):
    return (expr.lhs, expr.rhs) if isinstance(expr, sp.Equality) else (expr,)


def test_each_printed_expression_equals_the_derived_one():
    """The printer's rewrites (logarithms combined, differences turned round) keep every value: each
    displayed expression against the derived one at random points of the branch."""
    rng = random.Random(5)
    checked = 0
    for label, expr in D.document_equations():
        for side in _sides(expr):
            if side.atoms(sp.core.function.AppliedUndef) or side.has(sp.Integral):
                continue
            shown = D.display_form(side)
            for _ in range(3):
                point = _branch_point(rng)
                if not side.free_symbols <= set(point):
                    break
                a, b = _numeric(side, point), _numeric(shown, point)
                assert a == b or abs(a - b) <= 1e-18 * (1 + abs(a)), (label, side, shown)   # a == b: infinities
                # the printer's product rewrite: sign * num / den is the product
                for mul in (m for m in shown.atoms(sp.Mul) if m.free_symbols <= set(point)):
                    sign, num, den = L.product_parts(mul)
                    rebuilt = sign * sp.Mul(*num) / sp.Mul(*den)
                    assert abs(_numeric(mul - rebuilt, point)) <= 1e-18 * (1 + abs(_numeric(mul, point))), mul
                checked += 1
    assert checked > 150


def test_printed_integrals_equal_their_closed_forms():
    """The plastic-branch integrals as printed (integrand of the family's h) against their closed forms,
    by mpmath quadrature."""
    rng = random.Random(8)
    for label, expr in D.document_equations():
        if not (isinstance(expr, sp.Equality) and isinstance(expr.lhs, sp.Integral)) or expr.has(sp.core.function.AppliedUndef):
            continue
        point = _branch_point(rng)
        point.pop(expr.lhs.limits[0][0])   # the integration variable
        integral = expr.lhs.xreplace(point)
        (var, lo, hi), = integral.limits
        f = sp.lambdify(var, integral.function, "mpmath")
        quad = mpmath.quad(f, [lo, hi])
        closed = _numeric(expr.rhs, point)
        assert abs(quad - closed) <= 1e-12 * (1 + abs(closed)), label


@pytest.mark.parametrize("kind", ["linear", "power1", "power2", "sin2"])
def test_stable_forms_are_what_the_code_evaluates(kind):
    """The forms printed as evaluated by the library (expm1, log1p, addition theorems) against the run-time
    code (plastic_branch, plastic_strain at 40 digits) and against the textbook forms."""
    sol = S.derive(kind)
    defs = D.stable_definitions(kind)
    forms = {name: e.subs(defs) for name, e in D.stable_forms(kind).items()}
    rng = random.Random(3)
    ctx = mp(40)
    for _ in range(6):
        vals = {S.U_Y: sp.Rational(rng.randint(5, 20), 10), S.U_y: 0}
        if kind == "linear":
            vals[S.U_y] = vals[S.U_Y] * sp.Rational(rng.randint(1, 8), 10)
        yf = S.family_instance(kind, vals)
        UY, Uy = float(vals[S.U_Y]), float(vals[S.U_y])
        v0 = Uy + (UY - Uy) * rng.uniform(0.0, 0.95)
        v1 = v0 + (UY - v0) * rng.uniform(0.01, 0.99)
        d = UY * 10 ** rng.uniform(-6, 1)
        at = {**vals, S.u0: sp.Float(v0, 40), S.U: sp.Float(v1, 40), S.delta: sp.Float(d, 40)}
        code_load = yf.plastic_branch(ctx.array([ctx.convert(v0)]), ctx.array([ctx.convert(d)]), ctx)[0]
        code_strain = yf.plastic_strain(ctx.array([ctx.convert(v0)]), ctx.array([ctx.convert(v1)]), ctx)[0]
        for name, code, textbook in (("loading", code_load, sol.loading), ("strain", code_strain, sol.strain)):
            printed = sp.N(forms[name].xreplace(at), 35)
            assert abs(printed - sp.N(textbook.xreplace(at), 35)) <= 1e-25 * abs(printed), (kind, name)
            assert abs(float(printed) - float(code)) <= 1e-25 * abs(float(printed)) + 1e-300, (kind, name)
            assert abs(sp.Float(str(code), 35) - printed) <= 1e-28 * abs(printed), (kind, name)
    # float64: the same forms through numpy
    yf = S.family_instance(kind, {S.U_Y: sp.Integer(1), S.U_y: sp.Rational(3, 10) if kind == "linear" else 0})
    f = S.numpy_function(forms["loading"].subs({S.U_Y: 1, S.U_y: sp.Rational(3, 10) if kind == "linear" else 0}),
                         [S.u0, S.delta])
    got = yf.plastic_branch(FLOAT64.array([0.5]), FLOAT64.array([1e-3]), FLOAT64)[0]
    assert abs(float(f(0.5, 1e-3)) - got) <= 4e-16


def test_printed_abrupt_moduli_are_what_the_code_evaluates():
    from vep_exact.families import Heaviside
    from vep_exact.moduli_symbolic import heaviside_moduli

    hm = heaviside_moduli()
    gam, UY, mu, eta, om = (sp.Symbol(x, positive=True) for x in ("gamma", "U_Y", "mu", "eta", "omega"))
    yf = Heaviside(U_Y=0.3)
    for g in (0.31, 0.6, 3.0, 300.0):
        g1, g2 = yf.abrupt_moduli(FLOAT64.array([g]), FLOAT64)
        at = {gam: g, UY: 0.3, mu: 1, eta: 0, om: 1}
        for printed, code in ((hm.storage, g1[0]), (hm.storage_compact, g1[0]), (hm.loss, g2[0]), (hm.loss_compact, g2[0])):
            assert abs(float(sp.N(printed.xreplace(at), 30)) - code) <= 1e-13 * abs(code), (g, printed)


# ------------------------------------------------------------------ compiling
@pytest.mark.skipif(not HAVE_PDFLATEX and not os.environ.get("CI"),
                    reason="pdflatex absent (outside CI); CI installs texlive and must run this")
def test_document_compiles_without_overfull_boxes_or_undefined_references(tmp_path):
    tex = tmp_path / "vep_derivations.tex"
    shutil.copy(DOC, tex)
    pdf, log = D.compile_pdf(str(tex))
    assert os.path.getsize(pdf) > 1000
    assert "! " not in "\n".join(line[:2] for line in log.splitlines())
    assert D.overfull_boxes(log) == []
    assert D.undefined_references(log) == []
    assert "??" not in log


def test_log_parsers():
    log = ("Overfull \\hbox (25.1pt too wide) in paragraph at lines 3--4\nOverfull \\hbox (3.0pt too wide) x\n"
           "LaTeX Warning: Reference `eq:x' on page 2 undefined on input line 7.\n"
           "LaTeX Warning: There were undefined references.\n")
    assert [pt for pt, _ in D.overfull_boxes(log, 20.0)] == [25.1]
    assert [pt for pt, _ in D.overfull_boxes(log)] == [25.1, 3.0]
    assert D.undefined_references(log) == ["eq:x", "(there were undefined references)"]
    assert D.undefined_references("no warnings") == []


# ------------------------------------------------------------------ registry, custom derivations, CLI
def test_registry_accepts_contributed_sections():
    @D.register_section("zz-test", order=999)
    def _sec():
        return "Test section", [(D.plain("a_b ^ c -> d & 50%"), sp.Symbol("x") ** 2),
                                D.Equation("An equation:", sp.Symbol("y") + 1, label="eq:zz")]

    try:
        keys = [k for k, _ in D.registered_sections()]
        assert keys[-1] == "zz-test"
        # not a contributor module: left out of the library's document
        assert "zz-test" not in [k for k, _ in D.document_sections()]
        text = D.latex_document([f() for _, f in D.registered_sections()])
        assert "\\section{Test section}" in text
        assert r"a\_b \textasciicircum{} c $\to$ d \& 50\%" in text
        assert "x^{2}" in text and "label={eq:zz}" in text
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
    assert not any("gamma\\_(U)" in t for t, _ in items)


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
    assert "tanh" in text or "ln" in text or "artanh" in text
    refs = set(re.findall(r"\\eqref\{([^}]+)\}", text))
    assert refs <= set(re.findall(r"label=\{([^}]+)\}", text))


@pytest.mark.parametrize("kind", ["heaviside", "linear", "power", "sin2", "sin2_paper"])
def test_cli_one_builtin_to_stdout(kind, capsys):
    assert main(["derive", "--yield", kind]) == 0
    out = capsys.readouterr().out
    refs = set(re.findall(r"\\eqref\{([^}]+)\}", out))
    assert refs <= set(re.findall(r"label=\{([^}]+)\}", out)), kind   # standalone: every reference resolves
    if kind == "linear":
        assert "W\\left(" in out and "\\section{Piecewise-linear" in out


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


def test_printer_prints_the_exponential_of_a_bare_symbol():
    """exp(U), exp(-U) as powers of e (sympy's LatexPrinter prints exp through _print_ExpBase)."""
    import sympy as sp

    from vep_exact.derivation_latex import latex

    U = sp.Symbol("U")
    assert latex(sp.exp(U)) == "e^{U}"
    assert latex(sp.exp(-U)).replace(" ", "") == "e^{-U}"
    assert latex(sp.exp(U + 1)) == r"\exp\left(U + 1\right)"
