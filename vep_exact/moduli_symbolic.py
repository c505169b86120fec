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

from .derivation_sections import Equation, Erratum, Subsection, register_section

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
    """The moduli in the derivation document: definitions, the abrupt cycle in closed form with the forms
    the library evaluates, the series and the paper's errata beside them, the loop areas."""
    hm = heaviside_moduli()
    gp_ser, gpp_ser = heaviside_series(5)
    Gp, Gpp, x, k = sp.Symbol("G'"), sp.Symbol("G''"), sp.Symbol("x", positive=True), sp.Symbol("k", integer=True)
    h = sp.Function("h")
    A = gp_ser.coeff(r ** sp.Rational(3, 2))
    names = {"linear": "piecewise-linear", "power1": "power-law ($n = 1$)", "power2": "power-law ($n = 2$)",
             "sin2": "$\\sin^2$"}
    items = [
        Equation("Under the strain oscillation $\\varepsilon = \\gamma\\sin\\omega t$ the storage and loss moduli "
                 "are the first harmonic of the periodic stress (the paper's definitions of $G'$ and $G''$ as "
                 "integrals over a cycle, section ``Storage and loss moduli: predictions''). Integrated by parts "
                 "along the up-leg, which starts at $(\\varepsilon, U) = (-\\gamma, -U_m)$ and follows "
                 "$\\varepsilon_{\\mathrm{up}}(U)$, the storage modulus is", storage_integral(),
                 label="eq:moduli:storage"),
        Equation("and the loss modulus is the viscous part plus the loop area, the plastic work per cycle over "
                 "$\\pi\\gamma^2$:",
                 sp.Eq(Gpp, eta * omega + 2 * mu / (sp.pi * gamma ** 2)
                       * sp.Integral(U * h(U) / (1 - h(U)), (U, Uy, Um))), label="eq:moduli:loss",
                 after="For $\\gamma \\le U_y$ the cycle is elastic: $G' = \\mu$ and $G'' = \\eta\\omega$."),
        Erratum(1, "The paper's small-amplitude moduli print", printed=sp.Eq(Gpp, eta),
                after="It is $G'' = \\eta\\omega$ (a modulus, in Pa): the low-amplitude moduli $G' = \\mu$, "
                      "$G'' = \\eta\\omega$ are not frequency independent when $\\eta \\ne 0$."),
        Subsection("The abrupt (Heaviside) cycle"),
        Equation("For $\\gamma > U_Y$ the up-leg of the abrupt cycle is elastic from $U = -U_Y$ to $U_Y$, then "
                 "plastic at $U = U_Y$; the first-harmonic integrals give", sp.Eq(Gp, hm.storage),
                 label="eq:moduli:heaviside-storage"),
        Equation("that is, with $x = 4 \\arcsin\\sqrt{U_Y/\\gamma}$ (the area of a circular segment),",
                 sp.Eq(Gp, hm.storage_compact), label="eq:moduli:heaviside-storage-compact"),
        Equation("The library evaluates $x - \\sin x$ by its series below $x = 1$, where the difference cancels:",
                 sp.Eq(x - sp.sin(x), sp.Sum((-1) ** (k + 1) * x ** (2 * k + 1) / sp.factorial(2 * k + 1), (k, 1, sp.oo))),
                 label="eq:moduli:x-minus-sin"),
        Equation("The loss modulus of the abrupt cycle is", sp.Eq(Gpp, hm.loss), label="eq:moduli:heaviside-loss"),
        Equation("that is, with $r = U_Y/\\gamma$ (evaluated as $4\\mu r q/\\pi + \\eta\\omega$ with "
                 "$q = (\\gamma - U_Y)/\\gamma$, which keeps its digits as $\\gamma \\to U_Y$),",
                 sp.Eq(Gpp, hm.loss_compact), label="eq:moduli:heaviside-loss-compact"),
        Equation("At large amplitude, in powers of $r = U_Y/\\gamma$:", sp.Eq(Gp / mu, gp_ser),
                 label="eq:moduli:storage-series"),
        Erratum(2, "The paper's large-amplitude storage modulus prints",
                printed=sp.Eq(Gp, mu * 4 / sp.pi * r ** sp.Rational(3, 2)),
                after=f"The coefficient is $16/(3\\pi) = {sp.N(A, 6)}$, \\eqref{{eq:moduli:storage-series}}; for all "
                      "$\\gamma > U_Y$ the exact form is \\eqref{eq:moduli:heaviside-storage-compact}."),
        Equation("and", sp.Eq((Gpp - eta * omega) / mu, gpp_ser), label="eq:moduli:loss-series"),
        Erratum(3, "The paper's large-amplitude loss modulus prints",
                printed=sp.Eq(Gpp, mu * 4 * UY / (sp.pi * gamma) + eta),
                after="Its leading term agrees with \\eqref{eq:moduli:loss-series}, but $+\\eta$ must read "
                      "$+\\eta\\omega$; \\eqref{eq:moduli:heaviside-loss-compact} is exact for $\\gamma > U_Y$."),
        Erratum(11, "The paper calls the large-amplitude laws robust with respect to the model. The exponents "
                    "$-3/2$ and $-1$ are, and so is the leading coefficient $4/\\pi$ of $G''$ (for a finite "
                    "$h'(U_Y)$), but the coefficient of $G'$ depends on $h$: $16/(3\\pi)$ holds for the abrupt "
                    "$h$ only (docs/errata.md lists it for the power laws and the piecewise-linear $h$)."),
        Erratum(12, "The paper reads $U_Y$ where the $G'$ plateau $\\mu$ meets the $-3/2$ power law. With the "
                    "coefficient of \\eqref{eq:moduli:storage-series} the two meet at",
                correct=sp.Eq(sp.Symbol("gamma_c") / UY, sp.UnevaluatedExpr(A) ** sp.Rational(2, 3)),
                after=f"$= {sp.N(A ** sp.Rational(2, 3), 5)}$ for the abrupt $h$: the printed recipe overestimates $U_Y$."),
        Subsection("Loop areas of the smooth yield functions"),
        "The integral of \\eqref{eq:moduli:loss} in closed form, valid for $U_y \\le U_m < U_Y$; $U_m$ is the "
        "solution of the family's cycle equation.",
    ]
    for kind in LOOP_AREA_KINDS:
        lower = Uy if kind == "linear" else 0
        hk = _h_of(kind)
        items.append(Equation(f"The {names[kind]} yield function, \\eqref{{eq:{kind}:h}}:",
                              sp.Eq(sp.Integral(sp.factor(sp.cancel(U * hk / (1 - hk))) if kind != "sin2"
                                                else U * hk / (1 - hk), (U, lower, Um)), loop_area(kind)),
                              label=f"eq:moduli:loop-{kind}"))
    small = small_amplitude_coefficients()
    n_ = small["n"]
    items.append(Equation("At small amplitude, for $h(U) \\approx c_0 U^n$ near $U = 0$ ($U_y = 0$), the moduli "
                          "depart from $\\mu$ and $\\eta\\omega$ at first order in $\\gamma^n$:",
                          sp.Eq(Gp / mu, 1 - small["storage"] * gamma ** n_), label="eq:moduli:small-storage"))
    items.append(Equation("and", sp.Eq((Gpp - eta * omega) / mu, small["loss"] * gamma ** n_), label="eq:moduli:small-loss",
                          after="(the library evaluates the Beta-function factor of $G'$ by Gamma functions)."))
    return "Storage and loss moduli of the periodic cycle", items
