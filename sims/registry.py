"""The studies' sweeps, found by ``python -m forceasm sweep NAME`` (through ``importlib``, never a static import).

Every study module lists its sweeps in a module-level ``SWEEPS`` tuple of :class:`Sweep`;
:data:`MODULES` names the study modules. A sweep's ``run`` gets a :class:`Job`: the
executor, the options of the command line, and :meth:`Job.write`, which writes a table
under ``data/<key>/results/`` of this checkout (or ``--output-dir``) with its provenance.
"""

from __future__ import annotations

import importlib
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from forceasm import results

#: The checkout this package belongs to.
ROOT = Path(__file__).resolve().parents[1]

#: The study modules, in the order ``sweep --help`` lists their sweeps.
MODULES = (
    "sims.pham1979.insertion", "sims.pham1979.engines", "sims.pham1979.worktable",
    "sims.pham1979.wrist_design", "sims.pham1979.wrist_region",
    "sims.schimmels1992.fixture_drake", "sims.schimmels1992.fixture_321", "sims.schimmels1992.fixtures",
    "sims.schimmels1994.friction", "sims.simunovic1979.bias_efficiency", "sims.simunovic1979.unimate_mc",
    "sims.simunovic1979.mating", "sims.simunovic1979.unimate_drift", "sims.simunovic1979.mating_compliant",
)


@dataclass(frozen=True)
class Sweep:
    """One long sweep: ``run(job)`` does the work and writes its tables.

    ``size(trials_per_cell)`` says how much work it is; ``takes_limit`` when ``--limit N``
    (its first N trials) applies, ``takes_trials_per_cell`` when ``--trials-per-cell`` does.
    """

    name: str
    description: str
    size: Callable[[int | None], str]
    run: Callable[["Job"], None]
    uses_executor: bool = False
    takes_trials_per_cell: bool = False
    takes_limit: bool = False


@dataclass
class Job:
    """What a sweep's ``run`` is given: the executor and the command line's options."""

    executor: object = None
    trials_per_cell: int | None = None
    limit: int | None = None
    output_dir: Path | None = None
    command: str = ""
    workers: str = "1"
    started: float = field(default_factory=time.perf_counter)
    #: The code that runs, taken when the job starts (the checkout may move on while it runs).
    commit: str = field(default_factory=results.git_commit)

    def path(self, relpath: str) -> Path:
        """Where a table of ``data/<relpath>`` goes: there, or into ``output_dir`` (same file name)."""
        return Path(self.output_dir) / Path(relpath).name if self.output_dir is not None else ROOT / "data" / relpath

    def write(self, relpath: str, frame, *, engine: str, canaries: "CanarySpec", float_format: str | None = None) -> Path:
        """Write ``frame`` to :meth:`path` with its provenance (command, commit, engine, date, wall s, workers)
        and its canary rows beside it (``NAME.canaries.toml``, :func:`write_canaries`)."""
        path = results.write_table(self.path(relpath), frame, command=self.command, engine=engine,
                                   wall_s=time.perf_counter() - self.started, workers=self.workers,
                                   float_format=float_format, commit=self.commit)
        # the canaries' values are the table's as committed (after the CSV's float format)
        write_canaries(path, canaries, results.read_table(path, check=False)[1])
        print(f"wrote {path} and its canaries", flush=True)
        return path

    def first(self, items: list) -> list:
        """The first ``limit`` of ``items`` (all without ``--limit``)."""
        return list(items) if self.limit is None else list(items)[:self.limit]


def sweeps() -> dict[str, Sweep]:
    """Every sweep of :data:`MODULES`, by name."""
    out = {}
    for module in MODULES:
        for sweep in importlib.import_module(module).SWEEPS:
            if sweep.name in out:
                raise ValueError(f"two sweeps named {sweep.name!r} ({module})")
            out[sweep.name] = sweep
    return out


@dataclass(frozen=True)
class CanarySpec:
    """How a study's table is checked by behaviour (:mod:`forceasm.canaries`): which rows are replayed, how.

    ``replay`` is the study's ``'module:function'`` that recomputes one row from its ``key``
    columns; ``columns`` are the values compared (floats within ``tolerance``, relative).
    The rows (at most 3) span the values of ``outcome`` (the cheapest row of each, by
    ``cost`` of a row, lower first; a row of infinite cost is never chosen, even as the only
    row of its outcome); ``select(frame)`` replaces that rule with explicit
    ``(key, expected)`` pairs where a row is not one replay (a table of aggregates).
    """

    replay: str
    key: tuple[str, ...]
    columns: tuple[str, ...]
    tolerance: float
    tolerance_why: str
    outcome: str | None = "outcome"
    cost: Callable | None = None
    rows: int = 3
    select: Callable | None = None


def _toml_value(value) -> str:
    import json
    import math

    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") if math.isinf(value) else repr(value)
    return json.dumps(str(value), ensure_ascii=False)


def _inline(d: dict) -> str:
    return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in d.items()) + " }"


def canary_rows(frame, spec: CanarySpec) -> list[tuple[dict, dict]]:
    """The ``(key, expected)`` pairs of :class:`CanarySpec` ``spec`` for the table ``frame``.

    >>> import pandas as pd
    >>> t = pd.DataFrame({"k": [1, 2, 3, 4], "outcome": ["a", "b", "a", "c"], "x": [0.5, 1.5, 2.5, 3.5]})
    >>> spec = CanarySpec("m:f", ("k",), ("outcome", "x"), 0.0, "exact", cost=lambda t: -t["k"])
    >>> [key["k"] for key, _ in canary_rows(t, spec)]
    [4, 3, 2]
    >>> never_c = CanarySpec("m:f", ("k",), ("outcome", "x"), 0.0, "exact", cost=lambda t: t["k"].where(t["k"] != 4, float("inf")))
    >>> [key["k"] for key, _ in canary_rows(t, never_c)]   # row 4 (the only "c") has infinite cost
    [1, 2]
    """
    if spec.select is not None:
        return list(spec.select(frame))[:spec.rows]
    if spec.cost is None:
        ranked = frame
    else:
        cost = spec.cost(frame).astype(float)
        ranked = frame.loc[cost[cost < float("inf")].sort_values(kind="stable").index]
    if spec.outcome is None:
        chosen = ranked.head(spec.rows)
    elif spec.cost is not None:  # the cheapest row of each outcome, the cheapest outcomes first
        chosen = ranked.groupby(spec.outcome, sort=False).head(1).head(spec.rows)
    else:  # the first row of each outcome, the commonest outcomes first
        common = ranked[spec.outcome].value_counts(sort=True).index[:spec.rows]
        chosen = ranked.groupby(spec.outcome, sort=False).head(1).set_index(spec.outcome, drop=False).loc[common]
    return [({k: row[k] for k in spec.key}, {c: row[c] for c in spec.columns}) for _, row in chosen.iterrows()]


def write_canaries(table: Path, spec: CanarySpec, frame=None) -> Path:
    """Write ``NAME.canaries.toml`` beside the table ``NAME.csv`` (its committed rows, or ``frame``)."""
    from forceasm import canaries, results

    table = Path(table)
    frame = results.read_table(table, check=False)[1] if frame is None else frame
    lines = [f"# Canaries of {table.name}: replayed by `make test` (pytest -m canary) and `make reproduce`",
             "# (forceasm.canaries); written with the table by its sweep (sims/registry.py).",
             f"replay = {_toml_value(spec.replay)}", f"key = [{', '.join(_toml_value(k) for k in spec.key)}]",
             f"tolerance = {spec.tolerance!r}", f"tolerance_why = {_toml_value(spec.tolerance_why)}"]
    for key, expected in canary_rows(frame, spec):
        lines += ["", "[[row]]", f"key = {_inline(key)}", f"expected = {_inline(expected)}"]
    path = table.with_name(table.stem + canaries.SUFFIX)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    canaries.load(path)  # what is written must read back
    return path
