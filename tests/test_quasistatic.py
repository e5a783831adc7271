"""Tests of forceasm.quasistatic, the EXTENSION insertion simulation of the §VII fixture."""

import dataclasses

import numpy as np
import pytest

from forceasm import fixtures as fx
from forceasm import quasistatic as qs
from forceasm.conventions import planar_twist_about


@pytest.fixture(scope="module")
def fixture():
    return qs.example_fixture()


def _pose_with_gaps(fixture, gaps):
    """Pose reached along the detaching twist whose first-order gaps are ``gaps`` (Eq. 7)."""
    d = -fx.nominal_velocity_basis(fixture.wrench_matrix) @ np.asarray(gaps, float)
    return qs.pose_from_twist(fixture, d)


def test_example_fixture_reproduces_W_and_faces(fixture):
    s = np.sqrt(2.0)
    assert np.allclose(fixture.wrench_matrix, [[s / 2, 1, 0], [-s / 2, 0, 1], [-2 * s, -1, 2]])
    assert np.allclose(qs.gaps(fixture, np.zeros(3)), 0, atol=1e-15)
    assert np.allclose(qs.wrench_matrices(fixture, np.zeros(3))[0], fixture.wrench_matrix)


def test_gap_rate_equals_wrench_power(fixture):
    # ġ_i = w_i(q)ᵀ t exactly, at any pose (frictionless point contact on a face)
    rng = np.random.default_rng(5)
    q = np.array([0.05, -0.02, 0.03])
    t = rng.normal(size=3)
    h = 1e-6
    rate = (qs.gaps(fixture, qs.screw_step(q[None], t[None], h)) - qs.gaps(fixture, q[None])) / h
    assert np.allclose(rate[0], qs.wrench_matrices(fixture, q)[0].T @ t, atol=1e-5)


def test_screw_step_is_the_exact_rigid_motion():
    center, omega = np.array([2.0, 1.0]), 0.7
    twist = planar_twist_about(center, omega)
    pose = np.array([[0.3, -0.2, 0.1]])
    after = qs.screw_step(pose, twist[None], 0.5)
    # the body point at the centre stays put; the angle advances by ω dt
    c_body = np.array([[np.cos(0.1), np.sin(0.1)], [-np.sin(0.1), np.cos(0.1)]]) @ (center - pose[0, :2])
    R = np.array([[np.cos(after[0, 2]), -np.sin(after[0, 2])], [np.sin(after[0, 2]), np.cos(after[0, 2])]])
    assert np.allclose(R @ c_body + after[0, :2], center)
    assert np.isclose(after[0, 2], 0.1 + 0.35)
    # two half steps equal one step; a translation is a plain shift
    half = qs.screw_step(qs.screw_step(pose, twist[None], 0.25), twist[None], 0.25)
    assert np.allclose(half, after)
    assert np.allclose(qs.screw_step(pose, np.array([[1.0, 2.0, 0.0]]), 0.1), [[0.4, 0.0, 0.1]])


def test_lcp_solution_is_complementary():
    rng = np.random.default_rng(2)
    L = rng.normal(size=(50, 3, 3))
    M = L @ np.swapaxes(L, 1, 2) + 0.5 * np.eye(3)          # positive definite, hence a P-matrix
    q = rng.normal(size=(50, 3))
    z, solved = qs.solve_lcp(M, q)
    w = np.einsum("nij,nj->ni", M, z) + q
    assert solved.all()
    assert np.all(z >= 0) and np.all(w >= -1e-10)
    assert np.allclose(z * w, 0, atol=1e-10)


def test_small_misalignment_follows_the_linear_prediction(fixture):
    # first-order gaps 3, 1, 2 (×10⁻³): fixels touch in the order 2, 3, 1 at t ≈ gap (rate 1), forces 1
    pose = _pose_with_gaps(fixture, [0.003, 0.001, 0.002])
    result = qs.simulate_insertion(fixture, pose, dt=1e-4, record=True)
    assert result.status[0] == "inserted"
    assert result.contact_order[0].tolist() == [1, 2, 0]
    assert np.allclose(result.contact_times[0], result.initial_gaps[0], atol=3e-4)
    assert np.allclose(result.final_forces[0], 1.0, atol=1e-6)
    assert np.allclose(result.final_poses[0], 0.0, atol=1e-9)
    assert result.lost_contacts[0] == 0
    # every contact force stays near 1 while it is in contact (Eq. 61), once the contact is made
    forces = result.history["forces"][:, 0]
    in_contact = forces > 0
    settled = in_contact & np.roll(in_contact, 1, axis=0)
    assert np.allclose(forces[settled], 1.0, atol=0.05)


def test_history_is_consistent_with_the_result(fixture):
    result = qs.simulate_insertion(fixture, _pose_with_gaps(fixture, [0.01, 0.01, 0.01]), record=True)
    h = result.history
    k = len(h["time"])
    assert h["poses"].shape == (k, 1, 3)
    assert h["forces"].shape == h["gaps"].shape == (k, 1, 3)
    assert h["time"][0] == 0.0 and np.all(np.diff(h["time"]) > 0)
    # the recorded rows are the simulation's own states: start, end and gaps of every pose
    np.testing.assert_array_equal(h["gaps"][0], result.initial_gaps)
    np.testing.assert_array_equal(h["poses"][-1], result.final_poses)
    np.testing.assert_array_equal(h["forces"][-1], result.final_forces)
    np.testing.assert_allclose(h["gaps"][1:, 0], qs.gaps(fixture, h["poses"][1:, 0]), atol=1e-15)
    assert np.all(h["forces"] >= 0) and np.all(h["gaps"] >= -1e-9)       # fixels only push; no penetration


def test_monte_carlo_of_the_designed_admittance_succeeds(fixture):
    rows = qs.monte_carlo(fixture, [0.05], n=300, seed=4)
    row = rows[0]
    assert row["success_rate"] == 1.0
    assert row["final_force_max_error"] < 1e-6
    assert sum(row["orders"].values()) == 300
    box = qs.monte_carlo(fixture, [0.1], n=200, seed=4, mode="box")[0]
    assert box["success_rate"] == 1.0


def test_isotropic_damper_does_not_insert(fixture):
    isotropic = dataclasses.replace(fixture, A=np.eye(3))
    poses, _ = qs.sample_cone_poses(fixture, 20, 0.05, seed=0)
    result = qs.simulate_insertion(isotropic, poses, max_time=0.5)
    assert not result.success.any()


def test_samplers_are_deterministic_and_feasible(fixture):
    a, _ = qs.sample_cone_poses(fixture, 50, 0.1, seed=9)
    b, _ = qs.sample_cone_poses(fixture, 50, 0.1, seed=9)
    assert np.array_equal(a, b) and a.shape == (50, 3)
    assert np.all(qs.gaps(fixture, a) >= 0)
    box, rejected = qs.sample_box_poses(fixture, 30, [0.1, 0.1, 0.05], seed=1)
    assert box.shape == (30, 3) and rejected > 0 and np.all(qs.gaps(fixture, box) >= 0)


def test_bad_input(fixture):
    with pytest.raises(ValueError, match="penetrate"):
        qs.simulate_insertion(fixture, [0.0, 0.05, 0.0])
    with pytest.raises(ValueError, match="dt must be a finite positive"):
        qs.simulate_insertion(fixture, np.zeros(3), dt=0.0)
    with pytest.raises(ValueError, match=r"initial_poses must have shape \(\.\.\., 3\)"):
        qs.simulate_insertion(fixture, np.zeros(2))
    with pytest.raises(ValueError, match="no edge"):
        qs.fixture_from_polygon([[0, 0], [1, 0], [1, 1], [0, 1]], [[0.5, 0.5]], [[0, 1]], np.zeros(3), np.eye(3))
    with pytest.raises(ValueError, match="mode"):
        qs.monte_carlo(fixture, [0.1], n=1, mode="grid")
    with pytest.raises(ValueError, match="half_widths"):
        qs.sample_box_poses(fixture, 1, [0.1, 0.0, 0.1], seed=0)
