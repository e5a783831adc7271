"""Claim callables for Pham (1979) Ch. 5, the six-DOF work table (``claims_worktable.toml``).

Each function takes no argument and returns the value its claim compares with the
thesis (kind ``printed``) or with the reference values derived from the thesis' own
data (kind ``derived``). Poses are given as the program's generalised coordinates
``(x, y, z [mm], λ, μ, ν)`` and turned into ``(R, T)`` by routine TR
(:func:`forceasm.worktable.pose_from_generalised`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy import optimize

from forceasm import data, worktable
from forceasm.bilateral import kutzbach
from forceasm.conventions import rodrigues_to_matrix

TABLE = worktable.DATA_FILE


def _pose(x, y, z, lam=0.0, mu=0.0, nu=0.0):
    return worktable.pose_from_generalised([x, y, z, lam, mu, nu])


# --------------------------------------------------------------------------- #
# mobility and connectivity (§5.2.1)
# --------------------------------------------------------------------------- #

#: The kinematic model of Fig. 5.2, itemised (the text gives only the totals):
#: (name, number of links) and (name, count, freedoms of each joint).
TABLE_LINKS = (("base", 1), ("screw (lower jack)", 6), ("nut (upper jack)", 6), ("link CD", 3),
               ("link DE", 3), ("platform", 1))
TABLE_JOINTS = (("base universal joint + motor rotation", 6, 3), ("screw pair", 6, 1),
                ("pin C (ternary: two revolutes per pair)", 6, 1), ("pin D", 3, 1), ("bearing at E", 3, 1))
MOTOR_JOINTS = 6  # locking a motor removes one freedom of its base joint


def _count(links, joints, locked: int = 0):
    n = sum(c for _, c in links)
    j = sum(c for _, c, _ in joints)
    sum_f = sum(c * f for _, c, f in joints) - locked
    return n, j, sum_f


def table_mobility_active() -> list[int]:
    """``[n, j, Σf, F]`` of the table with its motors free (Fig. 5.2, Eq. 5.1)."""
    n, j, sum_f = _count(TABLE_LINKS, TABLE_JOINTS)
    return [n, j, sum_f, kutzbach(n, j, sum_f)]


def table_mobility_locked() -> list[int]:
    """``[Σf, F]`` with the six motors locked: the table becomes a structure."""
    n, j, sum_f = _count(TABLE_LINKS, TABLE_JOINTS, locked=MOTOR_JOINTS)
    return [sum_f, kutzbach(n, j, sum_f)]


def connectivity_examples() -> list[int]:
    """``C`` for the planar linkages of Fig. 5.4 (a)–(c), F = 1, 3, 7 in a space of S = 3."""
    return [worktable.connectivity(f, 3) for f in (1, 3, 7)]


def platform_base_connectivity() -> list[int]:
    """``[C_PB by Eq. 5.3, C_PB by Voinea–Atanasiu]``: min(F, S), and F minus F with the platform welded to the base."""
    n, j, sum_f = _count(TABLE_LINKS, TABLE_JOINTS)
    free = kutzbach(n, j, sum_f)
    welded = kutzbach(n - 1, j, sum_f)  # platform merged with the base: one link fewer
    return [worktable.connectivity(free, 6), free - welded]


# --------------------------------------------------------------------------- #
# hardware numbers (§5.1, Appendix A)
# --------------------------------------------------------------------------- #


def step_length_inch() -> float:
    """Jack travel per motor step in inches: 2.54 mm pitch / 200 steps / 25.4 mm."""
    return worktable.dtabl().step_length / 25.4


def step_length_mm() -> float:
    """Jack travel per motor step, mm (printed rounded to '.01 mm')."""
    return worktable.dtabl().step_length


def deflection_under_100_newton() -> float:
    """Platform deflection (mm) under 100 N at 'the order of 10 kN/mm'."""
    return worktable.stiffness_deflection(100.0)


def _boundary(accepts, inside: float, outside: float) -> float:
    """The edge between an accepted and a rejected value, by bisection to 1e-9."""
    for _ in range(80):
        mid = 0.5 * (inside + outside)
        inside, outside = (mid, outside) if accepts(mid) else (inside, mid)
    return 0.5 * (inside + outside)


def _accepts_legs(length: float) -> bool:
    try:
        worktable.check_legs([length] + [325.0] * 5)
        return True
    except worktable.WorkspaceError:
        return False


def accepted_leg_range() -> list[float]:
    """The leg lengths CORD4's check accepts, found by probing the code (not read from the data)."""
    return [_boundary(_accepts_legs, 325.0, 0.0), _boundary(_accepts_legs, 325.0, 1000.0)]


def step_rate_limit_probed() -> float:
    """The fastest step rate OPER1 accepts, found by probing :func:`speed_numbers` (steps/s)."""
    def accepts(rate):
        return not worktable.speed_numbers([rate] * 6, [0.0] * 6, 1.0).too_fast.any()

    return _boundary(accepts, 1.0, 3000.0)


def position_number_range_probed() -> list[float]:
    """The position numbers OPER1 accepts, found by probing :func:`speed_numbers`."""
    def accepts(n):
        return not worktable.speed_numbers([n] * 6, [n] * 6, 1.0).out_of_range.any()

    return [_boundary(accepts, 1000.0, -1000.0), _boundary(accepts, 1000.0, 10000.0)]


def trajectory_box_probed() -> list[list[float]]:
    """INTRA's open input intervals ``[lower, upper]`` for x, y, z, 1000λ, 1000μ, 1000ν, found by probing."""
    centre = np.array([0.0, 0.0, 290.0, 0.0, 0.0, 0.0])
    out = []
    for j in range(6):
        def accepts(v, j=j):
            p = centre.copy()
            p[j] = v
            try:
                worktable.trajectory_points([p])
                return True
            except ValueError:
                return False

        out.append([_boundary(accepts, centre[j], centre[j] - 1000.0), _boundary(accepts, centre[j], centre[j] + 1000.0)])
    return out


def trajectory_max_points_probed() -> int:
    """The largest trajectory INTRA accepts (points)."""
    point = [0.0, 0.0, 290.0, 0.0, 0.0, 0.0]
    n = 1
    while True:
        try:
            worktable.trajectory_points([point] * (n + 1))
        except ValueError:
            return n
        n += 1


# --------------------------------------------------------------------------- #
# geometry (DTABL) — D01, D02
# --------------------------------------------------------------------------- #


def platform_corners() -> list:
    """D01: platform corners e_1..e_3 (mm, platform frame) from DTABL's formulas."""
    return worktable.dtabl().corners.tolist()


def base_points_b() -> list:
    """D02: base joints B_1..B_3 (mm) from A_i, |AB| and γ_i."""
    return worktable.dtabl().base_b.tolist()


def base_radii() -> list[float]:
    """D02: |A_1|, |A_2|, |A_3|, |B_1|, |B_2|, |B_3| (mm) — all equal."""
    g = worktable.dtabl()
    return np.linalg.norm(np.vstack([g.base_a, g.base_b]), axis=1).tolist()


def base_symmetry_error() -> float:
    """D02: max |R_z(120°) A_i − A_(i+1)| (mm): the pairs are 120° copies to the data's 10 digits."""
    g = worktable.dtabl()
    Rz = rodrigues_to_matrix([0.0, 0.0, 2 * np.tan(np.radians(60.0))])
    return float(np.abs(g.base_a @ Rz.T - np.roll(g.base_a, -1, axis=0)).max())


# --------------------------------------------------------------------------- #
# forward kinematics — D03, D11, D12, root census
# --------------------------------------------------------------------------- #


@lru_cache(maxsize=None)
def _fk(legs: tuple[float, ...]):
    return worktable.forward_kinematics(np.array(legs))


def home_pose() -> list[float]:
    """D03: ``(x, y, z, λ, μ, ν)`` from FK with all legs at 300 mm (Brown port)."""
    _, T, info = _fk((300.0,) * 6)
    return np.concatenate([T, info.rodrigues]).tolist()


def home_angles_deg() -> list[float]:
    """D03: ``(Φ1, Φ2, Φ3, Ψ1, Ψ2, Ψ3)`` in degrees at home."""
    return np.degrees(_fk((300.0,) * 6)[2].angles).tolist()


def home_iterations() -> int:
    """D03: Brown (NLNEQ port) iterations from CORD4's guess π/2 at home."""
    return _fk((300.0,) * 6)[2].iterations


def mixed_legs_pose() -> list[float]:
    """D11: ``(x, y, z, 1000λ, 1000μ, 1000ν)`` for legs (310, 340, 325, 305, 330, 345)."""
    _, T, info = _fk((310.0, 340.0, 325.0, 305.0, 330.0, 345.0))
    return np.concatenate([T, 1000 * info.rodrigues]).tolist()


def mixed_legs_angles_deg() -> list[float]:
    """D11: ``(Φ, Ψ)`` in degrees for legs (310, 340, 325, 305, 330, 345)."""
    return np.degrees(_fk((310.0, 340.0, 325.0, 305.0, 330.0, 345.0))[2].angles).tolist()


def mixed_legs_iterations() -> int:
    """D11: Brown iterations for legs (310, 340, 325, 305, 330, 345)."""
    return _fk((310.0, 340.0, 325.0, 305.0, 330.0, 345.0))[2].iterations


def mixed_legs_steps() -> list[int]:
    """D11: NSTEP at the FK pose of legs (310, 340, 325, 305, 330, 345): three exceed 3000."""
    R, T, _ = _fk((310.0, 340.0, 325.0, 305.0, 330.0, 345.0))
    return worktable.motor_steps(R, T).nstep.tolist()


def middle_legs_pose() -> list[float]:
    """D12: ``(x, y, z)`` and Φ1 (deg) for all legs at 325 mm."""
    _, T, info = _fk((325.0,) * 6)
    return T.tolist() + [float(np.degrees(info.angles[0]))]


def brown_agrees_with_scipy() -> float:
    """Max |T_brown − T_scipy| (mm) over the census leg sets: the port and the baseline find the same root."""
    worst = 0.0
    for legs in data.value(TABLE, "census_leg_sets"):
        _, T_b, _ = worktable.forward_kinematics(legs, "brown")
        _, T_s, _ = worktable.forward_kinematics(legs, "scipy")
        worst = max(worst, float(np.abs(T_b - T_s).max()))
    return worst


@lru_cache(maxsize=None)
def censuses() -> tuple:
    """Root census of every chosen leg set (cached: the claims and the figure share it)."""
    return tuple(worktable.root_census(legs) for legs in data.value(TABLE, "census_leg_sets"))


def feasible_root_counts() -> list[int]:
    """Feasible FK roots per census leg set ("only one of these roots is feasible", §5.2.3)."""
    return [c.n_feasible for c in censuses()]


def allowable_root_counts() -> list[int]:
    """FK roots per census leg set that pass CORD4's conditions and lie in the program's workspace.

    CORD4's conditions: jacks above the base, link CD up, platform normal up, δ < 90°;
    the workspace is INTRA's box (:func:`forceasm.worktable.in_program_workspace`), the
    thesis' "physically allowable platform locations" (§5.2.3). A leg set whose
    assembled pose lies outside the box (350×6, the alternating sets) has none.
    """
    counts = []
    for c in censuses():
        upright = worktable.is_feasible(c.roots, c.legs, max_rotation_deg=90.0)
        R, T = worktable.platform_pose(c.roots[upright], c.legs)
        counts.append(int(np.count_nonzero(worktable.in_program_workspace(R, T))))
    return counts


def most_allowable_roots() -> int:
    """The largest number of allowable FK roots of any census leg set ("only one of these roots is feasible")."""
    return max(allowable_root_counts())


def deflation_root_counts() -> list[int]:
    """Roots Brown + Brown–Gearhart deflation reaches from CORD4's guess π/2, per census leg set."""
    return [len(worktable.deflation_census(legs)) for legs in data.value(TABLE, "census_leg_sets")]


def deflation_reaches_up_to_nine() -> bool:
    """§5.2.3 'up to nine roots' by deflation: on every census leg set deflation stops at nine roots or
    fewer, well short of the real roots the multistart census finds (64 or 128)."""
    return all(0 < d <= 9 < len(c.roots) for d, c in zip(deflation_root_counts(), censuses()))


def real_root_counts() -> list[int]:
    """Distinct real roots (mod 2π) of Eqs. 5.13–5.14 per census leg set."""
    return [len(c.roots) for c in censuses()]


def second_feasible_root_count() -> int:
    """Roots of the legs (300, 300, 300, 300, 300, 350) passing the four conditions with CORD4's δ < 90°."""
    census = next(c for c in censuses() if np.array_equal(c.legs, [300.0] * 5 + [350.0]))
    return int(worktable.is_feasible(census.roots, census.legs, max_rotation_deg=90.0).sum())


def half_turn_roots_350() -> list[float]:
    """Platform z (mm, sorted) of the roots of the 350×6 set that pass every filter but δ < 90°."""
    census = next(c for c in censuses() if np.all(c.legs == 350.0))
    x = census.roots
    upright = (np.all(np.sin(x[:, :3]) > 0, 1) & np.all(np.sin(x[:, :3]) * np.sin(x[:, 3:]) > 0, 1)
               & (census.normal_z > 0) & ~census.feasible)
    return sorted(census.platform_z[upright].round(6).tolist())


@lru_cache(maxsize=None)
def _round_trip_errors(n_poses: int = 300, seed: int = 7) -> np.ndarray:
    rng = np.random.default_rng(seed)
    T = np.column_stack([rng.uniform(-30, 30, 3 * n_poses), rng.uniform(-30, 30, 3 * n_poses),
                         rng.uniform(285, 325, 3 * n_poses)])
    R = rodrigues_to_matrix(rng.uniform(-0.05, 0.05, (3 * n_poses, 3)))
    ok = worktable.reachable(R, T)
    R, T = R[ok][:n_poses], T[ok][:n_poses]
    errors = []
    for Rk, Tk, legs in zip(R, T, worktable.inverse_kinematics(R, T)):
        R_fk, T_fk, _ = worktable.forward_kinematics(legs)
        errors.append([np.abs(T_fk - Tk).max(), np.abs(R_fk - Rk).max()])
    return np.array(errors)


def round_trip_error() -> list[float]:
    """Max |ΔT| (mm) and max |ΔR| over FK∘IK on 300 random reachable poses (Brown port, no polishing)."""
    return _round_trip_errors().max(axis=0).tolist()


# --------------------------------------------------------------------------- #
# inverse kinematics and motor steps — D04–D10
# --------------------------------------------------------------------------- #


def home_legs_and_steps() -> list:
    """D04: legs and NSTEP at the FK home pose (all legs 300 mm, NSTEP 0)."""
    R, T, _ = _fk((300.0,) * 6)
    return [worktable.inverse_kinematics(R, T).tolist(), worktable.motor_steps(R, T).nstep.tolist()]


def legs_at(x, y, z, lam=0.0, mu=0.0, nu=0.0) -> list[float]:
    return worktable.inverse_kinematics(*_pose(x, y, z, lam, mu, nu)).tolist()


def steps_at(x, y, z, lam=0.0, mu=0.0, nu=0.0) -> list[int]:
    return worktable.motor_steps(*_pose(x, y, z, lam, mu, nu)).nstep.tolist()


def legs_d05() -> list[float]:
    """D05: legs at R = I, T = (0, 0, 290)."""
    return legs_at(0, 0, 290)


def steps_d05() -> list[int]:
    """D05: NSTEP at R = I, T = (0, 0, 290)."""
    return steps_at(0, 0, 290)


def hooke_effect_d05() -> list[float]:
    """D05: ANGL2 of an odd and an even jack (deg) against the pure-screw angle −360°·RMAIN/PITCH."""
    R, T = _pose(0, 0, 290)
    steps = worktable.motor_steps(R, T)
    screw = -360.0 * steps.remainder[0] / worktable.dtabl().pitch
    return [float(np.degrees(steps.angle_2[0])), float(np.degrees(steps.angle_2[1])), float(screw)]


def legs_d06() -> list[float]:
    """D06: legs at R = I, T = (10, 0, 290)."""
    return legs_at(10, 0, 290)


def steps_d06() -> list[int]:
    """D06: NSTEP at R = I, T = (10, 0, 290)."""
    return steps_at(10, 0, 290)


def legs_d07() -> list[float]:
    """D07: legs at R = I, T = (0, 10, 290)."""
    return legs_at(0, 10, 290)


def legs_d08() -> list[float]:
    """D08: legs at ρ = (0.1, 0, 0), T = (0, 0, 300)."""
    return legs_at(0, 0, 300, 0.1)


def legs_d09() -> list[float]:
    """D09: legs at ρ = (0, 0, 0.1), T = (0, 0, 300)."""
    return legs_at(0, 0, 300, 0.0, 0.0, 0.1)


def legs_d10() -> list[float]:
    """D10: legs at ρ = (0.02, −0.03, 0.05), T = (5, −5, 295)."""
    return legs_at(5, -5, 295, 0.02, -0.03, 0.05)


def steps_d10() -> list[int]:
    """D10: NSTEP at ρ = (0.02, −0.03, 0.05), T = (5, −5, 295)."""
    return steps_at(5, -5, 295, 0.02, -0.03, 0.05)


def fk_recovers_d10() -> list[float]:
    """D10: FK of the D10 legs, ``(x, y, z, λ, μ, ν)`` — the commanded pose back."""
    _, T, info = worktable.forward_kinematics(legs_d10())
    return np.concatenate([T, info.rodrigues]).tolist()


# --------------------------------------------------------------------------- #
# workspace and speed — D13, D15
# --------------------------------------------------------------------------- #


def pure_z_range() -> list[float]:
    """D13: z range (mm) of the platform centroid with R = I, x = y = 0."""
    return worktable.pure_z_range().tolist()


def register_limited_leg() -> float:
    """Leg length (mm) at the highest pure-z centroid height whose NSTEP all stay ≤ 3000."""
    z = worktable.pure_z_step_register_limit()
    return float(worktable.inverse_kinematics(np.eye(3), [0.0, 0.0, z]).max())


def speed_and_travel() -> list[float]:
    """D15: step-rate limit (steps/s), the jack speed it gives (mm/s) and the travel of 3000 steps (mm)."""
    g = worktable.dtabl()
    rate = step_rate_limit_probed()
    return [rate, rate * g.step_length, data.value(TABLE, "position_number_range")[1] * g.step_length]


def oper1_first_move() -> list[list[int]]:
    """OPER1 from the home legs to (0, 0, 290) mm, level, in 5 s: [position numbers, speed numbers]."""
    numbers = worktable.run_trajectory([300.0] * 6, [[0.0, 0.0, 290.0, 0.0, 0.0, 0.0]], 5.0)
    return [numbers.positions[0].tolist(), numbers.speeds[0].tolist()]


def oper1_accepts() -> list[bool]:
    """OPER1's ERROR 5 check along home → (0, 0, 290) → the D11 pose, 5 s per move."""
    d11 = mixed_legs_pose()
    numbers = worktable.run_trajectory([300.0] * 6, [[0.0, 0.0, 290.0, 0.0, 0.0, 0.0], d11], 5.0)
    return numbers.accepted.tolist()


# --------------------------------------------------------------------------- #
# path synthesis (§5.3)
# --------------------------------------------------------------------------- #


def chosen_pose(name: str):
    """``(R, T)`` of a pose of the data file, given as the operator types it: ``(x, y, z [mm], 1000λ, 1000μ, 1000ν)``."""
    coordinates = np.array(data.value(TABLE, name), dtype=float) * [1, 1, 1, 1e-3, 1e-3, 1e-3]
    return worktable.pose_from_generalised(coordinates)


def path_example(n: int):
    """The chosen macro-move of Fig. 5.8 and its ``n`` micro-movements: ``((R_i, T_i, R_j, T_j), micro_movements)``."""
    (R_i, T_i), (R_j, T_j) = chosen_pose("path_start_pose"), chosen_pose("path_end_pose")
    return (R_i, T_i, R_j, T_j), worktable.micro_movements(R_i, T_i, R_j, T_j, n)


def path_synthesis_errors() -> list[float]:
    """For N = 2, 10: max error of ∏[r t] against the macro move, and max distance of the origin from the segment (mm)."""
    out = []
    for n in (2, 10):
        (R_i, T_i, R_j, T_j), (r, t, _, a) = path_example(n)
        product = np.eye(4)
        for tk in t:
            step = np.eye(4)
            step[:3, :3], step[:3, 3] = r, tk
            product = step @ product
        macro = np.eye(4)
        macro[:3, :3] = R_j @ R_i.T
        macro[:3, 3] = T_j - macro[:3, :3] @ T_i
        direction = (T_j - T_i) / np.linalg.norm(T_j - T_i)
        off_line = a - T_i - np.outer((a - T_i) @ direction, direction)
        out += [float(np.abs(product - macro).max()), float(np.abs(off_line).max())]
    return out


# --------------------------------------------------------------------------- #
# errata
# --------------------------------------------------------------------------- #


def tr_coefficient(coefficient: float, rho) -> np.ndarray:
    """Routine TR's matrix with the coefficient of ``(λ² ± μ² ± ν²)`` set to ``coefficient`` (listing 0407–0417).

    The listing prints ``1.+25*(…)``; the Ch. 3 formula and orthogonality need 0.25.
    """
    lam, mu, nu = rho
    delta = 1.0 + coefficient * (lam**2 + mu**2 + nu**2)
    return np.array([
        [1.0 + coefficient * (lam**2 - mu**2 - nu**2), -nu + 0.5 * lam * mu, mu + 0.5 * lam * nu],
        [nu + 0.5 * mu * lam, 1.0 + coefficient * (-lam**2 + mu**2 - nu**2), -lam + 0.5 * mu * nu],
        [-mu + 0.5 * nu * lam, lam + 0.5 * nu * mu, 1.0 + coefficient * (-lam**2 - mu**2 + nu**2)],
    ]) / delta


def tr_orthogonal_coefficient() -> float:
    """The coefficient that makes TR's matrix orthogonal, solved from ``RᵀR = I`` at a test ρ (0.3, −0.2, 0.5)."""
    rho = (0.3, -0.2, 0.5)

    def defect(c):
        R = tr_coefficient(c, rho)
        return float(R[:, 0] @ R[:, 0] - 1.0)

    return optimize.brentq(defect, 0.01, 10.0, xtol=1e-14)


def pin_axis_homogeneous_coordinate() -> float:
    """The homogeneous coordinate ``w`` in ``[Ŵ_k; w]`` that makes FUNCT's pin-D axes match the IK construction.

    At the D10 pose the IK gives the true pin-D axes ŵ_k and FK the angles Φ_k, Ψ_k;
    ``R(γ_k) Ŵ*_k + w A_k = ŵ_k`` is solved for ``w`` by least squares over the three
    pairs. The printed transformation of Ŵ_1 (§5.2.3) carries a 1 (a point); a
    direction needs 0.
    """
    g = worktable.dtabl()
    R, T = _pose(5, -5, 295, 0.02, -0.03, 0.05)
    build = worktable.leg_construction(R, T)
    angles = worktable.forward_kinematics(build.legs)[2].angles
    phi, psi = angles[:3], angles[3:]
    local = np.column_stack([np.sin(psi), np.cos(phi) * np.cos(psi), np.sin(phi) * np.cos(psi)])
    c, s = np.cos(g.pair_direction), np.sin(g.pair_direction)
    rotated = np.column_stack([c * local[:, 0] - s * local[:, 1], s * local[:, 0] + c * local[:, 1], local[:, 2]])
    # the IK's ŵ is fixed up to sign (λ = ±1/|…|): align with the FUNCT axes before solving
    target = build.w * np.sign(np.sum(build.w * rotated, axis=1))[:, None]
    residual = (target - rotated).ravel()
    A = g.base_a.ravel()
    return float(A @ residual / (A @ A))
