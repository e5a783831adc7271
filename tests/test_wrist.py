"""Pham's compliant wrist (Ch. 6): geometry, Eq. 6.1, Eqs. 6.2-6.3, the compliance and its properties."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from forceasm import wrist

sizes = st.floats(0.5, 200.0)


def test_geometry_of_fig_6_5():
    b, h = 30.0, 20.0
    points = wrist.wrist_points(b, h)
    base = np.array([points[p] for p in "ABC"])
    top = np.array([points[p] for p in "DEF"])
    assert np.allclose(base[:, 2], -h) and np.allclose(top[:, 2], 0.0)
    assert np.allclose(np.linalg.norm(base - np.roll(base, 1, 0), axis=1), 2 * b)
    assert np.allclose(np.linalg.norm(top - np.roll(top, 1, 0), axis=1), b)
    assert np.allclose(top.mean(0), 0.0) and np.allclose(base.mean(0)[:2], 0.0)
    lower, upper = wrist.ram_endpoints(b, h)
    assert np.allclose(np.linalg.norm(upper - lower, axis=1), wrist.free_length(b, h))
    assert wrist.free_length(b, h) == pytest.approx(math.hypot(b, h))


@settings(max_examples=60, deadline=None, derandomize=True)
@given(sizes, sizes)
def test_compatibility_matrix_from_geometry_is_eq_6_1(b, h):
    a = wrist.compatibility_matrix(b, h)
    assert np.allclose(a, wrist.compatibility_matrix_eq61(b, h), atol=1e-12 * max(1.0, b))


@settings(max_examples=60, deadline=None, derandomize=True)
@given(sizes, sizes, st.floats(0.01, 100.0))
def test_stiffness_is_the_diagonal_of_eq_6_3_and_the_compliance_its_inverse(b, h, k):
    S = wrist.stiffness_matrix(b, h, k)
    S_printed = wrist.stiffness_matrix_eq63(b, h, k)
    assert np.allclose(S, S_printed, rtol=1e-10, atol=1e-12 * np.abs(S_printed).max())
    assert np.abs(S - np.diag(np.diag(S))).max() <= 1e-12 * np.abs(S).max()  # no coupling about O, any b, h
    C = wrist.compliance_matrix(b, h, k)
    assert np.allclose(C, wrist.compliance_matrix_closed_form(b, h, k), rtol=1e-9)
    assert np.allclose(C @ S, np.eye(6), atol=1e-9)


def test_compatibility_is_the_jacobian_of_the_exact_ram_lengths():
    b, h = 30.0, 20.0
    a = wrist.compatibility_matrix(b, h)
    step = 1e-6
    numeric = np.column_stack([
        (wrist.ram_lengths(b, h, step * e) - wrist.ram_lengths(b, h, -step * e)) / (2 * step) for e in np.eye(6)])
    assert np.allclose(numeric, a, atol=1e-8)


def test_linearisation_error_is_second_order():
    b, h = 30.0, 20.0
    d = np.array([0.02, -0.01, 0.03, 2e-4, -1e-4, 3e-4])
    errors = [np.abs(wrist.ram_lengths(b, h, s * d) - wrist.free_length(b, h) - wrist.compatibility_matrix(b, h) @ (s * d)).max()
              for s in (1.0, 0.5)]
    assert errors[1] == pytest.approx(errors[0] / 4, rel=0.05)


def test_isotropy_conditions():
    h = 20.0
    d = np.diag(wrist.stiffness_matrix(wrist.translational_isotropy_ratio() * h, h, 1.0))
    assert d[0] == pytest.approx(d[1]) == pytest.approx(d[2])
    d = np.diag(wrist.stiffness_matrix(h, math.sqrt(2) * h, 1.0))
    assert d[3] == pytest.approx(d[4]) == pytest.approx(d[5])


def test_displacement_under_a_wrench_is_vectorised():
    w = np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 10.0]])
    d = wrist.displacement_under_wrench(w, 30.0, 20.0, 2.0)
    C = wrist.compliance_matrix(30.0, 20.0, 2.0)
    assert np.allclose(d, w @ C.T)
    assert np.allclose(d[0, 3:], 0.0, atol=1e-15) and np.allclose(d[1, :3], 0.0, atol=1e-15)


@pytest.mark.parametrize("b, h, k, name", [(0.0, 1.0, 1.0, "b"), (1.0, -2.0, 1.0, "h"), (1.0, 1.0, 0.0, "k"),
                                           (math.nan, 1.0, 1.0, "b"), (1.0, math.inf, 1.0, "h")])
def test_bad_dimensions_raise(b, h, k, name):
    with pytest.raises(ValueError, match=name):
        wrist.stiffness_matrix(b, h, k)


def test_bad_shapes_raise():
    with pytest.raises(ValueError, match="wrench"):
        wrist.displacement_under_wrench([1.0, 2.0, 3.0], 30.0, 20.0, 2.0)
    with pytest.raises(ValueError, match="matrix"):
        wrist.coupling_norm(np.eye(3))


@settings(max_examples=40, deadline=None)
@given(st.floats(100.0, 1e5), st.floats(0.5, 500.0), st.floats(10.0, 1000.0))
def test_device_dimensions_give_the_stiffness_asked_and_pass_the_push_within_the_travel(kx, kt, push):
    """Eq. 6.3 about O: S_xx = K_x, S_θxθx = K_θ; the axial stiffness passes the push within 5 mm unless b is clipped."""
    b, h, k = wrist.device_dimensions(kx, kt, force_limit=push, b_bounds=(1e-6, 10.0))
    S = wrist.stiffness_matrix(b, h, k)
    assert S[0, 0] == pytest.approx(kx, rel=1e-9) and S[3, 3] == pytest.approx(kt, rel=1e-9)
    assert S[2, 2] >= push / wrist.DEFAULT_AXIAL_TRAVEL * (1 - 1e-9) and b <= math.sqrt(2) * h * (1 + 1e-12)


@pytest.mark.parametrize("changes, name", [(dict(lateral_stiffness=0.0), "lateral_stiffness"),
                                           (dict(angular_stiffness=-1.0), "angular_stiffness"),
                                           (dict(force_limit=math.nan), "force_limit"),
                                           (dict(axial_travel=0.0), "axial_travel")])
def test_device_dimensions_refuse_bad_input(changes, name):
    args = dict(lateral_stiffness=5000.0, angular_stiffness=39.0, force_limit=300.0) | changes
    with pytest.raises(ValueError, match=name):
        wrist.device_dimensions(**args)
