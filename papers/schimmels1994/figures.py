"""Figures of Schimmels & Peshkin (1994): Figs. 1–3 regenerated, plus two figures of ours.

Figs. 1–3 draw each sub-cone ``{i}L {i}a ≤ 0`` of the §4.1 fixture (μ = 0.25) in the
fixture plane: a point ``c`` of the plane ``{i}a₃ = ±1`` stands for the rotation
about ``c`` (counter-clockwise for +1, clockwise for −1), and each condition is the
line of action of one friction-cone edge wrench.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.patches import Polygon

from forceasm import data
from forceasm import friction as fr
from forceasm.conventions import rotation_center
from forceasm.registry import figure
from papers.schimmels1994 import recipes

EX2_FILES = ["schimmels1994/example2.toml"]
REGION_STYLE = {1.0: ("#0072B2", "//", "a₃ = +1 (CCW rotations)"), -1.0: ("#D55E00", "\\\\", "a₃ = −1 (CW rotations)")}
FIXEL_COLOURS = ["#009E73", "#CC79A7", "#E69F00"]


def _line_of_action(wrench: np.ndarray, window) -> np.ndarray:
    """Two far points of the line ``c × f = τ`` of a planar wrench ``(f_x, f_y, τ)``."""
    f, tau = wrench[:2], wrench[2]
    base = np.array([f[1], -f[0]]) * tau / (f @ f)
    span = 4 * max(np.ptp(window[0]), np.ptp(window[1]))
    u = f / np.linalg.norm(f)
    return np.array([base - span * u, base + span * u])


def _subcone_figure(i: int):
    W, W_hat, mu = recipes.example2()
    d = data.load(EX2_FILES[0])
    window = np.array(d["plot_window"], dtype=float)
    L = fr.subspace_conditions(W, W_hat, mu, i)
    W_minus, W_plus = fr.friction_edges(W, W_hat, mu)
    fig, ax = plt.subplots(figsize=(6.0, 6.4))
    region_rows = []
    for omega, (colour, hatch, label) in REGION_STYLE.items():
        poly = fr.cross_section(L, omega, window)
        if len(poly) >= 3:
            ax.add_patch(Polygon(poly, closed=True, facecolor=colour, alpha=0.25, hatch=hatch,
                                 edgecolor=colour, linewidth=0.8, label=f"cone interior, {label}"))
        for k, (x, y) in enumerate(poly):
            region_rows.append({"a3": omega, "vertex": k, "x": x, "y": y})
    # workpiece outline and fixels
    outline = np.array(d["workpiece_outline"])
    ax.add_patch(Polygon(outline, closed=True, fill=False, edgecolor="0.35", linewidth=1.2, label="workpiece (chosen)"))
    points, normals = np.array(d["contact_points"]), np.array(d["inward_normals"])
    for j in range(3):
        lw, ls = (1.6, "-") if j == i else (1.0, "--")
        for sign, edges in (("−", W_minus), ("+", W_plus)):
            seg = _line_of_action(edges[:, j], window)
            ax.plot(seg[:, 0], seg[:, 1], ls, color=FIXEL_COLOURS[j], lw=lw,
                    label=f"fixel {j + 1} friction edges" if sign == "−" else None)
        ax.plot(*points[j], "s", color=FIXEL_COLOURS[j], ms=6, mec="k")
        ax.annotate("", xy=points[j] + 0.7 * normals[j], xytext=points[j],
                    arrowprops=dict(arrowstyle="->", color=FIXEL_COLOURS[j], lw=1.4))
        ax.annotate(f"fixel {j + 1}", points[j], xytext=(-34, -12), textcoords="offset points", fontsize=8)
    # labelled edge centres (paper order)
    edge_rows = []
    B = recipes.example2_printed_edges(i)
    for k, b in enumerate(B.T):
        centre, sense = rotation_center(b)
        name = f"$^{{{i + 1}}}b_{{a{k + 1}}}$"
        if centre is None:
            direction = b[:2] / np.linalg.norm(b[:2])
            ax.text(0.02, 0.02, f"{name}: translation along ({direction[0]:.3f}, {direction[1]:.3f}),\n"
                    "meets neither a₃ = ±1 plane (not drawn)", transform=ax.transAxes, fontsize=8, va="bottom")
            edge_rows.append({"edge": k + 1, "a1": b[0], "a2": b[1], "a3": b[2], "sense": sense, "x": np.nan, "y": np.nan})
            continue
        ax.plot(*centre, "o", color="k", ms=4)
        # alternate label sides so that neighbouring centres (e.g. b_a1, b_a2 of Fig. 1) stay readable
        offset = (5, 4) if k % 2 == 0 else (6, -13)
        ax.annotate(name, centre, xytext=offset, textcoords="offset points", fontsize=10)
        edge_rows.append({"edge": k + 1, "a1": b[0], "a2": b[1], "a3": b[2], "sense": sense, "x": centre[0], "y": centre[1]})
    ax.set_xlim(*window[0])
    ax.set_ylim(*window[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (rotation-centre coordinate)")
    ax.set_ylabel("y")
    ax.set_title(f"Fig. {i + 1} — sub-cone of $^{{{i + 1}}}a$ at μ = {mu:g}")
    ax.legend(loc="upper left", fontsize=7)
    return fig, {"regions": pd.DataFrame(region_rows), "edges": pd.DataFrame(edge_rows)}


@figure("fig1", title="Fig. 1 — planar representation of the cone of {1}a (μ = 0.25)",
        caption="Rotation centres c of the twists (a₁, a₂, a₃) = (ω c_y, −ω c_x, ω) in the cone {1}L {1}a ≤ 0 of the "
                "§4.1 fixture (reconstructed). Blue, upper right: a₃ = +1 (CCW); orange, lower left: a₃ = −1 (CW), "
                "unbounded. Solid lines: fixel-1 friction-edge lines of action; dashed: fixels 2 and 3. Dots: the "
                "edges of Eq. (27); {1}b_a4 is a translation and is not drawn.",
        data=EX2_FILES,
        claims=["Ex2-Ba1"])
def fig1():
    return _subcone_figure(0)


@figure("fig2", title="Fig. 2 — planar representation of the cone of {2}a (μ = 0.25)",
        caption="As Fig. 1 for the cone of {2}a: only the a₃ = −1 (CW) plane meets it, in the small triangle "
                "spanned by the edges of Eq. (28). It shrinks to a point at μ* = 0.4718, where the three "
                "limiting friction-edge lines become concurrent.",
        data=EX2_FILES,
        claims=["Ex2-Ba2"])
def fig2():
    return _subcone_figure(1)


@figure("fig3", title="Fig. 3 — planar representation of the cone of {3}a (μ = 0.25)",
        caption="As Fig. 1 for the cone of {3}a: only the a₃ = +1 (CCW) plane meets it, in the pentagon spanned "
                "by the edges of Eq. (29). Solid lines: fixel-3 friction edges.",
        data=EX2_FILES,
        claims=["Ex2-Ba3"])
def fig3():
    return _subcone_figure(2)


@figure("fig_mu_sweep", title="Edge count of each sub-cone and dominance margin against μ (Example 2; ours)",
        caption="Top: number of edges of the cones of {1}a, {2}a, {3}a of the §4.1 fixture. The {2} cone keeps "
                "3 edges until it collapses at μ* = (√19 − 2)/5 (Eq. 4); above μ* no basis exists. Bottom: the "
                "largest smallest-row dominance margin of sym(P) (Eq. 24) over the basis, from the LP of §3.3 "
                "(Σα = 1, basis scaled to min {i}L b = −1). It reaches zero at μ_dom = 0.4281 < μ*: the paper's "
                "dominance recipe cannot design a law in μ_dom ≤ μ < μ*. Green (extension): the largest smallest "
                "eigenvalue of sym(P), which stays positive up to μ*: a PD combination exists there (result 2 "
                "of §4).",
        data={"schimmels1994/example2.toml": ["contact_points", "inward_normals", "tangent_rotation"],
              "schimmels1994/design.toml": ["design_friction", "sweep_mu"]},
        claims=["Ex2-edge-counts", "Ex2-counts-*", "Ex2-mu-star", "Ex2-limiting-edges", "Ex2-mu-dom"])
def fig_mu_sweep():
    W, W_hat, _ = recipes.example2()
    start, stop, points = data.value("schimmels1994/design.toml", "sweep_mu")
    mus = np.linspace(start, stop, int(points))
    mu_star, mu_dom = recipes.ex2_mu_star(), recipes.ex2_mu_dom()
    rows = []
    for k, mu in enumerate(mus):
        n_edges = [len(e) for e in fr.subspace_edges(W, W_hat, mu)]
        margin = recipes.dominance_margin_at(mu) if mu < mu_star else np.nan
        # the exact PD test is slower: every 4th point suffices for its smooth curve
        eig = recipes.max_min_eigenvalue_at(mu).margin if mu < mu_star and k % 4 == 0 else np.nan
        rows.append({"mu": mu, "edges_1": n_edges[0], "edges_2": n_edges[1], "edges_3": n_edges[2],
                     "dominance_margin": margin, "max_min_eigenvalue": eig})
    near = mu_star * (1 - 1e-3)
    rows.append({"mu": near, "edges_1": np.nan, "edges_2": np.nan, "edges_3": np.nan,
                 "dominance_margin": recipes.dominance_margin_at(near),
                 "max_min_eigenvalue": recipes.max_min_eigenvalue_at(near).margin})
    frame = pd.DataFrame(rows).sort_values("mu", ignore_index=True)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.0, 5.6), sharex=True)
    counts = frame.dropna(subset=["edges_1"])
    for k, (style, colour) in enumerate(zip(("-", "--", ":"), FIXEL_COLOURS)):
        top.step(counts.mu, counts[f"edges_{k + 1}"] + 0.04 * (k - 1), style, where="mid", color=colour,
                 label=f"cone of $^{{{k + 1}}}a$")
    top.set_ylabel("edges of the sub-cone")
    top.set_ylim(-0.3, 6.3)
    top.legend(loc="lower left")
    bottom.plot(frame.mu, frame.dominance_margin, color="k", label="best dominance margin of sym(P) (LP, §3.3)")
    eig = frame.dropna(subset=["max_min_eigenvalue"])
    bottom.plot(eig.mu, eig.max_min_eigenvalue, "o-", color="#009E73", ms=3,
                label="best λ_min of sym(P) (exact PD test, ours)")
    bottom.axhline(0.0, color="0.5", lw=0.8)
    bottom.set_ylabel("margin (Σα = 1)")
    bottom.set_xlabel("friction coefficient μ")
    for ax in (top, bottom):
        ax.axvline(mu_dom, color="#D55E00", ls="--", lw=1)
        ax.axvline(mu_star, color="#0072B2", ls="-", lw=1)
        ax.axvline(0.25, color="0.5", ls=":", lw=1)
    bottom.text(mu_dom, bottom.get_ylim()[1], f" μ_dom = {mu_dom:.4f}", color="#D55E00", ha="right", va="top", rotation=90)
    bottom.text(mu_star, bottom.get_ylim()[1], f" μ* = {mu_star:.4f}", color="#0072B2", ha="left", va="top", rotation=90)
    top.text(0.25, 5.5, "paper's μ = 0.25", color="0.4", ha="center", fontsize=8, backgroundcolor="white")
    bottom.legend(loc="lower left")
    fig.suptitle("Example 2 (§4.1 fixture): sub-cone edges and design margins against μ")
    return fig, {"sweep": frame}


@figure("fig_success", title="Extension — insertion success of a law designed at μ = 0.25, tried at μ from 0 to 0.5",
        caption="Linearised quasi-static insertion (not in the paper): the §4.1 fixture, v0 = B_v·1 and the "
                "dominance-LP design A at μ = 0.25, from random initial gaps (exponential, some fixels already "
                "touching, seed 0). Stacked: fraction of trials by outcome. Grey band: μ where the design passes "
                "the necessary-and-sufficient conditions of App. A; there every trial assembles. Failures are "
                "contact states with no consistent Coulomb motion (wedging). Diamonds: assembled fraction of the "
                "finite-motion time-stepping model of the 1992 simulation (forceasm.quasistatic) with Coulomb "
                "friction added, from detaching misalignments of size 0.03 on the chosen rectangular workpiece.",
        data={"schimmels1994/example2.toml": ["contact_points", "inward_normals", "tangent_rotation",
                                              "workpiece_outline"],
              "schimmels1994/design.toml": ["nominal_rates", "design_friction", "design_method"],
              "schimmels1994/simulation.toml": ["trials", "test_mu", "initial_gap_scale",
                                                "initial_contact_probability", "seed", "finite_trials", "finite_mu",
                                                "finite_misalignment", "finite_dt", "finite_max_time"]})
def fig_success():
    frame = recipes.success_rate_sweep()
    limit = recipes.ns_limit_of_design()
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    bottom = np.zeros(len(frame))
    colours = {"assembled": "#009E73", "jammed": "#E69F00", "no_consistent_motion": "#D55E00",
               "lost_contact": "#CC79A7", "drifting": "#56B4E9"}
    width = np.diff(frame.mu).min() * 0.9
    for outcome in fr.OUTCOMES:
        share = frame[outcome].to_numpy()
        if np.any(share > 0):
            ax.bar(frame.mu, share, width=width, bottom=bottom, color=colours[outcome], label=outcome.replace("_", " "))
            bottom += share
    ax.axvspan(frame.mu.min() - width, limit, color="0.85", zorder=0, label=f"App. A holds (μ ≤ {limit:.4f})")
    finite = recipes.finite_motion_sweep()
    ax.plot(finite.mu, finite.assembled, "kD", ms=5, label="assembled, finite-motion model (1992 simulation + Coulomb)")
    ax.axvline(0.25, color="0.3", ls=":", lw=1)
    ax.axvline(recipes.ex2_mu_star(), color="#0072B2", lw=1)
    ax.text(recipes.ex2_mu_star(), 1.02, "μ*", color="#0072B2", ha="center")
    ax.text(0.25, 1.02, "design μ", color="0.3", ha="center")
    ax.set_xlabel("true friction coefficient μ")
    ax.set_ylabel("fraction of trials")
    ax.set_ylim(0, 1.08)
    ax.legend(loc="lower left", fontsize=7)
    return fig, {"success": frame, "finite_motion": finite}
