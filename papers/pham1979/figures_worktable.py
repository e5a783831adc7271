"""Figures of Pham (1979) Ch. 5, the six-DOF work table.

The thesis' figures are schematics and photographs; these are generated from the
kinematics module: the table at two poses (after Figs. 5.1 and 5.5), the root census
of the forward kinematics (§5.2.3), the path synthesis of Fig. 5.8, and workspace
slices (an extension: the thesis states only the leg range).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.patches import Patch

from forceasm import data, worktable
from forceasm.registry import figure
from papers.pham1979 import recipes_worktable as rw

JACK, LINK, PLATFORM, BASE = "#0072B2", "#D55E00", "#009E73", "#555555"


def _draw_table(ax, R, T, *, labels: bool = False, alpha: float = 1.0):
    """The mechanism at pose (R, T): base triangle, jacks A–C and B–C, links C–D–E, platform."""
    g = worktable.dtabl()
    b = worktable.leg_construction(R, T)
    corners = np.vstack([g.base_a, g.base_b])[[0, 3, 1, 4, 2, 5, 0]]
    ax.plot(*corners.T, color=BASE, lw=1.0, alpha=alpha)
    for k in range(3):
        for foot in (g.base_a[k], g.base_b[k]):
            ax.plot(*np.array([foot, b.C[k]]).T, color=JACK, lw=1.6, alpha=alpha)
        ax.plot(*np.array([b.C[k], b.D[k], b.E[k]]).T, color=LINK, lw=2.2, alpha=alpha)
    ax.plot(*np.vstack([b.E, b.E[:1]]).T, color=PLATFORM, lw=2.0, alpha=alpha)
    ax.plot(*np.array([T, T + 60 * R[:, 2]]).T, color=PLATFORM, lw=1.0, ls="--", alpha=alpha)
    if labels:
        for k in range(3):
            ax.text(*g.base_a[k], f" A{k + 1}", fontsize=7)
            ax.text(*g.base_b[k], f" B{k + 1}", fontsize=7)
            ax.text(*b.C[k], f" C{k + 1}", fontsize=7)
            ax.text(*b.E[k], f" E{k + 1}", fontsize=7)
    return b


def _frame(build, R, T, pose: str) -> pd.DataFrame:
    rows = []
    for k in range(3):
        for point in ("C", "D", "E"):
            rows.append({"pose": pose, "pair": k + 1, "point": point, **dict(zip("xyz", getattr(build, point)[k]))})
    for jack, length in enumerate(build.legs, 1):
        rows.append({"pose": pose, "pair": (jack + 1) // 2, "point": f"leg{jack}", "x": length, "y": np.nan, "z": np.nan})
    return pd.DataFrame(rows)


@figure("table-poses", title="The work table at its home pose and at a tilted pose (after Figs. 5.1 and 5.5)",
        caption="Generated from DTABL's geometry by the closed-form inverse kinematics (§5.2.2): base joints A_k, "
                "B_k (grey triangle), the six jacks (blue) meeting in pairs at pins C_k, links CD and DE (orange; "
                "u = 5 mm, v = 15 mm) and the platform E1E2E3 (green) with its normal (dashed). (a) home: all legs "
                "300 mm, T = (0, 0, 276.85) mm, R = I, as the forward kinematics finds it from CORD4's guess. "
                "(b) the chosen tilted pose; its six leg lengths are in the table. Axes in mm.",
        data={worktable.DATA_FILE: ["tilted_pose"]})
def table_poses():
    R0, T0, _ = worktable.forward_kinematics([300.0] * 6)
    R1, T1 = rw.chosen_pose("tilted_pose")
    fig = plt.figure(figsize=(9.0, 4.4))
    frames = []
    for i, (R, T, name) in enumerate(((R0, T0, "home"), (R1, T1, "tilted"))):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d", proj_type="ortho")
        build = _draw_table(ax, R, T, labels=(i == 0))
        legs = ", ".join(f"{v:.2f}" for v in build.legs)
        ax.set_title(f"({'ab'[i]}) {name}\nlegs {legs} mm", fontsize=8)
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")
        ax.set_xlim(-230, 230)
        ax.set_ylim(-230, 230)
        ax.set_zlim(0, 340)
        ax.set_box_aspect((460, 460, 340))  # equal scales: the level platform looks level
        ax.view_init(elev=14, azim=-70)
        frames.append(_frame(build, R, T, name))
    return fig, {"points": pd.concat(frames, ignore_index=True)}


@figure("fk-roots", title="Every real root of the forward-kinematics equations 5.13–5.14, feasible and not (§5.2.3)",
        caption="Multistart census (3000 random starts per leg set, Newton on the exact-normal equations) for the "
                "nine chosen leg sets: each dot is one distinct real root (Φ, Ψ mod 2π), placed by the height of "
                "the platform centroid it gives and by its normal's z component. Filled circles: the one feasible "
                "root per set (jacks above the base, link CD up, normal up, rotation below 45°); the open square "
                "is the on-edge root of (300, 300, 300, 300, 300, 350), which passes the same tests with CORD4's "
                "90° bound but lies far outside the platform locations the program accepts (claim T-feasible-root); crosses: the roots found from CORD4's guess π/2 by Brown's "
                "method with Brown–Gearhart deflation (all legs 300 mm). The thesis says 'up to nine roots … only "
                "one feasible'; we find 64 real roots (128 for 350×6) and at most one allowable root for every set.",
        data={worktable.DATA_FILE: ["census_leg_sets", "census_max_rotation", "census_starts", "census_seed"]},
        claims=["T-real-roots", "T-half-turn-roots", "T-up-to-nine-roots", "T-feasible-root"])
def fk_roots():
    fig, ax = plt.subplots(figsize=(9.0, 4.4))
    rows = []
    for i, census in enumerate(rw.censuses()):
        label = "(" + ", ".join(f"{v:.5g}" for v in census.legs) + ")"
        colour = plt.cm.tab10(i)
        ax.scatter(census.platform_z[~census.feasible], census.normal_z[~census.feasible], s=8, color=colour,
                   alpha=0.45, linewidths=0)
        ax.scatter(census.platform_z[census.feasible], census.normal_z[census.feasible], s=60, color=colour,
                   edgecolors="black", label=f"{label}: {len(census.roots)} roots, {census.n_feasible} feasible")
        for root, ok, z, nz, delta in zip(census.roots, census.feasible, census.platform_z, census.normal_z,
                                          census.rotation_deg):
            rows.append({"legs": label, "feasible": bool(ok), "platform_z_mm": z, "normal_z": nz,
                         "rotation_deg": delta, **{f"x{j + 1}": v for j, v in enumerate(root)}})
    edge = next(c for c in rw.censuses() if np.array_equal(c.legs, [300.0] * 5 + [350.0]))
    on_edge = worktable.is_feasible(edge.roots, edge.legs, max_rotation_deg=90.0) & ~edge.feasible
    ax.scatter(edge.platform_z[on_edge], edge.normal_z[on_edge], marker="s", s=70, facecolors="none",
               edgecolors="black", label="on-edge root of (300, …, 300, 350), δ = 89.5°")
    deflated = worktable.deflation_census([300.0] * 6)
    angles = np.mod(np.array([r.x for r in deflated]), 2 * np.pi)
    R, T = worktable.platform_pose(angles, [300.0] * 6)
    ax.scatter(T[:, 2], R[:, 2, 2], marker="x", s=70, color="black", label=f"Brown + deflation from π/2, 300×6 ({len(deflated)} roots)")
    ax.set_xlabel("platform centroid z (mm)")
    ax.set_ylabel("platform normal n̂_z")
    ax.axhline(0.0, color="grey", lw=0.6)
    ax.legend(fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), title="legs (mm)", title_fontsize=7)
    return fig, {"roots": pd.DataFrame(rows),
                 "deflation": pd.DataFrame({"platform_z_mm": T[:, 2], "normal_z": R[:, 2, 2],
                                            **{f"x{j + 1}": angles[:, j] for j in range(6)}})}


@figure("fig5.8-path", title="Path synthesis by N identical micro-movements (after Fig. 5.8), N = 2 and N = 10",
        caption="The chosen macro-move i → j ([R]_ij = R_j R_iᵀ: 78 mm and 8° about an oblique axis) split into N "
                "micro-movements [r] = [R]_ij^(1/N), t_k = a_k − [r] a_(k−1) (§5.3). (a, b) platform triads "
                "(x orange, y green, z blue; 30 mm) at k = 0…N on equal axes: the centroid runs along the straight "
                "segment T_i T_j (dotted) in equal steps while the platform turns uniformly about a fixed axis. "
                "(c) the six leg lengths along the N = 10 path, all inside 300–350 mm.",
        data={worktable.DATA_FILE: ["path_start_pose", "path_end_pose"]})
def path_synthesis():
    fig = plt.figure(figsize=(12.0, 3.9))
    rows = []
    for i, n in enumerate((2, 10)):
        (R_i, T_i, R_j, T_j), (r, t, poses_R, poses_T) = rw.path_example(n)
        ax = fig.add_subplot(1, 3, i + 1, projection="3d", proj_type="ortho")
        ax.plot(*np.array([T_i, T_j]).T, color="black", lw=0.8, ls=":")
        for k, (R, T) in enumerate(zip(poses_R, poses_T)):
            for axis, colour in zip(R.T, ("#D55E00", "#009E73", "#0072B2")):
                ax.plot(*np.array([T, T + 30 * axis]).T, color=colour, lw=1.2)
            rows.append({"N": n, "k": k, **dict(zip(("x", "y", "z"), T)),
                         **{f"R{a}{b}": R[a, b] for a in range(3) for b in range(3)}})
        centre = 0.5 * (T_i + T_j) + [0.0, 0.0, 15.0]
        half = 0.5 * np.abs(T_j - T_i).max() + 25.0
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(centre[2] - half, centre[2] + half)
        ax.set_box_aspect((1, 1, 1))
        ax.set_title(f"({'ab'[i]}) N = {n}", fontsize=9)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_zlabel("z (mm)")
        ax.view_init(elev=20, azim=-60)
    legs = worktable.inverse_kinematics(poses_R, poses_T)
    ax = fig.add_subplot(1, 3, 3)
    for jack in range(6):
        ax.plot(np.arange(11), legs[:, jack], marker="o", ms=2.5, label=f"jack {jack + 1}")
    ax.set_title("(c) leg lengths, N = 10", fontsize=9)
    ax.set_xlabel("micro-movement k")
    ax.set_ylabel("leg length (mm)")
    ax.legend(fontsize=6, ncol=2)
    fig.subplots_adjust(wspace=0.5)
    return fig, {"poses": pd.DataFrame(rows),
                 "legs_N10": pd.DataFrame(legs, columns=[f"jack{j + 1}_mm" for j in range(6)])}


@figure("workspace-xy", title="Reachable centroid positions at four heights, platform level (extension)",
        caption="Labelled extension (the thesis gives only the leg range 300–350 mm and the input box). For R = I, "
                "the set of centroid positions (x, y) at which every jack is within 300–350 mm (light), and the "
                "part that also keeps every motor position number within OPER1's 0…3000 (dark); 1 mm grid. "
                "Dashed square: INTRA's input box |x|, |y| < 60 mm. The pure-z range is [276.845807, 333.798901] "
                "mm; the 3000-step register cuts it at 320.48 mm (legs 338.11 mm).",
        data={worktable.DATA_FILE: ["workspace_slice_heights", "workspace_grid_step"]})
def workspace_xy():
    heights = data.value(worktable.DATA_FILE, "workspace_slice_heights")
    step = data.value(worktable.DATA_FILE, "workspace_grid_step")
    grid = np.arange(-70.0, 70.0 + step, step)
    X, Y = np.meshgrid(grid, grid)
    fig, axes = plt.subplots(1, len(heights), figsize=(10.0, 2.9), sharey=True)
    rows = []
    for ax, z in zip(axes, heights):
        T = np.stack([X, Y, np.full_like(X, z)], -1).reshape(-1, 3)
        legs_ok = worktable.reachable(np.eye(3), T).reshape(X.shape)
        steps_ok = worktable.reachable(np.eye(3), T, step_register=True).reshape(X.shape)
        ax.contourf(X, Y, legs_ok.astype(float) + steps_ok, levels=[0.5, 1.5, 2.5], colors=["#A6CEE3", "#1F78B4"])
        ax.plot([-60, 60, 60, -60, -60], [-60, -60, 60, 60, -60], color="black", lw=0.7, ls="--")
        ax.set_aspect("equal")
        ax.set_title(f"z = {z:g} mm", fontsize=9)
        ax.set_xlabel("x (mm)")
        area = step**2
        rows.append({"z_mm": z, "reachable_area_mm2": legs_ok.sum() * area,
                     "register_limited_area_mm2": steps_ok.sum() * area})
    axes[0].set_ylabel("y (mm)")
    fig.legend(handles=[Patch(color="#A6CEE3", label="jacks within 300–350 mm"),
                        Patch(color="#1F78B4", label="… and NSTEP within 0–3000"),
                        plt.Line2D([], [], color="black", lw=0.7, ls="--", label="INTRA input box")],
               loc="lower center", ncol=3, bbox_to_anchor=(0.5, -0.08))
    return fig, {"areas": pd.DataFrame(rows)}


@figure("workspace-tilt", title="Tilt limits of the level platform against height (extension)",
        caption="Labelled extension. Largest rotation (degrees) about the base x axis and about the y axis, each "
                "way, with the centroid on the z axis, before a jack leaves 300–350 mm; the curves close at the "
                "ends of the pure-z range [276.85, 333.80] mm. The limits about y are symmetric because the table "
                "is its own mirror image in the plane x = 0 (which swaps each A_k, B_k pair and turns a rotation "
                "about y into its opposite); the limits about x are not: tilting one way is limited at low z, the "
                "other way at high z.",
        data={worktable.DATA_FILE: []})
def workspace_tilt():
    lo_z, hi_z = worktable.pure_z_range()
    heights = np.linspace(lo_z + 0.05, hi_z - 0.05, 40)
    frame = pd.DataFrame({"z_mm": heights})
    for name, axis in (("x", [1.0, 0.0, 0.0]), ("y", [0.0, 1.0, 0.0])):
        neg, pos = worktable.tilt_limit(heights, axis)
        frame[f"{name}_min_deg"], frame[f"{name}_max_deg"] = np.degrees(neg), np.degrees(pos)
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    ax.fill_between(frame.z_mm, frame.x_min_deg, frame.x_max_deg, color="#0072B2", alpha=0.25, label="about x")
    ax.fill_between(frame.z_mm, frame.y_min_deg, frame.y_max_deg, color="#D55E00", alpha=0.25, label="about y")
    for name, colour in (("x", "#0072B2"), ("y", "#D55E00")):
        ax.plot(frame.z_mm, frame[f"{name}_min_deg"], color=colour)
        ax.plot(frame.z_mm, frame[f"{name}_max_deg"], color=colour)
    ax.axhline(0.0, color="grey", lw=0.6)
    ax.set_xlabel("platform centroid z (mm)")
    ax.set_ylabel("reachable tilt (deg)")
    ax.legend()
    return fig, {"tilt_limits": frame}
