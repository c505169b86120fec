"""Anchors under the defining module's name, for the ``[docs]`` links of the source pages.

A name documented at the top level (``vep_exact.mp``) or under a module other than the
one defining it keeps one id on its page (``vep_exact.mp``); viewcode's source pages
link back to ``<module>.<qualified name>``, with the defining module
(``vep_exact.context.mp``) or the package (``vep_exact.Kind`` for ``vep_exact.segments.Kind``).
This hook gives each documented signature those ids as well, so that the links land.
"""

from __future__ import annotations

from sphinx import addnodes

from .resolve_aliases import _lookup


def _source_names(modname, fullname):
    """The names viewcode's links may use: the qualified name under the defining module, the
    current module or the package (viewcode prefixes every link into one source page with the
    module of the first signature that led to it)."""
    obj = _lookup(f"{modname}.{fullname}")
    home = getattr(obj, "__module__", None)
    qual = getattr(obj, "__qualname__", None)
    if not isinstance(home, str) or not isinstance(qual, str):
        return []
    root = modname.split(".")[0]
    return [f"{home}.{qual}", f"{modname}.{qual}", f"{root}.{qual}"]


def _add_ids(app, doctree):
    for sig in doctree.findall(addnodes.desc_signature):
        modname, fullname = sig.get("module"), sig.get("fullname")
        if not modname or not fullname:
            continue
        for name in _source_names(modname, fullname):
            if name not in sig["ids"]:
                sig["ids"].append(name)


def setup(app):
    app.connect("doctree-read", _add_ids)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
