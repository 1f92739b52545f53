"""The load-control predictor: extrapolation of the path in corotational variables, compiled.

At every converged point the path is known with its tangent ``t = du/dlambda``; in corotational variables
that is, per element, the stretch ``u_l`` and chord rotation ``psi`` with their rates ``r . t`` and
``z . t / l`` (Crisfield's rows of B), and per node the rotations with theirs. The predictor for the next
level is the Hermite polynomial through the last few points (values and rates; cubic through two points,
quintic through three) evaluated there: the chords are turned and stretched to the extrapolated values and
the node translations fitted to them (:func:`fem.assembly.chord_fit`, exact for chains and trees), so the
rotations are extrapolated as angles, never linearised in the displacements. With a single point (the
start) this is the corotational tangent predictor the solver used before, which is first order; on the
flexure's 100 N levels the history brings the corrections from 3.1 to 2.4 per level (4, 3, 3, then 2).

History is only used where it is near enough: a point joins if the step does not exceed twice the spacing it
adds (``|h| <= 2 |Delta lambda|``, same direction). Models without a chord fit (a direction unsupported in
some part of the frame) extrapolate the displacements themselves.
"""

from __future__ import annotations

import numpy as np

from .._jit import inline, jit
from ..assembly import chord_fit
from ..elements import corotational_beam as beam

__all__ = ["MAX_POINTS", "MAX_RATIO", "first_point", "predict", "push", "rates_into"]

#: converged points used at most (values and rates: a polynomial of degree 2 * MAX_POINTS - 1)
MAX_POINTS = 3
#: a point joins when the step is at most this many times the spacing it adds
MAX_RATIO = 2.0


@jit
def rates_into(arrays, x, ul, psi, u, t, f, df):
    """Predictor variables ``f = (u_l (m), psi (m), u (3 n))`` and their rates ``df`` from the path tangent
    ``t`` (3 n,), written into ``f`` and ``df``."""
    elem_dofs = arrays.elem_dofs
    m = ul.shape[0]
    for e in range(m):
        d0 = t[elem_dofs[e, 3]] - t[elem_dofs[e, 0]]
        d1 = t[elem_dofs[e, 4]] - t[elem_dofs[e, 1]]
        l_n = beam.chord_length(x[e, 0], x[e, 1])
        c, s = x[e, 0] / l_n, x[e, 1] / l_n
        f[e] = ul[e]
        f[m + e] = psi[e]
        df[e] = c * d0 + s * d1
        df[m + e] = (c * d1 - s * d0) / l_n
    for g in range(u.shape[0]):
        f[2 * m + g] = u[g]
        df[2 * m + g] = t[g]


@jit
def push(lams, FH, DH, n_pts, lam, f, df):
    """Append a converged point to the history (oldest first, at most ``lams.shape[0]`` points); returns the
    new count."""
    nv = FH.shape[1]
    if n_pts == lams.shape[0]:
        for i in range(n_pts - 1):
            lams[i] = lams[i + 1]
            for j in range(nv):
                FH[i, j] = FH[i + 1, j]
                DH[i, j] = DH[i + 1, j]
        n_pts -= 1
    lams[n_pts] = lam
    for j in range(nv):
        FH[n_pts, j] = f[j]
        DH[n_pts, j] = df[j]
    return n_pts + 1


@jit
def first_point(lams, n_pts, target):
    """The oldest history point used for a step to ``target``: a point joins while the step is at most
    :data:`MAX_RATIO` times the spacing it adds, in the same direction."""
    h = target - lams[n_pts - 1]
    first = n_pts - 1
    while first > 0:
        spacing = lams[first] - lams[first - 1]
        if spacing * h <= 0 or abs(h) > MAX_RATIO * abs(spacing):
            break
        first -= 1
    return first


@jit
def _hermite_weights(lams, target):
    """Weights ``w`` with ``p(target) = sum_i w[2i] f_i + w[2i+1] f'_i`` for the Hermite polynomial ``p``
    through values and derivatives at ``lams`` (confluent Vandermonde, in ``s = (lambda - lams[-1]) / h``)."""
    p = lams.shape[0]
    n = 2 * p
    h = target - lams[p - 1]
    A = np.zeros((n, n))  # A[k, row] = d(row condition)/d(c_k): the transposed system V^T z = ones
    for i in range(p):
        s = (lams[i] - lams[p - 1]) / h
        for k in range(n):
            A[k, 2 * i] = s**k
            A[k, 2 * i + 1] = k * s ** (k - 1) if k > 0 else 0.0
    z = np.ones(n)
    for c in range(n):  # Gaussian elimination with partial pivoting
        r = c
        for i in range(c + 1, n):
            if abs(A[i, c]) > abs(A[r, c]):
                r = i
        if r != c:
            for j in range(n):
                A[c, j], A[r, j] = A[r, j], A[c, j]
            z[c], z[r] = z[r], z[c]
        for i in range(c + 1, n):
            f = A[i, c] / A[c, c]
            for j in range(c, n):
                A[i, j] -= f * A[c, j]
            z[i] -= f * z[c]
    for c in range(n - 1, -1, -1):
        s = z[c]
        for j in range(c + 1, n):
            s -= A[c, j] * z[j]
        z[c] = s / A[c, c]
    for i in range(p):
        z[2 * i + 1] *= h  # derivatives in s are h times those in lambda
    return z


@inline
def predict(arrays, lams, F, DF, target, x_last, supported, P_ref):
    """The predicted increment (3 n,) from the last point ``lams[-1]`` to ``target``.

    ``F``, ``DF`` (p, 2 m + 3 n) are the variables and rates of :func:`rates_into` at ``lams``;
    ``supported`` (3 n,) the supported DOFs, whose increment is ``h * P_ref`` (empty ``P_ref``: zero)."""
    p = lams.shape[0]
    m = x_last.shape[0]
    nv = F.shape[1]
    nd = nv - 2 * m
    wts = _hermite_weights(lams, target)
    inc = np.zeros(nv)
    last = F[p - 1]
    for i in range(p):
        wv, wd = wts[2 * i], wts[2 * i + 1]
        for j in range(nv):
            inc[j] += wv * (F[i, j] - last[j]) + wd * DF[i, j]
    h = target - lams[p - 1]
    base = np.empty(nd)
    for g in range(nd):
        if supported[g]:
            base[g] = h * P_ref[g] if P_ref.shape[0] > 0 else 0.0
        else:
            base[g] = inc[2 * m + g]
    if not arrays.chord_ok:
        return base
    return chord_fit(arrays, x_last, inc[:m], inc[m:2 * m], base)
