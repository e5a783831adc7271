"""Appendix A kinematics (Simunovic 1979): semantics, Jacobians against central
differences, rotations against scipy's Rotation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from forceasm import kinematics as K
from forceasm.solvers import central_difference_jacobian

RNG = np.random.default_rng(1979)


def random_x(rng, scale=1.0):
    phi = Rotation.random(random_state=rng).as_rotvec() * 0.9  # |φ| < 0.9π keeps clear of the π branch
    return np.r_[rng.normal(scale=scale, size=3), phi]


finite_vectors = st.lists(st.floats(-2.5, 2.5), min_size=3, max_size=3).map(np.array)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(finite_vectors)
def test_dcm_is_transpose_of_scipy_rotation_A21(phi):
    A = K.rotvec_to_dcm(phi)
    assert np.allclose(A, Rotation.from_rotvec(phi).as_matrix().T, atol=1e-13)
    # A^{βα} = {e_i^β · e_j^α}: its rows are the rotated axes in α coordinates
    R = Rotation.from_rotvec(phi).as_matrix()
    assert np.allclose(A[0], R[:, 0], atol=1e-13)
    if np.linalg.norm(phi) < np.pi - 1e-6:
        assert np.allclose(K.dcm_to_rotvec(A), phi, atol=1e-9)


def test_eps_matrix_is_minus_cross_product_A14():
    n, u = RNG.normal(size=3), RNG.normal(size=3)
    assert np.allclose(K.eps_matrix(n) @ u, -np.cross(n, u))
    assert np.allclose(K.eps_matrix([1.0, 2.0, 3.0]), [[0, 3, -2], [-3, 0, 1], [2, -1, 0]])


def test_x_is_pose_of_first_frame_in_second_A6():
    x12 = np.array([1.0, 2.0, 3.0, 0.0, 0.0, np.pi / 2])
    T21 = K.transform_from_x(x12)            # frame-1 coordinates -> frame-2 coordinates
    assert np.allclose(T21 @ [0, 0, 0, 1], [1, 2, 3, 1])                # origin of 1 is r^{12}
    assert np.allclose(T21[:3, 0], [0, 1, 0])                           # e_1^1 = e_2^2 after +90° about 3
    assert np.allclose(K.xtob(x12), np.linalg.inv(T21))                  # B^{12}: 2 -> 1 coordinates
    assert np.allclose(K.x_from_transform(T21), x12)


def test_xtob_btox_invert_compose_semantics_A15_A16():
    x12, x23 = random_x(RNG), random_x(RNG)
    B12, B23 = K.xtob(x12), K.xtob(x23)
    assert np.allclose(K.btox(B12), x12, atol=1e-10)
    assert np.allclose(K.invert_b(B12), np.linalg.inv(B12), atol=1e-12)
    assert np.allclose(K.xtob(K.invert_x(x12)), np.linalg.inv(B12), atol=1e-12)
    x13 = K.compose_x(x12, x23)
    assert np.allclose(K.xtob(x13), K.compose_b(B12, B23), atol=1e-12)   # B^{13} = B^{12} B^{23}
    assert np.allclose(K.transform_from_x(x13), K.transform_from_x(x23) @ K.transform_from_x(x12), atol=1e-12)


def test_compose_is_vectorised():
    xs12 = np.stack([random_x(RNG) for _ in range(5)])
    x23 = random_x(RNG)
    batch = K.compose_x(xs12, x23)
    assert batch.shape == (5, 6)
    assert np.allclose(batch[3], K.compose_x(xs12[3], x23))


@pytest.mark.parametrize("angle", [0.0, 1e-6, 5e-3, 0.3, 1.5, 3.0])
def test_right_jacobian_is_body_increment_A58(angle):
    axis = RNG.normal(size=3)
    phi = angle * axis / np.linalg.norm(axis)
    R0 = Rotation.from_rotvec(phi)

    def body_increment(p):
        return (R0.inv() * Rotation.from_rotvec(p)).as_rotvec()

    J_numeric = central_difference_jacobian(body_increment, phi)
    assert np.allclose(K.right_jacobian(phi), J_numeric, atol=1e-8)
    assert np.allclose(K.right_jacobian_inv(phi) @ K.right_jacobian(phi), np.eye(3), atol=1e-12)


def test_right_jacobian_series_branch_is_continuous():
    axis = np.array([0.3, -0.4, 0.866])
    below, above = K.SMALL_ANGLE * (1 - 1e-9), K.SMALL_ANGLE * (1 + 1e-9)
    assert np.allclose(K.right_jacobian(below * axis), K.right_jacobian(above * axis), atol=1e-13)
    assert np.allclose(K.right_jacobian_inv(below * axis), K.right_jacobian_inv(above * axis), atol=1e-13)


def test_a54_printed_coefficient_is_wrong():
    """A‑54 prints the φφᵀ coefficient as ½(1 − sinφ/φ); the body increment needs (1/φ²)(1 − sinφ/φ)."""
    from papers.simunovic1979.recipes import a54_outer_coefficient

    phi = 0.5
    printed = 0.5 * (1 - np.sin(phi) / phi)
    corrected = (1 - np.sin(phi) / phi) / phi**2
    measured = a54_outer_coefficient()
    assert abs(measured - corrected) < 1e-7
    assert abs(measured - printed) > 0.1


def test_compose_jacobians_match_central_differences_A70_A75():
    x12, x23 = random_x(RNG), random_x(RNG)
    _, d12, d23 = K.compose_x_jacobians(x12, x23)
    assert np.allclose(d12, central_difference_jacobian(lambda v: K.compose_x(v, x23), x12), atol=1e-7)
    assert np.allclose(d23, central_difference_jacobian(lambda v: K.compose_x(x12, v), x23), atol=1e-7)
    assert np.allclose(d12[3:, :3], 0.0)                   # ∂φ/∂r = 0


def test_dxdx_matches_central_differences_A75():
    x43, x32, x21 = random_x(RNG), random_x(RNG), random_x(RNG)

    def x41_of(x32_):
        return K.compose_x(K.compose_x(x43, x32_), x21)

    x41 = x41_of(x32)
    assert np.allclose(K.xtob(x41), K.xtob(x43) @ K.xtob(x32) @ K.xtob(x21), atol=1e-12)
    assert np.allclose(K.dxdx(x41, x43, x32), central_difference_jacobian(x41_of, x32), atol=1e-7)


def test_invert_x_jacobian_matches_central_differences():
    x12 = random_x(RNG)
    assert np.allclose(K.invert_x_jacobian(x12), central_difference_jacobian(K.invert_x, x12), atol=1e-7)


def test_wrench_transform_preserves_power_and_moment_A34():
    x_ba = random_x(RNG)
    P = K.wrench_transform(x_ba)
    f, m = RNG.normal(size=3), RNG.normal(size=3)
    L_b = P @ np.r_[f, m]
    A, r = K.rotvec_to_dcm(x_ba[3:]), x_ba[:3]
    assert np.allclose(L_b[:3], A @ f)
    assert np.allclose(L_b[3:], A @ (m - np.cross(r, f)))
    # a small displacement of α's body seen from β transforms with the transpose of p^{αβ}
    P_ab = K.wrench_transform(K.invert_x(x_ba))
    assert np.allclose(P_ab @ P, np.eye(6), atol=1e-12)
    twist_a = RNG.normal(size=6)
    twist_b = P_ab.T @ twist_a
    assert np.isclose(L_b @ twist_b, np.r_[f, m] @ twist_a)


def test_compliance_and_stiffness_transform_consistently_A77():
    M = RNG.normal(size=(6, 6))
    C = M @ M.T + 6 * np.eye(6)
    x_ba = random_x(RNG)
    Cb = K.transform_compliance(C, x_ba)
    Kb = K.transform_stiffness(np.linalg.inv(C), x_ba)
    assert np.allclose(Cb @ Kb, np.eye(6), atol=1e-10)


def test_compliance_center_recovers_the_centre_A80():
    principal = np.diag([1.0, 2.0, 1.5, 0.3, 0.2, 0.4])
    h = np.array([0.2, -0.1, 0.7])
    # compliance that is block-diagonal about the point h (frame β = α shifted by h), seen from α
    C_alpha = K.transform_compliance(principal, np.r_[-h, 0.0, 0.0, 0.0])
    assert np.abs(C_alpha[3:, :3]).max() > 0.1
    assert np.allclose(K.compliance_center(C_alpha), h, atol=1e-12)
    back = K.transform_compliance(C_alpha, np.r_[h, 0.0, 0.0, 0.0])
    assert np.allclose(back[3:, :3], 0.0, atol=1e-12)


def test_compliance_center_rejects_a_compliance_without_centre():
    C = np.eye(6)
    C[3, 0] = C[0, 3] = 0.3                                 # c22⁻¹c21 symmetric, not skew
    with pytest.raises(ValueError, match="no centre of compliance"):
        K.compliance_center(C)


def test_bad_shapes_raise():
    with pytest.raises(ValueError, match="x must have shape"):
        K.xtob([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="finite"):
        K.compose_x([np.nan] * 6, np.zeros(6))
