"""The STEP solid (vsu export --format step, the optional extra cad): read back by OpenCASCADE, its volume
against the exact integral and the hand closed form; without the extra, one line naming it, exit 2."""

from __future__ import annotations

import math
import sys

import pytest
from cli_helpers import one_line, run
from design_helpers import example

from vsu.design import load_design
from vsu.design.cad.step import read_step_volume, step_available, write_step
from vsu.design.rhombus.fillet import filleted_volume

needs_cad = pytest.mark.skipif(
    not step_available(), reason="the optional extra cad (build123d on OpenCASCADE) is not installed: "
    "pip install -e '.[cad]'; CI does not install it (about 1 GB and minutes to install)")

_A = math.radians(27.1)


def _half_fillet_mm2(r: float, beta: float) -> float:  # as tests/test_solid.py
    return r * r * (1.0 / math.tan(beta) - (math.pi / 2 - beta)) / 2.0


V_HAND_MM3 = 40.0 * (4 * 56.0 * 0.455
                     + 4 * (_half_fillet_mm2(0.2, _A) + _half_fillet_mm2(0.2, math.pi / 2 - _A)))


@needs_cad
def test_reference_step_volume_and_exact_arcs(tmp_path):
    d = load_design("reference")
    res = write_step(d, tmp_path / "reference.step")
    volume, n_faces, n_cyl = read_step_volume(res.path)  # read back again, independently of write_step
    assert volume == pytest.approx(filleted_volume(d) * 1e9, rel=1e-6)
    assert res.volume_mm3 == pytest.approx(volume, rel=1e-12)
    assert n_cyl == 4 == res.n_cylindrical_faces  # the fillets are cylinders, not facets
    assert n_faces == res.n_faces
    assert res.mass_g == pytest.approx(filleted_volume(d) * 8000.0 * 1e3, rel=1e-6)


@needs_cad
def test_uniform_step_matches_the_hand_closed_form(tmp_path, capsys):
    path = tmp_path / "u.stp"
    res = write_step(example(), path)
    assert res.volume_mm3 == pytest.approx(V_HAND_MM3, rel=1e-6)
    status, text, err = run(["export", "reference", "--out", str(tmp_path / "r.stp")], capsys)
    assert status == 0, err
    assert "4 cylindrical" in text and (tmp_path / "r.stp").exists()


def test_missing_cad_extra_is_one_line_naming_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "build123d", None)  # import build123d now raises ImportError
    out = tmp_path / "r.step"
    status, _, err = run(["export", "reference", "--format", "step", "--out", str(out)], capsys)
    assert status == 2 and one_line(err)
    assert "vsu[cad]" in err and "--format" in err
    assert not out.exists() and list(tmp_path.iterdir()) == []


@needs_cad
def test_stack_step_has_every_unit(tmp_path):
    from test_cad_dxf import stack_of

    d = stack_of(3)
    res = write_step(d, tmp_path / "stack.step")
    assert res.volume_mm3 == pytest.approx(3 * filleted_volume(d) * 1e9, rel=1e-6)
    assert res.n_cylindrical_faces == 12
