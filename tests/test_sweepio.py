"""Reading amplitude sweeps: formats, column mappings, units, and a clear error for every bad input."""

import io
import math

import numpy as np
import pytest

from vep_exact.errors import InvalidParameter
from vep_exact.sweepio import Sweep, parse_columns, read_sweep, read_sweep_text, write_sweep

GAMMA = [1e-4, 1e-3, 0.01, 0.1, 1.0]
GP = [100.0, 99.5, 90.0, 30.0, 2.0]
GPP = [5.0, 5.1, 8.0, 25.0, 9.0]


def _rows(sep, gamma=GAMMA, extra=None):
    out = []
    for i, (g, a, b) in enumerate(zip(gamma, GP, GPP)):
        row = [repr(g), repr(a), repr(b)] + ([] if extra is None else [repr(extra[i])])
        out.append(sep.join(row))
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("sep", [",", ";", "\t", "   ", " "])
def test_separators_without_header(sep):
    sw = read_sweep_text(_rows(sep))
    assert sw.gamma.tolist() == GAMMA and sw.Gp.tolist() == GP and sw.Gpp.tolist() == GPP
    assert sw.omega is None


def test_header_names_units_and_comments():
    text = "# my rheometer, 2024\n\n" "Strain (%),G' [Pa],G'' [Pa],Frequency (Hz)\n" + \
        _rows(",", gamma=[100 * g for g in GAMMA], extra=[0.5] * 5) + "# trailing comment\n"
    sw = read_sweep_text(text)
    assert np.allclose(sw.gamma, GAMMA, rtol=1e-15)
    assert np.allclose(sw.omega, 2 * math.pi * 0.5)
    assert sw.lines.tolist() == [4, 5, 6, 7, 8]
    # the unit can be forced against the header
    sw2 = read_sweep_text(text, strain_unit="abs", frequency_unit="rad/s")
    assert np.allclose(sw2.gamma, [100 * g for g in GAMMA]) and np.allclose(sw2.omega, 0.5)


def test_header_in_other_order_and_extra_columns():
    text = "time\tG''\tomega\tgamma\tG'\n" + "".join(
        f"{i}\t{b}\t2.0\t{g}\t{a}\n" for i, (g, a, b) in enumerate(zip(GAMMA, GP, GPP)))
    sw = read_sweep_text(text)
    assert sw.gamma.tolist() == GAMMA and sw.Gp.tolist() == GP and sw.Gpp.tolist() == GPP
    assert sw.omega.tolist() == [2.0] * 5


def test_explicit_mapping_by_index_and_name(tmp_path):
    text = "a b c d\n" + "".join(f"{b} {g} x {a}\n" for g, a, b in zip(GAMMA, GP, GPP))
    sw = read_sweep_text(text, columns="strain=1,Gp=3,Gpp=0")
    assert sw.gamma.tolist() == GAMMA and sw.Gp.tolist() == GP and sw.Gpp.tolist() == GPP
    sw = read_sweep_text(text, columns={"strain": "b", "Gp": "D", "Gpp": "a"})
    assert sw.Gp.tolist() == GP
    # percent by option; a file on disk
    p = tmp_path / "s.txt"
    p.write_text(_rows(" ", gamma=[100 * g for g in GAMMA]))
    assert np.allclose(read_sweep(p, strain_unit="percent").gamma, GAMMA, rtol=1e-15)


def test_instrument_export_with_units_line():
    text = "Osc. strain\tStorage modulus\tLoss modulus\tFrequency\n%\tPa\tPa\tHz\n" + "".join(
        f"{100 * g}\t{a}\t{b}\t1.0\n" for g, a, b in zip(GAMMA, GP, GPP))
    sw = read_sweep_text(text)
    assert np.allclose(sw.gamma, GAMMA, rtol=1e-15) and sw.Gp.tolist() == GP
    assert np.allclose(sw.omega, 2 * math.pi)
    assert sw.lines.tolist() == [3, 4, 5, 6, 7]
    # a non-numeric line further down is still an error, with its line number
    with pytest.raises(InvalidParameter, match="line 4"):
        read_sweep_text("strain G' G''\n- Pa Pa\n1 2 3\nx y z\n")


def test_bom_and_crlf(tmp_path):
    p = tmp_path / "win.csv"
    p.write_bytes(("\ufeffstrain,G',G''\r\n" + _rows(",").replace("\n", "\r\n")).encode("utf-8"))
    sw = read_sweep(p)
    assert sw.gamma.tolist() == GAMMA and sw.Gpp.tolist() == GPP


def test_four_columns_without_header_are_strain_Gp_Gpp_omega():
    sw = read_sweep_text(_rows(",", extra=[3.0] * 5))
    assert sw.omega.tolist() == [3.0] * 5


def test_round_trip_write_read(tmp_path):
    sw = Sweep(np.array(GAMMA), np.array(GP), np.array(GPP), np.array([1.5] * 5))
    for unit in ("abs", "percent"):
        buf = io.StringIO()
        write_sweep(buf, sw, strain_unit=unit, comment="synthetic\nsecond line")
        back = read_sweep_text(buf.getvalue())
        assert np.allclose(back.gamma, sw.gamma, rtol=1e-15, atol=0)
        assert back.Gp.tolist() == GP and back.Gpp.tolist() == GPP and back.omega.tolist() == [1.5] * 5
    p = tmp_path / "w.csv"
    write_sweep(p, sw)
    assert read_sweep(p).gamma.tolist() == GAMMA


def test_sorted():
    sw = Sweep(np.array([0.1, 0.01, 1.0]), np.array([3.0, 2.0, 1.0]), np.array([1.0, 2.0, 3.0]))
    s = sw.sorted()
    assert s.gamma.tolist() == [0.01, 0.1, 1.0] and s.Gp.tolist() == [2.0, 3.0, 1.0]


# --------------------------------------------------------------------------- bad inputs
HEAD = "strain,G',G''\n"
BAD = [
    (HEAD + "0.1,10,1\n0.2,abc,1\n", ["line 3", "column 2", "'abc'", "not a number"]),
    (HEAD + "0.1,10,1\n0.2,10\n", ["line 3", "2 fields"]),
    (HEAD + "0.1,10,1\n-0.2,10,1\n", ["line 3", "column 1", "negative"]),
    (HEAD + "0.1,10,1\n0.2,10,-1\n", ["line 3", "column 3", "negative"]),
    (HEAD + "0.1,10,1\n0.2,0,1\n", ["line 3", "column 2", "zero"]),
    (HEAD + "0.1,10,nan\n", ["line 2", "column 3", "finite"]),
    (HEAD + "0.1,inf,1\n", ["line 2", "column 2", "finite"]),
    ("# only comments\n\n", ["no data rows"]),
    (HEAD, ["no data rows"]),
    ("x,y,z\n1,2,3\n", ["no column for strain, Gp, Gpp"]),
    ("0.1,2\n0.2,3\n", ["line 1", "2 columns"]),
    ("gamma,amplitude,G',G''\n1,1,2,3\n", ["all look like strain"]),
]


@pytest.mark.parametrize("text,parts", BAD)
def test_bad_files_name_line_and_column(text, parts):
    with pytest.raises(InvalidParameter) as exc:
        read_sweep_text(text, source="f.csv")
    msg = str(exc.value)
    assert msg.startswith("f.csv")
    for p in parts:
        assert p in msg, (p, msg)


@pytest.mark.parametrize("spec,part", [
    ("strain=0,Gp=1", "'Gpp' is missing"),
    ("strain=0,Gp=1,Gpp=2,foo=3", "unknown role 'foo'"),
    ("strain=0,Gp=1,Gpp", "must be ROLE=COLUMN"),
    ("strain=0,strain=1,Gp=1,Gpp=2", "given twice"),
    ({"strain": -1, "Gp": 1, "Gpp": 2}, "index >= 0"),
    (42, "must be a dict"),
])
def test_bad_column_specs(spec, part):
    with pytest.raises(InvalidParameter, match=part):
        parse_columns(spec)


def test_bad_mapping_against_file():
    with pytest.raises(InvalidParameter, match="no column named 'Gq'"):
        read_sweep_text(HEAD + "0.1,1,1\n", columns="strain=0,Gp=Gq,Gpp=2")
    with pytest.raises(InvalidParameter, match="has no header"):
        read_sweep_text("0.1,1,1\n", columns="strain=0,Gp=G',Gpp=2")
    with pytest.raises(InvalidParameter, match="need at least 6"):
        read_sweep_text("0.1,1,1\n", columns="strain=0,Gp=1,Gpp=5")
    with pytest.raises(InvalidParameter, match="strain_unit"):
        read_sweep_text("0.1,1,1\n", strain_unit="%")
    with pytest.raises(InvalidParameter, match="frequency_unit"):
        read_sweep_text("0.1,1,1\n", frequency_unit="rpm")


def test_missing_file(tmp_path):
    with pytest.raises(InvalidParameter, match="no such file"):
        read_sweep(tmp_path / "nope.csv")
    with pytest.raises(InvalidParameter, match="is a directory"):
        read_sweep(tmp_path)
    p = tmp_path / "bin.csv"
    p.write_bytes(b"\xff\xfe\x00\x01garbage")
    with pytest.raises(InvalidParameter, match="text file"):
        read_sweep(p)


def test_sweep_validation():
    with pytest.raises(InvalidParameter, match="Gp has shape"):
        Sweep(np.array([1.0, 2.0]), np.array([1.0]), np.array([1.0, 2.0]))
    with pytest.raises(InvalidParameter, match="gamma must be > 0"):
        Sweep(np.array([0.0, 2.0]), np.array([1.0, 1.0]), np.array([1.0, 2.0]))
    with pytest.raises(InvalidParameter, match="omega"):
        Sweep(np.array([1.0]), np.array([1.0]), np.array([1.0])).omega_or(-1)


# --------------------------------------------------------------------------- property: write then read
from hypothesis import given, strategies as st  # noqa: E402

_pos = st.floats(min_value=1e-300, max_value=1e300, allow_nan=False, allow_infinity=False)


_strain = st.floats(min_value=1e-300, max_value=1e200, allow_nan=False, allow_infinity=False)


@given(st.lists(st.tuples(_strain, _pos, _pos, _pos), min_size=1, max_size=30), st.booleans(),
       st.sampled_from(["abs", "percent"]))
def test_write_read_round_trip(rows, with_omega, unit):
    a = np.array(rows)
    sw = Sweep(a[:, 0], a[:, 1], a[:, 2], a[:, 3] if with_omega else None)
    buf = io.StringIO()
    write_sweep(buf, sw, strain_unit=unit)
    back = read_sweep_text(buf.getvalue())
    # moduli and frequencies are exact (repr); percent strain goes through *100 and /100
    assert back.Gp.tolist() == sw.Gp.tolist() and back.Gpp.tolist() == sw.Gpp.tolist()
    if with_omega:
        assert back.omega.tolist() == sw.omega.tolist()
    else:
        assert back.omega is None
    if unit == "abs":
        assert back.gamma.tolist() == sw.gamma.tolist()
    else:
        assert np.allclose(back.gamma, sw.gamma, rtol=4e-16, atol=0)
