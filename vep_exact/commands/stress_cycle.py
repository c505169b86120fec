"""The periodic cycle under the imposed stress sigma0 sin(omega t): t, stress, strain, U and its analysis.

Prints ``--points`` samples over one period (from t = 0; strain centred, its
mean over the cycle removed), then (in the table format) U(0), the regime
switch times, the first-harmonic compliances J', J'' (with an a-posteriori
error estimate) and moduli, the odd harmonics J'_n, J''_n of the strain with
|J_n|/|J_1|, the stress-controlled LAOS measures J'_M, J'_L, phi'_M, phi'_L
(exact, from the cycle) and the energy dissipated per cycle.  With a nonzero
``--sigma-mean`` the stress is sigma_m + sigma0 sin(omega t): the samples of the
periodic state (strain from t = 0) and the strain ratcheting per cycle.  ``--plot FILE``
writes the Lissajous curves (strain and strain rate against stress; needs
matplotlib).  ``--format laos`` writes the samples as a RepTate-style
``.laos`` file (first line ``omega=..;sigma0=..;``, then ``time gamma
sigma`` rows) to ``--out`` or the standard output.

Example::

    vep stress-cycle --yield linear --U_Y 1 --U_y 0.5 --eta 1 --sigma0 3 --omega 0.1 --points 8
"""

from __future__ import annotations

HELP = "the periodic cycle under an imposed oscillating stress (strain harmonics, LAOStress measures)"

#: largest --points (samples of one period held in memory)
MAX_POINTS = 200_000
#: largest --harmonics
MAX_HARMONIC = 999
#: units of the printed columns
UNITS = {"t": "s", "stress": "Pa", "strain": "1", "U": "1"}


def add_arguments(p):
    from ..cli import _int_arg, add_material_options, add_output_options

    add_material_options(p)
    p.add_argument("--sigma0", required=True, help="stress amplitude in Pa (> 0)")
    p.add_argument("--omega", default="1", help="pulsation in rad/s (> 0, default 1)")
    p.add_argument("--sigma-mean", dest="sigma_mean", default="0",
                   help="mean stress sigma_m of sigma = sigma_m + sigma0 sin(omega t) in Pa (default 0)")
    p.add_argument("--points", type=_int_arg("points"), default=32, help="samples per period (default 32)")
    p.add_argument("--harmonics", type=_int_arg("harmonics"), default=9, help="highest odd harmonic (default 9)")
    p.add_argument("--plot", default=None, metavar="FILE",
                   help="write the Lissajous curves to FILE.png, .pdf or .svg (matplotlib)")
    p.add_argument("--format", default="table", choices=["table", "laos"],
                   help="table (default; or --json/--csv) or a .laos waveform file")
    p.add_argument("--out", default=None, metavar="FILE", help="with --format laos: the output file (.laos)")
    add_output_options(p)


def _laos_text(r, material, t, s, e, ctx):
    from ..formatting import format_value

    f = lambda x: format_value(x, ctx)  # noqa: E731
    yf = material.yield_function
    params = [f"omega={f(r.omega)}", f"sigma0={f(r.sigma0)}", f"mu={material.mu}", f"eta={material.eta}"]
    params += [f"{k}={v}" for k, v in yf.parameter_values().items()]
    params.append(f"yield={yf.kind}")
    lines = [";".join(params) + ";",
             "# exact periodic cycle of the vep_exact elastic-plastic-viscous model under an imposed stress",
             f"# exact first harmonic: J'={f(r.J1)} 1/Pa, J''={f(r.J2)} 1/Pa; strain centred (mean removed)",
             "# units: time (s), strain (-), stress (Pa)", "time\tgamma\tsigma"]
    lines += [f"{f(a)}\t{f(c)}\t{f(b)}" for a, b, c in zip(t, s, e)]
    return "\n".join(lines) + "\n"


def run(args):
    import sys

    from ..cli import _number, context_from_args, emit, material_from_args
    from ..errors import InvalidParameter
    from ..formatting import format_number, format_value, write_comments
    from ..outputs import FIGURE_FORMATS, atomic_file, check_output_file
    from ..plotting import require_matplotlib
    from ..stress_history import stress_oscillation
    from ..stress_laos import (dissipated_energy, plot_stress_lissajous, stress_harmonics,
                               stress_laos_measures, stress_lissajous)

    material = material_from_args(args)
    ctx = context_from_args(args)
    sigma0 = _number("sigma0", args.sigma0)
    omega = _number("omega", args.omega)
    sigma_mean = _number("sigma-mean", args.sigma_mean)
    if not 2 <= args.points <= MAX_POINTS:
        raise InvalidParameter(f"--points={args.points} must be between 2 and {MAX_POINTS}")
    if not 1 <= args.harmonics <= MAX_HARMONIC:
        raise InvalidParameter(f"--harmonics={args.harmonics} must be between 1 and {MAX_HARMONIC}")
    if args.out is not None and args.format != "laos":
        raise InvalidParameter("--out is for --format laos")
    if args.format == "laos" and (args.json or args.csv):
        raise InvalidParameter("--format laos writes its own format: without --json or --csv")
    if args.out is not None:
        check_output_file(args.out, suffixes=("laos",), what="--out")
    if args.plot is not None:  # before any work: a bad path or a missing matplotlib costs nothing
        check_output_file(args.plot, suffixes=FIGURE_FORMATS, what="--plot")
        require_matplotlib()
    if float(sigma_mean) != 0:
        if args.format == "laos" or args.plot is not None:
            raise InvalidParameter("--format laos and --plot are for a stress without mean (--sigma-mean 0)")
        return _ratchet(args, material, sigma_mean, sigma0, omega, ctx)
    r = stress_oscillation(material, sigma0, omega, ctx=ctx)
    t, s, e, _ = stress_lissajous(r, points=args.points)
    if args.format == "laos":
        text = _laos_text(r, material, t, s, e, ctx)
        if args.out is None:
            sys.stdout.write(text)
        else:
            with atomic_file(args.out, "w") as fh:
                fh.write(text)
    else:
        U, _, _ = r.evaluate(t)
        recs = [{"t": a, "stress": b, "strain": c, "U": d} for a, b, c, d in zip(t, s, e, U)]
        emit(recs, args, ctx, columns=["t", "stress", "strain", "U"], units=UNITS)
    if args.plot is not None:
        plot_stress_lissajous(r, args.plot, points=max(args.points, 512))
    if args.json or args.csv or args.format == "laos":
        return 0
    f = lambda x: format_number(x, ctx)  # noqa: E731
    h = stress_harmonics(r, nmax=args.harmonics)
    notes = [("U(0)", f(r.U0)),
             ("switch times", ", ".join(f"{f(x)} ({k})" for x, k in r.switches)),
             ("J'", f"{f(r.J1)}  J'' = {f(r.J2)}  (error estimate {float(h.J1_error):.1e}, "
                    f"{float(h.J2_error):.1e})"),
             ("G'", f"{f(r.G1)}  G'' = {f(r.G2)}"),
             ("strain offset", f(r.strain_offset)),
             ("dissipated energy per cycle", f(dissipated_energy(r)))]
    notes += [(f"harmonic {int(k)}: J'_n", f"{format_value(a, ctx)}  J''_n = {format_value(b, ctx)}  "
               f"|J_n|/|J_1| = {format_value(q, ctx)}")
              for k, a, b, q in zip(h.n, h.storage, h.loss, h.ratio)]
    write_comments(notes, sys.stdout, sep=" = ")
    meas = "  ".join(f"{k} = {f(v)}" for k, v in stress_laos_measures(r).items())
    write_comments([("LAOStress (exact)", meas)], sys.stdout, sep=": ")
    return 0


def _ratchet(args, material, sigma_mean, sigma0, omega, ctx):
    """sigma_m + sigma0 sin(omega t): the periodic state, its samples over one period and the ratcheting."""
    import sys

    from ..cli import emit
    from ..formatting import format_number, write_comments
    from ..stress_laos import stress_ratchet

    r = stress_ratchet(material, sigma_mean, sigma0, omega, ctx=ctx)
    T = 2 * ctx.pi / r.omega
    t = ctx.array([T * k / args.points for k in range(args.points)])
    U, _, E = r.evaluate(t)
    s = r.sigma_mean + r.sigma0 * ctx.sin(r.omega * t)
    recs = [{"t": a, "stress": b, "strain": c, "U": d} for a, b, c, d in zip(t, s, E, U)]
    emit(recs, args, ctx, columns=["t", "stress", "strain", "U"], units=UNITS)
    if args.json or args.csv:
        return 0
    f = lambda x: format_number(x, ctx)  # noqa: E731
    write_comments([("U(0)", f(r.U0)),
                    ("switch times", ", ".join(f"{f(x)} ({k})" for x, k in r.switches)),
                    ("strain per cycle", f(r.strain_per_cycle)),
                    ("ratchet rate", f"{f(r.ratchet_rate)} 1/s")], sys.stdout, sep=" = ")
    return 0
