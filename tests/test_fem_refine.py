"""fem.refine: the refined banded solve against numpy's dense solve, on a sequence of nearby SPD matrices."""

from __future__ import annotations

import numpy as np
import pytest
from fem_helpers import band_rows, banded_spd

from fem.errors import SingularStiffnessError
from fem.refine import RefinedBandSolver, row_band_matvec


def test_matvec_and_refined_solves_match_dense():
    rng = np.random.default_rng(3)
    n, u = 40, 5
    A0 = banded_spd(n, u, rng)
    x = rng.standard_normal(n)
    y = np.empty(n)
    row_band_matvec(band_rows(A0, u), x, y)
    np.testing.assert_allclose(y, A0 @ x, rtol=1e-12, atol=1e-12)
    solver = RefinedBandSolver(n, u, rtol=1e-12)
    b = rng.standard_normal(n)
    np.testing.assert_allclose(solver.solve(band_rows(A0, u), b), np.linalg.solve(A0, b), rtol=1e-10)
    assert solver.factorisations == 1
    # a nearby matrix: refined on the first factor, no new factorisation, the same answer
    A1 = A0 + 1e-3 * np.diag(rng.random(n)) * n
    np.testing.assert_allclose(solver.solve(band_rows(A1, u), b), np.linalg.solve(A1, b), rtol=1e-9)
    assert solver.factorisations == 1
    # a far one: the refinement stalls and the matrix is factorised anew
    A2 = A0 + 50.0 * n * np.eye(n)
    np.testing.assert_allclose(solver.solve(band_rows(A2, u), b), np.linalg.solve(A2, b), rtol=1e-9)
    assert solver.factorisations == 2
    solver.reset()
    solver.solve(band_rows(A2, u), b)
    assert solver.factorisations == 3


def test_not_positive_definite_raises():
    n, u = 6, 1
    A = -np.eye(n)
    with pytest.raises(SingularStiffnessError, match="not positive definite"):
        RefinedBandSolver(n, u).solve(band_rows(A, u), np.ones(n))


def test_wide_band_cholesky_and_warm_refinement_match_dense():
    from fem.banded import CHOLESKY, NOT_POSITIVE_DEFINITE, cholesky_rows_factor_into, cholesky_solve_into
    from fem.refine import refined_solve_into

    rng = np.random.default_rng(5)
    for n, u in ((50, 13), (7, 9), (31, 1)):  # a band wider than the matrix, a tridiagonal one
        A = banded_spd(n, u, rng)
        rows = band_rows(A, u)
        U = np.empty_like(rows)
        code, _, _, _ = cholesky_rows_factor_into(rows, U)
        assert code == CHOLESKY
        R = np.linalg.cholesky(A).T  # upper: A = R^T R
        for j in range(n):  # row j of U holds column j of the factor, its diagonal as 1 / R_jj
            for d in range(1, min(u, j) + 1):
                assert U[j, u - d] == pytest.approx(R[j - d, j], rel=1e-12, abs=1e-12 * abs(R[j, j]))
            assert U[j, u] == pytest.approx(1.0 / R[j, j], rel=1e-13)
        b = rng.standard_normal(n)
        x = np.empty(n)
        cholesky_solve_into(U, b, x)
        np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-10)
        # refinement on that factor for a nearby matrix, from a nearby solution (warm) and from A0^-1 b
        A1 = A + 1e-3 * n * np.diag(rng.random(n))
        exact = np.linalg.solve(A1, b)
        for warm in (True, False):
            z = exact * (1 + 1e-3 * rng.standard_normal(n))
            code, factorised, steps = refined_solve_into(band_rows(A1, u), U, True, b, z, warm, 8, 1e-12, 0.3)
            assert code == CHOLESKY and not factorised and 1 <= steps <= 8
            np.testing.assert_allclose(z, exact, rtol=1e-10)
    code, k, _, _ = cholesky_rows_factor_into(band_rows(-np.eye(4), 1), np.empty((4, 2)))
    assert code == NOT_POSITIVE_DEFINITE and k == 0
