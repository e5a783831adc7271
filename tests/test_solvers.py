"""Brown's method as coded in Pham's NLNEQ/UPDAX, and Brown–Gearhart deflation."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from forceasm import solvers
from forceasm.solvers import ConvergenceError, brown, deflate, deflation_roots


def circle_and_line(x):
    return np.array([x[0] ** 2 + x[1] ** 2 - 4.0, x[0] - x[1]])


def test_constants_are_the_listing_values():
    # NLNEQ: EPS = 1.D-5, ERS = 5.D-6, PREC = 1.D-6, DELTA = 1.D-7, STOP = 30, FACTR = 1.0E-4 * 10
    assert solvers.NLNEQ_CONSTANTS == {
        "residual_tol": 1e-5, "relative_step_tol": 5e-6, "min_step": 1e-6, "min_derivative": 1e-7,
        "max_iterations": 30, "first_step_factor": 1e-3,
    }
    assert solvers.SMALL_STEP_SWEEPS == 3


def test_brown_solves_a_small_system_and_reports_its_work():
    result = brown(circle_and_line, [1.0, 0.5])
    assert np.allclose(result.x, [math.sqrt(2)] * 2, atol=1e-6)
    assert result.residual < 1e-5
    assert result.converged_by == "residual"
    assert 1 <= result.printed_iterations <= result.iterations <= 30
    assert result.evaluations > result.iterations * 2


def test_component_form_gives_the_same_iterates():
    by_vector = brown(circle_and_line, [1.0, 0.5])
    by_component = brown(None, [1.0, 0.5], component=lambda x, i: float(circle_and_line(np.array(x))[i]))
    assert np.array_equal(by_vector.x, by_component.x)
    assert by_vector.iterations == by_component.iterations


def test_quadratic_convergence():
    """Brown's method is quadratically convergent: the error roughly squares per iteration."""
    root = np.array([math.sqrt(2)] * 2)
    errors = []
    for sweeps in range(1, 5):
        try:
            brown(circle_and_line, [3.0, 0.2], max_iterations=sweeps, residual_tol=1e-300, relative_step_tol=1e-300)
        except ConvergenceError as exc:
            errors.append(np.abs(exc.x - root).max())
    assert len(errors) == 4
    assert errors[3] < errors[2] < errors[1] < errors[0]
    assert errors[2] < 10 * errors[1] ** 2 and errors[3] < 10 * errors[2] ** 2


def test_step_criterion_needs_three_small_steps_in_a_row():
    # a residual tolerance nobody reaches forces the relative-change exit
    result = brown(circle_and_line, [1.0, 0.5], residual_tol=1e-300)
    assert result.converged_by == "step"
    assert result.iterations == result.printed_iterations + solvers.SMALL_STEP_SWEEPS


def test_no_real_root_raises_convergence_error_with_count_and_residual():
    with pytest.raises(ConvergenceError) as info:
        brown(lambda x: np.array([x[0] ** 2 + 1.0]), [0.5], max_iterations=12)
    err = info.value
    assert err.reason == "max_iterations"
    assert err.iterations == 12
    assert err.residual >= 1.0
    assert "12 iterations" in str(err)


def test_flat_function_is_a_singular_jacobian():
    with pytest.raises(ConvergenceError) as info:
        brown(lambda x: np.array([1.0 + 0.0 * x[0], x[1]]), [1.0, 1.0])
    assert info.value.reason == "singular_jacobian"


def test_non_finite_residual_is_reported():
    with pytest.raises(ConvergenceError) as info:
        brown(lambda x: np.array([math.sqrt(x[0]) - 3.0 if x[0] >= 0 else math.nan]), [-1.0])
    assert info.value.reason == "non_finite"


@pytest.mark.parametrize("kwargs, message", [
    ({"residual_tol": 0.0}, "residual_tol"),
    ({"min_step": -1.0}, "min_step"),
    ({"max_iterations": 0}, "max_iterations"),
    ({"max_iterations": 2.5}, "max_iterations"),
])
def test_bad_settings_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        brown(circle_and_line, [1.0, 0.5], **kwargs)


def test_bad_start_raises():
    with pytest.raises(ValueError, match="x0"):
        brown(circle_and_line, [])
    with pytest.raises(ValueError, match="x0"):
        brown(circle_and_line, [1.0, np.nan])
    with pytest.raises(ValueError, match="fun"):
        brown(None, [1.0])


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.integers(0, 10_000))
def test_linear_systems_match_numpy(seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(4, 4)) + 4 * np.eye(4)
    b = rng.normal(size=4)
    result = brown(lambda x: A @ x - b, rng.normal(size=4) + 2.0)
    assert np.allclose(result.x, np.linalg.solve(A, b), atol=1e-6)


def test_deflation_divides_by_the_distance_to_known_roots():
    g = deflate(lambda x: np.array([x[0] ** 2 - 1.0]), [[1.0]])
    assert g(np.array([3.0]))[0] == pytest.approx(8.0 / 2.0)
    h = deflate(lambda x: np.array([x[0] - 5.0, x[1]]), [[0.0, 0.0], [1.0, 1.0]])
    assert np.allclose(h(np.array([3.0, 2.0])), np.array([-2.0, 2.0]) / (3.0 * 2.0))


def test_deflation_finds_further_roots_from_one_start():
    # x² = 1, y = x: roots (1, 1) and (−1, −1)
    def component(x, i):
        return x[0] ** 2 - 1.0 if i == 0 else x[1] - x[0]

    roots = deflation_roots(component, [0.3, 0.2])
    found = np.array(sorted(tuple(r.x) for r in roots))
    assert np.allclose(found, [[-1.0, -1.0], [1.0, 1.0]], atol=1e-4)  # NLNEQ stops at |f| < 1e-5
    assert all(r.residual < 1e-5 for r in roots)


def test_deflation_rejects_bad_settings():
    with pytest.raises(ValueError, match="max_roots"):
        deflation_roots(lambda x, i: x[0], [1.0], max_roots=0)
