"""Stored CalculiX continuum runs of the reference design (not a test module): what ccx computed, so that a
test comparing the beam model with the continuum need not pay for a live ccx run each time (the live
pipeline, deck -> ccx -> .dat/.frd -> k and stresses, is run by the cheap tests of tests/test_continuum.py:
2D and 3D). ``python tests/ccx_stored.py`` re-runs ccx and rewrites tests/data/ccx_run_*.json.

:func:`stored_runner` replaces :func:`vsu.analysis.continuum.validate.run_continuum` by one that returns the
stored run for the deck asked for; a deck other than the stored one (model, mesh, loads, design, or any
line ccx reads: :func:`deck_body_sha256`) fails loudly, saying to re-run this script.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from vsu.analysis.continuum.run import ContinuumRun, central_stiffness, run_continuum
from vsu.design import design_to_dict, load_design
from vsu.design.rhombus.continuum_deck import continuum_deck
from vsu.paths import data_path

DATA = Path(__file__).parent / "data"
#: name -> (model, mesh, loads [N], with stresses): the runs stored
RUNS = {"3d_coarse": ("3d", "coarse", (100.0, 500.0, 900.0), False),
        "2d_coarse_stress": ("2d", "coarse", (100.0, 500.0, 900.0), True)}


def deck_body_sha256(text: str) -> str:
    """sha256 of what in a deck decides ccx's solution: without its comment lines (``**``: the design
    file's path, vsu's metadata) and its .frd output requests (``*NODE FILE``, ``*EL FILE`` and their
    variable lines: `vsu validate` asks for stresses there, the stored 3D run did not), so the same for the
    same mesh, materials, boundary conditions, loads, steps and printed results."""
    kept, skipping = [], False
    for ln in text.splitlines():
        if ln.startswith("**"):
            continue
        if ln.startswith("*"):
            skipping = ln.upper().startswith(("*NODE FILE", "*EL FILE"))
        if not skipping:
            kept.append(ln)
    return hashlib.sha256("\n".join(kept).encode()).hexdigest()


def stored(name: str) -> dict:
    return json.loads((DATA / f"ccx_run_{name}.json").read_text())


def stored_runner(name: str):
    """A stand-in for ``run_continuum(deck, ...)`` returning the stored run ``name`` (checked to be of the
    same model, mesh, loads and design as ``deck``)."""
    doc = stored(name)

    def run(deck, **_):
        got = (deck.model, deck.mesh_name, [float(t) for t in deck.schedule.loads_N], deck.n_elements)
        want = (doc["model"], doc["mesh"], doc["loads_N"], doc["n_elements"])
        assert got == want, f"the stored ccx run {name} is of {want}, not {got}: python tests/ccx_stored.py"
        assert deck_body_sha256(deck.text) == doc["deck_body_sha256"], \
            f"the deck differs from the one of the stored ccx run {name}: python tests/ccx_stored.py"
        peaks = None
        if doc["peaks_Pa"] is not None:
            peaks = {c: tuple(np.array(x) for x in v) for c, v in doc["peaks_Pa"].items()}
        assert list(deck.schedule.steps_N) == doc["steps_N"], \
            f"the stored ccx run {name} has other load steps than the deck: python tests/ccx_stored.py"
        steps_d = np.array(doc["step_elongation_m"])
        delta, k = central_stiffness(deck.schedule, steps_d)  # the deck's own stencil on ccx's elongations
        return ContinuumRun(deck, np.array(doc["steps_N"]), steps_d, np.array(doc["loads_N"]), delta, k,
                            peaks, np.array(doc["notch_roots_m"]), doc["mid_side_s"], doc["ccx_seconds"])

    return run


def check_design(name: str, design) -> None:
    """The stored run's part is ``design``'s (its geometry and elastic constants, all the continuum knows;
    else re-run ccx)."""
    now, then = json.loads(json.dumps(design_to_dict(design))), stored(name)["design"]
    for key, sub in (("geometry", None), ("material", "youngs_modulus_GPa"), ("material", "poisson_ratio")):
        a, b = now.get(key), then.get(key)
        if sub is not None:
            a, b = a.get(sub), b.get(sub)
        assert a == b, f"the reference's {sub or key} changed since the stored ccx run {name}: " \
                       "python tests/ccx_stored.py"


def _write(name: str) -> None:
    model, mesh, loads, stress = RUNS[name]
    design = load_design(data_path("designs", "reference.toml"))
    deck = continuum_deck(design, model, mesh, list(loads), stress=stress)
    run = run_continuum(deck)
    git = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout
    ccx = subprocess.run(["ccx", "-v"], capture_output=True, text=True).stdout.split()[-1]
    at = ",".join(f"{t:g}" for t in loads)
    about = (f"CalculiX {ccx} (ccx) {model} continuum of data/designs/reference.toml at {git.strip()}: "
             f"{deck.n_elements} {deck.element}, {mesh} mesh, NLGEOM, {len(deck.schedule.steps_N)} load "
             "steps; "
             f"the deck is `vsu export data/designs/reference.toml --format inp --continuum {model} --mesh "
             f"{mesh} --loads {at}` (its sha256 below), the run vsu.analysis.continuum.run.run_continuum (as "
             "`vsu validate` runs it): the AC elongation at every step from ccx's .dat, k_v by its central "
             "differences, the peak stresses from the .frd. Written by `python tests/ccx_stored.py`.")
    peaks = None if run.peaks is None else {c: [np.asarray(x).tolist() for x in v]
                                            for c, v in run.peaks.items()}
    doc = {"about": about, "model": model, "mesh": mesh, "element": deck.element,
           "n_elements": deck.n_elements,
           "deck_sha256": hashlib.sha256(deck.text.encode()).hexdigest(),
           "deck_body_sha256": deck_body_sha256(deck.text),
           "ccx_seconds": round(run.seconds, 1), "design": design_to_dict(design), "loads_N": list(loads),
           "stiffness_N_per_m": run.stiffness_N_per_m.tolist(), "elongation_m": run.elongation_m.tolist(),
           "steps_N": run.steps_N.tolist(), "step_elongation_m": np.asarray(run.step_elongation_m).tolist(),
           "peaks_Pa": peaks, "notch_roots_m": np.asarray(run.notch_roots_m).tolist(),
           "mid_side_s": run.mid_side_s}
    (DATA / f"ccx_run_{name}.json").write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    for n in sys.argv[1:] or RUNS:
        _write(n)
