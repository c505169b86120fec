"""Symbolic derivations of the periodic cycle's moduli (sympy), for tests and the derivation document.

This module is imported only by symbolic callers (tests, ``vep derive``); the
numeric moduli live in :mod:`vep_exact.cycle_moduli`.

Derived here (paper, eq. ``G''integral`` and the asymptotes after it):

* the abrupt (Heaviside) cycle: G' and G'' in closed form for gamma > U_Y, by
  integrating the first-harmonic integrals over the up-leg, and their
  large-amplitude series;
* for every yield function, the loss modulus as the loop area,
  G'' - eta omega = (2 mu/(pi gamma^2)) int_0^{U_m} U h/(1-h) dU (the plastic
  work per cycle), in closed form for the built-ins where sympy finds one;
* the storage modulus as the integral that :mod:`vep_exact.cycle_moduli`
  evaluates, G' = (2 mu/(pi gamma^2)) int_{-U_m}^{U_m} sqrt(gamma^2 - eps_up(U)^2) dU
  (integration by parts of eq. ``G''integral``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from .derivation_sections import plain, register_section

__all__ = ["heaviside_moduli", "heaviside_series", "loop_area", "LOOP_AREA_KINDS", "storage_integral",
           "small_amplitude_coefficients"]

gamma, UY, Uy, mu, eta, omega, theta, U, Um, r, n = sp.symbols(
    "gamma U_Y U_y mu eta omega theta U U_m r n", positive=True)


@dataclass(frozen=True)
class HeavisideModuli:
    storage: sp.Expr          # G' as integrated
    loss: sp.Expr             # G'' as integrated (viscous part included)
    storage_compact: sp.Expr  # mu (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma))
    loss_compact: sp.Expr     # 4 mu r (1 - r)/pi + eta omega


@lru_cache(maxsize=1)
def heaviside_moduli() -> HeavisideModuli:
    """G', G'' of the abrupt cycle for gamma > U_Y by integrating eq. G''integral over the up-leg.

    Up-leg, theta = omega t in [-pi/2, pi/2], eps = gamma sin(theta): U = eps + gamma - U_Y
    (elastic, from -U_Y) until theta_1 = asin(2 U_Y/gamma - 1), then U = U_Y.  Both legs contribute
    equally (U(t + T/2) = -U(t)); the viscous stress eta*gamma*omega*cos(theta) adds eta*omega to G''.

    Examples
    --------
    At gamma = 2 U_Y: G' = mu/2, G'' = mu/pi + eta omega (eta omega from the viscous term):

    >>> m = heaviside_moduli()
    >>> at = {x: {"U_Y": 1, "gamma": 2}[x.name] for x in m.storage.free_symbols | m.loss.free_symbols
    ...       if x.name in ("U_Y", "gamma")}
    >>> [str(sp.simplify(e.subs(at))) for e in (m.storage, m.loss)]
    ['mu/2', 'eta*omega + mu/pi']
    """
    th1 = sp.asin(2 * UY / gamma - 1)
    U_el = gamma * sp.sin(theta) + gamma - UY
    Gp = 2 * mu / (sp.pi * gamma) * (sp.integrate(U_el * sp.sin(theta), (theta, -sp.pi / 2, th1))
                                      + sp.integrate(UY * sp.sin(theta), (theta, th1, sp.pi / 2)))
    Gpp = 2 * mu / (sp.pi * gamma) * (sp.integrate(U_el * sp.cos(theta), (theta, -sp.pi / 2, th1))
                                       + sp.integrate(UY * sp.cos(theta), (theta, th1, sp.pi / 2))) + eta * omega
    x = 4 * sp.asin(sp.sqrt(UY / gamma))
    return HeavisideModuli(sp.simplify(Gp), sp.simplify(Gpp),
                           mu * (x - sp.sin(x)) / (2 * sp.pi),
                           4 * mu * (UY / gamma) * (1 - UY / gamma) / sp.pi + eta * omega)


def heaviside_series(order=4):
    """Large-amplitude series of the abrupt G'/mu and (G'' - eta omega)/mu in r = U_Y/gamma.

    Examples
    --------
    The corrected large-amplitude coefficient 16/(3 pi) of G' (docs/errata.md),
    and the exact abrupt loss 4 r (1 - r)/pi:

    >>> Gp, Gpp = heaviside_series(2)
    >>> (r,) = Gpp.free_symbols
    >>> str(Gp), sp.simplify(Gpp - 4 * r * (1 - r) / sp.pi)
    ('16*r**(3/2)/(3*pi)', 0)
    """
    x = 4 * sp.asin(sp.sqrt(r))
    gp = sp.series((x - sp.sin(x)) / (2 * sp.pi), r, 0, order).removeO()
    gpp = sp.expand(4 * r * (1 - r) / sp.pi)
    return sp.expand(gp), gpp


def _h_of(kind):
    u = U
    return {
        "linear": (u - Uy) / (UY - Uy),
        "power1": u / UY,
        "power2": (u / UY) ** 2,
        "sin2": sp.sin(sp.pi * u / (2 * UY)) ** 2,
    }[kind]


#: yield functions whose loop area sympy integrates in closed form
LOOP_AREA_KINDS = ("linear", "power1", "power2", "sin2")


@lru_cache(maxsize=None)
def loop_area(kind):
    """(G'' - eta omega) pi gamma^2 / (2 mu) = int_{U_y}^{U_m} U h/(1-h) dU, closed form in U_m.

    The plastic work per cycle is 4 mu int_{U_y}^{U_m} U h/(1-h) dU; dividing by pi gamma^2 gives
    G''_el (eq. G''integral).  Valid for U_y <= U_m < U_Y.

    Examples
    --------
    For the linear h with U_y = 0, U_Y = 1 the loop area int_0^{U_m} U^2/(1 - U) dU
    = -log(1 - U_m) - U_m - U_m^2/2:

    >>> A = loop_area("linear")
    >>> s = {x.name: x for x in A.free_symbols}
    >>> sp.simplify(A.subs({s["U_y"]: 0, s["U_Y"]: 1}) - (-sp.log(1 - s["U_m"]) - s["U_m"] - s["U_m"] ** 2 / 2))
    0
    """
    h = _h_of(kind)
    lower = Uy if kind == "linear" else 0
    integrand = sp.simplify(U * h / (1 - h))
    if kind == "sin2":
        return sp.simplify(sp.integrate(integrand, (U, lower, Um), conds="none"))
    # antiderivative of the partial fractions; log(U - U_Y) -> log(U_Y - U) (the constant i pi cancels
    # between the limits), so that every logarithm is of a positive number for U < U_Y
    F = sp.integrate(sp.apart(integrand, U), U)
    F = F.replace(lambda e: isinstance(e, sp.log) and (e.args[0].subs({U: 0, Uy: 0}) < 0) is sp.true,
                  lambda e: sp.log(sp.factor(-e.args[0])))
    return sp.simplify(F.subs(U, Um) - F.subs(U, lower))


def storage_integral():
    """The storage-modulus integral evaluated numerically by :mod:`vep_exact.cycle_moduli` (unevaluated).

    Examples
    --------
    >>> str(storage_integral().lhs)
    "G'"
    """
    eps_up = sp.Function(r"\varepsilon_{\mathrm{up}}")(U)
    return sp.Eq(sp.Symbol("G'"), 2 * mu / (sp.pi * gamma ** 2)
                 * sp.Integral(sp.sqrt(gamma ** 2 - eps_up ** 2), (U, -Um, Um)))


@lru_cache(maxsize=1)
def small_amplitude_coefficients():
    """The first-order small-amplitude law of the moduli as sympy expressions in n and c0 (eq. ``eq:G-low-amplitude``).

    For h ~ c0 |U|^n at U -> 0 (U_y = 0): G'/mu = 1 - storage gamma^n, G''/mu = loss gamma^n with
    storage = 2 c0 B_n/(pi (n+1)), loss = 2 c0/(pi (n+2)) and B_n = int_0^1 t^(n+2)/sqrt(1-t^2) dt,
    integrated here by sympy (the numeric side, :func:`vep_exact.asymptotes.moduli_asymptotes`,
    uses the Gamma-function form of B_n).  Returns a dict of the symbols and expressions.

    Examples
    --------
    >>> c = small_amplitude_coefficients()
    >>> str(c["loss"])
    '2*c0/(pi*(n + 2))'
    """
    n_, c0_, t_ = sp.symbols("n c0 t", positive=True)
    Bn = sp.simplify(sp.integrate(t_ ** (n_ + 2) / sp.sqrt(1 - t_ ** 2), (t_, 0, 1)))
    return {"n": n_, "c0": c0_, "B_n": Bn, "storage": 2 * c0_ * Bn / (sp.pi * (n_ + 1)),
            "loss": 2 * c0_ / (sp.pi * (n_ + 2))}


@register_section("moduli", order=60)
def _moduli_section():
    hm = heaviside_moduli()
    gp_ser, gpp_ser = heaviside_series(5)
    items = [
        (plain("First harmonic of the periodic cycle of eps = gamma sin(omega t) (eq. G''integral). "
               "Integrating by parts along the up-leg, which starts at (eps, U) = (-gamma, -U_m):"), storage_integral()),
        (plain("and the loss modulus is the loop area (plastic work per cycle over pi gamma^2):"),
         sp.Eq(sp.Symbol("G''"), eta * omega + 2 * mu / (sp.pi * gamma ** 2)
               * sp.Integral(U * sp.Function("h")(U) / (1 - sp.Function("h")(U)), (U, sp.Symbol("U_y"), Um)))),
        (plain("Abrupt (Heaviside) cycle, gamma > U_Y: G' from the first-harmonic integral,"), sp.Eq(sp.Symbol("G'"), hm.storage)),
        (plain("which equals, with x = 4 asin(sqrt(U_Y/gamma)),"), sp.Eq(sp.Symbol("G'"), hm.storage_compact)),
        (plain("and G'':"), sp.Eq(sp.Symbol("G''"), hm.loss)),
        (plain("that is"), sp.Eq(sp.Symbol("G''"), hm.loss_compact)),
        (plain("For gamma <= U_Y the cycle is elastic: G' = mu, G'' = eta omega. Large-amplitude series "
               "(r = U_Y/gamma; the paper prints 4/pi for the first coefficient of G'):"),
         sp.Eq(sp.Symbol("G'") / mu, gp_ser)),
        (plain("and"), sp.Eq((sp.Symbol("G''") - eta * omega) / mu, gpp_ser)),
    ]
    names = {"linear": "piecewise linear", "power1": "power law n = 1", "power2": "power law n = 2",
             "sin2": "sin^2 (as implemented)"}
    for kind in LOOP_AREA_KINDS:
        items.append((plain(f"Loop area, {names[kind]}: int U h/(1-h) dU from U_y to U_m ="), loop_area(kind)))
    return "Storage and loss moduli of the periodic cycle", items
