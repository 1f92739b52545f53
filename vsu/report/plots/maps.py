"""Pages of ``vsu joint map --out`` and ``vsu arm map --out``: a module's reachable-range map and its
stiffness ellipsoids at poses; the tool point's stiffness over a slice of the workspace and its stiffness
ellipses drawn at the tool positions.

A stiffness ellipsoid is {K_s d : |d| = 1}: its semi-axes are K_s's eigenvalues along its eigenvectors
(what a unit rotation, or a unit displacement, in each direction meets)."""

from __future__ import annotations

import numpy as np

from .style import AXES_LEFT, AXES_RIGHT, legend_right, log_axis, text_block

__all__ = ["joint_range_page", "joint_ellipsoid_page", "arm_eigen_page", "arm_ellipse_page"]

_AXES = ("x", "y", "z")
_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b")


def _finite(rows, key, j):
    return np.array([r[key][j] if key in r else np.nan for r in rows], dtype=float)


def joint_range_page(fig, title: str, rows, about: str, dof: int) -> None:
    """The reachable range of each diagonal entry of sym K (bands) and of each eigenvalue over the poses."""
    ax1, ax2 = fig.subplots(2, 1, gridspec_kw={"hspace": 0.35})
    fig.subplots_adjust(top=0.93, bottom=0.08, left=AXES_LEFT, right=AXES_RIGHT)
    ang = np.array([r["angle_deg"] for r in rows], dtype=float)
    for j in range(dof):
        lo, hi = _finite(rows, "diagonal_min_Nm_per_rad", j), _finite(rows, "diagonal_max_Nm_per_rad", j)
        name = f"K_{_AXES[j]}{_AXES[j]}" if dof == 3 else "K"
        ax1.fill_between(ang, lo, hi, color=_COLOURS[j], alpha=0.25, lw=0, label=f"{name} reachable")
        ax1.plot(ang, lo, color=_COLOURS[j], lw=1.0)
        ax1.plot(ang, hi, color=_COLOURS[j], lw=1.0)
        lo, hi = _finite(rows, "eigenvalue_min_Nm_per_rad", j), _finite(rows, "eigenvalue_max_Nm_per_rad", j)
        ax2.fill_between(ang, lo, hi, color=_COLOURS[j], alpha=0.25, lw=0, label=f"eigenvalue {j + 1}")
        ax2.plot(ang, lo, color=_COLOURS[j], lw=1.0)
        ax2.plot(ang, hi, color=_COLOURS[j], lw=1.0)
    for ax, what in ((ax1, "diagonal of sym K"), (ax2, "eigenvalues of sym K (ascending)")):
        log_axis(ax)
        ax.set_xlabel(f"rotation about {about} [deg] (blank: no tensions within the limits balance)")
        ax.set_ylabel(f"{what} [N m/rad] (log)")
        ax.grid(True, lw=0.3, color="0.85")
        legend_right(ax)
    ax1.set_title(title, fontsize=8)


def _ellipsoid(ax, k: np.ndarray, scale: float, colour) -> None:
    """The wireframe of {k d : |d| = 1} / scale on a 3D axes."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 25), np.linspace(0, np.pi, 13))
    sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], -1)
    pts = sphere @ k.T / scale
    ax.plot_wireframe(pts[..., 0], pts[..., 1], pts[..., 2], color=colour, lw=0.4, rstride=1, cstride=1)


def joint_ellipsoid_page(fig, title: str, poses) -> None:
    """Up to six stiffness ellipsoids of sym K (the max-min tensions), one panel a pose, same scale.

    ``poses``: (label, K_s (3, 3) [N m/rad]) pairs."""
    poses = list(poses)[:6]
    if not poses:
        text_block(fig, ["No pose of the map is reachable: no ellipsoid to draw."], top=0.9)
        return
    scale = max(float(np.max(np.linalg.eigvalsh(k))) for _, k in poses)
    for i, (label, k) in enumerate(poses):
        ax = fig.add_subplot(3, 2, i + 1, projection="3d")
        _ellipsoid(ax, np.asarray(k), scale, _COLOURS[i % len(_COLOURS)])
        for setter in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
            setter(-1.0, 1.0)
        ax.set_xticks([-1, 0, 1])
        ax.set_yticks([-1, 0, 1])
        ax.set_zticks([-1, 0, 1])
        ax.tick_params(labelsize=5, pad=0)
        ax.set_xlabel("x", fontsize=6, labelpad=-8)
        ax.set_ylabel("y", fontsize=6, labelpad=-8)
        ax.set_zlabel("z", fontsize=6, labelpad=-8)
        e = np.linalg.eigvalsh(k)
        ax.set_title(f"{label}\neigenvalues {e[0]:.0f}, {e[1]:.0f}, {e[2]:.0f}", fontsize=7)
    fig.subplots_adjust(top=0.9, bottom=0.12, left=0.05, right=0.95, hspace=0.35, wspace=0.1)
    text_block(fig, [title, f"Axes in units of the largest eigenvalue shown: {scale:.4g} N m/rad.",
                     "Each: {K_s d : |d| = 1}, K_s at the tensions with the greatest smallest eigenvalue."],
               top=0.08, size=7.0)


def arm_eigen_page(fig, title: str, rows, varied: list[str]) -> None:
    """The tool point's stiffness eigenvalues over the first varied joint (one line style a value of the
    second)."""
    ax1, ax2 = fig.subplots(2, 1, gridspec_kw={"hspace": 0.35})
    fig.subplots_adjust(top=0.93, bottom=0.08, left=AXES_LEFT, right=AXES_RIGHT)
    x = np.array([r[varied[0]] for r in rows], dtype=float)
    groups = sorted({r[varied[1]] for r in rows}) if len(varied) > 1 else [None]
    for c, g in enumerate(groups[:6]):
        sel = np.array([g is None or r[varied[1]] == g for r in rows])
        tag = "" if g is None else f"{varied[1][:-4]} {g:g} deg"
        for ax, key in ((ax1, "point_eigenvalues_N_per_m"), (ax2, "translational_eigenvalues_N_per_m")):
            for j, ls in enumerate(("-", "--", ":")):
                ax.plot(x[sel], _finite([r for r, s in zip(rows, sel, strict=True) if s], key, j) / 1e3,
                        color=_COLOURS[c], ls=ls, lw=1.1, label=(f"{tag}" if j == 0 and tag else None))
    for ax, what in ((ax1, "point stiffness (tool free to turn)"), (ax2, "translational (rotation held)")):
        log_axis(ax)
        ax.set_xlabel(f"{varied[0][:-4]} [deg] (blank: not reachable or singular)")
        ax.set_ylabel(f"{what}\neigenvalues [kN/m] (log)")
        ax.grid(True, lw=0.3, color="0.85")
        legend_right(ax, title="solid, dashed, dotted:\neigenvalue 1, 2, 3")
    ax1.set_title(title, fontsize=8)


def arm_ellipse_page(fig, title: str, points_mm, stiffness, links_mm) -> None:
    """The tool point's stiffness ellipses (the point stiffness's block in the plane the tool points span
    most) drawn at the tool positions, the arm's links in grey.

    ``points_mm`` (m, 3), ``stiffness`` (m, 3, 3) [N/m] (NaN: none), ``links_mm`` (m, k, 3) joint centres."""
    from matplotlib.patches import Ellipse

    ax = fig.subplots(1, 1)
    fig.subplots_adjust(top=0.93, bottom=0.3, left=AXES_LEFT, right=0.92)
    p = np.asarray(points_mm, dtype=float)
    ok = np.all(np.isfinite(np.asarray(stiffness).reshape(len(p), -1)), axis=1)
    plane = np.argsort(np.ptp(p, axis=0))[-2:] if len(p) > 1 else np.array([1, 2])
    plane = np.sort(plane)
    a, b = plane
    span = max(float(np.max(np.ptp(np.vstack([p[:, plane], np.asarray(links_mm)[..., plane].reshape(-1, 2)]),
                                   axis=0))), 1.0)
    blocks = np.asarray(stiffness)[ok][:, plane][:, :, plane]
    scale = max((float(np.max(np.linalg.eigvalsh(k))) for k in blocks), default=1.0)
    size = 0.12 * span  # the largest semi-axis on the drawing [mm]
    for chain in np.asarray(links_mm):
        ax.plot(chain[:, a], chain[:, b], color="0.75", lw=0.8, marker="o", ms=2)
    for i, k in zip(np.flatnonzero(ok), blocks, strict=True):
        w, v = np.linalg.eigh(k)
        angle = float(np.degrees(np.arctan2(v[1, 1], v[0, 1])))
        ax.add_patch(Ellipse((p[i, a], p[i, b]), 2 * size * w[1] / scale, 2 * size * max(w[0], 0.0) / scale,
                             angle=angle, fill=False, color="#1f77b4", lw=1.0))
    ax.plot(p[ok, a], p[ok, b], "k.", ms=3, label="tool point")
    ax.plot(p[~ok, a], p[~ok, b], "rx", ms=4, label="not reachable or singular")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"{_AXES[a]} [mm] (base frame)")
    ax.set_ylabel(f"{_AXES[b]} [mm]")
    ax.set_title(title, fontsize=8)
    ax.grid(True, lw=0.3, color="0.85")
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.12), fontsize=7)
    text_block(fig, ["Ellipses: {K d : |d| = 1} of the tool point's stiffness (tool free to turn) in this "
                     "plane;",
                     f"the largest semi-axis drawn is {scale / 1e3:.4g} kN/m = {size:.3g} mm on the drawing.",
                     "Grey: the arm's joint centres and links at each pose."], top=0.17, size=7.0)
