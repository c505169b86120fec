"""Bad inputs: every public function and CLI command, each kind of invalid input.

Python: each row must raise :class:`vep_exact.InvalidParameter` (never a silent
NaN, never a bare TypeError/ZeroDivisionError from deep inside).  CLI (through
:func:`vep_exact.cli.main`): exit status 2, exactly one stderr line starting
with ``vep: error:``, no traceback.

A row that shows a bug is marked ``xfail(strict=True)`` with the reason (and listed in the report).
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest

from vep_exact import InvalidParameter

NAN, INF = float("nan"), float("inf")


def _mod(name):
    return importlib.import_module(f"vep_exact.{name}")


def _yf():
    from vep_exact import Heaviside
    return Heaviside(1.0)


def _mat(eta=1.0):
    from vep_exact import Linear, Material
    return Material(1.0, eta, Linear(1.0, 0.3))


def _heav(eta=1.0):
    from vep_exact import Heaviside, Material
    return Material(1.0, eta, Heaviside(1.0))


# (id, module, function of the module -> call); the call must raise InvalidParameter
Y = "families"
ROWS = [
    # yield functions
    ("Heaviside-nan", Y, lambda m: m.Heaviside(NAN)),
    ("Heaviside-inf", Y, lambda m: m.Heaviside(INF)),
    ("Heaviside-neg", Y, lambda m: m.Heaviside(-1.0)),
    ("Heaviside-zero", Y, lambda m: m.Heaviside(0.0)),
    ("Heaviside-str", Y, lambda m: m.Heaviside("abc")),
    ("Heaviside-None", Y, lambda m: m.Heaviside(None)),
    ("Heaviside-bool", Y, lambda m: m.Heaviside(True)),
    ("Linear-Uy>UY", Y, lambda m: m.Linear(1.0, 1.2)),
    ("Linear-Uy=UY", Y, lambda m: m.Linear(1.0, 1.0)),
    ("Linear-Uy-neg", Y, lambda m: m.Linear(1.0, -0.1)),
    ("Linear-Uy-nan", Y, lambda m: m.Linear(1.0, NAN)),
    ("PowerLaw-n-zero", Y, lambda m: m.PowerLaw(1.0, 0)),
    ("PowerLaw-n-neg", Y, lambda m: m.PowerLaw(1.0, -2)),
    ("PowerLaw-n-inf", Y, lambda m: m.PowerLaw(1.0, INF)),
    ("PowerLaw-n-nan", Y, lambda m: m.PowerLaw(1.0, NAN)),
    ("PowerLaw-n-list", Y, lambda m: m.PowerLaw(1.0, [2])),
    ("Sin2-neg", Y, lambda m: m.Sin2(-1.0)),
    ("Sin2-nan", Y, lambda m: m.Sin2(NAN)),
    ("h-nan", Y, lambda m: m.Heaviside(1.0).h(NAN)),
    # material
    ("Material-mu-zero", "material", lambda m: m.Material(0.0, 1.0, _yf())),
    ("Material-mu-neg", "material", lambda m: m.Material(-1.0, 1.0, _yf())),
    ("Material-mu-nan", "material", lambda m: m.Material(NAN, 1.0, _yf())),
    ("Material-mu-inf", "material", lambda m: m.Material(INF, 1.0, _yf())),
    ("Material-eta-neg", "material", lambda m: m.Material(1.0, -1.0, _yf())),
    ("Material-eta-nan", "material", lambda m: m.Material(1.0, NAN, _yf())),
    ("Material-mu-str", "material", lambda m: m.Material("x", 1.0, _yf())),
    ("Material-yf-wrong", "material", lambda m: m.Material(1.0, 1.0, "heaviside")),
    ("Material-yf-None", "material", lambda m: m.Material(1.0, 1.0, None)),
    # contexts
    ("mp-dps-zero", "context", lambda m: m.mp(0)),
    ("mp-dps-neg", "context", lambda m: m.mp(-5)),
    ("mp-dps-float", "context", lambda m: m.mp(15.5)),
    ("mp-dps-str", "context", lambda m: m.mp("30")),
    ("mp-dps-huge", "context", lambda m: m.mp(10**7)),
    ("as_context-dps-bad", "context", lambda m: m.as_context(dps=0)),
    # imposed shear
    ("leg-nan-inc", "shear", lambda m: m.leg(_yf(), 0.0, NAN)),
    ("leg-inf-inc", "shear", lambda m: m.leg(_yf(), 0.0, INF)),
    ("leg-nan-U0", "shear", lambda m: m.leg(_yf(), NAN, 1.0)),
    ("leg-wrong-yf", "shear", lambda m: m.leg("heaviside", 0.0, 1.0)),
    ("leg-str-inc", "shear", lambda m: m.leg(_yf(), 0.0, "abc")),
    ("leg-nan-in-array", "shear", lambda m: m.leg(_yf(), 0.0, [0.1, NAN])),
    ("leg-bad-dps", "shear", lambda m: m.leg(_yf(), 0.0, 1.0, dps=0)),
    ("imposed_shear-wrong-material", "shear", lambda m: m.imposed_shear(_yf(), [0.1])),
    ("imposed_shear-neg-rate", "shear", lambda m: m.imposed_shear(_mat(), [0.1], rate=-1.0)),
    ("imposed_shear-nan-strain", "shear", lambda m: m.imposed_shear(_mat(), [NAN])),
    ("startup-neg-times", "shear", lambda m: m.startup(_mat(), 1.0, [-1.0, 1.0])),
    ("startup-nan-rate", "shear", lambda m: m.startup(_mat(), NAN, [1.0])),
    ("flow_curve-nan", "shear", lambda m: m.flow_curve(_mat(), [NAN])),
    ("flow_curve-inf", "shear", lambda m: m.flow_curve(_mat(), [INF])),
    # stitching
    ("strain_history-one-point", "stitch", lambda m: m.strain_history(_yf(), [0.0])),
    ("strain_history-empty", "stitch", lambda m: m.strain_history(_yf(), [])),
    ("strain_history-zero-leg", "stitch", lambda m: m.strain_history(_yf(), [0.0, 1.0, 1.0])),
    ("strain_history-same-direction", "stitch", lambda m: m.strain_history(_yf(), [0.0, 1.0, 2.0])),
    ("strain_history-nan", "stitch", lambda m: m.strain_history(_yf(), [0.0, NAN])),
    ("strain_history-nan-U0", "stitch", lambda m: m.strain_history(_yf(), [0.0, 1.0], U0=NAN)),
    ("strain_history-str", "stitch", lambda m: m.strain_history(_yf(), "0,1")),
    ("strain_history-None", "stitch", lambda m: m.strain_history(_yf(), [0.0, None])),
    ("strain_history-U0-None", "stitch", lambda m: m.strain_history(_yf(), [0.0, 1.0], U0=None)),
    ("strain_history-U0-word", "stitch", lambda m: m.strain_history(_yf(), [0.0, 1.0], U0="abc")),
    ("strain_history-point-word", "stitch", lambda m: m.strain_history(_yf(), [0.0, "abc"])),
    ("leg-U0-None", "shear", lambda m: m.leg(_yf(), None, 1.0)),
    ("leg-inc-None", "shear", lambda m: m.leg(_yf(), 0.0, None)),
    ("moduli-gamma-None", "cycle_moduli", lambda m: m.moduli(_mat(), None)),
    ("moduli-gamma-2d-nan", "cycle_moduli", lambda m: m.moduli(_mat(), [[1.0, NAN]])),
    ("moduli-omega-str-word", "cycle_moduli", lambda m: m.moduli(_mat(), 1.0, "fast")),
    ("creep-times-None", "creep", lambda m: m.creep(_heav(), 2.0, None)),
    ("creep-sigma-None", "creep", lambda m: m.creep(_heav(), None, [1.0])),
    # oscillation
    ("moduli-gamma-zero", "cycle_moduli", lambda m: m.moduli(_mat(), 0.0)),
    ("moduli-gamma-neg", "cycle_moduli", lambda m: m.moduli(_mat(), -1.0)),
    ("moduli-gamma-nan", "cycle_moduli", lambda m: m.moduli(_mat(), NAN)),
    ("moduli-gamma-inf", "cycle_moduli", lambda m: m.moduli(_mat(), INF)),
    ("moduli-gamma-empty", "cycle_moduli", lambda m: m.moduli(_mat(), [])),
    ("moduli-gamma-str", "cycle_moduli", lambda m: m.moduli(_mat(), "abc", dps=20)),
    ("moduli-omega-zero", "cycle_moduli", lambda m: m.moduli(_mat(), 1.0, 0.0)),
    ("moduli-omega-neg", "cycle_moduli", lambda m: m.moduli(_mat(), 1.0, -1.0)),
    ("moduli-omega-nan", "cycle_moduli", lambda m: m.moduli(_mat(), 1.0, NAN)),
    ("moduli-wrong-material", "cycle_moduli", lambda m: m.moduli(_yf(), 1.0)),
    ("moduli-dps-zero", "cycle_moduli", lambda m: m.moduli(_mat(), 1.0, dps=0)),
    ("moduli-dps-float", "cycle_moduli", lambda m: m.moduli(_mat(), 1.0, dps=2.5)),
    ("moduli-method-unknown", "cycle_moduli", lambda m: m.moduli(_mat(), 1.0, method="fast")),
    ("moduli-method-interpolated-mp", "cycle_moduli", lambda m: m.moduli(_mat(), [1.0, 2.0], dps=20,
                                                                         method="interpolated")),
    ("storage_modulus-nan", "cycle_moduli", lambda m: m.storage_modulus(_mat(), NAN)),
    ("loss_modulus-neg", "cycle_moduli", lambda m: m.loss_modulus(_mat(), -2.0)),
    ("periodic_cycle-gamma-array", "cycle", lambda m: m.periodic_cycle(_mat(), [1.0, 2.0])),
    ("periodic_cycle-gamma-zero", "cycle", lambda m: m.periodic_cycle(_mat(), 0.0)),
    ("periodic_cycle-omega-inf", "cycle", lambda m: m.periodic_cycle(_mat(), 1.0, INF)),
    ("cycle_amplitude-nan", "cycle", lambda m: m.cycle_amplitude(_mat(), NAN)),
    ("transient_cycles-zero", "cycle", lambda m: m.transient_cycles(_mat(), 1.0, 0)),
    ("transient_cycles-gamma-neg", "cycle", lambda m: m.transient_cycles(_mat(), -1.0, 4)),
    # creep and stress histories
    ("creep-sigma-nan", "creep", lambda m: m.creep(_heav(), NAN, [1.0])),
    ("creep-sigma-inf", "creep", lambda m: m.creep(_heav(), INF, [1.0])),
    ("creep-sigma-str", "creep", lambda m: m.creep(_heav(), "abc", [1.0])),
    ("creep-times-empty", "creep", lambda m: m.creep(_heav(), 2.0, [])),
    ("creep-times-neg", "creep", lambda m: m.creep(_heav(), 2.0, [-1.0, 1.0])),
    ("creep-times-decreasing", "creep", lambda m: m.creep(_heav(), 2.0, [2.0, 1.0])),
    ("creep-times-nan", "creep", lambda m: m.creep(_heav(), 2.0, [NAN])),
    ("creep-U0-nan", "creep", lambda m: m.creep(_heav(), 2.0, [1.0], U0=NAN)),
    ("creep-wrong-material", "creep", lambda m: m.creep(_yf(), 2.0, [1.0])),
    ("creep-dps-zero", "creep", lambda m: m.creep(_heav(), 2.0, [1.0], dps=0)),
    ("yield_time-nan", "creep", lambda m: m.yield_time(_heav(), NAN)),
    ("long_time_rate-inf", "creep", lambda m: m.long_time_rate(_heav(), INF)),
    ("effective_viscosity-nan", "creep", lambda m: m.effective_viscosity(_heav(), NAN)),
    ("stress_history-empty", "stress_history", lambda m: m.stress_history(_heav(), [], [1.0])),
    ("stress_history-not-steps", "stress_history", lambda m: m.stress_history(_heav(), 5, [1.0])),
    ("stress_history-bad-step", "stress_history", lambda m: m.stress_history(_heav(), [(1.0,)], [1.0])),
    ("stress_history-decreasing", "stress_history",
     lambda m: m.stress_history(_heav(), [(2.0, 1.0), (1.0, 2.0)], [3.0])),
    ("stress_history-nan-sigma", "stress_history", lambda m: m.stress_history(_heav(), [(0.0, NAN)], [1.0])),
    ("stress_history-neg-start", "stress_history", lambda m: m.stress_history(_heav(), [(-1.0, 1.0)], [1.0])),
    ("stress_history-times-decreasing", "stress_history",
     lambda m: m.stress_history(_heav(), [(0.0, 1.0)], [2.0, 1.0])),
    ("recovery-t_load-neg", "stress_history", lambda m: m.recovery(_heav(), 2.0, -1.0, [1.0])),
    ("recovery-sigma-nan", "stress_history", lambda m: m.recovery(_heav(), NAN, 1.0, [1.0])),
    # custom yield functions
    ("CustomYield-empty", "families", lambda m: m.CustomYield("")),
    ("CustomYield-syntax", "families", lambda m: m.CustomYield("U**")),
    ("CustomYield-h0-not-0", "families", lambda m: m.CustomYield("0.5 + U**2")),
    ("CustomYield-no-U", "families", lambda m: m.CustomYield("1")),
    ("CustomYield-other-symbol", "families", lambda m: m.CustomYield("x**2")),
    ("CustomYield-import", "families", lambda m: m.CustomYield("__import__('os').system('true')")),
    ("CustomYield-attribute", "families", lambda m: m.CustomYield("U.real")),
    ("CustomYield-never-saturates", "families", lambda m: m.CustomYield("U**2/(1 + U**2)")),
    ("CustomYield-negative-h", "families", lambda m: m.CustomYield("-U**2")),
    ("CustomYield-not-str", "families", lambda m: m.CustomYield(3.0)),
    ("CustomYield-nan", "families", lambda m: m.CustomYield("nan*U")),
    ("CustomYield-huge", "families", lambda m: m.CustomYield("U" + "+U" * 100000)),
    # numerical reference
    ("ref-method", "reference", lambda m: m.strain_history_reference(_mat(), [0.0, 1.0], lambda t: t,
                                                                     lambda t: 1.0, method="Euler")),
    ("ref-times-decreasing", "reference", lambda m: m.strain_history_reference(_mat(), [1.0, 0.0], lambda t: t,
                                                                               lambda t: 1.0)),
    ("ref-times-one", "reference", lambda m: m.strain_history_reference(_mat(), [1.0], lambda t: t,
                                                                        lambda t: 1.0)),
    ("ref-rtol-neg", "reference", lambda m: m.strain_history_reference(_mat(), [0.0, 1.0], lambda t: t,
                                                                       lambda t: 1.0, rtol=-1e-6)),
    ("ref-rtol-nan", "reference", lambda m: m.strain_history_reference(_mat(), [0.0, 1.0], lambda t: t,
                                                                       lambda t: 1.0, rtol=NAN)),
    ("ref-not-callable", "reference", lambda m: m.strain_history_reference(_mat(), [0.0, 1.0], 1.0, 1.0)),
    ("ref-nan-rate", "reference", lambda m: m.strain_history_reference(_mat(), [0.0, 1.0], lambda t: t,
                                                                       lambda t: NAN)),
    ("ref-time-limit-neg", "reference", lambda m: m.strain_history_reference(
        _mat(), [0.0, 1.0], lambda t: t, lambda t: 1.0, time_limit=-1)),
    ("ref-osc-gamma-zero", "reference", lambda m: m.oscillation_reference(_mat(), 0.0, 1.0)),
    ("ref-osc-cycles-zero", "reference", lambda m: m.oscillation_reference(_mat(), 1.0, 1.0, cycles=0)),
    ("ref-moduli-omega-nan", "reference", lambda m: m.moduli_reference(_mat(), 1.0, NAN)),
    ("ref-moduli-max-cycles", "reference", lambda m: m.moduli_reference(_mat(), 1.0, 1.0, max_cycles=1)),
    ("ref-creep-eta-zero", "reference", lambda m: m.creep_reference(_heav(eta=0.0), 2.0, [1.0])),
    ("ref-creep-sigma-nan", "reference", lambda m: m.creep_reference(_heav(), NAN, [1.0])),
    ("ref-creep-times-empty", "reference", lambda m: m.creep_reference(_heav(), 2.0, [])),
    ("ref-stress-eta-zero", "reference", lambda m: m.stress_history_reference(_heav(eta=0.0), [0.0, 1.0],
                                                                             lambda t: 1.0)),
    # sweeps and fitting
    ("read_sweep_text-empty", "sweepio", lambda m: m.read_sweep_text("")),
    ("read_sweep_text-garbage", "sweepio", lambda m: m.read_sweep_text("a b c\nx y z\n")),
    ("read_sweep_text-ragged", "sweepio", lambda m: m.read_sweep_text("0.1 1 2\n0.2 1\n")),
    ("read_sweep_text-nan", "sweepio", lambda m: m.read_sweep_text("0.1 nan 2\n0.2 1 2\n")),
    ("read_sweep_text-neg-strain", "sweepio", lambda m: m.read_sweep_text("-0.1 1 2\n0.2 1 2\n")),
    ("read_sweep_text-bad-unit", "sweepio", lambda m: m.read_sweep_text("0.1 1 2\n0.2 1 2\n", strain_unit="furlong")),
    ("read_sweep_text-bad-columns", "sweepio", lambda m: m.read_sweep_text("0.1 1 2\n", columns="strain=0,Gp=9,Gpp=2")),
    ("parse_columns-bad", "sweepio", lambda m: m.parse_columns("strain=zero")),
    ("read_sweep-missing-file", "sweepio", lambda m: m.read_sweep("/nonexistent/sweep.csv")),
    ("fit_sweep-bad-kind", "fitting", lambda m: m.fit_sweep(np.array([0.1, 0.2, 0.3]), np.ones(3), np.ones(3),
                                                          yield_function="banana")),
    ("fit_sweep-empty", "fitting", lambda m: m.fit_sweep(np.array([]), np.array([]), np.array([]))),
    ("fit_sweep-nan", "fitting", lambda m: m.fit_sweep(np.array([0.1, NAN, 0.3]), np.ones(3), np.ones(3))),
    ("fit_sweep-length-mismatch", "fitting", lambda m: m.fit_sweep(np.array([0.1, 0.2]), np.ones(3), np.ones(3))),
    ("recipe-bad-kind", "fitting", lambda m: m.recipe(np.array([0.1, 0.2, 0.3]), np.ones(3), np.ones(3),
                                                     yield_function="banana")),
    ("make_yield_function-bad", "fitting", lambda m: m.make_yield_function("banana", 1.0)),
    ("asymptotic_coefficient-bad", "fitting", lambda m: m.asymptotic_coefficient("banana")),
    # waveforms
    ("waveform-gamma-zero", "waveform", lambda m: m.waveform(_mat(), 0.0)),
    ("waveform-gamma-nan", "waveform", lambda m: m.waveform(_mat(), NAN)),
    ("waveform-points-one", "waveform", lambda m: m.waveform(_mat(), 1.0, points_per_cycle=1)),
    ("waveform-cycles-zero", "waveform", lambda m: m.waveform(_mat(), 1.0, cycles=0)),
    ("waveform-omega-neg", "waveform", lambda m: m.waveform(_mat(), 1.0, omega=-1.0)),
    ("fft_harmonics-empty", "waveform", lambda m: m.fft_harmonics([], [], 1.0, 1.0)),
    ("read_laos-missing", "waveform", lambda m: m.read_laos("/nonexistent/file.laos")),
    ("read_waveform_csv-missing", "waveform", lambda m: m.read_waveform_csv("/nonexistent/file.csv")),
    # symbolic
    ("yield_expression-bad", "symbolic", lambda m: m.yield_expression("banana")),
    ("derive-bad", "symbolic", lambda m: m.derive("banana")),
    # phase diagram
    ("weissenberg-nan", "phase", lambda m: m.weissenberg(_mat(), NAN)),
    ("phase_trajectory-wrong", "phase", lambda m: m.phase_trajectory(_mat(), 3.0)),
    # laos (harmonics, Chebyshev)
]

#: rows that show a bug in the module (xfail strict, listed in the report)
KNOWN = {  # row id -> reason, for a bug still open (xfail strict: a fix shows up as XPASS)
}


def _rows():
    out = []
    for rid, mod, call in ROWS:
        marks = [pytest.mark.xfail(strict=True, reason=KNOWN[rid])] if rid in KNOWN else []
        out.append(pytest.param(mod, call, id=rid, marks=marks))
    return out


@pytest.mark.parametrize("module,call", _rows())
def test_python_bad_input(module, call):
    m = _mod(module)
    with pytest.raises(InvalidParameter) as info:
        out = call(m)
        # reached only if nothing was raised: make the failure message useful
        pytest.fail(f"no InvalidParameter; returned {out!r}")
    msg = str(info.value)
    assert msg and "\n" not in msg.strip()


# ----------------------------------------------------------------------------- CLI
MAT = ["--yield", "linear", "--U_Y", "0.1", "--U_y", "0.02", "--mu", "100", "--eta", "1"]


@pytest.fixture(scope="module")
def sweep_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad")
    files = {
        "empty": "",
        "garbage": "hello world\nnot numbers here\n",
        "ragged": "0.01 10 2\n0.02 9\n",
        "nan": "0.01 nan 2\n0.02 9 2\n0.05 5 3\n",
        "binary": "\x00\x01\x02\xff",
    }
    out = {}
    for k, text in files.items():
        p = d / f"{k}.csv"
        p.write_bytes(text.encode("latin-1"))
        out[k] = str(p)
    out["missing"] = str(d / "does_not_exist.csv")
    out["dir"] = str(d)
    return out


CLI_ROWS = [
    # global
    ("no-such-command", ["frobnicate"]),
    ("unknown-option", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--bogus"]),
    # material options (through shear)
    ("shear-missing-strain", ["shear", "--U_Y", "0.1"]),
    ("shear-missing-U_Y", ["shear", "--strain", "0:1:3"]),
    ("shear-U_Y-nan", ["shear", "--strain", "0:1:3", "--U_Y", "nan"]),
    ("shear-U_Y-inf", ["shear", "--strain", "0:1:3", "--U_Y", "inf"]),
    ("shear-U_Y-neg", ["shear", "--strain", "0:1:3", "--U_Y", "-0.1"]),
    ("shear-U_Y-zero", ["shear", "--strain", "0:1:3", "--U_Y", "0"]),
    ("shear-U_Y-word", ["shear", "--strain", "0:1:3", "--U_Y", "abc"]),
    ("shear-mu-zero", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--mu", "0"]),
    ("shear-mu-neg", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--mu", "-5"]),
    ("shear-eta-neg", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--eta", "-1"]),
    ("shear-eta-nan", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--eta", "nan"]),
    ("shear-bad-yield", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--yield", "banana"]),
    ("shear-U_y>U_Y", ["shear", "--strain", "0:1:3", "--yield", "linear", "--U_Y", "0.1", "--U_y", "0.2"]),
    ("shear-n-neg", ["shear", "--strain", "0:1:3", "--yield", "power", "--U_Y", "0.1", "--n", "-1"]),
    ("shear-n-with-heaviside", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--n", "2"]),
    ("shear-custom-no-formula", ["shear", "--strain", "0:1:3", "--yield", "custom"]),
    ("shear-custom-bad-formula", ["shear", "--strain", "0:1:3", "--yield", "custom", "--formula", "U**"]),
    ("shear-custom-h0", ["shear", "--strain", "0:1:3", "--yield", "custom", "--formula", "1 + U"]),
    ("shear-custom-import", ["shear", "--strain", "0:1:3", "--yield", "custom", "--formula",
                             "__import__('os')"]),
    # list/range and output options
    ("shear-strain-empty", ["shear", "--strain", "", "--U_Y", "0.1"]),
    ("shear-strain-bad-range", ["shear", "--strain", "0:1", "--U_Y", "0.1"]),
    ("shear-strain-range-count-zero", ["shear", "--strain", "0:1:0", "--U_Y", "0.1"]),
    ("shear-strain-range-count-float", ["shear", "--strain", "0:1:2.5", "--U_Y", "0.1"]),
    ("shear-strain-log-nonpositive", ["shear", "--strain", "0:1:5:log", "--U_Y", "0.1"]),
    ("shear-strain-list-word", ["shear", "--strain", "0.1,abc", "--U_Y", "0.1"]),
    ("shear-strain-list-nan", ["shear", "--strain", "0.1,nan", "--U_Y", "0.1"]),
    ("shear-rate-neg", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--rate", "-1"]),
    ("shear-dps-zero", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--dps", "0"]),
    ("shear-dps-word", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--dps", "many"]),
    ("shear-dps-float", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--dps", "15.5"]),
    ("shear-dps-huge", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--dps", "100000000"]),
    ("shear-json-and-csv", ["shear", "--strain", "0:1:3", "--U_Y", "0.1", "--json", "--csv"]),
    # creep
    ("creep-missing-stress", ["creep", *MAT, "--time", "0:1:3"]),
    ("creep-stress-nan", ["creep", *MAT, "--stress", "nan", "--time", "0:1:3"]),
    ("creep-stress-word", ["creep", *MAT, "--stress", "big", "--time", "0:1:3"]),
    ("creep-time-neg", ["creep", *MAT, "--stress", "20", "--time", "-1,0,1"]),
    ("creep-time-decreasing", ["creep", *MAT, "--stress", "20", "--time", "3,2,1"]),
    ("creep-time-empty", ["creep", *MAT, "--stress", "20", "--time", ""]),
    ("creep-U0-inf", ["creep", *MAT, "--stress", "20", "--time", "0:1:3", "--U0", "inf"]),
    # moduli and cycle commands (planned)
    ("moduli-gamma-zero", ["moduli", *MAT, "--gamma", "0"]),
    ("moduli-gamma-neg", ["moduli", *MAT, "--gamma", "-0.1,0.2"]),
    ("moduli-gamma-nan", ["moduli", *MAT, "--gamma", "nan"]),
    ("moduli-omega-zero", ["moduli", *MAT, "--gamma", "0.5", "--omega", "0"]),
    ("cycle-gamma-zero", ["cycle", *MAT, "--gamma", "0"]),
    ("cycle-gamma-list-zero", ["cycle", *MAT, "--gamma", "0.1,0"]),   # several amplitudes, one of them bad
    ("creep-stress-list-word", ["creep", *MAT, "--stress", "1.5,big", "--time", "0:1:3"]),
    ("waveform-gamma-list-no-out", ["waveform", *MAT, "--gamma", "0.1,0.2"]),
    # waveform
    ("waveform-gamma-zero", ["waveform", *MAT, "--gamma", "0"]),
    ("waveform-gamma-word", ["waveform", *MAT, "--gamma", "big"]),
    ("waveform-omega-neg", ["waveform", *MAT, "--gamma", "0.5", "--omega", "-1"]),
    ("waveform-points-one", ["waveform", *MAT, "--gamma", "0.5", "--points-per-cycle", "1"]),
    ("waveform-points-word", ["waveform", *MAT, "--gamma", "0.5", "--points-per-cycle", "many"]),
    ("waveform-cycles-zero", ["waveform", *MAT, "--gamma", "0.5", "--cycles", "0"]),
    ("waveform-bad-format", ["waveform", *MAT, "--gamma", "0.5", "--format", "xlsx"]),
    ("waveform-out-dir", ["waveform", *MAT, "--gamma", "0.5", "--out", "/nonexistent/dir/x.csv"]),
    # fit: files
    ("fit-missing-file", ["fit", "{missing}"]),
    ("fit-directory", ["fit", "{dir}"]),
    ("fit-empty-file", ["fit", "{empty}"]),
    ("fit-garbage-file", ["fit", "{garbage}"]),
    ("fit-ragged-file", ["fit", "{ragged}"]),
    ("fit-nan-file", ["fit", "{nan}"]),
    ("fit-binary-file", ["fit", "{binary}"]),
    ("fit-bad-yield", ["fit", "{nan}", "--yield", "banana"]),
    ("fit-bad-fix", ["fit", "{nan}", "--fix", "mu"]),
    ("fit-bad-columns", ["fit", "{nan}", "--columns", "strain=zero"]),
    ("fit-bad-omega", ["fit", "{nan}", "--omega", "-1"]),
    # derive
    ("derive-bad-yield", ["derive", "--yield", "banana"]),
    ("derive-custom-no-formula", ["derive", "--yield", "custom"]),
    ("derive-custom-bad-formula", ["derive", "--yield", "custom", "--formula", "U**"]),
    ("derive-timeout-word", ["derive", "--yield", "custom", "--formula", "U**2", "--timeout", "soon"]),
    ("derive-pdf-no-out", ["derive", "--yield", "linear", "--pdf"]),
    # paper
    ("paper-bad-figure", ["paper", "--quick", "--figure", "nosuchfigure", "--out", "/tmp/vep_bad_paper"]),
    ("paper-bad-dpi", ["paper", "--quick", "--dpi", "-3", "--out", "/tmp/vep_bad_paper"]),
    ("paper-bad-format", ["paper", "--quick", "--format", "docx", "--out", "/tmp/vep_bad_paper"]),
]

CLI_KNOWN = {  # row id -> reason, for a bug still open
}


def _cli_rows():
    out = []
    for rid, argv in CLI_ROWS:
        marks = [pytest.mark.xfail(strict=True, reason=CLI_KNOWN[rid])] if rid in CLI_KNOWN else []
        out.append(pytest.param(argv, id=rid, marks=marks))
    return out


@pytest.mark.parametrize("argv", _cli_rows())
def test_cli_bad_input(argv, sweep_files, capsys):
    from vep_exact import cli

    argv = [a.format(**sweep_files) for a in argv]
    try:
        status = cli.main(argv)
    except SystemExit as exc:     # argparse or a command exiting by itself
        status = exc.code
    out, err = capsys.readouterr()
    assert status == 2, f"exit status {status!r}; stderr={err!r}"
    assert "Traceback" not in err and "Traceback" not in out
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, f"stderr must be one line, got {lines!r}"
    assert lines[0].startswith("vep: error:"), lines[0]


def test_creep_eta_zero_str_parameters():
    """A valid input: eta = 0, sigma below yield -> U jumps to sigma/mu and stays (no flow)."""
    from vep_exact import Heaviside, Material
    from vep_exact.creep import creep

    r = creep(Material("100", "0", Heaviside("0.1")), 5.0, [1.0])
    assert float(r.U[0]) == pytest.approx(0.05, rel=1e-15)


def test_cli_creep_eta_zero_above_yield_is_refused_as_unbounded(capsys):
    """eta = 0 above the yield stress: the flow is unbounded, refused in one line (exit 2), not printed as inf."""
    from vep_exact.cli import main

    code = main(["creep", "--yield", "heaviside", "--U_Y", "0.1", "--mu", "100", "--eta", "0",
                 "--stress", "20", "--time", "0:1:3", "--json"])
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    lines = [ln for ln in captured.err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("vep: error:") and "unbounded" in lines[0]
