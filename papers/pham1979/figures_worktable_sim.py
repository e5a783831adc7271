"""Figures of the work-table multibody model (Pham 1979, Ch. 5; ``forceasm/sims/worktable.py``)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from forceasm import data, worktable
from forceasm.registry import figure
from papers.pham1979 import recipes_worktable_sim as rws
from forceasm.sims import worktable as sim

PAIR_COLOURS = ("#0072B2", "#D55E00", "#009E73")


def _draw(ax, points, alpha=1.0, labels=False):
    """One table from :func:`forceasm.sims.worktable._points` (3, 6, 3): jacks, links CD/DE, platform, base."""
    base = np.vstack([points[:, 0], points[:, 1]])[[0, 3, 1, 4, 2, 5, 0]]
    ax.plot(*base.T, color="#999999", lw=0.8, alpha=alpha)
    for k in range(3):
        A, B, C, D, E, _ = points[k]
        for foot in (A, B):
            ax.plot(*np.array([foot, C]).T, color=PAIR_COLOURS[k], lw=1.6, alpha=alpha)
        ax.plot(*np.array([C, D, E]).T, color="#E69F00", lw=2.0, alpha=alpha)
        if labels:
            ax.text(*C, f" C{k + 1}", fontsize=7)
            ax.text(*E, f" E{k + 1}", fontsize=7)
    plate = points[[0, 1, 2, 0], 4]
    ax.plot(*plate.T, color="#333333", lw=1.4, alpha=alpha)
    ax.plot_trisurf(plate[:3, 0], plate[:3, 1], plate[:3, 2], color="#009E73", alpha=0.25 * alpha)


@figure("sim-snapshots", title="The Drake work table along the §5.3 path (snapshots of the simulated bodies)",
        caption="Body poses of the Drake MultibodyPlant (jacks as universal + prismatic joints, pins C as SAP ball "
                "constraints, the platform in three welded thirds) at nodes k = 0, 5 and 10 of the N = 10 "
                "micro-movements between the chosen start and end poses; drawn from the simulated poses of the base "
                "joints, pins C, D and corners E (jacks coloured by pair, links CD/DE orange, platform green). "
                "The centroid path (black) is the straight segment of §5.3. Axes in mm.",
        data={sim.SIM_DATA: ["platform_mass", "platform_thickness", "screw_mass", "nut_mass", "link_mass",
                             "jack_radius", "leg_stiffness", "leg_damping_ratio", "time_step",
                             "sap_near_rigid_threshold", "jack_speed", "path_micro_movements", "settle_time",
                             "node_dwell"],
              worktable.DATA_FILE: ["path_start_pose", "path_end_pose"]},
        claims=["T-sim-closure", "T-sim-tree-pose", "T-sim-pinocchio-fk", "T-sim-drive-closure", "T-sim-motor-steps"])
def sim_snapshots():
    run = sim.simulate_path()
    nodes = [0, 5, 10]
    fig = plt.figure(figsize=(11.0, 4.2))
    rows = []
    centroids = run.T[run.node >= 0]
    for i, k in enumerate(nodes):
        ax = fig.add_subplot(1, 3, i + 1, projection="3d", proj_type="ortho")
        sample = int(np.flatnonzero(run.node == k)[0])
        _draw(ax, run.points[sample], labels=(i == 0))
        ax.plot(*centroids.T, color="k", lw=1.0)
        ax.scatter(*run.T[sample], color="k", s=10)
        legs = ", ".join(f"{v:.1f}" for v in run.legs[sample])
        ax.set_title(f"node {k}, t = {run.times[sample]:.2f} s\nlegs {legs} mm", fontsize=8)
        ax.set_xlim(-230, 230)
        ax.set_ylim(-230, 230)
        ax.set_zlim(0, 340)
        ax.set_box_aspect((460, 460, 340))
        ax.view_init(elev=14, azim=-70)
        ax.tick_params(labelsize=6)
        for pair in range(3):
            for name, point in zip(("A", "B", "C", "D", "E", "centroid"), run.points[sample, pair]):
                rows.append({"node": k, "pair": pair + 1, "point": name, **dict(zip("xyz", point))})
    fig.tight_layout()
    return fig, {"body_points": pd.DataFrame(rows)}


@figure("sim-pose-error", title="Kinematic validation: the simulated platform against the commanded pose and the FK",
        caption="Drake simulation of the §5.3 path (N = 10; jacks ramp linearly between nodes at ≤ 3 mm/s and dwell "
                "0.05 s at each node). (a) jack lengths, simulated (lines) and commanded at the nodes (dots). "
                "(b) position error (µm): simulated platform against forward_kinematics of the simulated jack "
                "lengths at every sample (line), and against the commanded pose at the nodes (dots). (c) the same "
                "for the rotation (µrad). The dashed lines are the stated tolerances (1 µm = a tenth of a motor "
                "step; 10 µrad); the residual is SAP's closure compliance and the servo sag under gravity.",
        data={sim.SIM_DATA: ["platform_mass", "platform_thickness", "screw_mass", "nut_mass", "link_mass",
                             "jack_radius", "leg_stiffness", "leg_damping_ratio", "time_step",
                             "sap_near_rigid_threshold", "jack_speed", "path_micro_movements", "settle_time",
                             "pose_tolerance", "node_dwell"],
              worktable.DATA_FILE: ["path_start_pose", "path_end_pose"]},
        claims=["T-sim-node-*", "T-sim-fk-*"])
def sim_pose_error():
    run = sim.simulate_path()
    R_fk, T_fk = sim.forward_kinematics_of(run.legs)
    dT_fk, dR_fk = sim.pose_error(run.R, run.T, R_fk, T_fk)
    nodes = run.node >= 0
    dT_node, dR_node = sim.pose_error(run.R[nodes], run.T[nodes], run.node_R[run.node[nodes]],
                                      run.node_T[run.node[nodes]])
    tol_T, tol_R = data.value(sim.SIM_DATA, "pose_tolerance")
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.5), sharex=True)
    for i in range(6):
        axes[0].plot(run.times, run.legs[:, i], lw=1.2, label=f"jack {i + 1}", color=PAIR_COLOURS[i // 2],
                     ls="-" if i % 2 == 0 else "--")
        axes[0].plot(run.times[nodes], worktable.inverse_kinematics(run.node_R, run.node_T)[run.node[nodes], i],
                     "o", ms=3, color=PAIR_COLOURS[i // 2])
    axes[0].set_ylabel("jack length (mm)")
    axes[0].legend(fontsize=7, ncol=3)
    for ax, along, at_nodes, tol, scale, name in ((axes[1], dT_fk, dT_node, tol_T, 1e3, "position error (µm)"),
                                                  (axes[2], dR_fk, dR_node, tol_R, 1e6, "rotation error (µrad)")):
        ax.semilogy(run.times, scale * along, color="#0072B2", lw=1.2, label="vs forward_kinematics(simulated legs)")
        ax.semilogy(run.times[nodes], scale * at_nodes, "o", color="#D55E00", ms=4, label="vs commanded pose (nodes)")
        ax.axhline(scale * tol, color="k", ls="--", lw=0.8, label="tolerance")
        ax.set_ylabel(name)
        ax.legend(fontsize=7)
    axes[2].set_xlabel("time (s)")
    for ax, label in zip(axes, "abc"):
        ax.set_title(f"({label})", loc="left", fontsize=9)
    fig.tight_layout()
    frame = pd.DataFrame({"time_s": run.times, "node": run.node, **{f"leg{i + 1}_mm": run.legs[:, i] for i in range(6)},
                          "fk_position_error_mm": dT_fk, "fk_rotation_error_rad": dR_fk})
    frame.loc[nodes, "node_position_error_mm"] = dT_node
    frame.loc[nodes, "node_rotation_error_rad"] = dR_node
    return fig, {"path": frame}


@figure("sim-quantisation", title="Motor-step quantisation: platform pose error with the jacks at whole steps",
        caption="Level platform (ρ = 0) at centroid height z = 300 mm, centroid on a 2.5 mm grid over the reachable "
                "x-y slice (jacks in 300-350 mm). Each jack stops at the nearest whole motor step (0.0127 mm = "
                "2.54 mm / 200, §5.1) from ALEG0; the pose error is J⁻¹ δℓ with J = ∂ℓ/∂x of the closed-form IK. "
                "(a) centroid position error (µm); (b) rotation error (µrad); titles give the median and the maximum. "
                "Grey: outside the workspace. The error jumps from point to point (each jack's rounding residual "
                "changes sign every 6 µm of its length) with the table's three-fold symmetry; it is of the order of "
                "the '.01 mm' of §5.1 and reaches about 1.3 times it where the jacks' rounding errors add up.",
        data={sim.SIM_DATA: ["reference_height", "quantisation_grid_step", "quantisation_tilt"],
              worktable.DATA_FILE: []},
        claims=["T-sim-accuracy-order"])
def sim_quantisation():
    X, Y, ok, position, rotation = rws.quantisation_slice()
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.4))
    for ax, values, scale, label in ((axes[0], position, 1e3, "position error (µm)"),
                                     (axes[1], rotation, 1e6, "rotation error (µrad)")):
        ax.set_facecolor("#dddddd")
        mesh = ax.pcolormesh(X, Y, scale * values, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_aspect("equal")
        ax.set_xlabel("centroid x (mm)")
        ax.set_ylabel("centroid y (mm)")
    for ax, values, scale, unit, label in ((axes[0], position, 1e3, "µm", "a"), (axes[1], rotation, 1e6, "µrad", "b")):
        ax.set_title(f"({label}) median {scale * np.nanmedian(values):.2f} {unit}, max {scale * np.nanmax(values):.2f} {unit}",
                     fontsize=9, loc="left")
    fig.tight_layout()
    frame = pd.DataFrame({"x_mm": X[ok], "y_mm": Y[ok], "position_error_mm": position[ok],
                          "rotation_error_rad": rotation[ok]})
    return fig, {"quantisation": frame}


@figure("sim-statics", title="Statics: platform deflection under 100 N against the Drake time step",
        caption="Vertical deflection of the platform centroid (level, z = 300 mm) under 100 N downward, jacks as "
                "1e8 N/m servos. Drake's SAP closures are compliant in proportion to the step squared, so the "
                "deflection (dots) falls towards the rigid-pin value of K = Jᵀ k J (dashed); the Richardson "
                "extrapolation of the two finest steps (cross) meets it. The jack stiffness the thesis' 10 kN/mm "
                "(100 N -> 10 µm) implies follows by proportion (claim T-sim-implied-leg-stiffness).",
        data={sim.SIM_DATA: ["platform_mass", "platform_thickness", "screw_mass", "nut_mass", "link_mass",
                             "jack_radius", "leg_stiffness", "leg_damping_ratio", "sap_near_rigid_threshold",
                             "assembly_force", "reference_height", "statics_time_steps", "statics_duration"],
              worktable.DATA_FILE: []},
        claims=["T-sim-statics", "T-sim-implied-leg-stiffness"])
def sim_statics():
    R, T = sim.reference_pose()
    force = data.value(sim.SIM_DATA, "assembly_force")
    steps = np.array([1e-3, 5e-4, 2e-4, *data.value(sim.SIM_DATA, "statics_time_steps")])
    duration = data.value(sim.SIM_DATA, "statics_duration")
    deflection = np.array([-sim.drake_static_deflection(h, duration)[2] for h in steps])
    predicted = -sim.stiffness_displacement(R, T, [0, 0, -force, 0, 0, 0], sim.servo_gains()[0] * 1e-3)[2]
    limit = -sim.drake_static_deflection_limit()[2]
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ax.loglog(steps, 1e3 * deflection, "o-", label="Drake, SAP closures")
    ax.axhline(1e3 * predicted, ls="--", color="k", lw=0.8, label=f"Jᵀ k J: {1e3 * predicted:.4f} µm")
    ax.plot([steps[-1] / 2], [1e3 * limit], "x", color="#D55E00", ms=8, label=f"Richardson limit: {1e3 * limit:.4f} µm")
    ax.set_xlabel("time step (s)")
    ax.set_ylabel("deflection under 100 N (µm)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig, {"statics": pd.DataFrame({"time_step_s": steps, "deflection_mm": deflection})}
