"""vsu tolerance: the Monte Carlo engine against the closed form of a linear toy model, the flexure's
thickness sensitivity against a finite difference (the issue's 1.6 % at 900 N), executors, the CLI."""

import json
import math

import numpy as np
import pytest
from cli_helpers import completed

from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.studies.executor import open_executor
from vsu.analysis.studies.tolerance import Tolerance, monte_carlo, sample_inputs, tolerance_study
from vsu.design import load_design
from vsu.errors import InputError
from vsu.report.tolerance import model_of, summary_frame, tolerance_lines

B = np.array([2.0, -5.0])


def toy(task, values):
    """y = 3 + 2 x1 - 5 x2 (the task is unused)."""
    return {"y": 3.0 + float(B @ np.asarray(values))}


def test_linear_toy_matches_its_closed_form():
    x0 = np.array([1.0, 2.0])
    tols = [Tolerance("x1", 0.1), Tolerance("x2", 0.2, "uniform")]
    r = monte_carlo(toy, None, x0, tols, samples=4000, seed=1)
    mean = 3.0 + B @ x0
    std = math.sqrt((2.0 * 0.1) ** 2 + (5.0 * 0.2) ** 2)  # a uniform of standard deviation 0.2
    s = r.spreads["y"]
    assert s.mean == pytest.approx(mean, abs=1e-3 * std)  # a Latin hypercube: far tighter than 1/sqrt(n)
    assert s.std == pytest.approx(std, rel=0.01)
    assert s.p50 == pytest.approx(mean, abs=0.02 * std)
    # the first-order model of a linear model is exact: b_i sigma_i per sigma, b_i x0_i / y0 per cent per %
    assert r.sensitivity["y"]["x1"].per_sigma == pytest.approx(2.0 * 0.1, rel=1e-9)
    assert r.sensitivity["y"]["x2"].per_sigma == pytest.approx(-5.0 * 0.2, rel=1e-9)
    assert r.sensitivity["y"]["x2"].percent_per_percent == pytest.approx(-5.0 * 2.0 / mean, rel=1e-9)
    assert r.r2["y"] == pytest.approx(1.0, abs=1e-12)


def test_sample_distributions():
    x = sample_inputs([0.0, 10.0], [Tolerance("a", 1.0), Tolerance("b", 0.5, "uniform")], 2000, seed=3)
    assert np.std(x[:, 0]) == pytest.approx(1.0, rel=0.02)
    assert np.all(np.abs(x[:, 1] - 10.0) <= 0.5 * math.sqrt(3.0))
    assert np.std(x[:, 1]) == pytest.approx(0.5, rel=0.02)
    with pytest.raises(InputError, match="sigma"):
        Tolerance("a", -1.0)


def test_thickness_moves_k_at_900N_by_about_1_6_percent():
    """+1 % mid-side thickness: about -1.6 % in k at 900 N (README: -1.63 % at 64 elements), from the Monte
    Carlo regression and from a finite difference alike; processes give the same samples as serial."""
    d = load_design("reference")
    h = d.geometry.thickness_m * 1e3
    tol = [Tolerance("thickness_mm", 0.01 * h)]
    serial = tolerance_study(d, tol, samples=10, elements_per_side=16, seed=4)
    with open_executor(2) as info:
        procs = tolerance_study(d, tol, samples=10, elements_per_side=16, seed=4, info=info)
    for q in serial.outputs:
        assert np.array_equal(serial.outputs[q], procs.outputs[q], equal_nan=True), q
    sens = serial.sensitivity["k_at_900N_N_per_m"]["thickness_mm"].percent_per_percent
    k0 = characterise(d, None, 16, solid=False).stiffness_N_per_m[-1]
    k1 = characterise(d.with_changes(thickness_mm=1.01 * h), None, 16, solid=False).stiffness_N_per_m[-1]
    assert sens == pytest.approx(100 * (k1 / k0 - 1), abs=0.1)
    assert -1.8 < sens < -1.4
    assert serial.failed == 0 and "table1_1-a_t1_N" in serial.spreads
    assert serial.spreads["table1_1-a_t1_N"].std > 0


def test_the_default_is_characterises_default_accuracy():
    """No mesh given: every sample as ``characterise`` with no mesh gives it (the part model,
    Richardson-extrapolated from 32/64), its model and error estimate per load kept and summarised."""
    d = load_design("reference")
    res = tolerance_study(d, [Tolerance("thickness_mm", 0.004)], samples=2, loads_N=[100, 500, 900],
                          joint=False)
    r = characterise(d, [100, 500, 900], solid=False)
    assert res.nominal_outputs["k_at_900N_N_per_m"] == r.stiffness_N_per_m[-1]
    assert res.nominal_details["discretisation"] == r.discretisation and r.extrapolation is not None
    assert res.details["width_model"] == ["plate-strip"] * 2
    assert res.nominal_details["stiffness_error_estimate_at_900N_N_per_m"] == \
        r.stiffness_error_estimate_N_per_m[-1] > 0
    model = model_of(res)
    assert model["width_model"] == "plate-strip" and 0 < model["max_stiffness_error_estimate_percent"] < 0.01
    assert "Richardson-extrapolated from 32/64" in tolerance_lines(res)[1]
    row = summary_frame(res).set_index("quantity").loc["k_at_900N_N_per_m"]
    assert row["nominal_error_estimate"] == r.stiffness_error_estimate_N_per_m[-1]
    assert row["max_error_estimate"] > 0 and row["width_model"] == "plate-strip"


def test_cli(tmp_path):
    out = completed("tolerance", "reference", "--sigma", "thickness_mm=0.004", "--sigma", "width_mm=0.05",
                    "--distribution", "width_mm=uniform", "--samples", "6", "--elements-per-side", "8",
                    "--width-model", "none",  # about the CLI: a small mesh, the plane-strain beam
                    "--workers", "1", "--json", "--out", tmp_path)  # in-process (tests/cli_helpers.py)
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["samples"] == 6 and d["quantities"]["range"]["n"] == 6
    assert d["model"]["width_model"] == "none"
    assert d["model"]["discretisation"].startswith("8 elements per side")
    names = ["tolerance.pdf", "tolerance_samples.csv", "tolerance_sensitivity.csv", "tolerance_summary.csv"]
    assert sorted(p.name for p in tmp_path.iterdir()) == names
    summary = (tmp_path / "tolerance_summary.csv").read_text().splitlines()
    assert summary[0].startswith("quantity,unit,nominal,mean,std,")  # the unit of each row's values
    units = dict(line.split(",")[:2] for line in summary[1:])
    assert units["k_at_900N_N_per_m"] == "N/m" and units["range"] == "-"
    assert d["quantities"]["k_at_900N_N_per_m"]["unit"] == "N/m"
    sens = (tmp_path / "tolerance_sensitivity.csv").read_text().splitlines()
    assert sens[0].startswith("quantity,unit,input,input_unit,sigma,")
    assert any(",thickness_mm,mm,0.004," in line for line in sens[1:])
    bad = completed("tolerance", "reference", "--sigma", "thickness_mm")
    assert bad.returncode == 2 and "--sigma" in bad.stderr
    bad = completed("tolerance", "reference", "--sigma", "thickness_mm=0.004", "--elements-per-side", "7",
                    "--extrapolate", "--workers", "1", "--out", tmp_path / "bad")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "--elements-per-side" in bad.stderr
    assert not (tmp_path / "bad").exists()
