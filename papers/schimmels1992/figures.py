"""Figures 1–10 of Schimmels & Peshkin (1992), regenerated from computed data, and one EXTENSION figure.

Rotation-centre regions (Figs. 4–8) are computed, not drawn: a point ``c`` belongs
to a region when the unit rotation about ``c`` (``forceasm.conventions.planar_twist_about``)
has the required reciprocal products ``Wᵀt`` with every fixel. Translations are the
rotations about points at infinity; their admissible directions are drawn in a
small compass. The §VII workpiece outline is our choice (``data/schimmels1992``).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.patches import FancyArrowPatch, Polygon

from forceasm import data, fixtures, quasistatic
from forceasm.conventions import planar_twist_about, rotation_center
from forceasm.registry import figure
from papers.schimmels1992 import recipes

FIXTURE = recipes.FIXTURE
FIG1 = "schimmels1992/fig1.toml"
FIG2, FIG3 = recipes.FIG2, recipes.FIG3
REGIONS = "schimmels1992/regions.toml"
CW_COLOR, CCW_COLOR = "#0072B2", "#E69F00"
LINE_COLOR = "0.35"


# --------------------------------------------------------------------------- #
# helpers
# --------------------------------------------------------------------------- #


def _grid():
    (x0, x1), (y0, y1) = data.value(REGIONS, "plot_window")
    n = int(data.value(REGIONS, "grid_points"))
    xs, ys = np.linspace(x0, x1, n), np.linspace(y0, y1, n)
    return xs, ys, np.stack(np.meshgrid(xs, ys), axis=-1)


def _ccw_powers(W, centers) -> np.ndarray:
    """``Wᵀ t`` for the unit CCW rotation about each centre; the CW rotation has the negatives."""
    return planar_twist_about(centers, 1.0) @ W


def _line_of_action(w):
    """(point closest to the origin, unit direction) of a planar unit wrench's line of action."""
    f, tau = w[:2], w[2]
    return tau * np.array([f[1], -f[0]]), f


def _draw_lines(ax, W, labels=True):
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    span = 2 * max(x1 - x0, y1 - y0)
    for i, w in enumerate(W.T):
        p, f = _line_of_action(w)
        a, b = p - span * f, p + span * f
        ax.plot([a[0], b[0]], [a[1], b[1]], color=LINE_COLOR, lw=0.8, ls="--", zorder=2)
        if labels:
            # label where the line enters the window, nudged inside
            ts = np.linspace(-span, span, 4001)
            pts = p + ts[:, None] * f
            inside = (pts[:, 0] > x0) & (pts[:, 0] < x1) & (pts[:, 1] > y0) & (pts[:, 1] < y1)
            if inside.any():
                q = pts[np.flatnonzero(inside)[int(0.9 * inside.sum())]]
                ax.text(q[0], q[1], f" line {i + 1}", fontsize=7, color=LINE_COLOR, zorder=6)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def _shade(ax, xs, ys, mask, color, hatch=None, label=None):
    if not mask.any():
        return
    ax.contourf(xs, ys, mask.astype(float), levels=[0.5, 1.5], colors=[color], alpha=0.35, zorder=1)
    if hatch:
        ax.contourf(xs, ys, mask.astype(float), levels=[0.5, 1.5], colors="none", hatches=[hatch], zorder=1)
    ax.plot([], [], "s", color=color, alpha=0.5, label=label, markersize=8)


def _translation_arc(W, sign: int, strict: bool, samples: int = 3600) -> np.ndarray:
    """Directions θ (deg) of translations ``u`` with ``sign·Wᵀ[u; 0]`` ≥ 0 (or > 0 if strict)."""
    theta = np.linspace(0, 360, samples, endpoint=False)
    u = np.stack([np.cos(np.radians(theta)), np.sin(np.radians(theta)), np.zeros_like(theta)], -1)
    p = sign * (u @ W)
    ok = np.all(p > 1e-12, axis=1) if strict else np.all(p >= -1e-12, axis=1)
    return theta[ok]


def _compass(ax, theta_deg: np.ndarray, text: str):
    """Inset showing the admissible translation directions (rotation centres at infinity)."""
    inset = ax.inset_axes([0.74, 0.74, 0.24, 0.24])
    inset.set_aspect("equal")
    inset.axis("off")
    circle = np.linspace(0, 2 * np.pi, 200)
    inset.plot(np.cos(circle), np.sin(circle), color="0.6", lw=0.6)
    for t in theta_deg[:: max(1, len(theta_deg) // 12)]:
        r = np.radians(t)
        inset.annotate("", xy=(np.cos(r), np.sin(r)), xytext=(0, 0),
                       arrowprops=dict(arrowstyle="->", color="0.2", lw=0.7))
    inset.set_xlim(-1.3, 1.3)
    inset.set_ylim(-1.6, 1.3)
    inset.text(0, -1.5, text, ha="center", fontsize=6)


def _arc_text(theta: np.ndarray) -> str:
    if theta.size == 0:
        return "no translation"
    if theta.max() - theta.min() < 1.0:
        return f"translation at {theta.mean():.0f}°"
    return f"translations {theta.min():.0f}°…{theta.max():.0f}°"


def _draw_workpiece(ax, vertices, points, normals, numbers=True, size=0.35):
    """The workpiece outline, each fixel as a wedge of length ``size`` and its force direction as an arrow."""
    # drawn beneath the regions (zorder 0.5) so that they stay visible through it
    ax.add_patch(Polygon(vertices, closed=True, facecolor="0.9", edgecolor="0.2", lw=1.2, zorder=0.5))
    for i, (p, n) in enumerate(zip(np.asarray(points, float), np.asarray(normals, float))):
        n = n / np.linalg.norm(n)
        base = p - size * n
        side = 0.35 * size * np.array([-n[1], n[0]])
        ax.add_patch(Polygon([p, base + side, base - side],
                             closed=True, facecolor="0.25", edgecolor="0.25", zorder=4))
        ax.add_patch(FancyArrowPatch(p, p + 1.4 * size * n, arrowstyle="-|>", mutation_scale=8, color="#D55E00", zorder=5))
        if numbers:
            ax.text(*(base - 0.6 * size * n), f"{i + 1}", ha="center", va="center", fontsize=8, zorder=6)


def _rotation_mark(ax, center, sense: str, color, label=None, radius=0.22):
    """A point with a circular arrow showing the sense of rotation."""
    c = np.asarray(center)
    ax.plot(*c, "o", color=color, markersize=4, zorder=7, label=label)
    start, end = (-60, 200) if sense == "CCW" else (200, -60)    # CCW: increasing angle
    t = np.radians(np.linspace(start, end, 30))
    arc = c + radius * np.stack([np.cos(t), np.sin(t)], -1)
    ax.plot(arc[:-1, 0], arc[:-1, 1], color=color, lw=1.0, zorder=7)
    ax.add_patch(FancyArrowPatch(arc[-3], arc[-1], arrowstyle="-|>", mutation_scale=7, color=color, zorder=7))


def _example():
    geometry = data.load(FIXTURE)
    W = recipes.example_wrench_matrix()
    return geometry, W


def _axes(title=None, window=True):
    fig, ax = plt.subplots(figsize=(5.2, 5.0))
    if window:
        (x0, x1), (y0, y1) = data.value(REGIONS, "plot_window")
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (length unit)")
    ax.set_ylabel("y (length unit)")
    if title:
        ax.set_title(title)
    return fig, ax


def _coarse_table(W, kind: str) -> pd.DataFrame:
    """Classification of rotation centres on a coarse grid (the data behind a region plot)."""
    (x0, x1), (y0, y1) = data.value(REGIONS, "plot_window")
    xs, ys = np.linspace(x0, x1, 29), np.linspace(y0, y1, 29)
    C = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
    p = _ccw_powers(W, C)
    if kind == "D":
        cw, ccw = np.all(-p >= 0, axis=1), np.all(p >= 0, axis=1)
    else:
        cw, ccw = np.all(-p < 0, axis=1), np.all(p < 0, axis=1)
    return pd.DataFrame({"x": C[:, 0], "y": C[:, 1], "cw": cw, "ccw": ccw})


def _vertices_table(W) -> pd.DataFrame:
    rows = []
    for i, (center, sense) in enumerate(fixtures.basis_rotation_centers(W), 1):
        rows.append({"vertex": f"b_v{i}", "x": center[0], "y": center[1], "sense_of_b_v": sense})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------- #
# Fig. 1 — virtual work of one contact
# --------------------------------------------------------------------------- #


@figure("fig01", title="Fig. 1 — motion constraint of one fixel by non-negative virtual work",
        caption="Left: a block resting on a fixel at x = a (a = 1, chosen), whose unit wrench is w = [0, 1, a]. "
                "Right: the twists (v_y, ω) with wᵀt = v_y + aω ≥ 0 (shaded) do not conflict with the contact; "
                "v_x is free. Computed from planar_wrench.",
        data=[FIG1])
def fig01():
    a = float(data.value(FIG1, "fig1_contact_x"))
    w = fixtures.planar_wrench([a, 0.0], [0.0, 1.0])
    fig, (left, right) = plt.subplots(1, 2, figsize=(8.0, 3.6))
    _draw_workpiece(left, [[0, 0], [2 * a, 0], [2 * a, 1.2 * a], [0, 1.2 * a]], [[a, 0.0]], [[0.0, 1.0]], size=0.25 * a)
    left.set_xlim(-0.5 * a, 2.5 * a)
    left.set_ylim(-0.8 * a, 1.6 * a)
    left.set_aspect("equal")
    left.set_title(f"w = [{w[0]:g}, {w[1]:g}, {w[2]:g}]ᵀ")
    left.set_xlabel("x")
    left.set_ylabel("y")
    omega, vy = np.meshgrid(np.linspace(-2, 2, 401), np.linspace(-2, 2, 401))
    power = w[1] * vy + w[2] * omega                 # v_x drops out: w_x = 0
    right.contourf(omega, vy, (power >= 0).astype(float), levels=[0.5, 1.5], colors=[CCW_COLOR], alpha=0.35)
    right.contour(omega, vy, power, levels=[0.0], colors="k", linewidths=1.0)
    right.text(0.6, 1.2, "repelling\nwᵀt > 0", fontsize=8)
    right.text(-1.8, -1.5, "contrary\nwᵀt < 0", fontsize=8)
    right.text(-1.9, 1.75, f"v_y + {a:g}ω = 0 (reciprocal)", fontsize=8)
    right.set_xlabel("ω (rad/s)")
    right.set_ylabel("v_y (length unit/s)")
    right.set_aspect("equal")
    fig.tight_layout()
    return fig, {"wrench": pd.DataFrame({"component": ["f_x", "f_y", "tau"], "value": w})}


# --------------------------------------------------------------------------- #
# Figs. 2 and 3 — deterministic and non-deterministic fixtures
# --------------------------------------------------------------------------- #


def _fixture_figure(relpath, prefix, title):
    block = np.array(data.value(relpath, f"{prefix}_block"))
    points = np.array(data.value(relpath, f"{prefix}_points"))
    Wrows = np.array(data.value(relpath, f"{prefix}_wrenches"), dtype=float)
    W = Wrows.T
    fig, ax = plt.subplots(figsize=(4.8, 4.4))
    lo, hi = block.min(axis=0) - 0.8, block.max(axis=0) + 0.4
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    _draw_workpiece(ax, block, points, Wrows[:, :2], size=0.15)
    _draw_lines(ax, W)
    s = fixtures.singular_values(W)
    ax.set_title(f"{title}\nrank W = {fixtures.wrench_rank(W)}, singular values "
                 + ", ".join(f"{v:.4f}" for v in s))
    ax.set_xlabel("x (length unit)")
    ax.set_ylabel("y (length unit)")
    table = pd.DataFrame({"fixel": [1, 2, 3], "x": points[:, 0], "y": points[:, 1],
                          "f_x": Wrows[:, 0], "f_y": Wrows[:, 1], "tau": Wrows[:, 2]})
    return fig, ax, W, table


@figure("fig02", title="Fig. 2 — a deterministic fixture",
        caption="The wrenches of the Fig. 2 caption, w1 = [1, 0, −0.5], w2 = [0, 1, 0.5], w3 = [0, 1, 1], "
                "are independent (rank 3): every unconstrained motion breaks at least one contact. "
                "Contact points (on the lines of action) and the block are our choice.",
        data=[FIG2])
def fig02():
    fig, ax, W, table = _fixture_figure(FIG2, "fig2", "deterministic")
    return fig, {"fixels": table}


@figure("fig03", title="Fig. 3 — a non-deterministic fixture",
        caption="The wrenches of the Fig. 3 caption are dependent (rank 2): the rotation about (1, 1), where all "
                "three lines of action meet (computed as the null twist of Wᵀ), keeps every contact. "
                "Contact points and the chamfered block are our choice.",
        data=[FIG3])
def fig03():
    fig, ax, W, table = _fixture_figure(FIG3, "fig3", "non-deterministic")
    center, _ = rotation_center(fixtures.free_twist(W))
    _rotation_mark(ax, center, "CCW", "#009E73", label=f"free rotation about ({center[0]:.3f}, {center[1]:.3f})")
    _rotation_mark(ax, center, "CW", "#009E73", radius=0.32)          # either sense keeps every contact
    ax.legend(loc="lower right")
    table["free_center_x"], table["free_center_y"] = center[0], center[1]
    return fig, {"fixels": table}


# --------------------------------------------------------------------------- #
# Figs. 4, 5, 7, 8 — rotation-centre regions
# --------------------------------------------------------------------------- #


def _region_figure(kind: str, hatch_sense: str, title: str, workpiece: bool, vertices: bool):
    geometry, W = _example()
    xs, ys, C = _grid()
    p = _ccw_powers(W, C)
    if kind == "D":        # detaching: repelling or reciprocal to all, Eq. (5)
        cw, ccw = np.all(-p >= 0, axis=-1), np.all(p >= 0, axis=-1)
        arc = _translation_arc(W, +1, strict=False)
    else:                  # V_o = −int D (= E with no contact), Eqs. (11), (46)
        cw, ccw = np.all(-p < 0, axis=-1), np.all(p < 0, axis=-1)
        arc = _translation_arc(W, -1, strict=True)
    fig, ax = _axes(title)
    _shade(ax, xs, ys, cw, CW_COLOR, hatch="///" if hatch_sense == "CW" else None,
           label="clockwise" + (" (hatched)" if hatch_sense == "CW" else ""))
    _shade(ax, xs, ys, ccw, CCW_COLOR, hatch="///" if hatch_sense == "CCW" else None,
           label="counterclockwise" + (" (hatched)" if hatch_sense == "CCW" else ""))
    if workpiece:
        _draw_workpiece(ax, geometry["workpiece_vertices"], geometry["fixel_points"], geometry["fixel_normals"])
    _draw_lines(ax, W)
    if vertices:
        for i, (center, sense) in enumerate(fixtures.basis_rotation_centers(W), 1):
            shown = sense if kind != "D" else ("CW" if sense == "CCW" else "CCW")
            _rotation_mark(ax, center, shown, "k")
            ax.annotate(f"({center[0]:g}, {center[1]:g})", center, textcoords="offset points",
                        xytext=(6, -12 if i != 2 else 6), fontsize=7, zorder=8)
    _compass(ax, arc, _arc_text(arc))
    ax.legend(loc="lower left")
    return fig, {"centers": _coarse_table(W, kind), "vertices": _vertices_table(W)}


@figure("fig04", title="Fig. 4 — detaching motions D as loci of rotation centres",
        caption="Clockwise rotation about a point of the hatched region, or counterclockwise rotation about a point "
                "of the plain region, is repelling or reciprocal to every fixel (Wᵀt ≥ 0, Eq. 5). Drawn for the "
                "§VII fixture (our choice; the paper's Fig. 4 fixture is not given). The compass shows the "
                "detaching translations (centres at infinity).",
        data={FIXTURE: ["fixel_points", "fixel_normals"],
              REGIONS: ["plot_window", "grid_points"]})
def fig04():
    return _region_figure("D", "CW", "detaching motions D", workpiece=False, vertices=True)


@figure("fig05", title="Fig. 5 — error-reducing motions with no fixel in contact",
        caption="Counterclockwise rotation about a point of the hatched region, or clockwise rotation about a point "
                "of the plain region, is contrary to all three fixels (Wᵀt < 0, Eq. 12 with C = ∅). Drawn for the "
                "§VII fixture; the set equals V_o (Fig. 8) and −int D.",
        data={FIXTURE: ["fixel_points", "fixel_normals"],
              REGIONS: ["plot_window", "grid_points"]})
def fig05():
    return _region_figure("E", "CCW", "error-reducing motions, no contact", workpiece=False, vertices=False)


@figure("fig07", title="Fig. 7 — the §VII fixture and its detaching motions",
        caption="The workpiece and fixels of §VII (outline and contact points chosen to reproduce the printed W), "
                "with D: clockwise rotation about the hatched region, counterclockwise about the plain region. "
                "Vertices: the extreme rays of D, CW about (2, 1) and (3, 1), CCW about (2, 2).",
        data={FIXTURE: ["workpiece_vertices", "fixel_points", "fixel_normals"],
              REGIONS: ["plot_window", "grid_points"]})
def fig07():
    return _region_figure("D", "CW", "§VII fixture: D", workpiece=True, vertices=True)


@figure("fig08", title="Fig. 8 — acceptable nominal velocities V_o",
        caption="Clockwise rotation about the hatched region or counterclockwise rotation about the plain region "
                "satisfies Wᵀv0 < 0 (Eq. 46); boundaries are excluded. The vertices are the rotation centres of the "
                "basis vectors b_v1 (2, 1) CCW, b_v2 (2, 2) CW and b_v3 (3, 1) CCW (Eq. 52).",
        data={FIXTURE: ["fixel_points", "fixel_normals"],
              REGIONS: ["plot_window", "grid_points"]})
def fig08():
    return _region_figure("E", "CW", "nominal velocities V_o", workpiece=False, vertices=True)


# --------------------------------------------------------------------------- #
# Fig. 6 — error-reducing motions with fixel 1 in contact
# --------------------------------------------------------------------------- #


@figure("fig06", title="Fig. 6 — error-reducing motions with fixel 1 in contact",
        caption="Rotations reciprocal to fixel 1 have their centres on its line of action; the thick segments are "
                "those also contrary to fixels 2 and 3 (Eqs. 11–12 with C = {1}): counterclockwise about the ray "
                "from (3, 1) (hatched in the paper), clockwise about the ray from (2, 2). The compass shows the "
                "one such translation. Drawn for the §VII fixture.",
        data={FIXTURE: ["fixel_points", "fixel_normals"],
              REGIONS: ["plot_window"]})
def fig06():
    _, W = _example()
    p1, f1 = _line_of_action(W[:, 0])
    s = np.linspace(-12, 12, 24001)
    line = p1 + s[:, None] * f1
    p = _ccw_powers(W, line)
    ccw = np.all(p[:, 1:] < 0, axis=1)
    cw = np.all(-p[:, 1:] < 0, axis=1)
    fig, ax = _axes("error-reducing motions, contact with fixel 1")
    _draw_lines(ax, W)
    for mask, color, label, style in ((ccw, CCW_COLOR, "counterclockwise", (0, (2, 1))), (cw, CW_COLOR, "clockwise", "-")):
        pts = np.where(mask[:, None], line, np.nan)
        ax.plot(pts[:, 0], pts[:, 1], color=color, lw=5, ls=style, solid_capstyle="butt", label=label, zorder=4)
    for center in ([3.0, 1.0], [2.0, 2.0]):
        ax.plot(*center, "ko", markersize=4, zorder=6)
        ax.annotate(f"({center[0]:g}, {center[1]:g})", center, textcoords="offset points", xytext=(6, 4), fontsize=7)
    theta = np.linspace(0, 360, 3600, endpoint=False)
    u = np.stack([np.cos(np.radians(theta)), np.sin(np.radians(theta)), 0 * theta], -1) @ W
    reciprocal = np.abs(u[:, 0]) < 1e-3
    arc = theta[reciprocal & np.all(u[:, 1:] < 0, axis=1)]
    _compass(ax, arc, _arc_text(arc))
    ax.legend(loc="lower left")
    table = pd.DataFrame({"s": s[::100], "x": line[::100, 0], "y": line[::100, 1],
                          "ccw_error_reducing": ccw[::100], "cw_error_reducing": cw[::100]})
    return fig, {"line1": table}


# --------------------------------------------------------------------------- #
# Figs. 9 and 10 — the designed nominal velocity and accommodation
# --------------------------------------------------------------------------- #


@figure("fig09", title="Fig. 9 — the equally contrary nominal velocity",
        caption="v0 = b_v1 + b_v2 + b_v3 = [0.414, −3.828, 1.414] is a counterclockwise rotation about "
                "P = (2 + √2/2, 1 − √2/2) = (2.707, 0.293), computed with the rotation centre of footnote 8; it "
                "approaches every fixel at the same rate (Wᵀv0 = [−1, −1, −1]). Shaded: V_o.",
        data={FIXTURE: ["workpiece_vertices", "fixel_points", "fixel_normals"],
              REGIONS: ["plot_window", "grid_points"]})
def fig09():
    geometry, W = _example()
    v0, _ = recipes.example_design()
    xs, ys, C = _grid()
    p = _ccw_powers(W, C)
    fig, ax = _axes("equally contrary nominal velocity")
    _shade(ax, xs, ys, np.all(p < 0, axis=-1), CCW_COLOR, label="V_o, counterclockwise")
    _shade(ax, xs, ys, np.all(-p < 0, axis=-1), CW_COLOR, label="V_o, clockwise")
    _draw_workpiece(ax, geometry["workpiece_vertices"], geometry["fixel_points"], geometry["fixel_normals"])
    _draw_lines(ax, W, labels=False)
    center, sense = rotation_center(v0)
    _rotation_mark(ax, center, sense, "k", label=f"P = ({center[0]:.3f}, {center[1]:.3f}), {sense}", radius=0.3)
    ax.legend(loc="lower left")
    return fig, {"v0": pd.DataFrame({"v_x": [v0[0]], "v_y": [v0[1]], "omega": [v0[2]],
                                     "P_x": [center[0]], "P_y": [center[1]], "sense": [sense]})}


@figure("fig10", title="Fig. 10 — designed nominal velocity and accommodation matrix",
        caption="The equally contrary v0 (counterclockwise about P) and the accommodation matrix A, shown at the "
                "point (2.25, 1.25) where it takes its normal form A′ (Eq. 62): the ellipse axes are the "
                "translational accommodations 0.5 along fixel 1's force (1, −1)/√2 and 1.0 across it; the "
                "rotational accommodation is 4. This design gives equal unit forces at every contacting fixel.",
        data=[FIXTURE])
def fig10():
    geometry, W = _example()
    v0, A = recipes.example_design()
    point, A_prime = fixtures.normal_form(A)
    fig, ax = _axes("designed v0 and A", window=False)
    ax.set_xlim(-1.0, 5.5)
    ax.set_ylim(-1.0, 6.0)
    _draw_workpiece(ax, geometry["workpiece_vertices"], geometry["fixel_points"], geometry["fixel_normals"])
    center, sense = rotation_center(v0)
    _rotation_mark(ax, center, sense, "k", label=f"v0: {sense} about P = ({center[0]:.3f}, {center[1]:.3f})", radius=0.3)
    values, vectors = np.linalg.eigh(A_prime[:2, :2])
    t = np.linspace(0, 2 * np.pi, 200)
    ellipse = point + (vectors @ (values[:, None] * np.stack([np.cos(t), np.sin(t)]))).T
    ax.plot(ellipse[:, 0], ellipse[:, 1], color="#009E73", lw=1.2, zorder=7)
    for value, vector in zip(values, vectors.T):
        a, b = point - value * vector, point + value * vector
        ax.plot([a[0], b[0]], [a[1], b[1]], color="#009E73", lw=1.0, zorder=7)
    ax.plot(*point, "s", color="#009E73", markersize=5, zorder=8,
            label=f"normal form at ({point[0]:g}, {point[1]:g}), rotational {A_prime[2, 2]:g}")
    rows = "\n".join("  ".join(f"{v:5.2f}" for v in row) for row in A_prime)
    ax.text(0.98, 0.98, "A′ (Eq. 62) =\n" + rows, transform=ax.transAxes, ha="right", va="top", fontsize=7,
            family="monospace", bbox=dict(facecolor="white", edgecolor="0.6"), zorder=9)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12))
    table = pd.DataFrame(A_prime, columns=["c1", "c2", "c3"])
    table.insert(0, "row", [1, 2, 3])
    return fig, {"normal_form": table,
                 "points": pd.DataFrame({"name": ["P", "normal_form"], "x": [center[0], point[0]], "y": [center[1], point[1]]})}


# --------------------------------------------------------------------------- #
# EXTENSION — quasi-static insertion
# --------------------------------------------------------------------------- #

SIMULATION = "schimmels1992/simulation.toml"


@figure("sim_insertion", title="EXTENSION — quasi-static insertion of the §VII design from random misalignments",
        caption="Not in the paper. Frictionless unilateral contacts, LCP time stepping of v = v0 + A f (Eq. 13). "
                "(a) One insertion from first-order gaps (0.03, 0.01, 0.02): the gaps close at about unit rate, and "
                "the contact forces, near 1 while the pose is off q* (W changes with finite rotation), settle at "
                "exactly 1 once all three fixels touch (Eq. 61). (b) Contact time of each fixel against its initial "
                "gap over the Monte Carlo trials, log scales (the first-order prediction is the diagonal). "
                "(c) Success rate against misalignment size.",
        data=[SIMULATION, FIXTURE],
        claims=["EXT-sim-*"])
def sim_insertion():
    sim = data.load(SIMULATION)
    fixture = quasistatic.example_fixture()
    dt, max_time = sim["time_step"], sim["max_time"]
    d = -fixtures.nominal_velocity_basis(fixture.wrench_matrix) @ np.array(sim["example_initial_gaps"])
    example = quasistatic.pose_from_twist(fixture, d)
    single = quasistatic.simulate_insertion(fixture, example, dt=dt, max_time=max_time, record=True)
    hist = single.history
    fig, axes = plt.subplots(1, 3, figsize=(11.0, 3.4))
    force_axis = axes[0].twinx()
    force_axis.grid(False)
    for i in range(3):
        axes[0].plot(hist["time"], hist["gaps"][:, 0, i], color=f"C{i}", label=f"gap {i + 1}")
        force_axis.plot(hist["time"], hist["forces"][:, 0, i], ls="--", color=f"C{i}", label=f"φ{i + 1}")
    axes[0].set_xlabel("t (s)")
    axes[0].set_ylabel("gap g_i (length unit), solid")
    force_axis.set_ylabel("contact force φ_i (force unit), dashed")
    force_axis.set_ylim(0, 1.2)
    axes[0].set_title(f"(a) one insertion, contact order {' → '.join(str(i + 1) for i in single.contact_order[0])}")
    axes[0].legend(loc="center right")

    rows, contacts = [], []
    for k, magnitude in enumerate(sim["magnitudes"]):
        poses, redrawn = quasistatic.sample_cone_poses(fixture, int(sim["trials"]), magnitude, int(sim["seed"]) + k)
        res = quasistatic.simulate_insertion(fixture, poses, dt=dt, max_time=max_time)
        rows.append({"magnitude": magnitude, "trials": len(poses), "redrawn_penetrating": redrawn,
                     "success_rate": float(res.success.mean()),
                     "final_force_max_error": float(np.abs(res.final_forces[res.success] - 1).max()),
                     "peak_force": float(res.peak_force.max()), "lost_contacts": int(res.lost_contacts.sum())})
        contacts.append(pd.DataFrame({"magnitude": magnitude, "fixel": np.tile([1, 2, 3], len(poses)),
                                      "initial_gap": res.initial_gaps.ravel(), "contact_time": res.contact_times.ravel()}))
    summary = pd.DataFrame(rows)
    contact = pd.concat(contacts, ignore_index=True)
    groups = list(contact.groupby("magnitude"))
    for j, (magnitude, group) in reversed(list(enumerate(groups))):     # largest first, so small ones stay visible
        axes[1].plot(group["initial_gap"], group["contact_time"], ".", ms=1.5, color=f"C{j}", label=f"‖d‖ = {magnitude:g}")
    top = 1.5 * float(contact["initial_gap"].max())
    axes[1].plot([dt / 2, top], [dt / 2, top], "k-", lw=0.7, label="t = g(0)")
    axes[1].axhline(dt, color="0.5", lw=0.7, ls=":", label="time step (resolution)")
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlim(dt / 2, top)
    axes[1].set_ylim(dt / 2, top)
    axes[1].set_xlabel("initial gap g_i(0)")
    axes[1].set_ylabel("contact time (s)")
    axes[1].set_title("(b) contact time vs gap")
    axes[1].legend()
    labels = [f"{m:g}" for m in summary["magnitude"]]
    axes[2].bar(labels, summary["success_rate"], color="#009E73")
    for label, row in zip(labels, summary.itertuples()):
        axes[2].text(label, 0.5, f"{row.success_rate:.1%}\npeak φ {row.peak_force:.3f}", ha="center", fontsize=7, color="white")
    axes[2].set_ylim(0, 1.05)
    axes[2].set_xlabel("misalignment ‖d‖ (Eq. 7)")
    axes[2].set_ylabel("success rate")
    axes[2].set_title(f"(c) {int(sim['trials'])} trials each")
    fig.tight_layout()
    trajectory = pd.DataFrame({"t": hist["time"], **{f"gap{i + 1}": hist["gaps"][:, 0, i] for i in range(3)},
                               **{f"phi{i + 1}": hist["forces"][:, 0, i] for i in range(3)}})
    return fig, {"summary": summary, "trajectory": trajectory, "contacts": contact}
