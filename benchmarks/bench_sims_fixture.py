"""Benchmark of the Drake fixture insertion (issue 11): one golden §VII insertion."""

from __future__ import annotations

import time

from forceasm.registry import benchmark


@benchmark("forceasm.sims.fixture: golden §VII insertion in Drake (wall time)", unit="s", target=1.0)
def bench_golden_insertion() -> float:
    from forceasm import quasistatic
    from papers.schimmels1992 import recipes_drake as rd
    from forceasm.sims import fixture as sim

    trial = sim.Trial(quasistatic.example_fixture(), tuple(rd.golden_pose()))
    settings = sim.settings_from_data(sim.DATA_1992)
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        sim.run_trial(trial, settings)
        best = min(best, time.perf_counter() - start)
    return best
