"""Where ``vsu design``'s search starts: a design of the requested material and number of units in series
scaled from the base design (the reference) by the rhombus's first-order mechanics.

Each side of a rhombus pulled along its diagonal is a beam of length L at the half-angle a to the wire,
bending under the transverse share of the tension and stiffened by the axial share. To first order its
stiffness is k(t) = E I / (L^3 sin^2 a) G(t L^2 cos a / (E I)) (Euler-Bernoulli: a fixed-guided beam's
transverse stiffness 12 E I / L^3, the elongation the transverse deflection x sin a; the axial share
t cos a in the beam-column parameter t cos a L^2 / (E I)). A
stack of n units must give n x the target law with one unit, at the same tension: the amplitude
E I / (L^3 sin^2 a) x n with G's argument kept, i.e. L sin^2 a / cos a / n and E I / (L^2 cos a) kept.
The side is made as long as the envelope allows (the bending stress at a given stiffness falls with L),
the width the process's widest (the stress falls with it at a given E I), the thickness then from E I.
"""

from __future__ import annotations

import math

import numpy as np

from ...design.model import Design
from ...design.requirement import Requirement
from .parameters import parameter_value

__all__ = ["physics_start", "ENVELOPE_MARGIN"]

#: the start aims this fraction inside the envelope along the wire
ENVELOPE_MARGIN = 0.02


def _shape(a: float) -> float:
    """sin^2 a / cos a: the half-angle's share of a side's compliance along the wire (module docstring)."""
    return math.sin(a) ** 2 / math.cos(a)


def _angle_and_length(req: Requirement, units: int, x: dict, lo: dict, hi: dict) -> tuple[float, float]:
    """The half-angle [rad] and side length [mm] with L sin^2 a / cos a = the base's / (n / n_base) and L
    as long as the unit's box along the wire allows (2 (L cos a + h_c / (2 sin a)), the mitred corners of
    :attr:`~vsu.design.rhombus.shape.RhombusGeometry.envelope_m`), a within its bounds."""
    target = x["side_length_mm"] * _shape(math.radians(x["half_angle_deg"])) * x["units"] / units
    room = min(req.envelope.per_unit_m[0], req.envelope.along_wire_m / units) * 1e3 * (1 - ENVELOPE_MARGIN)
    hc = x["thickness_mm"] * x["corner_thickness_ratio"]

    def longest(a):
        return min(max((room / 2 - hc / (2 * math.sin(a))) / math.cos(a), lo["side_length_mm"]),
                   hi["side_length_mm"])

    a_lo, a_hi = (math.radians(v) for v in (lo["half_angle_deg"] * 1.01, hi["half_angle_deg"] * 0.99))
    if longest(a_lo) * _shape(a_lo) >= target:  # even the smallest angle is too compliant at full length
        return a_lo, target / _shape(a_lo)
    if longest(a_hi) * _shape(a_hi) <= target:
        return a_hi, longest(a_hi)
    for _ in range(60):  # L(a) sin^2 a / cos a rises with a: bisection
        mid = 0.5 * (a_lo + a_hi)
        a_lo, a_hi = (mid, a_hi) if longest(mid) * _shape(mid) < target else (a_lo, mid)
    a = 0.5 * (a_lo + a_hi)
    return a, longest(a)


def physics_start(req: Requirement, design: Design, base: Design, units: int, keys, lo, hi) -> np.ndarray:
    """The start of the search of ``design``'s material in ``units`` units in series (the free parameters
    ``keys`` in their units, within [lo, hi]), scaled from ``base`` (one unit, or a stack of them) by the
    first-order mechanics of the module docstring."""
    x = {k: parameter_value(base, k) for k in keys}
    x["units"] = getattr(base.geometry, "units_in_series", 1)
    lo, hi = dict(zip(keys, lo, strict=True)), dict(zip(keys, hi, strict=True))
    a0, length0 = math.radians(x["half_angle_deg"]), x["side_length_mm"]
    a, length = _angle_and_length(req, units, x, lo, hi)
    length = min(max(length, lo["side_length_mm"]), hi["side_length_mm"])
    # E I / (L^2 cos a) kept: w h^3 of the new material, the width the widest, then the thickness
    wh3 = (x["width_mm"] * x["thickness_mm"] ** 3 * base.material.youngs_modulus_Pa
           / design.material.youngs_modulus_Pa * (length ** 2 * math.cos(a)) / (length0 ** 2 * math.cos(a0)))
    w = hi["width_mm"]
    h = (wh3 / w) ** (1.0 / 3.0)
    if h < lo["thickness_mm"]:  # thinner than the process makes: the thinnest, narrower
        h = lo["thickness_mm"]
        w = min(max(wh3 / h ** 3, lo["width_mm"]), hi["width_mm"])
    x.update(half_angle_deg=math.degrees(a), side_length_mm=length, width_mm=w, thickness_mm=h)
    return np.clip(np.array([x[k] for k in keys], float), np.asarray(list(lo.values())),
                   np.asarray(list(hi.values())))
