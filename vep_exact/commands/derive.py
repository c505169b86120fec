"""Write the LaTeX derivation document (generated from the library's sympy expressions).

Without --yield: every registered section (the model's equations, one section
per built-in family, Table I checked, the moduli) -- the document kept in
derivations/vep_derivations.tex.  With --yield KIND: the model's equations and
that yield function only; --yield custom --formula '...' derives a user h(U) as
far as sympy carries it within --timeout seconds per step.  The document goes to
--out FILE (default: stdout); --pdf compiles it with pdflatex next to FILE and
warns of overfull lines and undefined cross-references.
"""

from __future__ import annotations

HELP = "write the LaTeX document of the derivations (optionally compile it)"

_KINDS = ["heaviside", "linear", "power1", "power2", "power", "sin2", "sin2_paper", "custom"]


def add_arguments(p):
    p.add_argument("--yield", dest="yield_kind", default=None, choices=_KINDS,
                   help="one yield function only (default: the whole document)")
    p.add_argument("--formula", default=None, help="custom h(U) for --yield custom, e.g. 'Min(1, (Abs(U)/0.2)**3)'")
    p.add_argument("--out", default=None, metavar="FILE.tex",
                   help="output .tex file in an existing directory (default: print to stdout)")
    p.add_argument("--pdf", action="store_true", help="compile the document with pdflatex (needs --out)")
    p.add_argument("--timeout", default="10", help="seconds allowed to each sympy step of a custom derivation")


def run(args):
    import sys

    from .. import derivation_doc as D
    from ..errors import InvalidParameter, check_positive

    from ..outputs import check_output_file

    timeout = check_positive("timeout", args.timeout)
    if args.pdf and args.out is None:
        raise InvalidParameter("--pdf needs --out FILE.tex")
    if args.out is not None:  # before the derivation: a bad path costs nothing
        check_output_file(args.out, suffixes=("tex",), what="--out")
    if args.formula is not None and args.yield_kind != "custom":
        raise InvalidParameter("--formula goes with --yield custom")
    if args.yield_kind is None:
        text = D.builtin_document()
    elif args.yield_kind == "custom":
        if args.formula is None:
            raise InvalidParameter("--yield custom needs --formula")
        from ..families import CustomYield

        text = D.latex_document([D.general_section(), D.custom_section(CustomYield(args.formula), timeout=timeout)],
                                title="Derivation for a custom yield function")
    else:
        text = D.latex_document([D.general_section(), D._kind_section(args.yield_kind)()],
                                title="Derivation for one yield function")
    if args.out is None:
        sys.stdout.write(text)
        return 0
    D.write_document(args.out, text)
    if args.pdf:
        pdf, log = D.compile_pdf(args.out)
        boxes = D.overfull_boxes(log)
        print(pdf)
        for pt, line in boxes:
            print(f"warning: {line}", file=sys.stderr)
        for name in D.undefined_references(log):
            print(f"warning: undefined reference {name}", file=sys.stderr)
    else:
        print(args.out)
    return 0
