"""Solving a sequence of nearby symmetric positive definite banded systems: iterative refinement on the
Cholesky factor of an earlier matrix of the sequence while that converges fast, else a new factor, in one
compiled call (for a fixed point whose matrix changes a little from one iteration to the next).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit
from .banded import CHOLESKY, cholesky_rows_factor_into, cholesky_solve_into
from .errors import SingularStiffnessError

__all__ = ["RefinedBandSolver", "refined_solve", "refined_solve_into", "row_band_matvec"]


@jit
def row_band_matvec(bt, x, y):
    """``y = A x`` for the symmetric matrix of the row-wise upper band ``bt`` (n, u + 1), ``bt[j, u - d] =
    A[j - d, j]`` (the layout :func:`fem.linalg.cholesky_factor_into` factorises)."""
    n, w = bt.shape
    u = w - 1
    for j in range(n):
        y[j] = 0.0
    for j in range(n):
        xj = x[j]
        s = bt[j, u] * xj
        for d in range(1, min(u, j) + 1):
            a = bt[j, u - d]
            y[j - d] += a * xj
            s += a * x[j - d]
        y[j] += s


@jit
def refined_solve_into(bt, U, have_factor, rhs, z, warm, max_steps, rtol, rate):
    """``A z = rhs`` into ``z`` for the symmetric matrix of the row-wise upper band ``bt`` (n, u + 1), with
    ``U`` the Cholesky factor (:func:`fem.linalg.cholesky_rows_factor_into`) of a nearby matrix when
    ``have_factor``: from ``z`` as it is when ``warm`` (a solution of a nearby system), else from
    A0^-1 rhs, refinement steps z += A0^-1 (rhs - A z) until a step is below ``rtol`` of z (at most
    ``max_steps``; abandoned when a step is not at most ``rate`` times the one before), else ``A`` is
    factorised into ``U`` and solved.

    Returns ``(code, factorised, steps)``: ``code`` is CHOLESKY or the failure code of the factorisation
    (then ``z`` is meaningless), ``steps`` the refinement steps taken.
    """
    n = rhs.shape[0]
    steps = 0
    if have_factor:
        if not warm:
            cholesky_solve_into(U, rhs, z)
        r = np.empty(n)
        dz = np.empty(n)
        last = np.inf
        for _ in range(max_steps):
            row_band_matvec(bt, z, r)
            for i in range(n):
                r[i] = rhs[i] - r[i]
            cholesky_solve_into(U, r, dz)
            steps += 1
            s = 0.0
            zz = 0.0
            for i in range(n):
                z[i] += dz[i]
                s += dz[i] * dz[i]
                zz += z[i] * z[i]
            step = math.sqrt(s)
            if step <= rtol * math.sqrt(zz):
                return CHOLESKY, False, steps
            if step > rate * last:
                break
            last = step
    code, _, _, _ = cholesky_rows_factor_into(bt, U)
    if code != CHOLESKY:
        return code, True, steps
    cholesky_solve_into(U, rhs, z)
    return CHOLESKY, True, steps


@jit
def refined_solve(bt, U, have_factor, rhs, max_steps, rtol, rate):
    """:func:`refined_solve_into` from A0^-1 rhs into a new array: returns ``(z, code, factorised)``."""
    z = np.empty(rhs.shape[0])
    code, factorised, _ = refined_solve_into(bt, U, have_factor, rhs, z, False, max_steps, rtol, rate)
    return z, code, factorised


class RefinedBandSolver:
    """:func:`refined_solve` over a sequence of (n, u + 1) row-wise bands, keeping the last factor.

    Parameters
    ----------
    n, u : int
        Order and upper bandwidth.
    max_steps, rtol, rate : int, float, float
        Of :func:`refined_solve`.

    Attributes
    ----------
    factorisations : int
        How many factors were computed.
    """

    def __init__(self, n: int, u: int, max_steps: int = 8, rtol: float = 1e-9, rate: float = 0.3):
        self.U = np.empty((n, u + 1))
        self.max_steps, self.rtol, self.rate = int(max_steps), float(rtol), float(rate)
        self.have_factor = False
        self.factorisations = 0

    def reset(self) -> None:
        """Forget the factor: the next solve factorises."""
        self.have_factor = False

    def solve(self, bt: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """z with A z = rhs, A the symmetric matrix of the row-wise upper band ``bt`` (n, u + 1).

        Raises
        ------
        SingularStiffnessError
            When A is not positive definite (the factor is then forgotten).
        """
        z, code, factorised = refined_solve(bt, self.U, self.have_factor, rhs, self.max_steps, self.rtol,
                                            self.rate)
        if factorised:
            self.factorisations += 1
            self.have_factor = code == CHOLESKY
            if code != CHOLESKY:
                raise SingularStiffnessError("refined band solve: the matrix is not positive definite")
        return z
