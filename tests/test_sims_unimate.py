"""The Unimate 5000 in Drake and Pinocchio agrees with the SB07/DRWDE ports of App. E."""

import numpy as np
import pytest

from forceasm import unimate as um

pytest.importorskip("pydrake")
pytest.importorskip("pinocchio")

from forceasm.sims import unimate as su  # noqa: E402


@pytest.fixture(scope="module")
def joints():
    counts = np.random.default_rng(1979).uniform(0, um.ENCODER_COUNTS, (2000, 7))
    return um.joints_from_encoders(counts)


@pytest.mark.parametrize("backend", [su.drake_kinematics, su.pinocchio_kinematics], ids=["drake", "pinocchio"])
def test_forward_kinematics_and_jacobian_agree_with_sb07_and_drwde(backend, joints):
    T, J = backend(joints)
    assert np.abs(T - um.peg_pose(joints)).max() < 1e-9  # mm (and rotation entries)
    assert np.abs(J - um.drwde_joint(joints, s6_mm=um.S6_SB07_MM)).max() < 1e-9  # mm or rad per mm or rad
    assert np.abs(J - um.body_jacobian(joints, frame="P")).max() < 1e-9


def test_drwde_own_s6_changes_the_wrist_offset_by_5_micrometres(joints):
    """SB07 rounds S6 = 0.625 in to 15.88 mm; DRWDE keeps 15.875 mm: the models differ by exactly that offset."""
    T_sb07, _ = su.pinocchio_kinematics(joints[:50])
    T_drwde, _ = su.pinocchio_kinematics(joints[:50], s6_mm=um.S6_DRWDE_MM)
    shift = np.linalg.norm(T_sb07[:, :3, 3] - T_drwde[:, :3, 3], axis=1)
    np.testing.assert_allclose(shift, um.S6_SB07_MM - um.S6_DRWDE_MM, atol=1e-9)


# --------------------------------------------------------------------------- #
# the big-peg experiment
# --------------------------------------------------------------------------- #


def test_nominal_contact_poses_satisfy_tpc6d_on_its_contact_branch():
    from forceasm import bias
    from forceasm import kinematics as kin

    R, c = su.hole_geometry()
    tilt, azimuth = np.meshgrid(np.linspace(0.05, 0.3, 6), np.linspace(-1.0, 1.0, 5))
    x_hp = kin.x_from_transform(np.linalg.inv(su.contact_pose_in_hole(tilt, azimuth)))
    h, _, branch = bias.tpc6d(x_hp, R, c, full_output=True)
    assert np.abs(h).max() < 1e-12
    assert np.all(branch == bias.TPC6D_CONTACT)


def test_wall_pieces_cover_both_contact_points_over_the_sweep():
    """Each nominal contact point (azimuth ψ ± γ, γ the chord's half-angle) has a wall piece within half a pitch."""
    from forceasm import data

    R, c = su.hole_geometry()
    q = np.sqrt(c * (2 - c) * R**2 + data.value(su.DATA_FILE, "pivot_distance") ** 2)
    gamma = np.arctan2(np.sqrt(R**2 - q**2), q)
    angles = su.wall_piece_angles()
    half_pitch = np.pi / data.value(su.DATA_FILE, "hole_wall_pieces")
    for az in np.linspace(*data.value(su.DATA_FILE, "azimuth_range"), 11):
        T_H_P = su.contact_pose_in_hole(0.1, az)
        for contact in (az - gamma, az + gamma):
            point = np.array([0.0, R * np.cos(contact), R * np.sin(contact)])
            # the point is on the peg's rim: in the tip plane at distance r from the tip centre
            rim = np.linalg.inv(T_H_P) @ np.append(point, 1.0)
            assert abs(rim[0]) < 1e-9 and abs(np.hypot(rim[1], rim[2]) - R * (1 - c)) < 1e-9
            assert np.min(np.abs(angles - contact)) <= half_pitch + 1e-12


@pytest.fixture(scope="module")
def short_run():
    """The experiment as configured, stopped 2.5 s into its 15 s sweep."""
    return su.run_experiment(progress=False, sweep_seconds=2.5)


def test_short_experiment_keeps_two_point_contact(short_run):
    run = short_run
    in_sweep = run.time >= run.sweep_start
    assert in_sweep.sum() >= 20
    assert np.all(run.contact_points[in_sweep] >= 2)
    assert np.all(run.force[in_sweep] < -5.0) and np.all(run.force[in_sweep] > -222.4)
    R, c = su.hole_geometry()
    assert run.max_depth.max() < 0.05 * R * c
    # the sensor is a 0.11 N converter
    np.testing.assert_allclose(run.wrench[:, :3] / 0.11, np.rint(run.wrench[:, :3] / 0.11), atol=1e-9)


def test_reduced_data_follow_the_measurement_model(short_run):
    """z^RP(n) = x^RP(x^RH, x^HP(n)) + v (F-1) with v inside a few sigma of LISTING's R(n)."""
    from forceasm import bias

    reduced = su.reduce_experiment(short_run)
    model = bias.TwoPointContactModel(reduced.radius, reduced.c)
    assert reduced.z.shape == (min(150, reduced.sample.size), 6) and reduced.R.shape[1:] == (6, 6)
    h, _ = model.constraint(reduced.x_hp_true)
    assert np.abs(h).max() < 2e-3  # the true poses lie on TPC6D's manifold (256-gon mouth, µm penetrations)
    v = reduced.z - model.measure(reduced.bias_true, reduced.x_hp_true)
    whitened = np.linalg.solve(np.linalg.cholesky(reduced.R), v[..., None])[..., 0]
    assert np.abs(whitened).max() < 4.0  # rounding errors: |v| <= sum of half-counts, i.e. within ~sqrt(7/4) sigma
    np.testing.assert_allclose(reduced.T_0_R, um.peg_pose(um.joints_from_encoders(reduced.counts[19])))


def test_experiment_fails_loudly_when_the_peg_drops_into_the_hole():
    """Tilting past the hanging limit (x2 > R - r cos(tilt)) lets the peg fall in: an ExperimentError, not data."""
    from forceasm import data

    recs = data.records(su.DATA_FILE)
    saved = {k: recs[k]["value"] for k in ("sweep_time", "tilt_range")}
    recs["sweep_time"]["value"], recs["tilt_range"]["value"] = 2.0, [0.06, 0.45]
    try:
        with pytest.raises(su.ExperimentError, match=r"t = \d+\.\d+ s"):
            su.run_experiment(progress=False)
    finally:
        for k, v in saved.items():
            recs[k]["value"] = v


def test_experiment_is_deterministic(short_run):
    """No random inputs: a second run reproduces the encoder readings and the sensor bit for bit."""
    again = su.run_experiment(progress=False, sweep_seconds=0.5)
    m = again.time.size
    np.testing.assert_array_equal(again.counts, short_run.counts[:m])
    np.testing.assert_array_equal(again.wrench, short_run.wrench[:m])
