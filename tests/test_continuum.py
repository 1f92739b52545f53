"""The continuum decks against CalculiX (ccx): a Kirsch plate with a hole (Kt against Howland's finite-width
value), a plane-strain strip cantilever in its linear limit (closed form), mesh convergence of the VSU's 2D
deck, 3D against 2D, and ``vsu validate`` (exit statuses, JSON keys, CSVs). Coarse meshes throughout.

Skipped, saying so, without ccx (`.ci/run` installs Debian's calculix-ccx), except the tests of what vsu
does when ccx is missing.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from ccx_stored import check_design, stored, stored_runner
from cli_helpers import completed, one_line, run

import vsu.analysis.continuum.validate as validate_module
from vsu.analysis.continuum.ccx import ccx_available, run_ccx_job
from vsu.analysis.continuum.run import run_continuum
from vsu.analysis.continuum.stress import read_frd, stress_frame
from vsu.design import load_design
from vsu.design.rhombus.continuum_deck import continuum_deck, element_lines, node_lines, nset_lines
from vsu.design.rhombus.continuum_mesh import MeshSettings, blended_quad8, eta_levels
from vsu.paths import data_path

needs_ccx = pytest.mark.skipif(ccx_available() is None,
                               reason="CalculiX ccx not on PATH (apt-get install calculix-ccx)")

REFERENCE = str(data_path("designs", "reference.toml"))


def _vsu(*args: str, env=None):
    return subprocess.run([sys.executable, "-m", "vsu", *args], capture_output=True, text=True, timeout=600,
                          env=env)


def _plate_deck(nodes, els, element: str, thickness: float, extra: list[str]) -> str:
    return "\n".join(["*HEADING", "vsu test", "*NODE, NSET=NALL", *node_lines(nodes),
                      f"*ELEMENT, TYPE={element}, ELSET=EALL", *element_lines(els),
                      "*MATERIAL, NAME=M", "*ELASTIC", "200e9, 0.3",
                      "*SOLID SECTION, ELSET=EALL, MATERIAL=M", f"{thickness:g}", *extra]) + "\n"


@needs_ccx
@pytest.mark.ccx
def test_kirsch_hole_kt_against_howland():
    """A plate 40a x 40a with a hole of radius a in tension sigma: Kt = sigma_xx(0, a) / sigma.

    Kirsch (1898) gives 3 for the infinite plate and sigma_xx(0, y) / sigma = 1 + a^2 / (2 y^2) + 3 a^4 /
    (2 y^4) along the ligament; for the finite width the reference is Howland's (1930) solution in Peterson's
    fit (Peterson's Stress Concentration Factors, chart 4.1): K_tn = 3 - 3.14 (d/W) + 3.667 (d/W)^2 - 1.527
    (d/W)^3 on the net section, K_tg = K_tn / (1 - d/W) on the gross section (d/W = 0.05: 3.0021)."""
    a, W, sigma = 1e-3, 20e-3, 1e6
    th = np.linspace(math.pi / 2, 0.0, 2 * 32 + 1)  # 32 columns round the quarter hole
    inner = a * np.stack([np.cos(th), np.sin(th)], axis=1)
    outer = np.where((th <= math.pi / 4)[:, None], np.stack([np.full_like(th, W), W * np.tan(th)], 1),
                     np.stack([W / np.tan(np.maximum(th, 1e-300)), np.full_like(th, W)], 1))
    outer[0] = (0.0, W)
    nodes, els, grid = blended_quad8(inner, outer, eta_levels(16, 1.25))
    left, bottom = grid[0][grid[0] >= 0], grid[-1][grid[-1] >= 0]
    loaded = [e for e in range(len(els)) if np.all(nodes[els[e][[2, 3, 6]], 0] > W * (1 - 1e-12))]
    deck = _plate_deck(nodes, els, "CPS8R", 1.0, [
        *nset_lines("LEFT", left), *nset_lines("BOTTOM", bottom), "*BOUNDARY", "LEFT, 1, 1", "BOTTOM, 2, 2",
        "*STEP", "*STATIC", "*DLOAD", *[f"{e + 1}, P3, {-sigma:.9e}" for e in loaded],
        "*NODE FILE", "U", "*EL FILE", "S", "*END STEP"])
    job = run_ccx_job(deck, read_frd=read_frd)
    assert not job.error, job.log_tail
    S = stress_frame(job.frd, len(nodes), 1.0)
    dw = a / W
    kt_ref = (3.0 - 3.14 * dw + 3.667 * dw**2 - 1.527 * dw**3) / (1.0 - dw)
    kt = S[grid[0, 0], 0] / sigma
    assert kt == pytest.approx(kt_ref, rel=1e-2), (kt, kt_ref)
    y = nodes[left, 1]
    at = left[np.argmin(np.abs(y - 1.5 * a))]
    yy = nodes[at, 1]
    kirsch = 1 + a**2 / (2 * yy**2) + 3 * a**4 / (2 * yy**4)
    assert S[at, 0] / sigma == pytest.approx(kirsch, rel=1e-2)


@needs_ccx
@pytest.mark.ccx
def test_plane_strain_strip_cantilever_linear_limit():
    """CPE8R strip, L = 20 h, section thickness b (forces are totals over the width, as in the VSU decks),
    clamped at x = 0, end load P: Timoshenko's tip deflection in plane strain, P L^3 / (3 E' I) + P L / (kappa
    G A), E' = E / (1 - nu^2), I = b h^3 / 12, kappa = 5/6."""
    L, h, b, P, E, nu = 20e-3, 1e-3, 5e-3, 10.0, 200e9, 0.3
    x = np.linspace(0.0, L, 2 * 40 + 1)
    nodes, els, grid = blended_quad8(np.c_[x, 0 * x], np.c_[x, h + 0 * x], eta_levels(4))
    clamp, tip = grid[0][grid[0] >= 0], grid[-1][grid[-1] >= 0]
    deck = _plate_deck(nodes, els, "CPE8R", b, [
        *nset_lines("CLAMP", clamp), *nset_lines("TIP", tip), "*BOUNDARY", "CLAMP, 1, 2",
        "*STEP", "*STATIC", "*CLOAD", *[f"{r + 1}, 2, {P / len(tip):.9e}" for r in tip],
        "*NODE PRINT, NSET=TIP", "U", "*END STEP"])
    job = run_ccx_job(deck)
    assert not job.error, job.log_tail
    mid = str(int(grid[-1, grid.shape[1] // 2]) + 1)  # the tip's node on the neutral axis
    rows = [line.split() for line in job.dat_text.splitlines()]
    uy = [float(r[2]) for r in rows if len(r) == 4 and r[0] == mid]
    assert len(uy) == 1, job.dat_text[:500]
    uy = uy[0]
    Ep, G, I, A = E / (1 - nu**2), E / (2 * (1 + nu)), b * h**3 / 12, b * h
    exact = P * L**3 / (3 * Ep * I) + P * L / (5 / 6 * G * A)
    assert uy == pytest.approx(exact, rel=5e-3), (uy, exact)


def _with_fillet_default():
    return load_design(REFERENCE)


@needs_ccx
@pytest.mark.ccx
def test_2d_mesh_refinement_converges():
    """k at 100 N of the reference (fillets included) on three meshes, each with twice the elements in
    each direction: the successive changes shrink by at least 2 (quadratic elements converge faster) and
    the finest two agree to 0.1 %."""
    d = _with_fillet_default()
    ks = []
    for m in (2, 4, 8):
        ms = MeshSettings(n_thick=m, corner_size_m=0.8e-3 / m, growth=0.25, max_size_m=16e-3 / m,
                          arc_elements=m, inner_bias=1.0)
        ks.append(run_continuum(continuum_deck(d, "2d", ms, [100.0], stress=False)).stiffness_N_per_m[0])
    d1, d2 = abs(ks[1] - ks[0]), abs(ks[2] - ks[1])
    assert d2 < d1 / 2.0, ks
    assert d2 / ks[2] < 1e-3, ks


@needs_ccx
@pytest.mark.ccx
def test_validate_cli_json_csv_and_exit_statuses(tmp_path, monkeypatch):
    """The reference against the 2D continuum. With the rigid corner offsets (the default) the beam is within
    0.2 % of the part at 100, 500 and 900 N (issue 12: within 0.1 % of converged 2D runs), exit 0 at
    --tolerance 0.2, with its JSON and files: in-process, against ccx's stored run of this deck
    (tests/data/ccx_run_2d_coarse_stress.json, tests/ccx_stored.py). Without them (``--corner-offsets none``:
    no corner junction; at 100..200 N, 6 load steps) about +1.3 % in k at 100 N, beyond 0.5 %: exit 1, with
    ccx run live in a real process, its files kept (--keep)."""
    out = tmp_path / "v"
    check_design("2d_coarse_stress", load_design(REFERENCE))
    with monkeypatch.context() as m:
        m.setattr(validate_module, "run_continuum", stored_runner("2d_coarse_stress"))
        done = completed("validate", REFERENCE, "--loads", "100,500,900", "--tolerance", "0.2", "--json",
                         "--out", out)
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    for key in ("design", "continuum", "mesh", "element", "n_elements", "loads_N", "tolerance_percent",
                "max_abs_difference_percent", "within_tolerance", "points", "stress", "warnings", "written",
                "beam", "ccx_seconds"):
        assert key in doc, key
    assert doc["continuum"] == "2d" and doc["element"] == "CPE8R" and doc["within_tolerance"] is True
    assert doc["beam"]["corner_offsets"] == "root" and doc["beam"]["width_model"] == "none"  # plane strain
    assert "Richardson-extrapolated" in doc["beam"]["discretisation"]
    li = doc["load_introduction"]  # stated with its measured sensitivity (issue 18)
    assert li["model"].startswith("rigid A cut") and li["stiffness_sensitivity_percent"]["100 N"] == -0.070
    assert len(doc["stencil"]["loads_N"][0]) == 7 and doc["stencil"]["loads_N"][0][0] == 0.0
    p = doc["points"][0]
    assert set(p) == {"force_N", "beam_stiffness_N_per_m", "continuum_stiffness_N_per_m",
                      "stiffness_difference_percent", "beam_elongation_mm", "continuum_elongation_mm",
                      "elongation_difference_percent"}
    assert all(abs(q["stiffness_difference_percent"]) < 0.2 for q in doc["points"]), doc["points"]
    st = doc["stress"]
    assert 1.2 < st["kt_A"] < 1.7 and 1.3 < st["kt_B"] < 1.8  # r = 0.2 mm (fine mesh: 1.42 / 1.58)
    sc = st["stress_concentration"]  # vsu.analysis.strength.notch.StressConcentration
    assert sc["kt_A"] == st["kt_A"] and sc["reliable"] is True and sc["singular"] is False
    assert set(st["corner_A"]) >= {"max_principal_MPa", "min_principal_MPa", "von_mises_MPa", "nominal_MPa",
                                   "peak_over_nominal", "s_over_L"}
    names = sorted(q.name for q in out.iterdir())
    assert names == ["reference_validation_2d.csv", "reference_validation_2d.json",
                     "reference_validation_2d_stress.csv"]
    header = (out / "reference_validation_2d.csv").read_text().splitlines()[0]
    assert header.startswith("force_N,beam_stiffness_N_per_m,continuum_stiffness_N_per_m,")
    assert header.endswith(",beam_discretisation,beam_width_model,load_introduction,continuum_stencil")
    keep = tmp_path / "kept" / "ccx"
    bad = _vsu("validate", REFERENCE, "--loads", "100:200:50", "--corner-offsets", "none",
               "--keep", str(keep))
    assert bad.returncode == 1, bad.stderr
    assert {"vsu_deck.inp", "vsu_deck.frd", "vsu_deck.dat"} <= {q.name for q in keep.iterdir()}  # for CGX
    assert sum(f"kept the ccx deck and results in {keep} (created)" in line
               for line in bad.stderr.splitlines()) == 1
    assert "BEYOND the tolerance of 0.5 %" in bad.stdout and "corner offsets none" in bad.stdout
    assert "Kt_A" in bad.stdout
    assert "load introduction: rigid A cut" in bad.stdout and "-0.070 % at 100 N" in bad.stdout
    k_beam, k_ccx = (float(x) for x in bad.stdout.splitlines()[2].split()[1:3])  # the 100 N row
    assert 0.5 < 100 * (k_ccx / k_beam - 1) < 2.5  # the corner junction stiffens the part
    assert "warning" in bad.stderr and "differs from the 2d continuum" in bad.stderr


@needs_ccx
@pytest.mark.ccx
def test_3d_free_edges_against_2d():
    """The 3D deck (free edges) at 100 and 200 N against the 2D deck on the same in-plane mesh (which cancels
    the in-plane discretisation): the width effect is some tenths of a percent (issue 12, converged meshes:
    -0.26 % at 100 N, +0.21 % at 200 N for the reference), never several percent, and grows with the
    curvature (the anticlastic boundary layer narrows)."""
    d = _with_fillet_default()
    ms = MeshSettings(n_thick=2, corner_size_m=0.3e-3, growth=0.4, max_size_m=4e-3, arc_elements=1, n_width=3,
                      edge_size_m=1.5e-3)
    r3 = run_continuum(continuum_deck(d, "3d", ms, [100.0, 200.0], stress=False))
    r2 = run_continuum(continuum_deck(d, "2d", ms, [100.0, 200.0], stress=False))
    ratio = r3.stiffness_N_per_m / r2.stiffness_N_per_m - 1.0
    assert np.all(np.abs(ratio) < 0.01), ratio
    assert ratio[1] > ratio[0] + 1e-3, ratio


def test_validate_without_ccx_is_exit_2_saying_how_to_install(tmp_path):
    env = {**os.environ, "PATH": str(tmp_path)}  # no ccx there
    done = _vsu("validate", REFERENCE, env=env)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "vsu validate: error: CalculiX executable 'ccx' not found on PATH (Debian/Ubuntu: apt-get install "
        "calculix-ccx)"]


@pytest.mark.parametrize("args, needle", [
    (["--tolerance", "-1"], "--tolerance"),
    (["--tolerance", "nan"], "--tolerance"),
    (["--continuum", "4d"], "--continuum"),
    (["--mesh", "huge"], "--mesh"),
    (["--loads", "0,100"], "--loads"),
    (["--timeout", "0"], "--timeout"),
    (["--keep", REFERENCE], "--keep"),  # a file, not a folder
])
def test_validate_bad_input_is_exit_2(args, needle, capsys):
    status, _, err = run(["validate", REFERENCE, *args], capsys)  # in-process: the CLI's own error boundary
    assert status == 2, err
    assert needle in err and one_line(err)


def test_the_full_beam_model_matches_the_3d_part(monkeypatch, capsys):
    """Issue 12's end-to-end check: the beam model with its rigid corner offsets and the plate-strip width
    model against the 3D C3D20R continuum of the actual part (fillets, free edges) at 100, 500 and 900 N.
    Measured at nine loads: within 0.08 % in k and 0.16 % in elongation; without the width model the
    difference is -0.2 % at 100 N and +0.6 % at 500 N (the width effect no 2D model has).

    The continuum is ccx's stored run of this very deck (tests/data/ccx_run_3d_coarse.json, written by
    tests/ccx_stored.py; a live ccx run costs a minute of CI): ``vsu validate`` runs in-process with that
    run in place of ccx, everything else (the beam model, the width model, the comparison, the JSON) live.
    The 3D pipeline itself runs live in test_3d_free_edges_against_2d."""
    check_design("3d_coarse", load_design(REFERENCE))
    monkeypatch.setattr(validate_module, "run_continuum", stored_runner("3d_coarse"))
    status, out, err = run(["validate", REFERENCE, "--continuum", "3d", "--loads", "100,500,900",
                            "--width-model", "plate-strip", "--tolerance", "0.25", "--json"], capsys)
    assert status == 0, err
    doc = json.loads(out)
    assert doc["beam"]["width_model"] == "plate-strip" and doc["beam"]["corner_offsets"] == "root"
    assert doc["element"] == "C3D20R" and doc["n_elements"] == stored("3d_coarse")["n_elements"]
    k_ccx = [p["continuum_stiffness_N_per_m"] for p in doc["points"]]
    assert k_ccx == pytest.approx(stored("3d_coarse")["stiffness_N_per_m"], rel=1e-12)
    dk = [p["stiffness_difference_percent"] for p in doc["points"]]
    assert max(abs(x) for x in dk) < 0.15, dk
