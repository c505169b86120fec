"""Progress bars on standard error for long sweeps (tqdm, an optional extra ``vep_exact[progress]``).

``progress`` arguments of the API and the CLI options ``--progress`` / ``--no-progress`` take

* ``None`` (default, "auto"): a bar when standard error is a terminal and tqdm is installed, shown
  only once the work has run for :data:`DELAY` seconds (short work shows nothing);
* ``True``: always a bar on standard error (tqdm must be installed: a clear error otherwise);
* ``False``: never.

The bar goes to standard error only: standard output (tables, CSV, JSON) is never touched.
tqdm is imported on first use, never by ``import vep_exact``.
"""

from __future__ import annotations

import sys

from .errors import InvalidParameter

__all__ = ["progress_bar", "DELAY"]

#: seconds of work before an automatic bar appears
DELAY = 2.0


class _NoBar:
    def update(self, n=1):
        pass

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def _tqdm():
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm


def progress_bar(total, desc, progress=None, unit="amplitude"):
    """A bar of ``total`` steps on standard error, or an object that does nothing (same methods).

    Examples
    --------
    >>> bar = progress_bar(10, "demo", progress=False)   # never a bar: an object with the same methods
    >>> bar.update(3), bar.close()
    (None, None)
    >>> progress_bar(10, "demo", progress="yes")
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: progress='yes' must be True, False or None (automatic)
    """
    if progress is not None and not isinstance(progress, bool):
        raise InvalidParameter(f"progress={progress!r} must be True, False or None (automatic)")
    if progress is False:
        return _NoBar()
    stream = sys.stderr
    if progress is None:
        try:
            tty = stream.isatty()
        except (AttributeError, ValueError):
            tty = False
        if not tty:
            return _NoBar()
    tqdm = _tqdm()
    if tqdm is None:
        if progress:
            raise InvalidParameter("progress=True needs tqdm: pip install 'vep_exact[progress]'")
        return _NoBar()
    return tqdm(total=total, desc=desc, unit=unit, file=stream, delay=0.0 if progress else DELAY,
                dynamic_ncols=True, leave=bool(progress))   # forced: the last state stays on stderr
