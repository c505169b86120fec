"""The bounded stores of vep_exact.cache: results never depend on them, they are bounded and clearable."""

from __future__ import annotations

import numpy as np

from vep_exact import Linear, Material, PowerLaw, Sin2
from vep_exact import amplitude_interpolant as ai
from vep_exact.cache import BoundedStore, cache_info, clear_cache
from vep_exact.cycle_moduli import moduli


def _sweep(m, g):
    r = moduli(m, g)
    return r, dict(ai.LAST_STATS)


def test_second_sweep_reuses_the_fit_and_gives_identical_digits():
    m = Material(1.0, 0.2, PowerLaw(1.0, 2.5))
    g = np.logspace(-1, 3, 3000)
    clear_cache()
    r1, s1 = _sweep(m, g)
    r2, s2 = _sweep(m, g)
    assert not s1["cached"] and s2["cached"]
    assert r1.method == r2.method == "interpolated"
    for f in ("storage", "loss", "error_estimate", "U_m"):
        assert np.array_equal(getattr(r1, f), getattr(r2, f))
    # and the result of a cleared cache is the same again (a fresh fit)
    clear_cache()
    r3, s3 = _sweep(m, g)
    assert not s3["cached"] and np.array_equal(r1.storage, r3.storage) and np.array_equal(r1.loss, r3.loss)


def test_interpolant_against_direct_within_its_estimate_after_reuse():
    m = Material(1.0, 0.0, Sin2(1.0))
    g = np.logspace(-1, 2, 2500)
    _sweep(m, g)
    r, s = _sweep(m, g)
    assert s["cached"]
    d = moduli(m, g, method="direct")
    assert np.all(np.abs(r.storage - d.storage) <= r.storage_error + d.storage_error)
    assert np.all(np.abs(r.loss - d.loss) <= r.loss_error + d.loss_error)


def test_a_different_sweep_or_material_is_fitted_anew():
    g = np.logspace(-1, 3, 2500)
    m1 = Material(1.0, 0.0, Linear(1.0, 0.25))
    m2 = Material(1.0, 0.0, Linear(1.0, 0.5))
    _sweep(m1, g)
    assert not _sweep(m2, g)[1]["cached"]
    assert not _sweep(m1, g * 1.001)[1]["cached"]
    assert _sweep(m1, g)[1]["cached"]
    # mu and eta do not enter the normalised moduli: the same fit serves them
    assert _sweep(Material(3.0, 1.0, Linear(1.0, 0.25)), g)[1]["cached"]


def test_stores_are_bounded_lru_and_registered():
    s = BoundedStore("test.bounded", 3)
    calls = []
    for k in [1, 2, 3, 1, 4, 5]:
        s.get(k, lambda k=k: calls.append(k) or k * 10)
    assert calls == [1, 2, 3, 4, 5]          # 1 was a hit
    assert s.get(1, lambda: -1) == 10         # 1 was used last before 4 and 5: 2 and 3 were dropped
    assert s.get(2, lambda: -2) == -2
    assert s.info()["size"] == 3
    assert s.get([1], lambda: "unhashable") == "unhashable"
    info = cache_info()
    for name in ("power_strain", "moduli_scalar.families", "amplitude_interpolant.fits", "test.bounded"):
        assert name in info
    moduli(Material(1.0, 0.0, PowerLaw(1.0, 3.5)), 1.5)
    assert cache_info()["power_strain"]["size"] >= 1
    clear_cache()
    assert all(v["size"] == 0 for v in cache_info().values())


def test_the_one_amplitude_path_is_the_same_with_and_without_its_store():
    m = Material(1.0, 0.1, PowerLaw(1.0, 2.5))
    a = moduli(m, 1.8)
    clear_cache()
    b = moduli(m, 1.8)
    assert a.storage == b.storage and a.loss == b.loss and float(a.error_estimate) == float(b.error_estimate)
