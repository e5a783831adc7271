"""``python -m forceasm sweep NAME``: every long sweep behind one entry point.

The sweeps are too slow for ``make reproduce`` (minutes to hours). Those that run
Drake trials go through a ``concurrent.futures.Executor``: by default a local process
pool, with ``--scheduler local`` a Dask ``distributed.LocalCluster`` on this machine,
with ``--scheduler tcp://host:8786`` a running Dask cluster (its workers need this
repository and its venv, see the README). A tqdm bar shows progress with an ETA, and
an interrupted sweep resumes from its result cache under ``build/sims/``. The pure
numpy sweeps run in this process.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from typing import Callable

from forceasm import ROOT


@dataclass(frozen=True)
class Sweep:
    """One long sweep: ``run(executor, trials_per_cell)`` does the work and writes its outputs."""

    name: str
    description: str
    size: Callable[[int | None], str]
    run: Callable[[object, int | None], None]
    uses_executor: bool = False
    takes_trials_per_cell: bool = False


def _insertion_size(trials_per_cell: int | None) -> str:
    from forceasm.sims import insertion as ins

    cells = ins.sweep_cells()
    n = sum(trials_per_cell if trials_per_cell is not None else c.n_full for c in cells)
    return f"{n} Drake trials in {len(cells)} cells"


def _run_insertion(executor, trials_per_cell: int | None, complete_cells_only: bool = False) -> None:
    from forceasm import results
    from forceasm.sims import insertion as ins

    trials, cells = ins.sweep(full=True, executor=executor, trials_per_cell=trials_per_cell,
                              complete_cells_only=complete_cells_only)
    command = "python -m forceasm sweep insertion" + (
        f" --trials-per-cell {trials_per_cell}" if trials_per_cell is not None else "") + (
        " --complete-cells-only" if complete_cells_only else "")
    if complete_cells_only:
        missing = sorted({c.name for c in ins.sweep_cells()} - set(cells["cell"]))
        print(f"tabulated {len(cells)} complete cells; not yet run: {', '.join(missing) or 'none'}")
    out = ROOT / "data" / "pham1979" / "results"
    for name, frame in (("insertion_trials.csv", trials), ("insertion_cells.csv", cells)):
        results.write_table(out / name, frame, command=command, engine=ins.engine_version(), model=ins.sweep_hash())
    print(cells.to_string(index=False))
    print(f"wrote {out / 'insertion_trials.csv'} and {out / 'insertion_cells.csv'}")


def _mujoco_size(trials_per_cell: int | None) -> str:
    from forceasm.sims import mujoco_insertion as mi

    n = sum(len(t) for t in mi.headline_trials(trials_per_cell).values())
    return f"{n} MuJoCo trials in {len(mi.HEADLINE_CELLS)} cells"


def _mujoco_command(name: str, trials_per_cell: int | None) -> str:
    return f"python -m forceasm sweep {name}" + (
        f" --trials-per-cell {trials_per_cell}" if trials_per_cell is not None else "")


def _run_insertion_mujoco(executor, trials_per_cell: int | None) -> None:
    from forceasm import results
    from forceasm.sims import mujoco_insertion as mi

    trials, cells = mi.sweep(executor=executor, trials_per_cell=trials_per_cell)
    out = ROOT / "data" / "pham1979" / "results"
    for name, frame in (("mujoco_trials.csv", trials), ("mujoco_cells.csv", cells)):
        results.write_table(out / name, frame, command=_mujoco_command("insertion-mujoco", trials_per_cell),
                            engine=mi.engine_version(), model=mi.model_hash())
    print(cells.to_string(index=False))
    print(f"wrote {out / 'mujoco_trials.csv'} and {out / 'mujoco_cells.csv'}")


def _run_insertion_engines(executor, trials_per_cell: int | None) -> None:
    from forceasm import results
    from forceasm.sims import insertion as ins
    from forceasm.sims import mujoco_insertion as mi

    flat = [t for trials in mi.headline_trials(trials_per_cell).values() for t in trials]
    drake, _ = ins.run_trials_valid(flat, executor=executor)  # the outcomes the Drake sweep reports
    mujoco = mi.run_trials_cached(flat, executor=executor)
    table = mi.trial_comparison(drake, mujoco)
    path = results.write_table(ROOT / "data" / "pham1979" / "results" / "engine_trials.csv", table,
                               command=_mujoco_command("insertion-engines", trials_per_cell),
                               engine=f"{ins.engine_version()} + {mi.engine_version()}",
                               model=f"{ins.sweep_hash()}+{mi.model_hash()}")
    print(table[~table.agree].to_string(index=False))
    print(f"{int(table.agree.sum())}/{len(table)} trials agree; wrote {path}")


def _run_insertion_escalation(executor, _trials_per_cell) -> None:
    from forceasm import results
    from forceasm.sims import insertion as ins

    frame = ins.escalation_check(executor=executor)
    path = results.write_table(ROOT / "data" / "pham1979" / "results" / "escalation_check.csv", frame,
                               command="python -m forceasm sweep insertion-escalation",
                               engine=ins.engine_version(), model=ins.sweep_hash())
    both = frame[frame.valid & frame.escalated_valid]
    print(f"same outcome on {int((both.outcome == both.escalated_outcome).sum())} of {len(both)} trials valid "
          f"at both settings; wrote {path}")


def _run_insertion_landed(executor, _trials_per_cell) -> None:
    from forceasm import results
    from forceasm.sims import insertion as ins

    settings = ins.comparison_configurations()["fast"]
    _, cells = ins.sweep(full=True, executor=executor, cells=ins.landed_cells(), settings=settings, escalate=False)
    path = ROOT / "data" / "pham1979" / "results" / "insertion_landed_cells.csv"
    results.write_table(path, cells, command="python -m forceasm sweep insertion-landed",
                        engine=ins.engine_version(), model=ins.model_hash())
    print(cells.to_string(index=False))
    print(f"wrote {path}")


def _run_fast_contact(executor, _trials_per_cell) -> None:
    from forceasm import results
    from forceasm.sims import insertion as ins

    frame = ins.configuration_comparison(ins.comparison_configurations(), executor=executor)
    frame = frame.drop(columns=["cpu_s"])  # tables hold no machine-dependent numbers; `make bench` times trials
    path = ROOT / "data" / "pham1979" / "results" / "fast_contact_comparison.csv"
    results.write_table(path, frame, command="python -m forceasm sweep fast-contact", engine=ins.engine_version(),
                        model=ins.model_hash())
    same = frame.pivot(index="trial", columns="configuration", values="outcome")
    print(f"same outcome on {(same['landed'] == same['fast']).sum()} of {len(same)} trials; wrote {path}")


def _run_fixture_drake(executor, _trials_per_cell) -> None:
    from forceasm.sims import fixture

    fixture.main(["--sweep"], executor=executor)


def _run_fixture_321(_executor, _trials_per_cell) -> None:
    from forceasm.sims import fixture_321

    fixture_321.main(["--sweep"])


def _run_fixtures(_executor, _trials_per_cell) -> None:
    from forceasm import quasistatic

    quasistatic.main(["--sweep"])


def _run_friction(_executor, _trials_per_cell) -> None:
    from papers.schimmels1994 import recipes

    recipes.run_sweeps()


def _run_bias(_executor, _trials_per_cell) -> None:
    from papers.simunovic1979 import recipes

    recipes.sweep(recipes.SWEEP_RUNS)


def _run_unimate_mc(_executor, _trials_per_cell) -> None:
    from papers.simunovic1979 import montecarlo_unimate

    montecarlo_unimate.main([])


def _run_simunovic_mating(executor, _trials_per_cell) -> None:
    from forceasm import results
    from forceasm.sims import insertion as ins
    from forceasm.sims import mating

    table = mating.sweep(executor=executor)
    path = results.write_table(ROOT / "data" / mating.TABLE, table, command="python -m forceasm sweep simunovic-mating",
                               engine=ins.engine_version(), model=mating.sweep_hash())
    print(table.groupby("belief").outcome.value_counts().unstack(fill_value=0).to_string())
    print(f"wrote {path}")


def _run_worktable(_executor, _trials_per_cell) -> None:
    from forceasm import worktable

    worktable.print_census()


SWEEPS = {s.name: s for s in (
    Sweep("insertion", "Pham §6.4: compliant-wrist insertion cells (Drake) -> data/pham1979/results/",
          _insertion_size, _run_insertion, uses_executor=True, takes_trials_per_cell=True),
    Sweep("insertion-mujoco", "Pham §6.4: the headline insertion cells in MuJoCo (second engine) -> data/pham1979/results/",
          _mujoco_size, _run_insertion_mujoco, uses_executor=True, takes_trials_per_cell=True),
    Sweep("insertion-engines", "Drake and MuJoCo on the same headline trials, trial by trial -> data/pham1979/results/",
          lambda n: _mujoco_size(n).replace("MuJoCo trials", "trials in Drake and in MuJoCo"), _run_insertion_engines, uses_executor=True, takes_trials_per_cell=True),
    Sweep("insertion-escalation", "Pham §6.4: the first trial of each insertion cell at the sweep's and the "
          "escalated (stiffer) contact -> data/pham1979/results/", lambda _: "55 trial pairs",
          _run_insertion_escalation, uses_executor=True),
    Sweep("insertion-landed", "issue 14: the landed model's 52 cells at the fast configuration (its speed check)",
          lambda _: "750 Drake trials", _run_insertion_landed, uses_executor=True),
    Sweep("fast-contact", "issue 14: landed vs fast Drake configuration on one trial of each landed cell",
          lambda _: "104 Drake trials (52 at 0.05 ms, about 7 CPU s each)", _run_fast_contact, uses_executor=True),
    Sweep("fixture-drake", "S&P 1992/1994: Drake fixture misalignment and friction sweeps -> build/sims/fixture/",
          lambda _: "sweep_trials poses per cell (data/schimmels199*/drake_fixture.toml)", _run_fixture_drake,
          uses_executor=True),
    Sweep("fixture-321", "extension: the 3-2-1 fixture in Drake (6-DOF), both designs against μ "
          "-> data/schimmels1992/results/", lambda _: "sweep_trials misalignments per μ and design "
          "(data/schimmels1992/drake_fixture_321.toml)", _run_fixture_321),
    Sweep("fixtures", "S&P 1992 §VII: quasi-static LCP Monte Carlo, 10 000 trials per magnitude",
          lambda _: "120 000 quasi-static trials", _run_fixtures),
    Sweep("friction", "S&P 1994: success-rate and finite-motion sweeps -> build/schimmels1994_*.csv",
          lambda _: "sweep_trials misalignments per μ (data/schimmels1994/simulation.toml)", _run_friction),
    Sweep("bias", "Simunovic Ch. II: estimator efficiency against the Cramér–Rao bound",
          lambda _: "SWEEP_RUNS seeded runs per (N, noise) cell -> data/simunovic1979/results/", _run_bias),
    Sweep("unimate-mc", "Simunovic Ch. II §5: Monte Carlo of the Unimate experiment with calibration drift "
          "-> data/simunovic1979/results/", lambda _: "200 seeded kinematic replays", _run_unimate_mc),
    Sweep("simunovic-mating", "issue 16: the big peg mated in Drake after the correction, per Monte Carlo seed "
          "-> data/simunovic1979/results/", lambda _: "4 beliefs x 200 seeds of rigid-mount Drake trials (lost "
          "estimates are not simulated)", _run_simunovic_mating, uses_executor=True),
    Sweep("worktable", "Pham Ch. 5: census of forward-kinematics roots over extreme leg sets",
          lambda _: "every extreme leg set of the work table", _run_worktable),
)}


def _epilog() -> str:
    rows = []
    for sweep in SWEEPS.values():
        try:
            size = sweep.size(None)
        except Exception as exc:  # a sweep whose inputs cannot be read still gets listed
            size = f"size unknown ({type(exc).__name__})"
        rows.append(f"  {sweep.name:<17} {sweep.description}\n  {'':<17} size: {size}")
    return "sweeps:\n" + "\n".join(rows)


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    parser = parser or argparse.ArgumentParser(prog="python -m forceasm sweep")
    parser.description = __doc__
    parser.epilog = _epilog()
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument("name", choices=sorted(SWEEPS), metavar="NAME", help="the sweep to run (listed below)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="'local' (a Dask LocalCluster here) or a Dask scheduler address, tcp://host:8786 "
                             "(default: a local process pool)")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="worker processes of the local pool or of --scheduler local (default: all cores)")
    parser.add_argument("--trials-per-cell", type=int, metavar="N", help="override each cell's trial count")
    parser.add_argument("--complete-cells-only", action="store_true",
                        help="insertion: run nothing, tabulate the cells whose trials are all cached")
    return parser


def run(args: argparse.Namespace) -> int:
    from forceasm.sims import sweeps

    sweep = SWEEPS[args.name]
    if args.trials_per_cell is not None:
        if not sweep.takes_trials_per_cell:
            raise SystemExit(f"sweep {sweep.name!r} has no cells: --trials-per-cell does not apply")
        if args.trials_per_cell < 1:
            raise SystemExit(f"--trials-per-cell must be a positive integer, got {args.trials_per_cell}")
    if args.workers is not None and args.workers < 1:
        raise SystemExit(f"--workers must be a positive integer, got {args.workers}")
    if args.workers is not None and args.scheduler not in (None, "local"):
        raise SystemExit("--workers does not apply to a remote scheduler: its cluster sets the workers")
    if args.complete_cells_only:
        if sweep.name != "insertion":
            raise SystemExit("--complete-cells-only applies to the insertion sweep")
        _run_insertion(None, args.trials_per_cell, complete_cells_only=True)
        return 0
    print(f"sweep {sweep.name}: {sweep.size(args.trials_per_cell)}", flush=True)
    started = time.perf_counter()
    if sweep.uses_executor:
        with sweeps.cluster_executor(args.scheduler, args.workers) as executor, sweeps.progress_bar(sweep.name):
            sweep.run(executor, args.trials_per_cell)
    else:
        sweep.run(None, args.trials_per_cell)
    print(f"sweep {sweep.name} done in {time.perf_counter() - started:.0f} s wall", flush=True)
    return 0


def main(argv=None) -> int:
    return run(build_parser().parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
