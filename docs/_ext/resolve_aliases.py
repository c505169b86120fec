"""Resolve the docstrings' cross-references to the page where each object is documented.

The docstrings name an object where it is defined (``:func:`vep_exact.cycle_moduli.moduli```,
``:func:`strain_history``` inside :mod:`vep_exact.stitch`), while the reference documents
a name that ``vep_exact`` exports at the top level under that name
(``vep_exact.moduli``, see ``api_pages``).  On a reference Sphinx could not resolve,
this hook imports the target — as written, relative to the module and class of the
docstring, relative to the module that defines the documented object, or from the top
level — and links to the documented name of the same object.  An object with no page
of its own (a helper of a module the reference shows as a section) links to its
module's section.  Anything else stays unresolved and is reported by nitpicky mode.
"""

from __future__ import annotations

import importlib

from docutils import nodes

_UNSET = object()


def _lookup(dotted):
    """The object named by a dotted path, importing modules on the way, or _UNSET."""
    parts = dotted.split(".")
    obj = _UNSET
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except Exception:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr, _UNSET)
            if obj is _UNSET:
                return _UNSET
        return obj
    return _UNSET


def _documented(env):
    """{id(object): documented full name} of every object and module the reference documents."""
    cache = getattr(env, "_vep_documented", None)
    domain = env.get_domain("py")
    key = (len(domain.objects), len(domain.modules))
    if cache is not None and cache[0] == key:
        return cache[1]
    out = {}
    for name in sorted(list(domain.objects) + list(domain.modules), key=len, reverse=True):
        obj = _lookup(name)
        if obj is not _UNSET and not isinstance(obj, (int, float, str, bool, tuple, type(None))):
            out[id(obj)] = name      # the shortest documented name of an object wins
    env._vep_documented = (key, out)
    return out


def _candidates(target, modname, clsname, source):
    target = target.lstrip("~.")
    out = [target]
    if "docstring of " in source:           # the object whose docstring holds the reference
        owner = source.rsplit("docstring of ", 1)[1].split(":")[0].split(".")
        out += [".".join(owner[:i] + [target]) for i in range(len(owner), 0, -1)]
    context = ".".join(p for p in (modname, clsname) if p)
    if context:
        out.append(f"{context}.{target}")
        owner = _lookup(context)
        home = getattr(owner, "__module__", None) if owner is not _UNSET else None
        if home:
            if clsname:
                out.append(f"{home}.{getattr(owner, '__qualname__', clsname)}.{target}")
            out.append(f"{home}.{target}")
    if modname:
        out.append(f"{modname}.{target}")
    out.append(f"vep_exact.{target}")
    return out


def _resolve(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    documented = _documented(env)
    domain = env.get_domain("py")
    for name in _names(target, node, documented, domain):
        found = domain.resolve_any_xref(env, node["refdoc"], app.builder, name, node, contnode)
        for role, ref in found:
            if isinstance(ref, nodes.reference):
                return ref
    return None


def _names(target, node, documented, domain):
    """Documented names the target may mean, best first."""
    source = node.source or ""
    for cand in _candidates(target, node.get("py:module"), node.get("py:class"), source):
        if cand in domain.objects or cand in domain.modules:
            yield cand
        obj = _lookup(cand)
        if obj is _UNSET:
            continue
        name = documented.get(id(obj))
        if name is not None:
            yield name
        # no page of its own: the section of its module
        home = getattr(obj, "__module__", None)
        if isinstance(home, str) and home in domain.modules:
            yield home
        parent = cand.rpartition(".")[0]
        if parent in domain.modules:
            yield parent
    # a short name in a summary line of a table (no docstring context): a unique documented match
    short = target.lstrip("~.")
    if "." not in short:
        matches = [n for n in domain.objects if n.endswith("." + short)]
        if len(matches) == 1:
            yield matches[0]


def setup(app):
    app.connect("missing-reference", _resolve)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
