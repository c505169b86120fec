"""Output formatting shared by the command line and the writers of files: numbers, JSON, tables.

One rule for numbers, used by every output of the package:

* a float64 number is written as its shortest round-trip ``repr``;
* a number of an mp context keeps every digit of the context (``ctx.dps``
  significant digits);
* infinities are ``inf`` / ``-inf``; ``None``, strings and booleans pass
  through unchanged.

In JSON a float64 number is a JSON number and an mp number a string (a JSON
number would round it), infinities are the strings ``"inf"`` / ``"-inf"``.
Tables are right-aligned text columns, CSV tables the ``csv`` module's
dialect with ``\\n`` line ends; comment lines start with ``#`` and a space.

This module imports only the standard library and :mod:`vep_exact.errors` (numpy where it is
handed a numpy number); the command line (:mod:`vep_exact.cli`) and the library
modules that write files (:mod:`vep_exact.waveform`,
:mod:`vep_exact.plotting`) both sit above it.

>>> format_number(0.1, None), format_number(float("inf"), None)
('0.1', 'inf')
>>> json_value(2.5, None), json_value(float("-inf"), None), json_value(None, None)
(2.5, '-inf', None)
"""

from __future__ import annotations

import json
import math
import sys

from .errors import InvalidParameter

__all__ = ["check_digits", "units_comment", "json_units", "format_number", "format_value", "json_value", "write_json", "write_records", "write_comments"]


def _is_mp(ctx):
    return ctx is not None and ctx.is_mp


def check_digits(digits, what="--digits"):
    """``digits`` (significant digits of printed numbers) as an int between 1 and 10000, or None.

    Examples
    --------
    >>> check_digits(None), check_digits("8")
    (None, 8)
    >>> check_digits(0)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: --digits=0 must be an integer between 1 and 10000
    """
    if digits is None:
        return None
    try:
        d = int(digits)
    except (TypeError, ValueError):
        raise InvalidParameter(f"{what}={digits!r} must be an integer") from None
    if d != digits and not isinstance(digits, str) or not 1 <= d <= 10_000:
        raise InvalidParameter(f"{what}={digits!r} must be an integer between 1 and 10000")
    return d


def format_number(x, ctx, digits=None):
    """A number as text: float64 -> shortest round-trip repr; mp -> all ``ctx.dps`` digits;
    with ``digits``, rounded to that many significant digits (never more than the number holds:
    17 in float64, ``ctx.dps`` in mp).

    ``None``, strings and booleans are returned unchanged.

    >>> format_number(0.1 + 0.2, None), format_number(0.1 + 0.2, None, digits=6)
    ('0.30000000000000004', '0.3')
    """
    if isinstance(x, str) or x is None or isinstance(x, bool):
        return x
    if _is_mp(ctx):
        if ctx.mp.isinf(x):
            return "inf" if x > 0 else "-inf"
        n = ctx.dps if digits is None else min(int(digits), ctx.dps)
        return ctx.mp.nstr(x, n, min_fixed=-4, max_fixed=n)
    f = float(x)
    if math.isinf(f):
        return "inf" if f > 0 else "-inf"
    if digits is not None and int(digits) < 17:
        return repr(float(f"{f:.{int(digits)}g}"))
    return repr(f)


def units_comment(columns, units):
    """The units line of a CSV table: ``# units: col=unit,...`` (``1`` = dimensionless), read as a
    comment by :func:`vep_exact.sweepio.read_sweep` and by ``pandas.read_csv(..., comment="#")``.

    >>> units_comment(["strain", "stress"], {"strain": "1", "stress": "Pa"})
    '# units: strain=1,stress=Pa\\n'
    """
    return "# units: " + ",".join(f"{c}={units.get(c, '')}" for c in columns) + "\n"


def format_value(x, ctx):
    """A value of a file header as text: strings as they are, integers as integers, a float64
    number (e.g. a harmonic computed in float64 within an mp scene) with its own digits, any
    other number as :func:`format_number` in ``ctx``.

    >>> format_value(3, None), format_value("power", None), format_value(0.25, None)
    ('3', 'power', '0.25')
    """
    import numpy as np

    if isinstance(x, str):
        return x
    if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        return format_number(float(x), None)
    return format_number(x, ctx)


def json_value(x, ctx, digits=None):
    """A number as a JSON value: a float in float64, a string of all digits in mp, "inf"/"-inf"
    (``digits``: rounded as :func:`format_number`).

    ``None``, strings and booleans are returned unchanged.

    Examples
    --------
    >>> from vep_exact.context import FLOAT64, mp
    >>> json_value(0.1, FLOAT64), json_value(mp(20).mpf(1) / 3, mp(20))
    (0.1, '0.33333333333333333333')
    """
    s = format_number(x, ctx, digits)
    if isinstance(s, str) and not _is_mp(ctx) and s not in ("inf", "-inf") and not isinstance(x, str):
        return float(s)
    return s


def write_json(doc, stream=None):
    """Write a JSON document (indent 1) and a final newline.

    Examples
    --------
    >>> write_json({"mu": 1.0})
    {
     "mu": 1.0
    }
    """
    stream = stream or sys.stdout
    json.dump(doc, stream, indent=1)
    stream.write("\n")


def write_comments(pairs, stream=None, *, prefix="# ", sep="="):
    """Write one ``<prefix>key<sep>value`` line per (key, text) pair.

    Examples
    --------
    >>> write_comments([("mu", "1.0"), ("eta", "2")])
    # mu=1.0
    # eta=2
    """
    stream = stream or sys.stdout
    for key, text in pairs:
        stream.write(f"{prefix}{key}{sep}{text}\n")


def json_units(records, units):
    """The ``units`` object of ``--json-units``: {key: unit} for every key of the records, in order
    (``"1"`` = dimensionless, ``""`` where the command names no unit).

    >>> json_units([{"strain": 0.1, "stress": 2.0}], {"strain": "1", "stress": "Pa"})
    {'strain': '1', 'stress': 'Pa'}
    """
    keys = []
    for r in records:
        keys += [k for k in r if k not in keys]
    units = units or {}
    return {k: units.get(k, "") for k in keys}


def write_records(records, ctx, *, columns=None, fmt="table", stream=None, units=None, digits=None):
    """Write records (a list of dicts) as an aligned text table, a CSV table or a JSON array.

    Parameters
    ----------
    records : list of dict
    ctx : context or None
        The context of the numbers (see the module docstring).
    columns : list of str, optional
        Columns of the table and CSV formats, in order (default: the keys of the first record).
        JSON writes every key of every record.
    fmt : {"table", "csv", "json", "json-units"}
        "json" is an array of records (what scripts read); "json-units" wraps that array as
        ``{"units": {...}, "records": [...]}`` (:func:`json_units`).
    units : dict, optional
        {column: unit} (``"1"`` = dimensionless): a first comment line ``# units: ...`` in CSV
        (:func:`units_comment`), a second header line of bracketed units in the table, the ``units``
        object of "json-units".
    digits : int, optional
        Significant digits of every printed number (default: all, :func:`format_number`).

    Examples
    --------
    >>> from vep_exact.context import FLOAT64
    >>> write_records([{"gamma": 0.1, "G": 2.5}], FLOAT64, fmt="csv")
    gamma,G
    0.1,2.5
    """
    stream = stream or sys.stdout
    if fmt in ("json", "json-units"):
        doc = [{k: json_value(v, ctx, digits) for k, v in r.items()} for r in records]
        if fmt == "json-units":
            doc = {"units": json_units(records, units), "records": doc}
        write_json(doc, stream)
        return
    if columns is None:
        columns = list(records[0].keys()) if records else []
    rows = [[format_number(r.get(c), ctx, digits) for c in columns] for r in records]
    rows = [["" if v is None else str(v) for v in row] for row in rows]
    if fmt == "csv":
        import csv

        if units:
            stream.write(units_comment(columns, units))
        w = csv.writer(stream, lineterminator="\n")
        w.writerow(columns)
        w.writerows(rows)
        return
    heads = [columns] + ([[f"[{units.get(c, '')}]" for c in columns]] if units else [])
    widths = [max(*(len(h[i]) for h in heads), *(len(r[i]) for r in rows), 0) for i in range(len(columns))]
    for h in heads:
        stream.write("  ".join(c.rjust(w) for c, w in zip(h, widths)) + "\n")
    for r in rows:
        stream.write("  ".join(v.rjust(w) for v, w in zip(r, widths)) + "\n")
