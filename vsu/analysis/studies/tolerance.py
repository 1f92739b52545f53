"""Manufacturing tolerances by Monte Carlo: the spread of what a design delivers when its parameters scatter.

Each toleranced parameter (a design-file key, :mod:`vsu.analysis.studies.parameters`) scatters about its
nominal
value with a standard deviation ``sigma`` in the key's unit, normally or uniformly (then over
nominal +/- sqrt(3) sigma, the band with that standard deviation). The samples are a Latin hypercube
(seeded) mapped through each distribution's inverse CDF. Every sample is characterised; the result gives the
spread (mean, standard deviation, percentiles) of k_v at each load, of the fitted coefficients, of the range
and the safety factor, and of the joint's Table 1 tensions with the sample's fitted law
(:func:`vsu.analysis.joint.table1`, exact D_x), and first-order sensitivities from the same solves: the least-
squares line of each quantity on the standardised inputs, ``y = b0 + sum_i b_i (x_i - x0_i) / sigma_i``
(``b_i``: change per standard deviation; ``b_i x0_i / (sigma_i y0)``: per cent per +1 % of the input).

:func:`monte_carlo` is the generic engine (any picklable ``evaluate(task, values) -> dict``);
:func:`tolerance_study` runs it on the characterisation, at characterise's default accuracy unless a mesh is
given (the model and the discretisation error estimate per load are kept per sample: ``details``).
"""

from __future__ import annotations

import contextlib
import inspect
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ...design.model import Design
from ...errors import AnalysisError, InputError
from ...interrupts import checkpoint
from ...paper import PAPER_LOADS_N
from ..flexure.characterise import characterise, check_loads
from .executor import ExecutorInfo, map_chunks, open_executor
from .parameters import apply_parameters, check_parameter_keys, parameter_value
from .sweep import MIN_EXTRAPOLATED_ELEMENTS

__all__ = ["DETAILS", "DISTRIBUTIONS",
           "Tolerance", "Spread", "Sensitivity", "MonteCarloResult", "ToleranceResult",
           "sample_inputs", "spread", "sensitivities", "monte_carlo", "tolerance_study", "MAX_SAMPLES"]

DISTRIBUTIONS = ("normal", "uniform")
#: the key of an evaluation's dict whose values (a dict) are kept per sample but not summarised
DETAILS = "details"
#: most samples of one study
MAX_SAMPLES = 1_000_000


@dataclass(frozen=True)
class Tolerance:
    """The scatter of one parameter: a design key, its standard deviation in the key's unit, the law."""

    key: str
    sigma: float
    distribution: str = "normal"

    def __post_init__(self):
        if isinstance(self.sigma, bool) or not isinstance(self.sigma, (int, float)) \
                or not (math.isfinite(self.sigma) and self.sigma > 0):
            raise InputError(f"sigma.{self.key}", self.sigma, "a standard deviation > 0 in the key's unit")
        if self.distribution not in DISTRIBUTIONS:
            raise InputError(f"distribution.{self.key}", self.distribution,
                             "one of " + ", ".join(DISTRIBUTIONS))


@dataclass(frozen=True)
class Spread:
    """Statistics of one quantity over the samples that succeeded (NaN when none did)."""

    mean: float
    std: float
    p5: float
    p50: float
    p95: float
    min: float
    max: float
    n: int


@dataclass(frozen=True)
class Sensitivity:
    """First-order sensitivity of a quantity to one input, from the regression on the samples.

    Attributes
    ----------
    per_sigma : float
        Change of the quantity per standard deviation of the input [quantity's unit].
    percent_per_percent : float
        Per cent change of the quantity (of its nominal value) per +1 % of the input's nominal value.
    """

    per_sigma: float
    percent_per_percent: float


def sample_inputs(nominal: Sequence[float], tolerances: Sequence[Tolerance], n: int, seed: int = 0
                  ) -> np.ndarray:
    """``n`` samples of the inputs, shape (n, d): a seeded Latin hypercube through each inverse CDF."""
    from scipy.stats import norm, qmc

    d = len(tolerances)
    kw = {"rng": seed} if "rng" in inspect.signature(qmc.LatinHypercube).parameters else {"seed": seed}
    u = qmc.LatinHypercube(d, **kw).random(n)
    x = np.empty_like(u)
    for j, (x0, tol) in enumerate(zip(nominal, tolerances, strict=True)):
        if tol.distribution == "normal":
            x[:, j] = x0 + tol.sigma * norm.ppf(u[:, j])
        else:
            x[:, j] = x0 + tol.sigma * math.sqrt(3.0) * (2.0 * u[:, j] - 1.0)
    return x


def spread(values) -> Spread:
    """:class:`Spread` of the finite entries of ``values`` (standard deviation with n - 1)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return Spread(*(math.nan,) * 7, 0)
    p5, p50, p95 = np.percentile(v, [5.0, 50.0, 95.0])
    std = float(np.std(v, ddof=1)) if v.size > 1 else math.nan
    return Spread(float(v.mean()), std, float(p5), float(p50), float(p95), float(v.min()), float(v.max()),
                  int(v.size))


def sensitivities(z, y) -> tuple[np.ndarray, float]:
    """Least-squares ``y = b0 + z @ b`` over the rows where ``y`` is finite; returns (b, R^2)."""
    z = np.asarray(z, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(y)
    if ok.sum() <= z.shape[1] + 1:
        return np.full(z.shape[1], math.nan), math.nan
    a = np.c_[np.ones(ok.sum()), z[ok]]
    coef, *_ = np.linalg.lstsq(a, y[ok], rcond=None)
    fit = a @ coef
    ss = float(np.sum((y[ok] - y[ok].mean()) ** 2))
    r2 = 1.0 - float(np.sum((y[ok] - fit) ** 2)) / ss if ss > 0 else 1.0
    return coef[1:], r2


@dataclass(frozen=True, eq=False)
class MonteCarloResult:
    """A Monte Carlo run of a model over scattered inputs.

    Attributes
    ----------
    keys : tuple of str
    tolerances : tuple of Tolerance
    nominal : ndarray, shape (d,)
        Nominal input values.
    nominal_outputs : dict
        Each quantity at the nominal inputs.
    inputs : ndarray, shape (n, d)
    outputs : dict of str -> ndarray, shape (n,)
        Each quantity at each sample (NaN where the sample failed).
    status : tuple of str
        Per sample: ``"ok"`` or ``"failed"``.
    reasons : tuple of str
        Per sample: why it failed ("" when ok).
    spreads : dict of str -> Spread
    sensitivity : dict of str -> dict of key -> Sensitivity
    r2 : dict of str -> float
        How much of each quantity's variance the first-order model explains.
    seconds : float
    executor : str
    details : dict of str -> list
        What ``evaluate`` returned under :data:`DETAILS` (not summarised), per sample (None where the sample
        failed); ``nominal_details`` at the nominal inputs.
    nominal_details : dict
    """

    keys: tuple[str, ...]
    tolerances: tuple[Tolerance, ...]
    nominal: np.ndarray
    nominal_outputs: dict
    inputs: np.ndarray
    outputs: dict
    status: tuple[str, ...]
    reasons: tuple[str, ...]
    spreads: dict
    sensitivity: dict
    r2: dict
    seconds: float
    executor: str
    details: dict = field(default_factory=dict)
    nominal_details: dict = field(default_factory=dict)

    @property
    def failed(self) -> int:
        return sum(s != "ok" for s in self.status)


def _run_chunk(chunk: list[tuple[int, tuple[float, ...]]], evaluate: Callable, task) -> list:
    out = []
    for i, values in chunk:
        checkpoint()  # an interrupt deferred out of a compiled call, between two samples
        try:
            out.append((i, evaluate(task, values), ""))
        except (InputError, AnalysisError) as exc:
            out.append((i, None, " ".join(str(exc).split())))
    return out


def monte_carlo(evaluate: Callable, task, nominal: Sequence[float], tolerances: Sequence[Tolerance], *,
                samples: int = 64, seed: int = 0, info: ExecutorInfo | None = None,
                progress: Callable[[int], None] | None = None) -> MonteCarloResult:
    """Run ``evaluate(task, values) -> {quantity: float}`` at the nominal inputs and at ``samples`` scattered
    ones (on ``info``'s executor; default in this process) and summarise; ``progress(1)``, if given, as each
    scattered sample is done (a progress bar's ``update``).

    ``evaluate`` and ``task`` must be picklable for a process or Dask executor. A sample for which
    ``evaluate`` raises :class:`~vsu.errors.InputError` or :class:`~vsu.errors.AnalysisError` is counted
    as failed with its reason; the nominal inputs must succeed.
    """
    if isinstance(samples, bool) or not isinstance(samples, int) or not 2 <= samples <= MAX_SAMPLES:
        raise InputError("samples", samples, f"an integer from 2 to {MAX_SAMPLES}")
    tolerances = tuple(tolerances)
    x0 = np.asarray(nominal, dtype=float)
    nominal_out = dict(evaluate(task, tuple(float(v) for v in x0)))
    nominal_details = dict(nominal_out.pop(DETAILS, {}))
    names = list(nominal_out)
    details = {k: [None] * samples for k in nominal_details}
    x = sample_inputs(x0, tolerances, samples, seed)
    items = [(i, tuple(float(v) for v in x[i])) for i in range(samples)]
    outputs = {k: np.full(samples, np.nan) for k in names}
    reasons = [""] * samples
    status = ["ok"] * samples
    t0 = time.perf_counter()
    with open_executor(1) if info is None else contextlib.nullcontext(info) as ex:
        for _, (i, res, reason) in map_chunks(ex, _run_chunk, items, evaluate, task):
            if progress is not None:
                progress(1)
            if res is None:
                status[i], reasons[i] = "failed", reason
            else:
                for k in names:
                    outputs[k][i] = res.get(k, np.nan)
                for k, v in res.get(DETAILS, {}).items():
                    details.setdefault(k, [None] * samples)[i] = v
    seconds = time.perf_counter() - t0
    sigma = np.array([t.sigma for t in tolerances])
    z = (x - x0) / sigma
    sens, r2 = {}, {}
    for k in names:
        b, r2[k] = sensitivities(z, outputs[k])
        y0 = nominal_out[k]
        sens[k] = {t.key: Sensitivity(float(bi), float(bi * x0j / (sj * y0)) if y0 != 0 and x0j != 0
                                      else math.nan)
                   for t, bi, x0j, sj in zip(tolerances, b, x0, sigma, strict=True)}
    return MonteCarloResult(tuple(t.key for t in tolerances), tolerances, x0, dict(nominal_out), x, outputs,
                            tuple(status), tuple(reasons), {k: spread(outputs[k]) for k in names}, sens, r2,
                            seconds, (info.description if info is not None else "this process"), details,
                            nominal_details)


# --------------------------------------------------------------------------------------- the flexure

@dataclass(frozen=True)
class _Task:
    base: Design
    keys: tuple[str, ...]
    loads_N: tuple[float, ...]
    elements_per_side: int | None
    model: str
    extrapolate: bool | None
    width_model: str | None
    joint: object


def _characterisation_outputs(task: _Task, values: tuple[float, ...]) -> dict:
    """The quantities of one sample (SI units, as their names say), and under :data:`DETAILS` its model:
    width_model, discretisation and the error estimate of k_v at each load."""
    from ..joint import table1

    design = apply_parameters(task.base, task.keys, values)
    r = characterise(design, task.loads_N, task.elements_per_side, model=task.model,
                     extrapolate=task.extrapolate, solid=False, width_model=task.width_model)
    out: dict = {f"k_at_{t:g}N_N_per_m": float(k)
                 for t, k in zip(r.force_N, r.stiffness_N_per_m, strict=True)}
    details: dict = {"width_model": r.model_name, "discretisation": r.discretisation}
    details.update({f"stiffness_error_estimate_at_{t:g}N_N_per_m": float(e)
                    for t, e in zip(r.force_N, r.stiffness_error_estimate_N_per_m, strict=True)})
    out[DETAILS] = details
    out.update({"fit_a_N_per_m_per_N2": r.fit.a, "fit_b_N_per_m_per_N": r.fit.b, "fit_c_N_per_m": r.fit.c,
                "range": r.range, "min_safety_factor": r.min_safety_factor})
    if task.joint is not None:
        t1 = table1(task.joint, law=r.law, dx_models=("exact",))
        for case in t1.cases:
            f = case.fits[0]
            out[f"table1_{case.case}_t1_N"] = float(f.t1_N) if f.t1_N is not None else math.nan
            out[f"table1_{case.case}_t2_N"] = float(f.t2_N) if f.t2_N is not None else math.nan
    return out


@dataclass(frozen=True, eq=False)
class ToleranceResult(MonteCarloResult):
    """A tolerance study of a design (:class:`MonteCarloResult` plus the settings)."""

    design: Design | None = None
    loads_N: tuple[float, ...] = ()
    elements_per_side: int | None = None
    seed: int = 0


def tolerance_study(design: Design, tolerances: Sequence[Tolerance], *, samples: int = 64, seed: int = 0,
                    loads_N: Sequence[float] | None = None, elements_per_side: int | None = None,
                    model: str = "quarter", extrapolate: bool | None = None, width_model: str | None = None,
                    joint: bool = True,
                    info: ExecutorInfo | None = None,
                    progress: Callable[[int], None] | None = None) -> ToleranceResult:
    """Monte Carlo over manufacturing tolerances of ``design`` (see the module docstring).

    Parameters
    ----------
    design : Design
        The nominal design.
    tolerances : sequence of Tolerance
        One per scattered parameter (keys as in design files).
    samples : int
    seed : int
        Of the Latin hypercube.
    loads_N, elements_per_side, model, extrapolate, width_model
        As :func:`vsu.analysis.flexure.characterise.characterise` (by default its default accuracy: the part
        model, Richardson-extrapolated from 32/64 elements per side, an error estimate per load).
    joint : bool
        Also the spread of the joint's Table 1 tensions (the paper's joint, exact D_x).
    info : ExecutorInfo, optional
        Where the samples run (:func:`vsu.analysis.studies.executor.open_executor`; default this process).
    progress : callable, optional
        ``progress(1)`` as each sample is done (:func:`monte_carlo`).
    """
    tolerances = tuple(tolerances)
    if not tolerances:
        raise InputError("sigma", [], "at least one toleranced parameter (KEY=SIGMA)")
    keys = tuple(t.key for t in tolerances)
    check_parameter_keys(design, keys)
    if extrapolate and elements_per_side is not None and elements_per_side < MIN_EXTRAPOLATED_ELEMENTS:
        raise InputError("elements_per_side", elements_per_side,
                         f"an even number >= {MIN_EXTRAPOLATED_ELEMENTS} with extrapolation (two nested "
                         "meshes)")
    loads = check_loads(PAPER_LOADS_N if loads_N is None else loads_N)
    nominal = [parameter_value(design, k) for k in keys]
    geom = None
    if joint:
        from ..joint import load_joint

        geom = load_joint()
    task = _Task(design, keys, loads, elements_per_side, model, extrapolate, width_model, geom)
    mc = monte_carlo(_characterisation_outputs, task, nominal, tolerances, samples=samples, seed=seed,
                     info=info, progress=progress)
    fields = {f: getattr(mc, f) for f in MonteCarloResult.__dataclass_fields__}
    return ToleranceResult(**fields, design=design, loads_N=loads, elements_per_side=elements_per_side,
                           seed=seed)
