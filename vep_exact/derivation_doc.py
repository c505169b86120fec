"""The derivation document: LaTeX generated from the same sympy expressions the library uses.

Nothing in the document is a hand-written formula: every displayed equation
is ``sympy.latex`` of an expression derived in :mod:`vep_exact.symbolic` (or
contributed by another module).  The document for the built-in yield
functions is kept in ``derivations/vep_derivations.tex``; a test regenerates
it and compares, another compiles it with pdflatex.

Sections come from a registry, so other modules can contribute::

    from vep_exact.derivation_doc import register_section

    @register_section("moduli", order=50)
    def moduli_section():
        return "Storage and loss moduli", [
            ("Text in LaTeX (may hold $math$):", sympy_expression),
            (plain("plain text, escaped for LaTeX: U_Y -> 1"), None),
        ]

A section function returns ``(title, items)``; each item is ``(text,
expression or None)``.  Texts are LaTeX; wrap plain text in :func:`plain`.
The contributor modules (:data:`CONTRIBUTOR_MODULES`: the moduli's
derivations) are imported explicitly before the document is built, so their
``register_section`` calls run; only sections registered by those modules
(and this one) enter the library's document, so it never depends on what else
happens to be imported.  The registry itself is
:mod:`vep_exact.derivation_sections`.
Each expression is set with breqn's ``dmath`` environment, which breaks long
lines automatically.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile

from .derivation_sections import _REGISTRY, plain, register_section, sorted_sections  # noqa: F401 (re-exported)
from .errors import InvalidParameter, VepError

__all__ = ["register_section", "registered_sections", "document_sections", "plain", "latex_document", "builtin_document",
           "custom_section", "write_document", "compile_pdf", "overfull_boxes", "CONTRIBUTOR_MODULES",
           "DEFAULT_DOCUMENT"]

#: modules whose sections enter the library's document (imported in :func:`registered_sections`)
CONTRIBUTOR_MODULES = ("vep_exact.moduli_symbolic",)

#: the checked-in document of the built-in yield functions, relative to the repository root
DEFAULT_DOCUMENT = os.path.join("derivations", "vep_derivations.tex")


def registered_sections():
    """[(key, func)] of every registered section, sorted by order, then key.

    The sections of the yield functions are this module's own; the moduli's come from
    :mod:`vep_exact.moduli_symbolic`, imported here so that it registers them.

    Examples
    --------
    >>> keys = [key for key, func in registered_sections()]
    >>> "yield:heaviside" in keys
    True
    """
    from . import moduli_symbolic  # noqa: F401  (registers its sections; CONTRIBUTOR_MODULES)

    return sorted_sections()


# ------------------------------------------------------------------ built-in sections
def _kind_section(kind):
    from . import symbolic as S

    def section():
        sol = S.derive(kind)
        items = [(step, expr) for step, expr in sol.steps()]
        for note in sol.notes:
            items.append((plain(note), None))
        return S.title(kind), items
    return section


def _register_builtins():
    from . import symbolic as S

    for i, kind in enumerate(S.derivable_kinds()):
        register_section(f"yield:{kind}", order=10 + i)(_kind_section(kind))

    @register_section("tableI", order=30)
    def table_section():
        items = [(plain("Table I of the paper against the derivation (both columns are U itself; "
                        "the printed column was U/U_Y)."), None)]
        for row, h, printed, derived in S.table_I():
            items.append((plain(f"Row {row}: h = ") + f"${_latex(h)}$; " + plain("printed:"),
                          printed if printed is not None else None))
            items.append((plain("derived:"), derived))
        for row, sentence in S.table_I_discrepancies():
            items.append((r"\textbf{Erratum} (" + plain(row) + "): " + plain(sentence), None))
        return "Table I and eq.~(finite\\_Um) checked", items


_register_builtins()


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
    items = list(steps)
    if stopped:
        items.append((r"\textbf{Where the derivation stops:} " + plain(stopped), None))
    return "Custom yield function " + plain(yield_function.formula), items


# ------------------------------------------------------------------ LaTeX
def _latex(expr):
    import sympy as sp

    return sp.latex(expr)


_PREAMBLE = r"""\documentclass[11pt]{article}
\usepackage[a4paper,margin=2.2cm]{geometry}
\usepackage[T1]{fontenc}
\usepackage{amsmath,amssymb}
\usepackage{breqn}
\setlength{\parindent}{0pt}
\setlength{\parskip}{4pt}
\sloppy
"""


def latex_document(sections, title="Derivations of vep\\_exact"):
    """A complete LaTeX document from ``[(title, items)]`` (see the module docstring).

    Examples
    --------
    >>> tex = latex_document([("A section", [])])
    >>> tex.lstrip(chr(92)).startswith("documentclass"), "A section" in tex, tex.rstrip().endswith("end{document}")
    (True, True, True)
    """
    out = [_PREAMBLE, "\\title{" + title + "}", "\\date{}", "\\begin{document}", "\\maketitle", "",
           "This document is generated by \\texttt{vep derive} from the sympy expressions that the "
           "library derives and checks; do not edit it by hand. Conventions: loading frame $U \\ge 0$, "
           "$dU/d\\varepsilon = 1 - h(U)$ while loading (paper eq.~(eq-evol-u-smooth)), "
           "$\\sigma = \\mu U + \\eta\\dot\\varepsilon$.", ""]
    for sec_title, items in sections:
        out.append("\\section{" + sec_title + "}")
        for text, expr in items:
            if text:
                out.append(text)
                out.append("")
            if expr is not None:
                out.append("\\begin{dmath*}")
                out.append(_latex(expr))
                out.append("\\end{dmath*}")
                out.append("")
    out.append("\\end{document}")
    return "\n".join(out) + "\n"


def document_sections():
    """[(key, func)] of the sections that make the library's document: those registered by this
    module and by the modules in :data:`CONTRIBUTOR_MODULES` (a section registered elsewhere is
    left out, so the document does not depend on which modules happen to be imported).

    Examples
    --------
    >>> [key for key, func in document_sections()][:3]
    ['yield:heaviside', 'yield:linear', 'yield:power1']
    """
    allowed = {__name__, *CONTRIBUTOR_MODULES}
    return [(k, f) for k, f in registered_sections() if getattr(f, "__module__", None) in allowed]


def builtin_document():
    """The library's document: every section of :func:`document_sections`.

    Examples
    --------
    >>> tex = builtin_document()
    >>> from vep_exact.symbolic import title
    >>> "begin{document}" in tex and title("sin2") in tex
    True
    """
    return latex_document([func() for _, func in document_sections()])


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
    """Compile ``tex_path`` with pdflatex (twice) in a scratch directory; returns (pdf path, log text).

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
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(tex_path, os.path.join(tmp, base + ".tex"))
        for _ in range(2):
            proc = subprocess.run([exe, "-interaction=nonstopmode", "-halt-on-error", base + ".tex"],
                                  cwd=tmp, capture_output=True, text=True, timeout=timeout,
                                  stdin=subprocess.DEVNULL)
        with open(os.path.join(tmp, base + ".log"), encoding="latin-1") as fh:
            log = fh.read()
        if proc.returncode != 0 or re.search(r"^! ", log, re.M):
            first = re.search(r"^! .*$", log, re.M)
            raise VepError(f"pdflatex failed on {tex_path}: {first.group(0) if first else proc.returncode}")
        pdf = os.path.splitext(tex_path)[0] + ".pdf"
        with atomic_path(pdf) as part:   # no truncated PDF beside the .tex on an interruption
            shutil.copyfile(os.path.join(tmp, base + ".pdf"), part)
    return pdf, log


def overfull_boxes(log, limit_pt=20.0):
    """Overfull \\hbox warnings of a pdflatex log that exceed ``limit_pt``: list of (pt, line).

    Examples
    --------
    >>> lines = ["Overfull " + chr(92) + "hbox (25.3pt too wide) in paragraph at lines 1--2",
    ...          "Overfull " + chr(92) + "hbox (3.0pt too wide) in paragraph at lines 5--6"]
    >>> [(pt, line[-10:]) for pt, line in overfull_boxes(chr(10).join(lines))]      # over 20 pt only
    [(25.3, 'lines 1--2')]
    """
    out = []
    for mt in re.finditer(r"Overfull \\hbox \(([0-9.]+)pt too wide\)[^\n]*", log):
        pt = float(mt.group(1))
        if pt > limit_pt:
            out.append((pt, mt.group(0)))
    return out
