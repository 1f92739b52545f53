"""Calibration: recovers a known parameter, and says plainly when a target cannot be met."""

import json

import numpy as np
import pytest
from cli_helpers import completed

from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.flexure.law import QuadraticLaw
from vsu.analysis.studies.calibrate import Parameter, Target, calibrate, target_from_law
from vsu.cli.calibrate import parse_parameter
from vsu.design import load_design
from vsu.errors import InputError
from vsu.paths import data_path

REFERENCE = data_path("designs", "reference.toml")


def test_recovers_a_known_thickness():
    base = load_design(REFERENCE)
    truth = base.with_changes(thickness_mm=0.40)
    loads = (100.0, 500.0, 900.0)
    tr = characterise(truth, loads, 16, solid=False, dense_points=3)
    target = Target(np.array(loads), tr.stiffness_N_per_m, name="known design")
    res = calibrate(base, target, [Parameter("thickness_mm", 0.3, 0.5)], elements_per_side=16)
    assert res.met, res.message
    assert res.parameters["thickness_mm"] == pytest.approx(0.40, rel=1e-4)
    assert res.max_rel_error < 1e-4


def test_impossible_target_is_reported_not_hidden():
    base = load_design(REFERENCE)
    soft = QuadraticLaw(0.0, 1.0, 100.0, name="far too soft")  # ~1 kN/m: not reachable in these bounds
    res = calibrate(base, target_from_law(soft, (100.0, 500.0, 900.0)),
                    [Parameter("thickness_mm", 0.35, 0.4)], elements_per_side=16, max_evaluations=40)
    assert not res.met
    assert "cannot be met" in res.message and "thickness_mm" in res.message


def test_safety_limit_is_enforced_or_reported():
    base = load_design(REFERENCE)
    res = calibrate(base, target_from_law(QuadraticLaw(0.47, 118.05, 21852.34), (100.0, 500.0, 900.0)),
                    [Parameter("thickness_mm", 0.3, 0.45)], min_safety_factor=5.0, elements_per_side=16,
                    max_evaluations=40)
    assert not res.met and "safety factor" in res.message


def test_parameter_parsing():
    assert parse_parameter("thickness_mm=0.3:0.6") == Parameter("thickness_mm", 0.3, 0.6)
    for bad in ("thickness_mm", "thickness_mm=0.6:0.3", "x=a:b"):
        with pytest.raises(InputError):
            parse_parameter(bad)


def _target_csv(path, design, loads=(100.0, 500.0, 900.0), n=16):
    r = characterise(design, loads, n, solid=False, dense_points=3)
    path.write_text("force_N,stiffness_N_per_m\n" + "".join(f"{float(t)!r},{float(k)!r}\n" for t, k in
                                                            zip(r.force_N, r.stiffness_N_per_m, strict=True)))
    return path


def _cli(*args):
    """The command line in-process (tests/cli_helpers.completed): its statuses, messages and files."""
    return completed("calibrate", *args)


def test_cli_calibrate_writes_a_loadable_design(tmp_path):
    target = _target_csv(tmp_path / "target.csv", load_design(REFERENCE).with_changes(thickness_mm=0.37))
    out = tmp_path / "cal.toml"
    r = _cli(REFERENCE, "--free", "thickness_mm=0.35:0.39", "--target", target, "--elements-per-side", "16",
             "--out", out, "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert {"met", "message", "parameters", "max_rel_error", "min_safety_factor", "fit", "warnings"} <= set(d)
    assert d["met"] and d["written"] == str(out)
    cal = load_design(out)
    assert 0.35 <= cal.geometry.thickness_m * 1e3 <= 0.39
    assert "calibrated" in cal.provenance and "NOT MET" not in cal.provenance + cal.description
    bad = _cli(REFERENCE, "--free", "nonsense=1:2")
    assert bad.returncode == 2 and "Traceback" not in bad.stderr


def test_parallel_starts_give_the_serial_result():
    """Three starts (the design's values, then a Sobol sample of the bounds) on two processes: the same
    design as one after the other in this process."""
    from vsu.analysis.studies.executor import open_executor

    base = load_design(REFERENCE)
    target = target_from_law(QuadraticLaw(0.47, 118.05, 21852.34), (100.0, 500.0, 900.0))
    params = [Parameter("thickness_mm", 0.33, 0.42), Parameter("half_angle_deg", 25.0, 30.0)]
    kw = {"elements_per_side": 8, "max_evaluations": 15, "starts": 3}
    serial = calibrate(base, target, params, **kw)
    with open_executor(2) as info:
        parallel = calibrate(base, target, params, info=info, **kw)
    assert parallel.parameters == serial.parameters
    assert parallel.evaluations == serial.evaluations and parallel.message == serial.message
    # the budget is shared out (14 searches: 5, 5, 4) and counted: the first start alone with its share
    assert serial.evaluations <= 15
    one = calibrate(base, target, params, elements_per_side=8, max_evaluations=6)
    assert serial.max_rel_error <= one.max_rel_error


def test_unmet_target_does_not_write_out_unless_asked(tmp_path):
    """An unmet target exits 1 and leaves --out alone; --write-anyway writes it, saying what it misses."""
    soft = ("--law", "0,1,100", "--loads", "100:900:400")  # ~1 kN/m: far out of reach
    out = tmp_path / "cal.toml"
    r = _cli(REFERENCE, "--free", "thickness_mm=0.35:0.39", *soft, "--elements-per-side", "16",
             "--max-evaluations", "12", "--out", out)
    assert r.returncode == 1 and not out.exists()
    assert "not written" in r.stderr and "--write-anyway" in r.stderr
    r = _cli(REFERENCE, "--free", "thickness_mm=0.35:0.39", *soft, "--elements-per-side", "16",
             "--max-evaluations", "12", "--out", out, "--write-anyway", "--quiet")
    assert r.returncode == 1 and out.exists() and r.stderr == ""
    cal = load_design(out)
    assert cal.description.startswith("TARGET NOT MET") and "misses the target" in cal.description
    assert "TARGET NOT MET" in cal.provenance
    assert "regenerates the paper's eq. (1)" not in cal.description  # not the input's description


@pytest.mark.parametrize("budget", [2, 5, 15])
def test_budget_counts_every_evaluation(budget):
    """--max-evaluations 5 once ran 59 characterisations (least squares' Jacobians were not counted)."""
    base = load_design(REFERENCE)
    seen = []
    res = calibrate(base, target_from_law(QuadraticLaw(0.47, 118.05, 21852.34), (100.0, 500.0, 900.0)),
                    [Parameter("thickness_mm", 0.3, 0.45), Parameter("half_angle_deg", 20, 35)],
                    elements_per_side=16, max_evaluations=budget,
                    progress=lambda done, total, best: seen.append((done, total)))
    assert res.evaluations <= budget
    assert seen and max(d for d, _ in seen) == res.evaluations and {t for _, t in seen} == {budget}
    if not res.met:
        assert f"budget ({budget}) ran out" in res.message


def test_cli_shows_no_progress_lines_when_stderr_is_not_a_terminal(tmp_path):
    r = _cli(REFERENCE, "--free", "thickness_mm=0.35:0.39", "--loads", "100:900:400", "--elements-per-side",
             "16", "--max-evaluations", "10")
    assert r.returncode in (0, 1)
    # stderr is not a terminal here: no progress at all (a bar on a terminal, never a line per evaluation)
    assert "evaluations, best max error" not in r.stderr and "\r" not in r.stderr
