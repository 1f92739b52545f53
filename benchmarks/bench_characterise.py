"""Time of the public ``vsu.characterise`` (everything it returns) on the reference design (prints figures;
not a test).

    python benchmarks/bench_characterise.py [--repeat N] [--extrapolate] [--width-model none|plate-strip]
                                            [--sizes default,16,32,64,128,1024] [--new-geometry]

Median and fastest wall time per call at each size (``default``: no ``elements_per_side``, the default
characterisation: converged by Richardson extrapolation; a number: that many elements per side, one mesh;
the fastest is the better figure on a shared machine), the solver's own share (``result.solver["seconds"]``,
median), the solved load levels and Newton corrections, and the CPU time per call (``time.process_time``,
fastest: less noisy than the wall time on a shared machine); the width model's share
(``result.width.seconds``). ``--new-geometry``: each call characterises another design (the thickness
moved by 0.1 um a call), as a sweep, a calibration or a report does, so that nothing of the last call's
set-up is reused.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import vsu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--extrapolate", action="store_true", help="Richardson mode (N/2 and N elements)")
    ap.add_argument("--sizes", default="default,16,32,64,128,1024")
    ap.add_argument("--new-geometry", action="store_true", help="another design at every call")
    ap.add_argument("--width-model", default=None, choices=("none", "plate-strip"),
                    help="default the design's key (plate-strip)")
    args = ap.parse_args()
    design = vsu.load_design("reference")
    if args.width_model:
        design = design.with_changes(width_model=args.width_model)
    kw = {"extrapolate": True} if args.extrapolate else {}
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}; width model {design.width_model}")
    print(f"vsu.characterise(reference, paper loads{', extrapolate=True' if kw else ''}); median of "
          f"{args.repeat} runs{'; a new geometry each call' if args.new_geometry else ''}")
    print(f"{'elements':>9} {'ms/call':>9} {'fastest':>8} {'solver ms':>10} {'levels':>7} "
          f"{'corrections':>12} {'k_v(900 N) N/m':>16} {'CPU ms':>7} {'width ms':>9}")
    calls = 0
    for size in args.sizes.split(","):
        n = None if size == "default" else int(size)
        vsu.characterise(design, elements_per_side=n, **kw)  # warm up (caches, compiled kernels)
        times, solver, cpu, width = [], [], [], []
        for _ in range(max(3, args.repeat if (n or 64) <= 128 else args.repeat // 3)):
            calls += 1
            d = design.with_changes(thickness_mm=design.geometry.thickness_m * 1e3 + 1e-4 * calls) \
                if args.new_geometry else design
            t0, c0 = time.perf_counter(), time.process_time()
            r = vsu.characterise(d, elements_per_side=n, **kw)
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            solver.append(r.solver["seconds"])
            width.append(r.width.seconds if r.width is not None else 0.0)
        print(f"{size:>9} {1e3 * statistics.median(times):9.2f} {1e3 * min(times):8.2f} "
              f"{1e3 * statistics.median(solver):10.2f} "
              f"{r.solver['levels']:7d} {r.solver['iterations']:12d} {r.stiffness_N_per_m[-1]:16.1f} "
              f"{1e3 * min(cpu):7.2f} {1e3 * statistics.median(width):9.2f}")


if __name__ == "__main__":
    main()
