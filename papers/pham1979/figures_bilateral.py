"""Figures of Pham (1979) Ch. 3–4, bilateral contact sensing.

The thesis' figures here are schematics; these redraw the ones that carry content
from the code's own synthetic observations (every pose drawn is the one the
estimator recovers), plus two labelled extensions: the strategy-1 survey and the
noise sensitivity of every technique.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from forceasm import bilateral as bl
from forceasm import data
from forceasm.registry import figure
from papers.pham1979 import recipes_bilateral as rb

DATA = ["pham1979/bilateral.toml"]
HAND, TABLE, FORCE, CONTACT, GHOST = "#0072B2", "#D55E00", "#009E73", "#000000", "#CC79A7"


def _layout():
    g = data.value(rb.DATA, "figure_layout")
    R = Rotation.from_rotvec(g["rotvec"]).as_matrix()
    return R, -R @ np.asarray(g["hand_origin_table"]), np.random.default_rng(g["seed"])


def _in_table(R, t, p1):
    """Hand coordinates to table coordinates with the pose (R, t): ``p2 = Rᵀ(p1 − t)``."""
    return (np.asarray(p1) - t) @ R


def _triad(ax, R, origin, colour, label, length=30.0, style="-", alpha=1.0):
    for k, name in enumerate("xyz"):
        end = origin + length * R[:, k]
        ax.plot(*np.transpose([origin, end]), color=colour, ls=style, lw=1.6, alpha=alpha)
        if label is not None:
            ax.text(*end, f"{name}{label}", color=colour, fontsize=7)


def _hand_triad(ax, R, t, colour=HAND, label="1", style="-"):
    """The hand frame drawn in table coordinates at the pose (R, t) of the table in the hand."""
    _triad(ax, R.T, -R.T @ t, colour, label, style=style)


def _patch(ax, corners, colour, alpha=0.15):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    ax.add_collection3d(Poly3DCollection([corners], facecolor=colour, edgecolor=colour, alpha=alpha, lw=0.5))


def _datum_planes(ax, R=np.eye(3), t=np.zeros(3), colour=TABLE, extent=100.0, alpha=0.12, labels=True):
    """The faces of the datum-plane corner (P_i: x2 = 0, P_j: y2 = 0, P_k: z2 = 0), mapped by (R, t)."""
    for a, plane in enumerate(bl.PLANES):
        b, c = [k for k in range(3) if k != a]
        square = []
        for u, v in ((0, 0), (extent, 0), (extent, extent), (0, extent)):
            q = np.zeros(3)
            q[b], q[c] = u, v
            square.append(R @ q + t)
        _patch(ax, square, colour, alpha)
        if labels:
            ax.text(*np.mean(square, axis=0), f"P_{plane}", color=colour, fontsize=8, ha="center")


def _finish(ax, title, points):
    pts = np.asarray(points)
    lo, hi = pts.min(0), pts.max(0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2 * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=24, azim=40)
    ax.set_title(title, fontsize=8)
    for axis, name in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), ("x2", "y2", "z2")):
        axis(f"{name} (mm)", fontsize=7, labelpad=-6)
    ax.tick_params(labelsize=6, pad=-2)


def _error_text(R_est, t_est, R, t):
    return f"recovered: |ΔR| {np.abs(R_est - R).max():.0e}, |Δt| {np.abs(t_est - t).max():.0e} mm"


@figure("bil-geometry", title="Observation geometry of the four bilateral techniques (after Figs. 3.9a, 3.10, 3.11, 3.12c)",
        caption="Drawn in table coordinates (x2, y2, z2; orange): the hand frame (x1, y1, z1; blue) at the pose each "
                "estimator recovers from synthetic readings, and every hand-measured point mapped through that pose. "
                "(a) force–force: two contact forces (green arrows) and their lines of action, each read by both "
                "arrays (§4.1). (b) touch–force: wand contacts U, V, W on the table surface z2 = 0, located by "
                "intersecting it with the force lines the table array reads (dashed; §3.3.2.2(i)). (c) force–touch: "
                "one frictionless contact per datum plane, its force along the plane's normal (§3.3.2.3). "
                "(d) touch–touch, strategy 3: 3 + 3 + 1 contacts (§3.3.2.4). Grey: the wand from the hand origin to "
                "each contact.",
        data={"pham1979/bilateral.toml": ["figure_layout"]},
        claims=["bil-force-force-round-trip", "bil-touch-force-round-trip", "bil-force-touch-round-trip"])
def bil_geometry():
    R, t, rng = _layout()
    fig = plt.figure(figsize=(8.0, 7.6))
    hand = -R.T @ t

    # (a) force–force
    ax = fig.add_subplot(2, 2, 1, projection="3d")
    forces2 = [np.array([10.0, -5.0, -60.0]), np.array([-40.0, 35.0, -25.0])]  # on B1, table coordinates
    points2 = [np.array([70.0, 30.0, 0.0]), np.array([20.0, 70.0, 10.0])]
    readings = [bl.synthetic_force_pair(R, t, R @ f, R @ p + t) for f, p in zip(forces2, points2)]
    (f1, m1, f2, m2), (F1, M1, F2, M2) = readings
    R_est, t_est = bl.force_force(f1, m1, F1, M1, f2, m2, F2, M2)
    ends = []
    for f_hand, p_hand, name in ((f1, readings[0][1], "f"), (F1, readings[1][1], "F")):
        f = f_hand @ R_est  # the force in table coordinates, through the recovered pose
        p = points2[0] if name == "f" else points2[1]
        u = f / np.linalg.norm(f)
        ends += [p - 60 * u, p + 90 * u]
        ax.plot(*np.transpose([p - 60 * u, p + 90 * u]), color=FORCE, ls="--", lw=0.8)
        ax.quiver(*(p - f), *f, color=FORCE, lw=1.5, arrow_length_ratio=0.2)
        ax.scatter(*p, color=CONTACT, s=10)
        ax.text(*p, f"  {name}1 = −R {name}2", color=FORCE, fontsize=7)
    _triad(ax, np.eye(3), np.zeros(3), TABLE, "2")
    _hand_triad(ax, R_est, t_est)
    _finish(ax, "(a) force–force: two readings\n" + _error_text(R_est, t_est, R, t), [np.zeros(3), hand, *ends])

    # (b) touch–force, contacts found individually on the surface model z2 = 0
    ax = fig.add_subplot(2, 2, 2, projection="3d")
    P2 = np.array([[70.0, 20.0, 0.0], [25.0, 80.0, 0.0], [95.0, 90.0, 0.0]])
    table_forces = np.array([[5.0, -3.0, -40.0], [-8.0, 6.0, -45.0], [4.0, 9.0, -38.0]])
    moments = np.cross(P2, table_forces)
    found = np.array([bl.contact_point_on_plane(F, M, [0, 0, 0], [0, 0, 1]) for F, M in zip(table_forces, moments)])
    P1 = P2 @ R.T + t
    R_est, t_est = bl.touch_force(P1, found)
    _patch(ax, [(0, 0, 0), (120, 0, 0), (120, 120, 0), (0, 120, 0)], TABLE)
    for p1, F, name in zip(P1, table_forces, "UVW"):
        p = _in_table(R_est, t_est, p1)
        u = F / np.linalg.norm(F)
        ax.plot(*np.transpose([p - 50 * u, p + 40 * u]), color=FORCE, ls="--", lw=0.8)
        ax.plot(*np.transpose([hand, p]), color="0.6", lw=0.6)
        ax.scatter(*p, color=CONTACT, s=12)
        ax.text(*p, f" {name}", fontsize=7)
    _triad(ax, np.eye(3), np.zeros(3), TABLE, "2")
    _hand_triad(ax, R_est, t_est)
    _finish(ax, "(b) touch–force: three contacts\n" + _error_text(R_est, t_est, R, t),
            [np.zeros(3), hand, (120, 120, 0)])

    # (c) force–touch
    ax = fig.add_subplot(2, 2, 3, projection="3d")
    contacts = bl.synthetic_corner_contacts(R, t, (1, 1, 1), rng, (25.0, 85.0))
    tips = np.array([contacts[p][0] for p in bl.PLANES])
    plane_forces = R.T * 30.0  # rows: the force on the tip, along each plane's normal (hand coordinates)
    R_est, t_est = bl.force_touch(plane_forces, tips)
    _datum_planes(ax)
    for tip, F in zip(tips, plane_forces):
        p = _in_table(R_est, t_est, tip)
        ax.plot(*np.transpose([hand, p]), color="0.6", lw=0.6)
        ax.quiver(*p, *(F @ R_est), color=FORCE, lw=1.5, arrow_length_ratio=0.25)
        ax.scatter(*p, color=CONTACT, s=12)
    _hand_triad(ax, R_est, t_est)
    _finish(ax, "(c) force–touch: 1 + 1 + 1 contacts\n" + _error_text(R_est, t_est, R, t),
            [np.zeros(3), hand, (100, 100, 100)])

    # (d) touch–touch, strategy 3
    ax = fig.add_subplot(2, 2, 4, projection="3d")
    contacts = bl.synthetic_corner_contacts(R, t, bl.TOUCH_TOUCH_STRATEGIES[3], rng, (15.0, 90.0))
    R_est, t_est = bl.touch_touch(contacts, 3)
    _datum_planes(ax)
    for pts in contacts.values():
        p = _in_table(R_est, t_est, pts)
        for q in p:
            ax.plot(*np.transpose([hand, q]), color="0.6", lw=0.6)
        ax.scatter(*p.T, color=CONTACT, s=12)
    _hand_triad(ax, R_est, t_est)
    _finish(ax, "(d) touch–touch, strategy 3: 3 + 3 + 1 contacts\n" + _error_text(R_est, t_est, R, t),
            [np.zeros(3), hand, (100, 100, 100)])
    fig.tight_layout()
    return fig, {}


@figure("bil-touch-touch", title="Touch–touch strategies 1–3 (after Fig. 3.12) and the second pose of strategy 1",
        caption="Drawn in table coordinates: contacts (black) on the datum planes P_i, P_j, P_k (orange) for "
                "(a) strategy 1, 2 + 2 + 2 contacts; (b) strategy 2, 3 + 2 + 1; (c) strategy 3, 3 + 3 + 1 "
                "(§3.3.2.4), with the hand frame (blue) where each estimator puts it. In (a) the nine equations of "
                "strategy 1 have 8 real solutions and the sign rule keeps two poses for this layout: the true one "
                "(blue) and a second one (magenta, dashed, with the datum planes it implies) that also puts every "
                "contact on its plane, on the free side — the thesis' 'unique solution' is not. (d) Labelled "
                "extension: over 2000 random layouts, the share in which the sign rule alone, and the sign rule plus "
                "the inside-corner rule (each contact on its own face), leave only the true pose.",
        data={"pham1979/bilateral.toml": ["corner", "strategy1_ambiguous_layout", "strategy1_survey", "figure_layout"]},
        claims=["bil-strategy1-*", "bil-touch-touch-*"])
def bil_touch_touch():
    fig = plt.figure(figsize=(8.0, 7.6))
    contacts, R, t = rb.strategy_1_layout("strategy1_ambiguous_layout")
    kept = [s for s in bl.touch_touch_solutions(contacts) if s.sign_rule]
    wrong = next(s for s in kept if np.abs(s.R - R).max() > 1e-6)
    rng = np.random.default_rng(data.value(rb.DATA, "figure_layout")["seed"])
    layouts = [(contacts, 1)] + [
        (bl.synthetic_corner_contacts(R, t, bl.TOUCH_TOUCH_STRATEGIES[s], rng, (15.0, 90.0)), s) for s in (2, 3)]
    hand = -R.T @ t
    for k, (cts, strategy) in enumerate(layouts):
        ax = fig.add_subplot(2, 2, k + 1, projection="3d")
        _datum_planes(ax)
        counts = " + ".join(str(n) for n in bl.TOUCH_TOUCH_STRATEGIES[strategy])
        pts = _in_table(R, t, np.concatenate(list(cts.values())))
        for q in pts:
            ax.plot(*np.transpose([hand, q]), color="0.6", lw=0.6)
        ax.scatter(*pts.T, color=CONTACT, s=12)
        extra = []
        if strategy == 1:
            # the planes the wrong pose implies, drawn in the true table frame: R_wrong maps them to the hand
            Rw, tw = R.T @ wrong.R, R.T @ (wrong.t - t)
            _datum_planes(ax, Rw, tw, colour=GHOST, alpha=0.07, labels=False)
            _triad(ax, Rw, tw, GHOST, "2'", style="--")
            _hand_triad(ax, R, t)
            angle = np.degrees(bl.rotation_angle_between(wrong.R, R))
            title = f"(a) strategy 1 ({counts}): two poses obey the sign rule,\nthe second {angle:.0f}° from the first"
            extra = [tw + Rw @ (100.0 * e) for e in np.eye(3)] + [tw]
        else:
            R_est, t_est = bl.touch_touch(cts, strategy)
            _hand_triad(ax, R_est, t_est)
            title = f"({'abc'[k]}) strategy {strategy} ({counts})\n" + _error_text(R_est, t_est, R, t)
        _finish(ax, title, [np.zeros(3), hand, (100, 100, 100), *extra])
    survey = rb.strategy1_survey()
    ax = fig.add_subplot(2, 2, 4)
    shares = pd.DataFrame({
        "sign rule": survey["kept_by_sign_rule"].value_counts(normalize=True),
        "sign + inside-corner\nrules": survey["kept_by_sign_and_corner_rules"].value_counts(normalize=True),
    }).fillna(0.0).sort_index()
    x = np.arange(len(shares.columns))
    bottom = np.zeros(len(x))
    for poses, row in shares.iterrows():
        ax.bar(x, row.values, bottom=bottom, width=0.5, color=FORCE if poses == 1 else GHOST,
               label="only the true pose left" if poses == 1 else f"{poses} poses left")
        for xi, b, v in zip(x, bottom, row.values):
            ax.text(xi, b + v / 2, f"{v:.0%}", ha="center", va="center", fontsize=8, color="white")
        bottom += row.values
    ax.set_xticks(x, shares.columns)
    ax.set_ylabel("share of random 2 + 2 + 2 layouts")
    ax.set_title(f"(d) strategy 1 over {len(survey)} random layouts (extension);\n"
                 f"8 real solutions in {np.mean(survey['real_solutions'] == 8):.0%} of them", fontsize=8)
    ax.legend(loc="upper center", ncols=2, fontsize=7)
    ax.set_ylim(0, 1.15)
    fig.tight_layout()
    return fig, {"strategy1_survey_shares": shares.rename_axis("poses_left").reset_index()}


@figure("bil-one-pair", title="One reading pair leaves a spin and a slide (after Figs. 4.4 and 4.5)",
        caption="Drawn in hand coordinates. Every table frame drawn (orange; the labelled one is the true pose) reads the single contact force f1 "
                "(green; its line of action through the table origin dashed) exactly as the true one does: (a) the "
                "triad spun about f1 — Eqs. 4.35–4.37 hold for each; (b) the frame slid along the line l — Eq. 4.2 "
                "holds for each (the table records the residuals). A second, independent reading removes both "
                "(Fig. 4.6b: Kutzbach F = −2; rank of the constraint wrenches: mobility 0).",
        data={"pham1979/bilateral.toml": ["figure_layout"]})
def bil_one_pair():
    R, t, _ = _layout()
    t = t / 2  # bring the table nearer the hand for the drawing
    f = np.array([10.0, -25.0, -60.0])
    f1, m1, f2, m2 = bl.synthetic_force_pair(R, t, f, R @ np.array([60.0, 40.0, 0.0]) + t)
    spins, slides = np.linspace(0, 2 * np.pi, 5)[:-1], np.array([0.0, -80.0, -40.0, 40.0, 80.0])
    rotations, translations = bl.poses_consistent_with_one_pair(R, t, f1, spins, slides)
    fig = plt.figure(figsize=(8.0, 4.2))
    u = f1 / np.linalg.norm(f1)
    rows = []
    for k, (title, frames) in enumerate((
            ("(a) the table triad spun about f1 (Fig. 4.4)", [(Rs, t) for Rs in rotations]),
            ("(b) the table frame slid along l (Fig. 4.5)", [(R, ts) for ts in translations]))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.plot(*np.transpose([t - 110 * u, t + 110 * u]), color=FORCE, ls="--", lw=0.8)
        ax.quiver(*t, *(0.8 * f), color=FORCE, lw=1.5, arrow_length_ratio=0.2)
        ax.text(*(t + 0.8 * f), " f1", color=FORCE, fontsize=8)
        for n, (Rs, ts) in enumerate(frames):  # the first is the true pose
            _triad(ax, Rs, ts, TABLE, "2" if n == 0 else None, length=25.0, alpha=1.0 if n == 0 else 0.45)
            if k == 0:
                rows.append({"panel": "a", "equations": "4.35-4.37", "unit": "N",
                             "residual": float(np.abs(Rs.T @ f1 + f2).max())})
            else:
                rows.append({"panel": "b", "equations": "4.2", "unit": "N·mm",
                             "residual": float(np.abs(m1 + Rs @ m2 - np.cross(ts, f1)).max())})
        _triad(ax, np.eye(3), np.zeros(3), HAND, "1")
        _finish(ax, title, [np.zeros(3), t - 110 * u, t + 110 * u])
        ax.view_init(elev=20, azim=-60)
        for axis, name in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), ("x1", "y1", "z1")):
            axis(f"{name} (mm)", fontsize=7, labelpad=-6)
    fig.tight_layout()
    return fig, {"residuals": pd.DataFrame(rows)}


@figure("bil-noise", title="Recovered pose error against sensor noise, every technique (extension)",
        caption="Labelled extension (the thesis has no error analysis). Median (line) and interquartile range "
                "(band) over 200 random poses and layouts per noise level of the rotation error (angle of R̂Rᵀ) and "
                "the translation error |t̂ − t|, for noise a fraction η of full scale: forces σ = η·10 N, moments "
                "σ = η·10 N·100 mm, touch positions σ = η·100 mm. Every estimator is the thesis' closed form with "
                "its consistency check off; force–force also with the least-squares (SVD) extension. All errors "
                "grow linearly with η; touch–touch is the most sensitive because its plane normals come from "
                "contacts a few tens of mm apart. Draws on which the noise makes an estimator refuse the data "
                "(nearly collinear touch–touch contacts) are left out; the table counts the trials kept.",
        data={"pham1979/bilateral.toml": ["corner", "noise"]})
def bil_noise():
    study = rb.noise_study()
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.8), sharex=True)
    stats = study.groupby(["technique", "noise"]).agg(
        rotation_median=("rotation_error_rad", "median"),
        rotation_q1=("rotation_error_rad", lambda s: s.quantile(0.25)),
        rotation_q3=("rotation_error_rad", lambda s: s.quantile(0.75)),
        translation_median=("translation_error_mm", "median"),
        translation_q1=("translation_error_mm", lambda s: s.quantile(0.25)),
        translation_q3=("translation_error_mm", lambda s: s.quantile(0.75)),
        trials=("trial", "size")).reset_index()
    for name, group in stats.groupby("technique", sort=False):
        for ax, what in zip(axes, ("rotation", "translation")):
            line, = ax.plot(group["noise"], group[f"{what}_median"], marker="o", ms=3, label=name,
                            ls="--" if "least squares" in name else "-")
            ax.fill_between(group["noise"], group[f"{what}_q1"], group[f"{what}_q3"], color=line.get_color(),
                            alpha=0.15, lw=0)
    for ax, label in zip(axes, ("rotation error (rad)", "translation error (mm)")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("sensor noise η (fraction of full scale)")
        ax.set_ylabel(label)
    axes[0].legend(fontsize=6.5, loc="upper left")
    fig.tight_layout()
    return fig, {"noise_sensitivity": stats}
