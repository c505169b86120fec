"""Readers of measured data files: formats, protocols, units, detection, errors, and the example files.

The example files (examples/instruments) hold forward solutions of one material; each is read and
its columns compared with the library's forward solution recomputed here from the columns it reads
(times, strain amplitudes, rates), so a reader that misplaces a column, a unit or a test fails.
"""

from __future__ import annotations

import importlib.util
import io
import math
from pathlib import Path

import numpy as np
import pytest

from vep_exact import Material, PowerLaw, flow_curve, moduli, recovery, startup, stress_oscillation
from vep_exact.creep import creep
from vep_exact.errors import InvalidParameter
from vep_exact.instruments import FORMATS, detect_format, read_measurements, read_measurements_text
from vep_exact.sweepio import Sweep, write_sweep
from vep_exact.waveform import waveform

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "instruments"
MATERIAL = Material(100.0, 0.5, PowerLaw(0.2, 2))
RTOL = 1e-12
GAMMA_NOTE = "engineering shear strain gamma"


def close(a, b, rtol=RTOL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = float(np.max(np.abs(b))) or 1.0
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= rtol * np.maximum(np.abs(b), 1e-3 * scale)))


def write(tmp_path, name, text, encoding="utf-8"):
    p = tmp_path / name
    p.write_bytes(text.encode(encoding))
    return p


def one(text, protocol=None, **kw):
    [m] = read_measurements_text(text, protocol, **kw)
    return m


# ----------------------------------------------------------------------------------------------- example files
def check_sweep(m):
    r = moduli(MATERIAL, m["gamma"], m["omega"][0])
    assert np.ptp(m["omega"]) == 0 and m["omega"][0] == pytest.approx(2 * math.pi, rel=1e-15)
    assert close(m["Gp"], r.storage) and close(m["Gpp"], r.loss)
    assert close(m["gamma"], np.logspace(-2, 0, 7))


def check_creep(ms, stresses=(10.0, 30.0)):
    got = []
    for m in ms:
        starts = [0] + [i + 1 for i in np.flatnonzero(np.diff(m["time"]) < 0)]
        for a, b in zip(starts, starts[1:] + [len(m)]):
            s = m["stress"][a:b]
            assert np.ptp(s) == 0
            assert close(m["strain"][a:b], creep(MATERIAL, s[0], m["time"][a:b]).strain)
            got.append(float(s[0]))
    assert got == pytest.approx(stresses, rel=1e-15)


def check_flow(m):
    assert close(m["stress"], flow_curve(MATERIAL, m["rate"]))


def check_waveform(m):
    w = waveform(MATERIAL, 0.5, m.conditions["omega"], points_per_cycle=32, cycles=1, analysis=False)
    assert close(m["time"], w.t) and close(m["strain"], w.strain) and close(m["stress"], w.stress)


@pytest.mark.parametrize("name, protocol, check", [
    ("trios_amplitude_sweep.txt", "sweep", lambda ms: check_sweep(ms[0])),
    ("rheocompass_amplitude_sweep.csv", "sweep", lambda ms: check_sweep(ms[0])),
    ("sweep.csv", "sweep", lambda ms: check_sweep(ms[0])),
    ("trios_creep.txt", "creep", check_creep),
    ("rheocompass_creep.csv", "creep", check_creep),
    ("creep.csv", "creep", check_creep),
    ("rheocompass_flow_curve.csv", "flow", lambda ms: check_flow(ms[0])),
    ("flow.csv", "flow", lambda ms: check_flow(ms[0])),
    ("trios_laos.txt", "waveform", lambda ms: check_waveform(ms[0])),
    ("waveform.csv", "waveform", lambda ms: check_waveform(ms[0])),
])
def test_example_files_give_back_the_material_forward_values(name, protocol, check):
    ms = read_measurements(EXAMPLES / name)
    assert {m.protocol for m in ms} == {protocol}
    check(ms)
    for m in ms:
        assert any(GAMMA_NOTE in n for n in m.notes)
        assert any(n.startswith(f"protocol {protocol} detected") for n in m.notes)
        assert m.source.endswith(name)


def test_the_example_files_are_what_the_generator_writes(tmp_path):
    spec = importlib.util.spec_from_file_location("_make_examples", EXAMPLES / "make_examples.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.main(tmp_path)
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == sorted(p.name for p in EXAMPLES.iterdir() if p.suffix in (".csv", ".txt")) and len(written) == 13
    for name in written:
        assert (tmp_path / name).read_bytes() == (EXAMPLES / name).read_bytes(), name


def test_example_recovery_startup_and_stress_waveform():
    [m] = read_measurements(EXAMPLES / "recovery.csv")
    assert m.protocol == "recovery" and set(m["stress"]) == {0.0, 30.0}
    assert close(m["strain"], recovery(MATERIAL, 30.0, 1.0, m["time"]).strain)
    [m] = read_measurements(EXAMPLES / "startup.csv")
    assert m.protocol == "startup" and m["time"][-1] == pytest.approx(2.0, rel=1e-15)   # ms read as s
    assert close(m["stress"], startup(MATERIAL, 0.5, m["time"])[1])
    [m] = read_measurements(EXAMPLES / "stress_waveform.csv")
    assert m.protocol == "stress_waveform" and m.conditions["omega"] == 2 * math.pi
    _, _, strain = stress_oscillation(MATERIAL, 30.0, m.conditions["omega"]).evaluate(m["time"])
    assert close(m["strain"], strain) and close(m["stress"], 30.0 * np.sin(2 * math.pi * m["time"]), 1e-14)


def test_example_units_are_stated_in_the_notes():
    [m] = read_measurements(EXAMPLES / "creep.csv")
    read = [n for n in m.notes if n.startswith("read ")][0]
    assert "[%] as strain (x 0.01)" in read and "[kPa] as stress (x 1000)" in read
    [m] = read_measurements(EXAMPLES / "rheocompass_amplitude_sweep.csv")
    assert any("'Frequency' [Hz] as omega (x 6.28318530718)" in n for n in m.notes)


def test_trios_skips_a_step_that_is_no_protocol_and_says_so():
    ms = read_measurements(EXAMPLES / "trios_creep.txt")
    assert [m.notes[0] for m in ms] == ["test 'Creep - 1'", "test 'Creep - 2'"]
    assert all("'Conditioning Sample - 1' (line 13)" in m.notes[-1] for m in ms)
    assert ms[0].lines[0] == 23          # the first "Data point" line of the step "Creep - 1"


def test_the_format_is_detected_from_the_content_not_the_extension(tmp_path):
    text = (EXAMPLES / "trios_laos.txt").read_text()
    p = write(tmp_path, "export.csv", text)
    assert detect_format(text) == "trios" and read_measurements(p)[0].protocol == "waveform"
    assert detect_format((EXAMPLES / "rheocompass_creep.csv").read_text(encoding="utf-16")) == "rheocompass"
    assert detect_format("time,strain,stress\n0,0,1\n") == "plain" and "plain" in FORMATS


def test_trios_decimal_commas_and_rheocompass_layout_variants(tmp_path):
    trios = ("Filename\tx.tri\n[step]\nStep name\tFlow sweep - 1\nNumber of points\t2\n"
             "Variables\tStep time\tShear rate\tStress\tStrain\n\ts\t1/s\tkPa\t%\n"
             "Data point\t1,5\t0,1\t0,02\t3\nData point\t3\t1\t0,03\t6\n")
    m = one(trios)
    assert m.protocol == "flow" and m["stress"].tolist() == [20.0, 30.0] and m["rate"].tolist() == [0.1, 1.0]
    rc = ("Project:;p\nTest:;t\nResult:;Creep\nInterval and data points:;1;2\n"
          "Interval data:;Point No.;Time;Shear Strain;Shear Stress\n;;[min];[1];[Pa]\n;1;0;0;5\n;2;0,5;0,1;5\n")
    m = one(rc)
    assert m.protocol == "creep" and m["time"].tolist() == [0.0, 30.0] and m["strain"].tolist() == [0.0, 0.1]
    bare = ("Project:\tTest\nInterval and data points:\t1\t3\nInterval data:\tTime\tShear Stress\tShear Strain\n"
            "\t[s]\t[Pa]\t[%]\n1.0\t100\t1.0\n2.0\t100\t2.0\n3.0\t100\t3.0\n")      # no point numbers
    m = one(bare)
    assert m.protocol == "creep" and m["strain"].tolist() == [0.01, 0.02, 0.03] and m["time"].tolist() == [1, 2, 3]


def test_semicolon_csv_with_decimal_commas():
    m = one("Time [s];Shear strain [%];Shear stress [Pa]\n0;0;12,5\n0,5;1,25;12,5\n")
    assert m.protocol == "creep" and m["time"].tolist() == [0.0, 0.5] and m["strain"].tolist() == [0.0, 0.0125]


# ----------------------------------------------------------------------------------------------- library files
def test_library_laos_sweep_and_waveform_files_are_read_by_their_readers(tmp_path):
    w = waveform(MATERIAL, 0.5, 3.0, points_per_cycle=16, cycles=1, analysis=False)
    w.write(tmp_path / "w.laos", format="laos")
    w.write(tmp_path / "w.csv")
    for name in ("w.laos", "w.csv"):
        [m] = read_measurements(tmp_path / name)
        assert m.protocol == "waveform" and m.conditions["omega"] == 3.0
        assert np.array_equal(m["stress"], w.stress) and np.array_equal(m["strain"], w.strain)
        assert any(GAMMA_NOTE in n for n in m.notes)
    [m] = read_measurements(tmp_path / "w.laos", strain_convention="tensor")
    assert np.array_equal(m["strain"], 2 * w.strain) and any("doubled" in n for n in m.notes)
    buf = io.StringIO()
    write_sweep(buf, Sweep([0.01, 0.1], [100.0, 50.0], [5.0, 10.0], [2.0, 2.0]), strain_unit="percent")
    p = write(tmp_path, "s.csv", buf.getvalue())
    assert detect_format(buf.getvalue()) == "sweep"
    [m] = read_measurements(p)
    assert m.protocol == "sweep" and m["gamma"].tolist() == [0.01, 0.1] and m["omega"].tolist() == [2.0, 2.0]
    with pytest.raises(InvalidParameter, match=r"s\.csv: a sweep file holds a sweep data set, not creep"):
        read_measurements(p, "creep")
    [m] = read_measurements_text("strain,G',G''\n1,kPa,kPa\n0.01,1,2\n", omega=1.0)   # a units line: a plain table
    assert m["Gp"].tolist() == [1000.0] and m["Gpp"].tolist() == [2000.0]


# ----------------------------------------------------------------------------------------------- units
@pytest.mark.parametrize("header, units, value, expect", [
    ("stress", "kPa", "2", 2000.0), ("stress", "MPa", "2", 2e6), ("stress", "mPa", "2", 2e-3),
    ("stress", "Pa", "2", 2.0), ("Stress (kPa)", None, "2", 2000.0), ("Shear Stress [MPa]", None, "1", 1e6),
])
def test_stress_units(header, units, value, expect):
    text = f"time,strain,{header}\n" + (f"s,1,{units}\n" if units else "") + f"0,0,{value}\n1,0.1,{value}\n"
    assert one(text)["stress"].tolist() == [expect, expect]


@pytest.mark.parametrize("unit, factor", [("s", 1.0), ("ms", 1e-3), ("min", 60.0), ("h", 3600.0)])
def test_time_units(unit, factor):
    assert one(f"time ({unit}),strain,stress\n0,0,1\n2,0.1,1\n")["time"].tolist() == [0.0, 2 * factor]


@pytest.mark.parametrize("column, unit, factor", [
    ("omega", "rad/s", 1.0), ("omega", "mrad/s", 1e-3), ("angular frequency", "Hz", 2 * math.pi),
    ("frequency", "Hz", 2 * math.pi), ("frequency", "", 2 * math.pi), ("frequency", "rad/s", 1.0),
    ("Angular frequency", "", 1.0), ("frequency", "mHz", 2e-3 * math.pi),
])
def test_pulsation_units_angular_frequency_versus_frequency(column, unit, factor):
    m = one(f"Oscillation strain,Storage modulus,Loss modulus,{column}\n%,Pa,Pa,{unit}\n1,100,5,2\n")
    assert m.protocol == "sweep" and m["gamma"].tolist() == [0.01]
    assert m["omega"][0] == pytest.approx(2 * factor, rel=1e-15)


def test_strain_percent_and_strain_unit_override():
    assert one("Strain (%),Stress (Pa),time\n5,1,0\n")["strain"].tolist() == [0.05]
    assert one("time,shear strain,stress\n0,5,1\n", strain_unit="percent")["strain"].tolist() == [0.05]
    m = one("time,strain (%),stress\n0,5,1\n", strain_unit="abs")
    assert m["strain"].tolist() == [5.0] and any("unit given by the caller" in n for n in m.notes)


def test_rate_units_and_the_pulsation_comment():
    m = one("shear rate,stress\n1/min,Pa\n60,2\n120,3\n")
    assert m.protocol == "flow" and m["rate"].tolist() == [1.0, 2.0]
    t = np.linspace(0, 1, 40, endpoint=False)
    rows = "".join(f"{a!r},{0.1 * math.sin(2 * math.pi * a)!r},{math.cos(2 * math.pi * a)!r}\n" for a in t.tolist())
    for comment, omega in (("# omega = 6.5", 6.5), ("# omega = 2 Hz", 4 * math.pi), ("# frequency = 0.5", math.pi),
                           ("# omega = 500 mrad/s", 0.5)):
        m = one(f"{comment}\ntime,strain,stress\n{rows}")
        assert m.protocol == "waveform" and m.conditions["omega"] == pytest.approx(omega, rel=1e-15)


# ----------------------------------------------------------------------------------------------- strain convention
def test_tensor_strain_convention():
    text = "time,epsilon_12,stress\n0,0,1\n1,0.1,1\n"
    with pytest.raises(InvalidParameter, match=r"line 1: the column 'epsilon_12' holds the tensor component .*"
                                               r"strain_convention='tensor'"):
        one(text)
    m = one(text, strain_convention="tensor")
    assert m["strain"].tolist() == [0.0, 0.2] and any("doubled to gamma = 2 epsilon_12" in n for n in m.notes)
    m = one("gamma,Gp,Gpp\n0.01,100,5\n", strain_convention="tensor", omega=1.0)
    assert m["gamma"].tolist() == [0.02]
    with pytest.raises(InvalidParameter, match="strain_convention='bad' must be"):
        one("rate,stress\n1,2\n", strain_convention="bad")


# ----------------------------------------------------------------------------------------------- detection
def test_detection_of_each_protocol_and_its_reason():
    assert one("gamma,Gp,Gpp\n0.01,100,5\n").protocol == "sweep"
    assert one("rate,stress\n1,2\n").protocol == "flow"
    m = one("time,stress,rate\n0,1,0.5\n1,2,0.5\n")
    assert m.protocol == "startup" and m.notes[0] == "protocol startup detected: stress, shear rate and time"
    m = one("time,stress,rate\n0,1,0.5\n1,2,1\n2,3,2\n")
    assert m.protocol == "flow" and "the rate changes within a test" in m.notes[0]
    m = one("strain,stress,rate\n0,1,0.5\n1,2,0.5\n")
    assert m.protocol == "startup" and m["time"].tolist() == [0.0, 2.0]
    assert "start-up time computed as strain / rate" in m.notes
    m = one("time,strain,stress\n0,0,5\n1,0.1,5\n0,0,8\n1,0.2,8\n")
    assert m.protocol == "creep" and "(2 tests)" in m.notes[0]
    m = one("time,strain,stress\n0,0,5\n1,0.1,5\n2,0.1,0\n3,0.05,0\n")
    assert m.protocol == "recovery" and "changes within a test" in m.notes[0]
    t = np.linspace(0, 2, 64, endpoint=False)
    rows = "".join(f"{a!r},{math.sin(math.pi * a)!r},{math.cos(math.pi * a)!r}\n" for a in t.tolist())
    assert one("time,strain,stress\n" + rows, omega=math.pi).protocol == "waveform"
    assert one("time,stress,strain\n" + rows, omega=math.pi).protocol == "stress_waveform"
    m = one("# control = stress\ntime,strain,stress\n" + rows, omega=math.pi)
    assert m.protocol == "stress_waveform" and "the file says so" in m.notes[0]
    assert one("# protocol = recovery\ntime,strain,stress\n0,0,5\n1,0.1,5\n").protocol == "recovery"


def test_an_instrument_file_with_a_measured_rate_is_still_a_creep():
    m = one("time,strain,stress,shear rate\n0,0,5,1\n1,0.1,5,0.5\n2,0.15,5,0.2\n")
    assert m.protocol == "creep" and "columns not used: 'shear rate'" in m.notes


def test_a_given_protocol_is_checked_against_the_columns():
    with pytest.raises(InvalidParameter, match=r"<text>: line 2: a creep data set needs the columns time, strain, "
                                               r"stress; the header names no stress column"):
        one("# c\ntime,strain,torque\n0,0,1\n", "creep")
    with pytest.raises(InvalidParameter, match="no strain amplitude or Gpp column"):
        one("Gp,omega\n1,2\n", "sweep")
    m = one("time,strain,stress,rate\n0,0,5,n.a.\n1,0.1,6,\n", "creep")    # a column not asked for is not read
    assert m.protocol == "creep" and m.notes[0] == "protocol creep given by the caller"
    with pytest.raises(InvalidParameter, match="protocol='creeps' must be one of"):
        one("rate,stress\n1,2\n", "creeps")


def test_undetectable_columns_and_too_few_points_per_cycle():
    with pytest.raises(InvalidParameter, match=r"line 1: cannot tell the protocol .*\(columns: torque, angle\)"):
        one("torque,angle\n1,2\n")
    rows = "".join(f"{k},{(-1) ** k},{1 + k}\n" for k in range(12))
    with pytest.raises(InvalidParameter, match="oscillates with about 2.0 points per cycle"):
        one("time,strain,stress\n" + rows)


# ----------------------------------------------------------------------------------------------- errors
@pytest.mark.parametrize("text, message", [
    ("time,strain,stress\n0,0,1\n1,abc,1\n", r"line 3: 'abc' in column 'strain' is not a number"),
    ("time,strain,stress\n0,0,1\n1,0.1\n", r"line 3: 2 fields, the header \(line 1\) has 3"),
    ("time,strain,stress\ns,%,psi\n0,0,1\n", r"line 2: unknown unit 'psi' of column 'stress'"),
    ("time,strain,stress\ns,%,mpa\n0,0,1\n", r"line 2: unit 'mpa' of column 'stress' is ambiguous"),
    ("time,strain,stress\ns,%,Pa\n", r"line 1: no data rows under the header"),
    ("# only a comment\n", r"empty file \(no header, no data\)"),
    ("", r"empty file"),
    ("time;strain;stress\n0;0,1;1\n1;0.2;1\n", r"line 3: mixed decimal separators \('.' in '0.2', ',' on line 2\)"),
    ("time,strain,stress\n0,\"0,1\",1\n", r"line 2: 4 fields, the header \(line 1\) has 3"),
    ("0,0,1\n1,2,3\n", r"line 1: no header line"),
    ("time,strain,stress\n0,0,1\n1,nan,1\n", r"line 3: column 'strain' is not finite"),
    ("time;strain;stress\n0;1.234,5;1\n", r"line 2: '1.234,5' in column 'strain' holds both a point and a comma"),
    ("time,strain,stress\n0,,1\n", r"line 2: empty cell in column 'strain'"),
    ("time,strain,stress\n0,0,1\n1,1,0\n2,2,0\n", None),
])
def test_malformed_plain_files_name_the_line_and_the_problem(tmp_path, text, message):
    p = write(tmp_path, "bad.csv", text)
    if message is None:                     # a well-formed control case
        assert read_measurements(p)[0].protocol == "recovery"
        return
    with pytest.raises(InvalidParameter, match=r"bad\.csv: " + message if text else message):
        read_measurements(p)


def test_a_waveform_needs_its_pulsation():
    t = np.linspace(0, 1, 40, endpoint=False)
    rows = "".join(f"{a!r},{math.sin(2 * math.pi * a)!r},{math.cos(2 * math.pi * a)!r}\n" for a in t.tolist())
    with pytest.raises(InvalidParameter, match="a waveform needs its pulsation"):
        one("time,strain,stress\n" + rows)
    m = one("time,strain,stress,omega\n" + rows.replace("\n", ",6.0\n"))
    assert m.conditions == {"omega": 6.0} and set(m.columns) == {"time", "strain", "stress"}


TRIOS_BAD = [
    ("[step]\nStep name\tCreep - 1\nNumber of points\t3\nVariables\tStep time\tStrain\tStress\n\ts\t%\tPa\n"
     "Data point\t0\t0\t1\nData point\t1\t1\t1\n", r"line 4: the step 'Creep - 1' announces 3 points and holds 2"),
    ("[step]\nStep name\tCreep - 1\nVariables\tStep time\tStrain\tStress\n\ts\t%\tPa\n"
     "Data point\t0\t0\t1\nData point\t1\t1\n", r"line 6: 2 fields, the names of the step 'Creep - 1' \(line 3\) are 3"),
    ("[step]\nStep name\tCreep - 1\nVariables\tStep time\tStrain\tStress\n\ts\t%\tPa\nData point\t0\t0\tx\n",
     r"line 5: 'x' in column 'Stress' is not a number"),
    ("[step]\nStep name\tCreep - 1\nVariables\tStep time\tStrain\tStress\n\ts\t%\tbar\nData point\t0\t0\t1\n",
     r"line 4: unknown unit 'bar' of column 'Stress'"),
    ("[step]\nStep name\tCreep - 1\nNumber of points\tmany\n", r"line 3: 'Number of points' is not a count"),
    ("[step]\nStep name\tCreep - 1\n", r"line 1: the step 'Creep - 1' has no table"),
    ("[step]\nStep name\tCreep - 1\nVariables\tStep time\tStrain\n\ts\t%\nData point\t0\t0\n",
     r"line 3: cannot tell the protocol"),
]


@pytest.mark.parametrize("text, message", TRIOS_BAD)
def test_malformed_trios_files(tmp_path, text, message):
    with pytest.raises(InvalidParameter, match=r"t\.txt: " + message):
        read_measurements(write(tmp_path, "t.txt", "Filename\tx.tri\n" * 0 + text))


RC_HEAD = "Project:\tp\nResult:\tFlow curve 1\n"
RC_BAD = [
    ("Interval and data points:\t1\t3\nInterval data:\tPoint No.\tShear Rate\tShear Stress\n\t\t[1/s]\t[Pa]\n"
     "\t1\t1\t2\n", r"line 3: the interval announces 3 data points and holds 1"),
    ("Interval data:\tPoint No.\tShear Rate\tShear Stress\n\t\t[1/s]\t[Pa]\n\t1\t1\n",
     r"line 5: 2 fields, 'Interval data:' \(line 3\) names 3"),
    ("Interval data:\tPoint No.\tShear Rate\tShear Stress\n\t\t[1/s]\t[Pa]\n\t1\t1,5\t2\n\t2\t2.5\t3\n",
     r"line 6: mixed decimal separators"),
    ("Interval data:\tPoint No.\tShear Rate\tShear Stress\n\t\t[1/s]\t[Pa]\n", r"line 3: the interval has no data rows"),
    ("Interval data:\tPoint No.\tShear Rate\tShear Stress\n\t\t[1/s]\t[psi]\n\t1\t1\t2\n",
     r"line 4: unknown unit 'psi' of column 'Shear Stress'"),
]


@pytest.mark.parametrize("text, message", RC_BAD)
def test_malformed_rheocompass_files(tmp_path, text, message):
    with pytest.raises(InvalidParameter, match=r"r\.csv: " + message):
        read_measurements(write(tmp_path, "r.csv", RC_HEAD + text, "utf-16"))


def test_a_malformed_step_of_a_file_of_several_steps_is_an_error_not_a_skip(tmp_path):
    good = "[step]\nStep name\tFlow - 1\nVariables\tShear rate\tStress\n\t1/s\tPa\nData point\t1\t2\n"
    bad = "[step]\nStep name\tFlow - 2\nVariables\tShear rate\tStress\n\t1/s\tPa\nData point\t1\tx\n"
    with pytest.raises(InvalidParameter, match=r"line 10: 'x' in column 'Stress' is not a number"):
        read_measurements(write(tmp_path, "t.txt", good + bad))
    ms = read_measurements(write(tmp_path, "t.txt", good + good.replace("Flow - 1", "Flow - 2")), "flow")
    assert [m.notes[0] for m in ms] == ["test 'Flow - 1'", "test 'Flow - 2'"]
    with pytest.raises(InvalidParameter, match=r"line 3: a creep data set needs the columns time, strain, stress"):
        read_measurements(write(tmp_path, "t.txt", good + good), "creep")


def test_encodings_windows_1252_and_utf16_without_byte_order_mark(tmp_path):
    text = ("[step]\nStep name\tFlow - 1\nVariables\tShear rate\tStress\tTemperature\n\t1/s\tPa\t°C\n"
            "Data point\t1\t2\t25\n")
    for encoding in ("cp1252", "utf-16-le", "utf-8"):
        [m] = read_measurements(write(tmp_path, f"t_{encoding}.txt", text, encoding))
        assert m.protocol == "flow" and m["stress"].tolist() == [2.0]
        assert "columns not used: 'Temperature'" in m.notes


def test_bad_options():
    for kw, msg in (({"strain_unit": "%"}, "strain_unit='%' must be"), ({"frequency_unit": "kHz"}, "frequency_unit="),
                    ({"strain_convention": "half"}, "strain_convention='half'")):
        with pytest.raises(InvalidParameter, match=msg):
            one("rate,stress\n1,2\n", **kw)


def test_unreadable_files(tmp_path):
    with pytest.raises(InvalidParameter, match="no such file"):
        read_measurements(tmp_path / "missing.csv")
    with pytest.raises(InvalidParameter, match="is a directory"):
        read_measurements(tmp_path)
    p = tmp_path / "bin.csv"
    p.write_bytes(b"ab\0\0\x01\x02cd")
    with pytest.raises(InvalidParameter, match="NUL bytes"):
        read_measurements(p)
    with pytest.raises(InvalidParameter, match="format='xls' must be one of"):
        read_measurements_text("rate,stress\n1,2\n", format="xls")


def test_the_librarys_own_moduli_csv_is_a_sweep():
    """`vep moduli --csv` writes gamma, storage_modulus, loss_modulus, error_estimate, U_m: read as a sweep whose
    columns equal those of the sweep reader."""
    from vep_exact.sweepio import read_sweep

    path = Path(__file__).resolve().parent.parent / "examples" / "sweep.csv"
    [m] = read_measurements(path)
    sw = read_sweep(path)
    assert m.protocol == "sweep"
    np.testing.assert_array_equal(m["gamma"], sw.gamma)
    np.testing.assert_array_equal(m["Gp"], sw.Gp)
    np.testing.assert_array_equal(m["Gpp"], sw.Gpp)
