"""One measured data set of one rheometric protocol, in SI units and the model's strain convention.

Every reader (plain CSV, .laos files, instrument exports) returns a
:class:`Measurement`, and every fit takes them; this module owns the contract
between the two.  Columns are numpy float arrays of equal length, in SI units:
time in s, strain absolute (not percent), stress and moduli in Pa, rates in 1/s,
pulsations in rad/s.  Strain is the model's scalar strain, the engineering
shear strain gamma = 2 epsilon_12 that rheometers report (see the guide,
"Scalar strain and tensor component"); a reader that converts a tensor
component says so in the ``notes`` of the :class:`Measurement`.

========================  ==============================  =====================================================
protocol                  required columns                meaning
========================  ==============================  =====================================================
``sweep``                 gamma, Gp, Gpp [, omega]        amplitude sweep: strain amplitude, G', G''
                                                          (pulsation per point, or ``conditions["omega"]``)
``creep``                 time, strain, stress            creep from rest at constant stress; several stresses
                                                          in one data set are independent tests (one per value)
``recovery``              time, strain, stress            a piecewise-constant stress history from rest (the
                                                          stress column is the stress applied at each time,
                                                          0 after removal); a new test starts where time decreases
``startup``               time, stress, rate              start-up from rest at constant strain rate (one test
                                                          per rate)
``flow``                  rate, stress                    steady flow curve
``waveform``              time, strain, stress            strain-controlled oscillation in its periodic state
                                                          (``conditions["omega"]``, rad/s)
``stress_waveform``       time, stress, strain            stress-controlled oscillation in its periodic state
                                                          (``conditions["omega"]``, rad/s)
========================  ==============================  =====================================================
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import InvalidParameter

__all__ = ["PROTOCOLS", "OPTIONAL_COLUMNS", "Measurement"]

#: the columns each protocol requires
PROTOCOLS = {
    "sweep": ("gamma", "Gp", "Gpp"),
    "creep": ("time", "strain", "stress"),
    "recovery": ("time", "strain", "stress"),
    "startup": ("time", "stress", "rate"),
    "flow": ("rate", "stress"),
    "waveform": ("time", "strain", "stress"),
    "stress_waveform": ("time", "stress", "strain"),
}

#: columns a protocol may carry beyond the required ones
OPTIONAL_COLUMNS = {"sweep": ("omega",)}


@dataclass
class Measurement:
    """A data set of one protocol: named columns in SI units, the test conditions, where it came from.

    Attributes
    ----------
    protocol : str
        One of :data:`PROTOCOLS`.
    columns : dict of str to ndarray
        The protocol's required columns (and optional ones), float arrays of equal length.
    conditions : dict
        Test conditions that are not columns, e.g. ``{"omega": 6.283}`` (rad/s) for a waveform.
    source : str
        File name (or ``"<data>"``), for messages.
    lines : ndarray of int or None
        1-based line number of each row in the source, for messages.
    notes : tuple of str
        What the reader did: units converted, strain convention assumed, columns chosen.

    Examples
    --------
    >>> m = Measurement("flow", {"rate": [0.1, 1.0], "stress": [10.5, 15.0]})
    >>> len(m), m.columns["rate"].tolist()
    (2, [0.1, 1.0])
    >>> Measurement("creep", {"time": [0.0], "strain": [0.0]})
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: a creep data set needs the columns time, strain, stress (missing: stress)
    """

    protocol: str
    columns: dict
    conditions: dict = field(default_factory=dict)
    source: str = "<data>"
    lines: np.ndarray | None = field(default=None, repr=False)
    notes: tuple = ()

    def __post_init__(self):
        if self.protocol not in PROTOCOLS:
            raise InvalidParameter(f"protocol {self.protocol!r} must be one of {', '.join(PROTOCOLS)}")
        need = PROTOCOLS[self.protocol]
        missing = [c for c in need if c not in self.columns]
        if missing:
            raise InvalidParameter(f"a {self.protocol} data set needs the columns {', '.join(need)} "
                                   f"(missing: {', '.join(missing)})")
        allowed = set(need) | set(OPTIONAL_COLUMNS.get(self.protocol, ()))
        extra = sorted(set(self.columns) - allowed)
        if extra:
            raise InvalidParameter(f"a {self.protocol} data set has no column {extra[0]!r} "
                                   f"(columns: {', '.join(sorted(allowed))})")
        cols = {}
        for name, values in self.columns.items():
            a = np.asarray(values, dtype=float).ravel()
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise InvalidParameter(f"{self.source}: column {name} is not finite{self._at(bad[0])}")
            cols[name] = a
        sizes = {len(a) for a in cols.values()}
        if len(sizes) != 1:
            raise InvalidParameter(f"{self.source}: the columns of a {self.protocol} data set differ in length "
                                   f"({', '.join(f'{k}: {len(a)}' for k, a in cols.items())})")
        if not sizes.pop():
            raise InvalidParameter(f"{self.source}: the {self.protocol} data set has no rows")
        self.columns = cols
        if self.lines is not None:
            self.lines = np.asarray(self.lines, dtype=int)
        self.notes = tuple(self.notes)

    def _at(self, i):
        if self.lines is not None and i < len(self.lines):
            return f" at line {int(self.lines[i])}"
        return f" at row {int(i)}"

    def __len__(self):
        return len(next(iter(self.columns.values())))

    def __getitem__(self, name):
        return self.columns[name]
