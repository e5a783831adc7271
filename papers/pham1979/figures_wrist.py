"""Figures of Pham (1979) Ch. 6, the compliant wrist: its geometry (Fig. 6.5) and its compliance."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from forceasm import data, wrist
from forceasm.registry import figure
from papers.pham1979.recipes_wrist import WRIST



@figure("fig6.5-wrist", title="The compliant wrist's simplified geometry (after Fig. 6.5), reference design",
        caption="Base joints A, B, C (z = −h) and platform joints D, E, F (z = 0) of the chosen reference design "
                "b = 30 mm, h = 20 mm; rams 1–6 (AD, BD, BE, CE, CF, AF, the row order of Eq. 6.1) all of length "
                "ℓ0 = √(b² + h²) = 36.06 mm. The axes (i, j, k) have their origin at the platform centroid O, the "
                "centre of compliance: [S] is diagonal about it. Left: 3-D view; right: plan view.",
        data={WRIST: ["reference_design"]},
        claims=["W-mobility", "W-Eq6.1", "W-row1", "W-linearisation"])
def wrist_geometry():
    b, h, _ = data.value(WRIST, "reference_design")
    points = wrist.wrist_points(b, h)
    base, top = wrist.ram_endpoints(b, h)
    fig = plt.figure(figsize=(10.5, 4.2))
    ax = fig.add_subplot(1, 2, 1, projection="3d", proj_type="ortho")
    plan = fig.add_subplot(1, 2, 2)
    for triangle, colour in (("ABC", "#555555"), ("DEF", "#009E73")):
        loop = np.array([points[p] for p in triangle + triangle[0]])
        ax.plot(*loop.T, color=colour, lw=1.5)
        plan.plot(loop[:, 0], loop[:, 1], color=colour, lw=1.5)
    for r, (lo, hi) in enumerate(zip(base, top), 1):
        ax.plot(*np.array([lo, hi]).T, color="#0072B2", lw=2.0)
        plan.plot([lo[0], hi[0]], [lo[1], hi[1]], color="#0072B2", lw=2.0)
        mid = 0.55 * hi + 0.45 * lo
        ax.text(*mid, f" {r}", color="#0072B2", fontsize=8)
        plan.text(mid[0], mid[1], f" {r}", color="#0072B2", fontsize=8)
    for name, p in points.items():
        ax.text(*p, f" {name}", fontsize=8)
        plan.text(p[0], p[1], f"  {name}", fontsize=8, va="center")
    for axis, colour, label in ((np.eye(3)[0], "#D55E00", "i"), (np.eye(3)[1], "#009E73", "j"), (np.eye(3)[2], "#0072B2", "k")):
        ax.quiver(0, 0, 0, *(12 * axis), color=colour, lw=1.0, arrow_length_ratio=0.2)
        ax.text(*(14 * axis), label, color=colour, fontsize=8)
    ax.scatter([0], [0], [0], color="black", s=12)
    plan.scatter([0], [0], color="black", s=12)
    plan.text(1, -3, "O", fontsize=8)
    ax.set_box_aspect((1, 1, 0.45))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.view_init(elev=22, azim=-65)
    fig.subplots_adjust(wspace=0.35)
    plan.set_aspect("equal")
    plan.set_xlabel("x (mm)")
    plan.set_ylabel("y (mm)")
    table = pd.DataFrame([{"ram": r, "from": lo_name, "to": hi_name, **dict(zip(("x0", "y0", "z0"), lo)),
                           **dict(zip(("x1", "y1", "z1"), hi))}
                          for r, ((lo_name, hi_name), lo, hi) in enumerate(zip(wrist.RAM_ENDS, base, top), 1)])
    return fig, {"rams": table}


def _ellipse(C2: np.ndarray, n: int = 181) -> np.ndarray:
    """Boundary of {C u : |u| = 1} for a 2×2 block C (the response to unit loads in that plane)."""
    t = np.linspace(0, 2 * np.pi, n)
    return np.column_stack([np.cos(t), np.sin(t)]) @ C2.T


@figure("wrist-compliance", title="Compliance of the wrist about its centroid for several b/h (§6.3)",
        caption="Displacement of the platform under every unit force (left, mm per N) or unit moment (right, "
                "rad per N·mm, scaled ×10³) at the centroid O, in the x–z plane, for b/h = 1/√2, 1, √2 and 2 "
                "(h = 20 mm, k = 2 N/mm). Because [C] is diagonal about O a force only translates and a moment "
                "only rotates the platform (no coupling, any b, h); the response is along the load only where "
                "the curve is a circle: translation at b/h = √2 (3b² = 6h²), rotation at b/h = 1/√2 (b²h² = 2b⁴), "
                "never both. Dashed: the 45° load direction of claim W-summary-direction.",
        data={WRIST: ["reference_design", "ellipsoid_ratios"]},
        claims=["W-Eq6.3", "W-C", "W-D14", "W-no-coupling", "W-lateral-isotropy", "W-isotropy-ratios"])
def wrist_compliance():
    h = 20.0
    k = data.value(WRIST, "reference_design")[2]
    fig, (ax_f, ax_m) = plt.subplots(1, 2, figsize=(9.0, 4.2))
    rows = []
    for i, ratio in enumerate(data.value(WRIST, "ellipsoid_ratios")):
        C = wrist.compliance_matrix(ratio * h, h, k)
        label = {0.7071067811865476: "1/√2", 1.4142135623730951: "√2"}.get(ratio, f"{ratio:g}")
        force = _ellipse(C[np.ix_([0, 2], [0, 2])])
        moment = _ellipse(C[np.ix_([3, 5], [3, 5])]) * 1e3
        ax_f.plot(force[:, 0], force[:, 1], color=f"C{i}", label=f"b/h = {label}")
        ax_m.plot(moment[:, 0], moment[:, 1], color=f"C{i}", label=f"b/h = {label}")
        d = np.diag(C)
        rows.append({"b_over_h": ratio, "b_mm": ratio * h, "h_mm": h, "k_N_per_mm": k, "Cxx_mm_per_N": d[0],
                     "Czz_mm_per_N": d[2], "Cthx_rad_per_Nmm": d[3], "Cthz_rad_per_Nmm": d[5],
                     "coupling": wrist.coupling_norm(C)})
    for ax, title, unit in ((ax_f, "unit force at O → translation", "mm/N"),
                            (ax_m, "unit moment at O → rotation", "10⁻³ rad/(N·mm)")):
        lim = max(abs(np.array(ax.get_xlim())).max(), abs(np.array(ax.get_ylim())).max())
        ax.plot([0, lim], [0, lim], color="grey", ls="--", lw=0.7)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(f"x component ({unit})")
        ax.set_ylabel(f"z component ({unit})")
    ax_f.legend(fontsize=7)
    return fig, {"compliance": pd.DataFrame(rows)}
