"""Pham's six-DOF work table (Ch. 5): geometry, IK, FK, roots, motor steps, path synthesis, workspace."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import fractional_matrix_power

from forceasm import worktable as wt
from forceasm.conventions import axis_angle_to_matrix, matrix_to_rodrigues, rodrigues_to_matrix, rotvec_to_matrix
from forceasm.solvers import ConvergenceError
from papers.pham1979 import recipes_worktable as recipes


def random_reachable_poses(n, seed):
    """Poses drawn from a box around the middle of the workspace, kept if every jack is in range."""
    rng = np.random.default_rng(seed)
    m = 2 * n + 20  # about 70 % of the box is reachable
    T = np.column_stack([rng.uniform(-30, 30, m), rng.uniform(-30, 30, m), rng.uniform(285, 325, m)])
    R = rodrigues_to_matrix(rng.uniform(-0.05, 0.05, (m, 3)))
    ok = wt.reachable(R, T)
    assert ok.sum() >= n
    return R[ok][:n], T[ok][:n]


# --------------------------------------------------------------------------- geometry


def test_geometry_is_three_120_degree_copies():
    g = wt.dtabl()
    Rz = rotvec_to_matrix([0.0, 0.0, 2 * np.pi / 3])
    assert np.allclose(g.base_a @ Rz.T, np.roll(g.base_a, -1, 0), atol=1e-7)
    assert np.allclose(g.base_b @ Rz.T, np.roll(g.base_b, -1, 0), atol=1e-7)
    assert np.allclose(g.corners @ Rz.T, np.roll(g.corners, -1, 0), atol=1e-9)
    assert np.allclose(np.linalg.norm(g.base_b - g.base_a, axis=1), 310.0)
    sides = np.linalg.norm(g.corners - np.roll(g.corners, 1, 0), axis=1)
    assert np.allclose(sides, 264.0)
    assert np.allclose(g.corners.mean(0), 0.0, atol=1e-12)
    assert g.step_length == pytest.approx(0.0127, rel=1e-12)


def test_motor_reference_axes_are_the_pair_directions():
    g = wt.dtabl()
    ab = (g.base_b - g.base_a) / 310.0
    assert np.allclose(g.motor_reference_axes, np.repeat(ab, 2, axis=0), atol=1e-7)


def test_platform_corners_reject_an_impossible_triangle():
    with pytest.raises(ValueError, match="triangle"):
        wt.platform_corners([1.0, 1.0, 3.0])


# --------------------------------------------------------------------------- inverse kinematics


def test_ik_is_vectorised_over_stacks_and_broadcasts():
    R, T = random_reachable_poses(12, seed=1)
    one_by_one = np.array([wt.inverse_kinematics(Rk, Tk) for Rk, Tk in zip(R, T)])
    stacked = wt.inverse_kinematics(R.reshape(3, 4, 3, 3), T.reshape(3, 4, 3))
    assert stacked.shape == (3, 4, 6)
    assert np.allclose(stacked.reshape(12, 6), one_by_one, atol=1e-12)
    shared_R = wt.inverse_kinematics(np.eye(3), T)
    assert np.allclose(shared_R, np.array([wt.inverse_kinematics(np.eye(3), Tk) for Tk in T]), atol=1e-12)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.integers(0, 100_000))
def test_ik_construction_satisfies_the_linkage(seed):
    """A, B, C, D coplanar; |DC| = u; DE = v along n̂; ŵ ⟂ n̂ and ⟂ DC; link CD points up (Fig. 5.5)."""
    R, T = random_reachable_poses(1, seed)
    g = wt.dtabl()
    b = wt.leg_construction(R[0], T[0])
    n = b.normal
    assert np.allclose(np.linalg.norm(b.C - b.D, axis=1), 5.0, atol=1e-10)
    assert np.allclose(b.E - b.D, 15.0 * n, atol=1e-10)
    assert np.allclose(b.w @ n, 0.0, atol=1e-12)
    assert np.allclose(np.sum(b.w * (b.C - b.D), 1), 0.0, atol=1e-10)
    assert np.all(b.u[:, 2] > 0)
    for k in range(3):
        plane_normal = np.cross(g.base_b[k] - g.base_a[k], b.C[k] - g.base_a[k])
        assert abs(plane_normal @ (b.D[k] - g.base_a[k])) / np.linalg.norm(plane_normal) < 1e-9
        assert np.allclose(np.abs(b.pins[k] @ plane_normal / np.linalg.norm(plane_normal)), 1.0)


def test_ik_of_the_home_pose_gives_the_reference_legs():
    legs = wt.inverse_kinematics(np.eye(3), [0.0, 0.0, 276.845807])
    assert np.allclose(legs, 300.0, atol=1e-5)


def test_ik_names_the_offending_jack():
    with pytest.raises(wt.WorkspaceError, match="jack 1 would be") as info:
        wt.inverse_kinematics(np.eye(3), [0.0, 0.0, 270.0])
    assert info.value.jack == 1 and info.value.length < 300.0
    T = np.array([[0.0, 0.0, 300.0], [0.0, 0.0, 340.0]])
    with pytest.raises(wt.WorkspaceError, match="at pose 1") as info:
        wt.inverse_kinematics(np.eye(3), T)
    assert info.value.pose_index == (1,) and info.value.length > 350.0
    legs = wt.inverse_kinematics(np.eye(3), [0.0, 0.0, 270.0], check_range=False)
    assert legs.shape == (6,) and np.all(legs < 300)


def test_ik_rejects_a_non_rotation():
    with pytest.raises(ValueError, match="not a rotation"):
        wt.inverse_kinematics(np.diag([1.0, 1.0, 1.1]), [0.0, 0.0, 300.0])
    with pytest.raises(ValueError, match="not a rotation"):
        wt.inverse_kinematics(np.diag([1.0, 1.0, -1.0]), [0.0, 0.0, 300.0])
    with pytest.raises(ValueError, match="T"):
        wt.inverse_kinematics(np.eye(3), [0.0, 300.0])


def test_ik_handles_a_platform_normal_perpendicular_to_ab():
    # NULEG's branch AB·n̂ = 0: ŵ is then AB itself. A 90° roll about AB_1 (the x axis) is far
    # outside the workspace, but the construction must stay finite.
    g = wt.dtabl()
    ab = (g.base_b[0] - g.base_a[0]) / 310.0
    R = axis_angle_to_matrix(ab, np.pi / 2)
    assert (g.base_b[0] - g.base_a[0]) @ R[:, 2] == 0.0
    build = wt.leg_construction(R, [0.0, 0.0, 300.0])
    assert np.allclose(build.w[0], ab)
    assert np.all(np.isfinite(build.legs))


# --------------------------------------------------------------------------- forward kinematics


def test_fk_at_home_takes_five_brown_iterations():
    R, T, info = wt.forward_kinematics([300.0] * 6)
    assert np.allclose(T, [0.0, 0.0, 276.845807], atol=1e-6)
    assert np.allclose(R, np.eye(3), atol=1e-9)
    assert info.iterations == 5 and info.converged_by == "residual"
    assert info.printed_iterations == 2  # NLNEQ's "CONVERGED IN 2 ITERATIONS": two passes had small steps
    assert info.residual < 1e-5
    assert np.allclose(np.degrees(info.angles), [89.494682] * 3 + [90.0] * 3, atol=1e-6)


def test_fk_inverts_ik_on_thousands_of_poses():
    R, T = random_reachable_poses(1500, seed=2026)
    legs = wt.inverse_kinematics(R, T)
    worst_T = worst_R = 0.0
    iterations = set()
    for Rk, Tk, lk in zip(R, T, legs):
        R_fk, T_fk, info = wt.forward_kinematics(lk)
        worst_T = max(worst_T, np.abs(T_fk - Tk).max())
        worst_R = max(worst_R, np.abs(R_fk - Rk).max())
        iterations.add(info.iterations)
    assert worst_T <= 1e-9 and worst_R <= 1e-11
    assert iterations == {5, 6}


def test_fk_brown_and_scipy_agree():
    for legs in ([300.0] * 6, [310.0, 340.0, 325.0, 305.0, 330.0, 345.0], [350.0, 300.0] * 3):
        R_b, T_b, _ = wt.forward_kinematics(legs)
        R_s, T_s, info = wt.forward_kinematics(legs, method="scipy")
        assert np.allclose(T_b, T_s, atol=1e-9) and np.allclose(R_b, R_s, atol=1e-11)
        assert info.method == "scipy"


def test_fk_rejects_bad_input():
    with pytest.raises(wt.WorkspaceError, match="jack 3 would be 299.5"):
        wt.forward_kinematics([300.0, 300.0, 299.5, 300.0, 300.0, 300.0])
    with pytest.raises(wt.WorkspaceError, match="jack 6"):
        wt.forward_kinematics([300.0] * 5 + [350.5])
    with pytest.raises(ValueError, match="method"):
        wt.forward_kinematics([300.0] * 6, method="newton")
    with pytest.raises(ValueError, match="legs"):
        wt.forward_kinematics([300.0] * 5)


def test_fk_failures_are_convergence_errors():
    with pytest.raises(ConvergenceError) as info:  # every pair folded flat: Brown wanders off
        wt.forward_kinematics([300.0] * 6, x0=np.zeros(6))
    assert info.value.reason == "max_iterations" and info.value.iterations == 30
    assert info.value.residual > 1.0
    with pytest.raises(ConvergenceError, match="not the assembled table") as info:  # a mirror-image root
        wt.forward_kinematics([300.0] * 6, x0=np.full(6, np.pi))
    assert info.value.reason == "infeasible_root" and info.value.residual < 1e-5


def test_residuals_vanish_at_the_ik_configuration():
    R, T = random_reachable_poses(5, seed=3)
    for Rk, Tk in zip(R, T):
        legs = wt.inverse_kinematics(Rk, Tk)
        _, _, info = wt.forward_kinematics(legs)
        for normal in ("thesis", "exact"):
            assert np.abs(wt.fk_residuals(info.angles, legs, normal=normal)).max() < 1e-5
    with pytest.raises(ValueError, match="normal"):
        wt.fk_residuals(np.zeros(6), [300.0] * 6, normal="unit")


# --------------------------------------------------------------------------- Rodrigues output (CORD4)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.floats(1e-3, math.radians(89.0)), st.integers(0, 10_000))
def test_cord4_rodrigues_matches_the_accurate_parameters(delta, seed):
    axis = np.random.default_rng(seed).normal(size=3)
    axis /= np.linalg.norm(axis)
    R = axis_angle_to_matrix(axis, delta)
    assert np.allclose(wt.rodrigues_cord4(R), 2 * np.tan(delta / 2) * axis, atol=1e-6)
    assert np.allclose(matrix_to_rodrigues(R), 2 * np.tan(delta / 2) * axis, atol=1e-12)


def test_cord4_rodrigues_assumes_less_than_90_degrees():
    with pytest.raises(ValueError, match="below 90 degrees"):
        wt.rodrigues_cord4(axis_angle_to_matrix([0.0, 0.0, 1.0], math.radians(120.0)))
    small = axis_angle_to_matrix([1.0, 0.0, 0.0], 1e-4)  # every |R_ii − 1| < 1e-6: the listing's trivial branch
    assert np.allclose(wt.rodrigues_cord4(small), [small[2, 1], small[0, 2], small[1, 0]])


# --------------------------------------------------------------------------- roots


def test_every_census_root_solves_the_equations_and_one_is_the_fk_pose():
    census = wt.root_census([310.0, 340.0, 325.0, 305.0, 330.0, 345.0], starts=400, seed=1)
    assert census.n_feasible == 1
    assert np.abs(wt.fk_residuals(census.roots, census.legs, normal="exact")).max() < 1e-5
    _, T, info = wt.forward_kinematics(census.legs)
    feasible = census.roots[census.feasible][0]
    assert np.allclose(np.mod(info.angles, 2 * np.pi), feasible, atol=1e-7)
    assert census.platform_z[census.feasible][0] == pytest.approx(T[2], abs=1e-7)


@settings(max_examples=5, deadline=None, derandomize=True)
@given(st.lists(st.floats(300.0, 350.0), min_size=6, max_size=6))
def test_random_leg_sets_have_exactly_one_feasible_root(legs):
    """The thesis' 'only one of these roots is feasible for any ℓ_i' (§5.2.3), on random leg sets."""
    census = wt.root_census(legs, starts=1500, seed=3)
    assert census.n_feasible == 1
    assert len(census.roots) >= 60  # 64, 96 or 128 with enough starts; 1500 may miss a few
    _, T, _ = wt.forward_kinematics(legs)
    assert census.platform_z[census.feasible][0] == pytest.approx(T[2], abs=1e-6)


def test_deflation_from_the_program_guess_finds_distinct_roots_one_feasible():
    roots = wt.deflation_census([300.0] * 6)
    assert len(roots) >= 2
    assert np.allclose(roots[0].x, wt.forward_kinematics([300.0] * 6)[2].angles, atol=1e-6)
    angles = np.mod(np.array([r.x for r in roots]), 2 * np.pi)
    assert wt.is_feasible(angles, [300.0] * 6).sum() == 1
    gaps = [np.abs(np.angle(np.exp(1j * (a - b)))).max() for i, a in enumerate(angles) for b in angles[:i]]
    assert min(gaps) > 1e-6


# --------------------------------------------------------------------------- motor steps and speed numbers


def test_motor_steps_are_zero_at_home_and_count_turns_elsewhere():
    R, T, _ = wt.forward_kinematics([300.0] * 6)
    assert np.array_equal(wt.motor_steps(R, T).nstep, np.zeros(6, dtype=int))
    steps = wt.motor_steps(np.eye(3), [0.0, 0.0, 290.0])
    assert np.array_equal(steps.nstep, [893] * 6)
    assert np.array_equal(steps.turns, [4] * 6)
    assert np.allclose(steps.remainder, 11.336211 - 4 * 2.54, atol=1e-6)


def test_first_motor_angle_vanishes_in_this_geometry():
    """The pin axis is always ⟂ AB, so PIN × z ∥ AB = UORG and ANGL1 = 0."""
    R, T = random_reachable_poses(200, seed=4)
    assert np.abs(wt.motor_steps(R, T).angle_1).max() < 1e-6


def test_motor_steps_follow_the_leg_extension_to_within_a_turn():
    R, T = random_reachable_poses(200, seed=5)
    steps = wt.motor_steps(R, T)
    pure_screw = (wt.inverse_kinematics(R, T) - 300.0) / wt.dtabl().step_length
    assert np.all(np.abs(steps.nstep - pure_screw) < 200)
    assert np.all((steps.angle_2 <= 0) & (steps.angle_2 > -2 * np.pi))


def test_motor_steps_reject_a_jack_below_its_reference():
    with pytest.raises(wt.WorkspaceError, match="shorter than its reference"):
        wt.motor_steps(np.eye(3), [0.0, 0.0, 270.0])


def test_speed_numbers_follow_oper1():
    ok = wt.speed_numbers([302] * 6, [0] * 6, 1.0)
    assert ok.accepted and np.all(ok.nmega == -70)
    fast = wt.speed_numbers([303, 0, 0, 0, 0, 0], [0] * 6, 1.0)
    assert not fast.accepted and fast.too_fast.tolist() == [True] + [False] * 5
    slow = wt.speed_numbers([10] * 6, [10] * 6, 5.0)
    assert np.all(slow.rate == 1.0) and np.all(slow.nmega == -21150)
    assert not wt.speed_numbers([-1] + [0] * 5, [0] * 6, 1.0).accepted
    assert not wt.speed_numbers([3001] + [0] * 5, [2999] + [0] * 5, 1.0).accepted
    with pytest.raises(ValueError, match="time_s"):
        wt.speed_numbers([0] * 6, [0] * 6, 0.0)
    assert wt.step_rate_limit() == pytest.approx(42300 / 140)


def test_trajectory_input_limits_are_strict():
    T, rho = wt.trajectory_points([[0.0, 0.0, 290.0, 10.0, -20.0, 30.0]])
    assert np.allclose(T, [[0.0, 0.0, 290.0]]) and np.allclose(rho, [[0.01, -0.02, 0.03]])
    for bad, name in (([60.0, 0, 290, 0, 0, 0], "x"), ([0, 0, 320.0, 0, 0, 0], "z"),
                      ([0, 0, 290, 0, 0, -200.0], "1000ν")):
        with pytest.raises(ValueError, match=f"point 0: {name} ="):
            wt.trajectory_points([bad])
    with pytest.raises(ValueError, match="1 to 100 points"):
        wt.trajectory_points([[0.0, 0.0, 290.0, 0.0, 0.0, 0.0]] * 101)


def test_run_trajectory_counts_positions_from_the_start_pose():
    start = wt.inverse_kinematics(np.eye(3), [0.0, 0.0, 290.0])
    numbers = wt.run_trajectory(start, [[0.0, 0.0, 290.0, 0.0, 0.0, 0.0], [10.0, 0.0, 290.0, 0.0, 0.0, 0.0]], 10.0)
    assert np.array_equal(numbers.reference_steps, [893] * 6)
    assert np.array_equal(numbers.positions[0], [0] * 6)  # the start pose itself
    assert np.array_equal(numbers.positions[1], np.array([1294, 509, 702, 1095, 711, 1104]) - 893)
    assert np.array_equal(numbers.speeds[0], [-21150] * 6)  # no motion: the 1 step/s floor
    assert numbers.accepted.tolist() == [True, False]  # jacks 2, 3, 5 run below the start: negative positions
    with pytest.raises(ValueError, match="z = 250"):
        wt.run_trajectory(start, [[0.0, 0.0, 250.0, 0.0, 0.0, 0.0]], 1.0)


# --------------------------------------------------------------------------- path synthesis


@pytest.mark.parametrize("n", [1, 2, 10, 37])
def test_micro_movements_compose_to_the_macro_move(n):
    R_i, T_i = wt.pose_from_generalised([-30.0, -20.0, 285.0, 0.0, 0.05, 0.0])
    R_j, T_j = wt.pose_from_generalised([35.0, 25.0, 310.0, 0.12, -0.09, 0.15])
    r, t, poses_R, poses_T = wt.micro_movements(R_i, T_i, R_j, T_j, n)
    assert np.allclose(r, fractional_matrix_power(R_j @ R_i.T, 1.0 / n).real, atol=1e-12)
    R, T = R_i, T_i
    for k in range(n):
        R, T = r @ R, r @ T + t[k]
        assert np.allclose(R, poses_R[k + 1], atol=1e-12) and np.allclose(T, poses_T[k + 1], atol=1e-12)
    assert np.allclose(R, R_j, atol=1e-12) and np.allclose(T, T_j, atol=1e-10)
    steps = np.diff(poses_T, axis=0)
    assert np.allclose(steps, (T_j - T_i) / n, atol=1e-12)


def test_micro_movements_reject_bad_input():
    with pytest.raises(ValueError, match="n must be"):
        wt.micro_movements(np.eye(3), np.zeros(3), np.eye(3), np.ones(3), 0)
    with pytest.raises(ValueError, match="R_j"):
        wt.micro_movements(np.eye(3), np.zeros(3), 2 * np.eye(3), np.ones(3), 2)


# --------------------------------------------------------------------------- workspace


def test_pure_z_range_ends_at_the_leg_limits():
    z_lo, z_hi = wt.pure_z_range()
    assert np.allclose(wt.inverse_kinematics(np.eye(3), [0.0, 0.0, z_lo]), 300.0, atol=1e-8)
    assert np.allclose(wt.inverse_kinematics(np.eye(3), [0.0, 0.0, z_hi]), 350.0, atol=1e-8)


def test_step_register_limits_the_workspace_before_the_jacks_do():
    z_reg = wt.pure_z_step_register_limit()
    z_lo, z_hi = wt.pure_z_range()
    assert z_lo < z_reg < z_hi
    assert wt.motor_steps(np.eye(3), [0.0, 0.0, z_reg]).nstep.max() <= 3000
    assert wt.motor_steps(np.eye(3), [0.0, 0.0, z_reg + 1e-6]).nstep.max() > 3000
    T = np.array([[0.0, 0.0, z_reg - 1.0], [0.0, 0.0, z_reg + 1.0]])
    assert wt.reachable(np.eye(3), T).tolist() == [True, True]
    assert wt.reachable(np.eye(3), T, step_register=True).tolist() == [True, False]


def test_tilt_limits():
    lo, hi = wt.tilt_limit(300.0, [1.0, 0.0, 0.0])
    assert lo < 0 < hi
    for angle in (lo, hi):
        legs = wt.inverse_kinematics(rotvec_to_matrix([float(angle), 0.0, 0.0]), [0.0, 0.0, 300.0], check_range=False)
        assert abs(legs.max() - 350.0) < 1e-5 or abs(legs.min() - 300.0) < 1e-5
    lo_many, hi_many = wt.tilt_limit([250.0, 300.0], [1.0, 0.0, 0.0])
    assert np.isnan(lo_many[0]) and np.isnan(hi_many[0])
    assert lo_many[1] == pytest.approx(lo) and hi_many[1] == pytest.approx(hi)
    lo_y, hi_y = wt.tilt_limit(300.0, [0.0, 1.0, 0.0])
    assert lo_y == pytest.approx(-hi_y, abs=1e-7)  # the table is its own mirror image in x = 0
    with pytest.raises(ValueError, match="axis"):
        wt.tilt_limit(300.0, [0.0, 0.0, 0.0])


def test_connectivity():
    assert wt.connectivity(6, 6) == 6 and wt.connectivity(7, 3) == 3
    with pytest.raises(ValueError, match="structure"):
        wt.connectivity(-1, 6)
    with pytest.raises(ValueError, match="space_freedoms"):
        wt.connectivity(2, 4)


# --------------------------------------------------------------------------- errata


def test_on_edge_root_passes_cord4_but_is_no_allowable_location():
    """A second, on-edge configuration passes every condition CORD4 imposes, but not the program's workspace (§5.2.3)."""
    legs = np.array([300.0] * 5 + [350.0])
    census = wt.root_census(legs, max_rotation_deg=90.0)
    roots = census.roots[census.feasible]
    assert len(roots) == 2
    R_all, T_all = wt.platform_pose(roots, legs)
    heights = []
    for x, R, T in zip(roots, R_all, T_all):
        assert np.abs(wt.fk_residuals(x, legs)).max() < 1e-7
        assert np.all(np.sin(x[:3]) > 0) and np.all(np.sin(x[:3]) * np.sin(x[3:]) > 0) and R[2, 2] > 0
        assert np.allclose(wt.inverse_kinematics(wt._orthonormal_frame(R), T), legs, atol=1e-7)  # a real configuration
        heights.append(T[2])
    assert sorted(np.round(heights, 1)) == [193.3, 283.9]
    assert wt.is_feasible(roots, legs, max_rotation_deg=45.0).tolist().count(True) == 1
    allowable = wt.in_program_workspace(R_all, T_all)
    assert allowable.tolist() == [T[2] > 200 for T in T_all]  # only the assembled table (z = 283.9 mm)
    _, T_fk, _ = wt.forward_kinematics(legs)  # Brown from π/2 finds the assembled one
    assert T_fk[2] == pytest.approx(283.883146, abs=1e-5)
    with pytest.raises(ValueError, match="max_rotation_deg"):
        wt.is_feasible(roots, legs, max_rotation_deg=120.0)


def test_erratum_tr_coefficient():
    """TR as printed ('1.+25*') is not a rotation; with .25 it is, and it equals the Ch. 3 / axis–angle form."""
    rng = np.random.default_rng(11)
    for rho in rng.uniform(-0.3, 0.3, (50, 3)):
        printed = recipes.tr_coefficient(25.0, rho)
        corrected = recipes.tr_coefficient(0.25, rho)
        assert np.abs(printed.T @ printed - np.eye(3)).max() > 1e-3
        assert np.abs(corrected.T @ corrected - np.eye(3)).max() < 1e-14
        delta = 2 * np.arctan(np.linalg.norm(rho) / 2)
        assert np.allclose(corrected, axis_angle_to_matrix(rho, delta), atol=1e-14)
        assert np.allclose(corrected, rodrigues_to_matrix(rho), atol=1e-14)


def test_erratum_pin_axis_takes_no_translation():
    """Eq. 5.14 with Ŵ translated by (P_k, Q_k, 0), as printed, fails at the true configuration; rotation only holds."""
    g = wt.dtabl()
    R, T = wt.pose_from_generalised([5.0, -5.0, 295.0, 0.02, -0.03, 0.05])
    build = wt.leg_construction(R, T)
    angles = wt.forward_kinematics(build.legs)[2].angles
    phi, psi = angles[:3], angles[3:]
    local = np.column_stack([np.sin(psi), np.cos(phi) * np.cos(psi), np.sin(phi) * np.cos(psi)])
    c, s = np.cos(g.pair_direction), np.sin(g.pair_direction)
    rotated = np.column_stack([c * local[:, 0] - s * local[:, 1], s * local[:, 0] + c * local[:, 1], local[:, 2]])
    as_printed = rotated + g.base_a
    assert np.abs(rotated @ build.normal).max() < 1e-6          # Eq. 5.14 holds
    assert np.abs(as_printed @ build.normal).max() > 1.0        # the homogeneous 1 breaks it
    assert np.allclose(np.linalg.norm(rotated, axis=1), 1.0)     # a unit direction
    assert np.allclose(np.abs(np.sum(rotated * build.w, 1)), 1.0, atol=1e-6)  # and it is the IK's pin-D axis
    assert recipes.pin_axis_homogeneous_coordinate() == pytest.approx(0.0, abs=1e-9)
