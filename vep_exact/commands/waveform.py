"""Exact LAOS waveform: the periodic (t, strain, stress) signal sampled as a rheometer would.

Writes CSV (``# key=value`` comments, then ``t,strain,stress``) or RepTate's
``.laos`` format (first line ``omega=..;gamma=..;``, comments, column line
``time gamma sigma``, tab-separated rows), with the exact first-harmonic
moduli, the harmonics, and the LAOS measures both as exact limits and as the
truncated sums over ``--harmonics`` harmonics, in the comments.  Samples on the
half-step grid t_j = (j + 1/2) T/N (none on a strain zero crossing), two
periods by default, so that MITlaos-type tools (RepTate's LAOS application)
trim and analyse the file correctly.

Example::

    vep waveform --yield power --U_Y 0.045 --n 2 --mu 1700 --eta 30 --gamma 0.2 \\
        --omega 1 --format laos --out emulsion.laos
"""

from __future__ import annotations

HELP = "exact periodic LAOS signal (t, strain, stress) as CSV or RepTate .laos"


def add_arguments(p):
    from ..cli import _int_arg, add_material_options

    add_material_options(p)
    p.add_argument("--gamma", required=True,
                   help="strain amplitude (dimensionless, > 0); several, comma-separated: one file each, --out "
                        "naming them with {gamma} (the amplitude as typed), side by side with --jobs")
    p.add_argument("--omega", default="1", help="pulsation in rad/s (default 1)")
    p.add_argument("--points-per-cycle", dest="points_per_cycle", type=_int_arg("points-per-cycle"), default=1024,
                   help="samples per period, even (default 1024), at t_j = (j + 1/2) T/N: none on a strain zero crossing")
    p.add_argument("--cycles", type=_int_arg("cycles"), default=2,
                   help="number of periods (default 2: MITlaos-type tools analyse K - 1 of K cycles)")
    p.add_argument("--U0", default=None, metavar="NUMBER",
                   help="elastic strain the sample is prepared in, at t = 0 where eps = 0 (default: rest)")
    p.add_argument("--harmonics", type=_int_arg("harmonics"), default=15,
                   help="highest odd harmonic reported in the comments (default 15)")
    p.add_argument("--no-analysis", dest="no_analysis", action="store_true",
                   help="samples only, without the exact moduli/harmonics (fast for --yield custom)")
    p.add_argument("--format", default="csv", choices=["csv", "laos"], help="output format (default csv)")
    p.add_argument("--out", default=None, metavar="FILE", help="output file, its suffix that of --format (.csv or .laos; default: standard output)")
    p.add_argument("--dps", type=_int_arg("dps"), default=None, help="decimal digits (mp context); default float64")
    from ..cli_parallel import add_parallel_options

    add_parallel_options(p)


def run(args):
    import sys

    from ..cli import _number, context_from_args, material_from_args
    from ..waveform import waveform

    from ..outputs import atomic_file, check_output_file

    if "," in args.gamma:
        return _several(args)
    if args.out is not None:  # before the computation: a bad path costs nothing
        check_output_file(args.out, suffixes=(args.format,), what="--out")
    material = material_from_args(args)
    ctx = context_from_args(args)
    gamma = _number("gamma", args.gamma)
    omega = _number("omega", args.omega)
    U0 = None if args.U0 is None else _number("U0", args.U0)
    w = waveform(material, gamma, omega, args.points_per_cycle, args.cycles, n_harmonics=args.harmonics,
                 analysis=not args.no_analysis, ctx=ctx, U0=U0)
    if args.out is None:
        w.write(sys.stdout, args.format)
    else:
        with atomic_file(args.out, "w") as fh:   # no truncated file on a full disk or Ctrl-C
            w.write(fh, args.format)
    return 0


def _several(args):
    """Several --gamma values: the waveforms on the executor of --jobs / --scheduler (vep_exact.waveform.waveforms,
    the same digits whatever runs them), each written to --out with {gamma} replaced by its amplitude as typed."""
    from ..cli import _number, context_from_args, material_from_args
    from ..cli_parallel import executor_from_args
    from ..errors import InvalidParameter
    from ..outputs import atomic_file, check_output_file
    from ..waveform import waveforms

    texts = [_number("gamma", t.strip()) for t in args.gamma.split(",")]
    if args.out is None or "{gamma}" not in args.out:
        raise InvalidParameter("several --gamma values need --out naming each file with {gamma} "
                               "(e.g. --out 'sweep_{gamma}.csv')")
    paths = [args.out.replace("{gamma}", t) for t in texts]
    if len(set(paths)) < len(paths):
        raise InvalidParameter(f"--gamma={args.gamma!r} names one file twice")
    for path in paths:   # before the computation: a bad path costs nothing
        check_output_file(path, suffixes=(args.format,), what="--out")
    material = material_from_args(args)
    ctx = context_from_args(args)
    U0 = None if args.U0 is None else _number("U0", args.U0)
    with executor_from_args(args) as ex:
        ws = waveforms(material, texts, _number("omega", args.omega), args.points_per_cycle, args.cycles,
                       executor=ex, progress=args.progress, n_harmonics=args.harmonics,
                       analysis=not args.no_analysis, ctx=ctx, U0=U0)
    for path, w in zip(paths, ws):
        with atomic_file(path, "w") as fh:   # no truncated file on a full disk or Ctrl-C
            w.write(fh, args.format)
    return 0
