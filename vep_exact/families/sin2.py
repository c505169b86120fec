"""The yield function h(U) = sin^2(pi |U| / (2 U_Y)), clipped at 1 beyond U_Y: every closed form of the family."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..context import FLOAT64
from ..errors import check_positive
from .base import YieldFunction

__all__ = ["Sin2"]


@dataclass(frozen=True, slots=True)
class Sin2(YieldFunction):
    """h(U) = sin^2(pi |U| / (2 U_Y)) for |U| <= U_Y, and 1 beyond.

    ``U_Y`` is the saturation yield as defined in the paper (smallest U with
    h = 1).  The paper's Table I writes sin^2(U/U_Y), which saturates at
    (pi/2) U_Y and decreases beyond: use :meth:`from_paper` for that
    parametrisation (see docs/errata.md).  Loading branch from v0:
    tan(k U) = tan(k v0) + k delta with k = pi/(2 U_Y), written as
    U = v0 + atan(k delta / (1 + T0 (T0 + k delta)))/k.
    """

    U_Y: object = 1.0
    kind = "sin2"
    parameters = ("U_Y",)
    clipped = True
    U_y = 0.0

    def __post_init__(self):
        check_positive("U_Y", self.U_Y)

    def one_minus_h_near_saturation(self, ctx):
        """1 - h = cos^2(k u) = sin^2(k q) at q = U_Y - u, k = pi/(2 U_Y) (Table ``tab:hfunctions``,
        no cancellation as q -> 0);
        see :meth:`YieldFunction.one_minus_h_near_saturation`."""
        k = self._k(ctx)

        def one_minus_h(q, u):
            s = ctx.sin(k * q)
            return s * s

        return one_minus_h

    def h_analytic_at_zero(self) -> bool:
        """sin^2(k U) is analytic at U = 0."""
        return True

    def loading_h_function(self, ctx):
        """sin^2(k u) on the loading branch, 1 beyond U_Y (Table ``tab:hfunctions``);
        see :meth:`YieldFunction.loading_h_function`."""
        if not ctx.is_mp:
            return YieldFunction.loading_h_function(self, ctx)
        m, k, Y = ctx.mp, self._k(ctx), self.U_Y_in(ctx)
        return lambda u: m.sin(k * u) ** 2 if u < Y else m.one

    @classmethod
    def from_paper(cls, a):
        """The paper's h = sin^2(U/a) (Table I), clipped at its saturation U_Y = pi a / 2."""
        check_positive("a", a)
        if isinstance(a, (int, float)):
            return cls(math.pi * float(a) / 2)
        return cls(f"{math.pi * float(a) / 2!r}")

    def _k(self, ctx):
        return ctx.pi / (2 * self.U_Y_in(ctx))

    def h(self, U, ctx=FLOAT64):
        U = ctx.fabs(self._U(U, ctx))
        s = ctx.sin(self._k(ctx) * ctx.where(U < self.U_Y_in(ctx), U, 0 * U))
        return ctx.where(U < self.U_Y_in(ctx), s * s, 1 + 0 * U)

    def plastic_branch(self, v0, delta, ctx):
        UY = self.U_Y_in(ctx)
        k = self._k(ctx)
        below = v0 < UY
        # tan(k v0) = 1/tan(k (U_Y - v0)): the complement keeps its digits near saturation
        w0 = ctx.where(below, UY - v0, UY + 0 * v0)
        T0 = ctx.cos(k * w0) / ctx.sin(k * w0)
        kd = k * delta
        inc = ctx.atan(kd / (1 + T0 * (T0 + kd))) / k
        return ctx.where(below, v0 + inc, v0)

    def plastic_strain(self, v0, v1, ctx):
        k = self._k(ctx)
        UY = self.U_Y_in(ctx)
        ok = v1 < UY
        v1c = ctx.where(ok, v1, v0)
        # cos(k v) = sin(k (U_Y - v)), accurate near saturation
        val = ctx.sin(k * (v1c - v0)) / (k * ctx.sin(k * (UY - v0)) * ctx.sin(k * (UY - v1c)))
        return ctx.where(ok, val, ctx.where(v1 > v0, ctx.inf + 0 * v0, 0 * v0))
