"""The frontier plot of ``vsu design --out`` (``frontier.pdf``): per material, what more units in series buy
against the requirement. Left, the fatigue safety factor against the number of units, with the required
factor; right, the same factor against the stack's length along the wire, with the envelope's limit. A filled
marker meets every requirement, an open one misses one (the table names which); a material without a cited
fatigue figure is listed as not assessed, never drawn."""

from __future__ import annotations

from itertools import groupby
from pathlib import Path

from .names import axis_label
from .plots.style import A4, legend_right, pdf_style

__all__ = ["FRONTIER_PDF", "frontier_figure", "write_frontier_pdf"]

#: the file name in ``vsu design --out DIR``
FRONTIER_PDF = "frontier.pdf"
_MARKERS = "osD^vp<>h8"


def _draw_material(axes, rs: list[dict], marker: str, colour) -> None:
    """One material's line on both axes: filled markers where it meets the requirement, open where not."""
    for ax, xkey in zip(axes, ("units_in_series", "stack_length_mm"), strict=True):
        x = [r[xkey] for r in rs]
        y = [r["fatigue_safety_factor"] for r in rs]
        ax.plot(x, y, "-", color=colour, lw=1.0, label=rs[0]["material"] if ax is axes[1] else None)
        for r, xi, yi in zip(rs, x, y, strict=True):
            face = colour if r["meets_requirement"] else "white"
            ax.plot([xi], [yi], marker, color=colour, mfc=face, ms=5.5, zorder=3)


def frontier_figure(rows: list[dict], required_fatigue: float, along_wire_mm: float, requirement: str):
    """The frontier as a matplotlib ``Figure``.

    ``rows`` are :func:`vsu.analysis.studies.design_study.frontier`'s; ``required_fatigue`` the requirement's
    fatigue safety factor, ``along_wire_mm`` its envelope along the wire."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(A4[1], A4[0]))  # landscape A4
    axes = fig.subplots(1, 2)
    fig.subplots_adjust(left=0.07, right=0.83, top=0.86, bottom=0.2, wspace=0.22)
    # rows come sorted by material and units in series (design_study.frontier)
    assessed = {m: [r for r in rs if r["fatigue_safety_factor"] is not None]
                for m, rs in groupby(rows, key=lambda r: r["material"])}
    for i, rs in enumerate(assessed.values()):
        if rs:
            _draw_material(axes, rs, _MARKERS[i % len(_MARKERS)], f"C{i % 10}")
    for ax in axes:
        ax.axhline(required_fatigue, color="0.3", ls="--", lw=1.0)
        ax.set_ylabel(axis_label("fatigue_safety_factor"))
    axes[0].set_xlabel("units in series n [-]")
    axes[0].set_xticks(sorted({r["units_in_series"] for r in rows}))
    axes[1].set_xlabel("stack length along the wire [mm]")
    axes[1].axvline(along_wire_mm, color="0.3", ls=":", lw=1.0)
    axes[1].annotate(f"envelope {along_wire_mm:g} mm", (along_wire_mm, 1.0),
                     xycoords=("data", "axes fraction"), xytext=(-3, -10), textcoords="offset points",
                     ha="right", fontsize=7)
    axes[0].annotate(f"required n_f = {required_fatigue:g}", (0.02, required_fatigue),
                     xycoords=("axes fraction", "data"), xytext=(0, 3), textcoords="offset points",
                     fontsize=7)
    legend_right(axes[1])
    fig.suptitle(f"vsu design: the frontier of requirement {requirement!r} (best design found per material "
                 "and number of units)", fontsize=9.5)
    missing = sorted(m for m, rs in assessed.items() if not rs)
    notes = ["filled marker: meets every requirement; open: misses at least one (summary.json and "
             "frontier.csv name the binding one)"]
    if missing:
        notes.append("fatigue not assessed (no cited figure for the required cycles), not drawn: "
                     + ", ".join(missing))
    fig.text(0.07, 0.08, "\n".join(notes), fontsize=7, va="top")
    return fig


def write_frontier_pdf(path: str | Path, rows: list[dict], required_fatigue: float, along_wire_mm: float,
                       requirement: str) -> Path:
    """Write :func:`frontier_figure` to ``path`` as a one-page PDF."""
    path = Path(path)
    with pdf_style():
        fig = frontier_figure(rows, required_fatigue, along_wire_mm, requirement)
        fig.savefig(path, format="pdf", metadata={"Creator": "vsu design", "Title": "vsu design: frontier"})
    return path
