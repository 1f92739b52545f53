"""Our nonlinear FE against another solver: CalculiX (ccx, B32 beams, NLGEOM) on the reference design.

Skipped when ccx is not installed (`.ci/run` installs Debian's calculix-ccx when it can).
"""

import numpy as np
import pytest
from ccx_stored import check_design, stored_runner

from vsu.analysis.continuum import ccx as export
from vsu.analysis.flexure.characterise import characterise
from vsu.design import load_design
from vsu.paths import data_path

pytestmark = [pytest.mark.ccx, pytest.mark.skipif(not export.ccx_available(), reason="ccx not installed")]


def test_elongation_matches_calculix_through_900_N(tmp_path):
    design = load_design(data_path("designs", "reference.toml"))
    loads = [100.0, 300.0, 500.0, 700.0, 900.0]
    ccx = export.ccx_characterise(design, loads_N=loads, model="quarter", elements_per_side=40,
                                  workdir=tmp_path)
    ours = characterise(design, loads, 40, solid=False, width_model="none")  # the beam, as ccx's B32 deck
    assert ccx.completed and np.array_equal(ccx.loads_N, loads)
    # ccx's B32 elements are quadratic Timoshenko beams (shear adds ~2e-4 of the compliance) with
    # mid-element sections; measured agreement of the elongation: within 0.07 % over the whole path
    assert np.allclose(ours.elongation_m, ccx.elongation_m, rtol=2e-3)
    # the stiffening: secant stiffness between successive loads, from each solver's own elongations
    sec_ours = np.diff(loads) / np.diff(ours.elongation_m)
    sec_ccx = np.diff(loads) / np.diff(ccx.elongation_m)
    assert np.allclose(sec_ours, sec_ccx, rtol=5e-3)


def test_report_ccx_check_of_the_reference(monkeypatch):
    """vsu report --ccx: a coarse deck of the reference, and one line on how closely ccx agrees (ccx run
    live); the 2D continuum validation page from ccx's stored run of the same deck
    (tests/data/ccx_run_2d_coarse_stress.json: a live run costs some 20 s of CI, and
    tests/test_continuum.py runs validate's 2D pipeline live)."""
    import vsu.analysis.continuum.validate as validate_module
    from vsu.analysis.studies.study import StudySettings, run_study

    check_design("2d_coarse_stress", load_design(data_path("designs", "reference.toml")))
    monkeypatch.setattr(validate_module, "run_continuum", stored_runner("2d_coarse_stress"))
    study = run_study([], settings=StudySettings(elements_per_side=32, ccx=True))
    assert study.ccx is not None and study.ccx.loads_N == (100.0, 500.0, 900.0)
    assert study.ccx.max_rel_difference < 5e-3
    assert study.ccx_note.startswith("CalculiX (quarter model, 16 B32 elements per side) agrees")
    # and the 2D continuum validation (vsu validate, coarse mesh) for the report's validation page
    v = study.validation
    assert v is not None and tuple(v.loads_N) == (100.0, 500.0, 900.0) and v.model == "2d"
    assert study.validation_note.startswith("2D continuum (plane strain")
    assert 0.0 < v.stiffness_difference_percent[0] < 2.5 and 1.2 < v.stress.kt_B < 1.8
    from vsu.report.page_text import validation_page_lines

    page = "\n".join(validation_page_lines(study))
    assert "Kt_A" in page and "CPE8R" in page
