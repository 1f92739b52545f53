"""``vsu validate``: the beam model against a CalculiX continuum model of the actual solid profile.

The continuum (:mod:`vsu.design.continuum_deck`, run by :mod:`vsu.analysis.continuum.run`) has the real
profile:
the corner regions where the two strips overlap, the fillets, plane strain (2D) or the free edges of the
width (3D). At each load the beam model's k_v and elongation are set beside the continuum's, with the
difference in percent (continuum relative to beam); a difference beyond the tolerance is reported as such.
The stresses at the inner corners and mid-side come from the continuum, the nominal stress at the corner
sections from the beam model (:func:`beam_nominal_stress`).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from fem.solvers import solve_load_control

from ...design.mesh import build_mesh
from ...design.model import Design
from ...design.rhombus.continuum_deck import ContinuumDeck, continuum_deck, load_schedule
from ...errors import AnalysisError, InputError
from ...paper import PAPER_LOADS_N
from ...reprs import compact_repr
from ..flexure.characterise import CharacterisationResult, characterise
from ..flexure.width import WidthCorrection, width_correction
from .run import DEFAULT_TIMEOUT_S, ContinuumRun, run_continuum
from .stress import ContinuumStress, SectionPeaks

__all__ = ["Validation", "validate", "check_options", "beam_nominal_stress", "DEFAULT_TOLERANCE_PERCENT",
           "NOMINAL_ELEMENTS_PER_SIDE", "LOAD_INTRODUCTION", "STENCIL"]

log = logging.getLogger(__name__)

#: ``--tolerance``: the largest |difference| of k_v or of the elongation accepted [%]
DEFAULT_TOLERANCE_PERCENT = 0.5
#: beam elements per side of the nominal stresses at the corner sections (interpolated linearly between
#: element ends: an element is 0.2 mm of the reference's 56 mm side, over which the moment changes by 0.8 %)
NOMINAL_ELEMENTS_PER_SIDE = 256
#: how the continuum deck introduces the pull, and what that idealisation is measured to be worth: the
#: deck against itself with a uniform traction over the A cut (tests/ccx_load_introduction.py, 2D coarse,
#: 2026-12-21: k -0.070 / -0.066 % at 100 N falling to +0.001 / +0.036 % at 900 N, delta +0.090..+0.054 /
#: +0.093..+0.048 % for the reference / uniform_sides), as issue 18 measured it on its independent 2D
#: continuum (k -0.065 % at 100 N, delta +0.05..+0.08 %)
LOAD_INTRODUCTION = {
    "model": "rigid A cut: every node of the cut tied to move with its inner end along AC (*EQUATION), the "
             "pull on that node",
    "alternative": "a uniform traction over the A cut",
    "stiffness_sensitivity_percent": {"100 N": -0.070, "900 N": 0.036},
    "elongation_sensitivity_percent": [0.048, 0.093],
    "source": "vsu's 2D coarse deck of the reference and uniform_sides against the same deck with the "
              "traction, tests/ccx_load_introduction.py (issue 18 measured -0.065 % in k at 100 N, "
              "+0.05..+0.08 % in delta on its own 2D continuum)",
}
#: how k is read off the continuum's elongation (vsu.design.rhombus.continuum_deck.load_schedule), and its
#: own error measured on the beam's curve against its exact tangent (tests/test_continuum_stencil.py)
STENCIL = {
    "method": "derivative of the sixth-degree polynomial through the 7 load steps nearest each load "
              "(0 N included; a uniform grid of the mesh's step with every load on it)",
    "error_percent": {"50 N steps": 0.0062, "25 N steps": 0.0001},
}


def beam_nominal_stress(design: Design, loads_N: Sequence[float], s: Sequence[float],
                        elements_per_side: int = NOMINAL_ELEMENTS_PER_SIDE) -> np.ndarray:
    """The beam model's |N|/A + 6|M|/(w h^2) at positions ``s`` of side AB (A at 0), shape (loads, len(s))
    [Pa].

    Quarter model; linear interpolation between the stresses at the two ends of the element holding s.
    """
    mesh = build_mesh(design, elements_per_side, "quarter")
    res = solve_load_control(mesh.model, list(loads_N), condense_dofs=mesh.condense_dofs)
    ends = mesh.max_stress(res.q)  # (loads, m, 2)
    sn = mesh.s
    out = np.empty((len(loads_N), len(s)))
    for j, sj in enumerate(s):
        e = int(np.clip(np.searchsorted(sn, sj) - 1, 0, len(sn) - 2))
        w = (sj - sn[e]) / (sn[e + 1] - sn[e])
        out[:, j] = (1.0 - w) * ends[:, e, 0] + w * ends[:, e, 1]
    return out


@dataclass(frozen=True, eq=False)
class Validation:
    """The beam model beside a continuum model of the same part, at each load.

    Attributes
    ----------
    design : Design
    model : str
        ``"2d"`` (plane strain) or ``"3d"`` (free edges).
    loads_N : ndarray, shape (n,)
    beam_stiffness_N_per_m, continuum_stiffness_N_per_m : ndarray, shape (n,)
    beam_elongation_m, continuum_elongation_m : ndarray, shape (n,)
    tolerance_percent : float
    stress : ContinuumStress or None
    run : ContinuumRun
    beam : CharacterisationResult
    """

    design: Design
    model: str
    loads_N: np.ndarray
    beam_stiffness_N_per_m: np.ndarray
    continuum_stiffness_N_per_m: np.ndarray
    beam_elongation_m: np.ndarray
    continuum_elongation_m: np.ndarray
    tolerance_percent: float
    stress: ContinuumStress | None
    run: ContinuumRun = field(repr=False)
    beam: CharacterisationResult = field(repr=False)
    #: the width correction applied to the beam's k and elongation (design key ``width_model =
    #: "plate-strip"``), None for the plane-strain beam
    width: WidthCorrection | None = field(default=None, repr=False)

    def __repr__(self) -> str:
        return compact_repr(self, ("model", "tolerance_percent", "max_abs_difference_percent"))

    @property
    def load_introduction_text(self) -> str:
        """The deck's load introduction and its measured sensitivity, in one sentence."""
        li = LOAD_INTRODUCTION
        lo, hi = li["elongation_sensitivity_percent"]
        dk = li["stiffness_sensitivity_percent"]
        return (f"load introduction: {li['model']}; against {li['alternative']} k moves by "
                f"{dk['100 N']:+.3f} % at 100 N (up to {dk['900 N']:+.3f} % at 900 N) and delta by "
                f"+{lo:g}..+{hi:g} % (source: {li['source']})")

    @property
    def stencil_text(self) -> str:
        """How k is read off the continuum, and the formula's own error at this deck's steps."""
        step = max(self.deck.schedule.spacing_N)
        err = STENCIL["error_percent"]["25 N steps" if step <= 25.0 + 1e-9 else "50 N steps"]
        return (f"continuum k: {STENCIL['method']}; steps up to {step:g} N: its own error below {err:g} % "
                "(on the beam's curve against its exact tangent)")

    @property
    def deck(self) -> ContinuumDeck:
        return self.run.deck

    @property
    def stiffness_difference_percent(self) -> np.ndarray:
        """100 (k_continuum / k_beam - 1) at each load [%]."""
        return 100.0 * (self.continuum_stiffness_N_per_m / self.beam_stiffness_N_per_m - 1.0)

    @property
    def elongation_difference_percent(self) -> np.ndarray:
        """100 (delta_continuum / delta_beam - 1) at each load [%]."""
        return 100.0 * (self.continuum_elongation_m / self.beam_elongation_m - 1.0)

    @property
    def max_abs_difference_percent(self) -> float:
        """The largest |difference| of k_v or elongation over the loads [%]."""
        return float(max(np.abs(self.stiffness_difference_percent).max(),
                         np.abs(self.elongation_difference_percent).max()))

    @property
    def within_tolerance(self) -> bool:
        return self.max_abs_difference_percent <= self.tolerance_percent

    @property
    def warnings(self) -> tuple[str, ...]:
        out = []
        if not self.within_tolerance:
            out.append(f"{self.design.name}: the beam model differs from the {self.model} continuum by up to "
                       f"{self.max_abs_difference_percent:.3g} % (tolerance {self.tolerance_percent:g} %)")
        if self.model == "3d" and self.stress is not None:
            out.append(f"{self.design.name}: the 3d mesh has {self.deck.mesh.base.settings.n_thick} rows "
                       "through the thickness, too few to resolve the notch peaks (the 2d continuum gives "
                       "the stresses)")
        if self.design.geometry.fillet_radius_m == 0.0 and self.stress is not None:
            out.append(f"{self.design.name}: sharp inner corners (fillet_radius_mm = 0): the notch peak "
                       "stress has no finite limit and the stress concentration factor depends on the mesh")
        return tuple(out)


def check_options(loads_N: Sequence[float] | None, tolerance_percent: float,
                  timeout_s: float) -> tuple[tuple[float, ...], float]:
    """The loads (default the paper's) and the tolerance of :func:`validate`, checked with the timeout before
    anything runs; raises :class:`~vsu.errors.InputError` naming the field."""
    t = tolerance_percent
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or t <= 0:
        raise InputError("tolerance_percent", t, "> 0", unit="%")
    if isinstance(timeout_s, bool) or not isinstance(timeout_s, (int, float)) or not timeout_s > 0:
        raise InputError("timeout_s", timeout_s, "> 0", unit="s")
    loads = tuple(float(x) for x in (PAPER_LOADS_N if loads_N is None else loads_N))
    load_schedule(loads, 1.0)  # the loads' own rule
    return loads, float(t)


def validate(design: Design, model: str = "2d", mesh: str = "coarse", loads_N: Sequence[float] | None = None,
             tolerance_percent: float = DEFAULT_TOLERANCE_PERCENT, elements_per_side: int | None = None,
             stress: bool = True, timeout_s: float = DEFAULT_TIMEOUT_S, keep=None,
             progress=None) -> Validation:
    """Run the continuum model of ``design`` and compare it with the beam model at each load.

    Parameters
    ----------
    design : Design
    model : {"2d", "3d"}
    mesh : {"coarse", "medium", "fine"}
    loads_N : sequence of float, optional
        Default the paper's 100..900 N [N].
    tolerance_percent : float
        Largest |difference| accepted [%] (:attr:`Validation.within_tolerance`).
    elements_per_side : int, optional
        The beam model's mesh (default 64, as every command).
    stress : bool
        Also read the stresses and the stress concentration factors.
    timeout_s : float
        Wall-clock limit of the ccx run [s].
    keep : path, optional
        A folder to run ccx in and keep its deck and results (``vsu_deck.inp``, ``.frd``, ``.dat``, for CGX
        or ParaView); default a temporary one.
    progress : callable, optional
        ``progress(completed, total)`` load steps of the ccx run, while it runs.

    Raises
    ------
    InputError
        Bad options (before anything runs).
    AnalysisError
        ccx is missing or failed, or the beam model failed.
    """
    loads, tol = check_options(loads_N, tolerance_percent, timeout_s)
    deck = continuum_deck(design, model, mesh, loads, stress=stress)  # checks model, mesh and loads
    # the plane-strain beam; against the 3D part, with the width effect of the free edges (the design's key)
    beam = characterise(design, loads, elements_per_side, solid=False, width_model="none")
    run = run_continuum(deck, timeout_s=timeout_s, workdir=keep, progress=progress)
    res_stress = None
    if stress and run.peaks is not None:
        res_stress = _stress(design, deck, run)
    k_beam = np.asarray(beam.stiffness_N_per_m, dtype=float)
    d_beam = np.asarray(beam.elongation_m, dtype=float)
    width = None
    if model == "3d" and design.width_model == "plate-strip":
        width = width_correction(beam)
        k_beam, d_beam = width.stiffness_width_N_per_m, width.elongation_width_m
    return Validation(design, model, run.loads_N, k_beam, run.stiffness_N_per_m, d_beam, run.elongation_m,
                      tol, res_stress, run, beam, width)


def _stress(design: Design, deck: ContinuumDeck, run: ContinuumRun) -> ContinuumStress:
    prof = deck.mesh.base.profile
    L = prof.side_length_m
    s_a, s_b = prof.tangent_tau_m[0] / L, prof.tangent_tau_m[1] / L
    try:
        nominal = beam_nominal_stress(design, run.loads_N, [s_a, s_b, run.mid_side_s])
    except Exception as exc:  # the beam model itself has already converged at these loads
        raise AnalysisError(f"{design.name}: the beam model's nominal stresses failed: {exc}") from exc
    peaks = run.peaks

    def section(key: str, col: int, s: float) -> SectionPeaks:
        s1, s3, vm = peaks[key]
        return SectionPeaks(s1, s3, vm, nominal[:, col], s)

    return ContinuumStress(run.loads_N, section("A", 0, s_a), section("B", 1, s_b),
                           section("mid", 2, run.mid_side_s), prof.fillet_radius_m,
                           f"ccx {deck.model} {deck.mesh_name}, {deck.element}")
