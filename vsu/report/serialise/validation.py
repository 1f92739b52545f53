"""``vsu validate --json``: the beam model beside the continuum at each load, and the continuum's stresses."""

from __future__ import annotations

import numpy as np

from ...analysis.continuum.stress import ContinuumStress, SectionPeaks
from ...analysis.continuum.validate import LOAD_INTRODUCTION, STENCIL, Validation
from ...units import from_si
from .base import finite_or_none, to_dict
from .results import offsets_dict

__all__ = ["validation_columns"]


def validation_columns(v: Validation) -> dict[str, np.ndarray]:
    """The comparison per load in user units, shape (n,) each: the columns of ``vsu validate``'s CSV and the
    keys of its ``--json`` points."""
    return {
        "force_N": np.asarray(v.loads_N, dtype=float),
        "beam_stiffness_N_per_m": np.asarray(v.beam_stiffness_N_per_m, dtype=float),
        "continuum_stiffness_N_per_m": np.asarray(v.continuum_stiffness_N_per_m, dtype=float),
        "stiffness_difference_percent": np.asarray(v.stiffness_difference_percent, dtype=float),
        "beam_elongation_mm": from_si(np.asarray(v.beam_elongation_m, dtype=float), "mm"),
        "continuum_elongation_mm": from_si(np.asarray(v.continuum_elongation_m, dtype=float), "mm"),
        "elongation_difference_percent": np.asarray(v.elongation_difference_percent, dtype=float),
    }


@to_dict.register
def _(peaks: SectionPeaks) -> dict:
    """One place's peak stresses per load (MPa) and their ratio to the beam's nominal stress there."""
    return {"s_over_L": peaks.section_s,
            "max_principal_MPa": [float(from_si(v, "MPa")) for v in peaks.max_principal_Pa],
            "min_principal_MPa": [float(from_si(v, "MPa")) for v in peaks.min_principal_Pa],
            "von_mises_MPa": [float(from_si(v, "MPa")) for v in peaks.von_mises_Pa],
            "nominal_MPa": [float(from_si(v, "MPa")) for v in peaks.nominal_Pa],
            "peak_over_nominal": [finite_or_none(float(v)) for v in peaks.ratio]}


@to_dict.register
def _(st: ContinuumStress) -> dict:
    """The continuum's stresses: ``kt_A``, ``kt_B`` (at the largest load), then per place and load."""
    return {"source": st.source, "fillet_radius_mm": from_si(st.fillet_radius_m, "mm"),
            "loads_N": [float(t) for t in st.loads_N], "kt_A": st.kt_A, "kt_B": st.kt_B,
            "nominal": "beam model |N|/A + 6|M|/(w h^2) at the section where the inner edge leaves the "
                       "corner (the fillet's tangent point)",
            "corner_A": to_dict(st.corner_A), "corner_B": to_dict(st.corner_B),
            "mid_side": to_dict(st.mid_side),
            "stress_concentration": to_dict(st.stress_concentration)}


@to_dict.register
def _(v: Validation, written=None) -> dict:
    """``vsu validate --json``: settings, the comparison per load (``points``), ``stress``, ``warnings``."""
    deck = v.deck
    cols = validation_columns(v)
    pts = [{key: float(c[i]) for key, c in cols.items()} for i in range(len(v.loads_N))]
    out = {
        "design": to_dict(v.design),
        "continuum": v.model,
        "mesh": deck.mesh_name,
        "element": deck.element,
        "n_nodes": deck.n_nodes,
        "n_elements": deck.n_elements,
        "ccx_steps": len(deck.schedule.steps_N),
        "ccx_seconds": v.run.seconds,
        "loads_N": [float(t) for t in v.loads_N],
        "stencil_spacing_N": list(deck.schedule.spacing_N),
        "stencil": {**STENCIL, "loads_N": [list(x) for x in deck.schedule.stencils_N],
                    "text": v.stencil_text},
        "load_introduction": {**LOAD_INTRODUCTION, "text": v.load_introduction_text},
        "beam": {"model": v.beam.model, "elements_per_side": v.beam.elements_per_side,
                 "discretisation": v.beam.discretisation,
                 "section_modulus": v.beam.section_modulus,
                 **offsets_dict(v.beam.corner_offsets),
                 "width_model": "none" if v.width is None else "plate-strip",
                 "effective_modulus_GPa": from_si(v.beam.effective_modulus_Pa, "GPa")},
        "tolerance_percent": v.tolerance_percent,
        "max_abs_difference_percent": v.max_abs_difference_percent,
        "within_tolerance": v.within_tolerance,
        "points": pts,
        "stress": None if v.stress is None else to_dict(v.stress),
        "warnings": list(v.warnings),
    }
    if written is not None:
        out["written"] = [str(p) for p in written]
    return out
