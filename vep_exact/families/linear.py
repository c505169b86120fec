"""The piecewise-linear yield function between U_y and U_Y (paper eq. ``h_interpolate``): every closed form of the family."""

from __future__ import annotations

from dataclasses import dataclass

from ..context import FLOAT64
from ..errors import InvalidParameter, check_positive
from .base import YieldFunction

__all__ = ["Linear"]


@dataclass(frozen=True, slots=True)
class Linear(YieldFunction):
    """Piecewise-linear h between U_y and U_Y (eq. ``h_interpolate``).

    h = 0 for |U| <= U_y and h = (|U| - U_y)/(U_Y - U_y) above; h keeps growing
    past U_Y as printed, so a state prepared above U_Y relaxes back to U_Y.
    Loading branch (eq. ``finite_Um``, corrected, see docs/errata.md):
    U = U_Y - (U_Y - v0) exp(-delta/(U_Y - U_y)) from v0 >= U_y.
    """

    U_Y: object = 1.0
    U_y: object = 0.0
    kind = "linear"
    parameters = ("U_Y", "U_y")
    clipped = False

    def __post_init__(self):
        UY = check_positive("U_Y", self.U_Y)
        Uy = check_positive("U_y", self.U_y, allow_zero=True)
        if not Uy < UY:
            raise InvalidParameter(f"U_y={self.U_y!r} must be < U_Y={self.U_Y!r}")

    def _a(self, ctx):
        return self.U_Y_in(ctx) - self.U_y_in(ctx)

    def h(self, U, ctx=FLOAT64):
        U = ctx.fabs(self._U(U, ctx))
        Uy = self.U_y_in(ctx)
        return ctx.where(U <= Uy, 0 * U, (U - Uy) / self._a(ctx))

    def plastic_branch(self, v0, delta, ctx):
        UY = self.U_Y_in(ctx)
        return v0 - (UY - v0) * ctx.expm1(-delta / self._a(ctx))

    def plastic_strain(self, v0, v1, ctx):
        UY = self.U_Y_in(ctx)
        return -self._a(ctx) * ctx.log1p(-(v1 - v0) / (UY - v0))
