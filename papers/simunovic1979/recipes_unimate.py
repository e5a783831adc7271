"""Zero-argument callables behind ``claims_unimate.toml`` (App. E, Fig. E-1 and the listings).

Each recomputes its number from the thesis' own data (``data/simunovic1979/unimate5000.toml``)
through :mod:`forceasm.unimate`; none returns a value typed in as the answer.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from forceasm import data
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
