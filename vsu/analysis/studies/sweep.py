"""Design sweeps: a grid, Latin hypercube or Sobol sample over design parameters, every design characterised,
the Pareto front of range, linearity, safety and mass.

A sweep spec is a TOML file (its keys and their units: docs/sweeps.md); only ``[parameters]`` is required.
Each design has a key, a hash of the base design, the settings and its parameter values, under which a rerun
finds it already done. A design that cannot be made or analysed is a :class:`SweepPoint` with its status and
reason (:data:`STATUSES`), never an abort.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import math
import os
import time
import warnings
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...design.mesh import check_elements_per_side, check_model
from ...design.model import WIDTH_MODELS, Design
from ...design.schema import design_to_dict, load_design
from ...errors import AnalysisError, CollisionError, InputError, InstabilityError, NoConvergenceError
from ...interrupts import checkpoint
from ...io import read_toml
from ...paper import PAPER_LOADS_N
from ..flexure.characterise import characterise, check_loads
from ..flexure.law import QuadraticLaw, paper_law
from .executor import ExecutorInfo, map_chunks
from .metrics import VariantMetrics, variant_metrics
from .parameters import Parameter, apply_parameters, check_parameter_keys
from .pareto import pareto_front

__all__ = ["SAMPLES", "STATUSES", "OBJECTIVES", "SweepSpec", "SweepPoint", "SweepRun", "load_sweep_spec",
           "sweep_spec_from_dict", "sample_values", "point_keys", "evaluate_designs", "run_sweep", "front",
           "MAX_DESIGNS", "MIN_EXTRAPOLATED_ELEMENTS"]

#: sample kinds
SAMPLES = ("grid", "lhs", "sobol")
#: status of a swept design -> meaning
STATUSES = {
    "ok": "characterised",
    "yield": "characterised, but its safety factor is below the spec's min_safety_factor",
    "geometry": "the parameters make no valid design (or sides too thick for the beam model)",
    "collision": "the sides collide before the largest load",
    "unstable": "the equilibrium becomes unstable before the largest load",
    "no-convergence": "the FE solve did not converge",
    "failed": "the analysis failed otherwise",
}
#: the Pareto objectives: VariantMetrics attribute -> larger is better
OBJECTIVES = {"range": True, "linearity_max_deviation": False, "min_safety_factor": True, "mass_kg": False}
#: most designs in one sweep
MAX_DESIGNS = 10_000_000
#: fewest elements per side a sweep or tolerance study extrapolates (characterise itself takes 4 and up since
#: it bisects a tapered design's coarse mesh; the stricter floor kept: spec files keep their answer)
MIN_EXTRAPOLATED_ELEMENTS = 8
_SPEC_KEYS = ("base", "sample", "count", "levels", "seed", "elements_per_side", "model", "extrapolate",
              "width_model", "loads_N", "min_safety_factor", "parameters", "name", "description")


@dataclass(frozen=True)
class SweepSpec:
    """What to sweep and how each design is characterised (see the module docstring).

    ``elements_per_side``, ``extrapolate`` and ``width_model`` are as
    :func:`~vsu.analysis.flexure.characterise.characterise`'s: by default (None) every design is characterised
    at characterise's default accuracy (the part model, Richardson-extrapolated from 32/64 elements per side
    with an error estimate per load); a mesh given is solved as given unless ``extrapolate`` is true; the
    width model defaults to the base design's ``width_model`` key.
    """

    base: Design
    parameters: tuple[Parameter, ...]
    sample: str = "sobol"
    count: int = 64
    levels: tuple[int, ...] = ()
    seed: int = 0
    elements_per_side: int | None = None
    model: str = "quarter"
    extrapolate: bool | None = None
    width_model: str | None = None
    loads_N: tuple[float, ...] = PAPER_LOADS_N
    min_safety_factor: float = 1.0
    name: str = "sweep"
    source: str = ""

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(p.key for p in self.parameters)

    @property
    def size(self) -> int:
        """Number of designs."""
        return int(np.prod(self.levels)) if self.sample == "grid" else self.count

    @property
    def extrapolated(self) -> bool:
        """Whether the designs are Richardson-extrapolated (default: when no mesh is given)."""
        return self.elements_per_side is None if self.extrapolate is None else self.extrapolate

    @property
    def model_name(self) -> str:
        """The width model asked for: the spec's ``width_model``, else the base design's."""
        return self.width_model or self.base.width_model

    def settings(self) -> dict:
        """The settings every design is characterised with (what the keys hash, beside the design);
        ``elements_per_side`` None: characterise's default mesh."""
        return {"elements_per_side": self.elements_per_side, "model": self.model,
                "extrapolate": self.extrapolated, "width_model": self.model_name,
                "loads_N": list(self.loads_N), "min_safety_factor": self.min_safety_factor}


def _int(d: Mapping, key: str, default: int, low: int, src: str | None) -> int:
    v = d.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int) or v < low:
        raise InputError(key, v, f"an integer >= {low}", source=src)
    return v


def _loads(d: Mapping, src: str | None) -> tuple[float, ...]:
    loads = d.get("loads_N", PAPER_LOADS_N)
    if not isinstance(loads, (list, tuple)) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in loads):
        raise InputError("loads_N", loads, "a list of forces in N, e.g. [100, 200, 300]", unit="N",
                         source=src)
    try:
        return check_loads(loads)
    except InputError as exc:
        raise InputError("loads_N", loads, exc.allowed, unit="N", source=src) from None


def sweep_spec_from_dict(d: Mapping, source: str = "", base_dir: str | os.PathLike | None = None
                         ) -> SweepSpec:
    """Build and check a :class:`SweepSpec` from a mapping laid out as a spec file."""
    src = source or None
    for key in d:
        if key not in _SPEC_KEYS:
            raise InputError(key, d[key], "one of the keys " + ", ".join(_SPEC_KEYS), source=src)
    base_name = d.get("base", "reference")
    if not isinstance(base_name, str) or not base_name.strip():
        raise InputError("base", base_name, "a design file or a built-in design name", source=src)
    try:
        cand = Path(base_dir) / base_name if base_dir is not None else None
        base = load_design(cand if cand is not None and cand.is_file() else base_name)
    except OSError as exc:  # a name the file system refuses (too long, ...)
        raise InputError("base", base_name, f"a design file or a built-in design name ({exc.strerror})",
                         source=src) from None
    raw = d.get("parameters")
    if not isinstance(raw, Mapping) or not raw:
        raise InputError("parameters", raw, "a [parameters] table of design keys with [lower, upper]",
                         source=src)
    params = []
    for key, b in raw.items():
        if (not isinstance(b, list) or len(b) != 2
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in b)):
            raise InputError(f"parameters.{key}", b, "[lower, upper] in the key's unit", source=src)
        params.append(Parameter(key, float(b[0]), float(b[1])))
    check_parameter_keys(base, [p.key for p in params])
    sample = d.get("sample", "sobol")
    if sample not in SAMPLES:
        raise InputError("sample", sample, "one of " + ", ".join(SAMPLES), source=src)
    levels: tuple[int, ...] = ()
    count = _int(d, "count", 64, 1, src)
    if sample == "grid":
        lv = d.get("levels", 3)
        if isinstance(lv, Mapping):
            unknown = [k for k in lv if k not in raw]
            if unknown:
                raise InputError(f"levels.{unknown[0]}", lv[unknown[0]], "a key of [parameters]", source=src)
            levels = tuple(_int(lv, p.key, 3, 1, src) for p in params)
        else:
            levels = (_int(d, "levels", 3, 1, src),) * len(params)
        count = int(np.prod(levels))
    if count > MAX_DESIGNS:
        raise InputError("count", count, f"at most {MAX_DESIGNS} designs", source=src)
    n = None if d.get("elements_per_side") is None else check_elements_per_side(
        _int(d, "elements_per_side", 0, 2, src))
    extrapolate = d.get("extrapolate")
    if extrapolate is not None and not isinstance(extrapolate, bool):
        raise InputError("extrapolate", extrapolate, "true or false", source=src)
    if extrapolate and n is not None and (n % 2 or n < MIN_EXTRAPOLATED_ELEMENTS):
        raise InputError("elements_per_side", n, f"an even number >= {MIN_EXTRAPOLATED_ELEMENTS} with "
                         "extrapolate = true", source=src)
    width_model = d.get("width_model")
    if width_model is not None and width_model not in WIDTH_MODELS:
        raise InputError("width_model", width_model, "one of " + ", ".join(WIDTH_MODELS), source=src)
    sf = d.get("min_safety_factor", 1.0)
    if isinstance(sf, bool) or not isinstance(sf, (int, float)) or not (math.isfinite(sf) and sf >= 0):
        raise InputError("min_safety_factor", sf, "a number >= 0", source=src)
    name = d.get("name", Path(source).stem if source else "sweep")
    return SweepSpec(base=base, parameters=tuple(params), sample=sample, count=count, levels=levels,
                     seed=_int(d, "seed", 0, 0, src), elements_per_side=n,
                     model=check_model(d.get("model", "quarter")), extrapolate=extrapolate,
                     width_model=width_model,
                     loads_N=_loads(d, src), min_safety_factor=float(sf),
                     name=str(name), source=source)


def load_sweep_spec(path: str | os.PathLike) -> SweepSpec:
    """Read a sweep spec file (see the module docstring)."""
    p = Path(path)
    return sweep_spec_from_dict(read_toml(p, "sweep spec", "TOML sweep spec"), str(p), p.parent)


def _qmc(kind: str, d: int, seed: int):
    from scipy.stats import qmc

    cls = qmc.Sobol if kind == "sobol" else qmc.LatinHypercube
    kw = {"rng": seed} if "rng" in inspect.signature(cls).parameters else {"seed": seed}
    return cls(d, scramble=True, **kw)


def sample_values(spec: SweepSpec) -> np.ndarray:
    """Every design's parameter values in the keys' units, shape (size, d), in sweep order (deterministic).

    A grid runs the first parameter slowest; lhs and sobol are seeded by ``spec.seed``.
    """
    lo = np.array([p.lower for p in spec.parameters])
    hi = np.array([p.upper for p in spec.parameters])
    d = lo.size
    if spec.sample == "grid":
        axes = [np.linspace(0.0, 1.0, n) if n > 1 else np.array([0.5]) for n in spec.levels]
        unit = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, d)
    else:
        with warnings.catch_warnings():  # sobol: a count that is not a power of two is still a valid sample
            warnings.simplefilter("ignore", UserWarning)
            unit = _qmc(spec.sample, d, spec.seed).random(spec.count)
    return lo + unit * (hi - lo)


def point_keys(spec: SweepSpec, values: np.ndarray) -> list[str]:
    """Each design's key: 16 hex digits of a SHA-256 of the base design, the settings and its values."""
    prefix = json.dumps({"base": design_to_dict(spec.base), "keys": list(spec.keys),
                         "settings": spec.settings()}, sort_keys=True).encode()
    h0 = hashlib.sha256(prefix)
    out = []
    for row in values:
        h = h0.copy()
        h.update(",".join(repr(float(v)) for v in row).encode())
        out.append(h.hexdigest()[:16])
    return out


@dataclass(frozen=True)
class SweepPoint:
    """One swept design.

    Attributes
    ----------
    index : int
        Position in the sweep (:func:`sample_values` order).
    key : str
        See :func:`point_keys`.
    values : tuple of float
        Parameter values in the keys' units.
    status : str
        A key of :data:`STATUSES`.
    reason : str
        Why it is not ``"ok"`` ("" when it is).
    metrics : VariantMetrics or None
        None when it could not be characterised.
    stiffness_N_per_m : tuple of float
        k_v at the spec's loads (empty when not characterised).
    width_model : str
        The model k_v comes from (``CharacterisationResult.model_name``: ``plate-strip``, ``none`` or
        ``none (outside the plate-strip range: ...)``; "" when not characterised).
    discretisation : str
        The discretisation in words (``CharacterisationResult.discretisation``).
    stiffness_error_estimate_N_per_m : tuple of float
        The discretisation error estimate of k_v at each load [N/m] (NaN on one plain mesh).
    """

    index: int
    key: str
    values: tuple[float, ...]
    status: str
    reason: str = ""
    metrics: VariantMetrics | None = None
    stiffness_N_per_m: tuple[float, ...] = ()
    width_model: str = ""
    discretisation: str = ""
    stiffness_error_estimate_N_per_m: tuple[float, ...] = ()


@dataclass(frozen=True)
class _Task:
    """What every chunk of a sweep needs (pickled once per chunk)."""

    base: Design
    keys: tuple[str, ...]
    loads_N: tuple[float, ...]
    elements_per_side: int | None
    model: str
    extrapolate: bool
    width_model: str
    min_safety_factor: float
    law: QuadraticLaw


def _failure(exc: Exception) -> str:
    if isinstance(exc, CollisionError):
        return "collision"
    if isinstance(exc, InstabilityError):
        return "unstable"
    if isinstance(exc, NoConvergenceError):
        return "no-convergence"
    if isinstance(exc, InputError):
        return "geometry"
    return "failed"


def _evaluate(task: _Task, index: int, key: str, values: tuple[float, ...]) -> SweepPoint:
    try:
        design = apply_parameters(task.base, task.keys, values)
        res = characterise(design, task.loads_N, task.elements_per_side, model=task.model,
                           extrapolate=task.extrapolate, width_model=task.width_model)
    except (InputError, AnalysisError) as exc:
        return SweepPoint(index, key, values, _failure(exc), " ".join(str(exc).split()))
    m = variant_metrics(res, task.law)
    status, reason = "ok", ""
    if m.min_safety_factor < task.min_safety_factor:
        status = "yield"
        reason = f"safety factor {m.min_safety_factor:.4g} < {task.min_safety_factor:g}"
    return SweepPoint(index, key, values, status, reason, m, tuple(float(k) for k in res.stiffness_N_per_m),
                      res.model_name, res.discretisation,
                      tuple(float(e) for e in res.stiffness_error_estimate_N_per_m))


def evaluate_designs(chunk: list[tuple[int, str, tuple[float, ...]]], task: _Task) -> list[SweepPoint]:
    """Characterise each ``(index, key, values)`` of ``chunk`` (the work of one executor task)."""
    out = []
    for i, k, v in chunk:
        checkpoint()  # an interrupt deferred out of a compiled call, between two designs
        out.append(_evaluate(task, i, k, v))
    return out


@dataclass(frozen=True, eq=False)
class SweepRun:
    """What one run of a sweep characterised.

    Attributes
    ----------
    spec : SweepSpec
    keys : tuple of str
        Every design's key, in sweep order.
    points : tuple of SweepPoint
        The designs this run characterised, in sweep order (those found done are not here).
    skipped : int
        Designs found done.
    seconds : float
        Wall time of the evaluations.
    executor : str
        What ran them.
    """

    spec: SweepSpec
    keys: tuple[str, ...]
    points: tuple[SweepPoint, ...]
    skipped: int
    seconds: float
    executor: str

    @property
    def rate(self) -> float:
        """Designs characterised per second."""
        return len(self.points) / self.seconds if self.seconds > 0 else math.nan


def front(objectives) -> np.ndarray:
    """The Pareto front of :data:`OBJECTIVES` (columns in that order; NaN rows, e.g. of designs that are
    not ``"ok"``, are never on it)."""
    return pareto_front(objectives, list(OBJECTIVES.values()))


def run_sweep(spec: SweepSpec, info: ExecutorInfo, *, skip: Iterable[str] = (),
              on_point: Callable[[SweepPoint], None] | None = None, law: QuadraticLaw | None = None
              ) -> SweepRun:
    """Characterise every design of ``spec`` whose key is not in ``skip`` on ``info``'s executor.

    Parameters
    ----------
    spec : SweepSpec
    info : ExecutorInfo
        From :func:`vsu.analysis.studies.executor.open_executor`.
    skip : iterable of str
        Keys of designs already characterised (a resumed sweep).
    on_point : callable, optional
        Called with every newly characterised design as soon as its chunk is back (completion order).
    law : QuadraticLaw, optional
        Reference law of the eq. (1) deviation metric (default eq. (1)).
    """
    skip = set(skip)
    values = sample_values(spec)
    keys = point_keys(spec, values)
    todo = [(i, k, tuple(float(v) for v in values[i])) for i, k in enumerate(keys) if k not in skip]
    task = _Task(spec.base, spec.keys, spec.loads_N, spec.elements_per_side, spec.model, spec.extrapolated,
                 spec.model_name, spec.min_safety_factor, law or paper_law())
    new: list[SweepPoint] = []
    t0 = time.perf_counter()
    for _, point in map_chunks(info, evaluate_designs, todo, task):
        new.append(point)
        if on_point is not None:
            on_point(point)
    seconds = time.perf_counter() - t0
    new.sort(key=lambda p: p.index)
    return SweepRun(spec, tuple(keys), tuple(new), len(keys) - len(todo), seconds, info.description)
