"""vsu drawing: the page's dimensions match the design file to its rounding, no two texts overlap or leave
the page (the report's check), the rounded design is characterised, and tolerances too wide for the
requirement say NOT HELD."""

from __future__ import annotations

import numpy as np
import pytest
from cli_helpers import one_line, run

from vsu.analysis.drawing_check import check_drawing, drawn_values, rounded_design
from vsu.design import load_design
from vsu.report.drawing import drawing_figure, iso2768_f
from vsu.report.plots.check import MARGIN_X_PT, MARGIN_Y_PT, text_outside, text_overlaps
from vsu.report.plots.style import pdf_style


@pytest.fixture(scope="module")
def check():
    return check_drawing(load_design("reference"), (100.0, 500.0, 900.0), elements_per_side=8)


def test_page_texts_do_not_overlap_and_match_the_design(check):
    with pdf_style():
        import matplotlib.pyplot as plt

        fig = drawing_figure(check, date="2026-12-21")
        try:
            assert text_overlaps(fig) == []
            assert text_outside(fig, MARGIN_X_PT, MARGIN_Y_PT) == []
            texts = " | ".join(t.get_text() for t in fig.texts) + " | " + " | ".join(
                t.get_text() for ax in fig.axes for t in ax.texts)
        finally:
            plt.close(fig)
    v = drawn_values(load_design("reference"))  # the design file's values, rounded as drawn
    for key in ("side_length_mm", "thickness_mm", "corner_thickness_mm", "taper_length_mm",
                "fillet_radius_mm", "width_mm", "half_angle_deg"):
        assert (f"{v[key]:.2f}" if key == "half_angle_deg" else f"{v[key]:.3f}") in texts, key
    assert "reference" in texts and "maraging" in texts and "vsu " in texts and "2026-12-21" in texts
    assert "NOT HELD" in texts  # ISO 2768-f cannot hold a 0.37 mm side to the um it needs


def test_rounding_and_its_effect(check):
    d = load_design("reference")
    v, r = drawn_values(d), drawn_values(rounded_design(d))
    for key, x in v.items():  # every drawn dimension on the grid of 1 um / 0.01 deg, the nearest point of it
        step = 0.01 if key == "half_angle_deg" else 1e-3
        assert r[key] == pytest.approx(round(x / step) * step, abs=1e-9) and abs(r[key] - x) <= step / 2
    assert r["thickness_mm"] != v["thickness_mm"]
    # h_m moves by up to 0.5 um of 0.37 mm (0.14 %): k by a few tenths of a per cent at most, and not by 0
    assert 1e-5 < max(abs(check.rounding_change)) < 5e-3
    h = next(x for x in check.dimensions if x.symbol == "h_m")
    assert 1.2 < h.sensitivity < 2.2 and h.needed < 2e-3  # about +/- 1 um for 0.5 %


def test_iso2768_f_table():
    assert iso2768_f(56.0) == 0.15 and iso2768_f(7.5) == 0.1 and iso2768_f(3.0) == 0.05
    assert iso2768_f(0.37) is None  # below 0.5 mm: no general tolerance
    assert iso2768_f(27.9, "angle", leg_mm=56.0) == pytest.approx(1 / 3)
    assert iso2768_f(0.2, "radius") is None and iso2768_f(2.0, "radius") == 0.2


def test_cli_drawing(tmp_path, capsys):
    out = tmp_path / "ref.svg"
    status, text, err = run(["drawing", "reference", "--out", str(out), "--elements-per-side", "8",
                             "--loads", "100,500,900"], capsys)
    assert status == 0, err
    assert out.exists() and out.read_text().lstrip().startswith("<?xml") and "h_m" in text
    status, _, err = run(["drawing", "reference", "--out", str(tmp_path / "x.png")], capsys)
    assert status == 2 and one_line(err) and "--out" in err


def test_stack_drawing_names_its_units():
    from test_cad_dxf import stack_of

    c = check_drawing(stack_of(3), (100.0, 500.0, 900.0), elements_per_side=8)
    with pdf_style():
        import matplotlib.pyplot as plt

        fig = drawing_figure(c, date="2026-12-21")
        try:
            assert text_overlaps(fig) == [] and text_outside(fig, MARGIN_X_PT, MARGIN_Y_PT) == []
            texts = " | ".join(t.get_text() for t in fig.texts)
            titles = [ax.get_title(loc="left") for ax in fig.axes]
            assembly = next(ax for ax in fig.axes if ax.get_title(loc="left").startswith("assembly"))
            length = [t.get_text() for t in assembly.texts if t.get_text()]
        finally:
            plt.close(fig)
    assert "3 identical units in series" in texts and "in all" in texts
    # the assembly: the three units tip to tip, their overall length the stack's envelope along the wire
    assert any("3 units in series" in t for t in titles)
    from vsu.design.cad.profile import profile_loops

    unit = float(np.ptp(np.asarray(profile_loops(stack_of(3))[0].points)[:, 0])) * 1e3
    assert length == [f"{3 * unit:.1f}"]
