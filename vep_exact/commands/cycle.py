"""The exact periodic cycle of eps = gamma sin(omega t): time, strain, U, stress, and its harmonics.

Prints ``--points`` samples over one period (from t = 0), then (in the table
format) the cycle amplitude U_m, the switch times, the first-harmonic moduli
and the odd harmonics with the Chebyshev LAOS measures.  ``--plot FILE``
writes the Lissajous-Bowditch curves (needs matplotlib).

Example::

    vep cycle --yield linear --U_Y 1 --U_y 0.5 --gamma 1.8 --points 16
"""

from __future__ import annotations

HELP = "the exact periodic cycle (t, strain, U, stress) and its harmonics"

#: largest --points (samples of one period held in memory)
MAX_POINTS = 200_000
#: largest --harmonics (the odd harmonics share one sampling of the stress)
MAX_HARMONIC = 999
#: units of the printed columns
UNITS = {"t": "s", "strain": "1", "U": "1", "stress": "Pa"}


def _title(material, args):
    """The plot title: the yield function and its parameters, mu, eta, gamma and omega, as typed."""
    from ..families import parameters

    names = ("a",) if args.yield_kind == "sin2-paper" else parameters(args.yield_kind)
    given = [f"{k} = {getattr(args, k)}" for k in names if getattr(args, k) is not None]
    yf = f"{args.yield_kind} ({', '.join(given)})" if given else args.yield_kind
    return f"{yf}, mu = {args.mu} Pa, eta = {args.eta} Pa s, gamma = {args.gamma}, omega = {args.omega} rad/s"


def add_arguments(p):
    from ..cli import _int_arg, add_material_options, add_output_options

    add_material_options(p)
    p.add_argument("--gamma", required=True,
                   help="strain amplitude (> 0); several, comma-separated: one cycle each (side by side with --jobs)")
    p.add_argument("--omega", default="1", help="pulsation in rad/s (> 0, default 1)")
    p.add_argument("--points", type=_int_arg("points"), default=32, help="samples per period (default 32)")
    p.add_argument("--harmonics", type=_int_arg("harmonics"), default=9, help="highest odd harmonic (default 9)")
    p.add_argument("--U0", default=None, metavar="NUMBER",
                   help="elastic strain the sample is prepared in, at t = 0 where eps = 0 (default: rest)")
    p.add_argument("--plot", default=None, metavar="FILE", help="write the Lissajous curves to FILE.png, .pdf or .svg (matplotlib)")
    p.add_argument("--certify", action="store_true",
                   help="certified Arb enclosures (needs --dps N, from rest): one record of U_m, the moduli and the "
                        "switch strains and times, each with its <name>_enclosure [lower, upper]")
    add_output_options(p)
    from ..cli_parallel import add_parallel_options

    add_parallel_options(p)


def run(args):
    import sys

    from ..cli import _number, context_from_args, emit, material_from_args
    from ..errors import InvalidParameter
    from ..formatting import format_number, format_value, write_comments
    from ..laos import harmonics, laos_measures, lissajous
    from ..outputs import FIGURE_FORMATS, check_output_file
    from ..plotting import lissajous_figure, require_matplotlib, save_figure_file
    from ..cycle import periodic_cycle
    from ..cycle_moduli import moduli

    material = material_from_args(args)
    ctx = context_from_args(args)
    gamma = args.gamma if "," in args.gamma else _number("gamma", args.gamma)
    omega = _number("omega", args.omega)
    if not 2 <= args.points <= MAX_POINTS:
        raise InvalidParameter(f"--points={args.points} must be between 2 and {MAX_POINTS}")
    if not 1 <= args.harmonics <= MAX_HARMONIC:
        raise InvalidParameter(f"--harmonics={args.harmonics} must be between 1 and {MAX_HARMONIC}")
    if args.plot is not None:  # before any work: a bad path or a missing matplotlib costs nothing
        check_output_file(args.plot, suffixes=FIGURE_FORMATS, what="--plot")
        require_matplotlib()
    U0 = None if args.U0 is None else _number("U0", args.U0)
    if args.certify:
        if "," in args.gamma:
            raise InvalidParameter("--certify takes one --gamma")
        return _certified(periodic_cycle(material, args.gamma, omega=args.omega, ctx=ctx, U0=U0, certify=True), args, ctx)
    if "," in args.gamma:
        return _several(material, args, ctx, omega, U0)
    c = periodic_cycle(material, gamma, omega=omega, ctx=ctx, U0=U0)
    emit(c.records(args.points), args, ctx, columns=["t", "strain", "U", "stress"], units=UNITS)
    if args.plot is not None:
        e, rate, s = lissajous(c, points=max(args.points, 256))
        save_figure_file(lissajous_figure(e, rate, s, title=_title(material, args)), args.plot)
    if args.json or args.json_units or args.csv:
        return 0
    r = moduli(material, gamma, omega=omega, ctx=ctx)
    f = lambda x: format_number(x, ctx)  # noqa: E731
    notes = [("U_m", f(c.U_m)), ("mean stress", f"{f(c.mean_stress)} Pa (U0 = {f(c.U0)}; cycle reached {c.approach})"),
             ("switch times", ", ".join(f(t) for t in c.switch_times)),
             ("G'", f"{f(r.storage)}  G'' = {f(r.loss)}  (error estimate {format_number(r.error_estimate[()], ctx, 3)})")]
    h = harmonics(c, nmax=args.harmonics)  # numbers of the context: all digits at --dps
    notes += [(f"harmonic {int(k)}: G'_n", f"{format_value(a, ctx)}  G''_n = {format_value(b, ctx)}")
              for k, a, b in zip(h.n, h.storage, h.loss)]
    write_comments(notes, sys.stdout, sep=" = ")
    laos = "  ".join(f"{k} = {f(v)}" for k, v in laos_measures(c).items())
    write_comments([("LAOS (exact)", laos)], sys.stdout, sep=": ")
    return 0


def _certified(c, args, ctx):
    """--certify: one record, the midpoints in the plain keys (U_m, storage_modulus, loss_modulus,
    switch_strain_k, switch_time_k) and [lower, upper] decimal strings in <name>_enclosure (JSON); the table
    and CSV print each enclosure as "lower..upper"."""
    from ..cli import digits_from_args, emit, output_format
    from ..formatting import json_value, write_json

    pairs = [("U_m", c.U_m, c.U_m_enclosure), ("storage_modulus", c.storage, c.storage_enclosure),
             ("loss_modulus", c.loss, c.loss_enclosure)]
    pairs += [(f"switch_strain_{k}", v, e) for k, (v, e) in enumerate(zip(c.switch_strains, c.switch_strain_enclosures), 1)]
    pairs += [(f"switch_time_{k}", v, e) for k, (v, e) in enumerate(zip(c.switch_times, c.switch_time_enclosures), 1)]
    if output_format(args) == "json":
        rec = {"gamma": json_value(c.gamma, ctx, digits_from_args(args))}
        for k, v, e in pairs:
            rec[k], rec[f"{k}_enclosure"] = json_value(v, ctx, digits_from_args(args)), list(e)
        write_json([rec])
        return 0
    rec = {"gamma": c.gamma}
    for k, v, e in pairs:
        rec[k], rec[f"{k}_enclosure"] = v, "..".join(e)
    emit([rec], args, ctx, columns=list(rec))
    return 0


def _several(material, args, ctx, omega, U0):
    """Several --gamma values: the cycles and their moduli on the executor of --jobs / --scheduler
    (vep_exact.parallel, the same digits whatever runs them), the samples of each after those of the one
    before with a gamma column; the table ends with U_m, G' and G'' of each amplitude."""
    import sys

    from ..cli import _number, emit
    from ..cli_parallel import executor_from_args
    from ..cycle_moduli import moduli
    from ..errors import InvalidParameter
    from ..formatting import format_number, write_comments
    from ..parallel import periodic_cycles

    if args.plot is not None:
        raise InvalidParameter("--plot takes one --gamma")
    texts = [_number("gamma", t.strip()) for t in args.gamma.split(",")]
    with executor_from_args(args) as ex:
        cycles = periodic_cycles(material, texts, omega, ctx=ctx, U0=U0, executor=ex, progress=args.progress)
        r = None if args.json or args.json_units or args.csv else moduli(
            material, [c.gamma for c in cycles], omega=omega, ctx=ctx, executor=ex, progress=args.progress)
    emit([{"gamma": c.gamma, **rec} for c in cycles for rec in c.records(args.points)], args, ctx,
         columns=["gamma", "t", "strain", "U", "stress"], units={"gamma": "1", **UNITS})
    if r is not None:
        f = lambda x: format_number(x, ctx)  # noqa: E731
        write_comments([(f"gamma = {t}", f"U_m = {f(c.U_m)}  G' = {f(r.storage[i])}  G'' = {f(r.loss[i])}  "
                         f"(error estimate {format_number(r.error_estimate[i], ctx, 3)})")
                        for i, (t, c) in enumerate(zip(texts, cycles))], sys.stdout, sep=": ")
    return 0
