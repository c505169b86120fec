"""Log-log plot of a sweep fit: the data and the fitted G', G'' (matplotlib, imported when called)."""

from __future__ import annotations

import numpy as np

from ..errors import VepError
from .model import model_moduli

__all__ = ["plot_fit"]


def plot_fit(result, path=None, ax=None):
    """Log-log plot of G', G'' data and fitted curves; save to ``path`` if given. Returns the figure.

    Without ``ax`` the plot is a new :class:`matplotlib.figure.Figure` (no pyplot, no global backend
    change: :func:`vep_exact.plotting.new_figure`).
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
