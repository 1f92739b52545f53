"""Every text the product prints on the terminal: the tables and summaries of the CLI. Lengths in mm,
stresses in MPa, stiffnesses in N/m or kN/m, joint stiffness in N m/rad (each header says which); the
text of the PDF's pages is :mod:`vsu.report.page_text`, the shared spellings :mod:`vsu.report.formatting`.
"""

from __future__ import annotations

import math

from ..analysis.strength.fatigue import CRITERIA
from ..analysis.studies.metrics import RANKINGS, check_rank_by
from ..analysis.studies.ranking import RULE
from ..paths import display_path
from ..units import from_si
from .formatting import DX_TEXT, describe_law, law_text, num, reference_name, table_lines, wrap

__all__ = ["characterisation_text", "comparison_text", "comparison_rows", "COMPARISON_COLUMNS", "swtd_text",
           "table1_text", "summary_text", "calibration_text", "deck_text", "ccx_text", "solid_text",
           "continuum_deck_text", "continuum_run_text",
           "safety_text", "fit_text", "sweep_text", "width_text"]


def safety_text(check) -> str:
    """One line on a :class:`~vsu.analysis.strength.safety.SafetyCheck`: the smallest safety factor, the
    stress
    behind it, the requirement and the verdict."""
    head = (f"min safety factor {check.min_safety_factor:.3f} ({check.stress_text()}); required "
            f"{check.required:g}: ")
    if check.meets:
        margin = 100 * (check.min_safety_factor / check.required - 1.0)
        return head + f"meets it (margin {margin:.1f} %)" + (" - ALMOST NO MARGIN" if check.marginal else "")
    first = (f", first yields at t = {check.first_yield_N:.0f} N" if math.isfinite(check.first_yield_N)
             else "")
    return head + ("YIELDS" if check.yields else "FAILS the requirement") + first


def fit_text(fit) -> str:
    """``fit: k_v = ... N/m (R^2 = ..., max deviation ... % over n points)``, or what R^2 is worth."""
    head = f"fit: {law_text(fit)}"
    if fit.judged:
        return (f"{head} (R^2 = {fit.r2:.6f}, max deviation {100 * fit.max_rel_error:.3f} % over "
                f"{fit.n_points} points)")
    if fit.degrees_of_freedom == 0:
        return f"{head} (R^2 not defined: {fit.n_points} points determine the 3 coefficients exactly)"
    return (f"{head} (R^2 = {fit.r2:.6f}, max deviation {100 * fit.max_rel_error:.3f} % over only "
            f"{fit.n_points} points: say little)")


def offsets_text(off) -> str:
    """One line naming the beam model's rigid corner offsets (:class:`vsu.design.offsets.CornerOffsets`; None:
    a topology without corners)."""
    if off is None:
        return "no rigid corner offsets (a topology without corners)"
    if off.rule == "none":
        return "corner offsets none (sides flexible up to the corner points)"
    return (f"corner offsets {off.rule}: rigid {from_si(off.acute_m, 'mm'):.3f} mm at A/C, "
            f"{from_si(off.obtuse_m, 'mm'):.3f} mm at B/D (inner edges meet at "
            f"{from_si(off.meeting_acute_m, 'mm'):.3f} / {from_si(off.meeting_obtuse_m, 'mm'):.3f} mm)")


def _parameter_text(p) -> str:
    """``mid-side thickness h = 0.3686 mm``: a labelled parameter in its topology's words."""
    unit = "" if p.unit == "-" else f" {p.unit}"
    return f"{p.label} = {p.value:.4g}{unit}"


def characterisation_text(res, ref) -> str:
    """``vsu characterise``: the design, the table at the loads beside eq. (1) (``ref``), fit and figures."""
    d = res.design
    lines = [
        wrap(f"design {d.name} ({d.topology}): "
             + ", ".join(_parameter_text(p) for p in d.labelled_parameters()) + f"; {d.material.name}"),
        f"model {res.model}, {res.elements_per_side} elements per side, "
        f"section modulus {res.section_modulus} "
        f"(E' = {from_si(res.effective_modulus_Pa, 'GPa'):.4g} GPa)",
        offsets_text(res.corner_offsets),
        ("width model plate-strip: k and delta of the part, free edges (Searle / Ashwell plate strip)"
         if res.width_model == "plate-strip" else f"width model {res.model_name}: the plane-strain beam"),
    ]
    ext = res.extrapolation
    if ext is not None:
        err = 100 * res.stiffness_error_estimate_N_per_m / res.stiffness_N_per_m
        lines.append(wrap(f"discretisation: Richardson-extrapolated (order {ext.order}) from "
                          f"{ext.elements_per_side[0]} and {ext.elements_per_side[1]} elements per side; "
                          f"+/-: the error estimate of k_v, at most {err.max():.4f} % ({ext.estimate})"))
    else:
        lines.append(f"discretisation: one mesh of {res.elements_per_side} elements per side, not "
                     "extrapolated: no error estimate (--extrapolate gives one)")
    lines.append("")
    err = res.errors_against(ref)
    req = res.required_safety_factor
    rows = []
    for i, (t, dl, k, e, s, sf) in enumerate(zip(res.force_N, res.elongation_m, res.stiffness_N_per_m, err,
                                                 res.max_stress_Pa, res.safety_factor, strict=True)):
        mark = "yields" if sf < 1.0 else ("" if sf >= req else f"SF < {req:g}")
        rows.append([f"{t:.1f}", f"{from_si(dl, 'mm'):.4f}", f"{k:.1f}", f"{ref.stiffness(t):.1f}",
                     f"{100 * e:.3f}", f"{from_si(s, 'MPa'):.1f}", f"{sf:.2f}"]
                    + ([f"{ext.stiffness_error_N_per_m[i]:.2f}"] if ext is not None else []) + [mark])
    cols = [("t", "[N]", ">"), ("delta", "[mm]", ">"), ("k_v", "[N/m]", ">"), ("eq. (1)", "[N/m]", ">"),
            ("k_v vs eq. (1)", "[%]", ">"), ("sigma", "[MPa]", ">"), ("SF", "[-]", ">")]
    cols += [("+/-", "[N/m]", ">")] if ext is not None else []
    cols += [("", "", "<")]
    lines += table_lines(cols, rows)
    lin = res.linearity
    lines += [
        "",
        fit_text(res.fit),
        f"straight line: R^2 = {lin.r2:.4f}, max deviation {100 * lin.max_deviation:.2f} % of the span",
        f"range k(t_max)/k(t_min) = {res.range:.3f}; "
        f"k at t = 0: {res.zero_load_stiffness_N_per_m:.1f} N/m; "
        f"stored energy at t_max {res.stored_energy_J:.3f} J",
        f"max |deviation| from eq. (1): {100 * abs(err).max():.3f} %",
        safety_text(res.safety),
    ]
    if res.mass_kg is not None:
        lines.append(f"volume {from_si(res.volume_m3, 'mm3'):.1f} mm^3, "
                     f"mass {from_si(res.mass_kg, 'g'):.2f} g, envelope "
                     + " x ".join(f"{from_si(v, 'mm'):.2f}" for v in res.envelope_m) + " mm")
    return "\n".join(lines)


def fatigue_text(fa) -> str:
    """Lines on a :class:`~vsu.analysis.strength.fatigue.FatigueAssessment`: the cycle, the verdict (FAILS in
    capitals), the stresses behind it, the notch and the life."""
    head = (f"fatigue, tension cycle {fa.t_min_N:g}..{fa.t_max_N:g} N ({CRITERIA[fa.criterion]}, "
            f"{fa.stress_measure}): ")
    n = fa.notch
    kt = ("sharp corners: singular notch, no finite Kt" if n.singular else
          f"Kt {n.kt_A:.3f} (A), {n.kt_B:.3f} (B){'' if n.reliable else ' NOT RELIABLE'}")
    lines = []
    if not fa.assessable:
        lines.append(head + f"NOT ASSESSED: {fa.reason}")
    else:
        verdict = "passes" if fa.meets else "FAILS"
        lines.append(head + f"safety factor {fa.fatigue_safety_factor:.3f}, required {fa.required:g}: "
                     f"{verdict}")
        lines.append(f"  at {fa.critical_section}: sigma_m {fa.mean_stress_Pa / 1e6:.1f} MPa, sigma_a "
                     f"{fa.alternating_stress_Pa / 1e6:.1f} MPa (with Kf {fa.kf_A:.3f} at A, {fa.kf_B:.3f} "
                     "at B); "
                     f"S_e {fa.fatigue_strength_Pa / 1e6:.4g} MPa at {fa.fatigue_cycles:.3g} cycles, S_ut "
                     f"{fa.ultimate_tensile_strength_Pa / 1e6:.4g} MPa; life {fa.life_text}")
    peak = ("unbounded (sharp corner)" if n.singular else f"{fa.notch_peak_stress_Pa / 1e6:.0f} MPa")
    yields = " - LOCAL YIELDING at the fillet" if fa.notch_yields else ""
    lines.append(f"  notch: {kt}; peak Kt x nominal at {fa.t_max_N:g} N: {peak} against "
                 f"{fa.yield_strength_Pa / 1e6:.6g} MPa yield{yields}")
    return "\n".join(lines)


def width_text(wc) -> str:
    """The width correction (:class:`~vsu.analysis.flexure.width.WidthCorrection`): k without and with it per
    load,
    the correction in %, Searle's beta and the validity range."""
    rows = [[f"{t:g}", f"{k:.1f}", f"{kw:.1f}", f"{100 * c:+.3f}", f"{b:.3g}", "yes" if ok else "NO"]
            for t, k, kw, c, b, ok in zip(wc.force_N, wc.stiffness_N_per_m, wc.stiffness_width_N_per_m,
                                          wc.correction, wc.searle_beta, wc.within_validity, strict=True)]
    head = [("t", "N", ">"), ("k plane strain", "N/m", ">"), ("k with width", "N/m", ">"),
            ("width", "%", ">"), ("beta max", "", ">"), ("validated", "", "<")]
    return "\n".join([f"width effect ({wc.model}, b/L {wc.width_over_length:.3g}, b/h "
                      f"{wc.width_over_thickness:.3g}; fixed point to {wc.tolerance:g}):",
                      *table_lines(head, rows, indent="  "),
                      f"  {wc.validity_text}"])


#: the columns of :func:`comparison_rows`: (header, unit, align)
COMPARISON_COLUMNS = (
    ("#", "", ">"), ("variant", "", "<"), ("k(t_min)", "[kN/m]", ">"), ("k(t_max)", "[kN/m]", ">"),
    ("range", "[-]", ">"), ("lin dev", "[% span]", ">"), ("vs eq.(1)", "[%]", ">"),
    ("delta(t_max)", "[mm]", ">"), ("sigma", "[MPa]", ">"), ("SF", "[-]", ">"), ("safety", "", "<"),
    ("1st yield", "[N]", ">"), ("mass", "[g]", ">"), ("eta", "[%]", ">"), ("fatigue SF", "[-]", ">"),
    ("fatigue", "", "<"), ("limits", "", "<"),
)


def comparison_rows(comp, rank_by: str | None = None) -> list[list[str]]:
    """The ranked comparison as rows of :data:`COMPARISON_COLUMNS` (characterised variants only)."""
    rows = []
    for i, v in enumerate((v for v in comp.ranked(rank_by) if v.ok), start=1):
        m = v.metrics
        rows.append([
            str(i), v.label, f"{from_si(m.k_t_min_N_per_m, 'kN_per_m'):.2f}",
            f"{from_si(m.k_t_max_N_per_m, 'kN_per_m'):.2f}", f"{m.range:.2f}",
            f"{100 * m.linearity_max_deviation:.2f}", f"{100 * m.eq1_max_deviation:.2f}",
            f"{from_si(m.elongation_at_t_max_m, 'mm'):.3f}", f"{from_si(m.max_stress_Pa, 'MPa'):.0f}",
            f"{m.min_safety_factor:.2f}", m.safety_mark or "ok", num(m.first_yield_N, ".0f"),
            f"{from_si(m.mass_kg, 'g'):.2f}", f"{100 * m.energy_utilisation:.2f}",
            num(v.fatigue.fatigue_safety_factor, ".2f") if v.fatigue is not None else "",
            _fatigue_mark(v.fatigue), limits_word(v)])
    return rows


def limits_word(v) -> str:
    """The ranking rule's word for a variant: ``ok``, ``misses <limits>`` or ``not assessed``."""
    mark = v.limits_mark
    if not mark:
        return "ok"
    return mark.replace(": ", " ") if mark.startswith("not assessed") else "misses " + mark


def _fatigue_mark(fa) -> str:
    """``FAILS``, ``ok`` or ``not assessed`` (no fatigue data, sharp corners: the words every output uses)."""
    if fa is None or not fa.assessable:
        return "not assessed"
    return "ok" if fa.meets else "FAILS"


def comparison_text(comp, rank_by: str | None = None) -> str:
    """A fixed-width text table of the ranked comparison, the rejected variants with their reasons."""
    key = check_rank_by(comp.rank_by if rank_by is None else rank_by)
    lines = [f"ranked by {key}: {RANKINGS[key][2]}; deviations against {comp.law.name}",
             f"required safety factor {comp.min_safety_factor:g}; sigma and SF: von Mises (plane strain for "
             "plate sections)", f"ranking rule: {RULE}",
             f"fatigue: tension cycle {comp.tension_cycle_N[0]:g}..{comp.tension_cycle_N[1]:g} N, "
             f"{CRITERIA[comp.fatigue_criterion]}; not assessed: see the warnings"]
    lines += table_lines(COMPARISON_COLUMNS, comparison_rows(comp, key))
    for v in comp.rejected:
        lines.append(f"rejected {v.label}: {v.reason}")
    return "\n".join(lines)


def swtd_text(res) -> str:
    """``vsu joint swtd``: the request, every tension pair, the reachable range and the message."""
    k_w = res.wire_stiffness_N_per_m
    wires = "rigid wires (k_i = k_v)" if k_w is None else f"wire stiffness {k_w:g} N/m in series"
    al, be = res.t1_of_t2
    lines = [
        f"SWTD at theta = {res.theta_rad:g} rad ({from_si(res.theta_rad, 'deg'):.4g} deg), "
        f"tau = {res.torque_Nm:g} N m, K_des = {res.k_des_Nm_per_rad:g} N m/rad",
        f"VSU law: {describe_law(res.law)}",
        f"D_x: {res.dx_model} ({DX_TEXT.get(res.dx_model, res.dx_model)}); {wires}; method: {res.method}",
        f"J_x = ({res.J_x_m[0]:.5g}, {res.J_x_m[1]:.5g}) m/rad; eq. (39): t1 = {al:.5g} t2 "
        + ("- " if be < 0 else "+ ") + f"{abs(be):.5g} N",
    ]
    if res.solutions:
        rows = [[f"{s.t1_N:.2f}", f"{s.t2_N:.2f}", "yes" if s.feasible else "no", f"{s.K_Nm_per_rad:.2f}",
                 f"{s.D_x_Nm_per_rad:.3f}"] for s in res.solutions]
        lines += table_lines([("t1", "[N]", ">"), ("t2", "[N]", ">"), ("feasible", "", ">"),
                              ("K", "[N m/rad]", ">"), ("D_x", "[N m/rad]", ">")], rows, indent="  ")
    else:
        lines.append("  no real tension pair gives this stiffness")
    rng = res.stiffness_range
    if rng is None:
        lines.append(f"reachable K with tensions in [{res.t_min_N:g}, {res.t_max_N:g}] N: none")
    else:
        lines.append(f"reachable K with tensions in [{res.t_min_N:g}, {res.t_max_N:g}] N: "
                     f"{rng.k_min_Nm_per_rad:.4g} .. {rng.k_max_Nm_per_rad:.4g} N m/rad")
    lines.append(res.message)
    return "\n".join(lines)


def table1_rows(res, models):
    """Table 1 as (columns, rows, groups): the paper's tensions ("Table 1"), then ours for each D_x
    model, for :func:`~vsu.report.formatting.table_lines`."""
    cols = [("case", "", "<"), ("tau", "[N m]", ">"), ("theta", "[rad]", ">"), ("K_des", "[N m/rad]", ">"),
            ("t1", "[N]", ">"), ("t2", "[N]", ">")]
    groups = [("", 4), ("Table 1", 2)]
    for m in models:
        cols += [("t1", "[N]", ">"), ("t2", "[N]", ">"), ("dt1", "[N]", ">"), ("dt2", "[N]", ">")]
        groups.append((f"ours, D_x {m}", 4))
    rows = []
    for c in res.cases:
        row = [c.case, f"{c.torque_Nm:g}", f"{c.angle_rad:.4f}", f"{c.k_des_Nm_per_rad:.2f}",
               f"{c.t1_paper_N:.2f}", f"{c.t2_paper_N:.2f}"]
        for m in models:
            f = c.fit(m)
            row += [num(f.t1_N, ".2f"), num(f.t2_N, ".2f"), num(f.d_t1_N, "+.2f"), num(f.d_t2_N, "+.2f")]
        rows.append(row)
    return cols, rows, groups


def table1_text(res, models) -> str:
    """``vsu joint table1``: the paper's Table 1 beside ours for the D_x ``models``."""
    lines = [f"Table 1 (paper Sec. 6) beside ours; VSU law: {res.law}",
             wrap("; ".join(f"D_x {m}: {DX_TEXT[m]}" for m in models)
                  + "; dt = ours - Table 1; the root shown is the feasible one closest to the paper's pair")]
    cols, rows, groups = table1_rows(res, models)
    lines += table_lines(cols, rows, groups=groups)
    for m in models:
        worst = res.max_abs_diff_N(m)
        lines.append(f"max |ours - Table 1| (D_x {m}): "
                     + (f"{worst:.2f} N" if math.isfinite(worst) else "nan (a case has no feasible root)"))
    return "\n".join(lines)


def summary_text(rep) -> str:
    """A few lines for the terminal: the reference's fit, eq. (1), ranking, safety, rejected, the files."""
    comp = rep.comparison
    ref = rep.reference
    dev = rep.eq1_max_deviation
    t1 = rep.table1["eq1"]
    lo, hi = rep.joint_at_zero["reference_fit"]
    lines = [
        f"{reference_name(ref.label)}: {law_text(ref.result.fit, (5, 6, 7))}; max deviation from "
        f"eq. (1) {100 * dev:.3f} % ({'regenerated' if rep.eq1_regenerated else 'NOT regenerated'}, "
        f"tolerance {100 * rep.eq1_tolerance:g} %); min safety factor {ref.metrics.min_safety_factor:.3f}",
        f"variants: {len(comp.accepted)} characterised, {len(comp.rejected)} rejected; by "
        f"{rep.settings.rank_by}: " + ", ".join(
            v.label + (f" ({v.metrics.safety_mark})" if v.metrics.safety_mark else "")
            for v in comp.ranked() if v.ok),
        f"required safety factor {comp.min_safety_factor:g}: "
        + (", ".join(v.label for v in comp.failing) + " below it (ranked last)" if comp.failing
           else "every variant meets it"),
        f"Table 1 (eq. (1)): max |dt| D_x exact {t1.max_abs_diff_N('exact'):.3f} N, D_x paper "
        f"{t1.max_abs_diff_N('paper'):.3f} N; joint K at theta = 0, tau = 0 (fitted law, D_x "
        f"{rep.settings.dx_model}): {lo:.1f}..{hi:.1f} N m/rad",
        rep.ccx_note,
    ]
    lines += [f"rejected {v.label}: {v.reason}" for v in comp.rejected]
    lines += [wrap(f"warning: {w}") for w in rep.warnings]
    lines += [f"wrote {p}" for p in rep.files]
    return "\n".join(line for line in lines if line)


def calibration_text(res, written: str | None = None) -> str:
    """``vsu calibrate``: the verdict, the parameters found, the errors, the limits, the file written."""
    lines = [res.message]
    lines += [f"  {k} = {v:.6g}" for k, v in res.parameters.items()]
    lines.append("  rel. errors at the target loads [%]: "
                 + " ".join(f"{e * 100:+.3f}" for e in res.rel_errors))
    lines.append(f"  min safety factor {res.min_safety_factor:.3f}; envelope "
                 + " x ".join(f"{v:.2f}" for v in res.envelope_mm) + f" mm; {res.evaluations} evaluations")
    lines.append(f"  {fit_text(res.characterisation.fit)}")
    if written:
        lines.append(f"wrote {written}")
    return "\n".join(lines)


def deck_text(deck) -> str:
    """``vsu export --format inp``: what the deck holds."""
    return (f"wrote {deck.path}: {deck.model} model, {deck.elements_per_side} elements per side, "
            f"{deck.n_nodes} nodes, {deck.n_elements} {deck.element} elements, "
            f"{len(deck.loads_N)} load steps")


def _elongation_table(loads_N, elongation_m, stiffness_N_per_m, stiffness_column: str) -> str:
    """Force, elongation [mm] and a stiffness per load, tab-separated, under a header of those columns."""
    lines = [f"force_N\telongation_mm\t{stiffness_column}"]
    for t, d, k in zip(loads_N, elongation_m, stiffness_N_per_m, strict=True):
        lines.append(f"{t:g}\t{from_si(d, 'mm'):.6g}\t{k:.6g}")
    return "\n".join(lines)


def ccx_text(result) -> str:
    """``vsu export --run-ccx``: CalculiX's AC elongation and secant stiffness per load (tab-separated)."""
    return _elongation_table(result.loads_N, result.elongation_m, result.secant_stiffness_N_per_m,
                             "secant_stiffness_N_per_m")


def continuum_deck_text(deck) -> str:
    """``vsu export --format inp --continuum``: what the continuum deck holds."""
    return (f"wrote {deck.path}: {deck.model} continuum deck, {deck.mesh_name} mesh, {deck.n_nodes} nodes, "
            f"{deck.n_elements} {deck.element} elements, {len(deck.schedule.steps_N)} load steps "
            f"(loads {', '.join(f'{t:g}' for t in deck.schedule.loads_N)} N with their stencils)")


def continuum_run_text(run) -> str:
    """``vsu export --continuum ... --run-ccx``: the elongation and k_v per requested load (tab-separated)."""
    return _elongation_table(run.loads_N, run.elongation_m, run.stiffness_N_per_m, "stiffness_N_per_m")


def solid_text(path, fmt: str, units: str, props) -> str:
    """``vsu export --format stl|3mf``: the file, its unit, volume and mass."""
    return (f"wrote {path}: {fmt.upper()}, coordinates in {units}, volume "
            f"{from_si(props.volume_m3, 'mm3'):.6g} mm^3, mass {from_si(props.mass_kg, 'g'):.6g} g")


def sweep_text(rep) -> str:
    """``vsu sweep``: counts per status, the front's size, the run's throughput, the files."""
    run = rep.run
    lines = [f"sweep {run.spec.name}: {len(run.keys)} designs; "
             + ", ".join(f"{k} {v}" for k, v in rep.counts.items() if v),
             rep.model_line, f"Pareto front (range, linearity, safety, mass): {len(rep.front)} designs",
             (f"this run: {len(run.points)} designs in {run.seconds:.2f} s ({run.rate:.1f} designs/s) on "
              f"{run.executor}; {run.skipped} were done already") if run.points
             else f"nothing left to do: all {run.skipped} designs were done already"]
    lines += [f"wrote {display_path(p)}" for p in rep.files]
    return "\n".join(lines)
