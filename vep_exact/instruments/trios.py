"""TA Instruments TRIOS "Export to LIMS" text files: one table per ``[step]``.

Layout (as documented by the public readers hermes-rheo,
``hermes_rheo/file_readers/trios_rheo_txt.py``, and RheoJAX,
``docs/source/user_guide/04_practical_guides/trios_format.rst``; none of their
code is used here): tab-separated text; a header of ``key<TAB>value`` lines
(``Filename``, ``Instrument name``, ...); then for each step

.. code-block:: text

    [step]
    Step name<TAB>Amplitude sweep - 1
    Number of points<TAB>3
    Variables<TAB>Oscillation strain<TAB>Storage modulus<TAB>Loss modulus<TAB>Angular frequency
    <TAB>%<TAB>Pa<TAB>Pa<TAB>rad/s
    Data point<TAB>0.1<TAB>1000<TAB>50<TAB>6.283
    ...

The row of names may start with a label (``Variables``) and the data rows
with ``Data point``; the units row is the line right under the names.  A
step announcing ``Number of points`` must hold that many rows.  Numbers may
use a decimal comma (one separator per file).  Steps whose columns name no
protocol of the model (temperature ramps, conditioning) are skipped, and the
notes of the data sets read say which.
"""

from __future__ import annotations

from ..errors import InvalidParameter
from .table import Table
from .text import is_number, split_fields

__all__ = ["is_trios", "read_trios_text"]


def is_trios(text):
    """Whether a text is a TRIOS LIMS export (a line ``[step]``).

    Examples
    --------
    >>> is_trios("Filename\\tx.tri\\n[step]\\nStep name\\tCreep\\n"), is_trios("time,strain\\n")
    (True, False)
    """
    return any(line.strip().lower() == "[step]" for line in text.splitlines()[:100000])


def _starts_with_label(fields):
    return bool(fields) and (not fields[0] or not is_number(fields[0]))


def read_trios_text(text, source="<text>"):
    """The tables of a TRIOS LIMS export, one per ``[step]`` (layout: module docstring).

    Examples
    --------
    >>> text = ("[step]\\nStep name\\tFlow ramp\\nNumber of points\\t2\\nVariables\\tShear rate\\tStress\\n"
    ...         "\\t1/s\\tPa\\nData point\\t1\\t2,5\\nData point\\t2\\t3\\n")
    >>> [(t.step, t.names, t.units, t.lines) for t in read_trios_text(text)]
    [('Flow ramp', ['Shear rate', 'Stress'], ['1/s', 'Pa'], [6, 7])]
    """
    lines = text.splitlines()
    starts = [i for i, ln in enumerate(lines) if ln.strip().lower() == "[step]"]
    if not starts:
        raise InvalidParameter(f"{source}: no [step] section: not a TRIOS LIMS export")
    tables = []
    for k, s in enumerate(starts):
        end = starts[k + 1] if k + 1 < len(starts) else len(lines)
        step, npoints, i = None, None, s + 1
        while i < end:
            f = split_fields(lines[i], "\t")
            key = f[0].lower() if f else ""
            if not lines[i].strip():
                i += 1
            elif key == "step name":
                step = f[1] if len(f) > 1 else ""
                i += 1
            elif key == "number of points":
                if len(f) < 2 or not f[1].isdigit():
                    raise InvalidParameter(f"{source}: line {i + 1}: 'Number of points' is not a count "
                                           f"({lines[i].strip()!r})")
                npoints = int(f[1])
                i += 1
            else:
                break
        if i >= end:
            raise InvalidParameter(f"{source}: line {s + 1}: the step {step!r} has no table (names, units, data)")
        names = split_fields(lines[i], "\t")
        head_no = i + 1
        label = bool(names) and names[0].lower() in ("variables", "")
        if label:
            names = names[1:]
        if not names or all(is_number(n) for n in names if n):
            raise InvalidParameter(f"{source}: line {head_no}: the step {step!r} has no row of column names")
        units, units_no, i = [None] * len(names), None, i + 1
        if i < end:
            u = split_fields(lines[i], "\t")
            if lines[i].strip() and all(not is_number(x) for x in u):
                units = u[1:] if len(u) == len(names) + 1 or (label and len(u) > len(names)) else u
                units = (units + [""] * len(names))[:len(names)]
                units_no, i = i + 1, i + 1
        cells, nos = [], []
        while i < end and lines[i].strip() and not lines[i].strip().startswith("["):
            f = split_fields(lines[i], "\t")
            if _starts_with_label(f) and (label or len(f) == len(names) + 1):
                f = f[1:]
            if len(f) > len(names) and not any(f[len(names):]):
                f = f[:len(names)]
            if len(f) != len(names):
                raise InvalidParameter(f"{source}: line {i + 1}: {len(f)} fields, the names of the step "
                                       f"{step!r} (line {head_no}) are {len(names)}")
            cells.append(f)
            nos.append(i + 1)
            i += 1
        if npoints is not None and npoints != len(cells):
            raise InvalidParameter(f"{source}: line {head_no}: the step {step!r} announces {npoints} points and "
                                   f"holds {len(cells)}")
        if not cells:
            raise InvalidParameter(f"{source}: line {head_no}: the step {step!r} has no data rows")
        tables.append(Table(source, names, units, head_no, cells, nos, {}, step, None, "\t",
                            [f"TRIOS LIMS export, step {step!r} ({len(cells)} points)"], units_no))
    return tables
