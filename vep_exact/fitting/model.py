"""The exact moduli the fits adjust: G'(gamma), G''(gamma) of a material, through its unit material.

Paper eq. ``G''integral`` (the first harmonic of the exact periodic cycle,
:func:`vep_exact.cycle_moduli.moduli`).
"""

from __future__ import annotations

import numpy as np

from ..errors import NoConvergence
from .parameters import make_yield_function, unit_of

__all__ = ["model_moduli", "unit_moduli"]


def model_moduli(kind, mu, eta, U_Y, gamma, omega=1.0, *, U_y=None, n=None, model=None, **shape):
    """G'(gamma) and G''(gamma) of the exact model (float64 arrays).

    Uses two exact properties of the model: U depends on the strain path only,
    so G' and the plastic part of G'' do not depend on eta or omega, and the
    viscous stress eta d(eps)/dt adds exactly eta*omega to G''; and every
    yield function of number parameters depends on U/U_Y only (with U_y/U_Y fixed), so
    G'/mu and (G'' - eta omega)/mu are functions of gamma/U_Y.  The cycle is
    computed once by :func:`vep_exact.cycle_moduli.moduli` for mu = 1,
    eta = 0, U_Y = 1 at gamma/U_Y.

    ``model``, if given, replaces that call: ``model(material, x)`` returns
    (G', G'') of ``material`` (mu = 1, eta = 0, U_Y = 1) at the amplitudes x.
    ``U_y`` (linear), ``n`` (power) or ``**shape`` (another registered family) give the shape.

    Examples
    --------
    Abrupt yielding at gamma = 2 U_Y: G' = mu/2, G'' = 4 mu U_Y (gamma - U_Y)/(pi gamma^2) + eta omega:

    >>> import math
    >>> import numpy as np
    >>> Gp, Gpp = model_moduli("heaviside", 1.0, 0.5, 1.0, [0.5, 2.0], omega=2.0)
    >>> Gp.tolist()
    [1.0, 0.5]
    >>> bool(np.allclose(Gpp, [1.0, 1 / math.pi + 1.0], rtol=1e-14))
    True
    """
    gamma = np.asarray(gamma, dtype=float)
    x = gamma / float(U_Y)
    natural = {k: v for k, v in {"U_y": U_y, "n": n, **shape}.items() if v is not None}
    gp, gpp = unit_moduli(kind, x, unit_of(natural, U_Y), model)
    return float(mu) * gp, float(mu) * gpp + float(eta) * np.asarray(omega, dtype=float)


def unit_moduli(kind, x, shape, model=None):
    """(G'/mu, G''_plastic/mu) at x = gamma/U_Y for U_Y = 1 (``shape``: the shape parameters at U_Y = 1)."""
    from ..material import Material

    unit = Material(1.0, 0.0, make_yield_function(kind, 1.0, **shape))
    if model is None:
        from ..cycle_moduli import moduli

        res = moduli(unit, x)
        gp, gpp = np.asarray(res.storage, dtype=float), np.asarray(res.loss, dtype=float)
    else:
        gp, gpp = model(unit, x)
        gp, gpp = np.asarray(gp, dtype=float), np.asarray(gpp, dtype=float)
    if not (np.all(np.isfinite(gp)) and np.all(np.isfinite(gpp))):
        shown = ", ".join(f"{k}={v}" for k, v in shape.items())
        raise NoConvergence(f"the moduli of the {kind} model are not finite at some amplitude"
                            + (f" ({shown} at U_Y = 1)" if shown else ""))
    return gp, gpp
