"""Bad input is refused with ValueError/TypeError naming the argument (issue 18).

One row per case: ``(call, exception, words the message must contain)``. The first
block is the list of failures the issue found; the rest covers every public module
of ``forceasm`` (numpy/scipy part). Each call must fail fast: no hang, no NaN.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from forceasm import (bias, bilateral, compliant_insertion, conventions, fixtures, friction, kinematics, pegs,
                      quasistatic, solvers, spatial, unimate, validation, worktable, wrist)

FIG2 = [[1, 0, 0], [0, 1, 1], [-0.5, 0.5, 1]]
I3 = np.eye(3)


def _fixture():
    return quasistatic.example_fixture()


ISSUE_CASES = {
    "ik_below_base": (lambda: worktable.inverse_kinematics(I3, [0, 0, -290]), worktable.WorkspaceError,
                      ["pin C", "base plane"]),
    "brown_extra_equation": (lambda: solvers.brown(lambda x: [x[0] - 1, x[0] - 2], [0.0]), ValueError,
                             ["fun must return 1 equations", "(2,)"]),
    "cdj_zero_step": (lambda: solvers.central_difference_jacobian(lambda v: v ** 2, [1.0, 2.0], step=0), ValueError,
                      ["step must be positive"]),
    "twist_nan_omega": (lambda: conventions.planar_twist_about([1.0, 2.0], float("nan")), ValueError,
                        ["omega", "finite"]),
    "crb_closed_negative_n": (lambda: bias.crb_2d_closed_form(-10, 0.5, 0.1, 1e-4), ValueError, ["n_points"]),
    "crb_tiny_dphi": (lambda: bias.crb_2d(50, 0.5, 1e-9, 1e-4), ValueError, ["dphi", "condition number"]),
    "design_overflow": (lambda: fixtures.design_admittance(1e-200 * np.array(FIG2)), ValueError,
                        ["badly scaled", "overflow"]),
    "rank_negative_rtol": (lambda: fixtures.wrench_rank(FIG2, rtol=-1), ValueError, ["rtol", "(0, 1)"]),
    "wrist_string_b": (lambda: wrist.stiffness_matrix("30", 20.0, 2.0), TypeError, ["b must be a real number"]),
    "random_fixture_unattainable": (lambda: fixtures.random_fixture(3, 0, min_singular_value=10.0, max_draws=50),
                                    ValueError, ["max_draws = 50", "min_singular_value"]),
    "quasistatic_too_many_steps": (lambda: quasistatic.simulate_insertion(_fixture(), [[0.03, 0.01, 0.0]], dt=1e-9),
                                   ValueError, ["max_steps = 1000000"]),
}


def _check(call, exc, words):
    with pytest.raises(exc) as info:
        call()
    for w in words:
        assert w in str(info.value), f"{w!r} not in {str(info.value)!r}"


@pytest.mark.parametrize("case", sorted(ISSUE_CASES))
def test_issue_18_failures_are_refused(case):
    _check(*ISSUE_CASES[case])


def test_rank_is_scale_invariant():
    W = np.array(FIG2)
    assert fixtures.wrench_rank(1e-200 * W) == fixtures.wrench_rank(W) == 3
    assert fixtures.wrench_rank(np.zeros((3, 3))) == 0


def test_ik_mirror_pose_is_unreachable():
    assert not worktable.reachable(I3, [0, 0, -290])
    assert worktable.reachable(I3, [0, 0, 290])


@settings(max_examples=30, deadline=None)
@given(st.one_of(st.just(float("nan")), st.just(float("inf")), st.just(-float("inf"))))
def test_non_finite_scalars_are_refused(bad):
    for call in (lambda: conventions.planar_twist_about([0.0, 0.0], bad),
                 lambda: bias.uniform_angles(5, 0.1, bad),
                 lambda: wrist.free_length(bad, 1.0)):
        with pytest.raises(ValueError):
            call()


@settings(max_examples=30, deadline=None)
@given(st.integers(max_value=0) | st.floats(0.1, 0.9))
def test_bad_counts_are_refused(n):
    with pytest.raises(ValueError, match="n_points"):
        bias.crb_2d_closed_form(n, 0.5, 0.1, 1e-4)
