"""LAOS analysis of the exact cycle: harmonics, Chebyshev measures, Lissajous curves, SRFS."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vep_exact.errors import InvalidParameter
from vep_exact.laos import harmonics, laos_measures, lissajous, plot_lissajous, srfs
from vep_exact.material import Material
from vep_exact.cycle import periodic_cycle
from vep_exact.cycle_moduli import moduli
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2

YFS = [Linear(1.0, 0.3), Heaviside(1.0), PowerLaw(1.0, 2), Sin2(1.0), PowerLaw(1.0, 1.5)]


@pytest.mark.parametrize("yf", YFS, ids=repr)
def test_first_harmonic_equals_moduli(yf):
    """Time-signal quadrature (laos) against the s-variable closed forms / quadrature (cycle_moduli)."""
    mat = Material(2.0, 0.3, yf)
    for g in [0.6, 2.5, 40.0]:
        h = harmonics(mat, g, omega=1.7, nmax=5)
        r = moduli(mat, g, omega=1.7)
        assert abs(h.storage[0] - r.storage) < 1e-11 * r.storage
        assert abs(h.loss[0] - r.loss) < 1e-11 * r.loss


def test_elastic_cycle_has_one_harmonic():
    h = harmonics(Material(1.0, 0.5, Linear(1.0, 0.5)), 0.4, omega=2.0, nmax=9)
    assert abs(h.storage[0] - 1.0) < 1e-13 and abs(h.loss[0] - 1.0) < 1e-13
    assert np.all(np.abs(h.storage[1:]) < 1e-13) and np.all(np.abs(h.loss[1:]) < 1e-13)
    assert abs(h.S) < 1e-12 and abs(h.T) < 1e-12


@pytest.mark.parametrize("yf", [Linear(1.0, 0.3), PowerLaw(1.0, 2), Heaviside(1.0)], ids=repr)
def test_series_measures_converge_to_closed_forms(yf):
    """Truncated Chebyshev sums (Ewoldt et al. 2008) approach the exact LAOS measures as nmax grows."""
    mat = Material(2.0, 0.3, yf)
    ex = {k: float(v) for k, v in laos_measures(mat, 2.5, omega=1.7).items()}
    h = harmonics(mat, 2.5, omega=1.7, nmax=301)
    assert abs(h.G_L - ex["G_L"]) < 2e-4 * ex["G_L"] + 1e-3 * (ex["G_M"] == 0)
    assert abs(h.eta_L - ex["eta_L"]) < 5e-4 * ex["eta_L"]
    assert abs(h.eta_M - ex["eta_M"]) < 5e-3 * ex["eta_M"]
    if ex["G_M"] > 0:
        assert abs(h.G_M - ex["G_M"]) < 2e-3 * ex["G_M"]


def test_exact_measures_against_finite_differences():
    """G'_M = d sigma'/d eps at 0 and eta'_L = sigma''(rate max)/rate max, from the sampled cycle."""
    mat = Material(2.0, 0.3, PowerLaw(1.0, 2))
    c = periodic_cycle(mat, 2.5, omega=1.7)
    ex = laos_measures(c)
    d = 1e-6
    Up = c.U_up(np.array([d, -d]))
    G_M_fd = 2.0 * (Up[0] - Up[1]) / (2 * d)  # mu (U_up(d) - U_up(-d))/(2d): sigma' slope
    assert abs(G_M_fd - float(ex["G_M"])) < 1e-8
    assert abs(float(ex["G_L"]) - 2.0 * float(c.U_m) / 2.5) < 1e-15


def test_lissajous_and_plot(tmp_path):
    c = periodic_cycle(Material(1.0, 0.1, Linear(1.0, 0.2)), 1.5)
    e, r, s = lissajous(c, points=64)
    assert e.shape == r.shape == s.shape == (64,)
    assert abs(np.max(e) - 1.5) < 1e-12
    import matplotlib  # noqa: F401 (a test dependency: fail, never skip)
    f = plot_lissajous(c, str(tmp_path / "l.png"), points=64)
    assert (tmp_path / "l.png").stat().st_size > 1000


def test_srfs_rescaling():
    """At fixed gamma0_dot = omega gamma the rescaled pulsation is U_Y/gamma (paper, SRFS paragraph)."""
    mat = Material(1.0, 0.08, Heaviside(0.2))
    out = srfs(mat, 0.5, [0.1, 1.0, 10.0])
    np.testing.assert_allclose(out["rescaled_omega"], 0.2 / out["gamma"], rtol=1e-15)
    for o, g, l in zip(out["omega"], out["gamma"], out["loss"]):
        assert abs(l - float(moduli(mat, g, omega=o).loss)) < 1e-15
    with pytest.raises(InvalidParameter):
        srfs(mat, 0.5, [0.0])
    with pytest.raises(InvalidParameter):
        srfs(mat, -1.0, [1.0])


def test_mp_harmonics_fast_and_mp_numbers_at_the_precision():
    """PowerLaw(0.2, 3.5) at dps = 20 (was 24 s per harmonic): a few seconds for all orders; G'_1, G''_1
    equal the moduli (s-variable quadrature, an independent route) to the working precision."""
    import time

    import mpmath

    mat = Material(1, "0.5", PowerLaw("0.2", "3.5"))
    t0 = time.process_time()
    h = harmonics(mat, "0.5", nmax=9, dps=20)
    elapsed = time.process_time() - t0
    assert elapsed < 12, elapsed
    assert all(isinstance(x, mpmath.ctx_mp_python._mpf) for x in list(h.storage) + list(h.loss) + [h.S, h.T])
    r = moduli(mat, "0.5", dps=20)
    assert abs(h.storage[0] - r.storage) < 1e-19 * r.storage
    assert abs(h.loss[0] - r.loss) < 1e-19 * r.loss


def test_mp_higher_harmonics_against_mpmath_quad_at_more_digits():
    """G'_3, G''_3, G'_5 at dps = 25 against mpmath's tanh-sinh quadrature of the same cycle at 35 digits."""
    from vep_exact.context import mp

    mat = Material(2, "0.3", Linear("1", "0.25"))
    h = harmonics(mat, "1.7", omega="1.3", nmax=5, dps=25)
    ctx = mp(35)
    c = periodic_cycle(mat, "1.7", omega="1.3", ctx=ctx)
    M = ctx.mp
    cuts = [-M.pi / 2] + sorted((c.omega * t for t in c.switch_times if -M.pi / 2 < c.omega * t < M.pi / 2),
                                key=float) + [M.pi / 2]

    def coef(k, trig):
        f = lambda th: c.sample(ctx.array([th / c.omega]))[3][0] * trig(k * th)  # noqa: E731
        return 2 * M.quad(f, cuts) / (M.pi * c.gamma)

    for k, i in ((3, 1), (5, 2)):
        assert abs(h.storage[i] - coef(k, M.sin)) < 1e-23
        assert abs(h.loss[i] - coef(k, M.cos)) < 1e-23


def test_cli_cycle_prints_mp_harmonics_with_all_digits(capsys):
    """vep cycle --dps 50: the harmonic lines carry 50 digits, equal to the moduli at 50 digits."""
    import mpmath

    from vep_exact.cli import main

    assert main(["cycle", "--yield", "heaviside", "--U_Y", "0.2", "--gamma", "0.5", "--dps", "50",
                 "--points", "2", "--harmonics", "3"]) == 0
    out = capsys.readouterr().out
    line = [ln for ln in out.splitlines() if ln.startswith("# harmonic 1:")][0]
    g1 = line.split("G'_n = ")[1].split()[0]
    assert len(g1.replace("0.", "", 1).lstrip("0")) >= 48
    r = moduli(Material(1, 0, Heaviside("0.2")), "0.5", dps=50)
    assert abs(r.ctx.mp.mpf(g1) - r.storage) < mpmath.mpf("1e-48")
