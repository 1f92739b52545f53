"""Rigid corner offsets (vsu.design.offsets) against closed forms of the geometry, and the switch that turns
them off: design key, CLI option, and what every output says."""

import json
import math

import pytest
from cli_helpers import completed as _run
from design_helpers import example

from vsu.analysis.flexure.characterise import characterise
from vsu.design import design_from_dict, design_to_dict, load_design
from vsu.design.rhombus.offsets import FILLET_GAMMA, ROOT_ALPHA, corner_offsets, fillet_tangent_distance
from vsu.errors import InputError


def _uniform(r_mm=0.0, **changes):
    return example(fillet_radius_mm=r_mm, **changes)


def test_meeting_distance_and_rules_of_uniform_sides():
    """Straight sides of thickness h: the inner edges meet at t* = h / (2 tan phi) from each corner."""
    d = _uniform()
    g = d.geometry
    a, h = g.half_angle_rad, g.thickness_m
    t_a, t_b = h / (2 * math.tan(a)), h / (2 * math.tan(math.pi / 2 - a))
    root = corner_offsets(d, "root")
    assert (root.meeting_acute_m, root.meeting_obtuse_m) == pytest.approx((t_a, t_b), rel=1e-12)
    assert root.acute_m == pytest.approx(t_a - ROOT_ALPHA * h, rel=1e-12)
    assert root.obtuse_m == max(0.0, t_b - ROOT_ALPHA * h) == 0.0  # 0.12 mm < 0.29 h: no offset at B
    half = corner_offsets(d, "half")
    assert (half.acute_m, half.obtuse_m) == pytest.approx((t_a / 2, t_b / 2), rel=1e-12)
    none = corner_offsets(d, "none")
    assert (none.acute_m, none.obtuse_m, none.any) == (0.0, 0.0, False)
    assert root.span == pytest.approx((root.acute_m / g.side_length_m, 1.0), rel=1e-12)


@pytest.mark.parametrize("r_mm", [0.05, 0.2, 0.5])
def test_fillet_tangent_point_of_straight_edges(r_mm):
    """A circle of radius r in a corner of half-angle phi between two straight edges touches them r / tan(phi)
    from the vertex; from the tangent point the half arc turns pi/2 - phi to the bisector (the diagonal)."""
    d = _uniform(r_mm)
    g = d.geometry
    r, a, h = r_mm * 1e-3, g.half_angle_rad, g.thickness_m
    for corner, phi in (("A", a), ("B", math.pi / 2 - a)):
        x_t, u_d, e_d = fillet_tangent_distance(d, corner, r)
        assert x_t == pytest.approx(h / (2 * math.tan(phi)) + r / math.tan(phi), rel=1e-9)
        assert u_d == pytest.approx(r * math.cos(phi), rel=1e-12)
        assert e_d == pytest.approx(r * (1 - math.sin(phi)), rel=1e-12)


def test_fillet_moves_the_exit_by_the_rule_and_vanishes_with_r():
    d = _uniform(0.2)
    g = d.geometry
    r, a, h = 0.2e-3, g.half_angle_rad, g.thickness_m
    off = corner_offsets(d)
    x_t = h / (2 * math.tan(a)) + r / math.tan(a)
    e = FILLET_GAMMA * h  # below the arc's depth at the diagonal, r (1 - sin a): on the arc
    assert e < r * (1 - math.sin(a))
    assert off.exit_acute_m == pytest.approx(x_t - math.sqrt(r * r - (r - e) ** 2), rel=1e-9)
    assert off.acute_m == pytest.approx(off.exit_acute_m - ROOT_ALPHA * h, rel=1e-9)
    sharp = corner_offsets(_uniform(0.0))
    tiny = corner_offsets(_uniform(1e-6))
    assert tiny.acute_m == pytest.approx(sharp.acute_m, abs=2e-9)  # continuous as r -> 0
    assert off.acute_m > sharp.acute_m


def test_design_key_round_trip_and_bad_value():
    d = load_design("reference")
    assert d.corner_offsets == "root"
    raw = design_to_dict(d)
    assert raw["corner_offsets"] == "root"
    assert design_from_dict({**raw, "corner_offsets": "none"}).corner_offsets == "none"
    with pytest.raises(InputError, match="corner_offsets") as info:
        design_from_dict({**raw, "corner_offsets": "rigid"})
    assert "root, half, none" in str(info.value)
    with pytest.raises(InputError, match="corner_offsets"):
        d.with_changes(corner_offsets="sometimes")


def test_offsets_stiffen_the_beam_by_the_measured_amount():
    """The offsets take about 0.5 mm of each 56 mm side: k_v rises by 1.2 % at 100 N and 0.3 % at 900 N
    (research against 2D CPE8R: the beam without them is that much too soft; docs/notes)."""
    d = load_design("reference")
    on = characterise(d, [100.0, 500.0, 900.0], 64, solid=False, dense_points=3)
    off = characterise(d.with_changes(corner_offsets="none"), [100.0, 500.0, 900.0], 64, solid=False,
                       dense_points=3)
    gain = on.stiffness_N_per_m / off.stiffness_N_per_m - 1
    assert 0.008 < gain[0] < 0.016 and 0.001 < gain[-1] < 0.006, gain
    assert on.corner_offsets.rule == "root" and off.corner_offsets.rule == "none"


def test_cli_switch_and_outputs_name_the_model(tmp_path):
    out = _run("characterise", "reference", "--elements-per-side", "16", "--json", "--corner-offsets", "none")
    assert out.returncode == 0, out.stderr
    js = json.loads(out.stdout)
    assert js["corner_offsets"] == "none" and js["corner_offset_A_mm"] == 0.0
    assert js["design"]["corner_offsets"] == "none"
    default = json.loads(_run("characterise", "reference", "--elements-per-side", "16", "--json").stdout)
    assert default["corner_offsets"] == "root" and default["corner_offset_A_mm"] > 0.3
    assert default["points"][0]["stiffness_N_per_m"] > js["points"][0]["stiffness_N_per_m"]
    text = _run("characterise", "reference", "--elements-per-side", "16", "--out", str(tmp_path)).stdout
    assert "corner offsets root: rigid" in text
    rows = (tmp_path / "reference_points.csv").read_text().splitlines()
    head = rows[0].split(",")  # the model a row used: corner offsets, width model, discretisation
    assert head[-5:] == ["corner_offsets", "width_model", "elements_per_side", "discretisation",
                         "stiffness_error_estimate_N_per_m"]
    assert ",root,plate-strip,16," in rows[1] and "one mesh" in rows[1]
    bad = _run("characterise", "reference", "--corner-offsets", "rigid")
    assert bad.returncode == 2 and "--corner-offsets" in bad.stderr
