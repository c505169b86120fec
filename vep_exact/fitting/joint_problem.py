"""The least-squares problem of a joint fit: weighted residuals of every data set and their Jacobian.

Residuals, per data set d (forward models of :mod:`.protocols`):

* sweep: log(model/data) for G' and for G'' (two blocks, G' rows then G'' rows), as :func:`.fit.fit_sweep`;
* every other protocol (time series, flow curve): (model - data)/scale_d, scale_d the root mean square of
  the data set's observed column (strain of creep and recovery, stress of start-up, flow and waveform,
  strain of a stress waveform).

Each residual of data set d is multiplied by sqrt(w_d); by default w_d = 1/n_d, n_d the number of
residuals of the data set (2 per point for a sweep), so that every data set counts equally in the
objective sum(w_d r^2) whatever its number of points; ``weights`` overrides w_d per data set.

The Jacobian is taken in the internal coordinates z of :mod:`.parameters` (log mu, eta/scale,
log U_Y, U_y/U_Y, log n).  Its columns are exact where the forward model gives them: mu and eta of
the sweep, start-up, flow and strain waveform (the stress is mu (...) + eta (...)), eta of creep
(d strain/d eta = -(t/eta) d strain/dt).  Every other column, and those of any data set without the
exact derivative, are central differences in z with the step :data:`H` (one-sided second-order
differences at a bound) -- the fallback.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidParameter, NoConvergence
from .parameters import CoordinateMap, shape_names, unit_of

__all__ = ["JointProblem", "H"]

#: step of the central differences in the internal coordinates
H = 1e-5
#: the residual of a trial point where the model cannot be evaluated or the parameters are infeasible
_REJECT = 1e3
#: the errors of a trial point where the model cannot be evaluated
FAILURES = (NoConvergence, InvalidParameter, OverflowError, FloatingPointError, ZeroDivisionError, ValueError)


class JointProblem(CoordinateMap):
    """Weighted residuals of several data sets sharing one material, in the internal coordinates of ``free``.

    Attributes
    ----------
    free : tuple of str
        Fitted parameters, the order of z.
    lo, hi : ndarray
        Bounds of z.
    blocks : list of (start, stop)
        Index ranges of :meth:`resid` per block: one per data set, two for a sweep (G' then G'').
    block_data : list of int
        The data set of each block.
    weights : ndarray
        w_d of each data set.

    Examples
    --------
    >>> from vep_exact.measurement import Measurement
    >>> from vep_exact.fitting.parameters import coordinates
    >>> from vep_exact.fitting.protocols import forward_model
    >>> m = Measurement("flow", {"rate": [1.0, 2.0, 4.0], "stress": [1.5, 2.0, 3.0]})
    >>> names = ("mu", "eta", "U_Y")
    >>> p0 = {"mu": 1.0, "eta": 0.5, "U_Y": 1.0}
    >>> pb = JointProblem("heaviside", [forward_model(m)], p0, names, coordinates(names, 1.0), None)
    >>> pb.blocks, float(abs(pb.resid(pb.to_internal(p0))).max())
    ([(0, 3)], 0.0)
    """

    def __init__(self, kind, models, p0, free, coords, weights, ctx=None):
        self.kind, self.models, self.p0 = kind, list(models), dict(p0)
        self.free, self.coords, self.ctx = tuple(free), coords, ctx
        self.lo = np.array([coords[k].lo for k in self.free], dtype=float)
        self.hi = np.array([coords[k].hi for k in self.free], dtype=float)
        self.shape = shape_names(kind)
        self.blocks, self.block_data, self.scales, self.logs = [], [], [], []
        n_res = []
        start = 0
        for d, m in enumerate(self.models):
            is_log = m.protocol == "sweep"
            for obs in m.observed:
                self.blocks.append((start, start + obs.size))
                self.block_data.append(d)
                self.logs.append(is_log)
                rms = float(np.sqrt(np.mean(obs ** 2)))
                if not is_log and not rms > 0:
                    raise InvalidParameter(f"{m.measurement.source}: the observed column of the {m.protocol} "
                                           "data set is zero everywhere (no scale for its residuals)")
                self.scales.append(rms)
                start += obs.size
            n_res.append(sum(o.size for o in m.observed))
        self.size = start
        self.n_res = np.array(n_res)
        if weights is None:
            self.weights = 1.0 / self.n_res
        else:
            w = np.asarray(weights, dtype=float).ravel()
            if w.shape != (len(self.models),) or not np.all(np.isfinite(w)) or np.any(w <= 0):
                raise InvalidParameter(f"weights={weights!r} must be {len(self.models)} finite numbers > 0, "
                                       "one per data set")
            self.weights = w
        self.failed_points = []
        self._cache = {}

    # -------------------------------------------------------------- the model (coordinates: CoordinateMap)
    def model_values(self, j, z):
        """(values, exact) of data set j at z (cached)."""
        key = (j,) + tuple(np.asarray(z, dtype=float).tolist())
        if key not in self._cache:
            p = self.to_params(z)
            unit = unit_of({k: p[k] for k in self.shape}, p["U_Y"])
            values, exact = self.models[j].evaluate(self.kind, p, unit, self.ctx)
            for v in values:
                if not np.all(np.isfinite(v)):
                    raise NoConvergence(f"the {self.models[j].protocol} model is not finite at some row")
            if len(self._cache) > 256:
                self._cache.clear()
            self._cache[key] = (values, exact)
        return self._cache[key]

    def predictions(self, z):
        """Model values of every block at z."""
        out = []
        for j in range(len(self.models)):
            out.extend(self.model_values(j, z)[0])
        return out

    def _transform(self, b, v):
        obs = self.models[self.block_data[b]].observed[self._index(b)]
        if self.logs[b]:
            return np.log(np.maximum(v, 1e-300) / obs)
        return (v - obs) / self.scales[b]

    def _dtransform(self, b, v):
        if self.logs[b]:
            return 1.0 / np.maximum(v, 1e-300)
        return np.full(v.shape, 1.0 / self.scales[b])

    def _index(self, b):
        d = self.block_data[b]
        return b - self.block_data.index(d)

    def sqrt_weights(self):
        """sqrt(w_d) of every residual."""
        out = np.empty(self.size)
        for b, (a, e) in enumerate(self.blocks):
            out[a:e] = np.sqrt(self.weights[self.block_data[b]])
        return out

    def raw_resid(self, z):
        """Unweighted residuals at z (NoConvergence, InvalidParameter where the model fails)."""
        r = np.empty(self.size)
        for b, v in enumerate(self.predictions(z)):
            a, e = self.blocks[b]
            r[a:e] = self._transform(b, v)
        return r

    def resid(self, z):
        """Weighted residuals; their sum of squares is the objective."""
        if not self.feasible(self.to_params(z)):
            return np.full(self.size, _REJECT)
        try:
            return self.sqrt_weights() * self.raw_resid(z)
        except FAILURES as exc:
            self.failed_points.append(str(exc))
            return np.full(self.size, _REJECT)

    # -------------------------------------------------------------- Jacobian
    def _fd(self, j, z, i):
        """d(values of data set j)/dz_i by central differences (one-sided second order at a bound)."""
        h = H * max(1.0, abs(z[i]))
        zp, zm = z.copy(), z.copy()
        if z[i] + h <= self.hi[i] and z[i] - h >= self.lo[i]:
            zp[i] += h
            zm[i] -= h
            fp, fm = self.model_values(j, zp)[0], self.model_values(j, zm)[0]
            return [(a - b) / (2 * h) for a, b in zip(fp, fm)]
        s = 1.0 if z[i] + 2 * h <= self.hi[i] else -1.0
        zp[i] += s * h
        zm[i] += 2 * s * h
        f0, f1, f2 = self.model_values(j, z)[0], self.model_values(j, zp)[0], self.model_values(j, zm)[0]
        return [(-3 * a + 4 * b - c) / (2 * s * h) for a, b, c in zip(f0, f1, f2)]

    def jac(self, z):
        """Jacobian of :meth:`resid` (exact columns where the model gives them, central differences otherwise)."""
        z = np.asarray(z, dtype=float)
        p = self.to_params(z)
        J = np.zeros((self.size, len(self.free)))
        b0 = 0
        for j, m in enumerate(self.models):
            values, exact = self.model_values(j, z)
            for i, k in enumerate(self.free):
                if not m.depends_on(k):
                    continue
                if k in exact:
                    dz = self.coords[k].derivative(p, k)
                    cols = [dz * c for c in exact[k]]
                else:
                    cols = self._fd(j, z, i)
                for bb, (v, c) in enumerate(zip(values, cols)):
                    b = b0 + bb
                    a, e = self.blocks[b]
                    J[a:e, i] = self._dtransform(b, v) * c
            b0 += len(values)
        return self.sqrt_weights()[:, None] * J

    # -------------------------------------------------------------- starts
    def starts(self, z0, user_start):
        """z0, multiplied over the extra starts of free parameters without a user start (U_y/U_Y)."""
        starts = [z0]
        for i, k in enumerate(self.free):
            values = self.coords[k].starts
            if values and k not in user_start:
                starts = [np.concatenate([zb[:i], [v], zb[i + 1:]]) for v in values for zb in starts]
        return starts
