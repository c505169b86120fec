"""Progress bars (vep_exact.progress): on stderr only, never on stdout; forced on, off, or automatic."""

from __future__ import annotations

import io
import subprocess
import sys

import numpy as np
import pytest

from vep_exact import InvalidParameter, Material, PowerLaw, moduli
from vep_exact import progress as P


def test_forced_bar_writes_to_stderr_only(capsys):
    import tqdm  # noqa: F401  (the [test] extra installs it: missing, the test fails)
    m = Material(1.0, 0.1, PowerLaw(1.0, 2))
    r = moduli(m, np.logspace(-1, 1, 12), dps=15, progress=True)
    out, err = capsys.readouterr()
    assert out == "" and "12/12" in err
    assert r.storage.shape == (12,)


def test_off_and_auto_when_not_a_terminal(capsys):
    m = Material(1.0, 0.1, PowerLaw(1.0, 2))
    moduli(m, np.logspace(-1, 1, 12), dps=15, progress=False)
    moduli(m, [0.5, 2.0], dps=15, chunk=1)             # automatic: stderr is no terminal under pytest
    assert capsys.readouterr() == ("", "")


def test_automatic_bar_on_a_terminal_only_after_the_delay(monkeypatch):
    import tqdm  # noqa: F401
    buf = io.StringIO()
    buf.isatty = lambda: True
    monkeypatch.setattr(sys, "stderr", buf)
    bar = P.progress_bar(3, "test", None)
    assert bar.delay == P.DELAY          # short work shows nothing
    bar.close()


def test_bad_progress_value_and_missing_tqdm(monkeypatch):
    with pytest.raises(InvalidParameter, match="progress"):
        P.progress_bar(3, "x", "yes")
    monkeypatch.setattr(P, "_tqdm", lambda: None)
    with pytest.raises(InvalidParameter, match="tqdm"):
        P.progress_bar(3, "x", True)
    assert isinstance(P.progress_bar(3, "x", None), P._NoBar)


@pytest.mark.parametrize("fmt", ["--csv", "--json", None])
def test_cli_stdout_unchanged_by_progress(fmt):
    import tqdm  # noqa: F401
    cmd = [sys.executable, "-m", "vep_exact", "moduli", "--yield", "power", "--U_Y", "1", "--n", "2",
           "--gamma", "0.1:10:9:log", "--dps", "20"] + ([fmt] if fmt else [])
    plain = subprocess.run(cmd + ["--no-progress"], capture_output=True, text=True, check=True)
    bar = subprocess.run(cmd + ["--progress"], capture_output=True, text=True, check=True)
    assert plain.stdout == bar.stdout and plain.stderr == ""
    assert "9/9" in bar.stderr


def test_import_stays_light():
    code = "import sys, vep_exact; vep_exact.moduli; print(sorted(m for m in ('tqdm', 'distributed', 'dask') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
