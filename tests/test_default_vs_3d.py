"""Issue 18's "Done when": with no options, the characterisation of the three sharp-cornered designs of the
issue (the reference before issue 12, uniform_sides, half_angle_33deg) is within 0.15 % in k of the stored
3D free-edge CalculiX runs at 100..900 N (tests/data/part_3d_issue18.json, with provenance: k_3D from the
3D / 2D ratio and the 2D continuum against the converged beam) and within 0.01 % of its own mesh-converged
k (Richardson from 128/256 elements per side, the width model on 256); the table: docs/discretisation.md.

What the first check can catch: no absolute 3D or 2D k is stored, only ccx's ratios (3D / 2D, and the
prototype's beam / 2D), so k_3D is rebuilt from today's plane-strain beam and that beam cancels out of the
comparison: it checks the width model's correction (part / plane strain) against ccx's 3D / 2D ratio, not
the plane-strain beam itself (which test_continuum and test_fem_vs_ccx check against live and stored ccx)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from vsu.analysis.flexure.characterise import characterise
from vsu.design.schema import load_design
from vsu.paths import data_path

STORED = json.loads((Path(__file__).parent / "data" / "part_3d_issue18.json").read_text())
PRE_ISSUE12 = json.loads((Path(__file__).parent / "data" / "width_3d_issue12.json").read_text())


def _design(name: str):
    if name == "reference":  # the reference before issue 12 (git f4155c0), as the 3D runs had it
        return load_design("reference").with_changes(
            **PRE_ISSUE12["geometries"]["reference"], fillet_radius_mm=0.0, width_mm=60.0,
            youngs_modulus_GPa=190.0, poisson_ratio=0.3, name="reference_pre_issue12")
    return load_design(data_path("sensitivity", f"{name}.toml")).with_changes(fillet_radius_mm=0.0)


@pytest.mark.parametrize("name", sorted(STORED["designs"]))
def test_default_characterisation_against_3d_and_converged(name):
    case = STORED["designs"][name]
    d = _design(name)
    res = characterise(d, solid=False)  # no options: the part model, converged by default
    assert res.width_model == "plate-strip" and res.extrapolation is not None
    assert np.allclose(res.force_N, STORED["loads_N"])
    k_beam = res.width.stiffness_N_per_m  # the plane-strain beam the width model corrects (extrapolated)
    k_3d = (k_beam / (1 + np.array(case["beam_over_2d_minus_1_percent"]) / 100)
            * (1 + np.array(case["k_3d_over_2d_minus_1_percent"]) / 100))
    err = res.stiffness_N_per_m / k_3d - 1
    assert np.max(np.abs(err)) < 1.5e-3, 100 * err  # measured 0.089 % (reference, 100 N)
    converged = characterise(d, elements_per_side=256, extrapolate=True, solid=False)
    conv = res.stiffness_N_per_m / converged.stiffness_N_per_m - 1
    assert np.max(np.abs(conv)) < 1e-4, 100 * conv  # measured 0.0010 %
