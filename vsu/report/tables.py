"""Every table of the product, user units in every column name: as a :class:`~vsu.report.csvfile.Table`
(``*_table``, what the CSVs are written from, no pandas) or as a pandas DataFrame (``*_frame``, the same
columns, for the Python API). :func:`write_csv` writes either (:mod:`vsu.report.csvfile`: 6 significant
figures, an empty cell where a value does not exist, byte-identical on rerun).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..paths import display_path
from ..records import dense_columns, model_columns, points_columns
from ..units import from_si
from .column_groups import group_order
from .csvfile import FLOAT_FORMAT, Table, write_table
from .names import parameter_columns
from .serialise import metrics_columns, metrics_row
from .serialise.fatigue import FATIGUE_FLAG_COLUMNS, FATIGUE_TEXT_COLUMNS, fatigue_columns, fatigue_row

__all__ = [
    "FLOAT_FORMAT",
    "Table",
    "write_csv",
    "characterisation_points_table", "characterisation_points_frame",
    "characterisation_dense_table", "characterisation_dense_frame",
    "points_table", "points_frame",
    "dense_table", "dense_frame",
    "stress_profile_table", "stress_profile_frame",
    "variants_table", "variants_frame",
    "comparison_table", "comparison_frame",
    "fatigue_table",
    "width_table",
    "table1_table", "table1_frame",
    "joint_map_table", "joint_map_frame",
    "joint_variants_table", "joint_variants_frame",
    "stiffness_map_table", "stiffness_map_frame",
]


def write_csv(table, path: str | os.PathLike, negative_zero: bool = False) -> Path:
    """Write a :class:`Table` or a pandas DataFrame to ``path`` (:func:`vsu.report.csvfile.write_table`)."""
    if not isinstance(table, Table):
        table = Table.from_frame(table)
    return write_table(table, path, negative_zero=negative_zero)


def characterisation_points_table(res) -> Table:
    """One characterisation at the requested loads (``vsu characterise --out``: <name>_points.csv): the
    columns of :func:`vsu.records.points_columns`."""
    return Table(points_columns(res))


def characterisation_dense_table(res) -> Table:
    """One characterisation on its dense curve (``vsu characterise --out``: <name>_dense.csv): the columns
    of :func:`vsu.records.dense_columns`."""
    return Table(dense_columns(res))


_POINTS = ["variant", "force_N", "elongation_mm", "stiffness_N_per_m", "eq1_stiffness_N_per_m",
           "deviation_from_eq1_percent", "fit_stiffness_N_per_m", "max_stress_MPa", "safety_factor",
           "meets_safety_factor", "corner_offsets", "width_model", "elements_per_side", "discretisation",
           "stiffness_error_estimate_N_per_m"]


def points_table(variants, law) -> Table:
    """Characterisation of each accepted variant at the requested loads (long format).

    Columns: variant, force_N, elongation_mm, stiffness_N_per_m, eq1_stiffness_N_per_m,
    deviation_from_eq1_percent, fit_stiffness_N_per_m, max_stress_MPa, safety_factor, meets_safety_factor
    (at this load, against the comparison's required safety factor), corner_offsets (the beam model's
    rule), and the model (:func:`vsu.records.model_columns`): width_model, elements_per_side, discretisation,
    stiffness_error_estimate_N_per_m.
    """
    parts = []
    for v in variants:
        r = v.result
        t = r.force_N
        parts.append(Table({
            "variant": [v.label] * t.size, "force_N": t, "elongation_mm": from_si(r.elongation_m, "mm"),
            "stiffness_N_per_m": r.stiffness_N_per_m, "eq1_stiffness_N_per_m": law.stiffness(t),
            "deviation_from_eq1_percent": 100.0 * r.errors_against(law),
            "fit_stiffness_N_per_m": r.law.stiffness(t), "max_stress_MPa": from_si(r.max_stress_Pa, "MPa"),
            "safety_factor": r.safety_factor,
            "meets_safety_factor": r.safety_factor >= r.required_safety_factor,
            "corner_offsets": [r.corner_offsets.rule] * t.size, **model_columns(r),
        }))
    return Table.concat(parts, _POINTS)


_DENSE = ["variant", "force_N", "elongation_mm", "stiffness_N_per_m", "max_stress_MPa", "safety_factor",
          "width_model", "elements_per_side", "discretisation"]


def dense_table(variants) -> Table:
    """Each accepted variant on its dense curve from 0 to t_max (long format).

    Columns: variant, force_N, elongation_mm, stiffness_N_per_m, max_stress_MPa, safety_factor (empty at
    zero load, where there is no stress), width_model, elements_per_side, discretisation
    (:func:`vsu.records.model_columns`).
    """
    parts = []
    for v in variants:
        r = v.result
        parts.append(Table({
            "variant": [v.label] * r.dense_force_N.size, "force_N": r.dense_force_N,
            "elongation_mm": from_si(r.dense_elongation_m, "mm"),
            "stiffness_N_per_m": r.dense_stiffness_N_per_m,
            "max_stress_MPa": from_si(r.dense_max_stress_Pa, "MPa"), "safety_factor": r.dense_safety_factor,
            **model_columns(r, dense=True),
        }))
    return Table.concat(parts, _DENSE)


_PROFILE = ["variant", "force_N", "element", "s_start_over_L", "s_end_over_L", "max_stress_MPa",
            "stress_over_yield"]


def stress_profile_table(variants) -> Table:
    """Peak stress of every element along side AB (the load path from A to B) at every requested load.

    Columns: variant, force_N, element, s_start_over_L, s_end_over_L (the element's ends as arc length over
    the side length: A at 0, B at 1 [-]), max_stress_MPa, stress_over_yield.
    """
    parts = []
    for v in variants:
        r = v.result
        s = np.asarray(r.mesh.s, dtype=float)
        k, m = r.element_stress_Pa.shape
        if s.size != m + 1:  # full model: one side's positions repeat per side
            s = np.linspace(0.0, 1.0, m + 1)
        stress = r.element_stress_Pa.reshape(-1)
        parts.append(Table({
            "variant": [v.label] * (k * m), "force_N": np.repeat(np.asarray(r.force_N, dtype=float), m),
            "element": np.tile(np.arange(m), k), "s_start_over_L": np.tile(s[:-1], k),
            "s_end_over_L": np.tile(s[1:], k), "max_stress_MPa": from_si(stress, "MPa"),
            "stress_over_yield": stress / r.design.material.yield_strength_Pa,
        }))
    return Table.concat(parts, _PROFILE)


_VARIANTS = ["variant", "status", "reason", "source", "aliases", "name", "description", "section_modulus",
             "section_modulus_used", "effective_modulus_GPa"]
_MATERIAL = ["material", "youngs_modulus_GPa", "poisson_ratio", "yield_strength_MPa", "density_kg_per_m3",
             "corner_offsets", "corner_offset_A_mm", "corner_offset_B_mm"]


def variants_table(comparison) -> Table:
    """The inputs: every variant's design in user units (rejected ones too, with the reason).

    Columns: variant, status, reason, source, aliases, name, description, section_modulus,
    section_modulus_used, effective_modulus_GPa, then the designs' labelled parameters
    (:meth:`vsu.design.model.Design.labelled_parameters`, each key once: for a rhombus side_length_mm,
    half_angle_deg, thickness_mm, corner_thickness_mm, taper_length_fraction, taper_exponent,
    fillet_radius_mm, width_mm), then material, youngs_modulus_GPa, poisson_ratio, yield_strength_MPa,
    density_kg_per_m3, corner_offsets (the rule) and the rigid lengths it gives at A/C and B/D,
    corner_offset_A_mm, corner_offset_B_mm.
    """
    from ..design.rhombus.offsets import corner_offsets

    geometry = [key for key, _, _ in parameter_columns(v.design for v in comparison.variants)]
    names = [*_VARIANTS, *geometry, *_MATERIAL]
    rows = []
    for v in comparison.variants:
        row = dict.fromkeys(names)
        row.update(variant=v.label, status=v.status, reason=v.reason, source=display_path(v.source),
                   aliases=";".join(display_path(a) for a in v.aliases))
        d = v.design
        if d is not None:
            m = d.material
            row.update(name=d.name, description=d.description, section_modulus=d.section_modulus,
                       section_modulus_used=d.section_modulus_used,
                       effective_modulus_GPa=from_si(d.effective_modulus_Pa, "GPa"), material=m.name,
                       youngs_modulus_GPa=from_si(m.youngs_modulus_Pa, "GPa"),
                       poisson_ratio=m.poisson_ratio, yield_strength_MPa=from_si(m.yield_strength_Pa, "MPa"),
                       density_kg_per_m3=m.density_kg_per_m3)
            row.update({p.name: p.value for p in d.labelled_parameters()})
            off = corner_offsets(d)
            row.update(corner_offsets=off.rule, corner_offset_A_mm=from_si(off.acute_m, "mm"),
                       corner_offset_B_mm=from_si(off.obtuse_m, "mm"))
        rows.append(row)
    columns = {c: [r[c] for r in rows] for c in names}
    for c in names[9:]:
        if c not in ("material", "corner_offsets"):
            columns[c] = np.array([math.nan if x is None else float(x) for x in columns[c]], dtype=float)
    return Table(columns)


def comparison_table(comparison, rank_by: str | None = None, joint=None) -> Table:
    """The ranked comparison table (user units in the column names), its columns in the groups of
    :data:`vsu.report.column_groups.COMPARISON_GROUPS` (identity, law, stiffness, strength, fatigue, notch,
    joint, part): :func:`vsu.report.serialise.metrics_row`'s, the fatigue assessment's and the model's
    (width_model, discretisation, max_stiffness_error_estimate_percent) columns; with
    ``joint`` (variant label -> (k_min, k_max) [N m/rad] at the joint's reference pose) also
    joint_k_min_Nm_per_rad and joint_k_max_Nm_per_rad."""
    metric_cols = metrics_columns()
    rows = []
    for i, v in enumerate(comparison.ranked(rank_by), start=1):
        d = v.design
        row = {"rank": i if v.ok else None, "variant": v.label, "status": v.status, "reason": v.reason,
               "source": display_path(v.source), "material": d.material.name if d else "",
               "section_modulus": d.section_modulus_used if d else ""}
        m = metrics_row(v.metrics) if v.metrics is not None else {}
        for c in metric_cols:
            row[c] = m.get(c)
        rows.append(row)
    names = ["rank", "variant", "status", "reason", "source", "material", "section_modulus", *metric_cols]
    columns = {c: [r[c] for r in rows] for c in names}
    for c in metric_cols:  # numbers as floats (NaN for a rejected variant), flags as booleans
        if c not in ("yields", "meets_safety_factor"):
            columns[c] = np.array([math.nan if x is None else float(x) for x in columns[c]], dtype=float)
        else:
            columns[c] = [None if x is None else bool(x) for x in columns[c]]
    if joint is not None:
        columns["joint_k_min_Nm_per_rad"] = np.array([joint.get(v, (math.nan, math.nan))[0]
                                                      for v in columns["variant"]], dtype=float)
        columns["joint_k_max_Nm_per_rad"] = np.array([joint.get(v, (math.nan, math.nan))[1]
                                                      for v in columns["variant"]], dtype=float)
    _fatigue_columns(columns, comparison.ranked(rank_by))  # issue 12: after every earlier column
    columns["corner_offsets"] = [v.design.corner_offsets if v.design else ""
                                 for v in comparison.ranked(rank_by)]
    _model_columns(columns, comparison.ranked(rank_by))
    return Table({c: columns[c] for c in group_order(columns)})


def _model_columns(columns: dict, variants) -> None:
    """The model each variant's numbers come from: width_model, discretisation and the largest
    discretisation error estimate of k over the loads [%] (empty without extrapolation or a result)."""
    res = [v.result for v in variants]
    columns["width_model"] = [r.model_name if r is not None else "" for r in res]
    columns["discretisation"] = [r.discretisation if r is not None else "" for r in res]
    columns["max_stiffness_error_estimate_percent"] = np.array(
        [float(np.max(100 * r.stiffness_error_estimate_N_per_m / r.stiffness_N_per_m))
         if r is not None and r.extrapolation is not None else math.nan for r in res], dtype=float)


def fatigue_table(items) -> Table:
    """Fatigue assessments, one row each: ``items`` are (variant label, FatigueAssessment or None); columns
    variant, stress_measure and :func:`vsu.report.serialise.fatigue.fatigue_row`'s (units in the names).
    """
    columns: dict = {"variant": [label for label, _ in items]}
    columns["stress_measure"] = [fa.stress_measure if fa is not None else "" for _, fa in items]
    _fill_fatigue(columns, [fa for _, fa in items])
    return Table(columns)


def width_table(wc) -> Table:
    """The width correction (:class:`~vsu.analysis.flexure.width.WidthCorrection`), one row per report load
    (``vsu characterise --width-model plate-strip --out``: <name>_width.csv)."""
    from .serialise.width import WIDTH_COLUMNS, width_rows

    rows = width_rows(wc)
    return Table({c: [r[c] for r in rows] if c in ("within_validity", "width_model")
                  else np.array([r[c] for r in rows], dtype=float) for c in WIDTH_COLUMNS})


def _fill_fatigue(columns: dict, assessments) -> None:
    rows = [fatigue_row(fa) if fa is not None else {} for fa in assessments]
    for c in fatigue_columns():
        values = [r.get(c) for r in rows]
        if c in FATIGUE_FLAG_COLUMNS:
            columns[c] = [None if x is None else bool(x) for x in values]
        elif c in FATIGUE_TEXT_COLUMNS:
            columns[c] = ["" if x is None else str(x) for x in values]
        else:
            columns[c] = np.array([math.nan if x is None else float(x) for x in values], dtype=float)


def _fatigue_columns(columns: dict, variants) -> None:
    """Append the stress measure and the fatigue assessment's columns (issue 12) to a comparison table."""
    columns["stress_measure"] = [v.result.stress_measure if v.ok else "" for v in variants]
    _fill_fatigue(columns, [v.fatigue for v in variants])


def table1_table(results: dict) -> Table:
    """Table 1 reproduced, paper tensions beside ours in both D_x modes, one row per (law, case).

    Parameters
    ----------
    results : dict
        Law label (``"eq1"``, ``"reference_fit"``) -> :class:`vsu.joint.Table1Result` run with both D_x
        models (``"exact"``: the correct derivative; ``"paper"``: the printed eq. (33)).

    Columns: law, case, torque_Nm, angle_rad, angle_deg, k_des_Nm_per_rad, t1_paper_N, t2_paper_N (the
    paper's Table 1), tau_of_paper_tensions_Nm, then for each D_x model m (``exact``, ``paper``: the values
    of ``--dx``) ours: t1_dx_<m>_N, t2_dx_<m>_N, d_t1_dx_<m>_N, d_t2_dx_<m>_N (ours minus the paper's),
    max_abs_diff_dx_<m>_N, n_feasible_dx_<m>, K_check_dx_<m>_Nm_per_rad,
    K_of_paper_tensions_dx_<m>_Nm_per_rad.
    """
    rows = []
    for label, res in results.items():
        for c in res.cases:
            row = {"law": label, "case": c.case, "torque_Nm": float(c.torque_Nm), "angle_rad": c.angle_rad,
                   "angle_deg": from_si(c.angle_rad, "deg"), "k_des_Nm_per_rad": c.k_des_Nm_per_rad,
                   "t1_paper_N": c.t1_paper_N, "t2_paper_N": c.t2_paper_N,
                   "tau_of_paper_tensions_Nm": c.tau_of_paper_tensions_Nm}
            for model in ("exact", "paper"):
                tag = f"dx_{model}"
                f = c.fit(model)
                row.update({f"t1_{tag}_N": f.t1_N, f"t2_{tag}_N": f.t2_N, f"d_t1_{tag}_N": f.d_t1_N,
                            f"d_t2_{tag}_N": f.d_t2_N, f"max_abs_diff_{tag}_N": f.max_abs_diff_N,
                            f"n_feasible_{tag}": int(f.n_feasible),
                            f"K_check_{tag}_Nm_per_rad": f.K_check_Nm_per_rad,
                            f"K_of_paper_tensions_{tag}_Nm_per_rad": f.K_of_paper_tensions_Nm_per_rad})
            rows.append(row)
    names = list(rows[0]) if rows else ["law", "case"]
    columns = {}
    for c in names:
        values = [r[c] for r in rows]
        numeric = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in values)
        columns[c] = (np.array(values, dtype=float) if numeric and not c.startswith("n_feasible")
                      else values)
    return Table(columns)


def stiffness_map_table(m) -> Table:
    """A :class:`vsu.analysis.joint.StiffnessMap` in long format: angle_rad, torque_Nm, k_min_Nm_per_rad,
    k_max_Nm_per_rad (NaN where no tension pair within the limits balances the torque)."""
    a, t = np.meshgrid(m.angles_rad, m.torques_Nm, indexing="ij")
    return Table({"angle_rad": a.ravel(), "torque_Nm": t.ravel(),
                  "k_min_Nm_per_rad": m.k_min_Nm_per_rad.ravel(),
                  "k_max_Nm_per_rad": m.k_max_Nm_per_rad.ravel()})


_JOINT = ["law", "dx_model", "angle_rad", "angle_deg", "torque_Nm", "k_min_Nm_per_rad", "k_max_Nm_per_rad",
          "k_ratio"]


def joint_map_table(maps: dict) -> Table:
    """Achievable joint stiffness over pose and torque, one block per law (long format).

    Parameters
    ----------
    maps : dict
        Law label -> :class:`vsu.joint.StiffnessMap`.

    Columns: law, dx_model, angle_rad, angle_deg, torque_Nm, k_min_Nm_per_rad, k_max_Nm_per_rad,
    k_ratio (k_max / k_min); empty where no tension pair within the limits balances the torque.
    """
    parts = []
    for label, m in maps.items():
        f = stiffness_map_table(m)
        n = len(f)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = f["k_max_Nm_per_rad"] / f["k_min_Nm_per_rad"]
        parts.append(Table({"law": [label] * n, "dx_model": [m.dx_model] * n, "angle_rad": f["angle_rad"],
                            "angle_deg": from_si(f["angle_rad"], "deg"), "torque_Nm": f["torque_Nm"],
                            "k_min_Nm_per_rad": f["k_min_Nm_per_rad"],
                            "k_max_Nm_per_rad": f["k_max_Nm_per_rad"], "k_ratio": ratio}))
    return Table.concat(parts, _JOINT)


def joint_variants_table(maps: dict, safety: dict | None = None) -> Table:
    """Achievable joint stiffness over pose for each variant's fitted law (long format).

    Parameters
    ----------
    maps : dict
        Variant label -> :class:`vsu.joint.StiffnessMap`.
    safety : dict, optional
        Variant label -> (its minimum safety factor against yield at t_max, the required one); adds the
        columns ``min_safety_factor``, ``yields`` and ``meets_safety_factor`` (the law of a flexure that
        yields is not one it can keep).

    Columns: variant, dx_model, angle_rad, angle_deg, torque_Nm, k_min_Nm_per_rad, k_max_Nm_per_rad
    [, min_safety_factor, yields, meets_safety_factor].
    """
    base = joint_map_table(maps)
    columns = {("variant" if c == "law" else c): base[c] for c in _JOINT if c != "k_ratio"}
    if safety is not None:
        sf = np.array([safety.get(v, (math.nan, math.nan))[0] for v in columns["variant"]], dtype=float)
        required = np.array([safety.get(v, (math.nan, math.nan))[1] for v in columns["variant"]], dtype=float)
        columns.update(min_safety_factor=sf, yields=sf < 1.0, meets_safety_factor=sf >= required)
    return Table(columns)


def _frame(builder):
    def frame(*args, **kwargs):
        return builder(*args, **kwargs).to_frame()

    name = builder.__name__.removesuffix("_table") + "_frame"
    frame.__name__ = frame.__qualname__ = name
    frame.__doc__ = f"As :func:`{builder.__name__}`, as a pandas DataFrame.\n\n" + (builder.__doc__ or "")
    return frame


characterisation_points_frame = _frame(characterisation_points_table)
characterisation_dense_frame = _frame(characterisation_dense_table)
points_frame = _frame(points_table)
dense_frame = _frame(dense_table)
stress_profile_frame = _frame(stress_profile_table)
variants_frame = _frame(variants_table)
comparison_frame = _frame(comparison_table)
table1_frame = _frame(table1_table)
joint_map_frame = _frame(joint_map_table)
joint_variants_frame = _frame(joint_variants_table)
stiffness_map_frame = _frame(stiffness_map_table)
