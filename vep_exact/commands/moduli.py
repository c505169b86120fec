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
    p.add_argument("--certify", action="store_true",
                   help="certified enclosures with Arb balls (needs --dps and python-flint; heaviside, linear, "
                        "power, sin2): "
                        "--json adds <name>_enclosure = [lower, upper] for storage_modulus, loss_modulus and U_m")
    add_output_options(p)
    from ..cli_parallel import add_parallel_options

    add_parallel_options(p)


def run(args):
    from ..cli import _number, context_from_args, emit, material_from_args
    from ..cycle_moduli import moduli

    material = material_from_args(args)
    ctx = context_from_args(args)
    gamma = _amplitudes(args.gamma, ctx)
    omega = _number("omega", args.omega)
    columns = ["gamma", "storage_modulus", "loss_modulus", "error_estimate", "U_m"]
    if args.certify:
        return _certified(material, args, ctx, omega, columns)
    U0 = None if args.U0 is None else _number("U0", args.U0)
    from ..cli_parallel import executor_from_args

    with executor_from_args(args) as ex:   # the same chunks whatever the executor: the same output
        res = moduli(material, gamma, omega=omega, ctx=ctx, method=args.method, U0=U0, executor=ex,
                     progress=args.progress)
    if U0 is not None:
        columns += ["mean_stress", "approach"]
    emit(res.records(), args, ctx, columns=columns, units={**UNITS, "mean_stress": "Pa", "approach": "-"})
    return 0


def _amplitudes(text, ctx):
    """The --gamma values: in mp a list keeps its decimal strings (read exactly by moduli, so that
    gamma - U_Y keeps every digit), a range and float64 are numbers of ctx."""
    import numpy as np

    from ..cli import _number, parse_list_or_range

    values = parse_list_or_range("gamma", text, ctx)
    if ctx.is_mp and ":" not in text:
        return np.array([_number("gamma", t.strip()) for t in text.split(",")], dtype=object)
    return values


#: the certified numbers and the keys of their enclosures
ENCLOSED = ("storage_modulus", "loss_modulus", "U_m")


def _certified(material, args, ctx, omega, columns):
    """--certify: the midpoints in the plain keys, [lower, upper] (decimal strings, rounded outwards) in
    <name>_enclosure; the table and CSV print each enclosure as one "lower..upper" column."""
    from ..cli import digits_from_args, emit, output_format
    from ..errors import InvalidParameter
    from ..formatting import json_value, write_json
    from ..cycle_moduli import moduli

    if not ctx.is_mp:
        raise InvalidParameter("--certify needs --dps N (the enclosures are of N digits)")
    res = moduli(material, _amplitudes(args.gamma, ctx), omega=args.omega, dps=ctx.dps, certify=True)
    recs = res.records()
    digits = digits_from_args(args)
    if output_format(args) == "json":
        write_json([{k: (v if k.endswith("_enclosure") else json_value(v, ctx, digits)) for k, v in r.items()}
                    for r in recs])
        return 0
    for r in recs:
        for k in ENCLOSED:
            r[f"{k}_enclosure"] = "..".join(r[f"{k}_enclosure"])
    emit(recs, args, ctx, columns=columns + [f"{k}_enclosure" for k in ENCLOSED],
         units={**UNITS, **{f"{k}_enclosure": UNITS[k] for k in ENCLOSED}})
    return 0
