"""Claim callables for Schimmels & Peshkin (1992): each computes one ledger value from the data.

Every function takes no argument and returns what the claim of the same name in
``claims.toml`` compares with the paper. The fixture is built from the chosen
geometry in ``data/schimmels1992/fixture.toml`` (claim ``VII-W`` checks that it
reproduces the printed W). The functions ``*_as_printed`` evaluate a formula in
the form the source prints it, for the errata.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from forceasm import data, fixtures
from forceasm.conventions import rotation_center

FIXTURE = "schimmels1992/fixture.toml"
FIG2 = "schimmels1992/fig2.toml"
FIG3 = "schimmels1992/fig3.toml"
COUNTER = "schimmels1992/counterexamples.toml"


# --------------------------------------------------------------------------- #
# the §VII fixture and design
# --------------------------------------------------------------------------- #


@lru_cache(maxsize=None)
def _W() -> np.ndarray:
    geometry = data.load(FIXTURE)
    return fixtures.wrench_matrix(geometry["fixel_points"], geometry["fixel_normals"])


def example_wrench_matrix() -> np.ndarray:
    """W of the §VII fixture, from the chosen contact points and normals (a copy)."""
    return _W().copy()


@lru_cache(maxsize=None)
def _design() -> tuple[np.ndarray, np.ndarray]:
    values = data.load(FIXTURE)
    return fixtures.design_admittance(_W(), nu=values["approach_rates"], alpha=values["accommodation_coefficients"])


def example_design() -> tuple[np.ndarray, np.ndarray]:
    """(v0, A) of §VII: ν = [1, 1, 1], α1 = α5 = α9 = 1 (copies)."""
    v0, A = _design()
    return v0.copy(), A.copy()


def wrench_matrix() -> np.ndarray:
    return _W()


def wrench_determinant() -> float:
    return float(np.linalg.det(_W()))


def wrench_rank() -> int:
    return fixtures.wrench_rank(_W())


def nominal_velocity_basis() -> np.ndarray:
    return fixtures.nominal_velocity_basis(_W())


def nominal_velocity() -> np.ndarray:
    return _design()[0]


def approach_rates() -> np.ndarray:
    """Wᵀv0: each fixel is approached at the same rate (equally contrary)."""
    return _W().T @ _design()[0]


def basis_rotation_centers() -> np.ndarray:
    """Rotation centres of b_v1, b_v2, b_v3 (rows), the vertices of Fig. 8."""
    return np.array([c for c, _ in fixtures.basis_rotation_centers(_W())])


def basis_rotation_senses() -> np.ndarray:
    """+1 CCW, −1 CW for b_v1, b_v2, b_v3."""
    return np.sign(fixtures.nominal_velocity_basis(_W())[2])


def detaching_ray_senses() -> np.ndarray:
    """+1 CCW, −1 CW for the extreme rays of D (Fig. 7): opposite to the basis vectors."""
    return np.sign(fixtures.detaching_cone_rays(_W())[2])


def point_P() -> np.ndarray:
    """Rotation centre of the equally contrary v0 (point P of Fig. 9)."""
    center, _ = rotation_center(_design()[0])
    return center


def point_P_sense() -> float:
    return float(np.sign(_design()[0][2]))


def strong_accessibility_margin() -> float:
    return fixtures.strong_accessibility(_W()).margin


def condition_matrix() -> np.ndarray:
    return fixtures.condition_matrix(_W())


def condition_matrix_determinant() -> float:
    return float(np.linalg.det(fixtures.condition_matrix(_W())))


def accommodation_basis_inverse_identity() -> float:
    """max |Gᵀ B_A + I|: the columns of B_A meet one condition of (47) each and the rest as equalities."""
    return float(np.abs(fixtures.condition_matrix(_W()) @ fixtures.accommodation_basis(_W()) + np.eye(9)).max())


def accommodation_basis_without_column_7() -> np.ndarray:
    return np.delete(fixtures.accommodation_basis(_W()), 6, axis=1)


def accommodation_basis_column_7() -> np.ndarray:
    return fixtures.accommodation_basis(_W())[:, 6]


def first_basis_matrix() -> np.ndarray:
    return fixtures.basis_matrices(_W())[0]


def accommodation_matrix() -> np.ndarray:
    return _design()[1]


def accommodation_eigenvalues() -> np.ndarray:
    return np.linalg.eigvalsh(_design()[1])


def design_matrix_of_example() -> np.ndarray:
    """WᵀAW (= α*, Eq. 57)."""
    return _W().T @ _design()[1] @ _W()


def condition_values_of_example() -> np.ndarray:
    """Gᵀ vec(A) of the chosen A (Eq. 47)."""
    return fixtures.condition_matrix(_W()) @ fixtures.string_out(_design()[1])


def damping_matrix() -> np.ndarray:
    """A⁻¹ (= W Wᵀ for α* = I): the damping a passive wrist would need."""
    return np.linalg.inv(_design()[1])


def sufficient_conditions_hold() -> bool:
    """(46)–(48) with the published non-strict (47)."""
    v0, A = _design()
    return fixtures.check_sufficient(_W(), v0, A).ok


def normal_form_point() -> np.ndarray:
    return fixtures.normal_form(_design()[1])[0]


def normal_form_matrix() -> np.ndarray:
    return fixtures.normal_form(_design()[1])[1]


def normal_form_eigenvalues() -> np.ndarray:
    return np.linalg.eigvalsh(fixtures.normal_form(_design()[1])[1])


def normal_form_as_weighted_centroid() -> np.ndarray:
    """ω²-weighted centroid of the basis rotation centres (a geometric reading of the normal-form point)."""
    Bv = fixtures.nominal_velocity_basis(_W())
    weights = Bv[2] ** 2
    return weights @ basis_rotation_centers() / weights.sum()


def all_contact_forces() -> np.ndarray:
    """φ of every fixel in every non-empty contact state, concatenated in subset order (Eq. 19)."""
    v0, A = _design()
    result = fixtures.check_force_assembly(_W(), v0, A)
    return np.concatenate([phi for C, phi in result.forces.items() if C])


def all_contrary_rates() -> np.ndarray:
    """w_jᵀv of every non-contacting fixel in every contact state but K, concatenated (Eq. 20)."""
    v0, A = _design()
    result = fixtures.check_force_assembly(_W(), v0, A)
    return np.concatenate([r for C, r in result.contrary.items() if len(C) < 3])


def example_worst_margin() -> float:
    v0, A = _design()
    return fixtures.check_force_assembly(_W(), v0, A).worst_margin


def isotropic_damper_margin() -> float:
    """Worst margin of (19)/(20) with A = I and the §VII v0: an isotropic damper fails."""
    return fixtures.check_force_assembly(_W(), _design()[0], np.eye(3)).worst_margin


# --------------------------------------------------------------------------- #
# Figs. 2 and 3
# --------------------------------------------------------------------------- #


def _caption_W(relpath: str, name: str) -> np.ndarray:
    return np.array(data.value(relpath, name), dtype=float).T


def fig2_rank() -> int:
    return fixtures.wrench_rank(_caption_W(FIG2, "fig2_wrenches"))


def fig2_determinant() -> float:
    return float(np.linalg.det(_caption_W(FIG2, "fig2_wrenches")))


def fig2_wrenches_from_geometry() -> np.ndarray:
    """Wrenches (rows) of the chosen Fig. 2 contacts; must equal the caption's."""
    points = data.value(FIG2, "fig2_points")
    return fixtures.planar_wrench(points, [[1, 0], [0, 1], [0, 1]])


def fig3_rank() -> int:
    return fixtures.wrench_rank(_caption_W(FIG3, "fig3_wrenches"))


def fig3_free_rotation_center() -> np.ndarray:
    center, _ = rotation_center(fixtures.free_twist(_caption_W(FIG3, "fig3_wrenches")))
    return center


# --------------------------------------------------------------------------- #
# errata: formulas as the source prints them
# --------------------------------------------------------------------------- #


def eq19_as_printed_in_preprint(W, v0, A, contacts) -> np.ndarray:
    """Preprint Eq. (19) as printed: ``φ_C = (W_CᵀAW_C)⁻¹ W_Cᵀ v0`` (no minus sign)."""
    Wc = np.asarray(W)[:, list(contacts)]
    return np.linalg.solve(Wc.T @ A @ Wc, Wc.T @ v0)


def eq20_as_printed(W, v0, A, contacts) -> np.ndarray:
    """Eq. (20) as printed in both versions: ``W_C̄ᵀv0 + W_C̄ᵀAW_C (W_CᵀAW_C)⁻¹ W_Cᵀv0``."""
    W = np.asarray(W)
    rest = [j for j in range(W.shape[1]) if j not in contacts]
    Wc, Wr = W[:, list(contacts)], W[:, rest]
    return Wr.T @ v0 + Wr.T @ A @ Wc @ np.linalg.solve(Wc.T @ A @ Wc, Wc.T @ v0)


def e2_design() -> tuple[np.ndarray, np.ndarray]:
    """(v0, A) of the ERR-eq20-sign counter-example: ν = [2, 1, 1] and a design matrix with a cross term."""
    nu = np.array(data.value(COUNTER, "e2_approach_rates"))
    alpha = fixtures.design_coefficients(data.value(COUNTER, "e2_design_matrix"))
    return fixtures.design_admittance(_W(), nu=nu, alpha=alpha)


def e1_forces_all_in_contact() -> np.ndarray:
    """φ_K of the §VII design by Eq. (19) with its minus sign (our implementation)."""
    v0, A = _design()
    return fixtures.contact_forces(_W(), v0, A, (0, 1, 2))


def e2_contrary_rates_fixel_1_only() -> np.ndarray:
    """Eq. (20) left side at C = {1} (fixels 2 and 3) for the ERR-eq20-sign counter-example, corrected sign."""
    v0, A = e2_design()
    return fixtures.check_force_assembly(_W(), v0, A).contrary[(0,)]


def e3_sufficient_conditions_hold() -> bool:
    """(46)–(48) with (47) in the published "≤" form, for the §VII design."""
    v0, A = _design()
    return fixtures.check_sufficient(_W(), v0, A, strict=False).ok


def eq27_holds_for_example() -> bool:
    """(27) in the corrected form −w₁ᵀAw₁ < 0 for the §VII design."""
    v0, A = _design()
    w1 = _W()[:, 0]
    return bool(-(w1 @ A @ w1) < 0)


def eq45_determinant() -> float:
    """det(WᵀAW), the left side of (45), for the §VII design."""
    return float(fixtures.leading_minors(_W(), _design()[1])[-1])


def eq45_as_printed(W, A) -> float:
    """(45) as printed: det(WᵀAW) with the (3,3) entry w₂ᵀAw₃ instead of w₃ᵀAw₃."""
    M = np.asarray(W).T @ A @ np.asarray(W)
    M[2, 2] = M[1, 2]
    return float(np.linalg.det(M))


# --------------------------------------------------------------------------- #
# EXTENSION: the quasi-static insertion simulation
# --------------------------------------------------------------------------- #


def simulated_final_forces() -> np.ndarray:
    """Static forces after a simulated insertion from the chosen example misalignment (forceasm.quasistatic)."""
    from forceasm import quasistatic

    sim = data.load("schimmels1992/simulation.toml")
    fixture = quasistatic.example_fixture()
    d = -fixtures.nominal_velocity_basis(fixture.wrench_matrix) @ np.array(sim["example_initial_gaps"])
    result = quasistatic.simulate_insertion(fixture, quasistatic.pose_from_twist(fixture, d),
                                            dt=sim["time_step"], max_time=sim["max_time"])
    if result.status[0] != "inserted":
        raise RuntimeError(f"the example insertion ended with status {result.status[0]!r}")
    return result.final_forces[0]


def fig2_singular_values() -> np.ndarray:
    """Singular values of the Fig. 2 W; the smallest measures how far it is from non-deterministic."""
    return fixtures.singular_values(_caption_W(FIG2, "fig2_wrenches"))


# --------------------------------------------------------------------------- #
# statements checked over many fixtures (coverage of Fig. 1, §VI, §VII.B and §VIII)
# --------------------------------------------------------------------------- #


def fig1_constraint_is_vy_plus_a_omega() -> bool:
    """Fig. 1: a fixel at x = a pushing along +y allows exactly the twists with v_y + aω ≥ 0 (wᵀt, Eq. 1)."""
    rng = np.random.default_rng(1)
    for a in rng.uniform(-3.0, 3.0, 20):
        w = fixtures.planar_wrench([a, 0.0], [0.0, 1.0])
        twists = rng.normal(size=(200, 3))           # (v_x, v_y, ω)
        if not np.allclose(twists @ w, twists[:, 1] + a * twists[:, 2], atol=1e-12):
            return False
    return True


def every_deterministic_fixture_assembles() -> bool:
    """§VI (and the abstract): every deterministic fixture is linearly force-assemblable — the §VI
    design passes the necessary and sufficient conditions (19)/(20) on 100 random planar and 20
    random spatial deterministic fixtures (the property test draws more)."""
    for dim, seeds in ((3, range(100)), (6, range(20))):
        for seed in seeds:
            W = fixtures.random_fixture(dim, seed=seed)
            v0, A = fixtures.design_admittance(W)
            if not (fixtures.is_deterministic(W) and fixtures.check_force_assembly(W, v0, A).ok):
                return False
    return True


def off_diagonal_alpha_forces() -> list[bool]:
    """§VII.B: [with a diagonal α* the contact forces stay the same as fixels are added,
    with α2 > 0 fixel 1 pushes harder with {1, 2} in contact than with {1} alone]."""
    W = _W()
    diagonal = fixtures.check_force_assembly(W, *fixtures.design_admittance(W))
    coupled = fixtures.check_force_assembly(W, *fixtures.design_admittance(W, alpha=[1, 0.5, 0, 0, 1, 0, 0, 0, 1.0]))
    same = all(np.allclose(phi, 1.0) for phi in diagonal.forces.values())
    grows = bool(coupled.ok and coupled.forces[(0, 1)][0] > coupled.forces[(0,)][0])
    return [bool(diagonal.ok and same), grows]


def typical_max_friction_exceeds_0_15() -> bool:
    """§VIII: 'a typical maximum coefficient of friction for a fixture is greater than 0.15' — the
    median μ* (1994 Eq. 4) of 200 random deterministic planar fixtures."""
    from papers.schimmels1994.recipes import random_mu_stars

    return bool(np.median(random_mu_stars()) > 0.15)


def fewest_fixels_for_form_closure() -> list[int]:
    """§I.A: [planar, spatial] least number of frictionless fixels that can hold a part in form closure
    (nothing detaches: not accessible). N fixels never can (every random N-fixel fixture, 200 seeds,
    is accessible); N + 1 can (a random deterministic fixture plus a fixel opposing their sum)."""
    out = []
    for dim in (3, 6):
        for seed in range(200):
            if not fixtures.is_accessible(fixtures.random_fixture(dim, seed=seed)):
                out.append(dim)
                break
        else:
            W = fixtures.random_fixture(dim, seed=0)
            w = -W.sum(axis=1)
            closed = np.column_stack([W, w / np.linalg.norm(w[: dim // 2])])
            out.append(dim + 1 if not fixtures.is_accessible(closed) else -1)
    return out
