"""Sweeps on executors (vep_exact.parallel): output identical digit for digit to the serial run, on
threads, local processes and a local dask cluster started here; pickling of materials and contexts."""

from __future__ import annotations

import pickle
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from functools import partial

import numpy as np
import pytest

from vep_exact import Heaviside, InvalidParameter, Linear, Material, PowerLaw, Sin2, moduli
from vep_exact.context import FLOAT64, mp
from vep_exact.cycle import cycle_amplitude, periodic_cycle
from vep_exact.parallel import SerialExecutor, chunks, sweep

FIELDS = ("gamma", "storage", "loss", "error_estimate", "U_m", "storage_error", "loss_error")
GAMMA_MP = [repr(float(v)) for v in np.logspace(-1, 2, 10)]


def _same(a, b):
    for f in FIELDS:
        x, y = np.asarray(getattr(a, f)), np.asarray(getattr(b, f))
        assert x.shape == y.shape and np.array_equal(x, y), f
    assert a.method == b.method


def test_contexts_materials_and_yield_functions_pickle():
    assert pickle.loads(pickle.dumps(FLOAT64)) is FLOAT64
    assert pickle.loads(pickle.dumps(mp(40))) is mp(40)
    for yf in (Heaviside("0.3"), Linear(1.0, 0.5), PowerLaw("1.0", "2.5"), Sin2(2.0)):
        m = Material(2.0, "0.1", yf)
        assert pickle.loads(pickle.dumps(m)) == m


def test_chunks_are_fixed_by_the_inputs():
    assert chunks(10, 4) == [(0, 4), (4, 8), (8, 10)]
    for bad in (0, -1, 2.5, True):
        with pytest.raises(InvalidParameter):
            chunks(10, bad)


@pytest.mark.parametrize("yf", [PowerLaw(1.0, 2.5), Sin2(1.0)], ids=repr)
def test_mp_sweep_on_processes_equals_the_serial_run(yf):
    m = Material(1.0, 0.1, yf)
    serial = moduli(m, GAMMA_MP, dps=20, executor=SerialExecutor())
    with ProcessPoolExecutor(2) as ex:
        par = moduli(m, GAMMA_MP, dps=20, executor=ex)
    _same(serial, par)
    # and the chunked serial run agrees with one plain call within the error estimates
    plain = moduli(m, GAMMA_MP, dps=20)
    for k in range(len(GAMMA_MP)):
        assert abs(plain.storage[k] - serial.storage[k]) <= plain.storage_error[k] + serial.storage_error[k]
        assert abs(plain.loss[k] - serial.loss[k]) <= plain.loss_error[k] + serial.loss_error[k]


def test_float64_sweep_on_threads_and_processes_equals_the_serial_run():
    m = Material(1.0, 0.1, PowerLaw(1.0, 2))
    g = np.logspace(-2, 3, 5000).reshape(50, 100)
    serial = moduli(m, g, executor=SerialExecutor(), chunk=2048)
    with ThreadPoolExecutor(3) as ex:
        _same(serial, moduli(m, g, executor=ex, chunk=2048))
    with ProcessPoolExecutor(2) as ex:
        _same(serial, moduli(m, g, executor=ex, chunk=2048))
    assert serial.storage.shape == (50, 100)


def test_scalar_and_bad_input_through_an_executor():
    m = Material(1.0, 0.1, Linear(1.0, 0.5))
    r = moduli(m, 1.8, executor=SerialExecutor())
    assert r.storage == moduli(m, 1.8).storage
    with pytest.raises(InvalidParameter):
        moduli(m, [1.0, -2.0], executor=SerialExecutor())
    with pytest.raises(InvalidParameter, match="Executor"):
        moduli(m, [1.0, 2.0], executor="processes")


def test_generic_sweep_in_order():
    m = Material(1.0, 0.0, Linear(1.0, 0.5))
    gs = [0.3, 0.9, 2.0, 7.0, 40.0]
    with ProcessPoolExecutor(2) as ex:
        out = sweep(partial(cycle_amplitude, m), gs, executor=ex)
    assert [float(u) for u in out] == [float(cycle_amplitude(m, g)) for g in gs]
    cycles = sweep(partial(periodic_cycle, m), gs, dps=20)
    assert [c.U_m for c in cycles] == [periodic_cycle(m, g, dps=20).U_m for g in gs]


def test_local_dask_cluster_gives_the_serial_digits():
    import distributed   # the [test] extra installs it: a missing one fails the test, never skips it
    m = Material(1.0, 0.1, PowerLaw("1.0", "2.5"))
    serial = moduli(m, GAMMA_MP, dps=20, executor=SerialExecutor())
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            par = moduli(m, GAMMA_MP, dps=20, executor=client.get_executor())
            _same(serial, par)
            # the command line on the same scheduler prints what the serial command prints
            cmd = [sys.executable, "-m", "vep_exact", "moduli", "--yield", "power", "--U_Y", "1.0", "--n", "2.5",
                   "--mu", "1", "--eta", "0.1", "--gamma", "0.1:100:10:log", "--dps", "20", "--csv"]
            one = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
            on_cluster = subprocess.run(cmd + ["--scheduler", cluster.scheduler_address], capture_output=True,
                                        text=True, check=True).stdout
            assert one == on_cluster and one.count("\n") == 12
            # several stresses of vep creep on the same scheduler: the serial digits
            cmd = [sys.executable, "-m", "vep_exact", "creep", "--yield", "power", "--U_Y", "1", "--n", "2.5",
                   "--mu", "1", "--eta", "1", "--stress", "1.5,3", "--time", "0:4:3", "--dps", "20", "--csv"]
            one = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
            on_cluster = subprocess.run(cmd + ["--scheduler", cluster.scheduler_address], capture_output=True,
                                        text=True, check=True).stdout
            assert one == on_cluster and one.count("\n") == 2 + 6 + 4


def test_cli_jobs_output_identical():
    cmd = [sys.executable, "-m", "vep_exact", "moduli", "--yield", "sin2", "--U_Y", "1", "--gamma", "0.1:100:9:log",
           "--dps", "20", "--json"]
    one = subprocess.run(cmd + ["--jobs", "1"], capture_output=True, text=True, check=True).stdout
    two = subprocess.run(cmd + ["--jobs", "2"], capture_output=True, text=True, check=True).stdout
    default = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    assert one == two == default and one.startswith("[")
    bad = subprocess.run(cmd + ["--jobs", "0"], capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.startswith("vep: error:") and bad.stdout == ""


def test_cycles_creeps_waveforms_on_processes_equal_the_serial_run():
    from vep_exact import parallel as P
    from vep_exact.waveform import waveform

    m = Material(1.0, 0.5, Linear(1.0, 0.3))
    with ProcessPoolExecutor(2) as ex:
        a = P.creeps(m, ["1.5", "2.0"], ["0.5", "2"], dps=20, executor=ex)
        c = P.periodic_cycles(m, [0.5, "2.0"], dps=20, executor=ex)
        w = P.sweep(partial(waveform, m), [0.5, "2.0"], executor=ex, points_per_cycle=64, dps=20)
    b = P.creeps(m, ["1.5", "2.0"], ["0.5", "2"], dps=20)
    for x, y in zip(a, b):
        assert list(x.U) == list(y.U) and list(x.strain) == list(y.strain)
    d = P.periodic_cycles(m, [0.5, "2.0"], dps=20)
    assert [x.U_m for x in c] == [y.U_m for y in d]
    w2 = [waveform(m, g, points_per_cycle=64, dps=20) for g in (0.5, "2.0")]
    for x, y in zip(w, w2):
        assert list(x.stress) == list(y.stress) and type(x.stress[1]) is type(y.stress[1])


def test_fits_side_by_side_equal_the_serial_fits():
    from vep_exact import read_sweep
    from vep_exact.fitting import compare_yield_functions

    sw = read_sweep(str(__import__("pathlib").Path(__file__).resolve().parent.parent / "examples" / "sweep.csv"))
    serial = compare_yield_functions(sw, kinds=["heaviside", "linear"])
    with ProcessPoolExecutor(2) as ex:
        par = compare_yield_functions(sw, kinds=["heaviside", "linear"], executor=ex)
    assert [r["kind"] for r in serial] == [r["kind"] for r in par]
    assert [r["aic"] for r in serial] == [r["aic"] for r in par]
    assert [r["fit"].params for r in serial] == [r["fit"].params for r in par]


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "vep_exact", *args], capture_output=True, text=True)


def test_cli_creep_cycle_waveform_several_values_jobs_identical(tmp_path):
    """vep creep (several --stress), vep cycle and vep waveform (several --gamma): --jobs 2 prints (writes) what
    --jobs 1 does, and each value's part is the single-value run's."""
    mat = ["--yield", "linear", "--U_Y", "1", "--U_y", "0.5", "--mu", "1", "--eta", "0.5", "--dps", "20"]
    creep = ["creep", *mat, "--stress", "0.7,1.5", "--time", "0:3:4", "--csv"]
    one, two = _cli(*creep, "--jobs", "1"), _cli(*creep, "--jobs", "2")
    assert one.returncode == 0 and one.stdout == two.stdout
    single = _cli("creep", *mat, "--stress", "1.5", "--time", "0:3:4", "--csv").stdout
    rows = [r for r in one.stdout.splitlines() if r.startswith("1.5,")]
    assert [r.split(",", 1)[1] for r in rows] == [r for r in single.splitlines()[2:6]]
    cycle = ["cycle", *mat, "--gamma", "0.7,1.8", "--points", "8"]
    one, two = _cli(*cycle, "--jobs", "1"), _cli(*cycle, "--jobs", "2")
    assert one.returncode == 0 and one.stdout == two.stdout and one.stdout.count("# gamma = ") == 2
    single = _cli("cycle", *mat, "--gamma", "1.8", "--points", "8", "--csv").stdout.splitlines()[2:]
    several = _cli(*cycle, "--csv").stdout.splitlines()[2:]
    assert [r.split(",", 1)[1] for r in several if r.startswith("1.8,")] == single
    wave = ["waveform", *mat, "--gamma", "0.7,1.8", "--points-per-cycle", "16", "--cycles", "1"]
    assert _cli(*wave, "--out", str(tmp_path / "a_{gamma}.csv"), "--jobs", "1").returncode == 0
    assert _cli(*wave, "--out", str(tmp_path / "b_{gamma}.csv"), "--jobs", "2").returncode == 0
    assert _cli("waveform", *mat, "--gamma", "1.8", "--points-per-cycle", "16", "--cycles", "1",
                "--out", str(tmp_path / "one.csv")).returncode == 0
    for g in ("0.7", "1.8"):
        assert (tmp_path / f"a_{g}.csv").read_text() == (tmp_path / f"b_{g}.csv").read_text()
    assert (tmp_path / "a_1.8.csv").read_text() == (tmp_path / "one.csv").read_text()
    bad = _cli(*wave)   # several amplitudes need a file name with {gamma}
    assert bad.returncode == 2 and bad.stderr.startswith("vep: error:") and bad.stdout == ""
