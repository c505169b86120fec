"""Exact LAOS waveforms: samples, files, and their harmonics recomputed as another tool would.

Independent routes: a plain numpy FFT of the *written* samples (read back from the files), the
Lissajous area of the samples (G'' = loop area / (pi gamma^2)), a hand-built Heaviside cycle, and
the mp context at 30 digits.
"""

import math

import numpy as np
import pytest

from vep_exact.cli import main
from vep_exact.errors import InvalidParameter
from vep_exact.material import Material
from vep_exact.waveform import fft_harmonics, read_laos, read_waveform_csv, waveform
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2

MATERIALS = {
    "heaviside": Material(100.0, 15.0, Heaviside(0.2)),
    "linear": Material(100.0, 15.0, Linear(0.2, 0.1)),
    "power2": Material(1.7e3, 30.0, PowerLaw(0.045, 2)),
    "sin2": Material(100.0, 15.0, Sin2(0.2)),
}
GAMMA = {"heaviside": 1.0, "linear": 1.0, "power2": 0.2, "sin2": 0.5}


def _heaviside_stress_by_hand(mat, gamma, omega, t):
    """Heaviside periodic cycle built by hand: elastic from the last reversal, clipped at +-U_Y."""
    UY = mat.yield_function.U_Y
    mu, eta = float(mat.mu), float(mat.eta)
    th = (omega * np.asarray(t) + math.pi / 2) % (2 * math.pi) - math.pi / 2  # in [-pi/2, 3pi/2)
    eps = gamma * np.sin(omega * np.asarray(t))
    up = th <= math.pi / 2
    U = np.where(up, np.minimum(-UY + (eps + gamma), UY), np.maximum(UY - (gamma - eps), -UY))
    if gamma <= UY:
        U = eps
    return mu * U + eta * gamma * omega * np.cos(omega * np.asarray(t))


def test_heaviside_samples_match_hand_built_cycle():
    mat, g, om = MATERIALS["heaviside"], 1.0, 2.0
    w = waveform(mat, g, om, points_per_cycle=64, cycles=1)
    expected = _heaviside_stress_by_hand(mat, g, om, w.t)
    assert np.max(np.abs(np.asarray(w.stress, dtype=float) - expected)) < 1e-12 * 100


@pytest.mark.parametrize("name", list(MATERIALS))
@pytest.mark.parametrize("fmt", ["csv", "laos"])
def test_fft_of_written_samples_gives_the_exact_moduli(name, fmt, tmp_path):
    """G'_1, G''_1 by FFT of the file contents agree with the exact moduli to the sampling accuracy.

    The stress is continuous with a kink (Heaviside: a jump of d sigma/dt at the yield points),
    so the aliasing error of the discrete Fourier coefficients is O(N^-2): we check the bound
    |error| <= 40 max|sigma| / N^2 and that the error shrinks when N quadruples.
    """
    mat, g, om = MATERIALS[name], GAMMA[name], 1.5
    errs = []
    for N in (128, 512, 2048):
        w = waveform(mat, g, om, points_per_cycle=N, cycles=2)
        path = tmp_path / f"w{N}.{fmt}"
        w.write(path, fmt)
        if fmt == "csv":
            meta, t, strain, stress = read_waveform_csv(path)
            assert float(meta["gamma"]) == g and float(meta["omega"]) == om
        else:
            params, t, strain, stress = read_laos(path)
            assert params["gamma"] == g and params["omega"] == om and params["yield"] == mat.yield_function.kind
        assert t.size == 2 * N
        assert np.allclose(strain, g * np.sin(om * t), rtol=0, atol=1e-15 * g * 4)
        k, gp, gpp = fft_harmonics(t, stress, om, g, n_max=7)
        smax = float(np.max(np.abs(stress)))
        e = max(abs(gp[0] - float(w.storage)), abs(gpp[0] - float(w.loss)))
        if w.harmonics:  # the exact odd harmonics 1..7 (vep_exact.laos)
            hk = list(w.harmonics["k"])
            idx = [hk.index(kk) for kk in k]
            e = max(e, np.max(np.abs(gp - w.harmonics["Gp_k"][idx])), np.max(np.abs(gpp - w.harmonics["Gpp_k"][idx])))
        errs.append(e)
        assert e <= 40 * smax / N ** 2, (N, e, smax)
        # even harmonics vanish by the half-period antisymmetry sigma(t + T/2) = -sigma(t)
        c = np.fft.rfft(stress) / stress.size
        assert np.max(np.abs(c[4:2 * 7:4])) < 1e-12 * smax
    print(f"{name} {fmt}: harmonic (1..7) errors at N = 128, 512, 2048: {errs}")
    assert errs[2] < errs[0] / 4 or errs[2] < 1e-11 * smax


@pytest.mark.parametrize("name", list(MATERIALS))
def test_harmonics_present_and_higher_harmonics_by_fft(name):
    mat, g, om = MATERIALS[name], GAMMA[name], 1.0
    w = waveform(mat, g, om, points_per_cycle=4096, cycles=1, n_harmonics=9)
    assert list(w.harmonics["k"]) == [1, 3, 5, 7, 9]
    assert w.harmonics["Gp_k"][0] == pytest.approx(float(w.storage), rel=1e-10)
    assert w.harmonics["Gpp_k"][0] == pytest.approx(float(w.loss), rel=1e-10)
    k, gp, gpp = fft_harmonics(w.t, w.stress, om, g, n_max=9)
    scale = float(np.max(np.abs(w.stress))) / g
    assert np.max(np.abs(gp - w.harmonics["Gp_k"])) < 1e-5 * scale
    assert np.max(np.abs(gpp - w.harmonics["Gpp_k"])) < 1e-5 * scale
    assert abs(w.harmonics["Gp_k"][1]) > 1e-2 * scale  # a genuinely non-linear signal
    text = w.csv_text()
    assert "# harmonic 9:" in text and "LAOS measures, exact limits" in text and "T[n<=9]=" in text


@pytest.mark.parametrize("name", ["linear", "sin2", "heaviside"])
def test_chebyshev_coefficients_rebuild_the_elastic_and_viscous_stresses(name):
    """Ewoldt et al. (2008): sigma'(x) = gamma sum e_n T_n(x), x = strain/gamma, and
    sigma''(y) = gamma omega sum v_n T_n(y), y = rate/(gamma omega); sigma' and sigma'' are
    rebuilt from the samples alone (mean and half-difference at equal strain, opposite rate)."""
    from numpy.polynomial import chebyshev as C

    mat, g, om = MATERIALS[name], GAMMA[name], 1.3
    N = 2048
    w = waveform(mat, g, om, points_per_cycle=N, cycles=1, n_harmonics=61)
    s = np.asarray(w.stress, dtype=float)
    th = om * np.asarray(w.t, dtype=float)
    # the sample at T/2 - t has the same strain and the opposite rate; at -t the same rate, opposite strain
    j = np.arange(N)
    mirror_strain = (N // 2 - j) % N
    mirror_rate = (-j) % N
    sig_el = 0.5 * (s + s[mirror_strain])      # elastic stress as a function of strain
    sig_visc = 0.5 * (s + s[mirror_rate])      # viscous stress as a function of rate
    x = np.sin(th)
    y = np.cos(th)
    e = np.zeros(62)
    v = np.zeros(62)
    e[w.chebyshev["k"]] = w.chebyshev["e_k"]
    v[w.chebyshev["k"]] = w.chebyshev["v_k"]
    scale = float(np.max(np.abs(s)))
    err_e = np.max(np.abs(g * C.chebval(x, e) - sig_el)) / scale
    err_v = np.max(np.abs(g * om * C.chebval(y, v) - sig_visc)) / scale
    # without the (-1)^((n-1)/2) factor the reconstruction is wrong
    bad = np.zeros(62)
    bad[w.harmonics["k"]] = w.harmonics["Gp_k"]
    err_bad = np.max(np.abs(g * C.chebval(x, bad) - sig_el)) / scale
    print(f"{name}: Chebyshev reconstruction errors (61 terms): elastic {err_e:.2e}, viscous {err_v:.2e}; "
          f"with G'_n instead of e_n: {err_bad:.2e}")
    assert err_e < 2e-2 and err_v < 2e-2
    assert err_bad > 10 * err_e


@pytest.mark.parametrize("name", list(MATERIALS))
def test_lissajous_area_and_periodicity(name):
    mat, g, om = MATERIALS[name], GAMMA[name], 0.7
    N = 4096
    w = waveform(mat, g, om, points_per_cycle=N, cycles=2)
    s = np.asarray(w.stress, dtype=float)
    e = np.asarray(w.strain, dtype=float)
    # periodic from the first sample: cycle 2 repeats cycle 1; half-period antisymmetry
    assert np.allclose(s[N:], s[:N], rtol=0, atol=1e-12 * np.max(np.abs(s)))
    assert np.allclose(s[N // 2:N], -s[:N // 2], rtol=0, atol=1e-12 * np.max(np.abs(s)))
    # dissipated energy: loop area of (strain, stress) = pi gamma^2 G''   (eq. G''integral)
    ee = np.append(e[:N], e[0])
    ss = np.append(s[:N], s[0])
    area = np.sum(0.5 * (ss[1:] + ss[:-1]) * np.diff(ee))
    assert area / (math.pi * g * g) == pytest.approx(float(w.loss), rel=2e-5)


def test_custom_yield_function_waveform(tmp_path):
    """A user formula that coincides with PowerLaw(0.2, 3) below U_Y gives the same samples (slow path: few points)."""
    from vep_exact.families import custom
    mat = Material(100.0, 15.0, custom.CustomYield("Min(1, (Abs(U)/0.2)**3)"))
    w = waveform(mat, 0.5, 1.0, points_per_cycle=8, cycles=1, analysis=False)  # its moduli are slow quadratures
    assert w.storage is None and "Gp_exact" not in w.csv_text()
    p = tmp_path / "c.laos"
    w.write(p, "laos")
    params, t, strain, stress = read_laos(p)
    assert params["yield"] == "custom" and "Min(1, (Abs(U)/0.2)**3)" in p.read_text()
    ref = waveform(Material(100.0, 15.0, PowerLaw(0.2, 3)), 0.5, 1.0, points_per_cycle=8, cycles=1)
    assert np.allclose(stress, np.asarray(ref.stress, dtype=float), rtol=1e-9, atol=1e-9)


def test_mp_waveform_agrees_with_float64():
    mat = Material("100", "15", Linear("0.2", "0.1"))
    w64 = waveform(mat, 1.0, 2.0, points_per_cycle=16, cycles=1)
    wmp = waveform(mat, "1.0", "2.0", points_per_cycle=16, cycles=1, dps=30, n_harmonics=3)
    assert wmp.ctx.is_mp
    a = np.array([float(x) for x in wmp.stress])
    assert np.allclose(a, np.asarray(w64.stress, dtype=float), rtol=0, atol=1e-12 * 100)
    assert float(wmp.storage) == pytest.approx(float(w64.storage), rel=1e-13)
    # all digits written in mp
    line = wmp.csv_text().splitlines()[-1]
    assert len(line.split(",")[2].replace("-", "").replace(".", "")) >= 25


def test_laos_file_layout_follows_reptate(tmp_path):
    """RepTate's TXTColumnFile: line 1 parameters 'k=v;', optional header lines, column-name line, data."""
    w = waveform(MATERIALS["power2"], 0.2, 1.0, points_per_cycle=16, cycles=1)
    p = tmp_path / "x.laos"
    w.write(p, "laos")
    lines = p.read_text().splitlines()
    items = dict(kv.split("=", 1) for kv in lines[0].split(";") if kv)
    assert float(items["omega"]) == 1.0 and float(items["gamma"]) == 0.2
    # emulate RepTate's reader: the column-name line is the one containing all of time, gamma, sigma
    names = ["time", "gamma", "sigma"]
    col_line = first_data = None
    for i in range(1, len(lines)):
        if all(n in lines[i] for n in names):
            col_line = i
        elif all(_isnum(x) for x in lines[i].split()):
            first_data = i
            break
    assert col_line is not None and first_data == col_line + 1
    cols = lines[col_line].split()
    idx = [cols.index(n) for n in names]
    data = np.array([[float(r.split()[j]) for j in idx] for r in lines[first_data:]])
    assert data.shape == (16, 3)
    assert np.allclose(data[:, 2], np.asarray(w.stress, dtype=float), rtol=1e-15, atol=0)


def _isnum(s):
    try:
        float(s)
    except ValueError:
        return False
    return True


@pytest.mark.parametrize("kw,part", [
    ({"points_per_cycle": 2}, "points_per_cycle=2 must be between 4"),
    ({"points_per_cycle": 10.5}, "must be an integer"),
    ({"cycles": 0}, "cycles=0 must be between 1"),
    ({"points_per_cycle": 10**6, "cycles": 11}, "must be <= 1e7"),
])
def test_bad_sampling_parameters(kw, part):
    with pytest.raises(InvalidParameter, match=part):
        waveform(MATERIALS["linear"], 1.0, 1.0, **kw)


def test_bad_inputs_of_the_checking_tools(tmp_path):
    t = np.arange(8) * 2 * math.pi / 8
    with pytest.raises(InvalidParameter, match="at least 4"):
        fft_harmonics([], [], 1.0, 1.0)
    with pytest.raises(InvalidParameter, match="equal length"):
        fft_harmonics(t, t[:5], 1.0, 1.0)
    with pytest.raises(InvalidParameter, match="whole number of periods"):
        fft_harmonics(t[:6], t[:6], 1.0, 1.0)
    with pytest.raises(InvalidParameter, match="equally spaced"):
        fft_harmonics(t ** 2, t, 1.0, 1.0)
    with pytest.raises(InvalidParameter, match="Nyquist"):
        fft_harmonics(t, np.sin(t), 1.0, 1.0, n_max=5)
    with pytest.raises(InvalidParameter, match="gamma"):
        fft_harmonics(t, np.sin(t), 1.0, 0.0)
    for reader in (read_laos, read_waveform_csv):
        with pytest.raises(InvalidParameter, match="cannot be read"):
            reader(tmp_path / "missing")
    bad = tmp_path / "bad.laos"
    bad.write_text("omega=1;gamma=1;\ntime gamma sigma\n0 0 1\n1 x 2\n")
    with pytest.raises(InvalidParameter, match="line 4"):
        read_laos(bad)
    bad.write_text("t,strain,stress\n0,0,1\n1,2\n")
    with pytest.raises(InvalidParameter, match="line 3"):
        read_waveform_csv(bad)


def test_bad_scene_parameters():
    with pytest.raises(InvalidParameter, match="gamma"):
        waveform(MATERIALS["linear"], -1.0)
    with pytest.raises(InvalidParameter, match="omega"):
        waveform(MATERIALS["linear"], 1.0, 0.0)
    w = waveform(MATERIALS["linear"], 1.0, points_per_cycle=8)
    with pytest.raises(InvalidParameter, match="format"):
        w.write("/dev/null", "xlsx")


def test_cli_waveform(tmp_path, capsys):
    out = tmp_path / "w.laos"
    rc = main(["waveform", "--yield", "linear", "--U_Y", "0.2", "--U_y", "0.1", "--mu", "100", "--eta", "15",
               "--gamma", "1", "--omega", "1.5", "--points-per-cycle", "256", "--cycles", "2",
               "--format", "laos", "--out", str(out)])
    assert rc == 0
    params, t, strain, stress = read_laos(out)
    k, gp, gpp = fft_harmonics(t, stress, 1.5, 1.0, n_max=3)
    w = waveform(MATERIALS["linear"], 1.0, 1.5, points_per_cycle=8)
    assert gp[0] == pytest.approx(float(w.storage), rel=1e-3)
    assert main(["waveform", "--yield", "sin2", "--U_Y", "0.2", "--gamma", "0.3", "--points-per-cycle", "4"]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[-9] == "t,strain,stress"     # the default: two periods of 4 samples
    for bad in (["--gamma", "-1"], ["--gamma", "x"], ["--gamma", "1", "--points-per-cycle", "3"],
                ["--gamma", "1", "--points-per-cycle", "255"],
                ["--gamma", "1", "--format", "xls"], ["--gamma", "1", "--cycles", "two"]):
        assert main(["waveform", "--yield", "sin2", "--U_Y", "0.2"] + bad) == 2
        err = capsys.readouterr().err
        assert err.startswith("vep: error:") and err.count("\n") == 1
