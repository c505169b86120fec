"""Extreme scales and bad inputs of the oscillation scenes (cycle, moduli, LAOS files).

Independent routes: the same problem at scale 1 (the model depends on gamma/U_Y only), and the mp
context at 30 digits, whose numbers have no exponent limit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vep_exact.cycle import cycle_amplitude, periodic_cycle
from vep_exact.cycle_moduli import moduli
from vep_exact.errors import InvalidParameter
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2
from vep_exact.material import Material
from vep_exact.waveform import read_laos, read_waveform_csv

SMOOTH = [PowerLaw(1.0, 2), PowerLaw(1.0, 3.5), PowerLaw(1.0, 0.3), Sin2(1.0), Linear(1.0, 0.5),
          Linear(1.0, 0.0), PowerLaw(1.0, 12.5)]


def _scaled(yf, s):
    if isinstance(yf, Linear):
        return Linear(yf.U_Y * s, yf.U_y * s)
    if isinstance(yf, PowerLaw):
        return PowerLaw(yf.U_Y * s, yf.n)
    return type(yf)(yf.U_Y * s)


@pytest.mark.parametrize("yf", SMOOTH + [Heaviside(1.0)], ids=repr)
def test_moduli_do_not_depend_on_the_absolute_scale(yf):
    """U_Y and gamma scaled together by 10^k, k = -300..300: the moduli of the problem at scale 1, within
    both error estimates and the rounding of gamma s / (U_Y s) (two ulp of the ratio, slope <= n + 2)."""
    g = np.array([1e-5, 0.3, 0.99, 1.7, 40.0, 1e6])
    ref = moduli(Material(1.0, 0.0, yf), g)
    n = float(getattr(yf, "n", 2.0))
    for k in range(-300, 301, 50):
        s = 10.0 ** k
        r = moduli(Material(1.0, 0.0, _scaled(yf, s)), g * s)
        cond = 4 * (n + 2) * 2.2e-16
        assert np.all(np.isfinite(r.storage)) and np.all(np.isfinite(r.loss))
        assert np.all(np.abs(r.storage - ref.storage) <= r.storage_error + ref.storage_error + cond * ref.storage)
        assert np.all(np.abs(r.loss - ref.loss) <= r.loss_error + ref.loss_error + cond * ref.loss)
        np.testing.assert_allclose(np.asarray(cycle_amplitude(Material(1, 0, _scaled(yf, s)), g * s)) / s,
                                   np.asarray(ref.U_m), rtol=cond + 1e-15)


def test_powers_of_two_scale_exactly():
    """A power-of-two scale gives the same floats (the evaluation is at U_Y in [1, 2))."""
    yf = PowerLaw(0.2, 2)
    g = np.array([1e-3, 0.19, 0.5, 30.0])
    ref = moduli(Material(1, 0, yf), g)
    for k in (-990, -400, 400, 990):
        r = moduli(Material(1, 0, PowerLaw(math.ldexp(0.2, k), 2)), np.ldexp(g, k))
        assert np.array_equal(r.storage, ref.storage) and np.array_equal(r.loss, ref.loss)
        assert np.array_equal(np.ldexp(np.asarray(r.U_m), -k), np.asarray(ref.U_m))


def test_the_probe_cases_of_the_scale():
    r = moduli(Material(1, 0, PowerLaw(0.2, 2)), 1e-200)
    assert float(r.storage) == 1.0
    a = moduli(Material(1, 0, PowerLaw(1e-150, 2)), 1e-155)
    b = moduli(Material(1, 0, PowerLaw(1.0, 2)), 1e-5)
    assert abs(float(a.loss) - float(b.loss)) <= 1e-15 * float(b.loss)
    r = moduli(Material(1, 0, Sin2(1e300)), 2e300)
    assert np.isfinite(float(r.storage)) and np.isfinite(float(r.loss))


@pytest.mark.parametrize("yf", SMOOTH + [PowerLaw(1.0, 0.05)], ids=repr)
def test_error_estimates_bound_the_error_over_the_float64_ratio_range(yf):
    """gamma/U_Y from 1e-300 to 1e300 in float64 against 30 digits: finite, and inside the estimates."""
    ratios = ["1e-300", "1e-160", "1e-80", "1e-40", "1e-12", "0.7", "1.3", "1e10", "1e100", "1e200", "1e300"]
    m = Material(1, 0, yf)
    a = moduli(m, [float(x) for x in ratios])
    b = moduli(m, ratios, dps=30)
    s30 = np.asarray(b.storage, dtype=float)
    l30 = np.asarray(b.loss, dtype=float)
    assert np.all(np.isfinite(a.storage)) and np.all(np.isfinite(a.loss))
    assert np.all(np.abs(a.storage - s30) <= a.storage_error)
    assert np.all(np.abs(a.loss - l30) <= a.loss_error)


@pytest.mark.parametrize("g,UY", [(1e300, 1e-300), (5e300, 1.0), (0.5, 1e301), (1e-300, 1e10)])
def test_a_ratio_outside_the_float64_range_is_refused_with_the_limit(g, UY):
    with pytest.raises(InvalidParameter, match=r"gamma/U_Y=.* must lie in \[1e-300, 1e\+300\] in float64"):
        moduli(Material(1, 0, Sin2(UY)), g)
    with pytest.raises(InvalidParameter, match="must lie in"):
        cycle_amplitude(Material(1, 0, PowerLaw(UY, 2)), g)


def test_the_same_ratios_work_at_high_precision():
    """gamma/U_Y = 1e600 at 20 digits: G''/mu -> (4/pi) U_Y/gamma (eq. ``Gsecondhigh``)."""
    r = moduli(Material(1, 0, Sin2("1e-300")), "1e300", dps=20)
    assert r.storage > 0
    assert abs(r.loss * r.ctx.convert("1e600") * r.ctx.pi / 4 - 1) < 1e-15


def test_sample_refuses_non_finite_times():
    c = periodic_cycle(Material(1, 0, PowerLaw(1.0, 2)), 0.5)
    for bad in ([math.nan, 1.0], [1.0, math.inf]):
        with pytest.raises(InvalidParameter, match="must be finite"):
            c.sample(bad)


@pytest.mark.parametrize("text,part", [
    ("omega=1;gamma=1;\ntime gamma sigma\n0 0 1\n1 nan 2\n", "line 4: .* must hold finite numbers"),
    ("omega=1;gamma=1;\ntime gamma sigma\n0 0 1\n1 inf 2\n", "line 4"),
    ("omega=-1;gamma=1;\ntime gamma sigma\n0 0 1\n", "line 1: omega=-1 must be > 0"),
    ("omega=abc;gamma=1;\ntime gamma sigma\n0 0 1\n", "line 1: omega='abc' is not a number"),
    ("omega=1;gamma=inf;\ntime gamma sigma\n0 0 1\n", "line 1: gamma='inf' must be finite"),
    ("omega=1;gamma=1;\ntime gamma sigma\n", "no data lines"),
    ("omega=1;gamma=1;\n# only comments\n", "no data lines"),
])
def test_read_laos_refuses_bad_files_naming_line_and_problem(tmp_path, text, part):
    p = tmp_path / "x.laos"
    p.write_text(text)
    with pytest.raises(InvalidParameter, match=part):
        read_laos(p)


def test_read_waveform_csv_refuses_non_finite_rows_and_empty_files(tmp_path):
    p = tmp_path / "w.csv"
    p.write_text("t,strain,stress\n0,0,1\n1,nan,2\n")
    with pytest.raises(InvalidParameter, match="line 3"):
        read_waveform_csv(p)
    p.write_text("# omega=1\nt,strain,stress\n")
    with pytest.raises(InvalidParameter, match="no data lines"):
        read_waveform_csv(p)


def test_general_power_law_above_its_table_precision_is_refused_with_the_limit():
    with pytest.raises(InvalidParameter, match=r"dps=400 must be <= 300 for the power law with n=1.5"):
        moduli(Material(1, 0, PowerLaw("0.2", "1.5")), "0.5", dps=400)


def test_generic_cycle_floor_at_more_than_308_digits():
    """log(64 eps) of the generic parametrisation's saturation check at 320 digits (eps < 1e-308)."""
    from vep_exact.cycle import _cycle_state
    from vep_exact.context import mp

    class _Lin(Linear):
        def moduli_parametrisation(self, ctx):  # the generic route of a family without closed forms
            from vep_exact.families.base import GenericParametrisation

            return GenericParametrisation(self, ctx)

    ctx = mp(320)
    st = _cycle_state(_Lin(1.0, 0.5), ctx.array(["0.8"]), ctx)
    exact = cycle_amplitude(Material(1, 0, Linear(1.0, 0.5)), "0.8", dps=320)
    assert abs(st.Um[0] - exact) < ctx.convert("1e-300")


@pytest.mark.parametrize("gamma", [np.float64(0.0), np.array([0.5, 0.0]), [np.float64(-1.0)], np.float64(math.nan)])
def test_messages_print_plain_numbers_not_numpy_reprs(gamma):
    with pytest.raises(InvalidParameter) as info:
        moduli(Material(1, 0, PowerLaw(1.0, 2)), gamma)
    assert "np." not in str(info.value) and "gamma=" in str(info.value)


@pytest.mark.parametrize("yf, gammas", [(PowerLaw(1.0, 100), [1e-3, 1.2e-3, 1.4e-3]),
                                        (PowerLaw(0.3, 7.3), [3e-39, 3e-37, 3e-34]),
                                        (Sin2(2.0), [2e-150, 2e-100, 2e-80])], ids=repr)
def test_small_ratio_band_by_the_first_order_law_matches_30_digits(yf, gammas):
    """Where G'' is a normal float64 but its loss integral underflows, the first-order law (exact there to
    a relative (gamma/U_Y)^n) gives G', G'' and U_m within their estimates of the 30-digit values."""
    from vep_exact import Material
    from vep_exact.cycle_moduli import moduli

    m = Material(1.0, 0.0, yf)
    r = moduli(m, gammas)
    r30 = moduli(m, [repr(float(g)) for g in gammas], dps=30)
    for a, b, e in zip(r.loss, r30.loss, r.loss_error):
        assert abs(float(a) - float(b)) <= e and e <= 64 * 2.2e-16 * float(b)
    for a, b, e in zip(r.storage, r30.storage, r.storage_error):
        assert abs(float(a) - float(b)) <= e
