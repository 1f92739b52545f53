"""Writing the product's files: ``vsu report`` (CSV tables, ``summary.json``, the PDF; file names
:data:`REPORT_FILES`), the comparison's CSVs, and ``vsu characterise --out``; each output one transaction
(:mod:`vsu.output`). What each file holds: ``docs/notes/modules.md``.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

from ..analysis.arm.summary import report_arm
from ..analysis.part_study import check_measured, part_study
from ..analysis.studies.compare import Comparison
from ..analysis.studies.study import Study, StudySettings, run_study
from ..design.model import Design
from ..environment import reports_dir_override, source_date
from ..output import FolderOutput
from ..paths import project_root
from . import tables
from .arm_tables import ARM_FILES, arm_module_table, arm_tool_table
from .filenames import characterisation_files, fatigue_file, safe_stem, width_file
from .gcfreeze import gc_frozen
from .serialise import summary_dict

__all__ = [
    "REPORT_FILES",
    "COMPARISON_FILES",
    "ReportResult",
    "build_report",
    "write_report",
    "write_comparison",
    "write_characterisation",
    "check_out_dir",
    "report_output",
    "comparison_output",
    "characterisation_output",
    "characterisation_files",
    "default_report_dir",
    "report_date",
    "safe_stem",
]

log = logging.getLogger(__name__)

#: the files of a report, in the order they are listed
REPORT_FILES = (
    "characterisation_points.csv",
    "characterisation_dense.csv",
    "stress_profile.csv",
    "variants.csv",
    "comparison.csv",
    "table1.csv",
    "joint_stiffness_map.csv",
    "joint_variants.csv",
    *ARM_FILES,
    "summary.json",
    "vsu_report.pdf",
)
#: the report's file with ``measured=`` (``vsu report --measured``): the measured law per load, for
#: ``vsu joint ... --law-csv``
MEASURED_FILE = "measured_law.csv"
#: the files :func:`write_comparison` writes
COMPARISON_FILES = ("comparison.csv", "characterisation_points.csv", "characterisation_dense.csv",
                    "variants.csv")

Progress = Callable[[str], None]


def default_report_dir() -> Path:
    """``$VSU_REPORTS`` if set, else ``reports/`` at the project root (beside ``data/``)."""
    env = reports_dir_override()
    return env if env is not None else project_root() / "reports"


def report_date() -> datetime:
    """The report's date (UTC): ``$SOURCE_DATE_EPOCH`` if set (reproducible builds), else now."""
    date = source_date()
    return date if date is not None else datetime.now(tz=UTC).replace(microsecond=0)


def report_output(out_dir: str | os.PathLike | None = None) -> FolderOutput:
    """The output of a report in ``out_dir`` (default :func:`default_report_dir`; errors then name
    ``VSU_REPORTS`` or the default folder); :meth:`~vsu.output.FolderOutput.check` it before the work."""
    if out_dir is not None:
        return FolderOutput(out_dir, REPORT_FILES, field="out_dir", owned=(MEASURED_FILE,))
    env = reports_dir_override()
    if env is not None:
        return FolderOutput(env, REPORT_FILES, field="VSU_REPORTS", owned=(MEASURED_FILE,))
    return FolderOutput(default_report_dir(), REPORT_FILES, field="default report folder",
                        owned=(MEASURED_FILE,))


def comparison_output(out_dir: str | os.PathLike) -> FolderOutput:
    """The output of ``vsu compare --out``: :data:`COMPARISON_FILES`; a previous report's other files in
    the folder are replaced too (they would disagree with the new tables)."""
    return FolderOutput(out_dir, COMPARISON_FILES, field="out_dir", owned=(*REPORT_FILES, MEASURED_FILE))


def characterisation_output(design: Design, out_dir: str | os.PathLike,
                            fatigue: bool = False, width: bool = False) -> FolderOutput:
    """The output of ``vsu characterise --out``: :func:`characterisation_files` (and with ``fatigue``
    :func:`fatigue_file`, with ``width`` ``<name>_width.csv``; other files in the folder, another design's
    for instance, are kept)."""
    files = (characterisation_files(design) + ((fatigue_file(design),) if fatigue else ())
             + ((width_file(design),) if width else ()))
    return FolderOutput(out_dir, files, field="out_dir")


def check_out_dir(path: str | os.PathLike) -> Path:
    """``path`` as an output folder, checked before any work (:meth:`vsu.output.FolderOutput.check`): it
    may not exist yet, but it may not be a file and must be writable."""
    FolderOutput(path, (), field="out_dir").check()
    return Path(path)


@dataclass(frozen=True, eq=False, kw_only=True, repr=False)
class ReportResult(Study):
    """A study and where its report was written.

    Attributes
    ----------
    out_dir : Path
    date : datetime
        Shown on the PDF's title page and stored as its creation date.
    files : tuple of Path
        The files written, in :data:`REPORT_FILES` order (empty until written).
    arm : vsu.analysis.arm.summary.ArmSummary or None
        The arm section (:func:`vsu.analysis.arm.summary.report_arm`; None when not computed).
    arm_note : str
        One line on the arm section: the law it used, or why it was not computed.
    """

    out_dir: Path
    date: datetime
    files: tuple[Path, ...] = field(default=())
    #: the drawings, tolerances and measured law (:mod:`vsu.analysis.part_study`; computed by
    #: :func:`write_report` when not given)
    part: object = None
    arm: object = None
    arm_note: str = ""


def build_report(variants: Iterable[Design | str | os.PathLike] | str | os.PathLike | None = None,
                 out_dir: str | os.PathLike | None = None, *,
                 reference: Design | str | os.PathLike | None = None,
                 elements_per_side: int | None = None, dx: str = "exact", rank_by: str = "range",
                 loads_N: Sequence[float] | None = None, progress: Progress | None = None,
                 date: datetime | None = None, min_safety_factor: float | None = None,
                 ccx: bool = False, tension_cycle_N: Sequence[float] | None = None,
                 fatigue_criterion: str = "goodman", corner_offsets: str | None = None,
                 requirement="paper", measured: str | os.PathLike | None = None) -> ReportResult:
    """Run the study (:func:`vsu.analysis.studies.study.run_study`) and write its report to ``out_dir``.

    Parameters
    ----------
    variants : path, Design, or iterable of them, optional
        Variant design files, directories of them, or designs (default ``data/variants``).
    out_dir : path, optional
        Where to write (default :func:`default_report_dir`); created if needed. The report's files in it are
        replaced together (:func:`report_output`); other files are kept.
    reference : Design or path, optional
        The reference design whose fitted law feeds the joint (default ``data/designs/reference.toml``).
    elements_per_side : int, optional
        FE mesh density (default :data:`vsu.design.mesh.DEFAULT_ELEMENTS_PER_SIDE`).
    dx : {"exact", "paper"}
        D_x model of the joint stiffness map (Table 1 is given in both).
    rank_by : str
        Order of the comparison table (a key of :data:`vsu.analysis.studies.metrics.RANKINGS`).
    loads_N : sequence of float, optional
        Loads [N] (default the paper's 100..900 N, step 100).
    progress : callable, optional
        Called with a line of text at each step ("characterising 3/8: ti6al4v ...").
    date : datetime, optional
        Date of the report (default :func:`report_date`).
    min_safety_factor : float, optional
        The safety factor against yield every variant must reach (default 1.0).
    ccx : bool
        Also check the reference against CalculiX when ``ccx`` is on PATH: the beam deck (about 1.5 s) and
        the 2D continuum validation (some 15-25 s); the report says whether it ran.
    tension_cycle_N : (float, float), optional
        The fatigue assessment's wire-tension cycle [N] (default the joint's 100..900 N).
    fatigue_criterion : str
        Its mean-stress criterion (``"goodman"``, ``"gerber"`` or ``"asme-elliptic"``).
    corner_offsets : str, optional
        The beam model's rigid corner offsets for every design (default each design's own: ``"root"``).
    requirement : Requirement, path or None
        What the variants are checked against; the first page recommends the part (default
        ``data/requirements/paper.toml``; None: no recommendation).
    measured : path, optional
        A tensile test of the made reference (a testing machine's CSV, as ``vsu fit-test`` reads it): the
        report adds its measured law and the as-built parameters (some 10-15 s more).

    Returns
    -------
    ReportResult
        With :attr:`ReportResult.files` the paths written.

    Raises
    ------
    InputError
        Bad settings, a variant path that does not exist, an unreadable reference design, an output
        folder that is a file or cannot be written (found before any work). Nothing is written.
    AnalysisError
        The reference design could not be characterised. Nothing is written.
    OutputError
        The report could not be written after all (disk full); the previous report is intact.
    """
    settings = StudySettings(elements_per_side=elements_per_side, dx_model=dx, rank_by=rank_by,
                             min_safety_factor=min_safety_factor, ccx=ccx,
                             tension_cycle_N=None if tension_cycle_N is None else tuple(tension_cycle_N),
                             fatigue_criterion=fatigue_criterion, corner_offsets=corner_offsets,
                             **({} if loads_N is None else {"loads_N": tuple(float(t) for t in loads_N)}))
    output = report_output(out_dir)
    output.check()  # before any work
    if measured is not None:
        check_measured(measured)
    date = report_date() if date is None else date
    out = Path(out_dir) if out_dir is not None else default_report_dir()
    return _build(lambda: run_study(variants, reference, settings, progress, requirement=requirement), out,
                  date, measured, progress, output)


def _build(study_of, out: Path, date: datetime, measured, progress: Progress | None,
           output: FolderOutput) -> ReportResult:
    """The study (``study_of()``), its part and arm section, and the report's files. The PDF is drawn in
    other processes (:func:`vsu.report.plots.drawing_ahead`): one warms matplotlib up while the study is
    computed, then draws the pages that need the study only while this one computes the part and the arm
    section; a second draws the rest while this one writes the tables."""
    from . import plots

    with gc_frozen(), plots.drawing_ahead(date) as ahead:
        study = study_of()
        fields = {f.name: getattr(study, f.name) for f in dataclasses.fields(Study)}
        ahead.start(ReportResult(**fields, out_dir=out, date=date))
        rep = ReportResult(**fields, out_dir=out, date=date, part=part_study(study, measured, progress),
                           **arm_section(study, progress))
        ahead.finish(rep)
        return write_report(rep, progress, output=output, ahead=ahead)


def arm_section(study: Study, progress: Progress | None = None) -> dict:
    """``{"arm": the arm section or None, "arm_note": its line}`` (:func:`vsu.analysis.arm.summary.
    report_arm` with :func:`arm_law`)."""
    if progress:
        progress("the arm's reachable stiffness ...")
    return dict(zip(("arm", "arm_note"), report_arm(*arm_law(study)), strict=True))


def arm_law(study: Study) -> tuple:
    """(law, label) the arm section uses: the recommended design's fitted law, else the reference's."""
    rec = study.recommendation.recommended if study.recommendation is not None else None
    if rec is not None and rec.result is not None:
        return rec.result.law, f"the recommended design's fitted law ({rec.label})"
    why = "no design meets the requirement" if study.recommendation is not None else "no requirement given"
    return study.reference.result.law, f"the reference design's fitted law ({study.reference.label}; {why})"


def _frames(rep: ReportResult) -> dict:
    comp = rep.comparison
    return {
        "characterisation_points.csv": tables.points_table(comp.accepted, comp.law),
        "characterisation_dense.csv": tables.dense_table(comp.accepted),
        "stress_profile.csv": tables.stress_profile_table(comp.accepted),
        "variants.csv": tables.variants_table(comp),
        "comparison.csv": tables.comparison_table(comp, rep.settings.rank_by, rep.variant_range_at_zero),
        "table1.csv": tables.table1_table(rep.table1),
        "joint_stiffness_map.csv": tables.joint_map_table(rep.joint_maps),
        "joint_variants.csv": tables.joint_variants_table(
            rep.variant_joint, {v.label: (v.metrics.min_safety_factor, v.metrics.required_safety_factor)
                                for v in comp.accepted}),
        "arm_module_reach.csv": arm_module_table(rep.arm),
        "arm_tool_stiffness.csv": arm_tool_table(rep.arm),
    }


def write_report(rep: ReportResult, progress: Progress | None = None,
                 output: FolderOutput | None = None, ahead=None) -> ReportResult:
    """Write every file of ``rep`` into a temporary folder beside ``rep.out_dir``, then swap it in (one
    transaction, :class:`vsu.output.FolderOutput`).

    Parameters
    ----------
    rep : ReportResult
    progress : callable, optional
    output : FolderOutput, optional
        The output (default :func:`report_output` of ``rep.out_dir``).
    ahead : vsu.report.plots.Ahead, optional
        The PDF's first pages, started by :func:`vsu.report.plots.drawing_ahead` on ``rep``'s study.

    Returns
    -------
    ReportResult
        ``rep`` with :attr:`ReportResult.files` set.

    Raises
    ------
    OutputError
        The report could not be written; the previous one is intact.
    """
    from . import plots

    out = rep.out_dir
    if rep.part is None:
        rep = dataclasses.replace(rep, part=part_study(rep, None, progress))
    measured = rep.part.measured is not None
    final = dataclasses.replace(rep, files=tuple(out / name for name in REPORT_FILES)
                                + ((out / MEASURED_FILE,) if measured else ()))

    def build(tmp: Path) -> None:
        if progress:
            progress("writing CSV tables ...")
        for name, frame in _frames(rep).items():
            tables.write_csv(frame, tmp / name)
        summary = summary_dict(final, [p.name for p in final.files])
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n",
                                          encoding="utf-8")
        if progress:
            progress(f"writing the PDF ({len(plots.PAGE_TITLES)} pages) ...")
        plots.write_pdf(tmp / "vsu_report.pdf", final, rep.date, ahead)
        if measured:
            from .manufacturing import law_csv_text

            (tmp / MEASURED_FILE).write_text(law_csv_text(rep.part.measured), encoding="utf-8")

    output = report_output(out) if output is None else output
    with output.transaction() as tmp:
        build(tmp)
    log.info("report written to %s", out)
    return final


def write_comparison(comp: Comparison, out_dir: str | os.PathLike, rank_by: str | None = None) -> list[Path]:
    """Write a comparison's CSVs (:data:`COMPARISON_FILES`, same formats as the report's) to ``out_dir``,
    all or nothing (:func:`comparison_output`); return the paths."""
    with comparison_output(out_dir).transaction() as tmp:
        tables.write_csv(tables.comparison_table(comp, rank_by), tmp / "comparison.csv")
        tables.write_csv(tables.points_table(comp.accepted, comp.law), tmp / "characterisation_points.csv")
        tables.write_csv(tables.dense_table(comp.accepted), tmp / "characterisation_dense.csv")
        tables.write_csv(tables.variants_table(comp), tmp / "variants.csv")
    return [Path(out_dir) / n for n in COMPARISON_FILES]


def write_characterisation(res, out_dir: str | os.PathLike, fatigue=None, width=None) -> list[Path]:
    """``vsu characterise --out``: ``<name>_points.csv``, ``<name>_dense.csv`` (units in the headers) and
    the solid ``<name>.stl``, all or nothing (:func:`characterisation_output`); with ``fatigue`` (a
    :class:`~vsu.analysis.strength.fatigue.FatigueAssessment`) also ``<name>_fatigue.csv``, with ``width`` (a
    :class:`~vsu.analysis.flexure.width.WidthCorrection`) ``<name>_width.csv``. Returns the CSVs, then the
    STL."""
    from ..design.solid import export_mesh

    points, dense, stl = characterisation_files(res.design)
    extra = fatigue_file(res.design)
    wfile = width_file(res.design)
    with characterisation_output(res.design, out_dir, fatigue is not None,
                                 width is not None).transaction() as tmp:
        export_mesh(res.design, tmp / stl)  # first: the step that can fail on geometry
        tables.write_csv(tables.characterisation_points_table(res), tmp / points, negative_zero=True)
        tables.write_csv(tables.characterisation_dense_table(res), tmp / dense, negative_zero=True)
        if fatigue is not None:
            tables.write_csv(tables.fatigue_table([(res.design.name, fatigue)]), tmp / extra)
        if width is not None:
            tables.write_csv(tables.width_table(width), tmp / wfile)
    out = Path(out_dir)
    return ([out / points, out / dense] + ([out / extra] if fatigue is not None else [])
            + ([out / wfile] if width is not None else []) + [out / stl])
