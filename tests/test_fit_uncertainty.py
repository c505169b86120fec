"""Uncertainty of fits beyond the covariance: profile likelihood, identifiability, bootstrap, posterior.

Independent routes: on a model linear in its parameters the profile likelihood has a closed form
(D(t) = n log(1 + (t - a)^2 / (C_aa RSS)), C = (J^T J)^-1) and a bootstrap replicate is an
ordinary linear least-squares solve of the resampled data; on sweeps the truth that made the data,
the exact elastic response below the yield strain (the heaviside moduli do not depend on U_Y above
the largest amplitude) and the covariance of the least-squares fit (covariance.py).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from vep_exact.errors import InvalidParameter
from vep_exact.fitting import (bootstrap, fit_sweep, identifiability, model_moduli, posterior,
                               profile_likelihood)
from vep_exact.fitting.resampling import _replicates
from vep_exact.fitting.bayes import ChainTooShort
from vep_exact.fitting.profile import chi2_threshold

TRUTH = {"mu": 1.7e3, "eta": 30.0, "U_Y": 0.045}


class Linear:
    """r(z) = A z - y, blocks given: a model linear in its parameters."""

    def __init__(self, A, y, blocks=None):
        self.A, self.y = np.asarray(A, float), np.asarray(y, float)
        k = self.A.shape[1]
        self.free = tuple(f"c{i}" for i in range(k))
        self.lo, self.hi = np.full(k, -np.inf), np.full(k, np.inf)
        if blocks is not None:
            self.blocks = blocks

    def resid(self, z):
        return self.A @ np.asarray(z, float) - self.y

    def jac(self, z):
        return self.A

    def to_params(self, z):
        return dict(zip(self.free, map(float, z)))

    def to_internal(self, p):
        return np.array([p[k] for k in self.free])


def _line(n, seed, sigma=0.1):
    rng = np.random.default_rng(seed)
    x = np.linspace(0, 1, n)
    A = np.column_stack([np.ones(n), x, x ** 2])
    y = A @ [1.0, -2.0, 0.5] + sigma * rng.standard_normal(n)
    return Linear(A, y)


def _noisy_sweep(kind="heaviside", m=20, sigma=0.01, seed=0, top=100.0, **shape):
    g = TRUTH["U_Y"] * np.geomspace(1e-2, top, m)
    gp, gpp = model_moduli(kind, TRUTH["mu"], TRUTH["eta"], TRUTH["U_Y"], g, **shape)
    e = np.exp(sigma * np.random.default_rng(seed).standard_normal((2, m)))
    return g, gp * e[0], gpp * e[1]


# --------------------------------------------------------------------------- linear toy: exact intervals
@pytest.mark.parametrize("n", [8, 200])
def test_profile_of_a_linear_model_is_the_closed_form(n):
    pb = _line(n, seed=n)
    zh = np.linalg.lstsq(pb.A, pb.y, rcond=None)[0]
    res = profile_likelihood(pb, zh, calibration="chi2")
    rss = float(np.sum(pb.resid(zh) ** 2))
    C = np.linalg.inv(pb.A.T @ pb.A)
    q = chi2_threshold(0.95)
    # the default small-sample calibration: exactly the Student-t interval
    from scipy.stats import t as student

    t_res = profile_likelihood(pb, zh)
    for i, k in enumerate(pb.free):
        dof = n - len(pb.free)
        half = student.ppf(0.975, dof) * math.sqrt(C[i, i] * rss / dof)
        lo, hi = t_res.intervals()[k]
        assert abs(lo - (zh[i] - half)) < 1e-7 * half and abs(hi - (zh[i] + half)) < 1e-7 * half
    for i, k in enumerate(pb.free):
        half = math.sqrt(C[i, i] * rss * math.expm1(q / n))
        lo, hi = res.intervals()[k]
        assert res[k].status == "identified"
        assert abs(lo - (zh[i] - half)) < 1e-7 * half and abs(hi - (zh[i] + half)) < 1e-7 * half
        # the profile interval over the covariance interval (s^2 = RSS/n): sqrt(n expm1(q/n)/q) -> 1
        wald = math.sqrt(q * C[i, i] * rss / n)
        assert (hi - lo) / (2 * wald) == pytest.approx(math.sqrt(n * math.expm1(q / n) / q), rel=1e-7)
    if n == 200:
        assert (hi - lo) / (2 * wald) < 1.006


def test_profile_with_two_blocks_is_the_closed_form_of_each_block():
    # c0 only in block 0 (noise 0.1), c1 only in block 1 (noise 5): each profile is that of its block
    rng = np.random.default_rng(4)
    n0, n1 = 30, 50
    A = np.zeros((n0 + n1, 2))
    A[:n0, 0] = rng.uniform(1, 2, n0)
    A[n0:, 1] = rng.uniform(1, 2, n1)
    y = A @ [3.0, -1.0] + np.concatenate([0.1 * rng.standard_normal(n0), 5.0 * rng.standard_normal(n1)])
    pb = Linear(A, y, blocks=[(0, n0), (n0, n0 + n1)])
    zh = np.linalg.lstsq(A, y, rcond=None)[0]
    res = profile_likelihood(pb, zh)
    q = res.threshold
    assert q == pytest.approx(80 * math.log1p(__import__("scipy.stats").stats.f.ppf(0.95, 1, 78) / 78), rel=1e-12)
    for i, (a, b) in enumerate(pb.blocks):
        Ab = A[a:b, i]
        rss = float(np.sum((Ab * zh[i] - y[a:b]) ** 2))
        half = math.sqrt(rss / (Ab @ Ab) * math.expm1(q / (b - a)))
        lo, hi = res.intervals()[pb.free[i]]
        assert lo == pytest.approx(zh[i] - half, rel=1e-7) and hi == pytest.approx(zh[i] + half, rel=1e-7)


def test_a_bootstrap_replicate_is_the_refit_of_resampled_data():
    pb = _line(12, seed=1)
    zh = np.linalg.lstsq(pb.A, pb.y, rcond=None)[0]
    r_hat = pb.resid(zh)
    draws = np.random.default_rng(9).choice(r_hat, size=(5, r_hat.size))
    Z = _replicates(pb, zh, r_hat, draws, 100)
    for z, e in zip(Z, draws):
        y_star = pb.A @ zh - e          # data whose residuals at z_hat are e
        assert np.allclose(z, np.linalg.lstsq(pb.A, y_star, rcond=None)[0], rtol=0, atol=1e-10)


def test_bootstrap_of_a_linear_model_matches_the_covariance():
    pb = _line(60, seed=2)
    zh = np.linalg.lstsq(pb.A, pb.y, rcond=None)[0]
    rss = float(np.sum(pb.resid(zh) ** 2))
    C = np.linalg.inv(pb.A.T @ pb.A)
    plain = bootstrap(pb, zh, n=400, seed=1)
    lev = bootstrap(pb, zh, n=400, seed=1, leverage=True)
    for i, k in enumerate(pb.free):
        sd = math.sqrt(C[i, i] * rss / 60)        # the bootstrap variance of raw residuals: RSS/n
        assert plain.stderr()[k] == pytest.approx(sd, rel=0.15)
        # leverage correction inflates the residuals by 1/sqrt(1 - h): about sqrt(n/(n - p))
        assert lev.stderr()[k] > plain.stderr()[k]


# --------------------------------------------------------------------------- sweeps
@pytest.mark.parametrize("kind, shape", [("heaviside", {}), ("linear", {"U_y": 0.3 * 0.045})])
def test_profile_intervals_contain_the_truth_and_shrink_with_more_data(kind, shape):
    truth = dict(TRUTH, **shape)
    widths = []
    for m in (12, 48):
        f = fit_sweep(*_noisy_sweep(kind, m=m, seed=3, **shape), yield_function=kind)
        res = profile_likelihood(f, names=None if kind == "heaviside" else ("U_Y", "U_y"))
        for k, (lo, hi) in res.intervals().items():
            assert res[k].status == "identified"
            assert lo < truth[k] < hi, (k, lo, truth[k], hi)
            assert lo < f.params[k] < hi
        widths.append({k: hi - lo for k, (lo, hi) in res.intervals().items()})
    for k in widths[0]:
        assert widths[1][k] < 0.75 * widths[0][k]    # 4x the points: about half the width


def test_profile_intervals_agree_with_the_covariance_on_well_identified_data():
    f = fit_sweep(*_noisy_sweep(m=40, seed=5))
    res = profile_likelihood(f)
    n = 80
    for k, (lo, hi) in res.intervals().items():
        # covariance.py's stderr uses s^2 = RSS/(N - p); the likelihood RSS/N
        wald = 1.959964 * f.stderr[k] * math.sqrt((n - 3) / n)
        assert (hi - lo) / 2 == pytest.approx(wald, rel=0.05)


def test_profile_coverage_with_one_percent_noise():
    covered = {k: 0 for k in TRUTH}
    for seed in range(10):
        f = fit_sweep(*_noisy_sweep(m=30, seed=200 + seed))
        for k, (lo, hi) in profile_likelihood(f).intervals().items():
            covered[k] += lo < TRUTH[k] < hi
    assert all(c >= 8 for c in covered.values()), covered


def test_profile_with_blocks_of_the_sweep_reaches_the_threshold_at_its_ends():
    from scipy.optimize import minimize

    f = fit_sweep(*_noisy_sweep(m=20, seed=7))
    m = f.gamma.size
    pb = f.problem
    pb.blocks = [(0, m), (m, 2 * m)]          # G' rows and G'' rows, each with its own noise

    def m2logL(z):
        r = pb.resid(z)
        return m * math.log(r[:m] @ r[:m]) + m * math.log(r[m:] @ r[m:])

    best = minimize(m2logL, f.z, method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-12}).fun
    res = profile_likelihood(f)
    assert res.minimum == pytest.approx(best, abs=1e-6)
    for i, k in enumerate(pb.free):
        for end in res[k].internal:
            # an independent minimisation over the other coordinates (Nelder-Mead on -2 log L)
            def reduced(x, i=i, end=end):
                z = np.insert(np.asarray(x, float), i, end)
                return m2logL(z)
            x0 = np.delete(f.z, i)
            d = minimize(reduced, x0, method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-12}).fun - best
            assert d == pytest.approx(res.threshold, abs=2e-3), (k, end, d)


def test_a_sweep_below_the_yield_strain_bounds_U_Y_below_only():
    g, gp, gpp = _noisy_sweep(m=14, seed=2, top=0.8)
    f = fit_sweep(g, gp, gpp, start={"U_Y": 0.1})
    ident = identifiability(f)
    assert ident.status == {"mu": "identified", "eta": "identified", "U_Y": "bounded below only"}
    lo, hi = ident.profile.intervals()["U_Y"]
    # above the largest amplitude the elastic response G' = mu, G'' = eta omega does not depend on U_Y
    assert 0.5 * g.max() < lo <= g.max() * (1 + 1e-6)
    assert ident.profile["U_Y"].upper_status == "limit" and hi > 100 * g.max()
    s = ident.sentences["U_Y"]
    assert s.startswith("U_Y is only bounded below (U_Y > ") and "the sweep stops below the yield strain" in s
    assert ident.sentences["mu"].startswith("mu = ") and "is identified" in ident.sentences["mu"]
    assert ident.summary().count("\n") >= 2


def test_a_sweep_below_the_plasticity_yield_identifies_neither_yield():
    # linear yield, U_y = 0.3 U_Y, sweep to 0.25 U_Y: purely elastic data, only U_y > gamma_max is known
    g, gp, gpp = _noisy_sweep("linear", m=14, seed=4, top=0.25, U_y=0.3 * 0.045)
    f = fit_sweep(g, gp, gpp, yield_function="linear", start={"U_Y": 0.1, "U_y": 0.05})
    ident = identifiability(f, names=("U_Y", "U_y"))
    assert ident.status == {"U_Y": "bounded below only", "U_y": "not identified"}
    # U_y is profiled in its natural value (U_Y refitted through the ratio): flat to the search limits
    assert ident.profile["U_y"].lower_status in ("bound", "limit") and ident.profile["U_y"].upper_status in (
        "bound", "limit")
    assert ident.profile.intervals()["U_Y"][0] <= g.max() / 0.98 * (1 + 1e-6)
    for k in ("U_Y", "U_y"):
        assert "the sweep stops below the yield strain" in ident.sentences[k]


def test_the_reason_of_a_sweep_short_of_the_large_amplitude_regime():
    from types import SimpleNamespace

    from vep_exact.fitting.identification import sweep_reason

    pb = SimpleNamespace(sw=SimpleNamespace(gamma=np.array([0.001, 0.09]), Gpp=np.ones(2)), w_om=np.ones(2))
    assert "do not reach the large-amplitude regime (largest gamma/U_Y = 2" in sweep_reason(pb, "U_Y", {"U_Y": 0.045})
    assert sweep_reason(pb, "U_Y", {"U_Y": 0.001}) is None
    assert "at most 1 %" in sweep_reason(pb, "eta", {"U_Y": 0.045, "eta": 0.01})


def test_correlations_are_those_of_the_least_squares_covariance():
    f = fit_sweep(*_noisy_sweep(m=30, seed=8))
    ident = identifiability(f)
    d = np.sqrt(np.diag(f.covariance))
    assert np.allclose(ident.correlation, f.covariance / np.outer(d, d), atol=1e-6)
    assert np.allclose(np.diag(ident.correlation), 1.0)


def test_bootstrap_of_a_sweep_is_seeded_and_executor_independent():
    f = fit_sweep(*_noisy_sweep(m=16, seed=11))
    a = bootstrap(f, n=30, seed=5)
    b = bootstrap(f, n=30, seed=5, chunk=7)
    with ThreadPoolExecutor(2) as ex:
        c = bootstrap(f, n=30, seed=5, executor=ex, progress=False)
    d = bootstrap(f, n=30, seed=6)
    assert np.array_equal(a.samples, b.samples) and np.array_equal(a.samples, c.samples)
    assert not np.array_equal(a.samples, d.samples)
    for k, (lo, hi) in a.intervals().items():
        assert lo < f.params[k] < hi
    prof = profile_likelihood(f).intervals()
    for k in TRUTH:     # same order of width as the profile interval
        w_b, w_p = np.subtract(*a.intervals()[k][::-1]), np.subtract(*prof[k][::-1])
        assert 0.4 < w_b / w_p < 1.6


def test_bootstrap_errors():
    f = fit_sweep(*_noisy_sweep(m=10, seed=1))
    with pytest.raises(InvalidParameter, match="level"):
        bootstrap(f, n=5, level=1.5)
    with pytest.raises(InvalidParameter, match="n"):
        bootstrap(f, n=1)
    with pytest.raises(InvalidParameter, match="problem"):
        bootstrap(object())


def test_posterior_median_is_close_to_the_least_squares_optimum():
    f = fit_sweep(*_noisy_sweep(m=20, seed=12))
    with pytest.warns(ChainTooShort):
        post = posterior(f, steps=400, walkers=16, seed=1)
    med = post.medians()
    for k in TRUTH:
        assert abs(med[k] - f.params[k]) < 0.3 * f.stderr[k], (k, med[k], f.params[k], f.stderr[k])
        lo, hi = post.intervals()[k]
        assert lo < f.params[k] < hi
        # the credible interval is about the covariance interval
        assert (hi - lo) / (2 * 1.96 * f.stderr[k]) == pytest.approx(1.0, abs=0.35)
    assert 0.2 < post.acceptance_fraction < 0.9
    assert post.samples.shape == ((400 - 100) * 16, 3) and np.all(post.autocorr_time > 0)


def test_posterior_is_seeded():
    f = fit_sweep(*_noisy_sweep(m=10, seed=13))
    with pytest.warns(ChainTooShort):
        a = posterior(f, steps=40, seed=3)
    with pytest.warns(ChainTooShort):
        b = posterior(f, steps=40, seed=3)
    assert np.array_equal(a.samples, b.samples)


def test_posterior_without_emcee_names_the_extra(monkeypatch):
    f = fit_sweep(*_noisy_sweep(m=10, seed=1))
    monkeypatch.setitem(sys.modules, "emcee", None)
    with pytest.raises(InvalidParameter, match=r"vep_exact\[bayes\]"):
        posterior(f, steps=20)


def test_residuals_of_zero_weight_do_not_count():
    from vep_exact.fitting.likelihood import Likelihood

    g, gp, gpp = _noisy_sweep(m=12, seed=1)
    w = np.ones(12)
    w[[0, 5, 9]] = 0.0
    f = fit_sweep(g, gp, gpp, weights=w)
    like = Likelihood(f.problem, f.z)
    assert like.counts.tolist() == [24 - 6]
    assert like.value == pytest.approx(18 * math.log(f.rss), rel=1e-12)


def test_bootstrap_coverage_with_one_percent_noise():
    covered = {k: 0 for k in TRUTH}
    for seed in range(10):
        f = fit_sweep(*_noisy_sweep(m=16, seed=300 + seed))
        for k, (lo, hi) in bootstrap(f, n=100, seed=seed).intervals().items():
            covered[k] += lo < TRUTH[k] < hi
    assert all(c >= 8 for c in covered.values()), covered


def test_the_profile_of_a_ratio_parameter_holds_its_natural_value():
    """U_y is fitted as the ratio U_y/U_Y; its profile must hold U_y itself (U_Y refitted), not the ratio.
    Independent check: at each end of the U_y interval, the fit with U_y held there (U_Y and the rest free,
    by Nelder-Mead on the natural parameters) raises -2 log L by chi2_1(0.95)."""
    from scipy.optimize import minimize

    from vep_exact.fitting.likelihood import Likelihood
    from vep_exact.fitting.profile import chi2_threshold

    g, gp, gpp = _noisy_sweep("linear", m=40, seed=2, U_y=0.3 * 0.045)
    f = fit_sweep(g, gp, gpp, yield_function="linear")
    prof = profile_likelihood(f, names=("U_y",), calibration="chi2")
    pb = f.problem
    like = Likelihood(pb, f.z)
    best = like(f.z)
    for end in prof.intervals()["U_y"]:
        def m2(x, end=end):
            p = {"mu": math.exp(x[0]), "eta": f.params["eta"] * (1 + x[1]), "U_Y": math.exp(x[2]), "U_y": end}
            if not p["U_y"] < 0.98 * p["U_Y"]:
                return 1e9
            return like(pb.to_internal(p))
        x0 = [math.log(f.params["mu"]), 0.0, math.log(f.params["U_Y"])]
        r = minimize(m2, x0, method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-10, "maxiter": 4000})
        assert r.fun - best == pytest.approx(chi2_threshold(0.95), abs=0.05)


def test_a_plasticity_yield_fitted_at_zero_gets_an_interval_from_zero():
    """Creep of a linear material with 1 % noise hardly identifies U_y: fits end at U_y ~ 0 (the bound of its
    ratio).  Its profile is in the natural value, so the interval starts at the bound 0 and reaches past the
    truth (U_y = 0.03), instead of collapsing onto the estimate."""
    sys.path.insert(0, str(Path(__file__).parent))
    from fit_data import MAKERS, truth
    from vep_exact.fitting import fit_measurements
    from vep_exact.measurement import Measurement
    from vep_exact.fitting.protocols import OBSERVED

    clean = MAKERS["creep"]("linear")
    rng = np.random.default_rng(2)
    cols = dict(clean.columns)
    y = cols[OBSERVED["creep"][0]]
    cols[OBSERVED["creep"][0]] = y + 0.01 * np.sqrt(np.mean(y ** 2)) * rng.standard_normal(y.size)
    f = fit_measurements([Measurement("creep", cols)], "linear")
    assert f.params["U_y"] < 1e-6                      # the estimate sits at the bound
    prof = profile_likelihood(f, names=("U_y",))
    lo, hi = prof.intervals()["U_y"]
    assert prof["U_y"].lower_status == "bound" and lo == 0.0
    assert prof["U_y"].upper_status == "found" and hi > truth("linear")["U_y"]
