"""The continuum deck's load introduction re-measured (not a test module; ``python
tests/ccx_load_introduction.py [DESIGN] [MESH]``, about a minute of ccx on the coarse mesh): the 2D deck of
``vsu validate`` (the A cut tied to move rigidly along AC, the pull on its inner end) against the same deck
with a uniform traction over the A cut instead (its *EQUATION removed, the pull spread as the consistent
nodal loads of the quadratic edges, 1/6, 4/6, 1/6 of each edge's share; the elongation the work-conjugate
mean -2 sum f_i u_x,i / sum f_i). k by the deck's own stencil. Prints k and delta of the traction over the
rigid cut, minus 1, in % at the paper's loads; the figures are in
vsu.analysis.continuum.validate.LOAD_INTRODUCTION and docs/discretisation.md."""

from __future__ import annotations

import re
import sys

import numpy as np

from vsu.analysis.continuum.ccx import parse_ccx_dat, run_ccx_job
from vsu.analysis.continuum.run import central_stiffness
from vsu.design.rhombus.continuum_deck import continuum_deck
from vsu.design.schema import load_design
from vsu.paper import PAPER_LOADS_N


def traction_deck(deck) -> tuple[str, np.ndarray, np.ndarray]:
    """(the deck's text with a uniform traction over the A cut, the cut's node numbers, their weights)."""
    cut = np.asarray(deck.mesh.cut_a)
    x = deck.mesh.nodes[cut, 0]
    order = np.argsort(x)
    cut, x = cut[order], x[order]
    w = np.zeros(cut.size)
    for e in range(0, cut.size - 1, 2):  # corner, mid, corner of each quadratic edge
        length = abs(x[e + 2] - x[e])
        w[e:e + 3] += np.array([1.0, 4.0, 1.0]) * length / 6.0
    w /= w.sum()
    lines = deck.text.split("\n")
    i0 = lines.index("*EQUATION")
    i1 = next(i for i in range(i0 + 1, len(lines)) if lines[i].startswith("*STEP"))
    out = []
    for line in lines[:i0] + lines[i1:]:
        load = re.match(r"REF, 1, (.*)$", line)
        if load:
            f = float(load.group(1))
            out += [f"{int(n) + 1}, 1, {f * wi:.12e}" for n, wi in zip(cut, w, strict=True)]
        else:
            out.append("*NODE PRINT, NSET=CUTA" if line == "*NODE PRINT, NSET=REF" else line)
    return "\n".join(out), cut + 1, w


def main(design: str = "reference", mesh: str = "coarse") -> None:
    deck = continuum_deck(load_design(design), "2d", mesh, PAPER_LOADS_N, stress=False)
    n = len(deck.schedule.steps_N)
    dat = run_ccx_job(deck.text, None, timeout_s=1800).dat_text
    rigid = parse_ccx_dat(dat, deck.ref_node, 0, n, "quarter")
    text, nodes, w = traction_deck(deck)
    dat = run_ccx_job(text, None, timeout_s=1800).dat_text
    traction = sum(wi * parse_ccx_dat(dat, int(node), 0, n, "quarter")
                   for node, wi in zip(nodes, w, strict=True))
    (d_r, k_r), (d_t, k_t) = (central_stiffness(deck.schedule, x) for x in (rigid, traction))
    print(f"{design}, 2d {mesh} ({deck.n_elements} {deck.element}); loads {list(PAPER_LOADS_N)} N")
    print("k traction / rigid - 1 [%]:    ", " ".join(f"{v:+.4f}" for v in 100 * (k_t / k_r - 1)))
    print("delta traction / rigid - 1 [%]:", " ".join(f"{v:+.4f}" for v in 100 * (d_t / d_r - 1)))


if __name__ == "__main__":
    main(*sys.argv[1:])
