"""The piecewise-linear yield function between U_y and U_Y (paper eq. ``h_interpolate``): every closed form of the family."""

from __future__ import annotations

from dataclasses import dataclass

from ..context import FLOAT64
from ..errors import InvalidParameter, check_positive
from .base import YieldFunction

__all__ = ["Linear"]


# ---- stress-controlled scenes: the creep segments of a linear h (shared with the power law n = 1)
def linear_creep_plastic(fr, a):
    """Plastic creep segment of h = (u - U_y)/a (a = U_Y - U_y), in the loading frame ``fr``.

    With w the distance to the asymptote and kappa = t/(lambda a), partial
    fractions of t = lambda int dU/((s - U)(1 - h)) give kappa = int dw/(w (w + g)),
    inverted in closed form (:meth:`~vep_exact.stress_segments.LoadingFrame.kappa_inverse`);
    the strain is a log((c2 + w0)/(c2 + w)) (paper, section "Creep under constant applied stress",
    eq. ``eq-evol-u-smooth`` with the h of eq. ``h_interpolate``).
    """
    mu, eta = fr.mu, fr.eta

    def solve(t):
        kappa = fr.tau(t) * mu / (eta * a)
        w, delta = fr.kappa_inverse(kappa)
        return w, delta, a * fr.log1p_delta_over(fr.c2, w, delta, kappa)

    return fr.segment(solve)


def linear_creep_above_saturation(w0, gp, Y, a, d, mu, eta, t0, ctx):
    """Creep of h = (u - U_y)/a from a state above saturation, u0 = U_Y + w0 < s (h > 1 there).

    u relaxes back to U_Y while the material flows: with w = u - U_Y and g' = s - U_Y > w0,
    t/(lambda a) = int_w^w0 dw'/(w'(g' - w')), so w = g' w0 e^-x / (g' + w0 expm1(-x)),
    x = g' t/(lambda a); the strain is a log(w0/w) = a (x + log1p(w0 expm1(-x)/g'))
    (eq. ``eq-evol-u-smooth`` with the h of eq. ``h_interpolate`` continued past U_Y).
    """
    from ..stress_segments import Segment

    def evaluate(t):
        x = gp * (ctx.array(t) - t0) * mu / (eta * a)
        em = ctx.expm1(-x)
        den = gp + w0 * em
        w = gp * w0 * ctx.exp(-x) / den
        delta = w0 * (-em) * (gp - w0) / den           # w0 - w, without cancellation
        u = Y + w0 - delta
        rate = (gp - w) * mu / eta
        strain = a * (x + ctx.log1p(w0 * em / gp))
        return d * u, d * rate, d * strain

    return Segment("plastic", t0, ctx.inf, d * (Y + w0), evaluate, rate_inf=d * gp * mu / eta)


@dataclass(frozen=True, slots=True)
class Linear(YieldFunction):
    """Piecewise-linear h between U_y and U_Y (eq. ``h_interpolate``).

    h = 0 for |U| <= U_y and h = (|U| - U_y)/(U_Y - U_y) above; h keeps growing
    past U_Y as printed, so a state prepared above U_Y relaxes back to U_Y.
    Loading branch (eq. ``finite_Um``, corrected, see docs/errata.md):
    U = U_Y - (U_Y - v0) exp(-delta/(U_Y - U_y)) from v0 >= U_y.

    Examples
    --------
    >>> yf = Linear(U_Y=1.0, U_y=0.5)
    >>> [float(yf.h(u)) for u in (0.25, 0.75, 1.0)]       # 0 below U_y, then linear: 1 at U_Y
    [0.0, 0.5, 1.0]

    With U_y = 0, dU/deps = 1 - U/U_Y from rest: U = U_Y (1 - exp(-eps/U_Y)) while U < U_Y.

    >>> import math
    >>> abs(float(Linear(1.0, 0.0).loading(0.0, 2.0)) - (1 - math.exp(-2.0))) < 1e-15
    True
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

    def creep_plastic_segment(self, fr, ctx):
        """Plastic creep segment in closed form (:func:`linear_creep_plastic`, a = U_Y - U_y)."""
        return linear_creep_plastic(fr, self._a(ctx))

    def creep_above_saturation(self, w0, gp, d, mu, eta, t0, ctx):
        """Relaxation back to U_Y under creep, in closed form (:func:`linear_creep_above_saturation`)."""
        return linear_creep_above_saturation(w0, gp, self.U_Y_in(ctx), self._a(ctx), d, mu, eta, t0, ctx)

    def one_minus_h_near_saturation(self, ctx):
        """1 - h = q/a at q = U_Y - U (eq. ``h_interpolate``; exact in q, 1 below U_y);
        see :meth:`YieldFunction.one_minus_h_near_saturation`."""
        a = self._a(ctx)
        return lambda q, u: ctx.where(q >= a, 1 + 0 * q, q / a)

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

    # ---- oscillating shear: the moduli parametrisation and the small-amplitude law
    interpolates_moduli = True

    def moduli_parametrisation(self, ctx):
        """Lp = -a s in s = log((U_Y - U)/a), a = U_Y - U_y (eq. ``finite_Um``, corrected): eq. (C) is solved by
        the Wright omega function and G'' is a closed form in s_m."""
        return _LinearParametrisation(self, ctx)

    def small_amplitude_law(self, ctx):
        """h = |U|/U_Y near 0 when U_y = 0 (eq. ``eq:G-low-amplitude``: n = 1, c0 = 1/U_Y); None for U_y > 0."""
        if float(self.U_y) != 0.0:
            return None
        return 1, 1 / self.U_Y_in(ctx)

    def thresholds_scaled(self, k):
        """This yield function with U_Y and U_y divided by 2**k (h depends on U/U_Y only); see
        :meth:`YieldFunction.thresholds_scaled`."""
        from .base import _thresholds_divided

        return _thresholds_divided(self, k)


# ---- oscillating shear: the loading branch in the variable s of the cycle and the moduli
import numpy as np  # noqa: E402

from .base import LoadingParametrisation  # noqa: E402


class _LinearParametrisation(LoadingParametrisation):
    """h = (U - U_y)/(U_Y - U_y): Lp = -a s (also PowerLaw n = 1 with U_y = 0)."""

    def Lp(self, s, M):
        return -self.a * s

    def dLp(self, sm, s, M):
        return self.a * (s - sm)

    def dLp_ds(self, s, M):
        return -self.a + 0 * s

    def r(self, s, M):
        return -self.a * M.expm1(s)

    def guess(self, c, ctx):
        X = 1 - c / self.a
        return X - ctx.wright_omega(X)

    def G2(self, sm, ctx):
        # U_y a f1 + a^2 f2, f1 = expm1(s) - s, f2 = f1 - expm1(s)^2/2 (series for |s| < 1)
        small = ctx.fabs(sm) < 1
        ss = ctx.where(small, sm, 0 * sm)
        # f1 = sum_{k>=2} s^k/k! ; f2 = sum_{k>=3} (2 - 2^(k-1)) s^k/k!
        # two coupled series summed together, stopped on the slower one (f2): not the one-ratio form of
        # ctx.series_sum
        t = ss * ss / 2
        f1s = t
        f2s = 0 * ss
        pw = 2  # 2^(k-1) at k = 2
        k = 2
        for _ in range(400):
            k += 1
            t = t * ss / k
            pw *= 2
            f1s = f1s + t
            f2s = f2s + (2 - pw) * t
            if np.all(np.asarray(ctx.fabs(t) * pw <= ctx.eps * 0.0625 * (ctx.fabs(f2s) + (f2s == 0)), dtype=bool)) and k > 4:
                break
        em = ctx.expm1(ctx.where(small, 0 * sm - 2, sm))
        sb = ctx.where(small, 0 * sm - 2, sm)
        f1b = em - sb
        f2b = f1b - em * em / 2
        f1 = ctx.where(small, f1s, f1b)
        f2 = ctx.where(small, f2s, f2b)
        return self.Uy * self.a * f1 + self.a * self.a * f2

