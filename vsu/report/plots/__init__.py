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
from dataclasses import dataclass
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
#: draws them in a forked process while this one computes the part and the arm section, then SPLIT.. (by
#: each page's measured cost the two processes finish about together)
SPLIT = 12


def _render(path: Path, rep, date: datetime, numbers, styles) -> None:
    """Pages ``numbers`` into the PDF ``path``."""
    from matplotlib.backends.backend_pdf import PdfPages

    from ... import __version__

    metadata = {"Title": PAGE_TITLES[0], "Author": f"vsu {__version__}",
                "Subject": f"reference design {rep.reference.label}", "Creator": f"vsu {__version__}",
                "CreationDate": date, "ModDate": date}
    with pdf_style(), PdfPages(path, metadata=metadata) as pdf:
        for number in numbers:
            pdf.savefig(draw_page(number, rep, date, styles))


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


def _render_forked(path: Path, rep, date: datetime, numbers, styles) -> int:
    """:func:`_render` in a forked child process; its pid (the child writes a traceback beside ``path``
    and exits 1 if it fails; it dies with the parent)."""
    parent = os.getpid()
    pid = os.fork()
    if pid == 0:  # the child: draw, write, leave without running the parent's exit handlers
        status = 1
        try:
            _die_with_parent(parent)
            _render(path, rep, date, numbers, styles)
            status = 0
        except BaseException:  # noqa: BLE001 - reported to the parent through the file
            path.with_suffix(".error").write_text(traceback.format_exc(), encoding="utf-8")
        finally:
            os._exit(status)
    return pid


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
    """Pages 1..SPLIT-1 drawn ahead (:func:`drawing_ahead`): their PDF, the child drawing it (None: not
    forked, or already reaped) and the variants' styles."""

    path: Path
    styles: dict
    pid: int | None = None


@contextlib.contextmanager
def drawing_ahead(rep, date: datetime) -> Iterator[Ahead]:
    """Start drawing pages 1..SPLIT-1 of ``rep`` (a study: they need nothing else) in a forked process where
    :func:`_parallel` allows; pass what this yields to :func:`write_pdf`. On leaving (an error, an
    interrupt), a child still drawing is killed and reaped, and its working folder removed."""
    import tempfile

    import matplotlib.backends.backend_pdf  # noqa: F401 - imported once, before a fork

    styles = variant_styles(rep.comparison)
    with tempfile.TemporaryDirectory(prefix=".vsu-pdf-") as tmp:
        ahead = Ahead(Path(tmp) / "first.pdf", styles)
        try:
            if _parallel():
                with gc_frozen(), deferred_signals():  # the child's pid is never lost to an interrupt
                    ahead.pid = _render_forked(ahead.path, rep, date, range(1, SPLIT), styles)
            yield ahead
        finally:
            if ahead.pid is not None:
                _stop(ahead.pid)


def write_pdf(path: str | Path, rep, date: datetime, ahead: Ahead | None = None) -> Path:
    """Write the report's PDF to ``path`` (not atomically: the caller writes into a temporary directory).

    Pages 1..SPLIT-1 are drawn ahead (:func:`drawing_ahead`: in a forked process where :func:`_parallel`
    allows, while this one draws the rest), each part into a PDF of its own, then joined
    (:func:`vsu.report.pdfmerge.merge_pdfs`); the bytes are the same either way.

    Parameters
    ----------
    path : str or Path
    rep : vsu.report.ReportResult
        The computed report (files may still be empty).
    date : datetime
        Shown on the title page and stored as the PDF's creation date.
    ahead : Ahead, optional
        Pages 1..SPLIT-1 already started by :func:`drawing_ahead` (default: started here).

    Returns
    -------
    Path
    """
    import tempfile

    if ahead is None:
        with drawing_ahead(rep, date) as ahead:
            return write_pdf(path, rep, date, ahead)
    path = Path(path)
    # the garbage collector leaves the study's objects alone while the figures are drawn (10-20 % of the
    # PDF's time)
    with gc_frozen(), tempfile.TemporaryDirectory(prefix=".vsu-pdf-", dir=path.parent) as tmp:
        second = Path(tmp) / "second.pdf"
        _render(second, rep, date, range(SPLIT, len(PAGE_TITLES) + 1), ahead.styles)
        if ahead.pid is None:
            _render(ahead.path, rep, date, range(1, SPLIT), ahead.styles)
        else:
            status = os.waitpid(ahead.pid, 0)[1]
            ahead.pid = None
            if status != 0:
                error = ahead.path.with_suffix(".error")
                detail = error.read_text(encoding="utf-8") if error.exists() else f"exit status {status}"
                raise RuntimeError(f"drawing pages 1..{SPLIT - 1} of the PDF failed:\n{detail}")
        merge_pdfs([ahead.path, second], path)
    return path
