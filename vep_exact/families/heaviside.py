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

    # ---- oscillating shear: the cycle, its moduli and their large-amplitude coefficients in closed form
    abrupt = True

    def abrupt_cycle(self, gamma, ctx):
        """(U_m, Lp_m): U_m = min(gamma, U_Y) (eq. (C)), and the plastic strain 2 (gamma - U_Y) of the up-leg."""
        UY = self.U_Y_in(ctx)
        elastic = np.asarray(gamma <= UY, dtype=bool)
        return ctx.where(elastic, gamma, UY + 0 * gamma), ctx.where(elastic, 0 * gamma, 2 * (gamma - UY))

    def abrupt_moduli(self, gamma, ctx):
        """G'/mu = (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma)), and G''_ep/mu = (4/pi)(U_Y/gamma)(1 - U_Y/gamma)
        for gamma > U_Y (eq. ``G''integral``); 1 and 0 below."""
        from ..circular_segment import segment_angle, x_minus_sin

        UY = self.U_Y_in(ctx)
        el = np.asarray(gamma <= UY, dtype=bool)
        gp = ctx.where(el, 2 * UY + 0 * gamma, gamma)
        r = UY / gp
        q = (gp - UY) / gp
        x = segment_angle(r, q, ctx)
        g1 = ctx.where(el, 1 + 0 * gamma, x_minus_sin(x, ctx) / (2 * ctx.pi))
        g2 = ctx.where(el, 0 * gamma, 4 * r * q / ctx.pi)
        return g1, g2

    def large_amplitude_closed_form(self, ctx):
        """A = 16/(3 pi) (the paper prints 4/pi, eq. ``Gsecondhigh``: docs/errata.md) and B = -4/pi."""
        return 16 / (3 * ctx.pi), -4 / ctx.pi


# ---- oscillating shear
import numpy as np  # noqa: E402
