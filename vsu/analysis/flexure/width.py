"""The width effect: a side of finite width b with free edges against the plane-strain beam (Searle 1908,
Ashwell 1950): Ashwell's closed form for a long uniformly bent strip (:func:`ashwell_phi`) and the plate-strip
correction of a characterisation (:func:`width_correction`, the strip in :mod:`.strip`), with its measured
validity range (:data:`VALIDITY`). The model, its validation against 3D runs and its cost are in
docs/notes/corner-offsets-and-width.md. SI units.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from fem.assembly import COROTATIONAL_MIN_ROTATION
from fem.banded import factor_workspace
from fem.errors import ConvergenceError, FemError, SingularStiffnessError
from fem.solvers import solve_load_control
from fem.solvers.newton import Iterate, Workspace
from fem.solvers.system import System
from fem.solvers.tolerances import Tolerances

from ...design.mesh import build_mesh
from ...design.model import WIDTH_MODELS
from ...errors import AnalysisError, InputError
from .strip import PlateStrip
from .strip_kernels import (
    FP_BEAM_FAILED,
    FP_CONVERGED,
    FP_NO_FIXED_POINT,
    FP_STRIP_SINGULAR,
    BeamLoads,
    beam_newton,
    fixed_point,
    tangent_elongation,
)

__all__ = ["ashwell_phi", "ashwell_lambda", "searle_beta", "PlateStrip", "geometric_validity",
           "out_of_range_warning", "out_of_range_band", "width_ratios", "within_validity", "VALIDITY_TEXT",
           "WidthCorrection", "width_correction", "WIDTH_MODELS", "VALIDITY", "DEFAULT_TOLERANCE",
           "width_ratios_on_levels"]

#: the measured validity range: (b/L), (b/h), (beta at the most curved element), worst |k error| [%]
VALIDITY = {"width_over_length": (0.089, 2.15), "width_over_thickness": (13.5, 325.0),
            "searle_beta": (0.65, 1150.0), "max_error_percent": 0.25}
#: what the validity range says
VALIDITY_TEXT = (f"plate-strip width model (Searle 1908, Ashwell 1950): within "
                 f"{VALIDITY['max_error_percent']:g} % of 3D free-edge continuum runs for b/L "
                 f"{VALIDITY['width_over_length'][0]:g}.."
                 f"{VALIDITY['width_over_length'][1]:g}, b/h {VALIDITY['width_over_thickness'][0]:g}.."
                 f"{VALIDITY['width_over_thickness'][1]:g}, Searle beta {VALIDITY['searle_beta'][0]:g}.."
                 f"{VALIDITY['searle_beta'][1]:g}")
#: the fixed point stops when Delta M changes by less than this fraction of the largest moment
DEFAULT_TOLERANCE = 1e-6
#: iterations of the fixed point at most
MAX_ITERATIONS = 40
#: Newton corrections of the beam per iteration of the fixed point (its last solve converges; 0: each)
INNER_CORRECTIONS = 1
#: the coupled tangent's iteration stops when d delta / dt changes by less than this fraction, or fails
#: after TANGENT_MAX strip derivatives
TANGENT_RTOL, TANGENT_MAX = 1e-8, 16
#: the nodes of :func:`width_ratios_on_levels`: 0, t_min / 3, 2 t_min / 3, then t_min + j (t_max - t_min) / 8
NODE_STEPS = (0, 1, 3, 6, 8)
_TOLERANCES = Tolerances()  # Newton's of the fixed point (fem's defaults)
_LAMBDA_ASYMPTOTIC = 18.0  # phi = 3/(4 lambda) beyond: the error e^(-2 lambda) is below 1e-15


def ashwell_phi(lam) -> np.ndarray:
    """Ashwell's phi(lambda) = (1 / (2 lambda)) int_{-lambda}^{lambda} F^2 d eta, F = w'' / (nu kappa).

    Closed form (F = P cosh eta cos eta + Q sinh eta sin eta, F(lambda) = 1, F'(lambda) = 0): with
    s, c, sn, cs = sinh, cosh, sin, cos of 2 lambda and Delta = (sn + s) / 2, P = (cosh l sin l + sinh l
    cos l) / Delta, Q = (cosh l sin l - sinh l cos l) / Delta, and the integrals of cosh^2 cos^2, sinh^2
    sin^2 and their product over [0, lambda]. The series 1 - (8/45) lambda^4 below 1e-3, 3 / (4 lambda)
    above 18.
    """
    lam = np.atleast_1d(np.asarray(lam, float))
    out = np.empty_like(lam)
    big, tiny = lam > _LAMBDA_ASYMPTOTIC, lam < 1e-3
    out[big] = 0.75 / lam[big]
    out[tiny] = 1.0 - (8.0 / 45.0) * lam[tiny] ** 4
    m = ~big & ~tiny
    x = lam[m]
    ch, sh, c1, s1 = np.cosh(x), np.sinh(x), np.cos(x), np.sin(x)
    s, c, sn, cs = np.sinh(2 * x), np.cosh(2 * x), np.sin(2 * x), np.cos(2 * x)
    delta = (sn + s) / 2.0
    p, q = (ch * s1 + sh * c1) / delta, (ch * s1 - sh * c1) / delta
    icc = (x + s / 2 + sn / 2 + (s * cs + c * sn) / 4) / 4
    iss = (s / 2 - x + sn / 2 - (s * cs + c * sn) / 4) / 4
    ics = (c * sn - s * cs) / 16
    out[m] = (p * p * icc + 2 * p * q * ics + q * q * iss) / x
    return out


def ashwell_lambda(beta, nu: float) -> np.ndarray:
    """lambda = (3 (1 - nu^2))^(1/4) sqrt(beta) / 2 from Searle's beta = b^2 / (R h)."""
    return (3.0 * (1.0 - nu * nu)) ** 0.25 * np.sqrt(np.asarray(beta, float)) / 2.0


def searle_beta(width_m: float, thickness_m, curvature_per_m) -> np.ndarray:
    """Searle's parameter beta = b^2 / (R h) = b^2 |kappa| / h."""
    return width_m**2 * np.abs(np.asarray(curvature_per_m, float)) / np.asarray(thickness_m, float)


@dataclass(frozen=True, eq=False)
class WidthCorrection:
    """k and delta at the report loads with and without the width effect (SI; ``correction`` fractions).

    ``stiffness_N_per_m`` / ``elongation_m`` are the characterisation's (plane strain); the ``*_width``
    arrays include the width effect; ``searle_beta`` is at the most curved element; ``within_validity``
    says whether the design and load lie in :data:`VALIDITY`.
    """

    model: str
    force_N: np.ndarray
    stiffness_N_per_m: np.ndarray
    stiffness_width_N_per_m: np.ndarray
    elongation_m: np.ndarray
    elongation_width_m: np.ndarray
    searle_beta: np.ndarray
    within_validity: np.ndarray
    width_over_length: float
    width_over_thickness: float
    tolerance: float
    iterations: int
    seconds: float

    @property
    def correction(self) -> np.ndarray:
        """k_width / k - 1 at each report load [-]."""
        return self.stiffness_width_N_per_m / self.stiffness_N_per_m - 1.0

    @property
    def validity_text(self) -> str:
        return VALIDITY_TEXT

    def warning(self, label: str) -> str | None:
        """A sentence when some load lies outside the validated range; None otherwise."""
        if self.within_validity.all():
            return None
        bad = ", ".join(f"{t:g}" for t in self.force_N[~self.within_validity])
        return (f"{label}: the width correction at {bad} N is outside its validated range (b/L "
                f"{self.width_over_length:.3g}, b/h {self.width_over_thickness:.3g}; {self.validity_text})")


def _strip_of(design, mesh) -> tuple[PlateStrip, np.ndarray]:
    """The strip of a design's flexible length on a mesh's stations, and each x Gauss point's element (the
    set-up is cached: a report or a test characterises the same design many times)."""
    strip, gauss_el = _cached_strip(design.geometry, design.material.youngs_modulus_Pa,
                                    design.material.poisson_ratio, tuple(np.asarray(mesh.s, float).tolist()))
    strip.reset()  # no factorisation carried over from another solve: the same numbers every time
    return strip, gauss_el


@functools.lru_cache(maxsize=32)
def _cached_strip(g, youngs_modulus_Pa, poisson_ratio, stations) -> tuple[PlateStrip, np.ndarray]:
    s = np.asarray(stations, float)
    L = g.side_length_m
    x_mid = 0.5 * (s[1:] + s[:-1]) * L - s[0] * L

    def thickness(x):
        return g.thickness_at(np.clip(s[0] + np.asarray(x, float) / L, 0.0, 1.0))

    strip = PlateStrip((s[-1] - s[0]) * L, g.width_m, thickness, youngs_modulus_Pa, poisson_ratio, x_mid)
    edges = np.r_[0.0, 0.5 * (x_mid[1:] + x_mid[:-1]), (s[-1] - s[0]) * L]
    return strip, np.clip(np.searchsorted(edges, strip.X.x) - 1, 0, x_mid.size - 1)


class _Beam:
    """The quarter beam under tension t plus the strip's extra element moments dm (self-equilibrated nodal
    moments): the plain path by load control, the fixed point with the strip by
    :func:`~vsu.analysis.flexure.strip_kernels.fixed_point` (Newton from the state of a nearby load)."""

    def __init__(self, mesh):
        self.mesh, self.model = mesh, mesh.model
        self.system = system = System(mesh.model)
        asm = system.asm
        rot = asm.eq.reshape(-1, 3)[:, 2]
        el = self.model.elements
        self.eq0, self.eq1 = rot[el[:, 0]].astype(np.int64), rot[el[:, 1]].astype(np.int64)
        self.EI = np.ascontiguousarray(self.model.EI, dtype=float) * np.ones(el.shape[0])
        n, m = self.model.n_dofs, el.shape[0]
        #: delta = elongation . u (the mesh's elongation is linear in the displacements)
        self.elongation = mesh.elongations(np.eye(n).reshape(n, -1, 3))
        self.elongation_eq = np.ascontiguousarray(self.elongation[asm.dof_of_eq])
        self.F_ref = np.ascontiguousarray(system.F_ref_eq, dtype=float)
        self.zero = np.zeros(el.shape[0])
        U, W, L, piv = factor_workspace(asm.n_eq, asm.bandwidth)
        tol = _TOLERANCES
        #: Newton solves and residual evaluations of the fixed points
        self.count = np.zeros(2, dtype=np.int64)
        self.work = Workspace(np.empty(n), np.empty((asm.n_eq, asm.bandwidth + 1)), np.empty((m, 3)),
                              np.empty(n if system.has_prescribed else 0), np.empty(asm.n_eq), U, W, L, piv,
                              np.empty(tol.max_iter + 1))

    def plain(self, levels):
        """The plane-strain states at the tensions ``levels`` (ascending): one load path."""
        return solve_load_control(self.model, levels).states

    def read(self, state):
        """(delta, signed curvature of every element) of a state."""
        q = state.q
        return self.mesh.elongation(state.u), (q[:, 2] - q[:, 1]) / (2.0 * self.model.EI)

    def loads(self, t: float) -> BeamLoads:
        """The fixed point's beam under the tension t."""
        tol, system = _TOLERANCES, self.system
        return BeamLoads(system.asm.to_eq(t * system.F_ref), self.eq0, self.eq1, system.P_kernel, self.EI,
                         tol.rtol, tol.utol, tol.max_iter, COROTATIONAL_MIN_ROTATION, self.count)


def _iterate(state) -> Iterate:
    """A state's displacements and element state as the (new) arrays the compiled Newton updates."""
    return Iterate(np.array(state.u, float).reshape(-1), np.array(state.chord, float),
                   np.array(state.stretch, float), np.array(state.psi, float),
                   np.array(state.theta_local, float))


def _fixed_point(beam, strip, gauss_el, t, it, dm, tol, max_iter=40):
    """(delta with the width, iterations) at tension t from the iterate ``it`` and the element moments
    ``dm`` (nan: the strip's at ``it``, whose local forces are then in ``beam.work.q``), both updated in
    place to the fixed point."""
    outcome, its = fixed_point(beam.system.asm.arrays, beam.loads(t), strip.arrays, strip.work, gauss_el, it,
                               beam.work, dm, tol, max_iter, INNER_CORRECTIONS)
    if outcome == FP_BEAM_FAILED:
        raise ConvergenceError(f"warm start at t = {t:g} N: no convergence within {_TOLERANCES.max_iter} "
                               f"corrections", math.nan)
    if outcome == FP_STRIP_SINGULAR:
        strip.reset()
        raise SingularStiffnessError("plate strip: the matrix is not positive definite")
    if outcome == FP_NO_FIXED_POINT:
        raise AnalysisError(f"width model: no fixed point at t = {t:g} N within {max_iter} iterations")
    return float(beam.elongation @ it.u), its


def geometric_validity(design) -> tuple[float, float, bool]:
    """(b/L, b/h, whether both lie in :data:`VALIDITY`) of a design: checked before a characterisation."""
    g, v = design.geometry, VALIDITY
    b_l, b_h = g.width_m / g.side_length_m, g.width_m / g.thickness_m
    ok = ((v["width_over_length"][0] <= b_l <= v["width_over_length"][1])
          and (v["width_over_thickness"][0] <= b_h <= v["width_over_thickness"][1]))
    return b_l, b_h, ok


def out_of_range_warning(design, label: str, beta=None) -> str:
    """Why ``design`` gets the plane-strain beam, and the band its part's k may lie in around it."""
    b_l, b_h, _ = geometric_validity(design)
    what = f"b/L {b_l:.3g}, b/h {b_h:.3g}"
    if beta is not None:
        what += f", Searle beta up to {np.max(beta):.3g}"
    return (f"{label}: outside the width model's validated range ({what}; {VALIDITY_TEXT}): the "
            f"plane-strain beam is reported; {out_of_range_band(design)}")


def out_of_range_band(design) -> str:
    """The band, in words, the part's k may lie in around the plane-strain beam outside the width model's
    range (the end of :func:`out_of_range_warning`)."""
    nu = design.material.poisson_ratio
    return (f"the part's k may lie from {-100 * nu * nu:.1f} % (a narrow strip, E instead of E / (1 - nu^2)) "
            f"to +1 % (wide strips, measured) of it")


def width_ratios(design, mesh, loads, tolerance: float = DEFAULT_TOLERANCE):
    """k_width / k and delta_width / delta of the quarter beam ``mesh`` at the tensions ``loads`` (>= 0)
    [-], Searle's beta at the most curved element, and the fixed point's iterations.

    At each load t the beam is solved with the plate strip's Delta M as self-equilibrated element moments,
    iterated to a fixed point (Delta M changing by less than ``tolerance`` of the largest moment); k's ratio
    is that of the tangents d delta / dt of the plane-strain beam and of the coupled beam-strip system
    there (:func:`~vsu.analysis.flexure.strip_kernels.tangent_elongation`: the beam's factor and the
    strip's derivative), delta's that of the two states. At zero load both are the tangents' ratio (the
    limit of delta's ratio), the strip linear in the curvature.
    """
    strip, gauss_el = _strip_of(design, mesh)
    force = np.ascontiguousarray(loads, dtype=float)
    h = mesh.h_end.mean(axis=1)
    out = np.empty((force.size, 4))
    try:
        beam = _Beam(mesh)
        if beam.system.has_prescribed:  # pragma: no cover - the quarter model is load-driven
            raise AnalysisError("width model: a quarter beam with prescribed displacements")
        plain = beam.plain(force)
        its = 0
        for i, t in enumerate(force):
            outcome, n = _node(beam, strip, gauss_el, t, plain[i], tolerance, out[i])
            its += n
            if outcome != FP_CONVERGED:
                _failed(design, outcome, t, strip)
    except FemError as exc:
        raise AnalysisError(f"{design.name}: width model: FE solve failed: {exc}") from exc
    d0, dw, k0, kw = out.T
    kr = k0 / kw
    dr = np.where(force > 0, dw / np.where(force > 0, d0, 1.0), kw / k0)
    beta = np.array([np.max(searle_beta(design.geometry.width_m, h, beam.read(s)[1])) for s in plain])
    return kr, dr, beta, int(its)


def _node(beam, strip, gauss_el, t, state, tolerance, out):
    """At tension t from the plane-strain ``state``: (delta, delta with the strip, their tangents d delta /
    dt) into ``out``; returns (outcome, the fixed point's iterations). A compiled call each (one compiled
    call for all nodes would recompile the fixed point inside it: some 20 s more once per environment)."""
    arrays, bl, sa, sw, work = beam.system.asm.arrays, beam.loads(t), strip.arrays, strip.work, beam.work
    F, e = beam.F_ref, beam.elongation_eq
    it = _iterate(state)
    out[0] = beam.elongation @ it.u
    beam_newton(arrays, bl, beam.zero, it, work, 0)  # the plane-strain tangent at the plain state
    out[2], _, outcome = tangent_elongation(arrays, bl, sa, sw, gauss_el, work, F, e, False, TANGENT_RTOL,
                                            TANGENT_MAX)
    if outcome != FP_CONVERGED:
        return outcome, 0
    work.q[:] = state.q
    strip.reset()  # a new load: factorised at its start (refining the last load's factor stalls)
    dm = np.full(beam.EI.size, np.nan)
    outcome, its = fixed_point(arrays, bl, sa, sw, gauss_el, it, work, dm, tolerance, MAX_ITERATIONS,
                               INNER_CORRECTIONS)
    if outcome != FP_CONVERGED:
        return outcome, its
    out[1] = beam.elongation @ it.u
    out[3], _, outcome = tangent_elongation(arrays, bl, sa, sw, gauss_el, work, F, e, True, TANGENT_RTOL,
                                            TANGENT_MAX)
    return outcome, its


def _failed(design, outcome, t, strip):
    """Raise the error of a failed width node (:func:`_node`: its fixed point or its tangent) at tension t."""
    if outcome == FP_BEAM_FAILED:
        raise AnalysisError(f"{design.name}: width model: FE solve failed: no convergence of the beam at "
                            f"t = {t:g} N within {_TOLERANCES.max_iter} corrections")
    if outcome == FP_STRIP_SINGULAR:
        strip.reset()
        raise AnalysisError(f"{design.name}: width model: FE solve failed: plate strip: the matrix is not "
                            f"positive definite")
    raise AnalysisError(f"{design.name}: width model: no fixed point at t = {t:g} N within "
                        f"{MAX_ITERATIONS} iterations (or no tangent within {TANGENT_MAX} strip derivatives)")


def width_ratios_on_levels(design, mesh, levels, t_min: float, tolerance: float = DEFAULT_TOLERANCE):
    """:func:`width_ratios` at every load of ``levels`` (>= 0, ascending, up to t_max), solved at 8 nodes
    (0, t_min / 3, 2 t_min / 3, t_min + {1, 3, 6, 8} (t_max - t_min) / 8) and interpolated between them
    by a not-a-knot cubic spline in sqrt(t). Measured at the paper's loads (64 elements per side, the
    reference and six variants) against the ratios solved at every level and between them (100..900 N,
    50 N apart): within 9.3e-6 in k and delta (7 nodes: 6.5e-5). With 8 levels or fewer, each is
    solved."""
    from scipy.interpolate import CubicSpline

    levels = np.asarray(levels, float)
    t_max = float(levels.max())
    if levels.size <= 8:
        nodes = levels.copy()
    else:
        nodes = np.r_[0.0, t_min / 3.0, 2.0 * t_min / 3.0,
                      t_min + (t_max - t_min) * np.asarray(NODE_STEPS, float) / 8.0]
    kr, dr, beta, its = width_ratios(design, mesh, nodes, tolerance)
    if levels.size <= 8:
        return kr, dr, beta, its
    out = CubicSpline(np.sqrt(nodes), np.column_stack([kr, dr, beta]))(np.sqrt(levels))  # one set-up
    return out[:, 0], out[:, 1], out[:, 2], its


def within_validity(design, beta) -> np.ndarray:
    """Per load: the design's b/L and b/h and Searle's ``beta`` there lie in :data:`VALIDITY`."""
    v, beta = VALIDITY, np.asarray(beta, float)
    return geometric_validity(design)[2] & (beta >= v["searle_beta"][0]) & (beta <= v["searle_beta"][1])


def width_correction(result, tolerance: float = DEFAULT_TOLERANCE) -> WidthCorrection:
    """The plate-strip width correction of a characterisation at its report loads: the one it includes
    (``result.width``), or for a plane-strain one (``width_model="none"``) :func:`width_ratios` on its design
    and elements per side applied to its condensed k and its delta (the result is not changed)."""
    import time

    if getattr(result, "width", None) is not None:  # the characterisation included it already
        return result.width
    design = result.design
    if design.section_modulus_used != "plate":
        raise InputError("width_model", "plate-strip", "a plate section (width/thickness >= 10, "
                         "section_modulus plate or auto): the width model corrects the plane-strain beam")
    if not (isinstance(tolerance, float) and 1e-12 <= tolerance <= 1e-3):
        raise InputError("width_tolerance", tolerance, "a number in [1e-12, 1e-3]")
    t0 = time.perf_counter()
    mesh = build_mesh(design, result.elements_per_side, "quarter")
    kr, dr, beta, its = width_ratios(design, mesh, result.force_N, tolerance)
    b_l, b_h, _ = geometric_validity(design)
    k, d = result.stiffness_N_per_m, result.elongation_m
    return WidthCorrection("plate-strip", np.asarray(result.force_N, float), k.copy(), k * kr, d.copy(),
                           d * dr, beta, within_validity(design, beta), b_l, b_h, tolerance, its,
                           round(time.perf_counter() - t0, 6))
