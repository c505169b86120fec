"""The least-squares solve of a sweep fit: residuals, their Jacobian and the starts (scipy.optimize.least_squares).

The residuals are those of G' and G'' together, log(model/data) or
(model - data)/data, times the square roots of the weights.  mu and eta enter
the model linearly (G' = mu f1(gamma/U_Y), G'' = mu f2(gamma/U_Y) + eta
omega, see :mod:`.model`), so their columns of the Jacobian are exact; U_Y
and the shape parameters take one extra evaluation of the unit moduli each
(forward differences: the moduli are exact to about 1e-15).
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidParameter, NoConvergence
from .parameters import CoordinateMap

__all__ = ["Problem", "solve"]

#: forward-difference step of the internal coordinates of U_Y and the shape parameters
H = 1e-7
#: the residual of a trial point where the model cannot be evaluated or the parameters are infeasible
_REJECT = 1e3


class Problem(CoordinateMap):
    """The fit of the unit moduli of ``kind`` to a sorted sweep in the internal coordinates z of ``free``.

    Parameters
    ----------
    kind : str
    sweep : Sweep (sorted)
    omega : ndarray
        The pulsation of each point.
    sqW : ndarray, shape (2, m)
        Square roots of the weights of the G' and G'' residuals.
    p0 : dict
        Every parameter (the fixed ones keep these values).
    free : tuple of str
    coords : dict
        The :class:`~.parameters.Coordinate` of each free parameter.
    residuals : {"log", "relative"}
    model : callable or None
        See :func:`.model.model_moduli`.
    """

    def __init__(self, kind, sweep, omega, sqW, p0, free, coords, residuals, model):
        self.kind, self.sw, self.w_om, self.sqW = kind, sweep, omega, sqW
        self.p0, self.free, self.coords = p0, free, coords
        self.residual_kind, self.model = residuals, model
        self.m = len(sweep)
        self.lo = np.array([coords[k].lo for k in free], dtype=float)
        self.hi = np.array([coords[k].hi for k in free], dtype=float)
        #: index ranges of resid with one noise level each: one block, G' and G'' together, the model of the
        #: sweep fit's own covariance (s^2 = RSS/(N - p)), so that profiles and bootstrap agree with it (a joint
        #: fit gives G' and G'' of a sweep a block each: :mod:`.joint_problem`)
        self.blocks = [(0, 2 * self.m)]
        self.failed_points = []
        self._cache = {}

    # -------------------------------------------------------------- the model (coordinates: CoordinateMap)
    def unit(self, z):
        """(p, f1, f2): parameters and the normalised moduli at x = gamma/U_Y (cached per z)."""
        from .model import unit_moduli
        from .parameters import shape_names, unit_of

        key = tuple(np.asarray(z, dtype=float).tolist())
        if key not in self._cache:
            p = self.to_params(z)
            shape = unit_of({k: p[k] for k in shape_names(self.kind)}, p["U_Y"])
            f1, f2 = unit_moduli(self.kind, self.sw.gamma / p["U_Y"], shape, self.model)
            if len(self._cache) > 64:
                self._cache.clear()
            self._cache[key] = (p, f1, f2)
        return self._cache[key]

    def curves(self, p, f1, f2):
        """Model G', G'' at the data from the parameters and the unit moduli."""
        return p["mu"] * f1, p["mu"] * f2 + p["eta"] * self.w_om

    def _scale(self, gp, gpp):
        # d(residual)/d(model) for each row
        if self.residual_kind == "log":
            return 1.0 / np.maximum(gp, 1e-300), 1.0 / np.maximum(gpp, 1e-300)
        return 1.0 / self.sw.Gp, 1.0 / self.sw.Gpp

    def resid(self, z):
        sw = self.sw
        if not self.feasible(self.to_params(z)):
            return np.full(2 * self.m, _REJECT)
        try:
            p, f1, f2 = self.unit(z)
        except (NoConvergence, InvalidParameter, OverflowError, FloatingPointError) as exc:
            # a trial point where the model cannot be evaluated: a large residual makes the
            # trust-region step be rejected (the start and the solution are checked separately)
            self.failed_points.append(str(exc))
            return np.full(2 * self.m, _REJECT)
        gp, gpp = self.curves(p, f1, f2)
        if self.residual_kind == "log":
            with np.errstate(divide="ignore", invalid="ignore"):
                r = np.vstack([np.log(np.maximum(gp, 1e-300) / sw.Gp), np.log(np.maximum(gpp, 1e-300) / sw.Gpp)])
        else:
            r = np.vstack([(gp - sw.Gp) / sw.Gp, (gpp - sw.Gpp) / sw.Gpp])
        return (self.sqW * r).ravel()

    def jac(self, z):
        """Jacobian: mu and eta analytically (the model is linear in them), U_Y and the shape by one
        extra model evaluation each."""
        z = np.asarray(z, dtype=float)
        p, f1, f2 = self.unit(z)
        gp, gpp = self.curves(p, f1, f2)
        s1, s2 = self._scale(gp, gpp)
        J = np.zeros((2, self.m, len(self.free)))
        for i, k in enumerate(self.free):
            if k == "mu":
                J[0, :, i] = s1 * gp
                J[1, :, i] = s2 * p["mu"] * f2
            elif k == "eta":
                J[1, :, i] = s2 * self.coords["eta"].derivative(p, k) * self.w_om
            else:
                step = self.coords[k].step(z[i], H)
                z2 = z.copy()
                z2[i] += step
                try:
                    p2, g1, g2 = self.unit(z2)
                except (NoConvergence, InvalidParameter, OverflowError, FloatingPointError):
                    step = -step
                    z2 = z.copy()
                    z2[i] += step
                    p2, g1, g2 = self.unit(z2)
                J[0, :, i] = s1 * p["mu"] * (g1 - f1) / step
                J[1, :, i] = s2 * p["mu"] * (g2 - f2) / step
        return (self.sqW[:, :, None] * J).reshape(2 * self.m, len(self.free))

    # -------------------------------------------------------------- starts
    def starts(self, z0, user_start):
        """Starting points: z0, multiplied over the extra starts of the free parameters without a user
        start (the cost is not convex in U_y/U_Y, and U_y = 0 is a bound where the fit can stall)."""
        starts = [z0]
        for i, k in enumerate(self.free):
            values = self.coords[k].starts
            if values and k not in user_start:
                starts = [np.concatenate([zb[:i], [v], zb[i + 1:]]) for v in values for zb in starts]
        return starts


def solve(problem, z0, user_start, max_nfev):
    """Least squares from every start; (z, J, success, message, nfev) of the best solution.

    A parameter whose coordinate has a ``retry`` (n) and that ends on a bound is solved once more
    from the retry value (the moduli of a general n are the slowest to evaluate: one start first).
    """
    from scipy.optimize import least_squares

    pb = problem
    if not pb.free:
        return z0, np.zeros((2 * pb.m, 0)), True, "nothing to fit", 1

    def run(zs):
        return least_squares(pb.resid, zs, jac=pb.jac, bounds=(pb.lo, pb.hi), method="trf", x_scale=1.0,
                             max_nfev=max_nfev)

    starts = pb.starts(z0, user_start)
    best, nfev, failures = None, 0, []
    for zs in starts:
        try:
            pb.unit(zs)  # the start itself must be computable
            sol = run(zs)
        except NoConvergence as exc:
            failures.append(str(exc))
            continue
        nfev += int(sol.nfev)
        if best is None or sol.cost < best.cost:
            best = sol
    for i, k in enumerate(pb.free):
        again = pb.coords[k].retry(pb.p0[k])
        if best is None or again is None or k in user_start:
            continue
        if best.x[i] <= pb.lo[i] + 1e-6 or best.x[i] >= pb.hi[i] - 1e-6:
            zs = best.x.copy()
            zs[i] = again
            try:
                sol = run(zs)
                nfev += int(sol.nfev)
                if sol.cost < best.cost:
                    best = sol
            except NoConvergence as exc:
                failures.append(str(exc))
    if best is None:
        raise NoConvergence(f"the fit failed from every start: {failures[0]}")
    message = str(best.message)
    if failures:
        message += f" ({len(failures)} of {len(starts)} starts failed: {failures[0]})"
    if pb.failed_points:
        message += f" ({len(pb.failed_points)} trial points could not be evaluated and were rejected)"
    return best.x, best.jac, bool(best.success), message, nfev
