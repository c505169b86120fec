"""vep_exact: the scalar elastic-plastic-viscous model of slowly sheared foams and emulsions, solved exactly.

The model (Marmottant & Graner):

    d(eps)/dt = dU/dt + epsdot_P                  total = elastic + plastic strain rate
    epsdot_P  = h(U) H(U epsdot) epsdot           plasticity only while loading
    sigma     = mu U + eta epsdot                 elastic + viscous stress

Importing the package is light: it imports numpy only.  sympy is imported by
the symbolic functions, mpmath by the high-precision contexts, scipy by the
numerical reference and the fits, matplotlib by the plots.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

# public name -> module that defines it (imported on first use)
_EXPORTS = {
    # errors
    "VepError": "errors", "InvalidParameter": "errors", "NoConvergence": "errors",
    # contexts
    "FLOAT64": "context", "mp": "context",
    # materials and yield functions
    "Material": "material",
    "YieldFunction": "families", "Heaviside": "families", "Linear": "families",
    "PowerLaw": "families", "Sin2": "families",
    "CustomYield": "families",
    # imposed shear
    "leg": "shear", "elastic_strain": "shear", "imposed_shear": "shear",
    "startup": "shear", "flow_curve": "shear", "ShearResult": "shear",
    # strain histories and oscillating shear
    "Segment": "segments", "Path": "segments", "strain_history": "stitch",
    "moduli": "cycle_moduli", "storage_modulus": "cycle_moduli", "loss_modulus": "cycle_moduli",
    "ModuliResult": "cycle_moduli", "periodic_cycle": "cycle", "PeriodicCycle": "cycle",
    "cycle_amplitude": "cycle", "transient_cycles": "cycle", "moduli_asymptotes": "asymptotes",
    "harmonics": "laos", "laos_measures": "laos", "lissajous": "laos", "srfs": "laos",
    # stress-controlled scenes
    "CreepResult": "creep", "yield_time": "creep", "long_time_rate": "creep",
    "effective_viscosity": "creep", "recovery": "stress_history",
    "stress_oscillation": "stress_history", "StressOscillationResult": "stress_history",
    "StressHistoryResult": "stress_history",
    "phase_trajectory": "phase", "crossover_lines": "phase", "weissenberg": "phase",
    # the independent numerical reference (needs scipy)
    "strain_history_reference": "reference", "oscillation_reference": "reference",
    "moduli_reference": "reference", "stress_history_reference": "reference", "creep_reference": "reference",
    # data: amplitude sweeps, fits, LAOS waveforms
    "Sweep": "sweepio", "read_sweep": "sweepio", "write_sweep": "sweepio",
    "read_sweep_text": "sweepio", "asymptotic_coefficient": "asymptotes", "RecipeResult": "fitting",
    "recipe": "fitting", "fit_sweep": "fitting", "compare_yield_functions": "fitting", "FitResult": "fitting",
    "Waveform": "waveform", "fft_harmonics": "waveform", "read_laos": "waveform",
    # custom yield functions
    "parse_formula": "formula",
    # the stores kept across calls
    "clear_cache": "cache", "cache_info": "cache",
}

# Functions named like their module (creep.creep, stress_history.stress_history, waveform.waveform)
# are not exported here: a submodule import would shadow them.  Import them from their modules.
__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name):
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'vep_exact' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return __all__
