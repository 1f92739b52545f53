"""Richardson extrapolation over nested meshes: a quantity computed on a mesh of element size h and on the
same mesh with every element halved (h/2) converges as ``q(h) = q + C h^p + ...``, so
``q ~ q(h/2) + (q(h/2) - q(h)) / (2^p - 1)``.

The corotational Euler-Bernoulli beam converges with order p = 2 (``tests/test_fem_solvers.py``, the
characterisation's mesh test). What the extrapolation leaves is estimated from a third, coarser mesh
(h, h/2, h/4): the two extrapolations ``R(h, h/2)`` and ``R(h/2, h/4)`` differ by the remainder's term, of
order :data:`REMAINDER_ORDER` or higher, so ``|R(h/2, h/4) - R(h, h/2)| / (2^3 - 1)`` estimates the error of
the finer one (measured on six shipped designs, 16/32/64 elements per side, against 256/512: 0.95..2 times
the actual error; docs/discretisation.md). With two meshes only, the estimate is ``|q(h/2) - q(h)| /
(2^p - 1)``: the fine mesh's own error, which the extrapolation removes, a bound on what remains (10 to
600 times the actual error on the same designs).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ORDER", "REMAINDER_ORDER", "Extrapolation", "richardson", "remainder_error"]

#: convergence order of the beam element in the mesh size
ORDER = 2
#: the order assumed for what the extrapolation leaves (measured 3.3..4 on the shipped designs)
REMAINDER_ORDER = 3


def richardson(coarse, fine, order: int = ORDER, ratio: float = 2.0):
    """Extrapolate ``fine`` (element size h / ratio) and ``coarse`` (element size h) to h -> 0.

    Parameters
    ----------
    coarse, fine : float or array_like
        The same quantity on both meshes.
    order : int
        Convergence order p.
    ratio : float
        Element size of the coarse mesh over that of the fine one.

    Returns
    -------
    (value, error) : ndarray (or float), same shape as ``fine``
        The extrapolated value and the error estimate ``|fine - coarse| / (ratio^p - 1)``.
    """
    c = np.asarray(coarse, dtype=float)
    f = np.asarray(fine, dtype=float)
    step = (f - c) / (ratio**order - 1.0)
    value, error = f + step, np.abs(step)
    if value.ndim == 0:
        return float(value), float(error)
    return value, error


def remainder_error(coarse_extrapolated, fine_extrapolated, order: int = REMAINDER_ORDER,
                    ratio: float = 2.0):
    """The error estimate of ``fine_extrapolated`` = R(h/2, h/4) from ``coarse_extrapolated`` = R(h, h/2):
    ``|fine - coarse| / (ratio^order - 1)``."""
    c = np.asarray(coarse_extrapolated, dtype=float)
    f = np.asarray(fine_extrapolated, dtype=float)
    out = np.abs(f - c) / (ratio**order - 1.0)
    return float(out) if out.ndim == 0 else out


@dataclass(frozen=True, eq=False)
class Extrapolation:
    """How an extrapolated characterisation was obtained, with its error estimates.

    Attributes
    ----------
    order : int
        Convergence order assumed (2).
    elements_per_side : (int, int)
        The two meshes extrapolated from, coarse and fine (the fine one bisects every element of the coarse
        one).
    stiffness_error_N_per_m, elongation_error_m, max_stress_error_Pa : ndarray, shape (k,)
        Error estimates of the extrapolated values at the requested loads [N/m, m, Pa] (:attr:`estimate`
        says how they were obtained).
    estimate_elements_per_side : int or None
        The third, coarsest mesh the estimates come from (:func:`remainder_error`); None: two meshes only,
        and the estimates are the fine mesh's own error (:func:`richardson`), a bound.
    """

    order: int
    elements_per_side: tuple[int, int]
    stiffness_error_N_per_m: np.ndarray
    elongation_error_m: np.ndarray
    max_stress_error_Pa: np.ndarray
    estimate_elements_per_side: int | None = None

    @property
    def estimate(self) -> str:
        """How the error estimates were obtained, in words."""
        c, f = self.elements_per_side
        if self.estimate_elements_per_side is None:
            return (f"the {f}-element mesh's own error |q({f}) - q({c})| / {2 ** self.order - 1} (a bound on "
                    "what the extrapolation leaves)")
        e = self.estimate_elements_per_side
        return (f"|R({c}, {f}) - R({e}, {c})| / {2 ** REMAINDER_ORDER - 1}: the extrapolations from "
                f"{c}/{f} and {e}/{c} elements per side")
