"""Quadrature of a piecewise-smooth sampled field across the gap, split at its kinks.

The field is known at N equally spaced nodes u = 0, 1, ..., N-1 (in units of the
node spacing) and is smooth on each *run* of consecutive nodes, with a kink (a
jump of a derivative) somewhere between the last node of a run and the first
node of the next.  The integral over [0, N-1] is the sum over runs of the
integral of local polynomial interpolants of degree <= order - 1 built from the
run's own nodes only, each run integrated up to its ends:

* cells between two nodes of a run: the interpolant through the ``order`` run
  nodes nearest the cell (a centred window, shifted inside the run at its ends);
* the part cells from the last node of a run to the kink (and from the kink to
  the first node of the next run): the one-sided interpolant through the
  ``order`` nodes of the run nearest to it, extrapolated.

The kink lies where the two one-sided interpolants meet: a root of their
difference D (a kink of the value's slope: D changes sign) or, where D does
not change sign (a kink of a higher derivative: D has a double root), the root
of D', else of D'' (a jump of the third derivative: a triple root); the
midpoint if none changes sign (then both sides describe the same smooth field
to the interpolation error).  A misplaced kink costs only the
square of the displacement times the slope jump, so this location is ample.
On a run of m nodes the error is O(h^min(order, m)): no loss of order at kinks.
"""

from __future__ import annotations

import numpy as np

from .errors import InvalidParameter

__all__ = ["KinkedQuadrature"]


def _lagrange_coefficients(m):
    """C with l_k(x) = sum_i C[i, k] x^i for the nodes x = 0..m-1 shifted to be centred (x - (m-1)/2)."""
    x = np.arange(m) - (m - 1) / 2.0
    V = np.vander(x, m, increasing=True)          # V[j, i] = x_j^i
    return np.linalg.inv(V)                       # c = C @ f: monomial coefficients of the interpolant


def _integral_weights(C, m, u0, u1):
    """Weights w with int_{u0}^{u1} P(x) dx = w @ f, for x centred as in :func:`_lagrange_coefficients`."""
    i = np.arange(m)
    c = (m - 1) / 2.0
    mom = ((u1 - c) ** (i + 1) - (u0 - c) ** (i + 1)) / (i + 1)
    return mom @ C


class KinkedQuadrature:
    """int_0^{N-1} f(u) du from samples at u = 0..N-1 of a field smooth on each run (see the module docstring).

    Parameters
    ----------
    n : number of nodes (>= 2)
    order : number of nodes of each local interpolant (2..12)

    Examples
    --------
    |u - 2.5| sampled at 0..5, with a kink between nodes 2 and 3, is integrated exactly:

    >>> import numpy as np
    >>> q = KinkedQuadrature(6, 4)
    >>> f = np.abs(np.arange(6) - 2.5)
    >>> value, kinks = q.integrate(f, [(0, 2), (3, 5)])
    >>> round(float(value), 12), [round(k, 12) for k in kinks]
    (6.25, [2.5])
    """

    def __init__(self, n, order):
        if n < 2:
            raise InvalidParameter(f"nodes={n!r} must be >= 2")
        if not 2 <= order <= 12:
            raise InvalidParameter(f"order={order!r} must be in [2, 12]")
        self.n, self.order = int(n), int(order)
        self._C = {m: _lagrange_coefficients(m) for m in range(1, self.order + 1)}
        self._prep = {}
        self._fixed = {}
        self._cell = {}   # (m, offset) -> weights of the cell [offset, offset + 1] in window units
        # interpolants in x = u - b through the nodes -(m-1)..0 (left of a kink) and 1..m (right of it)
        self._left_inv = {m: np.linalg.inv(np.vander(np.arange(-(m - 1), 1.0), m, increasing=True))
                          for m in range(1, self.order + 1)}
        self._right_inv = {m: np.linalg.inv(np.vander(np.arange(1.0, m + 1), m, increasing=True))
                           for m in range(1, self.order + 1)}

    def _cell_weights(self, m, off):
        key = (m, off)
        w = self._cell.get(key)
        if w is None:
            w = _integral_weights(self._C[m], m, off, off + 1) if m > 1 else np.ones(1)
            self._cell[key] = w
        return w

    def fixed_weights(self, runs):
        """Weight vector of the whole cells (between nodes of one run) of the partition ``runs``."""
        key = tuple(runs)
        w = self._fixed.get(key)
        if w is None:
            if len(self._fixed) > 4096:
                self._fixed.clear()
            w = self._fixed[key] = self._fixed_weights(runs)
        return w

    def _fixed_weights(self, runs):
        w = np.zeros(self.n)
        for a, b in runs:
            m = min(self.order, b - a + 1)
            for j in range(a, b):
                start = min(max(j - (m // 2 - 1), a), b - m + 1)
                w[start:start + m] += self._cell_weights(m, j - start)
        return w

    def _sides(self, f, left, right):
        """Monomial coefficients, in x = u - b, of the one-sided interpolants of the runs around (b, b + 1)."""
        b = left[1]
        ml = min(self.order, b - left[0] + 1)
        mr = min(self.order, right[1] - right[0] + 1)
        cl = self._left_inv[ml] @ f[b - ml + 1:b + 1]
        cr = self._right_inv[mr] @ f[b + 1:b + 1 + mr]
        return cl, cr

    def kink(self, f, left, right):
        """Location in [b, b + 1] of the kink between the runs ``left`` = (a, b) and ``right`` = (b + 1, c)."""
        cl, cr = self._sides(np.asarray(f, dtype=float), left, right)
        return left[1] + _meeting_point(cl, cr)

    def _prepared(self, runs):
        """Per kink of ``runs``: (b, window indices, D-coefficient matrix, left and right coefficient matrices)."""
        key = tuple(runs)
        got = self._prep.get(key)
        if got is None:
            got = []
            for left, right in zip(runs[:-1], runs[1:]):
                b = left[1]
                ml = min(self.order, b - left[0] + 1)
                mr = min(self.order, right[1] - right[0] + 1)
                idx = np.arange(b - ml + 1, b + 1 + mr)
                m = max(ml, mr)
                Lm = np.zeros((m, ml + mr))
                Rm = np.zeros((m, ml + mr))
                Lm[:ml, :ml] = self._left_inv[ml]
                Rm[:mr, ml:] = self._right_inv[mr]
                got.append((b, idx, Lm - Rm, Lm, Rm, 1.0 / np.arange(1, m + 1)))
            if len(self._prep) > 4096:
                self._prep.clear()
            self._prep[key] = got
        return got

    def integrate(self, f, runs, fixed=None):
        """(integral over [0, n-1], kink locations) of the samples ``f`` on the partition ``runs``.

        ``runs``: consecutive inclusive index ranges (a, b) covering 0..n-1; ``fixed``: the output of
        :meth:`fixed_weights` for these runs (computed if not given).
        """
        f = np.asarray(f, dtype=float)
        if fixed is None:
            fixed = self.fixed_weights(runs)
        total = float(fixed @ f)
        kinks = []
        for b, idx, Dm, Lm, Rm, inv in self._prepared(runs):
            v = f[idx]
            xi = _meeting_point_of(Dm @ v)
            kinks.append(b + xi)
            p = xi ** np.arange(1, len(inv) + 1) * inv
            total += float((Lm @ v) @ p + (Rm @ v) @ (inv - p))
        return total, kinks


def _horner(c, x):
    v = 0.0
    for a in reversed(c):
        v = v * x + a
    return v


def _root01(c):
    """A root in [0, 1] of the polynomial with coefficients c, given opposite signs at the ends (bisection)."""
    ga = _horner(c, 0.0)
    lo, hi = 0.0, 1.0
    dc = [k * c[k] for k in range(1, len(c))]
    x = 0.5
    for _ in range(100):
        g = _horner(c, x)
        if g == 0:
            return x
        if (g < 0) == (ga < 0):
            lo = x
        else:
            hi = x
        if hi - lo <= 2e-16:
            break
        d = _horner(dc, x) if dc else 0.0
        xn = x - g / d if d != 0 else 0.5 * (lo + hi)
        x = xn if lo < xn < hi else 0.5 * (lo + hi)       # Newton, safeguarded by the bracket
        if abs(xn - x) == 0 and abs(g / d if d else 1.0) < 1e-17:
            break
    return x


def _meeting_point(cl, cr):
    """x in [0, 1] where the two one-sided interpolants meet (see the module docstring)."""
    m = max(len(cl), len(cr))
    D = np.zeros(m)
    D[:len(cl)] += cl
    D[:len(cr)] -= cr
    return _meeting_point_of(D)


def _meeting_point_of(D):
    """x in [0, 1]: a root of D (coefficients in x), else of D', else of D'', else 0.5.

    A root just outside [0, 1] (within half a spacing: the kink sits at a node, and the interpolation
    error moved the root across it) is taken at the node it is next to."""
    m = len(D)
    k = np.arange(m, dtype=float)
    for c in (D, D[1:] * k[1:], D[2:] * k[2:] * k[1:-1]):
        c = [float(v) for v in c]
        if not c:
            break
        ga, gb = _horner(c, 0.0), sum(c)
        if ga == 0:
            return 0.0
        if gb == 0:
            return 1.0
        if (ga < 0) != (gb < 0):
            return _root01(c)
        gl, gr = _horner(c, -0.5), _horner(c, 1.5)
        left, right = (gl < 0) != (ga < 0), (gr < 0) != (gb < 0)
        if left and right:
            return 0.0 if abs(ga) < abs(gb) else 1.0
        if left:
            return 0.0
        if right:
            return 1.0
    return 0.5
