"""Issue 9: outputs that must never mislead. One test per defect seen: yielding not flagged, meaningless
fits shown as perfect, laws printed as "+ -", names and units that differ between CLI, CSV and JSON, noisy
CSVs, the Python API's rough edges.

Small meshes (8 or 16 elements per side) keep it fast; the variants are written to tmp dirs.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pandas as pd
import pytest
from cli_helpers import completed as run

import vsu
import vsu.joint
from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.flexure.fit import fit_quadratic, fit_warnings
from vsu.analysis.flexure.law import QuadraticLaw, paper_law
from vsu.analysis.strength.safety import first_exceedance_N
from vsu.analysis.studies.compare import compare
from vsu.cli import main
from vsu.design import dump_design_toml, load_design
from vsu.report import build_report
from vsu.report.formatting import quadratic_text
from vsu.report.serialise import to_dict
from vsu.report.text import characterisation_text, swtd_text, table1_text

N = 8
TI = "data/sensitivity/ti6al4v.toml"
AL = "data/sensitivity/al7075_t6.toml"


@pytest.fixture(scope="module")
def weak_variants(tmp_path_factory):
    """Two yielding variants (aluminium, thin titanium) that rank best by range, and one that misses no
    limit (steel: below yield at the notch with a 0.6 mm fillet; its fatigue not assessed, its fatigue data
    left out: the ranking rule puts it between those that hold every limit and those that miss one)."""
    d = tmp_path_factory.mktemp("weak")
    ref = load_design("reference")
    (d / "al.toml").write_text(dump_design_toml(load_design(AL).with_changes(name="al")))
    (d / "ti_thin.toml").write_text(dump_design_toml(load_design(TI).with_changes(
        name="ti_thin", thickness_mm=0.30, corner_thickness_mm=0.38, youngs_modulus_GPa=114.0)))
    steel = dump_design_toml(ref.with_changes(name="steel", thickness_mm=0.38, corner_thickness_mm=0.48,
                                              fillet_radius_mm=0.6))
    (d / "steel.toml").write_text("".join(line for line in steel.splitlines(keepends=True)
                                          if not line.startswith(("fatigue_", "ultimate_"))))
    return d


@pytest.fixture(scope="module")
def weak_report(tmp_path_factory, weak_variants):
    out = tmp_path_factory.mktemp("weak_report")
    return build_report([weak_variants], out, elements_per_side=N, rank_by="range"), out


# ------------------------------------------------------------------------------- yielding is flagged

def test_characterise_says_the_design_yields():
    out = run("characterise", AL, "--elements-per-side", N)
    assert out.returncode == 0
    assert "YIELDS" in out.stdout and "first yields at t =" in out.stdout
    warning = [ln for ln in out.stderr.splitlines() if "al7075_t6 YIELDS" in ln]
    assert warning and "MPa against 503 MPa yield" in warning[0]
    assert re.search(r"\s0\.\d\d\s+yields$", out.stdout, re.M)  # the table marks the loads that yield
    d = json.loads(run("characterise", AL, "--elements-per-side", N, "--json").stdout)
    assert d["meets_safety_factor"] is False and d["required_safety_factor"] == 1.0
    assert any("YIELDS" in w for w in d["warnings"]) and 500 < d["first_yield_N"] < 900
    assert d["safety"]["max_stress_MPa"] > d["safety"]["yield_strength_MPa"] == 503.0
    assert [p["meets_safety_factor"] for p in d["points"]][-1] is False


def test_a_stricter_requirement_is_flagged_even_without_yield():
    d = json.loads(run("characterise", "reference", "--elements-per-side", N, "--min-safety-factor", "2",
                       "--json").stdout)
    assert d["meets_safety_factor"] is False and d["first_yield_N"] is None
    assert any("FAILS the requirement" in w and "below 2 from t =" in w for w in d["warnings"])
    bad = run("characterise", "reference", "--min-safety-factor", "-1")
    assert bad.returncode == 2 and "--min-safety-factor" in bad.stderr


def test_no_margin_is_remarked_on():
    # Ti-6Al-4V met the requirement by 0.1 % with the fibre stress; with the von Mises stress (issue 12) it
    # has 14 %, so its yield strength is lowered to put it 2 % above again
    ti = load_design(TI)
    r = characterise(ti, elements_per_side=N)
    ti = ti.with_changes(yield_strength_Pa=ti.material.yield_strength_Pa * 1.02 / r.min_safety_factor)
    r = characterise(ti, elements_per_side=N)
    assert r.meets_safety_factor and 1.0 <= r.min_safety_factor < 1.05
    assert any("almost no margin" in w for w in r.warnings)


def test_first_yield_is_interpolated_on_the_dense_curve():
    t = np.array([0.0, 100.0, 200.0])
    assert first_exceedance_N(t, [0.0, 50.0, 150.0], 100.0) == pytest.approx(150.0)
    assert math.isnan(first_exceedance_N(t, [0.0, 50.0, 90.0], 100.0))
    r = characterise(load_design(AL), elements_per_side=N)
    i = int(np.searchsorted(r.dense_force_N, r.first_yield_N))
    y = r.design.material.yield_strength_Pa
    assert r.dense_max_stress_Pa[i - 1] < y <= r.dense_max_stress_Pa[i]


def test_yielding_variants_rank_after_sound_ones_whatever_the_key(weak_variants):
    comp = compare([weak_variants], elements_per_side=N)
    assert {v.label for v in comp.failing} == {"al", "ti_thin"}
    assert {v.label for v in comp.missing_limits} == {"al", "ti_thin"}
    assert [v.label for v in comp.not_assessed] == ["steel"]
    for key in ("range", "linearity", "eq1", "mass", "utilisation", "stiffness", "safety"):
        ranked = [v.label for v in comp.ranked(key) if v.ok]
        assert ranked[0] == "steel", key
    out = run("compare", weak_variants, "--elements-per-side", N, "--rank-by", "mass")
    rows = [ln for ln in out.stdout.splitlines() if re.match(r"\s*\d+\s", ln)]
    assert "steel" in rows[0] and all("yields" in r for r in rows[1:])
    assert "al YIELDS" in out.stderr and "ti_thin YIELDS" in out.stderr


def test_report_flags_yielding_in_json_csv_and_text(weak_report, weak_variants, capsys):
    rep, out = weak_report
    s = json.loads((out / "summary.json").read_text())
    assert s["warnings"] and sum("YIELDS" in w for w in s["warnings"]) == 2
    # the reference misses the notch and fatigue limits: with al and ti_thin after steel (the ranking rule)
    assert s["ranking"]["range"][0] == "steel" and set(s["ranking"]["range"][1:]) == {"al", "ti_thin",
                                                                                      "reference"}
    assert set(s["safety"]["below_it"]) == {"al", "ti_thin"}
    assert s["settings"]["required_safety_factor"] == 1.0
    comp = pd.read_csv(out / "comparison.csv").set_index("variant")
    assert not comp.loc["al", "meets_safety_factor"] and comp.loc["steel", "meets_safety_factor"]
    assert comp.loc["al", "rank"] > comp.loc["steel", "rank"]
    assert 500 < comp.loc["al", "first_yield_N"] < 900 and math.isnan(comp.loc["steel", "first_yield_N"])
    pts = pd.read_csv(out / "characterisation_points.csv")
    assert not pts[pts["variant"] == "al"]["meets_safety_factor"].iloc[-1]
    joint = pd.read_csv(out / "joint_variants.csv").set_index("variant")
    assert not joint.loc["al", "meets_safety_factor"].any()
    assert joint.loc["steel", "meets_safety_factor"].all()
    assert main(["report", "--out", str(out / "again"), "--variants", str(weak_variants),
                 "--elements-per-side", str(N), "--quiet"]) == 0
    assert "below the required safety factor 1: al (yields), ti_thin (yields)" in capsys.readouterr().err


# ---------------------------------------------------------------------------------- fits and laws

def test_three_points_are_not_a_perfect_fit():
    r = characterise(load_design("reference"), [50.0, 150.0, 1000.0], N)
    assert r.fit.degrees_of_freedom == 0 and not r.fit.judged
    assert any("3 points for its 3 coefficients" in w for w in r.warnings)
    text = characterisation_text(r, paper_law())
    assert "R^2 not defined" in text and "R^2 = 1.000000" not in text
    out = run("characterise", "reference", "--loads", "50,150,1000", "--elements-per-side", N)
    assert "3 points for its 3 coefficients" in out.stderr
    assert "fitted on 100..900 N; it is compared outside that range at 50, 1000 N" in out.stderr
    four = fit_quadratic([100, 200, 300, 400], [1.0, 2.0, 3.5, 5.0])
    assert not four.judged and "say little" in fit_warnings(four)[0]


@pytest.mark.parametrize("a,b,c,text", [
    (0.47, 118.05, -12483.6, "0.47 t^2 + 118.05 t - 12483.6"),
    (-0.5, -2.0, 3.0, "-0.5 t^2 - 2 t + 3"),
    (0.0, 1.0, 100.0, "0 t^2 + 1 t + 100"),
])
def test_laws_are_printed_with_their_signs(a, b, c, text):
    assert quadratic_text(a, b, c) == text


def test_negative_stiffness_at_zero_tension_is_remarked_on():
    fit = fit_quadratic([100, 300, 500, 700, 900], [1000.0, 40000.0, 90000.0, 160000.0, 250000.0])
    assert fit.c < 0
    assert "negative stiffness at t = 0" in fit_warnings(fit, (100.0, 900.0))[-1]
    res = vsu.joint.swtd(theta_rad=0.0524, torque_Nm=2.0, k_des_Nm_per_rad=368.66,
                         law=QuadraticLaw(0.6, 118.05, 2000.0, name="--law 0.6,118.05,2000"))
    text = swtd_text(res)
    assert "+ -" not in text and "law: law" not in text and "N m/rad" in text and "Nm/rad" not in text


# -------------------------------------------------------------------------------- names and units

def test_one_spelling_for_the_dx_model(weak_report):
    _, out = weak_report
    cols = list(pd.read_csv(out / "table1.csv").columns)
    assert not [c for c in cols if "printed" in c]
    assert {"t1_dx_exact_N", "t1_dx_paper_N", "t1_paper_N", "angle_deg"} <= set(cols)
    t1 = vsu.joint.table1()
    text = table1_text(t1, ("exact", "paper"))
    assert "- Table 1 -" in text and "- ours, D_x paper -" in text and "paper t1" not in text
    assert "printed eq. (33)" in text


def test_summary_and_json_keys_carry_units(weak_report):
    rep, out = weak_report
    s = json.loads((out / "summary.json").read_text())
    assert {"a", "b", "c", "a_N_per_m_per_N2", "b_N_per_m_per_N", "c_N_per_m"} <= set(s["reference"]["eq1"])
    d = to_dict(rep.reference.result)
    assert d["fit"]["a_N_per_m_per_N2"] == d["fit"]["a"] and d["fit"]["max_rel_error_percent"] > 0
    lin = d["linearity"]
    assert lin["max_deviation_percent_of_span"] == pytest.approx(100 * lin["max_deviation"])
    prof = pd.read_csv(out / "stress_profile.csv")
    assert {"s_start_over_L", "s_end_over_L"} <= set(prof.columns) and "s_start" not in prof.columns


def test_no_doubled_words_in_printed_text(weak_report, capsys):
    rep, out = weak_report
    from vsu.report.text import summary_text

    text = summary_text(rep)
    assert "reference reference" not in text and text.startswith("reference design: k_v =")
    swtd = run("joint", "swtd", "--torque", "2", "--angle", "0.0524", "--stiffness", "368.66")
    assert "law: law" not in swtd.stdout and "VSU law: paper eq. (1): k_v = 0.47 t^2" in swtd.stdout


def test_angle_takes_a_unit():
    rad = json.loads(run("joint", "swtd", "--torque", "2", "--angle", "0.05235987755982988", "--stiffness",
                         "368.66", "--json").stdout)
    for spelling in (("--angle", "3deg"), ("--angle", "3 deg"), ("--angle-deg", "3")):
        d = json.loads(run("joint", "swtd", "--torque", "2", *spelling, "--stiffness", "368.66",
                           "--json").stdout)
        assert d["inputs"]["theta_rad"] == pytest.approx(rad["inputs"]["theta_rad"], rel=1e-15)
        assert d["inputs"]["theta_deg"] == pytest.approx(3.0)
    bad = run("joint", "swtd", "--torque", "2", "--angle", "3mm", "--stiffness", "368.66")
    assert bad.returncode == 2 and "--angle" in bad.stderr and "rad, deg" in bad.stderr


def test_table1_takes_a_design():
    out = run("joint", "table1", "--design", "reference", "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["law"] == "fit of reference"


def test_export_has_the_defaults_and_loads_flag_of_every_command(tmp_path):
    from vsu.design.rhombus.ccx_deck import deck_meta

    out = run("export", "reference", "--format", "inp", "--out", tmp_path / "d.inp")
    assert out.returncode == 0 and "quarter model, 64 elements per side" in out.stdout
    meta = deck_meta((tmp_path / "d.inp").read_text())
    assert meta["model"] == "quarter" and meta["loads_N"] == [100.0 * k for k in range(1, 10)]
    for flag in ("--loads", "--loads-N"):
        out = run("export", "reference", "--format", "inp", "--out", tmp_path / "e.inp", flag, "100:300:100",
                  "--elements-per-side", "8")
        assert out.returncode == 0, out.stderr
        assert deck_meta((tmp_path / "e.inp").read_text())["loads_N"] == [100.0, 200.0, 300.0]


# ------------------------------------------------------------------------------------------ CSVs

def test_csvs_are_rounded_and_never_say_inf(weak_report):
    _, out = weak_report
    digits = re.compile(r"(?<![\w.])-?(\d+\.\d+|\d+)(e[-+]\d+)?(?![\w.])")
    for path in sorted(out.glob("*.csv")):
        text = path.read_text()
        assert "inf" not in text.lower().replace("info", ""), path.name
        for cell in (c for line in text.splitlines()[1:] for c in line.split(",")):
            m = digits.fullmatch(cell)
            if m:
                assert len(m.group(1).replace(".", "").lstrip("0")) <= 6, (path.name, cell)
    dense = pd.read_csv(out / "characterisation_dense.csv")
    assert dense.loc[dense["force_N"] == 0, "safety_factor"].isna().all()


# ------------------------------------------------------------------------------------------ API

def test_swtd_without_a_joint_and_its_law():
    res = vsu.joint.swtd(theta_rad=0.0524, torque_Nm=2.0, k_des_Nm_per_rad=368.66)
    assert res.feasible and isinstance(res.law, QuadraticLaw)
    law = characterise(load_design("reference"), elements_per_side=N, solid=False).law
    assert isinstance(vsu.joint.swtd(theta_rad=0.0524, torque_Nm=2.0, k_des_Nm_per_rad=368.66, law=law).law,
                      QuadraticLaw)
    assert vsu.joint.stiffness(theta_rad=0.05, t1_N=200.0, t2_N=200.0).K_Nm_per_rad > 0
    with pytest.raises(TypeError, match="torque_Nm"):
        vsu.joint.swtd(theta_rad=0.05, k_des_Nm_per_rad=300.0)


def test_reprs_are_short(weak_report):
    rep, _ = weak_report
    r = rep.reference.result
    for obj in (r, r.fit, rep.comparison, rep.comparison.variants[0], rep, vsu.joint.table1(),
                vsu.joint.swtd(theta_rad=0.05, torque_Nm=2.0, k_des_Nm_per_rad=368.66),
                rep.joint_maps["eq1"]):
        text = repr(obj)
        assert len(text) < 500, (type(obj).__name__, len(text))
    assert repr(r).startswith("CharacterisationResult(design=<Design 'reference'>")


def test_dir_lists_the_public_api():
    names = dir(vsu)
    for name in ("load_design", "characterise", "paper_law", "load_joint", "compare", "joint", "calibrate",
                 "to_dict", "QuadraticLaw"):
        assert name in names and name in vsu.__all__
    assert "importlib" not in names and "annotations" not in names
    assert vsu.joint.swtd is vsu.analysis.joint.swtd


def test_the_report_says_whether_calculix_was_run(weak_report):
    rep, out = weak_report
    assert rep.ccx is None and rep.ccx_note.startswith("CalculiX check not run")
    assert "vsu report --ccx runs it" in rep.ccx_note
    assert json.loads((out / "summary.json").read_text())["ccx"]["note"] == rep.ccx_note
