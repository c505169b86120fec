"""The ``vep`` command line: one sub-command per scene, shared conventions.

Conventions shared by every sub-command:

* material options ``--yield {heaviside,linear,power,sin2,custom} --U_Y .. [--U_y ..]
  [--n ..] [--formula '..'] [--mu ..] [--eta ..]``: the kinds and their parameter
  options are those of the registry :mod:`vep_exact.families`, plus ``--yield sin2-paper --a A``
  (the paper's sin^2(U/a), :meth:`Sin2.from_paper`);
* a LIST_OR_RANGE is comma-separated values (``0.1,0.5,2``) or
  ``start:stop:count`` with an optional ``:log`` suffix for log spacing;
* a LIST_OR_RANGE holds at most :data:`MAX_COUNT` values; a linear range is exact in decimal
  (``0:1:11`` gives 0.7, each value the correctly rounded number of start + (stop - start) k/(count - 1));
* values starting with ``-`` are read as values (``--strain -0.5,-0.1``, ``--formula "-Abs(U)"``);
* ``--dps N`` computes at N decimal digits; ``--digits N`` prints N significant digits;
  ``--json`` prints a JSON array of records (``--json-units``: the object
  ``{"units": {column: unit}, "records": [...]}``), ``--csv`` a CSV table whose first line is a
  units comment ``# units: strain=1,U=1,stress=Pa`` (``1`` = dimensionless; the table format
  prints the units under the header); with ``--dps`` every number keeps all its
  digits (a JSON string where a JSON number would round it);
* a bad input, an output path that cannot be written (checked before any work) or a failed write
  prints one line ``vep: error: ...`` on stderr and exits with status 2 (130 on Ctrl-C); output
  files are written atomically (:mod:`vep_exact.outputs`).
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .errors import InvalidParameter, VepError, finite_float
from .formatting import check_digits, write_records

__all__ = ["main", "build_parser"]

#: largest count of a LIST_OR_RANGE: the values and their results are held in memory (a shear of
#: 200,000 strains takes about 4 s and 200 MB; 1e6 took 30 s and 800 MB)
MAX_COUNT = 200_000

#: sub-command modules under vep_exact.commands, in the order of ``vep --help``
COMMAND_MODULES = ["shear", "moduli", "cycle", "creep", "stress_cycle", "couette", "waveform", "fit", "derive", "paper"]


class _Parser(argparse.ArgumentParser):
    def __init__(self, *a, **kw):
        kw.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)  # examples keep their lines
        super().__init__(*a, **kw)

    def error(self, message):  # one line, exit status 2, no usage dump
        raise _UsageError(message)

    def _parse_optional(self, arg_string):
        """An argument that starts with a single '-' and is no option of this parser is a value, not an
        unknown option: ``--strain -0.5,-0.1`` and ``--formula "-Abs(U)"`` read as typed (argparse
        alone takes only plain negative numbers such as ``-0.5``).  A mistyped ``--option`` is still
        an error."""
        got = super()._parse_optional(arg_string)
        tuples = got if isinstance(got, list) else [got]   # a list of candidates in newer Pythons
        unknown = got is not None and all(t[0] is None for t in tuples)
        if unknown and not arg_string.startswith("--"):
            return None
        return got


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
    g.add_argument("--yield", dest="yield_kind", default="heaviside", choices=list(families.kinds()) + [PAPER_SIN2],
                   help="yield function h(U) (default heaviside; sin2-paper: the paper's sin^2(U/a), with --a)")
    for name, owners in _yield_options().items():
        g.add_argument(f"--{name}", default=None, metavar="FORMULA" if name == "formula" else "NUMBER",
                       help=_PARAMETER_HELP.get(name, f"parameter {name} of the {', '.join(owners)} yield function"))
    g.add_argument("--a", default=None, metavar="NUMBER",
                   help="a of the paper's h = sin^2(U/a) (--yield sin2-paper; its saturation is U_Y = pi a/2)")
    g.add_argument("--mu", default="1", metavar="NUMBER", help="shear modulus mu in Pa (default 1)")
    g.add_argument("--eta", default="0", metavar="NUMBER", help="viscosity eta in Pa s (default 0)")


def add_output_options(p):
    g = p.add_argument_group("output")
    g.add_argument("--dps", type=_int_arg("dps"), default=None, metavar="N",
                   help="compute at N decimal digits (mp context); default float64")
    g.add_argument("--digits", type=_int_arg("digits"), default=None, metavar="N",
                   help="print N significant digits (default: every digit the number holds)")
    f = g.add_mutually_exclusive_group()
    f.add_argument("--json", action="store_true", help="print a JSON array of records")
    f.add_argument("--csv", action="store_true", help="print a CSV table")
    f.add_argument("--json-units", action="store_true",
                   help='print a JSON object {"units": {column: unit}, "records": [...]}')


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
    if kind == PAPER_SIN2 or getattr(args, "a", None) is not None:
        return _paper_sin2(args)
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


#: the CLI name of the paper's parametrisation sin^2(U/a) of the sin^2 yield function (:meth:`Sin2.from_paper`)
PAPER_SIN2 = "sin2-paper"


def _paper_sin2(args):
    """The Material of ``--yield sin2-paper --a A``: Sin2.from_paper(A), h = sin^2(U/a) clipped at U_Y = pi a/2."""
    from .families import Sin2
    from .material import Material

    if args.yield_kind != PAPER_SIN2:
        raise InvalidParameter(f"--a goes with --yield {PAPER_SIN2}, not {args.yield_kind}")
    for name in _yield_options():
        if getattr(args, name) is not None:
            raise InvalidParameter(f"--{name} does not go with --yield {PAPER_SIN2} (it takes --a)")
    if args.a is None:
        raise InvalidParameter(f"--yield {PAPER_SIN2} needs --a")
    a = _number("a", args.a)
    if float(a) <= 0:
        raise InvalidParameter(f"--a={a} must be > 0")
    return Material(args.mu, args.eta, Sin2.from_paper(a))   # the text: U_Y = pi a/2 exact at any dps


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
        if not 1 <= count <= MAX_COUNT:
            raise InvalidParameter(f"--{name}={text!r}: count={count} must be between 1 and {MAX_COUNT}")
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
        return _exact_linear_range(start, stop, count, ctx)
    items = [t.strip() for t in text.split(",")]
    if any(not t for t in items):
        raise InvalidParameter(f"--{name}={text!r}: empty item in the list")
    return ctx.array([_number(name, t) for t in items])


def _exact_fraction(text):
    from fractions import Fraction

    try:
        return Fraction(text.strip().replace("_", ""))
    except (ValueError, ZeroDivisionError):
        return Fraction(float(text))


def _exact_linear_range(start, stop, count, ctx):
    """start + (stop - start) k / (count - 1), k = 0 .. count - 1, each value the correctly rounded
    number of the exact decimal (``0:1:11`` gives 0.7, not 0.7000000000000001): the values are
    ratios of integers (``start`` and ``stop`` read exactly from their text), divided once."""
    a, b = _exact_fraction(start), _exact_fraction(stop)
    if count == 1:
        return ctx.array([ctx.convert(start)])
    d, m = b - a, count - 1
    den = a.denominator * d.denominator * m
    n0, step = a.numerator * d.denominator * m, d.numerator * a.denominator
    if ctx.is_mp:
        D = ctx.mp.mpf(den)
        return ctx.array([ctx.mp.mpf(n0 + step * k) / D for k in range(count)])
    return ctx.array([(n0 + step * k) / den for k in range(count)])  # int / int: correctly rounded


# ---------------------------------------------------------------- output
def output_format(args):
    """The table format asked by the output options: "json", "csv" or "table"."""
    if getattr(args, "json", False):
        return "json"
    if getattr(args, "json_units", False):
        return "json-units"
    return "csv" if getattr(args, "csv", False) else "table"


def emit(records, args, ctx, columns=None, stream=None, units=None):
    """Print records (list of dicts) in the format of the output options (:mod:`vep_exact.formatting`),
    with a units line (``units``: {column: unit}) and ``--digits`` significant digits."""
    write_records(records, ctx, columns=columns, fmt=output_format(args), stream=stream, units=units,
                  digits=digits_from_args(args))


def digits_from_args(args):
    """The ``--digits`` of the output options (None: every digit)."""
    return check_digits(getattr(args, "digits", None))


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
        p = sub.add_parser(name.replace("_", "-"), help=mod.HELP, description=mod.__doc__)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def _fail(message, status=2):
    try:
        print(f"vep: error: {message}", file=sys.stderr)
    except OSError:  # pragma: no cover - stderr itself unwritable
        pass
    return status


def _silence_stdout():
    """After a failed write to stdout (full disk, closed pipe), point it at /dev/null so that the
    interpreter's last flush does not print a second error."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # pragma: no cover - stdout without a descriptor
        pass


def main(argv=None) -> int:
    """Run one sub-command; every failure is one line ``vep: error: ...`` on stderr and exit status 2
    (130 on Ctrl-C).  numpy's floating-point warnings are not printed: a non-finite result is the
    validation layer's to refuse, with its own message."""
    import warnings

    import numpy as np

    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            parser = build_parser()
            args = parser.parse_args(argv)
            if not getattr(args, "_run", None):
                parser.print_help()
                return 2
            code = int(args._run(args) or 0)
            sys.stdout.flush()  # a full disk is reported here, not at the interpreter's exit
            return code
    except (_UsageError, VepError) as exc:
        return _fail(exc)
    except BrokenPipeError:
        _silence_stdout()
        return 0
    except KeyboardInterrupt:
        return _fail("interrupted (no partial output file is left)", 130)
    except OSError as exc:  # writing an output: full disk, permission, a vanished directory
        _silence_stdout()
        where = f" {exc.filename!r}" if exc.filename else " the output"
        return _fail(f"cannot write{where}: {exc.strerror or exc}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
