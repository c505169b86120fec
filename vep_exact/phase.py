"""The scalar phase diagram in the (strain rate, U) plane (paper, Fig. ``diagramme_vep``).

A volume element is a point (d(eps)/dt, U); a scene is a trajectory in this plane.
The crossover lines of the paper, with the macroscopic Weissenberg number
Wi_M = eta d(eps)/dt / mu (eq. ``def_CaM``):

* elastic / fluid: mu U = eta d(eps)/dt, i.e. Wi_M = U (a straight line through 0);
* plastic / fluid: eta d(eps)/dt = mu U_Y, i.e. Wi_M = U_Y (a vertical line at
  the rate mu U_Y / eta);
* elastic / plastic: |U| = U_Y (and the plasticity onset |U| = U_y).

Under an imposed stress sigma every state lies on the line sigma = mu U + eta
d(eps)/dt, so a creep trajectory runs along a straight line of slope -eta/mu.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InvalidParameter
from .material import Material

__all__ = ["PhaseTrajectory", "phase_trajectory", "weissenberg", "crossover_lines", "plot_phase"]


@dataclass(frozen=True)
class PhaseTrajectory:
    """Points (strain_rate, U) of a scene, with Wi_M = eta rate / mu at each point.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.creep import creep
    >>> m = Material(1.0, 1.0, Heaviside(1.0))
    >>> tr = phase_trajectory(m, creep(m, 1.5, [0.0, 3.0]))
    >>> isinstance(tr, PhaseTrajectory), tr.U.tolist(), tr.Wi.tolist()   # rate (1.5 - 1)/1 once yielded
    (True, [0.0, 1.0], [1.5, 0.5])
    """

    strain_rate: np.ndarray
    U: np.ndarray
    Wi: np.ndarray


def weissenberg(material: Material, strain_rate):
    """Wi_M = eta d(eps)/dt / mu (paper eq. ``def_CaM``), float64 array.

    >>> from vep_exact import Material, Heaviside
    >>> float(weissenberg(Material(2.0, 4.0, Heaviside(0.1)), 0.5))
    1.0
    """
    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    try:
        r = np.asarray(strain_rate, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter(f"strain_rate={strain_rate!r} must be real numbers") from None
    if not np.all(np.isfinite(r)):
        raise InvalidParameter(f"strain_rate={strain_rate!r} must be finite")
    return float(material.eta) * r / float(material.mu)


def phase_trajectory(material: Material, result) -> PhaseTrajectory:
    """The trajectory of a result that has ``strain_rate`` and ``U`` (creep, stress history, ...),
    or of a pair (strain_rate, U) (e.g. from ``StressOscillationResult.evaluate``).

    >>> from vep_exact import Material, Heaviside
    >>> from vep_exact.creep import creep
    >>> m = Material(1.0, 1.0, Heaviside(1.0))
    >>> tr = phase_trajectory(m, creep(m, 2.0, [0.0, 5.0]))
    >>> [float(x) for x in tr.U], [float(x) for x in tr.Wi]
    ([0.0, 1.0], [2.0, 1.0])
    """
    if isinstance(result, (tuple, list)) and len(result) == 2:
        rate, U = (np.asarray(np.asarray(x, dtype=object).astype(float), dtype=float) for x in result)
    else:
        try:
            rate = np.asarray(np.asarray(result.strain_rate, dtype=object).astype(float))
            U = np.asarray(np.asarray(result.U, dtype=object).astype(float))
        except AttributeError:
            raise InvalidParameter("result must have strain_rate and U arrays, "
                                   "or be a pair (strain_rate, U)") from None
    if rate.shape != U.shape:
        raise InvalidParameter(f"strain_rate and U must have the same shape ({rate.shape} != {U.shape})")
    return PhaseTrajectory(rate, U, weissenberg(material, rate))


def crossover_lines(material: Material, rates=None, num=200):
    """The crossover lines as arrays (float64).

    Returns a dict:
    ``rate``: strain rates (default 0 .. 3 mu U_Y/eta);
    ``U_elastic_fluid``: U = eta rate / mu (Wi_M = U);
    ``rate_plastic_fluid``: the rate mu U_Y / eta where Wi_M = U_Y (inf if eta = 0);
    ``U_Y``, ``U_y``: the elastic/plastic thresholds.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> lines = crossover_lines(Material(1.0, 2.0, Heaviside(0.5)), rates=[1.0])
    >>> lines["U_elastic_fluid"].tolist(), lines["rate_plastic_fluid"]     # eta rate/mu, mu U_Y/eta
    ([2.0], 0.25)
    """
    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    mu, eta = float(material.mu), float(material.eta)
    UY = material.U_Y
    r_pf = mu * UY / eta if eta > 0 else np.inf
    if rates is None:
        top = 3 * r_pf if np.isfinite(r_pf) else 1.0
        rates = np.linspace(0.0, top, int(num))
    rates = np.asarray(rates, dtype=float)
    if not np.all(np.isfinite(rates)):
        raise InvalidParameter("rates must be finite")
    return {"rate": rates, "U_elastic_fluid": eta * rates / mu, "rate_plastic_fluid": r_pf,
            "U_Y": UY, "U_y": material.U_y}


def plot_phase(material: Material, *results, ax=None, labels=None):
    """Plot trajectories and the crossover lines with matplotlib (imported here); returns the axes.

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> from vep_exact.creep import creep
    >>> from vep_exact.plotting import new_figure
    >>> m = Material(1.0, 1.0, Heaviside(1.0))
    >>> fig, axes = new_figure()
    >>> ax = plot_phase(m, creep(m, 1.5, np.linspace(0, 3, 50)), ax=axes[0, 0], labels=["creep"])
    >>> ax is axes[0, 0]
    True
    """
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise InvalidParameter("plot_phase needs matplotlib (pip install matplotlib)") from exc
    if ax is None:
        _, ax = plt.subplots()
    trs = [phase_trajectory(material, r) for r in results]
    rmax = max([float(np.max(np.abs(t.strain_rate[np.isfinite(t.strain_rate)]), initial=0)) for t in trs] + [0.0])
    lines = crossover_lines(material)
    if rmax > 0:
        lines = crossover_lines(material, np.linspace(0, 1.1 * rmax, 200))
    ax.plot(lines["rate"], lines["U_elastic_fluid"], "k--", lw=1, label="elastic/fluid  Wi_M = U")
    if np.isfinite(lines["rate_plastic_fluid"]):
        ax.axvline(lines["rate_plastic_fluid"], color="k", ls=":", lw=1, label="plastic/fluid  Wi_M = U_Y")
    ax.axhline(lines["U_Y"], color="grey", lw=1, label="U = U_Y")
    if lines["U_y"] > 0 and lines["U_y"] < lines["U_Y"]:
        ax.axhline(lines["U_y"], color="grey", lw=0.5, ls="-.", label="U = U_y")
    for i, t in enumerate(trs):
        ax.plot(t.strain_rate, t.U, "-", label=None if labels is None else labels[i])
    ax.set_xlabel("strain rate (1/s)")
    ax.set_ylabel("elastic strain U")
    ax.legend(fontsize="small")
    return ax
