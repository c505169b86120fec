"""Float64 amplitude sweeps through the verified Chebyshev interpolant (vep_exact.amplitude_interpolant).

Independent routes: the direct (exact) computation at every 7th amplitude of
dense log-spaced sweeps, the mp context at 30 digits, the exact elastic cycle
below U_y, the direct computation of the same (unsorted, duplicated, 2-d)
input, and the bookkeeping of ``LAST_STATS`` / a spy on
``interpolated_moduli`` for which method ``moduli(method="auto")`` picks.
"""

from __future__ import annotations

import functools

import mpmath
import numpy as np
import pytest

from vep_exact import amplitude_interpolant as ai
from vep_exact.families.custom import CustomYield
from vep_exact.errors import InvalidParameter
from vep_exact.material import Material
from vep_exact.cycle_moduli import moduli
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2

EPS = 2.0 ** -52
TINY = np.finfo(float).tiny
MU = 2.5  # mu != 1 and eta = 0: G'' is not hidden behind eta*omega, a lost factor mu shows
GAMMA = np.logspace(-6, 8, 3000)  # gamma/U_Y with U_Y = 1
STEP = 7

SWEEP = {
    "Linear(1,0)": Linear(1.0, 0.0),
    "Linear(1,0.5)": Linear(1.0, 0.5),
    "PowerLaw(0.05)": PowerLaw(1.0, 0.05),
    "PowerLaw(1.5)": PowerLaw(1.0, 1.5),
    "PowerLaw(2)": PowerLaw(1.0, 2),
    "PowerLaw(7.3)": PowerLaw(1.0, 7.3),
    "PowerLaw(100)": PowerLaw(1.0, 100),
    "PowerLaw(1000)": PowerLaw(1.0, 1000),
    "Sin2(1)": Sin2(1.0),
}
CUSTOM_LINEAR = "Piecewise((0, Abs(U) <= 0.2), ((Abs(U) - 0.2)/0.5, True))"


@functools.lru_cache(maxsize=None)
def _sweep(name):
    """(interpolated result over GAMMA, its LAST_STATS, direct result at GAMMA[::STEP])."""
    mat = Material(MU, 0.0, SWEEP[name])
    ri = moduli(mat, GAMMA, method="interpolated")
    stats = dict(ai.LAST_STATS)
    rd = moduli(mat, GAMMA[::STEP], method="direct")
    return ri, stats, rd


def _loss_tolerance(yf):
    if isinstance(yf, PowerLaw) and float(yf.n) >= 100:
        # G'' of the power law ~ U_m^(n+2): an ulp of the cycle amplitude (or of U along the loading
        # branch) moves G'' by ~(n + 2) ulp in *both* routes, so two correct computations can differ by
        # a few (n + 2) eps relative.  That is the conditioning of the problem, not an error.
        n = float(yf.n)
        return 4 * (n + 2) * 2.2e-16 + 1e-13
    return 1e-13


def _rel_dev(a, b):
    """|a - b| relative to |b|, or to the smallest normal number for b below the normal range."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return np.abs(a - b) / np.maximum(np.abs(b), TINY)


# ------------------------------------------------------------------ interpolated vs direct
@pytest.mark.parametrize("name", list(SWEEP))
def test_interpolated_within_error_estimates_of_direct(name):
    ri, _, rd = _sweep(name)
    s, l = ri.storage[::STEP], ri.loss[::STEP]
    assert np.all(np.abs(s - rd.storage) <= ri.storage_error[::STEP] + rd.storage_error)
    assert np.all(np.abs(l - rd.loss) <= ri.loss_error[::STEP] + rd.loss_error)


@pytest.mark.parametrize("name", list(SWEEP))
def test_interpolated_relative_deviation_from_direct(name):
    ri, stats, rd = _sweep(name)
    yf = SWEEP[name]
    assert stats["pieces"] > 0  # the interpolant was actually used
    assert np.max(_rel_dev(ri.storage[::STEP], rd.storage)) <= 1e-13
    assert np.max(_rel_dev(ri.loss[::STEP], rd.loss)) <= _loss_tolerance(yf)
    assert np.max(_rel_dev(ri.U_m[::STEP], rd.U_m)) <= 1e-13
    # G'' = 0 only where the direct route says so too (elastic cycles, or underflow of a steep power law)
    assert np.array_equal(ri.loss[::STEP] == 0, rd.loss == 0)


@pytest.mark.parametrize("name", list(SWEEP))
def test_error_estimates_finite_nonnegative_and_above_rounding(name):
    ri, _, _ = _sweep(name)
    for val, err in ((ri.storage, ri.storage_error), (ri.loss, ri.loss_error)):
        assert err.shape == val.shape
        assert np.all(np.isfinite(err)) and np.all(err >= 0)
        normal = np.abs(val) >= TINY
        assert np.all(err[normal] >= 4 * np.spacing(np.abs(val[normal])))
    assert np.array_equal(ri.error_estimate, np.maximum(ri.storage_error, ri.loss_error))


def test_error_estimates_cover_subnormal_loss_of_steep_power_law():
    ri, _, _ = _sweep("PowerLaw(100)")
    sub = (ri.loss != 0) & (np.abs(ri.loss) < TINY)
    assert np.any(sub)
    assert np.all(ri.loss_error[sub] >= 4 * np.spacing(np.abs(ri.loss[sub])))


# ------------------------------------------------------------------ against mp at 30 digits
@pytest.mark.parametrize("name", ["PowerLaw(1.5)", "Sin2(1)"])
def test_interpolated_against_mp30(name):
    ri, stats, _ = _sweep(name)
    assert stats["direct_amplitudes"] == 0  # every point below comes from the series
    mat = Material(MU, 0.0, SWEEP[name])
    idx = [401, 1303, 1802, 2604]
    r30 = moduli(mat, [repr(float(GAMMA[i])) for i in idx], dps=30)
    for k, i in enumerate(idx):
        for val, err, ref in ((ri.storage[i], ri.storage_error[i], r30.storage[k]),
                              (ri.loss[i], ri.loss_error[i], r30.loss[k])):
            dev = abs(mpmath.mpf(float(val)) - ref)
            assert dev <= err  # the error estimate covers the true error
            assert dev <= 1e-13 * abs(ref)
        assert abs(mpmath.mpf(float(ri.U_m[i])) - r30.U_m[k]) <= 1e-13 * abs(r30.U_m[k])


# ------------------------------------------------------------------ elastic amplitudes
@pytest.mark.parametrize("method", ["interpolated", "auto"])
def test_amplitudes_at_or_below_Uy_are_exactly_elastic(method):
    mu, eta, omega = 2.5, 0.3, 1.7
    U_y = 0.5
    g = np.sort(np.concatenate([GAMMA, [U_y, np.nextafter(U_y, 0.0)]]))
    r = moduli(Material(mu, eta, Linear(1.0, U_y)), g, omega=omega, method=method)
    el = g <= U_y
    assert el.sum() > 1000 and (~el).sum() > 1000
    assert np.all(r.storage[el] == mu)
    assert np.all(r.loss[el] == eta * omega)
    assert np.all(r.U_m[el] == g[el])
    # and the plastic ones are not
    assert np.all(r.storage[~el] < mu)
    assert np.all(r.U_m[~el] > U_y) and np.all(r.U_m[~el] < g[~el])


def test_sweep_entirely_below_Uy_is_elastic():
    g = np.logspace(-8, np.log10(0.5), 2500)
    r = moduli(Material(2.5, 0.3, Linear(1.0, 0.5)), g, method="interpolated")
    assert np.all(r.storage == 2.5) and np.all(r.loss == 0.3) and np.array_equal(r.U_m, g)


# ------------------------------------------------------------------ method selection
@pytest.fixture
def spy(monkeypatch):
    calls = []
    orig = ai.interpolated_moduli

    def wrapped(yf, g, exact):
        calls.append(len(g))
        return orig(yf, g, exact)

    monkeypatch.setattr(ai, "interpolated_moduli", wrapped)
    ai.LAST_STATS.clear()
    return calls


AUTO_YF = [Linear(1.0, 0.0), Linear(1.0, 0.5), PowerLaw(1.0, 1.5), PowerLaw(1.0, 2), Sin2(1.0)]


@pytest.mark.parametrize("yf", AUTO_YF, ids=repr)
def test_auto_uses_interpolant_from_AUTO_MIN_amplitudes(yf, spy):
    mat = Material(MU, 0.0, yf)
    g = np.logspace(-3, 5, ai.AUTO_MIN)
    r = moduli(mat, g)  # method="auto" is the default
    assert spy == [ai.AUTO_MIN]
    assert ai.LAST_STATS and ai.LAST_STATS["pieces"] > 0
    ri = moduli(mat, g, method="interpolated")
    for f in ("storage", "loss", "U_m", "storage_error", "loss_error"):
        assert np.array_equal(getattr(r, f), getattr(ri, f))


@pytest.mark.parametrize("yf", AUTO_YF, ids=repr)
def test_auto_is_direct_below_AUTO_MIN(yf, spy):
    mat = Material(MU, 0.0, yf)
    g = np.logspace(-3, 5, ai.AUTO_MIN - 1)
    r = moduli(mat, g, method="auto")
    assert spy == [] and ai.LAST_STATS == {}
    rd = moduli(mat, g, method="direct")
    for f in ("storage", "loss", "U_m", "storage_error", "loss_error"):
        assert np.array_equal(getattr(r, f), getattr(rd, f))


def test_direct_never_uses_interpolant(spy):
    moduli(Material(MU, 0.0, Linear(1.0, 0.0)), np.logspace(-3, 5, ai.AUTO_MIN + 100), method="direct")
    assert spy == [] and ai.LAST_STATS == {}


def test_auto_never_uses_interpolant_for_heaviside(spy):
    g = np.logspace(-3, 5, ai.AUTO_MIN + 100)
    mat = Material(MU, 0.0, Heaviside(1.0))
    r = moduli(mat, g)
    assert spy == [] and ai.LAST_STATS == {}
    rd = moduli(mat, g, method="direct")
    assert np.array_equal(r.storage, rd.storage) and np.array_equal(r.loss, rd.loss)


def test_auto_respects_patched_AUTO_MIN_but_never_mp_or_custom(spy, monkeypatch):
    monkeypatch.setattr(ai, "AUTO_MIN", 2)
    g = [0.7, 1.3]
    moduli(Material(MU, 0.0, Linear(1.0, 0.5)), g)
    assert spy == [2]  # the patch is honoured: the two checks below are not vacuous
    spy.clear()
    ai.LAST_STATS.clear()
    moduli(Material(MU, 0.0, Linear(1.0, 0.5)), [repr(x) for x in g], dps=20)
    assert spy == [] and ai.LAST_STATS == {}
    moduli(Material(MU, 0.0, CustomYield(CUSTOM_LINEAR)), [0.15, 1.3])  # U_y = 0.2: one elastic, one plastic
    assert spy == [] and ai.LAST_STATS == {}


# ------------------------------------------------------------------ bad input
def test_bogus_method_is_invalid_parameter():
    mat = Material(MU, 0.0, Linear(1.0, 0.5))
    for method in ("bogus", "Direct", "", None):
        with pytest.raises(InvalidParameter):
            moduli(mat, [1.0, 2.0], method=method)
    with pytest.raises(ValueError):
        moduli(mat, 1.0, method="bogus")
    with pytest.raises(InvalidParameter):
        moduli(mat, "1.0", dps=30, method="bogus")
    assert issubclass(InvalidParameter, ValueError)


@pytest.mark.parametrize("case", ["mp", "heaviside", "custom"])
def test_interpolated_refuses_mp_heaviside_custom(case, spy):
    if case == "mp":
        args = (Material(MU, 0.0, Sin2(1.0)), ["0.5", "2"]), {"dps": 30}
    elif case == "heaviside":
        args = (Material(MU, 0.0, Heaviside(1.0)), np.logspace(-1, 1, 50)), {}
    else:
        args = (Material(MU, 0.0, CustomYield(CUSTOM_LINEAR)), np.logspace(-1, 1, 50)), {}
    with pytest.raises(InvalidParameter):
        moduli(*args[0], method="interpolated", **args[1])
    assert spy == []


# ------------------------------------------------------------------ shape and order
@pytest.mark.parametrize("yf", [Linear(1.0, 0.5), PowerLaw(1.0, 1.5)], ids=repr)
def test_unsorted_duplicated_2d_input_keeps_shape_and_order(yf):
    rng = np.random.default_rng(20261213)
    base = np.logspace(-4, 5, 1800)
    g = np.concatenate([base, base[::3], np.full(30, 0.5), np.full(30, 2.0)])  # duplicates, some at U_y
    g = rng.permutation(g)[: 40 * 60].reshape(40, 60)
    mat = Material(MU, 0.2, yf)
    ri = moduli(mat, g, omega=1.3, method="interpolated")
    assert ai.LAST_STATS["pieces"] > 0
    rd = moduli(mat, g, omega=1.3, method="direct")
    for f in ("gamma", "storage", "loss", "U_m", "storage_error", "loss_error", "error_estimate"):
        assert np.shape(getattr(ri, f)) == g.shape, f
    assert np.array_equal(ri.gamma, g)
    assert np.all(np.abs(ri.storage - rd.storage) <= ri.storage_error + rd.storage_error)
    assert np.all(np.abs(ri.loss - rd.loss) <= ri.loss_error + rd.loss_error)
    assert np.max(_rel_dev(ri.storage, rd.storage)) <= 1e-13
    assert np.max(_rel_dev(ri.loss, rd.loss)) <= 1e-13
    assert np.max(_rel_dev(ri.U_m, rd.U_m)) <= 1e-13
    # equal amplitudes give equal values wherever they sit in the array
    flat_g, flat_s = g.ravel(), ri.storage.ravel()
    for v in (2.0, base[300]):
        assert np.unique(flat_s[flat_g == v]).size == 1


def test_list_input_and_scalar():
    mat = Material(MU, 0.0, Sin2(1.0))
    g = list(np.logspace(-2, 3, 2100))
    r = moduli(mat, g, method="interpolated")
    assert r.storage.shape == (2100,)
    rs = moduli(mat, 1.7, method="interpolated")
    assert np.shape(rs.storage) == () and np.shape(rs.storage_error) == ()
    rd = moduli(mat, [1.7], method="direct")   # the array path (a scalar call takes moduli_scalar: equal to
    assert float(rs.storage) == float(rd.storage[0]) and float(rs.loss) == float(rd.loss[0])  # its estimate)


@pytest.mark.parametrize("yf, amp", [(Linear(1.0, 0.5), 3.7), (PowerLaw(1.0, 1.5), 0.02),
                                     (Sin2(1.0), 1.0), (Linear(1.0, 0.5), 0.25)], ids=repr)
def test_single_repeated_amplitude(yf, amp):
    mat = Material(MU, 0.0, yf)
    g = np.full(2500, amp)
    ai.LAST_STATS.clear()
    r = moduli(mat, g, method="interpolated")
    rd = moduli(mat, g, method="direct")
    r1 = moduli(mat, [amp], method="direct")  # one amplitude through the array path
    for f in ("storage", "loss", "U_m", "storage_error", "loss_error"):
        assert np.array_equal(getattr(r, f), getattr(rd, f)), f
        assert np.all(getattr(r, f) == getattr(r1, f)[0]), f
    if amp > float(getattr(yf, "U_y", 0.0)):
        assert ai.LAST_STATS["pieces"] == 0 and ai.LAST_STATS["direct_amplitudes"] == 2500


# ------------------------------------------------------------------ fallbacks
def _all_direct(mat, g):
    """Every amplitude went the exact route: the values agree with method="direct" to rounding (the exact
    route works in blocks of amplitudes whose panel layouts depend on the block, so not bit for bit)."""
    ri = moduli(mat, g, method="interpolated")
    stats = dict(ai.LAST_STATS)
    rd = moduli(mat, g, method="direct")
    for f in ("storage", "loss", "U_m"):
        a, b = getattr(ri, f), getattr(rd, f)
        assert np.all(np.abs(a - b) <= 8 * np.spacing(np.abs(b))), f
    for f in ("storage_error", "loss_error"):
        a, b = getattr(ri, f), getattr(rd, f)
        assert np.all(np.abs(a - b) <= 1e-3 * np.abs(b) + 8 * np.spacing(np.abs(b))), f
    return stats


FALLBACK_YF = [Linear(1.0, 0.0), Linear(1.0, 0.5), PowerLaw(1.0, 1.5), Sin2(1.0)]


@pytest.mark.parametrize("yf", FALLBACK_YF, ids=repr)
def test_tolerance_floor_is_the_noise_of_the_exact_values(yf, monkeypatch):
    """TOL_LOG below the rounding noise of the exact values: the acceptance test then uses the noise floor
    max(2 * the exact path's estimate, 4 (p + 2) ulp) instead, so pieces are still accepted, and the results
    still agree with the direct computation within their error estimates."""
    monkeypatch.setattr(ai, "TOL_LOG", 1e-30)
    monkeypatch.setattr(ai, "TOL_Q3", 1e-30)
    mat = Material(MU, 0.0, yf)
    ri = moduli(mat, GAMMA, method="interpolated")
    rd = moduli(mat, GAMMA[::7], method="direct")
    for a, b, ea, eb in ((ri.storage[::7], rd.storage, ri.storage_error[::7], rd.storage_error),
                         (ri.loss[::7], rd.loss, ri.loss_error[::7], rd.loss_error)):
        assert np.all(np.abs(a - b) <= ea + eb)
        nz = b != 0
        assert np.all(np.abs(a[nz] - b[nz]) <= 1e-13 * np.abs(b[nz]))


@pytest.mark.parametrize("yf", FALLBACK_YF, ids=repr)
def test_budget_fallback_when_no_piece_passes(yf, monkeypatch):
    """Exact values with alternating noise of 1e-9 (only where the pieces are fitted and checked): every
    piece fails its check and is halved until the budget of exact evaluations is spent; then every
    amplitude is computed directly (by the real exact route, not the noisy one)."""
    orig = ai._quantities

    def noisy(exact, gam, U_Y, U_y, p):
        q, rel, zero2 = orig(exact, gam, U_Y, U_y, p)
        return q * (1 + 1e-9 * (-1.0) ** np.arange(q.shape[-1])), rel, zero2

    monkeypatch.setattr(ai, "_quantities", noisy)
    stats = _all_direct(Material(MU, 0.0, yf), GAMMA)
    n_plastic = int((GAMMA > float(getattr(yf, "U_y", 0.0))).sum())
    assert stats["pieces"] == 0 and stats["fallback_pieces"] > 0
    assert stats["direct_amplitudes"] == n_plastic
    assert 0 < stats["exact_points"] <= max(4000, len(GAMMA) // 4)


@pytest.mark.parametrize("yf", FALLBACK_YF, ids=repr)
def test_budget_fallback_before_any_exact_evaluation(yf, monkeypatch):
    # pieces of width 1e-3 in u: 32000 initial pieces cost more than the budget at once
    monkeypatch.setattr(ai, "MAX_WIDTH", 1e-3)
    stats = _all_direct(Material(MU, 0.0, yf), GAMMA)
    assert stats["pieces"] == 0 and stats["exact_points"] == 0
    assert stats["direct_amplitudes"] == int((GAMMA > float(getattr(yf, "U_y", 0.0))).sum())


# ------------------------------------------------------------------ very large amplitudes
@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the overflow itself
def test_very_large_amplitudes_against_mp30():
    mat = Material(MU, 0.0, Linear(1.0, 0.0))
    g = np.logspace(140, 170, 3000)
    ri = moduli(mat, g, method="interpolated")
    idx = [100, 1500, 2900]
    r30 = moduli(mat, [repr(float(g[i])) for i in idx], dps=30)
    for k, i in enumerate(idx):
        for val, ref in ((ri.storage[i], r30.storage[k]), (ri.loss[i], r30.loss[k])):
            assert abs(mpmath.mpf(float(val)) - ref) <= 1e-13 * abs(ref)


def test_pieces_without_amplitudes_are_not_fitted():
    """Two clusters of amplitudes 7 decades apart: the empty pieces between them cost no exact evaluation."""
    mat = Material(MU, 0.0, PowerLaw(1.0, 1.5))
    g = np.concatenate([np.logspace(-3, -2.5, 1000), np.logspace(5, 5.5, 1000)])
    ri = moduli(mat, g, method="interpolated")
    stats = dict(ai.LAST_STATS)
    n_pieces_total = int(np.ceil((np.log(g.max()) - np.log(g.min())) / ai.MAX_WIDTH))
    assert stats["exact_points"] < n_pieces_total * (ai.NODES + len(ai.CHECK_T)) / 4
    rd = moduli(mat, g[::37], method="direct")
    assert np.all(np.abs(ri.storage[::37] - rd.storage) <= ri.storage_error[::37] + rd.storage_error)
    assert np.all(np.abs(ri.loss[::37] - rd.loss) <= ri.loss_error[::37] + rd.loss_error)
