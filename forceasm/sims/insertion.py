"""Peg-in-hole insertion through Pham's compliant wrist, simulated in Drake (Pham 1979, §6.4).

The experiment of Plates 6.1–6.2: a robot flange (the Unimate 2000B, or the drill-press
quill) carries the compliant device of Fig. 6.5 (:mod:`forceasm.sims.wrist`); a cylindrical peg is
welded to the platform with its tip a distance ``compliance_offset_m`` below the
platform centroid O (the compliance centre, §6.3); the flange moves down the nominal
hole axis at a constant speed with a pose error drawn per trial; the hole is a rigid
bore with a 45° chamfer. The thesis prints no success rates, forces or times — every
outcome here is a new, simulated result, an extension beyond the thesis.

Model (world frame: z up, hole axis = z axis, bore top edge at z = 0):

- hole: ``n_segments`` ``Box`` pieces whose inner faces are tangent to the bore radius,
  ``n_segments`` boxes lying behind the 45° chamfer plane and ending on the bore edge,
  running on beyond the chamfer's outer edge (a contact out there means the peg missed
  the chamfer). Point contact sees a ``Mesh`` as its convex hull, hence the convex pieces;
- peg: a ``Cylinder`` welded to the platform; the platform hangs from the flange on
  six ``LinearSpringDamper`` rams (or is welded to it: the rigid baseline);
- flange: on a ``PrismaticJoint`` along z, driven by an implicit PD actuator that
  tracks a constant-speed reference;
- contact: point contact, ``lagged`` approximation (``sap``/``similar`` chatter on
  sliding contacts at this clearance; see the README).

A trial's outcome is ``inserted`` (tip reaches ``target_depth``), ``missed`` (the peg
lands outside the chamfer), ``wedged`` (stuck in two-point contact on opposite walls —
bore or mouth edge — with axial spacing ``l < μ D``, Whitney's wedging geometry) or
``jammed`` (stuck otherwise:
the contact force reaches ``force_limit`` or the stroke ends). Every run records its
maximum penetration; a run whose penetration exceeds ``penetration_fraction`` of
the radial clearance is flagged ``valid = False`` and is not counted.

Run the reduced sweep with ``python -m forceasm.sims.insertion`` and the full one with
``python -m forceasm.sims.insertion --sweep`` (writes ``data/pham1979/insertion_sweep_trials.csv``
and ``insertion_sweep_cells.csv``).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from concurrent.futures import Executor
from dataclasses import asdict, dataclass, field, replace
from functools import lru_cache
from typing import Callable

import numpy as np

from forceasm import data as fdata
from forceasm.conventions import rotvec_to_matrix
from forceasm.validation import as_array, nonnegative, positive
from forceasm.sims.wrist import WristDesign, add_joint_wrist, add_wrist, stiffness_matrix_si
from forceasm.sims import sweeps

DATA_FILE = "pham1979/insertion.toml"
LANDED_FILE = "pham1979/insertion_landed.toml"
#: Tilt directions relative to the lateral error (see :class:`TrialSpace`).
TILT_DIRECTIONS = ("towards", "away", "uniform")
OUTCOMES = ("inserted", "jammed", "wedged", "missed")
#: "rams": six explicit LinearSpringDamper rams (Eq. 6.2); "joints": the device linearised
#: about O on six implicitly integrated PD joints (Eq. 6.3), see :func:`forceasm.sims.wrist.add_joint_wrist`.
WRIST_MODELS = ("rams", "joints")
#: Device frame (i, j, k) of Fig. 6.5 in the flange/platform body frames: k points from
#: the base (robot side) to the platform, i.e. down, so it is a half-turn about i.
DEVICE_IN_BODY = np.diag([1.0, -1.0, -1.0])
#: A coarse step is redone at the fine step only if its penetration is at least this many
#: times that of the step before (an impact), see :func:`run_trial`.
IMPACT_GROWTH = 2.0
#: A stuck peg is taken to have stopped when it advances less than this afterwards.
STUCK_PROGRESS_M = 1e-5
#: A chamfer contact less than this above the bore's top edge is on the mouth edge (the
#: chamfer–bore corner), which plays Whitney's edge B in the wedging test.
MOUTH_EDGE_BAND_M = 1e-4


# --------------------------------------------------------------------------- #
# configuration
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class SimSettings:
    """Numerical and contact settings shared by every trial (values in ``data/pham1979/insertion.toml``)."""

    time_step_s: float
    contact_stiffness_N_per_m: float
    hunt_crossley_dissipation_s_per_m: float
    stiction_tolerance_m_per_s: float
    approach_speed_m_per_s: float
    start_gap_m: float
    n_segments: int
    wall_thickness_m: float
    chamfer_width_m: float
    force_limit_N: float
    force_filter_time_s: float
    target_depth_fraction: float
    min_target_depth_m: float
    overtravel_m: float
    penetration_fraction: float
    peg_density_kg_per_m3: float
    platform_mass_kg: float
    platform_radius_m: float
    flange_mass_kg: float
    flange_pd_gains: tuple[float, float]
    trace_period_s: float
    wrist_model: str = "rams"
    fine_time_step_s: float | None = None
    refine_fraction: float = 0.5
    refine_window_s: float = 0.005
    initial_pose: str = "rest"

    def __post_init__(self):
        for name in ("time_step_s", "contact_stiffness_N_per_m", "approach_speed_m_per_s",
                     "chamfer_width_m", "wall_thickness_m", "force_limit_N", "penetration_fraction",
                     "peg_density_kg_per_m3", "platform_mass_kg", "platform_radius_m", "flange_mass_kg", "trace_period_s",
                     "force_filter_time_s",
                     "target_depth_fraction", "min_target_depth_m", "stiction_tolerance_m_per_s"):
            positive(getattr(self, name), name)
        for name in ("hunt_crossley_dissipation_s_per_m", "start_gap_m", "overtravel_m"):
            nonnegative(getattr(self, name), name)
        if self.fine_time_step_s is not None:
            positive(self.fine_time_step_s, "fine_time_step_s")
            positive(self.refine_window_s, "refine_window_s")
            ratio = self.time_step_s / self.fine_time_step_s
            if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
                raise ValueError(f"time_step_s ({self.time_step_s} s) must be a whole multiple of "
                                 f"fine_time_step_s ({self.fine_time_step_s} s)")
            if not 0 < self.refine_fraction <= 1:
                raise ValueError(f"refine_fraction must be in (0, 1], got {self.refine_fraction!r}")
        if self.initial_pose not in ("rest", "hanging"):
            raise ValueError(f"initial_pose must be 'rest' or 'hanging', got {self.initial_pose!r}")
        if self.wrist_model not in WRIST_MODELS:
            raise ValueError(f"wrist_model must be one of {WRIST_MODELS}, got {self.wrist_model!r}")
        if int(self.n_segments) != self.n_segments or self.n_segments < 8:
            raise ValueError(f"n_segments must be an integer ≥ 8, got {self.n_segments!r}")


@dataclass(frozen=True)
class Trial:
    """One insertion: peg, hole, pose error, friction and wrist (SI units, radians).

    ``lateral_error_m`` is the (x, y) offset of the peg tip from the hole axis and
    ``tilt_rad`` the angle of the peg axis from the hole axis (tilted towards the
    azimuth ``tilt_azimuth_rad``), both at the wrist's rest pose — the robot's
    positioning error as seen at the peg. ``compliance_offset_m`` is the distance L from
    the compliance centre O down to the peg tip (§6.4: L = D/2 for a 45° chamfer).
    ``wrist = None`` welds the platform to the flange (the rigid baseline).
    ``twin_spacing_m > 0`` carries two such pegs on the platform, their axes that far
    apart along the platform's x axis on either side of O, into two holes the same
    distance apart (Ch. 7: "twin pegs into twin holes"); the lateral error is that of
    the point midway between them.
    """

    peg_diameter_m: float
    peg_length_m: float
    diametral_clearance_m: float
    lateral_error_m: tuple[float, float]
    tilt_rad: float
    tilt_azimuth_rad: float
    friction: float
    compliance_offset_m: float
    wrist: WristDesign | None
    label: str = ""
    twin_spacing_m: float = 0.0

    def __post_init__(self):
        positive(self.peg_diameter_m, "peg_diameter_m")
        positive(self.peg_length_m, "peg_length_m")
        positive(self.diametral_clearance_m, "diametral_clearance_m")
        as_array(self.lateral_error_m, "lateral_error_m", (2,))
        nonnegative(self.tilt_rad, "tilt_rad")
        if self.tilt_rad >= math.radians(30):
            raise ValueError(f"tilt_rad must be below 30°, got {math.degrees(self.tilt_rad):.1f}°")
        as_array(self.tilt_azimuth_rad, "tilt_azimuth_rad")
        nonnegative(self.friction, "friction")
        nonnegative(self.compliance_offset_m, "compliance_offset_m")
        nonnegative(self.twin_spacing_m, "twin_spacing_m")
        if self.compliance_offset_m > self.peg_length_m:
            raise ValueError(
                f"compliance_offset_m ({self.compliance_offset_m} m) must not exceed peg_length_m "
                f"({self.peg_length_m} m): the compliance centre O lies on the peg")

    @property
    def hole_radius_m(self) -> float:
        return 0.5 * (self.peg_diameter_m + self.diametral_clearance_m)

    @property
    def peg_offsets_m(self) -> tuple[float, ...]:
        """x of each peg axis (and hole centre) relative to O / the nominal hole axis."""
        half = 0.5 * self.twin_spacing_m
        return (-half, half) if half else (0.0,)


@dataclass
class TrialResult:
    """Outcome of one :class:`Trial` (SI units).

    ``deepest_contact`` is ``(kind, time_s, z_m)`` of the deepest penetration
    (``kind`` "bore" or "chamfer"), to locate what limits a run's validity.
    """

    trial: Trial
    outcome: str
    valid: bool
    depth_m: float
    target_depth_m: float
    peak_force_N: float
    peak_impact_force_N: float
    insertion_time_s: float
    max_penetration_m: float
    max_penetration_bore_m: float
    max_penetration_chamfer_m: float
    deepest_contact: tuple
    final_tilt_rad: float
    simulated_s: float
    wall_seconds: float
    trace: dict = field(default_factory=dict, repr=False)
    #: CPU seconds and step counts of this run (set-up, plant steps, observation; machine-dependent,
    #: so kept out of :meth:`row`).
    timing: dict = field(default_factory=dict, repr=False)
    #: deepest penetration until the outcome was decided (what ``valid`` tests), m
    max_penetration_decided_m: float = math.nan

    def row(self) -> dict:
        """A flat dict (trial parameters + outcome) for a results table."""
        t = self.trial
        row = {k: v for k, v in asdict(t).items() if k not in ("wrist", "lateral_error_m")}
        row["lateral_error_x_m"], row["lateral_error_y_m"] = t.lateral_error_m
        row["wrist"] = "rigid" if t.wrist is None else "compliant"
        if t.wrist is not None:
            row.update(wrist_b_m=t.wrist.b_m, wrist_h_m=t.wrist.h_m,
                       wrist_k_N_per_m=t.wrist.ram_stiffness_N_per_m)
        row.update({k: getattr(self, k) for k in (
            "outcome", "valid", "depth_m", "target_depth_m", "peak_force_N", "peak_impact_force_N", "insertion_time_s",
            "max_penetration_m", "max_penetration_decided_m", "max_penetration_bore_m", "max_penetration_chamfer_m",
            "final_tilt_rad", "simulated_s")})  # no wall time: tables must not depend on the machine
        return row


def settings_from_data() -> SimSettings:
    """The :class:`SimSettings` recorded in ``data/pham1979/insertion.toml``."""
    d = fdata.load(DATA_FILE)
    return SimSettings(
        time_step_s=d["time_step"], contact_stiffness_N_per_m=d["contact_stiffness"],
        hunt_crossley_dissipation_s_per_m=d["hunt_crossley_dissipation"],
        stiction_tolerance_m_per_s=d["stiction_tolerance"],
        approach_speed_m_per_s=d["approach_speed"], start_gap_m=d["start_gap"],
        n_segments=int(d["hole_segments"]), wall_thickness_m=d["hole_wall_thickness"],
        chamfer_width_m=d["chamfer_width"], force_limit_N=d["force_limit"],
        force_filter_time_s=d["force_filter_time"],
        target_depth_fraction=d["target_depth_fraction"], min_target_depth_m=d["min_target_depth"],
        overtravel_m=d["overtravel"], penetration_fraction=d["penetration_fraction"],
        peg_density_kg_per_m3=d["peg_density"], platform_mass_kg=d["platform_mass"],
        platform_radius_m=d["platform_radius"],
        flange_mass_kg=d["flange_mass"], flange_pd_gains=tuple(d["flange_pd_gains"]),
        trace_period_s=d["trace_period"], wrist_model=d["wrist_model"],
        fine_time_step_s=d["fine_time_step"], refine_fraction=d["refine_fraction"],
        refine_window_s=d["refine_window"], initial_pose=d["initial_pose"])


def wrist_from_data() -> WristDesign:
    """The device of ``data/pham1979/insertion.toml``: the work table's proportions at hand size.

    ``b`` is chosen, ``h = b·(h/b of the work table)`` and the ram rate gives the
    chosen lateral stiffness (Eq. 6.3), so the tilt stiffness is ``lateral·h²/3``.

    >>> w = wrist_from_data()
    >>> round(w.h_m * 1e3, 2), round(w.ram_stiffness_N_per_m), round(float(stiffness_matrix_si(w)[3, 3]), 2)
    (46.28, 5847, 5.35)
    """
    d = fdata.load(DATA_FILE)
    b, lateral = d["wrist_b"], d["lateral_stiffness"]
    h = b * d["wrist_h_over_b"]
    return wrist_for_stiffness(lateral, lateral * h * h / 3.0, b, d["ram_damping_ratio"])


def landed_wrist() -> WristDesign:
    """The tilt-stiff device the model was first landed with (``data/pham1979/insertion_landed.toml``)."""
    d = fdata.load(LANDED_FILE)
    return WristDesign(b_m=d["wrist_b"], h_m=d["wrist_h"], ram_stiffness_N_per_m=d["ram_stiffness"],
                       ram_damping_N_s_per_m=d["ram_damping"])


def target_depth_m(trial: Trial, settings: SimSettings) -> float:
    """Depth at which a trial counts as inserted: ``max(fraction·D, minimum)``.

    With the default fraction 0.25, a peg this deep is past ``l = μD`` for every
    μ ≤ 0.25, where two-point contact can no longer wedge (Whitney's condition).
    """
    return max(settings.target_depth_fraction * trial.peg_diameter_m, settings.min_target_depth_m)


# --------------------------------------------------------------------------- #
# the Drake model
# --------------------------------------------------------------------------- #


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
    slide_parent = plant.AddFrame(FixedOffsetFrame(
        "robot_path", plant.world_frame(), RigidTransform([p_O[0], p_O[1], 0.0])))
    flange_child = plant.AddFrame(FixedOffsetFrame(
        "flange_slide", flange.body_frame(), RigidTransform(RotationMatrix(R_rest)).inverse()))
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

    travel = tip_start[2] + target_depth_m(trial, settings) + settings.overtravel_m
    t_end = travel / settings.approach_speed_m_per_s
    z0 = p_O[2]
    reference = PiecewisePolynomial.FirstOrderHold(
        [0.0, t_end], np.array([[z0, z0 - travel], [-settings.approach_speed_m_per_s] * 2]))
    source = builder.AddSystem(TrajectorySource(reference))
    builder.Connect(source.get_output_port(), plant.get_desired_state_input_port(default_model_instance()))
    diagram = builder.Build()
    return _Model(diagram, plant, peg, platform, flange, slide, geometry_kind, X_W_rest, z0, t_end, wrist_instance,
                  sag)




# --------------------------------------------------------------------------- #
# one trial
# --------------------------------------------------------------------------- #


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


class _Observer:
    """What a trial records step by step: outcome, penetration, forces, depth, trace.

    Observations can be rolled back (:meth:`snapshot`/:meth:`restore`) when the
    coarse step that produced them is redone with the fine step.
    """

    TRACE_KEYS = ("t_s", "depth_m", "axial_force_N", "lateral_force_N", "tip_lateral_m", "tilt_rad",
                  "flange_travel_m")

    def __init__(self, trial: Trial, settings: SimSettings, end_s: float, keep_trace: bool):
        self.trial, self.settings, self.end_s, self.keep_trace = trial, settings, end_s, keep_trace
        self.depth_goal = target_depth_m(trial, settings)
        self.tips_in_peg = np.array([[x, 0.0, -0.5 * trial.peg_length_m] for x in trial.peg_offsets_m]).T
        self.s = dict(outcome=None, first_contact=None, reached=None, peak=0.0, impact=0.0, filtered=0.0,
                      depth=-np.inf, pen_bore=0.0, pen_chamfer=0.0, worst=(0.0, "", math.nan, math.nan),
                      last_trace=-np.inf, last_t=0.0, last_depth=0.0, tilt=math.nan)
        self.trace = {k: [] for k in self.TRACE_KEYS}
        self.steps = []  # (depth, max penetration) of every accepted step

    def snapshot(self):
        return dict(self.s), len(self.trace["t_s"]), len(self.steps)

    def restore(self, snap) -> None:
        self.s = dict(snap[0])
        for values in self.trace.values():
            del values[snap[1]:]
        del self.steps[snap[2]:]

    def decided_penetration(self) -> float:
        """Deepest penetration up to the moment the outcome was decided.

        An inserted or missed run is decided at its end. A stuck run is decided when
        the peg stopped advancing in contact — the first contact step from which the tip
        went on less than ``STUCK_PROGRESS_M`` deeper; pushing a wedged peg harder
        afterwards loads its two contacts further (≈ F/2μ each) without changing the outcome.
        """
        if not self.steps:
            return 0.0
        depth, pen = np.array(self.steps).T
        if self.s["outcome"] in ("wedged", "jammed"):
            # The first step in contact from which the tip stays within STUCK_PROGRESS_M
            # of its final depth; the contacts a step records are those of the state
            # before it, so one more step is counted.
            stopped = np.flatnonzero((depth >= depth.max() - STUCK_PROGRESS_M) & (pen > 0))
            if len(stopped):
                return float(pen[:stopped[0] + 2].max())
        return float(pen.max())

    @staticmethod
    def contacts(model: _Model, ctx) -> list[tuple]:
        """``(depth, kind, azimuth, hole, contact point, force on the peg)`` of every point contact.

        With sampled output ports these are the contacts of the state the last step
        started from.
        """
        results = model.plant.get_contact_results_output_port().Eval(ctx)
        peg_index = model.peg.index()
        found = []
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            pair = info.point_pair()
            kind, azimuth, hole = model.geometry_kind.get(pair.id_A) or model.geometry_kind[pair.id_B]
            sign = 1.0 if info.bodyB_index() == peg_index else -1.0
            found.append((pair.depth, kind, azimuth, hole, info.contact_point(), sign * info.contact_force()))
        return found

    def commit(self, model: _Model, ctx, t: float, contacts: list[tuple]) -> bool:
        """Record one accepted step at time ``t``; True when the trial has ended."""
        s, settings = self.s, self.settings
        force = np.zeros(3)
        wall_contacts = []
        missed = False
        s["last_depth"] = max((c[0] for c in contacts), default=0.0)
        for depth, kind, azimuth, hole, point, f in contacts:
            force += f
            if depth > s["pen_" + kind]:
                s["pen_" + kind] = depth
                if depth >= s["worst"][0]:
                    s["worst"] = (depth, kind, t, float(point[2]))
            if kind == "bore" or point[2] < MOUTH_EDGE_BAND_M:
                wall_contacts.append((hole, azimuth, point[2]))
            elif point[2] > settings.chamfer_width_m:  # on the slant beyond the chamfer's top edge
                missed = True
        if contacts and s["first_contact"] is None:
            s["first_contact"] = t
        X_WP = model.plant.EvalBodyPoseInWorld(ctx, model.peg)
        tips = X_WP.multiply(self.tips_in_peg)
        tip = tips[:, 0] - np.array([self.trial.peg_offsets_m[0], 0.0, 0.0])  # relative to its hole's axis
        axis = X_WP.rotation().matrix()[:, 2]
        depth = float(-tips[2].max())  # the shallower tip
        s["depth"] = max(s["depth"], depth)
        self.steps.append((depth, s["last_depth"]))
        # Impacts last a step or two; the stuck test and the peak force use the axial
        # force low-passed over force_filter_time_s (first order, exact for any step).
        blend = min(1.0, (t - s["last_t"]) / settings.force_filter_time_s)
        s["last_t"] = t
        s["filtered"] += blend * (force[2] - s["filtered"])
        s["peak"] = max(s["peak"], s["filtered"])
        s["impact"] = max(s["impact"], force[2])
        tilt = float(np.arccos(np.clip(axis[2], -1.0, 1.0)))
        if self.keep_trace and t - s["last_trace"] >= settings.trace_period_s - 1e-12:
            s["last_trace"] = t
            for key, value in zip(self.TRACE_KEYS, (
                    t, depth, force[2], float(np.hypot(force[0], force[1])), float(np.hypot(tip[0], tip[1])),
                    tilt, settings.approach_speed_m_per_s * t)):
                self.trace[key].append(value)
        if missed:
            s["outcome"] = "missed"
        elif depth >= self.depth_goal:
            s["outcome"], s["reached"] = "inserted", t
        elif s["filtered"] >= settings.force_limit_N or t >= self.end_s:
            s["outcome"] = "wedged" if _is_wedge(wall_contacts, self.trial) else "jammed"
        else:
            return False
        s["tilt"] = tilt
        return True


def run_trial(trial: Trial, settings: SimSettings | None = None, *, keep_trace: bool = False) -> TrialResult:
    """Simulate one insertion and classify it (see the module docstring for the outcomes).

    The plant steps ``time_step_s``. When ``fine_time_step_s`` is set, a step whose
    contacts penetrate more than ``refine_fraction`` of the validity bound, and at least
    ``IMPACT_GROWTH`` times deeper than the step before, is undone
    together with the step before it (a peg that loses contact falls a whole coarse
    step before it meets the next wall), and that stretch is re-simulated for
    ``refine_window_s`` on a second, identical plant stepping ``fine_time_step_s``;
    the state then goes back to the coarse plant. The impacts of first touch and
    drop-in are thus resolved where they happen; a penetration that grows slowly
    (a peg wedged ever harder) stays on the coarse step and, if it passes the bound,
    flags the run invalid as it would at the fine step.
    """
    from collections import deque

    from pydrake.systems.framework import EventStatus

    settings = settings_from_data() if settings is None else settings
    started, clock = time.perf_counter(), time.process_time
    cpu = dict(setup_cpu_s=0.0, step_cpu_s=0.0, observe_cpu_s=0.0)
    counts = dict(coarse_steps=0, fine_steps=0, refinements=0)
    tic = clock()
    coarse, simulator, ctx = _initialised_simulator(trial, settings)
    bound = settings.penetration_fraction * 0.5 * trial.diametral_clearance_m
    end = coarse.trajectory_end_s + 10 * settings.time_step_s
    observer = _Observer(trial, settings, coarse.trajectory_end_s, keep_trace)
    dt, fine = settings.time_step_s, None
    steps_per_window = max(1, round(settings.refine_window_s / dt))
    history = deque(maxlen=3)  # (step index, state, observer snapshot) of the last accepted steps
    simulator.Initialize()
    cpu["setup_cpu_s"] += clock() - tic
    k, done = 0, False
    while not done and k * dt < end:
        tic = clock()
        history.append((k, coarse.plant.GetPositionsAndVelocities(ctx), observer.snapshot()))
        k += 1
        simulator.AdvanceTo(k * dt)
        counts["coarse_steps"] += 1
        toc = clock()
        cpu["step_cpu_s"] += toc - tic
        contacts = observer.contacts(coarse, ctx)
        depth = max((c[0] for c in contacts), default=0.0)
        # Refine an impact: a penetration over the threshold that at least doubled in one
        # step. A sustained one (a wedged peg pressed ever harder) is left to the coarse
        # step; the fine step would show the same depth, and the run is flagged if too deep.
        if settings.fine_time_step_s is None or depth <= max(settings.refine_fraction * bound,
                                                             IMPACT_GROWTH * observer.s["last_depth"]):
            done = observer.commit(coarse, ctx, k * dt, contacts)
            cpu["observe_cpu_s"] += clock() - toc
            continue
        counts["refinements"] += 1
        k_restart, x, snap = history[0]
        observer.restore(snap)
        if fine is None:
            fine = _initialised_simulator(trial, replace(settings, time_step_s=settings.fine_time_step_s))
            fine_model, fine_sim, fine_ctx = fine
            fine_observe = [0.0]

            def monitor(root_context):
                tic = clock()
                t = root_context.get_time()
                ended = observer.commit(fine_model, fine_ctx, t, observer.contacts(fine_model, fine_ctx))
                fine_observe[0] += clock() - tic
                return EventStatus.ReachedTermination(None, "ended") if ended else EventStatus.DidNothing()

            fine_sim.set_monitor(monitor)
            cpu["setup_cpu_s"] += clock() - toc
            toc = clock()
        fine_sim.get_mutable_context().SetTime(k_restart * dt)
        fine_model.plant.SetPositionsAndVelocities(fine_ctx, x)
        fine_sim.Initialize()
        k += steps_per_window  # the undone steps, then the window
        t_fine = fine_sim.get_context().get_time()
        fine_sim.AdvanceTo(min(k * dt, end))
        counts["fine_steps"] += round((fine_sim.get_context().get_time() - t_fine) / settings.fine_time_step_s)
        done = observer.s["outcome"] is not None
        simulator.get_mutable_context().SetTime(k * dt)
        coarse.plant.SetPositionsAndVelocities(ctx, fine_model.plant.GetPositionsAndVelocities(fine_ctx))
        simulator.Initialize()
        history.clear()
        cpu["step_cpu_s"] += clock() - toc
    if fine is not None:  # the fine plant's observations ran inside its steps
        cpu["step_cpu_s"] -= fine_observe[0]
        cpu["observe_cpu_s"] += fine_observe[0]
    s = observer.s
    if s["outcome"] is None:  # the stroke ended between observations
        s["outcome"] = "jammed"
    pen_counted = max(s["pen_bore"], s["pen_chamfer"])
    pen_decided = observer.decided_penetration()
    insertion_time = (s["reached"] - s["first_contact"]) if s["reached"] is not None else float("nan")
    return TrialResult(
        trial=trial, outcome=s["outcome"], valid=pen_decided <= bound, max_penetration_decided_m=pen_decided,
        depth_m=float(s["depth"]), target_depth_m=observer.depth_goal, peak_force_N=float(s["peak"]),
        peak_impact_force_N=float(s["impact"]),
        insertion_time_s=float(insertion_time), max_penetration_m=float(pen_counted),
        max_penetration_bore_m=float(s["pen_bore"]), max_penetration_chamfer_m=float(s["pen_chamfer"]),
        deepest_contact=s["worst"][1:], final_tilt_rad=s["tilt"], simulated_s=float(s["last_t"]),
        wall_seconds=time.perf_counter() - started,
        trace={k: np.asarray(v) for k, v in observer.trace.items()} if keep_trace else {},
        timing=cpu | counts | {"total_cpu_s": sum(cpu.values())})


def _spatial_velocity_down(settings: SimSettings):
    from pydrake.multibody.math import SpatialVelocity

    return SpatialVelocity(np.zeros(3), np.array([0.0, 0.0, -settings.approach_speed_m_per_s]))


def _is_wedge(wall_contacts: list[tuple[int, float, float]], trial: Trial) -> bool:
    """Two-point contact on opposite walls of one hole with axial spacing ``l < μ D`` (Whitney's wedging geometry).

    ``wall_contacts`` are ``(hole, azimuth, z)`` of contacts on the bore or on the mouth
    edge (the chamfer–bore corner, Whitney's edge B).
    """
    for i, (hole_i, az_i, z_i) in enumerate(wall_contacts):
        for hole_j, az_j, z_j in wall_contacts[i + 1:]:
            if hole_i == hole_j and math.cos(az_i - az_j) < 0 and abs(z_i - z_j) < trial.friction * trial.peg_diameter_m:
                return True
    return False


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
        plant.SetFreeBodySpatialVelocity(ctx, model.platform, _spatial_velocity_down(settings))
    return model, simulator, ctx


def first_chamfer_contact(trial: Trial, settings: SimSettings | None = None, *,
                          lateral_fraction: float = 0.5) -> dict:
    """Contact point, force on the peg and tip position while the peg slides down the chamfer.

    Runs ``trial`` until the tip's lateral offset has fallen to ``lateral_fraction``
    of its initial value (mid-chamfer for 0.5) with exactly one chamfer contact, and
    returns ``{"point", "force", "tip", "t_s"}`` (world frame, SI). Used to locate the
    line of action of the chamfer reaction (§6.4, Fig. 6.10d).
    """
    from pydrake.systems.framework import EventStatus

    settings = settings_from_data() if settings is None else settings
    if not 0 < lateral_fraction < 1:
        raise ValueError(f"lateral_fraction must be in (0, 1), got {lateral_fraction!r}")
    if trial.twin_spacing_m:
        raise ValueError("first_chamfer_contact needs a single peg (twin_spacing_m = 0)")
    model, simulator, ctx = _initialised_simulator(trial, settings)
    plant, peg = model.plant, model.peg
    tip_in_peg = np.array([0.0, 0.0, -0.5 * trial.peg_length_m])
    start = math.hypot(*trial.lateral_error_m)
    found = {}

    def monitor(root_context):
        X_WP = plant.EvalBodyPoseInWorld(ctx, peg)
        tip = X_WP.multiply(tip_in_peg)
        if math.hypot(tip[0], tip[1]) > lateral_fraction * start:
            return EventStatus.DidNothing()
        results = plant.get_contact_results_output_port().Eval(ctx)
        if results.num_point_pair_contacts() != 1:
            return EventStatus.DidNothing()
        info = results.point_pair_contact_info(0)
        sign = 1.0 if info.bodyB_index() == peg.index() else -1.0
        found.update(point=np.array(info.contact_point()), force=sign * np.array(info.contact_force()),
                     tip=np.array(tip), t_s=root_context.get_time())
        return EventStatus.ReachedTermination(None, "sampled")

    simulator.set_monitor(monitor)
    simulator.Initialize()
    simulator.AdvanceTo(model.trajectory_end_s)
    if not found:
        raise RuntimeError(f"trial {trial.label!r} never slid half-way down the chamfer in single contact")
    return found


# --------------------------------------------------------------------------- #
# sweeps
# --------------------------------------------------------------------------- #


@dataclass(frozen=True)
class TrialSpace:
    """Where the trials of one sweep cell are drawn from (SI units, degrees for tilt).

    Every ``(lo, hi)`` pair is sampled uniformly; ``lo == hi`` fixes the value.
    ``lateral_mode = "radial"`` draws the tip offset's magnitude from
    ``lateral_error_m`` at a uniform azimuth (the drill-press "1 mm to 2 mm");
    ``"per_axis"`` draws x and y independently from ``±lateral_error_m[1]`` (a robot's
    "± 1.2 mm" repeatability). The tilt azimuth is uniform and independent.
    ``compliance_ratio`` is L/D, the compliance centre's height above the tip over
    the peg diameter, unless ``mounting = "root"``: the peg is mounted centrally at the
    platform, so O is at its root and L is the peg's length (§6.4: "all the pegs tried
    on the device were centrally located, relatively short"). ``rigid`` welds the
    platform to the flange; ``twin_spacing_m > 0`` carries twin pegs (Ch. 7).

    ``tilt_direction`` relates the tilt to the lateral error: ``"towards"`` leans the
    peg's upper end towards the hole axis (the tilt azimuth is opposite the error's, so
    the leading edge of the tip points into the hole), ``"away"`` the opposite,
    ``"uniform"`` draws the azimuth independently.
    """

    peg_diameter_m: tuple[float, float]
    peg_length_m: tuple[float, float]
    diametral_clearance_m: tuple[float, float]
    lateral_error_m: tuple[float, float]
    tilt_deg: tuple[float, float]
    friction: tuple[float, float]
    lateral_mode: str = "radial"
    compliance_ratio: float = 0.5
    rigid: bool = False
    tilt_direction: str = "uniform"
    mounting: str = "ratio"
    twin_spacing_m: float = 0.0

    def __post_init__(self):
        for name in ("peg_diameter_m", "peg_length_m", "diametral_clearance_m", "lateral_error_m",
                     "tilt_deg", "friction"):
            lo, hi = as_array(getattr(self, name), name, (2,))
            if not 0 <= lo <= hi:
                raise ValueError(f"{name} must be a range (lo, hi) with 0 ≤ lo ≤ hi, got {getattr(self, name)!r}")
        if self.lateral_mode not in ("radial", "per_axis"):
            raise ValueError(f"lateral_mode must be 'radial' or 'per_axis', got {self.lateral_mode!r}")
        positive(self.compliance_ratio, "compliance_ratio")
        if self.tilt_direction not in TILT_DIRECTIONS:
            raise ValueError(f"tilt_direction must be one of {TILT_DIRECTIONS}, got {self.tilt_direction!r}")
        if self.mounting not in ("ratio", "root"):
            raise ValueError(f"mounting must be 'ratio' or 'root', got {self.mounting!r}")
        nonnegative(self.twin_spacing_m, "twin_spacing_m")


def sample_trials(space: TrialSpace, n: int, *, seed: int, wrist: WristDesign | None = None,
                  label: str = "") -> list[Trial]:
    """``n`` trials drawn from ``space`` with ``numpy.random.default_rng(seed)`` (deterministic).

    ``wrist`` defaults to the device of ``data/pham1979/insertion.toml``; it is
    ignored when ``space.rigid``. A 50 mm peg may be longer than the compliance
    offset L = ratio·D requires; pegs shorter than L are lengthened to L.
    """
    if int(n) != n or n < 0:
        raise ValueError(f"n must be a non-negative integer, got {n!r}")
    rng = np.random.default_rng(seed)
    wrist = None if space.rigid else (wrist_from_data() if wrist is None else wrist)

    def draw(bounds):
        lo, hi = bounds
        return float(lo if lo == hi else rng.uniform(lo, hi))

    trials = []
    for i in range(int(n)):
        diameter = draw(space.peg_diameter_m)
        length = draw(space.peg_length_m)
        clearance = draw(space.diametral_clearance_m)
        if space.lateral_mode == "radial":
            radius, azimuth = draw(space.lateral_error_m), rng.uniform(0.0, 2 * math.pi)
            lateral = (radius * math.cos(azimuth), radius * math.sin(azimuth))
        else:
            bound = space.lateral_error_m[1]
            lateral = (float(rng.uniform(-bound, bound)), float(rng.uniform(-bound, bound)))
        tilt = math.radians(draw(space.tilt_deg))
        tilt_azimuth = float(rng.uniform(0.0, 2 * math.pi))  # drawn for every direction: same streams
        if space.tilt_direction != "uniform" and any(lateral):
            error_azimuth = math.atan2(lateral[1], lateral[0])
            tilt_azimuth = error_azimuth + (math.pi if space.tilt_direction == "towards" else 0.0)
        friction = draw(space.friction)
        if space.mounting == "root":
            offset = length
        else:
            offset = space.compliance_ratio * diameter
            length = max(length, offset)
        trials.append(Trial(diameter, length, clearance, lateral, tilt, tilt_azimuth,
                            friction, offset, wrist, label=f"{label}#{i}", twin_spacing_m=space.twin_spacing_m))
    return trials


def _run_one(args) -> TrialResult:
    trial, settings, keep_trace = args
    return run_trial(trial, settings, keep_trace=keep_trace)


def run_trials(trials: list[Trial], settings: SimSettings | None = None, *,
               executor: Executor | None = None, keep_trace: bool = False,
               on_result: Callable[[int, TrialResult], None] | None = None) -> list[TrialResult]:
    """Run ``trials`` through ``executor.submit`` and return their results in order.

    ``executor`` is any ``concurrent.futures.Executor`` (a trial and its result are
    plain picklable dataclasses; the Drake model is built inside the worker); by
    default a local process pool (:func:`forceasm.sims.sweeps.default_executor`) is created and
    shut down. ``on_result(index, result)`` is called as each trial finishes.
    """
    settings = settings_from_data() if settings is None else settings
    jobs = [(trial, settings, keep_trace) for trial in trials]
    return sweeps.run_ordered(_run_one, jobs, executor=executor, on_result=on_result)


def success_rate(results: list[TrialResult], confidence: float = 0.95) -> dict:
    """Success rate over the *valid* runs with its Wilson score interval.

    Returns ``{"n": valid runs, "inserted": count, "rate", "low", "high", "invalid": count}``;
    the rate and bounds are NaN when no run is valid.
    """
    from scipy.stats import binomtest

    valid = [r for r in results if r.valid]
    inserted = sum(r.outcome == "inserted" for r in valid)
    out = {"n": len(valid), "inserted": inserted, "invalid": len(results) - len(valid)}
    if not valid:
        return out | {"rate": math.nan, "low": math.nan, "high": math.nan}
    ci = binomtest(inserted, len(valid)).proportion_ci(confidence_level=confidence, method="wilson")
    return out | {"rate": inserted / len(valid), "low": float(ci.low), "high": float(ci.high)}


def results_frame(results: list[TrialResult]):
    """One row per trial (parameters and outcome) as a ``pandas.DataFrame``."""
    import pandas as pd

    return pd.DataFrame([r.row() for r in results])


def wrist_for_stiffness(lateral_N_per_m: float, tilt_N_m_per_rad: float, b_m: float,
                        ram_damping_ratio_s: float) -> WristDesign:
    """The Fig. 6.5 device with a given lateral and tilt stiffness about O (Eq. 6.3 inverted).

    Eq. 6.3 gives ``S_xx = 3b²k/ℓ0²`` and ``S_θxθx = b²h²k/ℓ0²``, so their ratio ``h²/3``
    fixes ``h = sqrt(3 S_θx/S_xx)`` and then ``k = S_xx ℓ0²/(3b²)``; ``b`` stays free (it
    sets the axial and twist stiffness). Ram damping is ``ram_damping_ratio_s · k``.

    >>> w = wrist_for_stiffness(7500.0, 64.0, 0.04, 4e-3)
    >>> round(w.h_m, 6), round(w.ram_stiffness_N_per_m, 1)
    (0.16, 42500.0)
    """
    lateral = positive(lateral_N_per_m, "lateral_N_per_m")
    tilt = positive(tilt_N_m_per_rad, "tilt_N_m_per_rad")
    b = positive(b_m, "b_m")
    h = math.sqrt(3 * tilt / lateral)
    k = lateral * (b * b + h * h) / (3 * b * b)
    return WristDesign(b, h, k, nonnegative(ram_damping_ratio_s, "ram_damping_ratio_s") * k)


@dataclass(frozen=True)
class Cell:
    """One cell of a sweep: a trial space, its trial counts (reduced, full) and a wrist."""

    name: str
    space: TrialSpace
    n_reduced: int
    n_full: int
    wrist: WristDesign | None = None
    group: str = ""
    keys: tuple = ()


def _seed(name: str) -> int:
    import zlib

    return zlib.crc32(name.encode())


def landed_cells() -> list[Cell]:
    """The cells of the insertion model as first landed (tilt-stiff device, L = D/2, μ 0.05–0.2).

    Kept, with the landed device and friction of ``data/pham1979/insertion_landed.toml``,
    as the fixed trial set of the fast-contact comparison (:func:`comparison_trials`).

    - ``headline``: the Plate 6.1 peg (50.00 mm into 50.02 mm) carried by a robot with
      uniform ±1.0 or ±1.2 mm error per axis (the two figures the thesis gives), first
      with positional error only, then adding the drill-press tilts of 1.5°–2.5°;
    - ``drill_press``: every range of the drill-press trials at once;
    - ``rigid``: the same with the platform welded to the flange (baseline);
    - ``clearance_tilt``: clearance × initial tilt for a 12 mm peg;
    - ``ld_mu``: compliance offset L/D × friction for a 12 mm peg;
    - ``stiffness``: the wrist's tilt stiffness × L/D at fixed lateral stiffness.
    """
    d = fdata.load(DATA_FILE) | fdata.load(LANDED_FILE)
    mu = tuple(d["friction"])
    device = landed_wrist()
    plate_D = d["plate_6_1_peg_diameter"]
    plate_c = d["plate_6_1_hole_diameter"] - plate_D
    plate = dict(peg_diameter_m=(plate_D, plate_D), peg_length_m=(0.05, 0.05),
                 diametral_clearance_m=(plate_c, plate_c))
    drill = dict(peg_diameter_m=tuple(d["drill_press_peg_diameters"]),
                 peg_length_m=tuple(d["drill_press_peg_lengths"]),
                 diametral_clearance_m=tuple(d["drill_press_clearances"]),
                 lateral_error_m=tuple(d["drill_press_lateral_misalignments"]),
                 tilt_deg=tuple(d["drill_press_angular_misalignments"]), friction=mu)
    tilts = tuple(d["drill_press_angular_misalignments"])
    cells = []
    for rep in d["unimate_repeatability"]:
        tag = f"{rep * 1e3:.1f}"
        cells.append(Cell(f"unimate_{tag}mm", TrialSpace(**plate, lateral_error_m=(0.0, rep), tilt_deg=(0, 0),
                                                          friction=mu, lateral_mode="per_axis"),
                          2, 40, wrist=device, group="headline", keys=(("repeatability_mm", rep * 1e3), ("tilted", False))))
        cells.append(Cell(f"unimate_{tag}mm_tilted", TrialSpace(**plate, lateral_error_m=(0.0, rep), tilt_deg=tilts,
                                                                 friction=mu, lateral_mode="per_axis"),
                          1, 40, wrist=device, group="headline", keys=(("repeatability_mm", rep * 1e3), ("tilted", True))))
    cells.append(Cell("drill_press", TrialSpace(**drill), 2, 100, wrist=device, group="drill_press"))
    cells.append(Cell("unimate_1.2mm_rigid", TrialSpace(**plate, lateral_error_m=(0.0, 1.2e-3), tilt_deg=(0, 0),
                                                         friction=mu, lateral_mode="per_axis", rigid=True),
                      1, 20, group="rigid", keys=(("case", "Unimate ±1.2 mm, no tilt"),)))
    cells.append(Cell("drill_press_rigid", TrialSpace(**drill, rigid=True), 1, 20, group="rigid",
                      keys=(("case", "drill-press ranges"),)))
    small = dict(peg_diameter_m=(0.012, 0.012), peg_length_m=(0.025, 0.025))
    for clearance in (12e-6, 18e-6, 24e-6):
        for tilt in (0.0, 0.25, 0.5, 1.0, 1.5, 2.5):
            reduced = 1 if clearance != 18e-6 and tilt in (0.0, 1.0, 2.5) else 0
            cells.append(Cell(f"clearance_tilt_{clearance * 1e6:.0f}um_{tilt}deg", TrialSpace(
                **small, diametral_clearance_m=(clearance, clearance), lateral_error_m=(1.5e-3, 1.5e-3),
                tilt_deg=(tilt, tilt), friction=(0.1, 0.1)), reduced, 10, wrist=device, group="clearance_tilt",
                keys=(("clearance_um", clearance * 1e6), ("tilt_deg", tilt))))
    for ratio in (0.25, 0.5, 0.75, 1.0, 1.5):
        for friction in (0.05, 0.1, 0.2):
            reduced = 1 if ratio in (0.25, 0.5, 1.0) and friction in (0.05, 0.2) else 0
            cells.append(Cell(f"ld_mu_{ratio}_{friction}", TrialSpace(
                **small, diametral_clearance_m=(20e-6, 20e-6), lateral_error_m=(1e-3, 2e-3), tilt_deg=(0, 0),
                friction=(friction, friction), compliance_ratio=ratio), reduced, 10, wrist=device, group="ld_mu",
                keys=(("ld", ratio), ("mu", friction))))
    lateral = d["design_lateral_stiffness"]
    for tilt_stiffness in (4.0, 16.0, 64.0, 256.0):
        damping_ratio = min(d["ram_damping"] / d["ram_stiffness"], d["max_tilt_damping"] / tilt_stiffness)
        design = wrist_for_stiffness(lateral, tilt_stiffness, d["wrist_b"], damping_ratio)
        for ratio in (0.25, 0.5, 1.0):
            reduced = 1 if tilt_stiffness in (4.0, 64.0) else 0
            cells.append(Cell(f"stiffness_{tilt_stiffness:g}_{ratio}", TrialSpace(
                **small, diametral_clearance_m=(20e-6, 20e-6), lateral_error_m=(1e-3, 2e-3), tilt_deg=(0.5, 0.5),
                friction=(0.1, 0.1), compliance_ratio=ratio), reduced, 10, wrist=design, group="stiffness",
                keys=(("tilt_stiffness_N_m_per_rad", tilt_stiffness), ("ld", ratio))))
    return cells


#: Extra trials of every cell beyond ``trials_per_cell``, so that a cell keeps 30 valid runs when a
#: few stay over the penetration bound after the validity ladder (:func:`run_trials_valid`); the
#: first trials of a cell do not change with its count. The untilted Unimate cells had three already.
SPARE_TRIALS = 3
#: Cells that the second engine (MuJoCo, :mod:`forceasm.sims.mujoco_insertion`) also runs.
HEADLINE_CELLS = ("unimate_1.0mm", "unimate_1.0mm_tilted", "drill_12mm_12um_1.5deg_1mm", "twin_pegs")


def sweep_cells() -> list[Cell]:
    """The cells of the §6.4 / Ch. 7 reproduction and the design maps (``trials_per_cell`` each).

    Device of :func:`wrist_from_data`, pegs mounted at the platform (O at the root), μ the
    headline friction, unless a map varies it:

    - ``drill_press``: peg diameter 12/25/50 mm (length 2D) × diametral clearance 12/24 µm
      × tilt 1.5°/2.5° × lateral error 1/2 mm, tilt direction uniform (the per-direction
      rates come from the relative angle of each trial, :func:`direction_of`);
    - ``unimate``: the Plate 6.1 peg (50.00 mm into 50.02 mm, 100 mm long) with robot error
      uniform ±1.0 or ±1.2 mm per axis, without and with the drill-press tilts (uniform
      direction);
    - ``rigid``: the Unimate ±1.2 mm cell and a drill-press cell with the platform welded;
    - ``twin``: twin 12 mm pegs into twin holes (Ch. 7), Unimate ±1.0 mm, no tilt;
    - maps on the 12 × 25 mm peg, 20 µm, 1.5 mm lateral error, each for tilt towards and
      away: ``tilt_height`` (tilt 1.5°/2.5° × L/D = 0.5 or the root), ``tilt_stiffness``
      (2.5° tilt × tilt stiffness at the chosen lateral stiffness and b) and ``mu_tilt``
      (2.5° tilt × μ).
    """
    d = fdata.load(DATA_FILE)
    n = int(d["trials_per_cell"])
    mu = d["friction"]
    device = wrist_from_data()
    tilts = tuple(d["drill_press_angular_misalignments"])
    cells = []

    def add(name, group, keys, wrist=device, spare=SPARE_TRIALS, **space):
        space = dict(dict(friction=(mu, mu), mounting="root", lateral_mode="radial"), **space)
        cells.append(Cell(name, TrialSpace(**space), 0, n + spare, wrist=wrist, group=group, keys=tuple(keys)))

    ratio = d["drill_press_peg_length_over_diameter"]
    plate_D = d["plate_6_1_peg_diameter"]
    plate = dict(peg_diameter_m=(plate_D, plate_D), peg_length_m=(ratio * plate_D, ratio * plate_D),
                 diametral_clearance_m=(d["plate_6_1_hole_diameter"] - plate_D,) * 2, lateral_mode="per_axis")
    for rep in d["unimate_repeatability"]:
        for tilted in (False, True):
            add(f"unimate_{rep * 1e3:.1f}mm" + ("_tilted" if tilted else ""), "unimate",
                (("repeatability_mm", rep * 1e3), ("tilted", tilted)), **plate, lateral_error_m=(0.0, rep),
                tilt_deg=tilts if tilted else (0.0, 0.0))
    add("unimate_1.2mm_rigid", "rigid", (("case", "Unimate ±1.2 mm, no tilt"),), wrist=None, **plate,
        lateral_error_m=(0.0, 1.2e-3), tilt_deg=(0.0, 0.0), rigid=True)
    small = dict(peg_diameter_m=(0.012, 0.012), peg_length_m=(0.025, 0.025), diametral_clearance_m=(20e-6, 20e-6))
    add("drill_rigid", "rigid", (("case", "drill press: 12 × 25 mm, 1.5°, 1 mm"),), wrist=None, **small,
        lateral_error_m=(1e-3, 1e-3), tilt_deg=(1.5, 1.5), rigid=True)
    add("twin_pegs", "twin", (("case", "twin 12 mm pegs, Unimate ±1.0 mm"),), **small,
        lateral_error_m=(0.0, 1e-3), lateral_mode="per_axis", tilt_deg=(0.0, 0.0), twin_spacing_m=d["twin_spacing"])
    lateral_error = dict(**small, lateral_error_m=(1.5e-3, 1.5e-3))
    for direction in ("towards", "away"):
        for tilt in tilts:
            for ld in (0.5, 25 / 12):
                add(f"tilt_height_{tilt:g}deg_{ld:.2f}_{direction}", "tilt_height",
                    (("tilt_deg", tilt), ("ld", ld), ("direction", direction)), **lateral_error,
                    tilt_deg=(tilt, tilt), tilt_direction=direction, mounting="ratio", compliance_ratio=ld)
        for tilt in tilts[-1:]:
            for tilt_stiffness in (1.34, 5.35, 21.4, 85.7):
                design = wrist_for_stiffness(d["lateral_stiffness"], tilt_stiffness, d["wrist_b"], d["ram_damping_ratio"])
                add(f"tilt_stiffness_{tilt:g}deg_{tilt_stiffness:g}_{direction}", "tilt_stiffness",
                    (("tilt_deg", tilt), ("tilt_stiffness_N_m_per_rad", tilt_stiffness), ("direction", direction)),
                    wrist=design, **lateral_error, tilt_deg=(tilt, tilt), tilt_direction=direction)
        for tilt in tilts[-1:]:
            for friction in d["friction_axis"]:
                add(f"mu_tilt_{tilt:g}deg_{friction:g}_{direction}", "mu_tilt",
                    (("tilt_deg", tilt), ("mu", friction), ("direction", direction)), **lateral_error,
                    tilt_deg=(tilt, tilt), tilt_direction=direction, friction=(friction, friction))
    for D in (0.012, 0.025, 0.050):
        for c in d["drill_press_clearances"]:
            for tilt in tilts:
                for lateral in d["drill_press_lateral_misalignments"]:
                    add(f"drill_{D * 1e3:.0f}mm_{c * 1e6:.0f}um_{tilt:g}deg_{lateral * 1e3:.0f}mm",
                        "drill_press", (("D_mm", D * 1e3), ("clearance_um", c * 1e6), ("tilt_deg", tilt),
                                        ("lateral_mm", lateral * 1e3)),
                        peg_diameter_m=(D, D), peg_length_m=(ratio * D, ratio * D),
                        diametral_clearance_m=(c, c), lateral_error_m=(lateral, lateral), tilt_deg=(tilt, tilt))
    return cells


def direction_of(trial: Trial) -> str:
    """``"towards"`` or ``"away"``: on which side of the hole axis the peg's upper end leans.

    The cosine of the angle between the tilt azimuth and the lateral error's azimuth is
    negative for a peg leaning towards the axis; ``"none"`` without tilt or error.
    """
    if trial.tilt_rad == 0 or not any(trial.lateral_error_m):
        return "none"
    error_azimuth = math.atan2(trial.lateral_error_m[1], trial.lateral_error_m[0])
    return "towards" if math.cos(trial.tilt_azimuth_rad - error_azimuth) < 0 else "away"


def cell_trials(cell: Cell, *, full: bool, trials_per_cell: int | None = None) -> list[Trial]:
    """The deterministic trials of ``cell`` (seeded by its name): ``n_full`` or ``n_reduced`` of them.

    ``trials_per_cell`` overrides the count; the first ``n`` trials of a cell are the same
    for every count, so a larger sweep extends a smaller one.
    """
    n = trials_per_cell if trials_per_cell is not None else (cell.n_full if full else cell.n_reduced)
    return sample_trials(cell.space, n, seed=_seed(cell.name), wrist=cell.wrist, label=cell.name)


def landed_settings(settings: SimSettings | None = None) -> SimSettings:
    """The single-step configuration this model was first landed with: explicit rams, 0.05 ms, no refinement.

    The reference of the fast-contact comparison (:func:`configuration_comparison`).
    """
    settings = settings_from_data() if settings is None else settings
    return replace(settings, wrist_model="rams", time_step_s=5e-5, fine_time_step_s=None, initial_pose="rest",
                   force_limit_N=fdata.load(LANDED_FILE)["force_limit"])


def comparison_configurations() -> dict[str, SimSettings]:
    """The two configurations of the fast-contact comparison, on the landed model's trial semantics.

    ``"landed"``: :func:`landed_settings`; ``"fast"``: the data file's contact and
    step settings (implicit joint wrist, coarse step with fine impact windows) with
    the landed initial pose and stuck threshold, so only the numerics differ.
    """
    landed = landed_settings()
    return {"landed": landed, "fast": replace(settings_from_data(), initial_pose=landed.initial_pose,
                                              force_limit_N=landed.force_limit_N)}


def comparison_trials() -> list[Trial]:
    """The fixed trials on which configurations are compared: the first trial of every landed cell."""
    return [cell_trials(cell, full=True)[0] for cell in landed_cells()]


def configuration_comparison(configurations: dict[str, SimSettings], *, executor: Executor | None = None,
                             on_result: Callable[[int, TrialResult], None] | None = None):
    """Run :func:`comparison_trials` under each named configuration; one row per (trial, configuration).

    Columns: the trial label, the configuration name, outcome, validity, penetration,
    peak force, insertion time and the CPU seconds of the trial (a measurement of this
    machine, kept out of every other table).
    """
    import pandas as pd

    trials = comparison_trials()
    names = list(configurations)
    jobs = [(trial, configurations[name], False) for name in names for trial in trials]
    results = sweeps.run_ordered(_run_one, jobs, executor=executor, on_result=on_result)
    rows = []
    for (trial, _, _), name, result in zip(jobs, [n for n in names for _ in trials], results):
        rows.append(dict(trial=trial.label, configuration=name, outcome=result.outcome, valid=result.valid,
                         max_penetration_um=1e6 * result.max_penetration_m,
                         bound_um=1e6 * configurations[name].penetration_fraction * 0.5 * trial.diametral_clearance_m,
                         peak_force_N=result.peak_force_N, insertion_time_s=result.insertion_time_s,
                         simulated_s=result.simulated_s, cpu_s=result.timing.get("total_cpu_s", math.nan)))
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------- #
# a content-keyed result cache (claims, figures and tests share the runs)
# --------------------------------------------------------------------------- #


def engine_version() -> str:
    """``"drake <version>"`` of the installed Drake wheel (pydrake has no ``__version__``)."""
    from importlib.metadata import version

    return f"drake {version('drake')}"


@lru_cache(maxsize=1)
def model_hash() -> str:
    """Hash of what a trial's result depends on besides the trial and settings.

    The code that simulates a trial — this module down to the sweep section (which
    opens with :class:`TrialSpace`) and :mod:`forceasm.sims.wrist` — as syntax trees without
    docstrings, so that editing prose, comments or the sweep cells changes nothing; the
    values of the data files (not their reasons); the Drake version; and the numbers
    this model takes from :mod:`forceasm.wrist` (ram geometry and stiffness of a unit design).
    """
    import hashlib
    from pathlib import Path

    from forceasm import wrist

    digest = hashlib.sha256(engine_version().encode())
    here = Path(__file__).parent
    digest.update(sweeps.code_digest((here / "insertion.py").read_text(encoding="utf-8"), stop_at="TrialSpace").encode())
    digest.update(sweeps.code_digest((here / "wrist.py").read_text(encoding="utf-8")).encode())
    for rel in (DATA_FILE, LANDED_FILE):
        digest.update(repr(sorted(fdata.load(rel).items())).encode())
    for array in (*wrist.ram_endpoints(1.0, 2.0), wrist.stiffness_matrix(1.0, 2.0, 3.0)):
        digest.update(np.ascontiguousarray(array, dtype=float).tobytes())
    return digest.hexdigest()[:16]


def _cache_path(trial: Trial, settings: SimSettings, keep_trace: bool):
    import hashlib

    from forceasm import BUILD

    key = hashlib.sha256(repr((trial, settings, keep_trace, model_hash())).encode()).hexdigest()[:24]
    return BUILD / "sims" / "insertion" / f"{key}.pkl"


def run_trials_cached(trials: list[Trial], settings: SimSettings | None = None, *,
                      executor: Executor | None = None, keep_trace: bool = False) -> list[TrialResult]:
    """:func:`run_trials` with a result cache under ``build/sims/insertion/``.

    A result is reused only if the trial, the settings and the model (see
    :func:`model_hash`) are unchanged — the key hashes all of them — so a
    cached result is the result the code would compute now. ``build/`` is never
    committed.
    """
    settings = settings_from_data() if settings is None else settings
    jobs = [(trial, settings, keep_trace) for trial in trials]
    paths = [_cache_path(t, settings, keep_trace) for t in trials]
    return sweeps.run_cached(_run_one, jobs, paths, executor=executor)


#: The validity ladder's data (:func:`escalated_settings`).
VALIDITY_FILE = "pham1979/insertion_validity.toml"


def escalated_settings(settings: SimSettings | None = None, rung: int = 0) -> SimSettings:
    """``settings`` with the stiffer contact and finer impact step of the validity ladder's ``rung``.

    The rungs and their reasons are in ``data/pham1979/insertion_validity.toml``.

    >>> s = escalated_settings()
    >>> s.contact_stiffness_N_per_m, s.fine_time_step_s, s.time_step_s
    (10000000000.0, 1e-05, 0.002)
    >>> escalated_settings(rung=1).contact_stiffness_N_per_m
    100000000000.0
    """
    settings = settings_from_data() if settings is None else settings
    d = fdata.load(VALIDITY_FILE)
    rungs = len(d["escalated_contact_stiffness"])
    if int(rung) != rung or not 0 <= rung < rungs:
        raise ValueError(f"rung must be an integer in [0, {rungs}), got {rung!r}")
    return replace(settings, contact_stiffness_N_per_m=d["escalated_contact_stiffness"][rung],
                   fine_time_step_s=d["escalated_fine_time_step"][rung])


def ladder_rungs() -> int:
    """How many redos the validity ladder has (``data/pham1979/insertion_validity.toml``)."""
    return len(fdata.load(VALIDITY_FILE)["escalated_contact_stiffness"])


def run_trials_valid(trials: list[Trial], settings: SimSettings | None = None, *,
                     executor: Executor | None = None, cached: bool = True) -> tuple[list[TrialResult], list[int]]:
    """Run ``trials``; redo each run over the penetration bound up the rungs of :func:`escalated_settings`.

    Returns ``(results, escalated)``: a trial's result is its last run (valid or not) and
    ``escalated[i]`` how many redos it took (0 when its first run was valid). The bound is
    the model's rigidity test — a run whose contacts sank more than 10 % of the radial
    clearance has simulated a softer hole than the one drawn — so the redo asks the same
    trial of a stiffer contact rather than dropping it: dropping would bias the rates, since
    wedged pegs (whose two contacts carry ≈ F/2μ) break the bound far more often than free
    ones. Every run uses the cache of :func:`run_trials_cached` when ``cached``.
    """
    settings = settings_from_data() if settings is None else settings
    runner = run_trials_cached if cached else run_trials
    results = list(runner(trials, settings, executor=executor))
    escalated = [0] * len(results)
    for rung in range(ladder_rungs()):
        redo = [i for i, r in enumerate(results) if not r.valid]
        if not redo:
            break
        again = runner([trials[i] for i in redo], escalated_settings(settings, rung), executor=executor)
        for i, result in zip(redo, again):
            results[i], escalated[i] = result, rung + 1
    return results, escalated


def _is_complete(trials: list[Trial], settings: SimSettings) -> bool:
    """Whether every trial's result, and each redo it needs, is in the cache."""
    import pickle

    ladder = [settings] + [escalated_settings(settings, rung) for rung in range(ladder_rungs())]
    for trial in trials:
        for rung_settings in ladder:
            path = _cache_path(trial, rung_settings, False)
            if not path.is_file():
                return False
            if pickle.loads(path.read_bytes()).valid:
                break
    return True


def escalation_check(*, executor: Executor | None = None):
    """The first trial of every sweep cell at the sweep's settings and at :func:`escalated_settings`.

    The evidence that redoing only the runs over the bound does not bias a cell: where
    both runs of a trial are valid, the stiffer contact should give the same outcome.
    One row per trial: its cell and label, and outcome, validity and decided penetration
    (µm) of each run.
    """
    import pandas as pd

    cells = sweep_cells()
    trials = [cell_trials(cell, full=True, trials_per_cell=1)[0] for cell in cells]
    base = run_trials_cached(trials, executor=executor)
    stiff = run_trials_cached(trials, escalated_settings(), executor=executor)
    rows = []
    for cell, trial, first, second in zip(cells, trials, base, stiff):
        rows.append(dict(cell=cell.name, group=cell.group, trial=trial.label, outcome=first.outcome,
                         valid=first.valid, penetration_um=1e6 * first.max_penetration_decided_m,
                         escalated_outcome=second.outcome, escalated_valid=second.valid,
                         escalated_penetration_um=1e6 * second.max_penetration_decided_m))
    return pd.DataFrame(rows)


@lru_cache(maxsize=1)
def sweep_hash() -> str:
    """:func:`model_hash` extended by the validity ladder: what the sweep tables depend on.

    Adds the code of :func:`escalated_settings` and :func:`run_trials_valid` (syntax trees
    without docstrings) and the values of ``data/pham1979/insertion_validity.toml``, so the
    per-trial cache of first attempts (keyed by :func:`model_hash`) survives a change of
    the ladder while the tables made with another ladder become stale.
    """
    import hashlib
    import inspect

    digest = hashlib.sha256(model_hash().encode())
    for func in (escalated_settings, ladder_rungs, run_trials_valid):
        digest.update(sweeps.code_digest(inspect.getsource(func)).encode())
    digest.update(repr(sorted(fdata.load(VALIDITY_FILE).items())).encode())
    return digest.hexdigest()[:16]


def sweep(*, full: bool, executor: Executor | None = None, cached: bool = True,
          trials_per_cell: int | None = None, complete_cells_only: bool = False, cells: list[Cell] | None = None,
          settings: SimSettings | None = None, escalate: bool = True):
    """Run every cell of ``cells`` (default :func:`sweep_cells`); returns ``(per-trial, per-cell)`` DataFrames.

    With ``escalate`` a run over the penetration bound is redone at :func:`escalated_settings`
    (:func:`run_trials_valid`); the ``escalated`` column marks those rows and the cell
    table counts them. ``complete_cells_only`` runs nothing: it tabulates the cells whose
    every trial (and redo) is in the result cache (an interrupted sweep's finished part)
    and skips the others.
    """
    import pandas as pd

    cells = sweep_cells() if cells is None else cells
    settings = settings_from_data() if settings is None else settings
    per_cell = [cell_trials(c, full=full, trials_per_cell=trials_per_cell) for c in cells]
    if complete_cells_only:
        done = [_is_complete(trials, settings) if escalate else
                all(_cache_path(t, settings, False).is_file() for t in trials) for trials in per_cell]
        cells = [c for c, ok in zip(cells, done) if ok]
        per_cell = [trials for trials, ok in zip(per_cell, done) if ok]
    # Run the cells the claims rest on first, so that an interrupted sweep has tabulated them.
    first = {group: rank for rank, group in enumerate(("unimate", "drill_press", "twin", "rigid"))}
    order = sorted(range(len(cells)), key=lambda i: first.get(cells[i].group, len(first)))
    flat = [t for i in order for t in per_cell[i]]
    if escalate:
        results, escalated = run_trials_valid(flat, settings, executor=executor, cached=cached)
    else:
        results = (run_trials_cached if cached else run_trials)(flat, settings, executor=executor)
        escalated = [False] * len(results)
    ends = np.cumsum([len(per_cell[i]) for i in order])
    by_cell = {i: slice(end - len(per_cell[i]), end) for i, end in zip(order, ends)}
    results = [r for i in range(len(cells)) for r in results[by_cell[i]]]
    escalated = [e for i in range(len(cells)) for e in escalated[by_cell[i]]]
    rows, summary, start = [], [], 0
    for cell, trials in zip(cells, per_cell):
        mine, redone = results[start:start + len(trials)], escalated[start:start + len(trials)]
        start += len(trials)
        for r, e in zip(mine, redone):
            rows.append({"cell": cell.name, "group": cell.group, **dict(cell.keys), **r.row(), "escalated": e})
        if trials:
            summary.append({"cell": cell.name, "group": cell.group, **dict(cell.keys), **success_rate(mine),
                            **{o: sum(r.outcome == o for r in mine if r.valid) for o in OUTCOMES},
                            "escalated": sum(e > 0 for e in redone)})
    return pd.DataFrame(rows), pd.DataFrame(summary)


def main(argv=None) -> int:
    """``python -m forceasm.sims.insertion``: run the reduced sweep (the one ``make reproduce`` uses) and print its cells."""
    parser = argparse.ArgumentParser(prog="python -m forceasm.sims.insertion", description=main.__doc__ + (
        " The full sweep is `python -m forceasm sweep insertion`."))
    parser.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    with sweeps.default_executor(args.workers) as pool, sweeps.progress_bar("reduced insertion sweep"):
        trials, cells = sweep(full=False, executor=pool)
    print(cells.to_string(index=False))
    print(f"{len(trials)} trials, {time.perf_counter() - started:.0f} s wall")
    return 0


if __name__ == "__main__":
    from forceasm.sims.insertion import main as _main  # pickled trials must name forceasm.sims.insertion, not __main__

    sys.exit(_main())
