"""The large-amplitude coefficient C of the storage modulus, G' ~ C mu (U_Y/gamma)^(3/2).

Corrects eq. ``eq:Gsecondhigh`` of the paper (see docs/errata.md): for the
Heaviside yield function the exact ``G' = mu (x - sin x)/(2 pi)``,
``x = 4 asin(sqrt(U_Y/gamma))``, expanded to order x^3 gives
``C = 16/(3 pi)``, not the printed ``4/pi``.  For any yield function (derived
in :func:`asymptotic_coefficient`)

    C = (sqrt(2)/pi) [ 4/3 + 2 int_0^1 sqrt(1 + F(x)) dx ],

F(x) the loading strain from U = 0 to x U_Y in units of U_Y (eq. ``gamma_(U)``).

This is the fits' copy of the computation; the asymptotes of the moduli own
the same coefficient, and this module is to become an import of it.
"""

from __future__ import annotations

import math

from .parameters import check_kind, unit_shape

__all__ = ["asymptotic_coefficient", "coefficient_of", "HEAVISIDE_COEFFICIENT", "PRINTED_COEFFICIENT"]

#: large-amplitude coefficient of G' for the Heaviside yield function, 16/(3 pi)
HEAVISIDE_COEFFICIENT = 16.0 / (3.0 * math.pi)
#: the coefficient printed in the paper's eq. ``eq:Gsecondhigh`` (a slip)
PRINTED_COEFFICIENT = 4.0 / math.pi

#: kinds whose coefficient has a closed form (F(x) = x gives C = 16/(3 pi) exactly)
_CLOSED_FORMS = {"heaviside": HEAVISIDE_COEFFICIENT}

_C_CACHE: dict = {}


def asymptotic_coefficient(yield_function="heaviside", *, U_y_ratio=None, n=None, **shape):
    """Coefficient C of the large-amplitude storage modulus G' ~ C mu (U_Y/gamma)^(3/2).

    Derivation (corrects eq. ``eq:Gsecondhigh``).  For gamma >> U_Y write the
    descending half-cycle as eps = gamma cos(phi), 0 <= phi <= pi; U is a
    function g(s) of s = gamma - eps only (eq. ``eq-evol-u-smooth``), with
    g -> -U_Y once s >> U_Y.  Then, to leading order in U_Y/gamma,

        G' = (2 mu / (pi gamma)) int_0^pi (g + U_Y) cos(phi) dphi
           = (sqrt(2) mu / (pi gamma^(3/2))) int_0^inf (g(s) + U_Y) s^(-1/2) ds,

    and an integration by parts in U (s = U_Y - U for U > 0, s = U_Y + F(|U|)
    below) gives C = (sqrt(2)/pi) [4/3 + 2 int_0^1 sqrt(1 + F(x)) dx],
    F the loading strain from 0 to x U_Y in units of U_Y (eq. ``gamma_(U)``).

    Parameters
    ----------
    yield_function : str or YieldFunction
        A kind of number parameters (``"heaviside"``, ``"linear"``, ``"power"``,
        ``"sin2"``; then ``U_y_ratio`` = U_y/U_Y, default 0, or ``n``, default 2)
        or a yield function object (its own U_Y and shape are used); ``**shape``
        gives the shape of another registered family.

    Returns
    -------
    float

    Examples
    --------
    >>> round(asymptotic_coefficient("heaviside") * 3 * math.pi / 16, 12)
    1.0
    >>> round(asymptotic_coefficient("power", n=2), 4)
    1.7565
    """
    from ..families import YieldFunction

    if isinstance(yield_function, YieldFunction):
        return _coefficient(yield_function)
    kind = str(yield_function)
    if kind in _CLOSED_FORMS:
        return _CLOSED_FORMS[kind]
    check_kind(kind)
    return coefficient_of(kind, unit_shape(kind, U_y_ratio=U_y_ratio, n=n, **shape))


def coefficient_of(kind, unit):
    """C of a kind of number parameters with the shape ``unit`` at U_Y = 1 (cached)."""
    from ..families import make

    if kind in _CLOSED_FORMS:
        return _CLOSED_FORMS[kind]
    key = (kind, tuple(sorted(unit.items())))
    if key not in _C_CACHE:
        _C_CACHE[key] = _coefficient(make(kind, U_Y=1.0, **unit))
    return _C_CACHE[key]


def _coefficient(yf):
    """C by quadrature of the loading strain of the yield function ``yf``."""
    from scipy.integrate import quad

    UY = float(yf.U_Y)

    def integrand(t):
        # x = 1 - t^2 removes the endpoint singularity of F at x -> 1
        u = UY * (1.0 - t * t)
        F = float(yf.loading_strain(0.0, u)) / UY
        return 2.0 * t * math.sqrt(1.0 + F)

    J, err = quad(integrand, 0.0, 1.0, limit=200, epsabs=1e-13, epsrel=1e-12)
    C = math.sqrt(2.0) / math.pi * (4.0 / 3.0 + 2.0 * J)
    return C

