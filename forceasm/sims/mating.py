"""The mating Simunovic's estimate is for: the big peg inserted in Drake after the correction (Ch. II §1, §4).

"The error in relative position must be estimated and corrected" (Ch. II §1), but the
experiment stopped at the estimate: "the estimation procedure and the correction of the
position error necessary to complete the assembly task were not implemented on-line"
(Ch. II §4). Here each seed of the Monte Carlo (:mod:`papers.simunovic1979.montecarlo_unimate`,
table ``data/simunovic1979/results/unimate_montecarlo.csv``) ends with the robot placing the
peg on the hole it believes in — the estimate, or the nominal hole it started from — and
pushing it in along the believed axis. The residual error of that belief (hole-mouth centre
and axis) becomes the misalignment of a :class:`forceasm.sims.insertion.Trial` of the thesis' parts
(Ø188.2 mm peg, Ø190.5 mm hole, App. E §2) held rigidly by the hand (App. E §3: the gripper
frame coincides with the peg's), run by :func:`forceasm.sims.insertion.run_trial`. Every chosen value
is in ``data/simunovic1979/mating.toml``.

``python -m forceasm sweep simunovic-mating`` writes ``data/simunovic1979/results/mating_trials.csv``;
the claims (``unimate-mating-*``) read it back and are stale when :func:`sweep_hash` changed.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache

import numpy as np

from forceasm import data
from forceasm.sims import insertion as ins

DATA_FILE = "simunovic1979/mating.toml"
TABLE = "simunovic1979/results/mating_trials.csv"
#: the outcome of a seed whose estimate was lost (not simulated: the robot knows and does not mate)
LOST = "estimate lost"
#: the beliefs the robot mates with: name → (estimator whose final hole-mouth centre it uses, the one whose axis)
#: (rows of the Monte Carlo table; the reasons are in ``mating.toml``, entry ``beliefs``)
NOMINAL = "nominal hole (no estimate)"
BELIEFS = {
    "thesis EKF": ("thesis EKF", "thesis EKF"),
    "thesis EKF centre, nominal axis": ("thesis EKF", NOMINAL),
    "thesis EKF + drift (ours)": ("thesis EKF + drift (ours)", "thesis EKF + drift (ours)"),
    NOMINAL: (NOMINAL, NOMINAL),
}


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
    from papers.simunovic1979 import montecarlo_unimate as mc

    return mc._sweep_poses()[19][:3, :3]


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
    """
    R_H_R = _R_H_R()
    centre = np.asarray(centre_error_mm, dtype=float).reshape(3)
    a2, a3 = np.asarray(axis_error, dtype=float).reshape(2)
    axis_in_R = R_H_R[0]  # e1ᴴ in R
    a1 = -(axis_in_R[1] * a2 + axis_in_R[2] * a3) / axis_in_R[0]
    centre_H, delta_H = R_H_R @ centre, R_H_R @ np.array([a1, a2, a3])
    return centre_H[[2, 1]], delta_H[[2, 1]]


def mating_trial(centre_error_mm, axis_error, settings: ins.SimSettings | None = None, *,
                 label: str = "") -> ins.Trial:
    """The rigid-mount :class:`~forceasm.sims.insertion.Trial` of a belief whose error is ``(centre_error_mm, axis_error)``.

    The robot puts the tip centre on the believed mouth centre (offset e0 from the true
    axis), the peg axis on the believed axis (tilted by δ: the peg's upper end leans
    towards −δ) and pushes along it, so at the target depth L the tip is at e0 + L δ.
    :func:`forceasm.sims.insertion.run_trial` drives the peg along the true axis instead; started
    from that end offset its stroke meets the same two fit conditions (tip and mouth
    crossing within the clearance), so it decides the same outcome for a rigid peg in a
    straight bore.

    >>> t = mating_trial([0.0, 0.3, 0.0], [0.0, 0.0])
    >>> round(math.hypot(*t.lateral_error_m) * 1e3, 3), t.tilt_rad, t.wrist is None
    (0.299, 0.0, True)
    """
    from forceasm.sims import unimate as su

    settings = settings_from_data() if settings is None else settings
    e0_mm, delta = misalignment(centre_error_mm, axis_error)
    tilt = float(math.hypot(*delta))
    peg = 1e-3 * float(data.value(su.DATA_FILE, "peg_diameter"))
    trial = ins.Trial(peg_diameter_m=peg, peg_length_m=1e-3 * float(data.value(su.DATA_FILE, "peg_length")),
                      diametral_clearance_m=1e-3 * float(data.value(su.DATA_FILE, "hole_diameter")) - peg,
                      lateral_error_m=(0.0, 0.0), tilt_rad=tilt,
                      tilt_azimuth_rad=float(math.atan2(-delta[1], -delta[0])) if tilt else 0.0,
                      friction=float(_p("friction")), compliance_offset_m=float(_p("compliance_offset")),
                      wrist=None, label=label)
    end = 1e-3 * e0_mm + ins.target_depth_m(trial, settings) * delta
    return replace(trial, lateral_error_m=(float(end[0]), float(end[1])))


def run_mating(trial: ins.Trial, settings: ins.SimSettings | None = None) -> ins.TrialResult:
    """:func:`forceasm.sims.insertion.run_trial`, also for a peg that goes in without touching the hole.

    ``run_trial`` takes the insertion time from the first contact and raises ``TypeError``
    when a peg reaches the target depth without any (the compliant-wrist trials always
    touch the chamfer; a rigid peg inside the clearance need not). Its code is hashed as
    the Pham sweep's model, so the case is handled here: such a run is ``inserted``, valid,
    with no contact force or penetration.
    """
    settings = settings_from_data() if settings is None else settings
    try:
        return ins.run_trial(trial, settings)
    except TypeError as exc:
        if "NoneType" not in str(exc):
            raise
    depth = ins.target_depth_m(trial, settings)
    return ins.TrialResult(trial=trial, outcome="inserted", valid=True, depth_m=depth, target_depth_m=depth,
                           peak_force_N=0.0, peak_impact_force_N=0.0, insertion_time_s=math.nan,
                           max_penetration_m=0.0, max_penetration_bore_m=0.0, max_penetration_chamfer_m=0.0,
                           deepest_contact=("", math.nan, math.nan), final_tilt_rad=trial.tilt_rad,
                           simulated_s=math.nan, wall_seconds=math.nan, max_penetration_decided_m=0.0)


def _run_one(args) -> ins.TrialResult:
    return run_mating(*args)


def _cache_path(trial: ins.Trial, settings: ins.SimSettings):
    """Where :func:`sweep` keeps a trial's result (``build/sims/mating/``), keyed by trial, settings and model."""
    import hashlib

    from forceasm import BUILD

    key = hashlib.sha256(repr((trial, settings, ins.model_hash())).encode()).hexdigest()[:24]
    return BUILD / "sims" / "mating" / f"{key}.pkl"


def belief_errors(belief: str) -> list[tuple[int, np.ndarray, np.ndarray, bool]]:
    """``(seed, centre error, axis error, lost)`` of every Monte Carlo seed for the final ``belief`` of :data:`BELIEFS`.

    ``lost`` when an estimate it uses was lost (:data:`papers.simunovic1979.montecarlo_unimate.LOST`).
    """
    from papers.simunovic1979 import montecarlo_unimate as mc

    if belief not in BELIEFS:
        raise ValueError(f"belief must be one of {sorted(BELIEFS)}, got {belief!r}")
    table = mc.runs_table()
    centre_from, axis_from = (table[table.estimator == name].set_index("seed").sort_index() for name in BELIEFS[belief])
    seeds = centre_from.index.intersection(axis_from.index)
    centre = centre_from.loc[seeds, list(mc.COMPONENTS[:3])].to_numpy()
    axis = axis_from.loc[seeds, list(mc.COMPONENTS[3:])].to_numpy()
    lost = ~(centre_from.loc[seeds, "valid"].to_numpy() & axis_from.loc[seeds, "valid"].to_numpy())
    return [(int(s), c, a, bool(x)) for s, c, a, x in zip(seeds, centre, axis, lost)]


@lru_cache(maxsize=1)
def sweep_hash() -> str:
    """:func:`forceasm.sims.insertion.model_hash` extended by this module's code, its data and the Monte Carlo table."""
    import hashlib
    from pathlib import Path

    from forceasm.sims import sweeps

    digest = hashlib.sha256(ins.model_hash().encode())
    digest.update(sweeps.code_digest(Path(__file__).read_text(encoding="utf-8")).encode())
    digest.update(repr(sorted(data.load(DATA_FILE).items())).encode())
    digest.update((data.DATA / "simunovic1979" / "results" / "unimate_montecarlo.csv").read_bytes())
    return digest.hexdigest()[:16]


def sweep(*, runs: int | None = None, executor=None):
    """Mate every seed for each belief of :data:`BELIEFS` (lost estimates are not simulated); one row per seed.

    Runs over the penetration bound are flagged ``valid = False`` and not counted. Results are
    cached under ``build/sims/mating/``, so an interrupted sweep resumes.
    """
    from forceasm.sims import sweeps

    import pandas as pd

    runs = int(_p("runs")) if runs is None else runs
    settings = settings_from_data()
    jobs, rows = [], []
    for belief in BELIEFS:
        for seed, centre, axis, lost in belief_errors(belief)[:runs]:
            e0, delta = misalignment(centre, axis)
            row = {"belief": belief, "seed": seed, "mouth_offset_mm": float(np.hypot(*e0)),
                   "axis_error_mrad": 1e3 * float(np.hypot(*delta))}
            if lost:
                row |= {"outcome": LOST, "valid": True}
            else:
                jobs.append((len(rows), mating_trial(centre, axis, settings, label=f"{belief}#{seed}")))
            rows.append(row)
    paths = [_cache_path(t, settings) for _, t in jobs]
    results = sweeps.run_cached(_run_one, [(t, settings) for _, t in jobs], paths, executor=executor)
    for (i, trial), result in zip(jobs, results):
        rows[i] |= {"end_offset_mm": 1e3 * float(np.hypot(*trial.lateral_error_m)), "outcome": result.outcome,
                    "valid": result.valid, "depth_mm": 1e3 * result.depth_m, "peak_force_N": result.peak_force_N,
                    "max_penetration_um": 1e6 * result.max_penetration_decided_m}
    return pd.DataFrame(rows)
