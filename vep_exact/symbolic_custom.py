"""The derivation for a user yield function (:class:`vep_exact.families.custom.CustomYield`), as far as
sympy carries it within a time limit: the steps of :func:`vep_exact.symbolic.derive` for an h given as an
expression (paper eq. ``gamma_(U)`` and its inverse, the creep time), each sympy step in a child process
that is stopped at the limit.  Re-exported by :mod:`vep_exact.symbolic`.
"""

from __future__ import annotations

import sympy as sp

from .symbolic import (U, V, u0, delta, eps, s, lam, gamma, U_m, U_Y, U_y, _antiderivative, _creep, _invert,
                       _simplify_loading)

__all__ = ["derive_from_h"]


def derive_from_h(h_expr, U_y_value, U_Y_value, var=None, *, timeout=10.0):
    """Steps of the derivation for a user yield function, as far as sympy carries them.

    Returns ``(steps, stopped)``: ``steps`` a list of (text, expression) pairs,
    ``stopped`` a sentence saying where the derivation stopped (or None).
    Each sympy step runs in a child process killed after ``timeout`` seconds,
    so sympy cannot hang the caller.

    Examples
    --------
    h = U/U_Y with U_Y = 1 from U_y = 0: from rest U = 1 - exp(-eps).

    >>> import sympy as sp
    >>> U = sp.Symbol("U", real=True)
    >>> steps, stopped = derive_from_h(U, 0, 1, var=U)
    >>> stopped is None, str(steps[-1][1])
    (True, 'Eq(U, 1 - exp(-varepsilon))')
    """
    var = var if var is not None else sp.Symbol("U", real=True)
    hU = h_expr.subs(var, U)
    steps = [("Yield function $h(U)$:", sp.Eq(sp.Symbol("h"), hU)),
             ("Plasticity and saturation yields (numerical, largest $U$ with $h=0$ and smallest with $h=1$):",
              sp.Eq(sp.Tuple(U_y, U_Y), sp.Tuple(_threshold_number(U_y_value), _threshold_number(U_Y_value))))]
    # on the branch U_y < U < U_Y: drop Abs, Min, Max, Piecewise pieces by evaluating them at a sample point
    Uyv, UYv = _threshold_number(U_y_value), _threshold_number(U_Y_value)
    mid = (Uyv + UYv) / 2
    hb = _branch_piece(hU, mid)
    steps.append((f"On the plastic branch $U_y < U < U_Y$ (the piece of $h$ active at $U = {float(mid):.6g}$; "
                  "where $h$ has further kinks between $U_y$ and $U_Y$ the formulas below hold on that piece):",
                  sp.Eq(sp.Symbol("h"), hb)))
    steps.append(("Hardening modulus $K = 1/h - 1$:",
                  sp.Eq(sp.Symbol("K"), _safe_simplify(1 / hb - 1, timeout))))
    sample = {U: mid, V: mid, u0: (Uyv * 3 + UYv) / 4}
    integral = sp.Integral(1 / (1 - hb.subs(U, V)), (V, u0, U))
    F = _with_timeout(_antiderivative_job, (hb, sample), timeout)
    if F is None or F == "timeout":
        why = "sympy found no closed antiderivative" if F is None else f"sympy exceeded {timeout:g} s"
        steps.append(("Plastic-branch strain (eq. gamma\\_(U)):", sp.Eq(sp.Symbol("varepsilon"), integral)))
        steps.append(("Periodic cycle of amplitude $\\gamma$:",
                      sp.Eq(U_m + U_y + integral.subs({u0: U_y, U: U_m}), 2 * gamma)))
        return steps, (f"The derivation stops at the plastic-branch integral ({why}); "
                       "the library integrates it numerically.")
    strain = _safe_simplify(F - F.subs(U, u0), timeout)
    steps.append(("Plastic-branch strain from any state $u_0$ (eq. gamma\\_(U)):", sp.Eq(integral, strain)))
    from_rest_strain = _safe_simplify(Uyv + strain.subs(u0, Uyv), timeout) if Uyv != 0 else \
        _safe_simplify(strain.subs(u0, 0), timeout)
    steps.append(("Strain from rest, for $U_y \\le U < U_Y$:", sp.Eq(sp.Symbol("varepsilon"), from_rest_strain)))
    steps.append(("Periodic cycle of amplitude $\\gamma$ (for $U_m > U_y$):",
                  sp.Eq(U_m + from_rest_strain.subs(U, U_m), 2 * gamma)))
    stopped = None
    creep = _with_timeout(_creep_job, (hb, sample), timeout)
    if creep is None or creep == "timeout":
        why = "not a rational integrand, or no closed form" if creep is None else f"sympy exceeded {timeout:g} s"
        steps.append(("Creep at $\\sigma = \\mu s$ along the loading branch (not closed: " + why + "):",
                      sp.Eq(sp.Symbol("t") / lam, sp.Integral(1 / ((s - V) * (1 - hb.subs(U, V))), (V, u0, U)))))
    else:
        steps.append(("Creep at $\\sigma = \\mu s$ along the loading branch:", sp.Eq(sp.Symbol("t") / lam, creep)))
    inv = _with_timeout(_invert_job, (F, sample), timeout)
    if inv is None or inv == "timeout":
        why = "sympy found no inverse" if inv is None else f"sympy exceeded {timeout:g} s"
        return steps, (f"The derivation stops before U(delta) ({why}); "
                       "the library inverts the strain numerically.")
    inv = _simplify_loading(inv)
    steps.append(("Its inverse, $U$ after a loading strain $\\delta$ from $u_0$:", sp.Eq(sp.Symbol("U"), inv)))
    rest = inv.subs({u0: Uyv, delta: eps - Uyv}) if Uyv != 0 else inv.subs({u0: 0, delta: eps})
    steps.append(("Elastic strain from rest, for $\\varepsilon \\ge U_y$:",
                  sp.Eq(sp.Symbol("U"), _safe_simplify(rest, timeout))))
    return steps, stopped


def _safe_simplify(expr, timeout):
    """sympy.simplify under a time limit (the expression unchanged when it runs out)."""
    out = _with_timeout(sp.simplify, (expr,), timeout)
    return expr if out is None or (isinstance(out, str) and out == "timeout") else out


def _creep_job(hb, sample):
    d = dict(sample)
    d[s] = 3 * sample[U]
    return _creep(hb, d)


def _threshold_number(text):
    """A threshold string as an exact rational when it is a short decimal, else a 30-digit Float."""
    text = str(text)
    if len(text) <= 14:
        return sp.Rational(text)
    return sp.Float(text, 30)


def _branch_piece(expr, at):
    """expr with Piecewise/Min/Max/Abs resolved to the piece active at U = at."""
    def resolve(e):
        if e.is_Atom:
            return e
        args = [resolve(a) for a in e.args] if not isinstance(e, sp.Piecewise) else None
        if isinstance(e, sp.Piecewise):
            for val, cond in e.args:
                c = cond.subs(U, at)
                if c == sp.true or bool(c) is True:
                    return resolve(val)
            return e
        if isinstance(e, (sp.Min, sp.Max)):
            vals = [(float(a.subs(U, at)), a) for a in args]
            pick = min(vals, key=lambda t: t[0]) if isinstance(e, sp.Min) else max(vals, key=lambda t: t[0])
            return pick[1]
        if isinstance(e, sp.Abs):
            return args[0] if float(args[0].subs(U, at)) >= 0 else -args[0]
        if e.func is sp.Heaviside:  # sympy's step function in a user formula (not a yield-function class)
            v = float(args[0].subs(U, at))
            return sp.Integer(1) if v > 0 else sp.Integer(0) if v < 0 else e
        return e.func(*args)
    return resolve(expr)


def _antiderivative_job(hb, sample):
    return _antiderivative(hb, U, sample)


def _invert_job(F, sample):
    return _invert(F, F.subs(U, u0) + delta, U, sample)


def _with_timeout(func, args, timeout):
    """Run func(*args) in a forked child; its result, or 'timeout'."""
    import multiprocessing as mpr

    try:
        ctx = mpr.get_context("fork")
    except ValueError:  # pragma: no cover - no fork on this platform
        return func(*args)
    parent, child = ctx.Pipe(duplex=False)

    def target(conn):
        try:
            conn.send(("ok", func(*args)))
        except Exception as exc:  # noqa: BLE001 - reported to the parent
            conn.send(("error", repr(exc)))
        conn.close()

    proc = ctx.Process(target=target, args=(child,), daemon=True)
    proc.start()
    child.close()
    result = "timeout"
    if parent.poll(timeout):
        try:
            status, value = parent.recv()
            result = value if status == "ok" else None
        except EOFError:
            result = None
    if proc.is_alive():
        proc.kill()
    proc.join()
    return result
