"""The report's PDF as the mechanical team reads it: no two labels on top of each other, nothing off the
page, a variant below the required safety factor marked by more than colour, one look per variant on every
page, a legend on every panel, the charts in rank order; and the PDF rendered to images (poppler's
pdftoppm and pdftotext, from Debian's poppler-utils, which .ci/run installs).
"""

from __future__ import annotations

import re
import shutil
import subprocess

import matplotlib.colors as mcolors
import numpy as np
import pytest

from vsu.design import dump_design_toml, load_design
from vsu.paths import data_path
from vsu.report import build_report
from vsu.report.plots import PAGE_TITLES, draw_page, page_number
from vsu.report.plots.check import MARGIN_X_PT, MARGIN_Y_PT, text_outside, text_overlaps
from vsu.report.plots.style import FAIL_HATCH, pdf_style, variant_styles

N = 8
COMPARISON = page_number("Comparison of the variants")
PLOT_PAGES = [page_number(t) for t in PAGE_TITLES if t not in (
    PAGE_TITLES[0], PAGE_TITLES[1], "Comparison table", "Geometry and material of each variant",
    "Joint: Table 1 reproduced, and the paper's errata",
    "Validation: the reference against a CalculiX continuum model",
    "Part drawing: the reference design", "Part drawing: the recommended design")]  # text pages and drawings
POPPLER = shutil.which("pdftoppm") and shutil.which("pdftotext")
needs_poppler = pytest.mark.skipif(not POPPLER,
                                   reason="pdftoppm/pdftotext (Debian poppler-utils) not installed")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The built-in variants (two of them yield) plus one with a long name, at a small mesh."""
    d = tmp_path_factory.mktemp("variants")
    for p in sorted(data_path("sensitivity").glob("*.toml")):
        (d / p.name).write_bytes(p.read_bytes())
    long = load_design("reference").with_changes(name="a_rather_long_variant_name_x2", thickness_mm=0.36)
    (d / "long.toml").write_text(dump_design_toml(long))
    out = tmp_path_factory.mktemp("report")
    rep = build_report([d], out, elements_per_side=N)
    return rep, out


def _figure(rep, number):
    return draw_page(number, rep, rep.date)


def test_no_label_overlaps_another_or_leaves_the_page(report):
    rep, _ = report
    with pdf_style():
        for number in range(1, len(PAGE_TITLES) + 1):
            fig = _figure(rep, number)
            assert text_overlaps(fig) == [], (number, PAGE_TITLES[number - 1])
            assert text_outside(fig, MARGIN_X_PT, MARGIN_Y_PT) == [], (number, PAGE_TITLES[number - 1])


def test_the_check_sees_overlapping_labels():
    """The check itself: two labels on top of each other, one off the page, a tick label out of view."""
    from matplotlib.figure import Figure

    with pdf_style():
        fig = Figure(figsize=(4, 3))
        ax = fig.add_subplot()
        ax.set_xlim(0, 1)
        ax.text(0.5, 0.5, "range 18.3", transform=ax.transAxes)
        ax.text(0.52, 0.51, "thin_sides", transform=ax.transAxes)
        fig.text(0.98, 0.5, "beyond the edge")
        assert ("range 18.3", "thin_sides") in text_overlaps(fig)
        assert "beyond the edge" in text_outside(fig)


def test_yielding_variants_carry_a_mark_that_is_not_colour(report):
    rep, _ = report
    comp = rep.comparison
    failing = {v.label for v in comp.failing}
    assert failing >= {"al7075_t6", "pa12_prototype"}
    with pdf_style():
        fig = _figure(rep, COMPARISON)
        bar_axes = [ax for ax in fig.axes if ax.patches]
        assert len(bar_axes) == 3
        names = [t.get_text() for t in bar_axes[0].get_yticklabels()]
        ranked = [v for v in comp.ranked() if v.ok]
        assert [n.split(" (")[0] for n in names] == [v.label for v in ranked]  # rank order, best on top
        for ax in bar_axes:
            for bar, v in zip(ax.patches, ranked, strict=True):
                assert (bar.get_hatch() == FAIL_HATCH) == (v.label in failing), (v.label, ax.get_title())
        for name, v in zip(names, ranked, strict=True):
            assert name.endswith("(yields)") == (v.label in failing), name
        legend_texts = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
        assert any("hatched: below the required safety factor" in t for t in legend_texts)
        scatter = fig.axes[0]
        circled = [ln for ln in scatter.get_lines()
                   if ln.get_marker() == "o" and ln.get_markerfacecolor() == "none"]
        assert len(circled) == len(failing)


def test_one_colour_and_marker_per_variant_on_every_page(report):
    rep, _ = report
    styles = variant_styles(rep.comparison)
    looks = {(st.color, st.marker, str(st.ls)) for st in styles.values()}
    assert len(looks) == len(styles)
    assert styles[rep.comparison.reference].color == "black"
    with pdf_style():
        for number in PLOT_PAGES:
            fig = _figure(rep, number)
            for ax in fig.axes:
                leg = ax.get_legend()
                if leg is None:
                    continue
                for handle, text in zip(leg.legend_handles, leg.get_texts(), strict=True):
                    label = text.get_text().split(" (")[0]
                    if label in styles and hasattr(handle, "get_color"):
                        assert mcolors.same_color(handle.get_color(), styles[label].color), (number, label)


def test_a_legend_on_every_panel_and_the_reference_on_top(report):
    rep, _ = report
    with pdf_style():
        for number in PLOT_PAGES:
            fig = _figure(rep, number)
            for ax in fig.axes:
                assert ax.get_legend() is not None or fig.legends, (number, ax.get_title())
        fig = _figure(rep, page_number("Stiffness law k_v(t_v) of every variant against eq. (1)"))
        lines = [ln for ln in fig.axes[0].get_lines() if ln.get_linestyle() == "-"]
        top = max(lines, key=lambda ln: ln.get_zorder())
        assert mcolors.same_color(top.get_color(), "black")


@needs_poppler
def test_pdf_renders_and_its_comparison_page_reads_right(report, tmp_path):
    rep, out = report
    pdf = out / "vsu_report.pdf"
    page = ["-f", str(COMPARISON), "-l", str(COMPARISON)]
    subprocess.run(["pdftoppm", "-r", "30", "-gray", *page, str(pdf), str(tmp_path / "page")], check=True)
    image = next(tmp_path.glob("page*.pgm")).read_bytes()
    assert image.startswith(b"P5")
    header, pixels = image.split(b"\n255\n", 1)
    dark = sum(1 for px in pixels if px < 128)
    assert 0.01 < dark / len(pixels) < 0.6  # drawn, not blank, not black
    html = subprocess.run(["pdftotext", *page, "-bbox", str(pdf), "-"], check=True, capture_output=True,
                          text=True).stdout
    words = [(w, float(a), float(b), float(c), float(d)) for a, b, c, d, w in re.findall(
        r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" yMax="([\d.]+)">([^<]*)</word>', html)]
    assert sum(w == "(yields)" for w, *_ in words) >= 2 * len(rep.comparison.failing)  # scatter, bars
    clashes = []
    for i, (wa, x0, y0, x1, y1) in enumerate(words):
        for wb, u0, v0, u1, v1 in words[i + 1:]:
            if min(x1, u1) - max(x0, u0) > 1.0 and min(y1, v1) - max(y0, v0) > 1.0:
                clashes.append((wa, wb))
    assert clashes == []


def test_the_halves_drawn_in_two_processes_join_into_the_same_pdf(report, tmp_path, monkeypatch):
    """Pages 1-11 and 12-20 are drawn apart (in a forked process where possible) and joined: the file is the
    same whether or not a second process drew, and every page is there, in order."""
    import pypdf

    from vsu.report.plots import write_pdf

    rep, out = report
    monkeypatch.setenv("VSU_PDF_PROCESSES", "1")
    write_pdf(tmp_path / "one.pdf", rep, rep.date)
    assert (tmp_path / "one.pdf").read_bytes() == (out / "vsu_report.pdf").read_bytes()
    pages = pypdf.PdfReader(tmp_path / "one.pdf", strict=True).pages
    assert [t in p.extract_text() for p, t in zip(pages, PAGE_TITLES, strict=True)] == [True] * len(pages)


def _alive(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie (an orphan's zombie waits for init to reap it)."""
    from pathlib import Path

    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    return "\nState:\tZ" not in status


def test_an_interrupted_pdf_stops_its_drawing_processes_at_once(tmp_path, monkeypatch):
    """Ctrl-C (or SIGTERM) while the drawing processes draw: write_pdf does not wait for them to finish (nor
    leave them drawing): the first is killed and reaped before the interrupt goes on, the second (its own
    child) dies with it, and the PDF's working folder is gone."""
    import os
    import signal
    import threading
    import time
    import types

    from vsu.report import plots

    if not plots._parallel():
        pytest.skip("the pages are drawn in forked processes on Linux with two cores or more only")
    parent = os.getpid()
    (tmp_path / "pids").mkdir()
    children = []

    def render(path, rep, date, numbers, styles):
        if os.getpid() != parent:  # a drawing process: a part that would take an hour
            (tmp_path / "pids" / str(os.getpid())).touch()
            time.sleep(3600)
        raise AssertionError("the parent drew pages")

    def forked(*args):
        children.append(real_forked(*args))
        return children[-1]

    def waited_for_the_children(signum, frame):
        raise AssertionError("write_pdf waited for the drawing processes after an interrupt")

    def interrupt_once_both_draw():
        for _ in range(600):
            if len(list((tmp_path / "pids").iterdir())) == 2:
                break
            time.sleep(0.05)
        os.kill(parent, signal.SIGINT)

    real_forked = plots._render_forked
    monkeypatch.setattr(plots, "_render", render)
    monkeypatch.setattr(plots, "_render_forked", forked)
    monkeypatch.setattr(plots, "variant_styles", lambda comparison: None)
    out = tmp_path / "out"
    out.mkdir()
    previous = signal.signal(signal.SIGALRM, waited_for_the_children)
    previous_int = signal.signal(signal.SIGINT, signal.default_int_handler)  # a background job ignores it
    signal.alarm(60)
    try:
        threading.Thread(target=interrupt_once_both_draw, daemon=True).start()
        with pytest.raises(KeyboardInterrupt):
            plots.write_pdf(out / "r.pdf", types.SimpleNamespace(comparison=None), None)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
        signal.signal(signal.SIGINT, previous_int)
    assert len(children) == 1
    with pytest.raises(ChildProcessError):  # killed and already reaped: no such child any more
        os.waitpid(children[0], os.WNOHANG)
    pids = [int(p.name) for p in (tmp_path / "pids").iterdir()]
    assert len(pids) == 2 and children[0] in pids
    deadline = time.monotonic() + 10.0
    while any(_alive(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert [pid for pid in pids if _alive(pid)] == []
    assert list(out.iterdir()) == []


def test_pages_say_what_the_team_needs(report):
    """The fit page shows residuals, the comparison table has units and geometry, the drafter's page every
    dimension and material, the deformed shapes how each side bends (an S: out near A, in near B)."""
    import pypdf

    from vsu.report.plots.shapes import side_deflection_mm

    rep, out = report
    text = [p.extract_text() for p in pypdf.PdfReader(out / "vsu_report.pdf").pages]
    assert "residual" in text[page_number("Reference design: residuals of the fitted law and of eq. (1)") - 1]
    table = text[page_number("Comparison table") - 1]
    for needle in ("[kN/m]", "[MPa]", "[mm]", "[deg]", "alpha", "h mid", "h corner", "taper f", "yields"):
        assert needle in table, needle
    drafter = text[page_number("Geometry and material of each variant") - 1]
    for needle in ("taper f L", "[GPa]", "density", "Material sources", "CalculiX check not run"):
        assert needle in drafter, needle
    r = rep.reference.result
    s, w = side_deflection_mm(r, int(np.argmax(r.force_N)))
    assert w[len(w) // 4] > 0.1 and w[3 * len(w) // 4] < -0.1  # bends, and not like a straight chord


def test_tables_are_aligned():
    from vsu.report.formatting import table_lines

    lines = table_lines([("case", "", "<"), ("t1", "[N]", ">"), ("t2", "[N]", ">")],
                        [["1-a", "194.77", "150.58"], ["2-b", "110.47", "1400.00"]],
                        groups=[("", 1), ("Table 1", 2)])
    ends = {ln.rstrip().rfind(c) for ln in lines[1:] for c in (ln.rstrip()[-1],)}
    assert len({len(ln) for ln in lines[1:]}) == 1 and len(ends) == 1  # right-aligned to one edge
    assert "- Table 1 -" in lines[0] and "  " in lines[1]  # a named group; columns never touch
