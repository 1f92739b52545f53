"""vsu.report and ``vsu report``: files, headers and units, numbers equal the API's, the PDF, eq. (1)
regenerated, all-or-nothing writing, rejected variants, identical reruns.

A small mesh (16 elements per side) and two variants in tmp dirs keep it fast; the one check that eq. (1)
is regenerated within 0.5 % uses the default mesh (at 16 elements the discretisation error alone is
about 1 %).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pypdf
import pytest

import vsu
from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.flexure.law import paper_law
from vsu.analysis.joint import stiffness_map, table1
from vsu.analysis.studies.study import EQ1_TOLERANCE
from vsu.cli import main
from vsu.design import dump_design_toml, load_design
from vsu.report import REPORT_FILES, build_report, default_report_dir
from vsu.report.plots import PAGE_TITLES
from vsu.report.tables import stiffness_map_frame
from vsu.report.text import summary_text as format_summary

N = 16

HEADERS = {
    "characterisation_points.csv": ["variant", "force_N", "elongation_mm", "stiffness_N_per_m",
                                    "eq1_stiffness_N_per_m", "deviation_from_eq1_percent",
                                    "fit_stiffness_N_per_m", "max_stress_MPa", "safety_factor",
                                    "meets_safety_factor", "corner_offsets", "width_model",
                                    "elements_per_side", "discretisation",
                                    "stiffness_error_estimate_N_per_m"],
    "characterisation_dense.csv": ["variant", "force_N", "elongation_mm", "stiffness_N_per_m",
                                   "max_stress_MPa", "safety_factor", "width_model", "elements_per_side",
                                   "discretisation"],
    "stress_profile.csv": ["variant", "force_N", "element", "s_start_over_L", "s_end_over_L",
                           "max_stress_MPa", "stress_over_yield"],
    "joint_stiffness_map.csv": ["law", "dx_model", "angle_rad", "angle_deg", "torque_Nm", "k_min_Nm_per_rad",
                                "k_max_Nm_per_rad", "k_ratio"],
    "joint_variants.csv": ["variant", "dx_model", "angle_rad", "angle_deg", "torque_Nm", "k_min_Nm_per_rad",
                           "k_max_Nm_per_rad", "min_safety_factor", "yields", "meets_safety_factor"],
}
COMPARISON_COLUMNS = [  # in groups (vsu.report.column_groups, docs/outputs.md)
    # identity
    "rank", "variant", "status", "reason", "source", "material", "section_modulus", "corner_offsets",
    "width_model", "discretisation",
    # law
    "fit_a_N_per_m_per_N2", "fit_b_N_per_m_per_N", "fit_c_N_per_m", "fit_r2", "fit_max_rel_error_percent",
    "fit_a_deviation_from_eq1_percent", "fit_b_deviation_from_eq1_percent",
    "fit_c_deviation_from_eq1_percent", "max_deviation_from_eq1_percent",
    # stiffness
    "t_min_N", "t_max_N", "k_at_t_min_N_per_m", "k_at_t_max_N_per_m", "range", "k_at_zero_N_per_m",
    "linearity_r2", "linearity_max_deviation_percent_of_span", "linearity_max_rel_deviation_percent",
    "elongation_at_t_max_mm", "max_stiffness_error_estimate_percent",
    # strength
    "stress_measure", "max_stress_MPa", "yield_strength_MPa", "min_safety_factor", "yields",
    "required_safety_factor", "meets_safety_factor", "first_yield_N",
    # fatigue
    "tension_cycle_min_N", "tension_cycle_max_N", "fatigue_criterion", "fatigue_criterion_label",
    "fatigue_assessed", "fatigue_verdict", "fatigue_safety_factor", "required_fatigue_safety_factor",
    "meets_fatigue_safety_factor", "fatigue_critical_section", "fatigue_critical_s_over_L",
    "fatigue_sigma_min_MPa", "fatigue_sigma_max_MPa", "mean_stress_MPa", "alternating_stress_MPa",
    "fatigue_strength_MPa", "fatigue_cycles", "ultimate_tensile_strength_MPa", "fatigue_life_cycles",
    "fatigue_life", "fatigue_reason",
    # notch
    "kt_A", "kt_B", "kf_A", "kf_B", "notch_singular", "notch_kt_reliable", "kt_source",
    "notch_peak_stress_MPa", "notch_yields",
    # joint
    "joint_k_min_Nm_per_rad", "joint_k_max_Nm_per_rad",
    # part
    "mass_g", "volume_mm3", "envelope_x_mm", "envelope_y_mm", "envelope_z_mm", "stored_energy_J",
    "ideal_energy_J", "energy_utilisation_percent",
]


def _write_variants(d: Path) -> Path:
    ref = load_design("reference")
    d.mkdir(parents=True, exist_ok=True)
    (d / "thin.toml").write_text(dump_design_toml(ref.with_changes(
        name="thin", thickness_mm=0.34, corner_thickness_mm=0.43)))
    (d / "al.toml").write_text(dump_design_toml(ref.with_changes(
        name="al", youngs_modulus_GPa=71.7, poisson_ratio=0.33, yield_strength_MPa=503.0,
        density_kg_per_m3=2810.0, thickness_mm=0.509, corner_thickness_mm=0.648)))
    return d


def _snapshot(out: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())}


@pytest.fixture(scope="module")
def variants(tmp_path_factory):
    return _write_variants(tmp_path_factory.mktemp("variants"))


@pytest.fixture(scope="module")
def report(tmp_path_factory, variants):
    out = tmp_path_factory.mktemp("report")
    lines: list[str] = []
    rep = build_report([variants], out, elements_per_side=N, progress=lines.append)
    return rep, out, lines


def _text(pdf: Path) -> list[str]:
    return [p.extract_text() for p in pypdf.PdfReader(pdf).pages]


# ---------------------------------------------------------------------------------------------- files

def test_all_files_written_with_units_in_headers(report):
    rep, out, lines = report
    assert [p.name for p in rep.files] == list(REPORT_FILES)
    assert sorted(p.name for p in out.iterdir()) == sorted(REPORT_FILES)  # no temporary left behind
    for name, header in HEADERS.items():
        assert list(pd.read_csv(out / name).columns) == header, name
    assert list(pd.read_csv(out / "comparison.csv").columns) == COMPARISON_COLUMNS
    t1 = pd.read_csv(out / "table1.csv")
    for col in ("t1_paper_N", "t2_paper_N", "t1_dx_exact_N", "t2_dx_exact_N", "d_t1_dx_exact_N",
                "d_t2_dx_exact_N", "t1_dx_paper_N", "t2_dx_paper_N", "d_t1_dx_paper_N", "d_t2_dx_paper_N",
                "k_des_Nm_per_rad", "angle_deg"):
        assert col in t1.columns
    v = pd.read_csv(out / "variants.csv")
    assert {"thickness_mm", "half_angle_deg", "youngs_modulus_GPa", "yield_strength_MPa"} <= set(v.columns)
    assert rep.exit_status == 0
    assert any(line.startswith("characterising 1/3: reference") for line in lines)
    assert any("PDF" in line for line in lines)


def test_csv_numbers_equal_the_api(report, variants):
    """The CSVs hold the API's numbers to their 6 significant figures."""
    rep, out, _ = report
    pts = pd.read_csv(out / "characterisation_points.csv")
    dense = pd.read_csv(out / "characterisation_dense.csv")
    eq1 = paper_law()
    designs = (("reference", load_design("reference")), ("thin", load_design(variants / "thin.toml")))
    for label, design in designs:
        r = characterise(design, elements_per_side=N)
        p = pts[pts["variant"] == label]
        np.testing.assert_allclose(p["force_N"], r.force_N, rtol=1e-5)
        np.testing.assert_allclose(p["stiffness_N_per_m"], r.stiffness_N_per_m, rtol=1e-5)
        np.testing.assert_allclose(p["elongation_mm"], r.elongation_m * 1e3, rtol=1e-5)
        np.testing.assert_allclose(p["max_stress_MPa"], r.max_stress_Pa / 1e6, rtol=1e-5)
        np.testing.assert_allclose(p["safety_factor"], r.safety_factor, rtol=1e-5)
        np.testing.assert_allclose(p["deviation_from_eq1_percent"], 100 * r.errors_against(eq1), rtol=1e-5,
                                   atol=1e-6)
        np.testing.assert_allclose(p["fit_stiffness_N_per_m"], r.law.stiffness(r.force_N), rtol=1e-5)
        d = dense[dense["variant"] == label]
        np.testing.assert_allclose(d["force_N"], r.dense_force_N, rtol=1e-5)
        np.testing.assert_allclose(d["stiffness_N_per_m"], r.dense_stiffness_N_per_m, rtol=1e-5)
        np.testing.assert_allclose(d["elongation_mm"], r.dense_elongation_m * 1e3, rtol=1e-5, atol=1e-9)
        row = pd.read_csv(out / "comparison.csv").set_index("variant").loc[label]
        assert row["k_at_t_max_N_per_m"] == pytest.approx(r.stiffness_N_per_m[-1], rel=1e-5)
        assert row["range"] == pytest.approx(r.range, rel=1e-5)
        assert row["linearity_r2"] == pytest.approx(r.linearity.r2, rel=1e-5)
        assert row["fit_a_N_per_m_per_N2"] == pytest.approx(r.fit.a, rel=1e-5)
        assert row["min_safety_factor"] == pytest.approx(r.min_safety_factor, rel=1e-5)
        assert row["mass_g"] == pytest.approx(r.mass_kg * 1e3, rel=1e-5)
        prof = pd.read_csv(out / "stress_profile.csv")
        prof = prof[(prof["variant"] == label) & (prof["force_N"] == 900)]
        np.testing.assert_allclose(prof["max_stress_MPa"], r.element_stress_Pa[-1] / 1e6, rtol=1e-5)


def test_joint_csvs_fed_by_the_fitted_law(report):
    rep, out, _ = report
    law = characterise(load_design("reference"), elements_per_side=N).law
    t1 = pd.read_csv(out / "table1.csv")
    ours = table1(None, law=law)
    fit_rows = t1[t1["law"] == "reference_fit"].set_index("case")
    for c in ours.cases:
        assert fit_rows.loc[c.case, "t1_dx_exact_N"] == pytest.approx(c.fit("exact").t1_N, rel=1e-5)
        assert fit_rows.loc[c.case, "t2_dx_paper_N"] == pytest.approx(c.fit("paper").t2_N, rel=1e-5)
        assert fit_rows.loc[c.case, "t1_paper_N"] == c.t1_paper_N
    eq1_rows = t1[t1["law"] == "eq1"]
    assert eq1_rows["max_abs_diff_dx_paper_N"].max() < 1.0  # printed eq. (33): Table 1 within ~0.8 N
    assert eq1_rows["max_abs_diff_dx_exact_N"].max() < 2.5  # correct derivative: within ~1.9 N
    m = pd.read_csv(out / "joint_stiffness_map.csv")
    fit_map = m[m["law"] == "reference_fit"]
    angles = np.radians(np.asarray(rep.settings.angles_deg))
    api = stiffness_map_frame(stiffness_map(None, angles, rep.settings.torques_Nm, law=law, dx="exact"))
    np.testing.assert_allclose(fit_map["k_min_Nm_per_rad"], api["k_min_Nm_per_rad"], rtol=1e-5)
    np.testing.assert_allclose(fit_map["k_max_Nm_per_rad"], api["k_max_Nm_per_rad"], rtol=1e-5)
    assert set(m["law"]) == {"reference_fit", "eq1"} and set(m["dx_model"]) == {"exact"}


def test_pdf_pages_and_key_numbers(report):
    rep, out, _ = report
    text = _text(out / "vsu_report.pdf")
    assert len(text) == len(PAGE_TITLES)
    for page, title in zip(text, PAGE_TITLES, strict=True):
        assert title in page
    f = rep.reference.result.fit
    decision = text[0]  # the first page decides: the recommended part, or that none meets and what binds
    decision = " ".join(decision.split())
    assert "Ranking rule" in decision and ("RECOMMENDED" in decision or "NO CANDIDATE MEETS" in decision)
    assert "The reference" in decision and "fatigue" in decision
    title = text[PAGE_TITLES.index("vsu report: flexure variants, the VSU law and the joint")]
    assert f"vsu {vsu.__version__}" in title
    assert f"{f.a:.5g} t^2 + {f.b:.6g} t + {f.c:.7g} N/m" in title
    assert f"{100 * rep.eq1_max_deviation:.3f} %" in title
    assert f"{N} beam elements per side" in title and "section modulus: plate" in title
    assert "joint D_x model: exact" in title
    t1 = rep.table1["eq1"]
    t1_page = text[PAGE_TITLES.index("Joint: Table 1 reproduced, and the paper's errata")]
    assert f"max |dt|: D_x exact {t1.max_abs_diff_N('exact'):.3f} N" in t1_page
    assert "282.81" in t1_page and "368.66" in t1_page and "eq. (43)" in t1_page and "eq. (28)" in t1_page
    table = text[PAGE_TITLES.index("Comparison table")]
    assert "thin" in table and "al" in table and "Ranking rule: a design that misses any limit" in " ".join(
        table.split())
    meta = pypdf.PdfReader(out / "vsu_report.pdf").metadata
    assert meta.creator == f"vsu {vsu.__version__}"


def test_summary(report):
    rep, out, _ = report
    s = json.loads((out / "summary.json").read_text())
    assert s["vsu_version"] == vsu.__version__
    assert s["settings"]["elements_per_side"] == N
    assert s["reference"]["eq1_max_deviation_percent"] == pytest.approx(100 * rep.eq1_max_deviation)
    assert set(s["ranking"]) >= {"range", "linearity", "safety"}
    assert s["rejected"] == [] and s["exit_status"] == 0
    model = s["model"]["reference"]  # every variant's model: width model and discretisation (a given mesh)
    assert model["width_model"] == "plate-strip" and model["discretisation"]["elements_per_side"] == N
    assert model["discretisation"]["extrapolated"] is False
    text = format_summary(rep)
    assert "wrote " in text and "reference" in text


def test_reference_regenerates_eq1_default_mesh(tmp_path):
    """The report of the reference design shows eq. (1) regenerated (default mesh, reference only)."""
    out = tmp_path / "ref"
    rep = build_report([], out)
    assert rep.reference.result.elements_per_side >= 48
    disc = json.loads((out / "summary.json").read_text())["model"]["reference"]["discretisation"]
    assert disc["extrapolated"] and max(disc["stiffness_error_estimate_percent"]) < 0.01  # converged
    assert rep.eq1_regenerated and rep.eq1_max_deviation < EQ1_TOLERANCE
    pts = pd.read_csv(out / "characterisation_points.csv")
    assert len(pts) == 9 and pts["deviation_from_eq1_percent"].abs().max() < 100 * EQ1_TOLERANCE
    assert json.loads((out / "summary.json").read_text())["reference"]["eq1_regenerated"] is True
    assert "eq. (1) regenerated" in _text(out / "vsu_report.pdf")[1]  # page 2: the title page


# ---------------------------------------------------------------------------------------- robustness

def test_failed_pdf_leaves_the_old_report(report, variants, tmp_path, monkeypatch):
    out = tmp_path / "out"
    build_report([variants], out, elements_per_side=N)
    before = _snapshot(out)
    import vsu.report.plots as plots

    def boom(*a, **kw):
        raise RuntimeError("plotting failed")

    monkeypatch.setattr(plots, "comparison_page", boom)
    with pytest.raises(RuntimeError, match="plotting failed"):
        build_report([variants], out, elements_per_side=N + 2)
    assert _snapshot(out) == before  # untouched, and no temporary directory left


def test_variant_bug_rejects_that_variant_and_the_report_is_written(report, variants, tmp_path, monkeypatch):
    """A bug in one variant's analysis rejects that variant, saying it is an internal error; the report is
    still written whole (issue 10; a bug while writing leaves the old report: the PDF test above)."""
    out = tmp_path / "out"
    import vsu.analysis.studies.compare as cmp

    real = cmp.characterise

    def buggy(design, *a, **kw):
        if design.name == "al":
            raise KeyError("not an input error")
        return real(design, *a, **kw)

    monkeypatch.setattr(cmp, "characterise", buggy)
    rep = build_report([variants], out, elements_per_side=N)
    assert rep.exit_status == 1
    assert [(v.label, v.reason) for v in rep.comparison.rejected] == [
        ("al", "internal error: KeyError: 'not an input error'")]
    assert sorted(p.name for p in out.iterdir()) == sorted(REPORT_FILES)


def test_rejected_variant_reported_others_run(variants, tmp_path):
    d = _write_variants(tmp_path / "v")
    (d / "broken.toml").write_text('name = "broken"\n[geometry]\nside_length_mm = -5\nhalf_angle_deg = 27\n'
                                   'thickness_mm = 0.4\nwidth_mm = 60\n[material]\nref = "maraging_steel"\n')
    out = tmp_path / "out"
    rep = build_report([d], out, elements_per_side=N)
    assert rep.exit_status == 1
    comp = pd.read_csv(out / "comparison.csv")
    row = comp.set_index("variant").loc["broken"]
    assert row["status"] == "rejected" and "side_length_mm" in row["reason"]
    assert set(comp.loc[comp["status"] == "ok", "variant"]) == {"reference", "thin", "al"}
    assert set(pd.read_csv(out / "characterisation_points.csv")["variant"]) == {"reference", "thin", "al"}
    s = json.loads((out / "summary.json").read_text())
    assert [r["label"] for r in s["rejected"]] == ["broken"] and s["exit_status"] == 1
    text = _text(out / "vsu_report.pdf")
    assert "Rejected" in text[1] and "broken" in text[1]


def test_rerun_gives_identical_csvs(report, variants, tmp_path, monkeypatch):
    _, out1, _ = report
    out2 = tmp_path / "again"
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    build_report([variants], out2, elements_per_side=N)
    for name in REPORT_FILES:
        if name.endswith((".csv", ".json")):
            assert (out1 / name).read_bytes() == (out2 / name).read_bytes(), name
    out3 = tmp_path / "third"
    build_report([variants], out3, elements_per_side=N)
    assert (out2 / "vsu_report.pdf").read_bytes() == (out3 / "vsu_report.pdf").read_bytes()
    assert "2023-11-14" in _text(out3 / "vsu_report.pdf")[0]


def test_default_report_dir(monkeypatch, tmp_path):
    monkeypatch.delenv("VSU_REPORTS", raising=False)
    root = Path(vsu.__file__).resolve().parents[1]
    assert default_report_dir() == root / "reports"
    assert (root / "data").is_dir()
    monkeypatch.setenv("VSU_REPORTS", str(tmp_path))
    assert default_report_dir() == tmp_path


# ----------------------------------------------------------------------------------------------- CLI

def test_cli_report(variants, tmp_path, capsys):
    out = tmp_path / "cli"
    status = main(["report", "--out", str(out), "--variants", str(variants / "thin.toml"),
                   "--elements-per-side", str(N), "--dx", "paper", "--json"])
    cap = capsys.readouterr()
    assert status == 0, cap.err
    d = json.loads(cap.out)
    assert d["settings"]["dx_model"] == "paper"
    assert [Path(p).name for p in d["written"]] == list(REPORT_FILES)
    assert "characterising 2/2: thin" in cap.err
    m = pd.read_csv(out / "joint_stiffness_map.csv")
    assert set(m["dx_model"]) == {"paper"}
    # text mode: short summary and the paths written
    assert main(["report", "--out", str(out), "--variants", str(variants / "thin.toml"),
                 "--elements-per-side", str(N)]) == 0
    cap = capsys.readouterr()
    assert "reference design: k_v =" in cap.out and f"wrote {out / 'vsu_report.pdf'}" in cap.out


def test_cli_exit_statuses(variants, tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 3\n")
    out = tmp_path / "cli"
    assert main(["report", "--out", str(out), "--variants", str(bad), str(variants / "thin.toml"),
                 "--elements-per-side", str(N), "--quiet"]) == 1
    cap = capsys.readouterr()
    assert cap.out == "" and "1 variant(s) rejected (bad)" in cap.err
    assert (out / "vsu_report.pdf").is_file()
    assert main(["report", "--out", str(tmp_path / "x"), "--variants", str(tmp_path / "missing.toml")]) == 2
    assert not (tmp_path / "x").exists()
    for argv in (["report", "--dx", "wrong"], ["report", "--elements-per-side", "1"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
    assert os.path.isdir(out)
