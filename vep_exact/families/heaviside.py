"""The abrupt yield function h(U) = H(|U| - U_Y) (paper eq. ``eq:hHeaviside``): every closed form of the family."""

from __future__ import annotations

from dataclasses import dataclass

from ..context import FLOAT64
from ..errors import check_positive
from .base import YieldFunction

__all__ = ["Heaviside"]


# ---- stress-controlled scenes: the half period of a stress oscillation in closed form
def heaviside_oscillation_half(Y, load, u0, ctx):
    """Segments of [0, T/2] from U(0) = u0 under s(t) = s0 sin(w t) for the abrupt h at U_Y = Y.

    Elastic pieces in closed form (:class:`~vep_exact.stress_segments.SineStress`); the
    plastic piece stays at U = U_Y while s(t) exceeds U_Y, from the time U reaches U_Y
    (safeguarded Newton on the elastic closed form) to the time s(t) falls back to U_Y
    (eqs. ``eq:stresselasticviscous``, ``eq-evol-u-smooth`` with ``eq:hHeaviside``).
    """
    from ..stress_segments import Segment, scalar

    s0, w, lam, T2 = load.s0, load.w, load.lam, load.T2
    zero = 0 * T2
    if not s0 > Y:                          # s(t) never exceeds U_Y: elastic all along
        return [load.elastic_segment(zero, T2, u0)]
    a = ctx.asin(Y / s0)
    t2 = (ctx.pi - a) / w                   # s(t) = U_Y falling

    def first_hit(ta, Ua, tb):
        """First time in (ta, tb) where the elastic U reaches +U_Y (None if it does not)."""
        n = 64
        h = (tb - ta) / n
        prev_t, prev_g = ta, Ua - Y
        for k in range(1, n + 1):
            tk = ta + k * h if k < n else tb
            gk = load.elastic_U(ta, Ua, tk) - Y
            if gk >= 0 and prev_g < 0:
                return scalar(ctx.findroot(lambda x: load.elastic_U(ta, Ua, x) - Y, prev_t, tk,
                                           df=lambda x: load.rate(x, load.elastic_U(ta, Ua, x)), x0=tk,
                                           increasing=True, what="stress oscillation: U reaching U_Y"))
            prev_t, prev_g = tk, gk
        return None

    tY = first_hit(zero, u0, t2) if u0 < Y else zero
    if tY is None:
        return [load.elastic_segment(zero, T2, u0)]
    segs = [load.elastic_segment(zero, tY, u0)] if tY > 0 else []

    def plastic(t):
        # U = U_Y; the strain grows as int (s(t) - U_Y)/lambda dt
        e = (s0 * (ctx.cos(w * tY) - ctx.cos(w * t)) / w - Y * (t - tY)) / lam
        return Y + 0 * t, load.rate(t, Y), e

    segs.append(Segment("plastic", tY, t2, Y, plastic, U1=Y))
    segs.append(load.elastic_segment(t2, T2, Y))
    return segs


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
    #: h jumps from 0 to 1 at U_Y (see :attr:`YieldFunction.abrupt`)
    abrupt = True

    def __post_init__(self):
        check_positive("U_Y", self.U_Y)

    def stress_oscillation_half(self, load, u0, ctx):
        """The half period under s0 sin(w t) in closed form (eq. ``eq:hHeaviside``,
        :func:`heaviside_oscillation_half`)."""
        return heaviside_oscillation_half(self.U_Y_in(ctx), load, u0, ctx)

    def stress_oscillation_rtol(self, ctx):
        """The closed-form half period is exact to rounding: the periodic state is solved to 8 eps."""
        return 8 * ctx.eps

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

    def thresholds_scaled(self, k):
        """This yield function with U_Y divided by 2**k (h depends on U/U_Y only); see
        :meth:`YieldFunction.thresholds_scaled`."""
        from .base import _thresholds_divided

        return _thresholds_divided(self, k)


# ---- oscillating shear
import numpy as np  # noqa: E402
