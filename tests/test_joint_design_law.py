"""The fitted law of a characterised design feeds the joint model (the product's main data flow)."""

import json

from cli_helpers import completed

from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.joint import table1
from vsu.design import load_design
from vsu.paths import data_path

REFERENCE = data_path("designs", "reference.toml")


def test_reference_law_reproduces_table1_nearly_as_eq1_does():
    law = characterise(load_design(REFERENCE), solid=False).law
    res = table1(law=law)
    # eq. (1) itself gives 1.87 N (exact D_x) and 0.79 N (printed eq. (33)); the reference design's law is
    # within 0.3 % of eq. (1) at the nine loads (measured: 1.96 N and 0.88 N)
    assert res.max_abs_diff_N("exact") < 2.5
    assert res.max_abs_diff_N("paper") < 1.5


def test_cli_swtd_with_design():
    out = completed("joint", "swtd", "--torque", "2", "--angle", "0.0524", "--stiffness", "368.66",
                    "--design", REFERENCE, "--json")  # in-process (tests/cli_helpers.py)
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    feasible = [s for s in d["solutions"] if s["feasible"]]
    assert len(feasible) == 1
    assert abs(feasible[0]["t1_N"] - 194.77) < 2.5 and abs(feasible[0]["t2_N"] - 150.58) < 2.5
