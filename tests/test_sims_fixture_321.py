"""Tests of forceasm.sims.fixture_321: the 3-2-1 designs on a free 6-DOF body in Drake (EXTENSION).

The controller mapping (world-origin damper wrench → floating-joint generalized force)
is checked by power and by Drake's own free-body dynamics; the golden insertion against
forceasm.quasistatic.simulate_insertion_spatial.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.linalg import eigh

from forceasm import quasistatic, spatial
from forceasm.sims import fixture_321 as sim


@pytest.fixture(scope="module")
def settings():
    return sim.settings_from_data()


def test_origin_twist_and_drake_velocity_are_inverse():
    rng = np.random.default_rng(0)
    p, t = rng.normal(size=3), rng.normal(size=6)
    np.testing.assert_allclose(sim.origin_twist(p, sim.drake_velocity_for(p, t)), t, atol=1e-12)


def test_damper_generalized_force_has_the_power_of_the_wrench():
    rng = np.random.default_rng(1)
    p, v, v0 = rng.normal(size=3), rng.normal(size=6), rng.normal(size=6)
    D = rng.normal(size=(6, 6))
    tau = sim.damper_generalized_force(p, v, v0, D)
    wrench = D @ (v0 - sim.origin_twist(p, v))
    assert tau @ v == pytest.approx(wrench @ sim.origin_twist(p, v), rel=1e-12)
    np.testing.assert_allclose(tau, sim._damper_force(p, v, v0, D), atol=1e-12)


def test_lag_inertia_sets_the_fastest_mode(settings):
    _, A = spatial.load_fixture_321().equal_force_design()
    D = np.linalg.inv(A)
    mass, com, inertia, spread = sim.lag_inertia(D, settings.fast_lag_s)
    rates = eigh(D, sim.spatial_inertia_matrix(mass, com, inertia), eigvals_only=True)
    assert 1 / rates.max() == pytest.approx(settings.fast_lag_s, rel=1e-12)
    assert spread == pytest.approx(rates.max() / rates.min()) and spread < 4
    assert settings.time_step_s * rates.max() < 0.5          # explicit damper well inside stability
    principal = np.linalg.eigvalsh(inertia)
    assert principal[0] + principal[1] >= principal[2]       # a physical rigid body (triangle inequality)


def test_settings_reject_a_step_too_long_for_the_lag(settings):
    with pytest.raises(ValueError, match="fast_lag"):
        dataclasses.replace(settings, time_step_s=settings.fast_lag_s)


def test_drake_free_body_keeps_the_nominal_twist(settings):
    """Far from the fixels the Drake body, started at v0, must keep moving at v0 (world-origin twist):
    a wrongly mapped damper force (ordering, reference point) would accelerate it away within a lag time."""
    trial = sim.golden_trial()
    pose = np.array(trial.initial_pose)
    pose[:3] += [0.0, 0.0, 0.5]              # lifted 0.5 above the primary fixels: free for ~0.4 s
    lifted = dataclasses.replace(trial, initial_pose=tuple(pose),
                                 v0=tuple(np.array(trial.v0) * [0.0, 0.0, 1.0, 1.0, 1.0, 1.0]))
    short = dataclasses.replace(settings, max_time_s=0.05)
    res = sim.run_trial(lifted, short, keep_trace=True)
    np.testing.assert_allclose(res.trace["twist"][-1], lifted.v0, atol=1e-6)
    assert np.all(np.isnan(res.contact_times_s))


def test_golden_insertion_matches_the_quasistatic_model(settings):
    trial = sim.golden_trial()
    res = sim.run_trial(trial, settings)
    ref = quasistatic.simulate_insertion_spatial(trial.fixture, np.array(trial.v0), np.array(trial.A),
                                                 [trial.initial_pose], dt=settings.time_step_s)
    assert res.outcome == "inserted" and res.valid
    np.testing.assert_array_equal(res.contact_order, ref.contact_order[0])
    assert np.max(np.abs(res.contact_times_s - ref.contact_times[0])) <= 1e-2
    np.testing.assert_allclose(res.final_forces_N, ref.final_forces[0], atol=2e-3)


def test_run_trial_rejects_a_penetrating_pose(settings):
    trial = sim.golden_trial()
    bad = dataclasses.replace(trial, initial_pose=(0.0, 0.0, -0.01, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="penetrates"):
        sim.run_trial(bad, settings)
