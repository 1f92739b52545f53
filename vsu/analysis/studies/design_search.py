"""Design to a requirement: for each material and number of units in series, the design that meets every
requirement of a :class:`~vsu.design.requirement.Requirement` with the smallest objective (mass or length).

A stack of n identical rhombi in series has k = k_unit / n at the same tension, so each unit is searched
against n x the target law; its elongation, mass and length along the wire are n x a unit's. The free
parameters are those calibration varies (``vsu.analysis.studies.parameters``) with the width and the fillet
radius free within the process's limits. The search starts from the base design scaled by the rhombus's
first-order mechanics to n x the law in the material (:mod:`~.design_search_start`). Each start runs in
three phases on a coarse search mesh in the plane-strain beam, whose bias against the final model (the
default mesh and width model) is measured at the start design and corrected (:func:`search_start`): least
squares on the law's errors with penalties for the other limits, Nelder-Mead on the largest check ratio
until every check is met, then COBYLA on the objective with every requirement as a constraint. Every
evaluation counts against the budget; the candidate is the best feasible design seen (else the nearest
one: the smallest violation), checked again on the final mesh. The checks are ratios, demand over
capacity, each met at <= 1 (:data:`CHECKS`).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ...design.model import Design
from ...design.requirement import Requirement
from ...design.rhombus.fillet import filleted_volume
from ...design.rhombus.stack import stack_of
from ...design.schema import load_material
from ...errors import AnalysisError, InputError
from ..flexure.characterise import characterise
from ..strength.fatigue import assess_fatigue
from ..strength.notch import CALIBRATED_HALF_ANGLE_RANGE_DEG
from .design_search_start import physics_start
from .parameters import apply_parameters
from .requirement_check import (
    CHECKS,
    FAIL,
    SLACK,
    RequirementCheck,
    requirement_group,
    requirement_loads,
    requirement_margins,
    shortfall,
)

__all__ = ["CHECKS", "OBJECTIVES", "Evaluation", "Problem", "Candidate", "make_problem", "evaluate",
           "search_start", "best_of", "shortfall"]

#: what may be minimised
OBJECTIVES = {"mass": "stack mass [kg]", "length": "stack length along the wire [m]"}
_FAIL = FAIL  # the ratio of a check that could not be evaluated
#: a candidate that misses on the final model but met (or missed by at most this) on the search model is
#: polished: the bias measured again at it and one more search run, up to POLISH_ROUNDS times
POLISH_NEAR = 0.25
POLISH_ROUNDS = 2
#: how far inside every limit the search aims on its search model (a fraction of the limit)
SEARCH_MARGIN = 0.01
#: ... and inside the law's tolerance: the final model's own discretisation error in k (about 0.1 %, a
#: fifth of the paper's 0.5 %) should not decide a verdict
LAW_MARGIN = 0.2


@dataclass(frozen=True, eq=False)
class Problem:
    """What every start of one (material, units in series) search needs (pickled to the executor)."""

    requirement: Requirement
    material: str
    units: int
    base: Design
    keys: tuple[str, ...]
    lo: np.ndarray
    hi: np.ndarray
    z0: np.ndarray
    objective: str
    search_elements: int
    bias: np.ndarray = field(default_factory=lambda: np.zeros(0))


@dataclass(frozen=True, eq=False)
class Evaluation:
    """One design's checks (ratios), objective and the numbers behind them."""

    z: np.ndarray
    ratios: dict
    objective: float
    numbers: dict
    law_errors: np.ndarray
    error: str = ""

    violation = RequirementCheck.violation
    binding = RequirementCheck.binding


@dataclass(frozen=True, eq=False)
class Candidate:
    """The outcome of one (material, units in series) search: its best design on the final mesh."""

    material: str
    process: str
    units_in_series: int
    design: Design
    evaluation: Evaluation
    evaluations: int
    message: str

    @property
    def meets_requirement(self) -> bool:
        return self.evaluation.violation <= SLACK and not self.evaluation.error

    @property
    def group(self) -> int:
        """The ranking rule's group (:func:`~.requirement_check.requirement_group`)."""
        e = self.evaluation
        return requirement_group(e.ratios, e.numbers, e.error)

    @property
    def binding(self) -> str:
        return self.evaluation.binding

    @property
    def margins(self) -> dict:
        """The ratios and the numbers behind them (what every output prints)."""
        return {**{f"{k}_ratio": v for k, v in self.evaluation.ratios.items()}, **self.evaluation.numbers}


def _keys_and_bounds(req: Requirement, material: str, base: Design):
    """The free parameters (design-file keys, user units) and their bounds for ``material``'s process."""
    proc = req.process_of(material)
    w_lo, w_hi = (v * 1e3 for v in proc.width_range_m)
    r_lo = proc.min_fillet_radius_m * 1e3
    t_lo = proc.min_thickness_m * 1e3
    angles = CALIBRATED_HALF_ANGLE_RANGE_DEG  # where the corners' Kt is calibrated (strength.notch)
    bounds = {"side_length_mm": (20.0, 100.0), "half_angle_deg": angles,
              "thickness_mm": (t_lo, max(3.0, 4 * t_lo)), "corner_thickness_ratio": (1.0, 2.5),
              "taper_length_fraction": (0.02, 0.3), "width_mm": (w_lo, w_hi),
              "fillet_radius_mm": (r_lo, max(1.0, 2 * r_lo))}
    keys = tuple(bounds)
    return keys, np.array([bounds[k][0] for k in keys]), np.array([bounds[k][1] for k in keys]), proc


def make_problem(req: Requirement, material: str, units: int, base: Design, objective: str = "mass",
                 search_elements: int = 32) -> Problem:
    """The search of ``material`` in ``units`` units in series, started from ``base`` (the reference, or
    any unit or stack) scaled by the rhombus's first-order mechanics to n x the law in the new material
    (:func:`~.design_search_start.physics_start`), within the process's limits; the search model's bias
    against the final one (the mesh, and the default model's width effect: the search runs the
    plane-strain beam) measured there."""
    if objective not in OBJECTIVES:
        raise InputError("objective", objective, "one of " + ", ".join(OBJECTIVES))
    mat = load_material(material)
    keys, lo, hi, _ = _keys_and_bounds(req, material, base)
    unit = stack_of(base, 1) if getattr(base.geometry, "units_in_series", 1) > 1 else base  # one unit
    d = dataclasses.replace(unit, material=mat)
    x0 = physics_start(req, d, base, units, keys, lo, hi)
    z0 = (x0 - lo) / (hi - lo)
    loads = req.law.check_loads_N
    try:  # the search mesh's bias in k against the final (default) mesh, at the start design
        start = apply_parameters(d, keys, x0)
        k_s = characterise(start, loads, search_elements, dense_points=3, solid=False,
                           **_search_model(search_elements)).stiffness_N_per_m
        k_f = characterise(start, loads, None, dense_points=3, solid=False).stiffness_N_per_m
        bias = k_f / k_s - 1.0
    except (InputError, AnalysisError):
        bias = np.zeros(len(loads))
    return Problem(req, material, units, d, keys, lo, hi, z0, objective, search_elements, bias)


def evaluate(p: Problem, z: np.ndarray, elements: int | None = None) -> Evaluation:
    """The checks of the design at ``z`` (the free parameters scaled to [0, 1]); ``elements=None``: the
    final mesh (no bias correction), else the search mesh with the measured bias corrected and every
    ratio over 1 - :data:`SEARCH_MARGIN` (the law's over 1 - :data:`LAW_MARGIN`; the search aims inside
    the limits, so that the final check on
    the final model, a little off the corrected search model, still meets them)."""
    req, n = p.requirement, p.units
    x = p.lo + np.clip(z, 0.0, 1.0) * (p.hi - p.lo)
    loads = req.law.check_loads_N
    fail = {k: _FAIL for k in CHECKS}
    try:
        d = apply_parameters(p.base, p.keys, x)
        all_loads = requirement_loads(req)
        mesh = p.search_elements if elements is not None else None
        r = characterise(d, all_loads, mesh, dense_points=3, solid=False,
                         min_safety_factor=req.static.safety_factor, **_search_model(mesh))
        fa = assess_fatigue(r, req.service.tension_cycle_N, req.service.criterion)
        volume = float(filleted_volume(d))  # also the check that the fillets fit (their tangent points)
    except (InputError, AnalysisError) as exc:
        return Evaluation(np.array(z, float), fail, math.inf, {}, np.full(len(loads), np.nan), str(exc))
    idx = [all_loads.index(t) for t in loads]
    k_unit = r.stiffness_N_per_m[idx] * (1.0 + (p.bias if mesh is not None and p.bias.size else 0.0))
    mass = n * volume * d.material.density_kg_per_m3
    c = requirement_margins(req, d, k_unit / n, float(r.min_safety_factor), fa, mass, n)  # k = k_unit / n
    length = c.numbers["stack_length_mm"] / 1e3
    ratios = c.ratios if mesh is None else {
        k: v / (1.0 - (LAW_MARGIN if k == "law" else SEARCH_MARGIN)) for k, v in c.ratios.items()}
    return Evaluation(np.array(z, float), ratios, mass if p.objective == "mass" else length, c.numbers,
                      c.law_errors)


def _search_model(mesh: int | None) -> dict:
    """The search mesh's characterisation: the plane-strain beam (the width model's effect is in the
    measured bias, as the coarse mesh's); the final check (``mesh`` None): the design's own model."""
    return {} if mesh is None else {"width_model": "none"}


def _better(a: Evaluation, b: Evaluation | None) -> bool:
    """Feasible before infeasible; then the smaller objective (feasible) or shortfall (infeasible)."""
    if b is None:
        return True
    if (a.violation <= SLACK) != (b.violation <= SLACK):
        return a.violation <= SLACK
    if a.violation <= SLACK:
        return a.objective < b.objective
    return shortfall(a) < shortfall(b)


class _Spent(Exception):
    """The start's share of the budget is used up."""


def search_start(p: Problem, z0: np.ndarray, budget: int) -> tuple[Evaluation, int]:
    """One start in three phases, each up to its share of ``budget``: least squares on the law (a penalty
    residual for each other check; half); the largest check ratio minimised (Nelder-Mead) until a design
    meets every check (up to five sixths); then COBYLA on the objective with every check as a
    constraint. The best evaluation seen and the evaluations spent."""
    from scipy.optimize import least_squares, minimize

    seen: dict[bytes, Evaluation] = {}
    state = {"best": None, "limit": budget, "stop_when_met": False}

    def ev(z):
        z = np.clip(np.asarray(z, float), 0.0, 1.0)
        key = z.tobytes()
        if key not in seen:
            if len(seen) >= state["limit"]:
                raise _Spent
            e = evaluate(p, z, p.search_elements)
            seen[key] = e
            if _better(e, state["best"]):
                state["best"] = e
            if state["stop_when_met"] and e.violation <= SLACK:
                raise _Spent
        return seen[key]

    def residuals(z):
        e = ev(z)
        others = [k for k in CHECKS if k != "law"]
        if e.error:
            return np.full(len(e.law_errors) + len(others), 10.0)
        excess = [3.0 * max(0.0, e.ratios[k] - 1.0) if e.ratios[k] < _FAIL else 0.0  # fatigue unassessable
                  for k in others]
        return np.r_[e.law_errors / p.requirement.law.tolerance, excess]

    def worst(z):  # the largest ratio; a fatigue that cannot be assessed for any design left out
        e = ev(z)
        return max(min(v, 10.0) for k, v in e.ratios.items() if v < _FAIL or k != "fatigue")

    obj0 = None

    def objective(z):
        nonlocal obj0
        e = ev(z)
        if not math.isfinite(e.objective):
            return 1e3
        obj0 = obj0 or e.objective
        return e.objective / obj0

    def margin(z, k):  # a check that cannot be evaluated for any design (fatigue not assessable) is left out
        v = ev(z).ratios[k]
        return 1.0 - min(v, 10.0) if v < _FAIL or k != "fatigue" else 0.0

    cons = [{"type": "ineq", "fun": (lambda z, k=k: margin(z, k))} for k in CHECKS]

    def start():
        return state["best"].z if state["best"] is not None else np.asarray(z0, float)

    phases = (
        (budget // 2, False, lambda: least_squares(residuals, z0, bounds=(0.0, 1.0), diff_step=1e-3,
                                                   max_nfev=max(1, budget), xtol=1e-8)),
        (5 * budget // 6, True, lambda: minimize(worst, start(), method="Nelder-Mead",
                                                 bounds=[(0.0, 1.0)] * len(z0),
                                                 options={"maxfev": budget, "xatol": 1e-4,
                                                          "fatol": 1e-5})),
        (budget, False, lambda: minimize(objective, start(), method="COBYLA", constraints=cons,
                                         options={"maxiter": budget, "rhobeg": 0.05, "catol": 0.0})),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for limit, stop_when_met, run in phases:
            if state["best"] is not None and state["best"].violation <= SLACK and stop_when_met:
                continue  # a design already meets every check: no need to look for one
            state["limit"], state["stop_when_met"] = limit, stop_when_met
            try:
                run()
            except _Spent:
                pass
    return state["best"], len(seen)


def best_of(p: Problem, found: list[tuple[Evaluation, int]], polish_budget: int = 40) -> Candidate:
    """The best start's design checked again on the final model (the candidate); when it misses there but
    came within :data:`POLISH_NEAR` on the search model, the search model's bias is measured again at it
    and one more search of ``polish_budget`` evaluations run (up to :data:`POLISH_ROUNDS` times)."""
    best = None
    for e, _ in found:
        if e is not None and _better(e, best):
            best = e
    spent = sum(n for _, n in found) + 1
    proc = p.requirement.process_of(p.material).name
    if best is None:
        raise AnalysisError(f"{p.material}, {p.units} in series: no start evaluated a design")
    final = evaluate(p, best.z, None)
    for _ in range(POLISH_ROUNDS):
        if final.violation <= SLACK or final.error or not final.law_errors.size \
                or best.violation > POLISH_NEAR:
            break
        # the search model's bias moved with the design (the width effect above all): measured again at
        # the best design, one more search from it
        coarse = evaluate(p, best.z, p.search_elements)
        if coarse.error:
            break
        k_ratio = (1.0 + final.law_errors) / (1.0 + coarse.law_errors)  # k_final / k_search (corrected)
        p = dataclasses.replace(p, bias=(1.0 + p.bias) * k_ratio - 1.0)
        again, n_again = search_start(p, best.z, polish_budget)
        spent += n_again + 2
        if again is None:
            break
        retry = evaluate(p, again.z, None)
        if not _better(retry, final):
            break
        best, final = again, retry
    x = p.lo + np.clip(best.z, 0.0, 1.0) * (p.hi - p.lo)
    try:
        design = apply_parameters(p.base, p.keys, x)
    except InputError:  # no start found a design that can exist: the search's start, as far as it goes
        design = p.base
    cand = Candidate(p.material, proc, p.units, design, final, spent, "")
    what = "meets the requirement" if cand.meets_requirement else (
        f"misses the requirement: {final.binding} at {final.ratios[final.binding]:.3g} x its limit"
        + (f" ({final.error or final.numbers.get('fatigue_not_assessed_because')})"
           if final.error or not final.numbers.get("fatigue_assessed", True) else ""))
    return Candidate(p.material, proc, p.units, design, final, spent,
                     f"{p.material}, {p.units} unit{'s' if p.units > 1 else ''} in series: {what}")
