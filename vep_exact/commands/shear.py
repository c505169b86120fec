"""Imposed shear: elastic strain U and stress along monotone strain legs from (0, U0).

Each strain value is the end of a monotone leg from eps = 0, where U = U0.
The stress is mu U + eta rate sign(strain); rate = 0 (default) is the
quasi-static limit (--eta is then without effect, and a note on stderr says so).

Example::

    vep shear --yield power --n 2 --U_Y 0.2 --mu 100 --strain -0.5,-0.1,0.1,0.5
"""

from __future__ import annotations

HELP = "elastic strain and stress under imposed shear"

#: units of the printed columns
UNITS = {"strain": "1", "U": "1", "stress": "Pa"}


def add_arguments(p):
    from ..cli import add_material_options, add_output_options

    add_material_options(p)
    p.add_argument("--strain", required=True, help="LIST_OR_RANGE of strains (dimensionless)")
    p.add_argument("--U0", default="0", help="elastic strain at eps = 0 (default 0)")
    p.add_argument("--rate", default="0", help="strain-rate magnitude in 1/s for the viscous stress (default 0)")
    add_output_options(p)


def run(args):
    from ..cli import context_from_args, emit, material_from_args, parse_list_or_range, _number
    from ..shear import imposed_shear

    import sys

    from ..errors import finite_float

    material = material_from_args(args)
    if finite_float(_number("rate", args.rate), "rate") == 0 and finite_float(args.eta, "eta") != 0:
        print(f"vep: note: --eta={args.eta} has no effect without --rate: the quasi-static stress is mu U",
              file=sys.stderr)
    ctx = context_from_args(args)
    strain = parse_list_or_range("strain", args.strain, ctx)
    res = imposed_shear(material, strain, U0=_number("U0", args.U0), rate=_number("rate", args.rate), ctx=ctx)
    emit(res.records(), args, ctx, columns=["strain", "U", "stress"], units=UNITS)
    return 0
