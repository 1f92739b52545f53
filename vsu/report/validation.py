"""``vsu validate``: its tables (CSV, units in the headers), its text, and its files written as one folder
transaction (:mod:`vsu.output`)."""

from __future__ import annotations

import os
from pathlib import Path

from ..analysis.continuum.validate import Validation
from ..design.model import Design
from ..output import FolderOutput
from ..units import from_si
from .csvfile import Table, write_table
from .filenames import safe_stem
from .serialise import json_text, to_dict
from .serialise.validation import validation_columns

__all__ = ["validation_table", "validation_stress_table", "validation_text", "validation_files",
           "validation_output", "write_validation"]

PLACES = (("A", "corner_A"), ("B", "corner_B"), ("mid", "mid_side"))


def validation_table(v: Validation) -> Table:
    """One row per load: force_N, k and elongation of the beam and the continuum, their differences [%],
    within_tolerance, and the models: the beam's discretisation and width model, the continuum's load
    introduction (with its measured sensitivity) and stencil."""
    n = len(v.loads_N)
    return Table({
        **validation_columns(v),
        "within_tolerance": [bool(max(abs(a), abs(b)) <= v.tolerance_percent)
                             for a, b in zip(v.stiffness_difference_percent, v.elongation_difference_percent,
                                             strict=True)],
        "beam_discretisation": [v.beam.discretisation] * n,
        "beam_width_model": ["none" if v.width is None else "plate-strip"] * n,
        "load_introduction": [v.load_introduction_text.removeprefix("load introduction: ")] * n,
        "continuum_stencil": [v.stencil_text.removeprefix("continuum k: ")] * n,
    })


def validation_stress_table(v: Validation) -> Table:
    """One row per place (A, B, mid) and load: the continuum's peak stresses [MPa], the beam's nominal
    stress there [MPa] and their ratio (the stress concentration factor at A and B)."""
    st = v.stress
    cols: dict[str, list] = {k: [] for k in ("place", "s_over_L", "force_N", "max_principal_MPa",
                                             "min_principal_MPa", "von_mises_MPa", "nominal_MPa",
                                             "peak_over_nominal")}
    if st is None:
        return Table(cols)
    for label, attr in PLACES:
        p = getattr(st, attr)
        for i, t in enumerate(st.loads_N):
            cols["place"].append(label)
            cols["s_over_L"].append(float(p.section_s))
            cols["force_N"].append(float(t))
            cols["max_principal_MPa"].append(float(from_si(p.max_principal_Pa[i], "MPa")))
            cols["min_principal_MPa"].append(float(from_si(p.min_principal_Pa[i], "MPa")))
            cols["von_mises_MPa"].append(float(from_si(p.von_mises_Pa[i], "MPa")))
            cols["nominal_MPa"].append(float(from_si(p.nominal_Pa[i], "MPa")))
            cols["peak_over_nominal"].append(float(p.ratio[i]))
    return Table(cols)


def validation_text(v: Validation) -> str:
    """The terminal's table: per load, k and elongation of both models and the differences; the stresses."""
    d = v.deck
    lines = [f"{v.design.name}: beam model ({v.beam.discretisation}, "
             f"{v.beam.section_modulus} modulus, corner offsets {v.beam.corner_offsets.rule}, width model "
             f"{'none' if v.width is None else 'plate-strip'}) "
             f"against the CalculiX {v.model} continuum ({d.mesh_name} "
             f"mesh, {d.n_elements} {d.element}, fillets r = "
             f"{from_si(v.design.geometry.fillet_radius_m, 'mm'):g} mm; "
             f"ccx {v.run.seconds:.1f} s)",
             f"{'t [N]':>7} {'k beam [N/m]':>13} {'k ccx [N/m]':>13} {'dk [%]':>8} {'delta beam [mm]':>16} "
             f"{'delta ccx [mm]':>15} {'d delta [%]':>11}"]
    rows = zip(v.loads_N, v.beam_stiffness_N_per_m, v.continuum_stiffness_N_per_m,
               v.stiffness_difference_percent, v.beam_elongation_m, v.continuum_elongation_m,
               v.elongation_difference_percent, strict=True)
    for t, kb, kc, dk, db, dc, dd in rows:
        lines.append(f"{t:7.6g} {kb:13.6g} {kc:13.6g} {dk:+8.3f} {from_si(db, 'mm'):16.6g} "
                     f"{from_si(dc, 'mm'):15.6g} {dd:+11.3f}")
    lines += [v.load_introduction_text, v.stencil_text]
    verdict = "within" if v.within_tolerance else "BEYOND"
    lines.append(f"largest |difference| {v.max_abs_difference_percent:.3g} %: {verdict} the tolerance of "
                 f"{v.tolerance_percent:g} %")
    st = v.stress
    if st is not None:
        t = st.loads_N[-1]
        lines.append(f"stress at {t:g} N ({st.source}; nominal: the beam's |N|/A + 6|M|/(w h^2) at the "
                     "section where the inner edge leaves the corner):")
        lines.append(f"{'place':>6} {'s/L':>7} {'sigma_1 [MPa]':>14} {'sigma_3 [MPa]':>14} "
                     f"{'von Mises [MPa]':>16} {'nominal [MPa]':>14} {'peak/nominal':>13}")
        for label, attr in PLACES:
            p = getattr(st, attr)
            lines.append(f"{label:>6} {p.section_s:7.4f} {from_si(p.max_principal_Pa[-1], 'MPa'):14.1f} "
                         f"{from_si(p.min_principal_Pa[-1], 'MPa'):14.1f} "
                         f"{from_si(p.von_mises_Pa[-1], 'MPa'):16.1f} "
                         f"{from_si(p.nominal_Pa[-1], 'MPa'):14.1f} {p.ratio[-1]:13.3f}")
        lines.append(f"stress concentration factors: Kt_A = {st.kt_A:.3f}, Kt_B = {st.kt_B:.3f}")
    return "\n".join(lines)


def validation_files(design: Design, model: str) -> tuple[str, str, str]:
    """``vsu validate --out``: ``<name>_validation_<2d|3d>.csv``, ``..._stress.csv`` and ``....json``."""
    stem = f"{safe_stem(design.name)}_validation_{model}"
    return (f"{stem}.csv", f"{stem}_stress.csv", f"{stem}.json")


def validation_output(design: Design, model: str, out_dir: str | os.PathLike) -> FolderOutput:
    """The output folder of ``vsu validate --out`` (other files in it are kept)."""
    return FolderOutput(out_dir, validation_files(design, model), field="out_dir")


def write_validation(v: Validation, out_dir: str | os.PathLike) -> list[Path]:
    """Write :func:`validation_files`, all or nothing; return their paths."""
    names = validation_files(v.design, v.model)
    paths = [Path(out_dir) / n for n in names]
    with validation_output(v.design, v.model, out_dir).transaction() as tmp:
        write_table(validation_table(v), tmp / names[0])
        write_table(validation_stress_table(v), tmp / names[1])
        (tmp / names[2]).write_text(json_text(to_dict(v, written=paths)) + "\n", encoding="utf-8")
    return paths
