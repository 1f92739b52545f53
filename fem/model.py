"""Validated model data for a 2D frame of corotational beams.

A :class:`Model` is immutable: node coordinates, connectivity, per-element section stiffnesses, supports,
a reference load pattern and prescribed displacements. Solvers scale the reference pattern by a load factor.
"""

from __future__ import annotations

from dataclasses import InitVar, dataclass, field

import numpy as np

from .errors import ModelError

__all__ = ["Model", "DOF_NAMES", "dof_index"]

#: DOF names per node, in order
DOF_NAMES = ("u", "v", "rz")
_DOF = {"u": 0, "x": 0, "v": 1, "y": 1, "rz": 2, "r": 2, "theta": 2}


def dof_index(node: int, dof: int | str) -> int:
    """Global DOF index of ``dof`` (0/1/2 or ``"u"``, ``"v"``, ``"rz"``) at ``node``."""
    k = _DOF[dof] if isinstance(dof, str) else int(dof)
    if k not in (0, 1, 2):
        raise ModelError("dof", f"expected 0, 1, 2 or one of {sorted(_DOF)}, got {dof!r}")
    return 3 * int(node) + k


@dataclass(frozen=True, eq=False)
class Model:
    """A planar frame of beams.

    Parameters
    ----------
    nodes : array_like, shape (n, 2)
        Node coordinates [m].
    elements : array_like of int, shape (m, 2)
        Node indices of each element.
    EA : array_like, shape (m,) or scalar
        Axial stiffness of each element [N], > 0.
    EI : array_like, shape (m,) or scalar
        Bending stiffness of each element [N m^2], > 0.
    supports : array_like of bool, shape (n, 3), optional
        ``True`` where a DOF (u, v, rz) is prescribed. Default: none.
    loads : array_like, shape (n, 3), optional
        Reference nodal forces and moments (Fx [N], Fy [N], Mz [N m]), scaled by the load factor.
    prescribed : array_like, shape (n, 3), optional
        Reference values of the prescribed DOFs [m, m, rad], scaled by the load factor (zero by default:
        plain supports). Entries at free DOFs must be zero.
    check : bool
        False skips the checks (the arrays are still converted and copied): for models valid by
        construction (:func:`vsu.design.mesh.build_mesh`'s). Default True.
    """

    nodes: np.ndarray
    elements: np.ndarray
    EA: np.ndarray
    EI: np.ndarray
    supports: np.ndarray = field(default=None)
    loads: np.ndarray = field(default=None)
    prescribed: np.ndarray = field(default=None)
    check: InitVar[bool] = True

    def __post_init__(self, check: bool = True):
        arrays = self._validated() if check else self._converted()
        # the arrays are this model's own copies: made read-only
        for name in ("nodes", "elements", "EA", "EI", "supports", "loads", "prescribed"):
            v = arrays[name]
            v.flags.writeable = False
            object.__setattr__(self, name, v)

    def _converted(self) -> dict:
        """The arrays as :meth:`_validated` makes them, unchecked."""
        nodes = np.array(self.nodes, dtype=float)
        n, m = nodes.shape[0], np.shape(self.elements)[0]
        out = {"nodes": nodes, "elements": np.asarray(self.elements).astype(np.int64)}
        for name in ("EA", "EI"):
            v = np.array(getattr(self, name), dtype=float)
            out[name] = np.full(m, float(v)) if v.ndim == 0 else v
        sup = self.supports
        out["supports"] = np.zeros((n, 3), bool) if sup is None else np.array(sup, dtype=bool)
        for name in ("loads", "prescribed"):
            v = getattr(self, name)
            out[name] = np.zeros((n, 3)) if v is None else np.array(v, dtype=float)
        return out

    def _validated(self) -> dict:
        """This model's arrays, converted and checked."""
        # the checks are aggregated (a model is built for every solve); the details only when one fails
        nodes = np.array(self.nodes, dtype=float)
        if nodes.ndim != 2 or nodes.shape[1] != 2 or nodes.shape[0] < 2:
            raise ModelError("nodes", f"expected an (n, 2) array of coordinates [m] with n >= 2, got shape "
                             f"{nodes.shape}")
        if not np.isfinite(nodes).all():
            bad = np.argwhere(~np.isfinite(nodes))[0]
            raise ModelError("nodes", f"coordinates must be finite [m]; node {bad[0]} has "
                             f"{nodes[bad[0]].tolist()}")
        n = nodes.shape[0]
        try:
            elements = np.asarray(self.elements)
            if elements.size and not np.issubdtype(elements.dtype, np.integer):
                if not np.all(np.equal(np.mod(elements, 1), 0)):
                    raise TypeError
            elements = elements.astype(np.int64)  # a copy
        except (TypeError, ValueError):
            raise ModelError("elements", "expected integer node indices") from None
        if elements.ndim != 2 or elements.shape[1] != 2 or elements.shape[0] < 1:
            raise ModelError("elements", f"expected an (m, 2) array of node indices, got shape "
                             f"{elements.shape}")
        lo, hi = elements.min(), elements.max()
        if lo < 0 or hi >= n:
            raise ModelError("elements", f"node indices must lie in [0, {n - 1}], got range [{lo}, {hi}]")
        a, b = elements[:, 0], elements[:, 1]
        if (a == b).any():
            e = int(np.flatnonzero(a == b)[0])
            raise ModelError("elements", f"element {e} connects node {elements[e, 0]} to itself")
        dx = nodes[b] - nodes[a]
        length = np.hypot(dx[:, 0], dx[:, 1])
        scale = max(float((nodes.max(axis=0) - nodes.min(axis=0)).max()), np.finfo(float).tiny)
        if length.min() <= 1e-12 * scale:
            e = int(np.flatnonzero(length <= 1e-12 * scale)[0])
            raise ModelError("elements", f"element {e} has zero length (nodes {elements[e].tolist()} "
                             "coincide)")
        m = elements.shape[0]
        arrays = {}
        for name, unit in (("EA", "N"), ("EI", "N m^2")):
            v = np.array(getattr(self, name), dtype=float)
            if v.ndim == 0:
                v = np.full(m, float(v))
            if v.shape != (m,):
                raise ModelError(name, f"expected a scalar or shape ({m},) [{unit}], got shape {v.shape}")
            if not ((v > 0).all() and (v < np.inf).all()):
                e = int(np.flatnonzero(~np.isfinite(v) | (v <= 0))[0])
                raise ModelError(name, f"must be finite and > 0 [{unit}]; element {e} has {v[e]!r}")
            arrays[name] = v
        if self.supports is None:
            supports = np.zeros((n, 3), bool)
        else:
            supports = np.array(self.supports, dtype=bool)
        if supports.shape != (n, 3):
            raise ModelError("supports", f"expected an (n, 3) boolean array with n = {n}, got shape "
                             f"{supports.shape}")
        out = {}
        for name, unit in (("loads", "N, N, N m"), ("prescribed", "m, m, rad")):
            v = getattr(self, name)
            arr = np.zeros((n, 3)) if v is None else np.array(v, dtype=float)
            if arr.shape != (n, 3):
                raise ModelError(name, f"expected an (n, 3) array [{unit}] with n = {n}, got shape "
                                 f"{arr.shape}")
            if v is not None and not np.isfinite(arr).all():
                raise ModelError(name, f"values must be finite [{unit}]")
            out[name] = arr
        if self.prescribed is not None and out["prescribed"][~supports].any():
            raise ModelError("prescribed", "non-zero prescribed value at a DOF that is not supported")
        if not supports.any():
            raise ModelError("supports", "the model has no supports: it is a mechanism (rigid-body motion)")
        return {"nodes": nodes, "elements": elements, **arrays, "supports": supports, **out}

    @property
    def n_nodes(self) -> int:
        return self.nodes.shape[0]

    @property
    def n_elements(self) -> int:
        return self.elements.shape[0]

    @property
    def n_dofs(self) -> int:
        return 3 * self.nodes.shape[0]

    def replace(self, **changes) -> Model:
        """A copy with some fields changed (validated again)."""
        names = ("nodes", "elements", "EA", "EI", "supports", "loads", "prescribed")
        kw = {k: getattr(self, k) for k in names}
        kw.update(changes)
        return Model(**kw)
