"""The width effect (issue 12): Ashwell's closed form, the plate strip against it, the product's plate-strip
correction against stored 3D free-edge CalculiX runs (tests/data/width_3d_issue12.json, with provenance),
the design key and the CLI."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import completed as _run
from scipy.integrate import quad

from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.flexure.width import VALIDITY, PlateStrip, ashwell_lambda, ashwell_phi, width_correction
from vsu.design.schema import design_from_dict, dump_design_toml, load_design
from vsu.errors import InputError
from vsu.paths import data_path

DATA = json.loads((Path(__file__).parent / "data" / "width_3d_issue12.json").read_text())


def _phi_by_quadrature(lam: float) -> float:
    """phi from its definition, independently of the closed form: F = P cosh cos + Q sinh sin with
    F(lam) = 1 and F'(lam) = 0 solved numerically, then (1/lam) int_0^lam F^2 by quadrature."""
    def basis(x):
        return (np.array([np.cosh(x) * np.cos(x), np.sinh(x) * np.sin(x)]),
                np.array([np.sinh(x) * np.cos(x) - np.cosh(x) * np.sin(x),
                          np.cosh(x) * np.sin(x) + np.sinh(x) * np.cos(x)]))
    f, df = basis(lam)
    p, q = np.linalg.solve(np.array([f, df]), [1.0, 0.0])
    return quad(lambda x: (p * np.cosh(x) * np.cos(x) + q * np.sinh(x) * np.sin(x)) ** 2, 0.0, lam,
                limit=200)[0] / lam


def test_ashwell_phi_limits_and_closed_form():
    lam = np.array([1e-4, 0.999e-3, 1.001e-3, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 17.99, 18.01, 50.0, 1e3])
    phi = ashwell_phi(lam)
    assert phi[0] == pytest.approx(1.0, abs=1e-15)  # the beam: phi -> 1 as lambda -> 0
    assert phi[1] == pytest.approx(phi[2], abs=1e-11)  # the series and the closed form meet
    assert np.all(np.diff(phi) < 0)
    for x, p in zip(lam[3:10], phi[3:10], strict=True):
        assert p == pytest.approx(_phi_by_quadrature(float(x)), rel=1e-8)
    big = lam >= 10.0  # the plate with two edge layers: phi -> 3 / (4 lambda)
    assert np.allclose(phi[big] * lam[big], 0.75, rtol=1e-7)  # e^(-2 lambda) terms: 4e-8 at 10
    assert phi[9] == pytest.approx(phi[10] * 18.01 / 17.99, rel=1e-12)  # no jump at the switch
    # Searle's beta -> lambda, and the modulus between E (beam) and E' (plate)
    assert ashwell_lambda(4.0, 0.3) == pytest.approx((3 * (1 - 0.09)) ** 0.25, rel=1e-14)


@pytest.mark.parametrize("lam", [0.8, 3.0, 12.0])
def test_long_uniformly_bent_strip_is_ashwells(lam):
    """A plate strip ten widths long, bent uniformly: at mid-length, Delta M / (D b kappa) = -nu^2 phi."""
    E, nu, h, b = 200e9, 0.3, 0.4e-3, 20e-3
    kappa = (2 * lam / (3 * (1 - nu**2)) ** 0.25) ** 2 * h / b**2  # the beta that gives lambda
    strip = PlateStrip(10 * b, b, lambda x: np.full(np.shape(x), h), E, nu, np.array([5 * b]),
                       n_x=48, n_y=24)
    dm = strip.delta_moment(np.full(strip.X.x.shape, kappa), np.array([kappa]))[0]
    D = E * h**3 / (12 * (1 - nu**2))
    assert dm / (D * b * kappa) == pytest.approx(-nu**2 * float(ashwell_phi(lam)[0]), rel=2e-3)


def _case_design(case):
    geo = DATA["geometries"][case["geometry"]]
    ch = dict(geo, width_mm=case["width_mm"], fillet_radius_mm=0.0, corner_offsets="root",
              section_modulus="plate", youngs_modulus_GPa=DATA["material"]["youngs_modulus_GPa"],
              poisson_ratio=DATA["material"]["poisson_ratio"], name=f"{case['profile']}_{case['width_mm']:g}")
    ch["thickness_mm"] = geo["thickness_mm"] * case["thickness_factor"]
    base = "reference" if case["geometry"] == "reference" else data_path("sensitivity", "uniform_sides.toml")
    return load_design(base).with_changes(**ch)


@pytest.mark.parametrize("case", DATA["cases"], ids=lambda c: f"{c['profile']}-b{c['width_mm']:g}")
def test_plate_strip_against_3d(case):
    """k_width / k_plane_strain - 1 against k_3D / k_2D - 1 of the stored CalculiX runs: within the claimed
    0.25 % (the issue asks 0.3 %) at every load, in delta within 0.3 %; the product's strip within 0.05 %
    of the prototype's (256 elements, finer strip mesh)."""
    d = _case_design(case)
    loads = case["scale"] * np.array(DATA["base_loads_N"])
    assert np.allclose(loads, case["loads_N"], rtol=2e-3)
    w = width_correction(characterise(d, loads, solid=False))
    k_err = 100 * w.correction - np.array(case["k_3d_over_2d_minus_1_percent"])
    assert np.max(np.abs(k_err)) <= VALIDITY["max_error_percent"]
    d_err = 100 * (w.elongation_width_m / w.elongation_m - 1) - np.array(
        case["elongation_3d_over_2d_minus_1_percent"])
    assert np.max(np.abs(d_err)) <= 0.3
    assert np.allclose(100 * w.correction, case["prototype_strip_k_minus_1_percent"], atol=0.05)
    assert np.allclose(w.searle_beta, case["prototype_searle_beta_max"], rtol=0.05)


def test_reference_correction_and_validity():
    res = characterise(load_design("reference"), solid=False, width_model="none")
    w = width_correction(res)
    part = characterise(load_design("reference"), solid=False, width_model="plate-strip")  # the part
    # the characterisation solves the strip at 8 nodes and interpolates (width_ratios_on_levels: within 7e-6
    # at the paper's loads); width_correction solves it at each report load
    assert part.width_model == "plate-strip" and np.allclose(part.width.correction, w.correction, atol=1e-5)
    assert np.allclose(part.stiffness_N_per_m, w.stiffness_width_N_per_m, rtol=1e-5)
    c = 100 * w.correction
    assert c[0] == pytest.approx(-0.175, abs=0.01) and c[2] == pytest.approx(0.372, abs=0.01)
    assert np.all(c[2:] > 0.35) and np.all(c[2:] < 0.6)
    assert w.within_validity.all() and w.warning("reference") is None
    assert np.array_equal(w.stiffness_N_per_m, res.stiffness_N_per_m)  # the plane-strain k is kept
    wide_design = load_design("reference").with_changes(width_mm=200.0)
    wide = width_correction(characterise(wide_design, solid=False, width_model="none"))
    assert not wide.within_validity.any() and "outside its validated range" in wide.warning("wide")
    # outside the range, checked before the solve: the plane-strain beam, with a warning and the band
    res_wide = characterise(wide_design, solid=False, width_model="plate-strip")
    plane = characterise(wide_design, solid=False, width_model="none")
    assert res_wide.width_model == "none" and res_wide.width is None
    assert np.array_equal(res_wide.stiffness_N_per_m, plane.stiffness_N_per_m)
    assert any("outside the width model's validated range" in w and "-9.0 %" in w for w in res_wide.warnings)
    with pytest.raises(InputError, match="plate section"):
        width_correction(characterise(load_design("reference").with_changes(section_modulus="beam"),
                                      solid=False))


def test_design_key_round_trip():
    d = load_design("reference")  # the part model is the default: a file without the key reads plate-strip
    assert d.width_model == "plate-strip" and "width_model" not in dump_design_toml(d)
    import tomllib
    text = dump_design_toml(d.with_changes(width_model="none"))
    assert 'width_model = "none"' in text
    assert design_from_dict(tomllib.loads(text)).width_model == "none"
    with pytest.raises(InputError, match="width_model"):
        design_from_dict({**tomllib.loads(text), "width_model": "3d"})


def test_cli_width_model(tmp_path):
    out = _run("characterise", "reference", "--width-model", "plate-strip", "--json", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    w = json.loads(out.stdout)["width"]
    assert w["width_model"] == "plate-strip" and w["within_validity"] is True
    assert "b/L 0.089..2.15" in w["validity"]
    p = w["points"][2]
    assert p["force_N"] == 300.0 and math.isclose(
        p["stiffness_width_N_per_m"] / p["stiffness_N_per_m"] - 1, p["width_correction_percent"] / 100,
        rel_tol=1e-9)
    header = (tmp_path / "reference_width.csv").read_text().splitlines()[0]
    assert header.startswith("force_N,stiffness_N_per_m,stiffness_width_N_per_m,width_correction_percent")
    design = tmp_path / "d.toml"
    design.write_text(dump_design_toml(load_design("reference").with_changes(width_model="plate-strip")))
    out = _run("characterise", str(design), "--elements-per-side", "16")
    assert out.returncode == 0 and "width effect (plate-strip" in out.stdout and "k with width" in out.stdout
    plain = json.loads(_run("characterise", "reference", "--width-model", "none", "--json").stdout)
    assert plain["width_model"] == "none" and "width" not in plain
    part = json.loads(_run("characterise", "reference", "--width-model", "plate-strip", "--json").stdout)
    assert part["width_model"] == "plate-strip" and part["width"]["within_validity"] is True
    assert part["points"][2]["stiffness_N_per_m"] == pytest.approx(
        plain["points"][2]["stiffness_N_per_m"] * (1 + part["width"]["points"][2]["width_correction_percent"]
                                                   / 100), rel=1e-9)
    out = _run("characterise", "reference", "--width-model", "exact")
    assert out.returncode == 2 and "--width-model" in out.stderr


def test_a_stack_gets_the_part_model_of_its_unit():
    """n identical units in series carry one tension: the stack's part k is one unit's / n (the same width
    ratios), not the plane-strain beam."""
    from vsu.design.rhombus.stack import stack_of

    unit = load_design("reference")
    one = characterise(unit, (100.0, 500.0, 900.0), 16, solid=False)
    three = characterise(stack_of(unit, 3), (100.0, 500.0, 900.0), 16, solid=False)
    assert one.width_model == three.width_model == "plate-strip" and three.width_warning is None
    np.testing.assert_allclose(three.stiffness_N_per_m, one.stiffness_N_per_m / 3, rtol=1e-9)
    np.testing.assert_allclose(three.elongation_m, 3 * one.elongation_m, rtol=1e-9)
