"""The command line probed from outside: bad paths, full disks, interruptions, negative values, ranges,
units and sizes.  Every failure is one line ``vep: error: ...`` with exit status 2 (130 on Ctrl-C),
no traceback, and no output file, partial or not."""

import json
import os
import subprocess
import sys

import pytest

from vep_exact.cli import main

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code, err, words=""):
    assert code == 2, err
    assert err.startswith("vep: error:") and err.count("\n") == 1 and "Traceback" not in err, err
    assert words in err, err


def vep(*argv, **kw):
    env = dict(os.environ, PYTHONPATH=ROOT)
    return subprocess.run([sys.executable, "-m", "vep_exact", *argv], capture_output=True, text=True, env=env,
                          **kw)


# ----------------------------------------------------------------------------- output paths, before any work
CYCLE = ["cycle", "--U_Y", "1", "--gamma", "2", "--points", "4"]


@pytest.mark.parametrize("name, words", [("x.xyz", "suffix must be .png, .pdf or .svg"),
                                         ("noext", "suffix must be"),
                                         ("", "empty")])
def test_plot_path_with_a_bad_suffix_is_refused_before_any_output(tmp_path, capsys, monkeypatch, name, words):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *CYCLE, "--plot", name)
    one_line_error(code, err, words)
    assert out == "" and os.listdir(tmp_path) == []


def test_plot_path_that_is_a_directory_is_refused_and_nothing_written_beside_it(tmp_path, capsys):
    d = tmp_path / "dd"
    d.mkdir()
    code, out, err = run(capsys, *CYCLE, "--plot", str(d))
    one_line_error(code, err, "is a directory")
    assert sorted(os.listdir(tmp_path)) == ["dd"] and out == ""


def test_cycle_plot_has_a_title_with_the_parameters(tmp_path, capsys, monkeypatch):
    import matplotlib  # noqa: F401  (the [test] extra installs it: missing, the test fails)
    import vep_exact.plotting as P

    titles = []
    real = P.lissajous_figure

    def spy(*a, **kw):
        titles.append(kw.get("title"))
        return real(*a, **kw)

    monkeypatch.setattr(P, "lissajous_figure", spy)
    path = tmp_path / "c.png"
    code, _, err = run(capsys, "cycle", "--yield", "linear", "--U_Y", "1", "--U_y", "0.5", "--gamma", "1.8",
                       "--eta", "0.3", "--points", "8", "--plot", str(path))
    assert code == 0, err
    assert path.stat().st_size > 0 and os.listdir(tmp_path) == ["c.png"]
    assert titles == ["linear (U_Y = 1, U_y = 0.5), mu = 1 Pa, eta = 0.3 Pa s, gamma = 1.8, omega = 1 rad/s"]


def test_derive_out_directory_is_refused(tmp_path, capsys):
    code, _, err = run(capsys, "derive", "--yield", "heaviside", "--out", str(tmp_path))
    one_line_error(code, err, "is a directory")


def test_derive_out_in_a_missing_directory_is_refused_not_created(tmp_path, capsys):
    target = tmp_path / "missing" / "x.tex"
    code, _, err = run(capsys, "derive", "--yield", "heaviside", "--out", str(target))
    one_line_error(code, err, "does not exist")
    assert not (tmp_path / "missing").exists()


def test_derive_out_needs_a_tex_suffix(tmp_path, capsys):
    code, _, err = run(capsys, "derive", "--yield", "heaviside", "--out", str(tmp_path / "x.txt"))
    one_line_error(code, err, ".tex")


def test_paper_out_that_is_a_file_is_refused(tmp_path, capsys):
    f = tmp_path / "existing"
    f.write_text("keep")
    code, _, err = run(capsys, "paper", "--quick", "--out", str(f))
    one_line_error(code, err, "is not a directory")
    assert f.read_text() == "keep"


def test_paper_bad_format_is_refused_before_any_file(tmp_path, capsys):
    out = tmp_path / "pp"
    code, _, err = run(capsys, "paper", "--quick", "--format", "png,bmp", "--out", str(out))
    one_line_error(code, err, "--format='bmp' must be one of png, pdf, svg")
    assert not out.exists()


def test_paper_out_in_a_missing_parent_is_refused(tmp_path, capsys):
    code, _, err = run(capsys, "paper", "--quick", "--out", str(tmp_path / "a" / "b"))
    one_line_error(code, err, "does not exist")
    assert not (tmp_path / "a").exists()


# ----------------------------------------------------------------------------- atomic writes
def test_an_interrupted_atomic_write_leaves_the_old_file_and_no_temporary(tmp_path):
    from vep_exact.outputs import atomic_file

    f = tmp_path / "fig.pdf"
    f.write_bytes(b"old")
    with pytest.raises(KeyboardInterrupt):
        with atomic_file(f, "wb") as fh:
            fh.write(b"partial")
            raise KeyboardInterrupt
    assert f.read_bytes() == b"old" and os.listdir(tmp_path) == ["fig.pdf"]


def test_ctrl_c_during_paper_exits_130_with_one_line_and_no_partial_file(tmp_path, capsys, monkeypatch):
    import matplotlib  # noqa: F401  (the [test] extra installs it: missing, the test fails)
    import vep_exact.plotting as P

    real = P.save_figure_file

    def interrupted(fig, path, fmt=None, dpi=150):
        if str(path).endswith(".pdf"):
            from vep_exact.outputs import atomic_file

            with atomic_file(path, "wb") as fh:   # half a PDF, then Ctrl-C
                fh.write(b"%PDF-1.4 trunc")
                raise KeyboardInterrupt
        return real(fig, path, fmt, dpi)

    monkeypatch.setattr(P, "save_figure_file", interrupted)
    out = tmp_path / "pp"
    code, _, err = run(capsys, "paper", "--quick", "--figure", "fig1_responses_from_rest", "--dpi", "40",
                       "--out", str(out))
    assert code == 130 and err.splitlines()[-1].startswith("vep: error: interrupted"), err
    assert "Traceback" not in err
    assert sorted(os.listdir(out)) == ["fig1_responses_from_rest.csv", "fig1_responses_from_rest.png"]


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_output_to_a_full_disk_is_one_line_exit_2():
    with open("/dev/full", "w") as full:
        p = subprocess.run([sys.executable, "-m", "vep_exact", "shear", "--U_Y", "1", "--strain", "0.1"],
                           stdout=full, stderr=subprocess.PIPE, text=True, env=dict(os.environ, PYTHONPATH=ROOT))
    assert p.returncode == 2 and p.stderr == "vep: error: cannot write the output: No space left on device\n"


# ----------------------------------------------------------------------------- argument parsing
def test_negative_values_are_read_as_values(capsys):
    code, out, err = run(capsys, "shear", "--U_Y", "1", "--strain", "-0.5,-0.1", "--json")
    assert code == 0, err
    assert [r["strain"] for r in json.loads(out)] == [-0.5, -0.1]
    code, out, err = run(capsys, "shear", "--U_Y", "1", "--strain", "-0.5", "--U0", "-0.25", "--json")
    assert code == 0, err and json.loads(out)[0]["U"] == -0.75


def test_a_formula_starting_with_minus_reaches_the_formula_check(capsys):
    code, _, err = run(capsys, "shear", "--yield", "custom", "--formula", "-Abs(U)", "--strain", "0.1")
    one_line_error(code, err, "h must be non-decreasing")


def test_a_mistyped_long_option_is_still_an_error(capsys):
    code, _, err = run(capsys, "shear", "--U_Y", "1", "--strain", "1", "--strian", "1")
    one_line_error(code, err, "--strian")


def test_help_metavars_and_examples_are_readable():
    p = vep("cycle", "--help")
    assert p.returncode == 0
    assert "--U_y NUMBER" in p.stdout and "--U_y U_Y" not in p.stdout and "--formula FORMULA" in p.stdout
    assert "\n    vep cycle --yield linear --U_Y 1 --U_y 0.5 --gamma 1.8 --points 16\n" in p.stdout


def test_creep_json_is_an_array_of_records(capsys):
    code, out, err = run(capsys, "creep", "--yield", "heaviside", "--U_Y", "0.05", "--mu", "100", "--eta", "10",
                         "--stress", "7", "--time", "0:2:5", "--json")
    assert code == 0, err
    recs = json.loads(out)
    assert isinstance(recs, list) and len(recs) == 5
    assert [r["time"] for r in recs] == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert {r["effective_viscosity"] for r in recs} == {35.0}


# ----------------------------------------------------------------------------- ranges, digits, units
def test_decimal_ranges_are_exact(capsys):
    code, out, _ = run(capsys, "shear", "--U_Y", "10", "--strain", "0:1:11", "--json")
    assert code == 0
    assert [r["strain"] for r in json.loads(out)] == [k / 10 for k in range(11)]
    assert "0.7000000000000001" not in out
    code, out, _ = run(capsys, "shear", "--U_Y", "10", "--strain", "-0.3:0.3:7", "--dps", "30", "--json")
    assert [r["strain"] for r in json.loads(out)][1] == "-0.2"


def test_digits_sets_printed_significant_digits(capsys):
    code, out, _ = run(capsys, "shear", "--yield", "power", "--U_Y", "0.2", "--strain", "0.5", "--digits", "4",
                       "--csv")
    assert code == 0 and out.splitlines()[2] == "0.5,0.1973,0.1973"
    code, out, _ = run(capsys, "shear", "--yield", "power", "--U_Y", "0.2", "--strain", "0.5", "--digits", "8",
                       "--dps", "40", "--json")
    assert json.loads(out)[0]["U"] == "0.19732286"
    code, _, err = run(capsys, "shear", "--U_Y", "1", "--strain", "1", "--digits", "0")
    one_line_error(code, err, "--digits=0")


@pytest.mark.parametrize("argv, units", [
    (["shear", "--U_Y", "1", "--strain", "0.5"], "# units: strain=1,U=1,stress=Pa"),
    (["moduli", "--U_Y", "1", "--gamma", "0.5"],
     "# units: gamma=1,storage_modulus=Pa,loss_modulus=Pa,error_estimate=Pa,U_m=1"),
    (["cycle", "--U_Y", "1", "--gamma", "0.5", "--points", "4"], "# units: t=s,strain=1,U=1,stress=Pa"),
    (["creep", "--U_Y", "1", "--stress", "0.5", "--eta", "1", "--time", "0,1"],
     "# units: time=s,U=1,strain_rate=1/s,strain=1"),
])
def test_csv_output_starts_with_a_units_line(capsys, argv, units):
    code, out, err = run(capsys, *argv, "--csv")
    assert code == 0, err
    assert out.splitlines()[0] == units


def test_eta_without_rate_in_shear_is_said(capsys):
    code, _, err = run(capsys, "shear", "--U_Y", "1", "--strain", "0.5", "--eta", "3")
    assert code == 0 and "--eta=3 has no effect without --rate" in err
    code, _, err = run(capsys, "shear", "--U_Y", "1", "--strain", "0.5", "--eta", "3", "--rate", "1")
    assert code == 0 and err == ""


# ----------------------------------------------------------------------------- sizes
def test_an_enormous_range_is_refused_with_the_limit_named(capsys):
    code, _, err = run(capsys, "shear", "--U_Y", "1", "--strain", "0:1:10000000")
    one_line_error(code, err, "count=10000000 must be between 1 and 200000")


def test_enormous_harmonics_are_refused_with_the_limit_named(capsys):
    code, _, err = run(capsys, "cycle", "--U_Y", "1", "--gamma", "2", "--harmonics", "1000000")
    one_line_error(code, err, "--harmonics=1000000 must be between 1 and 999")


# ----------------------------------------------------------------------------- files read and written
EXAMPLE = os.path.join(ROOT, "examples", "sweep.csv")


def test_waveform_out_with_the_wrong_suffix_is_refused_before_work(tmp_path, capsys):
    code, _, err = run(capsys, "waveform", "--U_Y", "1", "--gamma", "2", "--format", "laos",
                       "--out", str(tmp_path / "w.csv"))
    one_line_error(code, err, "the suffix must be .laos")
    assert os.listdir(tmp_path) == []


def test_waveform_out_is_written_whole(tmp_path, capsys):
    f = tmp_path / "w.csv"
    code, _, err = run(capsys, "waveform", "--U_Y", "1", "--gamma", "2", "--points-per-cycle", "8",
                       "--no-analysis", "--out", str(f))
    assert code == 0, err
    assert os.listdir(tmp_path) == ["w.csv"] and f.read_text().rstrip().splitlines()[-1].count(",") == 2


def test_fit_of_an_endless_file_is_refused_with_the_limit(capsys):
    if not os.path.exists("/dev/zero"):
        pytest.skip("needs /dev/zero")
    code, _, err = run(capsys, "fit", "/dev/zero")
    one_line_error(code, err, "larger than 64 MiB")


def test_fit_refuses_a_binary_file(tmp_path, capsys):
    f = tmp_path / "b.csv"
    f.write_bytes(b"strain,G',G''\n0.1\x00,1,2\n")
    code, _, err = run(capsys, "fit", str(f))
    one_line_error(code, err, "NUL bytes")


def test_the_shipped_example_sweep_is_fitted_back_to_its_parameters(capsys):
    code, out, err = run(capsys, "fit", EXAMPLE, "--yield", "power", "--fix", "n=2", "--json")
    assert code == 0, err
    p = json.loads(out)["params"]
    # written with 6 significant digits by vep moduli from mu=1700, eta=30, U_Y=0.045, n=2
    assert p["mu"] == pytest.approx(1700, rel=1e-5) and p["eta"] == pytest.approx(30, rel=1e-4)
    assert p["U_Y"] == pytest.approx(0.045, rel=1e-5)


def test_moduli_csv_is_read_back_by_fit_without_columns(tmp_path, capsys):
    code, out, err = run(capsys, "moduli", "--yield", "heaviside", "--U_Y", "0.05", "--mu", "100", "--eta", "2",
                         "--gamma", "1e-3:1:12:log", "--csv")
    assert code == 0, err
    f = tmp_path / "m.csv"
    f.write_text(out)
    from vep_exact.sweepio import read_sweep

    sw = read_sweep(str(f))
    assert len(sw) == 12 and sw.gamma[0] == 1e-3 and sw.Gp[0] == 100.0
    code, out, err = run(capsys, "fit", str(f), "--yield", "heaviside", "--json")
    assert code == 0, err
    assert json.loads(out)["params"]["U_Y"] == pytest.approx(0.05, rel=1e-6)


def test_fit_all_plot_draws_every_candidate(tmp_path, capsys, monkeypatch):
    import matplotlib  # noqa: F401  (the [test] extra installs it: missing, the test fails)
    import vep_exact.fitting.plot as FP

    drawn = []
    real = FP.plot_fits
    monkeypatch.setattr(FP, "plot_fits", lambda fits, path: drawn.append([f.yield_kind for f in fits])
                        or real(fits, path))
    png = tmp_path / "fit.png"
    code, _, err = run(capsys, "fit", EXAMPLE, "--yield", "all", "--plot", str(png))
    assert code == 0, err
    from vep_exact.families import builtin_kinds

    assert len(drawn) == 1 and sorted(drawn[0]) == sorted(builtin_kinds()) and drawn[0][0] == "power"
    assert os.listdir(tmp_path) == ["fit.png"] and png.stat().st_size > 0


def test_fit_plot_path_is_checked_before_the_fit(tmp_path, capsys):
    code, _, err = run(capsys, "fit", EXAMPLE, "--plot", str(tmp_path / "fit.bmp"))
    one_line_error(code, err, "suffix must be")


def test_fit_errors_speak_of_command_line_options():
    from vep_exact.commands.fit import _command_line_hint

    msg = _command_line_hint("no crossing; give a starting value start={'U_Y': ...} or fix U_Y")
    assert msg == "no crossing; fix it on the command line, e.g. --fix U_Y=0.05" and "start=" not in msg


@pytest.mark.parametrize("argv", [
    ("moduli", "--yield", "heaviside", "--U_Y", "0.05", "--gamma", "0.1,1"),
    ("creep", "--yield", "heaviside", "--U_Y", "0.05", "--mu", "100", "--eta", "10", "--stress", "7", "--time", "0:2:3"),
    ("shear", "--yield", "linear", "--U_Y", "1", "--U_y", "0.5", "--strain", "0.5,1,2"),
])
def test_json_units_wraps_the_array_of_records_with_a_unit_for_every_key(capsys, argv):
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    plain = json.loads(out)
    code, out, err = run(capsys, *argv, "--json-units")
    assert code == 0, err
    doc = json.loads(out)
    assert set(doc) == {"units", "records"} and doc["records"] == plain and isinstance(plain, list)
    assert set(doc["units"]) == set(plain[0]) and all(doc["units"].values())
