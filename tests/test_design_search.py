"""vsu design: the ranking never lies (hypothesis), bad input is one line and writes nothing, and a search's
candidate is what an independent characterisation of its design file says (issue 19)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from cli_helpers import one_line, run
from hypothesis import given, settings
from hypothesis import strategies as st
from pypdf import PdfReader

import vsu
from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.strength.fatigue import assess_fatigue
from vsu.analysis.studies.design_search import CHECKS, Candidate, Evaluation, evaluate, make_problem
from vsu.analysis.studies.design_study import rank
from vsu.analysis.studies.parameters import apply_parameters
from vsu.design.requirement import load_requirement

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "data" / "requirements" / "paper.toml"

_ratio = st.floats(min_value=0.01, max_value=5.0, allow_nan=False)
_candidate = st.tuples(st.fixed_dictionaries({k: _ratio for k in CHECKS}),
                       st.floats(min_value=1e-4, max_value=10.0, allow_nan=False),
                       st.sampled_from(["maraging_steel", "ti6al4v", "al7075_t6"]), st.integers(1, 4),
                       st.booleans(), st.booleans())


def _fake(ratios, objective, material, units, broken, no_fatigue_data=False) -> Candidate:
    ratios = dict(ratios)
    if no_fatigue_data:  # the material's fatigue data do not hold for the cycles: not assessed
        ratios["fatigue"] = 1e3
    e = Evaluation(np.zeros(7), ratios, objective, {"fatigue_assessed": not no_fatigue_data}, np.zeros(9),
                   "solver failed" if broken else "")
    return Candidate(material, "p", units, None, e, 1, "")


def _misses(c) -> set:
    """The requirements a candidate misses (fatigue not assessed is not a miss, nor a pass)."""
    if c.evaluation.error:
        return set(CHECKS)
    return {k for k, v in c.evaluation.ratios.items() if 1 + 1e-9 < v < 1e3}


def _unknown(c) -> set:
    return {k for k, v in c.evaluation.ratios.items() if v >= 1e3 and not c.evaluation.error}


@settings(max_examples=300, deadline=None)
@given(st.lists(_candidate, min_size=1, max_size=12), st.booleans())
def test_nothing_ranked_above_a_candidate_misses_a_requirement_it_meets(specs, by_length):
    cands = [_fake(*s) for s in specs]
    if by_length:  # whatever the key: another objective, the same rule
        cands = [_fake(s[0], 1.0 / s[1], *s[2:]) for s in specs]
    ranked = rank(cands)
    for j, c in enumerate(ranked):
        for above in ranked[:j]:
            if not _misses(c):  # c misses nothing: nothing above it misses anything
                assert not _misses(above)
            if not _misses(c) and not _unknown(c):  # c meets every requirement: so does all above it
                assert above.meets_requirement and not _unknown(above)
                assert all(v <= 1 + 1e-9 for v in above.evaluation.ratios.values())
                assert above.evaluation.objective <= c.evaluation.objective
    groups = [c.group for c in ranked]
    assert groups == sorted(groups)


def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, capsys):
    text = PAPER.read_text()
    (tmp_path / "two.csv").write_text("force_N,stiffness_N_per_m\n100,38000\n900,509000\n")
    bad = {"misspelt": text.replace("tolerance = 0.005", "tolerence = 0.005"),
           "missing": text.replace("tolerance = 0.005", ""),
           "range": text.replace("tolerance = 0.005", "tolerance = 0.9"),
           "envelope": text.replace("per_unit_mm = [100.0, 100.0]", "per_unit_mm = [2.0, 1.0]"),
           "csv": text.replace("a_N_per_m_per_N2 = 0.47\nb_N_per_m_per_N = 118.05\nc_N_per_m = 21852.34",
                               'csv = "two.csv"').replace("points = 9\n", "")}
    for name, body in bad.items():
        assert body != text, name
        (tmp_path / f"{name}.toml").write_text(body)
    out = tmp_path / "out"
    for argv, words in (([str(tmp_path / "misspelt.toml")], "law.tolerence"),
                        ([str(tmp_path / "missing.toml")], "law.tolerance"),
                        ([str(tmp_path / "range.toml")], "law.tolerance"),
                        ([str(tmp_path / "envelope.toml")], "envelope.per_unit_mm"),
                        ([str(tmp_path / "csv.toml")], "law.csv"),
                        ([str(PAPER), "--units-in-series", "0..3"], "--units-in-series"),
                        ([str(PAPER), "--materials", "unobtainium"], "--materials"),
                        ([str(PAPER), "--objective", "cost"], "--objective")):
        status, stdout, err = run(["design", *argv, "--out", str(out), "--quiet"], capsys)
        assert status == 2 and words in err and (one_line(err) or "usage" in err), (argv, err)
        assert not out.exists()


def test_a_candidate_is_what_its_design_file_gives_on_its_own(tmp_path, capsys):
    out = tmp_path / "found"
    status, stdout, err = run(["design", str(PAPER), "--materials", "maraging_steel",
                               "--units-in-series", "1", "--max-evaluations", "12", "--workers", "1",
                               "--json", "--out", str(out)], capsys)
    assert status in (0, 1), err
    assert "starts" not in err and "\r" not in err  # no progress bar when stderr is not a terminal
    doc = json.loads(stdout)
    assert set(doc) >= {"requirement", "recommended", "candidates"}
    (c,) = doc["candidates"]
    assert set(c) >= {"material", "units_in_series", "meets_requirement", "binding", "margins", "design_file"}
    assert (status == 0) == (doc["recommended"] is not None) == c["meets_requirement"]
    assert json.loads((out / "summary.json").read_text())["candidates"][0]["design_file"] == c["design_file"]
    frontier = PdfReader(out / "frontier.pdf")  # the frontier plot: one page, the material in its legend
    assert len(frontier.pages) == 1 and "maraging_steel" in frontier.pages[0].extract_text()
    # the design file alone, characterised and assessed here, gives the margins the search reported
    req = load_requirement(PAPER)
    d = vsu.load_design(out / c["design_file"])
    assert "vsu design" in d.provenance
    r = characterise(d, sorted({*req.law.check_loads_N, *req.service.tension_cycle_N}), solid=False)
    k = r.stiffness_N_per_m
    err_max = float(np.max(np.abs((k - req.law.stiffness(r.force_N)) / req.law.stiffness(r.force_N))))
    fa = assess_fatigue(r, req.service.tension_cycle_N)
    m = c["margins"]
    assert math.isclose(err_max, m["law_error_max"], rel_tol=1e-6)
    assert math.isclose(r.min_safety_factor, m["static_safety_factor"], rel_tol=1e-9)
    assert math.isclose(fa.fatigue_safety_factor, m["fatigue_safety_factor"], rel_tol=1e-9)
    assert math.isclose(fa.notch_peak_stress_Pa / 1e6, m["notch_peak_MPa"], rel_tol=1e-9)
    meets = (err_max <= req.law.tolerance and r.min_safety_factor >= req.static.safety_factor
             and fa.notch_peak_stress_Pa < d.material.yield_strength_Pa
             and fa.fatigue_safety_factor >= req.service.fatigue_safety_factor
             and d.geometry.envelope_m[0] <= req.envelope.per_unit_m[0]
             and d.geometry.envelope_m[1] <= req.envelope.per_unit_m[1])
    assert meets == c["meets_requirement"]
    assert c["binding"] in CHECKS and "free faces" in doc["stress"]
    # what would make it meet: one requirement value per missed check (the design as found)
    missed = [k for k in CHECKS if 1 + 1e-9 < m[f"{k}_ratio"] < 1e3]
    assert len(c["what_would_relax"]) == (0 if c["meets_requirement"] else len(missed))
    if "envelope_x" in missed:
        assert any(f"{m['unit_envelope_mm'][0]:.1f} mm" in s for s in c["what_would_relax"])


def test_the_search_starts_from_the_reference_scaled_by_first_order_mechanics():
    """The start of n units keeps E I / (L^2 cos a) and L sin^2 a / cos a x n of the reference (the
    rhombus's first-order stiffness, design_search_start), fits the envelope, and lands near n x eq. (1)
    on the search model (the old start, the width scaled by n, was 80 % off for n = 3)."""
    req = load_requirement(PAPER)
    ref = vsu.load_design("reference")
    g0 = ref.geometry

    def invariants(d):
        g, e = d.geometry, d.material.youngs_modulus_Pa
        return (g.side_length_m * math.sin(g.half_angle_rad) ** 2 / math.cos(g.half_angle_rad),
                e * g.width_m * g.thickness_m ** 3 / (g.side_length_m ** 2 * math.cos(g.half_angle_rad)))

    s0, b0 = invariants(ref)
    for material, n in (("maraging_steel", 3), ("ti6al4v", 2)):
        p = make_problem(req, material, n, ref)
        d = apply_parameters(p.base, p.keys, p.lo + p.z0 * (p.hi - p.lo))
        s, b = invariants(d)
        assert math.isclose(s * n, s0, rel_tol=1e-6) and math.isclose(b, b0, rel_tol=1e-6)
        assert d.geometry.width_m == req.process_of(material).width_range_m[1]  # the widest: least stress
        assert d.geometry.corner_thickness_used_m / d.geometry.thickness_m == \
            g0.corner_thickness_used_m / g0.thickness_m
        e = evaluate(p, p.z0, p.search_elements)
        assert e.ratios["envelope_x"] < 1.0 and e.ratios["along_wire"] < 1.0
        assert float(np.max(np.abs(e.law_errors))) < 0.15
