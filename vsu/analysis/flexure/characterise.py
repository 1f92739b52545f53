"""Characterisation of a flexure: load it from 0 to t_max with the nonlinear FE solver and read off, at the
requested loads and on a dense curve, the AC elongation delta, the tangent stiffness k_v = dt/d(delta)
(condensed tangent, no finite differences), the peak stress and the safety factor against yield; then fit
eq. (1)'s quadratic law and measure linearity and range.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from fem.errors import ConvergenceError, FemError, ModelError
from fem.solvers import State, solve_load_control

from ...design.mesh import (
    DEFAULT_ELEMENTS_PER_SIDE,
    bisect_stations,
    build_mesh,
    check_elements_per_side,
    check_model,
    side_stations,
)
from ...design.model import Design
from ...design.resolve import as_design
from ...design.topology import TopologyMesh, topology_of
from ...errors import AnalysisError, InputError, NoConvergenceError
from ...paper import PAPER_LOADS_N
from ...units import from_si
from ..strength.safety import check_min_safety_factor
from ..strength.stress import section_state, stress_measure, von_mises_factor
from .conditioning import check_load_range, check_variation, singular_at_zero_load
from .events import event_error, stop_events
from .fit import (
    fit_quadratic,
    linearity,
    stiffness_range,
)
from .law import QuadraticLaw
from .levels import load_grids
from .result import CharacterisationResult, Curve, safety_factor
from .richardson import ORDER, Extrapolation, remainder_error, richardson
from .width import (
    DEFAULT_TOLERANCE,
    WIDTH_MODELS,
    WidthCorrection,
    geometric_validity,
    out_of_range_band,
    out_of_range_warning,
    width_ratios_on_levels,
    within_validity,
)

__all__ = ["CharacterisationResult", "characterise", "check_loads", "safety_factor", "law_of_design",
           "DENSE_POINTS", "MAX_LOADS"]

log = logging.getLogger(__name__)

#: points of the dense curve from 0 to t_max
DENSE_POINTS = 61
#: the topologies the plate-strip width model applies to (the others get the plane-strain beam)
WIDTH_TOPOLOGIES = ("rhombus", "rhombus_stack")
#: most report loads accepted (each is a converged load level of the FE path)
MAX_LOADS = 2000


def check_loads(loads, field="loads_N") -> tuple[float, ...]:
    """Validate report loads [N]: at least 3 distinct finite loads in the plausible range
    (:data:`vsu.analysis.flexure.conditioning.LOAD_RANGE_N`); returned sorted and unique."""
    arr = np.asarray(loads, dtype=float).reshape(-1)
    if arr.size < 3:
        raise InputError(field, arr.tolist(), "at least 3 loads (the quadratic fit needs 3 points)", unit="N")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise InputError(field, arr.tolist(), "finite loads > 0", unit="N")
    check_load_range(arr, field)
    arr = np.unique(arr)
    if arr.size > MAX_LOADS:
        raise InputError(field, f"{arr.size} loads", f"at most {MAX_LOADS} loads", unit="N")
    if arr.size < 3:
        raise InputError(field, arr.tolist(), "at least 3 distinct loads", unit="N")
    return tuple(float(t) for t in arr)


@dataclass(frozen=True, eq=False)
class _Path:
    """What one mesh's solve gives: the arrays at the requested loads and on the dense curve (SI)."""

    mesh: TopologyMesh
    k_req: np.ndarray
    d_req: np.ndarray
    s_req: np.ndarray
    stress_el: np.ndarray
    shapes: np.ndarray
    dense_d: np.ndarray
    dense_k: np.ndarray
    dense_s: np.ndarray
    k0: float
    energy: float
    solver: dict
    #: the width model's (plane-strain k and delta, k and delta ratios, Searle beta) at the report loads,
    #: its iterations and seconds; None without it
    width: tuple | None = None
    #: the width model's k and delta ratios at every solved level (for the other meshes of an
    #: extrapolation), or None
    ratios: tuple | None = None


def _solve_path(design: Design, mesh: TopologyMesh, loads: tuple[float, ...], t_max: float, dense_points: int,
                progress: Callable[[float], None] | None, width: bool | tuple = False,
                curve: bool = True) -> _Path:
    """Solve the load levels of one mesh and read the report loads and the dense curve off them.

    The solved levels are the report loads and :func:`vsu.analysis.flexure.levels.base_levels` (or the dense
    grid
    itself when it is no larger); the dense curve is interpolated from the base levels only, so that it
    does not depend on how the report loads are spaced: delta by quintic Hermite interpolation (value,
    slope 1/k_v, curvature -k_v'/k_v^2), k_v and the element forces by cubic splines (the peak stress is
    then taken at every dense point from the interpolated forces). ``width``: True solves the width
    model's ratios on this mesh, a (k ratios, delta ratios) pair at every level applies those. Without
    ``curve`` only the report loads' k, delta and stress (an extrapolation's error-estimate mesh): the dense
    curve, the stored energy and the shapes are None.
    """
    grids = load_grids(loads, t_max, dense_points)
    levels = grids.levels
    res, seconds = _solve_levels(design, mesh, levels, t_max, progress)

    k_all = mesh.stiffnesses(res.condensed)
    u_all = res.u
    d_all = mesh.elongations(u_all)
    idx = grids.loads_idx
    wd = ratios = None
    if width is True:  # the part's k and delta: the strip's ratios at every solved level, before the dense
        k_all, d_all, wd, ratios = _with_width(design, mesh, levels, idx, k_all, d_all)  # curve
    elif width:  # another mesh's ratios (mesh-insensitive: docs/discretisation.md)
        k_all, d_all = k_all * width[0], d_all * width[1]
    q_all = res.q
    N, M1, M2 = (np.ascontiguousarray(q_all[:, :, i]) for i in range(3))
    stress_el = mesh.peak_stress(N, M1, M2)  # (levels, m)
    s_all = stress_el.max(axis=1)
    dense_d = dense_k = dense_s = shapes = None
    energy = math.nan
    if curve:
        dense_d, dense_k, dense_s, energy = _dense_curve(grids, mesh, d_all, k_all, s_all, N, M1, M2)
        shapes = mesh.model.nodes[None, :, :] + u_all[idx, :, :2]
    solver = {"increments": int(res.increments), "iterations": int(res.iterations.sum()),
              "cuts": int(res.cuts), "levels": int(levels.size), "seconds": round(seconds, 6),
              "all_stable": bool(all(s.stable for s in res.states))}
    if log.isEnabledFor(logging.INFO):
        log.info("%s: %d levels, %d increments, %d iterations in %.1f ms", design.name, levels.size,
                 res.increments, res.iterations.sum(), from_si(seconds, "ms"))
    return _Path(mesh, k_all[idx], d_all[idx], s_all[idx], stress_el[idx], shapes, dense_d, dense_k, dense_s,
                 float(k_all[0]), energy, solver, wd, ratios)


def _dense_curve(grids, mesh: TopologyMesh, d_all, k_all, s_all, N, M1, M2):
    """The dense curve's (delta, k_v, peak stress) and the energy stored at t_max, from the solved levels
    (see :func:`_solve_path`)."""
    nodes_d, nodes_k = d_all[grids.nodes], k_all[grids.nodes]
    k_slope = grids.S @ nodes_k  # the not-a-knot cubic spline of k_v: its slopes at the nodes
    curvature = -k_slope / nodes_k**2
    inv_k = 1.0 / nodes_k
    if grids.solve_dense:
        didx = grids.dense_idx
        dense_d, dense_k, dense_s = d_all[didx], k_all[didx], s_all[didx]
    else:
        # k_v and the element forces by the spline, delta by quintic Hermite interpolation (slope 1/k_v,
        # curvature -k_v'/k_v^2); the peak stress at every dense point from the interpolated forces
        m = N.shape[1]
        nv = grids.nodes
        dense = grids.dense_of(np.concatenate([nodes_k[:, None], N[nv], M1[nv], M2[nv]], axis=1))
        dense_k = dense[:, 0]
        dense_s = mesh.peak_stress(dense[:, 1:1 + m], dense[:, 1 + m:1 + 2 * m],
                                   dense[:, 1 + 2 * m:]).max(axis=1)
        Q0, Q1, Q2 = grids.Q
        dense_d = Q0 @ nodes_d + Q1 @ inv_k + Q2 @ curvature
    # energy stored at t_max: integral of t d(delta) = t_max delta(t_max) - integral of delta dt, on the
    # quintic interpolant of delta
    w0, w1, w2 = grids.w
    t_end = grids.levels[grids.nodes[-1]]
    energy = float(t_end * nodes_d[-1] - (w0 @ nodes_d + w1 @ inv_k + w2 @ curvature))
    return dense_d, dense_k, dense_s, energy


def _solve_levels(design: Design, mesh: TopologyMesh, levels, t_max: float, progress):
    """The FE solve of ``mesh`` through ``levels``, solver trouble as the product's errors; (result,
    seconds)."""
    contact = mesh.contact()

    def _progress(state: State) -> None:
        progress(state.load_factor)

    events = stop_events(contact)  # the topology's contact, then instability
    t0 = time.perf_counter()
    try:
        res = solve_load_control(mesh.model, levels, condense_dofs=mesh.condense_dofs, events=events,
                                 callback=None if progress is None else _progress)
    except ConvergenceError as exc:
        raise NoConvergenceError(
            f"{design.name}: the FE solve did not converge beyond t = {exc.last_converged_load:.6g} N "
            f"(requested up to {t_max:.6g} N): {exc}") from exc
    except ModelError as exc:
        if exc.field != "supports":  # pragma: no cover - build_mesh makes valid models
            raise
        raise singular_at_zero_load(design, mesh.elements_per_side) from exc
    except FemError as exc:
        raise AnalysisError(f"{design.name}: FE solve failed: {exc}") from exc
    if res.status == "event":
        raise event_error(contact, res.event_name, res.event_state)
    return res, time.perf_counter() - t0


def _with_width(design: Design, mesh: TopologyMesh, levels, idx, k_all, d_all):
    """k and delta at every solved level with the plate strip's ratios, the width data of the report
    loads ``idx`` for :class:`_Path`, and the ratios at every level."""
    tw = time.perf_counter()
    wmesh = build_mesh(design, mesh.elements_per_side, "quarter")  # the strip's beam: the quarter model
    kr, dr, beta, its = width_ratios_on_levels(design, wmesh, levels, float(levels[idx].min()))
    wd = (k_all[idx].copy(), d_all[idx].copy(), kr[idx], dr[idx], beta[idx], its, time.perf_counter() - tw)
    return k_all * kr, d_all * dr, wd, (kr, dr)


_EXTRAPOLATED = ("k_req", "d_req", "s_req", "dense_d", "dense_k", "dense_s", "k0", "energy")


def _extrapolated(paths: list[_Path]) -> tuple[_Path, Extrapolation]:
    """The finest path with every quantity Richardson-extrapolated from the next coarser one (shapes and
    the stress profile along the side stay the finest mesh's); with three nested paths the coarsest gives
    the error estimates (:func:`~vsu.analysis.flexure.richardson.remainder_error`)."""
    coarse, fine = paths[-2], paths[-1]
    out, errors = {}, {}
    for f in _EXTRAPOLATED:
        out[f], errors[f] = richardson(getattr(coarse, f), getattr(fine, f))
    third = None
    if len(paths) == 3:
        third = paths[0].mesh.elements_per_side
        for f in ("k_req", "d_req", "s_req"):
            errors[f] = remainder_error(richardson(getattr(paths[0], f), getattr(coarse, f))[0], out[f])
    solver = {k: sum(p.solver[k] for p in paths) for k in ("increments", "iterations", "cuts", "levels")}
    solver["seconds"] = round(sum(p.solver["seconds"] for p in paths), 6)
    solver["all_stable"] = all(p.solver["all_stable"] for p in paths)
    solver["meshes"] = [p.mesh.elements_per_side for p in paths]
    width = fine.width
    if width is not None:  # the plane-strain k and delta extrapolated too (the ratios are the fine mesh's)
        width = (out["k_req"] / width[2], out["d_req"] / width[3], *width[2:])
    path = dataclasses.replace(fine, solver=solver, width=width, **out)
    ext = Extrapolation(ORDER, (coarse.mesh.elements_per_side, fine.mesh.elements_per_side),
                        errors["k_req"], errors["d_req"], errors["s_req"], third)
    return path, ext


def _solve_meshes(design, loads, t_max, elements_per_side, model, dense_points, progress, extrapolate,
                  width) -> tuple[_Path, Extrapolation | None]:
    """The path of the requested mesh, or with ``extrapolate`` the Richardson extrapolation of it and the
    mesh of half its density, with a quarter of its density for the error estimate when that divides it
    (the width model's ratios are solved on the finest mesh only, and applied to the others)."""
    if not extrapolate:
        return _solve_path(design, build_mesh(design, elements_per_side, model), loads, t_max, dense_points,
                           progress, width), None
    n = check_elements_per_side(elements_per_side)
    n = DEFAULT_ELEMENTS_PER_SIDE if n is None else n
    if n % 2 or n < 4:
        raise InputError("elements_per_side", n, "an even number >= 4 (Richardson extrapolation halves it "
                         "for the coarse mesh; --no-extrapolate, extrapolate=False: one plain mesh)")
    check_model(model)
    stations = [side_stations(design, n // 4)] if n % 4 == 0 else []  # nested: n / 4 (the estimate's),
    if not stations or 4 * (stations[0].size - 1) != n:  # n / 2, n (a very coarse mesh may get a node
        stations = [side_stations(design, n // 2)]  # more at a taper end: then two meshes only)
    # at least the bisection of the first (a coarse n whose taper-end nodes give n / 2 more elements: the
    # fine mesh then has a little more than n), a third while it stays within n
    while len(stations) < 2 or (len(stations) < 3 and 2 * (stations[-1].size - 1) <= n):
        stations.append(bisect_stations(stations[-1]))
    fine = _solve_path(design, build_mesh(design, kind=model, stations=stations[-1]), loads, t_max,
                       dense_points, progress, width)
    # (the error estimate's mesh, when there are three, gives only the report loads' k, delta and stress)
    others = [_solve_path(design, build_mesh(design, kind=model, stations=s), loads, t_max, dense_points,
                          progress, fine.ratios if width else False, curve=i == len(stations) - 2)
              for i, s in enumerate(stations[:-1])]
    return _extrapolated([*others, fine])


def _width_plan(design: Design, width_model: str | None) -> tuple[bool, str | None]:
    """Whether the plate-strip width model applies to ``design`` (``width_model`` overrides its key), and
    the warning when the design lies outside the model's validated range (checked before any solve)."""
    wm = design.width_model if width_model is None else width_model
    if wm not in WIDTH_MODELS:
        raise InputError("width_model", wm, "one of " + ", ".join(WIDTH_MODELS))
    # a stack's identical units carry the same tension: one unit's ratios are the stack's
    if (wm != "plate-strip" or design.section_modulus_used != "plate"
            or design.topology not in WIDTH_TOPOLOGIES):
        return False, None  # a beam section (b/h < 10) is the narrow strip already: E, free anticlastic
    if not geometric_validity(design)[2]:
        return False, out_of_range_warning(design, design.name)
    return True, None


def _width_of(design: Design, loads, width: tuple) -> WidthCorrection:
    """The :class:`~vsu.analysis.flexure.width.WidthCorrection` of a path's width data."""
    k, d, kr, dr, beta, its, seconds = width
    b_l, b_h, _ = geometric_validity(design)
    return WidthCorrection("plate-strip", np.asarray(loads, float), k, k * kr, d, d * dr, beta,
                           within_validity(design, beta), b_l, b_h, DEFAULT_TOLERANCE, its, round(seconds, 6))


def characterise(design: Design | str | os.PathLike, loads_N: Sequence[float] | None = None,
                 elements_per_side: int | None = None, *, model: str = "quarter",
                 t_max_N: float | None = None, dense_points: int = DENSE_POINTS, solid: bool = True,
                 extrapolate: bool | None = None,
                 progress: Callable[[float], None] | None = None,
                 min_safety_factor: float | None = None,
                 width_model: str | None = None) -> CharacterisationResult:
    """Characterise a design: nonlinear FE from 0 to t_max, k_v(t) and the fitted law.

    The report loads and a few more levels (:func:`vsu.analysis.flexure.levels.base_levels`) are solved; the
    dense
    curve is interpolated between them (within 1e-4 of a fully solved one in delta and k_v, tested).

    Parameters
    ----------
    design : Design, path or str (a design file or a shipped design's name: :func:`vsu.design.as_design`)
    loads_N : sequence of float, optional
        Loads at which results are reported [N] (default the paper's 100..900 N, step 100).
    elements_per_side : int, optional
        Mesh density (default :data:`vsu.design.mesh.DEFAULT_ELEMENTS_PER_SIDE`).
    model : str
        ``"quarter"`` (default, two symmetry planes) or ``"full"``.
    t_max_N : float, optional
        End of the dense curve (default the largest requested load).
    dense_points : int
        Points of the dense curve from 0 to t_max.
    solid : bool
        Also report the solid's volume, mass and envelope (exact, from the profile; no mesh is built).
    extrapolate : bool, optional
        Richardson extrapolation (:mod:`vsu.analysis.flexure.richardson`, order 2; default: on at the
        default mesh, off when ``elements_per_side`` is given, which is then solved as given): solve a mesh of
        half the density too (every element of which the requested mesh bisects) and extrapolate every
        number to h -> 0, and one of a quarter of the density for the error estimates
        (:attr:`CharacterisationResult.extrapolation`; when 4 divides ``elements_per_side``, else the fine
        mesh's own error). At the default 64 elements per side k_v is within 0.002 % of mesh-converged on
        the shipped designs (docs/discretisation.md); the width model's ratios are solved on the finest mesh
        only, so the part model costs about 1.1 times one plain mesh. ``elements_per_side`` must be even
        (>= 4); False: the plain mesh, no estimate.
    progress : callable, optional
        Called with each converged load [N] (of every mesh when extrapolating).
    min_safety_factor : float, optional
        The safety factor against yield the design must reach (default
        :data:`~vsu.analysis.strength.safety.DEFAULT_MIN_SAFETY_FACTOR`, 1.0); a result below it says so in
        :attr:`CharacterisationResult.warnings`.
    width_model : str, optional
        ``"plate-strip"`` (the part with free edges: :mod:`vsu.analysis.flexure.width`) or ``"none"`` (the
        plane-strain beam); default the design's ``width_model`` key (default plate-strip). Outside the
        width model's validated range the plane-strain beam is reported with
        :attr:`CharacterisationResult.width_warning`.

    Raises
    ------
    InputError
        Bad loads or mesh settings.
    AnalysisError
        The solver did not converge (the message says the last converged load), the tangent became
        singular, or the sides collide.
    """
    design = as_design(design)
    extrapolate = elements_per_side is None if extrapolate is None else bool(extrapolate)
    loads = check_loads(PAPER_LOADS_N if loads_N is None else loads_N)
    required = check_min_safety_factor(min_safety_factor)
    t_max = _check_curve(loads, t_max_N, dense_points)
    path, ext, wc, width_warning = _solve_part(design, loads, t_max, elements_per_side, model, dense_points,
                                               progress, extrapolate, width_model)
    return _result(design, model, loads, load_grids(loads, t_max, dense_points), path, ext, wc, width_warning,
                   solid, required)


def _check_curve(loads, t_max_N, dense_points) -> float:
    """The end of the dense curve [N] (default the largest load), with ``dense_points`` checked."""
    t_max = max(loads) if t_max_N is None else float(t_max_N)
    if not (math.isfinite(t_max) and t_max >= max(loads)):
        raise InputError("t_max_N", t_max_N, f"a finite load >= the largest requested load {max(loads):g}",
                         unit="N")
    if isinstance(dense_points, bool) or not isinstance(dense_points, int) or dense_points < 3:
        raise InputError("dense_points", dense_points, "an integer >= 3")
    return t_max


def _solve_part(design, loads, t_max, elements_per_side, model, dense_points, progress, extrapolate,
                width_model):
    """(path, extrapolation, width correction or None, width warning or None): the part model where it
    applies, else (outside the width model's range, checked before the solve and at the report loads after
    it) the plane-strain beam with a warning."""
    width, width_warning = _width_plan(design, width_model)
    path, ext = _solve_meshes(design, loads, t_max, elements_per_side, model, dense_points, progress,
                              extrapolate, width)
    wc = None
    if path.width is not None:
        wc = _width_of(design, loads, path.width)
        if not wc.within_validity.all():  # Searle's beta outside the measured range: the plane-strain beam
            width_warning = out_of_range_warning(design, design.name, wc.searle_beta)
            wc = None
            path, ext = _solve_meshes(design, loads, t_max, elements_per_side, model, dense_points, progress,
                                      extrapolate, False)
    return path, ext, wc, width_warning


def _result(design, model, loads, grids, path, ext, wc, width_warning, solid, required):
    """The :class:`CharacterisationResult` of a solved path: fit, linearity, range, solid, stresses."""
    dense = grids.dense
    f_req = np.asarray(loads)
    check_variation(design.name, loads, path.k_req)
    fit = fit_quadratic(f_req, path.k_req)
    window = grids.window  # linearity over [t_min, t_max] (see vsu.analysis.flexure.levels)
    lin = linearity(dense[window], path.dense_k[window])
    vol = mass = env = None
    if solid:  # exact, from the profile: the solid (manifold3d) is built only for STL/3MF export
        vol = float(topology_of(design).volume_m3(design))
        mass = vol * design.material.density_kg_per_m3
        env = tuple(float(v) for v in topology_of(design).envelope_m(design))
    mesh = path.mesh
    # the product's stress: von Mises of the fibre stress for the section's state
    # (vsu.analysis.strength.stress)
    vm = von_mises_factor(section_state(design.section_modulus_used), design.material.poisson_ratio)
    return CharacterisationResult(
        design=design, model=model, elements_per_side=mesh.elements_per_side,
        section_modulus=design.section_modulus_used, effective_modulus_Pa=design.effective_modulus_Pa,
        points=Curve(f_req, path.d_req, path.k_req, vm * path.s_req),
        safety_factor=safety_factor(design.material.yield_strength_Pa, vm * path.s_req),
        dense=Curve(dense.copy(), path.dense_d, path.dense_k, vm * path.dense_s),
        shapes_m=path.shapes, element_stress_Pa=vm * path.stress_el,
        fit=fit,
        linearity=lin, range=stiffness_range(f_req, path.k_req), zero_load_stiffness_N_per_m=path.k0,
        stored_energy_J=path.energy, solver=path.solver, mesh=mesh, volume_m3=vol, mass_kg=mass,
        envelope_m=env, extrapolation=ext, required_safety_factor=required,
        stress_measure=stress_measure(design.section_modulus_used), max_normal_stress_Pa=path.s_req,
        width_model="none" if wc is None else wc.model, width=wc, width_warning=width_warning,
        width_band=None if width_warning is None else out_of_range_band(design))


def law_of_design(design: Design, elements_per_side: int | None = None) -> QuadraticLaw:
    """The fitted law k_v(t) of ``design`` characterised at the paper's loads (what feeds the joint)."""
    return characterise(design, elements_per_side=elements_per_side, solid=False).law
