"""Bad or extreme inputs of the Python API probed from outside: no confident wrong answer.

Each class of defect has its test, named after what it checks: a refusal is one line naming the value as
the user wrote it, the rule and the limit; a number is right at every absolute scale (the model depends on
U/U_Y and sigma/(mu U_Y) only) or refused naming the limit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vep_exact import CustomYield, Heaviside, InvalidParameter, Linear, Material, PowerLaw, leg
from vep_exact.context import MAX_DPS, as_context, mp
from vep_exact.errors import MAX_POINTS, check_count, check_positive, check_range, check_real, check_size, shown


def _one_line(exc):
    msg = str(exc.value)
    assert "\n" not in msg
    return msg


# ---- the validation layer
def test_messages_show_numpy_scalars_as_the_numbers_they_hold():
    with pytest.raises(InvalidParameter) as exc:
        check_positive("gamma", np.float64(0.0))
    assert _one_line(exc) == "gamma=0.0 must be > 0"
    assert shown(np.float32(2.5)) == "2.5" and shown("1e-400") == "'1e-400'"


def test_strings_are_checked_exactly_not_through_a_float():
    assert check_positive("U_Y", "1e-400") == 0.0          # positive, although it rounds to 0.0
    for bad, rule in (("-1e-400", "> 0"), ("0e5", "> 0"), ("inf", "finite"), ("nan", "finite"), ("x", "real")):
        with pytest.raises(InvalidParameter, match=rule):
            check_positive("U_Y", bad)
    with pytest.raises(InvalidParameter, match="beyond the float range"):
        check_real("x", "1e400")


def test_heaviside_of_a_string_below_the_float_range_at_high_precision():
    yf = Heaviside("1e-400")
    U = leg(yf, 0, "3e-400", dps=50)                        # loads to U_Y = 1e-400 exactly
    assert U == mp(50).mpf("1e-400")
    U = leg(yf, 0, "0.5e-400", dps=50)
    assert U == mp(50).mpf("0.5e-400")


def test_check_range_names_the_bound_broken():
    with pytest.raises(InvalidParameter) as exc:
        check_range("n", 300, 1, 200)
    assert _one_line(exc) == "n=300 must be <= 200"
    with pytest.raises(InvalidParameter, match="must be > 0"):
        check_range("x", 0, 0, lo_open=True)


def test_sizes_are_capped_with_the_limit_named():
    with pytest.raises(InvalidParameter) as exc:
        check_count("strain", MAX_POINTS + 1)
    assert str(MAX_POINTS) in _one_line(exc)
    assert check_size("strain", [1.0, 2.0]) == [1.0, 2.0]


# ---- precision: the user's limit, not the library's guard digits
def test_dps_limit_names_the_digits_the_user_asked():
    with pytest.raises(InvalidParameter) as exc:
        leg(Heaviside(1.0), 0, 1.0, dps=MAX_DPS + 1)
    assert _one_line(exc) == f"dps={MAX_DPS + 1} must be <= {MAX_DPS}"
    with pytest.raises(InvalidParameter, match=f"dps <= {MAX_DPS}"):
        as_context(mp(MAX_DPS + 1))


def test_dps_at_the_limit_is_accepted():
    # the user may ask MAX_DPS digits; the library's working contexts may carry guard digits above them
    U = leg(PowerLaw(1, 2), 0, 1, ctx=mp(MAX_DPS))
    m = mp(MAX_DPS).mp
    assert abs(U - m.tanh(1)) < m.mpf(10) ** -(MAX_DPS - 2)


def test_custom_precision_is_capped_with_the_limit_named():
    from vep_exact.families.custom import MAX_CUSTOM_DPS

    yf = CustomYield("Min(1, Abs(U)/0.3)")
    with pytest.raises(InvalidParameter) as exc:
        leg(yf, 0, "0.03", dps=MAX_CUSTOM_DPS + 1)
    assert f"at most {MAX_CUSTOM_DPS} digits" in _one_line(exc)


# ---- the custom family: messages and scale
def test_custom_h_never_reaching_one_shows_how_far_it_stays():
    with pytest.raises(InvalidParameter) as exc:
        CustomYield("Abs(U)/(1e-10 + Abs(U))")
    msg = _one_line(exc)
    assert "1 - h(1e+06) = 1.0e-16" in msg and "= 1.0)" not in msg


@pytest.mark.parametrize("formula, rule", [
    ("Min(1, Abs(U)*1e-10000)", "at least 1e-300"),
    ("Min(1, Abs(U)*1e4000)", "at most 1e300"),
    ("Min(1, Abs(U)*1e-200*1e-200)", "1e-300 .. 1e300"),
    ("Min(1, Abs(U)*10**(-400))", "beyond 1e+-300"),
])
def test_custom_numbers_beyond_the_range_are_refused_naming_it(formula, rule):
    with pytest.raises(InvalidParameter) as exc:
        CustomYield(formula)
    msg = _one_line(exc)
    assert rule in msg and "int_max_str_digits" not in msg


@pytest.mark.parametrize("scale", ["1e-140", "1e-100", "1e-30", "0.3", "1e5"])
def test_custom_leg_is_scale_free(scale):
    """U(eps) = U_Y (1 - exp(-eps/U_Y)) for h = |U|/U_Y at every U_Y, float64 and mp (against the closed form)."""
    yf = CustomYield(f"Min(1, Abs(U)/{scale})")
    x = float(scale)
    assert yf.U_Y == x and yf.U_y == 0
    exact = -math.expm1(-0.1)
    assert leg(yf, 0, 0.1 * x) / x == pytest.approx(exact, rel=4e-16)
    m = mp(40).mp
    U = leg(yf, 0, m.mpf(scale) / 10, dps=40)
    assert abs(U / m.mpf(scale) + m.expm1(m.mpf("-0.1"))) < m.mpf(10) ** -37


def test_custom_shear_at_a_tiny_scale_is_positive_and_saturates():
    yf = CustomYield("Min(1, Abs(U)/1e-100)")
    assert leg(yf, 0, 0.1) == pytest.approx(1e-100, rel=1e-15)    # saturated at U_Y, not -1e-75


def test_custom_saturation_below_the_float_range_is_refused_naming_the_limit():
    with pytest.raises(InvalidParameter, match="must be >= 1e-150"):
        CustomYield("Min(1, Abs(U)/1e-200)")


# ---- enormous requests: refused up front with the limit named (no memory, no time spent)
def _huge(n):
    """A request of n strains that costs nothing to build (a broadcast view)."""
    return np.broadcast_to(np.float64(0.5), (n,))


@pytest.mark.parametrize("call", [
    lambda n: leg(Linear(1.0, 0.3), 0.0, _huge(n)),
    lambda n: __import__("vep_exact").imposed_shear(Material(1, 0, Linear(1.0, 0.3)), _huge(n)),
    lambda n: __import__("vep_exact").startup(Material(1, 1, Linear(1.0, 0.3)), 1.0, _huge(n)),
    lambda n: __import__("vep_exact").flow_curve(Material(1, 1, Linear(1.0, 0.3)), _huge(n)),
    lambda n: __import__("vep_exact").strain_history(Linear(1.0, 0.3), range(n)),
    lambda n: __import__("vep_exact.creep").creep.creep(Material(1, 1, Linear(1.0, 0.3)), 0.5, _huge(n)),
], ids=["leg", "imposed_shear", "startup", "flow_curve", "strain_history", "creep"])
def test_enormous_requests_are_refused_naming_the_limit(call):
    with pytest.raises(InvalidParameter) as exc:
        call(10 ** 7)
    assert f"at most {MAX_POINTS}" in _one_line(exc)


def test_stress_history_steps_are_capped():
    from vep_exact.stress_history import MAX_STEPS, stress_history

    with pytest.raises(InvalidParameter, match=f"at most {MAX_STEPS}"):
        stress_history(Material(1, 1, Linear(1.0, 0.3)), [(k, 0.1) for k in range(MAX_STEPS + 1)], [1.0])


def test_non_finite_strain_message_shows_the_value():
    with pytest.raises(InvalidParameter) as exc:
        leg(Linear(1.0, 0.3), 0.0, np.float64("nan"))
    assert _one_line(exc) == "increment=nan must be finite"


# ---- float64's range for numbers given exactly
@pytest.mark.parametrize("value, rounds_to", [("1e-400", "0.0"), ("-1e-400", "-0.0"), ("1e400", "inf"),
                                              ("-2e308", "-inf")])
def test_float64_refuses_an_exact_number_outside_its_range(value, rounds_to):
    from vep_exact.context import FLOAT64

    with pytest.raises(InvalidParameter) as exc:
        FLOAT64.convert(value)
    msg = _one_line(exc)
    assert repr(value) in msg and "float64 range" in msg and rounds_to in msg and "dps" in msg
    # an mp context reads the same string exactly
    assert mp(30).convert(value) != 0


def test_float64_takes_an_exact_zero_and_numbers_in_range():
    from fractions import Fraction

    from vep_exact.context import FLOAT64

    assert FLOAT64.convert("0") == 0 and FLOAT64.convert("-0.0e-500") == 0 and FLOAT64.convert("1e-310") == 1e-310
    with pytest.raises(InvalidParameter, match="~1e-400"):
        FLOAT64.convert(Fraction(1, 10 ** 400))
    with pytest.raises(InvalidParameter, match="'1e-999'"):
        FLOAT64.convert(np.array(["1", "1e-999"], dtype=object))


def test_the_readme_states_the_digit_limits_the_code_enforces():
    import pathlib
    import re

    from vep_exact.context import MIN_DPS
    from vep_exact.cycle_moduli import MAX_MODULI_DPS
    from vep_exact.families.custom import MAX_CUSTOM_DPS
    from vep_exact.families.power_strain import MAX_TABLE_DPS

    text = " ".join(pathlib.Path(__file__).parents[1].joinpath("README.md").read_text().split())
    m = re.search(r"--dps N` computes at N digits \((\d+) to (\d+); at most (\d+) for the power law with n other "
                  r"than 1 and 2, .*? and (\d+) for a custom formula; `vep moduli` at most (\d+) for every yield "
                  r"function but Heaviside", text)
    assert m and tuple(map(int, m.groups())) == (MIN_DPS, MAX_DPS, MAX_TABLE_DPS, MAX_CUSTOM_DPS, MAX_MODULI_DPS)
    with pytest.raises(InvalidParameter, match=str(MAX_TABLE_DPS)):
        from vep_exact import Material, PowerLaw, moduli

        moduli(Material(1, 0, PowerLaw(0.2, 1.5)), "0.5", dps=MAX_TABLE_DPS + 1)
