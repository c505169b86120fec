"""The API reference pages (``docs/api/*.rst``), written from the package's own ``__all__`` lists.

One page per group of the package (families, scenes, analysis, data,
reference, command line), one section per module with its docstring, and an
autosummary table of every public name of the module; each name gets its own
page (``docs/api/generated``).  A name that ``vep_exact`` exports at the top
level is documented there (``vep_exact.moduli``), every other one under its
module (``vep_exact.families.register``).  Written at every build, so a name
added to an ``__all__`` appears without editing the docs.
"""

from __future__ import annotations

import importlib
import os

#: (page, title, introduction, modules) in the order of the API index
GROUPS = [
    ("families", "Materials and yield functions",
     "The material (``mu``, ``eta``, a yield function), the yield-function families and their "
     "registry, the number contexts (float64 and any-precision mpmath) and the errors.",
     ["material", "families", "formula", "context", "errors"]),
    ("scenes", "Scenes: imposed strain, oscillation, imposed stress",
     "Each scene of the paper as a closed form or an exact segment-stitching: shear from rest and "
     "strain histories, the periodic cycle and its moduli with their asymptotes, creep, recovery "
     "and stress histories, the phase diagram, and the Couette cell (a torque instead of a stress: every "
     "radius its own stress-controlled point).",
     ["shear", "segments", "stitch", "cycle", "cycle_moduli", "asymptotes", "amplitude_interpolant",
      "creep", "stress_segments", "stress_history", "phase", "couette", "couette_creep", "couette_rotation"]),
    ("analysis", "Analysis: LAOS, fits, figures",
     "Higher harmonics and LAOS measures of the exact cycle, fits of measured amplitude sweeps, "
     "and the figures of the paper.",
     ["laos", "stress_laos", "couette_oscillation", "fitting", "plotting", "paper"]),
    ("data", "Data: sweeps, waveforms, number formatting",
     "Reading and writing amplitude sweeps and LAOS waveforms, and the printing of numbers at "
     "full precision.",
     ["measurement", "sweepio", "waveform", "instruments", "formatting"]),
    ("reference", "The independent numerical reference",
     "An ODE integration of the model (scipy or mpmath), independent of the closed forms; the "
     "tests hold every exact result against it.",
     ["reference"]),
    ("precision", "Precision: exact inputs, guard digits, certified enclosures",
     "How a result at dps digits is computed: decimal inputs read as exact rationals, guard digits "
     "chosen from the conditioning, one final rounding; and the certified enclosures (Arb balls of "
     "python-flint) of the moduli, the loading from rest, creep and the cycle amplitude.",
     ["precision", "certify", "certify_scenes"]),
    ("speed", "Speed: parallel sweeps, progress, the cache",
     "Sweeps on any concurrent.futures executor with the digits of the serial run, progress bars on "
     "standard error, and the bounded stores of tables and interpolants kept across calls.",
     ["parallel", "progress", "cache"]),
    ("symbolic", "Symbolic derivations (sympy)",
     "The closed forms derived by sympy from the model's equations, their compilation to numpy "
     "and mpmath functions, the symbolic moduli, and the derivation document (``vep derive``).  "
     "These modules import sympy; the numerical paths never do.",
     ["symbolic", "symbolic_compile", "symbolic_custom", "moduli_symbolic", "derivation_sections",
      "derivation_latex", "derivation_doc"]),
    ("internals", "Internals: numerical building blocks",
     "The modules the scenes are built on, shown here for their documentation (what they compute "
     "and how); their functions are not part of the public interface and may change.",
     ["algorithms", "quadrature", "circular_segment", "outputs", "families.base", "families.heaviside",
      "families.linear", "families.power", "families.sin2", "families.custom", "families.power_strain",
      "families.creep_quadrature", "families.stress_ode", "families.custom_table", "families.gauss_collocation",
      "moduli_scalar", "scalar_families", "scalar_power", "heaviside_sweep", "quadrature_scalar", "cli_parallel",
      "fitting.solve", "fitting.covariance", "fitting.likelihood", "fitting.profile", "fitting.identification",
      "fitting.resampling", "fitting.bayes", "fitting.compare", "fitting.joint", "fitting.joint_problem",
      "fitting.protocols", "fitting.starts", "fitting.forward_waveform", "fitting.plot_measurements",
      "couette_radial", "moduli_records", "certify_power", "certify_custom"]),
]

#: pages whose modules are shown by their docstring alone (no table, no page per name)
DOCSTRING_ONLY = {"internals"}


def _with_names():
    return {m for page, _, _, modules in GROUPS if page not in DOCSTRING_ONLY for m in modules}


def _kind(obj):
    if isinstance(obj, type):
        return "class"
    if callable(obj):
        return "function"
    return "data"


def public_names(modname):
    """[(documented full name, kind)] of a module's ``__all__``: the top-level name where ``vep_exact``
    exports the same object, the module's otherwise.  A name the module re-exports from another
    module of the reference is documented there, once."""
    import vep_exact

    mod = importlib.import_module(f"vep_exact.{modname}")
    elsewhere = {f"vep_exact.{m}" for m in _with_names()} - {mod.__name__}
    out = []
    for name in getattr(mod, "__all__", []):
        obj = getattr(mod, name)
        if getattr(obj, "__module__", None) in elsewhere and callable(obj):
            continue
        top = name in vep_exact.__all__ and getattr(vep_exact, name) is obj
        out.append((f"vep_exact.{name}" if top else f"vep_exact.{modname}.{name}", _kind(obj)))
    return out


def _section(modname, names=True):
    title = f"``vep_exact.{modname}``"
    lines = [title, "-" * len(title), "", f".. automodule:: vep_exact.{modname}", "",
             ".. currentmodule:: vep_exact", ""]
    if not names:
        return lines
    names = public_names(modname)
    for kind in ("class", "function", "data"):
        chosen = [full for full, k in names if k == kind]
        if not chosen:
            continue
        heading = {"class": "Classes", "function": "Functions", "data": "Constants"}[kind]
        lines += [f".. rubric:: {heading}", "", ".. autosummary::", "   :toctree: generated",
                  f"   :template: autosummary/{kind}.rst", ""]
        lines += [f"   ~{full[len('vep_exact.'):]}" for full in chosen]
        lines.append("")
    return lines


def write_pages(docs_dir):
    api = os.path.join(docs_dir, "api")
    os.makedirs(api, exist_ok=True)
    for page, title, intro, modules in GROUPS:
        # the theme shows the page's sections on the right; here a plain list of the modules
        # (a ``contents`` directive is refused by furo)
        lines = [title, "=" * len(title), "", intro, "", ".. rubric:: Modules", ""]
        lines += [f"* :mod:`vep_exact.{m}`" for m in modules] + [""]
        for modname in modules:
            lines += _section(modname, page not in DOCSTRING_ONLY)
        _write(os.path.join(api, f"{page}.rst"), "\n".join(lines) + "\n")


def _write(path, text):
    """Write only on a change (an unchanged page keeps its time stamp and is not re-read)."""
    if os.path.exists(path):
        with open(path, encoding="utf-8") as fh:
            if fh.read() == text:
                return
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
