"""Model comparison: yield functions (built-in families and user formulas) ranked on the same data.

Every candidate is fitted to the same data by one fit callable ``fit(candidate, data, **options)``
(default :func:`fit_candidate`, the sweep fit :func:`~.fit.fit_sweep`; a fit of other protocols
with the same result interface plugs in the same way: a result with ``problem``, ``z``,
``params`` and ``free``, and a callable that accepts the keywords ``start`` and ``fix``, dicts of
natural values).  Three rankings:

* AIC = -2 log L + 2k and BIC = -2 log L + k log N, with -2 log L = sum_b n_b log(RSS_b / n_b)
  at the fit's optimum (the noise variance of each block profiled out, :mod:`.likelihood`; the
  variances are common to every candidate and not counted in k, the free parameters), N = sum_b n_b;
  Akaike weights exp(-dAIC/2), normalised;
* held-out residuals: k-fold cross-validation.  The data points are split into ``folds`` groups
  by a permutation seeded by ``seed``; for each group the candidate is refitted to the other points
  (started from its all-data fit) and scored on the group by the sum of squares of its residuals
  there with every parameter held (``fix`` = the fold's parameters).  The score is the sum over the
  groups (``cv_rss``), the same weighted residuals as the fit's objective.

A user formula is a :class:`~vep_exact.families.CustomYield`, or its text, in the unit variable:
h(U) of the yield function with U_Y = 1 (h reaches 1 at U = 1), which the fit rescales by its
U_Y, h(U/U_Y).  Its sweep fit adjusts mu, eta and U_Y: the moduli depend on gamma/U_Y only
(:func:`~.model.model_moduli`), those of the unit material (mu = 1, eta = 0, U_Y = 1) are
computed at x = gamma/U_Y (:class:`UnitFormula`, through the ``model`` hook of the sweep fit,
:func:`~.model.model_moduli`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidParameter, NoConvergence, VepError, check_int
from .likelihood import Likelihood

__all__ = ["UnitFormula", "fit_candidate", "compare_models", "Comparison", "candidate_name", "JointData", "joint_subset",
           "fit_joint_candidate"]


class UnitFormula:
    """The unit moduli of a user formula h(U) at U_Y = 1: the ``model`` hook of the sweep fit.

    ``UnitFormula(formula)(unit, x)`` returns (G'/mu, G''_plastic/mu) of the material mu = 1,
    eta = 0 with yield function h at the amplitudes x = gamma/U_Y (``unit`` is ignored).  Pickles by
    its text.

    Examples
    --------
    ``Min(1, U**2)`` is the power law n = 2 at U_Y = 1:

    >>> import numpy as np
    >>> from vep_exact.fitting import model_moduli
    >>> m = UnitFormula("Min(1, U**2)")
    >>> x = np.array([0.5, 2.0, 8.0])
    >>> gp, gpp = m(None, x)
    >>> bool(np.allclose(gp, model_moduli("power", 1.0, 0.0, 1.0, x, n=2)[0], rtol=1e-12))
    True
    """

    def __init__(self, formula):
        from ..families.custom import CustomYield

        # a yield function given already (its kind, through the family protocol), else the text of one
        yf = formula if getattr(formula, "kind", None) == "custom" else CustomYield(formula)
        if abs(float(yf.U_Y) - 1.0) > 1e-9:
            raise InvalidParameter(f"the formula {yf.formula!r} reaches h = 1 at U = {float(yf.U_Y):.6g}: give the "
                                   "shape at U_Y = 1 (h reaching 1 at U = 1), the fit rescales it by U_Y")
        self.yield_function = yf
        self.formula = yf.formula

    def __getstate__(self):
        return {"formula": self.formula}

    def __setstate__(self, state):
        self.__init__(state["formula"])

    def __call__(self, unit, x):
        from ..cycle_moduli import moduli
        from ..material import Material

        res = moduli(Material(1.0, 0.0, self.yield_function), np.asarray(x, dtype=float))
        return np.asarray(res.storage, dtype=float), np.asarray(res.loss, dtype=float)


def candidate_name(candidate):
    """The name a candidate is listed under: its kind, or ``custom: <formula>``.

    Examples
    --------
    >>> candidate_name("power"), candidate_name("Min(1, U**2)")
    ('power', 'custom: Min(1, U**2)')
    """
    from .parameters import fit_kinds

    if isinstance(candidate, str):
        return candidate if candidate in fit_kinds() else f"custom: {candidate}"
    return f"custom: {getattr(candidate, 'formula', candidate)}"


def _as_candidate(candidate):
    from .parameters import fit_kinds

    if isinstance(candidate, str) and candidate in fit_kinds():
        return candidate
    if isinstance(candidate, UnitFormula):
        return candidate
    return UnitFormula(candidate)


def fit_candidate(candidate, data, **options):
    """The sweep fit of one candidate: a kind of yield function or a user formula at U_Y = 1.

    A kind is fitted by :func:`~.fit.fit_sweep`.  A formula is fitted as mu, eta and U_Y with the
    unit moduli of :class:`UnitFormula` (the result's ``yield_kind`` is then that of the fit's
    parametrisation, ``heaviside``: mu, eta, U_Y; ``result.problem.model`` holds the formula).
    ``data`` is a Sweep or (gamma, Gp, Gpp).

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.fitting import model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 12)
    >>> f = fit_candidate("sin2", (g, *model_moduli("sin2", 1.7e3, 30.0, 0.045, g)))
    >>> round(f.params["U_Y"], 9)
    0.045
    """
    from .fit import fit_sweep

    c = _as_candidate(candidate)
    sw = _as_data(data)
    if isinstance(c, str):
        return fit_sweep(sw, yield_function=c, **options)
    if options.get("yield_function") not in (None, "heaviside") or options.get("model") is not None:
        raise InvalidParameter("a formula candidate sets the yield function and the model itself")
    options = {k: v for k, v in options.items() if k not in ("yield_function", "model")}
    return fit_sweep(sw, yield_function="heaviside", model=c, **options)


def _as_data(data):
    from ..sweepio import Sweep
    from .recipe import as_sweep

    if isinstance(data, Sweep):
        return data
    if isinstance(data, (tuple, list)) and len(data) in (3, 4):
        return as_sweep(data[0], data[1], data[2], data[3] if len(data) == 4 else None)
    return data


def sweep_subset(data, index):
    """The points ``index`` of a sweep (the default ``subset`` of :func:`compare_models`)."""
    from ..sweepio import Sweep

    sw = _as_data(data)
    i = np.asarray(index, dtype=int)
    return Sweep(sw.gamma[i], sw.Gp[i], sw.Gpp[i], None if sw.omega is None else sw.omega[i], sw.source)


def _information(result):
    """(-2 log L, k, N) of a result at its optimum."""
    like = Likelihood(result.problem, result.z)
    n = float(like.counts.sum())
    m2 = float(like.counts @ np.log(like.rss(like.r_hat) / like.counts))
    return m2, len(result.free), n


@dataclass
class Comparison:
    """Candidates fitted to the same data, ranked.

    Attributes
    ----------
    records : list of dict
        One per candidate, sorted by AIC (failed fits last): name, free, rss, aic, bic, delta_aic,
        akaike_weight, delta_bic, cv_rss, cv_rank, the parameters, ``fit`` (the result) and
        ``error`` (None, or why the fit failed).
    folds : int
    seed : int

    Examples
    --------
    >>> c = Comparison([{"name": "a", "aic": 1.0, "bic": 2.0, "cv_rss": 0.5}], 3, 0)
    >>> c.best(), c.best("cv")
    ('a', 'a')
    """

    records: list
    folds: int
    seed: int
    data: object = field(default=None, repr=False)

    def best(self, by="aic"):
        """The name of the best candidate by "aic", "bic" or "cv"."""
        key = {"aic": "aic", "bic": "bic", "cv": "cv_rss"}.get(by)
        if key is None:
            raise InvalidParameter(f"by={by!r} must be 'aic', 'bic' or 'cv'")
        ok = [r for r in self.records if r.get(key) is not None and math.isfinite(r[key])]
        if not ok:
            raise NoConvergence("no candidate could be ranked")
        return min(ok, key=lambda r: r[key])["name"]

    def ranking(self, by="aic"):
        """Names ordered by "aic", "bic" or "cv" (failed candidates last)."""
        key = {"aic": "aic", "bic": "bic", "cv": "cv_rss"}[by]
        return [r["name"] for r in sorted(self.records, key=lambda r: (r.get(key) is None or not math.isfinite(
            r[key]), r.get(key) if r.get(key) is not None and math.isfinite(r[key]) else 0.0))]

    def table(self):
        """A text table of every candidate: free parameters, RSS, AIC, BIC, their differences, CV score."""
        cols = ("name", "free", "rss", "aic", "delta_aic", "akaike_weight", "bic", "delta_bic", "cv_rss", "cv_rank")
        rows = [cols]
        for r in self.records:
            row = []
            for c in cols:
                v = r.get(c)
                row.append("-" if v is None else (f"{v:.6g}" if isinstance(v, float) else str(v)))
            rows.append(tuple(row))
        w = [max(len(row[i]) for row in rows) for i in range(len(cols))]
        lines = ["  ".join(s.rjust(w[i]) if i else s.ljust(w[i]) for i, s in enumerate(row)) for row in rows]
        for r in self.records:
            if r.get("error"):
                lines.append(f"{r['name']}: {r['error']}")
        return "\n".join(lines)

    def plot(self, path=None):
        """Every candidate overlaid on the data (:func:`~.plot.plot_comparison`)."""
        from .plot import plot_comparison

        return plot_comparison(self, path=path)


def _fit_task(fit, candidate, data, options):
    try:
        return fit(candidate, data, **options), None
    except (VepError, ArithmeticError, ValueError) as exc:
        return None, f"{type(exc).__name__}: {exc}"


def _cv_task(fit, candidate, data, train, test, start, fixed, options, subset):
    """The held-out sum of squares of one fold (None when the fold's fit fails)."""
    try:
        res = fit(candidate, subset(data, train), start=start, **options)
        fix = dict(fixed)
        fix.update(res.params)
        held = fit(candidate, subset(data, test), **{**options, "fix": fix})
    except (VepError, ArithmeticError, ValueError):
        return None
    r = np.asarray(held.problem.resid(held.z), dtype=float)
    return float(r @ r)


def compare_models(data, candidates=None, *, fit=None, folds=5, seed=0, subset=None, executor=None, progress=None,
                   **options):
    """Fit every candidate to ``data`` and rank them by AIC, BIC and k-fold held-out residuals.

    Parameters
    ----------
    data : Sweep or (gamma, Gp, Gpp)
        The data (any data the fit callable takes, with ``subset``).
    candidates : iterable, optional
        Kinds (``"heaviside"``, ``"linear"``, ``"power"``, ``"sin2"``; default all of them),
        :class:`~vep_exact.families.CustomYield` or formula texts at U_Y = 1.
    fit : callable, optional
        ``fit(candidate, data, **options)``; default :func:`fit_candidate`.
    folds : int
        Groups of the cross-validation (0: none); needs ``len(data)`` points.
    seed : int
        Seeds the permutation of the points.
    subset : callable, optional
        ``subset(data, index)``, the data at the points ``index`` (default: of a sweep).
    executor, progress
        Run the fits on a ``concurrent.futures.Executor`` with a bar (:mod:`vep_exact.parallel`);
        the result does not depend on them.
    **options
        Passed to every fit (e.g. ``omega``, ``residuals``).

    Returns
    -------
    Comparison

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.fitting import model_moduli
    >>> g = 0.045 * np.geomspace(1e-2, 100, 16)
    >>> data = (g, *model_moduli("sin2", 1.7e3, 30.0, 0.045, g))
    >>> c = compare_models(data, ["heaviside", "sin2"], folds=2)
    >>> c.best("aic"), c.best("bic"), c.best("cv"), len(c.records)
    ('sin2', 'sin2', 'sin2', 2)
    """
    from ..parallel import map_chunks
    from .parameters import fit_kinds

    fit = fit_candidate if fit is None else fit
    subset = sweep_subset if subset is None else subset
    folds = check_int("folds", folds, 0)
    cands = list(fit_kinds() if candidates is None else candidates)
    if not cands:
        raise InvalidParameter("no candidate to compare")
    cands = [_as_candidate(c) if fit is fit_candidate else c for c in cands]
    names = [candidate_name(c.formula if isinstance(c, UnitFormula) else c) for c in cands]
    if len(set(names)) != len(names):
        raise InvalidParameter(f"candidates listed twice: {names}")
    full = map_chunks(_fit_task, [(fit, c, data, options) for c in cands], executor, progress, desc="fits", unit="fit")

    cv = {}
    if folds:
        m = len(_as_data(data)) if subset is sweep_subset else len(data)
        if folds < 2 or folds > m:
            raise InvalidParameter(f"folds={folds} must lie between 2 and the {m} points (or be 0)")
        perm = np.random.default_rng(seed).permutation(m)
        groups = [np.sort(g) for g in np.array_split(perm, folds)]
        tasks, owners = [], []
        for j, (c, (res, _)) in enumerate(zip(cands, full)):
            if res is None:
                continue
            fixed = dict(options.get("fix") or {})
            start = {k: v for k, v in res.params.items() if k not in fixed}
            for g in groups:
                train = np.setdiff1d(np.arange(m), g)
                tasks.append((fit, c, data, train, g, start, fixed, options, subset))
                owners.append(j)
        scores = map_chunks(_cv_task, tasks, executor, progress, desc="cross-validation", unit="fit")
        for j, s in zip(owners, scores):
            cv.setdefault(j, []).append(s)

    records = []
    for j, (name, (res, err)) in enumerate(zip(names, full)):
        rec = {"name": name, "free": None, "rss": None, "aic": None, "bic": None, "cv_rss": None, "error": err}
        if res is not None:
            m2, k, n = _information(res)
            s = cv.get(j)
            rec.update(free=k, rss=float(res.problem.resid(res.z) @ res.problem.resid(res.z)), aic=m2 + 2 * k,
                       bic=m2 + k * math.log(n),
                       cv_rss=None if s is None or any(v is None for v in s) else float(sum(s)))
            if s is not None and any(v is None for v in s):
                rec["error"] = f"{sum(v is None for v in s)} of {len(s)} cross-validation fits failed"
            rec.update({k: float(v) for k, v in res.params.items()})
        rec["fit"] = res
        records.append(rec)
    ok = [r for r in records if r["aic"] is not None]
    if ok:
        best_aic = min(r["aic"] for r in ok)
        best_bic = min(r["bic"] for r in ok)
        rel = np.array([math.exp(-0.5 * (r["aic"] - best_aic)) for r in ok])
        for r, w in zip(ok, rel / rel.sum()):
            r.update(delta_aic=r["aic"] - best_aic, akaike_weight=float(w), delta_bic=r["bic"] - best_bic)
    scored = sorted((r for r in records if r["cv_rss"] is not None), key=lambda r: r["cv_rss"])
    for i, r in enumerate(scored):
        r["cv_rank"] = i + 1
    records.sort(key=lambda r: (r["aic"] is None, r["aic"] if r["aic"] is not None else 0.0))
    return Comparison(records, folds, int(seed), data)


class JointData:
    """Data sets of any protocols as the data of :func:`compare_models` (its rows are the points of the folds).

    ``compare_models(JointData(measurements), fit=fit_joint_candidate, subset=joint_subset)`` ranks yield
    functions on a joint fit (:func:`~.joint.fit_measurements`).  The rows of every data set take part in
    the folds, except those of recovery data sets (the start of each stress step is read from the rows,
    so a recovery test is kept whole in every training set and never scored).

    Examples
    --------
    >>> from vep_exact.measurement import Measurement
    >>> d = JointData([Measurement("flow", {"rate": [1.0, 2.0, 3.0], "stress": [4.0, 5.0, 6.0]})])
    >>> len(d), [len(m) for m in joint_subset(d, [0, 2]).measurements]
    (3, [2])
    """

    def __init__(self, measurements, keep=None):
        from ..measurement import Measurement

        self.measurements = [measurements] if isinstance(measurements, Measurement) else list(measurements)
        self.keep = [m for m in self.measurements if m.protocol == "recovery"] if keep is None else list(keep)
        self._rows = [(i, j) for i, m in enumerate(self.measurements) if m.protocol != "recovery"
                      for j in range(len(m))]

    def __len__(self):
        return len(self._rows)


def joint_subset(data, index):
    """The rows ``index`` of :class:`JointData` (each data set cut to its chosen rows; recovery sets whole)."""
    from ..measurement import Measurement

    chosen = {}
    for k in np.asarray(index, dtype=int):
        i, j = data._rows[k]
        chosen.setdefault(i, []).append(j)
    out = []
    for i, m in enumerate(data.measurements):
        if m.protocol == "recovery" or i not in chosen:
            continue
        rows = np.sort(np.asarray(chosen[i]))
        lines = None if m.lines is None else m.lines[rows]
        out.append(Measurement(m.protocol, {k: v[rows] for k, v in m.columns.items()}, m.conditions, m.source,
                               lines, m.notes))
    sub = JointData(out + data.keep, keep=data.keep)
    return sub


def fit_joint_candidate(candidate, data, start=None, fix=None, **options):
    """The joint fit (:func:`~.joint.fit_measurements`) of a kind of yield function to :class:`JointData`.

    A data set too small for the held-out evaluation of a fold (fewer rows than the sinusoid of a
    waveform needs) makes that fold fail, which :func:`compare_models` reports.

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact.measurement import Measurement
    >>> rate = np.geomspace(0.1, 10, 8)
    >>> f = fit_joint_candidate("heaviside", JointData([Measurement("flow", {"rate": rate, "stress": 40 + 3 * rate})]))
    >>> round(f.params["eta"], 9)
    3.0
    """
    from .joint import fit_measurements
    from .parameters import fit_kinds

    if not (isinstance(candidate, str) and candidate in fit_kinds()):
        raise InvalidParameter(f"a joint fit compares the kinds {', '.join(fit_kinds())}; a user formula "
                               f"({candidate!r}) is compared on a sweep: compare_models(sweep, [...])")
    ms = data.measurements if isinstance(data, JointData) else data
    return fit_measurements(ms, candidate, start=start, fix=fix, **options)
