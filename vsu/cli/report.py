"""``vsu report``: the main job. On the built-in data and with no arguments it regenerates the VSU law from
the reference geometry, compares the flexure variants of ``data/variants``, feeds the fitted law into the
joint (Table 1, stiffness maps) and writes CSV tables, ``summary.json`` and a PDF to ``reports/`` (the
project's ``reports/`` directory beside ``data/``, or ``$VSU_REPORTS``; see :mod:`vsu.report.writer`).

Progress goes to stderr, a short summary and the paths written to stdout. The output folder is checked
before any work; the report is built in a hidden folder beside it and swapped in whole only when complete
(:mod:`vsu.output`): a failed or interrupted run leaves the previous report untouched. Exit status: 0 all
variants characterised; 1 some rejected (listed with their reasons; the report is still written), the
reference design failed or the report could not be written (nothing replaced); 2 bad input (nothing
written).
"""

from __future__ import annotations

import sys

from ..analysis.joint.checks import DX_MODELS
from ..analysis.studies.metrics import RANKINGS
from ._common import (
    FATIGUE_FLAGS,
    add_corner_offsets,
    add_fatigue_options,
    add_min_safety_factor,
    elements_per_side,
    parse_tension_cycle,
    print_json,
    progress_lines,
)

__all__ = ["register"]

FLAGS = {"out_dir": "--out", "min_safety_factor": "--min-safety-factor", "requirement": "--requirement",
         "MEASURED file": "--measured", **FATIGUE_FLAGS}


def register(sub) -> None:
    p = sub.add_parser("report",
                       help="regenerate the VSU law, compare variants, run the joint; write CSV + PDF",
                       description="Characterise the reference design and the flexure variants, compare "
                       "them, feed the reference's fitted law into the joint model (Table 1, achievable "
                       "stiffness over pose and torque), and write CSV tables (units in every header), "
                       "summary.json and a multi-page PDF.")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="output directory (default: the project's reports/ beside data/, or $VSU_REPORTS)")
    p.add_argument("--variants", nargs="+", metavar="DIR_OR_FILE", default=None,
                   help="variant design files or directories of them (default data/variants)")
    p.add_argument("--reference", metavar="DESIGN.toml", default=None,
                   help="reference design whose fitted law feeds the joint "
                   "(default data/designs/reference.toml)")
    p.add_argument("--elements-per-side", type=elements_per_side, default=None, metavar="N",
                   help="beam elements per side (default: the mesh default)")
    p.add_argument("--dx", choices=DX_MODELS, default="exact",
                   help="D_x model of the joint map: exact derivative (default) or the printed eq. (33); "
                   "Table 1 is given in both")
    p.add_argument("--rank-by", choices=tuple(RANKINGS), default="range",
                   help="order of the comparison table (default range)")
    add_min_safety_factor(p)
    add_fatigue_options(p)
    add_corner_offsets(p)
    p.add_argument("--ccx", action="store_true",
                   help="also check the reference against CalculiX when ccx is on PATH: the beam deck "
                   "(about 1.5 s) and the 2D continuum validation page (vsu validate, coarse mesh, "
                   "100/500/900 N, about 15-25 s); the report says whether they ran")
    p.add_argument("--requirement", metavar="REQUIREMENT.toml", default="paper",
                   help="the requirement the variants are checked against; the first page recommends the "
                   "part that meets it (default data/requirements/paper.toml; none: no recommendation)")
    p.add_argument("--measured", metavar="FILE.csv", default=None,
                   help="a tensile test of the made reference (a testing machine's force-elongation CSV, as "
                   "vsu fit-test reads it): adds its measured law against the model and eq. (1) and the "
                   "as-built thickness and modulus (some 10-15 s more)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress and no summary (errors still shown)")
    p.set_defaults(func=run, flags=FLAGS, environment=lambda args: () if args.out else ("VSU_REPORTS",))


def run(args) -> int:
    from ..paper import PAPER_LOADS_N
    from ..report.serialise import summary_dict
    from ..report.text import summary_text
    from ..report.writer import build_report

    cycle = parse_tension_cycle(args.tension_cycle, t_max_N=max(PAPER_LOADS_N))
    progress = progress_lines(args.quiet)
    rep = build_report(args.variants, args.out, reference=args.reference,
                       elements_per_side=args.elements_per_side, dx=args.dx, rank_by=args.rank_by,
                       progress=progress, min_safety_factor=args.min_safety_factor, ccx=args.ccx,
                       tension_cycle_N=cycle, fatigue_criterion=args.fatigue_criterion,
                       corner_offsets=args.corner_offsets,
                       requirement=None if args.requirement == "none" else args.requirement,
                       measured=args.measured)
    if args.json:
        d = summary_dict(rep, [p.name for p in rep.files])
        d["out_dir"] = str(rep.out_dir.resolve())
        d["written"] = [str(p.resolve()) for p in rep.files]
        d["date"] = rep.date.isoformat()
        print_json(d)
    elif not args.quiet:
        print(summary_text(rep))
    if rep.comparison.failing:
        names = ", ".join(f"{v.label} ({v.metrics.safety_mark})" for v in rep.comparison.failing)
        print(f"vsu report: warning: {len(rep.comparison.failing)} variant(s) below the required safety "
              f"factor {rep.comparison.min_safety_factor:g}: {names}; marked in every output and ranked last",
              file=sys.stderr)
    if rep.comparison.rejected:
        names = ", ".join(v.label for v in rep.comparison.rejected)
        print(f"vsu report: {len(rep.comparison.rejected)} variant(s) rejected ({names}); the report was "
              f"written to {rep.out_dir}", file=sys.stderr)
    return rep.exit_status
