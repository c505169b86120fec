"""The yield-function protocol: what every family knows, and the generic fallbacks.

A yield function interpolates between elastic (h = 0) and fully plastic
(h = 1) behaviour (paper, section "Gradual transition to plasticity",
eq. ``def_h``).  Every family (one module each in :mod:`vep_exact.families`)
is a subclass of :class:`YieldFunction` and provides

* ``h(U, ctx)``, even in U;
* its parameters as given (``U_Y``, and ``U_y`` or ``n`` where the family has
  them: str, Fraction or float, so that a high-precision context reads them
  exactly) and the thresholds as numbers of a context: ``U_Y_in(ctx)`` (the
  saturation yield, smallest U with h = 1) and ``U_y_in(ctx)`` (the
  plasticity yield, largest U with h = 0);
* the plastic part of its loading branch: along a monotone strain leg in the
  direction of U, dU/d(eps) = 1 - h(U) (eq. ``eq-evol-u-smooth``), so

  - ``plastic_strain(v0, v1, ctx)`` = int_{v0}^{v1} dU / (1 - h(U)) (eq. ``gamma_(U)``)
  - ``plastic_branch(v0, delta, ctx)`` = the U reached after a loading strain delta >= 0

  for U_y <= v0, in the frame where loading is towards positive U.

The base class builds the whole loading branch (elastic up to U_y, then
plastic) from those two, once for every family.  Those three are all a new
family must write; everything else the scenes ask has a generic numerical
fallback here, which a family overrides where it has a closed form:

=============================================  =========================================================
scene (module that asks)                       protocol (fallback in this module)
=============================================  =========================================================
legs, strain histories (shear, stitch)         ``loading``, ``loading_strain`` (from the two above)
periodic cycle, moduli (cycle, cycle_moduli)   ``moduli_parametrisation(ctx)`` (``GenericParametrisation``:
                                               eq. (C) and the G', G'' integrands by quadrature in s);
                                               ``abrupt`` with ``abrupt_cycle``, ``abrupt_moduli``
amplitude sweeps (amplitude_interpolant)       ``interpolates_moduli``, ``small_amplitude_exponent()``
asymptotes                                     ``small_amplitude_law(ctx)``, ``large_amplitude_closed_form``,
                                               ``finite_loss_asymptote``
creep (creep)                                  ``creep_plastic_segment`` (quadrature in log w,
                                               :mod:`.creep_quadrature`), ``creep_above_saturation``,
                                               ``one_minus_h_near_saturation(ctx)``
stress oscillation (stress_history)            ``stress_oscillation_half`` (collocation, :mod:`.stress_ode`),
                                               ``one_minus_h_near_saturation(ctx)``,
                                               ``stress_oscillation_rtol``
=============================================  =========================================================

Conventions: U and the strains are the paper's *scalar* strain (twice the
tensor component epsilon_12 measured by a Couette rheometer); all thresholds
are dimensionless strains.
"""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

import numpy as np

from ..context import FLOAT64
from ..errors import InvalidParameter

__all__ = ["YieldFunction", "LoadingParametrisation", "GenericParametrisation"]


class YieldFunction:
    """Base class of every yield-function family: see the module docstring for the protocol.

    Examples
    --------
    Every family answers the same questions; here the loading branch of
    h = (U/U_Y)^2 from rest against its closed form U = U_Y tanh(eps/U_Y)
    (paper, Table I):

    >>> import math
    >>> from vep_exact import PowerLaw
    >>> yf = PowerLaw(U_Y=1.0, n=2)
    >>> isinstance(yf, YieldFunction), yf.kind
    (True, 'power')
    >>> round(float(yf.loading(0.0, 3.0)), 12) == round(math.tanh(3.0), 12)
    True
    """

    #: short name used by the CLI, the fits and the registry
    kind = "abstract"
    #: names of the constructor parameters, in order (the registry and the CLI read them)
    parameters: tuple = ()
    #: whether the loading branch needs no iteration (closed-form inverse)
    closed_form_inverse = True
    #: True when h stays 1 above U_Y (U above saturation stays put under loading);
    #: False when h > 1 there (U relaxes back to U_Y from above)
    clipped = True
    #: True when h jumps from 0 to 1 at U_y = U_Y (eq. ``eq:hHeaviside``): loading reaches U_Y at a finite
    #: strain and the plastic branch is the single point U_Y; the periodic cycle and its moduli are then the
    #: closed forms :meth:`abrupt_cycle` and :meth:`abrupt_moduli`, creep and stress oscillation have theirs
    abrupt = False
    #: whether float64 sweeps of many amplitudes may go through the verified interpolant of
    #: :mod:`vep_exact.amplitude_interpolant` (its models need the closed-form parametrisation of a family)
    interpolates_moduli = False
    #: False when int_{U_y}^{U_Y} Lp dU diverges, so that G'' has no 1/gamma^2 term at large amplitude
    finite_loss_asymptote = True

    # -- thresholds as numbers of a context (the parameters as given are the attributes U_Y, U_y)
    def U_Y_in(self, ctx):
        """The saturation yield U_Y as a number of ``ctx``."""
        return ctx.convert(self.U_Y)

    def U_y_in(self, ctx):
        """The plasticity yield U_y as a number of ``ctx``."""
        return ctx.convert(self.U_y)

    @staticmethod
    def _U(U, ctx):
        """U as an array of ctx; NaN raises (h(NaN) would be a silent NaN)."""
        U = ctx.array(U)
        if not ctx.is_mp and np.isnan(U).any():
            raise InvalidParameter(f"U={U!r} must not be NaN")
        return U

    # -- to be provided by each family
    def h(self, U, ctx=FLOAT64):  # pragma: no cover - abstract
        raise NotImplementedError

    def plastic_branch(self, v0, delta, ctx):  # pragma: no cover - abstract
        """U after a loading strain delta from v0 >= U_y (plastic part of the branch)."""
        raise NotImplementedError

    def plastic_strain(self, v0, v1, ctx):  # pragma: no cover - abstract
        """int_{v0}^{v1} dU/(1-h) for U_y <= v0 <= v1 (below saturation) or v1 <= v0 (above)."""
        raise NotImplementedError

    # -- stress-controlled scenes (creep, stress histories, stress oscillation): the generic fallbacks,
    #    which a family overrides where it has a closed form

    def creep_plastic_segment(self, fr, ctx):
        """The plastic loading segment of a creep, t = lambda int dU/((s - U)(1 - h(U))).

        Paper, section "Creep under constant applied stress", eqs. ``eq:stresselasticviscous``
        and ``eq-evol-u-smooth`` at constant sigma; ``fr`` is the
        :class:`~vep_exact.stress_segments.LoadingFrame` of the segment (U_y <= v0 < U_Y).
        Generic route: t(w) and eps(w) by quadrature in z = log w, inverted by Newton
        (:mod:`vep_exact.families.creep_quadrature`).  Returns a
        :class:`~vep_exact.stress_segments.Segment`.
        """
        from .creep_quadrature import quadrature_creep_plastic

        return quadrature_creep_plastic(self, fr, ctx)

    def creep_above_saturation(self, w0, gp, d, mu, eta, t0, ctx):
        """Creep from a state above saturation, u0 = U_Y + w0 with s - U_Y = gp > w0, where h > 1.

        The loading-frame solution of lambda du/dt = (s - u)(1 - h(u)) (eq. ``eq-evol-u-smooth``),
        which relaxes u back to U_Y, as a :class:`~vep_exact.stress_segments.Segment`
        starting at t0 in direction d; None where the family has no solution for it
        (a clipped h never needs one: U stays put above U_Y).
        """
        return None

    def one_minus_h_near_saturation(self, ctx):
        """1 - h(U) near saturation, as a function f(q, u) of q = U_Y - U and u = U (0 <= u <= U_Y).

        Both u and q are passed, each computed without cancellation where it is small,
        so that a family can write 1 - h (eq. ``def_h``) without cancellation as q -> 0;
        the generic form is 1 - h(u).  The function takes numbers or arrays of ``ctx``
        and has the constants of ``ctx`` bound once (the creep quadrature calls it at
        every node).
        """
        return lambda q, u: 1 - self.h(u, ctx)

    def h_analytic_at_zero(self) -> bool:
        """Whether h is analytic at U = 0 on the loading branch (decides the quadrature rule next to U = 0)."""
        return False

    def stress_oscillation_half(self, load, u0, ctx):
        """The segments of the half period [0, T/2] from U(0) = u0 under the stress s0 sin(w t).

        ``load`` is a :class:`~vep_exact.stress_segments.SineStress`.  Elastic pieces in closed
        form; plastic (loading) pieces of lambda dU/dt = (s - U)(1 - h(U)) (eqs.
        ``eq:stresselasticviscous``, ``eq-evol-u-smooth``) in log(U_Y - |U|) by Gauss-Legendre
        collocation (:mod:`vep_exact.families.stress_ode`, :mod:`vep_exact.families.gauss_collocation`;
        1 - h from :meth:`one_minus_h_near_saturation`).  Returns a list of
        :class:`~vep_exact.stress_segments.Segment` whose strains count from their own start.
        """
        from .stress_ode import numerical_oscillation_half

        return numerical_oscillation_half(self, load, u0, ctx)

    def stress_oscillation_rtol(self, ctx):
        """Relative accuracy of :meth:`stress_oscillation_half`, to which the periodic state is solved.

        The collocation of the generic route is controlled to ~1e-13 per step on its full steps
        and keeps the two half steps (~1e-17); the periodic state is solved to 16 eps.
        """
        return 16 * ctx.eps

    # -- shared loading logic: elastic up to U_y, then the plastic branch
    def loading(self, u0, delta, ctx=FLOAT64):
        """U after a loading strain ``delta >= 0`` starting from ``u0 >= 0`` (eq. gamma_(U) inverted)."""
        u0 = ctx.array(u0)
        delta = ctx.array(delta)
        Uy = self.U_y_in(ctx)
        elastic_room = ctx.where(u0 < Uy, Uy - u0, 0 * u0)
        in_elastic = delta <= elastic_room
        v0 = ctx.where(in_elastic, u0, ctx.where(u0 < Uy, Uy + 0 * u0, u0))
        rest = ctx.where(in_elastic, 0 * delta, delta - elastic_room)
        plastic = self.plastic_branch(v0, rest, ctx)
        out = ctx.where(in_elastic, u0 + delta, plastic)
        return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out

    def loading_strain(self, u0, u1, ctx=FLOAT64):
        """Loading strain that takes U from ``u0`` to ``u1`` (0 <= u0 <= u1 < U_Y), eq. gamma_(U)."""
        u0 = ctx.array(u0)
        u1 = ctx.array(u1)
        Uy = self.U_y_in(ctx)
        e0 = ctx.where(u0 < Uy, u0, Uy + 0 * u0)
        e1 = ctx.where(u1 < Uy, u1, Uy + 0 * u1)
        elastic = ctx.where(e1 > e0, e1 - e0, 0 * u0)
        v0 = ctx.where(u0 < Uy, Uy + 0 * u0, u0)
        v1 = ctx.where(u1 < Uy, Uy + 0 * u1, u1)
        out = elastic + self.plastic_strain(v0, v1, ctx)
        return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out

    def hardening_ratio(self, U, ctx=FLOAT64):
        """K/mu = 1/h(U) - 1, the hardening modulus in units of mu (inf where h = 0).

        See :meth:`vep_exact.material.Material.hardening_modulus`; the paper prints
        K = 1/h - 1 without the factor mu (docs/errata.md).
        """
        hv = ctx.array(self.h(U, ctx))
        with np.errstate(divide="ignore"):
            return ctx.where(hv == 0, ctx.inf + 0 * hv, 1 / ctx.where(hv == 0, 1 + 0 * hv, hv) - 1)

    def parameter_values(self) -> dict:
        """The constructor parameters as given, by name (``{"U_Y": ..., "n": ...}``)."""
        return {name: getattr(self, name) for name in self.parameters}

    def describe(self) -> str:
        return repr(self)

    # ---- oscillating shear: the periodic cycle, its moduli and their asymptotes (vep_exact.cycle,
    # vep_exact.cycle_moduli, vep_exact.asymptotes ask these; a family overrides where it has a closed form)

    def moduli_parametrisation(self, ctx):
        """The plastic loading branch in the variable s = log((U_Y - U)/(U_Y - U_y)) in which eq. (C) of the
        cycle amplitude is solved and the moduli (eq. ``G''integral``) are integrated: the generic route through
        :meth:`loading_strain` and :meth:`h` (:class:`GenericParametrisation`); families with closed forms
        return their own :class:`LoadingParametrisation`."""
        return GenericParametrisation(self, ctx)

    def thresholds_scaled(self, k):
        """The same yield function with its thresholds divided by 2**k exactly, or None.

        The model depends on the strains only through U/U_Y (eq. ``def_h``), so the cycle at amplitude
        gamma is the cycle of the scaled yield function at gamma/2**k, and U_m scales back by 2**k:
        :mod:`vep_exact.cycle` evaluates at U_Y ~ 1 whatever the absolute scale.  A family whose h is a
        function of U/U_Y (and U/U_y) returns ``_thresholds_divided(self, k)``; None (the default, a user
        formula) keeps the absolute scale."""
        return None

    def abrupt_cycle(self, gamma, ctx):  # pragma: no cover - only for abrupt families
        """(U_m, Lp_m) of the periodic cycle in closed form (eq. (C)) for an :attr:`abrupt` family."""
        raise NotImplementedError

    def abrupt_moduli(self, gamma, ctx):  # pragma: no cover - only for abrupt families
        """(G'/mu, G''_elastic-plastic/mu) in closed form (eq. ``G''integral``) for an :attr:`abrupt` family."""
        raise NotImplementedError

    def small_amplitude_law(self, ctx):
        """(n, c0) with h(U) ~ c0 |U|^n as U -> 0 and U_y = 0 (eq. ``eq:G-low-amplitude``), as numbers of ctx;
        None when the yield function is not of that form (U_y > 0: the small cycles are elastic)."""
        return None

    def small_amplitude_exponent(self):
        """p with G''_elastic-plastic ~ ((gamma - U_y)/U_Y)^p at small plastic amplitude (eq.
        ``eq:G-low-amplitude``): the n of :meth:`small_amplitude_law`, else 2 (h linear above U_y > 0)."""
        law = self.small_amplitude_law(FLOAT64)
        return 2.0 if law is None else float(law[0])

    def large_amplitude_closed_form(self, ctx):
        """(A, B) of G'/mu ~ A (U_Y/gamma)^(3/2), G''/mu ~ (4/pi)(U_Y/gamma) + B (U_Y/gamma)^2 (eq.
        ``Gsecondhigh``, corrected) in closed form, or None: :mod:`vep_exact.asymptotes` integrates them."""
        return None


# ---- oscillating shear: the loading branch in the variable s of the cycle and the moduli
def _divided(value, k):
    """value / 2**k exactly: a float stays a float where that is exact, anything else becomes a Fraction."""
    if isinstance(value, float):
        out = math.ldexp(value, -k)
        if out != 0 and math.ldexp(out, k) == value:
            return out
    return Fraction(value) / Fraction(2) ** k


def _thresholds_divided(yf, k):
    """The dataclass yield function ``yf`` with its parameters U_Y and U_y (those it has) divided by 2**k."""
    names = [n for n in ("U_Y", "U_y") if n in yf.parameters]
    try:
        return dataclasses.replace(yf, **{n: _divided(getattr(yf, n), k) for n in names})
    except (TypeError, ValueError, ArithmeticError):
        return None


def _c(value, ctx):
    """A constant for array arithmetic: in mp a 0-d object array, so that constant * array stays a
    numpy operation (an mpf on the left would first try, slowly, to convert the array)."""
    if ctx.is_mp:
        return np.array(value, dtype=object)
    return value


def _s(value):
    """The scalar inside a constant made by :func:`_c`."""
    return value[()] if isinstance(value, np.ndarray) else value


class LoadingParametrisation:
    """The plastic loading branch parametrised by s = log(w/a), w = U_Y - U, a = U_Y - U_y (s in (-inf, 0]).

    The variable of the cycle amplitude (eq. (C) of :mod:`vep_exact.cycle`) and of the moduli integrals
    (eq. ``G''integral``, :mod:`vep_exact.cycle_moduli`): it stays well conditioned both as U_m -> U_Y
    (s -> -inf) and as U_m -> U_y (s -> 0).  Methods take arrays of ``ctx`` (``M`` is the context too).
    ``Lp(s)``: plastic loading strain from U_y to U(s) (eq. ``gamma_(U)``);
    ``dLp(sm, s)`` = Lp(sm) - Lp(s) >= 0 for sm <= s, without cancellation;
    ``dLp_ds(s)`` = -w/(1 - h);  ``r(s)`` = h w/(1 - h)  (G'' integrand / U in ds);
    ``G2(sm)``: closed form of int_{U_y}^{U_m} U h/(1-h) dU, or None (then integrated);
    ``guess(c)``: start of the root s_m of eq. (C), :meth:`residual` = 0.
    Each family with closed forms subclasses it (at the end of its module); :class:`GenericParametrisation`
    is the route for any other yield function.
    """

    #: a power law with non-integer n is not analytic at U = 0 (s = 0): the exponent for the quadrature's
    #: panels graded towards s = 0 (:func:`vep_exact.quadrature.quad`, ``graded_upper``), else 0
    graded_top = 0.0
    #: complex singularities of the integrands off the real s axis, or None
    singular_points = None
    exact = True  # w is represented without loss as s -> -inf

    def __init__(self, yf, ctx):
        self.yf = yf
        self.ctx = ctx
        self.UY = _c(yf.U_Y_in(ctx), ctx)
        self.Uy = _c(yf.U_y_in(ctx), ctx)
        self.a = _c(yf.U_Y_in(ctx) - yf.U_y_in(ctx), ctx)

    def U(self, s, M):
        return self.Uy - self.a * M.expm1(s)

    def guess(self, c, ctx):
        # small plastic part: Lp ~ U - U_y, so -2 a expm1(s) ~ c
        return ctx.log1p(-ctx.where(c < self.a, c, 0 * c) / (2 * self.a)) + ctx.where(c < self.a, 0 * c, -c / self.a)

    def G2(self, sm, ctx):
        return None

    def DE(self, smm, Lpm, Umm, s):
        """(D, E, w) of the G' integrand sqrt(D E) w: D = Lp(s_m) - Lp(s), E = U_m + U_y + Lp(s), w = a e^s."""
        ctx = self.ctx
        return self.dLp(smm, s, ctx), Umm + self.Uy + self.Lp(s, ctx), self.a * ctx.exp(s)

    def residual(self, s, c):
        """Eq. (C) of the cycle amplitude in s: U_m - U_y + Lp(U_m) - c with c = 2 (gamma - U_y), decreasing in s."""
        ctx = self.ctx
        with np.errstate(all="ignore"):
            return -self.a * ctx.expm1(s) + self.Lp(s, ctx) - c

    def residual_ds(self, s):
        """d(residual)/ds."""
        ctx = self.ctx
        with np.errstate(all="ignore"):
            return -self.a * ctx.exp(s) + self.dLp_ds(s, ctx)

    def loss_error(self, g2):
        """Error bound of G''/mu = ``g2`` beyond the quadrature's (conditioning, tables), as float64; 0 here."""
        return 0.0

class GenericParametrisation(LoadingParametrisation):
    """Any yield function through its loading_strain and h (U loses digits where U_Y - U < eps U_Y)."""

    exact = False

    def Lp(self, s, M):
        return self._L(s, M)

    def _L(self, s, M):
        ctx = self.ctx
        U = self.U(s, ctx)
        with np.errstate(all="ignore"):
            return ctx.array(self.yf.loading_strain(ctx.array(self.Uy + 0 * U), U, ctx))

    def dLp(self, sm, s, M):
        return self._L(sm, M) - self._L(s, M)

    def _one_minus_h(self, s):
        ctx = self.ctx
        h = ctx.array(self.yf.h(self.U(s, ctx), ctx))
        om = 1 - h
        ok = np.asarray(om > 0, dtype=bool)
        return h, ctx.where(ok, om, ctx.tiny + 0 * om), ok

    def dLp_ds(self, s, M):
        ctx = self.ctx
        w = self.a * ctx.exp(s)
        h, om, ok = self._one_minus_h(s)
        with np.errstate(all="ignore"):
            return -w / om

    def r(self, s, M):
        ctx = self.ctx
        w = self.a * ctx.exp(s)
        h, om, ok = self._one_minus_h(s)
        with np.errstate(all="ignore"):
            return ctx.where(ok, h * w / om, 0 * w)

