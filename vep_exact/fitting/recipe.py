"""The paper's graphical recipe: mu, eta and U_Y read off an amplitude sweep, with the corrected coefficient.

Paper section "Comparison with experiments on emulsions and foams": mu is read
from the low-amplitude plateau of G', eta from the low-amplitude value (or the
minimum) of G'', and U_Y from the intersection of the G' plateau with its
large-amplitude power law G' ~ gamma^(-3/2).  Two corrections to the printed
text are built in (see docs/errata.md): the viscous loss modulus is
``eta * omega`` (eqs. ``eq:G-low-amplitude`` and ``eq:Gsecondhigh`` print
``G'' = eta``, which holds only for omega = 1 rad/s), and the plateau mu and
the power law C mu (U_Y/gamma)^(3/2) cross at gamma_c = C^(2/3) U_Y, not at
U_Y (C from :mod:`.asymptotic`): the recipe returns U_Y = gamma_c / C^(2/3).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter
from ..sweepio import Sweep
from .asymptotic import coefficient_of
from .parameters import check_kind, make_yield_function, natural_shape, unit_shape

__all__ = ["RecipeResult", "recipe", "as_sweep"]


@dataclass(frozen=True)
class RecipeResult:
    """Parameters read from a sweep without fitting (paper, "Comparison with experiments").

    Attributes
    ----------
    mu, eta, U_Y : float
        Shear modulus (Pa), viscosity (Pa s), saturation yield.
    coefficient : float
        The C used in G' ~ C mu (U_Y/gamma)^(3/2).
    crossing : float
        gamma_c where the plateau mu meets the power law (= C^(2/3) U_Y).
    amplitude : float
        A in G' = A gamma^(-3/2), fitted on the large-amplitude points.
    plateau_points, power_points : ndarray of int
        Indices (into the sorted sweep) of the points used.
    yield_kind : str
    shape : dict
        The shape parameters assumed (U_y or n).
    notes : tuple of str
    slope : float
        Diagnostic: the log-log slope of G' fitted freely on the power-law points
        (the model predicts -3/2 at large amplitude; a note is added when it is off by more than 0.25).

    Examples
    --------
    The recipe on the exact moduli of the abrupt model (mu = 1700 Pa,
    eta = 30 Pa s, U_Y = 0.045): mu and eta from the plateau are exact, U_Y
    from the crossing gamma_c = C^(2/3) U_Y within the accuracy of the
    graphical construction:

    >>> import numpy as np
    >>> from vep_exact.fitting import model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 40)
    >>> r = recipe(g, *model_moduli("heaviside", 1.7e3, 30.0, 0.045, g))
    >>> isinstance(r, RecipeResult), round(r.mu, 6), round(r.eta, 6), round(r.U_Y, 3)
    (True, 1700.0, 30.0, 0.044)
    >>> abs(r.crossing - r.coefficient ** (2 / 3) * r.U_Y) < 1e-15
    True
    """

    mu: float
    eta: float
    U_Y: float
    coefficient: float
    crossing: float
    amplitude: float
    plateau_points: np.ndarray
    power_points: np.ndarray
    yield_kind: str = "heaviside"
    shape: dict = field(default_factory=dict)
    notes: tuple = ()
    slope: float = -1.5

    def params(self):
        """The parameters as a dict (mu, eta, U_Y and the shape parameters)."""
        d = {"mu": self.mu, "eta": self.eta, "U_Y": self.U_Y}
        d.update(self.shape)
        return d

    def material(self):
        """The :class:`~vep_exact.material.Material` these parameters describe."""
        from ..material import Material

        return Material(self.mu, self.eta, make_yield_function(self.yield_kind, self.U_Y, **self._shape_kw()))

    def _shape_kw(self):
        return {k: v for k, v in self.shape.items()}


def as_sweep(sweep, Gp=None, Gpp=None, omega=None):
    """The :class:`~vep_exact.sweepio.Sweep` of a Sweep or of the arrays gamma, G', G''."""
    if isinstance(sweep, Sweep):
        if Gp is not None or Gpp is not None:
            raise InvalidParameter("give either a Sweep or the arrays gamma, Gp, Gpp")
        return sweep
    if Gp is None or Gpp is None:
        raise InvalidParameter("give a Sweep or the arrays gamma, Gp, Gpp")
    om = None if omega is None or np.ndim(omega) == 0 else np.asarray(omega, dtype=float)
    return Sweep(np.asarray(sweep, dtype=float), np.asarray(Gp, dtype=float), np.asarray(Gpp, dtype=float), om)


def recipe(sweep, Gp=None, Gpp=None, *, omega=1.0, yield_function="heaviside", U_y_ratio=0.0, n=2.0,
           eta_from="low", plateau_points=3, power_factor=4.0, min_power_points=2, **shape):
    """The paper's reading of mu, eta and U_Y off an amplitude sweep, with the corrected coefficient.

    Parameters
    ----------
    sweep : Sweep or array
        The sweep, or the strain amplitudes (then give ``Gp`` and ``Gpp``).
    omega : float
        Pulsation (rad/s) used when the sweep has no frequency column (default 1).
    yield_function : str
        The yield function whose asymptotic coefficient C is used (see
        :func:`asymptotic_coefficient`); ``U_y_ratio`` (linear) and ``n``
        (power), or ``**shape`` for another registered family, give its shape.
    eta_from : {"low", "min"}
        eta = G''/omega averaged over the ``plateau_points`` lowest amplitudes
        ("low", paper default) or its minimum over the sweep ("min", the
        paper's choice for the emulsion of its Fig. 5).
    plateau_points : int
        Number of lowest-amplitude points averaged (geometric mean) for mu and eta.
    power_factor : float
        The power law is fitted (slope fixed to -3/2) on the points with
        gamma >= power_factor * gamma_c, gamma_c found iteratively; if fewer
        than ``min_power_points`` qualify, the ``min_power_points`` largest
        amplitudes are used and a note says so.

    Returns
    -------
    RecipeResult

    Examples
    --------
    The emulsion of the paper's Fig. 5 (mu = 1.7e3 Pa, eta = 30 Pa s, U_Y = 0.045, h = (U/U_Y)^2):

    >>> from vep_exact.fitting import model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 50, 40)
    >>> gp, gpp = model_moduli("power", 1.7e3, 30.0, 0.045, g, n=2)
    >>> r = recipe(g, gp, gpp, yield_function="power", n=2)
    >>> round(r.mu), round(r.eta, 1), round(r.U_Y, 4)
    (1700, 30.0, 0.0443)
    """
    sw = as_sweep(sweep, Gp, Gpp).sorted()
    check_kind(yield_function)
    if eta_from not in ("low", "min"):
        raise InvalidParameter(f"eta_from={eta_from!r} must be 'low' or 'min'")
    k = int(plateau_points)
    if k < 1:
        raise InvalidParameter(f"plateau_points={plateau_points!r} must be >= 1")
    m = len(sw)
    if m < k + min_power_points:
        raise InvalidParameter(f"the sweep has {m} points; the recipe needs at least "
                               f"{k + min_power_points} (plateau_points + min_power_points)")
    if not power_factor > 0:
        raise InvalidParameter(f"power_factor={power_factor!r} must be > 0")
    w = sw.omega_or(omega)
    unit = unit_shape(yield_function, U_y_ratio=U_y_ratio, n=n, **shape)
    C = coefficient_of(yield_function, unit)
    low = np.arange(k)
    mu = float(np.exp(np.mean(np.log(sw.Gp[low]))))
    ratio = sw.Gpp / w
    eta = float(np.exp(np.mean(np.log(ratio[low])))) if eta_from == "low" else float(np.min(ratio))
    notes = []
    # power law with slope -3/2: log A = mean(log G' + 1.5 log gamma) over the selected points
    sel = np.arange(m - min_power_points, m)
    for _ in range(50):
        A = float(np.exp(np.mean(np.log(sw.Gp[sel]) + 1.5 * np.log(sw.gamma[sel]))))
        gc = (A / mu) ** (2.0 / 3.0)
        new = np.nonzero(sw.gamma >= power_factor * gc)[0]
        new = new[new >= k]
        if new.size < min_power_points:
            new = np.arange(m - min_power_points, m)
            if not notes:
                notes.append(f"fewer than {min_power_points} points beyond {power_factor:g} gamma_c: the power law "
                             f"uses the {min_power_points} largest amplitudes")
        if np.array_equal(new, sel):
            break
        sel = new
    frac = float(np.max(sw.Gp[sel]) / mu)
    if frac > 0.5:
        raise InvalidParameter("the sweep does not reach the large-amplitude regime (G' at the largest "
                               f"amplitudes is still {frac:.0%} of the plateau; the recipe needs G' < 50 %)")
    if gc >= sw.gamma[-1]:
        raise InvalidParameter("the sweep does not reach the large-amplitude regime "
                               f"(estimated crossing {gc:.3g} >= largest amplitude {sw.gamma[-1]:.3g})")
    if gc <= sw.gamma[k - 1]:
        notes.append("the estimated crossing lies inside the points averaged for the plateau")
    U_Y = gc / C ** (2.0 / 3.0)
    if sel.size >= 2 and np.ptp(np.log(sw.gamma[sel])) > 0:
        slope = float(np.polyfit(np.log(sw.gamma[sel]), np.log(sw.Gp[sel]), 1)[0])
    else:
        slope = -1.5
    if abs(slope + 1.5) > 0.25:
        notes.append(f"the large-amplitude slope of G' is {slope:.2f}, not the model's -3/2")
    return RecipeResult(mu, eta, U_Y, C, gc, A, low, sel, yield_function, natural_shape(yield_function, unit, U_Y),
                        tuple(notes), slope)
