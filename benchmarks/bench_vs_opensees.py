"""Our solver and ``vsu.characterise`` against OpenSeesPy on the same quarter model (prints a table).

    pip install -e ".[bench]"        # OpenSeesPy; on Debian it needs libblas3 and liblapack3
    python benchmarks/bench_vs_opensees.py [--sizes 64,256,1024,4096] [--repeat N]

The task: the tangent stiffness k_v = dt/d(delta) at the nine paper loads 100..900 N of the reference design,
from 0 in 100 N steps, on the quarter model ``vsu.design.mesh.build_mesh(design, n)`` (n elements per side).

* ours, solver: ``fem.solvers.solve_load_control`` on that model, k from the tangent condensed on u_A.
* ours, characterise: the public ``vsu.characterise(design, loads_N=100..900, elements_per_side=n)`` with
  everything it returns (it also traces a 61-point dense curve, checks collisions and stability as events
  at every level and takes volume and mass from the profile): not the same amount of work, reported
  beside the peer all the same.
* the peer, OpenSeesPy at the best settings found for this task: the same nodes, supports, EA and EI,
  ``elasticBeamColumn`` with the ``Corotational`` transformation, ``BandGeneral`` with ``RCM``, Newton with
  ``NormDispIncr`` 1e-10 (absolute, i.e. about our utol 1e-7 times |u|) and 25 iterations (as ours), one
  load step per level; k by a
  small load perturbation dt = 1e-3 N solved with the ``Linear`` algorithm (one solve with the converged
  tangent: as exact as a condensation, and cheaper than a Newton perturbation step or a forward-and-back
  pair), the next level continuing from there. Measured alternatives for the peer (64 elements, this
  machine): BandSPD, ProfileSPD, UmfPack, SparseSYM and FullGeneral are slower; EnergyIncr is a little
  faster but its k differs by 4e-5; KrylovNewton fails at 100 N; a Newton perturbation step leaves a
  2.8e-6 truncation error in k; the Plain numberer is as fast as RCM within the noise.
  Where a 100 N step fails to converge (1024 elements and more) that is reported, and the peer is timed
  again with the failing step halved until it converges (as our solver does by itself), so that it has a
  result to compare.

Ours and the peer alternate in one process and the table gives medians (this 2-core machine is shared and
noisy); the k columns are the largest relative difference over the nine loads on the same mesh. The CPU
column is the peer's and our solver's CPU time (``time.process_time``, medians) where the load is high.

Equal accuracy (the last lines): the mesh-converged plane-strain k is our solver's Richardson extrapolation
from the two largest sizes up to :data:`ROUND_OFF_SIZE`; the peer's error against it at each size, and the
time of the smallest peer mesh within 0.01 % at every load, against the default
``vsu.characterise(design)`` (the part model, converged by Richardson extrapolation, with its own per-load
discretisation error estimate).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import platform
import statistics
import sys
import time

# single-threaded BLAS for both programs, as vsu itself sets it (vsu/__init__.py) but before this script's
# own numpy import: OpenBLAS's threads otherwise spin beside the solvers and count in their CPU time
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import numpy as np  # noqa: E402

import vsu  # noqa: E402
from fem.solvers import solve_load_control  # noqa: E402
from vsu.design.mesh import build_mesh  # noqa: E402

LOADS = np.arange(100.0, 1000.0, 100.0)
#: above this many elements per side the condensed k of either solver carries round-off of 1e-5..1e-4
#: (measured: successive doublings of our mesh change k by 4x less each up to 1024, then 2e-5 and 2e-4):
#: the mesh-converged k is extrapolated from the two largest sizes up to it
ROUND_OFF_SIZE = 1024


class PeerFailed(RuntimeError):
    pass


@contextlib.contextmanager
def _quiet_stderr():
    """OpenSees writes its warnings to the C stderr: silence them while the peer runs."""
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 2)
    try:
        yield
    finally:
        os.dup2(saved, 2)
        os.close(devnull)
        os.close(saved)


def peer(mesh, loads=LOADS, *, dt=1e-3, substeps=False):
    """k at ``loads`` by OpenSeesPy (see the module docstring); returns (k, number of failed 100 N steps)."""
    import openseespy.opensees as ops

    m = mesh.model
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for i, (x, y) in enumerate(m.nodes):
        ops.node(i + 1, float(x), float(y))
    for i, s in enumerate(m.supports):
        if s.any():
            ops.fix(i + 1, *[int(v) for v in s])
    ops.geomTransf("Corotational", 1)
    for e, (a, b) in enumerate(m.elements):
        ops.element("elasticBeamColumn", e + 1, int(a) + 1, int(b) + 1, float(m.EA[e]), 1.0, float(m.EI[e]),
                    1)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    for i, f in enumerate(m.loads):
        if f.any():
            ops.load(i + 1, *[float(v) for v in f])
    ops.system("BandGeneral")
    ops.numberer("RCM")
    ops.constraints("Plain")
    ops.test("NormDispIncr", 1e-10, 25)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", float(loads[0]))
    ops.analysis("Static")
    node_a = mesh.node_A + 1
    ks, failed, lam = [], 0, 0.0
    for t in loads:
        step, reached = t - lam, lam
        while reached < t - 1e-12:
            step = min(step, t - reached)
            ops.integrator("LoadControl", float(step))
            if ops.analyze(1) == 0:
                reached += step
                continue
            failed += 1
            if not substeps or step < 1e-3 * (t - lam):
                raise PeerFailed(f"no convergence towards {t:g} N")
            step /= 2.0
        d0 = -2.0 * ops.nodeDisp(node_a, 1)
        ops.integrator("LoadControl", dt)
        ops.algorithm("Linear")
        ops.analyze(1)
        ops.algorithm("Newton")
        ks.append(dt / (-2.0 * ops.nodeDisp(node_a, 1) - d0))
        lam = t + dt
    return np.array(ks), failed


def ours_solver(mesh):
    r = solve_load_control(mesh.model, LOADS, condense_dofs=mesh.condense_dofs)
    return np.array([mesh.stiffness(c) for c in r.condensed]), int(r.iterations.sum())


def ours_characterise(design, n):
    return vsu.characterise(design, loads_N=LOADS, elements_per_side=n).stiffness_N_per_m


def _time(fn):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - t0, out, time.process_time() - c0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="64,256,1024,4096")
    ap.add_argument("--repeat", type=int, default=0,
                    help="rounds per size (default: 15 up to 128 elements per side, then fewer)")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    design = vsu.load_design("reference")
    from importlib.metadata import version

    print(f"{platform.machine()}, {os.cpu_count()} cores; python {platform.python_version()}, numpy "
          f"{np.__version__}, numba {version('numba')}, openseespy {version('openseespy')}")
    print("reference design, quarter model, k_v at 100..900 N from 0 in 100 N steps; medians of alternating "
          "runs")
    rows, peers, solved = [], {}, {}
    # the default characterisation is timed first: right after the 4096-element runs the same call took
    # 25 ms instead of 14.7 (measured 2026-12-22, the heap those runs leave), which is not its cost
    default = _time_default(design, args.repeat or 9) if len(sizes) >= 2 else None
    for n in sizes:
        mesh = build_mesh(design, n)
        reps = args.repeat or (15 if n <= 128 else 9 if n <= 1024 else 3)
        note = ""
        with _quiet_stderr():  # warm-up (compiles or loads our kernels' cache; imports OpenSees)
            k_ours, corrections = ours_solver(mesh)
            ours_characterise(design, n)
            try:
                k_peer, _ = peer(mesh)
                substeps = False
            except PeerFailed as exc:
                note = f"peer: 100 N steps fail ({exc}); timed with failing steps halved"
                substeps = True
                k_peer, _ = peer(mesh, substeps=True)
        t_solver, t_char, t_peer, c_solver, c_peer = [], [], [], [], []
        for _ in range(reps):
            dt, (k_ours, corrections), c = _time(lambda: ours_solver(mesh))  # noqa: B023
            t_solver.append(dt)
            c_solver.append(c)
            with _quiet_stderr():
                dt, (k_peer, failed), c = _time(lambda: peer(mesh, substeps=substeps))  # noqa: B023
            t_peer.append(dt)
            c_peer.append(c)
            dt, k_char, _ = _time(lambda: ours_characterise(design, n))  # noqa: B023
            t_char.append(dt)
        if substeps:
            note += f" ({failed} failed attempts per solve)"
        med = {k: statistics.median(v) * 1e3 for k, v in (("s", t_solver), ("c", t_char), ("p", t_peer))}
        dk = float(np.abs(k_ours / k_peer - 1).max())
        dkc = float(np.abs(k_char / k_peer - 1).max())
        cpu = (statistics.median(c_solver) * 1e3, statistics.median(c_peer) * 1e3)
        rows.append((n, med["s"], med["p"], med["c"], dk, dkc, corrections, note, *cpu))
        peers[n] = (k_peer, med["p"], cpu[1])
        solved[n] = k_ours
        print(f"  {n:5d} elements per side: solver {med['s']:8.2f} ms, peer {med['p']:8.2f} ms "
              f"(x{med['p'] / med['s']:5.1f}; CPU {cpu[0]:.2f} / {cpu[1]:.2f} ms, x{cpu[1] / cpu[0]:5.1f}), "
              f"characterise {med['c']:8.2f} ms (x{med['p'] / med['c']:5.2f}); max |dk/k| {dk:.1e}; {note}; "
              f"load {os.getloadavg()[0]:.2f}", flush=True)
    print()
    print(f"{'n/side':>6} {'solver ms':>10} {'peer ms':>9} {'peer/solver':>11} {'CPU: solver':>11} "
          f"{'peer':>8} {'ratio':>6} {'charact. ms':>11} {'peer/char.':>10} {'|dk/k| solver':>13} "
          f"{'|dk/k| char.':>12} {'corr/level':>10}")
    for n, s, p, c, dk, dkc, corr, note, cs, cp in rows:
        print(f"{n:6d} {s:10.2f} {p:9.2f} {p / s:11.1f} {cs:11.2f} {cp:8.2f} {cp / cs:6.1f} {c:11.2f} "
              f"{p / c:10.2f} {dk:13.1e} {dkc:12.1e} {corr / len(LOADS):10.2f}{'  *' if note else ''}")
    if any(r[7] for r in rows):  # the note (the two CPU columns follow it)
        print("* the peer's 100 N steps fail to converge at this size; its time is with the failing steps "
              "halved")
    ls = [r[0] for r in rows if r[0] >= 256] or [r[0] for r in rows if r[0] >= 64]
    if len(ls) >= 2:
        t, tc = {r[0]: r[1] for r in rows}, {r[0]: r[-2] for r in rows}
        print(f"solver: log-log slope of time vs elements from {ls[0]} to {ls[-1]}: "
              f"{np.log(t[ls[-1]] / t[ls[0]]) / np.log(ls[-1] / ls[0]):.2f} (wall), "
              f"{np.log(tc[ls[-1]] / tc[ls[0]]) / np.log(ls[-1] / ls[0]):.2f} (CPU)")
    if len(sizes) >= 2:
        _equal_accuracy(sizes, peers, solved, default)


def _time_default(design, reps):
    """Median wall and CPU [ms] of the default ``vsu.characterise(design)`` (after a warm-up call), its
    width model and its largest own error estimate in k."""
    vsu.characterise(design)  # warm up
    wall, cpu, est = [], [], 0.0
    for _ in range(reps):
        dt, r, c = _time(lambda: vsu.characterise(design))
        wall.append(dt)
        cpu.append(c)
    ext = getattr(r, "extrapolation", None)
    if ext is not None:
        est = float(np.max(np.abs(np.asarray(ext.stiffness_error_N_per_m) / r.stiffness_N_per_m)))
    return statistics.median(wall) * 1e3, statistics.median(cpu) * 1e3, r.width_model, est


def _equal_accuracy(sizes, peers, solved, default):
    """The default characterisation against the cheapest peer mesh within 0.01 % of mesh-converged k."""
    usable = [n for n in sorted(sizes) if n <= ROUND_OFF_SIZE]
    coarse, fine = (usable or sorted(sizes))[-2:]
    converged = solved[fine] + (solved[fine] - solved[coarse]) / ((fine / coarse) ** 2 - 1)  # order 2
    print(f"mesh-converged plane-strain k: Richardson from our solver at {coarse} and {fine} elements "
          f"per side")
    within = None
    for n in sorted(sizes):
        err = float(np.abs(peers[n][0] / converged - 1).max())
        print(f"  peer at {n:5d} elements per side: max |k / k_converged - 1| {100 * err:.4f} %")
        if within is None and err <= 1e-4:
            within = n
    w, c, model, est = default
    print(f"default vsu.characterise (part model {model}, converged; timed before the sizes): {w:.2f} ms "
          f"wall, {c:.2f} ms CPU; its own discretisation error estimate max {100 * est:.4f} % in k")
    if within is None:
        print("no peer mesh of these sizes is within 0.01 % of mesh-converged k")
        return
    _, pw, pc = peers[within]
    print(f"equal accuracy: peer at {within} elements per side (within 0.01 %) {pw:.2f} ms wall, {pc:.2f} ms "
          f"CPU: x{pw / w:.1f} wall, x{pc / c:.1f} CPU; load {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
