"""The report's PDF: one matplotlib figure per page, written with ``PdfPages``.

matplotlib is imported inside the functions, and only its object-oriented API is used (``Figure`` plus the
PDF backend's ``PdfPages``): no pyplot, no global backend switch, so importing :mod:`vsu` stays cheap and a
user's interactive session is left alone. Text is set in the PDF's standard fonts (nothing to embed: fast
to write, searchable and extractable). Lengths are drawn in mm, stresses in MPa, stiffnesses in kN/m or
N m/rad. The pages: :mod:`.laws`, :mod:`.shapes`, :mod:`.comparison`, :mod:`.joint`, :mod:`.fatigue`; what
they share: :mod:`.style`; :func:`vsu.report.plots.check.text_overlaps` finds labels that overlap on a page.
"""

from __future__ import annotations

import contextlib
import os
import sys
import traceback
from collections.abc import Iterator
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

from ...interrupts import DEFERRED_SIGNALS, deferred_signals
from .. import page_text
from ..decision import TITLE as DECISION_TITLE
from ..decision import decision_page_lines
from ..gcfreeze import gc_frozen
from ..pdfmerge import merge_pdfs
from .arm import arm_page
from .comparison import comparison_page, geometry_page, table_page
from .fatigue import fatigue_page
from .joint import joint_page, table1_page
from .laws import elongation_page, fit_page, stiffness_page
from .part import drawing_page, measured_page, tolerance_page
from .shapes import reference_shapes_page, stress_page, variant_shapes_page
from .style import fewer_ticks, new_page, pdf_style, text_block, variant_styles

__all__ = ["PAGE_TITLES", "write_pdf", "drawing_ahead", "Ahead", "draw_page", "page_number"]

#: page titles, in order (the tests look for them)
PAGE_TITLES = (
    DECISION_TITLE,
    "vsu report: flexure variants, the VSU law and the joint",
    "Stiffness law k_v(t_v) of every variant against eq. (1)",
    "Reference design: residuals of the fitted law and of eq. (1)",
    "Elongation and peak stress under load",
    "Deformed shapes of the reference design (to scale)",
    "Deformed shapes of the variants at t_max",
    "Stress along the load path",
    "Comparison of the variants",
    "Comparison table",
    "Fatigue and stress concentration",
    "Geometry and material of each variant",
    "Validation: the reference against a CalculiX continuum model",
    "Joint: Table 1 reproduced, and the paper's errata",
    "Joint: achievable stiffness over pose",
    "Part drawing: the reference design",
    "Part drawing: the recommended design",
    "Tolerances for eq. (1): allocation and the yield of each process",
    "Measured law: a tensile test against the model and eq. (1)",
    "Arm: reachable stiffness of the modules and the tool point",
)


def _title_page(fig, rep, styles, date) -> None:
    text_block(fig, page_text.title_page_lines(rep, date), top=0.95, size=7.4)


_PAGES = (
    lambda fig, rep, styles, date: text_block(fig, decision_page_lines(rep), top=0.93, size=7.2),
    _title_page,
    lambda fig, rep, styles, date: stiffness_page(fig, rep, styles),
    lambda fig, rep, styles, date: fit_page(fig, rep),
    lambda fig, rep, styles, date: elongation_page(fig, rep, styles),
    lambda fig, rep, styles, date: reference_shapes_page(fig, rep),
    lambda fig, rep, styles, date: variant_shapes_page(fig, rep, styles),
    lambda fig, rep, styles, date: stress_page(fig, rep, styles),
    lambda fig, rep, styles, date: comparison_page(fig, rep, styles),
    lambda fig, rep, styles, date: table_page(fig, rep),
    lambda fig, rep, styles, date: fatigue_page(fig, rep, styles),
    lambda fig, rep, styles, date: geometry_page(fig, rep),
    lambda fig, rep, styles, date: text_block(fig, page_text.validation_page_lines(rep), top=0.93, size=7.0),
    lambda fig, rep, styles, date: table1_page(fig, rep),
    lambda fig, rep, styles, date: joint_page(fig, rep, styles),
    lambda fig, rep, styles, date: drawing_page(fig, rep, "reference"),
    lambda fig, rep, styles, date: drawing_page(fig, rep, "recommended"),
    lambda fig, rep, styles, date: tolerance_page(fig, rep),
    lambda fig, rep, styles, date: measured_page(fig, rep, styles),
    lambda fig, rep, styles, date: arm_page(fig, getattr(rep, "arm", None)),
)


def page_number(title: str) -> int:
    """The 1-based number of the page titled ``title``."""
    return PAGE_TITLES.index(title) + 1


def _footer(date: datetime) -> str:
    from ... import __version__

    return f"vsu {__version__} report, {date:%Y-%m-%d}"


def draw_page(number: int, rep, date: datetime, styles=None):
    """Page ``number`` (1-based) of the report as a matplotlib ``Figure``, drawn but not saved (call inside
    :func:`vsu.report.plots.style.pdf_style` to see it as the PDF sets it)."""
    styles = variant_styles(rep.comparison) if styles is None else styles
    fig = new_page(PAGE_TITLES[number - 1], number, len(PAGE_TITLES), _footer(date))
    _PAGES[number - 1](fig, rep, styles, date)
    fewer_ticks(fig)
    return fig


#: pages 1..SPLIT-1 need the study only (so do 12-15; 16-20 need the part, the arm): :func:`drawing_ahead`
#: draws them in a forked process while this one computes the part and the arm section, and SPLIT.. in a
#: third once those are done (by each page's measured cost the two drawing processes finish about together)
SPLIT = 12


def _pdf_pages():
    """matplotlib's ``PdfPages``; its backend imported with fontTools' subsetter loaded only if used (the
    standard fonts are never subset, and importing it is a fifth of the backend's import)."""
    import importlib.util

    name = "fontTools.subset"
    if name not in sys.modules and (spec := importlib.util.find_spec(name)) is not None and spec.loader:
        spec.loader = importlib.util.LazyLoader(spec.loader)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
        sys.modules["fontTools"].subset = module
    from matplotlib.backends.backend_pdf import PdfPages

    return PdfPages


def _render(path: Path, rep, date: datetime, numbers, styles) -> None:
    """Pages ``numbers`` into the PDF ``path``."""
    from ... import __version__

    metadata = {"Title": PAGE_TITLES[0], "Author": f"vsu {__version__}",
                "Subject": f"reference design {rep.reference.label}", "Creator": f"vsu {__version__}",
                "CreationDate": date, "ModDate": date}
    with pdf_style(), _pdf_pages()(path, metadata=metadata) as pdf:
        for number in numbers:
            pdf.savefig(draw_page(number, rep, date, styles))


#: (family, weight, sizes [pt]) of the fixed font sizes the pages set besides matplotlib's defaults: the
#: font manager looks a font up anew for each size (a few ms each), so :func:`_warm_up` does it ahead
_WARM_FONTS = (("sans-serif", "normal", (6.0, 6.2, 6.5, 6.6, 6.8, 8.0, 9.0)),
               ("sans-serif", "bold", (6.6, 6.8, 9.0, 10.0)), ("monospace", "normal", (7.0, 7.4, 8.0)))


def _warm_up() -> None:
    """matplotlib imported and its font and layout caches filled (the standard fonts' metrics, the first
    axes, the sizes of :data:`_WARM_FONTS`), by drawing a throw-away page into memory: what the first
    pages drawn would pay."""
    import io

    from matplotlib.lines import Line2D

    with pdf_style(), _pdf_pages()(io.BytesIO()) as pdf:
        fig = new_page(PAGE_TITLES[0], 1, len(PAGE_TITLES), "warm-up")
        text_block(fig, ["warm-up 0.1 (yields)"], size=7.2)
        text_block(fig, ["warm-up 0.1"], family="sans-serif", top=0.5)
        for family, weight, sizes in _WARM_FONTS:
            for size in sizes:
                fig.text(0.5, 0.5, "warm-up", family=family, fontweight=weight, fontsize=size)
        ax = fig.add_subplot(2, 1, 2)
        ax.plot([0.0, 1.0], [0.0, 1.0], marker="o")
        ax.set_xlabel("t_v [N]")
        ax.set_title("k_v [kN/m]")
        ax.legend(handles=[Line2D([], [], marker="s", label="eq. (1)")], loc="upper left",
                  bbox_to_anchor=(1.02, 1.0))
        fewer_ticks(fig)
        pdf.savefig(fig)


def _parallel() -> bool:
    """Whether the second half of the pages may be drawn in a forked process (Linux, two cores or more,
    and ``VSU_PDF_PROCESSES`` not set to 1)."""
    return (sys.platform.startswith("linux") and hasattr(os, "fork") and (os.cpu_count() or 1) > 1
            and os.environ.get("VSU_PDF_PROCESSES", "") != "1")


def _die_with_parent(parent: int) -> None:
    """In a forked child: be killed when the parent dies (Linux ``prctl(PR_SET_PDEATHSIG, SIGKILL)``), so
    that a parent killed outright leaves no child drawing into (and holding the lock of) its temporary
    output folder (:mod:`vsu.output`)."""
    import ctypes
    import signal

    # forked with the parent's interrupts held back (write_pdf): the child takes them again
    signal.pthread_sigmask(signal.SIG_UNBLOCK, DEFERRED_SIGNALS)
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL), 0, 0, 0)  # 1: PR_SET_PDEATHSIG
    except (AttributeError, OSError):  # pragma: no cover - not Linux (fork is used on Linux only)
        pass
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def _draw_when_told(path: Path, date: datetime, numbers, told: int) -> int:
    """In a drawing child: wait for the word on the pipe ``told``, then draw pages ``numbers`` of the report
    pickled beside ``path`` into ``path``; 0, or 1 if the pipe was closed with nothing said."""
    import pickle

    if not os.read(told, 1):
        return 1
    rep = pickle.loads(path.with_suffix(".pickle").read_bytes())
    with gc_frozen():
        _render(path, rep, date, numbers, variant_styles(rep.comparison))
    return 0


def _forked(parent: int, path: Path, work) -> int:
    """``work()`` (returning an exit status) in a forked child that dies with ``parent``; its pid. The
    child writes a traceback beside ``path`` and exits 1 if the work fails."""
    pid = os.fork()
    if pid == 0:  # the child: leave without running the parent's exit handlers
        status = 1
        try:
            _die_with_parent(parent)
            status = work()
        except BaseException:  # noqa: BLE001 - reported to the parent through the file
            path.with_suffix(".error").write_text(traceback.format_exc(), encoding="utf-8")
        finally:
            os._exit(status)
    return pid


def _render_forked(first: Path, second: Path, date: datetime, told: tuple[int, int]) -> int:
    """Pages 1..SPLIT-1 into ``first`` and SPLIT.. into ``second``, each of the report pickled beside it
    and announced on its pipe of ``told``, in two forked processes: a child (its pid returned) warms
    matplotlib up (:func:`_warm_up`) while the parent computes, forks the second (which dies with it),
    draws its pages, and exits 0 once both parts are written."""

    def first_part() -> int:
        with contextlib.suppress(Exception):  # a cache left cold costs time, never the report
            _warm_up()
        rest = _forked(os.getpid(), second, lambda: _draw_when_told(second, date, range(SPLIT, len(
            PAGE_TITLES) + 1), told[1]))
        status = _draw_when_told(first, date, range(1, SPLIT), told[0])
        return status or int(os.waitpid(rest, 0)[1] != 0)

    return _forked(os.getpid(), first, first_part)


def _stop(pid: int) -> None:
    """Kill the forked child ``pid`` and wait for it to end (signals held back meanwhile), so that nothing
    writes into the temporary folder once the parent removes it."""
    import signal

    with deferred_signals():
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
        with contextlib.suppress(ChildProcessError):
            os.waitpid(pid, 0)


@dataclass
class Ahead:
    """The PDF's pages drawn in other processes (:func:`drawing_ahead`): pages 1..SPLIT-1 into
    :attr:`path`, SPLIT.. beside it (``second.pdf``), by the child :attr:`pid` (None: not forked, failed to
    start, or already reaped) once told on :attr:`told` (:meth:`start`, :meth:`finish`), and the variants'
    styles (set by :meth:`start`)."""

    path: Path
    styles: dict | None = None
    pid: int | None = None
    told: list = field(default_factory=list)
    finished: bool = False

    @property
    def second(self) -> Path:
        return self.path.with_name("second.pdf")

    def _tell(self, which: int, rep, path: Path) -> None:
        """Pickle ``rep`` beside ``path`` and tell the child's pipe ``which``; a report that cannot be
        pickled stops the child, and :func:`write_pdf` draws every page here (the same bytes)."""
        import pickle

        if self.pid is None:
            return
        try:
            path.with_suffix(".pickle").write_bytes(pickle.dumps(rep, protocol=pickle.HIGHEST_PROTOCOL))
        except Exception:  # noqa: BLE001 - an object the study holds pickle cannot take: draw it all here
            self.close()
            return
        os.write(self.told[which], b"1")

    def start(self, rep) -> None:
        """Hand the study ``rep`` to the child for pages 1..SPLIT-1 (they need nothing else)."""
        self.styles = variant_styles(rep.comparison)
        self._tell(0, rep, self.path)

    def finish(self, rep) -> None:
        """Hand the whole report ``rep`` (its part and arm section computed) to the process drawing SPLIT.."""
        if self.styles is None:
            self.start(rep)
        if not self.finished:
            self.finished = True
            self._tell(1, rep, self.second)

    def close(self) -> None:
        """Stop the drawing processes (the second dies with the first) and close the pipes."""
        if self.pid is not None:
            _stop(self.pid)
            self.pid = None
        while self.told:
            os.close(self.told.pop())


@contextlib.contextmanager
def drawing_ahead(date: datetime) -> Iterator[Ahead]:
    """Start a forked process (where :func:`_parallel` allows) that warms matplotlib up while the study is
    computed, then draws the pages of what :meth:`Ahead.start` and :meth:`Ahead.finish` give it; pass what
    this yields to :func:`write_pdf`. On leaving (an error, an interrupt), the drawing processes are killed
    and reaped, and their working folder removed."""
    import tempfile

    with tempfile.TemporaryDirectory(prefix=".vsu-pdf-") as tmp:
        ahead = Ahead(Path(tmp) / "first.pdf")
        try:
            if _parallel():
                with gc_frozen(), deferred_signals():  # the child's pid is never lost to an interrupt
                    pipes = [os.pipe(), os.pipe()]
                    ahead.told = [w for _, w in pipes]
                    try:
                        ahead.pid = _render_forked(ahead.path, ahead.second, date, tuple(r for r, _ in pipes))
                    finally:
                        for r, _ in pipes:
                            os.close(r)
            yield ahead
        finally:
            ahead.close()


def write_pdf(path: str | Path, rep, date: datetime, ahead: Ahead | None = None) -> Path:
    """Write the report's PDF to ``path`` (not atomically: the caller writes into a temporary directory).

    The pages are drawn in two parts, 1..SPLIT-1 and SPLIT.. (:func:`drawing_ahead`: in forked processes
    where :func:`_parallel` allows, else here), each into a PDF of its own, then joined
    (:func:`vsu.report.pdfmerge.merge_pdfs`); the bytes are the same either way.

    Parameters
    ----------
    path : str or Path
    rep : vsu.report.ReportResult
        The computed report (files may still be empty).
    date : datetime
        Shown on the title page and stored as the PDF's creation date.
    ahead : Ahead, optional
        The drawing processes started by :func:`drawing_ahead` (default: started here).

    Returns
    -------
    Path
    """
    if ahead is None:
        with drawing_ahead(date) as ahead:
            return write_pdf(path, rep, date, ahead)
    ahead.finish(rep)
    if ahead.pid is None:
        # the garbage collector leaves the study's objects alone while the figures are drawn (10-20 % of
        # the PDF's time)
        with gc_frozen():
            _render(ahead.second, rep, date, range(SPLIT, len(PAGE_TITLES) + 1), ahead.styles)
            _render(ahead.path, rep, date, range(1, SPLIT), ahead.styles)
    else:
        status = os.waitpid(ahead.pid, 0)[1]
        ahead.pid = None
        if status != 0:
            errors = [p.with_suffix(".error") for p in (ahead.path, ahead.second)]
            detail = "\n".join(e.read_text(encoding="utf-8") for e in errors if e.exists())
            raise RuntimeError(f"drawing the PDF's pages failed:\n{detail or f'exit status {status}'}")
    return merge_pdfs([ahead.path, ahead.second], Path(path))
