"""Shared matplotlib helpers for the paper figures (matplotlib imported lazily, Agg only).

The figures are built on :class:`matplotlib.figure.Figure` objects directly,
without ``pyplot``: no global backend is selected or changed, no window opens,
and the helpers work in a headless process (the rendering is Agg for PNG and
matplotlib's own PDF backend for PDF).  Importing this module does not import
matplotlib; the first call of :func:`new_figure` does.

Conventions of every figure: one colour per curve family, one line style per
model (:data:`MODEL_STYLE`), thin grey lines for drawn asymptotes, axis labels
with their units, and a constrained layout plus ``bbox_inches="tight"`` so
that no label is cut off.
"""

from __future__ import annotations

import csv
import os

from .errors import InvalidParameter
from .outputs import atomic_file, check_formats

__all__ = ["require_matplotlib", "new_figure", "save_figure", "save_figure_file", "write_csv", "lissajous_figure", "MODEL_STYLE", "COLOURS",
           "asymptote_style"]

#: line style of each oscillation model (paper's suggestion in the source comments of Figs. 9-11:
#: dots = abrupt elasto-plastic, dashes = abrupt visco-elasto-plastic, solid = smooth visco-elasto-plastic)
MODEL_STYLE = {
    "abrupt_ep": dict(ls=":", lw=2.0),
    "abrupt_vep": dict(ls="--", lw=1.6),
    "smooth_vep": dict(ls="-", lw=1.4),
}

#: a colour-blind-safe cycle (Okabe-Ito)
COLOURS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"]


def asymptote_style():
    """Line properties of a drawn asymptote (thin, grey, behind the curves).

    Examples
    --------
    >>> asymptote_style()["ls"]
    '-.'
    """
    return dict(color="0.55", lw=0.9, ls="-.", zorder=1)


def require_matplotlib():
    """Import matplotlib (raising InvalidParameter with an install hint if missing); return the module.

    Examples
    --------
    >>> require_matplotlib().__name__
    'matplotlib'
    """
    try:
        import matplotlib
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise InvalidParameter("the figures need matplotlib (pip install 'vep_exact[plot]')") from exc
    return matplotlib


def new_figure(nrows=1, ncols=1, *, figsize=(6.4, 4.8), **subplot_kw):
    """A constrained-layout Figure (no pyplot) and its axes array (always 2-d).

    >>> fig, axes = new_figure(1, 2, figsize=(6, 3))
    >>> axes.shape
    (1, 2)
    """
    require_matplotlib()
    import numpy as np
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, **subplot_kw)
    return fig, np.asarray(axes)


def save_figure(fig, out_dir, stem, formats=("png", "pdf"), dpi=150):
    """Write ``fig`` as ``out_dir/stem.<fmt>`` for each format; return the paths written.

    PNG goes through Agg (``dpi`` dots per inch); PDF is vector output.  The formats are checked
    before the first file is written, and each file is written atomically
    (:func:`vep_exact.outputs.atomic_file`): an interruption leaves no truncated figure.

    Examples
    --------
    >>> import os
    >>> import tempfile
    >>> fig, axes = new_figure()
    >>> paths = save_figure(fig, tempfile.mkdtemp(), "empty", formats=("png", "svg"), dpi=50)
    >>> [os.path.basename(p) for p in paths]
    ['empty.png', 'empty.svg']
    """
    formats = check_formats(formats, "format")
    paths = []
    for fmt in formats:
        path = os.path.join(out_dir, f"{stem}.{fmt}")
        save_figure_file(fig, path, fmt, dpi=dpi)
        paths.append(path)
    return paths


def save_figure_file(fig, path, fmt=None, dpi=150):
    """Write ``fig`` to the file ``path`` atomically, in ``fmt`` (default: the suffix of ``path``).

    Examples
    --------
    >>> import os
    >>> import tempfile
    >>> fig, axes = new_figure()
    >>> path = save_figure_file(fig, os.path.join(tempfile.mkdtemp(), "empty.pdf"))
    >>> open(path, "rb").read(5)
    b'%PDF-'
    """
    fmt = check_formats([fmt if fmt is not None else os.path.splitext(path)[1]], "format")[0]
    kw = {"dpi": dpi} if fmt == "png" else {}
    if fmt == "pdf":
        kw["metadata"] = {"CreationDate": None}   # reproducible bytes
    with atomic_file(path, "wb") as fh:
        fig.savefig(fh, format=fmt, bbox_inches="tight", pad_inches=0.05, **kw)
    return path


def write_csv(path, columns, rows, units=None):
    """Write ``rows`` (dicts) to ``path`` atomically; floats are written with repr (shortest round
    trip, :func:`vep_exact.formatting.format_number`).  ``units`` ({column: unit}) adds a first
    comment line ``# units: column=unit,...`` (:func:`vep_exact.formatting.units_comment`).

    Examples
    --------
    >>> import os
    >>> import tempfile
    >>> path = write_csv(os.path.join(tempfile.mkdtemp(), "t.csv"), ["t", "x"], [{"t": 0.1, "x": 2}],
    ...                  units={"t": "s", "x": "1"})
    >>> print(open(path).read(), end="")
    # units: t=s,x=1
    t,x
    0.1,2
    """
    from .formatting import format_number, units_comment

    with atomic_file(path, "w", newline="") as fh:
        if units:
            fh.write(units_comment(columns, units))
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            out = []
            for c in columns:
                v = r.get(c, "")
                if isinstance(v, float):
                    v = format_number(v, None)
                out.append(v)
            w.writerow(out)
    return path


def lissajous_figure(strain, rate, stress, title=None):
    """The elastic (stress against strain) and viscous (stress against strain rate) Lissajous-Bowditch
    curves of one period, closed, on a new Figure with ``title`` above both panels.

    Examples
    --------
    >>> fig = lissajous_figure([0, 1, 0, -1], [1, 0, -1, 0], [0.5, 1, -0.5, -1], title="four points")
    >>> len(fig.axes)
    2
    """
    import numpy as np

    e, r, s = (np.asarray(v, dtype=float) for v in (strain, rate, stress))
    fig, axes = new_figure(1, 2, figsize=(9, 4))
    ax = axes[0]
    ax[0].plot(np.append(e, e[0]), np.append(s, s[0]), color=COLOURS[0])
    ax[0].set_xlabel("strain (dimensionless)")
    ax[0].set_ylabel("stress (Pa)")
    ax[0].set_title("elastic")
    ax[1].plot(np.append(r, r[0]), np.append(s, s[0]), color=COLOURS[1])
    ax[1].set_xlabel("strain rate (1/s)")
    ax[1].set_ylabel("stress (Pa)")
    ax[1].set_title("viscous")
    if title:
        fig.suptitle(title)
    return fig
