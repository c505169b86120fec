"""Small- and large-amplitude expansions of the moduli G', G'' (paper eqs. ``eq:G-low-amplitude``, ``Gsecondhigh``).

The one computation of the large-amplitude coefficient of G' in the library
(:func:`asymptotic_coefficient`; :func:`moduli_asymptotes` gives both
expansions): the closed form of the family where it has one
(``yf.large_amplitude_closed_form``: Heaviside, A = 16/(3 pi), where the paper
prints 4/pi), else the integrals of the family's loading branch in the
variable s of :mod:`vep_exact.cycle_moduli`, by ``ctx.quad``.  Numbers only: no sympy
(the symbolic side of the small-amplitude law is :mod:`vep_exact.moduli_symbolic`).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .context import FLOAT64, as_context
from .errors import InvalidParameter
from .precision import rounded, working_context
from .quadrature import target_digits

__all__ = ["moduli_asymptotes", "asymptotic_coefficient", "coefficient_of", "HEAVISIDE_COEFFICIENT",
           "PRINTED_COEFFICIENT"]


def _yield_function(obj):
    return obj.yield_function if hasattr(obj, "yield_function") else obj


def _plastic_integral(yf, ctx, integrand):
    """int_{U_y}^{U_Y} integrand(Lp(U)) dU = int_{-inf}^0 integrand(Lp(s)) a e^s ds, by ``ctx.quad``.

    ``integrand(Lp)`` takes the plastic loading strain at the nodes; the integrals here decay at least
    like e^(s/2) (Sin2: Lp ~ 1/(k^2 (U_Y - U))), so the depth is twice the target digits' logarithm.
    """
    sp = yf.moduli_parametrisation(ctx)
    depth = 2 * (target_digits(ctx) * math.log(10) + 8)
    if not sp.exact:
        # the generic route holds U itself, which reaches U_Y (Lp = inf) within 64 ulp of saturation: stop
        # there (the neglected tail is ~ 64 eps sqrt(Lp) of the integral, as for the cycle of such a family)
        # -log(64 eps) without float64 underflow of eps (above 308 digits)
        depth = min(depth, -math.log(64) - (math.log(float(ctx.eps)) if float(ctx.eps) > 0
                                            else float(ctx.mp.log(ctx.eps))))

    def f(s, rows):
        with np.errstate(all="ignore"):
            return integrand(sp.Lp(s, ctx)) * sp.a * ctx.exp(s)

    q, _ = ctx.quad(f, ctx.array([-2 * depth]), np.array([depth]), graded_upper=sp.graded_top,
                    singular_points=sp.singular_points)
    return q[0], sp


def _storage_coefficient(yf, ctx):
    """A of G'/mu ~ A (U_Y/gamma)^(3/2), a number of ctx (see :func:`moduli_asymptotes`)."""
    closed = yf.large_amplitude_closed_form(ctx)
    if closed is not None:
        return closed[0]
    UY, Uy = yf.U_Y_in(ctx), yf.U_y_in(ctx)
    I, _ = _plastic_integral(yf, ctx, lambda Lp: ctx.sqrt(UY + Uy + Lp))
    two = ctx.convert(2)
    return (16 / (3 * ctx.pi) * ((UY + Uy) / 2) ** ctx.convert(1.5)
            + 2 * ctx.sqrt(two) / ctx.pi * I) / UY ** ctx.convert(1.5)


def _loss_coefficient(yf, ctx):
    """B of G''/mu ~ (4/pi)(U_Y/gamma) + B (U_Y/gamma)^2, or None where it diverges (see :func:`moduli_asymptotes`)."""
    closed = yf.large_amplitude_closed_form(ctx)
    if closed is not None:
        return closed[1]
    if not yf.finite_loss_asymptote:
        return None
    UY, Uy = yf.U_Y_in(ctx), yf.U_y_in(ctx)
    J, _ = _plastic_integral(yf, ctx, lambda Lp: Lp)
    return -2 / ctx.pi * (UY * (UY + Uy) + (UY ** 2 - Uy ** 2) / 2 + J) / UY ** 2


def _small_amplitude(yf, ctx):
    """(n, storage, loss) of G'/mu ~ 1 - storage gamma^n, G''/mu ~ loss gamma^n, or None."""
    law = yf.small_amplitude_law(ctx)
    if law is None:
        return None
    n, c0 = law
    m = ctx.mp
    n = m.mpf(n)
    Bn = m.sqrt(m.pi) * m.gamma((n + 3) / 2) / (2 * m.gamma(n / 2 + 2))
    return float(n), 2 * c0 * Bn / (m.pi * (n + 1)), 2 * c0 / (m.pi * (n + 2))


def moduli_asymptotes(yield_function, dps=30):
    """Small- and large-amplitude expansions of G'/mu and G''/mu (paper eqs. G-low-amplitude, Gsecondhigh).

    Derived here (tests compare them with the exact moduli):

    Small amplitude, yield functions with U_y = 0 and h ~ c0 |U|^n at U -> 0
    (power law: c0 = U_Y^-n; Sin2: c0 = (pi/(2 U_Y))^2, n = 2).  To first
    order in h, U_m = gamma - c0 gamma^(n+1)/(2(n+1)) and

        G'/mu  = 1 - (2 c0 B_n/(pi (n+1))) gamma^n,  B_n = int_0^1 t^(n+2)/sqrt(1-t^2) dt
                                                       = sqrt(pi) Gamma((n+3)/2)/(2 Gamma(n/2+2)),
        G''/mu = (2 c0/(pi (n+2))) gamma^n            (+ eta omega/mu).

    (U_y > 0: the cycle is exactly elastic for gamma <= U_y, G' = mu, G'' = eta omega.)

    Large amplitude (gamma >> U_Y), every yield function:

        G'/mu  ~ A (U_Y/gamma)^(3/2),
        A = U_Y^(-3/2) [ (16/(3 pi)) ((U_Y + U_y)/2)^(3/2)
                         + (2 sqrt 2/pi) int_{U_y}^{U_Y} sqrt(U_Y + U_y + Lp(U)) dU ],
        G''/mu ~ (4/pi)(U_Y/gamma) + B (U_Y/gamma)^2,
        B = -(2/pi) U_Y^-2 [ U_Y (U_Y + U_y) + (U_Y^2 - U_y^2)/2 + int_{U_y}^{U_Y} Lp(U) dU ]

    (Lp: plastic loading strain from U_y).  Heaviside: A = 16/(3 pi) ~ 1.698, where
    the paper prints 4/pi ~ 1.273 (docs/errata.md), and B = -4/pi.  For Sin2
    int Lp dU diverges (Lp ~ 1/(k^2 (U_Y - U))): B carries a log(gamma) term and
    is returned as None.

    Returns
    -------
    dict with ``small`` (None or dict(n, storage, loss): G'/mu ~ 1 - storage gamma^n,
    G''/mu ~ loss gamma^n) and ``large`` (dict(A, B)); every coefficient an mpf at ``dps`` digits
    (computed with the guard digits of :func:`vep_exact.precision.working_context`), n a float.  The same small-amplitude
    coefficients as sympy expressions in n and c0 (B_n by sympy's integration, an
    independent route to the Gamma-function form used here) are
    :func:`vep_exact.moduli_symbolic.small_amplitude_coefficients`.

    Examples
    --------
    Abrupt yielding at large amplitude: G'/mu ~ (16/(3 pi)) (U_Y/gamma)^(3/2)
    (the corrected coefficient, see docs/errata.md) and
    G''/mu ~ (4/pi) (U_Y/gamma) - (4/pi) (U_Y/gamma)^2:

    >>> import math
    >>> from vep_exact import Heaviside
    >>> a = moduli_asymptotes(Heaviside(1.0))["large"]
    >>> abs(a["A"] - 16 / (3 * math.pi)) < 1e-15, abs(a["B"] + 4 / math.pi) < 1e-15
    (True, True)
    """
    yf = _yield_function(yield_function)
    out = as_context(dps=int(dps))
    ctx = working_context(out, yf)       # guard digits, the results rounded once to dps
    small = _small_amplitude(yf, ctx)
    if small is not None:
        small = {"n": small[0], "storage": rounded(out, small[1]), "loss": rounded(out, small[2])}
    A = _storage_coefficient(yf, ctx)
    B = _loss_coefficient(yf, ctx)
    return {"small": small, "large": {"A": rounded(out, A), "B": None if B is None else rounded(out, B)}}


#: large-amplitude coefficient of G' for the Heaviside yield function, 16/(3 pi) (eq. ``Gsecondhigh``, corrected)
HEAVISIDE_COEFFICIENT = 16.0 / (3.0 * math.pi)
#: the coefficient printed in the paper's eq. ``Gsecondhigh`` (a slip, docs/errata.md)
PRINTED_COEFFICIENT = 4.0 / math.pi


@lru_cache(maxsize=64)
def _coefficient_of_unit(kind, unit_items):
    from . import families

    return float(_storage_coefficient(families.make(kind, U_Y=1.0, **dict(unit_items)), FLOAT64))


def coefficient_of(kind, unit):
    """C of a registered kind with the shape parameters ``unit`` (a dict) at U_Y = 1 (cached).

    Examples
    --------
    >>> import math
    >>> abs(coefficient_of("heaviside", {}) - 16 / (3 * math.pi)) < 1e-15
    True
    """
    return _coefficient_of_unit(kind, tuple(sorted(unit.items())))


def asymptotic_coefficient(yield_function="heaviside", *, U_y_ratio=None, n=None, dps=None, **shape):
    """Coefficient C of the large-amplitude storage modulus G' ~ C mu (U_Y/gamma)^(3/2) (eq. ``Gsecondhigh``, corrected).

    C is the A of :func:`moduli_asymptotes`:

        C = (sqrt(2)/pi) [ 4/3 + 2 int_0^1 sqrt(1 + F(x)) dx ]
          = U_Y^(-3/2) [ (16/(3 pi)) ((U_Y + U_y)/2)^(3/2) + (2 sqrt 2/pi) int_{U_y}^{U_Y} sqrt(U_Y + U_y + Lp(U)) dU ],

    F the loading strain from 0 to x U_Y in units of U_Y (eq. ``gamma_(U)``), Lp its plastic part from
    U_y; Heaviside: C = 16/(3 pi) (the paper prints 4/pi).  Computed in float64, or with ``dps`` as an mpf
    at dps digits (guard digits, then rounded once; the parameters as given, a str read exactly).

    Parameters
    ----------
    yield_function : str or YieldFunction
        A kind of number parameters (``"heaviside"``, ``"linear"``, ``"power"``, ``"sin2"``; then
        ``U_y_ratio`` = U_y/U_Y, default 0, or ``n``, default 2) or a yield function object (its
        own U_Y and shape are used); ``**shape`` gives the shape parameters of another registered
        family at U_Y = 1.

    Returns
    -------
    float, or an mpf with ``dps``

    Examples
    --------
    >>> round(asymptotic_coefficient("heaviside") * 3 * math.pi / 16, 12)
    1.0
    >>> round(asymptotic_coefficient("power", n=2), 4)
    1.7565
    """
    from . import families

    if dps is not None:
        return _coefficient_at(yield_function, dps, U_y_ratio, n, shape)
    if isinstance(yield_function, families.YieldFunction):
        return float(_storage_coefficient(yield_function, FLOAT64))
    kind = str(yield_function)
    if kind not in families.builtin_kinds():
        raise InvalidParameter(f"yield function {kind!r} must be one of {', '.join(families.builtin_kinds())}")
    names = [p for p in families.parameters(kind) if p != "U_Y"]
    unit = {name: value for name, value in families.defaults(kind).items() if name in names}
    if U_y_ratio is not None and "U_y" in names:
        q = float(U_y_ratio)
        if not 0 <= q < 1:
            raise InvalidParameter(f"U_y_ratio={U_y_ratio!r} must satisfy 0 <= U_y/U_Y < 1")
        unit["U_y"] = q
    if n is not None and "n" in names:
        unit["n"] = float(n)
    unit.update({k: float(v) for k, v in shape.items() if k in names})
    return coefficient_of(kind, unit)


def _coefficient_at(yield_function, dps, U_y_ratio, n, shape):
    """:func:`asymptotic_coefficient` as an mpf at ``dps`` digits (the shape parameters as given)."""
    from . import families

    out = as_context(dps=dps)
    yf = _yield_function(yield_function)
    if not isinstance(yf, families.YieldFunction):
        kind = str(yield_function)
        if kind not in families.builtin_kinds():
            raise InvalidParameter(f"yield function {kind!r} must be one of {', '.join(families.builtin_kinds())}")
        names = [p for p in families.parameters(kind) if p != "U_Y"]
        given = {"U_y": U_y_ratio, "n": n, **shape}
        if U_y_ratio is not None and "U_y" in names and not 0 <= float(U_y_ratio) < 1:
            raise InvalidParameter(f"U_y_ratio={U_y_ratio!r} must satisfy 0 <= U_y/U_Y < 1")
        yf = families.make(kind, U_Y=1, **{k: v for k, v in given.items() if k in names and v is not None})
    return rounded(out, _storage_coefficient(yf, working_context(out, yf)))
