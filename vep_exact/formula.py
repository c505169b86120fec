"""User formulas for yield functions: parsed into sympy without eval, and compiled per context.

The text of a :class:`~vep_exact.families.CustomYield` (paper eq. ``def_h``:
any even, non-decreasing h with h(0) = 0 that reaches 1) is parsed by Python's
``ast`` and a whitelist walker that builds the sympy expression node by node
(:func:`parse_formula`; what is allowed is listed in
:mod:`vep_exact.families.custom`), then compiled to numpy and to mpmath code
bound to a private context (:func:`compile_formula`, through
:mod:`vep_exact.symbolic_compile`).  This is the symbolic side of the custom
family: sympy is imported by these functions only, when a custom yield
function is constructed; its numeric calls never import it.
"""

from __future__ import annotations

import ast
import math
from fractions import Fraction
from dataclasses import dataclass

from .errors import InvalidParameter

__all__ = ["parse_formula", "compile_formula", "CompiledFormula", "MAX_FORMULA_LENGTH", "ALLOWED_FUNCTIONS"]

MAX_FORMULA_LENGTH = 500
_MAX_NODES = 400
#: numbers of a formula (literals, powers of numbers, their products) stay within 1e-300 .. 1e300 in magnitude
_MAX_EXP10 = 300
#: functions a formula may call, with their allowed argument counts
ALLOWED_FUNCTIONS = {
    "Abs": (1, 1), "Min": (2, 16), "Max": (2, 16), "exp": (1, 1), "log": (1, 1), "sqrt": (1, 1),
    "sin": (1, 1), "cos": (1, 1), "tan": (1, 1), "tanh": (1, 1), "atan": (1, 1), "erf": (1, 1),
    "Heaviside": (1, 2), "Piecewise": (1, 16),
}


# ------------------------------------------------------------------ parsing without eval
def parse_formula(text, symbol=None):
    """Parse a yield-function formula into a sympy expression of the symbol U (no eval).

    >>> parse_formula("Min(1, (Abs(U)/0.3)**2)")
    Min(1, 100*U**2/9)
    >>> parse_formula("U.__class__")
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: formula='U.__class__': dunder names (__...__) are not allowed
    """
    import sympy as sp

    if not isinstance(text, str):
        raise InvalidParameter(f"formula={text!r} must be a string or a sympy expression")
    shown = text if len(text) <= 60 else text[:57] + "..."
    if len(text) > MAX_FORMULA_LENGTH:
        raise InvalidParameter(f"formula is too long ({len(text)} characters; at most {MAX_FORMULA_LENGTH})")
    if not text.strip():
        raise InvalidParameter("formula is empty")
    if "__" in text:
        raise InvalidParameter(f"formula={shown!r}: dunder names (__...__) are not allowed")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise InvalidParameter(f"formula={shown!r} is not a valid expression ({exc.msg})") from None
    if sum(1 for _ in ast.walk(tree)) > _MAX_NODES:
        raise InvalidParameter(f"formula={shown!r} is too complex (more than {_MAX_NODES} syntax nodes)")
    Usym = symbol if symbol is not None else sp.Symbol("U", real=True)
    src = text.strip()

    def bad(msg):
        return InvalidParameter(f"formula={shown!r}: {msg}")

    def number(node):
        v = node.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            if isinstance(v, str):
                raise bad("strings are not allowed")
            if isinstance(v, complex):
                raise bad("complex numbers are not allowed")
            raise bad(f"the constant {v!r} is not allowed")
        seg = ast.get_source_segment(src, node) or repr(v)
        if isinstance(v, float) and not math.isfinite(v):
            raise bad(f"the number {seg} is too large (at most 1e{_MAX_EXP10} in magnitude)")
        if isinstance(v, int) and abs(v) > 10 ** 100:
            raise bad(f"the number {seg} is too large (an integer literal is at most 1e100)")
        if isinstance(v, float) and v != 0 and abs(v) < 10.0 ** -_MAX_EXP10:
            raise bad(f"the number {seg} is too small (a non-zero number is at least 1e-{_MAX_EXP10} in magnitude)")
        if isinstance(v, float) and v == 0 and Fraction(seg.replace("_", "")) != 0:
            raise bad(f"the number {seg} is too small (a non-zero number is at least 1e-{_MAX_EXP10} in magnitude)")
        return sp.Rational(seg.replace("_", "")) if isinstance(v, float) else sp.Integer(v)

    def power(b, e):
        if b.is_number and e.is_number:
            try:
                bf, ef = abs(complex(b)), float(e)
            except (TypeError, ValueError):
                raise bad("a power of numbers that is not real") from None
            if bf > 0 and abs(ef * math.log10(bf)) > _MAX_EXP10:
                raise bad(f"a power of numbers that is too large or too small (beyond 1e+-{_MAX_EXP10})")
        elif e.is_number and abs(float(e)) > 1e4:
            raise bad(f"the exponent {e} is too large (at most 1e4)")
        return b ** e

    def expr(node, in_cond=False):
        if isinstance(node, ast.Expression):
            return expr(node.body)
        if isinstance(node, ast.Constant):
            return number(node)
        if isinstance(node, ast.Name):
            if node.id == "U":
                return Usym
            if node.id == "pi":
                return sp.pi
            if node.id == "E":
                return sp.E
            if node.id in ALLOWED_FUNCTIONS:
                raise bad(f"{node.id} must be called with arguments")
            if node.id == "lambda":  # pragma: no cover - a keyword, a syntax error
                raise bad("lambda is not allowed")
            raise bad(f"unknown name {node.id!r} (allowed: U, pi, E and the functions "
                      f"{', '.join(sorted(ALLOWED_FUNCTIONS))})")
        if isinstance(node, ast.BinOp):
            ops = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b,
                   ast.Mult: lambda a, b: a * b, ast.Div: lambda a, b: a / b, ast.Pow: power}
            if isinstance(node.op, ast.BitAnd) and in_cond:
                return sp.And(cond(node.left), cond(node.right))
            if isinstance(node.op, ast.BitOr) and in_cond:
                return sp.Or(cond(node.left), cond(node.right))
            if isinstance(node.op, ast.BitXor):
                raise bad("'^' is not allowed: write powers with **")
            f = ops.get(type(node.op))
            if f is None:
                raise bad(f"the operator {type(node.op).__name__} is not allowed (use + - * / **)")
            return f(expr(node.left), expr(node.right))
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub):
                return -expr(node.operand)
            if isinstance(node.op, ast.UAdd):
                return expr(node.operand)
            raise bad(f"the operator {type(node.op).__name__} is not allowed")
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name):
                if isinstance(node.func, ast.Attribute):
                    raise bad("attribute access ('.') is not allowed")
                raise bad("only calls of the allowed functions by name are allowed")
            name = node.func.id
            if name not in ALLOWED_FUNCTIONS:
                raise bad(f"calls of {name!r} are not allowed (allowed functions: "
                          f"{', '.join(sorted(ALLOWED_FUNCTIONS))})")
            if node.keywords:
                raise bad(f"keyword arguments are not allowed in {name}(...)")
            if any(isinstance(a, ast.Starred) for a in node.args):
                raise bad("starred arguments are not allowed")
            lo, hi = ALLOWED_FUNCTIONS[name]
            if not lo <= len(node.args) <= hi:
                raise bad(f"{name} takes {lo}" + (f" to {hi}" if hi != lo else "") +
                          f" argument(s), got {len(node.args)}")
            if name == "Piecewise":
                pieces = []
                for a in node.args:
                    if not isinstance(a, ast.Tuple) or len(a.elts) != 2:
                        raise bad("Piecewise takes pairs (value, condition)")
                    pieces.append((expr(a.elts[0]), cond(a.elts[1])))
                return sp.Piecewise(*pieces)
            args = [expr(a) for a in node.args]
            fn = {"Abs": sp.Abs, "Min": sp.Min, "Max": sp.Max, "exp": sp.exp, "log": sp.log, "sqrt": sp.sqrt,
                  "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "tanh": sp.tanh, "atan": sp.atan, "erf": sp.erf,
                  "Heaviside": sp.Heaviside}[name]
            if name == "exp" and args[0].is_number and float(args[0]) > 690:
                raise bad("exp of a number that is too large")
            return fn(*args)
        if isinstance(node, ast.Compare):
            raise bad("comparisons are allowed only as Piecewise conditions")
        if isinstance(node, ast.Lambda):
            raise bad("lambda is not allowed")
        if isinstance(node, ast.Attribute):
            raise bad("attribute access ('.') is not allowed")
        if isinstance(node, ast.Subscript):
            raise bad("indexing ([...]) is not allowed")
        if isinstance(node, (ast.List, ast.Dict, ast.Set, ast.ListComp, ast.DictComp, ast.SetComp,
                             ast.GeneratorExp)):
            raise bad("lists, dicts, sets and comprehensions are not allowed")
        if isinstance(node, ast.Tuple):
            raise bad("tuples are allowed only as Piecewise pieces (value, condition)")
        if isinstance(node, ast.JoinedStr):
            raise bad("strings are not allowed")
        raise bad(f"{type(node).__name__} is not allowed")

    def cond(node):
        if isinstance(node, ast.Constant) and node.value is True:
            return sp.true
        if isinstance(node, ast.Compare):
            ops = {ast.Lt: sp.Lt, ast.LtE: sp.Le, ast.Gt: sp.Gt, ast.GtE: sp.Ge}
            left = expr(node.left)
            parts = []
            for op, right_node in zip(node.ops, node.comparators):
                f = ops.get(type(op))
                if f is None:
                    raise bad(f"the comparison {type(op).__name__} is not allowed (use < <= > >=)")
                right = expr(right_node)
                parts.append(f(left, right))
                left = right
            return sp.And(*parts)
        if isinstance(node, ast.BoolOp):
            f = sp.And if isinstance(node.op, ast.And) else sp.Or
            return f(*[cond(v) for v in node.values])
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.BitAnd, ast.BitOr)):
            return expr(node, in_cond=True)
        raise bad("a Piecewise condition must be a comparison (< <= > >=), and/or of comparisons, or True")

    return expr(tree)


# ------------------------------------------------------------------ the yield function


@dataclass(frozen=True)
class CompiledFormula:
    """A user's h: its text, the sympy expression in a real symbol U, and its compiled forms.

    Examples
    --------
    >>> c = compile_formula("U**2")
    >>> isinstance(c, CompiledFormula), float(c.numpy_h(0.5))
    (True, 0.25)
    """

    text: str
    expr: object        # the sympy expression
    numpy_h: object     # float64 callable
    mp_h: object        # binder: mp_h(mpmath context, guard=True) -> callable
    switches: tuple     # binders of the switch expressions (kinks of h: Piecewise conditions, Min/Max, Abs, Heaviside)


def compile_formula(formula) -> CompiledFormula:
    """Parse (text) or check (a sympy expression in one symbol) a yield-function formula and compile it.

    Examples
    --------
    >>> import numpy as np
    >>> c = compile_formula("Min(U**2, 1)")
    >>> c.text, str(c.expr)
    ('Min(U**2, 1)', 'Min(1, U**2)')
    >>> c.numpy_h(np.array([0.5, 2.0])).tolist()
    [0.25, 1.0]
    """
    import sympy as sp

    from .symbolic_compile import mp_function, numpy_function

    Usym = sp.Symbol("U", real=True)
    if isinstance(formula, str):
        expr = parse_formula(formula, Usym)
        text = formula.strip()
    elif isinstance(formula, sp.Basic):
        free = formula.free_symbols
        if len(free) > 1:
            raise InvalidParameter(f"formula={formula}: h must depend on one symbol only, "
                                   f"got {sorted(map(str, free))}")
        expr = formula.subs(next(iter(free)), Usym) if free else formula
        bad_funcs = {type(f).__name__ for f in expr.atoms(sp.Function)} - set(ALLOWED_FUNCTIONS) - {"Abs"}
        if bad_funcs:
            raise InvalidParameter(f"formula={formula}: the functions {sorted(bad_funcs)} are not supported")
        text = str(expr)
    else:
        raise InvalidParameter(f"formula={formula!r} must be a string or a sympy expression")
    if not expr.free_symbols:
        raise InvalidParameter(f"custom yield function {text!r} does not depend on U")
    limit = 10 ** _MAX_EXP10   # a constant of the expression beyond 1e+-300 (products of literals): refused,
    for q in expr.atoms(sp.Rational):   # never printed (Python refuses to print integers of 4300 digits)
        if abs(q.p) > limit * abs(q.q) or (q.p != 0 and abs(q.p) * limit < abs(q.q)):
            raise InvalidParameter(f"custom yield function {text[:60]!r}: a constant beyond 1e+-{_MAX_EXP10} "
                                   f"in magnitude (numbers must stay within 1e-{_MAX_EXP10} .. 1e{_MAX_EXP10})")
    try:
        numpy_h = numpy_function(expr, [Usym])
        mp_h = mp_function(expr, [Usym])
    except Exception as exc:  # noqa: BLE001 - any failure to compile is a bad formula
        raise InvalidParameter(f"custom yield function {text!r} cannot be compiled ({exc})") from None
    # switch expressions (kinks of h): Piecewise conditions, Min/Max, Abs, Heaviside
    switches = []
    for pw in expr.atoms(sp.Piecewise):
        for _, c in pw.args:
            for rel in c.atoms(sp.Rel):
                switches.append(rel.lhs - rel.rhs)
    for mm in expr.atoms(sp.Min, sp.Max):
        a = mm.args
        switches += [a[i] - a[j] for i in range(len(a)) for j in range(i + 1, len(a))]
    for f in expr.atoms(sp.Abs, sp.Heaviside):
        switches.append(f.args[0])
    return CompiledFormula(text, expr, numpy_h, mp_h,
                           tuple(mp_function(sw, [Usym]) for sw in switches if sw.free_symbols))
