"""EXTENSION figures: the spatial 3-2-1 fixture, its designs and their success against friction.

Beyond both papers (which work only planar examples). Data: ``recipes_321`` and the
committed Drake table ``data/schimmels1992/results/fixture_321_sweep.csv``.
"""

from __future__ import annotations

import itertools

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from forceasm import data
from forceasm.registry import figure
from papers.schimmels1992 import recipes_321 as r

DATA = ["schimmels1992/fixture_321.toml", "schimmels1992/drake_fixture_321.toml"]
_NOTE = ("EXTENSION (beyond both papers, which work only planar examples). Part, fixel layout, designs' ν and h, "
         "the Drake model and the misalignments are our choices (data files below).")
COLORS = {"1992": "#0072B2", "1994": "#D55E00"}


_LIMITS = np.array([[-1.0, 5.0], [-1.5, 4.5], [-1.0, 3.0]])


def _clipped(point, direction):
    """End points of the line ``point + s·direction`` inside the plotting box (3-D axes do not clip)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (_LIMITS[:, 0] - point) / direction
        b = (_LIMITS[:, 1] - point) / direction
    lo = np.nanmax(np.where(np.isfinite(a), np.minimum(a, b), -np.inf))
    hi = np.nanmin(np.where(np.isfinite(a), np.maximum(a, b), np.inf))
    return point + np.outer([lo, hi], direction)


def _box_edges(size):
    corners = np.array(list(itertools.product(*[(0.0, s) for s in size])))
    return [(a, b) for a, b in itertools.combinations(corners, 2) if np.sum(a != b) == 1]


@figure("F321-fixture", title="EXTENSION: the 3-2-1 fixture, the nominal twist and the basis screw axes",
        caption="The box part (4 × 3 × 2) at the mated pose with its six fixels (dots; arrows: the unit force each "
                "exerts, 1992 Eq. 2): 1–3 on the primary face z = 0, 4–5 on the secondary face y = 0, 6 on the "
                "tertiary face x = 0. Thick arrow: the designed nominal twist v0 = B_v·1 (1992 Eq. 59), a pure "
                "translation −(1, 1, 1) (its screw axis is at infinity: pitch ∞, along the arrow). Thin lines: the "
                "screw axes of the basis twists b_v1 … b_v5 (pitch 0 rotations, each approaching one fixel and "
                "reciprocal to the other five); b_v6 is a translation along −x. Star: the accommodation centre of A "
                "(the 3-D Eq. 62 point, where its force–rotation coupling is symmetric; no point decouples it). "
                + _NOTE, data={"schimmels1992/fixture_321.toml": ["box_size", "fixel_points", "fixel_normals",
                                                                  "fixel_tangents", "approach_rates", "contact_force"],
                               "schimmels1992/drake_fixture_321.toml": []},
        claims=["F321-W-*", "F321-accessible", "F321-D-rays", "F321-v0", "F321-basis-*", "F321-center", "F321-no-decoupling"])
def fixture_321():
    f = r.fixture()
    fig = plt.figure(figsize=(8.5, 7.0))
    ax = fig.add_subplot(projection="3d")
    for a, b in _box_edges(f.size):
        ax.plot(*np.array([a, b]).T, color="0.55", lw=0.9)
    ax.scatter(*f.points.T, color="k", s=30, depthshade=False)
    ax.quiver(*f.points.T, *(0.6 * f.normals).T, color="k", lw=1.0, arrow_length_ratio=0.3)
    for i, p in enumerate(f.points):
        ax.text(*(p - 0.45 * f.normals[i] + [0.3, 0.0, 0.0]), f"{i + 1}", fontsize=10, fontweight="bold", ha="center", va="center")
    v0, _ = r.design_1992()
    start = 0.5 * f.size - 1.2 * v0[:3] / np.linalg.norm(v0[:3])
    ax.quiver(*start, *(2.4 * v0[:3] / np.linalg.norm(v0[:3])), color="#CC0000", lw=2.5, arrow_length_ratio=0.15)
    ax.text(*(start + [0, 0, 0.25]), "v0 (translation)", color="#CC0000", fontsize=9)
    rows = []
    for i, s in enumerate(r.basis_screws()):
        if s.point is None:
            rows.append({"twist": f"b_v{i + 1}", "point_x": np.nan, "point_y": np.nan, "point_z": np.nan,
                         "dir_x": s.direction[0], "dir_y": s.direction[1], "dir_z": s.direction[2], "pitch": np.inf})
            continue
        line = _clipped(s.point, s.direction)
        ax.plot(*line.T, color=plt.cm.tab10(i), lw=1.2, label=f"axis of b_v{i + 1} (pitch {s.pitch:.0f})")
        rows.append({"twist": f"b_v{i + 1}", "point_x": s.point[0], "point_y": s.point[1], "point_z": s.point[2],
                     "dir_x": s.direction[0], "dir_y": s.direction[1], "dir_z": s.direction[2], "pitch": s.pitch})
    c = r.accommodation_center_point()
    ax.scatter(*c, marker="*", s=160, color="#009E73", depthshade=False, label="accommodation centre of A")
    ax.plot([], [], " ", label="b_v6: translation along −x")
    ax.set_xlim(*_LIMITS[0])
    ax.set_ylim(*_LIMITS[1])
    ax.set_zlim(*_LIMITS[2])
    ax.set_box_aspect(tuple(np.diff(_LIMITS, axis=1).ravel()))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.view_init(elev=20, azim=-52)
    ax.legend(fontsize=7, loc="upper left")
    return fig, {"basis_screws": pd.DataFrame(rows),
                 "fixels": pd.DataFrame(np.hstack([f.points, f.normals]),
                                        columns=["x", "y", "z", "n_x", "n_y", "n_z"]).assign(fixel=range(1, 7))}


@figure("F321-success", title="EXTENSION: success rate of the 3-2-1 designs against friction, Drake vs quasi-static",
        caption="Each point: k/n Drake insertions (free 6-DOF body, point contact, circular Coulomb cone) of 100 "
                "misalignments ‖d‖ = 0.1 drawn in the detaching cone (1992 Eq. 7), with its 95 % Wilson interval; "
                "band: the first-order quasi-static model from the same misalignments with the friction law of the "
                "circumscribed pyramid (solid edge: more friction than the circle) and of the inscribed one (dashed "
                "edge: less), which enclose Drake's circular cone. Blue: the frictionless 1992 equal-force design; orange: the 1994 design made "
                "at 0.5 μ*. Dotted: the friction each design provably tolerates (1994 App. A on the pyramid "
                "edges); dashed: μ* of the circumscribed (0.325) and inscribed (0.503) pyramids, which bracket the "
                "circular cone's. Table: python -m forceasm.sims.fixture_321 --sweep (committed, with its provenance). "
                + _NOTE, data=DATA,
        claims=["F321-drake-*", "F321-qs-*", "F321-1994-*", "F321-provable-friction"])
def success_321():
    t = r.sweep_table()
    provable = r.provable_friction()
    fig, ax = plt.subplots(figsize=(11, 4.6))
    for k, (design, rows) in enumerate(t.groupby(t["design"].astype(str), sort=True)):
        color = COLORS[design]
        x = rows["mu"].to_numpy() + (k - 0.5) * 0.006
        y = rows["drake_rate"].to_numpy()
        ax.errorbar(x, y, yerr=[y - rows["ci_low"], rows["ci_high"] - y], fmt="o", color=color, capsize=3,
                    label=f"{design} design, Drake k/n, 95 % Wilson")
        ax.fill_between(rows["mu"], rows["qs_rate"], rows["qs_inscribed_rate"], color=color, alpha=0.18, lw=0,
                        label=f"{design} design, first-order model\n(solid: circumscribed, dashed: inscribed pyramid)")
        ax.plot(rows["mu"], rows["qs_rate"], "-", color=color, alpha=0.7, lw=1.0)
        ax.plot(rows["mu"], rows["qs_inscribed_rate"], "--", color=color, alpha=0.7, lw=1.0)
        ax.axvline(provable[design], color=color, ls=":", lw=1.4)
        ax.text(provable[design], 0.62 + 0.08 * k, f" μ_NS = {provable[design]:.3f}", color=color, fontsize=8)
    for mu_star, name in ((r.mu_star_circumscribed(), "μ* circumscribed"), (r.mu_star_inscribed(), "μ* inscribed")):
        ax.axvline(mu_star, color="0.3", ls="--", lw=1.0)
        ax.text(mu_star, 0.86, f" {name}\n {mu_star:.3f}", fontsize=8, color="0.3")
    ax.set_xlabel("friction coefficient μ (Drake and model)")
    ax.set_ylabel("fraction assembled")
    ax.set_ylim(-0.05, 1.08)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.subplots_adjust(left=0.06, right=0.68, bottom=0.12, top=0.96)   # room for the legend on the right
    columns = ["design", "mu", "valid", "drake_inserted", "drake_rate", "ci_low", "ci_high", "drake_jammed",
               "drake_timeout", "drake_slid_off", "qs_assembled", "qs_rate", "qs_inscribed_assembled",
               "qs_inscribed_rate"]
    return fig, {"success": t[columns]}


@figure("F321-study", title="EXTENSION: μ* of the 3-2-1 fixture against its layout (1994 Eq. 4)",
        caption="μ* (circumscribed pyramid) when (a) the three primary fixels are shrunk toward the face centre "
                "(1 = the chosen triangle), (b) the tertiary fixel moves up the end face x = 0, (c) it moves across "
                "it (away from the secondary face y = 0). Open circle: the chosen layout. " + _NOTE, data={"schimmels1992/fixture_321.toml": ["box_size", "fixel_points", "fixel_normals",
                                                                                                                                              "fixel_tangents", "primary_spread_study",
                                                                                                                                              "tertiary_height_study", "tertiary_offset_study"],
                                                                                                           "schimmels1992/drake_fixture_321.toml": []},
        claims=["F321-mu-star*", "F321-study-*", "F321-G-shape"])
def study_321():
    d = data.load(r.FIXTURE)
    study = r.layout_study()
    chosen = np.array(d["fixel_points"])
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4), sharey=True)
    panels = [("spread", d["primary_spread_study"], 1.0, "primary spread (fraction)"),
              ("height", d["tertiary_height_study"], chosen[5, 2], "tertiary height z"),
              ("offset", d["tertiary_offset_study"], chosen[5, 1], "tertiary offset y")]
    rows = []
    for ax, (key, xs, x_chosen, label) in zip(axes, panels):
        ax.plot(xs, study[key], "o-", color="k")
        ax.plot([x_chosen], [study[key][list(xs).index(x_chosen)]], "o", ms=11, mfc="none", color="#D55E00")
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        rows += [{"study": key, "value": x, "mu_star": m} for x, m in zip(xs, study[key])]
    axes[0].set_ylabel("μ* (circumscribed pyramid)")
    fig.tight_layout()
    return fig, {"mu_star": pd.DataFrame(rows)}
