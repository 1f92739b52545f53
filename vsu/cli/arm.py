"""``vsu arm``: the arm (shoulder, elbow, wrist modules in series) and its end effector's stiffness.

* ``vsu arm stiffness ARM.toml --joints-deg Q1,...,Q7 [--wrench FX,FY,FZ,MX,MY,MZ] [--tensions
  centre|max-min] [--json]``: the tool point's Cartesian stiffness by compliance in series with the
  geometric term of the load (docs/notes/joint-module.md, "The arm"). Exit 1 when a module cannot balance
  its share of the load (the LP's certificate), 2 on bad input (one line).
* ``vsu arm swtd ARM.toml --joints-deg ... (--point-stiffness KX,KY,KZ | --point-stiffness-matrix
  K11,...,K33) [--wrench ...] [--json]``: module tensions giving the tool point that stiffness (best fit).
* ``vsu arm map ARM.toml --joints-deg Q1..Q7 --vary I:A:B:STEP [--vary J:A:B:STEP] [--wrench ...] [--out
  DIR]``: the tool point's stiffness over a slice of the workspace (one or two joint coordinates varied);
  ``--out`` also writes ``arm_map.csv`` and ``arm_map.pdf`` (:mod:`vsu.report.maps`).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from . import EXIT_OK
from ._common import add_json, add_subcommand, parse_numbers, parse_range, print_json

__all__ = ["register"]

_FLAGS = {"joints": "--joints-deg", "wrench": "--wrench", "tension_mode": "--tensions",
          "arm file": "ARM.toml"}


def register(subparsers) -> None:
    """Add ``arm`` and its subcommands to the ``vsu`` parser."""
    p = subparsers.add_parser("arm", help="the arm: end-effector stiffness from its joint modules",
                              description="The arm's modules in series and the tool point's stiffness.")
    p.set_defaults(func=lambda args: p.error("a subcommand is required: stiffness"))
    sub = p.add_subparsers(dest="arm_command", metavar="SUBCOMMAND")
    s = add_subcommand(sub, "stiffness", help="the tool point's Cartesian stiffness at a pose and load",
                       description="Cartesian stiffness K_x of the tool point: C_x = J (K_q - K_g)^-1 J^T, "
                       "K_q the modules' symmetric joint stiffness at tensions balancing the load, K_g the "
                       "geometric term of the load.",
                       examples=[("vsu arm stiffness data/arms/paper.toml --joints-deg 10,-5,5,30,5,10,-5 "
                                  "--wrench 5,0,-10,0,0,0", "the tool point's stiffness under a load")])
    s.add_argument("arm", metavar="ARM.toml", help="an arm file (data/arms)")
    s.add_argument("--joints-deg", required=True, metavar="Q1,...,Q7",
                   help="joint coordinates [deg]: each spherical module's extrinsic x-y-z angles, each "
                   "revolute module's angle, from the base")
    s.add_argument("--wrench", default="0,0,0,0,0,0", metavar="FX,FY,FZ,MX,MY,MZ",
                   help="load on the tool point in the base frame [N, N m] (default none)")
    s.add_argument("--tensions", choices=("centre", "max-min"), default="centre",
                   help="module tensions: the feasibility LP's, furthest inside the limits (default), or "
                   "SWTD maximising each module's smallest eigenvalue")
    add_json(s)
    s.set_defaults(func=_stiffness, flags=_FLAGS)
    w = add_subcommand(sub, "swtd", help="module tensions for a desired tool-point stiffness",
                       description="Every module's tensions, balancing its share of the load, that bring the "
                       "tool point's stiffness (C_x[:3, :3])^-1 closest to the target (Frobenius, each entry "
                       "relative to the target's diagonal).",
                       examples=[("vsu arm swtd data/arms/paper.toml --joints-deg 0,0,0,30,0,0,0 "
                                  "--point-stiffness 1000,1200,150000 --wrench 0,0,-10,0,0,0",
                                  "the tensions for that tool-point stiffness")])
    w.add_argument("arm", metavar="ARM.toml", help="an arm file (data/arms)")
    w.add_argument("--joints-deg", required=True, metavar="Q1,...,Q7", help="joint coordinates [deg]")
    w.add_argument("--wrench", default="0,0,0,0,0,0", metavar="FX,FY,FZ,MX,MY,MZ",
                   help="load on the tool point in the base frame [N, N m] (default none)")
    tg = w.add_mutually_exclusive_group(required=True)
    tg.add_argument("--point-stiffness", metavar="KX,KY,KZ", help="desired diagonal [N/m]")
    tg.add_argument("--point-stiffness-matrix", metavar="K11,...,K33", help="desired matrix row by row [N/m]")
    add_json(w)
    w.set_defaults(func=_swtd, flags=_FLAGS)
    m = add_subcommand(sub, "map", help="the tool point's stiffness over a slice of the workspace",
                       description="The tool point's stiffness (eigenvalues, the tool free to turn and held) "
                       "with one or two joint coordinates varied; NaN where a module cannot balance its load "
                       "or the pose is singular.",
                       examples=[("vsu arm map data/arms/paper.toml --joints-deg 0,0,0,30,0,0,0 --vary "
                                  "4:10:60:10 --vary 1:-20:20:10 --wrench 0,0,-10,0,0,0",
                                  "the stiffness over the elbow and the first shoulder angle"),
                                 ("vsu arm map data/arms/paper.toml --joints-deg 0,0,0,30,0,0,0 --vary "
                                  "4:15:60:15 --wrench 0,0,-10,0,0,0 --out build/arm_map",
                                  "also the CSV and the PDF (eigenvalues, stiffness ellipses)")])
    m.add_argument("arm", metavar="ARM.toml", help="an arm file (data/arms)")
    m.add_argument("--joints-deg", required=True, metavar="Q1,...,Q7",
                   help="the other joint coordinates [deg]")
    m.add_argument("--vary", action="append", required=True, metavar="I:A:B:STEP",
                   help="joint coordinate I (1-based) from A to B deg in steps of STEP (once or twice; write "
                   "--vary=I:-A:B:STEP for a negative A)")
    m.add_argument("--wrench", default="0,0,0,0,0,0", metavar="FX,FY,FZ,MX,MY,MZ",
                   help="load on the tool point in the base frame [N, N m] (default none)")
    m.add_argument("--tensions", choices=("centre", "max-min"), default="centre", help="module tensions")
    add_json(m)
    m.add_argument("--out", metavar="DIR", help="also write arm_map.csv and arm_map.pdf (eigenvalues over "
                   "the slice, stiffness ellipses at the tool points) here")
    m.set_defaults(func=_map, flags={**_FLAGS, "out_dir": "--out"})



def _stiffness(args) -> int:
    from ..analysis.arm import arm_stiffness, load_arm

    arm = load_arm(args.arm, field="ARM.toml")
    q = _joints(arm, args.joints_deg)
    res = arm_stiffness(arm, q, parse_numbers(args.wrench, "--wrench", "N, N m"), tension_mode=args.tensions)
    if args.json:
        print_json({"joints_deg": np.degrees(res.joints_rad).tolist(), **res.to_dict()})
        return EXIT_OK
    kt = np.array(res.translational_stiffness_N_per_m)
    print(f"{res.arm}: tool point at {', '.join(f'{1e3 * v:.1f}' for v in res.tool_point_m)} mm, load "
          f"{', '.join(f'{v:g}' for v in res.wrench)} N, N m (tensions: {res.tension_mode})")
    for m, t, e in zip(arm.modules, res.module_tensions_N, res.module_eigenvalues_Nm_per_rad, strict=True):
        print(f"  {m.name}: tensions {', '.join(f'{v:.4g}' for v in t)} N; eigenvalues of sym K "
              f"{', '.join(f'{v:.4g}' for v in e)} N m/rad")
    print("translational stiffness K_xx [N/m]:")
    for row in kt:
        print("  [" + ", ".join(f"{v:11.5g}" for v in row) + "]")
    print("eigenvalues: " + ", ".join(f"{v:.5g}" for v in res.translational_eigenvalues_N_per_m) + " N/m")
    return EXIT_OK


def _joints(arm, text):
    q = np.radians(parse_numbers(text, "--joints-deg", "deg"))
    if q.size != arm.dof:
        raise InputError("--joints-deg", text, f"{arm.dof} angles (" + ", ".join(
            f"{m.name}: {m.module.dof}" for m in arm.modules) + ")", unit="deg")
    return q


def _swtd(args) -> int:
    from ..analysis.arm import load_arm
    from ..analysis.arm.swtd import arm_swtd

    arm = load_arm(args.arm, field="ARM.toml")
    q = _joints(arm, args.joints_deg)
    if args.point_stiffness:
        target = parse_numbers(args.point_stiffness, "--point-stiffness", "N/m")
        if len(target) != 3:
            raise InputError("--point-stiffness", args.point_stiffness, "3 numbers KX,KY,KZ", unit="N/m")
    else:
        k = parse_numbers(args.point_stiffness_matrix, "--point-stiffness-matrix", "N/m")
        if len(k) != 9:
            raise InputError("--point-stiffness-matrix", args.point_stiffness_matrix, "9 numbers", unit="N/m")
        target = [k[0:3], k[3:6], k[6:9]]
    res = arm_swtd(arm, q, target, parse_numbers(args.wrench, "--wrench", "N, N m"))
    if args.json:
        print_json(res.to_dict())
        return EXIT_OK
    print(f"{res.arm}: residual {res.residual_N_per_m:.5g} N/m (Frobenius of the reached minus the target); "
          f"relative {res.relative_residual:.4g} (entries over sqrt(K_ii K_jj), what is minimised)")
    for m, t in zip(arm.modules, res.module_tensions_N, strict=True):
        print(f"  {m.name}: tensions {', '.join(f'{v:.5g}' for v in t)} N")
    print("point stiffness reached [N/m]:")
    for row in res.point_stiffness_N_per_m:
        print("  [" + ", ".join(f"{v:11.5g}" for v in row) + "]")
    print("binding: " + (", ".join(res.binding) or "none"))
    return EXIT_OK


def _vary(text: str, dof: int) -> tuple[int, np.ndarray]:
    allowed = f"I:A:B:STEP with I in 1..{dof}, A <= B, STEP > 0, at most 200 poses"
    (i,), values = parse_range(text, "--vary", "deg", allowed, 200, lead=1)
    if i != int(i) or not 1 <= i <= dof:
        raise InputError("--vary", text, allowed, unit="deg")
    return int(i) - 1, values


def _map_row(arm, q, w, mode, row) -> tuple[dict, np.ndarray]:
    """The pose's row (point and translational eigenvalues, the point stiffness, the tool point [mm]) and
    the joint centres and tool point (k, 3) [mm]."""
    from ..analysis.arm import arm_stiffness, kinematics
    from ..errors import AnalysisError

    p, _, _, origins, owner = kinematics(arm, q)
    chain = 1e3 * np.vstack([origins[np.unique(owner, return_index=True)[1]], p])
    row["tool_point_mm"] = [float(v) for v in 1e3 * p]
    try:  # a pose outside a module's range is a blank row of the map, not bad input
        res = arm_stiffness(arm, q, w, tension_mode=mode)
        row.update(point_eigenvalues_N_per_m=list(res.point_eigenvalues_N_per_m),
                   translational_eigenvalues_N_per_m=list(res.translational_eigenvalues_N_per_m),
                   point_stiffness_N_per_m=[list(r) for r in res.point_stiffness_N_per_m])
    except (AnalysisError, InputError) as exc:
        row.update(point_eigenvalues_N_per_m=[float("nan")] * 3,
                   translational_eigenvalues_N_per_m=[float("nan")] * 3, message=str(exc))
    return row, chain


def _map(args) -> int:
    import itertools

    from ..analysis.arm import load_arm
    from ..report.maps import arm_map_output, write_arm_map

    arm = load_arm(args.arm, field="ARM.toml")
    q0 = _joints(arm, args.joints_deg)
    if len(args.vary) > 2:
        raise InputError("--vary", args.vary, "one or two joint coordinates")
    axes = [_vary(v, arm.dof) for v in args.vary]
    w = parse_numbers(args.wrench, "--wrench", "N, N m")
    if args.out:
        arm_map_output(args.out).check()  # before any work
    rows, chains = [], []
    for values in itertools.product(*(a for _, a in axes)):
        q = q0.copy()
        for (i, _), v in zip(axes, values, strict=True):
            q[i] = np.radians(v)
        row = {f"q{i + 1}_deg": float(v) for (i, _), v in zip(axes, values, strict=True)}
        row, chain = _map_row(arm, q, w, args.tensions, row)
        rows.append(row)
        chains.append(chain)
    if args.out:
        varied = list(dict.fromkeys(f"q{i + 1}_deg" for i, _ in axes))
        write_arm_map(args.out, f"{arm.name}: tool point stiffness (tensions: {args.tensions}, wrench "
                      f"{', '.join(f'{v:g}' for v in w)})", rows, varied, np.array(chains))
    if args.json:
        print_json({"arm": arm.name, "wrench": w, "tensions": args.tensions, "poses": rows})
        return EXIT_OK
    print(f"{arm.name}: tool point stiffness eigenvalues [N/m], tool free to turn "
          f"(tensions: {args.tensions})")
    for row in rows:
        where = ", ".join(f"{k[:-4]} = {v:g} deg" for k, v in row.items() if k.endswith("_deg"))
        e = row["point_eigenvalues_N_per_m"]
        print(f"  {where}: " + (", ".join(f"{v:.5g}" for v in e) if np.all(np.isfinite(e))
                                else f"none ({row.get('message', '')[:80]})"))
    if args.out:
        print(f"written: {args.out}/arm_map.csv, arm_map.pdf")
    return EXIT_OK
