"""EXTENSION figures: the §VII design driving the Fig. 7 workpiece into its fixture in Drake (:mod:`sims.fixture`).

All come from the golden run and the reduced Monte Carlo of ``make reproduce``
(``python -m sims.fixture --sweep`` runs the long one). Solid lines are Drake, dashed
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


def _qs_twists(fixture, history) -> np.ndarray:
    """World-origin twists ``v0 + A W(q) φ`` of each recorded quasi-static step (first trial)."""
    poses, forces = history["poses"][1:, 0], history["forces"][1:, 0]
    W = quasistatic.wrench_matrices(fixture, poses)
    return fixture.v0 + ((fixture.A @ W) @ forces[..., None])[..., 0]


def _draw_fixture(ax, fixture, pose=(0.0, 0.0, 0.0), **style):
    x, y, th = pose
    c, s = np.cos(th), np.sin(th)
    V = fixture.outline @ np.array([[c, s], [-s, c]]) + [x, y]
    V = np.vstack([V, V[:1]])
    ax.plot(V[:, 0], V[:, 1], **style)


@figure("drake-1", title="EXTENSION: rotation centres and paths of the §VII insertion (Drake vs quasi-static)",
        caption="(a) The Fig. 7 workpiece (chosen outline) at its initial pose of the golden run (grey) and mated "
                "(black), the fixels (dots, numbered), and the path of the body point at the fixture origin for the "
                "golden run and for the first six misalignments of size 0.1 of the reduced sweep: Drake solid, "
                "quasi-static dashed. (b) The workpiece's instantaneous rotation centre during the golden run: "
                "Drake (dots coloured by time) jumps between the constant centres the quasi-static model gives "
                "in each contact state (crosses): free motion v0, fixel 2, fixels 2 + 3; at full contact the part "
                "stops. " + _NOTE, data=DATA)
def drake_rotation_centres():
    fixture = quasistatic.example_fixture()
    run, ref = rd.golden_run(), rd.golden_reference()
    frame = rd.sweep()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.6))
    _draw_fixture(ax, fixture, rd.golden_pose(), color="0.6", lw=1.0)
    _draw_fixture(ax, fixture, color="k", lw=1.2)
    for i, p in enumerate(fixture.fixel_points):
        ax.plot(*p, "o", color=FIXEL_COLORS[i], ms=6, zorder=5)
        ax.annotate(f"{i + 1}", p, textcoords="offset points", xytext=(-10, 4), color=FIXEL_COLORS[i])
    ax.plot(run.trace["pose"][:, 0], run.trace["pose"][:, 1], "-", color="k", lw=1.5, label="golden, Drake")
    ax.plot(ref.history["poses"][:, 0, 0], ref.history["poses"][:, 0, 1], "--", color="C1", lw=1.2,
            label="golden, quasi-static")
    rows = []
    sample = frame[frame["magnitude"] == 0.1].head(6)
    for _, row in sample.iterrows():
        from sims import fixture as sim

        trial = sim.Trial(fixture, (row["x"], row["y"], row["theta"]))
        res = sim.run_trial(trial, sim.settings_from_data(sim.DATA_1992), keep_trace=True)
        qs = quasistatic.simulate_insertion(fixture, [trial.initial_pose], dt=1e-3, record=True)
        ax.plot(res.trace["pose"][:, 0], res.trace["pose"][:, 1], "-", color="0.3", lw=0.8)
        ax.plot(qs.history["poses"][:, 0, 0], qs.history["poses"][:, 0, 1], "--", color="C1", lw=0.8)
        rows += [{"run": f"m0.1-{row['trial']}", "model": "drake", "t_s": t, "x": p[0], "y": p[1]}
                 for t, p in zip(res.trace["time_s"], res.trace["pose"])]
    ax.set_aspect("equal")
    ax.set_xlim(-0.6, 4.6)
    ax.set_ylim(-0.6, 4.6)
    ax.set_xlabel("x (length unit)")
    ax.set_ylabel("y (length unit)")
    ax.set_title("(a) part outline and paths of the origin point", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    inset = ax.inset_axes([0.52, 0.3, 0.45, 0.4])
    inset.plot(run.trace["pose"][:, 0], run.trace["pose"][:, 1], "-", color="k", lw=1.5)
    inset.plot(ref.history["poses"][:, 0, 0], ref.history["poses"][:, 0, 1], "--", color="C1", lw=1.2)
    inset.plot(0, 0, "k+")
    inset.tick_params(labelsize=6)
    inset.set_title("golden path, zoomed", fontsize=6)

    drake_c = _centres(run.trace["twist"])
    qs_tw = _qs_twists(fixture, ref.history)
    qs_c = _centres(qs_tw)
    points = bx.scatter(drake_c[:, 0], drake_c[:, 1], c=run.trace["time_s"] * 1e3, s=10, cmap="viridis",
                        label="Drake (colour: time, ms)")
    fig.colorbar(points, ax=bx, label="time (ms)")
    states = np.unique(np.round(qs_c[np.isfinite(qs_c[:, 0])], 6), axis=0)
    bx.plot(states[:, 0], states[:, 1], "x", color="C3", ms=10, mew=2, label="quasi-static, per contact state")
    for p in states:
        bx.annotate(f"({p[0]:.2f}, {p[1]:.2f})", p, textcoords="offset points", xytext=(6, -10), fontsize=7)
    _draw_fixture(bx, fixture, color="0.7", lw=0.8)
    bx.set_aspect("equal")
    bx.set_xlabel("x (length unit)")
    bx.set_ylabel("y (length unit)")
    bx.set_title("(b) instantaneous rotation centre, golden run", fontsize=9)
    bx.legend(fontsize=7, loc="lower left")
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
                "that agree in outcome, contact order, contact times and final forces. " + _NOTE, data=DATA)
def drake_success_vs_misalignment():
    frame = rd.sweep()
    table = rd.success_by_magnitude()
    tol = data.value(rd.DRAKE, "contact_time_tolerance")
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.8))
    ax.plot(table["magnitude"], table["drake_success"], "o-", color="k", label="Drake")
    ax.plot(table["magnitude"], table["quasistatic_success"], "s--", color="C1", mfc="none", label="quasi-static")
    for _, row in table.iterrows():
        ax.annotate(f"{int(row['inserted'])}/{int(row['valid'])}", (row["magnitude"], row["drake_success"]),
                    textcoords="offset points", xytext=(0, -14), ha="center", fontsize=7)
    ax.set_xscale("log")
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
    bx.set_xscale("log")
    bx.set_ylim(0, tol * 1e3 * 1.4)
    bx.set_xlabel("misalignment ‖d‖ (length unit)")
    bx.set_ylabel("max |t_Drake − t_quasi-static| (ms)")
    bx.set_title("(b) first-contact times, Drake vs quasi-static", fontsize=9)
    bx.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig, {"success": table, "trials": frame}


@figure("drake-3", title="EXTENSION: contact forces of the golden §VII insertion (Drake vs quasi-static)",
        caption="Normal force of each fixel on the workpiece from the golden misalignment (first-order gaps "
                "0.03, 0.01, 0.02, so fixels 2, 3, 1 touch at ≈ 10, 20, 30 ms): Drake (solid) and the "
                "quasi-static model (dashed). Every made contact carries the force h = 1 of Eq. (61) in every "
                "contact state; Drake adds a short impact transient (the part's small mass hitting a stiff "
                "contact) and settles to the same forces. " + _NOTE, data=DATA)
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
