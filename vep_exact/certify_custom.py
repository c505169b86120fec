"""Certified enclosures of the moduli for a user yield function (:class:`~vep_exact.families.CustomYield`).

The part of :mod:`vep_exact.certify` for h(U) given as a formula (paper eq. ``def_h``).  The formula's sympy
expression is walked once into a function of an Arb ball (:func:`compile_h`): ``Add, Mul, Pow`` (integer
and rational exponents, real powers b^e = exp(e log b)), ``exp, log, sqrt, sin, cos, tan, tanh, atan,
erf``, ``pi, E`` and exact rationals; on U >= 0 the symbol is positive, so ``Abs(U)`` is U.  The
switches ``Min, Max, Piecewise, Heaviside, Abs`` are resolved to the branch that holds just above U = 0,
and each choice leaves a condition c(U) >= 0 (``Min(1, f) -> f``: 1 - f >= 0; ``Piecewise((f, U < c), ...)``:
c - U > 0) that is proven on the whole interval [0, U_m] before any number is returned (:func:`_prove`):
c on a ball of U, or its mean-value form c(b) + c'(B) (B - b) with c' = dc/dU from sympy, on panels
bisected until every one is proven.  A formula whose branch changes below U_m (a kink inside the
plastic range) is refused, and so is one with a function or a number that has no exact Arb counterpart
(a float in a sympy expression; a formula text has its decimals read exactly already), an h that jumps
(``abrupt``: certify :class:`~vep_exact.families.Heaviside` instead), an h > 1 above U_Y (not clipped) and an
h with a plasticity yield U_y > 0.

The states are written in s = log((P - U)/P), U = -P expm1(s), with P a dyadic number at U_Y (from the
family's bisection at the working precision: a parametrisation only, its exactness is not needed, every
number below is proven for the exact h).  With lambda(s) = P e^s/(1 - h(U(s))) (>0, bounded where
h'(U_Y) is finite), the loading strain is Lp(s) = int_s^0 lambda (eq. ``gamma_(U)``), and:

* s_m, the root of F(s) = U(s) + Lp(s) - 2 gamma (eq. (C)), F' = -P e^s - lambda < 0: bisection on the
  sign of F, Newton on midpoints, then an interval Newton step m - F(m)/F'(X) contained in X proves a
  unique root in X; each F(m) is Arb's rigorous ``acb.integral`` of lambda.  A finite enclosure of that
  integral proves 1 - h != 0 on the path, hence 1 - h > 0 on [0, U_m] (h(0) = 0), hence F increasing in U
  and the root the only one;
* U(eps) along the loading from rest: the root of Lp(s) = eps the same way (F' = -lambda);
* the plastic part of G' (eq. ``G'integral``), int_0^{U_m} sqrt(D (2 gamma - D)) dU, D = Lp_m - Lp(U), in
  s = s_m + t^2: int_0^{sqrt(-s_m)} 2 t^2 sqrt(Dx (U_m + Lp_m - t^2 Dx)) P e^s dt with
  Dx(t) = D/t^2 = int_0^1 lambda(s_m + t^2 theta) d theta, itself by ``acb.integral`` (a ball t in, the
  integral of a ball-valued integrand encloses the values for every t of the ball) where t is a narrow
  ball (a quadrature node), and by lambda on the ball {s_m + t^2 theta: theta in [0, 1]} where t is wide
  (the mean of lambda lies in the convex hull of its values, a ball encloses it): the double integral
  stays one outer ``acb.integral`` with rigorous inner values; the elastic segment in closed form
  (:func:`vep_exact.certify_power.elastic_segment`);
* G''_ep (eq. ``G''integral``): int_0^{U_m} U h/(1 - h) dU = int_{s_m}^0 U h lambda ds by ``acb.integral``.

The branch selections are proven on [0, U_m] after the root (U_m's upper end bounds the panels).  Every
function checks the ``analytic`` flag of ``acb.integral`` (log, sqrt, powers and atan return an
indeterminate ball where the ball meets their branch cut).  The precision loop of :mod:`vep_exact.certify`
raises the working precision where 1 - h cancels (U_m near U_Y costs about -s_m/log 2 bits when
h'(U_Y) > 0): deep saturation (gamma >> U_Y with h'(U_Y) > 0) ends in ``NoConvergence``, never in an
unproven interval.

Cost (measured at 30 digits on a shared 2-core machine, one amplitude): (e^U - 1)/(e - 1) at gamma = U_Y 1.2 s,
the sin^2 formula at gamma = 2 U_Y 3.5 s, (U/U_Y)^2 at gamma = U_Y/5 1.4 s; where 1 - h cancels deeply
(gamma >= 2 U_Y with h'(U_Y) > 0) minutes (the inner integrals at raised precision).
"""

from __future__ import annotations

from fractions import Fraction

from .certify_power import elastic_segment
from .errors import InvalidParameter, NoConvergence

__all__ = ["CustomArb", "compile_h", "prepare", "moduli", "amplitude", "loading"]

_SUPPORTED = "Add, Mul, Pow, exp, log, sqrt, sin, cos, tan, tanh, atan, erf, pi, E, rationals"


def _refuse(msg):
    return InvalidParameter(f"certify: custom yield function: {msg}")


def _nan(flint):
    return flint.acb("nan")


class _Compiled:
    """h as a function ``f(z, analytic)`` of an acb ball, and the conditions (sympy expressions c with
    c(U) >= 0 to prove on [0, U_m], ``strict`` for > 0) its branch selections rely on."""

    def __init__(self, fn, conditions):
        self.fn = fn
        self.conditions = conditions


def compile_h(flint, expr, symbol, probe):
    """Walk the sympy expression ``expr`` in the real ``symbol`` into an acb function (module docstring);
    ``probe`` (a positive sympy rational just above 0) selects the branches of the switches.

    Examples
    --------
    >>> import flint, sympy
    >>> U = sympy.Symbol("U", real=True)
    >>> c = compile_h(flint, sympy.Min(1, (sympy.Abs(U) * 2) ** 2), U, sympy.Rational(1, 10 ** 6))
    >>> c.fn(flint.acb(flint.arb(1) / 4), False).real     # (2 U)^2 at U = 1/4
    0.250000000000000
    >>> [str(k) for k, strict in c.conditions]             # 1 - 4 U^2 >= 0 to be proven on [0, U_m]
    ['1 - 4*U**2']
    """
    import sympy as sp

    x = sp.Symbol("U", positive=True)
    e = expr.subs(symbol, x)
    conditions = []
    acb, arb = flint.acb, flint.arb

    def value_at_probe(sub):
        return sub.subs(x, probe).evalf(40)

    def condition(c, strict):
        c = sp.simplify(c)
        if c.is_number:
            if (c > 0) if strict else (c >= 0):
                return
            raise _refuse(f"a branch condition {c} fails")
        conditions.append((c.subs(x, symbol), strict))

    def relation(rel):
        """The condition rel as (c, strict): c >= 0 (c > 0 when strict)."""
        rel = rel.func(resolve(rel.lhs), resolve(rel.rhs))
        if isinstance(rel, sp.core.relational.StrictLessThan):
            return rel.rhs - rel.lhs, True
        if isinstance(rel, sp.core.relational.LessThan):
            return rel.rhs - rel.lhs, False
        if isinstance(rel, sp.core.relational.StrictGreaterThan):
            return rel.lhs - rel.rhs, True
        if isinstance(rel, sp.core.relational.GreaterThan):
            return rel.lhs - rel.rhs, False
        raise _refuse(f"the Piecewise condition {rel} is not a comparison < <= > >= (certified: those, and And)")

    def holds(rel):
        if rel is sp.true:
            return []
        if rel is sp.false:
            return None
        parts = rel.args if isinstance(rel, sp.And) else (rel,)
        rels = [relation(r) for r in parts]
        ok = all((value_at_probe(c) > 0) if strict else (value_at_probe(c) >= 0) for c, strict in rels)
        return rels if ok else None

    def negate(rel):
        """rel false on [0, U_m] for a single comparison: c < 0, i.e. -c > 0 (-c >= 0 for a strict one)."""
        if rel is sp.false:
            return []
        if isinstance(rel, sp.And) or rel is sp.true:
            raise _refuse(f"the Piecewise condition {rel} must be a single comparison where an earlier piece is skipped")
        c, strict = relation(rel)
        return [(-c, not strict)]

    def resolve(node):
        """node with every switch replaced by its branch just above U = 0 (the conditions recorded)."""
        if node.is_Atom:
            return node
        if isinstance(node, (sp.Min, sp.Max)):
            args = [resolve(a) for a in node.args]
            vals = [value_at_probe(a) for a in args]
            pick = min(range(len(args)), key=lambda i: vals[i]) if isinstance(node, sp.Min) else \
                max(range(len(args)), key=lambda i: vals[i])
            for i, a in enumerate(args):
                if i != pick:
                    condition(a - args[pick] if isinstance(node, sp.Min) else args[pick] - a, False)
            return args[pick]
        if isinstance(node, sp.Abs):
            a = resolve(node.args[0])
            sign = 1 if value_at_probe(a) >= 0 else -1
            condition(sign * a, False)
            return sign * a
        if isinstance(node, sp.Heaviside):
            a = resolve(node.args[0])
            one = value_at_probe(a) > 0
            condition(a if one else -a, True)
            return sp.Integer(1 if one else 0)
        if isinstance(node, sp.Piecewise):
            skipped = []
            for val, cond in node.args:
                rels = holds(cond)
                if rels is None:
                    skipped.append(cond)
                    continue
                for c, strict in rels:
                    condition(c, strict)
                for s in skipped:
                    for c, strict in negate(s):
                        condition(c, strict)
                return resolve(val)
            raise _refuse(f"no piece of {node} holds just above U = 0")
        return node.func(*[resolve(a) for a in node.args])

    def walk(node):
        if node == x:
            return lambda z, an: z
        if node.is_Rational:
            q = Fraction(int(node.p), int(node.q))
            return lambda z, an: acb(arb(flint.fmpq(q.numerator, q.denominator)))
        if node is sp.pi:
            return lambda z, an: acb(arb.pi())
        if node is sp.E:
            return lambda z, an: acb(arb(1).exp())
        if node.is_Float:
            raise _refuse(f"the number {node} is a float, not an exact rational (give the formula as text, "
                          "whose decimals are read exactly)")
        if isinstance(node, sp.Add):
            fs = [walk(a) for a in node.args]

            def add(z, an):
                out = fs[0](z, an)
                for f in fs[1:]:
                    out = out + f(z, an)
                return out
            return add
        if isinstance(node, sp.Mul):
            fs = [walk(a) for a in node.args]

            def mul(z, an):
                out = fs[0](z, an)
                for f in fs[1:]:
                    out = out * f(z, an)
                return out
            return mul
        if isinstance(node, sp.Pow):
            b, p = node.args
            fb = walk(b)
            if p.is_Integer:
                k = int(p)
                return lambda z, an: fb(z, an) ** k if k >= 0 else 1 / fb(z, an) ** (-k)
            if p == sp.Rational(1, 2):
                return lambda z, an: fb(z, an).sqrt(analytic=an)
            fp = walk(p)
            return lambda z, an: (fp(z, an) * fb(z, an).log(analytic=an)).exp()
        if isinstance(node, sp.exp):
            f = walk(node.args[0])
            return lambda z, an: f(z, an).exp()
        if isinstance(node, sp.log):
            if len(node.args) != 1:
                raise _refuse(f"log with a base ({node}) is not certified: write log(a)/log(b)")
            f = walk(node.args[0])
            return lambda z, an: f(z, an).log(analytic=an)
        simple = {sp.sin: "sin", sp.cos: "cos", sp.tan: "tan", sp.tanh: "tanh", sp.erf: "erf"}
        for cls, meth in simple.items():
            if isinstance(node, cls):
                f = walk(node.args[0])
                return lambda z, an, meth=meth: getattr(f(z, an), meth)()
        if isinstance(node, sp.atan):
            f = walk(node.args[0])

            def atan(z, an):
                w = f(z, an)
                if an and not abs(w.imag) < 1:       # branch cuts on the imaginary axis beyond +-i
                    return _nan(flint)
                return w.atan()
            return atan
        name = type(node).__name__
        raise _refuse(f"{name} has no certified Arb counterpart (certified: {_SUPPORTED}, and Min, Max, "
                      "Piecewise, Heaviside, Abs on a branch that holds on [0, U_m])")

    fn = walk(resolve(e))
    return _Compiled(fn, conditions)


_PREPARED = {}


def prepare(flint, yf):
    """The compiled h of the :class:`CustomYield` ``yf`` (cached per formula) and the compiled conditions
    with their derivatives; refuses what cannot be certified (module docstring), in one line."""
    if getattr(yf, "abrupt", False):
        raise _refuse(f"{yf.formula!r} jumps from 0 to 1 at U_Y (abrupt): certify Heaviside(U_Y) instead, "
                      "whose closed forms are exact")
    if not yf.clipped:
        raise _refuse(f"{yf.formula!r} exceeds 1 above U_Y (not clipped): clip it, e.g. Min(1, ...)")
    if float(yf.U_y) != 0.0:
        raise _refuse(f"{yf.formula!r} has a plasticity yield U_y = {yf.U_y:.6g} > 0 (certified: U_y = 0)")
    key = str(yf.sympy_h)
    got = _PREPARED.get(key)
    if got is None:
        import sympy as sp

        expr = yf.sympy_h
        syms = sorted(expr.free_symbols, key=str)
        if len(syms) != 1:
            raise _refuse(f"{yf.formula!r} must depend on one symbol")
        U = syms[0]
        probe = sp.Rational(Fraction(float(yf.U_Y)).limit_denominator(10 ** 12)) / 2 ** 30
        comp = compile_h(flint, expr, U, probe)
        conds = []
        for c, strict in comp.conditions:
            cc = compile_h(flint, c, U, probe)
            dc = compile_h(flint, sp.diff(c, U), U, probe)
            if cc.conditions or dc.conditions:
                raise _refuse(f"the branch condition {c} >= 0 has switches itself")
            conds.append((str(c), cc.fn, dc.fn, strict))
        if sp.simplify(expr.subs(U, 0)) != 0:
            raise _refuse(f"h(0) = {expr.subs(U, 0)} is not exactly 0")
        got = (comp.fn, conds)
        _PREPARED[key] = got
    return got


def _prove(flint, name, c, dc, strict, b):
    """Prove c(U) >= 0 (> 0 when strict) for every U in [0, b] (b an exact arb): on panels, c on the panel
    ball or its mean-value form c(hi) + c'(B)(B - hi); panels bisected until all are proven."""
    arb, acb = flint.arb, flint.acb
    end = c(acb(b), False).real
    if (end < 0) if not strict else (end <= 0):
        raise InvalidParameter(f"certify: custom yield function: the branch condition {name} >= 0 fails at "
                               f"U = {b.mid().str(6)} <= U_m: a kink below U_m is not certified")
    stack = [(arb(0), b)]
    for _ in range(4000):
        if not stack:
            return
        lo, hi = stack.pop()
        B = lo.union(hi)
        ok = lambda v: v.is_finite() and ((v.real > 0) if strict else (v.real >= 0))  # noqa: E731
        if ok(c(acb(B), False)) or ok(c(acb(hi), False) + dc(acb(B), False) * acb(B - hi)):
            continue
        mid = arb(((lo + hi) / 2).mid())
        stack += [(lo, mid), (mid, hi)]
    raise NoConvergence(f"certify: custom yield function: the branch condition {name} >= 0 could not be proven "
                        "on [0, U_m] (a kink below U_m is not certified)")


class CustomArb:
    """lambda(s) = P e^s/(1 - h(U)), U = -P expm1(s), and Lp(s) = int_s^0 lambda on Arb balls."""

    def __init__(self, flint, yf):
        from .context import mp

        self.flint = flint
        self.h, self.conditions = prepare(flint, yf)
        prec = flint.ctx.prec
        UY = yf.U_Y_in(mp(max(20, int(prec / 3.32) + 10)))
        man, exp = UY.man_exp
        self.P = flint.arb(int(man)) * flint.arb(2) ** int(exp)          # exact dyadic
        self.tol = flint.arb(2) ** (-prec)

    def U(self, s):
        return -self.P * s.expm1()

    def lam(self, s, analytic=False):
        acb = self.flint.acb
        s = s if isinstance(s, acb) else acb(s)
        return self.P * s.exp() / (1 - self.h(self.U(s), analytic))

    def Lp(self, s, tol=None):
        """int_s^0 lambda (s a real ball of radius 0, s <= 0)."""
        acb = self.flint.acb
        if s == 0:
            return self.flint.arb(0)
        tol = self.tol if tol is None else tol
        I = acb.integral(lambda v, an: self.lam(v, an), acb(s), 0, rel_tol=tol, abs_tol=tol * (-s) * self.P / 8)
        return I.real if I.imag.contains(0) else self.flint.arb("nan")


def _root(flint, c, gb, loading=False):
    """Ball of s_m, the root of F(s) = U + Lp - 2 gamma (or of Lp - eps for ``loading``, gb the strain):
    bisection on the sign of F, Newton on midpoints, interval Newton (module docstring)."""
    arb = flint.arb
    prec = flint.ctx.prec
    rough = arb(2) ** -40
    if loading:
        F = lambda s, tol=None: c.Lp(s, tol) - gb                            # noqa: E731
        dF = lambda s: -c.lam(s).real                                         # noqa: E731
    else:
        F = lambda s, tol=None: c.U(s) + c.Lp(s, tol) - 2 * gb               # noqa: E731
        dF = lambda s: -c.P * s.exp() - c.lam(s).real                           # noqa: E731
    lo, hi = arb(-1), arb(0)
    while F(lo, rough) < 0:
        hi, lo = lo, 2 * lo
        if lo < -(2 ** 40):
            raise _refuse("the branch that holds above U = 0 never reaches the amplitude below U_Y "
                          "(a kink below U_m is not certified)")
    for _ in range(60):
        m = arb(((lo + hi) / 2).mid())
        if F(m, rough) < 0:
            hi = m
        else:
            lo = m
        if float((hi - lo).mid()) <= 2.0 ** -36 * max(1.0, abs(float(m.mid()))):
            break
    m = arb(((lo + hi) / 2).mid())
    for _ in range(30):
        step = F(m) / dF(m)
        if not step.is_finite():
            break
        m = arb((m - step).mid())
        if abs(float(step.mid())) <= 2.0 ** (-prec + 6) * max(1.0, abs(float(m.mid()))):
            break
    r = arb(2) ** (-prec + 8) * max(1.0, abs(float(m.mid())))
    for _ in range(24):
        X = arb(m.mid(), r)
        N = m - F(m) / dF(X)
        if N.is_finite() and X.contains(N):
            return N
        r = r * 16
    raise NoConvergence("certify: the interval Newton step for U_m did not contract")


def _check(flint, c, Um):
    """Prove every branch selection on [0, U_m] (U_m's upper end, exact)."""
    b = flint.arb(Um.upper())
    for name, cf, dcf, strict in c.conditions:
        _prove(flint, name, cf, dcf, strict, b)


def amplitude(flint, yf, g):
    """Ball of U_m at the exact rational amplitude g (eq. (C))."""
    c = CustomArb(flint, yf)
    gb = flint.arb(flint.fmpq(g.numerator, g.denominator))
    Um = c.U(_root(flint, c, gb))
    _check(flint, c, Um)
    return Um


def loading(flint, yf, e):
    """Ball of U(e) along the leg from rest at the exact rational strain e > 0: the root of Lp(U) = e
    (eq. ``gamma_(U)``), by the interval Newton step of :func:`_root` on the integral Lp."""
    c = CustomArb(flint, yf)
    U = c.U(_root(flint, c, flint.arb(flint.fmpq(e.numerator, e.denominator)), loading=True))
    _check(flint, c, U)
    return U


def moduli(flint, g, yf):
    """(U_m, G'/mu, G''_ep/mu) balls of the custom h at the exact rational amplitude g (module docstring)."""
    arb, acb = flint.arb, flint.acb
    c = CustomArb(flint, yf)
    gb = arb(flint.fmpq(g.numerator, g.denominator))
    sm = _root(flint, c, gb)
    Um = c.U(sm)
    _check(flint, c, Um)
    Lpm = c.Lp(sm)
    tol = c.tol
    seg = elastic_segment(flint, gb, Lpm / gb, Um / gb, tol)
    smc, base = acb(sm), acb(Um + Lpm)
    lam_m = c.lam(sm).real
    inner_tol = tol * (lam_m if lam_m < c.P else c.P) / 8

    def Dx(x, analytic):
        # the ball x = t^2 enters the integrand: the integral of a ball-valued integrand holds the values
        # for every x of the ball (inner analytic in theta; in t as well when the outer call asks for it)
        narrow = x.rad() <= abs(x).upper() * arb(2) ** (-flint.ctx.prec // 2)
        return acb.integral(lambda th, an: c.lam(smc + x * th, an or analytic), 0, 1, rel_tol=tol, abs_tol=inner_tol,
                            **({} if narrow else {"eval_limit": 4 * flint.ctx.prec}))

    def integrand(t, analytic):
        x = t * t
        d = Dx(x, analytic)
        if not d.is_finite():
            return _nan(flint)
        return 2 * x * (d * (base - x * d)).sqrt(analytic=analytic) * (smc + x).exp()

    I = acb.integral(integrand, 0, acb((-sm).sqrt()), rel_tol=tol, abs_tol=tol * seg / c.P)
    g1 = 2 * (seg + c.P * I.real) / (arb.pi() * gb * gb)

    def h_loss(s, analytic):
        U = c.U(s)
        return U * c.h(U, analytic) * c.lam(s, analytic)

    # abs_tol from a lower bound of the loss: >= int_{U_m/2}^{U_m} U h dU >= U_m^2 h(U_m/2)/4 (h non-decreasing)
    low = Um * Um * c.h(acb(Um / 2), False).real / 4
    scale = low if low > 0 else Um * Um * tol
    loss = acb.integral(h_loss, smc, 0, rel_tol=tol, abs_tol=tol * scale).real
    g2 = 2 * loss / (arb.pi() * gb * gb)
    return Um, g1, g2
