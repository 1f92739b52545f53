"""``vsu validate DESIGN.toml``: the beam model against a CalculiX continuum model of the actual part.

Builds the continuum deck of the solid profile (``--continuum 2d``: plane strain, CPE8R; ``3d``: C3D20R over
the width with free edges; the design's fillets included), runs ccx in a temporary folder, and sets k_v and
the AC elongation beside the beam model's at each load, with the difference in percent; the peak stresses at
the inner corners and mid-side and the stress concentration factors. Exit status 0 when every |difference|
is within ``--tolerance``, 1 when one is beyond it (or ccx failed), 2 for bad input or when ccx is missing.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from ..analysis.continuum.ccx import JOB_NAME as JOB
from ..design.rhombus.continuum_deck import CONTINUUM_MODELS, MESH_NAMES
from ..errors import InputError
from ._boundary import EXIT_FAILURE, EXIT_INPUT
from ._common import (
    ProgressCallback,
    add_corner_offsets,
    add_loads,
    add_width_model,
    design_of,
    elements_per_side,
    parse_loads,
    print_json,
    print_warnings,
)

__all__ = ["register", "run"]
FLAGS = {"loads_N": "--loads", "out_dir": "--out", "keep": "--keep", "tolerance_percent": "--tolerance",
         "elements_per_side": "--elements-per-side", "continuum": "--continuum", "mesh": "--mesh",
         "timeout_s": "--timeout", "corner_offsets": "--corner-offsets", "width_model": "--width-model"}


def register(sub) -> None:
    p = sub.add_parser("validate", help="the beam model against a CalculiX continuum model of the part",
                       description="Run CalculiX on a continuum model of the design's actual solid profile "
                       "(corners, fillets, plane strain or the free edges of the width) and compare k_v and "
                       "the AC elongation with the beam model at each load; the continuum's peak stresses at "
                       "the inner corners and mid-side and the stress concentration factors. Needs ccx "
                       "(apt-get install calculix-ccx).")
    p.add_argument("design", metavar="DESIGN.toml", help="design file (units in keys)")
    p.add_argument("--continuum", choices=CONTINUUM_MODELS, default="2d",
                   help="2d: quarter model in plane strain, CPE8R (default); 3d: C3D20R over the half width "
                   "with a free edge")
    p.add_argument("--mesh", choices=MESH_NAMES, default="coarse",
                   help="continuum mesh (default coarse: k within 0.07 %% of medium at 100 N, 0.01 %% from "
                   "300 N; see docs/notes/continuum.md)")
    add_loads(p)
    p.add_argument("--tolerance", type=float, default=0.5, metavar="PERCENT",
                   help="largest |difference| of k_v or elongation accepted, in %% (default 0.5); beyond it "
                   "the exit status is 1")
    p.add_argument("--elements-per-side", type=elements_per_side, default=None, metavar="N",
                   help="beam elements per side of the beam model (default 64, as every command)")
    p.add_argument("--timeout", type=float, default=1800.0, metavar="SECONDS",
                   help="wall-clock limit of the ccx run (default 1800 s)")
    add_corner_offsets(p)
    add_width_model(p, "the beam model's k and elongation with the width effect of the free edges "
                    "(plate-strip: Searle / Ashwell, as vsu characterise; for --continuum 3d) or plane "
                    "strain (none)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument("--out", metavar="DIR", help="write <name>_validation_<2d|3d>.csv, ..._stress.csv and "
                   "....json here (units in the headers)")
    p.add_argument("--keep", metavar="DIR", help="run ccx in DIR and keep its deck and results there "
                   f"({JOB}.inp, {JOB}.frd, {JOB}.dat: open the .frd in CGX or ParaView); replaces the "
                   f"{JOB}.* files of an earlier run")
    p.add_argument("--quiet", action="store_true", help="no progress bar (ccx's load steps, on stderr when "
                   "that is a terminal) and no table: the exit status says it")
    p.set_defaults(func=run, flags=FLAGS)


def _keep_folder(text: str | None) -> Path | None:
    """``--keep DIR`` checked before any work: a folder, or a place one can be made (exit 2 otherwise)."""
    if text is None:
        return None
    p = Path(text).expanduser()
    if p.exists() and not p.is_dir():
        raise InputError("--keep", text, "a folder (it is a file)")
    parent = next((a for a in (p, *p.parents) if a.exists()), None)
    if parent is None or not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise InputError("--keep", text, "a folder that can be written")
    return p


def _say_kept(keep: Path | None, new_folder: bool, t0: float) -> None:
    """One line on where ccx's files are, if it ran in ``keep`` (the run creates the folder)."""
    deck = None if keep is None else keep / f"{JOB}.inp"
    if deck is None or not deck.exists() or deck.stat().st_mtime < t0 - 1.0:
        return  # stopped before ccx ran (bad input, the beam model): nothing kept, nothing to say
    made = " (created)" if new_folder else ""
    print(f"vsu validate: kept the ccx deck and results in {keep}{made}: {JOB}.inp (the deck), {JOB}.frd "
          f"(open in CGX: cgx {deck.with_suffix('.frd')}, or ParaView), {JOB}.dat", file=sys.stderr)


def run(args) -> int:
    from ..analysis.continuum.ccx import ccx_available, ccx_missing_message
    from ..analysis.continuum.validate import check_options, validate
    from ..report.serialise import to_dict
    from ..report.validation import validation_output, validation_text, write_validation

    loads, _ = check_options(parse_loads(args.loads), args.tolerance, args.timeout)  # before anything runs
    design = design_of(args)
    if args.out:
        validation_output(design, args.continuum, args.out).check()  # before any work
    keep = _keep_folder(args.keep)
    if ccx_available() is None:
        print(f"vsu validate: error: {ccx_missing_message()}", file=sys.stderr)
        return EXIT_INPUT
    bar = ProgressCallback(args.quiet, "ccx", "step")
    new_folder, t0 = keep is not None and not keep.is_dir(), time.time()
    try:
        v = validate(design, args.continuum, args.mesh, loads, args.tolerance, args.elements_per_side,
                     timeout_s=args.timeout, keep=keep, progress=bar)
    finally:
        bar.close()
        _say_kept(keep, new_folder, t0)
    written = write_validation(v, args.out) if args.out else []
    if args.json:
        print_json(to_dict(v, written=written))
    elif not args.quiet:
        print(validation_text(v))
        for p in written:
            print(f"wrote {p}")
    print_warnings("validate", v.warnings)
    return 0 if v.within_tolerance else EXIT_FAILURE
