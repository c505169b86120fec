"""The derivation document: LaTeX generated from the same sympy expressions the library uses.

No displayed equation is hand-written: each one is an expression derived in
:mod:`vep_exact.symbolic` (or contributed by another module, such as the
moduli of :mod:`vep_exact.moduli_symbolic`), set by this module's printer
(:func:`latex`: sympy's LaTeX printer with the terms in the order a physicist
writes them, ``U_Y - U`` and ``s - U_Y`` rather than sympy's ``-U + U_Y``).
Beside the textbook forms stand the forms the library evaluates (``expm1``,
``log1p``, series), and beside each formula of the paper that is wrong, its
erratum (numbered as in docs/errata.md).  The document for the built-in
yield functions is kept in ``derivations/vep_derivations.tex`` (and its PDF);
a test regenerates it and compares, another compiles it with pdflatex.

Sections come from a registry, so other modules can contribute::

    from vep_exact.derivation_doc import register_section
    from vep_exact.derivation_sections import Equation

    @register_section("moduli", order=50)
    def moduli_section():
        return "Storage and loss moduli", [
            Equation("A sentence saying what the equation is:", sympy_expression, label="eq:moduli:x"),
            (plain("plain text, escaped for LaTeX: U_Y -> 1"), None),
        ]

A section function returns ``(title, items)``; the items are described in
:mod:`vep_exact.derivation_sections`.  Texts are LaTeX; wrap plain text in
:func:`plain`.  The contributor modules (:data:`CONTRIBUTOR_MODULES`) are
imported explicitly before the document is built, so their
``register_section`` calls run; only sections registered by those modules
(and this one) enter the library's document, so it never depends on what else
happens to be imported.  Each equation is set with breqn's ``dmath``
environment, which breaks long lines.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import tempfile

from .derivation_sections import (_REGISTRY, Equation, Erratum, Subsection, plain,  # noqa: F401 (re-exported)
                                  register_section, sorted_sections)
from .errors import InvalidParameter, VepError

__all__ = ["register_section", "registered_sections", "document_sections", "plain", "latex", "display_form",
           "latex_document", "builtin_document", "general_section", "custom_section", "stable_forms",
           "document_equations", "write_document", "compile_pdf", "overfull_boxes", "undefined_references",
           "source_digest", "CONTRIBUTOR_MODULES", "DEFAULT_DOCUMENT", "PAPER_LABELS"]

#: modules whose sections enter the library's document (imported in :func:`registered_sections`)
CONTRIBUTOR_MODULES = ("vep_exact.moduli_symbolic",)

#: the checked-in document of the built-in yield functions, relative to the repository root
DEFAULT_DOCUMENT = os.path.join("derivations", "vep_derivations.tex")

#: the paper's equation labels: the document names the equations in words, never by these
PAPER_LABELS = ("gamma_(U)", "finite_Um", "eq-evol-u-smooth", "eq-evol-u-scalar", "eq:hHeaviside", "h_interpolate",
                "eq:hpowerlaw", "G''integral", "Gsecondhigh", "G-low-amplitude", "tab:hfunctions",
                "eq:stresselasticviscous", "def_h", "def_P")


def registered_sections():
    """[(key, func)] of every registered section, sorted by order, then key.

    The sections of the yield functions are this module's own; the moduli's come from
    :mod:`vep_exact.moduli_symbolic`, imported here so that it registers them.

    Examples
    --------
    >>> keys = [key for key, func in registered_sections()]
    >>> keys[:3]
    ['model', 'family:heaviside', 'family:linear']
    """
    from . import moduli_symbolic  # noqa: F401  (registers its sections; CONTRIBUTOR_MODULES)

    return sorted_sections()


def document_sections():
    """[(key, func)] of the sections that make the library's document: those registered by this
    module and by the modules in :data:`CONTRIBUTOR_MODULES` (a section registered elsewhere is
    left out, so the document does not depend on which modules happen to be imported).

    Examples
    --------
    >>> [key for key, func in document_sections()][-2:]
    ['tableI', 'moduli']
    """
    allowed = {__name__, *CONTRIBUTOR_MODULES}
    return [(k, f) for k, f in registered_sections() if getattr(f, "__module__", None) in allowed]


# ------------------------------------------------------------------ LaTeX (vep_exact.derivation_latex)
def latex(expr):
    """LaTeX of a sympy expression as the document prints it (:func:`vep_exact.derivation_latex.latex`).

    Examples
    --------
    >>> from vep_exact import derivation_latex, symbolic as S
    >>> latex(S.U_Y - S.U), latex(S.U_Y - S.U) == derivation_latex.latex(S.U_Y - S.U)
    ('U_{Y} - U', True)
    """
    from .derivation_latex import latex as _latex

    return _latex(expr)


def display_form(expr):
    """The expression as the document shows it (:func:`vep_exact.derivation_latex.display_form`).

    Examples
    --------
    >>> import sympy as sp
    >>> from vep_exact import symbolic as S
    >>> display_form(sp.log(S.U_Y - S.u0) - sp.log(S.U_Y - S.U)).count(sp.log)    # one logarithm of a quotient
    1
    """
    from .derivation_latex import display_form as _display_form

    return _display_form(expr)


# ------------------------------------------------------------------ the model and its general equations
@register_section("model", order=5)
def general_section():
    """The equations every family section specialises: loading, plastic-branch strain, hardening,
    creep time and the periodic cycle (the paper's equations, named in words).

    Examples
    --------
    >>> title, items = general_section()
    >>> title
    'The model and the equations solved'
    >>> [item.label for item in items if isinstance(item, Equation)]
    ['eq:loading', 'eq:strain-integral', 'eq:hardening', 'eq:creep-integral', 'eq:cycle']
    """
    import sympy as sp

    from . import symbolic as S

    h = sp.Function("h")
    sym = sp.Symbol
    return "The model and the equations solved", [
        "The scalar elastic--plastic--viscous model: the applied shear strain $\\varepsilon$ is the sum of "
        "the elastic strain $U$ and the plastic strain $\\varepsilon_P$, the stress is "
        "$\\sigma = \\mu U + \\eta\\dot\\varepsilon$ (the paper's elastic and viscous contributions to the "
        "stress), and plastic flow sets in through the yield function $h(U)$: even, $h = 0$ up to the "
        "plasticity yield $U_y$, $h = 1$ from the saturation yield $U_Y$ on. "
        "Frame: a loading leg, on which $U$ and $\\dot\\varepsilon$ have the same sign, is taken with $U \\ge 0$.",
        Equation("On a loading leg the paper's evolution law of the elastic strain with a smooth yield "
                 "function, $\\dot U = \\dot\\varepsilon\\,[1 - h(U)\\,\\mathcal{H}(U\\dot\\varepsilon)]$, "
                 "becomes an equation in the strain alone:",
                 sp.Eq(sym(r"\frac{dU}{d\varepsilon}"), 1 - h(S.U)), label="eq:loading"),
        Equation("Integrated from any state $u_0$ (the paper integrates from rest, $u_0 = 0$, in its Appendix "
                 "``Transient response from rest''), it gives the strain needed to load from $u_0$ to $U$, "
                 "the plastic-branch integral:",
                 sp.Eq(sym(r"\varepsilon(u_0 \to U)"), sp.Integral(1 / (1 - h(S.V)), (S.V, S.u0, S.U))),
                 label="eq:strain-integral",
                 after="It diverges as $U \\to U_Y$: however large the strain, $U$ stays below the saturation "
                       "yield. Its inverse $U(u_0, \\delta)$ is the state after a loading strain $\\delta$."),
        Erratum(9, "The Appendix (``Robustness with respect to the choice of $h$'') says that the fraction "
                   "diverges ``as $(U_Y - U)\\,h'$''. It is its inverse: near saturation "
                   "$1/(1 - h(U)) \\approx 1/((U_Y - U)\\,h'(U_Y))$."),
        Equation("The hardening modulus is the slope of the stress against the plastic strain, "
                 "$K = d\\sigma/d\\varepsilon_P$ with $d\\sigma = \\mu\\, dU$ and "
                 "$d\\varepsilon_P = h\\, d\\varepsilon$ on a loading leg:",
                 sp.Eq(sym("K"), sym("mu") * (1 / h(S.U) - 1)), label="eq:hardening"),
        Erratum(8, "In the section ``Elastic, plastic, viscous model'' the paper prints",
                printed=sp.Eq(sym("K"), 1 / h(S.U) - 1),
                after="and writes $\\mu = d\\sigma/U$: the modulus carries the factor $\\mu$ "
                      "(it is a stress), and $\\mu = d\\sigma/dU$."),
        Equation("Under a constant applied stress $\\sigma = \\mu s$ (the paper's section ``Creep under "
                 "constant applied stress'') a loading branch obeys "
                 "$\\eta\\,\\dot U = (\\sigma - \\mu U)(1 - h(U))$; with the relaxation time "
                 "$\\lambda = \\eta/\\mu$ the time to go from $u_0$ to $U$ is",
                 sp.Eq(sym("t") / S.lam, sp.Integral(1 / ((S.s - S.V) * (1 - h(S.V))), (S.V, S.u0, S.U))),
                 label="eq:creep-integral"),
        Equation("Under the strain oscillation $\\varepsilon = \\gamma \\sin\\omega t$ the periodic cycle is "
                 "symmetric. After the reversal at $+\\gamma$ the state unloads elastically by $U_m$ to "
                 "$U = 0$, then loads from rest to $-U_m$ at $-\\gamma$: the strain $2\\gamma$ of a half "
                 "period is $U_m$ plus the strain of loading from rest to $U_m$, "
                 "\\eqref{eq:strain-integral} from $u_0 = 0$:",
                 sp.Eq(S.U_m + sym(r"\varepsilon(0 \to U_m)"), 2 * S.gamma), label="eq:cycle"),
        "The expressions below are printed from the sympy expressions that the library derives and checks "
        "(residuals in \\eqref{eq:loading}, agreement with the run-time code at high precision). "
        "The forms that the library evaluates use $\\operatorname{expm1}(x) = e^x - 1$ and "
        "$\\operatorname{log1p}(x) = \\ln(1 + x)$, computed without cancellation for small $x$.",
    ]


# ------------------------------------------------------------------ the yield functions
_SOURCES = {
    "heaviside": ("abrupt transition", "the paper's abrupt transition from elastic to plastic, "
                  "$h(U) = \\mathcal{H}(U - U_Y)$ (Appendix, ``Examples of yield functions $h$''); "
                  "$U_y = U_Y$"),
    "linear": ("piecewise-linear yield function", "the paper's piecewise-linear yield function between the "
               "plasticity yield $U_y$ and the saturation yield $U_Y$ (Appendix, ``Examples of yield "
               "functions $h$'')"),
    "power1": ("$n = 1$", "the paper's power law with $n = 1$ (Table I, row $(U/U_Y)^1$); $U_y = 0$"),
    "power2": ("$n = 2$", "the paper's power law with $n = 2$ (Table I, row $(U/U_Y)^2$); $U_y = 0$"),
    "power": ("general exponent $n$", "the paper's family of power-law yield functions, which interpolates "
              "between smooth ($n = 1$) and abrupt ($n \\to \\infty$) yielding; $U_y = 0$"),
    "sin2": ("as implemented", "the library's $\\sin^2$ yield function, clipped at 1 beyond $U_Y$, "
             "so that $U_Y$ is its saturation yield"),
    "sin2_paper": ("as printed in Table I", "the $\\sin^2(U/U_Y)$ of Table I"),
}

#: derivation kinds grouped into one section per family (title, kinds); sin2 and the paper's sin^2 together
_FAMILIES = (("heaviside", "The Heaviside yield function (abrupt transition)", ("heaviside",)),
             ("linear", "The piecewise-linear yield function", ("linear",)),
             ("power", "The power-law yield functions", ("power1", "power2", "power")),
             ("sin2", "The $\\sin^2$ yield function", ("sin2", "sin2_paper")))


def stable_forms(kind):
    """{name: sympy expression} of the forms the library's run-time code evaluates for ``kind``
    (``plastic_branch``: "loading" in u_0, delta; ``plastic_strain``: "strain" in u_0, U), written
    with expm1/log1p as the code is.  Empty where the code evaluates no closed form.

    Examples
    --------
    >>> import mpmath
    >>> from vep_exact.derivation_latex import sample_point
    >>> forms = stable_forms("linear")                # a = U_Y - U_y = 7/10, u_0 = 2/5, delta = 1/3, U = 7/10
    >>> p = sample_point()
    >>> loading = 1 - (1 - mpmath.mpf(2) / 5) * mpmath.exp(-(mpmath.mpf(1) / 3) / (mpmath.mpf(7) / 10))
    >>> abs(float(forms["loading"].subs(p)) - float(loading)) < 1e-15       # U_Y - (U_Y - u_0) e^(-delta/a)
    True
    >>> abs(float(forms["strain"].subs(p)) - 0.7 * float(mpmath.log(2))) < 1e-15   # -a ln((U_Y - U)/(U_Y - u_0))
    True
    """
    import sympy as sp
    from sympy.codegen.cfunctions import expm1, log1p

    from . import symbolic as S

    U, u0, d, UY, Uy = S.U, S.u0, S.delta, S.U_Y, S.U_y
    if kind in ("linear", "power1"):
        a = UY - Uy if kind == "linear" else UY
        return {"loading": u0 - (UY - u0) * expm1(-d / a), "strain": -a * log1p(-(U - u0) / (UY - u0))}
    if kind == "power2":
        T = sp.Symbol("T")
        return {"loading": (UY * (T * UY + u0) / (UY + T * u0)).subs(T, sp.tanh(d / UY)),
                "strain": UY * sp.atanh(UY * (U - u0) / (UY ** 2 - U * u0))}
    if kind == "sin2":
        k, T0 = _stable_symbols()
        return {"loading": u0 + sp.atan(k * d / (1 + T0 * (T0 + k * d))) / k,
                "strain": sp.sin(k * (U - u0)) / (k * sp.sin(k * (UY - u0)) * sp.sin(k * (UY - U)))}
    return {}


def stable_definitions(kind):
    """{auxiliary symbol: its expression} of the forms of :func:`stable_forms` (the sin^2 family's k and T_0)."""
    import sympy as sp

    from . import symbolic as S

    if kind != "sin2":
        return {}
    k, T0 = _stable_symbols()
    kv = sp.pi / (2 * S.U_Y)
    return {k: kv, T0: sp.cot(kv * (S.U_Y - S.u0))}


def _stable_symbols():
    """The auxiliary symbols of the forms the library evaluates: k = pi/(2 U_Y), T_0 = tan(k u_0) (sin^2)."""
    import sympy as sp

    return sp.Symbol("k", positive=True), sp.Symbol("T_0", positive=True)


_STABLE_TEXT = {
    "linear": ("in a form that loses no digits when $U - u_0 \\ll U_Y - u_0$",
               "in a form that loses no digits for a small loading strain $\\delta$"),
    "power1": ("as the piecewise-linear one with $U_y = 0$", "as the piecewise-linear one with $U_y = 0$"),
    "power2": ("by the addition theorem of $\\operatorname{artanh}$, with no difference of large logarithms",
               "by the addition theorem of $\\tanh$"),
    "sin2": ("with $\\cos kV = \\sin k(U_Y - V)$, which keeps its digits near saturation",
             "by the addition theorem of $\\arctan$, with $T_0 = \\tan k u_0$ computed as "
             "$\\cot k(U_Y - u_0)$"),
}
_STABLE_AFTER = {"sin2": "where $k = \\pi/(2U_Y)$."}


def _kind_items(kind):
    import sympy as sp

    from . import symbolic as S

    sol = S.derive(kind)
    sym = sp.Symbol
    lab = f"eq:{kind}:"
    stable = stable_forms(kind)
    items = [Equation(f"The yield function is {_SOURCES[kind][1]}:", sp.Eq(sym("h"), sol.h), label=lab + "h")]
    if kind == "heaviside":
        items.append(Equation("By \\eqref{eq:hardening} the hardening modulus is infinite below $U_Y$ (no "
                              "plastic flow) and vanishes at $U_Y$ (perfect plasticity):",
                              sp.Eq(sym("K") / sym("mu"), sol.hardening), label=lab + "K"))
        items.append(Equation("Below $U_Y$ the integrand of \\eqref{eq:strain-integral} is 1: every loading "
                              "below $U_Y$ is elastic,",
                              sp.Eq(sp.Integral(1, (S.V, S.u0, S.U)), sol.strain), label=lab + "strain",
                              after="and at $U = U_Y$ the integral is infinite ($h$ jumps to 1): $U$ stays at "
                                    "$U_Y$ however far the loading goes on."))
    else:
        hb, hard = sol.h_branch, sol.hardening
        if isinstance(hb, sp.Pow) and hb.exp == 2 and isinstance(hb.base, sp.sin):
            hard = sp.cot(hb.base.args[0]) ** 2   # 1/sin^2 - 1, rather than sympy's 2 cos^2/(1 - cos)
        items.append(Equation("By \\eqref{eq:hardening} the hardening modulus on the plastic branch is",
                              sp.Eq(sym("K") / sym("mu"), hard), label=lab + "K"))
        integrand = 1 / (1 - sol.h_branch.subs(S.U, S.V))
        if not integrand.has(sp.sin):
            integrand = sp.factor(sp.cancel(integrand))
        where = "$U_y \\le u_0 \\le U < U_Y$" if sol.U_y != 0 else "$0 \\le u_0 \\le U < U_Y$"
        if kind == "sin2_paper":
            where = "$0 \\le u_0 \\le U < \\pi U_Y/2$"
        items.append(Equation(f"The plastic-branch integral \\eqref{{eq:strain-integral}}, for {where}, is",
                              sp.Eq(sp.Integral(integrand, (S.V, S.u0, S.U)), sol.strain), label=lab + "strain"))
        if "strain" in stable:
            items.append(Equation(f"The library evaluates it {_STABLE_TEXT[kind][0]}:",
                                  sp.Eq(sym(r"\varepsilon(u_0 \to U)"), stable["strain"]),
                                  label=lab + "strain-stable", after=_STABLE_AFTER.get(kind)))
    if sol.loading is not None:
        items.append(Equation(f"Solving \\eqref{{{lab}strain}} for $U$ gives the state after a loading strain "
                              "$\\delta$ from $u_0$:", sp.Eq(sym("U"), sol.loading), label=lab + "loading"))
        if "loading" in stable:
            items.append(Equation(f"The library evaluates it {_STABLE_TEXT[kind][1]}:",
                                  sp.Eq(sym("U"), stable["loading"]), label=lab + "loading-stable",
                                  after=_STABLE_AFTER.get(kind)))
    elif kind == "power":
        items.append("The plastic-branch integral is a Gauss hypergeometric function (DLMF 15.4); its inverse "
                     "is not closed: the library inverts it by Newton's method, on Chebyshev tables of "
                     "\\eqref{eq:power:strain} in float64.")
    if sol.strain_from_rest is not None:
        start = ("From rest ($U = 0$ at $\\varepsilon = 0$) the response is elastic up to $U_y$, then follows "
                 f"\\eqref{{{lab}strain}} from $u_0 = U_y$:") if sol.U_y != 0 and kind != "heaviside" else (
                 f"From rest ($U = 0$ at $\\varepsilon = 0$), \\eqref{{{lab}strain}} with $u_0 = 0$ gives")
        items.append(Equation(start, sp.Eq(sym("varepsilon"), sol.strain_from_rest), label=lab + "strain-from-rest"))
    if sol.from_rest is not None:
        items.append(Equation("Its inverse is the elastic response from rest, the column of Table I:",
                              sp.Eq(sym("U"), sol.from_rest), label=lab + "from-rest"))
    items.extend(_errata_of(kind, sol))
    items.append(Equation("The cycle equation \\eqref{eq:cycle} becomes", sol.cycle_equation, label=lab + "cycle"))
    if sol.cycle_solution is not None:
        a = "(U_Y - U_y)" if sol.U_y != 0 else "U_Y"
        how = ("" if kind == "heaviside" else f", by the Lambert $W$ function (with $U_m = U_Y - {a} z$ the "
               "equation reads $z + \\ln z = $ const)")
        items.append(Equation(f"Its solution{how}:", sp.Eq(S.U_m, sol.cycle_solution), label=lab + "cycle-solution"))
    else:
        items.append("It is transcendental in $U_m$: the library solves it numerically.")
    if sol.creep is not None:
        items.append(Equation("The creep time \\eqref{eq:creep-integral}, by partial fractions"
                              + (" (for $U < U_Y$)" if kind == "heaviside" else "") + ":",
                              sp.Eq(sym("t") / S.lam, sol.creep), label=lab + "creep"))
        if kind == "heaviside":
            items.append(Erratum(10, "The paper's section ``Creep under constant applied stress'' says that $U$ "
                                     "saturates to $U_Y$ over a characteristic time $\\lambda$. With the abrupt "
                                     "$h$ and $s > U_Y$, $U$ reaches $U_Y$ at a finite yield time, "
                                     "\\eqref{eq:heaviside:creep} from rest:",
                                 correct=sp.Eq(sym("t_Y") / S.lam, sol.creep.subs({S.u0: 0, S.U: S.U_Y})),
                                 after="after which it stays at $U_Y$; the strain rate is continuous there, "
                                       "its slope jumps."))
    else:
        items.append("The creep integrand is not rational in $V$" + (" for a general real $n$" if kind == "power" else "")
                     + ": no partial-fraction closed form; the library integrates \\eqref{eq:creep-integral} "
                       "numerically.")
    return items


def _errata_of(kind, sol):
    import sympy as sp

    from . import symbolic as S

    U, eps, UY, Uy = sp.Symbol("U"), S.eps, S.U_Y, S.U_y
    if kind == "heaviside":
        return [Erratum(4, "Table I prints, for this $h$,", printed=sp.Eq(U / UY, eps - sp.Heaviside(eps / UY - 1) * eps),
                        after="which vanishes above the yield strain and mixes $U/U_Y$ with $\\varepsilon$; "
                              "the entry is $U/U_Y = \\min(\\varepsilon/U_Y, 1)$, \\eqref{eq:heaviside:from-rest}.")]
    if kind == "linear":
        printed = S.table_I()[1][2].args[-1][0]
        at = {UY: 1, Uy: sp.Rational(3, 4), eps: 2}
        got, right = (sp.N(e.subs(at), 6) for e in (printed, sol.from_rest.args[-1][0]))
        return [Erratum(5, "The paper's piecewise-linear response from rest (Appendix, ``Examples of yield "
                           "functions $h$'') prints, for $\\varepsilon \\ge U_y$,", printed=sp.Eq(U, printed),
                        after="which adds the number $U_Y/(U_Y - U_y)$ to strains and tends to it, not to $U_Y$ "
                              f"(at $U_y = 0.75$, $\\varepsilon = 2$, $U_Y = 1$ it gives {got} instead of {right}); "
                              "\\eqref{eq:linear:from-rest} is the response.")]
    if kind == "power":
        return [Erratum(7, "Table I's row $(U/U_Y)^0$ with $U = 0$ is only the limit $n \\to 0$ of "
                           "\\eqref{eq:power:h}: $h \\equiv 1$ violates $h(0) = 0$.")]
    if kind == "sin2_paper":
        gap = sp.Limit(eps * (sp.pi * UY / 2 - U), eps, sp.oo)
        return [Erratum(6, "Table I's response $\\arctan(\\varepsilon/U_Y)$ is right for this $h$, "
                           "\\eqref{eq:sin2_paper:from-rest}, but $h$ reaches 1 at $U = (\\pi/2) U_Y$, not at "
                           "$U_Y$, and decreases beyond: $U_Y$ is not its saturation yield. As $h'$ vanishes at "
                           "saturation, $U$ approaches it algebraically, not exponentially as the Appendix says of "
                           "most examples of Table I:", correct=sp.Eq(gap, S.saturation_gap("sin2_paper")),
                        after="The library's $\\sin^2$ (previous subsection) saturates at $U_Y$; "
                              "\\texttt{Sin2.from\\_paper(a)} gives this $h$ with $a = U_Y$.")]
    return []


def _family_section(title, kinds):
    from . import symbolic as S

    def section():
        items = []
        for kind in kinds:
            if len(kinds) > 1:
                items.append(Subsection(_SOURCES[kind][0][:1].upper() + _SOURCES[kind][0][1:]
                                        if not _SOURCES[kind][0].startswith("$") else _SOURCES[kind][0]))
            items.extend(_kind_items(kind))
        return title, items
    section.kinds = tuple(k for k in kinds if k in S.BUILTIN_KINDS)
    return section


def _kind_section(kind):
    """(title, items) of one derivation kind (``vep derive --yield KIND``)."""
    from . import symbolic as S

    return lambda: (S.title(kind).split(", eq.")[0], _kind_items(kind))


for _i, (_key, _title, _kinds) in enumerate(_FAMILIES):
    register_section(f"family:{_key}", order=10 + _i)(_family_section(_title, _kinds))


@register_section("tableI", order=30)
def table_section():
    """Table I of the paper row by row against the derivation (the verdicts are computed)."""
    import sympy as sp

    from . import symbolic as S

    wrong = {name for name, _ in S.table_I_discrepancies()}
    refs = {"heaviside": ("heaviside", 4), "linear (eq. finite_Um)": ("linear", 5), "(U/U_Y)^0": ("power", 7),
            "(U/U_Y)^1": ("power1", None), "(U/U_Y)^2": ("power2", None), "sin^2(U/U_Y) (paper)": ("sin2_paper", 6)}
    rows = []
    for name, h, printed, derived in S.table_I():
        if name not in refs:
            continue
        kind, erratum = refs[name]
        if kind == "power":
            verdict = "only the limit $n \\to 0$ of \\eqref{eq:power:h}, Erratum 7"
        elif kind == "sin2_paper" and sp.simplify(printed - derived) == 0:
            verdict = f"agrees, \\eqref{{eq:{kind}:from-rest}}; but see Erratum 6"
        elif name in wrong or (erratum is not None and kind != "sin2_paper"):
            verdict = f"wrong: Erratum {erratum}, \\eqref{{eq:{kind}:from-rest}}"
        elif kind == "sin2_paper":
            verdict = f"agrees, \\eqref{{eq:{kind}:from-rest}}; but see Erratum 6"
        else:
            verdict = f"agrees, \\eqref{{eq:{kind}:from-rest}}"
        shown = "$" + latex(printed / S.U_Y) + "$" if not name.startswith("linear") else "the piecewise-linear formula"
        rows.append("$" + latex(h) + "$ & " + shown + " & " + verdict + r" \\")
    return "Table I of the paper, checked", [
        "Table I gives the elastic response $U(\\varepsilon)/U_Y$ from rest for examples of $h$. Each printed "
        "entry is compared with the derived one (by sympy, as expressions; the verdicts below are computed):",
        "\\begin{center}\\small\\begin{tabular}{lll}\\hline $h$ & printed $U/U_Y$ & derived here \\\\ \\hline\n"
        + "\n".join(rows) + "\n\\hline\\end{tabular}\\end{center}"]


# ------------------------------------------------------------------ custom yield functions
def custom_section(yield_function, timeout=10.0):
    """(title, items) for a :class:`vep_exact.families.CustomYield`, as far as sympy carries it.

    Examples
    --------
    >>> from vep_exact.families import CustomYield
    >>> heading, items = custom_section(CustomYield("Min(1, Abs(U))"))
    >>> any("1 - exp(-varepsilon)" in str(expr) for text, expr in items)
    True
    """
    import mpmath

    from .context import mp
    from .symbolic_custom import derive_from_h

    ctx = mp(30)
    U_y, U_Y = (mpmath.nstr(t, 30) if t != 0 else "0" for t in (yield_function.U_y_in(ctx), yield_function.U_Y_in(ctx)))
    steps, stopped = derive_from_h(yield_function.sympy_h, U_y, U_Y, timeout=timeout)
    # the paper's equations by their names, not their labels
    items = [(text.replace("(eq. gamma\\_(U))", "(\\eqref{eq:strain-integral})"), expr) for text, expr in steps]
    if stopped:
        items.append((r"\textbf{Where the derivation stops:} " + plain(stopped), None))
    return "Custom yield function " + plain(yield_function.formula), items


# ------------------------------------------------------------------ the document
_PREAMBLE = r"""\documentclass[11pt]{article}
\pdfinfoomitdate=1
\pdftrailerid{}
\pdfobjcompresslevel=0
\usepackage[a4paper,margin=2.2cm]{geometry}
\usepackage{amsmath,amssymb}
\usepackage{framed}
\usepackage[pdfencoding=pdfdoc,colorlinks=true,linkcolor={[rgb]{0.1,0.1,0.55}},urlcolor={[rgb]{0.1,0.1,0.55}}]{hyperref}
\usepackage{breqn}
\setlength{\parindent}{0pt}
\setlength{\parskip}{5pt}
\newenvironment{erratum}[1]{\begin{leftbar}\small\noindent\textbf{Erratum #1} (docs/errata.md).\ }{\end{leftbar}}
"""


def source_digest(body):
    """sha256 of a document's body (from ``\\begin{document}`` on), stored in its PDF's metadata so that a
    test can tell whether a PDF was built from the .tex beside it.

    Examples
    --------
    >>> source_digest("")[:16]                       # the sha256 of the empty string: e3b0c442 98fc1c14 ...
    'e3b0c44298fc1c14'
    >>> len(source_digest("body")), source_digest("a") == source_digest("b")
    (64, False)
    """
    return hashlib.sha256(body.encode("utf-8")).hexdigest()


def _equation_tex(expr, label=None):
    star = "" if label else "*"
    opt = f"[label={{{label}}}]" if label else ""
    return f"\\begin{{dmath{star}}}{opt}\n{latex(expr)}\n\\end{{dmath{star}}}"


def _item_tex(item):
    out = []
    if isinstance(item, str):
        out.append(item)
    elif isinstance(item, Subsection):
        out.append("\\subsection{" + item.title + "}")
    elif isinstance(item, Equation):
        out += [item.text, _equation_tex(item.expr, item.label)] + ([item.after] if item.after else [])
    elif isinstance(item, Erratum):
        out.append(f"\\begin{{erratum}}{{{item.number}}}" + item.text)
        for part in (item.printed, item.correct, item.after):
            if part is not None:
                out.append(part if isinstance(part, str) else _equation_tex(part))
        out.append("\\end{erratum}")
    else:
        text, expr = item
        out += ([text] if text else []) + ([_equation_tex(expr)] if expr is not None else [])
    return "\n\n".join(out)


def latex_document(sections, title="Derivations of vep\\_exact"):
    """A complete LaTeX document from ``[(title, items)]`` (items: :mod:`vep_exact.derivation_sections`).

    Examples
    --------
    >>> tex = latex_document([("A section", [])])
    >>> tex.lstrip(chr(92)).startswith("documentclass"), "A section" in tex, tex.rstrip().endswith("end{document}")
    (True, True, True)
    """
    body = ["\\begin{document}", "\\maketitle", "",
            "This document is generated by \\texttt{vep derive} from the sympy expressions that the library "
            "derives, checks and evaluates; it is not edited by hand. Equations are numbered; the errata of the "
            "paper (Marmottant and Graner, ``An elastic, plastic, viscous model for slow shear of a liquid "
            "foam'') stand beside the equations they correct, numbered as in the list of errata "
            "(docs/errata.md).", "", "\\tableofcontents", ""]
    for sec_title, items in sections:
        body.append("\\section{" + sec_title + "}")
        for item in items:
            body += [_item_tex(item), ""]
    body.append("\\end{document}")
    text = "\n".join(body) + "\n"
    meta = (f"\\hypersetup{{pdftitle={{{title}}},"
            f"pdfsubject={{vep-source-sha256:{source_digest(text)}}}}}\n")
    return _PREAMBLE + meta + "\\title{" + title + "}\n\\date{}\n" + text


def builtin_document():
    """The library's document: every section of :func:`document_sections`.

    Examples
    --------
    >>> tex = builtin_document()
    >>> "begin{document}" in tex and "tableofcontents" in tex and "eqref{" in tex
    True
    """
    return latex_document([func() for _, func in document_sections()])


def document_equations():
    """[(label or None, sympy expression)] of every equation the library's document displays (the
    numbered ones, and those of the errata), for the tests."""
    out = []
    for _, func in document_sections():
        for item in func()[1]:
            if isinstance(item, Equation):
                out.append((item.label, item.expr))
            elif isinstance(item, Erratum):
                out += [(None, e) for e in (item.printed, item.correct) if e is not None]
            elif isinstance(item, tuple) and item[1] is not None:
                out.append((None, item[1]))
    return out


def write_document(path, text):
    """Write ``text`` to the ``.tex`` file ``path`` atomically; its directory must exist (it is not
    created: :func:`vep_exact.outputs.check_output_file`).

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "d.tex")
    >>> _ = write_document(path, latex_document([("A section", [])]))
    >>> "documentclass" in open(path).read()
    True
    """
    from .outputs import check_output_file, write_text

    check_output_file(path, suffixes=("tex",), what="out")
    return write_text(path, text)


def compile_pdf(tex_path, timeout=300):
    """Compile ``tex_path`` with pdflatex in a scratch directory, rerun until the cross-references and
    the table of contents settle (at most 4 runs); returns (pdf path, log text of the last run).

    The PDF is copied next to the .tex file.  Raises :class:`VepError` when
    pdflatex is absent or reports an error.

    Examples
    --------
    >>> import os, tempfile
    >>> tex = os.path.join(tempfile.mkdtemp(), "d.tex")
    >>> _ = write_document(tex, latex_document([("A section", [])]))
    >>> pdf, log = compile_pdf(tex)
    >>> open(pdf, "rb").read(5), overfull_boxes(log)
    (b'%PDF-', [])
    """
    from .outputs import atomic_path

    exe = shutil.which("pdflatex")
    if exe is None:
        raise VepError("pdflatex not found: install texlive-latex-base, texlive-latex-recommended "
                       "and texlive-latex-extra")
    tex_path = os.path.abspath(tex_path)
    if not os.path.isfile(tex_path):
        raise InvalidParameter(f"{tex_path} does not exist")
    base = os.path.splitext(os.path.basename(tex_path))[0]
    env = dict(os.environ, SOURCE_DATE_EPOCH="0", FORCE_SOURCE_DATE="1")
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(tex_path, os.path.join(tmp, base + ".tex"))
        for _ in range(4):
            proc = subprocess.run([exe, "-interaction=nonstopmode", "-halt-on-error", base + ".tex"],
                                  cwd=tmp, capture_output=True, text=True, timeout=timeout,
                                  stdin=subprocess.DEVNULL, env=env)
            with open(os.path.join(tmp, base + ".log"), encoding="latin-1") as fh:
                log = fh.read()
            if proc.returncode != 0 or not re.search(r"Rerun|undefined references", log):
                break
        if proc.returncode != 0 or re.search(r"^! ", log, re.M):
            first = re.search(r"^! .*$", log, re.M)
            raise VepError(f"pdflatex failed on {tex_path}: {first.group(0) if first else proc.returncode}")
        pdf = os.path.splitext(tex_path)[0] + ".pdf"
        with atomic_path(pdf) as part:   # no truncated PDF beside the .tex on an interruption
            shutil.copyfile(os.path.join(tmp, base + ".pdf"), part)
    return pdf, log


def overfull_boxes(log, limit_pt=0.0):
    """Overfull \\hbox and \\vbox warnings of a pdflatex log that exceed ``limit_pt``: list of (pt, line).

    Examples
    --------
    >>> lines = ["Overfull " + chr(92) + "hbox (25.3pt too wide) in paragraph at lines 1--2",
    ...          "Overfull " + chr(92) + "hbox (3.0pt too wide) in paragraph at lines 5--6"]
    >>> [(pt, line[-10:]) for pt, line in overfull_boxes(chr(10).join(lines), limit_pt=20.0)]   # over 20 pt
    [(25.3, 'lines 1--2')]
    """
    out = []
    for mt in re.finditer(r"Overfull \\[hv]box \(([0-9.]+)pt too (?:wide|high)\)[^\n]*", log):
        pt = float(mt.group(1))
        if pt > limit_pt:
            out.append((pt, mt.group(0)))
    return out


def undefined_references(log):
    """The undefined references and citations of a pdflatex log (names), plus the summary warning.

    Examples
    --------
    >>> log = ("LaTeX Warning: Reference `eq:x' on page 2 undefined on input line 5." + chr(10)
    ...        + "LaTeX Warning: There were undefined references.")
    >>> undefined_references(log)
    ['eq:x', '(there were undefined references)']
    """
    names = re.findall(r"(?:Reference|Citation) `([^']+)' on page \d+ undefined", log)
    if "There were undefined references" in log:
        names.append("(there were undefined references)")
    return names
