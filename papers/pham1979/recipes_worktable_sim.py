"""Claim callables for the work-table multibody model (``claims_worktable_sim.toml``, ids ``T-sim-…``).

The model is :mod:`forceasm.sims.worktable` (Pinocchio tree with loop closures; Drake plant with
SAP closures and servo jacks), built from DTABL (``data/pham1979/worktable.toml``) and
the choices of ``data/pham1979/worktable_sim.toml``. The thesis prints none of these
numbers: they check the thesis' kinematics (§5.2.2–5.2.3, §5.3) and its stiffness
estimate (§5.1) against independent mechanics.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from forceasm import data, worktable
from forceasm.conventions import rodrigues_to_matrix
from forceasm.sims import worktable as sim

SIM = sim.SIM_DATA
#: Random poses drawn in INTRA's input box (|x|, |y| < 60 mm, 260 < z < 320 mm, |ρ_i| < 0.2),
#: of which the reachable ones are kept; seed fixed.
RANDOM_POSES, SEED = 30000, 1979


@lru_cache(maxsize=1)
def kinematics_poses() -> tuple[np.ndarray, np.ndarray]:
    """Poses produced by :mod:`forceasm.worktable`: random reachable poses, the §5.3 path, and FK of the census leg sets."""
    rng = np.random.default_rng(SEED)
    T = np.column_stack([rng.uniform(-60, 60, RANDOM_POSES), rng.uniform(-60, 60, RANDOM_POSES),
                         rng.uniform(260, 320, RANDOM_POSES)])
    R = rodrigues_to_matrix(rng.uniform(-0.2, 0.2, (RANDOM_POSES, 3)))
    ok = worktable.reachable(R, T)
    *_, path_R, path_T = sim.path_schedule()
    fk = [worktable.forward_kinematics(legs)[:2] for legs in data.value(worktable.DATA_FILE, "census_leg_sets")]
    return (np.concatenate([R[ok], path_R, [p[0] for p in fk]]),
            np.concatenate([T[ok], path_T, [p[1] for p in fk]]))


def closure_residual_max() -> float:
    """Largest Pinocchio loop-closure residual (mm or rad) with the joints set from the IK construction (Fig. 5.5)."""
    R, T = kinematics_poses()
    q = sim.joint_coordinates(R, T)
    return float(max(sim.closure_residuals(row).max() for row in q))


def tree_pose_error_max() -> float:
    """Largest ``max(|ΔT| mm, |ΔR| rad)`` between the platform carried by the closed tree and the commanded pose."""
    R, T = kinematics_poses()
    worst = 0.0
    for q, Rk, Tk in zip(sim.joint_coordinates(R, T), R, T):
        R_tree, T_tree = sim.pinocchio_platform_pose(q)
        dT, dR = sim.pose_error(R_tree, T_tree, Rk, Tk)
        worst = max(worst, float(dT), float(dR))
    return worst


def pinocchio_fk_agreement() -> float:
    """Largest ``max(|ΔT| mm, |ΔR| rad)`` between Pinocchio loop closure and ``forward_kinematics`` on the census leg sets."""
    worst = 0.0
    for legs in data.value(worktable.DATA_FILE, "census_leg_sets"):
        R_pin, T_pin, _ = sim.pinocchio_forward_kinematics(legs)
        R_fk, T_fk, _ = worktable.forward_kinematics(legs)
        dT, dR = sim.pose_error(R_pin, T_pin, R_fk, T_fk)
        worst = max(worst, float(dT), float(dR))
    return worst


@lru_cache(maxsize=1)
def _path_errors() -> dict[str, float]:
    run = sim.simulate_path()
    nodes = run.node >= 0
    dT_node, dR_node = sim.pose_error(run.R[nodes], run.T[nodes], run.node_R[run.node[nodes]],
                                      run.node_T[run.node[nodes]])
    R_fk, T_fk = sim.forward_kinematics_of(run.legs)
    dT_fk, dR_fk = sim.pose_error(run.R, run.T, R_fk, T_fk)
    return {"node_position": float(dT_node.max()), "node_rotation": float(dR_node.max()),
            "fk_position": float(dT_fk.max()), "fk_rotation": float(dR_fk.max())}


def path_node_position_error() -> float:
    """Worst |ΔT| (mm) of the simulated platform against the commanded pose at the nodes of §5.3."""
    return _path_errors()["node_position"]


def path_node_rotation_error() -> float:
    """Worst rotation error (rad) of the simulated platform against the commanded pose at the nodes of §5.3."""
    return _path_errors()["node_rotation"]


def path_fk_position_error() -> float:
    """Worst |ΔT| (mm) of the simulated platform against ``forward_kinematics`` of the simulated jack lengths."""
    return _path_errors()["fk_position"]


def path_fk_rotation_error() -> float:
    """Worst rotation error (rad) of the simulated platform against ``forward_kinematics`` of the simulated legs."""
    return _path_errors()["fk_rotation"]


def statics_relative_difference() -> float:
    """(Drake − Jacobian)/Jacobian for the vertical deflection under the assembly force at the reference pose."""
    R, T = sim.reference_pose()
    force = data.value(SIM, "assembly_force")
    k = sim.servo_gains()[0] * 1e-3  # N/mm
    predicted = sim.stiffness_displacement(R, T, [0.0, 0.0, -force, 0.0, 0.0, 0.0], k)[2]
    return float((sim.drake_static_deflection_limit()[2] - predicted) / predicted)


def implied_leg_stiffness() -> float:
    """Leg stiffness (kN/mm) at which the Drake table deflects 0.01 mm under 100 N at the centroid (§5.1).

    The deflection is inversely proportional to the leg stiffness (only the jacks are
    compliant in the zero-step limit), so ``k = k_chosen · δ_chosen / 0.01 mm``.
    """
    thesis_deflection_mm = worktable.stiffness_deflection(data.value(SIM, "assembly_force"))  # 100 N at 10 kN/mm
    k_chosen = sim.servo_gains()[0] * 1e-6  # kN/mm
    return float(k_chosen * abs(sim.drake_static_deflection_limit()[2]) / thesis_deflection_mm)



def _motor_steps_both():
    R, T = kinematics_poses()
    nuleg = worktable.motor_steps(R, T)
    listing_pi = data.value(worktable.DATA_FILE, "listing_pi")
    continuous = -(nuleg.angle_1 + nuleg.angle_2) * 100.0 / listing_pi + 200 * nuleg.turns  # NSTEP before truncation
    corrected = np.abs(2 * np.pi * nuleg.remainder / worktable.dtabl().pitch) > data.value(
        worktable.DATA_FILE, "screw_angle_threshold")
    return sim.motor_step_count(R, T), continuous, corrected


def drive_chain_residual_max() -> float:
    """Largest gap (mm or rad) between the nut placed by each Pinocchio drive chain and the nut of the table model."""
    R, T = kinematics_poses()
    return float(max(sim.drive_chain_residual(Rk, Tk) for Rk, Tk in zip(R, T)))


def motor_steps_difference() -> float:
    """Largest |drive-chain steps − NULEG's steps before truncation|, jacks with the Hooke correction (|SCREW| > 1°)."""
    ours, nuleg, corrected = _motor_steps_both()
    return float(np.abs(ours - nuleg)[corrected].max())


@lru_cache(maxsize=None)
def quantisation_slice():
    """Pose error with every jack at its nearest whole motor step over the reachable level slice
    (z = reference height, 2.5 mm grid, data/pham1979/worktable_sim.toml): ``(X, Y, ok, position mm, rotation rad)``."""
    d = data.load(sim.SIM_DATA)
    step = d["quantisation_grid_step"]
    axis = np.arange(-70.0, 70.0 + step / 2, step)
    X, Y = np.meshgrid(axis, axis)
    T = np.stack([X, Y, np.full_like(X, d["reference_height"])], -1)
    R = np.broadcast_to(worktable.pose_from_generalised([0, 0, 0, *np.array(d["quantisation_tilt"]) * 1e-3])[0],
                        X.shape + (3, 3))
    ok = worktable.reachable(R, T)
    position = np.full(X.shape, np.nan)
    rotation = np.full(X.shape, np.nan)
    position[ok], rotation[ok] = sim.quantisation_error(R[ok], T[ok])
    return X, Y, ok, position, rotation


def quantisation_of_the_order_of_0_01_mm() -> bool:
    """§5.1: accuracy and repeatability 'of the same order of magnitude' as the .01 mm jack control —
    the median and the largest platform position error from whole motor steps lie within a factor
    of ten of 0.01 mm."""
    position = quantisation_slice()[3]
    return bool(0.001 <= np.nanmedian(position) and np.nanmax(position) <= 0.1)
