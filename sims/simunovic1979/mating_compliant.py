"""Issue 26, deliverables 1-2: the Monte Carlo beliefs mated through a compliant hand, and the information curve.

- scenario: ``data/simunovic1979/mating_compliant.toml`` (the hand: Pham's Eq. 6.3 device scaled to the
  Ø188.2 mm peg, O at the tip or at the root; :mod:`forceasm.sims.mating`: ``compliant_wrist``,
  ``misaligned_trial``, ``predicted_outcome``) on the rigid mating's parts, contact and stroke
  (``mating.toml``);
- cells, beliefs study (:func:`belief_sweep`): each hand × belief of :data:`BELIEFS` (the rigid
  study's four and "drift-filter centre, nominal axis"); sampling: the seeds of each cell (``belief_cells``, all 200) of the Monte
  Carlo seeds for a compliant hand, every seed for the rigid hand's new belief (the rigid hand's
  other four are ``mating_trials.csv``); a lost estimate is not simulated (it counts as failed);
- cells, information study (:func:`information_sweep`): one per hand; sampling: a scrambled Halton
  design over the centre error |e0| (units of the radial clearance c), the axis error |δ| (units of
  c / stroke) and their azimuths, the same points for every hand;
- validity rule: the insertion studies' convergence in the step
  (:func:`sims.pham1979.insertion.run_cells`: a seeded 10 % of each cell re-run at half the steps,
  the cell re-run at halved steps while fewer than 95 % agree); every run counts;
- runner: :func:`sims.pham1979.insertion.run_cells` (cached under ``build/sims/insertion/``);
- tables: ``data/simunovic1979/results/mating_compliant_trials.csv``
  (``python -m forceasm sweep simunovic-mating-compliant``) and ``mating_information.csv``
  (``python -m forceasm sweep simunovic-mating-information``), each with its canaries.
"""

from __future__ import annotations

import math

import numpy as np

from forceasm import data
from forceasm.sims import insertion as ins
from forceasm.sims.mating import (COMPLIANT_FILE, HANDS, hand_settings, misaligned_trial, misalignment,
                                  predicted_outcome)
from sims.pham1979.insertion import DRAKE_TOLERANCE_WHY
from sims.registry import CanarySpec, Sweep
from sims.simunovic1979 import mating as rigid

BELIEFS_TABLE = "simunovic1979/results/mating_compliant_trials.csv"
INFORMATION_TABLE = "simunovic1979/results/mating_information.csv"
#: the belief issue 26 adds: the drift filter's mouth centre with the nominal hole's axis
NEW_BELIEF = "drift-filter centre, nominal axis"
#: every belief of the study: the rigid study's and the new one (name → estimators of centre and axis)
BELIEFS = {**rigid.BELIEFS, NEW_BELIEF: ("thesis EKF + drift (ours)", rigid.NOMINAL)}
LOST = rigid.LOST


def _c(name: str):
    return data.value(COMPLIANT_FILE, name)


def study_settings(hand: str) -> ins.SimSettings:
    """The settings of every run of these studies: :func:`forceasm.sims.mating.hand_settings` at this study's steps."""
    from dataclasses import replace

    return replace(hand_settings(hand), time_step_s=float(_c("time_step")), fine_time_step_s=float(_c("fine_time_step")))


def belief_errors(belief: str):
    """``(seed, centre error, axis error, lost)`` of every Monte Carlo seed for ``belief`` of :data:`BELIEFS`."""
    if belief not in BELIEFS:
        raise ValueError(f"belief must be one of {sorted(BELIEFS)}, got {belief!r}")
    if belief in rigid.BELIEFS:
        return rigid.belief_errors(belief)
    return rigid.estimator_errors(*BELIEFS[belief])


def belief_cells() -> list[tuple[str, str, int]]:
    """``(hand, belief, seeds)`` of the beliefs study (``mating_compliant.toml``, entry ``belief_cells``).

    >>> belief_cells()[0]
    ('compliant, O at the tip', 'nominal hole (no estimate)', 200)
    """
    cells = []
    for hand, belief, seeds in _c("belief_cells"):
        if hand not in HANDS or belief not in BELIEFS:
            raise ValueError(f"belief_cells: unknown hand or belief {(hand, belief)!r}")
        cells.append((hand, belief, int(seeds)))
    return cells


def _cell_name(hand: str, belief: str) -> str:
    return f"{hand} | {belief}"


def _belief_jobs(hand: str, belief: str, seeds: int, limit: int | None = None):
    """Rows (seed, errors; lost ones final) and the trials of one beliefs cell."""
    rows, trials, errors = [], [], []
    for seed, centre, axis, lost in belief_errors(belief)[:seeds]:
        known = np.isfinite(centre).all() and np.isfinite(axis).all()
        e0, delta = misalignment(centre, axis) if known else (np.full(2, np.nan), np.full(2, np.nan))
        row = {"hand": hand, "belief": belief, "seed": seed, "mouth_offset_mm": float(np.hypot(*e0)),
               "axis_error_mrad": 1e3 * float(np.hypot(*delta))}
        if lost:
            row |= {"outcome": LOST, "predicted": LOST}
        else:
            errors.append((e0, delta))
            trials.append((len(rows), misaligned_trial(e0, delta, hand, study_settings(hand),
                                                       label=f"{_cell_name(hand, belief)}#{seed}")))
        rows.append(row)
    if errors:  # one vectorised prediction for the cell
        predicted = predicted_outcome(np.array([e for e, _ in errors]), np.array([d for _, d in errors]), hand)
        for (i, _), outcome in zip(trials, predicted):
            rows[i]["predicted"] = str(outcome)
    if limit is not None:
        rows, trials = rows[:limit], [(i, t) for i, t in trials if i < limit]
    return rows, trials


def _result_columns(result, settings, refinement: int, half: str) -> dict:
    return {"outcome": result.outcome, "stopped_by": ins.stopped_by(result, settings.force_limit_N),
            "depth_mm": round(1e3 * result.depth_m, 6), "peak_force_N": round(result.peak_force_N, 6),
            "final_tilt_mrad": round(1e3 * result.final_tilt_rad, 6), "simulated_s": round(result.simulated_s, 6),
            "refinement": refinement, "outcome_half": half}


def _run_study(cells: list[tuple[str, list, list]], executor, progress: bool):
    """``cells``: ``(name, hand, [(row index, trial)])``; the results per cell under the convergence rule."""
    from types import SimpleNamespace

    from sims.pham1979 import insertion as study

    names = [SimpleNamespace(name=name) for name, _, _ in cells]
    trials = [[t for _, t in jobs] for _, _, jobs in cells]
    settings = [[study_settings(hand)] * len(jobs) for _, hand, jobs in cells]
    return study.run_cells(names, trials, settings, executor=executor, progress=progress)


def belief_sweep(*, executor=None, limit: int | None = None, progress: bool = False):
    """Every cell of :func:`belief_cells`, one row per seed (``limit``: the first rows of each cell)."""
    import pandas as pd

    built = [(hand, belief, *_belief_jobs(hand, belief, seeds, limit)) for hand, belief, seeds in belief_cells()]
    done = _run_study([(_cell_name(h, b), h, jobs) for h, b, _, jobs in built], executor, progress)
    out = []
    for (hand, belief, rows, jobs), (results, half, refinement) in zip(built, done):
        at = ins.halved_steps(study_settings(hand), refinement)
        for j, ((i, _), result) in enumerate(zip(jobs, results)):
            rows[i] |= _result_columns(result, at, refinement, half.get(j, ""))
        for row in rows:
            row.setdefault("refinement", refinement)
        out += rows
    return pd.DataFrame(out)


def information_design(n: int) -> np.ndarray:
    """The first ``n`` points of the information study's design: rows ``(|e0| / c, |δ| L / c, azimuth of e0, azimuth of δ − that)``.

    >>> d = information_design(4)
    >>> d.shape, bool((d[:, 0] <= 2).all() and (d[:, 1] <= 3).all())
    ((4, 4), True)
    """
    from scipy.stats import qmc

    points = qmc.Halton(d=4, scramble=True, seed=int(_c("information_seed"))).random(n)
    (u0, u1), (v0, v1) = _c("information_centre_range"), _c("information_axis_range")
    return np.column_stack([u0 + (u1 - u0) * points[:, 0], v0 + (v1 - v0) * points[:, 1],
                            2 * math.pi * points[:, 2], 2 * math.pi * points[:, 3]])


def clearance_units() -> tuple[float, float]:
    """The radial clearance c (mm) and the axis error of one unit, c over the stroke (rad)."""
    settings = rigid.settings_from_data()
    from forceasm.sims.mating import _parts_m

    peg, _, clearance = _parts_m()
    depth = max(settings.target_depth_fraction * peg, settings.min_target_depth_m)
    return 0.5e3 * clearance, 0.5 * clearance / depth


def design_errors(point) -> tuple[np.ndarray, np.ndarray]:
    """``(e0 in mm, δ in rad)`` in the true hole's lateral plane of one design point."""
    u, v, phi, psi = point
    c_mm, unit = clearance_units()
    e0 = u * c_mm * np.array([math.cos(phi), math.sin(phi)])
    delta = v * unit * np.array([math.cos(phi + psi), math.sin(phi + psi)])
    return e0, delta


def _information_jobs(hand: str, n: int):
    rows, trials = [], []
    errors = [design_errors(point) for point in information_design(n)]
    predicted = predicted_outcome(np.array([e for e, _ in errors]), np.array([d for _, d in errors]), hand)
    for i, (point, (e0, delta)) in enumerate(zip(information_design(n), errors)):
        rows.append({"hand": hand, "index": i, "centre_error_c": float(point[0]), "axis_error_c": float(point[1]),
                     "e0_x_mm": float(e0[0]), "e0_y_mm": float(e0[1]), "delta_x_rad": float(delta[0]),
                     "delta_y_rad": float(delta[1]), "predicted": str(predicted[i])})
        trials.append((i, misaligned_trial(e0, delta, hand, study_settings(hand), label=f"information | {hand}#{i}")))
    return rows, trials


def information_sweep(*, executor=None, limit: int | None = None, progress: bool = False):
    """The information study: each hand over the first ``information_runs`` points of the design."""
    import pandas as pd

    built = [(hand, *_information_jobs(hand, int(n) if limit is None else min(int(n), limit)))
             for hand, n in zip(HANDS, _c("information_runs")) if int(n) > 0]
    done = _run_study([(f"information | {hand}", hand, jobs) for hand, _, jobs in built], executor, progress)
    out = []
    for (hand, rows, jobs), (results, half, refinement) in zip(built, done):
        at = ins.halved_steps(study_settings(hand), refinement)
        for j, ((i, _), result) in enumerate(zip(jobs, results)):
            rows[i] |= _result_columns(result, at, refinement, half.get(j, ""))
        out += rows
    return pd.DataFrame(out)


def replay_belief_row(key: dict) -> dict:
    """Canary of the beliefs table: seed ``key["seed"]`` of ``key["belief"]`` through ``key["hand"]`` at its refinement."""
    rows, trials = _belief_jobs(key["hand"], key["belief"], 200)
    found = [i for i, row in enumerate(rows) if row["seed"] == int(key["seed"])]
    if not found:
        raise ValueError(f"seed {key['seed']} is not in the Monte Carlo table for {key['belief']!r}")
    row = rows[found[0]]
    trial = dict(trials).get(found[0])
    if trial is None:
        return {"outcome": LOST, "predicted": LOST, "peak_force_N": math.nan, "depth_mm": math.nan}
    at = ins.halved_steps(study_settings(key["hand"]), int(key["refinement"]))
    return {"predicted": row["predicted"], **_result_columns(ins.run_trial(trial, at), at, int(key["refinement"]), "")}


def replay_information_row(key: dict) -> dict:
    """Canary of the information table: design point ``key["index"]`` through ``key["hand"]`` at its refinement."""
    index = int(key["index"])
    rows, trials = _information_jobs(key["hand"], index + 1)
    at = ins.halved_steps(study_settings(key["hand"]), int(key["refinement"]))
    return {"predicted": rows[index]["predicted"],
            **_result_columns(ins.run_trial(trials[index][1], at), at, int(key["refinement"]), "")}


_COLUMNS = ("outcome", "predicted", "peak_force_N", "depth_mm")
BELIEF_CANARIES = CanarySpec("sims.simunovic1979.mating_compliant:replay_belief_row",
                             ("hand", "belief", "seed", "refinement"), _COLUMNS, 1e-6, DRAKE_TOLERANCE_WHY,
                             cost=lambda t: t["outcome"].eq(LOST) * 0
                             + t["simulated_s"].fillna(0) * 2.0 ** t["refinement"].fillna(0))
INFORMATION_CANARIES = CanarySpec("sims.simunovic1979.mating_compliant:replay_information_row",
                                  ("hand", "index", "refinement"), _COLUMNS, 1e-6, DRAKE_TOLERANCE_WHY,
                                  cost=lambda t: t["simulated_s"] * 2.0 ** t["refinement"])


def _run_beliefs(job) -> None:
    table = belief_sweep(executor=job.executor, limit=job.limit, progress=True)
    job.write(BELIEFS_TABLE, table, engine=ins.engine_version(), canaries=BELIEF_CANARIES)
    print(table.groupby(["hand", "belief"]).outcome.value_counts().unstack(fill_value=0).to_string())


def _run_information(job) -> None:
    table = information_sweep(executor=job.executor, limit=job.limit, progress=True)
    job.write(INFORMATION_TABLE, table, engine=ins.engine_version(), canaries=INFORMATION_CANARIES)
    agree = (table.outcome == "inserted") == (table.predicted == "inserted")
    print("success as predicted:", agree.groupby(table.hand).agg(["sum", "size"]).to_string())


SWEEPS = (
    Sweep("simunovic-mating-compliant", "issue 26: the Monte Carlo beliefs mated through Pham's device scaled to the "
          "big peg (O at the tip, at the root), and the new belief rigidly -> data/simunovic1979/results/",
          lambda _: f"{len(belief_cells())} (hand, belief) cells, {sum(n for _, _, n in belief_cells())} seeds "
          "(lost estimates not simulated; 10 % re-run at half the steps)",
          _run_beliefs, uses_executor=True, takes_limit=True),
    Sweep("simunovic-mating-information", "issue 26: the information curve, Drake runs spanning the belief errors "
          "through each hand -> data/simunovic1979/results/",
          lambda _: " + ".join(str(int(n)) for n in _c("information_runs")) + " design points (rigid, tip, root; "
          "10 % re-run at half the steps)", _run_information, uses_executor=True, takes_limit=True),
)
