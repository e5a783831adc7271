"""Zero-argument callables behind ``claims_unimate.toml`` (App. E, Fig. E-1 and the listings).

Each recomputes its number from the thesis' own data (``data/simunovic1979/unimate5000.toml``)
through :mod:`forceasm.unimate`; none returns a value typed in as the answer.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from forceasm import bias as B
from forceasm import data
from forceasm import kinematics as K
from forceasm import unimate as um

INCH_MM = 25.4
LBF_N = 4.4482216152605  # the international pound-force


def _table(name: str):
    return data.value(um.DATA_FILE, name)


def _quantization_row(row: int) -> float:
    """Range / counts of Fig. E-1 encoder row ``row`` (1-based), rad or in."""
    return float(um.fig_e1_quantization()[row - 1])


# one claim per table row
quantization_row1 = partial(_quantization_row, 1)
quantization_row2 = partial(_quantization_row, 2)
quantization_row3 = partial(_quantization_row, 3)
quantization_row4 = partial(_quantization_row, 4)
quantization_row5 = partial(_quantization_row, 5)
quantization_row6 = partial(_quantization_row, 6)
quantization_row7 = partial(_quantization_row, 7)


def _range_from_listing(row: int) -> float:
    """Range of Fig. E-1 row ``row`` implied by DRWDE: |dq/dIE| × counts, in the table's unit (° or in)."""
    encoder = _table("table_row_to_encoder")[row - 1]
    scale = abs(um.encoder_to_joint_matrix()[encoder - 1, encoder - 1])
    span = scale * _table("table_counts")[row - 1]
    return float(np.rad2deg(span) if _table("table_range_is_angle")[row - 1] else span / INCH_MM)


range_row1 = partial(_range_from_listing, 1)
range_row2 = partial(_range_from_listing, 2)
range_row3 = partial(_range_from_listing, 3)
range_row4 = partial(_range_from_listing, 4)
range_row5 = partial(_range_from_listing, 5)
range_row6 = partial(_range_from_listing, 6)
range_row7 = partial(_range_from_listing, 7)


def position_resolution_mm() -> float:
    """Fig. E-1's position resolution 20.7·10⁻³ in, converted to mm."""
    return float(_table("position_resolution_in")) * INCH_MM


def angular_resolution_deg() -> float:
    """Fig. E-1's angular resolution 0.98·10⁻³ rad, converted to degrees."""
    return float(np.rad2deg(_table("angular_resolution_rad")))


def force_full_scale_n() -> float:
    """The sensor's full scale, 50 lbf, in newtons."""
    return float(_table("force_full_scale_lb")) * LBF_N


def force_bit_n() -> float:
    """One bit, 1/40 lbf, in newtons."""
    return float(_table("force_bit_lb")) * LBF_N


def force_bit_from_amplifier() -> float:
    """Force per bit from the amplifier: full-scale span / (output span / output per bit)."""
    levels = 2 * _table("amplifier_full_scale_v") / _table("amplifier_bit_v")
    return float(2 * _table("force_full_scale_n") / levels)


def bridge_bit_mv() -> float:
    """Bridge output for one bit: 30 mV × (0.11 N / 222.4 N)."""
    return float(_table("bridge_full_scale_mv") * _table("force_bit_n") / _table("force_full_scale_n"))


def encoder_zero_hand_position() -> list[float]:
    """Hand point (frame 7) in shoulder coordinates with every encoder at zero (SB07, mm)."""
    return um.forward_kinematics(um.joints_from_encoders(np.zeros(7)))[:3, 3].tolist()


def encoder4_scale_factor() -> float:
    """dq4/dIE4 of the joint map as implemented (mm per count), by a central difference."""
    base = np.full(7, 1000.0)
    step = np.zeros(7)
    step[3] = 1.0
    return float((um.joints_from_encoders(base + step)[3] - um.joints_from_encoders(base - step)[3]) / 2)


# --------------------------------------------------------------------------- #
# App. F in 3-D on the experiment's geometry, without Drake (a kinematic replay)
# --------------------------------------------------------------------------- #

PARTS = "simunovic1979/part_sizes.toml"
#: measurement noise σ of the kinematic replay: 0.1 mm per translation, 1 mrad per rotation (Fig. E-1's
#: resolutions are 0.525 mm and 0.98 mrad at an unstated pose; our R(n) from DRWDE is 0.1–0.2 mm, ~1 mrad)
REPLAY_SIGMA = np.r_[np.full(3, 0.1), np.full(3, 1e-3)]
#: prior of the recursive estimator around the nominal hole (as figures_unimate.PRIOR_STD)
REPLAY_PRIOR_STD = np.array([5.0, 5.0, 5.0, 0.02, 0.02, 0.02])


def kinematic_measurements(seed: int = 0, n_points: int = 150, *, radius: float | None = None,
                           clearance: float | None = None):
    """The experiment's sweep replayed kinematically: ``(z, R, model, b_true, b_nominal, x_hp)``.

    The peg poses of ``forceasm.sims.unimate.contact_pose_in_hole`` over ``tilt_range`` × ``azimuth_range``
    (exact two-point contact of the printed parts), the reference frame R at the 20th pose of the
    nominal hole, the true hole off by ``true_bias``, Gaussian noise ``REPLAY_SIGMA`` (seeded). The
    model uses ``radius``/``clearance`` (default: the printed parts).
    """
    from forceasm.sims import unimate as su

    tilt = np.linspace(*data.value(um.DATA_FILE, "tilt_range"), n_points)
    azimuth = np.linspace(*data.value(um.DATA_FILE, "azimuth_range"), n_points)
    T_H_P = su.contact_pose_in_hole(tilt, azimuth)
    R_mm, c = su.hole_geometry()
    model = B.TwoPointContactModel(R_mm if radius is None else radius, c if clearance is None else clearance)
    T_nominal_true = K.transform_from_x(np.asarray(data.value(um.DATA_FILE, "true_bias")))
    T_nominal_R = T_nominal_true @ T_H_P[19]          # R: the 20th peg pose, seen from the nominal hole
    b_true = K.x_from_transform(np.linalg.inv(T_nominal_true) @ T_nominal_R)   # = T_H_P[19]: R in the true hole
    b_nominal = K.x_from_transform(T_nominal_R)
    x_hp = K.x_from_transform(np.linalg.inv(T_H_P))
    rng = np.random.default_rng(seed)
    z = model.measure(b_true, x_hp) + rng.normal(size=x_hp.shape) * REPLAY_SIGMA
    return z, np.diag(REPLAY_SIGMA**2), model, b_true, b_nominal, x_hp


def innovation_means_3d(runs: int = 30, linearize: str = "previous") -> np.ndarray:
    """Per-run mean normalised innovation (points 21…150) of the 3-D recursive estimator on ``runs`` replays."""
    means = []
    for seed in range(runs):
        z, R, model, _, b_nominal, _ = kinematic_measurements(seed)
        est = B.recursive_estimator(z, R, model, b0=b_nominal, b0_cov=np.diag(REPLAY_PRIOR_STD**2),
                                    linearize=linearize, check_fit=None)
        means.append(est.nis[20:].mean())
    return np.array(means)


def innovation_mean_3d() -> float:
    """Mean normalised innovation of the thesis' 3-D EKF over 30 replays; App. F §2 expects k_h = 2."""
    return float(np.mean(innovation_means_3d()))


def listing_header_peg_radius() -> float:
    """Peg radius implied by LISTING's header, RDS (1 − CTRR), mm."""
    return float(data.value(PARTS, "listing_header_radius") * (1 - data.value(PARTS, "listing_header_clearance_ratio")))


def header_geometry_innovation_mean(runs: int = 10) -> float:
    """Median over runs of the mean normalised innovation when the estimator takes LISTING's header (R = 95.6055, c = 0.0154) on data of
    the printed parts (R = 95.25, c = 0.012): the statistic rejects the header geometry (expected 2)."""
    radius, clearance = data.value(PARTS, "listing_header_radius"), data.value(PARTS, "listing_header_clearance_ratio")
    means = []
    for seed in range(runs):
        z, R, model, _, b_nominal, _ = kinematic_measurements(seed, radius=radius, clearance=clearance)
        try:
            est = B.recursive_estimator(z, R, model, b0=b_nominal, b0_cov=np.diag(REPLAY_PRIOR_STD**2),
                                        linearize="previous", check_fit=None)
        except B.ContactModelError:   # the filter lost the contact altogether: the geometry is rejected too
            means.append(np.inf)
            continue
        means.append(est.nis[20:].mean())
    return float(np.median(means))
