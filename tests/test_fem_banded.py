"""fem.banded's Cholesky (the solvers' factorisation) against numpy's dense Cholesky and solve, at the
half-bandwidth 5 of a 3-DOF chain (compiled with the bandwidth a constant) and others, and short matrices."""

from __future__ import annotations

import numpy as np
import pytest
from fem_helpers import band_rows, banded_spd

from fem.banded import (
    CHOLESKY,
    LU,
    NOT_POSITIVE_DEFINITE,
    cholesky_factor_into,
    factor_into,
    factor_workspace,
    solve_into,
)


@pytest.mark.parametrize("n,u", [(40, 5), (3, 5), (6, 5), (25, 2), (9, 1), (1, 0)])
def test_cholesky_and_solve_match_dense(n, u):
    rng = np.random.default_rng(n + 10 * u)
    A = banded_spd(n, u, rng)
    bt = band_rows(A, u)
    U = np.full_like(bt, np.nan)  # every entry written by the factorisation
    code, k, _, _ = cholesky_factor_into(bt, U)
    assert (code, k) == (CHOLESKY, -1)
    R = np.linalg.cholesky(A).T  # upper: A = R^T R
    # the factor's layout: off-diagonals as the band, the diagonal slot holding 1 / R_jj
    np.testing.assert_allclose(1.0 / U[:, u], np.diag(R), rtol=1e-13)
    for j in range(n):
        for d in range(1, min(u, j) + 1):
            assert U[j, u - d] == pytest.approx(R[j - d, j], rel=1e-12, abs=1e-13)
    b = rng.standard_normal(n)
    x = b.copy()
    solve_into(code, U, U, U, np.zeros(n, dtype=np.int64), x, x)
    np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-12)


def test_indefinite_band_reports_its_pivot_and_falls_back_to_lu():
    rng = np.random.default_rng(7)
    n, u = 30, 5
    A = banded_spd(n, u, rng)
    A[17, 17] = -5.0 * n  # the first pivot that fails is equation 17's
    bt = band_rows(A, u)
    code, k, _, _ = cholesky_factor_into(bt, np.empty_like(bt))
    assert (code, k) == (NOT_POSITIVE_DEFINITE, 17)
    U, W, L, piv = factor_workspace(n, u)
    code = factor_into(bt, U, W, L, piv)[0]
    assert code == LU
    b = rng.standard_normal(n)
    x = b.copy()
    solve_into(code, U, W, L, piv, x, x)
    np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-10)
