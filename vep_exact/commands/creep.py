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
    p.add_argument("--stress", required=True, help="applied stress sigma in Pa")
    p.add_argument("--time", required=True, help="LIST_OR_RANGE of times in s (>= 0, non-decreasing)")
    p.add_argument("--U0", default="0", help="elastic strain at t = 0 (default 0)")
    add_output_options(p)


def run(args):
    import sys

    from ..cli import _number, context_from_args, digits_from_args, emit, material_from_args, parse_list_or_range
    from ..creep import creep
    from ..formatting import format_number, write_comments

    material = material_from_args(args)
    ctx = context_from_args(args)
    times = parse_list_or_range("time", args.time, ctx)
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
