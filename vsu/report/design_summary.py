"""What ``vsu design`` prints and writes: the ranked candidates of a requirement, the recommended part and
the frontier, as text, JSON and design files. Every margin names the stress it is on."""

from __future__ import annotations

import math

from ..analysis.strength.fatigue import SURFACE_STRESS
from ..analysis.studies.design_search import CHECKS
from ..design.catalogue import available_materials
from ..design.schema import dump_design_toml

__all__ = ["FILES", "OWNED", "RANKING_RULE", "candidate_name", "candidate_file", "summary_dict",
           "design_summary_text", "what_would_relax"]

#: the files every ``--out`` folder holds (and the candidates' design files beside them)
FILES = ("summary.json", "frontier.csv", "frontier.pdf")
#: the names a previous run may have left: replaced, not kept
OWNED = tuple(f"{m}_{n}.toml" for m in available_materials() for n in range(1, 9))
RANKING_RULE = ("a candidate that meets every requirement ranks above every one whose fatigue is not "
                "assessed (no data for the cycles), and those above every one that misses any, whatever "
                "the key; those that meet it by the objective, smallest first; those that miss by how far "
                "they miss (the largest check ratio over 1), nearest first")


def candidate_name(c) -> str:
    """The design file of a candidate: ``<material>_<units>.toml``."""
    return f"{c.material}_{c.units_in_series}.toml"


def candidate_file(c, command: str, requirement: str = "the requirement") -> tuple[str, str]:
    """(file name, design file text) of a candidate: one unit, or a ``rhombus_stack`` of n; provenance the
    command and the result."""
    from ..design.rhombus.stack import stack_of

    e = c.evaluation
    verdict = "meets the requirement" if c.meets_requirement else f"MISSES the requirement ({c.binding})"
    n = c.units_in_series
    desc = (f"{c.material} ({c.process}), " + (f"{n} identical units in series" if n > 1 else "one unit")
            + f", found by vsu design for {requirement}: {verdict}")
    prov = (f"{command}: {c.message}; checks (demand / capacity, met at <= 1): "
            + ", ".join(f"{k} {v:.4g}" for k, v in e.ratios.items())
            + f"; {c.evaluations} evaluations; margins on the {SURFACE_STRESS} for the notch and fatigue")
    d = c.design.with_changes(name=f"{c.material}_{n}", description=desc, provenance=prov)
    return candidate_name(c), dump_design_toml(stack_of(d, n) if n > 1 else d)


def what_would_relax(req, c) -> list[str]:
    """The requirement values at which candidate ``c`` (its checks as found) would meet: one per missed
    check, all together (the design as it is; every other check as it is)."""
    m, ratios = c.margins, c.evaluation.ratios
    if c.evaluation.error:
        return []
    env = m.get("unit_envelope_mm") or [math.nan, math.nan]
    said = {
        "law": lambda: (f"a law tolerance of {100 * m['law_error_max']:.3g} % "
                        f"(is {100 * req.law.tolerance:g} %)"),
        "static": lambda: (f"a static safety factor of {m['static_safety_factor']:.3g} "
                           f"(is {req.static.safety_factor:g})"),
        "notch": lambda: (f"a notch peak of {m['notch_peak_MPa'] / m['yield_MPa']:.3g} x yield allowed "
                          f"(is {req.static.notch_limit:g})"),
        "fatigue": lambda: (f"a fatigue safety factor of {m['fatigue_safety_factor']:.3g} "
                            f"(is {req.service.fatigue_safety_factor:g})"),
        "envelope_x": lambda: (f"a unit {env[0]:.1f} mm long along the wire (is "
                               f"{1e3 * req.envelope.per_unit_m[0]:g} mm)"),
        "envelope_y": lambda: f"a unit {env[1]:.1f} mm across (is {1e3 * req.envelope.per_unit_m[1]:g} mm)",
        "along_wire": lambda: (f"{m['stack_length_mm']:.1f} mm along the wire for the stack (is "
                               f"{1e3 * req.envelope.along_wire_m:g} mm)"),
    }
    out = [said[k]() for k, v in ratios.items() if 1.0 + 1e-9 < v < 1e3 and k in said]
    if not m.get("fatigue_assessed", True):
        out.append(f"fatigue data of the material for {req.service.cycles:.3g} cycles "
                   f"({m.get('fatigue_not_assessed_because') or 'none cited'})")
    return out


def _finite(x):
    return None if isinstance(x, float) and not math.isfinite(x) else x


def _candidate(c, files: dict, req) -> dict:
    m = {k: _finite(v) for k, v in c.margins.items()}
    return {"material": c.material, "process": c.process, "units_in_series": c.units_in_series,
            "meets_requirement": c.meets_requirement, "binding": c.binding, "objective": _finite(
                c.evaluation.objective), "margins": m, "message": c.message,
            "design_file": files.get(id(c)), "evaluations": c.evaluations,
            "what_would_relax": [] if c.meets_requirement else what_would_relax(req, c),
            "geometry": {k: _finite(v) for k, v in _geometry(c.design).items()}}


def _geometry(d) -> dict:
    g = d.geometry
    return {"side_length_mm": g.side_length_m * 1e3, "half_angle_deg": math.degrees(g.half_angle_rad),
            "thickness_mm": g.thickness_m * 1e3, "corner_thickness_mm": g.corner_thickness_used_m * 1e3,
            "taper_length_fraction": g.taper_length_fraction, "width_mm": g.width_m * 1e3,
            "fillet_radius_mm": g.fillet_radius_m * 1e3}


def summary_dict(study, files: dict | None = None) -> dict:
    """``{"requirement", "recommended", "candidates", ...}``: the JSON of ``vsu design``."""
    files = files or {}
    rec = study.recommended
    return {"requirement": study.requirement.as_dict(), "objective": study.objective,
            "ranking_rule": RANKING_RULE, "checks": CHECKS, "stress": SURFACE_STRESS,
            "topologies": study.topology_note, "seed": study.seed, "evaluations": study.evaluations,
            "recommended": None if rec is None else _candidate(rec, files, study.requirement),
            "candidates": [_candidate(c, files, study.requirement) for c in study.candidates]}


def _num(x, fmt: str) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, fmt)


def design_summary_text(study, files: dict, out: str | None) -> str:
    """The ranked table, the recommendation (or why there is none) and the ranking rule."""
    req = study.requirement
    lo, hi = req.service.tension_cycle_N
    lines = [f"vsu design: requirement {req.name!r} ({req.source}): law within {100 * req.law.tolerance:g} % "
             f"over {req.law.tension_range_N[0]:g}..{req.law.tension_range_N[1]:g} N; static safety factor "
             f"{req.static.safety_factor:g}; notch peak below {req.static.notch_limit:g} x yield; fatigue "
             f"safety factor {req.service.fatigue_safety_factor:g} for {req.service.cycles:.3g} cycles of "
             f"{lo:g}..{hi:g} N; objective {study.objective}",
             f"notch and fatigue margins on the {SURFACE_STRESS}; {study.topology_note}",
             "",
             f"{'#':>2} {'material':<28} {'n':>2} {'meets':<5} {'binding':<11} {'law %':>6} {'SF':>5} "
             f"{'notch/y':>7} {'n_f':>5} {'length mm':>9} {'mass g':>8}"]
    for i, c in enumerate(study.candidates, start=1):
        m = c.margins
        mass = 1e3 * m["mass_kg"] if m.get("mass_kg") is not None else None
        meets = "yes" if c.meets_requirement else "NO"
        lines.append(f"{i:>2} {c.material[:28]:<28} {c.units_in_series:>2} {meets:<5} {c.binding:<11} "
                     f"{_num(100 * m.get('law_error_max', math.nan), '6.3f'):>6} "
                     f"{_num(m.get('static_safety_factor'), '5.2f'):>5} "
                     f"{_num(m.get('notch_ratio'), '7.3f'):>7} "
                     f"{_num(m.get('fatigue_safety_factor'), '5.2f'):>5} "
                     f"{_num(m.get('stack_length_mm'), '9.1f'):>9} {_num(mass, '8.1f'):>8}")
    rec = study.recommended
    lines.append("")
    if rec is not None:
        lines.append(f"recommended: {rec.material}, {rec.units_in_series} in series ({rec.process})"
                     + (f": {files[id(rec)]}" if id(rec) in files else ""))
    else:
        first = study.candidates[0] if study.candidates else None
        lines.append("NO DESIGN MEETS THE REQUIREMENT" + (f"; the nearest: {first.message}" if first else ""))
        relax = what_would_relax(req, first) if first is not None else []
        if relax:
            lines.append("it would meet with " + "; ".join(relax) + " (the design as found)")
        searched = sorted({c.units_in_series for c in study.candidates})
        lines.append(f"units in series searched: {', '.join(map(str, searched))} (more with "
                     "--units-in-series; frontier.csv and frontier.pdf with --out: n_f, length and mass "
                     "against n)")
    not_assessed = sorted({c.material for c in study.candidates
                           if not c.margins.get("fatigue_assessed", True)})
    if not_assessed:
        lines.append("fatigue not assessed (no cited fatigue figure for the required cycles): "
                     + ", ".join(not_assessed))
    lines.append(f"ranking: {RANKING_RULE}")
    if out:
        lines.append(f"written: {out}/ ({len(files)} design files, summary.json, frontier.csv, frontier.pdf)")
    return "\n".join(lines)
