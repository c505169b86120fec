"""Power-law plastic strain phi_n and its loss integral as Chebyshev representations, one per (n, precision).

For h(U) = (U/U_Y)^n (paper eq. ``eq:hpowerlaw``), x = U/U_Y, z = x^n, b = 1/n, the two functions

    f0(x) = phi(x) = int_0^x dt/(1 - t^n)            plastic loading strain from 0, in units of U_Y
                                                      (paper eq. ``gamma_(U)``)
    f1(x) = int_0^x t^(n+1)/(1 - t^n) dt              int_0^U U' h/(1 - h) dU' / U_Y^2, the integral of
                                                      the loss modulus (eq. ``G''integral``)

are both f(x) = int_0^x t^(alpha-1)/(1 - t^n) dt (alpha = 1 and alpha = n + 2).  With c = alpha b,
v = 1 - z and y = -log v:

    f = x^alpha sum_{k>=0} z^k/(alpha + n k)                       (z <= 1/2, every term positive)
    f = b [y - psi(c) - gamma_E - T(c, v)],  df/dy = b (1 - e^-y)^(c-1) > 0     (z >= 1/2)

(the logarithmic case of 2F1(1, c; 1 + c; z) at z -> 1, DLMF 15.8.10; T(c, v) =
int_0^v ((1-s)^(c-1) - 1)/s ds).  Evaluating those series at every node of a
quadrature is what made the general power law slow; here each function is held as

    A   z in [0, 1/2]:  f = x^alpha F(z), F a Chebyshev series in z (samples from the positive series);
    B1  y in [ln 2, Y1] (only when c > 1): Chebyshev pieces in y on [2^j ln 2, 2^(j+1) ln 2], each the
        exact integral of the Chebyshev series of the positive derivative b (1 - e^-y)^(c-1), chained from
        f(z = 1/2), so no term cancels;
    B2  y >= Y1:  f = b y + G(v), G a Chebyshev series in v on [0, e^-Y1], the integral of
        G'(v) = -b expm1((c - 1) log1p(-v))/v.  For c <= 1, G >= 0 and Y1 = ln 2; for c > 1,
        Y1 >= 2 (psi(c) + gamma_E), so |G| <= b y / 2 and the sum loses at most one bit.

The pieces keep every singularity (z = 1 at y = inf, the branch point z = 0 at y = 0)
at least one piece half-width away, so the series converge geometrically (ratio
<= 1/5.8); the degree is chosen by the decay of the coefficients to the target
precision (float64: 2^-53; mp at d digits: 10^-(d+2)).  The construction runs in
the caller's number context (float64 needs no mpmath) and is cached per (n, context).
``rel_error`` bounds the relative representation error (truncated coefficients).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from ..cache import memo
from ..chebyshev import chebyshev_points as _cheb_points, clenshaw, clenshaw_scalar, dct_coefficients as _coefficients
from ..errors import InvalidParameter, NoConvergence

__all__ = ["PowerStrain", "power_strain"]

_MAX_NODES = 1024
_LN2_F = math.log(2)  # region decisions are taken in float64
PIECE_DEGREE = 11  # the degree of the refitted float64 pieces (float_pieces)
_FEW = 8  # float64: up to this many points, Clenshaw runs point by point on Python floats


def _chebfit(f, ctx, tol, N0=None):
    """Chebyshev coefficients (a_0 full) of f on [-1, 1], N doubled until the last three are below tol * max.

    The pieces keep singularities at Bernstein parameter >= 5.8 (0.77 digits per coefficient), so the
    first N is the power of 2 above 1.3 digits/0.77."""
    if N0 is None:
        digits = -math.log10(tol)
        N0 = 16
        while N0 < 1.3 * digits / 0.77:
            N0 *= 2
    N = N0
    while True:
        t, table = _cheb_points(N, ctx)
        a = _coefficients(f(t), table, ctx)
        mag = np.abs(np.asarray(ctx.to_float(a), dtype=float))
        scale = float(mag.max()) if mag.size else 0.0
        if not math.isfinite(scale):
            raise NoConvergence("non-finite samples while building a Chebyshev representation")
        if scale == 0.0 or float(mag[-3:].max()) <= tol * scale:
            return a
        N *= 2
        if N > _MAX_NODES:
            raise NoConvergence(f"Chebyshev representation did not converge with {_MAX_NODES} points")


def _integrate(a, half_width, ctx):
    """Coefficients C (C_0 full) of an antiderivative of a_0/2 + sum a_k T_k(t), d/dt scaled by half_width."""
    N = len(a)
    zero = a[0] * 0
    ext = list(a) + [zero, zero]
    C = [zero]
    for k in range(1, N + 1):
        C.append(half_width * (ext[k - 1] - ext[k + 1]) / (2 * k))
    return C


def _trim(C, tol, ctx):
    """Drop trailing coefficients below tol * max.

    Returns (coefficients with C_0 halved, sum of |dropped|, sum of |kept|): the series changes by at
    most the dropped sum anywhere on [-1, 1], and rounding the kept ones moves it by ~eps * their sum."""
    mag = np.abs(np.asarray(ctx.to_float(ctx.array(C)), dtype=float))
    scale = float(mag.max()) if mag.size else 0.0
    keep = len(C)
    dropped = 0.0
    while keep > 2 and dropped + mag[keep - 1] <= tol * scale:
        dropped += mag[keep - 1]
        keep -= 1
    out = list(C[:keep])
    out[0] = out[0] / 2
    # rounding in Clenshaw's recurrence and of the argument t: ~eps sum (1 + k^2) |C_k|
    k = np.arange(keep)
    kept = float(((1.0 + k[1:] ** 2) * mag[1:keep]).sum()) + 0.5 * float(mag[0])
    return out, dropped, kept


class _Constants:
    """n, b = 1/n, ln 2 and the region boundary z = 1/2 (x_h = 2^-b, s_A = log(1 - x_h)) in one context."""

    def __init__(self, n, ctx):
        self.ctx = ctx
        if ctx.is_mp:  # n with guard bits: x^n moves by |log x| dn
            with ctx.mp.extraprec(24):
                self.n = ctx.convert(n)
        else:
            self.n = ctx.convert(n)
        self.b = 1 / self.n
        self.ln2 = ctx.log(ctx.convert(2))
        self.x_h = ctx.exp(-self.b * self.ln2)
        self.s_A = ctx.log(-ctx.expm1(-self.b * self.ln2))
        self.s_A_f = float(self.s_A)


#: precision limit of the tables (their tolerances 10^-(dps+2) and coefficient magnitudes are float64)
MAX_TABLE_DPS = 300


class PowerStrain:
    """f0 = phi and f1 (see the module docstring) for one exponent n in one number context.

    Build with :func:`power_strain` (cached).  Methods take arrays of the context
    in the variable s = log(1 - x) (s <= 0; s = 0 is U = 0, s -> -inf saturation),
    the variable of the oscillation quadrature.
    """

    def __init__(self, n, ctx):
        nf = float(n)
        if not (nf > 0 and math.isfinite(nf)):
            raise InvalidParameter(f"n={n!r} must be a positive finite exponent")
        # build in a context with 10 more digits (mp) so that the samples' rounding stays below the
        # target; float64 builds in float64 and accepts the rounding plateau (~ a few ulp)
        if ctx.is_mp:
            from ..context import mp as _mp

            if ctx.dps > MAX_TABLE_DPS:
                raise InvalidParameter(
                    f"dps={ctx.dps} must be <= {MAX_TABLE_DPS} for the power law with n={n} (n other than 1 "
                    "and 2: its Chebyshev tables compare magnitudes in float64, whose range ends at 1e-308)")
            self._bctx = _mp(ctx.dps + 10)
            self.tol = 10.0 ** -(ctx.dps + 2)
        else:
            self._bctx = ctx
            self.tol = 8 * 2.0 ** -53
        self.u = float(ctx.eps)  # the unit roundoff of the caller's context (evaluation)
        # largest growth of f across a y-piece: its relative accuracy at the left end is ~ growth * u for
        # float64; mp evaluates with the coefficients of the build precision (10 more digits), so 16
        self._growth = 16.0 if ctx.is_mp else 2.0
        self.u_coef = float(self._bctx.eps)  # rounding of the coefficients as they are evaluated
        self._build_consts = _Constants(n, self._bctx)
        self.ctx = ctx
        self._eval_consts = _Constants(n, ctx)
        for name in ("n", "b", "ln2", "x_h", "s_A", "s_A_f"):
            setattr(self, name, getattr(self._eval_consts, name))
        # each part (f0, f1) is built when first evaluated: the plastic strain of a leg needs f0 only
        self._parts = [None, None]
        self._bounds = [0.0, 0.0]

    @property
    def parts(self):
        """The representations of f0 and f1 (both built)."""
        return [self._part(0), self._part(1)]

    @property
    def rel_error(self):
        """Relative representation error of f0 and f1 (both built), Clenshaw's own rounding included."""
        self.parts
        return max(max(2 * b for b in self._bounds), 4 * float(self.ctx.eps))

    def _part(self, kind):
        part = self._parts[kind]
        if part is None:
            part = self._build(kind, self._build_consts)
            if self.ctx.is_mp:
                # the fixed-point tables keep the build precision; everything else is rounded to the
                # caller's context (the piece edges and v1 stay at the build precision: the fixed-point
                # tables were fitted on them)
                self._fix_part(part)
                ctx = self.ctx
                for key in ("A", "B2"):
                    part[key] = [ctx.convert(c) for c in part[key]]
                if part["B1"] is not None:
                    part["B1"] = [ctx.convert(col) for col in part["B1"]]
            else:
                # the same coefficients as Python floats, one row per series (per y-piece for B1)
                part["A_rows"] = [float(c) for c in part["A"]]
                part["B2_rows"] = [float(c) for c in part["B2"]]
                if part["B1"] is not None:
                    part["B1_rows"] = [[float(col[j]) for col in part["B1"]] for j in range(len(part["B1"][0]))]
            self._parts[kind] = part
        return part


    def float_pieces(self, kind, degree=PIECE_DEGREE):
        """float64: the series of ``kind`` (A, B2, each B1 piece) cut into ``M`` equal parts of their
        variable t and refitted at ``degree``, cached: for an array of points, one gather of
        coefficients and one short Clenshaw (a few numpy operations, whatever the region).

        Returns {"table": (degree + 1, pieces) array, "monomial": the same parts in powers of u, one row
        per part (the coefficients decay fast, so Horner loses nothing), "M": parts per series, "B2": first column of B2,
        "B1": first column of B1 (or None), "error": bound of |refit - series| relative to the largest
        |series| on each part}.  Each part interpolates the float64 series at ``K + 1`` Chebyshev points
        (K its degree: exact for a polynomial, up to rounding); M doubles (up to 256) until the first
        three dropped coefficients are at the rounding floor of the samples (2^-51 of the part's scale);
        every dropped coefficient (that floor included), plus the largest deviation of either form from the
        series at 4 (K + 1) further points, gives ``error`` (about 10 ulp; tested against mpmath).
        """
        key = (kind, degree)
        cache = self.__dict__.setdefault("_float_pieces", {})
        if key in cache:
            return cache[key]
        if self.ctx.is_mp:
            raise InvalidParameter("float_pieces is a float64 table")
        part = self._part(kind)
        series = [part["A_rows"], part["B2_rows"]] + (list(part["B1_rows"]) if part["B1"] is not None else [])
        M = 1
        while True:
            cols, monos, worst, tail = [], [], 0.0, 0.0
            for rows in series:
                for j in range(M):
                    c, mono, head, err = _refit(rows, -1 + 2 * j / M, -1 + 2 * (j + 1) / M, degree)
                    cols.append(c)
                    monos.append(mono)
                    worst, tail = max(worst, err), max(tail, head)
            if tail <= 2.0 ** -51 or M >= 256:  # the first dropped coefficients at the rounding floor
                break
            M *= 2
        out = {"table": np.array(cols).T.copy(), "monomial": np.array(monos), "M": M, "B2": M, "B1": 2 * M if len(series) > 2 else None,
               "error": worst}
        cache[key] = out
        return out

    # ------------------------------------------------------------------ construction
    def _series_F(self, K, z, alpha, first=0):
        """sum_{k>=first} z^(k-first)/(alpha + n k), 0 <= z <= 1/2 (positive terms), vectorised, in the context of K:
        F(z) for first = 0, H(z) = (F(z) - 1/alpha)/z for first = 1."""
        ctx = K.ctx
        total = 0 * z + 1 / (alpha + K.n * first)
        zk = 0 * z + 1
        eps = float(self.tol) * 0.01
        # a loop of its own, not ctx.series_sum: it stops at the representation's target (tol / 100, at
        # mp far above the build context's eps), not at the context's eps
        for k in range(first + 1, 100000):
            zk = zk * z
            term = zk / (alpha + K.n * k)
            total = total + term
            if np.all(np.asarray(ctx.fabs(term) <= eps * ctx.fabs(total), dtype=bool)):
                return total
        raise NoConvergence("power-law series did not converge")  # pragma: no cover

    def _build(self, kind, K):
        """The representation of f0 (kind 0) or f1 (kind 1) in the build context of K; records its bound."""
        ctx = K.ctx
        n, b = K.n, K.b
        alpha = 1 + 0 * n if kind == 0 else n + 2
        c = alpha * b
        tol = self.tol
        # A: F(z) = 1/alpha + z H(z), H on z = (t + 1)/4 (the leading term exact, so that f = x^alpha/alpha
        # to the rounding of x where z is small, as the series itself gives)
        aA = _chebfit(lambda t: self._series_F(K, (t + 1) / 4, alpha, first=1), ctx, tol)
        CA, dA, sA = _trim(list(aA), tol * 0.1, ctx)
        # F >= F(0) = 1/alpha: the relative bound of region A
        bound = (sA * (tol + self.u_coef) + dA) * float(alpha)
        half = ctx.convert(0.5)
        F_half = self._series_F(K, ctx.array([half]), alpha)[0]
        f_half = (K.x_h * F_half) if kind == 0 else (K.x_h * K.x_h * half * F_half)
        # B1 pieces in y (c > 1), chained from f(ln 2)
        cf = float(c)
        if cf > 1:
            psi = float(ctx.digamma(ctx.array([c]))[0]) + float(ctx.euler)
            Y1_need = max(2.0 * psi, 2 * _LN2_F)
        else:
            Y1_need = 0.0
        edges = [K.ln2]
        pieces = []
        f_left = f_half
        # octaves [2^j ln 2, 2^(j+1) ln 2] up to Y1, each halved until f grows by at most _growth across a
        # piece (f can grow by many decades near z = 1/2 when c is large: relative accuracy at the left end)
        todo = []
        y = K.ln2
        while float(y) < Y1_need:
            todo.append((y, 2 * y))
            y = 2 * y
        todo.reverse()
        while todo:
            y0, y1 = todo.pop()
            Ct, d, sk, f_right = self._piece(ctx, y0, y1, f_left, b, c)
            if float(f_right) > self._growth * float(f_left) and float(y1 - y0) > 1e-3 * float(y0):
                ym = (y0 + y1) / 2
                todo.append((ym, y1))
                todo.append((y0, ym))
                continue
            bound = max(bound, (sk * (tol + self.u_coef) + d) / float(f_left))  # f >= f_left on the piece
            pieces.append(Ct)
            f_left = f_right
            edges.append(y1)
        Y1 = edges[-1]
        v1 = ctx.exp(-Y1)
        # B2: G(v) on [0, v1], G(v1) = f(Y1) - b Y1
        hw = v1 / 2

        def gderiv(t):
            v = hw * (t + 1)
            return -b * ctx.expm1((c - 1) * ctx.log1p(-v)) / v

        a = _chebfit(gderiv, ctx, tol)
        C = _integrate(a, hw, ctx)
        G1 = f_left - b * Y1
        C[0] = 2 * (G1 - sum(C[1:]))
        CG, d, sk = _trim(C, tol * 0.1, ctx)
        # f is increasing, so f >= f(Y1) there; the sum b y + G (|G| <= b y / 2) adds two roundings
        bound = max(bound, (sk * (tol + self.u_coef) + d) / float(f_left) + 2 * self.u)
        self._bounds[kind] = bound
        y_edges = np.array([float(e) for e in edges])
        table = None
        if pieces:
            width = max(len(p) for p in pieces)
            zero = pieces[0][0] * 0
            table = [[(p[k] if k < len(p) else zero) for p in pieces] for k in range(width)]
            table = [ctx.array(col) for col in table]
        return {"alpha": alpha, "c": c, "A": CA, "edges": edges, "y_edges": y_edges, "B1": table,
                "Y1": Y1, "Y1_f": float(Y1), "v1": v1, "B2": CG}

    def _piece(self, ctx, y0, y1, f_left, b, c):
        """Chebyshev coefficients of f on [y0, y1] from f(y0) and the series of f' = b (1 - e^-y)^(c-1)."""
        mid, hw = (y0 + y1) / 2, (y1 - y0) / 2

        def deriv(t):
            y = mid + hw * t
            return b * ctx.exp((c - 1) * ctx.log1p(-ctx.exp(-y)))

        a = _chebfit(deriv, ctx, self.tol)
        C = _integrate(a, hw, ctx)
        # constant: F(-1) = f_left, with F(-1) = C_0/2 + sum_{k>=1} C_k (-1)^k
        alt = sum((C[k] if k % 2 == 0 else -C[k]) for k in range(1, len(C)))
        C[0] = 2 * (f_left - alt)
        Ct, d, sk = _trim(C, self.tol * 0.1, ctx)
        return Ct, d, sk, sum(Ct)

    # ------------------------------------------------------------------ evaluation
    def _fix_part(self, part):
        """mp: the coefficients of ``part`` as Python integers in fixed point (Clenshaw on integers is ~50x
        faster than on mpf numbers); each series (and each y-piece) scaled by a power of 2 of its own."""
        from mpmath.libmp import to_fixed

        m = self._bctx.mp
        P = m.prec + 40
        self._P = P

        def fix(values):
            mags = [abs(v) for v in values]
            big = max(mags) if mags else 0
            E = int(m.floor(m.log(big, 2))) + 1 if big else 0
            return [to_fixed(m.ldexp(v, -E)._mpf_, P) for v in values], E

        part["A_fix"] = fix(part["A"])
        part["B2_fix"] = fix(part["B2"])
        if part["B1"] is not None:
            npieces = len(part["B1"][0])
            cols = [[None] * npieces for _ in part["B1"]]
            Es = []
            for j in range(npieces):
                ints, E = fix([col[j] for col in part["B1"]])
                Es.append(E)
                for k, v in enumerate(ints):
                    cols[k][j] = v
            part["B1_fix"] = ([np.array(c, dtype=object) for c in cols], np.array(Es))
        self._to_fixed = np.frompyfunc(lambda v: to_fixed(v._mpf_, P), 1, 1)
        self._from_fixed = np.frompyfunc(lambda r, e: m.ldexp(m.mpf(r), int(e) - P), 2, 1)

    def _series(self, part, key, t, idx=None):
        """A Chebyshev series of ``part`` at t (``idx``: the y-piece of each point for the B1 table)."""
        ctx = self.ctx
        if not ctx.is_mp:  # float64 Clenshaw; mp: Clenshaw in fixed point on Python integers (below)
            if t.size <= _FEW:
                rows = part[key + "_rows"]
                if idx is None:
                    return np.array([clenshaw_scalar(rows, ti) for ti in t.tolist()])
                return np.array([clenshaw_scalar(rows[j], ti) for j, ti in zip(idx.tolist(), t.tolist())])
            coefs = part[key] if idx is None else [col[idx] for col in part[key]]
            return clenshaw(coefs, t)
        P = self._P
        if idx is None:
            ints, E = part[key + "_fix"]
            E = np.full(len(t), E)
        else:
            cols, Es = part["B1_fix"]
            ints = [col[idx] for col in cols]
            E = Es[idx]
        T = self._to_fixed(t)
        b1 = T * 0
        b2 = T * 0
        T2 = 2 * T
        for c in reversed(ints[1:]):
            b1, b2 = ((T2 * b1) >> P) + c - b2, b1
        r = ((T * b1) >> P) + ints[0] - b2
        return self._from_fixed(r, E)

    def evaluate(self, kind, s):
        """(f, w, z, v) at s: f = f0 (kind 0) or f1 (kind 1), w = e^s, z = x^n, v = 1 - z (arrays).

        Each transcendental function runs only on the points of the region that needs it.
        mp: 24 guard bits for z, v, y (so that x^n keeps every digit even when |log z| is large)."""
        ctx = self.ctx
        s = ctx.array(s)
        if ctx.is_mp:
            with ctx.mp.extraprec(24):
                f, w, z, v = self._evaluate(kind, s)
            return f, w, z, v  # they carry the guard bits; the caller's arithmetic rounds them
        with np.errstate(all="ignore"):
            return self._evaluate(kind, s)

    def evaluate_x(self, kind, x):
        """(f, w, z, v) as :meth:`evaluate`, at x = U/U_Y in [0, 1) itself (w = 1 - x, exact where x >= 1/2).

        The plastic strain of a loading branch starts from a state U, not from s: this entry spares the
        rounding of s = log(1 - x) and back."""
        ctx = self.ctx
        x = ctx.array(x)
        xf = np.asarray(ctx.to_float(x), dtype=float)
        with np.errstate(all="ignore"):
            sf = np.log1p(-xf)
        w = ctx.array(1 - x)
        if ctx.is_mp:
            with ctx.mp.extraprec(24):
                return self._evaluate_wx(kind, w, x, sf, xf < 0.5)
        with np.errstate(all="ignore"):
            return self._evaluate_wx(kind, w, x, sf, xf < 0.5)

    def _evaluate(self, kind, s):
        ctx = self.ctx
        sf = np.asarray(ctx.to_float(s), dtype=float)
        # w = e^s and x = 1 - w from one transcendental function: x = -expm1(s) near s = 0 (then w = 1 - x
        # has no cancellation), w = exp(s) below s = -1/2 (then x = 1 - w >= 0.39 has none); mp runs each
        # function on its region's points only (an mpf exp costs more than numpy's whole array)
        if ctx.is_mp:
            w = ctx.zeros_like(s)
            x = ctx.zeros_like(s)
            top = sf > -0.5
            if np.any(top):
                x[top] = -ctx.expm1(s[top])
                w[top] = 1 - x[top]
            deep = ~top
            if np.any(deep):
                w[deep] = ctx.exp(s[deep])
                x[deep] = 1 - w[deep]
        else:
            w = ctx.exp(s)
            x = -ctx.expm1(s)
        return self._evaluate_wx(kind, w, x, sf, sf > -_LN2_F)  # near: x < 1/2

    def _evaluate_wx(self, kind, w, x, sf, near):
        """(f, w, z, v) from w = 1 - x and x, with sf = log(1 - x) in float64 (the region of each point)."""
        ctx = self.ctx
        part = self._part(kind)
        n = self.n
        f = ctx.zeros_like(x)
        z = ctx.zeros_like(x)
        v = ctx.zeros_like(x)
        inA = sf >= self.s_A_f
        # region A: z = x^n by the power function where x < 1/2 (error ~ n/2 ulp: the rounding of x),
        # from log1p(-w) where x >= 1/2 (error ~ ulp of z even for large n)
        ia = inA & near
        if np.any(ia):
            z[ia] = ctx.power(x[ia], n)
        ib = inA & ~near
        if np.any(ib):
            z[ib] = ctx.exp(ctx.log1p(-w[ib]) * n)
        if np.any(inA):
            zA = z[inA]
            v[inA] = 1 - zA
            F = 1 / part["alpha"] + zA * self._series(part, "A", 4 * zA - 1)
            xA = x[inA]
            f[inA] = xA * F if kind == 0 else xA * xA * zA * F
        inB = ~inA
        if np.any(inB):
            nb = inB & near
            fb = inB & ~near
            logx = ctx.zeros_like(x)
            if np.any(nb):
                logx[nb] = ctx.log(x[nb])
            if np.any(fb):
                logx[fb] = ctx.log1p(-w[fb])
            vB = -ctx.expm1(logx[inB] * n)
            v[inB] = vB
            z[inB] = 1 - vB
            if ctx.is_mp:  # no underflow at mp: y = -log v throughout
                y = -ctx.log(vB)
            else:
                # where v underflows (s < -700) y = -s - log n (the O(w) rest is below eps)
                tiny = sf[inB] < -700.0
                y = np.where(tiny, -sf[inB] - math.log(float(n)), -np.log(np.where(tiny, 1.0, vB)))
            yf = np.asarray(ctx.to_float(y), dtype=float)
            res = ctx.zeros_like(y)
            b2 = yf >= part["Y1_f"]
            if np.any(b2):
                t = 2 * vB[b2] / part["v1"] - 1
                res[b2] = y[b2] * self.b + self._series(part, "B2", t)
            b1 = ~b2
            if np.any(b1):
                yy = y[b1]
                edges_f = part["y_edges"]
                idx = np.clip(np.searchsorted(edges_f, yf[b1], side="right") - 1, 0, len(edges_f) - 2)
                if ctx.is_mp:  # the piece edges at the build precision, as the fixed-point tables were fitted
                    e = np.array(part["edges"], dtype=object)
                    lo, hi = e[idx], e[idx + 1]
                else:
                    lo, hi = edges_f[idx], edges_f[idx + 1]
                t = (2 * yy - (lo + hi)) / (hi - lo)
                res[b1] = self._series(part, "B1", t, idx)
            f[inB] = res
        return f, w, z, v

    def f0(self, s):
        return self.evaluate(0, s)[0]

    def f1(self, s):
        return self.evaluate(1, s)[0]


@memo("power_strain", 32)
def _cached(n_key, ctx):
    return PowerStrain(n_key, ctx)


def power_strain(n, ctx):
    """The cached :class:`PowerStrain` of exponent n (a number or the exact string of a PowerLaw) in ``ctx``."""
    key = n if (isinstance(n, (str, Fraction)) and ctx.is_mp) else float(n)
    return _cached(key, ctx)


def _refit(rows, t0, t1, degree):
    """(coefficients at ``degree`` in u of the series ``rows`` on t = (t0 + t1)/2 + u (t1 - t0)/2, relative error)."""
    K = len(rows) - 1
    N = max(K, degree) + 1
    mid, half = (t0 + t1) / 2, (t1 - t0) / 2
    theta = (np.arange(N) + 0.5) * math.pi / N
    vals = np.array([clenshaw_scalar(rows, mid + half * math.cos(th)) for th in theta])
    # cos(k theta_i) = cos(pi m / (2N)), m = k (2i + 1) mod 4N: exact angles, then compensated sums
    ang = [math.cos(math.pi * m / (2 * N)) for m in range(4 * N)]
    vl = vals.tolist()
    c = np.array([2.0 / N * math.fsum(vl[i] * ang[(k * (2 * i + 1)) % (4 * N)] for i in range(N)) for k in range(N)])
    c[0] /= 2
    kept = c[:degree + 1]
    mono = np.zeros(degree + 1)
    conv = np.polynomial.chebyshev.cheb2poly(kept)
    mono[:len(conv)] = conv
    dropped = float(np.abs(c[degree + 1:]).sum())
    dev = 0.0
    for u in np.cos((np.arange(4 * N) + 0.25) * math.pi / (4 * N)).tolist():
        exact = clenshaw_scalar(rows, mid + half * u)
        acc = 0.0
        for a in mono[::-1].tolist():
            acc = acc * u + a
        dev = max(dev, abs(clenshaw_scalar(kept.tolist(), u) - exact), abs(acc - exact))
    scale = float(np.abs(vals).max()) or 1.0
    return kept, mono, float(np.abs(c[degree + 1:degree + 4]).sum()) / scale, (dropped + dev) / scale
