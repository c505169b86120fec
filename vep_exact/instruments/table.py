"""From a table of named columns to a :class:`~vep_exact.measurement.Measurement`: quantities, units, protocol.

Every reader of the package (plain text, TRIOS, RheoCompass) cuts its file
into :class:`Table` objects (header names, units, the cells of each data row
with its line number, conditions such as the pulsation, the name of the
instrument step); :func:`to_measurement` does the rest, the same for all:

1. each header is matched to a quantity (``vep_exact.instruments.columns``),
   its unit read from the header or the units row and converted to SI;
2. the strain is the engineering shear strain gamma (the model's scalar
   strain); ``strain_convention="tensor"`` reads it as the tensor component
   epsilon_12 and doubles it; a column named as the tensor component
   (``epsilon_12``) is refused without that option, never silently doubled;
3. the protocol is the given one (checked against the columns) or detected
   (:func:`detect_protocol`), and the notes of the Measurement say how.

Protocol detection, in this order (``tol`` = 1 % of the largest value):

* G' and G'' with a strain amplitude: ``sweep``;
* a protocol named by the step (TRIOS ``Step name``, RheoCompass ``Result``,
  a ``# protocol =`` comment) whose columns are present: that one
  (``creep`` still becomes ``recovery`` when the stress changes within a test);
* time, strain, stress: the controlled signal (the first of strain and stress
  in column order, or a ``# control =`` comment) oscillating (three sign
  changes about its mid-range or more, or one about zero when it is centred
  on zero: a single cycle; and not piecewise constant) is a ``waveform`` (strain first) or a
  ``stress_waveform`` (stress first); a stress constant within each test
  (tests split where time decreases) is ``creep``; otherwise, with a shear
  rate constant within each test, ``startup``; a stress changing on at most a
  quarter of the rows, ``recovery``; with a rate, ``flow``; else ``recovery``;
* time (or strain), stress and a rate constant within each test: ``startup``
  (from a strain column, time = strain / rate); rate and stress: ``flow``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter
from ..measurement import PROTOCOLS, Measurement
from .columns import quantity_of, split_unit, unit_factor
from .text import Numbers

__all__ = ["Table", "to_measurement", "detect_protocol", "STEP_HINTS", "NoProtocol"]

#: words of an instrument step name -> protocol they announce (first match wins)
STEP_HINTS = (("amplitude sweep", "sweep"), ("strain sweep", "sweep"), ("amplitude", "sweep"),
              ("frequency sweep", "sweep"), ("recovery", "recovery"), ("creep", "creep"),
              ("start-up", "startup"), ("startup", "startup"), ("peak hold", "startup"),
              ("flow", "flow"), ("viscosity curve", "flow"), ("sine stress", "stress_waveform"),
              ("stress waveform", "stress_waveform"), ("arbitrary wave", "waveform"), ("laos", "waveform"),
              ("sine strain", "waveform"), ("waveform", "waveform"))

_TOL = 1e-2
_QUANTITIES = ("time", "strain", "amplitude", "tensor", "stress", "rate", "Gp", "Gpp", "omega", "frequency")


class NoProtocol(InvalidParameter):
    """The columns of a table hold no protocol of the model (or not the one asked for).

    A file of several tables skips such a table (a conditioning step, a temperature ramp) and says
    so in the notes; any other error of a table is an error of the file.

    Examples
    --------
    >>> issubclass(NoProtocol, InvalidParameter)
    True
    """


@dataclass
class Table:
    """One table of a data file, before interpretation.

    Attributes
    ----------
    source : str
        File name, for messages.
    names : list of str
        Header of each column.
    units : list of str or None
        Unit of each column from a units row ("" or None: none given; the header may carry one).
    header_line : int
        Line number of the header (1-based).
    cells : list of list of str
        The fields of each data row.
    lines : list of int
        Line number of each data row.
    conditions : dict
        Conditions read beside the table (``omega`` in rad/s).
    step : str or None
        The instrument's name of the test (step, interval, result), for the protocol and the notes.
    control : {"strain", "stress", None}
        The controlled signal of an oscillation, when the file says it.
    delimiter : str or None
        Field separator (for the decimal-comma rule).
    notes : list of str
        What the reader of the format already did.

    Examples
    --------
    >>> t = Table("f.csv", ["rate", "stress"], [None, None], 1, [["1", "2"]], [2])
    >>> to_measurement(t).protocol
    'flow'
    """

    source: str
    names: list
    units: list
    header_line: int
    cells: list
    lines: list
    conditions: dict = field(default_factory=dict)
    step: str | None = None
    control: str | None = None
    delimiter: str | None = ","
    notes: list = field(default_factory=list)
    units_line: int | None = None


def _hint(step):
    s = (step or "").lower().strip()
    if s in PROTOCOLS:
        return s
    for word, protocol in STEP_HINTS:
        if word in s:
            return protocol
    return None


def _tests(time):
    """Start index of each test: 0 and every row where time decreases."""
    return [0] + [int(i) + 1 for i in np.flatnonzero(np.diff(time) < 0)]


def _per_test(values, starts):
    ends = starts[1:] + [len(values)]
    return [values[a:b] for a, b in zip(starts, ends)]


def _constant(values, starts):
    scale = float(np.max(np.abs(values))) or 1.0
    return all(float(np.ptp(v)) <= _TOL * scale for v in _per_test(values, starts))


def _crossings(x):
    mid = 0.5 * (float(np.max(x)) + float(np.min(x)))
    s = np.sign(x - mid)
    s = s[s != 0]
    return int(np.count_nonzero(s[1:] != s[:-1]))


def detect_protocol(present, data, order, hint=None, control=None):
    """(protocol, reason) from the quantities present (see the module docstring).

    ``present`` is a set of quantities, ``data`` maps a quantity to its SI array
    (time, strain, stress, rate when present), ``order`` gives the column index
    of each quantity.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 1, 5)
    >>> detect_protocol({"time", "strain", "stress"}, {"time": t, "strain": t, "stress": 1 + 0 * t},
    ...                 {"time": 0, "strain": 1, "stress": 2})
    ('creep', 'time, strain and stress; the stress is constant within each test (1 test)')
    """
    if {"Gp", "Gpp"} <= present and present & {"amplitude", "strain", "tensor"}:
        return "sweep", "G', G'' and a strain amplitude"
    h = _hint(hint)
    if h is not None and h != "sweep":
        need = set(PROTOCOLS[h]) | ({"rate"} if h == "flow" else set())
        have = present | ({"time"} if h == "startup" and "strain" in present else set())
        if need <= have:
            if h == "creep" and {"time", "stress"} <= present:
                starts = _tests(data["time"])
                if not _constant(data["stress"], starts):
                    return "recovery", f"the step {hint!r} names a creep test and the stress changes within it"
            return h, f"the step is named {hint!r}"
    if {"time", "strain", "stress"} <= present:
        first = control or ("strain" if order["strain"] < order["stress"] else "stress")
        x = data[first]
        k = _crossings(x)
        lo, hi = float(np.min(x)), float(np.max(x))
        steps = int(np.count_nonzero(np.abs(np.diff(x)) > _TOL * max(hi, -lo)))
        centred = lo < 0 < hi and 0.5 <= -lo / hi <= 2 and abs(float(np.mean(x))) < 0.25 * max(hi, -lo)
        if steps > len(x) / 4 and (k >= 3 or (k >= 1 and centred)):
            ppc = 2 * len(data[first]) / (k + 1)
            if ppc < 8:
                raise InvalidParameter(f"the {first} oscillates with about {ppc:.1f} points per cycle: too few "
                                       f"for a waveform (8 at least)")
            protocol = "waveform" if first == "strain" else "stress_waveform"
            how = "the file says so" if control else f"{first} comes before {'stress' if first == 'strain' else 'strain'}"
            return protocol, (f"time, strain and stress; the {first} oscillates ({k} sign change{'s' * (k > 1)}, about "
                              f"{ppc:.0f} points per cycle) and is the controlled signal ({how})")
        starts = _tests(data["time"])
        nt = f"{len(starts)} test{'s' if len(starts) > 1 else ''}"
        if _constant(data["stress"], starts):
            return "creep", f"time, strain and stress; the stress is constant within each test ({nt})"
        if "rate" in present and _constant(data["rate"], starts) and np.all(data["rate"] != 0):
            return "startup", f"time, stress and a shear rate constant within each test ({nt})"
        scale = float(np.max(np.abs(data["stress"]))) or 1.0
        changes = int(np.count_nonzero(np.abs(np.diff(data["stress"])) > _TOL * scale))
        if changes <= len(data["stress"]) / 4 or "rate" not in present:
            return "recovery", (f"time, strain and stress; the stress is piecewise constant and changes "
                                f"within a test ({changes} changes, {nt})")
        return "flow", "shear rate and stress; neither the stress nor the rate is constant within a test"
    if {"stress", "rate"} <= present and present & {"time", "strain"}:
        by = "time" if "time" in present else "strain"
        starts = _tests(data["time"]) if by == "time" else [0]
        if _constant(data["rate"], starts):
            return "startup", f"stress, shear rate and {by}"
        return "flow", f"shear rate and stress; the rate changes within a test (the {by} column is not used)"
    if {"stress", "rate"} <= present:
        return "flow", "shear rate and stress"
    raise NoProtocol("cannot tell the protocol from the columns (need e.g. time, strain, stress; "
                           "rate, stress; or strain amplitude, G', G'')")


def _assign(table):
    """{quantity: column index} of the best-named column of each quantity, and the header notes."""
    best, units = {}, {}
    for j, raw in enumerate(table.names):
        name, hunit = split_unit(raw)
        q = quantity_of(name)
        unit = table.units[j] if j < len(table.units) and table.units[j] else hunit
        units[j] = unit
        if q is None:
            continue
        quantity, rank = q
        if quantity not in best or rank < best[quantity][1]:
            best[quantity] = (j, rank)
    return {q: j for q, (j, _) in best.items()}, units


def _column(table, j, quantity, unit, numbers, factor_override=None):
    line = table.units_line or table.header_line
    factor = factor_override if factor_override is not None else unit_factor(
        quantity, unit, table.source, line, table.names[j])
    out = np.empty(len(table.cells))
    for i, (row, no) in enumerate(zip(table.cells, table.lines)):
        if j >= len(row):
            raise InvalidParameter(f"{table.source}: line {no}: {len(row)} fields, the column "
                                   f"{table.names[j]!r} is field {j + 1}")
        out[i] = numbers.value(row[j], no, table.names[j])
    return out * factor, factor


def to_measurement(table, protocol=None, *, strain_unit=None, frequency_unit=None, strain_convention="engineering",
                   omega=None):
    """The :class:`~vep_exact.measurement.Measurement` of a table (see the module docstring).

    Examples
    --------
    >>> t = Table("f.csv", ["time", "strain (%)", "stress"], [None, None, "kPa"], 1,
    ...           [["0", "0", "1"], ["1", "5", "1"]], [3, 4])
    >>> m = to_measurement(t)
    >>> m.protocol, m["strain"].tolist(), m["stress"].tolist()
    ('creep', [0.0, 0.05], [1000.0, 1000.0])
    """
    src = table.source
    if strain_convention not in ("engineering", "tensor"):
        raise InvalidParameter(f"strain_convention={strain_convention!r} must be 'engineering' or 'tensor'")
    if strain_unit not in (None, "abs", "percent"):
        raise InvalidParameter(f"strain_unit={strain_unit!r} must be 'abs', 'percent' or None")
    if frequency_unit not in (None, "rad/s", "Hz"):
        raise InvalidParameter(f"frequency_unit={frequency_unit!r} must be 'rad/s', 'Hz' or None")
    if protocol is not None and protocol not in PROTOCOLS:
        raise InvalidParameter(f"protocol={protocol!r} must be one of {', '.join(PROTOCOLS)} or None")
    if not table.cells:
        raise InvalidParameter(f"{src}: line {table.header_line}: the table under this header has no data rows")
    cols, units = _assign(table)
    where = f"{src}: line {table.header_line}"
    if "tensor" in cols and strain_convention != "tensor" and not ({"strain", "amplitude"} & set(cols)):
        raise InvalidParameter(f"{where}: the column {table.names[cols['tensor']]!r} holds the tensor component "
                               f"epsilon_12; pass strain_convention='tensor' to read gamma = 2 epsilon_12")
    notes = list(table.notes)
    sweep_like = {"Gp", "Gpp"} <= set(cols)
    strain_q = "amplitude" if sweep_like else "strain"
    strain_col = None
    for q in ((strain_q, "strain", "amplitude", "tensor") if sweep_like else ("strain", "tensor")):
        if q in cols and (q != "tensor" or strain_convention == "tensor"):
            strain_col = cols[q]
            break
    numbers = Numbers(src, table.delimiter)
    data, how = {}, {}
    wanted = {"time": cols.get("time"), "strain": strain_col, "stress": cols.get("stress"), "rate": cols.get("rate"),
              "Gp": cols.get("Gp"), "Gpp": cols.get("Gpp"), "omega": cols.get("omega", cols.get("frequency"))}
    if protocol is not None:          # a given protocol: only its columns are read (others may hold anything)
        keep = set(PROTOCOLS[protocol]) | {"omega"} | ({"strain", "Gp", "Gpp"} if protocol == "sweep" else set())
        keep |= {"strain"} if protocol == "startup" else set()
        wanted = {q: j for q, j in wanted.items() if q in keep}
    for q, j in wanted.items():
        if j is None:
            continue
        uq = "frequency" if q == "omega" and "omega" not in cols else q
        override = None
        if q == "strain" and strain_unit is not None:
            override = 0.01 if strain_unit == "percent" else 1.0
        if q == "omega" and frequency_unit is not None:
            override = 2 * np.pi if frequency_unit == "Hz" else 1.0
        data[q], f = _column(table, j, uq, units[j], numbers, override)
        unit = units[j] or ("Hz" if uq == "frequency" else "")
        label = "gamma (strain amplitude)" if q == "strain" and sweep_like else q
        how[q] = (f"{table.names[j]!r}" + (f" [{unit}]" if unit else "") + f" as {label}"
                  + (f" (x {f:.12g})" if f != 1 else "")
                  + (" (unit given by the caller)" if override is not None else ""))
    present = set(data)
    order = {q: wanted[q] for q in data}
    if protocol is None:
        try:
            protocol, reason = detect_protocol(present, data, order, table.step, table.control)
        except InvalidParameter as exc:
            raise type(exc)(f"{where}: {exc} (columns: {', '.join(table.names)})") from None
        notes.append(f"protocol {protocol} detected: {reason}")
    else:
        notes.append(f"protocol {protocol} given by the caller")
    need = list(PROTOCOLS[protocol])
    if protocol == "startup" and "time" not in data and "strain" in data:
        need = ["strain", "stress", "rate"]
    if protocol == "sweep":
        need = ["strain", "Gp", "Gpp"]
    missing = [q for q in need if q not in data]
    if missing:
        label = {"strain": "strain amplitude" if protocol == "sweep" else "strain"}
        raise NoProtocol(f"{where}: a {protocol} data set needs the columns {', '.join(PROTOCOLS[protocol])}; "
                               f"the header names no {' or '.join(label.get(q, q) for q in missing)} column "
                               f"(columns: {', '.join(table.names)})")
    out = {}
    conditions = dict(table.conditions)
    if protocol == "sweep":
        out = {"gamma": data["strain"], "Gp": data["Gp"], "Gpp": data["Gpp"]}
        if "omega" in data:
            out["omega"] = data["omega"]
        elif omega is not None:
            conditions["omega"] = float(omega)
    else:
        for q in PROTOCOLS[protocol]:
            if q == "time" and "time" not in data:
                if np.any(data["rate"] == 0):
                    bad = int(np.flatnonzero(data["rate"] == 0)[0])
                    raise InvalidParameter(f"{src}: line {table.lines[bad]}: shear rate 0: the time of a "
                                           f"start-up cannot be read from its strain")
                out["time"] = data["strain"] / data["rate"]
                notes.append("start-up time computed as strain / rate")
            else:
                out[q] = data[q]
    if protocol in ("waveform", "stress_waveform"):
        if omega is not None:
            conditions["omega"] = float(omega)
        elif "omega" in data:
            w = data["omega"]
            if float(np.ptp(w)) > 1e-12 * float(np.max(np.abs(w))):
                raise InvalidParameter(f"{src}: line {table.lines[int(np.argmax(w != w[0]))]}: the pulsation "
                                       f"changes within a waveform")
            conditions["omega"] = float(w[0])
        if "omega" not in conditions:
            raise InvalidParameter(f"{src}: a {protocol} needs its pulsation: a '# omega = ...' comment, an "
                                   f"angular frequency column or omega=...")
    used = {wanted[q] for q in data if q in need or (q == "omega" and protocol in ("sweep", "waveform", "stress_waveform")
                                                      and omega is None)}
    ignored = [n for j, n in enumerate(table.names) if j not in used and n.strip()]
    if ignored:
        notes.append("columns not used: " + ", ".join(repr(n) for n in ignored))
    notes.append("read " + "; ".join(how[q] for q in data if wanted[q] in used))
    conv = ("the strain column is the tensor component epsilon_12, doubled to gamma = 2 epsilon_12"
            if strain_convention == "tensor" else
            "strain read as the engineering shear strain gamma (the model's scalar strain, = 2 epsilon_12)")
    if strain_convention == "tensor" and strain_col is not None:
        key = "gamma" if protocol == "sweep" else "strain"
        if key in out:
            out[key] = 2 * out[key]
    notes.append(conv)
    if protocol == "creep":
        spread = max(float(np.ptp(v)) for v in _per_test(out["stress"], _tests(out["time"])))
        if spread > 0:
            notes.append(f"the stress varies within a test by up to {spread:.3g} Pa (taken as measured)")
    if table.step:
        notes.insert(0, f"test {table.step!r}")
    return Measurement(protocol, out, conditions, src, np.asarray(table.lines, dtype=int), tuple(notes))
