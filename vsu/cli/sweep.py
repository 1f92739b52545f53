"""``vsu sweep SPEC.toml``: characterise a grid, Latin hypercube or Sobol sample of designs, in parallel,
and find the Pareto front of range, linearity, safety and mass (the spec format:
:mod:`vsu.analysis.studies.sweep`,
the files: :mod:`vsu.report.sweep`)."""

from __future__ import annotations

import sys

from ._common import EXECUTOR_FLAGS, add_executor_options, executor_of, print_json

__all__ = ["register"]

FLAGS = {"out_dir": "--out", **EXECUTOR_FLAGS}


def register(sub) -> None:
    p = sub.add_parser("sweep", help="characterise a sample of designs in parallel; the Pareto front",
                       description="Characterise every design of a grid, Latin hypercube or Sobol sample "
                       "over design parameters (a TOML spec: base design, [parameters] with bounds in the "
                       "keys' units, sample kind and count, loads; each design at vsu characterise's default "
                       "accuracy, the part model converged with an error estimate per load, unless the spec "
                       "pins elements_per_side), one row in DIR/sweep.partial.csv "
                       "as soon as each is done, then the Pareto front of range, linearity, safety and mass "
                       "with plots, written into DIR as one transaction. An interrupted sweep keeps what it "
                       "finished; rerun it into the same --out to finish it.")
    p.add_argument("spec", metavar="SPEC.toml", help="sweep spec (see the README)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="output directory (default: reports/sweep_<spec name>); rerunning into it resumes")
    add_executor_options(p)
    p.add_argument("--no-pdf", action="store_true", help="CSV and JSON only")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    p.set_defaults(func=run, flags=FLAGS)


def run(args) -> int:
    from ..analysis.studies.sweep import load_sweep_spec
    from ..report.sweep import sweep_report
    from ..report.text import sweep_text
    from ..report.writer import check_out_dir, default_report_dir, safe_stem

    spec = load_sweep_spec(args.spec)
    out = check_out_dir(args.out or default_report_dir() / f"sweep_{safe_stem(spec.name)}")
    with executor_of(args) as info:
        rep = sweep_report(spec, out, info, quiet=args.quiet, pdf=not args.no_pdf)
    if args.json:
        print_json({"out_dir": str(out.resolve()), "counts": rep.counts, "pareto": list(rep.front),
                    "model": rep.model, "evaluated": len(rep.run.points), "skipped": rep.run.skipped,
                    "seconds": rep.run.seconds, "executor": rep.run.executor,
                    "written": [str(p.resolve()) for p in rep.files]})
    elif not args.quiet:
        print(sweep_text(rep))
    if not args.quiet and rep.counts["ok"] == 0:
        print("vsu sweep: no design could be characterised (see the reasons in sweep.csv)", file=sys.stderr)
    return 0
