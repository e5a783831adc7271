"""Pham's compliant wrist (1979, Ch. 6) as a Drake model.

A platform is carried by a base through six spring-loaded rams with spheric pairs at
both ends (Fig. 6.1, Plate 6.2). In the simplified geometry of Fig. 6.5 adjacent rams
meet in pairs: base points A, B, C at ``z = -h`` and platform points D, E, F at ``z = 0``
in the device frame (i, j, k) whose origin O is the platform centroid (the geometry
and the ram order of Eq. 6.1 come from :mod:`forceasm.wrist`).

Each ram is a Drake ``LinearSpringDamper`` (axial force only, as the thesis assumes
for frictionless spheric pairs, Eq. 6.2). :func:`measured_stiffness_matrix` recovers
the 6×6 stiffness about O from the simulator by central differences, to compare with
[S] = [a]ᵀ k [a] of Eq. 6.3 (``forceasm.wrist.stiffness_matrix``, :func:`stiffness_matrix_si`).

:func:`add_joint_wrist` is the same device linearised about its rest pose: Eq. 6.3's
diagonal stiffness (and the rams' stiffness-proportional damping) on a chain of three
prismatic and three revolute joints at O, driven by PD-controlled actuators whose
desired state is the rest pose. Drake's SAP-family discrete solvers (``lagged``
included) integrate those actuators implicitly, so the wrist no longer bounds the time
step as the explicit ``LinearSpringDamper`` rams do (c·dt/I < 2).

Units are SI throughout (m, N, N/m, N·s/m); the thesis works in mm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forceasm import wrist
from forceasm.conventions import from_drake, rotvec_to_matrix
from forceasm.validation import as_array, nonnegative, positive


@dataclass(frozen=True)
class WristDesign:
    """Dimensions and spring rates of the device of Fig. 6.5 (SI units).

    ``b_m``: half-side of the base triangle (the base side is 2b, the platform side b);
    ``h_m``: base-to-platform height; ``ram_stiffness_N_per_m``: the spring rate k of
    each ram (Eq. 6.2); ``ram_damping_N_s_per_m``: the viscous damping of each ram
    (the thesis models none; it only settles the dynamics).
    """

    b_m: float
    h_m: float
    ram_stiffness_N_per_m: float
    ram_damping_N_s_per_m: float = 0.0

    def __post_init__(self):
        positive(self.b_m, "b_m")
        positive(self.h_m, "h_m")
        positive(self.ram_stiffness_N_per_m, "ram_stiffness_N_per_m")
        nonnegative(self.ram_damping_N_s_per_m, "ram_damping_N_s_per_m")

    @property
    def ram_length_m(self) -> float:
        """Free length ``l0 = sqrt(b² + h²)`` of every ram (Fig. 6.5), m."""
        return 1e-3 * wrist.free_length(1e3 * self.b_m, 1e3 * self.h_m)


def ram_endpoints_m(design: WristDesign) -> tuple[np.ndarray, np.ndarray]:
    """Base and platform ends (m) of rams 1..6 in (i, j, k): ``forceasm.wrist.ram_endpoints`` (Fig. 6.5)."""
    base_mm, platform_mm = wrist.ram_endpoints(1e3 * design.b_m, 1e3 * design.h_m)
    return 1e-3 * base_mm, 1e-3 * platform_mm


def stiffness_matrix_si(design: WristDesign) -> np.ndarray:
    """Eq. 6.3 ``[S] = [a]ᵀ k [a]`` about O in SI (N/m, N, N·m/rad) from ``forceasm.wrist.stiffness_matrix``.

    >>> S = stiffness_matrix_si(WristDesign(0.030, 0.020, 2000.0))
    >>> print(np.diag(S)[:3].round(3), np.diag(S)[3:].round(6))
    [4153.846 4153.846 3692.308] [0.553846 0.553846 2.492308]
    """
    S_mm = wrist.stiffness_matrix(1e3 * design.b_m, 1e3 * design.h_m, 1e-3 * design.ram_stiffness_N_per_m)
    # Blocks: N/mm -> N/m (x1e3), N -> N (x1), N·mm/rad -> N·m/rad (x1e-3).
    scale = np.block([[np.full((3, 3), 1e3), np.ones((3, 3))], [np.ones((3, 3)), np.full((3, 3), 1e-3)]])
    return S_mm * scale


def add_wrist(plant, base_body, platform_body, design: WristDesign, R_body_device=None) -> list:
    """Add the six rams of ``design`` between ``base_body`` and ``platform_body``.

    Both body frames have their origin at O (the base body's at the rest position of
    O) and share the orientation ``R_body_device`` relative to the device frame
    (i, j, k) of Fig. 6.5 (default: identity; a half-turn about i hangs the platform
    below the base with the body z axis up). Returns the ``LinearSpringDamper``s.
    """
    from pydrake.multibody.tree import LinearSpringDamper

    R = np.eye(3) if R_body_device is None else as_array(R_body_device, "R_body_device", (3, 3))
    base_ends, platform_ends = ram_endpoints_m(design)
    rams = []
    for p_base, p_platform in zip(base_ends, platform_ends):
        rams.append(plant.AddForceElement(LinearSpringDamper(
            base_body, R @ p_base, platform_body, R @ p_platform, design.ram_length_m,
            design.ram_stiffness_N_per_m, design.ram_damping_N_s_per_m)))
    return rams


#: Joint axes of :func:`add_joint_wrist` in the flange body frame, in the order of the
#: displacement ``[x, y, z, θx, θy, θz]`` about O.
JOINT_WRIST_AXES = ("x", "y", "z", "x", "y", "z")


def add_joint_wrist(plant, base_body, platform_body, design: WristDesign, R_body_device=None):
    """Add the linearised device between ``base_body`` and ``platform_body`` as six PD-driven joints.

    The chain is base → three prismatic joints along the base body's x, y, z → three
    revolute joints about x, y, z through O → (weld) platform, with massless links,
    so the joint coordinates are the platform displacement ``[δp; δθ]`` about O to
    first order. Joint ``i`` carries a PD-controlled actuator of gains
    ``(S_ii, (c/k) S_ii)``: the diagonal of Eq. 6.3 (:func:`stiffness_matrix_si`,
    rotated by ``R_body_device``, which must be a signed permutation so the
    stiffness stays diagonal) and the rams' damping ``c [a]ᵀ[a] = (c/k) [S]``. The
    actuators belong to a new model instance ``"wrist"`` whose desired-state port must
    be fed the rest state (zeros); the instance is returned.
    """
    from pydrake.math import RigidTransform
    from pydrake.multibody.tree import PdControllerGains, PrismaticJoint, RevoluteJoint, SpatialInertia

    R = np.eye(3) if R_body_device is None else as_array(R_body_device, "R_body_device", (3, 3))
    if not np.allclose(np.abs(R) @ np.ones(3), 1.0) or not np.allclose(np.abs(R).T @ np.ones(3), 1.0):
        raise ValueError("R_body_device must be a signed permutation matrix for a diagonal joint stiffness")
    flip = np.kron(np.eye(2), R)
    stiffness = np.diag(flip @ stiffness_matrix_si(design) @ flip.T)
    damping_per_stiffness = design.ram_damping_N_s_per_m / design.ram_stiffness_N_per_m
    instance = plant.AddModelInstance("wrist")
    parent = base_body
    for i, axis_name in enumerate(JOINT_WRIST_AXES):
        axis = np.eye(3)["xyz".index(axis_name)]
        child = plant.AddRigidBody(f"wrist_link_{i}", instance, SpatialInertia.Zero())
        joint_type = PrismaticJoint if i < 3 else RevoluteJoint
        joint = plant.AddJoint(joint_type(f"wrist_{'xyz'[i % 3]}_{'slide' if i < 3 else 'turn'}",
                                          parent.body_frame(), child.body_frame(), axis))
        actuator = plant.AddJointActuator(f"wrist_drive_{i}", joint)
        actuator.set_controller_gains(PdControllerGains(p=stiffness[i], d=damping_per_stiffness * stiffness[i]))
        parent = child
    # Welded, not jointed, so all six actuators belong to the "wrist" instance.
    plant.WeldFrames(parent.body_frame(), platform_body.body_frame(), RigidTransform())
    return instance


def measured_stiffness_matrix(design: WristDesign, *, step_m: float = 1e-7,
                              step_rad: float = 1e-7) -> np.ndarray:
    """6×6 stiffness of the Drake wrist about O in (i, j, k), by central differences.

    Builds a plant with the base welded to the world and the platform free, displaces
    the platform by ``±step`` along each of ``[x, y, z, θx, θy, θz]`` (rotations about O)
    and differentiates the ram forces on it: ``K[:, j] = -∂w/∂d_j``, where ``w = [f; τ]``
    is the wrench of the rams on the platform about O (forceasm order; Drake's
    generalized forces of a free body are ``[τ; f]`` and are converted). Gravity is off.
    Compare with Eq. 6.3, ``(k/l0²) diag(3b², 3b², 6h², b²h², b²h², 2b⁴)``.
    """
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.multibody.tree import MultibodyForces, SpatialInertia

    positive(step_m, "step_m")
    positive(step_rad, "step_rad")
    plant = MultibodyPlant(time_step=0.0)
    base = plant.AddRigidBody("wrist_base", SpatialInertia.SolidBoxWithMass(1.0, 0.1, 0.1, 0.1))
    platform = plant.AddRigidBody("wrist_platform", SpatialInertia.SolidBoxWithMass(0.1, 0.05, 0.05, 0.01))
    plant.WeldFrames(plant.world_frame(), base.body_frame(), RigidTransform())
    add_wrist(plant, base, platform, WristDesign(design.b_m, design.h_m, design.ram_stiffness_N_per_m, 0.0))
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    plant.Finalize()
    context = plant.CreateDefaultContext()
    forces = MultibodyForces(plant)

    def ram_wrench(displacement: np.ndarray) -> np.ndarray:
        pose = RigidTransform(RotationMatrix(rotvec_to_matrix(displacement[3:])), displacement[:3])
        plant.SetFreeBodyPose(context, platform, pose)
        forces.SetZero()
        plant.CalcForceElementsContribution(context, forces)
        return from_drake(plant.CalcGeneralizedForces(context, forces))

    steps = np.array([step_m] * 3 + [step_rad] * 3)
    stiffness = np.empty((6, 6))
    for j in range(6):
        delta = np.zeros(6)
        delta[j] = steps[j]
        stiffness[:, j] = -(ram_wrench(delta) - ram_wrench(-delta)) / (2 * steps[j])
    return stiffness
