"""The mating Simunovic's estimate is for: the big peg inserted in Drake after the correction (Ch. II §1, §4).

"The error in relative position must be estimated and corrected" (Ch. II §1), but the
experiment stopped at the estimate: "the estimation procedure and the correction of the
position error necessary to complete the assembly task were not implemented on-line"
(Ch. II §4). Here each seed of the Monte Carlo (:mod:`forceasm.sims.unimate_montecarlo`,
table ``data/simunovic1979/results/unimate_montecarlo.csv``) ends with the robot placing the
peg on the hole it believes in — the estimate, or the nominal hole it started from — and
pushing it in along the believed axis. The residual error of that belief (hole-mouth centre
and axis) becomes the misalignment of a :class:`forceasm.sims.insertion.Trial` of the thesis' parts
(Ø188.2 mm peg, Ø190.5 mm hole, App. E §2) held rigidly by the hand (App. E §3: the gripper
frame coincides with the peg's), run by :func:`forceasm.sims.insertion.run_trial`. Every chosen value
is in ``data/simunovic1979/mating.toml``.

This module is the model (the belief's misalignment, the trial, its run); the study over
the Monte Carlo seeds is the checkout's ``sims/simunovic1979/mating.py``:
``python -m forceasm sweep simunovic-mating`` writes ``data/simunovic1979/results/mating_trials.csv``,
which the claims (``unimate-mating-*``) read back.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache

import numpy as np

from forceasm import data
from forceasm.validation import as_array
from forceasm.sims import insertion as ins

DATA_FILE = "simunovic1979/mating.toml"


def _p(name: str):
    return data.value(DATA_FILE, name)


def settings_from_data() -> ins.SimSettings:
    """:class:`forceasm.sims.insertion.SimSettings` of ``mating.toml``, the rest from the Pham insertion data.

    >>> s = settings_from_data()
    >>> s.chamfer_width_m, s.force_limit_N, s.n_segments
    (0.0005, 200.0, 32)
    """
    d = data.load(DATA_FILE)
    return replace(
        ins.settings_from_data(),
        time_step_s=d["time_step"], fine_time_step_s=d["fine_time_step"], refine_fraction=d["refine_fraction"],
        refine_window_s=d["refine_window"], contact_stiffness_N_per_m=d["contact_stiffness"],
        hunt_crossley_dissipation_s_per_m=d["hunt_crossley_dissipation"],
        stiction_tolerance_m_per_s=d["stiction_tolerance"], approach_speed_m_per_s=d["approach_speed"],
        start_gap_m=d["start_gap"], n_segments=int(d["hole_segments"]), wall_thickness_m=d["hole_wall_thickness"],
        chamfer_width_m=d["chamfer_width"], force_limit_N=d["force_limit"],
        force_filter_time_s=d["force_filter_time"], target_depth_fraction=d["target_depth_fraction"],
        min_target_depth_m=d["min_target_depth"], overtravel_m=d["overtravel"],
        penetration_fraction=d["penetration_fraction"], peg_density_kg_per_m3=d["peg_density"],
        platform_mass_kg=d["platform_mass"], platform_radius_m=d["platform_radius"],
        flange_mass_kg=d["flange_mass"], flange_pd_gains=tuple(d["flange_pd_gains"]),
        trace_period_s=d["trace_period"], initial_pose="rest")


@lru_cache(maxsize=1)
def _R_H_R() -> np.ndarray:
    """Rotation of the reference frame R (the peg at the 20th point of the sweep) in the hole frame H."""
    from forceasm.sims.unimate_montecarlo import sweep_poses

    return sweep_poses()[19][:3, :3]


def misalignment(centre_error_mm, axis_error) -> tuple[np.ndarray, np.ndarray]:
    """The believed hole's error in the true hole's lateral plane: ``(mouth offset e0 in mm, axis tilt δ in rad)``.

    ``centre_error_mm`` (3,) and ``axis_error`` (2,) are the estimate minus the truth of the
    hole-mouth centre and of the axis' e2, e3 components, in R (the columns of the Monte
    Carlo table). The axis' e1 component follows from δ ⊥ axis (first order). Both results
    are 2-vectors in the lateral basis (x, y) = (e3ᴴ, e2ᴴ), which with z = −e1ᴴ (up, out of
    the hole) is the right-handed frame of :mod:`forceasm.sims.insertion`.

    >>> e0, delta = misalignment([0.0, 0.0, 0.0], [0.0, 0.0])
    >>> e0.tolist(), delta.tolist()
    ([0.0, 0.0], [0.0, 0.0])
    >>> misalignment([0.0, 0.0], [0.0, 0.0])
    Traceback (most recent call last):
    ...
    ValueError: centre_error_mm must have shape (3,), got (2,)
    """
    centre = as_array(centre_error_mm, "centre_error_mm", (3,))
    a2, a3 = as_array(axis_error, "axis_error", (2,))
    R_H_R = _R_H_R()
    axis_in_R = R_H_R[0]  # e1ᴴ in R
    a1 = -(axis_in_R[1] * a2 + axis_in_R[2] * a3) / axis_in_R[0]
    centre_H, delta_H = R_H_R @ centre, R_H_R @ np.array([a1, a2, a3])
    return centre_H[[2, 1]], delta_H[[2, 1]]


#: The hands a belief is mated through (``mating_compliant.toml``, entry ``hand_names``).
HANDS = ("rigid", "compliant, O at the tip", "compliant, O at the root")
COMPLIANT_FILE = "simunovic1979/mating_compliant.toml"


def _c(name: str):
    return data.value(COMPLIANT_FILE, name)


def _parts_m() -> tuple[float, float, float]:
    """Peg diameter, peg length and diametral clearance of the big parts (m, App. E §2)."""
    from forceasm.sims import unimate as su

    peg = 1e-3 * float(data.value(su.DATA_FILE, "peg_diameter"))
    return (peg, 1e-3 * float(data.value(su.DATA_FILE, "peg_length")),
            1e-3 * float(data.value(su.DATA_FILE, "hole_diameter")) - peg)


def hand_stiffness() -> tuple[float, float]:
    """Lateral (N/m) and tilt (N·m/rad) stiffness about O of the compliant hand (``mating_compliant.toml``).

    The lateral stiffness is that of :func:`forceasm.wrist.design`'s rule: the centring force at
    the widest offset the mouth catches (radial clearance plus chamfer) is ``hand_centring_share``
    of the force limit; the tilt stiffness is Eq. 6.3's ``K_x h²/3`` at Pham's h/b.

    >>> [round(v, 1) for v in hand_stiffness()]
    [12121.2, 122.6]
    """
    peg, _, clearance = _parts_m()
    settings = settings_from_data()
    lateral = float(_c("hand_centring_share")) * settings.force_limit_N / (0.5 * clearance + settings.chamfer_width_m)
    b = float(_c("hand_b_over_peg_diameter")) * peg
    h = float(_c("hand_h_over_b")) * b
    return lateral, lateral * h * h / 3.0


def compliant_wrist() -> ins.WristDesign:
    """Pham's Fig. 6.5 device scaled to the Ø188.2 mm peg (Eq. 6.3 inverted by :func:`forceasm.sims.insertion.wrist_for_stiffness`).

    >>> w = compliant_wrist()
    >>> round(w.b_m * 1e3, 1), round(w.h_m * 1e3, 1), round(w.ram_stiffness_N_per_m)
    (150.6, 174.2, 9449)
    """
    peg, _, _ = _parts_m()
    lateral, tilt = hand_stiffness()
    return ins.wrist_for_stiffness(lateral, tilt, float(_c("hand_b_over_peg_diameter")) * peg,
                                   float(_c("hand_ram_damping_ratio")))


def hand_centre_height(hand: str) -> float | None:
    """Height of the compliance centre O above the tip (m) of ``hand`` in :data:`HANDS`; ``None`` for the rigid hand.

    >>> hand_centre_height("compliant, O at the tip"), hand_centre_height("compliant, O at the root")
    (0.0, 0.15)
    """
    if hand not in HANDS:
        raise ValueError(f"hand must be one of {HANDS}, got {hand!r}")
    if hand == HANDS[0]:
        return None
    return float(_c("hand_centre_heights")[HANDS.index(hand) - 1])


def hand_settings(hand: str) -> ins.SimSettings:
    """:func:`settings_from_data`, with the compliant hands' initial pose (``hand_initial_pose``)."""
    settings = settings_from_data()
    return settings if hand_centre_height(hand) is None else replace(settings, initial_pose=str(_c("hand_initial_pose")))


def misaligned_trial(e0_mm, delta, hand: str = "rigid", settings: ins.SimSettings | None = None, *,
                     label: str = "") -> ins.Trial:
    """The :class:`~forceasm.sims.insertion.Trial` of a belief whose error in the true hole's lateral plane is ``(e0_mm, delta)``.

    ``e0_mm`` (2,) is the believed mouth centre's offset (mm) and ``delta`` (2,) the believed
    axis' tilt (rad), as :func:`misalignment` returns them. The robot puts the tip centre on the
    believed mouth centre and the peg axis on the believed axis (the peg's upper end leans
    towards −δ). The rigid hand's trial starts from the tip offset its stroke along the
    believed axis reaches at the target depth L, ``e0 + L δ`` (:func:`mating_trial`); a
    compliant hand's starts from ``e0`` with the tilt δ and is driven along the believed
    axis (``Trial.stroke = "peg"``, ``mating_compliant.toml`` entry ``compliant_stroke``).

    >>> t = misaligned_trial([1.0, 0.0], [0.0, 0.01], "compliant, O at the tip")
    >>> round(t.lateral_error_m[0] * 1e3, 3), round(t.tilt_rad, 3), t.compliance_offset_m, t.wrist is None, t.stroke
    (1.0, 0.01, 0.0, False, 'peg')
    >>> round(misaligned_trial([1.0, 0.0], [0.0, 0.01]).lateral_error_m[1] * 1e3, 3)   # rigid: e0 + L delta
    0.376
    """
    e0_mm = as_array(e0_mm, "e0_mm", (2,))
    delta = as_array(delta, "delta", (2,))
    height = hand_centre_height(hand)
    settings = hand_settings(hand) if settings is None else settings
    tilt = float(math.hypot(*delta))
    peg, length, clearance = _parts_m()
    trial = ins.Trial(peg_diameter_m=peg, peg_length_m=length, diametral_clearance_m=clearance,
                      lateral_error_m=(0.0, 0.0), tilt_rad=tilt,
                      tilt_azimuth_rad=float(math.atan2(-delta[1], -delta[0])) if tilt else 0.0,
                      friction=float(_p("friction")),
                      compliance_offset_m=float(_p("compliance_offset")) if height is None else height,
                      wrist=None if height is None else compliant_wrist(), label=label)
    if height is None:
        end = 1e-3 * e0_mm + ins.target_depth_m(trial, settings) * delta
        return replace(trial, lateral_error_m=(float(end[0]), float(end[1])))
    return replace(trial, lateral_error_m=(float(e0_mm[0]) * 1e-3, float(e0_mm[1]) * 1e-3),
                   stroke=str(_c("compliant_stroke")))


def mating_trial(centre_error_mm, axis_error, settings: ins.SimSettings | None = None, *,
                 label: str = "", hand: str = "rigid") -> ins.Trial:
    """The :class:`~forceasm.sims.insertion.Trial` of a belief whose error is ``(centre_error_mm, axis_error)``, through ``hand``.

    The robot puts the tip centre on the believed mouth centre (offset e0 from the true
    axis), the peg axis on the believed axis (tilted by δ: the peg's upper end leans
    towards −δ) and pushes along it, so at the target depth L the tip is at e0 + L δ.
    :func:`forceasm.sims.insertion.run_trial` drives the peg along the true axis instead; started
    from that end offset its stroke meets the same two fit conditions (tip and mouth
    crossing within the clearance), so it decides the same outcome for a rigid peg in a
    straight bore. A compliant ``hand`` of :data:`HANDS`: :func:`misaligned_trial`.

    >>> t = mating_trial([0.0, 0.3, 0.0], [0.0, 0.0])
    >>> round(math.hypot(*t.lateral_error_m) * 1e3, 3), t.tilt_rad, t.wrist is None
    (0.299, 0.0, True)
    """
    e0_mm, delta = misalignment(centre_error_mm, axis_error)
    return misaligned_trial(e0_mm, delta, hand, settings, label=label)


def fit_test(e0_mm, delta) -> np.ndarray:
    """The rigid hand's predicted outcome: ``inserted`` iff the tip at the mouth and at the target depth clear the bore.

    Otherwise ``missed`` when the tip lands beyond the chamfer, else ``jammed`` (it stops on
    the edge break). Vectorised over rows of ``e0_mm`` (…, 2, mm) and ``delta`` (…, 2, rad).

    >>> fit_test([[0.5, 0.0], [0.5, 0.0], [2.0, 0.0]], [[0.0, 0.0], [0.03, 0.0], [0.0, 0.0]]).tolist()
    ['inserted', 'jammed', 'missed']
    """
    e0 = 1e-3 * as_array(e0_mm, "e0_mm", (..., 2))
    delta = as_array(delta, "delta", (..., 2))
    peg, length, clearance = _parts_m()
    settings = settings_from_data()
    depth = max(settings.target_depth_fraction * peg, settings.min_target_depth_m)
    mouth, end = np.linalg.norm(e0, axis=-1), np.linalg.norm(e0 + depth * delta, axis=-1)
    fits = np.maximum(mouth, end) < 0.5 * clearance
    beyond = np.maximum(mouth, end) >= 0.5 * clearance + settings.chamfer_width_m
    return np.where(fits, "inserted", np.where(beyond, "missed", "jammed"))


def predicted_outcome(e0_mm, delta, hand: str) -> np.ndarray:
    """The quasi-static prediction of a belief error's mating through ``hand`` (vectorised over rows).

    Rigid: :func:`fit_test`. Compliant: :func:`forceasm.compliant_insertion.predict_outcome`
    (planar) with the device's stiffness about O, the lateral error ``|e0|`` and the whole tilt
    ``|δ|`` leaning towards the axis when the upper end's lean (−δ) has a component against e0,
    away otherwise — the plane of the offset, in which the chamfer crossing and the two-point
    contacts happen (a 3-D tilt across it is not modelled).

    >>> predicted_outcome([[0.5, 0.0], [1.6, 0.0], [2.0, 0.0]], np.zeros((3, 2)), "compliant, O at the tip").tolist()
    ['inserted', 'inserted', 'missed']
    """
    if hand == HANDS[0]:
        return fit_test(e0_mm, delta)
    from forceasm.compliant_insertion import predict_outcome

    height = hand_centre_height(hand)
    e0 = 1e-3 * as_array(e0_mm, "e0_mm", (..., 2))
    delta = as_array(delta, "delta", (..., 2))
    peg, _, clearance = _parts_m()
    settings = settings_from_data()
    lateral, tilt_stiffness = hand_stiffness()
    lean = -delta  # the upper end leans towards −δ
    towards = np.einsum("...i,...i->...", lean, e0) < 0
    common = dict(peg_diameter=peg, diametral_clearance=clearance, chamfer_width=settings.chamfer_width_m,
                  lateral_stiffness=lateral, angular_stiffness=tilt_stiffness, centre_height=height,
                  lateral_error=np.linalg.norm(e0, axis=-1), tilt=np.linalg.norm(delta, axis=-1),
                  mu=float(_p("friction")), force_limit=settings.force_limit_N,
                  target_depth=max(settings.target_depth_fraction * peg, settings.min_target_depth_m))
    out = np.empty(towards.shape, dtype=object)
    for direction, mask in (("towards", towards), ("away", ~towards)):
        if mask.any():
            part = {k: v[mask] if isinstance(v, np.ndarray) and v.shape == mask.shape else v for k, v in common.items()}
            out[mask] = np.asarray(predict_outcome(tilt_direction=direction, **part)).reshape(-1)
    return out.astype(str)


def run_mating(trial: ins.Trial, settings: ins.SimSettings | None = None) -> ins.TrialResult:
    """:func:`forceasm.sims.insertion.run_trial` of a mating trial at the settings of ``mating.toml``.

    A rigid peg inside the clearance may reach the target depth without touching the hole:
    that run is ``inserted``, valid, with no contact force and a NaN insertion time.
    """
    return ins.run_trial(trial, settings_from_data() if settings is None else settings)
