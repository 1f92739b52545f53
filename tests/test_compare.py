"""vsu.compare and ``vsu compare``: metrics equal the characterisation's, rankings, rejected variants, CLI.

Small mesh (16 elements per side) and two or three variants in tmp dirs, to stay fast.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.flexure.law import paper_law
from vsu.analysis.studies.compare import Comparison, compare, expand_variant_paths
from vsu.analysis.studies.metrics import RANKINGS, design_differences, ideal_energy_J
from vsu.cli import main
from vsu.design import dump_design_toml, load_design
from vsu.errors import AnalysisError, InputError
from vsu.paths import data_path
from vsu.report.serialise import metrics_row
from vsu.report.tables import comparison_frame
from vsu.report.text import comparison_text as format_comparison

N = 16


@pytest.fixture(scope="module")
def reference():
    return load_design("reference")


@pytest.fixture()
def variant_dir(tmp_path, reference):
    d = tmp_path / "variants"
    d.mkdir()
    (d / "thin.toml").write_text(dump_design_toml(reference.with_changes(
        name="thin", thickness_mm=0.34, corner_thickness_mm=0.43)))
    (d / "ti.toml").write_text(dump_design_toml(reference.with_changes(
        name="ti", youngs_modulus_GPa=114.0, poisson_ratio=0.34, yield_strength_MPa=880.0,
        density_kg_per_m3=4430.0, thickness_mm=0.435, corner_thickness_mm=0.554)))
    return d


def test_builtin_variants_load_and_are_at_least_six():
    files = expand_variant_paths(data_path("sensitivity"))
    assert len(files) >= 6
    names = [load_design(f).name for f in files]
    assert len(set(names)) == len(names)
    assert "reference" in names
    # the copy of the reference is the built-in reference flexure
    copy = load_design(data_path("sensitivity", "reference.toml"))
    assert design_differences(load_design("reference"), copy) == []


def test_metrics_equal_characterisation(variant_dir):
    comp = compare([variant_dir / "thin.toml"], elements_per_side=N)
    (v,) = comp.variants
    assert v.ok and v.status == "ok" and v.label == "thin"
    r = characterise(load_design(variant_dir / "thin.toml"), elements_per_side=N)
    m = v.metrics
    assert m.k_t_min_N_per_m == pytest.approx(r.stiffness_N_per_m[0], rel=1e-12)
    assert m.k_t_max_N_per_m == pytest.approx(r.stiffness_N_per_m[-1], rel=1e-12)
    assert m.range == pytest.approx(r.stiffness_N_per_m[-1] / r.stiffness_N_per_m[0], rel=1e-12)
    assert m.linearity_r2 == pytest.approx(r.linearity.r2, rel=1e-12)
    assert m.linearity_max_deviation == pytest.approx(r.linearity.max_deviation, rel=1e-12)
    assert (m.fit_a, m.fit_b, m.fit_c) == pytest.approx((r.fit.a, r.fit.b, r.fit.c), rel=1e-12)
    eq1 = paper_law()
    assert m.fit_deviation_from_law[0] == pytest.approx((r.fit.a - eq1.a) / eq1.a, rel=1e-12)
    assert m.eq1_max_deviation == pytest.approx(np.max(np.abs(r.errors_against(eq1))), rel=1e-12)
    assert m.elongation_at_t_max_m == pytest.approx(r.elongation_m[-1], rel=1e-12)
    assert m.max_stress_Pa == pytest.approx(r.max_stress_Pa.max(), rel=1e-12)
    assert m.min_safety_factor == pytest.approx(r.min_safety_factor, rel=1e-12)
    assert m.mass_kg == pytest.approx(r.mass_kg, rel=1e-12)
    assert m.volume_m3 == pytest.approx(r.volume_m3, rel=1e-12)
    assert m.envelope_m == pytest.approx(r.envelope_m, rel=1e-12)
    mat = r.design.material
    ideal = r.volume_m3 * mat.yield_strength_Pa**2 / (2 * mat.youngs_modulus_Pa)
    assert m.ideal_energy_J == pytest.approx(ideal, rel=1e-12)
    assert m.energy_utilisation == pytest.approx(r.stored_energy_J / ideal, rel=1e-12)
    assert 0 < m.energy_utilisation < 1
    row = metrics_row(m)
    assert row["elongation_at_t_max_mm"] == pytest.approx(1e3 * r.elongation_m[-1])
    assert row["max_stress_MPa"] == pytest.approx(r.max_stress_Pa.max() / 1e6)
    assert row["mass_g"] == pytest.approx(1e3 * r.mass_kg)


def test_ideal_energy_definition():
    # 1 cm^3 of maraging steel at yield in uniform tension: V sigma^2 / (2 E)
    assert ideal_energy_J(1e-6, 1.9e9, 190e9) == pytest.approx(1e-6 * 1.9e9**2 / 380e9)


def test_rankings_follow_the_metrics(variant_dir, reference):
    comp = compare([variant_dir], elements_per_side=N, reference=reference)
    assert [v.label for v in comp.variants] == ["reference", "thin", "ti"]
    assert comp.reference == "reference"
    for key, (attr, larger, _) in RANKINGS.items():
        ranked = comp.ranked(key)
        groups = [v.group for v in ranked]
        assert groups == sorted(groups), key  # those that miss a limit come last (the ranking rule)
        for group in set(groups):  # each group in the metric's order
            values = [getattr(v.metrics, attr) for v in ranked if v.group == group]
            assert values == sorted(values, reverse=larger), key
    frame = comparison_frame(comp, "safety")
    assert list(frame["rank"]) == [1, 2, 3]
    sf = list(frame["min_safety_factor"])
    assert sf == sorted(sf, reverse=True)
    text = format_comparison(comp, "linearity")
    assert "ranked by linearity" in text and "thin" in text
    with pytest.raises(InputError, match="rank_by"):
        comp.ranked("beauty")


def test_bad_file_is_rejected_and_the_others_run(variant_dir):
    (variant_dir / "bad.toml").write_text('name = "bad"\n[geometry]\nside_length_mm = 50\n'
                                          'half_angle_deg = 27\nthickness_mm = 0.4\nwidth_mm = 60\n'
                                          'thicknes_mm = 1\n[material]\nref = "maraging_steel"\n')
    (variant_dir / "impossible.toml").write_text('name = "impossible"\n[geometry]\nside_length_mm = 50\n'
                                                 'half_angle_deg = 5\nthickness_mm = 9\nwidth_mm = 60\n'
                                                 '[material]\nref = "maraging_steel"\n')
    lines = []
    comp = compare([variant_dir], elements_per_side=N, progress=lines.append)
    status = {v.label: v.status for v in comp.variants}
    assert status == {"bad": "rejected", "impossible": "rejected", "thin": "ok", "ti": "ok"}
    bad = comp.variant("bad")
    assert bad.stage == "load" and "thicknes_mm" in bad.reason
    assert "inner opening" in comp.variant("impossible").reason
    assert [v.label for v in comp.ranked()][-2:] == ["bad", "impossible"]
    assert any(line.startswith("characterising") for line in lines)
    assert any("rejected" in line and "bad" in line for line in lines)
    frame = comparison_frame(comp)
    rej = frame[frame["status"] == "rejected"]
    assert set(rej["variant"]) == {"bad", "impossible"}
    assert rej["rank"].isna().all() and rej["k_at_t_max_N_per_m"].isna().all()


def test_analysis_failure_is_rejected(variant_dir, monkeypatch):
    import vsu.analysis.studies.compare as cmp

    real = cmp.characterise

    def flaky(design, *a, **kw):
        if design.name == "thin":
            raise AnalysisError("thin: the sides collide at t = 812 N")
        return real(design, *a, **kw)

    monkeypatch.setattr(cmp, "characterise", flaky)
    comp = compare([variant_dir], elements_per_side=N)
    thin = comp.variant("thin")
    assert not thin.ok and thin.stage == "analysis" and "collide" in thin.reason
    assert comp.variant("ti").ok


def test_any_other_exception_rejects_that_variant_only_and_says_so(variant_dir, monkeypatch):
    """A bug (here a ZeroDivisionError) in one variant's analysis or loading rejects that variant with the
    reason, as an internal error; the others still run (issue 10: only InputError was caught)."""
    import vsu.analysis.studies.compare as cmp

    real_char, real_load = cmp.characterise, cmp.load_variant

    def broken(design, *a, **kw):
        if design.name == "thin":
            raise ZeroDivisionError("a bug")
        return real_char(design, *a, **kw)

    def broken_load(path):
        if Path(path).stem == "ti":
            raise np.linalg.LinAlgError("SVD did not converge")
        return real_load(path)

    monkeypatch.setattr(cmp, "characterise", broken)
    comp = compare([variant_dir], elements_per_side=N)
    thin = comp.variant("thin")
    assert not thin.ok and thin.reason == "internal error: ZeroDivisionError: a bug"
    assert comp.variant("ti").ok
    monkeypatch.setattr(cmp, "load_variant", broken_load)
    comp = compare([variant_dir], elements_per_side=N)
    assert comp.variant("ti").reason == "internal error: LinAlgError: SVD did not converge"
    assert comp.variant("ti").stage == "load"


def test_settings_errors_are_input_errors(variant_dir):
    with pytest.raises(InputError, match="variants"):
        compare([variant_dir / "nope.toml"])
    with pytest.raises(InputError, match="elements_per_side"):
        compare([variant_dir], elements_per_side=1)
    with pytest.raises(InputError, match="rank_by"):
        compare([variant_dir], rank_by="beauty")
    empty = variant_dir / "empty"
    empty.mkdir()
    with pytest.raises(InputError, match="directory"):
        compare([empty])


def test_reference_folding_and_drift_note(tmp_path, reference):
    d = tmp_path / "v"
    d.mkdir()
    (d / "same.toml").write_text(dump_design_toml(reference.with_changes(name="copy", description="x")))
    (d / "reference.toml").write_text(dump_design_toml(reference.with_changes(thickness_mm=0.36)))
    comp = compare([d], elements_per_side=N, reference=reference)
    labels = [v.label for v in comp.variants]
    assert labels == ["reference", "reference #2"]  # the identical copy was folded into the reference
    assert comp.variants[0].aliases == (str(d / "same.toml"),)
    (note,) = comp.notes
    assert "differs from the reference" in note and "thickness_mm" in note


# ------------------------------------------------------------------------------------------------ CLI

def test_cli_table_json_and_out(variant_dir, tmp_path, capsys):
    out = tmp_path / "out"
    status = main(["compare", str(variant_dir / "thin.toml"), str(variant_dir / "ti.toml"),
                   "--elements-per-side", str(N), "--rank-by", "safety", "--json", "--out", str(out)])
    cap = capsys.readouterr()
    assert status == 0, cap.err
    d = json.loads(cap.out)
    assert d["rank_by"] == "safety" and len(d["ranking"]) == 2 and d["rejected"] == []
    assert "characterising 1/2: thin" in cap.err
    frame = pd.read_csv(out / "comparison.csv")
    assert {"k_at_t_min_N_per_m", "k_at_t_max_N_per_m", "range", "linearity_r2", "min_safety_factor",
            "mass_g", "volume_mm3", "energy_utilisation_percent",
            "elongation_at_t_max_mm"} <= set(frame.columns)
    assert list(frame["variant"]) == d["ranking"]
    for row in d["variants"]:
        got = frame.set_index("variant").loc[row["label"]]
        assert math.isclose(got["range"], row["metrics"]["range"], rel_tol=1e-5)  # CSV: 6 digits
        assert row["width_model"] == got["width_model"] and row["discretisation"]["elements_per_side"] == N
        assert row["discretisation"]["extrapolated"] is False  # a given mesh: solved as given
    assert (out / "characterisation_points.csv").is_file()
    assert not list(out.glob(".vsu-report-*"))


def test_cli_exit_status(variant_dir, capsys):
    (variant_dir / "bad.toml").write_text("this is not toml = = \n")
    assert main(["compare", str(variant_dir), "--elements-per-side", str(N), "--quiet"]) == 1
    cap = capsys.readouterr()
    assert "rejected bad" in cap.out and "1 of 3 variants rejected" in cap.err
    assert main(["compare", str(variant_dir / "missing.toml")]) == 2
    with pytest.raises(SystemExit) as exc:
        main(["compare", str(variant_dir), "--rank-by", "beauty"])
    assert exc.value.code == 2


_LIMITS = st.sampled_from([True, False, None])


@functools.lru_cache(maxsize=1)
def _one_variant():
    return compare([load_design("reference")], elements_per_side=8).variants[0]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(0.5, 3.0), st.floats(1.0, 3.0), st.booleans(), _LIMITS, _LIMITS),
                min_size=1, max_size=10), st.sampled_from(sorted(RANKINGS)))
def test_nothing_ranked_above_a_variant_misses_a_limit_it_holds(specs, key):
    """Random variant sets (static, notch, fatigue each held, missed or not assessed), any ranking key:
    a variant ranked above one that holds every limit holds them all; above one that misses none, nothing
    misses one (the ranking rule, vsu.analysis.studies.ranking)."""
    base = _one_variant()
    variants = []
    for i, (sf, value, notch_ok, fatigue, notch_known) in enumerate(specs):
        m = dataclasses.replace(base.metrics, min_safety_factor=sf, range=value, mass_kg=value,
                                linearity_max_deviation=value, eq1_max_deviation=value,
                                energy_utilisation=value, k_t_max_N_per_m=value, required_safety_factor=1.25)
        y = base.fatigue.yield_strength_Pa
        peak = math.nan if notch_known is None else (0.5 if notch_ok else 1.5) * y
        fa = dataclasses.replace(base.fatigue, notch_peak_stress_Pa=peak, assessable=fatigue is not None,
                                 reason="no data" if fatigue is None else "",
                                 fatigue_safety_factor=2.0 if fatigue else 0.5)
        variants.append(dataclasses.replace(base, label=f"v{i}", metrics=m, fatigue=fa))
    comp = Comparison(tuple(variants), key, paper_law(), (100.0,), None)
    ranked = comp.ranked(key)
    for j, v in enumerate(ranked):
        for above in ranked[:j]:
            if False not in v.limits.values():
                assert False not in above.limits.values(), (key, above.limits, v.limits)
            if all(v.limits.values()):
                assert all(above.limits.values())
