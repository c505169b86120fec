"""Regenerate the paper's figures and tables from the exact solutions of the model.

Writes into --out (default ./paper_output) one PNG and one PDF per figure, one
CSV per figure holding exactly the numbers drawn, and README.md listing the
files. The figures: fig1_responses_from_rest (h(U) and U/U_Y against eps/U_Y
from rest, Table I yield functions); fig2_creep (U/U_Y and the strain rate
against t/lambda, abrupt and smooth yielding); fig3_cycles (periodic cycles,
gamma/U_Y = 0.75, 1.1, 1.8); fig4_moduli (G' and G'' against the amplitude for
the paper's three materials, asymptotes, strain-rate frequency superposition);
fig5_phase_diagram (trajectories in the strain-rate/U plane, crossover lines).
One progress line per figure goes to stderr; every file is written atomically
(an interruption leaves no truncated file).

Example::

    vep paper --out paper_output
"""

from __future__ import annotations

HELP = "regenerate the paper's figures (PNG, PDF) and their CSV tables"


def add_arguments(p):
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output directory: existing, or new in an existing parent (default ./paper_output)")
    p.add_argument("--quick", action="store_true", help="fewer points per curve (fast; for tests)")
    p.add_argument("--format", dest="formats", default="png,pdf",
                   help="comma-separated figure formats among png, pdf, svg (default png,pdf)")
    p.add_argument("--dpi", default="150", help="PNG resolution in dots per inch (default 150)")
    p.add_argument("--figure", dest="figures", default=None,
                   help="comma-separated figure names (default all), e.g. fig4_moduli")


def run(args):
    import sys
    import time

    from ..errors import InvalidParameter
    from ..outputs import check_formats, check_output_dir
    from ..paper import DEFAULT_OUT, generate

    try:
        dpi = int(args.dpi)
    except ValueError:
        raise InvalidParameter(f"--dpi={args.dpi!r} must be an integer") from None
    formats = check_formats([f for f in args.formats.split(",") if f.strip()], "--format")
    figures = None if args.figures is None else [f.strip() for f in args.figures.split(",") if f.strip()]
    out = check_output_dir(args.out if args.out is not None else DEFAULT_OUT, "--out")
    t0 = time.perf_counter()
    written = generate(out, quick=args.quick, formats=formats, dpi=dpi, figures=figures, progress=sys.stderr)
    n = sum(len(v) for v in written.values())
    print(f"vep paper: wrote {n} files to {out} in {time.perf_counter() - t0:.1f} s (index: {written['index'][0]})",
          file=sys.stderr)
    return 0
