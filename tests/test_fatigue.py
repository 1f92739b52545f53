"""Issue 12: the product's stress measure, the notch and the fatigue assessment, checked against references
our code did not produce (textbook worked problems, hand calculations, closed forms, an independent fit of
the same chart, continuum runs), and the CLI's handling of the tension cycle."""

import dataclasses
import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import completed as _run

import vsu
from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.strength.fatigue import (
    assess_fatigue,
    basquin_life,
    check_tension_cycle,
    fatigue_safety_factor,
    fully_reversed_strength,
)
from vsu.analysis.strength.notch import (
    CALIBRATED_HALF_ANGLE_RANGE_DEG,
    StressConcentration,
    corner_stress_concentration,
    fatigue_notch_factor,
    notch_sensitivity,
    peterson_kt,
)
from vsu.analysis.strength.stress import fibre_stresses, stress_measure, von_mises_factor
from vsu.design.schema import design_from_dict, load_material
from vsu.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = ROOT / "data" / "sensitivity"
MPA = 1e6
N = 16  # elements per side: enough for the stresses' comparisons below


# --------------------------------------------------------------------------------- mean-stress criteria

def test_goodman_gerber_asme_elliptic_against_shigley_worked_problem():
    # Budynas & Nisbett, Shigley's Mechanical Engineering Design, 8th ed., Solutions Manual, problem 6-12:
    # sigma_a = 172 MPa, sigma_m = 178.4 MPa, S_e = 276 MPa, S_ut = 551 MPa, S_y = 413 MPa; printed
    # n_f = 1.06 (modified Goodman, Table 6-6), 1.31 (Gerber, Table 6-7), 1.32 (ASME-elliptic, Table 6-8)
    args = (172 * MPA, 178.4 * MPA, 276 * MPA, 551 * MPA, 413 * MPA)
    assert float(fatigue_safety_factor(*args, "goodman")) == pytest.approx(1.06, abs=0.005)
    assert float(fatigue_safety_factor(*args, "gerber")) == pytest.approx(1.31, abs=0.005)
    assert float(fatigue_safety_factor(*args, "asme-elliptic")) == pytest.approx(1.32, abs=0.005)


def test_fully_reversed_stress_against_shigley_worked_problem():
    # the same manual, problem 6-15: sigma_a = 358.5 MPa, sigma_m = 0, S_e = 276 MPa: n_f = 0.77 by all three
    for criterion in ("goodman", "gerber", "asme-elliptic"):
        n = float(fatigue_safety_factor(358.5 * MPA, 0.0, 276 * MPA, 551 * MPA, 413 * MPA, criterion))
        assert n == pytest.approx(0.77, abs=0.005), criterion


def test_a_compressive_mean_stress_is_not_credited():
    # Shigley 9th ed., sec. 6-12 (Fig. 6-25): with a compressive midrange stress, failure when sigma_a = S_e
    n = fatigue_safety_factor(100 * MPA, -300 * MPA, 250 * MPA, 600 * MPA, 500 * MPA, "goodman")
    assert float(n) == pytest.approx(2.5)


def test_basquin_life_against_shigley_hand_calculation():
    # Shigley 8th ed. Solutions Manual, problem 6-15: S_ut = 551 MPa, f = 0.9, S_e = 276 MPa;
    # a = (0.9 x 551)^2 / 276 = 891.0 MPa, b = -(1/3) log10(0.9 x 551 / 276) = -0.084 828 (eqs. 6-14, 6-15);
    # N = (358.5 / 891.0)^(1 / -0.084 828) = 45 800 cycles (eq. 6-16). That S-N line, S = a N^b, is Basquin's
    # sigma_a = sigma'_f (2 N)^b with sigma'_f = a / 2^b.
    a = (0.9 * 551) ** 2 / 276
    b = -math.log10(0.9 * 551 / 276) / 3
    assert a == pytest.approx(891.0, abs=0.05) and b == pytest.approx(-0.084828, abs=1e-6)
    life = basquin_life(358.5 * MPA, 0.0, a * MPA / 2.0**b, b, 551 * MPA)
    assert life == pytest.approx(45_800, rel=0.005)
    # hand calculation with a mean stress: sigma_ar = 200 / (1 - 100 / 500) = 250 MPa (Goodman),
    # N = 0.5 (250 / 1000)^(1 / -0.1) = 0.5 x 4^10 = 524 288
    assert basquin_life(200 * MPA, 100 * MPA, 1000 * MPA, -0.1, 500 * MPA) == pytest.approx(524_288, rel=1e-9)


def test_fatigue_strength_at_another_stress_ratio_is_converted_along_goodman():
    # R = 0: amplitude 200 MPa with mean 200 MPa; S_ut 600 MPa: S_e = 200 / (1 - 200 / 600) = 300 MPa
    assert fully_reversed_strength(200 * MPA, 0.0, 600 * MPA) == pytest.approx(300 * MPA)
    assert fully_reversed_strength(200 * MPA, -1.0, 600 * MPA) == 200 * MPA


# ---------------------------------------------------------------------------------------- von Mises

def test_plane_strain_von_mises_closed_form():
    for nu in (0.0, 0.28, 0.3, 0.34, 0.4):
        s1, s2, s3 = 1.0, nu, 0.0  # sigma_x, sigma_z = nu sigma_x (plane strain), sigma_y = 0 at the face
        vm = math.sqrt(((s1 - s2) ** 2 + (s2 - s3) ** 2 + (s3 - s1) ** 2) / 2.0)
        assert von_mises_factor("plane strain", nu) == pytest.approx(vm, rel=1e-15)
    # the issue-12 prototype's results/fillet.md (not in the repository): "Plane-strain von Mises of a beam
    # fibre stress: 0.8888 sigma_xx for nu = 0.3"; the CPE8R runs gave 0.892..0.896 at s = 0.133
    assert von_mises_factor("plane strain", 0.3) == pytest.approx(0.8888, abs=5e-5)
    assert von_mises_factor("plane stress", 0.3) == 1.0


def test_the_product_stress_is_von_mises_and_says_so():
    ref = vsu.load_design("reference")
    res = characterise(ref, elements_per_side=N)
    assert res.stress_measure == "von Mises, plane strain" == stress_measure("plate")
    f = von_mises_factor("plane strain", ref.material.poisson_ratio)
    np.testing.assert_allclose(res.max_stress_Pa, f * res.max_normal_stress_Pa, rtol=1e-14)
    np.testing.assert_allclose(res.safety_factor, ref.material.yield_strength_Pa / res.max_stress_Pa)
    assert "von Mises, plane strain" in res.safety.stress_text()
    beam = ref.with_changes(section_modulus="beam")  # narrow strip: plane stress, the fibre stress itself
    rb = characterise(beam, elements_per_side=N)
    assert rb.stress_measure == "von Mises, plane stress"
    np.testing.assert_allclose(rb.max_stress_Pa, rb.max_normal_stress_Pa, rtol=1e-14)


def test_signed_fibre_stresses_reproduce_the_peak_normal_stress():
    q = np.array([[[10.0, 0.3, -0.2], [-5.0, -0.1, 0.4]]])
    h = np.array([[1e-3, 1.1e-3], [1.2e-3, 1e-3]])
    w = 0.02
    sig = fibre_stresses(q, h, w)
    peak = np.abs(q[..., 0])[..., None] / (w * h) + 6 * np.abs(q[..., 1:3]) / (w * h**2)
    np.testing.assert_allclose(np.abs(sig).max(axis=-1), peak, rtol=1e-14)


# -------------------------------------------------------------------------------------------- notch

#: continuum runs of the reference (CPE8R, the issue-12 prototype's results/fillet.md): r [mm] -> (K_A, K_B)
CONTINUUM_K = {0.05: (2.37, 2.59), 0.1: (1.82, 2.03), 0.2: (1.43, 1.58), 0.3: (1.29, 1.36), 0.5: (1.19, 1.20)}


def _roark_rectangular_bending(t_over_r, x):
    # Young & Budynas, Roark's Formulas for Stress and Strain, 7th ed., table 17.1: square shoulder with
    # fillet in a member of rectangular section, in-plane bending (an independent fit of Peterson's chart)
    s = math.sqrt(t_over_r)
    if t_over_r <= 2.0:
        c = (1.007 + 1.000 * s - 0.031 * t_over_r, -0.270 - 2.404 * s + 0.749 * t_over_r,
             0.677 + 1.133 * s - 0.904 * t_over_r, -0.414 + 0.271 * s + 0.186 * t_over_r)
    else:
        c = (1.042 + 0.982 * s - 0.036 * t_over_r, -3.599 + 1.619 * s - 0.431 * t_over_r,
             6.084 - 5.607 * s + 1.158 * t_over_r, -2.527 + 3.006 * s - 0.691 * t_over_r)
    return c[0] + c[1] * x + c[2] * x**2 + c[3] * x**3


@pytest.mark.parametrize("h_over_d, r_over_d", [(1.1, 0.1), (1.2, 0.05), (1.5, 0.05), (1.5, 0.1), (2.0, 0.05),
                                                  (2.0, 0.1), (2.0, 0.3)])
def test_peterson_fit_agrees_with_roarks_fit_of_the_same_chart(h_over_d, r_over_d):
    # we could not read the published chart here; Roark's table 17.1 fits the same Peterson chart
    # independently; the two fits agree within 5 % (H/d = 2, r/d = 0.1: 1.951 against 1.917; r/d = 0.3:
    # 1.308 against 1.373, the largest difference)
    t = (h_over_d - 1.0) / 2.0
    x = 2.0 * t / h_over_d
    roark = _roark_rectangular_bending(t / r_over_d, x)
    assert peterson_kt(t / r_over_d, x) == pytest.approx(roark, rel=0.05)


def test_corrected_kt_is_conservative_against_the_continuum_and_peterson_alone_is_not():
    ref = vsu.load_design("reference")
    d = ref.geometry.corner_thickness_used_m
    for r_mm, (ka, kb) in CONTINUUM_K.items():
        g = dataclasses.replace(ref.geometry, fillet_radius_m=r_mm * 1e-3)
        sc = corner_stress_concentration(dataclasses.replace(ref, geometry=g))
        assert sc.reliable and not sc.singular
        assert ka <= sc.kt_A <= 1.16 * ka, r_mm  # +0.7 to +15.5 %
        assert kb <= sc.kt_B <= 1.29 * kb, r_mm  # +0.7 to +28.7 %
        plain = peterson_kt((d / 2) / (r_mm * 1e-3), 0.5)
        assert plain < min(ka, kb), r_mm  # the uncorrected shoulder formula is not conservative here
    g = dataclasses.replace(ref.geometry, fillet_radius_m=0.2e-3)  # the default radius: within 1 %
    sc = corner_stress_concentration(dataclasses.replace(ref, geometry=g))
    assert sc.kt_A == pytest.approx(1.43, rel=0.01) and sc.kt_B == pytest.approx(1.58, rel=0.01)


def test_a_sharp_corner_is_singular_and_never_given_a_finite_kt():
    ref = vsu.load_design("reference")
    sharp = dataclasses.replace(ref, geometry=dataclasses.replace(ref.geometry, fillet_radius_m=0.0))
    sc = corner_stress_concentration(sharp)
    assert sc.singular and math.isnan(sc.kt_A) and math.isnan(sc.kt_B) and not sc.reliable
    assert "singular" in sc.source
    with pytest.raises(InputError):
        StressConcentration(3.0, 3.0, "sharp", singular=True)
    with pytest.raises(InputError):
        StressConcentration(0.9, 1.2, "below 1")
    al = vsu.load_design(VARIANTS / "al7075_t6.toml")
    al_sharp = dataclasses.replace(al, geometry=dataclasses.replace(al.geometry, fillet_radius_m=0.0))
    fa = assess_fatigue(characterise(al_sharp, elements_per_side=N))
    assert not fa.assessable and "singular" in fa.reason and fa.notch_yields is True
    assert "unbounded" in fa.warning("x")


def test_peterson_notch_sensitivity():
    # q = 1 / (1 + a / r): a = 0.635 mm (aluminium alloys), r = 0.2 mm: q = 0.2395; Kt 1.6 -> Kf = 1.1437
    assert notch_sensitivity(0.2e-3, 0.635e-3) == pytest.approx(1 / (1 + 0.635 / 0.2))
    assert fatigue_notch_factor(1.6, 0.2e-3, 0.635e-3) == pytest.approx(1 + 0.6 / (1 + 0.635 / 0.2))
    assert fatigue_notch_factor(1.6, 0.2e-3, None) == 1.6  # no constant: the full Kt


# ------------------------------------------------------------------------------------------ fatigue

def test_fatigue_of_the_aluminium_variant_uses_the_actual_stresses():
    res = characterise(vsu.load_design(VARIANTS / "al7075_t6.toml"), elements_per_side=N)
    fa = assess_fatigue(res, (100.0, 900.0))
    assert fa.assessable and fa.meets is False and fa.verdict == "fails" and fa.mark == "fatigue"
    assert fa.critical_section.startswith("corner")
    assert fa.fatigue_strength_Pa == 159 * MPA and fa.fatigue_cycles == 5e8
    # sigma_m and sigma_a from the two states, not from a linear scaling of one
    assert fa.mean_stress_Pa == pytest.approx(0.5 * (fa.sigma_max_Pa + fa.sigma_min_Pa))
    assert fa.alternating_stress_Pa == pytest.approx(0.5 * abs(fa.sigma_max_Pa - fa.sigma_min_Pa))
    i100, i900 = list(res.force_N).index(100.0), list(res.force_N).index(900.0)
    ratio = res.max_stress_Pa[i100] / res.max_stress_Pa[i900]
    assert abs(fa.sigma_min_Pa / fa.sigma_max_Pa - ratio) < 0.05  # the corner is (nearly) the peak section
    assert abs(fa.sigma_min_Pa / fa.sigma_max_Pa - 100.0 / 900.0) > 0.05  # and the response is nonlinear
    # the corner's tangential stress at the free faces (the fibre stress, uniaxial: no plane-strain von
    # Mises reduction) times Kf is what the assessment uses at t_max (issue 19)
    kf = fa.kf_B if "B" in fa.critical_section else fa.kf_A
    assert abs(fa.sigma_max_Pa) <= kf * res.max_normal_stress_Pa[i900] * (1 + 1e-9)
    assert abs(fa.sigma_max_Pa) > kf * res.max_stress_Pa[i900]  # above the plane-strain von Mises
    assert "free faces" in fa.stress_measure and "plane strain" in fa.stress_measure
    # inside the width (plane strain) the margin is larger: the free faces govern
    assert fa.fatigue_safety_factor < fa.fatigue_safety_factor_inside_width
    assert fa.notch_peak_stress_inside_width_Pa == pytest.approx(
        fa.notch_peak_stress_Pa * von_mises_factor("plane strain", 0.33), rel=1e-12)
    # modified Goodman by hand from the reported numbers
    nf = 1.0 / (fa.alternating_stress_Pa / (159 * MPA) + fa.mean_stress_Pa / (572 * MPA))
    assert fa.fatigue_safety_factor == pytest.approx(nf, rel=1e-12)
    assert "no estimate" in fa.life_text  # no Basquin coefficients in the file
    assert "FAILS in fatigue" in fa.warning("al7075_t6")


def test_without_fatigue_data_or_beyond_the_loads_fatigue_is_not_assessed():
    unassessed = dataclasses.replace(vsu.load_design("reference"),
                                     material=load_material("maraging_steel_lpbf_as_built"))
    res = characterise(unassessed, elements_per_side=N)
    fa = assess_fatigue(res)
    assert not fa.assessable and fa.meets is None and fa.verdict == "not assessed"
    assert "no fatigue data" in fa.reason and math.isnan(fa.fatigue_safety_factor)
    short = characterise(vsu.load_design(VARIANTS / "ti6al4v.toml"), loads_N=[100, 300, 500],
                         elements_per_side=N)
    fb = assess_fatigue(short)  # the default cycle reaches 900 N
    assert not fb.assessable and "beyond the characterised loads" in fb.reason


def test_tension_cycle_validation_names_the_field_and_unit():
    for bad in ((900, 100), (100, 100), (-1, 900), (100, math.inf), (100,), "abc"):
        with pytest.raises(InputError) as e:
            check_tension_cycle(bad)
        assert e.value.field == "tension_cycle" and e.value.unit == "N"
    with pytest.raises(InputError, match="within the characterised loads"):
        check_tension_cycle((100, 1000), t_max_N=900)


def test_material_fatigue_keys_are_validated_as_written():
    text = (VARIANTS / "ti6al4v.toml").read_text()
    cases = {
        "fatigue_strength_MPa = 2000.0": ("material.fatigue_strength_MPa", "below the ultimate"),
        "fatigue_cycles = 10.0": ("material.fatigue_cycles", "cycles"),
        "basquin_exponent = -0.1": ("material.basquin_coefficient_MPa", "come together"),
        "ultimate_tensile_strength_MPa = 100.0": ("material.ultimate_tensile_strength_MPa", "yield strength"),
        "fatigue_source = \"\"": ("material.fatigue_source", "source of the fatigue figures"),
    }
    for line, (field, words) in cases.items():
        doc = tomllib.loads(text.replace("[material]", f"[material]\n{line}"))
        with pytest.raises(InputError) as e:
            design_from_dict(doc, source="x.toml", base_dir=VARIANTS)
        assert e.value.field == field and words in str(e.value), (line, str(e.value))
    m = vsu.load_design(VARIANTS / "al7075_t6.toml").material
    assert m.has_fatigue_data and m.ultimate_tensile_strength_Pa == 572 * MPA
    assert "MatWeb" in m.fatigue_source and m.notch_sensitivity_constant_m == pytest.approx(0.635e-3)
    ref = vsu.load_design("reference").material
    assert ref.has_fatigue_data and "10.3390/ma10091057" in ref.fatigue_source  # issue 19: cited


# ---------------------------------------------------------------------------------------------- CLI

@pytest.mark.parametrize("cycle", ["900,100", "100", "abc,900", "100,2000", "-5,900"])
def test_cli_bad_tension_cycle_is_exit_2_naming_the_option(cycle):
    p = _run("characterise", "reference", "--elements-per-side", "4", f"--tension-cycle={cycle}")
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip()
    assert "--tension-cycle" in line and "[N]" in line and "Traceback" not in p.stderr
    assert "t_min" in line.lower() or "T_MIN" in line
    assert len(line.splitlines()) == 1


def test_cli_characterise_reports_fatigue_in_json_and_csv(tmp_path):
    p = _run("characterise", str(VARIANTS / "al7075_t6.toml"), "--elements-per-side", "8", "--json",
             "--tension-cycle", "100,900", "--fatigue-criterion", "gerber", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["stress_measure"] == "von Mises, plane strain"
    assert d["fatigue"]["fatigue_verdict"] == "fails" and d["fatigue"]["fatigue_criterion"] == "gerber"
    assert d["fatigue"]["fatigue_criterion_label"] == "Gerber"
    assert any("FAILS in fatigue" in w for w in d["warnings"])
    assert "FAILS in fatigue" in p.stderr
    header = (tmp_path / "al7075_t6_fatigue.csv").read_text().splitlines()[0]
    for column in ("mean_stress_MPa", "alternating_stress_MPa", "tension_cycle_min_N", "stress_measure"):
        assert column in header


def test_kt_varies_with_load_as_the_continuum_and_stays_above_it():
    """issue 19: the corners' Kt follows the reference's 2D continuum (ccx, medium mesh) with load - falling
    at A, rising at B - and the corrected closed form stays at or above the continuum at every load."""
    data = json.loads((ROOT / "tests" / "data" / "continuum_kt_issue19.json").read_text())
    sc = corner_stress_concentration(vsu.load_design("reference"))
    for corner in ("A", "B"):
        cont = np.array(data[f"kt_{corner}"])
        ours = np.array([sc.at(corner, t) for t in data["loads_N"]])
        assert np.all(ours >= cont), corner
        assert np.all(ours / cont - 1 < 0.04), corner  # within 4 % of the continuum
        assert np.sign(np.diff(ours)).tolist() == np.sign(np.diff(cont)).tolist(), corner
    assert sc.at("B", 900.0) == sc.kt_B


def test_kt_holds_over_the_calibrated_half_angles():
    """issue 19: at 15 and 18 deg (the reference's shape otherwise, 2D continuum, medium mesh) the corrected
    closed-form Kt is at or above the continuum's at A and within 0.3 % below it at B (at 100..500 N, where
    it raises the alternating stress: conservative in fatigue), so Kt is calibrated from 15 deg up."""
    data = json.loads((ROOT / "tests" / "data" / "continuum_kt_half_angle.json").read_text())
    ref = vsu.load_design("reference")
    lo, hi = CALIBRATED_HALF_ANGLE_RANGE_DEG
    for run in data["runs"].values():
        d = ref.with_changes(**run["geometry"])
        assert lo <= run["half_angle_deg"] <= hi
        sc = corner_stress_concentration(d)
        assert sc.reliable
        for corner in ("A", "B"):
            cont = np.array(run[f"kt_{corner}"])
            ours = np.array([sc.at(corner, t) for t in data["loads_N"]])
            where = (run["half_angle_deg"], corner)
            assert np.all(ours / cont - 1 > (0.0 if corner == "A" else -0.003)), where
            assert np.all(ours / cont - 1 < 0.07), where
    below = ref.with_changes(half_angle_deg=lo - 1.0)
    assert not corner_stress_concentration(below).reliable
