"""The sections of the derivation document: their registry and the LaTeX escaping of plain text.

A module that contributes a section to the derivation document
(:mod:`vep_exact.derivation_doc`, ``vep derive``) decorates a function
``func() -> (title, items)`` with :func:`register_section`; the document
module imports every contributor explicitly and reads the registry with
:func:`sorted_sections`.  This module sits below both, so that neither imports
the other in a circle.
"""

from __future__ import annotations

__all__ = ["register_section", "sorted_sections", "plain"]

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
