"""Flexure characterisation against references our code did not produce: the closed-form zero-load
stiffness, a finite difference of the computed load path, the exact elastica of one side (shooting with
scipy.integrate), quarter vs full model, mesh convergence, and eq. (1) for the reference design."""

import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest
from cli_helpers import completed as _run
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.flexure.law import paper_law
from vsu.cli._common import parse_loads
from vsu.design import load_design
from vsu.design.rhombus.offsets import corner_offsets
from vsu.errors import AnalysisError, InputError
from vsu.paper import PAPER_LOADS_N
from vsu.paths import data_path

REFERENCE = data_path("designs", "reference.toml")


@pytest.fixture(scope="module")
def uniform():
    """Straight uniform sides, beam modulus (so EA = E w h, EI = E w h^3 / 12 exactly)."""
    d = load_design(data_path("designs", "reference_start.toml"))
    return d.with_changes(corner_thickness_m=None, taper_length_fraction=0.0, section_modulus="beam")


@pytest.fixture(scope="module")
def reference():
    return characterise(load_design(REFERENCE), solid=False)


def _ea_ei(design):
    g = design.geometry
    e = design.effective_modulus_Pa
    return e * g.width_m * g.thickness_m, e * g.width_m * g.thickness_m**3 / 12


def _flexible_length(design):
    """Side length less the rigid corner offsets: the closed forms' guided-guided beam (the rigid links of
    the quarter model are the same as supports shifted to A' and B')."""
    off = corner_offsets(design)
    return design.geometry.side_length_m - off.acute_m - off.obtuse_m


@pytest.mark.parametrize("rule", ["root", "half", "none"])
@pytest.mark.parametrize("model", ["quarter", "full"])
def test_zero_load_stiffness_matches_closed_form(uniform, rule, model):
    d = uniform.with_changes(corner_offsets=rule)
    a = d.geometry.half_angle_rad
    L = _flexible_length(d)
    assert (L < d.geometry.side_length_m) == (rule != "none")
    ea, ei = _ea_ei(d)
    k0 = 1.0 / (math.cos(a) ** 2 * L / ea + math.sin(a) ** 2 * L**3 / (12 * ei))  # rigid corners
    r = characterise(d, [1.0, 2.0, 3.0], 8, model=model, solid=False, dense_points=3)
    # exact in the quarter model; the full model's corner links are LINK_FACTOR stiffer than the corner
    assert r.zero_load_stiffness_N_per_m == pytest.approx(k0, rel=1e-9 if model == "quarter" or rule == "none"
                                                          else 2e-4)


def test_tangent_equals_finite_difference_of_the_load_path(uniform):
    t, h = 500.0, 2.0
    r = characterise(uniform, [t - h, t, t + h], 32, solid=False, dense_points=3)
    fd = 2 * h / (r.elongation_m[2] - r.elongation_m[0])
    assert r.stiffness_N_per_m[1] == pytest.approx(fd, rel=2e-5)


def _elastica_elongation(design, t):
    """AC elongation of straight uniform sides by shooting on the extensible elastica of side AB.

    Side AB (arc length s from A) carries the axial pair F = t/2 along x (A pulled to -x, B held in x) and
    end moments that keep both end angles at alpha (rigid, symmetric corners). With theta the tangent angle
    and N = F cos(theta) the axial force: theta' = M / EI, M' = F (1 + N/EA) sin(theta),
    x' = (1 + N/EA) cos(theta). The unknown M(0) is found so that theta(L) = alpha;
    delta = 2 (x(L) - L cos a).
    """
    a = design.geometry.half_angle_rad
    L = _flexible_length(design)  # the rigid offsets keep their angle: only A'B' bends
    ea, ei = _ea_ei(design)
    F = t / 2

    def rhs(s, y):
        th, m, x = y
        stretch = 1 + F * math.cos(th) / ea
        return [m / ei, F * stretch * math.sin(th), stretch * math.cos(th)]

    def end_angle(m0):
        sol = solve_ivp(rhs, (0, L), [a, m0, 0.0], rtol=1e-12, atol=1e-15)
        return sol.y[0, -1] - a, sol.y[2, -1]

    m_scale = F * L * math.sin(a)
    m0 = brentq(lambda m: end_angle(m)[0], -m_scale, m_scale, xtol=1e-14)
    return 2 * (end_angle(m0)[1] - L * math.cos(a))


@pytest.mark.parametrize("rule", ["root", "none"])
def test_large_deflection_matches_the_elastica(uniform, rule):
    loads = [100.0, 500.0, 900.0]
    design = uniform.with_changes(corner_offsets=rule)
    r = characterise(design, loads, 64, solid=False, dense_points=3)
    for t, d in zip(loads, r.elongation_m, strict=True):
        ref = _elastica_elongation(design, t)
        assert d == pytest.approx(ref, rel=2e-4), t
    # and the reference is not trivially linear: the elongation at 900 N is far below 9 x that at 100 N
    assert r.elongation_m[2] < 5 * r.elongation_m[0]


@pytest.mark.parametrize("rule", ["root", "half", "none"])
def test_quarter_and_full_models_agree(rule):
    """Without offsets the two are the same model; with them the full model's corner links (LINK_FACTOR
    times the corner section) stand for the quarter model's exact rigid offsets (measured: up to 4e-5)."""
    d = load_design(REFERENCE).with_changes(corner_offsets=rule)
    q = characterise(d, PAPER_LOADS_N, 32, model="quarter", solid=False, dense_points=5)
    f = characterise(d, PAPER_LOADS_N, 32, model="full", solid=False, dense_points=5)
    tol = 1e-8 if rule == "none" else 1e-4
    assert np.allclose(q.stiffness_N_per_m, f.stiffness_N_per_m, rtol=tol)
    assert np.allclose(q.elongation_m, f.elongation_m, rtol=tol)
    assert np.allclose(q.max_stress_Pa, f.max_stress_Pa, rtol=max(tol * 2, 1e-6))
    links = {"none": 0, "root": 4, "half": 8}[rule]  # root: no offset at B and D (t* < 0.29 h there)
    assert f.mesh.flexible.sum() == 4 * 32 and (~f.mesh.flexible).sum() == links


def test_mesh_convergence_slope_and_default_mesh():
    d = load_design(REFERENCE)
    ns = [16, 32, 64, 128]
    k = [characterise(d, [300.0, 600.0, 900.0], n, solid=False, dense_points=3).stiffness_N_per_m[-1]
         for n in ns + [512]]
    err = np.abs(np.array(k[:-1]) - k[-1])
    slope = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert 1.6 < slope < 2.4, (err, slope)
    default = characterise(d, [300.0, 600.0, 900.0], None, solid=False, dense_points=3).stiffness_N_per_m[-1]
    assert abs(default - k[-1]) / k[-1] < 1e-3


def test_reference_design_regenerates_eq1(reference):
    err = reference.errors_against(paper_law())
    assert np.all(np.abs(err) < 0.005), err
    assert reference.min_safety_factor >= 1.2
    assert reference.section_modulus == "plate"
    # eq. (1)'s own range and straight-line R^2 on the same loads (docs/paper-notes.md: ~13.3, ~0.973)
    assert reference.range == pytest.approx(13.26, rel=0.01)
    assert reference.linearity.r2 == pytest.approx(0.973, abs=0.003)
    # elongation at 900 N against the integral of 1/k_v of eq. (1) (docs/paper-notes.md: about 9.5 mm)
    assert reference.elongation_m[-1] == pytest.approx(paper_law().elongation(900.0), rel=0.01)


def test_stress_is_axial_plus_bending(uniform):
    """Peak stress at 1 N agrees with the linear closed form for guided-guided sides at the corner."""
    g = uniform.geometry
    a, h, w = g.half_angle_rad, g.thickness_m, g.width_m
    L = _flexible_length(uniform)  # the peak moment is at A', where the flexible side starts
    r = characterise(uniform, [1e-3, 2e-3, 3e-3], 64, solid=False, dense_points=3)
    F = 1e-3 / 2  # per side
    ea, ei = _ea_ei(uniform)
    # transverse component F sin(a) bends a guided-guided beam: M_end = F sin(a) L / 2; axial F cos(a)
    sigma = F * math.cos(a) / (w * h) + 6 * (F * math.sin(a) * L / 2) / (w * h**2)
    assert r.max_stress_Pa[0] == pytest.approx(sigma, rel=1e-3)


def test_bad_loads_are_rejected():
    with pytest.raises(InputError, match="loads"):
        parse_loads("100:50:10")
    with pytest.raises(InputError):
        characterise(load_design(REFERENCE), [100.0, -5.0, 300.0])
    with pytest.raises(InputError, match="elements_per_side"):
        characterise(load_design(REFERENCE), None, 1)
    assert parse_loads("100:900:100") == PAPER_LOADS_N


def test_colliding_sides_are_reported():
    """A flat rhombus whose sides close onto each other: reported as a collision, with the load reached
    (without corner offsets: with them, this design's sides are rigid over the 1.85 mm where they would
    touch, and carry the load)."""
    d = load_design(REFERENCE).with_changes(half_angle_deg=3.0, corner_thickness_m=None, thickness_mm=0.2,
                                            taper_length_fraction=0.0, corner_offsets="none")
    with pytest.raises(AnalysisError, match="collide"):
        characterise(d, [100.0, 5000.0, 20000.0], 32, solid=False)


def test_cli_json_contract(tmp_path):
    out = _run("characterise", str(REFERENCE), "--json", "--elements-per-side", "16", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    for key in ("design", "section_modulus", "points", "fit", "linearity", "range", "mass_g", "volume_mm3"):
        assert key in d
    assert d["section_modulus"] in ("beam", "plate")
    assert set(d["points"][0]) >= {"force_N", "elongation_mm", "stiffness_N_per_m", "max_stress_MPa",
                                   "safety_factor"}
    assert set(d["fit"]) >= {"a", "b", "c", "r2", "max_rel_error"}
    assert set(d["linearity"]) >= {"r2", "max_deviation"}
    assert len(d["points"]) == 9
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["reference.stl", "reference_dense.csv", "reference_fatigue.csv", "reference_points.csv",
                     "reference_width.csv"]
    assert d["width_model"] == "plate-strip"  # every output names the width model (the design's key, default)
    header = (tmp_path / "reference_points.csv").read_text().splitlines()[0]
    assert header.startswith("force_N,elongation_mm,stiffness_N_per_m,max_stress_MPa")


def test_cli_bad_input_exits_2_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(re.sub(r"(?m)^thickness_mm = ", "thickness_mm = -", REFERENCE.read_text()))
    out_dir = tmp_path / "out"
    for args in (["characterise", str(bad), "--out", str(out_dir)],
                 ["characterise", str(REFERENCE), "--loads", "abc", "--out", str(out_dir)],
                 ["characterise", str(tmp_path / "missing.toml")]):
        out = _run(*args)
        assert out.returncode == 2, out
        assert "Traceback" not in out.stderr and out.stderr.count("\n") == 1
    assert not out_dir.exists()


def test_public_api_vsu_characterise_is_callable_in_any_import_order():
    code = ("from vsu.analysis.flexure.characterise import CharacterisationResult\nimport vsu\n"
            f"r = vsu.characterise(vsu.load_design({str(REFERENCE)!r}), loads_N=[100, 500, 900], "
            "elements_per_side=8, solid=False)\nassert isinstance(r, CharacterisationResult)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_sides_too_thick_for_the_beam_model_are_rejected():
    d = load_design(REFERENCE).with_changes(thickness_mm=6.0, corner_thickness_m=None,
                                            taper_length_fraction=0.0)
    with pytest.raises(InputError, match="side length / thickness >= 10") as info:
        characterise(d, solid=False)
    assert "geometry.thickness_mm" in str(info.value)


def test_no_false_collision_on_fine_meshes():
    """The inner edge is offset along the side's normal; near the corner junction nothing is checked."""
    # the plane-strain beam: the test is about the mesh's collision check, not the width model
    # a false collision raises AnalysisError; without one, 1000 elements per side give the mesh-converged k
    # (the default: Richardson-extrapolated from 32/64), not a stored number of ours (measured 1.8e-6 apart)
    loads = [100.0, 500.0, 900.0]
    r = characterise(load_design(REFERENCE), loads, 1000, solid=False, dense_points=3, width_model="none")
    converged = characterise(load_design(REFERENCE), loads, solid=False, dense_points=3, width_model="none")
    assert np.allclose(r.stiffness_N_per_m, converged.stiffness_N_per_m, rtol=1e-5, atol=0)


def test_stress_at_a_very_short_taper_is_that_of_the_thin_section():
    """A taper shorter than half an element must not hide the thin section next to the corner: the peak
    stress converges to that of uniform sides of the mid-side thickness (same stiffness, same moment)."""
    base = load_design(REFERENCE).with_changes(thickness_mm=0.45, corner_thickness_mm=0.9)
    short = base.with_changes(taper_length_fraction=1e-5)
    uniform = base.with_changes(corner_thickness_m=None, taper_length_fraction=0.0)
    ref = characterise(uniform, [100.0, 500.0, 900.0], 256, solid=False, dense_points=3).min_safety_factor
    for n in (16, 64):
        sf = characterise(short, [100.0, 500.0, 900.0], n, solid=False, dense_points=3).min_safety_factor
        assert sf == pytest.approx(ref, rel=0.02), n


def test_linearity_does_not_depend_on_how_the_loads_are_spaced():
    d = load_design(REFERENCE)
    a = characterise(d, [100.0, 500.0, 900.0], 16, solid=False).linearity.r2
    b = characterise(d, [100.0, 101.0, 102.0, 103.0, 900.0], 16, solid=False).linearity.r2
    assert a == pytest.approx(b, abs=1e-10)  # the extra levels change Newton's iterates by round-off
