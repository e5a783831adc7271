"""Tests of forceasm.sims.fixture: the Schimmels & Peshkin damper law in Drake (EXTENSION).

The controller mapping (D = A⁻¹ at the world origin → PlanarJoint generalized force)
is checked against Drake's own spatial-force machinery; one golden insertion of the
1992 §VII design and a few random ones are compared with forceasm.quasistatic, and
two friction cases of the 1994 design with forceasm.friction.
"""

from __future__ import annotations

import dataclasses
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from forceasm import fixtures, friction, quasistatic
from forceasm.sims import fixture as sim

finite = st.floats(-3.0, 3.0, allow_nan=False)
states = st.tuples(*[finite] * 6)


@pytest.fixture(scope="module")
def fixture92():
    return quasistatic.example_fixture()


@pytest.fixture(scope="module")
def settings92():
    return sim.settings_from_data(sim.DATA_1992)


# --------------------------------------------------------------------------- #
# controller mapping (no Drake)
# --------------------------------------------------------------------------- #


@settings(max_examples=40, deadline=None)
@given(states)
def test_origin_twist_is_the_documented_jacobian_and_inverts(state):
    q, qd = np.array(state[:3]), np.array(state[3:])
    x, y = q[:2]
    J = np.array([[1.0, 0.0, y], [0.0, 1.0, -x], [0.0, 0.0, 1.0]])    # forceasm.quasistatic docstring
    t = sim.origin_twist(q, qd)[0]
    np.testing.assert_allclose(t, J @ qd, atol=1e-12)
    np.testing.assert_allclose(sim.joint_velocities_for(q, t)[0], qd, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(states)
def test_damper_force_is_J_transpose_wrench_and_conserves_power(state):
    fixture = quasistatic.example_fixture()
    D = np.linalg.inv(fixture.A)
    q, qd = np.array(state[:3]), np.array(state[3:])
    tau = sim.damper_generalized_force(q, qd, fixture.v0, D)[0]
    t = sim.origin_twist(q, qd)[0]
    F = D @ (fixture.v0 - t)
    x, y = q[:2]
    J = np.array([[1.0, 0.0, y], [0.0, 1.0, -x], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(tau, J.T @ F, atol=1e-10)
    assert tau @ qd == pytest.approx(F @ t, abs=1e-9)              # the same power in both descriptions
    np.testing.assert_allclose(sim._damper_force(q, qd, fixture.v0, D), tau, atol=1e-10)


def test_damper_balances_the_designed_unit_forces_at_rest(fixture92):
    """At q* at rest the damper pushes with D v0; the fixels balance it with φ = −W⁻¹ D v0 = [1, 1, 1] (Eq. 61)."""
    D = np.linalg.inv(fixture92.A)
    tau = sim.damper_generalized_force(np.zeros(3), np.zeros(3), fixture92.v0, D)[0]
    np.testing.assert_allclose(np.linalg.solve(fixture92.wrench_matrix, -tau), [1.0, 1.0, 1.0], atol=1e-12)


def test_damping_center_is_the_normal_form_point_and_decouples(fixture92):
    D = np.linalg.inv(fixture92.A)
    c = sim.damping_center(D)
    np.testing.assert_allclose(c, fixtures.normal_form(fixture92.A)[0], atol=1e-12)
    Dc = sim.damping_at(D, c)
    np.testing.assert_allclose(Dc[:2, 2], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.inv(Dc), fixtures.normal_form(fixture92.A)[1], atol=1e-12)


def test_bad_inputs_raise_value_error(fixture92, settings92):
    with pytest.raises(ValueError, match="positive definite"):
        sim.damping_center(-np.eye(3))
    with pytest.raises(ValueError, match="time_step_s"):
        dataclasses.replace(settings92, time_step_s=1e-3)              # more than half the lag time
    with pytest.raises(ValueError, match="penetration_bound_m"):
        dataclasses.replace(settings92, penetration_bound_m=0.0)
    with pytest.raises(ValueError, match="friction"):
        sim.Trial(fixture92, (0.0, 0.0, 0.0), friction=-0.1)
    with pytest.raises(ValueError, match="initial_pose"):
        sim.Trial(fixture92, (0.0, 0.0))
    with pytest.raises(ValueError, match="joint_velocities"):
        sim.origin_twist(np.zeros((2, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="penetrates"):
        sim.run_trial(sim.Trial(fixture92, (-0.05, 0.0, 0.0)), settings92)


# --------------------------------------------------------------------------- #
# the Drake model
# --------------------------------------------------------------------------- #


def test_generalized_force_equals_drake_spatial_force_at_world_origin(fixture92, settings92):
    """J(q)ᵀF is what Drake gives for the spatial force F applied at the world origin point of the body."""
    from pydrake.multibody.tree import MultibodyForces
    from pydrake.multibody.math import SpatialForce

    model = sim.build_model(sim.Trial(fixture92, (0.1, -0.2, 0.3)), settings92)
    plant = model.plant
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(0)
    D = np.linalg.inv(fixture92.A)
    for _ in range(5):
        q, qd = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, qd)
        F = D @ (fixture92.v0 - sim.origin_twist(q, qd)[0])
        forces = MultibodyForces(plant)
        p_BO_W = np.array([-q[0], -q[1], 0.0])       # body origin → world origin, expressed in the world frame
        model.body.AddInForce(context, p_BO_W, SpatialForce([0, 0, F[2]], [F[0], F[1], 0.0]),
                              plant.world_frame(), forces)
        np.testing.assert_allclose(plant.CalcGeneralizedForces(context, forces),
                                   sim.damper_generalized_force(q, qd, fixture92.v0, D)[0], atol=1e-10)


def test_lag_inertia_gives_every_mode_the_chosen_lag(fixture92, settings92):
    model = sim.build_model(sim.Trial(fixture92, (0.1, 0.1, 0.0)), settings92)
    context = model.plant.CreateDefaultContext()
    M = model.plant.CalcMassMatrix(context)                             # at q* the joint twist is the origin twist
    rates = np.linalg.eigvals(np.linalg.solve(M, np.linalg.inv(fixture92.A)))
    assert np.all(rates.real >= (1 - 1e-9) / settings92.lag_time_s)
    assert model.mass_kg == pytest.approx(1e-3) and model.inertia_kg_m2 == pytest.approx(2.5e-4)


def test_golden_insertion_matches_the_quasistatic_model(fixture92, settings92):
    """Golden run: contact order 2, 3, 1; forces 1, 1, 1 (Eq. 61); contact times as the quasi-static model."""
    from papers.schimmels1992 import recipes_drake as rd

    pose = rd.golden_pose()
    result = sim.run_trial(sim.Trial(fixture92, tuple(pose)), settings92, keep_trace=True)
    reference = quasistatic.simulate_insertion(fixture92, pose, dt=settings92.time_step_s)
    assert result.outcome == "inserted" and result.valid
    assert result.contact_order.tolist() == [1, 2, 0] == reference.contact_order[0].tolist()
    np.testing.assert_allclose(result.final_forces_N, [1.0, 1.0, 1.0], atol=1e-3)
    np.testing.assert_allclose(result.contact_times_s, reference.contact_times[0], atol=3e-3)
    np.testing.assert_allclose(result.contact_times_s, [0.0294, 0.0084, 0.0192],             # golden, ±1 step
                               atol=1.01 * settings92.time_step_s)
    assert result.lost_contacts == 0
    np.testing.assert_allclose(result.final_friction_N, 0.0, atol=1e-6)       # μ = 0: no tangential force
    assert np.max(np.abs(result.final_pose)) < 1e-3                          # rests at q* up to the penetration
    assert result.max_penetration_m < settings92.penetration_bound_m
    assert result.trace["normal_N"].shape == (len(result.trace["time_s"]), 3)


def test_random_insertions_agree_with_the_quasistatic_model(fixture92, settings92):
    poses, _ = quasistatic.sample_cone_poses(fixture92, 3, 0.1, seed=7)
    reference = quasistatic.simulate_insertion(fixture92, poses, dt=settings92.time_step_s)
    with ThreadPoolExecutor(max_workers=1) as pool:                      # any Executor works
        results = sim.run_trials([sim.Trial(fixture92, tuple(p)) for p in poses], settings92, executor=pool)
    for k, res in enumerate(results):
        assert res.outcome == "inserted" and res.valid
        assert res.contact_order.tolist() == reference.contact_order[k].tolist()
        np.testing.assert_allclose(res.contact_times_s, reference.contact_times[k], atol=3e-3)
        np.testing.assert_allclose(res.final_forces_N, reference.final_forces[k], atol=1e-3)


def test_too_deep_penetration_is_flagged_invalid(fixture92, settings92):
    from papers.schimmels1992 import recipes_drake as rd

    soft = dataclasses.replace(settings92, contact_stiffness_N_per_m=1e2)       # 1 N sinks 1e-2 deep
    result = sim.run_trial(sim.Trial(fixture92, tuple(rd.golden_pose())), soft)
    assert result.max_penetration_m > soft.penetration_bound_m and not result.valid


def test_friction_outcomes_match_the_quasistatic_friction_model():
    """1994 design (made at μ = 0.25): a pose that assembles at μ = 0.25 but jams at μ = 0.5 in both models."""
    from papers.schimmels1994 import recipes as r94

    fixture = r94.example2_planar_fixture()
    settings94 = sim.settings_from_data(sim.DATA_1994)
    poses, _ = quasistatic.sample_cone_poses(fixture, 1, 0.03, seed=0)
    for mu, drake_outcome, qs_status in ((0.25, "inserted", "assembled"), (0.5, "jammed", "no_consistent_motion")):
        result = sim.run_trial(sim.Trial(fixture, tuple(poses[0]), friction=mu), settings94)
        status = friction.simulate_insertion_friction(fixture, mu, poses, dt=1e-3, max_time=0.3)[0]
        assert (result.outcome, str(status)) == (drake_outcome, qs_status)
        assert result.valid
        if drake_outcome == "inserted":          # friction at every fixel within its Coulomb cone
            assert np.all(np.abs(result.final_friction_N) <= mu * result.final_forces_N + 1e-6)


def test_cached_runs_are_reused_and_equal(fixture92, settings92):
    from papers.schimmels1992 import recipes_drake as rd

    trial = sim.Trial(fixture92, tuple(rd.golden_pose()), 0.0, "cache-test")
    path = sim._cache_path(trial, settings92, False)
    path.unlink(missing_ok=True)
    with ThreadPoolExecutor(max_workers=1) as pool:
        first = sim.run_trials_cached([trial], settings92, executor=pool)[0]
    assert path.is_file()
    again = sim.run_trials_cached([trial], settings92, executor=pool)[0]      # no run: the pool is shut down
    np.testing.assert_array_equal(again.contact_times_s, first.contact_times_s)
    np.testing.assert_array_equal(again.final_forces_N, first.final_forces_N)
    other = dataclasses.replace(settings92, settle_time_s=4e-3)
    assert sim._cache_path(trial, other, False) != path                      # settings are part of the key
