"""EXTENSION figures: the §VII design driving the Fig. 7 workpiece into its fixture in Drake (:mod:`forceasm.sims.fixture`).

All come from the golden run and the reduced Monte Carlo of ``make reproduce``
(``python -m forceasm.sims.fixture --sweep`` runs the long one). Solid lines are Drake, dashed
ones the quasi-static model of :mod:`forceasm.quasistatic` from the same poses.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from forceasm import data, quasistatic
from forceasm.conventions import rotation_center
from forceasm.registry import figure
from papers.schimmels1992 import recipes_drake as rd

DATA = ["schimmels1992/drake_fixture.toml", "schimmels1992/fixture.toml"]
FIXEL_COLORS = ("#0072B2", "#D55E00", "#009E73")
_NOTE = ("EXTENSION (the paper has no simulation). Workpiece outline, mass, contact stiffness and time step are "
         "our choices (data files below); lengths in the fixture's unit (= 1 m in Drake), forces in its unit (= 1 N).")


def _centres(twists: np.ndarray) -> np.ndarray:
    """Instantaneous rotation centres (k, 2) of world-origin twists; NaN for (near) translations and rest."""
    out = np.full((len(twists), 2), np.nan)
    scale = np.linalg.norm(twists, axis=1)
    for k, t in enumerate(twists):
        if scale[k] > 1e-3 and abs(t[2]) > 1e-3 * scale[k]:
            out[k] = rotation_center(t)[0]
    return out


def _magnitude_axis(ax, magnitudes):
    """Log x axis with a plain tick at each swept magnitude."""
    ax.set_xscale("log")
    ax.set_xticks(list(magnitudes), [f"{m:g}" for m in magnitudes])
    ax.minorticks_off()
    ax.set_xlim(min(magnitudes) / 1.4, max(magnitudes) * 1.4)


def _qs_twists(fixture, history) -> np.ndarray:
    """World-origin twists ``v0 + A W(q) φ`` of each recorded quasi-static step (first trial)."""
    poses, forces = history["poses"][1:, 0], history["forces"][1:, 0]
    W = quasistatic.wrench_matrices(fixture, poses)
    return fixture.v0 + ((fixture.A @ W) @ forces[..., None])[..., 0]


def _draw_fixture(ax, fixture, pose=(0.0, 0.0, 0.0), **style):
    """The workpiece outline at ``pose`` (x, y, θ)."""
    x, y, th = pose
    c, s = np.cos(th), np.sin(th)
    V = fixture.outline @ np.array([[c, s], [-s, c]]) + [x, y]
    V = np.vstack([V, V[:1]])
    ax.plot(V[:, 0], V[:, 1], **style)


@figure("drake-1", title="EXTENSION: paths and rotation centres of the §VII insertion (Drake vs quasi-static)",
        caption="(a) The Fig. 7 workpiece (chosen outline) at the initial pose of the golden run (grey) and mated "
                "(black), with the fixels (numbered dots). (b) Path of the body point at the fixture origin into "
                "the mated pose (+) for the golden run (thick) and the first six errors of size 0.1 of the reduced "
                "sweep: Drake solid, quasi-static dashed. (c) The workpiece's instantaneous rotation centre during "
                "the golden run: Drake (dots coloured by time) against the quasi-static model (line), which moves "
                "from the centre of v0 in free motion to the centres of the states {2} and {2, 3}; at full contact "
                "the part stops. " + _NOTE, data=DATA,
        claims=["EXT-drake-golden-inserted", "EXT-drake-golden-order", "EXT-drake-golden-times"])
def drake_rotation_centres():
    fixture = quasistatic.example_fixture()
    run, ref = rd.golden_run(), rd.golden_reference()
    frame, results = rd.sweep_with_traces()
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(13, 4.4), gridspec_kw={"width_ratios": [1, 1, 1.2]})
    _draw_fixture(ax, fixture, rd.golden_pose(), color="0.6", lw=1.0, label="initial (golden)")
    _draw_fixture(ax, fixture, color="k", lw=1.2, label="mated, q*")
    for i, p in enumerate(fixture.fixel_points):
        ax.plot(*p, "o", color=FIXEL_COLORS[i], ms=6, zorder=5)
        ax.annotate(f"{i + 1}", p, textcoords="offset points", xytext=(-10, 4), color=FIXEL_COLORS[i])
    ax.set_aspect("equal")
    ax.set_xlim(-0.6, 4.6)
    ax.set_ylim(-0.6, 4.6)
    ax.set_xlabel("x (length unit)")
    ax.set_ylabel("y (length unit)")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title("(a) workpiece and fixels", fontsize=9)

    rows = []
    picked = [k for k, m in enumerate(frame["magnitude"]) if m == 0.1][:6]
    for k in picked:
        res = results[k]
        trial_pose = tuple(frame.loc[k, ["x", "y", "theta"]])
        qs = quasistatic.simulate_insertion(fixture, [trial_pose], dt=1e-3, record=True)
        bx.plot(res.trace["pose"][:, 0], res.trace["pose"][:, 1], "-", color="0.35", lw=0.9)
        bx.plot(qs.history["poses"][:, 0, 0], qs.history["poses"][:, 0, 1], "--", color="C1", lw=0.9)
        rows += [{"run": res.label, "model": "drake", "t_s": t, "x": p[0], "y": p[1]}
                 for t, p in zip(res.trace["time_s"], res.trace["pose"])]
    bx.plot(run.trace["pose"][:, 0], run.trace["pose"][:, 1], "-", color="k", lw=2.0, label="Drake")
    bx.plot(ref.history["poses"][:, 0, 0], ref.history["poses"][:, 0, 1], "--", color="C1", lw=1.4,
            label="quasi-static")
    bx.plot(0, 0, "k+", ms=12, mew=1.5)
    bx.set_aspect("equal", adjustable="datalim")
    bx.set_xlabel("x (length unit)")
    bx.set_ylabel("y (length unit)")
    bx.legend(fontsize=7, loc="best")
    bx.set_title("(b) paths of the origin point into q*", fontsize=9)

    drake_c = _centres(run.trace["twist"])
    qs_c = _centres(_qs_twists(fixture, ref.history))
    cx.plot(qs_c[:, 0], qs_c[:, 1], "-", color="C1", lw=3, alpha=0.6, label="quasi-static")
    points = cx.scatter(drake_c[:, 0], drake_c[:, 1], c=run.trace["time_s"] * 1e3, s=12, cmap="viridis",
                        zorder=3, label="Drake")
    fig.colorbar(points, ax=cx, label="time (ms)")
    contacts = ref.history["forces"][1:, 0] > 0
    for state in np.unique(contacts, axis=0):
        steps = np.flatnonzero(np.all(contacts == state, axis=1) & np.isfinite(qs_c[:, 0]))
        if steps.size >= 3:          # label each contact state where it lasts (not the step that makes a contact)
            name = "free (v0)" if not state.any() else "{" + ", ".join(str(i + 1) for i in np.flatnonzero(state)) + "}"
            cx.annotate(name, qs_c[steps[steps.size // 2]], textcoords="offset points", xytext=(8, 6), fontsize=8)
    cx.set_aspect("equal", adjustable="datalim")
    cx.set_xlabel("x (length unit)")
    cx.set_ylabel("y (length unit)")
    cx.legend(fontsize=7, loc="lower left")
    cx.set_title("(c) instantaneous rotation centre, golden run", fontsize=9)
    fig.tight_layout()
    rows += [{"run": "golden", "model": "drake", "t_s": t, "x": p[0], "y": p[1], "centre_x": c[0], "centre_y": c[1]}
             for t, p, c in zip(run.trace["time_s"], run.trace["pose"], drake_c)]
    rows += [{"run": "golden", "model": "quasistatic", "t_s": t, "x": p[0], "y": p[1], "centre_x": c[0],
              "centre_y": c[1]} for t, p, c in zip(ref.history["time"][1:], ref.history["poses"][1:, 0], qs_c)]
    return fig, {"paths_and_centres": pd.DataFrame(rows)}


@figure("drake-2", title="EXTENSION: success and agreement with the quasi-static model against misalignment (Drake)",
        caption="(a) Success rate of the §VII law in Drake (valid runs; penetration below the stated bound) and "
                "in the quasi-static model, for random errors of the initial-error space (Eq. 7, d = −B_v λ, "
                "λ_i ~ Exp(1)) scaled to ‖d‖ = 0.03 … 0.6 length units; 6 trials per size in `make reproduce`. "
                "(b) Largest difference of a first contact time between Drake and the quasi-static model for "
                "each trial (dots) against the stated tolerance (line, 3 lag times), and the fraction of trials "
                "that agree in outcome, contact order, contact times and final forces. " + _NOTE, data=DATA,
        claims=["EXT-drake-sweep-*"])
def drake_success_vs_misalignment():
    frame = rd.sweep()
    table = rd.success_by_magnitude()
    tol = data.value(rd.DRAKE, "contact_time_tolerance")
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.8))
    ax.plot(table["magnitude"], table["drake_success"], "o-", color="k", label="Drake")
    ax.plot(table["magnitude"], table["quasistatic_success"], "s--", color="C1", mfc="none", ms=11,
            label="quasi-static")
    for _, row in table.iterrows():
        ax.annotate(f"{int(row['inserted'])}/{int(row['valid'])}", (row["magnitude"], row["drake_success"]),
                    textcoords="offset points", xytext=(0, -14), ha="center", fontsize=7)
    _magnitude_axis(ax, table["magnitude"])
    ax.set_ylim(-0.05, 1.1)
    ax.set_xlabel("misalignment ‖d‖ (length unit)")
    ax.set_ylabel("success rate")
    ax.set_title("(a) success against misalignment size", fontsize=9)
    ax.legend(fontsize=8, loc="lower left")
    jitter = np.random.default_rng(0).uniform(0.93, 1.07, len(frame))
    bx.scatter(frame["magnitude"] * jitter, frame["max_contact_time_diff_s"] * 1e3, s=12, color="k")
    bx.axhline(tol * 1e3, color="C3", lw=1, ls=":", label=f"tolerance {tol * 1e3:g} ms")
    agreement = frame.groupby("magnitude")["agrees"].mean()
    for mag, frac in agreement.items():
        bx.annotate(f"{100 * frac:.0f} % agree", (mag, tol * 1e3), textcoords="offset points", xytext=(0, 6),
                    ha="center", fontsize=7)
    _magnitude_axis(bx, table["magnitude"])
    bx.set_ylim(0, tol * 1e3 * 1.4)
    bx.set_xlabel("misalignment ‖d‖ (length unit)")
    bx.set_ylabel("max |t_Drake − t_quasi-static| (ms)")
    bx.set_title("(b) first-contact times, Drake vs quasi-static", fontsize=9)
    bx.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    return fig, {"success": table, "trials": frame}


@figure("drake-3", title="EXTENSION: contact forces of the golden §VII insertion (Drake vs quasi-static)",
        caption="Normal force of each fixel on the workpiece from the golden misalignment (first-order gaps "
                "0.03, 0.01, 0.02, so fixels 2, 3, 1 touch at ≈ 10, 20, 30 ms): Drake (solid) and the "
                "quasi-static model (dashed). To first order every made contact carries h = 1 (Eq. 61) in every "
                "contact state; at this finite error (θ ≈ −0.05 rad) W(q) differs from W and both models give "
                "0.7–1.03 in the states {2} and {2, 3}, reaching 1 at q*. Drake adds impact transients (the "
                "part's small mass meeting a stiff contact; sampled every 1 ms) and settles to the same forces "
                "(b). " + _NOTE, data={"schimmels1992/drake_fixture.toml": ["time_step", "lag_time", "contact_stiffness",
                                                                            "hunt_crossley_dissipation", "stiction_tolerance",
                                                                            "fixel_radius", "face_thickness", "face_height",
                                                                            "contact_force_threshold", "rest_speed_fraction",
                                                                            "max_time", "penetration_bound", "trace_period",
                                                                            "golden_initial_gaps", "settle_time"],
                                       "schimmels1992/fixture.toml": ["workpiece_vertices", "fixel_points",
                                                                      "fixel_normals"]},
        claims=["EXT-drake-golden-forces*"])
def drake_force_traces():
    run, ref = rd.golden_run(), rd.golden_reference()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.6), gridspec_kw={"width_ratios": [2, 1]})
    for a in (ax, bx):
        for i in range(3):
            a.plot(run.trace["time_s"] * 1e3, run.trace["normal_N"][:, i], "-", color=FIXEL_COLORS[i],
                   lw=1.3, label=f"fixel {i + 1}, Drake")
            a.plot(ref.history["time"] * 1e3, ref.history["forces"][:, 0, i], "--", color=FIXEL_COLORS[i],
                   lw=1.0, label=f"fixel {i + 1}, quasi-static")
        a.axhline(1.0, color="0.5", lw=0.6, ls=":")
        a.set_xlabel("time (ms)")
    ax.set_ylabel("normal force (force unit)")
    ax.set_xlim(0, run.simulated_s * 1e3)
    ax.legend(fontsize=7, ncol=2, loc="upper left")
    ax.set_title("(a) whole run", fontsize=9)
    bx.set_ylim(0.9, 1.1)
    bx.set_xlim(run.simulated_s * 1e3 - 8, run.simulated_s * 1e3)
    bx.set_title("(b) settled forces, zoomed", fontsize=9)
    fig.tight_layout()
    rows = pd.DataFrame({"t_s": run.trace["time_s"],
                         **{f"drake_f{i + 1}": run.trace["normal_N"][:, i] for i in range(3)}})
    qs = pd.DataFrame({"t_s": ref.history["time"], **{f"qs_f{i + 1}": ref.history["forces"][:, 0, i] for i in range(3)}})
    return fig, {"drake_forces": rows, "quasistatic_forces": qs}
