"""``vsu design``'s study: every material of a requirement's processes and every number of units in series
searched (:mod:`~vsu.analysis.studies.design_search`) in parallel starts, and the candidates ranked.

The ranking rule (:func:`rank`, the one rule of :mod:`~vsu.analysis.studies.ranking`): a candidate that
meets every requirement ranks above every candidate whose fatigue is not assessed (and that misses nothing
else), and those above every candidate that misses one, whatever the key; among those that meet it, the
smaller objective first; among those that miss, the smaller shortfall (the nearest design) first. The
recommended design is the first, if it meets the requirement; else there is none, and the candidates say
what binds.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ...design.model import Design
from ...design.requirement import Requirement
from ...errors import InputError
from .design_search import OBJECTIVES, Candidate, Problem, best_of, make_problem, search_start
from .executor import ExecutorInfo, map_chunks
from .ranking import MISSES, rank_key
from .requirement_check import shortfall

__all__ = ["DesignStudy", "rank", "rank_key", "design_study", "MAX_UNITS"]

#: the most units in series searched
MAX_UNITS = 8


def rank(candidates: Sequence[Candidate]) -> list[Candidate]:
    """``candidates`` in the ranking rule's order (module docstring); ties by material and units."""
    def key(c):
        e = c.evaluation
        order = (shortfall(e), e.objective) if c.group == MISSES else ((0, 0.0), e.objective)
        return rank_key(c.group, *order, c.material, c.units_in_series)

    return sorted(candidates, key=key)


@dataclass(frozen=True, eq=False)
class DesignStudy:
    """The ranked candidates of a requirement and the recommended one (None when none meets it)."""

    requirement: Requirement
    objective: str
    candidates: tuple[Candidate, ...]
    evaluations: int
    seed: int
    topology_note: str

    @property
    def recommended(self) -> Candidate | None:
        first = self.candidates[0] if self.candidates else None
        return first if first is not None and first.meets_requirement else None


def _run(items: list, problems: dict) -> list:
    """An executor task: the starts of ``items`` ((problem key, start index, z0, budget))."""
    return [search_start(problems[key], z0, budget) for key, _, z0, budget in items]


def _make(keys: list, req: Requirement, base: Design, objective: str) -> list:
    """An executor task: the problems of ``keys`` ((material, units)), their search model's bias measured."""
    return [make_problem(req, m, n, base, objective) for m, n in keys]


def _final(keys: list, problems: dict, found: dict) -> list:
    """An executor task: the candidates of ``keys`` checked on the final model (:func:`best_of`)."""
    return [best_of(problems[key], found[key]) for key in keys]


def _starts(p: Problem, starts: int, seed: int) -> list[np.ndarray]:
    """The first point of each start: the problem's own, then a scrambled Sobol sample (seeded) of a box
    of +-0.15 around it in the scaled parameters."""
    out = [p.z0]
    if starts > 1:
        from scipy.stats import qmc

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            pts = qmc.Sobol(len(p.z0), scramble=True, seed=seed).random(starts - 1)
        out += [np.clip(p.z0 + 0.3 * (q - 0.5), 0.0, 1.0) for q in pts]
    return out


def design_study(req: Requirement, base: Design, *, materials: Sequence[str] | None = None,
                 units: Sequence[int] = (1, 2, 3, 4), objective: str = "mass", max_evaluations: int = 100,
                 starts: int = 1, seed: int = 0, info: ExecutorInfo | None = None,
                 progress: Callable[[int, int], None] | None = None) -> DesignStudy:
    """Search every (material, units in series) of ``req`` from ``base`` (the reference) and rank them.

    Parameters
    ----------
    req : Requirement
    base : Design
        The start of every search (its shape; the material, width and thickness are scaled per material).
    materials : names, optional
        A subset of the requirement's materials (default all).
    units : ints
        The numbers of units in series searched (1..:data:`MAX_UNITS`; default 1 to 4).
    objective : str
        ``"mass"`` or ``"length"`` (:data:`~.design_search.OBJECTIVES`).
    max_evaluations : int
        Budget of characterisations of each (material, units), shared over its starts (at least 10 a start;
        default 100, as ``vsu design``'s).
    starts : int
        Starts per (material, units); they run in parallel on ``info``.
    seed : int
        Seed of the starts' Sobol sample: the same seed, the same result.
    progress : callable, optional
        Called with (starts done, starts in all) as starts complete.
    """
    mats = list(req.materials if materials is None else materials)
    for m in mats:
        req.process_of(m)  # a material the requirement's processes make
    for n in units:
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_UNITS:
            raise InputError("units_in_series", n, f"integers from 1 to {MAX_UNITS}")
    if objective not in OBJECTIVES:
        raise InputError("objective", objective, "one of " + ", ".join(OBJECTIVES))
    if isinstance(starts, bool) or not isinstance(starts, int) or starts < 1:
        raise InputError("starts", starts, "an integer >= 1")
    if isinstance(max_evaluations, bool) or not isinstance(max_evaluations, int) \
            or max_evaluations < 10 * starts:
        raise InputError("max_evaluations", max_evaluations, f"an integer >= {10 * starts} (10 a start)")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError("seed", seed, "an integer >= 0")
    keys = [(m, n) for m in mats for n in units]
    if info is None or info.kind == "serial":
        problems = {key: make_problem(req, *key, base, objective) for key in keys}
    else:  # the bias measurements (the final model at each start) in parallel too
        made = dict(map_chunks(info, _make, keys, req, base, objective, size=1))
        problems = {key: made[j] for j, key in enumerate(keys)}
    budget = max_evaluations // starts
    items = [(key, i, z, budget) for key, p in problems.items()
             for i, z in enumerate(_starts(p, starts, seed))]
    found: dict = {key: [None] * starts for key in problems}
    if info is None or info.kind == "serial":
        for j, (key, i, z, b) in enumerate(items):
            found[key][i] = search_start(problems[key], z, b)
            if progress is not None:
                progress(j + 1, len(items))
    else:
        for done, (j, result) in enumerate(map_chunks(info, _run, items, problems, size=1), start=1):
            key, i = items[j][0], items[j][1]
            found[key][i] = result
            if progress is not None:
                progress(done, len(items))
    if info is None or info.kind == "serial":
        cands = [best_of(problems[key], found[key]) for key in keys]
    else:  # the final checks (and polishes) in parallel too
        cands = [None] * len(keys)
        for j, cand in map_chunks(info, _final, keys, problems, found, size=1):
            cands[j] = cand
    evals = sum(c.evaluations for c in cands) + 2 * len(problems)  # and the bias measurements
    note = ("topologies: the single rhombus, and n identical rhombi in series searched as one unit against "
            "n x the target law (k of the stack = k of one unit / n; elongation, mass and length x n), "
            "written as a rhombus_stack design file (units_in_series = n)")
    return DesignStudy(req, objective, tuple(rank(cands)), evals, seed, note)


def frontier(study: DesignStudy) -> list[dict]:
    """Per material, the fatigue safety factor, stack length and mass against the units in series: what
    relaxing the envelope or adding units would buy (the frontier table)."""
    rows = []
    for c in sorted(study.candidates, key=lambda c: (c.material, c.units_in_series)):
        m = c.margins
        rows.append({"material": c.material, "units_in_series": c.units_in_series,
                     "meets_requirement": c.meets_requirement, "binding": c.binding,
                     "fatigue_safety_factor": m.get("fatigue_safety_factor"),
                     "law_error_max": m.get("law_error_max"), "stack_length_mm": m.get("stack_length_mm"),
                     "mass_kg": m.get("mass_kg")})
    return rows


def nan_to_none(x):
    """JSON-safe number."""
    return None if isinstance(x, float) and not math.isfinite(x) else x
