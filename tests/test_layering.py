"""The package's import graph: no cycles, no upward arrows, heavy libraries only where they belong.

Read from the source (every ``import`` statement, at module level or inside a function), so a lazy
import counts like any other: the graph is the design, not what one run happens to load.
"""

from __future__ import annotations

import ast
import pathlib
import subprocess
import sys

import pytest

import vep_exact

PKG = pathlib.Path(vep_exact.__file__).parent

# layers, bottom first: a module may import only from its own layer or below (within a layer, the
# graph must still be acyclic).  A module not listed here fails the test: every module has a place.
LAYERS = [
    ("errors",),
    ("outputs",),
    ("cache",),
    ("algorithms", "quadrature", "context", "quadrature_scalar"),
    ("chebyshev", "circular_segment", "couette_radial", "moduli_records", "precision", "measurement", "stress_segments", "symbolic_compile", "formula"),
    ("families",),
    ("material",),
    ("progress", "parallel", "segments", "stitch", "shear", "cycle", "heaviside_sweep", "scalar_families", "scalar_power",
     "moduli_scalar", "cycle_moduli", "certify_power", "certify_custom", "certify", "certify_scenes", "asymptotes",
     "amplitude_interpolant",
     "creep", "stress_history", "couette", "couette_creep", "couette_rotation", "phase", "reference"),
    ("derivation_sections", "symbolic", "symbolic_custom", "moduli_symbolic", "derivation_latex", "derivation_doc"),
    ("formatting", "plotting", "laos", "stress_laos", "couette_oscillation", "waveform", "sweepio", "fitting", "paper",
     "instruments"),
    ("cli", "cli_parallel", "commands", "__main__"),
]

#: modules allowed to import sympy: the symbolic side (derivations, compilation, the parser of user formulas)
SYMPY_OK = {"symbolic_compile", "symbolic", "symbolic_custom", "moduli_symbolic", "derivation_latex", "derivation_doc",
            "formula", "certify_custom"}


def _modules():
    out = {}
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG).with_suffix("")
        parts = rel.parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        name = ".".join(parts) if parts else ""
        out[name] = path
    return out


def _imports(name, path):
    """Package-internal modules and external top-level packages imported by module ``name``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    is_pkg = path.name == "__init__.py"
    here = name.split(".") if name else []
    base = here if is_pkg else here[:-1]
    internal, external = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("vep_exact"):
                    internal.add(a.name[len("vep_exact"):].lstrip("."))
                else:
                    external.add(a.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                if (node.module or "").startswith("vep_exact"):
                    mod = node.module[len("vep_exact"):].lstrip(".")
                    internal.add(mod)
                else:
                    external.add((node.module or "").split(".")[0])
                continue
            anchor = base[: len(base) - (node.level - 1)] if node.level > 1 else base
            mod = ".".join(anchor + ([node.module] if node.module else []))
            if node.module is None:  # from . import x, y
                for a in node.names:
                    internal.add(".".join(anchor + [a.name]))
            else:
                internal.add(mod)
    return {m for m in internal if m != name}, external


def _resolve(target, modules):
    """The module (or package) a dotted internal name refers to."""
    while target and target not in modules:
        target = target.rpartition(".")[0]
    return target


def _layer(name):
    top = name.split(".")[0] if name else ""
    for i, layer in enumerate(LAYERS):
        if top in layer or name in layer:
            return i
    return None


GRAPH = {}
EXTERNAL = {}
for _name, _path in _modules().items():
    ints, exts = _imports(_name, _path)
    GRAPH[_name] = {_resolve(t, _modules()) for t in ints} - {_name, ""}
    EXTERNAL[_name] = exts


@pytest.mark.parametrize("name", sorted(n for n in GRAPH if n))
def test_every_module_has_a_layer_and_imports_nothing_above_it(name):
    mine = _layer(name)
    assert mine is not None, f"{name} is in no layer of LAYERS"
    for dep in GRAPH[name]:
        other = _layer(dep)
        if dep.split(".")[0] == name.split(".")[0]:
            continue  # inside one subpackage: only the cycle test applies
        assert other is not None and other <= mine, f"{name} (layer {mine}) imports {dep} (layer {other})"


def test_no_import_cycles():
    # cycles among package-internal modules; a subpackage's __init__ importing its own submodules is
    # the one arrow that is allowed to point "down into" it, so submodule -> own package __init__ arrows
    # are dropped first (they are how a submodule reaches a sibling that the package re-exports)
    graph = {n: {d for d in deps if not (n.startswith(d + ".") and d)} for n, deps in GRAPH.items()}
    seen, stack, on_stack = set(), [], set()
    cycles = []

    def visit(n):
        seen.add(n)
        stack.append(n)
        on_stack.add(n)
        for d in sorted(graph.get(n, ())):
            if d in on_stack:
                cycles.append(stack[stack.index(d):] + [d])
            elif d not in seen:
                visit(d)
        stack.pop()
        on_stack.discard(n)

    for n in sorted(graph):
        if n not in seen:
            visit(n)
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_no_library_module_imports_the_command_line():
    for name, deps in GRAPH.items():
        if _layer(name) == len(LAYERS) - 1:
            continue
        assert not any(d.split(".")[0] in ("cli", "commands") for d in deps), f"{name} imports the CLI"


def test_sympy_only_on_the_symbolic_side():
    for name, exts in EXTERNAL.items():
        if "sympy" in exts:
            assert name in SYMPY_OK, f"{name} imports sympy"


def test_flint_only_in_the_certified_enclosures():
    for name, exts in EXTERNAL.items():
        if "flint" in exts:
            assert name == "certify", f"{name} imports flint"


def test_package_import_loads_numpy_only():
    code = ("import sys, vep_exact; vep_exact.Heaviside; vep_exact.Material; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'sympy', 'mpmath', 'scipy', 'matplotlib', 'flint'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_no_module_above_700_lines():
    long = {n: len(p.read_text(encoding="utf-8").splitlines()) for n, p in _modules().items()}
    assert not {n: k for n, k in long.items() if k > 700}
