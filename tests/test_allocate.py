"""vsu allocate: tolerances both ways. The allocated tolerances are confirmed by a Monte Carlo of the model
(2000 samples, >= 99 % within the requirement); each process's yield comes from its sourced tolerance."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_helpers import one_line, run

from vsu.analysis.allocation import allocate, capability, load_processes, sensitivities
from vsu.design import load_design

LOADS = (100.0, 500.0, 900.0)


@pytest.fixture(scope="module")
def sens():
    # the plane-strain beam (width_model "none"): these tests are about the allocation, and its Monte Carlo
    # characterises 2000 geometries (the part model's strip set-up per geometry would cost minutes here)
    plane = load_design("reference").with_changes(width_model="none")
    return sensitivities(plane, LOADS, elements_per_side=8)


def test_allocation_is_confirmed_by_a_monte_carlo_of_the_model(sens):
    alloc = allocate(sens, 0.005, against="nominal", samples=2000)
    assert alloc.feasible and alloc.samples == 2000
    assert alloc.model_yield >= 0.99
    tol = dict(zip(sens.keys, alloc.tolerances, strict=True))
    assert tol["thickness_mm"] < 1e-3  # the 0.37 mm sides to better than 1 um
    assert tol["thickness_mm"] < tol["corner_thickness_mm"] < tol["side_length_mm"]
    # the width's sensitivity is exact (k is proportional to it); the others are first-order differences
    np.testing.assert_allclose(sens.matrix[sens.keys.index("width_mm")], 1.0)


def test_process_yields_rank_with_their_tolerances(sens):
    procs = {p.key: p for p in load_processes()}
    assert {"wire_edm", "wire_edm_precision", "lpbf", "machining_plate"} <= set(procs)
    assert all(p.source for p in procs.values())
    y = {k: capability(sens, p, 0.005, "nominal", samples=0).surrogate_yield for k, p in procs.items()}
    assert y["wire_edm_precision"] > y["wire_edm"] > y["machining_plate"] > y["lpbf"]
    assert y["lpbf"] < 0.05  # tens of um cannot hold a 0.37 mm side to 0.5 % of k


def test_cli_allocate(capsys):
    status, out, err = run(["allocate", "reference", "--against", "nominal", "--loads", "100,500,900",
                            "--elements-per-side", "8", "--samples", "50", "--process-samples", "0",
                            "--json"], capsys)
    assert status == 0, err
    res = json.loads(out)
    assert res["feasible"] and len(res["processes"]) >= 4
    assert all(not p["holds"] for p in res["processes"] if p["key"] == "lpbf")
    # against eq. (1) a coarse 8-element model is itself 6 % off: no tolerance can hold it, exit 1
    status, out, err = run(["allocate", "reference", "--loads", "100,500,900", "--elements-per-side", "8",
                            "--samples", "10", "--process-samples", "0"], capsys)
    assert status == 1 and "does not meet the requirement" in out
    status, _, err = run(["allocate", "reference", "--requirement", "2"], capsys)
    assert status == 2 and one_line(err) and "--requirement" in err
