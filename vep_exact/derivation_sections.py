"""The sections of the derivation document: their registry, their items and the LaTeX escaping of plain text.

A module that contributes a section to the derivation document
(:mod:`vep_exact.derivation_doc`, ``vep derive``) decorates a function
``func() -> (title, items)`` with :func:`register_section`; the document
module imports every contributor explicitly and reads the registry with
:func:`sorted_sections`.  This module sits below both, so that neither imports
the other in a circle.

An item is one of

* :class:`Equation`: a sentence, then a numbered equation (a sympy expression
  or ``Eq``) with an optional ``\\label`` for ``\\eqref`` cross-references;
* :class:`Erratum`: a boxed note beside the equation it corrects, numbered as
  in docs/errata.md, with the formula as printed in the paper when there is one;
* :class:`Subsection`: a subsection heading;
* a string: a paragraph of LaTeX;
* ``(text, expression or None)``: a sentence and an unnumbered equation.

Texts are LaTeX; wrap plain text in :func:`plain`.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["register_section", "sorted_sections", "plain", "Equation", "Erratum", "Subsection"]

_REGISTRY: dict = {}


def register_section(key, order=100):
    """Decorator: register ``func() -> (title, items)`` under ``key`` (sorted by ``order``, then key).

    Examples
    --------
    >>> @register_section("example:empty", order=999)
    ... def _empty():
    ...     return "An empty section", []
    >>> ("example:empty", _empty) in sorted_sections()
    True
    >>> del _REGISTRY["example:empty"]
    """
    def deco(func):
        _REGISTRY[key] = (order, func)
        return func
    return deco


def sorted_sections():
    """[(key, func)] of the sections registered so far, sorted by order, then key.

    Examples
    --------
    >>> all(isinstance(key, str) and callable(func) for key, func in sorted_sections())
    True
    """
    return [(k, f) for k, (o, f) in sorted(_REGISTRY.items(), key=lambda kv: (kv[1][0], kv[0]))]


@dataclass(frozen=True)
class Equation:
    """A sentence (LaTeX) and a numbered equation; ``label`` (e.g. ``"eq:linear:loading"``) makes it
    citable as ``\\eqref{label}``; ``after`` is a sentence set after the equation (e.g. "where ...").

    Examples
    --------
    >>> import dataclasses
    >>> import sympy as sp
    >>> eq = Equation("The hardening modulus:", sp.Eq(sp.Symbol("K"), sp.Symbol("mu")), label="eq:example")
    >>> eq.label, eq.after is None
    ('eq:example', True)
    >>> try:
    ...     eq.label = "eq:other"
    ... except dataclasses.FrozenInstanceError:
    ...     print("frozen")
    frozen
    """

    text: str
    expr: object
    label: str | None = None
    after: str | None = None


@dataclass(frozen=True)
class Erratum:
    """Erratum ``number`` of docs/errata.md, set beside the equation it corrects: a sentence (LaTeX),
    the formula as the paper prints it (sympy, or None), the sentence that follows it, and the correct
    formula where the section does not already show it (sympy, or None).

    Examples
    --------
    >>> import sympy as sp
    >>> e = Erratum(8, "The paper prints", printed=sp.Eq(sp.Symbol("K"), sp.Symbol("x")), after="instead of ...")
    >>> e.number, e.correct is None
    (8, True)
    """

    number: int
    text: str
    printed: object = None
    after: str | None = None
    correct: object = None


@dataclass(frozen=True)
class Subsection:
    """A subsection heading (LaTeX) inside a section.

    Examples
    --------
    >>> Subsection("Loading from rest").title
    'Loading from rest'
    """

    title: str


_ESC = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
        "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}


def plain(text):
    """Plain text escaped for LaTeX ('->' becomes an arrow).

    Examples
    --------
    >>> print(plain("U -> U_Y & 50%"))
    U $\\to$ U\\_Y \\& 50\\%
    """
    out = "".join(_ESC.get(c, c) for c in text)
    return out.replace("->", r"$\to$")
