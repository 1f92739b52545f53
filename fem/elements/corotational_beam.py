"""2D corotational Euler-Bernoulli beam element (3 DOF per node: u, v, rotation).

Compiled kernels (numba, :mod:`fem._jit`): every public function takes arrays over ``m`` elements and returns
arrays over ``m`` elements; the per-element physics is written once, in :func:`element_update` and
:func:`element_force`, which the assembly (:mod:`fem.assembly`) calls inside its own compiled loop.

Crisfield 1991 (vol. 1, sec. 7.3) and Battini 2002: a frame that follows the chord removes the rigid-body
motion; the element state ``(x, u_l, psi, theta_l)`` (chord vector, stretch, chord rotation, end rotations
relative to the chord) is carried forward by increments, with a linear local law (small strain, large
rotation) and the consistent tangent of Crisfield's eq. 7.30 evaluated entry by entry. The formulation, the
round-off argument and the tangent's expansion: docs/notes/corotational-beam.md.

Element DOF order: ``(u1, v1, theta1, u2, v2, theta2)``.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import inline, jit

__all__ = [
    "chord_length",
    "element_update",
    "element_force",
    "expand_tangent",
    "initial_geometry",
    "initial_state",
    "update_state",
    "local_forces",
    "internal_force",
    "internal_force_and_tangent",
]

@inline
def chord_length(x0, x1):
    """``sqrt(x0^2 + x1^2)``: a chord's length (``math.hypot`` also guards against overflow and underflow,
    which the lengths of a frame never come near, at twice the cost of the whole element update)."""
    return math.sqrt(x0 * x0 + x1 * x1)


@jit
def element_update(xp0, xp1, ulp, psip, t1p, t2p, d0, d1, dth1, dth2):
    """One element's state after an increment: chord ``(xp0, xp1)``, stretch, chord rotation and local end
    rotations before it; ``(d0, d1)`` the increment of ``u_2 - u_1`` and ``dth1, dth2`` of the nodal
    rotations. Returns ``(x0, x1, u_l, psi, theta_1l, theta_2l)``."""
    x0 = xp0 + d0
    x1 = xp1 + d1
    l_prev = chord_length(xp0, xp1)
    l_n = chord_length(x0, x1)
    # l^2 - l_prev^2 = 2 x_prev . d + d . d  (no cancellation of nearly equal lengths)
    dl2 = 2.0 * (xp0 * d0 + xp1 * d1) + d0 * d0 + d1 * d1
    ul = ulp + dl2 / (l_n + l_prev)
    # x_prev x x = x_prev x d: the rotation increment is computed from d alone, so its round-off is
    # eps |d| / l rather than eps (no cancellation of two products of size l^2)
    cross = xp0 * d1 - xp1 * d0
    dot = l_prev * l_prev + xp0 * d0 + xp1 * d1
    dpsi = math.atan2(cross, dot)
    return x0, x1, ul, psip + dpsi, t1p + (dth1 - dpsi), t2p + (dth2 - dpsi)


@jit
def element_force(l0, ea, ei, x0, x1, ul, t1, t2, f, kc, tangent):
    """One element's internal force ``f`` (6,) and, with ``tangent``, its consistent tangent in compact form
    ``kc`` (6,) (see :func:`expand_tangent`), both written in place; returns the local forces
    ``(N, M1, M2)``.

    With ``rho = (-c, -s)`` and ``gamma = (-s, c) / l_n`` the translational parts of ``r`` and ``g`` at node 1
    (their negatives at node 2, zero at the rotations), the tangent of the module docstring is

        K_t = [[ P,   T, -P,   T ],      P = EA/l0 rho rho^T + (12 EI/l0 + N l_n) gamma gamma^T
               [ T^T, 4,  -T^T, 2 ] kb            - (M1 + M2)/l_n (rho gamma^T + gamma rho^T),
               [-P,  -T,  P,  -T ],      T = 6 EI/l0 gamma,  kb = EI/l0
               [ T^T, 2,  -T^T, 4 ]]

    (rows and columns grouped as (u1, v1), theta1, (u2, v2), theta2), evaluated in the same order of
    operations as the entry-by-entry expansion, and ``kc = (P00, P01, P11, T0, T1, kb)``."""
    l_n = chord_length(x0, x1)
    c = x0 / l_n
    s = x1 / l_n
    kb = ei / l0
    n_ax = ea / l0 * ul
    m1 = (4.0 * t1 + 2.0 * t2) * kb
    m2 = (2.0 * t1 + 4.0 * t2) * kb
    g0 = -(s / l_n)
    g1 = c / l_n
    msum = m1 + m2
    # f_int = B^T q = r N + g (M1 + M2) + e3 M1 + e6 M2
    fa = -c * n_ax + g0 * msum
    fb = -s * n_ax + g1 * msum
    f[0] = fa
    f[1] = fb
    f[2] = m1
    f[3] = c * n_ax + (s / l_n) * msum
    f[4] = s * n_ax + -g1 * msum
    f[5] = m2
    if tangent:
        eal = ea / l0
        gg = 12.0 * kb + n_ax * l_n
        mm = msum / l_n
        r0, r1 = -c, -s
        p00 = eal * (r0 * r0)
        p00 += gg * (g0 * g0)
        p00 -= mm * (r0 * g0 + g0 * r0)
        p01 = eal * (r0 * r1)
        p01 += gg * (g0 * g1)
        p01 -= mm * (r0 * g1 + g0 * r1)
        p11 = eal * (r1 * r1)
        p11 += gg * (g1 * g1)
        p11 -= mm * (r1 * g1 + g1 * r1)
        kc[0] = p00
        kc[1] = p01
        kc[2] = p11
        kc[3] = kb * (6.0 * g0)
        kc[4] = kb * (6.0 * g1)
        kc[5] = kb
    return n_ax, m1, m2


@jit
def expand_tangent(kc, k):
    """The full (6, 6) tangent ``k`` from the compact form ``kc`` of :func:`element_force`."""
    p00, p01, p11, t0, t1, kb = kc[0], kc[1], kc[2], kc[3], kc[4], kc[5]
    p = ((p00, p01), (p01, p11))
    t = (t0, t1)
    for i in range(2):
        for j in range(2):
            k[i, j] = p[i][j]
            k[3 + i, 3 + j] = p[i][j]
            k[i, 3 + j] = -p[i][j]
            k[3 + i, j] = -p[i][j]
        k[i, 2] = t[i]
        k[i, 5] = t[i]
        k[3 + i, 2] = -t[i]
        k[3 + i, 5] = -t[i]
        k[2, i] = t[i]
        k[5, i] = t[i]
        k[2, 3 + i] = -t[i]
        k[5, 3 + i] = -t[i]
    k[2, 2] = kb * 4.0
    k[5, 5] = kb * 4.0
    k[2, 5] = kb * 2.0
    k[5, 2] = kb * 2.0


@jit
def initial_geometry(x_e):
    """Chord vector and length of undeformed elements.

    Parameters
    ----------
    x_e : ndarray, shape (m, 2, 2)
        Node coordinates of each element, ``x_e[:, a]`` is node ``a`` (0 or 1) [m].

    Returns
    -------
    dx0 : ndarray, shape (m, 2)
        Initial chord vectors [m].
    l0 : ndarray, shape (m,)
        Initial lengths [m].
    """
    m = x_e.shape[0]
    dx0 = np.empty((m, 2))
    l0 = np.empty(m)
    for e in range(m):
        dx0[e, 0] = x_e[e, 1, 0] - x_e[e, 0, 0]
        dx0[e, 1] = x_e[e, 1, 1] - x_e[e, 0, 1]
        l0[e] = math.hypot(dx0[e, 0], dx0[e, 1])
    return dx0, l0


@jit
def initial_state(dx0):
    """Element state of the undeformed elements: ``(x, u_l, psi, theta_l) = (dx0, 0, 0, 0)``.

    Parameters
    ----------
    dx0 : ndarray, shape (m, 2)
        Initial chord vectors [m].

    Returns
    -------
    tuple of ndarray, shapes (m, 2), (m,), (m,), (m, 2)
    """
    m = dx0.shape[0]
    x = np.empty((m, 2))
    for e in range(m):
        x[e, 0] = dx0[e, 0]
        x[e, 1] = dx0[e, 1]
    return x, np.zeros(m), np.zeros(m), np.zeros((m, 2))


@jit
def update_state(x_prev, ul_prev, psi_prev, thl_prev, d, dth):
    """Carry the element state forward by an increment of the relative end displacement.

    Parameters
    ----------
    x_prev : ndarray, shape (m, 2)
        Current chord vector before the increment [m].
    ul_prev : ndarray, shape (m,)
        Stretch ``l - l_0`` before the increment [m].
    psi_prev : ndarray, shape (m,)
        Chord rotation from the initial direction before the increment [rad].
    thl_prev : ndarray, shape (m, 2)
        End rotations relative to the chord before the increment [rad].
    d : ndarray, shape (m, 2)
        Increment of ``u_2 - u_1`` [m].
    dth : ndarray, shape (m, 2)
        Increments of the nodal rotations at the two ends [rad].

    Returns
    -------
    x : ndarray, shape (m, 2)
        Chord vector [m].
    u_l : ndarray, shape (m,)
        Stretch [m].
    psi : ndarray, shape (m,)
        Chord rotation [rad], unwrapped: the increment's angle lies in (-pi, pi], so an element may turn by
        less than pi per increment and any amount in total.
    theta_l : ndarray, shape (m, 2)
        End rotations relative to the chord [rad].
    """
    m = ul_prev.shape[0]
    x = np.empty((m, 2))
    ul = np.empty(m)
    psi = np.empty(m)
    thl = np.empty((m, 2))
    for e in range(m):
        x[e, 0], x[e, 1], ul[e], psi[e], thl[e, 0], thl[e, 1] = element_update(
            x_prev[e, 0], x_prev[e, 1], ul_prev[e], psi_prev[e], thl_prev[e, 0], thl_prev[e, 1],
            d[e, 0], d[e, 1], dth[e, 0], dth[e, 1])
    return x, ul, psi, thl


@jit
def local_forces(l0, ea, ei, u_l, theta_l):
    """Local element forces ``q = (N, M1, M2)``.

    Parameters
    ----------
    l0 : ndarray, shape (m,)
        Initial lengths [m].
    ea, ei : ndarray, shape (m,)
        Axial stiffness EA [N] and bending stiffness EI [N m^2].
    u_l : ndarray, shape (m,)
        Stretch [m].
    theta_l : ndarray, shape (m, 2)
        End rotations relative to the chord [rad].

    Returns
    -------
    ndarray, shape (m, 3)
        Axial force N [N] (tension positive) and end moments M1, M2 [N m] acting on the element's nodes
        (counter-clockwise positive).
    """
    m = l0.shape[0]
    q = np.empty((m, 3))
    f = np.empty(6)
    kc = np.empty(6)
    for e in range(m):
        # the chord only enters f (not q): any non-zero chord will do
        q[e, 0], q[e, 1], q[e, 2] = element_force(l0[e], ea[e], ei[e], 1.0, 0.0, u_l[e], theta_l[e, 0],
                                                  theta_l[e, 1], f, kc, False)
    return q


@jit
def _forces(l0, ea, ei, x, u_l, theta_l, tangent):
    m = l0.shape[0]
    f = np.empty((m, 6))
    q = np.empty((m, 3))
    k = np.empty((m if tangent else 0, 6, 6))
    kc = np.empty(6)
    for e in range(m):
        # (the literal flags, as the assembly and local_forces pass: no specialisation of its own)
        if tangent:
            q[e, 0], q[e, 1], q[e, 2] = element_force(l0[e], ea[e], ei[e], x[e, 0], x[e, 1], u_l[e],
                                                      theta_l[e, 0], theta_l[e, 1], f[e], kc, True)
            expand_tangent(kc, k[e])
        else:
            q[e, 0], q[e, 1], q[e, 2] = element_force(l0[e], ea[e], ei[e], x[e, 0], x[e, 1], u_l[e],
                                                      theta_l[e, 0], theta_l[e, 1], f[e], kc, False)
    return f, k, q


def internal_force(l0, ea, ei, x, u_l, psi, theta_l):
    """Global internal force vector of each element.

    Parameters
    ----------
    l0 : ndarray, shape (m,)
        Initial lengths [m].
    ea, ei : ndarray, shape (m,)
        EA [N] and EI [N m^2].
    x, u_l, psi, theta_l : ndarray, shapes (m, 2), (m,), (m,), (m, 2)
        Element state from :func:`update_state` (``psi`` is not needed for the forces).

    Returns
    -------
    f_int : ndarray, shape (m, 6)
        Internal nodal forces in global axes [N, N, N m, N, N, N m].
    q : ndarray, shape (m, 3)
        Local forces (N, M1, M2) [N, N m, N m].
    """
    f, _, q = _forces(*_kernel_arrays(l0, ea, ei, x, u_l, theta_l), False)
    return f, q


def internal_force_and_tangent(l0, ea, ei, x, u_l, psi, theta_l):
    """Internal force and consistent tangent stiffness of each element (full symmetric matrices).

    Parameters are those of :func:`internal_force`.

    Returns
    -------
    f_int : ndarray, shape (m, 6)
        Internal nodal forces [N, N, N m, ...].
    k_t : ndarray, shape (m, 6, 6)
        Symmetric tangent stiffness [N/m, N, N m/rad blocks].
    q : ndarray, shape (m, 3)
        Local forces (N, M1, M2).
    """
    return _forces(*_kernel_arrays(l0, ea, ei, x, u_l, theta_l), True)


def _kernel_arrays(*arrays):
    """Writable C-ordered float arrays (copies where needed: numba compiles a read-only or Fortran-ordered
    array apart, once more)."""
    return tuple(np.require(a, dtype=float, requirements=("C", "W")) for a in arrays)
