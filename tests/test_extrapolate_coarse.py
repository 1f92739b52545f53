"""Richardson extrapolation on a coarse given mesh: a design whose taper ends add nodes to the half mesh
(so that n / 2 stations hold more than n / 2 elements) still gets two nested meshes, the fine one the
bisection of the coarse, and says which it used (was an IndexError, "internal error", at n = 4..16 for
three shipped designs)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_helpers import completed

from vsu.analysis.flexure.characterise import characterise
from vsu.design.schema import load_design

DESIGN = "data/variants/ti6al4v_3.toml"  # side_stations(4) has 6 elements: n = 8 gave one mesh only


@pytest.mark.parametrize("n", [8, 12])
def test_nested_meshes_on_a_coarse_given_mesh(n):
    design = load_design(DESIGN)
    res = characterise(design, [100.0, 500.0, 900.0], n, extrapolate=True, width_model="none")
    coarse, fine = res.extrapolation.elements_per_side
    assert fine == 2 * coarse and fine >= n
    # the extrapolated k is closer to the default converged one (32/64) than the fine mesh alone
    plain = characterise(design, [100.0, 500.0, 900.0], fine, width_model="none")
    conv = characterise(design, [100.0, 500.0, 900.0], width_model="none")
    err_ext = np.abs(res.stiffness_N_per_m / conv.stiffness_N_per_m - 1)
    err_plain = np.abs(plain.stiffness_N_per_m / conv.stiffness_N_per_m - 1)
    assert np.all(err_ext < err_plain)


def test_cli_coarse_extrapolated_mesh_is_not_an_internal_error():
    cp = completed("characterise", DESIGN, "--elements-per-side", "8", "--extrapolate", "--width-model",
                   "none", "--json")
    assert cp.returncode == 0, cp.stderr
    assert "internal error" not in cp.stderr
    json.loads(cp.stdout)
