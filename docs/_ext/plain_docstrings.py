"""Read the package's plain-text docstrings as reStructuredText without surprises.

The docstrings write absolute values as ``|U|`` (plain text, as in the paper's
source comments).  In reStructuredText ``|U|`` is a substitution reference:
this hook escapes every ``|`` of prose (outside inline literals and
interpreted text, literal blocks, doctests and grid tables), so that the
reference shows ``|U|`` as written.
"""

from __future__ import annotations

import re

_SPANS = re.compile(r"``.*?``|`[^`]*`")


def _escape_prose(line):
    out, pos = [], 0
    for m in _SPANS.finditer(line):
        out.append(line[pos:m.start()].replace("|", r"\|"))
        out.append(m.group(0))
        pos = m.end()
    out.append(line[pos:].replace("|", r"\|"))
    return "".join(out)


def _indent(line):
    return len(line) - len(line.lstrip())


def escape_bars(lines):
    """The docstring lines with the ``|`` of prose escaped (in place)."""
    literal_indent = None     # indentation of the paragraph that opened a literal block
    in_doctest = False
    for i, line in enumerate(lines):
        stripped = line.strip()
        if literal_indent is not None:
            if not stripped or _indent(line) > literal_indent:
                continue
            literal_indent = None
        if stripped.startswith((">>>", "...")):
            in_doctest = True
            continue
        if in_doctest:
            if stripped:
                continue
            in_doctest = False
            continue
        if stripped == "|" or stripped.startswith(("| ", "+-", "+=")):   # a grid table or a line block
            continue
        if "|" in line:
            lines[i] = _escape_prose(line)
        if stripped.endswith("::"):
            literal_indent = _indent(line)
    return lines


_BULLET = re.compile(r"^(\s*)([*+-]|\d+[.)]|\(\d+\)|[a-z][.)])\s+")


def _irregular(chunk):
    """Whether a run of non-blank lines has an indentation step docutils rejects (plain-text
    alignment of a formula or a table), other than a list item's or a definition's body."""
    for k in range(1, len(chunk)):
        prev, line = chunk[k - 1], chunk[k]
        if _indent(line) <= _indent(prev):
            continue
        m = _BULLET.match(prev)
        if m and _indent(line) == m.end():
            continue
        if k == 1 and len(chunk) > 1 and all(_indent(x) >= _indent(line) for x in chunk[1:]) \
                and len({_indent(x) for x in chunk[1:]}) == 1:
            continue      # "term" + an evenly indented definition
        if _indent(line) > _indent(chunk[0]) and k > 1 and _indent(prev) > _indent(chunk[0]):
            bodies = {_indent(x) for x in chunk[1:]}
            if len(bodies) == 1:
                continue
        return True
    return False


def literal_irregular_blocks(lines):
    """Each run of lines whose indentation docutils would reject, shown as a literal block
    (the plain-text layout as written); numpydoc sections (after the first underlined heading)
    are left to numpydoc."""
    out, i, n = [], 0, len(lines)
    while i < n:
        if i + 1 < n and lines[i].strip() and set(lines[i + 1].strip()) == {"-"}:
            out.extend(lines[i:])
            break
        if not lines[i].strip() or lines[i].lstrip().startswith((">>>", "...")):
            out.append(lines[i])
            i += 1
            continue
        j = i
        while j < n and lines[j].strip() and not (j + 1 < n and set(lines[j + 1].strip()) == {"-"}):
            j += 1
        chunk = lines[i:j]
        opener = out[-2] if len(out) >= 2 and not out[-1].strip() else ""
        if _irregular(chunk) and not opener.rstrip().endswith("::"):
            pad = " " * _indent(chunk[0])
            out += [pad + "::", ""] + ["    " + x for x in chunk]
        else:
            out += chunk
        i = j
    lines[:] = out
    return lines


def _process(app, what, name, obj, options, lines):
    if what in ("data", "attribute") and lines and obj is not None \
            and getattr(type(obj), "__doc__", None) == getattr(obj, "__doc__", None):
        lines[:] = []      # a constant without a #: comment: not the docstring of its type (dict, tuple)
        return
    literal_irregular_blocks(lines)
    escape_bars(lines)


def setup(app):
    app.connect("autodoc-process-docstring", _process, priority=400)   # before numpydoc (500)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
