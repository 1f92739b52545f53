"""``vsu design REQUIREMENT.toml``: the part that meets a requirement, for every material and number of
units in series, ranked (a candidate that misses a requirement never ranks above one that meets it).

Progress (tqdm) goes to stderr on a terminal (as every command's; off with ``--quiet``). ``--out DIR``
writes every candidate's design file (provenance: the command) and ``summary.json`` and ``frontier.csv`` as
one folder transaction. Exit status 0 when a design meets the
requirement, 1 when none does (the nearest ones and what binds are printed), 2 bad input (nothing written).
"""

from __future__ import annotations

import csv
import io
import sys

from ..errors import InputError
from ..output import FolderOutput
from ._common import (
    EXECUTOR_FLAGS,
    ProgressCallback,
    add_executor_options,
    executor_of,
    positive_int,
    print_json,
)

__all__ = ["register", "parse_units"]

FLAGS = {"materials": "--materials", "units_in_series": "--units-in-series", "objective": "--objective",
         "max_evaluations": "--max-evaluations", "starts": "--starts", "seed": "--seed", **EXECUTOR_FLAGS}


def register(sub) -> None:
    p = sub.add_parser("design", help="find the part that meets a requirement (material, units in series)",
                       description="For every material of the requirement's processes and every number of "
                       "units in series, search the design parameters (the width and fillet radius within "
                       "the process's limits) for the design that meets every requirement with the smallest "
                       "objective; rank them (meeting first) and recommend one, or say what binds.")
    p.add_argument("requirement", metavar="REQUIREMENT.toml", help="requirement file (docs/requirements.md)")
    p.add_argument("--materials", default=None, metavar="A,B,...",
                   help="materials to search (default: every material of the requirement's processes)")
    p.add_argument("--units-in-series", default="1..4", metavar="N|A..B|A,B",
                   help="numbers of identical rhombi in series to search (default 1..4; e.g. 1, 2,3)")
    p.add_argument("--objective", default="mass", choices=("mass", "length"),
                   help="what to minimise: the stack's mass or its length along the wire (default mass)")
    p.add_argument("--max-evaluations", type=positive_int, default=100, metavar="N",
                   help="characterisations per material and number of units, shared over the starts "
                   "(default 100)")
    p.add_argument("--starts", type=positive_int, default=1, metavar="N",
                   help="starts per material and number of units, run in parallel (default 1)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the starts (default 0)")
    p.add_argument("--base", default="reference", metavar="DESIGN.toml",
                   help="the design every search starts from (default the reference)")
    add_executor_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="DIR", help="write the candidates' design files and the summary here")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run, flags=FLAGS)


def parse_units(text: str) -> tuple[int, ...]:
    """``"3"``, ``"1..4"`` or ``"1,2,4"`` as the numbers of units in series."""
    from ..analysis.studies.design_study import MAX_UNITS

    allowed = f"N, A..B or A,B,... with integers from 1 to {MAX_UNITS}"
    try:
        if ".." in text:
            a, b = (int(v) for v in text.split("..", 1))
            out = tuple(range(a, b + 1))
        else:
            out = tuple(int(v) for v in text.split(","))
    except ValueError:
        raise InputError("--units-in-series", text, allowed) from None
    if not out or any(not 1 <= n <= MAX_UNITS for n in out) or len(set(out)) != len(out):
        raise InputError("--units-in-series", text, allowed)
    return out


def run(args) -> int:
    from ..analysis.studies.design_study import design_study
    from ..design.requirement import load_requirement
    from ..design.schema import load_design
    from ..report.design_summary import FILES, OWNED, candidate_file, design_summary_text, summary_dict

    req = load_requirement(args.requirement)
    units = parse_units(args.units_in_series)
    mats = None
    if args.materials:
        mats = [m.strip() for m in args.materials.split(",") if m.strip()]
        for m in mats:
            if m not in req.materials:
                raise InputError("--materials", m, "materials of the requirement's processes: "
                                 + ", ".join(req.materials))
    if args.seed < 0:
        raise InputError("--seed", args.seed, "an integer >= 0")
    out = FolderOutput(args.out, FILES, field="--out", owned=OWNED) if args.out else None
    if out is not None:
        out.check()  # before any work
    base = load_design(args.base)
    command = "vsu design " + " ".join(sys.argv[2:]) if sys.argv[1:2] == ["design"] else "vsu design"
    progress = ProgressCallback(args.quiet, "vsu design: starts", "start")
    with executor_of(args) as info:
        study = design_study(req, base, materials=mats, units=units, objective=args.objective,
                             max_evaluations=args.max_evaluations, starts=args.starts, seed=args.seed,
                             info=info, progress=progress)
    progress.close()
    files = {}
    if out is not None:
        from ..analysis.studies.design_study import frontier
        from ..report.frontier_plot import FRONTIER_PDF, write_frontier_pdf

        with out.transaction() as tmp:
            tmp.mkdir(exist_ok=True)
            for c in study.candidates:
                name, text = candidate_file(c, command, repr(req.name))
                (tmp / name).write_text(text)
                files[id(c)] = name
            summary = summary_dict(study, files)
            (tmp / "summary.json").write_text(_json(summary))
            rows = frontier(study)
            (tmp / "frontier.csv").write_text(_frontier_csv(rows))
            write_frontier_pdf(tmp / FRONTIER_PDF, rows, req.service.fatigue_safety_factor,
                               req.envelope.along_wire_m * 1e3, req.name)
    if args.json:
        print_json(summary_dict(study, files))
    else:
        print(design_summary_text(study, files, args.out))
    return 0 if study.recommended is not None else 1


def _json(obj) -> str:
    from ..report.serialise import json_text

    return json_text(obj) + "\n"


def _frontier_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()
