"""The work table as a multibody model (forceasm/sims/worktable.py): Pinocchio closures, Drake plant, statics, quantisation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from forceasm import data, worktable
from forceasm.conventions import rodrigues_to_matrix
from forceasm.sims import worktable as sim

pytest.importorskip("pinocchio")


def _random_reachable(n, seed=3):
    rng = np.random.default_rng(seed)
    T = np.column_stack([rng.uniform(-40, 40, 20 * n), rng.uniform(-40, 40, 20 * n), rng.uniform(280, 320, 20 * n)])
    R = rodrigues_to_matrix(rng.uniform(-0.1, 0.1, (20 * n, 3)))
    ok = worktable.reachable(R, T)
    return R[ok][:n], T[ok][:n]


# --------------------------------------------------------------------------- Pinocchio


def test_closure_residual_at_home_path_and_random_poses():
    *_, path_R, path_T = sim.path_schedule()
    R, T = _random_reachable(200)
    R = np.concatenate([R, path_R, [np.eye(3)]])
    T = np.concatenate([T, path_T, [[0.0, 0.0, worktable.pure_z_range()[0]]]])
    residuals = np.array([sim.closure_residuals(q) for q in sim.joint_coordinates(R, T)])
    assert residuals.shape == (len(R), 5)
    assert residuals.max() <= 1e-9


@settings(max_examples=25, deadline=None)
@given(st.floats(-30, 30), st.floats(-30, 30), st.floats(285, 320),
       st.lists(st.floats(-0.08, 0.08), min_size=3, max_size=3))
def test_closed_tree_carries_the_commanded_platform(x, y, z, rho):
    # rounded: a tilt of 1e-221 rad makes forceasm.worktable's AB·n̂ = 0 branch test overflow (reported)
    R, T = rodrigues_to_matrix(np.round(rho, 9)), np.array([x, y, z])
    assume(worktable.reachable(R, T))
    q = sim.joint_coordinates(R, T)
    R_tree, T_tree = sim.pinocchio_platform_pose(q)
    np.testing.assert_allclose(R_tree, R, atol=1e-12)
    np.testing.assert_allclose(T_tree, T, atol=1e-10)
    np.testing.assert_allclose(q[sim.LENGTH_COORDINATES] * 1e3, worktable.inverse_kinematics(R, T), atol=1e-10)


def test_a_wrong_configuration_is_not_closed():
    """The residual is a real test: moving one jack alone opens its pin C by the length change."""
    q = sim.joint_coordinates(np.eye(3), [0.0, 0.0, 300.0])
    q[sim.LENGTH_COORDINATES[1]] += 1e-3  # jack 2 one millimetre longer
    residuals = sim.closure_residuals(q)
    assert residuals[0] == pytest.approx(1.0, rel=1e-9)
    assert np.all(residuals[1:3] < 1e-9)


def test_pinocchio_forward_kinematics_matches_the_brown_port():
    for legs in ([300.0] * 6, [310.0, 340.0, 325.0, 305.0, 330.0, 345.0]):
        R_pin, T_pin, q = sim.pinocchio_forward_kinematics(legs)
        R_fk, T_fk, _ = worktable.forward_kinematics(legs)
        np.testing.assert_allclose(T_pin, T_fk, atol=1e-9)
        np.testing.assert_allclose(R_pin, R_fk, atol=1e-9)
        assert sim.closure_residuals(q).max() < 1e-9
    # the inventory's golden home pose (§5.2.3): T = (0, 0, 276.845807) mm
    np.testing.assert_allclose(sim.pinocchio_forward_kinematics([300.0] * 6)[1], [0, 0, 276.845807], atol=1e-6)


def test_pinocchio_forward_kinematics_rejects_legs_out_of_range():
    with pytest.raises(worktable.WorkspaceError, match="jack 3"):
        sim.pinocchio_forward_kinematics([300.0, 300.0, 299.0, 300.0, 300.0, 300.0])
    with pytest.raises(ValueError, match="legs must have shape"):
        sim.pinocchio_forward_kinematics([300.0] * 5)


def test_mobility_of_the_model_is_six():
    """27 joint coordinates minus 21 independent closure equations = 6 = Kutzbach's F of §5.2.1."""
    import pinocchio as pin

    table = sim.pinocchio_table()
    assert table.model.nq == 27 and len(table.constraints) == 5
    q = sim.joint_coordinates(np.eye(3), [5.0, -3.0, 300.0])
    h = 1e-7

    def residual(x):
        pin.forwardKinematics(table.model, table.data, x)
        out = []
        for c in table.constraints:
            M1 = table.data.oMi[c.joint1_id] * c.joint1_placement
            M2 = table.data.oMi[c.joint2_id] * c.joint2_placement
            out.append(M2.translation - M1.translation if c.type == pin.ContactType.CONTACT_3D
                       else pin.log6(M1.inverse() * M2).vector)
        return np.concatenate(out)

    f0 = residual(q)
    J = np.column_stack([(residual(q + h * e) - f0) / h for e in np.eye(27)])
    assert np.linalg.matrix_rank(J, tol=1e-5) == 21


def test_joint_coordinates_rejects_bad_input():
    with pytest.raises(ValueError):
        sim.joint_coordinates(np.eye(3), [0.0, 0.0])
    with pytest.raises(ValueError):
        sim.closure_residuals(np.zeros(26))


# --------------------------------------------------------------------------- Drake


def test_drake_tree_matches_pinocchio_body_for_body():
    """Same joint frames and conventions: at any coordinates every body sits where Pinocchio puts it."""
    import pinocchio as pin
    from pydrake.multibody.plant import AddMultibodyPlant
    from pydrake.systems.framework import DiagramBuilder

    plant, _ = AddMultibodyPlant(sim.plant_configuration(), DiagramBuilder())
    table = sim.add_worktable(plant)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(0)
    q = sim.joint_coordinates(np.eye(3), [3.0, -4.0, 300.0]) + rng.normal(0.0, 0.05, 27)
    plant.SetPositions(context, sim.drake_positions(table, q))
    np.testing.assert_allclose(sim.coordinates_from_drake(table, plant.GetPositions(context)), q, atol=0)
    pt = sim.pinocchio_table()
    pin.forwardKinematics(pt.model, pt.data, q)
    for k in range(3):
        for name, joint_name in ((f"jack{2 * k + 1}_nut", f"jack{2 * k + 1}_prismatic"),
                                 (f"jack{2 * k + 2}_nut", f"jack{2 * k + 2}_prismatic"),
                                 (f"pair{k + 1}_link_CD", f"pair{k + 1}_pin_C"),
                                 (f"platform_third{k + 1}", f"pair{k + 1}_bearing_E")):
            X = plant.EvalBodyPoseInWorld(context, table.bodies[name])
            M = pt.data.oMi[pt.model.getJointId(joint_name)]
            np.testing.assert_allclose(X.translation(), M.translation, atol=1e-14)
            np.testing.assert_allclose(X.rotation().matrix(), M.rotation, atol=1e-14)
    masses = sum(b.default_mass() for b in table.bodies.values())
    expected = data.value(sim.SIM_DATA, "platform_mass") + 6 * (data.value(sim.SIM_DATA, "screw_mass")
                                                                + data.value(sim.SIM_DATA, "nut_mass")) \
        + 3 * sum(data.value(sim.SIM_DATA, "link_mass"))
    assert masses == pytest.approx(expected)


def test_plant_has_six_servo_jacks_and_sap_closures():
    from pydrake.multibody.plant import AddMultibodyPlant
    from pydrake.systems.framework import DiagramBuilder

    plant, _ = AddMultibodyPlant(sim.plant_configuration(), DiagramBuilder())
    table = sim.add_worktable(plant)
    plant.Finalize()
    assert plant.num_positions() == 27 and plant.num_actuators() == 6
    assert plant.num_constraints() == 5
    assert plant.get_discrete_contact_approximation().name == "kSap"
    assert [j.name() for j in table.jacks] == [f"jack{i}_prismatic" for i in range(1, 7)]


def test_add_worktable_refuses_a_plant_without_sap():
    from pydrake.multibody.plant import MultibodyPlant

    with pytest.raises(ValueError, match="sap"):
        sim.add_worktable(MultibodyPlant(time_step=0.0))


@pytest.fixture(scope="module")
def path_run():
    return sim.simulate_path()


def test_simulated_pose_matches_commanded_pose_at_nodes(path_run):
    tol_T, tol_R = data.value(sim.SIM_DATA, "pose_tolerance")
    nodes = path_run.node >= 0
    assert sorted(path_run.node[nodes]) == list(range(data.value(sim.SIM_DATA, "path_micro_movements") + 1))
    dT, dR = sim.pose_error(path_run.R[nodes], path_run.T[nodes], path_run.node_R[path_run.node[nodes]],
                            path_run.node_T[path_run.node[nodes]])
    assert dT.max() <= tol_T and dR.max() <= tol_R
    # the motion is real: the centroid travels the whole macro-move
    assert np.linalg.norm(path_run.T[-1] - path_run.T[0]) > 70.0


def test_simulated_pose_matches_forward_kinematics_of_simulated_legs(path_run):
    tol_T, tol_R = data.value(sim.SIM_DATA, "pose_tolerance")
    R_fk, T_fk = sim.forward_kinematics_of(path_run.legs)
    dT, dR = sim.pose_error(path_run.R, path_run.T, R_fk, T_fk)
    assert dT.max() <= tol_T and dR.max() <= tol_R


def test_jacks_track_their_ramps_within_one_step_of_travel(path_run):
    """The discrete servo lags its ramp by about one time step of travel (3 mm/s x 1 ms = 3 µm)."""
    speed, dt = data.value(sim.SIM_DATA, "jack_speed"), data.value(sim.SIM_DATA, "time_step")
    lag = np.abs(path_run.legs - path_run.commanded_legs)
    assert lag.max() <= 1.05 * speed * dt
    assert lag[path_run.node >= 0].max() < 1e-4  # settled at the nodes: only the sag under gravity


def test_path_speeds_respect_oper1_limit():
    arrivals, departures, legs, _, _ = sim.path_schedule()
    rates = np.abs(np.diff(legs, axis=0)) / (arrivals[1:] - departures[:-1])[:, None]
    assert rates.max() <= worktable.step_rate_limit() * worktable.dtabl().step_length


# --------------------------------------------------------------------------- statics and quantisation


def test_leg_jacobian_matches_pure_z_motion():
    """Along the pure-z line every leg grows at the same rate: J's z column has six equal entries."""
    J = sim.leg_jacobian(np.eye(3), [0.0, 0.0, 300.0])
    np.testing.assert_allclose(J[:, 2], J[0, 2], rtol=1e-7)
    assert 0.0 < J[0, 2] < 1.0


def test_drake_statics_converge_to_the_jacobian_prediction():
    R, T = sim.reference_pose()
    force = data.value(sim.SIM_DATA, "assembly_force")
    predicted = sim.stiffness_displacement(R, T, [0, 0, -force, 0, 0, 0], sim.servo_gains()[0] * 1e-3)
    limit = sim.drake_static_deflection_limit()
    assert limit[2] == pytest.approx(predicted[2], rel=1e-5)
    np.testing.assert_allclose(limit[:2], 0.0, atol=1e-8)
    # the coarser step is softer (SAP's closure compliance), by about the step ratio squared
    coarse, fine = (sim.drake_static_deflection(h, data.value(sim.SIM_DATA, "statics_duration"))[2] - predicted[2]
                    for h in data.value(sim.SIM_DATA, "statics_time_steps"))
    assert coarse / fine == pytest.approx(4.0, rel=0.05)


def test_drake_compliance_matrix_is_the_inverse_of_jt_k_j():
    """Every load direction (forces and couples about the centroid) in the zero-step limit, not only the vertical."""
    R, T = sim.reference_pose()
    k = sim.servo_gains()[0] * 1e-3
    loads = np.diag([100.0, 100.0, 100.0, 1e4, 1e4, 1e4])  # N, N·mm
    for wrench in loads:
        predicted = sim.stiffness_displacement(R, T, wrench, k)
        measured = sim.drake_static_deflection_limit(wrench)
        np.testing.assert_allclose(measured[:3], predicted[:3], rtol=1e-4, atol=1e-8)  # mm
        np.testing.assert_allclose(measured[3:], predicted[3:], rtol=1e-4, atol=1e-11)  # rad


def test_quantisation_linearisation_matches_exact_forward_kinematics():
    R, T = _random_reachable(5, seed=11)
    position, rotation = sim.quantisation_error(R, T)
    for k in range(len(R)):
        legs = sim.quantise_legs(worktable.inverse_kinematics(R[k], T[k]))
        R_q, T_q, _ = worktable.forward_kinematics(legs)
        dT, dR = sim.pose_error(R_q, T_q, R[k], T[k])
        assert dT == pytest.approx(position[k], rel=1e-4, abs=1e-9)
        assert dR == pytest.approx(rotation[k], rel=1e-4, abs=1e-12)


def test_quantise_legs_whole_steps():
    step = worktable.dtabl().step_length
    legs = sim.quantise_legs([300.0, 300.006, 300.007, 312.7, 349.99, 325.0])
    steps = (legs - 300.0) / step
    np.testing.assert_allclose(steps, np.rint(steps), atol=1e-9)
    np.testing.assert_allclose(legs[:4], [300.0, 300.0, 300.0 + step, 312.7], atol=1e-12)
    with pytest.raises(ValueError):
        sim.quantise_legs([300.0] * 5)


def test_pose_error_zero_and_known_rotation():
    dT, dR = sim.pose_error(np.eye(3), [1.0, 2.0, 3.0], rodrigues_to_matrix([0.0, 0.0, 2 * np.tan(0.005)]),
                            [1.0, 2.0, 7.0])
    assert dT == pytest.approx(4.0) and dR == pytest.approx(0.01)


# --------------------------------------------------------------------------- drive chains (Fig. 5.6)


def test_drive_chain_is_at_zero_at_home_and_places_the_nuts():
    R0, T0, _ = worktable.forward_kinematics([300.0] * 6)
    coordinates = sim.motor_chain_coordinates(R0, T0)
    np.testing.assert_allclose(coordinates[:, 0], 0.0, atol=1e-9)  # motor angle: NULEG's zero
    np.testing.assert_allclose(coordinates[:, 3], 0.0, atol=1e-9)  # screw at ALEG0
    R, T = _random_reachable(20, seed=5)
    assert max(sim.drive_chain_residual(Rk, Tk) for Rk, Tk in zip(R, T)) < 1e-9


def test_drive_chain_reproduces_nuleg_hooke_correction():
    """At T = (0, 0, 290) the screw alone needs 892.615 steps; NULEG's Hooke correction makes it 893.57 / 893.56."""
    R, T = np.eye(3), [0.0, 0.0, 290.0]
    ours = sim.motor_step_count(R, T)
    nuleg = worktable.motor_steps(R, T)
    listing = -(nuleg.angle_1 + nuleg.angle_2) * 100 / 3.1415926 + 200 * nuleg.turns
    np.testing.assert_allclose(ours, listing, atol=1e-5)
    np.testing.assert_array_equal(np.trunc(ours).astype(int), nuleg.nstep)
    pure_screw = (worktable.inverse_kinematics(R, T) - 300.0) / worktable.dtabl().step_length
    assert np.all(ours - pure_screw > 0.9)  # the universal joint adds almost a step


def test_nuleg_skips_up_to_a_degree_of_motor_turn_near_whole_turns():
    """Within 1° of a whole screw turn NULEG drops ANGL2; the drive chain's count stays continuous."""
    from scipy import optimize

    target = 300.0 + 4 * worktable.dtabl().pitch + 0.003  # 0.003 mm past four whole turns: |SCREW| = 0.43°
    z = optimize.brentq(lambda h: worktable.inverse_kinematics(np.eye(3), [0, 0, h])[0] - target, 280, 320, xtol=1e-12)
    ours = sim.motor_step_count(np.eye(3), [0.0, 0.0, z])
    nuleg = worktable.motor_steps(np.eye(3), [0.0, 0.0, z])
    assert np.all(nuleg.angle_2 == 0.0)
    lost = ours - 800.0
    assert np.all((lost > 0.2) & (lost < 100 / 180))  # between the screw's 0.24 step and 1°·100/π
    nearby = sim.motor_step_count(np.eye(3), [0.0, 0.0, z + 1e-4])
    assert np.all(np.abs(nearby - ours) < 0.05)  # continuous in the pose
