"""Claims and figure data of the compliant mating and the information curve (issue 26, deliverables 1-2).

The Drake runs are the committed tables of ``sims/simunovic1979/mating_compliant.py``
(``python -m forceasm sweep simunovic-mating-compliant`` and ``simunovic-mating-information``). The
accuracy each hand needs is the quasi-static prediction (:func:`forceasm.sims.mating.predicted_outcome`:
the fit test for the rigid hand, :func:`forceasm.compliant_insertion.predict_outcome` for the compliant
ones) integrated over Gaussian belief errors; the Drake runs spanning the errors say how far that
prediction holds (:func:`agreement`). The Cramér–Rao bound of the thesis' sweep after its first n
points (:func:`crb_covariance`) turns an accuracy into a number of contact points.
"""

from __future__ import annotations

from functools import lru_cache, partial

import numpy as np

from forceasm import data
from forceasm.ledger import MIN_TRIALS, StaleResults, SuccessRate
from forceasm.results import committed_table

TIP, ROOT, RIGID = "compliant, O at the tip", "compliant, O at the root", "rigid"
KINDS = ("centre", "axis", "crb")
#: accuracy levels at which the success probability is integrated: per-axis σ in units of c (centre),
#: c / stroke (axis) or the CRB of the whole sweep (crb)
LEVELS = {"centre": np.linspace(0.05, 1.0, 39), "axis": np.linspace(0.05, 1.5, 30), "crb": np.geomspace(0.5, 30, 31)}


def _c(name: str):
    from forceasm.sims.mating import COMPLIANT_FILE

    return data.value(COMPLIANT_FILE, name)


@lru_cache(maxsize=1)
def belief_table():
    """The committed beliefs table (:class:`~forceasm.ledger.StaleResults` when missing)."""
    from sims.simunovic1979 import mating_compliant

    return committed_table(data.DATA / mating_compliant.BELIEFS_TABLE)[1]


@lru_cache(maxsize=1)
def information_table():
    """The committed information table (:class:`~forceasm.ledger.StaleResults` when missing)."""
    from sims.simunovic1979 import mating_compliant

    return committed_table(data.DATA / mating_compliant.INFORMATION_TABLE)[1]


def mated(hand: str, belief: str) -> SuccessRate:
    """Mated seeds over the seeds of ``belief`` through ``hand`` (a lost estimate is a seed that does not mate)."""
    table = belief_table()
    rows = table[(table.hand == hand) & (table.belief == belief)]
    if len(rows) < MIN_TRIALS:
        raise StaleResults(f"only {len(rows)} mating runs for {hand!r}, {belief!r}; a rate needs {MIN_TRIALS}")
    return SuccessRate(int((rows.outcome == "inserted").sum()), int(len(rows)))


def breakdown():
    """Per hand and belief: seeds, lost, each Drake outcome, mated, and the prediction's mated count."""
    import pandas as pd

    rows = []
    for (hand, belief), part in belief_table().groupby(["hand", "belief"], sort=False):
        rows.append({"hand": hand, "belief": belief, "seeds": len(part), "lost": int((part.outcome == "estimate lost").sum()),
                     **{o: int((part.outcome == o).sum()) for o in ("jammed", "wedged", "missed", "inserted")},
                     "predicted_inserted": int((part.predicted == "inserted").sum()),
                     "refinement": int(part.refinement.max())})
    return pd.DataFrame(rows)


def _rigid_boundary_mm(rows) -> np.ndarray:
    """Distance (mm) of a rigid run's worst offset (tip at the mouth or at the target depth) from the clearance."""
    from sims.simunovic1979.mating_compliant import clearance_units

    c_mm, unit = clearance_units()
    e0 = rows[["e0_x_mm", "e0_y_mm"]].to_numpy()
    end = e0 + (c_mm / unit) * rows[["delta_x_rad", "delta_y_rad"]].to_numpy()
    return np.abs(np.maximum(np.linalg.norm(e0, axis=1), np.linalg.norm(end, axis=1)) - c_mm)


def _rigid_belief_rows():
    """The rigid hand's simulated belief runs with their lateral errors (``e0_*_mm``, ``delta_*_rad``) recomputed."""
    from forceasm.sims.mating import misalignment
    from sims.simunovic1979.mating_compliant import belief_errors

    table = belief_table()
    rows = table[(table.hand == RIGID) & (table.outcome != "estimate lost")].copy()
    for belief in rows.belief.unique():
        errors = {seed: misalignment(c, a) for seed, c, a, lost in belief_errors(belief) if not lost}
        mine = rows.belief == belief
        e0 = np.array([errors[s][0] for s in rows.seed[mine]])
        delta = np.array([errors[s][1] for s in rows.seed[mine]])
        rows.loc[mine, ["e0_x_mm", "e0_y_mm"]] = e0
        rows.loc[mine, ["delta_x_rad", "delta_y_rad"]] = delta
    return rows


def agreement(hand: str) -> SuccessRate:
    """Drake runs whose success (inserted or not) is the quasi-static prediction's.

    The runs spanning the errors; for the rigid hand the fit test, with the rigid belief runs
    added and runs within 10 µm of its boundary left out (the 32-gon bore and the tilted
    section blur it), as ``recipes_mating.fit_agreement``.
    """
    import pandas as pd

    table = information_table()
    rows = table[table.hand == hand]
    if hand == RIGID:
        rows = pd.concat([rows, _rigid_belief_rows()], ignore_index=True)
        rows = rows[_rigid_boundary_mm(rows) > 0.01]
    if len(rows) < MIN_TRIALS:
        raise StaleResults(f"only {len(rows)} runs for {hand!r}; a rate needs {MIN_TRIALS}")
    agree = (rows.outcome == "inserted") == (rows.predicted == "inserted")
    return SuccessRate(int(agree.sum()), int(len(rows)))


def belief_agreement(hand: str) -> SuccessRate:
    """Simulated belief runs of ``hand`` whose success is the prediction's (lost estimates left out)."""
    table = belief_table()
    rows = table[(table.hand == hand) & (table.outcome != "estimate lost")]
    agree = (rows.outcome == "inserted") == (rows.predicted == "inserted")
    return SuccessRate(int(agree.sum()), int(len(rows)))


def drake_success(hand: str) -> SuccessRate:
    """Inserted runs among a hand's runs spanning the errors (the same points for every hand)."""
    rows = information_table()[information_table().hand == hand]
    return SuccessRate(int((rows.outcome == "inserted").sum()), int(len(rows)))


# --------------------------------------------------------------------------- #
# accuracy needed: the prediction integrated over Gaussian belief errors
# --------------------------------------------------------------------------- #

@lru_cache(maxsize=1)
def _lateral_maps() -> tuple[np.ndarray, np.ndarray]:
    """``(A_c, A_a)``: the linear maps of :func:`forceasm.sims.mating.misalignment`, centre (3,) → e0 and axis (2,) → δ."""
    from forceasm.sims.mating import misalignment

    A_c = np.column_stack([misalignment(e, [0.0, 0.0])[0] for e in np.eye(3)])
    A_a = np.column_stack([misalignment([0.0, 0.0, 0.0], e)[1] for e in np.eye(2)])
    return A_c, A_a


@lru_cache(maxsize=1)
def _sweep_information() -> tuple[np.ndarray, np.ndarray]:
    """Cumulative Fisher information of the thesis' sweep after each point, and the map to the five hole numbers.

    The design of run 0 of the Monte Carlo (as ``montecarlo_unimate.crb_sigma``): ``(info (N, 6, 6), F (5, 6))``
    with ``F`` the Jacobian of the mouth centre (mm) and axis (rad) in R with respect to the bias.
    """
    from forceasm import kinematics as K
    from forceasm import unimate as um
    from forceasm.sims.unimate_montecarlo import draw, reduce_run, replay_trajectory
    from papers.simunovic1979 import figures_unimate as fu

    calibration, hole_error = draw(0)
    joints, T_0_P, T_0_H = replay_trajectory(hole_error)
    run = reduce_run(um.encoders_from_joints(joints), T_0_P, T_0_H, calibration,
                     um.encoders_from_joints(joints, rounded=False))
    x_true = K.x_from_transform(np.linalg.inv(T_0_P) @ T_0_H)
    info = fu.bias_information(run.model, x_true, run.bias_final, run.R)
    return info, fu._hole_jacobian(run.T_0_R, run.bias_final)


def crb_covariance(n_points: int) -> np.ndarray:
    """Cramér–Rao covariance (5 × 5: mouth centre in mm, axis in rad, in R) after the first ``n_points`` of the sweep.

    Beyond the sweep's N points the sweep is taken again (information ×(n/N)). ``inf`` on the
    diagonal while the five numbers are not all determined (the information's rank below 5:
    the hole's roll about its axis is never observable).
    """
    info, F = _sweep_information()
    N = len(info)
    n = int(n_points)
    block = info[min(n, N) - 1] * (n / N if n > N else 1.0)
    w = np.linalg.eigvalsh(block)
    if (w > 1e-9 * w.max()).sum() < 5:
        return np.full((5, 5), np.inf)
    return F @ np.linalg.pinv(block, rcond=1e-10, hermitian=True) @ F.T


def sweep_points() -> int:
    """Contact points of the thesis' sweep."""
    return len(_sweep_information()[0])


@lru_cache(maxsize=1)
def _normals() -> np.ndarray:
    return np.random.default_rng(int(_c("prediction_seed"))).standard_normal((int(_c("prediction_samples")), 5))


def _errors(kind: str, level: float, cov: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Gaussian belief errors ``(e0 mm, δ rad)``, common random numbers for every level and hand."""
    from sims.simunovic1979.mating_compliant import clearance_units

    c_mm, unit = clearance_units()
    z = _normals()
    if kind == "centre":
        return level * c_mm * z[:, :2], np.zeros((len(z), 2))
    if kind == "axis":
        return np.zeros((len(z), 2)), level * unit * z[:, :2]
    cov = crb_covariance(sweep_points()) * level**2 if cov is None else cov
    w, V = np.linalg.eigh(0.5 * (cov + cov.T))
    x = z @ (V * np.sqrt(np.clip(w, 0.0, None))).T
    A_c, A_a = _lateral_maps()
    return x[:, :3] @ A_c.T, x[:, 3:] @ A_a.T


#: the prediction grid of a compliant hand, over the errors the Drake runs span (``information_centre_range``,
#: ``information_axis_range``): |e0| in units of c, |δ| in units of c / stroke. An error beyond it counts as a
#: failure, for every hand: the accuracy needed is read only where Drake has checked the prediction.
GRID_CENTRE, GRID_AXIS = np.linspace(0.0, 2.0, 41), np.linspace(0.0, 3.0, 31)


@lru_cache(maxsize=None)
def _prediction_grid(hand: str) -> np.ndarray:
    """``inserted`` of :func:`forceasm.sims.mating.predicted_outcome` on the grid (|e0|, |δ|), leaning towards [0] and away [1]."""
    from forceasm.sims.mating import predicted_outcome
    from sims.simunovic1979.mating_compliant import clearance_units

    c_mm, unit = clearance_units()
    E, T = np.meshgrid(GRID_CENTRE * c_mm, GRID_AXIS * unit, indexing="ij")
    e0 = np.stack([E.ravel(), np.zeros(E.size)], axis=-1)
    out = []
    for sign in (-1.0, 1.0):  # δ along +e0 leans the upper end towards the axis (the lean is −δ)
        delta = np.stack([-sign * T.ravel(), np.zeros(T.size)], axis=-1)
        out.append((predicted_outcome(e0, delta, hand) == "inserted").reshape(E.shape))
    return np.array(out)


def predicted_success(e0_mm, delta, hand: str) -> np.ndarray:
    """Whether the prediction inserts each belief error inside the Drake-checked range (outside it: ``False``).

    The fit test exactly for the rigid hand; the nearest point of :func:`_prediction_grid`
    (0.05 c, 0.1 c / stroke = 3 mrad apart) for a compliant one.
    """
    from forceasm.sims.mating import fit_test
    from sims.simunovic1979.mating_compliant import clearance_units

    e0_mm, delta = np.asarray(e0_mm, float), np.asarray(delta, float)
    c_mm, unit = clearance_units()
    u, v = np.linalg.norm(e0_mm, axis=-1) / c_mm, np.linalg.norm(delta, axis=-1) / unit
    inside = (u <= GRID_CENTRE[-1]) & (v <= GRID_AXIS[-1])
    if hand == RIGID:
        return inside & (fit_test(e0_mm, delta) == "inserted")
    away = np.einsum("...i,...i->...", -delta, e0_mm) >= 0
    i = np.minimum(np.rint(u / (GRID_CENTRE[1] - GRID_CENTRE[0])).astype(int), len(GRID_CENTRE) - 1)
    j = np.minimum(np.rint(v / (GRID_AXIS[1] - GRID_AXIS[0])).astype(int), len(GRID_AXIS) - 1)
    return inside & _prediction_grid(hand)[away.astype(int), i, j]


@lru_cache(maxsize=None)
def success_probability(hand: str, kind: str) -> np.ndarray:
    """Predicted success probability of ``hand`` at each level of :data:`LEVELS` ``[kind]``."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    return np.array([float(np.mean(predicted_success(*_errors(kind, float(level)), hand))) for level in LEVELS[kind]])


def needed_accuracy(hand: str, kind: str) -> float:
    """The largest accuracy level (per-axis σ; :data:`LEVELS`) at which the predicted success is still ≥ ``success_level``.

    Linear interpolation between the grid levels at the first crossing; ``inf`` if it never falls below.
    """
    p = success_probability(hand, kind)
    target = float(_c("success_level"))
    levels = LEVELS[kind]
    below = np.nonzero(p < target)[0]
    if len(below) == 0:
        return float("inf")
    i = int(below[0])
    if i == 0:
        return float("nan")
    return float(levels[i - 1] + (levels[i] - levels[i - 1]) * (p[i - 1] - target) / (p[i - 1] - p[i]))


def _success_at_points(hand: str, n: int) -> float:
    cov = crb_covariance(n)
    if not np.isfinite(cov).all():
        return 0.0
    return float(np.mean(predicted_success(*_errors("crb", 1.0, cov), hand)))


@lru_cache(maxsize=None)
def points_needed(hand: str) -> int:
    """The fewest contact points of the thesis' sweep whose Cramér–Rao error (an efficient estimator) mates ≥ ``success_level``.

    Bisection on n (the success grows with the points); the sweep taken again beyond its end.
    """
    target = float(_c("success_level"))
    lo, hi = 1, sweep_points()
    while _success_at_points(hand, hi) < target:
        lo, hi = hi, 2 * hi
        if hi > 1000 * sweep_points():
            return -1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if _success_at_points(hand, mid) >= target:
            hi = mid
        else:
            lo = mid
    return int(hi)


def crb_sigma_lateral() -> tuple[float, float]:
    """Per-axis RMS of e0 (in c) and of δ (in c / stroke) at the whole sweep's Cramér–Rao bound."""
    from sims.simunovic1979.mating_compliant import clearance_units

    c_mm, unit = clearance_units()
    A_c, A_a = _lateral_maps()
    cov = crb_covariance(sweep_points())
    return (float(np.sqrt(np.trace(A_c @ cov[:3, :3] @ A_c.T) / 2)) / c_mm,
            float(np.sqrt(np.trace(A_a @ cov[3:, 3:] @ A_a.T) / 2)) / unit)


# zero-argument callables of the claims (claims_mating_compliant.toml)
def _belief_claims():
    from sims.simunovic1979.mating_compliant import BELIEFS, NEW_BELIEF

    out = {"rigid_new_belief": partial(mated, RIGID, NEW_BELIEF)}
    keys = {"thesis EKF": "ekf", "thesis EKF centre, nominal axis": "ekf_centre", "thesis EKF + drift (ours)": "drift",
            "nominal hole (no estimate)": "nominal", NEW_BELIEF: "drift_centre"}
    for belief in BELIEFS:
        out[f"tip_{keys[belief]}"] = partial(mated, TIP, belief)
        out[f"root_{keys[belief]}"] = partial(mated, ROOT, belief)
    return out


globals().update(_belief_claims())
rigid_agreement = partial(agreement, RIGID)
tip_belief_agreement = partial(belief_agreement, TIP)
root_belief_agreement = partial(belief_agreement, ROOT)
tip_agreement = partial(agreement, TIP)
root_agreement = partial(agreement, ROOT)


def centre_accuracy() -> list[float]:
    """Per-axis σ of the centre error (units of c, axis exact) each hand needs for ≥ 95 %: rigid, tip, root."""
    return [round(needed_accuracy(h, "centre"), 3) for h in (RIGID, TIP, ROOT)]


def axis_accuracy() -> list[float]:
    """Per-axis σ of the axis error (units of c / stroke, centre exact) each hand needs: rigid, tip, root."""
    return [round(needed_accuracy(h, "axis"), 3) for h in (RIGID, TIP, ROOT)]


def crb_accuracy() -> list[float]:
    """Error in multiples of the whole sweep's Cramér–Rao bound (its own shape) each hand tolerates: rigid, tip, root."""
    return [round(needed_accuracy(h, "crb"), 2) for h in (RIGID, TIP, ROOT)]


def points() -> list[int]:
    """Contact points of the thesis' sweep an efficient estimator needs for ≥ 95 %: rigid, tip, root."""
    return [points_needed(h) for h in (RIGID, TIP, ROOT)]
