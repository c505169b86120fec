"""The abrupt yield function h(U) = H(|U| - U_Y) (paper eq. ``eq:hHeaviside``): every closed form of the family."""

from __future__ import annotations

from dataclasses import dataclass

from ..context import FLOAT64
from ..errors import check_positive
from .base import YieldFunction

__all__ = ["Heaviside"]


@dataclass(frozen=True, slots=True)
class Heaviside(YieldFunction):
    """Abrupt transition h(U) = H(|U| - U_Y) (eq. ``eq:hHeaviside``); U_y = U_Y.

    >>> Heaviside(U_Y=0.2).h([0.1, 0.2, -0.3])
    array([0., 1., 1.])
    """

    U_Y: object = 1.0
    kind = "heaviside"
    parameters = ("U_Y",)
    clipped = True

    def __post_init__(self):
        check_positive("U_Y", self.U_Y)

    @property
    def U_y(self):
        """The plasticity yield equals the saturation yield (the parameter as given)."""
        return self.U_Y

    def h(self, U, ctx=FLOAT64):
        U = self._U(U, ctx)
        return ctx.where(ctx.fabs(U) >= self.U_Y_in(ctx), 1 + 0 * U, 0 * U)

    def plastic_branch(self, v0, delta, ctx):
        # at or above U_Y, h = 1: the state does not move under loading
        return v0 + 0 * delta

    def plastic_strain(self, v0, v1, ctx):
        # the plastic branch of the abrupt transition is the point U = U_Y: going past it takes infinite strain
        return ctx.where(v1 > v0, ctx.inf + 0 * v0, 0 * v0)
