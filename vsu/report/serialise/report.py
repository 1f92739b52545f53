"""JSON shapes of the report: its settings, the CalculiX check, and ``summary.json``."""

from __future__ import annotations

from ...analysis.continuum.ccx import CcxAgreement
from ...analysis.strength.fatigue import CRITERIA
from ...analysis.studies.metrics import RANKINGS
from ...analysis.studies.study import Study, StudySettings
from ...design.mesh import DEFAULT_ELEMENTS_PER_SIDE
from ...paths import display_path
from ...units import from_si
from ..decision import recommendation_dict
from ..part_summary import part_dict
from .base import finite_or_none, to_dict
from .results import discretisation_dict, offsets_dict

__all__ = ["summary_dict"]


# ----------------------------------------------------------------------------------------------- report

@to_dict.register
def _(a: CcxAgreement) -> dict:
    return {"design": a.design, "loads_N": list(a.loads_N),
            "ours_elongation_mm": [from_si(v, "mm") for v in a.ours_m],
            "ccx_elongation_mm": [from_si(v, "mm") for v in a.ccx_m],
            "max_rel_difference_percent": 100.0 * a.max_rel_difference, "model": a.model,
            "element": a.element,
            "elements_per_side": a.elements_per_side, "ours_elements_per_side": a.ours_elements_per_side}


@to_dict.register
def _(s: StudySettings) -> dict:
    return {"elements_per_side": s.elements_per_side or DEFAULT_ELEMENTS_PER_SIDE,
            "model": "quarter", "dx_model": s.dx_model, "rank_by": s.rank_by,
            "loads_N": list(s.loads_N), "angles_deg": list(s.angles_deg),
            "torques_Nm": list(s.torques_Nm), "t_min_N": s.t_min_N, "t_max_N": s.t_max_N,
            "required_safety_factor": s.min_safety_factor, "ccx": s.ccx,
            "tension_cycle_N": None if s.tension_cycle_N is None else list(s.tension_cycle_N),
            "fatigue_criterion": s.fatigue_criterion,
            "fatigue_criterion_label": CRITERIA[s.fatigue_criterion], "corner_offsets": s.corner_offsets}


def summary_dict(study: Study, files: list[str]) -> dict:
    """The content of ``summary.json``: settings, key numbers, ranking, rejected variants, warnings, the
    file names (no date, no absolute output paths)."""
    from ... import __version__

    comp = study.comparison
    ref = study.reference
    f = ref.result.fit
    m = ref.metrics
    return {
        "vsu_version": __version__,
        "settings": to_dict(study.settings),
        "recommendation": recommendation_dict(study),
        "reference": {
            "label": ref.label, "source": display_path(ref.source),
            "aliases": [display_path(a) for a in ref.aliases],
            "fit": {"a_N_per_m_per_N2": f.a, "b_N_per_m_per_N": f.b, "c_N_per_m": f.c, "r2": f.r2,
                    "n_points": f.n_points},
            "eq1": to_dict(comp.law),
            "eq1_max_deviation_percent": 100.0 * m.eq1_max_deviation,
            "eq1_tolerance_percent": 100.0 * study.eq1_tolerance,
            "eq1_regenerated": study.eq1_regenerated,
            "k_at_t_max_N_per_m": m.k_t_max_N_per_m,
            "elongation_at_t_max_mm": from_si(m.elongation_at_t_max_m, "mm"),
            "min_safety_factor": m.min_safety_factor,
            "meets_safety_factor": m.meets_safety_factor,
            "first_yield_N": finite_or_none(m.first_yield_N),
            "range": m.range,
            **offsets_dict(ref.result.corner_offsets),
        },
        "corner_offsets": {v.label: v.design.corner_offsets for v in comp.accepted},
        "model": {v.label: {"width_model": v.result.model_name,
                            "discretisation": discretisation_dict(v.result)} for v in comp.accepted},
        "safety": {
            "required_safety_factor": comp.min_safety_factor,
            "below_it": [v.label for v in comp.failing],
            "min_safety_factor": {v.label: v.metrics.min_safety_factor for v in comp.accepted},
            "max_stress_MPa": {v.label: from_si(v.metrics.max_stress_Pa, "MPa") for v in comp.accepted},
            "first_yield_N": {v.label: finite_or_none(v.metrics.first_yield_N) for v in comp.accepted},
            "stress_measure": {v.label: v.result.stress_measure for v in comp.accepted},
        },
        "fatigue": {
            "tension_cycle_N": list(comp.tension_cycle_N), "criterion": comp.fatigue_criterion,
            "criterion_label": CRITERIA[comp.fatigue_criterion],
            "verdict": {v.label: v.fatigue.verdict for v in comp.accepted if v.fatigue is not None},
            "fatigue_safety_factor": {v.label: finite_or_none(v.fatigue.fatigue_safety_factor)
                                      for v in comp.accepted if v.fatigue is not None},
            "failing": [v.label for v in comp.failing_fatigue],
            "notch_yields": {v.label: v.fatigue.notch_yields for v in comp.accepted if v.fatigue is not None},
        },
        "ranking": {key: [v.label for v in comp.ranked(key) if v.ok] for key in RANKINGS},
        "variants": [{"label": v.label, "status": v.status, "source": display_path(v.source),
                      "reason": v.reason} for v in comp.variants],
        "rejected": [{"label": v.label, "source": display_path(v.source), "reason": v.reason}
                     for v in comp.rejected],
        "table1_max_abs_diff_N": {label: {md: finite_or_none(res.max_abs_diff_N(md)) for md in res.dx_models}
                                  for label, res in study.table1.items()},
        "joint_range_at_zero_Nm_per_rad": {k: [finite_or_none(lo), finite_or_none(hi)]
                                           for k, (lo, hi) in study.joint_at_zero.items()},
        "ccx": {"note": study.ccx_note, "agreement": None if study.ccx is None else to_dict(study.ccx)},
        "validation": {"note": study.validation_note,
                       "result": None if study.validation is None else to_dict(study.validation)},
        "part": part_dict(getattr(study, "part", None)),
        "arm": {"note": getattr(study, "arm_note", ""),
                "result": None if getattr(study, "arm", None) is None else study.arm.to_dict()},
        "warnings": list(study.warnings),
        "files": list(files),
        "exit_status": study.exit_status,
    }
