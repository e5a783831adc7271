"""Benchmarks of forceasm.fixtures and forceasm.quasistatic (Schimmels & Peshkin 1992)."""

from __future__ import annotations

import time
import timeit

from forceasm import fixtures as fx
from forceasm import quasistatic as qs
from forceasm.registry import benchmark


def _best_ms(func, number: int, repeat: int = 5) -> float:
    """Best of ``repeat`` mean times over ``number`` calls, in milliseconds."""
    return 1e3 * min(timeit.repeat(func, number=number, repeat=repeat)) / number


@benchmark("fixtures: check_force_assembly, spatial 6 fixels (64 contact subsets)", unit="ms", target=2.0)
def bench_check_spatial() -> float:
    W = fx.random_fixture(6, seed=0)
    v0, A = fx.design_admittance(W)
    return _best_ms(lambda: fx.check_force_assembly(W, v0, A), number=100)


@benchmark("fixtures: design_admittance, N = 6", unit="ms", target=5.0)
def bench_design_spatial() -> float:
    W = fx.random_fixture(6, seed=0)
    return _best_ms(lambda: fx.design_admittance(W), number=200)


@benchmark("quasistatic: §VII insertion Monte Carlo (‖d‖ = 0.05, dt = 1 ms)", unit="trials/s", target=1000.0,
           better="higher")
def bench_insertion_monte_carlo() -> float:
    fixture = qs.example_fixture()
    poses, _ = qs.sample_cone_poses(fixture, 2000, 0.05, seed=0)
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        qs.simulate_insertion(fixture, poses, dt=1e-3)
        best = min(best, time.perf_counter() - start)
    return len(poses) / best
