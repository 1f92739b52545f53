"""``vsu characterise DESIGN.toml``: k_v(t_v), stresses and the fitted law of one design.

What the user must know goes to stderr as ``vsu characterise: warning: ...`` (and into ``warnings`` with
``--json``): a safety factor below the required one (``--min-safety-factor``, default 1: the design
yields), a fit of fewer than 5 points, a negative fitted stiffness at zero tension, eq. (1) compared
outside the 100..900 N it was fitted on. The exit status stays 0: the analysis itself succeeded.
"""

from __future__ import annotations

import argparse

from ..design.mesh import MODELS
from ._common import (
    FATIGUE_FLAGS,
    add_corner_offsets,
    add_fatigue_options,
    add_loads,
    add_min_safety_factor,
    add_width_model,
    design_of,
    elements_per_side,
    parse_loads,
    parse_tension_cycle,
    print_json,
    print_warnings,
)

__all__ = ["register"]

FLAGS = {"loads_N": "--loads", "out_dir": "--out", "elements_per_side": "--elements-per-side",
         "min_safety_factor": "--min-safety-factor", **FATIGUE_FLAGS}


def register(sub) -> None:
    p = sub.add_parser("characterise", aliases=["characterize"],
                       help="nonlinear FE characterisation of a design: k_v(t_v), stress, fitted law",
                       description="Load the flexure from 0 to t_max with the nonlinear FE solver; "
                       "report the AC elongation, tangent stiffness k_v = dt/d(delta), peak stress and "
                       "safety factor at the requested loads, the quadratic fit (eq. (1) form), linearity "
                       "and range.")
    p.add_argument("design", metavar="DESIGN.toml", help="design file (units in keys)")
    add_loads(p)
    p.add_argument("--elements-per-side", type=elements_per_side, default=None, metavar="N",
                   help="beam elements per side (default 64, Richardson-extrapolated from 32/64: k_v within "
                   "0.002 %% of mesh-converged; a given N is solved as given unless --extrapolate)")
    p.add_argument("--model", choices=MODELS, default="quarter",
                   help="symmetric quarter model (default, as every command) or all four sides")
    p.add_argument("--extrapolate", action=argparse.BooleanOptionalAction, default=None,
                   help="Richardson extrapolation over two meshes (N/2 and N elements per side, order 2; a "
                   "third, N/4, for the error estimate per load): default on at the default mesh, off with "
                   "--elements-per-side; --no-extrapolate: one plain mesh, no estimate")
    add_min_safety_factor(p)
    add_fatigue_options(p)
    add_corner_offsets(p)
    add_width_model(p, "k and delta of the part with the width effect of the free edges (plate-strip: "
                    "Searle / Ashwell plate strip, validity range in the output) or of the plane-strain beam "
                    "(none)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("--out", metavar="DIR", help="write CSV files (units in headers) and the STL solid here")
    p.set_defaults(func=run, flags=FLAGS)


def run(args) -> int:
    from ..analysis.flexure.characterise import characterise, check_loads
    from ..analysis.flexure.law import paper_law
    from ..analysis.strength.fatigue import assess_fatigue
    from ..report.serialise import to_dict
    from ..report.text import characterisation_text, fatigue_text, width_text
    from ..report.writer import characterisation_output, write_characterisation

    loads = parse_loads(args.loads)
    loads = check_loads(loads, "--loads")  # before the cycle, which must lie within them
    cycle = parse_tension_cycle(args.tension_cycle, t_max_N=max(loads))
    design = design_of(args)
    if args.out:
        characterisation_output(design, args.out).check()  # before any work
    res = characterise(design, loads, args.elements_per_side, model=args.model, extrapolate=args.extrapolate,
                       min_safety_factor=args.min_safety_factor)
    ref = paper_law()
    fatigue = assess_fatigue(res, cycle, args.fatigue_criterion)
    width = res.width  # the plate-strip correction k and delta include (None: the plane-strain beam)
    warns = [*res.warnings_as(law=ref), *filter(None, [fatigue.warning(design.name)])]
    warns += [w for w in [width.warning(design.name) if width else None] if w]
    written = write_characterisation(res, args.out, fatigue, width) if args.out else []
    if args.json:
        out = to_dict(res, eq1=ref, written=written)
        out["fatigue"] = to_dict(fatigue)
        if width is not None:
            out["width"] = to_dict(width)
        out["warnings"] += [w for w in warns if w not in out["warnings"]]
        print_json(out)
    else:
        print(characterisation_text(res, ref))
        print(fatigue_text(fatigue))
        if width is not None:
            print(width_text(width))
        for p in written:
            print(f"wrote {p}")
    print_warnings("characterise", warns)
    return 0
