"""Inner-corner fillets (vsu.design.fillet), the continuum meshes and load schedules: no ccx needed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from design_helpers import example

from vsu.analysis.continuum.run import central_stiffness
from vsu.design import load_design, solid
from vsu.design.rhombus import fillet as F
from vsu.design.rhombus.continuum_deck import continuum_deck, load_schedule
from vsu.design.rhombus.continuum_mesh import MESH_PRESETS, extrude, mesh_2d
from vsu.design.rhombus.geometry import profile_area, side_frames
from vsu.errors import InputError

TAPERED = dict(corner_thickness_mm=0.6, taper_length_fraction=0.1)


def _kite_less_sector(r: float, beta: float) -> float:
    """Area between two straight edges meeting at the half-angle beta and the arc of radius r tangent to
    both, one half: the kite vertex-tangent point-centre less the sector,
    r^2 (cot(beta) - (pi/2 - beta)) / 2."""
    return r * r * (1.0 / math.tan(beta) - (math.pi / 2.0 - beta)) / 2.0


@pytest.mark.parametrize("r_mm", [0.05, 0.2, 1.0])
def test_uniform_fillet_area_is_the_closed_form(r_mm):
    d = example(fillet_radius_mm=r_mm)
    a, r = d.geometry.half_angle_rad, r_mm * 1e-3
    exact = 4.0 * (_kite_less_sector(r, a) + _kite_less_sector(r, math.pi / 2 - a))
    assert F.fillet_area_added(d) == pytest.approx(exact, rel=1e-12)
    assert F.filleted_profile_area(d) == pytest.approx(profile_area(d) + exact, rel=1e-14)


@pytest.mark.parametrize("changes", [TAPERED, dict(TAPERED, taper_exponent=2.0),
                                     dict(TAPERED, taper_exponent=0.5)])
def test_arc_is_tangent_to_the_tapered_edge_and_centred_on_the_diagonal(changes):
    d = example(**changes)
    g = d.geometry
    f = side_frames(g)
    for fil, axis in zip(F.inner_fillets(d), (1, 0), strict=True):
        assert fil.centre[axis] == 0.0
        s, ds = fil.tangent_tau_m / g.side_length_m, 1e-7
        # dh/dtau by a central difference of the thickness law (the tangent point is inside a taper zone)
        slope = float(np.diff(g.thickness_at(np.array([s - ds, s + ds])))[0]) / (2 * ds * g.side_length_m)
        tangent = f.direction[0] - 0.5 * slope * f.normal[0]
        radius = fil.tangent_point - fil.centre
        assert abs(radius @ tangent) <= 1e-9 * np.linalg.norm(radius) * np.linalg.norm(tangent)
        assert np.linalg.norm(radius) == pytest.approx(fil.radius_m, rel=1e-9)
        assert np.linalg.norm(fil.root_point - fil.centre) == pytest.approx(fil.radius_m, rel=1e-12)


@pytest.mark.parametrize("changes", [{}, TAPERED, dict(TAPERED, taper_exponent=2.0)])
def test_exact_area_against_the_manifold3d_volume(changes):
    d = example(**changes)
    props = solid.solid_properties(d, n_taper=256)
    assert props.volume_m3 == pytest.approx(F.filleted_volume(d), rel=2e-6)  # chords of the arcs and tapers
    assert F.filleted_volume(d) > profile_area(d) * d.geometry.width_m  # the fillets add material


def test_stl_holds_the_fillet_not_the_sharp_corner(tmp_path):
    import trimesh

    d = load_design("reference")
    path = solid.export_mesh(d, tmp_path / "r.stl", units="m")
    v = np.asarray(trimesh.load(path, force="mesh").vertices)[:, :2]
    fa, _ = F.inner_fillets(d)
    sharp = F.filleted_inner_profile(d.with_changes(fillet_radius_mm=0.0))
    corner = sharp[np.argmin(np.abs(sharp[:, 1]) + (sharp[:, 0] > 0))]  # the sharp inner vertex at A
    assert np.min(np.linalg.norm(v - fa.root_point, axis=1)) < 1e-6  # float32 STL
    assert np.min(np.linalg.norm(v - corner, axis=1)) > 0.5 * np.linalg.norm(corner - fa.root_point)
    arc = np.linalg.norm(v - fa.centre, axis=1)
    assert np.sum(np.abs(arc - fa.radius_m) < 1e-6) >= 2 * solid.N_ARC  # the arc's vertices, both faces


def test_fillet_beyond_the_taper_is_bad_input():
    d = example(corner_thickness_mm=0.6, taper_length_fraction=0.005, fillet_radius_mm=0.5)
    with pytest.raises(InputError, match="fillet_radius_mm.*taper zone"):
        F.inner_fillets(d)


def test_sharp_design_has_no_fillet():
    d = example(fillet_radius_mm=0.0)
    assert F.inner_fillets(d) is None and F.fillet_area_added(d) == 0.0


@pytest.mark.parametrize("model", ["2d", "3d"])
def test_continuum_mesh_fills_the_quarter_profile(model):
    d = load_design("reference")
    m = mesh_2d(d, MESH_PRESETS[model]["coarse"])
    c = m.nodes[m.elements[:, :4]]
    x, y = c[..., 0], c[..., 1]
    area = 0.5 * ((x * np.roll(y, -1, 1)).sum(1) - (np.roll(x, -1, 1) * y).sum(1))
    assert area.min() > 0  # counter-clockwise, no folded element
    assert 4 * area.sum() == pytest.approx(F.filleted_profile_area(d), rel=1e-4)  # straight-sided corners
    fa, fb = F.inner_fillets(d)
    on_arc = m.nodes[m.inner_edge]
    for fil in (fa, fb):
        near = np.linalg.norm(on_arc - fil.centre, axis=1)
        assert np.sum(np.abs(near - fil.radius_m) < 1e-12) >= 2 * MESH_PRESETS[model]["coarse"].arc_elements
    assert np.all(m.nodes[m.cut_a, 1] == 0.0) and np.all(m.nodes[m.cut_b, 0] == 0.0)
    if model == "3d":
        m3 = extrude(m, d.geometry.width_m / 2)
        assert m3.elements.shape[1] == 20 and m3.elements.min() >= 0
        assert m3.nodes[:, 2].min() == 0.0 and m3.nodes[:, 2].max() == pytest.approx(d.geometry.width_m / 2)


def test_load_schedule_holds_each_stencil_and_no_long_step():
    sch = load_schedule([100.0, 250.0, 900.0], 50.0)
    steps = np.r_[0.0, sch.steps_N]
    assert np.diff(steps).max() <= 50.0 + 1e-9 and steps[-1] == 1000.0  # the load + 2 steps, as before
    for t, pts in zip(sch.loads_N, sch.stencils_N, strict=True):  # 7 step ends (or 0) around each load
        assert len(pts) == 7 and t in pts and all(np.isclose(steps, x).any() for x in pts)
    assert sch.stencils_N[0] == (0.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0)  # from 0 N up
    assert sch.stencils_N[-1][-1] == 1000.0 and sch.stencils_N[-1][0] == 700.0  # to the top down
    assert max(load_schedule([30.0], 50.0).spacing_N) == 50.0
    with pytest.raises(InputError):
        load_schedule([0.0, 100.0], 50.0)


def test_central_differences_are_exact_for_quartics():
    sch = load_schedule([100.0, 300.0], 50.0)
    t = np.asarray(sch.steps_N)
    delta = 1e-4 * t - 2e-8 * t**2 + 3e-12 * t**3 - 1e-15 * t**4  # (and sextics: the seven-point stencil)
    d, k = central_stiffness(sch, delta)
    tt = np.asarray(sch.loads_N)
    slope = 1e-4 - 4e-8 * tt + 9e-12 * tt**2 - 4e-15 * tt**3
    np.testing.assert_allclose(k, 1.0 / slope, rtol=1e-12)


def test_continuum_deck_text():
    d = load_design("reference")
    deck = continuum_deck(d, "3d", "coarse", [100.0, 200.0])
    assert deck.element == "C3D20R" and deck.text.count("*STEP") == len(deck.schedule.steps_N)
    assert "SYMZ, 3, 3" in deck.text and f"REF, 1, {-0.25 * deck.schedule.steps_N[-1]:.12e}" in deck.text
    with pytest.raises(InputError, match="continuum"):
        continuum_deck(d, "4d")
    with pytest.raises(InputError, match="mesh"):
        continuum_deck(d, "2d", "huge")
