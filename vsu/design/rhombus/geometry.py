"""Pure geometry of the rhombus flexure: centre lines, the 2D profile, sections, exact area and volume.

SI units (metres); the corners A, B, C, D, the sides' traversal, the normal and the exact definition of the
profile (mitred corners, the inner opening): ``docs/notes/modules.md``.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ..model import Design
from .shape import RhombusGeometry

__all__ = [
    "SIDES",
    "CORNERS",
    "SideFrames",
    "as_geometry",
    "side_frames",
    "scalar_thickness",
    "centre_line_points",
    "section_area",
    "second_moment",
    "mean_thickness",
    "inner_meeting_positions",
    "taper_zone",
    "outer_profile",
    "inner_profile",
    "profile_polygons",
    "profile_area",
    "full_rhombus",
    "volume",
    "SHEAR_COEFFICIENT_RECT",
]

#: side names, in traversal order; side k runs from CORNERS[k] to CORNERS[(k + 1) % 4]
SIDES = ("AB", "BC", "CD", "DA")
CORNERS = ("A", "B", "C", "D")
#: Timoshenko shear coefficient of a rectangular section
SHEAR_COEFFICIENT_RECT = 5.0 / 6.0


def as_geometry(obj: Design | RhombusGeometry) -> RhombusGeometry:
    """The :class:`RhombusGeometry` of a design (or the geometry itself)."""
    if isinstance(obj, Design):
        return obj.geometry
    if isinstance(obj, RhombusGeometry):
        return obj
    raise InputError("design", type(obj).__name__, "a Design or a RhombusGeometry")


@dataclass(frozen=True)
class SideFrames:
    """Straight centre lines of the four sides, in the order of :data:`SIDES`.

    Attributes
    ----------
    start, end : ndarray, shape (4, 2)
        Start and end corner point of each side [m].
    direction : ndarray, shape (4, 2)
        Unit vector from start to end.
    normal : ndarray, shape (4, 2)
        Outward unit normal (away from the rhombus centre).
    half_angle_start, half_angle_end : ndarray, shape (4,)
        Half-angle of the corner at the start / end of each side [rad] (a at A and C, pi/2 - a at B, D).
    length : float
        Side length L [m].
    """

    start: np.ndarray
    end: np.ndarray
    direction: np.ndarray
    normal: np.ndarray
    half_angle_start: np.ndarray
    half_angle_end: np.ndarray
    length: float


def side_frames(obj: Design | RhombusGeometry) -> SideFrames:
    """Start/end points, directions, outward normals and corner half-angles of the four sides."""
    g = as_geometry(obj)
    P = g.corner_points()
    Q = P[_NEXT]
    d = (Q - P) / g.side_length_m
    n = np.empty_like(d)  # left normal of a clockwise loop = outward
    n[:, 0], n[:, 1] = -d[:, 1], d[:, 0]
    a = g.half_angle_rad
    corner_phi = np.array([a, math.pi / 2 - a, a, math.pi / 2 - a])
    return SideFrames(P, Q, d, n, corner_phi, corner_phi[_NEXT], g.side_length_m)


#: the next corner of each (A -> B -> C -> D -> A): np.roll(x, -1) along the corners, without its overhead
_NEXT = np.array([1, 2, 3, 0])


def centre_line_points(obj: Design | RhombusGeometry, s, side: str | int | None = None) -> np.ndarray:
    """Points on the side centre lines at normalised arc positions.

    Parameters
    ----------
    obj : Design or RhombusGeometry
    s : array_like, shape (n,)
        Normalised arc positions in [0, 1] (0 at a side's start corner).
    side : str or int, optional
        One side (``"AB"`` or its index 0..3); all four when omitted.

    Returns
    -------
    ndarray, shape (4, n, 2) or (n, 2)
        Points [m].
    """
    g = as_geometry(obj)
    s = np.atleast_1d(np.asarray(s, dtype=float))
    g.thickness_at(s)  # validates the range of s
    f = side_frames(g)
    pts = f.start[:, None, :] + (s[None, :, None] * g.side_length_m) * f.direction[:, None, :]
    if side is None:
        return pts
    return pts[_side_index(side)]


def _side_index(side: str | int) -> int:
    if isinstance(side, str) and side.upper() in SIDES:
        return SIDES.index(side.upper())
    if isinstance(side, int) and not isinstance(side, bool) and 0 <= side < 4:
        return side
    raise InputError("side", side, "one of AB, BC, CD, DA or an index 0..3")


def section_area(obj: Design | RhombusGeometry, s) -> np.ndarray:
    """Cross-section area A = w h(s) of a side at normalised positions s, shape like s [m^2]."""
    g = as_geometry(obj)
    return g.width_m * g.thickness_at(s)


def second_moment(obj: Design | RhombusGeometry, s) -> np.ndarray:
    """In-plane bending second moment I = w h(s)^3 / 12 at normalised positions s, shape like s [m^4]."""
    g = as_geometry(obj)
    return g.width_m * g.thickness_at(s) ** 3 / 12.0


def mean_thickness(obj: Design | RhombusGeometry) -> float:
    """Exact mean of h(s) over a side, ``h_m + 2 f (h_c - h_m) / (p + 1)`` [m]."""
    g = as_geometry(obj)
    if g.is_uniform:
        return g.thickness_m
    dh = g.corner_thickness_used_m - g.thickness_m
    return g.thickness_m + 2.0 * g.taper_length_fraction * dh / (g.taper_exponent + 1.0)


def _thickness_integral(g: RhombusGeometry, t: float) -> float:
    """Exact integral of h over the first ``t`` metres of a side from its start corner, 0 <= t <= L [m^2]."""
    L = g.side_length_m
    hm = g.thickness_m
    if g.is_uniform:
        return hm * t
    fl = g.taper_length_fraction * L
    p = g.taper_exponent
    dh = g.corner_thickness_used_m - hm
    near = 1.0 - (1.0 - min(t, fl) / fl) ** (p + 1.0)  # share of the start taper zone covered
    far = (1.0 - min(L - t, fl) / fl) ** (p + 1.0) if t > L - fl else 0.0  # ... of the end zone
    return hm * t + dh * fl * (near + far) / (p + 1.0)


def scalar_thickness(g: RhombusGeometry) -> Callable[[float], tuple[float, float]]:
    """The thickness law of :meth:`RhombusGeometry.thickness_at` for one position at a time, in floats and
    without numpy: ``x -> (h, dh/dx)`` at a distance x from a side's start corner [m, -] (the root finders'
    and the fillet area's hot path, where numpy's per-call overhead would dominate)."""
    L, hm = g.side_length_m, g.thickness_m
    dh, f, p = g.corner_thickness_used_m - hm, g.taper_length_fraction, g.taper_exponent

    def h(x: float) -> tuple[float, float]:
        s = min(max(x / L, 0.0), 1.0)
        near = min(s, 1.0 - s)
        if dh == 0.0 or f == 0.0 or near >= f:
            return hm, 0.0
        u = 1.0 - near / f
        slope = -dh * p * u ** (p - 1.0) / (f * L)  # d/d(near), near = s below mid-side
        return hm + dh * u**p, (slope if s <= 0.5 else -slope)

    return h


def _meeting_distance(g: RhombusGeometry, phi: float) -> float:
    """Distance t from a corner of half-angle phi at which a side's inner edge meets the diagonal [m].

    Root of ``t tan(phi) = h(t) / 2``; unique (checked when the geometry is built).
    """
    L = g.side_length_m
    tan_phi = math.tan(phi)
    if g.is_uniform:
        return g.thickness_m / (2.0 * tan_phi)

    h = scalar_thickness(g)

    def gfun(t: float) -> float:
        return t * tan_phi - h(t)[0] / 2.0

    # h <= h_max, so the root lies below h_max / (2 tan phi), which the opening rule keeps below L
    hi = min(L, g.max_thickness_m / (2.0 * tan_phi) * (1.0 + 1e-9) + 1e-15)
    if gfun(hi) < 0:  # pragma: no cover - excluded by the geometry validation
        hi = L
    # Brent's method (scipy.optimize.brentq) to a few units in the last place: some 8 evaluations where a
    # bisection to adjacent floats took 55
    from scipy.optimize import brentq

    return brentq(gfun, 0.0, hi, xtol=1e-300, rtol=_RTOL)


#: the tightest relative tolerance scipy.optimize.brentq accepts (4 machine epsilons)
_RTOL = 4.0 * float(np.finfo(float).eps)


def inner_meeting_positions(obj: Design | RhombusGeometry) -> np.ndarray:
    """Normalised positions where each side's inner edge meets the diagonals, shape (4, 2).

    Row k is side ``SIDES[k]``: ``(s_start, s_end)``. Between them the inner edge of the side bounds the
    opening; outside them the side lies within a solid corner region. Since the profile is symmetric,
    sides AB and CD share one row, BC and DA the mirrored one.
    """
    return _inner_meeting_positions(as_geometry(obj)).copy()


@functools.lru_cache(maxsize=512)
def _inner_meeting_positions(g: RhombusGeometry) -> np.ndarray:
    """:func:`inner_meeting_positions` of a geometry, cached (the corner offsets, the fillets' tangent points
    and the volume each ask for it; callers get a copy)."""
    f = side_frames(g)
    L = g.side_length_m
    # two corner half-angles (a at A and C, pi/2 - a at B and D): one root each, not one per side end
    t = {phi: _meeting_distance(g, phi) for phi in dict.fromkeys(f.half_angle_start.tolist())}
    out = np.empty((4, 2))
    for k in range(4):
        out[k, 0] = t[float(f.half_angle_start[k])] / L
        out[k, 1] = 1.0 - t[float(f.half_angle_end[k])] / L
    return out


def taper_zone(g: RhombusGeometry, n_taper: int) -> np.ndarray:
    """Normalised distances z from a corner sampling one taper zone, ascending from 0 to f, shape (n+1,).

    Points are equally spaced in u = 1 - z/f for p >= 1 and clustered towards the end of the taper
    (u -> 0, where u**p is steep) for p < 1. Positions are measured from the nearest corner so that a
    very short taper is not lost to rounding (1 - z == 1).
    """
    f, p = g.taper_length_fraction, g.taper_exponent
    k = np.arange(n_taper + 1) / n_taper
    u = k ** (1.0 / p) if p < 1.0 else k
    return np.sort(f * (1.0 - u))


def _dedupe(pts: list) -> np.ndarray:
    """Drop consecutive coincident vertices (e.g. where two taper zones meet at mid-side, f = 0.5)."""
    arr = np.array(pts)
    keep = np.ones(len(arr), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(arr, axis=0)) > 1e-18, axis=1)
    arr = arr[keep]
    if len(arr) > 1 and np.all(np.abs(arr[0] - arr[-1]) <= 1e-18):
        arr = arr[:-1]
    return arr


def _edge_points(g: RhombusGeometry, f: SideFrames, k: int, side: float, n_taper: int,
                 t_start: float = 0.0, t_end: float = 0.0) -> list:
    """Taper-zone points of the outer (side = +1) or inner (-1) edge of side k, from start to end corner.

    Only points further than ``t_start`` from the start corner and ``t_end`` from the end corner [m].
    Straight (uniform) parts need no points in between: their ends are in the list.
    """
    if g.is_uniform:
        return []
    L = g.side_length_m
    z = taper_zone(g, n_taper)
    h = g.thickness_at(z)  # symmetric: the same profile from either corner
    d, n = f.direction[k], f.normal[k]
    pts = []
    for zi, hi in zip(z, h, strict=True):  # start zone, from the start corner
        if t_start < zi * L < L - t_end:
            pts.append(f.start[k] + (zi * L) * d + side * (hi / 2.0) * n)
    for zi, hi in zip(z[::-1], h[::-1], strict=True):  # end zone, towards the end corner
        if t_end < zi * L < L - t_start:
            pts.append(f.end[k] - (zi * L) * d + side * (hi / 2.0) * n)
    if t_start == 0.0 and t_end == 0.0:  # the outer edge includes both corner points' offsets
        pts.insert(0, f.start[k] + side * (h[0] / 2.0) * n)
        pts.append(f.end[k] + side * (h[0] / 2.0) * n)
    return pts


def outer_profile(obj: Design | RhombusGeometry, n_taper: int = 64) -> np.ndarray:
    """Outer boundary of the profile, counter-clockwise, shape (n, 2) [m].

    The mitre points on the diagonals plus, for tapered sides, the outer edge sampled at the taper's
    breakpoints and ``n_taper`` points per taper zone (straight segments in between are exact).
    """
    g = as_geometry(obj)
    f = side_frames(g)
    hc = g.corner_thickness_used_m
    pts = []
    for k in range(4):
        n_prev, n_k = f.normal[k - 1], f.normal[k]
        pts.append(f.start[k] + (hc / 2.0) * (n_prev + n_k) / (1.0 + float(n_prev @ n_k)))
        pts.extend(_edge_points(g, f, k, +1.0, n_taper))
    return _dedupe(pts)[::-1]  # the traversal A -> B -> C -> D is clockwise: reverse it


def inner_profile(obj: Design | RhombusGeometry, n_taper: int = 64) -> np.ndarray:
    """Boundary of the inner opening, clockwise (a hole), shape (m, 2) [m].

    Its vertices on the diagonals are where the inner edges of adjacent sides meet; for tapered sides the
    inner edge is sampled like the outer one (see :func:`outer_profile`).
    """
    g = as_geometry(obj)
    f = side_frames(g)
    pts = []
    for k in range(4):
        t0 = _meeting_distance(g, f.half_angle_start[k])
        t1 = _meeting_distance(g, f.half_angle_end[k])
        h0 = float(g.thickness_at(min(t0 / g.side_length_m, 1.0)))
        pts.append(f.start[k] + t0 * f.direction[k] - (h0 / 2.0) * f.normal[k])
        pts.extend(_edge_points(g, f, k, -1.0, n_taper, t_start=t0, t_end=t1))
    return _dedupe(pts)  # the traversal A -> B -> C -> D is clockwise


def profile_polygons(obj: Design | RhombusGeometry, n_taper: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """The flexure's 2D profile as (outer boundary CCW, inner opening CW), shapes (n, 2), (m, 2) [m]."""
    return outer_profile(obj, n_taper), inner_profile(obj, n_taper)


def full_rhombus(nodes_m: np.ndarray) -> np.ndarray:
    """The closed centre line A-B-C-D-A of the full rhombus from the quarter model's side AB.

    Side AB runs from A (on the negative x axis) to B (on the positive y axis); the other three sides are
    its mirror images about the y axis (BC), both axes (CD) and the x axis (DA).

    Parameters
    ----------
    nodes_m : ndarray, shape (n, 2)
        Node positions of side AB, A first [m].

    Returns
    -------
    ndarray, shape (4 n - 3, 2)
        The closed polyline [m].
    """
    x, y = np.asarray(nodes_m, dtype=float).T
    ab = np.c_[x, y]
    bc = np.c_[-x[::-1], y[::-1]]
    cd = np.c_[-x, -y]
    da = np.c_[x[::-1], -y[::-1]]
    return np.vstack([ab, bc[1:], cd[1:], da[1:]])


def profile_area(obj: Design | RhombusGeometry) -> float:
    """Exact area of the profile [m^2], independent of any polygon or mesh.

    Per side, in its own coordinates (t along the centre line from the start corner, u along the outward
    normal) the side's part of the profile is ``max(-h/2, -t tan phi_0, -(L - t) tan phi_1) <= u <= h/2``
    with h the corner thickness beyond the corners. Integrating over t gives, per side,

    ``L * mean(h) + sum over both ends [h_c^2 / (8 tan phi) - integral_0^t* h/2 dt + t*^2 tan(phi) / 2]``

    where t* is the meeting distance of the inner edge with the diagonal (:func:`inner_meeting_positions`).
    Each term is evaluated in closed form; t* is the root of ``t tan(phi) = h(t) / 2`` (closed form for
    uniform sides, bracketed root finding to machine precision otherwise). For uniform sides the end terms
    cancel and the area is ``4 L h``.
    """
    g = as_geometry(obj)
    L, hc = g.side_length_m, g.corner_thickness_used_m
    a = g.half_angle_rad
    total_ends = 0.0
    for phi in (a, math.pi / 2 - a):  # one acute and one obtuse end per side
        tan_phi = math.tan(phi)
        t_star = _meeting_distance(g, phi)
        total_ends += hc * hc / (8.0 * tan_phi) - _thickness_integral(g, t_star) / 2.0 \
            + t_star * t_star * tan_phi / 2.0
    return 4.0 * (L * mean_thickness(g) + total_ends)


def volume(obj: Design | RhombusGeometry) -> float:
    """Exact volume of the flexure, profile area times width [m^3]."""
    g = as_geometry(obj)
    return profile_area(g) * g.width_m
