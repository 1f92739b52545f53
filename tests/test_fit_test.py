"""vsu fit-test: a testing machine's record read, its law fitted, the as-built thickness and modulus
identified. Synthetic records (tests/measured_helpers.py) carry a known truth; the CalculiX record
(tests/data/ccx_reference_2d.csv) is a curve the beam model did not make."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import one_line, run
from measured_helpers import machine_text, model_curve, synthetic_record

from vsu.analysis.measured.curve import local_stiffness, split_branches
from vsu.analysis.measured.fit_test import law_from_csv
from vsu.analysis.measured.reader import parse_measured
from vsu.design import load_design
from vsu.errors import InputError

H_TRUE, E_TRUE = 1.03, 0.98  # the made part: thickness +3 %, modulus -2 %
CCX = Path(__file__).parent / "data" / "ccx_reference_2d.csv"


@pytest.fixture(scope="module")
def record(tmp_path_factory):
    """The reference with changed thickness and modulus, 0.5 % noise, a 4 N offset and 0.35 mm of slack,
    1200 loading and 300 unloading readings, in kN with a decimal comma and header lines."""
    d = load_design("reference")
    f, x = synthetic_record(d, H_TRUE, E_TRUE, peak_N=1000.0, n_load=1200, n_unload=300, seed=7)
    path = tmp_path_factory.mktemp("fit") / "tensile.csv"
    path.write_text(machine_text(f, x), encoding="utf-8")
    return d, path


def test_recovers_thickness_and_modulus_with_honest_intervals(record, capsys, tmp_path):
    d, path = record
    status, out, err = run(["fit-test", str(path), "--design", "reference", "--elements-per-side", "16",
                            "--json", "--out", str(tmp_path)], capsys)
    assert status == 0, err
    res = json.loads(out)
    assert res["decimal"] == "," and res["separator"] == ";" and "[kN]" in res["force_column"]
    assert res["offset_N"] == pytest.approx(4.0, abs=0.1)
    assert res["slack_m"] == pytest.approx(0.35e-3, abs=0.02e-3)
    ab = res["as_built"]
    h, e = d.geometry.thickness_m * H_TRUE, d.material.youngs_modulus_Pa * E_TRUE
    assert ab["thickness_m"] == pytest.approx(h, rel=0.002)
    assert ab["modulus_Pa"] == pytest.approx(e, rel=0.01)
    assert ab["thickness_ci_m"][0] <= h <= ab["thickness_ci_m"][1]
    assert ab["modulus_ci_Pa"][0] <= e <= ab["modulus_ci_Pa"][1]
    assert ab["origin_m"] == pytest.approx(0.35e-3, abs=0.005e-3)
    assert ab["offset_N"] == pytest.approx(4, abs=0.2)
    # the measured law against the truth (the model curve of the made part): within its band at most loads
    t, dd = model_curve(d, H_TRUE, E_TRUE)
    pts = res["points"]
    k_true = np.interp([p["tension_N"] for p in pts], t, np.gradient(t, dd))
    inside = [p["stiffness_lower_N_per_m"] <= k <= p["stiffness_upper_N_per_m"]
              for p, k in zip(pts, k_true, strict=True)]
    assert sum(inside) >= len(pts) - 2  # a 95 % band misses about one point in twenty
    k_law = np.array([p["law_N_per_m"] for p in pts])
    assert np.max(np.abs(k_law / k_true - 1)) < 0.01
    assert {p.name for p in tmp_path.iterdir()} == {"tensile_law.csv", "tensile_fit.json"}
    law = law_from_csv(tmp_path / "tensile_law.csv")  # the measured law for the joint
    assert law.stiffness(500.0) == pytest.approx(np.interp(500.0, t, np.gradient(t, dd)), rel=0.01)
    header = (tmp_path / "tensile_law.csv").read_text().splitlines()[0].split(",")
    assert {"tension_N", "stiffness_N_per_m", "stiffness_lower_N_per_m", "eq1_N_per_m",
            "model_N_per_m"} <= set(header)


def test_reads_other_layouts():
    text = ("Specimen\tVSU\n\nLoad [N]\tExtension (mm)\tTime (s)\n"
            + "".join(f"{100 * i ** 1.2:.3f}\t{0.1 * i:.4f}\t{i}\n" for i in range(40)))
    c = parse_measured(text, "t.tsv")
    assert c.separator == "tab" and c.decimal == "." and c.force_column.startswith("Load")
    assert c.extension_m[-1] == pytest.approx(3.9e-3) and c.force_N[1] == pytest.approx(100.0)
    cells = "Force in kN,Displacement/mm\n" + "".join(f"{0.01 * i} kN,{0.1 * i} mm\n" for i in range(30))
    c = parse_measured(cells, "c.csv")
    assert c.force_N[-1] == pytest.approx(290.0) and c.extension_m[-1] == pytest.approx(2.9e-3)


@pytest.mark.parametrize("text, words", [
    ("Force (kN);Extension (mm)\n" + "".join(f"{i},0 {'kN' if i < 20 else 'N'};{i}\n" for i in range(40)),
     "mixed units"),
    ("Force;Extension\nkN;mm\n1;2\n3;4\n5;6\n", "too few points"),
    ("Force;Extension\nkN;mm\n" + "".join(f"{i};{i - 6 if 15 <= i <= 17 else i}\n" for i in range(40)),
     "not monotonic"),
    ("Force;Extension (mm)\n" + "".join(f"{i};{i}\n" for i in range(40)), "unit of the force column"),
    ("Force [kN];Extension [mm]\n" + "".join(f"{i if i != 25 else 3};{i}\n" for i in range(40)),
     "not monotonic"),
    ("no numbers here\n", "numeric rows"),
])
def test_bad_records_are_one_line(tmp_path, capsys, text, words):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    status, _, err = run(["fit-test", str(path)], capsys)
    assert status == 2 and one_line(err), err
    assert words in err and "bad.csv" in err


def test_unreadable_file(tmp_path, capsys):
    status, _, err = run(["fit-test", str(tmp_path / "missing.csv")], capsys)
    assert status == 2 and one_line(err) and "no such file" in err
    (tmp_path / "bin.csv").write_bytes(b"\xff\xfe\x00\x01")
    status, _, err = run(["fit-test", str(tmp_path / "bin.csv")], capsys)
    assert status == 2 and one_line(err) and "UTF-8" in err


def test_record_that_starts_loaded_has_no_offset():
    d = load_design("reference")
    f, x = synthetic_record(d, offset_N=0.0, slack_mm=0.0, noise=0.0, n_load=200, n_unload=0, seed=0)
    br = split_branches(parse_measured(machine_text(f, x, decimal=".", sep="\t", force_unit="N"), "s.tsv"))
    assert br.offset_N == 0.0 and br.n_slack == 0
    with pytest.raises(InputError, match="loads within the measured range"):
        local_stiffness(br, [5000.0])


def test_calculix_record_a_curve_the_beam_model_did_not_make(capsys):
    """The 2D plane-strain continuum of the reference by CalculiX (tests/data/ccx_reference_2d.csv says how
    it was made: 21 noise-free readings), read as a machine's record: the fitted law matches the beam model
    within 1 % (the beam is within about 0.3 % of the continuum in k, docs/validation.md), and the beam
    model's form error shows in the identified thickness and modulus as -0.2 % and +0.5 % at 64 elements
    per side (-1 % and +2 % at 32: mesh error too; the intervals cover the record's noise, not the
    model's form)."""
    # identified against the design the record was made from, in plane strain as the continuum (the shipped
    # reference has since been re-derived in the part model: tests/data/ccx_reference_2d_design.toml)
    design = CCX.with_name("ccx_reference_2d_design.toml")
    status, out, err = run(["fit-test", str(CCX), "--design", str(design), "--json"], capsys)
    assert status == 0, err
    res = json.loads(out)
    law_vs_model = np.array([p["law_N_per_m"] / p["model_N_per_m"] - 1 for p in res["points"]])
    assert np.max(np.abs(law_vs_model)) < 0.01
    assert min(p["window_readings"] for p in res["points"]) < 15  # sparse: the text says so
    ab = res["as_built"]
    assert ab["offset_N"] == 0.0 and ab["origin_m"] == 0.0  # no slack region: held as read
    assert ab["thickness_m"] == pytest.approx(ab["design_thickness_m"], rel=0.005)
    assert ab["modulus_Pa"] == pytest.approx(ab["design_modulus_Pa"], rel=0.01)


def test_joint_takes_the_measured_law(tmp_path, capsys):
    csv = tmp_path / "m_law.csv"
    csv.write_text("tension_N,stiffness_N_per_m\n" + "".join(
        f"{t},{0.47 * t * t + 118.05 * t + 21852.34}\n" for t in range(100, 1000, 100)), encoding="utf-8")
    status, out, err = run(["joint", "table1", "--law-csv", str(csv), "--json"], capsys)
    assert status == 0, err
    _, out_p, _ = run(["joint", "table1", "--json"], capsys)  # eq. (1) itself: the same tensions
    measured, paper = json.loads(out), json.loads(out_p)
    assert measured["law"].startswith("measured")
    for model, diff in paper["max_abs_diff_N"].items():
        assert measured["max_abs_diff_N"][model] == pytest.approx(diff, abs=1e-9)
    status, _, err = run(["joint", "table1", "--law-csv", str(tmp_path / "none.csv")], capsys)
    assert status == 2 and one_line(err) and "--law-csv" in err
