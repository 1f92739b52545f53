"""Assembly straight into symmetric band storage, compiled.

The DOFs are numbered once per topology (:mod:`fem.numbering`, reverse Cuthill-McKee). Assembly is one
compiled loop over the elements that evaluates each element
(:func:`fem.elements.corotational_beam.element_force`) and adds it into the global force vector and the
band, through scatter slots computed once: linear in the number of elements, no dense global matrix.

The compiled functions here take the assembler's arrays as one :class:`FrameArrays` (a typed named tuple,
:attr:`Assembler.arrays`), so that the Newton loop (:mod:`fem.solvers.newton`) calls them from compiled
code as well.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ._jit import jit
from .banded import band_solve_inplace
from .elements import corotational_beam as beam
from .model import Model
from .numbering import numbering

__all__ = ["Assembler", "FrameArrays", "COROTATIONAL_MIN_ROTATION"]

#: below this chord rotation increment [rad] increments are applied additively (see corotational_increment)
COROTATIONAL_MIN_ROTATION = 1e-4


# ---------------------------------------------------------------------------------------------- kernels
class FrameArrays(NamedTuple):
    """The arrays of one model the compiled kernels read (numba types a named tuple field by field; read
    by name, never by position)."""

    #: (m, 6) int: global DOFs of each element
    elem_dofs: np.ndarray
    #: (m, 21) int: slot in the flattened row-wise band of each upper element-matrix entry, -1 if supported
    band_slots: np.ndarray
    #: (n_eq,) int: global DOF of each equation
    dof_of_eq: np.ndarray
    #: (m,) initial chord lengths [m]
    l0: np.ndarray
    #: (m,) axial and bending stiffness [N], [N m^2]
    EA: np.ndarray
    EI: np.ndarray
    #: (m, 2) int: the element's nodes
    conn: np.ndarray
    #: (2, n) int: chord-fit equation of each node per translation direction, -1 if supported
    chord_eq: np.ndarray
    #: the chord-fit Laplacians' band Cholesky factors, x and y
    chord_U0: np.ndarray
    chord_U1: np.ndarray
    #: (m,) chord-fit weights EA / l0
    chord_w: np.ndarray
    #: 1 when the chord fit is usable (an int: a bool field sends numba's dispatcher a slower way)
    chord_ok: int
    #: (m, 2) initial chord vectors [m]
    dx0: np.ndarray


@jit
def _add(flat, slot, v):
    if slot >= 0:
        flat[slot] += v


@jit
def assemble_into(arrays, x, ul, thl, tangent, direction, F, bt, q, kdir):
    """Internal forces ``F`` (n_dofs,), local forces ``q`` (m, 3) and, with ``tangent``, the row-wise upper
    band ``bt`` (n_eq, bw + 1) of the tangent of the element state, written into the given arrays; with a
    non-empty ``direction`` also ``kdir = K_t @ direction`` (n_dofs,)."""
    elem_dofs, slots, l0, ea, ei = arrays.elem_dofs, arrays.band_slots, arrays.l0, arrays.EA, arrays.EI
    m = l0.shape[0]
    F[:] = 0.0
    flat = bt.reshape(-1)
    with_dir = tangent and direction.shape[0] > 0
    if tangent:
        flat[:] = 0.0
    if with_dir:
        kdir[:] = 0.0
    f = np.empty(6)
    kc = np.empty(6)
    k = np.empty((6, 6))
    for e in range(m):
        q[e, 0], q[e, 1], q[e, 2] = beam.element_force(l0[e], ea[e], ei[e], x[e, 0], x[e, 1], ul[e],
                                                       thl[e, 0], thl[e, 1], f, kc, tangent)
        # (indices read straight from the 2D tables: a row view per element costs a reference count)
        for a in range(6):
            F[elem_dofs[e, a]] += f[a]
        if tangent:
            # the 21 upper entries, row by row (see beam.element_force for the pattern)
            p00, p01, p11, t0, t1, kb = kc[0], kc[1], kc[2], kc[3], kc[4], kc[5]
            _add(flat, slots[e, 0], p00)
            _add(flat, slots[e, 1], p01)
            _add(flat, slots[e, 2], t0)
            _add(flat, slots[e, 3], -p00)
            _add(flat, slots[e, 4], -p01)
            _add(flat, slots[e, 5], t0)
            _add(flat, slots[e, 6], p11)
            _add(flat, slots[e, 7], t1)
            _add(flat, slots[e, 8], -p01)
            _add(flat, slots[e, 9], -p11)
            _add(flat, slots[e, 10], t1)
            _add(flat, slots[e, 11], kb * 4.0)
            _add(flat, slots[e, 12], -t0)
            _add(flat, slots[e, 13], -t1)
            _add(flat, slots[e, 14], kb * 2.0)
            _add(flat, slots[e, 15], p00)
            _add(flat, slots[e, 16], p01)
            _add(flat, slots[e, 17], -t0)
            _add(flat, slots[e, 18], p11)
            _add(flat, slots[e, 19], -t1)
            _add(flat, slots[e, 20], kb * 4.0)
            if with_dir:
                beam.expand_tangent(kc, k)
                for a in range(6):
                    s = 0.0
                    for b in range(6):
                        s += k[a, b] * direction[elem_dofs[e, b]]
                    kdir[elem_dofs[e, a]] += s


@jit
def assemble(arrays, x, ul, thl, n_dofs, n_eq, bw, direction):
    """:func:`assemble_into` with the tangent into new arrays: returns ``(F_int (n_dofs,), bt (n_eq, bw + 1),
    q (m, 3), K_dir (n_dofs,) or empty)`` (the tangent flag the literal True, as in the Newton loop: one
    compiled specialisation of the assembly and the element)."""
    m = ul.shape[0]
    F = np.empty(n_dofs)
    q = np.empty((m, 3))
    bt = np.empty((n_eq, bw + 1))
    kdir = np.empty(n_dofs if direction.shape[0] > 0 else 0)
    assemble_into(arrays, x, ul, thl, True, direction, F, bt, q, kdir)
    return F, bt, q, kdir


@jit
def advance_inplace(arrays, x, ul, psi, thl, du):
    """Carry the element state forward by the global displacement increment ``du`` (3 n,), in place."""
    elem_dofs = arrays.elem_dofs
    for e in range(ul.shape[0]):
        g0, g1, g2, g3, g4, g5 = (elem_dofs[e, 0], elem_dofs[e, 1], elem_dofs[e, 2], elem_dofs[e, 3],
                                  elem_dofs[e, 4], elem_dofs[e, 5])
        x[e, 0], x[e, 1], ul[e], psi[e], thl[e, 0], thl[e, 1] = beam.element_update(
            x[e, 0], x[e, 1], ul[e], psi[e], thl[e, 0], thl[e, 1],
            du[g3] - du[g0], du[g4] - du[g1], du[g2], du[g5])


@jit
def advance(arrays, x, ul, psi, thl, du):
    """Element state after the global displacement increment ``du`` (shape (3 n,)), as new arrays."""
    xn, uln, psin, thln = x.copy(), ul.copy(), psi.copy(), thl.copy()
    advance_inplace(arrays, xn, uln, psin, thln, du)
    return xn, uln, psin, thln


@jit
def chord_fit(arrays, x, dl, dpsi, base):
    """Node translations that move each chord ``x_e`` to its target: stretched by ``dl_e`` and turned by
    ``dpsi_e``; the weighted least-squares fit over the free translations (exact for trees and chains),
    with rotations and supported translations taken from ``base`` (3 n,). Returns the increment (3 n,)."""
    conn, w, chord_eq, U0, U1 = arrays.conn, arrays.chord_w, arrays.chord_eq, arrays.chord_U0, arrays.chord_U1
    m = dl.shape[0]
    out = base.copy()
    tx = np.empty(m)
    ty = np.empty(m)
    for e in range(m):
        l_n = beam.chord_length(x[e, 0], x[e, 1])
        scale = (l_n + dl[e]) / l_n
        cp, sp = math.cos(dpsi[e]), math.sin(dpsi[e])
        tx[e] = scale * (cp * x[e, 0] - sp * x[e, 1]) - x[e, 0]
        ty[e] = scale * (sp * x[e, 0] + cp * x[e, 1]) - x[e, 1]
    for k in range(2):
        U = U0 if k == 0 else U1
        t = tx if k == 0 else ty
        rhs = np.zeros(U.shape[0])
        # normal equations of min sum_e w_e (dx_j - dx_i - t_e)^2 over the free nodes
        for e in range(m):
            i, j = conn[e, 0], conn[e, 1]
            a, b = chord_eq[k, i], chord_eq[k, j]
            if a >= 0:
                rhs[a] -= w[e] * t[e]
                if b < 0:  # prescribed increment of a supported node
                    rhs[a] += w[e] * base[3 * j + k]
            if b >= 0:
                rhs[b] += w[e] * t[e]
                if a < 0:
                    rhs[b] += w[e] * base[3 * i + k]
        band_solve_inplace(U, rhs)
        for node in range(chord_eq.shape[1]):
            a = chord_eq[k, node]
            if a >= 0:
                out[3 * node + k] = rhs[a]
    return out


@jit
def corotational(arrays, x, d, min_rotation):
    """The corotational form of a linearised increment ``d`` (:meth:`Assembler.corotational_increment`)."""
    if not arrays.chord_ok:
        return d.copy()
    elem_dofs = arrays.elem_dofs
    m = x.shape[0]
    dl = np.empty(m)
    dpsi = np.empty(m)
    big = 0.0
    for e in range(m):
        d0 = d[elem_dofs[e, 3]] - d[elem_dofs[e, 0]]
        d1 = d[elem_dofs[e, 4]] - d[elem_dofs[e, 1]]
        l_n = beam.chord_length(x[e, 0], x[e, 1])
        c, s = x[e, 0] / l_n, x[e, 1] / l_n
        dl[e] = c * d0 + s * d1
        dpsi[e] = (c * d1 - s * d0) / l_n
        big = max(big, abs(dpsi[e]))
    if big < min_rotation:
        return d.copy()
    return chord_fit(arrays, x, dl, dpsi, d)


@dataclass(frozen=True, eq=False)
class Assembler:
    """Numbering and the compiled kernels' arrays for one model.

    Attributes
    ----------
    model : Model
    free : ndarray of bool, shape (3 n,)
        Free (unsupported) global DOFs.
    eq : ndarray of int, shape (3 n,)
        Equation number of each free DOF in the banded system, -1 for supported DOFs.
    n_eq : int
        Number of equations (free DOFs).
    bandwidth : int
        Upper half-bandwidth of the tangent in equation numbering.
    elem_dofs : ndarray of int, shape (m, 6)
        Global DOF indices of each element.
    dof_of_eq : ndarray of int, shape (n_eq,)
        Global DOF of each equation.
    dx0, l0 : ndarray, shapes (m, 2), (m,)
        Initial chord vectors and lengths [m].
    arrays : FrameArrays
        What the compiled kernels take.
    """

    model: Model
    free: np.ndarray
    eq: np.ndarray
    n_eq: int
    bandwidth: int
    elem_dofs: np.ndarray
    dof_of_eq: np.ndarray
    dx0: np.ndarray
    l0: np.ndarray
    arrays: FrameArrays

    @classmethod
    def from_model(cls, model: Model) -> Assembler:
        """Number the model's free DOFs (RCM node order), build the chord-fit Laplacians."""
        # writable copies: numba's dispatcher takes read-only arrays (the model's) by a slower path
        conn, supports = np.array(model.elements), np.array(model.supports)
        ea, ei = np.array(model.EA), np.array(model.EI)
        topo = numbering(conn, supports)
        nodes = model.nodes
        dx0 = nodes[conn[:, 1]] - nodes[conn[:, 0]]
        l0 = np.hypot(dx0[:, 0], dx0[:, 1])
        w = ea / l0  # axial stiffness: a closure error goes where the frame is most compliant
        U0, U1, ok = topo.laplacians(w)
        elem_dofs, dof_of_eq = topo.elem_dofs.copy(), topo.dof_of_eq.copy()
        # (an int, not a bool, for the flag: a bool in a tuple also sends the dispatcher the slow way)
        arrays = FrameArrays(elem_dofs, topo.slots.copy(), dof_of_eq, l0, ea, ei, conn, topo.chord_eq.copy(),
                             U0, U1, w, int(ok), dx0)
        return cls(model, topo.eq >= 0, topo.eq, topo.n_eq, topo.bw, elem_dofs, dof_of_eq, dx0, l0, arrays)

    @property
    def has_chord_fit(self) -> bool:
        """Whether increments can be made corotational (every part of the frame supported in x and y)."""
        return bool(self.arrays.chord_ok)

    # ------------------------------------------------------------------ element state
    def initial_state(self):
        """Element state ``(x, u_l, psi, theta_l)`` of the undeformed model."""
        return beam.initial_state(self.dx0)

    def advance(self, es, du: np.ndarray):
        """Element state after the global displacement increment ``du`` (shape (3 n,))."""
        return advance(self.arrays, *es, np.ascontiguousarray(du, dtype=float))

    def corotational_increment(self, es, d: np.ndarray) -> np.ndarray:
        """Turn a linearised displacement increment into one that rotates the chords instead of
        stretching them.

        A Newton correction or tangent predictor is linear in the displacements: an element that turns by
        ``dpsi`` is lengthened by about ``l dpsi^2 / 2``, which a stiff axial term turns into a large spurious
        force and costs extra iterations. Here each chord is first moved as the linearisation means it: its
        stretch changes by ``r . d`` and it turns by ``dpsi = z . d / l`` exactly; the node translations are
        then the weighted least-squares fit to those chords (exact for trees and chains; closed loops
        spread their small closure error over the loop by axial stiffness). Rotational and supported DOFs
        keep their values. To first order the result equals ``d``, so Newton's convergence is kept. Once
        every chord turns by less than :data:`COROTATIONAL_MIN_ROTATION` the increment is returned as it is:
        the spurious stretch is then negligible and the additive update keeps full precision near
        convergence (the least-squares fit itself carries round-off).

        Parameters
        ----------
        es : tuple
            Element state before the increment.
        d : ndarray, shape (3 n,)
            Linearised increment.

        Returns
        -------
        ndarray, shape (3 n,)
        """
        return corotational(self.arrays, es[0], np.ascontiguousarray(d, dtype=float),
                            COROTATIONAL_MIN_ROTATION)

    def evaluate(self, es, tangent: bool = True, direction: np.ndarray | None = None):
        """Internal forces (and tangent) of the element state ``es``.

        Parameters
        ----------
        es : tuple of ndarray
            Element state ``(x (m, 2), u_l (m,), psi (m,), theta_l (m, 2))`` (from :meth:`advance`); it
            carries everything the kernel needs, so the global displacements are not passed.
        tangent : bool
            Also return the banded tangent (one compiled kernel assembles it either way).
        direction : ndarray, shape (3 n,), optional
            With ``tangent``: also return the product ``K_t @ direction`` (all DOFs), e.g. the coupling of
            prescribed displacements into the free equations.

        Returns
        -------
        F_int : ndarray, shape (3 n,)
            Global internal force vector (reactions included at supported DOFs).
        band : ndarray, shape (bandwidth + 1, n_eq) or None
            Upper band of the tangent on the free DOFs (``scipy.linalg.cholesky_banded`` layout).
        q : ndarray, shape (m, 3)
            Local element forces (N, M1, M2).
        K_dir : ndarray, shape (3 n,)
            Only when ``direction`` is given: ``K_t @ direction``.
        """
        x, ul, _, thl = es
        dirv = _EMPTY if direction is None else np.ascontiguousarray(direction, dtype=float)
        dirv = dirv if tangent else _EMPTY  # (the tangent is assembled either way; returned when asked)
        F, bt, q, kdir = assemble(self.arrays, x, ul, thl, self.model.n_dofs, self.n_eq, self.bandwidth, dirv)
        band = bt.T if tangent else None
        if direction is not None and tangent:
            return F, band, q, kdir
        return F, band, q

    def to_eq(self, v: np.ndarray) -> np.ndarray:
        """Restrict a global vector (3 n,) to the equations, in equation order."""
        return v[self.dof_of_eq]

    def from_eq(self, x: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Scatter an equation-ordered vector back to a global vector (zeros at supported DOFs)."""
        if out is None:
            out = np.zeros(self.model.n_dofs)
        out[self.dof_of_eq] = x
        return out


_EMPTY = np.zeros(0)
