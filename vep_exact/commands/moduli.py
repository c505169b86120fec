"""Storage and loss moduli G'(gamma), G''(gamma) of the exact periodic cycle (paper eq. G''integral).

The cycle of eps = gamma sin(omega t) is found as the fixed point of the
half-cycle map; G' and G'' are its first harmonic (closed forms for
Heaviside, quadrature with an error estimate otherwise).  omega enters only
through the viscous term eta*omega of G''.

Example::

    vep moduli --yield power --U_Y 0.045 --n 2 --mu 1700 --eta 30 --gamma 1e-4:1:9:log --json
    vep moduli --yield power --U_Y 1 --n 2.5 --gamma 0.1:100:200:log --dps 30 --jobs 2 --csv
"""

from __future__ import annotations

HELP = "storage and loss moduli G', G'' against the strain amplitude"

#: units of the printed columns (the error estimate is absolute, of the worse of G' and G'')
UNITS = {"gamma": "1", "storage_modulus": "Pa", "loss_modulus": "Pa", "error_estimate": "Pa", "U_m": "1"}


def add_arguments(p):
    from ..cli import add_material_options, add_output_options

    add_material_options(p)
    p.add_argument("--gamma", required=True, help="LIST_OR_RANGE of strain amplitudes (> 0)")
    p.add_argument("--omega", default="1", help="pulsation in rad/s (> 0, default 1)")
    p.add_argument("--U0", default=None, metavar="NUMBER",
                   help="elastic strain the sample is prepared in, at t = 0 where eps = 0 (default: rest)")
    p.add_argument("--method", default="auto", choices=["auto", "direct", "interpolated"],
                   help="auto (default): float64 sweeps of >= 2000 amplitudes through the verified interpolant "
                        "in log amplitude, else every amplitude exactly; direct: every amplitude exactly")
    add_output_options(p)
    from ..cli_parallel import add_parallel_options

    add_parallel_options(p)


def run(args):
    from ..cli import _number, context_from_args, emit, material_from_args, parse_list_or_range
    from ..cycle_moduli import moduli

    material = material_from_args(args)
    ctx = context_from_args(args)
    gamma = parse_list_or_range("gamma", args.gamma, ctx)
    omega = _number("omega", args.omega)
    U0 = None if args.U0 is None else _number("U0", args.U0)
    from ..cli_parallel import executor_from_args

    with executor_from_args(args) as ex:   # the same chunks whatever the executor: the same output
        res = moduli(material, gamma, omega=omega, ctx=ctx, method=args.method, U0=U0, executor=ex,
                     progress=args.progress)
    columns = ["gamma", "storage_modulus", "loss_modulus", "error_estimate", "U_m"]
    if U0 is not None:
        columns += ["mean_stress", "approach"]
    emit(res.records(), args, ctx, columns=columns, units={**UNITS, "mean_stress": "Pa", "approach": "-"})
    return 0
