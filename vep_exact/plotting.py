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

__all__ = ["require_matplotlib", "new_figure", "save_figure", "write_csv", "MODEL_STYLE", "COLOURS",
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
    """Line properties of a drawn asymptote (thin, grey, behind the curves)."""
    return dict(color="0.55", lw=0.9, ls="-.", zorder=1)


def require_matplotlib():
    """Import matplotlib (raising InvalidParameter with an install hint if missing); return the module."""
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

    PNG goes through Agg (``dpi`` dots per inch); PDF is vector output.
    """
    paths = []
    for fmt in formats:
        fmt = fmt.lower().lstrip(".")
        if fmt not in ("png", "pdf", "svg"):
            raise InvalidParameter(f"format={fmt!r} must be png, pdf or svg")
        path = os.path.join(out_dir, f"{stem}.{fmt}")
        kw = {"dpi": dpi} if fmt == "png" else {}
        if fmt == "pdf":
            kw["metadata"] = {"CreationDate": None}   # reproducible bytes
        fig.savefig(path, format=fmt, bbox_inches="tight", pad_inches=0.05, **kw)
        paths.append(path)
    return paths


def write_csv(path, columns, rows):
    """Write ``rows`` (dicts) to ``path``; floats are written with repr (shortest round trip,
    :func:`vep_exact.formatting.format_number`)."""
    from .formatting import format_number

    with open(path, "w", newline="") as fh:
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
