"""The ``vep`` command line: one sub-command per scene, shared conventions.

Conventions shared by every sub-command:

* material options ``--yield {heaviside,linear,power,sin2,custom} --U_Y .. [--U_y ..]
  [--n ..] [--formula '..'] [--mu ..] [--eta ..]``;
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
import importlib.util
import json
import math
import sys

from .errors import InvalidParameter, VepError

__all__ = ["main", "build_parser"]

#: sub-command modules under vep_exact.commands, in the order of ``vep --help``
COMMAND_MODULES = ["shear", "moduli", "cycle", "creep", "waveform", "fit", "derive", "paper"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2, no usage dump
        raise _UsageError(message)


class _UsageError(Exception):
    pass


# ---------------------------------------------------------------- shared option groups
def add_material_options(p):
    g = p.add_argument_group("material")
    g.add_argument("--yield", dest="yield_kind", default="heaviside",
                   choices=["heaviside", "linear", "power", "sin2", "custom"],
                   help="yield function h(U) (default heaviside)")
    g.add_argument("--U_Y", default=None, help="saturation yield strain U_Y (dimensionless)")
    g.add_argument("--U_y", default=None, help="plasticity yield U_y of the linear yield function (default 0)")
    g.add_argument("--n", default=None, help="exponent of the power-law yield function (default 2)")
    g.add_argument("--formula", default=None, help="custom h(U), e.g. 'Min(1, (Abs(U)/0.2)**3)'")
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
    from .material import Material
    from .families import Heaviside, Linear, PowerLaw, Sin2

    kind = args.yield_kind
    _number("mu", args.mu)
    _number("eta", args.eta)
    if kind == "custom":
        if args.formula is None:
            raise InvalidParameter("--yield custom needs --formula")
        from .families import CustomYield
        yf = CustomYield(args.formula)
    else:
        if args.formula is not None:
            raise InvalidParameter("--formula goes with --yield custom")
        if args.U_Y is None:
            raise InvalidParameter(f"--yield {kind} needs --U_Y")
        UY = _number("U_Y", args.U_Y)
        if kind == "heaviside":
            yf = Heaviside(UY)
        elif kind == "linear":
            yf = Linear(UY, _number("U_y", args.U_y) if args.U_y is not None else "0")
        elif kind == "power":
            yf = PowerLaw(UY, _number("n", args.n) if args.n is not None else "2")
        else:
            yf = Sin2(UY)
        if kind != "linear" and args.U_y is not None:
            raise InvalidParameter(f"--U_y goes with --yield linear, not {kind}")
        if kind != "power" and args.n is not None:
            raise InvalidParameter(f"--n goes with --yield power, not {kind}")
    return Material(args.mu, args.eta, yf)


def _number(name, text):
    """Check that a text is a finite real number; keep the text (exact for mp contexts)."""
    try:
        x = float(text)
    except ValueError:
        raise InvalidParameter(f"{name}={text!r} is not a number") from None
    if not math.isfinite(x):
        raise InvalidParameter(f"{name}={text!r} must be finite")
    return text


def parse_list_or_range(name, text, ctx):
    """Values of a LIST_OR_RANGE option as numbers of ``ctx`` (see the module docstring)."""
    import numpy as np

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
def format_number(x, ctx):
    """A number for output: float64 -> shortest round-trip repr; mp -> all dps digits."""
    if isinstance(x, str) or x is None or isinstance(x, bool):
        return x
    if ctx is not None and ctx.is_mp:
        if ctx.mp.isinf(x):
            return "inf" if x > 0 else "-inf"
        return ctx.mp.nstr(x, ctx.dps, min_fixed=-4, max_fixed=ctx.dps)
    f = float(x)
    if math.isinf(f):
        return "inf" if f > 0 else "-inf"
    return repr(f)


def emit(records, args, ctx, columns=None, stream=None):
    """Print records (list of dicts) as a table, JSON or CSV."""
    stream = stream or sys.stdout
    if columns is None:
        columns = list(records[0].keys()) if records else []
    if getattr(args, "json", False):
        out = []
        for r in records:
            o = {}
            for k, v in r.items():
                s = format_number(v, ctx)
                if isinstance(s, str) and not (ctx is not None and ctx.is_mp) and s not in ("inf", "-inf") \
                        and not isinstance(v, str):
                    o[k] = float(s)
                else:
                    o[k] = s
            out.append(o)
        json.dump(out, stream, indent=1)
        stream.write("\n")
        return
    rows = [[format_number(r.get(c), ctx) for c in columns] for r in records]
    rows = [["" if v is None else str(v) for v in row] for row in rows]
    if getattr(args, "csv", False):
        import csv

        w = csv.writer(stream, lineterminator="\n")
        w.writerow(columns)
        w.writerows(rows)
        return
    widths = [max(len(c), *(len(r[i]) for r in rows)) if rows else len(c) for i, c in enumerate(columns)]
    stream.write("  ".join(c.rjust(w) for c, w in zip(columns, widths)) + "\n")
    for r in rows:
        stream.write("  ".join(v.rjust(w) for v, w in zip(r, widths)) + "\n")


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
    for name in COMMAND_MODULES:
        modname = f"{__package__}.commands.{name}"
        if importlib.util.find_spec(modname) is None:
            continue
        mod = importlib.import_module(modname)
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
