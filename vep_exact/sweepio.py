"""Reading (and writing) oscillatory amplitude sweeps: strain amplitude, G', G'' and optionally frequency.

An amplitude sweep is the data of the paper's section "Comparison with
experiments on emulsions and foams": for each strain amplitude gamma of a
sinusoidal strain ``eps = gamma sin(omega t)`` a rheometer reports the
first-harmonic storage and loss moduli G'(gamma), G''(gamma) (paper eq.
``eq:G''integral``), at one pulsation omega or at a pulsation per point.

File format
-----------
* Text, one point per line.  Fields are separated by commas (CSV), semicolons,
  tabs or runs of spaces; the separator is detected from the first data line
  (comma, then semicolon, then tab, else whitespace) unless ``delimiter`` is given.
* Lines whose first non-blank character is ``#`` are comments; blank lines are
  ignored.  Every other line is either the (single) header or a data row: no
  row is ever dropped silently.
* Header: the first non-comment line is a header when at least one of its
  fields is not a number.  A commented line directly before the first data row
  that names the columns (``# strain G' G''``) is *not* read as a header
  (comments are comments); use an uncommented header.  In a file separated
  by runs of spaces, header names cannot contain blanks (use ``Strain(%)`` or
  a tab/comma separated file).
* Columns (``columns`` argument, or ``--columns`` on the command line): a
  mapping from the roles ``strain``, ``Gp`` (G'), ``Gpp`` (G''), ``omega``
  (optional) to a column, given as a 0-based index or a header name (case and
  surrounding blanks ignored).  Text form: ``"strain=0,Gp=1,Gpp=2,omega=3"`` or
  ``"strain=Strain (%),Gp=G',Gpp=G''"``.  Without a mapping, a header is
  matched against known names (below); a file without a header is read as
  strain, G', G'' [, omega] in columns 0, 1, 2 [, 3].  Known names:

  - strain: ``strain``, ``gamma``, ``gamma0``, ``amplitude``, ``strain amplitude``,
    ``shear strain``, ``osc. strain``;
  - Gp: ``G'``, ``Gp``, ``G_prime``, ``Gprime``, ``storage``, ``storage modulus``;
  - Gpp: ``G''``, ``Gpp``, ``G"``, ``G_double_prime``, ``Gdoubleprime``, ``loss``,
    ``loss modulus``;
  - omega: ``omega``, ``w``, ``angular frequency``, ``frequency``, ``freq``, ``f``.

  A unit in brackets or parentheses after the name is ignored for matching
  (``Strain (%)``, ``G' [Pa]``).
* Units line: a line directly under the header whose fields are all
  non-numeric (instrument exports such as ``%  Pa  Pa  rad/s``) is read as
  the units of the columns, not as data.
* Units: strain amplitude absolute (``strain_unit="abs"``) or in percent
  (``"percent"``; divided by 100).  With ``strain_unit=None`` (the default) the
  unit is percent when the strain header (or its units line) carries ``%`` and
  absolute otherwise.
  Moduli are in Pa.  Frequency in rad/s (``frequency_unit="rad/s"``) or Hz
  (``"Hz"``, multiplied by 2 pi); with ``frequency_unit=None`` a header (or units
  line) carrying ``Hz`` means Hz, and otherwise rad/s.
* Values: every mapped field must be a finite number > 0 (strain amplitudes,
  G', G'' and frequencies; the fits work on log scales, so a zero is an error
  too).  Any violation raises
  :class:`~vep_exact.errors.InvalidParameter` naming the source, the line
  number (1-based) and the column.  A data row with fewer fields than the
  largest mapped column index is an error; extra (unmapped) columns are allowed.

>>> sw = read_sweep_text("strain,G',G''\\n0.001,100,5\\n0.5,20,30\\n")
>>> sw.gamma.tolist(), sw.Gp.tolist(), sw.omega is None
([0.001, 0.5], [100.0, 20.0], True)
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field

import numpy as np

from .errors import InvalidParameter, finite_float

__all__ = ["Sweep", "read_sweep", "read_sweep_text", "write_sweep", "parse_columns"]

ROLES = ("strain", "Gp", "Gpp", "omega")

#: largest sweep file read (bytes); a sweep of a million rows is about 60 MB
MAX_BYTES = 64 * 2**20

_ALIASES = {
    "strain": {"strain", "gamma", "gamma0", "amplitude", "strainamplitude", "shearstrain", "osc.strain",
               "oscstrain", "strain amplitude"},
    "Gp": {"g'", "gp", "g_prime", "gprime", "storage", "storagemodulus", "storage_modulus"},
    "Gpp": {"g''", "gpp", 'g"', "g_double_prime", "gdoubleprime", "g_doubleprime", "loss", "lossmodulus",
            "loss_modulus"},
    "omega": {"omega", "w", "angularfrequency", "frequency", "freq", "f"},
}


@dataclass(frozen=True)
class Sweep:
    """An amplitude sweep: arrays of equal length, strain absolute, moduli in Pa, omega in rad/s.

    Attributes
    ----------
    gamma, Gp, Gpp : ndarray of float
        Strain amplitude (absolute), storage and loss moduli (Pa).
    omega : ndarray of float or None
        Pulsation of each point (rad/s), or None when the file has no frequency column.
    source : str
        Where the data came from (file name or ``"<text>"``), for messages.
    lines : ndarray of int
        1-based line number of each point in the source.

    Examples
    --------
    >>> s = Sweep([0.1, 0.01], [50.0, 100.0], [10.0, 5.0])
    >>> len(s), s.sorted().gamma.tolist(), s.omega_or(2.0).tolist()
    (2, [0.01, 0.1], [2.0, 2.0])
    >>> Sweep([0.1], [-1.0], [1.0])
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: Gp must be > 0 (first offending index 0)
    """

    gamma: np.ndarray
    Gp: np.ndarray
    Gpp: np.ndarray
    omega: np.ndarray | None = None
    source: str = "<data>"
    lines: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self):
        g = np.asarray(self.gamma, dtype=float)
        n = g.shape
        for name in ("Gp", "Gpp") + (("omega",) if self.omega is not None else ()):
            if np.shape(getattr(self, name)) != n:
                raise InvalidParameter(f"{name} has shape {np.shape(getattr(self, name))}, gamma has {n}")
        if g.ndim != 1 or g.size == 0:
            raise InvalidParameter("a sweep needs a 1-d, non-empty array of strain amplitudes")
        for name in ("gamma", "Gp", "Gpp") + (("omega",) if self.omega is not None else ()):
            a = np.asarray(getattr(self, name), dtype=float)
            if not np.all(np.isfinite(a)):
                raise InvalidParameter(f"{name} must be finite")
            if not np.all(a > 0):
                raise InvalidParameter(f"{name} must be > 0 (first offending index {int(np.argmin(a > 0))})")
            object.__setattr__(self, name, a)

    def __len__(self):
        return self.gamma.size

    def omega_or(self, default=1.0):
        """Pulsation of each point: the column if present, else ``default`` (rad/s) broadcast."""
        if self.omega is not None:
            return self.omega
        w = float(default)
        if not (math.isfinite(w) and w > 0):
            raise InvalidParameter(f"omega={default!r} must be > 0")
        return np.full_like(self.gamma, w)

    def sorted(self):
        """The same sweep with points in increasing strain amplitude."""
        i = np.argsort(self.gamma, kind="stable")
        return Sweep(self.gamma[i], self.Gp[i], self.Gpp[i], None if self.omega is None else self.omega[i],
                     self.source, None if self.lines is None else np.asarray(self.lines)[i])


def _norm(name: str) -> str:
    s = name.strip()
    s = re.sub(r"[\(\[].*?[\)\]]", "", s)  # drop units in brackets
    return s.strip().lower().replace(" ", "")


def _norm_alias(name: str) -> str:
    return name.lower().replace(" ", "")


def parse_columns(spec):
    """Parse a column mapping: dict, or text ``"strain=0,Gp=1,Gpp=2[,omega=3]"`` (indices or names).

    >>> parse_columns("strain=0,Gp=2,Gpp=1")
    {'strain': 0, 'Gp': 2, 'Gpp': 1}
    >>> parse_columns({"strain": "Strain (%)", "Gp": "G'", "Gpp": 'G"'})
    {'strain': 'Strain (%)', 'Gp': "G'", 'Gpp': 'G"'}
    """
    if spec is None:
        return None
    if isinstance(spec, dict):
        items = list(spec.items())
    elif isinstance(spec, str):
        items = []
        for part in _split_spec(spec):
            if "=" not in part:
                raise InvalidParameter(f"columns={spec!r}: item {part!r} must be ROLE=COLUMN "
                                       f"with ROLE one of {', '.join(ROLES)}")
            k, v = part.split("=", 1)
            items.append((k.strip(), v.strip()))
    else:
        raise InvalidParameter(f"columns={spec!r} must be a dict or a text 'strain=0,Gp=1,Gpp=2'")
    out = {}
    for k, v in items:
        key = {"g'": "Gp", "g''": "Gpp", "gp": "Gp", "gpp": "Gpp", "strain": "strain", "gamma": "strain",
               "omega": "omega", "frequency": "omega", "freq": "omega"}.get(str(k).strip().lower())
        if key is None:
            raise InvalidParameter(f"columns: unknown role {k!r} (roles: {', '.join(ROLES)})")
        if key in out:
            raise InvalidParameter(f"columns: role {key!r} given twice")
        if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
            idx = int(v)
        elif isinstance(v, str) and re.fullmatch(r"\s*\d+\s*", v):
            idx = int(v)
        elif isinstance(v, str) and v.strip():
            out[key] = v.strip()
            continue
        else:
            raise InvalidParameter(f"columns: {key}={v!r} must be a column index >= 0 or a header name")
        if idx < 0:
            raise InvalidParameter(f"columns: {key}={v!r} must be a column index >= 0")
        out[key] = idx
    for need in ("strain", "Gp", "Gpp"):
        if need not in out:
            raise InvalidParameter(f"columns: role {need!r} is missing (need strain, Gp, Gpp; omega optional)")
    return out


def _split_spec(spec):
    # items are separated by commas (so a column name given here cannot contain a comma)
    return [p for p in spec.split(",") if p.strip()] or [spec]


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _detect_delimiter(line: str):
    if "," in line:
        return ","
    if ";" in line:
        return ";"
    if "\t" in line:
        return "\t"
    return None  # whitespace


def _split(line: str, delim):
    if delim is None:
        return line.split()
    if delim == ",":
        import csv

        return [f.strip() for f in next(csv.reader([line], skipinitialspace=True))]
    return [f.strip() for f in line.split(delim)]


def read_sweep(path, columns=None, strain_unit=None, frequency_unit=None, delimiter=None, encoding="utf-8-sig"):
    """Read an amplitude sweep from a file (format: see the module docstring).

    Parameters
    ----------
    path : str or path-like
        The file.
    columns : dict or str, optional
        Column mapping (see :func:`parse_columns`); default from the header or 0, 1, 2 [, 3].
    strain_unit : {"abs", "percent", None}
        Unit of the strain-amplitude column (None: percent if its header says ``%``).
    frequency_unit : {"rad/s", "Hz", None}
        Unit of the frequency column (None: Hz if its header says ``Hz``, else rad/s).
    delimiter : str, optional
        Field separator; default detected (comma, semicolon, tab, whitespace).

    Returns
    -------
    Sweep

    Examples
    --------
    >>> import os
    >>> import tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "sweep.csv")
    >>> with open(path, "w") as fh:
    ...     _ = fh.write("strain (%),G' (Pa),G'' (Pa)\\n1,100,5\\n10,50,10\\n")
    >>> s = read_sweep(path)
    >>> s.gamma.tolist(), s.Gp.tolist()                     # percent read as absolute strain
    ([0.01, 0.1], [100.0, 50.0])
    """
    p = os.fspath(path)
    try:
        with open(p, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)   # never more: /dev/zero or a huge file is refused, not read
        if len(raw) > MAX_BYTES:
            raise InvalidParameter(f"{p}: larger than {MAX_BYTES // 2**20} MiB, the limit of a sweep file")
        if b"\0" in raw:
            raise InvalidParameter(f"{p}: not a text file (it holds NUL bytes)")
        text = raw.decode(encoding)
    except FileNotFoundError:
        raise InvalidParameter(f"{p}: no such file") from None
    except IsADirectoryError:
        raise InvalidParameter(f"{p}: is a directory, not a sweep file") from None
    except UnicodeDecodeError as exc:
        raise InvalidParameter(f"{p}: not a {encoding} text file ({exc.reason})") from None
    except OSError as exc:
        raise InvalidParameter(f"{p}: cannot be read ({exc.strerror})") from None
    return read_sweep_text(text, columns=columns, strain_unit=strain_unit, frequency_unit=frequency_unit,
                           delimiter=delimiter, source=p)


def read_sweep_text(text, columns=None, strain_unit=None, frequency_unit=None, delimiter=None, source="<text>"):
    """Read an amplitude sweep from a string (same rules as :func:`read_sweep`).

    Examples
    --------
    >>> s = read_sweep_text("gamma,storage_modulus,loss_modulus\\n0.01,100,5\\n0.1,50,10\\n")
    >>> s.gamma.tolist(), s.Gpp.tolist()
    ([0.01, 0.1], [5.0, 10.0])
    """
    if strain_unit not in (None, "abs", "percent"):
        raise InvalidParameter(f"strain_unit={strain_unit!r} must be 'abs' or 'percent'")
    if frequency_unit not in (None, "rad/s", "Hz", "hz"):
        raise InvalidParameter(f"frequency_unit={frequency_unit!r} must be 'rad/s' or 'Hz'")
    mapping = parse_columns(columns)
    lines = text.splitlines()
    content = [(i + 1, ln) for i, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")]
    if not content:
        raise InvalidParameter(f"{source}: no data rows (only blank or # comment lines)")
    delim = delimiter if delimiter is not None else _detect_delimiter(content[0][1])
    first_no, first = content[0]
    first_fields = _split(first, delim)
    header = None
    if not all(_is_number(f) for f in first_fields):
        header = first_fields
        rows = content[1:]
        if delimiter is None and rows:
            d2 = _detect_delimiter(rows[0][1])
            if d2 != delim and delim is None:
                delim = d2
                header = _split(first, delim)
    else:
        rows = content
    units_row = None
    if header is not None and rows:
        f2 = _split(rows[0][1], delim)
        if f2 and not any(_is_number(f) for f in f2):
            units_row = f2  # a units line under the header (instrument exports: "%  Pa  Pa")
            rows = rows[1:]
    if not rows:
        raise InvalidParameter(f"{source}: a header (line {first_no}) but no data rows")

    # resolve the mapping to indices
    index = {}
    names = {}
    if mapping is None:
        if header is None:
            ncol = len(_split(rows[0][1], delim))
            if ncol < 3:
                raise InvalidParameter(f"{source}: line {rows[0][0]} has {ncol} columns; a sweep needs "
                                       "strain, G', G'' (and optionally omega)")
            index = {"strain": 0, "Gp": 1, "Gpp": 2}
            if ncol >= 4:
                index["omega"] = 3
        else:
            normed = [_norm(h) for h in header]
            for role in ROLES:
                aliases = {_norm_alias(a) for a in _ALIASES[role]}
                hits = [j for j, h in enumerate(normed) if h in aliases]
                if len(hits) > 1:
                    raise InvalidParameter(f"{source}: line {first_no}: columns "
                                           f"{', '.join(repr(header[j]) for j in hits)} all look like {role}; "
                                           "give --columns")
                if hits:
                    index[role] = hits[0]
            missing = [r for r in ("strain", "Gp", "Gpp") if r not in index]
            if missing:
                raise InvalidParameter(f"{source}: line {first_no}: header {header!r} has no column for "
                                       f"{', '.join(missing)}; give the mapping, e.g. --columns strain=0,Gp=1,Gpp=2")
    else:
        for role, col in mapping.items():
            if isinstance(col, int):
                index[role] = col
            else:
                if header is None:
                    raise InvalidParameter(f"{source}: column {role}={col!r} is a name but the file has no header")
                normed = [_norm(h) for h in header]
                key = _norm(col)
                hits = [j for j, h in enumerate(normed) if h == key or header[j].strip() == col]
                if not hits:
                    raise InvalidParameter(f"{source}: line {first_no}: no column named {col!r} for {role} "
                                           f"(header: {header!r})")
                index[role] = hits[0]
    if header is not None:
        for role, j in index.items():
            if j >= len(header):
                raise InvalidParameter(f"{source}: line {first_no}: column {j} for {role} is beyond the "
                                       f"{len(header)} header columns")
            names[role] = header[j]

    # units: from the header names, or from the units line when there is one
    unit_text = {}
    for role, j in index.items():
        unit_text[role] = names.get(role, "") + " " + (units_row[j] if units_row is not None and j < len(units_row)
                                                        else "")
    su = strain_unit
    if su is None:
        su = "percent" if "%" in unit_text.get("strain", "") else "abs"
    fu = frequency_unit
    if fu is None:
        fu = "Hz" if "hz" in unit_text.get("omega", "").lower() else "rad/s"
    fu = "Hz" if fu.lower() == "hz" else "rad/s"

    need = max(index.values()) + 1
    data = {r: [] for r in index}
    line_nos = []
    for no, ln in rows:
        fields = _split(ln, delim)
        if len(fields) < need:
            raise InvalidParameter(f"{source}: line {no}: {len(fields)} fields, need at least {need} "
                                   f"(columns {index})")
        for role, j in index.items():
            txt = fields[j]
            label = f"column {j + 1}" + (f" ({names[role]!r})" if role in names else f" ({role})")
            v = finite_float(txt, f"{source}: line {no}, {label}: {txt!r}")
            if v < 0:
                raise InvalidParameter(f"{source}: line {no}, {label}: {txt!r} is negative; {role} must be > 0")
            if v == 0:
                raise InvalidParameter(f"{source}: line {no}, {label}: {txt!r} is zero; {role} must be > 0 "
                                       "(the fits work on log scales)")
            data[role].append(v)
        line_nos.append(no)
    gamma = np.array(data["strain"])
    if su == "percent":
        gamma = gamma / 100.0
    omega = None
    if "omega" in data:
        omega = np.array(data["omega"])
        if fu == "Hz":
            omega = 2 * math.pi * omega
    return Sweep(gamma, np.array(data["Gp"]), np.array(data["Gpp"]), omega, source, np.array(line_nos))


def write_sweep(path_or_stream, sweep, strain_unit="abs", comment=None):
    """Write a sweep as CSV with header ``strain,G',G''[,omega]`` (readable back by :func:`read_sweep`).

    ``strain_unit="percent"`` writes the strain in percent under the header ``strain (%)``.
    Numbers are written with ``repr`` (round-trip exact, :func:`vep_exact.formatting.format_number`).

    Examples
    --------
    >>> import io
    >>> buf = io.StringIO()
    >>> write_sweep(buf, Sweep([0.01, 0.1], [100.0, 50.0], [5.0, 10.0]))
    >>> print(buf.getvalue(), end="")
    strain,G',G''
    0.01,100.0,5.0
    0.1,50.0,10.0
    >>> read_sweep_text(buf.getvalue()).Gp.tolist()
    [100.0, 50.0]
    """
    from .formatting import format_number

    if strain_unit not in ("abs", "percent"):
        raise InvalidParameter(f"strain_unit={strain_unit!r} must be 'abs' or 'percent'")
    out = []
    if comment:
        out += [f"# {c}" for c in str(comment).splitlines()]
    head = ["strain (%)" if strain_unit == "percent" else "strain", "G'", "G''"]
    if sweep.omega is not None:
        head.append("omega (rad/s)")
    out.append(",".join(head))
    scale = 100.0 if strain_unit == "percent" else 1.0
    for i in range(len(sweep)):
        row = [format_number(x, None) for x in (sweep.gamma[i] * scale, sweep.Gp[i], sweep.Gpp[i])]
        if sweep.omega is not None:
            row.append(format_number(sweep.omega[i], None))
        out.append(",".join(row))
    text = "\n".join(out) + "\n"
    if hasattr(path_or_stream, "write"):
        path_or_stream.write(text)
    else:
        from .outputs import check_output_file, write_text

        write_text(check_output_file(path_or_stream, what="path"), text)
