"""Tests of forceasm.friction (Schimmels & Peshkin 1994): units, errata, properties."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import nnls
from scipy.spatial import ConvexHull

from forceasm import data, fixtures
from forceasm import friction as fr
from papers.schimmels1994 import recipes

ROT90 = np.array([[0.0, -1.0], [1.0, 0.0]])
PROPERTY = settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


def planar_fixture(seed: int):
    """A random deterministic planar fixture with tangents = normals rotated +90°, or ``None`` if ill-conditioned."""
    rng = np.random.default_rng(seed)
    points = rng.uniform(-1, 1, (3, 2))
    normals = rng.normal(size=(3, 2))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    W = fixtures.wrench_matrix(points, normals)
    if np.linalg.svd(W, compute_uv=False)[-1] < 0.1:
        return None
    return W, fixtures.wrench_matrix(points, normals @ ROT90.T)


def random_case(seed: int, fraction: float):
    """``(W, Ŵ, μ)``: a random planar fixture (hypothesis skips ill-conditioned draws) and μ = fraction·min(μ*, 1)."""
    fixture = planar_fixture(seed)
    assume(fixture is not None)
    W, W_hat = fixture
    return W, W_hat, fraction * min(fr.max_characteristic_friction(W, W_hat), 1.0)


# --------------------------------------------------------------------------- #
# errata named by the ledger
# --------------------------------------------------------------------------- #


def test_erratum_o4_is_minus_1133():
    """Table 1/2 row 1 and step 4: o₄ = (row 4 of {1}L)·p = [0.25, 1]·[−0.267, −1.067] = −1.133, not −0.133."""
    L = recipes.ex1_L1()
    p = np.linalg.solve(L[[0, 1]], [0.0, -1.0])
    assert L[3] @ p == pytest.approx(-(0.25 * 0.25 + 1.0) / (1 - 0.25**2) * 1.0, abs=1e-12)
    assert L[3] @ p == pytest.approx(-1.1333, abs=1e-4)
    # with the printed −0.133 the row would nearly be satisfied with equality, which no other entry suggests
    assert abs(L[3] @ p - (-0.133)) > 1.0


def test_erratum_truncated_entries():
    """-8/17 (Ex1 Gᵀ B_A) and -1/6 (Ex2 {3}B_a) are printed truncated, -0.470 and -0.166; rounding gives -0.471, -0.167."""
    GB = np.asarray(recipes.ex1_GB())
    Ba3 = np.asarray(recipes.ex2_Ba3())
    for exact, printed in ((GB[1, 1], -0.470), (GB[3, 3], -0.470), (Ba3[1, 4], -0.166)):
        assert exact in (pytest.approx(-8 / 17, abs=1e-12), pytest.approx(-1 / 6, abs=1e-12))
        assert abs(exact - printed) > 0.0005  # outside half a unit of the last printed digit
        assert np.trunc(exact * 1000) / 1000 == pytest.approx(printed, abs=1e-12)
        assert round(exact, 3) != printed


def test_erratum_at_most_r_per_diagonal_entry():
    """§3.3 bounds the basis matrices per diagonal entry of P by r = 2; Example 2 has sub-cones of 5, 3, 5 edges."""
    W, W_hat, mu = recipes.example2()
    assert [len(e) for e in fr.subspace_edges(W, W_hat, mu)] == [5, 3, 5]
    per_entry = np.zeros(3, dtype=int)
    for A in recipes.ex2_basis():
        P = fr.power_matrix(W, A)
        rows = np.flatnonzero(np.abs(P).max(axis=1) > 1e-9)
        assert len(rows) == 1                       # each basis matrix powers one row of P (Eq. 24)
        per_entry += np.abs(np.diag(P)) > 1e-9
    assert per_entry.max() == recipes.ex2_max_matrices_per_diagonal_entry() == 4 > 2


def test_erratum_rows_127_fix_first_row():
    """Rows 1–2 of G_μᵀ (Eq. 12) involve only a11, a12 and are independent, so as equalities a11 = a12 = 0."""
    G = recipes.ex1_condition_matrix()
    assert np.all(G[[0, 1]][:, 2:] == 0)
    assert np.linalg.matrix_rank(G[[0, 1]][:, :2]) == 2
    edge = recipes.ex1_edge_rows_127()
    assert edge[2] != 0          # a21 = −1 on the printed edge [0 0 −1 4]
    np.testing.assert_allclose(edge[:2], 0.0, atol=1e-15)


def test_erratum_table2_is_subspace_2():
    """The matrix printed in Table 2 (headed {1}L) is {2}L; {1}L differs from it in every row."""
    W, W_hat, mu = recipes.example1()
    L1, L2 = (fr.subspace_conditions(W, W_hat, mu, i) for i in range(2))
    printed = np.array(data.value(recipes.EX1, "table2_L"))
    np.testing.assert_array_equal(L2, printed)
    assert np.all(np.any(L1 != printed, axis=1))


def test_erratum_spatial_count():
    """Eq. (6) for r = 4, N = 6: 144!/(35!·109!) computed with exact integer factorials is 3.72e33."""
    exact = math.factorial(144) // (math.factorial(35) * math.factorial(109))
    assert exact == fr.combination_count_full(4, 6) == 3720132147124647210937719983999040
    assert f"{exact:.2e}" == "3.72e+33"
    assert exact * 100 < 4.06e35                          # the printed value is over a hundred times too large
    log_y = (math.lgamma(145) - math.lgamma(36) - math.lgamma(110)) / math.log(10)
    assert log_y == pytest.approx(33.5706, abs=1e-4)
    assert math.log10(exact / 255024) == pytest.approx(28.16, abs=0.01)


# --------------------------------------------------------------------------- #
# bad input
# --------------------------------------------------------------------------- #


@pytest.mark.parametrize("mu", [-0.1, float("nan"), float("inf"), "high"])
def test_bad_mu(mu):
    with pytest.raises(ValueError, match="mu"):
        fr.friction_edges(np.eye(2), [[0, 1], [1, 0]], mu)


def test_non_deterministic():
    W = np.array([[1.0, 0.707, 0.0], [0.0, 0.707, 1.0], [-1.0, 0.0, 1.0]])      # 1992 Fig. 3: concurrent lines
    with pytest.raises(fixtures.NotDeterministicError):
        fr.max_characteristic_friction(W, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="rank 1"):
        fr.accommodation_basis_friction([[1.0, 2.0], [2.0, 4.0]], [[0, 1], [1, 0]], 0.1)


def test_tangent_not_orthogonal():
    with pytest.raises(ValueError, match="orthogonal"):
        fr.friction_edges(np.eye(2), [[1.0, 1.0], [1.0, 0.0]], 0.1)


def test_tangent_magnitude_and_missing_tangent():
    with pytest.raises(ValueError, match="magnitude"):
        fr.friction_edges(np.eye(2), [[0, 2.0], [1.0, 0]], 0.1)
    with pytest.raises(ValueError, match="zero column"):
        fr.accommodation_basis_friction(np.eye(2), [[0, 0.0], [0, 0.0]], 0.1)
    assert len(fr.accommodation_basis_friction(np.eye(2), np.zeros((2, 2)), 0.0)) == 4


def test_bad_shapes():
    with pytest.raises(ValueError, match="W_tangent must have shape"):
        fr.friction_edges(np.eye(3), np.zeros((3, 2)), 0.1)
    with pytest.raises(ValueError, match="rows"):
        fr.friction_edges(np.eye(4), np.zeros((4, 4)), 0.1)
    with pytest.raises(ValueError, match="i must be"):
        fr.subspace_conditions(np.eye(2), [[0, 1], [1, 0]], 0.1, 2)
    with pytest.raises(ValueError, match="S must be square"):
        fr.dominance_margins(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="mu must be a finite"):
        fr.simulate_quasistatic(np.eye(2), [[0, 1], [1, 0]], np.zeros(2), np.eye(2), float("nan"), np.zeros((1, 2)))


def test_friction_too_high_states_mu_star():
    W, W_hat, _ = recipes.example2()
    mu_star = fr.max_characteristic_friction(W, W_hat)
    with pytest.raises(fr.FrictionTooHighError, match=r"0\.4717") as info:
        fr.accommodation_basis_friction(W, W_hat, mu_star)
    assert info.value.mu_star == mu_star
    assert isinstance(info.value, ValueError)
    assert len(fr.accommodation_basis_friction(W, W_hat, mu_star * (1 - 1e-5))) == 13


# --------------------------------------------------------------------------- #
# units
# --------------------------------------------------------------------------- #


def test_condition_matrix_is_kron_of_subspaces():
    """Eq. (11): the rows of G_μᵀ with first factor w_iᵀ are w_iᵀ ⊗ {i}L."""
    W, W_hat, mu = recipes.example2()
    G = fr.condition_matrix_friction(W, W_hat, mu).reshape(2, 3, 3, 9)
    for i in range(3):
        L = fr.subspace_conditions(W, W_hat, mu, i)
        np.testing.assert_allclose(G[:, i].reshape(6, 9), np.kron(W[:, i][None], L), atol=1e-14)


def test_condition_matrix_means_power_conditions():
    """Row (k, i, j) times string_out(A) is s_ij w_iᵀ A w_j^k."""
    W, W_hat, mu = recipes.example2()
    A = np.random.default_rng(3).normal(size=(3, 3))
    E = fr.edge_stack(W, W_hat, mu)
    values = fr.condition_matrix_friction(W, W_hat, mu) @ A.ravel()
    expected = [(-1 if i == j else 1) * W[:, i] @ A @ E[k][:, j] for k in range(2) for i in range(3) for j in range(3)]
    np.testing.assert_allclose(values, expected, atol=1e-12)


def test_frictionless_reduces_to_1992_on_its_example():
    s = math.sqrt(2.0)
    W0 = np.array([[s / 2, 1, 0], [-s / 2, 0, 1], [-2 * s, -1, 2]])
    basis = np.array(fr.accommodation_basis_friction(W0, np.zeros((3, 3)), 0.0))
    np.testing.assert_allclose(basis, fixtures.basis_matrices(W0), atol=1e-12)
    G = fr.condition_matrix_friction(W0, np.zeros((3, 3)), 0.0)
    np.testing.assert_array_equal(G[:9], fixtures.condition_matrix(W0))
    np.testing.assert_array_equal(G[9:], fixtures.condition_matrix(W0))


def test_checker_at_zero_friction_matches_1992():
    s = math.sqrt(2.0)
    W0 = np.array([[s / 2, 1, 0], [-s / 2, 0, 1], [-2 * s, -1, 2]])
    v0, A = fixtures.design_admittance(W0)
    for A_try in (A, np.eye(3), A + np.array([[0, 3, 0], [0, 0, 0], [1, 0, 0.0]])):
        ours = fr.check_force_assembly_friction(W0, np.zeros((3, 3)), v0, A_try, 0.0)
        ref = fixtures.check_force_assembly(W0, v0, A_try)
        assert ours.ok == ref.ok
        assert ours.worst_margin == pytest.approx(ref.worst_margin, rel=1e-9, abs=1e-12)


def test_mu_star_against_polynomial_fit():
    """μ* from eigenvalues equals the smallest positive real root of each exactly fitted Eq. (4) polynomial."""
    for seed in range(20):
        fixture = planar_fixture(seed)
        if fixture is None:
            continue
        W, W_hat = fixture
        grid = np.arange(4.0)
        values = np.array([fr.characteristic_determinants(W, W_hat, mu)[1] for mu in grid])   # (4, 8)
        roots = []
        for column in values.T:
            coef = np.polynomial.polynomial.polyfit(grid, column, 3)
            r = np.polynomial.polynomial.polyroots(coef)
            roots += [z.real for z in r if abs(z.imag) < 1e-7 and z.real > 1e-9]
        expected = min(roots) if roots else math.inf
        assert fr.max_characteristic_friction(W, W_hat) == pytest.approx(expected, rel=1e-7)
        _, coef = fr.characteristic_polynomials(W, W_hat)
        for mu in (0.3, 1.7):
            np.testing.assert_allclose(np.polynomial.polynomial.polyval(mu, coef.T),
                                       fr.characteristic_determinants(W, W_hat, mu)[1], rtol=1e-9, atol=1e-12)


def test_example1_design_fails_just_past_mu_star():
    W, W_hat, _ = recipes.example1()
    check = fr.check_force_assembly_friction(W, W_hat, [-1.0, -1.0], [[4.0, -1.0], [-1.0, 4.0]], 1.01)
    assert not check.ok
    assert check.worst_margin == pytest.approx(-33.33, abs=0.01)


def test_paper_search_finds_the_same_edges():
    """The 4-step algorithm over every trial finds exactly the cone_edges directions (Example 2)."""
    W, W_hat, mu = recipes.example2()
    for i in range(3):
        L = fr.subspace_conditions(W, W_hat, mu, i)
        found = np.array([t.p / np.linalg.norm(t.p) for t in fr.paper_edge_search(L) if t.is_edge])
        unique = {tuple(np.round(y, 9)) for y in found}
        ours = {tuple(np.round(y, 9)) for y in fr.cone_edges(L)}
        assert unique == ours


def qhull_edges(L: np.ndarray) -> np.ndarray:
    """Independent enumeration: facets through the origin of conv({0} ∪ rows of L) have outward normals = edges."""
    rows = L / np.linalg.norm(L, axis=1, keepdims=True)
    hull = ConvexHull(np.vstack([np.zeros(L.shape[1]), rows]))
    normals = hull.equations[np.abs(hull.equations[:, -1]) < 1e-12, :-1]
    unique = []
    for n in normals / np.linalg.norm(normals, axis=1, keepdims=True):   # Qhull splits facets into triangles
        if not any(np.linalg.norm(n - u) < 1e-7 for u in unique):
            unique.append(n)
    return np.array(unique)


def same_directions(a: np.ndarray, b: np.ndarray, tol: float = 1e-7) -> bool:
    return len(a) == len(b) and all(np.min(np.linalg.norm(b - y, axis=1)) < tol for y in a)


@PROPERTY
@given(seed=st.integers(0, 10_000), fraction=st.floats(0.001, 0.999))
def test_cone_edges_match_qhull(seed, fraction):
    W, W_hat, mu = random_case(seed, fraction)
    for i in range(3):
        L = fr.subspace_conditions(W, W_hat, mu, i)
        assert same_directions(fr.cone_edges(L), qhull_edges(L))
        ours = fr.subspace_edges(W, W_hat, mu)[i]
        assert same_directions(ours / np.linalg.norm(ours, axis=1, keepdims=True), qhull_edges(L))


# --------------------------------------------------------------------------- #
# properties on random planar fixtures
# --------------------------------------------------------------------------- #


@PROPERTY
@given(seed=st.integers(0, 10_000))
def test_zero_friction_equals_1992_basis(seed):
    fixture = planar_fixture(seed)
    assume(fixture is not None)
    W, W_hat = fixture
    basis = np.array(fr.accommodation_basis_friction(W, W_hat, 0.0))
    np.testing.assert_allclose(basis, fixtures.basis_matrices(W), atol=1e-10 * np.abs(basis).max())


@PROPERTY
@given(seed=st.integers(0, 10_000), fraction=st.one_of(st.just(1e-12), st.floats(0.0, 0.999)))
def test_basis_meets_linear_conditions_and_below(seed, fraction):
    """Every basis matrix meets Eq. (2) at μ and at every μ' ≤ μ (the cones shrink with μ)."""
    W, W_hat, mu = random_case(seed, fraction)
    basis = fr.accommodation_basis_friction(W, W_hat, mu)
    BA = np.column_stack([A.ravel() for A in basis])
    scale = np.abs(BA).max()
    for mu_test in (mu, 0.5 * mu, 0.0):
        assert np.max(fr.condition_matrix_friction(W, W_hat, mu_test) @ BA) <= 1e-9 * scale
    assert all(np.linalg.matrix_rank(A) == 1 for A in basis)
    P = fr.power_matrix(W, np.array(basis))
    for (i, _), p in zip(fr.basis_labels(W, W_hat, mu), P):
        others = np.delete(p, i, axis=0)
        assert np.abs(others).max() <= 1e-9 * np.abs(p).max()


@PROPERTY
@given(seed=st.integers(0, 10_000), fraction=st.floats(0.0, 1.0), weights_seed=st.integers(0, 1000))
def test_pd_combinations_pass_necessary_and_sufficient(seed, fraction, weights_seed):
    """A nonnegative basis combination with PD symmetric part, and v0 in V0, passes App. A at μ."""
    W, W_hat, mu = random_case(seed, fraction / 2)
    basis = np.array(fr.accommodation_basis_friction(W, W_hat, mu))
    design = fr.max_dominance_design(W, basis)
    assume(design.strictly_dominant)
    rng = np.random.default_rng(weights_seed)
    extra = rng.exponential(1.0, len(basis)) * (rng.random(len(basis)) < 0.3)
    A = design.A / np.abs(design.A).max() + 0.3 * np.einsum("k,kab->ab", extra, basis) / np.abs(basis).max()
    assume(np.linalg.eigvalsh(fr.symmetric_part(A))[0] > 1e-6)
    v0 = fixtures.nominal_velocity_basis(W) @ rng.uniform(0.2, 1.0, 3)
    check = fr.check_force_assembly_friction(W, W_hat, v0, A, mu)
    assert check.ok, (mu, check)
    assert check.n_conditions == 81


@PROPERTY
@given(seed=st.integers(0, 10_000), fraction=st.floats(0.0, 1.2), weights_seed=st.integers(0, 1000))
def test_sufficient_conditions_imply_necessary_and_sufficient(seed, fraction, weights_seed):
    """Eqs. (1)–(4), with the strict diagonal rows, imply (A.1)–(A.2) on random designs.

    Designs: a dominance-LP design at μ_d = μ*/3 plus a random nonnegative basis
    combination, tested at μ = fraction·μ_d (above μ_d Eq. 2 may fail: then skipped).
    """
    fixture = planar_fixture(seed)
    assume(fixture is not None)
    W, W_hat = fixture
    design_mu = min(fr.max_characteristic_friction(W, W_hat), 1.0) / 3
    basis = np.array(fr.accommodation_basis_friction(W, W_hat, design_mu))
    rng = np.random.default_rng(weights_seed)
    extra = rng.exponential(1.0, len(basis)) * (rng.random(len(basis)) < 0.3)
    A = (fr.max_dominance_design(W, basis).A / np.abs(basis).max()
         + 0.3 * np.einsum("k,kab->ab", extra, basis) / np.abs(basis).max())
    v0 = fixtures.nominal_velocity_basis(W) @ rng.uniform(0.2, 1.0, 3)
    mu = fraction * design_mu
    assume(fr.check_sufficient_friction(W, W_hat, v0, A, mu).ok)
    assert fr.check_force_assembly_friction(W, W_hat, v0, A, mu).ok


def test_dominant_designs_are_pd_and_pass():
    W, W_hat, mu = recipes.example2()
    basis = fr.accommodation_basis_friction(W, W_hat, mu)
    for design in (fr.max_dominance_design(W, basis), fr.most_dominant_design(W, basis)):
        assert design.strictly_dominant
        assert design.alpha.sum() == pytest.approx(1.0)
        assert np.linalg.eigvalsh(fr.symmetric_part(design.A))[0] > 0
        v0 = fixtures.nominal_velocity_basis(W) @ np.ones(3)
        assert fr.check_sufficient_friction(W, W_hat, v0, design.A, mu).ok
        assert fr.check_force_assembly_friction(W, W_hat, v0, design.A, mu).ok


def test_z_matrix_lemma():
    """A.58–A.60: a 3×3 Z-matrix with positive principal minors has a nonnegative inverse (so φ > 0 in A.1)."""
    rng = np.random.default_rng(0)
    checked = 0
    for _ in range(2000):
        M = -rng.exponential(1.0, (3, 3))
        M[np.diag_indices(3)] = rng.exponential(3.0, 3)
        minors = [np.linalg.det(M[np.ix_(S, S)]) for k in (1, 2, 3) for S in itertools.combinations(range(3), k)]
        if min(minors) <= 0:
            continue
        checked += 1
        assert np.all(np.linalg.inv(M) >= -1e-12)
    assert checked > 100


def test_pyramid_contains_circular_cone():
    """The circumscribed pyramid: every force of the circular Coulomb cone is a nonnegative combination of its edges."""
    Ws, Ts = recipes.spatial_fixture()
    mu = 0.3
    E = fr.pyramid_edges(Ws, Ts, mu)
    assert E.shape == (4, 6, 6)
    for j in range(6):
        n, t1, t2 = Ws[:3, j], Ts[0][:3, j], Ts[1][:3, j]
        edges = E[:, :3, j].T
        for angle in np.linspace(0, 2 * np.pi, 13):
            f = n + mu * (np.cos(angle) * t1 + np.sin(angle) * t2)
            _, residual = nnls(edges, f)
            assert residual < 1e-9


def test_spatial_basis_sizes():
    Ws, Ts = recipes.spatial_fixture()
    mu = 0.2 * fr.max_characteristic_friction(Ws, Ts)
    G = fr.condition_matrix_friction(Ws, Ts, mu)
    assert G.shape == (144, 36)
    basis = fr.accommodation_basis_friction(Ws, Ts, mu)
    BA = np.column_stack([A.ravel() for A in basis])
    assert np.max(G @ BA) <= 1e-9 * np.abs(BA).max()
    assert fr.characteristic_determinants(Ws, Ts, mu)[1].shape == (4**6,)


def test_cross_section_triangle_collapses_at_mu_star():
    W, W_hat, _ = recipes.example2()
    mu_star = fr.max_characteristic_friction(W, W_hat)
    areas = [recipes.ex2_triangle_area(mu) for mu in np.linspace(0.05, mu_star * 0.999, 8)]
    assert np.all(np.diff(areas) < 0)
    assert recipes.ex2_triangle_area(mu_star * (1 - 1e-6)) < 1e-6
    assert fr.subspace_edges(W, W_hat, mu_star * 1.001)[1].shape == (0, 3)


def test_simulation_agrees_with_appendix_a():
    """Extension: where App. A holds for the design, every simulated insertion assembles."""
    W, W_hat, mu = recipes.example2()
    v0, A = recipes.example2_v0(), recipes.example2_design().A
    gaps = recipes.initial_gaps(150)
    for mu_test in (0.0, 0.25, 0.35):
        assert fr.check_force_assembly_friction(W, W_hat, v0, A, mu_test).ok
        assert set(fr.simulate_quasistatic(W, W_hat, v0, A, mu_test, gaps)) == {"assembled"}
    outcomes = fr.simulate_quasistatic(W, W_hat, v0, A, 0.45, gaps)
    assert not fr.check_force_assembly_friction(W, W_hat, v0, A, 0.45).ok
    assert "assembled" in outcomes and len(set(outcomes)) > 1


def test_contact_motion_frictionless_matches_contact_forces():
    """At μ = 0 one contact slides with the 1992 contact force φ_C (Eq. 19 there)."""
    W, W_hat, _ = recipes.example2()
    v0, A = recipes.example2_v0(), recipes.example2_design().A
    motion = fr.contact_motion(W, W_hat, v0, A, 0.0, (0,))
    phi = fixtures.contact_forces(W, v0, A, (0,))
    np.testing.assert_allclose(motion.twist, v0 + A @ W[:, 0] * phi[0], atol=1e-12)


# --------------------------------------------------------------------------- #
# the data behind Figs. 1–3
# --------------------------------------------------------------------------- #

WINDOW = ((-5.0, 5.0), (-9.0, 7.0))


def _section(i: int, omega: float) -> np.ndarray:
    W, W_hat, mu = recipes.example2()
    return fr.cross_section(fr.subspace_conditions(W, W_hat, mu, i), omega, WINDOW)


def _same_points(a, b) -> bool:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return len(a) == len(b) and all(np.min(np.linalg.norm(b - p, axis=1)) < 1e-9 for p in a)


def test_fig2_triangle_and_fig3_pentagon_are_spanned_by_their_edges():
    assert _same_points(_section(1, -1.0), [[-2 / 5, 7 / 5], [22 / 17, 31 / 17], [1 / 2, 5]])
    assert len(_section(1, 1.0)) == 0
    pentagon = [[-1, -1], [1 / 2, -7], [2, -1], [26 / 15, 1 / 15], [-10 / 17, 11 / 17]]
    assert _same_points(_section(2, 1.0), pentagon)
    assert len(_section(2, -1.0)) == 0
    assert _same_points(recipes.ex2_rotation_centres(2), [pentagon[k] for k in (0, 4, 3, 2, 1)])


def test_fig1_regions():
    """CW (a₃ = −1): unbounded, lower left, through (−2, 1), (−22/15, 13/15), (−1, −1); CCW: wedge with apex (14/5, 11/5)."""
    cw, ccw = _section(0, -1.0), _section(0, 1.0)
    for corner in ([-2, 1], [-22 / 15, 13 / 15], [-1, -1]):
        assert np.min(np.linalg.norm(cw - corner, axis=1)) < 1e-9
    assert np.any(np.isclose(cw[:, 0], -5.0)) and np.any(np.isclose(cw[:, 1], -9.0))   # reaches the window edge
    assert np.min(np.linalg.norm(ccw - [14 / 5, 11 / 5], axis=1)) < 1e-9
    assert np.all(ccw[:, 0] >= 14 / 5 - 1e-9) and np.all(ccw[:, 1] >= 11 / 5 - 1e-9)
    centres = recipes.ex2_rotation_centres(0)
    assert np.isnan(centres[3]).all()                                      # b_a4 is a translation


def test_cross_section_rejects_bad_arguments():
    L = recipes.ex1_L1()
    with pytest.raises(ValueError, match="shape"):
        fr.cross_section(L, 1.0, WINDOW)
    W, W_hat, mu = recipes.example2()
    L3 = fr.subspace_conditions(W, W_hat, mu, 2)
    with pytest.raises(ValueError, match="omega"):
        fr.cross_section(L3, 0.5, WINDOW)
    with pytest.raises(ValueError, match="window"):
        fr.cross_section(L3, 1.0, ((1.0, 0.0), (0.0, 1.0)))
    with pytest.raises(ValueError, match="trial"):
        fr.paper_edge_search(L3, [((0,), 1)])


def test_reconstructed_geometry_is_unique():
    """Of the 3! labellings × 2³ normal signs of the three contacts, only the data file's reproduces Eqs. (27)–(29)."""
    from forceasm import ledger

    printed = {c.id: np.array(c.value).T for c in ledger.load_claims("schimmels1994") if c.id.startswith("Ex2-Ba")}
    printed = [printed[f"Ex2-Ba{i}"] for i in (1, 2, 3)]
    d = data.load(recipes.EX2)
    points, normals = np.array(d["contact_points"]), np.array(d["inward_normals"])
    matches = []
    for order in itertools.permutations(range(3)):
        for signs in itertools.product((-1.0, 1.0), repeat=3):
            p, n = points[list(order)], normals[list(order)] * np.array(signs)[:, None]
            W, W_hat = fixtures.wrench_matrix(p, n), fixtures.wrench_matrix(p, n @ ROT90.T)
            if fr.max_characteristic_friction(W, W_hat) <= 0.25:
                continue
            edges = fr.subspace_edges(W, W_hat, 0.25)
            if all(same_directions(e / np.linalg.norm(e, axis=1, keepdims=True),
                                   P / np.linalg.norm(P, axis=1, keepdims=True), tol=2e-3)
                   for e, P in zip(edges, printed)):
                matches.append((order, signs))
    assert matches == [((0, 1, 2), (1.0, 1.0, 1.0))]


@PROPERTY
@given(seed=st.integers(0, 10_000), fraction=st.floats(0.0, 0.95))
def test_exact_pd_design_dominates_the_dominance_lp(seed, fraction):
    """Gershgorin: λ_min ≥ the smallest dominance margin, so the exact design is never worse than the LP."""
    W, W_hat, mu = random_case(seed, fraction)
    basis = fr.accommodation_basis_friction(W, W_hat, mu)
    exact, lp = fr.max_min_eigenvalue_design(W, basis), fr.max_dominance_design(W, basis)
    assert exact.margin >= lp.margin - 1e-6
    assert exact.margin == pytest.approx(np.linalg.eigvalsh(fr.symmetric_part(exact.P))[0], abs=1e-12)
    if exact.margin > 1e-6:
        v0 = fixtures.nominal_velocity_basis(W) @ np.ones(3)
        assert fr.check_force_assembly_friction(W, W_hat, v0, exact.A, mu).ok


def test_library_basis_is_the_papers_example1_basis():
    """accommodation_basis_friction gives A1…A4 of §3.2.3 up to positive scale (its order: A2, A1, A4, A3)."""
    W, W_hat, mu = recipes.example1()
    ours = [A / np.abs(A).max() for A in fr.accommodation_basis_friction(W, W_hat, mu)]
    paper = [A / np.abs(A).max() for A in recipes.ex1_basis_matrices()]
    for A, k in zip(ours, (1, 0, 3, 2)):
        np.testing.assert_allclose(A, paper[k], atol=1e-12)


def test_finite_motion_friction_extends_the_1992_simulation():
    """At μ = 0 the frictional finite-motion model inserts where forceasm.quasistatic does; past the App. A limit some wedge."""
    from forceasm import quasistatic

    fixture = recipes.example2_planar_fixture()
    poses, _ = quasistatic.sample_cone_poses(fixture, 12, 0.03, seed=1)
    frictionless = quasistatic.simulate_insertion(fixture, poses, dt=1e-3, max_time=0.3)
    assert np.all(frictionless.success)
    assert set(fr.simulate_insertion_friction(fixture, 0.0, poses, dt=1e-3, max_time=0.3)) == {"assembled"}
    assert set(fr.simulate_insertion_friction(fixture, 0.3, poses, dt=1e-3, max_time=0.3)) == {"assembled"}
    wedged = fr.simulate_insertion_friction(fixture, 0.45, poses, dt=1e-3, max_time=0.3)
    assert "assembled" in wedged and set(wedged) - {"assembled"}


@PROPERTY
@given(seed=st.integers(0, 10_000), fraction=st.floats(0.0, 0.999))
def test_result1_every_subcone_has_edges_below_mu_star(seed, fraction):
    """§4 result 1: when Eq. (4) holds (μ < μ*), every sub-cone has a non-trivial edge."""
    W, W_hat, mu = random_case(seed, fraction)
    assert min(len(e) for e in fr.subspace_edges(W, W_hat, mu)) > 0


def test_above_mu_star_cones_can_persist_but_assembly_fails():
    """Result 1 is only 'if': above μ* the sub-cones (and a PD combination) may survive, yet the
    full-contact conditions of App. A fail — Eq. (4) itself is the limit, hence FrictionTooHighError."""
    W, W_hat = planar_fixture(3)
    mu = 1.05 * fr.max_characteristic_friction(W, W_hat)
    edges = fr.subspace_edges(W, W_hat, mu)
    assert min(len(e) for e in edges) > 0
    Bv = fixtures.nominal_velocity_basis(W)
    basis = [fr.lift_edge(Bv[:, i], b) for i, rays in enumerate(edges) for b in rays]
    design = fr.max_min_eigenvalue_design(W, basis)
    assert design.margin > 0.1
    check = fr.check_force_assembly_friction(W, W_hat, Bv @ np.ones(3), design.A, mu)
    assert not check.ok and check.worst_subset == (0, 1, 2)
    with pytest.raises(fr.FrictionTooHighError):
        fr.accommodation_basis_friction(W, W_hat, mu)
