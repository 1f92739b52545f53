"""The plate strip of the width model: one side's anticlastic deflection w(x, y) as a Kirchhoff strip over
its flexible length, clamped in the solid corners, driven by the beam's curvature (Ashwell's energy in two
dimensions; :mod:`vsu.analysis.flexure.width` uses it). The derivation and its measurements are in
docs/notes/corner-offsets-and-width.md. SI units.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.sparse import csr_matrix

from fem.banded import CHOLESKY
from fem.errors import SingularStiffnessError

from .strip_kernels import StripArrays, StripWork, strip_moment

__all__ = ["PlateStrip"]

_GX, _GW = np.polynomial.legendre.leggauss(5)


def _hermite(xi: np.ndarray, ell: float):
    """Cubic Hermite shapes (w0, w0', w1, w1') and their x-derivatives at xi in [0, 1]: (n, 4) each."""
    x = np.asarray(xi, float)[:, None]
    ell = np.reshape(np.asarray(ell, float), (-1, 1))
    n0 = np.hstack([1 - 3 * x**2 + 2 * x**3, ell * (x - 2 * x**2 + x**3), 3 * x**2 - 2 * x**3,
                    ell * (-(x**2) + x**3)])
    n1 = np.hstack([-6 * x + 6 * x**2, ell * (1 - 4 * x + 3 * x**2), 6 * x - 6 * x**2,
                    ell * (-2 * x + 3 * x**2)]) / ell
    n2 = np.hstack([-6 + 12 * x, ell * (-4 + 6 * x), 6 - 12 * x, ell * (-2 + 6 * x)]) / ell**2
    return n0, n1, n2


class _Hermite1D:
    """Cubic Hermite space on a 1D mesh, DOF 2 i + k; basis values at every Gauss point."""

    def __init__(self, nodes: np.ndarray):
        self.nodes = np.asarray(nodes, float)
        self.n_dof = 2 * self.nodes.size
        a, b = self.nodes[:-1], self.nodes[1:]
        ell = b - a
        xi = 0.5 * (_GX + 1.0)
        self.x = (a[:, None] + xi[None, :] * ell[:, None]).ravel()
        self.w = (0.5 * _GW[None, :] * ell[:, None]).ravel()
        self.dof = np.repeat(2 * np.arange(a.size)[:, None] + np.arange(4)[None, :], _GX.size, axis=0)
        self.N, self.d1, self.d2 = _hermite(np.tile(xi, a.size), np.repeat(ell, xi.size))

    def matrix(self, left, right, weight=None) -> np.ndarray:
        """Dense int weight left_i right_j over the mesh."""
        ww = self.w if weight is None else self.w * weight
        out = np.zeros((self.n_dof, self.n_dof))
        loc = np.einsum("g,gi,gj->gij", ww, left, right)
        np.add.at(out, (self.dof[:, :, None], self.dof[:, None, :]), loc)
        return out

    def load(self, weight) -> np.ndarray:
        return np.bincount(self.dof.ravel(), weights=((self.w * weight)[:, None] * self.N).ravel(),
                           minlength=self.n_dof)

    def values(self, x) -> np.ndarray:
        """(len(x), n_dof) basis values at the points x."""
        x = np.asarray(x, float)
        out = np.zeros((x.size, self.n_dof))
        e = np.clip(np.searchsorted(self.nodes, x) - 1, 0, self.nodes.size - 2)
        a, b = self.nodes[e], self.nodes[e + 1]
        n0 = _hermite((x - a) / (b - a), b - a)[0]
        out[np.arange(x.size)[:, None], 2 * e[:, None] + np.arange(4)[None, :]] = n0
        return out


def _graded(length: float, n: int, first: float, both_ends: bool) -> np.ndarray:
    """n + 1 nodes on [0, length], growing geometrically from ``first`` at 0 (and at length)."""
    from scipy.optimize import brentq

    m = n // 2 if both_ends else n
    span = length / 2 if both_ends else length
    if first * m >= span:
        half = np.linspace(0.0, span, m + 1)
    else:
        r = brentq(lambda q: first * (q**m - 1) / (q - 1) - span, 1 + 1e-12, 50.0)
        half = np.r_[0.0, np.cumsum(first * r ** np.arange(m))]
        half[-1] = span
    return np.r_[half, length - half[::-1][1:]] if both_ends else half


#: iterative refinement of the strip's solve on an earlier factorisation (:mod:`fem.refine`): at most this
#: many steps, stopped when the step falls below REFINE_RTOL of the solution, abandoned (refactorised) when
#: a step is not at most REFINE_RATE times the one before
REFINE_MAX, REFINE_RTOL, REFINE_RATE = 8, 1e-9, 0.3
#: Searle's beta up to which the transverse basis of :func:`_transverse_basis` is built
BASIS_BETA_MAX = 5000.0
#: relative singular value below which a transverse shape is dropped
BASIS_RTOL = 1e-2


def _transverse_basis(Y, yf, T, width_m, nu) -> np.ndarray:
    """Shapes across the half width that span the strip's transverse deflection (columns in T's space).

    Snapshots: the uniformly bent strip's w(y) (Ashwell's problem, D w'''' + E h kappa^2 w = 0, w'' = nu
    kappa at the edge) for Searle's beta from 0 to :data:`BASIS_BETA_MAX`, with a twisting term, and the
    responses to the coupling terms that the clamped ends bring; orthonormalised by an SVD.
    """
    def red(a):
        return T.T @ a[np.ix_(yf, yf)] @ T

    my0, my1, my2 = red(Y.matrix(Y.N, Y.N)), red(Y.matrix(Y.d1, Y.d1)), red(Y.matrix(Y.d2, Y.d2))
    cy20 = red(Y.matrix(Y.d2, Y.N))
    fy = np.zeros(Y.n_dof)
    fy[-1] = 1.0
    fy = T.T @ fy[yf]
    beta = np.r_[0.0, np.geomspace(1e-2, BASIS_BETA_MAX, 40)]
    c = 12.0 * (1.0 - nu * nu) * beta**2 / width_m**4  # E h kappa^2 / D for beta = b^2 kappa / h
    a1 = np.array([0.0, 1.0, 100.0]) / width_m**2
    A = (my2[None, None] + c[:, None, None, None] * my0[None, None]
         + a1[None, :, None, None] * my1[None, None]).reshape(-1, *my0.shape)
    z = np.linalg.solve(A, np.broadcast_to(fy, (A.shape[0], fy.size))[..., None])
    rhs = np.concatenate([m @ z for m in (my1, cy20, cy20.T)], axis=2)
    S = np.concatenate([z, np.linalg.solve(A, rhs)], axis=2).transpose(1, 0, 2).reshape(fy.size, -1)
    S /= np.linalg.norm(S, axis=0)
    # the left singular vectors as the eigenvectors of S S^T (einsum's own loops, and an eigenproblem of
    # the transverse size: numpy's SVD of S wakes OpenBLAS's threads, which cost some 60 ms a strip on a
    # busy 2-core machine against 2 ms)
    ev, U = np.linalg.eigh(np.einsum("ik,jk->ij", S, S))
    sv = np.sqrt(np.maximum(ev[::-1], 0.0))
    return U[:, ::-1][:, sv > BASIS_RTOL * sv[0]]


@functools.lru_cache(maxsize=16)
def _across(width_m: float, poisson_ratio: float, n_y: int, reduced: bool) -> tuple:
    """The strip's transverse part: its Hermite space across the half width, the map T from the shapes to
    it (mean-free; with ``reduced`` the shapes of :func:`_transverse_basis`), the y matrices int N N dy (full)
    and, in the shapes, int N N, N' N', N'' N'', N'' N. It depends on the width and Poisson's ratio only,
    so a sweep over thickness, angle or length sets it up once (read-only arrays)."""
    b2 = width_m / 2
    edge = min(b2 / n_y, width_m / 100, 0.25e-3)
    y = b2 - _graded(b2, n_y, edge, False)[::-1]
    y[0] = 0.0
    Y = _Hermite1D(y)
    yf = np.r_[0, np.arange(2, Y.n_dof)]  # no slope at y = 0 (symmetry); the value there from the mean
    m = Y.load(np.ones_like(Y.w))[yf]
    T = np.vstack([-m[1:] / m[0], np.eye(yf.size - 1)])
    if reduced:  # a few transverse shapes instead of the full Hermite space across the width
        T = T @ _transverse_basis(Y, yf, T, width_m, poisson_ratio)

    def red(a):
        return T.T @ a[np.ix_(yf, yf)] @ T

    my0_full = Y.matrix(Y.N, Y.N)
    out = (Y, yf, T, my0_full, red(my0_full), red(Y.matrix(Y.d1, Y.d1)), red(Y.matrix(Y.d2, Y.d2)),
           red(Y.matrix(Y.d2, Y.N)))
    for a in (*out[1:], *vars(Y).values()):
        if isinstance(a, np.ndarray):
            a.setflags(write=False)
    return out


@functools.lru_cache(maxsize=16)
def _layout(width_m: float, poisson_ratio: float, n_y: int, reduced: bool, nxf: int) -> tuple:
    """The strip's band layout for ``nxf`` x DOFs and the transverse shapes of :func:`_across`: the x DOF
    pairs (i, k <= i + 3) that couple, which entries of their blocks lie in the upper band and where in the
    band's storage, and the map from the pairs' kappa^2 weights to the band (each pair's block my0), as a
    matrix and as CSR arrays (independent of the thickness, the length and E: cached)."""
    my0 = _across(width_m, poisson_ratio, n_y, reduced)[4]
    ny = my0.shape[0]
    n, u = nxf * ny, 4 * ny - 1
    pi, pk = np.array([(i, k) for i in range(nxf) for k in range(i, min(i + 4, nxf))]).T
    rr, cc = np.meshgrid(np.arange(ny), np.arange(ny), indexing="ij")
    r, c = pi[:, None, None] * ny + rr[None], pk[:, None, None] * ny + cc[None]
    keep = r <= c
    flat = ((u + r - c) * n + c)[keep]
    kept = np.broadcast_to(my0[None], r.shape)[keep]
    pair_of = np.broadcast_to(np.arange(pi.size)[:, None, None], r.shape)[keep]
    row_flat = (c * (u + 1) + u + r - c)[keep]  # A[r, c] in the row-wise band (n, u + 1)
    band_map = csr_matrix((kept, (row_flat, pair_of)), shape=(n * (u + 1), pi.size))
    out = (pi, pk, keep, flat, band_map, _csr(band_map))
    for a in (*out[:4], *out[5]):
        a.setflags(write=False)
    return out


class PlateStrip:
    """One side's anticlastic deflection w(x, y) as a Kirchhoff plate strip, clamped in the solid corners.

    Energy (Ashwell's, in two dimensions): U = int int (D/2) [(kappa - w_xx)^2 + w_yy^2 - 2 nu (kappa -
    w_xx) w_yy + 2 (1 - nu) w_xy^2] + (E h / 2) kappa^2 w^2 dx dy, with mean-zero w across the width at
    every x, w = w_x = 0 at both ends of the flexible length, free long edges. The section moment is
    D b kappa + Delta M with Delta M(x) = -D nu [w_y]_{-b/2}^{b/2} + E h kappa int w^2 dy. Bicubic Hermite
    (Bogner-Fox-Schmit) elements on a tensor mesh graded towards the ends and the free edge, half the width
    (symmetry), the mean eliminated exactly; the banded system is solved by
    :func:`fem.refine.refined_solve_into` (in :func:`~vsu.analysis.flexure.strip_kernels.strip_moment`).

    Parameters: the flexible length and width [m], ``thickness(x)`` [m], E [Pa], nu, the points where
    Delta M is wanted (beam element midpoints) [m], and the elements along the length and the half width.
    """

    def __init__(self, length_m, width_m, thickness, youngs_modulus_Pa, poisson_ratio, x_eval,
                 n_x: int = 32, n_y: int = 12, reduced: bool = True):
        end = min(length_m / n_x, width_m / 40, 0.25e-3)
        self.X = X = _Hermite1D(_graded(length_m, n_x, end, True))
        self.Y, yf, T, self.my0_full, my0, my1, my2, cy20 = _across(float(width_m), float(poisson_ratio),
                                                                   int(n_y), bool(reduced))
        self.E, self.nu, nu = youngs_modulus_Pa, poisson_ratio, poisson_ratio
        self.h_gauss = thickness(X.x)
        dg = self.D_gauss = self._D(self.h_gauss)
        self.T, self.yf, self.my0 = T, yf, my0
        Y = self.Y
        xf = self.xf = np.arange(2, X.n_dof - 2)  # clamped ends

        def xm(a):
            return a[np.ix_(xf, xf)]

        ax0, ax1, ax2 = (xm(X.matrix(a, a, dg)) for a in (X.N, X.d1, X.d2))
        cx20 = xm(X.matrix(X.d2, X.N, dg))
        self.ny = ny = my0.shape[0]
        self.n = xf.size * ny
        self.u = 4 * ny - 1  # upper bandwidth: x DOFs couple within 3 neighbours
        pi, pk, self._keep, self._flat, band_map, band_map_csr = _layout(
            float(width_m), float(poisson_ratio), int(n_y), bool(reduced), int(xf.size))
        self._pi, self._pk = pi, pk
        blocks = (ax2[pi, pk][:, None, None] * my0 + ax0[pi, pk][:, None, None] * my2
                  + nu * (cx20[pi, pk][:, None, None] * cy20.T + cx20[pk, pi][:, None, None] * cy20)
                  + 2.0 * (1.0 - nu) * ax1[pi, pk][:, None, None] * my1)
        self.band0 = self._band(blocks)
        fy = np.zeros(Y.n_dof)
        fy[-1] = 1.0  # int Y_j'' dy = [Y_j']: the slope DOF at the edge
        self.fy = T.T @ fy[yf]
        xv = np.asarray(x_eval, float)
        self.Xv = X.values(xv)[:, xf]
        self.h_eval = thickness(xv)
        # what delta_moment needs, as matrices: the kappa^2 term's x-pairs and the load from the Gauss points
        # (each Gauss point lies in one element, whose 4 DOFs differ: one product per pair and point)
        g = np.arange(X.w.size)
        basis = np.zeros((g.size, X.n_dof))
        basis[g[:, None], X.dof] = X.N
        weighted = X.w[:, None] * basis
        self._pair_gauss = (weighted[:, xf[pi]] * basis[:, xf[pk]]).T
        self._load_gauss = weighted[:, xf].T
        wy = np.zeros((ny, Y.n_dof))
        wy[:, yf] = T.T
        self._m0 = wy @ self.my0_full @ wy.T
        self._edge = wy[:, -1]
        self._D_eval = self._D(self.h_eval)
        # what delta_moment computes, as maps: the kappa^2 pair weights, the band they add (each pair's block
        # my0 at its place in the band), the Poisson load from D kappa at the Gauss points
        self._pair_weight = self._pair_gauss * (self.E * self.h_gauss)[None, :]
        self._band_map = band_map
        self._rows0 = np.ascontiguousarray(self.band0.T).ravel()
        self._poisson_load = self._load_gauss * (self.nu * self.D_gauss)[None, :]
        self.arrays = StripArrays(*_dense_csr(self._pair_weight), *band_map_csr, self._rows0,
                                  *_dense_csr(self._poisson_load), np.ascontiguousarray(self.fy),
                                  *_dense_csr(self.Xv),
                                  np.ascontiguousarray(self._m0), np.ascontiguousarray(self._edge),
                                  -self._D_eval * self.nu, self.E * self.h_eval, pi.astype(np.int64),
                                  pk.astype(np.int64), REFINE_MAX, REFINE_RTOL,
                                  REFINE_RATE)
        self.work = StripWork(np.empty((self.n, self.u + 1)), np.empty((self.n, self.u + 1)),
                              np.empty(self.n), np.zeros(5, dtype=np.int64))

    def reset(self) -> None:
        """Forget the last factorisation and solution (the next solve factorises)."""
        self.work.state[0] = 0
        self.work.state[2] = 0

    @property
    def factorisations(self) -> int:
        """How many Cholesky factors the strip's solves computed."""
        return int(self.work.state[1])

    def _band(self, blocks):
        flat = np.bincount(self._flat, weights=blocks[self._keep], minlength=(self.u + 1) * self.n)
        return flat.reshape(self.u + 1, self.n)

    def _D(self, h):
        return self.E * h**3 / (12.0 * (1.0 - self.nu**2))

    def delta_moment(self, kappa_gauss, kappa_eval) -> np.ndarray:
        """Delta M [N m] at the evaluation points for the signed curvature at the x Gauss points and there.

        Raises
        ------
        SingularStiffnessError
            When the strip's matrix is not positive definite.
        """
        out = np.empty(self.Xv.shape[0])
        code = strip_moment(self.arrays, self.work, np.ascontiguousarray(kappa_gauss, dtype=float),
                            np.ascontiguousarray(kappa_eval, dtype=float), out, REFINE_RTOL)
        if code != CHOLESKY:
            self.reset()
            raise SingularStiffnessError("plate strip: the matrix is not positive definite")
        return out


def _dense_csr(a: np.ndarray) -> tuple:
    """:func:`_csr` of a dense 2D array, the same arrays (its non-zeros row by row, columns ascending:
    what scipy's conversion gives) without scipy's COO round trip (a new geometry's strip converts three)."""
    r, c = np.nonzero(a)
    indptr = np.zeros(a.shape[0] + 1, np.int64)
    np.cumsum(np.bincount(r, minlength=a.shape[0]), out=indptr[1:])
    return indptr, c.astype(np.int64), np.ascontiguousarray(a[r, c], dtype=float)


def _csr(a) -> tuple:
    """(indptr, indices, data) of ``a`` in CSR (the order scipy's product sums in)."""
    m = csr_matrix(a)
    return (m.indptr.astype(np.int64), m.indices.astype(np.int64), np.ascontiguousarray(m.data, dtype=float))
