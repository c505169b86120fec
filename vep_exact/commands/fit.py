"""Fit mu, eta, U_Y (and U_y or n) of the exact model to an amplitude sweep file.

The file holds strain amplitude, G', G'' and optionally the frequency (CSV or
whitespace-separated text, ``#`` comments, optional header; see
vep_exact.sweepio).  The fit starts from the paper's recipe (plateau of G',
low-amplitude G''/omega, crossing of the plateau with the G' ~ gamma^(-3/2)
law, with the corrected coefficient) and reports every parameter with its
standard uncertainty.  ``--yield all`` fits every built-in yield function and
ranks them by AIC.

Examples::

    vep fit sweep.csv --yield power --fix n=2
    vep fit sweep.txt --columns strain=0,Gp=2,Gpp=1 --strain-unit percent --json
    vep fit sweep.csv --yield all --plot fit.png
"""

from __future__ import annotations

HELP = "fit the model's parameters to an amplitude sweep (G', G'' vs strain amplitude)"



def _kinds():
    """The kinds the fit takes: the registry's families of number parameters."""
    from ..families import builtin_kinds

    return list(builtin_kinds())


def _parameter_names():
    """mu, eta and every parameter of a fitted family, in registry order."""
    from ..families import parameters

    names = ["mu", "eta"]
    for kind in _kinds():
        names += [k for k in parameters(kind) if k not in names]
    return names


def add_arguments(p):
    names = ", ".join(_parameter_names())
    p.add_argument("files", metavar="FILE", nargs="+",
                   help="data files: an amplitude sweep (strain amplitude, G', G'' [, frequency]) or, with "
                        "--protocol or several files, data of any protocol (plain CSV, TRIOS LIMS text, "
                        "RheoCompass CSV, .laos)")
    p.add_argument("--protocol", action="append", default=[], metavar="P",
                   help="protocol of each file, in order (one for all, or one per file; comma-separated or "
                        "repeated): sweep, creep, recovery, startup, flow, waveform, stress_waveform, or auto "
                        "(detected from the columns, the default)")
    p.add_argument("--each", action="store_true",
                   help="fit each file on its own (one record per file; side by side with --jobs) instead of "
                        "one material to all of them")
    p.add_argument("--interval", default="profile", choices=["profile", "covariance", "bootstrap"],
                   help="confidence intervals: profile likelihood (default), covariance (delta method) or a "
                        "residual bootstrap")
    p.add_argument("--level", default="0.95", help="confidence level of the intervals (default 0.95)")
    p.add_argument("--bootstrap", dest="n_boot", default="200", metavar="N",
                   help="bootstrap replicates with --interval bootstrap (default 200)")
    p.add_argument("--seed", default="0", help="seed of the bootstrap resampling (default 0)")
    p.add_argument("--strain-convention", dest="strain_convention", default="engineering",
                   choices=["engineering", "tensor"],
                   help="strain columns hold the engineering shear strain gamma (default) or the tensor "
                        "component epsilon_12 (doubled on reading)")
    p.add_argument("--yield", dest="yield_kind", default="heaviside", choices=_kinds() + ["all"],
                   help="yield function to fit (default heaviside; 'all' compares them by AIC/BIC)")
    p.add_argument("--fix", action="append", default=[], metavar="NAME=VALUE",
                   help=f"hold a parameter fixed ({names}); repeatable or comma-separated")
    p.add_argument("--columns", default=None,
                   help="column mapping, e.g. strain=0,Gp=1,Gpp=2,omega=3 (indices or header names)")
    p.add_argument("--strain-unit", dest="strain_unit", default=None, choices=["abs", "percent"],
                   help="strain amplitude unit (default: percent if the header says %%, else absolute)")
    p.add_argument("--frequency-unit", dest="frequency_unit", default=None, choices=["rad/s", "Hz"],
                   help="frequency column unit (default: Hz if the header says Hz, else rad/s)")
    p.add_argument("--omega", default=None,
                   help="pulsation in rad/s when the file has no frequency column (default 1)")
    p.add_argument("--residuals", default="log", choices=["log", "relative"],
                   help="log(model/data) (default) or (model-data)/data")
    p.add_argument("--recipe-only", dest="recipe_only", action="store_true",
                   help="only the paper's graphical recipe, no least-squares fit")
    p.add_argument("--eta-from", dest="eta_from", default="low", choices=["low", "min"],
                   help="recipe: eta from the low-amplitude G'' (default) or its minimum")
    p.add_argument("--plot", default=None, metavar="FILE",
                   help="save a plot of the data and the fit (every candidate with --yield all) to FILE.png, "
                        ".pdf or .svg (matplotlib)")
    p.add_argument("--json", action="store_true", help="print JSON")
    from ..cli_parallel import add_parallel_options

    add_parallel_options(p)


def _parse_fix(items):
    from ..errors import InvalidParameter, finite_float

    names = _parameter_names()
    listed = ", ".join(names)
    out = {}
    for item in items:
        for part in item.split(","):
            part = part.strip()
            if not part:
                continue
            if "=" not in part:
                raise InvalidParameter(f"--fix {part!r} must be NAME=VALUE (NAME one of {listed})")
            k, v = (s.strip() for s in part.split("=", 1))
            if k not in names:
                raise InvalidParameter(f"--fix {part!r}: unknown parameter {k!r} ({listed})")
            out[k] = finite_float(v, f"--fix {part!r}: {v!r}")
    return out


def run(args):
    import math

    from ..errors import InvalidParameter

    args.omega_given = args.omega is not None
    if args.omega is None:
        args.omega = "1"
    try:
        omega = float(args.omega)
    except ValueError:
        raise InvalidParameter(f"--omega={args.omega!r} is not a number") from None
    if not (math.isfinite(omega) and omega > 0):
        raise InvalidParameter(f"--omega={args.omega!r} must be > 0")
    fix = _parse_fix(args.fix)
    if args.plot is not None:  # before the fit: a bad path or a missing matplotlib costs nothing
        from ..outputs import FIGURE_FORMATS, check_output_file
        from ..plotting import require_matplotlib

        check_output_file(args.plot, suffixes=FIGURE_FORMATS, what="--plot")
        require_matplotlib()
    try:
        if _protocol_path(args):
            return _run_protocols(args, omega, fix)
        return _run(args, omega, fix)
    except InvalidParameter as exc:
        raise InvalidParameter(_command_line_hint(str(exc))) from None


def _protocol_path(args):
    """True unless the command is the classic one: one amplitude-sweep file (or sweep-only options)."""
    if args.protocol or len(args.files) > 1 or args.each:
        return True
    if args.columns is not None or args.recipe_only:
        return False
    from ..errors import InvalidParameter
    from ..instruments import read_measurements

    try:
        ms = read_measurements(args.files[0], strain_unit=args.strain_unit, frequency_unit=args.frequency_unit,
                               strain_convention=args.strain_convention)
    except InvalidParameter:
        return False   # the sweep reader says what is wrong with it
    return not all(m.protocol == "sweep" for m in ms)


def _numbers(args):
    from ..errors import InvalidParameter, check_int, finite_float

    level = finite_float(args.level, f"--level={args.level!r}")
    if not 0 < level < 1:
        raise InvalidParameter(f"--level={args.level!r} must be between 0 and 1")
    try:
        n_boot, seed = int(args.n_boot), int(args.seed)
    except ValueError:
        raise InvalidParameter(f"--bootstrap={args.n_boot!r} and --seed={args.seed!r} must be integers") from None
    check_int("--bootstrap", n_boot, 10, 100000)
    return level, n_boot, seed


def _run_protocols(args, omega, fix):
    """One material fitted to every file (or each file alone), with intervals (commands/fit_protocols.py)."""
    from ..cli_parallel import executor_from_args
    from ..errors import InvalidParameter
    from ..formatting import write_json
    from .fit_protocols import fit_files, read_files

    if args.yield_kind == "all" and args.each:
        raise InvalidParameter("--yield all compares the yield functions on all the files together: drop --each")
    if args.recipe_only or args.columns is not None:
        raise InvalidParameter("--recipe-only and --columns apply to one amplitude-sweep file only")
    level, n_boot, seed = _numbers(args)
    read = read_files(args.files, args.protocol, strain_unit=args.strain_unit, frequency_unit=args.frequency_unit,
                      strain_convention=args.strain_convention,
                      omega=omega if args.omega_given else None)
    if args.yield_kind == "all":
        return _compare_protocols(args, read, fix, level, n_boot, seed)
    with executor_from_args(args) as ex:
        out = fit_files(read, args.yield_kind, fix, args.interval, level, each=args.each, n_boot=n_boot, seed=seed,
                        executor=ex, progress=args.progress)
    if args.plot is not None:
        from ..fitting.plot_measurements import plot_measurements

        ms = [m for _, group in read for m in group]
        models = [fit for fit, _ in out]
        if args.each:
            plot_measurements(ms, [_OneFile(models)], labels=[f"{args.yield_kind} fit"], path=args.plot)
        else:
            plot_measurements(ms, models, labels=[f"{args.yield_kind} fit"], path=args.plot)
    records = [rec for _, rec in out]
    if args.json:
        write_json(records if args.each else records[0])
        return 0
    for (fit, rec), (name, _) in zip(out, read if args.each else [(", ".join(args.files), None)]):
        print(f"{name}:")
        print(fit.summary())
        for k in fit.free:
            lo, hi = rec[f"{k}_interval"]
            shown = lambda v: "-inf" if v is None and lo is v else ("inf" if v is None else f"{v:.6g}")  # noqa: E731
            print(f"  {k:>4} {int(round(level * 100))} % interval ({args.interval}): [{shown(lo)}, {shown(hi)}]"
                  f"  {rec['identifiability'].get(k, '')}")
        if not fit.success:
            print(f"  warning: the optimiser did not converge ({fit.message})")
    return 0


def _compare_protocols(args, read, fix, level, n_boot, seed):
    """--yield all on data of any protocols: every family fitted jointly, ranked by AIC, BIC and 3-fold
    held-out residuals (vep_exact.fitting.compare_models on JointData)."""
    from ..cli_parallel import executor_from_args
    from ..fitting import compare_models
    from ..fitting.compare import JointData, fit_joint_candidate, joint_subset
    from ..formatting import write_json
    from .fit_protocols import record

    ms = [m for _, group in read for m in group]
    kinds = _kinds()

    def fix_for(kind):
        from ..families import parameters

        return {k: v for k, v in fix.items() if k in {"mu", "eta"} | set(parameters(kind))}

    with executor_from_args(args) as ex:
        rows = []
        for kind in kinds:   # each family with the fixed values that belong to it
            c = compare_models(JointData(ms), [kind], fit=fit_joint_candidate, subset=joint_subset, folds=0,
                               executor=ex, progress=args.progress, fix=fix_for(kind))
            rows += c.records
    from ..fitting.compare import Comparison

    for r in rows:   # the fits' own AIC and BIC (the same ranking; the numbers the summaries print)
        if r["fit"] is not None:
            r.update(aic=r["fit"].aic, bic=r["fit"].bic, rss=r["fit"].rss)
    table = Comparison(sorted(rows, key=lambda r: (r["aic"] is None, r["aic"] or 0.0)), 0, 0)
    ok = [r for r in table.records if r["aic"] is not None]
    if not ok:
        raise InvalidParameter("no yield function could be fitted: " + "; ".join(str(r["error"]) for r in rows))
    best_aic, best_bic = min(r["aic"] for r in ok), min(r["bic"] for r in ok)
    import math

    weights = [math.exp(-0.5 * (r["aic"] - best_aic)) for r in ok]
    for r, w in zip(ok, weights):
        r.update(delta_aic=r["aic"] - best_aic, delta_bic=r["bic"] - best_bic, akaike_weight=w / sum(weights))
    best = ok[0]["fit"]
    if args.plot is not None:
        from ..fitting.plot_measurements import plot_measurements

        plot_measurements(ms, [r["fit"] for r in ok], labels=[r["name"] for r in ok], path=args.plot)
    rec = record(best, read, args.interval, level, n_boot=n_boot, seed=seed)
    if args.json:
        write_json({"ranking": [{k: v for k, v in r.items() if k != "fit"} for r in table.records], "best": rec})
        return 0
    print(table.table())
    print()
    print(best.summary())
    return 0


class _OneFile:
    """The prediction of the fit of the file a data set came from (``--each`` plots)."""

    def __init__(self, fits):
        self.fits = fits

    def predict(self, measurement):
        for f in self.fits:
            if any(m is measurement for m in f.measurements):
                return f.predict(measurement)
        raise KeyError(measurement.source)


def _command_line_hint(message):
    """A fitting message rephrased in the options of this command (the library speaks of keywords)."""
    return message.replace("give a starting value start={'U_Y': ...} or fix U_Y",
                           "fix it on the command line, e.g. --fix U_Y=0.05")


def _run(args, omega, fix):
    from ..errors import InvalidParameter
    from ..families import parameters
    from ..fitting import compare_yield_functions, fit_sweep, recipe
    from ..fitting.parameters import shape_keywords
    from ..formatting import json_value, write_json
    from ..sweepio import read_sweep

    sweep = read_sweep(args.files[0], columns=args.columns, strain_unit=args.strain_unit,
                       frequency_unit=args.frequency_unit)
    kinds = _kinds() if args.yield_kind == "all" else [args.yield_kind]

    def shape_kw(kind):  # the recipe's shape from the fixed values (U_y_ratio = U_y/U_Y, n)
        return shape_keywords(kind, fix)

    def fix_for(kind):
        allowed = {"mu", "eta"} | set(parameters(kind))
        bad = set(fix) - allowed
        if bad and len(kinds) == 1:
            raise InvalidParameter(f"--fix {', '.join(sorted(bad))}: not a parameter of the {kind} model")
        return {k: v for k, v in fix.items() if k in allowed}

    if args.recipe_only:
        recs = [recipe(sweep, omega=omega, yield_function=kind, eta_from=args.eta_from, **shape_kw(kind))
                for kind in kinds]
        out = [{"yield": rec.yield_kind, **rec.params(), "coefficient": rec.coefficient, "crossing": rec.crossing,
                "slope": rec.slope, "notes": list(rec.notes)} for rec in recs]
        if args.json:
            write_json(out if len(out) > 1 else out[0])
        else:
            for rec, r in zip(recs, out):
                print(f"recipe ({r['yield']}, C = {r['coefficient']:.6g}, crossing gamma_c = {r['crossing']:.6g}):")
                for k in rec.params():
                    print(f"  {k:>4} = {r[k]:.6g}")
                print(f"  large-amplitude slope of G': {r['slope']:.3f} (model: -1.5)")
                for n_ in r["notes"]:
                    print(f"  note: {n_}")
        return 0

    if len(kinds) == 1:
        fits = [fit_sweep(sweep, omega=omega, yield_function=kinds[0], fix=fix_for(kinds[0]),
                          residuals=args.residuals, **shape_kw(kinds[0]))]
        table = None
    else:
        from ..cli_parallel import executor_from_args

        with executor_from_args(args) as ex:   # the fits side by side; the same table whatever the executor
            table = compare_yield_functions(sweep, kinds=kinds, omega=omega, residuals=args.residuals,
                                            fix={k: fix_for(k) for k in kinds}, executor=ex, progress=args.progress)
        fits = [r["fit"] for r in table]
    best = fits[0]
    if args.plot is not None:  # every candidate with --yield all, best first
        from ..fitting.plot import plot_fits

        plot_fits(fits, args.plot)

    level, n_boot, seed = _numbers(args)

    def fit_json(f):
        from .fit_protocols import interval_keys

        return {"yield": f.yield_kind, **interval_keys(f, args.interval, level, n_boot=n_boot, seed=seed),
                "params": f.params, "stderr": {k: json_value(v, None)
                                                                      for k, v in f.stderr.items()},
                "free": list(f.free), "at_bound": list(f.at_bound), "rss": f.rss, "aic": f.aic, "bic": f.bic,
                "points": int(f.gamma.size), "residuals": f.residual_kind, "success": f.success,
                "message": f.message, "recipe": f.start.params(),
                "curves": [{"gamma": float(a), "omega": float(o), "Gp": float(b), "Gpp": float(c),
                            "Gp_fit": float(d), "Gpp_fit": float(e), "residual_Gp": float(r1),
                            "residual_Gpp": float(r2)}
                           for a, o, b, c, d, e, r1, r2 in zip(f.gamma, f.omega, f.Gp, f.Gpp, f.Gp_fit, f.Gpp_fit,
                                                              f.residuals[0], f.residuals[1])]}

    if args.json:
        if table is None:
            doc = fit_json(best)
        else:
            doc = {"ranking": [{k: v for k, v in r.items() if k != "fit"} for r in table],
                   "fits": [fit_json(f) for f in fits]}
        write_json(doc)
        return 0
    if table is not None:
        print(f"{'yield':>10}  {'free':>4}  {'rss':>12}  {'AIC':>10}  {'BIC':>10}  {'dAIC':>8}  {'weight':>7}")
        for r in table:
            print(f"{r['kind']:>10}  {r['free']:>4}  {r['rss']:12.5g}  {r['aic']:10.2f}  {r['bic']:10.2f}  "
                  f"{r['delta_aic']:8.2f}  {r['akaike_weight']:7.3f}")
        print()
    for f in fits[:1] if table is None else fits:
        print(f.summary())
        rp = f.start.params()
        print("  recipe start: " + ", ".join(f"{k}={v:.6g}" for k, v in rp.items()))
        if not f.success:
            print(f"  warning: the optimiser did not converge ({f.message})")
    return 0
