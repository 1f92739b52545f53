"""Inner-corner fillets of the profile: exact arcs, the filleted inner opening, and its exact area.

At each inner corner the inner edges of two sides meet on a diagonal (at the distance t* from the corner
point, :func:`vsu.design.geometry.inner_meeting_positions`). With ``geometry.fillet_radius_m`` = r > 0 the
re-entrant vertex is replaced by the circular arc of radius r tangent to both inner edges; by symmetry its
centre lies on the diagonal. The inner edge may be tapered (straight for a linear taper, curved for p != 1):
the tangent point is the root of "the point at distance r from the edge, along its normal into the opening,
lies on the diagonal", solved to machine precision, so the arc is tangent to the actual edge. The outer,
mitred corners stay sharp: they are convex and their tip carries no stress.

Side AB's two half arcs (at A, centre on the AC axis y = 0; at B, centre on the BD axis x = 0) are computed;
the other three sides are their mirror images. SI units (m) throughout.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ..model import Design
from .geometry import (
    as_geometry,
    inner_meeting_positions,
    inner_profile,
    outer_profile,
    profile_area,
    scalar_thickness,
    side_frames,
    taper_zone,
)
from .shape import RhombusGeometry

__all__ = ["InnerFillet", "tangent_tau", "inner_fillet", "inner_fillets",
           "filleted_inner_profile", "filleted_profile_polygons", "filleted_profile_area", "filleted_volume",
           "fillet_area_added"]


@dataclass(frozen=True)
class InnerFillet:
    """The half arc of the fillet at corner A or B on side AB's inner edge.

    Attributes
    ----------
    corner : str
        ``"A"`` (centre on the AC axis, y = 0) or ``"B"`` (centre on the BD axis, x = 0).
    radius_m : float
        r [m].
    centre : ndarray, shape (2,)
        Centre of the arc [m].
    tangent_tau_m : float
        Distance from A along AB's centre line of the tangent point with the inner edge [m].
    tangent_point : ndarray, shape (2,)
        The tangent point [m].
    theta_tangent, theta_axis : float
        Polar angles about the centre of the tangent point and of the arc's point on the diagonal [rad].
    """

    corner: str
    radius_m: float
    centre: np.ndarray
    tangent_tau_m: float
    tangent_point: np.ndarray
    theta_tangent: float
    theta_axis: float

    def __post_init__(self):
        if self.corner not in ("A", "B"):
            raise InputError("corner", self.corner, "A or B")
        if not (math.isfinite(self.radius_m) and self.radius_m > 0):
            raise InputError("radius_m", self.radius_m, "> 0", unit="m")

    @property
    def arc_length_m(self) -> float:
        """Length of the half arc, tangent point to diagonal [m]."""
        return self.radius_m * abs(self.theta_axis - self.theta_tangent)

    def arc_point(self, frac) -> np.ndarray:
        """Points of the half arc at fractions ``frac`` (0: tangent point, 1: on the diagonal), (n, 2) [m]."""
        th = self.theta_tangent + np.asarray(frac, dtype=float) * (self.theta_axis - self.theta_tangent)
        return self.centre + self.radius_m * np.stack([np.cos(th), np.sin(th)], axis=-1)

    @property
    def root_point(self) -> np.ndarray:
        """The arc's point on the diagonal: the notch root [m], shape (2,)."""
        return self.arc_point(1.0)


def _edge(g: RhombusGeometry, tau) -> np.ndarray:
    """Side AB's inner edge Q(tau) at distances tau from A along its centre line, shape (n, 2) [m]."""
    f = side_frames(g)
    A, d, n, L = f.start[0], f.direction[0], f.normal[0], g.side_length_m
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    h = g.thickness_at(np.clip(tau / L, 0.0, 1.0))
    return A + tau[:, None] * d - (h[:, None] / 2.0) * n


def _edge_at(g: RhombusGeometry) -> Callable[[float], tuple[float, float, float, float]]:
    """Side AB's inner edge as :func:`_edge` gives it, for one distance tau at a time and in floats:
    ``tau -> (Q_x, Q_y, dQ_x/dtau, dQ_y/dtau)`` [m, m, -, -] (the tangent point's and the fillet area's
    few evaluations, where numpy's per-call overhead would dominate)."""
    f = side_frames(g)
    (ax, ay), (dx, dy), (nx, ny) = (map(float, v) for v in (f.start[0], f.direction[0], f.normal[0]))
    h = scalar_thickness(g)

    def edge(tau: float) -> tuple[float, float, float, float]:
        hh, slope = h(tau)
        return (ax + tau * dx - 0.5 * hh * nx, ay + tau * dy - 0.5 * hh * ny,
                dx - 0.5 * slope * nx, dy - 0.5 * slope * ny)

    return edge


def tangent_tau(g: RhombusGeometry, corner: str, radius_m: float) -> float:
    """Distance from A along AB's centre line of the point where the fillet of radius r at the inner corner
    next to A or B touches AB's inner edge [m].

    The arc is tangent to the inner edges of both sides of the corner, so its centre lies on the diagonal:
    the tangent point solves ``C(tau) on the diagonal`` with ``C = Q(tau) + r m(tau)``, Q the inner edge
    point and m its unit normal into the opening (any thickness profile); the centre crosses the diagonal
    once between the inner meeting point t* and mid-side, found by Brent's method to 1e-15 of the side
    length.

    Raises
    ------
    InputError
        The centre does not cross the diagonal there: no fillet of that radius fits at the corner.
    """
    return _tangent_tau(g, corner, float(radius_m))


@functools.lru_cache(maxsize=512)
def _tangent_tau(g: RhombusGeometry, corner: str, r: float) -> float:
    """:func:`tangent_tau`, cached per geometry (the corner offsets and the volume each ask for it)."""
    f = side_frames(g)
    L = g.side_length_m
    (ax, ay), (dx, dy), (nx, ny) = f.start[0], f.direction[0], f.normal[0]
    if corner not in ("A", "B"):
        raise InputError("corner", corner, "A or B")
    comp = 1 if corner == "A" else 0  # the diagonal of A is y = 0, that of B is x = 0
    h = scalar_thickness(g)

    def centre(tau: float) -> float:  # the centre's coordinate across the diagonal
        hh, slope = h(tau)
        mx, my = -(nx + 0.5 * slope * dx), -(ny + 0.5 * slope * dy)  # normal of Q' = d - slope n / 2
        norm = math.hypot(mx, my)
        c = (ax + tau * dx - 0.5 * hh * nx + r * mx / norm, ay + tau * dy - 0.5 * hh * ny + r * my / norm)
        return c[comp]

    s_in = inner_meeting_positions(g)[0]
    lo, hi = (s_in[0] * L, 0.5 * L) if corner == "A" else (0.5 * L, s_in[1] * L)
    if (centre(lo) > 0) == (centre(hi) > 0):
        raise InputError("geometry.fillet_radius_m", r, f"a radius whose fillet fits at corner {corner}",
                         unit="m")
    from scipy.optimize import brentq

    # Brent's method (scipy.optimize.brentq): about 10 evaluations where a bisection to 1e-15 L took 50
    return brentq(centre, lo, hi, xtol=1e-15 * L, rtol=4.0 * float(np.finfo(float).eps))


def inner_fillet(obj: Design | RhombusGeometry, corner: str, radius_m: float | None = None) -> InnerFillet:
    """The fillet of radius r (default the design's ``fillet_radius_m``) at side AB's inner corner next to A
    or B.

    Raises
    ------
    InputError
        r <= 0, or the tangent point falls beyond the end of a taper zone (the arc would have to blend into
        an edge with a kink: a shorter fillet or a longer taper is needed).
    """
    g = as_geometry(obj)
    r = g.fillet_radius_m if radius_m is None else float(radius_m)
    if not (math.isfinite(r) and r > 0):
        raise InputError("geometry.fillet_radius_m", r, "> 0 for a fillet", unit="m")
    L = g.side_length_m
    if corner == "A":
        comp, axis_dir = 1, np.array([-1.0, 0.0])
    elif corner == "B":
        comp, axis_dir = 0, np.array([0.0, 1.0])
    else:
        raise InputError("corner", corner, "A or B")
    nsx, nsy = (float(v) for v in side_frames(g).normal[0])
    edge = _edge_at(g)

    def centre(tau: float) -> tuple[np.ndarray, np.ndarray]:
        qx, qy, tx, ty = edge(tau)
        norm = math.hypot(tx, ty)
        mx, my = ty / norm, -tx / norm  # a unit normal of the edge, turned into the opening (to the centre)
        if mx * nsx + my * nsy > 0:
            mx, my = -mx, -my
        return np.array([qx, qy]), np.array([qx + r * mx, qy + r * my])

    tau = tangent_tau(g, corner, r)
    if not g.is_uniform:
        fl = g.taper_length_fraction * L
        inside = tau < fl if corner == "A" else tau > L - fl
        if not inside:
            raise InputError(
                "geometry.fillet_radius_mm", r * 1e3,
                f"a fillet whose tangent point lies within the taper zone: at corner {corner} it lies "
                f"{min(tau, L - tau) * 1e3:.4g} mm from the corner, beyond the taper's {fl * 1e3:.4g} mm "
                "(a smaller radius or a longer taper)", unit="mm")
    q, c = centre(tau)
    c = c.copy()
    c[comp] = 0.0
    th_t = math.atan2(q[1] - c[1], q[0] - c[0])
    th_a = math.atan2(axis_dir[1], axis_dir[0])
    if th_a - th_t > math.pi:  # the short way round
        th_a -= 2.0 * math.pi
    elif th_t - th_a > math.pi:
        th_a += 2.0 * math.pi
    return InnerFillet(corner, r, c, float(tau), q, th_t, th_a)


def inner_fillets(obj: Design | RhombusGeometry) -> tuple[InnerFillet, InnerFillet] | None:
    """The half arcs at A and B of side AB, or None for sharp inner corners (r = 0)."""
    g = as_geometry(obj)
    if g.fillet_radius_m == 0.0:
        return None
    return inner_fillet(g, "A"), inner_fillet(g, "B")


def _edge_samples(g: RhombusGeometry, t0: float, t1: float, n_taper: int) -> np.ndarray:
    """Distances from A (ascending, t0 and t1 included) sampling side AB's inner edge between t0 and t1:
    the taper ends, and ``n_taper`` points per taper zone when the taper is curved (p != 1), spaced as
    :func:`~vsu.design.rhombus.geometry.outer_profile` spaces them."""
    L = g.side_length_m
    pts = [t0, t1]
    if not g.is_uniform:
        fl = g.taper_length_fraction * L
        pts += [fl, L - fl]
        if g.taper_exponent != 1.0:
            z = taper_zone(g, n_taper) * L
            pts += list(z) + list(L - z)
    return np.unique(np.clip(np.array(pts), t0, t1))


def _mirror_ring(ab: np.ndarray) -> np.ndarray:
    """Side AB's inner boundary (from the AC axis to the BD axis) mirrored into the closed clockwise ring."""
    bc = (ab * [-1.0, 1.0])[::-1]
    cd = ab * [-1.0, -1.0]
    da = (ab * [1.0, -1.0])[::-1]
    return np.vstack([ab, bc[1:], cd[1:], da[1:-1]])


def filleted_inner_profile(obj: Design | RhombusGeometry, n_taper: int = 64, n_arc: int = 24) -> np.ndarray:
    """The inner opening with filleted corners, clockwise like :func:`~vsu.design.geometry.inner_profile`,
    shape (m, 2) [m]; each half arc by ``n_arc`` chords (the sharp opening when r = 0)."""
    g = as_geometry(obj)
    arcs = inner_fillets(g)
    if arcs is None:
        return inner_profile(g, n_taper)
    fa, fb = arcs
    arc_a = fa.arc_point(np.linspace(1.0, 0.0, n_arc + 1))  # from the diagonal to the tangent point
    q = _edge(g, _edge_samples(g, fa.tangent_tau_m, fb.tangent_tau_m, n_taper))
    arc_b = fb.arc_point(np.linspace(0.0, 1.0, n_arc + 1))
    ab = np.vstack([arc_a, q[1:-1], arc_b])
    return _mirror_ring(ab)


def filleted_profile_polygons(obj: Design | RhombusGeometry, n_taper: int = 64, n_arc: int = 24
                              ) -> tuple[np.ndarray, np.ndarray]:
    """(outer boundary CCW, filleted inner opening CW), shapes (n, 2), (m, 2) [m]."""
    return outer_profile(obj, n_taper), filleted_inner_profile(obj, n_taper, n_arc)


def _half_fillet_area(g: RhombusGeometry, fil: InnerFillet, t_star: float) -> float:
    """Area between the sharp corner and the half arc: the loop meeting point V -> (inner edge) -> tangent
    point T -> (arc) -> root P -> (diagonal) -> V, by Green's theorem A = 1/2 closed-integral(x dy - y dx)
    [m^2].

    The edge part is integrated by adaptive quadrature to round-off (exact for straight edges); the arc
    part in closed form: for x = c_x + r cos(th), y = c_y + r sin(th), the integral of x dy - y dx from th_1
    to th_2 is ``r^2 (th_2 - th_1) + r c_x (sin th_2 - sin th_1) - r c_y (cos th_2 - cos th_1)``.
    """
    from scipy import integrate

    edge_at = _edge_at(g)

    def integrand(tau: float) -> float:  # x dy - y dx on the inner edge Q(tau)
        qx, qy, tx, ty = edge_at(tau)
        return qx * ty - qy * tx

    a, b = sorted((t_star, fil.tangent_tau_m))
    vx, vy, _, _ = edge_at(t_star)
    if g.is_uniform or g.taper_exponent == 1.0:  # a straight edge (within one zone): x1 y2 - x2 y1
        tx_, ty_, _, _ = edge_at(fil.tangent_tau_m)
        edge = vx * ty_ - tx_ * vy
    else:
        edge, _ = integrate.quad(integrand, a, b, epsabs=0.0, epsrel=1e-13, limit=200)
        if fil.tangent_tau_m < t_star:
            edge = -edge
    r, (cx, cy) = fil.radius_m, fil.centre
    t1, t2 = fil.theta_tangent, fil.theta_axis
    arc = r * r * (t2 - t1) + r * cx * (math.sin(t2) - math.sin(t1)) - r * cy * (math.cos(t2) - math.cos(t1))
    p = fil.root_point
    closing = p[0] * vy - vx * p[1]  # the straight segment P -> V
    return abs(0.5 * (edge + arc + closing))


def fillet_area_added(obj: Design | RhombusGeometry) -> float:
    """Material the fillets add to the sharp profile, all eight half arcs [m^2] (0 when r = 0)."""
    g = as_geometry(obj)
    arcs = inner_fillets(g)
    if arcs is None:
        return 0.0
    L = g.side_length_m
    s_in = inner_meeting_positions(g)[0]
    fa, fb = arcs
    return 4.0 * (_half_fillet_area(g, fa, s_in[0] * L) + _half_fillet_area(g, fb, s_in[1] * L))


def filleted_profile_area(obj: Design | RhombusGeometry) -> float:
    """Exact area of the profile with its fillets [m^2]: :func:`~vsu.design.geometry.profile_area` plus
    :func:`fillet_area_added`."""
    g = as_geometry(obj)
    return profile_area(g) + fillet_area_added(g)


def filleted_volume(obj: Design | RhombusGeometry) -> float:
    """Exact volume of the flexure with its fillets, area times width [m^3]."""
    return _filleted_volume(as_geometry(obj))


@functools.lru_cache(maxsize=512)
def _filleted_volume(g: RhombusGeometry) -> float:
    """:func:`filleted_volume` of a geometry, cached (every characterisation reports it)."""
    return filleted_profile_area(g) * g.width_m
