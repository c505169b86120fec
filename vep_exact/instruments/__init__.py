"""Measured data files read into :class:`~vep_exact.measurement.Measurement` objects (SI units, gamma strain).

:func:`read_measurements` reads a file and returns its data sets, one
Measurement per table (a TRIOS step, a RheoCompass interval, a plain file).
The format is recognised from the content, not from the extension:

================  ===============================================================================
format            recognised by
================  ===============================================================================
``laos``          the library's ``.laos`` files (a first line ``omega=...;gamma=...;``), read by
                  :func:`vep_exact.waveform.read_laos`
``waveform_csv``  the library's waveform CSV (``# omega=`` comments, header ``t,strain,stress``),
                  read by :func:`vep_exact.waveform.read_waveform_csv`
``sweep``         the library's sweep files (header ``strain,G',G''[,omega (rad/s)]`` and no units
                  line, as written by :func:`vep_exact.sweepio.write_sweep`), read by
                  :func:`vep_exact.sweepio.read_sweep`
``trios``         TA Instruments TRIOS "Export to LIMS" text (``[step]`` sections,
                  ``vep_exact.instruments.trios``)
``rheocompass``   Anton Paar RheoCompass CSV export (``Interval data:`` blocks,
                  ``vep_exact.instruments.rheocompass``)
``plain``         any other text table (``vep_exact.instruments.plain``)
================  ===============================================================================

Plain CSV contract (what the command line promises): one header line naming
the columns, an optional units line right after it, ``#`` comments; columns

* creep and recovery: ``time,strain,stress`` (several stresses: several tests,
  a new test where time decreases), e.g. a units line ``s,%,kPa``;
* start-up: ``time,stress,rate`` or ``strain,stress,rate``;
* flow curve: ``rate,stress``;
* amplitude sweep: ``gamma,Gp,Gpp[,omega]``;
* waveform: ``time,strain,stress`` with ``# omega = ...`` (rad/s, or ``1 Hz``)
  or an omega column; stress waveform: ``time,stress,strain`` (the controlled
  signal first, or ``# control = stress``).

Names are matched case-insensitively with their common aliases (``shear
strain``, ``Strain (%)``, ``Stress (Pa)``, ``shear rate``, ``Storage
modulus``, ``Loss modulus``, ``Angular frequency``, ``Frequency`` (Hz),
``Oscillation strain``, ...; ``vep_exact.instruments.columns``), units
read from the header or the units line and converted to SI (percent strain,
mPa/kPa/MPa, ms/min/h, 1/s, mrad/s, Hz -> 2 pi rad/s).  The protocol is
given or detected (``vep_exact.instruments.table``); every Measurement's
notes say how it was decided, which columns were read in which unit, and that
the strain is the engineering shear strain gamma (``strain_convention="tensor"``
reads a tensor component epsilon_12 and doubles it).

Why readers of its own: the package index has no light reader of these
exports.  hermes-rheo reads TRIOS text and RheoCompass CSV but needs piblin,
pandas, scipy, matplotlib, openpyxl and mastercurves; aprheology (Anton Paar,
a relaxation GUI) needs pandas, statsmodels and PySimpleGUI; HPRheoPlot
(TA Instruments, plotting) needs pandas, scikit-learn and seaborn; tadatakit
reads the TRIOS JSON export, not the LIMS text.  The layouts followed are
those their readers and documentation describe (listed in the module
docstrings of ``vep_exact.instruments.trios`` and
``vep_exact.instruments.rheocompass``); no code of theirs is used.

A malformed file raises one :class:`~vep_exact.errors.InvalidParameter`
naming the file, the line and the problem.

Examples
--------
>>> import os, tempfile
>>> path = os.path.join(tempfile.mkdtemp(), "creep.csv")
>>> with open(path, "w") as fh:
...     _ = fh.write("time,strain,stress\\ns,%,kPa\\n0,0,0.002\\n1,25,0.002\\n")
>>> [m] = read_measurements(path)
>>> m.protocol, m["strain"].tolist(), m["stress"].tolist()
('creep', [0.0, 0.25], [2.0, 2.0])
"""

from __future__ import annotations

import os
import re

from ..errors import InvalidParameter
from ..measurement import PROTOCOLS, Measurement
from .plain import read_plain_text
from .rheocompass import is_rheocompass, read_rheocompass_text
from .table import NoProtocol, Table, to_measurement
from .text import is_number, read_text
from .trios import is_trios, read_trios_text

__all__ = ["FORMATS", "read_measurements", "read_measurements_text", "detect_format", "Table"]

#: the formats read, in the order they are recognised
FORMATS = ("laos", "waveform_csv", "sweep", "trios", "rheocompass", "plain")

_SWEEP_HEADER = re.compile(r"^strain( \(%\))?,G',G''(,omega \(rad/s\))?$")
_GAMMA_NOTE = "strain read as the engineering shear strain gamma (the model's scalar strain, = 2 epsilon_12)"


def detect_format(text):
    """The format of a file's text (one of :data:`FORMATS`), from its content.

    Examples
    --------
    >>> detect_format("omega=1;gamma=2;yield=heaviside;\\ntime\\tgamma\\tsigma\\n0\\t0\\t0\\n")
    'laos'
    >>> detect_format("[step]\\nStep name\\tCreep\\n"), detect_format("rate,stress\\n1,2\\n")
    ('trios', 'plain')
    """
    body = [ln.strip() for ln in text.splitlines() if ln.strip()]
    if body and "omega=" in body[0] and "gamma=" in body[0] and ";" in body[0]:
        return "laos"
    data = [ln for ln in body if not ln.startswith("#")]
    if data and data[0] == "t,strain,stress" and any(ln.startswith("# omega=") for ln in body):
        return "waveform_csv"
    if len(data) > 1 and _SWEEP_HEADER.match(data[0]) and all(is_number(f) for f in data[1].split(",")):
        return "sweep"                # as write_sweep writes it: no units line (a plain table may carry one)
    if is_trios(text):
        return "trios"
    if is_rheocompass(text):
        return "rheocompass"
    return "plain"


def _options(strain_unit, frequency_unit, strain_convention, omega):
    return {"strain_unit": strain_unit, "frequency_unit": frequency_unit, "strain_convention": strain_convention,
            "omega": omega}


def _native_notes(fmt, strain_convention):
    notes = [f"the library's own {fmt} file", "protocol from the format"]
    if strain_convention == "tensor":
        notes.append("the strain column is the tensor component epsilon_12, doubled to gamma = 2 epsilon_12")
    else:
        notes.append(_GAMMA_NOTE)
    return notes


def _check_native(protocol, allowed, p, fmt):
    if protocol is not None and protocol not in allowed:
        raise InvalidParameter(f"{p}: a {fmt} file holds a {' or '.join(allowed)} data set, not {protocol}")


def _native(fmt, p, protocol, strain_convention, text=None):
    from ..sweepio import read_sweep, read_sweep_text
    from ..waveform import read_laos, read_waveform_csv

    k = 2.0 if strain_convention == "tensor" else 1.0
    if fmt == "sweep":
        _check_native(protocol, ("sweep",), p, fmt)
        sw = read_sweep(p) if text is None else read_sweep_text(text, source=p)
        cols = {"gamma": k * sw.gamma, "Gp": sw.Gp, "Gpp": sw.Gpp}
        if sw.omega is not None:
            cols["omega"] = sw.omega
        return [Measurement("sweep", cols, {}, p, sw.lines, _native_notes(fmt, strain_convention))]
    if text is not None:
        raise InvalidParameter(f"{p}: a {fmt} file is read from its path (read_measurements)")
    _check_native(protocol, ("waveform",), p, fmt)
    if fmt == "laos":
        params, t, strain, stress = read_laos(p)
        conditions = {k_: v for k_, v in params.items() if isinstance(v, float)}
    else:
        meta, t, strain, stress = read_waveform_csv(p)
        conditions = {}
        for key, value in meta.items():
            try:
                conditions[key] = float(value)
            except ValueError:
                pass
        if "omega" not in conditions:
            raise InvalidParameter(f"{p}: the waveform file has no '# omega=' line")
    return [Measurement("waveform", {"time": t, "strain": k * strain, "stress": stress}, conditions, p, None,
                        _native_notes(fmt, strain_convention))]


def _tables(fmt, text, source):
    if fmt == "trios":
        return read_trios_text(text, source)
    if fmt == "rheocompass":
        return read_rheocompass_text(text, source)
    return [read_plain_text(text, source)]


def _measurements(fmt, text, source, protocol, opts):
    tables = _tables(fmt, text, source)
    if len(tables) == 1:
        return [to_measurement(tables[0], protocol, **opts)]
    out, skipped, first_error = [], [], None
    for t in tables:
        try:
            out.append(to_measurement(t, protocol, **opts))
        except NoProtocol as exc:
            # a step that is not a test of the model (a conditioning step, a temperature ramp) is skipped
            skipped.append(f"{t.step!r} (line {t.header_line})")
            first_error = first_error or exc
    if not out:
        raise first_error
    if skipped:
        for m in out:
            m.notes = m.notes + (f"tables not read (no {protocol or 'known'} protocol in their columns): "
                                 + ", ".join(skipped),)
    return out


def read_measurements(path, protocol=None, *, strain_unit=None, frequency_unit=None, strain_convention="engineering",
                      omega=None, format=None):
    """The data sets of a measured data file, as a list of Measurements (see the module docstring).

    Parameters
    ----------
    path : str or path-like
        The file (plain text, TRIOS LIMS export, RheoCompass CSV, a library ``.laos``/sweep/waveform file).
    protocol : str, optional
        One of :data:`vep_exact.measurement.PROTOCOLS`; checked against the columns.  Default: detected.
    strain_unit : {"abs", "percent", None}
        Unit of the strain column, overriding the header (None: from the header or units line).
    frequency_unit : {"rad/s", "Hz", None}
        Unit of the frequency column, overriding the header.
    strain_convention : {"engineering", "tensor"}
        "tensor": the strain column holds epsilon_12 and is doubled to gamma (stated in the notes).
    omega : float, optional
        Pulsation (rad/s) of a waveform or of a sweep without a frequency column.
    format : str, optional
        One of :data:`FORMATS`, to skip the detection.

    Returns
    -------
    list of Measurement

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "flow.txt")
    >>> with open(path, "w") as fh:
    ...     _ = fh.write("Shear rate (1/s)\\tShear stress (mPa)\\n1\\t2500\\n10\\t4000\\n")
    >>> [m] = read_measurements(path)
    >>> m.protocol, m["stress"].tolist(), m.notes[0]
    ('flow', [2.5, 4.0], 'protocol flow detected: shear rate and stress')
    """
    p, text = read_text(path)
    return _read(text, p, protocol, format, _options(strain_unit, frequency_unit, strain_convention, omega), path)


def read_measurements_text(text, protocol=None, *, source="<text>", strain_unit=None, frequency_unit=None,
                           strain_convention="engineering", omega=None, format=None):
    """The data sets of a text (as :func:`read_measurements`; ``.laos`` and waveform files need a path).

    Examples
    --------
    >>> [m] = read_measurements_text("gamma,Gp,Gpp\\n0.01,100,5\\n0.1,60,20\\n", omega=6.0)
    >>> m.protocol, m["Gp"].tolist(), m.conditions
    ('sweep', [100.0, 60.0], {'omega': 6.0})
    """
    return _read(str(text), source, protocol, format, _options(strain_unit, frequency_unit, strain_convention, omega),
                 None)


def _read(text, source, protocol, fmt, opts, path):
    if protocol is not None and protocol not in PROTOCOLS:
        raise InvalidParameter(f"protocol={protocol!r} must be one of {', '.join(PROTOCOLS)} or None")
    if fmt is None:
        fmt = detect_format(text)
    elif fmt not in FORMATS:
        raise InvalidParameter(f"format={fmt!r} must be one of {', '.join(FORMATS)}")
    if not text.strip():
        raise InvalidParameter(f"{source}: empty file")
    if fmt in ("laos", "waveform_csv", "sweep"):
        if opts["strain_unit"] is not None or opts["frequency_unit"] is not None:
            raise InvalidParameter(f"{source}: a {fmt} file of the library has fixed units "
                                   f"(strain_unit and frequency_unit do not apply)")
        out = _native(fmt, os.fspath(path) if path is not None else source, protocol, opts["strain_convention"],
                      None if path is not None else text)
        if opts["omega"] is not None:
            for m in out:
                m.conditions["omega"] = float(opts["omega"])
        return out
    return _measurements(fmt, text, source, protocol, opts)

