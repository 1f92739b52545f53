"""``vsu sweep``: run a sweep into its output directory and write what it found.

Files (:data:`SWEEP_FILES`): ``sweep.csv`` (every design, in sweep order, :mod:`vsu.report.sweep_table`),
``pareto.csv`` (the designs on the Pareto front of range, linearity, safety and mass; same columns),
``sweep_summary.json`` (spec, counts per status, the front, the run's throughput) and ``sweep.pdf`` (the
objectives pairwise with the front marked, each parameter against the objectives).

While the sweep runs, each design's row goes to the journal ``sweep.partial.csv`` in the folder as soon as
it is done (the only file written before the end); at the end the four files are written as one folder
transaction (:class:`vsu.output.FolderOutput`, like ``vsu report``): the folder holds the previous run's
files whole until the new ones are complete, and the swap drops the journal. An interrupted sweep leaves
the journal (and the previous files, untouched); a rerun into the same folder skips the designs done in
either.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np

from ..analysis.studies.executor import ExecutorInfo
from ..analysis.studies.sweep import (
    OBJECTIVES,
    STATUSES,
    SweepRun,
    SweepSpec,
    front,
    point_keys,
    run_sweep,
    sample_values,
)
from ..output import FolderOutput
from ..paths import display_path
from .progress import ProgressBar
from .serialise import json_text, to_dict
from .study_plots import write_sweep_pdf
from .sweep_table import JOURNAL, SWEEP_CSV, SweepTable, objective_columns
from .writer import report_date

__all__ = ["SWEEP_FILES", "SweepReport", "sweep_report", "sweep_summary", "model_summary"]

SWEEP_FILES = (SWEEP_CSV, "pareto.csv", "sweep_summary.json", "sweep.pdf")


def sweep_output(out_dir: str | os.PathLike, pdf: bool = True) -> FolderOutput:
    """The sweep's output folder (:data:`SWEEP_FILES`, without the PDF when ``pdf`` is False; a previous
    run's PDF and the journal are vsu's and not kept); :meth:`~vsu.output.FolderOutput.check` it before
    the work."""
    names = SWEEP_FILES if pdf else SWEEP_FILES[:-1]
    return FolderOutput(out_dir, names, field="out_dir", owned=(*SWEEP_FILES, JOURNAL))


@dataclass(frozen=True, eq=False)
class SweepReport:
    """A sweep run into its directory.

    Attributes
    ----------
    run : SweepRun
        What this run characterised.
    counts : dict
        Designs per status, all runs together.
    front : tuple of int
        Sweep indices of the designs on the Pareto front.
    files : tuple of Path
    model : dict
        The designs' model, all runs together (:func:`model_summary`).
    """

    run: SweepRun
    counts: dict
    front: tuple[int, ...]
    files: tuple[Path, ...]
    model: dict

    @property
    def model_line(self) -> str:
        """The designs' model in words: width model, discretisation, largest error estimate."""
        return _model_line(self.run.spec, self.model)


def _float(text: str) -> float:
    try:
        return float(text) if text != "" else np.nan
    except ValueError:
        return np.nan


def model_summary(rows: list[dict]) -> dict:
    """The model of the characterised designs: the designs per width model (``plate-strip``, ``none``, ``none
    (outside the plate-strip range: ...)``), the discretisations used and the largest error estimate of k_v
    over every design and load [%] (NaN on one plain mesh)."""
    done = [r for r in rows if r.get("width_model")]
    models: dict[str, int] = {}
    for r in done:
        models[r["width_model"]] = models.get(r["width_model"], 0) + 1
    err = [_float(r["max_stiffness_error_estimate_percent"]) for r in done]
    err = [e for e in err if np.isfinite(e)]
    return {"width_models": models, "discretisation": sorted({r["discretisation"] for r in done}),
            "max_stiffness_error_estimate_percent": max(err) if err else float("nan")}


def _short(name: str) -> str:
    """A width model's name without the band (in sweep.csv): ``none (outside the plate-strip range: ...)``
    -> ``none, outside the plate-strip range``."""
    return "none, outside the plate-strip range" if name.startswith("none (outside") else name


def _model_line(spec: SweepSpec, model: dict) -> str:
    """The model in words, two lines: the width model (designs per model), then the discretisation and the
    largest error estimate."""
    wm = ", ".join(f"{_short(k)} ({n} designs)" for k, n in model["width_models"].items()) or spec.model_name
    mesh = (f"{spec.elements_per_side} elements per side" if spec.elements_per_side is not None
            else "the default mesh")
    disc = "; ".join(model["discretisation"]) or (
        mesh + (", Richardson-extrapolated" if spec.extrapolated else ", one mesh"))
    err = model["max_stiffness_error_estimate_percent"]
    est = f"; largest error estimate of k_v {err:.2g} %" if np.isfinite(err) else ""
    return f"width model {wm}\ndiscretisation: {disc}{est}"


def sweep_summary(spec: SweepSpec, run: SweepRun, counts: dict, front_idx, rows: list[dict]) -> dict:
    """sweep_summary.json: the spec, the counts, the model of the designs (:func:`model_summary`), the front
    (index, key, parameters, objectives)."""
    cols = objective_columns()
    return {
        "spec": {"name": spec.name, "source": display_path(spec.source), "base": to_dict(spec.base),
                 "sample": spec.sample, "count": spec.size, "levels": list(spec.levels), "seed": spec.seed,
                 "parameters": {p.key: [p.lower, p.upper] for p in spec.parameters}, **spec.settings()},
        "statuses": STATUSES,
        "counts": counts,
        "model": model_summary(rows),
        "objectives": {c: ("max" if big else "min")
                       for c, big in zip(cols, OBJECTIVES.values(), strict=True)},
        "pareto": [{"index": i, "key": rows[i]["key"],
                    "parameters": {k: _float(rows[i][k]) for k in spec.keys},
                    "objectives": {c: _float(rows[i][c]) for c in cols}} for i in front_idx],
    }


def _run_lines(spec: SweepSpec, run: SweepRun, counts: dict, n_front: int, model: dict) -> list[str]:
    lines = [f"spec {spec.name} ({display_path(spec.source) or 'given'}): {spec.size} designs, {spec.sample} "
             f"sample" + (f" (seed {spec.seed})" if spec.sample != "grid" else f" {list(spec.levels)}"),
             f"base design {spec.base.name}; {spec.model} model; loads {min(spec.loads_N):g}.."
             f"{max(spec.loads_N):g} N",
             *_model_line(spec, model).splitlines(),
             "parameters: " + ", ".join(f"{p.key} in [{p.lower:g}, {p.upper:g}]" for p in spec.parameters),
             "status: " + ", ".join(f"{k} {v}" for k, v in counts.items() if v),
             "Pareto front (range max, linearity deviation min, safety factor max, mass min): "
             f"{n_front} designs"]
    if run.points:
        lines.append(f"this run: {len(run.points)} designs in {run.seconds:.2f} s ({run.rate:.1f} designs/s) "
                     f"on {run.executor}; {run.skipped} found done")
    else:
        lines.append(f"this run: nothing left to do ({run.skipped} designs found done)")
    return lines


def sweep_report(spec: SweepSpec, out_dir: str | os.PathLike, info: ExecutorInfo, *, quiet: bool = True,
                 date: datetime | None = None, pdf: bool = True) -> SweepReport:
    """Run ``spec`` on ``info``'s executor into ``out_dir`` and write :data:`SWEEP_FILES` (see the module
    docstring: the rows journalled as they are done, the files written as one transaction at the end).

    Designs already done in ``out_dir`` (its ``sweep.csv`` or journal) are skipped. A progress bar (rate,
    time left) goes to stderr when it is a terminal and not ``quiet``.
    """
    output = sweep_output(out_dir, pdf)
    out = output.check()
    date = report_date() if date is None else date
    keys = point_keys(spec, sample_values(spec))
    with SweepTable(out, spec, keys) as table:
        done = table.done_keys
        if len(done) < len(keys) or table.path.exists():  # all done and no journal: none is begun
            table.open_journal()
        with ProgressBar(len(keys), len(done), desc=spec.name, quiet=quiet) as bar:
            def on_point(point) -> None:
                table.append(spec, point)
                bar.update()

            run = run_sweep(spec, info, skip=done, on_point=on_point)
        rows = [table.rows[i] for i in range(len(keys))]
        ok = np.array([r["status"] == "ok" for r in rows])
        cols = objective_columns()
        y = np.array([[_float(r[c]) for c in cols] for r in rows]).reshape(len(rows), len(cols))
        y[~ok] = np.nan
        on_front = front(y)
        front_idx = tuple(int(i) for i in np.flatnonzero(on_front))
        counts = {s: 0 for s in STATUSES}
        for r in rows:
            counts[r["status"]] += 1
        summary = sweep_summary(spec, run, counts, front_idx, rows)
        summary["this_run"] = {"evaluated": len(run.points), "skipped": run.skipped,
                               "seconds": round(run.seconds, 3), "executor": run.executor}
        with output.transaction() as tmp:  # (the journal stays locked: no other run appends meanwhile)
            (tmp / SWEEP_CSV).write_text(table.text(), encoding="utf-8")
            (tmp / "pareto.csv").write_text(table.text(front_idx), encoding="utf-8")
            (tmp / "sweep_summary.json").write_text(json_text(summary) + "\n", encoding="utf-8")
            if pdf:
                numeric = {c: np.array([_float(r[c]) for r in rows]) for c in (*cols, *spec.keys)}
                write_sweep_pdf(tmp / "sweep.pdf", numeric, cols, list(spec.keys), ok, on_front,
                                _run_lines(spec, run, counts, len(front_idx), summary["model"]), date)
    return SweepReport(run, counts, front_idx, tuple(out / n for n in output.names), summary["model"])
