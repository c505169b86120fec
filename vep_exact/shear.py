"""Imposed shear: the elastic strain along monotone strain legs, start-up, flow curve.

Under an imposed strain history U depends on the strain path only (paper,
section "Imposed shear" and the Appendix): along a monotone leg of strain in
direction d = sign(d eps),

* while d*U < 0 the leg unloads elastically, dU = d eps (eq. ``eq-evol-u-smooth``
  with H(U epsdot) = 0), until U = 0;
* while d*U >= 0 it loads: dU/d eps = 1 - h(U), i.e. eps(U) of eq. ``gamma_(U)``.

The stress is sigma = mu U + eta epsdot (eq. ``eq:stresselasticviscous``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .context import as_context
from .errors import InvalidParameter, NoConvergence, check_positive, check_real, check_size, shown
from .material import Material
from .families import YieldFunction

__all__ = ["leg", "elastic_strain", "imposed_shear", "startup", "flow_curve", "ShearResult"]


def _yield_of(obj) -> YieldFunction:
    if isinstance(obj, Material):
        return obj.yield_function
    if isinstance(obj, YieldFunction):
        return obj
    raise InvalidParameter(f"{obj!r} must be a Material or a YieldFunction")


def _finite_array(name, values, ctx):
    """``values`` (number, str, list or array) as numbers of ``ctx``, or InvalidParameter if not finite reals
    or more than :data:`~vep_exact.errors.MAX_POINTS` of them (refused before any conversion)."""
    check_size(name, values)
    try:
        arr = ctx.array(values)
        f = np.asarray(ctx.to_float(arr), dtype=float)
    except (TypeError, ValueError, ArithmeticError) as exc:
        raise InvalidParameter(f"{name}={values!r} must be a real number or an array of real numbers ({exc})") from None
    if not np.all(np.isfinite(f)):
        raise InvalidParameter(f"{name}={shown(values)} must be finite")
    return arr


def leg(yield_function, U0, increment, ctx=None, *, dps=None):
    """Elastic strain after a monotone strain leg of signed size ``increment`` from state ``U0``.

    Parameters
    ----------
    yield_function : YieldFunction or Material
    U0 : real
        Elastic strain at the start of the leg (any sign; may exceed U_Y).
    increment : real or array
        Signed strain of the leg: eps_end - eps_start.
    ctx, dps : number context (default float64), or digits for an mp context.

    Returns
    -------
    U at the end of the leg, same shape as ``increment``.

    Examples
    --------
    >>> from vep_exact import Heaviside, leg
    >>> float(leg(Heaviside(1.0), 0.0, 3.0))
    1.0
    >>> float(leg(Heaviside(1.0), 1.0, -0.5))   # unloading is elastic
    0.5
    """
    yf = _yield_of(yield_function)
    ctx = as_context(ctx, dps)
    check_real("U0", U0)      # validates; the value itself is converted as given (an mpf keeps its digits)
    U0 = ctx.convert(U0)
    inc = _finite_array("increment", increment, ctx)
    d = ctx.where(inc < 0, -1 + 0 * inc, 1 + 0 * inc)
    u0 = d * U0                      # state in the frame of the leg's direction
    size = d * inc                   # >= 0
    unloading = u0 < 0
    # unloading part: elastic until U = 0
    back = -u0
    stays_unloading = unloading & (size <= back)
    load_from = ctx.where(unloading, 0 * u0, u0)
    load_size = ctx.where(unloading, ctx.where(stays_unloading, 0 * size, size - back), size)
    loaded = yf.loading(load_from, load_size, ctx)
    u = ctx.where(stays_unloading, u0 + size, loaded)
    out = d * u
    if not np.all(np.isfinite(np.asarray(ctx.to_float(out), dtype=float))):
        raise NoConvergence(f"leg: the loading branch of {yf!r} could not be resolved from U0={U0!r} "
                            "(a non-finite U); try an mp context (dps=...)")
    return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out


@dataclass(frozen=True)
class ShearResult:
    """Imposed shear along monotone legs from (eps = 0, U = U0).

    Attributes: ``strain``, ``U`` (elastic strain), ``stress`` (Pa) = mu U + eta*rate*sign(strain),
    ``ctx`` (the context the numbers belong to).

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> r = imposed_shear(Material(1.0, 0.0, Heaviside(1.0)), [0.5, 2.0])
    >>> r.U.tolist(), r.stress.tolist()                   # elastic, then held at U_Y
    ([0.5, 1.0], [0.5, 1.0])
    """

    strain: np.ndarray
    U: np.ndarray
    stress: np.ndarray
    ctx: object

    def records(self):
        return [{"strain": s, "U": u, "stress": t} for s, u, t in zip(self.strain, self.U, self.stress)]


def elastic_strain(material, strain, U0=0.0, ctx=None, *, dps=None):
    """U(eps) along the monotone leg from (0, U0) to each value of ``strain`` (Table I, eq. finite_Um).

    >>> from vep_exact import PowerLaw, elastic_strain
    >>> round(float(elastic_strain(PowerLaw(1.0, 2), 1.0)), 12)   # U_Y tanh(eps/U_Y)
    0.761594155956
    """
    return leg(material, U0, strain, ctx, dps=dps)


def imposed_shear(material: Material, strain, U0=0.0, rate=0.0, ctx=None, *, dps=None, certify=False) -> ShearResult:
    """Elastic strain and stress along monotone legs from (0, U0) to each strain value.

    ``certify=True`` (with ``dps``; from rest, rate 0): a :class:`vep_exact.certify_scenes.CertifiedValues`
    instead, the Arb enclosures of U at each strain (the stress is mu U).

    ``rate`` >= 0 is the magnitude of the strain rate along the leg (1/s); the
    viscous stress eta*rate takes the sign of the leg.  rate = 0 is the
    quasi-static limit (stress = mu U).

    Examples
    --------
    h = (U/U_Y)^2 from rest: U = U_Y tanh(eps/U_Y) (Table I), stress mu U at zero rate.

    >>> import numpy as np
    >>> import math
    >>> from vep_exact import Material, PowerLaw
    >>> r = imposed_shear(Material(2.0, 0.5, PowerLaw(1.0, 2)), [0.5, 3.0])
    >>> bool(np.allclose(r.U, np.tanh([0.5, 3.0]), rtol=1e-15, atol=0))
    True
    >>> bool(np.allclose(r.stress, 2.0 * np.tanh([0.5, 3.0]), rtol=1e-15, atol=0))
    True
    """
    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    if certify:
        from .certify_scenes import certified_loading, certify_dps

        return certified_loading(material, strain, certify_dps(ctx, dps, U0=U0, rate=rate))
    ctx = as_context(ctx, dps)
    check_positive("rate", rate, allow_zero=True)
    eps = np.atleast_1d(_finite_array("strain", strain, ctx))
    U = np.atleast_1d(leg(material, U0, eps, ctx))
    mu, eta = material.params(ctx)
    r = ctx.convert(rate)
    sign = ctx.where(eps < 0, -1 + 0 * eps, 1 + 0 * eps)
    stress = mu * U + eta * r * sign
    return ShearResult(eps, U, stress, ctx)


def startup(material: Material, rate, times, U0=0.0, ctx=None, *, dps=None):
    """Start-up at constant strain rate: sigma(t) = mu U(rate t) + eta rate, from U(0) = U0.

    Returns (U, stress) arrays over ``times`` (s, >= 0).

    Examples
    --------
    At the rate 2/s, sigma(t) = mu tanh(2 t/U_Y) U_Y + 2 eta for h = (U/U_Y)^2:

    >>> import numpy as np
    >>> from vep_exact import Material, PowerLaw
    >>> U, stress = startup(Material(1.0, 0.5, PowerLaw(1.0, 2)), 2.0, [0.0, 1.5])
    >>> bool(np.allclose(stress, [1.0, np.tanh(3.0) + 1.0], rtol=1e-15, atol=0))
    True
    """
    ctx = as_context(ctx, dps)
    check_real("rate", rate)
    # float64 returns arrays even for one time (numpy's habit), mp keeps a scalar a scalar (an mpf)
    t = _finite_array("times", np.atleast_1d(times) if not ctx.is_mp else times, ctx)
    if np.any(ctx.to_float(t) < 0):
        raise InvalidParameter("times must be >= 0")
    rc = ctx.convert(rate)
    U = leg(material, U0, rc * t, ctx)
    mu, eta = material.params(ctx)
    return U, mu * U + eta * rc


def flow_curve(material: Material, rates, ctx=None, *, dps=None):
    """Steady flow curve sigma(rate) = mu U_Y sign(rate) + eta rate (paper, "Contributions to total stress").

    Under a steady shear rate U tends to +-U_Y from any state below saturation
    (eq. ``eq-evol-u-smooth``); the stress of the plastic regime is bounded by
    mu U_Y while the viscous part grows linearly (crossover at Wi_M = U_Y).
    rate = 0 gives 0 (the flow curve is discontinuous there).

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> flow_curve(Material(1.0, 0.5, Heaviside(1.0)), [-1.0, 2.0]).tolist()   # -1 - 0.5, 1 + 1
    [-1.5, 2.0]
    """
    ctx = as_context(ctx, dps)
    g = _finite_array("rates", np.atleast_1d(rates) if not ctx.is_mp else rates, ctx)  # as in startup
    mu, eta = material.params(ctx)
    UY = material.yield_function.U_Y_in(ctx)
    sign = ctx.where(g > 0, 1 + 0 * g, ctx.where(g < 0, -1 + 0 * g, 0 * g))
    return mu * UY * sign + eta * g
