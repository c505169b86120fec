"""Column names and units of measured data: which quantity a header names, and its factor to SI.

A header is matched case-insensitively, after removing a unit written in
brackets or parentheses (``Strain (%)``, ``Shear Stress [Pa]``) and folding
primes (``G′`` is ``G'``).  Each quantity has a list of names, the first
matching one wins when several columns name the same quantity (``Step time``
before ``Time`` before ``Run time``, as TRIOS writes all three).

Units (case matters where the prefix does: ``mPa`` is a millipascal and
``MPa`` a megapascal; ``mpa`` is refused as ambiguous):

================  =================================================================
quantity          units read (factor to SI)
================  =================================================================
strain            none, ``1``, ``-``, ``abs``, ``mm/mm`` (1); ``%`` (0.01)
stress, G', G''   ``Pa``, ``mPa``, ``kPa``, ``MPa``, ``GPa``, ``hPa``
time              ``s``, ``ms``, ``us``/``µs``, ``min``, ``h``
rate              ``1/s``, ``s^-1``, ``/s``, ``1/min``, ``1/ms``
omega             ``rad/s`` (default), ``mrad/s``, ``rad/min``, ``Hz``/``mHz``/``kHz`` (2 pi per cycle)
frequency         ``Hz`` (default), ``mHz``, ``kHz``, ``1/s``; ``rad/s``, ``mrad/s``
================  =================================================================
"""

from __future__ import annotations

import math
import re

from ..errors import InvalidParameter

__all__ = ["NAMES", "quantity_of", "split_unit", "unit_factor", "known_unit", "QUANTITY_UNITS"]

#: quantity -> names (normalised: lower case, single blanks, no unit), in order of preference
NAMES = {
    "time": ("step time", "time", "t", "interval time", "time (step)", "run time", "elapsed time"),
    "strain": ("strain", "shear strain", "gamma", "deformation", "shear deformation", "total strain"),
    "amplitude": ("oscillation strain", "oscillation strain (cmd)", "osc. strain", "strain amplitude",
                  "gamma0", "gamma_0", "gamma 0", "amplitude", "shear strain amplitude"),
    "tensor": ("epsilon_12", "epsilon 12", "epsilon12", "eps_12", "eps12", "eps 12", "e12", "tensor strain"),
    "stress": ("stress", "shear stress", "sigma", "tau", "oscillation stress"),
    "rate": ("shear rate", "rate", "strain rate", "gamma_dot", "gammadot", "gamma dot", "shear rate (step)"),
    "Gp": ("g'", "gp", "g prime", "gprime", "g_prime", "storage modulus", "storage", "g' storage modulus",
           "storage_modulus"),
    "Gpp": ("g''", "gpp", 'g"', "g double prime", "g_double_prime", "gdoubleprime", "loss modulus", "loss",
            "g'' loss modulus", "loss_modulus"),
    "omega": ("omega", "w", "angular frequency", "ang. frequency", "pulsation", "angular frequency (cmd)"),
    "frequency": ("frequency", "freq", "f", "oscillation frequency"),
}

_PA = {"Pa": 1.0, "mPa": 1e-3, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9, "hPa": 1e2, "pa": 1.0, "kpa": 1e3,
       "gpa": 1e9, "N/m^2": 1.0, "N/m2": 1.0}
_OMEGA = {"rad/s": 1.0, "mrad/s": 1e-3, "rad/min": 1 / 60, "Hz": 2 * math.pi, "hz": 2 * math.pi,
          "mHz": 2e-3 * math.pi, "kHz": 2e3 * math.pi, "1/s": 1.0, "s^-1": 1.0}
#: quantity -> {unit: factor to SI}; the unit "" is the default of the quantity
QUANTITY_UNITS = {
    "strain": {"": 1.0, "1": 1.0, "-": 1.0, "abs": 1.0, "mm/mm": 1.0, "%": 0.01},
    "stress": dict(_PA, **{"": 1.0}),
    "time": {"": 1.0, "s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0, "h": 3600.0},
    "rate": {"": 1.0, "1/s": 1.0, "s^-1": 1.0, "/s": 1.0, "1/min": 1 / 60, "1/ms": 1e3},
    "omega": dict(_OMEGA, **{"": 1.0}),
    "frequency": dict(_OMEGA, **{"": 2 * math.pi, "1/s": 2 * math.pi, "s^-1": 2 * math.pi}),
}
QUANTITY_UNITS["amplitude"] = QUANTITY_UNITS["tensor"] = QUANTITY_UNITS["strain"]
QUANTITY_UNITS["Gp"] = QUANTITY_UNITS["Gpp"] = QUANTITY_UNITS["stress"]

_UNIT_GROUP = re.compile(r"^(.*?)\s*[\[(]([^\[\]()]*)[\])]\s*$")


def _fold(text):
    t = text.replace("\u2032", "'").replace("\u2033", "''").replace("\u2019", "'").replace("\u00b4", "'")
    return " ".join(t.strip().split())


def _clean_unit(unit):
    u = _fold(unit).strip("[]() ")
    u = u.replace("\u00b7", "").replace("\u207b\u00b9", "^-1").replace("s-1", "s^-1").replace(" ", "")
    return "µs" if u == "\u03bcs" else u


def known_unit(unit):
    """Whether a text is a unit of some quantity (brackets and blanks ignored).

    Examples
    --------
    >>> known_unit("[kPa]"), known_unit("1"), known_unit("Torque")
    (True, True, False)
    """
    u = _clean_unit(unit)
    return u != "" and any(u in table for table in QUANTITY_UNITS.values()) or u.lower() in ("mpa",)


def split_unit(header):
    """(name, unit or None) of a header: a trailing bracket or parenthesis holding a unit is the unit.

    Examples
    --------
    >>> split_unit("Strain (%)"), split_unit("Shear Stress [kPa]"), split_unit("Strain (step)")
    (('Strain', '%'), ('Shear Stress', 'kPa'), ('Strain (step)', None))
    """
    h = _fold(header)
    m = _UNIT_GROUP.match(h)
    if m and m.group(1) and known_unit(m.group(2)):
        return m.group(1), _clean_unit(m.group(2))
    return h, None


def quantity_of(name):
    """(quantity, rank) a header name (unit removed) stands for, or None; rank 0 is the preferred name.

    Examples
    --------
    >>> quantity_of("Storage Modulus"), quantity_of("Step time"), quantity_of("Torque")
    (('Gp', 5), ('time', 0), None)
    """
    n = _fold(name).lower()
    for q, names in NAMES.items():
        if n in names:
            return q, names.index(n)
    return None


def unit_factor(quantity, unit, source, line, column):
    """Factor from ``unit`` to the SI unit of ``quantity``, or InvalidParameter naming the file and line.

    Examples
    --------
    >>> unit_factor("stress", "kPa", "f", 1, "Stress"), unit_factor("strain", "%", "f", 1, "Strain")
    (1000.0, 0.01)
    >>> unit_factor("stress", "psi", "f.csv", 2, "Stress")
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: f.csv: line 2: unknown unit 'psi' of column 'Stress' (stress: Pa, mPa, kPa, MPa, GPa, hPa, N/m^2)
    """
    u = _clean_unit(unit or "")
    table = QUANTITY_UNITS[quantity]
    if u in table:
        return table[u]
    if u.lower() == "mpa" and quantity in ("stress", "Gp", "Gpp"):
        raise InvalidParameter(f"{source}: line {line}: unit {unit!r} of column {column!r} is ambiguous "
                               f"(write MPa for megapascal or mPa for millipascal)")
    known = ", ".join(k for k in table if k and k not in ("pa", "kpa", "gpa", "hz", "N/m2", "sec", "µs"))
    raise InvalidParameter(f"{source}: line {line}: unknown unit {unit!r} of column {column!r} "
                           f"({_KIND.get(quantity, quantity)}: {known})")


_KIND = {"Gp": "modulus", "Gpp": "modulus", "amplitude": "strain", "tensor": "strain"}
