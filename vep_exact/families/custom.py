"""User-supplied yield functions: ``CustomYield("Min(1, (Abs(U)/0.3)**2)")``.

A yield function h(U) (paper eq. ``def_h``) given as TEXT or as a sympy
expression in one symbol.  Text is parsed *without eval* (:mod:`vep_exact.formula`):
Python's ``ast`` parses it and a whitelist walker builds the sympy expression
node by node:

* the symbol ``U``; numbers (decimal literals are read exactly as rationals);
  the constants ``pi`` and ``E``;
* the operators ``+ - * / **`` and unary ``-``/``+``;
* calls of ``Abs, Min, Max, exp, log, sqrt, sin, cos, tan, tanh, atan, erf,
  Heaviside, Piecewise``; comparisons ``< <= > >=`` and ``&``/``and``/``or`` only
  inside the conditions of ``Piecewise((value, condition), ...)``;

anything else (attribute access, dunder names, lambda, subscripts, strings,
calls of other names, keyword arguments, input longer than 500 characters,
numbers too large to represent) raises :class:`InvalidParameter` naming the
problem.

Validation (numerical, on a dense grid, thresholds refined by bisection at
high precision): h must be even, h(0) = 0, values in [0, 1] and
non-decreasing for 0 <= U <= U_Y, reach 1 at some U_Y <= 1e6, and beyond U_Y
either stay 1 (``clipped``) or exceed 1 (a state above U_Y relaxes back).
The plasticity yield U_y (largest U with h = 0) and the saturation yield U_Y
(smallest U with h = 1) are found by bisection at the working precision of
each context (cached per precision).  When h touches 1 tangentially
(h'(U_Y) = 0) the bisection on "h(U) >= 1" locates U_Y only to about the
square root of the working precision; the bisection therefore runs at twice
the digits of the context.

Numerics: h is compiled once at construction to numpy (float64) and to
Python code whose ``mpmath.*`` names are bound to a *private* mpmath context
(:func:`vep_exact.formula.compile_formula`); construction imports sympy,
numeric calls afterwards do not (this module does not import it).  The plastic strain
eps(v0 -> v1) = int dU/(1 - h) (eq. ``gamma_(U)``) is computed by mpmath
quadrature in the variable s = -log|U_Y - U|, in which the integrand
|U_Y - U|/|1 - h| stays bounded when h'(U_Y) is finite (the logarithmic
divergence of the strain at U_Y becomes a linear growth in s), split at the
kinks of h.  The loading branch U(v0, delta) is found by a bracketed Newton
iteration on log G(s) = log delta, G(s) the strain from v0; U reaches U_Y
at a finite strain when h'(U_Y) is infinite, which the bracket detects.
The float64 path tabulates the plastic branch once (Chebyshev panels of
w/(1 - h) in s = log((U_Y - U)/(U_Y - U_y)), evaluated in mp without
cancellation in 1 - h: :mod:`vep_exact.families.custom_table`); its loading
branch below U_Y, loading strain and moduli are then Clenshaw sums, exact in
w = U_Y - U at any depth of saturation.  A state above U_Y (h > 1 there) goes
through the mp path at 20 digits, rounded.  An h that jumps from 0 to 1 (U_y =
U_Y) is ``abrupt``: the closed forms of :class:`Heaviside`.
"""

from __future__ import annotations

import math

import numpy as np

from ..context import FLOAT64, mp as _mp_context
from ..errors import InvalidParameter, NoConvergence
from .base import YieldFunction

from ..formula import ALLOWED_FUNCTIONS, MAX_FORMULA_LENGTH, parse_formula  # noqa: F401 (re-exported)

__all__ = ["CustomYield", "MAX_CUSTOM_DPS", "parse_formula", "MAX_FORMULA_LENGTH", "ALLOWED_FUNCTIONS"]

_GRID_MAX = 1e6
#: the smallest saturation yield U_Y of a user formula: a float64 U_Y (and U_Y^2) stays a normal number
_SCALE_MIN = 1e-150
#: the most digits a custom yield function computes (it works at up to 4 dps + 50 digits inside)
MAX_CUSTOM_DPS = 1000
_FLOAT_PATH_DPS = 20
_VALIDATION_DPS = 30


class CustomYield(YieldFunction):
    """A user yield function h(U), validated; same interface as the built-ins.

    Parameters
    ----------
    formula : str or sympy expression
        h as text in U (see the module docstring for what is allowed) or a
        sympy expression in one symbol.

    Attributes
    ----------
    kind : "custom"
    formula : the text (``str(sympy_h)`` for an expression)
    sympy_h : the sympy expression (in a real symbol ``U``)
    U_Y, U_y : saturation and plasticity yields as 30-digit strings
    clipped : True when h = 1 above U_Y, False when h > 1 there

    Examples
    --------
    >>> yf = CustomYield("Piecewise((0, Abs(U) <= 0.2), ((Abs(U) - 0.2)/0.5, True))")
    >>> yf.U_y, yf.U_Y, yf.clipped
    (0.2, 0.7, False)
    >>> CustomYield("0.5 + U**2")
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: custom yield function: h(0) = 0.5 but must be 0
    """

    kind = "custom"
    parameters = ("formula",)
    closed_form_inverse = False

    def __init__(self, formula):
        from ..formula import compile_formula

        compiled = compile_formula(formula)
        self.formula = compiled.text
        self.sympy_h = compiled.expr
        self._np = compiled.numpy_h
        self._bind = compiled.mp_h
        self._switches = compiled.switches
        self._fns = {}
        self._thr = {}
        self._kinks = {}
        self._validate()

    # ---------------------------------------------------------- compiled h
    def _fn(self, m):
        key = id(m)
        got = self._fns.get(key)
        if got is None or got[0] is not m:
            raw = self._bind(m, guard=True)
            mpf = m.mpf
            got = (m, lambda x: mpf(raw(x)))
            self._fns[key] = got
        return got[1]

    def _ctx(self, dps):
        return _mp_context(max(int(dps), 15)).mp

    def h(self, U, ctx=FLOAT64):
        """h(U) (the user's formula), vectorised; float64 through numpy, mp through mpmath."""
        if not ctx.is_mp:  # two compiled forms of h: numpy (vectorised) and mpmath (point by point)
            x = np.asarray(ctx.array(U), dtype=float)
            with np.errstate(all="ignore"):
                out = np.asarray(self._np(x), dtype=float)
            out = np.broadcast_to(out, x.shape).copy()
            return out[()] if out.ndim == 0 else out
        f = self._fn(ctx.mp)
        arr = ctx.array(U)
        out = np.frompyfunc(f, 1, 1)(arr)
        return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out

    # ---------------------------------------------------------- validation
    def _fail(self, msg):
        return InvalidParameter(f"custom yield function: {msg}")

    def _validate(self):
        m = self._ctx(_VALIDATION_DPS)
        f = self._fn(m)
        tol = m.mpf(10) ** -(_VALIDATION_DPS - 8)

        def ev(x):
            try:
                v = f(m.mpf(x))
            except (ZeroDivisionError, ValueError, TypeError, OverflowError) as exc:
                raise self._fail(f"h cannot be evaluated at U = {m.nstr(m.mpf(x), 8)} ({exc})") from None
            if not isinstance(v, m.mpf) or not m.isfinite(v):
                raise self._fail(f"h(U) = {v} at U = {m.nstr(m.mpf(x), 8)} is not a finite real number")
            return v

        h0 = ev(0)
        if abs(h0) > tol:
            raise self._fail(f"h(0) = {m.nstr(h0, 8)} but must be 0")
        # coarse logarithmic scan for the first U with h >= 1
        grid = [0.0] + list(np.logspace(-6, math.log10(_GRID_MAX), 1201))
        prev = 0.0
        hit = None
        prev_v = h0
        for x in grid[1:]:
            v = ev(x)
            if v < prev_v - tol:
                raise self._fail(f"h decreases between U={prev:.6g} and U={x:.6g} (from {m.nstr(prev_v, 6)} "
                                 f"to {m.nstr(v, 6)}): h must be non-decreasing for U > 0")
            if v >= 1:
                hit = x
                break
            prev, prev_v = x, v
        if hit is None:
            raise self._fail(f"h never reaches 1 for 0 <= U <= {_GRID_MAX:g} "
                             f"({'1 - ' if v > 0.5 else ''}h({_GRID_MAX:g}) = {m.nstr(1 - v if v > 0.5 else v, 3)})")
        if prev == 0.0:
            # h reaches 1 below the grid's first point: the model is scale-free (it depends on U/U_Y only),
            # so look for the decade of U_Y downwards, to the smallest normal float64 scale
            lo = hit
            while f(m.mpf(lo)) >= 1:
                hit, lo = lo, lo / 1024
                if lo < _SCALE_MIN:
                    raise self._fail(f"h reaches 1 below U = {_SCALE_MIN:g} (h({hit:.3g}) = 1): "
                                     f"the saturation yield U_Y must be >= {_SCALE_MIN:g}")
            prev = lo
        self._UY_bracket = (prev, hit)
        m2 = self._ctx(2 * _VALIDATION_DPS)   # twice the digits: U_Y to full precision when h'(U_Y) = 0
        UY = m.mpf(self._bisect_UY(m2, prev, hit, self._fn(m2)))
        UYf = float(UY)
        # dense check on [0, U_Y]: values in [0, 1], non-decreasing, even
        N = 2000
        xs = [UY * k / N for k in range(N + 1)]
        vals = [ev(x) for x in xs]
        for k, (x, v) in enumerate(zip(xs, vals)):
            if v < -tol:
                raise self._fail(f"h({m.nstr(x, 6)}) = {m.nstr(v, 6)} < 0: h must be in [0, 1]")
            if k and v < vals[k - 1] - tol:
                raise self._fail(f"h decreases between U={m.nstr(xs[k - 1], 6)} and U={m.nstr(x, 6)} "
                                 f"(from {m.nstr(vals[k - 1], 6)} to {m.nstr(v, 6)}): "
                                 "h must be non-decreasing for U > 0")
        for x, v in zip(xs[::20] + [UY * 3 / 2, 3 * UY], vals[::20] + [ev(UY * 3 / 2), ev(3 * UY)]):
            w = ev(-x)
            if abs(w - v) > tol * (1 + abs(v)):
                raise self._fail(f"h is not even: h({m.nstr(-x, 6)}) = {m.nstr(w, 6)} but "
                                 f"h({m.nstr(x, 6)}) = {m.nstr(v, 6)}")
        # beyond U_Y: stays 1 (clipped) or exceeds 1
        above = [UY * (1 + 9 * (k / 400) ** 2) for k in range(1, 401)]
        av = [ev(x) for x in above]
        for x, v in zip(above, av):
            if v < 1 - tol:
                raise self._fail(f"h({m.nstr(x, 6)}) = {m.nstr(v, 6)} < 1 beyond the saturation yield "
                                 f"U_Y = {m.nstr(UY, 10)}: clip it, e.g. Min(1, ...)")
        ones = [abs(v - 1) <= tol for v in av]
        if all(ones):
            self.clipped = True
        elif not any(ones):
            self.clipped = False
        else:
            raise self._fail(f"h must either stay 1 or exceed 1 above U_Y = {m.nstr(UY, 10)} (it does both)")
        # plasticity yield: the zeros of a non-decreasing h >= 0 form [0, U_y]
        last0 = 0
        for k, v in enumerate(vals):
            if v == 0:
                last0 = k
            else:
                break
        self._Uy_bracket = (float(xs[last0]), float(xs[last0 + 1]))
        Uy = self._bisect_Uy(m, m.mpf(xs[last0]), m.mpf(xs[last0 + 1]), f)
        if UY - Uy <= UY * m.mpf(10) ** -25:
            # h rises from 0 to 1 within 1e-25 U_Y: a jump (Heaviside, eq. ``eq:hHeaviside``) when the two
            # thresholds still coincide at the most digits the family computes, else a steep but continuous h
            mm = self._ctx(MAX_CUSTOM_DPS + 10)
            fm = self._fn(mm)
            UYm = self._bisect_UY(mm, UY * (1 - m.mpf(10) ** -20), UY * (1 + m.mpf(10) ** -20), fm)
            Uym = self._bisect_Uy(mm, mm.mpf(Uy) * (1 - mm.mpf(10) ** -20), UYm, fm) if Uy > 0 else mm.zero
            # a jump, or a rise narrower than float64 resolves: the closed forms of the jump, exact to the
            # relative width of the rise (an mp context asking more digits is refused, :meth:`_check_jump`)
            self.abrupt = True
            self._jump_width = float((UYm - Uym) / UYm)
        if self.abrupt:
            Uy = UY
        self.U_Y = float(UY)
        self.U_y = float(Uy)
        self._UYf = UYf

    def _bisect_UY(self, m, lo, hi, f):
        """Smallest U with h(U) >= 1 in [lo, hi] (h(lo) < 1 <= h(hi)), at the precision of m."""
        # a bisection on the predicate h >= 1, not ctx.findroot: h - 1 need not change sign (a clipped h
        # touches 1 and stays there), so there is no root of a continuous function to find
        lo, hi = m.mpf(lo), m.mpf(hi)
        for _ in range(int(m.prec) + 60):
            mid = (lo + hi) / 2
            if mid == lo or mid == hi:
                break
            if f(mid) >= 1:
                hi = mid
            else:
                lo = mid
        return hi

    def _bisect_Uy(self, m, lo, hi, f):
        """Largest U with h(U) = 0 in [lo, hi] (h(lo) = 0 < h(hi))."""
        if lo == 0 and f(hi) > 0 and f(hi / 2 ** 40) > 0:
            # h > 0 right above 0 at every scale we probe: U_y = 0 (checked down to 2^-40 of the grid step)
            return m.zero
        # a bisection on the predicate h == 0 (h >= 0 has no sign change at U_y): not ctx.findroot
        for _ in range(int(m.prec) + 60):
            mid = (lo + hi) / 2
            if mid == lo or mid == hi:
                break
            if f(mid) == 0:
                lo = mid
            else:
                hi = mid
        return lo

    # ---------------------------------------------------------- thresholds per precision
    def _thresholds(self, m):
        """(U_y, U_Y) at the precision of the private context m (cached)."""
        key = m.prec
        got = self._thr.get(key)
        if got is None:
            wm = self._ctx(2 * m.dps + 10)
            f = self._fn(wm)
            UY = self._bisect_UY(wm, *self._UY_bracket, f)
            Uy = self._bisect_Uy(wm, wm.mpf(self._Uy_bracket[0]), wm.mpf(self._Uy_bracket[1]), f) \
                if self.U_y != 0 else wm.zero
            got = (m.mpf(UY) if self.abrupt else m.mpf(Uy), m.mpf(UY))
            self._thr[key] = got
        return got

    def U_Y_in(self, ctx):
        if not ctx.is_mp:  # float64: the threshold found at construction; mp: refined to the precision
            return float(self.U_Y)
        self._work(ctx)    # more digits than the family computes: refused before any threshold is refined
        return self._thresholds(ctx.mp)[1]

    def U_y_in(self, ctx):
        if not ctx.is_mp:  # as U_Y_in
            return float(self.U_y)
        self._work(ctx)
        return self._thresholds(ctx.mp)[0]

    # ---------------------------------------------------------- oscillating shear
    _jump_width = 0.0

    def dps_limit(self):
        """The most digits the family computes at (:func:`vep_exact.precision.working_context` adds no guard
        digits past it): a rise narrower than float64 resolves is a jump exact to its relative width d
        (the largest L with 10^-L >= d, :meth:`_check_jump`); else :data:`MAX_CUSTOM_DPS`."""
        d = self._jump_width
        if not d > 0:
            return MAX_CUSTOM_DPS
        L = max(1, int(-math.log10(d)))
        while 10.0 ** -L < d and L > 1:
            L -= 1
        while not 10.0 ** -(L + 1) < d:
            L += 1
        return min(L, MAX_CUSTOM_DPS)

    def _check_jump(self, ctx):
        """An h rising from 0 to 1 within a relative width d > 0 is a jump to d: refuse more digits than that."""
        d = self._jump_width
        if d > 0 and ctx.is_mp and 10.0 ** -ctx.dps < d:
            raise InvalidParameter(
                f"custom yield function {self.formula!r} rises from 0 to 1 within (U_Y - U_y)/U_Y = {d:.3g}: "
                f"computed as a jump, exact to {-math.log10(d):.0f} digits; dps={ctx.dps} asks more")

    def abrupt_cycle(self, gamma, ctx):
        """(U_m, Lp_m) of an h that jumps from 0 to 1 at U_Y: those of :class:`Heaviside` (eq. (C))."""
        from .heaviside import Heaviside

        self._check_jump(ctx)
        return Heaviside.abrupt_cycle(self, gamma, ctx)

    def abrupt_moduli(self, gamma, ctx):
        """The moduli of an h that jumps from 0 to 1 at U_Y: those of :class:`Heaviside` (eq. ``G''integral``)."""
        from .heaviside import Heaviside

        self._check_jump(ctx)
        return Heaviside.abrupt_moduli(self, gamma, ctx)

    def large_amplitude_closed_form(self, ctx):
        """An h that jumps from 0 to 1 has the coefficients of :class:`Heaviside`; else None (integrated)."""
        if self.abrupt:
            from .heaviside import Heaviside

            return Heaviside.large_amplitude_closed_form(self, ctx)
        return None

    def _table(self):
        """The float64 tables of the plastic branch (:class:`~vep_exact.families.custom_table.CustomTable`),
        built on first use."""
        if getattr(self, "_tab", None) is None:
            from .custom_table import CustomTable

            self._tab = CustomTable(self)
        return self._tab

    def moduli_parametrisation(self, ctx):
        """float64: the tabulated branch (``CustomParametrisation`` of :mod:`vep_exact.families.custom_table`,
        w = U_Y - U exact to any depth of saturation); mp: the generic route through the quadratures."""
        if ctx.is_mp:
            return super().moduli_parametrisation(ctx)
        from .custom_table import CustomParametrisation

        return CustomParametrisation(self, ctx, self._table())

    def _kink_brackets(self):
        """Float brackets [a, b] of the zeros of the switch expressions in (0, 10 U_Y), found once."""
        if getattr(self, "_kbr", None) is not None:
            return self._kbr
        m = self._ctx(_VALIDATION_DPS)
        out = []
        UY = float(self.U_Y)
        xs = [float(x) for x in np.linspace(0, 10 * UY, 2001)[1:]]
        for i, bind in enumerate(self._switches):
            g = bind(m)
            try:
                vals = [g(m.mpf(x)) for x in xs]
            except (ZeroDivisionError, ValueError, TypeError):  # pragma: no cover - validated h
                continue
            for k in range(len(xs) - 1):
                a, b = vals[k], vals[k + 1]
                if a == 0:
                    out.append((i, xs[k], xs[k]))
                elif (a < 0) != (b < 0) and b != 0:
                    out.append((i, xs[k], xs[k + 1]))
        self._kbr = out
        return out

    def _kink_points(self, m):
        """Zeros of the switch expressions (kinks of h) in (0, 10 U_Y), at the precision of m (cached)."""
        key = m.prec
        got = self._kinks.get(key)
        if got is not None:
            return got
        pts = []
        for i, a, b in self._kink_brackets():
            lo, hi = m.mpf(a), m.mpf(b)
            if lo == hi:
                pts.append(lo)
                continue
            g = np.frompyfunc(self._switches[i](m), 1, 1)
            ctx = _mp_context(m.dps)
            # a sign change of the switch expression: bisection (no derivative) in the bracket
            root = ctx.findroot(g, lo, hi, increasing=bool(g(lo) < 0), maxiter=int(m.prec) + 60,
                                what=f"kink of the custom yield function {self.formula!r}")
            pts.append(m.mpf(root[()]))
        got = sorted(set(pts))
        self._kinks[key] = got
        return got

    # ---------------------------------------------------------- plastic branch
    def _work(self, ctx):
        """(private mpmath context for the computation, output converter)."""
        if ctx.is_mp:  # 10 guard digits over the context's; float64: 20 digits, rounded once at the end
            if ctx.dps > MAX_CUSTOM_DPS:
                raise InvalidParameter(f"dps={ctx.dps}: a custom yield function computes at most "
                                       f"{MAX_CUSTOM_DPS} digits (its quadratures and thresholds work at up "
                                       "to four times the digits asked)")
            return self._ctx(ctx.dps + 10), ctx.mp.mpf
        return self._ctx(_FLOAT_PATH_DPS), float

    def _setup(self, wm, v0):
        """Variables of the s-substitution for a start state v0 (mpf of wm)."""
        _, UY = self._thresholds(wm)
        above = v0 > UY
        sign = 1 if above else -1          # U = U_Y + sign * exp(-s)
        return UY, above, sign

    def _g(self, wm, UY, sign):
        """Integrand of the strain in s: |U_Y - U| / |1 - h(U)| at U = U_Y + sign e^-s (positive)."""
        f = self._fn(wm)

        def g(sv):
            w = wm.exp(-sv)
            one_minus = 1 - f(UY + sign * w)
            return w / abs(one_minus) if one_minus != 0 else wm.inf
        return g

    def _s_breaks(self, wm, UY, sign, s_lo, s_hi):
        pts = []
        for k in self._kink_points(wm):
            d = (k - UY) * sign
            if d > 0:
                sk = -wm.log(d)
                if s_lo < sk < s_hi:
                    pts.append(sk)
        return sorted(pts)

    def _G(self, wm, g, UY, sign, a, b):
        """int_a^b g(s) ds, split at the kinks."""
        if b <= a:
            return wm.zero
        pts = [a] + self._s_breaks(wm, UY, sign, a, b) + [b]
        # scale-free (the model depends on U/U_Y only): g/U_Y in t = s + log U_Y (w = U_Y e^-t) is of order 1
        # at every U_Y; mpmath's quad stops on an absolute error, so an integrand of order U_Y = 1e-100 was
        # accepted after its first level (U off in the 14th digit, a float64 leg of the wrong sign)
        shift = -wm.log(UY)
        return UY * wm.quad(lambda t: g(t + shift) / UY, [p - shift for p in pts])

    def _strain_one(self, v0, v1, wm):
        UY = self._thresholds(wm)[1]
        if v1 == v0:
            return wm.zero
        if v0 < UY:
            if v1 >= UY:
                return wm.inf
            if v1 < v0:
                raise InvalidParameter("loading_strain needs u0 <= u1 below U_Y")
            sign = -1
        else:
            if self.clipped:
                return wm.zero if v1 <= v0 else wm.inf
            if v1 > v0 or v1 < UY:
                raise InvalidParameter("above U_Y a loading branch decreases towards U_Y: need U_Y <= u1 <= u0")
            if v1 == UY:
                return wm.inf
            sign = 1
        s0 = -wm.log(abs(v0 - UY))
        s1 = -wm.log(abs(v1 - UY))
        # extra digits for the cancellation in 1 - h near U_Y
        # (s counts from -log U_Y: the model is scale-free, only w/U_Y = e^-s/U_Y costs digits)
        extra = int((max(float(s0), float(s1)) + math.log(float(UY))) / math.log(10)) + 5
        hm = self._ctx(wm.dps + max(extra, 0))
        UYh = self._thresholds(hm)[1]
        g = self._g(hm, UYh, sign)
        return wm.mpf(self._G(hm, g, UYh, sign, hm.mpf(s0), hm.mpf(s1)))

    def _below_saturation(self, v0, ctx):
        """float64 entries with U_y <= v0 < U_Y, which the table computes (mask), or None."""
        if ctx.is_mp or self.abrupt:
            return None
        v = np.asarray(v0, dtype=float)
        return (v >= float(self.U_y)) & (v < float(self.U_Y))

    def _s_of_U(self, v, tab):
        with np.errstate(divide="ignore"):
            return np.log((float(self.U_Y) - v) / tab.a)

    def plastic_strain(self, v0, v1, ctx):
        wm, out = self._work(ctx)
        v0a = np.asarray(v0, dtype=object)
        v1a = np.asarray(v1, dtype=object)
        v0a, v1a = np.broadcast_arrays(v0a, v1a)
        res = np.empty(v0a.shape, dtype=object)
        UYf = float(self.U_Y)
        fast = self._below_saturation(v0a, ctx)
        if fast is not None:
            f0, f1 = v0a.astype(float), v1a.astype(float)
            fast = fast & (f1 >= f0)
            if np.any(fast):
                tab = self._table()
                with np.errstate(invalid="ignore"):
                    s1 = self._s_of_U(np.minimum(f1, UYf), tab)
                L = np.where(f1 >= UYf, np.inf, tab.Lp(np.where(f1 >= UYf, 0.0, s1)) - tab.Lp(self._s_of_U(f0, tab)))
                res[fast] = np.maximum(L[fast], 0.0)
        for idx in np.ndindex(v0a.shape):
            if fast is not None and fast[idx]:
                continue
            # float64 compares with the float U_Y (the threshold it reports), mp with the refined one
            if not ctx.is_mp and float(v0a[idx]) < UYf <= float(v1a[idx]):
                res[idx] = math.inf   # float64: U_Y compared as the float it rounds to, like the built-ins
                continue
            res[idx] = out(self._strain_one(wm.mpf(v0a[idx]), wm.mpf(v1a[idx]), wm))
        if not ctx.is_mp:  # the float64 path ran at 20 digits: back to a float array
            res = res.astype(float)
        return res[()] if res.ndim == 0 else res

    def _plastic_one(self, v0, d, wm, target_dps):
        UY = self._thresholds(wm)[1]
        if d == 0 or v0 == UY:
            return v0
        if v0 > UY and self.clipped:
            return v0
        sign = 1 if v0 > UY else -1
        s0 = -wm.log(abs(v0 - UY))
        # beyond s_max, U = U_Y to the target precision
        s_max = max(s0, -wm.log(UY)) + math.log(10) * (target_dps + 5)
        extra = int((float(s_max) + math.log(float(UY))) / math.log(10)) + 5   # as in _strain_one
        hm = self._ctx(wm.dps + extra)
        UYh = self._thresholds(hm)[1]
        g = self._g(hm, UYh, sign)
        s0h, smax = hm.mpf(s0), hm.mpf(s_max)
        dh = hm.mpf(d)
        Gmax = self._G(hm, g, UYh, sign, s0h, smax)
        if Gmax <= dh:
            return wm.mpf(UYh)   # saturated (to the precision asked), possibly at a finite strain
        lo, Glo = s0h, hm.zero
        hi, Ghi = smax, Gmax
        # first guess: elastic-like step dU = d (1 - h(v0)) in s
        g0 = g(s0h)
        s = s0h + dh / g0 if g0 not in (0, hm.inf) else (s0h + smax) / 2
        if not lo < s < hi:
            s = (lo + hi) / 2
        tol = hm.mpf(10) ** -(target_dps + 3)
        # Newton on log G(s) = log d kept by hand, not ctx.findroot: each residual G(s) is an integral
        # taken from the nearer end of the current bracket (findroot does not expose its bracket), and
        # the stopping rule is on U = U_Y + sign e^-s, not on s
        for _ in range(200):
            # G(s) from the nearest bracket end
            Gs = Glo + self._G(hm, g, UYh, sign, lo, s) if s - lo <= hi - s else Ghi - self._G(hm, g, UYh, sign, s, hi)
            if Gs < dh:
                lo, Glo = s, Gs
            else:
                hi, Ghi = s, Gs
            gs = g(s)
            # Newton on log G(s) = log d
            if Gs > 0 and gs not in (0, hm.inf):
                step = (hm.log(dh) - hm.log(Gs)) * Gs / gs
                # accuracy in U: |dU| = e^-s |ds|
                if hm.exp(-s) * abs(step) <= tol * abs(UYh):
                    s = s + step
                    break
                s_new = s + step
            else:
                s_new = (lo + hi) / 2
            if not lo < s_new < hi:
                s_new = (lo + hi) / 2
            if hi - lo <= tol * (1 + abs(s)):
                s = s_new
                break
            s = s_new
        else:
            raise NoConvergence(f"custom yield function {self.formula!r}: loading branch did not converge")
        return wm.mpf(UYh + sign * hm.exp(-s))

    def plastic_branch(self, v0, delta, ctx):
        wm, out = self._work(ctx)
        target = ctx.dps if ctx.is_mp else 17  # digits asked of U: the context's, or a float's 17
        v0a, da = np.broadcast_arrays(np.asarray(v0, dtype=object), np.asarray(delta, dtype=object))
        res = np.empty(v0a.shape, dtype=object)
        fast = self._below_saturation(v0a, ctx)
        if fast is not None and np.any(fast):
            # float64: the strain from U_y to v0 plus delta, inverted on the table
            tab = self._table()
            f0, d = v0a.astype(float)[fast], da.astype(float)[fast]
            s = tab.s_of(tab.Lp(self._s_of_U(f0, tab)) + d)
            U = float(self.U_y) - tab.a * np.expm1(s)
            res[fast] = np.where(d > 0, np.minimum(U, float(self.U_Y)), f0)
        for idx in np.ndindex(v0a.shape):
            if fast is not None and fast[idx]:
                continue
            res[idx] = out(self._plastic_one(wm.mpf(v0a[idx]), wm.mpf(da[idx]), wm, target))
        if not ctx.is_mp:  # as in plastic_strain
            res = res.astype(float)
        return res[()] if res.ndim == 0 else res

    # ---------------------------------------------------------- value semantics
    def __repr__(self):
        return f"CustomYield({self.formula!r})"

    def __eq__(self, other):
        return isinstance(other, CustomYield) and other.sympy_h == self.sympy_h

    def __hash__(self):
        return hash(("custom", str(self.sympy_h)))

    def describe(self) -> str:
        return f"custom h(U) = {self.formula} (U_y = {self.U_y:.6g}, U_Y = {self.U_Y:.6g})"
