"""The column order of ``comparison.csv`` (and :func:`vsu.report.tables.comparison_table`): its columns in
groups, one concern a group, in a stable order (documented in docs/outputs.md)."""

from __future__ import annotations

__all__ = ["COMPARISON_GROUPS", "group_order"]

#: (group, its columns in order); a column of the table not listed here goes last, in the table's order
COMPARISON_GROUPS = (
    ("identity", ("rank", "variant", "status", "reason", "source", "material", "section_modulus",
                  "corner_offsets", "width_model", "discretisation")),
    ("law", ("fit_a_N_per_m_per_N2", "fit_b_N_per_m_per_N", "fit_c_N_per_m", "fit_r2",
             "fit_max_rel_error_percent", "fit_a_deviation_from_eq1_percent",
             "fit_b_deviation_from_eq1_percent", "fit_c_deviation_from_eq1_percent",
             "max_deviation_from_eq1_percent")),
    ("stiffness", ("t_min_N", "t_max_N", "k_at_t_min_N_per_m", "k_at_t_max_N_per_m", "range",
                   "k_at_zero_N_per_m", "linearity_r2", "linearity_max_deviation_percent_of_span",
                   "linearity_max_rel_deviation_percent", "elongation_at_t_max_mm",
                   "max_stiffness_error_estimate_percent")),
    ("strength", ("stress_measure", "max_stress_MPa", "yield_strength_MPa", "min_safety_factor", "yields",
                  "required_safety_factor", "meets_safety_factor", "first_yield_N")),
    ("fatigue", ("tension_cycle_min_N", "tension_cycle_max_N", "fatigue_criterion",
                 "fatigue_criterion_label", "fatigue_assessed", "fatigue_verdict", "fatigue_safety_factor",
                 "required_fatigue_safety_factor", "meets_fatigue_safety_factor", "fatigue_critical_section",
                 "fatigue_critical_s_over_L", "fatigue_sigma_min_MPa", "fatigue_sigma_max_MPa",
                 "mean_stress_MPa", "alternating_stress_MPa", "fatigue_strength_MPa", "fatigue_cycles",
                 "ultimate_tensile_strength_MPa",
                 "fatigue_life_cycles", "fatigue_life", "fatigue_reason")),
    ("notch", ("kt_A", "kt_B", "kf_A", "kf_B", "notch_singular", "notch_kt_reliable", "kt_source",
               "notch_peak_stress_MPa", "notch_yields")),
    ("joint", ("joint_k_min_Nm_per_rad", "joint_k_max_Nm_per_rad")),
    ("part", ("mass_g", "volume_mm3", "envelope_x_mm", "envelope_y_mm", "envelope_z_mm", "stored_energy_J",
              "ideal_energy_J", "energy_utilisation_percent")),
)


def group_order(columns) -> list[str]:
    """``columns`` in the order of :data:`COMPARISON_GROUPS` (those of no group last, as they came)."""
    known = [c for _, group in COMPARISON_GROUPS for c in group]
    present = set(columns)
    return [c for c in known if c in present] + [c for c in columns if c not in set(known)]
