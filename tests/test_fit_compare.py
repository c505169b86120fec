"""Model comparison: AIC, BIC and cross-validation rank the candidates; every candidate is listed and plotted.

Independent routes: data made by one family (nearly noise-free) must rank it first; a user formula
equal to a built-in shape (Min(1, U**2), the power law n = 2 at U_Y = 1) must fit the built-in's data
as the built-in; the held-out score of a fold is recomputed from model_moduli at the fold's parameters.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vep_exact.errors import InvalidParameter
from vep_exact.fitting import (Comparison, UnitFormula, compare_models, fit_candidate, fit_sweep, model_moduli,
                               plot_comparison)
from vep_exact.fitting.compare import sweep_subset

MU, ETA, UY = 1.7e3, 30.0, 0.045


def _data(kind, m=20, sigma=1e-4, seed=0, **shape):
    g = UY * np.geomspace(1e-2, 100, m)
    gp, gpp = model_moduli(kind, MU, ETA, UY, g, **shape)
    e = np.exp(sigma * np.random.default_rng(seed).standard_normal((2, m)))
    return g, gp * e[0], gpp * e[1]


def test_compare_models_picks_the_true_family_and_lists_all():
    c = compare_models(_data("linear", U_y=0.3 * UY), folds=3, seed=1)
    names = [r["name"] for r in c.records]
    assert sorted(names) == ["heaviside", "linear", "power", "sin2"]
    assert c.best("aic") == c.best("bic") == c.best("cv") == "linear"
    assert c.ranking("aic")[0] == "linear" and len(c.ranking("cv")) == 4
    top = c.records[0]
    assert top["akaike_weight"] > 0.999 and top["delta_aic"] == 0 and top["cv_rank"] == 1
    assert top["U_y"] == pytest.approx(0.3 * UY, rel=1e-3)
    for r in c.records:
        assert r["error"] is None and r["cv_rss"] > 0 and math.isfinite(r["bic"])
        # AIC of one block: N log(RSS/N) + 2k, as the sweep fit's own (covariance.py)
        assert r["aic"] == pytest.approx(r["fit"].aic, rel=1e-12)
    table = c.table()
    assert all(n in table for n in names) and "cv_rss" in table.splitlines()[0]


def test_cross_validation_score_is_the_held_out_residual_of_each_fold():
    data = _data("sin2", m=12, sigma=1e-2, seed=3)
    c = compare_models(data, ["heaviside"], folds=3, seed=7)
    g, gp, gpp = data
    perm = np.random.default_rng(7).permutation(12)
    total = 0.0
    full = fit_sweep(*data)
    for grp in np.array_split(perm, 3):
        train = np.setdiff1d(np.arange(12), grp)
        f = fit_sweep(g[train], gp[train], gpp[train], start=full.params)
        mp, mpp = model_moduli("heaviside", f.params["mu"], f.params["eta"], f.params["U_Y"], g[grp])
        total += np.sum(np.log(mp / gp[grp]) ** 2) + np.sum(np.log(mpp / gpp[grp]) ** 2)
    assert c.records[0]["cv_rss"] == pytest.approx(total, rel=1e-6)


def test_a_user_formula_at_unit_yield_is_fitted_as_the_builtin_shape():
    data = _data("power", m=10, sigma=0.0, n=2.0)
    f = fit_candidate("Min(1, U**2)", data)
    for k, v in {"mu": MU, "eta": ETA, "U_Y": UY}.items():
        assert f.params[k] == pytest.approx(v, rel=1e-7)
    c = compare_models(_data("power", m=10, sigma=1e-3, n=2.0), ["heaviside", "Min(1, U**2)"], folds=0)
    assert c.best("aic") == "custom: Min(1, U**2)" and c.records[1]["name"] == "heaviside"
    assert c.records[0]["free"] == 3 and c.records[0]["cv_rss"] is None


def test_a_formula_must_be_given_at_unit_yield():
    with pytest.raises(InvalidParameter, match="reaches h = 1 at U = 0.5"):
        UnitFormula("Min(1, (U/0.5)**2)")
    with pytest.raises(InvalidParameter, match="listed twice"):
        compare_models(_data("heaviside", m=6), ["heaviside", "heaviside"])
    with pytest.raises(InvalidParameter, match="folds"):
        compare_models(_data("heaviside", m=6), ["heaviside"], folds=7)


def test_a_failed_candidate_is_listed_last_with_its_reason():
    def fit(candidate, data, **kw):
        if candidate == "sin2":
            raise InvalidParameter("no convergence for this one")
        return fit_candidate(candidate, data, **kw)

    c = compare_models(_data("heaviside", m=10), ["sin2", "heaviside"], fit=fit, folds=2)
    assert [r["name"] for r in c.records] == ["heaviside", "sin2"]
    assert c.records[1]["aic"] is None and "no convergence" in c.records[1]["error"]
    assert c.best() == "heaviside" and "no convergence" in c.table()


def test_the_plot_shows_every_candidate(tmp_path):
    c = compare_models(_data("sin2", m=10, sigma=1e-3), ["heaviside", "sin2", "power"], folds=0)
    path = tmp_path / "compare.png"
    fig = c.plot(path)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert [s.split(" ")[0] for s in labels[2:]] == c.ranking("aic")
    assert len(fig.axes[0].get_lines()) == 2 + 2 * 3
    assert path.stat().st_size > 1000
    assert isinstance(c, Comparison) and plot_comparison is not None


def test_sweep_subset_keeps_the_points():
    g, gp, gpp = _data("heaviside", m=5)
    s = sweep_subset((g, gp, gpp), [0, 3])
    assert np.array_equal(s.gamma, g[[0, 3]]) and np.array_equal(s.Gpp, gpp[[0, 3]])
