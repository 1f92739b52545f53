"""CalculiX decks of the solid profile as a continuum (``vsu validate``, ``vsu export --format inp
--continuum 2d|3d``): the independent check of the beam model against the real part.

Two models of the quarter region of side AB (:mod:`vsu.design.continuum_mesh`), both with the design's fillets
and its actual (tapered) profile:

* ``"2d"``: plane strain, CPE8R (quadratic, reduced integration). The ``*SOLID SECTION`` thickness is the
  width w, so nodal forces are totals over the width.
* ``"3d"``: the same profile extruded over half the width, C3D20R, symmetric on z = 0 (u_z = 0), the face
  z = w/2 free: the anticlastic and edge effects that no 2D model has.

Boundary conditions: on the A cut (y = 0) u_y = 0 (symmetry about AC) and every node has the u_x of the
reference node REF, the cut's inner end (``*EQUATION``): the cut moves rigidly along AC; on the B cut (x = 0)
u_x = 0 (symmetry about BD). REF carries the pull: side AB takes t/2 of the wire tension t at A (t/4 on the
half width in 3D), along -x. The material card has Young's modulus and Poisson's ratio themselves (the
continuum needs no section-modulus choice). Loads: successive ``*STEP, NLGEOM`` steps of one increment each,
through every point of the load schedule (:func:`load_schedule`: a uniform grid with every requested load
on it, k by a seven-point sixth-order difference on the grid points nearest each load); step k ends at
total time k. ``*NODE PRINT`` of REF's U at every step (the elongation is -2 u_x(REF)), and U and S in the
``.frd`` at the requested loads (the stresses). SI units.
"""

from __future__ import annotations

import json
import logging
import os
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ...errors import InputError
from ...io import write_text_atomic
from ...paper import PAPER_LOADS_N
from ..model import Design
from .ccx_deck import META_PREFIX
from .continuum_mesh import MESH_PRESETS, Mesh2D, Mesh3D, MeshSettings, extrude, mesh_2d

__all__ = ["CONTINUUM_MODELS", "MESH_NAMES", "FIELD_TOLERANCES", "LoadSchedule", "load_schedule",
           "derivative_weights", "STENCIL_POINTS",
           "ContinuumDeck", "continuum_deck", "write_continuum_inp", "node_lines", "element_lines",
           "nset_lines"]

log = logging.getLogger(__name__)

#: ``--continuum``
CONTINUUM_MODELS = ("2d", "3d")
#: ``--mesh``
MESH_NAMES = ("coarse", "medium", "fine")
#: ccx's equilibrium criteria (``*CONTROLS, PARAMETERS=FIELD``: largest residual over the mean force, largest
#: correction over the largest increment). ccx's defaults (0.005, 0.01) leave errors of 1e-4 to 1e-3 in single
#: increments, which central differences of the elongation would show; the finest meshes reach a round-off
#: floor of the residual near 3e-7, so 1e-6 (measured in the prototype of issue 12)
FIELD_TOLERANCES = (1e-6, 1e-6)


#: points of each requested load's difference stencil: seven, a sixth-order derivative on a uniform grid
STENCIL_POINTS = 7


@dataclass(frozen=True)
class LoadSchedule:
    """The step-end loads of a continuum deck and the difference stencil of each requested load.

    Attributes
    ----------
    steps_N : tuple of float
        Pull t at the end of each step, increasing, > 0 [N].
    loads_N : tuple of float
        The requested loads [N].
    spacing_N : tuple of float
        The largest step within each requested load's stencil [N].
    stencils_N : tuple of tuple of float
        The :data:`STENCIL_POINTS` loads (0 and step ends) each requested load's k is differenced on [N].
    weights_per_N : tuple of tuple of float
        d(delta)/dt at the requested load = sum of weight x delta over its stencil [1/N].
    """

    steps_N: tuple[float, ...]
    loads_N: tuple[float, ...]
    spacing_N: tuple[float, ...]
    stencils_N: tuple[tuple[float, ...], ...] = ()
    weights_per_N: tuple[tuple[float, ...], ...] = ()

    def __post_init__(self):
        if not self.steps_N or any(b <= a for a, b in zip(self.steps_N, self.steps_N[1:], strict=False)):
            raise InputError("steps_N", self.steps_N, "increasing loads", unit="N")
        if len(self.spacing_N) != len(self.loads_N):
            raise InputError("spacing_N", self.spacing_N, "one spacing per load", unit="N")

    def index(self, t_N: float) -> int:
        """Step (0-based) ending at load ``t_N``."""
        i = int(np.argmin(np.abs(np.asarray(self.steps_N) - t_N)))
        if abs(self.steps_N[i] - t_N) > 1e-9 * max(1.0, abs(t_N)):
            raise InputError("load", t_N, "a load of the schedule", unit="N")
        return i


def derivative_weights(points, t: float) -> np.ndarray:
    """Weights w with sum w_i f(x_i) = f'(t) for every polynomial f of degree < len(points) (the derivative
    of the Lagrange interpolant through ``points`` at ``t``; offsets scaled to [-1, 1] for conditioning)."""
    h = np.asarray(points, dtype=float) - t
    scale = float(np.max(np.abs(h)))
    z = h / scale
    rhs = np.zeros(z.size)
    rhs[1] = 1.0
    return np.linalg.solve(np.vander(z, z.size, increasing=True).T, rhs) / scale


def load_schedule(loads_N: Sequence[float], step_N: float) -> LoadSchedule:
    """The schedule of a deck: a uniform grid of ``step_N`` from 0 to the largest load + 2 steps, with every
    requested load t a step end, and for each t the :data:`STENCIL_POINTS` grid points nearest it (as
    centred as the grid allows: from 0 N near the bottom, to the top below it) with the weights of the
    sixth-order derivative through them. Measured on the beam's curve against its exact tangent (the
    reference, uniform_sides, half_angle_33deg, al7075_t6_1, pa12_sls_1, 100..900 N): within 0.0062 % at
    50 N steps (the old five-point stencil t +- s, t +- 2 s with s = min(step, t / 2): +0.12 % at 100 N),
    0.0001 % at 25 N, with the same steps as before (``tests/test_continuum_stencil.py``)."""
    loads = tuple(float(t) for t in loads_N)
    if not loads or any(not np.isfinite(t) or t <= 0 for t in loads) or list(loads) != sorted(set(loads)):
        raise InputError("loads_N", list(loads_N), "distinct increasing loads > 0", unit="N")
    if not (np.isfinite(step_N) and step_N > 0):
        raise InputError("step_N", step_N, "> 0", unit="N")
    top = loads[-1] + 2.0 * step_N
    n = int(np.ceil(top / step_N - 1e-9))
    grid = np.unique(np.round(np.r_[np.linspace(0.0, n * step_N, n + 1), loads], 9))
    stencils, weights, spacing = [], [], []
    for t in loads:
        i = int(np.argmin(np.abs(grid - t)))
        lo = max(0, min(i - STENCIL_POINTS // 2, grid.size - STENCIL_POINTS))
        pts = grid[lo:lo + STENCIL_POINTS]
        stencils.append(tuple(float(x) for x in pts))
        weights.append(tuple(float(w) for w in derivative_weights(pts, t)))
        spacing.append(float(np.max(np.diff(pts))))
    return LoadSchedule(tuple(float(v) for v in grid[1:]), loads, tuple(spacing), tuple(stencils),
                        tuple(weights))


def node_lines(nodes: np.ndarray) -> list[str]:
    """``*NODE`` data lines, node k + 1 at row k, 13 significant digits (ccx reads at most 20 characters)."""
    pad = [0.0] if nodes.shape[1] == 2 else []
    return [f"{i}, " + ", ".join(f"{v:.12e}" for v in (*row, *pad)) for i, row in enumerate(nodes, start=1)]


def element_lines(elements: np.ndarray) -> list[str]:
    """``*ELEMENT`` data lines (1-based), at most 16 entries a line (continued with a trailing comma)."""
    out = []
    for e, conn in enumerate(elements, start=1):
        ids = [str(e)] + [str(int(c) + 1) for c in conn]
        chunks = [ids[i:i + 16] for i in range(0, len(ids), 16)]
        out += [", ".join(c) + ("," if k < len(chunks) - 1 else "") for k, c in enumerate(chunks)]
    return out


def nset_lines(name: str, rows: Sequence[int]) -> list[str]:
    """A ``*NSET`` of 0-based rows (written 1-based, 16 a line)."""
    ids = [str(int(r) + 1) for r in rows]
    return [f"*NSET, NSET={name}"] + [", ".join(ids[i:i + 16]) for i in range(0, len(ids), 16)]


@dataclass(frozen=True, eq=False)
class ContinuumDeck:
    """A continuum deck and what reading its results needs.

    Attributes
    ----------
    text : str
        The deck.
    model : str
        ``"2d"`` or ``"3d"``.
    mesh_name : str
        ``"coarse"``, ``"medium"``, ``"fine"`` or ``"custom"``.
    element : str
        ``"CPE8R"`` or ``"C3D20R"``.
    n_nodes, n_elements : int
    ref_node : int
        Node number of REF (1-based).
    schedule : LoadSchedule
    mesh : Mesh2D or Mesh3D
    path : Path or None
        The file, when written.
    """

    text: str
    model: str
    mesh_name: str
    element: str
    n_nodes: int
    n_elements: int
    ref_node: int
    schedule: LoadSchedule
    mesh: Mesh2D | Mesh3D = field(repr=False)
    path: Path | None = None


def _settings(model: str, mesh: str | MeshSettings) -> tuple[str, MeshSettings]:
    if model not in CONTINUUM_MODELS:
        raise InputError("continuum", model, "one of " + ", ".join(CONTINUUM_MODELS))
    if isinstance(mesh, MeshSettings):
        return "custom", mesh
    if mesh not in MESH_NAMES:
        raise InputError("mesh", mesh, "one of " + ", ".join(MESH_NAMES))
    return mesh, MESH_PRESETS[model][mesh]


def continuum_deck(design: Design, model: str = "2d", mesh: str | MeshSettings = "coarse",
                   loads_N: Sequence[float] = PAPER_LOADS_N, stress: bool = True,
                   tolerances: tuple[float, float] = FIELD_TOLERANCES) -> ContinuumDeck:
    """The continuum deck of ``design`` (see the module docstring).

    Parameters
    ----------
    design : Design
    model : {"2d", "3d"}
    mesh : {"coarse", "medium", "fine"} or MeshSettings
    loads_N : sequence of float
        Loads at which k, the elongation and the stresses are wanted, increasing, > 0 [N].
    stress : bool
        Write U and S to the ``.frd`` at the requested loads.
    tolerances : (float, float)
        ccx's residual and correction criteria.
    """
    name, settings = _settings(model, mesh)
    schedule = load_schedule(loads_N, settings.step_N)
    g, mat = design.geometry, design.material
    base = mesh_2d(design, settings)
    m: Mesh2D | Mesh3D = base if model == "2d" else extrude(base, g.width_m / 2.0)
    element = "CPE8R" if model == "2d" else "C3D20R"
    share = 0.5 if model == "2d" else 0.25  # of t, on REF
    ref = m.ref
    requested = {schedule.index(t) for t in schedule.loads_N}
    meta = {"kind": "continuum", "model": model, "mesh": name, "ref_node": ref + 1, "design": design.name,
            "loads_N": list(schedule.loads_N), "steps_N": list(schedule.steps_N),
            "spacing_N": list(schedule.spacing_N), "stencils_N": [list(x) for x in schedule.stencils_N]}
    lines = [
        f"** CalculiX continuum deck for VSU design '{design.name}', written by vsu (vsu validate)",
        f"** design source: {design.source or '(in memory)'}",
        "** units: SI (m, N, Pa)",
        f"** model: {model}, quarter region of side AB between the diagonal cuts, {element}, "
        + ("plane strain, section thickness = width" if model == "2d"
           else "half width, u_z = 0 on z = 0, z = w/2 free"),
        f"** mesh: {name}, {len(m.nodes)} nodes, {len(m.elements)} elements; inner fillets r = "
        f"{g.fillet_radius_m * 1e3:g} mm",
        "** A cut: u_y = 0, u_x tied to REF (*EQUATION); B cut: u_x = 0; REF carries "
        + ("t/2" if model == "2d" else "t/4") + " along -x; elongation of AC = -2 u_x(REF)",
        META_PREFIX + json.dumps(meta),
        "*HEADING", f"vsu continuum {model} {design.name}",
        "*NODE, NSET=NALL", *node_lines(m.nodes),
        f"*ELEMENT, TYPE={element}, ELSET=EALL", *element_lines(m.elements),
        *nset_lines("CUTA", m.cut_a), *nset_lines("CUTB", m.cut_b), *nset_lines("REF", [ref]),
        "*MATERIAL, NAME=FLEXURE", "*ELASTIC", f"{mat.youngs_modulus_Pa:.9e}, {mat.poisson_ratio:.6g}",
        "*SOLID SECTION, ELSET=EALL, MATERIAL=FLEXURE",
    ]
    if model == "2d":
        lines.append(f"{g.width_m:.12e}")
    lines += ["*BOUNDARY", "CUTA, 2, 2", "CUTB, 1, 1"]
    if model == "3d":
        lines[lines.index("*BOUNDARY"):lines.index("*BOUNDARY")] = nset_lines("SYMZ", m.sym_z)
        lines.append("SYMZ, 3, 3")
    lines.append("*EQUATION")
    for r in m.cut_a:
        if r != ref:
            lines += ["2", f"{int(r) + 1}, 1, 1.0, {ref + 1}, 1, -1.0"]
    for k, t in enumerate(schedule.steps_N):
        lines += ["*STEP, NLGEOM, INC=100", "*STATIC, DIRECT", "1.0, 1.0",
                  "*CONTROLS, PARAMETERS=FIELD", f"{tolerances[0]:g}, {tolerances[1]:g}",
                  "*CLOAD", f"REF, 1, {-share * t:.12e}", "*NODE PRINT, NSET=REF", "U"]
        if stress and k in requested:
            lines += ["*NODE FILE", "U", "*EL FILE", "S"]
        elif stress:
            lines += ["*NODE FILE, FREQUENCY=0", "U", "*EL FILE, FREQUENCY=0", "S"]
        lines.append("*END STEP")
    text = "\n".join(lines) + "\n"
    return ContinuumDeck(text, model, name, element, len(m.nodes), len(m.elements), ref + 1, schedule, m)


def write_continuum_inp(design: Design, path: str | os.PathLike, **options) -> ContinuumDeck:
    """Write :func:`continuum_deck` (``options`` as there) to ``path``, atomically."""
    deck = continuum_deck(design, **options)
    target = write_text_atomic(path, deck.text)
    log.info("wrote %s (%s continuum, %d nodes, %d %s, %d steps)", target, deck.model, deck.n_nodes,
             deck.n_elements, deck.element, len(deck.schedule.steps_N))
    return replace(deck, path=Path(target))
