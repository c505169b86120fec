"""Compilation of sympy expressions to numeric functions, without eval of user text.

:func:`mp_function` compiles an expression once to Python code for a *private*
:class:`mpmath.MPContext` (its names ``mpmath.*`` are bound to the context), so
that evaluation never reads the global ``mpmath.mp``; :func:`numpy_function`
compiles to numpy (float64).  Used by :mod:`vep_exact.families.custom` at
construction and by the derivation checks of :mod:`vep_exact.symbolic`
(which re-exports both).
"""

from __future__ import annotations

import types

import sympy as sp
from sympy.printing.pycode import MpmathPrinter

__all__ = ["mp_function", "numpy_function", "EXP_ARGUMENT_LIMIT", "TRIG_ARGUMENT_LIMIT"]


class _Printer(MpmathPrinter):
    """MpmathPrinter with the functions the yield functions use."""

    def _print_LambertW(self, e):
        return f"mpmath.lambertw({', '.join(self._print(a) for a in e.args)})"

    def _print_Heaviside(self, e):
        x = self._print(e.args[0])
        h0 = self._print(e.args[1]) if len(e.args) > 1 else "(mpmath.mpf(1)/2)"
        return f"(mpmath.mpf(1) if ({x}) > 0 else (mpmath.mpf(0) if ({x}) < 0 else mpmath.mpf({h0})))"

    def _print_hyper(self, e):
        ap = ", ".join(self._print(a) for a in e.ap)
        bq = ", ".join(self._print(b) for b in e.bq)
        return f"mpmath.hyper([{ap}], [{bq}], {self._print(e.argument)})"

    def _print_Pow(self, expr, rational=False):
        # a power whose exponent depends on the variables goes through mpmath.power (guardable)
        if expr.exp.free_symbols:
            return f"mpmath.power({self._print(expr.base)}, {self._print(expr.exp)})"
        return super()._print_Pow(expr, rational=rational)

    def _print_expm1(self, e):
        return f"mpmath.expm1({self._print(e.args[0])})"

    def _print_log1p(self, e):
        return f"mpmath.log1p({self._print(e.args[0])})"


def mp_function(expr, args):
    """Compile ``expr`` once; returns bind(mpctx) -> a function of ``args`` on that private context.

    The generated code refers to ``mpmath.<name>`` only, and ``mpmath`` is bound
    to the given :class:`mpmath.MPContext`, so the global context is never used.

    >>> import mpmath
    >>> m = mpmath.MPContext(); m.dps = 30
    >>> U = sp.Symbol("U", positive=True)
    >>> f = mp_function(sp.exp(U) - 1, [U])(m)
    >>> m.nstr(f(m.mpf(1)), 20)
    '1.718281828459045235'
    """
    args = list(args) if isinstance(args, (list, tuple)) else [args]
    f = sp.lambdify(args, expr, modules="mpmath", printer=_Printer({"fully_qualified_modules": True}))
    code = f.__code__
    allowed = {"mpmath", "min", "max", "abs"}
    names = set(code.co_names)
    attrs = names - allowed
    # every non-builtin global must be an attribute of mpmath (accessed as mpmath.<name>)
    import mpmath as _mpmath_module

    for name in attrs:
        if not hasattr(_mpmath_module.mp, name):
            raise ValueError(f"cannot compile {expr} for mpmath: unknown name {name!r}")

    def bind(mpctx, guard=False):
        ns = _guarded(mpctx, attrs) if guard else mpctx
        return types.FunctionType(code, {"mpmath": ns, "__builtins__": {"min": min, "max": max, "abs": abs}},
                                  "compiled")

    return bind


#: bounds of the guarded evaluation (see :func:`_guarded`)
EXP_ARGUMENT_LIMIT = 1e6
TRIG_ARGUMENT_LIMIT = 1e30


def _guarded(m, names):
    """A namespace with the mpmath functions ``names`` of context m, where exp, sinh, cosh, power
    refuse arguments whose result would have an exponent beyond ~1e6 (e.g. exp(exp(exp(U))) at
    large U, which would otherwise never finish) and sin, cos, tan refuse |x| > 1e30 (argument
    reduction of huge numbers costs their digit count).  They raise OverflowError instead."""
    ns = types.SimpleNamespace()
    for name in names:
        setattr(ns, name, getattr(m, name))
    lim = m.mpf(EXP_ARGUMENT_LIMIT)
    tlim = m.mpf(TRIG_ARGUMENT_LIMIT)

    def big_exp(fn, label):
        def g(x):
            if abs(x) > lim:
                raise OverflowError(f"{label} of {m.nstr(x, 6)} is too large")
            return fn(x)
        return g

    def big_trig(fn, label):
        def g(x):
            if abs(x) > tlim:
                raise OverflowError(f"{label} of {m.nstr(x, 6)}: argument too large")
            return fn(x)
        return g

    def power(b, e):
        if b != 0 and abs(e * m.log(abs(b))) > lim:
            raise OverflowError(f"power {m.nstr(b, 6)}**{m.nstr(e, 6)} is too large")
        return m.power(b, e)

    for name in ("exp", "sinh", "cosh"):
        if name in names:
            setattr(ns, name, big_exp(getattr(m, name), name))
    for name in ("sin", "cos", "tan"):
        if name in names:
            setattr(ns, name, big_trig(getattr(m, name), name))
    if "power" in names:
        ns.power = power
    return ns


def numpy_function(expr, args):
    """Compile ``expr`` to a vectorised numpy float64 function (erf through math.erf).

    Examples
    --------
    >>> import math
    >>> import numpy as np
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> f = numpy_function(x * sp.exp(x), [x])
    >>> f(np.array([0.0, 1.0])).tolist() == [0.0, math.e]
    True
    """
    import math

    import numpy as np

    args = list(args) if isinstance(args, (list, tuple)) else [args]
    erf = np.vectorize(math.erf, otypes=[float])
    f = sp.lambdify(args, expr, modules=[{"erf": erf}, "numpy"])
    return f
