"""Text of a data file: decoding, field splitting and numbers with a decimal point or a decimal comma.

Instrument exports come in several encodings (RheoCompass writes UTF-16 with a
byte-order mark, TRIOS and spreadsheets UTF-8 or Windows-1252) and, in many
locales, with a decimal comma.  This module turns the bytes of a file into
numbered lines and the fields of a line into floats, and every failure into
one :class:`~vep_exact.errors.InvalidParameter` naming the file and the line.

Decimal separator: a file uses one.  The first number written with a comma or
a point fixes it; a later number with the other one is an error ("mixed
decimal separators").  A decimal comma is only possible when the fields are not
separated by commas; a cell holding both a point and a comma (thousands
separators, ``1.234,5``) is refused rather than guessed.
"""

from __future__ import annotations

import math
import os
import re

from ..errors import InvalidParameter

__all__ = ["MAX_BYTES", "read_text", "split_fields", "Numbers", "is_number"]

#: the largest file read (bytes)
MAX_BYTES = 64 * 2**20

_NUMBER = re.compile(r"^[+-]?(\d+([.,]\d*)?|[.,]\d+)([eE][+-]?\d+)?$")
_SPECIAL = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "-infinity"}


def read_text(path):
    """(path as str, text) of a data file: UTF-16 with a byte-order mark, UTF-8, else Windows-1252.

    Examples
    --------
    >>> import os, tempfile
    >>> p = os.path.join(tempfile.mkdtemp(), "a.csv")
    >>> with open(p, "wb") as fh:
    ...     _ = fh.write("x\\n1\\n".encode("utf-16"))
    >>> read_text(p)[1]
    'x\\n1\\n'
    """
    p = os.fspath(path)
    try:
        with open(p, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise InvalidParameter(f"{p}: no such file") from None
    except IsADirectoryError:
        raise InvalidParameter(f"{p}: is a directory, not a data file") from None
    except OSError as exc:
        raise InvalidParameter(f"{p}: cannot be read ({exc.strerror})") from None
    if len(raw) > MAX_BYTES:
        raise InvalidParameter(f"{p}: larger than {MAX_BYTES // 2**20} MiB, the limit of a data file")
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        enc = "utf-16"
    elif len(raw) >= 4 and raw[1:2] == b"\0" and raw[3:4] == b"\0":
        enc = "utf-16-le"             # UTF-16 without its byte-order mark
    else:
        enc = None
    if enc:
        try:
            return p, raw.decode(enc)
        except UnicodeDecodeError as exc:
            raise InvalidParameter(f"{p}: not a {enc} text file ({exc.reason})") from None
    if b"\0" in raw:
        raise InvalidParameter(f"{p}: not a text file (it holds NUL bytes)")
    try:
        return p, raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        return p, raw.decode("cp1252", errors="replace")


def split_fields(line, delimiter):
    """The fields of a line: ``delimiter`` None splits at runs of blanks; fields are stripped.

    Examples
    --------
    >>> split_fields("1; 2 ;3", ";"), split_fields(" 1  2\\t3 ", None)
    (['1', '2', '3'], ['1', '2', '3'])
    """
    if delimiter is None:
        return line.split()
    return [f.strip() for f in line.split(delimiter)]


def is_number(text):
    """Whether a field reads as a number (a point or a comma as decimal separator, or nan/inf).

    Examples
    --------
    >>> is_number("1,5e3"), is_number("-.5"), is_number("Pa"), is_number("1.234,5")
    (True, True, False, False)
    """
    t = text.strip()
    return bool(_NUMBER.match(t)) or t.lower() in _SPECIAL


class Numbers:
    """Reads the numeric fields of one file, holding it to one decimal separator.

    Examples
    --------
    >>> n = Numbers("f.txt", delimiter="\\t")
    >>> n.value("1,5", 3, "stress"), n.value("2", 4, "stress")
    (1.5, 2.0)
    >>> n.value("2.5", 5, "stress")
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: f.txt: line 5: mixed decimal separators ('.' in '2.5', ',' on line 3)
    """

    def __init__(self, source, delimiter):
        self.source = source
        self.comma_allowed = delimiter != ","
        self.decimal = None          # "." or ","
        self.decimal_line = None

    def value(self, text, line, column):
        """The float of one field (finite), or InvalidParameter naming the line and the column."""
        t = text.strip()
        if not t:
            raise InvalidParameter(f"{self.source}: line {line}: empty cell in column {column!r}")
        if t.lower() in _SPECIAL:
            raise InvalidParameter(f"{self.source}: line {line}: column {column!r} is not finite ({t!r})")
        if not _NUMBER.match(t):
            if "," in t and "." in t and re.match(r"^[+-]?[\d.,]+([eE][+-]?\d+)?$", t):
                raise InvalidParameter(f"{self.source}: line {line}: {t!r} in column {column!r} holds both "
                                       f"a point and a comma (thousands separators are not read)")
            raise InvalidParameter(f"{self.source}: line {line}: {t!r} in column {column!r} is not a number")
        sep = "," if "," in t else "." if "." in t else None
        if sep == "," and not self.comma_allowed:
            raise InvalidParameter(f"{self.source}: line {line}: {t!r} in column {column!r}: a decimal comma "
                                   f"in a comma-separated file")
        if sep is not None:
            if self.decimal is None:
                self.decimal, self.decimal_line = sep, line
            elif sep != self.decimal:
                raise InvalidParameter(f"{self.source}: line {line}: mixed decimal separators ({sep!r} in "
                                       f"{t!r}, {self.decimal!r} on line {self.decimal_line})")
        x = float(t.replace(",", "."))
        if not math.isfinite(x):
            raise InvalidParameter(f"{self.source}: line {line}: column {column!r} is not finite ({t!r})")
        return x
