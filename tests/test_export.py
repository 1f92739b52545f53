"""CalculiX/Abaqus deck writer, .dat parser and the ``vsu export`` CLI (no ccx needed)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from design_helpers import example

from vsu.analysis.continuum import ccx
from vsu.cli import main
from vsu.design import dump_design_toml
from vsu.design.mesh import LINK_FACTOR
from vsu.design.rhombus import ccx_deck as export
from vsu.design.rhombus.offsets import corner_offsets
from vsu.errors import InputError


def cards(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith("*") and not line.startswith("**")]


def block(text: str, card: str) -> list[str]:
    """Data lines following the first card line starting with ``card``."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(card))
    out = []
    for line in lines[start + 1:]:
        if line.startswith("*"):
            break
        out.append(line)
    return out


@pytest.mark.parametrize("model,element,n,nodes,elements", [
    ("full", "B32", 10, 80, 40), ("full", "B31", 10, 40, 40),
    ("quarter", "B32", 10, 21, 10), ("quarter", "B31", 7, 8, 7),
])
def test_deck_cards_and_counts(tmp_path, model, element, n, nodes, elements):
    loads = [100.0, 200.0, 300.0]
    deck = export.write_inp(example(corner_offsets="none"), tmp_path / "d.inp", elements_per_side=n,
                            loads_N=loads, model=model, element=element)
    text = deck.path.read_text()
    assert deck.text == text
    assert (deck.n_nodes, deck.n_elements) == (nodes, elements)
    assert len(block(text, "*NODE")) == nodes
    assert len(block(text, f"*ELEMENT, TYPE={element}")) == elements
    c = cards(text)
    assert c[0] == "*HEADING"
    for needed in ("*MATERIAL, NAME=FLEXURE", "*ELASTIC", "*BOUNDARY", "*STATIC", "*CLOAD",
                   "*NODE PRINT, NSET=NAC"):
        assert needed in c, needed
    assert any(x.startswith("*BEAM SECTION") and "SECTION=RECT" in x for x in c)
    assert c.count("*STEP, NLGEOM, INC=1000") == 3 and c.count("*END STEP") == 3
    # the loads, one step each: t at A along -x (t/2 in the quarter model) and t at C along +x
    cload = [ln for i, ln in enumerate(text.splitlines()) if i and text.splitlines()[i - 1] == "*CLOAD"]
    assert len(cload) == 3
    values = [float(v) for v in re.findall(r"^NA, 1, (\S+)$", text, flags=re.M)]
    factor = 1.0 if model == "full" else 0.5
    np.testing.assert_allclose(values, [-factor * t for t in loads])
    if model == "full":
        np.testing.assert_allclose([float(v) for v in re.findall(r"^NC, 1, (\S+)$", text, flags=re.M)], loads)


def node_coords(text: str) -> dict[int, np.ndarray]:
    out = {}
    for line in block(text, "*NODE"):
        i, x, y, z = line.split(",")
        out[int(i)] = np.array([float(x), float(y), float(z)])
    return out


def test_deck_geometry_section_and_modulus():
    d = example()
    deck = export.inp_text(d, elements_per_side=8, loads_N=[1.0], model="full")
    text = deck.text
    nodes = node_coords(text)
    P = d.geometry.corner_points()
    for name, node in (("A", deck.node_A), ("C", deck.node_C)):
        np.testing.assert_allclose(nodes[node][:2], P["ABCD".index(name)], atol=1e-14)
    np.testing.assert_allclose(nodes[int(block(text, "*NSET, NSET=NB")[0])][:2], P[1], atol=1e-14)
    # B32: end, middle, end; the middle node halfway
    conn = [tuple(int(v) for v in line.split(",")[1:]) for line in block(text, "*ELEMENT")]
    for i, m, j in conn:
        np.testing.assert_allclose(nodes[m], (nodes[i] + nodes[j]) / 2, atol=1e-14)
    # closed loop: every node in 2 elements' ends or 1 middle
    ends = np.bincount([c for e in conn for c in (e[0], e[2])])
    assert set(ends[1:][ends[1:] > 0]) == {2}
    # plate modulus E/(1 - nu^2) and Poisson 0 on the *ELASTIC card, stated in a comment
    e_card = block(text, "*ELASTIC")[0].split(",")
    assert float(e_card[0]) == pytest.approx(190e9 / 0.91, rel=1e-9) and float(e_card[1]) == 0.0
    assert "plate modulus E/(1-nu^2)" in text
    assert block(text, "*BEAM SECTION")[:2] == [f"{0.04:.9e}, {0.455e-3:.9e}", "0.0, 0.0, 1.0"]
    # beam design: E itself, material Poisson ratio on request
    beam = export.inp_text(example(section_modulus="beam"), elements_per_side=4, loads_N=[1.0],
                           deck_poisson_ratio=None)
    e_card = block(beam.text, "*ELASTIC")[0].split(",")
    assert float(e_card[0]) == pytest.approx(190e9) and float(e_card[1]) == 0.3
    # supports of the full model: rigid-body modes only
    assert block(text, "*BOUNDARY") == ["NB, 1, 1", "NB, 3, 3", "ND, 1, 1", "ND, 3, 3", "NA, 2, 3"]


def test_full_deck_links_the_offset_corners(tmp_path):
    """With corner offsets the full deck joins each offset corner to its two sides by a stiff link (material
    LINK, LINK_FACTOR x E, the corner section); the quarter deck needs none (A' and B' take the supports)."""
    d = example()
    off = corner_offsets(d)
    links = 2 * (2 * (off.acute_m > 0) + 2 * (off.obtuse_m > 0))
    assert links > 0
    full = export.inp_text(d, elements_per_side=10, loads_N=[1.0], model="full", element="B31")
    assert full.n_elements == 40 + links and full.n_nodes == 40 + links  # a corner node, two side ends
    assert "*MATERIAL, NAME=LINK" in full.text and f"{LINK_FACTOR * full.modulus_Pa:.9e}" in full.text
    quarter = export.inp_text(d, elements_per_side=10, loads_N=[1.0], model="quarter", element="B31")
    assert (quarter.n_nodes, quarter.n_elements) == (11, 10) and "NAME=LINK" not in quarter.text
    x_a = float(block(quarter.text, "*NODE")[0].split(",")[1])
    assert x_a == pytest.approx(d.geometry.corner_points()[0, 0] + off.acute_m * math.cos(
        d.geometry.half_angle_rad), abs=1e-12)  # the first node is A'


def test_tapered_deck_has_sections_from_the_profile():
    d = example(corner_thickness_mm=1.2, taper_length_fraction=0.25, taper_exponent=1.0)
    deck = export.inp_text(d, elements_per_side=8, loads_N=[1.0], model="quarter")
    text = deck.text
    sections = re.findall(r"\*BEAM SECTION, ELSET=(SEC\d+).*\n(\S+), (\S+)\n", text)
    # midpoints between A' and B' (the 1.2 mm corners' offsets move them): the taper's are distinct, the
    # uniform middle's one
    h = sorted(float(t) for _, _, t in sections)
    s0, s1 = corner_offsets(d).span
    mids = s0 + (s1 - s0) * (np.arange(8) + 0.5) / 8
    expected = sorted({float(f"{v:.12g}") for v in d.geometry.thickness_at(np.minimum(mids, 1 - mids))})
    np.testing.assert_allclose(h, expected, rtol=1e-9)
    assert len(h) == 5
    members = sum(len(",".join(block(text, f"*ELSET, ELSET={name}")).split(",")) for name, _, _ in sections)
    assert members == 8


def test_deck_option_validation():
    d = example()
    with pytest.raises(InputError, match="elements_per_side"):
        export.inp_text(d, elements_per_side=0)
    with pytest.raises(InputError, match="model"):
        export.inp_text(d, model="half")
    with pytest.raises(InputError, match="element"):
        export.inp_text(d, element="B33")
    for bad in ([], [100.0, 50.0], [-1.0], [math.nan]):
        with pytest.raises(InputError, match="loads_N"):
            export.inp_text(d, loads_N=bad)


DAT = """
 displacements (vx,vy,vz) for set NAC and time  0.5000000E+00

         1 -9.036541E-04  0.000000E+00  8.271806E-25
        81  9.036541E-04  2.003362E-18  1.609775E-13

 displacements (vx,vy,vz) for set NAC and time  0.1000000E+01

         1 -1.593935E-03  0.000000E+00  1.654361E-24
        81  1.593935E-03 -2.152386E-16 -2.443966E-14

 stresses (elem, integ.pnt.,sxx,syy,szz,sxy,sxz,syz) for set EALL and time  0.1000000E+01

         1   1 1.0 2.0 3.0 4.0 5.0 6.0

 displacements (vx,vy,vz) for set NAC and time  0.2000000E+01

         1 -2.557195E-03  0.000000E+00  0.000000E+00
        81  2.557195E-03 -1.605662E-15  5.008839E-13
"""


def test_parse_ccx_dat():
    e = ccx.parse_ccx_dat(DAT, 1, 81, 3)
    np.testing.assert_allclose(e, [2 * 1.593935e-3, 2 * 2.557195e-3])  # step 3 did not complete
    q = ccx.parse_ccx_dat(DAT, 1, 0, 2, model="quarter")
    np.testing.assert_allclose(q, [2 * 1.593935e-3, 2 * 2.557195e-3])
    assert ccx.parse_ccx_dat("", 1, 81, 2).size == 0


def test_ccx_result_stiffness():
    t = np.array([1.0, 2.0, 3.0])
    r = ccx.CcxResult(t, t / 1000.0, (1.0, 2.0, 3.0), True, "", "")
    np.testing.assert_allclose(r.secant_stiffness_N_per_m, 1000.0)
    np.testing.assert_allclose(r.tangent_stiffness_N_per_m, 1000.0)


def test_cli_export_formats(tmp_path, capsys):
    p = tmp_path / "d.toml"
    p.write_text(dump_design_toml(example()))
    assert main(["export", str(p), "--format", "stl", "--out", str(tmp_path / "d.stl")]) == 0
    assert "volume 4079.67 mm^3" in capsys.readouterr().out  # with the 0.2 mm fillets
    assert main(["export", str(p), "--out", str(tmp_path / "d.3mf")]) == 0
    assert main(["export", str(p), "--format", "inp", "--out", str(tmp_path / "d.inp"),
                 "--elements-per-side", "6", "--model", "quarter", "--loads-N", "10,20"]) == 0
    out = capsys.readouterr().out
    assert "13 nodes, 6 B32 elements, 2 load steps" in out
    assert (tmp_path / "d.stl").stat().st_size > 84 and (tmp_path / "d.3mf").exists()
    assert (tmp_path / "d.inp").read_text().count("*STEP") == 2


def test_cli_bad_input_exits_2(tmp_path, capsys):
    p = tmp_path / "d.toml"
    p.write_text(dump_design_toml(example()).replace("thickness_mm = 0.455", "thickness_mm = -1.0"))
    assert main(["export", str(p), "--out", str(tmp_path / "d.stl")]) == 2
    err = capsys.readouterr().err
    assert "geometry.thickness_mm [mm] = -1.0" in err and "Traceback" not in err
    assert not (tmp_path / "d.stl").exists()
    good = tmp_path / "g.toml"
    good.write_text(dump_design_toml(example()))
    assert main(["export", str(good), "--out", str(tmp_path / "d.step")]) == 2
    assert main(["export", str(good), "--out", str(tmp_path / "d.inp"), "--elements-per-side", "0"]) == 2
    assert main(["export", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "d.stl")]) == 2
    assert "--elements-per-side" in capsys.readouterr().err
