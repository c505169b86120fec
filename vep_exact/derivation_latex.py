"""The LaTeX printer of the derivation document: sympy's LatexPrinter with the terms in conventional order.

sympy prints sums in its own canonical order (``-U + U_Y``, ``(U_Y - U_y) log(...)/(-U_Y + s)``); a
physicist writes ``U_Y - U`` and ``\\frac{U_Y - U_y}{s - U_Y} \\ln(...)``.  :class:`DocPrinter` orders the
terms of a sum with the positive ones first, turns round every difference that is negative on the
branch (decided at a sample point of it, ``U_y < u_0 < U < U_Y < s``), moving its sign to the enclosing
product, and sets the functions of a fraction after it.  :func:`display_form` combines the logarithms
of a sum that share a coefficient into one logarithm of a factored argument.  Both rewrites keep the
value on the branch; :func:`product_parts` exposes the product rewrite for the tests, which evaluate
every printed expression against the one the code derives.
"""

from __future__ import annotations

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.latex import LatexPrinter

from . import symbolic as S

__all__ = ["DocPrinter", "display_form", "latex", "product_parts", "sample_point"]

#: the variables of the document: a condition names them first (``varepsilon <= U_y``)
VARIABLES = {sp.Symbol(x, positive=True) for x in ("U", "V", "varepsilon", "gamma", "U_m", "delta", "t", "r")}
#: the material constants, written first in a product (``\\mu U_Y``, not ``U_Y \\mu``)
MODULI = {sp.Symbol(x, positive=True) for x in ("mu", "eta")}


def sample_point():
    """A point of the branch (U_y < u_0 < U < U_Y < s, ...) at which the printer decides signs.

    Examples
    --------
    >>> from vep_exact import symbolic as S
    >>> p = sample_point()
    >>> bool(p[S.U_y] < p[S.u0] < p[S.U] < p[S.U_Y] < p[S.s])
    True
    """
    point = dict(S._SAMPLE)
    names = {"varepsilon": 2, "gamma": 2, "U_m": sp.Rational(4, 5), "mu": 1, "eta": 1, "omega": 1,
             "r": sp.Rational(1, 3), "theta": sp.Rational(1, 5), "lambda": 1, "t": 1, "x": sp.Rational(1, 2)}
    for name, value in names.items():
        point[sp.Symbol(name, positive=True)] = sp.nsimplify(value)
    return point


class DocPrinter(LatexPrinter):
    """sympy's LaTeX printer with the conventional order of terms.

    * a sum starts with its positive terms: ``U_Y - U``, ``s - U_Y`` (sympy's order gives ``-U + U_Y``);
    * a difference that is negative on the branch (at a sample point of it: U_y < u_0 < U < U_Y < s)
      is turned round inside a product, its sign moved to the product: ``-(U_Y - U_y) e^{...}``
      rather than ``(-U_Y + U_y) e^{...}``, and ``1/(s - U_Y)`` never ``1/(-U_Y + s)``;
    * in a fraction, the functions stand after it: ``\\frac{U_Y - U_y}{s - U_Y} \\ln(...)``;
    * a condition names the variable first: ``\\varepsilon \\le U_y``.

    Examples
    --------
    >>> import sympy as sp
    >>> from vep_exact import symbolic as S
    >>> sp.latex(S.U_Y - S.U)                    # sympy's canonical order
    '- U + U_{Y}'
    >>> DocPrinter(sample_point()).doprint(S.U_Y - S.U)
    'U_{Y} - U'
    """

    def __init__(self, sample):
        super().__init__({"ln_notation": True, "inv_trig_style": "full", "fold_frac_powers": True})
        self._sample = sample

    # -------------------------------------------------------------- signs at the sample point
    def _value(self, e):
        try:
            v = complex(sp.N(e.xreplace(self._sample), 15))
        except (TypeError, ValueError):
            return None
        return v.real if abs(v.imag) <= 1e-12 * (1 + abs(v.real)) else None

    def _turn(self, add):
        v = self._value(add)
        return v is not None and v < 0

    def parts(self, expr):
        """(sign, numerator factors, denominator factors) of a product, every difference oriented
        to be positive on the branch; sign * prod(num) / prod(den) == expr."""
        if expr.is_Mul:
            c, factors = expr.as_coeff_mul()
        else:
            c, factors = sp.S.One, (expr,)
        sign = -1 if c.is_negative else 1
        c = abs(c)
        num, den = [], []
        if c.is_Rational:
            if c.p != 1:
                num.append(sp.Integer(c.p))
            if c.q != 1:
                den.append(sp.Integer(c.q))
        elif c != 1:
            num.append(c)
        for f in factors:
            b, e = f.args if isinstance(f, sp.Pow) else (f, sp.S.One)
            if b.is_Add and e.is_integer and self._turn(b):
                b = -b
                if e.is_odd:
                    sign = -sign
            if e.could_extract_minus_sign():
                den.append(b if e == -1 else sp.Pow(b, -e))
            else:
                num.append(b if e == 1 else sp.Pow(b, e))
        return sign, num, den

    @staticmethod
    def _is_function(f):
        """A factor set after a fraction: a function, a power of one, or a sum of functions."""
        base = f.args[0] if isinstance(f, sp.Pow) else f
        if base.is_Add:
            return any(not isinstance(g, AppliedUndef) for g in base.atoms(sp.Function))
        if isinstance(base, (sp.Integral, sp.Sum)):
            return True
        if isinstance(base, AppliedUndef):   # h(U) stays in the fraction
            return False
        return isinstance(base, sp.Function) or (isinstance(f, sp.Pow) and f.base is sp.E)

    def _rank(self, f):
        if f.is_Number:
            return 0
        if self._is_function(f):
            return 3
        return 2 if f.is_Add or (isinstance(f, sp.Pow) and f.base.is_Add) else 1

    def _product(self, factors):
        if not factors:
            return "1"
        ordered = sorted(factors, key=lambda f: (self._rank(f), f not in MODULI, f.sort_key()))
        out = []
        for i, f in enumerate(ordered):
            tex = self._print(f)
            if len(ordered) > 1 and self._needs_mul_brackets(f, first=i == 0, last=i == len(ordered) - 1):
                tex = r"\left(%s\right)" % tex
            out.append(tex)
        return " ".join(out)

    def _magnitude(self, num, den):
        if not den:
            return self._product(num)
        funcs = [f for f in num if self._is_function(f)]
        rest = [f for f in num if not self._is_function(f)]
        if funcs and rest:
            tail = self._product(funcs)
            if len(funcs) == 1 and funcs[0].is_Add:
                tail = r"\left(%s\right)" % tail
            return r"\frac{%s}{%s} %s" % (self._product(rest), self._product(den), tail)
        return r"\frac{%s}{%s}" % (self._product(num), self._product(den))

    def _print_Mul(self, expr):
        sign, num, den = self.parts(expr)
        return ("- " if sign < 0 else "") + self._magnitude(num, den)

    def _signed(self, term):
        """(negative?, LaTeX of |term|) of a term of a sum."""
        if term.is_Mul or (isinstance(term, sp.Pow) and term.exp.could_extract_minus_sign()):
            sign, num, den = self.parts(term)
            return sign < 0, self._magnitude(num, den)
        if term.could_extract_minus_sign():
            return True, self._print(-term)
        return False, self._print(term)

    def _print_Add(self, expr, order=None):
        signed = [self._signed(t) for t in self._as_ordered_terms(expr, order=order)]
        signed.sort(key=lambda st: st[0])   # stable: the positive terms first
        tex = ""
        for i, (neg, body) in enumerate(signed):
            tex += ("- " if neg else "") + body if i == 0 else (" - " if neg else " + ") + body
        return tex

    def _print_Relational(self, expr):
        if expr.rhs in VARIABLES and expr.lhs not in VARIABLES and not isinstance(expr, sp.Equality):
            expr = expr.reversed
        return super()._print_Relational(expr)

    def _print_Piecewise(self, expr):
        first, last = expr.args[0], expr.args[-1]
        if len(expr.args) == 2 and last.cond == sp.true and isinstance(first.cond, sp.core.relational.Relational):
            rows = [(first.expr, first.cond), (last.expr, first.cond.negated)]
        else:
            rows = [(p.expr, p.cond) for p in expr.args]
        lines = []
        for value, cond in rows:
            when = r"\text{otherwise}" if cond == sp.true else r"\text{for } " + self._print(cond)
            lines.append(self._print(value) + " & " + when)
        return r"\begin{cases} " + r" \\ ".join(lines) + r" \end{cases}"

    def _print_Heaviside(self, expr, exp=None):
        tex = r"\mathcal{H}\left(%s\right)" % self._print(expr.args[0])
        return tex if exp is None else "%s^{%s}" % (tex, exp)

    def _print_expm1(self, expr, exp=None):
        return r"\operatorname{expm1}\left(%s\right)" % self._print(expr.args[0])

    def _print_log1p(self, expr, exp=None):
        return r"\operatorname{log1p}\left(%s\right)" % self._print(expr.args[0])

    def _print_atanh(self, expr, exp=None):
        tex = r"\operatorname{artanh}\left(%s\right)" % self._print(expr.args[0])
        return tex if exp is None else "%s^{%s}" % (tex, exp)

    def _print_Symbol(self, expr, style="plain"):
        # a name that is LaTeX already (e.g. "\\varepsilon(u_0 \\to U)") is set as it is
        if expr.name.startswith("\\") and "(" in expr.name:
            return expr.name
        return super()._print_Symbol(expr, style=style)

    def _print_exp(self, expr, exp=None):
        arg = expr.args[0]
        if arg.is_Symbol or arg.is_Number or (arg.is_Mul and len(arg.args) == 2 and arg.args[0] == -1
                                              and arg.args[1].is_Symbol):
            return super()._print_ExpBase(expr, exp)   # e^{U}, e^{-U}: short exponents as powers of e
        tex = r"\exp\left(%s\right)" % self._print(arg)
        return tex if exp is None else r"\left(%s\right)^{%s}" % (tex, exp)

    def _print_hyper(self, expr, exp=None):
        ap = ", ".join(self._print(a) for a in expr.ap)
        bq = ", ".join(self._print(b) for b in expr.bq)
        tex = r"\,{}_{%d}F_{%d}\left(%s; %s; %s\right)" % (len(expr.ap), len(expr.bq), ap, bq,
                                                           self._print(expr.argument))
        return tex if exp is None else r"\left(%s\right)^{%s}" % (tex, exp)

    def _print_LambertW(self, expr, exp=None):
        tex = r"W\left(%s\right)" % self._print(expr.args[0])
        return tex if exp is None else "%s^{%s}" % (tex, exp)


def _printer():
    return DocPrinter(sample_point())


def product_parts(expr):
    """(sign, numerator factors, denominator factors) of a product as :class:`DocPrinter` prints it.

    Examples
    --------
    >>> import sympy as sp
    >>> from vep_exact import symbolic as S
    >>> e = (S.U_y - S.U_Y) / (S.U_Y - S.s)
    >>> sign, num, den = product_parts(e)
    >>> sign, num == [S.U_Y - S.U_y], den == [S.s - S.U_Y]     # both differences turned round: the signs cancel
    (1, True, True)
    >>> sp.simplify(sign * sp.Mul(*num) / sp.Mul(*den) - e) == 0
    True
    """
    return _printer().parts(expr)


def display_form(expr):
    """``expr`` as the document shows it: logarithms of one coefficient combined into one logarithm of a
    factored argument larger than 1 on the branch (a value-preserving rewrite there; the tests check it
    numerically).  Returns an expression equal to ``expr`` on the branch.

    Examples
    --------
    >>> import mpmath
    >>> import sympy as sp
    >>> from vep_exact import symbolic as S
    >>> e = sp.log(S.U_Y - S.u0) - sp.log(S.U_Y - S.U)
    >>> d = display_form(e)
    >>> d.count(sp.log), e.count(sp.log)                      # one logarithm instead of two
    (1, 2)
    >>> p = sample_point()                                     # U_Y = 1, u_0 = 2/5, U = 7/10
    >>> abs(float(d.subs(p)) - float(mpmath.log(mpmath.mpf(3) / 5) - mpmath.log(mpmath.mpf(3) / 10))) < 1e-15
    True
    """
    printer = _printer()

    def orient_log(c, arg):
        arg = sp.factor(sp.cancel(arg))
        v = printer._value(arg)
        if v is not None and 0 < v < 1 and sp.fraction(arg)[1] != 1:   # ln(a/b) < 0 is written -ln(b/a)
            return -c, sp.factor(sp.cancel(1 / arg))
        return c, arg

    def combine(add):
        groups, rest, order = {}, [], []
        for t in add.args:
            logs = [f for f in (t.args if t.is_Mul else (t,)) if isinstance(f, sp.log)]
            if len(logs) != 1:
                rest.append(t)
                continue
            L = logs[0]
            c = sp.factor(t / L)
            sgn = 1
            if printer._turn(c) if c.is_Add else c.could_extract_minus_sign():
                c, sgn = -c, -1
            q, key = c.as_coeff_Mul()   # c = q key, q rational: logs of rational multiples combine
            if key not in groups:
                groups[key] = []
                order.append(key)
            groups[key].append((sgn * q, L.args[0]))
        terms = list(rest)
        for key in order:
            q0 = min((abs(q) for q, _ in groups[key]), key=abs)
            arg = sp.Mul(*[a ** (q / q0) for q, a in groups[key]])
            c, arg = orient_log(q0 * key, arg)
            terms.append(c * sp.log(arg))
        return sp.Add(*terms)

    def walk(e):
        if e.is_Atom or isinstance(e, (sp.Integral,)):
            return e
        if isinstance(e, sp.Piecewise):
            return sp.Piecewise(*[(walk(p.expr), p.cond) for p in e.args])
        if isinstance(e, sp.core.relational.Relational):
            return e.func(walk(e.lhs), walk(e.rhs), evaluate=False)
        new = e.func(*[walk(a) for a in e.args])
        if new.is_Add and new.has(sp.log):
            new = combine(new)
        elif isinstance(new, sp.log):
            arg, c = new.args[0], sp.S.One
            if isinstance(arg, sp.Pow) and arg.base.is_positive:   # ln(b^e) = e ln(b)
                c, arg = arg.exp, arg.base
            c, arg = orient_log(c, arg)
            new = c * sp.log(arg)
        return new

    return walk(expr)


def latex(expr):
    """LaTeX of a sympy expression as the document prints it (``display_form``, then the printer).

    Examples
    --------
    >>> import sympy as sp
    >>> from vep_exact import symbolic as S
    >>> print(latex(sp.log(S.U_Y - S.u0) - sp.log(S.U_Y - S.U)))
    \\ln{\\left(\\frac{U_{Y} - u_{0}}{U_{Y} - U} \\right)}
    """
    return _printer().doprint(display_form(expr))
