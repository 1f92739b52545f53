"""Sweep throughput: designs characterised per second, CPU beside wall (prints figures; not a test).

    python benchmarks/bench_sweep.py [--designs 1024] [--elements-per-side N] [--width-model none]
                                     [--workers 1,2] [--dask-local N] [--no-cli] [--pdf]

A Sobol sample over mid-side thickness, half-angle and corner thickness ratio of the reference design, every
design characterised at the paper's nine loads at the spec's default accuracy (no mesh given: the part model,
Richardson 32/64, as ``vsu characterise``; ``--elements-per-side`` pins a mesh), metrics and Pareto objectives
as ``vsu sweep`` does. Per executor (1: in this process; N: N local processes; a local Dask cluster when
asked): the pool's start (open and a first warm-up chunk, in which each worker loads the compiled kernels),
then ``run_sweep`` (no files): wall, CPU of this process and of its workers (``/proc``), designs/s, CPU ms
per design. In process also ``characterise`` alone on the same designs: the difference is the sweep's own
Python (design from the spec, metrics, rows, chunks). Then ``vsu sweep SPEC -j W --no-pdf -q`` as a fresh
process, end to end (interpreter start, imports, pool start, the files): wall and CPU (its own and its
workers', ``RUSAGE_CHILDREN``). The load average is printed before and after each figure: on a shared
machine quote CPU time beside wall.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.studies.executor import open_executor
from vsu.analysis.studies.parameters import apply_parameters
from vsu.analysis.studies.sweep import run_sweep, sample_values, sweep_spec_from_dict

PARAMETERS = {"thickness_mm": [0.33, 0.42], "half_angle_deg": [25.0, 31.0],
              "corner_thickness_ratio": [1.0, 1.5]}


def _load() -> str:
    return f"{os.getloadavg()[0]:.1f}"


def _workers_cpu(info) -> float:
    """CPU seconds of the pool's worker processes so far (Linux /proc; 0 for serial and Dask)."""
    tick = os.sysconf("SC_CLK_TCK")
    total = 0.0
    for p in (getattr(info.executor, "_processes", None) or {}).values():  # the stdlib has no public list
        try:
            fields = Path(f"/proc/{p.pid}/stat").read_text().rsplit(")", 1)[1].split()
            total += (int(fields[11]) + int(fields[12])) / tick
        except (OSError, IndexError, ValueError):
            pass
    return total


def _spec_dict(args, count: int, seed: int = 1) -> dict:
    d = {"sample": "sobol", "count": count, "seed": seed, "parameters": PARAMETERS}
    if args.elements_per_side is not None:
        d["elements_per_side"] = args.elements_per_side
    if args.width_model is not None:
        d["width_model"] = args.width_model
    return d


def _executor_row(args, spec, kw) -> None:
    workers = kw.get("workers") or kw.get("dask_local") or 1
    warm = sweep_spec_from_dict(_spec_dict(args, 4 * workers, 7))
    t0, c0 = time.perf_counter(), time.process_time()
    with open_executor(**kw) as info:
        run_sweep(warm, info)  # every worker loads the compiled kernels and warms its caches
        start_wall, start_cpu = time.perf_counter() - t0, time.process_time() - c0 + _workers_cpu(info)
        load0 = _load()
        w0, t0, c0 = _workers_cpu(info), time.perf_counter(), time.process_time()
        run = run_sweep(spec, info)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0 + _workers_cpu(info) - w0
    n = len(run.points)
    cpu_text = f"{1e3 * cpu / n:9.2f}" if info.kind != "dask" else f"{'?':>9}"
    print(f"{info.description:>30} {start_wall:6.2f} s {start_cpu:6.2f} s {n / wall:9.1f} "
          f"{cpu_text} {1e3 * wall / n:9.2f}   {load0}-{_load()}")


def _characterise_alone(spec) -> None:
    values = sample_values(spec)
    designs = [apply_parameters(spec.base, spec.keys, tuple(float(x) for x in v)) for v in values]
    kw = {"width_model": spec.model_name, "extrapolate": spec.extrapolate}
    characterise(designs[0], spec.loads_N, spec.elements_per_side, **kw)
    load0 = _load()
    t0, c0 = time.perf_counter(), time.process_time()
    for d in designs:
        try:
            characterise(d, spec.loads_N, spec.elements_per_side, **kw)
        except Exception:  # noqa: BLE001, S110 - a design the sweep reports as failed; timed all the same
            pass
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    n = len(designs)
    print(f"{'characterise alone, in process':>30} {'':>8} {'':>8} {n / wall:9.1f} {1e3 * cpu / n:9.2f} "
          f"{1e3 * wall / n:9.2f}   {load0}-{_load()}")


def _end_to_end(args, workers: int) -> None:
    tmp = Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    try:
        lines = ['sample = "sobol"', f"count = {args.designs}", "seed = 1"]
        if args.elements_per_side is not None:
            lines.append(f"elements_per_side = {args.elements_per_side}")
        if args.width_model is not None:
            lines.append(f'width_model = "{args.width_model}"')
        lines += ["[parameters]", *(f"{k} = {v}" for k, v in PARAMETERS.items())]
        (tmp / "bench.toml").write_text("\n".join(lines) + "\n")
        cmd = [sys.executable, "-m", "vsu", "sweep", str(tmp / "bench.toml"), "-j", str(workers), "--out",
               str(tmp / "out"), "-q", *([] if args.pdf else ["--no-pdf"])]
        load0 = _load()
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True)
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime
        what = f"vsu sweep -j {workers}{'' if args.pdf else ' --no-pdf'}"
        print(f"{what:>30} {'':>8} {'':>8} {args.designs / wall:9.1f} {1e3 * cpu / args.designs:9.2f} "
              f"{1e3 * wall / args.designs:9.2f}   {load0}-{_load()}   ({wall:.2f} s wall, {cpu:.2f} s CPU)")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=1024)
    ap.add_argument("--elements-per-side", type=int, default=None, help="default: the default accuracy")
    ap.add_argument("--width-model", default=None, choices=("none", "plate-strip"))
    ap.add_argument("--workers", default="1,2", help="comma-separated local process counts (1: in process)")
    ap.add_argument("--dask-local", type=int, default=None)
    ap.add_argument("--no-cli", action="store_true", help="without the end-to-end vsu sweep runs")
    ap.add_argument("--pdf", action="store_true", help="vsu sweep with its PDF")
    args = ap.parse_args()
    spec = sweep_spec_from_dict(_spec_dict(args, args.designs))
    mesh = f"{args.elements_per_side} elements per side" if args.elements_per_side else "the default accuracy"
    print(f"{args.designs} Sobol designs at {mesh}, width model {spec.model_name}, paper loads; "
          f"{os.cpu_count()} cores")
    print(f"{'executor':>30} {'start':>8} {'st. CPU':>8} {'designs/s':>9} {'CPU ms/d':>9} {'wall ms/d':>9}"
          "   load")
    workers = [int(w) for w in args.workers.split(",")]
    for w in workers:
        _executor_row(args, spec, {"workers": w})
        if w == 1:
            _characterise_alone(spec)
    if args.dask_local:
        _executor_row(args, spec, {"dask_local": args.dask_local})
    if not args.no_cli:
        for w in workers:
            _end_to_end(args, w)


if __name__ == "__main__":
    main()
