"""The report's pages on the part to make: the drawings (every dimension the design file's, rounded as drawn;
no label over another), the tolerance table, and the measured law of a record the product did not make (the
CalculiX continuum of tests/data/ccx_reference_2d.csv), in the PDF and in summary.json."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from types import SimpleNamespace

import pytest
from cli_helpers import one_line, run

from vsu.analysis.drawing_check import drawn_values
from vsu.analysis.part_study import part_study
from vsu.design import load_design
from vsu.paths import data_path
from vsu.report import build_report
from vsu.report.plots import PAGE_TITLES, draw_page, page_number
from vsu.report.plots.check import MARGIN_X_PT, MARGIN_Y_PT, text_outside, text_overlaps
from vsu.report.plots.style import pdf_style

CCX = Path(__file__).parent / "data" / "ccx_reference_2d.csv"
PAGES = [t for t in PAGE_TITLES if t.startswith(("Part drawing", "Tolerances", "Measured law"))]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    return build_report([data_path("sensitivity", "reference.toml")], out, elements_per_side=8, measured=CCX)


def _texts(fig) -> str:
    return " | ".join([t.get_text() for t in fig.texts] + [t.get_text() for ax in fig.axes for t in ax.texts])


def test_pages_pass_the_overlap_test_and_draw_the_design_file(report):
    assert len(PAGES) == 4
    v = drawn_values(load_design("reference"))
    with pdf_style():
        texts = {}
        for title in PAGES:
            fig = draw_page(page_number(title), report, report.date)
            assert text_overlaps(fig) == [], title
            assert text_outside(fig, MARGIN_X_PT, MARGIN_Y_PT) == [], title
            texts[title] = _texts(fig)
        no_record = dataclasses.replace(report, part=dataclasses.replace(report.part, measured=None))
        fig = draw_page(page_number(PAGES[-1]), no_record, report.date)
        assert text_overlaps(fig) == [] and "--measured" in _texts(fig)
    drawing = texts["Part drawing: the reference design"]
    for key, x in v.items():
        assert (f"{x:.2f}" if key == "half_angle_deg" else f"{x:.3f}") in drawing, key
    assert "MISSES a limit" in drawing and "fatigue n_f" in drawing  # the reference fails fatigue: said so
    assert "wire EDM from wrought plate" in drawing  # the requirement's process for the reference's material
    assert "k_v changes by" in drawing  # the rounded design characterised
    assert "no design recommended" in texts["Part drawing: the recommended design"]  # none meets paper.toml
    tol = texts["Tolerances for eq. (1): allocation and the yield of each process"]
    assert "unrounded" in tol and "wire EDM" in tol and "NO process here holds" in tol
    measured = texts["Measured law: a tensile test against the model and eq. (1)"]
    assert "as built (reference)" in measured and "joint at theta = 0" in measured


def test_summary_holds_the_drawing_tolerances_and_measured_law(report):
    part = json.loads((report.out_dir / "summary.json").read_text())["part"]
    ref = part["drawings"][0]
    assert ref["role"] == "reference" and ref["holds_every_limit"] is False
    v = drawn_values(load_design("reference"))
    for d in ref["dimensions"]:
        step = 0.01 if d["key"] == "half_angle_deg" else 1e-3
        assert d["drawn"] == pytest.approx(round(v[d["key"]] / step) * step, abs=1e-9)
    alloc = ref["eq1_allocation"]
    for a in (alloc["drawn"], alloc["unrounded"]):  # a design already outside 0.5 % gets no tolerance
        assert a["feasible"] == (max(map(abs, a["nominal_error_percent"])) < 0.5)
        tol = a["tolerances"]
        if a["feasible"]:  # the mid-side thickness needs the tightest, and the surrogate confirms 99.5 %
            assert min(tol, key=lambda k: tol[k] / v[k]) == "thickness_mm" and a["surrogate_yield"] >= 0.995
        else:
            assert set(tol.values()) == {0.0}
    assert {p["key"] for p in ref["processes"]} >= {"wire_edm", "lpbf"}
    m = part["measured"]
    assert m["file"].endswith("ccx_reference_2d.csv") and m["as_built"]["thickness_m"] > 0
    ab = m["as_built"]  # on the report's 8-element mesh (64: -0.21 % in thickness, tests/test_fit_test.py)
    assert ab["thickness_ci_m"][0] < ab["thickness_m"] < ab["thickness_ci_m"][1]
    assert ab["modulus_ci_Pa"][0] < ab["modulus_Pa"] < ab["modulus_ci_Pa"][1]
    assert set(m["joint_range_at_zero_Nm_per_rad"]) == {"measured", "reference_fit", "eq1"}


def test_the_joint_takes_the_reports_measured_law(report, capsys):
    law = report.out_dir / "measured_law.csv"
    assert law in report.files and law.read_text().startswith("tension_N,")
    status, text, err = run(["joint", "table1", "--law-csv", str(law), "--json"], capsys)
    assert status == 0, err
    lo, hi = report.part.measured_joint["measured"]
    assert "measured" in text and lo < hi


def test_the_recommended_design_of_the_study_is_drawn(report):
    """A recommended stack of three (as ``vsu design`` finds for paper.toml) with every requirement check:
    drawn with its assembly, its checks under the title block, no label over another."""
    from test_cad_dxf import stack_of

    d = stack_of(3).with_changes(name="picked", thickness_mm=0.37)
    ratios = {"law": 0.6, "static": 0.5, "notch": 0.8, "fatigue": 0.9, "envelope_x": 0.5, "envelope_y": 0.4,
              "along_wire": 0.7}
    best = SimpleNamespace(design=d, label="picked", check=SimpleNamespace(ratios=ratios),
                           process="wire EDM from wrought plate")
    rec = SimpleNamespace(recommended=best, reference=None, requirement=SimpleNamespace(name="paper"))
    fields = {f.name: getattr(report, f.name) for f in dataclasses.fields(report)}
    study = SimpleNamespace(**(fields | {"recommendation": rec}))
    ps = part_study(study)
    drawn = ps.part("recommended")
    assert drawn is not None and drawn.label == "picked" and drawn.holds is True
    assert drawn.check.rounded.geometry.thickness_m == pytest.approx(0.37e-3)
    assert "paper" in ps.recommendation and "fatigue safety factor 0.90: held" in drawn.limits[3]
    with pdf_style():
        fig = draw_page(page_number(PAGES[1]), dataclasses.replace(report, part=ps), report.date)
        assert text_overlaps(fig) == [] and text_outside(fig, MARGIN_X_PT, MARGIN_Y_PT) == []
        assert any(ax.get_title(loc="left").startswith("assembly") for ax in fig.axes)
        assert "picked: 3 identical units in series" in _texts(fig)


def test_bad_measured_file_is_one_line_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("Force [N];Extension [mm]\n1;0\n", encoding="utf-8")
    status, _, err = run(["report", "--out", str(tmp_path / "r"), "--measured", str(bad)], capsys)
    assert status == 2 and one_line(err) and "--measured" in err
    assert not (tmp_path / "r").exists()
