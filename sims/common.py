"""Shared Drake set-up: an explicit plant configuration and a trivial smoke model."""

from __future__ import annotations


def plant_config(*, time_step: float, contact_model: str = "point",
                 discrete_contact_approximation: str = "sap",
                 penetration_allowance: float = 1e-4, stiction_tolerance: float = 1e-4,
                 sap_near_rigid_threshold: float = 1.0):
    """``MultibodyPlantConfig`` with every field that changes behaviour set explicitly.

    ``time_step`` is in seconds, ``penetration_allowance`` in metres,
    ``stiction_tolerance`` in m/s.
    """
    from pydrake.multibody.plant import MultibodyPlantConfig

    return MultibodyPlantConfig(
        time_step=time_step,
        contact_model=contact_model,
        discrete_contact_approximation=discrete_contact_approximation,
        penetration_allowance=penetration_allowance,
        stiction_tolerance=stiction_tolerance,
        sap_near_rigid_threshold=sap_near_rigid_threshold,
        contact_surface_representation="polygon",
        adjacent_bodies_collision_filters=True,
    )


def falling_box(duration_s: float = 0.5, time_step_s: float = 1e-3) -> float:
    """Drop a 1 kg box under gravity (no contact) and return its height after ``duration_s``.

    A smoke test of the Drake install: the result must equal ``−½ g t²`` to the
    accuracy of the discrete (semi-implicit Euler) integrator.
    """
    from pydrake.math import RigidTransform
    from pydrake.multibody.plant import AddMultibodyPlant
    from pydrake.multibody.tree import SpatialInertia
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(plant_config(time_step=time_step_s), builder)
    box = plant.AddRigidBody("box", SpatialInertia.SolidBoxWithMass(1.0, 0.1, 0.1, 0.1))
    plant.Finalize()
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    plant.SetFreeBodyPose(context, box, RigidTransform())
    simulator.AdvanceTo(duration_s)
    return float(plant.EvalBodyPoseInWorld(context, box).translation()[2])
