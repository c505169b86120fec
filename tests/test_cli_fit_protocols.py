"""``vep fit FILE... --protocol``: fits of every protocol from files, one JSON record with intervals.

The example files of examples/instruments are float64 forward solutions of Material(100, 0.5,
PowerLaw(0.2, 2)) printed to 17 digits (their README); a fit with n fixed at 2 must give the
material back.  Noisy data are made here from the library's forward paths and written as plain CSV.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from vep_exact.cli import main

EX = Path(__file__).resolve().parent.parent / "examples" / "instruments"
TRUE = {"mu": 100.0, "eta": 0.5, "U_Y": 0.2}


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _json(capsys, *argv):
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    return json.loads(out)


@pytest.mark.parametrize("name,protocol", [("creep.csv", "creep"), ("sweep.csv", "sweep"),
                                           ("startup.csv", "startup"), ("waveform.csv", "waveform"),
                                           ("recovery.csv", "recovery")])
def test_each_protocol_file_gives_the_material_back_with_intervals(capsys, name, protocol):
    rec = _json(capsys, "fit", EX / name, "--protocol", protocol, "--yield", "power", "--fix", "n=2", "--json")
    assert rec["yield_function"] == "power" and rec["interval"] == "profile" and rec["level"] == 0.95
    assert [d["protocol"] for d in rec["data_sets"]] == [protocol] * len(rec["data_sets"])
    for k, v in TRUE.items():
        assert rec[k] == pytest.approx(v, rel=1e-8), (k, rec)
        lo, hi = rec[f"{k}_interval"]
        # noise-free data: an interval of the width of the rounding of the data (its ends within a few ulp of
        # the estimate, on either side, where the residuals are rounding noise)
        assert lo <= rec[k] * (1 + 1e-12) and rec[k] * (1 - 1e-12) <= hi and (hi - lo) < 1e-6 * v
    assert rec["n_interval"] == [2.0, 2.0]


def test_a_flow_curve_says_what_it_does_not_identify(capsys):
    rec = _json(capsys, "fit", EX / "flow.csv", "--protocol", "flow", "--yield", "heaviside", "--json")
    assert rec["mu"] * rec["U_Y"] == pytest.approx(100 * 0.2, rel=1e-8)
    assert rec["eta"] == pytest.approx(0.5, rel=1e-8)
    assert {"mu", "U_Y"} <= set(rec["not_identified"])
    assert any("mu*U_Y" in n for n in rec["notes"])


def test_three_instrument_files_one_material(capsys):
    files = [EX / "trios_creep.txt", EX / "rheocompass_amplitude_sweep.csv", EX / "trios_laos.txt"]
    rec = _json(capsys, "fit", *files, "--yield", "power", "--fix", "n=2", "--interval", "covariance", "--json")
    assert sorted(d["protocol"] for d in rec["data_sets"]) == ["creep", "creep", "sweep", "waveform"]
    for k, v in TRUE.items():
        assert rec[k] == pytest.approx(v, rel=1e-8)


def _noisy_creep(path, seed, sigma=(10.0, 30.0)):
    from vep_exact import Material, PowerLaw
    from vep_exact.creep import creep

    rng = np.random.default_rng(seed)
    mat = Material(100.0, 0.5, PowerLaw(0.2, 2))
    t = np.linspace(0.0, 0.1, 30)
    rows = []
    for s in sigma:
        e = np.asarray(creep(mat, s, t).strain, dtype=float)
        e = e + 0.01 * np.sqrt(np.mean(e ** 2)) * rng.standard_normal(e.size)
        rows += [f"{float(a)!r},{float(b)!r},{s!r}" for a, b in zip(t, e)]
    path.write_text("time,strain,stress\n" + "\n".join(rows) + "\n")
    return path


def test_the_creep_contract_with_noise_intervals_cover_the_truth(capsys, tmp_path):
    """`vep fit creep.csv --protocol creep --yield heaviside --json`: each parameter under its name with
    ``<name>_interval``; with 1 % noise the profile intervals hold the truth (Heaviside data here)."""
    from vep_exact import Heaviside, Material
    from vep_exact.creep import creep

    rng = np.random.default_rng(3)
    mat = Material(100.0, 0.5, Heaviside(0.2))
    t = np.linspace(0.0, 0.1, 30)
    rows = []
    for s in (25.0, 40.0):
        e = np.asarray(creep(mat, s, t).strain, dtype=float)
        e = e + 0.01 * np.sqrt(np.mean(e ** 2)) * rng.standard_normal(e.size)
        rows += [f"{float(a)!r},{float(b)!r},{s!r}" for a, b in zip(t, e)]
    f = tmp_path / "creep.csv"
    f.write_text("time,strain,stress\n" + "\n".join(rows) + "\n")
    rec = _json(capsys, "fit", f, "--protocol", "creep", "--yield", "heaviside", "--json")
    for k, v in TRUE.items():
        lo, hi = rec[f"{k}_interval"]
        assert lo < rec[k] < hi and lo < v < hi, (k, rec[f"{k}_interval"])
        assert rec["identifiability"][k].startswith(f"{k}") or "identified" in rec["identifiability"][k]


def test_each_file_alone_on_two_processes_is_the_serial_result(capsys, tmp_path):
    files = [_noisy_creep(tmp_path / f"c{i}.csv", i) for i in range(3)]
    argv = ["fit", *files, "--protocol", "creep", "--yield", "power", "--fix", "n=2", "--each",
            "--interval", "covariance", "--json"]
    serial = _json(capsys, *argv)
    parallel = _json(capsys, *argv, "--jobs", "2")
    assert isinstance(serial, list) and len(serial) == 3
    assert serial == parallel
    assert [d["data_sets"][0]["file"] for d in serial] == [str(f) for f in files]


def test_plot_of_the_joint_fit(capsys, tmp_path):
    out = tmp_path / "fit.png"
    code, _, err = run(capsys, "fit", EX / "creep.csv", EX / "startup.csv", "--yield", "power", "--fix", "n=2",
                       "--interval", "covariance", "--plot", out)
    assert code == 0, err
    assert out.stat().st_size > 1000


@pytest.mark.parametrize("argv,words", [
    (["--protocol", "creep,flow"], "2 --protocol values for 1 files"),
    (["--protocol", "banana"], "--protocol 'banana'"),
    (["--protocol", "creep", "--level", "1.5"], "--level"),
    (["--protocol", "creep", "--yield", "all", "--each"], "--yield all"),
])
def test_bad_options_one_line(capsys, argv, words):
    code, out, err = run(capsys, "fit", EX / "creep.csv", *argv)
    assert code == 2 and err.startswith("vep: error:") and words in err and err.count("\n") == 1, err


def test_a_malformed_file_names_the_line(capsys, tmp_path):
    f = tmp_path / "bad.csv"
    f.write_text("time,strain,stress\n0,0,10\n0.1,abc,10\n")
    code, out, err = run(capsys, "fit", f, "--protocol", "creep")
    assert code == 2 and "line 3" in err and err.count("\n") == 1, err


def test_yield_all_ranks_every_family_on_joint_data(capsys):
    doc = _json(capsys, "fit", EX / "creep.csv", EX / "startup.csv", "--yield", "all", "--interval", "covariance",
                "--json")
    names = [r["name"] for r in doc["ranking"]]
    assert sorted(names) == ["heaviside", "linear", "power", "sin2"] and names[0] == "power"
    assert doc["best"]["yield_function"] == "power" and doc["best"]["aic"] == doc["ranking"][0]["aic"]
    assert doc["best"]["U_Y"] == pytest.approx(0.2, rel=1e-8)
