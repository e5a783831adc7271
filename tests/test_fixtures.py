"""Tests of forceasm.fixtures (Schimmels & Peshkin 1992): unit, property, bad-input and errata tests.

Golden values of §VII are checked by the claim ledger (tests/test_claims.py); the
tests here check the functions themselves, independently of the ledger.
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from forceasm import fixtures as fx
from forceasm.conventions import planar_twist_about, rotation_center
from papers.schimmels1992 import recipes

S2 = np.sqrt(2.0)
W_EX = np.array([[S2 / 2, 1, 0], [-S2 / 2, 0, 1], [-2 * S2, -1, 2]])
W_FIG2 = np.array([[1, 0, 0], [0, 1, 1], [-0.5, 0.5, 1]])
W_FIG3 = np.array([[1, 0.707, 0], [0, 0.707, 1], [-1, 0, 1]])
V0_EX = np.array([S2 - 1, -1 - 2 * S2, S2])
A_EX = np.array([[7.0, -11, 5], [-11, 21, -9], [5, -9, 4]])

SETTINGS = settings(max_examples=40, deadline=None, derandomize=True)


# --------------------------------------------------------------------------- #
# wrenches and kinematics
# --------------------------------------------------------------------------- #


def test_planar_wrench_matches_eq2_and_fig1():
    a = 1.7
    assert np.allclose(fx.planar_wrench([a, 0.0], [0.0, 3.0]), [0.0, 1.0, a])      # Fig. 1: v_y + aω ≥ 0
    batch = fx.planar_wrench([[1.0, 3.0], [0.0, 1.0], [2.0, 0.0]], [[1, -1], [1, 0], [0, 1]])
    assert np.allclose(batch.T, W_EX, atol=1e-15)


def test_spatial_wrench_torque_is_p_cross_f():
    rng = np.random.default_rng(3)
    p, f = rng.normal(size=3), rng.normal(size=3)
    w = fx.spatial_wrench(p, f)
    unit = f / np.linalg.norm(f)
    assert np.allclose(w[:3], unit) and np.allclose(w[3:], np.cross(p, unit))


def test_wrench_power_is_the_rate_of_separation():
    # CCW rotation about c: wᵀt = ((p − c) × f)_z for a fixel at p pushing along f
    p, f, c = np.array([1.0, 3.0]), np.array([1.0, -1.0]) / S2, np.array([0.5, -2.0])
    w = fx.planar_wrench(p, f)
    t = planar_twist_about(c, 1.0)
    r = p - c
    assert np.isclose(w @ t, r[0] * f[1] - r[1] * f[0])


def test_deterministic_fixtures_of_figs_2_and_3():
    assert fx.is_deterministic(W_FIG2) and fx.wrench_rank(W_FIG2) == 3
    assert np.isclose(np.linalg.det(W_FIG2), 0.5)
    assert not fx.is_deterministic(W_FIG3)
    assert abs(np.linalg.det(W_FIG3)) < 1e-12
    free = fx.free_twist(W_FIG3)
    assert np.allclose(W_FIG3.T @ free, 0, atol=1e-12)
    center, _ = rotation_center(free)
    assert np.allclose(center, [1.0, 1.0], atol=1e-9)


def test_example_is_deterministic_with_unit_forces():
    assert np.isclose(np.linalg.det(W_EX), -S2 / 2)
    assert np.allclose(np.linalg.norm(W_EX[:2], axis=0), 1.0)
    assert np.allclose(recipes.example_wrench_matrix(), W_EX, atol=1e-15)


def test_detaching_cone_rays_are_minus_Bv_for_a_minimum_fixture():
    rays = fx.detaching_cone_rays(W_EX)
    expected = -fx.nominal_velocity_basis(W_EX)
    assert np.allclose(rays, expected / np.linalg.norm(expected, axis=0))
    assert np.all(W_EX.T @ rays >= -1e-12)
    # each ray keeps contact with exactly two fixels (an edge of the cone)
    assert np.all(np.sum(np.abs(W_EX.T @ rays) < 1e-12, axis=0) == 2)
    centers = [rotation_center(r) for r in rays.T]
    assert [s for _, s in centers] == ["CW", "CCW", "CW"]
    assert np.allclose([c for c, _ in centers], [[2, 1], [2, 2], [3, 1]])


def test_detaching_cone_of_a_redundant_fixture_by_enumeration():
    # four fixels: the §VII three plus a second one under the bottom face, at x = 3
    from scipy.optimize import nnls

    W4 = np.column_stack([W_EX, fx.planar_wrench([3.0, 0.0], [0.0, 1.0])])
    rays = fx.detaching_cone_rays(W4)
    assert np.all(W4.T @ rays >= -1e-9)
    assert np.all(np.sum(np.abs(W4.T @ rays) < 1e-9, axis=0) >= 2)     # each ray lies on an edge
    # every detaching twist found by sampling is a non-negative combination of the rays
    samples = np.random.default_rng(1).normal(size=(4000, 3))
    inside = samples[np.all(samples @ W4 >= 0, axis=1)]
    assert len(inside) > 50
    residuals = [nnls(rays, d)[1] for d in inside[:200]]
    assert max(residuals) < 1e-9


def test_accessibility_and_form_closure():
    assert fx.is_accessible(W_EX)
    strong = fx.strong_accessibility(W_EX)
    assert strong.ok and np.isclose(strong.margin, 2 - S2, atol=1e-7)
    assert np.all(W_EX.T @ strong.twist >= strong.margin - 1e-9)
    assert np.isclose(fx.strong_accessibility(W_FIG2).margin, 1.0, atol=1e-7)
    assert np.isclose(fx.strong_accessibility(W_FIG3).margin, 1.0, atol=1e-7)
    # a fourth fixel opposing the sum of the other three closes the form: nothing detaches
    w4 = -W_EX.sum(axis=1)
    closed = np.column_stack([W_EX, w4 / np.linalg.norm(w4[:2])])
    assert not fx.is_accessible(closed)
    assert not fx.strong_accessibility(closed).ok


def test_classify_twist():
    assert fx.classify_twist(W_EX, V0_EX) == ["contrary"] * 3
    assert fx.classify_twist(W_EX, -fx.nominal_velocity_basis(W_EX)[:, 0]) == ["repelling", "reciprocal", "reciprocal"]


# --------------------------------------------------------------------------- #
# conditions (§V)
# --------------------------------------------------------------------------- #


def test_contact_subsets_is_the_power_set():
    subsets = fx.contact_subsets(3)
    assert len(subsets) == 8 and subsets[0] == () and subsets[-1] == (0, 1, 2)
    assert len(fx.contact_subsets(6)) == 64


def test_necessary_and_sufficient_conditions_for_the_example():
    result = fx.check_force_assembly(W_EX, V0_EX, A_EX)
    assert result.ok and result.failures() == []
    assert np.isclose(result.worst_margin, 1.0)
    assert len(result.forces) == 8
    for C, phi in result.forces.items():
        assert np.allclose(phi, 1.0)
        assert np.allclose(result.contrary[C], -1.0)
        v = result.velocities[C]
        assert np.allclose(W_EX[:, list(C)].T @ v, 0, atol=1e-12)          # reciprocal to the contacts (17)
    assert np.allclose(result.velocities[(0, 1, 2)], 0, atol=1e-12)        # all contacts: the workpiece stops


def test_contact_forces_solve_eq17():
    rng = np.random.default_rng(0)
    A = A_EX + 0.3 * rng.normal(size=(3, 3))
    phi = fx.contact_forces(W_EX, V0_EX, A, (2, 0))
    Wc = W_EX[:, [0, 2]]
    assert np.allclose(Wc.T @ (V0_EX + A @ Wc @ phi), 0, atol=1e-12)
    assert fx.contact_forces(W_EX, V0_EX, A, ()).shape == (0,)


def test_isotropic_damper_fails_on_the_example():
    result = fx.check_force_assembly(W_EX, V0_EX, np.eye(3))
    assert not result.ok
    assert np.isclose(result.worst_margin, -7 * S2)
    assert (0, 1, 2) in result.failures()


def test_singular_contact_matrix_fails_instead_of_dividing_by_zero():
    A = np.zeros((3, 3))          # W_CᵀAW_C = 0 for every C
    result = fx.check_force_assembly(W_EX, V0_EX, A)
    assert not result.ok and result.worst_margin == -np.inf
    with pytest.raises(ValueError, match="singular"):
        fx.contact_forces(W_EX, V0_EX, A, (0,))


def test_sufficient_conditions_and_leading_minors():
    check = fx.check_sufficient(W_EX, V0_EX, A_EX)
    assert check.ok and check.nominal_ok and check.basis_ok and check.positive_definite
    assert np.allclose(check.basis, [-1, 0, 0, 0, -1, 0, 0, 0, -1], atol=1e-12)
    assert np.allclose(fx.leading_minors(W_EX, A_EX), [1, 1, 1])
    bad = fx.check_sufficient(W_EX, -V0_EX, A_EX)
    assert not bad.ok and not bad.nominal_ok


def test_positive_definiteness_is_sufficient_not_necessary():
    # EXTENSION: a non-symmetric design matrix whose A is indefinite still passes (19)/(20)
    from forceasm import data

    alpha_star = np.array(data.value(recipes.COUNTER, "nonsymmetric_design_matrix"))
    Bv = fx.nominal_velocity_basis(W_EX)
    A = Bv @ alpha_star @ Bv.T
    assert np.isclose(np.linalg.eigvalsh(0.5 * (A + A.T))[0], -0.0712, atol=1e-4)
    assert fx.check_force_assembly(W_EX, V0_EX, A).ok
    assert not fx.check_sufficient(W_EX, V0_EX, A).ok


# --------------------------------------------------------------------------- #
# design (§VI)
# --------------------------------------------------------------------------- #


def test_string_out_is_row_major():
    A = np.arange(9.0).reshape(3, 3)
    assert np.array_equal(fx.string_out(A), [0, 1, 2, 3, 4, 5, 6, 7, 8])
    assert np.array_equal(fx.unstring(fx.string_out(A), 3), A)
    # w_iᵀ A w_j = kron(w_i, w_j) · vec(A), the identity behind Gᵀ
    wi, wj = W_EX[:, 0], W_EX[:, 2]
    assert np.isclose(wi @ A @ wj, np.kron(wi, wj) @ fx.string_out(A))


def test_condition_matrix_rows_and_signs():
    GT = fx.condition_matrix(W_EX)
    K = np.kron(W_EX.T, W_EX.T)
    for i in range(3):
        for j in range(3):
            row = 3 * i + j
            assert np.allclose(GT[row], (-1 if i == j else 1) * K[row])
    assert np.isclose(np.linalg.det(GT), -np.linalg.det(W_EX) ** 6)


def test_accommodation_basis_is_minus_inverse_of_GT_and_rank_one():
    BA = fx.accommodation_basis(W_EX)
    assert np.allclose(BA, -np.linalg.inv(fx.condition_matrix(W_EX)), atol=1e-12)
    Bv = fx.nominal_velocity_basis(W_EX)
    mats = fx.basis_matrices(W_EX)
    for i in range(3):
        for j in range(3):
            k = 3 * i + j
            expected = np.outer(Bv[:, i], Bv[:, j]) * (1 if i == j else -1)
            assert np.allclose(mats[k], expected)
            E = np.zeros((3, 3))
            E[i, j] = 1 if i == j else -1
            assert np.allclose(W_EX.T @ mats[k] @ W_EX, E, atol=1e-12)
    assert np.linalg.norm(mats[1] - mats[1].T) > 1


def test_design_matrix_eq57_and_its_inverse():
    alpha = np.arange(1.0, 10.0)
    M = fx.design_matrix(alpha)
    assert np.allclose(np.diag(M), [1, 5, 9]) and M[0, 1] == -2 and M[2, 1] == -8
    assert np.allclose(fx.design_coefficients(M), alpha)
    BA = fx.accommodation_basis(W_EX)
    assert np.allclose(W_EX.T @ fx.unstring(BA @ alpha) @ W_EX, M, atol=1e-10)


def test_design_admittance_defaults_reproduce_section_VII():
    v0, A = fx.design_admittance(W_EX)
    assert np.allclose(v0, V0_EX) and np.allclose(A, A_EX)
    assert np.allclose(A, fx.unstring(fx.accommodation_basis(W_EX) @ [1, 0, 0, 0, 1, 0, 0, 0, 1]))


def test_equal_force_design_eq61():
    v0, A = fx.equal_force_design(W_EX, approach_rate=2.0, contact_force=4.0)
    result = fx.check_force_assembly(W_EX, v0, A)
    assert result.ok
    for C, phi in result.forces.items():
        assert np.allclose(phi, 4.0)
        assert np.allclose(result.contrary[C], -2.0)


def test_off_diagonal_alpha_increases_forces_with_more_contacts():
    # §VII.B: α2 > 0 makes φ1 larger with fixels {1, 2} in contact than with {1} alone
    alpha = np.array([1, 0.5, 0, 0, 1, 0, 0, 0, 1.0])
    v0, A = fx.design_admittance(W_EX, alpha=alpha)
    result = fx.check_force_assembly(W_EX, v0, A)
    assert result.ok
    assert result.forces[(0, 1)][0] > result.forces[(0,)][0] + 0.1


def test_normal_form_eq62():
    point, A_prime = fx.normal_form(A_EX)
    assert np.allclose(point, [2.25, 1.25])
    assert np.allclose(A_prime, [[0.75, 0.25, 0], [0.25, 0.75, 0], [0, 0, 4]])
    assert np.allclose(np.linalg.eigvalsh(A_prime), [0.5, 1, 4])
    # the eigenvector of 0.5 is fixel 1's force direction
    values, vectors = np.linalg.eigh(A_prime[:2, :2])
    assert np.isclose(abs(vectors[:, 0] @ W_EX[:2, 0]), 1.0)


def test_basis_rotation_centers():
    out = fx.basis_rotation_centers(W_EX)
    assert [s for _, s in out] == ["CCW", "CW", "CCW"]
    assert np.allclose([c for c, _ in out], [[2, 1], [2, 2], [3, 1]])


def test_spatial_fixture_design_and_check():
    W = fx.random_fixture(6, seed=11)
    GT = fx.condition_matrix(W)
    assert GT.shape == (36, 36) and np.linalg.matrix_rank(GT) == 36
    v0, A = fx.design_admittance(W)
    assert np.allclose(W.T @ A @ W, np.eye(6), atol=1e-9)
    result = fx.check_force_assembly(W, v0, A)
    assert result.ok and len(result.forces) == 64
    assert all(np.allclose(phi, 1.0) for phi in result.forces.values())


# --------------------------------------------------------------------------- #
# properties on random fixtures
# --------------------------------------------------------------------------- #


def _random_design(dim, seed, cross):
    """A random fixture, rates ν > 0 and coefficients α ≥ 0 with cross terms up to ``2·cross/N``."""
    rng = np.random.default_rng(seed)
    W = fx.random_fixture(dim, seed=seed)
    nu = rng.uniform(0.1, 3.0, dim)
    # cross terms scaled by 2/N so that most draws keep α* positive definite
    alpha_star = np.diag(rng.uniform(0.5, 2.0, dim)) - rng.uniform(0, 2 * cross / dim, (dim, dim)) * (1 - np.eye(dim))
    return W, nu, fx.design_coefficients(alpha_star)


@SETTINGS
@given(seed=st.integers(0, 10**6), dim=st.sampled_from([3, 6]), cross=st.floats(0.0, 1.0))
def test_property_designed_admittance_assembles(seed, dim, cross):
    # §VI.D: every α ≥ 0 whose α* is positive definite gives a force-assembling (v0, A)
    W, nu, alpha = _random_design(dim, seed, cross)
    alpha_star = fx.design_matrix(alpha)
    assume(np.linalg.eigvalsh(0.5 * (alpha_star + alpha_star.T))[0] > 1e-3)
    v0, A = fx.design_admittance(W, nu=nu, alpha=alpha)
    assert np.allclose(-W.T @ v0, nu, atol=1e-9)
    assert np.allclose(W.T @ A @ W, alpha_star, atol=1e-8)
    assert fx.check_sufficient(W, v0, A).ok
    result = fx.check_force_assembly(W, v0, A)
    assert result.ok, (result.worst_margin, result.worst_subset)


@SETTINGS
@given(values=st.lists(st.floats(-1e6, 1e6, allow_nan=False), min_size=36, max_size=36),
       n=st.sampled_from([3, 6]))
def test_property_stringing_round_trips(values, n):
    vec = np.array(values[: n * n])
    assert np.array_equal(fx.string_out(fx.unstring(vec, n)), vec)


@SETTINGS
@given(seed=st.integers(0, 10**6))
def test_property_normal_form_decouples_and_transforms_back(seed):
    rng = np.random.default_rng(seed)
    L = rng.normal(size=(3, 3))
    A = L @ L.T + 0.1 * np.eye(3)
    point, A_prime = fx.normal_form(A)
    scale = np.abs(A).max() * (1 + np.abs(point).max()) ** 2
    assert np.allclose(A_prime[:2, 2], 0, atol=1e-10 * scale) and np.allclose(A_prime[2, :2], 0, atol=1e-10 * scale)
    T_inv = np.linalg.inv(np.array([[1, 0, 0], [0, 1, 0], [-point[1], point[0], 1]]))
    assert np.allclose(T_inv.T @ A_prime @ T_inv, A, atol=1e-9 * scale)


@SETTINGS
@given(seed=st.integers(0, 10**6))
def test_property_basis_centres_are_line_intersections(seed):
    # b_vi is reciprocal to the other two fixels, so it rotates about where their lines of action meet
    W = fx.random_fixture(3, seed=seed)
    for i, (center, sense) in enumerate(fx.basis_rotation_centers(W)):
        others = [j for j in range(3) if j != i]
        if center is None:
            continue
        assert np.allclose(planar_twist_about(center, 1.0) @ W[:, others], 0, atol=1e-8 * (1 + np.abs(center).max()))


# --------------------------------------------------------------------------- #
# bad input
# --------------------------------------------------------------------------- #


def test_rank_deficient_W_raises_not_deterministic_naming_rank_and_twist():
    with pytest.raises(fx.NotDeterministicError, match=r"rank 2 < N = 3") as info:
        fx.design_admittance(W_FIG3)
    assert isinstance(info.value, ValueError)
    assert info.value.rank == 2
    assert np.allclose(W_FIG3.T @ info.value.free_twist, 0, atol=1e-12)
    for func in (fx.nominal_velocity_basis, fx.condition_matrix, fx.accommodation_basis, fx.equal_force_design):
        with pytest.raises(fx.NotDeterministicError):
            func(W_FIG3)


def test_non_square_W_raises_not_deterministic():
    W4 = np.column_stack([W_EX, W_EX[:, 0]])
    with pytest.raises(fx.NotDeterministicError, match="m = N = 3"):
        fx.design_admittance(W4)


@pytest.mark.parametrize("bad, message", [
    (np.ones((4, 3)), r"shape \(3, m\)"),
    (np.ones(3), r"shape \(3, m\)"),
    (np.full((3, 3), np.nan), "finite"),
    (np.array([[np.inf, 0, 0], [0, 1, 0], [0, 0, 1]]), "finite"),
])
def test_bad_W_raises_value_error(bad, message):
    for func in (fx.is_deterministic, fx.design_admittance, fx.detaching_cone_rays, fx.is_accessible):
        with pytest.raises(ValueError, match=message):
            func(bad)


def test_bad_controller_and_design_inputs():
    with pytest.raises(ValueError, match=r"v0 must have shape \(3,\)"):
        fx.check_force_assembly(W_EX, [1.0, 2.0], A_EX)
    with pytest.raises(ValueError, match=r"A must have shape \(3, 3\)"):
        fx.check_force_assembly(W_EX, V0_EX, np.eye(2))
    with pytest.raises(ValueError, match="finite"):
        fx.check_sufficient(W_EX, [np.nan, 0, 0], A_EX)
    with pytest.raises(ValueError, match="nu must be positive"):
        fx.design_admittance(W_EX, nu=[1.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="non-negative"):
        fx.design_admittance(W_EX, alpha=[1, -0.1, 0, 0, 1, 0, 0, 0, 1])
    with pytest.raises(ValueError, match="positive definite"):
        fx.design_admittance(W_EX, alpha=[1, 2, 0, 2, 1, 0, 0, 0, 1])
    with pytest.raises(ValueError, match="N²"):
        fx.design_matrix(np.ones(8))
    with pytest.raises(ValueError, match="n² = 9"):
        fx.unstring(np.ones(8), 3)
    with pytest.raises(ValueError, match="square"):
        fx.string_out(np.ones((2, 3)))
    with pytest.raises(ValueError, match="distinct fixel indices"):
        fx.contact_forces(W_EX, V0_EX, A_EX, (0, 3))
    with pytest.raises(ValueError, match="a33"):
        fx.normal_form(np.diag([1.0, 1.0, 0.0]))
    with pytest.raises(ValueError, match="non-zero"):
        fx.planar_wrench([0, 0], [0, 0])
    with pytest.raises(ValueError, match="dim"):
        fx.random_fixture(4, seed=0)
    with pytest.raises(ValueError, match="approach_rate"):
        fx.equal_force_design(W_EX, approach_rate=-1.0)


# --------------------------------------------------------------------------- #
# errata (each named by a claim in papers/schimmels1992/claims.toml)
# --------------------------------------------------------------------------- #


def test_erratum_sign_of_eq19():
    """(19) needs its minus sign: only then is the contact twist reciprocal to the contacts, as (17) demands."""
    C = (0, 1, 2)
    Wc = W_EX[:, list(C)]
    printed = recipes.eq19_as_printed_in_preprint(W_EX, V0_EX, A_EX, C)
    corrected = fx.contact_forces(W_EX, V0_EX, A_EX, C)
    assert np.allclose(printed, -1.0) and np.allclose(corrected, 1.0)
    # (17): W_Cᵀ(v0 + A W_C φ) = 0 holds for the corrected φ, not for the printed one
    assert np.allclose(Wc.T @ (V0_EX + A_EX @ Wc @ corrected), 0, atol=1e-12)
    assert np.allclose(Wc.T @ (V0_EX + A_EX @ Wc @ printed), -2.0)
    # a frictionless fixel can only push: the printed forces are impossible
    assert np.all(printed < 0)


def test_erratum_sign_of_eq20():
    """(20) needs a minus before its second term: it must equal W_C̄ᵀ v of the actual contact twist (18)."""
    v0, A = recipes.e2_design()
    C = (0,)
    phi = fx.contact_forces(W_EX, v0, A, C)
    v = v0 + A @ W_EX[:, [0]] @ phi                          # the twist while touching fixel 1 only
    actual = W_EX[:, [1, 2]].T @ v                           # (18), evaluated directly
    printed = recipes.eq20_as_printed(W_EX, v0, A, C)
    corrected = fx.check_force_assembly(W_EX, v0, A).contrary[C]
    assert np.allclose(actual, corrected) and np.allclose(corrected, [-2.8, -1.0])
    assert np.allclose(printed, [0.8, -1.0])
    # the design is valid: every condition holds, and forces grow with contacts as §VII.B predicts
    result = fx.check_force_assembly(W_EX, v0, A)
    assert result.ok
    assert np.allclose(result.forces[(0, 1)], [290 / 19, 280 / 19])
    # and it inserts in the quasi-static simulation from a misalignment touching fixel 1 first
    from forceasm import quasistatic as qs

    fixture = qs.example_fixture(nu=[2.0, 1.0, 1.0], alpha=fx.design_coefficients(W_EX.T @ A @ W_EX))
    d = -fx.nominal_velocity_basis(W_EX) @ np.array([0.002, 0.02, 0.02])
    sim = qs.simulate_insertion(fixture, qs.pose_from_twist(fixture, d), dt=5e-4)
    assert sim.status[0] == "inserted" and sim.contact_order[0][0] == 0


def test_erratum_eq47_not_strict():
    """(47) must be '≤': the paper's own design has six zero entries and still assembles."""
    strict = fx.check_sufficient(W_EX, V0_EX, A_EX, strict=True)
    relaxed = fx.check_sufficient(W_EX, V0_EX, A_EX, strict=False)
    assert not strict.ok and relaxed.ok
    assert np.sum(np.abs(strict.basis) < 1e-12) == 6
    assert fx.check_force_assembly(W_EX, V0_EX, A_EX).ok       # the necessary-and-sufficient test agrees


def test_erratum_eq27_sign():
    """(27) is −w₁ᵀAw₁ < 0, like (30) and (33): with C = {1}, φ₁ = ν₁/(w₁ᵀAw₁) > 0 needs w₁ᵀAw₁ > 0."""
    w1 = W_EX[:, 0]
    quad = w1 @ A_EX @ w1
    assert quad > 0
    assert not (quad < 0)                                     # the printed form rejects the paper's design
    assert -quad < 0 and recipes.eq27_holds_for_example()
    phi = fx.contact_forces(W_EX, V0_EX, A_EX, (0,))
    assert np.isclose(phi[0], -(w1 @ V0_EX) / quad) and phi[0] > 0


def test_erratum_eq45_entry():
    """(45) is det(WᵀAW) > 0: the printed (3,3) entry w₂ᵀAw₃ gives 0 for the paper's own design."""
    assert np.isclose(recipes.eq45_as_printed(W_EX, A_EX), 0.0, atol=1e-12)
    assert np.isclose(recipes.eq45_determinant(), 1.0)
    assert np.isclose(np.linalg.det(W_EX.T @ A_EX @ W_EX), 1.0)


def test_erratum_BA_column_7_truncated():
    """Column 7 of B_A is −b_v3 b_v1ᵀ; its 3√2 entries round to 4.243, not the printed 4.242."""
    Bv = fx.nominal_velocity_basis(W_EX)
    column = fx.accommodation_basis(W_EX)[:, 6]
    assert np.allclose(column, fx.string_out(-np.outer(Bv[:, 2], Bv[:, 0])), atol=1e-12)
    assert np.isclose(column[3], 3 * S2) and np.isclose(column[5], 3 * S2)
    assert round(float(column[3]), 3) == 4.243
    assert abs(column[3] - 4.242) > 5e-4                       # outside the printed precision


def test_docstring_examples():
    import doctest

    from forceasm import fixtures, quasistatic

    for module in (fixtures, quasistatic):
        result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.attempted > 0 and result.failed == 0, module.__name__
