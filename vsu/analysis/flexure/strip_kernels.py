"""The compiled kernels of the width model: the plate strip's Delta M for a curvature field
(:func:`strip_moment`, what :meth:`vsu.analysis.flexure.strip.PlateStrip.delta_moment` runs) and the fixed
point of the quarter beam under tension with the strip's Delta M as element moments (:func:`fixed_point`:
Newton of the beam (:func:`fem.solvers.newton.newton_core`) and the strip's solve alternated in one compiled
call per load, no Python per iteration). The arrays they take are built by the strip and by
:mod:`vsu.analysis.flexure.width`. SI units.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from fem._jit import jit
from fem.banded import CHOLESKY, LU, cholesky_rows_factor_into, cholesky_solve_into, factor_into, solve_into
from fem.refine import refined_solve_into, row_band_matvec
from fem.solvers.newton import FIXED_LOAD, Control, Loading, newton_core

__all__ = ["StripArrays", "StripWork", "BeamLoads", "strip_moment", "fixed_point", "curvatures",
           "tangent_elongation", "beam_newton", "FP_CONVERGED", "FP_BEAM_FAILED",
           "FP_STRIP_SINGULAR", "FP_NO_FIXED_POINT"]

#: outcomes of :func:`fixed_point`
FP_CONVERGED, FP_BEAM_FAILED, FP_STRIP_SINGULAR, FP_NO_FIXED_POINT = 0, 1, 2, 3


class StripArrays(NamedTuple):
    """The strip's linear algebra (:class:`~vsu.analysis.flexure.strip.PlateStrip`), as sparse maps."""

    #: CSR (n_pairs rows, ng columns) of E h int N_i N_k at the Gauss points: the kappa^2 pair weights
    pw_ptr: np.ndarray
    pw_idx: np.ndarray
    pw_val: np.ndarray
    #: CSR (n (u + 1) rows, n_pairs columns): each pair's block my0 at its place in the row-wise band
    bm_ptr: np.ndarray
    bm_idx: np.ndarray
    bm_val: np.ndarray
    #: (n (u + 1),) the band without the kappa^2 term
    rows0: np.ndarray
    #: CSR (nxf rows, ng columns): the Poisson load nu D int N at the Gauss points
    pl_ptr: np.ndarray
    pl_idx: np.ndarray
    pl_val: np.ndarray
    #: (ny,) the edge slope of each transverse shape (the Poisson load's y factor)
    fy: np.ndarray
    #: CSR (m rows, nxf columns): the x basis at the evaluation points
    xv_ptr: np.ndarray
    xv_idx: np.ndarray
    xv_val: np.ndarray
    #: (ny, ny) int w_a w_b dy; (ny,) w at the edge
    m0: np.ndarray
    edge: np.ndarray
    #: (m,) -D nu and E h at the evaluation points
    poisson_eval: np.ndarray
    eh_eval: np.ndarray
    #: (n_pairs,) the x DOFs (in the band's numbering) of each kappa^2 pair (whose block is ``m0``)
    pair_i: np.ndarray
    pair_k: np.ndarray
    #: refinement of :func:`fem.refine.refined_solve_into` (``rtol``: of a solve to be exact)
    max_steps: int
    rtol: float
    rate: float


class StripWork(NamedTuple):
    """What the strip's solves keep: the band ``rows`` (n, u + 1), its last factor ``U``, the last
    solution ``z`` (n,) and ``state`` (int64, 5: whether ``U`` holds a factor, how many factors were
    computed, whether ``z`` holds a solution (the next solve starts from it), how many refinement steps
    and solves were made)."""

    rows: np.ndarray
    U: np.ndarray
    z: np.ndarray
    state: np.ndarray


class BeamLoads(NamedTuple):
    """The beam of the fixed point: the tension's load on the equations ``F_t`` (n_eq,), the equations of
    each element's end rotations ``eq0, eq1`` (m,; -1 where supported), the prescribed pattern ``P_ref``
    (empty: none), EI (m,), Newton's tolerances and ``count`` (int64, 2: Newton solves and residual
    evaluations, added to)."""

    F_t: np.ndarray
    eq0: np.ndarray
    eq1: np.ndarray
    P_ref: np.ndarray
    EI: np.ndarray
    rtol: float
    utol: float
    max_corrections: int
    min_rotation: float
    count: np.ndarray


@jit
def _csr_matvec(ptr, idx, val, x, y):
    """y = A x for the CSR matrix (ptr, idx, val), summed in index order (as scipy's)."""
    for r in range(ptr.shape[0] - 1):
        s = 0.0
        for j in range(ptr[r], ptr[r + 1]):
            s += val[j] * x[idx[j]]
        y[r] = s


@jit
def strip_moment(sa, sw, kg, kappa, out, rtol):
    """Delta M [N m] at the evaluation points into ``out`` for the signed curvature ``kg`` at the x Gauss
    points and ``kappa`` at the evaluation points [1/m] (the strip of
    :class:`~vsu.analysis.flexure.strip.PlateStrip`: band and load assembled, solved by
    :func:`fem.refine.refined_solve_into` on ``sw``'s last factor, refined to ``rtol``). Returns the factor
    code (CHOLESKY or the failure of the factorisation; then ``out`` is meaningless)."""
    ng = kg.shape[0]
    kg2 = np.empty(ng)
    for g in range(ng):
        kg2[g] = kg[g] * kg[g]
    pairs = np.empty(sa.pw_ptr.shape[0] - 1)
    _csr_matvec(sa.pw_ptr, sa.pw_idx, sa.pw_val, kg2, pairs)
    flat = sw.rows.reshape(-1)
    _csr_matvec(sa.bm_ptr, sa.bm_idx, sa.bm_val, pairs, flat)
    for i in range(flat.shape[0]):
        flat[i] = sa.rows0[i] + flat[i]
    nxf, ny = sa.pl_ptr.shape[0] - 1, sa.fy.shape[0]
    px = np.empty(nxf)
    _csr_matvec(sa.pl_ptr, sa.pl_idx, sa.pl_val, kg, px)
    rhs = np.empty(nxf * ny)
    for i in range(nxf):
        for a in range(ny):
            rhs[i * ny + a] = px[i] * sa.fy[a]
    z = sw.z
    code, factorised, steps = refined_solve_into(sw.rows, sw.U, sw.state[0] != 0, rhs, z, sw.state[2] != 0,
                                                 sa.max_steps, rtol, sa.rate)
    sw.state[3] += steps
    sw.state[4] += 1
    if factorised:
        sw.state[1] += 1
        sw.state[0] = 1 if code == CHOLESKY else 0
    sw.state[2] = 1 if code == CHOLESKY else 0
    if code != CHOLESKY:
        return code
    m = out.shape[0]
    aw, maw = np.empty(ny), np.empty(ny)
    for e in range(m):
        w2 = _point_values(sa, z, e, aw, maw)
        slope = 0.0
        for a in range(ny):
            slope += aw[a] * sa.edge[a]
        out[e] = 2.0 * (sa.poisson_eval[e] * slope + sa.eh_eval[e] * kappa[e] * w2)
    return code


@jit
def curvatures(q, EI, kappa):
    """The signed curvature (M2 - M1) / (2 EI) of every element into ``kappa`` from local forces ``q``."""
    for e in range(kappa.shape[0]):
        kappa[e] = (q[e, 2] - q[e, 1]) / (2.0 * EI[e])


@jit
def beam_newton(arrays, bl, dm, it, work, max_corrections):
    """Newton of the beam under the tension and the element moments ``dm`` (nodal moments dm at each
    element's first node, -dm at its second) from the iterate ``it`` (in place), at most
    ``max_corrections`` corrections. Returns (converged, usable: the last iterate's residual finite and
    its tangent factorised)."""
    F = bl.F_t.copy()
    for e in range(dm.shape[0]):
        if bl.eq0[e] >= 0:
            F[bl.eq0[e]] += dm[e]
    for e in range(dm.shape[0]):
        if bl.eq1[e] >= 0:
            F[bl.eq1[e]] -= dm[e]
    s = 0.0
    for i in range(F.shape[0]):
        s += F[i] * F[i]
    ctl = Control(FIXED_LOAD, 1.0, 0.0, 0.0, 0.0, F[:0], bl.rtol, bl.utol, max_corrections, bl.min_rotation)
    converged, _, evaluations, code, _, _, _ = newton_core(arrays, Loading(F, np.sqrt(s), bl.P_ref), ctl,
                                                           it, work)
    bl.count[0] += 1
    bl.count[1] += evaluations
    usable = np.isfinite(work.hist[evaluations - 1]) and (code == CHOLESKY or code == LU)
    return converged, usable


@jit
def _strip_at(sa, sw, gauss_el, kappa, kg, out, rtol):
    """:func:`strip_moment` for the curvature ``kappa`` of every beam element (``gauss_el``: the element of
    each x Gauss point; ``kg`` its work array)."""
    for g in range(kg.shape[0]):
        kg[g] = kappa[gauss_el[g]]
    return strip_moment(sa, sw, kg, kappa, out, rtol)


@jit
def fixed_point(arrays, bl, sa, sw, gauss_el, it, work, dm, tol, max_iter, inner):
    """The beam under its tension with the strip's Delta M, iterated to a fixed point from the iterate
    ``it`` and the element moments ``dm`` (both in place): beam, curvature, the strip's Delta M, until
    Delta M changes by less than ``tol`` of the largest moment, then the beam once more, converged
    (``gauss_el``: the element of each of the strip's x Gauss points). ``work.q`` holds the start's local
    forces when ``dm`` is to be the strip's at the start (``dm[0]`` nan).

    Inexact iterations: the beam's Newton is cut after ``inner`` corrections (0: converged) and the
    strip's solve refined to 1e-2 of the last change of Delta M (not below its exact ``sa.rtol``; 1e-5
    at the first): both errors vanish with the change, so the fixed point is the same (k within 1e-9 of
    exact inner solves, measured on the shipped designs).

    Returns ``(outcome, iterations)``: FP_CONVERGED, FP_BEAM_FAILED, FP_STRIP_SINGULAR or
    FP_NO_FIXED_POINT."""
    m = dm.shape[0]
    kappa, new, kg = np.empty(m), np.empty(m), np.empty(gauss_el.shape[0])
    if np.isnan(dm[0]):
        curvatures(work.q, bl.EI, kappa)
        if _strip_at(sa, sw, gauss_el, kappa, kg, dm, sa.rtol) != CHOLESKY:
            return FP_STRIP_SINGULAR, 0
    corrections = bl.max_corrections if inner <= 0 else min(inner, bl.max_corrections)
    rtol = max(sa.rtol, 1e-5)
    for k in range(1, max_iter + 1):
        _, usable = beam_newton(arrays, bl, dm, it, work, corrections)
        if not usable:
            return FP_BEAM_FAILED, k
        curvatures(work.q, bl.EI, kappa)
        if _strip_at(sa, sw, gauss_el, kappa, kg, new, rtol) != CHOLESKY:
            return FP_STRIP_SINGULAR, k
        dmax, mmax = 0.0, 0.0
        for e in range(m):
            dmax = max(dmax, abs(new[e] - dm[e]))
            mmax = max(mmax, abs(bl.EI[e] * kappa[e]))
            dm[e] = new[e]
        change = dmax / max(mmax, 1e-300)
        if change <= tol:
            converged, _ = beam_newton(arrays, bl, dm, it, work, bl.max_corrections)
            return (FP_CONVERGED if converged else FP_BEAM_FAILED), k
        rtol = max(sa.rtol, 1e-2 * change)
    return FP_NO_FIXED_POINT, max_iter


@jit
def _strip_linearised(sa, sw, kappa):
    """What the strip's derivative at its last solution ``sw.z`` (curvature ``kappa``) reuses: my0 z per x
    DOF (nxf, ny), and per evaluation point m0 aw (m, ny) and int w^2 dy (m,), aw = w(x_e) in the shapes."""
    nxf, ny, m = sa.pl_ptr.shape[0] - 1, sa.fy.shape[0], kappa.shape[0]
    z = sw.z
    y = np.zeros((nxf, ny))
    for i in range(nxf):
        for a in range(ny):
            s = 0.0
            for b in range(ny):
                s += sa.m0[a, b] * z[i * ny + b]
            y[i, a] = s
    g, w2 = np.empty((m, ny)), np.empty(m)
    aw = np.empty(ny)
    for e in range(m):
        w2[e] = _point_values(sa, z, e, aw, g[e])
    return y, g, w2


@jit
def _point_values(sa, z, e, aw, maw):
    """The strip's solution ``z`` at evaluation point ``e``: w(x_e) in the transverse shapes into ``aw``,
    m0 aw into ``maw``; returns int w^2 dy = aw . m0 aw."""
    ny = aw.shape[0]
    for a in range(ny):
        s = 0.0
        for j in range(sa.xv_ptr[e], sa.xv_ptr[e + 1]):
            s += sa.xv_val[j] * z[sa.xv_idx[j] * ny + a]
        aw[a] = s
    w2 = 0.0
    for b in range(ny):
        s = 0.0
        for a in range(ny):
            s += aw[a] * sa.m0[a, b]
        maw[b] = s
        w2 += s * aw[b]
    return w2


@jit
def _strip_tangent_step(sa, sw, gauss_el, kappa, lin, dk, dz, out):
    """One step of the strip's derivative at the curvature ``kappa`` (its band ``sw.rows``, solution
    ``sw.z``, ``lin`` from :func:`_strip_linearised`) in the direction ``dk`` of the element curvatures:
    A dz = d(rhs) - dA z (dA from the kappa^2 term, d(rhs) the Poisson load of dk) by one refinement step
    of ``dz`` on the strip's factor ``sw.U`` (of a nearby matrix); dDelta M = 2 (-D nu d(slope) + E h (dk
    int w^2 + 2 kappa int w dw)) into ``out``."""
    y, g, w2 = lin
    ng, npairs = gauss_el.shape[0], sa.pw_ptr.shape[0] - 1
    nxf, ny, n = sa.pl_ptr.shape[0] - 1, sa.fy.shape[0], dz.shape[0]
    dkg, w = np.empty(ng), np.empty(ng)
    for q in range(ng):
        dkg[q] = dk[gauss_el[q]]
        w[q] = 2.0 * kappa[gauss_el[q]] * dkg[q]  # d(kappa^2)
    pairs = np.empty(npairs)
    _csr_matvec(sa.pw_ptr, sa.pw_idx, sa.pw_val, w, pairs)
    px = np.empty(nxf)
    _csr_matvec(sa.pl_ptr, sa.pl_idx, sa.pl_val, dkg, px)
    r = np.empty(n)
    row_band_matvec(sw.rows, dz, r)
    for i in range(nxf):
        for a in range(ny):
            r[i * ny + a] = px[i] * sa.fy[a] - r[i * ny + a]
    for p in range(npairs):  # - dA z: each x pair's block my0 (symmetric) times the pair's d(weight)
        i, k, c = sa.pair_i[p], sa.pair_k[p], pairs[p]
        for a in range(ny):
            r[i * ny + a] -= c * y[k, a]
        if i != k:
            for a in range(ny):
                r[k * ny + a] -= c * y[i, a]
    step = np.empty(n)
    cholesky_solve_into(sw.U, r, step)
    for i in range(n):
        dz[i] += step[i]
    for e in range(out.shape[0]):
        slope, dw2 = 0.0, 0.0
        for a in range(ny):
            da = 0.0
            for j in range(sa.xv_ptr[e], sa.xv_ptr[e + 1]):
                da += sa.xv_val[j] * dz[sa.xv_idx[j] * ny + a]
            slope += da * sa.edge[a]
            dw2 += 2.0 * g[e, a] * da
        out[e] = 2.0 * (sa.poisson_eval[e] * slope + sa.eh_eval[e] * (dk[e] * w2[e] + kappa[e] * dw2))


@jit
def _curvature_change(arrays, bl, du, dk):
    """The element curvatures' change ``dk`` for the change ``du`` of the equations: kappa = (M2 - M1) /
    (2 EI) = (theta_2l - theta_1l) / l0 in the linear local law, whose chord rotations cancel."""
    for e in range(dk.shape[0]):
        r0 = du[bl.eq0[e]] if bl.eq0[e] >= 0 else 0.0
        r1 = du[bl.eq1[e]] if bl.eq1[e] >= 0 else 0.0
        dk[e] = (r1 - r0) / arrays.l0[e]


@jit
def tangent_elongation(arrays, bl, sa, sw, gauss_el, work, F_ref, elong, strip, tol, max_apply):
    """d delta / dt at the beam's last evaluation in ``work`` (the converged iterate of :func:`fixed_point`
    or of a plane-strain state): (K_t - B dDelta M/du) du = F_ref, with ``strip`` the strip's Delta M
    coupled (its band and solution at that curvature in ``sw``), else the plain beam; ``F_ref`` (n_eq,)
    the load of a unit tension, ``elong`` (n_eq,) delta's coefficients. The coupling is iterated on the
    beam's factor, du = K_t^-1 (F_ref + B dDelta M(du)), until d delta / dt changes by less than ``tol`` of
    itself (at most ``max_apply`` strip derivatives). Returns (d delta / dt, strip derivatives,
    outcome)."""
    n_eq, m = F_ref.shape[0], bl.EI.shape[0]
    code, _, _, _ = factor_into(work.bt, work.U, work.W, work.L, work.piv)
    if code != CHOLESKY and code != LU:
        return math.nan, 0, FP_BEAM_FAILED
    du, rhs = np.empty(n_eq), np.empty(n_eq)
    solve_into(code, work.U, work.W, work.L, work.piv, F_ref, du)
    d = 0.0
    for i in range(n_eq):
        d += elong[i] * du[i]
    if not strip:
        return d, 0, FP_CONVERGED
    kappa, dk, ddm = np.empty(m), np.empty(m), np.empty(m)
    curvatures(work.q, bl.EI, kappa)
    if sw.state[0] == 0:  # no factor at hand (a fixed point of a straight beam): the strip's own
        if cholesky_rows_factor_into(sw.rows, sw.U)[0] != CHOLESKY:
            return math.nan, 0, FP_STRIP_SINGULAR
        sw.state[0] = 1
        sw.state[1] += 1
    lin = _strip_linearised(sa, sw, kappa)
    dz = np.zeros(sw.z.shape[0])
    for j in range(1, max_apply + 1):
        if j == max_apply // 2:  # the refinement on the strip's factor stalls: a new factor
            if cholesky_rows_factor_into(sw.rows, sw.U)[0] != CHOLESKY:
                return math.nan, j, FP_STRIP_SINGULAR
            sw.state[1] += 1
        _curvature_change(arrays, bl, du, dk)
        _strip_tangent_step(sa, sw, gauss_el, kappa, lin, dk, dz, ddm)
        sw.state[3] += 1
        for i in range(n_eq):
            rhs[i] = F_ref[i]
        for e in range(m):
            if bl.eq0[e] >= 0:
                rhs[bl.eq0[e]] += ddm[e]
            if bl.eq1[e] >= 0:
                rhs[bl.eq1[e]] -= ddm[e]
        solve_into(code, work.U, work.W, work.L, work.piv, rhs, du)
        last, d = d, 0.0
        for i in range(n_eq):
            d += elong[i] * du[i]
        if abs(d - last) <= tol * abs(d):
            return d, j, FP_CONVERGED
    return d, max_apply, FP_NO_FIXED_POINT

