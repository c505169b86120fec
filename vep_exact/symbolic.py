"""The sympy side: derivations of the plastic loading branches, their checks, compilation.

Everything here is *derived* with sympy from the yield function h(U), not
transcribed: along a loading leg (U and d(eps) of the same sign, frame U >= 0)
the paper's eq. ``eq-evol-u-smooth`` reads dU/d(eps) = 1 - h(U), hence

* the strain of a plastic branch from any start state u0 (eq. ``gamma_(U)``
  with a general lower limit)::

      eps(u0 -> U) = int_{u0}^{U} dV / (1 - h(V)),

* its inverse U(u0, delta) after a loading strain delta (Table I, eq.
  ``finite_Um``) where sympy can solve for U,
* the hardening modulus in units of mu, K/mu = 1/h - 1 (section "Elastic, plastic, viscous model";
  the paper prints K = 1/h - 1 without the factor mu),
* the creep time t(U)/lambda = int_{u0}^{U} dV / ((s - V)(1 - h(V))) at a
  constant applied stress sigma = mu s (section "Creep"; eta dU/dt =
  (sigma - mu U)(1 - h(U)) on a loading branch), by partial fractions,
* the periodic-cycle equation U_m + eps(0 -> U_m) = 2 gamma of a symmetric
  strain oscillation of amplitude gamma (the reversal at +gamma unloads
  elastically by U_m to U = 0, then loads to -U_m), with its solution where
  it is closed (Heaviside: min(gamma, U_Y); Linear: Lambert W).

This module imports sympy at its top: only symbolic callers import it (the
derivation document, the tests, :mod:`vep_exact.families.custom` at construction);
numeric code never does.

Functions used by the tests to show

(a) residuals of every closed form in dU/d(eps) = 1 - h(U) vanish
    (:func:`loading_residual`, :func:`strain_residual`);
(b) the stable run-time forms of :mod:`vep_exact.families` equal the derived
    solutions (:func:`runtime_forms`, :func:`runtime_form_difference`);
(c) Table I as derived matches quadrature (:func:`table_I`,
    :func:`table_I_discrepancies` lists where the printed table differs).

Compilation: :func:`mp_function` compiles an expression once to Python code
for a *private* :class:`mpmath.MPContext` (its names ``mpmath.*`` are bound
to the context), so that evaluation never reads the global ``mpmath.mp``.
"""

from __future__ import annotations

from .errors import InvalidParameter

import types
from dataclasses import dataclass, field
from functools import lru_cache

import sympy as sp
from sympy.printing.pycode import MpmathPrinter

__all__ = [
    "U", "V", "u0", "delta", "eps", "U_Y", "U_y", "n", "s", "gamma", "lam", "U_m",
    "BUILTIN_KINDS", "BranchSolution", "yield_expression", "derive", "derive_all",
    "realify_logs", "loading_residual", "strain_residual", "runtime_forms",
    "runtime_form_difference", "table_I", "table_I_discrepancies", "saturation_gap", "mp_function",
    "numpy_function", "derive_from_h",
]

# ----------------------------------------------------------------- symbols
U = sp.Symbol("U", positive=True)          #: elastic strain (loading frame, U >= 0)
V = sp.Symbol("V", positive=True)          #: integration variable
u0 = sp.Symbol("u_0", positive=True)       #: start state of a plastic branch
delta = sp.Symbol("delta", positive=True)  #: loading strain along the branch
eps = sp.Symbol("varepsilon", positive=True)  #: applied strain from rest
U_Y = sp.Symbol("U_Y", positive=True)      #: saturation yield (smallest U with h = 1)
U_y = sp.Symbol("U_y", positive=True)      #: plasticity yield (largest U with h = 0)
n = sp.Symbol("n", positive=True)          #: power-law exponent
s = sp.Symbol("s", positive=True)          #: applied stress over mu (creep)
gamma = sp.Symbol("gamma", positive=True)  #: strain amplitude of a cycle
lam = sp.Symbol("lambda", positive=True)   #: relaxation time eta/mu
U_m = sp.Symbol("U_m", positive=True)      #: elastic strain at a cycle's reversal
Phi = sp.Symbol("Phi", positive=True)      #: value of the antiderivative (internal)

#: the built-in yield functions derived here ("power" is the general exponent n;
#: "sin2_paper" is the paper's Table I parametrisation sin^2(U/U_Y))
BUILTIN_KINDS = ("heaviside", "linear", "power1", "power2", "power", "sin2", "sin2_paper")

# sample parameter values used only to decide signs of log arguments on the branch
_SAMPLE = {U_Y: sp.Integer(1), U_y: sp.Rational(3, 10), u0: sp.Rational(2, 5), U: sp.Rational(7, 10),
           V: sp.Rational(11, 20), s: sp.Rational(3, 2), n: sp.Rational(5, 2), delta: sp.Rational(1, 3)}


@dataclass(frozen=True)
class BranchSolution:
    """The derivations for one yield function (loading frame, U >= 0).

    Attributes
    ----------
    kind : str
    h : sympy expression of U (h on U >= 0, as a Piecewise where it has pieces)
    h_branch : h on the plastic branch U_y <= U < U_Y (no Piecewise)
    U_y, U_Y : the plasticity and saturation yields (sympy)
    antiderivative : F(U) with F' = 1/(1 - h_branch), real on the branch (or None)
    strain : eps(u0 -> U) = F(U) - F(u0), the plastic-branch integral (eq. gamma_(U))
    loading : U(u0, delta), the inverse (Table I, eq. finite_Um), or None where not closed
    strain_from_rest : eps(U) from U = 0 (elastic part U_y included)
    from_rest : U(eps) from rest (Table I column), or None
    hardening : K(U)/mu = 1/h - 1 (K = d sigma/d eps_P = mu (1/h - 1))
    creep : t(U)/lambda from u0 at constant s = sigma/mu, or None where no closed form is derived
    cycle_equation : sympy Eq for U_m(gamma)
    cycle_solution : U_m(gamma) where closed, else None
    notes : list of str (what is not closed and why)
    """

    kind: str
    h: sp.Expr
    h_branch: sp.Expr
    U_y: sp.Expr
    U_Y: sp.Expr
    antiderivative: object
    strain: object
    loading: object
    strain_from_rest: object
    from_rest: object
    hardening: sp.Expr
    creep: object
    cycle_equation: object
    cycle_solution: object
    notes: tuple = field(default=())

    def steps(self):
        """(text, expression) pairs, in the order of the derivation document."""
        out = [
            ("Yield function $h(U)$ for $U \\ge 0$:", sp.Eq(sp.Symbol("h"), self.h)),
            ("Hardening modulus $K = d\\sigma/d\\varepsilon_P = \\mu (1/h - 1)$ on the plastic branch (the paper omits $\\mu$):", sp.Eq(sp.Symbol("K") / sp.Symbol("mu"), self.hardening)),
        ]
        if self.strain is not None:
            integral = sp.Integral(1 / (1 - self.h_branch.subs(U, V)), (V, u0, U))
            out.append(("Plastic-branch strain from any state $u_0$ (eq. gamma\\_(U)), "
                        "$U_y \\le u_0 \\le U < U_Y$:",
                        sp.Eq(integral, self.strain)))
        if self.loading is not None:
            out.append(("Its inverse: $U$ after a loading strain $\\delta$ from $u_0$:",
                        sp.Eq(sp.Symbol("U"), self.loading)))
        if self.strain_from_rest is not None:
            out.append(("Strain from rest ($U = 0$ at $\\varepsilon = 0$):",
                        sp.Eq(sp.Symbol("varepsilon"), self.strain_from_rest)))
        if self.from_rest is not None:
            out.append(("Elastic strain from rest (Table I):", sp.Eq(sp.Symbol("U"), self.from_rest)))
        out.append(("Periodic cycle of amplitude $\\gamma$ (elastic unloading by $U_m$, then loading "
                    "from 0 to $U_m$):", self.cycle_equation))
        if self.cycle_solution is not None:
            out.append(("Its solution:", sp.Eq(U_m, self.cycle_solution)))
        if self.creep is not None:
            out.append(("Creep at $\\sigma = \\mu s$ along the loading branch, "
                        "$t/\\lambda = \\int_{u_0}^{U} dV/((s - V)(1 - h(V)))$:",
                        sp.Eq(sp.Symbol("t") / lam, self.creep)))
        return out


# ----------------------------------------------------------------- yield functions
def yield_expression(kind):
    """(h on U >= 0, h on the plastic branch, U_y, U_Y) as sympy expressions.

    Matches :mod:`vep_exact.families`: Sin2 is sin^2(pi U/(2 U_Y)) clipped to 1
    beyond U_Y (U_Y is its saturation yield); "sin2_paper" is Table I's
    sin^2(U/U_Y), which saturates at (pi/2) U_Y.
    """
    if kind == "heaviside":
        return sp.Piecewise((0, U < U_Y), (1, True)), sp.Integer(0), U_Y, U_Y
    if kind == "linear":
        hb = (U - U_y) / (U_Y - U_y)
        return sp.Piecewise((0, U <= U_y), (hb, True)), hb, U_y, U_Y
    if kind == "power1":
        return U / U_Y, U / U_Y, sp.Integer(0), U_Y
    if kind == "power2":
        return (U / U_Y) ** 2, (U / U_Y) ** 2, sp.Integer(0), U_Y
    if kind == "power":
        return (U / U_Y) ** n, (U / U_Y) ** n, sp.Integer(0), U_Y
    if kind == "sin2":
        hb = sp.sin(sp.pi * U / (2 * U_Y)) ** 2
        return sp.Piecewise((hb, U < U_Y), (1, True)), hb, sp.Integer(0), U_Y
    if kind == "sin2_paper":
        hb = sp.sin(U / U_Y) ** 2
        return hb, hb, sp.Integer(0), sp.pi * U_Y / 2
    raise InvalidParameter(f"kind={kind!r} must be one of {BUILTIN_KINDS}")


# ----------------------------------------------------------------- helpers
def realify_logs(expr, sample=None):
    """Replace log(A) by log(-A) where A < 0 at the sample point of the branch.

    sympy's antiderivatives of 1/(U_Y - V) come as log(V - U_Y), complex on the
    branch V < U_Y; in a difference F(U) - F(u0) the i*pi parts cancel, so the
    real form uses log|A|.  The residual tests check the result.
    """
    sample = dict(_SAMPLE if sample is None else sample)
    reps = {}
    for L in expr.atoms(sp.log):
        arg = L.args[0]
        try:
            val = complex(sp.N(arg.subs(sample), 30))
        except (TypeError, ValueError):
            continue
        if val.real < 0 and abs(val.imag) < 1e-25:
            reps[L] = sp.log(sp.expand(-arg))
    return expr.xreplace(reps)


def _antiderivative(hb, var=U, sample=None):
    """F(var) with F' = 1/(1 - hb), real on the branch; sympy's integrate after trigsimp."""
    integrand = sp.trigsimp(sp.together(1 / (1 - hb)))
    F = sp.integrate(integrand, var)
    if F.has(sp.Integral):
        return None
    F = realify_logs(F, sample)
    return sp.simplify(F)


def _invert(F, value, var=U, sample=None):
    """Solve F(var) = value for var: the root that is real and inverts F at the sample point, or None."""
    sample = dict(_SAMPLE if sample is None else sample)
    at = sample.get(V, _SAMPLE[V])
    # check=False: every candidate is verified numerically below
    sols = sp.solve(sp.Eq(sp.expand_log(F, force=True), Phi), var, check=False)
    good = []
    for sol in sols:
        try:
            test = complex(sp.N(sol.subs(Phi, F.subs(var, at)).subs(sample), 30))
        except (TypeError, ValueError):
            continue
        if abs(test.imag) < 1e-20 and abs(test.real - float(at)) < 1e-12:
            good.append(sol)
    if not good:
        return None
    return good[0].subs(Phi, value)


def _creep(hb, sample=None):
    """t(U)/lambda - t(u0)/lambda = int dV/((s - V)(1 - hb)) by partial fractions, or None.

    Returned as a sum of c_i log(A_i(U)/A_i(u0)), one term per partial fraction.
    """
    integrand = sp.together(1 / ((s - V) * (1 - hb.subs(U, V))))
    if integrand.has(sp.sin, sp.cos, sp.tan, sp.hyper) or not integrand.is_rational_function(V):
        return None
    terms = []
    for part in sp.Add.make_args(sp.apart(integrand, V)):
        F = sp.integrate(part, V)
        if F.has(sp.Integral):
            return None
        F = realify_logs(F, sample)
        logs = list(F.atoms(sp.log))
        if len(logs) == 1:
            L = logs[0]
            c = sp.factor(sp.expand(F).coeff(L))
            if sp.simplify(F - c * L) == 0:
                terms.append(c * sp.log(sp.factor(L.args[0].subs(V, U) / L.args[0].subs(V, u0))))
                continue
        terms.append(F.subs(V, U) - F.subs(V, u0))
    return sp.Add(*terms)


def _tidy_exp(expr):
    """Split exp(sum) into exp(log terms) * exp(rest) so that exp(c log A) becomes A**c."""
    def f(e):
        arg = e.args[0]
        num, den = sp.fraction(sp.together(arg))
        logs = list(num.atoms(sp.log))
        if not logs:
            return e
        num = sp.collect(sp.expand(num), logs)
        with_log, rest = [], []
        for tm in sp.Add.make_args(num):
            (with_log if tm.has(sp.log) else rest).append(tm)
        parts = [sp.exp(sp.cancel(tm / den)) for tm in with_log]
        parts.append(sp.exp(sp.factor(sp.Add(*rest) / den)))
        return sp.Mul(*parts)
    return expr.replace(lambda e: isinstance(e, sp.exp), f)


def _simplify_loading(expr):
    expr = _tidy_exp(expr)
    return expr.replace(lambda e: isinstance(e, (sp.tanh, sp.atan, sp.tan)),
                        lambda e: e.func(sp.expand(e.args[0])))


# ----------------------------------------------------------------- derivations
@lru_cache(maxsize=None)
def derive(kind):
    """Derive the plastic branch, its inverse, Table I entry, K, creep and cycle for ``kind``.

    See :class:`BranchSolution`.  Cached: each kind is derived once per process.

    >>> sol = derive("linear")
    >>> sp.simplify(sol.loading - (U_Y - (U_Y - u0)*sp.exp(-delta/(U_Y - U_y))))
    0
    """
    h, hb, Uy, UY = yield_expression(kind)
    notes = []
    K = sp.trigsimp(sp.simplify(1 / hb - 1)) if hb != 0 else sp.oo
    if kind == "heaviside":
        # h = 0 below U_Y: the 'plastic' branch is elastic up to U_Y, then U stays at U_Y
        F = U
        strain = U - u0
        loading = sp.Min(u0 + delta, U_Y)
        strain_from_rest = U
        from_rest = sp.Min(eps, U_Y)
        creep = sp.simplify(sp.log((s - u0) / (s - U)))
        Ueq = sp.Eq(U_m + U_m, 2 * gamma)
        cyc = sp.Min(gamma, U_Y)
        notes.append("eps(0 -> U) = U for U < U_Y and is infinite at U = U_Y (h jumps to 1).")
        return BranchSolution(kind, h, hb, Uy, UY, F, strain, loading, strain_from_rest, from_rest,
                              sp.Piecewise((sp.oo, U < U_Y), (0, True)), creep, Ueq, cyc, tuple(notes))
    if kind == "power":
        # sympy gives a Lerch transcendent; the library uses the equivalent 2F1 form:
        F = U * sp.hyper((1, 1 / n), (1 + 1 / n,), (U / U_Y) ** n)
        strain = F - F.subs(U, u0)
        loading = None
        notes.append("For general n the strain is U 2F1(1, 1/n; 1 + 1/n; (U/U_Y)^n) (DLMF 15.4); "
                     "its inverse is not closed: the library inverts it by Newton's method.")
        notes.append("Creep t(U) is not derived in closed form for general real n (for integer n the integrand is "
                     "rational and splits into partial fractions); the library integrates it numerically.")
        creep = None
    else:
        F = _antiderivative(hb)
        strain = sp.simplify(F - F.subs(U, u0)) if F is not None else None
        loading = _invert(F, F.subs(U, u0) + delta) if F is not None else None
        if loading is not None:
            loading = _simplify_loading(loading)
        creep = _creep(hb)
        if creep is None:
            notes.append("Creep t(U): the integrand 1/((s - V)(1 - h(V))) is not rational in V, so no partial-fraction "
                         "closed form is attempted; the library integrates it numerically.")
    # from rest: elastic up to U_y, then the branch from u0 = U_y
    if strain is not None and kind == "power":
        strain_from_rest = F
    elif strain is not None:
        strain_from_rest = (sp.Piecewise((U, U <= Uy), (sp.simplify(Uy + strain.subs(u0, Uy)), True))
                            if Uy != 0 else sp.simplify(strain.subs(u0, 0)))
    else:
        strain_from_rest = None
    if loading is not None:
        branch = sp.simplify(loading.subs({u0: Uy, delta: eps - Uy}))
        from_rest = sp.Piecewise((eps, eps <= Uy), (branch, True)) if Uy != 0 else branch
    else:
        from_rest = None
    # periodic cycle: U_m + eps(0 -> U_m) = 2 gamma (for U_m above U_y)
    if strain_from_rest is not None:
        branch_strain = strain_from_rest.args[-1][0] if isinstance(strain_from_rest, sp.Piecewise) else strain_from_rest
        Ueq = sp.Eq(U_m + branch_strain.subs(U, U_m), 2 * gamma)
    else:
        Ueq = sp.Eq(U_m + sp.Integral(1 / (1 - hb.subs(U, V)), (V, 0, U_m)), 2 * gamma)
    cyc = None
    if kind in ("linear", "power1"):
        a = UY - Uy
        # substitute U_m = U_Y - a z: z + log z = (U_Y + U_y - 2 gamma)/a, so z = W(exp(...))
        z = sp.Symbol("z", positive=True)
        eq_z = sp.expand(sp.expand_log(sp.simplify((Ueq.lhs - Ueq.rhs).subs(U_m, UY - a * z)), force=True))
        sol_z = [x for x in sp.solve(eq_z, z) if x.has(sp.LambertW)]
        if sol_z:
            cyc_branch = UY - a * _tidy_exp(sp.simplify(sol_z[0]))
            cyc = sp.Piecewise((gamma, gamma <= Uy), (cyc_branch, True)) if Uy != 0 else cyc_branch
        else:  # pragma: no cover - sympy version dependent
            notes.append("sympy did not solve the cycle equation.")
    else:
        notes.append("The cycle equation is transcendental (no closed form): solved numerically.")
    return BranchSolution(kind, h, hb, Uy, UY, F, strain, loading, strain_from_rest, from_rest, K, creep,
                          Ueq, cyc, tuple(notes))


def derive_all():
    """:func:`derive` for every built-in kind, as a dict."""
    return {k: derive(k) for k in BUILTIN_KINDS}


def derive_from_h(h_expr, U_y_value, U_Y_value, var=None, *, timeout=10.0):
    """Steps of the derivation for a user yield function, as far as sympy carries them.

    Returns ``(steps, stopped)``: ``steps`` a list of (text, expression) pairs,
    ``stopped`` a sentence saying where the derivation stopped (or None).
    Each sympy step runs in a child process killed after ``timeout`` seconds,
    so sympy cannot hang the caller.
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
        if isinstance(e, sp.Heaviside):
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


# ----------------------------------------------------------------- checks (a)
def loading_residual(kind):
    """(residual of U(u0, delta) in dU/d(delta) = 1 - h(U), U(u0, 0) - u0), simplified; both 0."""
    sol = derive(kind)
    if sol.loading is None:
        raise InvalidParameter(f"{kind}: no closed-form loading branch")
    Ul = sol.loading
    if kind == "heaviside":
        # below U_Y: dU/d delta = 1 = 1 - h; at U_Y the branch stays (h = 1)
        below = Ul.subs(sp.Min(u0 + delta, U_Y), u0 + delta)
        return sp.simplify(sp.diff(below, delta) - 1), sp.simplify(below.subs(delta, 0) - u0)
    r = sp.diff(Ul, delta) - (1 - sol.h_branch.subs(U, Ul))
    r = sp.simplify(sp.trigsimp(sp.simplify(r)))
    if r != 0:
        r = sp.simplify(r.rewrite(sp.exp))
    start = sp.simplify(Ul.subs(delta, 0) - u0)
    # atan(tan(x)) = x on the branch, where 0 < x < pi/2
    start = start.replace(lambda e: isinstance(e, sp.atan) and isinstance(e.args[0], sp.tan), lambda e: e.args[0].args[0])
    return r, sp.simplify(sp.simplify(start).rewrite(sp.exp))


def strain_residual(kind):
    """d eps(u0 -> U)/dU - 1/(1 - h(U)) and eps(u0 -> u0), simplified; both 0."""
    sol = derive(kind)
    r = sp.diff(sol.strain, U) - 1 / (1 - sol.h_branch)
    if kind == "power":
        r = sp.hyperexpand(r)
    return sp.simplify(sp.trigsimp(sp.simplify(r))), sp.simplify(sol.strain.subs(U, u0))


# ----------------------------------------------------------------- checks (b)
def runtime_forms(kind):
    """The stable forms used at run time in :mod:`vep_exact.families`, as sympy expressions.

    Returns a dict {"loading": U(v0=u0, delta), "strain": eps(v0=u0 -> v1=U)}.
    These are sympy transcriptions of the code (expm1(x) written exp(x) - 1 and
    log1p(x) written log(1 + x): the same functions); the tests compare them with
    :func:`derive` symbolically and compare the code itself numerically.
    """
    if kind == "linear":
        a = U_Y - U_y
        return {"loading": u0 - (U_Y - u0) * (-1 + sp.exp(-delta / a)),
                "strain": -a * sp.log(1 + (-(U - u0) / (U_Y - u0)))}
    if kind == "power1":
        return {"loading": u0 - (U_Y - u0) * (-1 + sp.exp(-delta / U_Y)),
                "strain": -U_Y * sp.log(1 + (-(U - u0) / (U_Y - u0)))}
    if kind == "power2":
        t = sp.tanh(delta / U_Y)
        x0, x1 = u0 / U_Y, U / U_Y
        return {"loading": U_Y * (t + x0) / (1 + t * x0),
                "strain": U_Y * sp.atanh((x1 - x0) / (1 - x0 * x1))}
    if kind == "sin2":
        k = sp.pi / (2 * U_Y)
        T0 = sp.tan(k * u0)
        kd = k * delta
        return {"loading": u0 + sp.atan(kd / (1 + T0 * (T0 + kd))) / k,
                "strain": sp.sin(k * (U - u0)) / (k * sp.cos(k * u0) * sp.cos(k * U))}
    raise InvalidParameter(f"kind={kind!r} has no closed-form run-time branch")


def runtime_form_difference(kind, which):
    """simplify(run-time form - derived form) for which in {"loading", "strain"}; 0 when they agree."""
    sol = derive(kind)
    rt = runtime_forms(kind)[which].rewrite(sp.exp) if which == "loading" else runtime_forms(kind)[which]
    ref = sol.loading if which == "loading" else sol.strain
    diff = sp.expand_log(sp.simplify((rt - ref).rewrite(sp.exp)), force=True)
    return sp.simplify(diff)


# ----------------------------------------------------------------- Table I
def table_I():
    """Rows of Table I: (row name, h as printed, U(eps) as printed, U(eps) derived).

    U(eps) is the elastic strain from rest (U = 0 at eps = 0, eps increasing).
    The printed column is U/U_Y; here both columns are U itself (printed ones
    multiplied by U_Y), so a dimensional slip shows up as a difference.
    """
    a = U_Y - U_y
    printed_lin = U_Y / a - (U_Y / a - U_y) * sp.exp(-(eps - U_y) / a)   # eq. finite_Um, eps >= U_y
    rows = [
        ("heaviside", sp.Heaviside(U - U_Y), U_Y * (eps - sp.Heaviside(eps / U_Y - 1) * eps),
         derive("heaviside").from_rest),
        ("linear (eq. finite_Um)", derive("linear").h, sp.Piecewise((eps, eps <= U_y), (printed_lin, True)),
         derive("linear").from_rest),
        ("(U/U_Y)^0", sp.Integer(1), sp.Integer(0), sp.Integer(0)),
        ("(U/U_Y)^1", U / U_Y, U_Y * (1 - sp.exp(-eps / U_Y)), derive("power1").from_rest),
        ("(U/U_Y)^2", (U / U_Y) ** 2, U_Y * sp.tanh(eps / U_Y), derive("power2").from_rest),
        ("sin^2(U/U_Y) (paper)", sp.sin(U / U_Y) ** 2, U_Y * sp.atan(eps / U_Y), derive("sin2_paper").from_rest),
        ("sin^2(pi U/(2U_Y)) (library)", derive("sin2").h, None, derive("sin2").from_rest),
    ]
    return rows


def saturation_gap(kind):
    """sympy limit of eps * (U_sat - U(eps)) as eps -> oo: finite nonzero for an algebraic approach
    to saturation (h'(U_sat) = 0), zero for an exponential one (h'(U_sat) finite)."""
    sol = derive(kind)
    Usat = sol.U_Y
    rest = sol.from_rest.args[-1][0] if isinstance(sol.from_rest, sp.Piecewise) else sol.from_rest
    # U_y = U_Y/3 fixes the sign of U_Y - U_y for the limit (any 0 <= U_y < U_Y gives the same verdict)
    return sp.limit((eps * (Usat - rest)).subs(U_y, U_Y / 3), eps, sp.oo)


def table_I_discrepancies():
    """Where the printed Table I / eq. finite_Um differ from the derivation: list of (row, sentence).

    The n = 0 row (h = 1 identically, U = 0) agrees: h(0) = 1 makes the
    material purely plastic from the start.
    """
    out = []
    for name, _h, printed, derived in table_I():
        if printed is None:
            continue
        d = sp.simplify(printed - derived)
        if name == "heaviside":
            # compare on both sides of the yield strain at sample points
            vals = [sp.N((printed - derived).subs({U_Y: 1, eps: e})) for e in (sp.Rational(1, 2), 2)]
            if any(abs(v) > 1e-12 for v in vals):
                out.append((name, "printed U/U_Y = eps - H(eps/U_Y - 1) eps mixes U/U_Y with eps; derived "
                                  "U = min(eps, U_Y), i.e. U/U_Y = eps/U_Y - H(eps/U_Y - 1)(eps/U_Y - 1)"))
            continue
        if name.startswith("linear"):
            test = sp.N(d.subs({U_Y: 1, U_y: sp.Rational(3, 10), eps: 2}))
            if abs(test) > 1e-12:
                out.append((name, "printed U = U_Y/(U_Y-U_y) - (U_Y/(U_Y-U_y) - U_y) exp(-(eps-U_y)/(U_Y-U_y)) "
                                  "adds a dimensionless U_Y/(U_Y-U_y) to strains and tends to U_Y/(U_Y-U_y), "
                                  "not U_Y; derived U = U_Y - (U_Y - U_y) exp(-(eps - U_y)/(U_Y - U_y))"))
            continue
        if name.startswith("sin^2(U/U_Y)"):
            if d != 0:  # pragma: no cover - the printed formula is right for its own h
                out.append((name, "printed U(eps) differs from the derivation"))
            out.append((name, "h = sin^2(U/U_Y) reaches 1 at U = (pi/2) U_Y, not at U_Y, and decreases beyond: "
                              "U_Y is not its saturation yield; U(eps) = U_Y atan(eps/U_Y) -> (pi/2) U_Y. "
                              "There h' = 0, so U approaches saturation algebraically, (pi/2) U_Y - U ~ U_Y^2/eps, "
                              "not exponentially as the Appendix says of 'most examples of Table I'"))
            continue
        if d != 0:
            out.append((name, f"printed {printed} but derived {derived}"))
    return out


# ----------------------------------------------------------------- compilation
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
    """Compile ``expr`` to a vectorised numpy float64 function (erf through math.erf)."""
    import math

    import numpy as np

    args = list(args) if isinstance(args, (list, tuple)) else [args]
    erf = np.vectorize(math.erf, otypes=[float])
    f = sp.lambdify(args, expr, modules=[{"erf": erf}, "numpy"])
    return f
