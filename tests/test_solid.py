"""The solid (vsu.solid): volume against hand values and the exact profile; watertight; STL/3MF."""

from __future__ import annotations

import importlib.util
import math
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from design_helpers import example

from vsu.design import solid
from vsu.design.rhombus.fillet import filleted_volume
from vsu.errors import InputError

TAPERED = dict(corner_thickness_mm=1.2, taper_length_fraction=0.2, taper_exponent=2.0)

# uniform sides, sharp inner corners: V = 4 L h w (see tests/test_geometry.py for the derivation)
# = 4 * 56 * 0.455 * 40 mm^3 = 4076.8 mm^3. A fillet of radius r in a corner whose straight inner edges meet
# the diagonal at the half-angle beta fills, on each side of the diagonal, the kite between the vertex, the
# tangent point and the centre less the circular sector: r^2 (cot(beta) - (pi/2 - beta)) / 2. Four inner
# corners, two halves each, beta = a at A and C, pi/2 - a at B and D; r = 0.2 mm (the default).
V_SHARP_MM3 = 4 * 56.0 * 0.455 * 40.0


def _fillet_mm2(r: float, beta: float) -> float:
    return r * r * (1.0 / math.tan(beta) - (math.pi / 2 - beta)) / 2.0


_A = math.radians(27.1)
V_HAND_MM3 = V_SHARP_MM3 + 4 * 40.0 * (_fillet_mm2(0.2, _A) + _fillet_mm2(0.2, math.pi / 2 - _A))  # 4079.66


def test_uniform_solid_volume_mass_bounds():
    d = example()
    mesh = solid.build_solid(d)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.is_volume
    assert mesh.euler_number == 0  # a ring: genus 1
    props = solid.solid_properties(d, mesh)
    assert props.volume_m3 == pytest.approx(V_HAND_MM3 * 1e-9, rel=1e-6)  # 24 chords per half arc
    assert props.exact_volume_m3 == pytest.approx(V_HAND_MM3 * 1e-9, rel=1e-13)
    assert props.mass_kg == pytest.approx(props.volume_m3 * 8000.0, rel=1e-15)
    assert props.mass_kg == pytest.approx(V_HAND_MM3 * 8e-6, rel=1e-6)
    assert props.watertight
    a, h, L = math.radians(27.1), 0.455e-3, 0.056
    half = [L * math.cos(a) + h / (2 * math.sin(a)), L * math.sin(a) + h / (2 * math.cos(a)), 0.02]
    np.testing.assert_allclose(props.bounds_m, [[-v for v in half], half], rtol=1e-9)
    np.testing.assert_allclose(props.envelope_m, d.geometry.envelope_m, rtol=1e-9)


@pytest.mark.parametrize("changes", [TAPERED, dict(TAPERED, taper_exponent=0.5, taper_length_fraction=0.5),
                                     dict(corner_thickness_mm=0.3, taper_length_fraction=0.3)])
def test_tapered_solid_volume_matches_exact_integral(changes):
    d = example(**changes)
    props = solid.solid_properties(d)
    assert props.watertight
    assert props.volume_m3 == pytest.approx(filleted_volume(d), rel=1e-4)  # sampling of the curved edges only
    np.testing.assert_allclose(props.envelope_m, d.geometry.envelope_m, rtol=1e-6)
    finer = solid.solid_properties(d, n_taper=256)
    assert abs(finer.volume_relative_error) <= abs(props.volume_relative_error) + 1e-9


def test_stl_round_trip(tmp_path):
    import trimesh

    for d in (example(), example(**TAPERED)):
        mesh = solid.build_solid(d)
        path = solid.export_mesh(d, tmp_path / f"{d.name}.stl", mesh=mesh)
        back = trimesh.load(path, force="mesh")
        assert back.is_watertight
        assert back.volume * 1e-9 == pytest.approx(mesh.volume, rel=1e-5)  # mm in the file, float32
        np.testing.assert_allclose(back.bounds * 1e-3, mesh.bounds, rtol=1e-6)
    m = solid.export_mesh(example(), tmp_path / "in_m.stl", units="m")
    assert trimesh.load(m, force="mesh").volume == pytest.approx(V_HAND_MM3 * 1e-9, rel=2e-5)


def read_3mf(path):
    ns = {"m": "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"}
    with zipfile.ZipFile(path) as zf:
        assert {"[Content_Types].xml", "_rels/.rels", "3D/3dmodel.model"} <= set(zf.namelist())
        root = ET.fromstring(zf.read("3D/3dmodel.model"))
    v = np.array([[float(e.get(c)) for c in "xyz"] for e in root.iterfind(".//m:vertex", ns)])
    f = np.array([[int(e.get(c)) for c in ("v1", "v2", "v3")] for e in root.iterfind(".//m:triangle", ns)])
    return root.get("unit"), v, f


def test_3mf_round_trip(tmp_path):
    import trimesh

    d = example(**TAPERED)
    mesh = solid.build_solid(d)
    path = solid.export_mesh(d, tmp_path / "t.3mf", mesh=mesh)
    unit, v, f = read_3mf(path)
    assert unit == "millimeter"
    back = trimesh.Trimesh(v, f, process=True)
    assert back.is_watertight
    assert back.volume * 1e-9 == pytest.approx(mesh.volume, rel=1e-8)
    again = solid.export_mesh(d, tmp_path / "t2.3mf", mesh=mesh)
    assert again.read_bytes() == path.read_bytes()  # deterministic
    with pytest.raises(InputError, match="units"):
        solid.export_mesh(d, tmp_path / "t.3mf", units="m", mesh=mesh)


@pytest.mark.skipif(importlib.util.find_spec("lxml") is None, reason="trimesh's 3MF reader needs lxml")
def test_3mf_loads_in_trimesh(tmp_path):  # pragma: no cover - depends on lxml
    import trimesh

    path = solid.export_mesh(example(), tmp_path / "u.3mf")
    assert trimesh.load(path, force="mesh").volume * 1e-9 == pytest.approx(V_HAND_MM3 * 1e-9, rel=1e-6)


def test_export_is_atomic_and_checks_format(tmp_path):
    target = tmp_path / "keep.stl"
    target.write_bytes(b"good")
    with pytest.raises(InputError, match="format"):
        solid.export_mesh(example(), tmp_path / "x.step")
    with pytest.raises(InputError, match="units"):
        solid.export_mesh(example(), target, units="inch")
    assert target.read_bytes() == b"good"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.stl"]  # no temporary files left


def test_heavy_imports_are_lazy():
    import subprocess
    import sys

    code = ("import sys, vsu.design.solid, vsu.design.rhombus.geometry, vsu.design.rhombus.ccx_deck, "
            "vsu.design; "
            "print('trimesh' in sys.modules, 'manifold3d' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


# ------------------------------------------------------------------ the solid is an optional stage
_NO_MANIFOLD = "import sys; sys.modules['manifold3d'] = None\n"  # any import of manifold3d now fails


def _run(code: str, *args: str):
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=120)


def test_characterisation_does_not_need_the_solid_builder():
    """Volume, mass and envelope come from the exact profile: manifold3d is never imported."""
    code = _NO_MANIFOLD + (
        "import math, vsu\n"
        "from vsu.design.rhombus import fillet as G\n"
        "d = vsu.load_design('reference')\n"
        "r = vsu.characterise(d, [100.0, 500.0, 900.0], 8, dense_points=3)\n"
        "assert math.isclose(r.volume_m3, G.filleted_volume(d), rel_tol=1e-15), r.volume_m3\n"
        "assert math.isclose(r.mass_kg, G.filleted_volume(d) * d.material.density_kg_per_m3, rel_tol=1e-15)\n"
        "assert r.envelope_m == tuple(d.geometry.envelope_m)\n"
        "assert 'manifold3d' not in sys.modules or sys.modules['manifold3d'] is None\n"
        "print('ok')\n")
    done = _run("import sys\n" + code)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"


def test_failing_solid_stage_is_one_line_naming_the_stage(tmp_path):
    """`vsu characterise --out` needs the solid for the STL: if manifold3d is unusable the command says
    so in one line naming the stage (exit 1), never a traceback, and writes no CSV."""
    code = _NO_MANIFOLD + "from vsu.cli import main\nraise SystemExit(main(sys.argv[1:]))\n"
    done = _run("import sys\n" + code, "characterise", "reference", "--elements-per-side", "8",
                "--out", str(tmp_path / "out"))
    assert done.returncode == 1, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert "solid (STL/3MF) stage" in lines[0] and "manifold3d" in lines[0]
    assert "Traceback" not in done.stderr
    assert not list((tmp_path / "out").glob("*.csv")) if (tmp_path / "out").exists() else True


def test_solid_status_is_checked_by_enum_not_by_text():
    """manifold3d 4 prints its status differently; the check compares the enum itself."""
    m3d = pytest.importorskip("manifold3d")
    built = solid.build_manifold(example())
    assert built.status() == m3d.Error.NoError
    assert built.volume() > 0
