"""vep stress-cycle: the periodic stress-controlled cycle on the command line."""

import json
import math

import pytest

from vep_exact import Linear, Material
from vep_exact.cli import main
from vep_exact.stress_history import stress_oscillation
from vep_exact.stress_laos import stress_harmonics

MAT = ["--yield", "linear", "--U_Y", "1", "--U_y", "0.5", "--mu", "1", "--eta", "1"]


def run(capsys, *args):
    code = main(["stress-cycle", *MAT, *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_table_prints_the_samples_the_compliances_and_the_harmonics(capsys):
    code, out, _ = run(capsys, "--sigma0", "3", "--omega", "0.1", "--points", "8", "--harmonics", "3")
    assert code == 0
    r = stress_oscillation(Material(1.0, 1.0, Linear(1.0, 0.5)), 3.0, 0.1)
    h = stress_harmonics(r, nmax=3)
    assert f"# J' = {float(r.J1)!r}  J'' = {float(r.J2)!r}" in out
    assert f"harmonic 3: J'_n = {float(h.storage[1])!r}" in out
    assert "LAOStress (exact): J_M = " in out
    rows = [ln.split() for ln in out.splitlines() if ln and not ln.startswith("#") and ln.split()[0][0].isdigit()]
    assert len(rows) == 8
    t, s = float(rows[2][0]), float(rows[2][1])
    assert s == pytest.approx(3.0 * math.sin(0.1 * t), abs=1e-15)


def test_json_records_and_mp_digits(capsys):
    code, out, _ = run(capsys, "--sigma0", "0.8", "--omega", "2", "--points", "4", "--json", "--dps", "20")
    assert code == 0
    recs = json.loads(out)
    assert len(recs) == 4 and set(recs[0]) == {"t", "stress", "strain", "U"}
    assert len(recs[1]["t"].replace("-", "").replace(".", "")) >= 19   # every digit of the context


def test_laos_file_and_plot(tmp_path, capsys):
    import matplotlib  # noqa: F401  (the [test] extra installs it: missing, the test fails)
    out_file, png = tmp_path / "cycle.laos", tmp_path / "liss.png"
    code, _, _ = run(capsys, "--sigma0", "3", "--omega", "1", "--points", "16", "--format", "laos",
                     "--out", str(out_file), "--plot", str(png))
    assert code == 0 and png.stat().st_size > 1000
    lines = out_file.read_text().splitlines()
    assert lines[0].startswith("omega=1.0;sigma0=3.0;") and "time\tgamma\tsigma" in lines
    rows = [ln.split("\t") for ln in lines[lines.index("time\tgamma\tsigma") + 1:]]
    assert len(rows) == 16
    assert float(rows[4][2]) == pytest.approx(3.0, abs=1e-15)   # t = T/4


@pytest.mark.parametrize("args, msg", [
    (["--sigma0", "-1"], "sigma0"),
    (["--sigma0", "1", "--sigma-mean", "0.5", "--format", "laos"], "sigma-mean"),
    (["--sigma0", "1", "--sigma-mean", "x"], "sigma-mean"),
    (["--sigma0", "1", "--points", "1"], "points"),
    (["--sigma0", "1", "--harmonics", "0"], "harmonics"),
    (["--sigma0", "1", "--out", "x.laos"], "--out"),
    (["--sigma0", "1", "--format", "laos", "--json"], "json"),
    (["--sigma0", "1", "--omega", "nan"], "omega"),
])
def test_bad_options_fail_in_one_line(capsys, args, msg):
    code, out, err = run(capsys, *args)
    assert code == 2 and msg in err and err.count("\n") == 1


def test_mean_stress_prints_the_ratcheting(capsys):
    from vep_exact.stress_laos import stress_ratchet

    code, out, _ = run(capsys, "--sigma0", "2", "--sigma-mean", "0.5", "--omega", "1", "--points", "4")
    assert code == 0
    r = stress_ratchet(Material(1.0, 1.0, Linear(1.0, 0.5)), 0.5, 2.0, 1.0)
    assert f"# strain per cycle = {float(r.strain_per_cycle)!r}" in out
    assert "# ratchet rate = " in out
