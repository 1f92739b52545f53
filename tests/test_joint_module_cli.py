"""``vsu joint stiffness`` and ``vsu joint swtd MODULE.toml`` in-process: the JSON contracts, the exit
statuses (1 with the LP's certificate when infeasible, 2 with one line for bad input)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_helpers import one_line, run

from vsu.paths import data_path

MODULE = str(data_path("joints", "spherical_6wire.toml"))
PAPER = str(data_path("joints", "paper_1dof.toml"))


def test_stiffness_json_contract(capsys):
    status, out, _ = run(["joint", "stiffness", MODULE, "--rotation-deg", "5,-3,8", "--tensions",
                          "300,420,510,230,600,350", "--json"], capsys)
    assert status == 0
    doc = json.loads(out)
    assert len(doc["torque_Nm"]) == 3 and np.array(doc["stiffness_Nm_per_rad"]).shape == (3, 3)
    k = np.array(doc["stiffness_Nm_per_rad"])
    assert np.allclose(np.linalg.eigvalsh(0.5 * (k + k.T)), doc["symmetric_eigenvalues_Nm_per_rad"])


def test_swtd_json_contract_and_equilibrium(capsys):
    status, out, _ = run(["joint", "swtd", MODULE, "--rotation-deg", "5,-3,8", "--torque", "2,-1,0.5",
                          "--stiffness-diagonal", "300,300,80", "--tension-limits", "100,900", "--json"],
                         capsys)
    assert status == 0
    doc = json.loads(out)
    for key in ("tensions_N", "stiffness_Nm_per_rad", "residual_Nm_per_rad", "feasible", "binding"):
        assert key in doc
    assert doc["feasible"] and len(doc["tensions_N"]) == 6 and doc["equilibrium_error_Nm"] <= 1e-9
    status, out, _ = run(["joint", "stiffness", MODULE, "--rotation-deg", "5,-3,8", "--tensions",
                          ",".join(repr(t) for t in doc["tensions_N"]), "--json"], capsys)
    assert np.allclose(json.loads(out)["torque_Nm"], [2, -1, 0.5], atol=1e-9)


def test_swtd_of_the_paper_module_file(capsys):
    status, out, _ = run(["joint", "swtd", PAPER, "--rotation-deg", "3", "--torque", "2",
                          "--stiffness-matrix", "368.66", "--json"], capsys)
    assert status == 0
    doc = json.loads(out)
    assert abs(doc["stiffness_Nm_per_rad"][0][0] - 368.66) <= 1e-6


def test_infeasible_exit_1_with_the_certificate(capsys):
    status, out, err = run(["joint", "swtd", MODULE, "--rotation-deg", "5,-3,8", "--torque", "200,0,0",
                            "--max-min-eigenvalue", "--json"], capsys)
    assert status == 1 and one_line(err) and "LP certificate" in err
    assert json.loads(out)["feasible"] is False


BAD_MODULE = """
[joint]
type = "spherical"
[[wire]]
static_point_mm = [70, 0, -80]
moving_point_mm = [{m}]
[[wire]]
static_point_mm = [0, 70, -80]
moving_point_mm = [0, 50, 60]
[[wire]]
static_point_mm = [-70, 0, -80]
moving_point_mm = [-50, 0, 60]
[[wire]]
static_point_mm = [0, -70, -80]
moving_point_mm = [0, -50, 60]
"""


@pytest.mark.parametrize("argv, needle", [
    (["stiffness", MODULE, "--rotation-deg", "5,-3,nan", "--tensions", "300,300,300,300,300,300"], "NaN"),
    (["stiffness", MODULE, "--rotation-deg", "100,0,0", "--tensions", "300,300,300,300,300,300"],
     "passes through the"),
    (["stiffness", MODULE, "--rotation-deg", "0,0,0", "--tensions", "300,300,300"], "6 tensions"),
    (["swtd", MODULE, "--rotation-deg", "0,0,0", "--torque", "1,2", "--max-min-eigenvalue"], "--torque"),
    (["swtd", MODULE, "--rotation-deg", "0,0,0", "--torque", "1,2,3"], "one target"),
    (["swtd", MODULE, "--rotation-deg", "0,0,0", "--torque", "1,2,3", "--stiffness-matrix", "1,2"],
     "9 comma-separated"),
    (["swtd", "--torque", "2", "--angle", "0.05", "--max-min-eigenvalue"], "needs MODULE.toml"),
    # an A:B:STEP range is quoted as written and answered with its form (was '1,2' and "comma-separated")
    (["map", MODULE, "--about", "z", "--angles-deg=1:2"], "'1:2': expected A:B:STEP"),
    (["map", MODULE, "--about", "z", "--angles-deg=0:x:10"], "'0:x:10': expected A:B:STEP"),
    (["map", MODULE, "--about", "z", "--angles-deg=0:inf:10"], "'0:inf:10': expected A:B:STEP"),
])
def test_bad_input_one_line_exit_2(argv, needle, capsys):
    status, _, err = run(["joint", *argv], capsys)
    assert status == 2 and one_line(err) and needle in err, err


@pytest.mark.parametrize("moving, needle", [("0, 0, 0", "joint centre"), ("50, 0, 60", "singular")])
def test_bad_module_files(tmp_path, capsys, moving, needle):
    """A moving point on O; four radial wires (no torque about z: a singular Jacobian)."""
    path = tmp_path / "bad.toml"
    path.write_text(BAD_MODULE.format(m=moving))
    status, _, err = run(["joint", "stiffness", str(path), "--rotation-deg", "0,0,0", "--tensions",
                          "300,300,300,300"], capsys)
    assert status == 2 and one_line(err) and needle in err, err


def test_map_json_and_exit_1_where_no_tensions_balance(capsys):
    status, out, err = run(["joint", "map", MODULE, "--about", "z", "--angles-deg=10:20:10", "--json"],
                           capsys)
    doc = json.loads(out)
    assert status == 1 and "LP certificate" in err
    ok, bad = doc["poses"]
    assert ok["feasible"] and not bad["feasible"]
    assert ok["diagonal_min_Nm_per_rad"][2] <= ok["diagonal_max_Nm_per_rad"][2]
