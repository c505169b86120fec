"""The material: shear modulus, viscosity and yield function (paper eq. ``eq:stresselasticviscous``)."""

from __future__ import annotations

from dataclasses import dataclass

from .context import FLOAT64
from .errors import InvalidParameter, check_positive
from .families import YieldFunction

__all__ = ["Material"]


@dataclass(frozen=True, slots=True)
class Material:
    """An elastic-plastic-viscous material, validated on construction.

    Parameters
    ----------
    mu : real > 0
        Shear elastic modulus (Pa): elastic stress mu * U.
    eta : real >= 0
        Macroscopic viscosity (Pa s): viscous stress eta * d(eps)/dt.
    yield_function : YieldFunction
        h(U), with its plasticity yield U_y and saturation yield U_Y.

    Numbers may be given as str or Fraction so that an mp context reads them
    exactly (``Material("1.7e3", "30", Heaviside("0.045"))``).

    >>> from vep_exact import Material, Heaviside
    >>> Material(100.0, 15.0, Heaviside(0.2)).relaxation_time
    0.15
    """

    mu: object
    eta: object
    yield_function: YieldFunction

    def __post_init__(self):
        check_positive("mu", self.mu)
        check_positive("eta", self.eta, allow_zero=True)
        if not isinstance(self.yield_function, YieldFunction):
            raise InvalidParameter(
                f"yield_function={self.yield_function!r} must be a YieldFunction "
                "(Heaviside, Linear, PowerLaw, Sin2 or CustomYield)")

    @property
    def U_Y(self) -> float:
        """The saturation yield U_Y as a float (the parameter as given is ``yield_function.U_Y``)."""
        return float(self.yield_function.U_Y_in(FLOAT64))

    @property
    def U_y(self) -> float:
        """The plasticity yield U_y as a float."""
        return float(self.yield_function.U_y_in(FLOAT64))

    @property
    def relaxation_time(self) -> float:
        """lambda = eta / mu (s), the time scale of creep (paper, section "Creep")."""
        return float(self.eta) / float(self.mu)

    @property
    def yield_stress(self) -> float:
        """mu * U_Y (Pa), the stress at saturation of the elastic strain."""
        return float(self.mu) * self.U_Y

    def hardening_modulus(self, U, ctx=None):
        """Hardening modulus K = d sigma / d eps_P = mu (1/h(U) - 1) along a loading branch (Pa).

        From sigma = mu U, dU = (1 - h) d eps and d eps_P = h d eps (eqs. ``def_P``, ``def_h``).
        The paper's discussion prints K = 1/h(U) - 1 (a missing factor mu, see docs/errata.md).
        It vanishes at saturation and is infinite where h = 0 (purely elastic).
        """
        from .context import as_context

        ctx = as_context(ctx)
        mu = ctx.convert(self.mu)
        return mu * self.yield_function.hardening_ratio(U, ctx)

    def params(self, ctx):
        """(mu, eta) as numbers of the context ``ctx``."""
        return ctx.convert(self.mu), ctx.convert(self.eta)
