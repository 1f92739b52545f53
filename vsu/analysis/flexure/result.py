"""The result of a characterisation (:func:`vsu.analysis.flexure.characterise.characterise`): k_v(t_v) of a
design at the requested loads and on a dense curve, and everything derived from it (fit, safety, warnings).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from ...design.model import Design
from ...design.topology import TopologyMesh
from ...records import result_text, to_dataframe
from ...reprs import compact_repr
from ..strength.safety import DEFAULT_MIN_SAFETY_FACTOR, SafetyCheck, safety_check
from .fit import Linearity, QuadraticFit, fit_warnings, relative_errors
from .law import QuadraticLaw, range_warnings
from .richardson import Extrapolation
from .width import WidthCorrection

__all__ = ["CharacterisationResult", "Curve", "safety_factor"]


def safety_factor(yield_strength_Pa: float, stress_Pa) -> np.ndarray:
    """Yield strength over peak stress [-], elementwise; inf where the stress is 0."""
    s = np.asarray(stress_Pa, dtype=float)
    with np.errstate(divide="ignore"):
        return np.where(s > 0, yield_strength_Pa / np.where(s > 0, s, 1.0), np.inf)


@dataclass(frozen=True, eq=False)
class Curve:
    """k_v(t_v) sampled at some tensions (SI units; every array of shape (k,)).

    Attributes
    ----------
    force_N : ndarray
        Wire tension t_v [N].
    elongation_m : ndarray
        AC elongation delta [m].
    stiffness_N_per_m : ndarray
        Tangent stiffness k_v = dt/d(delta) [N/m].
    max_stress_Pa : ndarray
        Peak stress (the result's ``stress_measure``) [Pa].
    """

    force_N: np.ndarray
    elongation_m: np.ndarray
    stiffness_N_per_m: np.ndarray
    max_stress_Pa: np.ndarray

    def __repr__(self) -> str:
        return compact_repr(self)


@dataclass(frozen=True, eq=False)
class CharacterisationResult:
    """k_v(t_v) of a design and everything derived from it (SI units).

    Two :class:`Curve`: :attr:`points` at the requested loads (shape (k,); with the safety factor against
    yield, :attr:`safety_factor`) and :attr:`dense` from 0 to t_max (shape (d,)). Their arrays are also
    attributes of the result under their old names: ``force_N``, ``elongation_m``, ``stiffness_N_per_m``,
    ``max_stress_Pa`` and ``dense_force_N``, ``dense_elongation_m``, ``dense_stiffness_N_per_m``,
    ``dense_max_stress_Pa``. The peak stress is :attr:`stress_measure`: the von Mises equivalent of the
    extreme-fibre stress |N|/A + 6|M|/(w h^2) for the section's state (:mod:`vsu.analysis.strength.stress`);
    :attr:`max_normal_stress_Pa` keeps the fibre stress itself.
    """

    design: Design
    model: str
    elements_per_side: int
    section_modulus: str
    effective_modulus_Pa: float
    #: the curve at the requested loads
    points: Curve
    #: safety factor against yield at the requested loads [-]
    safety_factor: np.ndarray
    #: the dense curve, from 0 to t_max
    dense: Curve
    #: deformed node positions at each requested load, shape (k, n_nodes, 2) [m]; undeformed: mesh nodes
    shapes_m: np.ndarray
    #: peak stress along the mesh's elements at each requested load, shape (k, m) [Pa]
    element_stress_Pa: np.ndarray
    fit: QuadraticFit
    linearity: Linearity
    range: float
    zero_load_stiffness_N_per_m: float
    stored_energy_J: float
    solver: dict
    mesh: TopologyMesh = field(repr=False)
    volume_m3: float | None = None
    mass_kg: float | None = None
    envelope_m: tuple | None = None
    #: Richardson extrapolation over two meshes (every number above is then extrapolated), or None
    extrapolation: Extrapolation | None = None
    #: the safety factor against yield the design must reach at every requested load [-]
    required_safety_factor: float = DEFAULT_MIN_SAFETY_FACTOR
    #: which stress ``max_stress_Pa`` (and the safety factor) is: ``"von Mises, plane strain"``, ...
    stress_measure: str = "peak normal stress"
    #: the peak extreme-fibre normal stress |N|/A + 6|M|/(w h^2) at the requested loads [Pa]
    max_normal_stress_Pa: np.ndarray | None = None
    #: the width model that k and delta include: ``"plate-strip"`` (the part, free edges) or ``"none"``
    #: (the plane-strain beam)
    width_model: str = "none"
    #: the plate-strip correction at the requested loads (plane-strain and part k and delta), or None
    width: WidthCorrection | None = None
    #: why the plane-strain beam is reported for a design the width model was asked for, or None
    width_warning: str | None = None
    #: with ``width_warning``, the band (in words) the part's k may lie in around the plane-strain beam
    width_band: str | None = None

    def __repr__(self) -> str:
        return compact_repr(self, ("design", "model", "elements_per_side", "force_N", "stiffness_N_per_m",
                                   "fit", "range", "min_safety_factor", "required_safety_factor"))

    __str__ = result_text  # a short table (vsu.records)
    to_dataframe = to_dataframe  # the points (dense=True: the dense curve) as a pandas DataFrame

    @property
    def force_N(self) -> np.ndarray:
        """The requested loads [N] (``points.force_N``)."""
        return self.points.force_N

    @property
    def elongation_m(self) -> np.ndarray:
        """AC elongation at the requested loads [m] (``points.elongation_m``)."""
        return self.points.elongation_m

    @property
    def stiffness_N_per_m(self) -> np.ndarray:
        """k_v at the requested loads [N/m] (``points.stiffness_N_per_m``)."""
        return self.points.stiffness_N_per_m

    @property
    def max_stress_Pa(self) -> np.ndarray:
        """Peak stress at the requested loads [Pa] (``points.max_stress_Pa``)."""
        return self.points.max_stress_Pa

    @property
    def dense_force_N(self) -> np.ndarray:
        """The dense curve's tensions [N] (``dense.force_N``)."""
        return self.dense.force_N

    @property
    def dense_elongation_m(self) -> np.ndarray:
        """The dense curve's AC elongation [m] (``dense.elongation_m``)."""
        return self.dense.elongation_m

    @property
    def dense_stiffness_N_per_m(self) -> np.ndarray:
        """The dense curve's k_v [N/m] (``dense.stiffness_N_per_m``)."""
        return self.dense.stiffness_N_per_m

    @property
    def dense_max_stress_Pa(self) -> np.ndarray:
        """The dense curve's peak stress [Pa] (``dense.max_stress_Pa``)."""
        return self.dense.max_stress_Pa

    @functools.cached_property
    def fatigue(self):
        """The fatigue assessment under the default cycle and criterion, as the CLI reports it."""
        from ..strength.fatigue import assess_fatigue

        return assess_fatigue(self)

    @property
    def corner_offsets(self):
        """The rigid corner lengths of the beam model (:class:`vsu.design.offsets.CornerOffsets`)."""
        return self.mesh.corner_offsets()

    @property
    def law(self) -> QuadraticLaw:
        """The fitted law k_v = a t^2 + b t + c."""
        return QuadraticLaw(self.fit.a, self.fit.b, self.fit.c, name=f"fit of {self.design.name}",
                            fit_range_N=(self.t_min_N, self.t_max_N))

    @property
    def t_min_N(self) -> float:
        return float(self.force_N.min())

    @property
    def t_max_N(self) -> float:
        return float(self.force_N.max())

    @property
    def min_safety_factor(self) -> float:
        return float(np.min(self.safety_factor))

    @property
    def safety(self) -> SafetyCheck:
        """The design's strength against :attr:`required_safety_factor` (where it first yields, ...)."""
        return safety_check(self.force_N, self.max_stress_Pa, self.dense_force_N, self.dense_max_stress_Pa,
                            self.design.material.yield_strength_Pa, self.required_safety_factor,
                            stress_measure=self.stress_measure)

    @property
    def meets_safety_factor(self) -> bool:
        """True when the safety factor is at least :attr:`required_safety_factor` at every load."""
        return self.safety.meets

    @property
    def first_yield_N(self) -> float:
        """Tension at which the peak stress first reaches yield [N] (NaN: not up to t_max)."""
        return self.safety.first_yield_N

    def warnings_as(self, label: str | None = None, law=None) -> tuple[str, ...]:
        """What the user must know about this result, naming the design ``label`` (default its name): a
        safety factor below (or barely above) the required one, a fit of too few points, a fitted law
        negative at zero tension; with ``law``, that law compared outside the tensions it was fitted on."""
        label = self.design.name if label is None else label
        out = [w for w in (self.safety.warning(label),) if w]
        if self.width_warning:
            out.append(self.width_warning if label == self.design.name
                       else self.width_warning.replace(self.design.name, label, 1))
        out += [f"{label}: {w}" for w in fit_warnings(self.fit, (self.t_min_N, self.t_max_N))]
        if law is not None:
            out += range_warnings(law, self.force_N)
        return tuple(out)

    @property
    def warnings(self) -> tuple[str, ...]:
        """:meth:`warnings_as` the design's name."""
        return self.warnings_as()

    def errors_against(self, law) -> np.ndarray:
        """Relative deviation of the computed k_v from ``law`` at the requested loads [-]."""
        return relative_errors(self.force_N, self.stiffness_N_per_m, law)

    @property
    def discretisation(self) -> str:
        """The discretisation in words, e.g. ``"64 elements per side, Richardson-extrapolated from 32/64
        (error estimate from 16)"``; one mesh: ``"64 elements per side, one mesh (not extrapolated: no
        error estimate)"``."""
        n, ext = self.elements_per_side, self.extrapolation
        if ext is None:
            return f"{n} elements per side, one mesh (not extrapolated: no error estimate)"
        c, f = ext.elements_per_side
        third = ext.estimate_elements_per_side
        how = f"error estimate from {third}" if third is not None else "error bound: the fine mesh's error"
        return f"{n} elements per side, Richardson-extrapolated from {c}/{f} ({how})"

    @property
    def stiffness_error_estimate_N_per_m(self) -> np.ndarray:
        """The discretisation error estimate of k_v at the requested loads [N/m] (of the beam: the width
        model's ratios are solved on the finest mesh); NaN without extrapolation."""
        if self.extrapolation is None:
            return np.full(self.force_N.shape, np.nan)
        return np.asarray(self.extrapolation.stiffness_error_N_per_m, dtype=float)

    @property
    def model_name(self) -> str:
        """The model k and delta come from: ``"plate-strip"``, ``"none"``, or ``"none (outside the plate-strip
        range: ...)"`` when the width model was asked for and the design lies outside its range."""
        if self.width_model == "none" and self.width_band:
            return f"none (outside the plate-strip range: {self.width_band})"
        return self.width_model

    @property
    def dense_safety_factor(self) -> np.ndarray:
        """Safety factor against yield on the dense curve, shape (d,) [-] (inf at zero load)."""
        return safety_factor(self.design.material.yield_strength_Pa, self.dense_max_stress_Pa)
