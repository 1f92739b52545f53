"""Newton-Raphson under load control, ``F = lambda F_ref``, with automatic step cutting.

The levels are followed in compiled code (:mod:`fem.solvers.load_kernels`: each increment the predictor,
the Newton loop and, at convergence, reactions, path tangent, the predictor's history point and the
condensed tangent, written straight into the arrays of the states; the step cutting; the compiled events).
Python sets up the arrays, takes the states, evaluates Python events and callbacks and builds the result.
:class:`FixedLoadCorrector` describes the same corrector for :func:`fem.solvers.newton.newton`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence

import numpy as np

from ..assembly import COROTATIONAL_MIN_ROTATION
from ..banded import CHOLESKY, factor_workspace
from ..errors import ConvergenceError, ModelError
from ..linalg import factor_error
from ..model import Model
from .events import EventFunction, EventMonitor
from .load_kernels import RUN_FAILED, RUN_SINGULAR, LoadedSystem, Points, Scratch, StepControl, run_levels
from .newton import FIXED_LOAD, newton
from .predictor import MAX_POINTS
from .result import STATUS_COMPLETED, STATUS_EVENT, SolveResult, State
from .system import System
from .tolerances import Tolerances

__all__ = ["FixedLoadCorrector", "solve_load_control", "FixedLoadSolver"]

log = logging.getLogger(__name__)


class FixedLoadCorrector:
    """Newton corrections at a fixed load factor, made corotational (:data:`~fem.solvers.newton.FIXED_LOAD`).

    Converged when ``||R|| <= rtol * scale`` and ``||du|| <= utol * max(||u_free||, ||du_step||)`` (or the
    residual is exactly zero).

    Parameters
    ----------
    system : System
    load_factor : float
    tolerances : Tolerances
    step_norm : float
        Norm of the increment's predictor [m, rad], the displacement scale of a small total.
    """

    kind = FIXED_LOAD

    def __init__(self, system: System, load_factor: float, tolerances: Tolerances, step_norm: float):
        self.load_factor = load_factor
        self.tol = tolerances
        self.step_norm = step_norm

    def parameters(self) -> tuple:
        return self.load_factor, 0.0, 0.0, self.step_norm, _NO_DU, self.tol.rtol, self.tol.utol

    def finish(self, dlam: float, du: np.ndarray) -> None:
        pass


_NO_DU = np.zeros(0)
_DEFAULT_TOLERANCES = Tolerances()


def solve_load_control(model: Model, load_factors: Sequence[float], *, tolerances: Tolerances | None = None,
                       max_increment: float | None = None, condense_dofs: Sequence[int] = (),
                       events: EventFunction | Sequence[EventFunction] | None = None,
                       callback: Callable[[State], None] | None = None) -> SolveResult:
    """Follow the equilibrium path under proportional loading ``F = lambda * F_ref``.

    Each increment is predicted by extrapolating the converged path in corotational variables (chord
    rotations and stretches, nodal rotations; :mod:`fem.solvers.predictor`) and corrected by
    :func:`fem.solvers.newton.newton`; an increment that fails is halved, one that converges lets the next
    grow by 1.5.

    Parameters
    ----------
    model : Model
        The frame; its ``loads`` (and ``prescribed`` values) are scaled by the load factor.
    load_factors : sequence of float
        Load levels at which converged states are wanted, in order (the path starts at 0).
    tolerances : Tolerances, optional
    max_increment : float, optional
        Largest load-factor increment in one step; levels further apart are subdivided.
    condense_dofs : sequence of int
        Global DOF indices (``3 * node + dof``) on which the tangent is condensed at every requested level.
    events : callable or sequence of callables, optional
        ``g(state) -> float``, evaluated at every converged requested level, in order; an event occurs where
        ``g <= 0`` (:mod:`fem.solvers.events`). At the first level where a terminal event (``g.terminal``,
        default ``True``) occurs the solve stops with status ``"event"``: that state is the last one kept.
        Non-terminal events are only recorded (``event_states``).
    callback : callable, optional
        ``callback(state)`` with every state kept, after its events (progress reporting).

    Returns
    -------
    SolveResult
        ``status`` ``"completed"`` (every level reached) or ``"event"``; ``iterations`` count corrections.

    Raises
    ------
    ConvergenceError
        When an increment cannot be converged even after ``max_cuts`` halvings; carries the last
        converged load level and state.
    ModelError
        Bad arguments, or the model is a mechanism.
    """
    tol = tolerances or _DEFAULT_TOLERANCES
    levels = np.array(load_factors, dtype=float).reshape(-1)  # a writable copy: numba types read-only apart
    if levels.size == 0 or not np.all(np.isfinite(levels)):
        raise ModelError("load_factors", "expected a non-empty sequence of finite load factors")
    if max_increment is not None and not (max_increment > 0):
        raise ModelError("max_increment", f"must be > 0, got {max_increment!r}")
    monitor = EventMonitor(events, model)
    system = System(model)
    run = _Run(system, levels, system.check_condense_dofs(condense_dofs), tol, monitor)
    max_inc = math.inf if max_increment is None else float(max_increment)
    ctl = StepControl(max_inc, tol.rtol, tol.utol, tol.max_iter, tol.max_cuts, COROTATIONAL_MIN_ROTATION)
    run.follow(ctl, callback)
    return run.result()


def _single_force(system: System, rows: np.ndarray) -> float:
    """The load's value when it is a single force at the one condensed equation (and nothing is
    prescribed): then the condensation is the path tangent's (see :func:`~.load_kernels.finish_point`);
    else 0."""
    if rows.size == 1 and not system.has_prescribed:
        nz = np.flatnonzero(system.F_ref_eq)
        if nz.size == 1 and nz[0] == rows[0]:
            return float(system.F_ref_eq[rows[0]])
    return 0.0


class _Run:
    """The arrays of one load-control solve and the states taken from them (:func:`solve_load_control`)."""

    def __init__(self, system: System, levels: np.ndarray, cdofs: tuple, tol: Tolerances,
                 monitor: EventMonitor):
        model, asm = system.model, system.asm
        self.system, self.levels, self.cdofs, self.tol, self.monitor = system, levels, cdofs, tol, monitor
        rows = asm.eq[list(cdofs)].astype(np.int64) if cdofs else np.zeros(0, dtype=np.int64)
        n, m, n_eq, bw = model.n_nodes, model.n_elements, asm.n_eq, asm.bandwidth
        self.n = n
        # scratch of the compiled step, reused by every increment
        nv = 2 * m + 3 * n
        self.scratch = Scratch(
            np.empty(3 * n), np.empty((n_eq, bw + 1)), np.empty(3 * n if system.has_prescribed else 0),
            np.empty(n_eq), *factor_workspace(n_eq, bw), np.empty(tol.max_iter + 1), np.empty(3 * n),
            np.empty(nv), np.empty(nv), np.empty(MAX_POINTS), np.empty((MAX_POINTS, nv)),
            np.empty((MAX_POINTS, nv)))
        self.sysv = LoadedSystem(system.F_ref, system.F_ref_eq, system.F_ref_norm, system.P_kernel, ~asm.free,
                                 rows, _single_force(system, rows))
        # the points: row 0 the start, row 1 + j level j, two rows for intermediate increments
        k, c = levels.size, len(cdofs)
        rows_n = k + 3
        self.pts = Points(np.empty((rows_n, 3 * n)), np.empty((rows_n, m, 2)), np.empty((rows_n, m)),
                          np.empty((rows_n, m)), np.empty((rows_n, m, 2)), np.empty((rows_n, m, 3)),
                          np.empty((rows_n, 3 * n)), np.empty((rows_n, c, c)))
        self.ev = monitor.compiled()
        self.hits = np.zeros((k, self.ev.kind.size), dtype=np.uint8)
        self.info = np.zeros((k, 6), dtype=np.int64)
        self.hbuf = np.empty(k * 4 * (tol.max_iter + 1))
        self.track = np.zeros(4, dtype=np.int64)  # the last converged increment (at first: the start)
        self.u_rows, self.r_rows = self.pts.u.reshape(rows_n, n, 3), self.pts.reac.reshape(rows_n, n, 3)
        self.states, self.hists = [], []
        self.fired = None
        self.last = None

    def state(self, row, lam_r, code_r, iterations, history) -> State:
        pts = self.pts
        return State._make(float(lam_r), self.u_rows[row], pts.x[row], pts.ul[row], pts.psi[row],
                           pts.thl[row], pts.q[row], self.r_rows[row], code_r == CHOLESKY, int(iterations),
                           tuple(history))

    def follow(self, ctl: StepControl, callback) -> None:
        """Every level in compiled runs (with only compiled events and no callback: one run; else one level
        a run), taking the states and checking the events after each."""
        k = self.levels.size
        chunk = 1 if (self.monitor.has_python or callback is not None) else k
        cur, lam, hpos, j, n_pts = 0, 0.0, 0, 0, 0
        while j < k and self.fired is None:
            done, cur, lam, n_pts, hpos, self.hbuf, outcome, n_fail, k_sing = run_levels(
                self.system.asm.arrays, self.sysv, self.scratch, self.pts, ctl, self.levels, j,
                min(k, j + chunk), cur, lam, n_pts, self.info, self.hbuf, hpos, self.track, self.ev,
                self.hits)
            if outcome == RUN_SINGULAR:
                cause = factor_error(int(self.track[3]), k_sing, 0.0, 0.0)
                raise ModelError("supports", "the model is a mechanism: the tangent stiffness at the "
                                 "undeformed state is singular (add supports)") from cause
            self._take(j, done, callback)
            if outcome == RUN_FAILED and self.fired is None:
                self._failed(done, n_fail, cur, lam)
            j = done

    def _take(self, j: int, done: int, callback) -> None:
        """The states of levels ``j:done``, their events and the callback, until a terminal event."""
        for jj in range(j, done):
            total_it, code, incs, n_cuts, h0, h1 = self.info[jj].tolist()
            if n_cuts:
                log.debug("load level %.6g: %d increments, %d of them halved", self.levels[jj], incs, n_cuts)
            history = tuple(self.hbuf[h0:h1].tolist())
            self.last = self.state(1 + jj, self.levels[jj], code, total_it, history)
            self.states.append(self.last)
            self.hists.append(history)
            if self.monitor.names:
                self.fired = self.monitor.check(self.last, self.hits[jj])
            if callback is not None:
                callback(self.last)
            if self.fired is not None:
                break

    def _failed(self, done: int, n_fail: int, cur: int, lam: float):
        res_hist = self.scratch.hist[:n_fail].tolist()
        last_it, last_h0, last_h1, last_code = (int(v) for v in self.track)
        last_state = self.state(cur, lam, last_code, last_it, self.hbuf[last_h0:last_h1].tolist())
        raise ConvergenceError(
            f"load control: no convergence towards load factor {self.levels[done]:.6g} after "
            f"{self.tol.max_cuts} step cuts (last residual {res_hist[-1]:.3g})", lam, last_state, res_hist)

    def result(self) -> SolveResult:
        states, levels, info, monitor, fired, last = (self.states, self.levels, self.info, self.monitor,
                                                      self.fired, self.last)
        k = len(states)
        increments, cuts = (int(v) for v in info[:k, 2:4].sum(axis=0))
        cond = None
        if self.cdofs and states:
            S = self.pts.cond[1:1 + k]
            cond = 1.0 / S if len(self.cdofs) == 1 else np.linalg.inv(S)
        if fired is None:
            status, message = STATUS_COMPLETED, f"converged at {k} load levels in {increments} increments"
        else:
            status = STATUS_EVENT
            message = f"{monitor.message(fired, last)}: stopped at load level {k} of {levels.size}"
        return SolveResult(status, message, tuple(states), levels[:k].copy(), info[:k, 0].copy(),
                           tuple(self.hists), increments, cuts, cond, self.cdofs,
                           **monitor.result_fields(fired, last),
                           _stacked=(self.pts.u[1:1 + k].reshape(k, self.n, 3), self.pts.q[1:1 + k]))


class FixedLoadSolver:
    """Equilibrium under given loads by Newton from a nearby converged state (warm starts on one mesh).

    For a sequence of solves of one frame under slightly different loads (a fixed point that updates the
    loads from the solution): no path is followed, so each start must lie within Newton's reach.

    Parameters
    ----------
    model : Model
    tolerances : Tolerances, optional
    """

    def __init__(self, model: Model, tolerances: Tolerances | None = None):
        self.system = System(model)
        self.tol = tolerances or _DEFAULT_TOLERANCES

    def solve(self, start: State, loads: np.ndarray) -> State:
        """The state under ``loads`` (shape (n, 3), load factor 1) from ``start``.

        Raises
        ------
        ConvergenceError
            When Newton does not converge within ``tolerances.max_iter`` corrections (carries ``start``).
        """
        system, tol = self.system, self.tol
        system.use_loads(loads)
        es = (start.chord, start.stretch, start.psi, start.theta_local)
        corrector = FixedLoadCorrector(system, 1.0, tol, 0.0)
        res = newton(system, np.asarray(start.u, float).reshape(-1), es, corrector, tol.max_iter)
        if not res.converged:
            raise ConvergenceError(f"warm start: no convergence within {tol.max_iter} corrections",
                                   start.load_factor, start, list(res.history))
        return system.state(res.point, res.iterations, res.history)
