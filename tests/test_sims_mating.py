"""The mating after Simunovic's estimate: a belief's residual error becomes a rigid-mount Drake insertion."""

import math

import numpy as np
import pytest

pytest.importorskip("pydrake")

from forceasm.sims import insertion as ins  # noqa: E402
from forceasm.sims import mating  # noqa: E402


def test_axis_error_moves_the_tip_by_the_target_depth_times_the_tilt():
    """The stroke along the believed axis ends at e0 + L δ; the tilt is |δ|, the peg's upper end leaning to −δ."""
    settings = mating.settings_from_data()
    centre, axis = np.array([0.2, -0.4, 0.3]), np.array([0.004, -0.007])
    e0_mm, delta = mating.misalignment(centre, axis)
    trial = mating.mating_trial(centre, axis, settings)
    depth = ins.target_depth_m(trial, settings)
    np.testing.assert_allclose(trial.lateral_error_m, 1e-3 * e0_mm + depth * delta, rtol=0, atol=1e-15)
    assert trial.tilt_rad == pytest.approx(math.hypot(*delta), rel=1e-15)
    lean = np.array([math.cos(trial.tilt_azimuth_rad), math.sin(trial.tilt_azimuth_rad)])
    np.testing.assert_allclose(lean, -delta / np.linalg.norm(delta), atol=1e-12)
    # R is tilted 0.07 rad from H, so the lateral magnitude of a centre error along R's e2/e3 stays within cos 0.07
    e0_pure, _ = mating.misalignment([0.0, 0.5, 0.0], [0.0, 0.0])
    assert 0.5 * math.cos(0.08) < math.hypot(*e0_pure) <= 0.5 + 1e-12
    # the corrected axis is orthogonal to the true one to first order: δ has no axial part
    R_H_R = mating._R_H_R()
    a = R_H_R[0]
    full = np.array([-(a[1] * axis[0] + a[2] * axis[1]) / a[0], *axis])
    assert abs((R_H_R @ full)[0]) < 1e-15


def test_a_belief_inside_the_clearance_mates_and_one_outside_stops_on_the_edge():
    """0.3 mm off (inside the 1.15 mm radial clearance): inserted without touching; 1.5 mm: stuck on the edge break."""
    settings = mating.settings_from_data()
    inside = mating.run_mating(mating.mating_trial([0.0, 0.3, 0.0], [0.0, 0.0], settings), settings)
    assert inside.outcome == "inserted" and inside.valid
    assert inside.depth_m >= ins.target_depth_m(inside.trial, settings)
    outside = mating.run_mating(mating.mating_trial([0.0, 1.5, 0.0], [0.0, 0.0], settings), settings)
    assert outside.outcome == "jammed" and outside.valid
    assert outside.depth_m < 0  # the tip stopped above the mouth
    assert outside.peak_force_N >= settings.force_limit_N
