"""The CalculiX deck run through ccx: small-load stiffness against the rigid-corner closed form.

k_v = dt/d(delta), delta the elongation of AC and t the pull at A and at C. For uniform sides with rigid
corners each side is a fixed-guided beam carrying t/2 along AC, and

    k0 = 1 / (cos^2(a) L / (E A) + sin^2(a) L^3 / (12 E I)),   A = w h, I = w h^3 / 12,

with E the design's effective (here plate) modulus. ccx expands the beams into bricks, which include
shear deformation (Timoshenko): its compliance relative to bending is 2 (1 + nu) h^2 / (kappa L^2)
= 2.1e-4 for this design (kappa = 5/6), far below the 1 % tolerance; the FE discretisation error
(0.2 % at 20 B32 elements per side, converging from above) dominates. The small-load secant at 0.1 N
differs from the tangent at 0 by about 0.03 % (the law's slope dk/dt ~ 118 N/m per N); Richardson
extrapolation with 0.2 N removes most of that.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pytest
from design_helpers import example

from vsu.analysis.continuum import ccx
from vsu.design.rhombus import ccx_deck as export
from vsu.design.rhombus.offsets import corner_offsets
from vsu.paper import PAPER_LOADS_N

pytestmark = [pytest.mark.ccx,
              pytest.mark.skipif(ccx.ccx_available() is None, reason="CalculiX ccx not installed")]

log = logging.getLogger(__name__)


def closed_form_k0(flexible: bool = False) -> float:
    """k0 of the sides as fixed-guided beams of length L, or (``flexible``) of the flexible length between
    the rigid corner offsets, which the deck models exactly in the quarter model (supports at A', B')."""
    a = math.radians(27.1)
    L, h, w = 0.056, 0.455e-3, 0.040
    if flexible:
        off = corner_offsets(example())
        L -= off.acute_m + off.obtuse_m
    E = 190e9 / (1 - 0.3 ** 2)
    A, inertia = w * h, w * h ** 3 / 12
    return 1 / (math.cos(a) ** 2 * L / (E * A) + math.sin(a) ** 2 * L ** 3 / (12 * E * inertia))


def small_load_stiffness(result) -> float:
    s = result.secant_stiffness_N_per_m
    return 2 * s[0] - s[1]  # Richardson: secant(t) = k0 + k' t / 2 + ...


@pytest.mark.parametrize("model,element,n", [("full", "B32", 20), ("quarter", "B32", 20),
                                             ("quarter", "B31", 20), ("quarter", "B32", 40)])
def test_small_load_stiffness_matches_closed_form(model, element, n, tmp_path):
    assert closed_form_k0() == pytest.approx(21580.9, rel=1e-5)
    k0 = closed_form_k0(flexible=True)
    deck = export.write_inp(example(), tmp_path / "deck.inp", elements_per_side=n, loads_N=[0.1, 0.2],
                            model=model, element=element)
    r = ccx.run_ccx(deck, workdir=tmp_path / "run")
    k = small_load_stiffness(r)
    log.info("%s %s n=%d: k_ccx = %.2f N/m, closed form %.2f N/m, ratio %.5f", model, element, n, k, k0,
             k / k0)
    assert k == pytest.approx(k0, rel=0.01)
    assert k / k0 - 1 < (0.004 if n == 20 else 0.001)  # measured: +0.18 % (20 B32), +0.02 % (40 B32)


def test_full_and_quarter_agree_and_stiffen_up_to_900_N(tmp_path):
    loads = PAPER_LOADS_N
    q = ccx.ccx_characterise(example(), loads_N=loads, model="quarter", elements_per_side=20)
    assert q.completed and np.array_equal(q.loads_N, loads)
    assert np.all(np.diff(q.elongation_m) > 0)
    k = q.tangent_stiffness_N_per_m
    assert np.all(np.diff(k) > 0)  # stiffening
    assert k[-1] > 10 * closed_form_k0()  # measured: ~506 kN/m at 900 N vs 21.6 kN/m at 0
    assert 5e-3 < q.elongation_m[-1] < 20e-3  # measured: 9.40 mm
    f = ccx.ccx_characterise(example(), loads_N=[100.0], model="full", elements_per_side=20)
    assert f.elongation_m[0] == pytest.approx(q.elongation_m[0], rel=1e-4)  # the full model's corner links
