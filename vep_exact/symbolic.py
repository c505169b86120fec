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
(b) the run-time code of :mod:`vep_exact.families` (``plastic_branch``,
    ``plastic_strain``) equals the derived solutions at high precision
    (:func:`runtime_deviation`);
(c) Table I as derived matches quadrature (:func:`table_I`,
    :func:`table_I_discrepancies` lists where the printed table differs).

Compilation: :func:`mp_function` compiles an expression once to Python code
for a *private* :class:`mpmath.MPContext` (its names ``mpmath.*`` are bound
to the context), so that evaluation never reads the global ``mpmath.mp``.
"""

from __future__ import annotations

from .errors import InvalidParameter

from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache

import sympy as sp

__all__ = [
    "U", "V", "u0", "delta", "eps", "U_Y", "U_y", "n", "s", "gamma", "lam", "U_m",
    "BUILTIN_KINDS", "BranchSolution", "derivable_kinds", "title", "family_of", "family_instance",
    "yield_expression", "derive", "derive_all", "realify_logs", "loading_residual", "strain_residual",
    "runtime_deviation", "table_I", "table_I_discrepancies", "saturation_gap", "mp_function",
    "numpy_function",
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

    Examples
    --------
    >>> d = derive("power2")
    >>> isinstance(d, BranchSolution), d.kind, str(d.from_rest)       # Table I: U = U_Y tanh(eps/U_Y)
    (True, 'power2', 'U_Y*tanh(varepsilon/U_Y)')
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
# The sympy side of each registered family (sympy stays out of vep_exact.families): for each kind of the
# registry, its derivation variants, each with (title, the family's parameters that the variant fixes, or
# None for a variant that is no parametrisation of the family, and h as (h on U >= 0, h on the plastic
# branch, U_y, U_Y)).  A registered kind without an entry here has no derivation (``derive`` says so).
def _power_forms(exponent):
    return lambda: ((U / U_Y) ** exponent, (U / U_Y) ** exponent, sp.Integer(0), U_Y)


_SYMPY_FORMS = {
    "heaviside": {
        "heaviside": ("Heaviside yield function (abrupt transition), eq.~(eq:hHeaviside)", {},
                      lambda: (sp.Piecewise((0, U < U_Y), (1, True)), sp.Integer(0), U_Y, U_Y)),
    },
    "linear": {
        "linear": ("Piecewise-linear yield function between $U_y$ and $U_Y$, eq.~(h\\_interpolate)", {},
                   lambda: (sp.Piecewise((0, U <= U_y), ((U - U_y) / (U_Y - U_y), True)),
                            (U - U_y) / (U_Y - U_y), U_y, U_Y)),
    },
    "power": {
        "power1": ("Power law $n = 1$", {"n": 1}, _power_forms(1)),
        "power2": ("Power law $n = 2$", {"n": 2}, _power_forms(2)),
        "power": ("Power law, general exponent $n$, eq.~(eq:hpowerlaw)", {}, _power_forms(n)),
    },
    "sin2": {
        "sin2": ("$\\sin^2$ yield function as implemented ($U_Y$ is the saturation yield)", {},
                 lambda: (sp.Piecewise((sp.sin(sp.pi * U / (2 * U_Y)) ** 2, U < U_Y), (1, True)),
                          sp.sin(sp.pi * U / (2 * U_Y)) ** 2, sp.Integer(0), U_Y)),
        # Table I's sin^2(U/U_Y), which saturates at (pi/2) U_Y: no parametrisation of Sin2 by its U_Y
        "sin2_paper": ("$\\sin^2(U/U_Y)$ as printed in Table I", None,
                       lambda: (sp.sin(U / U_Y) ** 2, sp.sin(U / U_Y) ** 2, sp.Integer(0), sp.pi * U_Y / 2)),
    },
}


def derivable_kinds():
    """The derivation kinds, in registry order: each registered family with a sympy form, by variant
    ("power1", "power2", "power" for the power law; "sin2_paper" is Table I's parametrisation).

    Examples
    --------
    >>> list(derivable_kinds())[:6]
    ['heaviside', 'linear', 'power1', 'power2', 'power', 'sin2']
    """
    from . import families

    return tuple(v for kind in families.builtin_kinds() for v in _SYMPY_FORMS.get(kind, {}))


def _variant(kind):
    for family_kind, variants in _SYMPY_FORMS.items():
        if kind in variants:
            return family_kind, variants[kind]
    raise InvalidParameter(f"kind={kind!r} must be one of {derivable_kinds()}")


def title(kind):
    """The title of the derivation of ``kind`` (LaTeX).

    Examples
    --------
    >>> title("power2")
    'Power law $n = 2$'
    """
    return _variant(kind)[1][0]


def family_of(kind):
    """(registry kind, the parameters the variant fixes) of a derivation kind, or None (no family).

    Examples
    --------
    >>> family_of("power2"), family_of("linear")
    (('power', {'n': 2}), ('linear', {}))
    """
    family_kind, (_, fixed, _) = _variant(kind)
    return None if fixed is None else (family_kind, dict(fixed))


#: the derivation kinds (see :func:`derivable_kinds`)
BUILTIN_KINDS = derivable_kinds()


def yield_expression(kind):
    """(h on U >= 0, h on the plastic branch, U_y, U_Y) as sympy expressions.

    Matches :mod:`vep_exact.families`: Sin2 is sin^2(pi U/(2 U_Y)) clipped to 1
    beyond U_Y (U_Y is its saturation yield); "sin2_paper" is Table I's
    sin^2(U/U_Y), which saturates at (pi/2) U_Y.

    Examples
    --------
    >>> [str(e) for e in yield_expression("power2")]
    ['U**2/U_Y**2', 'U**2/U_Y**2', '0', 'U_Y']
    """
    return _variant(kind)[1][2]()


def family_instance(kind, values):
    """The run-time yield function of a derivation kind at the sympy parameter values ``values``
    ({U_Y: ..., U_y: ..., n: ...}), its parameters given as Fractions (mp reads them exactly).

    Examples
    --------
    >>> family_instance("power2", {U_Y: sp.Rational(1, 2)})
    PowerLaw(U_Y=Fraction(1, 2), n=2)
    """
    from . import families

    got = family_of(kind)
    if got is None:
        raise InvalidParameter(f"kind={kind!r} is no parametrisation of a registered family")
    family_kind, fixed = got
    symbols = {"U_Y": U_Y, "U_y": U_y, "n": n}
    rational = lambda v: Fraction(int(v.p), int(v.q))  # noqa: E731
    params = {name: (fixed[name] if name in fixed else rational(sp.Rational(values[symbols[name]])))
              for name in families.parameters(family_kind)}
    return families.make(family_kind, **params)


# ----------------------------------------------------------------- helpers
def realify_logs(expr, sample=None):
    """Replace log(A) by log(-A) where A < 0 at the sample point of the branch.

    sympy's antiderivatives of 1/(U_Y - V) come as log(V - U_Y), complex on the
    branch V < U_Y; in a difference F(U) - F(u0) the i*pi parts cancel, so the
    real form uses log|A|.  The residual tests check the result.

    Examples
    --------
    Below U_Y the argument U - U_Y of the logarithm is negative: it becomes U_Y - U.

    >>> str(realify_logs(sp.log(U - U_Y), {U: sp.Rational(1, 2), U_Y: 1}))
    'log(-U + U_Y)'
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
    """:func:`derive` for every built-in kind, as a dict.

    Examples
    --------
    >>> d = derive_all()
    >>> sorted(d) == sorted(BUILTIN_KINDS), str(d["linear"].h_branch)
    (True, '(U - U_y)/(U_Y - U_y)')
    """
    return {k: derive(k) for k in BUILTIN_KINDS}


# ----------------------------------------------------------------- checks (a)
def loading_residual(kind):
    """(residual of U(u0, delta) in dU/d(delta) = 1 - h(U), U(u0, 0) - u0), simplified; both 0.

    Examples
    --------
    >>> loading_residual("power2")
    (0, 0)
    """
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
    """d eps(u0 -> U)/dU - 1/(1 - h(U)) and eps(u0 -> u0), simplified; both 0.

    Examples
    --------
    >>> strain_residual("sin2")
    (0, 0)
    """
    sol = derive(kind)
    r = sp.diff(sol.strain, U) - 1 / (1 - sol.h_branch)
    if kind == "power":
        r = sp.hyperexpand(r)
    return sp.simplify(sp.trigsimp(sp.simplify(r))), sp.simplify(sol.strain.subs(U, u0))


# ----------------------------------------------------------------- checks (b)
def runtime_deviation(kind, values, dps=60, samples=12, seed=11):
    """The run-time code of the family against the derivation: largest relative differences of its
    ``plastic_branch`` and ``plastic_strain`` at mp(dps) from the derived closed forms, at random points
    of the branch (U_y <= v0 < U_Y, loading strains 1e-8 .. 30 U_Y), as {"loading": ..., "strain": ...}.

    ``values``: the sympy parameter values ({U_Y: ..., U_y: ..., n: ...}, rationals).  Where the inverse is
    not closed (the general power law) "loading" measures the derived strain of the code's branch
    against the loading strain asked.

    Examples
    --------
    >>> dev = runtime_deviation("power2", {U_Y: sp.Rational(1, 2)}, dps=30, samples=3)
    >>> sorted(dev), all(v < 1e-25 for v in dev.values())
    (['loading', 'strain'], True)
    """
    import random

    from .context import mp

    sol = derive(kind)
    yf = family_instance(kind, values)
    ctx = mp(dps)
    m = ctx.mp
    strain = mp_function(sol.strain.subs(values), [u0, U])(m)
    load = mp_function(sol.loading.subs(values), [u0, delta])(m) if sol.loading is not None else None
    UYv, Uyv = m.mpf(sp.Rational(sol.U_Y.subs(values))), m.mpf(sp.Rational(sol.U_y.subs(values)))
    rng = random.Random(seed)
    worst = {"loading": m.zero, "strain": m.zero}
    for _ in range(samples):
        v0 = Uyv + (UYv - Uyv) * m.mpf(rng.uniform(0, 0.985))
        d = UYv * m.mpf(10) ** m.mpf(rng.uniform(-8, 1.5))
        got = yf.plastic_branch(ctx.array([v0]), ctx.array([d]), ctx)[0]
        if load is not None:
            ref = load(v0, d)
            dev = abs(got - ref) / abs(ref)
        else:
            dev = abs(strain(v0, got) - d) / d
        worst["loading"] = max(worst["loading"], dev)
        v1 = v0 + (UYv - v0) * m.mpf(rng.random())
        got = yf.plastic_strain(ctx.array([v0]), ctx.array([v1]), ctx)[0]
        ref = strain(v0, v1)
        worst["strain"] = max(worst["strain"], abs(got - ref) / (abs(ref) + m.mpf(10) ** -10))
    return worst


# ----------------------------------------------------------------- Table I
def table_I():
    """Rows of Table I: (row name, h as printed, U(eps) as printed, U(eps) derived).

    U(eps) is the elastic strain from rest (U = 0 at eps = 0, eps increasing).
    The printed column is U/U_Y; here both columns are U itself (printed ones
    multiplied by U_Y), so a dimensional slip shows up as a difference.

    Examples
    --------
    >>> rows = table_I()
    >>> len(rows), rows[0][0]
    (7, 'heaviside')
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
    to saturation (h'(U_sat) = 0), zero for an exponential one (h'(U_sat) finite).

    Examples
    --------
    h = (U/U_Y)^2 approaches U_Y exponentially (tanh): no algebraic gap.

    >>> saturation_gap("power2")
    0
    """
    sol = derive(kind)
    Usat = sol.U_Y
    rest = sol.from_rest.args[-1][0] if isinstance(sol.from_rest, sp.Piecewise) else sol.from_rest
    # U_y = U_Y/3 fixes the sign of U_Y - U_y for the limit (any 0 <= U_y < U_Y gives the same verdict)
    return sp.limit((eps * (Usat - rest)).subs(U_y, U_Y / 3), eps, sp.oo)


def table_I_discrepancies():
    """Where the printed Table I / eq. finite_Um differ from the derivation: list of (row, sentence).

    The n = 0 row (h = 1 identically, U = 0) agrees: h(0) = 1 makes the
    material purely plastic from the start.

    Examples
    --------
    >>> table_I_discrepancies()[0][0]
    'heaviside'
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


# the compilation of expressions lives in a module of its own (below the families, which compile a
# user's h with it); its public names are reachable from here too.  The derivation for a user h is
# vep_exact.symbolic_custom (it builds on this module).
from .symbolic_compile import mp_function, numpy_function  # noqa: E402
