"""Log-log plot of a sweep fit: the data and the fitted G', G'' (matplotlib, imported when called)."""

from __future__ import annotations

import numpy as np

from ..errors import VepError
from .model import model_moduli

__all__ = ["plot_fit", "plot_fits", "plot_comparison"]


def plot_fit(result, path=None, ax=None):
    """Log-log plot of G', G'' data and fitted curves; save to ``path`` if given. Returns the figure.

    Without ``ax`` the plot is a new :class:`matplotlib.figure.Figure` (no pyplot, no global backend
    change: :func:`vep_exact.plotting.new_figure`).

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact import fit_sweep
    >>> from vep_exact.fitting import model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 20)
    >>> fig = plot_fit(fit_sweep(g, *model_moduli("heaviside", 1.7e3, 30.0, 0.045, g)))
    >>> [line.get_label() for line in fig.axes[0].get_lines()]
    ["G' data", "G'' data", "G' fit", "G'' fit"]
    """
    if ax is None:
        from ..plotting import new_figure

        fig, axes = new_figure(figsize=(6, 4.5))
        ax = axes[0, 0]
    else:
        fig = ax.figure
    g = result.gamma
    ax.loglog(g, result.Gp, "o", mfc="none", label="G' data")
    ax.loglog(g, result.Gpp, "^", mfc="none", label="G'' data")
    gg = np.geomspace(g.min(), g.max(), 200)
    p = result.params
    shape = {k: v for k, v in p.items() if k not in ("mu", "eta", "U_Y")}
    try:
        om = float(np.median(result.omega))
        gp, gpp = model_moduli(result.yield_kind, p["mu"], p["eta"], p["U_Y"], gg, om, **shape)
    except (VepError, ArithmeticError):  # the model fails between the data: the curves at the data points
        gg, gp, gpp = g, result.Gp_fit, result.Gpp_fit
    ax.loglog(gg, gp, "-", label="G' fit")
    ax.loglog(gg, gpp, "--", label="G'' fit")
    ax.set_xlabel("strain amplitude gamma")
    ax.set_ylabel("moduli (Pa)")
    ax.set_title(f"{result.yield_kind}: mu={p['mu']:.3g} Pa, eta={p['eta']:.3g} Pa s, U_Y={p['U_Y']:.3g}")
    ax.legend()
    if path is not None:
        fig.savefig(path, dpi=120, bbox_inches="tight")
    return fig


def _model_curves(result, gg):
    p = result.params
    shape = {k: v for k, v in p.items() if k not in ("mu", "eta", "U_Y")}
    try:
        om = float(np.median(result.omega))
        model = getattr(getattr(result, "problem", None), "model", None)  # a user formula's unit moduli
        gp, gpp = model_moduli(result.yield_kind, p["mu"], p["eta"], p["U_Y"], gg, om, model=model, **shape)
        return gg, gp, gpp
    except (VepError, ArithmeticError):  # the model fails between the data: the curves at the data points
        return result.gamma, result.Gp_fit, result.Gpp_fit


def plot_fits(results, path=None):
    """Log-log plot of the data of a sweep and the fitted G', G'' of every candidate in ``results``
    (fits of one sweep, best first: :func:`vep_exact.fitting.compare_yield_functions`), one colour per
    candidate, G' solid and G'' dashed; saved to ``path`` (atomically) if given.  Returns the figure."""
    from ..plotting import COLOURS, new_figure, save_figure_file

    results = list(results)
    fig, axes = new_figure(figsize=(6.4, 4.8))
    ax = axes[0, 0]
    best = results[0]
    g = best.gamma
    ax.loglog(g, best.Gp, "o", mfc="none", color="0.2", label="G' data")
    ax.loglog(g, best.Gpp, "^", mfc="none", color="0.5", label="G'' data")
    gg = np.geomspace(g.min(), g.max(), 200)
    for i, r in enumerate(results):
        x, gp, gpp = _model_curves(r, gg)
        c = COLOURS[i % len(COLOURS)]
        ax.loglog(x, gp, "-", color=c, label=f"{r.yield_kind} (rss {r.rss:.3g})")
        ax.loglog(x, gpp, "--", color=c)
    ax.set_xlabel("strain amplitude gamma")
    ax.set_ylabel("moduli (Pa)")
    ax.set_title(f"{len(results)} candidate yield functions (G' solid, G'' dashed); best: {best.yield_kind}")
    ax.legend(fontsize="small")
    if path is not None:
        save_figure_file(fig, path)
    return fig


def plot_comparison(comparison, path=None):
    """Every candidate of a model comparison overlaid on the data of a sweep (not only the winner).

    ``comparison``: a :class:`~.compare.Comparison` (:func:`~.compare.compare_models`).  One colour per
    candidate, G' solid and G'' dashed, labelled with its name, AIC and cross-validation score, best by AIC first; a
    failed candidate is named in the title.  Saved to ``path`` (atomically) if given.  Returns the figure.

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.fitting import compare_models, model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 12)
    >>> c = compare_models((g, *model_moduli("sin2", 1.7e3, 30.0, 0.045, g)), ["heaviside", "sin2"], folds=0)
    >>> fig = plot_comparison(c)
    >>> [t.get_text().split(" ")[0] for t in fig.axes[0].get_legend().get_texts()]
    ["G'", "G''", 'sin2', 'heaviside']
    """
    from ..plotting import COLOURS, new_figure, save_figure_file

    recs = [r for r in comparison.records if r.get("fit") is not None]
    if not recs:
        raise VepError("no candidate was fitted: nothing to plot")
    fig, axes = new_figure(figsize=(6.8, 5.0))
    ax = axes[0, 0]
    first = recs[0]["fit"]
    g = first.gamma
    ax.loglog(g, first.Gp, "o", mfc="none", color="0.2", label="G' data")
    ax.loglog(g, first.Gpp, "^", mfc="none", color="0.5", label="G'' data")
    gg = np.geomspace(g.min(), g.max(), 200)
    for i, r in enumerate(recs):
        x, gp, gpp = _model_curves(r["fit"], gg)
        c = COLOURS[i % len(COLOURS)]
        cv = "" if r.get("cv_rss") is None else f", CV {r['cv_rss']:.3g}"
        ax.loglog(x, gp, "-", color=c, label=f"{r['name']} (AIC {r['aic']:.4g}{cv})")
        ax.loglog(x, gpp, "--", color=c)
    failed = [r["name"] for r in comparison.records if r.get("fit") is None]
    ax.set_xlabel("strain amplitude gamma")
    ax.set_ylabel("moduli (Pa)")
    title = f"{len(recs)} candidates (G' solid, G'' dashed); best by AIC: {recs[0]['name']}"
    if failed:
        title += f"\nnot fitted: {', '.join(failed)}"
    ax.set_title(title, fontsize="medium")
    ax.legend(fontsize="small")
    if path is not None:
        save_figure_file(fig, path)
    return fig
