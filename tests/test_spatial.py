"""EXTENSION: spatial (N = 6) force assembly of a box part in a 3-2-1 fixture (forceasm.spatial and the
spatial part of forceasm.quasistatic), and independent checks of the values in claims_321.toml."""

from __future__ import annotations

import numpy as np
import pytest

from forceasm import fixtures, friction, quasistatic, spatial
from forceasm.conventions import skew


@pytest.fixture(scope="module")
def box():
    return spatial.load_fixture_321()


@pytest.fixture(scope="module")
def design(box):
    return box.equal_force_design()


def test_box_fixture_rejects_a_fixel_off_its_face(box):
    points = box.points.copy()
    points[0, 2] = 0.5                      # primary fixel lifted off the face z = 0
    with pytest.raises(ValueError, match="do not lie on the box face"):
        box.with_points(points)
    with pytest.raises(ValueError, match="orthogonal"):
        spatial.BoxFixture(box.size, box.points, box.normals, box.normals)


def test_nominal_twist_is_the_corner_translation_for_any_axis_aligned_layout(box):
    rng = np.random.default_rng(1)
    points = box.points.copy()
    points[:3, :2] = rng.uniform(0.2, [3.8, 2.8], (3, 2))
    v0, _ = box.with_points(points).equal_force_design()
    np.testing.assert_allclose(v0, [-1, -1, -1, 0, 0, 0], atol=1e-12)


def test_smallest_singular_value_and_eigenvalue_of_A_independently(box, design):
    W = box.W
    assert np.sqrt(np.linalg.eigvalsh(W.T @ W)[0]) == pytest.approx(0.621537, abs=1e-6)
    # A = (W Wᵀ)⁻¹ for α* = I, so its smallest eigenvalue is 1/σ_max²
    assert np.linalg.eigvalsh(design[1])[0] == pytest.approx(1 / fixtures.singular_values(W)[0] ** 2, rel=1e-12)


def test_screw_axis_of_a_rotation_and_a_translation():
    s = spatial.screw_axis([0.0, -2.0, 0.0, 0.0, 0.0, 2.0])      # rotation about z through (1, 0, 0)
    np.testing.assert_allclose(s.point, [1, 0, 0])
    assert s.pitch == 0 and s.rate == 2
    t = spatial.screw_axis([0.0, 0.0, 3.0, 0.0, 0.0, 0.0])
    assert t.point is None and t.pitch == np.inf and t.rate == 3
    with pytest.raises(ValueError):
        spatial.screw_axis(np.zeros(6))


def test_basis_twists_are_rotations_about_lines_meeting_five_lines_of_action(box):
    W = box.W
    Bv = fixtures.nominal_velocity_basis(W)
    for i in range(5):
        s = spatial.screw_axis(Bv[:, i])
        for j in set(range(6)) - {i}:
            # a pure rotation is reciprocal to a line iff the lines meet (or are parallel)
            assert abs(W[:, j] @ Bv[:, i]) < 1e-12


def test_refer_accommodation_keeps_power(design):
    rng = np.random.default_rng(0)
    A = design[1]
    c = rng.normal(size=3)
    w_c = rng.normal(size=6)                                    # a wrench about c
    T = np.eye(6)
    T[:3, 3:] = -skew(c)
    w = T.T @ w_c                                               # the same wrench about the origin
    t = A @ w
    np.testing.assert_allclose(spatial.refer_accommodation(A, c) @ w_c, T @ t, atol=1e-12)


def test_accommodation_center_is_the_only_point_with_a_symmetric_coupling(design):
    A = design[1]
    center = spatial.accommodation_center(A)
    np.testing.assert_allclose(center.point, [2.0, 111 / 86, 1.0], atol=1e-12)
    C = spatial.refer_accommodation(A, center.point)[3:, :3]
    np.testing.assert_allclose(C, C.T, atol=1e-12)
    for e in np.eye(3):
        Ce = spatial.refer_accommodation(A, center.point + 0.1 * e)[3:, :3]
        assert np.abs(Ce - Ce.T).max() > 1e-3
    assert not center.decouples
    np.testing.assert_allclose(center.coupling_values, [-2 / 43, 0, 2 / 43], atol=1e-12)


def test_accommodation_center_rejects_a_singular_rotational_block():
    with pytest.raises(ValueError, match="positive definite"):
        spatial.accommodation_center(np.diag([1, 1, 1, 0, 1, 1.0]))


def test_mu_star_brackets_a_sign_change_of_the_eq4_determinants(box):
    W, T = box.W, box.W_tangent
    mu_star = friction.max_characteristic_friction(W, T)
    below = friction.characteristic_determinants(W, T, mu_star * (1 - 1e-6))[1]
    above = friction.characteristic_determinants(W, T, mu_star * (1 + 1e-6))[1]
    assert below.min() > 0 > above.min()
    assert mu_star == pytest.approx(0.3251379, abs=1e-6)


def test_inscribed_pyramid_is_the_axis_edges_and_bounds_mu_star_above(box):
    W, T = box.W, box.W_tangent
    Ti, scale = spatial.inscribed_tangents(box)
    E = friction.edge_stack(W, Ti, 0.3 * scale)
    # the inscribed edges are w ± μ t1, w ± μ t2 of the original tangents
    expected = [W + 0.3 * s * T[a] for a in (0, 1) for s in (1, -1)]
    for e in E:
        assert min(np.abs(e - x).max() for x in expected) < 1e-12
    assert friction.max_characteristic_friction(W, Ti) / scale > friction.max_characteristic_friction(W, T)


def test_box_law_event_model_frictionless_assembles_everything(box, design):
    rng = np.random.default_rng(2)
    gaps = rng.exponential(size=(200, 6))
    gaps[rng.random((200, 6)) < 0.2] = 0.0
    assert set(spatial.simulate_quasistatic_box(box.W, box.W_tangent, *design, 0.0, gaps)) == {"assembled"}


def test_box_law_event_model_assembles_where_app_a_holds_and_jams_beyond_mu_star(box, design):
    W, T = box.W, box.W_tangent
    rng = np.random.default_rng(3)
    gaps = rng.exponential(size=(100, 6))
    mu_ok = 0.15                                # below the 1992 design's App. A limit 1/6
    assert friction.check_force_assembly_friction(W, T, *design, mu_ok).ok
    assert set(spatial.simulate_quasistatic_box(W, T, *design, mu_ok, gaps)) == {"assembled"}
    outcomes = spatial.simulate_quasistatic_box(W, T, *design, 0.6, gaps)
    assert outcomes.count("assembled") == 0


def test_contact_motion_box_jams_when_friction_can_hold_the_damper_wrench(box, design):
    W, T = box.W, box.W_tangent
    motion = spatial.contact_motion_box(W, T, *design, 0.0, (0, 1, 2))
    assert motion.status == "moving"
    # on the primary face alone, v0 = −(1, 1, 1) slides the part along −x, −y: friction μ ≥ 1 stops it
    assert spatial.contact_motion_box(W, T, *design, 1.0, (0, 1, 2)).status == "jammed"
    with pytest.raises(ValueError):
        spatial.simulate_quasistatic_box(W, T, *design, 0.1, -np.ones((1, 6)))


def test_provable_friction_of_the_1992_design_is_one_sixth(box, design):
    mu = spatial.provable_friction(box.W, box.W_tangent, *design, 0.3251, tol=1e-7)
    assert mu == pytest.approx(1 / 6, abs=2e-7)
    with pytest.raises(ValueError, match="still passes"):
        spatial.provable_friction(box.W, box.W_tangent, *design, 0.1)


def test_friction_design_rejects_fractions_outside_0_1(box):
    with pytest.raises(ValueError, match="fraction"):
        spatial.friction_design(box, 1.0)


# --------------------------------------------------------------------------- #
# the spatial quasi-static LCP model (forceasm.quasistatic)
# --------------------------------------------------------------------------- #


def test_spatial_rotations_match_scipy():
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(4)
    phi = rng.normal(size=(20, 3))
    phi[0] = 0.0
    np.testing.assert_allclose(quasistatic.spatial_rotations(phi), Rotation.from_rotvec(phi).as_matrix(), atol=1e-12)
    small = phi[np.linalg.norm(phi, axis=1) < np.pi]          # rotation vectors are unique below π
    np.testing.assert_allclose(quasistatic.spatial_rotvecs(quasistatic.spatial_rotations(small)), small, atol=1e-9)


def test_spatial_screw_step_is_exact_rigid_motion():
    rng = np.random.default_rng(5)
    twist = rng.normal(size=(1, 6))
    R0, p0 = np.eye(3)[None], np.zeros((1, 3))
    R1, p1 = quasistatic.spatial_screw_step(R0, p0, twist, 0.7)
    R, p = R0, p0
    for _ in range(7000):                        # many small steps compose to the same motion
        R, p = quasistatic.spatial_screw_step(R, p, twist, 1e-4)
    np.testing.assert_allclose(R, R1, atol=1e-9)
    np.testing.assert_allclose(p, p1, atol=1e-9)
    # a world point moving with the body obeys ẋ = v + ω × x at t = 0
    x = np.array([0.3, -1.0, 2.0])
    Rs, ps = quasistatic.spatial_screw_step(R0, p0, twist, 1e-7)
    np.testing.assert_allclose(((Rs[0] @ x + ps[0]) - x) / 1e-7, twist[0, :3] + np.cross(twist[0, 3:], x), atol=1e-5)


def test_first_order_gaps_of_a_detaching_twist(box):
    d = quasistatic.sample_spatial_cone_twists(box.W, 5, 1e-6, seed=0)
    q = quasistatic.spatial_pose_from_twist(d)
    g = quasistatic.spatial_gaps(box, quasistatic.spatial_rotations(q[:, 3:]), q[:, :3])
    np.testing.assert_allclose(g, d @ box.W, atol=1e-11)


def test_spatial_insertion_golden_gaps_order_times_forces(box, design):
    gaps = np.array([0.06, 0.05, 0.04, 0.03, 0.02, 0.01])
    pose = quasistatic.spatial_pose_from_twist(-fixtures.nominal_velocity_basis(box.W) @ gaps)
    res = quasistatic.simulate_insertion_spatial(box, *design, pose, dt=1e-3)
    assert res.status[0] == "inserted"
    np.testing.assert_array_equal(res.contact_order[0], [5, 4, 3, 2, 1, 0])
    np.testing.assert_allclose(res.contact_times[0], gaps, atol=1.5e-3)
    np.testing.assert_allclose(res.final_forces[0], 1.0, atol=1e-9)


def test_solve_lcp_warm_agrees_with_enumeration():
    rng = np.random.default_rng(6)
    B = rng.normal(size=(50, 6, 6))
    M = B @ np.swapaxes(B, 1, 2) + 0.1 * np.eye(6)              # P-matrices: unique solutions
    q = rng.normal(size=(50, 6))
    guess = rng.random((50, 6)) < 0.5
    z_warm, ok_warm = quasistatic.solve_lcp_warm(M, q, guess)
    z, ok = quasistatic.solve_lcp(M, q)
    assert ok.all() and ok_warm.all()
    np.testing.assert_allclose(z_warm, z, atol=1e-9)


def test_spatial_insertion_rejects_penetrating_poses(box, design):
    with pytest.raises(ValueError, match="penetrate"):
        quasistatic.simulate_insertion_spatial(box, *design, [[0, 0, -0.01, 0, 0, 0]])


def test_app_a_holds_on_an_interval_below_the_provable_friction(box, design):
    """provable_friction assumes the μ that pass App. A form an interval; check it on a grid."""
    W, T = box.W, box.W_tangent
    mu_ns = spatial.provable_friction(W, T, *design, 0.3251)
    passes = [friction.check_force_assembly_friction(W, T, *design, mu).ok for mu in np.linspace(0, 0.32, 17)]
    assert passes == [mu < mu_ns for mu in np.linspace(0, 0.32, 17)]


def test_doctests():
    import doctest

    for module in (spatial, quasistatic):
        result = doctest.testmod(module, extraglobs={"np": np}, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.failed == 0
