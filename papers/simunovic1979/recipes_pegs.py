"""Claim recipes for Simunovic (1979) App. B and Ch. III (peg-in-hole statics).

Each recipe recomputes a printed statement with :mod:`forceasm.pegs`; where the
statement is a boundary of the sliding diagram it is *located with the LP statics
solver* (:func:`forceasm.pegs.contact_forces_lp`) by bisection, never taken from the
closed form it is compared with. Parameters come from ``data/simunovic1979/pegs.toml``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.optimize import minimize

from forceasm import data, pegs
from forceasm.conventions import rotvec_to_matrix, twist_adjoint, wrench_adjoint

DATA = "simunovic1979/pegs.toml"
#: Bisection to 2⁻⁴⁰ of the bracket: well below the LP's own feasibility tolerance.
BISECTION_STEPS = 40


def _p(name):
    return data.value(DATA, name)


def bisect(predicate, lo: float, hi: float, steps: int = BISECTION_STEPS) -> float:
    """Boundary of a predicate that is ``False`` at ``lo`` and ``True`` at ``hi``."""
    if predicate(lo) or not predicate(hi):
        raise ValueError(f"bisection bracket [{lo}, {hi}] does not straddle the boundary")
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if predicate(mid) else (mid, hi)
    return 0.5 * (lo + hi)


def _diagram_case():
    lam, mu, r = _p("lam"), _p("mu"), _p("unit_radius")
    return lam, mu, r, 2 * lam * mu * r


def _jammed(f2_over_f1, m3_over_f1r, lam, mu, r, depth) -> bool:
    """LP: does some two-point configuration (either tilt) hold the wrench (1, x, y r)?"""
    return any(pegs.equilibrium_lp(1.0, f2_over_f1, m3_over_f1r * r, r, depth, mu, tilt_sign=v)
               for v in (1, -1))


# ----------------------------------------------------------------------------- geometry


def clearance_ratio():
    """B-6 for the experiment's parts."""
    return pegs.clearance_ratio(_p("hole_radius"), _p("peg_radius"))


# ----------------------------------------------------------------------------- wedging


def critical_wedging_lambda():
    """λ at which the LP stops finding a self-equilibrated contact pair (B-7)."""
    mu, r = _p("mu"), _p("unit_radius")
    depth = bisect(lambda l: not pegs.wedging_lp(pegs.small_angle_contacts(l, r, mu)), 0.01, 10.0)
    return pegs.wedging_ratio(depth, r, mu)


def _wedge_geometry():
    c = _p("wedge_clearance_ratio")
    return _p("wedge_tilt"), 1.0, 1.0 - c


def wedging_threshold_lp(tilt, hole_radius, peg_radius, contact: str, steps: int = BISECTION_STEPS) -> float:
    """Least μ at ``contact`` ("A" or "B") for which the LP finds a wedge of the peg in
    exact two-point contact at ``tilt``, the other contact given unlimited friction."""
    mus = (lambda m: (m, 50.0)) if contact == "A" else (lambda m: (50.0, m))
    return bisect(lambda m: pegs.wedging_lp(pegs.two_point_contacts(tilt, hole_radius, peg_radius, *mus(m))),
                  0.0, 20.0, steps)


def wedging_threshold_a_lp():
    """Least μ at A for wedging at the chosen tilt (B-5, line 2)."""
    return wedging_threshold_lp(*_wedge_geometry(), "A")


def wedging_threshold_b_lp():
    """Least μ at B for wedging at the chosen tilt (B-5, line 1)."""
    return wedging_threshold_lp(*_wedge_geometry(), "B")


# ----------------------------------------------------------------------------- sliding diagram


def one_point_boundary_lp():
    """|f2/f1| at which a single contact can first hold the applied force (B-8)."""
    mu = _p("mu")
    return bisect(lambda x: pegs.one_point_equilibrium_lp(1.0, x, mu), 0.0, 100.0)


def cone_intersection_lp_geometry():
    """Point I of B-9 as the crossing of the inner cone edges at A and B, in units of r:
    ``[distance behind the tip, lateral coordinate]`` for tilt sign +1."""
    lam, mu, r, depth = _diagram_case()
    contacts = pegs.small_angle_contacts(depth, r, mu, tilt_sign=1)
    (pa, pb), (na, nb) = contacts.points, contacts.normals
    # The edges that cross (Fig. B-6): both cones' edges that lean back, away from the hole.
    backwards = np.array([-mu, 0.0])
    edge_a, edge_b = na + backwards, nb + backwards
    s = np.linalg.solve(np.column_stack([edge_a, -edge_b]), pb - pa)
    point = pa + s[0] * edge_a
    return [-point[0] / r, point[1] / r]


def moment_intercept_lp():
    """m3/(f1 r) at which the wrench (1, 0, m3) first jams (B-10, f2 = 0)."""
    lam, mu, r, depth = _diagram_case()
    return bisect(lambda y: _jammed(0.0, y, lam, mu, r, depth), 0.0, 50.0)


def force_intercept_lp():
    """f2/f1 at which the wrench (1, f2, 0) first jams in two-point contact (B-10, m3 = 0)."""
    lam, mu, r, depth = _diagram_case()
    return bisect(lambda x: _jammed(x, 0.0, lam, mu, r, depth), 0.0, 1 / mu - 1e-9)


def axial_force_lp():
    """Least axial force that makes the peg with residual (f2, m3) slide (B-11), by LP."""
    lam, mu, r = _p("lam"), _p("mu"), _p("b11_radius")
    f2, m3 = _p("b11_residual_lateral_force"), _p("b11_residual_moment")
    depth = 2 * lam * mu * r
    jammed = lambda f1: any(pegs.equilibrium_lp(f1, f2, m3, r, depth, mu, tilt_sign=v) for v in (1, -1))
    return bisect(lambda f1: not jammed(f1), 1e-3, 1e3)


@lru_cache(maxsize=None)
def _lp_line():
    """Sliding line 1 (tilt +1) located by the LP: its two intercepts."""
    return moment_intercept_lp(), force_intercept_lp()


def _lp_distance(x, y) -> float:
    """Signed distance of (x, y) from the LP-located line 1 (positive on the jammed side)."""
    y0, x0 = _lp_line()
    normal = np.array([1 / x0, 1 / y0])  # line: x/x0 + y/y0 = 1
    return float((np.dot(normal, [x, y]) - 1) / np.linalg.norm(normal))


def jam_distance_lp():
    """B-13: distance of the chosen jammed point from the LP-located sliding line."""
    return _lp_distance(*_p("b13_point"))


def jam_distance_coefficients_lp():
    """B-14: ``(A1, A2, A3)`` as derivatives of the LP-located distance with respect to
    the wrench (central differences at f1 = 1)::

        A1 = v f1 ∂p/∂m3,  A2 = v f1 ∂p/∂f2,  A3 = −f1 ∂p/∂f1
    """
    x, y = _p("b13_point")
    r, h = _p("unit_radius"), 1e-6
    dist = lambda f1, f2, m3: _lp_distance(f2 / f1, m3 / (f1 * r))
    f1, f2, m3 = 1.0, x, y * r
    d_m3 = (dist(f1, f2, m3 + h) - dist(f1, f2, m3 - h)) / (2 * h)
    d_f2 = (dist(f1, f2 + h, m3) - dist(f1, f2 - h, m3)) / (2 * h)
    d_f1 = (dist(f1 + h, f2, m3) - dist(f1 - h, f2, m3)) / (2 * h)
    return [f1 * d_m3, f1 * d_f2, -f1 * d_f1]


def design_rule_b15():
    """B-15: with k21 = k61 = 0 every jammed point of a grid moves towards the sliding
    region as the compliance is pushed in, and with coupling some move away."""
    lam, mu, r, depth = _diagram_case()
    xs, ys = np.meshgrid(np.linspace(-4.5, 4.5, 15), np.linspace(-8.0, 8.0, 15))
    rates_symmetric, rates_coupled = [], []
    for x, y in zip(xs.ravel(), ys.ravel()):
        for v in (1, -1):
            if not pegs.equilibrium_lp(1.0, x, y * r, r, depth, mu, tilt_sign=v):
                continue
            p = pegs.jam_distance(x, y, lam, mu, tilt_sign=v)
            rates_symmetric.append(pegs.jam_distance_rate(1.0, p, lam, mu, r, (1.0, 0.0, 0.0), tilt_sign=v))
            rates_coupled.append(pegs.jam_distance_rate(1.0, p, lam, mu, r, (1.0, 3.0, 3.0), tilt_sign=v))
    return bool(max(rates_symmetric) < 0 and max(rates_coupled) > 0)


# ----------------------------------------------------------------------------- Ch. III conclusions


def _pure_push_held(lam) -> bool:
    mu, r = _p("mu"), _p("unit_radius")
    return any(pegs.equilibrium_lp(1.0, 0.0, 0.0, r, 2 * lam * mu * r, mu, tilt_sign=v) for v in (1, -1))


def pure_push_never_jams():
    """Ch. III §3-4: for λ > 1, a pure axial push (f2 = m3 = 0) is never held (LP)."""
    return not any(_pure_push_held(lam) for lam in (1.05, 1.5, 2.0, 5.0, 20.0))


def pure_push_can_be_held_when_wedging():
    """Ch. III §3: for λ < 1 the sliding conditions are only necessary: the LP finds
    contact forces (a wedge plus the push) that hold even a pure axial push."""
    return all(_pure_push_held(lam) for lam in (0.2, 0.5, 0.95))


def margin_grows_with_depth():
    """Ch. III §4: the admissible moment error at f2 = 0 (LP) grows with λ."""
    mu, r = _p("mu"), _p("unit_radius")
    margins = [bisect(lambda y: _jammed(0.0, y, lam, mu, r, 2 * lam * mu * r), 0.0, 50.0)
               for lam in (1.0, 2.0, 4.0)]
    return bool(np.all(np.diff(margins) > 0))


# ----------------------------------------------------------------------------- second order


def frame_change_rate(compliance, force, moment, step: float = 1e-5) -> tuple[np.ndarray, np.ndarray]:
    """``(df, dm)``: the rate at which the wrench ``(force, moment)`` changes when it is
    re-expressed in the frame displaced by the deflection ``ε C [f; m]`` (exact rigid
    transform with :func:`forceasm.conventions.wrench_adjoint`, central difference in ε).
    This is what B-18 linearises, computed without B-18 … B-22."""
    wrench = np.concatenate([force, moment]).astype(float)
    deflection = np.asarray(compliance, float) @ wrench

    def in_displaced_frame(eps):
        R = rotvec_to_matrix(eps * deflection[3:])  # pose of the displaced frame in the old one
        return wrench_adjoint(R.T, -R.T @ (eps * deflection[:3])) @ wrench

    rate = (in_displaced_frame(step) - in_displaced_frame(-step)) / (2 * step)
    return rate[:3], rate[3:]


def _second_order_case():
    C = pegs.compliance_about_centre(_p("second_order_principal"), _p("second_order_centre"))
    return C, np.array(_p("second_order_force"), float), np.array(_p("second_order_moment"), float)


def second_order_planar_exact():
    """The (df2, dm3) that B-23 expresses, from the exact change of frame."""
    C, f, m = _second_order_case()
    df, dm = frame_change_rate(C, f, m)
    return [df[1], dm[2]]


def compliance_b24_residual():
    """B-24 against the rigid-body transform of a diagonal compliance from its centre to
    the tip (``t_tip = Ad(h) C0 Ad*(−h) w_tip``): largest entry difference."""
    c, h = np.array(_p("second_order_principal"), float), np.array(_p("second_order_centre"), float)
    transformed = twist_adjoint(np.eye(3), h) @ np.diag(c) @ wrench_adjoint(np.eye(3), -h)
    return float(np.max(np.abs(pegs.compliance_about_centre(c, h) - transformed)))


def _symmetric_case():
    c = np.array(_p("second_order_principal"), float)
    h1, r = _p("symmetric_centre_h1"), _p("b11_radius")
    f2, m3 = _p("second_order_force")[1], _p("second_order_moment")[2]
    return c, h1, r, 1.0, f2, m3


def second_order_ratios_exact():
    """``(df2/f1, dm3/(f1 r))`` from the exact change of frame, with the compliance of
    h = (h1, 0, 0) built by rigid transform (not B-24): what B-26 (in terms of the
    residual errors) and B-27 (in terms of the deflections) both express."""
    c, h1, r, f1, f2, m3 = _symmetric_case()
    h = np.array([h1, 0.0, 0.0])
    C = twist_adjoint(np.eye(3), h) @ np.diag(c) @ wrench_adjoint(np.eye(3), -h)
    df, dm = frame_change_rate(C, [f1, f2, 0.0], [0.0, 0.0, m3])
    return [df[1] / f1, dm[2] / (f1 * r)]


def deflections_for_b27():
    """``(δr2/r, δω3)`` of the B-26/B-27 case, the inputs of the printed B-27."""
    c, h1, r, f1, f2, m3 = _symmetric_case()
    C = pegs.compliance_about_centre(c, [h1, 0.0, 0.0])
    deflection = C @ np.array([f1, f2, 0.0, 0.0, 0.0, m3])
    return deflection[1] / r, deflection[5]


def best_compliance_design():
    """Ch. III §4 / B-27: the ``(h1/r, c1/c2)`` that zero the second-order terms of B-22
    for a set of residual errors, found by least squares."""
    r = _p("b11_radius")
    c = np.array(_p("second_order_principal"), float)
    rng = np.random.default_rng(5)
    residuals = rng.normal(size=(12, 2))  # (f2, m3) errors with f1 = 1

    def cost(z):
        h1, ratio = z[0] * r, z[1]
        C = pegs.compliance_about_centre([ratio * c[1], c[1], *c[2:]], [h1, 0.0, 0.0])
        total = 0.0
        for f2, m3 in residuals:
            df, dm = pegs.second_order_wrench(C, [1.0, f2, 0.0], [0.0, 0.0, m3])
            total += (df[1] - c[5] * (-m3)) ** 2 + (dm[2] / r) ** 2  # df2 beyond the unavoidable −c6 m3
        return total

    result = minimize(cost, x0=[0.7, 1.8], method="L-BFGS-B", bounds=[(-3.0, 3.0), (0.1, 10.0)],
                      options={"ftol": 1e-15, "gtol": 1e-12})
    return [float(result.x[0]), float(result.x[1])]
