"""The flexure as a frame for the fem solver: beams along the side centre lines, rigid corners.

Two models of the same design, ``"quarter"`` (side AB and the two symmetry axes) and ``"full"`` (the four
sides); the rigid corner offsets, the sections and the load factor (the wire tension t in N):
``docs/notes/modules.md``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fem.model import Model, dof_index

from ...errors import DesignError, InputError
from ...units import from_si
from ..model import Design
from ..topology import Contact, TopologyMesh
from .contact import Clearance
from .geometry import full_rhombus
from .offsets import CornerOffsets, corner_offsets

__all__ = ["FlexureMesh", "build_mesh", "side_stations", "bisect_stations", "check_elements_per_side",
           "check_model", "DEFAULT_ELEMENTS_PER_SIDE", "MAX_ELEMENTS_PER_SIDE", "MIN_SLENDERNESS",
           "MAX_SLENDERNESS", "MODELS", "LINK_FACTOR", "MIN_FLEXIBLE_FRACTION"]

#: default elements per side: k_v at 900 N within 0.1 % of the mesh-converged value for the reference
#: design (0.07 % measured against 256 elements; tests/test_characterise.py checks it)
DEFAULT_ELEMENTS_PER_SIDE = 64
#: the two models of a design: one side with two symmetry planes, or all four sides
MODELS = ("quarter", "full")
#: smallest side length / thickness for which the sides are analysed as Euler-Bernoulli beams: at 10,
#: shear would add about 3 % to the bending compliance of a guided side (2 (1 + nu) h^2 / (k L^2) with
#: k = 5/6); at the flexures of interest (L / h ~ 150) it is 1e-4
MIN_SLENDERNESS = 10.0
#: largest side length / thickness (of the thinnest section): a 56 mm side of 5.6 um foil. Beyond, an
#: element's axial stiffness exceeds its bending stiffness by more than ~1e8 / n^2 and k_v loses digits
#: and mesh convergence; at 1e6 the tangent is numerically singular
MAX_SLENDERNESS = 1e4
#: finer meshes only add round-off (k_v is converged to 1e-5 at 512 elements per side)
MAX_ELEMENTS_PER_SIDE = 4096

#: full model: EA and EI of a rigid corner link over those of the corner section. Against the exact
#: quarter model (reference, offsets t*/2): factor 10 0.062 %, 100 0.0058 %, 300 0.0035 %, 1000 0.0063 %
#: (round-off grows with the factor: the tangent's scaled condition number is 2e12 at 300)
LINK_FACTOR = 300.0
#: the corner offsets may take at most half of a side (beyond, the sides are not slender beams)
MIN_FLEXIBLE_FRACTION = 0.5

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)


def check_elements_per_side(n, field: str = "elements_per_side") -> int | None:
    """The mesh density as an int: 2 to :data:`MAX_ELEMENTS_PER_SIDE` elements per side, or None (default)."""
    if n is None:
        return None
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 2 <= n <= MAX_ELEMENTS_PER_SIDE:
        raise InputError(field, n, f"an integer from 2 to {MAX_ELEMENTS_PER_SIDE}")
    return int(n)


def check_model(kind: str, field: str = "model") -> str:
    """``kind`` if it is one of :data:`MODELS`."""
    if kind not in MODELS:
        raise InputError(field, kind, f"one of {', '.join(MODELS)}")
    return kind


@dataclass(frozen=True, eq=False)
class FlexureMesh(TopologyMesh):
    """A rhombus meshed for the fem solver (:class:`~vsu.design.topology.TopologyMesh`).

    Attributes
    ----------
    model : fem.model.Model
        Frame with reference loads for t = 1 N.
    kind : str
        ``"quarter"`` or ``"full"``.
    elements_per_side : int
    s : ndarray, shape (n_side + 1,)
        Normalised arc positions of the flexible nodes along side AB (0 at A, 1 at B), from A' to B' [-].
    element_side : ndarray of int, shape (m,)
        Side of each element (0 = AB, 1 = BC, 2 = CD, 3 = DA).
    h_end : ndarray, shape (m, 2)
        Section thickness at each element's two ends [m] (for the stresses).
    width_m : float
    node_A, node_C : int
        Node of corner A and C (node_C is -1 in the quarter model); A' in the quarter model.
    offsets : CornerOffsets
        The rigid corner lengths the mesh was built with.
    flexible : ndarray of bool, shape (m,)
        False for the rigid corner links of the full model (listed after the sides' elements).
    design : Design or None
        The design it was built from (for its contact events, :meth:`contact`).

    The nodes of side AB's flexible part come first (0 .. n_side), and its elements (0 .. n_side - 1).
    """

    model: Model
    kind: str
    elements_per_side: int
    s: np.ndarray
    element_side: np.ndarray
    h_end: np.ndarray
    width_m: float
    node_A: int
    node_C: int
    offsets: CornerOffsets
    flexible: np.ndarray
    design: Design | None = field(default=None, repr=False)
    #: w h and w h^2 at the first and at the second end of each element, contiguous (the stress's
    #: denominators, computed once)
    _ends: tuple = field(init=False, repr=False)

    def __post_init__(self):
        w, h = self.width_m, self.h_end
        wh, wh2 = w * h, w * h**2
        object.__setattr__(self, "_ends", tuple(np.ascontiguousarray(v) for v in
                                                (wh[:, 0], wh[:, 1], wh2[:, 0], wh2[:, 1])))

    @property
    def condense_dofs(self) -> tuple[int, ...]:
        """DOFs on which the tangent is condensed to obtain k_v."""
        if self.kind == "quarter":
            return (dof_index(self.node_A, "u"),)
        return (dof_index(self.node_A, "u"), dof_index(self.node_C, "u"))

    def elongation(self, u: np.ndarray) -> float:
        """AC elongation delta [m] from nodal displacements ``u`` (shape (n, 3))."""
        if self.kind == "quarter":
            return -2.0 * float(u[self.node_A, 0])
        return float(u[self.node_C, 0] - u[self.node_A, 0])

    def elongations(self, u: np.ndarray) -> np.ndarray:
        """:meth:`elongation` of stacked states ``u``, shape (k, n, 3) -> (k,) [m]."""
        if self.kind == "quarter":
            return -2.0 * u[:, self.node_A, 0]
        return u[:, self.node_C, 0] - u[:, self.node_A, 0]

    def stiffness(self, condensed: np.ndarray) -> float:
        """k_v = dt/d(delta) [N/m] from the tangent condensed on :attr:`condense_dofs`."""
        if self.kind == "quarter":
            return float(condensed[0, 0])
        e = np.array([-1.0, 1.0])
        return float(1.0 / (e @ np.linalg.solve(condensed, e)))

    def stiffnesses(self, condensed: np.ndarray) -> np.ndarray:
        """:meth:`stiffness` of stacked condensed tangents, shape (k, c, c) -> (k,) [N/m]."""
        if self.kind == "quarter":
            return condensed[:, 0, 0].copy()
        return np.array([self.stiffness(c) for c in condensed])

    def corner_offsets(self) -> CornerOffsets:
        """:attr:`offsets`, the rigid corner lengths the mesh was built with."""
        return self.offsets

    def contact(self) -> Contact:
        """The sides colliding (:class:`vsu.design.rhombus.contact.Clearance`) of the design it was built
        from."""
        return Clearance(self, self.design)

    def centre_line(self, nodes: np.ndarray) -> np.ndarray:
        """The closed centre line A-B-C-D-A of the whole rhombus from node positions of this mesh
        (``model.nodes`` or a deformed state), shape (p, 2) [m]: the quarter model's side AB mirrored
        (:func:`vsu.design.rhombus.geometry.full_rhombus`), the full model's nodes as they are."""
        if self.kind == "quarter":
            return full_rhombus(nodes)
        return np.asarray(nodes)

    def max_stress(self, q: np.ndarray) -> np.ndarray:
        """Peak normal stress (axial + bending) of each element, |N|/A + |M| c / I at both ends [Pa].

        Parameters
        ----------
        q : ndarray, shape (..., m, 3)
            Element forces (N, M1, M2) from the solver (of one state, or stacked states).

        Returns
        -------
        ndarray, shape (..., m, 2)
            Peak |sigma| at each element end [Pa] (0 on the rigid corner links).
        """
        w, h = self.width_m, self.h_end
        axial = np.abs(q[..., 0])[..., None] / (w * h)
        bending = 6.0 * np.abs(q[..., 1:3]) / (w * h**2)  # M c / I with c = h/2, I = w h^3 / 12
        out = axial + bending
        return out if self.flexible.all() else np.where(self.flexible[:, None], out, 0.0)

    def peak_stress(self, N: np.ndarray, M1: np.ndarray, M2: np.ndarray) -> np.ndarray:
        """``max_stress(q).max(axis=-1)`` (the larger of the two ends; 0 on the rigid corner links) from the
        forces ``N, M1, M2`` given apart, each of shape (..., m) [Pa]; the same arithmetic, on contiguous
        arrays."""
        wh0, wh1, wh20, wh21 = self._ends
        a = np.abs(N)
        s1 = a / wh0
        t = np.abs(M1)
        t *= 6.0
        t /= wh20
        s1 += t
        a /= wh1
        np.abs(M2, out=t)
        t *= 6.0
        t /= wh21
        a += t
        out = np.maximum(s1, a, out=a)
        if not self.flexible.all():
            out[..., ~self.flexible] = 0.0
        return out


def side_stations(design: Design, n: int, span: tuple[float, float] | None = None) -> np.ndarray:
    """Node positions along a side in [0, 1] for ``n`` elements (the stations :func:`build_mesh` uses); the
    taper ends (s = f, 1 - f) are nodes where possible. ``span``: the flexible part (s_A', s_B'), default
    that of the design's corner offsets (:attr:`vsu.design.rhombus.offsets.CornerOffsets.span`).

    The nearest interior node is moved onto a taper end. When the nearest node is a corner (a taper
    shorter than half an element), a node is inserted at the taper end, unless the taper is shorter than
    :data:`_TINY_TAPER` of an element: such a sliver would only ill-condition the stiffness, and
    :func:`build_mesh` instead evaluates the stress at the corner with the thin (taper-end) section.
    """
    s0, s1 = corner_offsets(design).span if span is None else span
    s = np.linspace(s0, s1, n + 1)
    s[0], s[-1] = s0, s1
    g = design.geometry
    if not g.is_uniform and 0.0 < g.taper_length_fraction < 0.5:
        extra = []
        for b in (g.taper_length_fraction, 1.0 - g.taper_length_fraction):
            if not s0 < b < s1:  # the taper ends inside a rigid corner
                continue
            i = int(np.argmin(np.abs(s - b)))
            if 0 < i < n:
                s[i] = b
            elif abs(s[i] - b) * n / (s1 - s0) >= _TINY_TAPER:
                extra.append(b)
        if extra:
            s = np.unique(np.r_[s, extra])
    return s


#: a taper shorter than this fraction of an element gets no node of its own (see side_stations)
_TINY_TAPER = 0.01


def _thickness(g, s: np.ndarray) -> np.ndarray:
    """``g.thickness_at(s)`` for positions known to lie in [0, 1] (the same arithmetic, unchecked)."""
    h = np.full(s.shape, g.thickness_m)
    if g.is_uniform:
        return h
    sc = np.minimum(s, 1.0 - s)
    np.clip(sc, 0.0, 0.5, out=sc)
    with np.errstate(over="ignore"):  # a subnormal f: sc / f -> inf -> u = 0, correctly
        u = 1.0 - sc / g.taper_length_fraction
    np.clip(u, 0.0, 1.0, out=u)
    return h + (g.corner_thickness_used_m - g.thickness_m) * u ** g.taper_exponent


def _sections(design: Design, s: np.ndarray):
    """Gauss-averaged EA [N], EI [N m^2] per element of one side, and end thicknesses [m]."""
    g = design.geometry
    e_mod = design.effective_modulus_Pa
    a, b = s[:-1], s[1:]
    n = a.size
    pts = 0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * _GAUSS_X[None, :]
    # the Gauss points and the stations in one evaluation
    h_all = _thickness(g, np.concatenate([np.clip(pts, 0.0, 1.0).reshape(-1), s]))
    h = h_all[:4 * n].reshape(n, 4)
    h_st = h_all[4 * n:]
    mean_h = (h * _GAUSS_W).sum(axis=1) / 2.0
    mean_h3 = (h**3 * _GAUSS_W).sum(axis=1) / 2.0
    ea = e_mod * g.width_m * mean_h
    ei = e_mod * g.width_m * mean_h3 / 12.0
    h_end = np.stack([h_st[:-1], h_st[1:]], axis=1)
    return ea, ei, h_end


def bisect_stations(s: np.ndarray) -> np.ndarray:
    """Stations ``s`` with every element halved: the mesh of half the element size with the same relative
    layout, which Richardson extrapolation needs (:mod:`vsu.analysis.flexure.richardson`)."""
    s = np.asarray(s, dtype=float)
    return np.sort(np.r_[s, 0.5 * (s[:-1] + s[1:])])


def build_mesh(design: Design, elements_per_side: int | None = None, kind: str = "quarter", *,
               stations: np.ndarray | None = None) -> FlexureMesh:
    """Mesh a design for the fem solver, with the rigid corner offsets of its ``corner_offsets`` rule.

    Parameters
    ----------
    design : Design
    elements_per_side : int, optional
        Flexible beam elements along each side (default :data:`DEFAULT_ELEMENTS_PER_SIDE`), 2 to
        :data:`MAX_ELEMENTS_PER_SIDE`; a taper shorter than half an element adds a node at each of its ends.
    kind : str
        ``"quarter"`` (one side, two symmetry planes) or ``"full"`` (all four sides).
    stations : ndarray, optional
        Node positions along a side, increasing from s_A' to s_B' (the span of the corner offsets,
        :attr:`~vsu.design.rhombus.offsets.CornerOffsets.span`: 0 and 1 without offsets; default
        :func:`side_stations`; ``elements_per_side`` is then ignored).
    """
    offsets = corner_offsets(design)
    s0, s1 = offsets.span
    if stations is not None:
        stations = np.asarray(stations, dtype=float)
        if stations.ndim != 1 or stations.size < 3 or abs(stations[0] - s0) > 1e-12 \
                or abs(stations[-1] - s1) > 1e-12 or np.any(np.diff(stations) <= 0):
            raise InputError("stations", stations.size, f"increasing side positions from {s0:.9g} to "
                             f"{s1:.9g} (the flexible span between the corner offsets; at least 2 elements)")
    n = check_elements_per_side(elements_per_side)
    n = DEFAULT_ELEMENTS_PER_SIDE if n is None else n
    check_model(kind)
    g = design.geometry
    _check_slenderness(g)
    if s1 - s0 < MIN_FLEXIBLE_FRACTION:
        raise DesignError("corner_offsets", design.corner_offsets,
                          f"offsets that leave at least {MIN_FLEXIBLE_FRACTION:g} of each side flexible: the "
                          f"solid corners take {from_si(offsets.acute_m, 'mm'):.4g} mm at A and "
                          f"{from_si(offsets.obtuse_m, 'mm'):.4g} mm at B of a "
                          f"{from_si(g.side_length_m, 'mm'):.4g} mm side (corners too thick for the "
                          "half-angle)")
    A, B, C, D = g.corner_points()
    s = side_stations(design, n, (s0, s1)) if stations is None else stations
    n = s.size - 1  # a short taper adds a node at each of its ends
    ea, ei, h_end = _sections(design, s)
    f = g.taper_length_fraction
    if not g.is_uniform and s[0] < f < s[1]:  # a sliver of taper inside the corner elements
        h_end[0, 0] = min(h_end[0, 0], float(g.thickness_at(f)))  # the thin section next to the corner
        h_end[-1, 1] = min(h_end[-1, 1], float(g.thickness_at(1.0 - f)))
    if kind == "quarter":
        nodes = A[None, :] + s[:, None] * (B - A)[None, :]  # A' .. B'
        elements = np.c_[np.arange(n), np.arange(1, n + 1)]
        sup = np.zeros((n + 1, 3), bool)
        sup[0, 1] = sup[0, 2] = True  # A (and A', rigidly linked): on the AC axis, no rotation
        sup[n, 0] = sup[n, 2] = True  # B (and B'): on the BD axis, no rotation
        loads = np.zeros((n + 1, 3))
        loads[0, 0] = -0.5  # t/2 on A per unit wire tension (AB carries half, AD the other half)
        model = Model(nodes, elements, ea, ei, sup, loads, check=False)  # valid by construction
        return FlexureMesh(model, kind, n, s, np.zeros(n, int), h_end, g.width_m, 0, -1, offsets,
                           np.ones(n, bool), design)
    return _full_mesh(design, s, ea, ei, h_end, offsets, (A, B, C, D))


def _check_slenderness(g) -> None:
    """The sides must be slender beams that are not ill-conditioned (:data:`MIN_SLENDERNESS` and
    :data:`MAX_SLENDERNESS`)."""
    if g.side_length_m < MIN_SLENDERNESS * g.max_thickness_m:
        key = "corner_thickness_mm" if g.corner_thickness_used_m > g.thickness_m else "thickness_mm"
        raise DesignError(f"geometry.{key}", round(from_si(g.max_thickness_m, "mm"), 9),
                          f"<= {from_si(g.side_length_m / MIN_SLENDERNESS, 'mm'):.6g}: the FE model treats "
                          "the sides as slender (Euler-Bernoulli) beams, which needs side length / thickness "
                          f">= {MIN_SLENDERNESS:g}", unit="mm")
    h_min = min(g.thickness_m, g.corner_thickness_used_m)
    if g.side_length_m > MAX_SLENDERNESS * h_min:
        key = "corner_thickness_mm" if g.corner_thickness_used_m < g.thickness_m else "thickness_mm"
        raise DesignError(f"geometry.{key}", round(from_si(h_min, "mm"), 12),
                          f">= {from_si(g.side_length_m / MAX_SLENDERNESS, 'mm'):.6g}: side length / "
                          f"thickness must stay <= {MAX_SLENDERNESS:g}, beyond which the FE model is "
                          "ill-conditioned (its axial stiffness dwarfs its bending stiffness and k_v "
                          "loses its digits)", unit="mm")


def _full_mesh(design: Design, s, ea, ei, h_end, offsets: CornerOffsets, corners) -> FlexureMesh:
    """The four sides AB, BC, CD, DA, and a rigid link from each offset corner to its two sides.

    Side k runs from corner k to corner k + 1; BC and DA start at an obtuse corner, so their stations are
    AB's mirrored (1 - s reversed) and their sections AB's reversed (the profile is symmetric, s <-> 1 - s).
    A corner without an offset is the shared end node of its two sides (the model before offsets).
    """
    g = design.geometry
    n = s.size - 1
    off = (offsets.acute_m, offsets.obtuse_m) * 2  # at corners A, B, C, D
    pts: list[np.ndarray] = []
    ids = np.empty((4, n + 1), int)
    for k in range(4):
        P, Q = corners[k], corners[(k + 1) % 4]
        sk = s if k % 2 == 0 else 1.0 - s[::-1]
        for j in range(n + 1):
            if j == 0 and k > 0 and off[k] == 0.0:
                ids[k, 0] = ids[k - 1, n]  # the corner itself, shared with the previous side
            elif j == n and k == 3 and off[0] == 0.0:
                ids[k, n] = ids[0, 0]
            else:
                ids[k, j] = len(pts)
                pts.append(P + sk[j] * (Q - P))
    el = [np.c_[ids[k, :-1], ids[k, 1:]] for k in range(4)]
    side_of = [np.full(n, k) for k in range(4)]
    sec = [(ea, ei, h_end) if k % 2 == 0 else (ea[::-1], ei[::-1], h_end[::-1, ::-1]) for k in range(4)]
    corner_id, links = [], []
    hc = g.corner_thickness_used_m
    e_mod = design.effective_modulus_Pa
    for c in range(4):
        if off[c] == 0.0:
            corner_id.append(int(ids[c, 0]))
            continue
        corner_id.append(len(pts))
        pts.append(corners[c])
        links += [(ids[(c - 1) % 4, n], corner_id[c], (c - 1) % 4), (corner_id[c], ids[c, 0], c)]
    ea_l = LINK_FACTOR * e_mod * g.width_m * hc
    ei_l = LINK_FACTOR * e_mod * g.width_m * hc**3 / 12.0
    m_l = len(links)
    elements = np.vstack(el + ([np.array([lk[:2] for lk in links])] if m_l else []))
    EA = np.concatenate([x[0] for x in sec] + [np.full(m_l, ea_l)])
    EI = np.concatenate([x[1] for x in sec] + [np.full(m_l, ei_l)])
    h4 = np.vstack([x[2] for x in sec] + [np.full((m_l, 2), hc)])
    side = np.concatenate(side_of + [np.array([lk[2] for lk in links], int)])
    flexible = np.r_[np.ones(4 * n, bool), np.zeros(m_l, bool)]
    nodes = np.array(pts)
    nA, nB, nC = corner_id[0], corner_id[1], corner_id[2]
    sup = np.zeros((len(nodes), 3), bool)
    sup[nA, 1] = sup[nC, 1] = True
    sup[nB, 0] = True
    loads = np.zeros((len(nodes), 3))
    loads[nA, 0], loads[nC, 0] = -1.0, 1.0
    model = Model(nodes, elements, EA, EI, sup, loads, check=False)  # valid by construction
    return FlexureMesh(model, "full", n, s, side, h4, g.width_m, nA, nC, offsets, flexible, design)
