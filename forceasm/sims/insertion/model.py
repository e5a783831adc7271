"""The Drake diagram of one insertion: the hole's convex pieces, the peg, the compliant wrist, the flange drive.

See :mod:`forceasm.sims.insertion` for the model's description.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from forceasm.conventions import rotvec_to_matrix
from forceasm.validation import positive
from forceasm.sims.wrist import add_joint_wrist, add_wrist, stiffness_matrix_si
from forceasm.sims.insertion.trial import SimSettings, Trial, target_depth_m

#: Device frame (i, j, k) of Fig. 6.5 in the flange/platform body frames: k points from
#: the base (robot side) to the platform, i.e. down, so it is a half-turn about i.
DEVICE_IN_BODY = np.diag([1.0, -1.0, -1.0])


def plant_config(settings: SimSettings):
    """``MultibodyPlantConfig`` with every field set (point contact, ``lagged``)."""
    from forceasm.sims.common import plant_config as explicit_config

    return explicit_config(
        time_step=settings.time_step_s,
        contact_model="point",
        discrete_contact_approximation="lagged",
        sap_near_rigid_threshold=0.0,
        penetration_allowance=1e-4,  # unused: stiffness is set per geometry below
        stiction_tolerance=settings.stiction_tolerance_m_per_s,
        use_sampled_output_ports=True,
    )


def _contact_properties(settings: SimSettings, friction: float):
    from forceasm.sims.common import point_contact_properties

    return point_contact_properties(stiffness_N_per_m=settings.contact_stiffness_N_per_m,
                                    dissipation_s_per_m=settings.hunt_crossley_dissipation_s_per_m,
                                    friction=friction)


def hole_pieces(hole_radius_m: float, chamfer_width_m: float, n_segments: int,
                wall_thickness_m: float, bore_depth_m: float) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
    """Convex pieces of a chamfered bore: ``(kind, size, R_WB, p_WB)`` for each ``Box``.

    ``kind`` is ``"bore"`` or ``"chamfer"``. Bore boxes have their inner face tangent
    to the bore radius, so a round peg meets the clearance exactly at the face centres
    and ``1/cos(π/n)`` times it between them (+2 % for n = 16). Chamfer boxes lie
    behind the 45° plane through the bore edge, start on that edge and run
    ``2 × chamfer_width`` up the slant, so a tip that lands beyond the chamfer
    (contact higher than ``chamfer_width``) still meets a face and is classed ``missed``. Boxes may overlap their neighbours behind the faces.
    """
    r, w, t = hole_radius_m, chamfer_width_m, wall_thickness_m
    positive(r, "hole_radius_m")
    positive(w, "chamfer_width_m")
    half = math.pi / n_segments
    z = np.array([0.0, 0.0, 1.0])
    pieces = []
    for i in range(n_segments):
        phi = 2 * math.pi * i / n_segments
        u = np.array([math.cos(phi), math.sin(phi), 0.0])
        v = np.array([-math.sin(phi), math.cos(phi), 0.0])
        width = 2 * (r + t) * math.tan(half) * 1.02
        pieces.append(("bore", np.array([t, width, bore_depth_m]), np.column_stack([u, v, z]),
                       (r + t / 2) * u - 0.5 * bore_depth_m * z))
        # Chamfer plane through (r, 0) and (r + w, w) in the (u, z) half-plane; its
        # normal points into the free space (towards the axis and up).
        slant = (u + z) / math.sqrt(2.0)
        normal = (z - u) / math.sqrt(2.0)
        length = 2 * w * math.sqrt(2.0)
        width_c = 2 * (r + 2 * w + t) * math.tan(half) * 1.02
        centre = r * u + 0.5 * length * slant - 0.5 * t * normal
        pieces.append(("chamfer", np.array([length, width_c, t]), np.column_stack([slant, v, normal]), centre))
    return pieces


def _tilt_rotation(tilt_rad: float, azimuth_rad: float) -> np.ndarray:
    """Rotation that tilts the z axis by ``tilt_rad`` towards the azimuth ``azimuth_rad``."""
    from forceasm.conventions import axis_angle_to_matrix

    axis = np.array([-math.sin(azimuth_rad), math.cos(azimuth_rad), 0.0])
    return axis_angle_to_matrix(axis, tilt_rad)


@dataclass
class _Model:
    diagram: object
    plant: object
    peg: object
    platform: object
    flange: object
    slide: object
    geometry_kind: dict
    X_W_rest_platform: object
    z_flange0: float
    trajectory_end_s: float
    wrist_instance: object = None
    sag: np.ndarray | None = None  # [δp; δθ] of the platform about O under gravity, body frame
    stroke_axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))  # the slide's axis, world


def build_model(trial: Trial, settings: SimSettings) -> _Model:
    """Assemble the Drake diagram of one trial (hole, flange, wrist, peg, reference)."""
    from pydrake.geometry import Box, Cylinder
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.plant import AddMultibodyPlant
    from pydrake.multibody.tree import (FixedOffsetFrame, PdControllerGains, PrismaticJoint,
                                        SpatialInertia, default_model_instance)
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(plant_config(settings), builder)
    props = _contact_properties(settings, trial.friction)

    depth = target_depth_m(trial, settings) + 2 * settings.min_target_depth_m
    outer = trial.hole_radius_m + 2 * settings.chamfer_width_m + settings.wall_thickness_m
    if trial.twin_spacing_m and trial.twin_spacing_m <= 2 * outer:
        raise ValueError(f"twin_spacing_m ({trial.twin_spacing_m} m) must exceed {2 * outer:.4f} m: the two holes "
                         "and their chamfers would overlap")
    geometry_kind = {}
    radius, length = 0.5 * trial.peg_diameter_m, trial.peg_length_m
    one_peg_mass = settings.peg_density_kg_per_m3 * math.pi * radius**2 * length
    peg_inertia = SpatialInertia.Zero()
    for hole, x in enumerate(trial.peg_offsets_m):
        centre = np.array([x, 0.0, 0.0])
        for i, (kind, size, R, p) in enumerate(hole_pieces(
                trial.hole_radius_m, settings.chamfer_width_m, settings.n_segments,
                settings.wall_thickness_m, depth)):
            gid = plant.RegisterCollisionGeometry(
                plant.world_body(), RigidTransform(RotationMatrix(R), p + centre), Box(*size),
                f"{kind}_{hole}_{i}", props)
            geometry_kind[gid] = (kind, math.atan2(p[1], p[0]), hole)
        # Each cylinder's inertia about its centre, shifted to the peg frame origin.
        peg_inertia += SpatialInertia.SolidCylinderWithMass(one_peg_mass, radius, length, [0, 0, 1]).Shift(-centre)
    peg = plant.AddRigidBody("peg", peg_inertia)
    for hole, x in enumerate(trial.peg_offsets_m):
        plant.RegisterCollisionGeometry(peg, RigidTransform([x, 0.0, 0.0]), Cylinder(radius, length), f"peg_{hole}",
                                        props)
    platform = plant.AddRigidBody("platform", SpatialInertia.SolidCylinderWithMass(
        settings.platform_mass_kg, settings.platform_radius_m, 0.005, [0, 0, 1]))
    flange = plant.AddRigidBody("flange", SpatialInertia.SolidBoxWithMass(settings.flange_mass_kg, 0.05, 0.05, 0.05))
    # Peg frame at the cylinder centre; its tip is L below O along the peg axis.
    X_PlatformPeg = RigidTransform([0.0, 0.0, -(trial.compliance_offset_m - 0.5 * length)])
    plant.WeldFrames(platform.body_frame(), peg.body_frame(), X_PlatformPeg)

    # The misaligned pose (device frame at O): tip at the lateral error, axis tilted.
    R_start = _tilt_rotation(trial.tilt_rad, trial.tilt_azimuth_rad)
    # The tilted tip's lowest rim point is r·sin(tilt) below its centre: it starts start_gap up.
    tip_start = np.array([*trial.lateral_error_m, settings.chamfer_width_m + settings.start_gap_m
                          + 0.5 * trial.peg_diameter_m * math.sin(trial.tilt_rad)])
    p_start = tip_start + R_start @ np.array([0.0, 0.0, trial.compliance_offset_m])
    sag = np.zeros(6) if trial.wrist is None else _static_sag(trial, settings, R_start)
    if settings.initial_pose == "hanging":  # the springs' rest pose is the misaligned pose less the sag
        R_rest = R_start @ rotvec_to_matrix(-sag[3:])
        p_O = p_start - R_rest @ sag[:3]
    else:
        R_rest, p_O = R_start, p_start
    # Flange and platform body frames coincide at rest, origin at O, z up the peg axis.
    X_W_rest = RigidTransform(RotationMatrix(R_rest), p_O)
    # The robot's path: a slide along the stroke direction through O's start, its coordinate
    # O's height at the start; the flange keeps the rest orientation along it.
    R_stroke = R_start if trial.stroke == "peg" else np.eye(3)
    z0 = p_O[2]
    slide_parent = plant.AddFrame(FixedOffsetFrame(
        "robot_path", plant.world_frame(), RigidTransform(RotationMatrix(R_stroke), p_O - R_stroke @ [0.0, 0.0, z0])))
    flange_child = plant.AddFrame(FixedOffsetFrame(
        "flange_slide", flange.body_frame(), RigidTransform(RotationMatrix(R_rest.T @ R_stroke))))
    slide = plant.AddJoint(PrismaticJoint("robot_z", slide_parent, flange_child, [0.0, 0.0, 1.0]))
    actuator = plant.AddJointActuator("robot_z_drive", slide)
    actuator.set_controller_gains(PdControllerGains(p=settings.flange_pd_gains[0], d=settings.flange_pd_gains[1]))

    wrist_instance = None
    if trial.wrist is None:
        plant.WeldFrames(flange.body_frame(), platform.body_frame(), RigidTransform())
    elif settings.wrist_model == "joints":
        wrist_instance = add_joint_wrist(plant, flange, platform, trial.wrist, R_body_device=DEVICE_IN_BODY)
    else:
        add_wrist(plant, flange, platform, trial.wrist, R_body_device=DEVICE_IN_BODY)
    plant.Finalize()
    if wrist_instance is not None:  # the PD joints hold the rest pose (zero displacement)
        rest = builder.AddSystem(ConstantVectorSource(np.zeros(12)))
        builder.Connect(rest.get_output_port(), plant.get_desired_state_input_port(wrist_instance))

    # the vertical travel to the target depth and beyond, along the stroke
    travel = (tip_start[2] + target_depth_m(trial, settings) + settings.overtravel_m) / R_stroke[2, 2]
    t_end = travel / settings.approach_speed_m_per_s
    reference = PiecewisePolynomial.FirstOrderHold(
        [0.0, t_end], np.array([[z0, z0 - travel], [-settings.approach_speed_m_per_s] * 2]))
    source = builder.AddSystem(TrajectorySource(reference))
    builder.Connect(source.get_output_port(), plant.get_desired_state_input_port(default_model_instance()))
    diagram = builder.Build()
    return _Model(diagram, plant, peg, platform, flange, slide, geometry_kind, X_W_rest, z0, t_end, wrist_instance,
                  sag, R_stroke[:, 2])


def _static_sag(trial: Trial, settings: SimSettings, R_rest: np.ndarray) -> np.ndarray:
    """Small displacement ``[δp; δθ]`` of the platform about O (body frame) under gravity, ``K⁻¹ w``.

    Starting the trial from the static equilibrium keeps the approach free of a
    gravity-release transient (the wrist's axial stiffness is only a few N/mm).
    ``R_rest`` is the platform orientation in the world (Drake's default gravity,
    9.81 m/s² down z, is used).
    """
    g = np.array([0.0, 0.0, -9.81])
    radius, length = 0.5 * trial.peg_diameter_m, trial.peg_length_m
    peg_mass = settings.peg_density_kg_per_m3 * math.pi * radius**2 * length * len(trial.peg_offsets_m)
    # Centres of mass about O in the body frame: the platform at O, the peg on its axis.
    peg_centre = np.array([0.0, 0.0, 0.5 * length - trial.compliance_offset_m])
    force_body = R_rest.T @ ((peg_mass + settings.platform_mass_kg) * g)
    torque_body = np.cross(peg_centre, R_rest.T @ (peg_mass * g))
    K_device = stiffness_matrix_si(trial.wrist)
    flip = np.kron(np.eye(2), DEVICE_IN_BODY)
    K_body = flip @ K_device @ flip.T
    return np.linalg.solve(K_body, np.concatenate([force_body, torque_body]))


def _spatial_velocity_down(settings: SimSettings, stroke_axis: np.ndarray):
    from pydrake.multibody.math import SpatialVelocity

    return SpatialVelocity(np.zeros(3), -settings.approach_speed_m_per_s * np.asarray(stroke_axis))


def _initialised_simulator(trial: Trial, settings: SimSettings):
    """The model of ``trial`` in a ``Simulator`` at its initial state (flange moving, wrist at equilibrium)."""
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.systems.analysis import Simulator

    model = build_model(trial, settings)
    plant = model.plant
    simulator = Simulator(model.diagram)
    ctx = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    model.slide.set_translation(ctx, model.z_flange0)
    model.slide.set_translation_rate(ctx, -settings.approach_speed_m_per_s)
    if model.wrist_instance is not None:  # joint coordinates are [δp; δθ] about O
        plant.SetPositions(ctx, model.wrist_instance, model.sag)
    elif trial.wrist is not None:
        sag = model.sag
        X_rest = model.X_W_rest_platform
        R = X_rest.rotation().matrix() @ rotvec_to_matrix(sag[3:])
        p = X_rest.translation() + X_rest.rotation().matrix() @ sag[:3]
        plant.SetFreeBodyPose(ctx, model.platform, RigidTransform(RotationMatrix(R), p))
        plant.SetFreeBodySpatialVelocity(ctx, model.platform, _spatial_velocity_down(settings, model.stroke_axis))
    return model, simulator, ctx
