"""The sweep's CSV: one row per design. While the sweep runs, each row is appended to the journal
``sweep.partial.csv`` as soon as the design is done (one write and a flush, in completion order), so that an
interrupted sweep keeps what it finished and a rerun skips it; when it ends, ``sweep.csv`` (every row, in
sweep order, so the same spec gives the same bytes however it was run) is written with the sweep's other
files as one folder transaction (:mod:`vsu.report.sweep`), which also removes the journal.

Columns: ``index``, ``key``, ``status``, ``reason``, the swept parameters (their keys, in their units), k_v at
each load (``k_at_<t>N_N_per_m``), the comparison's metric columns
(:func:`vsu.report.serialise.metrics_row`) and the model the numbers come from (:func:`model_columns`:
width_model, discretisation, the error estimate of k_v at each load and its largest in per cent). Floats in
:data:`vsu.report.tables.FLOAT_FORMAT`.

On resume the rows of both files count as done; a partial last line of the journal (a run killed while
writing) is cut off; a row whose key is not one of the spec's designs (the folder belongs to another
sweep) is refused; a journal another run is appending to (it holds its lock) is refused too.
"""

from __future__ import annotations

import csv
import fcntl
import io
import logging
import math
import os
from pathlib import Path

from ..analysis.studies.sweep import OBJECTIVES, SweepPoint, SweepSpec
from ..errors import InputError, OutputError
from .serialise import metrics_columns, metrics_row
from .tables import FLOAT_FORMAT

__all__ = ["sweep_columns", "model_columns",
           "sweep_row", "format_row", "SweepTable", "objective_columns", "read_rows",
           "SWEEP_CSV", "JOURNAL"]

#: the finished sweep's table, and the journal of the rows done while it runs
SWEEP_CSV, JOURNAL = "sweep.csv", "sweep.partial.csv"

#: metric column of each Pareto objective (VariantMetrics attribute -> sweep.csv column)
_OBJECTIVE_COLUMNS = {"range": "range", "linearity_max_deviation": "linearity_max_deviation_percent_of_span",
                      "min_safety_factor": "min_safety_factor", "mass_kg": "mass_g"}


def objective_columns() -> list[str]:
    """The sweep.csv columns of :data:`vsu.analysis.studies.sweep.OBJECTIVES`, in that order."""
    return [_OBJECTIVE_COLUMNS[a] for a in OBJECTIVES]


def _load_columns(spec: SweepSpec) -> list[str]:
    return [f"k_at_{t:g}N_N_per_m" for t in spec.loads_N]


def model_columns(spec: SweepSpec) -> list[str]:
    """The columns naming each design's model: width_model, discretisation, the discretisation error
    estimate of k_v at each load (``stiffness_error_estimate_at_<t>N_N_per_m``, empty on one plain mesh) and
    the largest over the loads as a per cent of k_v (``max_stiffness_error_estimate_percent``, as in
    comparison.csv)."""
    return ["width_model", "discretisation",
            *(f"stiffness_error_estimate_at_{t:g}N_N_per_m" for t in spec.loads_N),
            "max_stiffness_error_estimate_percent"]


def sweep_columns(spec: SweepSpec) -> list[str]:
    """The header of sweep.csv for ``spec``."""
    return ["index", "key", "status", "reason", *spec.keys, *_load_columns(spec), *metrics_columns(),
            *model_columns(spec)]


def sweep_row(spec: SweepSpec, point: SweepPoint) -> dict:
    """One design's row (user units; empty cells where it was not characterised)."""
    row = {"index": point.index, "key": point.key, "status": point.status, "reason": point.reason}
    row.update(zip(spec.keys, point.values, strict=True))
    if point.metrics is not None:
        row.update(zip(_load_columns(spec), point.stiffness_N_per_m, strict=True))
        row.update(metrics_row(point.metrics))
        cols = model_columns(spec)
        err = point.stiffness_error_estimate_N_per_m
        row.update(zip(cols, (point.width_model, point.discretisation, *err), strict=False))
        rel = [e / k for e, k in zip(err, point.stiffness_N_per_m, strict=True) if math.isfinite(e)]
        row[cols[-1]] = 100.0 * max(rel) if rel else math.nan
    return row


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, float):
        return "" if math.isnan(v) else FLOAT_FORMAT % (v + 0.0)
    return str(v)


def format_row(columns: list[str], row: dict) -> str:
    """The CSV line of ``row`` (``\\n`` included)."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_cell(row.get(c)) for c in columns])
    return buf.getvalue()


def read_rows(path: str | os.PathLike) -> tuple[list[str], list[dict]]:
    """The header and the complete rows (dicts of text) of a sweep CSV; a partial last line is dropped."""
    text = Path(path).read_text(encoding="utf-8")
    complete = text[: text.rfind("\n") + 1]
    rows = list(csv.reader(io.StringIO(complete, newline="")))
    if not rows:
        return [], []
    header = rows[0]
    return header, [dict(zip(header, r, strict=True)) for r in rows[1:] if len(r) == len(header)]


class SweepTable:
    """The rows of a sweep being run in the folder ``out``: those found done (in ``sweep.csv`` of a
    finished run and in the journal of an interrupted one), and appending new ones to the journal.

    Parameters
    ----------
    out : path
        The sweep's output folder. Nothing is written to it until :meth:`open_journal`.
    spec : SweepSpec
    keys : sequence of str
        Every design's key, in sweep order (:func:`vsu.analysis.studies.sweep.point_keys`).

    Raises
    ------
    InputError
        The folder holds another sweep (other columns, or designs that are not the spec's).
    """

    def __init__(self, out: str | os.PathLike, spec: SweepSpec, keys):
        self.out = Path(out)
        self.path = self.out / JOURNAL
        self.columns = sweep_columns(spec)
        self.position = {k: i for i, k in enumerate(keys)}
        self.lines: dict[int, str] = {}  # sweep index -> CSV line
        self.rows: dict[int, dict] = {}
        self._file = None
        for name in (SWEEP_CSV, JOURNAL):
            if (self.out / name).is_file():
                try:
                    self._read(self.out / name)
                except UnicodeDecodeError as exc:
                    self._unreadable(self.out / name, exc)

    def _unreadable(self, path: Path, exc: UnicodeDecodeError) -> None:
        """A file of the folder that is not UTF-8 text: the journal is set aside (its designs are run again),
        saying so; a finished sweep.csv is bad input."""
        if path.name != JOURNAL:
            raise InputError("out_dir", str(self.out), f"a folder whose {path.name} is UTF-8 text (byte "
                             f"{exc.start} is not: remove the file, or use another --out)")
        aside = path.with_name(f"{JOURNAL}.unreadable")
        os.replace(path, aside)  # (nothing of it was read)
        logging.getLogger("vsu.sweep").warning(
            "the journal %s was not UTF-8 text (byte %d): set aside as %s, its designs are run again",
            path, exc.start, aside.name)

    def _read(self, path: Path) -> None:
        header, rows = read_rows(path)
        if header and header != self.columns:
            raise InputError("out_dir", str(self.out), "an output directory of this sweep or a new one "
                             f"({path.name} there has other columns: another sweep spec)")
        for r in rows:
            i = self.position.get(r["key"])
            if i is None or str(i) != r["index"]:
                raise InputError("out_dir", str(self.out), "an output directory of this sweep or a new one "
                                 f"({path.name} there holds design {r['key']} of another sweep: other "
                                 "parameters, bounds or settings)")
            self.rows[i] = r
            self.lines[i] = format_row(self.columns, r)

    @property
    def done_keys(self) -> set[str]:
        """Keys of the designs found done."""
        return {r["key"] for r in self.rows.values()}

    def header(self) -> str:
        """The CSV header line."""
        return format_row(self.columns, {c: c for c in self.columns})

    def text(self, indices=None) -> str:
        """The CSV text of the rows ``indices`` (default all), in sweep order, header first."""
        return self.header() + "".join(self.lines[i] for i in (sorted(self.lines) if indices is None
                                                               else indices))

    def open_journal(self) -> None:
        """Open the journal for appending (created with its header; a partial last line, left by a run killed
        while writing, cut off), holding its lock until :meth:`close`.

        Raises
        ------
        OutputError
            Another run is appending to it, or it cannot be written.
        """
        try:
            self.out.mkdir(parents=True, exist_ok=True)
            f = open(self.path, "a+", encoding="utf-8", newline="")  # noqa: SIM115 - closed in close()
        except OSError as exc:
            raise OutputError(f"could not write {self.path} ({exc.strerror or exc})") from None
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.close()
            raise OutputError(f"another vsu sweep is running into {self.out} (it holds {self.path.name})") \
                from None
        try:
            f.seek(0)
            text = f.read()
            complete = text[: text.rfind("\n") + 1]
            if complete != text:
                f.truncate(len(complete.encode("utf-8")))
            if not complete:
                f.write(self.header())
            f.flush()
        except OSError as exc:
            f.close()
            raise OutputError(f"could not write {self.path} ({exc.strerror or exc})") from None
        self._file = f

    def append(self, spec: SweepSpec, point: SweepPoint) -> None:
        """Write ``point``'s row to the journal at once (one write, flushed)."""
        row = sweep_row(spec, point)
        line = format_row(self.columns, row)
        self._file.write(line)
        self._file.flush()
        self.lines[point.index] = line
        self.rows[point.index] = dict(zip(self.columns, next(csv.reader([line])), strict=True))

    def close(self) -> None:
        """Close the journal (and let go of its lock)."""
        if self._file is not None and not self._file.closed:
            self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()
