"""The DXF of the profile (vsu export --format dxf): read back with ezdxf, audited, its area against the exact
profile integral and, for straight uniform sides, against a hand closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from cli_helpers import one_line, run
from design_helpers import example

from vsu.design import load_design
from vsu.design.cad.dxf import LAYERS, on_layer, write_dxf
from vsu.design.rhombus.fillet import filleted_profile_area, inner_fillets

ezdxf = pytest.importorskip("ezdxf", reason="ezdxf is a dependency of vsu (pip install -e .)")
from ezdxf.math import bulge_to_arc  # noqa: E402

# uniform sides: 4 L h plus the fillets, each half r^2 (cot(beta) - (pi/2 - beta)) / 2 (tests/test_solid.py)
_A = math.radians(27.1)


def _half_fillet_mm2(r: float, beta: float) -> float:
    return r * r * (1.0 / math.tan(beta) - (math.pi / 2 - beta)) / 2.0


AREA_HAND_MM2 = 4 * 56.0 * 0.455 + 4 * (_half_fillet_mm2(0.2, _A) + _half_fillet_mm2(0.2, math.pi / 2 - _A))


def _read_back(path, n_polylines=2):
    """(audit, area from the OUTLINE polylines via ezdxf's own bulge-to-arc, the arcs (centre, radius))."""
    doc = ezdxf.readfile(path)
    auditor = doc.audit()
    area, arcs = 0.0, []
    polylines = on_layer(doc, "LWPOLYLINE", LAYERS["outline"])
    assert len(polylines) == n_polylines and all(p.closed for p in polylines)
    for e in polylines:
        rows = list(e.get_points(format="xyb"))
        xy = np.array([r[:2] for r in rows])
        nxt = np.roll(xy, -1, axis=0)
        area += 0.5 * float(np.sum(xy[:, 0] * nxt[:, 1] - nxt[:, 0] * xy[:, 1]))
        for (x, y, b), q in zip(rows, nxt, strict=True):
            if b:
                centre, start, end, radius = bulge_to_arc((x, y), q, b)
                theta = (end - start) % (2 * math.pi)  # ezdxf's arcs are counter-clockwise
                seg = 0.5 * radius**2 * (theta - math.sin(theta))
                area += math.copysign(seg, b)
                arcs.append((np.array(centre), radius))
    return doc, auditor, abs(area), arcs


def test_reference_dxf_area_layers_arcs(tmp_path):
    d = load_design("reference")
    res = write_dxf(d, tmp_path / "reference.dxf")
    doc, auditor, area, arcs = _read_back(res.path)
    assert not auditor.has_errors and not auditor.errors
    exact = filleted_profile_area(d) * 1e6
    assert area == pytest.approx(exact, rel=1e-6)
    assert res.area_mm2 == pytest.approx(exact, rel=1e-12) and res.exact_edges
    assert doc.header["$INSUNITS"] == 4  # millimetres
    assert set(LAYERS.values()) <= {layer.dxf.name for layer in doc.layers}
    assert len(on_layer(doc, "DIMENSION", LAYERS["dimensions"])) >= 6
    centre = [e.dxftype() for e in doc.modelspace() if e.dxf.layer == LAYERS["centre"]]
    assert sorted(centre) == ["LINE", "LINE", "LWPOLYLINE"]  # the rhombus and the two diagonals
    # one true arc per inner corner, of the design's radius, centred where the fillet's centre is
    assert len(arcs) == 4 == res.n_arcs
    fa, fb = inner_fillets(d)
    expected = [fb.centre, fa.centre * [-1, 1], fb.centre * [1, -1], fa.centre]
    for (centre, radius), c in zip(arcs, expected, strict=True):
        assert radius == pytest.approx(0.2, rel=1e-9)
        np.testing.assert_allclose(centre, c * 1e3, atol=1e-9)


def test_uniform_sides_match_the_hand_closed_form(tmp_path):
    _, auditor, area, arcs = _read_back(write_dxf(example(), tmp_path / "u.dxf").path)
    assert not auditor.has_errors
    assert area == pytest.approx(AREA_HAND_MM2, rel=1e-12)
    assert len(arcs) == 4


@pytest.mark.parametrize("changes", [
    dict(fillet_radius_mm=0.0), dict(corner_thickness_mm=1.2, taper_length_fraction=0.2, taper_exponent=2.0)])
def test_sharp_corners_and_curved_taper(tmp_path, changes):
    d = example(**changes)
    res = write_dxf(d, tmp_path / "v.dxf")
    _, auditor, area, arcs = _read_back(res.path)
    assert not auditor.has_errors
    assert area == pytest.approx(filleted_profile_area(d) * 1e6, rel=1e-6)  # p = 2: 512 chords per zone
    assert len(arcs) == (0 if changes.get("fillet_radius_mm") == 0.0 else 4)
    assert res.exact_edges == (changes.get("taper_exponent", 1.0) == 1.0)


def test_cli_export_dxf(tmp_path, capsys):
    out = tmp_path / "r.dxf"
    status, text, err = run(["export", "reference", "--out", str(out)], capsys)
    assert status == 0, err
    assert "4 fillet arcs" in text and "relative difference" in text and out.exists()
    status, _, err = run(["export", "reference", "--format", "dxf", "--units", "m",
                          "--out", str(tmp_path / "m.dxf")], capsys)
    assert status == 2 and one_line(err) and "--units" in err
    assert not (tmp_path / "m.dxf").exists()


def stack_of(n: int):
    """The reference as a series stack of n units (topology rhombus_stack)."""
    from vsu.design import design_from_dict, design_to_dict

    d = design_to_dict(load_design("reference"))
    d["topology"] = "rhombus_stack"
    d["geometry"]["units_in_series"] = n
    return design_from_dict(d)


def test_stack_dxf_has_every_unit(tmp_path):
    d = stack_of(3)
    res = write_dxf(d, tmp_path / "stack.dxf")
    _, auditor, area, arcs = _read_back(res.path, n_polylines=6)
    assert not auditor.has_errors
    assert area == pytest.approx(3 * filleted_profile_area(d) * 1e6, rel=1e-6)
    assert len(arcs) == 12 == res.n_arcs
