"""The Couette cell (inner cylinder rotating, outer fixed): steady flow curve or creep under a torque step.

Steady flow (``--torque LIST_OR_RANGE``): one record per torque with the rotation rate Omega of the inner
cylinder, the flowing radius r_c (R1 when nothing flows, R2 when the whole gap flows), the inner-wall
stress and the apparent stress and shear rate of the rheometer convention ``--convention`` (``inner``:
inner-wall stress and the Newtonian rate 2 Omega R2^2/(R2^2 - R1^2); ``representative``: DIN 53019-1 /
ISO 3219 representative stress and rate).

Creep (``--creep-torque X --time LIST_OR_RANGE``): the torque X applied at t = 0 (held, or removed at
``--t-load``); one record per time with the angle theta, the rotation rate Omega, the yield front
(flowing radius) and the apparent stress, strain and rate.

With --json an array of records: steady ``{"torque", "rotation_rate", "flowing_radius", "inner_stress",
"apparent_stress", "apparent_rate"}``, creep ``{"time", "torque", "angle", "rotation_rate",
"flowing_radius", "apparent_stress", "apparent_strain", "apparent_rate"}``.

Example::

    vep couette --R1 0.01 --R2 0.015 --H 0.04 --U_Y 0.05 --mu 100 --eta 1 --torque 0.001:0.01:4
"""

from __future__ import annotations

HELP = "the Couette cell: steady flow curve, creep under a torque step (angle, yield front)"

#: units of the printed columns
UNITS = {"torque": "N m", "rotation_rate": "rad/s", "flowing_radius": "m", "inner_stress": "Pa",
         "apparent_stress": "Pa", "apparent_rate": "1/s", "time": "s", "angle": "rad", "apparent_strain": "1"}


def add_arguments(p):
    from ..cli import add_material_options, add_output_options

    add_material_options(p)
    g = p.add_argument_group("cell")
    g.add_argument("--R1", required=True, help="inner (rotating) radius in m")
    g.add_argument("--R2", required=True, help="outer (fixed) radius in m (> R1)")
    g.add_argument("--H", required=True, help="height in m")
    g.add_argument("--convention", default="inner", choices=["inner", "representative"],
                   help="rheometer conversion of the apparent quantities (default inner)")
    p.add_argument("--torque", default=None, help="LIST_OR_RANGE of torques in N m: the steady flow curve")
    p.add_argument("--creep-torque", dest="creep_torque", default=None, help="torque step in N m applied at t = 0")
    p.add_argument("--time", default=None, help="with --creep-torque: LIST_OR_RANGE of times in s")
    p.add_argument("--t-load", dest="t_load", default=None,
                   help="with --creep-torque: remove the torque at this time (recovery after it)")
    add_output_options(p)


def run(args):
    from ..cli import _number, context_from_args, emit, material_from_args, parse_list_or_range
    from ..couette import CouetteCell, steady_flow
    from ..couette_creep import couette_creep, couette_recovery
    from ..errors import InvalidParameter

    material = material_from_args(args)
    ctx = context_from_args(args)
    cell = CouetteCell(_number("R1", args.R1), _number("R2", args.R2), _number("H", args.H))
    if (args.torque is None) == (args.creep_torque is None):
        raise InvalidParameter("give either --torque LIST_OR_RANGE (steady flow) or --creep-torque X --time ..")
    if args.torque is not None:
        if args.time is not None or args.t_load is not None:
            raise InvalidParameter("--time and --t-load go with --creep-torque, not --torque")
        torques = parse_list_or_range("torque", args.torque, ctx)
        res = steady_flow(material, cell, torques, convention=args.convention, ctx=ctx)
        emit(res.records(), args, ctx, units=UNITS)
        return 0
    if args.time is None:
        raise InvalidParameter("--creep-torque needs --time LIST_OR_RANGE")
    times = parse_list_or_range("time", args.time, ctx)
    G = _number("creep-torque", args.creep_torque)
    if args.t_load is not None:
        res = couette_recovery(material, cell, G, _number("t-load", args.t_load), times,
                               convention=args.convention, ctx=ctx)
    else:
        res = couette_creep(material, cell, G, times, convention=args.convention, ctx=ctx)
    emit(res.records(), args, ctx, units=UNITS)
    return 0
