"""``vsu joint swtd`` and ``vsu joint table1`` through the command line: ``vsu.cli.main`` in-process
(tests/cli_helpers.completed: the parser, the error boundary, stdout and stderr; no interpreter start each),
the JSON contract once in a real process."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from cli_helpers import completed

ROOT = Path(__file__).resolve().parents[1]


def run(*args, real=False):
    if real:
        return subprocess.run([sys.executable, "-m", "vsu", "joint", *args], capture_output=True, text=True,
                              cwd=ROOT, timeout=60)
    return completed("joint", *args, cwd=ROOT)


def test_swtd_json_contract():
    out = run("swtd", "--torque", "2", "--angle", "0.0524", "--stiffness", "368.66", "--json",
              "--dx", "paper", real=True)
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert {"solutions", "stiffness_range_Nm_per_rad", "dx_model", "D_x", "J_x"} <= set(d)
    assert d["dx_model"] == "paper"
    feas = [s for s in d["solutions"] if s["feasible"]]
    assert len(feas) == 1 and abs(feas[0]["t1_N"] - 194.77) < 1.0 and abs(feas[0]["t2_N"] - 150.58) < 1.0
    lo, hi = d["stiffness_range_Nm_per_rad"]
    assert lo < 368.66 < hi
    assert len(d["J_x"]) == 2


def test_swtd_text_and_custom_law_and_wire():
    out = run("swtd", "--torque", "-2", "--angle", "0.0349", "--stiffness", "300",
              "--law", "0.47,118.05,21852.34", "--wire-stiffness", "1e6", "--t-min", "50", "--t-max", "1000")
    assert out.returncode == 0, out.stderr
    assert "feasible" in out.stdout and "D_x: exact" in out.stdout


def test_swtd_infeasible_names_range():
    out = run("swtd", "--torque", "3", "--angle", "0.2", "--stiffness", "150", "--json")
    assert out.returncode == 1
    d = json.loads(out.stdout)
    assert d["feasible"] is False
    assert "below the minimum 304 N m/rad reachable at theta = 0.2 rad, tau = 3 N m" in out.stderr
    assert "Traceback" not in out.stderr


@pytest.mark.parametrize("args", [
    ("--torque", "nan", "--angle", "0.1", "--stiffness", "300"),
    ("--torque", "1", "--angle", "1.6", "--stiffness", "300"),
    ("--torque", "1", "--angle", "0.1", "--stiffness", "-300"),
    ("--torque", "1", "--angle", "0.1", "--stiffness", "300", "--t-min", "-5"),
    ("--torque", "1", "--angle", "0.1", "--stiffness", "300", "--t-min", "900", "--t-max", "100"),
    ("--torque", "1", "--angle", "0.1", "--stiffness", "300", "--dx", "printed"),
    ("--torque", "1", "--angle", "abc", "--stiffness", "300"),
])
def test_swtd_bad_input_exit_2(args):
    out = run("swtd", *args)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    lines = [ln for ln in out.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "expected" in lines[0]


def test_table1_json():
    out = run("table1", "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert [c["case"] for c in d["cases"]] == ["1-a", "1-b", "2-a", "2-b"]
    assert d["max_abs_diff_N"]["exact"] < 2.0 and d["max_abs_diff_N"]["paper"] < 1.0
    txt = run("table1", "--dx", "exact")
    assert txt.returncode == 0 and "1-a" in txt.stdout and "- Table 1 -" in txt.stdout


@pytest.mark.parametrize("extra,needle", [
    (("--law", "0,0,0"), "--law [N/m] = '0,0,0': expected k_v(t) > 0 and finite for every tension in "
     "[100, 900] N"),
    (("--law=-1,0,1000", "--wire-stiffness", "1e5"), "--law [N/m] = '-1,0,1000'"),
    (("--t-max", "1e200"), "--t-max [N] = 1e+200"),
    (("--torque", "1e300"), "--torque [N m] = 1e+300"),
    (("--stiffness", "1e10"), "--stiffness [N m/rad] = 10000000000.0"),
    (("--wire-stiffness", "inf"), "--wire-stiffness [N/m] = inf"),
    (("--wire-stiffness", "0"), "--wire-stiffness [N/m] = 0.0"),
])
def test_swtd_bad_law_and_bounds_exit_2(extra, needle):
    base = {"--torque": "2", "--angle": "0.05", "--stiffness": "300"}
    args = [a for k, v in base.items() if k not in extra for a in (k, v)]
    out = run("swtd", *args, *extra)
    assert out.returncode == 2, out.stdout + out.stderr
    lines = [ln for ln in out.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and needle in lines[0], out.stderr
    assert out.stdout == ""


def test_swtd_bad_joint_file_exit_2(tmp_path):
    bad = tmp_path / "latin1.toml"
    bad.write_bytes('name = "gel\xe9nk"\n'.encode("latin-1"))
    for path in (str(tmp_path), str(bad)):
        out = run("swtd", "--torque", "2", "--angle", "0.05", "--stiffness", "300", "--joint", path)
        assert out.returncode == 2
        assert out.stderr.startswith(f"vsu joint: error: --joint = '{path}': expected a readable UTF-8 TOML "
                                     "joint file"), out.stderr
        assert len(out.stderr.strip().splitlines()) == 1


def test_table1_exit_1_names_the_case_without_a_root():
    # eq. (1) scaled by 1.1 (0.517, 129.855, 24037.574): case 2-b cannot reach K_des = 291.54 Nm/rad
    for fmt in ((), ("--json",)):
        out = run("table1", "--law", "0.517,129.855,24037.574", *fmt)
        assert out.returncode == 1, out.stderr
        assert "analysis failed: case 2-b has no feasible tension pair (D_x exact, paper)" in out.stderr
        assert "below the minimum" in out.stderr and "Traceback" not in out.stderr
        if fmt:
            d = json.loads(out.stdout)
            assert d["max_abs_diff_N"] == {"exact": None, "paper": None}
        else:
            assert "2-b" in out.stdout and "1-a" in out.stdout
            assert "max |ours - Table 1| (D_x exact): nan (a case has no feasible root)" in out.stdout


def test_extrapolation_warning_on_stderr(monkeypatch, capsys):
    import numpy as np

    from vsu.cli import joint as cli_joint
    from vsu.cli import main

    class Fitted:
        name = "fitted"
        fit_range_N = (100.0, 900.0)

        def stiffness(self, t):
            t = np.asarray(t, dtype=float)
            return 0.47 * t * t + 118.05 * t + 21852.34

    monkeypatch.setattr(cli_joint, "_law", lambda args: Fitted())
    rc = main(["joint", "swtd", "--torque", "2", "--angle", "0.05", "--stiffness", "300", "--t-min", "50",
               "--t-max", "1000", "--json"])
    out = capsys.readouterr()
    warning = "law fitted on 100..900 N, extrapolated to the tension limits 50..1000 N"
    assert rc == 0
    assert out.err == f"vsu joint: warning: {warning}\n"
    assert json.loads(out.out)["warnings"] == [warning]


def test_json_is_strict_with_infeasible_nan_fields():
    out = run("swtd", "--torque", "300", "--angle", "0.2", "--stiffness", "150", "--json")
    assert out.returncode == 1
    d = json.loads(out.stdout, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    assert d["stiffness_range"] is None and d["warnings"] == []


def test_torque_and_stiffness_take_a_unit_as_the_angle_does():
    plain = run("swtd", "--torque", "2", "--angle", "0.0524", "--stiffness", "368.66", "--json")
    assert plain.returncode == 0, plain.stderr
    cases = (("2Nm", "368.66Nm/rad"), ("2 N m", "368.66 N m/rad"), ("2", "368.66Nm_per_rad"))
    for torque, stiffness in cases:
        out = run("swtd", "--torque", torque, "--angle", "0.0524", "--stiffness", stiffness, "--json")
        assert out.returncode == 0 and out.stdout == plain.stdout, (torque, stiffness, out.stderr)


def test_a_torque_in_another_unit_is_one_line_naming_the_option(capsys):
    from vsu.cli import main

    assert main(["joint", "swtd", "--torque", "2kN", "--angle", "0.05", "--stiffness", "300"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--torque" in err and "Nm" in err
