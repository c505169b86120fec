"""The library's LAOS files analysed as MITlaos-type tools analyse them (Ewoldt, Hosoi & McKinley,
J. Rheol. 52, 1427 (2008); the MITlaos procedure): the signal resampled on an equally spaced grid, cut
to whole cycles at the sign changes of the strain, Fourier-analysed by FFT relative to the strain's
phase, and the LAOS measures formed from the odd harmonics up to a highest order.  The trimmer below is
written here from that published procedure; it reads the written ``.laos`` text, not the arrays."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2
from vep_exact.errors import InvalidParameter
from vep_exact.laos import harmonics, laos_measures
from vep_exact.waveform import waveform


def read_laos_text(text):
    """(omega, gamma, t, strain, stress) of a .laos text: parameters on line 1, '#' comments, the column
    line, numeric rows."""
    lines = text.splitlines()
    params = dict(item.split("=", 1) for item in lines[0].split(";") if "=" in item)
    body = [ln for ln in lines[1:] if ln and not ln.startswith("#") and not ln.startswith("time")]
    a = np.array(" ".join(body).split(), dtype=float).reshape(-1, 3)
    return float(params["omega"]), float(params["gamma"]), a[:, 0], a[:, 1], a[:, 2]


def mitlaos(t, strain, stress, nmax=15):
    """G'_k, G''_k (k odd <= nmax), I_3/I_1, S, T by zero-crossing trimming, resampling and FFT."""
    # resampled on an equally spaced grid over the recorded span
    tu = np.linspace(t[0], t[-1], len(t))
    x = np.interp(tu, t, strain)
    y = np.interp(tu, t, stress)
    # indices just after each sign change of the strain
    cross = np.nonzero(np.sign(x[:-1]) != np.sign(x[1:]))[0] + 1
    L = len(cross)
    assert L > 2, "fewer than three zero crossings: no whole cycle can be cut"
    stop = cross[-1] if L % 2 else cross[-2]
    ncyc = (L - 1) // 2 if L % 2 else (L - 2) // 2
    x, y = x[cross[0]:stop], y[cross[0]:stop]
    if len(x) % 2:
        x, y = x[:-1], y[:-1]
    n = len(x)
    X = np.fft.fft(x) / n
    Y = np.fft.fft(y) / n
    # a harmonic k: a cos + b sin as the complex number b + i a = 2 i conj(F) ... written as 2 (-Im F + i Re F)
    def cplx(F, k):
        f = F[k * ncyc]
        return complex(-2 * f.imag, 2 * f.real)
    zs = cplx(X, 1)
    g0, phi = abs(zs), math.atan2(zs.imag, zs.real)   # strain = g0 sin(theta' + phi)
    ks = np.arange(1, nmax + 1, 2)
    Gs, Gl = [], []
    for k in ks:
        z = cplx(Y, k) * complex(math.cos(k * phi), -math.sin(k * phi)) / g0
        Gs.append(z.real)
        Gl.append(z.imag)
    Gs, Gl = np.array(Gs), np.array(Gl)
    sign = (-1.0) ** ((ks - 1) // 2)
    G_M, G_L = np.sum(ks * Gs), np.sum(Gs * sign)
    eM, eL = np.sum(ks * Gl * sign), np.sum(Gl)        # times omega: the ratio S, T needs none
    return {"k": ks, "Gp": Gs, "Gpp": Gl, "ncyc": ncyc, "I31": math.hypot(Gs[1], Gl[1]) / math.hypot(Gs[0], Gl[0]),
            "S": (G_L - G_M) / G_L, "T": (eL - eM) / eL if eL != 0 else 0.0}


YFS = [Linear(0.2, 0.05), PowerLaw(0.2, 2), Sin2(0.2)]
RATIOS = [0.15, 1.5, 4.0, 12.0]      # gamma/U_Y: elastic or barely plastic, and three plastic amplitudes
OMEGAS = np.geomspace(0.013, 97.0, 40)
NS = [1024, 1152, 1280, 1536]   # 1024 is the default; below it the FFT aliases harmonic N - 1 above 1e-6


@pytest.mark.parametrize("yf", YFS, ids=repr)
def test_mitlaos_trimmer_reproduces_the_default_laos_file(yf):
    """40 omega x 4 N x 4 amplitudes: G'_1 to 1e-6 relative, I_3/I_1 and the 15-harmonic S, T to 1e-6."""
    worst = {"G1": 0.0, "I31": 0.0, "S": 0.0, "T": 0.0}
    for r in RATIOS:
        g = r * yf.U_Y
        for N in NS:
            for om in OMEGAS:
                mat = Material(100.0, 3.0, yf)
                w = waveform(mat, g, float(om), points_per_cycle=N)   # the default: 2 cycles, 15 harmonics
                buf = io.StringIO()
                w.write(buf, "laos")
                omega, gamma, t, strain, stress = read_laos_text(buf.getvalue())
                a = mitlaos(t, strain, stress)
                assert a["ncyc"] == 1
                worst["G1"] = max(worst["G1"], abs(a["Gp"][0] / float(w.storage) - 1))
                worst["I31"] = max(worst["I31"], abs(a["I31"] - float(w.harmonics["intensity"][1])))
                worst["S"] = max(worst["S"], abs(a["S"] - float(w.truncated["S"])))
                worst["T"] = max(worst["T"], abs(a["T"] - float(w.truncated["T"])))
    assert all(v < 1e-6 for v in worst.values()), worst


# ------------------------------------------------------------------ regressions of the file layout and measures
def test_default_waveform_has_two_cycles_on_the_half_step_grid():
    """Defaults: K = 2 periods, t_j = (j + 1/2) T/N, no sample within sin(pi/N) gamma of a zero crossing."""
    w = waveform(Material(100.0, 3.0, PowerLaw(0.2, 2)), 0.5, 2.5)
    N, T = w.points_per_cycle, 2 * math.pi / 2.5
    assert w.cycles == 2 and N == 1024 and len(w.t) == 2 * N
    np.testing.assert_allclose(w.t, (np.arange(2 * N) + 0.5) * T / N, rtol=1e-15, atol=0)
    assert np.min(np.abs(w.strain)) >= 0.5 * math.sin(math.pi / N) * (1 - 1e-12)
    text = w.laos_text()
    assert "t_j = (j + 1/2) T/N" in text.splitlines()[2]
    assert "sampling=t_j = (j + 1/2) T/N" in w.csv_text()


def test_odd_points_per_cycle_is_refused():
    with pytest.raises(InvalidParameter, match="must be even"):
        waveform(Material(1.0, 0.0, Linear(1.0, 0.5)), 2.0, points_per_cycle=255)


def test_header_names_exact_limits_and_truncated_sums_apart():
    """Power law n = 2 at gamma/U_Y = 50: exact T = 1 (eta = 0), the 15-harmonic sum gives T < 0; the file
    states both, and the trimmer on a finely sampled file reproduces the truncated value, not the limit."""
    mat = Material(1.0, 0.0, PowerLaw(0.2, 2))
    w = waveform(mat, 10.0, 1.0, points_per_cycle=8192)
    assert abs(float(w.chebyshev["T"]) - 1.0) < 1e-15
    assert float(w.truncated["T"]) < -0.1 and w.truncated["n_max"] == 15
    text = w.laos_text()
    exact = [ln for ln in text.splitlines() if ln.startswith("# LAOS measures, exact limits")]
    trunc = [ln for ln in text.splitlines() if ln.startswith("# LAOS measures from the odd harmonics n = 1, 3, ..., 15")]
    assert len(exact) == 1 and len(trunc) == 1 and "T[n<=15]=" in trunc[0] and "[n<=" not in exact[0]
    _, _, t, strain, stress = read_laos_text(text)
    a = mitlaos(t, strain, stress)
    assert abs(a["T"] - float(w.truncated["T"])) < 1e-6 and abs(a["S"] - float(w.truncated["S"])) < 1e-6


def test_heaviside_switch_on_zero_strain_gives_half_slope_and_zero_S():
    """gamma = 2 U_Y: the switch sits at eps = 0; G'_M = mu/2 (the symmetric slope of sigma'), S = 0."""
    mat = Material(100.0, 0.0, Heaviside(0.2))
    ex = laos_measures(mat, 0.4)
    assert float(ex["G_M"]) == 50.0 and float(ex["S"]) == 0.0
    from vep_exact.cycle import periodic_cycle

    c = periodic_cycle(mat, 0.4)
    d = 1e-7
    U = c.U_up(np.array([d, -d]))
    assert abs(100.0 * (U[0] - U[1]) / (2 * d) - 50.0) < 1e-6        # mu (U_up(d) - U_up(-d))/(2 d)
    h = harmonics(mat, 0.4, nmax=301)
    assert abs(h.G_M - 50.0) < 0.5 and abs(h.S) < 1e-2               # the series converges to the same rule
    assert float(laos_measures(Material(100, 0, Heaviside("0.2")), "0.4", dps=30)["G_M"]) == 50.0


@pytest.mark.parametrize("dps", [None, 25])
def test_elastic_cycle_T_and_S_are_zero_not_rounding_noise(dps):
    """Material(100, 0, Heaviside(0.2)) at gamma = 0.1, omega = 2.5: eta'_L is rounding noise, T = 0."""
    mat = Material(100.0, 0.0, Heaviside(0.2))
    h = harmonics(mat, 0.1, omega=2.5, nmax=15, dps=dps)
    assert float(h.T) == 0.0 and float(h.S) == 0.0
    ex = laos_measures(mat, 0.1, omega=2.5, dps=dps)
    assert float(ex["T"]) == 0.0 and float(ex["S"]) == 0.0
    # a genuinely viscous elastic cycle: eta'_L = eta'_M = eta, T = 0 without cancellation noise
    h = harmonics(Material(100.0, 2.0, Heaviside(0.2)), 0.1, omega=2.5, nmax=15)
    assert float(h.T) == 0.0 and abs(h.eta_L - 2.0) < 1e-12
