"""``vsu compare DESIGN.toml...``: characterise flexure variants and rank them.

Prints a ranked table (or ``--json``); ``--out DIR`` also writes the comparison CSVs. Exit status 0 when
every variant was characterised, 1 when some were rejected (bad design file, colliding sides, no
convergence; each is listed with its reason and the others still run), 2 on bad command-line input.
"""

from __future__ import annotations

import sys

from ..analysis.studies.metrics import RANKINGS
from ._common import (
    FATIGUE_FLAGS,
    add_corner_offsets,
    add_fatigue_options,
    add_loads,
    add_min_safety_factor,
    elements_per_side,
    parse_loads,
    parse_tension_cycle,
    print_json,
    print_warnings,
    progress_lines,
)

__all__ = ["register"]

FLAGS = {"loads_N": "--loads", "out_dir": "--out", "min_safety_factor": "--min-safety-factor",
         **FATIGUE_FLAGS}


def register(sub) -> None:
    p = sub.add_parser("compare", help="characterise flexure variants and rank them (range, linearity, ...)",
                       description="Characterise each design with the nonlinear FE solver at the same loads "
                       "and mesh and compare: k at t_min and t_max, range, linearity, fitted law and its "
                       "deviation from eq. (1), elongation, peak stress and safety factor, mass, volume, "
                       "envelope, and energy utilisation U(t_max) / (V sigma_y^2 / (2 E)).")
    p.add_argument("designs", nargs="+", metavar="DESIGN.toml",
                   help="design files, or directories of them (their *.toml)")
    p.add_argument("--rank-by", default="range", choices=tuple(RANKINGS),
                   help="order of the table: " + "; ".join(f"{k}: {v[2]}" for k, v in RANKINGS.items())
                   + " (default range)")
    p.add_argument("--elements-per-side", type=elements_per_side, default=None, metavar="N",
                   help="beam elements per side (default: the mesh default)")
    add_loads(p, "loads [N]")
    add_min_safety_factor(p)
    add_fatigue_options(p)
    add_corner_offsets(p)
    p.add_argument("--out", metavar="DIR", help="also write comparison.csv, characterisation_points.csv, "
                   "characterisation_dense.csv and variants.csv here (units in the headers)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=run, flags=FLAGS)


def run(args) -> int:
    from ..analysis.flexure.characterise import check_loads
    from ..analysis.studies.compare import compare
    from ..report.serialise import to_dict
    from ..report.text import comparison_text
    from ..report.writer import comparison_output, write_comparison

    loads = parse_loads(args.loads)
    loads = check_loads(loads, "--loads")  # before the cycle, which must lie within them
    cycle = parse_tension_cycle(args.tension_cycle, t_max_N=max(loads))
    if args.out:
        comparison_output(args.out).check()  # before any work
    progress = progress_lines(args.quiet)
    comp = compare(args.designs, loads_N=loads, elements_per_side=args.elements_per_side,
                   rank_by=args.rank_by, progress=progress, min_safety_factor=args.min_safety_factor,
                   tension_cycle_N=cycle, fatigue_criterion=args.fatigue_criterion,
                   corner_offsets=args.corner_offsets)
    written = write_comparison(comp, args.out, args.rank_by) if args.out else []
    if args.json:
        print_json(to_dict(comp, written=written))
    else:
        print(comparison_text(comp))
        for p in written:
            print(f"wrote {p}")
    print_warnings("compare", comp.warnings)
    if comp.rejected:
        print(f"vsu compare: {len(comp.rejected)} of {len(comp.variants)} variants rejected", file=sys.stderr)
        return 1
    return 0
