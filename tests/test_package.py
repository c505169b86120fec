"""The package's public face: light import, explicit exports."""

import subprocess
import sys

import vep_exact


def test_import_is_light():
    code = ("import sys, vep_exact; from vep_exact import Heaviside, leg; leg(Heaviside(1.0), 0.0, 2.0); "
            "bad = [m for m in ('sympy', 'scipy', 'matplotlib', 'mpmath') if m in sys.modules]; print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_all_exports_resolve():
    for name in vep_exact.__all__:
        assert getattr(vep_exact, name) is not None, name


def test_no_export_is_shadowed_by_a_submodule():
    import importlib
    import pkgutil

    modules = {m.name for m in pkgutil.iter_modules(vep_exact.__path__)}
    assert not modules & set(vep_exact._EXPORTS), "an exported name is also a submodule name"
    for name in modules - {"__main__"}:
        importlib.import_module(f"vep_exact.{name}")
