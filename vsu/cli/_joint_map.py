"""``vsu joint map MODULE.toml --about x|y|z --angles-deg A:B:STEP [--torque ...] [--json] [--out DIR]``: the
reachable range of each diagonal entry and eigenvalue of sym K over poses (exit 1 where none balances);
``--out DIR`` also writes ``joint_map.csv`` and ``joint_map.pdf`` (:mod:`vsu.report.maps`)."""

from __future__ import annotations

import sys

from ..errors import InputError
from . import EXIT_FAILURE, EXIT_OK
from ._common import add_json, add_subcommand, parse_numbers, parse_range, print_json
from ._joint_input import restated

__all__ = ["register_map"]


def register_map(sub) -> None:
    """Add ``map`` to the ``vsu joint`` subcommands."""
    m = add_subcommand(sub, "map", help="reachable stiffness of a joint module over poses",
                       description="At each pose (a rotation about one axis), the least and greatest of "
                       "each diagonal entry and eigenvalue of sym K over the tensions within the limits that "
                       "balance the torque.",
                       examples=[("vsu joint map data/joints/spherical_6wire.toml --about x "
                                  "--angles-deg=-20:20:10 --torque 0,0,0",
                                  "over rotations about x (a range starting with '-' after '=')"),
                                 ("vsu joint map data/joints/spherical_6wire.toml --about z "
                                  "--angles-deg=-10:10:5 --out build/joint_map",
                                  "also the CSV and the PDF (range map, ellipsoids)")])
    m.add_argument("module", metavar="MODULE.toml", help="a joint module file (data/joints)")
    m.add_argument("--about", choices=("x", "y", "z"), default="x", help="the rotation axis (default x)")
    m.add_argument("--angles-deg", default="-20:20:10", metavar="A:B:STEP",
                   help="poses from A to B deg in steps of STEP (default -20:20:10)")
    m.add_argument("--torque", default=None, metavar="TX,TY,TZ", help="external torque [N m] (default 0)")
    m.add_argument("--tension-limits", metavar="TMIN,TMAX", help="tension limits [N] (default the module's)")
    add_json(m)
    m.add_argument("--out", metavar="DIR", help="also write joint_map.csv and joint_map.pdf (the range map "
                   "and, for a 3-DOF module, stiffness ellipsoids at poses) here")
    m.set_defaults(func=_map, flags={"out_dir": "--out"})


def _inputs(args):
    from ..analysis.joint import load_module

    module = load_module(args.module, field="MODULE.toml")
    _, angles = parse_range(args.angles_deg, "--angles-deg", "deg", "A:B:STEP with A <= B, STEP > 0, at most "
                            "1000 poses", 1000)
    tau = ([0.0] * module.dof if args.torque is None
           else parse_numbers(args.torque, "--torque", "N m", module.dof))
    limits = None if args.tension_limits is None else parse_numbers(args.tension_limits, "--tension-limits",
                                                                 "N", 2)
    return module, angles, tau, limits


def _ellipsoids(module, rows, poses) -> list:
    """(label, K_s) at up to six of the reachable poses, evenly spread, with the max-min tensions."""
    import numpy as np

    from ..analysis.joint import module_stiffness

    ok = [i for i, r in enumerate(rows) if r["feasible"]]
    pick = [ok[int(round(j))] for j in np.linspace(0, len(ok) - 1, min(6, len(ok)))] if ok else []
    out = []
    for i in dict.fromkeys(pick):
        st = module_stiffness(module, poses[i], rows[i]["tensions_at_max_min_eigenvalue_N"])
        out.append((f"{rows[i]['angle_deg']:g} deg", np.array(st.symmetric_Nm_per_rad)))
    return out


def _map(args) -> int:
    import numpy as np

    from ..analysis.joint.reach import reachable_stiffness
    from ..errors import AnalysisError
    from ..report.maps import joint_map_output, write_joint_map

    try:
        module, angles, tau, limits = _inputs(args)
        if args.out:
            joint_map_output(args.out).check()  # before any work
        axis = np.eye(3)["xyz".index(args.about)]
        rows, failed, poses = [], [], []
        for a in angles:
            pose = np.radians(a) * (axis if module.dof == 3 else np.ones(1))
            poses.append(pose)
            try:
                reach = reachable_stiffness(module, pose, tau, limits)
                rows.append({"angle_deg": float(a), "feasible": True, **reach.to_dict()})
            except AnalysisError as exc:
                failed.append(f"{a:g} deg: {exc}")
                rows.append({"angle_deg": float(a), "feasible": False, "message": str(exc)})
    except InputError as exc:
        raise restated(exc) from None
    title = (f"{module.name}: reachable sym K over rotations about {args.about}, torque "
             f"{', '.join(f'{v:g}' for v in tau)} N m")
    if args.out:
        ells = _ellipsoids(module, rows, poses) if module.dof == 3 else []
        write_joint_map(args.out, title, rows, args.about, module.dof, ells)
    if args.json:
        print_json({"module": module.name, "about": args.about, "torque_Nm": tau, "poses": rows})
    else:
        print(title.replace("sym K", "sym K [N m/rad]"))
        for r in rows:
            if "diagonal_min_Nm_per_rad" not in r:
                print(f"  {r['angle_deg']:7g} deg: none (no tensions within the limits balance the torque)")
                continue
            pairs = zip(r["diagonal_min_Nm_per_rad"], r["diagonal_max_Nm_per_rad"], strict=True)
            diag = "; ".join(f"{lo:.4g}..{hi:.4g}" for lo, hi in pairs)
            print(f"  {r['angle_deg']:7g} deg: diagonal {diag}; smallest eigenvalue "
                  f"{r['eigenvalue_min_Nm_per_rad'][0]:.4g}..{r['eigenvalue_max_Nm_per_rad'][0]:.4g}")
        if args.out:
            print(f"written: {args.out}/joint_map.csv, joint_map.pdf")
    for f in failed:
        print(f"vsu joint: analysis failed: {f}", file=sys.stderr)
    return EXIT_FAILURE if failed else EXIT_OK
