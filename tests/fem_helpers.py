"""Model builders and banded test matrices shared by the fem tests (plain numpy; no vsu)."""

import numpy as np

from fem.model import Model


def cantilever(n, L=1.0, EI=1.0, EA=1e7, tip=(0.0, 1.0, 0.0), angle=0.0):
    """Cantilever along direction ``angle`` clamped at node 0, reference tip load ``tip`` (Fx, Fy, Mz)."""
    s = np.linspace(0.0, L, n + 1)
    nodes = np.c_[s * np.cos(angle), s * np.sin(angle)]
    el = np.c_[np.arange(n), np.arange(1, n + 1)]
    sup = np.zeros((n + 1, 3), bool)
    sup[0] = True
    loads = np.zeros((n + 1, 3))
    loads[-1] = tip
    return Model(nodes, el, EA, EI, sup, loads)


def band_rows(A, u):
    """The row-wise upper band (n, u + 1) of A: rows[j, u - d] = A[j - d, j]."""
    n = A.shape[0]
    rows = np.zeros((n, u + 1))
    for j in range(n):
        for d in range(min(u, j) + 1):
            rows[j, u - d] = A[j - d, j]
    return rows


def banded_spd(n, u, rng):
    """A random symmetric positive definite (n, n) matrix of half-bandwidth ``u``: a banded B B^T plus n on
    the diagonal."""
    B = np.triu(np.tril(rng.standard_normal((n, n)), u), -u)
    return np.triu(np.tril(B @ B.T, u), -u) + n * np.eye(n)
