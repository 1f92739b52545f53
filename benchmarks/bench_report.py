"""``vsu report`` end to end and where its time goes (prints figures; not a test).

    python benchmarks/bench_report.py [--runs 5] [--no-phases]

Runs ``vsu report --out DIR -q`` (the README's main command, on the built-in data) ``--runs`` times as a
fresh process: wall and CPU (its own and its drawing processes', ``RUSAGE_CHILDREN``), with the load
average before each run. Then, unless ``--no-phases``, one report in this process with the steps it
announces timed (wall and this process's CPU at each progress line: the imports, the study, the part, the
arm section, the tables, the PDF), and the CPU of the drawing processes. The numba cache should be warm
(run ``vsu report`` once first); on a shared machine quote CPU beside wall.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def _load() -> str:
    return "load " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def end_to_end(runs: int) -> None:
    vsu = os.path.join(os.path.dirname(sys.executable), "vsu")
    walls, cpus = [], []
    with tempfile.TemporaryDirectory() as out:
        for i in range(runs):
            load = _load()
            c0, t0 = _children_cpu(), time.perf_counter()
            subprocess.run([vsu, "report", "--out", out, "-q"], check=True)
            walls.append(time.perf_counter() - t0)
            cpus.append(_children_cpu() - c0)
            print(f"run {i + 1}: {walls[-1]:.2f} s wall, {cpus[-1]:.2f} s CPU ({load})", flush=True)
    print(f"vsu report, {runs} runs: {min(walls):.2f}-{max(walls):.2f} s wall (median "
          f"{statistics.median(walls):.2f}), {min(cpus):.2f}-{max(cpus):.2f} s CPU; {_load()}")


def phases() -> None:
    t0, c0 = time.perf_counter(), time.process_time()
    marks = []

    def mark(line: str) -> None:
        marks.append((time.perf_counter() - t0, time.process_time() - c0, line))

    from vsu.report.writer import build_report  # the imports a report needs (matplotlib: in the children)

    mark("imports")
    children = _children_cpu()
    with tempfile.TemporaryDirectory() as out:
        build_report(out_dir=out, progress=mark)
    mark("done")
    print(f"one report in this process ({_load()}): wall and this process's CPU at each step")
    previous = (0.0, 0.0)
    for wall, cpu, line in marks:
        print(f"  {wall:6.2f} s wall {cpu:6.2f} s CPU (+{cpu - previous[1]:.2f})  {line}")
        previous = (wall, cpu)
    print(f"  the drawing processes: {_children_cpu() - children:.2f} s CPU")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--no-phases", action="store_true")
    args = p.parse_args()
    end_to_end(args.runs)
    if not args.no_phases:
        phases()


if __name__ == "__main__":
    main()
