"""The reachable stiffness set of a module at a pose and torque (docs/notes/joint-module.md, "Reachable
stiffness"): the least and greatest of each diagonal entry of K_s, and of each eigenvalue, over the tension
sets within the limits that balance the torque.

Each extremum is taken over the polytope t_min <= T_p + N lambda <= t_max: at every vertex (the solutions of
r of its faces, r = n - dof) and by SLSQP from the best vertices and the LP's centre. A function convex in
T (a diagonal entry with rigid wires and a convex law) takes its maximum at a vertex, so the vertex search
is exact there; the minima and the eigenvalues come from SLSQP.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from ...errors import AnalysisError
from .distribution import inside, setting, stiffness_of
from .module import JointModule

__all__ = ["ReachableStiffness", "reachable_stiffness", "vertices", "extremes", "MEASURES"]

#: what :func:`extremes` bounds: a diagonal entry of K_s, its j-th eigenvalue (ascending), or its trace
MEASURES = ("diagonal", "eig", "trace")


def vertices(s, tol: float = 1e-9) -> np.ndarray:
    """The vertices (v, r) of the feasible polytope in lambda (every r faces' solution that is feasible),
    all r-subsets of the 2n faces solved at once."""
    r = s.null.shape[1]
    g = np.vstack([s.null, -s.null])
    h = np.concatenate([s.t_min - s.t_p, s.t_p - s.t_max])
    if r == 0:
        return np.zeros((1 if np.all(h <= tol * max(1.0, s.t_max)) else 0, 0))
    idx = np.array(list(itertools.combinations(range(len(h)), r)))
    a = g[idx]  # (C, r, r)
    keep = np.abs(np.linalg.det(a)) >= 1e-12
    lam = np.linalg.solve(a[keep], h[idx[keep]][..., None])[..., 0]
    ok = np.all(lam @ g.T >= h - tol * max(1.0, s.t_max), axis=1)
    return lam[ok].reshape(-1, r)


def _measure(s, kind: str, j: int):
    """f(lambda) -> (value, gradient): diagonal entry j of K_s, or its j-th eigenvalue (ascending)."""

    def f(lam):
        ks, dks = stiffness_of(s, s.t_p + s.null @ lam)
        if kind == "diagonal":
            return float(ks[j, j]), s.null.T @ dks[:, j, j]
        if kind == "trace":
            return float(np.trace(ks)), s.null.T @ np.einsum("nii->n", dks)
        w, v = np.linalg.eigh(ks)
        return float(w[j]), s.null.T @ np.einsum("i,nik,k->n", v[:, j], dks, v[:, j])

    return f


def _samples(s, verts: np.ndarray, n: int, seed: int = 0) -> np.ndarray:
    """lambda (k, r): the vertices, their mean, the LP's centre (when T_p is within the limits) and ``n``
    convex combinations of the vertices (weights Dirichlet(1/2), a fixed seed), all feasible."""
    r = s.null.shape[1]
    w = np.random.default_rng(seed).dirichlet(np.full(len(verts), 0.5), size=n) if len(verts) > 1 else \
        np.ones((0, len(verts)))
    centre = np.zeros((1 if inside(s, np.zeros(r)) else 0, r))
    return np.vstack([verts, verts.mean(axis=0, keepdims=True), centre, w @ verts])


def _sampled_stiffness(s, lam: np.ndarray) -> np.ndarray:
    """K_s (k, dof, dof) at every lambda of ``lam`` (k, r) at once."""
    from .spatial import series_stiffness_of

    t = s.t_p + lam @ s.null.T
    dof = s.jac.shape[1]
    return (series_stiffness_of(s.law.stiffness(t), s.k_w) @ s.jj + t @ s.dsym).reshape(-1, dof, dof)  # (M5)


def _values(ks: np.ndarray, eig: np.ndarray | None, kind: str, j: int) -> np.ndarray:
    """The measure ``kind``, ``j`` of every K_s of ``ks`` (``eig``: their eigenvalues, for "eig")."""
    if kind == "diagonal":
        return ks[:, j, j]
    if kind == "trace":
        return np.einsum("kii->k", ks)
    return eig[:, j]


def extremes(s, measures, n_samples: int = 64) -> list[tuple[float, np.ndarray]]:
    """The least or greatest of each measure over the feasible tensions, cheaply: every measure evaluated
    at once at the vertices, their mean and ``n_samples`` convex combinations of the vertices, then
    one SLSQP run from the best of them (the full search, :func:`reachable_stiffness`, runs three).

    Parameters
    ----------
    s : Setting
        A request (:func:`vsu.analysis.joint.distribution.setting`; its LP may be skipped with ``start``:
        the vertices say whether it is feasible).
    measures : sequence of (kind, j, sign)
        ``kind`` in :data:`MEASURES`, ``j`` the entry or eigenvalue, ``sign`` +1 for the least, -1 the
        greatest.

    Returns
    -------
    list of (value, tensions)

    Raises
    ------
    AnalysisError
        No tension set within the limits balances the torque (the polytope has no vertex).
    """
    verts = vertices(s)
    if len(verts) == 0:
        raise AnalysisError(f"no tensions in [{s.t_min:g}, {s.t_max:g}] N balance the torque at this pose")
    lam = _samples(s, verts, n_samples)
    g = np.vstack([s.null, -s.null])
    h = np.concatenate([s.t_min - s.t_p, s.t_p - s.t_max])
    cons = [{"type": "ineq", "fun": lambda x: g @ x - h, "jac": lambda x: g}]
    ks = _sampled_stiffness(s, lam)  # once for every measure, and their eigenvalues once if one needs them
    eig = np.linalg.eigvalsh(ks) if any(m[0] not in ("diagonal", "trace") for m in measures) else None
    out = []
    for kind, j, sign in measures:
        vals = sign * _values(ks, eig, kind, j)
        i = int(np.argmin(vals))
        best_val, best = float(vals[i]), lam[i]
        if s.null.shape[1] > 0:
            f = _measure(s, kind, j)
            res = optimize.minimize(lambda x, f=f, sign=sign: tuple(sign * v for v in f(x)), best, jac=True,
                                    method="SLSQP", constraints=cons, options={"ftol": 1e-10, "maxiter": 100})
            if inside(s, res.x, 1e-6) and sign * f(res.x)[0] < best_val:
                best_val, best = sign * f(res.x)[0], res.x
        out.append((sign * best_val, s.t_p + s.null @ best))
    return out


def _extreme(s, f, sign: float, verts: np.ndarray) -> tuple[float, np.ndarray]:
    """The least (sign +1) or greatest (-1) f over the polytope: the vertices, then SLSQP from the best."""
    g = np.vstack([s.null, -s.null])
    h = np.concatenate([s.t_min - s.t_p, s.t_p - s.t_max])
    cands = [np.zeros(s.null.shape[1]), *verts]
    vals = [sign * f(x)[0] for x in cands]
    order = np.argsort(vals)[:3]
    best_val, best = vals[order[0]], cands[order[0]]
    cons = [{"type": "ineq", "fun": lambda x: g @ x - h, "jac": lambda x: g}]
    for i in order:
        res = optimize.minimize(lambda x: tuple(sign * v for v in f(x)), cands[i], jac=True, method="SLSQP",
                                constraints=cons, options={"ftol": 1e-12, "maxiter": 200})
        if inside(s, res.x, 1e-6) and sign * f(res.x)[0] < best_val:
            best_val, best = sign * f(res.x)[0], res.x
    return sign * best_val, s.t_p + s.null @ best


@dataclass(frozen=True)
class ReachableStiffness:
    """What the module reaches at one pose and torque within the tension limits.

    Attributes
    ----------
    diagonal_min_Nm_per_rad, diagonal_max_Nm_per_rad : tuple of float
        Range of each diagonal entry of K_s [N m/rad].
    eigenvalue_min_Nm_per_rad, eigenvalue_max_Nm_per_rad : tuple of float
        Range of each eigenvalue of K_s, ascending [N m/rad].
    tensions_at_max_min_eigenvalue_N : tuple of float
        The tensions giving the greatest smallest eigenvalue.
    """

    module: str
    pose_rad: tuple[float, ...]
    torque_Nm: tuple[float, ...]
    tension_limits_N: tuple[float, float]
    diagonal_min_Nm_per_rad: tuple[float, ...]
    diagonal_max_Nm_per_rad: tuple[float, ...]
    eigenvalue_min_Nm_per_rad: tuple[float, ...]
    eigenvalue_max_Nm_per_rad: tuple[float, ...]
    tensions_at_max_min_eigenvalue_N: tuple[float, ...]

    def to_dict(self) -> dict:
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.__dict__.items()}


def reachable_stiffness(module: JointModule, pose, torque_Nm, tension_limits_N=None) -> ReachableStiffness:
    """The reachable range of each diagonal entry and eigenvalue of K_s at ``pose`` under ``torque_Nm``.

    Raises AnalysisError with the LP's certificate when no tensions within the limits balance the torque.
    """
    s = setting(module, pose, torque_Nm, tension_limits_N)
    if not s.feas.feasible:
        raise AnalysisError(s.feas.message)
    verts = vertices(s)
    dof = module.dof
    out = {}
    for kind in ("diagonal", "eigenvalue"):
        lo, hi = [], []
        for j in range(dof):
            f = _measure(s, "diagonal" if kind == "diagonal" else "eig", j)
            lo.append(_extreme(s, f, 1.0, verts)[0])
            hi.append(_extreme(s, f, -1.0, verts)[0])
        out[kind] = (tuple(lo), tuple(hi))
    _, t_best = _extreme(s, _measure(s, "eig", 0), -1.0, verts)
    return ReachableStiffness(
        module=module.name, pose_rad=tuple(float(v) for v in s.pose),
        torque_Nm=tuple(float(v) for v in s.tau),
        tension_limits_N=(s.t_min, s.t_max), diagonal_min_Nm_per_rad=out["diagonal"][0],
        diagonal_max_Nm_per_rad=out["diagonal"][1], eigenvalue_min_Nm_per_rad=out["eigenvalue"][0],
        eigenvalue_max_Nm_per_rad=out["eigenvalue"][1],
        tensions_at_max_min_eigenvalue_N=tuple(float(v) for v in t_best))



