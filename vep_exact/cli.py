"""The ``vep`` command line: one sub-command per scene, shared conventions.

Conventions shared by every sub-command:

* material options ``--yield {heaviside,linear,power,sin2,custom} --U_Y .. [--U_y ..]
  [--n ..] [--formula '..'] [--mu ..] [--eta ..]``: the kinds and their parameter
  options are those of the registry :mod:`vep_exact.families`;
* a LIST_OR_RANGE is comma-separated values (``0.1,0.5,2``) or
  ``start:stop:count`` with an optional ``:log`` suffix for log spacing;
* ``--dps N`` computes at N decimal digits; ``--json`` prints a JSON array of
  records, ``--csv`` a CSV table; with ``--dps`` every number keeps all its
  digits (a JSON string where a JSON number would round it);
* a bad input prints one line ``vep: error: ...`` on stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .errors import InvalidParameter, VepError, finite_float
from .formatting import write_records

__all__ = ["main", "build_parser"]

#: sub-command modules under vep_exact.commands, in the order of ``vep --help``
COMMAND_MODULES = ["shear", "moduli", "cycle", "creep", "waveform", "fit", "derive", "paper"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2, no usage dump
        raise _UsageError(message)


class _UsageError(Exception):
    pass


# ---------------------------------------------------------------- shared option groups
#: help of the yield-function options the built-in families take; a parameter of a newly
#: registered family gets a generic help line
_PARAMETER_HELP = {
    "U_Y": "saturation yield strain U_Y (dimensionless)",
    "U_y": "plasticity yield U_y of the linear yield function (default 0)",
    "n": "exponent of the power-law yield function (default 2)",
    "formula": "custom h(U), e.g. 'Min(1, (Abs(U)/0.2)**3)'",
}


def _yield_options():
    """{parameter name: kinds taking it} over the registry, in registry order (one option each)."""
    from . import families

    out = {}
    for kind in families.kinds():
        for name in families.parameters(kind):
            out.setdefault(name, []).append(kind)
    return out


def add_material_options(p):
    from . import families

    g = p.add_argument_group("material")
    g.add_argument("--yield", dest="yield_kind", default="heaviside", choices=list(families.kinds()),
                   help="yield function h(U) (default heaviside)")
    for name, owners in _yield_options().items():
        g.add_argument(f"--{name}", default=None,
                       help=_PARAMETER_HELP.get(name, f"parameter {name} of the {', '.join(owners)} yield function"))
    g.add_argument("--mu", default="1", help="shear modulus mu in Pa (default 1)")
    g.add_argument("--eta", default="0", help="viscosity eta in Pa s (default 0)")


def add_output_options(p):
    g = p.add_argument_group("output")
    g.add_argument("--dps", type=_int_arg("dps"), default=None, help="decimal digits (mp context); default float64")
    f = g.add_mutually_exclusive_group()
    f.add_argument("--json", action="store_true", help="print a JSON array of records")
    f.add_argument("--csv", action="store_true", help="print a CSV table")


def _int_arg(name):
    def conv(text):
        try:
            return int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name}={text!r} must be an integer") from None
    return conv


def material_from_args(args):
    """The Material of the material options, the yield function made by the registry
    (:func:`vep_exact.families.make`).

    A family of number parameters (:func:`vep_exact.families.builtin_kinds`) rejects the options
    of the other families, needs its parameters without a default, and takes the registry's
    default of the others; a family given by a formula (``custom``) reads its own options only.
    """
    from . import families
    from .material import Material

    kind = args.yield_kind
    _number("mu", args.mu)
    _number("eta", args.eta)
    takes = families.parameters(kind)
    options = _yield_options()
    numbers = kind in families.builtin_kinds()
    if numbers:
        for name, owners in options.items():
            if name not in takes and getattr(args, name) is not None:
                raise InvalidParameter(f"--{name} goes with --yield {' or '.join(owners)}, not {kind}")
    defaults = families.defaults(kind)
    params = {}
    for name in takes:
        text = getattr(args, name)
        if text is None:
            if name not in defaults:
                raise InvalidParameter(f"--yield {kind} needs --{name}")
            text = _default_text(defaults[name])
        params[name] = _number(name, text) if numbers else text
    return Material(args.mu, args.eta, families.make(kind, **params))


def _default_text(value):
    """A registry default as option text, the way it would be typed (2.0 -> "2", 0.5 -> "0.5")."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def _number(name, text):
    """Check that a text is a finite real number; keep the text (exact for mp contexts)."""
    finite_float(text, f"{name}={text!r}")
    return text


def parse_list_or_range(name, text, ctx):
    """Values of a LIST_OR_RANGE option as numbers of ``ctx`` (see the module docstring)."""
    text = text.strip()
    if not text:
        raise InvalidParameter(f"--{name} is empty")
    if ":" in text:
        parts = text.split(":")
        log = parts[-1].strip().lower() == "log"
        if log:
            parts = parts[:-1]
        if len(parts) != 3:
            raise InvalidParameter(f"--{name}={text!r}: a range is start:stop:count[:log]")
        start, stop = (_number(name, p) for p in parts[:2])
        try:
            count = int(parts[2])
        except ValueError:
            raise InvalidParameter(f"--{name}={text!r}: count {parts[2]!r} must be an integer") from None
        if count < 1 or count > 10_000_000:
            raise InvalidParameter(f"--{name}={text!r}: count must be between 1 and 1e7")
        a, b = ctx.convert(start), ctx.convert(stop)
        if log:
            if float(a) <= 0 or float(b) <= 0:
                raise InvalidParameter(f"--{name}={text!r}: a log range needs start > 0 and stop > 0")
            la, lb = ctx.log(a), ctx.log(b)
            k = ctx.array(list(range(count)))
            vals = ctx.exp(la + (lb - la) * k / max(count - 1, 1)) if count > 1 else ctx.array([a])
            vals = ctx.array(vals)
            vals[0], vals[-1] = a, b
            return vals
        k = ctx.array(list(range(count)))
        vals = ctx.array(a + (b - a) * k / max(count - 1, 1)) if count > 1 else ctx.array([a])
        vals[-1] = b
        return vals
    items = [t.strip() for t in text.split(",")]
    if any(not t for t in items):
        raise InvalidParameter(f"--{name}={text!r}: empty item in the list")
    return ctx.array([_number(name, t) for t in items])


# ---------------------------------------------------------------- output
def output_format(args):
    """The table format asked by the output options: "json", "csv" or "table"."""
    if getattr(args, "json", False):
        return "json"
    return "csv" if getattr(args, "csv", False) else "table"


def emit(records, args, ctx, columns=None, stream=None):
    """Print records (list of dicts) in the format of the output options (:mod:`vep_exact.formatting`)."""
    write_records(records, ctx, columns=columns, fmt=output_format(args), stream=stream)


def context_from_args(args):
    from .context import as_context

    return as_context(dps=args.dps) if args.dps is not None else as_context()


# ---------------------------------------------------------------- main
def build_parser():
    parser = _Parser(prog="vep", description="Exact solutions of the elastic-plastic-viscous model "
                                             "of slowly sheared foams and emulsions.")
    from . import __version__
    parser.add_argument("--version", action="version", version=f"vep_exact {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:  # every one must import: a missing command is an error, not skipped
        mod = importlib.import_module(f"{__package__}.commands.{name}")
        p = sub.add_parser(name, help=mod.HELP, description=mod.__doc__)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if not getattr(args, "_run", None):
            parser.print_help()
            return 2
        return int(args._run(args) or 0)
    except _UsageError as exc:
        print(f"vep: error: {exc}", file=sys.stderr)
        return 2
    except VepError as exc:
        print(f"vep: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        print("vep: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
