"""The shared screw and rotation conventions, checked against scipy, Drake and Pinocchio."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from forceasm import conventions as cv

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vec3 = st.lists(finite, min_size=3, max_size=3).map(np.array)
vec2 = st.lists(finite, min_size=2, max_size=2).map(np.array)
SETTINGS = settings(max_examples=60, deadline=None)


def random_rotations(n, seed=0):
    return Rotation.random(n, random_state=seed).as_matrix()


# ----------------------------------------------------------------- planar ----


@SETTINGS
@given(vec2, st.floats(0.1, 5.0), st.sampled_from([-1.0, 1.0]))
def test_rotation_center_inverts_twist_about(center, speed, sense):
    centre, sense_name = cv.rotation_center(cv.planar_twist_about(center, sense * speed))
    np.testing.assert_allclose(centre, center, atol=1e-9)
    assert sense_name == ("CCW" if sense > 0 else "CW")


def test_rotation_center_of_translation_and_bad_input():
    assert cv.rotation_center([1.0, 2.0, 0.0]) == (None, "translation")
    with pytest.raises(ValueError, match="twist must have shape \\(3,\\)"):
        cv.rotation_center([1.0, 2.0])
    with pytest.raises(ValueError, match="finite"):
        cv.rotation_center([np.nan, 0.0, 1.0])


@SETTINGS
@given(vec3, vec3, vec2)
def test_change_of_reference_point_preserves_power(w, t, p):
    """w·t is invariant; the twist at p is the velocity of the body point at p."""
    np.testing.assert_allclose(cv.planar_wrench_at(w, p) @ cv.planar_twist_at(t, p), w @ t, atol=1e-9)
    v_p = t[:2] + t[2] * np.array([-p[1], p[0]])  # v_O + ω ẑ × p
    np.testing.assert_allclose(cv.planar_twist_at(t, p)[:2], v_p, atol=1e-12)
    np.testing.assert_allclose(cv.planar_wrench_at(w, p)[2], w[2] - (p[0] * w[1] - p[1] * w[0]), atol=1e-9)


def test_transform_accommodation_maps_wrench_at_point_to_twist_at_point():
    rng = np.random.default_rng(1)
    A, p, w_p = rng.normal(size=(3, 3)), rng.normal(size=2), rng.normal(size=3)
    w_origin = cv.planar_transform(p) @ w_p
    np.testing.assert_allclose(cv.transform_accommodation(A, p) @ w_p, cv.planar_twist_at(A @ w_origin, p), atol=1e-12)


def test_reciprocal_product_signs_fig1():
    # Schimmels & Peshkin 1992 Fig. 1: a fixel below the body at x = a, normal +y: w = [0, 1, a].
    a = 1.5
    w = np.array([0.0, 1.0, a])
    assert cv.reciprocal_product(w, [3.0, 0.0, 0.0]) == 0  # v_x is free
    assert cv.reciprocal_product(w, [0.0, 1.0, 0.0]) > 0  # lifting off: repelling
    assert cv.reciprocal_product(w, cv.planar_twist_about([a, 0.0], 1.0)) == 0  # pivot on the fixel
    with pytest.raises(ValueError, match="3 \\(planar\\) or 6"):
        cv.reciprocal_product(np.ones(3), np.ones(6))


# ---------------------------------------------------------------- spatial ----


def test_adjoints_are_dual_and_compose():
    rng = np.random.default_rng(2)
    R1, R2 = random_rotations(2, seed=3)
    p1, p2 = rng.normal(size=3), rng.normal(size=3)
    Ad1, Ad2 = cv.twist_adjoint(R1, p1), cv.twist_adjoint(R2, p2)
    np.testing.assert_allclose(Ad1 @ Ad2, cv.twist_adjoint(R1 @ R2, p1 + R1 @ p2), atol=1e-12)
    np.testing.assert_allclose(cv.wrench_adjoint(R1, p1), np.linalg.inv(Ad1).T, atol=1e-12)


def test_adjoint_matches_pinocchio():
    pin = pytest.importorskip("pinocchio")
    rng = np.random.default_rng(4)
    M = pin.SE3(random_rotations(1, seed=5)[0], rng.normal(size=3))
    np.testing.assert_allclose(cv.twist_adjoint(M.rotation, M.translation), M.action, atol=1e-12)
    np.testing.assert_allclose(cv.wrench_adjoint(M.rotation, M.translation), M.dualAction, atol=1e-12)
    t = rng.normal(size=6)
    motion = pin.Motion(cv.to_pinocchio(t))
    np.testing.assert_allclose(cv.from_pinocchio(motion.vector), t)
    np.testing.assert_allclose(motion.linear, t[:3])


def test_drake_boundary_ordering():
    pytest.importorskip("pydrake")
    from pydrake.multibody.math import SpatialForce, SpatialVelocity

    t = np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])  # [v; ω]
    V = SpatialVelocity(cv.to_drake(t))
    np.testing.assert_allclose(V.translational(), t[:3])
    np.testing.assert_allclose(V.rotational(), t[3:])
    np.testing.assert_allclose(cv.from_drake(V.get_coeffs()), t)
    w = np.array([4.0, 5.0, 6.0, 0.4, 0.5, 0.6])  # [f; τ]
    F = SpatialForce(cv.to_drake(w))
    np.testing.assert_allclose(F.translational(), w[:3])
    np.testing.assert_allclose(F.rotational(), w[3:])
    # Batched conversion and bad shapes.
    np.testing.assert_allclose(cv.from_drake(cv.to_drake(np.stack([t, w]))), np.stack([t, w]))
    with pytest.raises(ValueError, match="shape \\(\\.\\.\\., 6\\)"):
        cv.to_drake(np.ones(5))


# -------------------------------------------------------------- rotations ----


def test_rotation_forms_match_scipy():
    rng = np.random.default_rng(6)
    angles = rng.uniform(-np.pi, np.pi, size=(200, 3))
    for i, j, k in angles[:20]:
        Rz = lambda a: Rotation.from_euler("z", a).as_matrix()  # noqa: E731
        Ry = lambda a: Rotation.from_euler("y", a).as_matrix()  # noqa: E731
        Rx = lambda a: Rotation.from_euler("x", a).as_matrix()  # noqa: E731
        np.testing.assert_allclose(cv.euler_zyz_to_matrix([i, j, k]), Rz(i) @ Ry(j) @ Rz(k), atol=1e-14)
        np.testing.assert_allclose(cv.xyz_to_matrix([i, j, k]), Rz(k) @ Ry(j) @ Rx(i), atol=1e-14)
    R = cv.euler_zyz_to_matrix(angles)
    np.testing.assert_allclose(cv.euler_zyz_to_matrix(cv.matrix_to_euler_zyz(R)), R, atol=1e-12)
    np.testing.assert_allclose(cv.xyz_to_matrix(cv.matrix_to_xyz(R)), R, atol=1e-12)
    np.testing.assert_allclose(cv.rotvec_to_matrix(cv.matrix_to_rotvec(R)), R, atol=1e-12)


def test_euler_zyz_third_column_is_the_rotated_z_axis():
    phi, theta, psi = 0.3, 0.7, -1.1
    np.testing.assert_allclose(cv.euler_zyz_to_matrix([phi, theta, psi])[:, 2],
                               [np.cos(phi) * np.sin(theta), np.sin(phi) * np.sin(theta), np.cos(theta)], atol=1e-15)


@SETTINGS
@given(vec3.filter(lambda v: 1e-3 < np.linalg.norm(v) < 3.0))
def test_rodrigues_parameters_are_twice_the_gibbs_vector(rotvec):
    delta = np.linalg.norm(rotvec)
    rho = 2 * np.tan(delta / 2) * rotvec / delta
    np.testing.assert_allclose(cv.rodrigues_to_matrix(rho), cv.rotvec_to_matrix(rotvec), atol=1e-12)
    np.testing.assert_allclose(cv.matrix_to_rodrigues(cv.rotvec_to_matrix(rotvec)), rho, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(cv.rodrigues_to_rotvec(rho), rotvec, atol=1e-12)
    np.testing.assert_allclose(cv.axis_angle_to_matrix(rotvec, delta), cv.rotvec_to_matrix(rotvec), atol=1e-12)


def test_rodrigues_small_angle_limit_and_half_turn():
    np.testing.assert_allclose(cv.matrix_to_rodrigues(np.eye(3)), np.zeros(3))
    np.testing.assert_allclose(cv.rodrigues_to_rotvec([1e-10, 0, 0]), [1e-10, 0, 0])
    with pytest.raises(ValueError, match="half-turn"):
        cv.matrix_to_rodrigues(np.diag([1.0, -1.0, -1.0]))


def test_check_rotation_rejects_non_rotations():
    with pytest.raises(ValueError, match="not a rotation matrix"):
        cv.check_rotation(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="not a rotation matrix"):
        cv.matrix_to_rotvec(2 * np.eye(3))
    with pytest.raises(ValueError, match="axis must be non-zero"):
        cv.axis_angle_to_matrix([0, 0, 0], 1.0)


def test_skew_and_unskew():
    rng = np.random.default_rng(7)
    a, b = rng.normal(size=(2, 5, 3))
    np.testing.assert_allclose(np.einsum("nij,nj->ni", cv.skew(a), b), np.cross(a, b), atol=1e-14)
    np.testing.assert_allclose(cv.unskew(cv.skew(a)), a)
