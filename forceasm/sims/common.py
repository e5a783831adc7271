"""Shared Drake set-up: an explicit plant configuration and a trivial smoke model."""

from __future__ import annotations


def plant_config(*, time_step: float, contact_model: str = "point",
                 discrete_contact_approximation: str = "sap",
                 penetration_allowance: float = 1e-4, stiction_tolerance: float = 1e-4,
                 sap_near_rigid_threshold: float = 1.0, use_sampled_output_ports: bool = True):
    """``MultibodyPlantConfig`` with every field set explicitly.

    ``time_step`` is in seconds, ``penetration_allowance`` in metres,
    ``stiction_tolerance`` in m/s. ``sap_near_rigid_threshold`` affects SAP contact
    only, not SAP constraints.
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
        use_sampled_output_ports=use_sampled_output_ports,
    )


def point_contact_properties(*, stiffness_N_per_m: float, dissipation_s_per_m: float, friction: float):
    """``ProximityProperties`` for point contact with a pair stiffness ``stiffness_N_per_m``.

    Drake combines the point stiffnesses of two geometries in series, so each geometry
    gets ``2k`` for the pair to have ``k``; ``dissipation_s_per_m`` is Hunt–Crossley's,
    ``friction`` both the static and the dynamic Coulomb coefficient.
    """
    from pydrake.geometry import AddContactMaterial, ProximityProperties
    from pydrake.multibody.plant import CoulombFriction

    props = ProximityProperties()
    AddContactMaterial(dissipation=dissipation_s_per_m, point_stiffness=2.0 * stiffness_N_per_m,
                       friction=CoulombFriction(friction, friction), properties=props)
    return props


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
