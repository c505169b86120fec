"""Anton Paar RheoCompass CSV exports: one table per ``Interval data:`` block.

Layout (as documented by the public readers hermes-rheo,
``hermes_rheo/file_readers/rheo_compass_csv.py``, and aprheology,
``aprheology/relaxation.py``; none of their code is used here): text, most
often UTF-16 with a byte-order mark and tab-separated (a semicolon or a comma
is accepted too), numbers with a decimal point or comma; ``Key:<TAB>value``
lines (``Project:``, ``Test:``, ``Result:``) and, per interval,

.. code-block:: text

    Result:<TAB>Amplitude sweep 1
    Interval and data points:<TAB>1<TAB>3
    Interval data:<TAB>Point No.<TAB>Shear Strain<TAB>Storage Modulus<TAB>Loss Modulus
    <TAB><TAB><TAB><TAB>
    <TAB><TAB>[%]<TAB>[Pa]<TAB>[Pa]
    <TAB>1<TAB>0,1<TAB>1000<TAB>50
    ...

The names follow the label ``Interval data:``; an empty row may sit between
names and units; units are in brackets; each data row starts with an empty
field under the label.  ``Interval and data points:`` with an interval number
and a count must be followed by that many rows.  The ``Result:`` name (and
the test name) announce the protocol to the detection.
"""

from __future__ import annotations

from ..errors import InvalidParameter
from .table import Table
from .text import split_fields

__all__ = ["is_rheocompass", "read_rheocompass_text"]

_STOP = ("interval and data points:", "interval data:", "result:", "test:", "project:")


def is_rheocompass(text):
    """Whether a text is a RheoCompass export (an ``Interval data:`` line).

    Examples
    --------
    >>> is_rheocompass("Project:\\tp\\nInterval data:\\tTime\\n"), is_rheocompass("time,strain\\n")
    (True, False)
    """
    return any(line.lstrip().lower().startswith("interval data:") for line in text.splitlines())


def _delimiter(line):
    for d in ("\t", ";", ","):
        if d in line:
            return d
    return "\t"


def read_rheocompass_text(text, source="<text>"):
    """The tables of a RheoCompass export, one per interval (layout: module docstring).

    Examples
    --------
    >>> text = ("Result:\\tFlow curve 1\\nInterval and data points:\\t1\\t2\\n"
    ...         "Interval data:\\tPoint No.\\tShear Rate\\tShear Stress\\n\\t\\t[1/s]\\t[Pa]\\n"
    ...         "\\t1\\t1\\t2,5\\n\\t2\\t2\\t3\\n")
    >>> [(t.step, t.names, t.units, t.lines) for t in read_rheocompass_text(text)]
    [('Flow curve 1', ['Point No.', 'Shear Rate', 'Shear Stress'], ['', '1/s', 'Pa'], [5, 6])]
    """
    lines = text.splitlines()
    heads = [i for i, ln in enumerate(lines) if ln.lstrip().lower().startswith("interval data:")]
    if not heads:
        raise InvalidParameter(f"{source}: no 'Interval data:' line: not a RheoCompass export")
    delim = _delimiter(lines[heads[0]])
    tables, result, test, count, count_no = [], None, None, None, None
    i = 0
    while i < len(lines):
        low = lines[i].lstrip().lower()
        f = split_fields(lines[i], delim)
        if low.startswith("result:"):
            result = f[1] if len(f) > 1 and f[1] else lines[i].split(":", 1)[1].strip()
        elif low.startswith("test:"):
            test = f[1] if len(f) > 1 else ""
        elif low.startswith("interval and data points:"):
            count, count_no = None, i + 1
            if len(f) == 3 or (len(f) > 3 and not any(f[3:])):
                if not f[2].isdigit():
                    raise InvalidParameter(f"{source}: line {i + 1}: the number of data points {f[2]!r} is "
                                           f"not a count")
                count = int(f[2])
        if not low.startswith("interval data:"):
            i += 1
            continue
        names = f[1:]
        while names and not names[-1]:
            names.pop()
        head_no = i + 1
        if not names:
            raise InvalidParameter(f"{source}: line {head_no}: 'Interval data:' names no column")
        i += 1
        units, units_no = [None] * len(names), None
        blank = 0
        while i < len(lines):
            u = split_fields(lines[i], delim)
            if not any(u) and blank < 2 and delim in lines[i]:
                i, blank = i + 1, blank + 1               # the empty second row of names
                continue
            if any(x.startswith("[") for x in u):
                body = u[1:] if not u[0] else u
                units = [x.strip("[]") for x in (body + [""] * len(names))[:len(names)]]
                units_no, i = i + 1, i + 1
            break
        cells, nos = [], []
        while i < len(lines) and lines[i].strip() and not lines[i].lstrip().lower().startswith(_STOP):
            row = split_fields(lines[i], delim)
            if not row[0]:
                row = row[1:]
            while len(row) > len(names) and not row[-1]:
                row.pop()
            if len(row) != len(names):
                raise InvalidParameter(f"{source}: line {i + 1}: {len(row)} fields, 'Interval data:' (line "
                                       f"{head_no}) names {len(names)}")
            cells.append(row)
            nos.append(i + 1)
            i += 1
        if count is not None and count != len(cells):
            raise InvalidParameter(f"{source}: line {count_no}: the interval announces {count} data points and "
                                   f"holds {len(cells)}")
        if not cells:
            raise InvalidParameter(f"{source}: line {head_no}: the interval has no data rows")
        name = result or test
        tables.append(Table(source, names, units, head_no, cells, nos, {}, name, None, delim,
                            [f"RheoCompass export, result {name!r} ({len(cells)} points)"], units_no))
        count = None
    return tables
