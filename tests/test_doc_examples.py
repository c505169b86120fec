"""Every code example of README.md and docs/*.md runs as written: the Python blocks of each page in
one interpreter (in order, as a reader would paste them), and the ``vep`` command lines of the
README's command-line block and of the ``console`` blocks, whose shown output must be printed."""

import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
ENV = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg")


def _blocks(page, lang):
    return re.findall(rf"^```{lang}\n(.*?)^```", page.read_text(encoding="utf-8"), re.M | re.S)


def _workdir(tmp_path):
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    return tmp_path


@pytest.mark.parametrize("page", [p for p in PAGES if _blocks(p, "python")], ids=lambda p: p.name)
def test_python_examples_run_as_written(page, tmp_path):
    code = "\n".join(_blocks(page, "python"))
    p = subprocess.run([sys.executable, "-c", code], cwd=_workdir(tmp_path), capture_output=True, text=True,
                       env=ENV, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]


def _commands(text, prompt):
    """(command, expected output lines or None) of a shell block; ``prompt``: lines start with "$ "."""
    out, lines = [], text.splitlines()
    i = 0
    while i < len(lines):
        ln = lines[i]
        i += 1
        if prompt and not ln.startswith("$ "):
            continue
        cmd = ln[2:] if prompt else ln
        while cmd.rstrip().endswith("\\") and i < len(lines):
            cmd = cmd.rstrip()[:-1] + " " + lines[i].strip()
            i += 1
        cmd = re.sub(r"\s+#\s.*$", "", cmd).strip()
        expected = []
        while prompt and i < len(lines) and lines[i].strip() and not lines[i].startswith("$ "):
            expected.append(lines[i])
            i += 1
        if cmd.startswith("vep "):
            out.append((cmd, expected or None))
    return out


def _cli_examples():
    out = []
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = readme[readme.index("## Command line"):]
    block = re.search(r"^```sh\n(.*?)^```", block, re.M | re.S).group(1)
    out += [("README.md", c, e) for c, e in _commands(block, prompt=False)]
    for page in PAGES:
        for b in _blocks(page, "console"):
            out += [(page.name, c, e) for c, e in _commands(b, prompt=True)]
    return out


# `vep paper` lines are left out: every figure is run by tests/test_paper.py (generate) and the guide's
# Python block, and a full paper run here would only repeat them
CLI = [ex for ex in _cli_examples() if shlex.split(ex[1])[1:2] != ["paper"]]


def test_the_pages_hold_command_examples():
    assert len(CLI) >= 14 and any(e for _, _, e in CLI)   # the README and guide command lines, vep paper aside


@pytest.mark.parametrize("page, cmd, expected", CLI, ids=[f"{p}: {c[:60]}" for p, c, _ in CLI])
def test_command_examples_run_as_written(page, cmd, expected, tmp_path):
    argv = shlex.split(cmd)[1:]
    if "--pdf" in argv and shutil.which("pdflatex") is None and not os.environ.get("CI"):
        pytest.skip("needs pdflatex (outside CI; .ci/run installs texlive, so CI runs it)")
    p = subprocess.run([sys.executable, "-m", "vep_exact", *argv], cwd=_workdir(tmp_path), capture_output=True,
                       text=True, env=ENV, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    if expected and not any(ln.strip() == "..." or "(...)" in ln for ln in expected):
        assert p.stdout.splitlines() == expected
