"""Claim callables of the wrist design tool (issue 25; ledger ``claims_wrist_design.toml``).

The rates come from the committed tables of ``python -m forceasm sweep wrist-design`` (the 12 mm
peg and the 6 mm pin) and ``sweep wrist-design-plate`` (the Plate 6.1 peg) — the study:
``sims/pham1979/wrist_design.py`` — too slow for ``make reproduce``: the designed device
(:func:`forceasm.wrist.design`), the thesis' own device and a commercial RCC on the same Drake
trials of each task. Every run counts (validity is the convergence check, reported in the
tables' ``outcome_half`` and ``refinement`` columns).
"""

from __future__ import annotations

from functools import lru_cache, partial

import pandas as pd

from forceasm import ROOT
from forceasm.ledger import MIN_TRIALS, StaleResults, SuccessRate
from forceasm.results import committed_table
from sims.pham1979 import wrist_design as study

RESULTS = ROOT / "data" / "pham1979" / "results"


@lru_cache(maxsize=2)
def tables(plate: bool = False) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """``(trials, summary, provenance)`` of one committed sweep (``plate``: the Plate 6.1 task's);
    :class:`StaleResults` when missing."""
    trials_table, summary_table = (study.PLATE_TABLES if plate else (study.TRIALS_TABLE, study.SUMMARY_TABLE))
    meta, trials = committed_table(ROOT / "data" / trials_table)
    _, summary = committed_table(ROOT / "data" / summary_table)
    return trials, summary, meta


def task_tables(task: str) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """:func:`tables` of the sweep that runs ``task``."""
    return tables(task in study.PLATE_ORDER)


def rate(task: str, device: str) -> SuccessRate:
    """Inserted over every run of ``device`` on ``task`` in the committed trials table."""
    trials = task_tables(task)[0]
    rows = trials[(trials["task"] == task) & (trials["device"] == device)]
    if len(rows) < MIN_TRIALS:
        raise StaleResults(f"{task}/{device}: {len(rows)} committed runs; a rate needs {MIN_TRIALS} "
                           f"(python -m forceasm sweep wrist-design{'-plate' if task in study.PLATE_ORDER else ''})")
    return SuccessRate(int((rows["outcome"] == "inserted").sum()), int(len(rows)))


def plate_designed() -> SuccessRate:
    """The Plate 6.1 peg (50.00 into 50.02 mm) with the drill-press misalignment, the designed device."""
    return rate("plate", "designed")


def plate_nominal() -> SuccessRate:
    """The same trials with the thesis' device, the peg at its root."""
    return rate("plate", "nominal")


def _plate_tilt_rates() -> dict:
    """``plate_tilt_<bound>_{designed,nominal}``: the Plate 6.1 peg at each smaller tilt bound of
    :data:`sims.pham1979.wrist_design.PLATE_ORDER`, the designed device and the thesis' on the same trials."""
    return {f"{name}_{device}": partial(rate, name, device) for name in study.PLATE_ORDER[1:]
            for device in ("designed", "nominal")}


globals().update(_plate_tilt_rates())


def small_designed() -> SuccessRate:
    """The 12 × 25 mm peg at 12 µm with the drill-press misalignment, the designed device."""
    return rate("small", "designed")


def small_nominal() -> SuccessRate:
    """The same trials with the thesis' device, the peg at its root."""
    return rate("small", "nominal")


def small_commercial() -> SuccessRate:
    """The same trials with the commercial RCC."""
    return rate("small", "commercial")


def pin_designed() -> SuccessRate:
    """The 6 mm pin at 5 µm (ours, outside the thesis' ranges), the designed device."""
    return rate("pin", "designed")


def pin_nominal() -> SuccessRate:
    """The same trials with the thesis' device, the pin at its root."""
    return rate("pin", "nominal")


def pin_commercial() -> SuccessRate:
    """The same trials with the commercial RCC."""
    return rate("pin", "commercial")


def family_table() -> pd.DataFrame:
    """The committed device-family table (``sweep wrist-design-plate-family``); :class:`StaleResults` when missing."""
    return committed_table(ROOT / "data" / study.FAMILY_TABLE)[1]


def family_inserting_both() -> int:
    """Devices of the family (of 60) that insert both of the Plate 6.1 task's hardest trials in Drake."""
    table = family_table()
    per_device = table.assign(ok=table["outcome"] == "inserted").groupby("index")["ok"].all()
    return int(per_device.sum())


def family_inserting_each() -> list[int]:
    """Devices of the family inserting each hard trial, in the order of ``family_corners`` (the full tilt with
    no error, the full error and tilt leaning away)."""
    from forceasm import data

    table = family_table()
    return [int(((table["corner"] == corner) & (table["outcome"] == "inserted")).sum())
            for corner in data.value(study.DATA_FILE, "family_corners")]
