"""The reference moduli: G' and G'' of the periodic cycle under eps = gamma sin(omega t), integrated.

The periodic state at the start of a period is U alone; the period map is
iterated from rest with Steffensen acceleration, every value coming from
:mod:`.scipy_engine`, and the first-harmonic integrals of eq.
``eq:G''integral`` are carried as ODE components and checked by Gauss-Legendre
on the dense output.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..errors import NoConvergence, check_positive
from .checks import check_int, check_material, check_method, check_oscillation, check_time_limit, check_tol
from .results import ModuliReference
from .scipy_engine import FloatProblem, default_atol, float_engine

__all__ = ["moduli_reference"]


def moduli_reference(material, gamma, omega, method="LSODA", rtol=1e-10, atol=None, *, tol=None,
                     max_cycles=500, time_limit=None, gauss_nodes=8):
    """G', G'' of the periodic cycle under eps = gamma sin(omega t), by integration (eq. G''integral).

    With eps = gamma sin(omega t) over a period T = 2 pi / omega, eq. ``eq:G''integral``
    reads (first harmonic)::

        G'  = (omega / (pi gamma)) int_0^T sigma(t) sin(omega t) dt
        G'' = (omega / (pi gamma)) int_0^T sigma(t) cos(omega t) dt

    with sigma = mu U + eta epsdot from the integrated U(t).

    The periodic cycle: the state at the start of a period is U alone, so the
    period map U_k -> U_{k+1} is iterated from rest with Steffensen (Aitken)
    acceleration, every value coming from the integrator; it stops when two
    successive cycles start within ``tol`` (default 10 rtol min(U_Y, gamma)).  The two
    integrals are carried as ODE components (so they restart at every switch)
    and recomputed by Gauss-Legendre on the dense output split at every solver
    step and switch.

    Returns
    -------
    ModuliReference
        Unpacks as ``storage, loss, error``.

    Examples
    --------
    >>> from vep_exact import Material, Heaviside
    >>> G1, G2, err = moduli_reference(Material(2.0, 0.5, Heaviside(1.0)), 0.5, 3.0)
    >>> round(G1, 7), round(G2, 7)     # purely elastic: G' = mu, G'' = eta omega
    (2.0, 1.5)
    """
    material = check_material(material)
    g, w = check_oscillation(gamma, omega)
    check_method(method)
    rtol, atol = check_tol(rtol, atol)
    time_limit = check_time_limit(time_limit)
    check_int("max_cycles", max_cycles, 2)

    def rate(tt, U):
        return g * w * math.cos(w * tt)

    prob = FloatProblem(material, rate)
    mu, eta, UY = prob.mu, prob.eta, prob.UY
    tol = 10 * rtol * min(UY, g) if tol is None else check_positive("tol", tol)
    T = 2 * math.pi / w
    wall0 = time.monotonic()

    def sig(tt, U, r):
        return mu * U + eta * r

    extra = [lambda tt, U, r: sig(tt, U, r) * math.sin(w * tt),
             lambda tt, U, r: sig(tt, U, r) * math.cos(w * tt)]
    scale_U = min(UY, g)
    sscale = (mu * scale_U + eta * g * w) * T
    atol_vec = default_atol(atol, rtol, scale_U, g, n_extra=2, extra_scale=sscale)
    nfev_total = [0]

    def cycle(U_start, dense=False):
        left = None if time_limit is None else time_limit - (time.monotonic() - wall0)
        if left is not None and left <= 0:
            raise NoConvergence(f"reference moduli stalled: time_limit={time_limit} s exceeded")
        pieces, switches, nfev, y = float_engine(prob, [0.0, T], U_start, method=method, rtol=rtol,
                                                 atol_vec=atol_vec, max_step=T / 8, time_limit=left,
                                                 extra=extra, record_dense=dense)
        nfev_total[0] += nfev
        c = w / (math.pi * g)
        return float(y[0]), c * y[2], c * y[3], pieces

    x, n_cycles = _periodic_start(lambda U: cycle(U)[0], tol, max_cycles, max(UY, g))
    if x is None:
        raise NoConvergence(f"reference moduli: the cycle is not periodic to tol={tol!r} "
                            f"after {max_cycles} cycles (gamma={g!r})")
    # two successive periodic cycles, the second with dense output for the quadrature check
    xa_, G1a, G2a, _ = cycle(x)
    xb_, G1b, G2b, pieces = cycle(xa_, dense=True)
    n_cycles += 2
    G1q, G2q = _gauss_moduli(pieces, mu, eta, g, w, gauss_nodes)
    # cycle-to-cycle + quadrature disagreement, plus the global error of the
    # integration (observed up to ~ 15 rtol relative against the exact engine)
    floor = 20 * rtol * (abs(G1b) + abs(G2b))
    e1 = abs(G1a - G1b) + abs(G1b - G1q) + floor
    e2 = abs(G2a - G2b) + abs(G2b - G2q) + floor
    return ModuliReference(float(G1b), float(G2b), float(max(e1, e2)), float(e1), float(e2),
                           n_cycles, float(xa_), nfev_total[0])


def _periodic_start(period_map, tol, max_cycles, scale):
    """Fixed point of the period map U_k -> U_{k+1}: one cycle from rest, then Steffensen (Aitken) steps.

    Stops when two successive cycles start within ``tol``; returns (U there, cycles run), or
    (None, cycles run) after ``max_cycles``.  A fixed-point iteration on a map known only through
    the integrator, not a bracketed root: ``ctx.findroot`` does not apply.  An accelerated step
    that is not finite or lands beyond twice the scale of the iterates (and ``scale``) is replaced
    by the plain iterate.
    """
    n = 1
    x = period_map(0.0)
    while n < max_cycles:
        xs = [x]
        for _ in range(2):
            xs.append(period_map(xs[-1]))
            n += 1
            if abs(xs[-1] - xs[-2]) <= tol:
                return xs[-1], n
        x, x1, x2 = xs
        den = x2 - 2 * x1 + x
        xa = x - (x1 - x) ** 2 / den if den != 0 else x2
        bound = max(abs(x), abs(x1), abs(x2), scale) * 2
        x = xa if math.isfinite(xa) and abs(xa) <= bound else x2
    return None, n


def _gauss_moduli(pieces, mu, eta, g, w, n):
    """Gauss-Legendre quadrature of eq. G''integral on the dense output, split at every step."""
    x, wt = np.polynomial.legendre.leggauss(n)
    s1 = s2 = 0.0
    for (ta, tb, _m, _s, dense) in pieces:
        ts = np.asarray(dense.ts, dtype=float)
        ts = np.clip(ts, min(ta, tb), max(ta, tb))
        for a, b in zip(ts[:-1], ts[1:]):
            if b <= a:
                continue
            nodes = 0.5 * (a + b) + 0.5 * (b - a) * x
            U = dense(nodes)[0]
            sig = mu * U + eta * g * w * np.cos(w * nodes)
            s1 += 0.5 * (b - a) * np.sum(wt * sig * np.sin(w * nodes))
            s2 += 0.5 * (b - a) * np.sum(wt * sig * np.cos(w * nodes))
    c = w / (math.pi * g)
    return c * s1, c * s2
