"""Output files: paths checked before any work starts, contents written atomically.

Every file the package writes (the command line's ``--out`` and ``--plot``, the paper's figures and
tables, the derivation document) goes through this module:

* :func:`check_output_file` refuses, before anything is computed, a path that cannot be written:
  an empty path, an existing directory, a missing parent directory (never created silently), a
  parent that is not a writable directory, a suffix that is not one of the formats asked for;
* :func:`check_output_dir` does the same for an output directory (an existing directory, or a new
  one whose parent exists);
* :func:`atomic_file` / :func:`atomic_path` write into a temporary file beside the target and
  rename it onto the target only when the writing has finished: an error, a full disk or Ctrl-C
  leaves the previous file (or no file), never a truncated one.

This module imports the standard library only.

>>> try:
...     check_output_file("", what="--out")
... except InvalidParameter as exc:
...     print(exc)
--out='' is empty: give a file name
"""

from __future__ import annotations

import contextlib
import os
import tempfile

from .errors import InvalidParameter

__all__ = ["FIGURE_FORMATS", "check_output_file", "check_output_dir", "check_formats", "make_output_dir",
           "atomic_file",
           "atomic_path", "write_text"]

#: figure formats the package writes (matplotlib's Agg, PDF and SVG backends)
FIGURE_FORMATS = ("png", "pdf", "svg")


def _suffix(path):
    return os.path.splitext(os.path.basename(path))[1].lstrip(".").lower()


def check_formats(formats, what="--format"):
    """The figure formats as a list of lower-case names, each one of :data:`FIGURE_FORMATS`."""
    out = []
    for f in formats:
        f = str(f).strip().lower().lstrip(".")
        if f not in FIGURE_FORMATS:
            raise InvalidParameter(f"{what}={f!r} must be one of {', '.join(FIGURE_FORMATS)}")
        out.append(f)
    if not out:
        raise InvalidParameter(f"{what} is empty: give one of {', '.join(FIGURE_FORMATS)}")
    return out


def _check_parent(path, what):
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.exists(parent):
        raise InvalidParameter(f"{what}={path!r}: the directory {parent!r} does not exist (create it first)")
    if not os.path.isdir(parent):
        raise InvalidParameter(f"{what}={path!r}: {parent!r} is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InvalidParameter(f"{what}={path!r}: the directory {parent!r} is not writable")


def check_output_file(path, *, suffixes=None, what="--out"):
    """Check that ``path`` can be written as a file of one of ``suffixes`` (e.g. ``("png", "pdf")``);
    return it as a string.  Raises :class:`InvalidParameter` with the rule broken.

    >>> try:
    ...     check_output_file("fig.bmp", suffixes=FIGURE_FORMATS, what="--plot")
    ... except InvalidParameter as exc:
    ...     print(exc)
    --plot='fig.bmp': the suffix must be .png, .pdf or .svg
    """
    path = os.fspath(path)
    if not path:
        raise InvalidParameter(f"{what}='' is empty: give a file name")
    if os.path.isdir(path):
        raise InvalidParameter(f"{what}={path!r} is a directory: give a file name")
    if suffixes is not None and _suffix(path) not in suffixes:
        allowed = [f".{s}" for s in suffixes]
        listed = allowed[0] if len(allowed) == 1 else ", ".join(allowed[:-1]) + " or " + allowed[-1]
        raise InvalidParameter(f"{what}={path!r}: the suffix must be {listed}")
    if os.path.exists(path) and not os.path.isfile(path):
        raise InvalidParameter(f"{what}={path!r} exists and is not a regular file")
    _check_parent(path, what)
    return path


def check_output_dir(path, what="--out"):
    """Check that ``path`` is a writable directory, or a new one whose parent exists (it is created by
    :func:`make_output_dir`, one level only); return it as a string."""
    path = os.fspath(path)
    if not path:
        raise InvalidParameter(f"{what}='' is empty: give a directory")
    if os.path.exists(path):
        if not os.path.isdir(path):
            raise InvalidParameter(f"{what}={path!r} exists and is not a directory: give a directory")
        if not os.access(path, os.W_OK | os.X_OK):
            raise InvalidParameter(f"{what}={path!r}: the directory is not writable")
        return path
    _check_parent(path, what)
    return path


def make_output_dir(path, what="--out"):
    """:func:`check_output_dir`, then create the directory if it does not exist (never its parents)."""
    check_output_dir(path, what)
    if not os.path.isdir(path):
        os.mkdir(path)
    return path


def _file_mode():
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path`` with the same suffix (so a writer that picks its format
    from the suffix still works); on success it is renamed onto ``path``, on any error or
    interruption it is removed."""
    path = os.fspath(path)
    d, base = os.path.split(os.path.abspath(path))
    stem, ext = os.path.splitext(base)
    fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=f".tmp{ext}", dir=d)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, _file_mode())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_file(path, mode="w", **open_kw):
    """Open a temporary file beside ``path`` for writing (``mode`` "w" or "wb"); rename it onto
    ``path`` once the block has finished and the data reached the disk, remove it on any error."""
    if mode not in ("w", "wb"):
        raise InvalidParameter(f"mode={mode!r} must be 'w' or 'wb'")
    if mode == "w":
        open_kw.setdefault("encoding", "utf-8")
    with atomic_path(path) as tmp:
        with open(tmp, mode, **open_kw) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())


def write_text(path, text):
    """Write ``text`` (UTF-8) to ``path`` atomically; return ``path``."""
    with atomic_file(path, "w", newline="") as fh:
        fh.write(text)
    return path
