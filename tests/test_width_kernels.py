"""The width model's compiled kernels (vsu.analysis.flexure.strip_kernels): the strip's Delta M against the
same algebra in dense numpy, and the compiled fixed point against fem's Python Newton (FixedLoadSolver) and
the strip at its converged curvature."""

from __future__ import annotations

import numpy as np
import pytest

from fem.solvers import FixedLoadSolver
from vsu.analysis.flexure import width
from vsu.analysis.flexure.strip import PlateStrip
from vsu.design.mesh import build_mesh
from vsu.design.schema import load_design


def _dense_delta_moment(s: PlateStrip, kg, ke):
    """Delta M of the strip from its matrices, by numpy and a dense solve."""
    pairs = s._pair_weight @ (kg * kg)
    rows = (s._rows0 + s._band_map @ pairs).reshape(s.n, s.u + 1)
    A = np.zeros((s.n, s.n))
    for j in range(s.n):
        for d in range(min(s.u, j) + 1):
            A[j - d, j] = A[j, j - d] = rows[j, s.u - d]
    z = np.linalg.solve(A, np.outer(s._poisson_load @ kg, s.fy).ravel())
    aw = s.Xv @ z.reshape(s.xf.size, s.ny)
    return 2.0 * (-s._D_eval * s.nu * (aw @ s._edge) + s.E * s.h_eval * ke * np.sum((aw @ s._m0) * aw, 1))


def test_strip_moment_matches_dense_numpy_and_refines_on_its_factor():
    h, b, L = 0.4e-3, 10e-3, 40e-3
    x_eval = np.linspace(0.5e-3, L - 0.5e-3, 9)
    s = PlateStrip(L, b, lambda x: np.full(np.shape(x), h) * (1 + 0.2 * np.asarray(x) / L), 200e9, 0.3,
                   x_eval, n_x=12, n_y=6)
    kg = 2.0 * (1 + 0.5 * np.sin(np.linspace(0, 3, s.X.x.size)))  # a curved side [1/m]
    ke = np.interp(x_eval, s.X.x, kg)
    ref = _dense_delta_moment(s, kg, ke)
    np.testing.assert_allclose(s.delta_moment(kg, ke), ref, rtol=1e-10, atol=1e-14 * np.abs(ref).max())
    assert s.factorisations == 1
    # a nearby curvature: refined on the first factor from the last solution, no new factorisation
    np.testing.assert_allclose(s.delta_moment(1.01 * kg, 1.01 * ke), _dense_delta_moment(s, 1.01 * kg,
                                                                                          1.01 * ke),
                               rtol=1e-8)
    assert s.factorisations == 1 and s.work.state[3] >= 1
    s.reset()
    s.delta_moment(kg, ke)
    assert s.factorisations == 2


def test_compiled_fixed_point_is_the_beam_and_the_strip_in_equilibrium():
    design = load_design("reference")
    mesh = build_mesh(design, 16, "quarter")
    strip, gauss_el = width._strip_of(design, mesh)
    beam = width._Beam(mesh)
    t = 600.0
    plain = beam.plain(np.array([t]))[0]
    it, dm = width._iterate(plain), np.full(beam.EI.size, np.nan)
    beam.work.q[:] = plain.q
    delta, iterations = width._fixed_point(beam, strip, gauss_el, t, it, dm, 1e-10)
    assert 2 <= iterations <= 10
    # fem's Python Newton under the tension and those element moments, from the plane-strain state
    loads = t * mesh.model.loads
    el = mesh.model.elements
    np.add.at(loads[:, 2], el[:, 0], dm)
    np.add.at(loads[:, 2], el[:, 1], -dm)
    state = FixedLoadSolver(mesh.model).solve(plain, loads)
    d, kappa = beam.read(state)
    assert d == pytest.approx(delta, rel=1e-10)
    # and the strip at that curvature gives those moments back (the fixed point)
    again = strip.delta_moment(kappa[gauss_el], kappa)
    assert np.max(np.abs(again - dm)) <= 1e-8 * np.max(np.abs(mesh.model.EI * kappa))
    assert abs(delta / mesh.elongation(plain.u) - 1) > 1e-3  # the strip matters


def test_coupled_tangent_is_the_fixed_points_derivative():
    """k's width ratio from the tangents of the plane-strain beam and of the coupled beam-strip system at
    one fixed point against the central differences of delta at t (1 -+ 1e-3) (their truncation error ~1e-7
    of the slopes, cancelling in the ratio to ~1e-9), with and without the strip; at zero load the limit,
    and delta's ratio there the tangents'."""
    design = load_design("reference")
    mesh = build_mesh(design, 16, "quarter")
    loads = np.array([0.0, 50.0, 600.0])
    kr, dr, _, _ = width.width_ratios(design, mesh, loads, 1e-12)
    strip, gauss_el = width._strip_of(design, mesh)
    beam = width._Beam(mesh)
    h = 1e-3
    for t, k_ratio in zip(loads[1:], kr[1:], strict=True):
        plain = beam.plain(np.array([t * (1 - h), t * (1 + h)]))
        dw, d0 = [], []
        for s, tt in zip(plain, (t * (1 - h), t * (1 + h)), strict=True):
            it, dm = width._iterate(s), np.full(beam.EI.size, np.nan)
            beam.work.q[:] = s.q
            strip.reset()
            dw.append(width._fixed_point(beam, strip, gauss_el, tt, it, dm, 1e-13)[0])
            d0.append(beam.read(s)[0])
        assert k_ratio == pytest.approx((d0[1] - d0[0]) / (dw[1] - dw[0]), rel=2e-8)
    plain0 = beam.plain(np.array([0.0, 1e-5]))  # zero load: the secant of the linear strip
    it, dm = width._iterate(plain0[1]), np.full(beam.EI.size, np.nan)
    beam.work.q[:] = plain0[1].q
    strip.reset()
    secant = beam.read(plain0[1])[0] / width._fixed_point(beam, strip, gauss_el, 1e-5, it, dm, 1e-13)[0]
    assert kr[0] == pytest.approx(secant, rel=1e-8) and dr[0] == pytest.approx(1 / kr[0], rel=1e-14)
    assert kr[0] < 0.99 and kr[2] > 1.0  # the strip softens at zero load, stiffens under load
