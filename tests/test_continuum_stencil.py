"""``vsu validate``'s k without stencil error (issue 18): the deck's load schedule and difference formula
(``continuum_deck.load_schedule``, ``run.central_stiffness``) applied to the beam model's own curve, against
the beam's exact (condensed) tangent: within 0.01 % at every reported load, 100 N included, at the coarse
meshes' 50 N steps and the medium ones' 25 N. No ccx."""

from __future__ import annotations

import numpy as np
import pytest

from vsu.analysis.continuum.run import central_stiffness
from vsu.analysis.flexure.characterise import characterise
from vsu.design.rhombus.continuum_deck import derivative_weights, load_schedule
from vsu.design.schema import load_design
from vsu.paper import PAPER_LOADS_N
from vsu.paths import data_path

DESIGNS = ["reference", data_path("sensitivity", "uniform_sides.toml")]


@pytest.mark.parametrize("design", DESIGNS, ids=["reference", "uniform_sides"])
@pytest.mark.parametrize("step", [50.0, 25.0])
def test_stencil_error_below_1e4_on_the_beams_curve(design, step):
    d = load_design(design)
    sched = load_schedule(PAPER_LOADS_N, step)
    assert sched.steps_N[-1] == pytest.approx(900.0 + 2 * step)  # no step beyond the old schedule's
    assert len(sched.steps_N) == round((900.0 + 2 * step) / step)  # a uniform grid: as many steps as before
    curve = characterise(d, sched.steps_N, 32, solid=False, width_model="none", dense_points=3)
    delta, k = central_stiffness(sched, curve.elongation_m)
    exact = characterise(d, PAPER_LOADS_N, 32, solid=False, width_model="none", dense_points=3)
    assert np.allclose(delta, exact.elongation_m, rtol=1e-12)
    err = k / exact.stiffness_N_per_m - 1.0
    assert np.max(np.abs(err)) < 1e-4, err  # measured 6.2e-5 (uniform_sides, 100 N, 50 N steps)
    if step == 50.0:  # the old five-point central difference, s = min(step, t / 2), on the same curve
        t = np.r_[0.0, sched.steps_N]
        dl = np.r_[0.0, curve.elongation_m]
        old = 1.0 / (np.interp([0.0, 50.0, 150.0, 200.0], t, dl) @ np.array([1, -8, 8, -1]) / 600.0)
        assert old / exact.stiffness_N_per_m[0] - 1.0 > 4e-4  # +0.07..+0.12 % at 100 N (issue 18)


def test_derivative_weights_are_exact_for_sextics():
    x = np.array([0.0, 50.0, 100.0, 133.0, 150.0, 200.0, 250.0])
    w = derivative_weights(x, 100.0)
    for p in range(7):
        assert w @ (x / 100.0) ** p == pytest.approx(p / 100.0 if p else 0.0, abs=1e-12)


def test_user_loads_off_the_grid_are_step_ends():
    sched = load_schedule([125.0, 450.0], 50.0)
    assert {125.0, 450.0} <= set(sched.steps_N)
    assert all(len(s) == 7 and t in s for t, s in zip(sched.loads_N, sched.stencils_N, strict=True))
    assert max(np.diff((0.0, *sched.steps_N))) <= 50.0 + 1e-9
