"""The moduli at hundreds of digits: speed, digits, error estimates beyond the float64 exponent range.

Independent routes: mpmath's own Gauss-Legendre nodes, exact Fractions of the tan series, the same
moduli at 20 more digits, and closed forms written here from the paper (Heaviside's G' and G'';
Linear's loss integral (2 mu/(pi gamma^2)) int_{U_y}^{U_m} U h/(1-h) dU in elementary functions).
"""

from __future__ import annotations

import time

import mpmath
import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2, moduli
from vep_exact.context import mp
from vep_exact.cycle_moduli import MAX_MODULI_DPS
from vep_exact.errors import InvalidParameter


def _one_line(exc):
    msg = str(exc.value)
    assert "\n" not in msg
    return msg


def test_fixed_point_gauss_legendre_nodes_match_mpmath_calc_nodes():
    from mpmath.calculus.quadrature import GaussLegendre

    from vep_exact.quadrature import _mp_nodes

    for dps, degree in [(20, 1), (20, 2), (60, 4), (120, 5)]:
        ctx = mp(dps)
        m = ctx.mp
        x, w = _mp_nodes(ctx, degree)
        ref = sorted(((a + 1) / 2, b / 2) for a, b in GaussLegendre(m).calc_nodes(degree, m.prec))
        mine = sorted(zip(x, w))
        assert len(mine) == len(ref) == 3 * 2 ** (degree - 1)
        tol = m.mpf(10) ** -(dps - 1)
        assert max(abs(a[0] - b[0]) for a, b in zip(ref, mine)) < tol
        assert max(abs(a[1] - b[1]) for a, b in zip(ref, mine)) < tol


def test_gauss_legendre_rule_of_320_digits_is_fast_and_exact_on_polynomials():
    from vep_exact.quadrature import _mp_nodes

    ctx = mp(320)
    m = ctx.mp
    _mp_nodes.cache.pop((320, 7), None)
    t0 = time.perf_counter()
    x, w = _mp_nodes(ctx, 7)          # 192 nodes (mpmath's calc_nodes: ~10 s)
    assert time.perf_counter() - t0 < 5
    for k in (0, 7, 200, 383):        # degree <= 2n - 1 integrated exactly: int_0^1 x^k = 1/(k+1)
        assert abs(sum(wi * xi ** k for xi, wi in zip(x, w)) - m.mpf(1) / (k + 1)) < m.mpf(10) ** -315


def test_sin2_series_coefficients_in_mp_match_the_exact_fractions():
    from vep_exact.families.sin2 import _tan_series_coeff_mp, _tan_series_coeffs

    m = mp(80).mp
    for n, c in zip(range(2, 42), _tan_series_coeffs(41)):
        ref = m.mpf(c.numerator) / c.denominator
        assert abs(_tan_series_coeff_mp(m, n) - ref) <= m.mpf(10) ** -78 * ref


def test_sin2_small_amplitude_series_in_mp_agrees_with_twenty_more_digits():
    # k U_m < 0.5: the loss integral by the tan series (coefficients from mpmath's Bernoulli numbers)
    yf = Material(1, 0, Sin2("0.2"))
    r = moduli(yf, ["0.02", "0.05"], dps=60)
    ref = moduli(yf, ["0.02", "0.05"], dps=80)
    for a, b, e in zip(r.loss, ref.loss, r.loss_error):
        assert 0 < e < 1e-55 and abs(a - b) <= e


def test_linear_moduli_at_320_digits_agree_with_340_digits_and_the_loss_closed_form():
    mat = Material(1, 0, Linear("0.2", "0.1"))
    t0 = time.perf_counter()
    r = moduli(mat, "0.5", dps=320)
    assert time.perf_counter() - t0 < 30           # was 26 s of mpmath Gauss nodes alone
    ref = moduli(mat, "0.5", dps=340)
    for field, err in (("storage", r.storage_error), ("loss", r.loss_error), ("U_m", r.error_estimate)):
        d = abs(getattr(r, field) - getattr(ref, field))
        assert d <= err, (field, d, err)
    # the error estimates are mp numbers of the size of the last digits (float64 read them ~1e-321 or 0)
    for e in (r.error_estimate, r.storage_error, r.loss_error):
        assert isinstance(e[()], type(r.storage)) and mpmath.mpf("1e-330") < e[()] < mpmath.mpf("1e-310")
    # G''/mu = (2/(pi gamma^2)) int_{U_y}^{U_m} U (U - U_y)/(U_Y - U) dU, at the 340-digit U_m
    m = mpmath.MPContext()
    m.dps = 340
    A, Uy, Um, g = m.mpf("0.2"), m.mpf("0.1"), m.mpf(ref.U_m), m.mpf("0.5")
    integral = -((Um ** 2 - Uy ** 2) / 2 + (A - Uy) * (Um - Uy)) + A * (A - Uy) * m.log((A - Uy) / (A - Um))
    assert abs(r.loss - 2 * integral / (m.pi * g * g)) <= r.loss_error


@pytest.mark.parametrize("dps", [400, 1000, 5000])
def test_heaviside_error_estimates_beyond_305_digits_are_nonzero_bounds(dps):
    r = moduli(Material(1, 0, Heaviside("0.2")), "0.5", dps=dps)
    m = mpmath.MPContext()
    m.dps = dps + 20
    x = 4 * m.asin(m.sqrt(m.mpf("0.2") / m.mpf("0.5")))
    G1 = (x - m.sin(x)) / (2 * m.pi)
    G2 = 4 / m.pi * m.mpf("0.4") * (1 - m.mpf("0.4"))
    assert 0 < abs(r.storage - G1) <= r.storage_error < m.mpf(10) ** -(dps - 2)
    assert 0 < abs(r.loss - G2) <= r.loss_error < m.mpf(10) ** -(dps - 2)
    assert r.error_estimate == max(r.storage_error, r.loss_error)


def test_float64_error_estimates_stay_float64():
    r = moduli(Material(1, 0, PowerLaw(0.2, 2)), [0.3, 0.5])
    assert r.error_estimate.dtype == r.storage_error.dtype == r.loss_error.dtype == np.float64
    assert np.all(r.error_estimate > 0) and np.all(r.error_estimate < 1e-13)


def test_cli_prints_error_estimates_beyond_305_digits(capsys):
    import json

    from vep_exact.cli import main

    assert main(["moduli", "--yield", "heaviside", "--U_Y", "0.2", "--gamma", "0.5,0.7", "--dps", "400",
                 "--json"]) == 0
    recs = json.loads(capsys.readouterr().out)
    for rec in recs:
        assert mpmath.mpf("1e-405") < mpmath.mpf(rec["error_estimate"]) < mpmath.mpf("1e-398")
    assert main(["moduli", "--yield", "heaviside", "--U_Y", "0.2", "--gamma", "0.5", "--dps", "400", "--csv"]) == 0
    row = capsys.readouterr().out.splitlines()[-1].split(",")
    assert mpmath.mpf("1e-405") < mpmath.mpf(row[3]) < mpmath.mpf("1e-398")


@pytest.mark.parametrize("yf", [Sin2(0.2), PowerLaw(0.2, 2), PowerLaw(0.2, 1), Linear(0.2, 0.1)], ids=repr)
def test_moduli_beyond_the_digit_limit_are_refused_up_front_in_one_line(yf):
    t0 = time.perf_counter()
    with pytest.raises(InvalidParameter) as exc:
        moduli(Material(1, 0, yf), "0.5", dps=MAX_MODULI_DPS + 1)
    assert time.perf_counter() - t0 < 1
    assert _one_line(exc).startswith(f"dps={MAX_MODULI_DPS + 1} must be <= {MAX_MODULI_DPS} for the moduli")
    with pytest.raises(InvalidParameter, match=str(MAX_MODULI_DPS)):
        moduli(Material(1, 0, yf), ["0.5", "0.7"], dps=MAX_MODULI_DPS + 1, progress=True)


def test_tiny_threshold_and_amplitude_are_read_exactly():
    # scale invariance: U_Y = 1e-400, gamma = 1e-399 is the problem U_Y = 1, gamma = 10
    r = moduli(Material(1, 0, Heaviside("1e-400")), "1e-399", dps=30)
    ref = moduli(Material(1, 0, Heaviside(1)), 10, dps=30)
    assert abs(r.storage - ref.storage) <= r.storage_error and abs(r.loss - ref.loss) <= r.loss_error
    m = mpmath.MPContext()
    m.dps = 40
    assert abs(m.mpf(r.U_m) - m.mpf("1e-400")) < m.mpf("1e-429")
    r2 = moduli(Material(1, 0, Heaviside("1e-400")), "1e-399", omega="1e-400", dps=30)
    assert r2.storage == r.storage
    for bad in ("0", "-1e-400"):
        with pytest.raises(InvalidParameter, match="must be > 0"):
            moduli(Material(1, 0, Heaviside(1)), bad, dps=30)
        with pytest.raises(InvalidParameter, match="omega=.* must be > 0"):
            moduli(Material(1, 0, Heaviside(1)), 1, omega=bad, dps=30)
    with pytest.raises(InvalidParameter) as exc:   # float64 cannot hold it: the range named, not "> 0"
        moduli(Material(1, 0, Heaviside(1)), "1e-399")
    assert _one_line(exc).startswith("gamma='1e-399' is outside the float64 range")
