"""Measured data sets of any protocol with model predictions overlaid: one panel per data set (matplotlib, lazily).

What each panel shows (the observed column of :mod:`vep_exact.measurement` against its independent one):

===================  ===========================  ====================
protocol             x                            y
===================  ===========================  ====================
``sweep``            strain amplitude (log)       G', G'' (Pa, log)
``creep``            time (s)                     strain
``recovery``         time (s)                     strain
``startup``          time (s)                     stress (Pa)
``flow``             shear rate (1/s, log)        stress (Pa, log)
``waveform``         time (s)                     stress (Pa)
``stress_waveform``  time (s)                     strain
===================  ===========================  ====================

A model is anything with a ``predict(measurement)`` method (a fit result) or a callable
``f(measurement)``; it returns the model's values of the observed column at the rows
(for a sweep: G' and G'' as a pair, or an array of shape (2, m)).  Every candidate is drawn,
one colour each, so a comparison shows the losers as well as the winner.
"""

from __future__ import annotations

import numpy as np

__all__ = ["plot_measurements", "observed"]

#: (x column, observed column(s), x label, y label, log axes) of each protocol
_LAYOUT = {
    "sweep": ("gamma", ("Gp", "Gpp"), "strain amplitude gamma", "moduli (Pa)", True),
    "creep": ("time", ("strain",), "time (s)", "strain", False),
    "recovery": ("time", ("strain",), "time (s)", "strain", False),
    "startup": ("time", ("stress",), "time (s)", "stress (Pa)", False),
    "flow": ("rate", ("stress",), "shear rate (1/s)", "stress (Pa)", True),
    "waveform": ("time", ("stress",), "time (s)", "stress (Pa)", False),
    "stress_waveform": ("time", ("strain",), "time (s)", "strain", False),
}


def observed(measurement):
    """(x, [observed columns], labels of the columns) of a data set, as plotted.

    Examples
    --------
    >>> from vep_exact.measurement import Measurement
    >>> x, ys, names = observed(Measurement("flow", {"rate": [0.1, 1.0], "stress": [10.5, 15.0]}))
    >>> x.tolist(), [y.tolist() for y in ys], names
    ([0.1, 1.0], [[10.5, 15.0]], ('stress',))
    """
    xname, ynames, _, _, _ = _LAYOUT[measurement.protocol]
    return measurement.columns[xname], [measurement.columns[k] for k in ynames], ynames


def _groups(measurement):
    """Index arrays of the tests in a data set: one per stress (creep), per rate (startup), per run of
    increasing time (recovery); the whole set otherwise."""
    p, c = measurement.protocol, measurement.columns
    n = len(measurement)
    if p == "creep":
        return [np.flatnonzero(c["stress"] == s) for s in dict.fromkeys(c["stress"].tolist())]
    if p == "startup":
        return [np.flatnonzero(c["rate"] == r) for r in dict.fromkeys(c["rate"].tolist())]
    if p == "recovery":
        cuts = np.flatnonzero(np.diff(c["time"]) < 0) + 1
        return np.split(np.arange(n), cuts)
    return [np.arange(n)]


def _predict(model, measurement):
    f = model.predict if hasattr(model, "predict") else model
    y = f(measurement)
    if measurement.protocol == "sweep":
        gp, gpp = y
        return [np.asarray(gp, dtype=float), np.asarray(gpp, dtype=float)]
    return [np.asarray(y, dtype=float).ravel()]


def _label(model, i):
    for attr in ("label", "yield_kind", "kind"):
        v = getattr(model, attr, None)
        if isinstance(v, str):
            return v
    return f"model {i + 1}"


def plot_measurements(measurements, models=(), *, labels=None, path=None, ncols=None):
    """One panel per data set: the data as markers and every model's prediction as a line; saved to ``path``.

    Parameters
    ----------
    measurements : Measurement or list of Measurement
    models : a model or a list of models
        Each a fit result (``predict(measurement)``) or a callable ``f(measurement)``.
    labels : list of str, optional
        Legend names of the models (default: their yield function, else "model 1", ...).
    path : str, optional
        .png, .pdf or .svg file (written atomically).
    ncols : int, optional
        Panels per row (default: up to 3).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.shear import flow_curve
    >>> from vep_exact.measurement import Measurement
    >>> mat = Material(100.0, 2.0, Heaviside(0.1))
    >>> rates = np.geomspace(0.1, 100, 8)
    >>> data = Measurement("flow", {"rate": rates, "stress": flow_curve(mat, rates)})
    >>> fig = plot_measurements(data, lambda m: flow_curve(mat, m["rate"]), labels=["heaviside"])
    >>> [line.get_label() for line in fig.axes[0].get_lines()]
    ['stress data', 'heaviside']
    """
    from ..errors import InvalidParameter
    from ..measurement import Measurement
    from ..plotting import COLOURS, new_figure, save_figure_file

    if isinstance(measurements, Measurement):
        measurements = [measurements]
    measurements = list(measurements)
    if not measurements or not all(isinstance(m, Measurement) for m in measurements):
        raise InvalidParameter("plot_measurements takes one Measurement or a non-empty list of them")
    if callable(models) or hasattr(models, "predict"):
        models = [models]
    models = list(models)
    if labels is not None and len(labels) != len(models):
        raise InvalidParameter(f"{len(labels)} labels for {len(models)} models")
    names = list(labels) if labels is not None else [_label(m, i) for i, m in enumerate(models)]
    k = len(measurements)
    ncols = min(k, 3) if ncols is None else int(ncols)
    nrows = -(-k // ncols)
    fig, axes = new_figure(nrows, ncols, figsize=(4.6 * ncols, 3.6 * nrows))
    flat = list(np.ravel(axes))
    for ax in flat[k:]:
        ax.set_visible(False)
    markers = ("o", "^", "s", "D")
    for ax, m in zip(flat, measurements):
        xname, ynames, xlabel, ylabel, log = _LAYOUT[m.protocol]
        x, ys, _ = observed(m)
        groups = _groups(m)
        predictions = [_predict(model, m) for model in models]
        for j, (y, yname) in enumerate(zip(ys, ynames)):
            for g_i, idx in enumerate(groups):
                ax.plot(x[idx], y[idx], markers[j % len(markers)], mfc="none", ms=4, color="0.35",
                        label=f"{yname} data" if g_i == 0 else None)
            for i, pred in enumerate(predictions):
                style = "-" if j == 0 else "--"
                for g_i, idx in enumerate(groups):
                    order = idx[np.argsort(x[idx], kind="stable")]
                    ax.plot(x[order], pred[j][order], style, color=COLOURS[i % len(COLOURS)],
                            label=names[i] if (j == 0 and g_i == 0) else None)
        if log:
            ax.set_xscale("log")
            if all(np.all(y > 0) for y in ys):
                ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(f"{m.protocol}: {m.source}", fontsize="small")
        ax.legend(fontsize="x-small")
    if path is not None:
        save_figure_file(fig, path)
    return fig
