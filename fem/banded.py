"""The compiled kernels of banded factorisation (:mod:`fem.linalg`): banded Cholesky (right-looking, as
LAPACK's ``pbtf2``), LU with partial pivoting within the band (as LAPACK's ``gbtrf``), their solves, the
singular-pivot rule and the condensation onto a few unknowns. Storage: the row-wise upper band
``bt[j, u + i - j] = A[i, j]`` for ``i <= j`` (see :mod:`fem.linalg`)."""

from __future__ import annotations

import math

import numpy as np

from ._jit import inline, jit

__all__ = ["SINGULAR_RATIO", "CHOLESKY", "LU", "NOT_POSITIVE_DEFINITE", "ZERO_PIVOT", "SINGULAR",
           "singular_pivot_index", "cholesky_into", "cholesky_solve_into", "band_solve_inplace", "lu_into",
           "lu_solve_into", "cholesky_factor_into", "factor_into", "factor_workspace", "factor_band",
           "band_matvec", "solve_into", "factor_solve", "condense_inverse", "cholesky_rows_into",
           "cholesky_rows_factor_into"]

#: a pivot smaller than this times its diagonal entry means a singular matrix (a mechanism)
SINGULAR_RATIO = 1e-12

#: outcome codes of :func:`factor_band`
CHOLESKY, LU, NOT_POSITIVE_DEFINITE, ZERO_PIVOT, SINGULAR = 0, 1, 2, 3, 4


@jit
def singular_pivot_index(piv, diag):
    """The rule of :func:`fem.linalg.singular_pivot`, compiled; -1 for a regular matrix."""
    n = piv.shape[0]
    if n == 0:
        return -1
    singular = False
    worst = -1
    worst_ratio = np.inf
    for i in range(n):
        if diag[i] > 0:
            ratio = piv[i] / diag[i]
        else:
            ratio = -1.0
            singular = True
        if ratio <= SINGULAR_RATIO:
            singular = True
        if ratio < worst_ratio:
            worst_ratio = ratio
            worst = i
    return worst if singular else -1


@inline
def _cholesky_row(U, j, u, kn):
    d = U[j, u]
    if not d > 0.0:
        return False
    inv = 1.0 / d
    # A[j + a, j + b] -= A[j, j + a] A[j, j + b] / d with row j unscaled (stored at [j + b, u - b]): the next
    # pivot waits for one division, not a square root and a division
    for a in range(1, kn + 1):
        t = U[j + a, u - a] * inv
        for b in range(a, kn + 1):
            U[j + b, u + a - b] -= t * U[j + b, u - b]
    r = math.sqrt(inv)
    U[j, u] = r
    for a in range(1, kn + 1):  # then U[j, j + a] = A[j, j + a] / U_jj
        U[j + a, u - a] *= r
    return True


@inline
def _copy_band_row(bt, U, i):
    for k in range(bt.shape[1]):
        U[i, k] = bt[i, k]


@inline
def _cholesky(bt, U, u):
    n = U.shape[0]
    full = max(0, n - u)
    for i in range(min(u, n)):
        _copy_band_row(bt, U, i)
    for j in range(full):  # rows with u rows below them: the loops have constant lengths
        _copy_band_row(bt, U, j + u)  # (each row copied when the window reaches it: no pass of its own)
        if not _cholesky_row(U, j, u, u):
            return j
    for j in range(full, n):
        if not _cholesky_row(U, j, u, n - 1 - j):
            return j
    return -1


@inline
def cholesky_into(bt, U):
    """Banded Cholesky ``A = U^T U`` of the row-wise upper band ``bt`` (n, u + 1) into ``U`` (same shape),
    right-looking as LAPACK's ``pbtf2``: the rank-one update of the next ``u`` rows by row j of A and
    ``1 / d_j`` (the pivot's square root off the critical path), then row j of U scaled by ``1 / U_jj``;
    each row copied from ``bt`` when the factorisation reaches it. The half-bandwidth 5 of a chain of 3-DOF
    nodes (block tridiagonal with 3 x 3 blocks) is compiled with ``u`` a constant (loops of constant length,
    unrolled: twice as fast).

    ``U`` is stored as ``bt`` except that the diagonal slot ``U[j, u]`` holds ``1 / U_jj`` (the solves
    multiply instead of divide). Returns -1 on success, else the equation whose pivot was not positive."""
    u = bt.shape[1] - 1  # (rows copied by loops rather than U[:, :] = bt: numba's shape-mismatch error path
    if u == 5:  # costs seconds to compile)
        return _cholesky(bt, U, 5)
    return _cholesky(bt, U, u)


@inline
def _cholesky_solve(U, x, u):
    n = U.shape[0]
    head = min(u, n)
    for j in range(head):  # U^T y = b
        s = x[j]
        for k in range(j):
            s -= U[j, u + k - j] * x[k]
        x[j] = s * U[j, u]
    for j in range(head, n):  # (constant loop lengths)
        s = x[j]
        for k in range(j - u, j):
            s -= U[j, u + k - j] * x[k]
        x[j] = s * U[j, u]
    for j in range(n - 1, head - 1, -1):  # U x = y, column by column
        xj = x[j] * U[j, u]
        x[j] = xj
        for k in range(j - u, j):
            x[k] -= U[j, u + k - j] * xj
    for j in range(head - 1, -1, -1):
        xj = x[j] * U[j, u]
        x[j] = xj
        for k in range(j):
            x[k] -= U[j, u + k - j] * xj


@jit
def cholesky_solve_into(U, b, x):
    """Solve ``U^T U x = b`` (shape (n,)) with the factor of :func:`cholesky_into`; ``x`` may be ``b``. The
    half-bandwidth 5 (a chain of 3-DOF nodes) is compiled with ``u`` a constant (loops unrolled)."""
    n, w = U.shape
    u = w - 1
    for j in range(n):
        x[j] = b[j]
    if u == 5:
        _cholesky_solve(U, x, 5)
    else:
        _cholesky_solve(U, x, u)


@jit
def band_solve_inplace(U, x):
    """Solve ``U^T U x = b`` in place (``x`` holds ``b``) with the factor of :func:`cholesky_into`, any
    half-bandwidth (the small systems: the chord fit's Laplacians)."""
    _cholesky_solve(U, x, U.shape[1] - 1)


@jit
def lu_into(bt, W, L, piv):
    """LU with partial pivoting of the symmetric matrix given by its row-wise upper band ``bt`` (n, u + 1),
    with the row interchanges of LAPACK's ``gbtrf`` kept within the band.

    Row ``i`` of ``W`` (n, 3u + 1) holds ``A[i, i - u .. i + 2u]`` (room for the fill of the interchanges);
    ``L[k, i - k - 1]`` (n, max(u, 1)) are the multipliers of column ``k``, ``piv[k]`` the row interchanged
    with ``k``. Returns -1, or the first equation with an exactly zero pivot."""
    n, w = bt.shape
    u = w - 1
    W.fill(0.0)
    L.fill(0.0)
    for j in range(n):
        for i in range(max(0, j - u), j + 1):
            a = bt[j, u + i - j]
            W[i, j - i + u] = a  # A[i, j]
            W[j, i - j + u] = a  # A[j, i]
    info = -1
    for k in range(n):
        last = min(k + u, n - 1)
        p = k
        big = abs(W[k, u])
        for i in range(k + 1, last + 1):
            v = abs(W[i, k - i + u])
            if v > big:
                big = v
                p = i
        piv[k] = p
        jmax = min(k + 2 * u, n - 1)
        if p != k:
            for j in range(k, jmax + 1):
                t = W[k, j - k + u]
                W[k, j - k + u] = W[p, j - p + u]
                W[p, j - p + u] = t
        akk = W[k, u]
        if akk == 0.0:
            if info < 0:
                info = k
            continue
        for i in range(k + 1, last + 1):
            lik = W[i, k - i + u] / akk
            L[k, i - k - 1] = lik
            if lik != 0.0:
                for j in range(k + 1, jmax + 1):
                    W[i, j - i + u] -= lik * W[k, j - k + u]
    return info


@jit
def lu_solve_into(W, L, piv, b, x):
    """Solve with the factors of :func:`lu_into` (shape (n,)); ``x`` may be ``b``."""
    n = W.shape[0]
    u = (W.shape[1] - 1) // 3
    for i in range(n):
        x[i] = b[i]
    for k in range(n):
        p = piv[k]
        if p != k:
            t = x[k]
            x[k] = x[p]
            x[p] = t
        xk = x[k]
        for i in range(k + 1, min(k + u, n - 1) + 1):
            x[i] -= L[k, i - k - 1] * xk
    for i in range(n - 1, -1, -1):
        s = x[i]
        for j in range(i + 1, min(i + 2 * u, n - 1) + 1):
            s -= W[i, j - i + u] * x[j]
        x[i] = s / W[i, u]


@inline
def _singular_scan(bt, M, u, lu):
    """The rule of :func:`fem.linalg.singular_pivot` over the pivots of a factorisation (Cholesky:
    ``1 / M[i, u]^2``; LU: ``|M[i, u]|``) against the diagonal of ``bt``, without work arrays:
    ``(k, pivot, diagonal)``, k = -1 for a regular matrix."""
    n = bt.shape[0]
    singular = False
    worst = -1
    worst_ratio = np.inf
    worst_pv = 0.0
    worst_diag = 0.0
    for i in range(n):
        diag = abs(bt[i, u])
        pv = abs(M[i, u]) if lu else 1.0 / (M[i, u] * M[i, u])
        if diag > 0:
            ratio = pv / diag
        else:
            ratio = -1.0
            singular = True
        if ratio <= SINGULAR_RATIO:
            singular = True
        if ratio < worst_ratio:
            worst_ratio = ratio
            worst = i
            worst_pv = pv
            worst_diag = diag
    if singular:
        return worst, worst_pv, worst_diag
    return -1, 0.0, 0.0


@inline
def _outcome(bt, M, info, lu, failed, factored):
    """``(code, k, pivot, diagonal)`` of a factorisation into ``M`` that returned ``info``: ``failed`` (``k``
    = ``info``, the equation whose pivot failed), SINGULAR by :func:`_singular_scan`, else ``factored``."""
    if info >= 0:
        return failed, info, 0.0, 0.0
    k, pivot, diagonal = _singular_scan(bt, M, bt.shape[1] - 1, lu)
    if k >= 0:
        return SINGULAR, k, pivot, diagonal
    return factored, -1, 0.0, 0.0


@jit
def cholesky_factor_into(bt, U):
    """Cholesky (:func:`cholesky_into`) with the singular-pivot rule (:func:`fem.linalg.singular_pivot`).

    Returns ``(code, k, pivot, diagonal)``: CHOLESKY, NOT_POSITIVE_DEFINITE (``k`` the equation whose pivot
    was not positive) or SINGULAR (``k``, its pivot and diagonal entry)."""
    return _outcome(bt, U, cholesky_into(bt, U), False, NOT_POSITIVE_DEFINITE, CHOLESKY)


@jit
def cholesky_rows_into(bt, U):
    """:func:`cholesky_into` for wide bands, up-looking: column j of the factor (row j of ``U``, contiguous)
    from dot products of rows, four partial sums each (the right-looking update's strided access is twice
    as slow at u = 31). The same factor to round-off; returns -1 or the equation whose pivot was not
    positive."""
    n, w = bt.shape
    u = w - 1
    for j in range(n):
        k0 = max(0, j - u)
        oj = u - j
        for i in range(k0, j + 1):
            oi = u - i  # U_ki at U[i, oi + k], U_kj at U[j, oj + k]
            s0 = bt[j, oj + i]
            s1 = 0.0
            s2 = 0.0
            s3 = 0.0
            k = k0
            while k + 4 <= i:
                s0 -= U[i, oi + k] * U[j, oj + k]
                s1 -= U[i, oi + k + 1] * U[j, oj + k + 1]
                s2 -= U[i, oi + k + 2] * U[j, oj + k + 2]
                s3 -= U[i, oi + k + 3] * U[j, oj + k + 3]
                k += 4
            while k < i:
                s0 -= U[i, oi + k] * U[j, oj + k]
                k += 1
            s = (s0 + s1) + (s2 + s3)
            if i < j:
                U[j, oj + i] = s * U[i, u]
            elif s > 0.0:
                U[j, u] = 1.0 / math.sqrt(s)
            else:
                return j
    return -1


@jit
def cholesky_rows_factor_into(bt, U):
    """:func:`cholesky_factor_into` by :func:`cholesky_rows_into` (wide bands)."""
    return _outcome(bt, U, cholesky_rows_into(bt, U), False, NOT_POSITIVE_DEFINITE, CHOLESKY)


@jit
def factor_into(bt, U, W, L, piv):
    """Cholesky into ``U`` (:func:`cholesky_factor_into`), else LU into ``W, L, piv``, with the
    singular-pivot rule (:func:`fem.linalg.singular_pivot`).

    Returns ``(code, k, pivot, diagonal)``: ``code`` CHOLESKY or LU (the factors that hold), or ZERO_PIVOT or
    SINGULAR, with ``k`` the equation concerned and, for SINGULAR, its pivot and diagonal entry."""
    code, k, pivot, diagonal = cholesky_factor_into(bt, U)
    if code != NOT_POSITIVE_DEFINITE:
        return code, k, pivot, diagonal
    return _outcome(bt, W, lu_into(bt, W, L, piv), True, ZERO_PIVOT, LU)


def factor_workspace(n, u):
    """Arrays for :func:`factor_into` of an (n, u + 1) band: ``(U, W, L, piv)``."""
    return (np.empty((n, u + 1)), np.empty((n, 3 * u + 1)), np.empty((n, max(u, 1))),
            np.zeros(n, dtype=np.int64))


def factor_band(bt, cholesky_only):
    """:func:`factor_into` (with ``cholesky_only``: :func:`cholesky_factor_into`) into new arrays: returns
    ``(code, U, W, L, piv, k, pivot, diagonal)``."""
    U, W, L, piv = factor_workspace(bt.shape[0], bt.shape[1] - 1)
    if cholesky_only:
        code, k, pivot, diagonal = cholesky_factor_into(bt, U)
    else:
        code, k, pivot, diagonal = factor_into(bt, U, W, L, piv)
    return code, U, W, L, piv, k, pivot, diagonal


@jit
def band_matvec(band, x):
    """``A x`` for the symmetric matrix given by its upper band (``band[u + i - j, j] = A[i, j]``, the
    layout :class:`BandedFactor` takes), shape (u + 1, n)."""
    u, n = band.shape[0] - 1, band.shape[1]
    y = np.zeros(n)
    for j in range(n):
        xj = x[j]
        s = band[u, j] * xj
        for d in range(1, min(u, j) + 1):
            a = band[u - d, j]  # A[j - d, j]
            y[j - d] += a * xj
            s += a * x[j - d]
        y[j] += s
    return y


@jit
def solve_into(code, U, W, L, piv, b, x):
    """Solve ``A x = b`` with the factors of :func:`factor_into` (``code`` CHOLESKY or LU); ``x`` may be
    ``b``."""
    if code == CHOLESKY:
        cholesky_solve_into(U, b, x)
    else:
        lu_solve_into(W, L, piv, b, x)


@jit
def factor_solve(code, U, W, L, piv, b):
    """:func:`solve_into` into a new array."""
    x = b.copy()
    solve_into(code, U, W, L, piv, x, x)
    return x


@jit
def condense_inverse(code, U, W, L, piv, rows, out):
    """``E^T A^-1 E`` for the unit columns ``E`` at ``rows``, into ``out`` (c, c)."""
    n = U.shape[0]
    c = rows.shape[0]
    e = np.zeros(n)
    x = np.empty(n)
    for a in range(c):
        e[rows[a]] = 1.0
        solve_into(code, U, W, L, piv, e, x)
        e[rows[a]] = 0.0
        for b in range(c):
            out[b, a] = x[rows[b]]
