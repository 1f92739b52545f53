"""Running a continuum deck (:mod:`vsu.design.continuum_deck`) through CalculiX: the AC elongation at every
step, the tangent stiffness k_v = dt/d(delta) at the requested loads by central differences, and the peak
stresses from the ``.frd``.

k is the derivative of the sixth-degree polynomial through the deck's seven stencil points of each load
(:func:`vsu.design.rhombus.continuum_deck.load_schedule`: the grid points nearest it, 0 N included, where
delta = 0): on the beam model's curve within 0.0062 % of the exact tangent at 50 N steps, 0.0001 % at 25 N,
at every load from 100 to 900 N (``tests/test_continuum_stencil.py``; the five-point central difference
of before, t +- s, t +- 2 s with s = min(step, t / 2), was +0.05..+0.12 % at 100 N).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ...design.rhombus.continuum_deck import ContinuumDeck, LoadSchedule
from ...design.rhombus.continuum_mesh import Mesh2D, Mesh3D
from ...errors import AnalysisError
from .ccx import parse_ccx_dat, run_ccx_job
from .stress import NOTCH_REACH_SHARP_M, peak_stresses, read_frd

__all__ = ["ContinuumRun", "run_continuum", "central_stiffness", "DEFAULT_TIMEOUT_S"]

log = logging.getLogger(__name__)

#: wall-clock limit of one ccx run [s] (the fine 3D mesh takes some 10 minutes here)
DEFAULT_TIMEOUT_S = 1800.0


@dataclass(frozen=True, eq=False)
class ContinuumRun:
    """What a continuum run gives.

    Attributes
    ----------
    deck : ContinuumDeck
    steps_N : ndarray, shape (m,)
        Pull at the end of each step [N].
    step_elongation_m : ndarray, shape (m,)
        AC elongation at those loads [m].
    loads_N : ndarray, shape (n,)
        The requested loads [N].
    elongation_m, stiffness_N_per_m : ndarray, shape (n,)
        delta [m] and k_v [N/m] at the requested loads.
    peaks : dict or None
        ``"A"``, ``"B"``, ``"mid"`` -> (sigma_1 max, sigma_3 min, von Mises max) at the requested loads [Pa]
        (:func:`~vsu.analysis.continuum.stress.peak_stresses`); None without stresses.
    notch_roots_m : ndarray, shape (2, 2)
        The notch roots at A and B [m].
    mid_side_s : float
        Position of the mid-side section along the side over its length [-].
    seconds : float
        ccx's wall-clock time [s].
    """

    deck: ContinuumDeck
    steps_N: np.ndarray
    step_elongation_m: np.ndarray
    loads_N: np.ndarray
    elongation_m: np.ndarray
    stiffness_N_per_m: np.ndarray
    peaks: dict | None
    notch_roots_m: np.ndarray
    mid_side_s: float
    seconds: float


def central_stiffness(schedule: LoadSchedule, step_elongation_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(delta, k_v) at the schedule's loads from the elongation at every step end, shapes (n,) [m], [N/m]:
    k_v = 1 / (the stencil's weights . delta at its points)."""
    steps = np.r_[0.0, schedule.steps_N]
    d = np.r_[0.0, np.asarray(step_elongation_m, dtype=float)]
    delta, k = [], []
    for t, pts, w in zip(schedule.loads_N, schedule.stencils_N, schedule.weights_per_N, strict=True):
        at = [int(np.argmin(np.abs(steps - x))) for x in pts]
        delta.append(d[int(np.argmin(np.abs(steps - t)))])
        k.append(1.0 / float(np.dot(w, d[at])))
    return np.array(delta), np.array(k)


def _stress_geometry(mesh: Mesh2D | Mesh3D) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """(in-plane coordinates of every node, inner-boundary rows, notch roots (2, 2), mid-side rows, s)."""
    base = mesh.base
    L = base.profile.side_length_m
    i_mid = int(np.argmin(np.abs(base.tau_outer - 0.5 * L)))
    i_mid -= i_mid % 2  # a column of element corners
    roots = base.nodes[[base.grid[0, 0], base.grid[-1, 0]]]
    if isinstance(mesh, Mesh2D):
        col = base.grid[i_mid]
        return base.nodes, mesh.inner_edge, roots, col[col >= 0], float(base.tau_outer[i_mid] / L)
    col = mesh.layers[:, i_mid, :]
    return mesh.nodes[:, :2], mesh.inner_edge, roots, col[col >= 0], float(base.tau_outer[i_mid] / L)


def run_continuum(deck: ContinuumDeck, timeout_s: float = DEFAULT_TIMEOUT_S, threads: int = 1,
                  executable: str = "ccx", workdir=None, progress=None) -> ContinuumRun:
    """Run ccx on ``deck`` (in a temporary folder, or in ``workdir``, which keeps the deck and ccx's files)
    and read the elongation, k and the stresses; ``progress(completed, total)`` load steps while ccx runs.

    Raises
    ------
    AnalysisError
        ccx is missing, failed, timed out, or did not reach the last load (the message says what it reached
        and ends with ccx's last output lines).
    """
    schedule = deck.schedule
    stress = "*EL FILE" in deck.text

    job = run_ccx_job(deck.text, workdir, executable=executable, timeout_s=timeout_s, threads=threads,
                      read_frd=read_frd if stress else None,
                      progress=None if progress is None else lambda n: progress(n, len(schedule.steps_N)))
    n = len(schedule.steps_N)
    d = parse_ccx_dat(job.dat_text, deck.ref_node, 0, n, "quarter")
    if len(d) < n or job.error:
        reached = f"up to {schedule.steps_N[len(d) - 1]:g} N" if len(d) else "no load step"
        tail = job.log_tail.replace("\n", " | ")
        raise AnalysisError(f"ccx ({deck.model} continuum, {deck.mesh_name} mesh) completed {reached} of "
                            f"{schedule.steps_N[-1]:g} N (exit status {job.returncode}); last output: {tail}")
    delta, k = central_stiffness(schedule, d)
    xy, inner, roots, mid_rows, mid_s = _stress_geometry(deck.mesh)
    peaks = None
    if stress:
        if not job.frd:
            raise AnalysisError(f"ccx ({deck.model} continuum) wrote no stresses (.frd)")
        r = deck.mesh.base.profile.fillet_radius_m
        reach = 3.0 * r if r > 0 else NOTCH_REACH_SHARP_M
        times = [schedule.index(t) + 1.0 for t in schedule.loads_N]  # step k ends at total time k
        peaks = peak_stresses(job.frd, xy, inner, roots, mid_rows, times, reach)
    log.info("%s continuum of %s: %d %s, %d steps, %.1f s", deck.model, deck.mesh_name, deck.n_elements,
             deck.element, n, job.seconds)
    return ContinuumRun(deck, np.array(schedule.steps_N), d, np.array(schedule.loads_N), delta, k, peaks,
                        roots, mid_s, job.seconds)
