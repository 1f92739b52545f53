"""A characterisation as columns with units in their names, and as a short table of text: what
``<name>_points.csv``, ``<name>_dense.csv``, ``result.to_dataframe()`` and ``str(result)`` show (one
definition for all of them). Plain attribute access: imports nothing of the analysis."""

from __future__ import annotations

import math

import numpy as np

from .units import from_si

__all__ = ["points_columns", "dense_columns", "model_columns", "to_dataframe", "result_text"]


def points_columns(res) -> dict:
    """A characterisation at its requested loads: force_N, elongation_mm, stiffness_N_per_m, max_stress_MPa
    (the stress measure's: von Mises), safety_factor, fit_stiffness_N_per_m, meets_safety_factor,
    max_normal_stress_MPa (the extreme-fibre stress), stress_measure, corner_offsets (the beam model's
    rule) and :func:`model_columns`."""
    normal = res.max_normal_stress_Pa if res.max_normal_stress_Pa is not None else np.full(res.force_N.size,
                                                                                          math.nan)
    return {
        "force_N": res.force_N, "elongation_mm": from_si(res.elongation_m, "mm"),
        "stiffness_N_per_m": res.stiffness_N_per_m, "max_stress_MPa": from_si(res.max_stress_Pa, "MPa"),
        "safety_factor": res.safety_factor,
        "fit_stiffness_N_per_m": res.law.stiffness(res.force_N),
        "meets_safety_factor": res.safety_factor >= res.required_safety_factor,
        "max_normal_stress_MPa": from_si(normal, "MPa"),
        "stress_measure": [res.stress_measure] * int(res.force_N.size),
        "corner_offsets": [res.corner_offsets.rule] * res.force_N.size,
        **model_columns(res),
    }


def model_columns(res, dense: bool = False) -> dict:
    """The model a characterisation used, one value a row: width_model (``plate-strip``, ``none``, or
    ``none (outside the plate-strip range: ...)`` with the band), elements_per_side, discretisation (in
    words) and, at the requested loads (not ``dense``), stiffness_error_estimate_N_per_m (the discretisation
    error estimate; empty without extrapolation)."""
    n = int(res.dense_force_N.size if dense else res.force_N.size)
    out = {"width_model": [res.model_name] * n, "elements_per_side": [res.elements_per_side] * n,
           "discretisation": [res.discretisation] * n}
    if not dense:
        out["stiffness_error_estimate_N_per_m"] = res.stiffness_error_estimate_N_per_m
    return out


def dense_columns(res) -> dict:
    """A characterisation on its dense curve: force_N, elongation_mm, stiffness_N_per_m, max_stress_MPa and
    :func:`model_columns`."""
    return {
        "force_N": res.dense_force_N, "elongation_mm": from_si(res.dense_elongation_m, "mm"),
        "stiffness_N_per_m": res.dense_stiffness_N_per_m,
        "max_stress_MPa": from_si(res.dense_max_stress_Pa, "MPa"), **model_columns(res, dense=True),
    }


def to_dataframe(res, dense: bool = False):
    """:func:`points_columns` (``dense``: :func:`dense_columns`) as a pandas DataFrame (pandas imported
    here, not with :mod:`vsu`)."""
    import pandas as pd

    return pd.DataFrame(dense_columns(res) if dense else points_columns(res))


def result_text(res) -> str:
    """A characterisation as a few lines: the design, the model, the fitted law, the range and the safety
    factor, then a table at the requested loads."""
    d = res.design
    fit = res.fit
    lines = [f"{d.name}: {res.model} model, {res.discretisation}; width model {res.model_name}",
             f"  fitted law k_v = {fit.a:.6g} t^2 + {fit.b:.6g} t + {fit.c:.6g} N/m (R^2 = {fit.r2:.6f})",
             f"  range k(t_max)/k(t_min) = {res.range:.4g}; safety factor {res.min_safety_factor:.3g} "
             f"(required {res.required_safety_factor:g}; stress: {res.stress_measure})",
             f"  {'force':>8} {'elongation':>11} {'stiffness k_v':>14} {'peak stress':>12} {'safety':>7}",
             f"  {'[N]':>8} {'[mm]':>11} {'[N/m]':>14} {'[MPa]':>12} {'[-]':>7}"]
    c = points_columns(res)
    for t, e, k, s, sf in zip(c["force_N"], c["elongation_mm"], c["stiffness_N_per_m"], c["max_stress_MPa"],
                              c["safety_factor"], strict=True):
        lines.append(f"  {t:8.6g} {e:11.4f} {k:14.6g} {s:12.1f} {sf:7.3f}")
    return "\n".join(lines)
