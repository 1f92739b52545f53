"""``vsu tolerance DESIGN.toml --sigma KEY=SIGMA ...``: Monte Carlo over manufacturing tolerances (the
analysis: :mod:`vsu.analysis.studies.tolerance`, the files: :mod:`vsu.report.tolerance`)."""

from __future__ import annotations

import argparse

from ..errors import InputError
from ._common import (
    EXECUTOR_FLAGS,
    PAPER_LOADS_TEXT,
    add_corner_offsets,
    add_executor_options,
    add_width_model,
    design_of,
    elements_per_side,
    executor_of,
    parse_loads,
    print_json,
)

__all__ = ["register", "parse_sigmas"]

FLAGS = {"out_dir": "--out", "samples": "--samples", "loads_N": "--loads", "parameter": "--sigma",
         "elements_per_side": "--elements-per-side", **EXECUTOR_FLAGS}


def register(sub) -> None:
    p = sub.add_parser("tolerance", help="Monte Carlo over manufacturing tolerances: the spread of k_v, the "
                       "law, range, safety factor and Table 1 tensions",
                       description="Scatter design parameters about their nominal values (normal, or uniform "
                       "with the same standard deviation), characterise every sample (in parallel) and give "
                       "the spread (mean, std, percentiles) of k_v at each load, of the fitted law, range, "
                       "safety factor and the joint's Table 1 tensions, with first-order sensitivities "
                       "(per cent per +1 % of each input) from the same solves.")
    p.add_argument("design", metavar="DESIGN.toml", help="the nominal design")
    p.add_argument("--sigma", action="append", required=True, metavar="KEY=SIGMA",
                   help="standard deviation of a design key in its unit, e.g. thickness_mm=0.005 "
                   "(repeatable)")
    p.add_argument("--distribution", action="append", default=[], metavar="KEY=normal|uniform",
                   help="the distribution of a key (default normal; uniform: nominal +/- sqrt(3) sigma)")
    p.add_argument("--samples", type=int, default=64, metavar="N", help="Monte Carlo samples (default 64)")
    p.add_argument("--seed", type=int, default=0, help="seed of the Latin hypercube (default 0)")
    p.add_argument("--loads", default=PAPER_LOADS_TEXT, metavar="START:STOP:STEP|T1,...",
                   help=f"loads [N] (default {PAPER_LOADS_TEXT})")
    p.add_argument("--elements-per-side", type=elements_per_side, default=None, metavar="N",
                   help="beam elements per side of every sample (default: vsu characterise's default, 64 "
                   "Richardson-extrapolated from 32/64 with an error estimate per load; a given N is solved "
                   "as given unless --extrapolate)")
    p.add_argument("--extrapolate", action=argparse.BooleanOptionalAction, default=None,
                   help="Richardson extrapolation of every sample (default: on at the default mesh, off with "
                   "--elements-per-side; --no-extrapolate: one plain mesh, no estimate)")
    add_corner_offsets(p)
    add_width_model(p, "the samples' k and delta with the free edges' width effect (plate-strip) or of the "
                    "plane-strain beam (none)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write tolerance_samples.csv, tolerance_summary.csv, tolerance_sensitivity.csv and "
                   "tolerance.pdf here")
    add_executor_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors (no progress bar: it goes "
                   "to stderr when that is a terminal)")
    p.set_defaults(func=run, flags=FLAGS)


def _pairs(items, option: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for text in items:
        key, sep, value = str(text).partition("=")
        if not (sep and key.strip() and value.strip()):
            raise InputError(option, text, "KEY=VALUE, e.g. thickness_mm=0.005")
        if key.strip() in out:
            raise InputError(option, text, "each key once")
        out[key.strip()] = value.strip()
    return out


def parse_sigmas(sigmas, distributions):
    """``--sigma`` and ``--distribution`` texts into :class:`~vsu.analysis.studies.tolerance.Tolerance`
    objects."""
    from ..analysis.studies.tolerance import Tolerance

    sig = _pairs(sigmas, "--sigma")
    dist = _pairs(distributions, "--distribution")
    unknown = [k for k in dist if k not in sig]
    if unknown:
        raise InputError("--distribution", unknown[0], "a key also given with --sigma")
    out = []
    for key, text in sig.items():
        try:
            value = float(text)
        except ValueError:
            raise InputError("--sigma", f"{key}={text}", "a number (the standard deviation in the key's unit)"
                             ) from None
        out.append(Tolerance(key, value, dist.get(key, "normal")))
    return out


def run(args) -> int:
    from ..analysis.studies.tolerance import tolerance_study
    from ..output import FolderOutput
    from ..report.progress import ProgressBar
    from ..report.tolerance import TOLERANCE_FILES, tolerance_dict, tolerance_lines, write_tolerance

    tolerances = parse_sigmas(args.sigma, args.distribution)
    loads = parse_loads(args.loads)
    design = design_of(args)
    if args.out:
        FolderOutput(args.out, TOLERANCE_FILES, field="out_dir").check()  # before any work
    with executor_of(args) as info, ProgressBar(args.samples, desc="tolerance", quiet=args.quiet,
                                                unit="sample") as bar:
        res = tolerance_study(design, tolerances, samples=args.samples, seed=args.seed, loads_N=loads,
                              elements_per_side=args.elements_per_side, extrapolate=args.extrapolate,
                              info=info, progress=bar.update)
    written = write_tolerance(res, args.out) if args.out else []
    if args.json:
        print_json({**tolerance_dict(res), "written": [str(p) for p in written]})
    elif not args.quiet:
        print("\n".join(tolerance_lines(res)))
        for p in written:
            print(f"wrote {p}")
    return 0
