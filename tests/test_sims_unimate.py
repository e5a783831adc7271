"""The Unimate 5000 in Drake and Pinocchio agrees with the SB07/DRWDE ports of App. E."""

import numpy as np
import pytest

from forceasm import unimate as um

pytest.importorskip("pydrake")
pytest.importorskip("pinocchio")

from sims import unimate as su  # noqa: E402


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
