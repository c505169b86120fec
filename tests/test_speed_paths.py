"""The one-amplitude float64 path (vep_exact.moduli_scalar) against the array path and against mpmath.

Independent routes: the array path of cycle_moduli (vectorised root finder, ``ctx.quad``) on the same
amplitude, and the mp path at 30 digits; the fast path must agree with both within its error estimate.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.cycle_moduli import moduli
from vep_exact.moduli_scalar import scalar_moduli

FAMILIES = [
    Heaviside(1.0), Heaviside("0.3"), Linear(1.0, 0.5), Linear(2.5, 0.0), PowerLaw(1.0, 1), PowerLaw(0.7, 2),
    Sin2(1.0), Sin2(3.0), PowerLaw(1.0, 2.5), PowerLaw(1.0, 0.5), PowerLaw(1.0, 7), PowerLaw(0.2, 13.3),
    PowerLaw(0.2, 3.5), PowerLaw(0.2, 0.3), PowerLaw(1.0, 1.8), PowerLaw(1.0, 50),
]

# ratios gamma/U_Y: elastic, just plastic, the knee, large amplitude, deep saturation, the float64 extremes
RATIOS = [1e-3, 0.3, 0.5000001, 0.7, 1.0, 1.3, 1.8, 4.0, 50.0, 1e5, 1e12, 1e40, 1e250]
# the small-ratio band of cycle_moduli (the first-order law, G'' a normal number, its integral not)
SMALL = {1.0: [1e-150, 1e-250], 2.0: [1e-100, 1e-140], 0.5: [1e-200, 1e-300], 7.0: [1e-33, 1e-40],
         2.5: [1e-70, 1e-120], 3.5: [1e-55, 1e-90], 0.3: [1e-240, 1e-300]}


def _material(yf):
    return Material(2.0, 0.3, yf)


def _fast(m, g, omega=1.0):
    with warnings.catch_warnings():
        warnings.simplefilter("error")   # no silent overflow or invalid operation on the fast path
        out = scalar_moduli(m, g, omega)
    assert out is not None, "the fast path must take this call"
    return out


def _grid():
    for yf in FAMILIES:
        UY = float(yf.U_Y)
        for r in RATIOS:
            yield yf, r * UY
        n = float(getattr(yf, "n", 2.0 if isinstance(yf, Sin2) else 1.0))
        if getattr(yf, "U_y", 0.0) in (0, 0.0, "0"):
            for r in SMALL.get(n, []):
                yield yf, r * UY


@pytest.mark.parametrize("yf, g", list(_grid()), ids=lambda v: repr(v))
def test_fast_path_equals_array_path(yf, g):
    m = _material(yf)
    f = _fast(m, g, 1.5)
    a = moduli(m, [g], omega=1.5)
    storage, loss, err, Um, e1, e2 = f[2], f[3], float(f[4]), f[5], float(f[7]), float(f[8])
    assert abs(storage - a.storage[0]) <= e1 + a.storage_error[0]
    assert abs(loss - a.loss[0]) <= e2 + a.loss_error[0]
    assert err == max(e1, e2)
    assert abs(Um - a.U_m[0]) <= 1e-12 * abs(a.U_m[0]) + 1e-300
    # the estimates are of the same size (neither path claims much more than the other)
    assert e1 <= 8 * a.storage_error[0] + 1e-300 and a.storage_error[0] <= 8 * e1 + 1e-300


MP_CASES = [(yf, r * float(yf.U_Y)) for yf in FAMILIES for r in (0.7, 1.8, 50.0, 1e12)]
MP_CASES += [(PowerLaw(1.0, 2), 1e-100), (Sin2(1.0), 1e-120), (Linear(1.0, 0.0), 1e-200), (PowerLaw(1.0, 2.5), 1e200)]
# the general power law at U_Y = 0.2 (gamma = 0.3: both ends of the integral; 1.8: the end s_m left out, its
# rest counted; 50: the integral truncated at an integer depth), just plastic, the small-ratio band, large amplitudes
MP_CASES += [(PowerLaw(0.2, n), g) for n in (2.5, 3.5, 0.3, 1.3, 50.0)
             for g in (0.2000001, 0.21, 0.3, 0.5, 1.8, 50.0, 2e4, 1e30)]
MP_CASES += [(PowerLaw(1.0, 2.5), 1e-80), (PowerLaw(1.0, 3.5), 1e-60), (PowerLaw(1.0, 0.3), 1e-250)]


@pytest.mark.parametrize("yf, g", MP_CASES, ids=lambda v: repr(v))
def test_fast_path_against_mpmath(yf, g):
    m = _material(yf)
    f = _fast(m, g)
    ref = moduli(m, repr(g), dps=30)
    for val, err, exact in ((f[2], float(f[7]), ref.storage), (f[3], float(f[8]), ref.loss)):
        assert abs(val - float(exact)) <= err, (val, float(exact), err)
        # the estimate is honest but not vacuous: at most ~1000 ulp of the value
        assert err <= 1e-12 * abs(float(exact)) + 1e-300


@pytest.mark.parametrize("n", [2.5, 3.5, 0.3, 1.3, 1.8, 50.0, 13.3])
def test_refitted_pieces_against_mpmath(n):
    """f0 of the refitted float64 pieces (power_strain.float_pieces), at the quadrature's points and in the root
    solve, against phi(x) = x 2F1(1, 1/n; 1 + 1/n; x^n) at 30 digits (DLMF 15.4), within the stated error."""
    import mpmath

    from vep_exact.moduli_scalar import _cached_family

    _, fam = _cached_family(PowerLaw(1.0, n))
    s = -np.concatenate([np.logspace(-7, np.log10(380.0), 400), [math.log(2), 0.5, 1.0, 2.0]])
    L, w = fam.L_nodes(s)
    bound = fam.pieces["error"] + fam.rel_error + 8 * 2.0 ** -52
    assert fam.pieces["error"] < 16 * 2.0 ** -52
    for k, sk in enumerate(s.tolist()):
        # x^n near 1 keeps its distance v = 1 - x^n ~ n e^s to 1 only with |s|/ln 10 more digits
        with mpmath.workdps(30 + int(-sk / math.log(10))):
            nn = mpmath.mpf(n)
            x = -mpmath.expm1(mpmath.mpf(sk))
            exact = float(x * mpmath.hyp2f1(1, 1 / nn, 1 + 1 / nn, x ** nn))
        assert abs(L[k] / fam.UY - exact) <= bound * abs(exact), (sk, L[k] / fam.UY, exact)
        assert abs(fam.Lp(sk) / fam.UY - exact) <= bound * abs(exact), sk


def test_moduli_dispatches_scalars_to_the_fast_path():
    m = _material(Linear(1.0, 0.5))
    r = moduli(m, 1.8)
    f = _fast(m, 1.8)
    assert r.storage == f[2] and r.loss == f[3] and float(r.error_estimate) == float(f[4])
    assert isinstance(r.storage, np.float64) and np.ndim(r.error_estimate) == 0
    assert r.method == "direct"


@pytest.mark.parametrize("args", [
    dict(gamma="1.8"), dict(gamma=[1.8]), dict(gamma=1.8, dps=20), dict(gamma=1.8, method="interpolated"),
    dict(gamma=True), dict(gamma=-1.0), dict(gamma=math.nan), dict(gamma=1.8, omega=-1.0),
])
def test_other_calls_take_the_array_path(args):
    m = _material(PowerLaw(1.0, 2))
    gamma = args.pop("gamma")
    omega = args.pop("omega", 1)
    assert scalar_moduli(m, gamma, omega, **args) is None


def test_bad_scalar_inputs_still_raise():
    from vep_exact import InvalidParameter

    m = _material(PowerLaw(1.0, 2))
    for bad in (-1.0, 0.0, math.inf, math.nan):
        with pytest.raises(InvalidParameter):
            moduli(m, bad)
    with pytest.raises(InvalidParameter):
        moduli(m, 1e-310)   # gamma/U_Y outside the float64 range of the cycle


# ------------------------------------------------------------------ the Heaviside sweep
HV_G = np.concatenate([np.logspace(-3, 299, 4000), [1.0, 1 + 2.0 ** -52, 1 - 2.0 ** -53, 1 + 1e-9, 2.0, 2 - 1e-12,
                                                      16.0, 16.5, 17.0]])


@pytest.mark.parametrize("yf", [Heaviside(1.0), Heaviside("0.3"), Heaviside(1e-200)], ids=repr)
@pytest.mark.parametrize("mu, eta", [(1.0, 0.0), (2.0, 0.3)])
def test_heaviside_sweep_equals_array_path(yf, mu, eta):
    from vep_exact.moduli_scalar import fast_moduli

    m = Material(mu, eta, yf)
    g = HV_G * float(yf.U_Y)
    g = g[g / float(yf.U_Y) <= 1e300]
    assert fast_moduli(m, g, 1.5) is not None
    r = moduli(m, g, omega=1.5)
    a = moduli(m, list(g), omega=1.5)   # a list: the array path of cycle_moduli
    assert np.all(np.abs(r.storage - a.storage) <= r.storage_error + a.storage_error)
    assert np.all(np.abs(r.loss - a.loss) <= r.loss_error + a.loss_error)
    assert np.array_equal(r.U_m, a.U_m)
    assert np.array_equal(r.error_estimate, np.maximum(r.storage_error, r.loss_error))
    assert r.storage.shape == g.shape and r.method == "direct"


def test_heaviside_sweep_against_mpmath():
    m = Material(2.0, 0.3, Heaviside(1.0))
    g = np.concatenate([[1 + 2.0 ** -52, 1 + 1e-9, 1.2, 2 - 1e-12, 2.0, 16.3, 16.4, 1e3, 1e8, 1e200],
                        np.logspace(-1, 30, 60)])
    r = moduli(m, g)
    ref = moduli(m, [repr(float(v)) for v in g], dps=30)
    for k in range(len(g)):
        assert abs(r.storage[k] - float(ref.storage[k])) <= r.storage_error[k], g[k]
        assert abs(r.loss[k] - float(ref.loss[k])) <= r.loss_error[k], g[k]


def test_heaviside_sweep_shapes_and_refusals():
    from vep_exact import InvalidParameter

    m = Material(1.0, 0.0, Heaviside(1.0))
    g = np.logspace(-1, 2, 200).reshape(10, 20)
    r = moduli(m, g)
    assert r.storage.shape == (10, 20) and r.error_estimate.shape == (10, 20)
    for bad in (np.nan, -1.0, np.inf):
        gb = np.logspace(-1, 2, 200)
        gb[7] = bad
        with pytest.raises(InvalidParameter):
            moduli(m, gb)


# ------------------------------------------------------------------ a grid per family against mpmath, relative
GRID_FAMILIES = [Linear(1.0, 0.5), Linear(2.5, 0.0), PowerLaw(1.0, 1), PowerLaw(0.7, 2), Sin2(1.0), Sin2(3.0),
                 PowerLaw(1.0, 2.5), PowerLaw(0.2, 0.3)]
GRID_RATIOS = [1e-290, 1e-200, 1e-120, 0.02, 0.3, 0.6, 0.9, 1.05, 1.4, 2.0, 3.0, 7.0, 20.0, 100.0, 1e3, 1e5, 1e8]


@pytest.mark.parametrize("yf", GRID_FAMILIES, ids=repr)
def test_fast_path_within_4e_15_of_mpmath(yf):
    """G' and G'' of the one-amplitude path within 4e-15 relative of the mp path at 30 digits, over amplitudes
    from the elastic range through the knee to deep saturation (mu = 2, eta = 0.3, omega = 1.5)."""
    m = _material(yf)
    for r in GRID_RATIOS:
        if r < 1e-3 and float(getattr(yf, "U_y", 0)) != 0:
            continue   # elastic there, and the array path's small-ratio band (no small-amplitude law with U_y > 0)
        g = r * float(yf.U_Y)
        f = _fast(m, g, 1.5)
        ref = moduli(m, repr(g), omega=1.5, dps=30)
        for val, exact in ((f[2], ref.storage), (f[3], ref.loss)):
            assert abs(val - float(exact)) <= 4e-15 * abs(float(exact)), (r, val, float(exact))
