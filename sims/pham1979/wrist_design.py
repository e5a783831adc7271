"""Issue 25: Pham's device designed for a task (:func:`forceasm.wrist.design`), tried in Drake.

- scenario: the three tasks of ``data/pham1979/wrist_design.toml`` (the Plate 6.1 peg and the
  12 × 25 mm peg at 12 µm with the §6.4 drill-press misalignment, and a 6 mm pin of ours; the
  Plate 6.1 peg also at smaller tilt bounds, 2.0°, 1.75°, 1.5° and 1.0°, :data:`PLATE_ORDER`), at
  the insertion study's Hertz contact (``contact.toml`` through
  :func:`forceasm.sims.insertion.settings_from_data`) with the task's chamfer and push;
- cells and sampling: per task, :func:`forceasm.sims.wrist_design.validation_trials` of the designed
  device (corners first, then uniform over the region, both leans; seeded by the task's name),
  and the *same* misalignments with the thesis' own device (:func:`forceasm.sims.insertion.wrist_from_data`,
  the nominal reading: the work table's proportions at hand size, the peg at its root) and with a
  typical commercial RCC (:func:`commercial_wrist`, ``data/pham1979/rcc.toml``: ATI 9115-001-A's
  published lateral and cocking stiffness, its centre of compliance at the tip by ATI's selection
  rule; not on the Plate 6.1 task, :data:`TASK_DEVICES`). A cell is one task × device (:func:`cells`);
- validity rule: the insertion study's numerical convergence (:func:`sims.pham1979.insertion.run_cells`):
  every run counts; on a seeded random :data:`~sims.pham1979.insertion.CHECK_SHARE` of each cell's
  trials (:func:`~sims.pham1979.insertion.checked_indices`, seeded by the cell's name) the outcome is
  simulated again at half the coarse and fine step (``outcome_half``), and a cell whose agreement is
  below :data:`~sims.pham1979.insertion.AGREEMENT` is run again, whole, at halved steps
  (``refinement``). ``within_rigid_bound`` (the contacts within the rigid idealisation's
  penetration bound) is reported, never counted; ``stopped_by`` says what ended a stuck run;
- runner: :func:`run_task` (a JSON result cache under ``build/sims/insertion/``), tasks in the
  order of :data:`ORDER`; the tables are rewritten after every task, so an interrupted sweep
  keeps its finished tasks;
- tables: ``data/pham1979/results/wrist_design_trials.csv`` and ``wrist_design_summary.csv``
  (``python -m forceasm sweep wrist-design``: the 12 mm peg and the 6 mm pin), and
  ``wrist_design_plate_{trials,summary}.csv`` (``sweep wrist-design-plate``: the Plate 6.1 peg at
  each tilt bound);
- the device family (``sweep wrist-design-plate-family``, :func:`run_family`): 60 devices of the
  Fig. 6.5 family (``family_lateral_stiffness`` × ``family_centre_heights`` × ``family_tilt_stiffness``,
  each built by :func:`forceasm.wrist.device_dimensions`) on the Plate 6.1 task's two hardest
  trials (``family_corners``), one cell per corner under the same convergence rule;
  table ``wrist_design_plate_family.csv``;
- canaries: beside each table (:data:`TRIALS_CANARIES`: :func:`replay_row` re-runs a checked trial at
  its cell's refinement and at half those steps, both outcomes pinned; :data:`SUMMARY_CANARIES`:
  :func:`replay_summary` re-counts a row from the trials table).
"""

from __future__ import annotations

import math
import zlib
from dataclasses import replace
from typing import NamedTuple

from forceasm import data as fdata
from forceasm import wrist
from forceasm.sims import sweeps, wrist_design
from forceasm.sims.insertion import (OUTCOMES, WristDesign, direction_of, engine_version, halved_steps, run_trials,
                                     stopped_by, wrist_for_stiffness, wrist_from_data)
from sims.pham1979.insertion import DRAKE_TOLERANCE_WHY, TRIAL_COLUMNS, _trial_cost, cell_summary, run_cells
from sims.registry import CanarySpec, Sweep

DATA_FILE = "pham1979/wrist_design.toml"
RCC_FILE = "pham1979/rcc.toml"
TRIALS_TABLE = "pham1979/results/wrist_design_trials.csv"
SUMMARY_TABLE = "pham1979/results/wrist_design_summary.csv"
#: The tasks of ``sweep wrist-design``, cheapest first.
ORDER = ("small", "pin")
#: The Plate 6.1 task has a sweep of its own (its 50 mm runs cost 2–6 CPU s each): the task at
#: §6.4's full drill-press misalignment, then at smaller tilt bounds (where the verdict turns; 2.0° was
#: added after 1.5° met the target, and 1.75° after 2.0° did not, to place the turn).
PLATE_ORDER = ("plate", "plate_tilt_1p5", "plate_tilt_1", "plate_tilt_2", "plate_tilt_1p75")
PLATE_TRIALS_TABLE = "pham1979/results/wrist_design_plate_trials.csv"
PLATE_SUMMARY_TABLE = "pham1979/results/wrist_design_plate_summary.csv"
PLATE_TABLES = (PLATE_TRIALS_TABLE, PLATE_SUMMARY_TABLE)
DEVICES = ("designed", "nominal", "commercial")
#: The devices each task runs: all of :data:`DEVICES`, but the commercial RCC is left out of the Plate 6.1
#: task: stiff in tilt with its centre at the tip, it wedges the 50 mm peg at the 300 N limit after
#: 1–3 min of fine steps a run, ≈ 1.5 CPU-h for its 60 runs and checks, which did not fit the session
#: that ran the sweep (its first 38 runs inserted 22).
TASK_DEVICES = {name: ("designed", "nominal") for name in PLATE_ORDER}
#: The counts a summary row carries (and its canary re-counts).
SUMMARY_COUNTS = ("n", "inserted", *OUTCOMES[1:], "checked", "agreeing", "refinement")


class TaskCell(NamedTuple):
    """One cell of the study: a task × device, named ``"<task>:<device>"`` (the seed of its check)."""

    name: str
    task: str
    device: str


def cells(name: str) -> list[TaskCell]:
    """The cells of task ``name``, one per device it runs (:data:`TASK_DEVICES`, else :data:`DEVICES`).

    >>> [c.name for c in cells("pin")], [c.device for c in cells("plate")]
    (['pin:designed', 'pin:nominal', 'pin:commercial'], ['designed', 'nominal'])
    """
    return [TaskCell(f"{name}:{which}", name, which) for which in TASK_DEVICES.get(name, DEVICES)]


def task_arguments(name: str) -> dict:
    """The keyword arguments of :func:`forceasm.wrist.design` for task ``name`` (SI, radians).

    >>> task_arguments("plate")["diametral_clearance"], round(task_arguments("plate")["tilt"], 6)
    (2e-05, 0.043633)
    """
    D, length, clearance, chamfer, error, tilt_deg, mu_lo, mu_hi, push = fdata.value(DATA_FILE, f"{name}_task")
    return dict(peg_diameter=D, peg_length=length, diametral_clearance=clearance, chamfer_width=chamfer,
                lateral_error=error, tilt=math.radians(tilt_deg), mu=mu_lo if mu_lo == mu_hi else (mu_lo, mu_hi),
                force_limit=push)


def commercial_wrist():
    """``(wrist, centre height)`` of the commercial RCC of ``data/pham1979/rcc.toml`` as the Drake device:
    Pham's Fig. 6.5 geometry with the catalogue's lateral and cocking stiffness about O.

    >>> w, centre = commercial_wrist()
    >>> round(w.h_m * 1e3, 1), centre   # h = √(3 K_θ/K_x)
    (306.3, 0.0)
    """
    d = fdata.load(RCC_FILE)
    damping = fdata.load("pham1979/insertion.toml")["ram_damping_ratio"]
    return wrist_for_stiffness(d["lateral_stiffness"], d["angular_stiffness"], d["b"], damping), float(d["centre_height"])


def task_trials(name: str, n: int | None = None):
    """``(design, settings, {device: trials})`` of task ``name``: the same ``n`` misalignments
    (default ``trials_per_task``) for each device of :data:`DEVICES`."""
    device = wrist.design(**task_arguments(name))
    n = fdata.value(DATA_FILE, "trials_per_task") if n is None else n
    designed = wrist_design.validation_trials(device, n, seed=zlib.crc32(name.encode()))
    mounts = {"designed": (designed[0].wrist, device.centre_height), "nominal": (wrist_from_data(), None),
              "commercial": commercial_wrist()}
    trials = {}
    for which, (device_wrist, centre) in mounts.items():
        trials[which] = [replace(t, wrist=device_wrist, label=f"{name}:{which}#{i}",
                                 compliance_offset_m=t.peg_length_m if centre is None else centre)
                         for i, t in enumerate(designed)]
    return device, wrist_design.validation_settings(device.task), trials


def run_task(name: str, *, executor=None, n: int | None = None, progress: bool = False):
    """Run task ``name``'s trials on every device with the convergence check; returns ``(rows, summaries)``."""
    device, settings, trials = task_trials(name, n)
    task_cells = cells(name)
    done = run_cells(task_cells, [trials[c.device] for c in task_cells], settings, executor=executor,
                     progress=progress)
    rows, summaries = [], []
    for cell, (results, half, refinement) in zip(task_cells, done):
        at = halved_steps(settings, refinement)
        for i, r in enumerate(results):
            row = r.row()
            row["within_rigid_bound"] = row.pop("valid")
            rows.append({"task": name, "device": cell.device, "index": i, "lean": direction_of(r.trial), **row,
                         "stopped_by": stopped_by(r, at.force_limit_N), "refinement": refinement,
                         "outcome_half": half.get(i, "")})
        first = trials[cell.device][0]
        summaries.append({"task": name, "device": cell.device, **cell_summary(results, half, refinement),
                          "b_m": first.wrist.b_m, "h_m": first.wrist.h_m, "k_N_per_m": first.wrist.ram_stiffness_N_per_m,
                          "centre_height_m": first.compliance_offset_m,
                          "contact_stiffness_N_per_m": settings.contact_stiffness_N_per_m,
                          "design_peak_force_N": device.peak_force if cell.device == "designed" else math.nan})
    return rows, summaries


def replay_row(key: dict) -> dict:
    """Canary of the trials table: trial ``key["index"]`` of ``key["device"]`` on ``key["task"]`` run again at
    its cell's refinement, and at half those steps (the canaries are checked trials: both outcomes pinned)."""
    _, settings, trials = task_trials(key["task"])
    return _replay_checked(trials[key["device"]][int(key["index"])], settings, int(key["refinement"]))


def _replay_checked(trial, settings, refinement: int) -> dict:
    """A checked trial's row, run again at its cell's ``refinement`` and at half those steps (``outcome_half``)."""
    at = halved_steps(settings, refinement)
    inline = sweeps.InlineExecutor()
    result = run_trials([trial], at, executor=inline)[0]
    half = run_trials([trial], halved_steps(at), executor=inline)[0]
    return result.row() | {"stopped_by": stopped_by(result, at.force_limit_N), "outcome_half": half.outcome}


def _trials_table_of(task: str) -> str:
    return PLATE_TRIALS_TABLE if task in PLATE_ORDER else TRIALS_TABLE


def replay_summary(key: dict) -> dict:
    """Canary of the summary tables: the row of ``key["task"]``, ``key["device"]`` counted again from the
    committed trials table (whose own canaries replay trials)."""
    from types import SimpleNamespace

    from forceasm import results

    relpath = _trials_table_of(key["task"])
    trials = results.read_table(fdata.DATA / relpath)[1]
    mine = trials[(trials["task"] == key["task"]) & (trials["device"] == key["device"])].reset_index(drop=True)
    if mine.empty:
        raise ValueError(f"no trials of {key} in {relpath}")
    half = {i: o for i, o in enumerate(mine["outcome_half"].fillna("")) if o}
    runs = [SimpleNamespace(outcome=o, valid=bool(v)) for o, v in zip(mine["outcome"], mine["within_rigid_bound"])]
    row = cell_summary(runs, half, int(mine["refinement"].iloc[0]))
    return {k: row[k] for k in SUMMARY_COUNTS}


TRIALS_CANARIES = CanarySpec("sims.pham1979.wrist_design:replay_row", ("task", "device", "index", "refinement"),
                             (*TRIAL_COLUMNS, "stopped_by", "outcome_half"), 1e-6, DRAKE_TOLERANCE_WHY,
                             cost=_trial_cost)
SUMMARY_CANARIES = CanarySpec("sims.pham1979.wrist_design:replay_summary", ("task", "device"), SUMMARY_COUNTS,
                              1e-9, "counts: exact", outcome=None, rows=3)


# --------------------------------------------------------------------------- #
# the device family on the Plate 6.1 task's hardest corners
# --------------------------------------------------------------------------- #

FAMILY_TABLE = "pham1979/results/wrist_design_plate_family.csv"
#: index of each corner of ``family_corners`` among the plate task's validation trials
FAMILY_CORNER_INDEX = {"full tilt, no lateral error": 3, "full error and tilt, leaning away": 0}


def family_devices() -> list[tuple[float, float, float]]:
    """``(lateral N/m, centre height m, tilt N·m/rad)`` of every device of the family (``wrist_design.toml``).

    >>> len(family_devices()), family_devices()[0]
    (60, (500.0, 0.0, 1.0))
    """
    return [(float(kx), float(L), float(kt)) for kx in fdata.value(DATA_FILE, "family_lateral_stiffness")
            for L in fdata.value(DATA_FILE, "family_centre_heights") for kt in fdata.value(DATA_FILE, "family_tilt_stiffness")]


def family_cells():
    """``(cells, trials, settings)``: one cell per corner of ``family_corners``, one trial per device."""
    device, settings, trials = task_trials("plate", 6)
    damping = fdata.load("pham1979/insertion.toml")["ram_damping_ratio"]
    cells_, per_cell = [], []
    for corner in fdata.value(DATA_FILE, "family_corners"):
        base = trials["designed"][FAMILY_CORNER_INDEX[corner]]
        mine = []
        for i, (kx, L, kt) in enumerate(family_devices()):
            b, h, k = wrist.device_dimensions(kx, kt, force_limit=device.task.force_limit)
            mine.append(replace(base, wrist=WristDesign(b, h, k, damping * k), compliance_offset_m=L,
                                label=f"plate-family:{corner}#{i}"))
        cells_.append(TaskCell(f"plate-family:{corner}", "plate", corner))
        per_cell.append(mine)
    return cells_, per_cell, settings


def run_family(*, executor=None, progress: bool = False) -> list[dict]:
    """Every device of the family on each corner, under the convergence check; one row per run."""
    cells_, trials, settings = family_cells()
    done = run_cells(cells_, trials, settings, executor=executor, progress=progress)
    rows = []
    for cell, (results, half, refinement) in zip(cells_, done):
        at = halved_steps(settings, refinement)
        for i, (r, (kx, L, kt)) in enumerate(zip(results, family_devices())):
            rows.append({"corner": cell.device, "index": i, "lateral_stiffness_N_per_m": kx, "centre_height_m": L,
                         "tilt_stiffness_N_m_per_rad": kt, "outcome": r.outcome, "depth_m": r.depth_m,
                         "peak_force_N": r.peak_force_N, "final_tilt_rad": r.final_tilt_rad,
                         "max_penetration_decided_m": r.max_penetration_decided_m, "simulated_s": r.simulated_s,
                         "stopped_by": stopped_by(r, at.force_limit_N), "refinement": refinement,
                         "outcome_half": half.get(i, "")})
    return rows


def replay_family_row(key: dict) -> dict:
    """Canary of the family table: device ``key["index"]`` on ``key["corner"]`` at its refinement and at half those steps."""
    cells_, trials, settings = family_cells()
    names = [c.device for c in cells_]
    if key["corner"] not in names:
        raise ValueError(f"corner must be one of {names}, got {key['corner']!r}")
    return _replay_checked(trials[names.index(key["corner"])][int(key["index"])], settings, int(key["refinement"]))


FAMILY_CANARIES = CanarySpec("sims.pham1979.wrist_design:replay_family_row", ("corner", "index", "refinement"),
                             (*TRIAL_COLUMNS, "stopped_by", "outcome_half"), 1e-6, DRAKE_TOLERANCE_WHY,
                             cost=lambda t: (t["simulated_s"] * 2.0 ** t["refinement"]).where(
                                 t["outcome_half"].fillna("") != "", math.inf))


def _run_family(job) -> None:
    import pandas as pd

    table = pd.DataFrame(run_family(executor=job.executor, progress=True))
    job.write(FAMILY_TABLE, table, engine=engine_version(), canaries=FAMILY_CANARIES)
    print(table.pivot_table(index=["lateral_stiffness_N_per_m", "centre_height_m"], columns=["corner", "tilt_stiffness_N_m_per_rad"],
                            values="outcome", aggfunc="first").to_string())


def _sweep(tasks, tables):
    def size(_trials_per_cell) -> str:
        n = fdata.value(DATA_FILE, "trials_per_task")
        n_cells = sum(len(cells(name)) for name in tasks)
        return f"{n_cells * n} Drake trials (and the convergence checks): {n_cells} task × device cells × {n}"

    def run(job) -> None:
        import pandas as pd

        rows, summaries = [], []
        for name in tasks:
            task_rows, task_summaries = run_task(name, executor=job.executor, n=job.limit, progress=True)
            rows += task_rows
            summaries += task_summaries
            print(pd.DataFrame(task_summaries)[["task", "device", "inserted", "n", "low", "high", "wedged", "jammed",
                                                "checked", "agreeing", "refinement"]].to_string(index=False), flush=True)
            for relpath, frame, spec in zip(tables, (pd.DataFrame(rows), pd.DataFrame(summaries)),
                                            (TRIALS_CANARIES, SUMMARY_CANARIES)):
                job.write(relpath, frame, engine=engine_version(), canaries=spec)  # after every task

    return size, run


SWEEPS = (Sweep("wrist-design", "issue 25: designed vs the thesis' device vs a commercial RCC, 12 mm peg and 6 mm pin "
                "(Drake) -> data/pham1979/results/wrist_design_*.csv", *_sweep(ORDER, (TRIALS_TABLE, SUMMARY_TABLE)),
                uses_executor=True, takes_limit=True),
          Sweep("wrist-design-plate", "issue 25: the designed and the thesis' device on the Plate 6.1 peg, tilt bounds 2.5°, 2.0°, 1.75°, 1.5°, 1.0° (Drake) -> "
                "data/pham1979/results/wrist_design_plate_*.csv", *_sweep(PLATE_ORDER, PLATE_TABLES),
                uses_executor=True, takes_limit=True),
          Sweep("wrist-design-plate-family", "issue 25: 60 devices of Pham's family (lateral × O height × tilt "
                "stiffness) on the Plate 6.1 task's two hardest corners (Drake) -> "
                "data/pham1979/results/wrist_design_plate_family.csv",
                lambda _: f"{2 * len(family_devices())} Drake trials (2 corners × {len(family_devices())} devices) and "
                "the convergence checks", _run_family, uses_executor=True))
