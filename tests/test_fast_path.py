"""The characterisation's fast path (a few solved levels, the dense curve interpolated between them) against a
fully solved dense curve, and Richardson extrapolation over two meshes against mesh-converged values and the
exact elastica."""

import json

import numpy as np
import pytest
from cli_helpers import completed
from fem_helpers import cantilever
from test_fem_solvers import MATTIASSON, elastica_tip

from fem.solvers import solve_load_control
from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.flexure.interpolate import quintic_hermite, quintic_integral
from vsu.analysis.flexure.richardson import richardson
from vsu.analysis.strength.stress import section_state, von_mises_factor
from vsu.design import load_design
from vsu.design.mesh import build_mesh
from vsu.errors import InputError
from vsu.paths import data_path

REFERENCE = data_path("designs", "reference.toml")


def _fully_solved(design, n, levels):
    mesh = build_mesh(design, n)
    r = solve_load_control(mesh.model, levels, condense_dofs=mesh.condense_dofs)
    k = np.array([mesh.stiffness(c) for c in r.condensed])
    d = np.array([mesh.elongation(s.u) for s in r.states])
    s = np.array([mesh.max_stress(st.q).max() for st in r.states])
    # the product's stress is the von Mises equivalent of that fibre stress (issue 12)
    vm = von_mises_factor(section_state(design.section_modulus_used), design.material.poisson_ratio)
    return d, k, vm * s


@pytest.mark.parametrize("name", ["reference.toml", "thin_sides.toml"])
def test_interpolated_dense_curve_matches_a_fully_solved_one(name):
    """Interpolation error of the dense curve: < 1e-4 relative in delta and k_v (measured: delta 5e-6,
    k_v 4e-5 on the thinnest variant), < 1e-3 in the peak stress."""
    design = load_design(data_path("sensitivity", name))
    r = characterise(design, None, 16, solid=False, width_model="none")  # against the plane-strain solve
    assert r.solver["levels"] == 13  # the nine loads, 0, two below t_min and one in the first step
    d, k, s = _fully_solved(design, 16, r.dense_force_N)
    assert r.dense_force_N.size == 61
    assert np.max(np.abs(r.dense_elongation_m[1:] / d[1:] - 1)) < 1e-4
    assert np.max(np.abs(r.dense_stiffness_N_per_m / k - 1)) < 1e-4
    assert np.max(np.abs(r.dense_max_stress_Pa[1:] / s[1:] - 1)) < 1e-3
    # the report loads themselves are solved, not interpolated
    d9, k9, _ = _fully_solved(design, 16, r.force_N)
    assert np.allclose(r.stiffness_N_per_m, k9, rtol=1e-9) and np.allclose(r.elongation_m, d9, rtol=1e-9)


def test_quintic_hermite_is_exact_for_quintics():
    x = np.array([0.0, 0.3, 1.0, 2.5])
    c = np.array([0.5, -1.0, 2.0, 0.3, -0.2, 0.07])
    p = np.polynomial.Polynomial(c)
    xi = np.linspace(0.0, 2.5, 101)
    v = quintic_hermite(x, p(x), p.deriv(1)(x), p.deriv(2)(x), xi)
    assert np.allclose(v, p(xi), rtol=0, atol=1e-12)
    integral = p.integ()(2.5) - p.integ()(0.0)
    assert quintic_integral(x, p(x), p.deriv(1)(x), p.deriv(2)(x)) == pytest.approx(integral, rel=1e-13)


def test_richardson_removes_the_h2_term():
    v, e = richardson(1.0 + 4.0 * 0.01, 1.0 + 0.01)
    assert v == pytest.approx(1.0, abs=1e-15) and e == pytest.approx(0.01)


def test_elastica_within_1e4_at_16_elements_extrapolated():
    """The cantilever elastica (elliptic integrals): 16 elements alone are 4.5e-4 off the tip deflection;
    extrapolated from 8 and 16 elements, within 1e-4 (measured 1.7e-5) in deflection and rotation."""
    alphas = list(MATTIASSON)
    exact = np.array([[-elastica_tip(a)[1], elastica_tip(a)[0], elastica_tip(a)[2]] for a in alphas])

    def tip(n):
        r = solve_load_control(cantilever(n), alphas)
        return np.array([s.u[-1] for s in r.states])

    plain = tip(16)
    value, error = richardson(tip(8), plain)
    assert np.abs(plain - exact).max() > 4e-4
    assert np.abs(value - exact).max() < 1e-4
    assert np.abs(value - exact).max() <= error.max()  # the estimate bounds what remains (in the max norm)


@pytest.fixture(scope="module")
def converged():
    """The reference design's mesh-converged values: extrapolated from 128 and 256 elements per side."""
    return characterise(load_design(REFERENCE), None, 256, solid=False, extrapolate=True, dense_points=3,
                        width_model="none")


def test_extrapolated_flexure_is_mesh_converged_at_32_elements(converged):
    d = load_design(REFERENCE)
    plain = characterise(d, None, 32, solid=False, width_model="none")  # the beam's discretisation
    ext = characterise(d, None, 32, solid=False, extrapolate=True, width_model="none")
    k_ref = converged.stiffness_N_per_m
    assert np.max(np.abs(plain.stiffness_N_per_m / k_ref - 1)) > 3e-3
    assert np.max(np.abs(ext.stiffness_N_per_m / k_ref - 1)) < 1e-4
    assert np.max(np.abs(ext.elongation_m / converged.elongation_m - 1)) < 1e-5
    e = ext.extrapolation
    assert e.elements_per_side == (16, 32) and e.order == 2 and ext.elements_per_side == 32
    assert ext.solver["meshes"] == [8, 16, 32] and e.estimate_elements_per_side == 8
    assert plain.extrapolation is None and np.isnan(plain.stiffness_error_estimate_N_per_m).all()
    two = characterise(d, None, 10, solid=False, extrapolate=True, width_model="none")  # 4 does not divide 10
    assert len(two.solver["meshes"]) == 2 and two.extrapolation.estimate_elements_per_side is None


def test_default_is_converged_with_its_error_estimate(converged):
    """With no mesh given, the characterisation is Richardson-extrapolated from 32/64 elements per side
    (16 for the estimate): within 1e-4 (the issue's 0.01 %; measured 3.7e-6) of mesh-converged, and the
    estimate per load covers the error in the max norm (measured 0.0007 % against 0.00037 %)."""
    res = characterise(load_design(REFERENCE), solid=False, width_model="none")
    k_ref = converged.stiffness_N_per_m
    err = np.abs(res.stiffness_N_per_m / k_ref - 1)
    assert res.elements_per_side == 64 and res.solver["meshes"] == [16, 32, 64]
    assert err.max() < 1e-4
    est = res.stiffness_error_estimate_N_per_m / res.stiffness_N_per_m
    assert np.all(est > 0) and est.max() >= err.max() and est.max() < 1e-4
    assert "Richardson-extrapolated from 32/64 (error estimate from 16)" in res.discretisation
    plain = characterise(load_design(REFERENCE), solid=False, width_model="none", extrapolate=False)
    assert plain.extrapolation is None and "one mesh" in plain.discretisation


def test_extrapolation_needs_an_even_mesh():
    with pytest.raises(InputError, match="even"):
        characterise(load_design(REFERENCE), None, 15, extrapolate=True)


def test_cli_reports_the_extrapolation():
    out = completed("characterise", REFERENCE, "--extrapolate", "--elements-per-side", "8", "--json")
    assert out.returncode == 0, out.stderr
    ext = json.loads(out.stdout)["extrapolation"]
    assert ext["method"] == "richardson" and ext["elements_per_side"] == [4, 8]
    assert len(ext["stiffness_error_N_per_m"]) == 9
    disc = json.loads(out.stdout)["discretisation"]
    # 2 elements per side get a node more at a taper end: not nested in 4, so two meshes and the bound
    assert disc["extrapolated"] and disc["meshes"] == [4, 8] and ext["estimate_elements_per_side"] is None
    assert len(disc["stiffness_error_estimate_percent"]) == 9
