"""Creep under a constant applied stress: U(t), strain rate and strain from the state U0 at t = 0.

Output: a table of time, U, strain_rate, strain, followed by the yield time
(time at which |U| reaches U_Y; "none" when never reached) and the effective
viscosity eta_eff = sigma / rate(t -> inf) ("inf" where the flow stops).

With --json an array of records, one per time, each also holding the results
of the whole creep (the same in every record):

    [{"time": .., "U": .., "strain_rate": .., "strain": ..,
      "yield_time": <number or null>, "onset_time": <number or null>,
      "long_time_rate": <number>, "effective_viscosity": <number or "inf">}, ...]

(with --dps every number is a string holding all its digits).  With --csv the
units line, the records, then two comment lines "# yield_time=.." and
"# effective_viscosity=..".

With --certify (needs --dps N; heaviside, linear, power n = 1 and 2, from rest) the numbers are
certified Arb enclosures (:func:`vep_exact.certify_scenes.certified_creep`): each record holds time, U,
U_enclosure and the whole-creep yield_time, yield_time_enclosure, onset_time, onset_time_enclosure,
effective_viscosity, eta_eff_enclosure (enclosures [lower, upper] as decimal strings rounded outwards,
null for a time never reached, ["inf", "inf"] where the flow stops).

Example::

    vep creep --yield heaviside --U_Y 0.05 --mu 100 --eta 10 --stress 7 --time 0:2:5
"""

from __future__ import annotations

HELP = "creep under a constant applied stress (yield time, effective viscosity)"

#: units of the printed columns
UNITS = {"time": "s", "U": "1", "strain_rate": "1/s", "strain": "1"}


def add_arguments(p):
    from ..cli import add_material_options, add_output_options

    add_material_options(p)
    p.add_argument("--stress", required=True,
                   help="applied stress sigma in Pa; several, comma-separated: one creep each, printed one after the "
                        "other with a stress column (side by side with --jobs)")
    p.add_argument("--time", required=True, help="LIST_OR_RANGE of times in s (>= 0, non-decreasing)")
    p.add_argument("--U0", default="0", help="elastic strain at t = 0 (default 0)")
    p.add_argument("--certify", action="store_true",
                   help="certified enclosures with Arb balls (needs --dps and python-flint; from rest; heaviside, "
                        "linear, power n = 1 and 2): yield_time_enclosure, eta_eff_enclosure, U_enclosure")
    add_output_options(p)
    from ..cli_parallel import add_parallel_options

    add_parallel_options(p)


def run(args):
    import sys

    from ..cli import _number, context_from_args, digits_from_args, emit, material_from_args, parse_list_or_range
    from ..creep import creep
    from ..formatting import format_number, write_comments

    material = material_from_args(args)
    ctx = context_from_args(args)
    stresses = [t.strip() for t in args.stress.split(",")]
    if args.certify:
        if len(stresses) > 1:
            from ..errors import InvalidParameter

            raise InvalidParameter(f"--certify takes one --stress, not {len(stresses)}")
        return _certified(material, args, ctx)
    times = parse_list_or_range("time", args.time, ctx)
    if len(stresses) > 1:
        return _several(material, [_number("stress", t) for t in stresses], times, args, ctx)
    res = creep(material, _number("stress", args.stress), times, U0=_number("U0", args.U0), ctx=ctx)
    cols = ["time", "U", "strain_rate", "strain"]
    digits = digits_from_args(args)
    if args.json or args.json_units:
        whole = {"yield_time": res.yield_time, "onset_time": res.onset_time,
                 "long_time_rate": res.long_time_rate, "effective_viscosity": res.effective_viscosity}
        emit([{**r, **whole} for r in res.records()], args, ctx,
             units={**UNITS, "yield_time": "s", "onset_time": "s", "long_time_rate": "1/s",
                    "effective_viscosity": "Pa s"})
        return 0
    emit(res.records(), args, ctx, columns=cols, units=UNITS)
    yt = "none" if res.yield_time is None else format_number(res.yield_time, ctx, digits)
    write_comments([("yield_time", yt), ("effective_viscosity", format_number(res.effective_viscosity, ctx, digits))],
                   sys.stdout, prefix="# " if args.csv else "")
    return 0


def _several(material, stresses, times, args, ctx):
    """Several --stress values: the creeps on the executor of --jobs / --scheduler (vep_exact.parallel.creeps,
    the same digits whatever runs them), the records of each after those of the one before, with a stress column;
    the table and CSV end with the yield time and effective viscosity of each stress."""
    import sys

    from ..cli import _number, digits_from_args, emit, parse_list_or_range
    from ..cli_parallel import executor_from_args
    from ..formatting import format_number, write_comments
    from ..parallel import creeps

    with executor_from_args(args) as ex:
        results = creeps(material, stresses, times, U0=_number("U0", args.U0), ctx=ctx, executor=ex,
                         progress=args.progress)
    shown = parse_list_or_range("stress", ",".join(stresses), ctx)   # the column: numbers of the context
    units = {**UNITS, "stress": "Pa"}
    if args.json or args.json_units:
        recs = [{"stress": s, **r, "yield_time": res.yield_time, "onset_time": res.onset_time,
                 "long_time_rate": res.long_time_rate, "effective_viscosity": res.effective_viscosity}
                for s, res in zip(shown, results) for r in res.records()]
        emit(recs, args, ctx, units={**units, "yield_time": "s", "onset_time": "s", "long_time_rate": "1/s",
                                     "effective_viscosity": "Pa s"})
        return 0
    emit([{"stress": s, **r} for s, res in zip(shown, results) for r in res.records()], args, ctx,
         columns=["stress", "time", "U", "strain_rate", "strain"], units=units)
    digits = digits_from_args(args)
    notes = []
    for text, res in zip(stresses, results):
        yt = "none" if res.yield_time is None else format_number(res.yield_time, ctx, digits)
        notes += [(f"yield_time (stress {text})", yt),
                  (f"effective_viscosity (stress {text})", format_number(res.effective_viscosity, ctx, digits))]
    write_comments(notes, sys.stdout, prefix="# " if args.csv else "")
    return 0


def _certified(material, args, ctx):
    """--certify: midpoints in the plain keys, [lower, upper] in the *_enclosure keys (JSON); the table and
    CSV print each enclosure as one "lower..upper" column."""
    import numpy as np

    from ..certify_scenes import certified_creep
    from ..cli import _number, digits_from_args, emit, output_format, parse_list_or_range
    from ..errors import InvalidParameter
    from ..formatting import json_value, write_json
    from ..precision import exact

    if not ctx.is_mp:
        raise InvalidParameter("--certify needs --dps N (the enclosures are of N digits)")
    if exact(args.U0) != 0:
        raise InvalidParameter(f"--certify: creep is certified from rest only (got --U0 {args.U0})")
    times = parse_list_or_range("time", args.time, ctx)
    if ":" not in args.time:      # a list keeps its decimal strings, read exactly
        times = np.array([_number("time", t.strip()) for t in args.time.split(",")], dtype=object)
    res = certified_creep(material, _number("stress", args.stress), times, dps=ctx.dps)
    digits = digits_from_args(args)
    val = lambda x: None if x is None else json_value(x, ctx, digits)            # noqa: E731
    enc = lambda e: None if e is None else list(e)                               # noqa: E731
    whole = {"yield_time": val(res.yield_time), "yield_time_enclosure": enc(res.yield_time_enclosure),
             "onset_time": val(res.onset_time), "onset_time_enclosure": enc(res.onset_time_enclosure),
             "effective_viscosity": val(res.effective_viscosity), "eta_eff_enclosure": enc(res.eta_eff_enclosure)}
    recs = [{"time": json_value(t, ctx, digits), "U": json_value(u, ctx, digits), "U_enclosure": list(e)}
            for t, u, e in zip(res.times, res.U, res.U_enclosure)]
    if output_format(args) == "json":
        write_json([{**r, **whole} for r in recs])
        return 0
    for r in recs:
        r["U_enclosure"] = "..".join(r["U_enclosure"])
    emit(recs, args, ctx, columns=["time", "U", "U_enclosure"], units={"time": "s", "U": "1", "U_enclosure": "1"})
    import sys

    from ..formatting import write_comments

    show = lambda e: "none" if e is None else "..".join(e)                       # noqa: E731
    write_comments([("yield_time", show(res.yield_time_enclosure)), ("onset_time", show(res.onset_time_enclosure)),
                    ("effective_viscosity", show(res.eta_eff_enclosure))],
                   sys.stdout, prefix="# " if args.csv else "")
    return 0
