"""Pham 1979 §6.4 and Ch. 7: the compliant-wrist insertion study (Drake), its cells, convergence check and sweep.

- scenario: ``data/pham1979/insertion.toml`` (the device, the pegs, the drill-press and
  Unimate ranges) and the Hertz contact of ``contact.toml`` through
  :func:`forceasm.sims.insertion.settings_from_data`;
- cells and sampling: :func:`sweep_cells` (trials seeded by the cell's name, :func:`cell_trials`);
- validity rule: numerical convergence. Every run counts; on a seeded random
  :data:`CHECK_SHARE` of each cell's trials the outcome is simulated again at half the
  coarse and the fine step (:func:`checked_indices`), and a cell whose agreement is below
  :data:`AGREEMENT` is run again, whole, at halved steps until it reaches it
  (:func:`run_cell`, at most :data:`MAX_REFINEMENT` halvings);
- runner: :func:`sweep` (a JSON result cache under ``build/sims/insertion/``);
- tables: ``data/pham1979/results/insertion_trials.csv`` and ``insertion_cells.csv``
  (``python -m forceasm sweep insertion``);
- canaries: :func:`replay_trial` re-runs a row of the trials table (``*.canaries.toml``).
"""

from __future__ import annotations

import math
import zlib
from concurrent.futures import Executor
from dataclasses import dataclass, replace

import numpy as np

from forceasm import data as fdata
from forceasm.sims import sweeps
from forceasm.sims.insertion import (DATA_FILE, OUTCOMES, SimSettings, Trial, TrialResult, TrialSpace, WristDesign,
                                     engine_version, halved_steps, run_trials, sample_trials, settings_from_data,
                                     stopped_by, success_rate, wrist_for_stiffness, wrist_from_data)
from forceasm.sims.insertion.sampling import _run_one
from sims.registry import CanarySpec, Sweep

#: Share of each cell's trials re-run at half the steps (the convergence check; the issue's rule: ≥ 10 %).
CHECK_SHARE = 0.1
#: Agreement of the checked outcomes a cell must reach at its step; below it the cell is refined.
AGREEMENT = 0.95
#: Most halvings of the steps a cell may take before it is reported as not converged.
MAX_REFINEMENT = 2


@dataclass(frozen=True)
class Cell:
    """One cell of a sweep: a trial space, its trial counts (reduced, full) and a wrist."""

    name: str
    space: TrialSpace
    n_reduced: int
    n_full: int
    wrist: WristDesign | None = None
    group: str = ""
    keys: tuple = ()


def _seed(name: str) -> int:
    return zlib.crc32(name.encode())


def sweep_cells() -> list[Cell]:
    """The cells of the §6.4 / Ch. 7 reproduction and the design maps (``trials_per_cell`` each).

    Device of :func:`wrist_from_data`, pegs mounted at the platform (O at the root), μ the
    headline friction, unless a map varies it:

    - ``drill_press``: peg diameter 12/25/50 mm (length 2D) × diametral clearance 12/24 µm
      × tilt 1.5°/2.5° × lateral error 1/2 mm, tilt direction uniform (the per-direction
      rates come from the relative angle of each trial, :func:`direction_of`);
    - ``unimate``: the Plate 6.1 peg (50.00 mm into 50.02 mm, 100 mm long) with robot error
      uniform ±1.0 or ±1.2 mm per axis, without and with the drill-press tilts (uniform
      direction);
    - ``rigid``: the Unimate ±1.2 mm cell and a drill-press cell with the platform welded;
    - ``twin``: twin 12 mm pegs into twin holes (Ch. 7), Unimate ±1.0 mm, no tilt;
    - maps on the 12 × 25 mm peg, 20 µm, 1.5 mm lateral error, each for tilt towards and
      away: ``tilt_height`` (tilt 1.5°/2.5° × L/D = 0.5 or the root), ``tilt_stiffness``
      (2.5° tilt × tilt stiffness at the chosen lateral stiffness and b) and ``mu_tilt``
      (2.5° tilt × μ).
    """
    d = fdata.load(DATA_FILE)
    n = int(d["trials_per_cell"])
    mu = d["friction"]
    device = wrist_from_data()
    tilts = tuple(d["drill_press_angular_misalignments"])
    cells = []

    def add(name, group, keys, wrist=device, **space):
        space = dict(dict(friction=(mu, mu), mounting="root", lateral_mode="radial"), **space)
        cells.append(Cell(name, TrialSpace(**space), 0, n, wrist=wrist, group=group, keys=tuple(keys)))

    ratio = d["drill_press_peg_length_over_diameter"]
    plate_D = d["plate_6_1_peg_diameter"]
    plate = dict(peg_diameter_m=(plate_D, plate_D), peg_length_m=(ratio * plate_D, ratio * plate_D),
                 diametral_clearance_m=(d["plate_6_1_hole_diameter"] - plate_D,) * 2, lateral_mode="per_axis")
    for rep in d["unimate_repeatability"]:
        for tilted in (False, True):
            add(f"unimate_{rep * 1e3:.1f}mm" + ("_tilted" if tilted else ""), "unimate",
                (("repeatability_mm", rep * 1e3), ("tilted", tilted)), **plate, lateral_error_m=(0.0, rep),
                tilt_deg=tilts if tilted else (0.0, 0.0))
    add("unimate_1.2mm_rigid", "rigid", (("case", "Unimate ±1.2 mm, no tilt"),), wrist=None, **plate,
        lateral_error_m=(0.0, 1.2e-3), tilt_deg=(0.0, 0.0), rigid=True)
    small = dict(peg_diameter_m=(0.012, 0.012), peg_length_m=(0.025, 0.025), diametral_clearance_m=(20e-6, 20e-6))
    add("drill_rigid", "rigid", (("case", "drill press: 12 × 25 mm, 1.5°, 1 mm"),), wrist=None, **small,
        lateral_error_m=(1e-3, 1e-3), tilt_deg=(1.5, 1.5), rigid=True)
    add("twin_pegs", "twin", (("case", "twin 12 mm pegs, Unimate ±1.0 mm"),), **small,
        lateral_error_m=(0.0, 1e-3), lateral_mode="per_axis", tilt_deg=(0.0, 0.0), twin_spacing_m=d["twin_spacing"])
    lateral_error = dict(**small, lateral_error_m=(1.5e-3, 1.5e-3))
    for direction in ("towards", "away"):
        for tilt in tilts:
            for ld in (0.5, 25 / 12):
                add(f"tilt_height_{tilt:g}deg_{ld:.2f}_{direction}", "tilt_height",
                    (("tilt_deg", tilt), ("ld", ld), ("direction", direction)), **lateral_error,
                    tilt_deg=(tilt, tilt), tilt_direction=direction, mounting="ratio", compliance_ratio=ld)
        for tilt in tilts[-1:]:
            for tilt_stiffness in (1.34, 5.35, 21.4, 85.7):
                design = wrist_for_stiffness(d["lateral_stiffness"], tilt_stiffness, d["wrist_b"], d["ram_damping_ratio"])
                add(f"tilt_stiffness_{tilt:g}deg_{tilt_stiffness:g}_{direction}", "tilt_stiffness",
                    (("tilt_deg", tilt), ("tilt_stiffness_N_m_per_rad", tilt_stiffness), ("direction", direction)),
                    wrist=design, **lateral_error, tilt_deg=(tilt, tilt), tilt_direction=direction)
        for tilt in tilts[-1:]:
            for friction in d["friction_axis"]:
                add(f"mu_tilt_{tilt:g}deg_{friction:g}_{direction}", "mu_tilt",
                    (("tilt_deg", tilt), ("mu", friction), ("direction", direction)), **lateral_error,
                    tilt_deg=(tilt, tilt), tilt_direction=direction, friction=(friction, friction))
    for D in (0.012, 0.025, 0.050):
        for c in d["drill_press_clearances"]:
            for tilt in tilts:
                for lateral in d["drill_press_lateral_misalignments"]:
                    add(f"drill_{D * 1e3:.0f}mm_{c * 1e6:.0f}um_{tilt:g}deg_{lateral * 1e3:.0f}mm",
                        "drill_press", (("D_mm", D * 1e3), ("clearance_um", c * 1e6), ("tilt_deg", tilt),
                                        ("lateral_mm", lateral * 1e3)),
                        peg_diameter_m=(D, D), peg_length_m=(ratio * D, ratio * D),
                        diametral_clearance_m=(c, c), lateral_error_m=(lateral, lateral), tilt_deg=(tilt, tilt))
    return cells


def cell_trials(cell: Cell, *, full: bool, trials_per_cell: int | None = None) -> list[Trial]:
    """The deterministic trials of ``cell`` (seeded by its name): ``n_full`` or ``n_reduced`` of them.

    ``trials_per_cell`` overrides the count; the first ``n`` trials of a cell are the same
    for every count, so a larger sweep extends a smaller one.
    """
    n = trials_per_cell if trials_per_cell is not None else (cell.n_full if full else cell.n_reduced)
    return sample_trials(cell.space, n, seed=_seed(cell.name), wrist=cell.wrist, label=cell.name)


#: The library modules whose source an insertion result depends on (they key the cache).
MODEL_MODULES = ("forceasm.sims.insertion.trial", "forceasm.sims.insertion.model", "forceasm.sims.insertion.run",
                 "forceasm.sims.wrist", "forceasm.sims.common", "forceasm.wrist")


def _cache_path(trial: Trial, settings: SimSettings, keep_trace: bool):
    from forceasm import BUILD

    return sweeps.cache_path(BUILD / "sims" / "insertion", (trial, settings, keep_trace), modules=MODEL_MODULES,
                             engine=engine_version())


def _encode(result: TrialResult) -> dict:
    return sweeps.fields_to_json(result, skip=("trial",))


def _decode(job, data: dict) -> TrialResult:
    return TrialResult(trial=job[0], **sweeps.fields_from_json(data))


def run_trials_cached(trials: list[Trial], settings: SimSettings | None = None, *,
                      executor: Executor | None = None, keep_trace: bool = False) -> list[TrialResult]:
    """:func:`forceasm.sims.insertion.run_trials` with a JSON result cache under ``build/sims/insertion/``.

    A result is reused only if the trial, the settings, the simulating code
    (:data:`MODEL_MODULES`) and the Drake version are unchanged — the key hashes all of
    them. ``build/`` is never committed.
    """
    settings = settings_from_data() if settings is None else settings
    jobs = [(trial, settings, keep_trace) for trial in trials]
    paths = [_cache_path(t, settings, keep_trace) for t in trials]
    return sweeps.run_cached(_run_one, jobs, paths, executor=executor, encode=_encode, decode=_decode)


def checked_indices(cell_name: str, n: int) -> list[int]:
    """Which of a cell's ``n`` trials are re-run at half the steps: a random :data:`CHECK_SHARE`
    (at least one), seeded by the cell's name, so the choice does not look at any outcome.

    >>> checked_indices("drill_12mm_12um_1.5deg_1mm", 33)
    [5, 15, 18, 23]
    """
    rng = np.random.default_rng(_seed(cell_name) + 1)
    return sorted(int(i) for i in rng.choice(n, size=max(1, math.ceil(CHECK_SHARE * n)), replace=False))


def run_cells(cells: list, trials: list[list[Trial]], settings, *, executor: Executor | None = None,
              cached: bool = True, progress: bool = False) -> list[tuple[list[TrialResult], dict[int, str], int]]:
    """Run each cell's ``trials`` until its convergence check passes; per cell ``(results, half, refinement)``.

    ``cells`` need a ``name`` (it seeds :func:`checked_indices`); ``settings`` is one
    :class:`SimSettings` for every run, or per cell a list of one per trial (a study whose
    runs differ in contact, speed or stroke). ``half`` maps each checked index to its outcome
    at half the steps; ``refinement`` is how many times the cell's steps were halved to reach
    :data:`AGREEMENT` (at most :data:`MAX_REFINEMENT`; :func:`cell_summary` reports a cell
    that never reaches it as not converged). All cells needing a run at one refinement go to
    the executor as one batch, their checks included, so the workers stay busy.
    """
    def base(i, j):
        return settings if isinstance(settings, SimSettings) else settings[i][j]

    out: list = [None] * len(cells)
    todo = list(range(len(cells)))
    for refinement in range(MAX_REFINEMENT + 1):
        checked = {i: checked_indices(cells[i].name, len(trials[i])) for i in todo}
        jobs = [(i, j, 0) for i in todo for j in range(len(trials[i]))] + [(i, j, 1) for i in todo for j in checked[i]]
        ran = _run_batch([trials[i][j] for i, j, _ in jobs], [halved_steps(base(i, j), refinement + h) for i, j, h in jobs],
                         executor, cached, progress, f"insertion runs, refinement {refinement}")
        for i in todo:
            results = [r for (c, _, h), r in zip(jobs, ran) if c == i and h == 0]
            half = {j: r.outcome for (c, j, h), r in zip(jobs, ran) if c == i and h == 1}
            out[i] = (results, half, refinement)
        todo = [i for i in todo if _agreement(out[i][0], out[i][1]) < AGREEMENT]
        if not todo:
            break
    return out


def _run_batch(trials, settings_list, executor, cached, progress, desc):
    """Run ``trials[k]`` at ``settings_list[k]`` as one batch (cached by trial and settings), results in order."""
    jobs = [(trial, at, False) for trial, at in zip(trials, settings_list)]
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(jobs), desc=desc, unit="run")
    tick = None if bar is None else (lambda _i, _r: bar.update(1))
    if cached:
        paths = [_cache_path(t, at, False) for t, at in zip(trials, settings_list)]
        results = sweeps.run_cached(_run_one, jobs, paths, executor=executor, encode=_encode, decode=_decode,
                                    on_result=tick)
    else:
        results = sweeps.run_ordered(_run_one, jobs, executor=executor, on_result=tick)
    if bar is not None:
        bar.close()
    return results


def _agreement(results, half: dict[int, str]) -> float:
    return sum(results[i].outcome == outcome for i, outcome in half.items()) / len(half) if half else math.nan


def sweep(*, full: bool, executor: Executor | None = None, cached: bool = True,
          trials_per_cell: int | None = None, cells: list[Cell] | None = None,
          settings: SimSettings | None = None, progress: bool = False):
    """Run every cell of ``cells`` (default :func:`sweep_cells`) with its convergence check
    (:func:`run_cells`); returns ``(per-trial, per-cell)`` DataFrames.

    A trial's row carries its outcome, what stopped a stuck run (``stopped_by``: force or
    stroke), whether its contacts stayed within the rigid bound (``within_rigid_bound``,
    reported only), and for a checked trial its outcome at half the steps (``outcome_half``).
    """
    import pandas as pd

    cells = sweep_cells() if cells is None else cells
    settings = settings_from_data() if settings is None else settings
    per_cell = [cell_trials(c, full=full, trials_per_cell=trials_per_cell) for c in cells]
    done = run_cells(cells, per_cell, settings, executor=executor, cached=cached, progress=progress)
    rows, summary = [], []
    for i, cell in enumerate(cells):
        trials, (results, half, refinement) = per_cell[i], done[i]
        at = halved_steps(settings, refinement)
        for j, r in enumerate(results):
            row = r.row()
            row["within_rigid_bound"] = row.pop("valid")
            rows.append({"cell": cell.name, "group": cell.group, **dict(cell.keys), **row,
                         "stopped_by": stopped_by(r, at.force_limit_N), "refinement": refinement,
                         "outcome_half": half.get(j, "")})
        if trials:
            summary.append({"cell": cell.name, "group": cell.group, **dict(cell.keys),
                            **cell_summary(results, half, refinement)})
    return pd.DataFrame(rows), pd.DataFrame(summary)


def cell_summary(results, half: dict[int, str], refinement: int = 0) -> dict:
    """A cell's row: the success rate over every run with its Wilson interval
    (:func:`forceasm.sims.insertion.success_rate`), the count of each outcome, and the
    convergence check (``checked`` runs, ``agreeing`` at half the steps, ``refinement``,
    ``converged``). ``results`` need ``outcome`` only; ``half`` maps checked indices to outcomes.

    >>> from types import SimpleNamespace as R
    >>> row = cell_summary([R(outcome="inserted", valid=True), R(outcome="jammed", valid=False)], {1: "jammed"})
    >>> row["n"], row["inserted"], row["jammed"], row["checked"], row["agreeing"], row["converged"]
    (2, 1, 1, 1, 1, True)
    """
    results = list(results)
    rate = success_rate(results, valid_only=False)
    rate.pop("invalid")
    agreeing = sum(results[i].outcome == outcome for i, outcome in half.items())
    return {**rate, **{o: sum(r.outcome == o for r in results) for o in OUTCOMES}, "checked": len(half),
            "agreeing": agreeing, "refinement": refinement,
            "converged": bool(half) and agreeing / len(half) >= AGREEMENT}


TRIALS_TABLE = "pham1979/results/insertion_trials.csv"
CELLS_TABLE = "pham1979/results/insertion_cells.csv"
#: Why the canaries' floats may differ by 1e-6 (relative).
DRAKE_TOLERANCE_WHY = ("Drake 1.51.1 is deterministic on one machine (reruns are bit for bit); 1e-6 allows another "
                       "CPU's libm while any change of the model moves depths, forces and times by far more")
#: The trial columns a canary compares.
TRIAL_COLUMNS = ("outcome", "depth_m", "peak_force_N", "max_penetration_decided_m", "simulated_s")


def trial_of(cell_name: str, label: str) -> Trial:
    """The trial ``label`` (``"<cell>#<i>"``) of the sweep cell ``cell_name``, as the sweep drew it."""
    cells = {c.name: c for c in sweep_cells()}
    if cell_name not in cells:
        raise ValueError(f"cell_name must be a cell of sweep_cells(), got {cell_name!r}")
    i = int(label.rsplit("#", 1)[1])
    return cell_trials(cells[cell_name], full=True, trials_per_cell=i + 1)[i]


def replay_trial(key: dict) -> dict:
    """Canary of the trials table: trial ``key["label"]`` of cell ``key["cell"]`` run again at its cell's
    refinement, and at half those steps (the canaries are checked trials, so both outcomes are pinned)."""
    trial = trial_of(key["cell"], key["label"])
    at = halved_steps(settings_from_data(), int(key["refinement"]))
    inline = sweeps.InlineExecutor()
    result = run_trials([trial], at, executor=inline)[0]
    half = run_trials([trial], halved_steps(at), executor=inline)[0]
    return result.row() | {"stopped_by": stopped_by(result, at.force_limit_N), "outcome_half": half.outcome}


def replay_cell(key: dict) -> dict:
    """Canary of the cells table: the cell's row summarised again from the committed trials table
    (whose own canaries replay trials), so the two tables agree under the code that summarises them."""
    from types import SimpleNamespace

    from forceasm import results

    trials = results.read_table(fdata.DATA / TRIALS_TABLE)[1]
    mine = trials[trials["cell"] == key["cell"]].reset_index(drop=True)
    if mine.empty:
        raise ValueError(f"no trials of cell {key['cell']!r} in {TRIALS_TABLE}")
    half = {i: o for i, o in enumerate(mine["outcome_half"].fillna("")) if o}
    return cell_summary([SimpleNamespace(outcome=o) for o in mine["outcome"]], half, int(mine["refinement"].iloc[0]))


def _trial_cost(frame):
    """Drake CPU of a canary row, roughly: the peg's size times the simulated time, twice for twin pegs, three
    times for the half-step rerun; rows without a half-step outcome are never chosen (both outcomes are pinned)."""
    base = frame["peg_diameter_m"] * frame["peg_length_m"] * frame["simulated_s"] * (1 + (frame["twin_spacing_m"] > 0))
    unchecked = (frame["outcome_half"].fillna("") == "").to_numpy()
    return (3 * base * 2.0 ** frame["refinement"]).where(~unchecked, math.inf)


TRIALS_CANARIES = CanarySpec("sims.pham1979.insertion:replay_trial", ("cell", "label", "refinement"),
                             (*TRIAL_COLUMNS, "stopped_by", "outcome_half"), 1e-6, DRAKE_TOLERANCE_WHY,
                             cost=_trial_cost)
CELLS_CANARIES = CanarySpec("sims.pham1979.insertion:replay_cell", ("cell",),
                            ("n", "inserted", *OUTCOMES[1:], "checked", "agreeing", "refinement"), 1e-9,
                            "counts: exact", outcome=None, rows=3)


def _size(trials_per_cell: int | None) -> str:
    cells = sweep_cells()
    n = sum(trials_per_cell if trials_per_cell is not None else c.n_full for c in cells)
    return f"{n} Drake trials in {len(cells)} cells"


def _run(job) -> None:
    trials, cells = sweep(full=True, executor=job.executor, trials_per_cell=job.trials_per_cell, progress=True)
    for relpath, frame, spec in ((TRIALS_TABLE, trials, TRIALS_CANARIES), (CELLS_TABLE, cells, CELLS_CANARIES)):
        job.write(relpath, frame, engine=engine_version(), canaries=spec)
    print(cells.to_string(index=False))


# --------------------------------------------------------------------------- #
# the stuck criterion: stroke-stopped drill-press runs pushed on with a long stroke
# --------------------------------------------------------------------------- #

STROKE_TABLE = "pham1979/results/insertion_stroke_check.csv"
#: the long stroke past the target (m): with the device's 20 N/mm axial stiffness it builds more than the
#: 300 N stuck force, so a run either goes in or is stopped by the force, never by the stroke
LONG_STROKE_M = 0.020
#: stuck runs taken from each drill-press cell (its first ones, by trial index)
STROKE_RUNS_PER_CELL = 2


def stroke_check_trials() -> list[tuple[str, str, Trial]]:
    """``(cell, label, trial)`` of the check: the first :data:`STROKE_RUNS_PER_CELL` runs of each drill-press
    cell that the committed sweep found stuck at the stroke end."""
    from forceasm import results

    trials = results.read_table(fdata.DATA / TRIALS_TABLE)[1]
    stuck = trials[(trials["group"] == "drill_press") & (trials["stopped_by"] == "stroke")]
    picked = stuck.groupby("cell", sort=False).head(STROKE_RUNS_PER_CELL)
    return [(cell, label, trial_of(cell, label)) for cell, label in zip(picked["cell"], picked["label"])]


def stroke_check(*, executor: Executor | None = None, progress: bool = False):
    """The stroke-stopped runs of :func:`stroke_check_trials` again with :data:`LONG_STROKE_M` of stroke
    (the convergence rule of :func:`run_cells`, the check one cell); one row per run."""
    import pandas as pd
    from types import SimpleNamespace

    picked = stroke_check_trials()
    settings = replace(settings_from_data(), overtravel_m=LONG_STROKE_M)
    ((results, half, refinement),) = run_cells([SimpleNamespace(name="stroke_check")], [[t for _, _, t in picked]],
                                               settings, executor=executor, progress=progress)
    at = halved_steps(settings, refinement)
    committed = {label: outcome for label, outcome in _committed_outcomes()}
    return pd.DataFrame([dict(cell=cell, label=label, outcome_short_stroke=committed[label], outcome=r.outcome,
                              stopped_by=stopped_by(r, at.force_limit_N), peak_force_N=r.peak_force_N, depth_m=r.depth_m,
                              refinement=refinement, outcome_half=half.get(i, ""))
                         for i, ((cell, label, _), r) in enumerate(zip(picked, results))])


def _committed_outcomes():
    from forceasm import results

    trials = results.read_table(fdata.DATA / TRIALS_TABLE)[1]
    return zip(trials["label"], trials["outcome"])


def replay_stroke_row(key: dict) -> dict:
    """Canary of the stroke check: run ``key["label"]`` of cell ``key["cell"]`` with the long stroke."""
    at = halved_steps(replace(settings_from_data(), overtravel_m=LONG_STROKE_M), int(key["refinement"]))
    r = run_trials([trial_of(key["cell"], key["label"])], at, executor=sweeps.InlineExecutor())[0]
    return dict(outcome=r.outcome, stopped_by=stopped_by(r, at.force_limit_N), peak_force_N=r.peak_force_N,
                depth_m=r.depth_m)


STROKE_CANARIES = CanarySpec("sims.pham1979.insertion:replay_stroke_row", ("cell", "label", "refinement"),
                             ("outcome", "stopped_by", "peak_force_N", "depth_m"), 1e-6, DRAKE_TOLERANCE_WHY,
                             cost=lambda t: t["depth_m"].abs() + 10 * t["label"].str.startswith("drill_50").astype(float))


def _run_stroke(job) -> None:
    frame = stroke_check(executor=job.executor, progress=True)
    job.write(STROKE_TABLE, frame, engine=engine_version(), canaries=STROKE_CANARIES)
    print(frame.groupby(["outcome", "stopped_by"]).size().to_string())


SWEEPS = (Sweep("insertion", "Pham §6.4: compliant-wrist insertion cells (Drake) -> data/pham1979/results/",
                _size, _run, uses_executor=True, takes_trials_per_cell=True),
          Sweep("insertion-stroke", "Pham §6.4, the stuck criterion: stroke-stopped drill-press runs again with a "
                "20 mm stroke -> data/pham1979/results/",
                lambda _: f"≤ {24 * STROKE_RUNS_PER_CELL} Drake runs (+ 10 % at half the steps)", _run_stroke,
                uses_executor=True))
