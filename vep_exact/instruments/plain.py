"""Plain text tables (CSV, semicolon, tab or blank separated): one header line, an optional units line.

The layout (what ``vep fit`` promises for plain files):

* lines starting with ``#`` are comments; blank lines are skipped;
* comments ``# omega = 6.283`` (rad/s, or with a unit: ``# omega = 1 Hz``),
  ``# frequency = 1`` (Hz), ``# protocol = creep`` and ``# control = stress``
  (the controlled signal of an oscillation) are read;
* the first other line is the header (it must name the columns); its
  separator (comma, else semicolon, else tab, else runs of blanks) is the
  file's; a name may carry its unit, ``Strain (%)`` or ``Stress [kPa]``
  (in a file separated by blanks, names cannot hold blanks: ``Strain(%)``);
* a line right after the header whose fields are all non-numeric, or all
  units (``1`` for a strain included) is the units line (``s,%,kPa``,
  ``s,1,Pa``); an empty field there means the default unit;
* every other line is a data row with as many fields as the header.

Examples
--------
>>> t = read_plain_text("time,strain,stress\\ns,%,Pa\\n0,0,2\\n1,10,2\\n", "creep.csv")
>>> t.names, t.units, t.lines
(['time', 'strain', 'stress'], ['s', '%', 'Pa'], [3, 4])
"""

from __future__ import annotations

import math
import re

from ..errors import InvalidParameter
from .columns import known_unit, unit_factor
from .table import Table
from .text import is_number, split_fields

__all__ = ["read_plain_text"]

_COMMENT = re.compile(r"^#\s*(omega|frequency|protocol|control)\s*[=:]\s*(.*?)\s*$", re.IGNORECASE)


def _delimiter(header):
    for d in (",", ";", "\t"):
        if d in header:
            return d
    return None


def _is_units(fields):
    """A units line: no field is a number, or every field is a unit (``1`` included) and one is not a number."""
    if all(not is_number(f) for f in fields):
        return True
    return all(not f or known_unit(f) for f in fields) and any(f and not is_number(f) for f in fields)


def _pulsation(key, value, source, no):
    m = re.match(r"^([+-]?[\d.,eE+-]+)\s*(.*)$", value)
    if not m or not is_number(m.group(1)):
        raise InvalidParameter(f"{source}: line {no}: {key} = {value!r} is not a number")
    x = float(m.group(1).replace(",", "."))
    if not (math.isfinite(x) and x > 0):
        raise InvalidParameter(f"{source}: line {no}: {key} = {value!r} must be a finite number > 0")
    return x * unit_factor("omega" if key == "omega" else "frequency", m.group(2), source, no, key)


def read_plain_text(text, source="<text>"):
    """The :class:`~vep_exact.instruments.table.Table` of a plain text file (layout: module docstring).

    Examples
    --------
    >>> read_plain_text("# omega = 1 Hz\\ntime;strain;stress\\n0;0,1;2\\n").conditions["omega"]
    6.283185307179586
    """
    conditions, control, step = {}, None, None
    header = None
    units, units_line = None, None
    cells, lines = [], []
    delim = None
    for no, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            m = _COMMENT.match(line)
            if m:
                key, value = m.group(1).lower(), m.group(2)
                if key in ("omega", "frequency"):
                    conditions["omega"] = _pulsation(key, value, source, no)
                elif key == "protocol":
                    step = value.strip()
                else:
                    if value.strip().lower() not in ("strain", "stress"):
                        raise InvalidParameter(f"{source}: line {no}: control = {value!r} must be strain or stress")
                    control = value.strip().lower()
            continue
        if header is None:
            delim = _delimiter(raw)
            fields = split_fields(raw, delim)
            if all(is_number(f) for f in fields if f):
                raise InvalidParameter(f"{source}: line {no}: no header line (the first line must name the "
                                       f"columns, e.g. time,strain,stress)")
            header, header_line = fields, no
            continue
        fields = split_fields(raw, delim)
        if units is None and not cells and _is_units(fields):
            if len(fields) != len(header):
                raise InvalidParameter(f"{source}: line {no}: the units line has {len(fields)} fields, the header "
                                       f"(line {header_line}) {len(header)}")
            units, units_line = fields, no
            continue
        if len(fields) != len(header):
            raise InvalidParameter(f"{source}: line {no}: {len(fields)} fields, the header (line {header_line}) "
                                   f"has {len(header)}")
        cells.append(fields)
        lines.append(no)
    if header is None:
        raise InvalidParameter(f"{source}: empty file (no header, no data)")
    if not cells:
        raise InvalidParameter(f"{source}: line {header_line}: no data rows under the header")
    return Table(source, header, units or [None] * len(header), header_line, cells, lines, conditions, step, control,
                 delim, units_line=units_line)
