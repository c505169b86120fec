"""The algorithm layer of the contexts (vep_exact.algorithms): findroot, expand_bracket, series_sum."""

import math

import numpy as np
import pytest

from vep_exact.context import FLOAT64, mp
from vep_exact.errors import NoConvergence


@pytest.mark.parametrize("ctx", [FLOAT64, mp(30), mp(100)], ids=str)
def test_findroot_cube_root_to_the_last_digits(ctx):
    targets = ctx.array([2, 3, 10])
    x = ctx.findroot(lambda x: x ** 3 - targets, ctx.array([0, 0, 0]), ctx.array([2, 3, 10]),
                     df=lambda x: 3 * x ** 2)
    for xi, t in zip(x, [2, 3, 10]):
        exact = mp(ctx.dps * 2 + 10).mp.cbrt(t) if ctx.is_mp else t ** (1 / 3)
        assert abs(xi - exact) <= 8 * ctx.eps * abs(exact)


def test_findroot_decreasing_and_bisection_only_agree():
    f = lambda x: np.cos(x) - x  # noqa: E731
    newton = FLOAT64.findroot(f, 0.0, 1.0, df=lambda x: -np.sin(x) - 1, increasing=False)
    bisect = FLOAT64.findroot(f, 0.0, 1.0, increasing=False)
    assert abs(newton - 0.7390851332151607) <= 2e-16
    assert abs(bisect - newton) <= 4e-16


def test_findroot_keeps_to_the_bracket_when_newton_overshoots():
    # atan: Newton from far out diverges; the bracket turns each bad step into a bisection
    x = FLOAT64.findroot(np.arctan, -50.0, 20.0, df=lambda x: 1 / (1 + x * x), x0=19.0)
    assert abs(x) <= 1e-300


def test_findroot_cap_raises_naming_what():
    with pytest.raises(NoConvergence, match="my root"):
        FLOAT64.findroot(lambda x: x - 0.3, 0.0, 1.0, maxiter=3, what="my root")


def test_expand_bracket_then_root():
    f = lambda s: -np.expm1(s) - 0.5  # noqa: E731  decreasing, root log(1/2)
    lo = FLOAT64.expand_bracket(f, 0.0, np.array([-0.1]), increasing=False)
    assert f(lo[0]) > 0
    s = FLOAT64.findroot(f, lo, 0.0, df=lambda s: -np.exp(s), increasing=False)
    assert abs(s[0] - math.log(0.5)) <= 2e-16


def test_expand_bracket_gives_up():
    with pytest.raises(NoConvergence, match="bracket"):
        FLOAT64.expand_bracket(lambda s: -np.expm1(s) - 5, 0.0, -1.0, increasing=False, maxiter=20)


@pytest.mark.parametrize("ctx", [FLOAT64, mp(50)], ids=str)
def test_series_sum_exp_against_the_context(ctx):
    x = ctx.convert("0.5")
    total = ctx.series_sum(1 + 0 * x, lambda k: x / (k + 1))
    exact = ctx.exp(x)
    assert abs(total - exact) <= 4 * ctx.eps * exact


def test_series_sum_cap():
    with pytest.raises(NoConvergence, match="harmonic"):
        FLOAT64.series_sum(1.0, lambda k: (k + 1) / (k + 2), nmax=50, what="harmonic")
