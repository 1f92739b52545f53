"""JSON shapes of a design, a law, a fit, a characterisation, a calibration and a comparison (and the rows
of the comparison table)."""

from __future__ import annotations

import math

from ...analysis.flexure.characterise import CharacterisationResult
from ...analysis.flexure.fit import Linearity, QuadraticFit
from ...analysis.flexure.law import QuadraticLaw
from ...analysis.flexure.richardson import Extrapolation
from ...analysis.strength.fatigue import CRITERIA
from ...analysis.strength.safety import SafetyCheck
from ...analysis.studies.calibrate import CalibrationResult
from ...analysis.studies.compare import Comparison, Variant
from ...analysis.studies.metrics import RANKINGS, VariantMetrics, check_rank_by
from ...design.model import Design
from ...design.schema import as_written, design_to_dict
from ...units import from_si
from .base import finite_or_none, to_dict

__all__ = ["metrics_row", "metrics_columns", "offsets_dict", "discretisation_dict"]


# ------------------------------------------------------------------------------------------ design, law

@to_dict.register
def _(design: Design, derived: bool = False) -> dict:
    """The design as a design file holds it (:func:`vsu.design.schema.design_to_dict`); ``derived=True``
    adds a ``"derived"`` table (modulus used, diagonals, envelope, ...)."""
    out = design_to_dict(design)
    if derived:
        g = design.geometry
        out["derived"] = {
            "section_modulus_used": design.section_modulus_used,
            "effective_modulus_GPa": as_written(design.effective_modulus_Pa, "effective_modulus_GPa"),
            "corner_thickness_used_mm": as_written(g.corner_thickness_used_m, "corner_thickness_used_mm"),
            "diagonal_AC_mm": as_written(g.diagonal_AC_m, "diagonal_AC_mm"),
            "diagonal_BD_mm": as_written(g.diagonal_BD_m, "diagonal_BD_mm"),
            "envelope_mm": [as_written(v, "envelope_mm") for v in g.envelope_m],
            "width_to_thickness": as_written(g.width_m / g.thickness_m, "width_to_thickness"),
            "source": design.source,
        }
    return out


def offsets_dict(off) -> dict:
    """The beam model's rigid corner offsets (:class:`vsu.design.offsets.CornerOffsets`) as JSON keys:
    ``corner_offsets`` (the rule), the rigid lengths at A/C and B/D and the inner meeting distances t*; none
    for a topology without corners (``off`` None)."""
    if off is None:
        return {}
    return {"corner_offsets": off.rule, "corner_offset_A_mm": from_si(off.acute_m, "mm"),
            "corner_offset_B_mm": from_si(off.obtuse_m, "mm"),
            "inner_meeting_A_mm": from_si(off.meeting_acute_m, "mm"),
            "inner_meeting_B_mm": from_si(off.meeting_obtuse_m, "mm")}


def _coefficients(a: float, b: float, c: float) -> dict:
    """k_v = a t^2 + b t + c as JSON: the unit-less a, b, c of earlier versions and the same with units."""
    return {"a": a, "b": b, "c": c, "a_N_per_m_per_N2": a, "b_N_per_m_per_N": b, "c_N_per_m": c}


@to_dict.register
def _(law: QuadraticLaw) -> dict:
    d = {**_coefficients(law.a, law.b, law.c), "name": law.name}
    if law.fit_range_N is not None:
        d["fit_range_N"] = list(law.fit_range_N)
    return d


@to_dict.register
def _(fit: QuadraticFit) -> dict:
    """The fit: ``max_rel_error`` is a fraction (as earlier versions wrote it), ``max_rel_error_percent``
    the same in percent; ``degrees_of_freedom`` 0 means R^2 = 1 whatever the data."""
    return {**_coefficients(fit.a, fit.b, fit.c), "r2": fit.r2, "max_rel_error": fit.max_rel_error,
            "max_rel_error_percent": 100.0 * fit.max_rel_error, "n_points": fit.n_points,
            "degrees_of_freedom": fit.degrees_of_freedom}


@to_dict.register
def _(lin: Linearity) -> dict:
    """The best straight line: ``max_deviation`` is a fraction of the span of k_v (as earlier versions
    wrote it), ``max_deviation_percent_of_span`` the same in percent (as the CSVs)."""
    return {"slope": lin.slope, "intercept": lin.intercept, "slope_N_per_m_per_N": lin.slope,
            "intercept_N_per_m": lin.intercept, "r2": lin.r2, "max_deviation": lin.max_deviation,
            "max_deviation_percent_of_span": 100.0 * lin.max_deviation,
            "max_rel_deviation": lin.max_rel_deviation,
            "max_rel_deviation_percent": 100.0 * lin.max_rel_deviation}


@to_dict.register
def _(check: SafetyCheck) -> dict:
    return {"required_safety_factor": check.required, "min_safety_factor": check.min_safety_factor,
            "meets_safety_factor": check.meets, "yields": check.yields, "marginal": check.marginal,
            "max_stress_MPa": from_si(check.max_stress_Pa, "MPa"),
            "yield_strength_MPa": from_si(check.yield_strength_Pa, "MPa"), "at_force_N": check.at_force_N,
            "first_yield_N": finite_or_none(check.first_yield_N),
            "first_below_required_N": finite_or_none(check.first_below_required_N),
            "stress_measure": check.stress_measure}


# --------------------------------------------------------------------------------------- characterisation

@to_dict.register
def _(res: CharacterisationResult, eq1: QuadraticLaw | None = None, written=None) -> dict:
    """``vsu characterise --json``; with ``eq1``, also the relative deviation from it at each load
    (``eq1_rel_error``, a fraction; ``eq1_rel_error_percent``), with ``written``, the files written.
    ``warnings`` says what the user must know (safety, fit, eq. (1) outside its range)."""
    req = res.required_safety_factor
    pts = [
        {"force_N": float(t), "elongation_mm": float(from_si(d, "mm")), "stiffness_N_per_m": float(k),
         "max_stress_MPa": float(from_si(s, "MPa")), "safety_factor": float(sf),
         "meets_safety_factor": bool(sf >= req)}
        for t, d, k, s, sf in zip(res.force_N, res.elongation_m, res.stiffness_N_per_m, res.max_stress_Pa,
                                  res.safety_factor, strict=True)
    ]
    if res.max_normal_stress_Pa is not None:  # the fibre stress the von Mises stress is derived from
        for p, s in zip(pts, res.max_normal_stress_Pa, strict=True):
            p["max_normal_stress_MPa"] = float(from_si(s, "MPa"))
    if res.extrapolation is not None:  # the discretisation error estimate at each load
        for p, e in zip(pts, res.stiffness_error_estimate_N_per_m, strict=True):
            p["stiffness_error_estimate_N_per_m"] = float(e)
    out = {
        "design": to_dict(res.design),
        "model": res.model,
        "elements_per_side": res.elements_per_side,
        "section_modulus": res.section_modulus,
        "stress_measure": res.stress_measure,
        "effective_modulus_GPa": from_si(res.effective_modulus_Pa, "GPa"),
        **offsets_dict(res.corner_offsets),
        "width_model": res.width_model,
        "model_name": res.model_name,
        "discretisation": discretisation_dict(res),
        "points": pts,
        "fit": to_dict(res.fit),
        "linearity": to_dict(res.linearity),
        "range": res.range,
        "zero_load_stiffness_N_per_m": res.zero_load_stiffness_N_per_m,
        "stored_energy_J": res.stored_energy_J,
        "min_safety_factor": res.min_safety_factor,
        "required_safety_factor": req,
        "meets_safety_factor": res.meets_safety_factor,
        "first_yield_N": finite_or_none(res.first_yield_N),
        "safety": to_dict(res.safety),
        "mass_g": None if res.mass_kg is None else from_si(res.mass_kg, "g"),
        "volume_mm3": None if res.volume_m3 is None else from_si(res.volume_m3, "mm3"),
        "envelope_mm": None if res.envelope_m is None else [float(from_si(v, "mm")) for v in res.envelope_m],
        "solver": res.solver,
        "extrapolation": None if res.extrapolation is None else to_dict(res.extrapolation),
    }
    if eq1 is not None:
        err = res.errors_against(eq1)
        out["eq1_rel_error"] = [float(e) for e in err]
        out["eq1_rel_error_percent"] = [100.0 * float(e) for e in err]
    out["warnings"] = list(res.warnings_as(law=eq1))
    if written is not None:
        out["written"] = [str(p) for p in written]
    return out


def discretisation_dict(res) -> dict:
    """The discretisation of a characterisation: the mesh, whether extrapolated, how, and the error estimate
    of k_v at each requested load (None without extrapolation)."""
    ext = res.extrapolation
    err = res.stiffness_error_estimate_N_per_m
    return {"text": res.discretisation, "elements_per_side": res.elements_per_side,
            "extrapolated": ext is not None,
            "meshes": list(res.solver.get("meshes", [res.elements_per_side])),
            "estimate": None if ext is None else ext.estimate,
            "stiffness_error_estimate_N_per_m": None if ext is None else [float(e) for e in err],
            "stiffness_error_estimate_percent": None if ext is None else [
                float(100 * e / k) for e, k in zip(err, res.stiffness_N_per_m, strict=True)]}


@to_dict.register
def _(ext: Extrapolation) -> dict:
    """How an extrapolated characterisation was obtained, and its error estimate at each load."""
    return {"method": "richardson", "order": ext.order, "elements_per_side": list(ext.elements_per_side),
            "estimate_elements_per_side": ext.estimate_elements_per_side, "estimate": ext.estimate,
            "stiffness_error_N_per_m": [float(e) for e in ext.stiffness_error_N_per_m],
            "elongation_error_mm": [float(from_si(e, "mm")) for e in ext.elongation_error_m],
            "max_stress_error_MPa": [float(from_si(e, "MPa")) for e in ext.max_stress_error_Pa]}


@to_dict.register
def _(res: CalibrationResult, design: Design | None = None, written: str | None = None) -> dict:
    """``vsu calibrate --json``: ``design`` (default the result's) in file units; ``written``, the file."""
    out = {
        "met": res.met, "message": res.message, "parameters": res.parameters,
        "max_rel_error": res.max_rel_error, "rel_errors": [float(e) for e in res.rel_errors],
        "min_safety_factor": res.min_safety_factor, "envelope_mm": list(res.envelope_mm),
        "limits": res.limits, "evaluations": res.evaluations, "target": res.target.name,
        "fit": to_dict(res.characterisation.fit),
        "design": to_dict(res.design if design is None else design),
        "written": written,
        "warnings": list(res.characterisation.warnings),
    }
    return out


# ------------------------------------------------------------------------------------------- comparison

def metrics_row(m: VariantMetrics) -> dict:
    """The metrics in user units, keys carrying the unit (the comparison CSV's columns)."""
    da, db, dc = m.fit_deviation_from_law
    ex, ey, ez = m.envelope_m
    return {
        "t_min_N": m.t_min_N,
        "t_max_N": m.t_max_N,
        "k_at_t_min_N_per_m": m.k_t_min_N_per_m,
        "k_at_t_max_N_per_m": m.k_t_max_N_per_m,
        "range": m.range,
        "k_at_zero_N_per_m": m.zero_load_stiffness_N_per_m,
        "linearity_r2": m.linearity_r2,
        "linearity_max_deviation_percent_of_span": 100.0 * m.linearity_max_deviation,
        "linearity_max_rel_deviation_percent": 100.0 * m.linearity_max_rel_deviation,
        "fit_a_N_per_m_per_N2": m.fit_a,
        "fit_b_N_per_m_per_N": m.fit_b,
        "fit_c_N_per_m": m.fit_c,
        "fit_r2": m.fit_r2,
        "fit_max_rel_error_percent": 100.0 * m.fit_max_rel_error,
        "fit_a_deviation_from_eq1_percent": 100.0 * da,
        "fit_b_deviation_from_eq1_percent": 100.0 * db,
        "fit_c_deviation_from_eq1_percent": 100.0 * dc,
        "max_deviation_from_eq1_percent": 100.0 * m.eq1_max_deviation,
        "elongation_at_t_max_mm": from_si(m.elongation_at_t_max_m, "mm"),
        "max_stress_MPa": from_si(m.max_stress_Pa, "MPa"),
        "yield_strength_MPa": from_si(m.yield_strength_Pa, "MPa"),
        "min_safety_factor": m.min_safety_factor,
        "yields": m.yields,
        "required_safety_factor": m.required_safety_factor,
        "meets_safety_factor": m.meets_safety_factor,
        "first_yield_N": m.first_yield_N,
        "mass_g": from_si(m.mass_kg, "g"),
        "volume_mm3": from_si(m.volume_m3, "mm3"),
        "envelope_x_mm": from_si(ex, "mm"),
        "envelope_y_mm": from_si(ey, "mm"),
        "envelope_z_mm": from_si(ez, "mm"),
        "stored_energy_J": m.stored_energy_J,
        "ideal_energy_J": m.ideal_energy_J,
        "energy_utilisation_percent": 100.0 * m.energy_utilisation,
    }


def metrics_columns() -> list[str]:
    """The columns of :func:`metrics_row`, in order."""
    kw = {f: math.nan for f in VariantMetrics.__dataclass_fields__}
    kw["fit_deviation_from_law"] = (math.nan,) * 3
    kw["envelope_m"] = (math.nan,) * 3
    return list(metrics_row(VariantMetrics(**kw)))


@to_dict.register
def _(m: VariantMetrics) -> dict:
    return metrics_row(m)


@to_dict.register
def _(v: Variant) -> dict:
    return {"label": v.label, "source": v.source, "aliases": list(v.aliases), "status": v.status,
            "stage": v.stage, "reason": v.reason, "design": None if v.design is None else to_dict(v.design),
            "metrics": None if v.metrics is None else metrics_row(v.metrics),
            "stress_measure": None if v.result is None else v.result.stress_measure,
            "width_model": None if v.result is None else v.result.model_name,
            "discretisation": None if v.result is None else discretisation_dict(v.result),
            "fatigue": None if v.fatigue is None else to_dict(v.fatigue)}


@to_dict.register
def _(comp: Comparison, rank_by: str | None = None, written=None) -> dict:
    """``vsu compare --json``: settings, the ranking and every variant (``written``: the CSVs written)."""
    key = check_rank_by(comp.rank_by if rank_by is None else rank_by)
    out = {"rank_by": key, "rank_by_meaning": RANKINGS[key][2], "law": to_dict(comp.law),
           "loads_N": list(comp.loads_N), "elements_per_side": comp.elements_per_side,
           "reference": comp.reference, "notes": list(comp.notes),
           "required_safety_factor": comp.min_safety_factor,
           "below_required_safety_factor": [v.label for v in comp.failing],
           "tension_cycle_N": list(comp.tension_cycle_N), "fatigue_criterion": comp.fatigue_criterion,
           "fatigue_criterion_label": CRITERIA[comp.fatigue_criterion],
           "failing_fatigue": [v.label for v in comp.failing_fatigue],
           "warnings": list(comp.warnings),
           "ranking": [v.label for v in comp.ranked(key) if v.ok],
           "rejected": [{"label": v.label, "source": v.source, "reason": v.reason} for v in comp.rejected],
           "variants": [to_dict(v) for v in comp.ranked(key)]}
    if written is not None:
        out["written"] = [str(p) for p in written]
    return out
